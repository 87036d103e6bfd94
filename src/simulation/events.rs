//! The closed loop's events, located by the integrator on its dense output.
//!
//! ```text
//! event                  value g(t, y)            crossing   action
//! SlackRope              F_R − F_R,min            falling    stop    (slack hoist rope)
//! Singular               |cos ψ| − c_min          falling    stop    (θ/ψ coordinates singular)
//! SpeedLimit { line }    v_max − |L̇_line|          falling    record  (winch speed limit exceeded)
//! ```
//!
//! An event whose value is already at or below zero when an interval starts (a rope slack from
//! the first sample, a speed already beyond the limit) has no crossing to locate; the loop checks
//! the stop events at every sample before integrating (see [`crate::simulation`]).

use crate::ode::{Action, Direction, EventSet, Observer};
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::swing::{SwingState, SwingWithWinches, WinchState, TENSION};

/// One of the closed loop's events.
///
/// # Example
/// ```
/// use ttas::simulation::SwingEvent;
/// assert_eq!(SwingEvent::from_index(3), Some(SwingEvent::SpeedLimit { line: 1 }));
/// assert_eq!(SwingEvent::SlackRope.index(), 0);
/// assert!(SwingEvent::Singular.stops() && !SwingEvent::SpeedLimit { line: 0 }.stops());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SwingEvent {
    /// The hoist tension falls through the slack threshold: the run stops.
    SlackRope,
    /// `|cos ψ|` falls through its threshold: the run stops.
    Singular,
    /// Tagline `line`'s (0–2) length rate exceeds the winch speed limit: recorded.
    SpeedLimit {
        /// The tagline, 0–2.
        line: usize,
    },
}

impl SwingEvent {
    /// How many events the loop watches.
    pub const COUNT: usize = 5;

    /// Every event, in index order.
    pub const ALL: [SwingEvent; Self::COUNT] = [
        SwingEvent::SlackRope,
        SwingEvent::Singular,
        SwingEvent::SpeedLimit { line: 0 },
        SwingEvent::SpeedLimit { line: 1 },
        SwingEvent::SpeedLimit { line: 2 },
    ];

    /// The event's index in the integrator's event set.
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            SwingEvent::SlackRope => 0,
            SwingEvent::Singular => 1,
            SwingEvent::SpeedLimit { line } => 2 + if line > 2 { 2 } else { line },
        }
    }

    /// The event with index `index`, `None` beyond [`SwingEvent::COUNT`].
    #[must_use]
    pub const fn from_index(index: usize) -> Option<Self> {
        match index {
            0 => Some(SwingEvent::SlackRope),
            1 => Some(SwingEvent::Singular),
            2..=4 => Some(SwingEvent::SpeedLimit { line: index - 2 }),
            _ => None,
        }
    }

    /// Whether the event ends the run.
    #[must_use]
    pub const fn stops(self) -> bool {
        matches!(self, SwingEvent::SlackRope | SwingEvent::Singular)
    }
}

/// The model's events on the 7-dimensional winch state.
///
/// The driver asks for each event's value separately at the same `(t, y)`; the model is
/// evaluated once per `(t, y)` and the hoist tension and line rates are cached for the others.
pub(super) struct SwingEvents<'a, T: Scalar, S> {
    pub(super) sys: &'a SwingWithWinches<T, S>,
    pub(super) slack: T,
    pub(super) min_cos_psi: T,
    pub(super) speed: T,
    pub(super) cache: core::cell::Cell<EventCache<T>>,
}

/// The last `(t, y, F_R, L̇)` the events evaluated.
type EventCache<T> = Option<(T, WinchState<T>, T, [T; 3])>;

impl<T: Scalar, S: ShipMotionSource<T>> SwingEvents<'_, T, S> {
    /// `(F_R, [L̇_1, L̇_2, L̇_3])` at `(t, y)`, `None` where the model cannot be evaluated.
    // The cache key is the exact `(t, y)` the driver passes again: bitwise equality is meant.
    #[allow(clippy::float_cmp)]
    fn forces(&self, t: T, y: &WinchState<T>) -> Option<(T, [T; 3])> {
        if let Some((tc, yc, f, r)) = self.cache.get()
            && tc == t
            && yc == *y
        {
            return Some((f, r));
        }
        let q = SwingState::new(y[0], y[1], y[2], y[3]);
        let tensions = [y[TENSION], y[TENSION + 1], y[TENSION + 2]];
        let out = self.sys.model.evaluate_core(t, &q, &tensions).ok()?;
        let rates = out.lines.map(|l| l.rate);
        self.cache.set(Some((t, *y, out.hoist_tension, rates)));
        Some((out.hoist_tension, rates))
    }

    /// The value of `event` at `(t, y)`; NaN where the model cannot be evaluated (the driver
    /// reports `EventNotFinite` with the time).
    pub(super) fn value_of(&self, event: SwingEvent, t: T, y: &WinchState<T>) -> T {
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
}

impl<T: Scalar, S: ShipMotionSource<T>> EventSet<T, 7, { SwingEvent::COUNT }>
    for SwingEvents<'_, T, S>
{
    fn value(&self, index: usize, t: T, y: &WinchState<T>) -> T {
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

/// Counts the record-and-continue events.
#[derive(Debug)]
pub(super) struct EventCounter<T: Scalar> {
    pub(super) speed: u64,
    pub(super) first: Option<(T, usize)>,
}

impl<T: Scalar> EventCounter<T> {
    pub(super) fn new() -> Self {
        Self {
            speed: 0,
            first: None,
        }
    }
}

impl<T: Scalar, const N: usize> Observer<T, N> for EventCounter<T> {
    fn event(&mut self, index: usize, t: T, _y: &nalgebra::SVector<T, N>) {
        if let Some(SwingEvent::SpeedLimit { line }) = SwingEvent::from_index(index) {
            self.speed += 1;
            if self.first.is_none() {
                self.first = Some((t, line));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_round_trip() {
        for (i, e) in SwingEvent::ALL.iter().enumerate() {
            assert_eq!(e.index(), i);
            assert_eq!(SwingEvent::from_index(i), Some(*e));
        }
        assert_eq!(SwingEvent::from_index(SwingEvent::COUNT), None);
        assert_eq!(SwingEvent::SpeedLimit { line: 9 }.index(), 4);
    }
}
