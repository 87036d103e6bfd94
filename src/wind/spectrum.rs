//! Spectra of the along-wind turbulence `u'` (one-sided, over the frequency `f` in Hz, in
//! m²/s² per Hz):
//!
//! ```text
//! Frøya (DNV-RP-C205 §2.3.4; U0 the 1-hour mean at 10 m [m/s], z the height [m]):
//!   S(f) = 320 (U0/10)² (z/10)^0.45 / (1 + f̃ⁿ)^(5/(3n))
//!   f̃ = 172 f (z/10)^(2/3) (U0/10)^(−0.75),   n = 0.468
//!   σ_u² = ∫ S df = (A/B) (1/n) B(1/n, 2/(3n)),  A = 320 (U0/10)² (z/10)^0.45,
//!                                                B = 172 (z/10)^(2/3) (U0/10)^(−0.75)
//! Kaimal (IEC 61400-1 ed. 3 Annex B, the form DNV-RP-C205 §2.3.4 also gives;
//!         U the mean speed at the height [m/s], σ_u [m/s], L_k the integral scale [m]):
//!   S(f) = σ_u² (4 L_k/U) / (1 + 6 f L_k/U)^(5/3),   σ_u² = ∫ S df exactly
//! ```
//!
//! `B(p, q) = Γ(p)Γ(q)/Γ(p + q)` is the beta function: with `y = (B f)ⁿ` the Frøya integral
//! is `(A/B)(1/n) ∫ y^(1/n − 1) (1 + y)^(−5/(3n)) dy`. The Frøya spectrum was fitted to
//! Norwegian coastal gust measurements for 1-hour means (DNV-RP-C205 recommends it for
//! offshore wind over the open sea); for the Kaimal spectrum IEC 61400-1 sets
//! `L_k = 8.1 Λ₁`, `Λ₁ = 0.7 z` below 60 m and 42 m above ([`WindSpectrum::kaimal_iec`]) and
//! `σ_u = I_ref (0.75 U + 5.6 m/s)` for its normal turbulence model (the caller's choice of
//! `σ_u`). DNV-RP-C205 writes the same Kaimal spectrum as `σ_u² 6.868 L_u/U / (1 + 10.32 f
//! L_u/U)^(5/3)` (`L_k = 1.717 L_u`).
//!
//! Both spectra are finite at `f = 0` (`S(0) = A`, `S(0) = 4 σ_u² L_k/U`): the series' lowest
//! component carries the low-frequency variance ([`Wind`](super::Wind) grids start at 0 Hz).

use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::{check, ParamError};

use super::{is_nan, MAX_SPECTRUM_HEIGHT, MAX_WIND_SPEED};

/// Smallest mean speed a turbulence spectrum accepts \[m/s\]: 0.1 m/s (below it the spectra's
/// frequency scales `U/L` overflow in `f32`; a calm has no turbulence: [`super::MeanWind::calm`]).
pub const MIN_SPECTRUM_SPEED: f64 = 0.1;

/// Largest accepted Kaimal integral scale `L_k` \[m\]: 1e4 m.
pub const MAX_LENGTH_SCALE: f64 = 1.0e4;

/// Frøya's exponent `n`.
const FROYA_N: f64 = 0.468;

/// A one-sided spectrum of the along-wind turbulence, `S(f)` in m²/s² per Hz over `f` in Hz.
/// Valid by construction.
///
/// # Example
/// ```
/// use ttas::wind::WindSpectrum;
/// let s = WindSpectrum::froya(10.0_f64, 10.0)?;
/// assert!((s.density(0.0) - 320.0).abs() < 1e-12); // S(0) = 320 (U0/10)² (z/10)^0.45
/// let k = WindSpectrum::kaimal(10.0_f64, 1.2, 340.2)?;
/// assert!((k.variance() - 1.44).abs() < 1e-12);
/// assert!(WindSpectrum::froya(10.0_f64, 0.0).is_err()); // zero height
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindSpectrum<T: Scalar> {
    kind: Kind<T>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind<T: Scalar> {
    Froya {
        u0: T,
        height: T,
        /// `320 (U0/10)² (z/10)^0.45`
        a: T,
        /// `172 (z/10)^(2/3) (U0/10)^(−0.75)` \[s\]
        b: T,
        variance: T,
    },
    Kaimal {
        mean_speed: T,
        sigma: T,
        length_scale: T,
        /// `L_k/U` \[s\]
        time_scale: T,
    },
}

impl<T: Scalar> WindSpectrum<T> {
    /// The Frøya spectrum for the 1-hour mean `u0` \[m/s\] at 10 m in
    /// `[`[`MIN_SPECTRUM_SPEED`]`,` [`MAX_WIND_SPEED`]`]` and the height `height` \[m\] in
    /// `(0,` [`MAX_SPECTRUM_HEIGHT`]`]` above the still-water level.
    ///
    /// # Errors
    /// [`ParamError`] naming `u0` or `height` (a zero height: `NotPositive`).
    pub fn froya(u0: T, height: T) -> Result<Self, ParamError> {
        check::in_range("u0", u0, MIN_SPECTRUM_SPEED, MAX_WIND_SPEED)?;
        check::positive("height", height)?;
        check::in_range("height", height, 0.0, MAX_SPECTRUM_HEIGHT)?;
        let (u, z) = (to_f64(u0) / 10.0, to_f64(height) / 10.0);
        let a = 320.0 * u * u * libm::pow(z, 0.45);
        let b = 172.0 * libm::pow(z, 2.0 / 3.0) * libm::pow(u, -0.75);
        let (p, q) = (1.0 / FROYA_N, 2.0 / (3.0 * FROYA_N));
        let beta = crate::waves::gamma(p) * crate::waves::gamma(q) / crate::waves::gamma(p + q);
        Ok(Self {
            kind: Kind::Froya {
                u0,
                height,
                a: lit(a),
                b: lit(b),
                variance: lit(a / b * beta / FROYA_N),
            },
        })
    }

    /// The Kaimal spectrum for the mean speed `mean_speed` \[m/s\] at its height in
    /// `[`[`MIN_SPECTRUM_SPEED`]`,` [`MAX_WIND_SPEED`]`]`, the standard deviation `sigma`
    /// \[m/s\] in `[0,` [`MAX_WIND_SPEED`]`]` (0: no turbulence) and the integral scale
    /// `length_scale` \[m\] in `(0,` [`MAX_LENGTH_SCALE`]`]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `mean_speed`, `sigma` or `length_scale`.
    pub fn kaimal(mean_speed: T, sigma: T, length_scale: T) -> Result<Self, ParamError> {
        check::in_range("mean_speed", mean_speed, MIN_SPECTRUM_SPEED, MAX_WIND_SPEED)?;
        check::in_range("sigma", sigma, 0.0, MAX_WIND_SPEED)?;
        check::positive("length_scale", length_scale)?;
        check::in_range("length_scale", length_scale, 0.0, MAX_LENGTH_SCALE)?;
        Ok(Self {
            kind: Kind::Kaimal {
                mean_speed,
                sigma,
                length_scale,
                time_scale: length_scale / mean_speed,
            },
        })
    }

    /// The Kaimal spectrum with IEC 61400-1's longitudinal integral scale at the height
    /// `height` \[m\] in `(0,` [`MAX_SPECTRUM_HEIGHT`]`]`: `L_k = 8.1 Λ₁`, `Λ₁ = 0.7 min(z, 60 m)`.
    ///
    /// # Errors
    /// As [`WindSpectrum::kaimal`], and `height`.
    ///
    /// # Example
    /// ```
    /// let s = ttas::wind::WindSpectrum::kaimal_iec(10.0_f64, 1.0, 100.0)?;
    /// assert!((s.length_scale().unwrap() - 340.2).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn kaimal_iec(mean_speed: T, sigma: T, height: T) -> Result<Self, ParamError> {
        check::positive("height", height)?;
        check::in_range("height", height, 0.0, MAX_SPECTRUM_HEIGHT)?;
        let lambda = lit::<T>(0.7) * height.min(lit(60.0));
        Self::kaimal(mean_speed, sigma, lit::<T>(8.1) * lambda)
    }

    /// `S(f)` \[m²/s² per Hz\] at `f` \[Hz\]: finite and ≥ 0 for every `f ≥ 0` (0 at `+∞`), 0
    /// for `f < 0`, NaN for NaN.
    #[must_use]
    pub fn density(&self, f: T) -> T {
        if is_nan(f) {
            return f;
        }
        if f < T::zero() {
            return T::zero();
        }
        match self.kind {
            Kind::Froya { a, b, .. } => {
                let n = lit::<T>(FROYA_N);
                a / (T::one() + (b * f).powf(n)).powf(lit::<T>(5.0 / (3.0 * FROYA_N)))
            }
            Kind::Kaimal {
                sigma, time_scale, ..
            } => {
                let x = lit::<T>(6.0) * f * time_scale;
                sigma * sigma * lit::<T>(4.0) * time_scale
                    / (T::one() + x).powf(lit::<T>(5.0 / 3.0))
            }
        }
    }

    /// `σ_u² = ∫₀^∞ S(f) df` \[m²/s²\] (closed form, the [module](self) docs).
    #[must_use]
    pub fn variance(&self) -> T {
        match self.kind {
            Kind::Froya { variance, .. } => variance,
            Kind::Kaimal { sigma, .. } => sigma * sigma,
        }
    }

    /// `∫ S df` over `[f0, f1]` \[m²/s²\] (the variance in a band; `f0` below 0 counts from 0,
    /// `f1 = ∞` allowed, an empty band 0, NaN for NaN): Kaimal in closed form,
    /// `σ_u² [(1 + 6 f0 L_k/U)^(−2/3) − (1 + 6 f1 L_k/U)^(−2/3)]`; Frøya by Gauss–Legendre
    /// quadrature in `y = (B f)ⁿ` (the variable of its beta integral, where the cusp of `S` at
    /// `f = 0` is smooth), relative error below 1e-9.
    ///
    /// # Example
    /// ```
    /// let s = ttas::wind::WindSpectrum::froya(10.0_f64, 10.0)?;
    /// let all = s.band_variance(0.0, f64::INFINITY);
    /// assert!((all / s.variance() - 1.0).abs() < 1e-9);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn band_variance(&self, f0: T, f1: T) -> T {
        if is_nan(f0) || is_nan(f1) {
            return f0 + f1;
        }
        let (lo, hi) = (to_f64(f0).max(0.0), to_f64(f1));
        if hi.partial_cmp(&lo) != Some(core::cmp::Ordering::Greater) {
            return T::zero();
        }
        match self.kind {
            Kind::Kaimal {
                sigma, time_scale, ..
            } => {
                let ts = to_f64(time_scale);
                let cum = |f: f64| libm::pow(1.0 + 6.0 * ts * f, -2.0 / 3.0);
                sigma * sigma * lit::<T>(cum(lo) - cum(hi))
            }
            Kind::Froya { a, b, .. } => {
                let (a, b, n) = (to_f64(a), to_f64(b), FROYA_N);
                let e = 5.0 / (3.0 * n);
                // ∫ S df = (A/B)(1/n) ∫ y^(1/n − 1) (1 + y)^(−e) dy
                let g = |y: f64| libm::pow(y, 1.0 / n - 1.0) * libm::pow(1.0 + y, -e);
                let (y0, y1) = (libm::pow(b * lo, n), libm::pow(b * hi, n));
                let mut sum = 0.0;
                // y ≤ 1 through y = u⁸ (smooth in u), y ≥ 1 through y = eˢ (the decay
                // e^(−(e − 1/n) s) is smooth; beyond 60 e-folds of y the rest is < 1e-36)
                if y0 < 1.0 {
                    let (u0, u1) = (libm::pow(y0, 0.125), libm::pow(y1.min(1.0), 0.125));
                    let h = |u: f64| {
                        let u7 = libm::pow(u, 7.0);
                        8.0 * u7 * g(u7 * u)
                    };
                    sum += crate::waves::quad::integrate(&h, u0, u1, 8);
                }
                if y1 > 1.0 {
                    let s0 = libm::log(y0.max(1.0));
                    let s1 = libm::log(y1).min(s0 + 60.0);
                    let h = |s: f64| {
                        let y = libm::exp(s);
                        y * g(y)
                    };
                    let panels = libm::ceil(2.0 * (s1 - s0)) as usize + 1;
                    sum += crate::waves::quad::integrate(&h, s0, s1, panels);
                }
                lit(a / b / n * sum)
            }
        }
    }

    /// The height the spectrum is for \[m\] (Frøya's `z`; `None` for a Kaimal spectrum given
    /// by its integral scale).
    #[must_use]
    pub fn height(&self) -> Option<T> {
        match self.kind {
            Kind::Froya { height, .. } => Some(height),
            Kind::Kaimal { .. } => None,
        }
    }

    /// The Kaimal integral scale `L_k` \[m\].
    #[must_use]
    pub fn length_scale(&self) -> Option<T> {
        match self.kind {
            Kind::Kaimal { length_scale, .. } => Some(length_scale),
            Kind::Froya { .. } => None,
        }
    }

    /// The frequency \[Hz\] above which `S` falls off as `f^(−5/3)` (its knee): `1/B` for
    /// Frøya, `U/(6 L_k)` for Kaimal.
    #[must_use]
    pub fn knee(&self) -> T {
        match self.kind {
            Kind::Froya { b, .. } => T::one() / b,
            Kind::Kaimal { time_scale, .. } => T::one() / (lit::<T>(6.0) * time_scale),
        }
    }
}

/// `serde` (feature `serde`): `{"Froya": {"u0": …, "height": …}}` or
/// `{"Kaimal": {"mean_speed": …, "sigma": …, "length_scale": …}}`, validated by
/// [`WindSpectrum::froya`] / [`WindSpectrum::kaimal`] (every field required; one built by
/// [`WindSpectrum::kaimal_iec`] reads back as `kaimal` with its `L_k`).
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{Kind, WindSpectrum};
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "WindSpectrum",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    enum Repr<T: Scalar> {
        Froya {
            u0: T,
            height: T,
        },
        Kaimal {
            mean_speed: T,
            sigma: T,
            length_scale: T,
        },
    }

    impl<T: Scalar> From<&WindSpectrum<T>> for Repr<T> {
        fn from(s: &WindSpectrum<T>) -> Self {
            match s.kind {
                Kind::Froya { u0, height, .. } => Self::Froya { u0, height },
                Kind::Kaimal {
                    mean_speed,
                    sigma,
                    length_scale,
                    ..
                } => Self::Kaimal {
                    mean_speed,
                    sigma,
                    length_scale,
                },
            }
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<WindSpectrum<T>, ParamError> {
            match self {
                Self::Froya { u0, height } => WindSpectrum::froya(u0, height),
                Self::Kaimal {
                    mean_speed,
                    sigma,
                    length_scale,
                } => WindSpectrum::kaimal(mean_speed, sigma, length_scale),
            }
        }
    }

    crate::serde_impls::via_repr!(WindSpectrum, Repr);
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact zeros and exact values are what is stated
mod tests {
    use super::*;

    /// `∫₀^X S df` by composite Simpson on a geometric-then-linear grid (test reference).
    fn integral(s: &WindSpectrum<f64>, hi: f64, n: usize) -> f64 {
        // substitution f = e^v − ε handles the f^(−5/3) tail and the flat start
        let eps = 1e-6_f64;
        let (v0, v1) = (eps.ln(), (hi + eps).ln());
        let h = (v1 - v0) / n as f64;
        let g = |v: f64| s.density(v.exp() - eps) * v.exp();
        let mut acc = g(v0) + g(v1);
        for i in 1..n {
            acc += g(v0 + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        acc * h / 3.0
    }

    /// The closed-form variances against quadrature: the Frøya tail beyond `X` is
    /// `A/B ∫_{BX}^∞ (1 + yⁿ)^(−5/(3n)) dy ≈ (A/B)(3/2)(BX)^(−2/3)` (asymptotic, relative error
    /// of order (BX)^(−n)); at X = 1e6 Hz the tail is ~1e-4 of σ² and is added, the quadrature
    /// (Simpson, 20 000 intervals over 28 e-folds) is good to 1e-7: agreement to 2e-5.
    #[test]
    fn variances_match_quadrature() {
        for (u0, z) in [(10.0, 10.0), (25.0, 40.0), (3.0, 5.0)] {
            let s = WindSpectrum::froya(u0, z).unwrap();
            let x = 1e6_f64;
            let Kind::Froya { a, b, .. } = s.kind else {
                unreachable!()
            };
            let tail = a / b * 1.5 * (b * x).powf(-2.0 / 3.0);
            let q = integral(&s, x, 20_000) + tail;
            assert!(
                (q / s.variance() - 1.0).abs() < 2e-5,
                "{u0} {z}: {q} {}",
                s.variance()
            );
        }
        let k = WindSpectrum::kaimal(12.0, 1.5, 340.2).unwrap();
        // Kaimal tail: σ² (1 + 6 X L/U)^(−2/3) exactly
        let x = 1e6;
        let tail = 2.25 * (1.0 + 6.0 * x * 340.2 / 12.0_f64).powf(-2.0 / 3.0);
        let q = integral(&k, x, 20_000) + tail;
        assert!((q / 2.25 - 1.0).abs() < 1e-6, "{q}");
    }

    /// The constants as printed: S(0) = 320 (U0/10)² (z/10)^0.45; at f̃ = 1 the denominator is
    /// 2^(5/(3n)); a Frøya σ_u at U0 = 10 m/s, z = 10 m near 1 m/s (turbulence intensity ≈ 10 %).
    #[test]
    fn froya_constants() {
        let s = WindSpectrum::froya(20.0_f64, 40.0).unwrap();
        let a = 320.0 * 4.0 * 4f64.powf(0.45);
        assert!((s.density(0.0) / a - 1.0).abs() < 1e-14);
        let f1 = 1.0 / (172.0 * 4f64.powf(2.0 / 3.0) * 2f64.powf(-0.75));
        assert!((s.density(f1) / (a / 2f64.powf(5.0 / (3.0 * 0.468))) - 1.0).abs() < 1e-13);
        assert!((s.knee() - f1).abs() < 1e-15);
        let s10 = WindSpectrum::froya(10.0_f64, 10.0).unwrap();
        let sigma = s10.variance().sqrt();
        assert!(sigma > 0.9 && sigma < 1.2, "{sigma}");
    }

    /// Band variances add up, match Simpson in the bands away from 0 and the closed-form total.
    #[test]
    fn band_variances() {
        for s in [
            WindSpectrum::froya(10.0_f64, 25.0).unwrap(),
            WindSpectrum::kaimal(8.0, 1.0, 200.0).unwrap(),
        ] {
            let edges = [0.0, 1e-3, 0.01, 0.1, 1.0, 10.0, f64::INFINITY];
            let total: f64 = edges.windows(2).map(|w| s.band_variance(w[0], w[1])).sum();
            assert!(
                (total / s.variance() - 1.0).abs() < 1e-9,
                "{total} {}",
                s.variance()
            );
            // Simpson in log f on [0.01, 1] (smooth there): 1e-8
            let (v0, v1) = (0.01_f64.ln(), 0.0_f64);
            let n = 2000;
            let h = (v1 - v0) / n as f64;
            let gg = |v: f64| s.density(v.exp()) * v.exp();
            let mut acc = gg(v0) + gg(v1);
            for i in 1..n {
                acc += gg(v0 + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let q = acc * h / 3.0;
            assert!((s.band_variance(0.01, 1.0) / q - 1.0).abs() < 1e-8);
            assert_eq!(s.band_variance(1.0, 0.5), 0.0);
            assert!(s.band_variance(f64::NAN, 1.0).is_nan());
        }
    }

    #[test]
    fn kaimal_form_and_dnv_equivalence() {
        let (u, sig, l) = (10.0_f64, 1.2, 340.2);
        let s = WindSpectrum::kaimal(u, sig, l).unwrap();
        for f in [0.0, 0.01, 0.3, 2.0] {
            let iec = sig * sig * 4.0 * l / u / (1.0 + 6.0 * f * l / u).powf(5.0 / 3.0);
            assert!((s.density(f) / iec - 1.0).abs() < 1e-14);
            // DNV's form with L_u = L_k/1.717 (6.868 = 4·1.717, 10.32 = 6.0105·1.717): the
            // rounded constants differ by (6.0105/6)^(5/3) − 1 = 2.9e-3 in the tail
            let lu = l / 1.717;
            let dnv = sig * sig * 6.868 * lu / u / (1.0 + 10.32 * f * lu / u).powf(5.0 / 3.0);
            assert!((s.density(f) / dnv - 1.0).abs() < 3e-3, "{f}");
        }
        let low = WindSpectrum::kaimal_iec(10.0_f64, 1.0, 20.0).unwrap();
        assert!((low.length_scale().unwrap() - 8.1 * 14.0).abs() < 1e-12);
    }

    #[test]
    fn edges_and_errors() {
        let s = WindSpectrum::froya(10.0_f32, 10.0).unwrap();
        assert_eq!(s.density(-1.0), 0.0);
        assert_eq!(s.density(f32::INFINITY), 0.0);
        assert!(s.density(f32::NAN).is_nan());
        assert!(s.density(f32::MAX).is_finite());
        assert_eq!(
            WindSpectrum::froya(10.0_f64, 0.0),
            Err(ParamError::NotPositive {
                field: "height",
                value: 0.0
            })
        );
        assert!(matches!(
            WindSpectrum::froya(0.0_f64, 10.0),
            Err(ParamError::OutOfRange { field: "u0", .. })
        ));
        let calm = WindSpectrum::kaimal(5.0_f64, 0.0, 100.0).unwrap();
        assert_eq!((calm.density(0.0), calm.variance()), (0.0, 0.0));
        assert!(matches!(
            WindSpectrum::kaimal(5.0_f64, 1.0, 0.0),
            Err(ParamError::NotPositive {
                field: "length_scale",
                ..
            })
        ));
    }
}
