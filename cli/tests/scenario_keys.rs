//! The scenario keys of the integrator-facing parameters: a sine with a frequency, a phase and
//! a signed amplitude per axis, per-line constant pretension, the line damper's rate reference
//! and the RAO interpolation. Each key's default is the library's default (same bytes as the
//! key left out), each key changes the run as documented, and a bad value names the key.

mod common;

use std::path::Path;
use std::process::Output;

const BASE: &str = r#"
[simulation]
duration = 2.0

[hoist]
kind = "constant"
length = 1.2

[ship]
kind = "sine"
amp_x_deg = 3.0
amp_y_deg = 6.0
omega = 1.0471975511965976

[controller]
kind = "none"
"#;

fn simulate(dir: &Path, name: &str, text: &str) -> (Output, String) {
    let scenario = dir.join(format!("{name}.toml"));
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join(format!("{name}.csv"));
    let o = common::ttas("simulate")
        .args([
            scenario.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref(),
        ])
        .output()
        .expect("run simulate");
    let csv = std::fs::read_to_string(&out).unwrap_or_default();
    (o, csv)
}

fn ok(dir: &Path, name: &str, text: &str) -> String {
    let (o, csv) = simulate(dir, name, text);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    csv
}

fn refused(dir: &Path, name: &str, text: &str, needles: &[&str]) {
    let (o, _) = simulate(dir, name, text);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` missing from {err}");
    }
}

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

#[test]
fn sine_per_axis_keys() {
    let dir = common::scratch("scenario-keys-sine");
    let paper = ok(&dir, "paper", BASE);
    // Per-axis frequencies equal to `omega` and zero phases: the paper's form, same bytes.
    let same = BASE.replace(
        "omega = 1.0471975511965976",
        "omega_x = 1.0471975511965976\nomega_y = 1.0471975511965976\nphase_x_deg = 0.0",
    );
    assert_eq!(ok(&dir, "same", &same), paper);
    // A negative amplitude is the positive one half a period later: −3° at phase 180° gives
    // the paper's run to within the rounding of sin(x + π) against sin x (1e-16 rad on the
    // angles) carried through the adaptive integrator: 1e-9 in every column.
    let shifted = BASE.replace("amp_x_deg = 3.0", "amp_x_deg = -3.0\nphase_x_deg = 180.0");
    let (a, b) = (rows(&paper), rows(&ok(&dir, "shifted", &shifted)));
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
    // Another frequency about y changes the swing.
    let other = BASE.replace(
        "omega = 1.0471975511965976",
        "omega = 1.0471975511965976\nomega_y = 0.8",
    );
    assert_ne!(ok(&dir, "other", &other), paper);
    // Both per-axis frequencies stand without `omega`.
    let both = BASE.replace(
        "omega = 1.0471975511965976",
        "omega_x = 1.0471975511965976\nomega_y = 0.8",
    );
    assert_eq!(ok(&dir, "both", &both), ok(&dir, "other2", &other));
    refused(
        &dir,
        "phase",
        &BASE.replace("amp_x_deg = 3.0", "amp_x_deg = 3.0\nphase_x_deg = 400.0"),
        &["ship.phase_x_deg", "400"],
    );
    refused(
        &dir,
        "omega_y",
        &BASE.replace("amp_x_deg = 3.0", "amp_x_deg = 3.0\nomega_y = -1.0"),
        &["ship.omega_y"],
    );
    refused(
        &dir,
        "condition",
        "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n[ship]\n\
         kind = \"sine\"\ncondition = 1\nphase_y_deg = 10.0\n[controller]\nkind = \"none\"\n",
        &["ship.phase_y_deg", "not both"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn per_line_pretension_and_damper_reference() {
    let dir = common::scratch("scenario-keys-controller");
    let law = |body: &str| BASE.replace("kind = \"none\"", body);
    // One level written as three equal tensions: the same bytes.
    let one = ok(&dir, "one", &law("kind = \"pretension\"\ntension = 25.0"));
    let three = ok(
        &dir,
        "three",
        &law("kind = \"pretension\"\ntensions = [25.0, 25.0, 25.0]"),
    );
    assert_eq!(one, three);
    // Per-line: the commanded tensions reach the lines (columns T1, T2, T3).
    let per = rows(&ok(
        &dir,
        "per",
        &law("kind = \"pretension\"\ntensions = [30.0, 20.0, 25.0]"),
    ));
    let last = per.last().unwrap();
    assert_eq!(&last[12..15], &[30.0, 20.0, 25.0]);
    refused(
        &dir,
        "both",
        &law("kind = \"pretension\"\ntension = 20.0\ntensions = [1.0, 2.0, 3.0]"),
        &["controller.tensions", "not both"],
    );
    refused(
        &dir,
        "negative",
        &law("kind = \"pretension\"\ntensions = [20.0, -1.0, 20.0]"),
        &["controller.tensions", "-1"],
    );
    // The damper's default reference is the exit point.
    let damper = "kind = \"line_damper\"\ndamping = 60.0";
    let exit = ok(&dir, "exit", &law(damper));
    let exit2 = ok(
        &dir,
        "exit2",
        &law(&format!("{damper}\nrate_reference = \"exit_point\"")),
    );
    assert_eq!(exit, exit2);
    let head = ok(
        &dir,
        "head",
        &law(&format!("{damper}\nrate_reference = \"jib_head\"")),
    );
    assert_ne!(head, exit);
    refused(
        &dir,
        "reference",
        &law(&format!("{damper}\nrate_reference = \"hook\"")),
        &["rate_reference", "hook"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rao_interpolation_key() {
    let dir = common::scratch("scenario-keys-rao");
    let sea = BASE
        .replace(
            "kind = \"sine\"\namp_x_deg = 3.0\namp_y_deg = 6.0\nomega = 1.0471975511965976",
            "kind = \"spectrum\"\ncomponents = 50",
        )
        .replace("duration = 2.0", "duration = 5.0");
    let default = ok(&dir, "default", &sea);
    let polar = ok(
        &dir,
        "polar",
        &sea.replace(
            "components = 50",
            "components = 50\nrao_interpolation = \"modulus_phase\"",
        ),
    );
    assert_eq!(default, polar);
    let complex = ok(
        &dir,
        "complex",
        &sea.replace(
            "components = 50",
            "components = 50\nrao_interpolation = \"complex\"",
        ),
    );
    assert_ne!(complex, default);
    refused(
        &dir,
        "bad",
        &sea.replace(
            "components = 50",
            "components = 50\nrao_interpolation = \"cubic\"",
        ),
        &["rao_interpolation", "cubic"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}
