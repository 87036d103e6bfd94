//! The files a scenario names, with the key that names them: what `ttas simulate` reads besides
//! the scenario itself (the RAO table of `ship.kind = "spectrum"` unless it is the embedded
//! `sample_barge`, the motion record of `ship.kind = "timeseries"`). Used to name them in the
//! refusal of an output that would overwrite one (`output_guard`); relative paths are taken
//! from the scenario's folder, as the reader (`scenario.rs`) takes them.

use std::path::{Path, PathBuf};

use super::scenario::Scenario;
use ttas::spec::{ShipSpec, SpectrumSpec, TimeseriesSpec};

/// `(role, path)` of every file `scenario` (in folder `base`) names.
pub fn named_files(scenario: &Scenario, base: &Path) -> Vec<(&'static str, PathBuf)> {
    let from_base = |p: &str| {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            base.join(p)
        }
    };
    match &scenario.ship {
        ShipSpec::Spectrum(SpectrumSpec { rao: Some(r), .. }) if r != "sample_barge" => {
            vec![("RAO table (ship.rao)", from_base(r))]
        }
        ShipSpec::Timeseries(TimeseriesSpec { path }) => {
            vec![("motion record (ship.path)", from_base(path))]
        }
        _ => Vec::new(),
    }
}
