//! ODE benches: Dopri5 against `ode_solvers` on the Arenstorf orbit at equal tolerances, the
//! per-step overhead of fixed-step RK4 over its four RHS calls on 4-state systems, and the
//! 50 Hz sample-and-hold driver pattern. Figures are logged in `docs/benchmarks.md`.
//!
//! Run: `cargo bench --bench ode -- --warm-up-time 1 --measurement-time 3`.

// The Arenstorf constants are quoted with all the digits Hairer publishes.
#![allow(clippy::excessive_precision)]

use core::convert::Infallible;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::SVector;
use ttas::ode::{integrate, Dopri5, ExplicitRk, OdeSystem, Options, Stepper, Tolerances};

const MU: f64 = 0.012277471;
const T_ARENSTORF: f64 = 17.065_216_560_157_962_558_891_720_624_9;

fn y0() -> SVector<f64, 4> {
    SVector::<f64, 4>::new(0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24)
}

/// Arenstorf orbit, one shared RHS for both crates.
#[inline]
fn arenstorf(y: &SVector<f64, 4>, d: &mut SVector<f64, 4>) {
    let md = 1.0 - MU;
    let r1 = ((y[0] + MU).powi(2) + y[1].powi(2)).powf(1.5);
    let r2 = ((y[0] - md).powi(2) + y[1].powi(2)).powf(1.5);
    d[0] = y[2];
    d[1] = y[3];
    d[2] = y[0] + 2.0 * y[3] - md * (y[0] + MU) / r1 - MU * (y[0] - md) / r2;
    d[3] = y[1] - 2.0 * y[2] - md * y[1] / r1 - MU * y[1] / r2;
}

struct Ours;
impl OdeSystem<f64, 4> for Ours {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &SVector<f64, 4>, d: &mut SVector<f64, 4>) -> Result<(), Infallible> {
        arenstorf(y, d);
        Ok(())
    }
}

struct Theirs;
impl ode_solvers::System<f64, ode_solvers::Vector4<f64>> for Theirs {
    fn system(&self, _t: f64, y: &ode_solvers::Vector4<f64>, d: &mut ode_solvers::Vector4<f64>) {
        arenstorf(y, d);
    }
}

/// Two coupled oscillators: a cheap 4-state RHS that makes stepper overhead visible.
struct Coupled;
impl OdeSystem<f64, 4> for Coupled {
    type Error = Infallible;
    #[inline]
    fn rhs(&self, _t: f64, y: &SVector<f64, 4>, d: &mut SVector<f64, 4>) -> Result<(), Infallible> {
        *d = SVector::<f64, 4>::new(y[2], y[3], -y[0] + 0.1 * y[1], -2.0 * y[1] + 0.1 * y[0]);
        Ok(())
    }
}

fn dopri5_vs_ode_solvers(c: &mut Criterion) {
    for tol in [1e-7, 1e-10] {
        let mut g = c.benchmark_group(format!("arenstorf_tol_{tol:e}"));
        g.bench_function("ttas_dopri5", |b| {
            b.iter(|| {
                let mut s = Dopri5::new(Tolerances::new(black_box(tol), tol).unwrap());
                let mut y = black_box(y0());
                integrate(
                    &mut s,
                    &Ours,
                    0.0,
                    &mut y,
                    T_ARENSTORF,
                    &Options::new(),
                    &mut (),
                    &(),
                )
                .unwrap();
                y
            })
        });
        g.bench_function("ode_solvers_dopri5", |b| {
            b.iter(|| {
                let mut s = ode_solvers::Dopri5::new(
                    Theirs,
                    0.0,
                    T_ARENSTORF,
                    1.0,
                    black_box(y0()),
                    black_box(tol),
                    tol,
                );
                s.set_output(ode_solvers::OutputType::Sparse);
                s.integrate().unwrap()
            })
        });
        g.finish();
    }
}

/// RK4 written out by hand for [`Coupled`] (no tableau, no checks, no cache).
#[inline]
fn handwritten_rk4(t: f64, y: &SVector<f64, 4>, h: f64) -> SVector<f64, 4> {
    let mut k1 = SVector::zeros();
    let mut k2 = SVector::zeros();
    let mut k3 = SVector::zeros();
    let mut k4 = SVector::zeros();
    Coupled.rhs(t, y, &mut k1).unwrap();
    Coupled
        .rhs(t + 0.5 * h, &(y + k1 * (0.5 * h)), &mut k2)
        .unwrap();
    Coupled
        .rhs(t + 0.5 * h, &(y + k2 * (0.5 * h)), &mut k3)
        .unwrap();
    Coupled.rhs(t + h, &(y + k3 * h), &mut k4).unwrap();
    y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// RK4 for [`Coupled`] written out by hand **with the stepper's contract**: the checks that
/// `t` and `y` are finite and `t_limit > t`, landing on `t_limit` (stretch 0.1 %), the step
/// underflow check, reuse of a cached `f(t1, y1)`, the finiteness checks of `f0` and `y1`, the
/// dense-output state (`t0`, `y0`, `f0`, `t1`, `y1`) and the counters. What a step that keeps
/// the `Stepper` contract costs at the least, with no tableau and no generic code.
#[derive(Default)]
struct ContractRk4 {
    h: f64,
    f0: SVector<f64, 4>,
    y0: SVector<f64, 4>,
    y1: SVector<f64, 4>,
    f1: SVector<f64, 4>,
    t0: f64,
    t1: f64,
    f1_valid: bool,
    has_step: bool,
    n_eval: u64,
    n_accepted: u64,
}

// `!(a > b)` on purpose: NaN fails the comparison, as in the library.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
impl ContractRk4 {
    #[inline]
    fn step(&mut self, t: &mut f64, y: &mut SVector<f64, 4>, t_limit: f64) -> Result<f64, u8> {
        let finite = |v: &SVector<f64, 4>| v.iter().all(|x| x.is_finite());
        let t_start = *t;
        if !t_start.is_finite() || !(t_limit > t_start) || !finite(y) {
            return Err(1);
        }
        let (h, landed) = if t_start + self.h * 1.001 >= t_limit {
            (t_limit - t_start, true)
        } else {
            (self.h, false)
        };
        if !(t_start + h > t_start) {
            return Err(2);
        }
        #[allow(clippy::float_cmp)]
        let reuse = self.f1_valid && t_start == self.t1 && *y == self.y1;
        self.has_step = false;
        self.f1_valid = false;
        let k1 = if reuse {
            self.f1
        } else {
            let mut k = SVector::zeros();
            Coupled.rhs(t_start, y, &mut k).unwrap();
            self.n_eval += 1;
            if !finite(&k) {
                return Err(3);
            }
            k
        };
        let half = 0.5 * h;
        let (mut k2, mut k3, mut k4) = (SVector::zeros(), SVector::zeros(), SVector::zeros());
        Coupled
            .rhs(t_start + half, &(*y + k1 * half), &mut k2)
            .unwrap();
        Coupled
            .rhs(t_start + half, &(*y + k2 * half), &mut k3)
            .unwrap();
        Coupled.rhs(t_start + h, &(*y + k3 * h), &mut k4).unwrap();
        self.n_eval += 3;
        let y1 = *y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        let t_end = if landed { t_limit } else { t_start + h };
        if !finite(&y1) {
            return Err(4);
        }
        (self.f0, self.t0, self.y0, self.t1, self.y1) = (k1, t_start, *y, t_end, y1);
        self.has_step = true;
        self.n_accepted += 1;
        *t = t_end;
        *y = y1;
        Ok(h)
    }
}

fn rk4_overhead(c: &mut Criterion) {
    let mut g = c.benchmark_group("rk4_step_4_states");
    let inf = f64::INFINITY;
    // Coupled oscillators (cheap RHS).
    g.bench_function("coupled_rk4_step", |b| {
        let mut s = ExplicitRk::rk4(1e-3).unwrap();
        let (mut t, mut y) = (0.0, SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5));
        b.iter(|| {
            s.step(&Coupled, &mut t, black_box(&mut y), inf).unwrap();
        })
    });
    // The same step from the same start every iteration: consecutive steps are independent,
    // so this measures the work of a step (throughput), comparable with "4 RHS calls" below,
    // which are independent too. The step above is latency-bound: each step waits for the
    // previous one through the four stage dependencies.
    g.bench_function("coupled_rk4_step_independent", |b| {
        let mut s = ExplicitRk::rk4(1e-3).unwrap();
        let y0 = SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5);
        b.iter(|| {
            let (mut t, mut y) = (black_box(0.0), black_box(y0));
            s.step(&Coupled, &mut t, &mut y, inf).unwrap();
            y
        })
    });
    g.bench_function("coupled_handwritten_rk4_step_independent", |b| {
        let y0 = SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5);
        let h = 1e-3;
        b.iter(|| {
            let (t, y) = (black_box(0.0), black_box(y0));
            handwritten_rk4(t, &y, h)
        })
    });
    // Reference: RK4 written out by hand for this system (no tableau, no checks, no cache).
    g.bench_function("coupled_handwritten_rk4_step", |b| {
        let (mut t, mut y) = (0.0, SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5));
        let h = 1e-3;
        b.iter(|| {
            let y = black_box(&mut y);
            *y = handwritten_rk4(t, y, h);
            t += h;
        })
    });
    g.bench_function("coupled_contract_rk4_step", |b| {
        let mut s = ContractRk4 {
            h: 1e-3,
            ..ContractRk4::default()
        };
        let (mut t, mut y) = (0.0, SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5));
        b.iter(|| {
            s.step(&mut t, black_box(&mut y), inf).unwrap();
        })
    });
    g.bench_function("coupled_contract_rk4_step_independent", |b| {
        let mut s = ContractRk4 {
            h: 1e-3,
            ..ContractRk4::default()
        };
        let y0 = SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5);
        b.iter(|| {
            let (mut t, mut y) = (black_box(0.0), black_box(y0));
            s.step(&mut t, &mut y, inf).unwrap();
            y
        })
    });
    g.bench_function("coupled_4_rhs_calls", |b| {
        let y = SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5);
        let mut d = SVector::zeros();
        b.iter(|| {
            for _ in 0..4 {
                Coupled.rhs(0.0, black_box(&y), black_box(&mut d)).unwrap();
            }
        })
    });
    // The same four calls chained the way RK4 chains its stages (each input built from the
    // previous output by one axpy): the latency floor of any RK4 step on this RHS.
    g.bench_function("coupled_4_chained_rhs_calls", |b| {
        let y = SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5);
        let mut d = SVector::zeros();
        b.iter(|| {
            let y = black_box(&y);
            let mut yi = *y;
            for _ in 0..4 {
                Coupled.rhs(0.0, &yi, &mut d).unwrap();
                yi = y + d * 5e-4;
            }
            yi
        })
    });
    // Arenstorf (expensive RHS, powf).
    g.bench_function("arenstorf_rk4_step", |b| {
        let mut s = ExplicitRk::rk4(1e-5).unwrap();
        let (mut t, mut y) = (0.0, y0());
        b.iter(|| {
            if t > 1.0 {
                (t, y) = (0.0, y0());
            }
            s.step(&Ours, &mut t, black_box(&mut y), inf).unwrap();
        })
    });
    g.bench_function("arenstorf_4_rhs_calls", |b| {
        let y = y0();
        let mut d = SVector::zeros();
        b.iter(|| {
            for _ in 0..4 {
                Ours.rhs(0.0, black_box(&y), black_box(&mut d)).unwrap();
            }
        })
    });
    g.finish();
}

fn sample_and_hold(c: &mut Criterion) {
    // 60 s at h = 1 ms through the driver, one call per 20 ms controller interval (3000 calls,
    // 60 000 steps, each call resets the derivative cache as a changed input requires).
    let mut g = c.benchmark_group("driver_60s");
    g.sample_size(10);
    g.bench_function("rk4_1ms_50hz_calls", |b| {
        b.iter(|| {
            let mut s = ExplicitRk::rk4(1e-3).unwrap();
            let (mut t, mut y) = (0.0, black_box(SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5)));
            for k in 1..=3000 {
                let t_next = f64::from(k) * 0.02;
                t = integrate(
                    &mut s,
                    &Coupled,
                    t,
                    &mut y,
                    t_next,
                    &Options::new(),
                    &mut (),
                    &(),
                )
                .unwrap()
                .t;
            }
            y
        })
    });
    g.bench_function("dopri5_1e-8_50hz_calls", |b| {
        b.iter(|| {
            let mut s = Dopri5::new(Tolerances::new(1e-8, 1e-8).unwrap());
            let (mut t, mut y) = (0.0, black_box(SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.5)));
            for k in 1..=3000 {
                let t_next = f64::from(k) * 0.02;
                t = integrate(
                    &mut s,
                    &Coupled,
                    t,
                    &mut y,
                    t_next,
                    &Options::new(),
                    &mut (),
                    &(),
                )
                .unwrap()
                .t;
            }
            y
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    dopri5_vs_ode_solvers,
    rk4_overhead,
    sample_and_hold
);
criterion_main!(benches);
