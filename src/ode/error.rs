//! Errors of the integrators and the driver.
//!
//! [`OdeError<E>`] is generic over the model's own error `E` (the `OdeSystem::Error` of the
//! system being integrated); every other field is a plain `f64` so the float type `T` does not
//! leak into `Result` types. When an integration fails, the caller's state is left at the last
//! accepted step (the error's `t`), so it can be inspected or the run resumed.

use crate::validate::{ParamError, Readable};

/// An integration failure: where it happened (`t` \[s\], `h` \[s\]) and why.
///
/// `Copy` and `PartialEq` whenever the model error `E` is.
///
/// # Example
/// ```
/// use ttas::ode::OdeError;
/// let e: OdeError<()> = OdeError::StepSizeUnderflow { t: 1.0, h: 1e-17 };
/// assert_eq!(e.t(), Some(1.0));
/// assert!(format!("{e}").contains("underflow"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OdeError<E> {
    /// The model reported leaving its domain when evaluated at time `t`.
    #[error("model error at t = {} s: {error:?}", Readable(*.t))]
    Model {
        /// Time of the failing evaluation \[s\] (a trial stage time, not necessarily a step end).
        t: f64,
        /// The model's own error.
        error: E,
    },
    /// The step size fell below `h_min`, below the rounding of `t`, or the step was rejected
    /// `max_rejects` times in a row.
    #[error("step size underflow at t = {} s (h = {} s)", Readable(*.t), Readable(*.h))]
    StepSizeUnderflow {
        /// Time of the last accepted step \[s\].
        t: f64,
        /// The step size that was too small \[s\].
        h: f64,
    },
    /// The state or its derivative is NaN or infinite at an accepted point.
    #[error("non-finite state or derivative at t = {} s", Readable(*.t))]
    NonFinite {
        /// Time of the non-finite state \[s\].
        t: f64,
    },
    /// The driver took its maximum number of steps before reaching `t_end`.
    #[error("step limit reached at t = {} s after {steps} steps", Readable(*.t))]
    StepLimit {
        /// Time reached \[s\]; the caller's state holds the solution there.
        t: f64,
        /// Number of accepted steps taken in this call.
        steps: u64,
    },
    /// The call spent its work limit ([`Options::with_max_evaluations`](super::Options::with_max_evaluations)):
    /// right-hand-side evaluations plus event-function evaluations spent locating crossings.
    #[error(
        "work limit reached at t = {} s: {evaluations} evaluations (limit {limit})",
        Readable(*.t)
    )]
    WorkLimit {
        /// Time reached \[s\]; the caller's state holds the solution there.
        t: f64,
        /// Evaluations spent in this call.
        evaluations: u64,
        /// The call's limit.
        limit: u64,
    },
    /// An event function returned NaN or infinity.
    #[error("event function {index} is not finite at t = {} s", Readable(*.t))]
    EventNotFinite {
        /// Index of the event function in its set.
        index: usize,
        /// Time of the evaluation \[s\].
        t: f64,
    },
    /// Dense output was requested before any step was accepted (or after a failed step).
    #[error("no accepted step to interpolate on")]
    NoStep,
    /// An invalid argument (non-finite time, `t_end < t0`, unsorted sample times, …).
    #[error(transparent)]
    InvalidParam(#[from] ParamError),
}

impl<E> OdeError<E> {
    /// The time \[s\] the error refers to, when it has one.
    ///
    /// # Example
    /// ```
    /// use ttas::ode::OdeError;
    /// assert_eq!(OdeError::<()>::NonFinite { t: 2.5 }.t(), Some(2.5));
    /// assert_eq!(OdeError::<()>::NoStep.t(), None);
    /// ```
    #[must_use]
    pub fn t(&self) -> Option<f64> {
        match self {
            Self::Model { t, .. }
            | Self::StepSizeUnderflow { t, .. }
            | Self::NonFinite { t }
            | Self::StepLimit { t, .. }
            | Self::WorkLimit { t, .. }
            | Self::EventNotFinite { t, .. } => Some(*t),
            Self::NoStep | Self::InvalidParam(_) => None,
        }
    }
}
