//! The scenario file (TOML): the library's plant specification ([`ttas::spec::PlantSpec`],
//! every key documented in `docs/scenarios.md`), read and built by the library; this module
//! only turns the library's refusals into messages naming the file and the line.

use std::path::Path;

use ttas::spec::{
    AirDampingSpec, ConstantHoist, LineDamperSpec, LinearHoist, NoKeys, PlantSpec, PretensionSpec,
    Problem, SineSpec, SmoothHoist, SpecError, SpectrumSpec, TimeseriesSpec, TrackingSpec,
};

use super::input_error::{file_error, fmt_num, InputError, Source};

pub use ttas::spec::Built;

/// The whole scenario file.
pub type Scenario = PlantSpec;

/// Re-reads one tagged table (`[hoist]`, `[ship]`, `[controller]`) of
/// kind `kind` as its variant's own struct, for a precise error (the tagged enum buffers its
/// content, which loses the field name and position of a wrong type). `snippet` is the table's
/// body with its `kind` line blanked; returns the variant's error, if any.
pub fn refine(section: &str, kind: &str, snippet: &str) -> Option<toml::de::Error> {
    fn check<T: serde::de::DeserializeOwned>(s: &str) -> Option<toml::de::Error> {
        toml::from_str::<T>(s).err()
    }
    match (section, kind) {
        ("hoist", "constant") => check::<ConstantHoist>(snippet),
        ("hoist", "linear") => check::<LinearHoist>(snippet),
        ("hoist", "smooth") => check::<SmoothHoist>(snippet),
        ("ship", "still") | ("controller", "none") => check::<NoKeys>(snippet),
        ("ship", "sine") => check::<SineSpec>(snippet),
        ("ship", "spectrum") => check::<SpectrumSpec>(snippet),
        ("ship", "timeseries") => check::<TimeseriesSpec>(snippet),
        ("controller", "pretension") => check::<PretensionSpec>(snippet),
        ("controller", "line_damper") => check::<LineDamperSpec>(snippet),
        ("controller", "air_damping") => check::<AirDampingSpec>(snippet),
        ("controller", "tracking") => check::<TrackingSpec>(snippet),
        _ => None,
    }
}

/// Builds the scenario; `duration_override` replaces `simulation.duration` (`--duration`,
/// named as the key of the duration's messages, with `command line` as the file). Relative
/// paths are taken from the scenario file's folder `base`.
pub fn build(
    s: &Scenario,
    src: &Source<'_>,
    base: &Path,
    duration_override: Option<f64>,
) -> Result<Built, InputError> {
    let command_line = |message: String| InputError {
        file: "command line".into(),
        line: None,
        key: Some("--duration".into()),
        message,
    };
    let mut spec = s.clone();
    if let Some(d) = duration_override {
        spec.simulation.duration = d;
        spec.simulation
            .checked_duration()
            .map_err(|e| command_line(e.problem().to_string()))?;
        // A run shorter than one controller period (from the file's point of view: the
        // override cannot be a whole number of them).
        let ts = spec.sample_period().map_err(|e| input_error(src, &e))?;
        if ts.is_finite() && ts > 0.0 && ts > d {
            return Err(command_line(format!(
                "{} s is shorter than one controller period (simulation.sample_period = {} s)",
                fmt_num(d),
                fmt_num(ts)
            )));
        }
    }
    spec.build(base).map_err(|e| match e.problem() {
        Problem::Duration { .. } | Problem::NotWholePeriods { .. }
            if duration_override.is_some() =>
        {
            command_line(e.problem().to_string())
        }
        _ => input_error(src, &e),
    })
}

/// The library's refusal as a message naming the file (the scenario, or the file it names),
/// the line and the key.
fn input_error(src: &Source<'_>, e: &SpecError) -> InputError {
    let key = e.key().to_string();
    let message = e.problem().to_string();
    match e.file() {
        Some(path) => file_error(path, e.line(), Some(&key), message),
        None => src.at(&key, message),
    }
}
