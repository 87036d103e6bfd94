//! Estimators against the truth: the position fix (exact without noise, covariance consistent
//! with noise), the swing EKF's NEES in its χ² bounds, latency prediction, the mass estimate's
//! convergence, the whole estimator on the crate's swing model, and no-panic proptests.
//!
//! Tolerances are stated beside each check. χ² quantiles use the Wilson–Hilferty
//! approximation (relative error below 1e-3 for the degrees of freedom used here).

use nalgebra::{Matrix2, Matrix3, Matrix4, Matrix4x3, Vector2, Vector3};
use proptest::prelude::*;
use ttas::crane::{Crane, MountedCrane};
use ttas::estimation::*;
use ttas::frames::PointMotion;
use ttas::payload::Payload;
use ttas::sensors::{Encoders, LoadCells, Mru, NoiseSource, SensorSuite, Timing, Truth};
use ttas::ship::{ShipMotion, ShipMotionSource};
use ttas::swing::{rope_basis, HoistProfile, SwingModel, SwingState};

const Z: f64 = 4.5;

/// χ² quantile for probability `p` with `k` degrees of freedom (Wilson–Hilferty).
pub(crate) fn chi2_quantile(p: f64, k: f64) -> f64 {
    // z_p from a rational approximation of the normal quantile (Acklam's, |error| < 1.2e-9).
    let z = normal_quantile(p);
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

fn normal_quantile(p: f64) -> f64 {
    // Bisection on the CDF via erf's series-free complement (good to 1e-10 here).
    let cdf = |x: f64| 0.5 * erfc(-x / std::f64::consts::SQRT_2);
    let (mut lo, mut hi) = (-10.0, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// An irregular-looking ship motion: three incommensurate sines per angle and two in heave,
/// with exact rates and accelerations.
#[derive(Debug, Clone, Copy)]
struct MultiSine;

impl ShipMotionSource<f64> for MultiSine {
    fn ship_motion(&self, t: f64) -> ShipMotion<f64> {
        const X: [(f64, f64, f64); 3] = [(0.035, 0.86, 0.3), (0.02, 1.23, 2.1), (0.012, 0.57, 4.0)];
        const Y: [(f64, f64, f64); 3] = [(0.05, 0.74, 1.2), (0.025, 1.31, 0.4), (0.01, 2.03, 3.3)];
        const H: [(f64, f64, f64); 2] = [(0.08, 1.01, 0.7), (0.04, 1.43, 5.1)];
        let sum = |c: &[(f64, f64, f64)]| {
            c.iter().fold([0.0; 3], |acc, &(a, w, p)| {
                let (s, co) = (w * t + p).sin_cos();
                [acc[0] + a * s, acc[1] + a * w * co, acc[2] - a * w * w * s]
            })
        };
        let (x, y, h) = (sum(&X), sum(&Y), sum(&H));
        let mut ship = ShipMotion::at_rest();
        ship.angle = Vector3::new(x[0], y[0], 0.0);
        ship.angle_rate = Vector3::new(x[1], y[1], 0.0);
        ship.angle_acc = Vector3::new(x[2], y[2], 0.0);
        ship.translation = PointMotion {
            position: Vector3::new(0.0, 0.0, h[0]),
            velocity: Vector3::new(0.0, 0.0, h[1]),
            acceleration: Vector3::new(0.0, 0.0, h[2]),
        };
        ship
    }
}

fn mounted() -> MountedCrane<f64> {
    MountedCrane::new(Crane::paper()).unwrap()
}

/// The paper crane's points D, F, N, S (inertial positions) as the rows the position fix takes.
fn point_rows(ship: &ShipMotion<f64>) -> Matrix4x3<f64> {
    let k = Crane::paper().kinematics(ship);
    Matrix4x3::from_rows(
        &[k.jib_head, k.exits[0], k.exits[1], k.exits[2]].map(|q| q.position.transpose()),
    )
}

fn lengths_to(points: &Matrix4x3<f64>, p: &Vector3<f64>) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| (p - points.row(i).transpose()).norm())
}

#[test]
fn noise_free_fix_is_exact() {
    let fixer = PositionFixer::new([1e-3; 4], 10).unwrap();
    let mut rng = NoiseSource::new(1);
    let mut worst: f64 = 0.0;
    let mut worst_angle: f64 = 0.0;
    for _ in 0..2000 {
        let mut u = |a: f64| a * (2.0 * rng.uniform() - 1.0);
        let ship = ShipMotion::sine_xy(u(0.15), u(0.15), 1.0, 0.7);
        let (theta, psi, l) = (u(0.6), u(0.6), 0.8 + u(0.4) + 0.4);
        let points = point_rows(&ship);
        let d: Vector3<f64> = points.row(0).transpose();
        let p = d + rope_basis(theta, psi).0 * l;
        let fix = fixer.fix(&points, &lengths_to(&points, &p)).unwrap();
        worst = worst.max((fix.position - p).norm());
        worst_angle = worst_angle.max(
            (fix.angles[0] - theta)
                .abs()
                .max((fix.angles[1] - psi).abs()),
        );
    }
    println!("noise-free fix: max position error {worst:e} m, max angle error {worst_angle:e} rad");
    assert!(worst <= 1e-9, "max error {worst:e} m");
    assert!(worst_angle <= 1e-9);
}

#[test]
fn noisy_fix_error_matches_its_covariance() {
    let sigma = [1e-3, 2e-3, 1.5e-3, 1e-3];
    let fixer = PositionFixer::new(sigma, 10).unwrap();
    let ship = ShipMotion::sine_xy(0.05, -0.08, 1.0, 0.4);
    let points = point_rows(&ship);
    let d: Vector3<f64> = points.row(0).transpose();
    let p = d + rope_basis(0.15, -0.1).0 * 1.2;
    let exact = lengths_to(&points, &p);
    let mut rng = NoiseSource::new(2024);
    let n = 20_000;
    let mut errs = Vec::with_capacity(n);
    let mut cov = Matrix3::zeros();
    let mut nees_sum = 0.0;
    let mut angle_nees = 0.0;
    for _ in 0..n {
        let l: [f64; 4] = std::array::from_fn(|i| exact[i] + sigma[i] * rng.normal());
        let fix = fixer.fix(&points, &l).unwrap();
        let e = fix.position - p;
        cov = fix.covariance;
        nees_sum += e.dot(&(fix.covariance.try_inverse().unwrap() * e));
        let ea = Vector2::new(fix.angles[0] - 0.15, fix.angles[1] + 0.1);
        angle_nees += ea.dot(&(fix.angle_covariance.try_inverse().unwrap() * ea));
        errs.push(e);
    }
    let nees = nees_sum / n as f64;
    let angle_nees = angle_nees / n as f64;
    // E[NEES] = 3, sd of the mean √(6/n); 2 for the angles, √(4/n).
    println!(
        "fix NEES mean {nees:.4} (3 ± {:.4}), angle NEES {angle_nees:.4}",
        Z * (6.0 / n as f64).sqrt()
    );
    assert!((nees - 3.0).abs() < Z * (6.0 / n as f64).sqrt());
    assert!((angle_nees - 2.0).abs() < Z * (4.0 / n as f64).sqrt());
    // Whitened sample covariance ≈ I: entries within Z·√(2/n).
    let w = cov.cholesky().unwrap().l().try_inverse().unwrap();
    let mut s = Matrix3::zeros();
    for e in &errs {
        let we = w * e;
        s += we * we.transpose();
    }
    s /= n as f64;
    let dev = (s - Matrix3::identity()).abs().max();
    println!(
        "whitened sample covariance − I: max |entry| {dev:.4} (tolerance {:.4})",
        Z * (2.0 / n as f64).sqrt()
    );
    assert!(dev < Z * (2.0 / n as f64).sqrt());
    println!(
        "predicted position σ [mm]: {:?}",
        cov.diagonal().map(|v| v.sqrt() * 1e3).as_slice()
    );
}

#[test]
fn degenerate_and_invalid_fixes_are_typed_errors() {
    let fixer = PositionFixer::new([1e-3; 4], 10).unwrap();
    // All four points coincide: the ranges cannot locate anything.
    let same = Matrix4x3::from_fn(|_, j| [1.0, 0.0, 1.0][j]);
    assert!(matches!(
        fixer.fix(&same, &[1.0; 4]),
        Err(EstimationError::Degenerate { .. })
    ));
    // Collinear points: the ring around the line is undetermined.
    let line = Matrix4x3::from_fn(|i, j| if j == 0 { i as f64 } else { 0.0 });
    assert!(matches!(
        fixer.fix(&line, &[1.0, 1.2, 1.5, 2.0]),
        Err(EstimationError::Degenerate { .. })
    ));
    let points = point_rows(&ShipMotion::at_rest());
    assert_eq!(
        fixer.fix(&points, &[f64::NAN, 1.0, 1.0, 1.0]),
        Err(EstimationError::NonFinite { field: "lengths" })
    );
    assert_eq!(
        fixer.fix(&points, &[0.0, 1.0, 1.0, 1.0]),
        Err(EstimationError::NonFinite { field: "lengths" })
    );
    let mut bad = points;
    bad[(2, 1)] = f64::INFINITY;
    assert_eq!(
        fixer.fix(&bad, &[1.2, 1.0, 1.0, 1.0]),
        Err(EstimationError::NonFinite { field: "points" })
    );
    assert!(PositionFixer::new([1e-3, -1.0, 1e-3, 1e-3], 10).is_err());
    assert!(PositionFixer::new([1e-3; 4], 0).is_err());
}

/// Monte Carlo NEES of the EKF on its own model: the truth follows the filter's dynamics with
/// white acceleration noise of density q drawn exactly from the discrete Q, the filter sees
/// noisy angles. M runs × K steps; the run-averaged NEES at each step must lie in the 95 %
/// two-sided χ²(4M)/M interval for at least 90 % of the steps (95 % expected), and the grand
/// mean within 4 ± 5 %.
#[test]
fn ekf_nees_is_within_chi2_bounds() {
    let (m_runs, steps, dt) = (40_usize, 1500_usize, 0.01_f64);
    let q = 0.02;
    let r_sigma = 0.2_f64.to_radians();
    let r = Matrix2::identity() * (r_sigma * r_sigma);
    let input = |k: usize| {
        let t = k as f64 * dt;
        SwingInput {
            specific_force: Vector3::new(
                0.3 * (1.1 * t).sin(),
                0.2 * (0.7 * t + 1.0).sin(),
                -9.8 + 0.5 * (1.9 * t).sin(),
            ),
            hoist: [
                1.2 + 0.05 * (0.3 * t).sin(),
                0.015 * (0.3 * t).cos(),
                -0.0045 * (0.3 * t).sin(),
            ],
        }
    };
    let mut nees = vec![0.0; steps];
    let mut rng = NoiseSource::new(99);
    // The discrete process noise per axis, Cholesky of q [[h³/3, h²/2], [h²/2, h]].
    let (a, b, c) = (q * dt.powi(3) / 3.0, q * dt * dt / 2.0, q * dt);
    let l11 = a.sqrt();
    let l21 = b / l11;
    let l22 = (c - l21 * l21).sqrt();
    for _ in 0..m_runs {
        let x0 = SwingState::new(0.1, -0.05, 0.0, 0.1);
        let p0 = Matrix4::from_diagonal(&nalgebra::Vector4::new(1e-4, 1e-4, 1e-2, 1e-2));
        // Truth: the filter's propagator with zero covariance, plus the sampled noise.
        let mut truth = SwingFilter::new(x0, Matrix4::zeros(), 0.0).unwrap();
        let start = x0
            + Matrix4::from_diagonal(&p0.diagonal().map(f64::sqrt))
                * nalgebra::Vector4::from_fn(|_, _| rng.normal());
        let mut f = SwingFilter::new(start, p0, q).unwrap();
        for (k, slot) in nees.iter_mut().enumerate() {
            let u = input(k);
            truth.predict(dt, &u).unwrap();
            let mut x = truth.state();
            for axis in 0..2 {
                let (w1, w2) = (rng.normal(), rng.normal());
                x[axis] += l11 * w1;
                x[axis + 2] += l21 * w1 + l22 * w2;
            }
            truth.reset(x, Matrix4::zeros()).unwrap();
            f.predict(dt, &u).unwrap();
            if k % 2 == 1 {
                let z = Vector2::new(x[0] + r_sigma * rng.normal(), x[1] + r_sigma * rng.normal());
                f.update(&z, &r).unwrap();
            }
            *slot += f.nees(&x).unwrap() / m_runs as f64;
        }
    }
    let k4 = 4.0 * m_runs as f64;
    let (lo, hi) = (
        chi2_quantile(0.025, k4) / m_runs as f64,
        chi2_quantile(0.975, k4) / m_runs as f64,
    );
    let inside = nees.iter().filter(|&&v| v >= lo && v <= hi).count() as f64 / steps as f64;
    let mean = nees.iter().sum::<f64>() / steps as f64;
    println!(
        "EKF NEES: mean {mean:.3}, {:.1} % of steps in [{lo:.3}, {hi:.3}]",
        inside * 100.0
    );
    assert!(inside >= 0.90, "only {:.1} % inside", inside * 100.0);
    assert!((mean - 4.0).abs() < 0.2, "mean NEES {mean}");
}

/// `predicted` carries the estimate across a latency: from the true state of the crate's swing
/// model (pendulum with taglines, moving ship), 100 ms ahead, against the model integrated
/// with RK4 at 0.1 ms. The input is held over the horizon, so the error is that of a held
/// `A`: below 2e-4 rad and 4e-3 rad/s here.
#[test]
fn prediction_across_latency_matches_the_swing_model() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        MultiSine,
    );
    let tensions = [15.0; 3];
    let t0 = 3.0;
    let q0 = SwingState::new(0.08, -0.04, 0.1, 0.05);
    let out = model.evaluate(t0, &q0, &tensions).unwrap();
    let input = SwingInput::new(
        out.resultant,
        25.0,
        9.8,
        out.crane.jib_head.acceleration,
        out.hoist,
    );
    let f = SwingFilter::new(q0, Matrix4::zeros(), 0.0).unwrap();
    let (pred, _) = f.predicted(0.1, &input).unwrap();
    let truth = integrate(&model, t0, q0, &tensions, 0.1, 1e-4);
    let e = pred - truth;
    println!("100 ms prediction error: {:?}", e.as_slice());
    assert!(e[0].abs().max(e[1].abs()) < 2e-4 && e[2].abs().max(e[3].abs()) < 4e-3);
    // Without the prediction (the stale estimate), the angle error is ~θ̇·τ = 1e-2.
    assert!((q0 - truth)[0].abs() > 5e-3);
}

fn integrate<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    t0: f64,
    q0: SwingState<f64>,
    tensions: &[f64; 3],
    span: f64,
    h: f64,
) -> SwingState<f64> {
    let n = (span / h).round() as usize;
    let rhs = |t: f64, y: &SwingState<f64>| {
        let [a, b, _] = model.accelerations(t, y, tensions).unwrap();
        SwingState::new(y[2], y[3], a, b)
    };
    let mut y = q0;
    for k in 0..n {
        let t = t0 + k as f64 * h;
        let k1 = rhs(t, &y);
        let k2 = rhs(t + h / 2.0, &(y + k1 * (h / 2.0)));
        let k3 = rhs(t + h / 2.0, &(y + k2 * (h / 2.0)));
        let k4 = rhs(t + h, &(y + k3 * h));
        y += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    }
    y
}

/// Statistics of an end-to-end run: the swing model on the multi-sine ship, the typical sensor
/// suite (MRU at the jib head), the estimator called at 200 Hz.
struct Run {
    rate_rms: [f64; 2],
    angle_rms: [f64; 2],
    /// Angle RMS of the filter's own state (at the newest measurement's time, not propagated
    /// to the call time) against the truth at the call time.
    stale_angle_rms: [f64; 2],
    nees_mean: f64,
    mass_at: Vec<(f64, f64)>,
}

fn end_to_end(seed: u64, duration: f64, mass_prior: f64, rope_angle: bool) -> Run {
    let crane = mounted();
    let mut suite = SensorSuite::typical(seed)
        .with_mru_point(Estimator::jib_head_in_ship(&crane))
        .unwrap();
    if !rope_angle {
        suite = suite.without_rope_angle();
    }
    end_to_end_with(suite, duration, mass_prior)
}

fn end_to_end_with(mut suite: SensorSuite<f64>, duration: f64, mass_prior: f64) -> Run {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        MultiSine,
    );
    let crane = mounted();
    let settings = EstimatorSettings::paper()
        .with_mass_prior(mass_prior, 100.0)
        .unwrap();
    let mut est = Estimator::new(crane, &suite, settings).unwrap();
    let tension = |t: f64| {
        [
            15.0 + 3.0 * (0.9 * t).sin(),
            15.0 + 3.0 * (1.3 * t + 1.0).sin(),
            15.0 + 3.0 * (0.7 * t + 2.0).sin(),
        ]
    };
    let (h, per_tick) = (1e-3, 5);
    let mut q = SwingState::new(0.05, -0.03, 0.0, 0.0);
    let mut t = 0.0;
    let (mut se_rate, mut se_angle, mut nees, mut count) = ([0.0; 2], [0.0; 2], 0.0, 0);
    let mut se_stale = [0.0; 2];
    let mut mass_at = vec![];
    let ticks = (duration / (h * per_tick as f64)).round() as usize;
    for tick in 0..ticks {
        let tens = tension(t);
        let truth = Truth::from_model(&model, t, &q, &tens).unwrap();
        if let Some(r) = suite.sample(t, &truth)
            && let Ok(e) = est.update(&r)
        {
            if t >= 2.0 {
                let err = e.swing - q;
                let stale = est.filter().state() - q;
                for i in 0..2 {
                    se_angle[i] += err[i] * err[i];
                    se_rate[i] += err[i + 2] * err[i + 2];
                    se_stale[i] += stale[i] * stale[i];
                }
                nees += err.dot(&(e.covariance.try_inverse().unwrap() * err));
                count += 1;
            }
            if tick % 200 == 0 {
                mass_at.push((t, e.mass));
            }
        }
        q = integrate(&model, t, q, &tens, h * per_tick as f64, h);
        t += h * per_tick as f64;
    }
    let c = count as f64;
    Run {
        rate_rms: se_rate.map(|s| (s / c).sqrt()),
        angle_rms: se_angle.map(|s| (s / c).sqrt()),
        stale_angle_rms: se_stale.map(|s| (s / c).sqrt()),
        nees_mean: nees / c,
        mass_at,
    }
}

/// The estimator on the crate's swing model with the typical suite: rates from the EKF within
/// 0.01 rad/s RMS (measured 0.004; the swing's rates are ~0.1–0.2 rad/s), angles within 1 mrad
/// (measured 0.28 mrad), and a NEES mean within [1, 12] (measured 2.4: conservative — the fix's
/// `R` and `q` cover the MRU's latency and the input held over a step with margin).
#[test]
fn estimator_tracks_the_swing_model() {
    for rope_angle in [true, false] {
        let run = end_to_end(5, 12.0, 25.0, rope_angle);
        println!(
            "end to end (rope angle {rope_angle}): angle RMS {:?} rad, rate RMS {:?} rad/s, NEES mean {:.2}",
            run.angle_rms, run.rate_rms, run.nees_mean
        );
        assert!(run.angle_rms.iter().all(|&e| e < 1e-3));
        assert!(run.rate_rms.iter().all(|&e| e < 1e-2));
        assert!(run.nees_mean > 1.0 && run.nees_mean < 12.0);
    }
}

/// Latency compensation end to end: encoders 3 samples (30 ms) late. The estimate propagated
/// to the call time is at least 2× closer to the truth than the filter's own (30 ms old)
/// state (measured: 12× in θ, 7× in ψ), and within 3× of the run without latency (measured
/// 1.4×).
#[test]
fn estimator_compensates_encoder_latency() {
    let crane = mounted();
    let typical = SensorSuite::<f64>::typical(21);
    let d = Estimator::jib_head_in_ship(&crane);
    let mut mru_spec = *typical.mru().spec();
    mru_spec.point = d;
    let suite = SensorSuite::new(
        Mru::new(mru_spec, *typical.mru().timing(), 1).unwrap(),
        Encoders::new(
            typical.encoders().length_spec(),
            typical.encoders().speed_spec(),
            Timing::new(100.0, 3).unwrap(),
            2,
        )
        .unwrap(),
        LoadCells::new(
            typical.load_cells().hoist_spec(),
            typical.load_cells().tagline_spec(),
            *typical.load_cells().timing(),
            3,
        )
        .unwrap(),
        None,
    );
    let late = end_to_end_with(suite, 12.0, 25.0);
    let prompt = end_to_end(21, 12.0, 25.0, false);
    println!(
        "encoders 30 ms late: angle RMS {:?} rad propagated, {:?} rad stale; without latency {:?}",
        late.angle_rms, late.stale_angle_rms, prompt.angle_rms
    );
    for i in 0..2 {
        assert!(late.angle_rms[i] * 2.0 < late.stale_angle_rms[i]);
        assert!(late.angle_rms[i] < 3.0 * prompt.angle_rms[i]);
    }
}

/// The mass from a 40 % wrong prior converges to within 2 % of 25 kg in 10 s of irregular ship
/// motion (and stays there).
#[test]
fn mass_estimate_converges_within_two_percent_in_ten_seconds() {
    let run = end_to_end(8, 10.5, 15.0, true);
    for &(t, m) in &run.mass_at {
        if (t * 10.0).round() as i64 % 10 == 0 {
            println!("t = {t:5.2} s: m̂ = {m:.3} kg");
        }
    }
    let late: Vec<f64> = run
        .mass_at
        .iter()
        .filter(|(t, _)| *t >= 10.0)
        .map(|&(_, m)| m)
        .collect();
    assert!(!late.is_empty());
    for m in late {
        assert!((m - 25.0).abs() < 0.02 * 25.0, "m̂ = {m}");
    }
}

#[test]
fn estimator_refuses_invalid_readings_and_stays_unchanged() {
    let crane = mounted();
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        MultiSine,
    );
    let mut suite = SensorSuite::perfect()
        .with_mru_point(Estimator::jib_head_in_ship(&crane))
        .unwrap();
    let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
    let q = SwingState::new(0.05, 0.02, 0.0, 0.0);
    let truth = Truth::from_model(&model, 0.0, &q, &[10.0; 3]).unwrap();
    let r = suite.sample(0.0, &truth).unwrap();
    est.update(&r).unwrap();
    let before = est;
    let mut bad = r;
    bad.t = 0.01;
    bad.encoders.as_mut().unwrap().lengths[2] = f64::NAN;
    bad.encoders.as_mut().unwrap().valid = false;
    assert_eq!(
        est.update(&bad),
        Err(EstimationError::NonFinite { field: "encoders" })
    );
    let mut missing = r;
    missing.mru = None;
    assert_eq!(
        est.update(&missing),
        Err(EstimationError::Missing { sensor: "mru" })
    );
    let mut zero = r;
    zero.t = 0.01;
    zero.encoders.as_mut().unwrap().lengths = [0.0; 4];
    assert!(est.update(&zero).is_err());
    assert_eq!(est, before);
}

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0_f64,
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
    ]
}

proptest! {
    #[test]
    fn fix_never_panics_and_ok_is_finite(l in prop::array::uniform4(special()), dp in prop::array::uniform3(special())) {
        let mut points = point_rows(&ShipMotion::at_rest());
        for j in 0..3 { points[(1, j)] += dp[j]; }
        if let Ok(f) = PositionFixer::new([1e-3; 4], 10).unwrap().fix(&points, &l) {
            prop_assert!(f.position.iter().chain(f.covariance.iter()).all(|x| x.is_finite()));
            prop_assert!(f.angles.iter().all(|x| x.is_finite()) && f.chi2.is_finite());
        }
    }

    #[test]
    fn filter_never_panics_and_ok_is_finite(
        x in prop::array::uniform4(special()), a in prop::array::uniform3(special()),
        hoist in prop::array::uniform3(special()), dt in special(), z in prop::array::uniform2(special()),
        r in special(), tau in special(),
    ) {
        let x0 = SwingState::new(x[0], x[1], x[2], x[3]);
        let Ok(mut f) = SwingFilter::new(x0, Matrix4::identity() * 1e-2, 1e-2) else { return Ok(()); };
        let u = SwingInput { specific_force: Vector3::new(a[0], a[1], a[2]), hoist };
        if f.predict(dt, &u).is_ok() {
            prop_assert!(f.state().iter().chain(f.covariance().iter()).all(|v| v.is_finite()));
        }
        let before = f;
        match f.update_delayed(&Vector2::new(z[0], z[1]), &(Matrix2::identity() * r), tau) {
            Ok(inn) => prop_assert!(inn.nis.is_finite() && f.state().iter().all(|v| v.is_finite())),
            Err(_) => prop_assert_eq!(f, before),
        }
        if let Ok((s, p)) = f.predicted(dt, &u) {
            prop_assert!(s.iter().chain(p.iter()).all(|v| v.is_finite()));
        }
    }

    #[test]
    fn mass_never_panics_and_ok_is_finite_positive(pairs in prop::collection::vec((special(), special()), 1..20)) {
        let mut m = MassEstimator::new(20.0_f64, 100.0, 0.99, 1.0).unwrap();
        for (y, phi) in pairs {
            let before = m;
            match m.update(y, phi) {
                Ok(v) => prop_assert!(v.is_finite() && v > 0.0 && m.variance().is_finite()),
                Err(_) => prop_assert_eq!(m, before),
            }
        }
    }
}

/// The whole chain in `f32`: perfect sensors, the fix and filter agree with the truth to f32
/// precision (angles within 1e-4 rad after 2 s of a swinging payload on a moving ship).
#[test]
fn estimator_runs_in_f32() {
    let model = SwingModel::new(
        Crane::<f64>::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        MultiSine,
    );
    let crane32 = MountedCrane::new(Crane::<f32>::paper()).unwrap();
    let mut suite = SensorSuite::<f32>::perfect()
        .with_mru_point(Estimator::jib_head_in_ship(&crane32))
        .unwrap();
    let mut est = Estimator::new(crane32, &suite, EstimatorSettings::paper()).unwrap();
    let mut q = SwingState::new(0.05, -0.03, 0.0, 0.0);
    let mut worst = 0.0_f64;
    for k in 0..400 {
        let t = k as f64 * 0.005;
        let truth = Truth::from_model(&model, t, &q, &[12.0; 3]).unwrap();
        let ship = truth.ship;
        let t32 = Truth::<f32> {
            t: t as f32,
            ship: ShipMotion {
                angle: ship.angle.cast(),
                angle_rate: ship.angle_rate.cast(),
                angle_acc: ship.angle_acc.cast(),
                translation: PointMotion {
                    position: ship.translation.position.cast(),
                    velocity: ship.translation.velocity.cast(),
                    acceleration: ship.translation.acceleration.cast(),
                },
            },
            swing: truth.swing.cast(),
            line_lengths: truth.line_lengths.map(|x| x as f32),
            line_rates: truth.line_rates.map(|x| x as f32),
            tensions: truth.tensions.map(|x| x as f32),
        };
        let e = est.update(&suite.sample(t as f32, &t32).unwrap()).unwrap();
        assert!(e.swing.iter().all(|x| x.is_finite()));
        if t > 1.0 {
            worst = worst.max(
                (e.swing[0] as f64 - q[0])
                    .abs()
                    .max((e.swing[1] as f64 - q[1]).abs()),
            );
        }
        q = integrate(&model, t, q, &[12.0; 3], 0.005, 1e-3);
    }
    println!("f32 estimator: max angle error {worst:e} rad");
    assert!(worst < 1e-4);
}

proptest! {
    /// Adversarial readings (values NaN, infinite, zero or huge while still flagged valid)
    /// never panic the estimator; an `Ok` estimate is finite, and an error leaves it unchanged.
    #[test]
    fn estimator_never_panics_and_ok_is_finite(vals in prop::collection::vec(special(), 16), which in 0usize..16) {
        let crane = mounted();
        let model = SwingModel::new(Crane::paper(), Payload::paper(), HoistProfile::constant(1.2).unwrap(), MultiSine);
        let mut suite = SensorSuite::perfect().with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
        let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
        let q = SwingState::new(0.05, 0.02, 0.0, 0.0);
        for k in 0..3 {
            let t = k as f64 * 0.01;
            let truth = Truth::from_model(&model, t, &q, &[10.0; 3]).unwrap();
            let mut r = suite.sample(t, &truth).unwrap();
            if k == 2 {
                // Overwrite the fields from a random one on.
                let mru = r.mru.as_mut().unwrap();
                let enc = r.encoders.as_mut().unwrap();
                let lc = r.load_cells.as_mut().unwrap();
                let ra = r.rope_angle.as_mut().unwrap();
                for (i, &v) in vals.iter().enumerate().skip(which) {
                    match i {
                        0..=3 => enc.lengths[i] = v,
                        4 | 5 => mru.angle[i - 4] = v,
                        6 | 7 => mru.angle_rate[i - 6] = v,
                        8..=10 => lc.taglines[i - 8] = v,
                        11 => lc.hoist = v,
                        12 => ra.theta = v,
                        13 => ra.psi = v,
                        _ => mru.acceleration[i - 14] = v,
                    }
                }
            }
            let before = est;
            match est.update(&r) {
                Ok(e) => {
                    prop_assert!(e.swing.iter().chain(e.covariance.iter()).all(|x| x.is_finite()));
                    prop_assert!(e.mass.is_finite() && e.mass > 0.0 && e.payload.iter().all(|x| x.is_finite()));
                }
                Err(_) => prop_assert_eq!(est, before),
            }
        }
    }
}

/// The swing filter's process noise takes its inputs' noise: after each fix it is `q + c (S_D̈ +
/// S_T/m̂²)/l²` with the typical suite's data-sheet figures written out here (the MRU's horizontal
/// accelerometers 0.01 m/s² white at 100 Hz; the tagline cells 0.2 N white with a 200/65536 N step,
/// quantisation as uniform noise, at 100 Hz), the encoders' hoist length and the mass estimate
/// before that call (the mass is updated after the fix); with the setting off it stays `q`. Noise
/// ×2 on every channel multiplies each white σ by 2 (the quantisation step unchanged). Relative
/// tolerance 1e-12: the same figures in another order of operations.
#[test]
fn the_process_noise_takes_the_inputs_noise() {
    let crane = mounted();
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        MultiSine,
    );
    let quantum = 200.0 / 65536.0;
    // Noise ×k: σ × k, the quantisation step unchanged.
    let s_acc = |k: f64| (0.01 * k).powi(2) / 100.0;
    let s_cell = |k: f64| ((0.2 * k).powi(2) + quantum * quantum / 12.0) / 100.0;
    let q = 1e-5;
    let typical = SensorSuite::typical(3)
        .with_mru_point(Estimator::jib_head_in_ship(&crane))
        .unwrap();
    let doubled = {
        let mut m = *typical.mru();
        use ttas::sensors::MruChannel::*;
        let channels = [
            AngleX,
            AngleY,
            RateX,
            RateY,
            AccelerationX,
            AccelerationY,
            AccelerationZ,
        ];
        for ch in channels {
            let c = m.channel_specs()[ch as usize];
            m = m.with_channel(ch, c.with_noise_factor(2.0).unwrap());
        }
        let mut cells = *typical.load_cells();
        for k in 0..4 {
            let c = cells.cell_specs()[k].with_noise_factor(2.0).unwrap();
            cells = cells.with_cell(k, c).unwrap();
        }
        typical.with_mru(m).with_load_cells(cells)
    };
    for (mut suite, k) in [(typical, 1.0), (doubled, 2.0)] {
        for c in [Some(DEFAULT_INPUT_NOISE), None] {
            let settings = EstimatorSettings::paper()
                .with_process_noise(q)
                .unwrap()
                .with_input_noise(c)
                .unwrap();
            let mut est = Estimator::new(crane, &suite, settings).unwrap();
            suite.reset();
            let (mut checked, mut t) = (0, 0.0);
            while t < 0.5 {
                let truth = Truth::from_model(&model, t, &SwingState::zeros(), &[15.0; 3]).unwrap();
                let m = est.mass_estimator().mass();
                if let Some(r) = suite.sample(t, &truth)
                    && let Ok(e) = est.update(&r)
                    && r.fresh.encoders
                    && e.nis.is_some()
                {
                    let l = r.encoders.unwrap().lengths[0];
                    let want = match c {
                        Some(c) => q + c * (s_acc(k) + s_cell(k) / (m * m)) / (l * l),
                        None => q,
                    };
                    let got = est.filter().process_noise();
                    assert!(
                        ((got - want) / want).abs() < 1e-12,
                        "noise ×{k}, c {c:?}: q_eff {got:e} against {want:e}"
                    );
                    checked += 1;
                }
                t += 0.005;
            }
            assert!(checked > 10, "{checked} fixes checked");
        }
    }
}
