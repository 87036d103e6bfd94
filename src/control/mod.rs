//! Tagline tension control laws (paper §5 "with control"; `docs/model.md` §9).
//!
//! A [`TensionLaw`] is called at every controller sample with what real sensors give
//! ([`Measurement`]: rope angles and rates, the ship's motion from a motion reference unit,
//! hoist length, tagline lengths, rates and tensions) and returns commanded tensions. A law
//! that needs a model of the plant (mass, crane geometry) holds its own [`PlantModel`], which
//! may be wrong (mass error studies).
//!
//! Laws:
//! 1. [`NoControl`] — taglines slack (the paper's "without control");
//! 2. [`ConstantPretension`];
//! 3. [`LineDamper`] — `T_i = clamp(T0 + c·L̇_i, T_min, T_max)`, the naive reading of the paper;
//! 4. [`AirDamping`] — the paper's principle: a resultant `f = −c·(Ṗ − Ḋ)⊥` opposing the swing
//!    velocity relative to the jib head, turned into bounded tensions by the statics allocation;
//! 5. [`Tracking`] — holds the payload under the jib head: feedforward `m̂·D̈⊥` of the force the
//!    payload needs to follow D, plus PD(+I) feedback on the swing relative to D, with lead
//!    compensation of the winch lag and sample-hold delay, through the statics allocation with
//!    the hoist-tension guard and anti-windup;
//! 6. [`HeadingTracking`] — for a rigid load: holds its yaw at a setpoint and damps its swing,
//!    through the rigid load's statics (needs the load's pose, [`Measurement::pose`]).
//!
//! [`AnyLaw`] holds any of them, chosen at run time (a plant specification's `[controller]`),
//! without allocation.

mod allocated;
mod any;
mod heading;
mod heading_lqr;
mod laws;

pub use allocated::TrackingMemory;
pub use allocated::{
    AirDamping, AllocationSettings, Tracking, TrackingGains, DEFAULT_HOIST_FLOOR_FRACTION,
};
pub use any::AnyLaw;
pub use heading::{
    HeadingGains, HeadingTracking, HEADING_DAMPING, MAX_HEADING_CONDITION, START_RAMP_S,
};
pub use heading_lqr::{HeadingLqr, LqrWeights, MAX_LQR_LATENCY_SAMPLES};
pub use laws::{ConstantPretension, LineDamper, NoControl, RateReference};

use crate::crane::Crane;
use crate::payload::Payload;
use crate::scalar::{lit, Scalar};
use crate::ship::ShipMotion;
use crate::ship::ShipMotionSource;
use crate::swing::{Pose, SwingError, SwingModel, SwingOutput, SwingState};
use crate::tagline::LineState;
use crate::validate::{check, ParamError};

/// What the sensors give a tension law at one sample.
///
/// # Example
/// ```
/// use ttas::control::Measurement;
/// let m = Measurement::<f64>::at_rest(1.2);
/// assert_eq!(m.hoist[0], 1.2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Measurement<T: Scalar> {
    /// Sample time \[s\].
    pub t: T,
    /// Rope angles and rates `[θ, ψ, θ̇, ψ̇]` (inertial, see [`crate::swing`]).
    pub swing: SwingState<T>,
    /// Ship motion from the motion reference unit.
    pub ship: ShipMotion<T>,
    /// Hoist length, rate and acceleration `[l, l̇, l̈]` (winch encoder).
    pub hoist: [T; 3],
    /// Tagline lengths, directions and rates (winch encoders and geometry).
    pub lines: [LineState<T>; 3],
    /// Measured tagline tensions \[N\].
    pub tensions: [T; 3],
    /// The load's pose and twist (centre of mass, attitude, body rates) for a payload with an
    /// attitude (the rigid body), `None` for the point mass and wherever the pose is not
    /// measured: perfect sensing fills it from the model's pose
    /// ([`PayloadModel::pose`](crate::swing::PayloadModel::pose)); a sensor suite does not
    /// measure it yet (`None`), and a law that needs it says what it does without it
    /// ([`HeadingTracking`]).
    /// (Left out of a serialised measurement when `None`; a missing one reads as `None`.)
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub pose: Option<Pose<T>>,
}

impl<T: Scalar> Measurement<T> {
    /// What perfect sensors measure at `(t, q)` with the tagline tensions `tensions` \[N\]: the
    /// true rope angles and rates, the true ship motion, the hoist state and the taglines'
    /// lengths, directions and rates (one [`SwingModel::evaluate`], no allocation).
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated (singular coordinates, zero-length
    /// line, non-finite state).
    ///
    /// # Example
    /// ```
    /// use ttas::{control::Measurement, crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let q = SwingState::new(0.05, -0.02, 0.1, 0.0);
    /// let m = Measurement::perfect(&model, 0.4_f64, &q, &[20.0; 3])?;
    /// assert_eq!(m.swing, q);
    /// assert_eq!(m.hoist[0], 1.2);
    /// assert!(m.lines.iter().all(|l| l.length > 0.3 && l.rate.is_finite()));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn perfect<S: ShipMotionSource<T>>(
        model: &SwingModel<T, S>,
        t: T,
        q: &SwingState<T>,
        tensions: &[T; 3],
    ) -> Result<Self, SwingError> {
        let out = model.evaluate(t, q, tensions)?;
        Ok(Self::from_output(
            t,
            q,
            model.ship().ship_motion(t),
            &out,
            *tensions,
        ))
    }

    /// The perfect-sensor measurement from a model output already evaluated at `(t, q)` (what
    /// [`Measurement::perfect`] returns, without evaluating the model again).
    ///
    /// # Example
    /// ```
    /// use ttas::{control::Measurement, crane::Crane, payload::Payload, ship::*};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(2)?);
    /// let q = SwingState::zeros();
    /// let out = model.evaluate(1.0, &q, &[10.0; 3])?;
    /// let m = Measurement::from_output(1.0, &q, model.ship().ship_motion(1.0), &out, [10.0; 3]);
    /// assert_eq!(m, Measurement::perfect(&model, 1.0, &q, &[10.0; 3])?);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn from_output(
        t: T,
        q: &SwingState<T>,
        ship: ShipMotion<T>,
        out: &SwingOutput<T>,
        tensions: [T; 3],
    ) -> Self {
        Self {
            t,
            swing: *q,
            ship,
            hoist: out.hoist,
            lines: out.lines,
            tensions,
            pose: None,
        }
    }

    /// The same measurement with the load's pose `pose` (`None`: not measured).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use ttas::{control::Measurement, swing::Pose};
    /// let pose = Pose { position: Vector3::zeros(), velocity: Vector3::zeros(),
    ///     attitude: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3_f64),
    ///     angular_velocity: Vector3::zeros() };
    /// let m = Measurement::at_rest(1.2).with_pose(Some(pose));
    /// assert!((m.pose.unwrap().yaw() - 0.3).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn with_pose(mut self, pose: Option<Pose<T>>) -> Self {
        self.pose = pose;
        self
    }

    /// A measurement of a payload at rest on a level ship, rope length `l`, taglines unset.
    ///
    /// # Example
    /// ```
    /// let m = ttas::control::Measurement::<f32>::at_rest(0.6);
    /// assert_eq!(m.tensions, [0.0; 3]);
    /// ```
    #[must_use]
    pub fn at_rest(l: T) -> Self {
        let line = LineState {
            length: T::one(),
            direction: nalgebra::Vector3::z(),
            rate: T::zero(),
            acceleration: T::zero(),
        };
        Self {
            t: T::zero(),
            swing: SwingState::zeros(),
            ship: ShipMotion::at_rest(),
            hoist: [l, T::zero(), T::zero()],
            lines: [line; 3],
            tensions: [T::zero(); 3],
            pose: None,
        }
    }
}

/// A tension control law, called once per controller sample.
///
/// Laws may keep state between samples (filters, integrators, the previous command); they
/// must not allocate.
///
/// # Example
/// ```
/// use ttas::control::{ConstantPretension, Measurement, TensionLaw};
/// let mut law = ConstantPretension::new(20.0_f64).unwrap();
/// assert_eq!(law.command(&Measurement::at_rest(1.2)), [20.0; 3]);
/// assert_eq!(law.name(), "constant pretension");
/// ```
pub trait TensionLaw<T: Scalar> {
    /// A short human-readable name.
    fn name(&self) -> &'static str;
    /// Commanded tensions \[N\] for this sample.
    fn command(&mut self, m: &Measurement<T>) -> [T; 3];
    /// Forgets any internal state (start of a new run).
    fn reset(&mut self) {}
    /// Takes an online estimate of the payload mass \[kg\] (from [`crate::estimation`]): a law
    /// with a [`PlantModel`] uses it in place of its prior from now on (its hoist guard keeps
    /// its fraction of `m̂ g`); the default ignores it. Non-finite or non-positive values are
    /// ignored.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{NoControl, TensionLaw};
    /// let mut law = NoControl;
    /// TensionLaw::<f64>::set_mass_estimate(&mut law, 30.0); // no model: nothing to update
    /// ```
    fn set_mass_estimate(&mut self, _mass: T) {}

    /// Tells the law that the command it just gave will not act: its bus slot is missed, which
    /// the loop knows as it sends it ([`crate::simulation::BusTiming::with_missed_commands`],
    /// the latency known), so the winches keep the command before it. A law whose next command
    /// builds on the last one (the [`Tracking`] law's lead on the change of its wanted force)
    /// takes that one back; the default does nothing.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AllocationSettings, Measurement, TensionLaw, Tracking, TrackingGains};
    /// let gains = TrackingGains::default_for(0.1, 0.02)?;
    /// let mut law = Tracking::new(AllocationSettings::<f64>::paper(), gains, 0.02)?;
    /// let (mut a, mut b) = (Measurement::at_rest(1.2), Measurement::at_rest(1.2));
    /// a.swing[0] = 0.02;
    /// b.swing[0] = 0.05;
    /// let mut told = law;
    /// law.command(&a);
    /// let after_a = law.command(&b);
    /// told.command(&a);
    /// told.command(&Measurement::at_rest(1.2));
    /// told.command_missed(); // the second command never acted
    /// assert_eq!(told.command(&b), after_a);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    fn command_missed(&mut self) {}

    /// The command as a function of this measurement alone, for a law without memory: what
    /// the closed loop's continuous evaluation calls inside the right-hand side
    /// ([`crate::simulation::LawEvaluation::Continuous`]), at every stage of every step,
    /// trial steps included.
    ///
    /// `None` (the default) declares that the law keeps state between samples (a filter, an
    /// integrator, a lead on the previous command, as [`Tracking`]): such a law has no
    /// meaning evaluated at arbitrary, non-monotone trial instants, and a continuous run
    /// refuses it with [`crate::simulation::SimError::NotMemoryless`]. A law that returns
    /// `Some` must return the same value as [`TensionLaw::command`] would for the same
    /// measurement, and must not read `m.lines[i].acceleration` (zero in continuous
    /// evaluation: `L̈_i` depends on the tensions being decided).
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AllocationSettings, ConstantPretension, Measurement, TensionLaw};
    /// use ttas::control::{Tracking, TrackingGains};
    /// let law = ConstantPretension::new(20.0_f64)?;
    /// assert_eq!(law.memoryless_command(&Measurement::at_rest(1.2)), Some([20.0; 3]));
    /// let gains = TrackingGains::default_for(0.1, 0.02)?;
    /// let tracking = Tracking::new(AllocationSettings::<f64>::paper(), gains, 0.02)?;
    /// assert_eq!(tracking.memoryless_command(&Measurement::at_rest(1.2)), None);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        let _ = m;
        None
    }

    /// What limited the last command ([`TensionLaw::command`]): for the allocated laws
    /// ([`AirDamping`], [`Tracking`]) the tension bounds or the hoist floor; a run counts them
    /// in its report. The default: [`CommandLimit::None`].
    ///
    /// # Example
    /// ```
    /// use ttas::control::{CommandLimit, NoControl, TensionLaw};
    /// assert_eq!(TensionLaw::<f64>::last_limit(&NoControl), CommandLimit::None);
    /// ```
    fn last_limit(&self) -> CommandLimit {
        CommandLimit::None
    }
}

/// What limited a law's command at one sample ([`TensionLaw::last_limit`]).
///
/// # Example
/// ```
/// use ttas::control::CommandLimit;
/// assert!(CommandLimit::FloorOutOfReach.gave_up_for_floor());
/// assert!(!CommandLimit::Saturated.gave_up_for_floor());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CommandLimit {
    /// The wanted force was produced in full.
    #[default]
    None,
    /// The wanted force was scaled down by the tagline tension bounds.
    Saturated,
    /// The wanted force was scaled down (`λ < 1`) so that the hoist stays above its floor
    /// (the guard or the hard floor of [`AllocationSettings::with_hoist_floor`]): swing
    /// reduction given up for the floor.
    HoistFloor,
    /// Not even `λ = 0` holds the floor within the tension bounds: no swing reduction, the
    /// tensions that give the highest hoist tension the bounds allow.
    FloorOutOfReach,
    /// The law's model could not allocate (degenerate geometry, non-finite input): the
    /// pretension, clamped.
    Fallback,
}

impl CommandLimit {
    /// Whether swing reduction was given up for the hoist floor
    /// ([`CommandLimit::HoistFloor`] or [`CommandLimit::FloorOutOfReach`]).
    #[must_use]
    pub fn gave_up_for_floor(self) -> bool {
        matches!(
            self,
            CommandLimit::HoistFloor | CommandLimit::FloorOutOfReach
        )
    }
}

impl<T: Scalar, L: TensionLaw<T> + ?Sized> TensionLaw<T> for &mut L {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        (**self).command(m)
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn set_mass_estimate(&mut self, mass: T) {
        (**self).set_mass_estimate(mass);
    }
    fn command_missed(&mut self) {
        (**self).command_missed();
    }
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        (**self).memoryless_command(m)
    }
    fn last_limit(&self) -> CommandLimit {
        (**self).last_limit()
    }
}

/// A law's own model of the plant: what it believes the payload (mass, gravity), the rope
/// length and the crane are.
///
/// # Example
/// ```
/// use ttas::control::PlantModel;
/// let m = PlantModel::<f64>::paper().with_mass_error_pct(-20.0).unwrap();
/// assert!((m.payload().mass() - 20.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantModel<T: Scalar> {
    payload: Payload<T>,
    length_scale: T,
    crane: Crane<T>,
}

impl<T: Scalar> PlantModel<T> {
    /// The payload and the crane the law believes in (each valid by construction).
    ///
    /// # Example
    /// ```
    /// use ttas::{control::PlantModel, crane::Crane, payload::Payload};
    /// let m = PlantModel::new(Payload::new(30.0_f64, 9.81)?, Crane::paper());
    /// assert_eq!(m.payload().gravity(), 9.81);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn new(payload: Payload<T>, crane: Crane<T>) -> Self {
        Self {
            payload,
            length_scale: T::one(),
            crane,
        }
    }
    /// Table 1 plant: 25 kg, 9.8 m/s², the paper's crane.
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::control::PlantModel::<f64>::paper().payload().mass(), 25.0);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self::new(Payload::paper(), Crane::paper())
    }
    /// The same model with its mass estimate off by `pct` percent (`−20` = 20 % too low; see
    /// [`Payload::with_mass_error_pct`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `mass_error_pct` unless `−100 < pct ≤ 1000`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::control::PlantModel::<f64>::paper().with_mass_error_pct(-100.0).is_err());
    /// ```
    pub fn with_mass_error_pct(mut self, pct: T) -> Result<Self, ParamError> {
        self.payload = self.payload.with_mass_error_pct(pct)?;
        Ok(self)
    }
    /// The same model with its rope-length estimate off by `pct` percent: the law uses
    /// `(1 + pct/100)·l_measured` wherever it needs the hoist length (a mis-calibrated winch
    /// encoder, rope stretch).
    ///
    /// # Errors
    /// [`ParamError`] if `pct` is not finite or not in `(−100, 100]`.
    ///
    /// # Example
    /// ```
    /// let m = ttas::control::PlantModel::<f64>::paper().with_hoist_length_error_pct(10.0).unwrap();
    /// assert!((m.hoist_length_scale() - 1.1).abs() < 1e-12);
    /// assert!(ttas::control::PlantModel::<f64>::paper().with_hoist_length_error_pct(-100.0).is_err());
    /// ```
    pub fn with_hoist_length_error_pct(mut self, pct: T) -> Result<Self, ParamError> {
        check::in_range("hoist_length_error_pct", pct, -99.0, 100.0)?;
        self.length_scale = T::one() + pct / lit::<T>(100.0);
        Ok(self)
    }
    /// Factor on the measured hoist length the law believes (1 = exact).
    #[must_use]
    pub fn hoist_length_scale(&self) -> T {
        self.length_scale
    }
    /// The payload the law believes in (its mass estimate, gravity).
    #[must_use]
    pub fn payload(&self) -> &Payload<T> {
        &self.payload
    }
    /// The crane the law believes in.
    #[must_use]
    pub fn crane(&self) -> &Crane<T> {
        &self.crane
    }
}

/// `serde` (feature `serde`): [`PlantModel`] as `{payload, crane, hoist_length_scale}`
/// (`hoist_length_scale` in `[0.01, 2]`, the range of
/// [`PlantModel::with_hoist_length_error_pct`]); missing fields take [`PlantModel::paper`].
/// [`Measurement`] is plain data (every field required).
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::PlantModel;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::scalar::Scalar;
    use crate::validate::check;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "PlantModel",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        payload: Payload<T>,
        crane: Crane<T>,
        hoist_length_scale: T,
    }

    impl<T: Scalar> From<&PlantModel<T>> for Repr<T> {
        fn from(m: &PlantModel<T>) -> Self {
            Self {
                payload: m.payload,
                crane: m.crane,
                hoist_length_scale: m.length_scale,
            }
        }
    }

    impl<T: Scalar> Default for Repr<T> {
        fn default() -> Self {
            Self::from(&PlantModel::paper())
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<PlantModel<T>, ParamError> {
            let mut m = PlantModel::new(self.payload, self.crane);
            m.length_scale =
                check::in_range("hoist_length_scale", self.hoist_length_scale, 0.01, 2.0)?;
            Ok(m)
        }
    }

    crate::serde_impls::via_repr!(PlantModel, Repr);
}
