//! Statics of a rigid load: the tagline tensions and the hoist force that hold a load of given
//! attitude on its rope, from the force and moment balance about the hook (`docs/statics.md` §7).
//!
//! ```text
//! H = D − l h                       the hook on the rope of length l, h = (D − H)/l
//! r = H − R b,  A_i = r + R a_i     centre of mass, attachments (b: hook, a_i: body points)
//! e_i = (Q_i − A_i)/|Q_i − A_i|     tagline pull directions
//! W = f_ext − m g z0,  F_w          weight and external force at r; the wind's drag at rest at
//!                                   r_cp = r + R c (DragLoad::wrench with v_cp = 0)
//! M_e                               an external pure moment (inertial; none by default)
//! moment about H:  Σ T_i (A_i − H) × e_i + (r − H) × W + (r_cp − H) × F_w + M_e = 0  (3 × 3)
//! force:           Σ T_i e_i + F_R h + W + F_w = 0    ⇒   F_R h = −(E T + W + F_w)
//! ```
//!
//! The rope exerts no moment about the hook, so for a given attitude `R` the moment balance
//! alone fixes the three tagline tensions (unlike the point mass, whose tensions form a
//! one-parameter family over `F_R`: here the set is one point, feasible within the bounds or
//! not); the force balance then gives the hoist force and its direction, which places the
//! hook on the rope. The directions `e_i` depend on where the load hangs, so the two are
//! iterated (a fixed point from the load hanging plumb below the jib head, converged when the
//! hook moves less than 1e-12 l, ; it contracts while the lines are long against the load's
//! displacement). A target yaw is an attitude: [`RigidHold::level`] for a level load at that
//! yaw; over the tilt (roll, pitch) the holding tensions form a two-parameter family that is
//! not searched here.
//!
//! Every [`Holding::Held`] or [`Holding::OutOfBounds`] satisfies both balances (to the
//! convergence tolerance); a pose that cannot be held is [`Holding::Cannot`] with the reason —
//! never a wrong set. The inertia does not enter (statics), so a degenerate inertia cannot
//! affect it; coincident attachment points (or points on one line through the hook) leave the
//! moment balance singular and are reported so; no wind is `F_w = 0`. The external moment
//! ([`RigidHold::with_external_moment`]) is a couple: the same about every point, it enters the
//! moment balance and not the force balance.
//!
//! Sources: the equilibrium of a rigid body under concurrent and non-concurrent forces
//! (J. L. Meriam, L. G. Kraige, *Engineering Mechanics: Statics*, Wiley, ch. 3: `ΣF = 0`,
//! `ΣM_O = 0` about any point `O`).

use nalgebra::{Matrix2, Matrix3, UnitQuaternion, Vector2, Vector3};

use crate::payload::Payload;
use crate::scalar::{lit, to_f64, Scalar};
use crate::tagline::MIN_LINE_LENGTH;
use crate::validate::{check, ParamError};
use crate::wind::DragLoad;

use super::TensionBounds;

/// Largest accepted distance of a body point from the centre of mass per coordinate \[m\].
pub const MAX_BODY_POINT: f64 = 1e3;
/// Largest Frobenius condition number of the moment balance before it is reported singular.
pub const MAX_MOMENT_CONDITION: f64 = 1e9;
/// Most fixed-point iterations.
pub const MAX_ITERATIONS: usize = 200;
/// Most Newton iterations of [`RigidHold::pose_for_tensions`].
pub const MAX_POSE_ITERATIONS: usize = 50;
/// Convergence of [`RigidHold::pose_for_tensions`]: `|T(R) − T*| ≤ POSE_TOLERANCE (|T*| + |W|)`.
pub const POSE_TOLERANCE: f64 = 1e-11;
/// Largest tilt the holding search ([`RigidHold::nearest`]) goes to \[rad\].
pub const MAX_HOLD_TILT: f64 = 0.6;
/// Largest accepted given tagline tension \[N\].
pub const MAX_GIVEN_TENSION: f64 = 1e9;
/// Largest accepted component of the external moment \[N m\]
/// ([`RigidHold::with_external_moment`]).
pub const MAX_EXTERNAL_MOMENT: f64 = 1e12;

/// The rigid load for its statics: mass, gravity and external force, the hook and the three
/// attachment points (body coordinates from the centre of mass \[m\]) and, optionally, a
/// steady wind's drag and an external moment. Valid by construction.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::{payload::Payload, statics::{Holding, RigidHold, TensionBounds}};
/// let hold = RigidHold::new(Payload::<f64>::paper(), Vector3::new(0.0, 0.0, 0.2),
///     [Vector3::new(0.3, 0.0, -0.1), Vector3::new(-0.3, -0.2, -0.1), Vector3::new(-0.3, 0.2, -0.1)])?;
/// let d = Vector3::new(0.0, 0.0, 3.0);
/// let exits = [Vector3::new(3.0, 0.0, 1.5), Vector3::new(-2.0, -2.5, 1.5), Vector3::new(-2.0, 2.5, 1.5)];
/// let bounds = TensionBounds::uniform(0.0, 500.0, 10.0)?;
/// match hold.hold(&d, &exits, 1.2, &RigidHold::level(0.3), &bounds)? {
///     Holding::Held { pose, margin } => assert!(margin >= 0.0 && pose.hoist_tension > 0.0),
///     other => panic!("{other:?}"),
/// }
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidHold<T: Scalar> {
    payload: Payload<T>,
    hook: Vector3<T>,
    attachments: [Vector3<T>; 3],
    wind: Option<(DragLoad<T>, Vector3<T>)>,
    external_moment: Option<Vector3<T>>,
}

/// A held pose: where the load hangs and what holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldPose<T: Scalar> {
    /// The hook `H` \[m\] (inertial).
    pub hook: Vector3<T>,
    /// The centre of mass \[m\] (inertial).
    pub centre: Vector3<T>,
    /// The attitude (body → inertial).
    pub attitude: UnitQuaternion<T>,
    /// The tagline tensions \[N\].
    pub tensions: Vector3<T>,
    /// The hoist force `F_R` \[N\].
    pub hoist_tension: T,
}

/// Why a pose cannot be held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unholdable {
    /// The moment balance about the hook is singular (coincident attachment points, points on
    /// one line through the hook, lines whose moments are coplanar): `condition` its Frobenius
    /// condition number (infinite when not invertible).
    SingularMoments {
        /// `‖M‖_F ‖M⁻¹‖_F`.
        condition: f64,
    },
    /// The force the hoist would have to supply does not point up along a rope below the jib
    /// head (`vertical` its upward component \[N\], ≤ 0): the rope would push.
    HoistWouldPush {
        /// The upward component \[N\].
        vertical: f64,
    },
    /// An attachment reaches its exit point (a line shorter than [`MIN_LINE_LENGTH`]).
    LineTooShort {
        /// The tagline, 0–2.
        line: usize,
    },
    /// The fixed point did not converge in [`MAX_ITERATIONS`] (`step` the last hook move \[m\]).
    NoConvergence {
        /// The last move of the hook \[m\].
        step: f64,
    },
}

/// What holding a pose gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Holding<T: Scalar> {
    /// Held within the bounds: `margin` ≥ 0 the smallest slack of the seven bounds \[N\]
    /// ([`TensionBounds::margin`]).
    Held {
        /// The pose and its tensions.
        pose: HeldPose<T>,
        /// The margin \[N\].
        margin: T,
    },
    /// In balance, but some bound is violated (`margin` < 0): not holdable within the bounds.
    OutOfBounds {
        /// The pose and the (balancing) tensions.
        pose: HeldPose<T>,
        /// The margin \[N\], negative.
        margin: T,
    },
    /// No balancing tensions.
    Cannot(Unholdable),
}

/// The pose for given tensions ([`RigidHold::pose_for_tensions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Posed<T: Scalar> {
    /// In equilibrium: the pose, its `tensions` the balancing ones at its attitude (equal to
    /// the given to [`POSE_TOLERANCE`]).
    Held(HeldPose<T>),
    /// No pose found.
    Cannot(PoseFailure),
}

/// Why no pose was found for the given tensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseFailure {
    /// The starting attitude cannot be held at all (singular moments, a line too short, a hoist
    /// that would push).
    Unholdable(Unholdable),
    /// The tensions' derivative with respect to the attitude is singular (or an attitude next
    /// to the iterate cannot be held): Newton's step is undefined.
    Singular,
    /// Newton's method stalled or ran out of iterations; `residual` the last `|T(R) − T*|` \[N\].
    NoConvergence {
        /// \[N\]
        residual: f64,
    },
}

impl<T: Scalar> Holding<T> {
    /// The pose and tensions, if balanced (within the bounds or not).
    #[must_use]
    pub fn pose(&self) -> Option<&HeldPose<T>> {
        match self {
            Holding::Held { pose, .. } | Holding::OutOfBounds { pose, .. } => Some(pose),
            Holding::Cannot(_) => None,
        }
    }
}

fn point<T: Scalar>(names: [&'static str; 3], p: &Vector3<T>) -> Result<(), ParamError> {
    for (name, x) in names.into_iter().zip(p.iter()) {
        check::magnitude(name, *x, MAX_BODY_POINT)?;
    }
    Ok(())
}

impl<T: Scalar> RigidHold<T> {
    /// The load `payload` hung by its hook `hook`, the taglines at `attachments` (body
    /// coordinates from the centre of mass \[m\], each within ±[`MAX_BODY_POINT`]); no wind.
    ///
    /// # Errors
    /// [`ParamError`] naming `hook.x` … or `attachment_1.x` … `attachment_3.z`.
    pub fn new(
        payload: Payload<T>,
        hook: Vector3<T>,
        attachments: [Vector3<T>; 3],
    ) -> Result<Self, ParamError> {
        point(["hook.x", "hook.y", "hook.z"], &hook)?;
        let names = [
            ["attachment_1.x", "attachment_1.y", "attachment_1.z"],
            ["attachment_2.x", "attachment_2.y", "attachment_2.z"],
            ["attachment_3.x", "attachment_3.y", "attachment_3.z"],
        ];
        for (n, a) in names.into_iter().zip(attachments.iter()) {
            point(n, a)?;
        }
        Ok(Self {
            payload,
            hook,
            attachments,
            wind: None,
            external_moment: None,
        })
    }

    /// With a steady wind `wind` \[m/s\] (inertial, at the centre of pressure; each component
    /// within ±[`MAX_WIND_SPEED`](crate::wind::MAX_WIND_SPEED)) on the drag `drag`.
    ///
    /// # Errors
    /// [`ParamError`] naming `wind.x`, `wind.y` or `wind.z`.
    pub fn with_wind(mut self, drag: DragLoad<T>, wind: Vector3<T>) -> Result<Self, ParamError> {
        for (name, x) in ["wind.x", "wind.y", "wind.z"].into_iter().zip(wind.iter()) {
            check::magnitude(name, *x, crate::wind::MAX_WIND_SPEED)?;
        }
        self.wind = Some((drag, wind));
        Ok(self)
    }

    /// With a steady external moment `moment` \[N m\] on the load (inertial axes; each
    /// component within ±[`MAX_EXTERNAL_MOMENT`]): a couple, e.g. a yaw disturbance the
    /// taglines must resist. It enters the moment balance about the hook (a couple's moment is
    /// the same about every point) and nowhere else: the force balance, and with it the hoist
    /// force for given tensions, is unchanged.
    ///
    /// # Errors
    /// [`ParamError`] naming `external_moment.x`, `external_moment.y` or `external_moment.z`
    /// (not finite, or beyond the bound).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Vector2, Vector3};
    /// use ttas::{payload::Payload, statics::RigidHold};
    /// let hold = RigidHold::new(Payload::<f64>::paper(), Vector3::new(0.0, 0.0, 0.2),
    ///     [Vector3::new(0.3, 0.0, -0.1), Vector3::new(-0.3, -0.2, -0.1), Vector3::new(-0.3, 0.2, -0.1)])?;
    /// let d = Vector3::new(0.0, 0.0, 3.0);
    /// let exits = [Vector3::new(3.0, 0.0, 1.5), Vector3::new(-2.0, -2.5, 1.5), Vector3::new(-2.0, 2.5, 1.5)];
    /// let geometry = (&d, &exits, 1.2);
    /// let free = hold.at_tilt(geometry, 0.3, &Vector2::zeros()).expect("held");
    /// // A yaw moment of 2 N m: the lines pull differently to resist it.
    /// let turned = hold.with_external_moment(Vector3::new(0.0, 0.0, 2.0))?;
    /// let resisted = turned.at_tilt(geometry, 0.3, &Vector2::zeros()).expect("held");
    /// assert!((resisted.tensions - free.tensions).norm() > 0.1);
    /// assert!(hold.with_external_moment(Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_external_moment(mut self, moment: Vector3<T>) -> Result<Self, ParamError> {
        let names = [
            "external_moment.x",
            "external_moment.y",
            "external_moment.z",
        ];
        for (name, x) in names.into_iter().zip(moment.iter()) {
            check::magnitude(name, *x, MAX_EXTERNAL_MOMENT)?;
        }
        self.external_moment = Some(moment);
        Ok(self)
    }

    /// A level attitude at yaw `yaw` \[rad\] (a rotation about `z0`; the yaw of
    /// `docs/conventions.md`).
    #[must_use]
    pub fn level(yaw: T) -> UnitQuaternion<T> {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
    }

    /// Holds the load at attitude `attitude` on a rope of length `length` \[m\] from the jib
    /// head `jib_head`, the taglines running to `exits` (inertial \[m\]), within `bounds` (see
    /// the [module](self) docs).
    ///
    /// # Errors
    /// [`ParamError`] naming `jib_head`, `exits` (not finite, or beyond
    /// [`MAX_POSITION`](crate::validate::MAX_POSITION)) or `length` (not positive, or beyond
    /// 1e3 m). A pose that cannot be held is a result ([`Holding::Cannot`]), not an error.
    pub fn hold(
        &self,
        jib_head: &Vector3<T>,
        exits: &[Vector3<T>; 3],
        length: T,
        attitude: &UnitQuaternion<T>,
        bounds: &TensionBounds<T>,
    ) -> Result<Holding<T>, ParamError> {
        let max = crate::validate::MAX_POSITION;
        for x in jib_head.iter() {
            check::magnitude("jib_head", *x, max)?;
        }
        for x in exits.iter().flat_map(|e| e.iter()) {
            check::magnitude("exits", *x, max)?;
        }
        check::positive("length", length)?;
        check::in_range("length", length, 0.0, 1e3)?;
        for x in attitude.coords.iter() {
            check::finite("attitude", *x)?;
        }
        Ok(match self.balance(jib_head, exits, length, attitude)? {
            Ok(pose) => {
                let margin = bounds.margin(&pose.tensions, pose.hoist_tension);
                if margin >= T::zero() {
                    Holding::Held { pose, margin }
                } else {
                    Holding::OutOfBounds { pose, margin }
                }
            }
            Err(why) => Holding::Cannot(why),
        })
    }

    /// The held pose at the attitude of yaw `yaw` and tilt `tilt` (`R_z(ψ) R_x(τ_1) R_y(τ_2)`)
    /// on the rope of length `length` from `jib_head`, the lines running to `exits`, whatever
    /// its tensions (any that pull); `None` where it cannot be held or an argument is refused
    /// (as [`RigidHold::hold`]).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Vector2, Vector3};
    /// use ttas::{payload::Payload, statics::RigidHold};
    /// let hold = RigidHold::new(Payload::<f64>::paper(), Vector3::new(0.0, 0.0, 0.2),
    ///     [Vector3::new(0.3, 0.0, -0.1), Vector3::new(-0.3, -0.2, -0.1), Vector3::new(-0.3, 0.2, -0.1)])?;
    /// let d = Vector3::new(0.0, 0.0, 3.0);
    /// let exits = [Vector3::new(3.0, 0.0, 1.5), Vector3::new(-2.0, -2.5, 1.5), Vector3::new(-2.0, 2.5, 1.5)];
    /// let pose = hold.at_tilt((&d, &exits, 1.2), 0.3, &Vector2::zeros()).expect("held");
    /// assert!(pose.hoist_tension > 0.0 && pose.tensions.iter().all(|t| *t >= 0.0));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn at_tilt(
        &self,
        (jib_head, exits, length): (&Vector3<T>, &[Vector3<T>; 3], T),
        yaw: T,
        tilt: &Vector2<T>,
    ) -> Option<HeldPose<T>> {
        let attitude =
            RigidHold::level(yaw) * UnitQuaternion::from_euler_angles(tilt.x, tilt.y, T::zero());
        let wide = TensionBounds::uniform(T::zero(), lit(1e9), T::zero()).ok()?;
        let h = self.hold(jib_head, exits, length, &attitude, &wide).ok()?;
        h.pose().copied()
    }

    /// The held pose at yaw `yaw` whose tensions are nearest `pretension` on every line: over
    /// the load's two-parameter family of held tilts (the [module](self) docs), Gauss–Newton
    /// on `|T(τ) − T0 1|` (forward differences, a damped normal equation, steps capped at
    /// 0.1 rad and halved until the residual falls, the tilt within ±[`MAX_HOLD_TILT`]) from
    /// the tilt `start`, at most `steps` steps. Returns the pose and its tilt; `None` where the
    /// statics cannot hold the yaw (see [`RigidHold::at_tilt`]).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Vector2, Vector3};
    /// use ttas::{payload::Payload, statics::RigidHold};
    /// let hold = RigidHold::new(Payload::<f64>::paper(), Vector3::new(0.0, 0.0, 0.2),
    ///     [Vector3::new(0.3, 0.0, -0.1), Vector3::new(-0.3, -0.2, -0.1), Vector3::new(-0.3, 0.2, -0.1)])?;
    /// let d = Vector3::new(0.0, 0.0, 3.0);
    /// let exits = [Vector3::new(3.0, 0.0, 1.5), Vector3::new(-2.0, -2.5, 1.5), Vector3::new(-2.0, 2.5, 1.5)];
    /// let level = hold.at_tilt((&d, &exits, 1.2), 0.3, &Vector2::zeros()).expect("held");
    /// let (near, _tilt) = hold.nearest((&d, &exits, 1.2), 0.3, 20.0, Vector2::zeros(), 40).expect("held");
    /// let miss = |t: Vector3<f64>| (t - Vector3::repeat(20.0)).norm();
    /// assert!(miss(near.tensions) <= miss(level.tensions));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn nearest(
        &self,
        geometry: (&Vector3<T>, &[Vector3<T>; 3], T),
        yaw: T,
        pretension: T,
        start: Vector2<T>,
        steps: usize,
    ) -> Option<(HeldPose<T>, Vector2<T>)> {
        let target = Vector3::repeat(pretension);
        let mut tilt = start;
        let mut pose = self.at_tilt(geometry, yaw, &tilt)?;
        let h = lit::<T>(1e-6);
        let limit = lit::<T>(MAX_HOLD_TILT);
        for _ in 0..steps {
            let r = pose.tensions - target;
            let mut jac = nalgebra::Matrix3x2::zeros();
            for j in 0..2 {
                let mut t = tilt;
                t[j] += h;
                let p = self.at_tilt(geometry, yaw, &t)?;
                jac.set_column(j, &((p.tensions - pose.tensions) / h));
            }
            let jtj: Matrix2<T> = jac.transpose() * jac;
            let damped = jtj + Matrix2::identity() * (lit::<T>(1e-9) * (jtj.trace() + T::one()));
            let Some(step) = damped.lu().solve(&(-(jac.transpose() * r))) else {
                break;
            };
            let cap = lit::<T>(0.1);
            let n = step.norm();
            let step = if n > cap { step * (cap / n) } else { step };
            let mut scale = T::one();
            let mut moved = false;
            for _ in 0..6 {
                let trial = (tilt + step * scale).map(|x| x.max(-limit).min(limit));
                if let Some(p) = self.at_tilt(geometry, yaw, &trial)
                    && (p.tensions - target).norm() < r.norm()
                {
                    tilt = trial;
                    pose = p;
                    moved = true;
                    break;
                }
                scale *= lit::<T>(0.5);
            }
            if !moved || step.norm() * scale <= lit(1e-12) {
                break;
            }
        }
        Some((pose, tilt))
    }

    /// The balancing tensions and hoist force at `attitude` (arguments validated by the
    /// caller): the fixed point of the [module](self) docs.
    fn balance(
        &self,
        jib_head: &Vector3<T>,
        exits: &[Vector3<T>; 3],
        length: T,
        attitude: &UnitQuaternion<T>,
    ) -> Result<Result<HeldPose<T>, Unholdable>, ParamError> {
        let rot = attitude.to_rotation_matrix().into_inner();
        let p = &self.payload;
        let weight = p.external_force() - Vector3::z() * (p.mass() * p.gravity());
        let hook_w = rot * self.hook;
        let arms = self.attachments.map(|a| rot * a - hook_w);
        // The wind's drag at rest and its moment about the hook (attitude only).
        let (f_wind, m_wind) = match &self.wind {
            Some((drag, w)) => {
                let dw = drag.wrench(&rot, &Vector3::zeros(), w)?;
                let lever = rot * drag.centre_of_pressure() - hook_w;
                (dw.force, lever.cross(&dw.force))
            }
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        let mut b = -((-hook_w).cross(&weight) + m_wind);
        if let Some(m_e) = self.external_moment {
            b -= m_e;
        }
        let tol = lit::<T>(1e-12) * length;
        let mut hook = jib_head - Vector3::z() * length;
        let mut step = T::zero();
        for _ in 0..MAX_ITERATIONS {
            let centre = hook - hook_w;
            let mut e = Matrix3::zeros();
            let mut m = Matrix3::zeros();
            for k in 0..3 {
                let d = exits[k] - (hook + arms[k]);
                let n = d.norm();
                let long_enough = n >= lit::<T>(MIN_LINE_LENGTH); // false for NaN
                if !long_enough {
                    return Ok(Err(Unholdable::LineTooShort { line: k }));
                }
                let e_k = d / n;
                e.set_column(k, &e_k);
                m.set_column(k, &arms[k].cross(&e_k));
            }
            let Some(m_inv) = m.try_inverse() else {
                return Ok(Err(Unholdable::SingularMoments {
                    condition: f64::INFINITY,
                }));
            };
            let condition = to_f64(m.norm() * m_inv.norm());
            let conditioned = condition <= MAX_MOMENT_CONDITION; // false for NaN
            if !conditioned {
                return Ok(Err(Unholdable::SingularMoments { condition }));
            }
            let tensions = m_inv * b;
            let f = -(e * tensions + weight + f_wind);
            let up = f.z > T::zero(); // false for NaN
            if !up {
                return Ok(Err(Unholdable::HoistWouldPush {
                    vertical: to_f64(f.z),
                }));
            }
            let hoist_tension = f.norm();
            let next = jib_head - f * (length / hoist_tension);
            step = (next - hook).norm();
            if step <= tol {
                // Converged: the last tensions balance the moments exactly at `hook` and the
                // forces to the hook's last move.
                return Ok(Ok(HeldPose {
                    hook,
                    centre,
                    attitude: *attitude,
                    tensions,
                    hoist_tension,
                }));
            }
            hook = next;
        }
        Ok(Err(Unholdable::NoConvergence { step: to_f64(step) }))
    }

    /// The pose the load takes under the tagline tensions `tensions` \[N\] (finite, each in
    /// `[0, 1e9]`) on a rope of length `length` from `jib_head`, the taglines running to
    /// `exits`: the attitude (and with it the hook, the centre of mass and the hoist force) in
    /// which the given tensions balance the forces and the moments about the hook, found by
    /// Newton's method (damped) from the attitude `initial` (see [`Posed`] and
    /// `docs/statics.md` §7).
    ///
    /// ```text
    /// F(R) = T(R) − T*          T(R): the tensions that hold attitude R (RigidHold::hold)
    /// (JᵀJ + λ tr(JᵀJ) I) δ = −JᵀF(R_k),  R_{k+1} = exp([δ]×) R_k
    ///                           J by central differences over the rotation
    ///                                            vector (inertial axes, step 1e-6 rad)
    /// ```
    ///
    /// Levenberg–Marquardt's damping `(JᵀJ + λ tr(JᵀJ) I) δ = −JᵀF` keeps the step defined
    /// where `J` is singular (the yaw of a load hung above its centre of mass does not change
    /// zero tensions); `λ` is raised (×4, at most 30 times) until `|F|` decreases and lowered
    /// (÷3) after each accepted step; the step is limited to 0.5 rad;
    /// converged when `|F| ≤ 1e-11 (|T*| + |W|)` ([`POSE_TOLERANCE`], `W` the weight and
    /// external force), within [`MAX_POSE_ITERATIONS`]. The equilibrium found is the one
    /// Newton's method reaches from `initial` (a load may hang in several: start from the
    /// attitude expected, e.g. [`RigidHold::level`] at the expected yaw). The starting attitude
    /// must itself be holdable (its balancing tensions defined and the hoist pulling): if not,
    /// [`PoseFailure::Unholdable`] says why.
    ///
    /// # Errors
    /// [`ParamError`] naming `tensions`, or as [`RigidHold::hold`] (`jib_head`, `exits`,
    /// `length`, `attitude` for `initial`). A pose that cannot be found is a result
    /// ([`Posed::Cannot`]).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::{payload::Payload, statics::{Posed, RigidHold, TensionBounds}};
    /// let hold = RigidHold::new(Payload::<f64>::paper(), Vector3::new(0.0, 0.0, 0.2),
    ///     [Vector3::new(0.3, 0.0, -0.1), Vector3::new(-0.3, -0.2, -0.1), Vector3::new(-0.3, 0.2, -0.1)])?;
    /// let d = Vector3::new(0.0, 0.0, 3.0);
    /// let exits = [Vector3::new(3.0, 0.0, 1.5), Vector3::new(-2.0, -2.5, 1.5), Vector3::new(-2.0, 2.5, 1.5)];
    /// // No tagline tension: the crate hangs plumb and level below the jib head, at the yaw
    /// // it starts from (nothing turns it about the vertical).
    /// let tensions = Vector3::zeros();
    /// let start = RigidHold::level(0.4);
    /// let Posed::Held(pose) = hold.pose_for_tensions(&d, &exits, 1.2, &tensions, &start)? else {
    ///     panic!("no pose");
    /// };
    /// assert!(pose.attitude.angle_to(&start) < 1e-9);
    /// assert!((pose.hook - Vector3::new(0.0, 0.0, 1.8)).norm() < 1e-12);
    /// // the attitude's holding tensions are the ones given
    /// let back = hold.hold(&d, &exits, 1.2, &pose.attitude, &TensionBounds::uniform(0.0, 500.0, 0.0)?)?;
    /// assert!(back.pose().unwrap().tensions.norm() < 1e-9);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn pose_for_tensions(
        &self,
        jib_head: &Vector3<T>,
        exits: &[Vector3<T>; 3],
        length: T,
        tensions: &Vector3<T>,
        initial: &UnitQuaternion<T>,
    ) -> Result<Posed<T>, ParamError> {
        for x in tensions.iter() {
            check::in_range("tensions", *x, 0.0, MAX_GIVEN_TENSION)?;
        }
        // Validates the geometry and the initial attitude once.
        let bounds = TensionBounds::uniform(T::zero(), lit(MAX_GIVEN_TENSION), T::zero())?;
        let first = self.hold(jib_head, exits, length, initial, &bounds)?;
        if let Holding::Cannot(why) = first {
            return Ok(Posed::Cannot(PoseFailure::Unholdable(why)));
        }
        let p = &self.payload;
        let weight = p.external_force() - Vector3::z() * (p.mass() * p.gravity());
        let tol = lit::<T>(POSE_TOLERANCE) * (tensions.norm() + weight.norm());
        let at = |q: &UnitQuaternion<T>| -> Result<Result<HeldPose<T>, Unholdable>, ParamError> {
            self.balance(jib_head, exits, length, q)
        };
        let mut q = *initial;
        let mut pose = match at(&q)? {
            Ok(pose) => pose,
            Err(why) => return Ok(Posed::Cannot(PoseFailure::Unholdable(why))),
        };
        let mut residual = pose.tensions - tensions;
        let h = lit::<T>(1e-6);
        let mut lambda = lit::<T>(1e-6);
        for _ in 0..MAX_POSE_ITERATIONS {
            let r = residual.norm();
            if r <= tol {
                return Ok(Posed::Held(pose));
            }
            let mut jac = Matrix3::zeros();
            for j in 0..3 {
                let mut axis = Vector3::zeros();
                axis[j] = h;
                let plus = at(&(UnitQuaternion::from_scaled_axis(axis) * q))?;
                let minus = at(&(UnitQuaternion::from_scaled_axis(-axis) * q))?;
                let (Ok(plus), Ok(minus)) = (plus, minus) else {
                    return Ok(Posed::Cannot(PoseFailure::Singular));
                };
                jac.set_column(j, &((plus.tensions - minus.tensions) / (h + h)));
            }
            // Levenberg–Marquardt: (JᵀJ + λI) δ = −JᵀF, λ raised until |F| decreases (a
            // singular J, e.g. the yaw of a load hung above its centre of mass under no
            // tension, still gives a step along the directions that matter).
            let jtj = jac.transpose() * jac;
            let jtf = jac.transpose() * residual;
            let trace = jtj.trace();
            let usable = trace > T::zero() && trace.is_finite(); // false for NaN
            if !usable {
                return Ok(Posed::Cannot(PoseFailure::Singular));
            }
            let mut accepted = false;
            for _ in 0..30 {
                let damped = jtj + Matrix3::identity() * (lambda * trace);
                let Some(step) = damped.lu().solve(&(-jtf)) else {
                    lambda *= lit::<T>(4.0);
                    continue;
                };
                let finite = step.iter().all(|x| x.is_finite());
                if !finite {
                    return Ok(Posed::Cannot(PoseFailure::Singular));
                }
                let limit = lit::<T>(0.5);
                let step = if step.norm() > limit {
                    step * (limit / step.norm())
                } else {
                    step
                };
                let trial = UnitQuaternion::from_scaled_axis(step) * q;
                if let Ok(next) = at(&trial)? {
                    let next_residual = next.tensions - tensions;
                    if next_residual.norm() < r {
                        q = trial;
                        pose = next;
                        residual = next_residual;
                        accepted = true;
                        lambda = (lambda / lit::<T>(3.0)).max(lit(1e-12));
                        break;
                    }
                }
                lambda *= lit::<T>(4.0);
            }
            if !accepted {
                return Ok(Posed::Cannot(PoseFailure::NoConvergence {
                    residual: to_f64(r),
                }));
            }
        }
        let r = residual.norm();
        Ok(if r <= tol {
            Posed::Held(pose)
        } else {
            Posed::Cannot(PoseFailure::NoConvergence {
                residual: to_f64(r),
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exits() -> [Vector3<f64>; 3] {
        [
            Vector3::new(3.0, 0.0, 1.5),
            Vector3::new(-2.0, -2.5, 1.5),
            Vector3::new(-2.0, 2.5, 1.5),
        ]
    }

    /// The external moment, checked from the held pose's points directly (not through
    /// `balance`): the tensions' moment about the hook, the weight's and the external moment
    /// sum to zero, and the forces (lines, hoist along the rope of length l, weight) too. The
    /// moment changes the tensions (the check cannot pass by ignoring it) and a zero moment
    /// changes nothing. Tolerance 1e-9 of the weight (N, N m): the fixed point stops when the
    /// hook moves less than 1e-12 l, which leaves the force balance off by about that times
    /// the hoist force, far below it.
    #[test]
    fn external_moment_enters_the_moment_balance_about_the_hook() {
        let payload = Payload::<f64>::paper();
        let attachments = [
            Vector3::new(0.3, 0.0, -0.1),
            Vector3::new(-0.3, -0.2, -0.1),
            Vector3::new(-0.3, 0.2, -0.1),
        ];
        let plain = RigidHold::new(payload, Vector3::new(0.0, 0.0, 0.2), attachments).unwrap();
        let moment = Vector3::new(0.4, -0.3, 2.5);
        let turned = plain.with_external_moment(moment).unwrap();
        let d = Vector3::new(0.0, 0.0, 3.0);
        let (length, yaw) = (1.2, 0.3);
        let attitude = RigidHold::level(yaw) * UnitQuaternion::from_euler_angles(0.05, -0.02, 0.0);
        let wide = TensionBounds::uniform(0.0, 1e6, 0.0).unwrap();
        let pose = |h: &RigidHold<f64>| {
            *h.hold(&d, &exits(), length, &attitude, &wide)
                .unwrap()
                .pose()
                .expect("held")
        };
        let (free, p) = (pose(&plain), pose(&turned));
        assert!((p.tensions - free.tensions).norm() > 1.0, "{p:?} {free:?}");
        let zero = plain.with_external_moment(Vector3::zeros()).unwrap();
        assert_eq!(pose(&zero), free);

        let rot = p.attitude.to_rotation_matrix().into_inner();
        let weight = Vector3::new(0.0, 0.0, -payload.mass() * payload.gravity());
        let scale = weight.norm();
        let mut moments = (p.centre - p.hook).cross(&weight) + moment;
        let mut forces = weight;
        for (k, a) in attachments.iter().enumerate() {
            let at = p.centre + rot * a;
            let line = exits()[k] - at;
            let e = line / line.norm();
            moments += (at - p.hook).cross(&(e * p.tensions[k]));
            forces += e * p.tensions[k];
        }
        let rope = d - p.hook;
        assert!(
            (rope.norm() - length).abs() < 1e-9 * length,
            "{}",
            rope.norm()
        );
        forces += rope / rope.norm() * p.hoist_tension;
        assert!(moments.norm() < 1e-9 * scale, "moments {moments:?}");
        assert!(forces.norm() < 1e-9 * scale, "forces {forces:?}");
        // The body's hook point is where the rope ends.
        assert!((p.centre + rot * Vector3::new(0.0, 0.0, 0.2) - p.hook).norm() < 1e-12);
    }

    #[test]
    fn external_moment_is_validated_and_named() {
        let hold =
            RigidHold::new(Payload::<f64>::paper(), Vector3::zeros(), [Vector3::x(); 3]).unwrap();
        for (k, name) in [
            "external_moment.x",
            "external_moment.y",
            "external_moment.z",
        ]
        .into_iter()
        .enumerate()
        {
            for bad in [f64::NAN, f64::INFINITY, 2.0 * MAX_EXTERNAL_MOMENT] {
                let mut m = Vector3::zeros();
                m[k] = bad;
                let e = hold.with_external_moment(m).unwrap_err();
                assert!(e.to_string().contains(name), "{e}");
            }
        }
        assert!(hold
            .with_external_moment(Vector3::repeat(MAX_EXTERNAL_MOMENT))
            .is_ok());
    }

    /// Everything at the centre of mass: the moment balance is singular (reported), never NaN.
    #[test]
    fn coincident_points_are_reported_singular() {
        let hold =
            RigidHold::new(Payload::paper(), Vector3::zeros(), [Vector3::zeros(); 3]).unwrap();
        let bounds = TensionBounds::uniform(0.0, 500.0, 0.0).unwrap();
        let r = hold
            .hold(
                &Vector3::new(0.0, 0.0, 3.0),
                &exits(),
                1.2,
                &RigidHold::level(0.0),
                &bounds,
            )
            .unwrap();
        assert!(
            matches!(r, Holding::Cannot(Unholdable::SingularMoments { .. })),
            "{r:?}"
        );
    }
}
