//! Payload swing dynamics on the moving crane (paper §4.4, Eq. 41–56; `docs/model.md` §8).
//!
//! The payload is a point mass `m` on a hoist rope of length `l(t)` hung from the moving jib
//! head `D(t)`, pulled by three taglines towards their exit points `Q_i(t)`. Its position is
//! described by two angles of the rope measured in the **inertial** frame: `θ` in the x0–z0
//! plane ("in-plane") and `ψ` out of it:
//!
//! ```text
//! u   = [sinθ cosψ, −sinψ, −cosθ cosψ]        P = D + l u
//! e_θ = ∂u/∂θ = [cosθ cosψ, 0, sinθ cosψ]
//! e_ψ = ∂u/∂ψ = [−sinθ sinψ, −cosψ, cosθ sinψ]
//! A   = (f + f_ext)/m − g z0 − D̈              f = Σ T_i e_i   (tagline resultant)
//!
//! θ̈  = (A·e_θ) / (l cos²ψ) − 2 (l̇/l) θ̇ + 2 tanψ θ̇ ψ̇
//! ψ̈  = (A·e_ψ) / l         − 2 (l̇/l) ψ̇ − sinψ cosψ θ̇²
//! F_R = m (A·u) + m l (cos²ψ θ̇² + ψ̇²) − m l̈         (hoist tension)
//! ```
//!
//! In KaTeX (rendered on docs.rs):
//!
//! $$\ddot\theta = \frac{\mathbf A\cdot\mathbf e_\theta}{l\cos^2\psi} - 2\frac{\dot l}{l}\dot\theta + 2\tan\psi\thinspace \dot\theta\dot\psi,\qquad
//! \ddot\psi = \frac{\mathbf A\cdot\mathbf e_\psi}{l} - 2\frac{\dot l}{l}\dot\psi - \sin\psi\cos\psi\thinspace \dot\theta^2$$
//!
//! $$F_R = m\thinspace \mathbf A\cdot\mathbf u + m l\left(\cos^2\psi\thinspace \dot\theta^2 + \dot\psi^2\right) - m\ddot l,\qquad
//! \mathbf A = \frac{\mathbf f + \mathbf f_{ext}}{m} - g\thinspace \mathbf z_0 - \ddot{\mathbf D}$$
//!
//! These follow from projecting Newton's law `m P̈ = f + f_ext − m g z0 − F_R u` on the
//! orthogonal basis `(e_θ, e_ψ, u)` (`|e_θ| = cos ψ`, `|e_ψ| = 1`); see `docs/derivation.md`.
//! The paper's own Eq. 55–56 are garbled in the source (an undefined `ϕ`); these equations replace
//! them. They are checked in `tests/it/swing.rs` against an independent Cartesian formulation, energy
//! conservation and the pendulum's elliptic-integral period.
//!
//! The coordinates are singular at `cos ψ = 0`: [`SwingModel`] refuses states with
//! `|cos ψ|` below [`SwingModel::min_cos_psi`] with [`SwingError::Singular`]. The hoist tension
//! `F_R` is returned as computed, negative or not: a negative value means the rope would have to
//! push, where the point-mass-on-a-rope model is invalid. The [`crate::simulation`] runner stops
//! on a located event before either happens (slack: `F_R` falling through its threshold; cos ψ
//! falling through a threshold above the model's), so it never integrates on with a slack rope.
//!
//! Two ODE systems are provided: [`SwingSystem`] (state `[θ, ψ, θ̇, ψ̇]`, tensions applied as
//! given) and [`SwingWithWinches`] (state `[θ, ψ, θ̇, ψ̇, T1, T2, T3]`, each tension following its
//! command through a first-order winch lag with a rate limit).

mod hoist;
mod payload_model;
mod point_mass;
mod rigid_body;
mod tugger;

pub use hoist::HoistProfile;
pub use payload_model::{LawForces, PayloadModel, Pose, PoseAcceleration};
pub use point_mass::PointMass;
pub use rigid_body::{
    unwrap_angle, ElasticRope, HoistRope, Inertia, RigidBody, RigidLoad, RigidState, RopeForce,
    MAX_AXIAL_RIGIDITY, MAX_BODY_POINT, MAX_INERTIA, MAX_INERTIA_RATIO, MAX_ROPE_DAMPING,
};
pub use tugger::{ElasticTaglines, MAX_PAY_OUT_SPEED, MAX_SERVO_GAIN, MIN_PAY_OUT};

use nalgebra::{SVector, Vector3};

use crate::crane::{Crane, CraneKinematics, CraneRig};
use crate::frames::PointMotion;
use crate::ode::OdeSystem;
use crate::payload::Payload;
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::tagline::{KinematicsError, LineState};
use crate::validate::{check, ParamError};

/// Swing state `[θ, ψ, θ̇, ψ̇]` [rad, rad, rad/s, rad/s].
pub type SwingState<T> = SVector<T, 4>;
/// Swing state with winch tensions `[θ, ψ, θ̇, ψ̇, T1, T2, T3]` \[rad, rad/s, N\].
pub type WinchState<T> = SVector<T, 7>;

/// Index of θ in the state vectors.
pub const THETA: usize = 0;
/// Index of ψ in the state vectors.
pub const PSI: usize = 1;
/// Index of θ̇ in the state vectors.
pub const THETA_DOT: usize = 2;
/// Index of ψ̇ in the state vectors.
pub const PSI_DOT: usize = 3;
/// Index of the first winch tension in [`WinchState`].
pub const TENSION: usize = 4;

/// Why the swing model cannot be evaluated.
///
/// # Example
/// ```
/// use ttas::swing::SwingError;
/// let e = SwingError::SlackRope { t: 1.0, hoist_tension: -2.0 };
/// assert!(e.to_string().contains("slack"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SwingError {
    /// The hoist tension fell below its minimum: the rope goes slack.
    #[error("hoist rope slack at t = {t} s (F_R = {hoist_tension} N)")]
    SlackRope {
        /// Time \[s\].
        t: f64,
        /// Hoist tension found \[N\].
        hoist_tension: f64,
    },
    /// `|cos ψ|` fell below its threshold: the θ/ψ coordinates are singular.
    #[error("θ/ψ coordinates singular at t = {t} s (cos ψ = {cos_psi})")]
    Singular {
        /// Time \[s\].
        t: f64,
        /// `cos ψ` found.
        cos_psi: f64,
    },
    /// The hoist length is not positive (or not finite).
    #[error("hoist length {length} m at t = {t} s is not positive")]
    HoistLength {
        /// Time \[s\].
        t: f64,
        /// Length found \[m\].
        length: f64,
    },
    /// A tagline has zero length, or an input is not finite.
    #[error("tagline kinematics at t = {t} s: {source}")]
    Kinematics {
        /// Time \[s\].
        t: f64,
        /// The kinematic failure.
        source: KinematicsError,
    },
    /// A non-finite state was given, or the state overflows the equations.
    #[error("non-finite swing state or result at t = {t} s")]
    NonFinite {
        /// Time \[s\].
        t: f64,
    },
}

/// The rope's unit vector `u` and its partial derivatives `e_θ`, `e_ψ` for angles θ, ψ.
///
/// # Example
/// ```
/// let (u, e_theta, e_psi) = ttas::swing::rope_basis(0.0_f64, 0.0);
/// assert_eq!(u, nalgebra::Vector3::new(0.0, -0.0, -1.0));
/// assert_eq!(e_theta.x, 1.0);
/// assert_eq!(e_psi.y, -1.0);
/// ```
#[inline]
#[must_use]
pub fn rope_basis<T: Scalar>(theta: T, psi: T) -> (Vector3<T>, Vector3<T>, Vector3<T>) {
    let (st, ct) = crate::trig::sin_cos(theta);
    let (sp, cp) = crate::trig::sin_cos(psi);
    (
        Vector3::new(st * cp, -sp, -ct * cp),
        Vector3::new(ct * cp, T::zero(), st * cp),
        Vector3::new(-st * sp, -cp, ct * sp),
    )
}

/// Everything the model computes at one instant.
///
/// # Example
/// ```
/// use ttas::swing::{SwingModel, HoistProfile, SwingState};
/// use ttas::payload::Payload;
/// use ttas::crane::CraneConfig;
/// use ttas::ship::{ShipMotion, ShipMotionSource};
/// use ttas::crane::Crane;
/// struct Still;
/// impl ShipMotionSource<f64> for Still {
///     fn ship_motion(&self, _t: f64) -> ShipMotion<f64> { ShipMotion::at_rest() }
/// }
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///                             HoistProfile::constant(1.2).unwrap(), Still);
/// let out = model.evaluate(0.0, &SwingState::zeros(), &[0.0; 3]).unwrap();
/// assert!((out.hoist_tension - 25.0 * 9.8).abs() < 1e-9);
/// assert_eq!(out.theta_acc, 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SwingOutput<T: Scalar> {
    /// θ̈ \[rad/s²\].
    pub theta_acc: T,
    /// ψ̈ \[rad/s²\].
    pub psi_acc: T,
    /// Hoist tension `F_R` \[N\].
    pub hoist_tension: T,
    /// Payload position, velocity and acceleration (inertial).
    pub payload: PointMotion<T>,
    /// Jib head D, exits F, N, S and the crane frame (inertial).
    pub crane: CraneKinematics<T>,
    /// Taglines 1–3: length, direction, rates.
    pub lines: [LineState<T>; 3],
    /// Tensions applied \[N\] (negative inputs clamped to 0: taglines only pull).
    pub tensions: [T; 3],
    /// Tagline resultant `f = Σ T_i e_i` \[N\].
    pub resultant: Vector3<T>,
    /// Hoist length `l`, rate `l̇`, acceleration `l̈` \[m, m/s, m/s²\].
    pub hoist: [T; 3],
}

/// The swing model: crane, crane configuration, payload parameters, hoist profile and ship motion.
///
/// [`SwingModel::evaluate`] is the one place the equations of the [module docs](self) are
/// computed; the ODE systems [`SwingSystem`] and [`SwingWithWinches`] wrap it.
///
/// # Example
/// See [`SwingOutput`].
#[derive(Debug, Clone)]
pub struct SwingModel<T: Scalar, S> {
    /// The crane, with its fast path when its frame is fixed in the ship.
    rig: CraneRig<T>,
    /// The payload on its hoist rope.
    point: PointMass<T>,
    ship: S,
}

impl<T: Scalar, S: ShipMotionSource<T>> SwingModel<T, S> {
    /// Bundles the parts of the model (and, when the crane frame moves with the ship, computes
    /// the crane points in ship coordinates once for the lean RHS path).
    ///
    /// # Example
    /// See [`SwingOutput`].
    pub fn new(crane: Crane<T>, payload: Payload<T>, hoist: HoistProfile<T>, ship: S) -> Self {
        Self::from_parts(CraneRig::new(crane), PointMass::new(payload, hoist), ship)
    }

    /// The model of the crane `rig`, the point-mass payload `point` and the ship motion `ship`.
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::{Crane, CraneRig}, payload::Payload, ship::ShipMotion, swing::*};
    /// let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// let m = SwingModel::from_parts(CraneRig::new(Crane::<f64>::paper()), pm, ShipMotion::at_rest());
    /// assert_eq!(*m.point_mass(), pm);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn from_parts(rig: CraneRig<T>, point: PointMass<T>, ship: S) -> Self {
        Self { rig, point, ship }
    }

    /// The crane, the payload model and the ship motion ([`SwingModel::from_parts`] back).
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::Crane, payload::Payload, ship::ShipMotion, swing::*};
    /// let m = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, ShipMotion::at_rest());
    /// let (rig, pm, ship) = m.clone().into_parts();
    /// assert_eq!(SwingModel::from_parts(rig, pm, ship).payload(), m.payload());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn into_parts(self) -> (CraneRig<T>, PointMass<T>, S) {
        (self.rig, self.point, self.ship)
    }

    /// The same model over a borrowed ship motion (nothing is cloned but the small parameter
    /// structs).
    ///
    /// # Example
    /// ```
    /// # use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
    /// let q = SwingState::new(0.1, 0.0, 0.0, 0.0);
    /// let a = m.accelerations(0.3_f64, &q, &[10.0; 3])?;
    /// assert_eq!(m.borrowed().accelerations(0.3, &q, &[10.0; 3])?, a);
    /// # Ok::<(), SwingError>(())
    /// ```
    #[must_use]
    pub fn borrowed(&self) -> SwingModel<T, &S> {
        SwingModel {
            rig: self.rig,
            point: self.point,
            ship: &self.ship,
        }
    }

    /// The same model over another ship-motion source `ship` (nothing else changes; the
    /// crane's precomputed points do not depend on the ship). [`SwingModel::borrowed`] is
    /// `with_ship(self.ship())`; a closed loop wraps the source in a [`crate::ship::Memo`].
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::Crane, payload::Payload, ship::*, swing::*};
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let memo = m.with_ship(Memo::new(m.ship()));
    /// let q = SwingState::new(0.1, 0.0, 0.0, 0.0);
    /// assert_eq!(memo.accelerations(0.3_f64, &q, &[10.0; 3])?, m.accelerations(0.3, &q, &[10.0; 3])?);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_ship<S2: ShipMotionSource<T>>(&self, ship: S2) -> SwingModel<T, S2> {
        SwingModel {
            rig: self.rig,
            point: self.point,
            ship,
        }
    }

    /// The crane (geometry and chain order).
    ///
    /// # Example
    /// ```
    /// # use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// let m = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
    /// assert_eq!(m.crane().order(), ChainOrder::Paper);
    /// assert_eq!(m.crane().config().slew(), 0.0);
    /// assert_eq!(m.payload().mass(), 25.0);
    /// assert_eq!(m.hoist().at(0.0)[0], 1.2);
    /// assert_eq!(m.ship().omega(), SineExcitation::<f64>::paper_condition(1).unwrap().omega());
    /// ```
    #[must_use]
    pub fn crane(&self) -> &Crane<T> {
        self.rig.crane()
    }

    /// The crane with its fast path (example: [`SwingModel::from_parts`]).
    #[must_use]
    pub fn rig(&self) -> &CraneRig<T> {
        &self.rig
    }

    /// The payload model (example: [`SwingModel::from_parts`]).
    #[must_use]
    pub fn point_mass(&self) -> &PointMass<T> {
        &self.point
    }

    /// The payload (example: [`SwingModel::crane`]).
    #[must_use]
    pub fn payload(&self) -> &Payload<T> {
        self.point.payload()
    }

    /// The same model with another validity threshold on `|cos ψ|` (default 0.05: ψ within
    /// ±87.1°); states below it are refused with [`SwingError::Singular`].
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `min_cos_psi` outside `\[1e-6, 0.99\]`.
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::Crane, payload::Payload, ship::ShipMotion, swing::*};
    /// let m = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, ShipMotion::at_rest());
    /// assert_eq!(m.min_cos_psi(), 0.05);
    /// assert!(m.clone().with_min_cos_psi(0.0).is_err());
    /// assert_eq!(m.with_min_cos_psi(0.2)?.min_cos_psi(), 0.2);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_min_cos_psi(mut self, c: T) -> Result<Self, ParamError> {
        self.point = self.point.with_min_cos_psi(c)?;
        Ok(self)
    }

    /// The validity threshold on `|cos ψ|` (example: [`SwingModel::with_min_cos_psi`]).
    #[must_use]
    pub fn min_cos_psi(&self) -> T {
        self.point.min_cos_psi()
    }

    /// Hoist length profile (example: [`SwingModel::crane`]).
    #[must_use]
    pub fn hoist(&self) -> &HoistProfile<T> {
        self.point.hoist()
    }

    /// Ship motion (example: [`SwingModel::crane`]).
    #[must_use]
    pub fn ship(&self) -> &S {
        &self.ship
    }

    /// Ship motion, mutable (it enters no precomputed quantity).
    ///
    /// # Example
    /// ```
    /// # use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// let mut m = SwingModel::new(Crane::<f64>::paper(),
    ///     Payload::paper(), HoistProfile::constant(1.2).unwrap(), ShipMotion::at_rest());
    /// m.ship_mut().angle.x = 0.1;
    /// assert!(m.crane_kinematics(0.0).jib_head.position.y < 0.0);
    /// ```
    pub fn ship_mut(&mut self) -> &mut S {
        &mut self.ship
    }

    /// The crane's kinematics at time `t`.
    ///
    /// # Example
    /// ```
    /// # use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
    /// assert!(m.crane_kinematics(0.0_f64).jib_head.velocity.norm() > 0.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn crane_kinematics(&self, t: T) -> CraneKinematics<T> {
        self.rig.kinematics(&self.ship.ship_motion(t))
    }

    /// Payload position and velocity at time `t` for swing state `y` (acceleration left zero;
    /// see [`payload_motion`]).
    ///
    /// # Example
    /// ```
    /// # use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
    /// let p = m.payload_motion_at(0.0_f64, &SwingState::zeros());
    /// let d = m.crane_kinematics(0.0).jib_head;
    /// assert!((d.position.z - p.position.z - 1.2).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn payload_motion_at(&self, t: T, y: &SwingState<T>) -> PointMotion<T> {
        let k = self.crane_kinematics(t);
        payload_motion(&k.jib_head, [y[0], y[1], y[2], y[3]], self.hoist().at(t))
    }

    /// Lengths and length rates `(L_i, L̇_i)` of the three taglines at time `t` for swing state
    /// `q` — what the winch encoders see — from the kinematics alone (no tensions, no dynamics).
    ///
    /// # Errors
    /// [`SwingError`]: singular coordinates, non-positive hoist length, a payload at an exit,
    /// non-finite state.
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::Crane, payload::Payload, ship::SineExcitation, swing::*};
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let q = SwingState::new(0.1, 0.0, 0.3, 0.0);
    /// let lines = m.line_lengths_and_rates(0.5_f64, &q)?;
    /// let full = m.evaluate(0.5, &q, &[0.0; 3])?;
    /// for (i, (l, r)) in lines.iter().enumerate() {
    ///     assert!((l - full.lines[i].length).abs() < 1e-12 && (r - full.lines[i].rate).abs() < 1e-12);
    /// }
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn line_lengths_and_rates(
        &self,
        t: T,
        q: &SwingState<T>,
    ) -> Result<[(T, T); 3], SwingError> {
        self.point
            .line_lengths_and_rates(t, q, &self.crane_kinematics(t))
    }

    /// Evaluates the model for swing state `q = [θ, ψ, θ̇, ψ̇]` (the first four components of
    /// either state type) and tagline tensions `tensions` \[N\] at time `t`.
    ///
    /// # Errors
    /// [`SwingError`]: singular coordinates, non-positive hoist length, zero-length tagline,
    /// non-finite state. A slack rope is not an error here (`hoist_tension < 0` is returned).
    ///
    /// # Example
    /// See [`SwingOutput`].
    pub fn evaluate(
        &self,
        t: T,
        q: &SwingState<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError> {
        self.point
            .evaluate(t, q, &self.crane_kinematics(t), tensions)
    }

    /// The angular accelerations and hoist tension only: what the ODE right-hand side needs.
    ///
    /// This is the lean path: it computes the jib head's motion and the exits seen from it,
    /// `Q_i − D` ([`crate::crane::CraneRig::view`]: on the crane mounted in ship coordinates when
    /// its frame is fixed in the ship, [`Crane::kinematics`] otherwise), the tagline vectors
    /// `Q_i − P = (Q_i − D) − l·u` and their pulls, not their rates. It
    /// does not check `t` and `q` up front: a non-finite input reaches θ̈ or ψ̈ through IEEE
    /// arithmetic and is reported there.
    ///
    /// # Errors
    /// As [`SwingModel::evaluate`], for the same inputs; with a non-finite input the variant may
    /// differ ([`SwingError::Singular`] when ψ is also singular, where `evaluate` reports
    /// [`SwingError::NonFinite`] first).
    ///
    /// # Example
    /// ```
    /// # use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
    /// let q = SwingState::new(0.1, -0.05, 0.2, 0.1);
    /// let [theta_acc, psi_acc, f_r]: [f64; 3] = m.accelerations(0.7, &q, &[20.0, 15.0, 12.0])?;
    /// let full = m.evaluate(0.7, &q, &[20.0, 15.0, 12.0])?;
    /// assert!((theta_acc - full.theta_acc).abs() < 1e-12);
    /// assert!((psi_acc - full.psi_acc).abs() < 1e-12 && (f_r - full.hoist_tension).abs() < 1e-9);
    /// # Ok::<(), SwingError>(())
    /// ```
    #[inline]
    pub fn accelerations(
        &self,
        t: T,
        q: &SwingState<T>,
        tensions: &[T; 3],
    ) -> Result<[T; 3], SwingError> {
        self.lean::<true>(t, q, tensions)
    }

    /// [`SwingModel::accelerations`] without `F_R` (returned as zero and not checked): what the
    /// ODE right-hand sides need.
    #[inline(always)]
    fn lean<const HOIST: bool>(
        &self,
        t: T,
        q: &SwingState<T>,
        tensions: &[T; 3],
    ) -> Result<[T; 3], SwingError> {
        // The ship's motion first: its chain (t → sin ωt → the ship's rotation → D̈ and the
        // exits) is the longest of the RHS.
        let ship = self.ship.ship_motion(t);
        let view = self.rig.view::<false>(&ship);
        self.point.lean::<HOIST>(t, q, &view, tensions)
    }

    /// θ̈, ψ̈ and `F_R` with the tagline tensions a function of the state's line kinematics:
    /// `tensions(ship, hoist, lines)` receives the ship's motion at `t`, the hoist state
    /// `[l, l̇, l̈]` and the three taglines (length, unit direction towards the exit, length rate;
    /// `acceleration` is zero, because `L̈_i` depends on the tensions being decided) and returns
    /// the tensions \[N\]; negative or non-finite ones are applied as zero (taglines only pull).
    /// Returns `([θ̈, ψ̈, F_R], tensions applied)`.
    ///
    /// This is the lean path of [`SwingModel::accelerations`] with the line rates added: the
    /// ship's motion, the jib head and the exits seen from it (with their rates) are computed
    /// once per call, on [`crate::crane::MountedCrane`] when the crane frame is fixed in the ship. It is what
    /// a tension law evaluated inside the right-hand side needs (the closed loop's continuous
    /// mode, `crate::simulation::LawEvaluation::Continuous`), at the cost of one
    /// [`SwingModel::accelerations`] plus the three rates.
    ///
    /// # Errors
    /// As [`SwingModel::accelerations`].
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::Crane, payload::Payload, ship::SineExcitation, swing::*};
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let q = SwingState::new(0.1, -0.05, 0.2, 0.1);
    /// // A damper on each line's rate, T_i = 30 + 200 L̇_i:
    /// let (acc, tensions) = m.accelerations_with(0.7_f64, &q, |_ship, _hoist, lines| {
    ///     lines.map(|l| 30.0 + 200.0 * l.rate)
    /// })?;
    /// let full = m.evaluate(0.7, &q, &tensions)?;
    /// for i in 0..3 {
    ///     assert!((tensions[i] - (30.0 + 200.0 * full.lines[i].rate).max(0.0)).abs() < 1e-9);
    /// }
    /// assert!((acc[0] - full.theta_acc).abs() < 1e-9 && (acc[2] - full.hoist_tension).abs() < 1e-6);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    pub fn accelerations_with<F>(
        &self,
        t: T,
        q: &SwingState<T>,
        tensions: F,
    ) -> Result<([T; 3], [T; 3]), SwingError>
    where
        F: FnOnce(&crate::ship::ShipMotion<T>, &[T; 3], &[LineState<T>; 3]) -> [T; 3],
    {
        self.lean_with::<true, F>(t, q, tensions)
    }

    /// [`SwingModel::accelerations_with`]; `HOIST = false` (the RHS) returns `F_R` as zero.
    #[inline(always)]
    pub(crate) fn lean_with<const HOIST: bool, F>(
        &self,
        t: T,
        q: &SwingState<T>,
        tensions: F,
    ) -> Result<([T; 3], [T; 3]), SwingError>
    where
        F: FnOnce(&crate::ship::ShipMotion<T>, &[T; 3], &[LineState<T>; 3]) -> [T; 3],
    {
        let ship = self.ship.ship_motion(t);
        let view = self.rig.view::<true>(&ship);
        let (acc, applied, _) =
            self.point
                .lean_with::<HOIST, _>(t, q, &view, |_, hoist, lines| {
                    tensions(&ship, hoist, lines)
                })?;
        Ok((acc, applied))
    }
}

/// Payload position and velocity `P = D + l u`, `Ṗ = Ḋ + l̇ u + l (e_θ θ̇ + e_ψ ψ̇)` from the jib
/// head motion `d`, the swing state `[θ, ψ, θ̇, ψ̇]` and the hoist state `[l, l̇, l̈]`.
/// The acceleration is left zero (it needs the forces: see [`SwingModel::evaluate`]).
///
/// # Example
/// ```
/// use ttas::frames::PointMotion;
/// let d = PointMotion::at_rest(nalgebra::Vector3::zeros());
/// let p = ttas::swing::payload_motion(&d, [0.0_f64, 0.0, 1.0, 0.0], [2.0, 0.0, 0.0]);
/// assert_eq!(p.velocity.x, 2.0);
/// ```
#[inline]
#[must_use]
pub fn payload_motion<T: Scalar>(d: &PointMotion<T>, q: [T; 4], hoist: [T; 3]) -> PointMotion<T> {
    let (u, e_theta, e_psi) = rope_basis(q[0], q[1]);
    PointMotion {
        position: d.position + u * hoist[0],
        velocity: d.velocity + u * hoist[1] + (e_theta * q[2] + e_psi * q[3]) * hoist[0],
        acceleration: Vector3::zeros(),
    }
}

/// The swing model as an ODE with state `[θ, ψ, θ̇, ψ̇]` and tensions held at
/// [`SwingSystem::tensions`] (the caller changes them between integration intervals, as a
/// controller's sample-and-hold does).
///
/// # Example
/// ```
/// use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
/// use ttas::ode::OdeSystem;
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
/// let sys = SwingSystem { model, tensions: [0.0; 3] };
/// let mut dy = SwingState::<f64>::zeros();
/// sys.rhs(0.0, &SwingState::zeros(), &mut dy).unwrap();
/// assert!(dy[THETA_DOT].abs() > 0.0); // the ship's motion starts the swing
/// ```
#[derive(Debug, Clone)]
pub struct SwingSystem<T: Scalar, S> {
    /// The model.
    pub model: SwingModel<T, S>,
    /// Tagline tensions applied \[N\].
    pub tensions: [T; 3],
}

impl<T: Scalar, S: ShipMotionSource<T>> OdeSystem<T, 4> for SwingSystem<T, S> {
    type Error = SwingError;
    #[inline]
    fn rhs(&self, t: T, y: &SwingState<T>, dydt: &mut SwingState<T>) -> Result<(), SwingError> {
        let [theta_acc, psi_acc, _] = self.model.lean::<false>(t, y, &self.tensions)?;
        *dydt = SwingState::new(y[2], y[3], theta_acc, psi_acc);
        Ok(())
    }
}

/// Winch actuator model: first-order lag `Ṫ = (T_cmd − T)/τ` with `|Ṫ| ≤ rate_max`.
///
/// # Example
/// ```
/// use ttas::swing::WinchParams;
/// let w = WinchParams::new(0.1_f64, 1000.0).unwrap();
/// assert_eq!(w.tension_rate(10.0, 0.0), 100.0);
/// assert_eq!(w.tension_rate(1000.0, 0.0), 1000.0); // rate-limited
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchParams<T: Scalar> {
    tau: T,
    rate_max: T,
}

impl<T: Scalar> WinchParams<T> {
    /// Shortest accepted time constant `tau` \[s\]: 1 ms. A winch drive (motor, gearbox, drum
    /// and the tagline's own elasticity) responds in tens to hundreds of milliseconds; a lag
    /// below 1 ms is not a winch but an ideal actuator (`simulation::Actuators::Ideal` models
    /// that without the stiffness). The lag's eigenvalue `−1/τ` sets the integrator's step: at
    /// `τ = 1e-13` s a 0.2 s run took 7.9 million steps.
    pub const MIN_TAU: f64 = 1e-3;
    /// Longest accepted time constant `tau` \[s\]: 1000 s (a drive that needs a quarter of an
    /// hour to follow its command does not take part in anti-swing control).
    pub const MAX_TAU: f64 = 1e3;
    /// Largest accepted tension rate limit `rate_max` \[N/s\]: 1e9. The largest offshore
    /// cranes hold loads near 2e8 N and change a line tension over seconds, below 1e8 N/s; the
    /// bound keeps `rate_max · τ` and the rate-limited tensions finite in `f32`.
    pub const MAX_RATE: f64 = 1e9;

    /// Time constant `tau` \[s\] in `[`[`MIN_TAU`](Self::MIN_TAU)`,`
    /// [`MAX_TAU`](Self::MAX_TAU)`]` (1 ms … 1000 s) and tension rate limit `rate_max` \[N/s\]
    /// in `(0,` [`MAX_RATE`](Self::MAX_RATE)`]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `tau` or `rate_max` (not finite, not positive or out of range).
    ///
    /// # Example
    /// ```
    /// use ttas::{swing::WinchParams, ParamError};
    /// assert!(WinchParams::new(0.0_f64, 100.0).is_err());
    /// assert!(matches!(WinchParams::new(1e-13_f64, 1000.0),
    ///                  Err(ParamError::OutOfRange { field: "tau", .. })));
    /// assert!(matches!(WinchParams::new(0.1_f64, 1e12),
    ///                  Err(ParamError::OutOfRange { field: "rate_max", .. })));
    /// ```
    pub fn new(tau: T, rate_max: T) -> Result<Self, ParamError> {
        let tau = check::positive("tau", tau)?;
        let rate_max = check::positive("rate_max", rate_max)?;
        Ok(Self {
            tau: check::in_range("tau", tau, Self::MIN_TAU, Self::MAX_TAU)?,
            rate_max: check::in_range("rate_max", rate_max, 0.0, Self::MAX_RATE)?,
        })
    }

    /// Time constant \[s\].
    #[must_use]
    pub fn tau(&self) -> T {
        self.tau
    }
    /// Rate limit \[N/s\].
    #[must_use]
    pub fn rate_max(&self) -> T {
        self.rate_max
    }

    /// `dT/dt` for command `cmd` and actual tension `actual`.
    #[inline]
    #[must_use]
    pub fn tension_rate(&self, cmd: T, actual: T) -> T {
        let r = (cmd - actual) / self.tau;
        r.max(-self.rate_max).min(self.rate_max)
    }
}

/// The swing model with three winches: state `[θ, ψ, θ̇, ψ̇, T1, T2, T3]`; the tensions follow
/// [`SwingWithWinches::command`] through [`WinchParams`].
///
/// # Example
/// ```
/// use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
/// use ttas::ode::OdeSystem;
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
/// let sys = SwingWithWinches { model, winch: WinchParams::new(0.1, 1000.0).unwrap(),
///                              command: [20.0; 3] };
/// let mut dy = WinchState::zeros();
/// sys.rhs(0.0, &WinchState::zeros(), &mut dy).unwrap();
/// assert_eq!(dy[TENSION], 200.0);
/// ```
#[derive(Debug, Clone)]
pub struct SwingWithWinches<T: Scalar, S> {
    /// The model.
    pub model: SwingModel<T, S>,
    /// The winches' dynamics.
    pub winch: WinchParams<T>,
    /// Commanded tensions \[N\], held between controller samples.
    pub command: [T; 3],
}

impl<T: Scalar, S: ShipMotionSource<T>> OdeSystem<T, 7> for SwingWithWinches<T, S> {
    type Error = SwingError;
    #[inline]
    fn rhs(&self, t: T, y: &WinchState<T>, dydt: &mut WinchState<T>) -> Result<(), SwingError> {
        let q = SwingState::new(y[0], y[1], y[2], y[3]);
        let tensions = [y[TENSION], y[TENSION + 1], y[TENSION + 2]];
        let [theta_acc, psi_acc, _] = self.model.lean::<false>(t, &q, &tensions)?;
        let w = &self.winch;
        *dydt = WinchState::from_column_slice(&[
            y[2],
            y[3],
            theta_acc,
            psi_acc,
            w.tension_rate(self.command[0], tensions[0]),
            w.tension_rate(self.command[1], tensions[1]),
            w.tension_rate(self.command[2], tensions[2]),
        ]);
        Ok(())
    }
}
