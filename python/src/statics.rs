//! The statics over arrays of states: for each state (jib head, payload, the three tagline
//! exits, inertial), the feasible hoist-tension interval ([`StaticsProblem::feasibility`],
//! Eq. 31–40 of the paper) and the tension allocation ([`allocate`]) — what the C ABI's
//! `ttas_statics_solve` computes for one state, here for `n` at once with the GIL released.

use nalgebra::Vector3;
use numpy::ndarray::{ArrayView2, ArrayView3};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use ttas::payload::Payload;
use ttas::statics::{allocate, LineGeometry, Preference, StaticsProblem, TensionBounds};

use crate::errors;

/// One state's results.
#[derive(Default, Clone, Copy)]
struct Row {
    feasible: bool,
    lo: f64,
    hi: f64,
    tensions: [f64; 3],
    hoist: f64,
    lambda: f64,
    saturated: bool,
    margin: f64,
}

fn v3(a: &ArrayView2<'_, f64>, i: usize) -> Vector3<f64> {
    Vector3::new(a[[i, 0]], a[[i, 1]], a[[i, 2]])
}

#[allow(clippy::too_many_arguments)]
fn solve_all(
    jib: &ArrayView2<'_, f64>,
    payload: &ArrayView2<'_, f64>,
    exits: &ArrayView3<'_, f64>,
    f_des: &ArrayView2<'_, f64>,
    load: Payload<f64>,
    bounds: TensionBounds<f64>,
    pref: Preference<f64>,
) -> Result<Vec<Row>, (usize, String)> {
    let n = jib.shape()[0];
    let mut rows = Vec::with_capacity(n);
    for i in 0..n {
        let q = |l: usize| Vector3::new(exits[[i, l, 0]], exits[[i, l, 1]], exits[[i, l, 2]]);
        let geometry =
            LineGeometry::from_points(&v3(jib, i), &v3(payload, i), &[q(0), q(1), q(2)], 1e6)
                .map_err(|e| (i, e.to_string()))?;
        let problem = StaticsProblem::new(geometry, load, bounds);
        let interval = problem.feasibility().interval();
        let a = allocate(&problem, &v3(f_des, i), pref).map_err(|e| (i, e.to_string()))?;
        rows.push(Row {
            feasible: interval.is_some(),
            lo: interval.map_or(f64::NAN, |iv| iv.lo),
            hi: interval.map_or(f64::NAN, |iv| iv.hi),
            tensions: [a.tensions.x, a.tensions.y, a.tensions.z],
            hoist: a.hoist,
            lambda: a.lambda,
            saturated: a.saturated,
            margin: a.margin,
        });
    }
    Ok(rows)
}

/// The statics of `n` states: `jib_head`, `payload`, `f_des` `(n, 3)`, `exits` `(n, 3, 3)`
/// (row `l`: tagline `l + 1`'s exit) [m, N]; one load and one set of bounds. Returns a dict of
/// arrays: `feasible` (bool), `hoist_lo`, `hoist_hi` (NaN where infeasible), `tensions`
/// `(n, 3)`, `hoist`, `lambda`, `saturated` (bool), `margin`.
#[pyfunction]
#[pyo3(signature = (jib_head, payload, exits, f_des, mass, gravity, t_min, t_max, hoist_min, mean_tension=None))]
#[allow(clippy::too_many_arguments)]
pub fn statics_solve<'py>(
    py: Python<'py>,
    jib_head: PyReadonlyArray2<'py, f64>,
    payload: PyReadonlyArray2<'py, f64>,
    exits: PyReadonlyArray3<'py, f64>,
    f_des: PyReadonlyArray2<'py, f64>,
    mass: f64,
    gravity: f64,
    t_min: f64,
    t_max: f64,
    hoist_min: f64,
    mean_tension: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = jib_head.shape()[0];
    for (name, shape, want) in [
        ("jib_head", jib_head.shape().to_vec(), vec![n, 3]),
        ("payload", payload.shape().to_vec(), vec![n, 3]),
        ("exits", exits.shape().to_vec(), vec![n, 3, 3]),
        ("f_des", f_des.shape().to_vec(), vec![n, 3]),
    ] {
        if shape != want {
            return Err(errors::value_error(format!(
                "`{name}` has shape {shape:?}, expected {want:?}"
            )));
        }
    }
    let load = Payload::new(mass, gravity).map_err(|e| errors::value_error(e.to_string()))?;
    let bounds = TensionBounds::uniform(t_min, t_max, hoist_min)
        .map_err(|e| errors::value_error(e.to_string()))?;
    let pref = match mean_tension {
        None => Preference::MaxMargin,
        Some(m) if m.is_finite() => Preference::MeanTension(m),
        Some(m) => {
            return Err(errors::value_error(format!(
                "parameter `mean_tension` must be finite, got {m}"
            )))
        }
    };
    let (jib, pay, ex, fd) = (
        jib_head.as_array(),
        payload.as_array(),
        exits.as_array(),
        f_des.as_array(),
    );
    let rows = py
        .detach(|| solve_all(&jib, &pay, &ex, &fd, load, bounds, pref))
        .map_err(|(i, e)| errors::value_error(format!("state [{i}]: {e}")))?;
    let d = PyDict::new(py);
    let col = |f: fn(&Row) -> f64| PyArray1::from_vec(py, rows.iter().map(f).collect());
    d.set_item(
        "feasible",
        rows.iter().map(|r| r.feasible).collect::<Vec<bool>>(),
    )?;
    d.set_item("hoist_lo", col(|r| r.lo))?;
    d.set_item("hoist_hi", col(|r| r.hi))?;
    let t: Vec<Vec<f64>> = rows.iter().map(|r| r.tensions.to_vec()).collect();
    d.set_item("tensions", PyArray2::from_vec2(py, &t)?)?;
    d.set_item("hoist", col(|r| r.hoist))?;
    d.set_item("lambda", col(|r| r.lambda))?;
    d.set_item(
        "saturated",
        rows.iter().map(|r| r.saturated).collect::<Vec<bool>>(),
    )?;
    d.set_item("margin", col(|r| r.margin))?;
    Ok(d)
}
