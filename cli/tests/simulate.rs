//! Tests of `ttas simulate`, run as a binary: every sample scenario runs and writes the exact
//! header; every class of bad input ends with exit code 2, one message naming the file, the
//! key, the line and what was expected, and no output file; the time-series ship motion
//! reproduces the sine excitation it was sampled from.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

const HEADER: &str = "t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3";

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// A fresh scratch folder per test.
fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("simulate-{name}"))
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    common::ttas("simulate")
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("run simulate")
}

fn run_scenario(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&std::ffi::OsStr> =
        vec![scenario.as_os_str(), "--out".as_ref(), out.as_os_str()];
    args.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    run(&args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A minimal valid scenario, to be broken by each test.
const BASE: &str = r#"
[simulation]
duration = 1.0

[hoist]
kind = "constant"
length = 1.2

[ship]
kind = "sine"
condition = 1

[controller]
kind = "tracking"
"#;

/// Writes `text` as `<dir>/<name>.toml`, runs it, and checks the bad-input contract: exit 2,
/// exactly one stderr line starting `error: ` and containing each of `needles`, no panic, and
/// nothing left in the output folder.
fn assert_bad_input(name: &str, text: &str, needles: &[&str]) {
    let dir = scratch(name);
    let scenario = dir.join(format!("{name}.toml"));
    std::fs::write(&scenario, text).unwrap();
    let out_dir = dir.join("out");
    let out = out_dir.join("run.csv");
    let o = run_scenario(&scenario, &out, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{name}: stderr {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: one message expected, got {err}");
    assert!(lines[0].starts_with("error: "), "{name}: {err}");
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{name}: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` missing from {err}");
    }
    let left: Vec<_> = std::fs::read_dir(&out_dir)
        .map(|r| r.filter_map(Result::ok).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "{name}: files left behind: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn base_scenario_is_valid() {
    // The bad-input tests below break this scenario; it must run as given.
    let dir = scratch("base");
    let scenario = dir.join("base.toml");
    std::fs::write(&scenario, BASE).unwrap();
    let out = dir.join("run.csv");
    let o = run_scenario(&scenario, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().next(), Some(HEADER));
    // 1 s at 50 Hz: t = 0, 0.02, …, 1.0.
    assert_eq!(text.lines().count(), 1 + 51);
    let events = std::fs::read_to_string(dir.join("run.csv.events.csv")).unwrap();
    assert_eq!(events.lines().next(), Some("t,event,line,value"));
    assert!(events.lines().last().unwrap().contains(",finished,"));
    // No temporary files remain after success.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unknown_key() {
    assert_bad_input(
        "unknown_top",
        &format!("{BASE}\n[payload]\nmass = 25.0\ncolour = \"red\"\n"),
        &[
            "unknown_top.toml:18:",
            "key `payload.colour`",
            "unknown field `colour`",
            "expected one of",
        ],
    );
    // Inside a tagged table (the variant's own keys are listed).
    assert_bad_input(
        "unknown_tagged",
        &BASE.replace("condition = 1", "condition = 1\namp = 3.0"),
        &["unknown_tagged.toml:12:", "key `ship.amp`", "`amp_x_deg`"],
    );
    assert_bad_input(
        "unknown_kind",
        &BASE.replace("kind = \"sine\"", "kind = \"sinus\""),
        &[
            "unknown_kind.toml:10:",
            "key `ship.kind`",
            "unknown variant `sinus`",
            "`timeseries`",
        ],
    );
}

#[test]
fn missing_field() {
    assert_bad_input(
        "missing_top",
        &BASE.replace("duration = 1.0", ""),
        &[
            "missing_top.toml:2:",
            "key `simulation`",
            "missing field `duration`",
        ],
    );
    assert_bad_input(
        "missing_tagged",
        &BASE.replace("length = 1.2", ""),
        &[
            "missing_tagged.toml:5:",
            "key `hoist`",
            "missing field `length`",
        ],
    );
    assert_bad_input(
        "missing_table",
        &BASE.replace("[controller]\nkind = \"tracking\"", ""),
        &["missing_table.toml", "missing field `controller`"],
    );
}

#[test]
fn wrong_type() {
    assert_bad_input(
        "type_top",
        &BASE.replace("duration = 1.0", "duration = \"1\""),
        &[
            "type_top.toml:3:12",
            "key `simulation.duration`",
            "invalid type: string",
            "expected f64",
        ],
    );
    assert_bad_input(
        "type_tagged",
        &BASE.replace("length = 1.2", "length = \"long\""),
        &[
            "type_tagged.toml:7:10",
            "key `hoist.length`",
            "expected f64",
        ],
    );
    assert_bad_input(
        "type_syntax",
        &BASE.replace("length = 1.2", "length = "),
        &["type_syntax.toml:7:", "key `hoist.length`"],
    );
}

#[test]
fn out_of_range_value() {
    assert_bad_input(
        "range_hoist",
        &BASE.replace("length = 1.2", "length = -1.2"),
        &[
            "range_hoist.toml:7:",
            "key `hoist.length`",
            "expected a number > 0, got -1.2",
        ],
    );
    // Degrees at the edges: the message speaks degrees.
    assert_bad_input(
        "range_deg",
        &format!("{BASE}\n[crane]\nluff_deg = 120\n"),
        &[
            "range_deg.toml:17:",
            "key `crane.luff_deg`",
            "expected a number in [-90, 90], got 120",
        ],
    );
    assert_bad_input(
        "range_pair",
        &format!("{BASE}\n[actuator]\nt_min = 50\nt_max = 10\n"),
        &[
            "range_pair.toml:17:",
            "key `actuator.t_min`",
            "`actuator.t_max` = 10",
        ],
    );
    assert_bad_input(
        "range_condition",
        &BASE.replace("condition = 1", "condition = 4"),
        &[
            "range_condition.toml:11:",
            "key `ship.condition`",
            "[1, 3], got 4",
        ],
    );
    assert_bad_input(
        "range_output",
        &format!("{BASE}\n[output]\nrate_hz = 30\n"),
        &[
            "range_output.toml:17:",
            "key `output.rate_hz`",
            "divided by a whole number",
        ],
    );
    // A winch lag below 1 ms is not a winch (it made a 0.2 s run take 7.9 M steps): refused
    // with the library's bound, naming `tau`.
    assert_bad_input(
        "range_tau",
        &format!("{BASE}\n[actuator]\ntau = 1e-13\n"),
        &[
            "range_tau.toml:17:",
            "key `actuator.tau`",
            "expected a number in [0.001, 1000], got 1e-13",
        ],
    );
    assert_bad_input(
        "range_rate_max",
        &format!("{BASE}\n[actuator]\nrate_max = 1e12\n"),
        &["key `actuator.rate_max`", "[0, 1e9], got 1e12"],
    );
    // Huge and tiny numbers are printed in scientific notation, not 300 digits.
    assert_bad_input(
        "range_huge",
        &BASE.replace("length = 1.2", "length = 1e300"),
        &["key `hoist.length`", "[0.001, 1000], got 1e300"],
    );
    assert_bad_input(
        "range_tiny",
        &BASE.replace("length = 1.2", "length = 1.5e-200"),
        &["key `hoist.length`", "got 1.5e-200"],
    );
    assert_bad_input(
        "range_mass_error",
        &BASE.replace(
            "kind = \"tracking\"",
            "kind = \"tracking\"\nmass_error_pct = -100",
        ),
        // The value typed is named, not the mass derived from it.
        &[
            "key `controller.mass_error_pct`",
            "expected a number > -100, got -100",
        ],
    );
}

#[test]
fn unreadable_files() {
    let dir = scratch("unreadable");
    let out = dir.join("out").join("run.csv");
    let missing = dir.join("no_such_scenario.toml");
    let o = run_scenario(&missing, &out, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no_such_scenario.toml") && err.contains("cannot read"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);

    assert_bad_input(
        "missing_series",
        &BASE.replace(
            "kind = \"sine\"\ncondition = 1",
            "kind = \"timeseries\"\npath = \"nope.csv\"",
        ),
        &["nope.csv", "key `ship.path`", "cannot read"],
    );
    assert_bad_input(
        "missing_rao",
        &BASE.replace(
            "kind = \"sine\"\ncondition = 1",
            "kind = \"spectrum\"\nrao = \"nope_rao.csv\"",
        ),
        &["nope_rao.csv", "key `ship.rao`", "cannot read"],
    );
    // Devices, directories and FIFOs are refused before reading (/dev/zero would never end).
    #[cfg(unix)]
    for (name, path) in [("dev_zero", "/dev/zero"), ("a_dir", "/")] {
        assert_bad_input(
            name,
            &BASE.replace(
                "kind = \"sine\"\ncondition = 1",
                &format!("kind = \"timeseries\"\npath = \"{path}\""),
            ),
            &["key `ship.path`", "not a regular file"],
        );
        assert_bad_input(
            &format!("{name}_rao"),
            &BASE.replace(
                "kind = \"sine\"\ncondition = 1",
                &format!("kind = \"spectrum\"\nrao = \"{path}\""),
            ),
            &["key `ship.rao`", "not a regular file"],
        );
    }
}

#[test]
fn bad_timeseries_csv() {
    let cases = [
        (
            "t,angle_x\n0,0\n1,zz\n",
            "bad.csv:3",
            "column `angle_x` is not a number",
        ),
        ("t,roll\n0,0\n1,0\n", "bad.csv:1", "header column 2"),
        ("t,angle_x\n0,0\n0,0.1\n", "bad.csv:3", "does not increase"),
        (
            "t,angle_y\n0,0\n2,3.0\n",
            "bad.csv:3",
            "outside [-pi/2, pi/2]",
        ),
        // Valid, but shorter than the run.
        (
            "t,angle_x\n0,0\n0.5,0\n",
            "bad.csv",
            "covering the run [0, 1] s",
        ),
    ];
    for (i, (csv, at, what)) in cases.iter().enumerate() {
        let dir = scratch(&format!("badcsv{i}"));
        std::fs::write(dir.join("bad.csv"), csv).unwrap();
        let scenario = dir.join("s.toml");
        let text = BASE.replace(
            "kind = \"sine\"\ncondition = 1",
            "kind = \"timeseries\"\npath = \"bad.csv\"",
        );
        std::fs::write(&scenario, text).unwrap();
        let out = dir.join("out").join("run.csv");
        let o = run_scenario(&scenario, &out, &[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains(at) && err.contains(what) && err.contains("key `ship.path`"),
            "{err}"
        );
        assert!(!out.exists() && !dir.join("out").join("run.csv.events.csv").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn bad_command_line() {
    for (args, needle) in [
        (vec!["--bogus"], "--bogus"),
        (vec!["x.toml", "--duration", "abc"], "--duration"),
        (vec![], "SCENARIO"),
    ] {
        let a: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{}", stderr(&o));
    }
    // A bad duration given on the command line is named as the option.
    let dir = scratch("cli_duration");
    let scenario = dir.join("base.toml");
    std::fs::write(&scenario, BASE).unwrap();
    let o = run_scenario(&scenario, &dir.join("run.csv"), &["--duration", "-1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--duration"), "{}", stderr(&o));
    assert!(!dir.join("run.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
    let o = run(&["--help".as_ref()]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Usage: ttas simulate"));
}

#[test]
fn every_sample_scenario_runs_short() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(scenarios_dir())
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 6, "{names:?}");
    let dir = scratch("samples");
    for scenario in &names {
        let stem = scenario.file_stem().unwrap().to_string_lossy().into_owned();
        let out = dir.join(format!("{stem}.csv"));
        let o = run_scenario(scenario, &out, &["--duration", "2", "--quiet"]);
        assert_eq!(o.status.code(), Some(0), "{stem}: {}", stderr(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        // A rigid payload's file adds its 11 attitude columns (tests/rigid.rs checks them).
        let rigid = stem.starts_with("rigid_");
        let header = lines.next().unwrap_or_default();
        assert!(header.starts_with(HEADER), "{stem}");
        assert_eq!(
            header.split(',').count(),
            if rigid { 29 } else { 18 },
            "{stem}"
        );
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert!(rows.len() >= 11, "{stem}: {} rows", rows.len());
        assert!(
            rows.iter()
                .all(|r| r.len() == if rigid { 29 } else { 18 } && r.iter().all(|x| x.is_finite())),
            "{stem}"
        );
        assert_eq!(rows[0][0], 0.0, "{stem}");
        assert!((rows.last().unwrap()[0] - 2.0).abs() < 1e-12, "{stem}");
        // The hoist rope stays taut (a slack rope stops the run with an event, not a finished
        // 2 s) and carries less than the weight (245 N) plus three full tagline pulls
        // (3 × 150 N) plus a generous dynamic share; a wrong column or unit would leave this.
        assert!(rows.iter().all(|r| r[8] > 0.0 && r[8] < 1000.0), "{stem}");
        // Tagline lengths: the exits are within ~2 m of the payload on the paper's crane.
        assert!(
            rows.iter()
                .all(|r| (9..12).all(|k| r[k] > 0.1 && r[k] < 3.0)),
            "{stem}"
        );
        assert!(
            dir.join(format!("{stem}.csv.events.csv")).exists(),
            "{stem}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn output_rate_thins_the_rows() {
    let dir = scratch("rate");
    let scenario = dir.join("rate.toml");
    std::fs::write(&scenario, format!("{BASE}\n[output]\nrate_hz = 10\n")).unwrap();
    let out = dir.join("run.csv");
    let o = run_scenario(&scenario, &out, &["--duration", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let t: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    // 2 s at 10 Hz: t = 0, 0.1, …, 2.0.
    assert_eq!(t.len(), 21);
    assert!(
        t.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 1e-9),
        "{t:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The time-series path against the closed-form sine it was sampled from: Condition 1
/// (θ1x = 3° sin ωt, θ1y = 6° sin ωt, ω = π/3) sampled every 0.01 s on [0, 3] s (ωt = π at the
/// end, where the true acceleration is 0 as the natural spline's end condition assumes).
#[test]
fn timeseries_reproduces_the_sine_it_was_sampled_from() {
    let dir = scratch("series");
    let w = std::f64::consts::PI / 3.0;
    let (ax, ay) = (3f64.to_radians(), 6f64.to_radians());
    let mut csv = String::from("t,angle_x,angle_y,angle_z,x,y,z\n");
    for i in 0..=300 {
        let t = f64::from(i) * 0.01;
        let s = (w * t).sin();
        csv.push_str(&format!("{t},{},{},0,0,0,0\n", ax * s, ay * s));
    }
    std::fs::write(dir.join("sine.csv"), csv).unwrap();
    // No control: the free swing, so the rope angles show the base excitation fully.
    let free = BASE.replace("kind = \"tracking\"", "kind = \"none\"");
    let series = dir.join("series.toml");
    std::fs::write(
        &series,
        free.replace(
            "kind = \"sine\"\ncondition = 1",
            "kind = \"timeseries\"\npath = \"sine.csv\"",
        ),
    )
    .unwrap();
    let sine = dir.join("sine.toml");
    std::fs::write(&sine, &free).unwrap();
    let read = |p: &Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    for (s, o) in [(&series, &a), (&sine, &b)] {
        let out = run_scenario(s, o, &["--duration", "3"]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    }
    let (ra, rb) = (read(&a), read(&b));
    assert_eq!(ra.len(), rb.len());
    let mut max_dtheta = 0.0_f64;
    let mut max_theta = 0.0_f64;
    for (x, y) in ra.iter().zip(&rb) {
        max_dtheta = max_dtheta.max((x[1] - y[1]).abs()).max((x[2] - y[2]).abs());
        max_theta = max_theta.max(y[1].abs()).max(y[2].abs());
    }
    // Spline error at h = 0.01 s: acceleration ~ h²/12·|y''''| ≈ 1e-6 rad/s² of a 0.11 rad/s²
    // peak, so the rope angles agree to ~1e-7 rad; 1e-5 leaves room for the integrator's
    // different step sequence, while a swapped or missing channel would differ by ~θ itself.
    eprintln!(
        "time series vs sine: max angle difference {max_dtheta:e} rad, swing {max_theta:e} rad"
    );
    assert!(max_theta > 1e-3, "the sine run should swing: {max_theta}");
    assert!(
        max_dtheta < 1e-5,
        "time series vs sine: {max_dtheta} rad (swing {max_theta})"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `[payload]` is read into the library's own `Payload` (its constructor validates; missing keys
/// take the preset): a refused value names the key and its line, an unknown key is refused.
#[test]
fn payload_table_is_the_library_type() {
    assert_bad_input(
        "payload_force",
        &format!("{BASE}\n[payload]\nmass = 30.0\nexternal_force = [0.0, 0.0, 1e13]\n"),
        &[
            "key `payload.external_force`",
            "= 1e13 is outside [-1e12, 1e12]",
        ],
    );
    assert_bad_input(
        "payload_gravity",
        &format!("{BASE}\n[payload]\ngravity = 0.0\n"),
        &["key `payload.gravity`", "must be > 0, got 0"],
    );
}

#[test]
fn integrator_fields_default_on_their_own() {
    // Only `rtol`: the kind is the documented default (dopri5), `atol` its default.
    let dir = scratch("int_rtol");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, format!("{BASE}\n[integrator]\nrtol = 1e-9\n")).unwrap();
    let o = run_scenario(&scenario, &dir.join("run.csv"), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
    // A key of the other kind is refused, naming the key and the kind.
    assert_bad_input(
        "int_rk4_rtol",
        &format!("{BASE}\n[integrator]\nkind = \"rk4\"\nrtol = 1e-9\n"),
        &["key `integrator.rtol`", "kind = \"dopri5\""],
    );
    assert_bad_input(
        "int_default_step",
        &format!("{BASE}\n[integrator]\nstep = 0.001\n"),
        &["key `integrator.step`", "kind = \"rk4\""],
    );
}

/// Every default of the scenario file is the library's preset: the same scenario with each
/// optional key written out — the values read from the library's presets here, not restated —
/// gives the same bytes as the scenario that leaves them out.
#[test]
fn scenario_defaults_are_the_library_presets() {
    use ttas::control::{AirDamping, AllocationSettings, ConstantPretension, LineDamper};
    use ttas::simulation::{Integrator, SimConfig};
    let c = SimConfig::<f64>::paper(2.0).unwrap();
    let (Integrator::Dopri5 { rtol, atol }, Integrator::Rk4 { step }) = (
        Integrator::<f64>::dopri5_default(),
        Integrator::<f64>::rk4_default(),
    ) else {
        panic!("the integrator presets changed kind");
    };
    let alloc = AllocationSettings::<f64>::paper();
    let sim = format!(
        "[simulation]\nduration = 2.0\nsample_period = {:?}\nmin_cos_psi = {:?}\n\
         actuators = \"{}\"\nlaw = \"{}\"\n",
        c.sample_period(),
        c.min_cos_psi(),
        format!("{:?}", c.actuators()).to_lowercase(),
        format!("{:?}", c.law_evaluation()).to_lowercase()
    );
    let rest =
        "[hoist]\nkind = \"constant\"\nlength = 1.2\n[ship]\nkind = \"sine\"\ncondition = 1\n";
    let actuator = format!(
        "[actuator]\nt_min = {:?}\nt_max = {:?}\ntau = {:?}\nrate_max = {:?}\nspeed_limit = {:?}\n\
         slack_threshold = {:?}\n",
        c.bounds().t_min()[0],
        c.bounds().t_max()[0],
        c.winch().tau(),
        c.winch().rate_max(),
        c.speed_limit(),
        c.slack_threshold()
    );
    let frac = format!("hoist_min_fraction = {:?}", alloc.hoist_min_fraction());
    // (kind and keys both files have, the preset keys only the long file writes out). With
    // a 140 N pretension the hoist guard binds (F_R falls to the guard within 2 s), so a
    // different guard fraction changes the output.
    let laws = [
        (
            "kind = \"pretension\"".to_string(),
            format!(
                "tension = {:?}",
                ConstantPretension::<f64>::paper().tension()
            ),
        ),
        (
            "kind = \"line_damper\"".to_string(),
            format!(
                "pretension = {:?}\ndamping = {:?}\nrate_reference = {:?}",
                LineDamper::<f64>::paper().pretension(),
                LineDamper::<f64>::paper().damping(),
                match LineDamper::<f64>::paper().reference() {
                    ttas::control::RateReference::ExitPoint => "exit_point",
                    ttas::control::RateReference::JibHead => "jib_head",
                }
            ),
        ),
        (
            "kind = \"air_damping\"".to_string(),
            format!(
                "damping = {:?}\npretension = {:?}\n{frac}\nmass_error_pct = 0.0",
                AirDamping::<f64>::paper().damping(),
                alloc.pretension(),
            ),
        ),
        (
            "kind = \"tracking\"".to_string(),
            format!("pretension = {:?}\n{frac}", alloc.pretension()),
        ),
        (
            "kind = \"air_damping\"\npretension = 140.0".to_string(),
            frac.clone(),
        ),
        (
            "kind = \"tracking\"\npretension = 140.0".to_string(),
            frac.clone(),
        ),
    ];
    for (i, (kind, keys)) in laws.iter().enumerate() {
        for (j, integ) in [
            (String::new(), format!("rtol = {rtol:?}\natol = {atol:?}")),
            ("kind = \"rk4\"".to_string(), format!("step = {step:?}")),
        ]
        .iter()
        .enumerate()
        {
            let dir = scratch(&format!("presets_{i}_{j}"));
            let short = dir.join("short.toml");
            let long = dir.join("long.toml");
            std::fs::write(
                &short,
                format!(
                    "[simulation]\nduration = 2.0\n{rest}[controller]\n{kind}\n[integrator]\n{}\n",
                    integ.0
                ),
            )
            .unwrap();
            std::fs::write(
                &long,
                format!(
                    "{sim}{rest}[controller]\n{kind}\n{keys}\n{actuator}[integrator]\n{}\n{}\n",
                    integ.0, integ.1
                ),
            )
            .unwrap();
            let (a, b) = (dir.join("short.csv"), dir.join("long.csv"));
            for (s, o) in [(&short, &a), (&long, &b)] {
                let r = run_scenario(s, o, &[]);
                assert_eq!(r.status.code(), Some(0), "{kind}: {}", stderr(&r));
            }
            assert_eq!(
                std::fs::read(&a).unwrap(),
                std::fs::read(&b).unwrap(),
                "{kind} {}: defaults differ from the library presets",
                integ.0
            );
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

#[test]
fn sensors_table_is_checked_key_by_key() {
    let with = |table: &str| format!("{BASE}\n[sensors]\n{table}\n");
    assert_bad_input(
        "sensors_unknown",
        &with("suite = \"typical\"\nbogus = 1"),
        &["bogus"],
    );
    assert_bad_input(
        "sensors_latency",
        &with("suite = \"typical\"\nlatency_s = -0.05"),
        &["sensors.latency_s"],
    );
    assert_bad_input(
        "sensors_jitter",
        &with("suite = \"typical\"\nlatency_s = 0.3\njitter_s = 0.05"),
        &["sensors.jitter_s"],
    );
    assert_bad_input(
        "sensors_latency_long",
        &with("latency_s = 1.0"),
        &["sensors.latency_s", "[0, 0.32]"],
    );
    assert_bad_input(
        "sensors_perfect_seed",
        &with("seed = 3"),
        &["sensors.seed", "typical"],
    );
    assert_bad_input(
        "sensors_mass_prior",
        &with("suite = \"typical\"\nmass_prior_error_pct = -100"),
        &["sensors.mass_prior_error_pct"],
    );
    assert_bad_input("sensors_suite", &with("suite = \"great\""), &["suite"]);
}

#[test]
fn sensors_change_the_run_and_perfect_is_the_default() {
    let dir = scratch("sensors_runs");
    let mut texts = Vec::new();
    for (name, table) in [
        ("default", ""),
        (
            "perfect",
            "[sensors]\nsuite = \"perfect\"\nlatency_s = 0.0\n",
        ),
        (
            "typical",
            "[sensors]\nsuite = \"typical\"\nseed = 4\nlatency_s = 0.06\n",
        ),
    ] {
        let scenario = dir.join(format!("{name}.toml"));
        std::fs::write(&scenario, format!("{BASE}\n{table}")).unwrap();
        let out = dir.join(format!("{name}.csv"));
        let o = run_scenario(&scenario, &out, &["--quiet"]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        texts.push(std::fs::read_to_string(&out).unwrap());
    }
    assert_eq!(
        texts[0], texts[1],
        "explicit perfect sensing is the default, byte for byte"
    );
    assert_ne!(texts[0], texts[2], "typical sensors change the run");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The rows of a written trajectory: the time column as text, the rest as numbers.
fn rows_of(path: &Path) -> Vec<(String, Vec<f64>)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let (t, rest) = l.split_once(',').unwrap();
            (
                t.to_string(),
                rest.split(',').map(|x| x.parse().unwrap()).collect(),
            )
        })
        .collect()
}

#[test]
fn time_column_is_the_grid_and_commands_are_written() {
    // Default actuators (winches): T (actual) lags C (commanded) after the first sample; the
    // winches start at the first command, so at t = 0 they are equal.
    let dir = scratch("grid");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, BASE).unwrap();
    let out = dir.join("run.csv");
    let o = run_scenario(&scenario, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = rows_of(&out);
    assert_eq!(rows.len(), 51);
    for (k, (t, _)) in rows.iter().enumerate() {
        // k × 0.02 written as the grid defines it: 0.7, never 0.7000000000000001.
        let expect = format!("{}", k as f64 / 50.0);
        assert_eq!(t, &expect, "row {k}");
    }
    assert_eq!(rows[35].0, "0.7");
    // Columns after t: T1..T3 at 11..14, C1..C3 at 14..17.
    assert_eq!(rows[0].1[11..14], rows[0].1[14..17]);
    assert!(
        rows.iter()
            .skip(1)
            .any(|(_, r)| (0..3).any(|i| (r[11 + i] - r[14 + i]).abs() > 1e-6)),
        "the winch lag separates actual from commanded tensions"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ideal_actuators_and_continuous_law_keys() {
    let dir = scratch("ideal");
    let scenario = dir.join("s.toml");
    let text = BASE
        .replace(
            "duration = 1.0",
            "duration = 1.0\nactuators = \"ideal\"\nlaw = \"continuous\"",
        )
        .replace(
            "kind = \"tracking\"",
            "kind = \"line_damper\"\npretension = 30.0\ndamping = 200.0",
        );
    std::fs::write(&scenario, &text).unwrap();
    let out = dir.join("run.csv");
    let o = run_scenario(&scenario, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = rows_of(&out);
    assert_eq!(rows.len(), 51);
    // Ideal actuators: the actual tensions are the commands; the continuous damper follows the
    // line rates, so they change between samples.
    assert!(rows.iter().all(|(_, r)| r[11..14] == r[14..17]));
    assert!(rows.windows(2).any(|w| w[0].1[11] != w[1].1[11]));
    // The same scenario sampled: a different run (the law held for 20 ms, winches).
    let sampled = dir.join("sampled.toml");
    std::fs::write(
        &sampled,
        text.replace("actuators = \"ideal\"\nlaw = \"continuous\"", ""),
    )
    .unwrap();
    let out2 = dir.join("sampled.csv");
    let o = run_scenario(&sampled, &out2, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let theta = |rows: &[(String, Vec<f64>)]| rows.last().unwrap().1[0];
    assert!((theta(&rows) - theta(&rows_of(&out2))).abs() > 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
    // A law with memory cannot be evaluated continuously; winch keys need winches; a wrong
    // word is named.
    assert_bad_input(
        "cont_tracking",
        &BASE.replace("duration = 1.0", "duration = 1.0\nlaw = \"continuous\""),
        &["key `simulation.law`", "tracking", "line_damper"],
    );
    assert_bad_input(
        "ideal_tau",
        &format!(
            "{}\n[actuator]\ntau = 0.05\n",
            BASE.replace("duration = 1.0", "duration = 1.0\nactuators = \"ideal\"")
        ),
        &["key `actuator.tau`", "ideal"],
    );
    assert_bad_input(
        "ideal_typo",
        &BASE.replace("duration = 1.0", "duration = 1.0\nactuators = \"idel\""),
        &["idel", "ideal"],
    );
}
