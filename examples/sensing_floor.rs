//! What the sensors alone cost: the tracking law under `SensorSuite::typical` with the ship
//! *still*, so that every motion of the payload is forced by sensor noise through the
//! estimator (the floor under any reduction), and the estimator's rms errors beside a run on
//! the true state for a few process-noise densities `q` of the swing filter.
//!
//! ```sh
//! cargo run --release --example sensing_floor            # l = 0.6 m, Condition 3, seed 1146
//! cargo run --release --example sensing_floor -- 1.2 1   # hoist length [m], condition
//! ```

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::{Crane, MountedCrane};
use ttas::estimation::{Estimator, EstimatorSettings};
use ttas::payload::Payload;
use ttas::sensors::{SensorSuite, Truth};
use ttas::ship::{ShipMotion, ShipMotionSource, SineExcitation};
use ttas::simulation::{measure, simulate, Centre, Sample, Sensing, SimConfig, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

const SEED: u64 = 1146;

fn tracking() -> Tracking<f64> {
    let gains = TrackingGains::default_for(0.1, 0.02).expect("valid");
    Tracking::new(AllocationSettings::paper(), gains, 0.02).expect("valid")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let l: f64 = args.get(1).map_or(Ok(0.6), |s| s.parse())?;
    let condition: u8 = args.get(2).map_or(Ok(3), |s| s.parse())?;
    let settings = EstimatorSettings::paper().with_process_noise(1e-5)?;

    // 1. Ship still: the swing the noise alone forces (measured over 30–60 s).
    let still = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l)?,
        ShipMotion::<f64>::at_rest(),
    );
    for latency in [0.0, 0.06] {
        let sensing = Sensing::perfect().with_suite(SensorSuite::typical(SEED), settings);
        let cfg = SimConfig::paper(60.0)?
            .with_sensing(sensing)
            .with_loop_latency(latency)?;
        let m = measure(
            &still,
            &mut tracking(),
            SwingState::zeros(),
            &cfg,
            Window::from_sample(30.0, &cfg),
            &mut |_: &Sample<f64>| {},
        )?;
        let s = m.summary(Centre::Zero).ok_or("no samples")?;
        println!(
            "ship still, l = {l} m, latency {:.0} ms: θ {:.4}°, ψ {:.4}°, extent {:.2} mm",
            latency * 1e3,
            s.theta_amplitude.to_degrees(),
            s.psi_amplitude.to_degrees(),
            s.extent * 1e3
        );
    }

    // 2. The estimator beside a tracking run on the true state (Condition `condition`, from a
    //    small swing): rms errors over t > 5 s per process-noise density.
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l)?,
        SineExcitation::paper_condition(condition)?,
    );
    let crane = MountedCrane::new(Crane::paper()).ok_or("the paper's crane is ship-fixed")?;
    for q in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        let mut suite =
            SensorSuite::typical(SEED).with_mru_point(Estimator::jib_head_in_ship(&crane))?;
        let mut est = Estimator::new(crane, &suite, settings.with_process_noise(q)?)?;
        let (mut se, mut n) = ([0.0_f64; 4], 0.0);
        let cfg = SimConfig::paper(30.0)?;
        simulate(
            &model,
            &mut tracking(),
            SwingState::new(0.05, 0.03, 0.0, 0.0),
            &cfg,
            &mut |s: &Sample<f64>| {
                let truth = Truth {
                    t: s.t,
                    ship: model.ship().ship_motion(s.t),
                    swing: s.swing,
                    line_lengths: [s.hoist_length, s.lengths[0], s.lengths[1], s.lengths[2]],
                    line_rates: [0.0, s.rates[0], s.rates[1], s.rates[2]],
                    tensions: [s.hoist_tension, s.tensions[0], s.tensions[1], s.tensions[2]],
                };
                if let Some(Ok(e)) = suite.sample(s.t, &truth).map(|r| est.update(&r))
                    && s.t > 5.0
                {
                    for (i, v) in se.iter_mut().enumerate() {
                        *v += (e.swing[i] - s.swing[i]).powi(2);
                    }
                    n += 1.0;
                }
            },
        )?;
        let rms = se.map(|v| (v / n).sqrt());
        println!(
            "q = {q:.0e} rad²/s³: rms error θ {:.2e} rad, ψ {:.2e} rad, θ̇ {:.2e} rad/s, ψ̇ {:.2e} rad/s",
            rms[0], rms[1], rms[2], rms[3]
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `cargo test --examples` runs the example once.
    #[test]
    fn runs() {
        super::main().expect("the example runs");
    }
}
