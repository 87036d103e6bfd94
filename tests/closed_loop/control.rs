//! Closed-loop checks of the tension laws on short runs (the full study is
//! `ttas reproduce-paper`): the tracking law's reduction with an exact and a wrong model,
//! the paper-principle law against free oscillation, the line damper's measured amplification,
//! and bounded commands for arbitrary measurements.

use proptest::prelude::*;
use ttas::control::{
    AirDamping, AllocationSettings, ConstantPretension, LineDamper, Measurement, NoControl,
    PlantModel, RateReference, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::Crane;
use ttas::metrics::SwingSummary;
use ttas::payload::Payload;
use ttas::ship::{ShipMotion, SineExcitation};
use ttas::simulation::{measure, simulate, Centre, Sample, SimConfig, StopReason, Window};
use ttas::statics::TensionBounds;
use ttas::swing::{HoistProfile, SwingModel, SwingState};

/// 40 s of Condition `c` at rope length `l` from `init`, measured over t ≥ 20 s.
fn run(c: u8, l: f64, law: &mut dyn TensionLaw<f64>, init: SwingState<f64>) -> SwingSummary<f64> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        SineExcitation::paper_condition(c).unwrap(),
    );
    let m = measure(
        &model,
        law,
        init,
        &SimConfig::paper(40.0).unwrap(),
        Window::at(20.0),
        &mut |_: &Sample<f64>| {},
    )
    .unwrap();
    assert_eq!(m.report.stop, StopReason::Finished);
    m.summary(Centre::Zero).unwrap()
}

fn tracking(plant: PlantModel<f64>) -> Tracking<f64> {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    Tracking::new(AllocationSettings::paper().with_plant(plant), gains, 0.02).unwrap()
}

fn min3(s: &SwingSummary<f64>) -> f64 {
    s.theta_amplitude.min(s.psi_amplitude).min(s.extent)
}

const REST: SwingState<f64> = SwingState::new(0.0, 0.0, 0.0, 0.0);

#[test]
fn tracking_law_suppresses_the_swing() {
    for c in 1..=3 {
        let without = run(c, 1.2, &mut NoControl, REST);
        let with = run(c, 1.2, &mut tracking(PlantModel::paper()), REST);
        let r = with.reduction_from(&without);
        // The full study measures ≥ 99.6 %; 95 % is the target.
        assert!(min3(&r) >= 95.0, "condition {c}: {r:?}");
    }
}

#[test]
fn tracking_law_tolerates_model_errors() {
    let without = run(1, 1.2, &mut NoControl, REST);
    for (mass, length) in [(-20.0, 0.0), (20.0, 0.0), (0.0, -20.0), (0.0, 20.0)] {
        let plant = PlantModel::paper()
            .with_mass_error_pct(mass)
            .unwrap()
            .with_hoist_length_error_pct(length)
            .unwrap();
        let r = run(1, 1.2, &mut tracking(plant), REST).reduction_from(&without);
        eprintln!("mass error {mass} %, rope-length error {length} %: {r:?}");
        // The bound for a ±20 % mass error; the same bound holds for the rope length.
        assert!(min3(&r) >= 85.0, "mass {mass} %, length {length} %: {r:?}");
    }
}

#[test]
fn air_damping_removes_free_swing() {
    // From an initial swing (θ 5°, ψ 3°) the paper's principle damps the free oscillation.
    let init = SwingState::new(5f64.to_radians(), 3f64.to_radians(), 0.0, 0.0);
    let without = run(1, 1.2, &mut NoControl, init);
    let mut law = AirDamping::new(AllocationSettings::paper(), 60.0).unwrap();
    let r = run(1, 1.2, &mut law, init).reduction_from(&without);
    assert!(r.theta_amplitude > 50.0 && r.psi_amplitude > 50.0, "{r:?}");
}

#[test]
fn line_damper_amplifies_the_swing_from_rest() {
    // The naive per-line damper on L̇_i (measured against the moving exits) increases the
    // swing in the paper's cases: this test pins the finding documented in reproduction.md.
    let without = run(2, 1.2, &mut NoControl, REST);
    let mut law = LineDamper::new(20.0, 60.0, TensionBounds::actuator_default()).unwrap();
    let r = run(2, 1.2, &mut law, REST).reduction_from(&without);
    eprintln!("line damper, condition 2, l = 1.2 m, from rest: {r:?}");
    assert!(
        r.theta_amplitude < -100.0 && r.psi_amplitude < -100.0,
        "{r:?}"
    );
}

#[test]
fn per_line_pretension_commands_each_line() {
    let mut law = ConstantPretension::per_line([35.0, 20.0, 25.0]).unwrap();
    let m = Measurement::<f64>::at_rest(1.2);
    assert_eq!(law.command(&m), [35.0, 20.0, 25.0]);
    // the one-level form is the per-line form with three equal values
    assert_eq!(
        ConstantPretension::new(20.0).unwrap(),
        ConstantPretension::per_line([20.0; 3]).unwrap()
    );
    assert!(ConstantPretension::per_line([20.0, -1.0, 20.0]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The damper's two rate references on the paper's moving ship: with bounds too wide to
    /// clamp, `T_i = T0 + c L̇_i`, so the command against the jib head is `T0 + c e_i·(Ḋ − Ṗ)`
    /// and against the exit point `T0 + c e_i·(Q̇_i − Ṗ)`, with Ḋ, Q̇_i, Ṗ from the model's
    /// own kinematics (independent of the law's rope-basis formula). Tolerance 1e-9 N on
    /// tensions of order 500 N: a few ulps of the velocities times c.
    #[test]
    fn damper_rate_references(theta in -0.4..0.4f64, psi in -0.4..0.4f64,
                              dtheta in -1.0..1.0f64, dpsi in -1.0..1.0f64,
                              t in 0.0..20.0f64, c in 0u8..3) {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(c + 1).unwrap(),
        );
        let q = SwingState::new(theta, psi, dtheta, dpsi);
        let m = Measurement::perfect(&model, t, &q, &[0.0; 3]).unwrap();
        // T0 = 500 N > c·|v| (|v| < 2 m/s here): never clamped at 0.
        let wide = TensionBounds::uniform(0.0, 1e6, 0.0).unwrap();
        let (t0, damping) = (500.0, 60.0);
        let mut exit = LineDamper::new(t0, damping, wide).unwrap();
        let mut head = exit.with_reference(RateReference::JibHead);
        prop_assert_eq!(exit.reference(), RateReference::ExitPoint);
        let k = model.crane_kinematics(t);
        let p = model.payload_motion_at(t, &q);
        let (ce, ch) = (exit.command(&m), head.command(&m));
        for i in 0..3 {
            let e = m.lines[i].direction;
            let want_exit = t0 + damping * e.dot(&(k.exits[i].velocity - p.velocity));
            let want_head = t0 + damping * e.dot(&(k.jib_head.velocity - p.velocity));
            prop_assert!((ce[i] - want_exit).abs() < 1e-9, "{} vs {want_exit}", ce[i]);
            prop_assert!((ch[i] - want_head).abs() < 1e-9, "{} vs {want_head}", ch[i]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Whatever the measurement (angles, rates, ship motion, rope length), the allocated laws
    /// command finite tensions within the bounds.
    #[test]
    fn commands_are_bounded(theta in -1.0..1.0f64, psi in -1.0..1.0f64,
                            rate in -3.0..3.0f64, ax in -0.3..0.3f64, ay in -0.3..0.3f64,
                            l in 0.3..3.0f64, t in 0.0..100.0f64) {
        let mut m = Measurement::at_rest(l);
        m.t = t;
        m.swing = SwingState::new(theta, psi, rate, -rate);
        m.ship = ShipMotion::sine_xy(ax, ay, 1.0, t);
        let mut laws: [Box<dyn TensionLaw<f64>>; 2] = [
            Box::new(tracking(PlantModel::paper())),
            Box::new(AirDamping::new(AllocationSettings::paper(), 60.0).unwrap()),
        ];
        for law in laws.iter_mut() {
            for x in law.command(&m) {
                prop_assert!(x.is_finite() && (5.0..=150.0).contains(&x), "{} gave {x}", law.name());
            }
        }
    }
}

/// The hard hoist floor in a sea violent enough to need it: a roll/pitch of 6.9° / 3.4° at
/// 4 rad/s (the jib head's vertical acceleration reaches about 0.7 g), the tracking law's mass
/// 30 % too high and not corrected, perfect sensing, 10 s. The guard alone (`0.35 m̂ g` of the
/// wrong mass) lets the hoist fall to 49.5 N, under 0.3 m g = 73.5 N of the true 25 kg; with
/// the floor held over a 30 % mass interval the law gives up swing reduction at 189 of 500
/// samples and the hoist stays above 73.5 N (measured 74.2 N: the floor is exact at each
/// sample for the commanded tensions; between samples the winch lag and the sea's change are
/// covered by the look-ahead over the lead's horizon, not bounded by it — hence no margin
/// below 73.5 N is allowed, and none is needed).
#[test]
fn the_hoist_floor_holds_with_a_wrong_mass_in_a_violent_sea() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::new(0.12, 0.06, 4.0).unwrap(),
    );
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let plant = PlantModel::paper().with_mass_error_pct(30.0).unwrap();
    let floor = 0.3 * 25.0 * 9.8;
    let config = SimConfig::paper(10.0).unwrap();
    let run = |settings: AllocationSettings<f64>| {
        let mut law = Tracking::new(settings, gains, 0.02).unwrap();
        let r = simulate(
            &model,
            &mut law,
            SwingState::zeros(),
            &config,
            &mut |_: &Sample<f64>| {},
        )
        .unwrap();
        assert_eq!(r.stop, StopReason::Finished);
        r
    };
    let guard = run(AllocationSettings::paper().with_plant(plant));
    assert!(
        guard.min_hoist_tension < floor,
        "{}",
        guard.min_hoist_tension
    );
    let held = run(AllocationSettings::paper()
        .with_plant(plant)
        .with_hoist_floor(0.3, 30.0)
        .unwrap());
    assert!(
        held.min_hoist_tension >= floor,
        "{}",
        held.min_hoist_tension
    );
    assert!(held.floor_limited_samples > guard.floor_limited_samples);
    assert_eq!(held.floor_out_of_reach_samples, 0);
    assert!(held.min_tension >= 5.0 - 1e-9 && held.max_tension <= 150.0 + 1e-9);
}
