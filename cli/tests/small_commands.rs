//! The smaller subcommands run on short cases and write what they promise: `statics-map` (CSV
//! and SVG of the feasible interval, a summary), `wave-spectra` (spectra and motion CSV/SVG, a
//! table with every spectrum), `crane-geometry` (Table 1 points and tagline lengths). The larger
//! subcommands have their own test files; `cli.rs` checks every subcommand's `--help` and
//! bad-argument handling.

mod common;

use std::path::PathBuf;

fn out_dir(name: &str) -> PathBuf {
    common::scratch(&format!("small_{name}"))
}

fn run(name: &str, args: &[&str]) -> String {
    let out = common::ttas(name).args(args).output().expect("spawn ttas");
    assert!(
        out.status.success(),
        "{name} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn statics_map_writes_csv_svg_and_summary() {
    let dir = out_dir("statics_map");
    let prefix = dir.join("map");
    let p = prefix.to_str().unwrap();
    let text = run("statics-map", &["--n", "21", "--out", p]);
    let csv = std::fs::read_to_string(format!("{p}.csv")).unwrap();
    // Header plus 21 × 21 cells.
    assert_eq!(
        csv.lines().count(),
        1 + 21 * 21,
        "{}",
        &csv[..200.min(csv.len())]
    );
    assert!(std::fs::read_to_string(format!("{p}.svg"))
        .unwrap()
        .contains("<svg"));
    assert!(text.to_lowercase().contains("area"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wave_spectra_prints_every_spectrum_and_writes_files() {
    let dir = out_dir("wave_spectra");
    let prefix = dir.join("ws");
    let p = prefix.to_str().unwrap();
    let text = run("wave-spectra", &["--hs", "2.0", "--tp", "7", "--out", p]);
    for name in ["Pierson", "JONSWAP", "TMA", "Ochi", "Torsethaugen"] {
        assert!(text.contains(name), "{name} missing from:\n{text}");
    }
    for f in ["_spectra.csv", "_spectra.svg", "_motion.csv", "_motion.svg"] {
        let path = format!("{p}{f}");
        assert!(
            std::fs::metadata(&path)
                .map(|m| m.len() > 100)
                .unwrap_or(false),
            "{path}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn crane_geometry_prints_points_and_lengths() {
    let text = run("crane-geometry", &[]);
    for id in ["D", "F", "N", "S"] {
        assert!(
            text.contains(&format!("{id}:")),
            "{id} missing from:\n{text}"
        );
    }
    assert!(text.contains("L1"), "{text}");
}

/// `load-attitude` (12 s, seed 1): the table in CSV, one row per sensor set; the filter's yaw
/// error consistent with its own σ (within 3σ in ≥ 95 % of the samples, every set); with the
/// IMU, the heading and the encoders the rms error within 0.1° (3 × the filter's σ of
/// 0.032°, its measured rms 0.032°) and the encoders alone at least twice as far off (measured
/// 0.57°: a slender load's roll hardly changes the line lengths); no outage within 12 s.
#[test]
fn load_attitude_writes_the_table() {
    let dir = out_dir("load_attitude");
    let csv = dir.join("yaw.csv");
    let text = run(
        "load-attitude",
        &["--seconds", "12", "--csv", csv.to_str().unwrap()],
    );
    assert!(text.contains("line-length Jacobian"), "{text}");
    let table = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<String>> = table
        .lines()
        .skip(1)
        .map(|l| {
            // The names with a comma are quoted.
            let (name, rest) = match l.strip_prefix('"') {
                Some(q) => {
                    let (n, r) = q.split_once("\",").unwrap();
                    (n.to_owned(), r)
                }
                None => {
                    let (n, r) = l.split_once(',').unwrap();
                    (n.to_owned(), r)
                }
            };
            std::iter::once(name)
                .chain(rest.split(',').map(str::to_owned))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 6, "{table}");
    let rms = |name: &str| -> f64 {
        rows.iter().find(|r| r[0] == name).unwrap()[1]
            .parse()
            .unwrap()
    };
    for r in &rows {
        let within: f64 = r[4].parse().unwrap();
        assert!(within >= 95.0, "{r:?}");
        assert_eq!((r[5].as_str(), r[6].as_str()), ("", ""), "{r:?}");
    }
    let best = rms("IMU + heading + encoders");
    assert!(best > 0.0 && best <= 0.1, "{best}");
    assert!(rms("encoders alone") >= 2.0 * best, "{table}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `sensing-errors "MRU yaw"` (one sensor case over the nine regular cases, 60 s each): the two
/// header lines and one row; the worst reduction is the smallest of θ, ψ and extent in some case,
/// so it lies at or below each mean; its case is one of the nine; the flag below 0.3 m g agrees
/// with the smallest hoist tension against the floor the header prints.
#[test]
fn sensing_errors_prints_one_row_per_sensor_case() {
    let text = run("sensing-errors", &["MRU yaw"]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    let floor: f64 = lines[0]
        .split("0.3 m g = ")
        .nth(1)
        .and_then(|s| s.strip_suffix(" N"))
        .expect("the floor in the header")
        .parse()
        .unwrap();
    let cols: Vec<&str> = lines[2].split('|').map(str::trim).collect();
    assert_eq!(cols[0], "MRU yaw 1°", "{text}");
    let mean: Vec<f64> = cols[1]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let (worst, case) = cols[2].split_once('(').expect("worst (case)");
    let worst: f64 = worst.trim().parse().unwrap();
    let case = case.trim_end_matches(')').trim();
    let min_fr: f64 = cols[3].split_whitespace().next().unwrap().parse().unwrap();
    assert_eq!(mean.len(), 3, "{text}");
    for m in &mean {
        assert!(worst <= *m && *m <= 100.0, "{text}");
    }
    let nine: Vec<String> = (1..=3)
        .flat_map(|c| ["0.6", "1.2", "1.8"].map(|l| format!("C{c} l={l}")))
        .collect();
    assert!(nine.iter().any(|n| n == case), "{case:?} in {text}");
    assert!(min_fr > 0.0, "{text}");
    assert_eq!(cols[3].contains("below 0.3 m g"), min_fr < floor, "{text}");
}
