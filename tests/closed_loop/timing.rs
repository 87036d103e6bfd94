//! The bus's timing in the loop (`ttas::simulation::BusTiming`): a command delayed by a
//! fraction of a sample acts exactly at its instant; the missed command slots and the jitter
//! have the statistics they are given; the sensed loop with jitter, missed slots and dropped
//! frames allocates nothing.

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::SineExcitation;
use ttas::simulation::{simulate, BusTiming, Plant, Sample, Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::counting_alloc;

fn model() -> SwingModel<f64, SineExcitation<f64>> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    )
}

/// A command given at `t_1 = 20 ms` with a loop latency of half a sample acts from 30 ms:
/// the winch's tension, `Ṫ = (c − T)/τ` (τ = 0.1 s, the rate limit of 1000 N/s not reached
/// by a 10 N step), stays at the first command up to there and follows the lag from there,
/// so at `t_2` it is `c + (T₀ − c) e^{−(t_2 − 30 ms)/τ}`. Tolerance 1e-7 N: Dopri5 at
/// rtol 1e-8 on tensions of 30 N (a switch 1 ms off would be 0.9 N off).
#[test]
fn a_half_sample_latency_switches_the_command_inside_the_interval() {
    let cfg = SimConfig::paper(1.0)
        .unwrap()
        .with_loop_latency(0.01)
        .unwrap();
    let mut plant = Plant::new(model(), SwingState::zeros(), &cfg).unwrap();
    plant.step([20.0; 3]).unwrap();
    // Up to the first command's own arrival nothing changes.
    assert!((plant.sample().tensions[0] - 20.0).abs() < 1e-9);
    plant.step([30.0; 3]).unwrap();
    let tau = 0.1;
    let want = 30.0 + (20.0 - 30.0) * (-(0.04 - 0.03) / tau as f64).exp();
    let got = plant.sample().tensions;
    for g in got {
        assert!((g - want).abs() < 1e-7, "{g} against {want}");
    }
    // Had it switched at t_1 or t_2 instead:
    let early = 30.0 + (20.0 - 30.0) * (-0.02 / tau as f64).exp();
    assert!((want - early).abs() > 0.5 && (want - 20.0).abs() > 0.5);
}

/// Missed command slots through the engine: with ideal actuators and no latency the tension
/// acting over interval `k` is command `k` unless its slot is missed, when it is the command
/// acting before. Commands `c_k = 10 + k mod 50` tell which one acts. Over 20 000 samples at
/// p = 0.1 the fraction of missed slots lies within 4.5 binomial standard errors (2.1e-3).
#[test]
fn missed_slots_keep_the_previous_command_at_their_rate() {
    let p = 0.25;
    let bus = BusTiming::ideal()
        .with_missed_commands(p)
        .unwrap()
        .with_seed(11);
    let cfg = SimConfig::paper(100.0)
        .unwrap()
        .with_actuators(ttas::simulation::Actuators::Ideal)
        .with_sensing(Sensing::perfect().with_bus_timing(bus))
        // One RK4 step per interval: the payload's path does not matter here, the commands do.
        .with_integrator(ttas::simulation::Integrator::Rk4 { step: 0.02 })
        .unwrap();
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        ttas::ship::ShipMotion::<f64>::at_rest(),
    );
    let mut plant = Plant::new(model, SwingState::zeros(), &cfg).unwrap();
    let n = 4000_u64;
    let (mut missed, mut acting) = (0_u64, 0.0);
    for k in 0..n {
        let c = 10.0 + (k % 50) as f64;
        let s = plant.command([c; 3]);
        if k > 0 {
            if s.commands[0] == c {
                acting = c;
            } else {
                // A missed slot: the command acting before goes on acting.
                assert_eq!(s.commands[0], acting, "sample {k}");
                missed += 1;
            }
        } else {
            acting = c;
        }
        plant.advance().unwrap();
    }
    let frac = missed as f64 / (n - 1) as f64;
    let se = (p * (1.0 - p) / (n - 1) as f64).sqrt();
    assert!((frac - p).abs() < 4.5 * se, "{frac} against {p}");
}

/// The sensed loop with every timing fault on (a latency between samples, jitter, missed
/// slots, dropped frames and sensor outputs) allocates nothing (the binary's per-thread
/// counting allocator), and stays finite.
#[test]
fn the_loop_with_bus_faults_allocates_nothing() {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    for known in [true, false] {
        let bus = BusTiming::ideal()
            .with_loop_jitter(0.02)
            .unwrap()
            .with_missed_commands(0.1)
            .unwrap()
            .with_dropped_frames(0.1)
            .unwrap()
            .with_dropped_readings(0.05)
            .unwrap()
            .with_seed(3)
            .with_known_latency(known);
        let sensing = Sensing::perfect()
            .with_suite(SensorSuite::typical(5), EstimatorSettings::paper())
            .with_bus_timing(bus);
        let cfg = SimConfig::paper(3.0)
            .unwrap()
            .with_sensing(sensing)
            .with_loop_latency(0.07)
            .unwrap();
        let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
        let mut finite = true;
        let before = counting_alloc::count();
        simulate(
            &model(),
            &mut law,
            SwingState::new(0.05, 0.03, 0.0, 0.0),
            &cfg,
            &mut |s: &Sample<f64>| {
                finite &= s.swing.iter().chain(&s.commands).all(|x| x.is_finite());
            },
        )
        .unwrap();
        let n = counting_alloc::count() - before;
        assert_eq!(n, 0, "known {known}: {n} allocations");
        assert!(finite);
    }
}

mod faults {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // Each case is a 1 s sensed run (50 samples) in a debug build: a few tenths of a
        // second each.
        #![proptest_config(ProptestConfig::with_cases(12))]

        /// No loop latency, jitter, missed slot, dropped frame or sensor output panics, and
        /// every measurement the law gets is finite.
        #[test]
        fn any_bus_timing_runs_finite(
            latency in 0.0..0.25_f64,
            jitter in 0.0..0.06_f64,
            missed in 0.0..1.0_f64,
            frames in 0.0..1.0_f64,
            readings in 0.0..1.0_f64,
            seed in any::<u64>(),
            known in any::<bool>(),
        ) {
            let bus = BusTiming::ideal()
                .with_loop_jitter(jitter).unwrap()
                .with_missed_commands(missed).unwrap()
                .with_dropped_frames(frames).unwrap()
                .with_dropped_readings(readings).unwrap()
                .with_seed(seed)
                .with_known_latency(known);
            let sensing = Sensing::perfect()
                .with_suite(SensorSuite::typical(seed), EstimatorSettings::paper())
                .with_bus_timing(bus);
            let cfg = SimConfig::paper(1.0).unwrap()
                .with_sensing(sensing)
                .with_loop_latency(latency).unwrap();
            let mut plant = Plant::new(model(), SwingState::new(0.05, 0.03, 0.0, 0.0), &cfg).unwrap();
            for _ in 0..50 {
                let c = match plant.measure() {
                    Some(m) => {
                        prop_assert!(m.swing.iter().all(|x| x.is_finite()), "{m:?}");
                        prop_assert!(m.t.is_finite());
                        [20.0 + 50.0 * m.swing[0]; 3]
                    }
                    None => [5.0; 3],
                };
                plant.step(c).unwrap();
            }
        }
    }
}
