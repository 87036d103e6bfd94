//! Events: scalar functions `g(t, y)` whose sign changes the driver locates on the dense output.
//!
//! ```text
//! rising  crossing in a step [t0, t1]:  g(t0) < 0 ≤ g(t1)
//! falling crossing:                     g(t0) > 0 ≥ g(t1)
//! located by the Illinois variant of regula falsi on s ↦ g(s, y(s)), y(s) the dense output,
//! keeping a bracket [a, b] with g(a) on the old side, until b − a ≤ tol; the event is at b
//! ```
//!
//! A zero at the start of a step is never an event (it was reported at the end of the previous
//! step, or the run started there), so an event exactly on a step end — a stop time — is
//! reported once. At the start of each driver call the reference sign is taken a hundred
//! location tolerances after `t0` (on the dense output), so restarting from a returned event
//! state neither fires that event again nor hides the next crossing in the same step (a ball
//! bouncing off the ground with the velocity flipped by the caller). Two crossings inside one
//! step cancel and go unseen: bound the step (`StepControl::with_h_max`) if `g` can oscillate
//! faster than the solution. Reference: Hairer I, §II.6 (dense output and
//! event location); Dowell & Jarratt (1971) for the Illinois method.

use nalgebra::SVector;

use crate::scalar::Scalar;

/// Which sign changes of `g` count.
///
/// # Example
/// ```
/// use ttas::ode::Direction;
/// assert!(Direction::Rising.accepts(-1.0, 0.0));
/// assert!(!Direction::Rising.accepts(1.0, -1.0));
/// assert!(Direction::Both.accepts(1.0, -1.0));
/// assert!(!Direction::Both.accepts(0.0, 1.0)); // a zero at the start is not a crossing
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Both,
}

impl Direction {
    /// Whether the change from `g0` (step start) to `g1` (step end) is a crossing of this kind.
    #[must_use]
    pub fn accepts<T: Scalar>(self, g0: T, g1: T) -> bool {
        let zero = T::zero();
        let rising = g0 < zero && g1 >= zero;
        let falling = g0 > zero && g1 <= zero;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Both => rising || falling,
        }
    }
}

/// What the driver does at a located event.
///
/// # Example
/// ```
/// use ttas::ode::Action;
/// assert_eq!(Action::default(), Action::Stop);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Action {
    /// End the integration at the event, with the state there.
    #[default]
    Stop,
    /// Report the event to the observer and go on.
    Continue,
}

/// A scalar event function `g(t, y)` with its crossing direction and action.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{Action, Direction, EventFunction};
/// /// The rope tension (state component 2) reaching a limit.
/// struct TensionLimit(f64);
/// impl EventFunction<f64, 3> for TensionLimit {
///     fn value(&self, _t: f64, y: &SVector<f64, 3>) -> f64 { y[2] - self.0 }
///     fn direction(&self) -> Direction { Direction::Rising }
/// }
/// let e = TensionLimit(5.0);
/// assert_eq!(e.value(0.0, &SVector::<f64, 3>::new(0.0, 0.0, 7.0)), 2.0);
/// assert_eq!(e.action(), Action::Stop);
/// ```
pub trait EventFunction<T: Scalar, const N: usize> {
    /// `g(t, y)`; the event is where it changes sign.
    fn value(&self, t: T, y: &SVector<T, N>) -> T;
    /// Which crossings count (default: both).
    fn direction(&self) -> Direction {
        Direction::Both
    }
    /// What to do at the event (default: stop).
    fn action(&self) -> Action {
        Action::Stop
    }
}

impl<T: Scalar, const N: usize, E: EventFunction<T, N> + ?Sized> EventFunction<T, N> for &E {
    fn value(&self, t: T, y: &SVector<T, N>) -> T {
        (**self).value(t, y)
    }
    fn direction(&self) -> Direction {
        (**self).direction()
    }
    fn action(&self) -> Action {
        (**self).action()
    }
}

/// An event from a closure `g(t, y)`, a direction and an action.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{Action, Direction, Event, EventFunction};
/// let ground = Event::new(|_t: f64, y: &SVector<f64, 2>| y[0], Direction::Falling, Action::Stop);
/// assert_eq!(ground.value(0.0, &SVector::<f64, 2>::new(3.0, -1.0)), 3.0);
/// assert_eq!(ground.direction(), Direction::Falling);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Event<F> {
    g: F,
    direction: Direction,
    action: Action,
}

impl<F> Event<F> {
    /// Wraps `g` with its direction and action.
    #[must_use]
    pub fn new(g: F, direction: Direction, action: Action) -> Self {
        Self {
            g,
            direction,
            action,
        }
    }
}

impl<T: Scalar, const N: usize, F: Fn(T, &SVector<T, N>) -> T> EventFunction<T, N> for Event<F> {
    fn value(&self, t: T, y: &SVector<T, N>) -> T {
        (self.g)(t, y)
    }
    fn direction(&self) -> Direction {
        self.direction
    }
    fn action(&self) -> Action {
        self.action
    }
}

/// A fixed-size set of `M` event functions, indexed `0..M`.
///
/// Implemented for `()` (no events), arrays `[E; M]` of one event type (use
/// `[&dyn EventFunction<T, N>; M]` to mix types) and tuples of up to four event functions.
/// Indices outside `0..M` give NaN (the driver never asks for them).
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{Action, Direction, Event, EventSet};
/// let set = (
///     Event::new(|_t: f64, y: &SVector<f64, 1>| y[0], Direction::Both, Action::Stop),
///     Event::new(|t: f64, _y: &SVector<f64, 1>| t - 1.0, Direction::Rising, Action::Continue),
/// );
/// let y = SVector::<f64, 1>::new(2.0);
/// assert_eq!(EventSet::<f64, 1, 2>::value(&set, 1, 3.0, &y), 2.0);
/// assert_eq!(EventSet::<f64, 1, 2>::action(&set, 1), Action::Continue);
/// assert!(EventSet::<f64, 1, 2>::value(&set, 2, 3.0, &y).is_nan());
/// ```
pub trait EventSet<T: Scalar, const N: usize, const M: usize> {
    /// `g_index(t, y)`.
    fn value(&self, index: usize, t: T, y: &SVector<T, N>) -> T;
    /// Every `g_index(t, y)`, `index` in `0..M`, into `out` (the driver's call at each step's
    /// end). The default asks [`EventSet::value`] for each index; a set whose values share work
    /// at one point computes it once here, and must give the same numbers as `value`.
    fn values(&self, t: T, y: &SVector<T, N>, out: &mut [T; M]) {
        for (i, g) in out.iter_mut().enumerate() {
            *g = self.value(i, t, y);
        }
    }
    /// Direction of event `index`.
    fn direction(&self, index: usize) -> Direction;
    /// Action of event `index`.
    fn action(&self, index: usize) -> Action;
}

fn nan<T: Scalar>() -> T {
    T::zero() / T::zero()
}

impl<T: Scalar, const N: usize> EventSet<T, N, 0> for () {
    fn value(&self, _index: usize, _t: T, _y: &SVector<T, N>) -> T {
        nan()
    }
    fn direction(&self, _index: usize) -> Direction {
        Direction::Both
    }
    fn action(&self, _index: usize) -> Action {
        Action::Stop
    }
}

impl<T: Scalar, const N: usize, const M: usize, E: EventFunction<T, N>> EventSet<T, N, M>
    for [E; M]
{
    fn value(&self, index: usize, t: T, y: &SVector<T, N>) -> T {
        self.get(index).map_or_else(nan, |e| e.value(t, y))
    }
    fn direction(&self, index: usize) -> Direction {
        self.get(index).map_or(Direction::Both, |e| e.direction())
    }
    fn action(&self, index: usize) -> Action {
        self.get(index).map_or(Action::Stop, |e| e.action())
    }
}

macro_rules! tuple_event_set {
    ($m:literal; $($name:ident $idx:tt),+) => {
        impl<T: Scalar, const N: usize, $($name: EventFunction<T, N>),+> EventSet<T, N, $m>
            for ($($name,)+)
        {
            fn value(&self, index: usize, t: T, y: &SVector<T, N>) -> T {
                match index {
                    $($idx => self.$idx.value(t, y),)+
                    _ => nan(),
                }
            }
            fn direction(&self, index: usize) -> Direction {
                match index {
                    $($idx => self.$idx.direction(),)+
                    _ => Direction::Both,
                }
            }
            fn action(&self, index: usize) -> Action {
                match index {
                    $($idx => self.$idx.action(),)+
                    _ => Action::Stop,
                }
            }
        }
    };
}

tuple_event_set!(1; A 0);
tuple_event_set!(2; A 0, B 1);
tuple_event_set!(3; A 0, B 1, C 2);
tuple_event_set!(4; A 0, B 1, C 2, D 3);

/// Locates the crossing of `g` in `[a, b]` by the Illinois method.
///
/// `ga` is on the old side (non-zero), `gb` on the new side (possibly zero). Returns the right
/// end `b` of the final bracket (on the new side, so restarting there does not re-fire) once
/// `b − a ≤ tol` or after `max_iter` evaluations; `g` returning `Err` aborts.
pub(crate) fn illinois<T: Scalar, E>(
    mut a: T,
    mut ga: T,
    mut b: T,
    mut gb: T,
    tol: T,
    max_iter: u32,
    mut g: impl FnMut(T) -> Result<T, E>,
) -> Result<T, E> {
    let zero = T::zero();
    let half: T = crate::scalar::lit(0.5);
    let old_negative = ga < zero;
    let new_side = |v: T| if old_negative { v >= zero } else { v <= zero };
    // +1: last update moved b; -1: moved a; 0: none yet.
    let mut last = 0_i8;
    for _ in 0..max_iter {
        if gb == zero || !(b - a > tol) {
            break;
        }
        let mut s = b - gb * (b - a) / (gb - ga);
        if !(s > a && s < b) {
            s = a + (b - a) * half;
            if !(s > a && s < b) {
                break; // a and b are adjacent floats
            }
        }
        let gs = g(s)?;
        if new_side(gs) {
            b = s;
            gb = gs;
            if last == 1 {
                ga *= half;
            }
            last = 1;
        } else {
            a = s;
            ga = gs;
            if last == -1 {
                gb *= half;
            }
            last = -1;
        }
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_simple_roots_to_tolerance() {
        // cos(t) = 0 at π/2; tolerance 1e-14 is a few ulps of π/2.
        let r = illinois(1.0, 1f64.cos(), 2.0, 2f64.cos(), 1e-14, 100, |t: f64| {
            Ok::<_, ()>(t.cos())
        })
        .unwrap();
        assert!((r - core::f64::consts::FRAC_PI_2).abs() < 1e-14);
        assert!(r.cos() <= 0.0, "root must be on the new side");
        // A very flat-then-steep function (regula falsi's bad case): t^9 − 0.5^9 on [0, 1].
        let mut n = 0;
        let r = illinois(
            0.0,
            -(0.5f64.powi(9)),
            1.0,
            1.0 - 0.5f64.powi(9),
            1e-13,
            200,
            |t| {
                n += 1;
                Ok::<_, ()>(t.powi(9) - 0.5f64.powi(9))
            },
        )
        .unwrap();
        assert!((r - 0.5).abs() < 1e-12, "{r}");
        assert!(
            n < 60,
            "Illinois must not stall like regula falsi: {n} evaluations"
        );
    }

    #[test]
    fn illinois_stops_at_exact_zero_and_propagates_errors() {
        let r = illinois(0.0, -1.0, 1.0, 0.0, 1e-12, 100, |_| Ok::<f64, ()>(1.0)).unwrap();
        assert_eq!(r.to_bits(), 1f64.to_bits());
        let e = illinois(0.0, -1.0, 1.0, 1.0, 1e-12, 100, |_| Err::<f64, u8>(7));
        assert_eq!(e, Err(7));
    }
}
