//! What the envelope writes: a CSV per axis and the grid (one row per run), an SVG per axis
//! and the grid (the worst reductions against the value), the JSON summary.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use serde::Serialize;

use super::{Envelope, Plan, RunResult};
use crate::csv_out::write_table;
use crate::error::CliError;
use crate::plot::{figure, ramp, DrawResult};

/// The columns of a run row after the point's own (`value` on an axis, `noise,latency_ms` on
/// the grid).
pub(crate) const RUN_HEADER: &str = "seed,case,theta_reduction_pct,psi_reduction_pct,\
trajectory_reduction_pct,worst_reduction_pct,theta_about_mean_reduction_pct,\
psi_about_mean_reduction_pct,min_hoist_tension_n,min_tagline_tension_n,max_tagline_tension_n,\
saturated_samples,floor_limited_samples,samples,finished";

/// The worst over the runs of one point (every seed and case).
#[derive(Debug, Clone, Serialize)]
pub(crate) struct JsonPoint {
    /// The axis value (the grid: the latency \[ms\]).
    pub value: f64,
    /// The grid's noise factor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise: Option<f64>,
    /// Controlled runs of the point.
    pub runs: usize,
    pub worst_theta_reduction_pct: f64,
    pub worst_psi_reduction_pct: f64,
    pub worst_trajectory_reduction_pct: f64,
    /// The smallest of the three over every run.
    pub worst_reduction_pct: f64,
    /// Its case and seed.
    pub worst_case: String,
    pub worst_seed: u64,
    /// Worst about the mean (θ, ψ; trajectory as above).
    pub worst_theta_about_mean_reduction_pct: f64,
    pub worst_psi_about_mean_reduction_pct: f64,
    /// Runs whose three reductions are all >= 90 %.
    pub runs_at_least_90_pct: usize,
    pub min_hoist_tension_n: f64,
    pub min_tagline_tension_n: f64,
    pub max_tagline_tension_n: f64,
    /// Totals over the runs.
    pub saturated_samples: u64,
    pub floor_limited_samples: u64,
    pub samples: u64,
    pub finished: usize,
}

/// One axis of the summary.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct JsonAxis {
    pub axis: &'static str,
    pub unit: &'static str,
    pub points: Vec<JsonPoint>,
}

/// The bus's timing faults of a sweep.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct JsonBus {
    /// Every run's loop latency \[ms\] (absent: each point's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub latency_ms: Option<f64>,
    pub jitter_ms: f64,
    pub missed_slots: f64,
    pub dropped_frames: f64,
    pub seed: u64,
}

/// The JSON summary.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct JsonEnvelope {
    pub law: &'static str,
    pub suite: &'static str,
    pub seeds: Vec<u64>,
    pub cases: Vec<String>,
    pub regular_duration_s: f64,
    pub regular_from_s: f64,
    pub irregular_duration_s: f64,
    pub irregular_from_s: f64,
    pub sea_phase_seed: u64,
    pub mass_error_pct: f64,
    pub hoist_floor_mass_uncertainty_pct: Option<f64>,
    pub floor_margin_m_per_s2: f64,
    pub mass_feedback: bool,
    /// The bus's timing faults on every run (absent: none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bus: Option<JsonBus>,
    /// The nominal sea: Hs \[m\], Tp \[s\], heading \[deg\].
    pub nominal_sea: [f64; 3],
    /// Noise ×1, 60 ms, no bias, the nominal sea.
    pub nominal: JsonPoint,
    pub axes: Vec<JsonAxis>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub grid: Vec<JsonPoint>,
    /// Smallest hoist tension over every controlled run \[N\], against 0.3 m g.
    pub min_hoist_tension_n: f64,
    pub hoist_floor_n: f64,
}

/// Smallest, NaN if any is NaN.
fn worst(values: impl IntoIterator<Item = f64>) -> f64 {
    crate::reproduce_paper::worst(values)
}

/// The summary of the runs at point `pi`.
fn point(env: &Envelope, pi: usize, value: f64, noise: Option<f64>) -> JsonPoint {
    let runs: Vec<&RunResult> = env.runs.iter().filter(|r| r.point == pi).collect();
    let mut lowest: Option<(f64, usize, u64)> = None;
    for r in &runs {
        let w = r.outcome.worst();
        // The first NaN (a run without a measure) sticks: it fails every target.
        let replace = match lowest {
            None => true,
            Some((l, _, _)) => !l.is_nan() && (w.is_nan() || w < l),
        };
        if replace {
            lowest = Some((w, r.case, r.seed));
        }
    }
    let (w, case, seed) = lowest.unwrap_or((f64::NAN, 0, 0));
    JsonPoint {
        value,
        noise,
        runs: runs.len(),
        worst_theta_reduction_pct: worst(runs.iter().filter_map(|r| r.outcome.defined(0))),
        worst_psi_reduction_pct: worst(runs.iter().filter_map(|r| r.outcome.defined(1))),
        worst_trajectory_reduction_pct: worst(runs.iter().filter_map(|r| r.outcome.defined(2))),
        worst_reduction_pct: w,
        worst_case: env
            .plan
            .cases
            .get(case)
            .map_or_else(String::new, |c| c.label()),
        worst_seed: seed,
        worst_theta_about_mean_reduction_pct: worst(
            runs.iter()
                .filter(|r| r.outcome.excited[0])
                .map(|r| r.outcome.about_mean[0]),
        ),
        worst_psi_about_mean_reduction_pct: worst(
            runs.iter()
                .filter(|r| r.outcome.excited[1])
                .map(|r| r.outcome.about_mean[1]),
        ),
        runs_at_least_90_pct: runs.iter().filter(|r| r.outcome.worst() >= 90.0).count(),
        min_hoist_tension_n: worst(runs.iter().map(|r| r.outcome.min_hoist)),
        min_tagline_tension_n: worst(runs.iter().map(|r| r.outcome.tensions.0)),
        max_tagline_tension_n: -worst(runs.iter().map(|r| -r.outcome.tensions.1)),
        saturated_samples: runs.iter().map(|r| r.outcome.saturated).sum(),
        floor_limited_samples: runs.iter().map(|r| r.outcome.floor_limited).sum(),
        samples: runs.iter().map(|r| r.outcome.samples).sum(),
        finished: runs.iter().filter(|r| r.outcome.finished).count(),
    }
}

/// The JSON summary of a sweep.
pub(crate) fn summarise(env: &Envelope) -> JsonEnvelope {
    let p = &env.plan;
    let axes = p
        .axes
        .iter()
        .map(|a| JsonAxis {
            axis: a.name,
            unit: a.unit,
            points: a
                .values
                .iter()
                .map(|&(v, pi)| point(env, pi, v, None))
                .collect(),
        })
        .collect();
    let grid = p
        .grid
        .iter()
        .map(|&(f, ms, pi)| point(env, pi, ms, Some(f)))
        .collect();
    let payload = ttas::payload::Payload::<f64>::paper();
    JsonEnvelope {
        law: "tracking",
        suite: "typical",
        seeds: p.seeds.clone(),
        cases: p.cases.iter().map(super::sweep::Case::label).collect(),
        regular_duration_s: p.timing.regular.0,
        regular_from_s: p.timing.regular.1,
        irregular_duration_s: p.timing.irregular.0,
        irregular_from_s: p.timing.irregular.1,
        sea_phase_seed: p.phase_seed,
        mass_error_pct: p.law.mass_error_pct,
        hoist_floor_mass_uncertainty_pct: p.law.floor_uncertainty_pct,
        floor_margin_m_per_s2: p.law.floor_margin,
        mass_feedback: p.law.mass_feedback,
        bus: p.law.bus.any().then_some(JsonBus {
            latency_ms: p.law.bus.latency_ms,
            jitter_ms: p.law.bus.jitter_ms,
            missed_slots: p.law.bus.missed_slots,
            dropped_frames: p.law.bus.dropped_frames,
            seed: p.law.bus.seed,
        }),
        nominal_sea: {
            let s = p.points[0].sea;
            [s.hs, s.tp, s.heading_deg]
        },
        nominal: point(env, 0, 0.0, None),
        axes,
        grid,
        min_hoist_tension_n: worst(env.runs.iter().map(|r| r.outcome.min_hoist)),
        hoist_floor_n: 0.3 * payload.mass() * payload.gravity(),
    }
}

/// Prints the summary: per axis and value the worst reductions, case and seed.
pub(crate) fn print(s: &JsonEnvelope) {
    let n = &s.nominal;
    if let Some(b) = &s.bus {
        println!(
            "bus on every run: latency {}, jitter U[0, {}) ms, missed slots {}, dropped frames {}, bus seed {}",
            b.latency_ms
                .map_or("the point's".to_string(), |ms| format!("{ms} ms")),
            b.jitter_ms,
            b.missed_slots,
            b.dropped_frames,
            b.seed
        );
    }
    println!(
        "\nnominal (noise x1, 60 ms, no bias, Hs {} m / Tp {} s / {} deg), seeds {:?}: worst θ {:.1} %, ψ {:.1} %, traj {:.1} %; worst {:.2} % ({}, seed {}); {}/{} runs >= 90 %; min hoist {:.2} N",
        s.nominal_sea[0],
        s.nominal_sea[1],
        s.nominal_sea[2],
        s.seeds,
        n.worst_theta_reduction_pct,
        n.worst_psi_reduction_pct,
        n.worst_trajectory_reduction_pct,
        n.worst_reduction_pct,
        n.worst_case,
        n.worst_seed,
        n.runs_at_least_90_pct,
        n.runs,
        n.min_hoist_tension_n
    );
    println!(
        "{:<16}{:>9} | {:>6} {:>6} {:>6} | {:>7}  {:<24}{:>6} | {:>9} | {:>8} {:>8}",
        "axis",
        "value",
        "θ %",
        "ψ %",
        "traj %",
        "worst %",
        "(case",
        "seed)",
        "min F_R N",
        "sat",
        "floor"
    );
    let rows = s
        .axes
        .iter()
        .flat_map(|a| a.points.iter().map(move |p| (a.axis.to_string(), p)))
        .chain(
            s.grid
                .iter()
                .map(|p| (format!("grid x{}", p.noise.unwrap_or(f64::NAN)), p)),
        );
    for (name, p) in rows {
        println!(
            "{name:<16}{:>9.2} | {:>6.1} {:>6.1} {:>6.1} | {:>7.2}  {:<24}{:>6} | {:>9.2} | {:>8} {:>8}",
            p.value,
            p.worst_theta_reduction_pct,
            p.worst_psi_reduction_pct,
            p.worst_trajectory_reduction_pct,
            p.worst_reduction_pct,
            p.worst_case,
            p.worst_seed,
            p.min_hoist_tension_n,
            p.saturated_samples,
            p.floor_limited_samples
        );
    }
    println!(
        "hoist >= 0.3 m g = {:.1} N over every controlled run: min {:.2} N ({})",
        s.hoist_floor_n,
        s.min_hoist_tension_n,
        if s.min_hoist_tension_n >= s.hoist_floor_n {
            "PASS"
        } else {
            "FAIL"
        }
    );
}

/// Every file a sweep writes in `out`.
pub(crate) fn outputs(plan: &Plan, out: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = plan
        .axes
        .iter()
        .flat_map(|a| [format!("{}.csv", a.name), format!("{}.svg", a.name)])
        .map(|f| out.join(f))
        .collect();
    if !plan.grid.is_empty() {
        v.push(out.join("grid.csv"));
        v.push(out.join("grid.svg"));
    }
    v.push(out.join("summary.json"));
    v
}

/// A run's columns after the point's own.
fn run_fields(env: &Envelope, r: &RunResult) -> Vec<String> {
    let o = &r.outcome;
    let f = |x: f64| format!("{x:.3}");
    // A measure the uncontrolled twin does not excite has no reduction.
    let g = |k: usize, x: f64| {
        if o.excited[k] {
            f(x)
        } else {
            "n/a".to_string()
        }
    };
    vec![
        r.seed.to_string(),
        env.plan.cases[r.case].label(),
        g(0, o.reduction[0]),
        g(1, o.reduction[1]),
        g(2, o.reduction[2]),
        f(o.worst()),
        g(0, o.about_mean[0]),
        g(1, o.about_mean[1]),
        f(o.min_hoist),
        f(o.tensions.0),
        f(o.tensions.1),
        o.saturated.to_string(),
        o.floor_limited.to_string(),
        o.samples.to_string(),
        o.finished.to_string(),
    ]
}

/// Writes the CSVs, SVGs and the JSON summary into `out`; returns the files written.
pub(crate) fn write_all(
    env: &Envelope,
    summary: &JsonEnvelope,
    out: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    for (a, js) in env.plan.axes.iter().zip(&summary.axes) {
        let csv = out.join(format!("{}.csv", a.name));
        let mut rows = Vec::new();
        for &(v, pi) in &a.values {
            for r in env.runs.iter().filter(|r| r.point == pi) {
                let mut row = vec![format!("{v}")];
                row.extend(run_fields(env, r));
                rows.push(row);
            }
        }
        write_table(&csv, &format!("value,{RUN_HEADER}"), rows)?;
        written.push(csv);
        let svg = out.join(format!("{}.svg", a.name));
        let title = format!(
            "Worst reduction over seeds and cases against {} [{}]",
            a.name, a.unit
        );
        let lines = vec![(String::new(), js.points.clone())];
        figure(&svg, |p| {
            draw(p, &title, &format!("{} [{}]", a.name, a.unit), &lines)
        })?;
        written.push(svg);
    }
    if !env.plan.grid.is_empty() {
        let csv = out.join("grid.csv");
        let mut rows = Vec::new();
        for &(f, ms, pi) in &env.plan.grid {
            for r in env.runs.iter().filter(|r| r.point == pi) {
                let mut row = vec![format!("{f}"), format!("{ms}")];
                row.extend(run_fields(env, r));
                rows.push(row);
            }
        }
        write_table(&csv, &format!("noise,latency_ms,{RUN_HEADER}"), rows)?;
        written.push(csv);
        let mut noises: Vec<f64> = env.plan.grid.iter().map(|g| g.0).collect();
        noises.dedup();
        let lines: Vec<(String, Vec<JsonPoint>)> = noises
            .iter()
            .map(|&f| {
                (
                    format!("noise x{f}"),
                    summary
                        .grid
                        .iter()
                        .filter(|p| p.noise == Some(f))
                        .cloned()
                        .collect(),
                )
            })
            .collect();
        let svg = out.join("grid.svg");
        figure(&svg, |p| {
            draw(
                p,
                "Worst reduction over seeds and cases: noise x latency",
                "latency [ms]",
                &lines,
            )
        })?;
        written.push(svg);
    }
    let json = out.join("summary.json");
    crate::output_guard::check(&json, "output")?;
    let text = serde_json::to_string_pretty(summary)?;
    std::fs::write(&json, text + "\n").map_err(CliError::io(&json))?;
    written.push(json);
    Ok(written)
}

/// The worst θ, ψ and trajectory reductions against the value, one panel each; one line per
/// entry of `lines`; the 90 % line dashed.
fn draw(path: &Path, title: &str, x_desc: &str, lines: &[(String, Vec<JsonPoint>)]) -> DrawResult {
    let root = SVGBackend::new(path, (1500, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 20))?;
    let panels = root.split_evenly((1, 3));
    let xs = lines.iter().flat_map(|(_, v)| v.iter().map(|p| p.value));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (x0, x1) = if x0.is_finite() && x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 1.0, x0 + 1.0)
    };
    let pick = |p: &JsonPoint, k: usize| match k {
        0 => p.worst_theta_reduction_pct,
        1 => p.worst_psi_reduction_pct,
        _ => p.worst_trajectory_reduction_pct,
    };
    let lo = lines
        .iter()
        .flat_map(|(_, v)| v.iter().flat_map(|p| (0..3).map(move |k| pick(p, k))))
        .filter(|x| x.is_finite())
        .fold(80.0_f64, f64::min)
        .max(-100.0)
        - 2.0;
    for (k, (panel, name)) in panels.iter().zip(["θ", "ψ", "trajectory"]).enumerate() {
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, lo..100.0)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(format!("worst {name} reduction [%]"))
            .draw()?;
        let n = lines.len().max(2) - 1;
        for (i, (label, pts)) in lines.iter().enumerate() {
            let colour = ramp(
                (30.0, 90.0, 200.0),
                (220.0, 60.0, 30.0),
                i as f64 / n as f64,
            );
            let series: Vec<(f64, f64)> = pts
                .iter()
                .map(|p| (p.value, pick(p, k)))
                .filter(|(_, y)| y.is_finite())
                .map(|(x, y)| (x, y.max(lo)))
                .collect();
            let s = chart.draw_series(LineSeries::new(series.clone(), colour.stroke_width(2)))?;
            if !label.is_empty() {
                s.label(label.clone())
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
            }
            chart.draw_series(
                series
                    .into_iter()
                    .map(|(x, y)| Circle::new((x, y), 3, colour.filled())),
            )?;
        }
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, 90.0), (x1, 90.0)],
                6,
                4,
                BLACK.stroke_width(1),
            ))?
            .label("90 %")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
        if k == 0 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerLeft)
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}
