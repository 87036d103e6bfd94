//! `ttas simulate`: runs one scenario file (TOML) through the closed-loop simulation and writes the
//! trajectory.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- simulate cli/scenarios/condition1.toml --out run.csv
//! cargo run --release -p ttas-cli -- simulate --help
//! ```
//!
//! The scenario (crane, payload, hoist profile, ship motion, controller, actuator limits,
//! integrator, duration, output rate) is the library's plant description,
//! `ttas::spec::PlantSpec`, read from TOML and built by the library (`scenario.rs` only maps
//! its refusals to the file's lines); it is documented key by key in `docs/scenarios.md`; the
//! samples in `cli/scenarios/` are commented.
//!
//! Output (`--out`, default `out/simulate/<scenario name>.csv`), one row per output sample:
//!
//! ```text
//! t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3
//! s, rad, rad, rad/s,   rad/s,  m, m, m, N,  m, m, m, N, N, N, N, N, N
//! ```
//!
//! (θ, ψ: rope angles in the inertial frame; P: payload, inertial; F_R: hoist tension;
//! L_i: tagline lengths; T_i: the actual tagline tensions — the winch states, which lag the
//! commands, or the commands themselves with ideal actuators; C_i: the commanded tensions
//! for the interval starting at the row. `t` is the sample time as the controller grid defines
//! it, `k·sample_period` in decimal (`0.7`, not the float product `0.7000000000000001`); a
//! final row at a located event has the event time.) Beside it, `<out>.events.csv`
//! (`t,event,line,value`) logs saturation, winch speed limit, slack rope and singular
//! coordinates; the same events go to stderr with a summary. The columns, the events and the
//! observed run are the library's (`ttas::simulation::columns`, which the Python package's
//! `ttas.simulate` uses too); this command writes them.
//!
//! Both files are written to temporary files beside their targets and renamed only when the
//! run succeeded and both are complete; SIGINT/SIGTERM/SIGHUP remove the temporaries (exit
//! 128 + signal). `--out` follows symlinks and refuses any file the run reads (the scenario, its
//! RAO table or motion record, however named: `output_guard.rs`), non-regular files and
//! read-only files without `--force` (`files.rs`; `docs/scenarios.md`). Exit codes: 0 success (also for a run ended by a slack-rope or singular event,
//! which is logged), 2 bad input (one message naming the file, key, line and what was
//! expected; no output written), 1 a run or write failure.

mod figures;
mod files;
pub mod input_error;
mod inputs;
mod scenario;

use std::path::{Path, PathBuf};
use std::time::Instant;

use input_error::{InputError, Source};
pub use scenario::Built;
use scenario::Scenario;
use ttas::control::TensionLaw;
use ttas::simulation::columns::{
    pay_out_values, pose_values, run_observed, sample_values, EventKind, EventLog, PoseColumns,
    PAY_OUT_COLUMNS,
};
use ttas::simulation::{Sample, SimReport, StopReason};
use ttas::swing::Pose;

use crate::csv_out::{num, CsvOut};
use crate::error::CliError;

/// The exact header of the trajectory CSV (one [`csv_row`] per sample): the time and the
/// library's [`SAMPLE_COLUMNS`](ttas::simulation::columns::SAMPLE_COLUMNS).
pub const HEADER: &str = "t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3";

/// The header of a rigid payload's trajectory CSV: [`HEADER`] (xP, yP, zP the centre of mass)
/// and the attitude ([`pose_columns`], the library's
/// [`POSE_COLUMNS`](ttas::simulation::columns::POSE_COLUMNS)).
pub const RIGID_HEADER: &str =
    "t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3,\
yaw,yaw_rate,roll,pitch,qw,qx,qy,qz,wx,wy,wz";

/// At most this many events are echoed to stderr (all are in the events file).
const STDERR_EVENTS: usize = 40;

/// `ttas simulate`: the command line.
#[derive(Debug, Clone, PartialEq, clap::Args)]
#[command(
    about = "Run one TTAS scenario file and write its trajectory",
    after_help = "CSV header: t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3 \
(SI, radians; T = actual tagline tensions, C = commanded; t = k·sample_period exactly)\n\
exit codes: 0 ok, 2 bad input (nothing written), 1 run or write failure"
)]
pub struct Args {
    /// Scenario file (keys: docs/scenarios.md; samples: cli/scenarios/).
    #[arg(value_name = "SCENARIO")]
    scenario: PathBuf,
    /// Trajectory CSV [default: out/simulate/<scenario name>.csv]; the event log goes to
    /// PATH.events.csv beside it.
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// Override simulation.duration [s] (e.g. a short check run).
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = crate::args::finite)]
    duration: Option<f64>,
    /// Do not echo the events to stderr (summary only).
    #[arg(long)]
    quiet: bool,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    force: bool,
    /// Also draw the run into DIR: swing.svg, tensions.svg and, for a rigid load, attitude.svg.
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
}

/// Reads a scenario's text (named `file` in messages; relative paths from `base`) into the
/// library objects, as `simulate` does before it runs: the TOML, every key and value, and
/// the files it names. `duration` replaces `simulation.duration` (`--duration`).
///
/// # Errors
/// The [`InputError`] `simulate` reports (exit 2): file, line and key named.
pub fn check_scenario(
    file: &str,
    text: &str,
    base: &Path,
    duration: Option<f64>,
) -> Result<Built, InputError> {
    read_scenario(file, text, base, duration).map(|(_, built)| built)
}

pub(crate) fn read_scenario(
    file: &str,
    text: &str,
    base: &Path,
    duration: Option<f64>,
) -> Result<(Scenario, Built), InputError> {
    let src = Source { file, text };
    let scenario: Scenario = toml::from_str(text).map_err(|e| src.toml(&e))?;
    let built = scenario::build(&scenario, &src, base, duration)?;
    Ok((scenario, built))
}

/// The scenario file at `path`, read and built (its relative paths taken from its folder), with
/// its `duration` replaced when given, and that folder: what `simulate` and `replay` start from.
pub(crate) fn load_scenario(
    path: &Path,
    duration: Option<f64>,
) -> Result<(Scenario, Built, PathBuf), InputError> {
    let file = path.display().to_string();
    let text = input_error::read_text(path).map_err(|e| InputError {
        file: file.clone(),
        line: None,
        key: None,
        message: format!("cannot read the scenario file: {e}"),
    })?;
    let base = path
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let (scenario, built) = read_scenario(&file, &text, &base, duration)?;
    Ok((scenario, built, base))
}

/// Runs the scenario.
pub fn run(cli: Args) -> Result<(), CliError> {
    let (scenario, built, base) = load_scenario(&cli.scenario, cli.duration)?;

    let out = cli.out.clone().unwrap_or_else(|| {
        let stem = cli
            .scenario
            .file_stem()
            .map_or_else(|| "run".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("out/simulate").join(format!("{stem}.csv"))
    });
    let events_path = sibling(&out, ".events.csv");
    // No output may be a file the run read: the scenario and the files it names (all noted
    // as they were read; named here by their role), resolved as the write will resolve them
    // (folders still to be created, `..`, symbolic and hard links). Checked before anything,
    // a folder included, is created.
    crate::output_guard::note_input(&cli.scenario, "scenario");
    for (role, path) in inputs::named_files(&scenario, &base) {
        crate::output_guard::note_input(&path, role);
    }
    crate::output_guard::check(&out, "--out")?;
    crate::output_guard::check(&events_path, "--out (event log)")?;
    // Where the files really go (a symlink's target); devices, FIFOs, directories and
    // (without --force) read-only files are refused before anything runs.
    let out_file = files::resolve(&out, cli.force)?;
    let events_file = files::resolve(&events_path, cli.force)?;
    for dir in [&out_file, &events_file].map(|p| match p.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }) {
        std::fs::create_dir_all(&dir)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", dir.display())))?;
    }
    let tmp_csv = files::hidden(&out_file, "tmp");
    let tmp_events = files::hidden(&events_file, "tmp");
    files::guard_temps(&[&tmp_csv, &tmp_events])?;

    let result = run_scenario(
        &cli,
        &scenario,
        built,
        &tmp_csv,
        &tmp_events,
        &out,
        &events_path,
    );
    match result {
        // Both files are complete: move both into place (or neither).
        Ok(()) => {
            files::commit(&[(&tmp_csv, &out_file), (&tmp_events, &events_file)])?;
            if let Some(dir) = &cli.figures {
                figures::write(&out_file, dir)?;
            }
            Ok(())
        }
        Err(e) => {
            files::cleanup(&[&tmp_csv, &tmp_events]);
            Err(e)
        }
    }
}

/// `path` with `suffix` appended to its file name (`run.csv` → `run.csv.events.csv`).
fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

/// `k·ts` in decimal, exactly as the grid defines it: the shortest decimal of `ts` (what the
/// scenario wrote) times `k`, in integer arithmetic (`35 × 0.02 = 0.7`); `None` if it does not
/// fit.
fn grid_time(k: u64, ts: f64) -> Option<String> {
    let sci = format!("{ts:e}");
    let (mantissa, exp) = sci.split_once('e')?;
    let exp: i32 = exp.parse().ok()?;
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits: u128 = format!("{int}{frac}").parse().ok()?;
    let scale = exp - i32::try_from(frac.len()).ok()?;
    let value = digits.checked_mul(u128::from(k))?.to_string();
    if scale >= 0 {
        return Some(if value == "0" {
            value
        } else {
            format!("{value}{}", "0".repeat(usize::try_from(scale).ok()?))
        });
    }
    let places = usize::try_from(-scale).ok()?;
    let padded = format!("{value:0>width$}", width = places + 1);
    let (whole, fraction) = padded.split_at(padded.len() - places);
    let fraction = fraction.trim_end_matches('0');
    Some(if fraction.is_empty() {
        whole.to_string()
    } else {
        format!("{whole}.{fraction}")
    })
}

/// A time column: the grid time `k·ts` when `t` lies on the controller grid (bit for bit the
/// loop's `ts·k`), `t` itself otherwise (a located event).
fn time_text(ts: f64, t: f64) -> String {
    let k = (t / ts).round();
    #[allow(clippy::float_cmp)] // the loop computes exactly `ts·k` for a grid sample
    let on_grid = (0.0..1e15).contains(&k) && t == ts * k;
    match grid_time(k as u64, ts) {
        // Written in the CSV's notation (scientific far from 1, as `num`) when that is shorter.
        Some(g) if on_grid && (t == 0.0 || (1e-4..1e16).contains(&t.abs())) => g,
        _ => num(t),
    }
}

/// The CSV record of one sample of any payload model (`ts` the controller period): the
/// trajectory file's row, in the order of [`HEADER`].
pub fn csv_row(s: &Sample<f64>, ts: f64) -> [String; 18] {
    let v = sample_values(s);
    let mut r: [String; 18] =
        core::array::from_fn(|i| if i == 0 { String::new() } else { num(v[i - 1]) });
    r[0] = time_text(ts, s.t);
    r
}

#[allow(clippy::too_many_arguments)]
fn run_scenario(
    cli: &Args,
    scenario: &Scenario,
    built: Built,
    tmp_csv: &Path,
    tmp_events: &Path,
    out: &Path,
    events_path: &Path,
) -> Result<(), CliError> {
    // Errors name the final paths, not the temporary names.
    let named = |p: &Path| {
        let p = p.display().to_string();
        move |e: CliError| CliError::Failed(format!("cannot write {p}: {e}"))
    };
    let rigid = built.rigid.is_some();
    let mut header = String::from(if rigid { RIGID_HEADER } else { HEADER });
    if built.config.taglines().is_some() {
        // Elastic taglines add the paid-out lengths after every other column.
        for c in PAY_OUT_COLUMNS {
            header.push(',');
            header.push_str(c.name);
        }
    }
    let mut w = CsvOut::create(tmp_csv, &header).map_err(named(out))?;

    eprintln!(
        "simulate: {}{}",
        cli.scenario.display(),
        scenario
            .title
            .as_deref()
            .map(|t| format!(" — {t}"))
            .unwrap_or_default()
    );
    eprintln!(
        "  ship: {}; controller: {}; {} s at {} Hz, output every {} sample(s)",
        built.ship,
        built.law.name(),
        built.config.duration(),
        1.0 / built.config.sample_period(),
        built.output.every
    );
    let sensing = built.config.sensing();
    if sensing.suite().is_some() || built.config.loop_latency() > 0.0 {
        eprintln!(
            "  sensors: {}; loop latency {} ms",
            if sensing.suite().is_some() {
                "a sensor suite through the estimator"
            } else {
                "perfect (the true state)"
            },
            built.config.loop_latency() * 1e3
        );
    }

    let law_uses_bounds = built.law.uses_bounds();
    let mut log = EventLog::new(&built.config, law_uses_bounds);
    let mut plant = built
        .plant()
        .map_err(|e| CliError::Failed(format!("simulation failed: {}", sim_message(&e))))?;
    if let Some(r) = &built.rigid {
        eprintln!(
            "  payload: rigid body, {} kg, inertia diag [{:.4}, {:.4}, {:.4}] kg m², hoist rope {}",
            r.body.load().payload().mass(),
            r.body.load().inertia().matrix()[(0, 0)],
            r.body.load().inertia().matrix()[(1, 1)],
            r.body.load().inertia().matrix()[(2, 2)],
            match r.body.hoist_rope() {
                ttas::swing::HoistRope::Elastic(e) => format!(
                    "elastic (EA {} N, damping {} N s/m)",
                    e.axial_rigidity(),
                    e.damping()
                ),
                _ => "inextensible".to_string(),
            }
        );
    }
    let Built {
        mut law,
        config,
        output,
        ..
    } = built;
    let every = output.every;
    let mut attitude = PoseColumns::new();
    let mut index: u64 = 0;
    let mut rows: u64 = 0;
    let mut write_err: Option<CliError> = None;
    let mut last: Option<(Sample<f64>, Option<Pose<f64>>, bool)> = None;
    let started = Instant::now();
    let ts = config.sample_period();
    let mut record = |w: &mut CsvOut, s: &Sample<f64>, pose: Option<&Pose<f64>>| {
        let mut row = csv_row(s, ts).to_vec();
        if let Some(p) = pose {
            row.extend(attitude.values(p).map(num));
        }
        if let Some(pay) = pay_out_values(s) {
            row.extend(pay.map(num));
        }
        w.record(row)
    };
    let mut observer = |s: &Sample<f64>, pose: Option<Pose<f64>>| {
        log.sample(s);
        let written = index.is_multiple_of(every);
        if written && write_err.is_none() {
            match record(&mut w, s, pose.as_ref()) {
                Ok(()) => rows += 1,
                Err(e) => write_err = Some(e),
            }
        }
        last = Some((*s, pose, written));
        index += 1;
    };
    let report: SimReport<f64> = run_observed(&mut plant, &mut law, &mut observer)
        .map_err(|e| CliError::Failed(format!("simulation failed: {}", sim_message(&e))))?;
    // The final sample (end of run or event) is always written.
    if let Some((s, pose, false)) = last {
        if write_err.is_none() {
            match record(&mut w, &s, pose.as_ref()) {
                Ok(()) => rows += 1,
                Err(e) => write_err = Some(e),
            }
        }
    }
    if let Some(e) = write_err {
        return Err(named(out)(e));
    }
    w.finish().map_err(named(out))?;
    let elapsed = started.elapsed().as_secs_f64();

    log.finish(&report, last.as_ref().map(|(s, _, _)| s));

    let events = log.events().iter().map(|e| {
        [
            time_text(ts, e.t),
            e.kind.name().to_string(),
            e.line.map(|l| l.to_string()).unwrap_or_default(),
            num(e.value),
        ]
    });
    crate::csv_out::write_table(tmp_events, "t,event,line,value", events)
        .map_err(named(events_path))?;

    if !cli.quiet {
        for e in log.events().iter().take(STDERR_EVENTS) {
            let what = match e.kind {
                EventKind::SaturationStart | EventKind::SaturationEnd => {
                    format!("command {:.1} N", e.value)
                }
                EventKind::SpeedLimitStart | EventKind::SpeedLimitEnd => {
                    format!("rate {:.3} m/s", e.value)
                }
                EventKind::SlackRope => format!("hoist tension {:.3} N", e.value),
                EventKind::Singular => format!("psi {:.2} deg", e.value.to_degrees()),
                EventKind::Finished => String::new(),
            };
            let line = e.line.map(|l| format!(" line {l}")).unwrap_or_default();
            eprintln!("  event t = {:9.3} s  {}{line}  {what}", e.t, e.kind.name());
        }
        if log.events().len() > STDERR_EVENTS {
            eprintln!(
                "  … {} more events in {}",
                log.events().len() - STDERR_EVENTS,
                events_path.display()
            );
        }
    }
    let stop = match report.stop {
        StopReason::Finished => "finished".to_string(),
        StopReason::SlackRope { t } => format!("STOPPED: slack hoist rope at t = {t:.4} s"),
        StopReason::Singular { t } => {
            format!("STOPPED: singular coordinates (|cos psi|) at t = {t:.4} s")
        }
    };
    eprintln!(
        "  {stop}; t_end = {} s; {rows} rows -> {}; events -> {}",
        report.t_end,
        out.display(),
        events_path.display()
    );
    eprintln!(
        "  saturated samples {} of {index}{}; located speed-limit crossings {}; hoist tension min \
         {:.2} N; tagline tensions [{:.2}, {:.2}] N",
        report.saturated_samples,
        if law_uses_bounds {
            ""
        } else {
            " (law ignores the bounds)"
        },
        report.speed_limit_events,
        report.min_hoist_tension,
        report.min_tension,
        report.max_tension
    );
    eprintln!(
        "  integrator: {} RHS evaluations, {} accepted, {} rejected steps; {:.3} s wall",
        report.stats.n_eval, report.stats.n_accepted, report.stats.n_rejected, elapsed
    );
    Ok(())
}

/// The attitude columns of a rigid payload's row, in the order of [`RIGID_HEADER`]: the yaw
/// `yaw` \[rad\] (unwrapped by the caller), its rate \[rad/s\], roll and pitch \[rad\] (the
/// `z-y-x` Euler angles of the attitude: `R = Rz(yaw) Ry(pitch) Rx(roll)`), the unit quaternion
/// `(w, x, y, z)` (body to inertial) and the body angular velocity \[rad/s\].
pub fn pose_columns(p: &Pose<f64>, yaw: f64) -> [String; 11] {
    pose_values(p, yaw).map(num)
}

/// A number for a message: rounded to 6 significant digits, then in the messages' notation
/// ([`input_error::fmt_num`]: `5.49772e-5`, `1e-80`, never eighty digits).
fn human(x: f64) -> String {
    let rounded = if x.is_finite() {
        format!("{x:.5e}").parse().unwrap_or(x)
    } else {
        x
    };
    input_error::fmt_num(rounded)
}

/// A run failure in words, its times and sizes formatted for reading (`1e-80`, not eighty
/// digits; the model's error by its message, not its debug form).
fn sim_message(e: &ttas::simulation::SimError) -> String {
    use ttas::ode::OdeError;
    use ttas::simulation::SimError;
    match e {
        SimError::Ode(OdeError::Model { t, error }) => {
            format!("integrator: model error at t = {} s: {error}", human(*t))
        }
        SimError::Ode(OdeError::StepSizeUnderflow { t, h }) => format!(
            "integrator: step size underflow at t = {} s (h = {} s); the run is too stiff or \
             leaves the model's domain there (try looser rtol/atol or a shorter run)",
            human(*t),
            human(*h)
        ),
        SimError::Ode(OdeError::NonFinite { t }) => {
            format!(
                "integrator: non-finite state or derivative at t = {} s",
                human(*t)
            )
        }
        SimError::Ode(OdeError::StepLimit { t, steps }) => format!(
            "integrator: step limit reached at t = {} s after {steps} steps",
            human(*t)
        ),
        SimError::WorkBudget {
            t,
            evaluations,
            simulated,
            limit,
        } => format!(
            "integrator: work budget spent at t = {} s: {evaluations} evaluations on a {} s \
             interval (limit {limit}); the run is too stiff there (raise \
             simulation.work_budget, or loosen rtol/atol)",
            human(*t),
            human(*simulated)
        ),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::{grid_time, time_text, HEADER, RIGID_HEADER};
    use ttas::simulation::columns::{POSE_COLUMNS, SAMPLE_COLUMNS};

    #[test]
    fn the_headers_are_the_library_columns() {
        let names: Vec<&str> = std::iter::once(ttas::simulation::columns::TIME_COLUMN)
            .chain(SAMPLE_COLUMNS)
            .map(|c| c.name)
            .collect();
        assert_eq!(HEADER, names.join(","));
        let pose: Vec<&str> = POSE_COLUMNS.iter().map(|c| c.name).collect();
        assert_eq!(RIGID_HEADER, format!("{HEADER},{}", pose.join(",")));
    }

    #[test]
    fn grid_times_are_written_as_the_grid_defines_them() {
        // 35 × 0.02 is 0.7000000000000001 in floating point; the grid says 0.7.
        assert_eq!(0.02 * 35.0, 0.7000000000000001);
        assert_eq!(time_text(0.02, 0.02 * 35.0), "0.7");
        assert_eq!(time_text(0.02, 0.0), "0");
        assert_eq!(time_text(0.02, 0.02 * 3000.0), "60");
        assert_eq!(time_text(0.015, 0.015 * 7.0), "0.105");
        assert_eq!(time_text(0.1, 0.1 * 3.0), "0.3");
        assert_eq!(grid_time(12, 2.5), Some("30".into()));
        assert_eq!(grid_time(3, 1e-5), Some("0.00003".into()));
        // Off the grid (a located event): the time itself.
        assert_eq!(time_text(0.02, 2.737565761059598), "2.737565761059598");
        // Every grid time reads back as the nearest double to k·ts.
        for k in 0..20_000u64 {
            let text = time_text(0.02, 0.02 * k as f64);
            let back: f64 = text.parse().unwrap();
            assert!(
                (back - 0.02 * k as f64).abs() <= 1e-12 * (k as f64).max(1.0),
                "{k}: {text}"
            );
            assert!(!text.contains("000000"), "{k}: {text}");
        }
    }
}
