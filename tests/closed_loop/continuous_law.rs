//! The closed loop with ideal actuators and a law evaluated continuously, against an
//! independent Cartesian solution of the same physics written here.
//!
//! The reference integrates the payload position `P` and velocity `Ṗ` in inertial coordinates
//! with the hoist rope as an exact constraint: from `r = P − D`, `r·r = l²` differentiated
//! twice, `F_R = m (r·a_free + ṙ·ṙ − l l̈ − l̇²)/|r|`, with `a_free` the payload's acceleration
//! relative to D without the rope. The tagline tensions are the law's, from the Cartesian
//! state's own line rates `L̇_i = e_i·(Q̇_i − Ṗ)`. Nothing of the θ/ψ derivation is shared (no
//! angles in the dynamics, no projection on e_θ, e_ψ): only the crane kinematics (checked
//! against finite differences in `tests/it/frames.rs`).

use nalgebra::{SVector, Vector3};
use ttas::control::{
    AllocationSettings, ConstantPretension, LineDamper, Measurement, TensionLaw, Tracking,
    TrackingGains,
};
use ttas::crane::Crane;
use ttas::ode::OdeSystem;
use ttas::payload::Payload;
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{
    simulate, Actuators, ContinuousLaw, Integrator, LawEvaluation, Sample, SimConfig, SimError,
    StopReason,
};
use ttas::statics::{LineGeometry, TensionBounds};
use ttas::swing::{HoistProfile, SwingModel, SwingState, WinchParams};

const M: f64 = 25.0;
const G: f64 = 9.8;

/// `T_i = clamp(t0 + c·L̇_i, lo, hi)`, written here (not the crate's law).
#[derive(Clone, Copy)]
struct Damper {
    t0: f64,
    c: f64,
    lo: f64,
    hi: f64,
}

impl Damper {
    fn tensions(&self, rates: [f64; 3]) -> [f64; 3] {
        rates.map(|r| (self.t0 + self.c * r).clamp(self.lo, self.hi))
    }
}

/// The Cartesian derivative of `[P, Ṗ]`, `F_R` and the tagline tensions at `(t, y)`.
fn cartesian<S: ShipMotionSource<f64>>(
    ship: &S,
    l: f64,
    law: &Damper,
    t: f64,
    y: &SVector<f64, 6>,
) -> (SVector<f64, 6>, f64, [f64; 3]) {
    let k = Crane::paper().kinematics(&ship.ship_motion(t));
    let p = Vector3::new(y[0], y[1], y[2]);
    let v = Vector3::new(y[3], y[4], y[5]);
    let mut rates = [0.0; 3];
    let mut dirs = [Vector3::zeros(); 3];
    for (i, q) in k.exits.iter().enumerate() {
        let d = q.position - p;
        let n = d.norm();
        dirs[i] = d / n;
        rates[i] = dirs[i].dot(&(q.velocity - v));
    }
    let tens = law.tensions(rates);
    let f: Vector3<f64> = (0..3).map(|i| dirs[i] * tens[i]).sum();
    let a_free = f / M - Vector3::z() * G - k.jib_head.acceleration;
    let r = p - k.jib_head.position;
    let rd = v - k.jib_head.velocity;
    let rn = r.norm();
    // Constant hoist length: l̇ = l̈ = 0; |r| (not l) so that drift does not bias F_R.
    let _ = l;
    let f_r = M * (r.dot(&a_free) + rd.dot(&rd)) / rn;
    let acc = a_free + k.jib_head.acceleration - r / rn * (f_r / M);
    (
        SVector::<f64, 6>::from_column_slice(&[v.x, v.y, v.z, acc.x, acc.y, acc.z]),
        f_r,
        tens,
    )
}

fn rk4(
    f: &dyn Fn(f64, &SVector<f64, 6>) -> SVector<f64, 6>,
    t: f64,
    y: &mut SVector<f64, 6>,
    h: f64,
) {
    let k1 = f(t, y);
    let k2 = f(t + h / 2.0, &(*y + k1 * (h / 2.0)));
    let k3 = f(t + h / 2.0, &(*y + k2 * (h / 2.0)));
    let k4 = f(t + h, &(*y + k3 * h));
    *y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
}

/// The rope angles of a Cartesian state: `u = (P − D)/|P − D| = [sθcψ, −sψ, −cθcψ]`.
fn angles(p: Vector3<f64>, d: Vector3<f64>) -> (f64, f64) {
    let u = (p - d).normalize();
    (u.x.atan2(-u.z), (-u.y).asin())
}

fn model(condition: u8, l: f64) -> SwingModel<f64, SineExcitation<f64>> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        SineExcitation::paper_condition(condition).unwrap(),
    )
}

fn ideal_continuous(duration: f64, rtol: f64, atol: f64) -> SimConfig<f64> {
    SimConfig::paper(duration)
        .unwrap()
        .with_integrator(Integrator::Dopri5 { rtol, atol })
        .unwrap()
        .with_actuators(Actuators::Ideal)
        .with_law_evaluation(LawEvaluation::Continuous)
}

/// Largest |Δθ|, |Δψ| \[rad\], |ΔF_R| \[N\] and |ΔT_i| \[N\] over the controller samples of a
/// 60 s run, library (ideal, continuous) against the Cartesian reference.
fn compare(condition: u8, l: f64, law: Damper, theta0: f64, psi0: f64) -> (f64, f64, f64, usize) {
    let m = model(condition, l);
    let ship = *m.ship();
    let bounds = TensionBounds::uniform(law.lo, law.hi, 0.0).unwrap();
    let mut lib_law = LineDamper::new(law.t0, law.c, bounds).unwrap();
    let duration = 60.0;
    let cfg = ideal_continuous(duration, 1e-12, 1e-14);
    let mut samples: Vec<Sample<f64>> = Vec::new();
    let report = simulate(
        &m,
        &mut lib_law,
        SwingState::new(theta0, psi0, 0.0, 0.0),
        &cfg,
        &mut |s: &Sample<f64>| samples.push(*s),
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::Finished);
    assert_eq!(samples.len(), 3001);

    // The Cartesian start: the same rope angles, the payload at rest relative to D.
    let k0 = Crane::paper().kinematics(&ship.ship_motion(0.0));
    let (st, ct) = theta0.sin_cos();
    let (sp, cp) = psi0.sin_cos();
    let u0 = Vector3::new(st * cp, -sp, -ct * cp);
    let p0 = k0.jib_head.position + u0 * l;
    let v0 = k0.jib_head.velocity;
    let mut y = SVector::<f64, 6>::from_column_slice(&[p0.x, p0.y, p0.z, v0.x, v0.y, v0.z]);
    let f = |t: f64, y: &SVector<f64, 6>| cartesian(&ship, l, &law, t, y).0;
    // RK4 at 0.1 ms: 200 steps per controller sample, landing on every sample time.
    let h = 1e-4;
    let (mut da, mut df, mut dt) = (0.0f64, 0.0f64, 0.0f64);
    // Samples with a tension on a bound (the clamp active).
    let clamped = samples
        .iter()
        .filter(|s| s.tensions.iter().any(|&x| x == law.lo || x == law.hi))
        .count();
    for (k, s) in samples.iter().enumerate() {
        if k > 0 {
            let t0 = samples[k - 1].t;
            for j in 0..200 {
                rk4(&f, t0 + j as f64 * h, &mut y, h);
            }
        }
        let d = Crane::paper().kinematics(&ship.ship_motion(s.t)).jib_head;
        let (th, ps) = angles(Vector3::new(y[0], y[1], y[2]), d.position);
        da = da.max((th - s.swing[0]).abs()).max((ps - s.swing[1]).abs());
        let (_, f_r, tens) = cartesian(&ship, l, &law, s.t, &y);
        df = df.max((f_r - s.hoist_tension).abs());
        for (i, x) in tens.iter().enumerate() {
            dt = dt.max((x - s.tensions[i]).abs());
        }
        // Ideal actuators: the tension is the command.
        assert_eq!(s.tensions, s.commands);
    }
    eprintln!(
        "condition {condition}, l = {l}, law {}+{}·L̇ in [{}, {}]: max |Δθ|,|Δψ| = {da:.1e} rad, \
         |ΔF_R| = {df:.1e} N, |ΔT_i| = {dt:.1e} N; {} RHS calls; {clamped} samples clamped",
        law.t0, law.c, law.lo, law.hi, report.stats.n_eval
    );
    (da, df, dt, clamped)
}

// Tolerances (the crate's figures for a model-validation study): the library runs Dopri5 at
// rtol 1e-12, the reference RK4 at 0.1 ms, whose global error for swing frequencies ≤ 3 rad/s is
// ~(ωh)⁴ ≈ 1e-14 relative; at a kink of the clamp (a discontinuous derivative of the force) RK4's
// local error is O(h³·|Δḟ|/m) ≈ 1e-12 rad, a few per swing period. 1e-8 rad and 1e-6 N leave
// margin for 60 s of round-off without hiding a modelling error: evaluating the same law
// sampled at 50 Hz instead of continuously moves θ by ~1e-3 rad.
#[test]
fn continuous_damper_law_matches_cartesian() {
    let law = Damper {
        t0: 20.0,
        c: 100.0,
        lo: 0.0,
        hi: 1e6,
    };
    for condition in 1..=3 {
        let (da, df, dt, _) = compare(condition, 1.2, law, 5f64.to_radians(), 3f64.to_radians());
        assert!(da < 1e-8, "condition {condition}: angle {da:e} rad");
        assert!(df < 1e-6, "condition {condition}: F_R {df:e} N");
        assert!(dt < 1e-6, "condition {condition}: tensions {dt:e} N");
    }
}

#[test]
fn clamped_damper_law_matches_cartesian() {
    // T_i = clamp(30 + 200·L̇_i, 5, 150) from a 10°/5° swing: the lower bound is reached in
    // every condition (checked), so the reference crosses the clamp's kinks.
    let law = Damper {
        t0: 30.0,
        c: 200.0,
        lo: 5.0,
        hi: 150.0,
    };
    for condition in 1..=3 {
        let (da, df, dt, clamped) =
            compare(condition, 1.2, law, 10f64.to_radians(), 5f64.to_radians());
        assert!(
            clamped > 10,
            "condition {condition}: the clamp is active ({clamped} samples)"
        );
        assert!(da < 1e-8, "condition {condition}: angle {da:e} rad");
        assert!(df < 1e-6, "condition {condition}: F_R {df:e} N");
        assert!(dt < 1e-6, "condition {condition}: tensions {dt:e} N");
    }
}

/// Right-hand-side calls of a 60 s ideal continuous run at `rtol`, `atol = rtol/100`.
fn rhs_calls<L: TensionLaw<f64>>(law: &mut L, rtol: f64) -> u64 {
    let cfg = ideal_continuous(60.0, rtol, rtol / 100.0);
    // From a 10°/5° swing, where the damper below reaches its lower bound (as in
    // `clamped_damper_law_matches_cartesian`): the clamp's kinks are in the count.
    let initial = SwingState::new(10f64.to_radians(), 5f64.to_radians(), 0.0, 0.0);
    let report = simulate(&model(1, 1.2), law, initial, &cfg, &mut |_: &Sample<
        f64,
    >| {})
    .unwrap();
    assert_eq!(report.stop, StopReason::Finished);
    report.stats.n_eval
}

#[test]
fn continuous_law_costs_what_constant_tensions_cost() {
    // The 1 µs winch lag that approximated this made Dopri5 take ~3 µs steps (≈ 10⁸ calls for
    // 60 s); the continuous law is a non-stiff right-hand side: within ±20 % of constant ones.
    // At the crate's default tolerance the 50 Hz sample grid bounds the steps (≈ 7 calls per
    // sample in both cases); at the validation tolerance the accuracy does.
    for rtol in [1e-8, 1e-12] {
        let constant = rhs_calls(&mut ConstantPretension::new(30.0).unwrap(), rtol);
        let bounds = TensionBounds::uniform(5.0, 150.0, 0.0).unwrap();
        let damper = rhs_calls(&mut LineDamper::new(30.0, 200.0, bounds).unwrap(), rtol);
        let ratio = damper as f64 / constant as f64;
        eprintln!(
            "rtol {rtol:e}: RHS calls constant {constant}, clamped damper {damper} (×{ratio:.2})"
        );
        assert!((0.8..=1.2).contains(&ratio), "rtol {rtol:e}: ×{ratio}");
    }
}

#[test]
fn a_law_with_memory_is_refused_continuously() {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    let cfg = SimConfig::paper(1.0)
        .unwrap()
        .with_law_evaluation(LawEvaluation::Continuous);
    let err = simulate(
        &model(1, 1.2),
        &mut law,
        SwingState::zeros(),
        &cfg,
        &mut |_: &Sample<f64>| {},
    )
    .unwrap_err();
    assert_eq!(err, SimError::NotMemoryless { law: "tracking" });
    // Sampled, with ideal actuators, it runs.
    let cfg = SimConfig::paper(1.0)
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let report = simulate(
        &model(1, 1.2),
        &mut law,
        SwingState::zeros(),
        &cfg,
        &mut |_: &Sample<f64>| {},
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::Finished);
}

/// Fixed per-line tensions, memoryless.
struct Fixed([f64; 3]);
impl TensionLaw<f64> for Fixed {
    fn name(&self) -> &'static str {
        "fixed"
    }
    fn command(&mut self, _m: &Measurement<f64>) -> [f64; 3] {
        self.0
    }
    fn memoryless_command(&self, _m: &Measurement<f64>) -> Option<[f64; 3]> {
        Some(self.0)
    }
}

#[test]
fn every_mode_locates_the_same_slack_rope() {
    // Constant tensions are the same physics in every mode (the winches start at the first
    // command and stay there): taglines carrying 235 N of the 245 N weight, a brisk ship motion
    // (10° about x and y at 2 rad/s) slackens the hoist rope. The located times agree to the
    // location tolerance (Dopri5 at rtol 1e-11 on each mode's own state: 1e-6 s, as
    // `tests/closed_loop/swing_events.rs` against a Cartesian crossing).
    let ship = SineExcitation::<f64>::new(10f64.to_radians(), 10f64.to_radians(), 2.0).unwrap();
    let l = 1.2;
    let k = Crane::paper().kinematics(&ship.ship_motion(0.0));
    let p = k.jib_head.position - Vector3::z() * l;
    let exits = k.exits.map(|q| q.position);
    let geo = LineGeometry::from_points(&k.jib_head.position, &p, &exits, 1e6).unwrap();
    let t = geo.inverse() * Vector3::z() * 235.0;
    let tensions = [t[0], t[1], t[2]];
    let m = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        ship,
    );
    let mut times = Vec::new();
    for (act, eval) in [
        (Actuators::Winch, LawEvaluation::Sampled),
        (Actuators::Ideal, LawEvaluation::Sampled),
        (Actuators::Ideal, LawEvaluation::Continuous),
        (Actuators::Winch, LawEvaluation::Continuous),
    ] {
        let cfg = SimConfig::paper(10.0)
            .unwrap()
            .with_integrator(Integrator::Dopri5 {
                rtol: 1e-11,
                atol: 1e-12,
            })
            .unwrap()
            .with_bounds(TensionBounds::uniform(0.0, 1e4, 0.0).unwrap())
            .with_actuators(act)
            .with_law_evaluation(eval);
        let mut last = None;
        let report = simulate(
            &m,
            &mut Fixed(tensions),
            SwingState::zeros(),
            &cfg,
            &mut |s: &Sample<f64>| {
                last = Some(*s);
            },
        )
        .unwrap();
        let StopReason::SlackRope { t } = report.stop else {
            panic!("{act:?}/{eval:?}: {:?}", report.stop);
        };
        let last = last.unwrap();
        assert_eq!(last.t, t, "the state at the event is delivered");
        assert!(last.hoist_tension.abs() < 1e-6, "{}", last.hoist_tension);
        times.push(t);
    }
    eprintln!("slack at {times:?}");
    for t in &times[1..] {
        assert!((t - times[0]).abs() < 1e-6, "{times:?}");
    }
}

#[test]
fn winches_with_a_continuous_law_follow_it() {
    // With winches the continuous law's command goes through the lag: a constant law gives the
    // sampled run's trajectory (same physics; only the steppers' restarts differ), to the
    // integrator's tolerance (rtol 1e-10 over 10 s: 1e-7 rad).
    let m = model(2, 1.2);
    let mut end = Vec::new();
    for eval in [LawEvaluation::Sampled, LawEvaluation::Continuous] {
        let cfg = SimConfig::paper(10.0)
            .unwrap()
            .with_integrator(Integrator::Dopri5 {
                rtol: 1e-10,
                atol: 1e-12,
            })
            .unwrap()
            .with_winch(WinchParams::new(0.05, 500.0).unwrap())
            .with_law_evaluation(eval);
        let mut last = None;
        simulate(
            &m,
            &mut ConstantPretension::new(25.0).unwrap(),
            SwingState::zeros(),
            &cfg,
            &mut |s: &Sample<f64>| last = Some(*s),
        )
        .unwrap();
        end.push(last.unwrap());
    }
    assert!((end[0].swing - end[1].swing).amax() < 1e-7, "{:?}", end);
    assert_eq!(end[1].tensions, [25.0; 3]);
}

/// Largest |Δθ|, |Δψ| over the samples of two runs of the same scenario at the crate's default
/// tolerances and at rtol 1e-12, atol 1e-14.
fn default_tolerance_error<L: TensionLaw<f64>>(
    law: &mut L,
    base: SimConfig<f64>,
    initial: SwingState<f64>,
) -> f64 {
    let m = model(1, 1.2);
    let mut runs = Vec::new();
    for tight in [false, true] {
        let cfg = if tight {
            base.with_integrator(Integrator::Dopri5 {
                rtol: 1e-12,
                atol: 1e-14,
            })
            .unwrap()
        } else {
            base
        };
        let mut swing = Vec::new();
        simulate(&m, &mut *law, initial, &cfg, &mut |s: &Sample<f64>| {
            swing.push(s.swing)
        })
        .unwrap();
        runs.push(swing);
    }
    runs[0]
        .iter()
        .zip(&runs[1])
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn default_tolerances_accuracy() {
    // The figure `docs/scenarios.md` states for the defaults (Dopri5 rtol 1e-8, atol 1e-10),
    // 60 s of Condition 1. The bound is the documented order of magnitude: the error is
    // ~rtol × (swing amplitude) × (number of swing periods), well under 1e-6 rad.
    let base = SimConfig::paper(60.0).unwrap();
    let air = ttas::control::AirDamping::paper();
    let sampled = default_tolerance_error(&mut air.clone(), base, SwingState::zeros());
    let bounds = TensionBounds::uniform(5.0, 150.0, 0.0).unwrap();
    let continuous = default_tolerance_error(
        &mut LineDamper::new(30.0, 200.0, bounds).unwrap(),
        base.with_actuators(Actuators::Ideal)
            .with_law_evaluation(LawEvaluation::Continuous),
        SwingState::new(10f64.to_radians(), 5f64.to_radians(), 0.0, 0.0),
    );
    eprintln!(
        "default tolerances, 60 s Condition 1: sampled air damping with winches {sampled:.1e} rad, \
         continuous clamped damper, ideal {continuous:.1e} rad"
    );
    assert!(
        sampled < 1e-6 && continuous < 1e-6,
        "{sampled:e}, {continuous:e}"
    );
    assert!(
        sampled > 0.0 && continuous > 0.0,
        "the tolerances make a difference"
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn any_float() -> impl Strategy<Value = f64> {
        prop_oneof![
            -10.0..10.0f64,
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(f64::MAX),
            Just(0.0),
            Just(core::f64::consts::FRAC_PI_2),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// The continuous-law path never panics and never returns a non-finite value as Ok,
        /// whatever the state and whatever the law returns (NaN, ∞, negative); where it is Ok,
        /// it is the model's own evaluation at the tensions it applied, and those are the law's
        /// output clamped to [0, ∞).
        #[test]
        fn accelerations_with_is_the_model_at_the_applied_tensions(
            t in any_float(), th in any_float(), ps in any_float(),
            td in any_float(), pd in any_float(),
            c1 in any_float(), c2 in any_float(), c3 in any_float()) {
            let m = model(2, 1.2);
            let q = SwingState::new(th, ps, td, pd);
            let law = [c1 * 20.0, c2 * 20.0, c3 * 20.0];
            if let Ok((acc, applied)) = m.accelerations_with(t, &q, |_, _, _| law) {
                prop_assert!(acc.iter().chain(&applied).all(|x| x.is_finite()));
                for i in 0..3 {
                    let want = if law[i].is_finite() { law[i].max(0.0) } else { 0.0 };
                    prop_assert_eq!(applied[i], want);
                }
                if let Ok(full) = m.evaluate(t, &q, &applied) {
                    let scale = 1.0 + full.theta_acc.abs().max(full.psi_acc.abs());
                    prop_assert!((acc[0] - full.theta_acc).abs() <= 1e-9 * scale);
                    prop_assert!((acc[1] - full.psi_acc).abs() <= 1e-9 * scale);
                    let fs = 1.0 + full.hoist_tension.abs();
                    prop_assert!((acc[2] - full.hoist_tension).abs() <= 1e-9 * fs);
                }
            }
        }

        /// The line kinematics handed to the law are the model's (lengths, rates) at the state.
        #[test]
        fn the_law_sees_the_models_line_rates(
            t in 0.0..60.0f64, th in -0.5..0.5f64, ps in -0.5..0.5f64,
            td in -1.0..1.0f64, pd in -1.0..1.0f64) {
            let m = model(3, 1.2);
            let q = SwingState::new(th, ps, td, pd);
            let mut seen = [(0.0, 0.0); 3];
            m.accelerations_with(t, &q, |_, _, lines| {
                seen = lines.map(|l| (l.length, l.rate));
                [0.0; 3]
            }).unwrap();
            let want = m.line_lengths_and_rates(t, &q).unwrap();
            for i in 0..3 {
                prop_assert!((seen[i].0 - want[i].0).abs() < 1e-12);
                prop_assert!((seen[i].1 - want[i].1).abs() < 1e-12);
            }
            // And the ODE system is that law's right-hand side.
            let law = LineDamper::new(30.0, 200.0, TensionBounds::uniform(5.0, 150.0, 0.0).unwrap()).unwrap();
            let sys = ttas::simulation::ContinuousLaw::new(&m, &law).unwrap();
            let tens = sys.tensions(t, &q).unwrap();
            for i in 0..3 {
                prop_assert!((tens[i] - (30.0 + 200.0 * want[i].1).clamp(5.0, 150.0)).abs() < 1e-9);
            }
            let mut d = SwingState::zeros();
            sys.rhs(t, &q, &mut d).unwrap();
            let full = m.evaluate(t, &q, &tens).unwrap();
            prop_assert!((d[2] - full.theta_acc).abs() < 1e-9 && (d[3] - full.psi_acc).abs() < 1e-9);
        }
    }
}

#[cfg(feature = "serde")]
#[test]
fn mode_names_in_serde() {
    // The scenario files' words: lowercase variant names, an unknown word refused.
    #[derive(serde::Deserialize)]
    struct Modes {
        actuators: Actuators,
        law: LawEvaluation,
    }
    let m: Modes = toml::from_str("actuators = \"ideal\"\nlaw = \"continuous\"").unwrap();
    assert_eq!(
        (m.actuators, m.law),
        (Actuators::Ideal, LawEvaluation::Continuous)
    );
    let m: Modes = toml::from_str("actuators = \"winch\"\nlaw = \"sampled\"").unwrap();
    assert_eq!(
        (m.actuators, m.law),
        (Actuators::Winch, LawEvaluation::Sampled)
    );
    assert!(toml::from_str::<Modes>("actuators = \"Ideal\"\nlaw = \"sampled\"").is_err());
    assert_eq!(
        serde_json::to_string(&LawEvaluation::Continuous).unwrap(),
        "\"continuous\""
    );
}

/// What the law returns is applied only where it is a positive, finite tension: NaN, ±∞,
/// negative values and −0 become 0 (taglines only pull), a positive value is applied as it is.
/// The accelerations with the sanitised law equal those of a law returning the zeros directly.
#[test]
fn continuous_law_outputs_are_sanitised() {
    let m = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    );
    let q = SwingState::new(0.05, -0.02, 0.1, 0.03);
    for (given, applied) in [
        ([f64::NAN, f64::INFINITY, 20.0], [0.0, 0.0, 20.0]),
        ([f64::NEG_INFINITY, -3.0, -0.0], [0.0, 0.0, 0.0]),
        ([1e-300, 0.0, 150.0], [1e-300, 0.0, 150.0]),
    ] {
        let law = Fixed(given);
        let sys = ContinuousLaw::new(&m, &law).unwrap();
        let got = sys.tensions(1.3, &q).unwrap();
        assert_eq!(
            got.map(f64::to_bits),
            applied.map(f64::to_bits),
            "{given:?}"
        );
        let reference = Fixed(applied);
        let want = ContinuousLaw::new(&m, &reference).unwrap();
        let (mut d1, mut d2) = (SwingState::zeros(), SwingState::zeros());
        sys.rhs(1.3, &q, &mut d1).unwrap();
        want.rhs(1.3, &q, &mut d2).unwrap();
        assert_eq!(d1, d2);
    }
}
