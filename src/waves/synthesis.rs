//! Irregular-sea synthesis: a spectrum discretised into harmonic components with seeded random
//! phases (DNV-RP-C205 §3.5.9 random-phase method).
//!
//! ```text
//! η(x, y, t) = Σᵢ aᵢ cos(ωᵢ t − kᵢ (x cos βᵢ + y sin βᵢ) + φᵢ)
//! aᵢ = √(2 S(ωᵢ) Δωᵢ D(βᵢ) Δβ)            (deterministic amplitudes)
//! aᵢ = √(2 S(ωᵢ) Δωᵢ D Δβ) · √(−ln(1 − u)) (Rayleigh amplitudes, E[aᵢ²] unchanged)
//! φᵢ = 2π u,  u uniform on [0, 1)
//! ```
//!
//! Discretisations ([`Discretisation`]):
//! - equal Δω on `[ω_min, ω_max]`: `ωᵢ = ω_min + (i + ½)Δω (+ jitter (u − ½) Δω)`;
//! - equal energy: bin edges where the cumulative `∫ S` reaches `j m0/n`, `ωᵢ` at the bin's
//!   energy median, `aᵢ = √(2 m0/n)`.
//!
//! The random stream is ChaCha20 (`rand_chacha::ChaCha20Rng::seed_from_u64(seed)`), portable and
//! bit-identical on every platform; uniforms are `(next_u64 >> 11) · 2⁻⁵³`. Draw order, per
//! frequency bin in ascending order: the jitter (if enabled), then for each direction the phase
//! and (if enabled) the Rayleigh amplitude.

use crate::scalar::Scalar;
use crate::validate::ParamError;

use super::WaveError;

/// A harmonic sum and its first and second time derivatives at one time.
///
/// # Example
/// ```
/// let v = ttas::waves::harmonic_sum(&[2.0_f64], &[3.0], &[0.0], 0.0)?;
/// assert_eq!((v.value, v.rate, v.acc), (2.0, 0.0, -18.0));
/// # Ok::<(), ttas::waves::WaveError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicValue<T: Scalar> {
    /// `Σ a cos(ωt + φ)`.
    pub value: T,
    /// `−Σ a ω sin(ωt + φ)`.
    pub rate: T,
    /// `−Σ a ω² cos(ωt + φ)`.
    pub acc: T,
}

/// Direct evaluation of `Σ aᵢ cos(ωᵢ t + φᵢ)` and its exact derivatives over three slices of
/// equal length, `t` clamped to `±`[`MAX_TIME`](crate::validate::MAX_TIME). Core, no
/// allocation.
///
/// # Errors
/// [`WaveError::Param`] naming `omegas` or `phases` when a slice's length differs from
/// `amplitudes`' (the value would silently drop harmonics); [`WaveError::Overflow`] when the
/// sum or a derivative is not finite (a non-finite input, or amplitudes and frequencies too
/// large for `T`: every `Ok` is finite).
///
/// # Example
/// ```
/// use approx::assert_relative_eq;
/// let v = ttas::waves::harmonic_sum(&[1.0_f64, 0.5], &[1.0, 2.0], &[0.0, 1.0], 0.3)?;
/// let want = 0.3_f64.cos() + 0.5 * (0.6_f64 + 1.0).cos();
/// assert_relative_eq!(v.value, want, max_relative = 1e-15);
/// assert!(ttas::waves::harmonic_sum(&[1e300_f64], &[1e10], &[0.0], 0.0).is_err());
/// assert!(ttas::waves::harmonic_sum(&[1.0_f64], &[1.0, 2.0], &[0.0], 0.0).is_err());
/// # Ok::<(), ttas::waves::WaveError>(())
/// ```
pub fn harmonic_sum<T: Scalar>(
    amplitudes: &[T],
    omegas: &[T],
    phases: &[T],
    t: T,
) -> Result<HarmonicValue<T>, WaveError> {
    let n = amplitudes.len();
    for (field, len) in [("omegas", omegas.len()), ("phases", phases.len())] {
        if len != n {
            return Err(WaveError::Param(ParamError::OutOfRange {
                field,
                value: len as f64,
                min: n as f64,
                max: n as f64,
            }));
        }
    }
    let t = crate::validate::check::clamp_time(t);
    let mut out = HarmonicValue {
        value: T::zero(),
        rate: T::zero(),
        acc: T::zero(),
    };
    for ((a, w), p) in amplitudes.iter().zip(omegas).zip(phases) {
        let (s, c) = crate::trig::sin_cos(*w * t + *p);
        out.value += *a * c;
        out.rate -= *a * *w * s;
        out.acc -= *a * *w * *w * c;
    }
    if out.value.is_finite() && out.rate.is_finite() && out.acc.is_finite() {
        Ok(out)
    } else {
        Err(WaveError::Overflow {
            quantity: "harmonic sum",
        })
    }
}

#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use self::heap::{discretise, Discretisation, Sea, SeaComponent, SeaOptions};

/// Largest number of harmonic components [`discretise`] / [`discretise_spread`] build:
/// frequencies × directions ≤ 100 000 (≈ 4 MB of `f64` components; practical seas use a few
/// hundred to a few thousand). Checked, with overflow, before anything is allocated.
pub const MAX_COMPONENTS: usize = 100_000;

#[cfg(feature = "std")]
mod heap {
    use std::vec::Vec;

    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha20Rng;

    use super::HarmonicValue;
    use crate::scalar::{lit, Scalar};
    use crate::validate::{check, ParamError};
    use crate::waves::dispersion::{wavenumber, G_STANDARD};
    use crate::waves::quad::integrate;
    use crate::waves::special::not_positive;
    use crate::waves::spectrum::WaveSpectrum;
    use crate::waves::spreading::Spreading;

    /// How a spectrum is cut into harmonic components.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::Discretisation;
    /// let d = Discretisation::EqualDeltaOmega { n: 200, omega_min: 0.2, omega_max: 2.0, jitter: true };
    /// # let _ = d;
    /// ```
    #[derive(Debug, Clone, Copy, PartialEq)]
    #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
    pub enum Discretisation {
        /// `n` bins of equal width on `[omega_min, omega_max]` [rad/s], frequencies at the bin
        /// centres, optionally jittered uniformly within the bin.
        EqualDeltaOmega {
            /// Number of frequency components (≥ 1).
            n: usize,
            /// Lower band edge [rad/s].
            omega_min: f64,
            /// Upper band edge [rad/s].
            omega_max: f64,
            /// Jitter the frequencies within their bins (avoids a repeat period 2π/Δω).
            jitter: bool,
        },
        /// `n` bins of equal energy on `[omega_min, omega_max]` [rad/s].
        EqualEnergy {
            /// Number of frequency components (≥ 1).
            n: usize,
            /// Lower band edge [rad/s].
            omega_min: f64,
            /// Upper band edge [rad/s].
            omega_max: f64,
        },
    }

    /// Options of [`discretise`].
    ///
    /// # Example
    /// ```
    /// let o = ttas::waves::SeaOptions::<f64>::long_crested(135f64.to_radians(), 7);
    /// assert_eq!(o.seed, 7);
    /// ```
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct SeaOptions<T: Scalar> {
        /// Seed of the ChaCha20 stream.
        pub seed: u64,
        /// Mean wave heading \[rad\] (travelling towards, from +X towards +Y).
        pub heading: T,
        /// Draw Rayleigh-distributed amplitudes instead of deterministic ones.
        pub rayleigh_amplitudes: bool,
        /// Water depth for the wavenumbers \[m\] (`∞` for deep water).
        pub depth: T,
        /// Number of directions for a short-crested sea (1 = long-crested).
        pub directions: usize,
        /// Gravity in the dispersion relation of the wavenumbers [m/s²] ∈ `[1e-3, 1e3]`
        /// ([`wavenumber`]; [`G_STANDARD`] by default).
        pub g: T,
    }

    impl<T: Scalar> SeaOptions<T> {
        /// Long-crested, deterministic amplitudes, deep water.
        ///
        /// # Example
        /// ```
        /// let o = ttas::waves::SeaOptions::<f64>::long_crested(0.0, 1);
        /// assert_eq!(o.directions, 1);
        /// ```
        #[must_use]
        pub fn long_crested(heading: T, seed: u64) -> Self {
            Self {
                seed,
                heading,
                rayleigh_amplitudes: false,
                depth: T::one() / T::zero(),
                directions: 1,
                g: lit(G_STANDARD),
            }
        }
    }

    /// One harmonic wave component. The fields are public (a plain record);
    /// [`SeaComponent::validate`] checks one, and [`Sea::from_components`] checks every
    /// component it is given.
    ///
    /// # Example
    /// ```
    /// let c = ttas::waves::SeaComponent { omega: 1.0_f64, amplitude: 0.5, phase: 0.0,
    ///                                     heading: 0.0, wavenumber: 1.0 / 9.81 };
    /// assert_eq!(c.elevation(0.0, 0.0, 0.0), 0.5);
    /// assert!(c.validate().is_ok());
    /// ```
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct SeaComponent<T: Scalar> {
        /// Angular frequency ω [rad/s].
        pub omega: T,
        /// Amplitude a \[m\] (not height).
        pub amplitude: T,
        /// Phase φ at the origin \[rad\].
        pub phase: T,
        /// Heading β \[rad\] (travelling towards, from +X towards +Y).
        pub heading: T,
        /// Wavenumber k [rad/m].
        pub wavenumber: T,
    }

    impl<T: Scalar> SeaComponent<T> {
        /// Largest accepted component amplitude \[m\]: 1e3 (ten times the largest accepted
        /// significant wave height, [`HS_RANGE`](crate::waves::HS_RANGE)).
        pub const MAX_AMPLITUDE: f64 = 1e3;
        /// Largest accepted wavenumber \[rad/m\]: 1e9, the deep-water `ω²/g` at
        /// [`MAX_OMEGA`](crate::waves::MAX_OMEGA) and the smallest accepted gravity (1e-3
        /// m/s², see [`wavenumber`](crate::waves::wavenumber)).
        pub const MAX_WAVENUMBER: f64 = 1e9;

        /// Checks the component: `omega` in `[0,` [`MAX_OMEGA`](crate::waves::MAX_OMEGA)`]`,
        /// `amplitude` in `[0,` [`MAX_AMPLITUDE`](Self::MAX_AMPLITUDE)`]`, `wavenumber` in
        /// `[0,` [`MAX_WAVENUMBER`](Self::MAX_WAVENUMBER)`]`, `phase` and `heading` finite.
        /// A valid component's elevation (and a [`Sea`]'s, with its derivatives) is finite at
        /// every finite position and time.
        ///
        /// # Errors
        /// [`ParamError`] naming the field.
        ///
        /// # Example
        /// ```
        /// let c = ttas::waves::SeaComponent { omega: 1e160_f64, amplitude: 0.5, phase: 0.0,
        ///                                     heading: 0.0, wavenumber: 0.1 };
        /// assert!(c.validate().is_err());
        /// ```
        pub fn validate(&self) -> Result<(), ParamError> {
            check::in_range("omega", self.omega, 0.0, crate::waves::MAX_OMEGA)?;
            check::in_range("amplitude", self.amplitude, 0.0, Self::MAX_AMPLITUDE)?;
            check::finite("phase", self.phase)?;
            check::finite("heading", self.heading)?;
            check::in_range("wavenumber", self.wavenumber, 0.0, Self::MAX_WAVENUMBER)?;
            Ok(())
        }

        /// `a cos(ωt − k(x cos β + y sin β) + φ)` \[m\] at `(x, y)` \[m\], time `t` \[s\].
        ///
        /// Exact for `|t| ≤` [`MAX_TIME`](crate::validate::MAX_TIME) and `|x|, |y| ≤`
        /// [`MAX_POSITION`](crate::validate::MAX_POSITION); beyond, the elevation at the
        /// clamped time and position (finite for a valid component). NaN propagates.
        #[must_use]
        pub fn elevation(&self, x: T, y: T, t: T) -> T {
            let (t, x, y) = (
                check::clamp_time(t),
                check::clamp_position(x),
                check::clamp_position(y),
            );
            let (s, c) = self.heading.sin_cos();
            self.amplitude * (self.omega * t - self.wavenumber * (x * c + y * s) + self.phase).cos()
        }
    }

    /// A discretised irregular sea: a list of harmonic components.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{discretise, Discretisation, Jonswap, Normalisation, SeaOptions};
    /// let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact)?;
    /// let d = Discretisation::EqualDeltaOmega { n: 100, omega_min: 0.2, omega_max: 3.0, jitter: true };
    /// let sea = discretise(&s, d, &SeaOptions::long_crested(0.0, 1))?;
    /// assert_eq!(sea.components().len(), 100);
    /// // Σ a²/2 approximates m0 = Hs²/16
    /// assert!((sea.variance() / (2.5 * 2.5 / 16.0) - 1.0).abs() < 0.05);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[derive(Debug, Clone, PartialEq)]
    pub struct Sea<T: Scalar> {
        components: Vec<SeaComponent<T>>,
    }

    impl<T: Scalar> Sea<T> {
        /// A sea from explicit components (e.g. one regular wave), each checked
        /// ([`SeaComponent::validate`]).
        ///
        /// # Errors
        /// [`ParamError`] naming the field of the first invalid component.
        ///
        /// # Example
        /// ```
        /// use ttas::waves::{Sea, SeaComponent};
        /// let sea = Sea::from_components(vec![SeaComponent { omega: 1.0_f64, amplitude: 1.0,
        ///     phase: 0.0, heading: 0.0, wavenumber: 0.1 }])?;
        /// assert_eq!(sea.variance(), 0.5);
        /// # Ok::<(), ttas::ParamError>(())
        /// ```
        pub fn from_components(components: Vec<SeaComponent<T>>) -> Result<Self, ParamError> {
            for c in &components {
                c.validate()?;
            }
            Ok(Self { components })
        }
        /// The components.
        #[must_use]
        pub fn components(&self) -> &[SeaComponent<T>] {
            &self.components
        }
        /// `Σ aᵢ²/2` \[m²\], the variance of the elevation.
        #[must_use]
        pub fn variance(&self) -> T {
            self.components
                .iter()
                .fold(T::zero(), |s, c| s + c.amplitude * c.amplitude)
                * lit::<T>(0.5)
        }
        /// Elevation at the origin and its exact time derivatives at `t` \[s\]: exact for
        /// `|t| ≤` [`MAX_TIME`](crate::validate::MAX_TIME), beyond it at the clamped time
        /// (finite at every finite `t`).
        ///
        /// # Example
        /// ```
        /// use ttas::waves::{Sea, SeaComponent};
        /// let sea = Sea::from_components(vec![SeaComponent { omega: 1.0_f64, amplitude: 1.0,
        ///     phase: 0.0, heading: 0.0, wavenumber: 0.1 }])?;
        /// assert_eq!(sea.elevation(0.0).value, 1.0);
        /// assert!(sea.elevation(f64::MAX).acc.is_finite());
        /// # Ok::<(), ttas::ParamError>(())
        /// ```
        #[must_use]
        pub fn elevation(&self, t: T) -> HarmonicValue<T> {
            let t = check::clamp_time(t);
            let mut out = HarmonicValue {
                value: T::zero(),
                rate: T::zero(),
                acc: T::zero(),
            };
            for c in &self.components {
                let (s, co) = crate::trig::sin_cos(c.omega * t + c.phase);
                out.value += c.amplitude * co;
                out.rate -= c.amplitude * c.omega * s;
                out.acc -= c.amplitude * c.omega * c.omega * co;
            }
            out
        }
        /// Elevation at `(x, y)` \[m\] and time `t` \[s\] (clamped as
        /// [`SeaComponent::elevation`]).
        #[must_use]
        pub fn elevation_at(&self, x: T, y: T, t: T) -> T {
            self.components
                .iter()
                .fold(T::zero(), |s, c| s + c.elevation(x, y, t))
        }
    }

    fn uniform(rng: &mut ChaCha20Rng) -> f64 {
        // 53 random bits → [0, 1), exactly representable: portable.
        (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// Discretises `spectrum` (long-crested, or spread with `spreading` over
    /// `options.directions` equal direction bins when given).
    ///
    /// # Errors
    /// [`ParamError`] for `n = 0`, a band with `omega_min < 0` or `omega_max ≤ omega_min` or
    /// `omega_max >` [`MAX_OMEGA`](crate::waves::MAX_OMEGA), a non-finite heading,
    /// `directions = 0`, or `n · directions >` [`MAX_COMPONENTS`](super::MAX_COMPONENTS)
    /// (`OutOfRange { field: "components" }`, checked before any allocation, also when the
    /// product overflows `usize`); water so shallow that a component's wavenumber exceeds
    /// [`SeaComponent::MAX_WAVENUMBER`] (`OutOfRange { field: "wavenumber" }`). Every
    /// component of an `Ok` sea passes [`SeaComponent::validate`].
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{discretise, Discretisation, PiersonMoskowitz, SeaOptions};
    /// let s = PiersonMoskowitz::new(2.0_f64, 9.0)?;
    /// let d = Discretisation::EqualEnergy { n: 50, omega_min: 0.2, omega_max: 4.0 };
    /// let a = discretise(&s, d, &SeaOptions::long_crested(0.0, 42))?;
    /// let b = discretise(&s, d, &SeaOptions::long_crested(0.0, 42))?;
    /// assert_eq!(a, b); // same seed, bit-identical
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn discretise<T: Scalar, S: WaveSpectrum<T> + ?Sized>(
        spectrum: &S,
        method: Discretisation,
        options: &SeaOptions<T>,
    ) -> Result<Sea<T>, ParamError> {
        discretise_spread(spectrum, method, options, None::<&NoSpread>)
    }

    /// Placeholder spreading type for the long-crested case.
    #[derive(Debug)]
    struct NoSpread;
    impl<T: Scalar> Spreading<T> for NoSpread {
        fn density(&self, _: T) -> T {
            T::one()
        }
        fn half_width(&self) -> T {
            T::zero()
        }
        fn mean(&self) -> T {
            T::zero()
        }
    }

    /// As [`discretise`], with a directional spreading function (short-crested sea): each
    /// frequency is split over `options.directions` equal bins of the spreading's support
    /// around its mean (the mean of `spreading` is used as the heading).
    ///
    /// # Errors
    /// As [`discretise`].
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Discretisation, CosTwoS, PiersonMoskowitz, SeaOptions, Sea};
    /// let s = PiersonMoskowitz::new(2.0_f64, 9.0)?;
    /// let mut o = SeaOptions::long_crested(0.0, 3);
    /// o.directions = 15;
    /// let d = Discretisation::EqualDeltaOmega { n: 40, omega_min: 0.2, omega_max: 4.0, jitter: false };
    /// let sea = ttas::waves::discretise_spread(&s, d, &o, Some(&CosTwoS::new(0.0, 10.0)?))?;
    /// assert_eq!(sea.components().len(), 600);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn discretise_spread<T: Scalar, S, D>(
        spectrum: &S,
        method: Discretisation,
        options: &SeaOptions<T>,
        spreading: Option<&D>,
    ) -> Result<Sea<T>, ParamError>
    where
        S: WaveSpectrum<T> + ?Sized,
        D: Spreading<T> + ?Sized,
    {
        check::finite("heading", options.heading)?;
        if options.directions == 0 {
            return Err(ParamError::NotPositive {
                field: "directions",
                value: 0.0,
            });
        }
        if not_positive(options.depth) {
            return Err(ParamError::NotPositive {
                field: "depth",
                value: crate::scalar::to_f64(options.depth),
            });
        }
        let (n, lo, hi) = match method {
            Discretisation::EqualDeltaOmega {
                n,
                omega_min,
                omega_max,
                ..
            }
            | Discretisation::EqualEnergy {
                n,
                omega_min,
                omega_max,
            } => (n, omega_min, omega_max),
        };
        if n == 0 {
            return Err(ParamError::NotPositive {
                field: "n",
                value: 0.0,
            });
        }
        let limit = super::MAX_COMPONENTS;
        match n.checked_mul(options.directions) {
            Some(total) if total <= limit => {}
            total => {
                return Err(ParamError::OutOfRange {
                    field: "components",
                    value: total.map_or(n as f64 * options.directions as f64, |t| t as f64),
                    min: 1.0,
                    max: limit as f64,
                })
            }
        }
        check::non_negative("omega_min", lo)?;
        check::positive("omega_max", hi)?;
        check::in_range("omega_max", hi, 0.0, crate::waves::MAX_OMEGA)?;
        if hi <= lo {
            return Err(ParamError::Inconsistent {
                field: "omega_min",
                value: lo,
                other: "omega_max",
                other_value: hi,
            });
        }
        let mut rng = ChaCha20Rng::seed_from_u64(options.seed);
        let (lo_t, hi_t) = (lit::<T>(lo), lit::<T>(hi));
        // (omega, variance a²/2) per frequency bin, before direction split
        let mut bins: Vec<(T, T)> = Vec::with_capacity(n);
        match method {
            Discretisation::EqualDeltaOmega { jitter, .. } => {
                let dw = (hi_t - lo_t) / lit::<T>(n as f64);
                for i in 0..n {
                    let mut w = lo_t + dw * (lit::<T>(i as f64) + lit::<T>(0.5));
                    if jitter {
                        w += dw * lit::<T>(uniform(&mut rng) - 0.5);
                    }
                    bins.push((w, spectrum.density(w) * dw));
                }
            }
            Discretisation::EqualEnergy { .. } => {
                let fine = 16 * n.max(64);
                let h = (hi_t - lo_t) / lit::<T>(fine as f64);
                let mut cum = Vec::with_capacity(fine + 1);
                cum.push(T::zero());
                let f = |w: T| spectrum.density(w);
                let mut acc = T::zero();
                for j in 0..fine {
                    let a = lo_t + h * lit::<T>(j as f64);
                    acc += integrate(&f, a, a + h, 1);
                    cum.push(acc);
                }
                let total = acc;
                let invert = |target: T| -> T {
                    // first index with cum >= target
                    let idx = cum.partition_point(|c| *c < target).clamp(1, fine);
                    let (c0, c1) = (cum[idx - 1], cum[idx]);
                    let frac = if c1 > c0 {
                        (target - c0) / (c1 - c0)
                    } else {
                        T::zero()
                    };
                    lo_t + h * (lit::<T>((idx - 1) as f64) + frac)
                };
                let per = total / lit::<T>(n as f64);
                for i in 0..n {
                    let w = invert(per * (lit::<T>(i as f64) + lit::<T>(0.5)));
                    bins.push((w, per));
                }
            }
        }
        let g = options.g;
        let mut components = Vec::with_capacity(n * options.directions);
        let nd = options.directions;
        for (w, var) in bins {
            let k = wavenumber(w, options.depth, g)?;
            check::in_range("wavenumber", k, 0.0, SeaComponent::<T>::MAX_WAVENUMBER)?;
            for jd in 0..nd {
                let (heading, weight) = match spreading {
                    Some(sp) if nd > 1 => {
                        let hw = sp.half_width();
                        let dth = (hw + hw) / lit::<T>(nd as f64);
                        let th = sp.mean() - hw + dth * (lit::<T>(jd as f64) + lit::<T>(0.5));
                        (th, sp.density(th) * dth)
                    }
                    _ => (
                        spreading.map_or(options.heading, |s| s.mean()),
                        T::one() / lit::<T>(nd as f64),
                    ),
                };
                let phase = T::two_pi() * lit::<T>(uniform(&mut rng));
                let mut amplitude = (lit::<T>(2.0) * var * weight).sqrt();
                if options.rayleigh_amplitudes {
                    amplitude *= lit::<T>((-(1.0 - uniform(&mut rng)).ln()).sqrt());
                }
                components.push(SeaComponent {
                    omega: w,
                    amplitude,
                    phase,
                    heading,
                    wavenumber: k,
                });
            }
        }
        Ok(Sea { components })
    }
}

#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use heap::discretise_spread;

#[cfg(test)]
mod tests {
    use super::harmonic_sum;

    /// Finite value or typed error over amplitudes, frequencies and times from 1e-300 to
    /// 1e300 (both signs for the time), f32 and f64.
    #[test]
    fn harmonic_sum_is_finite_or_refused() {
        let mags: Vec<f64> = (-30..=30).map(|e| 10f64.powi(10 * e)).collect();
        for &a in &mags {
            for &w in &mags {
                for &t in &[0.0, 1.0, -1e3, 1e300] {
                    if let Ok(v) = harmonic_sum(&[a, a], &[w, 2.0 * w], &[0.0, 1.0], t) {
                        assert!(v.value.is_finite() && v.rate.is_finite() && v.acc.is_finite());
                    }
                    let (a32, w32, t32) = (a as f32, w as f32, t as f32);
                    if let Ok(v) = harmonic_sum(&[a32], &[w32], &[0.0], t32) {
                        assert!(v.value.is_finite() && v.rate.is_finite() && v.acc.is_finite());
                    }
                }
            }
        }
        assert!(harmonic_sum(&[f64::NAN], &[1.0], &[0.0], 0.0).is_err());
        assert!(harmonic_sum::<f64>(&[], &[], &[], 0.0).is_ok());
        assert!(harmonic_sum(&[1.0_f64, 1.0], &[1.0, 1.0], &[0.0], 0.0).is_err());
    }
}
