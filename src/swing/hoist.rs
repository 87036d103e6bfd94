//! Hoist-length profiles `l(t)` with exact `l̇(t)`, `l̈(t)`.

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

/// A hoist rope length profile: constant, constant-speed, or a smooth (quintic) transfer between
/// two lengths.
///
/// ```text
/// Constant:  l = l0
/// Linear:    l = l0 + v t                         (l̈ = 0; v > 0 lowers the payload)
/// Smooth:    l = l0 + (l1 − l0) s(τ),  τ = (t − t0)/T clamped to [0, 1],
///            s = 10τ³ − 15τ⁴ + 6τ⁵                (l̇, l̈ continuous, zero at both ends)
/// ```
///
/// Valid by construction: a profile is built by [`HoistProfile::constant`],
/// [`HoistProfile::linear`] or [`HoistProfile::smooth`] (or deserialised through them). The
/// variants are `#[non_exhaustive]`: their fields can be read by matching (with `..`), but a
/// profile cannot be assembled from unchecked fields outside the crate:
///
/// ```compile_fail,E0639
/// let h = ttas::swing::HoistProfile::Linear { l0: 1e300_f64, rate: 1e300 };
/// ```
///
/// # Example
/// ```
/// use ttas::swing::HoistProfile;
/// let h = HoistProfile::smooth(1.8_f64, 0.6, 5.0, 10.0).unwrap();
/// assert_eq!(h.at(0.0), [1.8, 0.0, 0.0]);
/// assert!((h.at(10.0)[0] - 1.2).abs() < 1e-12);
/// assert!((h.at(20.0)[0] - 0.6).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HoistProfile<T: Scalar> {
    /// Fixed length \[m\].
    #[non_exhaustive]
    Constant {
        /// Length \[m\].
        length: T,
    },
    /// Constant paying-out speed from `l0` at `t = 0` (negative: hoisting).
    #[non_exhaustive]
    Linear {
        /// Length at `t = 0` \[m\].
        l0: T,
        /// Rate \[m/s\].
        rate: T,
    },
    /// Quintic transfer from `l0` to `l1`, starting at `t0`, lasting `duration`.
    #[non_exhaustive]
    Smooth {
        /// Initial length \[m\].
        l0: T,
        /// Final length \[m\].
        l1: T,
        /// Start time \[s\].
        t0: T,
        /// Duration \[s\].
        duration: T,
    },
}

impl<T: Scalar> HoistProfile<T> {
    /// Shortest accepted hoist length \[m\]: 1 mm,
    /// [`MIN_ROPE_LENGTH`](crate::payload::MIN_ROPE_LENGTH) (why: there).
    pub const MIN_LENGTH: f64 = crate::payload::MIN_ROPE_LENGTH;
    /// Longest accepted hoist length \[m\]: 1 km,
    /// [`MAX_ROPE_LENGTH`](crate::payload::MAX_ROPE_LENGTH) (why: there).
    pub const MAX_LENGTH: f64 = crate::payload::MAX_ROPE_LENGTH;
    /// Largest accepted `|rate|` of [`HoistProfile::linear`] \[m/s\]: 100 (winches run below
    /// 5 m/s).
    pub const MAX_RATE: f64 = 1e2;
    /// Shortest accepted `duration` of [`HoistProfile::smooth`] \[s\]: 0.01 (the peak
    /// acceleration `5.77 |l1 − l0| / duration²` stays below 6e10 m/s²).
    pub const MIN_DURATION: f64 = 1e-2;

    /// A constant length `length` \[m\] in
    /// `[`[`MIN_LENGTH`](Self::MIN_LENGTH)`,` [`MAX_LENGTH`](Self::MAX_LENGTH)`]` (1 mm … 1 km).
    ///
    /// # Errors
    /// [`ParamError`] naming `hoist_length` (not finite, not positive or out of range).
    ///
    /// # Example
    /// ```
    /// assert!(ttas::swing::HoistProfile::constant(0.0_f64).is_err());
    /// ```
    pub fn constant(length: T) -> Result<Self, ParamError> {
        let length = check::positive("hoist_length", length)?;
        Ok(Self::Constant {
            length: check::in_range("hoist_length", length, Self::MIN_LENGTH, Self::MAX_LENGTH)?,
        })
    }

    /// Constant speed `rate` \[m/s\] (`|rate| ≤` [`MAX_RATE`](Self::MAX_RATE)) from `l0` \[m\]
    /// in `[`[`MIN_LENGTH`](Self::MIN_LENGTH)`,` [`MAX_LENGTH`](Self::MAX_LENGTH)`]`. The
    /// length reaches zero at `t = −l0/rate` when hoisting; the model reports that as an error
    /// (the range applies to `l0` only; the profile is not clipped in length, only in time:
    /// see [`HoistProfile::at`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `l0` or `rate`.
    ///
    /// # Example
    /// ```
    /// let h = ttas::swing::HoistProfile::linear(1.8_f64, -0.2).unwrap();
    /// assert!((h.at(1.0)[0] - 1.6).abs() < 1e-15);
    /// ```
    pub fn linear(l0: T, rate: T) -> Result<Self, ParamError> {
        let l0 = check::positive("l0", l0)?;
        Ok(Self::Linear {
            l0: check::in_range("l0", l0, Self::MIN_LENGTH, Self::MAX_LENGTH)?,
            rate: check::in_range("rate", rate, -Self::MAX_RATE, Self::MAX_RATE)?,
        })
    }

    /// The constant-speed profile through `length` \[m\] at `t0` \[s\]:
    /// `l(t) = length + rate·(t − t0)`, a [`HoistProfile::Linear`] with `l0 = length − rate·t0`
    /// (corrected by the rounding residual so that `l(t0)` is `length` exactly wherever the
    /// representation `l0 + rate·t` can hold it). This is the hold of a hoist length and rate
    /// sampled at `t0` (a co-simulation input); unlike [`HoistProfile::linear`], the range
    /// applies to `length`, the length at `t0`, and `l0` may lie outside it.
    ///
    /// `l0 + rate·t` and `length + rate·(t − t0)` can differ by a rounding of `l0` (an ulp of
    /// `max(|l0|, |rate·t0|)`), so the profile through the samples of another linear profile
    /// can differ from that profile by an ulp.
    ///
    /// # Errors
    /// [`ParamError`] naming `hoist_length` (not finite, not positive or out of range), `rate`
    /// (`|rate| >` [`MAX_RATE`](Self::MAX_RATE)) or `t0` (not finite).
    ///
    /// # Example
    /// ```
    /// use ttas::swing::HoistProfile;
    /// let h = HoistProfile::linear_through(30.0_f64, 1.0, 0.05)?;
    /// assert_eq!(h.at(30.0), [1.0, 0.05, 0.0]);
    /// assert!((h.at(32.0)[0] - 1.1).abs() < 1e-14);
    /// assert!(HoistProfile::linear_through(0.0_f64, 0.0, 0.1).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn linear_through(t0: T, length: T, rate: T) -> Result<Self, ParamError> {
        let length = check::positive("hoist_length", length)?;
        let length = check::in_range("hoist_length", length, Self::MIN_LENGTH, Self::MAX_LENGTH)?;
        let rate = check::in_range("rate", rate, -Self::MAX_RATE, Self::MAX_RATE)?;
        let t0 = check::finite("t0", t0)?;
        let shift = rate * t0;
        let mut l0 = length - shift;
        for _ in 0..2 {
            let residual = length - (l0 + shift);
            if residual.is_zero() || !residual.is_finite() {
                break;
            }
            l0 += residual;
        }
        Ok(Self::Linear { l0, rate })
    }

    /// Smooth transfer from `l0` to `l1` (both in
    /// `[`[`MIN_LENGTH`](Self::MIN_LENGTH)`,` [`MAX_LENGTH`](Self::MAX_LENGTH)`]` m) starting at
    /// `t0` (finite) over `duration` ≥ [`MIN_DURATION`](Self::MIN_DURATION) \[s\] (finite).
    ///
    /// # Errors
    /// [`ParamError`] naming the offending argument.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::swing::HoistProfile::smooth(1.0_f64, 2.0, 0.0, -1.0).is_err());
    /// ```
    pub fn smooth(l0: T, l1: T, t0: T, duration: T) -> Result<Self, ParamError> {
        let (lo, hi) = (Self::MIN_LENGTH, Self::MAX_LENGTH);
        let l0 = check::positive("l0", l0)?;
        let l1 = check::positive("l1", l1)?;
        let duration = check::positive("duration", duration)?;
        Ok(Self::Smooth {
            l0: check::in_range("l0", l0, lo, hi)?,
            l1: check::in_range("l1", l1, lo, hi)?,
            t0: check::finite("t0", t0)?,
            duration: check::in_range("duration", duration, Self::MIN_DURATION, f64::MAX)?,
        })
    }

    /// `[l, l̇, l̈]` at time `t` \[m, m/s, m/s²\].
    ///
    /// Exact for `|t| ≤` [`MAX_TIME`](crate::validate::MAX_TIME) (1e10 s); beyond it the
    /// profile at `t` clamped to `±MAX_TIME` (the crate's time range), so every finite `t`
    /// gives finite values for a profile built by the constructors. NaN propagates.
    ///
    /// # Example
    /// ```
    /// let h = ttas::swing::HoistProfile::linear(1.0_f64, 0.5).unwrap();
    /// assert_eq!(h.at(2.0), [2.0, 0.5, 0.0]);
    /// assert_eq!(h.at(f64::MAX), h.at(ttas::validate::MAX_TIME));
    /// ```
    #[inline]
    #[must_use]
    pub fn at(&self, t: T) -> [T; 3] {
        let t = check::clamp_time(t);
        match *self {
            Self::Constant { length } => [length, T::zero(), T::zero()],
            Self::Linear { l0, rate } => [l0 + rate * t, rate, T::zero()],
            Self::Smooth {
                l0,
                l1,
                t0,
                duration,
            } => {
                let tau = ((t - t0) / duration).max(T::zero()).min(T::one());
                let (t2, t3) = (tau * tau, tau * tau * tau);
                let c = |x: f64| lit::<T>(x);
                let s = t3 * (c(10.0) - c(15.0) * tau + c(6.0) * t2);
                let ds = t2 * (c(30.0) - c(60.0) * tau + c(30.0) * t2);
                let dds = tau * (c(60.0) - c(180.0) * tau + c(120.0) * t2);
                let dl = l1 - l0;
                [
                    l0 + dl * s,
                    dl * ds / duration,
                    dl * dds / (duration * duration),
                ]
            }
        }
    }
}

/// `serde` (feature `serde`). [`HoistProfile`]: externally tagged by the variant name,
/// `{"Constant": {length}}`, `{"Linear": {l0, rate}}`, `{"Smooth": {l0, l1, t0, duration}}`
/// \[m, m/s, s\], validated by [`HoistProfile::constant`], [`HoistProfile::linear`],
/// [`HoistProfile::smooth`]; every field required. [`WinchParams`](super::WinchParams):
/// `{tau, rate_max}` \[s, N/s\], validated by [`WinchParams::new`](super::WinchParams::new);
/// both required.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::HoistProfile;
    use crate::scalar::Scalar;
    use crate::swing::WinchParams;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "HoistProfile",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    enum HoistRepr<T: Scalar> {
        Constant { length: T },
        Linear { l0: T, rate: T },
        Smooth { l0: T, l1: T, t0: T, duration: T },
    }

    impl<T: Scalar> From<&HoistProfile<T>> for HoistRepr<T> {
        fn from(h: &HoistProfile<T>) -> Self {
            match *h {
                HoistProfile::Constant { length } => Self::Constant { length },
                HoistProfile::Linear { l0, rate } => Self::Linear { l0, rate },
                HoistProfile::Smooth {
                    l0,
                    l1,
                    t0,
                    duration,
                } => Self::Smooth {
                    l0,
                    l1,
                    t0,
                    duration,
                },
            }
        }
    }

    impl<T: Scalar> HoistRepr<T> {
        fn build(self) -> Result<HoistProfile<T>, ParamError> {
            match self {
                // The constructor names its argument `hoist_length`; the document's key is
                // `length`.
                Self::Constant { length } => HoistProfile::constant(length).map_err(|e| match e {
                    ParamError::NotFinite { value, .. } => ParamError::NotFinite {
                        field: "length",
                        value,
                    },
                    ParamError::NotPositive { value, .. } => ParamError::NotPositive {
                        field: "length",
                        value,
                    },
                    other => other,
                }),
                Self::Linear { l0, rate } => HoistProfile::linear(l0, rate),
                Self::Smooth {
                    l0,
                    l1,
                    t0,
                    duration,
                } => HoistProfile::smooth(l0, l1, t0, duration),
            }
        }
    }

    crate::serde_impls::via_repr!(HoistProfile, HoistRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "WinchParams",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct WinchRepr<T: Scalar> {
        tau: T,
        rate_max: T,
    }

    impl<T: Scalar> From<&WinchParams<T>> for WinchRepr<T> {
        fn from(w: &WinchParams<T>) -> Self {
            Self {
                tau: w.tau(),
                rate_max: w.rate_max(),
            }
        }
    }

    impl<T: Scalar> WinchRepr<T> {
        fn build(self) -> Result<WinchParams<T>, ParamError> {
            WinchParams::new(self.tau, self.rate_max)
        }
    }

    crate::serde_impls::via_repr!(WinchParams, WinchRepr);
}
