//! Runs `ttas reproduce-paper` on its `--quick` study (Condition 1, l = 1.2 m, both initial
//! states, and a short irregular sea: 2 regular and 2 irregular entries instead of the full
//! run's 18 and 2) and checks the JSON's exact shape, that the JSON agrees with `summary.csv`,
//! that the CSVs and SVG figures exist, that the result does not depend on the thread count, and
//! that its numbers are those of the committed golden file `tests/golden/quick.json`.

mod common;

use std::path::{Path, PathBuf};

use common::{scratch, ttas};
use serde_json::Value;

/// Runs the quick study with `threads` workers into a folder named by `tag` (tests run in
/// parallel); returns (stdout, JSON, output folder).
fn quick_run(threads: usize, tag: &str) -> (String, Value, PathBuf) {
    let out = scratch(&format!("reproduce_paper_quick_{tag}_{threads}"));
    let json_path = out.join("result.json");
    let o = ttas("reproduce-paper")
        .args(["--quick", "--threads", &threads.to_string(), "--out"])
        .arg(&out)
        .arg("--json")
        .arg(&json_path)
        .output()
        .expect("ttas runs");
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "exit {:?}\nstdout:\n{stdout}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(&json_path).expect("JSON written");
    (
        stdout,
        serde_json::from_str(&text).expect("valid JSON"),
        out,
    )
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("an object").keys().cloned().collect();
    k.sort();
    k
}

fn sorted(k: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = k.iter().map(|s| s.to_string()).collect();
    v.sort();
    v
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

#[test]
fn quick_study_json_shape_files_and_thread_independence() {
    let (stdout, j, out) = quick_run(2, "shape");

    // Top level and the fixed parts of the shape.
    assert_eq!(
        keys(&j),
        sorted(&[
            "controller",
            "regular",
            "irregular",
            "model_error",
            "paper_principle",
            "constraints",
            "sensing",
            "paper_principle_calibration",
            "envelope"
        ])
    );
    assert_eq!(j["controller"], "tracking");
    let reductions = [
        "theta_reduction_pct",
        "psi_reduction_pct",
        "trajectory_reduction_pct",
    ];
    let regular = j["regular"].as_array().expect("regular is an array");
    // --quick: Condition 1, l = 1.2 m, two initial states (the full run has 18 entries).
    assert_eq!(regular.len(), 2);
    let mut expect = vec!["condition", "hoist_length_m", "initial"];
    expect.extend(reductions);
    for (e, init) in regular.iter().zip(["rest", "swing"]) {
        assert_eq!(keys(e), sorted(&expect));
        assert_eq!(e["condition"].as_u64(), Some(1));
        assert_eq!(e["hoist_length_m"].as_f64(), Some(1.2));
        assert_eq!(e["initial"], init);
        for r in reductions {
            let x = num(e, r);
            // A reduction is at most 100 % (amplitudes are non-negative).
            assert!(x.is_finite() && x <= 100.0, "{r} = {x}");
        }
    }
    let irregular = j["irregular"].as_array().expect("irregular is an array");
    assert_eq!(irregular.len(), 2);
    let mut expect = vec!["initial"];
    expect.extend(reductions);
    for (e, init) in irregular.iter().zip(["rest", "swing"]) {
        assert_eq!(keys(e), sorted(&expect));
        assert_eq!(e["initial"], init);
        for r in reductions {
            assert!(num(e, r).is_finite());
        }
    }
    let me = &j["model_error"];
    assert_eq!(
        keys(me),
        sorted(&[
            "mass_error_pct",
            "worst_theta_reduction_pct",
            "worst_psi_reduction_pct",
            "worst_trajectory_reduction_pct"
        ])
    );
    assert_eq!(me["mass_error_pct"].as_u64(), Some(20));
    let pp = &j["paper_principle"];
    assert_eq!(
        keys(pp),
        sorted(&[
            "irregular_theta_reduction_pct",
            "irregular_psi_reduction_pct",
            "irregular_trajectory_reduction_pct"
        ])
    );
    let c = &j["constraints"];
    assert_eq!(
        keys(c),
        sorted(&[
            "min_hoist_tension_n",
            "min_tagline_tension_n",
            "max_tagline_tension_n"
        ])
    );
    let (lo, hi, hoist) = (
        num(c, "min_tagline_tension_n"),
        num(c, "max_tagline_tension_n"),
        num(c, "min_hoist_tension_n"),
    );
    // Actual tensions lag commands clamped to [5, 150] N, so they can only lie inside.
    assert!(
        5.0 - 1e-9 <= lo && lo <= hi && hi <= 150.0 + 1e-9,
        "[{lo}, {hi}]"
    );
    assert!(hoist > 0.0);

    // summary.csv: header + 4 cases × 5 laws; the JSON's numbers are the tracking rows'.
    let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary.csv");
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(lines.len(), 1 + 4 * 5);
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (c_case, c_law) = (col("case"), col("law"));
    let c_red = reductions.map(col);
    let tracking_row = |case: &str| -> [f64; 3] {
        let row: Vec<&str> = lines
            .iter()
            .map(|l| l.split(',').collect::<Vec<_>>())
            .find(|r| r[c_case] == case && r[c_law] == "tracking")
            .unwrap_or_else(|| panic!("row {case}/tracking"));
        c_red.map(|i| row[i].parse().expect("a number"))
    };
    for (e, case) in regular.iter().zip(["c1_l1.2_rest", "c1_l1.2_swing"]) {
        let csv = tracking_row(case);
        for (k, r) in reductions.iter().enumerate() {
            // The CSV is written with 3 decimals.
            assert!((num(e, r) - csv[k]).abs() <= 5e-4 + 1e-12, "{case} {r}");
        }
    }
    let csv = tracking_row("irregular_rest");
    assert!((num(&irregular[0], "theta_reduction_pct") - csv[0]).abs() <= 5e-4 + 1e-12);

    // Time series for the irregular sea and Condition 1, l = 1.2 m, per law.
    for case in [
        "irregular_rest",
        "irregular_swing",
        "c1_l1.2_rest",
        "c1_l1.2_swing",
    ] {
        for law in [
            "none",
            "air_damping",
            "tracking",
            "tracking_mass-20pct",
            "tracking_mass+20pct",
        ] {
            let p = out.join("series").join(format!("{case}_{law}.csv"));
            let text = std::fs::read_to_string(&p).unwrap_or_else(|_| panic!("{}", p.display()));
            let mut it = text.lines();
            assert_eq!(
                it.next(),
                Some("t_s,theta_rad,psi_rad,dx_m,dy_m,hoist_tension_n,t1_n,t2_n,t3_n")
            );
            // Every 0.02 s sample of the run, both ends included: 10 s → 501, 20 s → 1001.
            let n = if case.starts_with("irregular") {
                1001
            } else {
                501
            };
            assert_eq!(it.count(), n, "{}", p.display());
        }
    }
    for f in [
        "fig10_irregular_rest.svg",
        "fig10_irregular_swing.svg",
        "fig_theta_psi_c1_l1.2_rest.svg",
        "fig_trajectories_c1_rest.svg",
        "fig_trajectories_c1_swing.svg",
        "fig_trajectories_irregular.svg",
    ] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap_or_else(|_| panic!("{f}"));
        assert!(svg.starts_with("<svg") && svg.contains("polyline"), "{f}");
        assert_eq!(overlapping_ticks(&svg), Vec::<String>::new(), "{f}");
        // The paper's law is drawn at the damping the study calibrated, and labelled with it.
        let c = num(
            &j["paper_principle_calibration"],
            "calibrated_damping_n_s_per_m",
        );
        assert!(
            svg.contains(&format!("paper principle, calibrated c = {c:.0} N·s/m")),
            "{f}: the calibrated law's label"
        );
        assert!(
            !svg.contains("uncalibrated"),
            "{f}: the uncalibrated law is drawn"
        );
    }
    // Trajectories: the panels of a row share their axes (the same tick labels), and the best
    // law, a thousandth of the uncontrolled extent, has its own-scale inset.
    for f in [
        "fig_trajectories_c1_rest.svg",
        "fig_trajectories_irregular.svg",
    ] {
        let svg = std::fs::read_to_string(out.join(f)).expect("figure");
        let panels = panel_ticks(&svg);
        assert_eq!(panels.len() % 3, 0, "{f}: {} panels", panels.len());
        for row in panels.chunks(3) {
            assert!(row.iter().all(|p| p == &row[0]), "{f}: {row:?}");
        }
        assert!(svg.contains("own scale: ±"), "{f}: no inset");
    }
    // The replay of the irregular sea: without control and the best law, every sample.
    let page = std::fs::read_to_string(out.join("replay_irregular_rest.html")).expect("replay");
    assert!(
        page.contains("\"name\":\"without control\"")
            && page.contains("\"name\":\"best law (tracking)\"")
    );
    assert_eq!(page.matches("\"frames\":1001").count(), 2);

    // The sensing block: the best law under typical sensors and 60 ms, in the same cases.
    let se = &j["sensing"];
    assert_eq!(
        keys(se),
        sorted(&[
            "suite",
            "seed",
            "latency_s",
            "process_noise",
            "regular",
            "irregular",
            "model_error",
            "latency_sweep",
            "constraints",
            "runs"
        ])
    );
    assert_eq!(se["suite"], "typical");
    assert_eq!(se["latency_s"].as_f64(), Some(0.06));
    assert_eq!(se["regular"].as_array().map(Vec::len), Some(2));
    assert_eq!(se["irregular"].as_array().map(Vec::len), Some(2));
    assert_eq!(keys(&se["model_error"]), keys(me));
    let sweep = se["latency_sweep"].as_array().expect("latency_sweep");
    assert_eq!(sweep.len(), 11);
    for (k, p) in sweep.iter().enumerate() {
        assert!((num(p, "latency_s") - 0.02 * k as f64).abs() < 1e-12);
        assert!(num(p, "worst_theta_reduction_pct") <= 100.0);
    }
    // Every sensed run's floor and saturation counts: whole numbers within its samples.
    let counts = se["runs"].as_array().expect("runs");
    assert!(!counts.is_empty());
    for r in counts {
        let n = num(r, "samples");
        for k in [
            "floor_limited_samples",
            "floor_out_of_reach_samples",
            "saturated_samples",
        ] {
            let c = num(r, k);
            assert!(c >= 0.0 && c <= n && c.fract() == 0.0, "{k}: {r}");
        }
        assert!(num(r, "floor_out_of_reach_samples") <= num(r, "floor_limited_samples"));
    }
    // The coarse envelope: the nominal point is the sensing study's loop, so its worst
    // reductions are those of the `sensing` block's cases; its files.
    let env = &j["envelope"];
    let worst_sensed = se["regular"]
        .as_array()
        .expect("regular")
        .iter()
        .chain(se["irregular"].as_array().expect("irregular"))
        .map(|e| num(e, "trajectory_reduction_pct"))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(
        num(&env["nominal"], "worst_trajectory_reduction_pct"),
        worst_sensed
    );
    for f in [
        "noise.csv",
        "latency.csv",
        "hs.csv",
        "summary.json",
        "noise.svg",
    ] {
        assert!(out.join("envelope").join(f).is_file(), "envelope/{f}");
    }
    let sc = &se["constraints"];
    assert!(num(sc, "min_tagline_tension_n") >= 5.0 - 1e-9);
    assert!(num(sc, "max_tagline_tension_n") <= 150.0 + 1e-9);
    // The calibration: a swept damping, the paper's figures, both sensings.
    let cal = &j["paper_principle_calibration"];
    let swept: Vec<f64> = cal["sweep"]
        .as_array()
        .expect("sweep")
        .iter()
        .map(|p| num(p, "damping_n_s_per_m"))
        .collect();
    assert_eq!(swept.len(), 12);
    assert!(swept.contains(&num(cal, "calibrated_damping_n_s_per_m")));
    assert_eq!(
        cal["paper_irregular_pct"],
        serde_json::json!([63.0, 82.0, 92.0])
    );
    for part in ["perfect", "typical_60ms"] {
        assert_eq!(
            cal[part]["regular"].as_array().map(Vec::len),
            Some(2),
            "{part}"
        );
    }
    for f in [
        "summary.csv",
        "damping_sweep.csv",
        "latency_sweep.csv",
        "fig_damping_sweep.svg",
    ] {
        assert!(out.join("sensing").join(f).is_file(), "sensing/{f}");
    }
    // The log axis of the damping sweep: spaced labels (plotters' own printed 300 … 900 on top
    // of each other).
    let sweep = std::fs::read_to_string(out.join("sensing/fig_damping_sweep.svg")).expect("sweep");
    assert_eq!(overlapping_ticks(&sweep), Vec::<String>::new());
    for c in ["60", "100", "200", "500", "1000", "2000", "4000"] {
        assert!(sweep.contains(&format!("\n{c}\n")), "tick {c}");
    }

    // The printed table and target lines.
    assert!(stdout.contains("63.0") && stdout.contains("82.0") && stdout.contains("92.0"));
    assert!(stdout.contains("seed 1146"));
    assert_eq!(
        stdout
            .lines()
            .filter(|l| l.trim_start().starts_with("PASS") || l.trim_start().starts_with("FAIL"))
            .count(),
        7 + 9
    );

    // One thread gives the same result, to the bit (runs are independent).
    let (_, j1, out1) = quick_run(1, "shape");
    assert_eq!(j, j1);
    let strip_wall = |s: String| -> Vec<String> {
        s.lines()
            .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string())
            .collect()
    };
    assert_eq!(
        strip_wall(summary),
        strip_wall(std::fs::read_to_string(out1.join("summary.csv")).expect("summary.csv"))
    );
}

/// Every number of the quick study's JSON against the committed golden file (same shape, same
/// numbers to 1e-9 relative: the runs are deterministic, the slack only absorbs a platform's
/// last-bit differences in `exp`/`sin`). Regenerate after a deliberate change with
/// `cargo run --release -p ttas-cli -- reproduce-paper --quick --json cli/tests/golden/quick.json`.
#[test]
fn quick_study_matches_the_golden_file() {
    let (_, j, _) = quick_run(2, "golden");
    let golden_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/quick.json");
    let golden: Value =
        serde_json::from_str(&std::fs::read_to_string(&golden_path).expect("the golden file"))
            .expect("valid JSON");
    fn same(a: &Value, b: &Value, at: &str) {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => {
                let (x, y) = (x.as_f64().expect("f64"), y.as_f64().expect("f64"));
                assert!(
                    (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0),
                    "{at}: {x} vs golden {y}"
                );
            }
            (Value::Array(x), Value::Array(y)) => {
                assert_eq!(x.len(), y.len(), "{at}: length");
                for (i, (p, q)) in x.iter().zip(y).enumerate() {
                    same(p, q, &format!("{at}[{i}]"));
                }
            }
            (Value::Object(x), Value::Object(y)) => {
                assert_eq!(
                    x.keys().collect::<Vec<_>>(),
                    y.keys().collect::<Vec<_>>(),
                    "{at}: keys"
                );
                for (k, v) in x {
                    same(v, &y[k], &format!("{at}.{k}"));
                }
            }
            _ => assert_eq!(a, b, "{at}"),
        }
    }
    same(&j, &golden, "$");
}

#[test]
fn help_and_bad_options() {
    let o = ttas("reproduce-paper")
        .arg("--help")
        .output()
        .expect("runs");
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for opt in [
        "--quick",
        "--json",
        "--out",
        "--threads",
        "--with-line-damper",
    ] {
        assert!(text.contains(opt), "--help mentions {opt}");
    }
    for (bad, named) in [
        (&["--frobnicate"][..], "--frobnicate"),
        (&["--conditions", "4"], "--conditions"),
        (&["--lengths", "1.2,-1"], "--lengths"),
        (&["--threads", "0"], "--threads"),
        (
            &["--irregular-duration", "10", "--irregular-from", "20"],
            "--irregular-from",
        ),
    ] {
        let o = ttas("reproduce-paper").args(bad).output().expect("runs");
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(named), "{bad:?}: {err}");
    }
}

/// `--sea tabulated`: the irregular sea from its quintic table. The same study to the table's
/// accuracy: its error moves the rope angles by ~5e-10 rad over 60 s of swing against
/// amplitudes of 1e-2 rad, so every figure of the quick study agrees with the golden (direct)
/// one to 1e-6 relative, far below the third digit the paper's figures have, yet not equal
/// (the table is really used). The sensing study and the damping sweep are left out
/// (`--no-sensing`): their runs switch at the tension bounds (up to 88 % of samples in the
/// unstable part of the sweep) and pass through the estimator, where a 5e-10 rad difference can
/// move a saturation by a sample, so they are not a measure of the table's accuracy.
#[test]
fn tabulated_sea_reproduces_the_direct_study() {
    let out = scratch("reproduce_paper_quick_tabulated");
    let json_path = out.join("result.json");
    let o = ttas("reproduce-paper")
        .args(["--quick", "--no-sensing", "--sea", "tabulated", "--out"])
        .arg(&out)
        .arg("--json")
        .arg(&json_path)
        .output()
        .expect("ttas runs");
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("sea tabulated"), "{stdout}");
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    let golden_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/quick.json");
    let golden: Value =
        serde_json::from_str(&std::fs::read_to_string(&golden_path).unwrap()).unwrap();
    fn leaves(v: &Value, at: String, out: &mut Vec<(String, f64)>) {
        match v {
            Value::Number(x) => out.push((at, x.as_f64().unwrap())),
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    leaves(x, format!("{at}[{i}]"), out);
                }
            }
            Value::Object(o) => {
                for (k, x) in o {
                    leaves(x, format!("{at}.{k}"), out);
                }
            }
            _ => {}
        }
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    leaves(&j, "$".into(), &mut a);
    // The golden run has the sensing blocks too: compare the study's own figures.
    let study: serde_json::Map<String, Value> = golden
        .as_object()
        .unwrap()
        .iter()
        .filter(|(k, _)| j.get(k.as_str()).is_some())
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    leaves(&Value::Object(study), "$".into(), &mut b);
    assert!(j.get("sensing").is_none() && !a.is_empty());
    assert_eq!(a.len(), b.len());
    let mut differs = false;
    for ((ka, x), (kb, y)) in a.iter().zip(&b) {
        assert_eq!(ka, kb);
        assert!(
            (x - y).abs() <= 1e-6 * x.abs().max(y.abs()).max(1.0),
            "{ka}: {x} vs direct {y}"
        );
        differs |= ka.contains("irregular") && x != y;
    }
    assert!(differs, "the irregular figures come from the table");
}

/// The text elements of an SVG written by plotters: (x, y, font size, anchor, rotated, text).
fn svg_texts(svg: &str) -> Vec<(f64, f64, f64, String, bool, String)> {
    let attr = |tag: &str, name: &str| -> Option<String> {
        let at = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        Some(tag[at..].split('"').next()?.to_string())
    };
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text ") {
        let tag_end = rest[start..].find('>').expect("a closed tag") + start;
        let tag = &rest[start..tag_end];
        let close = rest[tag_end..].find("</text>").expect("a closed text") + tag_end;
        let text = rest[tag_end + 1..close].trim().to_string();
        let f = |n: &str| attr(tag, n).and_then(|v| v.parse().ok()).unwrap_or(0.0);
        out.push((
            f("x"),
            f("y"),
            f("font-size"),
            attr(tag, "text-anchor").unwrap_or_else(|| "start".into()),
            tag.contains("transform="),
            text,
        ));
        rest = &rest[close..];
    }
    out
}

/// Pairs of numeric tick labels on one axis (the same baseline, or the same right edge for a
/// y axis) whose boxes overlap. A label's width is estimated at 0.55 em a character (the
/// advance of a digit in the common sans-serif faces is 0.55–0.56 em; '.' and '-' are
/// narrower, so the estimate errs towards finding an overlap), its height at 1 em.
fn overlapping_ticks(svg: &str) -> Vec<String> {
    let ticks: Vec<_> = svg_texts(svg)
        .into_iter()
        .filter(|t| !t.4 && !t.5.is_empty() && t.5.parse::<f64>().is_ok())
        .collect();
    let span = |t: &(f64, f64, f64, String, bool, String)| {
        let w = 0.55 * t.2 * t.5.chars().count() as f64;
        match t.3.as_str() {
            "middle" => (t.0 - w / 2.0, t.0 + w / 2.0),
            "end" => (t.0 - w, t.0),
            _ => (t.0, t.0 + w),
        }
    };
    let mut bad = Vec::new();
    for (i, a) in ticks.iter().enumerate() {
        for b in &ticks[i + 1..] {
            let (a0, a1) = span(a);
            let (b0, b1) = span(b);
            let same_row = (a.1 - b.1).abs() < 0.5;
            let same_column = a.3 == b.3 && (a.0 - b.0).abs() < 0.5;
            let x_overlap = a0 < b1 && b0 < a1;
            let y_overlap = (a.1 - b.1).abs() < a.2.min(b.2);
            if (same_row && x_overlap) || (same_column && y_overlap) {
                bad.push(format!(
                    "{} at ({}, {}) and {} at ({}, {})",
                    a.5, a.0, a.1, b.5, b.0, b.1
                ));
            }
        }
    }
    bad
}

/// Each trajectory panel's tick labels (x axis, then y axis), in the order drawn: every panel
/// starts with the caption ending in its extent (`…: 61.2 mm`), then its own and its inset's
/// labels; an inset's (font size under 9 px) are left out.
fn panel_ticks(svg: &str) -> Vec<Vec<String>> {
    let mut panels: Vec<Vec<String>> = Vec::new();
    for t in svg_texts(svg) {
        if t.5.ends_with(" mm") && t.5.contains(':') && !t.5.starts_with("own scale") {
            panels.push(Vec::new());
        } else if t.5.parse::<f64>().is_ok() && t.2 >= 9.0 {
            if let Some(p) = panels.last_mut() {
                p.push(t.5.clone());
            }
        }
    }
    panels
}

/// The tick check finds what plotters' default log axis printed ("300.0400.0500.0…"), and
/// passes spaced labels and one label per axis position.
#[test]
fn the_tick_check_finds_overlapping_labels() {
    let label = |x: u32, y: u32, anchor: &str, text: &str| {
        format!(
            "<text x=\"{x}\" y=\"{y}\" dy=\"0.76em\" text-anchor=\"{anchor}\" font-family=\"sans-serif\" \
             font-size=\"9.67741935483871\" opacity=\"1\" fill=\"#000000\">\n{text}\n</text>"
        )
    };
    // The x axis plotters drew for the damping sweep (60 to 4000 N·s/m on 430 px): labels 27 px
    // wide, 29 px apart at 200–300, 11–23 px apart from 300 to 1000, 1000 twice.
    let crowded: String = [
        (182, "200.0"),
        (224, "300.0"),
        (253, "400.0"),
        (276, "500.0"),
        (295, "600.0"),
        (310, "700.0"),
        (324, "800.0"),
        (336, "900.0"),
        (347, "1000.0"),
        (347, "1000.0"),
        (418, "2000.0"),
    ]
    .iter()
    .map(|&(x, t)| label(x, 485, "middle", t))
    .collect();
    let found = overlapping_ticks(&crowded);
    assert!(found.len() >= 8, "{found:?}");
    assert!(!found.iter().any(|f| f.starts_with("200.0")), "{found:?}");
    let spaced: String = [(60, "60"), (112, "100"), (182, "200"), (276, "500")]
        .iter()
        .map(|&(x, t)| label(x, 480, "middle", t))
        .collect();
    assert!(overlapping_ticks(&spaced).is_empty());
    // y axis: right-aligned labels 5 px apart overlap; 40 px apart do not.
    let y: String = [(100, "1.0"), (105, "2.0"), (145, "3.0")]
        .iter()
        .map(|&(y, t)| label(50, y, "end", t))
        .collect();
    assert_eq!(overlapping_ticks(&y).len(), 1);
}
