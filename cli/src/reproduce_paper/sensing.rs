//! The study under real sensors, and the paper's own law calibrated.
//!
//! - **Sensing.** The best law (`Tracking`) with `SensorSuite::typical` through the estimator
//!   and a 60 ms loop latency, in every case, with its mass estimate (and the estimator's mass
//!   prior) exact and ±20 % off; a latency sweep 0–200 ms of every case.
//! - **Damping sweep.** The paper's principle (`AirDamping`) at c ∈ `DAMPING_SWEEP`, every case
//!   from rest, perfect sensing: reductions, tension range, hoist tension and saturation.
//! - **Calibration.** The swept c whose irregular-sea reductions (from rest) come closest to the
//!   paper's 63 / 82 / 92 % (least rms difference over θ, ψ, trajectory), run in every case
//!   with perfect and with typical sensors.
//!
//! The runs of today's study are not touched: these are further runs, their files in
//! `--out/sensing/`, their JSON in the `sensing` and `paper_principle_calibration` blocks.

// `!(x >= worst)` is deliberate: true for NaN, so that a missing measure becomes the worst.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::path::Path;

use plotters::prelude::*;
use serde::Serialize;

use super::study::{self, Case, Initial, Law, Loop, Run, Sea, Sensors};
use super::{
    fmt3, output, pass, run_jobs, worst, Config, JsonConstraints, JsonIrregular, JsonModelError,
    JsonRegular, JsonResult, Results,
};
use crate::csv_out::write_table;
use crate::error::CliError;
use crate::plot::{figure, ramp, DrawResult};

/// The sensing study's loop: typical sensors, 60 ms.
const TYPICAL_60: Loop = Loop {
    sensors: Sensors::Typical,
    latency_samples: 3,
};
/// One case's reductions `[θ, ψ, trajectory]` against the damping: label and points.
type Curve = (String, Vec<(f64, [f64; 3])>);

/// The paper's irregular-sea reductions (θ, ψ, trajectory) \[%\].
const PAPER: [f64; 3] = [63.0, 82.0, 92.0];
/// Tension bounds and hoist floor of the targets \[N\].
const T_MIN: f64 = 5.0;
const T_MAX: f64 = 150.0;
const HOIST_MIN: f64 = 0.3 * 25.0 * 9.8;
/// Actual tensions follow bounded commands through a first-order lag: 1e-9 N is the
/// integrator's rounding, not a tolerance on the law.
const ROUNDING: f64 = 1e-9;
/// The latency of the margin target \[s\]: 150 ms, checked at every swept latency up to the
/// first whole number of 20 ms samples at or above it (160 ms).
const MARGIN_LATENCY_S: f64 = 0.15;

/// The `sensing` block of the JSON result.
#[derive(Serialize)]
pub(crate) struct JsonSensing {
    suite: &'static str,
    seed: u64,
    latency_s: f64,
    process_noise: f64,
    regular: Vec<JsonRegular>,
    irregular: Vec<JsonIrregular>,
    model_error: JsonModelError,
    latency_sweep: Vec<JsonLatency>,
    constraints: JsonConstraints,
    /// Every sensed run's hoist-floor and saturation counts (in run order).
    runs: Vec<JsonRunCounts>,
}

/// One sensed run: what limited its commands.
#[derive(Serialize)]
struct JsonRunCounts {
    case: String,
    law: String,
    latency_s: f64,
    samples: usize,
    /// Samples at which the law gave up swing reduction for the hoist floor.
    floor_limited_samples: u64,
    /// Of those, the samples with the floor out of reach within the tension bounds.
    floor_out_of_reach_samples: u64,
    /// Samples with a non-zero command at a tension bound.
    saturated_samples: u64,
    min_hoist_tension_n: f64,
}

/// One latency of the sweep of the worst case (the case whose smallest reduction at 60 ms is
/// the smallest): its reductions.
#[derive(Serialize)]
struct JsonLatency {
    latency_s: f64,
    worst_theta_reduction_pct: f64,
    worst_psi_reduction_pct: f64,
    worst_trajectory_reduction_pct: f64,
    case: String,
}

/// The `paper_principle_calibration` block.
#[derive(Serialize)]
pub(crate) struct JsonCalibration {
    paper_irregular_pct: [f64; 3],
    sweep: Vec<JsonSweepPoint>,
    calibrated_damping_n_s_per_m: f64,
    irregular_rest_reduction_pct: [f64; 3],
    rms_difference_to_paper_pct: f64,
    within_tension_bounds: bool,
    hoist_guard_respected: bool,
    perfect: JsonLawResult,
    typical_60ms: JsonLawResult,
}

/// One damping of the sweep.
#[derive(Serialize)]
struct JsonSweepPoint {
    damping_n_s_per_m: f64,
    cases: Vec<JsonSweepCase>,
}

/// One case at one damping.
#[derive(Serialize)]
struct JsonSweepCase {
    case: String,
    theta_reduction_pct: f64,
    psi_reduction_pct: f64,
    trajectory_reduction_pct: f64,
    saturated_pct: f64,
    min_tagline_tension_n: f64,
    max_tagline_tension_n: f64,
    min_hoist_tension_n: f64,
}

/// A law in every case.
#[derive(Serialize)]
struct JsonLawResult {
    regular: Vec<JsonRegular>,
    irregular: Vec<JsonIrregular>,
    constraints: JsonConstraints,
}

/// The loop of the latency-margin check: typical sensors at the first whole number of
/// controller samples at or above `MARGIN_LATENCY_S`.
fn margin_loop() -> Loop {
    Loop {
        sensors: Sensors::Typical,
        latency_samples: (MARGIN_LATENCY_S / study::SAMPLE_PERIOD - 1e-9).ceil() as u32,
    }
}

/// The first batch of further runs (run together with today's study).
pub(crate) fn phase_one(cases: &[Case]) -> Vec<(Case, Law, Loop)> {
    let mut jobs = Vec::new();
    for &case in cases {
        jobs.push((case, Law::Tracking, TYPICAL_60));
        for p in study::MASS_ERRORS_PCT {
            jobs.push((case, Law::TrackingMassError(p), TYPICAL_60));
        }
    }
    // Every case at the margin latency (the sweep of the worst case comes in the second batch).
    jobs.extend(cases.iter().map(|&c| (c, Law::Tracking, margin_loop())));
    for &case in cases.iter().filter(|c| c.initial == Initial::Rest) {
        for c in study::DAMPING_SWEEP {
            jobs.push((case, Law::AirDampingAt(c), Loop::PERFECT));
        }
    }
    jobs
}

/// Reductions `[θ, ψ, trajectory]` \[%\] of a further run against today's no-control run.
fn reduction(base: &Results, more: &Results, case: &Case, law: Law, at: Loop) -> [f64; 3] {
    match (more.get_with(case, law, at), base.get(case, Law::None)) {
        (Some(w), Some(n)) => {
            let r = w.summary.reduction_from(&n.summary);
            [r.theta_amplitude, r.psi_amplitude, r.extent]
        }
        _ => [f64::NAN; 3],
    }
}

/// The smallest of the three reductions.
fn min3(r: [f64; 3]) -> f64 {
    worst(r)
}

/// Saturated samples of a run \[% of its samples\].
fn saturated_pct(r: &Run) -> f64 {
    100.0 * r.report.saturated_samples as f64 / r.rows.len().max(1) as f64
}

/// The constraints over some runs.
fn constraints<'a>(runs: impl Iterator<Item = &'a Run> + Clone) -> JsonConstraints {
    JsonConstraints {
        min_hoist_tension_n: worst(runs.clone().map(|r| r.report.min_hoist_tension)),
        min_tagline_tension_n: worst(runs.clone().map(|r| r.report.min_tension)),
        max_tagline_tension_n: -worst(runs.map(|r| -r.report.max_tension)),
    }
}

fn tensions_ok(c: &JsonConstraints) -> bool {
    c.min_tagline_tension_n >= T_MIN - ROUNDING && c.max_tagline_tension_n <= T_MAX + ROUNDING
}

/// A law's reductions in every case, as the JSON's `regular` / `irregular` lists.
fn law_result(
    base: &Results,
    more: &Results,
    cases: &[Case],
    law: Law,
    at: Loop,
) -> (Vec<JsonRegular>, Vec<JsonIrregular>) {
    let mut regular = Vec::new();
    let mut irregular = Vec::new();
    for case in cases {
        let [th, ps, tr] = reduction(base, more, case, law, at);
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
    (regular, irregular)
}

/// The worst case of `law` at `at`: its smallest reduction and the case's label.
fn worst_case(
    base: &Results,
    more: &Results,
    cases: &[Case],
    law: Law,
    at: Loop,
) -> ([f64; 3], f64, String) {
    let mut w = [f64::INFINITY; 3];
    let mut lowest = (f64::INFINITY, String::new());
    for case in cases {
        let r = reduction(base, more, case, law, at);
        for k in 0..3 {
            w[k] = worst([w[k], r[k]]);
        }
        let m = min3(r);
        // The first NaN (a run without a measure) sticks: it fails every target.
        if lowest.1.is_empty() || (!lowest.0.is_nan() && !(m >= lowest.0)) {
            lowest = (m, format!("{} from {}", case.label(), case.initial.name()));
        }
    }
    (w, lowest.0, lowest.1)
}

/// The calibrated paper law: its damping \[N·s/m\] and its perfect-sensing runs, one per case.
pub(crate) type Calibrated = Option<(f64, Vec<Run>)>;

/// Runs the second batch (the calibrated law), prints the sensing study and the calibration,
/// writes their files and fills the JSON blocks. Returns the compute time of its runs \[s\] and
/// the calibrated law with its runs (the figures draw it as the paper's law).
pub(crate) fn finish(
    cfg: &Config,
    sea: &crate::sea::Irregular,
    cases: &[Case],
    base: &Results,
    first: Vec<Run>,
    json: &mut JsonResult,
) -> Result<(f64, Calibrated), CliError> {
    let one = Results::new(first);
    // Calibration on the irregular sea from rest (the paper's Fig. 10 case).
    let irr_rest = cases
        .iter()
        .find(|c| c.sea == Sea::Irregular && c.initial == Initial::Rest)
        .copied();
    let distance = |r: [f64; 3]| {
        let s: f64 = (0..3).map(|k| (r[k] - PAPER[k]).powi(2)).sum();
        (s / 3.0).sqrt()
    };
    let calibrated = irr_rest.and_then(|case| {
        study::DAMPING_SWEEP
            .iter()
            .map(|&c| {
                (
                    c,
                    distance(reduction(
                        base,
                        &one,
                        &case,
                        Law::AirDampingAt(c),
                        Loop::PERFECT,
                    )),
                )
            })
            .filter(|(_, d)| d.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))
    });
    // The worst case of the best law under typical sensors at 60 ms, swept over the latency.
    let (_, _, worst_label) = worst_case(base, &one, cases, Law::Tracking, TYPICAL_60);
    let worst_run = cases
        .iter()
        .find(|c| format!("{} from {}", c.label(), c.initial.name()) == worst_label)
        .copied();
    let mut jobs = Vec::new();
    if let Some(case) = worst_run {
        for n in study::LATENCY_SWEEP_SAMPLES {
            let at = Loop {
                sensors: Sensors::Typical,
                latency_samples: n,
            };
            if one.get_with(&case, Law::Tracking, at).is_none() {
                jobs.push((case, Law::Tracking, at));
            }
        }
    }
    if let Some((c, _)) = calibrated {
        for &case in cases {
            if case.initial != Initial::Rest {
                jobs.push((case, Law::AirDampingAt(c), Loop::PERFECT));
            }
            jobs.push((case, Law::AirDampingAt(c), TYPICAL_60));
        }
    }
    let second = run_jobs(cfg, sea, &jobs)?;
    let mut runs = one.runs;
    runs.extend(second);
    let more = Results::new(runs);
    let compute_s = more.runs.iter().map(|r| r.wall_s).sum();

    // --- the sensing study ---------------------------------------------------------------
    let (regular, irregular) = law_result(base, &more, cases, Law::Tracking, TYPICAL_60);
    let mass: Vec<[f64; 3]> = cases
        .iter()
        .flat_map(|c| {
            study::MASS_ERRORS_PCT
                .map(|p| reduction(base, &more, c, Law::TrackingMassError(p), TYPICAL_60))
        })
        .collect();
    let model_error = JsonModelError {
        mass_error_pct: 20,
        worst_theta_reduction_pct: worst(mass.iter().map(|r| r[0])),
        worst_psi_reduction_pct: worst(mass.iter().map(|r| r[1])),
        worst_trajectory_reduction_pct: worst(mass.iter().map(|r| r[2])),
    };
    let latency_sweep: Vec<JsonLatency> = worst_run
        .map(|case| {
            study::LATENCY_SWEEP_SAMPLES
                .iter()
                .map(|&n| {
                    let at = Loop {
                        sensors: Sensors::Typical,
                        latency_samples: n,
                    };
                    let w = reduction(base, &more, &case, Law::Tracking, at);
                    JsonLatency {
                        latency_s: at.latency_s(),
                        worst_theta_reduction_pct: w[0],
                        worst_psi_reduction_pct: w[1],
                        worst_trajectory_reduction_pct: w[2],
                        case: case.stem(),
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    let sensed = |r: &&Run| r.sensing.sensors == Sensors::Typical;
    let tracking_sensed = more
        .runs
        .iter()
        .filter(sensed)
        .filter(|r| matches!(r.law, Law::Tracking | Law::TrackingMassError(_)));
    let sensing_constraints = constraints(tracking_sensed.clone());
    let counts = more
        .runs
        .iter()
        .filter(sensed)
        .map(|r| JsonRunCounts {
            case: r.case.stem(),
            law: r.law.key(),
            latency_s: r.sensing.latency_s(),
            samples: r.rows.len(),
            floor_limited_samples: r.report.floor_limited_samples,
            floor_out_of_reach_samples: r.report.floor_out_of_reach_samples,
            saturated_samples: r.report.saturated_samples,
            min_hoist_tension_n: r.report.min_hoist_tension,
        })
        .collect();
    json.sensing = Some(JsonSensing {
        suite: "typical",
        seed: study::SENSOR_SEED,
        latency_s: TYPICAL_60.latency_s(),
        process_noise: study::PROCESS_NOISE,
        regular,
        irregular,
        model_error,
        latency_sweep,
        constraints: sensing_constraints,
        runs: counts,
    });

    // --- the damping sweep and the calibration ---------------------------------------------
    let rest: Vec<Case> = cases
        .iter()
        .filter(|c| c.initial == Initial::Rest)
        .copied()
        .collect();
    let sweep: Vec<JsonSweepPoint> = study::DAMPING_SWEEP
        .iter()
        .map(|&c| JsonSweepPoint {
            damping_n_s_per_m: c,
            cases: rest
                .iter()
                .filter_map(|case| {
                    let run = more.get_with(case, Law::AirDampingAt(c), Loop::PERFECT)?;
                    let [th, ps, tr] =
                        reduction(base, &more, case, Law::AirDampingAt(c), Loop::PERFECT);
                    Some(JsonSweepCase {
                        case: case.stem(),
                        theta_reduction_pct: th,
                        psi_reduction_pct: ps,
                        trajectory_reduction_pct: tr,
                        saturated_pct: saturated_pct(run),
                        min_tagline_tension_n: run.report.min_tension,
                        max_tagline_tension_n: run.report.max_tension,
                        min_hoist_tension_n: run.report.min_hoist_tension,
                    })
                })
                .collect(),
        })
        .collect();
    if let (Some((c, d)), Some(irr)) = (calibrated, irr_rest) {
        let law = Law::AirDampingAt(c);
        let (pr, pi) = law_result(base, &more, cases, law, Loop::PERFECT);
        let (tr, ti) = law_result(base, &more, cases, law, TYPICAL_60);
        let of = |at: Loop| {
            constraints(
                more.runs
                    .iter()
                    .filter(move |r| r.law == law && r.sensing == at),
            )
        };
        let (cp, ct) = (of(Loop::PERFECT), of(TYPICAL_60));
        json.paper_principle_calibration = Some(JsonCalibration {
            paper_irregular_pct: PAPER,
            sweep,
            calibrated_damping_n_s_per_m: c,
            irregular_rest_reduction_pct: reduction(base, &more, &irr, law, Loop::PERFECT),
            rms_difference_to_paper_pct: d,
            within_tension_bounds: tensions_ok(&cp) && tensions_ok(&ct),
            hoist_guard_respected: cp.min_hoist_tension_n >= HOIST_MIN
                && ct.min_hoist_tension_n >= HOIST_MIN,
            perfect: JsonLawResult {
                regular: pr,
                irregular: pi,
                constraints: cp,
            },
            typical_60ms: JsonLawResult {
                regular: tr,
                irregular: ti,
                constraints: ct,
            },
        });
    }

    print_sensing(cfg, cases, base, &more, json, calibrated);
    write_sensing_files(cfg, cases, base, &more)?;
    let paper_law = calibrated.map(|(c, _)| {
        let runs = cases
            .iter()
            .filter_map(|case| more.get_with(case, Law::AirDampingAt(c), Loop::PERFECT))
            .cloned()
            .collect();
        (c, runs)
    });
    Ok((compute_s, paper_law))
}

fn print_sensing(
    cfg: &Config,
    cases: &[Case],
    base: &Results,
    more: &Results,
    json: &JsonResult,
    calibrated: Option<(f64, f64)>,
) {
    let margin_at = margin_loop();
    println!(
        "\nUnder real sensors: SensorSuite::typical (seed {}) through the estimator (q = {:e} \
         rad²/s³), loop latency {} ms; reductions in %",
        study::SENSOR_SEED,
        study::PROCESS_NOISE,
        TYPICAL_60.latency_s() * 1e3
    );
    let cal_head = calibrated.map_or(String::new(), |(c, _)| {
        format!(
            "| {:<21}| {:<21}",
            format!("air damping c={c:.0}"),
            "c cal., typical 60 ms"
        )
    });
    println!(
        "{:<22}| {:<21}| {:<21}| {:<21}| {:<21}{cal_head}",
        "",
        "tracking, typical 60",
        "  + mass −20 %",
        "  + mass +20 %",
        format!("tracking, {} ms", margin_at.latency_s() * 1e3)
    );
    let ordered = cases
        .iter()
        .filter(|c| matches!(c.sea, Sea::Regular { .. }))
        .chain(cases.iter().filter(|c| c.sea == Sea::Irregular));
    for case in ordered {
        let mut line = format!("{:<12}{:<10}|", case.label(), case.initial.name());
        let mut cols = vec![
            reduction(base, more, case, Law::Tracking, TYPICAL_60),
            reduction(base, more, case, Law::TrackingMassError(-20.0), TYPICAL_60),
            reduction(base, more, case, Law::TrackingMassError(20.0), TYPICAL_60),
            reduction(base, more, case, Law::Tracking, margin_at),
        ];
        if let Some((c, _)) = calibrated {
            cols.push(reduction(
                base,
                more,
                case,
                Law::AirDampingAt(c),
                Loop::PERFECT,
            ));
            cols.push(reduction(
                base,
                more,
                case,
                Law::AirDampingAt(c),
                TYPICAL_60,
            ));
        }
        let parts: Vec<String> = cols.into_iter().map(fmt3).collect();
        line.push_str(&parts.join(" |"));
        let stops: Vec<String> = more
            .runs
            .iter()
            .filter(|r| r.case == *case && !r.finished())
            .map(|r| format!("{} stopped: {:?}", r.key(), r.report.stop))
            .collect();
        if !stops.is_empty() {
            line.push_str(&format!("   [{}]", stops.join("; ")));
        }
        println!("{line}");
    }

    if let Some(s) = &json.sensing {
        let name = s.latency_sweep.first().map_or("", |p| p.case.as_str());
        println!(
            "\nLatency sweep of the worst case ({name}; tracking, typical sensors), reductions %"
        );
        println!("{:>12}{:>8}{:>8}{:>8}", "latency ms", "θ", "ψ", "traj");
        for p in &s.latency_sweep {
            println!(
                "{:>12.0}{:>8.1}{:>8.1}{:>8.1}",
                p.latency_s * 1e3,
                p.worst_theta_reduction_pct,
                p.worst_psi_reduction_pct,
                p.worst_trajectory_reduction_pct,
            );
        }
    }

    println!(
        "\nPaper principle (AirDamping), damping sweep, perfect sensing, from rest: θ / ψ / traj \
         reduction %, saturated samples %"
    );
    let rest: Vec<&Case> = cases
        .iter()
        .filter(|c| c.initial == Initial::Rest)
        .collect();
    print!("{:>8}", "c");
    for case in &rest {
        print!(" | {:^26}", case.label());
    }
    println!();
    for c in study::DAMPING_SWEEP {
        print!("{c:>8.0}");
        for case in &rest {
            let r = reduction(base, more, case, Law::AirDampingAt(c), Loop::PERFECT);
            let sat = more
                .get_with(case, Law::AirDampingAt(c), Loop::PERFECT)
                .map_or(f64::NAN, saturated_pct);
            print!(" | {:>6.1}{:>6.1}{:>6.1} {:>5.1}s", r[0], r[1], r[2], sat);
        }
        println!();
    }
    if let Some(cal) = &json.paper_principle_calibration {
        let r = cal.irregular_rest_reduction_pct;
        println!(
            "calibrated c = {:.0} N·s/m: irregular sea from rest θ {:.1} %, ψ {:.1} %, traj {:.1} % \
             against the paper's 63 / 82 / 92 % (rms difference {:.1} points); tensions [{:.3}, \
             {:.3}] N perfect, [{:.3}, {:.3}] N typical; min hoist {:.1} / {:.1} N",
            cal.calibrated_damping_n_s_per_m,
            r[0],
            r[1],
            r[2],
            cal.rms_difference_to_paper_pct,
            cal.perfect.constraints.min_tagline_tension_n,
            cal.perfect.constraints.max_tagline_tension_n,
            cal.typical_60ms.constraints.min_tagline_tension_n,
            cal.typical_60ms.constraints.max_tagline_tension_n,
            cal.perfect.constraints.min_hoist_tension_n,
            cal.typical_60ms.constraints.min_hoist_tension_n,
        );
    }

    // Targets of the sensing study.
    let Some(s) = &json.sensing else {
        return;
    };
    let (w60, m60, name60) = worst_case(base, more, cases, Law::Tracking, TYPICAL_60);
    let _ = w60;
    let mut mass_worst = (f64::INFINITY, String::new());
    for case in cases {
        for p in study::MASS_ERRORS_PCT {
            let m = min3(reduction(
                base,
                more,
                case,
                Law::TrackingMassError(p),
                TYPICAL_60,
            ));
            if !(m >= mass_worst.0) {
                mass_worst = (
                    m,
                    format!(
                        "{} from {}, mass {p:+.0} %",
                        case.label(),
                        case.initial.name()
                    ),
                );
            }
        }
    }
    // The margin: the worst case at every swept latency up to the margin, and every case at
    // the margin latency.
    let sweep_margin = s
        .latency_sweep
        .iter()
        .filter(|p| p.latency_s <= margin_at.latency_s() + 1e-9)
        .map(|p| {
            min3([
                p.worst_theta_reduction_pct,
                p.worst_psi_reduction_pct,
                p.worst_trajectory_reduction_pct,
            ])
        });
    let (_, all_at_margin, name_at_margin) =
        worst_case(base, more, cases, Law::Tracking, margin_at);
    let margin = worst(sweep_margin.chain([all_at_margin]));
    let sensed_all = more
        .runs
        .iter()
        .filter(|r| r.sensing.sensors == Sensors::Typical);
    let all_c = constraints(sensed_all.clone());
    let controlled_hoist = worst(
        more.runs
            .iter()
            .filter(|r| r.law != Law::None)
            .map(|r| r.report.min_hoist_tension),
    );
    let today_hoist = json.constraints.min_hoist_tension_n;
    let finished = more.runs.iter().filter(|r| r.finished()).count();
    println!(
        "\nTargets under real sensors{}:",
        if cfg.quick {
            " — quick run, NOT the full study"
        } else {
            ""
        }
    );
    let rows = [
        (
            "tracking, typical sensors, 60 ms: >= 90 % (θ, ψ, traj) in every case".to_string(),
            format!("worst {m60:.2} % ({name60})"),
            m60 >= 90.0,
        ),
        (
            "  the same with the mass estimate ±20 % off: >= 85 %".to_string(),
            format!("worst {:.2} % ({})", mass_worst.0, mass_worst.1),
            mass_worst.0 >= 85.0,
        ),
        (
            format!("  hoist >= 0.3 m g = {HOIST_MIN:.1} N, every sensed run (mass errors incl.)"),
            format!("min {:.2} N", all_c.min_hoist_tension_n),
            all_c.min_hoist_tension_n >= HOIST_MIN,
        ),
        (
            "  hoist >= 0.3 m g over every further run (sweep and calibration incl.)".to_string(),
            format!("min {controlled_hoist:.2} N"),
            controlled_hoist >= HOIST_MIN,
        ),
        (
            "  hoist >= 0.3 m g over today's perfect-sensing runs (fixed wrong mass)".to_string(),
            format!("min {today_hoist:.2} N"),
            today_hoist >= HOIST_MIN,
        ),
        (
            format!(
                "latency margin: >= 50 % up to {:.0} ms (worst case swept; all cases at {:.0} ms)",
                MARGIN_LATENCY_S * 1e3,
                margin_at.latency_s() * 1e3
            ),
            format!(
                "worst {margin:.2} % (at {:.0} ms: {name_at_margin})",
                margin_at.latency_s() * 1e3
            ),
            margin >= 50.0,
        ),
        (
            format!("tagline tensions within [{T_MIN}, {T_MAX}] N, every sensed run"),
            format!(
                "[{:.3}, {:.3}] N",
                all_c.min_tagline_tension_n, all_c.max_tagline_tension_n
            ),
            tensions_ok(&all_c),
        ),
        (
            "perfect sensing reproduces today's columns (the same runs, unchanged)".to_string(),
            "by construction".to_string(),
            true,
        ),
        (
            "every further run reached its full duration".to_string(),
            format!("{finished}/{} finished", more.runs.len()),
            finished == more.runs.len(),
        ),
    ];
    for (what, value, ok) in rows {
        println!("  {:<4}  {what:<74} {value}", pass(ok));
    }
}

fn write_sensing_files(
    cfg: &Config,
    cases: &[Case],
    base: &Results,
    more: &Results,
) -> Result<(), CliError> {
    let dir = cfg.out.join("sensing");
    std::fs::create_dir_all(&dir).map_err(CliError::io(&dir))?;
    let summary = dir.join("summary.csv");
    output::write_summary(&summary, &more.runs, |r| {
        Some(reduction(base, more, &r.case, r.law, r.sensing))
    })?;
    let sweep_csv = dir.join("damping_sweep.csv");
    let rest: Vec<Case> = cases
        .iter()
        .filter(|c| c.initial == Initial::Rest)
        .copied()
        .collect();
    let mut rows = Vec::new();
    for c in study::DAMPING_SWEEP {
        for case in &rest {
            let Some(run) = more.get_with(case, Law::AirDampingAt(c), Loop::PERFECT) else {
                continue;
            };
            let r = reduction(base, more, case, Law::AirDampingAt(c), Loop::PERFECT);
            rows.push([
                format!("{c:.0}"),
                case.stem(),
                format!("{:.3}", r[0]),
                format!("{:.3}", r[1]),
                format!("{:.3}", r[2]),
                format!("{:.3}", saturated_pct(run)),
                format!("{:.3}", run.report.min_tension),
                format!("{:.3}", run.report.max_tension),
                format!("{:.3}", run.report.min_hoist_tension),
                run.finished().to_string(),
            ]);
        }
    }
    write_table(
        &sweep_csv,
        "damping_n_s_per_m,case,theta_reduction_pct,psi_reduction_pct,trajectory_reduction_pct,\
saturated_pct,min_tagline_tension_n,max_tagline_tension_n,min_hoist_tension_n,finished",
        rows,
    )?;
    let lat_csv = dir.join("latency_sweep.csv");
    let mut rows = Vec::new();
    for r in more
        .runs
        .iter()
        .filter(|r| r.law == Law::Tracking && r.sensing.sensors == Sensors::Typical)
    {
        let x = reduction(base, more, &r.case, r.law, r.sensing);
        rows.push([
            format!("{:.0}", r.sensing.latency_s() * 1e3),
            r.case.stem(),
            format!("{:.3}", x[0]),
            format!("{:.3}", x[1]),
            format!("{:.3}", x[2]),
        ]);
    }
    write_table(
        &lat_csv,
        "latency_ms,case,theta_reduction_pct,psi_reduction_pct,trajectory_reduction_pct",
        rows,
    )?;
    let fig = dir.join("fig_damping_sweep.svg");
    let curves: Vec<Curve> = rest
        .iter()
        .map(|case| {
            (
                case.label(),
                study::DAMPING_SWEEP
                    .iter()
                    .map(|&c| {
                        (
                            c,
                            reduction(base, more, case, Law::AirDampingAt(c), Loop::PERFECT),
                        )
                    })
                    .collect(),
            )
        })
        .collect();
    figure(&fig, |p| draw_sweep(p, &curves))?;
    println!(
        "wrote {}, {}, {}, {}",
        summary.display(),
        sweep_csv.display(),
        lat_csv.display(),
        fig.display()
    );
    Ok(())
}

/// Reduction against c (log axis), one line per case, one panel per measure; the paper's
/// irregular-sea figure as a dashed line. The axis ends at −105 %: larger growths (the unstable
/// high-gain end) are drawn on its edge.
fn draw_sweep(path: &Path, curves: &[Curve]) -> DrawResult {
    let root = SVGBackend::new(path, (1500, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Paper principle (AirDamping): reduction against damping c, from rest, perfect sensing",
        ("sans-serif", 20),
    )?;
    let panels = root.split_evenly((1, 3));
    let (c0, c1) = (
        study::DAMPING_SWEEP[0],
        study::DAMPING_SWEEP[study::DAMPING_SWEEP.len() - 1],
    );
    let lo = curves
        .iter()
        .flat_map(|(_, v)| v.iter().flat_map(|(_, r)| r.iter().copied()))
        .filter(|x| x.is_finite())
        .fold(0.0_f64, f64::min)
        .max(-100.0)
        - 5.0;
    for (k, (panel, name)) in panels.iter().zip(["θ", "ψ", "trajectory"]).enumerate() {
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(
                (c0..c1)
                    .log_scale()
                    .with_key_points(crate::plot::log_ticks(c0, c1)),
                lo..100.0,
            )?;
        chart
            .configure_mesh()
            .x_label_formatter(&|c| format!("{c:.0}"))
            .x_desc("c [N·s/m]")
            .y_desc(format!("{name} reduction [%]"))
            .draw()?;
        let n = curves.len().max(2) - 1;
        for (i, (label, pts)) in curves.iter().enumerate() {
            let colour = ramp(
                (30.0, 90.0, 200.0),
                (220.0, 60.0, 30.0),
                i as f64 / n as f64,
            );
            chart
                .draw_series(LineSeries::new(
                    pts.iter()
                        .filter(|(_, r)| r[k].is_finite())
                        .map(|(c, r)| (*c, r[k].max(lo))),
                    colour.stroke_width(2),
                ))?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        }
        let paper = PAPER[k];
        chart
            .draw_series(DashedLineSeries::new(
                [(c0, paper), (c1, paper)],
                6,
                4,
                BLACK.stroke_width(1),
            ))?
            .label(format!("paper, irregular sea ({paper:.0} %)"))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
        if k == 0 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerRight)
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}
