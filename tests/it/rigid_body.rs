//! The rigid-body payload (`ttas::swing::RigidBody`): the point-mass limit through the engine,
//! energy and vertical angular momentum, an independent formulation written here (maximal
//! coordinates with a rotation matrix, inertial angular velocity and the rope as a Lagrange
//! multiplier of a 7 × 7 saddle-point system), the quaternion's norm over 10⁶ RK4 steps, a
//! property test of the right-hand side, degenerate inputs, every mode of the loop, and the
//! elastic hoist rope's snaps against the analytic bounce.

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};
use proptest::prelude::*;
use ttas::control::{ConstantPretension, LineDamper, NoControl};
use ttas::crane::{Crane, CraneRig};
use ttas::frames::PointMotion;
use ttas::ode::{Dopri5, OdeSystem, Stepper, Tolerances};
use ttas::payload::Payload;
use ttas::ship::{ShipMotion, ShipMotionSource, SineExcitation};
use ttas::simulation::{
    Actuators, Integrator, LawEvaluation, Plant, Sample, SimConfig, StopReason,
};
use ttas::statics::TensionBounds;
use ttas::swing::{
    unwrap_angle, ElasticRope, HoistProfile, HoistRope, Inertia, PayloadModel, PointMass,
    RigidBody, RigidLoad, RigidState, SwingError, SwingState,
};
use ttas::wind::{DragLoad, MeanWind, Wind, WindLoad, WindProfile};
use ttas::ParamError;

type RigidPlant<S> = Plant<f64, S, RigidBody<f64>, 13, 16>;

/// A 25 kg crate 0.6 × 0.4 × 0.3 m hung 0.2 m above its centre of mass (slightly off the
/// axis), the taglines at three lower corners.
fn crate_load() -> RigidLoad<f64> {
    RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [0.6, 0.4, 0.3]).unwrap(),
    )
    .with_hook(Vector3::new(0.02, -0.01, 0.2))
    .unwrap()
    .with_attachments([
        Vector3::new(0.3, 0.0, -0.15),
        Vector3::new(-0.3, -0.2, -0.15),
        Vector3::new(-0.3, 0.2, -0.15),
    ])
    .unwrap()
}

fn tight() -> Integrator<f64> {
    Integrator::Dopri5 {
        rtol: 1e-12,
        atol: 1e-14,
    }
}

/// The point-mass limit: hook and attachments at the centre of mass, any inertia (the
/// rotation decouples: no moment acts), a spinning box; through the same engine, sine
/// Condition 1, constant tensions, 60 s. Both run Dopri5 at rtol 1e-12 / atol 1e-14, so each
/// is within ~1e-11 rad of its exact solution; the two exact solutions are the same, so the
/// bound 1e-9 rad has two orders of margin (a wrong constraint force or a missing term gives
/// errors of order 1e-3).
#[test]
fn point_mass_limit_matches_point_mass_runs() {
    let ship = SineExcitation::paper_condition(1).unwrap();
    let cfg = SimConfig::paper(60.0)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let rig = CraneRig::new(Crane::paper());
    let hoist = HoistProfile::constant(1.2).unwrap();
    let load = RigidLoad::new(
        Payload::paper(),
        Inertia::from_principal([0.3, 0.5, 0.7]).unwrap(),
    );
    let body = RigidBody::new(load, hoist);
    let rope0 = SwingState::new(0.05, -0.03, 0.0, 0.1);
    let y0 = body.state_from_rope(
        0.0,
        &rope0,
        &UnitQuaternion::from_euler_angles(0.2, -0.1, 0.5),
        &Vector3::new(0.3, 1.0, -0.5),
    );
    let mut rigid: RigidPlant<_> = Plant::with_model(rig, body, ship, y0, &cfg).unwrap();
    let pm = PointMass::new(Payload::paper(), hoist);
    let mut point: Plant<f64, _> = Plant::with_model(rig, pm, ship, rope0, &cfg).unwrap();
    let law = ConstantPretension::per_line([30.0, 20.0, 25.0]).unwrap();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    rigid
        .run(&mut law.clone(), 3000, &mut |s: &Sample<f64>| a.push(*s))
        .unwrap();
    point
        .run(&mut law.clone(), 3000, &mut |s: &Sample<f64>| b.push(*s))
        .unwrap();
    assert_eq!((a.len(), b.len()), (3001, 3001));
    let (mut worst, mut worst_f) = (0.0_f64, 0.0_f64);
    for (p, q) in a.iter().zip(&b) {
        worst = worst.max((p.swing[0] - q.swing[0]).abs());
        worst = worst.max((p.swing[1] - q.swing[1]).abs());
        worst_f = worst_f.max((p.hoist_tension - q.hoist_tension).abs());
        for i in 0..3 {
            assert!((p.lengths[i] - q.lengths[i]).abs() < 1e-9);
        }
    }
    assert!(b.iter().any(|s| s.swing[0].abs() > 0.05), "it swings");
    assert!(worst < 1e-9, "rope angles differ by {worst:e} rad");
    assert!(worst_f < 1e-6, "hoist tensions differ by {worst_f:e} N");
}

/// `m (r − D) × v + R I ω`, the angular momentum about the still jib head.
fn angular_momentum(body: &RigidBody<f64>, y: &RigidState<f64>) -> Vector3<f64> {
    let r = Vector3::new(y[0], y[1], y[2]);
    let v = Vector3::new(y[3], y[4], y[5]);
    let pose = body.pose_of(y, &PointMotion::at_rest(Vector3::zeros()));
    let m = body.load().payload().mass();
    r.cross(&v) * m + pose.attitude * (body.load().inertia().matrix() * pose.angular_velocity)
}

/// Ship still, taglines slack, no drag: the energy and the angular momentum about the
/// vertical through the jib head are conserved (the rope's force passes through D, gravity is
/// vertical) to 1e-9 relative over 60 s. Dopri5 at rtol 1e-12 / atol 1e-14 keeps the local
/// error near 1e-13 per step over ~10⁴–10⁵ steps; the Baumgarte term is zero on the exact
/// solution and holds the constraint drift at the integrator's error, so the drifts stay near
/// 1e-11. A tumbling crate hung off its axis swinging 0.4 rad.
#[test]
fn energy_and_vertical_angular_momentum_are_conserved() {
    let cfg = SimConfig::paper(60.0)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let rig = CraneRig::new(Crane::paper());
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(0.4, 0.2, 0.0, 0.3),
        &UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        &Vector3::new(0.5, 1.5, 2.0),
    );
    let d = rig.kinematics(&ShipMotion::at_rest()).jib_head;
    let mut plant: RigidPlant<_> =
        Plant::with_model(rig, body.clone(), ShipMotion::at_rest(), y0, &cfg).unwrap();
    let e0 = body.energy(&y0, &d);
    let l0 = angular_momentum(&body, &y0).z;
    // The kinetic energy: the state with its position kept and its rates zeroed is at rest.
    let kinetic = |y: &RigidState<f64>| {
        body.energy(y, &d)
            - body.energy(
                &RigidState::from_fn(|i, _| if i < 3 { y[i] } else { 0.0 }),
                &d,
            )
    };
    let (mut de, mut dl, mut ke_max, mut l_max) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut yaw = 0.0;
    for _ in 0..3000 {
        plant.step([0.0; 3]).unwrap();
        let y = plant.state().fixed_rows::<13>(0).into_owned();
        de = de.max((body.energy(&y, &d) - e0).abs());
        dl = dl.max((angular_momentum(&body, &y).z - l0).abs());
        ke_max = ke_max.max(kinetic(&y));
        l_max = l_max.max(angular_momentum(&body, &y).norm());
        yaw = unwrap_angle(yaw, body.pose_of(&y, &d).yaw());
    }
    // Relative to the largest kinetic energy (the potential's zero is arbitrary) and to the
    // angular momentum's largest magnitude.
    assert!(ke_max > 10.0 && l_max > 1.0, "{ke_max} J, {l_max} kg m²/s");
    let (ke0, l_scale) = (ke_max, l_max);
    assert!(de / ke0 < 1e-9, "energy drift {:e}", de / ke0);
    assert!(dl / l_scale < 1e-9, "L_z drift {:e}", dl / l_scale);
    assert!(
        yaw.abs() > 3.0,
        "the crate spins about the vertical: yaw {yaw}"
    );
}

/// The independent formulation: state `[r, v, R (column-major), ω_w]` (inertial position,
/// rotation matrix, inertial angular velocity), Euler's equations in inertial axes
/// `I_w ω̇ + ω × I_w ω = τ` with `I_w = R I Rᵀ`, `Ṙ = [ω]× R`, and the rope as the multiplier
/// `λ` of `φ = (|H − D|² − l²)/2` in the saddle-point system
/// `[M Jᵀ; J 0] [a; λ] = [f; −γ]` (solved by LU), no stabilisation. Nothing is shared with
/// the crate's model but the crane's kinematics (`Crane::kinematics`, the clear path).
struct Maximal {
    crane: Crane<f64>,
    ship: SineExcitation<f64>,
    mass: f64,
    g: f64,
    inertia: Matrix3<f64>,
    hook: Vector3<f64>,
    attachments: [Vector3<f64>; 3],
    tensions: [f64; 3],
    drag: Option<MaximalDrag>,
}

/// Quadratic drag in a steady uniform wind, written out for [`Maximal`]: with the centre of
/// pressure `c_w = R c`, its velocity `v + ω × c_w` and `u = Rᵀ(w − v_cp)`, the body force
/// `½ ρ C_dAₖ |uₖ| uₖ` per body axis, applied at the centre of pressure.
#[derive(Clone, Copy)]
struct MaximalDrag {
    rho: f64,
    areas: Vector3<f64>,
    centre: Vector3<f64>,
    wind: Vector3<f64>,
}

impl Maximal {
    fn parts(y: &SVector<f64, 18>) -> (Vector3<f64>, Vector3<f64>, Matrix3<f64>, Vector3<f64>) {
        (
            Vector3::new(y[0], y[1], y[2]),
            Vector3::new(y[3], y[4], y[5]),
            Matrix3::from_column_slice(&y.as_slice()[6..15]),
            Vector3::new(y[15], y[16], y[17]),
        )
    }

    /// `H − D` and its rate at `t`.
    fn rope(&self, t: f64, y: &SVector<f64, 18>) -> (Vector3<f64>, Vector3<f64>) {
        let d = self.crane.kinematics(&self.ship.ship_motion(t)).jib_head;
        let (r, v, rot, w) = Self::parts(y);
        let h = rot * self.hook;
        (r + h - d.position, v + w.cross(&h) - d.velocity)
    }
}

impl OdeSystem<f64, 18> for Maximal {
    type Error = ();
    fn rhs(&self, t: f64, y: &SVector<f64, 18>, dy: &mut SVector<f64, 18>) -> Result<(), ()> {
        let k = self.crane.kinematics(&self.ship.ship_motion(t));
        let (r, v, rot, w) = Self::parts(y);
        let mut f = Vector3::new(0.0, 0.0, -self.mass * self.g);
        let mut tau = Vector3::zeros();
        for i in 0..3 {
            let arm = rot * self.attachments[i];
            let line = k.exits[i].position - (r + arm);
            let fi = line / line.norm() * self.tensions[i];
            f += fi;
            tau += arm.cross(&fi);
        }
        if let Some(dr) = self.drag {
            let c_w = rot * dr.centre;
            let u = rot.transpose() * (dr.wind - (v + w.cross(&c_w)));
            let f_b = Vector3::new(
                0.5 * dr.rho * dr.areas.x * u.x.abs() * u.x,
                0.5 * dr.rho * dr.areas.y * u.y.abs() * u.y,
                0.5 * dr.rho * dr.areas.z * u.z.abs() * u.z,
            );
            let f_w = rot * f_b;
            f += f_w;
            tau += c_w.cross(&f_w);
        }
        let iw = rot * self.inertia * rot.transpose();
        let h = rot * self.hook;
        let d = k.jib_head;
        let e = r + h - d.position;
        let e_dot = v + w.cross(&h) - d.velocity;
        let j_w = h.cross(&e);
        let gamma = e.dot(&(w.cross(&w.cross(&h)) - d.acceleration)) + e_dot.norm_squared();
        let mut a = SMatrix::<f64, 7, 7>::zeros();
        let mut b = SVector::<f64, 7>::zeros();
        for i in 0..3 {
            a[(i, i)] = self.mass;
            a[(i, 6)] = e[i];
            a[(6, i)] = e[i];
            a[(3 + i, 6)] = j_w[i];
            a[(6, 3 + i)] = j_w[i];
            for j in 0..3 {
                a[(3 + i, 3 + j)] = iw[(i, j)];
            }
        }
        let gyro = w.cross(&(iw * w));
        b.fixed_rows_mut::<3>(0).copy_from(&f);
        b.fixed_rows_mut::<3>(3).copy_from(&(tau - gyro));
        b[6] = -gamma;
        let x = a.lu().solve(&b).ok_or(())?;
        let r_dot = w.cross_matrix() * rot;
        dy.fixed_rows_mut::<3>(0).copy_from(&v);
        dy.fixed_rows_mut::<3>(3).copy_from(&x.fixed_rows::<3>(0));
        dy.fixed_rows_mut::<9>(6).copy_from_slice(r_dot.as_slice());
        dy.fixed_rows_mut::<3>(15).copy_from(&x.fixed_rows::<3>(3));
        Ok(())
    }
}

/// θ, ψ of the rope vector `e` (the definitions of `ttas::swing`, written out again).
fn rope_angles(e: &Vector3<f64>) -> (f64, f64) {
    let u = e / e.norm();
    (u.x.atan2(-u.z), (-u.y).asin())
}

/// The crate's rigid body `body` through the engine against the maximal-coordinate formulation
/// above with the drag `drag` (the body's wind, written out), both integrated by Dopri5 alone
/// (rtol 1e-12, atol 1e-14): sine Condition 1, constant tensions (30, 20, 25) N, 60 s. The
/// largest difference of the rope angles \[rad\], the maximal formulation's constraint drift
/// \[m\] and the largest |θ| of the run.
fn against_maximal(body: RigidBody<f64>, drag: Option<MaximalDrag>) -> (f64, f64, f64) {
    let ship = SineExcitation::paper_condition(1).unwrap();
    let crane = Crane::paper();
    let rig = CraneRig::new(crane);
    let load = *body.load();
    let tensions = [30.0, 20.0, 25.0];
    let attitude = UnitQuaternion::from_euler_angles(0.05, -0.1, 0.4);
    let omega = Vector3::new(0.2, -0.1, 0.5);
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(0.05, -0.03, 0.0, 0.0),
        &attitude,
        &omega,
    );
    let cfg = SimConfig::paper(60.0)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let mut plant: RigidPlant<_> = Plant::with_model(rig, body, ship, y0, &cfg).unwrap();
    let mut samples = Vec::new();
    plant
        .run(
            &mut ConstantPretension::per_line(tensions).unwrap(),
            3000,
            &mut |s: &Sample<f64>| samples.push(*s),
        )
        .unwrap();

    let sys = Maximal {
        crane,
        ship,
        mass: 25.0,
        g: 9.8,
        inertia: load.inertia().matrix(),
        hook: load.hook(),
        attachments: load.attachments(),
        tensions,
        drag,
    };
    let d0 = crane.kinematics(&ship.ship_motion(0.0)).jib_head;
    let rot = attitude.to_rotation_matrix().into_inner();
    let mut y = SVector::<f64, 18>::zeros();
    for i in 0..3 {
        y[i] = y0[i] + d0.position[i];
        y[3 + i] = y0[3 + i] + d0.velocity[i];
    }
    y.fixed_rows_mut::<9>(6).copy_from_slice(rot.as_slice());
    y.fixed_rows_mut::<3>(15).copy_from(&(rot * omega));
    let mut stepper = Dopri5::new(Tolerances::new(1e-12, 1e-14).unwrap());
    let (mut t, mut worst, mut drift) = (0.0, 0.0_f64, 0.0_f64);
    for (k, s) in samples.iter().enumerate() {
        let t_k = k as f64 * 0.02;
        while t < t_k {
            stepper.step(&sys, &mut t, &mut y, t_k).unwrap();
        }
        let (e, _) = sys.rope(t, &y);
        drift = drift.max((e.norm() - 1.2).abs());
        let (theta, psi) = rope_angles(&e);
        worst = worst.max((theta - s.swing[0]).abs().max((psi - s.swing[1]).abs()));
    }
    let swing = samples.iter().map(|s| s.swing[0].abs()).fold(0.0, f64::max);
    (worst, drift, swing)
}

/// The crate with offset hook and attachments against the maximal formulation: the rope
/// angles agree to 1e-9 rad over 60 s (both within ~1e-11 of the exact solution; the
/// unstabilised constraint of the maximal formulation drifts by less than 1e-10 m, checked).
#[test]
fn independent_maximal_coordinates_agree_over_60_s() {
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let (worst, drift, swing) = against_maximal(body, None);
    assert!(swing > 0.05, "it swings");
    assert!(
        drift < 1e-10,
        "maximal formulation's constraint drift {drift:e} m"
    );
    assert!(worst < 1e-9, "rope angles differ by {worst:e} rad");
}

/// The quaternion stays unit to 1e-12 over 10⁶ classical RK4 steps (h = 1 ms, 1000 s) through
/// the engine, of a crate tumbling about its intermediate axis while it swings on its
/// off-centre hook (ship still, no tagline): the engine renormalises the quaternion after each
/// accepted step (`PayloadModel::project`), so `||q| − 1|` is a few rounding errors at every
/// sample (without it the model's restoring term alone holds it below 5e-12, and without that
/// it drifts linearly, to 9e-11). The attitude the model reports is unit to 1e-15.
#[test]
fn quaternion_stays_unit_over_a_million_rk4_steps() {
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(0.3, 0.1, 0.0, 0.0),
        &UnitQuaternion::identity(),
        &Vector3::new(0.05, 4.0, 0.05),
    );
    let cfg = SimConfig::paper(1000.0)
        .unwrap()
        .with_integrator(Integrator::Rk4 { step: 1e-3 })
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let mut plant: RigidPlant<_> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body.clone(),
        ShipMotion::at_rest(),
        y0,
        &cfg,
    )
    .unwrap();
    let (mut worst, mut flips, mut last_sign) = (0.0_f64, 0, 1.0);
    for _ in 0..50_000 {
        plant.step([0.0; 3]).unwrap();
        let y = plant.state();
        let n = (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
        worst = worst.max((n - 1.0).abs());
        if y[11].signum() != last_sign {
            flips += 1;
            last_sign = y[11].signum();
        }
    }
    assert_eq!(plant.steps(), 50_000);
    assert_eq!(plant.report().stats.n_accepted, 1_000_000);
    assert!(flips > 4, "it tumbles: ω_y changed sign {flips} times");
    assert!(worst < 1e-12, "| |q| − 1 | reached {worst:e}");
    let y = plant.state().fixed_rows::<13>(0).into_owned();
    let q = body
        .pose_of(&y, &PointMotion::at_rest(Vector3::zeros()))
        .attitude;
    assert!((q.quaternion().norm() - 1.0).abs() < 1e-15);
}

/// The projection is the renormalisation and nothing else: a quaternion of any norm becomes
/// unit, the rest of the state is untouched, a zero quaternion is left for the right-hand
/// side to report.
#[test]
fn projection_renormalises_the_quaternion_only() {
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let mut y = RigidState::from_fn(|i, _| 0.1 * i as f64 - 0.4);
    let before = y;
    body.project(&mut y);
    let n = y.fixed_rows::<4>(6).norm();
    assert!((n - 1.0).abs() < 1e-15);
    assert!(
        (y.fixed_rows::<4>(6) * before.fixed_rows::<4>(6).norm() - before.fixed_rows::<4>(6))
            .norm()
            < 1e-15
    );
    for i in (0..6).chain(10..13) {
        assert_eq!(y[i].to_bits(), before[i].to_bits());
    }
    let mut zero = RigidState::zeros();
    body.project(&mut zero);
    assert_eq!(zero, RigidState::zeros());
}

/// Degenerate inputs are typed errors or finite results, never a panic or NaN.
#[test]
fn degenerate_inputs_are_typed_errors() {
    let p = Payload::<f64>::paper();
    assert!(matches!(
        Inertia::<f64>::from_principal([0.0, 1.0, 1.0]),
        Err(ParamError::NotPositive {
            field: "inertia",
            ..
        })
    ));
    assert!(matches!(
        Inertia::<f64>::from_principal([-1.0, 1.0, 1.0]),
        Err(ParamError::NotPositive { .. })
    ));
    assert!(matches!(
        Inertia::<f64>::from_principal([1.0, 1.0, 2.5]),
        Err(ParamError::Inconsistent {
            field: "inertia_largest_moment",
            ..
        })
    ));
    // A thin plate, I_z = I_x + I_y exactly, is a body.
    assert!(Inertia::<f64>::from_principal([1.0, 2.0, 3.0]).is_ok());
    assert!(matches!(
        Inertia::<f64>::from_principal([1e-10, 1.0, 1.0]),
        Err(ParamError::NotAbove {
            field: "inertia",
            ..
        })
    ));
    assert!(matches!(
        Inertia::<f64>::from_principal([f64::NAN, 1.0, 1.0]),
        Err(ParamError::NotFinite { .. })
    ));
    assert!(matches!(
        Inertia::<f64>::from_principal([1e16, 1e16, 1e16]),
        Err(ParamError::OutOfRange { .. })
    ));
    assert!(matches!(
        Inertia::<f64>::solid_box(25.0, [0.0, 1.0, 1.0]),
        Err(ParamError::NotPositive { field: "sides", .. })
    ));
    assert!(matches!(
        Inertia::<f64>::solid_cylinder(25.0, 0.5, -1.0),
        Err(ParamError::NotPositive {
            field: "height",
            ..
        })
    ));
    let i = Inertia::from_principal([1.0, 1.0, 1.0]).unwrap();
    let load = RigidLoad::new(p, i);
    assert!(matches!(
        load.with_attachments([
            Vector3::zeros(),
            Vector3::new(0.0, f64::INFINITY, 0.0),
            Vector3::zeros()
        ]),
        Err(ParamError::NotFinite {
            field: "attachment_2.y",
            ..
        })
    ));
    assert!(matches!(
        load.with_hook(Vector3::new(0.0, 0.0, 2e3)),
        Err(ParamError::OutOfRange {
            field: "hook.z",
            ..
        })
    ));

    // Coincident attachment points, and a tiny inertia with every point at the centre of mass:
    // finite derivatives.
    let rig = CraneRig::new(Crane::paper());
    let ship = SineExcitation::paper_condition(2).unwrap();
    let view = rig.view::<true>(&ship.ship_motion(0.3));
    let k = rig.kinematics(&ship.ship_motion(0.3));
    let same = Vector3::new(0.1, 0.1, -0.1);
    for load in [
        crate_load().with_attachments([same; 3]).unwrap(),
        RigidLoad::new(p, Inertia::from_principal([1e-12; 3]).unwrap()),
    ] {
        let body = RigidBody::new(load, HoistProfile::constant(1.2).unwrap());
        let y = body.state_from_rope(
            0.3,
            &SwingState::new(0.2, 0.1, 0.3, -0.2),
            &UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1),
            &Vector3::new(0.1, 0.2, 0.3),
        );
        let mut dy = RigidState::zeros();
        body.derivative(0.3, &y, &view, &[50.0, 40.0, 30.0], &mut dy)
            .unwrap();
        assert!(dy.iter().all(|x| x.is_finite()));
        let out = body.output(0.3, &y, &k, &[50.0, 40.0, 30.0]).unwrap();
        assert!(out.hoist_tension.is_finite() && out.theta_acc.is_finite());
    }

    // A zero quaternion, a non-finite state, an attachment on an exit, the hook on the jib
    // head: typed errors.
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let mut y = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let mut dy = RigidState::zeros();
    let mut zero_q = y;
    zero_q.fixed_rows_mut::<4>(6).fill(0.0);
    assert!(matches!(
        body.check_state(&zero_q),
        Err(ParamError::OutOfRange {
            field: "initial_state",
            ..
        })
    ));
    assert_eq!(
        body.derivative(0.3, &zero_q, &view, &[0.0; 3], &mut dy),
        Err(SwingError::NonFinite { t: 0.3 })
    );
    let mut nan = y;
    nan[11] = f64::NAN;
    assert!(body.check_state(&nan).is_err());
    assert!(body
        .derivative(0.3, &nan, &view, &[0.0; 3], &mut dy)
        .is_err());
    assert!(body.output(0.3, &nan, &k, &[0.0; 3]).is_err());
    let on_jib_head = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let mut at_d = on_jib_head;
    at_d[2] -= at_d[2] + body.load().hook().z; // the hook on D
    at_d[0] = -body.load().hook().x;
    at_d[1] = -body.load().hook().y;
    assert!(matches!(
        body.derivative(0.3, &at_d, &view, &[0.0; 3], &mut dy),
        Err(SwingError::HoistLength { .. })
    ));
    // The first attachment on exit F.
    let a1 = body.load().attachments()[0];
    y[0] = view.exits[0].x - a1.x;
    y[1] = view.exits[0].y - a1.y;
    y[2] = view.exits[0].z - a1.z;
    assert!(matches!(
        body.derivative(0.3, &y, &view, &[10.0; 3], &mut dy),
        Err(SwingError::Kinematics { .. })
    ));
}

/// The rigid body runs through the loop in every mode (winches or ideal, sampled or
/// continuous law, a line damper): each 5 s run finishes with finite samples, and the
/// yaw is reported.
#[test]
fn the_rigid_body_runs_in_every_mode() {
    for actuators in [Actuators::Winch, Actuators::Ideal] {
        for eval in [LawEvaluation::Sampled, LawEvaluation::Continuous] {
            let cfg = SimConfig::paper(5.0)
                .unwrap()
                .with_actuators(actuators)
                .with_law_evaluation(eval);
            let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
            let y0 = body.state_from_rope(
                0.0,
                &SwingState::new(0.05, -0.03, 0.0, 0.0),
                &UnitQuaternion::identity(),
                &Vector3::zeros(),
            );
            let mut plant: RigidPlant<_> = Plant::with_model(
                CraneRig::new(Crane::paper()),
                body,
                SineExcitation::paper_condition(1).unwrap(),
                y0,
                &cfg,
            )
            .unwrap();
            let mut law = LineDamper::new(30.0, 200.0, TensionBounds::actuator_default()).unwrap();
            let mut n = 0;
            let mut finite = true;
            let r = plant
                .run(&mut law, 250, &mut |s: &Sample<f64>| {
                    n += 1;
                    finite &= s.swing.iter().all(|x| x.is_finite()) && s.hoist_tension > 0.0;
                })
                .unwrap();
            assert_eq!(
                (r.stop, n),
                (StopReason::Finished, 251),
                "{actuators:?} {eval:?}"
            );
            assert!(finite);
            let y = plant.state().fixed_rows::<13>(0).into_owned();
            let d = plant.sample().jib_head;
            let pose = plant.model().pose(&y, &PointMotion::at_rest(d)).unwrap();
            assert!(
                pose.yaw().is_finite() && (pose.position - plant.sample().payload).norm() < 1e-12
            );
        }
    }
    // No control: the loop's zero tensions.
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let mut plant: RigidPlant<_> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        SineExcitation::paper_condition(1).unwrap(),
        y0,
        &SimConfig::paper(1.0).unwrap(),
    )
    .unwrap();
    plant
        .run(&mut NoControl, 50, &mut |_: &Sample<f64>| {})
        .unwrap();
    assert!(plant.sample().swing[0].abs() > 1e-4);
}

/// A rigid plant's state saved at 1.3 s, run to 4 s, restored and run again, replays the first
/// run bit for bit (winches, Dopri5, the line damper sampled; the hoist paid out on the way).
#[test]
fn a_saved_rigid_plant_replays_bit_for_bit() {
    let body = RigidBody::new(crate_load(), HoistProfile::linear(1.0, 0.05).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(0.05, -0.03, 0.0, 0.0),
        &UnitQuaternion::identity(),
        &Vector3::new(0.0, 0.0, 0.4),
    );
    let mut plant: RigidPlant<_> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        SineExcitation::paper_condition(1).unwrap(),
        y0,
        &SimConfig::paper(4.0).unwrap(),
    )
    .unwrap();
    let mut law = LineDamper::new(30.0, 200.0, TensionBounds::actuator_default()).unwrap();
    plant.run(&mut law, 65, &mut |_: &Sample<f64>| {}).unwrap();
    let saved = plant.save_state();
    let record = |plant: &mut RigidPlant<_>| {
        let mut law = LineDamper::new(30.0, 200.0, TensionBounds::actuator_default()).unwrap();
        let mut out = Vec::new();
        plant
            .run(&mut law, 135, &mut |s: &Sample<f64>| {
                out.extend(s.swing.iter().chain(&s.tensions).map(|x| x.to_bits()));
            })
            .unwrap();
        (out, *plant.state())
    };
    let first = record(&mut plant);
    plant.restore_state(&saved).unwrap();
    let again = record(&mut plant);
    assert_eq!(first.0, again.0);
    assert_eq!(first.1.map(f64::to_bits), again.1.map(f64::to_bits));
    assert_eq!(first.0.len(), 136 * 7, "the sample at 1.3 s and 135 more");
}

/// `f32` instantiates and agrees with `f64` to single precision.
#[test]
fn f32_right_hand_side_agrees_with_f64() {
    let load32 = RigidLoad::new(
        Payload::<f32>::paper(),
        Inertia::solid_box(25.0_f32, [0.6, 0.4, 0.3]).unwrap(),
    )
    .with_hook(Vector3::new(0.02, -0.01, 0.2))
    .unwrap();
    let body32 = RigidBody::new(load32, HoistProfile::constant(1.2_f32).unwrap());
    let body64 = RigidBody::new(
        RigidLoad::new(
            Payload::paper(),
            Inertia::solid_box(25.0, [0.6, 0.4, 0.3]).unwrap(),
        )
        .with_hook(Vector3::new(
            0.02_f32 as f64,
            -0.01_f32 as f64,
            0.2_f32 as f64,
        ))
        .unwrap(),
        HoistProfile::constant(1.2_f32 as f64).unwrap(),
    );
    let rope = SwingState::new(0.2, 0.1, 0.3, -0.2);
    let y64 = body64.state_from_rope(
        0.0,
        &rope,
        &UnitQuaternion::identity(),
        &Vector3::new(0.1, 0.2, 0.3),
    );
    let y32: RigidState<f32> = y64.map(|x| x as f32);
    let (mut d32, mut d64) = (RigidState::<f32>::zeros(), RigidState::zeros());
    body32
        .derivative(
            0.0,
            &y32,
            &CraneRig::new(Crane::paper()).view::<false>(&ShipMotion::at_rest()),
            &[10.0; 3],
            &mut d32,
        )
        .unwrap();
    body64
        .derivative(
            0.0,
            &y64,
            &CraneRig::new(Crane::paper()).view::<false>(&ShipMotion::at_rest()),
            &[10.0; 3],
            &mut d64,
        )
        .unwrap();
    for i in 0..13 {
        assert!(
            (d32[i] as f64 - d64[i]).abs() < 1e-3 * (1.0 + d64[i].abs()),
            "{i}"
        );
    }
}

/// Floats of every kind: NaN, ±inf, huge, tiny, subnormal, zero, negative.
fn any_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-f64::INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE / 4.0),
        Just(0.0),
        -1e300..1e300_f64,
        -10.0..10.0_f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]
    /// No constructor of the rigid load panics, whatever it is fed; an `Ok` is a valid tensor
    /// (finite inverse, positive diagonal) or rope.
    #[test]
    fn constructors_never_panic(m in prop::array::uniform9(any_float()), p in prop::array::uniform3(any_float()),
                                a in any_float(), b in any_float()) {
        if let Ok(i) = Inertia::new(Matrix3::from_column_slice(&m)) {
            prop_assert!(i.inverse().iter().all(|x| x.is_finite()));
            prop_assert!((0..3).all(|k| i.matrix()[(k, k)] > 0.0));
        }
        let _ = Inertia::from_principal([m[0], m[1], m[2]]);
        let _ = Inertia::solid_box(a, p);
        let _ = Inertia::solid_cylinder(a, b, p[0]);
        let load = RigidLoad::new(Payload::paper(), Inertia::from_principal([1.0, 1.0, 1.0]).unwrap());
        let _ = load.with_hook(Vector3::from(p));
        let _ = load.with_attachments([Vector3::from(p), Vector3::new(a, b, 0.0), Vector3::zeros()]);
        if let Ok(r) = ElasticRope::new(a, b) {
            prop_assert!(r.axial_rigidity() > 0.0 && r.damping() >= 0.0);
        }
        let body = RigidBody::new(load, HoistProfile::constant(1.2).unwrap());
        let _ = body.clone().with_baumgarte(a);
        let _ = body.with_quaternion_gain(b);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// The right-hand side is finite for random valid loads (boxes with rotated principal
    /// axes, points within ±1 m), attitudes, rates and tensions, on or off the constraint; the
    /// output's hoist tension is the one the derivative used (the rope's acceleration along
    /// `n` then meets the constraint).
    #[test]
    fn right_hand_side_is_finite_for_valid_inputs(
        sides in prop::array::uniform3(0.05..3.0_f64),
        mass in 0.5..5000.0_f64,
        axes in prop::array::uniform3(-3.0..3.0_f64),
        hook in prop::array::uniform3(-1.0..1.0_f64),
        a in prop::array::uniform3(prop::array::uniform3(-1.0..1.0_f64)),
        euler in prop::array::uniform3(-3.0..3.0_f64),
        omega in prop::array::uniform3(-5.0..5.0_f64),
        rope in prop::array::uniform3(-0.8..0.8_f64),
        off in -0.05..0.05_f64,
        t in 0.0..20.0_f64,
        tensions in prop::array::uniform3(0.0..500.0_f64),
    ) {
        let i = Inertia::solid_box(mass, sides).unwrap();
        let m = i.matrix();
        let rotated = Inertia::from_principal_axes(
            [m[(0, 0)], m[(1, 1)], m[(2, 2)]],
            &UnitQuaternion::from_euler_angles(axes[0], axes[1], axes[2]),
        ).unwrap();
        let load = RigidLoad::new(Payload::new(mass, 9.8).unwrap(), rotated)
            .with_hook(Vector3::from(hook)).unwrap()
            .with_attachments(a.map(Vector3::from)).unwrap();
        let body = RigidBody::new(load, HoistProfile::constant(1.2).unwrap());
        let mut y = body.state_from_rope(
            t,
            &SwingState::new(rope[0], rope[1], rope[2], -rope[0]),
            &UnitQuaternion::from_euler_angles(euler[0], euler[1], euler[2]),
            &Vector3::from(omega),
        );
        y[2] += off; // off the constraint: Baumgarte pulls it back
        let ship = SineExcitation::paper_condition(3).unwrap().ship_motion(t);
        let rig = CraneRig::new(Crane::paper());
        let mut dy = RigidState::zeros();
        match body.derivative(t, &y, &rig.view::<false>(&ship), &tensions, &mut dy) {
            Ok(()) => prop_assert!(dy.iter().all(|x| x.is_finite())),
            // A box of 3 m sides may reach an exit.
            Err(e) => prop_assert!(matches!(e, SwingError::Kinematics { .. }), "{e:?}"),
        }
        if let Ok(out) = body.output(t, &y, &rig.kinematics(&ship), &tensions) {
            prop_assert!(out.hoist_tension.is_finite() && out.theta_acc.is_finite() && out.psi_acc.is_finite());
            let (f_r, rates) = body.forces(t, &y, &rig.kinematics(&ship), &tensions).unwrap();
            prop_assert_eq!(f_r, out.hoist_tension);
            for (rate, line) in rates.iter().zip(&out.lines) {
                prop_assert!((rate - line.rate).abs() < 1e-9 * (1.0 + rate.abs()));
            }
        }
    }
}

/// The rigid body on an elastic hoist rope, integrated by the crate's driver with the rope's
/// events located (Dopri5 rtol 1e-12 / atol 1e-14, event tolerance 1e-12 s; the driver stops at
/// each slack and snap, where the rope force has a kink, and restarts).
struct Elastic {
    body: RigidBody<f64>,
    view: ttas::crane::CraneView<f64>,
}

impl OdeSystem<f64, 13> for Elastic {
    type Error = SwingError;
    fn rhs(&self, t: f64, y: &RigidState<f64>, dy: &mut RigidState<f64>) -> Result<(), SwingError> {
        self.body.derivative(t, y, &self.view, &[0.0; 3], dy)
    }
}

#[derive(Debug, Default)]
struct Snaps {
    /// `(t, stretch, tension)` where the pull fell through zero.
    slack: Vec<(f64, f64, f64)>,
    /// Times where it rose through zero.
    taut: Vec<f64>,
    /// `(t, tension)` at each snap's peak.
    peaks: Vec<(f64, f64)>,
}

/// Drops the load by `delta` onto the rope (ship still, taglines slack, hook and attachments
/// at the centre of mass) for `duration`; returns the events and the largest energy drift
/// (the rope's strain energy `½ (EA/l) s²` included) relative to the drop's energy `m g δ`.
fn drop_on_elastic_rope(damping: f64, delta: f64, duration: f64) -> (Snaps, f64) {
    use ttas::ode::{integrate, Action, Direction, Event, Observer, Options, Reason};
    let (ea, l) = (1e6, 1.2);
    let load = RigidLoad::new(
        Payload::paper(),
        Inertia::from_principal([0.3, 0.4, 0.5]).unwrap(),
    );
    let rope = ElasticRope::new(ea, damping).unwrap();
    let body = RigidBody::new(load, HoistProfile::constant(l).unwrap())
        .with_hoist_rope(HoistRope::Elastic(rope));
    let ship = ShipMotion::at_rest();
    let view = CraneRig::new(Crane::paper()).view::<true>(&ship);
    let d = CraneRig::new(Crane::paper()).kinematics(&ship).jib_head;
    let sys = Elastic {
        body: body.clone(),
        view,
    };
    let mut y = RigidState::zeros();
    y[2] = -(l - delta);
    y[6] = 1.0;
    y[12] = 0.5; // spinning about the vertical: decoupled from the drop
    let body = &body;
    let force = move |t: f64, y: &RigidState<f64>| body.rope_force(t, y, &view, &[0.0; 3]).unwrap();
    let energy = move |t: f64, y: &RigidState<f64>| {
        let s = force(t, y).stretch.max(0.0);
        body.energy(y, &d) + 0.5 * ea / l * s * s
    };
    struct Obs<'a, F, E> {
        snaps: Snaps,
        force: F,
        energy: E,
        e0: f64,
        drift: f64,
        _b: core::marker::PhantomData<&'a ()>,
    }
    impl<
            F: Fn(f64, &RigidState<f64>) -> ttas::swing::RopeForce<f64>,
            E: Fn(f64, &RigidState<f64>) -> f64,
        > Observer<f64, 13> for Obs<'_, F, E>
    {
        fn event(&mut self, index: usize, t: f64, y: &RigidState<f64>) {
            let f = (self.force)(t, y);
            match index {
                0 if f.stretch_rate > 0.0 => self.snaps.taut.push(t),
                0 => self.snaps.slack.push((t, f.stretch, f.tension)),
                _ => self.snaps.peaks.push((t, f.tension)),
            }
        }
        fn step(&mut self, _info: &ttas::ode::StepInfo<f64>, t: f64, y: &RigidState<f64>) {
            self.drift = self.drift.max(((self.energy)(t, y) - self.e0).abs());
        }
    }
    let mut obs = Obs {
        snaps: Snaps::default(),
        force,
        energy,
        e0: energy(0.0, &y),
        drift: 0.0,
        _b: core::marker::PhantomData,
    };
    let events = (
        Event::new(
            move |t: f64, y: &RigidState<f64>| force(t, y).pull,
            Direction::Both,
            Action::Stop,
        ),
        Event::new(
            move |t: f64, y: &RigidState<f64>| {
                let f = force(t, y);
                if f.pull > 0.0 {
                    f.pull_rate
                } else {
                    1.0
                }
            },
            Direction::Falling,
            Action::Continue,
        ),
    );
    let opts = Options::new()
        .with_event_tolerance(1e-12)
        .unwrap()
        .with_max_steps(10_000_000)
        .unwrap();
    let mut stepper = Dopri5::new(Tolerances::new(1e-12, 1e-14).unwrap());
    let mut t = 0.0;
    loop {
        let out = integrate(
            &mut stepper,
            &sys,
            t,
            &mut y,
            duration,
            &opts,
            &mut obs,
            &events,
        )
        .unwrap();
        t = out.t;
        if matches!(out.reason, Reason::Finished) {
            break;
        }
        stepper.restart();
    }
    let drift = obs.drift / (25.0 * 9.8 * delta);
    (obs.snaps, drift)
}

/// A load dropped 1 cm onto an undamped elastic rope (EA = 1e6 N, l = 1.2 m) bounces: every
/// snap is located where the analysis puts it and peaks at the analytic tension
/// `F = m g + √((m g)² + 2 k m g δ)`, `k = EA/l`; the slack events follow at the stretch's
/// zero with the rope's tension zero, and the energy (with the rope's strain energy) is
/// conserved. Free flight `t_f = √(2δ/g)`, taut phase `τ = (π + 2φ)/ω`, `ω = √(k/m)`,
/// `sin φ = x_s/A`, `x_s = m g/k`, `A = √(x_s² + 2 g δ/ω²)`.
#[test]
fn elastic_rope_snaps_at_the_analytic_times_and_peak_tension() {
    let (m, g, k, delta): (f64, f64, f64, f64) = (25.0, 9.8, 1e6 / 1.2, 0.01);
    let (snaps, drift) = drop_on_elastic_rope(0.0, delta, 0.5);
    let t_f = (2.0 * delta / g).sqrt();
    let w = (k / m).sqrt();
    let x_s = m * g / k;
    let amp = (x_s * x_s + 2.0 * g * delta / (w * w)).sqrt();
    let tau = (std::f64::consts::PI + 2.0 * (x_s / amp).asin()) / w;
    let period = 2.0 * t_f + tau;
    let peak = m * g + ((m * g).powi(2) + 2.0 * k * m * g * delta).sqrt();
    let n = snaps.taut.len();
    assert!(
        n >= 4 && snaps.peaks.len() == n && snaps.slack.len() >= n - 1,
        "{snaps:?}"
    );
    for (i, t) in snaps.taut.iter().enumerate() {
        let expected = t_f + i as f64 * period;
        assert!(
            (t - expected).abs() < 1e-8,
            "snap {i} at {t}, expected {expected}"
        );
    }
    for (i, (t, s, f)) in snaps.slack.iter().enumerate() {
        let expected = t_f + tau + i as f64 * period;
        assert!(
            (t - expected).abs() < 1e-8,
            "slack {i} at {t}, expected {expected}"
        );
        assert!(
            s.abs() < 1e-9 && *f < 1e-3,
            "slack {i}: stretch {s}, tension {f}"
        );
    }
    for (i, (t, f)) in snaps.peaks.iter().enumerate() {
        assert!(
            (f - peak).abs() < 1e-6 * peak,
            "peak {i}: {f} N, expected {peak} N"
        );
        let expected =
            t_f + (std::f64::consts::FRAC_PI_2 + (x_s / amp).asin()) / w + i as f64 * period;
        assert!(
            (t - expected).abs() < 1e-8,
            "peak {i} at {t}, expected {expected}"
        );
    }
    assert!(drift < 1e-8, "energy drift {drift:e} of m g δ");
}

/// With damping the snaps die out: each peak below the last, the rope goes slack before its
/// stretch is gone (the dashpot cannot push), and the tension is never negative.
#[test]
fn damped_elastic_rope_snaps_decay_and_never_push() {
    let (snaps, _) = drop_on_elastic_rope(2000.0, 0.01, 0.5);
    assert!(snaps.peaks.len() >= 2, "{snaps:?}");
    for w in snaps.peaks.windows(2) {
        assert!(w[1].1 < w[0].1, "{snaps:?}");
    }
    for (t, s, f) in &snaps.slack {
        assert!(
            *s > 0.0 && *f < 1e-3,
            "slack at {t}: stretch {s}, tension {f}"
        );
    }
}

/// Through the loop, an elastic rope's slack does not end the run: the load lifted 5 cm above
/// the rope's length falls free, snaps the rope taut and bounces (slack and taut again, several
/// times, EA = 2e5 N and a 200 N s/m dashpot); the run finishes, the hoist tension is zero while
/// slack, peaks above m g and settles towards it.
#[test]
fn an_elastic_rope_goes_slack_and_snaps_through_the_loop_without_stopping() {
    let elastic = HoistRope::Elastic(ElasticRope::new(2e5, 200.0).unwrap());
    let lifted = |body: &RigidBody<f64>| {
        let mut y = body.state_from_rope(
            0.0,
            &SwingState::zeros(),
            &UnitQuaternion::identity(),
            &Vector3::zeros(),
        );
        y[2] += 0.05;
        y
    };
    let run = |rope: Option<HoistRope<f64>>| {
        let mut body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
        if let Some(rope) = rope {
            body = body.with_hoist_rope(rope);
        }
        let y0 = lifted(&body);
        let mut plant: RigidPlant<_> = Plant::with_model(
            CraneRig::new(Crane::paper()),
            body,
            ShipMotion::at_rest(),
            y0,
            &SimConfig::paper(2.0).unwrap(),
        )
        .unwrap();
        let mut f_r = Vec::new();
        let report = plant
            .run(&mut NoControl, 100, &mut |s: &Sample<f64>| {
                f_r.push(s.hoist_tension);
            })
            .unwrap();
        (report.stop, f_r)
    };
    let (stop, f_r) = run(Some(elastic));
    assert_eq!(stop, StopReason::Finished);
    assert_eq!(f_r.len(), 101);
    let mg = 25.0 * 9.81;
    assert_eq!(f_r[0], 0.0, "slack at the start");
    assert!(f_r.iter().all(|f| *f >= 0.0), "a rope never pushes");
    assert!(f_r.iter().any(|f| *f > 1.5 * mg), "the snap: {f_r:?}");
    let first_snap = f_r.iter().position(|f| *f > 0.0).unwrap();
    assert!(
        f_r[first_snap..].contains(&0.0),
        "slack again after the snap: {f_r:?}"
    );
    let last = f_r[f_r.len() - 1];
    assert!(
        (last - mg).abs() < 0.15 * mg,
        "settling towards m g: {last}"
    );
}

/// Through the loop, an elastic rope that stays taut tends to the inextensible one as its
/// rigidity grows: 10 s of sine Condition 1 under constant tensions, the rope angles' largest
/// difference falls about tenfold per tenfold `EA` (the static stretch `m g l/EA` sets it),
/// and is below 1e-4 rad at EA = 1e8 N. The axial mode is damped (ζ ≈ 0.5); Dopri5 at rtol
/// 1e-9.
#[test]
fn a_stiff_elastic_rope_tends_to_the_inextensible_one_through_the_loop() {
    let ship = SineExcitation::paper_condition(1).unwrap();
    let cfg = SimConfig::paper(10.0)
        .unwrap()
        .with_integrator(Integrator::Dopri5 {
            rtol: 1e-9,
            atol: 1e-12,
        })
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let rig = CraneRig::new(Crane::paper());
    let run = |rope: HoistRope<f64>| {
        let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap())
            .with_hoist_rope(rope);
        let mut y0 = body.state_from_rope(
            0.0,
            &SwingState::new(0.05, -0.03, 0.0, 0.0),
            &UnitQuaternion::identity(),
            &Vector3::zeros(),
        );
        if let HoistRope::Elastic(r) = rope {
            // Start at the static stretch along the rope, so the axial mode starts quiet.
            let e = Vector3::new(y0[0], y0[1], y0[2]) + body.load().hook();
            let s = 25.0 * 9.8 * 1.2 / r.axial_rigidity();
            for i in 0..3 {
                y0[i] += e[i] / e.norm() * s;
            }
        }
        let mut plant: RigidPlant<_> = Plant::with_model(rig, body, ship, y0, &cfg).unwrap();
        let mut out = Vec::new();
        plant
            .run(
                &mut ConstantPretension::per_line([30.0, 20.0, 25.0]).unwrap(),
                500,
                &mut |s: &Sample<f64>| out.push(*s),
            )
            .unwrap();
        out
    };
    let stiff = run(HoistRope::Inextensible);
    let worst = |ea: f64| {
        let c = 2.0 * 0.5 * (ea / 1.2 * 25.0_f64).sqrt();
        let elastic = run(HoistRope::Elastic(ElasticRope::new(ea, c).unwrap()));
        assert_eq!(elastic.len(), stiff.len());
        elastic
            .iter()
            .zip(&stiff)
            .map(|(a, b)| {
                (a.swing[0] - b.swing[0])
                    .abs()
                    .max((a.swing[1] - b.swing[1]).abs())
            })
            .fold(0.0, f64::max)
    };
    let (e7, e8) = (worst(1e7), worst(1e8));
    assert!(e8 < 1e-4, "{e8:e}");
    assert!(e8 < e7 / 5.0 && e8 > e7 / 20.0, "{e7:e} → {e8:e}");
}

// ---- Wind on the rigid load -------------------------------------------------------------

/// A steady wind of `speed` towards `direction`, uniform in height, with the still-water level
/// far below the crane (every body point in the wind), on drag areas `areas` with the centre
/// of pressure at `centre`.
fn steady_wind(
    speed: f64,
    direction: f64,
    areas: Vector3<f64>,
    centre: Vector3<f64>,
) -> WindLoad<f64> {
    let mean = MeanWind::new(speed, direction, WindProfile::uniform()).unwrap();
    let wind = Wind::steady(mean).with_sea_level(-100.0).unwrap();
    WindLoad::new(wind, DragLoad::new(areas, centre).unwrap())
}

/// A load with its hook at the centre of mass (the rope exerts no moment), level.
fn hooked_at_centre() -> RigidBody<f64> {
    let load = RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [1.2, 0.3, 0.3]).unwrap(),
    );
    RigidBody::new(load, HoistProfile::constant(1.2).unwrap())
}

fn rhs(body: &RigidBody<f64>, y: &RigidState<f64>) -> RigidState<f64> {
    let view = CraneRig::new(Crane::paper()).view::<false>(&ShipMotion::at_rest());
    let mut dy = RigidState::zeros();
    body.derivative(0.0, y, &view, &[0.0; 3], &mut dy).unwrap();
    dy
}

/// No drag (zero areas, any wind) and a calm wind on a load at rest are the equations without
/// wind bit for bit; through the engine, a 10 s run with zero drag areas repeats the run
/// without wind sample for sample.
#[test]
fn zero_wind_is_bit_for_bit_no_wind() {
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let no_drag = body.clone().with_wind(steady_wind(
        20.0,
        0.4,
        Vector3::zeros(),
        Vector3::new(0.1, 0.0, 0.0),
    ));
    let calm = body.clone().with_wind(WindLoad::new(
        Wind::steady(MeanWind::calm()),
        DragLoad::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.0)).unwrap(),
    ));
    let at_rest = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let bits = |v: RigidState<f64>| v.map(f64::to_bits);
    assert_eq!(bits(rhs(&calm, &at_rest)), bits(rhs(&body, &at_rest)));
    let moving = body.state_from_rope(
        0.0,
        &SwingState::new(0.2, -0.1, 0.3, 0.2),
        &UnitQuaternion::from_euler_angles(0.2, -0.3, 1.1),
        &Vector3::new(0.4, -0.7, 1.3),
    );
    assert_eq!(bits(rhs(&no_drag, &moving)), bits(rhs(&body, &moving)));
    // ... and a calm wind damps a moving load (still air is not no air)
    assert_ne!(bits(rhs(&calm, &moving)), bits(rhs(&body, &moving)));

    let cfg = SimConfig::paper(10.0).unwrap();
    let run = |b: RigidBody<f64>| {
        let ship = SineExcitation::paper_condition(2).unwrap();
        let mut plant: RigidPlant<_> =
            Plant::with_model(CraneRig::new(Crane::paper()), b, ship, moving, &cfg).unwrap();
        let mut out = Vec::new();
        plant
            .run(&mut LineDamper::paper(), 500, &mut |s: &Sample<f64>| {
                out.push((s.swing.map(f64::to_bits), s.hoist_tension.to_bits()));
            })
            .unwrap();
        (out, *plant.state())
    };
    let (a, ya) = run(body);
    let (b, yb) = run(no_drag);
    assert_eq!(a.len(), 501);
    assert!(a == b && ya.map(f64::to_bits) == yb.map(f64::to_bits));
}

/// A steady wind leans the load: with the hook and the centre of pressure at the centre of
/// mass and the load level at the wind's heading, the drag is `F = ½ ρ C_dA_x W²` along the
/// wind, and the rope hangs along `F − m g z0` (hand statics: `tan(lean) = F/(m g)`). The
/// right-hand side vanishes there (to 1e-12) and not 0.01 rad beside it.
#[test]
fn steady_wind_leans_the_load_by_atan_drag_over_weight() {
    let (w, beta, a_x) = (15.0, 0.7, 0.36);
    let body = hooked_at_centre().with_wind(steady_wind(
        w,
        beta,
        Vector3::new(a_x, 1.2, 1.2),
        Vector3::zeros(),
    ));
    let f = 0.5 * 1.226 * a_x * w * w;
    let mg = 25.0 * 9.8;
    let lean = (f / mg).atan();
    assert!(lean > 0.1, "a visible lean: {lean}");
    // the rope's direction u ∝ (F cos β, F sin β, −m g): θ = atan2(u_x, −u_z), ψ = asin(−u_y)
    let u = Vector3::new(f * beta.cos(), f * beta.sin(), -mg).normalize();
    let (theta, psi) = (u.x.atan2(-u.z), (-u.y).asin());
    assert!((u.z.acos() - (core::f64::consts::PI - lean)).abs() < 1e-12);
    let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), beta);
    let state = |th: f64, ps: f64| {
        body.state_from_rope(
            0.0,
            &SwingState::new(th, ps, 0.0, 0.0),
            &yawed,
            &Vector3::zeros(),
        )
    };
    let dy = rhs(&body, &state(theta, psi));
    assert!(dy.norm() < 1e-12, "{:e}", dy.norm());
    let off = rhs(&body, &state(theta + 0.01, psi));
    assert!(off.norm() > 1e-2, "{:e}", off.norm());
}

/// A slender load (long along body x, the centre of pressure `d` = 0.4 m along +x)
/// weathervanes: hand statics give the yaw moment `M_z = −½ ρ C_dA_y d W² |sin δ| sin δ` at a
/// yaw `δ` off the wind (the rope, through the centre of mass, adds none), so `ω̇_z = M_z/I_zz`
/// at rest; the heading with the centre of pressure downwind (`δ = 0`) is an equilibrium
/// (right-hand side zero at the leaning state), stable: through the engine, 60 s from
/// `δ = 0.6` rad the yaw swings about the wind's heading; from `δ = π − 0.02` (centre of
/// pressure upwind, the unstable equilibrium) it turns away by more than 1 rad.
#[test]
fn a_slender_load_weathervanes_centre_of_pressure_downwind() {
    let (w, beta, d) = (12.0, -0.4, 0.4);
    let areas = Vector3::new(0.09, 0.36, 0.36);
    let body = hooked_at_centre().with_wind(steady_wind(w, beta, areas, Vector3::new(d, 0.0, 0.0)));
    let i_zz = body.load().inertia().matrix()[(2, 2)];
    let yaw_q = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a);
    for delta in [0.5_f64, -1.2, 2.0] {
        let y = body.state_from_rope(
            0.0,
            &SwingState::zeros(),
            &yaw_q(beta + delta),
            &Vector3::zeros(),
        );
        let dy = rhs(&body, &y);
        let m_z = -0.5 * 1.226 * areas.y * d * w * w * delta.sin().abs() * delta.sin();
        assert!(
            (dy[12] - m_z / i_zz).abs() < 1e-12 * (m_z / i_zz).abs(),
            "{delta}: {}",
            dy[12]
        );
        assert!(dy[12] * delta.sin() < 0.0, "turns back towards the wind");
        assert!(dy[10].abs() < 1e-12 && dy[11].abs() < 1e-12);
    }
    // the equilibrium: drag along body x, the rope along F − m g z0
    let f = 0.5 * 1.226 * areas.x * w * w;
    let u = Vector3::new(f * beta.cos(), f * beta.sin(), -25.0 * 9.8).normalize();
    let rope = SwingState::new(u.x.atan2(-u.z), (-u.y).asin(), 0.0, 0.0);
    let eq = body.state_from_rope(0.0, &rope, &yaw_q(beta), &Vector3::zeros());
    assert!(rhs(&body, &eq).norm() < 1e-12);

    let run = |delta: f64| {
        let y0 = body.state_from_rope(0.0, &rope, &yaw_q(beta + delta), &Vector3::zeros());
        let cfg = SimConfig::paper(60.0)
            .unwrap()
            .with_actuators(Actuators::Ideal);
        let mut plant: RigidPlant<_> = Plant::with_model(
            CraneRig::new(Crane::paper()),
            body.clone(),
            ShipMotion::at_rest(),
            y0,
            &cfg,
        )
        .unwrap();
        let (mut yaws, mut prev) = (Vec::new(), beta + delta);
        for _ in 0..3000 {
            plant.step([0.0; 3]).unwrap();
            let q = plant.state().fixed_rows::<13>(0).into_owned();
            let pose = plant
                .model()
                .pose(&q, &PointMotion::at_rest(Vector3::zeros()))
                .unwrap();
            prev = unwrap_angle(prev, pose.yaw());
            yaws.push(prev - beta);
        }
        yaws
    };
    let stable = run(0.6);
    let (lo, hi) = stable
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        lo < -0.1 && hi < 0.6 + 1e-3,
        "swings about the wind: [{lo}, {hi}]"
    );
    let pi = core::f64::consts::PI;
    let unstable = run(pi - 0.02);
    let away = unstable.iter().map(|x| (x - pi).abs()).fold(0.0, f64::max);
    assert!(away > 1.0, "leaves the upwind heading: {away}");
}

/// The wind-driven rigid body against the maximal formulation with the drag written out: a
/// crate with offset hook, attachments and centre of pressure in a 12 m/s wind at 0.6 rad,
/// 60 s, the rope angles within 1e-9 rad.
#[test]
fn independent_maximal_coordinates_with_drag_agree_over_60_s() {
    let (areas, centre) = (
        Vector3::new(0.18, 0.24, 0.36),
        Vector3::new(0.1, -0.05, 0.08),
    );
    let (w, beta) = (12.0, 0.6);
    let body = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap())
        .with_wind(steady_wind(w, beta, areas, centre));
    let drag = MaximalDrag {
        rho: 1.226,
        areas,
        centre,
        wind: Vector3::new(w * beta.cos(), w * beta.sin(), 0.0),
    };
    let (worst, drift, swing) = against_maximal(body, Some(drag));
    assert!(swing > 0.05, "it swings");
    assert!(drift < 1e-10, "constraint drift {drift:e} m");
    assert!(worst < 1e-9, "rope angles differ by {worst:e} rad");
}

/// The engine's report locates an elastic rope's snaps: the load of the analytic bounce above
/// (dropped 1 cm onto an undamped rope, EA = 1e6 N, l = 1.2 m) through the loop (Dopri5 at
/// rtol 1e-12, ideal actuators, no tagline tension, 0.5 s): every snap and slack counted, the
/// first snap at `t_f = √(2δ/g)` and the largest snap peak at the analytic tension
/// `m g + √((m g)² + 2 k m g δ)` (1e-6 relative, the finite-difference rate's and the
/// integrator's error) at one of the analytic peak times, both within 1e-8 s.
#[test]
fn the_report_counts_snaps_and_their_peak_tension() {
    let (m, g, ea, l, delta): (f64, f64, f64, f64, f64) = (25.0, 9.8, 1e6, 1.2, 0.01);
    let k = ea / l;
    let load = RigidLoad::new(
        Payload::paper(),
        Inertia::from_principal([0.3, 0.4, 0.5]).unwrap(),
    );
    let body = RigidBody::new(load, HoistProfile::constant(l).unwrap())
        .with_hoist_rope(HoistRope::Elastic(ElasticRope::new(ea, 0.0).unwrap()));
    let mut y0 = RigidState::zeros();
    y0[2] = -(l - delta);
    y0[6] = 1.0;
    y0[12] = 0.5;
    let duration = 0.5;
    let cfg = SimConfig::paper(duration)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_actuators(Actuators::Ideal);
    let mut plant: RigidPlant<_> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        ShipMotion::at_rest(),
        y0,
        &cfg,
    )
    .unwrap();
    let report = plant
        .run(&mut NoControl, 25, &mut |_: &Sample<f64>| {})
        .unwrap();
    assert_eq!(report.stop, StopReason::Finished);

    let t_f = (2.0 * delta / g).sqrt();
    let w = (k / m).sqrt();
    let x_s = m * g / k;
    let amp = (x_s * x_s + 2.0 * g * delta / (w * w)).sqrt();
    let phi = (x_s / amp).asin();
    let tau = (std::f64::consts::PI + 2.0 * phi) / w;
    let period = 2.0 * t_f + tau;
    let peak = m * g + ((m * g).powi(2) + 2.0 * k * m * g * delta).sqrt();
    let snaps = (0..100)
        .filter(|i| t_f + *i as f64 * period < duration)
        .count() as u64;
    let slacks = (0..100)
        .filter(|i| t_f + tau + *i as f64 * period < duration)
        .count() as u64;
    assert!(snaps >= 4);
    assert_eq!((report.snap_events, report.slack_events), (snaps, slacks));
    let first = report.first_snap.expect("a snap");
    assert!(
        (first - t_f).abs() < 1e-8,
        "first snap at {first}, expected {t_f}"
    );
    let (t_peak, f_peak) = report.max_snap_tension.expect("a snap peak");
    assert!(
        (f_peak - peak).abs() < 1e-6 * peak,
        "{f_peak} N, expected {peak} N"
    );
    let i = ((t_peak - t_f) / period).round();
    let expected = t_f + (std::f64::consts::FRAC_PI_2 + phi) / w + i * period;
    assert!(
        (t_peak - expected).abs() < 1e-8,
        "peak at {t_peak}, expected {expected}"
    );

    // An inextensible rope has neither snaps nor peaks in its report.
    let stiff = RigidBody::new(crate_load(), HoistProfile::constant(1.2).unwrap());
    let y = stiff.state_from_rope(
        0.0,
        &SwingState::new(0.1, 0.0, 0.0, 0.0),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let mut plant: RigidPlant<_> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        stiff,
        ShipMotion::at_rest(),
        y,
        &SimConfig::paper(1.0).unwrap(),
    )
    .unwrap();
    let r = plant
        .run(&mut NoControl, 50, &mut |_: &Sample<f64>| {})
        .unwrap();
    assert_eq!(
        (
            r.snap_events,
            r.slack_events,
            r.first_snap,
            r.max_snap_tension
        ),
        (0, 0, None, None)
    );
}
