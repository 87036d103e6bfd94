//! The closed loop's events, located by the integrator on its dense output.
//!
//! ```text
//! event                  value g(t, y)            crossing   action
//! SlackRope              F_R − F_R,min            falling    stop    (slack hoist rope)
//! Singular               |cos ψ| − c_min          falling    stop    (θ/ψ coordinates singular)
//! SpeedLimit { line }    v_max − |L̇_line|          falling    record  (winch speed limit exceeded)
//! ```
//!
//! A payload model whose hoist rope can go slack and snap taut again (an elastic rope: its
//! `slack_ends_run` is false) keeps running through SlackRope: the crossing is located and
//! the run goes on.
//!
//! An event whose value is already at or below zero when an interval starts (a rope slack from
//! the first sample, a speed already beyond the limit) has no crossing to locate; the loop checks
//! the stop events at every sample before integrating (see [`crate::simulation`]).
//!
//! The values come from the payload model ([`crate::swing::PayloadModel::forces`] and
//! [`crate::swing::PayloadModel::singular_margin`]; `|cos ψ|` is the point mass's margin); the
//! event set that evaluates them on the loop's state is in `system.rs`.

use crate::ode::Observer;
use crate::scalar::Scalar;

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

/// Counts the record-and-continue events.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
