//! Prints the paper's crane geometry (Table 1) and the three tagline lengths over one ship-roll
//! cycle of Condition 1 (θ1x = 3° sin(πt/3), θ1y = 6° sin(πt/3)), payload hanging plumb 1.2 m
//! below the jib head.
//!
//! ```sh
//! cargo run --release --example crane_geometry
//! ```

use nalgebra::Vector3;
use ttas::frames::{CraneConfig, PointMotion, ShipMotion};
use ttas::geometry::{Crane, PointId};
use ttas::tagline::taglines;

/// What this example prints.
struct Config {
    /// Hoist rope length [m].
    hoist_length: f64,
    /// Number of samples over one period.
    samples: usize,
}

fn main() -> Result<(), ttas::Error> {
    if std::env::args().any(|a| a == "--help" || a == "-h") {
        println!("crane_geometry: prints Table 1 crane points and tagline lengths over one cycle");
        return Ok(());
    }
    let cfg = Config {
        hoist_length: 1.2,
        samples: 13,
    };
    let crane = Crane::<f64>::paper();
    let config = CraneConfig::paper();
    println!("Crane points in the crane frame x2y2z2 (θ2y = 45°) [m]:");
    for id in PointId::ALL {
        let p = crane.geometry.point(id).position(config.luff);
        println!("  {id:?}: [{:8.4}, {:8.4}, {:8.4}]", p.x, p.y, p.z);
    }
    let omega = std::f64::consts::PI / 3.0;
    println!(
        "\n  t [s]  θ1x [°]  θ1y [°]   L1 [m]   L2 [m]   L3 [m]  dL1 [m/s] dL2 [m/s] dL3 [m/s]"
    );
    for k in 0..cfg.samples {
        let t = 6.0 * k as f64 / (cfg.samples - 1) as f64;
        let ship = ShipMotion::sine_xy(3f64.to_radians(), 6f64.to_radians(), omega, t);
        let kin = crane.kinematics(&ship, &config);
        let mut payload = kin.jib_head;
        payload.position -= Vector3::z() * cfg.hoist_length;
        let payload = PointMotion { ..payload };
        let l = taglines(&kin.exits, &payload)?;
        println!(
            "  {t:5.2} {:8.3} {:8.3} {:8.4} {:8.4} {:8.4} {:9.5} {:9.5} {:9.5}",
            ship.angle.x.to_degrees(),
            ship.angle.y.to_degrees(),
            l[0].length,
            l[1].length,
            l[2].length,
            l[0].rate,
            l[1].rate,
            l[2].rate
        );
    }
    Ok(())
}
