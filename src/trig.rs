//! Fast `(sin x, cos x)` for the hot paths: one range reduction shared by both results, inlined.
//!
//! Every time step of the crate evaluates five or six angle pairs (the ship's roll and pitch,
//! the sine law's phase `ωt`, the rope angles θ and ψ); with the platform's `sin` and `cos`
//! called separately they were a third of the swing RHS. [`sin_cos`] computes both from one
//! reduction with the fdlibm (Sun Microsystems, 1993; as in musl and the `libm` crate) kernels,
//! inlined at the call site:
//!
//! ```text
//! |x| ≤ π/4:            sin x = x + x³ (S1 + z (S2 + … + z⁴ S6)),  z = x²
//!                        cos x = 1 − z/2 + z² (C1 + … + z⁵ C6)     (with fdlibm's exact-rounding
//!                                                                   correction terms)
//! π/4 < |x| < 2²⁰·π/2:  n = rint(x·2/π),  x = n·π/2 + (y0 + y1)   (π/2 in three 33-bit pieces,
//!                        Cody–Waite, as fdlibm's medium reduction), then the kernels at y0 + y1
//!                        and the quadrant n mod 4
//! otherwise:            the platform's `sin_cos` (std or `libm`)
//! ```
//!
//! Accuracy: the kernels' error is below 1 ulp; the results are *bit-identical* to the `libm`
//! crate's `sincos` for `|x| < 2²⁰·π/2` (checked in `tests/it/trig.rs` over 10⁶ arguments). `f32`
//! arguments are evaluated in `f64` and rounded once (≤ 0.5 ulp + 2⁻²⁹ relative). Other
//! [`Scalar`] types use their own `sin_cos`. No `unsafe`: the type is dispatched through
//! [`core::any::Any`], which the compiler folds away after monomorphisation.
//!
//! Speed (`cargo bench --bench kinematics -- trig`): see `docs/benchmarks.md`.

// fdlibm's published decimal coefficients (more digits than a double holds): each rounds to
// the exact kernel constant; the bit-identity test against `libm` in tests/it/trig.rs would catch
// a wrong digit.
#![allow(clippy::excessive_precision)]

use core::any::Any;

use crate::scalar::Scalar;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// 2/π.
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// π/2 in pieces: the first 33 bits, the rest, …
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;
/// 1.5·2⁵²: adding and subtracting it rounds to an integer (round to nearest).
const TO_INT: f64 = 1.5 / f64::EPSILON;

/// High word of |x| below which the kernels apply directly (|x| ≲ π/4).
const HI_PIO4: u32 = 0x3fe9_21fb;
/// High word of |x| below which `sin x = x`, `cos x = 1` (|x| < 2⁻²⁷·√2).
const HI_TINY: u32 = 0x3e46_a09e;
/// High word of |x| from which the medium reduction is not used (|x| ≥ 2²⁰·π/2).
const HI_MEDIUM: u32 = 0x4139_21fb;

#[inline(always)]
fn k_sin(x: f64, y: f64, tail: bool) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if tail {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    } else {
        x + v * (S1 + z * r)
    }
}

#[inline(always)]
fn k_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[inline(always)]
fn high_word(x: f64) -> u32 {
    ((x.to_bits() >> 32) as u32) & 0x7fff_ffff
}

#[inline(always)]
fn exponent(x: f64) -> i32 {
    ((x.to_bits() >> 52) & 0x7ff) as i32
}

/// Cody–Waite reduction `x = n·π/2 + y0 + y1` for `π/4 < |x| < 2²⁰·π/2`.
#[inline(always)]
fn reduce_medium(x: f64, hi: u32) -> (i32, f64, f64) {
    let f_n = (x * INV_PIO2 + TO_INT) - TO_INT;
    // |f_n| < 2²⁰ + 1 by the caller's range: the cast is exact.
    let n = f_n as i32;
    let mut r = x - f_n * PIO2_1;
    let mut w = f_n * PIO2_1T;
    let mut y0 = r - w;
    let ex = (hi >> 20) as i32;
    if ex - exponent(y0) > 16 {
        // Cancellation: a second piece of π/2 (good to 118 bits).
        let t = r;
        w = f_n * PIO2_2;
        r = t - w;
        w = f_n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // … and a third (151 bits: every double below 2²⁰·π/2).
            let t = r;
            w = f_n * PIO2_3;
            r = t - w;
            w = f_n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// `(sin x, cos x)` in `f64`; `None` where the platform function is to be used
/// (`|x| ≥ 2²⁰·π/2`, infinities, NaN).
#[inline(always)]
fn sin_cos_f64(x: f64) -> Option<(f64, f64)> {
    let hi = high_word(x);
    if hi <= HI_PIO4 {
        if hi < HI_TINY {
            return Some((x, 1.0));
        }
        return Some((k_sin(x, 0.0, false), k_cos(x, 0.0)));
    }
    if hi >= HI_MEDIUM {
        return None;
    }
    let (n, y0, y1) = reduce_medium(x, hi);
    let (s, c) = (k_sin(y0, y1, true), k_cos(y0, y1));
    Some(match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    })
}

/// `(sin x, cos x)`: the fast shared-reduction path for `f64` and `f32` (see the
/// [module docs](self)), the type's own `sin_cos` otherwise and for huge or non-finite `x`.
///
/// # Example
/// ```
/// let (s, c) = ttas::trig::sin_cos(0.3_f64);
/// assert!((s - 0.3_f64.sin()).abs() <= f64::EPSILON && (c - 0.3_f64.cos()).abs() <= f64::EPSILON);
/// let (s, c) = ttas::trig::sin_cos(100.0_f32);
/// assert!((s - 100f32.sin()).abs() <= f32::EPSILON && (c - 100f32.cos()).abs() <= f32::EPSILON);
/// assert!(ttas::trig::sin_cos(f64::NAN).0.is_nan());
/// ```
#[inline(always)]
#[must_use]
pub fn sin_cos<T: Scalar>(x: T) -> (T, T) {
    let any = &x as &dyn Any;
    if let Some(&v) = any.downcast_ref::<f64>() {
        if let Some((s, c)) = sin_cos_f64(v) {
            return (nalgebra::convert(s), nalgebra::convert(c));
        }
    } else if let Some(&v) = any.downcast_ref::<f32>()
        && let Some((s, c)) = sin_cos_f64(f64::from(v))
    {
        // One rounding of the f64 result (the `as` cast rounds to nearest).
        return (nalgebra::convert(s as f32), nalgebra::convert(c as f32));
    }
    x.sin_cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial kernels against the platform at a few points (1 ulp: both are
    /// faithfully rounded); the full comparison is in `tests/it/trig.rs`.
    #[test]
    fn kernels_match_platform() {
        for x in [0.1_f64, -0.5, 0.78, 1.0, 2.5, -3.0, 100.0, 1e5] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= f64::EPSILON * x.sin().abs().max(1e-300),
                "{x}"
            );
            assert!(
                (c - x.cos()).abs() <= f64::EPSILON * x.cos().abs().max(1e-300),
                "{x}"
            );
        }
    }

    #[test]
    fn special_values() {
        assert_eq!(sin_cos(0.0_f64), (0.0, 1.0));
        assert!(sin_cos(-0.0_f64).0.is_sign_negative());
        assert!(sin_cos(f64::INFINITY).0.is_nan());
        assert!(sin_cos(f32::NAN).1.is_nan());
        let (s, c) = sin_cos(1e300_f64);
        assert_eq!((s, c), (1e300_f64.sin(), 1e300_f64.cos()));
    }
}
