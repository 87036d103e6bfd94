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
