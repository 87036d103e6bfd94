//! What a closed-loop run reports: why it ended ([`StopReason`]), its summary ([`SimReport`],
//! tallied sample by sample with the crate's [`RangeMeter`]) and how it can fail ([`SimError`]).
//! Every time in a report is in the run's float type `T`, seconds.

use crate::control::CommandLimit;
use crate::metrics::RangeMeter;
use crate::ode::{OdeError, Stats};
use crate::scalar::Scalar;
use crate::statics::TensionBounds;
use crate::swing::SwingError;
use crate::validate::{ParamError, Readable};

use super::events::EventCounter;
use super::sample::Sample;

/// Why a run ended.
///
/// # Example
/// ```
/// use ttas::simulation::StopReason;
/// assert_eq!(StopReason::<f64>::Finished, StopReason::Finished);
/// assert_eq!(StopReason::SlackRope { t: 2.5_f64 }.time(), Some(2.5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StopReason<T: Scalar> {
    /// The whole duration was simulated.
    Finished,
    /// The hoist tension fell through the slack threshold (located on the dense output), or was
    /// already at or below it at a controller sample (then `t` is the sample time).
    SlackRope {
        /// Event time \[s\].
        t: T,
    },
    /// `|cos ψ|` fell through its threshold (located), or was already below it at a sample.
    Singular {
        /// Event time \[s\].
        t: T,
    },
}

impl<T: Scalar> StopReason<T> {
    /// The event time, `None` for a finished run.
    #[must_use]
    pub fn time(&self) -> Option<T> {
        match *self {
            StopReason::Finished => None,
            StopReason::SlackRope { t } | StopReason::Singular { t } => Some(t),
        }
    }
}

/// Summary of a run.
///
/// # Example
/// See [`simulate`](super::simulate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimReport<T: Scalar> {
    /// Why the run ended.
    pub stop: StopReason<T>,
    /// Time reached \[s\].
    pub t_end: T,
    /// Controller samples at which some non-zero command was at `T_min` or `T_max`
    /// ([`TensionBounds::is_saturated`]).
    pub saturated_samples: u64,
    /// Located crossings of the winch speed limit (all lines).
    pub speed_limit_events: u64,
    /// Time of the first located speed-limit crossing \[s\] and its tagline index (0–2).
    pub first_speed_event: Option<(T, usize)>,
    /// Controller samples at which the law gave up swing reduction for the hoist floor
    /// ([`CommandLimit::gave_up_for_floor`]: the wanted force scaled down, or not even zero
    /// force holding the floor within the tension bounds).
    pub floor_limited_samples: u64,
    /// Of those, the samples at which not even zero swing-reducing force held the floor
    /// within the tension bounds ([`CommandLimit::FloorOutOfReach`]).
    pub floor_out_of_reach_samples: u64,
    /// Located slack events of the hoist rope (the stopping one of an inextensible rope
    /// included; an elastic rope's run goes on).
    pub slack_events: u64,
    /// Located snaps: the hoist rope taut again after a slack (an elastic rope).
    pub snap_events: u64,
    /// Time of the first snap \[s\].
    pub first_snap: Option<T>,
    /// The largest snap peak: `(t, F_R)`, the hoist tension \[N\] at the largest located peak
    /// after the first snap, and its time \[s\] (`None` without a snap).
    pub max_snap_tension: Option<(T, T)>,
    /// Smallest hoist tension over the samples \[N\].
    pub min_hoist_tension: T,
    /// Smallest actual tagline tension over the samples \[N\].
    pub min_tension: T,
    /// Largest actual tagline tension over the samples \[N\].
    pub max_tension: T,
    /// Integrator counters.
    pub stats: Stats,
}

/// The running tally of a report, one [`Sample`] at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Tally<T: Scalar> {
    saturated: u64,
    /// Commands limited by the hoist floor, and those for which it was out of reach.
    #[cfg_attr(feature = "serde", serde(default))]
    floor: (u64, u64),
    hoist: RangeMeter<T>,
    tensions: RangeMeter<T>,
}

impl<T: Scalar> Tally<T> {
    pub(super) fn new() -> Self {
        Self {
            saturated: 0,
            floor: (0, 0),
            hoist: RangeMeter::new(),
            tensions: RangeMeter::new(),
        }
    }

    /// Counts what limited a law's command (once per command).
    pub(super) fn command_limit(&mut self, limit: CommandLimit) {
        if limit.gave_up_for_floor() {
            self.floor.0 += 1;
        }
        if limit == CommandLimit::FloorOutOfReach {
            self.floor.1 += 1;
        }
    }

    pub(super) fn record(&mut self, sample: &Sample<T>, bounds: &TensionBounds<T>) {
        if bounds.is_saturated(&sample.commands) {
            self.saturated += 1;
        }
        self.hoist.push(sample.hoist_tension);
        for &x in &sample.tensions {
            self.tensions.push(x);
        }
    }

    /// The report at the end of a run (at least one sample was recorded).
    pub(super) fn finish(
        &self,
        stop: StopReason<T>,
        t_end: T,
        events: &EventCounter<T>,
        stats: Stats,
    ) -> SimReport<T> {
        let none = T::zero() / T::zero();
        SimReport {
            stop,
            t_end,
            saturated_samples: self.saturated,
            floor_limited_samples: self.floor.0,
            floor_out_of_reach_samples: self.floor.1,
            speed_limit_events: events.speed,
            first_speed_event: events.first,
            slack_events: events.slack,
            snap_events: events.snaps,
            first_snap: events.first_snap,
            max_snap_tension: events.snap_peak,
            min_hoist_tension: self.hoist.min().unwrap_or(none),
            min_tension: self.tensions.min().unwrap_or(none),
            max_tension: self.tensions.max().unwrap_or(none),
            stats,
        }
    }
}

/// A failed run (not an event: those end the run normally with a [`StopReason`]).
///
/// # Example
/// ```
/// use ttas::simulation::SimError;
/// let e = SimError::Param(ttas::ParamError::NotFinite { field: "theta", value: f64::NAN });
/// assert!(e.to_string().contains("theta"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An invalid setting or initial state.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The model could not be evaluated at a sample instant.
    #[error(transparent)]
    Model(#[from] SwingError),
    /// The integrator failed.
    #[error("integrator: {0}")]
    Ode(OdeError<SwingError>),
    /// A law with memory was asked to be evaluated continuously
    /// ([`crate::control::TensionLaw::memoryless_command`] is `None`).
    #[error("law `{law}` keeps state between samples: it cannot be evaluated continuously")]
    NotMemoryless {
        /// The law's name.
        law: &'static str,
    },
    /// A combination of settings the loop does not run, named: a continuous law with a sensor
    /// suite or a loop latency (a law evaluated inside the right-hand side reads the true state
    /// at every instant), or a plant stepped without a law in the continuous mode.
    #[error("the closed loop does not run `{setting}` with {with}")]
    Unsupported {
        /// The setting refused (`sensing`, `loop_latency`, `law_evaluation`).
        setting: &'static str,
        /// What it conflicts with.
        with: &'static str,
    },
    /// A saved run state that does not fit the plant it is restored into
    /// ([`Plant::restore_state`](super::Plant::restore_state)): saved by a plant of another
    /// configuration, crane or kind of ship source, or holding what no plant of this
    /// configuration holds.
    #[error("the plant state cannot be restored into this plant: {what}")]
    State {
        /// Why.
        what: &'static str,
    },
    /// A controller interval spent its work budget
    /// ([`SimConfig::with_work_budget`](super::SimConfig::with_work_budget)): the integrator
    /// made `evaluations` evaluations (of the right-hand side, and of the event functions
    /// while locating crossings) on an interval of `simulated` seconds without finishing it,
    /// against a limit of `limit` (the budget's share of the interval plus
    /// [`SimConfig::WORK_ALLOWANCE`](super::SimConfig::WORK_ALLOWANCE)). As after any
    /// integrator failure, a plant should then be reset.
    #[error(
        "work budget `work_budget` spent at t = {} s: {evaluations} evaluations on an interval of {} s (limit {limit})",
        Readable(*.t),
        Readable(*.simulated)
    )]
    WorkBudget {
        /// Time reached \[s\].
        t: f64,
        /// Evaluations spent on the interval.
        evaluations: u64,
        /// Simulated span of the interval \[s\].
        simulated: f64,
        /// The interval's limit.
        limit: u64,
    },
}

impl From<OdeError<SwingError>> for SimError {
    fn from(e: OdeError<SwingError>) -> Self {
        SimError::Ode(e)
    }
}
