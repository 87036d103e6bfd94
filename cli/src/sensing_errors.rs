//! `ttas sensing-errors`: the tracking loop under per-channel sensor errors: `SensorSuite::typical`
//! with, on top, one error at a time as a data sheet or an installation gives it — an MRU
//! attitude bias of 0.5° (both axes, or one), a winch-encoder zero offset of ±5 mm (every line,
//! or the hoist's alone), a load-cell gain error of ±5 % (every cell), the noise ×2 and ×5, a 1°
//! MRU yaw misalignment — and the suite with one noise stream per channel.
//!
//! Cases: the study's regular cases (Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, 60 s from rest
//! measured over 30–60 s); 60 ms loop latency; sensor seed 1146; estimator process noise 1e-5
//! (the study's); mass feedback on; Table 1 payload. Per sensor case: the reductions of θ and ψ
//! amplitude and of the trajectory's extent against the uncontrolled run, as the mean over the
//! nine cases and the worst case (the smallest of the three in any case), and the smallest
//! hoist tension against 0.3 m g.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- sensing-errors            # every sensor case
//! cargo run --release -p ttas-cli -- sensing-errors "MRU bias"  # the cases whose label has it
//! ```

use ttas::control::{AllocationSettings, NoControl};
use ttas::payload::Payload;
use ttas::sensors::{MruChannel, SensorSuite};
use ttas::simulation::{Sensing, SimConfig};

use crate::sensed_cases::{
    cell_gain, encoder_offset, estimator, failed_as_cli, mru_bias, noise_times, regular_cases, run,
    sensed, tracking, Error, Tally, EVERY_SENSOR, SEED,
};

/// The sensor cases: a label and the suite.
fn suites() -> Result<Vec<(&'static str, SensorSuite<f64>)>, Error> {
    let typical = SensorSuite::<f64>::typical(SEED);
    let deg = core::f64::consts::PI / 180.0;
    let bias = 0.5 * deg;
    let yaw = typical.with_mru(
        typical
            .mru()
            .with_misalignment(nalgebra::Vector3::new(0.0, 0.0, deg))?,
    );
    let (x, y) = (MruChannel::AngleX, MruChannel::AngleY);
    Ok(vec![
        ("typical", typical),
        ("per-channel streams", typical.with_channel_streams()),
        ("noise x2", noise_times(typical, 2.0, EVERY_SENSOR)?),
        ("noise x5", noise_times(typical, 5.0, EVERY_SENSOR)?),
        ("MRU bias 0.5° x,y", mru_bias(typical, &[x, y], bias)?),
        ("MRU bias 0.5° x", mru_bias(typical, &[x], bias)?),
        ("MRU bias 0.5° y", mru_bias(typical, &[y], bias)?),
        ("MRU yaw 1°", yaw),
        (
            "encoders -5 mm",
            encoder_offset(typical, &[0, 1, 2, 3], -0.005)?,
        ),
        (
            "encoders +5 mm",
            encoder_offset(typical, &[0, 1, 2, 3], 0.005)?,
        ),
        ("hoist enc -5 mm", encoder_offset(typical, &[0], -0.005)?),
        ("hoist enc +5 mm", encoder_offset(typical, &[0], 0.005)?),
        ("load cells +5 %", cell_gain(typical, 0.05)?),
        ("load cells -5 %", cell_gain(typical, -0.05)?),
    ])
}

/// `ttas sensing-errors`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "The tracking loop under per-channel sensor errors (MRU bias and yaw, encoder offsets, load-cell gains, noise), nine regular cases"
)]
pub struct Args {
    /// Keep only the sensor cases whose label contains this (default: every case).
    #[arg(value_name = "CASE")]
    only: Option<String>,
}

/// Runs the study and prints its table.
pub fn main(a: Args) -> Result<(), crate::error::CliError> {
    failed_as_cli(study(a.only.as_deref().unwrap_or_default()))
}

fn study(only: &str) -> Result<(), Error> {
    let payload = Payload::<f64>::paper();
    let floor = 0.3 * payload.mass() * payload.gravity();
    let estimator = estimator()?;
    let mut cases = Vec::new();
    for (name, model) in regular_cases()? {
        let (none, _) = run(&model, &mut NoControl, &SimConfig::paper(60.0)?, 30.0)?;
        cases.push((name, model, none));
    }
    println!("60 ms, seed {SEED}, 9 regular cases; 0.3 m g = {floor:.1} N");
    println!("sensors              | mean θ %  ψ %  traj % | worst %  (case)       | min F_R N");
    for (label, suite) in suites()? {
        if !label.contains(only) {
            continue;
        }
        let config = sensed(60.0, Sensing::perfect().with_suite(suite, estimator), 0.06)?;
        let mut tally = Tally::new(cases.len());
        let mut min_fr = f64::INFINITY;
        for (name, model, none) in &cases {
            let mut law = tracking(AllocationSettings::paper())?;
            let (s, r) = run(model, &mut law, &config, 30.0)?;
            tally.push(name, &s.reduction_from(none));
            min_fr = min_fr.min(r.min_hoist_tension);
        }
        let (mean, worst) = (tally.mean, &tally.worst);
        println!(
            "{label:20} | {:6.1} {:5.1} {:6.1} | {:6.1}  ({:10}) | {min_fr:7.1}{}",
            mean[0],
            mean[1],
            mean[2],
            worst.value,
            worst.case,
            if min_fr < floor { " below 0.3 m g" } else { "" }
        );
    }
    Ok(())
}
