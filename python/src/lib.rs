//! Python bindings of the ttas crate: the extension module `ttas._ttas` behind the Python
//! package `ttas` (`python/ttas/`), on the library's plant description
//! ([`ttas::spec::PlantSpec`]) and its one engine ([`ttas::simulation::AnyPlant`]).
//!
//! What it exposes, and where:
//!
//! | Python | Rust | file |
//! |---|---|---|
//! | `simulate` (the columns of `ttas simulate` of either payload model, the report, the event log) | [`ttas::simulation::columns`] | `run.rs` |
//! | `operability` (the runs of the operability sweep, their verdicts, the limiting sea states) | [`ttas::operability`] | `operability.rs` |
//! | `Plant` (`command`, `advance`, `step`, `step_law`, `snapshot`, `restore`) | [`ttas::simulation::AnyPlant`] | `plant.rs` |
//! | the plant a spec builds into (one type for both payload models: [`ttas::simulation::AnyPlant`] of a [`ttas::spec::Built`]) | `engine::EnginePlant` | `engine.rs` |
//! | `Spectrum` (every wave spectrum over numpy arrays, rad/s or Hz; the seeded sea) | [`ttas::waves`] | `sea.rs` |
//! | `statics` (the feasible tension interval and the allocation over arrays of states) | [`ttas::statics`] | `statics.rs` |
//! | `TtasError` (a `ValueError`), `SpecError`, `SimulationError` | [`ttas::spec::SpecError`], [`ttas::simulation::SimError`] | `errors.rs` |
//!
//! Every number crossing the boundary is an `f64`, the engine's own: results are the Rust
//! engine's bit for bit. Long calls release the GIL.

mod engine;
mod errors;
mod operability;
mod plant;
mod run;
mod sea;
mod statics;

use pyo3::prelude::*;

/// The extension module (`ttas._ttas`); the Python package `ttas` re-exports it.
#[pymodule]
fn _ttas(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(run::simulate_columns, m)?)?;
    m.add_function(wrap_pyfunction!(run::output_columns, m)?)?;
    m.add_function(wrap_pyfunction!(run::pose_columns, m)?)?;
    m.add_function(wrap_pyfunction!(run::pay_out_columns, m)?)?;
    m.add_class::<operability::PySweep>()?;
    m.add_class::<plant::PyPlant>()?;
    m.add_class::<plant::PySnapshot>()?;
    m.add_class::<sea::PySpectrum>()?;
    m.add_function(wrap_pyfunction!(sea::sea_elevation, m)?)?;
    m.add_function(wrap_pyfunction!(statics::statics_solve, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
