//! The seam between the closed loop and the payload: [`PayloadModel`] owns what is specific to
//! the payload — its state (dimension `Q` and layout), its right-hand side given the crane's
//! points and the tagline tensions, its events, its outputs and its statics — so that the loop
//! ([`crate::simulation::Plant`]) is written once for every payload model.
//!
//! ```text
//! the loop gives          ship motion → crane view  (D, Ḋ, D̈; Q_i − D; d(Q_i − D)/dt)
//!                         tensions T_i (winch states, held commands, or a law's output)
//! the model answers       q̇ = f(t, q, view, T)                    derivative / derivative_with
//!                         F_R, L̇_i (slack and speed events)       forces
//!                         singular-coordinate margin              singular_margin
//!                         the outputs (pose, lines, F_R, angles)  output
//!                         the statics margin                      statics_margin
//! ```
//!
//! The outputs are general: the payload's position and velocity, the hoist rope's angles
//! `[θ, ψ, θ̇, ψ̇]` (the definitions of [`crate::swing`], whatever the payload's own state is),
//! the hoist state and tension, and every tagline's length, direction, rate and tension
//! ([`SwingOutput`]). A law, the sensors and the estimator see only these.
//!
//! A model with an attitude reports its pose and twist as well ([`PayloadModel::pose`],
//! [`Pose`]; `None` by default).
//!
//! The point mass ([`PointMass`], `Q = 4`) is the first implementation, the rigid body
//! ([`super::RigidBody`], `Q = 13`) the second; a test model in
//! `tests/it/common/planar.rs` (a pendulum confined to the jib plane, `Q = 2`) runs through the
//! same loop without any change to it.

use nalgebra::{SVector, UnitQuaternion, Vector3};

use crate::crane::{CraneKinematics, CraneView};
use crate::frames::PointMotion;
use crate::scalar::{lit, to_f64, Scalar};
use crate::statics::{margin_while_swinging, TensionBounds};
use crate::tagline::LineState;
use crate::validate::{check, ParamError};

use super::point_mass::PointMass;
use super::{SwingError, SwingOutput, SwingState};

/// What a right-hand side with the tensions decided inside it returns besides the derivative.
///
/// # Example
/// ```
/// let f = ttas::swing::LawForces { applied: [1.0_f64; 3], hoist_tension: 0.0, rates: [0.0; 3] };
/// assert_eq!(f.applied[0], 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawForces<T: Scalar> {
    /// Tensions applied \[N\] (the closure's output, negative or non-finite entries as zero).
    pub applied: [T; 3],
    /// Hoist tension `F_R` \[N\] (zero unless asked for).
    pub hoist_tension: T,
    /// Tagline length rates `L̇_i` \[m/s\].
    pub rates: [T; 3],
}

/// A payload's pose and twist: the centre of mass's position and velocity (inertial), the
/// attitude (the active rotation from body to inertial axes) and the body angular velocity;
/// what a model with an attitude reports through [`PayloadModel::pose`].
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -2.5_f64);
/// let pose = ttas::swing::Pose { position: Vector3::zeros(), velocity: Vector3::zeros(),
///     attitude: yawed, angular_velocity: Vector3::new(0.0, 0.0, 0.4) };
/// assert!((pose.yaw() + 2.5).abs() < 1e-15);
/// assert!((pose.yaw_rate() - 0.4).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose<T: Scalar> {
    /// Centre of mass \[m\] (inertial).
    pub position: Vector3<T>,
    /// Its velocity \[m/s\] (inertial).
    pub velocity: Vector3<T>,
    /// Attitude: body to inertial axes.
    pub attitude: UnitQuaternion<T>,
    /// Angular velocity \[rad/s\] in body axes.
    pub angular_velocity: Vector3<T>,
}

impl<T: Scalar> Pose<T> {
    /// The yaw of the load \[rad\], in `(−π, π]`: the heading of the body x axis in the
    /// horizontal plane, `atan2(x_w,y, x_w,x)` with `x_w = R e_x` (positive from `x0` towards
    /// `y0`; `docs/conventions.md`); 0 where the body x axis is vertical. Unwrap a sampled
    /// yaw with [`crate::swing::unwrap_angle`].
    ///
    /// # Example
    /// See [`Pose`].
    #[must_use]
    pub fn yaw(&self) -> T {
        let x = self.attitude * Vector3::x();
        if x.x * x.x + x.y * x.y > T::zero() {
            x.y.atan2(x.x)
        } else {
            // atan2(±0, −0) would be ±π.
            T::zero()
        }
    }

    /// The yaw's rate \[rad/s\]: `(x_w × ẋ_w)·z0 / (x_w,x² + x_w,y²)` with `ẋ_w = ω_w × x_w`;
    /// 0 where the body x axis is vertical.
    ///
    /// # Example
    /// See [`Pose`].
    #[must_use]
    pub fn yaw_rate(&self) -> T {
        let x = self.attitude * Vector3::x();
        let x_dot = (self.attitude * self.angular_velocity).cross(&x);
        let h2 = x.x * x.x + x.y * x.y;
        if h2 > T::zero() {
            (x.x * x_dot.y - x.y * x_dot.x) / h2
        } else {
            T::zero()
        }
    }

    /// The angular velocity in inertial axes \[rad/s\].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let pitched = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), core::f64::consts::FRAC_PI_2);
    /// let pose = ttas::swing::Pose { position: Vector3::zeros(), velocity: Vector3::zeros(),
    ///     attitude: pitched, angular_velocity: Vector3::new(1.0, 0.0, 0.0) };
    /// assert!((pose.angular_velocity_inertial() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn angular_velocity_inertial(&self) -> Vector3<T> {
        self.attitude * self.angular_velocity
    }
}

/// A load's accelerations at one instant, what a load-mounted IMU senses besides the pose:
/// the body angular acceleration `ω̇` (body axes) and the centre of mass's inertial
/// acceleration `a_cm` (inertial axes); what a model with an attitude reports through
/// [`PayloadModel::pose_acceleration`].
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// let a = ttas::swing::PoseAcceleration { angular: Vector3::zeros(), linear: Vector3::new(0.0, 0.0, -0.1_f64) };
/// assert_eq!(a.linear.z, -0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseAcceleration<T: Scalar> {
    /// Body angular acceleration `ω̇` \[rad/s²\] (body axes).
    pub angular: Vector3<T>,
    /// Acceleration of the centre of mass \[m/s²\] (inertial axes).
    pub linear: Vector3<T>,
}

/// A payload model behind the closed loop's seam (see the [module docs](crate::swing)). State
/// dimension `Q`; the loop appends the three winch tensions after it when it models winches.
///
/// Implementations must not allocate, and must return finite values or a [`SwingError`].
///
/// # Example
/// ```
/// use ttas::crane::{Crane, CraneRig};
/// use ttas::payload::Payload;
/// use ttas::ship::ShipMotion;
/// use ttas::swing::{HoistProfile, PayloadModel, PointMass, SwingState};
/// let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2)?);
/// let rig = CraneRig::new(Crane::<f64>::paper());
/// let ship = ShipMotion::at_rest();
/// let q = SwingState::new(0.1, 0.0, 0.0, 0.0);
/// let mut dq = SwingState::zeros();
/// pm.derivative(0.0, &q, &rig.view::<false>(&ship), &[0.0; 3], &mut dq)?;
/// assert!(dq[2] < 0.0); // the pendulum swings back
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait PayloadModel<T: Scalar, const Q: usize>: Clone {
    /// A short name for messages.
    fn name(&self) -> &'static str;

    /// Checks an initial state.
    ///
    /// # Errors
    /// [`ParamError`] naming `initial_state` for a state the model cannot start from.
    fn check_state(&self, y: &SVector<T, Q>) -> Result<(), ParamError>;

    /// The hoist rope's angles and rates `[θ, ψ, θ̇, ψ̇]` in state `y`.
    fn rope_angles(&self, y: &SVector<T, Q>) -> SwingState<T>;

    /// The hoist state `[l, l̇, l̈]` at `t` (the length a law's at-rest probe uses).
    fn hoist(&self, t: T) -> [T; 3];

    /// The derivative `dy` at `(t, y)` for the crane `view` and the tagline tensions applied
    /// \[N\] (non-negative).
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    fn derivative(
        &self,
        t: T,
        y: &SVector<T, Q>,
        view: &CraneView<T>,
        tensions: &[T; 3],
        dy: &mut SVector<T, Q>,
    ) -> Result<(), SwingError>;

    /// The derivative with the tensions a function of the state's line kinematics:
    /// `tensions(rope, hoist, lines)` gets the rope angles, the hoist state and the taglines
    /// (`L̈_i` zero) and returns the tensions. `view` carries the exit rates; `HOIST` asks for
    /// `F_R` (the events) as well.
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    fn derivative_with<const HOIST: bool, F>(
        &self,
        t: T,
        y: &SVector<T, Q>,
        view: &CraneView<T>,
        tensions: F,
        dy: &mut SVector<T, Q>,
    ) -> Result<LawForces<T>, SwingError>
    where
        F: FnOnce(&SwingState<T>, &[T; 3], &[LineState<T>; 3]) -> [T; 3];

    /// The taglines at `(t, y)` (length `L_i` and rate `L̇_i` from the crane's exit `N_i` to
    /// the line's attachment point on the payload; `L̈_i` zero): what elastic taglines
    /// ([`crate::swing::ElasticTaglines`]) need before the tensions are known. `view` carries
    /// the exit rates. The default reads them from [`PayloadModel::derivative_with`] (the lines
    /// it hands its tension function are these, for every model), its derivative discarded.
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, CraneRig};
    /// use ttas::{payload::Payload, ship::ShipMotion};
    /// use ttas::swing::{HoistProfile, PayloadModel, PointMass, SwingState};
    /// let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// let rig = CraneRig::new(Crane::<f64>::paper());
    /// let view = rig.view::<true>(&ShipMotion::at_rest());
    /// let lines = pm.lines(0.0, &SwingState::zeros(), &view)?;
    /// assert!(lines.iter().all(|l| l.length > 0.0 && l.rate == 0.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn lines(
        &self,
        t: T,
        y: &SVector<T, Q>,
        view: &CraneView<T>,
    ) -> Result<[LineState<T>; 3], SwingError> {
        let mut seen = None;
        let mut dy = SVector::<T, Q>::zeros();
        self.derivative_with::<false, _>(
            t,
            y,
            view,
            |_, _, lines| {
                seen = Some(*lines);
                [T::zero(); 3]
            },
            &mut dy,
        )?;
        seen.ok_or(SwingError::NonFinite { t: to_f64(t) })
    }

    /// `(F_R, [L̇_1, L̇_2, L̇_3])` at `(t, y)` for the crane's kinematics and the tensions: what
    /// the slack-rope and speed-limit events watch.
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    fn forces(
        &self,
        t: T,
        y: &SVector<T, Q>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<(T, [T; 3]), SwingError>;

    /// How far state `y` is from the model's singular coordinates, against `threshold` (the
    /// loop's event: it stops where this falls through zero).
    fn singular_margin(&self, y: &SVector<T, Q>, threshold: T) -> T;

    /// Every output at `(t, y)` (see [`SwingOutput`]).
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    fn output(
        &self,
        t: T,
        y: &SVector<T, Q>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError>;

    /// The largest margin to the statics feasibility interval at the output `out` \[N\]
    /// (negative: not statically holdable within `bounds`), `None` where degenerate.
    fn statics_margin(&self, out: &SwingOutput<T>, bounds: &TensionBounds<T>) -> Option<T>;

    /// Projects the state `y` at the end of an accepted step back onto the model's manifold;
    /// the loop's integrator calls it once after each accepted step
    /// ([`OdeSystem::project`](crate::ode::OdeSystem::project)). The default leaves `y`
    /// unchanged (the point mass: its trajectories are those without the hook, bit for bit);
    /// the rigid body renormalises its quaternion.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PayloadModel, PointMass, SwingState}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// let mut q = SwingState::new(0.1, 0.2, 0.3, 0.4);
    /// pm.project(&mut q);
    /// assert_eq!(q, SwingState::new(0.1, 0.2, 0.3, 0.4));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[inline(always)]
    fn project(&self, y: &mut SVector<T, Q>) {
        let _ = y;
    }

    /// The payload's pose and twist in state `y` with the jib head's motion `jib_head`, for
    /// a model with an attitude (`None`, the default, for one without: the point mass).
    ///
    /// # Example
    /// ```
    /// use ttas::frames::PointMotion;
    /// use ttas::{payload::Payload, swing::{HoistProfile, PayloadModel, PointMass, SwingState}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// assert!(pm.pose(&SwingState::zeros(), &PointMotion::at_rest(nalgebra::Vector3::zeros())).is_none());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    fn pose(&self, y: &SVector<T, Q>, jib_head: &PointMotion<T>) -> Option<Pose<T>> {
        let _ = (y, jib_head);
        None
    }

    /// The load's accelerations at `(t, y)` for the crane `view` and the applied tagline
    /// tensions \[N\] (the model's own derivative), for a model with an attitude; `Ok(None)`,
    /// the default, for one without (the point mass). With [`PayloadModel::pose`] it is what a
    /// load-mounted IMU looks at ([`crate::sensors::LoadTruth`]).
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::{Crane, CraneRig}, payload::Payload, ship::ShipMotion};
    /// use ttas::swing::{HoistProfile, PayloadModel, PointMass, SwingState};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// let view = CraneRig::new(Crane::paper()).view::<false>(&ShipMotion::at_rest());
    /// assert!(pm.pose_acceleration(0.0, &SwingState::zeros(), &view, &[0.0; 3])?.is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn pose_acceleration(
        &self,
        t: T,
        y: &SVector<T, Q>,
        view: &CraneView<T>,
        tensions: &[T; 3],
    ) -> Result<Option<PoseAcceleration<T>>, SwingError> {
        let _ = (t, y, view, tensions);
        Ok(None)
    }

    /// The rigid load's geometry (hook, tagline attachments, mass) for a model with an
    /// attitude, `None` (the default) for one without: what a load-attitude filter in the loop
    /// is built from.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PayloadModel, PointMass}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// assert!(pm.rigid_load().is_none());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    fn rigid_load(&self) -> Option<&super::RigidLoad<T>> {
        None
    }

    /// Whether the hoist rope going slack (its tension `F_R` through the loop's slack
    /// threshold) ends a run: `true` (the default) for an inextensible rope, whose model does
    /// not hold without tension; `false` for a model whose rope can go slack and snap taut again
    /// (an elastic rope), where the loop neither stops at the crossing nor refuses to start
    /// from a slack state.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PayloadModel, PointMass}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// assert!(pm.slack_ends_run());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    fn slack_ends_run(&self) -> bool {
        true
    }
}

/// The bounds of the point mass's initial state ([`PayloadModel::check_state`]).
impl<T: Scalar> PointMass<T> {
    /// The factor on the pendulum's figure in [`PointMass::max_initial_rate`]: 10.
    pub const INITIAL_RATE_FACTOR: f64 = 10.0;
    /// The gravity \[m/s²\] the rate bound uses at least (standard gravity): a payload
    /// without gravity still starts with the rates of one under Earth's.
    pub const INITIAL_RATE_GRAVITY: f64 = 9.806_65;

    /// Largest `|θ̇|`, `|ψ̇|` \[rad/s\] of an initial state: ten times the rate a pendulum of
    /// the rope's length at `t = 0` reaches at the bottom falling from horizontal,
    /// `10 √(2 g / l(0))`, with `g` the payload's gravity, at least standard gravity. At that
    /// rate the payload moves at `10 √(2 g l)` (48 m/s on the crate's 1.2 m rope, 4.04 rad/s ×
    /// 10): ten times the fastest swing gravity gives the rope, where a real payload's swing
    /// comes from gravity and the crane's motion of a few m/s. `6.8e38` rad/s was accepted and
    /// one sample then took seconds of integration.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PointMass}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// let w = 10.0 * (2.0 * 9.806_65_f64 / 1.2).sqrt();
    /// assert!((pm.max_initial_rate() - w).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn max_initial_rate(&self) -> T {
        let g = self
            .payload()
            .gravity()
            .max(lit(Self::INITIAL_RATE_GRAVITY));
        let l = self.hoist().at(T::zero())[0];
        lit::<T>(Self::INITIAL_RATE_FACTOR) * (lit::<T>(2.0) * g / l).sqrt()
    }

    /// Largest `|ψ|` \[rad\] of an initial state: `acos(min_cos_psi)` (87.1° at the default
    /// 0.05), where the model's own validity ends before the singular `|ψ| = π/2`.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PointMass}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// assert!((pm.max_initial_psi().cos() - 0.05).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn max_initial_psi(&self) -> T {
        self.min_cos_psi().acos()
    }
}

impl<T: Scalar> PayloadModel<T, 4> for PointMass<T> {
    fn name(&self) -> &'static str {
        "point mass"
    }

    /// `θ ∈ [−π, π]` (the chart's fundamental domain), `|ψ| ≤ acos(min_cos_psi)` (inside the
    /// chart, away from its singular angle `|ψ| = π/2`), `|θ̇|, |ψ̇| ≤`
    /// [`PointMass::max_initial_rate`].
    fn check_state(&self, y: &SwingState<T>) -> Result<(), ParamError> {
        for x in y.iter() {
            check::finite("initial_state", *x)?;
        }
        let pi = core::f64::consts::PI;
        let psi_max = to_f64(self.max_initial_psi());
        let rate = to_f64(self.max_initial_rate());
        check::in_range("initial_state", y[0], -pi, pi)?;
        check::in_range("initial_state", y[1], -psi_max, psi_max)?;
        check::in_range("initial_state", y[2], -rate, rate)?;
        check::in_range("initial_state", y[3], -rate, rate)?;
        Ok(())
    }

    #[inline(always)]
    fn rope_angles(&self, y: &SwingState<T>) -> SwingState<T> {
        *y
    }

    fn hoist(&self, t: T) -> [T; 3] {
        self.hoist().at(t)
    }

    #[inline(always)]
    fn derivative(
        &self,
        t: T,
        y: &SwingState<T>,
        view: &CraneView<T>,
        tensions: &[T; 3],
        dy: &mut SwingState<T>,
    ) -> Result<(), SwingError> {
        let [theta_acc, psi_acc, _] = self.lean::<false>(t, y, view, tensions)?;
        *dy = SwingState::new(y[2], y[3], theta_acc, psi_acc);
        Ok(())
    }

    #[inline(always)]
    fn derivative_with<const HOIST: bool, F>(
        &self,
        t: T,
        y: &SwingState<T>,
        view: &CraneView<T>,
        tensions: F,
        dy: &mut SwingState<T>,
    ) -> Result<LawForces<T>, SwingError>
    where
        F: FnOnce(&SwingState<T>, &[T; 3], &[LineState<T>; 3]) -> [T; 3],
    {
        let ([theta_acc, psi_acc, hoist_tension], applied, rates) =
            self.lean_with::<HOIST, F>(t, y, view, tensions)?;
        *dy = SwingState::new(y[2], y[3], theta_acc, psi_acc);
        Ok(LawForces {
            applied,
            hoist_tension,
            rates,
        })
    }

    #[inline]
    fn forces(
        &self,
        t: T,
        y: &SwingState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<(T, [T; 3]), SwingError> {
        let out = self.evaluate_core(t, y, crane, tensions)?;
        Ok((out.hoist_tension, out.lines.map(|l| l.rate)))
    }

    #[inline]
    fn singular_margin(&self, y: &SwingState<T>, threshold: T) -> T {
        y[1].cos().abs() - threshold
    }

    fn output(
        &self,
        t: T,
        y: &SwingState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError> {
        self.evaluate(t, y, crane, tensions)
    }

    fn statics_margin(&self, out: &SwingOutput<T>, bounds: &TensionBounds<T>) -> Option<T> {
        margin_while_swinging(
            &out.crane.jib_head,
            &out.payload,
            &out.lines.map(|l| l.direction),
            out.hoist,
            self.payload(),
            bounds,
        )
    }
}
