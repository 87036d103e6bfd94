//! The fast `sin_cos` of `ttas::trig` against the `libm` crate (the same fdlibm algorithm,
//! compiled out of line) and against the platform's `sin`/`cos`.
//!
//! Tolerances: bit-identical to `libm::sincos` below 2²⁰·π/2 (same algorithm, same rounding);
//! within 1 ulp of the platform (both are faithfully rounded, < 1 ulp from the true value);
//! `f32` within 1 ulp of the f64 result rounded to f32.

use proptest::prelude::*;
use ttas::trig::sin_cos;

/// A portable deterministic generator for the exhaustive-ish sweeps (splitmix64).
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    let (ia, ib) = (a.to_bits() as i64, b.to_bits() as i64);
    let (ia, ib) = (
        if ia < 0 { i64::MIN - ia } else { ia },
        if ib < 0 { i64::MIN - ib } else { ib },
    );
    ia.abs_diff(ib)
}

/// 10⁶ arguments: uniform within ±π/4 (no reduction), ±10, ±1e3, ±2²⁰·π/2 (medium
/// reduction), log-uniform magnitudes 1e-12 … 1e6, and the cancellation cases within a few
/// ulp of multiples of π/2 — all bit-identical to libm.
#[test]
fn bit_identical_to_libm_below_the_medium_limit() {
    let mut g = SplitMix(1146);
    let limit = 1_647_099.0; // just below 2^20·π/2
    let mut worst_platform = 0;
    for i in 0..1_000_000u32 {
        let x = match i % 6 {
            0 => g.unit() * core::f64::consts::FRAC_PI_4,
            1 => g.unit() * 10.0,
            2 => g.unit() * 1e3,
            3 => g.unit() * limit,
            4 => g.unit().signum() * 10f64.powf(-12.0 + 18.0 * g.unit().abs()),
            _ => {
                let k = (g.next() % 1_000_000) as f64;
                let base = k * core::f64::consts::FRAC_PI_2;
                let step = (g.next() % 9) as i64 - 4;
                f64::from_bits((base.to_bits() as i64 + step) as u64)
            }
        };
        if x.abs() >= limit {
            continue;
        }
        let (s, c) = sin_cos(x);
        let (ls, lc) = libm::sincos(x);
        assert_eq!(s.to_bits(), ls.to_bits(), "sin({x:e}) = {s:e}, libm {ls:e}");
        assert_eq!(c.to_bits(), lc.to_bits(), "cos({x:e}) = {c:e}, libm {lc:e}");
        worst_platform = worst_platform.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
    }
    assert!(
        worst_platform <= 1,
        "{worst_platform} ulp from the platform"
    );
}

/// Beyond the medium range and for non-finite input the platform's own function is used.
#[test]
fn huge_and_non_finite_arguments_fall_back() {
    for x in [
        2e6_f64,
        -1e10,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ] {
        let (s, c) = sin_cos(x);
        let (ps, pc) = x.sin_cos();
        assert!(
            s.to_bits() == ps.to_bits() || (s.is_nan() && ps.is_nan()),
            "{x}"
        );
        assert!(
            c.to_bits() == pc.to_bits() || (c.is_nan() && pc.is_nan()),
            "{x}"
        );
    }
}

/// f32: one rounding of the f64 computation, so within 1 ulp (f32) of the f64 value rounded.
#[test]
fn f32_is_the_rounded_f64_result() {
    let mut g = SplitMix(7);
    for _ in 0..200_000 {
        let x = (g.unit() * 1e4) as f32;
        let (s, c) = sin_cos(x);
        let (s64, c64) = libm::sincos(f64::from(x));
        assert_eq!(s, s64 as f32, "{x}");
        assert_eq!(c, c64 as f32, "{x}");
    }
    assert!(sin_cos(f32::NAN).0.is_nan());
    assert_eq!(sin_cos(1e30_f32), 1e30_f32.sin_cos());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    /// Never panics; finite input gives a point on the unit circle (to 4 ε).
    #[test]
    fn unit_circle(x in proptest::num::f64::ANY) {
        let (s, c) = sin_cos(x);
        if x.is_finite() {
            prop_assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON);
        } else {
            prop_assert!(s.is_nan() && c.is_nan());
        }
    }
}
