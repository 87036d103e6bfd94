//! `simulate`: one run of a plant description through the library's
//! [`simulate`](ttas::simulation::simulate), the samples `ttas simulate` writes (every
//! `output.every`-th controller sample and the last one) as columns, its report and its stop
//! event.
//!
//! The columns are the trajectory file's (`t,theta,psi,…,C3`, the CLI's header) with the same
//! values: the [`Sample`] fields the CLI's row is made of, in its order, as `f64`.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ttas::control::TensionLaw;
use ttas::simulation::{simulate, Sample, SimReport, StopReason};

use crate::engine::{self, Source};
use crate::errors;

/// The output columns after the time: name, unit, long name (the trajectory file's header).
pub const OUTPUTS: [(&str, &str, &str); 17] = [
    ("theta", "rad", "rope angle theta (inertial frame)"),
    ("psi", "rad", "rope angle psi (inertial frame)"),
    ("theta_dot", "rad/s", "rate of theta"),
    ("psi_dot", "rad/s", "rate of psi"),
    ("xP", "m", "payload position x (inertial)"),
    ("yP", "m", "payload position y (inertial)"),
    ("zP", "m", "payload position z (inertial)"),
    ("F_R", "N", "hoist rope tension"),
    ("L1", "m", "tagline 1 length"),
    ("L2", "m", "tagline 2 length"),
    ("L3", "m", "tagline 3 length"),
    ("T1", "N", "tagline 1 tension (actual)"),
    ("T2", "N", "tagline 2 tension (actual)"),
    ("T3", "N", "tagline 3 tension (actual)"),
    ("C1", "N", "tagline 1 tension (commanded)"),
    ("C2", "N", "tagline 2 tension (commanded)"),
    ("C3", "N", "tagline 3 tension (commanded)"),
];

/// The values of [`OUTPUTS`] of one sample, in order.
pub fn outputs(s: &Sample<f64>) -> [f64; 17] {
    let q = &s.swing;
    let p = &s.payload;
    [
        q[0],
        q[1],
        q[2],
        q[3],
        p.x,
        p.y,
        p.z,
        s.hoist_tension,
        s.lengths[0],
        s.lengths[1],
        s.lengths[2],
        s.tensions[0],
        s.tensions[1],
        s.tensions[2],
        s.commands[0],
        s.commands[1],
        s.commands[2],
    ]
}

/// `[(name, unit, long_name), …]` of the output columns (time first).
#[pyfunction]
pub fn output_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    let mut v = vec![("t", "s", "time")];
    v.extend(OUTPUTS);
    v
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

/// Runs the description (`kind`: `"path"`, `"toml"`, `"json"`; `base`: the folder of relative
/// paths) and returns `(columns, attrs)`: a dict of 1-D float64 arrays (`t` and the outputs)
/// and a dict of the run's attributes (title, ship, controller, sample period, output
/// stride, the report, the stop event). The GIL is released while the engine runs.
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
    let (report, cols, last) = py
        .detach(move || {
            let ttas::spec::Built {
                model,
                mut law,
                config,
                initial,
                ..
            } = built;
            let mut cols: Vec<Vec<f64>> = vec![Vec::new(); 18];
            let mut index: u64 = 0;
            let mut last: Option<(Sample<f64>, bool)> = None;
            let push = |cols: &mut Vec<Vec<f64>>, s: &Sample<f64>| {
                cols[0].push(s.t);
                for (c, v) in cols[1..].iter_mut().zip(outputs(s)) {
                    c.push(v);
                }
            };
            let mut observer = |s: &Sample<f64>| {
                let written = index.is_multiple_of(every);
                if written {
                    push(&mut cols, s);
                }
                last = Some((*s, written));
                index += 1;
            };
            let report = simulate(&model, &mut law, initial, &config, &mut observer);
            // The final sample (end of run or event) is always kept, as the CLI writes it.
            if let Some((s, false)) = last {
                push(&mut cols, &s);
            }
            report.map(|r| (r, cols, last.map(|(s, _)| s)))
        })
        .map_err(|e| errors::sim_error(&e))?;

    let columns = PyDict::new(py);
    for ((name, _, _), col) in output_columns().into_iter().zip(cols) {
        columns.set_item(name, PyArray1::from_vec(py, col))?;
    }
    let attrs = PyDict::new(py);
    attrs.set_item("title", spec.title.clone())?;
    attrs.set_item("ship", ship)?;
    attrs.set_item("controller", law_name)?;
    attrs.set_item("sample_period", ts)?;
    attrs.set_item("output_every", every)?;
    attrs.set_item("report", report_dict(py, &report)?)?;
    // The run's end as the CLI's event log closes it: the stop and its value (the time for a
    // finished run, the hoist tension at a slack rope, ψ at a singular state).
    let (stop, _) = stop_parts(&report.stop);
    let value = match report.stop {
        StopReason::Finished => report.t_end,
        StopReason::SlackRope { .. } => last.map_or(0.0, |s| s.hoist_tension),
        StopReason::Singular { .. } => last.map_or(0.0, |s| s.swing[1]),
    };
    let events = PyList::empty(py);
    let e = PyDict::new(py);
    e.set_item("t", report.t_end)?;
    e.set_item("event", stop)?;
    e.set_item("line", py.None())?;
    e.set_item("value", value)?;
    events.append(e)?;
    attrs.set_item("events", events)?;
    Ok((columns, attrs))
}
