//! Estimation: what the tension laws need but no sensor gives.
//!
//! - [`position_fix`] — the payload's position, and the rope angles `θ, ψ`, from the four
//!   line lengths (hoist rope from D, taglines from F, N, S): weighted Gauss–Newton least
//!   squares on four range equations, with the covariance `(JᵀR⁻¹J)⁻¹`; and the swing rates
//!   from the four line speeds at the fix;
//! - [`jib_head`] — the jib head's acceleration from the MRU's accelerometer: a two-state
//!   Kalman filter per axis, carried forward to each instant it is used at;
//! - [`tension`] — the tagline tensions from the commands (through the winch lag) and the load
//!   cells: a scalar Kalman filter per line, run by the loop's sensing pipeline;
//! - [`kalman`] — the rates `θ̇, ψ̇`: an extended Kalman filter on the swing state with the
//!   swing equations of [`crate::swing`] driven by a known specific force, with prediction
//!   across a known latency;
//! - [`load_attitude`] — a rigid load's attitude, gyro bias and angular velocity from a
//!   load-mounted IMU and the tagline lengths: a multiplicative error-state EKF on the
//!   quaternion, coasting on the gyro and the encoders when the heading reference drops out;
//! - [`mass`] — the payload mass online from the hoist load cell: recursive least squares
//!   with forgetting on the exact hoist-tension relation;
//! - [`bias`] — the observable sensor biases online: the constant offset of the fix's rope
//!   angles (MRU attitude bias, encoder offsets) as two states augmenting the swing EKF;
//! - [`observability`] — which sensor biases the suite's redundancy determines along a run:
//!   the rank of the prior-scaled observability Gramian and each bias's posterior σ;
//! - [`Estimator`] — the three wired to [`crate::sensors::Readings`]: one
//!   `update(&readings)` per control tick gives an [`Estimate`] (and a
//!   [`crate::control::Measurement`] for the laws).
//!
//! All fixed-size (nalgebra `SMatrix`), no allocation, `no_std`.

// `!(x > 0)` is deliberate throughout: it is true for NaN, which `x <= 0` is not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod bias;
mod estimator;
pub mod jib_head;
pub mod kalman;
pub mod load_attitude;
pub mod mass;
pub mod observability;
pub mod position_fix;
pub mod tension;

use crate::validate::Readable;

pub use bias::{AngleOffset, BiasSettings};
pub use estimator::{Estimate, Estimator, EstimatorSettings, DEFAULT_INPUT_NOISE};
pub use jib_head::JibHeadFilter;
pub use kalman::{Innovation, SwingFilter, SwingInput};
pub use load_attitude::{
    line_length_jacobian, AttitudeFlags, LineLengths, LoadAttitudeEstimate, LoadAttitudeFilter,
    LoadAttitudeInput, LoadAttitudeSettings,
};
pub use mass::{mass_regressor, MassEstimator};
pub use position_fix::{PositionFix, PositionFixer, RateFix};
pub use tension::TensionObserver;

/// Why an estimate could not be formed. The estimator's state is unchanged when one is
/// returned.
///
/// # Example
/// ```
/// use ttas::estimation::EstimationError;
/// let e = EstimationError::NonFinite { field: "lengths" };
/// assert!(e.to_string().contains("lengths"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EstimationError {
    /// An input was NaN or infinite (or flagged invalid by its sensor).
    #[error("non-finite or invalid input `{field}`")]
    NonFinite {
        /// Which input.
        field: &'static str,
    },
    /// The geometry does not determine the quantity: lines of (near) zero length, or a
    /// normal matrix with reciprocal condition number `rcond` below the threshold.
    #[error("degenerate geometry (reciprocal condition {})", Readable(*.rcond))]
    Degenerate {
        /// Smallest over largest eigenvalue of the normal matrix (0 for a zero-length line).
        rcond: f64,
    },
    /// The rope angles are at the coordinate singularity `|cos ψ|` below its threshold.
    #[error("θ/ψ coordinates singular (cos ψ = {})", Readable(*.cos_psi))]
    Singular {
        /// `cos ψ` found.
        cos_psi: f64,
    },
    /// A result overflowed or lost positive definiteness (absurd inputs).
    #[error("`{quantity}` is not finite or not positive definite")]
    Diverged {
        /// Which result.
        quantity: &'static str,
    },
    /// A reading the estimator needs has not arrived yet.
    #[error("no reading from `{sensor}` yet")]
    Missing {
        /// Which sensor.
        sensor: &'static str,
    },
    /// Time went backwards (or did not advance) between updates.
    #[error("time step {} s is negative or not finite", Readable(*.dt))]
    Time {
        /// The step found.
        dt: f64,
    },
}
