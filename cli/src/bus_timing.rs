//! `ttas bus-timing`: the tracking loop under the bus's timing faults: a loop latency of any duration, loop
//! jitter, missed command slots and dropped measurement frames (`BusTiming`). Sensing:
//! `typical` (`SensorSuite::typical` through the estimator and the forecast), `exact`
//! (`SensorSuite::perfect` through the same: the faults' cost without noise), `state` (the
//! plant's true state, not forecast: at 60 ms only); the forecast knowing each command's
//! latency and missed slots (the default), or assuming the expected latency `d̄ = d + j/2`
//! and every slot delivered (`d̄`).
//!
//! Cases: as `sensing_errors` — Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, 60 s from rest
//! measured over 30–60 s; sensor seed 1146, bus seed 2022; estimator process noise 1e-5; mass
//! feedback on; Table 1 payload. Per timing case: the reductions of θ and ψ amplitude and of
//! the trajectory's extent against the uncontrolled run, as the mean over the nine cases, the
//! worst trajectory reduction and the worst of the three (the smallest in any case).
//!
//! ```sh
//! cargo run --release -p ttas-cli -- bus-timing
//! ```

use ttas::control::{AllocationSettings, NoControl, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::metrics::{SwingMeter, SwingSummary};
use ttas::payload::Payload;
use ttas::sensors::{Encoders, LoadCells, Mru, NoiseSource, SensorSuite, Timing};
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{simulate, BusTiming, Sample, Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

type Error = Box<dyn std::error::Error>;

const SEED: u64 = 1146;
const BUS_SEED: u64 = 2022;

/// One run's measures over `[from, duration]`.
fn run<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
    from: f64,
) -> Result<SwingSummary<f64>, Error> {
    let mut meter = SwingMeter::new();
    simulate(
        model,
        law,
        SwingState::zeros(),
        config,
        &mut |s: &Sample<f64>| {
            if s.t >= from - 0.01 {
                let (dx, dy) = (s.payload.x - s.jib_head.x, s.payload.y - s.jib_head.y);
                meter.push(s.swing[0], s.swing[1], dx, dy);
            }
        },
    )?;
    Ok(meter.summary().ok_or("no samples")?)
}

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
    study().map_err(|e| crate::error::CliError::Failed(e.to_string()))
}

fn study() -> Result<(), Error> {
    let payload = Payload::<f64>::paper();
    let estimator = EstimatorSettings::paper().with_process_noise(1e-5)?;
    let gains = TrackingGains::default_for(0.1, 0.02)?;
    let mut cases = Vec::new();
    for condition in 1..=3 {
        for l in [0.6, 1.2, 1.8] {
            let model = SwingModel::new(
                Crane::paper(),
                payload,
                HoistProfile::constant(l)?,
                SineExcitation::paper_condition(condition)?,
            );
            let none = run(&model, &mut NoControl, &SimConfig::paper(60.0)?, 30.0)?;
            cases.push((format!("C{condition} l={l:.1}"), model, none));
        }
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
            let config = SimConfig::paper(60.0)?
                .with_sensing(sensing.with_bus_timing(bus))
                .with_loop_latency(latency)?;
            let mut sum = [0.0; 3];
            let (mut worst, mut worst_case) = (f64::INFINITY, String::new());
            let (mut worst_t, mut worst_t_case) = (f64::INFINITY, String::new());
            for (name, model, none) in &cases {
                let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
                let s = run(model, &mut law, &config, 30.0)?;
                let red = s.reduction_from(none);
                let r3 = [red.theta_amplitude, red.psi_amplitude, red.extent];
                for (a, b) in sum.iter_mut().zip(r3) {
                    *a += b / cases.len() as f64;
                }
                let m = r3.into_iter().fold(f64::INFINITY, f64::min);
                if m < worst {
                    worst = m;
                    worst_case = name.clone();
                }
                if red.extent < worst_t {
                    worst_t = red.extent;
                    worst_t_case = name.clone();
                }
            }
            println!(
                "{label:27} | {what:11} | {:6.1} {:5.1} {:6.1} | {worst_t:6.1} ({worst_t_case:10}) | {worst:6.1} ({worst_case:10})",
                sum[0], sum[1], sum[2]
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
        let config = SimConfig::paper(60.0)?
            .with_sensing(Sensing::perfect().with_suite(suite, estimator))
            .with_loop_latency(latency)?;
        let (mut sum, mut worst, mut worst_case) = (0.0, f64::INFINITY, String::new());
        for (name, model, none) in &cases {
            let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
            let red = run(model, &mut law, &config, 30.0)?.reduction_from(none);
            sum += red.extent / cases.len() as f64;
            if red.extent < worst {
                worst = red.extent;
                worst_case = name.clone();
            }
        }
        println!(
            "{:.0} ms, sensors 10 ms + U[0,5) (encoders U[0,5)): mean traj {sum:.1} %, worst {worst:.1} % ({worst_case})",
            latency * 1e3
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
        let config = SimConfig::paper(60.0)?
            .with_sensing(sensing)
            .with_loop_latency(0.06)?;
        let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
        let (mut prev, mut sum2, mut n) = (None::<[f64; 3]>, 0.0, 0.0);
        simulate(
            model,
            &mut law,
            SwingState::zeros(),
            &config,
            &mut |s: &Sample<f64>| {
                if s.t >= 30.0 - 0.01 {
                    if let Some(p) = prev {
                        for (c, q) in s.commands.iter().zip(p) {
                            sum2 += (c - q).powi(2);
                            n += 1.0;
                        }
                    }
                    prev = Some(s.commands);
                }
            },
        )?;
        println!(
            "{} 60 ms, {what}: command step rms {:.2} N",
            cases[6].0,
            (sum2 / n).sqrt()
        );
    }
    Ok(())
}
