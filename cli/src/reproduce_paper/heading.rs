//! The heading study: a slender rigid load's yaw held by the taglines (the LQR heading law
//! `HeadingLqr`, the scenario's `kind = "heading_lqr"`) against the same load left alone, in the paper's irregular sea with a gusty wind, on an
//! elastic hoist rope (`cli/scenarios/rigid_heading.toml`, built through the plant
//! specification: the scenario file is the study's single source).
//!
//! ```text
//! load      2 m × 0.2 m × 0.2 m box, 25 kg (I_z = 8.42 kg m²), the sling apex 0.6 m above
//!           its centre of mass, taglines 1, 2 at its ends, 3 at its middle
//! sea       JONSWAP Hs 2.5 m, Tp 8 s, heading 135°, the sample barge, seed 1146
//! wind      10 m/s at 10 m towards −45° (45° to the jib plane), Frøya turbulence, seed 7
//! rope      EA = 1e5 N, 500 N s/m: slack and snap located, the run goes on
//! runs      {from rest, from a swing θ 5° ψ 3°} × {no control, heading law}, 60 s, the law
//!           turning the load from 40° to the 50° setpoint at ≤ 2°/s
//! measured  over t ≥ 10 s: the yaw's largest error from the setpoint, the swing amplitudes
//!           and the trajectory extent (as the main study), their reductions, the tensions,
//!           the hoist's minimum, every slack episode of the hoist with its snap's peak
//! ```
//!
//! Writes `heading/series_<initial>.csv` and `heading/fig_heading.svg`; the JSON block
//! `heading`. The runs above have perfect sensing (the load's pose measured exactly). The
//! sensed column (`heading.sensed`, `heading/sensed_<initial>.csv`) runs the same law on the
//! typical crane suite with the typical load IMU (`[sensors.load_imu]`: the pose from the
//! load attitude filter, the centre of mass from the estimated hook) and a 60 ms loop latency
//! (the law carrying its state across it through its own model, the measurement unforecast;
//! the hook's offset and velocity out of its cost, [`SENSED_SIGMA_HOOK`]), then the same with the heading reference out over 20–40 s (the filter coasting on the
//! gyro); its reductions are against the uncontrolled runs above.

use std::path::{Path, PathBuf};
use std::time::Instant;

use plotters::prelude::*;
use serde::Serialize;
use ttas::control::{AnyLaw, NoControl};
use ttas::metrics::{SwingMeter, SwingSummary};
use ttas::simulation::columns::run_observed;
use ttas::simulation::SimReport;
use ttas::spec::PlantSpec;

use crate::csv_out::{num, write_table};
use crate::error::CliError;

/// The scenario the study runs.
const SCENARIO: &str = include_str!("../../scenarios/rigid_heading.toml");
/// The scenario's path, for the JSON block.
const SCENARIO_PATH: &str = "cli/scenarios/rigid_heading.toml";
/// Each run's length \[s\].
const DURATION_S: f64 = 60.0;
/// Measured from this time \[s\] (the turn to the setpoint is over by then).
pub(crate) const FROM_S: f64 = 10.0;
/// The targets.
const YAW_TOLERANCE_DEG: f64 = 0.5;
const REDUCTION_TARGET_PCT: f64 = 97.0;
const TENSION_RANGE_N: (f64, f64) = (5.0, 150.0);
const HOIST_FLOOR_FRACTION: f64 = 0.3;

/// The sensed column: loop latency \[s\], heading outage \[s\], yaw tolerance \[deg\] and the
/// reduction target \[%\].
const SENSED_LATENCY_S: f64 = 0.06;
const SENSED_OUTAGE_S: [f64; 2] = [20.0, 40.0];
const SENSED_YAW_TOLERANCE_DEG: f64 = 2.0;
/// The sensed runs' weights of the hook's horizontal offset \[m\] and velocity \[m/s\] in the
/// LQR heading law's cost (`sigma_position`, `sigma_velocity`): large, so that the hook's
/// estimate does not enter the command (measured: with the perfect-sensing weights the sensed
/// loop lost the load within 2 s).
const SENSED_SIGMA_HOOK: f64 = 1000.0;
const SENSED_REDUCTION_TARGET_PCT: f64 = 90.0;

/// The initial states.
const INITIALS: [(&str, f64, f64); 2] = [("rest", 0.0, 0.0), ("swing", 5.0, 3.0)];

#[derive(Clone, Copy)]
struct Row {
    t: f64,
    yaw: f64,
    roll: f64,
    pitch: f64,
    theta: f64,
    psi: f64,
    dx: f64,
    dy: f64,
    hoist: f64,
    tensions: [f64; 3],
}

struct HeadingRun {
    initial: &'static str,
    controlled: bool,
    /// The sensed column: `Some(heading outage)`; `None`: perfect sensing.
    sensed: Option<bool>,
    /// The load attitude filter's samples and coasting samples (sensed runs).
    coasting: Option<(u64, u64)>,
    rows: Vec<Row>,
    report: SimReport<f64>,
    wall_s: f64,
}

/// One run of the sensed column.
#[derive(Serialize)]
pub(crate) struct JsonSensedRun {
    initial: &'static str,
    /// The heading reference out over `heading_outage_s`.
    heading_outage: bool,
    /// Largest |yaw − setpoint| over t ≥ 10 s \[deg\].
    yaw_max_error_deg: f64,
    theta_amplitude_deg: f64,
    psi_amplitude_deg: f64,
    /// θ, ψ amplitudes about the run's means over t ≥ 10 s \[deg\].
    theta_amplitude_about_mean_deg: f64,
    psi_amplitude_about_mean_deg: f64,
    trajectory_extent_m: f64,
    /// Against the uncontrolled run from the same state \[%\] (θ, ψ about zero).
    theta_reduction_pct: f64,
    psi_reduction_pct: f64,
    /// θ, ψ about their means against the uncontrolled run's about its means \[%\] (the
    /// targets' measure).
    theta_about_mean_reduction_pct: f64,
    psi_about_mean_reduction_pct: f64,
    trajectory_reduction_pct: f64,
    min_tagline_tension_n: f64,
    max_tagline_tension_n: f64,
    min_hoist_tension_n: f64,
    /// Controller samples the load attitude filter ran at, and those it ended coasting.
    filter_samples: u64,
    coasting_samples: u64,
    t_end_s: f64,
}

/// The targets of the sensed column.
#[derive(Serialize)]
pub(crate) struct JsonSensedTargets {
    yaw_tolerance_deg: f64,
    worst_yaw_error_deg: f64,
    yaw_held: bool,
    reduction_target_pct: f64,
    worst_reduction_pct: f64,
    reductions_met: bool,
    tensions_within_bounds: bool,
    hoist_above_floor: bool,
    /// The filter coasted during every outage run.
    coasted_in_outages: bool,
}

/// `heading.sensed`: the law on the typical suite and load IMU.
#[derive(Serialize)]
pub(crate) struct JsonHeadingSensed {
    suite: &'static str,
    latency_s: f64,
    heading_outage_s: [f64; 2],
    runs: Vec<JsonSensedRun>,
    targets: JsonSensedTargets,
}

/// One slack episode of the hoist rope.
#[derive(Serialize, Clone, Copy)]
pub(crate) struct JsonSlack {
    /// First sample with the rope slack \[s\].
    t_start_s: f64,
    /// First sample with it taut again \[s\] (`null`: slack at the end).
    t_end_s: Option<f64>,
    /// The hoist's peak tension in the second after it snapped taut \[N\].
    peak_tension_n: Option<f64>,
}

#[derive(Serialize)]
pub(crate) struct JsonHeadingRun {
    initial: &'static str,
    controlled: bool,
    /// Largest |yaw − setpoint| over t ≥ 10 s \[deg\].
    yaw_max_error_deg: f64,
    /// The yaw's range over t ≥ 10 s \[deg\].
    yaw_range_deg: f64,
    /// Largest |roll|, |pitch| over t ≥ 10 s \[deg\].
    max_tilt_deg: f64,
    /// θ, ψ amplitudes about zero (the main study's measure) \[deg\].
    theta_amplitude_deg: f64,
    psi_amplitude_deg: f64,
    /// θ, ψ amplitudes about the run's means over t ≥ 10 s (the swing about the held pose's
    /// steady lean: the targets' measure) \[deg\].
    theta_amplitude_about_mean_deg: f64,
    psi_amplitude_about_mean_deg: f64,
    trajectory_extent_m: f64,
    min_tagline_tension_n: f64,
    max_tagline_tension_n: f64,
    min_hoist_tension_n: f64,
    /// Slack episodes of the hoist rope (sampled at the controller's 50 Hz).
    slack_episodes: Vec<JsonSlack>,
    /// The run's located slack and snap crossings and the largest snap peak \[N\].
    located_slack_events: u64,
    located_snap_events: u64,
    max_snap_tension_n: Option<f64>,
    saturated_samples: u64,
    t_end_s: f64,
}

#[derive(Serialize)]
pub(crate) struct JsonHeadingReduction {
    initial: &'static str,
    /// θ, ψ about zero.
    theta_pct: f64,
    psi_pct: f64,
    /// θ, ψ about their means (the targets' measure).
    theta_about_mean_pct: f64,
    psi_about_mean_pct: f64,
    trajectory_pct: f64,
}

#[derive(Serialize)]
pub(crate) struct JsonHeadingTargets {
    yaw_tolerance_deg: f64,
    worst_yaw_error_deg: f64,
    worst_yaw_case: &'static str,
    yaw_held: bool,
    reduction_target_pct: f64,
    worst_reduction_pct: f64,
    worst_reduction_case: String,
    reductions_met: bool,
    tensions_within_bounds: bool,
    hoist_floor_n: f64,
    hoist_above_floor: bool,
    controlled_slack_episodes: usize,
    uncontrolled_slack_episodes: usize,
}

/// The `heading` block of the JSON result.
#[derive(Serialize)]
pub(crate) struct JsonHeading {
    scenario: &'static str,
    setpoint_deg: f64,
    measured_from_s: f64,
    duration_s: f64,
    runs: Vec<JsonHeadingRun>,
    reductions: Vec<JsonHeadingReduction>,
    targets: JsonHeadingTargets,
    sensed: JsonHeadingSensed,
}

fn spec(initial: (f64, f64), controlled: bool, duration: f64) -> Result<PlantSpec, CliError> {
    let mut spec: PlantSpec =
        toml::from_str(SCENARIO).map_err(|e| CliError::Failed(format!("{SCENARIO_PATH}: {e}")))?;
    spec.initial.theta_deg = Some(initial.0);
    spec.initial.psi_deg = Some(initial.1);
    spec.simulation.duration = duration;
    if !controlled {
        spec.controller = ttas::spec::ControllerSpec::None(ttas::spec::NoKeys {});
    }
    Ok(spec)
}

/// The scenario on the typical suite with the typical load IMU, 60 ms latency, the heading
/// reference out over [`SENSED_OUTAGE_S`] when `outage`.
fn sensed_spec(initial: (f64, f64), outage: bool, duration: f64) -> Result<PlantSpec, CliError> {
    let mut spec = spec(initial, true, duration)?;
    spec.sensors.suite = Some(ttas::spec::SuiteKind::Typical);
    spec.sensors.latency_s = Some(SENSED_LATENCY_S);
    spec.sensors.load_imu = Some(ttas::spec::LoadImuKeys {
        heading_outage_s: outage.then_some(SENSED_OUTAGE_S),
        ..ttas::spec::LoadImuKeys::default()
    });
    // The sensed tuning: the hook's offset and velocity left out of the cost (their estimate,
    // the swing filter's rope angles on the point-mass model, destabilised the loop).
    if let ttas::spec::ControllerSpec::HeadingLqr(h) = &mut spec.controller {
        h.sigma_position = Some(SENSED_SIGMA_HOOK);
        h.sigma_velocity = Some(SENSED_SIGMA_HOOK);
    }
    Ok(spec)
}

fn setpoint_deg() -> Result<f64, CliError> {
    match spec((0.0, 0.0), true, 1.0)?.controller {
        ttas::spec::ControllerSpec::Heading(h) => Ok(h.yaw_deg.unwrap_or(0.0)),
        ttas::spec::ControllerSpec::HeadingLqr(h) => Ok(h.yaw_deg.unwrap_or(0.0)),
        _ => Err(CliError::Failed(format!(
            "{SCENARIO_PATH}: expected controller kind = \"heading\" or \"heading_lqr\""
        ))),
    }
}

fn one(
    initial: &'static str,
    state: (f64, f64),
    (controlled, sensed): (bool, Option<bool>),
    duration: f64,
) -> Result<HeadingRun, CliError> {
    let wall = Instant::now();
    let spec = match sensed {
        None => spec(state, controlled, duration)?,
        Some(outage) => sensed_spec(state, outage, duration)?,
    };
    let built = spec
        .build(Path::new("."))
        .map_err(|e| CliError::Failed(format!("{SCENARIO_PATH}: {e}")))?;
    let mut plant = built.plant().map_err(ttas::Error::from)?;
    let mut law: AnyLaw<f64> = if controlled {
        built.law
    } else {
        AnyLaw::None(NoControl)
    };
    let mut rows = Vec::new();
    let mut yaw_prev: Option<f64> = None;
    let report = run_observed(&mut plant, &mut law, &mut |s, pose| {
        let Some(p) = pose else { return };
        let yaw = match yaw_prev {
            Some(prev) => ttas::swing::unwrap_angle(prev, p.yaw()),
            None => p.yaw(),
        };
        yaw_prev = Some(yaw);
        let (roll, pitch, _) = p.attitude.euler_angles();
        rows.push(Row {
            t: s.t,
            yaw,
            roll,
            pitch,
            theta: s.swing[0],
            psi: s.swing[1],
            dx: s.payload.x - s.jib_head.x,
            dy: s.payload.y - s.jib_head.y,
            hoist: s.hoist_tension,
            tensions: s.tensions,
        });
    })
    .map_err(ttas::Error::from)?;
    let coasting = plant
        .load_attitude()
        .map(|s| (s.samples, s.coasting_samples));
    Ok(HeadingRun {
        initial,
        controlled,
        sensed,
        coasting,
        rows,
        report,
        wall_s: wall.elapsed().as_secs_f64(),
    })
}

fn meter(run: &HeadingRun) -> SwingMeter<f64> {
    let mut m = SwingMeter::new();
    for r in run.rows.iter().filter(|r| r.t >= FROM_S) {
        m.push(r.theta, r.psi, r.dx, r.dy);
    }
    m
}

/// The swing measures over t ≥ [`FROM_S`], θ and ψ about zero.
fn summary(run: &HeadingRun) -> Option<SwingSummary<f64>> {
    meter(run).summary()
}

/// The same with θ and ψ about their means over t ≥ [`FROM_S`].
fn summary_about_mean(run: &HeadingRun) -> Option<SwingSummary<f64>> {
    meter(run).summary_about_mean()
}

/// The slack episodes of the hoist (sampled): where its tension is at or below zero.
fn slack_episodes(rows: &[Row]) -> Vec<JsonSlack> {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (i, r) in rows.iter().enumerate() {
        match (start, r.hoist <= 0.0) {
            (None, true) => start = Some(r.t),
            (Some(t0), false) => {
                let peak = rows[i..]
                    .iter()
                    .take_while(|q| q.t <= r.t + 1.0)
                    .map(|q| q.hoist)
                    .fold(f64::NEG_INFINITY, f64::max);
                out.push(JsonSlack {
                    t_start_s: t0,
                    t_end_s: Some(r.t),
                    peak_tension_n: peak.is_finite().then_some(peak),
                });
                start = None;
            }
            _ => {}
        }
    }
    if let Some(t0) = start {
        out.push(JsonSlack {
            t_start_s: t0,
            t_end_s: None,
            peak_tension_n: None,
        });
    }
    out
}

fn json_run(run: &HeadingRun, setpoint: f64) -> JsonHeadingRun {
    let measured: Vec<&Row> = run.rows.iter().filter(|r| r.t >= FROM_S).collect();
    let fold = |f: &dyn Fn(&Row) -> f64, init: f64, op: fn(f64, f64) -> f64| {
        measured.iter().map(|r| f(r)).fold(init, op)
    };
    let err = fold(&|r| (r.yaw.to_degrees() - setpoint).abs(), 0.0, f64::max);
    let yaw_lo = fold(&|r| r.yaw.to_degrees(), f64::INFINITY, f64::min);
    let yaw_hi = fold(&|r| r.yaw.to_degrees(), f64::NEG_INFINITY, f64::max);
    let tilt = fold(
        &|r| r.roll.abs().max(r.pitch.abs()).to_degrees(),
        0.0,
        f64::max,
    );
    let s = summary(run);
    let sm = summary_about_mean(run);
    let all = &run.rows;
    let t_lo = all
        .iter()
        .flat_map(|r| r.tensions)
        .fold(f64::INFINITY, f64::min);
    let t_hi = all
        .iter()
        .flat_map(|r| r.tensions)
        .fold(f64::NEG_INFINITY, f64::max);
    let hoist = all.iter().map(|r| r.hoist).fold(f64::INFINITY, f64::min);
    let rep = &run.report;
    JsonHeadingRun {
        initial: run.initial,
        controlled: run.controlled,
        yaw_max_error_deg: err,
        yaw_range_deg: yaw_hi - yaw_lo,
        max_tilt_deg: tilt,
        theta_amplitude_deg: s.map_or(f64::NAN, |s| s.theta_amplitude.to_degrees()),
        psi_amplitude_deg: s.map_or(f64::NAN, |s| s.psi_amplitude.to_degrees()),
        theta_amplitude_about_mean_deg: sm.map_or(f64::NAN, |s| s.theta_amplitude.to_degrees()),
        psi_amplitude_about_mean_deg: sm.map_or(f64::NAN, |s| s.psi_amplitude.to_degrees()),
        trajectory_extent_m: s.map_or(f64::NAN, |s| s.extent),
        min_tagline_tension_n: t_lo,
        max_tagline_tension_n: t_hi,
        min_hoist_tension_n: hoist,
        slack_episodes: slack_episodes(all),
        located_slack_events: rep.slack_events,
        located_snap_events: rep.snap_events,
        max_snap_tension_n: rep.max_snap_tension.map(|(_, f)| f),
        saturated_samples: rep.saturated_samples,
        t_end_s: rep.t_end,
    }
}

/// Runs the study (on up to `threads` threads), writes its files into `out/heading/` and
/// returns the JSON block, the files written and the runs' summed wall time \[s\].
pub(crate) fn run(
    out: &Path,
    threads: usize,
) -> Result<(JsonHeading, Vec<PathBuf>, f64), CliError> {
    let duration = DURATION_S;
    let setpoint = setpoint_deg()?;
    type Job = (&'static str, (f64, f64), (bool, Option<bool>));
    let jobs: Vec<Job> = INITIALS
        .iter()
        .flat_map(|&(name, th, ps)| {
            [
                (name, (th, ps), (false, None)),
                (name, (th, ps), (true, None)),
                (name, (th, ps), (true, Some(false))),
                (name, (th, ps), (true, Some(true))),
            ]
        })
        .collect();
    let mut slots: Vec<Option<Result<HeadingRun, CliError>>> =
        (0..jobs.len()).map(|_| None).collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(&mut slots);
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, jobs.len()) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(name, state, controlled)) = jobs.get(i) else {
                    break;
                };
                let r = one(name, state, controlled, duration);
                if let Ok(mut g) = results.lock() {
                    g[i] = Some(r);
                }
            });
        }
    });
    let mut all = Vec::new();
    for r in slots {
        all.push(r.ok_or_else(|| CliError::Failed("heading study: a run was lost".into()))??);
    }
    let compute: f64 = all.iter().map(|r| r.wall_s).sum();
    let (sensed_runs, runs): (Vec<HeadingRun>, Vec<HeadingRun>) =
        all.into_iter().partition(|r| r.sensed.is_some());

    let json_runs: Vec<JsonHeadingRun> = runs.iter().map(|r| json_run(r, setpoint)).collect();
    let mut reductions = Vec::new();
    for &(name, _, _) in &INITIALS {
        let get = |c: bool| runs.iter().find(|r| r.initial == name && r.controlled == c);
        if let (Some(Some(w)), Some(Some(c)), Some(Some(wm)), Some(Some(cm))) = (
            get(false).map(summary),
            get(true).map(summary),
            get(false).map(summary_about_mean),
            get(true).map(summary_about_mean),
        ) {
            let r = c.reduction_from(&w);
            let rm = cm.reduction_from(&wm);
            reductions.push(JsonHeadingReduction {
                initial: name,
                theta_pct: r.theta_amplitude,
                psi_pct: r.psi_amplitude,
                theta_about_mean_pct: rm.theta_amplitude,
                psi_about_mean_pct: rm.psi_amplitude,
                trajectory_pct: r.extent,
            });
        }
    }
    let controlled: Vec<&JsonHeadingRun> = json_runs.iter().filter(|r| r.controlled).collect();
    let (worst_yaw, worst_yaw_case) = controlled
        .iter()
        .map(|r| (r.yaw_max_error_deg, r.initial))
        .fold((0.0, ""), |a, b| if b.0 >= a.0 { b } else { a });
    let (worst_red, worst_red_case) = reductions
        .iter()
        .flat_map(|r| {
            [
                (
                    r.theta_about_mean_pct,
                    format!("{} theta about its mean", r.initial),
                ),
                (
                    r.psi_about_mean_pct,
                    format!("{} psi about its mean", r.initial),
                ),
                (r.trajectory_pct, format!("{} trajectory", r.initial)),
            ]
        })
        .fold((f64::INFINITY, String::new()), |a, b| {
            if b.0 < a.0 || b.0.is_nan() {
                b
            } else {
                a
            }
        });
    let floor = HOIST_FLOOR_FRACTION * 25.0 * 9.8;
    let targets = JsonHeadingTargets {
        yaw_tolerance_deg: YAW_TOLERANCE_DEG,
        worst_yaw_error_deg: worst_yaw,
        worst_yaw_case,
        yaw_held: worst_yaw <= YAW_TOLERANCE_DEG,
        reduction_target_pct: REDUCTION_TARGET_PCT,
        worst_reduction_pct: worst_red,
        worst_reduction_case: worst_red_case,
        reductions_met: worst_red >= REDUCTION_TARGET_PCT,
        tensions_within_bounds: controlled.iter().all(|r| {
            r.min_tagline_tension_n >= TENSION_RANGE_N.0 - 1e-9
                && r.max_tagline_tension_n <= TENSION_RANGE_N.1 + 1e-9
        }),
        hoist_floor_n: floor,
        hoist_above_floor: controlled.iter().all(|r| r.min_hoist_tension_n >= floor),
        controlled_slack_episodes: controlled.iter().map(|r| r.slack_episodes.len()).sum(),
        uncontrolled_slack_episodes: json_runs
            .iter()
            .filter(|r| !r.controlled)
            .map(|r| r.slack_episodes.len())
            .sum(),
    };

    let sensed = json_sensed(&runs, &sensed_runs, setpoint, floor);
    let dir = out.join("heading");
    std::fs::create_dir_all(&dir).map_err(CliError::io(&dir))?;
    let mut written = Vec::new();
    for &(name, _, _) in &INITIALS {
        let path = dir.join(format!("sensed_{name}.csv"));
        let get = |o: bool| {
            sensed_runs
                .iter()
                .find(|r| r.initial == name && r.sensed == Some(o))
        };
        if let (Some(a), Some(b)) = (get(false), get(true)) {
            write_table(
                &path,
                "t,yaw_deg_sensed,yaw_deg_heading_out,theta_deg_sensed,theta_deg_heading_out,psi_deg_sensed,psi_deg_heading_out,F_R_sensed,F_R_heading_out,T1,T2,T3",
                a.rows.iter().zip(&b.rows).map(|(a, b)| {
                    vec![
                        num(a.t),
                        num(a.yaw.to_degrees()),
                        num(b.yaw.to_degrees()),
                        num(a.theta.to_degrees()),
                        num(b.theta.to_degrees()),
                        num(a.psi.to_degrees()),
                        num(b.psi.to_degrees()),
                        num(a.hoist),
                        num(b.hoist),
                        num(a.tensions[0]),
                        num(a.tensions[1]),
                        num(a.tensions[2]),
                    ]
                }),
            )?;
            written.push(path);
        }
    }
    for &(name, _, _) in &INITIALS {
        let path = dir.join(format!("series_{name}.csv"));
        let get = |c: bool| runs.iter().find(|r| r.initial == name && r.controlled == c);
        if let (Some(w), Some(c)) = (get(false), get(true)) {
            write_table(
                &path,
                "t,yaw_deg_none,yaw_deg_heading,theta_deg_none,theta_deg_heading,psi_deg_none,psi_deg_heading,dx_none,dx_heading,dy_none,dy_heading,F_R_none,F_R_heading,T1,T2,T3",
                w.rows.iter().zip(&c.rows).map(|(a, b)| {
                    vec![
                        num(b.t),
                        num(a.yaw.to_degrees()),
                        num(b.yaw.to_degrees()),
                        num(a.theta.to_degrees()),
                        num(b.theta.to_degrees()),
                        num(a.psi.to_degrees()),
                        num(b.psi.to_degrees()),
                        num(a.dx),
                        num(b.dx),
                        num(a.dy),
                        num(b.dy),
                        num(a.hoist),
                        num(b.hoist),
                        num(b.tensions[0]),
                        num(b.tensions[1]),
                        num(b.tensions[2]),
                    ]
                }),
            )?;
            written.push(path);
        }
    }
    let fig = dir.join("fig_heading.svg");
    crate::plot::figure(&fig, |p| draw(p, &runs, setpoint))?;
    written.push(fig);

    Ok((
        JsonHeading {
            scenario: SCENARIO_PATH,
            setpoint_deg: setpoint,
            measured_from_s: FROM_S,
            duration_s: duration,
            runs: json_runs,
            reductions,
            targets,
            sensed,
        },
        written,
        compute,
    ))
}

/// The sensed column's JSON: each sensed run against the uncontrolled run from its state.
fn json_sensed(
    runs: &[HeadingRun],
    sensed: &[HeadingRun],
    setpoint: f64,
    floor: f64,
) -> JsonHeadingSensed {
    let mut out = Vec::new();
    for r in sensed {
        let j = json_run(r, setpoint);
        let none = runs
            .iter()
            .find(|w| w.initial == r.initial && !w.controlled)
            .and_then(summary);
        let red = match (summary(r), none) {
            (Some(c), Some(w)) => {
                let x = c.reduction_from(&w);
                (x.theta_amplitude, x.psi_amplitude, x.extent)
            }
            _ => (f64::NAN, f64::NAN, f64::NAN),
        };
        let none_mean = runs
            .iter()
            .find(|w| w.initial == r.initial && !w.controlled)
            .and_then(summary_about_mean);
        let red_mean = match (summary_about_mean(r), none_mean) {
            (Some(c), Some(w)) => {
                let x = c.reduction_from(&w);
                (x.theta_amplitude, x.psi_amplitude)
            }
            _ => (f64::NAN, f64::NAN),
        };
        let (filter_samples, coasting_samples) = r.coasting.unwrap_or((0, 0));
        out.push(JsonSensedRun {
            initial: r.initial,
            heading_outage: r.sensed == Some(true),
            yaw_max_error_deg: j.yaw_max_error_deg,
            theta_amplitude_deg: j.theta_amplitude_deg,
            psi_amplitude_deg: j.psi_amplitude_deg,
            theta_amplitude_about_mean_deg: j.theta_amplitude_about_mean_deg,
            psi_amplitude_about_mean_deg: j.psi_amplitude_about_mean_deg,
            trajectory_extent_m: j.trajectory_extent_m,
            theta_reduction_pct: red.0,
            psi_reduction_pct: red.1,
            theta_about_mean_reduction_pct: red_mean.0,
            psi_about_mean_reduction_pct: red_mean.1,
            trajectory_reduction_pct: red.2,
            min_tagline_tension_n: j.min_tagline_tension_n,
            max_tagline_tension_n: j.max_tagline_tension_n,
            min_hoist_tension_n: j.min_hoist_tension_n,
            filter_samples,
            coasting_samples,
            t_end_s: j.t_end_s,
        });
    }
    let worst_yaw = out
        .iter()
        .map(|r| r.yaw_max_error_deg)
        .fold(0.0, |a: f64, b| if b.is_nan() { b } else { a.max(b) });
    let worst_red = out
        .iter()
        .flat_map(|r| {
            [
                r.theta_about_mean_reduction_pct,
                r.psi_about_mean_reduction_pct,
                r.trajectory_reduction_pct,
            ]
        })
        .fold(
            f64::INFINITY,
            |a, b| if b.is_nan() || b < a { b } else { a },
        );
    let targets = JsonSensedTargets {
        yaw_tolerance_deg: SENSED_YAW_TOLERANCE_DEG,
        worst_yaw_error_deg: worst_yaw,
        yaw_held: worst_yaw <= SENSED_YAW_TOLERANCE_DEG,
        reduction_target_pct: SENSED_REDUCTION_TARGET_PCT,
        worst_reduction_pct: worst_red,
        reductions_met: worst_red >= SENSED_REDUCTION_TARGET_PCT,
        tensions_within_bounds: out.iter().all(|r| {
            r.min_tagline_tension_n >= TENSION_RANGE_N.0 - 1e-9
                && r.max_tagline_tension_n <= TENSION_RANGE_N.1 + 1e-9
        }),
        hoist_above_floor: out.iter().all(|r| r.min_hoist_tension_n >= floor),
        coasted_in_outages: out
            .iter()
            .filter(|r| r.heading_outage)
            .all(|r| r.coasting_samples > 0),
    };
    JsonHeadingSensed {
        suite: "typical crane suite + typical load IMU",
        latency_s: SENSED_LATENCY_S,
        heading_outage_s: SENSED_OUTAGE_S,
        runs: out,
        targets,
    }
}

/// Yaw, θ and the hoist tension against time, each run a line.
fn draw(path: &Path, runs: &[HeadingRun], setpoint: f64) -> crate::plot::DrawResult {
    let root = SVGBackend::new(path, (1500, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Rigid load in the irregular sea and a 10 m/s gusty wind: no control against the heading law",
        ("sans-serif", 20),
    )?;
    let panels = root.split_evenly((1, 3));
    let t1 = runs
        .iter()
        .flat_map(|r| r.rows.last().map(|x| x.t))
        .fold(1.0, f64::max);
    type Pick = fn(&Row) -> f64;
    let series: [(&str, Pick); 3] = [
        ("yaw [deg]", |r| r.yaw.to_degrees()),
        ("θ [deg]", |r| r.theta.to_degrees()),
        ("hoist tension [N]", |r| r.hoist),
    ];
    for (panel, (name, pick)) in panels.iter().zip(series) {
        let (lo, hi) = runs
            .iter()
            .flat_map(|r| r.rows.iter().map(pick))
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let pad = ((hi - lo) * 0.05).max(0.5);
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t1, (lo - pad)..(hi + pad))?;
        chart.configure_mesh().x_desc("t [s]").y_desc(name).draw()?;
        if name.starts_with("yaw") {
            chart.draw_series(LineSeries::new(
                [(0.0, setpoint), (t1, setpoint)],
                BLACK.stroke_width(1),
            ))?;
        }
        for r in runs {
            let colour = match (r.controlled, r.initial) {
                (false, "rest") => RGBColor(150, 150, 150),
                (false, _) => RGBColor(220, 120, 60),
                (true, "rest") => RGBColor(30, 90, 200),
                (true, _) => RGBColor(30, 160, 90),
            };
            let label = format!(
                "{} from {}",
                if r.controlled {
                    "heading law"
                } else {
                    "no control"
                },
                r.initial
            );
            chart
                .draw_series(LineSeries::new(
                    crate::plot::thin(&r.rows, 1500).map(|x| (x.t, pick(&x))),
                    colour.stroke_width(1),
                ))?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Prints the study's lines and its PASS/FAIL against the targets.
pub(crate) fn print(h: &JsonHeading) {
    println!(
        "\nheading study ({}; setpoint {} deg, measured over t >= {} s of {} s):",
        h.scenario, h.setpoint_deg, h.measured_from_s, h.duration_s
    );
    for r in &h.runs {
        println!(
            "  {:<11} from {:<5} yaw error max {:7.3} deg (range {:6.2}), theta {:6.3} psi {:6.3} deg (about the means {:6.3}, {:6.3}), extent {:.4} m, T [{:.1}, {:.1}] N, F_R min {:.1} N, slack episodes {}{}",
            if r.controlled { "heading law" } else { "no control" },
            r.initial,
            r.yaw_max_error_deg,
            r.yaw_range_deg,
            r.theta_amplitude_deg,
            r.psi_amplitude_deg,
            r.theta_amplitude_about_mean_deg,
            r.psi_amplitude_about_mean_deg,
            r.trajectory_extent_m,
            r.min_tagline_tension_n,
            r.max_tagline_tension_n,
            r.min_hoist_tension_n,
            r.slack_episodes.len(),
            r.slack_episodes
                .iter()
                .map(|e| format!(
                    " [{:.2} s, peak {}]",
                    e.t_start_s,
                    e.peak_tension_n.map_or("-".into(), |p| format!("{p:.0} N"))
                ))
                .collect::<String>()
        );
    }
    for r in &h.reductions {
        println!(
            "  reduction from {:<5} theta {:.1} %  psi {:.1} % (about the means: theta {:.1} %  psi {:.1} %)  trajectory {:.1} %",
            r.initial,
            r.theta_pct,
            r.psi_pct,
            r.theta_about_mean_pct,
            r.psi_about_mean_pct,
            r.trajectory_pct
        );
    }
    let t = &h.targets;
    let pass = |b: bool| if b { "PASS" } else { "FAIL" };
    println!(
        "  {} yaw within ±{} deg after {} s (worst {:.3} deg, from {})",
        pass(t.yaw_held),
        t.yaw_tolerance_deg,
        h.measured_from_s,
        t.worst_yaw_error_deg,
        t.worst_yaw_case
    );
    println!(
        "  {} swing (about the means) and trajectory reduced >= {} % (worst {:.1} %, {})",
        pass(t.reductions_met),
        t.reduction_target_pct,
        t.worst_reduction_pct,
        t.worst_reduction_case
    );
    println!(
        "  {} tensions within [5, 150] N; {} hoist >= 0.3 m g = {:.1} N; {} no slack episode under control ({}; uncontrolled: {})",
        pass(t.tensions_within_bounds),
        pass(t.hoist_above_floor),
        t.hoist_floor_n,
        pass(t.controlled_slack_episodes == 0),
        t.controlled_slack_episodes,
        t.uncontrolled_slack_episodes
    );
    let s = &h.sensed;
    println!(
        "  sensed ({}, {} ms loop latency; heading out over [{}, {}) s in the outage runs):",
        s.suite,
        s.latency_s * 1e3,
        s.heading_outage_s[0],
        s.heading_outage_s[1]
    );
    for r in &s.runs {
        println!(
            "    from {:<5}{} yaw error max {:7.3} deg, reduction theta {:.1} % psi {:.1} % (about the means {:.1} %, {:.1} %) trajectory {:.1} %, T [{:.1}, {:.1}] N, F_R min {:.1} N, coasting {} of {} samples",
            r.initial,
            if r.heading_outage { " heading out" } else { "            " },
            r.yaw_max_error_deg,
            r.theta_reduction_pct,
            r.psi_reduction_pct,
            r.theta_about_mean_reduction_pct,
            r.psi_about_mean_reduction_pct,
            r.trajectory_reduction_pct,
            r.min_tagline_tension_n,
            r.max_tagline_tension_n,
            r.min_hoist_tension_n,
            r.coasting_samples,
            r.filter_samples
        );
    }
    let st = &s.targets;
    println!(
        "  {} sensed: yaw within ±{} deg after {} s (worst {:.3} deg); {} swing (about the means) and trajectory reduced >= {} % (worst {:.1} %); {} tensions within [5, 150] N; {} hoist >= 0.3 m g; {} the filter coasted in every outage",
        pass(st.yaw_held),
        st.yaw_tolerance_deg,
        h.measured_from_s,
        st.worst_yaw_error_deg,
        pass(st.reductions_met),
        st.reduction_target_pct,
        st.worst_reduction_pct,
        pass(st.tensions_within_bounds),
        pass(st.hoist_above_floor),
        pass(st.coasted_in_outages)
    );
}
