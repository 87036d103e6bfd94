//! The heading law on the sensed rigid load: the typical crane suite with the typical load IMU
//! through the swing estimator and the load attitude filter (the pose the law gets is the
//! filter's attitude and rates, the centre of mass from the estimated hook), in a steady wind
//! with the ship at rest; the heading reference's outage (the filter coasting), and the
//! sensed rigid loop allocating nothing.

use nalgebra::{UnitQuaternion, Vector3};
use ttas::control::{AllocationSettings, HeadingGains, HeadingTracking, PlantModel};
use ttas::crane::{Crane, CraneRig};
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::{LoadImu, SensorSuite};
use ttas::ship::ShipMotion;
use ttas::simulation::{Plant, Sensing, SimConfig};
use ttas::swing::{HoistProfile, Inertia, RigidBody, RigidLoad, SwingState};
use ttas::wind::{DragLoad, MeanWind, Wind, WindLoad, WindProfile};

use crate::counting_alloc;

type Rigid = Plant<f64, ShipMotion<f64>, RigidBody<f64>, 13, 16>;

/// The heading study's load (`tests/closed_loop/heading.rs`).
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

fn law(setpoint: f64) -> HeadingTracking<f64> {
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

/// The rigid load at `yaw0` in a steady 10 m/s wind towards −45°, sensed by the typical suite
/// and load IMU, loop latency `latency` \[s\], the heading reference out over `outage`.
fn plant(yaw0: f64, latency: f64, outage: Option<(f64, f64)>, duration: f64) -> Rigid {
    let mean = MeanWind::new(10.0, (-45f64).to_radians(), WindProfile::uniform()).unwrap();
    let drag = DragLoad::new(Vector3::new(0.042, 0.48, 0.48), Vector3::new(0.1, 0.0, 0.0)).unwrap();
    let body = RigidBody::new(load(), HoistProfile::constant(1.2).unwrap())
        .with_wind(WindLoad::new(Wind::steady(mean), drag));
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw0),
        &Vector3::zeros(),
    );
    let suite = SensorSuite::typical(3).with_load_imu(Some(LoadImu::typical(Vector3::zeros(), 11)));
    let mut sensing = Sensing::perfect().with_suite(suite, EstimatorSettings::paper());
    if let Some((a, b)) = outage {
        sensing = sensing.with_heading_outage(a, b).unwrap();
    }
    let config = SimConfig::paper(duration)
        .unwrap()
        .with_sensing(sensing)
        .with_loop_latency(latency)
        .unwrap();
    Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        ShipMotion::at_rest(),
        y0,
        &config,
    )
    .unwrap()
}

/// What a sensed run measured: the largest true yaw error from `from_s` on \[deg\], the
/// samples whose filter estimate was coasting inside `window` and outside it, the tension range
/// and the hoist's minimum.
struct Run {
    worst_yaw_deg: f64,
    coasting_in: u64,
    coasting_out: u64,
    tensions: (f64, f64),
    hoist_min: f64,
}

fn run(plant: &mut Rigid, setpoint: f64, from_s: f64, window: (f64, f64)) -> Run {
    let mut law = law(setpoint);
    let mut r = Run {
        worst_yaw_deg: 0.0,
        coasting_in: 0,
        coasting_out: 0,
        tensions: (f64::INFINITY, f64::NEG_INFINITY),
        hoist_min: f64::INFINITY,
    };
    let n = (plant.config().duration() / 0.02).round() as usize;
    for _ in 0..n {
        let t = plant.time();
        if let Some(m) = plant.measure() {
            assert!(
                m.swing.iter().all(|x| x.is_finite()),
                "t = {t}: {:?}",
                m.swing
            );
            if let Some(p) = m.pose {
                assert!(p
                    .position
                    .iter()
                    .chain(p.attitude.coords.iter())
                    .all(|x| x.is_finite()));
            }
        }
        let status = plant.load_attitude().expect("a load attitude filter runs");
        assert!(status.estimate.yaw.is_finite() && status.estimate.yaw_sigma.is_finite());
        if t >= 1.0 && status.estimate.flags.coasting {
            if (window.0..window.1).contains(&t) {
                r.coasting_in += 1;
            } else {
                r.coasting_out += 1;
            }
        }
        let truth = plant.measurement().pose.expect("the true pose");
        if t >= from_s {
            let err = ttas::swing::unwrap_angle(setpoint, truth.yaw()) - setpoint;
            r.worst_yaw_deg = r.worst_yaw_deg.max(err.to_degrees().abs());
        }
        plant.step_law(&mut law).unwrap();
        let s = plant.sample();
        for c in s.tensions {
            r.tensions = (r.tensions.0.min(c), r.tensions.1.max(c));
        }
        r.hoist_min = r.hoist_min.min(s.hoist_tension);
    }
    assert!(plant.stopped().is_none(), "{:?}", plant.stopped());
    r
}

/// 10 s from the setpoint yaw with 20 ms of loop latency: the true yaw within 0.5° of the
/// setpoint from t = 2 s on (measured 0.26°: a margin of 1.9; 0.21° with no latency, 0.82° with
/// 40 ms, and with 60 ms the law loses the load and the hoist goes slack within 6 s), the
/// tensions within [5, 150] N, the hoist above 0.3 m g (measured 178 N against 73.5 N), no
/// coasting (the heading reference is up), every measurement finite.
#[test]
fn the_sensed_heading_run_holds_the_yaw() {
    let setpoint = 50f64.to_radians();
    let mut p = plant(setpoint, 0.02, None, 10.0);
    let r = run(&mut p, setpoint, 2.0, (0.0, 0.0));
    eprintln!(
        "sensed heading, 20 ms: worst yaw {:.3}°, T [{:.1}, {:.1}] N, F_R min {:.1} N",
        r.worst_yaw_deg, r.tensions.0, r.tensions.1, r.hoist_min
    );
    assert!(
        r.worst_yaw_deg < 0.5,
        "worst yaw error {}°",
        r.worst_yaw_deg
    );
    assert!(
        r.tensions.0 >= 5.0 - 1e-9 && r.tensions.1 <= 150.0 + 1e-9,
        "{:?}",
        r.tensions
    );
    assert!(r.hoist_min >= 0.3 * 25.0 * 9.8, "F_R min {}", r.hoist_min);
    assert_eq!(r.coasting_out, 0);
    let status = p.load_attitude().unwrap();
    // The filter starts at the first heading reading (10 Hz, one sample late).
    assert!(status.pose_given && status.samples >= 490, "{status:?}");
}

/// The heading reference out over [3, 7) s: the filter coasts from its 1 s timeout on to the
/// end of the outage (about 150 samples; measured 154) and at no other sample after the
/// start, and the yaw stays within 1° on the gyro (measured 0.44°).
#[test]
fn a_heading_outage_sets_the_coasting_flag() {
    let setpoint = 50f64.to_radians();
    let mut p = plant(setpoint, 0.02, Some((3.0, 7.0)), 10.0);
    let r = run(&mut p, setpoint, 2.0, (3.0, 7.2));
    eprintln!(
        "heading out 3-7 s: {} samples coasting ({} outside), worst yaw {:.3}°",
        r.coasting_in, r.coasting_out, r.worst_yaw_deg
    );
    assert!(
        (140..=160).contains(&r.coasting_in),
        "{} samples coasting",
        r.coasting_in
    );
    assert_eq!(r.coasting_out, 0);
    assert!(
        r.worst_yaw_deg < 1.0,
        "worst yaw error {}°",
        r.worst_yaw_deg
    );
    assert!(!p.load_attitude().unwrap().estimate.flags.coasting);
}

/// The sensed rigid loop (suite, load IMU, estimator, attitude filter, forecast, heading law,
/// the rigid body's integration) allocates nothing, counted on this thread.
#[test]
fn the_sensed_rigid_loop_allocates_nothing() {
    let setpoint = 50f64.to_radians();
    let mut p = plant(setpoint, 0.06, Some((0.5, 1.5)), 2.0);
    let mut law = law(setpoint);
    let before = counting_alloc::count();
    for _ in 0..100 {
        let _ = p.measure();
        p.step_law(&mut law).unwrap();
    }
    let n = counting_alloc::count() - before;
    assert_eq!(n, 0, "{n} allocations");
    assert!(p.load_attitude().unwrap().coasting_samples > 0);
}
