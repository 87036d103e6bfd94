//! Parameter validation: [`ParamError`], the field checks every validating constructor uses,
//! the crate's valid time range ([`MAX_TIME`]) and the notation its messages print numbers in
//! ([`Readable`]).
//!
//! # Time range
//! Every time-dependent evaluator of the crate (ship motion sources, sea elevations, hoist
//! profiles) is exact for `|t| ≤ MAX_TIME` = 1e10 s (317 years: Unix time stamps fit) and
//! returns a finite value at every finite `t`: beyond the range, the value at `t` clamped to
//! `±MAX_TIME` (documented per evaluator; a source that is exact at every finite `t`, such as
//! the sine excitation's reduced phase, says so). NaN and ±∞ propagate.
//!
//! This module is the bottom of the crate: it imports nothing of the crate but the scalar
//! helpers ([`Scalar`](crate::Scalar) and its conversions), so every other module can use it
//! without an import running in a circle. The crate-wide
//! [`crate::Error`] sits at the top (`error.rs`) and wraps the domain errors.

/// Largest `|t|` \[s\] at which the crate's time-dependent evaluators are exact: 1e10 s (see
/// the [module docs](self)). Also the largest time stamp of a recorded ship motion.
pub const MAX_TIME: f64 = 1e10;

/// Largest position coordinate \[m\] at which the crate's position-dependent evaluators (the
/// sea elevation at a point) are exact, and the bound of a ship translation
/// ([`ShipMotion::validate`](crate::ship::ShipMotion::validate)): 1e7 m, a quarter of the
/// Earth's circumference. Beyond it, the value at the clamped position.
pub const MAX_POSITION: f64 = 1e7;

/// A number as the crate's messages print it: the shortest round-trip decimal for magnitudes
/// in `[1e-4, 1e6)` (and zero, NaN, ±∞), scientific notation otherwise (`1e300`, `2.5e-9`),
/// so no message carries a 300-digit number.
///
/// # Example
/// ```
/// use ttas::validate::Readable;
/// assert_eq!(Readable(0.25).to_string(), "0.25");
/// assert_eq!(Readable(-1e300).to_string(), "-1e300");
/// assert_eq!(Readable(1.5e-13).to_string(), "1.5e-13");
/// assert_eq!(Readable(123456.5).to_string(), "123456.5");
/// assert_eq!(Readable(f64::MAX).to_string(), "1.7976931348623157e308");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readable(pub f64);

impl Readable {
    /// Magnitudes in `[MIN_PLAIN, MAX_PLAIN)` are printed in positional notation.
    pub const MIN_PLAIN: f64 = 1e-4;
    /// See [`Readable::MIN_PLAIN`].
    pub const MAX_PLAIN: f64 = 1e6;
}

impl core::fmt::Display for Readable {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let x = self.0;
        let a = x.abs();
        if a == 0.0 || !a.is_finite() || (Self::MIN_PLAIN..Self::MAX_PLAIN).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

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
    #[error("parameter `{field}` must be finite, got {}", Readable(*.value))]
    NotFinite {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must be strictly positive.
    #[error("parameter `{field}` must be > 0, got {}", Readable(*.value))]
    NotPositive {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must be ≥ 0.
    #[error("parameter `{field}` must be >= 0, got {}", Readable(*.value))]
    Negative {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must be strictly greater than `min` (an open lower bound, e.g. a mass error
    /// above −100 %).
    #[error("parameter `{field}` must be > {}, got {}", Readable(*.min), Readable(*.value))]
    NotAbove {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The exclusive lower bound.
        min: f64,
    },
    /// The value lies outside its physical range `[min, max]`.
    #[error(
        "parameter `{field}` = {} is outside [{}, {}]",
        Readable(*.value), Readable(*.min), Readable(*.max)
    )]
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
    #[error(
        "parameters `{field}` = {} and `{other}` = {} are inconsistent",
        Readable(*.value), Readable(*.other_value)
    )]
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

    /// `t` clamped to `[−MAX_TIME, MAX_TIME]` (the crate's valid time range, see the
    /// [module docs](super)); NaN passes through unchanged.
    #[inline(always)]
    pub(crate) fn clamp_time<T: Scalar>(t: T) -> T {
        let hi = lit::<T>(super::MAX_TIME);
        if t > hi {
            hi
        } else if t < -hi {
            -hi
        } else {
            t
        }
    }

    /// `x` clamped to `[−MAX_POSITION, MAX_POSITION]`; NaN passes through unchanged.
    #[inline(always)]
    // Used by the sea elevation at a point (`std`: the heap-backed sea).
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    pub(crate) fn clamp_position<T: Scalar>(x: T) -> T {
        let hi = lit::<T>(super::MAX_POSITION);
        if x > hi {
            hi
        } else if x < -hi {
            -hi
        } else {
            x
        }
    }

    /// `Ok(x)` if finite and `|x| ≤ max`.
    pub(crate) fn magnitude<T: Scalar>(
        field: &'static str,
        x: T,
        max: f64,
    ) -> Result<T, ParamError> {
        in_range(field, x, -max, max)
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

    /// Regression: a huge or tiny value printed 300 digits in positional notation; messages
    /// now print it in scientific notation (`Readable`), ordinary values as before.
    #[test]
    fn messages_print_extreme_numbers_readably() {
        let e = ParamError::OutOfRange {
            field: "rope_length",
            value: 1e300,
            min: 1e-3,
            max: 1e3,
        };
        assert_eq!(
            e.to_string(),
            "parameter `rope_length` = 1e300 is outside [0.001, 1000]"
        );
        let e = ParamError::NotPositive {
            field: "tau",
            value: -5e-324,
        };
        assert_eq!(e.to_string(), "parameter `tau` must be > 0, got -5e-324");
        let e = ParamError::NotFinite {
            field: "x",
            value: f64::NEG_INFINITY,
        };
        assert_eq!(e.to_string(), "parameter `x` must be finite, got -inf");
        for x in [f64::MAX, f64::MIN_POSITIVE, 1e-300, -1e200, 123.456, 0.0] {
            assert!(Readable(x).to_string().len() <= 24, "{x}");
            let back: f64 = Readable(x).to_string().parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits());
        }
    }

    #[test]
    fn clamp_time_keeps_the_range_and_nan() {
        assert_eq!(clamp_time(f64::MAX).to_bits(), MAX_TIME.to_bits());
        assert_eq!(clamp_time(-f32::MAX).to_bits(), (-1e10_f32).to_bits());
        assert_eq!(clamp_time(12.5_f64).to_bits(), 12.5_f64.to_bits());
        assert_eq!(
            clamp_position(-1e300_f64).to_bits(),
            (-MAX_POSITION).to_bits()
        );
        assert!(clamp_time(f64::NAN).is_nan());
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
