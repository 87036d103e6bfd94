//! Linear (Airy) dispersion: the wavenumber `k` of a wave of angular frequency `ω` on water of
//! depth `h` (DNV-RP-C205 §3.2.2.4).
//!
//! ```text
//! ω² = g k tanh(k h)
//! deep water  (k h → ∞):  k = ω² / g
//! shallow     (k h → 0):  k = ω / √(g h)
//! ```
//!
//! Solved for `x = k h` from `x tanh x = y`, `y = ω² h / g`, by Newton's method started from
//! Eckart's approximation `x₀ = y / √(tanh y)` (within 5 % everywhere), to machine precision
//! (≤ 4 ε relative step, ε the type's epsilon; 1e-15 in f64).

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

use super::special::not_positive;

/// Standard gravity used by default in this module, 9.81 m/s² (DNV-RP-C205 and the sample RAO
/// table use it).
pub const G_STANDARD: f64 = 9.81;

/// Wavenumber `k` [rad/m] for angular frequency `omega` [rad/s] at depth `depth` \[m\]
/// (`f64::INFINITY` for deep water) and gravity `g` [m/s²].
///
/// # Errors
/// [`ParamError`] if `omega` is not in `[0,` [`MAX_OMEGA`](super::MAX_OMEGA)`]` rad/s, `depth`
/// is not > 0 (infinity is accepted), or `g` is not in `[1e-3, 1e3]` m/s² (every planetary
/// surface gravity and scale-model value lies inside; the bound keeps `ω²/g` finite in `f32`).
/// Every `Ok` is finite: very shallow water (`ω² h / g` below √ε) uses the series
/// `k = ω/√(g h) · (1 + y/6)`, `y = ω² h / g`, which also avoids the underflow of `ω²`.
///
/// # Example
/// ```
/// use approx::assert_relative_eq;
/// use ttas::waves::wavenumber;
/// // 10 s wave in deep water: k = ω²/g
/// let w = 2.0 * core::f64::consts::PI / 10.0;
/// assert_relative_eq!(wavenumber(w, f64::INFINITY, 9.81)?, w * w / 9.81, max_relative = 1e-15);
/// // ... and at 20 m depth it is shorter (larger k)
/// assert!(wavenumber(w, 20.0, 9.81)? > w * w / 9.81);
/// # Ok::<(), ttas::ParamError>(())
/// ```
pub fn wavenumber<T: Scalar>(omega: T, depth: T, g: T) -> Result<T, ParamError> {
    check::in_range("omega", omega, 0.0, super::MAX_OMEGA)?;
    check::in_range("g", g, 1.0e-3, 1.0e3)?;
    if not_positive(depth) {
        return Err(ParamError::NotPositive {
            field: "depth",
            value: crate::scalar::to_f64(depth),
        });
    }
    if omega == T::zero() {
        return Ok(T::zero());
    }
    if !depth.is_finite() {
        return Ok(omega * omega / g);
    }
    let y = omega * omega * depth / g;
    if !y.is_finite() {
        return Ok(omega * omega / g);
    }
    // Shallow-water series of x tanh x = y: x = √y (1 + y/6 + O(y²)); relative error below
    // y² ≤ ε for y ≤ √ε. Written as ω/√(g h) so that an underflowing ω² (ω < 1e-154 in f64,
    // 1e-19 in f32) or g h cannot give 0/0.
    if y <= T::default_epsilon().sqrt() {
        let gh = g * depth;
        let k0 = if gh.is_finite() && gh > T::zero() {
            omega / gh.sqrt()
        } else {
            omega / g.sqrt() / depth.sqrt()
        };
        let k = k0 * (T::one() + y / lit::<T>(6.0));
        if !k.is_finite() {
            return Err(ParamError::OutOfRange {
                field: "depth",
                value: crate::scalar::to_f64(depth),
                min: 0.0,
                max: f64::INFINITY,
            });
        }
        return Ok(k);
    }
    let mut x = y / y.tanh().sqrt();
    let tol = T::default_epsilon() * lit::<T>(4.0);
    for _ in 0..60 {
        let th = x.tanh();
        let f = x * th - y;
        let fp = th + x * (T::one() - th * th);
        let dx = f / fp;
        x -= dx;
        if dx.abs() <= tol * x.abs() {
            break;
        }
    }
    Ok(x / depth)
}

/// Deep-water wavenumber `k = ω²/g` [rad/m].
///
/// # Errors
/// [`ParamError`] as [`wavenumber`]: `omega` in `[0,` [`MAX_OMEGA`](super::MAX_OMEGA)`]`
/// rad/s and `g` in `[1e-3, 1e3]` m/s², which keeps `ω²/g` finite in `f32` and `f64`.
///
/// # Example
/// ```
/// assert_eq!(ttas::waves::wavenumber_deep(1.0_f64, 9.81)?, 1.0 / 9.81);
/// assert!(ttas::waves::wavenumber_deep(1e170_f64, 9.81).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
pub fn wavenumber_deep<T: Scalar>(omega: T, g: T) -> Result<T, ParamError> {
    check::in_range("omega", omega, 0.0, super::MAX_OMEGA)?;
    check::in_range("g", g, 1.0e-3, 1.0e3)?;
    Ok(omega * omega / g)
}

/// Shallow-water wavenumber `k = ω/√(g h)` [rad/m] (the `k h → 0` limit).
///
/// # Errors
/// [`ParamError`] for `omega` or `g` outside the ranges of [`wavenumber`], or a `depth` that
/// is not a finite positive number, or so small that `k` is not finite in `T`.
///
/// # Example
/// ```
/// assert_eq!(ttas::waves::wavenumber_shallow(1.0_f64, 1.0, 4.0)?, 0.5);
/// assert!(ttas::waves::wavenumber_shallow(1.0_f64, 0.0, 9.81).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
pub fn wavenumber_shallow<T: Scalar>(omega: T, depth: T, g: T) -> Result<T, ParamError> {
    check::in_range("omega", omega, 0.0, super::MAX_OMEGA)?;
    check::in_range("g", g, 1.0e-3, 1.0e3)?;
    check::positive("depth", depth)?;
    let gh = g * depth;
    // √g·√h where g·h underflows (h below 1e-305 in f64): no 0 in the denominator.
    let k = if gh > T::zero() {
        omega / gh.sqrt()
    } else {
        omega / g.sqrt() / depth.sqrt()
    };
    // With ω ≤ 1e3 and g ≥ 1e-3, k ≤ 1e3/√(1e-3·h_min) is finite in f32 and f64 even at the
    // smallest subnormal depth; the check keeps the promise for any `Scalar`.
    if k.is_finite() {
        Ok(k)
    } else {
        Err(ParamError::OutOfRange {
            field: "depth",
            value: crate::scalar::to_f64(depth),
            min: 0.0,
            max: f64::INFINITY,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn residual_is_tiny_across_depths() {
        for &h in &[1e-6, 1e-3, 0.1, 1.0, 6.0, 50.0, 1e3, 1e6] {
            for &w in &[0.01, 0.1, 0.5, 1.0, 2.0, 10.0] {
                let k: f64 = wavenumber(w, h, 9.81).unwrap();
                let r = 9.81 * k * (k * h).tanh();
                assert!((r / (w * w) - 1.0).abs() < 1e-14, "h = {h}, w = {w}");
            }
        }
        assert!(wavenumber(-1.0, 1.0, 9.81).is_err());
        assert!(wavenumber(1.0, 0.0, 9.81).is_err());
        assert!(wavenumber(1.0, f64::NAN, 9.81).is_err());
        assert_eq!(wavenumber(0.0_f64, 1.0, 9.81).unwrap().to_bits(), 0);
    }

    /// The two limits: a finite value or a `ParamError` over magnitudes 1e-300 … 1e300 of
    /// every argument, in f32 and f64.
    #[test]
    fn limits_are_finite_or_refused() {
        let mags: Vec<f64> = (-30..=30).map(|e| 10f64.powi(10 * e)).collect();
        for &w in &mags {
            for &g in &mags {
                if let Ok(k) = wavenumber_deep(w, g) {
                    assert!(k.is_finite() && k >= 0.0, "deep({w}, {g}) = {k}");
                }
                if let Ok(k) = wavenumber_deep(w as f32, g as f32) {
                    assert!(k.is_finite(), "deep f32({w}, {g}) = {k}");
                }
                for &h in &mags {
                    if let Ok(k) = wavenumber_shallow(w, h, g) {
                        assert!(k.is_finite() && k >= 0.0, "shallow({w}, {h}, {g}) = {k}");
                    }
                    if let Ok(k) = wavenumber_shallow(w as f32, h as f32, g as f32) {
                        assert!(k.is_finite(), "shallow f32({w}, {h}, {g}) = {k}");
                    }
                }
            }
        }
        assert!(wavenumber_deep(1e170_f64, 9.81).is_err());
        assert!(wavenumber_shallow(1.0_f64, 1e-320, 9.81).is_ok());
    }
}
