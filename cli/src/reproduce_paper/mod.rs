//! `ttas reproduce-paper`: the study of Sun et al. 2022 (J. Mar. Sci. Eng. 10, 1146, §5) run with
//! the library: the paper's regular Conditions 1–3 × hoist lengths l ∈ {0.6, 1.2, 1.8} m and an
//! irregular sea, from rest and from an initial swing (θ 5°, ψ 3°), each without control, with the
//! paper's principle (air damping, `AirDamping`), with the best law (`Tracking`), and with the best
//! law's mass estimate 20 % low and 20 % high.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- reproduce-paper                      # full study, < 1 min
//! cargo run --release -p ttas-cli -- reproduce-paper --json out/r.json    # + machine-readable
//! cargo run --release -p ttas-cli -- reproduce-paper --quick              # a few seconds
//! ```
//!
//! Measures (issue 6): samples every 0.02 s; regular runs last 60 s, measured over the last
//! 30 s; the irregular sea runs 300 s and is measured over t ≥ 60 s.
//!
//! ```text
//! swing amplitude    = mean |x| over the local extrema of the samples (x = θ, ψ)
//! trajectory extent  = max(range(xP − xD), range(yP − yD))
//! reduction          = 100·(1 − with / without control)   [%], positive = smaller
//! ```
//!
//! Then, unless `--no-sensing`: the best law under `SensorSuite::typical` with a 60 ms loop
//! latency, with its mass ±20 % off, a latency sweep of its worst case, and the paper
//! principle's damping swept and calibrated (`sensing.rs`; JSON blocks `sensing`,
//! `paper_principle_calibration`; files in `--out/sensing/`).
//!
//! Prints one table (both laws side by side per case, and the irregular sea against the paper's
//! 63 / 82 / 92 %), PASS/FAIL per issue-6 target, and writes into `--out` (default
//! `out/reproduce_paper`): `summary.csv`, `series/*.csv`, `fig10_*.svg`, `fig_trajectories_*.svg`,
//! `replay_irregular_rest.html`.
//! The runs are spread over the cores; each run is independent and deterministic, so the results
//! do not depend on the thread count. See `docs/reproduction.md` for the measured figures.

mod heading;
mod output;
mod sensing;
mod study;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use serde::Serialize;
use ttas::ship::VesselMotion;

use crate::error::{create_parent, CliError};
use study::{Case, Initial, Law, Loop, Run, Sea, Timing};

/// `ttas reproduce-paper`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "The study of Sun et al. 2022 §5: table against the paper's 63/82/92 %, PASS/FAIL per target, CSVs, SVGs, JSON",
    long_about = "The study of Sun et al. 2022 §5 (regular Conditions 1-3 x l in {0.6, 1.2, 1.8} m \
and an irregular sea; no control, paper principle, best law, best law with +-20 % mass error): \
a table against the paper's 63/82/92 %, PASS/FAIL per issue-6 target, CSVs and SVGs in --out, \
and with --json the machine-readable result. Then the best law under typical sensors with a \
60 ms loop latency (exact and +-20 % mass, a latency sweep of the worst case) and the paper \
principle's damping swept and calibrated against the paper's figures (--no-sensing skips \
these; files in --out/sensing/). Runs are independent and deterministic: the results do not \
depend on --threads."
)]
pub struct Args {
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/reproduce_paper")]
    out: PathBuf,
    /// Also write the machine-readable result (JSON) here.
    #[arg(long, value_name = "PATH")]
    json: Option<PathBuf>,
    /// Short run for tests: Condition 1, l = 1.2 m, regular 10 s measured over t >= 5 s,
    /// irregular 20 s measured over t >= 10 s (the JSON then has 2 regular entries instead of
    /// 18); the options below override it.
    #[arg(long)]
    quick: bool,
    /// Regular conditions, comma-separated [default: 1,2,3].
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = clap::value_parser!(u8).range(1..=3))]
    conditions: Option<Vec<u8>>,
    /// Hoist lengths [m], comma-separated [default: 0.6,1.2,1.8].
    #[arg(long, value_name = "LIST", value_delimiter = ',', allow_negative_numbers = true, value_parser = crate::args::positive)]
    lengths: Option<Vec<f64>>,
    /// Skip the irregular sea.
    #[arg(long)]
    no_irregular: bool,
    /// Phase seed of the irregular sea.
    #[arg(long, value_name = "N", default_value_t = VesselMotion::<f64>::PAPER_IRREGULAR_SEED)]
    seed: u64,
    /// Regular run length [s], measured over its last half [default: 60].
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = crate::args::positive)]
    regular_duration: Option<f64>,
    /// Irregular run length [s] [default: 300].
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = crate::args::positive)]
    irregular_duration: Option<f64>,
    /// Start of the irregular measured window [s], inside the run [default: 60].
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = crate::args::non_negative)]
    irregular_from: Option<f64>,
    /// Worker threads [default: the available cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
    /// Also run the naive per-line damper LineDamper (c = 60 N s/m).
    #[arg(long)]
    with_line_damper: bool,
    /// Time-series CSVs for every case (default: the irregular sea and Condition 1, l = 1.2 m).
    #[arg(long)]
    all_series: bool,
    /// Skip the sensing study (typical sensors, loop latency) and the paper-principle
    /// damping sweep and calibration.
    #[arg(long)]
    no_sensing: bool,
    /// Skip the heading study (a rigid load's yaw held by the taglines; `--quick` skips it too).
    #[arg(long)]
    no_heading: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Ship motion of the irregular sea: `direct` (the harmonic sum at every evaluation; the
    /// study's reference) or `tabulated` (a quintic Hermite table at 0.2 s: error <= 3e-10
    /// (position), 7e-9 (rate), 3e-7 (acceleration) of each channel's scale, ~5e-10 rad of
    /// swing over 60 s; the figures then differ from the direct run's in their last digits).
    #[arg(long, value_enum, default_value_t = crate::sea::SeaEval::Direct)]
    sea: crate::sea::SeaEval,
}

/// Everything the study is told, the command line resolved.
#[derive(Debug, Clone)]
pub(crate) struct Config {
    /// Output folder.
    out: PathBuf,
    /// Where to write the JSON result (none: no JSON).
    json: Option<PathBuf>,
    /// Regular conditions to run (1–3).
    conditions: Vec<u8>,
    /// Hoist lengths of the regular cases \[m\].
    lengths: Vec<f64>,
    /// Whether to run the irregular sea.
    irregular: bool,
    /// Seed of the irregular sea's phases.
    seed: u64,
    /// Durations and windows.
    timing: Timing,
    /// Worker threads.
    threads: usize,
    /// Also run the naive per-line damper.
    line_damper: bool,
    /// Write time-series CSVs of every case (default: irregular and Condition 1, l = 1.2 m).
    all_series: bool,
    /// Run the sensing study and the damping calibration.
    sensing: bool,
    /// Run the heading study.
    heading: bool,
    /// Set by `--quick` (reported in the output).
    quick: bool,
    /// No progress bar.
    quiet: bool,
    /// How the irregular sea is evaluated.
    sea: crate::sea::SeaEval,
}

impl Config {
    /// The full study's defaults, then `--quick`, then the explicit options.
    fn from_args(a: Args) -> Result<Self, CliError> {
        let (conditions, lengths, mut timing) = if a.quick {
            (
                vec![1],
                vec![1.2],
                Timing {
                    regular_duration: 10.0,
                    regular_from: 5.0,
                    irregular_duration: 20.0,
                    irregular_from: 10.0,
                },
            )
        } else {
            (
                vec![1, 2, 3],
                vec![0.6, 1.2, 1.8],
                Timing {
                    regular_duration: 60.0,
                    regular_from: 30.0,
                    irregular_duration: 300.0,
                    irregular_from: 60.0,
                },
            )
        };
        if let Some(d) = a.regular_duration {
            timing.regular_duration = d;
            timing.regular_from = d / 2.0;
        }
        if let Some(d) = a.irregular_duration {
            timing.irregular_duration = d;
        }
        if let Some(f) = a.irregular_from {
            timing.irregular_from = f;
        }
        if timing.irregular_from >= timing.irregular_duration {
            return Err(CliError::Usage(format!(
                "--irregular-from ({} s) must lie inside the irregular run (--irregular-duration {} s)",
                crate::simulate::input_error::fmt_num(timing.irregular_from),
                crate::simulate::input_error::fmt_num(timing.irregular_duration)
            )));
        }
        let threads = a.threads.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |n| usize::try_from(n).unwrap_or(usize::MAX),
        );
        Ok(Self {
            out: a.out,
            json: a.json,
            conditions: a.conditions.unwrap_or(conditions),
            lengths: a.lengths.unwrap_or(lengths),
            irregular: !a.no_irregular,
            seed: a.seed,
            timing,
            threads: threads.max(1),
            line_damper: a.with_line_damper,
            all_series: a.all_series,
            sensing: !a.no_sensing,
            // The quick study leaves the heading study out (its rigid runs are the slow part).
            heading: !a.no_heading && !a.quick,
            quick: a.quick,
            quiet: a.quiet,
            sea: a.sea,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// JSON result (exactly the issue's shape).

#[derive(Serialize)]
pub(crate) struct JsonRegular {
    pub(crate) condition: u8,
    pub(crate) hoist_length_m: f64,
    pub(crate) initial: &'static str,
    pub(crate) theta_reduction_pct: f64,
    pub(crate) psi_reduction_pct: f64,
    pub(crate) trajectory_reduction_pct: f64,
}

#[derive(Serialize)]
pub(crate) struct JsonIrregular {
    pub(crate) initial: &'static str,
    pub(crate) theta_reduction_pct: f64,
    pub(crate) psi_reduction_pct: f64,
    pub(crate) trajectory_reduction_pct: f64,
}

#[derive(Serialize)]
pub(crate) struct JsonModelError {
    pub(crate) mass_error_pct: u32,
    pub(crate) worst_theta_reduction_pct: f64,
    pub(crate) worst_psi_reduction_pct: f64,
    pub(crate) worst_trajectory_reduction_pct: f64,
}

#[derive(Serialize)]
struct JsonPaperPrinciple {
    irregular_theta_reduction_pct: f64,
    irregular_psi_reduction_pct: f64,
    irregular_trajectory_reduction_pct: f64,
}

#[derive(Serialize)]
pub(crate) struct JsonConstraints {
    pub(crate) min_hoist_tension_n: f64,
    pub(crate) min_tagline_tension_n: f64,
    pub(crate) max_tagline_tension_n: f64,
}

#[derive(Serialize)]
pub(crate) struct JsonResult {
    controller: &'static str,
    regular: Vec<JsonRegular>,
    irregular: Vec<JsonIrregular>,
    model_error: JsonModelError,
    paper_principle: JsonPaperPrinciple,
    constraints: JsonConstraints,
    #[serde(skip_serializing_if = "Option::is_none")]
    sensing: Option<sensing::JsonSensing>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_principle_calibration: Option<sensing::JsonCalibration>,
    #[serde(skip_serializing_if = "Option::is_none")]
    heading: Option<heading::JsonHeading>,
}

// ---------------------------------------------------------------------------------------------

/// The finished runs with lookup by case and law.
pub(crate) struct Results {
    runs: Vec<Run>,
    index: HashMap<(String, String), usize>,
}

impl Results {
    fn new(runs: Vec<Run>) -> Self {
        let index = runs
            .iter()
            .enumerate()
            .map(|(i, r)| ((r.case.stem(), r.key()), i))
            .collect();
        Self { runs, index }
    }
    fn get(&self, case: &Case, law: Law) -> Option<&Run> {
        self.get_with(case, law, Loop::PERFECT)
    }
    fn get_with(&self, case: &Case, law: Law, sensing: Loop) -> Option<&Run> {
        self.index
            .get(&(case.stem(), law.key() + &sensing.suffix()))
            .and_then(|&i| self.runs.get(i))
    }
    /// Reductions `[θ, ψ, trajectory]` \[%\] of `law` in `case` against no control.
    fn reduction(&self, case: &Case, law: Law) -> [f64; 3] {
        match (self.get(case, law), self.get(case, Law::None)) {
            (Some(w), Some(n)) => {
                let r = w.summary.reduction_from(&n.summary);
                [r.theta_amplitude, r.psi_amplitude, r.extent]
            }
            _ => [f64::NAN; 3],
        }
    }
}

/// Smallest of the values, NaN if any is NaN (a missing measure must fail a target).
pub(crate) fn worst(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(f64::INFINITY, |a, v| {
        if a.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            a.min(v)
        }
    })
}

fn pass(ok: bool) -> &'static str {
    if ok {
        "PASS"
    } else {
        "FAIL"
    }
}

/// Runs the study.
pub fn run(args: Args) -> Result<(), CliError> {
    let cfg = Config::from_args(args)?;
    let wall = Instant::now();
    let sea = VesselMotion::<f64>::paper_irregular(cfg.seed).map_err(ttas::Error::from)?;
    let sea = crate::sea::Irregular::new(sea, cfg.sea, cfg.timing.irregular_duration)
        .map_err(ttas::Error::from)?;

    // The cases (irregular first: the longest runs start first) and the laws.
    let inits = [Initial::Rest, Initial::Swing];
    let mut cases = Vec::new();
    if cfg.irregular {
        cases.extend(inits.map(|initial| Case {
            sea: Sea::Irregular,
            initial,
        }));
    }
    for &condition in &cfg.conditions {
        for &hoist_length in &cfg.lengths {
            for initial in inits {
                cases.push(Case {
                    sea: Sea::Regular {
                        condition,
                        hoist_length,
                    },
                    initial,
                });
            }
        }
    }
    let mut laws = vec![Law::None, Law::AirDamping, Law::Tracking];
    laws.extend(study::MASS_ERRORS_PCT.map(Law::TrackingMassError));
    if cfg.line_damper {
        laws.push(Law::LineDamper);
    }
    let jobs: Vec<(Case, Law)> = cases
        .iter()
        .flat_map(|c| laws.iter().map(move |l| (*c, *l)))
        .collect();

    let t = cfg.timing;
    println!(
        "reproduce_paper: Sun et al. 2022 §5 with ttas {}",
        env!("CARGO_PKG_VERSION")
    );
    println!(
        "  {} runs (+ the sensing study) on {} threads; regular {} s measured over t >= {} s; irregular sea (JONSWAP \
         Hs 2.5 m, Tp 8 s, gamma 3.3, heading 135 deg, sample barge, seed {}) {} s measured over \
         t >= {} s, l = {} m{}{}",
        jobs.len(),
        cfg.threads,
        t.regular_duration,
        t.regular_from,
        cfg.seed,
        t.irregular_duration,
        t.irregular_from,
        study::IRREGULAR_HOIST_LENGTH,
        if cfg.quick {
            "  [--quick: NOT the full study]"
        } else {
            ""
        },
        if cfg.sea == crate::sea::SeaEval::Tabulated {
            "; sea tabulated (quintic Hermite, 0.2 s)"
        } else {
            ""
        }
    );

    let jobs: Vec<(Case, Law, Loop)> = jobs
        .into_iter()
        .map(|(c, l)| (c, l, Loop::PERFECT))
        .collect();
    let extra = if cfg.sensing {
        sensing::phase_one(&cases)
    } else {
        Vec::new()
    };
    let all: Vec<(Case, Law, Loop)> = jobs.iter().chain(extra.iter()).copied().collect();
    let mut runs = run_jobs(&cfg, &sea, &all)?;
    let others = runs.split_off(jobs.len());
    let res = Results::new(runs);
    let mut compute_s: f64 = res.runs.iter().map(|r| r.wall_s).sum();

    print_table(&cfg, &cases, &res);
    let mut json = assemble(&cases, &res)?;
    print_targets(&cfg, &res, &json);
    let mut heading_files = Vec::new();
    if cfg.heading {
        let (h, files, s) = heading::run(&cfg.out, cfg.threads)?;
        heading::print(&h);
        json.heading = Some(h);
        heading_files = files;
        compute_s += s;
    }
    let mut written = write_files(&cfg, &res, &json)?;
    written.extend(heading_files);
    let paper_law = if cfg.sensing {
        let (s, paper_law) = sensing::finish(&cfg, &sea, &cases, &res, others, &mut json)?;
        compute_s += s;
        write_json(&cfg, &json)?;
        paper_law
    } else {
        None
    };
    write_figures(&cfg, &cases, &res, paper_law.as_ref(), &sea, &mut written)?;
    print_written(&cfg, &written);
    println!(
        "\nwall time {:.1} s ({:.1} s of runs on {} threads)",
        wall.elapsed().as_secs_f64(),
        compute_s,
        cfg.threads
    );
    Ok(())
}

/// Runs `jobs` on the configured threads (workers take the next job; results land at the
/// job's index), in job order.
fn run_jobs(
    cfg: &Config,
    sea: &crate::sea::Irregular,
    jobs: &[(Case, Law, Loop)],
) -> Result<Vec<Run>, CliError> {
    let bar = crate::progress::bar(jobs.len(), "runs", cfg.quiet);
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Result<Run, String>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..cfg.threads.min(jobs.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(case, law, sensing)) = jobs.get(i) else {
                    break;
                };
                let r = study::run_with(case, law, sensing, &cfg.timing, sea)
                    .map_err(|e| e.to_string());
                if let Ok(mut v) = slots.lock() {
                    if let Some(slot) = v.get_mut(i) {
                        *slot = Some(r);
                    }
                }
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    let slots = slots
        .into_inner()
        .map_err(|_| CliError::Failed("a worker panicked".into()))?;
    let mut runs = Vec::with_capacity(jobs.len());
    let mut failed = false;
    for (slot, (case, law, sensing)) in slots.into_iter().zip(jobs) {
        let key = law.key() + &sensing.suffix();
        match slot {
            Some(Ok(r)) => runs.push(r),
            Some(Err(e)) => {
                eprintln!("run {} / {key} failed: {e}", case.stem());
                failed = true;
            }
            None => {
                eprintln!("run {} / {key} did not run", case.stem());
                failed = true;
            }
        }
    }
    if failed {
        return Err(CliError::Failed("some runs failed (listed above)".into()));
    }
    Ok(runs)
}

fn fmt3(r: [f64; 3]) -> String {
    format!("{:>7.1}{:>7.1}{:>7.1}", r[0], r[1], r[2])
}

fn print_table(cfg: &Config, cases: &[Case], res: &Results) {
    println!(
        "\nReductions in % against no control (positive = smaller); θ, ψ = mean amplitude over \
         extrema, traj = trajectory extent"
    );
    let mut head1 = format!(
        "{:<22}| {:<21}| {:<21}| {:<21}| {:<21}| {:<21}",
        "",
        "without control",
        "paper princ. c=60 *",
        "best law (tracking)",
        "tracking, mass −20 %",
        "tracking, mass +20 %"
    );
    let mut head2 = format!(
        "{:<12}{:<10}| {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6}",
        "case", "initial", "θ[°]", "ψ[°]", "ex[mm]", "θ", "ψ", "traj", "θ", "ψ", "traj", "θ",
        "ψ", "traj", "θ", "ψ", "traj"
    );
    if cfg.line_damper {
        head1.push_str(&format!("| {:<21}", "line damper"));
        head2.push_str(&format!(" | {:>6} {:>6} {:>6}", "θ", "ψ", "traj"));
    }
    println!("{head1}\n{head2}");
    // Regular cases first, in condition / length order, then the irregular sea.
    let ordered = cases
        .iter()
        .filter(|c| matches!(c.sea, Sea::Regular { .. }))
        .chain(cases.iter().filter(|c| c.sea == Sea::Irregular));
    for case in ordered {
        let Some(none) = res.get(case, Law::None) else {
            continue;
        };
        let s = &none.summary;
        let mut line = format!(
            "{:<12}{:<10}|{:>7.3}{:>7.3}{:>7.1} |",
            case.label(),
            case.initial.name(),
            s.theta_amplitude.to_degrees(),
            s.psi_amplitude.to_degrees(),
            s.extent * 1e3
        );
        let mut laws = vec![Law::AirDamping, Law::Tracking];
        laws.extend(study::MASS_ERRORS_PCT.map(Law::TrackingMassError));
        if cfg.line_damper {
            laws.push(Law::LineDamper);
        }
        for (k, law) in laws.iter().enumerate() {
            if k > 0 {
                line.push_str(" |");
            }
            line.push_str(&fmt3(res.reduction(case, *law)));
        }
        let stops: Vec<String> = laws
            .iter()
            .chain([Law::None].iter())
            .filter_map(|l| res.get(case, *l))
            .filter(|r| !r.finished())
            .map(|r| format!("{} stopped: {:?}", r.law.key(), r.report.stop))
            .collect();
        if !stops.is_empty() {
            line.push_str(&format!("   [{}]", stops.join("; ")));
        }
        println!("{line}");
    }
    println!(
        "* AirDamping at c = 60 N·s/m: a gain the paper does not give, uncalibrated (the damping \
         sweep and the calibrated law follow the sensing study)"
    );

    let irr: Vec<&Case> = cases.iter().filter(|c| c.sea == Sea::Irregular).collect();
    if !irr.is_empty() {
        println!(
            "\nIrregular sea (seed {}, l = {} m) against the paper (its Fig. 10-13 sea; reductions in %):",
            cfg.seed,
            study::IRREGULAR_HOIST_LENGTH
        );
        println!("{:<44}{:>7}{:>7}{:>7}", "", "θ", "ψ", "traj");
        println!(
            "{:<44}{:>7.1}{:>7.1}{:>7.1}",
            "paper (Sun et al. 2022), its air damping", 63.0, 82.0, 92.0
        );
        for case in &irr {
            for (law, name) in [
                (Law::AirDamping, "paper principle, c=60 (uncal.)"),
                (Law::Tracking, "best law (Tracking)"),
            ] {
                println!(
                    "{:<44}{}",
                    format!("{name}, from {}", case.initial.name()),
                    fmt3(res.reduction(case, law))
                );
            }
        }
    }
}

/// The JSON result from the runs.
fn assemble(cases: &[Case], res: &Results) -> Result<JsonResult, ttas::Error> {
    let controller = Law::Tracking.build()?.name();
    let mut regular = Vec::new();
    let mut irregular = Vec::new();
    for case in cases {
        let [th, ps, tr] = res.reduction(case, Law::Tracking);
        match case.sea {
            Sea::Regular {
                condition,
                hoist_length,
            } => regular.push(JsonRegular {
                condition,
                hoist_length_m: hoist_length,
                initial: case.initial.name(),
                theta_reduction_pct: th,
                psi_reduction_pct: ps,
                trajectory_reduction_pct: tr,
            }),
            Sea::Irregular => irregular.push(JsonIrregular {
                initial: case.initial.name(),
                theta_reduction_pct: th,
                psi_reduction_pct: ps,
                trajectory_reduction_pct: tr,
            }),
        }
    }
    let mass: Vec<[f64; 3]> = cases
        .iter()
        .flat_map(|c| study::MASS_ERRORS_PCT.map(|p| res.reduction(c, Law::TrackingMassError(p))))
        .collect();
    let model_error = JsonModelError {
        mass_error_pct: 20,
        worst_theta_reduction_pct: worst(mass.iter().map(|r| r[0])),
        worst_psi_reduction_pct: worst(mass.iter().map(|r| r[1])),
        worst_trajectory_reduction_pct: worst(mass.iter().map(|r| r[2])),
    };
    let pp = cases
        .iter()
        .find(|c| c.sea == Sea::Irregular && c.initial == Initial::Rest)
        .map_or([f64::NAN; 3], |c| res.reduction(c, Law::AirDamping));
    let controlled = controlled_runs(res);
    let constraints = JsonConstraints {
        min_hoist_tension_n: worst(controlled.iter().map(|r| r.report.min_hoist_tension)),
        min_tagline_tension_n: worst(controlled.iter().map(|r| r.report.min_tension)),
        max_tagline_tension_n: -worst(controlled.iter().map(|r| -r.report.max_tension)),
    };
    Ok(JsonResult {
        controller,
        regular,
        irregular,
        model_error,
        paper_principle: JsonPaperPrinciple {
            irregular_theta_reduction_pct: pp[0],
            irregular_psi_reduction_pct: pp[1],
            irregular_trajectory_reduction_pct: pp[2],
        },
        constraints,
        sensing: None,
        paper_principle_calibration: None,
        heading: None,
    })
}

/// The runs the `constraints` span: every controlled run of the study (paper principle, best
/// law, best law with mass error); not the no-control runs and not the optional line damper.
fn controlled_runs(res: &Results) -> Vec<&Run> {
    res.runs
        .iter()
        .filter(|r| {
            matches!(
                r.law,
                Law::AirDamping | Law::Tracking | Law::TrackingMassError(_)
            )
        })
        .collect()
}

fn print_targets(cfg: &Config, res: &Results, json: &JsonResult) {
    let exact = worst(
        json.regular
            .iter()
            .flat_map(|r| {
                [
                    r.theta_reduction_pct,
                    r.psi_reduction_pct,
                    r.trajectory_reduction_pct,
                ]
            })
            .chain(json.irregular.iter().flat_map(|r| {
                [
                    r.theta_reduction_pct,
                    r.psi_reduction_pct,
                    r.trajectory_reduction_pct,
                ]
            })),
    );
    let me = &json.model_error;
    let mass = worst([
        me.worst_theta_reduction_pct,
        me.worst_psi_reduction_pct,
        me.worst_trajectory_reduction_pct,
    ]);
    let c = &json.constraints;
    let (t_min, t_max) = (5.0, 150.0);
    let hoist_min = 0.3 * 25.0 * 9.8;
    // Actual tensions follow commands inside the bounds through a first-order lag, so they stay
    // inside up to the integrator's rounding: 1e-9 N is that rounding, not a tolerance on the law.
    let rounding = 1e-9;
    let tensions_ok = |lo: f64, hi: f64| lo >= t_min - rounding && hi <= t_max + rounding;
    // The issue's tension targets are for the best law with its model exact.
    let best: Vec<&Run> = res.runs.iter().filter(|r| r.law == Law::Tracking).collect();
    let best_lo = worst(best.iter().map(|r| r.report.min_tension));
    let best_hi = -worst(best.iter().map(|r| -r.report.max_tension));
    let best_hoist = worst(best.iter().map(|r| r.report.min_hoist_tension));
    let all_finished = res.runs.iter().all(Run::finished);
    println!(
        "\nTargets (issue 6){}:",
        if cfg.quick {
            " — quick run, NOT the full study"
        } else {
            ""
        }
    );
    let rows = [
        (
            "best law >= 95 % (θ, ψ, trajectory) in every case, both initial states".to_string(),
            format!("worst {exact:.2} %"),
            exact >= 95.0,
        ),
        (
            "best law, mass estimate -20 % and +20 %: >= 85 % in every case".to_string(),
            format!("worst {mass:.2} %"),
            mass >= 85.0,
        ),
        (
            format!("best law: tagline tensions within [{t_min}, {t_max}] N throughout"),
            format!("[{best_lo:.3}, {best_hi:.3}] N"),
            tensions_ok(best_lo, best_hi),
        ),
        (
            format!("best law: hoist tension >= 0.3 m g = {hoist_min:.1} N throughout"),
            format!("min {best_hoist:.2} N"),
            best_hoist >= hoist_min,
        ),
        (
            "every run reached its full duration (no slack rope, no singular ψ)".to_string(),
            format!(
                "{}/{} finished",
                res.runs.iter().filter(|r| r.finished()).count(),
                res.runs.len()
            ),
            all_finished,
        ),
        (
            "beyond the targets: tension bounds over every controlled run".to_string(),
            format!(
                "[{:.3}, {:.3}] N",
                c.min_tagline_tension_n, c.max_tagline_tension_n
            ),
            tensions_ok(c.min_tagline_tension_n, c.max_tagline_tension_n),
        ),
        (
            "beyond the targets: hoist >= 0.3 m g over every controlled run".to_string(),
            format!("min {:.2} N", c.min_hoist_tension_n),
            c.min_hoist_tension_n >= hoist_min,
        ),
    ];
    for (what, value, ok) in rows {
        println!("  {:<4}  {what:<74} {value}", pass(ok));
    }
    println!(
        "\nConstraints per law (over its runs): min F_R, min T_i, max T_i [N], saturated samples"
    );
    let mut laws = vec![Law::AirDamping, Law::Tracking];
    laws.extend(study::MASS_ERRORS_PCT.map(Law::TrackingMassError));
    if cfg.line_damper {
        laws.push(Law::LineDamper);
    }
    for law in laws {
        let rs: Vec<&Run> = res.runs.iter().filter(|r| r.law == law).collect();
        let samples: usize = rs.iter().map(|r| r.rows.len()).sum();
        let sat: u64 = rs.iter().map(|r| r.report.saturated_samples).sum();
        println!(
            "  {:<24} {:>8.2} {:>8.3} {:>8.3}   {:>5.1} % of {samples}",
            law.key(),
            worst(rs.iter().map(|r| r.report.min_hoist_tension)),
            worst(rs.iter().map(|r| r.report.min_tension)),
            -worst(rs.iter().map(|r| -r.report.max_tension)),
            100.0 * sat as f64 / samples.max(1) as f64
        );
    }
}

/// Writes the JSON result to `--json` (if given).
fn write_json(cfg: &Config, json: &JsonResult) -> Result<(), CliError> {
    if let Some(path) = &cfg.json {
        crate::output_guard::check(path, "--json")?;
        create_parent(path)?;
        std::fs::write(path, serde_json::to_string_pretty(json)? + "\n")
            .map_err(CliError::io(path))?;
    }
    Ok(())
}

/// Writes `summary.csv`, the time series and (without the sensing study, which adds to it) the
/// JSON; returns the files written.
fn write_files(cfg: &Config, res: &Results, json: &JsonResult) -> Result<Vec<PathBuf>, CliError> {
    let out = &cfg.out;
    let series = out.join("series");
    std::fs::create_dir_all(&series).map_err(CliError::io(&series))?;
    let mut written = Vec::new();

    let summary = out.join("summary.csv");
    output::write_summary(&summary, &res.runs, |r| {
        (r.law != Law::None).then(|| res.reduction(&r.case, r.law))
    })?;
    written.push(summary);

    // Time series: irregular and Condition 1, l = 1.2 m (every case with --all-series).
    for r in &res.runs {
        let wanted = cfg.all_series
            || match r.case.sea {
                Sea::Irregular => true,
                Sea::Regular {
                    condition,
                    hoist_length,
                } => condition == 1 && (hoist_length - 1.2).abs() < 1e-9,
            };
        if wanted {
            let p = out
                .join("series")
                .join(format!("{}_{}.csv", r.case.stem(), r.law.key()));
            output::write_series(&p, r)?;
            written.push(p);
        }
    }

    if let Some(path) = &cfg.json {
        if !cfg.sensing {
            write_json(cfg, json)?;
        }
        written.push(path.clone());
    }
    Ok(written)
}

/// The figures and the replay page, added to `written`. The paper's law is drawn at its
/// calibrated damping when the sensing study calibrated it (`paper_law`), else at the study's
/// uncalibrated c (`--no-sensing`), each labelled with its c.
fn write_figures(
    cfg: &Config,
    cases: &[Case],
    res: &Results,
    paper_law: Option<&(f64, Vec<Run>)>,
    sea: &crate::sea::Irregular,
    written: &mut Vec<PathBuf>,
) -> Result<(), CliError> {
    let out = &cfg.out;
    let paper = |case: &Case| -> Option<&Run> {
        match paper_law {
            Some((_, runs)) => runs.iter().find(|r| r.case == *case),
            None => res.get(case, Law::AirDamping),
        }
    };
    let pick = |case: &Case| -> Vec<&Run> {
        [
            res.get(case, Law::None),
            paper(case),
            res.get(case, Law::Tracking),
        ]
        .into_iter()
        .flatten()
        .collect()
    };
    // Fig. 10-like: θ and ψ in the irregular sea; and the same for Condition 1, l = 1.2 m.
    for case in cases {
        let (name, title) = match case.sea {
            Sea::Irregular => (
                format!("fig10_irregular_{}.svg", case.initial.name()),
                format!(
                    "Irregular sea (seed {}), l = {} m, from {}: θ and ψ",
                    cfg.seed,
                    study::IRREGULAR_HOIST_LENGTH,
                    case.initial.name()
                ),
            ),
            Sea::Regular {
                condition: 1,
                hoist_length,
            } if (hoist_length - 1.2).abs() < 1e-9 => (
                format!("fig_theta_psi_{}.svg", case.stem()),
                format!(
                    "Condition 1, l = 1.2 m, from {}: θ and ψ",
                    case.initial.name()
                ),
            ),
            _ => continue,
        };
        let p = out.join(name);
        output::time_series_figure(&p, &title, &pick(case))?;
        written.push(p);
    }
    // Figs. 11-13-like: trajectories per condition (rows: hoist lengths) and initial state.
    for &condition in &cfg.conditions {
        for initial in [Initial::Rest, Initial::Swing] {
            let rows: Vec<(String, Vec<&Run>)> = cfg
                .lengths
                .iter()
                .map(|&hoist_length| {
                    let case = Case {
                        sea: Sea::Regular {
                            condition,
                            hoist_length,
                        },
                        initial,
                    };
                    (format!("l = {hoist_length} m"), pick(&case))
                })
                .collect();
            let p = out.join(format!(
                "fig_trajectories_c{condition}_{}.svg",
                initial.name()
            ));
            let title = format!(
                "Condition {condition}, from {}: payload relative to the jib head, t ≥ {} s",
                initial.name(),
                cfg.timing.regular_from
            );
            output::trajectory_figure(&p, &title, &rows)?;
            written.push(p);
        }
    }
    if cfg.irregular {
        let rows: Vec<(String, Vec<&Run>)> = [Initial::Rest, Initial::Swing]
            .iter()
            .map(|&initial| {
                let case = Case {
                    sea: Sea::Irregular,
                    initial,
                };
                (format!("from {}", initial.name()), pick(&case))
            })
            .collect();
        let p = out.join("fig_trajectories_irregular.svg");
        let title = format!(
            "Irregular sea (seed {}): payload relative to the jib head, t ≥ {} s",
            cfg.seed, cfg.timing.irregular_from
        );
        output::trajectory_figure(&p, &title, &rows)?;
        written.push(p);
    }

    if cfg.irregular {
        let p = out.join("replay_irregular_rest.html");
        replay_page(cfg, res, sea, &p)?;
        written.push(p);
    }
    Ok(())
}

/// The irregular sea from rest, without control and under the best law, side by side in one
/// replay page (`ttas replay`'s page; the crane and the ship motion of the study).
fn replay_page(
    cfg: &Config,
    res: &Results,
    sea: &crate::sea::Irregular,
    path: &Path,
) -> Result<(), CliError> {
    let case = Case {
        sea: Sea::Irregular,
        initial: Initial::Rest,
    };
    let crane = ttas::crane::Crane::paper();
    let tracks: Vec<crate::replay::Track> = [Law::None, Law::Tracking]
        .iter()
        .filter_map(|&law| res.get(&case, law))
        .map(|run| {
            let frames = run
                .rows
                .iter()
                .map(|r| crate::replay::Frame {
                    t: r.t,
                    angles: [r.theta, r.psi],
                    payload: r.payload,
                    hoist: r.hoist,
                    tensions: r.tensions,
                    commands: None,
                    attitude: None,
                })
                .collect();
            let mut events = Vec::new();
            match run.report.stop {
                ttas::simulation::StopReason::SlackRope { t } => {
                    events.push(crate::replay::Event {
                        t,
                        kind: "slack_rope".into(),
                        line: None,
                    })
                }
                ttas::simulation::StopReason::Singular { t } => events.push(crate::replay::Event {
                    t,
                    kind: "singular".into(),
                    line: None,
                }),
                ttas::simulation::StopReason::Finished => {}
            }
            let (_, label) = output::style(run.law);
            crate::replay::Track::new(
                label,
                &crane,
                sea,
                crate::replay::Body::POINT,
                frames,
                events,
            )
        })
        .collect();
    let title = format!(
        "Irregular sea (seed {}), l = {} m, from rest: without control and the best law",
        cfg.seed,
        study::IRREGULAR_HOIST_LENGTH
    );
    crate::replay::write(path, &title, &tracks)
}

/// Prints the files written (the time series counted, not listed).
fn print_written(cfg: &Config, written: &[PathBuf]) {
    let out = &cfg.out;
    let n_series = written
        .iter()
        .filter(|p| p.parent().is_some_and(|d| d.ends_with("series")))
        .count();
    println!(
        "\nwrote {} files into {} ({} time series in series/):",
        written.len(),
        out.display(),
        n_series
    );
    for p in written
        .iter()
        .filter(|p| !p.parent().is_some_and(|d| d.ends_with("series")))
    {
        println!("  {}", p.display());
    }
}
