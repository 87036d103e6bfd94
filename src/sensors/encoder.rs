//! Winch encoders: the paid-out lengths of the hoist rope and the three taglines, and
//! optionally their speeds.
//!
//! ```text
//! truth = [l, L1, L2, L3 | l̇, L̇1, L̇2, L̇3]      index 0 = hoist (D), 1..3 = taglines (F, N, S)
//! ```
//!
//! The order is that of the crane points D, F, N, S (the hoist rope, then the taglines). An encoder on
//! a drum of diameter `d` with `c` counts per turn has the step `q = π d / c`; rope stretch and
//! drum layering show as white noise and bias on top.

use crate::scalar::Scalar;
use crate::sensors::{ChannelSpec, Sensor, Stamped, Timing};
use crate::validate::ParamError;

/// One encoder output.
///
/// # Example
/// ```
/// use ttas::sensors::{ChannelSpec, Encoders, Timing};
/// let mut e = Encoders::new(ChannelSpec::perfect(), None, Timing::every_call(), 0).unwrap();
/// let r = e.sample(0.0, &[1.2_f64, 1.0, 1.1, 1.1], &[0.0; 4]).unwrap();
/// assert_eq!(r.lengths, [1.2, 1.0, 1.1, 1.1]);
/// assert_eq!(r.speeds, None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncoderReading<T: Scalar> {
    /// Time of the measured truth \[s\].
    pub t: T,
    /// `[l, L1, L2, L3]` \[m\].
    pub lengths: [T; 4],
    /// `[l̇, L̇1, L̇2, L̇3]` \[m/s\], when the speed channels are fitted.
    pub speeds: Option<[T; 4]>,
    /// All values finite.
    pub valid: bool,
}

/// The four winch encoders (module docs: [`crate::sensors::encoder`]).
///
/// # Example
/// See [`EncoderReading`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Encoders<T: Scalar> {
    length: ChannelSpec<T>,
    speed: Option<ChannelSpec<T>>,
    sensor: Sensor<T, 8>,
}

impl<T: Scalar> Encoders<T> {
    /// Encoders with the error model `length` for every length, `speed` for every speed
    /// (`None`: no speed output).
    ///
    /// # Errors
    /// [`ParamError`] for a latency over [`crate::sensors::LATENCY_CAPACITY`].
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let q = ChannelSpec::new(0.0_f64, 0.0, 1e-3).unwrap();
    /// let mut e = Encoders::new(q, Some(ChannelSpec::perfect()), Timing::every_call(), 0).unwrap();
    /// let r = e.sample(0.0, &[1.2004, 1.0, 1.0, 1.0], &[0.1; 4]).unwrap();
    /// assert!((r.lengths[0] - 1.200).abs() < 1e-12);
    /// assert_eq!(r.speeds, Some([0.1; 4]));
    /// ```
    pub fn new(
        length: ChannelSpec<T>,
        speed: Option<ChannelSpec<T>>,
        timing: Timing<T>,
        seed: u64,
    ) -> Result<Self, ParamError> {
        let mut specs = [length; 8];
        specs[4..].fill(speed.unwrap_or_else(ChannelSpec::perfect));
        Ok(Self {
            length,
            speed,
            sensor: Sensor::new(specs, timing, seed)?,
        })
    }

    /// The same encoders on another clock (rate, latency as samples or a duration, jitter:
    /// [`Timing`]); errors and noise kept, restarted.
    ///
    /// # Errors
    /// A latency beyond [`crate::sensors::LATENCY_CAPACITY`] samples (`latency_samples` or
    /// `latency_s`).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let e = Encoders::<f64>::new(ChannelSpec::perfect(), None, Timing::new(50.0, 0)?, 2)?;
    /// let e = e.with_timing(Timing::new(50.0, 0)?.with_jitter_s(0.004)?)?;
    /// assert_eq!(e.timing().jitter_s(), 0.004);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_timing(mut self, timing: Timing<T>) -> Result<Self, ParamError> {
        self.sensor = self.sensor.with_timing(timing)?;
        Ok(self)
    }

    /// The same encoders with line `line`'s (0 = hoist, 1..3 = taglines F, N, S) length error
    /// model replaced: a per-line zero offset (`bias`), drum scale error (`scale`), noise.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `line` for `line > 3`.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let off = ChannelSpec::<f64>::perfect().with_bias(-0.005).unwrap();
    /// let mut e = Encoders::new(ChannelSpec::perfect(), None, Timing::every_call(), 0).unwrap()
    ///     .with_line_length(0, off).unwrap();
    /// assert_eq!(e.sample(0.0, &[1.2, 1.0, 1.0, 1.0], &[0.0; 4]).unwrap().lengths[0], 1.195);
    /// assert_eq!(e.line_specs()[0], off);
    /// assert!(e.with_line_length(4, off).is_err());
    /// ```
    pub fn with_line_length(
        mut self,
        line: usize,
        spec: ChannelSpec<T>,
    ) -> Result<Self, ParamError> {
        if line > 3 {
            return Err(line_error(line));
        }
        self.sensor = self.sensor.with_channel(line, spec)?;
        Ok(self)
    }

    /// The same encoders with line `line`'s speed error model replaced (no effect on the
    /// output without speed channels).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `line` for `line > 3`.
    pub fn with_line_speed(
        mut self,
        line: usize,
        spec: ChannelSpec<T>,
    ) -> Result<Self, ParamError> {
        if line > 3 {
            return Err(line_error(line));
        }
        self.sensor = self.sensor.with_channel(4 + line, spec)?;
        Ok(self)
    }

    /// The length error model of each line `[l, L1, L2, L3]` (example:
    /// [`Encoders::with_line_length`]).
    #[must_use]
    pub fn line_specs(&self) -> [ChannelSpec<T>; 4] {
        let s = self.sensor.specs();
        [s[0], s[1], s[2], s[3]]
    }

    /// The speed error model of each line `[l̇, L̇1, L̇2, L̇3]`, `None` without speed channels.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let s = ChannelSpec::<f64>::new(2e-3, 0.0, 0.0).unwrap();
    /// let e = Encoders::new(ChannelSpec::perfect(), Some(s), Timing::every_call(), 0).unwrap();
    /// assert_eq!(e.speed_specs(), Some([s; 4]));
    /// ```
    #[must_use]
    pub fn speed_specs(&self) -> Option<[ChannelSpec<T>; 4]> {
        let s = self.sensor.specs();
        self.speed.map(|_| [s[4], s[5], s[6], s[7]])
    }

    /// The same encoders with one noise stream per channel ([`Sensor::with_channel_streams`]).
    #[must_use]
    pub fn with_channel_streams(mut self) -> Self {
        self.sensor = self.sensor.with_channel_streams();
        self
    }

    /// Length error model the encoders were built with (each line's: [`Encoders::line_specs`]).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let e = Encoders::<f64>::new(ChannelSpec::perfect(), None, Timing::every_call(), 0).unwrap();
    /// assert_eq!((e.length_spec(), e.speed_spec()), (ChannelSpec::perfect(), None));
    /// assert_eq!(e.timing().rate_hz(), None);
    /// ```
    #[must_use]
    pub fn length_spec(&self) -> ChannelSpec<T> {
        self.length
    }
    /// Speed error model, if fitted (example: [`Encoders::length_spec`]).
    #[must_use]
    pub fn speed_spec(&self) -> Option<ChannelSpec<T>> {
        self.speed
    }
    /// Timing (example: [`Encoders::length_spec`]).
    #[must_use]
    pub fn timing(&self) -> &Timing<T> {
        self.sensor.timing()
    }

    /// Samples the true lengths and rates at `t` if due.
    ///
    /// # Example
    /// See [`EncoderReading`].
    pub fn sample(&mut self, t: T, lengths: &[T; 4], rates: &[T; 4]) -> Option<EncoderReading<T>> {
        let mut truth = [T::zero(); 8];
        truth[..4].copy_from_slice(lengths);
        if self.speed.is_some() {
            truth[4..].copy_from_slice(rates);
        }
        let speeds = self.speed.is_some();
        self.sensor
            .sample(t, &truth)
            .map(|s| Self::reading(s, speeds))
    }

    /// The last output (held between samples).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let e = Encoders::<f64>::new(ChannelSpec::perfect(), None, Timing::every_call(), 0).unwrap();
    /// assert!(e.latest().is_none());
    /// ```
    #[must_use]
    pub fn latest(&self) -> Option<EncoderReading<T>> {
        let speeds = self.speed.is_some();
        self.sensor.latest().map(|s| Self::reading(s, speeds))
    }

    /// Restarts clock, ring and noise stream.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let mut e = Encoders::<f64>::new(ChannelSpec::perfect(), None, Timing::every_call(), 0).unwrap();
    /// e.sample(0.0, &[1.0; 4], &[0.0; 4]);
    /// e.reset();
    /// assert!(e.latest().is_none());
    /// ```
    pub fn reset(&mut self) {
        self.sensor.reset();
    }

    fn reading(s: Stamped<T, 8>, speeds: bool) -> EncoderReading<T> {
        let v = s.values;
        EncoderReading {
            t: s.t,
            lengths: [v[0], v[1], v[2], v[3]],
            speeds: speeds.then_some([v[4], v[5], v[6], v[7]]),
            valid: s.valid,
        }
    }
}

#[allow(clippy::cast_precision_loss)] // an error report
fn line_error(line: usize) -> ParamError {
    ParamError::OutOfRange {
        field: "line",
        value: line as f64,
        min: 0.0,
        max: 3.0,
    }
}
