//! `ttas`: the applications of the `ttas` library as subcommands of one binary.
//!
//! ```sh
//! ttas reproduce-paper            # the paper's study: table, PASS/FAIL, CSVs, SVGs, JSON
//! ttas simulate SCENARIO.toml     # one scenario file -> trajectory CSV + event log
//! ttas replay SCENARIO.toml --csv RUN.csv   # the run as a 3-D replay page (HTML)
//! ttas operability                # Hs x Tp x heading x hoist-length sweep, shards, --merge
//! ttas envelope                   # where the sensed reduction holds: noise, latency, biases, seas
//! ttas statics-map                # holdable workspace (feasible hoist-tension interval)
//! ttas wave-spectra               # every spectrum at one sea state, 10 min of barge motion
//! ttas crane-geometry             # Table 1 points and tagline lengths over one cycle
//! ttas embed-bench                # the 50 Hz loop in f32/f64: allocations, latency percentiles
//! ttas load-attitude              # how well a rigid load's yaw is known from its IMU and the lines
//! ttas heading-design             # tagline attachments and yaw setpoint of a rigid load: authority
//! ttas bias-estimation         # The tracking loop under sensor biases with and without the e
//! ttas bus-timing              # The tracking loop under the bus's timing faults (latency of
//! ttas noise-budget            # Where the sensed loop's command noise comes from, one sensor
//! ttas hoist-floor             # The hoist floor as a hard limit against the guard alone
//! ttas sensing-errors          # The tracking loop under per-channel sensor errors (MRU
//! ttas help <COMMAND>             # every option of a subcommand
//! ```
//!
//! Exit status: 0 success; 2 bad arguments (clap names the argument) or bad scenario input
//! (file, line and key named; nothing written); 1 a run or write failure.
//!
//! The library target holds the applications so that other harnesses (the scenario-file fuzz
//! target in `fuzz/`) reach the scenario reader: [`simulate::check_scenario`]. The binary's
//! reference is its `--help`.

// The `Args` doc comments are clap help texts (plain text shown by `--help`, e.g.
// `<scenario name>`), not HTML.
#![allow(rustdoc::invalid_html_tags)]

mod args;
mod bias_estimation;
mod bus_timing;
mod crane_geometry;
mod csv_out;
mod embed_bench;
mod envelope;
mod error;
mod heading_design;
mod hoist_floor;
mod load_attitude;
mod noise_budget;
mod operability;
mod output_guard;
mod plot;
mod progress;
mod replay;
mod reproduce_paper;
mod sea;
mod sensed_cases;
mod sensing_errors;
pub mod simulate;
mod statics_map;
mod wave_spectra;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The command line.
#[derive(Debug, Parser)]
#[command(
    name = "ttas",
    version,
    about = "Triple-tagline anti-swing system of marine cranes (Sun et al. 2022): the paper's study, scenario runs, sweeps and maps",
    after_help = "Exit status: 0 success; 2 bad arguments or bad scenario input; 1 a run or write failure."
)]
struct Cli {
    /// The application to run.
    #[command(subcommand)]
    command: Command,
}

/// The applications.
#[derive(Debug, Subcommand)]
enum Command {
    /// The paper's study (Sun et al. 2022 §5): table, PASS/FAIL per target, CSVs, SVGs, JSON.
    ReproducePaper(reproduce_paper::Args),
    /// One scenario file (TOML) through the closed loop: trajectory CSV and event log.
    Simulate(simulate::Args),
    /// A run's trajectory CSV as a self-contained HTML page with a 3-D replay.
    Replay(replay::Args),
    /// Hs × Tp × heading × hoist-length sweep with and without control (shards, --merge).
    Operability(operability::Args),
    /// Where the sensed tracking loop's reduction holds: noise, latency, biases, sea state.
    Envelope(Box<envelope::Args>),
    /// Holdable workspace of the paper's crane for one ship attitude (CSV + SVG).
    StaticsMap(statics_map::Args),
    /// Every wave spectrum at one sea state, and 10 min of the sample barge's roll and pitch.
    WaveSpectra(wave_spectra::Args),
    /// Table 1 crane points and the tagline lengths and rates over one cycle.
    CraneGeometry(crane_geometry::Args),
    /// The 50 Hz embedding loop in f32 and f64: allocations in the loop, latency percentiles.
    EmbedBench(embed_bench::Args),
    /// How well a rigid load's yaw is known: the load attitude filter with the load IMU, the
    /// tagline encoders, both, and a heading outage.
    LoadAttitude(load_attitude::Args),
    /// The tracking loop under sensor biases with and without the estimator's online bias estimation; the observability table.
    BiasEstimation(bias_estimation::Args),
    /// The tracking loop under the bus's timing faults (latency of any duration, jitter, missed command slots, dropped frames), nine regular cases.
    BusTiming(bus_timing::Args),
    /// Where the sensed loop's command noise comes from, one sensor channel at a time, and the floor the noise alone sets.
    NoiseBudget(noise_budget::Args),
    /// The hoist floor as a hard limit against the guard alone: mass exact and fixed wrong, regular, irregular and a beam sea.
    HoistFloor(hoist_floor::Args),
    /// The tracking loop under per-channel sensor errors (MRU bias and yaw, encoder offsets, load-cell gains, noise), nine regular cases.
    SensingErrors(sensing_errors::Args),
    /// Tagline attachment layouts and yaw setpoints of the heading study's rigid load: margin, rope lean and yaw authority.
    HeadingDesign(heading_design::Args),
}

/// Parses the command line and runs the subcommand; the binary's whole `main`.
#[must_use]
pub fn main() -> ExitCode {
    // Help and bad arguments: clap prints and exits (0 for help, 2 for a bad argument).
    let cli = Cli::parse();
    let result = match cli.command {
        Command::ReproducePaper(a) => reproduce_paper::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Replay(a) => replay::run(a),
        Command::Operability(a) => operability::run(a),
        Command::Envelope(a) => envelope::run(*a),
        Command::StaticsMap(a) => statics_map::run(a),
        Command::WaveSpectra(a) => wave_spectra::run(a),
        Command::CraneGeometry(a) => crane_geometry::run(a),
        Command::EmbedBench(a) => embed_bench::run(a),
        Command::LoadAttitude(a) => load_attitude::run(a),
        Command::BiasEstimation(a) => bias_estimation::main(a),
        Command::BusTiming(a) => bus_timing::main(a),
        Command::NoiseBudget(a) => noise_budget::main(a),
        Command::HoistFloor(a) => hoist_floor::main(a),
        Command::SensingErrors(a) => sensing_errors::main(a),
        Command::HeadingDesign(a) => heading_design::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ error::CliError::Input(_)) => {
            // Already one line `error: FILE:LINE:COL: key `K`: ...`.
            eprintln!("{e}");
            ExitCode::from(e.exit_code())
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
