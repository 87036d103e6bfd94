//! The integrator's work in the sensed loop against the noise of the sensors.
//!
//! The tracking law in the crate's realistic loop (winches with τ = 0.1 s, 50 Hz, Dopri5 at
//! `rtol = 1e-8`, `atol = 1e-10`) for 60 s of Condition 1, with perfect sensing and with the
//! typical suite's noise figures scaled by `k` (no bias, no quantisation, the suite's own rates
//! and sensor latencies, no loop latency, seed 1146), and again with ideal actuators. Each row
//! prints the right-hand sides, accepted and rejected steps, the ratio to the perfect loop, and
//! the mean distance `|c − T|` between the new command and the tension at each sample (with
//! ideal actuators: the mean command change between samples) — the size of the fresh transient
//! each sample starts.
//!
//! ```sh
//! cargo run --release --example sensing_work
//! ```
//!
//! What it shows (`docs/benchmarks.md`, "Sensed against perfect"): the extra work is a
//! threshold, not a slope. Already at 3 % of the typical noise the winch loop needs about three
//! Dormand–Prince steps per 20 ms interval instead of 1.8, and from there to three times the
//! typical noise the work grows by 10 % only. With ideal actuators (the tension a step function
//! held on each interval) the noise costs nothing until the commands themselves swing by tens of
//! newtons.

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::{
    ChannelSpec, Encoders, LoadCells, Mru, MruSpec, RopeAngleSensor, SensorSuite, Timing,
};
use ttas::ship::SineExcitation;
use ttas::simulation::{simulate, Actuators, Sample, Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

type Error = Box<dyn std::error::Error>;

/// The typical suite's noise figures (`SensorSuite::typical`) times `k`, unbiased and
/// unquantised, at the suite's rates and latencies.
fn scaled_suite(k: f64, seed: u64) -> Result<SensorSuite<f64>, Error> {
    let deg = std::f64::consts::PI / 180.0;
    let spec = |sigma: f64| ChannelSpec::new(sigma * k, 0.0, 0.0);
    let at_100hz = |latency| Timing::new(100.0, latency);
    let mru = Mru::new(
        MruSpec {
            angle: spec(0.01 * deg)?,
            angle_rate: spec(0.05 * deg)?,
            acceleration: spec(0.01)?,
            point: nalgebra::Vector3::zeros(),
        },
        at_100hz(1)?,
        seed,
    )?;
    let encoders = Encoders::new(spec(0.5e-3)?, Some(spec(2e-3)?), at_100hz(0)?, seed + 1)?;
    let load_cells = LoadCells::new(spec(1.0)?, spec(0.2)?, at_100hz(1)?, seed + 2)?;
    let rope_angle = RopeAngleSensor::new(spec(0.1 * deg)?, Timing::new(50.0, 2)?, seed + 3)?;
    Ok(SensorSuite::new(
        mru,
        encoders,
        load_cells,
        Some(rope_angle),
    ))
}

/// One 60 s run: `(right-hand sides, accepted, rejected, mean transient size)`.
fn run(
    model: &SwingModel<f64, SineExcitation<f64>>,
    ideal: bool,
    k: Option<f64>,
) -> Result<(u64, u64, u64, f64), Error> {
    let gains = TrackingGains::default_for(0.1, 0.02)?;
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
    let mut config = SimConfig::paper(60.0)?;
    if ideal {
        config = config.with_actuators(Actuators::Ideal);
    }
    if let Some(k) = k {
        let sensing =
            Sensing::perfect().with_suite(scaled_suite(k, 1146)?, EstimatorSettings::paper());
        config = config.with_sensing(sensing);
    }
    let (mut sum, mut count, mut previous) = (0.0, 0u32, [0.0; 3]);
    let report = simulate(
        model,
        &mut law,
        SwingState::new(0.087, 0.052, 0.0, 0.0),
        &config,
        &mut |s: &Sample<f64>| {
            for ((last, command), tension) in previous.iter_mut().zip(s.commands).zip(s.tensions) {
                let reference = if ideal { *last } else { tension };
                sum += (command - reference).abs();
                count += 1;
                *last = command;
            }
        },
    )?;
    let st = report.stats;
    Ok((
        st.n_eval,
        st.n_accepted,
        st.n_rejected,
        sum / f64::from(count.max(1)),
    ))
}

fn main() -> Result<(), Error> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2)?,
        SineExcitation::paper_condition(1)?,
    );
    println!("| actuators | sensing | right-hand sides | accepted | rejected | ratio | mean transient [N] |");
    println!("|---|---|---|---|---|---|---|");
    for ideal in [false, true] {
        let mut base = None;
        for k in [
            None,
            Some(0.01),
            Some(0.03),
            Some(0.1),
            Some(0.3),
            Some(1.0),
            Some(3.0),
        ] {
            let (n, acc, rej, dc) = run(&model, ideal, k)?;
            let base = *base.get_or_insert(n);
            let sensing = k.map_or("perfect".to_owned(), |k| format!("typical × {k}"));
            let actuators = if ideal { "ideal" } else { "winches" };
            println!(
                "| {actuators} | {sensing} | {n} | {acc} | {rej} | ×{:.2} | {dc:.2} |",
                n as f64 / base as f64
            );
        }
    }
    Ok(())
}
