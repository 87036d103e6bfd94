//! `ttas envelope`: where the sensed tracking loop's reduction holds. The best law (`Tracking`)
//! under `SensorSuite::typical` through the estimator (the sensing study's loop) is run in the
//! study's cases (Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m and the irregular sea, from rest and
//! from a 5° / 3° swing) over one axis at a time from the nominal point (noise ×1, 60 ms, no
//! bias, the documented irregular sea Hs 2.5 m, Tp 8 s, heading 135°) and a noise × latency
//! grid, for each sensor seed; every run is measured against its uncontrolled twin
//! (`ttas::simulation::measure`).
//!
//! ```text
//! axes      noise × f (every channel's noise density and random walk), loop latency [ms],
//!           MRU attitude bias [deg] (both axes), winch-encoder zero offset [mm] (every line),
//!           load-cell gain error [%] (every cell), Hs [m], Tp [s], heading [deg] (the sea
//!           axes run the irregular cases only: the regular excitation has no sea state)
//! per run   reductions of θ, ψ amplitude and trajectory extent [%] (and of θ, ψ about their
//!           means), min hoist tension, tagline tension range, saturated and floor-limited
//!           samples
//! per point the worst over seeds and cases of each reduction, the worst case and seed
//! ```
//!
//! ```sh
//! cargo run --release -p ttas-cli -- envelope                       # seed 1146, ~5 min on 2 cores
//! cargo run --release -p ttas-cli -- envelope --seeds 1146,1,2 --no-grid
//! cargo run --release -p ttas-cli -- envelope --quick                # seconds
//! ```
//!
//! Outputs (in `--out`, default `out/envelope/`): `<axis>.csv` per axis and `grid.csv` (one row
//! per run: the point's value(s), seed, case, the measures; columns in [`RUN_HEADER`]),
//! `<axis>.svg` and `grid.svg` (the worst reductions against the axis), `summary.json`.
//! Runs are independent and deterministic (rayon; results in job order), so the outputs do not
//! depend on `--threads`.

pub(crate) mod output;
pub(crate) mod sweep;

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;

use crate::error::CliError;
use sweep::{Case, Errors, LawSettings, Outcome, Point, SeaState, Timing};

/// `ttas envelope`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "Where the sensed tracking loop's reduction holds: one axis at a time (noise, latency, biases, sea state) and a noise x latency grid; CSV, SVG, JSON",
    long_about = "The tracking law under SensorSuite::typical through the estimator in the study's \
cases (Conditions 1-3 x l in {0.6, 1.2, 1.8} m and the irregular sea, from rest and from a swing), \
one axis at a time from the nominal point (noise x1, 60 ms, no bias, Hs 2.5 m, Tp 8 s, heading \
135 deg) and a noise x latency grid, for each sensor seed. Per run the reductions against the \
uncontrolled twin, the hoist and tagline tensions, the saturated and floor-limited samples; per \
point the worst over seeds and cases. Runs are independent and deterministic: the results do \
not depend on --threads."
)]
pub struct Args {
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/envelope")]
    out: PathBuf,
    /// Sensor noise seeds, comma-separated.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        default_value = "1146"
    )]
    seeds: Vec<u64>,
    /// Noise factors of the noise axis.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "0.5,1,2,3,5", value_parser = crate::args::positive)]
    noise: Vec<f64>,
    /// Loop latencies of the latency axis [ms], whole 20 ms samples.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "0,20,40,60,80,100,140,200,240", value_parser = crate::args::non_negative)]
    latency_ms: Vec<f64>,
    /// MRU attitude biases of the bias axis [deg] (both axes).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "0.1,0.25,0.5,1", allow_negative_numbers = true, value_parser = crate::args::finite)]
    mru_bias_deg: Vec<f64>,
    /// Winch-encoder zero offsets [mm] (every line).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "-5,-2,2,5", allow_negative_numbers = true, value_parser = crate::args::finite)]
    encoder_offset_mm: Vec<f64>,
    /// Load-cell gain errors [%] (every cell).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "-5,-2,2,5", allow_negative_numbers = true, value_parser = crate::args::finite)]
    load_cell_gain_pct: Vec<f64>,
    /// Significant wave heights of the Hs axis [m] (irregular cases).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "1.5,2.5,3.5", value_parser = crate::args::positive)]
    hs: Vec<f64>,
    /// Peak periods of the Tp axis [s] (irregular cases).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "6,8,10", value_parser = crate::args::positive)]
    tp: Vec<f64>,
    /// Wave headings of the heading axis [deg] (irregular cases).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "90,135,180", allow_negative_numbers = true, value_parser = crate::args::finite)]
    heading_deg: Vec<f64>,
    /// Noise factors of the noise x latency grid.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "1,2,5", value_parser = crate::args::positive)]
    grid_noise: Vec<f64>,
    /// Latencies of the noise x latency grid [ms].
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "0,60,120,200", value_parser = crate::args::non_negative)]
    grid_latency_ms: Vec<f64>,
    /// The nominal irregular sea: Hs [m], Tp [s], heading [deg] [default: 2.5,8,135, the
    /// study's].
    #[arg(long, value_name = "HS,TP,HEADING", value_delimiter = ',', allow_negative_numbers = true, value_parser = crate::args::finite)]
    nominal_sea: Option<Vec<f64>>,
    /// Skip the noise x latency grid.
    #[arg(long)]
    no_grid: bool,
    /// Regular conditions [default: 1,2,3].
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = clap::value_parser!(u8).range(1..=3))]
    conditions: Option<Vec<u8>>,
    /// Hoist lengths of the regular cases [m] [default: 0.6,1.2,1.8].
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = crate::args::positive)]
    lengths: Option<Vec<f64>>,
    /// Skip the irregular cases (and so the sea-state axes).
    #[arg(long)]
    no_irregular: bool,
    /// Regular run length [s], measured over its last half [default: 60].
    #[arg(long, value_name = "S", value_parser = crate::args::positive)]
    regular_duration: Option<f64>,
    /// Irregular run length [s], measured over t >= a fifth of it [default: 300].
    #[arg(long, value_name = "S", value_parser = crate::args::positive)]
    irregular_duration: Option<f64>,
    /// The law's (and the estimator prior's) mass error [%].
    #[arg(long, value_name = "PCT", default_value_t = 0.0, allow_negative_numbers = true, value_parser = crate::args::finite)]
    mass_error_pct: f64,
    /// Hold the hard hoist floor 0.3 m g over this mass interval [%] (AllocationSettings::with_hoist_floor; default: the guard alone).
    #[arg(long, value_name = "PCT", value_parser = crate::args::non_negative)]
    hoist_floor_pct: Option<f64>,
    /// The law keeps its fixed mass (the estimator's mass estimate does not feed it).
    #[arg(long)]
    no_mass_feedback: bool,
    /// Every run's loop latency [ms], any duration (BusTiming's timed path; the latency axis
    /// and the grid are then not swept).
    #[arg(long, value_name = "MS", value_parser = crate::args::non_negative)]
    bus_latency_ms: Option<f64>,
    /// Loop jitter on every run [ms]: each command's latency is the loop latency + U[0, J).
    #[arg(long, value_name = "MS", default_value_t = 0.0, value_parser = crate::args::non_negative)]
    jitter_ms: f64,
    /// Probability of a missed command slot on every run (the winches keep the command acting).
    #[arg(long, value_name = "P", default_value_t = 0.0, value_parser = probability)]
    missed_slots: f64,
    /// Probability of a dropped measurement frame on every run.
    #[arg(long, value_name = "P", default_value_t = 0.0, value_parser = probability)]
    dropped_frames: f64,
    /// Seed of the bus's fault draws.
    #[arg(long, value_name = "SEED", default_value_t = 2022)]
    bus_seed: u64,
    /// The floor's demand margin [m/s^2] (AllocationSettings::with_floor_margin).
    #[arg(long, value_name = "A", default_value_t = 0.0, value_parser = crate::args::non_negative)]
    floor_margin: f64,
    /// A tiny sweep for tests: Condition 1, l = 1.2 m, regular 10 s, irregular 20 s, two
    /// values per axis, no grid (--conditions, --lengths and the durations override it; the
    /// axis lists do not).
    #[arg(long)]
    quick: bool,
    /// Worker threads [default: RAYON_NUM_THREADS or all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// A probability in [0, 1].
fn probability(s: &str) -> Result<f64, String> {
    let p = crate::args::non_negative(s)?;
    if p <= 1.0 {
        Ok(p)
    } else {
        Err(format!("{p} is not a probability in [0, 1]"))
    }
}

/// One axis: its name, unit and the points of its values.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    /// File stem and JSON name.
    pub name: &'static str,
    /// Unit of the values.
    pub unit: &'static str,
    /// The values, and the index of each one's point in [`Plan::points`].
    pub values: Vec<(f64, usize)>,
}

/// Everything one sweep runs.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    /// Sensor seeds.
    pub seeds: Vec<u64>,
    /// The cases (regular and irregular).
    pub cases: Vec<Case>,
    /// Durations and windows.
    pub timing: Timing,
    /// The controlled law.
    pub law: LawSettings,
    /// The distinct points (the nominal first).
    pub points: Vec<Point>,
    /// The axes.
    pub axes: Vec<Axis>,
    /// The noise × latency grid: `(noise, latency ms, point)`.
    pub grid: Vec<(f64, f64, usize)>,
    /// Phase seed of the irregular seas.
    pub phase_seed: u64,
}

/// The nominal point: typical noise, 60 ms, no bias, the documented irregular sea.
pub(crate) const NOMINAL: Point = Point {
    errors: Errors {
        noise: 1.0,
        mru_bias_deg: 0.0,
        encoder_offset_mm: 0.0,
        load_cell_gain_pct: 0.0,
    },
    latency_samples: 3,
    sea: SeaState {
        hs: 2.5,
        tp: 8.0,
        heading_deg: 135.0,
    },
    regular: true,
};

/// The axis values of a sweep (each applied to the nominal point).
#[derive(Debug, Clone)]
pub(crate) struct AxisValues {
    pub noise: Vec<f64>,
    pub latency_ms: Vec<f64>,
    pub mru_bias_deg: Vec<f64>,
    pub encoder_offset_mm: Vec<f64>,
    pub load_cell_gain_pct: Vec<f64>,
    pub hs: Vec<f64>,
    pub tp: Vec<f64>,
    pub heading_deg: Vec<f64>,
    pub grid: Option<(Vec<f64>, Vec<f64>)>,
}

/// Latency \[ms\] as whole controller samples, or a usage error.
fn latency_samples(ms: f64) -> Result<u32, CliError> {
    let n = ms / (sweep::SAMPLE_PERIOD * 1e3);
    let k = n.round();
    if (n - k).abs() > 1e-9 || k > ttas::simulation::MAX_LOOP_LATENCY_SAMPLES as f64 {
        return Err(CliError::Usage(format!(
            "latency {ms} ms is not a whole number of 20 ms controller samples up to {} ms",
            ttas::simulation::MAX_LOOP_LATENCY_SAMPLES * 20
        )));
    }
    Ok(k as u32)
}

impl Plan {
    /// The plan of `values` over `cases` (the irregular cases present or not).
    pub(crate) fn new(
        seeds: Vec<u64>,
        cases: Vec<Case>,
        timing: Timing,
        law: LawSettings,
        nominal_sea: SeaState,
        values: &AxisValues,
    ) -> Result<Self, CliError> {
        let nominal = Point {
            sea: nominal_sea,
            ..NOMINAL
        };
        if seeds.is_empty() {
            return Err(CliError::Usage("--seeds: give at least one seed".into()));
        }
        let irregular = cases.iter().any(|c| c.regular.is_none());
        let mut points = vec![nominal];
        let index = |p: Point, points: &mut Vec<Point>| {
            points.iter().position(|q| *q == p).unwrap_or_else(|| {
                points.push(p);
                points.len() - 1
            })
        };
        let mut axes = Vec::new();
        let mut axis = |name: &'static str,
                        unit: &'static str,
                        vals: &[f64],
                        at: f64,
                        set: &dyn Fn(&mut Point, f64) -> Result<(), CliError>,
                        points: &mut Vec<Point>|
         -> Result<(), CliError> {
            // An axis without values is not swept.
            if vals.is_empty() {
                return Ok(());
            }
            let mut vs: Vec<f64> = vals.to_vec();
            if !vs.iter().any(|v| v.to_bits() == at.to_bits()) {
                vs.push(at);
            }
            vs.sort_by(f64::total_cmp);
            let mut out = Vec::new();
            for v in vs {
                let mut p = nominal;
                set(&mut p, v)?;
                out.push((v, index(p, points)));
            }
            axes.push(Axis {
                name,
                unit,
                values: out,
            });
            Ok(())
        };
        let n = &nominal;
        axis(
            "noise",
            "x",
            &values.noise,
            n.errors.noise,
            &|p, v| {
                p.errors.noise = v;
                Ok(())
            },
            &mut points,
        )?;
        axis(
            "latency",
            "ms",
            &values.latency_ms,
            n.latency_ms(),
            &|p, v| {
                p.latency_samples = latency_samples(v)?;
                Ok(())
            },
            &mut points,
        )?;
        axis(
            "mru_bias",
            "deg",
            &values.mru_bias_deg,
            0.0,
            &|p, v| {
                p.errors.mru_bias_deg = v;
                Ok(())
            },
            &mut points,
        )?;
        axis(
            "encoder_offset",
            "mm",
            &values.encoder_offset_mm,
            0.0,
            &|p, v| {
                p.errors.encoder_offset_mm = v;
                Ok(())
            },
            &mut points,
        )?;
        axis(
            "load_cell_gain",
            "%",
            &values.load_cell_gain_pct,
            0.0,
            &|p, v| {
                p.errors.load_cell_gain_pct = v;
                Ok(())
            },
            &mut points,
        )?;
        if irregular {
            axis(
                "hs",
                "m",
                &values.hs,
                n.sea.hs,
                &|p, v| {
                    p.sea.hs = v;
                    p.regular = v == nominal.sea.hs;
                    Ok(())
                },
                &mut points,
            )?;
            axis(
                "tp",
                "s",
                &values.tp,
                n.sea.tp,
                &|p, v| {
                    p.sea.tp = v;
                    p.regular = v == nominal.sea.tp;
                    Ok(())
                },
                &mut points,
            )?;
            axis(
                "heading",
                "deg",
                &values.heading_deg,
                n.sea.heading_deg,
                &|p, v| {
                    p.sea.heading_deg = v;
                    p.regular = v == nominal.sea.heading_deg;
                    Ok(())
                },
                &mut points,
            )?;
        }
        let mut grid = Vec::new();
        if let Some((noise, lat)) = &values.grid {
            for &f in noise {
                for &ms in lat {
                    let mut p = nominal;
                    p.errors.noise = f;
                    p.latency_samples = latency_samples(ms)?;
                    grid.push((f, ms, index(p, &mut points)));
                }
            }
        }
        Ok(Self {
            seeds,
            cases,
            timing,
            law,
            points,
            axes,
            grid,
            phase_seed: ttas::ship::VesselMotion::<f64>::PAPER_IRREGULAR_SEED,
        })
    }

    /// The controlled jobs: `(point, seed, case)`.
    fn jobs(&self) -> Vec<(usize, u64, usize)> {
        let mut jobs = Vec::new();
        for (pi, p) in self.points.iter().enumerate() {
            for &seed in &self.seeds {
                for (ci, c) in self.cases.iter().enumerate() {
                    if c.regular.is_none() || p.regular {
                        jobs.push((pi, seed, ci));
                    }
                }
            }
        }
        // The irregular runs (5× longer) first, so that the last jobs are short.
        jobs.sort_by_key(|&(_, _, ci)| self.cases[ci].regular.is_some());
        jobs
    }
}

/// One controlled run's result.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunResult {
    /// Index into [`Plan::points`].
    pub point: usize,
    /// Sensor seed.
    pub seed: u64,
    /// Index into [`Plan::cases`].
    pub case: usize,
    /// Its measures.
    pub outcome: Outcome,
}

/// A finished sweep.
#[derive(Debug)]
pub(crate) struct Envelope {
    /// What ran.
    pub plan: Plan,
    /// Every controlled run, in job order.
    pub runs: Vec<RunResult>,
    /// Compute time of the runs \[s\].
    pub compute_s: f64,
}

/// Runs `plan` on the current rayon pool.
pub(crate) fn sweep(plan: Plan, quiet: bool) -> Result<Envelope, CliError> {
    let seas = sweep::seas(&plan.points, plan.phase_seed)?;
    let start = Instant::now();
    // The twins: each regular case once, each irregular case once per sea state.
    let mut twin_keys: Vec<(usize, Option<[u64; 3]>)> = Vec::new();
    for (ci, c) in plan.cases.iter().enumerate() {
        if c.regular.is_some() {
            twin_keys.push((ci, None));
        } else {
            let mut keys: Vec<[u64; 3]> = plan.points.iter().map(|p| p.sea.key()).collect();
            keys.sort_unstable();
            keys.dedup();
            twin_keys.extend(keys.into_iter().map(|k| (ci, Some(k))));
        }
    }
    let nominal_sea = plan.points[0].sea.key();
    let sea_of = |k: Option<[u64; 3]>| &seas[&k.unwrap_or(nominal_sea)];
    let jobs = plan.jobs();
    let bar = crate::progress::bar(twin_keys.len() + jobs.len(), "runs", quiet);
    let twins: Vec<Result<ttas::simulation::MeasuredRun<f64>, ttas::Error>> = twin_keys
        .par_iter()
        .map(|&(ci, k)| {
            let r = sweep::twin(&plan.cases[ci], &plan.timing, sea_of(k));
            bar.inc(1);
            r
        })
        .collect();
    let mut twin_of = std::collections::HashMap::new();
    for (key, t) in twin_keys.iter().zip(twins) {
        twin_of.insert(*key, t?);
    }
    let results: Vec<Result<RunResult, ttas::Error>> = jobs
        .par_iter()
        .map(|&(pi, seed, ci)| {
            let p = &plan.points[pi];
            let case = &plan.cases[ci];
            let key = case.regular.is_none().then(|| p.sea.key());
            let r = sweep::controlled(
                case,
                p,
                seed,
                &plan.law,
                &plan.timing,
                sea_of(key),
                &twin_of[&(ci, key)],
            )
            .map(|outcome| RunResult {
                point: pi,
                seed,
                case: ci,
                outcome,
            });
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let runs = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok(Envelope {
        plan,
        runs,
        compute_s: start.elapsed().as_secs_f64(),
    })
}

/// The study's cases over `conditions` × `lengths` (and the irregular sea), from rest and from
/// a swing.
pub(crate) fn cases(conditions: &[u8], lengths: &[f64], irregular: bool) -> Vec<Case> {
    let mut out = Vec::new();
    if irregular {
        out.extend([false, true].map(|swing| Case {
            regular: None,
            swing,
        }));
    }
    for &c in conditions {
        for &l in lengths {
            for swing in [false, true] {
                out.push(Case {
                    regular: Some((c, l)),
                    swing,
                });
            }
        }
    }
    out
}

/// The coarse envelope of `ttas reproduce-paper` (seed 1146; noise ×2; 200 ms; an MRU bias of
/// 0.5°; encoder offsets +5 mm; load-cell gain +5 %; Hs 3.5 m; heading 90°; no grid; `quick`:
/// noise ×2, 120 ms and Hs 3.5 m alone) over the study's cases and timing,
/// run on `threads` workers, written into `out`; returns its JSON summary, the files written
/// and the compute time of its runs \[s\].
#[allow(clippy::too_many_arguments)]
pub(crate) fn coarse(
    quick: bool,
    conditions: &[u8],
    lengths: &[f64],
    irregular: bool,
    timing: Timing,
    threads: usize,
    quiet: bool,
    out: &std::path::Path,
) -> Result<(output::JsonEnvelope, Vec<PathBuf>, f64), CliError> {
    let values = if quick {
        AxisValues {
            noise: vec![2.0],
            latency_ms: vec![120.0],
            mru_bias_deg: vec![],
            encoder_offset_mm: vec![],
            load_cell_gain_pct: vec![],
            hs: vec![3.5],
            tp: vec![],
            heading_deg: vec![],
            grid: None,
        }
    } else {
        AxisValues {
            noise: vec![2.0],
            latency_ms: vec![200.0],
            mru_bias_deg: vec![0.5],
            encoder_offset_mm: vec![5.0],
            load_cell_gain_pct: vec![5.0],
            hs: vec![3.5],
            tp: vec![],
            heading_deg: vec![90.0],
            grid: None,
        }
    };
    let law = LawSettings {
        mass_error_pct: 0.0,
        floor_uncertainty_pct: None,
        floor_margin: 0.0,
        mass_feedback: true,
        bus: sweep::BusFaults::default(),
    };
    let plan = Plan::new(
        vec![crate::reproduce_paper::SENSOR_SEED],
        cases(conditions, lengths, irregular),
        timing,
        law,
        NOMINAL.sea,
        &values,
    )?;
    let outputs = output::outputs(&plan, out);
    crate::output_guard::check_all(outputs.iter().map(PathBuf::as_path), "--out")?;
    std::fs::create_dir_all(out).map_err(CliError::io(out))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Failed(format!("envelope threads: {e}")))?;
    let env = pool.install(|| sweep(plan, quiet))?;
    let summary = output::summarise(&env);
    println!(
        "
Envelope (coarse; `ttas envelope` for the full sweep): tracking, typical sensors"
    );
    output::print(&summary);
    let written = output::write_all(&env, &summary, out)?;
    Ok((summary, written, env.compute_s))
}

/// Runs `ttas envelope`.
pub fn run(a: Args) -> Result<(), CliError> {
    let wall = Instant::now();
    let (conditions, lengths, timing, values) = if a.quick {
        (
            vec![1],
            vec![1.2],
            Timing {
                regular: (10.0, 5.0),
                irregular: (20.0, 10.0),
            },
            AxisValues {
                noise: vec![2.0],
                latency_ms: vec![120.0],
                mru_bias_deg: vec![0.5],
                encoder_offset_mm: vec![5.0],
                load_cell_gain_pct: vec![5.0],
                hs: vec![3.5],
                tp: vec![6.0],
                heading_deg: vec![90.0],
                grid: None,
            },
        )
    } else {
        (
            vec![1, 2, 3],
            vec![0.6, 1.2, 1.8],
            Timing {
                regular: (60.0, 30.0),
                irregular: (300.0, 60.0),
            },
            AxisValues {
                noise: a.noise.clone(),
                latency_ms: a.latency_ms.clone(),
                mru_bias_deg: a.mru_bias_deg.clone(),
                encoder_offset_mm: a.encoder_offset_mm.clone(),
                load_cell_gain_pct: a.load_cell_gain_pct.clone(),
                hs: a.hs.clone(),
                tp: a.tp.clone(),
                heading_deg: a.heading_deg.clone(),
                grid: (!a.no_grid).then(|| (a.grid_noise.clone(), a.grid_latency_ms.clone())),
            },
        )
    };
    let mut timing = timing;
    if let Some(d) = a.regular_duration {
        timing.regular = (d, d / 2.0);
    }
    if let Some(d) = a.irregular_duration {
        timing.irregular = (d, d / 5.0);
    }
    let law = LawSettings {
        mass_error_pct: a.mass_error_pct,
        floor_uncertainty_pct: a.hoist_floor_pct,
        floor_margin: a.floor_margin,
        mass_feedback: !a.no_mass_feedback,
        bus: sweep::BusFaults {
            latency_ms: a.bus_latency_ms,
            jitter_ms: a.jitter_ms,
            missed_slots: a.missed_slots,
            dropped_frames: a.dropped_frames,
            seed: a.bus_seed,
        },
    };
    let mut values = values;
    if let Some(ms) = a.bus_latency_ms {
        // One latency for every run: the latency axis and the grid have nothing to sweep.
        values.latency_ms.clear();
        values.grid = None;
        if ms + a.jitter_ms > ttas::simulation::MAX_LOOP_LATENCY_SAMPLES as f64 * 20.0 {
            return Err(CliError::Usage(format!(
                "--bus-latency-ms {ms} + --jitter-ms {} is over {} ms",
                a.jitter_ms,
                ttas::simulation::MAX_LOOP_LATENCY_SAMPLES * 20
            )));
        }
    }
    let cases = cases(
        &a.conditions.clone().unwrap_or(conditions),
        &a.lengths.clone().unwrap_or(lengths),
        !a.no_irregular,
    );
    let sea = match a.nominal_sea.as_deref() {
        None => NOMINAL.sea,
        Some([hs, tp, heading_deg]) => SeaState {
            hs: *hs,
            tp: *tp,
            heading_deg: *heading_deg,
        },
        Some(v) => {
            return Err(CliError::Usage(format!(
                "--nominal-sea: expected HS,TP,HEADING, got {} values",
                v.len()
            )))
        }
    };
    if !(sea.hs > 0.0 && sea.tp > 0.0) {
        return Err(CliError::Usage(
            "--nominal-sea: Hs and Tp must be > 0".into(),
        ));
    }
    let plan = Plan::new(a.seeds.clone(), cases, timing, law, sea, &values)?;
    let outputs = output::outputs(&plan, &a.out);
    crate::output_guard::check_all(outputs.iter().map(PathBuf::as_path), "--out")?;
    std::fs::create_dir_all(&a.out).map_err(CliError::io(&a.out))?;
    if let Some(n) = a.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::try_from(n).unwrap_or(usize::MAX))
            .build_global()
            .map_err(|e| CliError::Failed(format!("--threads: {e}")))?;
    }
    println!(
        "envelope: tracking, SensorSuite::typical through the estimator; {} points x {} seed(s) x up to {} cases on {} thread(s){}",
        plan.points.len(),
        plan.seeds.len(),
        plan.cases.len(),
        rayon::current_num_threads(),
        if a.quick { "  [--quick: NOT the full sweep]" } else { "" }
    );
    let env = sweep(plan, a.quiet)?;
    let summary = output::summarise(&env);
    output::print(&summary);
    let written = output::write_all(&env, &summary, &a.out)?;
    for w in &written {
        println!("  wrote {}", w.display());
    }
    println!(
        "wall time {:.1} s ({} runs)",
        wall.elapsed().as_secs_f64(),
        env.runs.len()
    );
    Ok(())
}
