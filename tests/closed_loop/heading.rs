//! The heading law in the closed loop (short runs; the study is `ttas reproduce-paper`'s
//! heading section): a rigid load's yaw held through a step in the wind's direction, and the
//! measurement's pose (the rigid body's with perfect sensing, none for the point mass).

use nalgebra::{UnitQuaternion, Vector3};
use ttas::control::{
    AllocationSettings, CommandLimit, HeadingGains, HeadingTracking, PlantModel, TensionLaw,
};
use ttas::crane::{Crane, CraneRig};
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::ShipMotion;
use ttas::simulation::{Plant, Sensing, SimConfig};
use ttas::swing::{HoistProfile, Inertia, PointMass, RigidBody, RigidLoad, SwingState};
use ttas::wind::{DragLoad, MeanWind, Wind, WindLoad, WindProfile};

/// The study's load: a 2 m box, 25 kg, the sling apex 0.6 m above its centre of mass, lines 1
/// and 2 at its ends, 3 at its middle.
fn load() -> RigidLoad<f64> {
    RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).unwrap(),
    )
    .with_hook(Vector3::new(0.0, 0.0, 0.6))
    .unwrap()
    .with_attachments([
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, 0.0, 0.0),
        Vector3::new(0.0, 0.1, 0.0),
    ])
    .unwrap()
}

/// A steady 10 m/s wind blowing towards `direction_deg`, on the study's drag (the centre of
/// pressure 0.1 m along the body x axis: the wind turns the load).
fn wind(direction_deg: f64) -> WindLoad<f64> {
    let mean = MeanWind::new(10.0, direction_deg.to_radians(), WindProfile::uniform()).unwrap();
    let drag = DragLoad::new(Vector3::new(0.042, 0.48, 0.48), Vector3::new(0.1, 0.0, 0.0)).unwrap();
    WindLoad::new(Wind::steady(mean), drag)
}

fn heading_law(setpoint: f64) -> HeadingTracking<f64> {
    let settings =
        AllocationSettings::paper().with_plant(PlantModel::new(Payload::paper(), Crane::paper()));
    HeadingTracking::new(
        settings,
        &load(),
        HeadingTracking::<f64>::default_swing_gains(),
        HeadingGains::paper(),
        0.02,
    )
    .unwrap()
    .with_setpoint(setpoint)
    .unwrap()
}

/// The wind swings from −45° to −15° at t = 4 s: the law holds the yaw within 1° of its
/// setpoint after the first second, and within 0.5° at the end of each 4 s stretch; the
/// tensions stay in their bounds and the hoist above 0.3 m g. (Without control the same wind
/// turns the load by tens of degrees: the study's uncontrolled runs.)
#[test]
fn the_yaw_is_held_through_a_step_in_the_wind_direction() {
    let (worst, at_ends) = through_a_wind_step(heading_law(50f64.to_radians()));
    assert!(worst < 1.0, "worst yaw error {worst}°");
    assert!(at_ends.iter().all(|e| *e < 0.5), "{at_ends:?}");
}

/// The same wind step under the LQR heading law (its default weights): the yaw within 1° of
/// its setpoint after the first second (measured 0.77°, just after the step) and within 0.5°
/// at the end of each stretch (measured 0.13°, 0.001°), the tensions in their bounds, the
/// hoist above 0.3 m g.
#[test]
fn the_lqr_law_holds_the_yaw_through_a_step_in_the_wind_direction() {
    use ttas::control::HeadingLqr;
    let settings =
        AllocationSettings::paper().with_plant(PlantModel::new(Payload::paper(), Crane::paper()));
    let law = HeadingLqr::new(settings, &load(), 2f64.to_radians(), 0.02)
        .unwrap()
        .with_setpoint(50f64.to_radians())
        .unwrap();
    let (worst, at_ends) = through_a_wind_step(law);
    println!("worst {worst:.3}°, at the ends {at_ends:?}");
    assert!(worst < 1.0, "worst yaw error {worst}°");
    assert!(at_ends.iter().all(|e| *e < 0.5), "{at_ends:?}");
}

/// 8 s at the 50° setpoint in still water, the steady wind stepping from −45° to −15° at 4 s,
/// under `law`: every command within [5, 150] N, the hoist above 0.3 m g, the law never in its
/// fallback; returns the largest yaw error after 1 s and the errors at the end of each 4 s
/// stretch \[deg\].
fn through_a_wind_step(mut law: impl TensionLaw<f64>) -> (f64, Vec<f64>) {
    let setpoint = 50f64.to_radians();
    let body = RigidBody::new(load(), HoistProfile::constant(1.2).unwrap()).with_wind(wind(-45.0));
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::from_axis_angle(&Vector3::z_axis(), setpoint),
        &Vector3::zeros(),
    );
    let config = SimConfig::paper(8.0).unwrap();
    let mut plant: Plant<f64, _, RigidBody<f64>, 13, 16> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        ShipMotion::at_rest(),
        y0,
        &config,
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    let mut at_ends = Vec::new();
    let floor = 0.3 * 25.0 * 9.8;
    for k in 0..400 {
        if k == 200 {
            plant
                .update_model(|b| *b = b.clone().with_wind(wind(-15.0)))
                .unwrap();
        }
        let m = plant.measure().expect("perfect sensing");
        let pose = m.pose.expect("a rigid load's pose");
        let err = (pose.yaw() - setpoint).to_degrees().abs();
        if k >= 50 {
            worst = worst.max(err);
        }
        if k == 199 || k == 399 {
            at_ends.push(err);
        }
        plant.step_law(&mut law).unwrap();
        let s = plant.sample();
        assert!(
            s.hoist_tension >= floor,
            "t = {}: F_R = {}",
            s.t,
            s.hoist_tension
        );
        assert!(
            s.commands.iter().all(|c| (5.0..=150.0).contains(c)),
            "{:?}",
            s.commands
        );
        assert_ne!(law.last_limit(), CommandLimit::Fallback);
    }
    assert!(plant.stopped().is_none(), "{:?}", plant.stopped());
    (worst, at_ends)
}

/// Perfect sensing gives the rigid load's pose (the plant's own), the point mass none; with a
/// sensor suite there is no pose, and the heading law falls back to its pretension (no NaN).
#[test]
fn the_measurement_carries_the_rigid_pose_only_with_perfect_sensing() {
    let body = RigidBody::new(load(), HoistProfile::constant(1.2).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(0.05, 0.0, 0.0, 0.0),
        &UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.8),
        &Vector3::zeros(),
    );
    let rig = CraneRig::new(Crane::paper());
    let config = SimConfig::paper(1.0).unwrap();
    let mut rigid: Plant<f64, _, RigidBody<f64>, 13, 16> =
        Plant::with_model(rig, body.clone(), ShipMotion::at_rest(), y0, &config).unwrap();
    let m = rigid.measure().unwrap();
    let pose = m.pose.expect("pose");
    assert!((pose.yaw() - 0.8).abs() < 1e-12);
    assert_eq!(rigid.measurement().pose, Some(pose));

    let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap());
    let mut point: Plant<f64, _, PointMass<f64>, 4, 7> =
        Plant::with_model(rig, pm, ShipMotion::at_rest(), SwingState::zeros(), &config).unwrap();
    assert_eq!(point.measure().unwrap().pose, None);
    assert_eq!(point.measurement().pose, None);

    let sensed = config.with_sensing(
        Sensing::perfect().with_suite(SensorSuite::typical(3), EstimatorSettings::paper()),
    );
    let mut rigid: Plant<f64, _, RigidBody<f64>, 13, 16> =
        Plant::with_model(rig, body, ShipMotion::at_rest(), y0, &sensed).unwrap();
    let mut law = heading_law(0.8);
    for _ in 0..20 {
        if let Some(m) = rigid.measure() {
            assert_eq!(m.pose, None);
            let t = law.command(&m);
            assert_eq!(t, [20.0; 3]);
            assert_eq!(law.last_limit(), CommandLimit::Fallback);
        }
        rigid.step_law(&mut law).unwrap();
    }
}

/// The LQR heading law (`HeadingLqr`) in the heading study's sea: the paper's irregular sea
/// (`VesselMotion::paper_irregular`), the study's steady 10 m/s wind at −45° and elastic hoist
/// (EA 1e5 N, 500 N s/m), from a swing (θ 5°, ψ 3°) at 40°, the setpoint 50° reached at
/// 2°/s, 10 s. Here the channel-by-channel `HeadingTracking` (paper gains) falls back to its
/// pretension at 0.66 s (its held pose, searched again at each moving reference, is not
/// holdable on the way to the setpoint), and in the study it slackened the hoist from 8.9 s;
/// this law keeps the hoist above the study's floor 0.3 m g = 73.5 N (measured 85.6 N), every
/// command within [5, 150] N (measured [5.0, 70.3] N), and from 5 s on the load's tilt on its
/// sling within 4° (measured 2.94°) and the yaw within 2.5° of the setpoint (measured 1.29°;
/// 1.30° with its feedforwards' residuals weighed alike, 1.70° with the hook offset's
/// integrals and without the hoist's weight in the design). A
/// heavier hoist weight (`σ_h` = 5 N, 10 N) lets the hoist fall to 42.5 N, 71.0 N at 0.24 s
/// here, as the released swing meets the soft start.
#[test]
fn the_lqr_law_keeps_the_hoist_taut_in_the_study_sea() {
    use ttas::control::HeadingLqr;
    use ttas::ship::VesselMotion;
    use ttas::swing::{ElasticRope, HoistRope};
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    let body = RigidBody::new(load(), HoistProfile::constant(1.2).unwrap())
        .with_wind(wind(-45.0))
        .with_hoist_rope(HoistRope::Elastic(ElasticRope::new(1e5, 500.0).unwrap()));
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(5f64.to_radians(), 3f64.to_radians(), 0.0, 0.0),
        &UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 40f64.to_radians()),
        &Vector3::zeros(),
    );
    let config = SimConfig::paper(10.0).unwrap();
    let mut plant: Plant<f64, _, RigidBody<f64>, 13, 16> =
        Plant::with_model(CraneRig::new(Crane::paper()), body, sea, y0, &config).unwrap();
    let setpoint = 50f64.to_radians();
    let settings =
        AllocationSettings::paper().with_plant(PlantModel::new(Payload::paper(), Crane::paper()));
    let mut law = HeadingLqr::new(settings, &load(), 2f64.to_radians(), 0.02)
        .unwrap()
        .with_setpoint(setpoint)
        .unwrap();
    let (mut hoist, mut tilt, mut yaw_err) = (f64::INFINITY, 0.0_f64, 0.0_f64);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut prev: Option<f64> = None;
    let mut t_hoist = 0.0;
    for _ in 0..500 {
        let m = plant.measure().expect("perfect sensing");
        let p = m.pose.expect("a rigid load's pose");
        let yaw = prev.map_or(p.yaw(), |q| ttas::swing::unwrap_angle(q, p.yaw()));
        prev = Some(yaw);
        if m.t >= 5.0 {
            let (roll, pitch, _) = p.attitude.euler_angles();
            tilt = tilt.max(roll.abs().max(pitch.abs()).to_degrees());
            yaw_err = yaw_err.max((yaw - setpoint).to_degrees().abs());
        }
        plant.step_law(&mut law).unwrap();
        let s = plant.sample();
        if s.hoist_tension < hoist {
            t_hoist = s.t;
        }
        hoist = hoist.min(s.hoist_tension);
        for t in s.commands {
            lo = lo.min(t);
            hi = hi.max(t);
        }
        assert_ne!(law.last_limit(), CommandLimit::Fallback, "t = {}", s.t);
    }
    println!("hoist min {hoist:.1} N at {t_hoist:.2} s, T [{lo:.1}, {hi:.1}] N, tilt {tilt:.2}°, yaw {yaw_err:.2}°");
    assert!(plant.stopped().is_none(), "{:?}", plant.stopped());
    assert!(hoist >= 0.3 * 25.0 * 9.8, "hoist min {hoist} N");
    assert!(lo >= 5.0 - 1e-9 && hi <= 150.0 + 1e-9, "[{lo}, {hi}]");
    assert!(tilt <= 4.0, "tilt {tilt}°");
    assert!(yaw_err <= 2.5, "yaw {yaw_err}°");
}

/// The LQR heading law's command allocates nothing (counted on this thread), its design at the
/// first sample included: 50 samples of the study's load in the steady wind, the ship at rest.
#[test]
fn the_lqr_law_allocates_nothing() {
    use ttas::control::HeadingLqr;
    let setpoint = 50f64.to_radians();
    let body = RigidBody::new(load(), HoistProfile::constant(1.2).unwrap()).with_wind(wind(-45.0));
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::from_axis_angle(&Vector3::z_axis(), setpoint),
        &Vector3::zeros(),
    );
    let config = SimConfig::paper(1.0).unwrap();
    let mut plant: Plant<f64, _, RigidBody<f64>, 13, 16> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        ShipMotion::at_rest(),
        y0,
        &config,
    )
    .unwrap();
    let settings =
        AllocationSettings::paper().with_plant(PlantModel::new(Payload::paper(), Crane::paper()));
    let mut law = HeadingLqr::new(settings, &load(), 2f64.to_radians(), 0.02)
        .unwrap()
        .with_setpoint(setpoint)
        .unwrap();
    let m = plant.measure().expect("perfect sensing");
    let before = crate::counting_alloc::count();
    let mut t = [0.0; 3];
    for _ in 0..50 {
        t = law.command(&m);
    }
    let n = crate::counting_alloc::count() - before;
    assert_eq!(n, 0, "{n} allocations");
    assert!(t.iter().all(|x| x.is_finite()), "{t:?}");
    assert_ne!(law.last_limit(), CommandLimit::Fallback);
}
