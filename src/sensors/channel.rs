//! One measured channel (noise, bias, quantisation), a sensor's clock and latency, and the
//! generic sampled sensor with a fixed-size latency ring.

use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::NoiseSource;
use crate::validate::{check, ParamError};

/// Fraction of a sample period by which a call may come early and still take the sample.
const CLOCK_SLACK: f64 = 1e-3;

/// Error model of one channel: `y = Q(x + b + σ w)`, `w ~ N(0, 1)` white, `Q(v) = q·round(v/q)`
/// (round half away from zero; no quantisation for `q = 0`).
///
/// A zero bias, zero σ or zero step is *skipped*, not added: a [`ChannelSpec::perfect`] channel
/// returns its input bit for bit (including `−0.0`), and draws no random numbers.
///
/// # Example
/// ```
/// use ttas::sensors::{ChannelSpec, NoiseSource};
/// let spec = ChannelSpec::new(0.0_f64, 0.5, 0.25).unwrap();
/// assert_eq!(spec.apply(1.0, &mut NoiseSource::new(1)), 1.5);
/// assert!(ChannelSpec::new(-1.0_f64, 0.0, 0.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelSpec<T: Scalar> {
    sigma: T,
    bias: T,
    quantum: T,
}

impl<T: Scalar> ChannelSpec<T> {
    /// Largest accepted `sigma`, `|bias|` and `quantum`, in the channel's unit: 1e9 (N, m,
    /// rad, rad/s, m/s² — far beyond any sensor's error). The bound keeps the variance
    /// `σ² + q²/12` finite in `f32` and the measurement of every truth up to 1e30 in magnitude
    /// finite (see [`ChannelSpec::apply`]).
    pub const MAX_ERROR: f64 = 1e9;

    /// White-noise standard deviation `sigma` ∈ `[0, 1e9]`, constant `bias` ∈ `[−1e9, 1e9]`,
    /// quantisation step `quantum` ∈ `[0, 1e9]` (0 = none), all in the channel's unit
    /// ([`MAX_ERROR`](Self::MAX_ERROR)).
    ///
    /// # Errors
    /// [`ParamError`] naming `sigma`, `bias` or `quantum` and the value.
    ///
    /// # Example
    /// ```
    /// let e = ttas::sensors::ChannelSpec::new(0.1_f64, f64::NAN, 0.0).unwrap_err();
    /// assert!(matches!(e, ttas::ParamError::NotFinite { field: "bias", .. }));
    /// let e = ttas::sensors::ChannelSpec::new(0.01_f64, f64::MAX, 0.001).unwrap_err();
    /// assert!(matches!(e, ttas::ParamError::OutOfRange { field: "bias", .. }));
    /// ```
    pub fn new(sigma: T, bias: T, quantum: T) -> Result<Self, ParamError> {
        let max = Self::MAX_ERROR;
        let sigma = check::non_negative("sigma", sigma)?;
        let quantum = check::non_negative("quantum", quantum)?;
        Ok(Self {
            sigma: check::in_range("sigma", sigma, 0.0, max)?,
            bias: check::magnitude("bias", bias, max)?,
            quantum: check::in_range("quantum", quantum, 0.0, max)?,
        })
    }

    /// No noise, no bias, no quantisation: the identity.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, NoiseSource};
    /// let x = -0.0_f64;
    /// let y = ChannelSpec::perfect().apply(x, &mut NoiseSource::new(0));
    /// assert_eq!(y.to_bits(), x.to_bits());
    /// ```
    #[must_use]
    pub fn perfect() -> Self {
        Self {
            sigma: T::zero(),
            bias: T::zero(),
            quantum: T::zero(),
        }
    }

    /// Noise standard deviation σ.
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::ChannelSpec::new(0.1_f64, 0.2, 0.3).unwrap();
    /// assert_eq!((s.sigma(), s.bias(), s.quantum()), (0.1, 0.2, 0.3));
    /// ```
    #[must_use]
    pub fn sigma(&self) -> T {
        self.sigma
    }
    /// Constant bias (example: [`ChannelSpec::sigma`]).
    #[must_use]
    pub fn bias(&self) -> T {
        self.bias
    }
    /// Quantisation step, 0 for none (example: [`ChannelSpec::sigma`]).
    #[must_use]
    pub fn quantum(&self) -> T {
        self.quantum
    }

    /// The variance of the channel's error about its bias, `σ² + q²/12` (quantisation as
    /// uniform noise: the figure an estimator should use for `R`).
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::ChannelSpec::new(0.0_f64, 0.0, 1.0).unwrap();
    /// assert_eq!(s.variance(), 1.0 / 12.0);
    /// ```
    #[must_use]
    pub fn variance(&self) -> T {
        self.sigma * self.sigma + self.quantum * self.quantum / lit::<T>(12.0)
    }

    /// The measurement of true value `x`, drawing from `noise` only when `σ > 0`.
    ///
    /// Finite for every `|x| ≤ 1e30` (in `f32` and `f64`): the bias and noise are bounded
    /// ([`MAX_ERROR`](Self::MAX_ERROR)), and a quantisation step so fine that `y/q` would
    /// overflow (or `q·round(y/q)` would) leaves `y` as it is — the step is below the
    /// resolution of `y` there. A non-finite `x` gives a non-finite measurement, which
    /// [`Sensor::sample`] flags invalid.
    ///
    /// # Example
    /// See [`ChannelSpec`].
    /// ```
    /// use ttas::sensors::{ChannelSpec, NoiseSource};
    /// let fine = ChannelSpec::new(0.0_f32, 0.0, 1e-38).unwrap();
    /// assert_eq!(fine.apply(-1.57, &mut NoiseSource::new(0)), -1.57);
    /// ```
    #[inline]
    pub fn apply(&self, x: T, noise: &mut NoiseSource) -> T {
        let mut y = x;
        if !self.bias.is_zero() {
            y += self.bias;
        }
        if !self.sigma.is_zero() {
            y += self.sigma * lit::<T>(noise.normal());
        }
        if !self.quantum.is_zero() {
            let q = (y / self.quantum).round() * self.quantum;
            if q.is_finite() {
                y = q;
            }
        }
        y
    }
}

/// When a sensor samples: at `rate` \[Hz\] (sample `k` at `t = k/rate`) or at every call, and
/// its latency in whole samples of its own clock.
///
/// # Example
/// ```
/// use ttas::sensors::Timing;
/// let t = Timing::from_latency_seconds(100.0_f64, 0.024).unwrap();
/// assert_eq!(t.latency_samples(), 2); // 2.4 samples, rounded to nearest
/// assert!(Timing::new(0.0_f64, 0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing<T: Scalar> {
    /// `None`: sample at every call.
    rate: Option<T>,
    latency: usize,
}

impl<T: Scalar> Timing<T> {
    /// Sample rate `rate_hz` > 0 \[Hz\] and a latency of `latency_samples` samples.
    ///
    /// # Errors
    /// [`ParamError`] naming `rate_hz`.
    ///
    /// # Example
    /// ```
    /// let t = ttas::sensors::Timing::new(50.0_f64, 3).unwrap();
    /// assert_eq!((t.rate_hz(), t.latency_samples()), (Some(50.0), 3));
    /// ```
    pub fn new(rate_hz: T, latency_samples: usize) -> Result<Self, ParamError> {
        Ok(Self {
            rate: Some(check::positive("rate_hz", rate_hz)?),
            latency: latency_samples,
        })
    }

    /// Latency given in seconds, rounded to the nearest whole sample of `rate_hz`.
    ///
    /// # Errors
    /// [`ParamError`] naming `rate_hz` or `latency_s` (negative, non-finite, or over 1e6
    /// samples).
    ///
    /// # Example
    /// See [`Timing`].
    pub fn from_latency_seconds(rate_hz: T, latency_s: T) -> Result<Self, ParamError> {
        let rate = check::positive("rate_hz", rate_hz)?;
        let l = check::non_negative("latency_s", latency_s)?;
        let n = to_f64((l * rate).round());
        if n > 1e6 {
            return Err(ParamError::OutOfRange {
                field: "latency_s",
                value: to_f64(l),
                min: 0.0,
                max: 1e6 / to_f64(rate),
            });
        }
        Ok(Self {
            rate: Some(rate),
            latency: n as usize,
        })
    }

    /// A sample at every call, no latency (what [`crate::sensors::SensorSuite::perfect`] uses).
    ///
    /// # Example
    /// ```
    /// let t = ttas::sensors::Timing::<f64>::every_call();
    /// assert_eq!((t.rate_hz(), t.latency_samples()), (None, 0));
    /// ```
    #[must_use]
    pub fn every_call() -> Self {
        Self {
            rate: None,
            latency: 0,
        }
    }

    /// Sample rate \[Hz\]; `None` for every call (example: [`Timing::new`]).
    #[must_use]
    pub fn rate_hz(&self) -> Option<T> {
        self.rate
    }

    /// Latency in samples (example: [`Timing::new`]).
    #[must_use]
    pub fn latency_samples(&self) -> usize {
        self.latency
    }

    /// Latency in seconds (0 for every-call timing).
    ///
    /// # Example
    /// ```
    /// let t = ttas::sensors::Timing::new(50.0_f64, 3).unwrap();
    /// assert!((t.latency_seconds() - 0.06).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn latency_seconds(&self) -> T {
        match self.rate {
            Some(r) => lit::<T>(self.latency as f64) / r,
            None => T::zero(),
        }
    }
}

/// A sensor output: the values, the time `t` at which the truth they measure was sampled
/// (the output appears `latency` samples later), and whether every value is finite.
///
/// # Example
/// ```
/// use ttas::sensors::Stamped;
/// let s = Stamped { t: 0.5_f64, values: [1.0, f64::NAN], valid: false };
/// assert!(!s.valid);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stamped<T: Scalar, const N: usize> {
    /// Time the measured truth belongs to \[s\].
    pub t: T,
    /// Measured values.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    pub values: [T; N],
    /// `false` when a value is NaN or infinite (a non-finite truth, or overflow): the caller
    /// must not use the values.
    pub valid: bool,
}

/// A sampled sensor of `N` channels with a latency ring of capacity `CAP` samples.
///
/// At each call [`Sensor::sample`] checks its clock; when a sample is due it measures the
/// truth it is given (each channel through its [`ChannelSpec`]), pushes the result into the
/// ring, and returns the sample taken `latency` samples earlier (nothing until the ring holds
/// that many). Between samples it returns `None` ([`Sensor::latest`] holds the last output).
/// The clock: sample `k` is due at the first call with `t ≥ (k − 10⁻³)/rate` (a call early by
/// up to 0.1 % of a period — rounding of the caller's `k·Δt`, or `f32` time accumulated over
/// thousands of ticks — still counts); a call that skips samples takes one and resumes at the
/// next `k` after `t`.
///
/// # Example
/// ```
/// use ttas::sensors::{ChannelSpec, Sensor, Timing};
/// let mut s: Sensor<f64, 1, 4> =
///     Sensor::new([ChannelSpec::perfect()], Timing::new(10.0, 2).unwrap(), 0).unwrap();
/// let out: Vec<_> = (0..5).map(|k| s.sample(k as f64 * 0.1, &[k as f64])).collect();
/// assert_eq!(out[0], None);
/// assert_eq!(out[2].unwrap().values, [0.0]); // two samples late
/// assert_eq!(out[4].unwrap().t, 0.2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sensor<
    T: Scalar,
    const N: usize,
    const CAP: usize = { crate::sensors::LATENCY_CAPACITY },
> {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    specs: [ChannelSpec<T>; N],
    timing: Timing<T>,
    seed: u64,
    noise: NoiseSource,
    /// Index of the next sample due.
    next: u64,
    /// Samples taken so far.
    taken: u64,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    ring: [Stamped<T, N>; CAP],
    latest: Option<Stamped<T, N>>,
}

impl<T: Scalar, const N: usize, const CAP: usize> Sensor<T, N, CAP> {
    /// A sensor from its channels, timing and noise seed.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] on `latency_samples` when the latency exceeds the ring
    /// capacity `CAP`.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let r = Sensor::<f64, 1, 2>::new([ChannelSpec::perfect()], Timing::new(10.0, 3).unwrap(), 0);
    /// assert!(matches!(r, Err(ttas::ParamError::OutOfRange { field: "latency_samples", .. })));
    /// ```
    pub fn new(
        specs: [ChannelSpec<T>; N],
        timing: Timing<T>,
        seed: u64,
    ) -> Result<Self, ParamError> {
        if timing.latency > CAP {
            return Err(ParamError::OutOfRange {
                field: "latency_samples",
                value: timing.latency as f64,
                min: 0.0,
                max: CAP as f64,
            });
        }
        let empty = Stamped {
            t: T::zero(),
            values: [T::zero(); N],
            valid: false,
        };
        Ok(Self {
            specs,
            timing,
            seed,
            noise: NoiseSource::new(seed),
            next: 0,
            taken: 0,
            ring: [empty; CAP],
            latest: None,
        })
    }

    /// The channels' error models.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let s = Sensor::<f64, 2>::new([ChannelSpec::perfect(); 2], Timing::every_call(), 0).unwrap();
    /// assert_eq!(s.specs()[1], ChannelSpec::perfect());
    /// assert_eq!(s.timing(), &Timing::every_call());
    /// assert_eq!(s.seed(), 0);
    /// ```
    #[must_use]
    pub fn specs(&self) -> &[ChannelSpec<T>; N] {
        &self.specs
    }

    /// The noise seed it was built with (example: [`Sensor::specs`]).
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Clock and latency (example: [`Sensor::specs`]).
    #[must_use]
    pub fn timing(&self) -> &Timing<T> {
        &self.timing
    }

    /// The last output (held between samples); `None` before the first.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let mut s = Sensor::<f64, 1>::new([ChannelSpec::perfect()], Timing::every_call(), 0).unwrap();
    /// s.sample(0.0, &[3.0]);
    /// assert_eq!(s.latest().unwrap().values, [3.0]);
    /// ```
    #[must_use]
    pub fn latest(&self) -> Option<Stamped<T, N>> {
        self.latest
    }

    /// Back to the state after construction (same seed: the same sequence again).
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let spec = ChannelSpec::new(1.0_f64, 0.0, 0.0).unwrap();
    /// let mut s = Sensor::<f64, 1>::new([spec], Timing::every_call(), 9).unwrap();
    /// let a = s.sample(0.0, &[0.0]);
    /// s.reset();
    /// assert_eq!(s.sample(0.0, &[0.0]), a);
    /// ```
    pub fn reset(&mut self) {
        self.noise = NoiseSource::new(self.seed);
        self.next = 0;
        self.taken = 0;
        self.latest = None;
    }

    /// Whether a sample is due at `t`, advancing the clock if so.
    fn due(&mut self, t: T) -> bool {
        let Some(rate) = self.timing.rate else {
            return true;
        };
        let tk = lit::<T>(self.next as f64) / rate;
        // A non-finite t is never due (the clock would jump to nowhere).
        let slack = lit::<T>(CLOCK_SLACK);
        if !t.is_finite() || t < tk - slack / rate {
            return false;
        }
        let k_now = to_f64((t * rate + slack).floor());
        let k_now = if k_now.is_finite() && k_now >= 0.0 {
            k_now.min(9.0e15) as u64
        } else {
            self.next
        };
        self.next = k_now.max(self.next) + 1;
        true
    }

    /// Measures `truth` if a sample is due at `t` and returns the output that emerges now (see
    /// [`Sensor`]); `None` between samples and while the latency ring fills.
    ///
    /// # Example
    /// See [`Sensor`].
    pub fn sample(&mut self, t: T, truth: &[T; N]) -> Option<Stamped<T, N>> {
        if !self.due(t) {
            return None;
        }
        let mut values = [T::zero(); N];
        for (k, v) in values.iter_mut().enumerate() {
            *v = self.specs[k].apply(truth[k], &mut self.noise);
        }
        let valid = values.iter().all(|v| v.is_finite());
        let now = Stamped { t, values, valid };
        let lat = self.timing.latency;
        let out = if lat == 0 {
            Some(now)
        } else {
            let w = (self.taken % CAP as u64) as usize;
            let out = (self.taken >= lat as u64).then(|| {
                let r = ((self.taken - lat as u64) % CAP as u64) as usize;
                self.ring[r]
            });
            self.ring[w] = now;
            out
        };
        self.taken += 1;
        if out.is_some() {
            self.latest = out;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: `ChannelSpec::new(0.01, f64::MAX, 0.001)` was accepted and measured −1.57
    /// as +∞; an `f32` quantum of 1e-38 made `y/q` overflow to ±∞. The bias is bounded now,
    /// and a step below the resolution of `y` leaves it unquantised.
    #[test]
    fn extreme_specs_refused_or_finite() {
        assert!(matches!(
            ChannelSpec::new(0.01, f64::MAX, 0.001),
            Err(ParamError::OutOfRange { field: "bias", .. })
        ));
        assert!(ChannelSpec::new(1e10_f64, 0.0, 0.0).is_err());
        assert!(ChannelSpec::new(0.0_f64, 0.0, 1e10).is_err());
        let mut noise = NoiseSource::new(3);
        for q in [1e-38_f32, f32::MIN_POSITIVE, 1e-45] {
            let s = ChannelSpec::new(1e9_f32, -1e9, q).unwrap();
            for x in [-1.57_f32, 1e30, -1e30, 0.0] {
                assert!(s.apply(x, &mut noise).is_finite(), "{q} {x}");
            }
            assert!(s.variance().is_finite());
        }
        let s = ChannelSpec::new(1e9_f64, 1e9, 1e-300).unwrap();
        let mut sensor: Sensor<f64, 1> = Sensor::new([s], Timing::every_call(), 1).unwrap();
        let r = sensor.sample(0.0, &[-1.57]).unwrap();
        assert!(r.valid && r.values[0].is_finite());
        // A non-finite truth stays flagged.
        assert!(!sensor.sample(0.1, &[f64::INFINITY]).unwrap().valid);
    }

    /// A caller slower than the sensor takes one sample per call and resumes at the next
    /// sample instant after the call; calls a hair early (rounding of `k·dt`) still count.
    #[test]
    fn clock_skips_and_tolerates_rounding() {
        let mut s: Sensor<f64, 1> =
            Sensor::new([ChannelSpec::perfect()], Timing::new(100.0, 0).unwrap(), 0).unwrap();
        assert!(s.sample(0.0, &[0.0]).is_some());
        assert!(s.sample(0.035, &[0.0]).is_some()); // samples 1..3 missed: one taken
        assert!(s.sample(0.039, &[0.0]).is_none()); // next due at 0.04
        assert!(s.sample(0.04 - 1e-6, &[0.0]).is_some());
        assert!(s.sample(f64::NAN, &[0.0]).is_none());
        // f32 time `k·0.1` (rounded, up to 100 s) never skips a sample. (Time *accumulated* in
        // f32, `t += 0.1`, drifts by about 1 % of a period over 1000 ticks, beyond the slack:
        // callers should form `t = k·Δt`.)
        let mut s32: Sensor<f32, 1> =
            Sensor::new([ChannelSpec::perfect()], Timing::new(10.0, 0).unwrap(), 0).unwrap();
        let n = (0..1000)
            .filter(|&k| s32.sample(k as f32 * 0.1, &[0.0]).is_some())
            .count();
        assert_eq!(n, 1000);
    }
}

/// `serde` (feature `serde`): [`ChannelSpec`] as `{sigma, bias, quantum}` (validated by
/// [`ChannelSpec::new`], missing fields from [`ChannelSpec::perfect`]); [`Timing`] as
/// `{rate_hz, latency_samples}` (validated by [`Timing::new`]; an absent `rate_hz` is
/// [`Timing::every_call`], which admits no latency; missing fields from
/// [`Timing::every_call`]). The sensors serialise whole, their running state (noise generator,
/// clock, latency ring) included, for snapshots of a run ([`crate::simulation::PlantState`]).
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{ChannelSpec, Timing};
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "ChannelSpec",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct SpecRepr<T: Scalar> {
        sigma: T,
        bias: T,
        quantum: T,
    }

    impl<T: Scalar> From<&ChannelSpec<T>> for SpecRepr<T> {
        fn from(s: &ChannelSpec<T>) -> Self {
            Self {
                sigma: s.sigma,
                bias: s.bias,
                quantum: s.quantum,
            }
        }
    }

    impl<T: Scalar> Default for SpecRepr<T> {
        fn default() -> Self {
            Self::from(&ChannelSpec::perfect())
        }
    }

    impl<T: Scalar> SpecRepr<T> {
        fn build(self) -> Result<ChannelSpec<T>, ParamError> {
            ChannelSpec::new(self.sigma, self.bias, self.quantum)
        }
    }

    crate::serde_impls::via_repr!(ChannelSpec, SpecRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Timing",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct TimingRepr<T: Scalar> {
        #[serde(skip_serializing_if = "Option::is_none")]
        rate_hz: Option<T>,
        latency_samples: usize,
    }

    impl<T: Scalar> From<&Timing<T>> for TimingRepr<T> {
        fn from(t: &Timing<T>) -> Self {
            Self {
                rate_hz: t.rate,
                latency_samples: t.latency,
            }
        }
    }

    impl<T: Scalar> Default for TimingRepr<T> {
        fn default() -> Self {
            Self::from(&Timing::every_call())
        }
    }

    impl<T: Scalar> TimingRepr<T> {
        fn build(self) -> Result<Timing<T>, ParamError> {
            match self.rate_hz {
                Some(rate) => Timing::new(rate, self.latency_samples),
                None if self.latency_samples == 0 => Ok(Timing::every_call()),
                #[allow(clippy::cast_precision_loss)] // an error report
                None => Err(ParamError::OutOfRange {
                    field: "latency_samples",
                    value: self.latency_samples as f64,
                    min: 0.0,
                    max: 0.0,
                }),
            }
        }
    }

    crate::serde_impls::via_repr!(Timing, TimingRepr);
}
