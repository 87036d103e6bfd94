//! The closed loop, written once: [`Plant`] advances a payload model on the moving crane one
//! controller interval at a time, with its actuators, its law evaluation, its sensing and loop
//! latency, and its events. [`simulate`](super::simulate), the C ABI and the FMUs drive it.
//!
//! ```text
//! k = 0, 1, …:   m_k = plant.measure()        the law's input at t_k: the true state, or the
//!                                             sensors through the estimator (None: not yet)
//!                c_k = law(m_k)               (the caller's, or Plant::step_law's)
//!                plant.command(c_k)           acts on [t_k+n, t_k+n+1), n the loop latency in
//!                                             samples (a latency between samples or a bus
//!                                             fault: from t_k + d_k, switching inside the
//!                                             interval, `BusTiming`); the winches start at
//!                                             the first command
//!                plant.advance()              stop if an ending event already holds at t_k;
//!                                             integrate to t_k+1 = (k+1)·T_s exactly, the events
//!                                             located on the dense output
//! ```
//!
//! Every combination of the settings of [`SimConfig`] runs, or is refused by [`Plant::new`] with
//! [`SimError::Unsupported`] naming the setting:
//!
//! | actuators | law evaluation | sensing | loop latency | hoisting |
//! |---|---|---|---|---|
//! | winch or ideal | sampled | perfect or a suite, any bus timing | 0 … 16 samples, any duration | any profile |
//! | winch or ideal | continuous | perfect only (`sensing` refused), ideal bus (`bus_timing` refused) | 0 only (`loop_latency` refused) | any profile |
//! | elastic | sampled only (`law_evaluation` refused) | perfect or a suite, any bus timing | 0 … 16 samples, any duration | any profile |
//!
//! A continuous law is evaluated inside the right-hand side from the perfect measurement of the
//! state being integrated, so a sensor suite (sampled) and a command delay have no meaning for
//! it; [`Plant::step_law`] refuses a law with memory ([`SimError::NotMemoryless`]), and the
//! caller-commanded [`Plant::advance`] refuses the continuous mode (it has no law to evaluate).
//!
//! The state the integrator advances is the payload model's `Q` components followed, with
//! winches, by the three winch tensions (`N = Q + 3`; with elastic taglines by the three
//! paid-out lengths, each line just taut until the first command); with ideal actuators only the `Q`
//! payload components are integrated and the tensions are algebraic. The ODE system and the
//! event set are in `system.rs`.
//!
//! **Snapshots.** `Plant` is `Clone` and owns its complete state: the payload and winch state,
//! the integrator (its step-size controller included), the ship-motion source, the sensors and
//! their noise generators, the estimator, the latency ring and the event bookkeeping. A clone
//! taken at a sample and stepped again gives the same samples, bit for bit. A law's memory is the
//! law's own: clone it beside the plant ([`crate::control::TensionLaw`] implementations are
//! `Clone`).
//!
//! Nothing here allocates after construction.

use nalgebra::SVector;

use super::config::{Actuators, Integrator, LawEvaluation, SimConfig};
use super::events::{EventCounter, Recorder, SwingEvent};
use super::report::{SimError, SimReport, StopReason, Tally};
use super::sample::Sample;
use super::sensing::{LoadLoop, Pipeline};
use super::system::{LoopEvents, LoopSystem};

use crate::control::{Measurement, TensionLaw};
use crate::crane::{Crane, CraneRig};
use crate::ode::{
    integrate, Dopri5, ExplicitRk, OdeError, Options, Reason, Stats, Stepper, Tolerances,
};
use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::LoadTruth;
use crate::ship::{Memo, ShipMotionSource};
use crate::swing::{ElasticTaglines, PayloadModel, PointMass, SwingModel, SwingOutput, SwingState};
use crate::tagline::applied_tensions;

/// The integrator a [`Plant`] owns: the run-time choice of [`Integrator`] on the winch state
/// (`N`) or, with ideal actuators, on the payload state alone (`Q`).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
enum LoopStepper<T: Scalar, const Q: usize, const N: usize> {
    Rk4(ExplicitRk<T, N, 4>),
    Dopri5(Dopri5<T, N>),
    IdealRk4(ExplicitRk<T, Q, 4>),
    IdealDopri5(Dopri5<T, Q>),
}

impl<T: Scalar, const Q: usize, const N: usize> LoopStepper<T, Q, N> {
    fn new(integrator: Integrator<T>, actuators: Actuators) -> Result<Self, SimError> {
        Ok(match (actuators, integrator) {
            (Actuators::Winch | Actuators::Elastic, Integrator::Rk4 { step }) => {
                Self::Rk4(ExplicitRk::rk4(step)?)
            }
            (Actuators::Winch | Actuators::Elastic, Integrator::Dopri5 { rtol, atol }) => {
                Self::Dopri5(Dopri5::new(Tolerances::new(rtol, atol)?))
            }
            (Actuators::Ideal, Integrator::Rk4 { step }) => Self::IdealRk4(ExplicitRk::rk4(step)?),
            (Actuators::Ideal, Integrator::Dopri5 { rtol, atol }) => {
                Self::IdealDopri5(Dopri5::new(Tolerances::new(rtol, atol)?))
            }
        })
    }
    fn reset(&mut self) {
        match self {
            Self::Rk4(s) => s.reset(),
            Self::Dopri5(s) => s.reset(),
            Self::IdealRk4(s) => s.reset(),
            Self::IdealDopri5(s) => s.reset(),
        }
    }
    fn stats(&self) -> Stats {
        match self {
            Self::Rk4(s) => s.stats(),
            Self::Dopri5(s) => s.stats(),
            Self::IdealRk4(s) => s.stats(),
            Self::IdealDopri5(s) => s.stats(),
        }
    }
}

impl<T: Scalar, const Q: usize, const N: usize> LoopState<T, Q, N> {
    /// Whether `saved`, a run state of a plant of this plant's configuration, can be this
    /// plant's: the same integrator and sensing pipeline, a finite time, indices in range.
    pub(super) fn check_fits(&self, saved: &Self) -> Result<(), SimError> {
        let bad = |what| Err(SimError::State { what });
        if core::mem::discriminant(&self.stepper) != core::mem::discriminant(&saved.stepper) {
            return bad("it holds another integrator than this plant's configuration");
        }
        let step_ok = match (&self.stepper, &saved.stepper) {
            (LoopStepper::Rk4(a), LoopStepper::Rk4(b)) => a.step_size() == b.step_size(),
            (LoopStepper::IdealRk4(a), LoopStepper::IdealRk4(b)) => a.step_size() == b.step_size(),
            (LoopStepper::Dopri5(_), LoopStepper::Dopri5(b)) => positive_or_none(b.next_step()),
            (LoopStepper::IdealDopri5(_), LoopStepper::IdealDopri5(b)) => {
                positive_or_none(b.next_step())
            }
            _ => false,
        };
        if !step_ok {
            return bad("its integrator's step size is not this configuration's");
        }
        if !(saved.t.is_finite() && saved.t >= T::zero()) || saved.k >= 1 << 53 {
            return bad("its time or sample count is out of range");
        }
        if !self.pipeline.fits(&saved.pipeline) {
            return bad("its sensing pipeline is not this configuration's");
        }
        if !saved.finite() {
            return bad("it holds a value that is not finite");
        }
        Ok(())
    }

    /// Whether the state, the commands and the sample hold finite values only (a state read
    /// back from a format that carries NaN/∞, or an `f32` overflowing on the way, is refused).
    fn finite(&self) -> bool {
        let sample = &self.sample;
        let all = |xs: &[T]| xs.iter().all(|x| x.is_finite());
        all(self.y.as_slice())
            && all(self.initial.as_slice())
            && all(&self.held)
            && all(&self.pending)
            && all(&self.commands)
            && all(&self.delivered)
            && all(sample.swing.as_slice())
            && all(sample.payload.as_slice())
            && all(sample.payload_velocity.as_slice())
            && all(sample.jib_head.as_slice())
            && all(&[sample.t, sample.hoist_tension, sample.hoist_length])
            && all(&sample.lengths)
            && all(&sample.rates)
            && all(&sample.tensions)
            && all(&sample.commands)
            && sample.margin.is_none_or(|m| m.is_finite())
            && sample.pay_out.is_none_or(|p| all(&p))
    }
}

/// `None` or a finite step > 0.
fn positive_or_none<T: Scalar>(h: Option<T>) -> bool {
    h.is_none_or(|h| h.is_finite() && h > T::zero())
}

/// How [`Plant::advance`] ended.
///
/// # Example
/// ```
/// use ttas::simulation::{Advance, StopReason};
/// let a = Advance::<f64>::Event(StopReason::SlackRope { t: 1.0 });
/// assert_eq!(a.stop(), Some(StopReason::SlackRope { t: 1.0 }));
/// assert_eq!(Advance::<f64>::Reached.stop(), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Advance<T: Scalar> {
    /// The next sample instant was reached; the plant runs on.
    Reached,
    /// An ending event already held at the interval's start (nothing was integrated; the time
    /// is unchanged). The plant is stopped.
    Held(StopReason<T>),
    /// An ending event was crossed inside the interval; the plant's time and state are those of
    /// the event (its [`Plant::sample`] is the run's last sample). The plant is stopped.
    Event(StopReason<T>),
}

impl<T: Scalar> Advance<T> {
    /// The stop reason, `None` for [`Advance::Reached`].
    #[must_use]
    pub fn stop(&self) -> Option<StopReason<T>> {
        match *self {
            Advance::Reached => None,
            Advance::Held(s) | Advance::Event(s) => Some(s),
        }
    }
}

/// The plant's outputs at the current instant, with the state they were evaluated for.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Current<T: Scalar> {
    rope: SwingState<T>,
    /// The tensions acting (winch states, the held command with ideal actuators, or a
    /// continuous law's output).
    tensions: [T; 3],
    out: SwingOutput<T>,
}

/// Everything of a [`Plant`] that changes as it runs.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct LoopState<T: Scalar, const Q: usize, const N: usize> {
    stepper: LoopStepper<T, Q, N>,
    pipeline: Pipeline<T>,
    initial: SVector<T, Q>,
    /// The payload state and the three tensions (winch states; with ideal actuators the held
    /// command, or the tensions a continuous law reads).
    y: SVector<T, N>,
    pub(super) t: T,
    pub(super) k: u64,
    /// The first command has been given (the winches are set).
    started: bool,
    pub(super) stop: Option<StopReason<T>>,
    /// The command acting on the current interval (after the loop latency).
    held: [T; 3],
    /// This sample's command as given (entered in the latency ring as the interval starts).
    pending: [T; 3],
    /// The commands the sample reports (the held command, or a continuous law's output).
    commands: [T; 3],
    /// The tensions a continuous law applied at the last sample.
    delivered: [T; 3],
    /// This sample's measurement once taken (`Some(None)`: no estimate yet).
    measured: Option<Option<(Measurement<T>, Option<T>)>>,
    current: Current<T>,
    pub(super) sample: Sample<T>,
    counter: EventCounter<T>,
    tally: Tally<T>,
}

/// The closed loop's engine: a payload model (`M`, `Q` state components; the point mass by
/// default) hung from a crane on a moving ship `S`, with its actuators, law evaluation,
/// sensing, loop latency, events and report, advanced one controller interval at a time (see
/// the [module docs](crate::simulation)).
///
/// ```text
/// k = 0, 1, …:   m_k = plant.measure()     the law's input at t_k (None: no estimate yet)
///                c_k = law(m_k)            the caller's, or Plant::step_law's
///                plant.command(c_k)        acts on [t_k+n, t_k+n+1), n the loop latency
///                plant.advance()           integrate to t_k+1 = (k+1)·T_s, events located
/// ```
///
/// Every combination of the settings runs, or [`Plant::new`] refuses it with
/// [`SimError::Unsupported`] naming the setting:
///
/// | actuators | law evaluation | sensing | loop latency | hoisting |
/// |---|---|---|---|---|
/// | winch or ideal | sampled | perfect or a suite, any bus timing | 0 … 16 samples, any duration | any profile |
/// | winch or ideal | continuous | perfect only (`sensing` refused), ideal bus (`bus_timing` refused) | 0 only (`loop_latency` refused) | any profile |
/// | elastic | sampled only (`law_evaluation` refused) | perfect or a suite, any bus timing | 0 … 16 samples, any duration | any profile |
///
/// `Plant` is `Clone` and owns its complete state (integrator, ship source, sensors and their
/// noise generators, estimator, latency ring, tallies): a clone stepped again gives the same
/// samples bit for bit; a law's memory is the law's, cloned beside it.
///
/// # Example
/// ```
/// use ttas::control::{LineDamper, TensionLaw};
/// use ttas::crane::Crane;
/// use ttas::payload::Payload;
/// use ttas::ship::SineExcitation;
/// use ttas::simulation::{Plant, SimConfig};
/// use ttas::statics::TensionBounds;
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
/// let mut law = LineDamper::new(20.0, 20.0, TensionBounds::actuator_default())?;
/// for _ in 0..50 {
///     let c = law.command(&plant.measurement());
///     assert_eq!(plant.step(c)?.stop(), None);
/// }
/// assert!((plant.time() - 1.0_f64).abs() < 1e-12);
/// assert!(plant.sample().swing[0].abs() > 1e-4);
/// // A snapshot: the clone steps on exactly as the original.
/// let mut branch = plant.clone();
/// let c = law.command(&plant.measurement());
/// plant.step(c)?;
/// branch.step(c)?;
/// assert_eq!(branch.sample(), plant.sample());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct Plant<T: Scalar, S, M = PointMass<T>, const Q: usize = 4, const N: usize = 7> {
    pub(super) ship: Memo<S, T>,
    rig: CraneRig<T>,
    pub(super) model: M,
    config: SimConfig<T>,
    /// The configuration's and the crane's fingerprint (see `snapshot.rs`).
    pub(super) fingerprint: u64,
    pub(super) s: LoopState<T, Q, N>,
    /// The load attitude filter (a rigid load with a load IMU), beside the run state: a
    /// snapshot does not hold it ([`Plant::restore_state`] refuses one for such a plant).
    pub(super) load: Option<LoadLoop<T>>,
}

impl<T: Scalar, S, M, const Q: usize, const N: usize> core::fmt::Debug for Plant<T, S, M, Q, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Plant")
            .field("t", &self.s.t)
            .field("steps", &self.s.k)
            .field("stop", &self.s.stop)
            .field("sample", &self.s.sample)
            .finish_non_exhaustive()
    }
}

impl<T: Scalar, S: ShipMotionSource<T>> Plant<T, S> {
    /// The plant of the point-mass `model` in the swing state `initial` at `t = 0`, with the
    /// settings of `config` (its duration is not used: the plant runs as long as it is
    /// stepped). The winch tensions are zero until the first [`Plant::command`].
    ///
    /// # Errors
    /// [`SimError`] for an initial state out of the model's range
    /// ([`PayloadModel::check_state`]), a model that cannot be evaluated there, a winch faster
    /// than the RK4 step ([`SimConfig::check_winch_step`]) or a combination of settings the
    /// loop does not run ([`SimError::Unsupported`], see the [module docs](crate::simulation)).
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{LawEvaluation, Plant, SimConfig, SimError};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(2)?);
    /// let bad = SwingState::new(f64::NAN, 0.0, 0.0, 0.0);
    /// assert!(Plant::new(model.clone(), bad, &SimConfig::paper(1.0)?).is_err());
    /// let late = SimConfig::paper(1.0)?.with_loop_latency(0.04)?
    ///     .with_law_evaluation(LawEvaluation::Continuous);
    /// assert_eq!(Plant::new(model.clone(), SwingState::zeros(), &late).unwrap_err(),
    ///            SimError::Unsupported { setting: "loop_latency", with: "a continuous law" });
    /// let plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(plant.sample().tensions, [0.0; 3]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        model: SwingModel<T, S>,
        initial: SwingState<T>,
        config: &SimConfig<T>,
    ) -> Result<Self, SimError> {
        let (rig, point, ship) = model.into_parts();
        Plant::with_model(rig, point, ship, initial, config)
    }
}

impl<T, S, M, const Q: usize, const N: usize> Plant<T, S, M, Q, N>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
{
    /// The plant of any payload model `model` (state `initial`, `Q` components) hung from the
    /// crane `rig` on the ship `ship` (see [`Plant::new`]).
    ///
    /// # Errors
    /// As [`Plant::new`].
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, CraneRig};
    /// use ttas::payload::Payload;
    /// use ttas::ship::ShipMotion;
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, PointMass, SwingState};
    /// let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// let mut plant: Plant<f64, _> = Plant::with_model(CraneRig::new(Crane::paper()), pm,
    ///     ShipMotion::at_rest(), SwingState::new(0.1, 0.0, 0.0, 0.0), &SimConfig::paper(1.0)?)?;
    /// plant.step([10.0; 3])?;
    /// assert!(plant.sample().swing[0] < 0.1);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_model(
        rig: CraneRig<T>,
        model: M,
        ship: S,
        initial: SVector<T, Q>,
        config: &SimConfig<T>,
    ) -> Result<Self, SimError> {
        const {
            assert!(
                N == Q + 3,
                "the loop state is the payload's and three tensions"
            )
        };
        config.check_winch_step()?;
        if config.actuators() == Actuators::Elastic {
            if config.taglines().is_none() {
                return Err(SimError::Unsupported {
                    setting: "actuators",
                    with: "no elastic taglines (set them with SimConfig::with_taglines)",
                });
            }
            if config.law_evaluation() == LawEvaluation::Continuous {
                return Err(SimError::Unsupported {
                    setting: "law_evaluation",
                    with: "elastic taglines",
                });
            }
        }
        let with = "a continuous law";
        if config.law_evaluation() == LawEvaluation::Continuous {
            if config.sensing().suite().is_some() {
                return Err(SimError::Unsupported {
                    setting: "sensing",
                    with,
                });
            }
            if config.loop_latency() != T::zero() {
                return Err(SimError::Unsupported {
                    setting: "loop_latency",
                    with,
                });
            }
            if !config.sensing().bus_timing().is_ideal() {
                return Err(SimError::Unsupported {
                    setting: "bus_timing",
                    with,
                });
            }
        }
        let ship = Memo::new(ship);
        let s = start(&ship, &rig, &model, config, initial)?;
        let load = LoadLoop::for_run(
            &config.sensing(),
            model.rigid_load(),
            config.sample_period(),
        )?;
        let fingerprint = super::snapshot::fingerprint(config, rig.crane(), Q, N);
        let mut plant = Self {
            ship,
            rig,
            model,
            config: *config,
            fingerprint,
            s,
            load,
        };
        plant.sample_now(false);
        Ok(plant)
    }

    /// Back to the initial state of [`Plant::new`] (or `initial`, when given) at `t = 0`, the
    /// winches unset, the sensors, estimator and latency ring back at their start, the tallies
    /// cleared. Nothing is allocated.
    ///
    /// # Errors
    /// As [`Plant::new`]; on error the plant is unchanged.
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// let first = *plant.sample();
    /// plant.step([20.0; 3])?;
    /// plant.reset(None)?;
    /// assert_eq!(*plant.sample(), first);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn reset(&mut self, initial: Option<SVector<T, Q>>) -> Result<(), SimError> {
        let initial = initial.unwrap_or(self.s.initial);
        let load = LoadLoop::for_run(
            &self.config.sensing(),
            self.model.rigid_load(),
            self.config.sample_period(),
        )?;
        self.s = start(&self.ship, &self.rig, &self.model, &self.config, initial)?;
        self.load = load;
        self.sample_now(false);
        Ok(())
    }

    /// What the law gets at this sample: the plant's true state (perfect sensing) or the
    /// sensors through the estimator, forecast across the loop latency (see
    /// [`Sensing`](super::Sensing)); `None` until the estimator's first estimate. The sensors
    /// are sampled once per sample: calling again returns the same measurement.
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::EstimatorSettings;
    /// use ttas::sensors::SensorSuite;
    /// use ttas::simulation::{Plant, Sensing, SimConfig};
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let sensed = Sensing::perfect().with_suite(SensorSuite::typical(3), EstimatorSettings::paper());
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(5.0)?.with_sensing(sensed))?;
    /// let mut seen = 0;
    /// for _ in 0..50 {
    ///     let c = match plant.measure() { Some(m) => { seen += 1; [20.0 + m.swing[0]; 3] } None => [5.0; 3] };
    ///     plant.step(c)?;
    /// }
    /// assert!(seen > 40);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn measure(&mut self) -> Option<Measurement<T>> {
        self.measure_with_mass().map(|(m, _)| m)
    }

    /// [`Plant::measure`] with the estimator's payload mass to hand to the law (`None` with
    /// perfect sensing, or when nothing new was estimated at this sample).
    fn measure_with_mass(&mut self) -> Option<(Measurement<T>, Option<T>)> {
        if self.s.measured.is_none() {
            let ship = self.ship.ship_motion(self.s.t);
            let load = if self.load.is_some() {
                self.load_truth_now(&ship)
            } else {
                None
            };
            let c = &self.s.current;
            let mut m = self.s.pipeline.measure(
                self.s.t,
                &c.rope,
                &c.out,
                c.tensions,
                ship,
                load.as_ref(),
                &mut self.load,
            );
            // Perfect sensing sees the load's pose; a sensor suite with a load IMU estimates
            // it (the pipeline fills it), one without leaves it `None`.
            if self.s.pipeline.is_perfect()
                && let Some((m, _)) = m.as_mut()
            {
                m.pose = self.pose_now();
            }
            self.s.measured = Some(m);
        }
        self.s.measured.flatten()
    }

    /// What perfect sensors measure now: the true state (the law's input with perfect sensing;
    /// before the first command the winch tensions are zero).
    ///
    /// # Example
    /// See [`Plant`].
    #[must_use]
    pub fn measurement(&self) -> Measurement<T> {
        let c = &self.s.current;
        Measurement::from_output(
            self.s.t,
            &c.rope,
            self.ship.ship_motion(self.s.t),
            &c.out,
            c.tensions,
        )
        .with_pose(self.pose_now())
    }

    /// What the loop's load attitude filter has done: its last estimate, the samples it ran
    /// at and those it coasted (no heading reference fused within its timeout); `None`
    /// unless the payload has an attitude (the rigid body) and the sensor suite a load IMU
    /// ([`crate::sensors::SensorSuite::with_load_imu`]).
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert!(plant.load_attitude().is_none()); // a point mass
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn load_attitude(&self) -> Option<crate::simulation::LoadAttitudeStatus<T>> {
        self.load.map(|l| l.status())
    }

    /// The load's truth now for a load IMU: its pose and the accelerations from the model's
    /// derivative at the current state and tensions (`None` for a model without an attitude,
    /// or where it cannot be evaluated: the IMU then gives no new output).
    fn load_truth_now(&self, ship: &crate::ship::ShipMotion<T>) -> Option<LoadTruth<T>> {
        let q = self.s.y.fixed_rows::<Q>(0).into_owned();
        let view = self.rig.view::<false>(ship);
        let pose = self.model.pose(&q, &view.jib_head)?;
        let acc = self
            .model
            .pose_acceleration(self.s.t, &q, &view, &self.s.current.tensions)
            .ok()??;
        Some(LoadTruth {
            t: self.s.t,
            pose,
            angular_acceleration: acc.angular,
            acceleration: acc.linear,
            gravity: self.model.rigid_load()?.payload().gravity(),
        })
    }

    /// The payload's true pose now (`None` for a model without an attitude).
    fn pose_now(&self) -> Option<crate::swing::Pose<T>> {
        let q = self.s.y.fixed_rows::<Q>(0).into_owned();
        self.model.pose(&q, &self.s.current.out.crane.jib_head)
    }

    /// The command for this sample \[N\] (non-finite or negative entries become 0): it acts
    /// after the loop latency, from now on with none; the first command also sets the winch
    /// tensions. Returns the sample at the current time with the command acting now.
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// let s = plant.command([30.0, f64::NAN, -1.0]);
    /// assert_eq!(s.commands, [30.0, 0.0, 0.0]);
    /// assert_eq!(s.tensions, [30.0, 0.0, 0.0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn command(&mut self, command: [T; 3]) -> Sample<T> {
        self.set_command(command);
        self.sample_now(true)
    }

    fn set_command(&mut self, command: [T; 3]) {
        let command = applied_tensions(command);
        let s = &mut self.s;
        s.pending = command;
        s.held = s.pipeline.peek(command);
        s.commands = s.held;
        let ideal = self.config.actuators() == Actuators::Ideal;
        let taglines = self.config.taglines();
        if s.stop.is_none() && (!s.started || ideal) {
            s.started = true;
            for i in 0..3 {
                s.y[Q + i] = match taglines {
                    // Paid out to pull with the first command at rest.
                    Some(lines) => lines.initial_length(s.current.out.lines[i].length, s.held[i]),
                    None => s.held[i],
                };
            }
            match evaluate(
                &self.ship,
                &self.rig,
                &self.model,
                taglines,
                s.held,
                s.t,
                &s.y,
            ) {
                Ok(c) => s.current = c,
                // The same state with other tensions cannot fail where it succeeded before
                // (the tensions enter linearly); should it, the next `advance` reports it.
                Err(_) => s.started = false,
            }
        }
    }

    /// Integrates one sample period with the command held, to `t_{k+1} = (k+1)·T_s` exactly
    /// (or to an ending event inside the interval). A stopped plant stays stopped: it returns
    /// the same stop again without integrating. Before any command the winches start at zero.
    ///
    /// # Errors
    /// [`SimError`] when the integrator fails or the model cannot be evaluated at the new
    /// sample (the plant should then be reset); [`SimError::Unsupported`] naming
    /// `law_evaluation` in the continuous mode (use [`Plant::step_law`]).
    ///
    /// # Example
    /// See [`Plant::step`].
    pub fn advance(&mut self) -> Result<Advance<T>, SimError> {
        if self.config.law_evaluation() == LawEvaluation::Continuous {
            return Err(SimError::Unsupported {
                setting: "law_evaluation",
                with: "a plant stepped without its law (use step_law)",
            });
        }
        self.advance_with::<dyn TensionLaw<T>>(None, true)
    }

    /// [`Plant::command`] then [`Plant::advance`]: one controller interval with `command` \[N\].
    ///
    /// # Errors
    /// As [`Plant::advance`].
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Advance, Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(plant.step([20.0; 3])?, Advance::Reached);
    /// assert_eq!(plant.time(), 0.02);
    /// // A slack hoist rope (the taglines pull the payload up) stops the plant.
    /// let mut stop = None;
    /// for _ in 0..100 {
    ///     if let Some(s) = plant.step([1e4; 3])?.stop() { stop = Some(s); break; }
    /// }
    /// assert!(matches!(stop, Some(ttas::simulation::StopReason::SlackRope { .. })));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn step(&mut self, command: [T; 3]) -> Result<Advance<T>, SimError> {
        self.command(command);
        self.advance()
    }

    /// One controller interval under `law`, in every mode: the law's command from
    /// [`Plant::measure`] (the lower tension bound until the estimator's first estimate; the
    /// estimated mass handed to the law first), then the interval. With a continuous law the
    /// law is called once at the first sample (the winches start at its command) and evaluated
    /// inside the right-hand side after that.
    ///
    /// # Errors
    /// As [`Plant::advance`]; [`SimError::NotMemoryless`] for a law with memory in the
    /// continuous mode.
    ///
    /// # Example
    /// ```
    /// use ttas::control::LineDamper;
    /// use ttas::simulation::{LawEvaluation, Plant, SimConfig};
    /// use ttas::statics::TensionBounds;
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let cfg = SimConfig::paper(1.0)?.with_law_evaluation(LawEvaluation::Continuous);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &cfg)?;
    /// let mut law = LineDamper::new(20.0, 20.0, TensionBounds::actuator_default())?;
    /// for _ in 0..10 { plant.step_law(&mut law)?; }
    /// assert_eq!(plant.steps(), 10);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn step_law<L: TensionLaw<T> + ?Sized>(
        &mut self,
        law: &mut L,
    ) -> Result<Advance<T>, SimError> {
        if let Some(stop) = self.s.stop {
            return Ok(Advance::Held(stop));
        }
        self.sample_under(law)?;
        let continuous = self.config.law_evaluation() == LawEvaluation::Continuous;
        self.advance_with(continuous.then_some(&*law), true)
    }

    /// Runs under `law` for `n` controller intervals from the current sample, calling
    /// `observer` at every sample (this one, each one reached, and the event's last one): the
    /// closed loop of [`simulate`](super::simulate).
    ///
    /// # Errors
    /// As [`Plant::step_law`].
    ///
    /// # Example
    /// ```
    /// use ttas::control::NoControl;
    /// use ttas::simulation::{Plant, Sample, SimConfig, StopReason};
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// let mut n = 0;
    /// let report = plant.run(&mut NoControl, 50, &mut |_: &Sample<f64>| n += 1)?;
    /// assert_eq!((n, report.stop), (51, StopReason::Finished));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn run<L, O>(
        &mut self,
        law: &mut L,
        n: u64,
        observer: &mut O,
    ) -> Result<SimReport<T>, SimError>
    where
        L: TensionLaw<T> + ?Sized,
        O: FnMut(&Sample<T>) + ?Sized,
    {
        let continuous = self.config.law_evaluation() == LawEvaluation::Continuous;
        let last = self.s.k.saturating_add(n);
        loop {
            if self.s.stop.is_some() {
                break;
            }
            let sample = self.sample_under(law)?;
            observer(&sample);
            // An ending event that already holds has no crossing for the integrator to locate
            // (a rope slack from the start, or after a law's step change): it ends the run here.
            if let Some(stop) = self.holding_stop(continuous.then_some(&*law)) {
                self.s.stop = Some(stop);
                break;
            }
            if self.s.k == last {
                break;
            }
            if let Advance::Event(_) = self.advance_with(continuous.then_some(&*law), false)? {
                observer(&self.s.sample);
            }
        }
        Ok(self.report())
    }

    /// The sample at the current instant under `law`: measured and commanded (law sampled, or
    /// the first sample of a continuous law), then delivered (tallied).
    fn sample_under<L: TensionLaw<T> + ?Sized>(
        &mut self,
        law: &mut L,
    ) -> Result<Sample<T>, SimError> {
        let continuous = self.config.law_evaluation() == LawEvaluation::Continuous;
        if !self.s.started {
            if continuous {
                let probe = Measurement::at_rest(self.model.hoist(T::zero())[0]);
                if law.memoryless_command(&probe).is_none() {
                    return Err(SimError::NotMemoryless { law: law.name() });
                }
            }
            if self.s.k == 0 {
                law.reset();
            }
        }
        if !continuous || !self.s.started {
            let command = match self.measure_with_mass() {
                Some((m, mass)) => {
                    if let Some(mass) = mass {
                        law.set_mass_estimate(mass);
                    }
                    let command = applied_tensions(law.command(&m));
                    self.s.tally.command_limit(law.last_limit());
                    if self.s.pipeline.misses_this_command() {
                        law.command_missed();
                    }
                    command
                }
                None => self.s.pipeline.hold(),
            };
            self.set_command(command);
            if continuous {
                // The first sample of a continuous law (later ones are delivered as each
                // interval ends).
                self.deliver(&*law)?;
            }
        }
        Ok(self.sample_now(true))
    }

    /// A continuous law's output at the current instant: the tensions it applies, the commands
    /// it gives and the outputs at them.
    fn deliver<L: TensionLaw<T> + ?Sized>(&mut self, law: &L) -> Result<(), SimError> {
        let sys = LoopSystem::<_, _, _, _, Q, N>::new(
            &self.ship,
            &self.rig,
            &self.model,
            Some(law),
            self.s.held,
            self.config.winch(),
        );
        let s = &self.s;
        let mut dq = SVector::<T, Q>::zeros();
        let e = match self.config.actuators() {
            Actuators::Winch | Actuators::Elastic => sys.eval::<true, N>(s.t, &s.y, &mut dq)?,
            Actuators::Ideal => {
                let q = s.y.fixed_rows::<Q>(0).into_owned();
                sys.eval::<true, Q>(s.t, &q, &mut dq)?
            }
        };
        let q = s.y.fixed_rows::<Q>(0).into_owned();
        let applied = e.forces.applied;
        let crane = self.rig.kinematics(&self.ship.ship_motion(s.t));
        let out = self.model.output(s.t, &q, &crane, &applied)?;
        let s = &mut self.s;
        s.delivered = applied;
        s.commands = e.command;
        s.current = Current {
            rope: self.model.rope_angles(&q),
            tensions: applied,
            out,
        };
        Ok(())
    }

    /// The ending event that already holds now, if any.
    fn holding_stop<L: TensionLaw<T> + ?Sized>(&self, law: Option<&L>) -> Option<StopReason<T>> {
        let sys = self.system(law);
        let (slack, c, v) = self.thresholds();
        let s = &self.s;
        match self.config.actuators() {
            Actuators::Winch | Actuators::Elastic => {
                LoopEvents::<_, _, _, _, Q, N, N>::new(&sys, slack, c, v).holding_stop(s.t, &s.y)
            }
            Actuators::Ideal => {
                let q = s.y.fixed_rows::<Q>(0).into_owned();
                LoopEvents::<_, _, _, _, Q, N, Q>::new(&sys, slack, c, v).holding_stop(s.t, &q)
            }
        }
    }

    fn thresholds(&self) -> (T, T, T) {
        (
            self.config.slack_threshold(),
            self.config.min_cos_psi(),
            self.config.speed_limit(),
        )
    }

    fn system<'a, L: TensionLaw<T> + ?Sized>(
        &'a self,
        law: Option<&'a L>,
    ) -> LoopSystem<'a, T, S, M, L, Q, N> {
        LoopSystem::new(
            &self.ship,
            &self.rig,
            &self.model,
            law,
            self.s.held,
            self.config.winch(),
        )
        .with_taglines(self.config.taglines())
    }

    /// One interval. `stepped` (a stepping call, not [`Plant::run`], which does both itself):
    /// first stop if an ending event already holds, and leave the new sample in
    /// [`Plant::sample`].
    fn advance_with<L: TensionLaw<T> + ?Sized>(
        &mut self,
        law: Option<&L>,
        stepped: bool,
    ) -> Result<Advance<T>, SimError> {
        if let Some(stop) = self.s.stop {
            return Ok(Advance::Held(stop));
        }
        if !self.s.started {
            // No command yet: the winches start at zero tension (a command of zero).
            self.command([T::zero(); 3]);
        }
        if stepped && let Some(stop) = self.holding_stop(law) {
            self.s.stop = Some(stop);
            return Ok(Advance::Held(stop));
        }
        let pending = self.s.pending;
        let switches = self.s.pipeline.commit(pending);
        self.s.measured = None;
        let t_next = self.config.sample_period() * lit::<T>((self.s.k + 1) as f64);
        // A command arriving inside the interval (a loop latency between samples, jitter):
        // integrate to its instant and switch the held command there.
        let mut event = None;
        let t_k = self.s.t;
        for &(offset, command) in switches.as_slice() {
            let t_switch = t_k + offset;
            if t_switch >= t_next {
                break;
            }
            event = self.integrate_to(law, t_switch)?;
            if event.is_some() {
                break;
            }
            let s = &mut self.s;
            s.t = t_switch;
            s.held = command;
            if self.config.actuators() == Actuators::Ideal {
                for (i, c) in command.iter().enumerate() {
                    s.y[Q + i] = *c;
                }
            }
            s.stepper.reset();
        }
        let event = match event {
            Some(e) => Some(e),
            None => self.integrate_to(law, t_next)?,
        };
        let continuous = law.is_some();
        if let Some((index, te)) = event {
            self.s.t = te;
            if let Some(law) = law {
                self.deliver(law)?;
            } else {
                self.s.current = self.evaluate_at(te)?;
            }
            let stop = match SwingEvent::from_index(index) {
                Some(SwingEvent::Singular) => StopReason::Singular { t: te },
                _ => StopReason::SlackRope { t: te },
            };
            self.s.stop = Some(stop);
            // The state at the event is the run's last sample (tallied).
            self.sample_now(true);
            return Ok(Advance::Event(stop));
        }
        let ideal = self.config.actuators() == Actuators::Ideal;
        let s = &mut self.s;
        s.k += 1;
        s.t = t_next;
        if continuous {
            if ideal {
                // The tensions an ideal continuous law reads next: those it applied at the
                // last delivered sample.
                s.held = s.delivered;
                for i in 0..3 {
                    s.y[Q + i] = s.held[i];
                }
                s.stepper.reset();
            }
        } else {
            s.stepper.reset();
        }
        match law {
            // The continuous law's sample: its output at the new instant.
            Some(law) => self.deliver(law)?,
            None => {
                self.s.current = self.evaluate_at(t_next)?;
            }
        }
        if stepped {
            self.sample_now(false);
        }
        Ok(Advance::Reached)
    }

    /// Integrates the current interval to `t_next`; the event `(index, time)` that stopped it.
    fn integrate_to<L: TensionLaw<T> + ?Sized>(
        &mut self,
        law: Option<&L>,
        t_next: T,
    ) -> Result<Option<(usize, T)>, SimError> {
        let (slack, c, v) = self.thresholds();
        let sys = LoopSystem::<_, _, _, _, Q, N>::new(
            &self.ship,
            &self.rig,
            &self.model,
            law,
            self.s.held,
            self.config.winch(),
        )
        .with_taglines(self.config.taglines())
        .sharing_instants(matches!(self.config.integrator(), Integrator::Rk4 { .. }));
        let s = &mut self.s;
        // The work bound: this interval's share of the budget (see `SimConfig::work_limit`).
        let limit = self.config.work_limit(t_next - s.t);
        let options = Options::new().with_max_evaluations(limit)?;
        let span = to_f64(t_next - s.t);
        let budget = |e: OdeError<_>| match e {
            OdeError::WorkLimit {
                t,
                evaluations,
                limit,
            } => SimError::WorkBudget {
                t,
                evaluations,
                simulated: span,
                limit,
            },
            e => SimError::Ode(e),
        };
        let event = |r: Reason<T, N>| match r {
            Reason::Event { index, t, .. } => Some((index, t)),
            _ => None,
        };
        let event_q = |r: Reason<T, Q>| match r {
            Reason::Event { index, t, .. } => Some((index, t)),
            _ => None,
        };
        let (t0, counter) = (s.t, &mut s.counter);
        // The event set sized by the model: a model whose slack ends the run watches the first
        // `UNTIL_SLACK` events only (the others could not change its run).
        let until_slack = self.model.slack_ends_run();
        macro_rules! watch {
            ($st:expr, $y:expr, $rec:expr, $ev:expr) => {
                if until_slack {
                    integrate::<_, _, { SwingEvent::UNTIL_SLACK }, _, _, _, _>(
                        $st, &sys, t0, $y, t_next, &options, $rec, $ev,
                    )
                } else {
                    integrate::<_, _, { SwingEvent::COUNT }, _, _, _, _>(
                        $st, &sys, t0, $y, t_next, &options, $rec, $ev,
                    )
                }
            };
        }
        Ok(match &mut s.stepper {
            LoopStepper::Rk4(st) => {
                let ev = LoopEvents::<_, _, _, _, Q, N, N>::new(&sys, slack, c, v);
                let rec = &mut Recorder {
                    counter,
                    tension: |t, y: &_| ev.hoist_tension(t, y),
                };
                event(watch!(st, &mut s.y, rec, &ev).map_err(budget)?.reason)
            }
            LoopStepper::Dopri5(st) => {
                let ev = LoopEvents::<_, _, _, _, Q, N, N>::new(&sys, slack, c, v);
                let rec = &mut Recorder {
                    counter,
                    tension: |t, y: &_| ev.hoist_tension(t, y),
                };
                event(watch!(st, &mut s.y, rec, &ev).map_err(budget)?.reason)
            }
            LoopStepper::IdealRk4(st) => {
                let ev = LoopEvents::<_, _, _, _, Q, N, Q>::new(&sys, slack, c, v);
                let mut q = s.y.fixed_rows::<Q>(0).into_owned();
                let rec = &mut Recorder {
                    counter,
                    tension: |t, y: &_| ev.hoist_tension(t, y),
                };
                let r = watch!(st, &mut q, rec, &ev).map_err(budget)?;
                s.y.fixed_rows_mut::<Q>(0).copy_from(&q);
                event_q(r.reason)
            }
            LoopStepper::IdealDopri5(st) => {
                let ev = LoopEvents::<_, _, _, _, Q, N, Q>::new(&sys, slack, c, v);
                let mut q = s.y.fixed_rows::<Q>(0).into_owned();
                let rec = &mut Recorder {
                    counter,
                    tension: |t, y: &_| ev.hoist_tension(t, y),
                };
                let r = watch!(st, &mut q, rec, &ev).map_err(budget)?;
                s.y.fixed_rows_mut::<Q>(0).copy_from(&q);
                event_q(r.reason)
            }
        })
    }

    /// The sample at the current state, stored; `tally`: counted in the report.
    fn sample_now(&mut self, tally: bool) -> Sample<T> {
        let c = &self.s.current;
        let out = &c.out;
        let bounds = self.config.bounds();
        let margin = bounds
            .with_hoist_min(self.config.slack_threshold())
            .ok()
            .and_then(|b| self.model.statics_margin(out, &b));
        let sample = Sample {
            t: self.s.t,
            swing: c.rope,
            payload: out.payload.position,
            payload_velocity: out.payload.velocity,
            jib_head: out.crane.jib_head.position,
            hoist_tension: out.hoist_tension,
            hoist_length: out.hoist[0],
            lengths: out.lines.map(|l| l.length),
            rates: out.lines.map(|l| l.rate),
            tensions: c.tensions,
            commands: self.s.commands,
            margin,
            pay_out: self
                .config
                .taglines()
                .map(|_| [self.s.y[Q], self.s.y[Q + 1], self.s.y[Q + 2]]),
        };
        if tally {
            self.s.tally.record(&sample, &bounds);
        }
        self.s.sample = sample;
        sample
    }

    /// The state now, with the command acting now (before the first command: zero tensions
    /// and commands).
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// plant.step([25.0; 3])?;
    /// let s = plant.sample();
    /// assert_eq!((s.t, s.commands, plant.steps()), (0.02, [25.0; 3], 1));
    /// assert_eq!(plant.stopped(), None);
    /// assert_eq!(plant.config().sample_period(), 0.02);
    /// assert_eq!(plant.model().payload().mass(), 25.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn sample(&self) -> &Sample<T> {
        &self.s.sample
    }

    /// Time now \[s\] (example: [`Plant::step`]).
    #[must_use]
    pub fn time(&self) -> T {
        self.s.t
    }

    /// Completed sample intervals since the start (example: [`Plant::sample`]).
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.s.k
    }

    /// Why the plant stopped, `None` while it runs (example: [`Plant::sample`]).
    #[must_use]
    pub fn stopped(&self) -> Option<StopReason<T>> {
        self.s.stop
    }

    /// The configuration (example: [`Plant::sample`]).
    #[must_use]
    pub fn config(&self) -> &SimConfig<T> {
        &self.config
    }

    /// The payload model (example: [`Plant::sample`]).
    #[must_use]
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The crane.
    ///
    /// # Example
    /// ```
    /// # use ttas::{crane::Crane, payload::Payload, ship::ShipMotion, swing::*};
    /// # use ttas::simulation::{Plant, SimConfig};
    /// let model = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, ShipMotion::at_rest());
    /// let plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(*plant.crane(), Crane::paper());
    /// assert_eq!(*plant.ship(), ShipMotion::at_rest());
    /// assert_eq!(plant.state()[0], 0.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn crane(&self) -> &Crane<T> {
        self.rig.crane()
    }

    /// The ship-motion source (example: [`Plant::crane`]).
    #[must_use]
    pub fn ship(&self) -> &S {
        self.ship.inner()
    }

    /// Changes the ship-motion source through `f` (a source the caller drives, such as the
    /// inputs of a co-simulation, [`crate::ship::HeldMotion`]) and refreshes the outputs at
    /// the current time with it; returns `f`'s result.
    ///
    /// # Errors
    /// [`SimError::Model`] when the model cannot be evaluated with the new motion (the plant
    /// keeps the new source; step it only after a valid one).
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::{HeldMotion, ShipMotion}};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, HeldMotion::new(0.0, ShipMotion::at_rest()));
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// let mut tilted = ShipMotion::at_rest();
    /// tilted.angle.x = 0.05;
    /// let t = plant.time();
    /// plant.update_ship(|held| held.set(t, tilted))?;
    /// assert_eq!(plant.measurement().ship, tilted);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn update_ship<R>(&mut self, f: impl FnOnce(&mut S) -> R) -> Result<R, SimError> {
        let r = f(self.ship.inner_mut());
        self.refresh()?;
        Ok(r)
    }

    /// Changes the payload model through `f` (a hoist profile set from outside, a parameter
    /// changed between intervals) and refreshes the outputs at the current time; returns `f`'s
    /// result.
    ///
    /// # Errors
    /// As [`Plant::update_ship`].
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::ShipMotion};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, ShipMotion::at_rest());
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// plant.update_model(|pm| pm.set_hoist(HoistProfile::constant(1.5).unwrap()))?;
    /// assert_eq!(plant.sample().hoist_length, 1.5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn update_model<R>(&mut self, f: impl FnOnce(&mut M) -> R) -> Result<R, SimError> {
        let r = f(&mut self.model);
        self.refresh()?;
        Ok(r)
    }

    /// The outputs at `t` in the current state with the held command.
    fn evaluate_at(&self, t: T) -> Result<Current<T>, SimError> {
        let taglines = self.config.taglines();
        evaluate(
            &self.ship,
            &self.rig,
            &self.model,
            taglines,
            self.s.held,
            t,
            &self.s.y,
        )
    }

    /// The outputs at the current time evaluated again (the sample not tallied again).
    fn refresh(&mut self) -> Result<(), SimError> {
        self.s.measured = None;
        self.s.current = self.evaluate_at(self.s.t)?;
        self.sample_now(false);
        Ok(())
    }

    /// The integrated state: the payload model's `Q` components, then the three tensions
    /// (with elastic taglines the three paid-out lengths) (example: [`Plant::crane`]).
    #[must_use]
    pub fn state(&self) -> &SVector<T, N> {
        &self.s.y
    }

    /// The run so far as [`simulate`](super::simulate) reports it (the stop reason
    /// [`StopReason::Finished`] while the plant runs).
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// for _ in 0..10 { plant.step([25.0; 3])?; }
    /// let r = plant.report();
    /// assert_eq!(r.stop, ttas::simulation::StopReason::Finished);
    /// assert_eq!((r.min_tension, r.max_tension), (25.0, 25.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn report(&self) -> SimReport<T> {
        self.s.tally.finish(
            self.s.stop.unwrap_or(StopReason::Finished),
            self.s.t,
            &self.s.counter,
            self.s.stepper.stats(),
        )
    }
}

/// The run state at `t = 0` in `initial` (winches unset).
fn start<T, S, M, const Q: usize, const N: usize>(
    ship: &Memo<S, T>,
    rig: &CraneRig<T>,
    model: &M,
    config: &SimConfig<T>,
    initial: SVector<T, Q>,
) -> Result<LoopState<T, Q, N>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
{
    model.check_state(&initial)?;
    let ts = config.sample_period();
    let tau = match config.actuators() {
        Actuators::Winch => config.winch().tau(),
        Actuators::Ideal | Actuators::Elastic => T::zero(),
    };
    let pipeline = Pipeline::new(
        rig.crane(),
        &config.sensing(),
        config.loop_latency(),
        ts,
        config.bounds().t_min(),
        tau,
    )?;
    let mut y = SVector::<T, N>::zeros();
    y.fixed_rows_mut::<Q>(0).copy_from(&initial);
    let taglines = config.taglines();
    if taglines.is_some() {
        // Each elastic line just taut (no tension) until the first command.
        let view = rig.view::<true>(&ship.ship_motion(T::zero()));
        let lines = model.lines(T::zero(), &initial, &view)?;
        for i in 0..3 {
            y[Q + i] = lines[i].length;
        }
    }
    let current = evaluate(ship, rig, model, taglines, [T::zero(); 3], T::zero(), &y)?;
    Ok(LoopState {
        stepper: LoopStepper::new(config.integrator(), config.actuators())?,
        pipeline,
        initial,
        y,
        t: T::zero(),
        k: 0,
        started: false,
        stop: None,
        held: [T::zero(); 3],
        pending: [T::zero(); 3],
        commands: [T::zero(); 3],
        delivered: [T::zero(); 3],
        measured: None,
        current,
        sample: Sample::zeros(),
        counter: EventCounter::new(),
        tally: Tally::new(),
    })
}

/// The outputs at `(t, y)` with the tensions in `y` (winch states, or the held command), or
/// with elastic `taglines` the stretch tensions of the paid-out lengths in `y` under `held`.
#[allow(clippy::too_many_arguments)]
fn evaluate<T, S, M, const Q: usize, const N: usize>(
    ship: &Memo<S, T>,
    rig: &CraneRig<T>,
    model: &M,
    taglines: Option<ElasticTaglines<T>>,
    held: [T; 3],
    t: T,
    y: &SVector<T, N>,
) -> Result<Current<T>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
{
    let q = y.fixed_rows::<Q>(0).into_owned();
    let mut tensions = [y[Q], y[Q + 1], y[Q + 2]];
    let motion = ship.ship_motion(t);
    if let Some(taglines) = taglines {
        let lines = model.lines(t, &q, &rig.view::<true>(&motion))?;
        for i in 0..3 {
            tensions[i] = taglines
                .tension_and_rate(lines[i].length, lines[i].rate, y[Q + i], held[i])
                .0;
        }
    }
    let crane = rig.kinematics(&motion);
    let out = model.output(t, &q, &crane, &tensions)?;
    Ok(Current {
        rope: model.rope_angles(&q),
        tensions,
        out,
    })
}

/// The number of controller intervals in `config`'s duration (rounded to the nearest whole
/// number, at least one).
pub(super) fn intervals<T: Scalar>(config: &SimConfig<T>) -> u64 {
    let n = to_f64(config.duration() / config.sample_period());
    // `with_sample_period` keeps n ≤ MAX_SAMPLES, `paper` keeps n ≤ 5·10⁶.
    (n + 0.5).clamp(1.0, SimConfig::<T>::MAX_SAMPLES as f64) as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{AirDamping, AllocationSettings, LineDamper, TensionLaw};
    use crate::crane::Crane;
    use crate::estimation::EstimatorSettings;
    use crate::payload::Payload;
    use crate::sensors::SensorSuite;
    use crate::ship::SineExcitation;
    use crate::simulation::simulate;
    use crate::simulation::Sensing;
    use crate::statics::TensionBounds;
    use crate::swing::HoistProfile;
    use std::vec::Vec;

    fn model(condition: u8) -> SwingModel<f64, SineExcitation<f64>> {
        SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(condition).unwrap(),
        )
    }

    /// The settings the loop does not run together are refused, each by name; the others run.
    #[test]
    fn conflicting_loop_settings_are_refused() {
        let base = SimConfig::paper(1.0).unwrap();
        let sensed =
            Sensing::perfect().with_suite(SensorSuite::typical(1), EstimatorSettings::paper());
        let continuous = base.with_law_evaluation(LawEvaluation::Continuous);
        let cases = [
            (continuous.with_sensing(sensed), "sensing"),
            (
                base.with_loop_latency(0.04)
                    .unwrap()
                    .with_law_evaluation(LawEvaluation::Continuous),
                "loop_latency",
            ),
        ];
        for (config, name) in cases {
            let e = Plant::new(model(1), SwingState::zeros(), &config).unwrap_err();
            assert_eq!(
                e,
                SimError::Unsupported {
                    setting: name,
                    with: "a continuous law"
                }
            );
        }
        for config in [
            base.with_actuators(Actuators::Ideal),
            base.with_sensing(sensed).with_loop_latency(0.04).unwrap(),
            base.with_actuators(Actuators::Ideal).with_sensing(sensed),
            continuous,
        ] {
            assert!(Plant::new(model(1), SwingState::zeros(), &config).is_ok());
        }
        // Stepped by its caller, the continuous mode has no law to evaluate.
        let mut plant = Plant::new(model(1), SwingState::zeros(), &continuous).unwrap();
        assert!(matches!(
            plant.advance(),
            Err(SimError::Unsupported {
                setting: "law_evaluation",
                ..
            })
        ));
    }

    /// Drives a plant with `law` as `simulate` does; returns every sample `simulate` would emit.
    fn drive<L: TensionLaw<f64>>(
        model: SwingModel<f64, SineExcitation<f64>>,
        law: &mut L,
        initial: SwingState<f64>,
        config: &SimConfig<f64>,
    ) -> (Vec<Sample<f64>>, SimReport<f64>) {
        let n = (config.duration() / config.sample_period() + 0.5) as u64;
        let mut plant = Plant::new(model, initial, config).unwrap();
        law.reset();
        let mut out = Vec::new();
        for k in 0..=n {
            let c = law.command(&plant.measurement());
            out.push(plant.command(c));
            if k == n {
                break;
            }
            match plant.advance().unwrap() {
                Advance::Reached => {}
                Advance::Held(_) => break,
                Advance::Event(_) => {
                    out.push(*plant.sample());
                    break;
                }
            }
        }
        (out, plant.report())
    }

    fn reference<L: TensionLaw<f64>>(
        model: &SwingModel<f64, SineExcitation<f64>>,
        law: &mut L,
        initial: SwingState<f64>,
        config: &SimConfig<f64>,
    ) -> (Vec<Sample<f64>>, SimReport<f64>) {
        let mut out = Vec::new();
        let report = simulate(model, law, initial, config, &mut |s: &Sample<f64>| {
            out.push(*s)
        })
        .unwrap();
        (out, report)
    }

    #[test]
    fn plant_driven_by_a_law_gives_simulate_bit_for_bit() {
        // Exact equality (`==` on f64 is bitwise here: no NaN in a finished run): the plant
        // performs the same operations in the same order as the loop in `simulate`.
        let bounds = TensionBounds::actuator_default();
        for condition in 1..=3 {
            for integ in [
                Integrator::Rk4 { step: 2e-3 },
                Integrator::Dopri5 {
                    rtol: 1e-8,
                    atol: 1e-10,
                },
            ] {
                let cfg = SimConfig::paper(10.0)
                    .unwrap()
                    .with_integrator(integ)
                    .unwrap();
                let mut a = LineDamper::new(20.0, 20.0, bounds).unwrap();
                let mut b = a;
                let x0 = SwingState::new(0.05, -0.03, 0.0, 0.1);
                let got = drive(model(condition), &mut a, x0, &cfg);
                let want = reference(&model(condition), &mut b, x0, &cfg);
                assert_eq!(got.0.len(), 501);
                assert_eq!(got, want, "condition {condition}, {integ:?}");
            }
        }
        let mut a = AirDamping::new(AllocationSettings::paper(), 60.0).unwrap();
        let mut b = a;
        let cfg = SimConfig::paper(20.0).unwrap();
        let got = drive(model(1), &mut a, SwingState::zeros(), &cfg);
        let want = reference(&model(1), &mut b, SwingState::zeros(), &cfg);
        assert_eq!(got, want);
    }

    #[test]
    fn stopping_runs_match_simulate_too() {
        // A slack rope crossed inside an interval (tagline pull lifting the payload) and a
        // slack rope holding from the start (threshold above the static hoist tension).
        struct Pull;
        impl TensionLaw<f64> for Pull {
            fn name(&self) -> &'static str {
                "pull"
            }
            fn command(&mut self, m: &Measurement<f64>) -> [f64; 3] {
                [if m.t > 0.5 { 2000.0 } else { 20.0 }; 3]
            }
        }
        let cfg = SimConfig::paper(5.0).unwrap();
        let got = drive(model(1), &mut Pull, SwingState::zeros(), &cfg);
        let want = reference(&model(1), &mut Pull, SwingState::zeros(), &cfg);
        assert!(matches!(want.1.stop, StopReason::SlackRope { .. }));
        assert_eq!(got, want);
        let cfg = cfg.with_slack_threshold(1e4).unwrap();
        let got = drive(model(1), &mut Pull, SwingState::zeros(), &cfg);
        let want = reference(&model(1), &mut Pull, SwingState::zeros(), &cfg);
        assert_eq!(want.0.len(), 1);
        assert_eq!(got, want);
    }

    #[test]
    fn reset_replays_the_same_run() {
        let mut plant = Plant::new(
            model(2),
            SwingState::zeros(),
            &SimConfig::paper(1.0).unwrap(),
        )
        .unwrap();
        let mut first = Vec::new();
        for _ in 0..30 {
            plant.step([25.0, 20.0, 15.0]).unwrap();
            first.push(*plant.sample());
        }
        plant.reset(None).unwrap();
        for s in &first {
            plant.step([25.0, 20.0, 15.0]).unwrap();
            assert_eq!(plant.sample(), s);
        }
        assert!(plant
            .reset(Some(SwingState::new(f64::INFINITY, 0.0, 0.0, 0.0)))
            .is_err());
        assert_eq!(plant.sample(), first.last().unwrap());
    }

    /// A clone taken mid-run, with sensing and noise on and a loop latency, steps on as the
    /// original, bit for bit.
    #[allow(clippy::float_cmp)] // a change of θ is meant: any
    #[test]
    fn a_snapshot_replays_the_run_with_sensing() {
        use crate::control::{Tracking, TrackingGains};
        let sensed =
            Sensing::perfect().with_suite(SensorSuite::typical(5), EstimatorSettings::paper());
        let cfg = SimConfig::paper(10.0)
            .unwrap()
            .with_sensing(sensed)
            .with_loop_latency(0.06)
            .unwrap();
        let mut plant = Plant::new(model(3), SwingState::new(0.05, 0.02, 0.0, 0.0), &cfg).unwrap();
        let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
        let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
        for _ in 0..100 {
            plant.step_law(&mut law).unwrap();
        }
        let (snap, snap_law) = (plant.clone(), law);
        let mut first = Vec::new();
        for _ in 0..150 {
            plant.step_law(&mut law).unwrap();
            first.push(*plant.sample());
        }
        let (mut plant, mut law) = (snap, snap_law);
        for s in &first {
            plant.step_law(&mut law).unwrap();
            assert_eq!(plant.sample(), s);
        }
        assert!(first.iter().any(|s| s.swing[0] != first[0].swing[0]));
    }
}
