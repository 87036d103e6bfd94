//! Sensor models against their statistics, timing and determinism.
//!
//! Statistical tolerances: over `n` seeded samples the sample mean must lie within
//! `4.5 σ/√n` of the bias (CLT; two-sided p ≈ 7·10⁻⁶ for a fresh seed) and the sample variance
//! within `4.5 σ² √(2/(n−1))` of `σ²` (the normal approximation of `σ² χ²(n−1)/(n−1)`). The runs
//! are seeded, so each check is deterministic; the tolerance says how unlucky a seed would have
//! to be to fail.

use nalgebra::Vector3;
use proptest::prelude::*;
use ttas::frames::PointMotion;
use ttas::sensors::*;
use ttas::ship::ShipMotion;
use ttas::swing::SwingState;

const Z: f64 = 4.5;

fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, v)
}

fn assert_stats(x: &[f64], mean: f64, var: f64, what: &str) {
    let n = x.len() as f64;
    let (m, v) = mean_var(x);
    let tol_m = Z * (var / n).sqrt();
    let tol_v = Z * var * (2.0 / (n - 1.0)).sqrt();
    assert!(
        (m - mean).abs() <= tol_m,
        "{what}: mean {m} vs {mean} ± {tol_m}"
    );
    assert!(
        (v - var).abs() <= tol_v,
        "{what}: variance {v} vs {var} ± {tol_v}"
    );
}

#[test]
fn noise_source_is_deterministic_and_pinned() {
    let mut a = NoiseSource::new(42);
    let mut b = NoiseSource::new(42);
    let xs: Vec<f64> = (0..1000).map(|_| a.normal()).collect();
    let ys: Vec<f64> = (0..1000).map(|_| b.normal()).collect();
    assert_eq!(
        xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        ys.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    let mut c = NoiseSource::new(43);
    assert_ne!(xs[0], c.normal());
    // Pinned values: the same on every platform (integer ops, IEEE + − × ÷ √ and the module's
    // own ln). A change here changes every seeded result of the crate.
    let mut p = NoiseSource::new(0);
    let first: Vec<u64> = (0..4).map(|_| p.normal().to_bits()).collect();
    assert_eq!(first, PINNED_SEED0, "first normals for seed 0: {first:#x?}");
}

/// First four N(0,1) deviates of `NoiseSource::new(0)`, as bits (recorded on x86_64 Linux).
const PINNED_SEED0: [u64; 4] = [
    0x3fe3_23a8_2a4b_c9e5,
    0x3ff7_6a54_f2c0_effa,
    0xbfec_a445_408b_789c,
    0xbfc8_1270_d2dd_bad6,
];

#[test]
fn standard_normal_statistics() {
    let mut n = NoiseSource::new(2026);
    let x: Vec<f64> = (0..400_000).map(|_| n.normal()).collect();
    assert_stats(&x, 0.0, 1.0, "N(0,1)");
    // Fourth moment 3 (kurtosis of the normal): sd of the sample 4th moment is √(96/n).
    let m4 = x.iter().map(|v| v.powi(4)).sum::<f64>() / x.len() as f64;
    assert!(
        (m4 - 3.0).abs() < Z * (96.0 / x.len() as f64).sqrt(),
        "m4 = {m4}"
    );
    // Uniforms: mean 1/2, variance 1/12.
    let u: Vec<f64> = (0..400_000).map(|_| n.uniform()).collect();
    assert_stats(&u, 0.5, 1.0 / 12.0, "U(0,1)");
}

#[test]
fn channel_mean_is_bias_and_variance_is_sigma_squared() {
    let spec = ChannelSpec::new(0.3_f64, 0.7, 0.0).unwrap();
    let mut n = NoiseSource::new(5);
    let x = 1.234;
    let e: Vec<f64> = (0..200_000).map(|_| spec.apply(x, &mut n) - x).collect();
    assert_stats(&e, 0.7, 0.09, "channel");
}

#[test]
fn quantisation_step_is_exact() {
    let q = 0.01_f64;
    let spec = ChannelSpec::new(0.05, 0.0, q).unwrap();
    let mut n = NoiseSource::new(9);
    let x = 0.123_456;
    let ys: Vec<f64> = (0..100_000).map(|_| spec.apply(x, &mut n)).collect();
    for &y in &ys {
        // Every output is an integer number of steps, bit for bit.
        assert_eq!(((y / q).round() * q).to_bits(), y.to_bits());
    }
    // Quantised noise: mean ≈ x (σ ≫ q dithers), variance σ² + q²/12.
    assert_stats(&ys, x, spec.variance(), "quantised");
    // Noise-free: exactly round(x/q)·q.
    let clean = ChannelSpec::new(0.0, 0.0, q).unwrap();
    for k in 0..1000 {
        let x = -5.0 + 0.013_7 * k as f64;
        assert_eq!(clean.apply(x, &mut n), (x / q).round() * q);
    }
}

#[test]
fn latency_is_exactly_n_samples_and_capacity_is_checked() {
    for lat in 0..=LATENCY_CAPACITY {
        let timing = Timing::new(100.0_f64, lat).unwrap();
        let mut s: Sensor<f64, 1> = Sensor::new([ChannelSpec::perfect()], timing, 0).unwrap();
        for k in 0..60_usize {
            let t = k as f64 * 0.01;
            let out = s.sample(t, &[k as f64]);
            if k < lat {
                assert_eq!(out, None, "lat {lat}, k {k}");
            } else {
                let o = out.unwrap();
                assert_eq!(o.values, [(k - lat) as f64], "lat {lat}, k {k}");
                assert_eq!(o.t, (k - lat) as f64 * 0.01);
            }
        }
    }
    let too_long = Timing::new(100.0_f64, LATENCY_CAPACITY + 1).unwrap();
    let err = Sensor::<f64, 1>::new([ChannelSpec::perfect()], too_long, 0).unwrap_err();
    assert_eq!(
        err,
        ttas::ParamError::OutOfRange {
            field: "latency_samples",
            value: (LATENCY_CAPACITY + 1) as f64,
            min: 0.0,
            max: LATENCY_CAPACITY as f64
        }
    );
    // Seconds round to the nearest sample of the sensor's own clock.
    assert_eq!(
        Timing::from_latency_seconds(50.0_f64, 0.029)
            .unwrap()
            .latency_samples(),
        1
    );
    assert_eq!(
        Timing::from_latency_seconds(50.0_f64, 0.031)
            .unwrap()
            .latency_samples(),
        2
    );
    assert!(Timing::from_latency_seconds(50.0_f64, -0.01).is_err());
}

#[test]
fn sensors_sample_at_their_own_rate() {
    // A 25 Hz sensor polled at 100 Hz gives every 4th call; a 100 Hz one polled at 30 Hz gives
    // one sample per call (it cannot sample between calls).
    let mut s: Sensor<f64, 1> =
        Sensor::new([ChannelSpec::perfect()], Timing::new(25.0, 0).unwrap(), 0).unwrap();
    let hits: Vec<usize> = (0..1000)
        .filter(|&k| s.sample(k as f64 * 0.01, &[0.0]).is_some())
        .collect();
    assert_eq!(hits.len(), 250);
    assert!(hits.iter().all(|k| k % 4 == 0));
    let mut fast: Sensor<f64, 1> =
        Sensor::new([ChannelSpec::perfect()], Timing::new(100.0, 0).unwrap(), 0).unwrap();
    let n = (0..300)
        .filter(|&k| fast.sample(k as f64 / 30.0, &[0.0]).is_some())
        .count();
    assert_eq!(n, 300);
}

fn truth_sample(k: u32) -> Truth<f64> {
    let t = k as f64 * 0.01;
    let mut ship = ShipMotion::sine_xy(0.05, 0.1, 1.1, t);
    ship.translation = PointMotion {
        position: Vector3::new(0.1, -0.2, 0.3 * t.sin()),
        velocity: Vector3::new(0.0, 0.0, 0.3 * t.cos()),
        acceleration: Vector3::new(-0.0, 0.0, -0.3 * t.sin()),
    };
    Truth {
        t,
        ship,
        swing: SwingState::new(0.1 * t.sin(), -0.0, 0.2 * t.cos(), 1e-310),
        line_lengths: [1.2, 1.0 + 0.01 * t, 1.1, 1.1],
        line_rates: [0.0, 0.01, -0.0, 5e-324],
        tensions: [245.0 + t, 20.0, 21.0, 1e300],
    }
}

#[test]
fn perfect_suite_is_the_identity_bit_for_bit() {
    let mut suite = SensorSuite::<f64>::perfect()
        .with_mru_point(Vector3::new(0.3, -0.2, 1.5))
        .unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for k in 0..500 {
        let truth = truth_sample(k);
        let r = suite.sample(truth.t, &truth).expect("perfect: every call");
        assert!(r.fresh.mru && r.fresh.encoders && r.fresh.load_cells && r.fresh.rope_angle);
        let mru = r.mru.unwrap();
        let acc = truth
            .ship
            .frame()
            .carry(&PointMotion::at_rest(Vector3::new(0.3, -0.2, 1.5)))
            .acceleration;
        assert_eq!(mru.t.to_bits(), truth.t.to_bits());
        assert_eq!(
            bits(&[
                mru.angle[0],
                mru.angle[1],
                mru.angle_rate[0],
                mru.angle_rate[1]
            ]),
            bits(&[
                truth.ship.angle.x,
                truth.ship.angle.y,
                truth.ship.angle_rate.x,
                truth.ship.angle_rate.y
            ])
        );
        assert_eq!(bits(mru.acceleration.as_slice()), bits(acc.as_slice()));
        let enc = r.encoders.unwrap();
        assert_eq!(bits(&enc.lengths), bits(&truth.line_lengths));
        assert_eq!(bits(&enc.speeds.unwrap()), bits(&truth.line_rates));
        let lc = r.load_cells.unwrap();
        assert_eq!(
            bits(&[lc.hoist, lc.taglines[0], lc.taglines[1], lc.taglines[2]]),
            bits(&truth.tensions)
        );
        let ra = r.rope_angle.unwrap();
        assert_eq!(
            bits(&[ra.theta, ra.psi]),
            bits(&[truth.swing[0], truth.swing[1]])
        );
    }
    // f32 as well.
    let mut s32 = SensorSuite::<f32>::perfect();
    let mut t32 = Truth::<f32>::at_rest(1.2, 245.0);
    t32.line_lengths[2] = -0.0;
    let r = s32.sample(0.0, &t32).unwrap();
    assert_eq!(
        r.encoders.unwrap().lengths[2].to_bits(),
        (-0.0_f32).to_bits()
    );
}

/// Every channel of the typical suite: mean = bias (0) and variance = σ² + q²/12 of its spec
/// (the tolerance of the module docs), and the sample counts of each sensor's rate and latency.
#[test]
fn typical_suite_matches_its_stated_figures() {
    let mut suite = SensorSuite::<f64>::typical(77);
    let truth = Truth::at_rest(1.2, 245.0);
    // ch[i]: errors of channel i, in the order of `names`.
    let names = [
        "MRU angle x",
        "MRU angle y",
        "MRU rate x",
        "MRU rate y",
        "MRU acc x",
        "MRU acc y",
        "MRU acc z",
        "encoder l",
        "encoder L1",
        "encoder L2",
        "encoder L3",
        "encoder speed l",
        "encoder speed L3",
        "load cell hoist",
        "load cell T1",
        "load cell T3",
        "rope θ",
        "rope ψ",
    ];
    let mut ch: Vec<Vec<f64>> = vec![vec![]; names.len()];
    let n_calls = 400_000;
    for k in 0..n_calls {
        let t = k as f64 * 0.005;
        let Some(r) = suite.sample(t, &truth) else {
            continue;
        };
        if r.fresh.mru {
            let m = r.mru.unwrap();
            let v = [m.angle[0], m.angle[1], m.angle_rate[0], m.angle_rate[1]];
            for (i, x) in v.iter().chain(m.acceleration.iter()).enumerate() {
                ch[i].push(*x);
            }
        }
        if r.fresh.encoders {
            let e = r.encoders.unwrap();
            for i in 0..4 {
                ch[7 + i].push(e.lengths[i] - truth.line_lengths[i]);
            }
            let s = e.speeds.unwrap();
            ch[11].push(s[0]);
            ch[12].push(s[3]);
        }
        if r.fresh.load_cells {
            let l = r.load_cells.unwrap();
            ch[13].push(l.hoist - 245.0);
            ch[14].push(l.taglines[0]);
            ch[15].push(l.taglines[2]);
        }
        if r.fresh.rope_angle {
            let a = r.rope_angle.unwrap();
            ch[16].push(a.theta);
            ch[17].push(a.psi);
        }
    }
    let s = &suite;
    let mru = s.mru().spec();
    let speed = s.encoders().speed_spec().unwrap();
    let specs = [
        mru.angle,
        mru.angle,
        mru.angle_rate,
        mru.angle_rate,
        mru.acceleration,
        mru.acceleration,
        mru.acceleration,
        s.encoders().length_spec(),
        s.encoders().length_spec(),
        s.encoders().length_spec(),
        s.encoders().length_spec(),
        speed,
        speed,
        s.load_cells().hoist_spec(),
        s.load_cells().tagline_spec(),
        s.load_cells().tagline_spec(),
        s.rope_angle().unwrap().spec(),
        s.rope_angle().unwrap().spec(),
    ];
    // 100 Hz sensors at 200 Hz calls: n/2 samples less their latency, 50 Hz: n/4 less 2.
    assert_eq!(ch[0].len(), n_calls / 2 - 1);
    assert_eq!(ch[7].len(), n_calls / 2);
    assert_eq!(ch[13].len(), n_calls / 2 - 1);
    assert_eq!(ch[16].len(), n_calls / 4 - 2);
    for ((x, spec), name) in ch.iter().zip(specs).zip(names) {
        // Tagline tensions of 0 N quantise around 0: still σ² + q²/12 (σ ≫ q).
        assert_stats(x, spec.bias(), spec.variance(), name);
    }
}

#[test]
fn suites_with_the_same_seed_give_the_same_readings() {
    let run = |seed| {
        let mut s = SensorSuite::<f64>::typical(seed);
        (0..2000)
            .filter_map(|k| {
                let truth = truth_sample(k);
                s.sample(truth.t, &truth)
            })
            .collect::<Vec<_>>()
    };
    let a = run(11);
    assert_eq!(a, run(11));
    assert_ne!(a, run(12));
    assert!(!a.is_empty());
}

proptest! {
    /// No truth value panics a sensor; an output is flagged valid exactly when all its values
    /// are finite.
    #[test]
    fn sensors_never_panic_and_flag_non_finite(
        vals in prop::collection::vec(prop_oneof![
            any::<f64>(), Just(f64::NAN), Just(f64::INFINITY), Just(0.0), Just(1e308), Just(-1e308)
        ], 24),
        t in prop_oneof![0.0..1e6_f64, Just(f64::NAN), Just(f64::INFINITY), Just(-1.0), Just(1e300)],
    ) {
        let mut suite = SensorSuite::<f64>::typical(3);
        let mut truth = Truth::at_rest(1.2, 245.0);
        truth.ship.angle = Vector3::new(vals[0], vals[1], vals[2]);
        truth.ship.angle_rate = Vector3::new(vals[3], vals[4], vals[5]);
        truth.ship.angle_acc = Vector3::new(vals[6], vals[7], vals[8]);
        truth.ship.translation.acceleration = Vector3::new(vals[9], vals[10], vals[11]);
        truth.swing = SwingState::new(vals[12], vals[13], vals[14], vals[15]);
        truth.line_lengths = [vals[16], vals[17], vals[18], vals[19]];
        truth.tensions = [vals[20], vals[21], vals[22], vals[23]];
        for k in 0..4 {
            if let Some(r) = suite.sample(t + k as f64 * 0.01, &truth) {
                if let Some(m) = r.mru {
                    let fin = m.angle.iter().chain(m.angle_rate.iter()).chain(m.acceleration.iter())
                        .all(|x| x.is_finite());
                    prop_assert_eq!(m.valid, fin);
                }
                if let Some(e) = r.encoders {
                    prop_assert_eq!(e.valid, e.lengths.iter().chain(e.speeds.unwrap().iter()).all(|x| x.is_finite()));
                }
                if let Some(l) = r.load_cells {
                    prop_assert_eq!(l.valid, l.hoist.is_finite() && l.taglines.iter().all(|x| x.is_finite()));
                }
            }
        }
    }
}

// ---- per-channel errors ------------------------------------------------------------------

/// Sample lag-1 autocorrelation.
fn lag1(x: &[f64]) -> f64 {
    let (m, v) = mean_var(x);
    let n = x.len() as f64;
    x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / ((n - 1.0) * v)
}

/// Scale-factor error and bias of one channel: mean `(1 + s)x + b`, variance `σ²`; a channel
/// replaced on a sensor leaves the others as built.
#[test]
fn scale_and_bias_per_channel_statistics() {
    let c = ChannelSpec::new(0.1_f64, 0.3, 0.0)
        .unwrap()
        .with_scale(0.05)
        .unwrap();
    let mut s = Sensor::<f64, 2>::new([ChannelSpec::perfect(); 2], Timing::every_call(), 8)
        .unwrap()
        .with_channel(1, c)
        .unwrap();
    let x = [2.0, 2.0];
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for k in 0..100_000 {
        let r = s.sample(k as f64 * 0.01, &x).unwrap();
        a.push(r.values[0]);
        b.push(r.values[1]);
    }
    assert!(
        a.iter().all(|&v| v == 2.0),
        "the untouched channel is exact"
    );
    assert_stats(&b, 1.05 * 2.0 + 0.3, 0.01, "scaled, biased channel");
    assert!(matches!(
        ChannelSpec::<f64>::perfect().with_scale(-1.5),
        Err(ttas::ParamError::OutOfRange { field: "scale", .. })
    ));
}

/// Coloured noise from a density and bandwidth: stationary from the first sample, mean 0,
/// variance `N² B`, lag-1 correlation `exp(−4 B Δt)`. Tolerances for an AR(1) sequence of
/// correlation `a` over `n` samples: the mean's standard error is `σ √((1+a)/((1−a) n))`, the
/// sample variance's `σ² √(2(1+a²)/((1−a²) n))`, the lag-1 estimate's `√((1−a²)/n)` (Bartlett).
#[test]
fn coloured_noise_matches_density_bandwidth_and_correlation() {
    let (density, b, rate) = (0.02_f64, 5.0, 100.0);
    let spec = ChannelSpec::<f64>::perfect()
        .with_noise_density(density, b)
        .unwrap();
    let var = density * density * b;
    assert!((spec.variance() - var).abs() < 1e-18);
    let a = (-4.0 * b / rate).exp();
    assert!((spec.correlation(1.0 / rate) - a).abs() < 1e-15);
    let n = 200_000;
    let mut s = Sensor::<f64, 1, 1>::new([spec], Timing::new(rate, 0).unwrap(), 21).unwrap();
    let x: Vec<f64> = (0..n)
        .map(|k| s.sample(k as f64 / rate, &[0.0]).unwrap().values[0])
        .collect();
    let nf = n as f64;
    let (m, v) = mean_var(&x);
    let tol_m = Z * (var * (1.0 + a) / ((1.0 - a) * nf)).sqrt();
    let tol_v = Z * var * (2.0 * (1.0 + a * a) / ((1.0 - a * a) * nf)).sqrt();
    assert!(m.abs() <= tol_m, "mean {m} ± {tol_m}");
    assert!((v - var).abs() <= tol_v, "variance {v} vs {var} ± {tol_v}");
    let r = lag1(&x);
    let tol_r = Z * ((1.0 - a * a) / nf).sqrt();
    assert!((r - a).abs() <= tol_r, "lag-1 {r} vs {a} ± {tol_r}");
    // Stationary from the first sample: across 4000 restarts the first sample has variance σ².
    let firsts: Vec<f64> = (0..4000)
        .map(|seed| {
            let mut s =
                Sensor::<f64, 1, 1>::new([spec], Timing::new(rate, 0).unwrap(), seed).unwrap();
            s.sample(0.0, &[0.0]).unwrap().values[0]
        })
        .collect();
    assert_stats(&firsts, 0.0, var, "first sample");
}

/// Irregular sample instants: the correlation of consecutive samples is `exp(−4 B Δt)` for
/// the actual `Δt` (the exact discretisation), here alternating 10 ms and 40 ms gaps.
#[test]
fn coloured_noise_follows_the_actual_sample_gaps() {
    let b = 5.0_f64;
    let spec = ChannelSpec::new(1.0, 0.0, 0.0)
        .unwrap()
        .with_bandwidth(b)
        .unwrap();
    let mut s = Sensor::<f64, 1, 1>::new([spec], Timing::every_call(), 3).unwrap();
    let mut t = 0.0;
    let mut prev = s.sample(t, &[0.0]).unwrap().values[0];
    let (mut short, mut long) = (Vec::new(), Vec::new());
    for k in 0..100_000 {
        let dt = if k % 2 == 0 { 0.01 } else { 0.04 };
        t += dt;
        let y = s.sample(t, &[0.0]).unwrap().values[0];
        if k % 2 == 0 {
            short.push(prev * y);
        } else {
            long.push(prev * y);
        }
        prev = y;
    }
    for (products, dt) in [(short, 0.01), (long, 0.04)] {
        let a = (-4.0 * b * dt).exp();
        let (m, _) = mean_var(&products);
        // E[xy] = a, Var[xy] = 1 + a² for unit jointly normal x, y; the products are
        // correlated across pairs: allow twice the i.i.d. standard error.
        let tol = 2.0 * Z * ((1.0 + a * a) / products.len() as f64).sqrt();
        assert!((m - a).abs() <= tol, "Δt {dt}: E[n n'] {m} vs {a} ± {tol}");
    }
}

/// One stream per channel: channel `k` draws `NoiseSource::new(seed).fork(k)`, bit for bit,
/// whatever the other channels are; the channels are uncorrelated (`|r| ≤ 4.5/√n`).
#[test]
fn channel_streams_are_derived_from_the_seed_and_independent() {
    let unit = ChannelSpec::new(1.0_f64, 0.0, 0.0).unwrap();
    let seed = 77;
    let mut s = Sensor::<f64, 3>::new(
        [unit, ChannelSpec::perfect(), unit],
        Timing::every_call(),
        seed,
    )
    .unwrap()
    .with_channel_streams();
    let root = NoiseSource::new(seed);
    let (mut n0, mut n2) = (root.fork(0), root.fork(2));
    let n = 100_000;
    let (mut a, mut c) = (Vec::new(), Vec::new());
    for k in 0..n {
        let r = s.sample(k as f64, &[0.0; 3]).unwrap();
        assert_eq!(r.values[0].to_bits(), n0.normal().to_bits());
        assert_eq!(r.values[1], 0.0);
        assert_eq!(r.values[2].to_bits(), n2.normal().to_bits());
        a.push(r.values[0]);
        c.push(r.values[2]);
    }
    let corr = a.iter().zip(&c).map(|(x, y)| x * y).sum::<f64>() / n as f64;
    assert!(
        corr.abs() <= Z / (n as f64).sqrt(),
        "cross-correlation {corr}"
    );
    // After a reset the same sequence again.
    s.reset();
    assert_eq!(s.sample(0.0, &[0.0; 3]).unwrap().values[0], a[0]);
}

/// The MRU's per-axis bias and scale, and its mounting rotation, against the formulas.
#[test]
fn mru_per_axis_errors_and_misalignment() {
    let p = ChannelSpec::<f64>::perfect();
    let d = Vector3::new(0.01, -0.02, 0.03);
    let mut m = Mru::new(MruSpec::perfect(), Timing::every_call(), 0)
        .unwrap()
        .with_channel(MruChannel::AngleX, p.with_bias(0.005).unwrap())
        .with_channel(MruChannel::RateY, p.with_scale(0.1).unwrap())
        .with_misalignment(d)
        .unwrap();
    let mut aligned = Mru::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    assert!(m.with_misalignment(Vector3::new(0.2, 0.0, 0.0)).is_err());
    for k in 0..50 {
        let t = 0.137 * k as f64;
        let mut ship = ShipMotion::sine_xy(0.05, 0.08, 0.9, t);
        ship.translation.acceleration = Vector3::new(0.3, -0.2, 0.5);
        let (r, o) = (
            m.sample(t, &ship).unwrap(),
            aligned.sample(t, &ship).unwrap(),
        );
        let (tx, ty) = (o.angle[0], o.angle[1]);
        assert!((r.angle[0] - (tx + d.x + d.z * ty + 0.005)).abs() < 1e-15);
        assert!((r.angle[1] - (ty + d.y - d.z * tx)).abs() < 1e-15);
        let w = Vector3::new(o.angle_rate[0], o.angle_rate[1], 0.0);
        let w = w - d.cross(&w);
        assert!((r.angle_rate[0] - w.x).abs() < 1e-15);
        assert!((r.angle_rate[1] - 1.1 * w.y).abs() < 1e-15);
        let acc = o.acceleration - d.cross(&o.acceleration);
        assert!((r.acceleration - acc).norm() < 1e-14);
    }
}

/// Per-line encoder zero offset and scale, per-cell load-cell gain and offset, on the typical
/// suite's figures: the mean of `reading − truth` is `offset + scale·truth` on each channel and
/// the variance the channel's `σ² + q²/12`; the other channels keep a zero mean.
#[test]
#[allow(clippy::needless_range_loop)] // four channels by index, as the readings name them
fn encoder_and_load_cell_per_channel_errors_statistics() {
    let suite = SensorSuite::<f64>::typical(9).with_channel_streams();
    let l0 = suite.encoders().line_specs()[0].with_bias(-0.005).unwrap();
    let l2 = suite.encoders().line_specs()[2].with_scale(0.01).unwrap();
    let c1 = suite.load_cells().cell_specs()[1]
        .with_scale(-0.05)
        .unwrap();
    let c0 = suite.load_cells().cell_specs()[0].with_bias(2.0).unwrap();
    let enc = suite
        .encoders()
        .with_line_length(0, l0)
        .unwrap()
        .with_line_length(2, l2)
        .unwrap();
    let lc = suite
        .load_cells()
        .with_cell(1, c1)
        .unwrap()
        .with_cell(0, c0)
        .unwrap();
    let mut suite = suite.with_encoders(enc).with_load_cells(lc);
    let mut truth = Truth::at_rest(1.2, 245.0);
    truth.line_lengths = [1.2, 1.0, 1.3, 1.1];
    truth.tensions = [245.0, 60.0, 40.0, 30.0];
    let mut e = vec![Vec::new(); 4];
    let mut f = vec![Vec::new(); 4];
    for k in 0..40_000 {
        let t = k as f64 * 0.01;
        if let Some(r) = suite.sample(t, &truth) {
            if r.fresh.encoders {
                let en = r.encoders.unwrap();
                for i in 0..4 {
                    e[i].push(en.lengths[i] - truth.line_lengths[i]);
                }
            }
            if r.fresh.load_cells {
                let c = r.load_cells.unwrap();
                f[0].push(c.hoist - truth.tensions[0]);
                for i in 0..3 {
                    f[i + 1].push(c.taglines[i] - truth.tensions[i + 1]);
                }
            }
        }
    }
    let specs = suite.encoders().line_specs();
    for i in 0..4 {
        let mean = specs[i].bias() + specs[i].scale() * truth.line_lengths[i];
        assert_stats(&e[i], mean, specs[i].variance(), &format!("line {i}"));
    }
    let specs = *suite.load_cells().cell_specs();
    for i in 0..4 {
        let mean = specs[i].bias() + specs[i].scale() * truth.tensions[i];
        assert_stats(&f[i], mean, specs[i].variance(), &format!("cell {i}"));
    }
    assert_eq!((specs[0].bias(), specs[1].scale()), (2.0, -0.05));
}

/// `exp_neg` against the platform's `exp` (relative 2e-15) and its limits.
#[test]
fn portable_exp_is_accurate() {
    let mut x: f64 = 0.0;
    while x < 740.0 {
        let want = (-x).exp();
        assert!(
            (exp_neg(x) - want).abs() <= 2e-15 * want,
            "x = {x}: {} vs {want}",
            exp_neg(x)
        );
        x += 0.0137 + x * 0.01;
    }
    assert_eq!(
        (exp_neg(0.0), exp_neg(-3.0), exp_neg(800.0)),
        (1.0, 1.0, 0.0)
    );
    assert!(exp_neg(f64::NAN).is_nan());
}

/// The plant description of the `[sensors]` key tests: Condition 1, l = 1.2 m, the tracking law
/// on the typical suite.
#[cfg(feature = "serde")]
const TYPICAL_BASE: &str =
    "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
    [ship]\nkind = \"sine\"\ncondition = 1\n[controller]\nkind = \"tracking\"\n\
    [sensors]\nsuite = \"typical\"\n";

/// [`TYPICAL_BASE`] with `extra` appended, built; a refusal as its key alone (a `SpecError` is
/// large for a test's `Err`).
#[cfg(feature = "serde")]
fn build(extra: &str) -> Result<ttas::spec::Built, String> {
    let spec: ttas::spec::PlantSpec = toml::from_str(&format!("{TYPICAL_BASE}{extra}")).unwrap();
    spec.build_in_memory().map_err(|e| e.key().to_string())
}

/// The `[sensors]` error keys build the suite they describe, and a refused value names its key.
#[cfg(feature = "serde")]
#[test]
fn sensors_error_keys_build_and_name_the_key() {
    let built = build(
        "streams = \"per_channel\"\nnoise_factor = 2.0\n\
         [sensors.mru]\nangle_bias_deg = [0.5, -0.25]\nmisalignment_deg = [0, 0, 1]\nbandwidth_hz = 20\n\
         [sensors.encoders]\noffset_m = [-0.005, 0, 0.003, 0]\nscale = [0, 0.01, 0, 0]\n\
         [sensors.load_cells]\ngain_error = [0.05, -0.05, 0, 0]\noffset_n = [1, 0, 0, 0]\n",
    )
    .unwrap();
    let (suite, _) = *built.config.sensing().suite().unwrap();
    let typ = SensorSuite::<f64>::typical(1);
    let deg = core::f64::consts::PI / 180.0;
    let m = suite.mru().channel_specs();
    assert_eq!(m[0].bias(), 0.5 * deg);
    assert_eq!(m[1].bias(), -0.25 * deg);
    assert_eq!(m[0].sigma(), 2.0 * typ.mru().channel_specs()[0].sigma());
    assert_eq!(m[4].bandwidth_hz(), Some(20.0));
    assert_eq!(suite.mru().misalignment().z, deg);
    let e = suite.encoders().line_specs();
    assert_eq!(
        (e[0].bias(), e[2].bias(), e[1].scale()),
        (-0.005, 0.003, 0.01)
    );
    let c = suite.load_cells().cell_specs();
    assert_eq!(
        (c[0].scale(), c[1].scale(), c[0].bias()),
        (0.05, -0.05, 1.0)
    );
    // Without keys: the typical suite exactly.
    let plain = build("").unwrap();
    let p = plain.config.sensing().suite().unwrap().0;
    assert_eq!(p.mru().channel_specs(), typ.mru().channel_specs());
    assert_eq!(p.mru().misalignment(), Vector3::zeros());
    assert_eq!(p.encoders().line_specs(), typ.encoders().line_specs());
    assert_eq!(p.load_cells().cell_specs(), typ.load_cells().cell_specs());
    for (extra, key) in [
        (
            "[sensors.mru]\nangle_bias_deg = [1e300, 0]",
            "sensors.mru.angle_bias_deg",
        ),
        (
            "[sensors.mru]\nrate_scale = [0, 2]",
            "sensors.mru.rate_scale",
        ),
        (
            "[sensors.mru]\nmisalignment_deg = [0, 10, 0]",
            "sensors.mru.misalignment_deg",
        ),
        (
            "[sensors.mru]\nbandwidth_hz = 0",
            "sensors.mru.bandwidth_hz",
        ),
        (
            "[sensors.encoders]\noffset_m = [0, nan, 0, 0]",
            "sensors.encoders.offset_m",
        ),
        (
            "[sensors.encoders]\nscale = [0, 0, -3, 0]",
            "sensors.encoders.scale",
        ),
        (
            "[sensors.load_cells]\ngain_error = [1.5, 0, 0, 0]",
            "sensors.load_cells.gain_error",
        ),
        (
            "[sensors.load_cells]\noffset_n = [0, 0, 0, inf]",
            "sensors.load_cells.offset_n",
        ),
        ("noise_factor = -1", "sensors.noise_factor"),
    ] {
        assert_eq!(build(extra).unwrap_err(), key, "{extra}");
    }
    // Refused with the perfect suite, naming the key.
    let spec: ttas::spec::PlantSpec =
        toml::from_str(&TYPICAL_BASE.replace("typical", "perfect")).unwrap();
    assert!(spec.build_in_memory().is_ok());
    let spec: ttas::spec::PlantSpec = toml::from_str(&format!(
        "{}[sensors.load_cells]\noffset_n = [1, 0, 0, 0]\n",
        TYPICAL_BASE.replace("typical", "perfect")
    ))
    .unwrap();
    assert_eq!(
        spec.build_in_memory().unwrap_err().key().to_string(),
        "sensors.load_cells"
    );
}

/// `[sensors.mru|encoders|load_cells] latency_s, jitter_s` put the sensor on its own clock (the
/// rest of its model kept), `[sensors] bias_estimation` turns on the angle-offset estimate;
/// a refused value names its key, and the keys are refused with the perfect suite.
#[cfg(feature = "serde")]
#[test]
fn sensors_timing_and_bias_keys_build_and_name_the_key() {
    use ttas::estimation::BiasSettings;
    let built = build(
        "bias_estimation = true\n\
         [sensors.mru]\nlatency_s = 0.012\njitter_s = 0.004\nangle_bias_deg = [0.5, 0]\n\
         [sensors.encoders]\njitter_s = 0.003\n\
         [sensors.load_cells]\nlatency_s = 0.02\n",
    )
    .unwrap();
    let (suite, settings) = *built.config.sensing().suite().unwrap();
    let typ = SensorSuite::<f64>::typical(1);
    let (m, e, c) = (
        suite.mru().timing(),
        suite.encoders().timing(),
        suite.load_cells().timing(),
    );
    assert_eq!(
        (m.latency_seconds(), m.jitter_s(), m.latency_samples()),
        (0.012, 0.004, 0)
    );
    assert_eq!(m.rate_hz(), typ.mru().timing().rate_hz());
    // The encoders' whole-sample latency kept as the same duration, jitter added.
    let te = typ.encoders().timing();
    assert_eq!(e.jitter_s(), 0.003);
    assert!((e.latency_seconds() - te.latency_seconds()).abs() < 1e-15);
    assert_eq!((c.latency_seconds(), c.jitter_s()), (0.02, 0.0));
    // The error models and seeds are not touched by the clock.
    assert_eq!(suite.mru().channel_specs()[0].bias(), 0.5_f64.to_radians());
    assert_eq!(suite.encoders().line_specs(), typ.encoders().line_specs());
    assert_eq!(
        suite.load_cells().cell_specs(),
        typ.load_cells().cell_specs()
    );
    assert_eq!(suite.mru().seed(), typ.mru().seed());
    assert_eq!(settings.bias_estimation(), Some(BiasSettings::typical()));
    // Without the keys: the suite's clocks and no bias estimation.
    let (plain, ps) = *build("").unwrap().config.sensing().suite().unwrap();
    assert_eq!(plain.mru().timing(), typ.mru().timing());
    assert_eq!(plain.encoders().timing(), typ.encoders().timing());
    assert_eq!(ps.bias_estimation(), None);
    // A run with the keys goes through and differs from the plain one (0.05 s: the MRU read
    // three controller periods late; a latency under one period is read at the same call as
    // the typical one-sample latency, the sensors being sampled at the controller's instants).
    let (a, b) = (
        build("[sensors.mru]\nlatency_s = 0.05\n").unwrap(),
        build("").unwrap(),
    );
    let run = |b: ttas::spec::Built| {
        let (mut plant, mut law) = (b.plant().unwrap(), b.law);
        for _ in 0..60 {
            plant.step_law(&mut law).unwrap();
        }
        plant.state().to_vec()
    };
    let (sa, sb) = (run(a), run(b));
    assert!(sa.iter().all(|x| x.is_finite()));
    assert_ne!(sa, sb);
    for (extra, key) in [
        ("[sensors.mru]\nlatency_s = -0.01", "sensors.mru.latency_s"),
        ("[sensors.mru]\njitter_s = nan", "sensors.mru.jitter_s"),
        (
            "[sensors.encoders]\nlatency_s = 10.0",
            "sensors.encoders.latency_s",
        ),
        (
            "[sensors.load_cells]\njitter_s = 1e9",
            "sensors.load_cells.jitter_s",
        ),
    ] {
        assert_eq!(build(extra).err().as_deref(), Some(key), "{extra}");
    }
    let perfect: ttas::spec::PlantSpec =
        toml::from_str(&TYPICAL_BASE.replace("typical", "perfect").replace(
            "suite = \"perfect\"\n",
            "suite = \"perfect\"\nbias_estimation = true\n",
        ))
        .unwrap();
    assert_eq!(
        perfect
            .build_in_memory()
            .err()
            .map(|e| e.key().to_string())
            .as_deref(),
        Some("sensors.bias_estimation")
    );
}

/// Regression: placing the MRU (`with_mru_point`, which the sensed loop does at the jib head)
/// rebuilt it from its group spec and dropped its per-axis errors and misalignment.
#[test]
fn placing_the_mru_keeps_its_per_axis_errors() {
    let s = SensorSuite::<f64>::typical(2);
    let b = s.mru().channel_specs()[1].with_bias(0.01).unwrap();
    let mru = s
        .mru()
        .with_channel(MruChannel::AngleY, b)
        .with_misalignment(Vector3::new(0.0, 0.0, 0.02))
        .unwrap();
    let placed = s
        .with_mru(mru)
        .with_mru_point(Vector3::new(1.0, 0.5, 2.0))
        .unwrap();
    assert_eq!(placed.mru().channel_specs()[1], b);
    assert_eq!(placed.mru().misalignment().z, 0.02);
    assert_eq!(placed.mru().spec().point, Vector3::new(1.0, 0.5, 2.0));
}
