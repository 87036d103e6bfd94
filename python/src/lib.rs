//! Python bindings of the ttas crate: the extension module `ttas._ttas` behind the Python
//! package `ttas` (`python/ttas/`), on the library's plant description
//! ([`ttas::spec::PlantSpec`]) and its one engine ([`ttas::simulation::Plant`]).
//!
//! What it exposes, and where:
//!
//! | Python | Rust | file |
//! |---|---|---|
//! | `simulate` (the columns of `ttas simulate`, the report, the stop event) | [`ttas::simulation::simulate`] | `run.rs` |
//! | `Plant` (`command`, `advance`, `step`, `step_law`, `snapshot`, `restore`) | [`ttas::simulation::Plant`] | `plant.rs` |
//! | the plant a spec builds into (one type: the engine's plant of a [`ttas::spec::Built`]) | `engine::EnginePlant` | `engine.rs` |
//! | `Spectrum` (every wave spectrum over numpy arrays, rad/s or Hz; the seeded sea) | [`ttas::waves`] | `sea.rs` |
//! | `statics` (the feasible tension interval and the allocation over arrays of states) | [`ttas::statics`] | `statics.rs` |
//! | `TtasError` (a `ValueError`), `SpecError`, `SimulationError` | [`ttas::spec::SpecError`], [`ttas::simulation::SimError`] | `errors.rs` |
//!
//! Every number crossing the boundary is an `f64`, the engine's own: results are the Rust
//! engine's bit for bit. Long calls release the GIL.

mod engine;
mod errors;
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
    m.add_class::<plant::PyPlant>()?;
    m.add_class::<plant::PySnapshot>()?;
    m.add_class::<sea::PySpectrum>()?;
    m.add_function(wrap_pyfunction!(sea::sea_elevation, m)?)?;
    m.add_function(wrap_pyfunction!(statics::statics_solve, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
