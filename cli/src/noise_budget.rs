//! `ttas noise-budget`: where the sensed loop's command noise comes from, and the floor the noise alone sets: the
//! tracking law under `SensorSuite::typical` (C3, l = 0.6 m, 60 ms, seed 1146, estimator process
//! noise 1e-5) with the estimator's noise rejection off (`old`: the MRU's raw `D̈`, no line
//! speeds, the load cells as read, the process noise `q` alone), in stages, or on (`new`,
//! `EstimatorSettings::paper`'s, its inputs' noise in `q` included), and one sensor
//! channel at a time made exact. Per variant: the trajectory reduction, the extent with the ship
//! still (the noise alone), the command's step rms from sample to sample, and the law's inputs'
//! steps in newtons of the wanted resultant (`m̂ kp l Δθ`, `m̂ kd l Δθ̇`, `m̂ ΔD̈`) before the
//! law's lead multiplies them. Then the floor: the extent the noise alone forces with the ship
//! still at noise ×1 and ×2 (every channel, as `ttas envelope`'s noise axis) for seeds 1146 and
//! 1, and the reduction it leaves of the uncontrolled extent.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- noise-budget
//! ```

use ttas::control::{
    AllocationSettings, CommandLimit, Measurement, NoControl, TensionLaw, Tracking,
};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::metrics::SwingSummary;
use ttas::payload::Payload;
use ttas::sensors::{ChannelSpec, Encoders, LoadCells, Mru, MruChannel, NoiseSource, SensorSuite};
use ttas::ship::{ShipMotion, ShipMotionSource, SineExcitation};
use ttas::simulation::{Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel};

use crate::sensed_cases::{
    estimator, failed_as_cli, noise_times, run_observed, sensed, tracking, Error, StepRms,
    EVERY_SENSOR, SEED,
};

/// The tracking law, recording the inputs it was given.
struct Recording {
    law: Tracking<f64>,
    seen: Vec<Measurement<f64>>,
}

impl TensionLaw<f64> for Recording {
    fn name(&self) -> &'static str {
        "recording"
    }
    fn command(&mut self, m: &Measurement<f64>) -> [f64; 3] {
        self.seen.push(*m);
        self.law.command(m)
    }
    fn reset(&mut self) {
        self.law.reset();
        self.seen.clear();
    }
    fn last_limit(&self) -> CommandLimit {
        self.law.last_limit()
    }
    fn set_mass_estimate(&mut self, mass: f64) {
        self.law.set_mass_estimate(mass);
    }
}

/// One run measured over 30–60 s: its summary and its commands' step rms \[N\].
fn run<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
) -> Result<(SwingSummary<f64>, f64), Error> {
    let mut steps = StepRms::default();
    let (summary, _) = run_observed(model, law, config, 30.0, &mut |s| steps.push(s.commands))?;
    Ok((summary, steps.rms()))
}

/// `ttas noise-budget`: the command line (no arguments).
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "Where the sensed loop's command noise comes from, one sensor channel at a time, and the floor the noise alone sets"
)]
pub struct Args {}

/// Runs the study and prints its tables.
pub fn main(_: Args) -> Result<(), crate::error::CliError> {
    failed_as_cli(study())
}

fn study() -> Result<(), Error> {
    let l = 0.6;
    let estimator = estimator()?;
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l)?,
        SineExcitation::paper_condition(3)?,
    );
    let still = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l)?,
        ShipMotion::<f64>::at_rest(),
    );
    let (none, _) = run(&model, &mut NoControl, &SimConfig::paper(60.0)?)?;
    let typical = SensorSuite::<f64>::typical(SEED);
    let exact = ChannelSpec::<f64>::perfect();
    let (m, e, c) = (*typical.mru(), *typical.encoders(), *typical.load_cells());
    let seed_of = |i: u64| NoiseSource::new(SEED).fork(i).next_u64();
    let mru = |chs: &[MruChannel]| -> Result<SensorSuite<f64>, Error> {
        let mut mru = Mru::new(*m.spec(), *m.timing(), m.seed())?;
        for ch in chs {
            mru = mru.with_channel(*ch, exact);
        }
        Ok(typical.with_mru(mru))
    };
    use MruChannel::*;
    // The stages before the inputs' noise in the swing filter's process noise.
    let rejection = estimator.with_input_noise(None)?;
    let raw = rejection.with_jerk_noise(None)?;
    let lengths_exact = typical.with_encoders(Encoders::new(
        exact,
        e.speed_spec(),
        *e.timing(),
        seed_of(1),
    )?);
    let speeds_exact = typical.with_encoders(Encoders::new(
        e.length_spec(),
        Some(exact),
        *e.timing(),
        seed_of(1),
    )?);
    let cells_exact =
        typical.with_load_cells(LoadCells::new(exact, exact, *c.timing(), seed_of(2))?);
    let accel = [AccelerationX, AccelerationY, AccelerationZ];
    let raw = raw.with_tension_noise(None)?;
    let old = raw.with_line_speeds(false);
    let estimator_no_obs = rejection.with_tension_noise(None)?;
    let variants: Vec<(String, SensorSuite<f64>, EstimatorSettings<f64>)> = vec![
        ("typical, raw D̈, no speeds".into(), typical, old),
        ("MRU accel exact, old".into(), mru(&accel)?, old),
        ("load cells exact, old".into(), cells_exact, old),
        ("speeds exact, old".into(), speeds_exact, old),
        ("exact, old".into(), SensorSuite::perfect(), old),
        ("typical, speeds, raw D̈".into(), typical, raw),
        (
            "typical, speeds, D̈ 1e-3".into(),
            typical,
            raw.with_jerk_noise(Some(1e-3))?,
        ),
        ("typical, speeds, D̈ 1e-2".into(), typical, estimator_no_obs),
        ("typical, all (T observer)".into(), typical, rejection),
        (
            "typical, T obs q=1".into(),
            typical,
            rejection.with_tension_noise(Some(1.0))?,
        ),
        (
            "typical, T obs q=0.01".into(),
            typical,
            rejection.with_tension_noise(Some(0.01))?,
        ),
        (
            "typical, speeds, D̈ 1e-1".into(),
            typical,
            raw.with_jerk_noise(Some(1e-1))?,
        ),
        ("typical, + inputs in q".into(), typical, estimator),
        ("MRU accel exact, new".into(), mru(&accel)?, estimator),
        ("load cells exact, new".into(), cells_exact, estimator),
        ("speeds exact, new".into(), speeds_exact, estimator),
        ("lengths exact, new".into(), lengths_exact, estimator),
        ("exact, new".into(), SensorSuite::perfect(), estimator),
    ];
    println!(
        "C3 l = 0.6 m, 60 ms, seed {SEED}; steps rms [N] of m kp l Δθ, m kd l Δθ̇, m ΔD̈ (x, y, z)"
    );
    println!("variant                    | traj % | still mm | cmd step N | angle  rate   D̈");
    for (name, suite, settings) in variants {
        let config = sensed(60.0, Sensing::perfect().with_suite(suite, settings), 0.06)?;
        let mut law = Recording {
            law: tracking(AllocationSettings::paper())?,
            seen: Vec::new(),
        };
        let (s, steps) = run(&model, &mut law, &config)?;
        let red = s.reduction_from(&none);
        let seen: Vec<_> = law.seen.iter().filter(|m| m.t >= 30.0).copied().collect();
        let (mut sa, mut sr, mut sd, mut n) = (0.0, 0.0, 0.0, 0.0);
        let mass = 25.0;
        for w in seen.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            for i in 0..2 {
                sa += (mass * 64.0 * l * (b.swing[i] - a.swing[i])).powi(2);
                sr += (mass * 12.0 * l * (b.swing[i + 2] - a.swing[i + 2])).powi(2);
            }
            let da = b.ship.translation.acceleration - a.ship.translation.acceleration;
            sd += (mass * da).norm_squared();
            n += 1.0;
        }
        let (s, _) = run(&still, &mut tracking(AllocationSettings::paper())?, &config)?;
        println!(
            "{name:26} | {:6.2} | {:8.3} | {steps:10.2} | {:6.3} {:6.3} {:6.3}",
            red.extent,
            s.extent * 1e3,
            (sa / n).sqrt(),
            (sr / n).sqrt(),
            (sd / n).sqrt(),
        );
    }
    // The floor: the ship still, the noise alone.
    let uncontrolled = none.extent;
    println!(
        "floor (ship still, C3 l = 0.6 m uncontrolled extent {:.2} mm):",
        uncontrolled * 1e3
    );
    for seed in [SEED, 1] {
        for factor in [1.0, 2.0] {
            let typical = SensorSuite::typical(seed);
            let suite = if factor == 1.0 {
                typical
            } else {
                noise_times(typical, factor, EVERY_SENSOR)?
            };
            let config = sensed(60.0, Sensing::perfect().with_suite(suite, estimator), 0.06)?;
            let (s, _) = run(&still, &mut tracking(AllocationSettings::paper())?, &config)?;
            println!(
                "  seed {seed:4}, noise x{factor}: extent {:.3} mm, reduction cap {:.1} %",
                s.extent * 1e3,
                100.0 * (1.0 - s.extent / uncontrolled)
            );
        }
    }
    Ok(())
}
