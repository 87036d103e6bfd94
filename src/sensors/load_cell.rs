//! Load cells: the hoist-rope tension `F_R` and the three tagline tensions `T1, T2, T3`.
//!
//! ```text
//! truth = [F_R, T1, T2, T3]   [N]      index 0 = hoist, 1..3 = taglines (F, N, S)
//! ```
//!
//! A load cell of rated capacity `C` and accuracy class error `e` (fraction of `C`) is modelled
//! as white noise `σ = e·C` plus an optional zero offset (bias); the ADC step is the
//! quantisation.

use crate::scalar::Scalar;
use crate::sensors::{ChannelSpec, Sensor, Stamped, Timing};
use crate::validate::ParamError;

/// One load-cell output.
///
/// # Example
/// ```
/// use ttas::sensors::{ChannelSpec, LoadCells, Timing};
/// let p = ChannelSpec::perfect();
/// let mut c = LoadCells::new(p, p, Timing::every_call(), 0).unwrap();
/// let r = c.sample(0.0, &[245.0_f64, 20.0, 21.0, 22.0]).unwrap();
/// assert_eq!((r.hoist, r.taglines), (245.0, [20.0, 21.0, 22.0]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadCellReading<T: Scalar> {
    /// Time of the measured truth \[s\].
    pub t: T,
    /// Hoist tension `F_R` \[N\].
    pub hoist: T,
    /// Tagline tensions \[N\].
    pub taglines: [T; 3],
    /// All values finite.
    pub valid: bool,
}

/// The four load cells (module docs: [`crate::sensors::load_cell`]).
///
/// # Example
/// See [`LoadCellReading`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LoadCells<T: Scalar> {
    hoist: ChannelSpec<T>,
    tagline: ChannelSpec<T>,
    sensor: Sensor<T, 4>,
}

impl<T: Scalar> LoadCells<T> {
    /// Load cells with error model `hoist` on the hoist rope and `tagline` on each tagline.
    ///
    /// # Errors
    /// [`ParamError`] for a latency over [`crate::sensors::LATENCY_CAPACITY`].
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let c = LoadCells::<f64>::new(ChannelSpec::perfect(), ChannelSpec::perfect(),
    ///                               Timing::new(100.0, 1).unwrap(), 0).unwrap();
    /// assert_eq!(c.hoist_spec(), ChannelSpec::perfect());
    /// assert_eq!(c.tagline_spec(), ChannelSpec::perfect());
    /// assert_eq!(c.timing().latency_samples(), 1);
    /// ```
    pub fn new(
        hoist: ChannelSpec<T>,
        tagline: ChannelSpec<T>,
        timing: Timing<T>,
        seed: u64,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            hoist,
            tagline,
            sensor: Sensor::new([hoist, tagline, tagline, tagline], timing, seed)?,
        })
    }

    /// The same load cells on another clock (rate, latency as samples or a duration, jitter:
    /// [`Timing`]); errors and noise kept, restarted.
    ///
    /// # Errors
    /// A latency beyond [`crate::sensors::LATENCY_CAPACITY`] samples (`latency_samples` or
    /// `latency_s`).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let p = ChannelSpec::<f64>::perfect();
    /// let c = LoadCells::new(p, p, Timing::new(100.0, 1)?, 0)?;
    /// let c = c.with_timing(Timing::new(100.0, 0)?.with_latency_s(0.015)?)?;
    /// assert_eq!(c.timing().latency_seconds(), 0.015);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_timing(mut self, timing: Timing<T>) -> Result<Self, ParamError> {
        self.sensor = self.sensor.with_timing(timing)?;
        Ok(self)
    }

    /// The same load cells with cell `cell`'s (0 = hoist, 1..3 = taglines F, N, S) error model
    /// replaced: a per-cell gain error (`scale`), zero offset (`bias`), noise.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `cell` for `cell > 3`.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let p = ChannelSpec::<f64>::perfect();
    /// let gain = p.with_scale(0.05).unwrap();
    /// let mut c = LoadCells::new(p, p, Timing::every_call(), 0).unwrap().with_cell(2, gain).unwrap();
    /// assert_eq!(c.sample(0.0, &[245.0, 20.0, 20.0, 20.0]).unwrap().taglines, [20.0, 21.0, 20.0]);
    /// assert_eq!(c.cell_specs()[2], gain);
    /// assert!(c.with_cell(4, gain).is_err());
    /// ```
    pub fn with_cell(mut self, cell: usize, spec: ChannelSpec<T>) -> Result<Self, ParamError> {
        if cell > 3 {
            #[allow(clippy::cast_precision_loss)] // an error report
            return Err(ParamError::OutOfRange {
                field: "cell",
                value: cell as f64,
                min: 0.0,
                max: 3.0,
            });
        }
        self.sensor = self.sensor.with_channel(cell, spec)?;
        Ok(self)
    }

    /// The error model of each cell `[F_R, T1, T2, T3]` (example: [`LoadCells::with_cell`]).
    #[must_use]
    pub fn cell_specs(&self) -> &[ChannelSpec<T>; 4] {
        self.sensor.specs()
    }

    /// The same load cells with one noise stream per channel ([`Sensor::with_channel_streams`]).
    #[must_use]
    pub fn with_channel_streams(mut self) -> Self {
        self.sensor = self.sensor.with_channel_streams();
        self
    }

    /// Hoist error model the cells were built with (each cell's: [`LoadCells::cell_specs`];
    /// example: [`LoadCells::new`]).
    #[must_use]
    pub fn hoist_spec(&self) -> ChannelSpec<T> {
        self.hoist
    }
    /// Tagline error model (example: [`LoadCells::new`]).
    #[must_use]
    pub fn tagline_spec(&self) -> ChannelSpec<T> {
        self.tagline
    }
    /// Timing (example: [`LoadCells::new`]).
    #[must_use]
    pub fn timing(&self) -> &Timing<T> {
        self.sensor.timing()
    }

    /// Samples the true tensions `[F_R, T1, T2, T3]` at `t` if due.
    ///
    /// # Example
    /// See [`LoadCellReading`].
    pub fn sample(&mut self, t: T, tensions: &[T; 4]) -> Option<LoadCellReading<T>> {
        self.sensor.sample(t, tensions).map(Self::reading)
    }

    /// The last output (held between samples).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let p = ChannelSpec::<f64>::perfect();
    /// assert!(LoadCells::new(p, p, Timing::every_call(), 0).unwrap().latest().is_none());
    /// ```
    #[must_use]
    pub fn latest(&self) -> Option<LoadCellReading<T>> {
        self.sensor.latest().map(Self::reading)
    }

    /// Restarts clock, ring and noise stream.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let p = ChannelSpec::<f64>::perfect();
    /// let mut c = LoadCells::new(p, p, Timing::every_call(), 0).unwrap();
    /// c.sample(0.0, &[1.0; 4]);
    /// c.reset();
    /// assert!(c.latest().is_none());
    /// ```
    pub fn reset(&mut self) {
        self.sensor.reset();
    }

    fn reading(s: Stamped<T, 4>) -> LoadCellReading<T> {
        let v = s.values;
        LoadCellReading {
            t: s.t,
            hoist: v[0],
            taglines: [v[1], v[2], v[3]],
            valid: s.valid,
        }
    }
}
