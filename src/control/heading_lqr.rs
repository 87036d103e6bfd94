//! The LQR heading law ([`HeadingLqr`]): holds a rigid load's yaw at a setpoint (tracking a
//! slow change of it) and damps its swing and tilt with the three taglines, by discrete LQR
//! state feedback on the crate's own rigid-body dynamics linearised about the held pose
//! ([`crate::statics::RigidHold`], `docs/statics.md` §7). It stands beside the
//! channel-by-channel [`super::HeadingTracking`] (the plant description's `kind = "heading"`);
//! it is the heading study's law (`kind = "heading_lqr"`, below, "Measured").
//!
//! A rigid load on the hoist rope has six degrees of freedom (the rope takes the force along
//! it: five remain, a two-axis swing of the hook, the yaw and two tilts on the sling), and the
//! three tensions act on all of them through one coupled, nearly singular map: a law that
//! designs each channel apart (a yaw PID, a swing PD, a damped-least-squares allocation) lets
//! the others go (measured: such a law lost the yaw in the irregular sea and slackened the
//! hoist, `docs/reproduction.md`, "The heading study"). This law designs them together:
//!
//! ```text
//! held pose  P* = RigidHold at R(ψ_set, τ*), τ* = argmin_τ |T_s(R(ψ_set, τ)) − T0 1|
//!            (Gauss–Newton over the tilt, the ship at rest): the centre r*, the hook H*, the
//!            tensions T*; turned about the vertical through H* to the moving reference ψ_ref
//! model      z = [r − D, v − Ḋ, q, ω, T] (13 + 3), the RigidBody equations (inextensible
//!            rope, no wind, ship at rest) with the winch lag Ṫ = (u − T)/τ, one sample of
//!            RK4 (4 substeps) → z⁺ = Φ(z, u); A, B = ∂Φ/∂z, ∂Φ/∂u at (z*, T*) (central
//!            differences); ι⁺ = ι + T_s (ψ − ψ_ref)
//! cost       Σ_k ξ_kᵀ Q ξ_k + Δu_kᵀ R Δu_k,   ξ = [z − z*, ι],   Q = Cᵀ W C (+ the tensions'
//!            and the integral's weights), C the outputs' rows (hook x, y; yaw; tilt; their
//!            rates), W by Bryson's rule, R = I/σ_T² + a aᵀ/σ_h²,  a = Eᵀh at the held pose
//!            (the hoist tension a command takes away)
//! gain       K = (R + BᵀPB)⁻¹ BᵀPA,  P the discrete Riccati equation's solution
//!            (structure-preserving doubling)
//! feedfwd    F_D = −(B_cᵀ W B_c)⁻¹B_cᵀ W E_D on the jib head's horizontal acceleration D̈
//!            and F_Q likewise on the exits' offsets from their places at rest (B_c, E: the
//!            continuous accelerations m v̇, I ω̇ per tension and per disturbance; W weighs
//!            the yaw moment first, then the tilt moments, then the force)
//! command    u = T* − K ξ̂ + F_D D̈ + F_Q ΔQ,   ξ̂ = ξ carried across the loop latency
//!            through A, B and the commands in flight ([`HeadingLqr::with_latency`])
//! ```
//!
//! The gain is designed once, at the first sample with a pose (the rope length measured
//! there), about the held pose at the setpoint, and again after [`HeadingLqr::set_setpoint`]
//! changes it. `ψ_ref` moves to the setpoint at most at the setpoint rate (from the measured
//! yaw at the first sample); the reference state is the held pose turned to `ψ_ref` (turning
//! at its rate). At the held pose, at rest, with no error, the law commands the statics'
//! tensions `T*`. The first sample's state error is faded out over [`START_RAMP_S`] (the load
//! is not jerked from wherever it hangs into the held pose).
//!
//! Saturation: each line clamped into its bounds, then the correction scaled by the largest
//! `λ ∈ [0, 1]` that keeps the hoist at its floor (the guard `F_R ≥ fraction·m̂ g` and the
//! hard floor's fraction of [`AllocationSettings`], the model's dynamic hoist tension
//! `F_R = m̂ (g z0 + D̈)·h + m̂ |v⊥|²/l − m̂ l̈ − (E T)·h`, `h` up the rope); the integral
//! runs on, bounded (anti-windup). That `F_R` is the point mass's, quasi-static: the rigid
//! load's rotation and the elastic hoist's stretch are not in it, and in the study's sea the
//! hoist fell up to 8 N below the law's prediction at its floor (measured: 67.8 N against
//! 73.5 N, with the lines' tensions where the law had commanded them). So the study's 0.3 m g
//! is held with the guard at the crate's default 0.35 m g (the margin 12 N); the rigid body's
//! instantaneous constraint force, tried in its place, swings with the load's rotation at the
//! elastic rope's 9 Hz and let the hoist fall to 2 N.
//!
//! **The integrals.** Only the yaw error is integrated: the hook's horizontal offset is not
//! (the law had both). The lines' common pull moves the hook little and mostly loads the
//! hoist; the offset's integrals drove it through that weak map, two closed-loop modes of the
//! common pull were as slow as 44 s and 27 s (`|z|` = 0.99955, 0.99926 per sample, the
//! eigenvectors the three tensions together), and in the sea the correction kept the hoist at
//! its floor with the correction scaled to a third. The feedforwards carry the ship's motion;
//! a steady offset (the mean wind's push) is part of the held pose's lean, not of the swing.
//! Without them the slowest closed-loop mode is 1.22 s (`|z|` = 0.98372).
//!
//! Without a pose ([`Measurement::pose`] `None`: a point mass, or a sensor suite without a
//! load IMU) the law does not guess: it commands its pretension, clamped into the bounds, and
//! reports [`CommandLimit::Fallback`]; so it does where the statics cannot hold the setpoint
//! or the design fails (coincident attachment points, a line too short, a non-finite input).
//!
//! **What the geometry allows.** With three taut lines the held pose's moment balance fixes
//! the tensions for each tilt, so the lines' net horizontal pull, and with it a steady rope
//! angle, cannot be made zero as well (the only pose with a vertical rope has every tension
//! zero, except where `G` is singular and the yaw is then not held): the held rope angle is
//! part of the measured swing. The tuning ([`LqrWeights`]) trades the yaw's hold for
//! the swing's damping; the study measures both.
//!
//! **Measured** (the heading study's scenario, `cli/scenarios/rigid_heading.toml`, 60 s,
//! perfect sensing, over t ≥ 10 s, `sigma_position` 10 mm, the guard 0.35 m g;
//! `docs/reproduction.md`, "The heading study"): in the irregular sea with the 10 m/s gusty
//! wind at the load no slack episode, the tensions within [5, 95.3] N, the hoist at least
//! 77.2 N (0.3 m g = 73.5 N), the yaw within 6.9° of the setpoint (the load left alone turns
//! round and round), ψ reduced 79 % from rest, the trajectory extent 65–67 %, the swing about
//! the runs' means θ 17–26 %, ψ 37–86 %. The feedforwards' residuals weighed alike (1 N,
//! 1 N m) let the yaw stray about twice as far (7.2° against 3.3° with the wind not reaching
//! the load). A heavier hoist weight holds the yaw better (σ_h = 5 N) but lets the hoist fall
//! to 42.5 N as a released 5° swing meets the soft start (`tests/closed_loop/heading.rs`). The
//! yaw's ±0.5° is out of reach in this sea: the correction is clamped (lines at 5 N) or scaled
//! back at the hoist floor on many samples, and in still water with the same wind the yaw holds
//! within 0.15° (the swing within 0.002°): the ship's motion through the moving exits is what
//! moves it.
//!
//! **With sensors** the law carries its state across the loop latency itself
//! ([`HeadingLqr::with_latency`], the commands in flight through `A`, `B`), on the estimate at
//! the sample's instant (the plant description sets
//! [`Sensing::with_forecast`](crate::simulation::Sensing::with_forecast) off for it): the
//! sensed pipeline's own forecast is the point mass's, and on it the law lost the load within
//! 2 s at 60 ms. With the typical suite and load IMU at 60 ms, the hook's offset and velocity
//! out of the cost (their estimate, the swing filter's rope angles, destabilised the loop),
//! the study measured the yaw within 8.2–9.2° over its four sensed runs (from rest and from a
//! released swing, with and without a heading outage), the tensions within [5, 132.1] N, the
//! hoist down to 5.2–28.7 N (below its floor: the guard's point-mass prediction on the sensed
//! pose does not hold it), the swing about the means reduced about 60 %.
//!
//! Sources: the statics of a rigid body (J. L. Meriam, L. G. Kraige, *Engineering Mechanics:
//! Statics*, Wiley, ch. 3); discrete LQR, the integral augmentation and Bryson's rule (G. F.
//! Franklin, J. D. Powell, M. Workman, *Digital Control of Dynamic Systems*, 3rd ed., ch. 9);
//! the doubling algorithm (E. K.-W. Chu, H.-Y. Fan, W.-W. Lin, "A structure-preserving
//! doubling algorithm for continuous-time algebraic Riccati equations", Linear Algebra Appl.
//! 396 (2005) 55–80, in its discrete form); Gauss–Newton (J. Nocedal, S. J. Wright,
//! *Numerical Optimization*, Springer, 2nd ed., §10.3).

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector2, Vector3};

use crate::crane::CraneView;
use crate::swing::{PayloadModel, RigidBody};

use super::heading::{plant_with, share, FIRST_STEPS, LATER_STEPS, START_RAMP_S};
use super::{AllocationSettings, CommandLimit, Measurement, TensionLaw};
use crate::scalar::{lit, Scalar};
use crate::statics::{HeldPose, RigidHold};
use crate::swing::{unwrap_angle, Pose, RigidLoad};
use crate::validate::{check, ParamError};

/// The design's state: the rigid body's 13 (relative to the jib head), the three line
/// tensions, the integral of the yaw error.
const N: usize = 17;
/// The rigid body's and the lines' part of it.
const NZ: usize = 16;
/// The outputs the cost weighs: hook x, y; yaw; tilt x, y; hook velocity x, y; yaw rate;
/// tilt rates x, y.
const NO: usize = 10;
/// The yaw integral's bound \[rad s\] (anti-windup).
const INTEGRAL_CAP_RAD_S: f64 = 0.05;
/// The mass estimate's relative change that has the gain designed again.
const REDESIGN_MASS_SHARE: f64 = 0.05;
/// RK4 substeps of the design's one-sample flow map.
const SUBSTEPS: usize = 4;
/// Doubling steps of the Riccati solve (quadratic convergence: 2^40 samples is far beyond any
/// mode's time constant).
const DOUBLING_STEPS: usize = 40;
/// Largest loop latency the law predicts across \[samples\].
pub const MAX_LQR_LATENCY_SAMPLES: usize = 16;

/// The design's weights (Bryson's rule: the cost is `Σ (o_i/σ_i)²` over the weighed outputs,
/// `Σ (ΔT_i/σ_T)²` over the commands), each a standard deviation `σ` the law accepts for
/// its output: the hook's horizontal offset `σ_p` \[m\], the yaw `σ_ψ` \[rad\], the tilt
/// (the body z axis's horizontal share) `σ_t`, the hook's horizontal velocity `σ_v` \[m/s\],
/// the yaw and tilt rates `σ_ω` \[rad/s\], the integral of the yaw error `σ_iψ` \[rad s\],
/// the command and the lines' tension deviations `σ_T` \[N\], and the hoist's share of a
/// command `σ_h` \[N\]: `Δu` is also weighed by `((Eᵀh)·Δu / σ_h)²`, the hoist tension it
/// takes away at the held pose (the lines' common pull along the rope, which moves the hook
/// little and would otherwise be spent freely against the hoist floor). A smaller `σ` weighs
/// its output more. Valid by construction: every `σ` in (0, 1e6].
///
/// [`LqrWeights::default`] is the tuning of the heading study's sea (the module docs).
///
/// # Example
/// ```
/// use ttas::control::LqrWeights;
/// let w = LqrWeights::<f64>::default().with_yaw(0.005)?;
/// assert_eq!(w.yaw(), 0.005);
/// assert!(LqrWeights::<f64>::default().with_hoist(0.0).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqrWeights<T: Scalar> {
    position: T,
    yaw: T,
    tilt: T,
    velocity: T,
    rate: T,
    yaw_integral: T,
    command: T,
    hoist: T,
}

impl<T: Scalar> Default for LqrWeights<T> {
    /// `σ_p` 2 mm, `σ_ψ` 0.01 rad, `σ_t` 0.005, `σ_v` 0.02 m/s, `σ_ω` 0.05 rad/s,
    /// `σ_iψ` 0.002 rad s, `σ_T` 10 N, `σ_h` 20 N (the tensions' weight was `10⁻³/σ_T²` in
    /// an earlier tuning: their common pull then decayed slowly).
    fn default() -> Self {
        Self {
            position: lit(0.002),
            yaw: lit(0.01),
            tilt: lit(0.005),
            velocity: lit(0.02),
            rate: lit(0.05),
            yaw_integral: lit(0.002),
            command: lit(10.0),
            hoist: lit(20.0),
        }
    }
}

/// Largest accepted weight `σ`.
const MAX_SIGMA: f64 = 1e6;

macro_rules! sigma {
    ($($(#[$doc:meta])* $with:ident, $get:ident, $name:literal;)*) => {
        impl<T: Scalar> LqrWeights<T> {
            $(
                $(#[$doc])*
                ///
                /// # Errors
                #[doc = concat!("[`ParamError`] naming `", $name, "` (not in (0, 1e6]).")]
                pub fn $with(mut self, sigma: T) -> Result<Self, ParamError> {
                    check::positive($name, sigma)?;
                    self.$get = check::in_range($name, sigma, 0.0, MAX_SIGMA)?;
                    Ok(self)
                }
                #[doc = concat!("`", $name, "`.")]
                #[must_use]
                pub fn $get(&self) -> T {
                    self.$get
                }
            )*
        }
    };
}

sigma! {
    /// With the hook's horizontal offset's `σ_p` \[m\].
    with_position, position, "sigma_position";
    /// With the yaw's `σ_ψ` \[rad\].
    with_yaw, yaw, "sigma_yaw";
    /// With the tilt's `σ_t` (the body z axis's horizontal share).
    with_tilt, tilt, "sigma_tilt";
    /// With the hook's horizontal velocity's `σ_v` \[m/s\].
    with_velocity, velocity, "sigma_velocity";
    /// With the yaw and tilt rates' `σ_ω` \[rad/s\].
    with_rate, rate, "sigma_rate";
    /// With the yaw error integral's `σ_iψ` \[rad s\].
    with_yaw_integral, yaw_integral, "sigma_yaw_integral";
    /// With the command's and the lines' tension deviations' `σ_T` \[N\].
    with_command, command, "sigma_command";
    /// With the hoist's share of a command `σ_h` \[N\].
    with_hoist, hoist, "sigma_hoist";
}

/// The feedforwards' residual weights: the disturbance's force on the centre of mass left
/// uncancelled is weighed by `1/σ_F²` (\[N\]), its moments about the tilt axes by `1/σ_Mt²`
/// and about the vertical by `1/σ_Mz²` (\[N m\]). Measured in the heading study's sea
/// (perfect sensing, the study's tuning): with the three weighed alike (1 N, 1 N m) the yaw
/// left the setpoint by up to 7.2°, with these by 3.3° (θ about the mean 0.88° → 1.09°).
const FEEDFORWARD_SIGMA_FORCE: f64 = 10.0;
const FEEDFORWARD_SIGMA_TILT: f64 = 1.0;
const FEEDFORWARD_SIGMA_YAW: f64 = 0.1;

/// The gain and the discrete model it was designed on.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Design<T: Scalar> {
    gain: SMatrix<T, 3, N>,
    /// The ship's feedforward: tension deviations per jib-head acceleration \[N s²/m\].
    feedforward: Matrix3<T>,
    /// The exits' feedforward: tension deviations per exit offset from its place at rest
    /// \[N/m\].
    exit_feedforward: SMatrix<T, 3, 9>,
    /// The mass it was designed for \[kg\].
    mass: T,
    /// The exits' offsets from the jib head at rest.
    exits_rest: [Vector3<T>; 3],
    a: SMatrix<T, N, N>,
    b: SMatrix<T, N, 3>,
}

/// The outputs the cost weighs, at rigid state `y` (relative to the jib head).
fn outputs<T: Scalar>(load: &RigidLoad<T>, y: &SVector<T, 13>) -> SVector<T, NO> {
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y[6], y[7], y[8], y[9]));
    let rot = q.to_rotation_matrix().into_inner();
    let r = Vector3::new(y[0], y[1], y[2]);
    let v = Vector3::new(y[3], y[4], y[5]);
    let w = rot * Vector3::new(y[10], y[11], y[12]);
    let arm = rot * load.hook();
    let hook = r + arm;
    let hv = v + w.cross(&arm);
    let x = rot * Vector3::x();
    let mut o = SVector::<T, NO>::zeros();
    o[0] = hook.x;
    o[1] = hook.y;
    o[2] = x.y.atan2(x.x);
    o[3] = rot[(0, 2)];
    o[4] = rot[(1, 2)];
    o[5] = hv.x;
    o[6] = hv.y;
    o[7] = w.z;
    o[8] = w.x;
    o[9] = w.y;
    o
}

/// One sample of the design model from `z = [y, T]` with the command `u` held: the rigid
/// body (the law's model: the crate's `RigidBody` on an inextensible rope, no wind, the ship
/// at rest) under the winch lag `Ṫ = (u − T)/τ`, RK4 over [`SUBSTEPS`].
fn flow<T: Scalar>(
    body: &RigidBody<T>,
    view: &CraneView<T>,
    z: &SVector<T, NZ>,
    u: &Vector3<T>,
    ts: T,
    tau: T,
) -> Option<SVector<T, NZ>> {
    let t0 = Vector3::new(z[13], z[14], z[15]);
    let tension = |s: T| -> Vector3<T> {
        if tau > T::zero() {
            u + (t0 - u) * (-s / tau).exp()
        } else {
            *u
        }
    };
    let mut y: SVector<T, 13> = z.fixed_rows::<13>(0).into_owned();
    let h = ts / lit::<T>(SUBSTEPS as f64);
    let half = lit::<T>(0.5);
    let f = |s: T, y: &SVector<T, 13>| -> Option<SVector<T, 13>> {
        let t = tension(s);
        let mut dy = SVector::<T, 13>::zeros();
        body.derivative(T::zero(), y, view, &[t.x, t.y, t.z], &mut dy)
            .ok()?;
        Some(dy)
    };
    for k in 0..SUBSTEPS {
        let s = h * lit::<T>(k as f64);
        let k1 = f(s, &y)?;
        let k2 = f(s + h * half, &(y + k1 * (h * half)))?;
        let k3 = f(s + h * half, &(y + k2 * (h * half)))?;
        let k4 = f(s + h, &(y + k3 * h))?;
        y += (k1 + k2 * lit::<T>(2.0) + k3 * lit::<T>(2.0) + k4) * (h / lit::<T>(6.0));
    }
    let t1 = tension(ts);
    let mut out = SVector::<T, NZ>::zeros();
    out.fixed_rows_mut::<13>(0).copy_from(&y);
    out[13] = t1.x;
    out[14] = t1.y;
    out[15] = t1.z;
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// The discrete LQR gain about the held state `y_star` with the held tensions `t_star`.
#[allow(clippy::too_many_arguments)]
fn design<T: Scalar>(
    load: &RigidLoad<T>,
    length: T,
    view: &CraneView<T>,
    y_star: &SVector<T, 13>,
    t_star: &Vector3<T>,
    ts: T,
    tau: T,
    weights: &LqrWeights<T>,
) -> Option<Design<T>> {
    let hoist = crate::swing::HoistProfile::constant(length).ok()?;
    let body = RigidBody::new(*load, hoist);
    let mut z0 = SVector::<T, NZ>::zeros();
    z0.fixed_rows_mut::<13>(0).copy_from(y_star);
    z0[13] = t_star.x;
    z0[14] = t_star.y;
    z0[15] = t_star.z;
    let eps = T::default_epsilon().sqrt();
    // Central differences of the flow map.
    let mut a = SMatrix::<T, N, N>::zeros();
    let mut b = SMatrix::<T, N, 3>::zeros();
    for j in 0..NZ {
        let scale = if j >= 13 {
            t_star[j - 13].abs() + T::one()
        } else {
            T::one()
        };
        let d = eps * scale;
        let mut zp = z0;
        zp[j] += d;
        let mut zm = z0;
        zm[j] -= d;
        let col = (flow(&body, view, &zp, t_star, ts, tau)?
            - flow(&body, view, &zm, t_star, ts, tau)?)
            / (d + d);
        a.fixed_view_mut::<NZ, 1>(0, j).copy_from(&col);
    }
    for j in 0..3 {
        let d = eps * (t_star[j].abs() + T::one());
        let mut up = *t_star;
        up[j] += d;
        let mut um = *t_star;
        um[j] -= d;
        let col = (flow(&body, view, &z0, &up, ts, tau)? - flow(&body, view, &z0, &um, ts, tau)?)
            / (d + d);
        b.fixed_view_mut::<NZ, 1>(0, j).copy_from(&col);
    }
    // The outputs' rows.
    let mut c = SMatrix::<T, NO, 13>::zeros();
    for j in 0..13 {
        let mut yp = *y_star;
        yp[j] += eps;
        let mut ym = *y_star;
        ym[j] -= eps;
        let col = (outputs(load, &yp) - outputs(load, &ym)) / (eps + eps);
        c.set_column(j, &col);
    }
    // The yaw integral: ι_{k+1} = ι_k + ts (ψ − ψ_ref).
    for j in 0..13 {
        a[(NZ, j)] = c[(2, j)] * ts;
    }
    a[(NZ, NZ)] = T::one();
    let inv2 = |s: T| T::one() / (s * s);
    let w = weights;
    let wo = SVector::<T, NO>::from_column_slice(&[
        inv2(w.position),
        inv2(w.position),
        inv2(w.yaw),
        inv2(w.tilt),
        inv2(w.tilt),
        inv2(w.velocity),
        inv2(w.velocity),
        inv2(w.rate),
        inv2(w.rate),
        inv2(w.rate),
    ]);
    let qy = c.transpose() * SMatrix::<T, NO, NO>::from_diagonal(&wo) * c;
    let mut q = SMatrix::<T, N, N>::zeros();
    q.fixed_view_mut::<13, 13>(0, 0).copy_from(&qy);
    let reg = qy.trace() * lit::<T>(1e-9);
    for i in 0..13 {
        q[(i, i)] += reg;
    }
    for i in 13..NZ {
        q[(i, i)] = inv2(w.command);
    }
    q[(NZ, NZ)] = inv2(w.yaw_integral);
    // The command's weight: each line's own, and the hoist tension the lines take away at the
    // held pose, `(Eᵀh)·Δu` (`E` the lines' directions, `h` up the rope).
    let rot_star = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        y_star[6], y_star[7], y_star[8], y_star[9],
    ))
    .to_rotation_matrix()
    .into_inner();
    let centre = Vector3::new(y_star[0], y_star[1], y_star[2]);
    let hook = centre + rot_star * load.hook();
    let up = -hook / hook.norm();
    let mut along = Vector3::<T>::zeros();
    for i in 0..3 {
        let line = view.exits[i] - (centre + rot_star * load.attachments()[i]);
        along[i] = (line / line.norm()).dot(&up);
    }
    let r = SMatrix::<T, 3, 3>::identity() * inv2(w.command)
        + along * along.transpose() * inv2(w.hoist);
    let r_inv = r.try_inverse()?;
    // Structure-preserving doubling for P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA.
    let mut ak = a;
    let mut gk = b * r_inv * b.transpose();
    let mut hk = q;
    let id = SMatrix::<T, N, N>::identity();
    for _ in 0..DOUBLING_STEPS {
        let wk = (id + gk * hk).try_inverse()?;
        let a_next = ak * wk * ak;
        let g_next = gk + ak * wk * gk * ak.transpose();
        let h_next = hk + ak.transpose() * hk * wk * ak;
        let change = (h_next - hk).norm() / h_next.norm();
        ak = a_next;
        gk = (g_next + g_next.transpose()) * lit::<T>(0.5);
        hk = (h_next + h_next.transpose()) * lit::<T>(0.5);
        if !(change.is_finite()) {
            return None;
        }
        if change < lit(1e-12) {
            break;
        }
    }
    let p = hk;
    // The feedforward: the tensions whose accelerations (of the centre of mass, weighed by
    // the mass, and of the attitude, by the inertia) best cancel those of a jib-head
    // acceleration, in least squares.
    let rates = |view: &CraneView<T>, t: &Vector3<T>| -> Option<SVector<T, 6>> {
        let mut dy = SVector::<T, 13>::zeros();
        body.derivative(T::zero(), y_star, view, &[t.x, t.y, t.z], &mut dy)
            .ok()?;
        let mass = load.payload().mass();
        let inertia = load.inertia().matrix();
        let wdot = inertia * Vector3::new(dy[10], dy[11], dy[12]);
        Some(SVector::<T, 6>::from_column_slice(&[
            dy[3] * mass,
            dy[4] * mass,
            dy[5] * mass,
            wdot.x,
            wdot.y,
            wdot.z,
        ]))
    };
    let mut bc = SMatrix::<T, 6, 3>::zeros();
    let mut ec = SMatrix::<T, 6, 3>::zeros();
    for j in 0..3 {
        let d = eps * (t_star[j].abs() + T::one());
        let mut up = *t_star;
        up[j] += d;
        let mut um = *t_star;
        um[j] -= d;
        bc.set_column(j, &((rates(view, &up)? - rates(view, &um)?) / (d + d)));
        let mut vp = *view;
        if j == 2 {
            // The vertical is the hoist rope's: no feedforward.
            continue;
        }
        vp.jib_head.acceleration[j] += eps;
        let mut vm = *view;
        vm.jib_head.acceleration[j] -= eps;
        ec.set_column(
            j,
            &((rates(&vp, t_star)? - rates(&vm, t_star)?) / (eps + eps)),
        );
    }
    let mut eq = SMatrix::<T, 6, 9>::zeros();
    for i in 0..3 {
        for j in 0..3 {
            let mut vp = *view;
            vp.exits[i][j] += eps;
            let mut vm = *view;
            vm.exits[i][j] -= eps;
            eq.set_column(
                3 * i + j,
                &((rates(&vp, t_star)? - rates(&vm, t_star)?) / (eps + eps)),
            );
        }
    }
    // Weighted least squares: the force rows by `1/σ_F²`, the tilt moments by `1/σ_Mt²`, the
    // yaw moment by `1/σ_Mz²` (the yaw first: with equal weights the moments were spent for
    // the force the lines can hardly make, and the yaw took the ship's motion).
    let fw = |s: f64| lit::<T>(1.0 / (s * s));
    let (f, t, z) = (
        fw(FEEDFORWARD_SIGMA_FORCE),
        fw(FEEDFORWARD_SIGMA_TILT),
        fw(FEEDFORWARD_SIGMA_YAW),
    );
    let wm =
        SMatrix::<T, 6, 6>::from_diagonal(&SVector::<T, 6>::from_column_slice(&[f, f, f, t, t, z]));
    let pinv = (bc.transpose() * wm * bc).try_inverse()? * bc.transpose() * wm;
    let feedforward = -(pinv * ec);
    let exit_feedforward = -(pinv * eq);
    let gain = (r + b.transpose() * p * b).try_inverse()? * b.transpose() * p * a;
    (gain.iter().all(|x| x.is_finite()) && feedforward.iter().all(|x| x.is_finite())).then_some(
        Design {
            gain,
            feedforward,
            exit_feedforward,
            mass: load.payload().mass(),
            exits_rest: view.exits,
            a,
            b,
        },
    )
}

/// The LQR heading law for a rigid load (see the module docs (`src/control/heading_lqr.rs`)).
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::control::{AllocationSettings, CommandLimit, HeadingLqr, Measurement, TensionLaw};
/// use ttas::{payload::Payload, swing::{Inertia, RigidLoad}};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [2.0, 0.2, 0.2])?)
///     .with_hook(Vector3::new(0.0, 0.0, 0.6))?
///     .with_attachments([Vector3::new(1.0, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0),
///                        Vector3::new(0.0, 0.1, 0.0)])?;
/// let mut law = HeadingLqr::new(AllocationSettings::paper(), &load, 0.2, 0.02)?
///     .with_setpoint(0.2)?;
/// // No pose measured: the law says so and holds its pretension.
/// assert_eq!(law.command(&Measurement::at_rest(1.2)), [20.0; 3]);
/// assert_eq!(law.last_limit(), CommandLimit::Fallback);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingLqr<T: Scalar> {
    settings: AllocationSettings<T>,
    hook: Vector3<T>,
    attachments: [Vector3<T>; 3],
    load: RigidLoad<T>,
    actuator_lag: T,
    latency: usize,
    weights: LqrWeights<T>,
    hold: RigidHold<T>,
    /// `I_z` about the vertical through the hook at a level attitude \[kg m²\].
    yaw_inertia: T,
    /// The setpoint's largest rate \[rad/s\].
    max_rate: T,
    sample_period: T,
    setpoint: T,
    memory: Memory<T>,
    limit: CommandLimit,
}

/// What the law keeps between samples.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Memory<T: Scalar> {
    /// The moving reference `ψ_ref` (unwrapped) \[rad\].
    reference: Option<T>,
    /// The last measured yaw, unwrapped \[rad\].
    yaw: Option<T>,
    /// The held tilt `τ*` \[rad\].
    tilt: Vector2<T>,
    /// Whether `tilt` has been searched for (the first sample searches to convergence).
    searched: bool,
    /// The integral of the yaw error \[rad s\].
    integral: T,
    /// The last sample's held pose.
    held: Option<HeldPose<T>>,
    /// The gain (designed at the first sample) and the held pose at the setpoint it was
    /// designed about.
    design: Option<Design<T>>,
    target: Option<HeldPose<T>>,
    /// The first sample's state error and the samples since (the soft start).
    start: Option<SVector<T, N>>,
    samples: u32,
    /// The last commands (a ring), the next slot and how many were issued.
    pending: [Vector3<T>; MAX_LQR_LATENCY_SAMPLES],
    next: usize,
    issued: u32,
}

impl<T: Scalar> Memory<T> {
    fn new() -> Self {
        Self {
            reference: None,
            yaw: None,
            tilt: Vector2::zeros(),
            searched: false,
            integral: T::zero(),
            held: None,
            design: None,
            target: None,
            start: None,
            samples: 0,
            pending: [Vector3::zeros(); MAX_LQR_LATENCY_SAMPLES],
            next: 0,
            issued: 0,
        }
    }
}

impl<T: Scalar> HeadingLqr<T> {
    /// The law with the allocation `settings` (the law's plant: mass, crane, bounds, the hoist
    /// guard and floor, the pretension `T0` the holding search aims at), the law's model of the
    /// load `load` (its hook, attachment points and inertia; the mass is the settings'), the
    /// setpoint's largest rate `max_rate` \[rad/s\] and the controller's sample period
    /// `sample_period` > 0 \[s\]. The setpoint is 0 (see [`HeadingLqr::with_setpoint`]); the
    /// design's weights are [`LqrWeights::default`] (see [`HeadingLqr::with_weights`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `sample_period`, `yaw_rate_max` (not in (0, 10] rad/s) or the
    /// load's points.
    pub fn new(
        settings: AllocationSettings<T>,
        load: &RigidLoad<T>,
        max_rate: T,
        sample_period: T,
    ) -> Result<Self, ParamError> {
        check::positive("sample_period", sample_period)?;
        check::positive("yaw_rate_max", max_rate)?;
        let max_rate = check::in_range("yaw_rate_max", max_rate, 0.0, 10.0)?;
        let (hook, attachments) = (load.hook(), load.attachments());
        let hold = RigidHold::new(*settings.plant().payload(), hook, attachments)?;
        let mass = settings.plant().payload().mass();
        let yaw_inertia =
            load.inertia().matrix()[(2, 2)] + mass * (hook.x * hook.x + hook.y * hook.y);
        let load = RigidLoad::new(*settings.plant().payload(), *load.inertia())
            .with_hook(hook)?
            .with_attachments(attachments)?;
        Ok(Self {
            settings,
            hook,
            attachments,
            load,
            actuator_lag: lit(0.1),
            latency: 0,
            weights: LqrWeights::default(),
            hold,
            yaw_inertia,
            max_rate,
            sample_period,
            setpoint: T::zero(),
            memory: Memory::new(),
            limit: CommandLimit::None,
        })
    }

    /// The same law with the yaw setpoint `yaw` \[rad\] (any finite angle within ±100 rad: the
    /// reference turns to it the short or the long way as the number says).
    ///
    /// # Errors
    /// [`ParamError`] naming `yaw_setpoint`.
    pub fn with_setpoint(mut self, yaw: T) -> Result<Self, ParamError> {
        self.set_setpoint(yaw)?;
        Ok(self)
    }

    /// Changes the yaw setpoint \[rad\] during a run: the reference moves to it at most at the
    /// gains' `max_rate`.
    ///
    /// # Errors
    /// [`ParamError`] naming `yaw_setpoint` (the law unchanged).
    pub fn set_setpoint(&mut self, yaw: T) -> Result<(), ParamError> {
        let yaw = check::in_range("yaw_setpoint", yaw, -100.0, 100.0)?;
        if yaw != self.setpoint {
            // The gain is designed again about the new setpoint's held pose.
            self.memory.design = None;
            self.memory.target = None;
        }
        self.setpoint = yaw;
        Ok(())
    }

    /// The same law with the winches' time constant `tau` \[s\] (0: ideal actuators; the
    /// default is the paper's 0.1 s) in its design model.
    ///
    /// # Errors
    /// [`ParamError`] naming `actuator_lag` (negative, not finite, above 10 s).
    pub fn with_actuator_lag(mut self, tau: T) -> Result<Self, ParamError> {
        self.actuator_lag = check::in_range("actuator_lag", tau, 0.0, 10.0)?;
        self.memory.design = None;
        Ok(self)
    }

    /// The same law predicting its state across a loop latency of `samples` controller
    /// samples (through its design model and the commands in flight; 0, the default, for a
    /// measurement that is already forecast to the instant the command acts, as the crate's
    /// sensed loop's is).
    ///
    /// # Errors
    /// [`ParamError`] naming `latency_samples` (above [`MAX_LQR_LATENCY_SAMPLES`]).
    pub fn with_latency(mut self, samples: usize) -> Result<Self, ParamError> {
        if samples > MAX_LQR_LATENCY_SAMPLES {
            return Err(ParamError::OutOfRange {
                field: "latency_samples",
                value: samples as f64,
                min: 0.0,
                max: MAX_LQR_LATENCY_SAMPLES as f64,
            });
        }
        self.latency = samples;
        Ok(self)
    }

    /// The same law designed with the weights `weights` (the default:
    /// [`LqrWeights::default`]).
    #[must_use]
    pub fn with_weights(mut self, weights: LqrWeights<T>) -> Self {
        self.weights = weights;
        self.memory.design = None;
        self
    }

    /// The design's weights.
    #[must_use]
    pub fn weights(&self) -> &LqrWeights<T> {
        &self.weights
    }

    /// The yaw setpoint \[rad\].
    #[must_use]
    pub fn setpoint(&self) -> T {
        self.setpoint
    }

    /// The moving yaw reference `ψ_ref` \[rad\] (`None` before the first pose).
    #[must_use]
    pub fn reference(&self) -> Option<T> {
        self.memory.reference
    }

    /// The held pose of the last sample (`None` before the first, or where it fell back).
    #[must_use]
    pub fn held_pose(&self) -> Option<HeldPose<T>> {
        self.memory.held
    }

    /// The allocation settings.
    #[must_use]
    pub fn settings(&self) -> &AllocationSettings<T> {
        &self.settings
    }

    /// The law's yaw inertia about the vertical through the hook \[kg m²\].
    #[must_use]
    pub fn yaw_inertia(&self) -> T {
        self.yaw_inertia
    }

    fn fallback(&mut self) -> [T; 3] {
        self.limit = CommandLimit::Fallback;
        self.memory.held = None;
        let b = self.settings.bounds();
        let p = self.settings.pretension();
        [0, 1, 2].map(|i| b.clamp_line(i, p))
    }

    /// The holding search at `yaw` from the memory's tilt ([`RigidHold::nearest`]).
    fn search(
        &mut self,
        jib_head: &Vector3<T>,
        exits: &[Vector3<T>; 3],
        length: T,
        yaw: T,
    ) -> Option<HeldPose<T>> {
        let steps = if self.memory.searched {
            LATER_STEPS
        } else {
            FIRST_STEPS
        };
        let (pose, tilt) = self.hold.nearest(
            (jib_head, exits, length),
            yaw,
            self.settings.pretension(),
            self.memory.tilt,
            steps,
        )?;
        self.memory.tilt = tilt;
        self.memory.searched = true;
        Some(pose)
    }

    fn allocate(&mut self, m: &Measurement<T>, pose: &Pose<T>) -> Option<[T; 3]> {
        let plant = *self.settings.plant();
        let kin = plant.crane().kinematics(&m.ship);
        let d = kin.jib_head.position;
        let rest = plant
            .crane()
            .kinematics(&crate::ship::ShipMotion::at_rest());
        let d0 = rest.jib_head.position;
        let exits0 = rest.exits.map(|q| q.position);
        let exits = kin.exits.map(|q| q.position);
        let length = m.hoist[0] * plant.hoist_length_scale();
        let ts = self.sample_period;
        // The reference: from the measured yaw at the first sample, to the setpoint at most at
        // the setpoint rate.
        let measured = pose.yaw();
        let yaw = match self.memory.yaw {
            Some(prev) => unwrap_angle(prev, measured),
            None => measured,
        };
        let reference = self.memory.reference.unwrap_or(yaw);
        let max_move = self.max_rate * ts;
        let moved = (self.setpoint - reference).max(-max_move).min(max_move);
        let reference = reference + moved;
        let reference_rate = moved / ts;
        // The gain, designed once about the held pose at the setpoint (the ship at rest).
        if self.memory.design.is_none() {
            self.memory.searched = false;
            let at = self.search(&d0, &exits0, length, self.setpoint)?;
            let y_star = rigid_state(&at, &d0);
            let rig = crate::crane::CraneRig::new(*plant.crane());
            let view = rig.view::<false>(&crate::ship::ShipMotion::at_rest());
            self.memory.design = Some(design(
                &self.load,
                length,
                &view,
                &y_star,
                &at.tensions,
                ts,
                self.actuator_lag,
                &self.weights,
            )?);
            self.memory.target = Some(at);
        }
        // The held pose at the setpoint turned about the vertical through its hook to the
        // moving reference.
        let target = self.memory.target?;
        let turn = RigidHold::level(reference - self.setpoint);
        let arm = turn * (target.centre - target.hook);
        let spin = Vector3::z() * reference_rate;
        let held = HeldPose {
            hook: target.hook,
            centre: target.hook + arm,
            attitude: turn * target.attitude,
            tensions: target.tensions,
            hoist_tension: target.hoist_tension,
        };
        let held_velocity = spin.cross(&arm);
        let held_rate = held.attitude.inverse() * spin;
        let des = self.memory.design?;
        // Designed again once the mass estimate has moved by more than REDESIGN_MASS_SHARE.
        let mass_now = self.load.payload().mass();
        if (mass_now - des.mass).abs() > des.mass * lit::<T>(REDESIGN_MASS_SHARE) {
            self.memory.design = None;
        }
        let rot = pose.attitude.to_rotation_matrix().into_inner();
        let hook_w = rot * self.hook;
        let hook = pose.position + hook_w;
        let hook_vel = pose.velocity + (rot * pose.angular_velocity).cross(&hook_w);
        let bounds = self.settings.bounds();

        // The state error.
        let mut y_star = rigid_state(&held, &d0);
        for i in 0..3 {
            y_star[3 + i] = held_velocity[i];
            y_star[10 + i] = held_rate[i];
        }
        let q_star = held.attitude.quaternion();
        let qm = pose.attitude.quaternion();
        let sign = if qm.coords.dot(&q_star.coords) < T::zero() {
            -T::one()
        } else {
            T::one()
        };
        let mut xi = SVector::<T, N>::zeros();
        let rel = pose.position - d;
        let vel = pose.velocity - kin.jib_head.velocity;
        for i in 0..3 {
            xi[i] = rel[i] - y_star[i];
            xi[3 + i] = vel[i] - y_star[3 + i];
            xi[10 + i] = pose.angular_velocity[i] - y_star[10 + i];
        }
        xi[6] = qm.w * sign - y_star[6];
        xi[7] = qm.i * sign - y_star[7];
        xi[8] = qm.j * sign - y_star[8];
        xi[9] = qm.k * sign - y_star[9];
        for i in 0..3 {
            xi[13 + i] = bounds.clamp_line(i, m.tensions[i]) - held.tensions[i];
        }
        let err = yaw - reference;
        // The soft start: the first sample's error faded out over START_RAMP_S.
        let first = *self.memory.start.get_or_insert(xi);
        let ramp =
            (lit::<T>(f64::from(self.memory.samples)) * ts / lit::<T>(START_RAMP_S)).min(T::one());
        self.memory.samples = self.memory.samples.saturating_add(1);
        xi -= first * (T::one() - ramp);
        xi[NZ] = self.memory.integral;
        if !xi.iter().all(|x| x.is_finite()) {
            return None;
        }
        // Across the loop latency: the commands in flight.
        let n = self.latency.min(MAX_LQR_LATENCY_SAMPLES);
        for j in 0..n {
            let idx =
                (self.memory.next + MAX_LQR_LATENCY_SAMPLES - n + j) % MAX_LQR_LATENCY_SAMPLES;
            let sent = self.memory.issued as usize >= n - j;
            let c = if sent {
                self.memory.pending[idx]
            } else {
                held.tensions
            };
            xi = des.a * xi + des.b * (c - held.tensions);
        }
        let mut moved_exits = SVector::<T, 9>::zeros();
        for i in 0..3 {
            let o = exits[i] - d - des.exits_rest[i];
            for j in 0..3 {
                moved_exits[3 * i + j] = o[j];
            }
        }
        let delta = -(des.gain * xi)
            + des.feedforward * kin.jib_head.acceleration
            + des.exit_feedforward * moved_exits;

        // The hoist: the model's dynamic tension along h (up the rope) and the floor.
        let mass = plant.payload().mass();
        let dd = kin.jib_head.acceleration;
        let up = d - hook;
        let rope = up.norm();
        let taut = rope > T::zero(); // false for NaN
        if !taut {
            return None;
        }
        let mut e = Matrix3::zeros();
        for (i, (q, p)) in exits.iter().zip(&self.attachments).enumerate() {
            let a = pose.position + rot * p;
            let v = q - a;
            let nv = v.norm();
            let long_enough = nv > lit(crate::tagline::MIN_LINE_LENGTH); // false for NaN
            if !long_enough {
                return None;
            }
            e.set_column(i, &(v / nv));
        }
        let h = up / rope;
        let v = hook_vel - kin.jib_head.velocity;
        let v_perp = v - h * v.dot(&h);
        let gravity = plant.payload().gravity();
        let dynamic = (Vector3::z() * gravity + dd).dot(&h) * mass
            + mass * v_perp.norm_squared() / rope
            - mass * m.hoist[2] * plant.hoist_length_scale();
        let (fraction, _) = self.settings.hoist_floor();
        let floor = self.settings.hoist_min().max(fraction * mass * gravity);
        let along = |t: &Vector3<T>| (e * t).dot(&h);

        let base = Vector3::from_fn(|i, _| bounds.clamp_line(i, held.tensions[i]));
        let hoist_base = dynamic - along(&base);
        // Each line clamped into its bounds, then the correction scaled down where the hoist
        // would fall below its floor.
        let clamped = Vector3::from_fn(|i, _| bounds.clamp_line(i, base[i] + delta[i])) - base;
        let (lambda, by_floor) = if hoist_base < floor {
            (T::zero(), true)
        } else {
            share(&bounds, &base, &clamped, hoist_base, along(&clamped), floor)
        };
        let tensions = base + clamped * lambda;
        let saturated = (clamped - delta).norm() > lit::<T>(1e-9);
        self.limit = if lambda < T::one() {
            if hoist_base < floor {
                CommandLimit::FloorOutOfReach
            } else if by_floor {
                CommandLimit::HoistFloor
            } else {
                CommandLimit::Saturated
            }
        } else if saturated {
            CommandLimit::Saturated
        } else {
            CommandLimit::None
        };
        // The integrals run on (the loop's slow part); each is bounded (anti-windup).
        let cap = lit::<T>(INTEGRAL_CAP_RAD_S);
        self.memory.integral = (self.memory.integral + err * ts).max(-cap).min(cap);

        self.memory.held = Some(held);
        self.memory.reference = Some(reference);
        self.memory.yaw = Some(yaw);
        // Within the bounds exactly (the share reaches them up to rounding).
        let out = [0, 1, 2].map(|i| bounds.clamp_line(i, tensions[i]));
        if !out.iter().all(|x| x.is_finite()) {
            return None;
        }
        if n > 0 {
            let slot = self.memory.next % MAX_LQR_LATENCY_SAMPLES;
            self.memory.pending[slot] = Vector3::new(out[0], out[1], out[2]);
            self.memory.next = (slot + 1) % MAX_LQR_LATENCY_SAMPLES;
            self.memory.issued = self.memory.issued.saturating_add(1);
        }
        Some(out)
    }
}

/// The rigid state `[r − D, v − Ḋ, q, ω]` of the held pose `p` (at rest) on the jib head `d`.
fn rigid_state<T: Scalar>(p: &HeldPose<T>, d: &Vector3<T>) -> SVector<T, 13> {
    let mut y = SVector::<T, 13>::zeros();
    let r = p.centre - d;
    y[0] = r.x;
    y[1] = r.y;
    y[2] = r.z;
    let q = p.attitude.quaternion();
    y[6] = q.w;
    y[7] = q.i;
    y[8] = q.j;
    y[9] = q.k;
    y
}

impl<T: Scalar> TensionLaw<T> for HeadingLqr<T> {
    fn name(&self) -> &'static str {
        "heading_lqr"
    }
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        let Some(pose) = m.pose else {
            return self.fallback();
        };
        match self.allocate(m, &pose) {
            Some(t) => t,
            None => self.fallback(),
        }
    }
    fn reset(&mut self) {
        self.memory = Memory::new();
        self.limit = CommandLimit::None;
    }
    fn set_mass_estimate(&mut self, mass: T) {
        let gravity = self.settings.plant().payload().gravity();
        let Ok(payload) = crate::payload::Payload::new(mass, gravity) else {
            return;
        };
        let Ok(hold) = RigidHold::new(payload, self.hook, self.attachments) else {
            return;
        };
        let old = self.settings.plant().payload().mass();
        let mut plant = *self.settings.plant();
        plant = plant_with(plant, payload);
        self.settings = self.settings.with_plant(plant);
        self.hold = hold;
        if let Ok(l) = RigidLoad::new(payload, *self.load.inertia())
            .with_hook(self.hook)
            .and_then(|l| l.with_attachments(self.attachments))
        {
            self.load = l;
        }
        // The parallel-axis share of the yaw inertia follows the mass.
        let offset = self.hook.x * self.hook.x + self.hook.y * self.hook.y;
        self.yaw_inertia += (mass - old) * offset;
    }
    fn last_limit(&self) -> CommandLimit {
        self.limit
    }
}

#[cfg(test)]
mod tests {
    use super::super::heading::tests::{
        a_yaw_error_turns_it_back, at_rest, commands_the_statics_tensions,
        falls_back_without_a_pose, held_by, load, UnderTest,
    };
    use super::*;
    use crate::crane::Crane;
    use proptest::prelude::*;

    fn law(load: &RigidLoad<f64>, yaw: f64) -> HeadingLqr<f64> {
        let plant = super::super::PlantModel::new(*load.payload(), Crane::paper());
        let settings = AllocationSettings::paper().with_plant(plant);
        HeadingLqr::new(settings, load, 10f64.to_radians(), 0.02)
            .unwrap()
            .with_setpoint(yaw)
            .unwrap()
    }

    impl UnderTest for HeadingLqr<f64> {
        fn for_load(load: &RigidLoad<f64>, yaw: f64) -> Self {
            law(load, yaw)
        }
        fn held(&self) -> Option<HeldPose<f64>> {
            self.held_pose()
        }
        fn turn_to(&mut self, yaw: f64) {
            self.set_setpoint(yaw).unwrap();
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// At the statics' held pose with no error the law commands the statics' tensions
        /// (the test shared with `HeadingTracking`, `heading.rs`).
        #[test]
        fn at_the_held_pose_the_law_commands_the_statics_tensions(
            yaw_deg in 48.0..52.0_f64,
            apex in 0.5..0.7_f64,
            mass in 22.0..28.0_f64,
        ) {
            commands_the_statics_tensions::<HeadingLqr<f64>>(yaw_deg, apex, mass)?;
        }
    }

    /// A yaw error is answered by a yaw moment against it (shared with `HeadingTracking`).
    #[test]
    fn a_yaw_error_turns_the_load_back() {
        a_yaw_error_turns_it_back::<HeadingLqr<f64>>();
    }

    /// No pose, degenerate attachment points, a NaN pose: the pretension, a fallback, never
    /// NaN (shared with `HeadingTracking`).
    #[test]
    fn without_a_pose_or_with_degenerate_points_it_falls_back() {
        falls_back_without_a_pose::<HeadingLqr<f64>>();
    }

    /// The design about the study's held pose: the open loop (the load on its sling, the ship
    /// at rest) has its swing, yaw and tilt modes undamped (|z| = 1 to 1e-6: measured 0.25,
    /// 0.36, 0.38, 0.76 and 5.1 Hz), the closed loop every mode faster than a 5 s time
    /// constant (|z| < e^(−0.02/5) = 0.996 per 20 ms sample; measured 0.98372, 1.22 s). With the integrals of the hook's offset in the design
    /// (as the law had them) two modes of the lines' common pull were as slow as 44 s and 27 s
    /// (|z| = 0.99955, 0.99926): the integrals drove it through the weak map.
    #[test]
    fn the_design_closes_a_stable_loop() {
        let load = load(0.6, 25.0);
        let yaw = 50f64.to_radians();
        let mut law = law(&load, yaw);
        let pose = held_by(&mut law, &load, yaw);
        law.command(&at_rest(&pose, 1.2));
        let des = law.memory.design.expect("designed");
        let radius = |a: &SMatrix<f64, N, N>| {
            a.complex_eigenvalues()
                .iter()
                .map(|z| z.norm())
                .fold(0.0, f64::max)
        };
        let open = radius(&des.a);
        assert!((open - 1.0).abs() < 1e-6, "{open}");
        let closed = radius(&(des.a - des.b * des.gain));
        println!(
            "slowest closed-loop mode |z| = {closed:.5} ({:.2} s)",
            -0.02 / closed.ln()
        );
        assert!(closed < (-0.02f64 / 5.0).exp(), "{closed}");
    }
}
