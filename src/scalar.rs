//! The one float bound of the crate.
//!
//! Every generic item of `ttas` is generic over `T: Scalar`. [`Scalar`] is nalgebra's
//! [`RealField`](nalgebra::RealField) plus `Copy`, so `f32` and `f64` both qualify and arithmetic
//! on fixed-size nalgebra types needs no `.clone()`. Do not add `num_traits::Float` next to it in a
//! bound: both traits define `sin`, and method calls become ambiguous.
//!
//! Literals are converted once with [`lit`], never inside a hot loop where avoidable.

/// The float bound used by every generic item of the crate: `nalgebra::RealField + Copy`.
///
/// Implemented automatically for `f32` and `f64`.
///
/// # Example
/// ```
/// use ttas::{lit, Scalar};
/// fn half<T: Scalar>(x: T) -> T { x * lit::<T>(0.5) }
/// assert_eq!(half(3.0_f64), 1.5);
/// assert_eq!(half(3.0_f32), 1.5);
/// ```
pub trait Scalar: nalgebra::RealField + Copy {}

impl<T: nalgebra::RealField + Copy> Scalar for T {}

/// Converts an `f64` literal to `T` (rounding to nearest for `f32`).
///
/// # Example
/// ```
/// let x: f32 = ttas::lit(0.1);
/// assert_eq!(x, 0.1_f32);
/// ```
#[inline(always)]
#[must_use]
pub fn lit<T: Scalar>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Converts a `T` to `f64` (exact for `f32` and `f64`), used for error reports.
///
/// # Example
/// ```
/// assert_eq!(ttas::to_f64(0.5_f32), 0.5);
/// ```
#[inline]
#[must_use]
pub fn to_f64<T: Scalar>(x: T) -> f64 {
    // `RealField` has no direct `to_f64`; go through `SubsetOf` (exact for f32/f64).
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}
