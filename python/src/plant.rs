//! `Plant`: the engine stepped one controller sample at a time by a controller written in
//! Python — [`Plant::command`](ttas::simulation::Plant::command) (the tensions for this
//! sample) and [`Plant::advance`](ttas::simulation::Plant::advance) (integrate to the next
//! one), or both at once (`step`), with the run state saved and restored
//! ([`Plant::save_state`](ttas::simulation::Plant::save_state)).
//!
//! The samples are the engine's, bit for bit: a run commanded with the tensions
//! `simulate` logged (its `C1..C3`) gives `simulate`'s samples.

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString};
use ttas::control::{AnyLaw, Measurement, TensionLaw};
use ttas::simulation::columns::{pay_out_values, sample_values, PoseColumns, POSE_COLUMNS};
use ttas::simulation::{Advance, Sample};
use ttas::spec::Built;
use ttas::swing::Pose;

use crate::engine::{self, EnginePlant, EngineState, Source};
use crate::errors;
use crate::run::{output_columns, pay_out_columns, pose_columns, report_dict, stop_parts};

/// The closed-loop plant of a plant description (see the Python docstrings).
#[pyclass(module = "ttas._ttas", name = "Plant")]
pub struct PyPlant {
    /// The engine's plant: `Send`, not `Sync` (its ship-motion memo is a cell), so behind a
    /// lock that is never contended (a method holds it only for its own call).
    plant: Mutex<EnginePlant>,
    /// The description's own law (for `step_law`), with its memory.
    law: AnyLaw<f64>,
    /// The law as built (a reset puts it back).
    law0: AnyLaw<f64>,
    built: Built,
    /// A rigid payload's attitude columns, the yaw unwrapped from one returned sample to the
    /// next (as `simulate`'s rows).
    attitude: PoseColumns<f64>,
}

/// A saved run state of a [`PyPlant`] (the plant's and its law's).
#[pyclass(module = "ttas._ttas", name = "PlantSnapshot", frozen)]
pub struct PySnapshot {
    state: EngineState,
    law: AnyLaw<f64>,
    attitude: PoseColumns<f64>,
}

#[pymethods]
impl PySnapshot {
    /// The plant's time when the snapshot was taken [s].
    #[getter]
    fn t(&self) -> f64 {
        self.state.time()
    }
}

/// The sample dict's keys (`t`, the outputs, a rigid payload's attitude and elastic taglines'
/// paid-out lengths), made once: a
/// step builds its dict from them without creating a string per key.
static SAMPLE_KEYS: PyOnceLock<Vec<Py<PyString>>> = PyOnceLock::new();

/// The sample as a dict: `t`, the outputs, for a rigid payload (`pose`) its attitude columns
/// (`attitude` unwraps the yaw) and for elastic taglines their paid-out lengths.
fn sample_dict<'py>(
    py: Python<'py>,
    s: &Sample<f64>,
    pose: Option<Pose<f64>>,
    attitude: &mut PoseColumns<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let keys = SAMPLE_KEYS.get_or_init(py, || {
        output_columns()
            .into_iter()
            .chain(pose_columns())
            .chain(pay_out_columns())
            .map(|(name, _, _)| PyString::intern(py, name).unbind())
            .collect()
    });
    let d = PyDict::new(py);
    d.set_item(keys[0].bind(py), s.t)?;
    let values = sample_values(s);
    for (k, v) in keys[1..].iter().zip(values) {
        d.set_item(k.bind(py), v)?;
    }
    let pose_at = 1 + values.len();
    if let Some(p) = pose {
        for (k, v) in keys[pose_at..].iter().zip(attitude.values(&p)) {
            d.set_item(k.bind(py), v)?;
        }
    }
    if let Some(pay) = pay_out_values(s) {
        for (k, v) in keys[pose_at + POSE_COLUMNS.len()..].iter().zip(pay) {
            d.set_item(k.bind(py), v)?;
        }
    }
    Ok(d)
}

fn measurement_dict<'py>(py: Python<'py>, m: &Measurement<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", m.t)?;
    d.set_item("swing", [m.swing[0], m.swing[1], m.swing[2], m.swing[3]])?;
    d.set_item("hoist", m.hoist)?;
    d.set_item("lengths", m.lines.map(|l| l.length))?;
    d.set_item("rates", m.lines.map(|l| l.rate))?;
    d.set_item("tensions", m.tensions)?;
    d.set_item(
        "ship_angle",
        [m.ship.angle.x, m.ship.angle.y, m.ship.angle.z],
    )?;
    d.set_item(
        "ship_angle_rate",
        [
            m.ship.angle_rate.x,
            m.ship.angle_rate.y,
            m.ship.angle_rate.z,
        ],
    )?;
    let p = &m.ship.translation;
    d.set_item("ship_position", [p.position.x, p.position.y, p.position.z])?;
    Ok(d)
}

fn advance_result(a: Advance<f64>) -> Option<(&'static str, Option<f64>)> {
    a.stop().map(|s| stop_parts(&s))
}

/// The plant behind its lock (a poisoned lock — a panic while it was held, which the engine
/// does not do — still holds a plant in a consistent sample state); a free function so that a
/// method can hold it while it updates its other fields.
fn lock(plant: &Mutex<EnginePlant>) -> MutexGuard<'_, EnginePlant> {
    plant
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl PyPlant {
    /// The plant (a poisoned lock — a panic while it was held, which the engine does not
    /// do — still holds a plant in a consistent sample state).
    fn p(&self) -> MutexGuard<'_, EnginePlant> {
        self.plant
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

#[pymethods]
impl PyPlant {
    /// The plant of a description (`kind`, `text`, `base`, `duration` as `simulate_columns`).
    #[new]
    #[pyo3(signature = (kind, text, base=None, duration=None, files=None))]
    fn new(
        kind: &str,
        text: String,
        base: Option<PathBuf>,
        duration: Option<f64>,
        files: Option<Vec<(String, String)>>,
    ) -> PyResult<Self> {
        let source = Source::new(kind, text, base)?;
        let (_, built) = engine::build(&source, duration, files)?;
        let plant = engine::plant_of(&built).map_err(|e| errors::sim_error(&e))?;
        Ok(Self {
            plant: Mutex::new(plant),
            law: built.law,
            law0: built.law,
            built,
            attitude: PoseColumns::new(),
        })
    }

    /// The tensions for this sample [N] (non-finite or negative entries act as 0); returns the
    /// sample at the current time with them acting.
    fn command<'py>(
        &mut self,
        py: Python<'py>,
        tensions: [f64; 3],
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut p = lock(&self.plant);
        let s = p.command(tensions);
        sample_dict(py, &s, p.pose(), &mut self.attitude)
    }

    /// Integrates to the next sample; `None`, or `(stop, t)` when an ending event stopped it.
    fn advance(&mut self) -> PyResult<Option<(&'static str, Option<f64>)>> {
        self.p()
            .advance()
            .map(advance_result)
            .map_err(|e| errors::sim_error(&e))
    }

    /// `command(tensions)` then `advance()`: returns the sample reached.
    fn step<'py>(&mut self, py: Python<'py>, tensions: [f64; 3]) -> PyResult<Bound<'py, PyDict>> {
        let mut p = lock(&self.plant);
        p.step(tensions).map_err(|e| errors::sim_error(&e))?;
        sample_dict(py, p.sample(), p.pose(), &mut self.attitude)
    }

    /// One interval under the description's own law; returns the sample reached.
    fn step_law<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut law = self.law;
        let mut p = lock(&self.plant);
        p.step_law(&mut law).map_err(|e| errors::sim_error(&e))?;
        self.law = law;
        sample_dict(py, p.sample(), p.pose(), &mut self.attitude)
    }

    /// The sample at the current instant.
    fn sample<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = lock(&self.plant);
        sample_dict(py, p.sample(), p.pose(), &mut self.attitude)
    }

    /// What the law sees now (sensors through the estimator when the description has a
    /// suite; `None` until its first estimate).
    fn measure<'py>(&mut self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.p()
            .measure()
            .map(|m| measurement_dict(py, &m))
            .transpose()
    }

    /// The description's law's command for the current measurement (without stepping); `None`
    /// until the first measurement.
    fn law_command(&mut self) -> Option<[f64; 3]> {
        let m = self.p().measure()?;
        let mut law = self.law;
        Some(law.command(&m))
    }

    /// Back to the initial state (the law's memory too).
    fn reset(&mut self) -> PyResult<()> {
        self.p().reset(None).map_err(|e| errors::sim_error(&e))?;
        self.law = self.law0;
        self.attitude = PoseColumns::new();
        Ok(())
    }

    /// The run state now (the plant's and its law's memory).
    fn snapshot(&self) -> PySnapshot {
        PySnapshot {
            state: self.p().save_state(),
            law: self.law,
            attitude: self.attitude,
        }
    }

    /// Back to a snapshot of this plant (or of one of the same description).
    fn restore(&mut self, snapshot: &PySnapshot) -> PyResult<()> {
        self.p()
            .restore_state(&snapshot.state)
            .map_err(|e| errors::sim_error(&e))?;
        self.law = snapshot.law;
        self.attitude = snapshot.attitude;
        Ok(())
    }

    /// The time [s].
    #[getter]
    fn t(&self) -> f64 {
        self.p().time()
    }

    /// Controller samples advanced.
    #[getter]
    fn steps(&self) -> u64 {
        self.p().steps()
    }

    /// The controller period [s].
    #[getter]
    fn sample_period(&self) -> f64 {
        self.built.config.sample_period()
    }

    /// The description's duration [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.built.config.duration()
    }

    /// The tension range `(t_min, t_max)` of the three taglines [N].
    #[getter]
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        let b = self.built.config.bounds();
        (b.t_min(), b.t_max())
    }

    /// `(stop, t)` once an ending event stopped the plant, else `None`.
    #[getter]
    fn stopped(&self) -> Option<(&'static str, Option<f64>)> {
        self.p().stopped().map(|s| stop_parts(&s))
    }

    /// The payload model (`"point mass"`, `"rigid body"`).
    #[getter]
    fn model(&self) -> &'static str {
        self.p().model_name()
    }

    /// The integrated state now (the payload's, then the three winch tensions): `[θ, ψ, θ̇,
    /// ψ̇, T1, T2, T3]` for the point mass, `[r, v, q, ω, T1, T2, T3]` for the rigid body.
    fn state(&self) -> Vec<f64> {
        self.p().state().to_vec()
    }

    /// The report of the run so far.
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        report_dict(py, &self.p().report())
    }
}
