//! The tracking loop under a sensor error: Condition 2, l = 1.2 m, 60 s from rest measured over
//! 30–60 s, the law fed by `SensorSuite::typical` through the estimator with a 60 ms loop
//! latency, then by the same suite with an MRU attitude bias of 0.5° on both axes (one error
//! on top of the suite, as a data sheet gives it). Per suite: the reductions of θ and ψ
//! amplitude and of the trajectory's extent against the uncontrolled run, and the smallest
//! hoist tension. Every error over the study's nine regular cases: `ttas sensing-errors`.
//!
//! ```sh
//! cargo run --release --example sensing_errors
//! ```

use ttas::control::{AllocationSettings, NoControl, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::{MruChannel, SensorSuite};
use ttas::ship::SineExcitation;
use ttas::simulation::{measure, Centre, Sensing, SimConfig, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2)?,
        SineExcitation::paper_condition(2)?,
    );
    let config = SimConfig::paper(60.0)?;
    let window = Window::from_sample(30.0, &config);
    let start = SwingState::zeros();
    let none = measure(&model, &mut NoControl, start, &config, window, &mut |_| {})?;

    // The error: a bias on the MRU's two attitude channels, on top of the typical suite's noise.
    let typical = SensorSuite::<f64>::typical(1146);
    let mut mru = *typical.mru();
    for axis in [MruChannel::AngleX, MruChannel::AngleY] {
        let biased = mru.channel_specs()[axis as usize].with_bias(0.5_f64.to_radians())?;
        mru = mru.with_channel(axis, biased);
    }
    let estimator = EstimatorSettings::paper().with_process_noise(1e-5)?;
    for (label, suite) in [
        ("typical", typical),
        ("MRU bias 0.5°", typical.with_mru(mru)),
    ] {
        let sensed = config
            .with_sensing(Sensing::perfect().with_suite(suite, estimator))
            .with_loop_latency(0.06)?;
        let gains = TrackingGains::default_for(0.1, 0.02)?;
        let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
        let run = measure(&model, &mut law, start, &sensed, window, &mut |_| {})?;
        let r = run.reductions(&none, Centre::Zero).ok_or("no samples")?;
        println!(
            "{label:14} θ {:5.1} %  ψ {:5.1} %  trajectory {:5.1} %  min F_R {:5.1} N",
            r.reduction.theta_amplitude,
            r.reduction.psi_amplitude,
            r.reduction.extent,
            run.min_hoist_tension()
        );
    }
    Ok(())
}
