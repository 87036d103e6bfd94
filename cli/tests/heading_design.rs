//! `ttas heading-design` as built, on coarse grids (one or two layouts, the current one among
//! them, 15° or 10° yaw steps): the CSVs' shape and headers; the current layout holds 45° and not 90° in the
//! scenario's own wind (the open-sea profile, which gives no wind where the load hangs);
//! every holdable row, in the wind at the load, balances its forces and its moments about the
//! hook when recomputed here from the row's numbers (the crane's exits and jib head from
//! `Crane::paper()`, the drag from `DragLoad`), to 1e-6 of the forces' size; its margin, lean
//! and attitude agree with its tensions, hook and tilt; `M− ≤ 0 ≤ M+` on holdable rows and no
//! range on the others.

mod common;

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use ttas::crane::Crane;
use ttas::ship::ShipMotion;
use ttas::wind::DragLoad;

const HEADER: &str = "layout,name,a1x_m,a1y_m,a1z_m,a2x_m,a2y_m,a2z_m,a3x_m,a3y_m,a3z_m,yaw_deg,\
holdable,margin_n,t1_n,t2_n,t3_n,hoist_n,roll_deg,pitch_deg,lean_deg,m_minus_nm,m_plus_nm,\
wind_moment_nm,hook_x_m,hook_y_m,hook_z_m,centre_x_m,centre_y_m,centre_z_m,qw,qx,qy,qz";

/// Line 3's x from `extra`: at x = 0 it is the current layout.
const GRID: &[&str] = &[
    "--end-y", "0", "--end-z", "0", "--mid-y", "0.1", "--mid-z", "0",
];

/// Runs the command into `dir` with `extra` flags; the rows (by column name) and the
/// summary's lines.
fn run(dir: &Path, extra: &[&str]) -> (Vec<HashMap<String, String>>, Vec<String>) {
    let prefix = dir.join("hd");
    let p = prefix.to_str().unwrap();
    let out = common::ttas("heading-design")
        .args(GRID)
        .args(extra)
        .args(["--out", p])
        .output()
        .expect("spawn ttas");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("current"), "{stdout}");
    let text = std::fs::read_to_string(format!("{p}.csv")).unwrap();
    assert_eq!(text.lines().next(), Some(HEADER));
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<HashMap<String, String>> = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            assert_eq!(r.len(), names.len());
            names
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect();
    assert!(std::fs::read_to_string(format!("{p}.svg"))
        .unwrap()
        .contains("<svg"));
    let summary = std::fs::read_to_string(format!("{p}_summary.csv")).unwrap();
    (rows, summary.lines().map(String::from).collect())
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|e| panic!("{key} = {:?}: {e}", row[key]))
}

fn vec3(row: &HashMap<String, String>, keys: [&str; 3]) -> Vector3<f64> {
    Vector3::new(num(row, keys[0]), num(row, keys[1]), num(row, keys[2]))
}

fn current_rows(rows: &[HashMap<String, String>]) -> Vec<&HashMap<String, String>> {
    rows.iter().filter(|r| r["name"] == "current").collect()
}

#[test]
fn current_layout_holds_45_not_90_in_the_scenarios_wind() {
    let dir = common::scratch("heading_design_profile");
    let flags = [
        "--wind-profile",
        "open-sea",
        "--yaw-step-deg",
        "15",
        "--mid-x",
        "0",
    ];
    let (rows, summary) = run(&dir, &flags);
    // The current layout alone, 24 yaws; the summary one line.
    assert_eq!(rows.len(), 24);
    assert_eq!(summary.len(), 1 + 1);
    assert!(
        summary[0].starts_with("rank,layout,name,"),
        "{}",
        summary[0]
    );
    let current = current_rows(&rows);
    assert_eq!(current.len(), 24);
    let at = |yaw: f64| {
        current
            .iter()
            .find(|r| (num(r, "yaw_deg") - yaw).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no row at {yaw}°"))
    };
    assert_eq!(at(45.0)["holdable"], "1", "{:?}", at(45.0));
    assert_eq!(at(90.0)["holdable"], "0", "{:?}", at(90.0));
    // No wind where the load hangs: the wind's moment is zero on every posed row.
    for r in &current {
        if !r["wind_moment_nm"].is_empty() {
            assert_eq!(num(r, "wind_moment_nm"), 0.0);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn holdable_rows_balance_forces_and_moments_in_the_wind() {
    let dir = common::scratch("heading_design_balance");
    let (rows, summary) = run(&dir, &["--yaw-step-deg", "10", "--mid-x", "0,0.5"]);
    // 2 layouts × 36 yaws; the summary one line per layout.
    assert_eq!(rows.len(), 2 * 36);
    assert_eq!(summary.len(), 1 + 2);
    let rest = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
    let d = rest.jib_head.position;
    let exits = rest.exits.map(|q| q.position);
    // The command's defaults: the study's load, rope, wind at the load and bounds.
    let (mass, g, length) = (25.0, 9.8, 1.2);
    let weight = Vector3::new(0.0, 0.0, -mass * g);
    let hook_body = Vector3::new(0.0, 0.0, 0.6);
    let drag = DragLoad::new(Vector3::new(0.042, 0.48, 0.48), Vector3::new(0.1, 0.0, 0.0)).unwrap();
    let beta = (-45.0_f64).to_radians();
    let wind = Vector3::new(beta.cos(), beta.sin(), 0.0) * 10.0;
    let (t_min, t_max, hoist_min) = (5.0, 150.0, 0.3 * mass * g);

    let mut holdable = 0;
    let mut current_holdable = 0;
    for r in &rows {
        let posed = !r["margin_n"].is_empty();
        let ranged = !r["m_minus_nm"].is_empty();
        if r["holdable"] != "1" {
            assert!(!ranged, "a range on an unholdable row: {r:?}");
            if posed {
                assert!(num(r, "margin_n") < 0.0, "{r:?}");
            }
            continue;
        }
        holdable += 1;
        current_holdable += usize::from(r["name"] == "current");
        let (lo, hi) = (num(r, "m_minus_nm"), num(r, "m_plus_nm"));
        assert!(lo <= 0.0 && 0.0 <= hi, "{r:?}");

        let t = vec3(r, ["t1_n", "t2_n", "t3_n"]);
        let hoist = num(r, "hoist_n");
        let hook = vec3(r, ["hook_x_m", "hook_y_m", "hook_z_m"]);
        let centre = vec3(r, ["centre_x_m", "centre_y_m", "centre_z_m"]);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(
            num(r, "qw"),
            num(r, "qx"),
            num(r, "qy"),
            num(r, "qz"),
        ));
        let rot = q.to_rotation_matrix().into_inner();
        // The attitude is R_z(ψ) R_x(roll) R_y(pitch) of the row's angles.
        let want =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), num(r, "yaw_deg").to_radians())
                * UnitQuaternion::from_euler_angles(
                    num(r, "roll_deg").to_radians(),
                    num(r, "pitch_deg").to_radians(),
                    0.0,
                );
        assert!(q.angle_to(&want) < 1e-9, "{r:?}");
        // The hook is the body's hook point, on the rope of length l from the jib head.
        assert!((centre + rot * hook_body - hook).norm() < 1e-9, "{r:?}");
        let rope = d - hook;
        assert!((rope.norm() - length).abs() < 1e-9, "{r:?}");
        let lean = rope.xy().norm().atan2(rope.z).to_degrees();
        assert!((lean - num(r, "lean_deg")).abs() < 1e-5, "{r:?}");

        let dw = drag.wrench(&rot, &Vector3::zeros(), &wind).unwrap();
        let cop = centre + rot * drag.centre_of_pressure();
        let mut force = weight + dw.force + rope / rope.norm() * hoist;
        let mut moment = (centre - hook).cross(&weight) + (cop - hook).cross(&dw.force);
        let points = [
            vec3(r, ["a1x_m", "a1y_m", "a1z_m"]),
            vec3(r, ["a2x_m", "a2y_m", "a2z_m"]),
            vec3(r, ["a3x_m", "a3y_m", "a3z_m"]),
        ];
        for k in 0..3 {
            let at = centre + rot * points[k];
            let line = exits[k] - at;
            let e = line / line.norm();
            force += e * t[k];
            moment += (at - hook).cross(&(e * t[k]));
        }
        // 1e-6 of the forces' size (N, and N m over the rope's length).
        let size = weight.norm() + t.sum() + hoist;
        assert!(force.norm() <= 1e-6 * size, "force {force:?} in {r:?}");
        assert!(
            moment.norm() <= 1e-6 * size * length,
            "moment {moment:?} in {r:?}"
        );
        let wind_moment = (cop - hook).cross(&dw.force).z;
        assert!(
            (wind_moment - num(r, "wind_moment_nm")).abs() <= 1e-6,
            "{r:?}"
        );
        let margin = t
            .iter()
            .map(|x| (x - t_min).min(t_max - x))
            .fold(hoist - hoist_min, f64::min);
        assert!(margin >= 0.0, "{r:?}");
        assert!((margin - num(r, "margin_n")).abs() < 1e-5, "{r:?}");
    }
    // The checks ran on rows of the current layout (it holds some yaws in this wind).
    assert!(holdable > 0 && current_holdable > 0, "{holdable}");
    // The summary: its best setpoint of each layout has a range about zero.
    let text = summary.join("\n");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    for rec in reader.records() {
        let rec: HashMap<String, String> = names
            .iter()
            .cloned()
            .zip(rec.unwrap().iter().map(String::from))
            .collect();
        if !rec["best_yaw_deg"].is_empty() {
            assert!(num(&rec, "m_minus_nm") <= 0.0 && num(&rec, "m_plus_nm") >= 0.0);
            assert!(num(&rec, "margin_n") >= 0.0, "{rec:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
