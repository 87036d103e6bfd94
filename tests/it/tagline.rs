//! Verification of the tagline kinematics (paper Eq. 15–18, `docs/model.md` §5).
//!
//! - `L̇`, `L̈` equal Richardson-extrapolated finite differences of `L` along random smooth
//!   ship/crane/payload trajectories;
//! - the paper's length formulas (Eq. 15–16, with θ and ψ) and its rate formulas
//!   (Eq. 17–18, fixed ship, θ = ψ = 0, luffing θ̇2y and hoisting l̇), restored and written out
//!   here, are reproduced as special cases;
//! - taglines II and III are mirror images when the motion keeps the crane's symmetry plane;
//! - f32 agrees with f64.

use crate::common;

use common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use ttas::crane::{ChainOrder, CraneConfig};
use ttas::crane::{Crane, CraneGeometry, CraneGeometrySpec};
use ttas::frames::PointMotion;
use ttas::ship::ShipMotion;
use ttas::tagline::{tagline, taglines, LineState};

/// The payload path: hanging about 1.2 m below the jib head at t = 0, moving on a cubic.
fn payload_at(d0: &Vector3<f64>, path: &[Poly; 3], t: f64) -> PointMotion<f64> {
    let q = path.map(|p| p.eval(t));
    PointMotion {
        position: d0 - Vector3::z() * 1.2 + Vector3::new(q[0].0, q[1].0, q[2].0),
        velocity: Vector3::new(q[0].1, q[1].1, q[2].1),
        acceleration: Vector3::new(q[0].2, q[1].2, q[2].2),
    }
}

fn payload_path() -> impl Strategy<Value = [Poly; 3]> {
    [
        poly(-0.3..0.3, 1.0, 1.0, 1.0),
        poly(-0.3..0.3, 1.0, 1.0, 1.0),
        poly(-0.3..0.3, 1.0, 1.0, 1.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// L̇ of all three taglines equals the finite-difference derivative of L and L̈ that of L̇
    /// (relative 1e-8 of max(|x|, FD_FLOOR)), with the ship (yaw and translation included),
    /// crane and payload all moving, both chain orders.
    #[test]
    fn rates_match_finite_differences(
        traj in trajectory(), path in payload_path(), deck in prop::bool::ANY,
    ) {
        let order = if deck { ChainOrder::Deck } else { ChainOrder::Paper };
        let crane = Crane::paper().with_order(order);
        let d0 = crane.with_config(traj.config_at(0.0)).kinematics(&traj.ship_at(0.0)).jib_head.position;
        let lines_at = |t: f64| {
            let k = crane.with_config(traj.config_at(t)).kinematics(&traj.ship_at(t));
            taglines(&k.exits, &payload_at(&d0, &path, t)).expect("payload away from exits")
        };
        let exact = lines_at(0.0);
        for (i, ex) in exact.iter().enumerate() {
            // L̇ from L; L̈ from L̇ (see FD_H_LINE for why not a second difference of L).
            let rate = d1s(|t| lines_at(t)[i].length, FD_H_LINE);
            let acc = d1s(|t| lines_at(t)[i].rate, FD_H_LINE);
            prop_assert!((rate - ex.rate).abs()
                <= FD_REL_TOL * ex.rate.abs().max(FD_FLOOR),
                "line {i}: rate {rate} vs {}", ex.rate);
            prop_assert!((acc - ex.acceleration).abs()
                <= FD_REL_TOL * ex.acceleration.abs().max(FD_FLOOR),
                "line {i}: acceleration {acc} vs {}", ex.acceleration);
            // The direction is a unit vector pointing from the payload to the exit.
            prop_assert!((ex.direction.norm() - 1.0).abs() <= 1e-15);
        }
    }

    /// Paper Eq. 15–16 (signs and squares restored) for a swinging payload,
    /// P = D + l [cosψ sinθ, −sinψ, −cosψ cosθ] in the crane frame, ship level and at rest:
    ///   L_PF² = (L_O2D c + l cosψ sinθ − L_OE c − L_EF cosβ1)² + (l sinψ)²
    ///         + (L_O2D s − l cosψ cosθ − L_OE s + L_EF sinβ1)²
    ///   L_PN² = (L_O2D c + l cosψ sinθ − L_OH c − L_MN sinβ2 c)² + (−l sinψ + L_HM + L_MN cosβ2)²
    ///         + (L_O2D s − l cosψ cosθ − L_OH s − L_MN sinβ2 s)²
    /// (c, s = cos θ2y, sin θ2y). The printed Eq. 16 has θ = 0 already (its "sin θ1" reads
    /// sin θ) and its last "cos θ2y" is a typo for sin θ2y (the z coordinate of N, Eq. 13).
    #[test]
    fn lengths_reproduce_eq_15_16(
        g in geometry_strategy(), luff in -1.2..1.2f64, l in 0.3..3.0f64,
        theta in -1.0..1.0f64, psi in -1.0..1.0f64,
    ) {
        let crane = Crane::paper().with_geometry(g).with_order(ChainOrder::Paper);
        let config = CraneConfig::new(0.0, luff).unwrap();
        let k = crane.with_config(config).kinematics(&ShipMotion::at_rest());
        let o2 = g.base_offset();
        let (c, s) = (luff.cos(), luff.sin());
        let local = Vector3::new(g.l_o2d() * c + l * psi.cos() * theta.sin(), -l * psi.sin(),
                                 g.l_o2d() * s - l * psi.cos() * theta.cos());
        let p = PointMotion::at_rest(o2 + local);
        let (sb1, cb1) = g.beta1().sin_cos();
        let (sb2, cb2) = g.beta2().sin_cos();
        let lpf = ((g.l_o2d() * c + l * psi.cos() * theta.sin() - g.l_oe() * c - g.l_ef() * cb1)
            .powi(2) + (l * psi.sin()).powi(2)
            + (g.l_o2d() * s - l * psi.cos() * theta.cos() - g.l_oe() * s + g.l_ef() * sb1)
            .powi(2)).sqrt();
        let lpn = ((g.l_o2d() * c + l * psi.cos() * theta.sin() - g.l_oh() * c
                - g.l_mn() * sb2 * c).powi(2)
            + (-l * psi.sin() + g.l_hm() + g.l_mn() * cb2).powi(2)
            + (g.l_o2d() * s - l * psi.cos() * theta.cos() - g.l_oh() * s
                - g.l_mn() * sb2 * s).powi(2)).sqrt();
        if let (Ok(f), Ok(n)) = (tagline(&k.exits[0], &p), tagline(&k.exits[1], &p)) {
            // Metre-sized closed forms: rounding-level agreement (see CLOSED_FORM_TOL_M).
            prop_assert!((f.length - lpf).abs() <= CLOSED_FORM_TOL_M, "{} vs {lpf}", f.length);
            prop_assert!((n.length - lpn).abs() <= CLOSED_FORM_TOL_M, "{} vs {lpn}", n.length);
        }
    }

    /// Paper Eq. 17–18 restored: fixed ship, θ = ψ = 0 (P = D − l z), luff rate θ̇2y, hoist
    /// rate l̇. With A = L_OH + L_MN sinβ2 − L_O2D, Δ = L_OE − L_O2D, e = L_EF (cosβ1, sinβ1):
    ///   L̇_PN = [−θ̇2y A² cos θ2y sin θ2y + (A sin θ2y + l)(A θ̇2y cos θ2y + l̇)] / L_PN  (Eq. 18)
    ///   L̇_PF = [−θ̇2y Δ (Δ cos θ2y + e_x) sin θ2y
    ///           + (Δ sin θ2y − e_z + l)(Δ θ̇2y cos θ2y + l̇)] / L_PF                   (Eq. 17)
    /// The crate's general L̇ = e·(Q̇ − Ṗ) must reduce to both (and L̇_PS = L̇_PN by symmetry).
    #[test]
    fn rates_reproduce_eq_17_18(
        g in geometry_strategy(), luff in -1.2..1.2f64, luff_rate in -1.0..1.0f64,
        l in 0.3..3.0f64, l_dot in -1.0..1.0f64,
    ) {
        let crane = Crane::paper().with_geometry(g).with_order(ChainOrder::Paper);
        let config = CraneConfig::new(0.0, luff).unwrap().with_rates(0.0, 0.0, luff_rate, 0.0).unwrap();
        let k = crane.with_config(config).kinematics(&ShipMotion::at_rest());
        let p = PointMotion {
            position: k.jib_head.position - Vector3::z() * l,
            velocity: k.jib_head.velocity - Vector3::z() * l_dot,
            acceleration: Vector3::zeros(),
        };
        let (c, s) = (luff.cos(), luff.sin());
        let a = g.l_oh() + g.l_mn() * g.beta2().sin() - g.l_o2d();
        let y = g.l_hm() + g.l_mn() * g.beta2().cos();
        let l_pn = (a * a * c * c + y * y + (a * s + l).powi(2)).sqrt();
        let eq18 = (-luff_rate * a * a * c * s + (a * s + l) * (a * luff_rate * c + l_dot)) / l_pn;
        let dl = g.l_oe() - g.l_o2d();
        let (ex, ez) = (g.l_ef() * g.beta1().cos(), g.l_ef() * g.beta1().sin());
        let l_pf = ((dl * c + ex).powi(2) + (dl * s - ez + l).powi(2)).sqrt();
        let eq17 = (-luff_rate * dl * (dl * c + ex) * s
            + (dl * s - ez + l) * (dl * luff_rate * c + l_dot)) / l_pf;
        if let Ok(lines) = taglines(&k.exits, &p) {
            // Rates ≲ 10 m/s from metre-sized terms: rounding-level agreement, 1e-12 m/s.
            prop_assert!((lines[0].length - l_pf).abs() <= CLOSED_FORM_TOL_M);
            prop_assert!((lines[1].length - l_pn).abs() <= CLOSED_FORM_TOL_M);
            prop_assert!((lines[0].rate - eq17).abs() <= 1e-12, "{} vs {eq17}", lines[0].rate);
            prop_assert!((lines[1].rate - eq18).abs() <= 1e-12, "{} vs {eq18}", lines[1].rate);
            prop_assert!((lines[2].rate - eq18).abs() <= 1e-12, "{} vs {eq18}", lines[2].rate);
        }
    }

    /// Ship rotating about y only (θ1x = θ1z = 0), no slew, payload in the crane's x–z plane:
    /// the motion keeps the symmetry plane y = 0, so taglines II and III are mirror images
    /// (equal L, L̇, L̈; directions mirrored in y).
    #[test]
    fn lines_two_and_three_mirror(
        traj in trajectory(), px in -0.5..0.5f64, pz in -1.5..-0.5f64,
        vx in -1.0..1.0f64, vz in -1.0..1.0f64,
    ) {
        let mut ship = traj.ship_at::<f64>(0.0);
        ship.angle.x = 0.0; ship.angle_rate.x = 0.0; ship.angle_acc.x = 0.0;
        ship.angle.z = 0.0; ship.angle_rate.z = 0.0; ship.angle_acc.z = 0.0;
        ship.translation.position.y = 0.0;
        ship.translation.velocity.y = 0.0;
        ship.translation.acceleration.y = 0.0;
        let c = traj.config_at::<f64>(0.0);
        let config = CraneConfig::new(0.0, c.luff()).unwrap()
            .with_rates(0.0, 0.0, c.luff_rate(), c.luff_acc()).unwrap();
        let k = Crane::paper().with_config(config).kinematics(&ship);
        let d = k.jib_head.position;
        let p = PointMotion {
            position: d + Vector3::new(px, 0.0, pz),
            velocity: Vector3::new(vx, 0.0, vz),
            acceleration: Vector3::new(vz, 0.0, vx),
        };
        let l = taglines(&k.exits, &p).unwrap();
        // Mirror images computed through the same operations with y negated: equal to
        // rounding (1e-14 of metre-sized values).
        prop_assert!((l[1].length - l[2].length).abs() <= 1e-14);
        prop_assert!((l[1].rate - l[2].rate).abs() <= 1e-14 * (1.0 + l[1].rate.abs()));
        prop_assert!((l[1].acceleration - l[2].acceleration).abs()
            <= 1e-13 * (1.0 + l[1].acceleration.abs()));
        let m = l[2].direction.component_mul(&Vector3::new(1.0, -1.0, 1.0));
        prop_assert!((l[1].direction - m).amax() <= 1e-14);
    }

    /// f32 and f64 on the same generic body. L and L̇ to 64 ε_f32 of their scale; L̈ is
    /// `(ḋ·ḋ + d·d̈ − L̇²)/L`, whose terms are of size |ḋ|²/L + |d̈|, so that is its scale.
    #[test]
    fn f32_agrees_with_f64(traj in trajectory(), path in payload_path()) {
        let round = |p: Poly| Poly(p.0.map(|c| f64::from(c as f32)));
        let traj = Trajectory { angle: traj.angle.map(round),
            translation: traj.translation.map(round), slew: round(traj.slew),
            luff: round(traj.luff) };
        let k64 = Crane::<f64>::paper().with_config(traj.config_at(0.0)).kinematics(&traj.ship_at(0.0));
        let k32 = Crane::<f32>::paper().with_config(traj.config_at(0.0)).kinematics(&traj.ship_at(0.0));
        // The payload is placed relative to the f64 D, rounded to f32, so both see one state.
        let d0 = k64.jib_head.position.map(|x| f64::from(x as f32));
        let p64 = payload_at(&d0, &path.map(round), 0.0);
        let p32 = PointMotion {
            position: p64.position.map(|x| x as f32),
            velocity: p64.velocity.map(|x| x as f32),
            acceleration: p64.acceleration.map(|x| x as f32),
        };
        let l64 = taglines(&k64.exits, &p64).unwrap();
        let l32: [LineState<f32>; 3] = taglines(&k32.exits, &p32).unwrap();
        for i in 0..3 {
            // Positions of magnitude |p| are rounded to ε|p| in f32, so the length (a
            // difference of such positions) is off by up to F32_REL_TOL·(1 + |p|).
            let sp = 1.0 + p64.position.norm();
            let sv = 1.0 + k64.exits[i].velocity.norm() + p64.velocity.norm();
            prop_assert!((f64::from(l32[i].length) - l64[i].length).abs() <= F32_REL_TOL * sp);
            prop_assert!((f64::from(l32[i].rate) - l64[i].rate).abs()
                <= F32_REL_TOL * sp * sv / l64[i].length);
            let sa = sv * sv / l64[i].length + 1.0 + k64.exits[i].acceleration.norm()
                + p64.acceleration.norm();
            prop_assert!((f64::from(l32[i].acceleration) - l64[i].acceleration).abs()
                <= F32_REL_TOL * sp * sa / l64[i].length);
        }
    }
}

/// A random valid geometry (β1 ≠ 0 and L_OE ≠ L_O2D allowed, unlike Table 1).
fn geometry_strategy() -> impl Strategy<Value = CraneGeometry<f64>> {
    (
        0.5..3.0f64,
        0.3..3.0f64,
        0.0..1.0f64,
        0.1..1.0f64,
        0.0..0.5f64,
        0.0..1.0f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
        vec3(2.0),
    )
        .prop_map(|(d, e, ef, h, hm, mn, b1, b2, base)| {
            CraneGeometry::new(CraneGeometrySpec {
                l_o2d: d,
                l_oe: e,
                l_ef: ef,
                l_oh: h,
                l_hm: hm,
                l_mn: mn,
                beta1: b1,
                beta2: b2,
                base_offset: base,
            })
            .expect("ranges are valid")
        })
}

/// Table 1 (L_OE = L_O2D, β1 = 0): in pure luffing (l̇ = 0) tagline I does not change length
/// (F moves rigidly with D), while taglines II and III do: restored Eq. 17 gives
/// L̇_PF = (l − L_EF sinβ1) l̇ / L_PF = 0; Eq. 18 with A = 0.32 + 0.75 sin 10° − 1.2 gives
/// L̇_PN = −θ̇ A² c s + (A s + l) A θ̇ c) / L_PN = A l θ̇ c / L_PN.
#[test]
fn table1_pure_luffing() {
    let crane = Crane::<f64>::paper();
    let config = CraneConfig::paper().with_rates(0.0, 0.0, 0.1, 0.0).unwrap();
    let k = crane.with_config(config).kinematics(&ShipMotion::at_rest());
    let mut p = k.jib_head;
    p.position -= Vector3::z() * 1.2;
    let l = taglines(&k.exits, &p).unwrap();
    assert!(l[0].rate.abs() <= 1e-16, "{}", l[0].rate);
    let a = 0.32 + 0.75 * 10f64.to_radians().sin() - 1.2; // = −0.74976386674980225
    let c = 45f64.to_radians().cos();
    let expected = a * 1.2 * 0.1 * c / l[1].length;
    assert!(
        (l[1].rate - expected).abs() <= 1e-15,
        "{} vs {expected}",
        l[1].rate
    );
    assert!(l[1].rate < 0.0); // the payload follows D, which swings up towards N: II shortens
}

/// A motion component drawn from ordinary values and the non-finite ones.
fn component() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -5.0..5.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(1e200),
    ]
}

fn point() -> impl Strategy<Value = PointMotion<f64>> {
    proptest::array::uniform9(component()).prop_map(|c| PointMotion {
        position: Vector3::new(c[0], c[1], c[2]),
        velocity: Vector3::new(c[3], c[4], c[5]),
        acceleration: Vector3::new(c[6], c[7], c[8]),
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// `length_and_rate` is `tagline` without direction and L̈: the same length and rate to
    /// rounding (the rate is `d·dv/L` instead of `(d/L)·dv`: 4 ε relative), and the same error
    /// whenever the accelerations play no part (they are ignored here) — except an overflow of
    /// L̈ alone, which only `tagline` computes.
    #[test]
    fn length_and_rate_matches_tagline(exit in point(), payload in point()) {
        let lean = ttas::tagline::length_and_rate(&exit, &payload);
        let still = |m: &PointMotion<f64>| PointMotion { acceleration: Vector3::zeros(), ..*m };
        let full = tagline(&still(&exit), &still(&payload));
        match (lean, full) {
            (Ok((l, r)), Ok(f)) => {
                prop_assert!((l - f.length).abs() <= 4.0 * f64::EPSILON * f.length);
                prop_assert!((r - f.rate).abs() <= 4.0 * f64::EPSILON * (f.rate.abs() + f.length));
            }
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            // L̈ (|dv|², which `length_and_rate` does not form) may overflow alone.
            (Ok(_), Err(ttas::KinematicsError::Overflow { quantity: "acceleration" })) => {}
            (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
        }
    }
}
