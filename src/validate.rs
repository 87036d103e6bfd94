//! Parameter validation: [`ParamError`] and the field checks every validating constructor uses.
//!
//! This module is the bottom of the crate: it imports nothing of the crate but the scalar
//! helpers ([`Scalar`](crate::Scalar) and its conversions), so every other module can use it
//! without an import running in a circle. The crate-wide
//! [`crate::Error`] sits at the top (`error.rs`) and wraps the domain errors.

/// An invalid parameter: the field that was rejected and its value.
///
/// Returned by every validating constructor of the crate.
///
/// # Example
/// ```
/// use ttas::{crane::CraneGeometry, ParamError};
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
    /// The value must be strictly greater than `min` (an open lower bound, e.g. a mass error
    /// above −100 %).
    #[error("parameter `{field}` must be > {min}, got {value}")]
    NotAbove {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The exclusive lower bound.
        min: f64,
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

/// Validation helpers shared by the constructors of every module.
pub(crate) mod check {
    use super::ParamError;
    use crate::scalar::{lit, to_f64, Scalar};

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
    ///
    /// The comparison is made in `T` against `min`, `max` rounded to `T`, so that a bound given
    /// as an `f64` constant accepts the same constant in `T` (`f32::consts::FRAC_PI_2` rounds
    /// *up* from the `f64` value and was wrongly rejected by a comparison in `f64`).
    pub(crate) fn in_range<T: Scalar>(
        field: &'static str,
        x: T,
        min: f64,
        max: f64,
    ) -> Result<T, ParamError> {
        let v = to_f64(finite(field, x)?);
        if x >= lit::<T>(min) && x <= lit::<T>(max) {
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

#[cfg(test)]
mod tests {
    use super::check::*;
    use super::*;

    #[test]
    fn validators_name_field_and_value() {
        assert_eq!(
            positive("m", 0.0_f64),
            Err(ParamError::NotPositive {
                field: "m",
                value: 0.0
            })
        );
        assert_eq!(
            non_negative("l", -1.0_f32),
            Err(ParamError::Negative {
                field: "l",
                value: -1.0
            })
        );
        assert!(matches!(
            finite("x", f64::NAN),
            Err(ParamError::NotFinite { field: "x", .. })
        ));
        assert!(matches!(
            positive("x", f32::INFINITY),
            Err(ParamError::NotFinite { field: "x", .. })
        ));
        assert_eq!(
            in_range("a", 2.0_f64, -1.0, 1.0),
            Err(ParamError::OutOfRange {
                field: "a",
                value: 2.0,
                min: -1.0,
                max: 1.0
            })
        );
        assert_eq!(non_negative("l", 0.0_f64), Ok(0.0));
        assert_eq!(
            non_negative("l", -0.0_f64).map(f64::is_sign_negative),
            Ok(true)
        );
    }

    /// Regression: `f32::consts::FRAC_PI_2` is the f64 value rounded *up*; a comparison in f64
    /// rejected it. The bounds are now rounded to `T` first.
    #[test]
    fn in_range_accepts_bound_constants_in_f32() {
        let h = core::f64::consts::FRAC_PI_2;
        assert!(in_range("a", core::f32::consts::FRAC_PI_2, -h, h).is_ok());
        assert!(in_range("a", -core::f32::consts::FRAC_PI_2, -h, h).is_ok());
        assert!(in_range("a", core::f64::consts::FRAC_PI_2, -h, h).is_ok());
        // The next f32 above is outside.
        let above = f32::from_bits(core::f32::consts::FRAC_PI_2.to_bits() + 1);
        assert!(in_range("a", above, -h, h).is_err());
    }
}
