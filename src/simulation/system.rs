//! The closed loop's one ODE system and its one event set, for every payload model and every
//! mode.
//!
//! ```text
//! state        y = [q (the payload model's Q components), T1, T2, T3]   winches  (D = Q + 3)
//!              y = q                                                   ideal    (D = Q)
//! each call    ship motion and crane view (once per instant) → tensions → the model's q̇ →
//!              winch lags
//! tensions     winches: the winch states; ideal: the held command, or the law's output
//! law          sampled: held on the interval; continuous: evaluated here, from the perfect
//!              measurement at (t, y) (the tensions it reads: the winch states, or with ideal
//!              actuators the held tensions of the last sample)
//! Ṫ_i          sat((c_i − T_i)/τ) toward the command c (held, or the law's output)
//! ```
//!
//! The events ([`SwingEvent`]) read the payload model's `F_R` and `L̇_i` at `(t, y)`: through
//! its full output path in the sampled loop with winches (`PayloadModel::forces`), and through
//! the right-hand side's own path (`PayloadModel::derivative_with`) in the other modes, where the
//! tensions applied are decided inside the right-hand side. The last `(t, y)` is cached: the
//! driver asks for each event's value at the same point.

use core::cell::{Cell, RefCell};

use nalgebra::{SVector, Vector3};

use super::events::SwingEvent;
use super::report::StopReason;
use crate::control::{Measurement, TensionLaw};
use crate::crane::{CraneRig, CraneView};
use crate::frames::PointMotion;
use crate::ode::{Action, Direction, EventSet, OdeSystem};
use crate::scalar::{lit, Scalar};
use crate::ship::{Memo, ShipMotion, ShipMotionSource};
use crate::swing::{LawForces, PayloadModel, SwingError, WinchParams};
use crate::tagline::applied_tensions;

/// The loop's right-hand side: payload model `M` with `Q` components, on the crane `rig` on
/// the ship `ship`, with winches (`OdeSystem<T, N>`, `N = Q + 3`) or ideal actuators
/// (`OdeSystem<T, Q>`).
///
/// With the law inside, the events' evaluation at a step's end (which decides the tensions as
/// the right-hand side does, and gives the same derivative bit for bit) is kept: the next
/// step's first stage at the same `(t, y)` is served from it instead of being evaluated again.
pub(super) struct LoopSystem<'a, T: Scalar, S, M, L: ?Sized, const Q: usize, const N: usize> {
    pub(super) ship: &'a Memo<S, T>,
    pub(super) rig: &'a CraneRig<T>,
    pub(super) model: &'a M,
    /// `Some`: the law evaluated continuously; `None`: `held` applied.
    pub(super) law: Option<&'a L>,
    /// The command held on the interval (law sampled), or the tensions a continuous law reads
    /// with ideal actuators.
    pub(super) held: [T; 3],
    pub(super) winch: WinchParams<T>,
    /// The last events' evaluation with the law inside: `(t, y, dy/dt)`, `y` and `dy/dt`
    /// padded to `N`.
    #[allow(clippy::type_complexity)]
    kept: RefCell<Option<(T, SVector<T, N>, SVector<T, N>)>>,
    /// The last instant's ship motion and crane view, when `share`.
    at: RefCell<Option<Instant<T>>>,
    /// Whether `at` keeps the last instant (RK4: two of its four stages, and the events at a
    /// step's end, share their times; Dormand–Prince's stages mostly do not, and keeping each
    /// would cost more than the few repeats save).
    share: bool,
}

/// The ship motion and the crane view at one instant `t` (`rates`: the view has the exits'
/// rates).
struct Instant<T: Scalar> {
    t: T,
    rates: bool,
    ship: ShipMotion<T>,
    view: CraneView<T>,
}

impl<T: Scalar> Instant<T> {
    /// This slot at `t`: the ship motion from `source` itself, not its memo (the slot is the
    /// memo of the instants asked here, and the memo's own copy would be one more store per
    /// instant), and the view on `rig`. Written through `&mut self`, so the motion and the
    /// view are computed in place rather than copied in.
    #[inline]
    fn fill<const RATES: bool, S: ShipMotionSource<T>>(
        &mut self,
        source: &S,
        rig: &CraneRig<T>,
        t: T,
    ) {
        self.ship = source.ship_motion(t);
        self.view = rig.view::<RATES>(&self.ship);
        self.t = t;
        self.rates = RATES;
    }
}

/// One evaluation with the law inside: the model's forces and the law's command.
#[derive(Clone, Copy)]
pub(super) struct Eval<T: Scalar> {
    pub(super) forces: LawForces<T>,
    pub(super) command: [T; 3],
}

impl<'a, T, S, M, L, const Q: usize, const N: usize> LoopSystem<'a, T, S, M, L, Q, N>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
    L: TensionLaw<T> + ?Sized,
{
    /// The system of one interval.
    pub(super) fn new(
        ship: &'a Memo<S, T>,
        rig: &'a CraneRig<T>,
        model: &'a M,
        law: Option<&'a L>,
        held: [T; 3],
        winch: WinchParams<T>,
    ) -> Self {
        Self {
            ship,
            rig,
            model,
            law,
            held,
            winch,
            kept: RefCell::new(None),
            at: RefCell::new(None),
            share: false,
        }
    }

    /// The same system keeping the last instant's ship motion and crane view when `share`
    /// (see [`LoopSystem::at`]).
    pub(super) fn sharing_instants(mut self, share: bool) -> Self {
        self.share = share;
        self
    }

    /// `f` of the ship motion and the crane view at `t` (with the exits' rates when `RATES`),
    /// computed once per instant when the system shares instants: a repeated `t` (the same
    /// bits) is served from the last one, so the answer is the one computed afresh, bit for bit.
    // The key is the exact `t` asked again: bitwise equality is meant (a NaN never matches).
    #[allow(clippy::float_cmp)]
    #[inline(always)]
    fn at<const RATES: bool, R>(
        &self,
        t: T,
        f: impl FnOnce(&ShipMotion<T>, &CraneView<T>) -> R,
    ) -> R {
        if !self.share {
            let ship = self.ship.ship_motion(t);
            return f(&ship, &self.rig.view::<RATES>(&ship));
        }
        if let Some(at) = &*self.at.borrow()
            && at.t == t
            && at.t.is_sign_negative() == t.is_sign_negative()
            && at.rates == RATES
        {
            return f(&at.ship, &at.view);
        }
        let mut memo = self.at.borrow_mut();
        // Written in place (the first instant fills the slot): nothing is copied twice.
        let at = memo.get_or_insert_with(|| Instant {
            t,
            rates: RATES,
            ship: ShipMotion::at_rest(),
            view: CraneView {
                jib_head: PointMotion::at_rest(Vector3::zeros()),
                exits: [Vector3::zeros(); 3],
                exit_rates: [Vector3::zeros(); 3],
            },
        });
        at.fill::<RATES, S>(self.ship.inner(), self.rig, t);
        f(&at.ship, &at.view)
    }

    /// The evaluation at `(t, y)` on the right-hand side's path with the line rates (the law,
    /// when there is one, decides the tensions); `HOIST = false` leaves `F_R` zero.
    #[inline(always)]
    pub(super) fn eval<const HOIST: bool, const D: usize>(
        &self,
        t: T,
        y: &SVector<T, D>,
        dq: &mut SVector<T, Q>,
    ) -> Result<Eval<T>, SwingError> {
        let q = y.fixed_rows::<Q>(0).into_owned();
        let actual = (D == Q + 3).then(|| [y[Q], y[Q + 1], y[Q + 2]]);
        let mut command = self.held;
        let forces = self.at::<true, _>(t, |ship, view| {
            self.model.derivative_with::<HOIST, _>(
                t,
                &q,
                view,
                |rope, hoist, lines| {
                    if let Some(law) = self.law {
                        let m = Measurement {
                            t,
                            swing: *rope,
                            ship: *ship,
                            hoist: *hoist,
                            lines: *lines,
                            tensions: actual.unwrap_or(self.held),
                            pose: self.model.pose(&q, &view.jib_head),
                        };
                        command =
                            applied_tensions(law.memoryless_command(&m).unwrap_or([T::zero(); 3]));
                    }
                    actual.unwrap_or(command)
                },
                dq,
            )
        })?;
        Ok(Eval { forces, command })
    }

    /// `dy/dt` from the kept evaluation when it is at exactly `(t, y)`.
    // The key is the exact `(t, y)` the driver passes again: bitwise equality is meant.
    #[allow(clippy::float_cmp)]
    #[inline]
    fn kept_rhs<const D: usize>(&self, t: T, y: &SVector<T, D>, dydt: &mut SVector<T, D>) -> bool {
        let kept = self.kept.borrow();
        match &*kept {
            Some((tk, yk, dk)) if *tk == t && (0..D).all(|i| yk[i] == y[i]) => {
                for i in 0..D {
                    dydt[i] = dk[i];
                }
                true
            }
            _ => false,
        }
    }

    /// Keeps the evaluation `e` at `(t, y)` (its payload derivative `dq`) for the next stage.
    fn keep<const D: usize>(&self, t: T, y: &SVector<T, D>, dq: &SVector<T, Q>, e: &Eval<T>) {
        let mut yk = SVector::<T, N>::zeros();
        let mut dk = SVector::<T, N>::zeros();
        for i in 0..D {
            yk[i] = y[i];
        }
        dk.fixed_rows_mut::<Q>(0).copy_from(dq);
        if D == Q + 3 {
            for i in 0..3 {
                dk[Q + i] = self.winch.tension_rate(e.command[i], y[Q + i]);
            }
        }
        *self.kept.borrow_mut() = Some((t, yk, dk));
    }
}

impl<T, S, M, L, const Q: usize, const N: usize, const D: usize> OdeSystem<T, D>
    for LoopSystem<'_, T, S, M, L, Q, N>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
    L: TensionLaw<T> + ?Sized,
{
    type Error = SwingError;

    /// The payload model's projection of its `Q` components ([`PayloadModel::project`]).
    #[inline]
    fn project(&self, y: &mut SVector<T, D>) {
        let mut q = y.fixed_rows::<Q>(0).into_owned();
        self.model.project(&mut q);
        y.fixed_rows_mut::<Q>(0).copy_from(&q);
    }

    #[inline]
    fn rhs(&self, t: T, y: &SVector<T, D>, dydt: &mut SVector<T, D>) -> Result<(), SwingError> {
        let winched = D == Q + 3;
        if self.law.is_some() && self.kept_rhs(t, y, dydt) {
            return Ok(());
        }
        let mut dq = SVector::<T, Q>::zeros();
        let command = if self.law.is_none() {
            // Held tensions: the model's plain path (no line rates needed).
            let q = y.fixed_rows::<Q>(0).into_owned();
            let tensions = if winched {
                [y[Q], y[Q + 1], y[Q + 2]]
            } else {
                self.held
            };
            if self.share {
                self.at::<false, _>(t, |_, view| {
                    self.model.derivative(t, &q, view, &tensions, &mut dq)
                })?;
            } else {
                let ship = self.ship.ship_motion(t);
                let view = self.rig.view::<false>(&ship);
                self.model.derivative(t, &q, &view, &tensions, &mut dq)?;
            }
            self.held
        } else {
            self.eval::<false, D>(t, y, &mut dq)?.command
        };
        dydt.fixed_rows_mut::<Q>(0).copy_from(&dq);
        if winched {
            for i in 0..3 {
                dydt[Q + i] = self.winch.tension_rate(command[i], y[Q + i]);
            }
        }
        Ok(())
    }
}

/// The events of [`SwingEvent`] on the loop's system, with the last `(t, y, F_R, L̇)` cached.
pub(super) struct LoopEvents<
    'a,
    'b,
    T: Scalar,
    S,
    M,
    L: ?Sized,
    const Q: usize,
    const N: usize,
    const D: usize,
> {
    pub(super) sys: &'b LoopSystem<'a, T, S, M, L, Q, N>,
    pub(super) slack: T,
    pub(super) min_cos_psi: T,
    pub(super) speed: T,
    /// The last `(t, y)` evaluated (when `valid`) and its `(F_R, L̇)`.
    valid: Cell<bool>,
    key: Cell<(T, SVector<T, D>)>,
    forces: Cell<(T, [T; 3])>,
}

impl<'a, 'b, T, S, M, L, const Q: usize, const N: usize, const D: usize>
    LoopEvents<'a, 'b, T, S, M, L, Q, N, D>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
    L: TensionLaw<T> + ?Sized,
{
    /// The events on `sys` with the thresholds `F_R,min`, `c_min` and the winch speed limit.
    pub(super) fn new(
        sys: &'b LoopSystem<'a, T, S, M, L, Q, N>,
        slack: T,
        min_cos_psi: T,
        speed: T,
    ) -> Self {
        Self {
            sys,
            slack,
            min_cos_psi,
            speed,
            valid: Cell::new(false),
            key: Cell::new((T::zero(), SVector::zeros())),
            forces: Cell::new((T::zero(), [T::zero(); 3])),
        }
    }

    /// `(F_R, L̇)` at `(t, y)`, `None` where the model cannot be evaluated.
    // The cache key is the exact `(t, y)` the driver passes again: bitwise equality is meant.
    #[allow(clippy::float_cmp)]
    fn forces(&self, t: T, y: &SVector<T, D>) -> Option<(T, [T; 3])> {
        if self.valid.get() {
            let (tc, yc) = self.key.get();
            if tc == t && yc == *y {
                return Some(self.forces.get());
            }
        }
        let (f, r) = if self.sys.law.is_none() && D == Q + 3 {
            // Sampled with winches: the tensions are the state; the model's full path.
            let q = y.fixed_rows::<Q>(0).into_owned();
            let tensions = [y[Q], y[Q + 1], y[Q + 2]];
            let crane = self.sys.rig.kinematics(&self.sys.ship.ship_motion(t));
            self.sys.model.forces(t, &q, &crane, &tensions).ok()?
        } else {
            let mut dq = SVector::<T, Q>::zeros();
            let e = self.sys.eval::<true, D>(t, y, &mut dq).ok()?;
            if self.sys.law.is_some() {
                self.sys.keep(t, y, &dq, &e);
            }
            (e.forces.hoist_tension, e.forces.rates)
        };
        self.key.set((t, *y));
        self.forces.set((f, r));
        self.valid.set(true);
        Some((f, r))
    }

    /// The hoist tension (the events' `F_R`) at `(t, y)`, `None` where the model cannot be
    /// evaluated.
    pub(super) fn hoist_tension(&self, t: T, y: &SVector<T, D>) -> Option<T> {
        self.forces(t, y).map(|f| f.0)
    }

    /// The SnapPeak value at `(t, y)` whose `F_R` is `f_r`: `dF_R/dt` along the solution (a
    /// central difference along the right-hand side) while `F_R` is above the threshold, for a
    /// model whose slack does not end the run; 1 otherwise. NaN where it cannot be evaluated.
    fn peak_value(&self, t: T, y: &SVector<T, D>, f_r: T) -> T {
        let taut = f_r > self.slack; // false for NaN
        if self.sys.model.slack_ends_run() || !taut {
            return T::one();
        }
        let nan = T::zero() / T::zero();
        let mut f = SVector::<T, D>::zeros();
        if OdeSystem::<T, D>::rhs(self.sys, t, y, &mut f).is_err() {
            return nan;
        }
        let d = lit::<T>(1e-7) * (T::one() + t.abs());
        let (tp, tm) = (t + d, t - d);
        let at = |s: T| self.hoist_tension(s, &(y + f * (s - t)));
        match (at(tp), at(tm)) {
            (Some(fp), Some(fm)) => (fp - fm) / (tp - tm),
            _ => nan,
        }
    }

    /// The value of `event` at `(t, y)`; NaN where the model cannot be evaluated (the driver
    /// reports `EventNotFinite` with the time).
    fn value_of(&self, event: SwingEvent, t: T, y: &SVector<T, D>) -> T {
        if event == SwingEvent::Singular {
            let q = y.fixed_rows::<Q>(0).into_owned();
            return self.sys.model.singular_margin(&q, self.min_cos_psi);
        }
        if event == SwingEvent::SnapPeak {
            if self.sys.model.slack_ends_run() {
                return T::one();
            }
            return match self.hoist_tension(t, y) {
                Some(f_r) => self.peak_value(t, y, f_r),
                None => T::zero() / T::zero(),
            };
        }
        match self.forces(t, y) {
            Some((hoist_tension, rates)) => match event {
                SwingEvent::SpeedLimit { line } => self.speed - rates[line.min(2)].abs(),
                _ => hoist_tension - self.slack,
            },
            None => T::zero() / T::zero(),
        }
    }

    /// The ending event that already holds at `(t, y)` (its value at or below zero), if any.
    pub(super) fn holding_stop(&self, t: T, y: &SVector<T, D>) -> Option<StopReason<T>> {
        // `!(g > 0)`: NaN (a model that cannot be evaluated) is reported by the integrator.
        let holds = |e| {
            let g = self.value_of(e, t, y);
            g.is_finite() && g <= T::zero()
        };
        if self.sys.model.slack_ends_run() && holds(SwingEvent::SlackRope) {
            Some(StopReason::SlackRope { t })
        } else if holds(SwingEvent::Singular) {
            Some(StopReason::Singular { t })
        } else {
            None
        }
    }
}

/// The events of index `0..E` (`E ≤` [`SwingEvent::COUNT`]): the whole set (`E = COUNT`), or
/// the [`SwingEvent::UNTIL_SLACK`] events of a model whose slack ends the run (its Snap cannot
/// fire before the slack stop, and its SnapPeak is the constant 1, so watching them would change
/// nothing but the work).
impl<T, S, M, L, const Q: usize, const N: usize, const D: usize, const E: usize> EventSet<T, D, E>
    for LoopEvents<'_, '_, T, S, M, L, Q, N, D>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    M: PayloadModel<T, Q>,
    L: TensionLaw<T> + ?Sized,
{
    fn value(&self, index: usize, t: T, y: &SVector<T, D>) -> T {
        match SwingEvent::from_index(index) {
            Some(e) => self.value_of(e, t, y),
            None => T::zero() / T::zero(),
        }
    }
    /// The values from one evaluation of `(F_R, L̇)` and one singular margin (the numbers
    /// [`EventSet::value`] gives, index by index).
    fn values(&self, t: T, y: &SVector<T, D>, out: &mut [T; E]) {
        let q = y.fixed_rows::<Q>(0).into_owned();
        let singular = self.sys.model.singular_margin(&q, self.min_cos_psi);
        let forces = self.forces(t, y);
        for (i, g) in out.iter_mut().enumerate() {
            *g = match (SwingEvent::from_index(i), forces) {
                (Some(SwingEvent::Singular), _) => singular,
                (Some(SwingEvent::SpeedLimit { line }), Some((_, rates))) => {
                    self.speed - rates[line.min(2)].abs()
                }
                (Some(SwingEvent::SlackRope | SwingEvent::Snap), Some((hoist_tension, _))) => {
                    hoist_tension - self.slack
                }
                (Some(SwingEvent::SnapPeak), _) if self.sys.model.slack_ends_run() => T::one(),
                _ => T::zero() / T::zero(),
            };
        }
        // Last: its evaluations along the solution move the cache off (t, y).
        if let (Some(g), Some((f_r, _))) = (out.get_mut(SwingEvent::SnapPeak.index()), forces)
            && !self.sys.model.slack_ends_run()
        {
            *g = self.peak_value(t, y, f_r);
        }
    }
    fn direction(&self, index: usize) -> Direction {
        if index == SwingEvent::Snap.index() {
            Direction::Rising
        } else {
            Direction::Falling
        }
    }
    fn action(&self, index: usize) -> Action {
        match SwingEvent::from_index(index) {
            Some(e) if !e.stops() => Action::Continue,
            // A model whose rope can go slack and snap taut again: the crossing is located
            // (the step lands on the kink) and the run goes on.
            Some(SwingEvent::SlackRope) if !self.sys.model.slack_ends_run() => Action::Continue,
            _ => Action::Stop,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::LineDamper;
    use crate::crane::Crane;
    use crate::ode::EventSet;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::statics::TensionBounds;
    use crate::swing::{HoistProfile, PointMass, SwingState};

    /// Condition 1 on the paper's crane and payload, the damper law, the crate's winches.
    #[allow(clippy::type_complexity)]
    fn fixture() -> (
        Memo<SineExcitation<f64>, f64>,
        CraneRig<f64>,
        PointMass<f64>,
        LineDamper<f64>,
        WinchParams<f64>,
    ) {
        let law = LineDamper::new(
            30.0,
            200.0,
            TensionBounds::uniform(5.0, 150.0, 0.0).unwrap(),
        )
        .unwrap();
        (
            Memo::new(SineExcitation::paper_condition(1).unwrap()),
            CraneRig::new(Crane::paper()),
            PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap()),
            law,
            WinchParams::new(0.1, 1000.0).unwrap(),
        )
    }

    /// `values` gives, index by index, the numbers `value` gives (each from its own cache): with the law inside and held
    /// tensions, with and without winch states, at swinging and at near-singular states.
    #[test]
    fn all_values_at_once_equal_each_value() {
        let (ship, rig, pm, law, winch) = fixture();
        let states = [
            SwingState::new(0.05, 0.03, 0.1, -0.2),
            SwingState::new(-0.4, 0.2, 1.5, 0.7),
            SwingState::new(0.2, 1.45, 0.0, 0.3),
        ];
        for law in [Some(&law), None] {
            let sys = LoopSystem::<_, _, _, _, 4, 7>::new(&ship, &rig, &pm, law, [20.0; 3], winch);
            let ev4 = LoopEvents::<_, _, _, _, 4, 7, 4>::new(&sys, 0.0, 0.1, 2.0);
            let ev7 = LoopEvents::<_, _, _, _, 4, 7, 7>::new(&sys, 0.0, 0.1, 2.0);
            // Separate sets ask `value`, so that no answer comes from the other's cache.
            let one4 = LoopEvents::<_, _, _, _, 4, 7, 4>::new(&sys, 0.0, 0.1, 2.0);
            let one7 = LoopEvents::<_, _, _, _, 4, 7, 7>::new(&sys, 0.0, 0.1, 2.0);
            for (k, q) in states.iter().enumerate() {
                let t = 0.37 * k as f64;
                let mut all = [0.0; SwingEvent::COUNT];
                ev4.values(t, q, &mut all);
                for (i, g) in all.iter().enumerate() {
                    assert_eq!(
                        g.to_bits(),
                        EventSet::<f64, 4, { SwingEvent::COUNT }>::value(&one4, i, t, q).to_bits(),
                        "Q, {i} at {q:?}"
                    );
                }
                // The set until the slack stop: the first values of the whole set.
                let mut first = [0.0; SwingEvent::UNTIL_SLACK];
                ev4.values(t, q, &mut first);
                let bits = |g: &[f64]| g.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&first), bits(&all[..SwingEvent::UNTIL_SLACK]));
                let y =
                    SVector::<f64, 7>::from_fn(|i, _| if i < 4 { q[i] } else { 15.0 + i as f64 });
                ev7.values(t, &y, &mut all);
                for (i, g) in all.iter().enumerate() {
                    assert_eq!(
                        g.to_bits(),
                        EventSet::<f64, 7, { SwingEvent::COUNT }>::value(&one7, i, t, &y).to_bits(),
                        "N, {i} at {y:?}"
                    );
                }
            }
        }
    }

    /// Sharing instants changes no bit: RK4 steps with the law inside and held tensions, with
    /// winch states, give the same states and event values with `share` on and off.
    #[test]
    fn shared_instants_change_no_bit() {
        use crate::ode::{ExplicitRk, Stepper};
        let (ship, rig, pm, law, winch) = fixture();
        for law in [Some(&law), None] {
            let mut runs = Vec::new();
            for share in [false, true] {
                let sys =
                    LoopSystem::<_, _, _, _, 4, 7>::new(&ship, &rig, &pm, law, [20.0; 3], winch)
                        .sharing_instants(share);
                let ev = LoopEvents::<_, _, _, _, 4, 7, 7>::new(&sys, 0.0, 0.1, 2.0);
                let mut y =
                    SVector::<f64, 7>::from_column_slice(&[0.05, 0.03, 0.0, 0.0, 20.0, 21.0, 22.0]);
                let mut stepper = ExplicitRk::<f64, 7, 4>::rk4(1e-3).unwrap();
                let mut t = 0.0;
                let mut trace = Vec::new();
                for _ in 0..200 {
                    let t_end = t + 1e-3;
                    stepper.step(&sys, &mut t, &mut y, t_end).unwrap();
                    let mut g = [0.0; SwingEvent::COUNT];
                    ev.values(t, &y, &mut g);
                    trace.push((t.to_bits(), y.map(f64::to_bits), g.map(f64::to_bits)));
                }
                runs.push(trace);
            }
            assert_eq!(runs[0], runs[1], "law inside: {}", law.is_some());
        }
    }
}
