//! One measured channel (scale-factor error, bias, noise, quantisation), a sensor's clock and
//! latency, and the generic sampled sensor with a fixed-size latency ring.
//!
//! Latency: `N` whole samples of the sensor's clock (the output of call `k` is the sample
//! taken `N` samples earlier), or a duration `L` with jitter `j` (the timed path): sample `i`,
//! taken at `t_i`, arrives at `t_i + L + u_i`, `u_i ~ U[0, j)` seeded by the sensor's seed and
//! `i`, and is the output of the first call at or after its arrival; of several arriving
//! together the newest is the output, and one overtaken by a newer sample never is.
//!
//! ```text
//! y_k = Q( (1 + s)·x(t_k) + b + n_k ),   Q(v) = q·round(v / q)
//! n_k = σ w_k                                        white (no bandwidth given)
//! n_k = a n_{k−1} + σ √(1 − a²) w_k,  a = exp(−4 B (t_k − t_{k−1}))   bandwidth B
//! ```
//!
//! `w_k ~ N(0, 1)`. A noise density `N` [unit/√Hz] through the sensor's output filter of
//! noise-equivalent bandwidth `B` [Hz] (first order, corner `2B/π`) is the stationary
//! first-order Gauss–Markov sequence above with `σ = N √B`: variance `N² B` at any sample rate,
//! correlation `a` between samples `Δt` apart (the exact discretisation of the continuous
//! process, so it holds for irregular sample instants as well). Without a bandwidth the samples
//! are white with standard deviation `σ` — the discrete-time equivalent of a density `N`
//! sampled at `f_s` behind an anti-aliasing filter at `f_s/2` is `σ = N √(f_s/2)`.

use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::NoiseSource;
use crate::validate::{check, ParamError};

/// Fraction of a sample period by which a call may come early and still take the sample.
const CLOCK_SLACK: f64 = 1e-3;

/// Salt of the jitter stream (the sensor's seed salted, so that it is not its noise stream).
const JITTER_STREAM: u64 = 0xbb67_ae85_84ca_a73b;

/// Error model of one channel: `y = Q((1 + s)·x + b + n)`, scale-factor error `s`, bias `b`,
/// noise `n` (white of standard deviation `σ`, or first-order Gauss–Markov of that standard
/// deviation with a noise-equivalent bandwidth, [`ChannelSpec::with_noise_density`]),
/// `Q(v) = q·round(v/q)` (round half away from zero; no quantisation for `q = 0`). The module
/// docs ([`crate::sensors`]) state the discrete-time noise model.
///
/// A zero scale error, bias, σ or step is *skipped*, not added: a [`ChannelSpec::perfect`]
/// channel returns its input bit for bit (including `−0.0`), and draws no random numbers.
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
    /// Scale-factor error `s` (gain `1 + s`).
    scale: T,
    /// Noise-equivalent bandwidth \[Hz\] of the noise; 0: white.
    bandwidth: T,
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
            scale: T::zero(),
            bandwidth: T::zero(),
        })
    }

    /// Largest accepted `|scale|` (a gain between 0 and 2): [`ChannelSpec::with_scale`].
    pub const MAX_SCALE: f64 = 1.0;

    /// The same channel with scale-factor error `scale` ∈ `[−1, 1]` (the gain is `1 + scale`;
    /// a data sheet's "scale-factor error 0.1 %" or a load cell's "gain error ±5 %" is
    /// `scale = ±0.001`, `±0.05`).
    ///
    /// # Errors
    /// [`ParamError`] naming `scale` and the value.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, NoiseSource};
    /// let s = ChannelSpec::new(0.0_f64, 1.0, 0.0).unwrap().with_scale(0.05).unwrap();
    /// assert_eq!(s.apply(100.0, &mut NoiseSource::new(0)), 106.0); // 1.05·100 + 1
    /// assert!(ChannelSpec::<f64>::perfect().with_scale(1.5).is_err());
    /// ```
    pub fn with_scale(mut self, scale: T) -> Result<Self, ParamError> {
        self.scale = check::magnitude("scale", scale, Self::MAX_SCALE)?;
        Ok(self)
    }

    /// The same channel with bias `bias` ∈ `[−1e9, 1e9]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `bias` and the value.
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::ChannelSpec::<f64>::perfect().with_bias(-0.005).unwrap();
    /// assert_eq!(s.bias(), -0.005);
    /// ```
    pub fn with_bias(mut self, bias: T) -> Result<Self, ParamError> {
        self.bias = check::magnitude("bias", bias, Self::MAX_ERROR)?;
        Ok(self)
    }

    /// The same channel with its noise given as a data sheet gives it: density `density`
    /// \[unit/√Hz\] over the noise-equivalent bandwidth `bandwidth_hz` of the sensor's output
    /// filter. The noise becomes first-order Gauss–Markov with `σ = density·√bandwidth_hz` and
    /// correlation `exp(−4 B Δt)` between samples `Δt` apart (module docs,
    /// [`crate::sensors`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `noise_density` (negative, non-finite, or `σ` over 1e9) or
    /// `bandwidth_hz` (not positive, or over 1e9).
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::ChannelSpec;
    /// // Xsens MTi 1-series gyro: 0.007 °/s/√Hz over 50 Hz
    /// let deg = core::f64::consts::PI / 180.0;
    /// let s = ChannelSpec::<f64>::perfect().with_noise_density(0.007 * deg, 50.0).unwrap();
    /// assert!((s.sigma() / deg - 0.0495).abs() < 1e-4);
    /// assert_eq!(s.bandwidth_hz(), Some(50.0));
    /// ```
    pub fn with_noise_density(mut self, density: T, bandwidth_hz: T) -> Result<Self, ParamError> {
        let n = check::in_range("noise_density", density, 0.0, Self::MAX_ERROR)?;
        let b = check::positive("bandwidth_hz", bandwidth_hz)?;
        let b = check::in_range("bandwidth_hz", b, 0.0, Self::MAX_ERROR)?;
        let sigma = n * b.sqrt();
        self.sigma = check::in_range("noise_density", sigma, 0.0, Self::MAX_ERROR)?;
        self.bandwidth = b;
        Ok(self)
    }

    /// The same channel with its noise coloured: first-order Gauss–Markov of the same `σ`
    /// with noise-equivalent bandwidth `bandwidth_hz` ∈ `(0, 1e9]` (module docs,
    /// [`crate::sensors`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `bandwidth_hz` and the value.
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::ChannelSpec::new(0.5_f64, 0.0, 0.0).unwrap().with_bandwidth(5.0).unwrap();
    /// assert_eq!((s.sigma(), s.bandwidth_hz()), (0.5, Some(5.0)));
    /// ```
    pub fn with_bandwidth(mut self, bandwidth_hz: T) -> Result<Self, ParamError> {
        let b = check::positive("bandwidth_hz", bandwidth_hz)?;
        self.bandwidth = check::in_range("bandwidth_hz", b, 0.0, Self::MAX_ERROR)?;
        Ok(self)
    }

    /// The same channel with its noise standard deviation multiplied by `factor` ≥ 0 (a better
    /// or worse sensor of the same kind; bandwidth, bias, scale and step unchanged).
    ///
    /// # Errors
    /// [`ParamError`] naming `noise_factor` (negative, non-finite, or a `σ` over 1e9).
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::ChannelSpec::new(0.5_f64, 0.0, 0.0).unwrap();
    /// assert_eq!(s.with_noise_factor(2.0).unwrap().sigma(), 1.0);
    /// ```
    pub fn with_noise_factor(mut self, factor: T) -> Result<Self, ParamError> {
        let f = check::non_negative("noise_factor", factor)?;
        self.sigma = check::in_range("noise_factor", self.sigma * f, 0.0, Self::MAX_ERROR)?;
        Ok(self)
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
            scale: T::zero(),
            bandwidth: T::zero(),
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
    /// Scale-factor error, 0 for none (example: [`ChannelSpec::with_scale`]).
    #[must_use]
    pub fn scale(&self) -> T {
        self.scale
    }
    /// Noise-equivalent bandwidth \[Hz\]; `None` for white noise (example:
    /// [`ChannelSpec::with_noise_density`]).
    #[must_use]
    pub fn bandwidth_hz(&self) -> Option<T> {
        (!self.bandwidth.is_zero()).then_some(self.bandwidth)
    }

    /// The correlation `exp(−4 B Δt)` of the noise between samples `dt` apart (0 for white
    /// noise or a non-positive or non-finite `dt`), in portable arithmetic.
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::ChannelSpec::<f64>::perfect().with_noise_density(1.0, 25.0).unwrap();
    /// assert!((s.correlation(0.01) - (-1.0_f64).exp()).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn correlation(&self, dt: T) -> T {
        let x = to_f64(self.bandwidth * dt);
        if self.bandwidth.is_zero() || x <= 0.0 || !x.is_finite() {
            return T::zero();
        }
        lit::<T>(crate::sensors::exp_neg(4.0 * x))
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
        let n = if self.sigma.is_zero() {
            T::zero()
        } else {
            self.sigma * lit::<T>(noise.normal())
        };
        self.apply_noise(x, n)
    }

    /// The measurement of `x` with the noise sample `n` given (the coloured path of
    /// [`Sensor::sample`]).
    #[inline]
    fn apply_noise(&self, x: T, n: T) -> T {
        let mut y = x;
        if !self.scale.is_zero() {
            y += self.scale * x;
        }
        if !self.bias.is_zero() {
            y += self.bias;
        }
        if !self.sigma.is_zero() {
            y += n;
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
/// its latency: in whole samples of its own clock, or a duration with an optional jitter
/// ([`Timing::with_latency_s`], [`Timing::with_jitter_s`]).
///
/// # Example
/// ```
/// use ttas::sensors::Timing;
/// let t = Timing::from_latency_seconds(100.0_f64, 0.024).unwrap();
/// assert_eq!(t.latency_samples(), 2); // 2.4 samples, rounded to nearest
/// assert!(Timing::new(0.0_f64, 0).is_err());
/// ```
#[derive(Clone, Copy, PartialEq)]
pub struct Timing<T: Scalar> {
    /// `None`: sample at every call.
    rate: Option<T>,
    latency: usize,
    /// Latency as a duration \[s\] (not rounded to samples) and jitter \[s\]: the timed
    /// path of [`Sensor`] when either is not zero.
    delay: T,
    jitter: T,
}

/// The duration latency and jitter are shown only when set (the debug text of every earlier
/// configuration, and the snapshot fingerprints made from it, unchanged).
impl<T: Scalar> core::fmt::Debug for Timing<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let mut d = f.debug_struct("Timing");
        d.field("rate", &self.rate).field("latency", &self.latency);
        if !self.delay.is_zero() || !self.jitter.is_zero() {
            d.field("latency_s", &self.delay)
                .field("jitter_s", &self.jitter);
        }
        d.finish()
    }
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
            delay: T::zero(),
            jitter: T::zero(),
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
            delay: T::zero(),
            jitter: T::zero(),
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
            delay: T::zero(),
            jitter: T::zero(),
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

    /// Latency in seconds (0 for every-call timing): the whole samples', or the duration of
    /// [`Timing::with_latency_s`].
    ///
    /// # Example
    /// ```
    /// let t = ttas::sensors::Timing::new(50.0_f64, 3).unwrap();
    /// assert!((t.latency_seconds() - 0.06).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn latency_seconds(&self) -> T {
        match self.rate {
            Some(r) => lit::<T>(self.latency as f64) / r + self.delay,
            None => T::zero(),
        }
    }

    /// The same clock with a latency of `latency_s` \[s\] ≥ 0 as a duration, not rounded to
    /// samples (replacing a latency in samples): a sample taken at `t` arrives at
    /// `t + latency_s + u`, `u` the jitter ([`Timing::with_jitter_s`]), and is the output of the
    /// first call at or after that instant ([`Sensor`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `latency_s` (negative, not finite, or with every-call timing).
    ///
    /// # Example
    /// ```
    /// let t = ttas::sensors::Timing::new(100.0_f64, 0)?.with_latency_s(0.013)?;
    /// assert_eq!((t.latency_samples(), t.latency_seconds()), (0, 0.013));
    /// assert!(ttas::sensors::Timing::<f64>::every_call().with_latency_s(0.01).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_latency_s(mut self, latency_s: T) -> Result<Self, ParamError> {
        self.delay = self.timed_figure("latency_s", latency_s)?;
        self.latency = 0;
        Ok(self)
    }

    /// The same clock with each sample's latency lengthened by `u ~ U[0, jitter_s)`
    /// (seeded by the sensor's seed and the sample's index: [`Sensor`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `jitter_s` (negative, not finite, or with every-call timing).
    ///
    /// # Example
    /// ```
    /// let t = ttas::sensors::Timing::new(100.0_f64, 0)?.with_jitter_s(0.004)?;
    /// assert_eq!(t.jitter_s(), 0.004);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_jitter_s(mut self, jitter_s: T) -> Result<Self, ParamError> {
        if self.latency != 0 {
            // A latency in samples becomes the same duration.
            self.delay = self.latency_seconds();
            self.latency = 0;
        }
        self.jitter = self.timed_figure("jitter_s", jitter_s)?;
        Ok(self)
    }

    /// The jitter \[s\] (example: [`Timing::with_jitter_s`]).
    #[must_use]
    pub fn jitter_s(&self) -> T {
        self.jitter
    }

    /// Whether the latency is a duration or jittered (the timed path of [`Sensor`]).
    fn timed(&self) -> bool {
        !self.delay.is_zero() || !self.jitter.is_zero()
    }

    fn timed_figure(&self, field: &'static str, x: T) -> Result<T, ParamError> {
        let x = check::non_negative(field, x)?;
        match self.rate {
            Some(r) if to_f64(x * r) <= 1e6 => Ok(x),
            Some(r) => Err(ParamError::OutOfRange {
                field,
                value: to_f64(x),
                min: 0.0,
                max: 1e6 / to_f64(r),
            }),
            None => Err(ParamError::OutOfRange {
                field,
                value: to_f64(x),
                min: 0.0,
                max: 0.0,
            }),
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
    /// One stream per channel (`NoiseSource::new(seed).fork(k)` for channel `k`), used instead
    /// of `noise` when `per_channel` is set.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    channel_noise: [NoiseSource; N],
    per_channel: bool,
    /// Noise state of the coloured channels (the last `n_k`).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    colour: [T; N],
    /// Time of the last sample taken.
    last_t: Option<T>,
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
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x <= max)` is also true for NaN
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
        if let (true, Some(rate)) = (timing.timed(), timing.rate) {
            // The ring holds the samples still on their way: at most `CAP − 1` periods.
            let max = (CAP as f64 - 1.0) / to_f64(rate);
            let worst = to_f64(timing.delay + timing.jitter);
            if !(worst <= max) {
                return Err(ParamError::OutOfRange {
                    field: "latency_s",
                    value: worst,
                    min: 0.0,
                    max,
                });
            }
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
            channel_noise: Self::channel_streams(seed),
            per_channel: false,
            colour: [T::zero(); N],
            last_t: None,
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

    /// The same sensor with channel `k`'s error model replaced (per-channel errors: one axis's
    /// bias, one line's zero offset, one cell's gain).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] on `channel` for `k ≥ N`.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let b = ChannelSpec::<f64>::perfect().with_bias(0.1).unwrap();
    /// let mut s = Sensor::<f64, 2>::new([ChannelSpec::perfect(); 2], Timing::every_call(), 0)
    ///     .unwrap().with_channel(1, b).unwrap();
    /// assert_eq!(s.sample(0.0, &[1.0, 1.0]).unwrap().values, [1.0, 1.1]);
    /// assert!(s.with_channel(2, b).is_err());
    /// ```
    pub fn with_channel(mut self, k: usize, spec: ChannelSpec<T>) -> Result<Self, ParamError> {
        match self.specs.get_mut(k) {
            Some(s) => *s = spec,
            #[allow(clippy::cast_precision_loss)] // an error report
            None => {
                return Err(ParamError::OutOfRange {
                    field: "channel",
                    value: k as f64,
                    min: 0.0,
                    max: N.saturating_sub(1) as f64,
                })
            }
        }
        Ok(self)
    }

    /// The same sensor (channels, seed, noise streams) on another clock: its sample rate,
    /// latency and jitter (a data sheet's output rate and delay). Restarts the sensor.
    ///
    /// # Errors
    /// As [`Sensor::new`]: a latency beyond the ring's capacity.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let s = Sensor::<f64, 1>::new([ChannelSpec::perfect()], Timing::every_call(), 3).unwrap();
    /// let t = Timing::new(100.0, 0)?.with_latency_s(0.012)?;
    /// let s = s.with_timing(t)?;
    /// assert_eq!((s.timing(), s.seed()), (&t, 3));
    /// assert!(s.with_timing(Timing::new(100.0, 0)?.with_latency_s(10.0)?).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_timing(self, timing: Timing<T>) -> Result<Self, ParamError> {
        let s = Self::new(self.specs, timing, self.seed)?;
        Ok(if self.per_channel {
            s.with_channel_streams()
        } else {
            s
        })
    }

    /// The same sensor drawing each channel's noise from its own stream: channel `k` uses
    /// `NoiseSource::new(seed).fork(k)`, so the noise of one channel does not depend on which
    /// other channels are noisy (the default, one stream for the sensor drawn channel by channel
    /// in order, is what [`crate::sensors::SensorSuite::typical`] uses). Restarts the sensor.
    ///
    /// # Example
    /// ```
    /// use ttas::sensors::{ChannelSpec, Sensor, Timing};
    /// let n = ChannelSpec::new(1.0_f64, 0.0, 0.0).unwrap();
    /// let mut a = Sensor::<f64, 2>::new([n, n], Timing::every_call(), 4).unwrap()
    ///     .with_channel_streams();
    /// let mut b = Sensor::<f64, 2>::new([ChannelSpec::perfect(), n], Timing::every_call(), 4)
    ///     .unwrap().with_channel_streams();
    /// // channel 1 sees the same noise whether channel 0 is noisy or not
    /// assert_eq!(a.sample(0.0, &[0.0; 2]).unwrap().values[1], b.sample(0.0, &[0.0; 2]).unwrap().values[1]);
    /// assert!(a.per_channel_streams());
    /// ```
    #[must_use]
    pub fn with_channel_streams(mut self) -> Self {
        self.per_channel = true;
        self.reset();
        self
    }

    /// Whether each channel has its own noise stream ([`Sensor::with_channel_streams`]).
    #[must_use]
    pub fn per_channel_streams(&self) -> bool {
        self.per_channel
    }

    fn channel_streams(seed: u64) -> [NoiseSource; N] {
        let root = NoiseSource::new(seed);
        core::array::from_fn(|k| root.fork(k as u64))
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
        self.channel_noise = Self::channel_streams(self.seed);
        self.colour = [T::zero(); N];
        self.last_t = None;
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
        if self.timing.timed() {
            return self.sample_timed(t, truth);
        }
        if !self.due(t) {
            return None;
        }
        let now = self.measure(t, truth);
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

    /// [`Sensor::sample`] with a duration latency or jitter: a sample taken when due is
    /// pushed into the ring with its arrival `t_i + latency_s + u_i`; the output is the newest
    /// sample arrived by `t` that is newer than the last output (older ones, overtaken, are
    /// superseded), whether or not a sample was due at this call.
    fn sample_timed(&mut self, t: T, truth: &[T; N]) -> Option<Stamped<T, N>> {
        if self.due(t) {
            let now = self.measure(t, truth);
            self.ring[(self.taken % CAP as u64) as usize] = now;
            self.taken += 1;
        }
        let rate = self.timing.rate?;
        let slack = lit::<T>(CLOCK_SLACK) / rate;
        let mut best: Option<Stamped<T, N>> = None;
        for i in self.taken.saturating_sub(CAP as u64)..self.taken {
            let s = self.ring[(i % CAP as u64) as usize];
            let arrival = s.t + self.arrival_delay(i);
            let newer = self.latest.is_none_or(|l| s.t > l.t);
            if newer && arrival <= t + slack {
                best = Some(s); // in index order: the newest last
            }
        }
        if best.is_some() {
            self.latest = best;
        }
        best
    }

    /// The latency of sample `i` on the timed path: `latency_s + u_i`, `u_i ~ U[0, jitter_s)`
    /// from the sensor's seed and `i` alone (the noise streams are untouched).
    #[must_use]
    pub fn arrival_delay(&self, i: u64) -> T {
        if self.timing.jitter.is_zero() {
            return self.timing.delay;
        }
        let u = NoiseSource::new(self.seed ^ JITTER_STREAM)
            .fork(i)
            .uniform();
        self.timing.delay + self.timing.jitter * lit::<T>(u)
    }

    /// One measurement of `truth` at `t` (each channel through its error model).
    fn measure(&mut self, t: T, truth: &[T; N]) -> Stamped<T, N> {
        let mut values = [T::zero(); N];
        let dt = self.last_t.map(|t0| t - t0);
        for (k, v) in values.iter_mut().enumerate() {
            let spec = &self.specs[k];
            let noise = if self.per_channel {
                &mut self.channel_noise[k]
            } else {
                &mut self.noise
            };
            *v = if spec.bandwidth.is_zero() || spec.sigma.is_zero() {
                spec.apply(truth[k], noise)
            } else {
                // First-order Gauss–Markov, stationary from the first sample.
                let w = lit::<T>(noise.normal());
                let a = dt.map_or(T::zero(), |dt| spec.correlation(dt));
                let n = a * self.colour[k] + spec.sigma * (T::one() - a * a).sqrt() * w;
                self.colour[k] = n;
                spec.apply_noise(truth[k], n)
            };
        }
        self.last_t = Some(t);
        let valid = values.iter().all(|v| v.is_finite());
        Stamped { t, values, valid }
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

/// `serde` (feature `serde`): [`ChannelSpec`] as `{sigma, bias, quantum, scale, bandwidth_hz}`
/// (`scale` and `bandwidth_hz` written only when not zero; validated by
/// [`ChannelSpec::new`], missing fields from [`ChannelSpec::perfect`]); [`Timing`] as
/// `{rate_hz, latency_samples, latency_s, jitter_s}` (the last two written only when not zero;
/// validated by [`Timing::new`], [`Timing::with_latency_s`], [`Timing::with_jitter_s`]; an absent `rate_hz` is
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
        #[serde(skip_serializing_if = "is_zero")]
        scale: T,
        #[serde(skip_serializing_if = "is_zero")]
        bandwidth_hz: T,
    }

    fn is_zero<T: Scalar>(x: &T) -> bool {
        x.is_zero()
    }

    impl<T: Scalar> From<&ChannelSpec<T>> for SpecRepr<T> {
        fn from(s: &ChannelSpec<T>) -> Self {
            Self {
                sigma: s.sigma,
                bias: s.bias,
                quantum: s.quantum,
                scale: s.scale,
                bandwidth_hz: s.bandwidth,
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
            let mut spec =
                ChannelSpec::new(self.sigma, self.bias, self.quantum)?.with_scale(self.scale)?;
            if !self.bandwidth_hz.is_zero() {
                // σ as given; the bandwidth only colours it.
                spec = spec.with_bandwidth(self.bandwidth_hz)?;
            }
            Ok(spec)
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
        #[serde(skip_serializing_if = "is_zero")]
        latency_s: T,
        #[serde(skip_serializing_if = "is_zero")]
        jitter_s: T,
    }

    impl<T: Scalar> From<&Timing<T>> for TimingRepr<T> {
        fn from(t: &Timing<T>) -> Self {
            Self {
                rate_hz: t.rate,
                latency_samples: t.latency,
                latency_s: t.delay,
                jitter_s: t.jitter,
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
                Some(rate) => {
                    let mut t = Timing::new(rate, self.latency_samples)?;
                    if !self.latency_s.is_zero() {
                        t = t.with_latency_s(self.latency_s)?;
                    }
                    if !self.jitter_s.is_zero() {
                        t = t.with_jitter_s(self.jitter_s)?;
                    }
                    Ok(t)
                }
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
