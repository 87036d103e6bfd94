//! Scenario files (TOML) through the reader `ttas simulate` uses, then a short closed-loop run.
//!
//! Property: any text is either refused with an input error (what `simulate` reports with
//! exit 2) or builds a scenario whose run returns a typed error or samples that are all
//! finite; nothing panics, and the work is bounded (`--duration` is replaced by 0.1 s, as
//! `simulate --duration 0.1` would).
//!
//! Files a scenario names are read from `cli/scenarios/` (its RAO and motion-record samples);
//! inputs with a string value holding `/` or `\\` (a path elsewhere) are skipped, so the fuzzer
//! does not wander the file system.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if names_a_path(text) {
        return;
    }
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/scenarios");
    let Ok(mut built) = ttas_cli::simulate::check_scenario("fuzz.toml", text, &base, Some(0.1))
    else {
        return;
    };
    let mut finite = true;
    let result = ttas::simulation::simulate(
        &built.model,
        &mut built.law,
        built.initial,
        &built.config,
        &mut |s: &ttas::simulation::Sample<f64>| {
            finite &= s.t.is_finite()
                && s.swing.iter().all(|x| x.is_finite())
                && s.hoist_tension.is_finite()
                && s.payload.iter().all(|x| x.is_finite())
                && s.tensions.iter().chain(&s.commands).all(|x| x.is_finite());
        },
    );
    if result.is_ok() {
        assert!(finite, "a run returned Ok with a non-finite sample: {text:?}");
    }
});

/// Whether any string value of the TOML (when it parses) holds a path separator.
fn names_a_path(text: &str) -> bool {
    fn walk(v: &toml::Value) -> bool {
        match v {
            toml::Value::String(s) => s.contains('/') || s.contains('\\'),
            toml::Value::Array(a) => a.iter().any(walk),
            toml::Value::Table(t) => t.iter().any(|(k, v)| k.contains('/') || walk(v)),
            _ => false,
        }
    }
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.iter().any(|(k, v)| k.contains('/') || walk(v)))
}
