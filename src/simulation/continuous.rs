//! The closed loop's other modes: ideal actuators and a law evaluated continuously.
//!
//! [`simulate`](super::simulate) runs the realistic loop (law sampled and held, winch lag with a
//! rate limit, `[θ, ψ, θ̇, ψ̇, T1, T2, T3]`) unless the [`SimConfig`] asks otherwise:
//!
//! ```text
//! actuators  law         ODE state                 tensions applied T(t, y)
//! Winch      Sampled     [θ, ψ, θ̇, ψ̇, T1..T3]       winch states, Ṫ = sat((T_cmd,k − T)/τ)   (mod.rs)
//! Ideal      Sampled     [θ, ψ, θ̇, ψ̇]              T_cmd,k held on [t_k, t_k+1)
//! Ideal      Continuous  [θ, ψ, θ̇, ψ̇]              T = law(m(t, y)) inside the right-hand side
//! Winch      Continuous  [θ, ψ, θ̇, ψ̇, T1..T3]       winch states, Ṫ = sat((law(m(t, y)) − T)/τ)
//! ```
//!
//! A continuous law is evaluated at every stage of every step (trial steps included) through
//! [`TensionLaw::memoryless_command`]; a law with memory refuses it with
//! [`SimError::NotMemoryless`]. The measurement it receives is the perfect-sensor one at
//! `(t, y)`: the true swing state and ship motion, the hoist state, the tagline lengths,
//! directions and rates from the lean right-hand-side path
//! ([`SwingModel::accelerations_with`]; `L̈_i` zero, it depends on the tensions being decided)
//! and, as measured tensions, the winch states (with winches) or, with ideal actuators (where
//! the tension *is* the law's output, an algebraic loop), the tensions applied at the last
//! controller sample.
//!
//! The observer is still called on the controller grid `t_k = k·T_s`, every integration
//! interval lands on it exactly, and the events (slack rope, singular coordinates, winch speed
//! limit) are the same [`SwingEvent`](super::SwingEvent)s, located on the dense output the
//! same way, with `F_R` and `L̇_i` computed from the tensions this mode applies. The ship motion
//! is evaluated once per distinct time ([`Memo`]): RK4's two midpoint stages and the events at a
//! step's end share one evaluation, bit for bit.

use nalgebra::SVector;

use super::events::EventCounter;
use super::report::Tally;
use super::{emit, Evaluated, SimConfig, SimError, SimReport, StopReason, SwingEvent};
use super::{Actuators, Integrator, LawEvaluation, Sample};
use crate::control::{Measurement, TensionLaw};
use crate::ode::{integrate, Action, Direction, Dopri5, EventSet, ExplicitRk, OdeSystem};
use crate::ode::{Options, Reason, Stepper, Tolerances};
use crate::scalar::{lit, to_f64, Scalar};
use crate::ship::{Memo, ShipMotionSource};
use crate::swing::{SwingError, SwingModel, SwingState, SwingWithWinches, WinchParams, TENSION};
use crate::tagline::applied_tensions;

/// The swing model with a memoryless tension law evaluated inside the right-hand side and ideal
/// actuators (the tensions are the law's output at every instant): state `[θ, ψ, θ̇, ψ̇]`.
///
/// This is the right-hand side of the closed loop in [`Actuators::Ideal`] ×
/// [`LawEvaluation::Continuous`], usable on its own with any integrator of [`crate::ode`]. One
/// call is one [`SwingModel::accelerations_with`]: the ship's motion, the crane's jib head and
/// exits (on the [`crate::crane::MountedCrane`] fast path when the crane frame is fixed in the
/// ship), the tagline lengths and rates, the law, and the swing equations, each once.
///
/// # Example
/// ```
/// use ttas::control::LineDamper;
/// use ttas::ode::OdeSystem;
/// use ttas::simulation::ContinuousLaw;
/// use ttas::statics::TensionBounds;
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let law = LineDamper::new(30.0, 200.0, TensionBounds::uniform(5.0, 150.0, 0.0)?)?;
/// let sys = ContinuousLaw::new(&model, &law)?;
/// let mut dy = SwingState::zeros();
/// sys.rhs(0.0_f64, &SwingState::zeros(), &mut dy)?;
/// assert!(dy[2].abs() > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct ContinuousLaw<'a, T: Scalar, S, L: ?Sized> {
    model: &'a SwingModel<T, S>,
    law: &'a L,
    measured: [T; 3],
}

impl<'a, T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized> ContinuousLaw<'a, T, S, L> {
    /// `model` under `law`, evaluated continuously; the law's measured tensions are zero (see
    /// [`ContinuousLaw::with_measured_tensions`]).
    ///
    /// # Errors
    /// [`SimError::NotMemoryless`] for a law with memory (its
    /// [`TensionLaw::memoryless_command`] is `None`).
    ///
    /// # Example
    /// See [`ContinuousLaw`].
    pub fn new(model: &'a SwingModel<T, S>, law: &'a L) -> Result<Self, SimError> {
        check_memoryless(law, model)?;
        Ok(Self {
            model,
            law,
            measured: [T::zero(); 3],
        })
    }

    /// The same system reporting `tensions` \[N\] to the law as the measured tensions (with
    /// ideal actuators the applied tension is the law's output itself; a law that reads its
    /// measured tensions sees these).
    ///
    /// # Example
    /// ```
    /// # use ttas::{control::ConstantPretension, simulation::ContinuousLaw, swing::*};
    /// # use ttas::{crane::Crane, payload::Payload, ship::ShipMotion};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, ShipMotion::<f64>::at_rest());
    /// let law = ConstantPretension::new(20.0)?;
    /// let sys = ContinuousLaw::new(&model, &law)?.with_measured_tensions([20.0; 3]);
    /// assert_eq!(sys.tensions(0.0, &SwingState::zeros())?, [20.0; 3]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_measured_tensions(mut self, tensions: [T; 3]) -> Self {
        self.measured = applied_tensions(tensions);
        self
    }

    /// The tensions the law applies at `(t, q)` \[N\] (negative or non-finite outputs as zero).
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    ///
    /// # Example
    /// See [`ContinuousLaw::with_measured_tensions`].
    pub fn tensions(&self, t: T, q: &SwingState<T>) -> Result<[T; 3], SwingError> {
        Ok(self.evaluate::<false>(t, q)?.1)
    }

    #[inline(always)]
    fn evaluate<const HOIST: bool>(
        &self,
        t: T,
        q: &SwingState<T>,
    ) -> Result<([T; 3], [T; 3]), SwingError> {
        let (law, measured) = (self.law, self.measured);
        self.model
            .lean_with::<HOIST, _>(t, q, |ship, hoist, lines| {
                law.memoryless_command(&Measurement {
                    t,
                    swing: *q,
                    ship: *ship,
                    hoist: *hoist,
                    lines: *lines,
                    tensions: measured,
                })
                .unwrap_or([T::zero(); 3])
            })
    }
}

impl<T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized> OdeSystem<T, 4>
    for ContinuousLaw<'_, T, S, L>
{
    type Error = SwingError;
    #[inline]
    fn rhs(&self, t: T, y: &SwingState<T>, dydt: &mut SwingState<T>) -> Result<(), SwingError> {
        let ([theta_acc, psi_acc, _], _) = self.evaluate::<false>(t, y)?;
        *dydt = SwingState::new(y[2], y[3], theta_acc, psi_acc);
        Ok(())
    }
}

/// [`SimError::NotMemoryless`] unless `law` can be evaluated continuously.
fn check_memoryless<T, S, L>(law: &L, model: &SwingModel<T, S>) -> Result<(), SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
{
    let probe = Measurement::at_rest(model.hoist().at(T::zero())[0]);
    match law.memoryless_command(&probe) {
        Some(_) => Ok(()),
        None => Err(SimError::NotMemoryless { law: law.name() }),
    }
}

/// What one evaluation of the loop's system gives: `[θ̈, ψ̈, F_R]`, the tensions applied, the
/// commands (the winches' inputs) and the tagline rates.
#[derive(Clone, Copy)]
struct Eval<T: Scalar> {
    acc: [T; 3],
    applied: [T; 3],
    command: [T; 3],
    rates: [T; 3],
}

/// The loop's ODE system for the modes of this file: `N = 4` (ideal actuators) or `N = 7`
/// (winches, law continuous).
struct LoopSystem<'a, T: Scalar, S, L: ?Sized> {
    model: SwingModel<T, Memo<&'a S, T>>,
    /// `Some`: the law evaluated continuously; `None`: `held` applied (ideal, sampled).
    law: Option<&'a L>,
    /// The command held since the last sample (sampled), or the measured tensions reported to a
    /// continuous law with ideal actuators (the tensions applied at the last sample).
    held: [T; 3],
    winch: WinchParams<T>,
}

impl<T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized> LoopSystem<'_, T, S, L> {
    /// The evaluation at `(t, y)`; `HOIST = false` leaves `F_R` zero (the right-hand side).
    #[inline(always)]
    fn eval<const HOIST: bool, const N: usize>(
        &self,
        t: T,
        y: &SVector<T, N>,
    ) -> Result<Eval<T>, SwingError> {
        let q = SwingState::new(y[0], y[1], y[2], y[3]);
        let actual = if N == 7 {
            Some([y[TENSION], y[TENSION + 1], y[TENSION + 2]])
        } else {
            None
        };
        let mut command = self.held;
        let mut rates = [T::zero(); 3];
        let (acc, applied) = self
            .model
            .lean_with::<HOIST, _>(t, &q, |ship, hoist, lines| {
                rates = lines.map(|l| l.rate);
                if let Some(law) = self.law {
                    let m = Measurement {
                        t,
                        swing: q,
                        ship: *ship,
                        hoist: *hoist,
                        lines: *lines,
                        tensions: actual.unwrap_or(self.held),
                    };
                    command =
                        applied_tensions(law.memoryless_command(&m).unwrap_or([T::zero(); 3]));
                }
                actual.unwrap_or(command)
            })?;
        Ok(Eval {
            acc,
            applied,
            command,
            rates,
        })
    }
}

impl<T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized, const N: usize> OdeSystem<T, N>
    for LoopSystem<'_, T, S, L>
{
    type Error = SwingError;
    #[inline]
    fn rhs(&self, t: T, y: &SVector<T, N>, dydt: &mut SVector<T, N>) -> Result<(), SwingError> {
        let (theta_acc, psi_acc, command) = if N == 4 && self.law.is_none() {
            // Held tensions: the plain lean path (no line rates needed).
            let q = SwingState::new(y[0], y[1], y[2], y[3]);
            let [a, b, _] = self.model.accelerations_lean(t, &q, &self.held)?;
            (a, b, self.held)
        } else {
            let e = self.eval::<false, N>(t, y)?;
            (e.acc[0], e.acc[1], e.command)
        };
        dydt[0] = y[2];
        dydt[1] = y[3];
        dydt[2] = theta_acc;
        dydt[3] = psi_acc;
        if N == 7 {
            for i in 0..3 {
                dydt[TENSION + i] = self.winch.tension_rate(command[i], y[TENSION + i]);
            }
        }
        Ok(())
    }
}

/// The events of [`SwingEvent`] on the loop's system, with the last `(t, y)`'s `F_R` and rates
/// cached for the driver's repeated questions at the same point.
struct LoopEvents<'a, 'b, T: Scalar, S, L: ?Sized, const N: usize> {
    sys: &'b LoopSystem<'a, T, S, L>,
    slack: T,
    min_cos_psi: T,
    speed: T,
    cache: core::cell::Cell<LoopCache<T, N>>,
}

/// The last `(t, y, F_R, L̇)` the events evaluated.
type LoopCache<T, const N: usize> = Option<(T, SVector<T, N>, T, [T; 3])>;

impl<T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized, const N: usize>
    LoopEvents<'_, '_, T, S, L, N>
{
    // The cache key is the exact `(t, y)` the driver passes again: bitwise equality is meant.
    #[allow(clippy::float_cmp)]
    fn forces(&self, t: T, y: &SVector<T, N>) -> Option<(T, [T; 3])> {
        if let Some((tc, yc, f, r)) = self.cache.get()
            && tc == t
            && yc == *y
        {
            return Some((f, r));
        }
        let e = self.sys.eval::<true, N>(t, y).ok()?;
        self.cache.set(Some((t, *y, e.acc[2], e.rates)));
        Some((e.acc[2], e.rates))
    }

    fn value_of(&self, event: SwingEvent, t: T, y: &SVector<T, N>) -> T {
        if event == SwingEvent::Singular {
            return y[1].cos().abs() - self.min_cos_psi;
        }
        match self.forces(t, y) {
            Some((hoist_tension, rates)) => match event {
                SwingEvent::SpeedLimit { line } => self.speed - rates[line.min(2)].abs(),
                _ => hoist_tension - self.slack,
            },
            None => T::zero() / T::zero(),
        }
    }

    /// The ending event that already holds at `(t, y)`, if any (as the sampled loop's).
    fn holding_stop(&self, t: T, y: &SVector<T, N>) -> Option<StopReason<T>> {
        let holds = |e| {
            let g = self.value_of(e, t, y);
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
}

impl<T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized, const N: usize>
    EventSet<T, N, { SwingEvent::COUNT }> for LoopEvents<'_, '_, T, S, L, N>
{
    fn value(&self, index: usize, t: T, y: &SVector<T, N>) -> T {
        match SwingEvent::from_index(index) {
            Some(e) => self.value_of(e, t, y),
            None => T::zero() / T::zero(),
        }
    }
    fn direction(&self, _index: usize) -> Direction {
        Direction::Falling
    }
    fn action(&self, index: usize) -> Action {
        match SwingEvent::from_index(index) {
            Some(e) if !e.stops() => Action::Continue,
            _ => Action::Stop,
        }
    }
}

/// [`super::simulate`] for every mode but winches × sampled.
pub(super) fn simulate_mode<T, S, L, O>(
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
    match (config.actuators, config.integrator) {
        (Actuators::Ideal, Integrator::Rk4 { step }) => {
            let mut st = ExplicitRk::<T, 4, 4>::rk4(step)?;
            run_mode::<T, S, L, O, _, 4>(&mut st, model, law, initial, config, observer)
        }
        (Actuators::Ideal, Integrator::Dopri5 { rtol, atol }) => {
            let mut st = Dopri5::<T, 4>::new(Tolerances::new(rtol, atol)?);
            run_mode::<T, S, L, O, _, 4>(&mut st, model, law, initial, config, observer)
        }
        (Actuators::Winch, Integrator::Rk4 { step }) => {
            let mut st = ExplicitRk::<T, 7, 4>::rk4(step)?;
            run_mode::<T, S, L, O, _, 7>(&mut st, model, law, initial, config, observer)
        }
        (Actuators::Winch, Integrator::Dopri5 { rtol, atol }) => {
            let mut st = Dopri5::<T, 7>::new(Tolerances::new(rtol, atol)?);
            run_mode::<T, S, L, O, _, 7>(&mut st, model, law, initial, config, observer)
        }
    }
}

fn run_mode<T, S, L, O, St, const N: usize>(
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
    St: Stepper<T, N>,
{
    let continuous = config.law_evaluation == LawEvaluation::Continuous;
    if continuous {
        check_memoryless(&*law, model)?;
    }
    law.reset();
    let ts = config.sample_period;
    let n_samples = {
        let n = to_f64(config.duration / ts);
        (n + 0.5).clamp(1.0, 1e9) as u64
    };
    // The first command, from the state with no tension (as the sampled loop's): the held
    // command (sampled), the winches' start (winches start at the first command), or the
    // measured tensions reported to an ideal continuous law.
    let first = model.evaluate(T::zero(), &initial, &[T::zero(); 3])?;
    let first = applied_tensions(law.command(&Measurement::from_output(
        T::zero(),
        &initial,
        model.ship().ship_motion(T::zero()),
        &first,
        [T::zero(); 3],
    )));
    let mut y = SVector::<T, N>::zeros();
    y.fixed_rows_mut::<4>(0).copy_from(&initial);
    if N == 7 {
        for i in 0..3 {
            y[TENSION + i] = first[i];
        }
    }
    // A continuous law is only read from here on; a sampled one is called at every sample.
    let (shared, mut exclusive): (Option<&L>, Option<&mut L>) = if continuous {
        (Some(&*law), None)
    } else {
        (None, Some(&mut *law))
    };
    let mut sys = LoopSystem {
        model: model.with_ship(Memo::new(model.ship())),
        law: shared,
        held: first,
        winch: config.winch,
    };
    let mut tally = Tally::new();
    let mut counter = EventCounter::new();
    let options = Options::new();
    let mut t = T::zero();
    let mut k = 0;
    // The sample at (t, y): observer, tally, and the tensions it reports.
    let mut deliver = |sys: &LoopSystem<'_, T, S, L>,
                       t: T,
                       y: &SVector<T, N>,
                       tally: &mut Tally<T>|
     -> Result<[T; 3], SimError> {
        let e = sys.eval::<true, N>(t, y)?;
        let swing = SwingState::new(y[0], y[1], y[2], y[3]);
        let out = model.evaluate(t, &swing, &e.applied)?;
        let view = SwingWithWinches {
            model: model.borrowed(),
            winch: config.winch,
            command: e.command,
        };
        let evaluated = Evaluated {
            swing,
            tensions: e.applied,
            out,
        };
        emit(&view, t, &evaluated, config, tally, observer);
        Ok(e.applied)
    };
    let stop = loop {
        let applied = deliver(&sys, t, &y, &mut tally)?;
        let events = LoopEvents {
            sys: &sys,
            slack: config.slack_threshold,
            min_cos_psi: config.min_cos_psi,
            speed: config.speed_limit,
            cache: core::cell::Cell::new(None),
        };
        if let Some(stop) = events.holding_stop(t, &y) {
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
            deliver(&sys, t, &y, &mut tally)?;
            break match SwingEvent::from_index(index) {
                Some(SwingEvent::Singular) => StopReason::Singular { t },
                _ => StopReason::SlackRope { t },
            };
        }
        t = t_next;
        if continuous {
            if N == 4 {
                // The measured tensions an ideal continuous law sees: those applied at the sample.
                sys.held = applied;
                stepper.reset();
            }
        } else {
            let swing = SwingState::new(y[0], y[1], y[2], y[3]);
            let tensions = if N == 7 {
                [y[TENSION], y[TENSION + 1], y[TENSION + 2]]
            } else {
                sys.held
            };
            let out = model.evaluate(t, &swing, &tensions)?;
            let m =
                Measurement::from_output(t, &swing, model.ship().ship_motion(t), &out, tensions);
            if let Some(law) = exclusive.as_mut() {
                sys.held = applied_tensions(law.command(&m));
            }
            stepper.reset();
        }
    };
    Ok(tally.finish(stop, t, (counter.speed, counter.first), stepper.stats()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ConstantPretension;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::{HoistProfile, SwingSystem, WinchState};

    fn model() -> SwingModel<f64, SineExcitation<f64>> {
        SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        )
    }

    #[test]
    fn loop_systems_are_the_models_right_hand_sides() {
        let m = model();
        let law = ConstantPretension::new(20.0).unwrap();
        let q = SwingState::new(0.05, -0.03, 0.1, 0.2);
        let plain = SwingSystem {
            model: m.clone(),
            tensions: [20.0; 3],
        };
        let mut want = SwingState::zeros();
        plain.rhs(1.3, &q, &mut want).unwrap();
        // Held (ideal, sampled), continuous (ideal), and the public `ContinuousLaw`: the same
        // derivative to rounding (the continuous path forms the pulls as e_i·T_i, the held one
        // as (Q_i − P)·T_i/L_i).
        for law_in_rhs in [None, Some(&law)] {
            let sys = LoopSystem {
                model: m.with_ship(Memo::new(m.ship())),
                law: law_in_rhs,
                held: [20.0; 3],
                winch: WinchParams::new(0.1, 1000.0).unwrap(),
            };
            let mut d = SwingState::zeros();
            OdeSystem::<f64, 4>::rhs(&sys, 1.3, &q, &mut d).unwrap();
            assert!((d - want).amax() < 1e-12, "{d:?} vs {want:?}");
            // With winches: the tensions are the state, their rates the lag toward the command.
            let mut y = WinchState::zeros();
            y.fixed_rows_mut::<4>(0).copy_from(&q);
            y[TENSION] = 10.0;
            y[TENSION + 1] = 20.0;
            y[TENSION + 2] = 30.0;
            let mut dy = WinchState::zeros();
            OdeSystem::<f64, 7>::rhs(&sys, 1.3, &y, &mut dy).unwrap();
            // (20 − T)/τ with τ = 0.1 s, inside the 1000 N/s limit; exact in binary.
            for (i, want) in [100.0, 0.0, -100.0].into_iter().enumerate() {
                assert!((dy[TENSION + i] - want).abs() < 1e-12, "{dy:?}");
            }
        }
        let sys = ContinuousLaw::new(&m, &law).unwrap();
        let mut d = SwingState::zeros();
        sys.rhs(1.3, &q, &mut d).unwrap();
        assert!((d - want).amax() < 1e-12);
    }

    #[test]
    fn events_see_the_tensions_applied() {
        // F_R from the events equals the model's at the tensions the mode applies.
        let m = model();
        let law = ConstantPretension::new(40.0).unwrap();
        let sys = LoopSystem {
            model: m.with_ship(Memo::new(m.ship())),
            law: Some(&law),
            held: [0.0; 3],
            winch: WinchParams::new(0.1, 1000.0).unwrap(),
        };
        let events = LoopEvents::<'_, '_, f64, _, _, 4> {
            sys: &sys,
            slack: 0.0,
            min_cos_psi: 0.1,
            speed: 2.0,
            cache: core::cell::Cell::new(None),
        };
        let q = SwingState::new(0.1, 0.05, 0.0, 0.0);
        let f_r = events.value(SwingEvent::SlackRope.index(), 0.4, &q);
        let full = m.evaluate(0.4, &q, &[40.0; 3]).unwrap();
        assert!((f_r - full.hoist_tension).abs() < 1e-9);
        let v = events.value(SwingEvent::SpeedLimit { line: 1 }.index(), 0.4, &q);
        assert!((v - (2.0 - full.lines[1].rate.abs())).abs() < 1e-12);
    }
}
