//! The settings of a closed-loop run ([`SimConfig`]): duration, controller sample period,
//! actuators ([`Actuators`]), when the law is evaluated ([`LawEvaluation`]), the integrator
//! ([`Integrator`]), the event thresholds, what the law sees and the loop latency
//! ([`Sensing`]). Every setting is validated by its `with_*` method; which combinations the
//! loop runs is stated on [`Plant`](super::Plant).

use crate::scalar::{lit, to_f64, Scalar};
use crate::statics::TensionBounds;
use crate::swing::WinchParams;
use crate::validate::{check, ParamError};

use super::sensing::{latency_samples, Sensing};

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
    work_budget: u64,
}

impl<T: Scalar> SimConfig<T> {
    /// Most controller samples one run may have (`duration / sample_period`), 10⁹.
    pub const MAX_SAMPLES: u64 = 1_000_000_000;

    /// Default work budget ([`SimConfig::with_work_budget`]): 10⁶ evaluations per simulated
    /// second. The heaviest run of the crate's studies (the sample scenarios, the paper's
    /// study with every series, the sensed study) spends under 10⁴ per second of an interval
    /// (`docs/validation.md`): a margin of over 100; RK4 fits it down to a 4 µs step.
    pub const DEFAULT_WORK_BUDGET: u64 = 1_000_000;

    /// Evaluations every controller interval may spend beyond the budget of its simulated
    /// span ([`SimConfig::work_limit`]): 10⁴, for the short interval (a first step's initial
    /// step-size search, the rejections after a command jump, located events); the heaviest
    /// interval of the crate's studies spends under 200 in all.
    pub const WORK_ALLOWANCE: u64 = 10_000;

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
            work_budget: Self::DEFAULT_WORK_BUDGET,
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
    /// With another winch model. With RK4, [`Plant::new`](super::Plant::new) refuses a winch
    /// faster than the step (see [`SimConfig::check_winch_step`]).
    #[must_use]
    pub fn with_winch(mut self, winch: WinchParams<T>) -> Self {
        self.winch = winch;
        self
    }

    /// Whether the integrator resolves the winch lag: with [`Actuators::Winch`] and
    /// [`Integrator::Rk4`] of step `h`, the time constant must be `τ ≥ h`.
    /// [`Plant::new`](super::Plant::new) checks it (a combination of three settings, each set
    /// on its own).
    ///
    /// RK4 on the lag `Ṫ = (c − T)/τ` multiplies the error `T − c` by
    /// `R(−h/τ) = 1 − h/τ + (h/τ)²/2 − (h/τ)³/6 + (h/τ)⁴/24` per step: stable for
    /// `h/τ < 2.785`, but at `h/τ = 2` it already overshoots the decay (`R = 1/3` against
    /// `e⁻² = 0.135`) and near the stability edge the tension rings around the command. At
    /// `h ≤ τ` the step response is within 0.71 % of the command jump of the exact
    /// `1 − e^(−t/τ)` at every step (`R(−1) = 0.3750` against `e⁻¹ = 0.3679`), the error of
    /// an ordinary RK4 step. The crate's default step (1 ms) resolves every accepted winch
    /// ([`WinchParams::MIN_TAU`] = 1 ms).
    ///
    /// Dopri5 needs no bound: its step is chosen by the error estimate, so a fast winch only
    /// makes it take steps of a fraction of `τ` after each command jump (`τ ≥ 1 ms`: a few
    /// thousand steps per simulated second, 570 in 0.2 s at τ = 1 ms with the command
    /// jumping every 20 ms sample). The sample period is not bounded against `τ` either: a winch that
    /// settles within one sample is physical (a 10 ms lag under a 50 Hz controller), the
    /// command is held over the sample and the integrator resolves the lag inside it. With
    /// [`Actuators::Ideal`] the winch is not simulated and is not checked.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `tau`, with the accepted range `[h, MAX_TAU]`.
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::{Actuators, Integrator, SimConfig};
    /// use ttas::{swing::WinchParams, ParamError};
    /// let c = SimConfig::<f64>::paper(1.0)?.with_integrator(Integrator::Rk4 { step: 0.02 })?;
    /// assert!(c.check_winch_step().is_ok()); // τ = 0.1 s ≥ h = 0.02 s
    /// let fast = c.with_winch(WinchParams::new(0.01, 1000.0)?);
    /// assert!(matches!(fast.check_winch_step(),
    ///                  Err(ParamError::OutOfRange { field: "tau", value: 0.01, min: 0.02, .. })));
    /// assert!(fast.with_actuators(Actuators::Ideal).check_winch_step().is_ok());
    /// # Ok::<(), ParamError>(())
    /// ```
    pub fn check_winch_step(&self) -> Result<(), ParamError> {
        match (self.actuators, self.integrator) {
            (Actuators::Winch, Integrator::Rk4 { step }) => check::in_range(
                "tau",
                self.winch.tau(),
                to_f64(step),
                WinchParams::<T>::MAX_TAU,
            )
            .map(|_| ()),
            _ => Ok(()),
        }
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

    /// With another work budget: the evaluations (of the right-hand side, and of the event
    /// functions while locating crossings) the integrator may spend per simulated second, in
    /// `[10³, 10¹²]`. Each controller interval of span `Δt` may spend
    /// [`SimConfig::work_limit`]`(Δt)` = `WORK_ALLOWANCE + ⌈budget · Δt⌉`; past it the run
    /// fails with [`SimError::WorkBudget`](super::SimError::WorkBudget), so every `step`,
    /// `advance` and whole run is bounded in work (and so in time) whatever the state and the
    /// commands do. A fixed-step RK4 spends `4 / step` per second (4000 at the default 1 ms):
    /// a step below `4 / budget` needs a larger budget.
    ///
    /// # Errors
    /// [`ParamError`] naming `work_budget` outside `[10³, 10¹²]`.
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::SimConfig;
    /// let c = SimConfig::<f64>::paper(1.0)?;
    /// assert_eq!(c.work_budget(), SimConfig::<f64>::DEFAULT_WORK_BUDGET);
    /// let c = c.with_work_budget(50_000)?;
    /// assert_eq!(c.work_limit(0.02), SimConfig::<f64>::WORK_ALLOWANCE + 1000);
    /// assert!(c.with_work_budget(10).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_work_budget(mut self, per_second: u64) -> Result<Self, ParamError> {
        check::in_range("work_budget", per_second as f64, 1e3, 1e12)?;
        self.work_budget = per_second;
        Ok(self)
    }

    /// Work budget: evaluations per simulated second ([`SimConfig::with_work_budget`]).
    #[must_use]
    pub fn work_budget(&self) -> u64 {
        self.work_budget
    }

    /// The evaluations an integration over `span` \[s\] of simulated time may spend:
    /// `WORK_ALLOWANCE + ⌈work_budget · span⌉` (saturating; a non-finite or negative span
    /// gets the allowance only).
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::SimConfig;
    /// let c = SimConfig::<f64>::paper(1.0)?;
    /// assert_eq!(c.work_limit(0.0), SimConfig::<f64>::WORK_ALLOWANCE);
    /// assert!(c.work_limit(0.02) > c.work_limit(0.01));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn work_limit(&self, span: T) -> u64 {
        let x = to_f64(span) * self.work_budget as f64;
        // `as` saturates (NaN gives 0); the ceiling of a non-negative value below 2⁶³.
        let x = if x > 0.0 { x.min(9.0e18) } else { 0.0 };
        let whole = x as u64;
        let budget = if (whole as f64) < x { whole + 1 } else { whole };
        Self::WORK_ALLOWANCE.saturating_add(budget)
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
    /// from (see [`Sensing`]), any duration up to
    /// [`MAX_LOOP_LATENCY_SAMPLES`](super::MAX_LOOP_LATENCY_SAMPLES) samples; between samples
    /// the held command switches inside the interval ([`super::BusTiming`]). Set the sample
    /// period first.
    ///
    /// # Errors
    /// [`ParamError`] naming `loop_latency` (negative, not finite, or too long).
    ///
    /// # Example
    /// ```
    /// let c = ttas::simulation::SimConfig::<f64>::paper(10.0).unwrap();
    /// assert_eq!(c.with_loop_latency(0.06).unwrap().loop_latency(), 0.06);
    /// assert!(c.with_loop_latency(0.05).is_ok()); // 2.5 samples of 20 ms
    /// assert!(c.with_loop_latency(-0.02).is_err());
    /// assert!(c.with_loop_latency(0.4).is_err()); // over 16 samples
    /// ```
    pub fn with_loop_latency(mut self, latency: T) -> Result<Self, ParamError> {
        latency_samples(latency, self.sample_period)?;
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
    /// memoryless laws only, see [`TensionLaw::memoryless_command`](crate::control::TensionLaw::memoryless_command)).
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
    /// memoryless laws ([`TensionLaw::memoryless_command`](crate::control::TensionLaw::memoryless_command) is `Some`); others are refused with
    /// [`SimError::NotMemoryless`](super::SimError::NotMemoryless). The observer is still called on the controller grid.
    Continuous,
}
