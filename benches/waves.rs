//! Benchmarks of the sea-state module: the 6-DOF ship motion of the documented irregular case
//! (200 components) at one time sample — fast fixed-step evaluator (`advance` + `motion`, and
//! the fused `advance_and_motion`) vs direct evaluation — and a spectrum evaluation.
//!
//! ```sh
//! cargo bench --bench waves -- --warm-up-time 1 --measurement-time 3
//! ```

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use ttas::ship::ShipMotionSource;
use ttas::ship::VesselMotion;
use ttas::waves::{Jonswap, Normalisation, WaveSpectrum};

fn ship_motion(c: &mut Criterion) {
    let v = VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED)
        .expect("embedded sample table is valid");
    let mut fast = Box::new(v.fixed_step::<200>(0.0, 0.01).expect("200 components fit"));
    c.bench_function("waves/fixed_step_6dof_200 (advance + motion)", |b| {
        b.iter(|| {
            fast.advance();
            black_box(fast.motion())
        })
    });
    // the fused call a time-stepping loop makes (one pass over the data instead of two)
    let mut fused = Box::new(v.fixed_step::<200>(0.0, 0.01).expect("200 components fit"));
    c.bench_function("waves/fixed_step_6dof_200 (advance_and_motion)", |b| {
        b.iter(|| black_box(fused.advance_and_motion()))
    });
    let mut t = 0.0_f64;
    c.bench_function("waves/direct_6dof_200", |b| {
        b.iter(|| {
            t += 0.01;
            black_box(v.ship_motion(black_box(t)))
        })
    });
    let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact).expect("valid");
    c.bench_function("waves/jonswap_density", |b| {
        b.iter(|| black_box(s.density(black_box(0.9))))
    });
}

#[path = "../tests/it/common/rao_headings.rs"]
mod rao_headings;
use rao_headings::many_headings_csv;

/// RAO loading must scale linearly with the number of headings (it was quadratic: 10 000
/// headings 1.8 s, 30 000 16 s). Compare the three sizes: time per heading should be flat.
fn rao_load(c: &mut Criterion) {
    let mut format = ttas::waves::RaoFormat::sample();
    format.damping_case = None;
    let mut g = c.benchmark_group("waves/rao_load");
    g.sample_size(10);
    for n in [5_000, 20_000, 30_000] {
        let csv = many_headings_csv(n);
        g.bench_function(format!("{n}_headings"), |b| {
            b.iter(|| ttas::waves::RaoTable::<f64>::from_csv_str(black_box(&csv), &format).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, ship_motion, rao_load);
criterion_main!(benches);
