//! The closed loop's plant advanced one controller interval at a time, for programs that run
//! the law themselves (a C caller, a co-simulation master).
//!
//! ```text
//! k = 0, 1, …:   m_k = plant.measurement()          (perfect sensors at t_k)
//!                c_k = (the caller's law)(m_k)
//!                plant.command(c_k)                 (held on [t_k, t_k+1); the winches start at c_0)
//!                plant.advance()                    (integrate [θ, ψ, θ̇, ψ̇, T1, T2, T3] to t_k+1)
//! ```
//!
//! Between two samples [`Plant`] does exactly what [`simulate`](super::simulate) does: the same
//! [`SwingWithWinches`] system, the same `integrate` call with the same options and events
//! ([`SwingEvent`](super::SwingEvent)), the stepper reset at every sample, the stop events that
//! already hold checked before integrating, and the same [`Sample`]s. Driving a `Plant` with a
//! law sample by sample gives `simulate`'s samples bit for bit (tested below). The sample times
//! are `t_k = k·T_s` with the configuration's sample period `T_s`.
//!
//! Nothing here allocates after construction.

use super::events::{EventCounter, SwingEvent, SwingEvents};
use super::report::{SimError, SimReport, StopReason, Tally};
use super::{
    emit, evaluate_at, holding_stop, Actuators, Evaluated, Integrator, LawEvaluation, Sample,
    SimConfig,
};

use crate::control::Measurement;
use crate::ode::{integrate, Dopri5, ExplicitRk, Options, Reason, Stats, Stepper, Tolerances};
use crate::scalar::{lit, Scalar};
use crate::ship::ShipMotionSource;
use crate::swing::{SwingModel, SwingState, SwingWithWinches, WinchState, TENSION};
use crate::tagline::applied_tensions;
use crate::validate::check;

/// The integrator a [`Plant`] owns (the run-time choice of [`Integrator`]).
#[derive(Debug, Clone)]
enum PlantStepper<T: Scalar> {
    Rk4(ExplicitRk<T, 7, 4>),
    Dopri5(Dopri5<T, 7>),
}

impl<T: Scalar> PlantStepper<T> {
    fn new(integrator: Integrator<T>) -> Result<Self, SimError> {
        Ok(match integrator {
            Integrator::Rk4 { step } => PlantStepper::Rk4(ExplicitRk::<T, 7, 4>::rk4(step)?),
            Integrator::Dopri5 { rtol, atol } => {
                PlantStepper::Dopri5(Dopri5::<T, 7>::new(Tolerances::new(rtol, atol)?))
            }
        })
    }
    fn reset(&mut self) {
        match self {
            PlantStepper::Rk4(s) => s.reset(),
            PlantStepper::Dopri5(s) => s.reset(),
        }
    }
    fn stats(&self) -> Stats {
        match self {
            PlantStepper::Rk4(s) => s.stats(),
            PlantStepper::Dopri5(s) => s.stats(),
        }
    }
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

/// The swing model with its winches and events, advanced one controller interval at a time
/// with the commanded tensions held (the sample-and-hold plant of [`simulate`](super::simulate)).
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
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Plant<T: Scalar, S> {
    sys: SwingWithWinches<T, S>,
    stepper: PlantStepper<T>,
    config: SimConfig<T>,
    initial: SwingState<T>,
    y: WinchState<T>,
    t: T,
    k: u64,
    started: bool,
    stop: Option<StopReason<T>>,
    current: Evaluated<T>,
    sample: Sample<T>,
    counter: EventCounter<T>,
    tally: Tally<T>,
}

impl<T: Scalar, S> core::fmt::Debug for Plant<T, S> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Plant")
            .field("t", &self.t)
            .field("steps", &self.k)
            .field("stop", &self.stop)
            .field("sample", &self.sample)
            .finish_non_exhaustive()
    }
}

impl<T: Scalar, S: ShipMotionSource<T>> Plant<T, S> {
    /// The plant of `model` at rest in the swing state `initial` at `t = 0`, with the winches,
    /// sample period, integrator and event thresholds of `config` (its duration is not used: the
    /// plant runs as long as it is stepped). The winch tensions are zero until the first
    /// [`Plant::command`].
    ///
    /// # Errors
    /// [`SimError`] for a non-finite initial state or a model that cannot be evaluated there;
    /// [`SimError::PlantSetting`] for a `config` with ideal actuators, a continuous law, a
    /// sensor suite or a loop latency (the stepped plant is the default loop's plant: the
    /// caller evaluates the law, with the inputs and the delay it chooses).
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(2)?);
    /// let bad = SwingState::new(f64::NAN, 0.0, 0.0, 0.0);
    /// assert!(Plant::new(model.clone(), bad, &SimConfig::paper(1.0)?).is_err());
    /// let ideal = SimConfig::paper(1.0)?.with_actuators(ttas::simulation::Actuators::Ideal);
    /// assert!(Plant::new(model.clone(), SwingState::zeros(), &ideal).is_err());
    /// let plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(plant.sample().tensions, [0.0; 3]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        model: SwingModel<T, S>,
        initial: SwingState<T>,
        config: &SimConfig<T>,
    ) -> Result<Self, SimError> {
        for x in initial.iter() {
            check::finite("initial_state", *x)?;
        }
        let refuse = |setting| Err(SimError::PlantSetting { setting });
        if config.actuators() != Actuators::Winch {
            return refuse("actuators");
        }
        if config.law_evaluation() != LawEvaluation::Sampled {
            return refuse("law_evaluation");
        }
        if config.sensing().suite().is_some() {
            return refuse("sensing");
        }
        if config.loop_latency() != T::zero() {
            return refuse("loop_latency");
        }
        let sys = SwingWithWinches {
            model,
            winch: config.winch,
            command: [T::zero(); 3],
        };
        let mut y = WinchState::zeros();
        y.fixed_rows_mut::<4>(0).copy_from(&initial);
        let current = evaluate_at(&sys, T::zero(), &y)?;
        let mut plant = Self {
            stepper: PlantStepper::new(config.integrator)?,
            config: *config,
            initial,
            y,
            t: T::zero(),
            k: 0,
            started: false,
            stop: None,
            current,
            sample: blank_sample(),
            counter: EventCounter::new(),
            tally: Tally::new(),
            sys,
        };
        plant.sample = plant.sample_now(false);
        Ok(plant)
    }

    /// Back to the initial state of [`Plant::new`] (or `initial`, when given) at `t = 0`, the
    /// winches unset, the tallies cleared. Nothing is allocated.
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
    pub fn reset(&mut self, initial: Option<SwingState<T>>) -> Result<(), SimError> {
        let initial = initial.unwrap_or(self.initial);
        for x in initial.iter() {
            check::finite("initial_state", *x)?;
        }
        let mut y = WinchState::zeros();
        y.fixed_rows_mut::<4>(0).copy_from(&initial);
        let current = evaluate_at(&self.sys, T::zero(), &y)?;
        // A new stepper, as `simulate` starts with (`Stepper::reset` keeps the step size).
        let stepper = PlantStepper::new(self.config.integrator)?;
        self.sys.command = [T::zero(); 3];
        self.initial = initial;
        self.y = y;
        self.t = T::zero();
        self.k = 0;
        self.started = false;
        self.stop = None;
        self.current = current;
        self.counter = EventCounter::new();
        self.tally = Tally::new();
        self.stepper = stepper;
        self.sample = self.sample_now(false);
        Ok(())
    }

    /// What perfect sensors measure now (the law's input at this sample; before the first
    /// command the winch tensions are zero, as in [`simulate`](super::simulate)).
    ///
    /// # Example
    /// See [`Plant`].
    #[must_use]
    pub fn measurement(&self) -> Measurement<T> {
        Measurement::from_output(
            self.t,
            &self.current.swing,
            self.sys.model.ship().ship_motion(self.t),
            &self.current.out,
            self.current.tensions,
        )
    }

    /// Holds `command` \[N\] from now on (non-finite or negative entries become 0, as in
    /// [`simulate`](super::simulate)); the first command also sets the winch tensions. Returns
    /// the sample at the current time with this command: the sample `simulate` reports here.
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
        self.sys.command = applied_tensions(command);
        if !self.started && self.stop.is_none() {
            self.started = true;
            for i in 0..3 {
                self.y[TENSION + i] = self.sys.command[i];
            }
            match evaluate_at(&self.sys, self.t, &self.y) {
                Ok(c) => self.current = c,
                // The same state with other tensions cannot fail where it succeeded before
                // (the tensions enter linearly); should it, the next `advance` reports it.
                Err(_) => self.started = false,
            }
        }
        self.sample = self.sample_now(true);
        self.sample
    }

    /// Integrates one sample period with the held command, to `t_{k+1} = (k+1)·T_s` exactly
    /// (or to an ending event inside the interval). A stopped plant stays stopped: it returns
    /// the same stop again without integrating.
    ///
    /// # Errors
    /// [`SimError`] when the integrator fails or the model cannot be evaluated at the new
    /// sample; the plant should then be reset.
    ///
    /// # Example
    /// See [`Plant::step`].
    pub fn advance(&mut self) -> Result<Advance<T>, SimError> {
        if let Some(stop) = self.stop {
            return Ok(Advance::Held(stop));
        }
        if !self.started {
            // No command yet: the winches start at zero tension (a command of zero).
            self.command([T::zero(); 3]);
        }
        let events = SwingEvents {
            sys: &self.sys,
            slack: self.config.slack_threshold,
            min_cos_psi: self.config.min_cos_psi,
            speed: self.config.speed_limit,
            cache: core::cell::Cell::new(None),
        };
        if let Some(stop) = holding_stop(&events, self.t, &self.y) {
            self.stop = Some(stop);
            return Ok(Advance::Held(stop));
        }
        let t_next = self.config.sample_period * lit::<T>((self.k + 1) as f64);
        let options = Options::new();
        let outcome = match &mut self.stepper {
            PlantStepper::Rk4(s) => integrate(
                s,
                &self.sys,
                self.t,
                &mut self.y,
                t_next,
                &options,
                &mut self.counter,
                &events,
            ),
            PlantStepper::Dopri5(s) => integrate(
                s,
                &self.sys,
                self.t,
                &mut self.y,
                t_next,
                &options,
                &mut self.counter,
                &events,
            ),
        }?;
        if let Reason::Event { index, t: te, .. } = outcome.reason {
            self.t = te;
            self.current = evaluate_at(&self.sys, te, &self.y)?;
            let stop = match SwingEvent::from_index(index) {
                Some(SwingEvent::Singular) => StopReason::Singular { t: te },
                _ => StopReason::SlackRope { t: te },
            };
            self.stop = Some(stop);
            // The state at the event is the run's last sample (tallied, as `simulate` does).
            self.sample = self.sample_now(true);
            return Ok(Advance::Event(stop));
        }
        self.k += 1;
        self.t = t_next;
        self.stepper.reset();
        self.current = evaluate_at(&self.sys, self.t, &self.y)?;
        self.sample = self.sample_now(false);
        Ok(Advance::Reached)
    }

    /// [`Plant::command`] then [`Plant::advance`]: one controller interval with `command` \[N\]
    /// held.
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

    /// The state now, with the command held now (before the first command: zero tensions and
    /// commands).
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
    /// assert_eq!((s.t, s.commands), (0.02, [25.0; 3]));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn sample(&self) -> &Sample<T> {
        &self.sample
    }

    /// Time now \[s\].
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(plant.time(), 0.0);
    /// plant.step([25.0; 3])?;
    /// assert_eq!(plant.time(), 0.02);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn time(&self) -> T {
        self.t
    }

    /// Completed sample intervals since the start.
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
    /// plant.step([25.0; 3])?;
    /// assert_eq!(plant.steps(), 2);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.k
    }

    /// Why the plant stopped, `None` while it runs.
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
    /// assert_eq!(plant.stopped(), None);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn stopped(&self) -> Option<StopReason<T>> {
        self.stop
    }

    /// The configuration.
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(plant.config().sample_period(), 0.02);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn config(&self) -> &SimConfig<T> {
        &self.config
    }

    /// The model.
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(1.0)?)?;
    /// assert_eq!(plant.model().payload().mass(), 25.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn model(&self) -> &SwingModel<T, S> {
        &self.sys.model
    }

    /// The run so far as [`simulate`](super::simulate) would report it (the stop reason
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
        self.tally.finish(
            self.stop.unwrap_or(StopReason::Finished),
            self.t,
            (self.counter.speed, self.counter.first),
            self.stepper.stats(),
        )
    }

    /// The sample at the current state; `tally`: count it in the report (the samples
    /// `simulate` hands its observer).
    fn sample_now(&mut self, tally: bool) -> Sample<T> {
        let mut out = blank_sample();
        let mut scratch = Tally::new();
        let tally = if tally { &mut self.tally } else { &mut scratch };
        emit(
            &self.sys,
            self.t,
            &self.current,
            &self.config,
            tally,
            &mut |s: &Sample<T>| out = *s,
        );
        out
    }
}

fn blank_sample<T: Scalar>() -> Sample<T> {
    let z = nalgebra::Vector3::zeros();
    Sample {
        t: T::zero(),
        swing: SwingState::zeros(),
        payload: z,
        payload_velocity: z,
        jib_head: z,
        hoist_tension: T::zero(),
        hoist_length: T::zero(),
        lengths: [T::zero(); 3],
        rates: [T::zero(); 3],
        tensions: [T::zero(); 3],
        commands: [T::zero(); 3],
        margin: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{AirDamping, AllocationSettings, LineDamper, TensionLaw};
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::simulation::simulate;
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

    /// The settings the stepped plant does not run are refused, each by name.
    #[test]
    fn other_loop_settings_are_refused() {
        use crate::estimation::EstimatorSettings;
        use crate::sensors::SensorSuite;
        use crate::simulation::Sensing;
        let base = SimConfig::paper(1.0).unwrap();
        let cases = [
            (base.with_actuators(Actuators::Ideal), "actuators"),
            (
                base.with_law_evaluation(LawEvaluation::Continuous),
                "law_evaluation",
            ),
            (
                base.with_sensing(
                    Sensing::perfect()
                        .with_suite(SensorSuite::typical(1), EstimatorSettings::paper()),
                ),
                "sensing",
            ),
            (base.with_loop_latency(0.04).unwrap(), "loop_latency"),
        ];
        for (config, name) in cases {
            let e = Plant::new(model(1), SwingState::zeros(), &config).unwrap_err();
            assert_eq!(e, SimError::PlantSetting { setting: name });
        }
        assert!(Plant::new(model(1), SwingState::zeros(), &base).is_ok());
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
}
