//! `ttas bus-timing`: the tracking loop under the bus's timing faults: a loop latency of any duration, loop
//! jitter, missed command slots and dropped measurement frames (`BusTiming`). Sensing:
//! `typical` (`SensorSuite::typical` through the estimator and the forecast), `exact`
//! (`SensorSuite::perfect` through the same: the faults' cost without noise), `state` (the
//! plant's true state, not forecast: at 60 ms only); the forecast knowing each command's
//! latency and missed slots (the default), or assuming the expected latency `d̄ = d + j/2`
//! and every slot delivered (`d̄`).
//!
//! Cases: as `sensing-errors` — Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, 60 s from rest
//! measured over 30–60 s; sensor seed 1146, bus seed 2022; estimator process noise 1e-5; mass
//! feedback on; Table 1 payload. Per timing case: the reductions of θ and ψ amplitude and of
//! the trajectory's extent against the uncontrolled run, as the mean over the nine cases, the
//! worst trajectory reduction and the worst of the three (the smallest in any case).
//!
//! ```sh
//! cargo run --release -p ttas-cli -- bus-timing
//! ```

use ttas::control::{AllocationSettings, NoControl};
use ttas::sensors::{Encoders, LoadCells, Mru, NoiseSource, SensorSuite, Timing};
use ttas::simulation::{BusTiming, Sensing, SimConfig};

use crate::sensed_cases::{
    estimator, failed_as_cli, regular_cases, run, run_observed, sensed, tracking, Error, StepRms,
    Tally, SEED,
};

const BUS_SEED: u64 = 2022;

/// A timing case: label, latency \[s\], jitter \[s\], missed slots, dropped frames.
type Case = (&'static str, f64, f64, f64, f64);

/// `ttas bus-timing`: the command line (no arguments).
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "The tracking loop under the bus's timing faults (latency of any duration, jitter, missed command slots, dropped frames), nine regular cases"
)]
pub struct Args {}

/// Runs the study and prints its tables.
pub fn main(_: Args) -> Result<(), crate::error::CliError> {
    failed_as_cli(study())
}

fn study() -> Result<(), Error> {
    let estimator = estimator()?;
    let mut cases = Vec::new();
    for (name, model) in regular_cases()? {
        let (none, _) = run(&model, &mut NoControl, &SimConfig::paper(60.0)?, 30.0)?;
        cases.push((name, model, none));
    }
    let timings: [Case; 11] = [
        ("60 ms", 0.06, 0.0, 0.0, 0.0),
        ("60 ms, timed path", 0.06, 0.0, 0.0, 1e-12),
        ("50 ms", 0.05, 0.0, 0.0, 0.0),
        ("150 ms", 0.15, 0.0, 0.0, 0.0),
        ("160 ms", 0.16, 0.0, 0.0, 0.0),
        ("60 ms + U[0,20)", 0.06, 0.02, 0.0, 0.0),
        ("150 ms + U[0,20)", 0.15, 0.02, 0.0, 0.0),
        ("150 ms + U[0,20), 10 % slots", 0.15, 0.02, 0.1, 0.0),
        ("150 ms + U[0,20), 10 % frames", 0.15, 0.02, 0.0, 0.1),
        ("60 ms, 10 % slots", 0.06, 0.0, 0.1, 0.0),
        ("60 ms, 10 % frames", 0.06, 0.0, 0.0, 0.1),
    ];
    println!("typical suite (seed {SEED}) and perfect state, bus seed {BUS_SEED}, 9 regular cases");
    println!(
        "timing                    | sensing | mean θ %  ψ %  traj % | worst traj % (case) | worst % (case)"
    );
    for (label, latency, jitter, missed, frames) in timings {
        let bus = BusTiming::ideal()
            .with_loop_jitter(jitter)?
            .with_missed_commands(missed)?
            .with_dropped_frames(frames)?
            .with_seed(BUS_SEED);
        let typical = Sensing::perfect().with_suite(SensorSuite::typical(SEED), estimator);
        let exact = Sensing::perfect().with_suite(SensorSuite::perfect(), estimator);
        let faulty = jitter > 0.0 || missed > 0.0;
        for (what, sensing, known) in [
            ("typical", typical, true),
            ("typical, d̄", typical, false),
            ("exact", exact, true),
            ("exact, d̄", exact, false),
            ("state", Sensing::perfect(), true),
        ] {
            // The forecast's two assumptions differ only under jitter or missed slots; the
            // true state is not forecast, so beyond a few samples of latency the loop on it is
            // unstable: it is shown at 60 ms only (and has nothing to drop).
            if !known && !faulty
                || what == "state" && (frames > 0.0 || latency > 0.07)
                || what.starts_with("exact") && latency < 0.1
            {
                continue;
            }
            let bus = bus.with_known_latency(known);
            let config = sensed(60.0, sensing.with_bus_timing(bus), latency)?;
            let mut tally = Tally::new(cases.len());
            for (name, model, none) in &cases {
                let mut law = tracking(AllocationSettings::paper())?;
                let (s, _) = run(model, &mut law, &config, 30.0)?;
                tally.push(name, &s.reduction_from(none));
            }
            let (mean, worst, worst_t) = (tally.mean, &tally.worst, &tally.worst_extent);
            println!(
                "{label:27} | {what:11} | {:6.1} {:5.1} {:6.1} | {:6.1} ({:10}) | {:6.1} ({:10})",
                mean[0], mean[1], mean[2], worst_t.value, worst_t.case, worst.value, worst.case
            );
        }
    }
    // The sensors' own latency as a duration with jitter: the MRU and load cells 10 ms +
    // U[0, 5) ms, the encoders U[0, 5) ms (the typical figures otherwise), at 60 and 150 ms of
    // loop latency: the estimator takes each reading at its own time stamp.
    let typical = SensorSuite::<f64>::typical(SEED);
    let jittered = |rate: f64, latency: f64| -> Result<Timing<f64>, Error> {
        Ok(Timing::new(rate, 0)?
            .with_latency_s(latency)?
            .with_jitter_s(0.005)?)
    };
    let (m, e, c) = (typical.mru(), typical.encoders(), typical.load_cells());
    // The suite's seeds: sensor i gets NoiseSource::new(seed).fork(i).next_u64().
    let seed_of = |i: u64| NoiseSource::new(SEED).fork(i).next_u64();
    let suite = typical
        .with_mru(Mru::new(*m.spec(), jittered(100.0, 0.01)?, m.seed())?)
        .with_encoders(Encoders::new(
            e.length_spec(),
            e.speed_spec(),
            jittered(e.timing().rate_hz().ok_or("rate")?, 0.0)?,
            seed_of(1),
        )?)
        .with_load_cells(LoadCells::new(
            c.hoist_spec(),
            c.tagline_spec(),
            jittered(100.0, 0.01)?,
            seed_of(2),
        )?);
    for latency in [0.06, 0.15] {
        let config = sensed(
            60.0,
            Sensing::perfect().with_suite(suite, estimator),
            latency,
        )?;
        let mut tally = Tally::new(cases.len());
        for (name, model, none) in &cases {
            let mut law = tracking(AllocationSettings::paper())?;
            let (s, _) = run(model, &mut law, &config, 30.0)?;
            tally.push(name, &s.reduction_from(none));
        }
        let worst = &tally.worst_extent;
        println!(
            "{:.0} ms, sensors 10 ms + U[0,5) (encoders U[0,5)): mean traj {:.1} %, worst {:.1} % ({})",
            latency * 1e3,
            tally.mean[2],
            worst.value,
            worst.case
        );
    }

    // Why the noise matters under jitter and missed slots: the commands' steps from sample to
    // sample (C3, l = 0.6 m, 60 ms, over 30–60 s).
    let (_, model, _) = &cases[6];
    for (what, sensing) in [
        (
            "typical",
            Sensing::perfect().with_suite(SensorSuite::typical(SEED), estimator),
        ),
        (
            "exact",
            Sensing::perfect().with_suite(SensorSuite::perfect(), estimator),
        ),
    ] {
        let config = sensed(60.0, sensing, 0.06)?;
        let mut law = tracking(AllocationSettings::paper())?;
        let mut steps = StepRms::default();
        run_observed(model, &mut law, &config, 30.0, &mut |s| {
            steps.push(s.commands)
        })?;
        println!(
            "{} 60 ms, {what}: command step rms {:.2} N",
            cases[6].0,
            steps.rms()
        );
    }
    Ok(())
}
