//! Independent check of the θ/ψ swing equations against a Cartesian formulation.
//!
//! The Cartesian model integrates the payload position `P` and velocity `Ṗ` in inertial
//! coordinates with the rope as an exact constraint force: from `r = P − D`, `r·r = l²` twice
//! differentiated, `F_R = m (r·a_free + ṙ·ṙ − l l̈ − l̇²) / l`, where `a_free` is the payload's
//! acceleration relative to D without the rope. It shares nothing with the θ/ψ derivation
//! (no angles, no projection on e_θ, e_ψ): only the crane kinematics (verified separately
//! against finite differences in `tests/it/frames.rs`) and the tagline directions.

use nalgebra::{SVector, Vector3};
use ttas::crane::Crane;
use ttas::crane::CraneConfig;
use ttas::frames::PointMotion;
use ttas::ode::OdeSystem;
use ttas::payload::Payload;
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::swing::{HoistProfile, SwingModel, SwingState, SwingSystem};
use ttas::tagline::taglines;

/// The Cartesian model: state `[P, Ṗ]`.
struct Cartesian<S> {
    crane: Crane<f64>,
    config: CraneConfig<f64>,
    ship: S,
    hoist: HoistProfile<f64>,
    mass: f64,
    g: f64,
    law: TensionLawKind,
}

#[derive(Clone, Copy)]
enum TensionLawKind {
    Constant([f64; 3]),
    /// `T_i = T0 + c L̇_i`, evaluated continuously from the model's own state.
    Damper {
        t0: f64,
        c: f64,
    },
}

impl TensionLawKind {
    fn tensions(&self, rates: [f64; 3]) -> [f64; 3] {
        match *self {
            TensionLawKind::Constant(t) => t,
            TensionLawKind::Damper { t0, c } => rates.map(|r| (t0 + c * r).max(0.0)),
        }
    }
}

impl<S: ShipMotionSource<f64>> Cartesian<S> {
    fn forces(&self, t: f64, y: &SVector<f64, 6>) -> (SVector<f64, 6>, f64) {
        let k = self
            .crane
            .with_config(self.config)
            .kinematics(&self.ship.ship_motion(t));
        let p = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let [l, l_dot, l_dd] = self.hoist.at(t);
        let payload = PointMotion {
            position: p,
            velocity: v,
            acceleration: Vector3::zeros(),
        };
        let lines = taglines(&k.exits, &payload).unwrap();
        let tens = self
            .law
            .tensions([lines[0].rate, lines[1].rate, lines[2].rate]);
        let f: Vector3<f64> = (0..3).map(|i| lines[i].direction * tens[i]).sum();
        let a_free = f / self.mass - Vector3::z() * self.g - k.jib_head.acceleration;
        let r = p - k.jib_head.position;
        let rd = v - k.jib_head.velocity;
        // Use the actual |r| (not l) so that constraint drift does not bias F_R.
        let rn = r.norm();
        let f_r = self.mass * (r.dot(&a_free) + rd.dot(&rd) - l * l_dd - l_dot * l_dot) / rn;
        let acc = a_free + k.jib_head.acceleration - r / rn * (f_r / self.mass);
        (
            SVector::<f64, 6>::from_column_slice(&[v.x, v.y, v.z, acc.x, acc.y, acc.z]),
            f_r,
        )
    }
}

fn rk4<const N: usize>(
    f: &dyn Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = f(t, y);
    let k2 = f(t + h / 2.0, &(y + k1 * (h / 2.0)));
    let k3 = f(t + h / 2.0, &(y + k2 * (h / 2.0)));
    let k4 = f(t + h, &(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// Angles of the rope from the Cartesian state: u = (P − D)/|P − D| = [sθcψ, −sψ, −cθcψ].
fn angles(p: Vector3<f64>, d: Vector3<f64>) -> (f64, f64) {
    let u = (p - d).normalize();
    ((u.x).atan2(-u.z), (-u.y).asin())
}

/// The θ/ψ model with the same damper law evaluated continuously from its own state.
struct AngleDamper<S> {
    model: SwingModel<f64, S>,
    law: TensionLawKind,
}

impl<S: ShipMotionSource<f64>> AngleDamper<S> {
    fn tensions(&self, t: f64, y: &SwingState<f64>) -> [f64; 3] {
        let out = self.model.evaluate(t, y, &[0.0; 3]).unwrap();
        self.law
            .tensions([out.lines[0].rate, out.lines[1].rate, out.lines[2].rate])
    }
}

fn compare(condition: u8, l: f64, law: TensionLawKind, theta0: f64, psi0: f64) -> (f64, f64) {
    compare_with(
        condition,
        HoistProfile::constant(l).unwrap(),
        law,
        theta0,
        psi0,
        60.0,
    )
}

fn compare_with(
    condition: u8,
    hoist: HoistProfile<f64>,
    law: TensionLawKind,
    theta0: f64,
    psi0: f64,
    duration: f64,
) -> (f64, f64) {
    let ship = SineExcitation::<f64>::paper_condition(condition).unwrap();
    let l = hoist.at(0.0)[0];
    let l_dot = hoist.at(0.0)[1];
    let crane = Crane::paper();
    let config = CraneConfig::paper();
    let model = SwingModel::new(crane.with_config(config), Payload::paper(), hoist, ship);
    let ang = AngleDamper { model, law };
    let cart = Cartesian {
        crane,
        config,
        ship,
        hoist,
        mass: 25.0,
        g: 9.8,
        law,
    };
    let mut q = SwingState::new(theta0, psi0, 0.0, 0.0);
    let d0 = crane
        .with_config(config)
        .kinematics(&ship.ship_motion(0.0))
        .jib_head;
    let p0 = ttas::swing::payload_motion(&d0, [theta0, psi0, 0.0, 0.0], [l, l_dot, 0.0]);
    let mut y = SVector::<f64, 6>::from_column_slice(&[
        p0.position.x,
        p0.position.y,
        p0.position.z,
        p0.velocity.x,
        p0.velocity.y,
        p0.velocity.z,
    ]);
    let h = 1e-3;
    let f_ang = |t: f64, q: &SwingState<f64>| {
        let sys = SwingSystem {
            model: ang.model.clone(),
            tensions: ang.tensions(t, q),
        };
        let mut d = SwingState::zeros();
        sys.rhs(t, q, &mut d).unwrap();
        d
    };
    let f_cart = |t: f64, y: &SVector<f64, 6>| cart.forces(t, y).0;
    let (mut max_angle, mut max_force) = (0.0f64, 0.0f64);
    let steps = (duration / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        q = rk4(&f_ang, t, &q, h);
        y = rk4(&f_cart, t, &y, h);
        if (k + 1) % 100 == 0 {
            let t1 = t + h;
            let d = crane
                .with_config(config)
                .kinematics(&ship.ship_motion(t1))
                .jib_head;
            let (th, ps) = angles(Vector3::new(y[0], y[1], y[2]), d.position);
            max_angle = max_angle.max((th - q[0]).abs()).max((ps - q[1]).abs());
            let fr_ang = ang
                .model
                .evaluate(t1, &q, &ang.tensions(t1, &q))
                .unwrap()
                .hoist_tension;
            let fr_cart = cart.forces(t1, &y).1;
            max_force = max_force.max((fr_ang - fr_cart).abs());
        }
    }
    eprintln!(
        "condition {condition}, l0 = {l}, {duration} s: max |Δθ|,|Δψ| = {max_angle:.2e} rad, \
         max |ΔF_R| = {max_force:.2e} N"
    );
    (max_angle, max_force)
}

// Tolerances: both models are integrated with classical RK4 at h = 1 ms over 60 s; the swing
// frequencies are ≤ 4.1 rad/s (l = 0.6 m), so the per-step truncation (ωh)⁵/120 ≈ 1e-14 and the
// accumulated global error stays ~1e-10 rad; 1e-8 rad / 1e-6 N (the figures) leave
// margin for round-off over 60 000 steps without being wide enough to hide a wrong term (a
// missing Coriolis or 2 l̇/l term produces errors of order 1e-3 rad).
#[test]
fn cartesian_agrees_constant_tensions_all_conditions() {
    for condition in 1..=3 {
        for l in [0.6, 1.2, 1.8] {
            let (da, df) = compare(
                condition,
                l,
                TensionLawKind::Constant([20.0, 15.0, 12.0]),
                0.0,
                0.0,
            );
            assert!(
                da < 1e-8,
                "condition {condition}, l = {l}: angle error {da:e}"
            );
            assert!(
                df < 1e-6,
                "condition {condition}, l = {l}: F_R error {df:e}"
            );
        }
    }
}

#[test]
fn cartesian_agrees_damper_law_from_swing() {
    for condition in 1..=3 {
        let (da, df) = compare(
            condition,
            1.2,
            TensionLawKind::Damper { t0: 20.0, c: 100.0 },
            5f64.to_radians(),
            3f64.to_radians(),
        );
        assert!(da < 1e-8, "condition {condition}: angle error {da:e}");
        assert!(df < 1e-6, "condition {condition}: F_R error {df:e}");
    }
}

#[test]
fn cartesian_agrees_while_hoisting() {
    // Hoisting at 0.2 m/s from 1.8 m for 5 s (to 0.8 m) and lowering from 0.8 m: the −2 l̇/l
    // terms of the θ/ψ equations against the Cartesian constraint with l(t), l̇, l̈.
    for (l0, rate) in [(1.8, -0.2), (0.8, 0.2)] {
        for condition in 1..=3 {
            let hoist = HoistProfile::linear(l0, rate).unwrap();
            let (da, df) = compare_with(
                condition,
                hoist,
                TensionLawKind::Constant([20.0, 15.0, 12.0]),
                3f64.to_radians(),
                -2f64.to_radians(),
                5.0,
            );
            assert!(
                da < 1e-8,
                "condition {condition}, rate {rate}: angle error {da:e}"
            );
            assert!(
                df < 1e-6,
                "condition {condition}, rate {rate}: F_R error {df:e}"
            );
        }
    }
    // And a smooth transfer 1.8 → 0.6 m over 4 s (l̈ ≠ 0).
    let hoist = HoistProfile::smooth(1.8, 0.6, 0.5, 4.0).unwrap();
    let (da, df) = compare_with(
        1,
        hoist,
        TensionLawKind::Damper { t0: 20.0, c: 100.0 },
        0.0,
        0.0,
        5.0,
    );
    assert!(da < 1e-8 && df < 1e-6, "smooth hoist: {da:e} rad, {df:e} N");
}
