//! `ttas simulate` with the rigid payload (`[payload] model = "rigid"`), run as a binary: the
//! sample scenario writes the point-mass columns and the attitude columns, each consistent with
//! the others; the rigid keys, the elastic rope and the wind are refused where they do not
//! apply (exit 2, the key named).

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

const RIGID_HEADER: &str = "t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3,\
yaw,yaw_rate,roll,pitch,qw,qx,qy,qz,wx,wy,wz";

fn scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/rigid_pipe_spool.toml")
}

fn run(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    common::ttas("simulate")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .expect("run simulate")
}

fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

#[test]
fn the_rigid_sample_writes_consistent_attitude_columns() {
    let dir = common::scratch("rigid-sample");
    let out = dir.join("pipe.csv");
    let o = run(&scenario(), &out, &["--duration", "2", "--quiet"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("payload: rigid body, 25 kg"), "{err}");
    assert!(err.contains("elastic (EA 100000 N"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().next(), Some(RIGID_HEADER));
    let rows = rows(&text);
    // 2 s at the 10 Hz output rate: t = 0, 0.1, …, 2.
    assert_eq!(rows.len(), 21);
    let mut previous_yaw = rows[0][18];
    for r in &rows {
        assert_eq!(r.len(), 29);
        assert!(r.iter().all(|x| x.is_finite()), "{r:?}");
        // The attitude is a unit quaternion (normalised when written: to rounding).
        let (w, x, y, z) = (r[22], r[23], r[24], r[25]);
        assert!(
            ((w * w + x * x + y * y + z * z).sqrt() - 1.0).abs() < 1e-12,
            "{r:?}"
        );
        // yaw = atan2 of the body x axis's heading (unwrapped: steps below π), roll and
        // pitch its z-y-x Euler angles, all from the same quaternion (to 1e-12 rad).
        let heading = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
        let wrapped = (r[18] - heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        assert!(wrapped.abs() < 1e-9, "yaw {} vs heading {heading}", r[18]);
        assert!((r[18] - previous_yaw).abs() < std::f64::consts::PI);
        previous_yaw = r[18];
        let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
        let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
        assert!(
            (r[20] - roll).abs() < 1e-9 && (r[21] - pitch).abs() < 1e-9,
            "{r:?}"
        );
        // The taglines keep their 20 N pretension (ideal winches are not used: the winch
        // states start at 0 and reach the command within the first samples).
        assert!(r[8] > 0.0, "the elastic rope stays taut in this run: {r:?}");
    }
    // The rope starts stretched by the weight: F_R(0) = m g = 245 N (to rounding), and the
    // load starts level (roll, pitch, yaw 0) with the rope at θ = 2°.
    assert!((rows[0][8] - 245.0).abs() < 1e-9, "{}", rows[0][8]);
    assert!((rows[0][1] - 2f64.to_radians()).abs() < 1e-12);
    assert_eq!((rows[0][18], rows[0][20], rows[0][21]), (0.0, 0.0, 0.0));
    // The ship motion sets the load yawing and tilting.
    assert!(rows
        .iter()
        .any(|r| r[18].abs() > 1e-3 && r[20].abs() > 1e-3));
    let _ = std::fs::remove_dir_all(&dir);
}

fn refused(name: &str, text: &str, needles: &[&str]) {
    let dir = common::scratch(&format!("rigid-{name}"));
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out/run.csv");
    let o = run(&file, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` not in {err}");
    }
    assert!(!out.exists(), "{name}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rigid_keys_rope_and_wind_are_refused_where_they_do_not_apply() {
    let sample = std::fs::read_to_string(scenario()).unwrap();
    let point_mass = sample.replace("model = \"rigid\"\n", "");
    refused(
        "pm_hook",
        &point_mass,
        &["key `payload.inertia`", "applies to the rigid payload"],
    );
    refused(
        "bad_inertia",
        &sample.replace("inertia = [0.03125,", "inertia = [-1.0,"),
        &["key `payload.inertia`", "bad_inertia.toml:"],
    );
    refused(
        "bad_ea",
        &sample.replace("ea = 1.0e5", "ea = -1.0"),
        &["key `hoist_rope.ea`", "expected a number > 0"],
    );
    refused(
        "bad_wind",
        &format!("{sample}\n[wind]\nspeed = 10.0\ndrag_areas = [0.1, -1.2, 1.2]\n"),
        &["key `wind.drag_areas`"],
    );
}

/// A steady wind on the sample's rigid load: the run finishes and the load is carried
/// downwind (its mean offset along the wind's heading grows against the same run without it).
#[test]
fn a_steady_wind_pushes_the_rigid_load_downwind() {
    let dir = common::scratch("rigid-wind");
    let sample = std::fs::read_to_string(scenario()).unwrap();
    // Wind towards +y (direction 90°): the drag pushes the load along +y.
    let windy = format!(
        "{sample}\n[wind]\nspeed = 15.0\ndirection_deg = 90.0\ndrag_areas = [0.3, 0.6, 0.6]\n"
    );
    let file = dir.join("windy.toml");
    std::fs::write(&file, windy).unwrap();
    let mean_y = |scenario: &Path, name: &str| {
        let out = dir.join(name);
        let o = run(scenario, &out, &["--duration", "4", "--quiet"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{name}: {err}");
        let rows = rows(&std::fs::read_to_string(&out).unwrap());
        // yP (column 6) relative to the calm run's, over the last 2 s.
        let tail: Vec<f64> = rows.iter().filter(|r| r[0] >= 2.0).map(|r| r[6]).collect();
        tail.iter().sum::<f64>() / tail.len() as f64
    };
    let calm = mean_y(&scenario(), "calm.csv");
    let windy = mean_y(&file, "windy.csv");
    assert!(windy > calm + 1e-3, "windy {windy} vs calm {calm}");
    let _ = std::fs::remove_dir_all(&dir);
}
