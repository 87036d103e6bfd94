//! `simulate`: one run of a plant description of either payload model, driven as `ttas
//! simulate` drives it ([`run_observed`] on the description's
//! [`AnyPlant`](ttas::simulation::AnyPlant)): the samples the CLI writes (every
//! `output.every`-th controller sample and the last one) as columns, its report and its event
//! log.
//!
//! The columns and the events have one home, the library's `ttas::simulation::columns`
//! (the trajectory file's `t,theta,psi,…,C3`, a rigid payload's attitude and elastic
//! taglines' paid-out lengths; the saturation,
//! speed-limit and end events): the values are the CLI's, as `f64`.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ttas::control::TensionLaw;
use ttas::simulation::columns::{
    pay_out_values, run_observed, sample_values, Column, Event, EventLog, PoseColumns,
    PAY_OUT_COLUMNS, POSE_COLUMNS, SAMPLE_COLUMNS, TIME_COLUMN,
};
use ttas::simulation::{Sample, SimReport, StopReason};

use crate::engine::{self, Source};
use crate::errors;

fn triple(c: &Column) -> (&'static str, &'static str, &'static str) {
    (c.name, c.unit, c.long_name)
}

/// `[(name, unit, long_name), …]` of the output columns of every payload model (time first):
/// the library's `ttas::simulation::columns`, the trajectory file's header.
#[pyfunction]
pub fn output_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    std::iter::once(&TIME_COLUMN)
        .chain(&SAMPLE_COLUMNS)
        .map(triple)
        .collect()
}

/// `[(name, unit, long_name), …]` of a rigid payload's attitude columns (after
/// [`output_columns`]).
#[pyfunction]
pub fn pose_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    POSE_COLUMNS.iter().map(triple).collect()
}

/// `[(name, unit, long_name), …]` of the elastic taglines' paid-out lengths (after every
/// other column, in a run with `[taglines]`).
#[pyfunction]
pub fn pay_out_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    PAY_OUT_COLUMNS.iter().map(triple).collect()
}

/// The report as a dict (the CLI's summary line's quantities and the integrator's counts).
pub fn report_dict<'py>(py: Python<'py>, r: &SimReport<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (stop, t_stop) = stop_parts(&r.stop);
    d.set_item("stop", stop)?;
    d.set_item("t_stop", t_stop)?;
    d.set_item("t_end", r.t_end)?;
    d.set_item("saturated_samples", r.saturated_samples)?;
    d.set_item("speed_limit_events", r.speed_limit_events)?;
    d.set_item("first_speed_event", r.first_speed_event)?;
    d.set_item("min_hoist_tension", r.min_hoist_tension)?;
    d.set_item("min_tension", r.min_tension)?;
    d.set_item("max_tension", r.max_tension)?;
    d.set_item("n_eval", r.stats.n_eval)?;
    d.set_item("n_accepted", r.stats.n_accepted)?;
    d.set_item("n_rejected", r.stats.n_rejected)?;
    Ok(d)
}

/// The stop reason's name and time.
pub fn stop_parts(s: &StopReason<f64>) -> (&'static str, Option<f64>) {
    match *s {
        StopReason::Finished => ("finished", None),
        StopReason::SlackRope { t } => ("slack_rope", Some(t)),
        StopReason::Singular { t } => ("singular", Some(t)),
    }
}

/// One logged event as a dict (`t`, `event`, `line` — `None` for the run's end —, `value`).
pub fn event_dict<'py>(py: Python<'py>, e: &Event<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", e.t)?;
    d.set_item("event", e.kind.name())?;
    d.set_item("line", e.line)?;
    d.set_item("value", e.value)?;
    Ok(d)
}

/// Runs the description (`kind`: `"path"`, `"toml"`, `"json"`; `base`: the folder of relative
/// paths) as `ttas simulate` runs it and returns `(columns, attrs)`: a dict of 1-D float64
/// arrays (`t`, the outputs, and a rigid payload's attitude) and a dict of the run's
/// attributes (title, ship, controller, payload model, sample period, output stride, the
/// report, the events of the CLI's event log). The GIL is released while the engine runs.
#[pyfunction]
#[pyo3(signature = (kind, text, base=None, duration=None, files=None))]
pub fn simulate_columns<'py>(
    py: Python<'py>,
    kind: &str,
    text: String,
    base: Option<PathBuf>,
    duration: Option<f64>,
    files: Option<Vec<(String, String)>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let source = Source::new(kind, text, base)?;
    let (spec, built) = engine::build(&source, duration, files)?;
    let every = built.output.every;
    let ts = built.config.sample_period();
    let law_name = built.law.name();
    let ship = built.ship.to_string();
    let rigid = built.rigid.is_some();
    let elastic = built.config.taglines().is_some();
    let (report, cols, log, model) = py
        .detach(move || {
            let mut plant = engine::plant_of(&built)?;
            let model = plant.model_name();
            let ttas::spec::Built {
                mut law, config, ..
            } = built;
            let pose_width = if rigid { POSE_COLUMNS.len() } else { 0 };
            let pay_width = if elastic { PAY_OUT_COLUMNS.len() } else { 0 };
            let width = 1 + SAMPLE_COLUMNS.len() + pose_width + pay_width;
            let mut cols: Vec<Vec<f64>> = vec![Vec::new(); width];
            let mut log = EventLog::new(&config, law.uses_bounds());
            let mut attitude = PoseColumns::new();
            let mut index: u64 = 0;
            let mut last: Option<(Sample<f64>, Option<ttas::swing::Pose<f64>>, bool)> = None;
            let mut push = |cols: &mut Vec<Vec<f64>>,
                            s: &Sample<f64>,
                            pose: Option<&ttas::swing::Pose<f64>>| {
                cols[0].push(s.t);
                let n = 1 + SAMPLE_COLUMNS.len();
                for (c, v) in cols[1..n].iter_mut().zip(sample_values(s)) {
                    c.push(v);
                }
                if let Some(p) = pose {
                    for (c, v) in cols[n..].iter_mut().zip(attitude.values(p)) {
                        c.push(v);
                    }
                }
                if let Some(pay) = pay_out_values(s) {
                    for (c, v) in cols[n + pose_width..].iter_mut().zip(pay) {
                        c.push(v);
                    }
                }
            };
            let mut observer = |s: &Sample<f64>, pose: Option<ttas::swing::Pose<f64>>| {
                log.sample(s);
                let written = index.is_multiple_of(every);
                if written {
                    push(&mut cols, s, pose.as_ref());
                }
                last = Some((*s, pose, written));
                index += 1;
            };
            let report = run_observed(&mut plant, &mut law, &mut observer)?;
            // The final sample (end of run or event) is always kept, as the CLI writes it.
            if let Some((s, pose, false)) = &last {
                push(&mut cols, s, pose.as_ref());
            }
            log.finish(&report, last.as_ref().map(|(s, _, _)| s));
            Ok::<_, ttas::simulation::SimError>((report, cols, log, model))
        })
        .map_err(|e| errors::sim_error(&e))?;

    let columns = PyDict::new(py);
    let mut names = output_columns();
    if rigid {
        names.extend(pose_columns());
    }
    if elastic {
        names.extend(pay_out_columns());
    }
    for ((name, _, _), col) in names.into_iter().zip(cols) {
        columns.set_item(name, PyArray1::from_vec(py, col))?;
    }
    let attrs = PyDict::new(py);
    attrs.set_item("title", spec.title.clone())?;
    attrs.set_item("ship", ship)?;
    attrs.set_item("controller", law_name)?;
    attrs.set_item("payload_model", model)?;
    attrs.set_item("sample_period", ts)?;
    attrs.set_item("output_every", every)?;
    attrs.set_item("report", report_dict(py, &report)?)?;
    let events = PyList::empty(py);
    for e in log.events() {
        events.append(event_dict(py, e)?)?;
    }
    attrs.set_item("events", events)?;
    Ok((columns, attrs))
}
