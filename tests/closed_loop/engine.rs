//! The one engine: every combination of actuators × law evaluation × sensing × latency ×
//! hoisting runs or is refused with its typed error, and no setting is ignored; snapshots
//! replay a run bit for bit; a second payload model (the planar pendulum of
//! `tests/it/common/planar.rs`) runs through the same loop and agrees with the point mass
//! where both apply.

use nalgebra::SVector;
use proptest::prelude::*;
use ttas::control::{
    AllocationSettings, LineDamper, NoControl, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::{Crane, CraneRig};
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{
    simulate, Actuators, Integrator, LawEvaluation, Plant, Sample, Sensing, SimConfig, SimError,
    StopReason,
};
use ttas::statics::TensionBounds;
use ttas::swing::{HoistProfile, PayloadModel, PointMass, SwingModel, SwingState};

#[path = "../it/common/planar.rs"]
mod planar;
use planar::Planar;

fn model(hoist: HoistProfile<f64>) -> SwingModel<f64, SineExcitation<f64>> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        hoist,
        SineExcitation::paper_condition(1).unwrap(),
    )
}

fn run(config: &SimConfig<f64>, hoist: HoistProfile<f64>) -> Result<Vec<Sample<f64>>, SimError> {
    let mut law = LineDamper::new(30.0, 200.0, TensionBounds::actuator_default()).unwrap();
    let mut out = Vec::new();
    simulate(
        &model(hoist),
        &mut law,
        SwingState::new(0.05, -0.03, 0.0, 0.0),
        config,
        &mut |s: &Sample<f64>| out.push(*s),
    )?;
    Ok(out)
}

/// 2 actuators × 2 law evaluations × 2 sensings × 2 latencies × 2 hoist profiles: each runs or
/// is refused with the error naming its setting, and every setting that runs changes the run
/// (flipping it alone changes the samples).
#[test]
fn every_combination_runs_or_is_refused_and_none_is_ignored() {
    let sensed = Sensing::perfect().with_suite(SensorSuite::typical(4), EstimatorSettings::paper());
    let hoists = [
        HoistProfile::constant(1.2).unwrap(),
        HoistProfile::linear(1.2, -0.05).unwrap(),
    ];
    let config = |a: usize, l: usize, s: usize, d: usize| {
        let mut c = SimConfig::paper(4.0)
            .unwrap()
            .with_integrator(Integrator::Rk4 { step: 2e-3 })
            .unwrap()
            .with_actuators([Actuators::Winch, Actuators::Ideal][a])
            .with_law_evaluation([LawEvaluation::Sampled, LawEvaluation::Continuous][l]);
        if s == 1 {
            c = c.with_sensing(sensed);
        }
        if d == 1 {
            c = c.with_loop_latency(0.06).unwrap();
        }
        c
    };
    let mut runs = std::collections::BTreeMap::new();
    for a in 0..2 {
        for l in 0..2 {
            for s in 0..2 {
                for d in 0..2 {
                    for (h, hoist) in hoists.iter().enumerate() {
                        let got = run(&config(a, l, s, d), *hoist);
                        let refused = match (l, s, d) {
                            (1, 1, _) => Some("sensing"),
                            (1, 0, 1) => Some("loop_latency"),
                            _ => None,
                        };
                        match (refused, got) {
                            (Some(name), Err(e)) => assert_eq!(
                                e,
                                SimError::Unsupported {
                                    setting: name,
                                    with: "a continuous law"
                                }
                            ),
                            (None, Ok(samples)) => {
                                assert_eq!(samples.len(), 201, "{a}{l}{s}{d}{h}");
                                runs.insert((a, l, s, d, h), samples);
                            }
                            (r, g) => panic!("{a}{l}{s}{d}{h}: refused {r:?}, got {:?}", g.err()),
                        }
                    }
                }
            }
        }
    }
    assert_eq!(runs.len(), 2 * 2 * 2 * 2 * 2 - 2 * 3 * 2);
    let mut flips = 0;
    for (&(a, l, s, d, h), samples) in &runs {
        for other in [
            (1 - a, l, s, d, h),
            (a, 1 - l, s, d, h),
            (a, l, 1 - s, d, h),
            (a, l, s, 1 - d, h),
            (a, l, s, d, 1 - h),
        ] {
            if let Some(o) = runs.get(&other) {
                assert_ne!(
                    samples,
                    o,
                    "{:?} and {:?} gave the same run",
                    (a, l, s, d, h),
                    other
                );
                flips += 1;
            }
        }
    }
    assert!(flips >= 60, "{flips}");
}

/// Save at t = 17.3 s, run to 60 s, restore, run again: bit-identical, with the typical sensors
/// (noise on), 60 ms of latency and the tracking law.
#[test]
fn snapshot_at_17_3_s_replays_to_60_s_bit_for_bit() {
    let sensed =
        Sensing::perfect().with_suite(SensorSuite::typical(11), EstimatorSettings::paper());
    let cfg = SimConfig::paper(60.0)
        .unwrap()
        .with_sensing(sensed)
        .with_loop_latency(0.06)
        .unwrap();
    let m = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::paper_condition(3).unwrap(),
    );
    let mut plant = Plant::new(m, SwingState::new(0.05, 0.03, 0.0, 0.0), &cfg).unwrap();
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    plant.run(&mut law, 865, &mut |_: &Sample<f64>| {}).unwrap();
    assert!((plant.time() - 17.3).abs() < 1e-12);
    let saved = (plant.clone(), law);
    let mut first = Vec::new();
    let r1 = plant
        .run(&mut law, 3000 - 865, &mut |s: &Sample<f64>| first.push(*s))
        .unwrap();
    let (mut plant, mut law) = saved;
    let mut second = Vec::new();
    let r2 = plant
        .run(&mut law, 3000 - 865, &mut |s: &Sample<f64>| second.push(*s))
        .unwrap();
    assert_eq!(r1.stop, StopReason::Finished);
    assert_eq!(first.len(), 3000 - 865 + 1);
    assert_eq!(first, second);
    assert_eq!(r1, r2);
}

/// Driving the plant with the law's commands from outside gives `simulate`'s samples.
#[test]
fn a_caller_stepped_plant_is_simulate() {
    let cfg = SimConfig::paper(10.0).unwrap();
    let m = model(HoistProfile::constant(1.2).unwrap());
    let mut law = LineDamper::new(20.0, 20.0, TensionBounds::actuator_default()).unwrap();
    let mut want = Vec::new();
    simulate(
        &m,
        &mut law.clone(),
        SwingState::zeros(),
        &cfg,
        &mut |s: &Sample<f64>| want.push(*s),
    )
    .unwrap();
    let mut plant = Plant::new(m, SwingState::zeros(), &cfg).unwrap();
    let mut got = vec![];
    for k in 0..=500 {
        let c = law.command(&plant.measurement());
        got.push(plant.command(c));
        if k < 500 {
            plant.advance().unwrap();
        }
    }
    assert_eq!(got, want);
}

fn pitch_only() -> SineExcitation<f64> {
    // About the y axis only: the jib head (at y = 0) stays in the x0–z0 plane.
    SineExcitation::new(0.0, 6f64.to_radians(), std::f64::consts::PI / 3.0).unwrap()
}

/// The planar pendulum and the point mass, run under no control on a ship that moves the jib
/// head in the jib plane only, stay together (ψ stays zero for the point mass).
#[test]
fn the_planar_model_runs_through_the_engine_and_agrees_with_the_point_mass() {
    let ship = pitch_only();
    let d = Crane::paper().kinematics(&ship.ship_motion(0.7)).jib_head;
    assert!(d.position.y.abs() < 1e-12 && d.acceleration.y.abs() < 1e-12);
    let cfg = SimConfig::paper(20.0)
        .unwrap()
        .with_integrator(Integrator::Dopri5 {
            rtol: 1e-11,
            atol: 1e-13,
        })
        .unwrap();
    let rig = CraneRig::new(Crane::paper());
    let mut planar: Plant<f64, _, Planar, 2, 5> = Plant::with_model(
        rig,
        Planar::paper(),
        ship,
        SVector::<f64, 2>::new(0.1, 0.0),
        &cfg,
    )
    .unwrap();
    let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap());
    let mut point: Plant<f64, _> =
        Plant::with_model(rig, pm, ship, SwingState::new(0.1, 0.0, 0.0, 0.0), &cfg).unwrap();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    planar
        .run(&mut NoControl, 1000, &mut |s: &Sample<f64>| a.push(*s))
        .unwrap();
    point
        .run(&mut NoControl, 1000, &mut |s: &Sample<f64>| b.push(*s))
        .unwrap();
    assert_eq!(a.len(), 1001);
    let mut worst = 0.0_f64;
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.swing[1], 0.0);
        assert!(q.swing[1].abs() < 1e-12, "{}", q.swing[1]);
        worst = worst.max((p.swing[0] - q.swing[0]).abs());
        assert!((p.hoist_tension - q.hoist_tension).abs() < 1e-6);
        assert!((p.payload - q.payload).norm() < 1e-8);
    }
    // Two integrations at rtol 1e-11 of the same motion: the global error over 20 s is
    // ~1e-9 rad at most.
    assert!(worst < 1e-8 && worst > 0.0, "{worst}");
    assert!(a.iter().any(|s| s.swing[0] < -0.05), "the pendulum swings");
}

/// The planar pendulum and the point mass on elastic taglines (the lines' kinematics from
/// the seam's default `PayloadModel::lines`, the same equal commands on lines 2 and 3, which
/// are symmetric about the jib plane): the two stay together as without them, their tensions
/// the lines' stretch tensions (not the commands). Tolerance as above: two integrations of
/// the same motion at rtol 1e-11, 4 s.
#[test]
fn the_planar_model_runs_on_elastic_taglines_and_agrees_with_the_point_mass() {
    let lines = ttas::swing::ElasticTaglines::new(
        ttas::swing::ElasticRope::new(2e5, 100.0).unwrap(),
        2e-3,
        1.0,
    )
    .unwrap();
    let cfg = SimConfig::paper(4.0)
        .unwrap()
        .with_integrator(Integrator::Dopri5 {
            rtol: 1e-11,
            atol: 1e-13,
        })
        .unwrap()
        .with_taglines(lines);
    let (rig, ship) = (CraneRig::new(Crane::paper()), pitch_only());
    let mut planar: Plant<f64, _, Planar, 2, 5> = Plant::with_model(
        rig,
        Planar::paper(),
        ship,
        SVector::<f64, 2>::new(0.1, 0.0),
        &cfg,
    )
    .unwrap();
    let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap());
    let mut point: Plant<f64, _> =
        Plant::with_model(rig, pm, ship, SwingState::new(0.1, 0.0, 0.0, 0.0), &cfg).unwrap();
    let mut worst = 0.0_f64;
    for _ in 0..200 {
        planar.step([30.0, 20.0, 20.0]).unwrap();
        point.step([30.0, 20.0, 20.0]).unwrap();
        let (p, q) = (planar.sample(), point.sample());
        worst = worst.max((p.swing[0] - q.swing[0]).abs());
        assert!(q.swing[1].abs() < 1e-9, "{}", q.swing[1]);
        for i in 0..3 {
            assert!((p.tensions[i] - q.tensions[i]).abs() < 1e-4, "{p:?}\n{q:?}");
        }
        assert!((p.pay_out.unwrap()[0] - q.pay_out.unwrap()[0]).abs() < 1e-9);
    }
    assert!(worst < 1e-8, "{worst}");
    assert_ne!(planar.sample().tensions, [30.0, 20.0, 20.0]);
}

/// The planar model under a law, in every mode the engine runs, with its events: runs finish
/// and report the law's tensions.
#[test]
fn the_planar_model_runs_in_every_mode() {
    for actuators in [Actuators::Winch, Actuators::Ideal] {
        for eval in [LawEvaluation::Sampled, LawEvaluation::Continuous] {
            let cfg = SimConfig::paper(5.0)
                .unwrap()
                .with_actuators(actuators)
                .with_law_evaluation(eval);
            let mut plant: Plant<f64, _, Planar, 2, 5> = Plant::with_model(
                CraneRig::new(Crane::paper()),
                Planar::paper(),
                pitch_only(),
                SVector::<f64, 2>::new(0.1, 0.0),
                &cfg,
            )
            .unwrap();
            let mut law = LineDamper::new(30.0, 200.0, TensionBounds::actuator_default()).unwrap();
            let mut n = 0;
            let r = plant
                .run(&mut law, 250, &mut |_: &Sample<f64>| n += 1)
                .unwrap();
            assert_eq!(
                (r.stop, n),
                (StopReason::Finished, 251),
                "{actuators:?} {eval:?}"
            );
            assert!(r.min_tension >= 5.0 - 1e-9 && r.max_tension <= 150.0 + 1e-9);
            assert!(r.min_hoist_tension > 0.3 * 25.0 * 9.8);
        }
    }
}

proptest! {
    /// At ψ = 0 the point mass's θ̈ is the planar pendulum's, whatever the tensions (the
    /// out-of-plane pull only drives ψ̈): two formulations of the same equation.
    #[test]
    fn planar_and_point_mass_right_hand_sides_agree_in_the_plane(
        theta in -1.2..1.2_f64,
        theta_dot in -2.0..2.0_f64,
        t in 0.0..10.0_f64,
        tensions in prop::array::uniform3(0.0..200.0_f64),
    ) {
        let ship = pitch_only().ship_motion(t);
        let view = CraneRig::new(Crane::paper()).view::<false>(&ship);
        let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap());
        let mut d4 = SwingState::zeros();
        pm.derivative(t, &SwingState::new(theta, 0.0, theta_dot, 0.0), &view, &tensions, &mut d4).unwrap();
        let mut d2 = SVector::<f64, 2>::zeros();
        Planar::paper().derivative(t, &SVector::<f64, 2>::new(theta, theta_dot), &view, &tensions, &mut d2).unwrap();
        // |θ̈| ≲ 200 rad/s²; the two sum the pulls in different orders: ~1e-13 relative.
        prop_assert!((d4[2] - d2[1]).abs() < 1e-10 * (1.0 + d2[1].abs()), "{} vs {}", d4[2], d2[1]);
        prop_assert_eq!(d4[0], d2[0]);
    }
}
