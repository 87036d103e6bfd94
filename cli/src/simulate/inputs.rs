//! The files a scenario names, with the key that names them: what `ttas simulate` reads besides
//! the scenario itself (the RAO table of `ship.kind = "spectrum"` unless it is the embedded
//! `sample_barge`, the motion record of `ship.kind = "timeseries"`). The library reads them
//! (`ttas::spec`); they are noted as inputs here so that no output overwrites one
//! (`output_guard`). Relative paths are taken from the scenario's folder, as the library takes
//! them.

use std::path::{Path, PathBuf};

use ttas::spec::{ShipSpec, SpectrumSpec, TimeseriesSpec};

use super::scenario::Scenario;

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
        ShipSpec::Spectrum(SpectrumSpec { rao: Some(r), .. }) if r.as_str() != "sample_barge" => {
            vec![("RAO table (ship.rao)", from_base(r))]
        }
        ShipSpec::Timeseries(TimeseriesSpec { path }) => {
            vec![("motion record (ship.path)", from_base(path))]
        }
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both kinds of named file, relative and absolute; the embedded table names none.
    #[test]
    fn the_files_a_scenario_names() {
        let text = |ship: &str| {
            format!(
                "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
                 [ship]\n{ship}\n[controller]\nkind = \"none\"\n"
            )
        };
        let read = |ship: &str| -> Scenario { toml::from_str(&text(ship)).expect("scenario") };
        let base = Path::new("dir");
        let s = read("kind = \"timeseries\"\npath = \"rec.csv\"");
        assert_eq!(
            named_files(&s, base),
            vec![("motion record (ship.path)", PathBuf::from("dir/rec.csv"))]
        );
        let s = read("kind = \"spectrum\"\nrao = \"/abs/raos.csv\"");
        assert_eq!(
            named_files(&s, base),
            vec![("RAO table (ship.rao)", PathBuf::from("/abs/raos.csv"))]
        );
        assert!(named_files(&read("kind = \"spectrum\"\nrao = \"sample_barge\""), base).is_empty());
        assert!(named_files(&read("kind = \"spectrum\""), base).is_empty());
        assert!(named_files(&read("kind = \"sine\"\ncondition = 1"), base).is_empty());
    }
}
