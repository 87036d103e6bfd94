//! Runs `ttas envelope` on a tiny sweep (Condition 1, l = 1.2 m from rest and from a swing, 4 s
//! runs, two values per axis, no irregular sea: 12 controlled runs, well under a second in
//! release): its files and CSV columns, one row per run, the nominal point the same on every
//! axis, the JSON summary's floor counts, byte-identical outputs whatever the thread count, and
//! a latency that is no whole number of samples refused.

mod common;

use std::path::{Path, PathBuf};

const TINY: &[&str] = &[
    "--quick",
    "--no-irregular",
    "--regular-duration",
    "4",
    "--seeds",
    "1146",
    "--quiet",
];

/// The columns after the point's own.
const RUN_COLUMNS: &str = "seed,case,theta_reduction_pct,psi_reduction_pct,\
trajectory_reduction_pct,worst_reduction_pct,theta_about_mean_reduction_pct,\
psi_about_mean_reduction_pct,min_hoist_tension_n,min_tagline_tension_n,max_tagline_tension_n,\
saturated_samples,floor_limited_samples,samples,finished";

const AXES: [&str; 5] = [
    "noise",
    "latency",
    "mru_bias",
    "encoder_offset",
    "load_cell_gain",
];

fn run(out: &Path, threads: &str) -> (i32, String, String) {
    let o = common::ttas("envelope")
        .args(TINY)
        .arg("--out")
        .arg(out)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("spawn ttas");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_tiny_sweep_writes_one_row_per_run_and_the_same_files_on_any_thread_count() {
    let one = common::scratch("envelope_one");
    let two = common::scratch("envelope_two");
    let (code, stdout, stderr) = run(&one, "1");
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("--quick: NOT the full sweep"), "{stdout}");
    let mut nominal_rows = Vec::new();
    for axis in AXES {
        let csv = read(one.join(format!("{axis}.csv")));
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(format!("value,{RUN_COLUMNS}").as_str()));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        // The nominal value and the one --quick value, each in both cases, one seed.
        assert_eq!(rows.len(), 4, "{axis}: {csv}");
        for r in &rows {
            assert_eq!(r.len(), 16, "{axis}: {r:?}");
            assert_eq!(r[1], "1146");
            assert_eq!(r[15], "true", "{axis}: a run stopped early: {r:?}");
            // 4 s at 20 ms: 201 samples; the counts are whole numbers within them.
            assert_eq!(r[14], "201");
            for k in [12, 13] {
                let n: u64 = r[k].parse().expect("a count");
                assert!(n <= 201, "{axis}: {r:?}");
            }
            let hoist: f64 = r[9].parse().expect("min hoist");
            assert!(hoist.is_finite() && hoist > 0.0, "{r:?}");
        }
        let nominal = match axis {
            "noise" => "1",
            "latency" => "60",
            _ => "0",
        };
        let at: Vec<String> = rows
            .iter()
            .filter(|r| r[0] == nominal)
            .map(|r| r[1..].join(","))
            .collect();
        assert_eq!(at.len(), 2, "{axis}: the nominal point's two cases");
        nominal_rows.push(at);
        assert!(one.join(format!("{axis}.svg")).is_file());
    }
    // The nominal point is one set of runs, the same row on every axis.
    for w in nominal_rows.windows(2) {
        assert_eq!(w[0], w[1]);
    }
    let json: serde_json::Value =
        serde_json::from_str(&read(one.join("summary.json"))).expect("JSON");
    assert_eq!(json["axes"].as_array().map(Vec::len), Some(AXES.len()));
    let nominal = &json["nominal"];
    assert_eq!(nominal["runs"], 2);
    assert_eq!(nominal["samples"], 402);
    for key in [
        "floor_limited_samples",
        "saturated_samples",
        "min_hoist_tension_n",
    ] {
        assert!(nominal[key].is_number(), "{key}: {nominal}");
    }
    assert!(json.get("grid").is_none(), "--quick has no grid");

    let (code, stdout, stderr) = run(&two, "2");
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    for axis in AXES {
        for ext in ["csv", "svg"] {
            let f = format!("{axis}.{ext}");
            assert_eq!(read(one.join(&f)), read(two.join(&f)), "{f}");
        }
    }
}

#[test]
fn a_latency_off_the_sample_grid_is_refused() {
    let out = common::scratch("envelope_bad_latency");
    let o = common::ttas("envelope")
        .args(["--latency-ms", "50", "--quiet", "--out"])
        .arg(&out)
        .output()
        .expect("spawn ttas");
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("50 ms") && err.contains("20 ms"), "{err}");
    assert!(!out.join("summary.json").exists());
}
