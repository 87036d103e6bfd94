//! Error types.
//!
//! One enum per domain, each `Copy + PartialEq` with structured `f64` fields (so the float type
//! `T` does not leak into every `Result`), and the crate-wide [`Error`] that wraps them.
//! Domain enums that belong to one module live beside it ([`crate::ode::OdeError`],
//! [`crate::statics::StaticsError`], …) and are re-exported here through [`Error`].

/// An invalid parameter: the field that was rejected and its value.
///
/// Returned by every validating constructor of the crate.
///
/// # Example
/// ```
/// use ttas::{geometry::CraneGeometry, ParamError};
/// let err = CraneGeometry::<f64>::paper().with_l_o2d(-1.0).unwrap_err();
/// assert_eq!(err, ParamError::NotPositive { field: "l_o2d", value: -1.0 });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("parameter `{field}` must be finite, got {value}")]
    NotFinite {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must be strictly positive.
    #[error("parameter `{field}` must be > 0, got {value}")]
    NotPositive {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must be ≥ 0.
    #[error("parameter `{field}` must be >= 0, got {value}")]
    Negative {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value lies outside its physical range `[min, max]`.
    #[error("parameter `{field}` = {value} is outside [{min}, {max}]")]
    OutOfRange {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// Lower bound of the accepted range.
        min: f64,
        /// Upper bound of the accepted range.
        max: f64,
    },
    /// Two parameters are inconsistent with each other (e.g. `t_min > t_max`).
    #[error("parameters `{field}` = {value} and `{other}` = {other_value} are inconsistent")]
    Inconsistent {
        /// Name of the first field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Name of the second field.
        other: &'static str,
        /// Its value.
        other_value: f64,
    },
}

/// Errors of the kinematics: geometry that makes a quantity undefined.
///
/// # Example
/// ```
/// use ttas::{frames::PointMotion, tagline::tagline, KinematicsError};
/// let p = PointMotion::<f64>::at_rest(nalgebra::Vector3::new(1.0, 0.0, 0.0));
/// assert!(matches!(tagline(&p, &p), Err(KinematicsError::ZeroLength { .. })));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A tagline (or rope) is shorter than the smallest length its direction is defined for.
    #[error("line length {length} m is below the minimum {min} m (payload at an exit point)")]
    ZeroLength {
        /// The length found [m].
        length: f64,
        /// The smallest accepted length [m].
        min: f64,
    },
    /// An input was NaN or infinite.
    #[error("non-finite input `{field}`")]
    NonFinite {
        /// Which input.
        field: &'static str,
    },
}

/// Validation helpers shared by the constructors of every module.
pub(crate) mod check {
    use super::ParamError;
    use crate::{to_f64, Scalar};

    /// `Ok(x)` if finite.
    pub(crate) fn finite<T: Scalar>(field: &'static str, x: T) -> Result<T, ParamError> {
        let v = to_f64(x);
        if v.is_finite() {
            Ok(x)
        } else {
            Err(ParamError::NotFinite { field, value: v })
        }
    }

    /// `Ok(x)` if finite and > 0.
    pub(crate) fn positive<T: Scalar>(field: &'static str, x: T) -> Result<T, ParamError> {
        let v = to_f64(finite(field, x)?);
        if v > 0.0 {
            Ok(x)
        } else {
            Err(ParamError::NotPositive { field, value: v })
        }
    }

    /// `Ok(x)` if finite and ≥ 0.
    pub(crate) fn non_negative<T: Scalar>(field: &'static str, x: T) -> Result<T, ParamError> {
        let v = to_f64(finite(field, x)?);
        if v >= 0.0 {
            Ok(x)
        } else {
            Err(ParamError::Negative { field, value: v })
        }
    }

    /// `Ok(x)` if finite and within `[min, max]`.
    pub(crate) fn in_range<T: Scalar>(
        field: &'static str,
        x: T,
        min: f64,
        max: f64,
    ) -> Result<T, ParamError> {
        let v = to_f64(finite(field, x)?);
        if (min..=max).contains(&v) {
            Ok(x)
        } else {
            Err(ParamError::OutOfRange {
                field,
                value: v,
                min,
                max,
            })
        }
    }
}

/// The crate-wide error: one variant per domain.
///
/// # Example
/// ```
/// use ttas::{Error, ParamError};
/// let e: Error = ParamError::NotFinite { field: "mass", value: f64::NAN }.into();
/// assert!(matches!(e, Error::Param(_)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An invalid parameter.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Undefined kinematics (zero-length line, non-finite input).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// Sea-state, RAO-table or vessel-motion error.
    #[error(transparent)]
    Wave(#[from] crate::waves::WaveError),
}
