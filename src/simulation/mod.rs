//! Closed-loop simulation: the swing model with winches, a tension law sampled and held at a
//! fixed controller rate, the ODE integrators, and the model's events.
//!
//! ```text
//! k = 0, 1, …:   measure at t_k → law → command (held on [t_k, t_k+1))
//!                stop if an ending event already holds at t_k (F_R ≤ F_R,min, |cos ψ| ≤ c_min)
//!                integrate [θ, ψ, θ̇, ψ̇, T1, T2, T3] over [t_k, t_k+1], landing on t_k+1 exactly,
//!                with the events of [`SwingEvent`] located on the dense output
//! ```
//!
//! The parts have a home each: the loop and its settings here, the events in `events.rs`
//! ([`SwingEvent`]), the report and the error in `report.rs` ([`SimReport`], [`StopReason`],
//! [`SimError`]), what the law sees and how late its command acts in `sensing.rs` ([`Sensing`],
//! [`SimConfig::with_loop_latency`]: perfect sensing and no latency by default), the
//! perfect-sensor measurement on the measurement type
//! ([`crate::control::Measurement::perfect`]) and the statics margin of a
//! swinging state in the statics ([`margin_while_swinging`]).
//!
//! Tension commands at `T_min` or `T_max` are counted at the sample instants (commands are
//! piecewise constant, so that is exact). The winch tensions start at the first command.
//!
//! [`SimConfig::with_actuators`] ([`Actuators::Ideal`]: the tension is the command, state
//! `[θ, ψ, θ̇, ψ̇]`) and [`SimConfig::with_law_evaluation`] ([`LawEvaluation::Continuous`]: the
//! law inside the right-hand side) select the other modes, run in `continuous.rs` with the same
//! events and observer grid.
//!
//! Nothing here allocates: the observer receives each [`Sample`] by reference.

mod continuous;
mod events;
mod plant;
mod report;
mod sensing;

pub use continuous::ContinuousLaw;
pub use events::SwingEvent;
pub use plant::{Advance, Plant};
pub use report::{SimError, SimReport, StopReason};
pub use sensing::{Sensing, MAX_LOOP_LATENCY_SAMPLES};

use events::{EventCounter, SwingEvents};
use report::Tally;

use nalgebra::Vector3;

use crate::control::TensionLaw;
use crate::ode::{integrate, Dopri5, ExplicitRk, Options, Reason, Stepper, Tolerances};
use crate::scalar::{lit, to_f64, Scalar};
use crate::ship::ShipMotionSource;
use crate::statics::{margin_while_swinging, TensionBounds};
use crate::swing::{
    SwingError, SwingModel, SwingOutput, SwingState, SwingWithWinches, WinchParams, WinchState,
    TENSION,
};
use crate::validate::{check, ParamError};

/// Which integrator advances the model between controller samples.
///
/// # Example
/// ```
/// use ttas::simulation::Integrator;
/// let i = Integrator::Rk4 { step: 1e-3_f64 };
/// assert!(matches!(i, Integrator::Rk4 { .. }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator<T: Scalar> {
    /// Classical RK4 with a fixed step \[s\] (the sample period should be a multiple of it).
    Rk4 {
        /// Step size \[s\].
        step: T,
    },
    /// Adaptive Dormand–Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        rtol: T,
        /// Absolute tolerance.
        atol: T,
    },
}

impl<T: Scalar> Integrator<T> {
    /// The crate's default: Dopri5 at `rtol = 1e-8`, `atol = 1e-10` (the integrator of
    /// [`SimConfig::paper`]; its accuracy is stated in `docs/validation.md`).
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::Integrator;
    /// assert_eq!(Integrator::<f64>::dopri5_default(), Integrator::Dopri5 { rtol: 1e-8, atol: 1e-10 });
    /// ```
    #[must_use]
    pub fn dopri5_default() -> Self {
        Self::Dopri5 {
            rtol: lit(1e-8),
            atol: lit(1e-10),
        }
    }

    /// The crate's default fixed-step integrator: RK4 at a 1 ms step (20 steps per 50 Hz
    /// controller period).
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::Integrator;
    /// assert_eq!(Integrator::<f32>::rk4_default(), Integrator::Rk4 { step: 1e-3 });
    /// ```
    #[must_use]
    pub fn rk4_default() -> Self {
        Self::Rk4 { step: lit(1e-3) }
    }
}

/// Settings of a closed-loop run.
///
/// # Example
/// ```
/// use ttas::simulation::SimConfig;
/// let c = SimConfig::<f64>::paper(60.0).unwrap();
/// assert_eq!(c.sample_period(), 0.02);
/// assert!(SimConfig::<f64>::paper(-1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig<T: Scalar> {
    duration: T,
    sample_period: T,
    winch: WinchParams<T>,
    integrator: Integrator<T>,
    bounds: TensionBounds<T>,
    slack_threshold: T,
    min_cos_psi: T,
    speed_limit: T,
    sensing: Sensing<T>,
    loop_latency: T,
    actuators: Actuators,
    law_evaluation: LawEvaluation,
}

impl<T: Scalar> SimConfig<T> {
    /// Most controller samples one run may have (`duration / sample_period`), 10⁹.
    pub const MAX_SAMPLES: u64 = 1_000_000_000;

    /// The crate's realistic actuators for a run of `duration` \[s\]: 50 Hz sample-and-hold, winch
    /// lag τ = 0.1 s with a 1000 N/s rate limit, tensions `\[5, 150\]` N (counted for
    /// saturation), slack threshold `F_R = 0`, singularity threshold `|cos ψ| = 0.1`, winch speed
    /// limit 2 m/s, Dopri5 at rtol = 1e-8, atol = 1e-10.
    ///
    /// # Errors
    /// [`ParamError`] naming `duration` unless it lies in `(0, 1e5]` s (about 28 h, 5·10⁶
    /// controller samples at 50 Hz; `1e300` was accepted and never finished).
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f32>::paper(10.0).unwrap();
    /// assert_eq!(c.duration(), 10.0);
    /// ```
    pub fn paper(duration: T) -> Result<Self, ParamError> {
        Ok(Self {
            duration: check::in_range(
                "duration",
                check::positive("duration", duration)?,
                0.0,
                1e5,
            )?,
            sample_period: lit(0.02),
            winch: WinchParams::new(lit(0.1), lit(1000.0))?,
            integrator: Integrator::dopri5_default(),
            bounds: TensionBounds::actuator_default(),
            slack_threshold: T::zero(),
            min_cos_psi: lit(0.1),
            speed_limit: lit(2.0),
            sensing: Sensing::perfect(),
            loop_latency: T::zero(),
            actuators: Actuators::Winch,
            law_evaluation: LawEvaluation::Sampled,
        })
    }

    /// With another controller sample period \[s\] (≥ 1 µs, ≤ duration, and at most
    /// [`SimConfig::MAX_SAMPLES`] samples in the run).
    ///
    /// # Errors
    /// [`ParamError`] naming `sample_period`.
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::SimConfig;
    /// let c = SimConfig::<f64>::paper(1.0).unwrap();
    /// assert!(c.with_sample_period(2.0).is_err());
    /// // 1e5 s at 1 µs would be 1e11 samples.
    /// assert!(SimConfig::<f64>::paper(1e5).unwrap().with_sample_period(1e-6).is_err());
    /// ```
    pub fn with_sample_period(mut self, ts: T) -> Result<Self, ParamError> {
        let duration = to_f64(self.duration);
        check::in_range(
            "sample_period",
            ts,
            (duration / Self::MAX_SAMPLES as f64).max(1e-6),
            duration,
        )?;
        self.sample_period = ts;
        Ok(self)
    }
    /// With another winch model.
    #[must_use]
    pub fn with_winch(mut self, winch: WinchParams<T>) -> Self {
        self.winch = winch;
        self
    }
    /// With another integrator (validated: RK4 step in `(0, sample_period]`, tolerances > 0).
    ///
    /// # Errors
    /// [`ParamError`] naming `step`, `rtol` or `atol`.
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::{Integrator, SimConfig};
    /// let c = SimConfig::<f64>::paper(1.0).unwrap();
    /// assert!(c.with_integrator(Integrator::Rk4 { step: 0.0 }).is_err());
    /// ```
    pub fn with_integrator(mut self, integrator: Integrator<T>) -> Result<Self, ParamError> {
        match integrator {
            Integrator::Rk4 { step } => {
                check::in_range("step", step, 1e-9, to_f64(self.sample_period))?;
            }
            Integrator::Dopri5 { rtol, atol } => {
                check::positive("rtol", rtol)?;
                check::positive("atol", atol)?;
            }
        }
        self.integrator = integrator;
        Ok(self)
    }
    /// With other tension bounds (for the saturation count).
    #[must_use]
    pub fn with_bounds(mut self, bounds: TensionBounds<T>) -> Self {
        self.bounds = bounds;
        self
    }
    /// With another slack threshold `F_R,min` ≥ 0 \[N\].
    ///
    /// # Errors
    /// [`ParamError`] naming `slack_threshold`.
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert!(c.with_slack_threshold(-1.0).is_err());
    /// ```
    pub fn with_slack_threshold(mut self, f: T) -> Result<Self, ParamError> {
        self.slack_threshold = check::non_negative("slack_threshold", f)?;
        Ok(self)
    }
    /// With another winch speed limit > 0 \[m/s\].
    ///
    /// # Errors
    /// [`ParamError`] naming `speed_limit`.
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert!(c.with_speed_limit(0.0).is_err());
    /// ```
    pub fn with_speed_limit(mut self, v: T) -> Result<Self, ParamError> {
        self.speed_limit = check::positive("speed_limit", v)?;
        Ok(self)
    }
    /// With another singularity threshold on `|cos ψ|` (in `\[0.01, 0.99\]`; it should exceed the
    /// model's own validity threshold, 0.05 by default).
    ///
    /// # Errors
    /// [`ParamError`] naming `min_cos_psi`.
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert!(c.with_min_cos_psi(0.999).is_err());
    /// ```
    pub fn with_min_cos_psi(mut self, c: T) -> Result<Self, ParamError> {
        self.min_cos_psi = check::in_range("min_cos_psi", c, 0.01, 0.99)?;
        Ok(self)
    }

    /// Duration \[s\].
    #[must_use]
    pub fn duration(&self) -> T {
        self.duration
    }
    /// Controller sample period \[s\].
    #[must_use]
    pub fn sample_period(&self) -> T {
        self.sample_period
    }
    /// Winch model.
    #[must_use]
    pub fn winch(&self) -> WinchParams<T> {
        self.winch
    }
    /// Integrator.
    #[must_use]
    pub fn integrator(&self) -> Integrator<T> {
        self.integrator
    }
    /// Tension bounds the saturation count uses.
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert_eq!(c.bounds().t_max(), [150.0; 3]);
    /// ```
    #[must_use]
    pub fn bounds(&self) -> TensionBounds<T> {
        self.bounds
    }
    /// Slack threshold `F_R,min` \[N\].
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert_eq!(c.slack_threshold(), 0.0);
    /// ```
    #[must_use]
    pub fn slack_threshold(&self) -> T {
        self.slack_threshold
    }
    /// Singularity threshold on `|cos ψ|`.
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert_eq!(c.min_cos_psi(), 0.1);
    /// ```
    #[must_use]
    pub fn min_cos_psi(&self) -> T {
        self.min_cos_psi
    }
    /// Winch speed limit \[m/s\] (an event, counted).
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(1.0).unwrap();
    /// assert_eq!(c.speed_limit(), 2.0);
    /// ```
    #[must_use]
    pub fn speed_limit(&self) -> T {
        self.speed_limit
    }

    /// With what the law sees ([`Sensing`]; default [`Sensing::perfect`], the true state).
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::EstimatorSettings;
    /// use ttas::sensors::SensorSuite;
    /// use ttas::simulation::{Sensing, SimConfig};
    /// let s = Sensing::perfect().with_suite(SensorSuite::typical(1), EstimatorSettings::paper());
    /// let c = SimConfig::<f64>::paper(10.0).unwrap().with_sensing(s);
    /// assert_eq!(c.sensing(), s);
    /// ```
    #[must_use]
    pub fn with_sensing(mut self, sensing: Sensing<T>) -> Self {
        self.sensing = sensing;
        self
    }
    /// With a loop latency \[s\]: every command acts that much after the sample it was computed
    /// from (see [`Sensing`]); a whole number of controller samples, at most
    /// [`MAX_LOOP_LATENCY_SAMPLES`]. Set the sample period first.
    ///
    /// # Errors
    /// [`ParamError`] naming `loop_latency` (negative, not finite, not a whole number of sample
    /// periods, or too long).
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(10.0).unwrap();
    /// assert_eq!(c.with_loop_latency(0.06).unwrap().loop_latency(), 0.06);
    /// assert!(c.with_loop_latency(0.05).is_err()); // 2.5 samples of 20 ms
    /// assert!(c.with_loop_latency(-0.02).is_err());
    /// ```
    pub fn with_loop_latency(mut self, latency: T) -> Result<Self, ParamError> {
        sensing::latency_samples(latency, self.sample_period)?;
        self.loop_latency = latency;
        Ok(self)
    }
    /// What the law sees (example: [`SimConfig::with_sensing`]).
    #[must_use]
    pub fn sensing(&self) -> Sensing<T> {
        self.sensing
    }
    /// Loop latency \[s\] (example: [`SimConfig::with_loop_latency`]).
    #[must_use]
    pub fn loop_latency(&self) -> T {
        self.loop_latency
    }
    /// With other actuators: [`Actuators::Winch`] (the default: the lag and rate limit of
    /// [`SimConfig::winch`]) or [`Actuators::Ideal`] (the tensions are the commands, the ODE
    /// state is the 4-dimensional swing state).
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::{Actuators, SimConfig};
    /// let c = SimConfig::<f64>::paper(1.0)?.with_actuators(Actuators::Ideal);
    /// assert_eq!(c.actuators(), Actuators::Ideal);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_actuators(mut self, actuators: Actuators) -> Self {
        self.actuators = actuators;
        self
    }
    /// With the law evaluated another way: [`LawEvaluation::Sampled`] (the default: once per
    /// controller sample, held) or [`LawEvaluation::Continuous`] (inside the right-hand side;
    /// memoryless laws only, see [`TensionLaw::memoryless_command`]).
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::{LawEvaluation, SimConfig};
    /// let c = SimConfig::<f64>::paper(1.0)?.with_law_evaluation(LawEvaluation::Continuous);
    /// assert_eq!(c.law_evaluation(), LawEvaluation::Continuous);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_law_evaluation(mut self, law_evaluation: LawEvaluation) -> Self {
        self.law_evaluation = law_evaluation;
        self
    }
    /// Actuators (example: [`SimConfig::with_actuators`]).
    #[must_use]
    pub fn actuators(&self) -> Actuators {
        self.actuators
    }
    /// How the law is evaluated (example: [`SimConfig::with_law_evaluation`]).
    #[must_use]
    pub fn law_evaluation(&self) -> LawEvaluation {
        self.law_evaluation
    }
}

/// The actuators between the law's command and the tagline tensions.
///
/// `Ideal` is for model validation, textbook comparisons and independent references: the
/// tension is the command at every instant, with no state of its own (approximating it with a
/// tiny winch lag τ makes the problem stiff: an explicit integrator then takes steps of a few
/// τ). `Winch` is the crate's realistic default.
///
/// With `serde`, written `"winch"` / `"ideal"`.
///
/// # Example
/// ```
/// use ttas::simulation::Actuators;
/// assert_ne!(Actuators::Ideal, Actuators::Winch);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum Actuators {
    /// A first-order lag with a rate limit per winch ([`SimConfig::winch`]); the ODE state
    /// carries the three tensions, which start at the first command.
    #[default]
    Winch,
    /// The tensions are the commands (negative or non-finite ones applied as zero).
    Ideal,
}

/// When the tension law is evaluated.
///
/// With `serde`, written `"sampled"` / `"continuous"`.
///
/// # Example
/// ```
/// use ttas::simulation::LawEvaluation;
/// assert_eq!(LawEvaluation::default(), LawEvaluation::Sampled);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum LawEvaluation {
    /// Once per controller sample (`t_k = k·T_s`), the command held until the next one: a
    /// digital controller.
    #[default]
    Sampled,
    /// At every right-hand-side evaluation, from the perfect-sensor measurement of the state
    /// being integrated (an analogue controller, or the continuous law of a model study). Only
    /// memoryless laws ([`TensionLaw::memoryless_command`] is `Some`); others are refused with
    /// [`SimError::NotMemoryless`]. The observer is still called on the controller grid.
    Continuous,
}

/// The state of the run at one controller sample.
///
/// # Example
/// See [`simulate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<T: Scalar> {
    /// Time \[s\].
    pub t: T,
    /// `[θ, ψ, θ̇, ψ̇]` \[rad, rad/s\].
    pub swing: SwingState<T>,
    /// Payload position \[m\] (inertial).
    pub payload: Vector3<T>,
    /// Payload velocity \[m/s\] (inertial).
    pub payload_velocity: Vector3<T>,
    /// Jib head position \[m\] (inertial).
    pub jib_head: Vector3<T>,
    /// Hoist tension `F_R` \[N\].
    pub hoist_tension: T,
    /// Hoist length \[m\].
    pub hoist_length: T,
    /// Tagline lengths `L_i` \[m\].
    pub lengths: [T; 3],
    /// Tagline length rates `L̇_i` \[m/s\].
    pub rates: [T; 3],
    /// Actual tensions `T_i` \[N\]: the winch states ([`Actuators::Winch`]), the commands
    /// themselves ([`Actuators::Ideal`]).
    pub tensions: [T; 3],
    /// Commanded tensions \[N\]: held for the interval starting here
    /// ([`LawEvaluation::Sampled`]), the law's output at this instant
    /// ([`LawEvaluation::Continuous`]).
    pub commands: [T; 3],
    /// Largest margin to the statics feasibility interval at this state \[N\] (the slack to the
    /// nearest bound at the best along-rope share; negative: not statically holdable within the
    /// bounds); `None` where the geometry is degenerate.
    pub margin: Option<T>,
}

/// Runs `model` under `law` from the swing state `initial` for `config.duration()` (rounded to
/// the nearest whole number of controller samples), calling `observer` at every controller
/// sample (including `t = 0` and the end).
///
/// # Errors
/// [`SimError`] for a non-finite initial state, a model that cannot be evaluated at a sample,
/// or an integrator failure. Slack rope and singular coordinates end the run normally with
/// the corresponding [`StopReason`].
///
/// # Example
/// ```
/// use ttas::control::NoControl;
/// use ttas::crane::CraneConfig;
/// use ttas::ship::SineExcitation;
/// use ttas::crane::Crane;
/// use ttas::simulation::{simulate, SimConfig, StopReason};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// use ttas::payload::Payload;
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let mut max_theta = 0.0_f64;
/// let report = simulate(&model, &mut NoControl, SwingState::zeros(),
///                       &SimConfig::paper(5.0)?, &mut |s: &ttas::simulation::Sample<f64>| {
///     max_theta = max_theta.max(s.swing[0].abs());
/// })?;
/// assert_eq!(report.stop, StopReason::Finished);
/// assert!(max_theta > 1e-3 && max_theta < 0.1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate<T, S, L, O>(
    model: &SwingModel<T, S>,
    law: &mut L,
    initial: SwingState<T>,
    config: &SimConfig<T>,
    observer: &mut O,
) -> Result<SimReport<T>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
    O: FnMut(&Sample<T>) + ?Sized,
{
    for x in initial.iter() {
        check::finite("initial_state", *x)?;
    }
    if (config.actuators, config.law_evaluation) != (Actuators::Winch, LawEvaluation::Sampled) {
        return continuous::simulate_mode(model, law, initial, config, observer);
    }
    match config.integrator {
        Integrator::Rk4 { step } => {
            let mut stepper = ExplicitRk::<T, 7, 4>::rk4(step)?;
            run(&mut stepper, model, law, initial, config, observer)
        }
        Integrator::Dopri5 { rtol, atol } => {
            let mut stepper = Dopri5::<T, 7>::new(Tolerances::new(rtol, atol)?);
            run(&mut stepper, model, law, initial, config, observer)
        }
    }
}

fn run<T, S, L, O, St>(
    stepper: &mut St,
    model: &SwingModel<T, S>,
    law: &mut L,
    initial: SwingState<T>,
    config: &SimConfig<T>,
    observer: &mut O,
) -> Result<SimReport<T>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
    O: FnMut(&Sample<T>) + ?Sized,
    St: Stepper<T, 7>,
{
    law.reset();
    // Borrow the ship motion (a `&S` is a motion source too): nothing is cloned or allocated.
    // The memo evaluates it once per distinct time (RK4's midpoint stages, the events at a
    // step's end), bit for bit.
    let mut sys = SwingWithWinches {
        model: model.with_ship(crate::ship::Memo::new(model.ship())),
        winch: config.winch,
        command: [T::zero(); 3],
    };
    let ts = config.sample_period;
    let n_samples = {
        let n = to_f64(config.duration / ts);
        // Round to the nearest whole sample count (duration is a multiple of ts up to rounding);
        // `with_sample_period` keeps n ≤ MAX_SAMPLES, `paper` keeps n ≤ 5·10⁶.
        (n + 0.5).clamp(1.0, SimConfig::<T>::MAX_SAMPLES as f64) as u64
    };
    let mut y = WinchState::zeros();
    y.fixed_rows_mut::<4>(0).copy_from(&initial);
    // The winches start at the first command.
    let first = evaluate_at(&sys, T::zero(), &y)?;
    let mut pipeline = sensing::Pipeline::new(
        model,
        &config.sensing,
        sensing::latency_samples(config.loop_latency, ts)?,
        ts,
        config.bounds.t_min(),
        config.winch.tau(),
    )?;
    sys.command = pipeline.command(
        law,
        T::zero(),
        &first,
        sys.model.ship().ship_motion(T::zero()),
    );
    for i in 0..3 {
        y[TENSION + i] = sys.command[i];
    }
    // The state at the current sample, evaluated once for the observer and the law.
    let mut current = evaluate_at(&sys, T::zero(), &y)?;
    let mut tally = Tally::new();
    let mut counter = EventCounter::new();
    let options = Options::new();
    let mut t = T::zero();
    let mut k = 0;
    let stop = loop {
        let events = SwingEvents {
            sys: &sys,
            slack: config.slack_threshold,
            min_cos_psi: config.min_cos_psi,
            speed: config.speed_limit,
            cache: core::cell::Cell::new(None),
        };
        emit(&sys, t, &current, config, &mut tally, observer);
        // An ending event that already holds has no crossing for the integrator to locate (a
        // rope slack from the start, or after a law's step change): it ends the run here.
        if let Some(stop) = holding_stop(&events, t, &y) {
            break stop;
        }
        if k == n_samples {
            break StopReason::Finished;
        }
        k += 1;
        let t_next = ts * lit::<T>(k as f64);
        let outcome = integrate(
            stepper,
            &sys,
            t,
            &mut y,
            t_next,
            &options,
            &mut counter,
            &events,
        )?;
        if let Reason::Event { index, t: te, .. } = outcome.reason {
            t = te;
            // The state at the event is valid up to the threshold: deliver it as a last sample.
            current = evaluate_at(&sys, t, &y)?;
            emit(&sys, t, &current, config, &mut tally, observer);
            break match SwingEvent::from_index(index) {
                Some(SwingEvent::Singular) => StopReason::Singular { t },
                _ => StopReason::SlackRope { t },
            };
        }
        t = t_next;
        stepper.reset();
        current = evaluate_at(&sys, t, &y)?;
        sys.command = pipeline.command(law, t, &current, sys.model.ship().ship_motion(t));
    };
    Ok(tally.finish(stop, t, (counter.speed, counter.first), stepper.stats()))
}

/// The ending event that already holds at `(t, y)` (its value at or below zero), if any.
fn holding_stop<T: Scalar, S: ShipMotionSource<T>>(
    events: &SwingEvents<'_, T, S>,
    t: T,
    y: &WinchState<T>,
) -> Option<StopReason<T>> {
    // `!(g > 0)`: NaN (a model that cannot be evaluated) is reported by the integrator instead.
    let holds = |e| {
        let g = events.value_of(e, t, y);
        g.is_finite() && g <= T::zero()
    };
    if holds(SwingEvent::SlackRope) {
        Some(StopReason::SlackRope { t })
    } else if holds(SwingEvent::Singular) {
        Some(StopReason::Singular { t })
    } else {
        None
    }
}

/// The model's full output at a sample, with the state it was evaluated for.
#[derive(Clone, Copy)]
struct Evaluated<T: Scalar> {
    swing: SwingState<T>,
    tensions: [T; 3],
    out: SwingOutput<T>,
}

fn evaluate_at<T: Scalar, S: ShipMotionSource<T>>(
    sys: &SwingWithWinches<T, S>,
    t: T,
    y: &WinchState<T>,
) -> Result<Evaluated<T>, SwingError> {
    let swing = SwingState::new(y[0], y[1], y[2], y[3]);
    let tensions = [y[TENSION], y[TENSION + 1], y[TENSION + 2]];
    let out = sys.model.evaluate(t, &swing, &tensions)?;
    Ok(Evaluated {
        swing,
        tensions,
        out,
    })
}

fn emit<T, S, O>(
    sys: &SwingWithWinches<T, S>,
    t: T,
    e: &Evaluated<T>,
    config: &SimConfig<T>,
    tally: &mut Tally<T>,
    observer: &mut O,
) where
    T: Scalar,
    S: ShipMotionSource<T>,
    O: FnMut(&Sample<T>) + ?Sized,
{
    let out = &e.out;
    let margin = config
        .bounds
        .with_hoist_min(config.slack_threshold)
        .ok()
        .and_then(|bounds| {
            margin_while_swinging(
                &out.crane.jib_head,
                &out.payload,
                &out.lines.map(|l| l.direction),
                out.hoist,
                sys.model.payload(),
                &bounds,
            )
        });
    let sample = Sample {
        t,
        swing: e.swing,
        payload: out.payload.position,
        payload_velocity: out.payload.velocity,
        jib_head: out.crane.jib_head.position,
        hoist_tension: out.hoist_tension,
        hoist_length: out.hoist[0],
        lengths: out.lines.map(|l| l.length),
        rates: out.lines.map(|l| l.rate),
        tensions: e.tensions,
        commands: sys.command,
        margin,
    };
    tally.record(&sample, &config.bounds);
    observer(&sample);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::NoControl;

    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::HoistProfile;
    use nalgebra::SVector;

    #[test]
    fn rk4_and_dopri5_runs_agree() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        );
        let mut last = [SVector::<f64, 4>::zeros(); 2];
        for (i, integ) in [
            Integrator::Rk4 { step: 1e-3 },
            Integrator::Dopri5 {
                rtol: 1e-10,
                atol: 1e-12,
            },
        ]
        .into_iter()
        .enumerate()
        {
            let cfg = SimConfig::paper(10.0)
                .unwrap()
                .with_integrator(integ)
                .unwrap();
            simulate(
                &model,
                &mut NoControl,
                SwingState::zeros(),
                &cfg,
                &mut |s: &Sample<f64>| {
                    last[i] = s.swing;
                },
            )
            .unwrap();
        }
        // RK4 at 1 ms: global error ~ (ωh)⁴ ≈ 3e-10 relative for ω ≈ 3 rad/s.
        assert!((last[0] - last[1]).amax() < 1e-8, "{:?}", last);
    }
}
