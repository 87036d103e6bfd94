//! Recorded ship motion: a time series of the six motion channels (from an MRU log, a
//! seakeeping code's output or a hand-made file), interpolated by natural cubic splines so the
//! rates and accelerations the crane kinematics need are the *exact* derivatives of the
//! interpolant (paper §4.1: the ship motion drives the crane base; `docs/model.md` §7).
//!
//! ```text
//! channels  y = [θ1x, θ1y, θ1z, x1, y1, z1]   (rad, rad, rad, m, m, m; the crane's ship frame,
//!                                               the same quantities as `ShipMotion`)
//! on [t_k, t_k+1], h = t_k+1 − t_k, a = (t_k+1 − t)/h, b = (t − t_k)/h:
//!   S(t)   = a y_k + b y_k+1 + ((a³ − a) M_k + (b³ − b) M_k+1) h²/6
//!   S'(t)  = (y_k+1 − y_k)/h + (−(3a² − 1) M_k + (3b² − 1) M_k+1) h/6
//!   S''(t) = a M_k + b M_k+1
//! with the second derivatives M from the tridiagonal system (natural ends, M_0 = M_n = 0)
//!   h_k−1 M_k−1 + 2 (h_k−1 + h_k) M_k + h_k M_k+1 = 6 ((y_k+1 − y_k)/h_k − (y_k − y_k−1)/h_k−1)
//! ```
//!
//! Outside `[t_first, t_last]` the motion is *clamped*: the ship is held at the end sample with
//! zero rates and accelerations (a step in the rates; callers that care, such as the
//! `simulate` example, refuse times outside the record).
//!
//! # CSV format ([`RecordedMotion::from_csv_str`])
//! Line 1 is the header: comma-separated column names, in any order, from
//! `t, angle_x, angle_y, angle_z, x, y, z` (time \[s\], the rotations θ1x, θ1y, θ1z about the
//! ship's x, y, z axes \[rad\], the translation of the ship origin O1 in inertial coordinates
//! \[m\]). `t` is required; a missing channel is zero. Blank lines and lines starting with `#`
//! are skipped (also before the header). Times strictly increase; `angle_x`, `angle_y` lie in
//! `[−π/2, π/2]`; at least two rows.
//!
//! Needs `std` (the samples live in `Vec`s).

use std::vec::Vec;

use crate::scalar::{lit, to_f64, Scalar};
use crate::ship::{ShipMotion, ShipMotionSource};
use crate::validate::Readable;

/// Smallest accepted sample spacing, relative to the record's mean spacing
/// `(t_last − t_first)/(n − 1)`: `1e-3`. Closer samples (duplicated or jittered time stamps)
/// make the spline's slope and second derivative blow up between them (`t = 0, 1e-12, 1, 2`
/// gave 1.6e10 rad at `t = 0.5`); they are refused with [`RecordError::TooClose`]. Relative,
/// so that a record's units of time do not matter.
pub const MIN_SPACING_RATIO: f64 = 1e-3;

/// Smallest accepted sample spacing \[s\]: 1e-4 s (10 kHz). Motion reference units log at
/// up to a few hundred hertz and seakeeping codes write steps of milliseconds or more; samples
/// 1e-9 s apart gave interpolated accelerations near 2e17 m/s² (finite, but no ship's). With
/// the channel bounds it keeps the interpolant's rates and accelerations far inside `f32`.
/// Checked with [`MIN_SPACING_RATIO`] (the larger of the two minima applies).
pub const MIN_SPACING: f64 = 1e-4;

/// Largest accepted `|t|` \[s\]: the crate's time range
/// `validate::MAX_TIME`, 1e10 s (317 years; Unix time stamps fit).
pub use crate::validate::MAX_TIME;

/// Largest accepted `|angle_z|` \[rad\] and `|x|`, `|y|`, `|z|` \[m\]: 1e7.
pub const MAX_CHANNEL: f64 = 1e7;

/// Bound on the interpolant: on every interval and channel the spline stays within
/// `MAX_OVERSHOOT` times the channel's sample range `R = max − min` of the straight line
/// between the two samples, so every interpolated value lies in
/// `[min − 32 R, max + 32 R]`. Checked at construction from the exact largest
/// `|S − linear| = max |(a³ − a) M_k + (b³ − b) M_k+1| h²/6` of each interval
/// ([`RecordError::Overshoot`]). 32 is twice the worst found in 10⁶ random records (white
/// noise values, spacings varying 40-fold: 12 R); smooth records stay below 0.1 R. The
/// near-duplicate-time blow-up this guards against was 10¹¹ R.
pub const MAX_OVERSHOOT: f64 = 32.0;

/// Column names of the CSV format, in channel order after `t`.
pub const CHANNELS: [&str; 6] = ["angle_x", "angle_y", "angle_z", "x", "y", "z"];

/// Errors of a motion record: the 1-based CSV line (for [`RecordedMotion::from_samples`], the
/// 1-based sample index) and the column.
///
/// # Example
/// ```
/// use ttas::ship::{RecordError, RecordedMotion};
/// let err = RecordedMotion::<f64>::from_csv_str("t,angle_x\n0,0\n1,abc\n").unwrap_err();
/// assert_eq!(err, RecordError::BadNumber { line: 3, column: "angle_x" });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// No header line, or the header lacks the `t` column.
    #[error("motion record: missing column `{column}` in the header")]
    MissingColumn {
        /// The column looked for.
        column: &'static str,
    },
    /// A header name that is not one of `t, angle_x, angle_y, angle_z, x, y, z`, or a repeated
    /// one.
    #[error(
        "motion record line {line}: header column {position} is unknown or repeated \
         (expected t, angle_x, angle_y, angle_z, x, y, z)"
    )]
    BadColumn {
        /// 1-based line of the header.
        line: usize,
        /// 1-based position of the column in the header.
        position: usize,
    },
    /// A row has fewer fields than the header.
    #[error("motion record line {line}: missing field `{column}`")]
    MissingField {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: &'static str,
    },
    /// A row has more fields than the header.
    #[error("motion record line {line}: more fields than the header has columns")]
    ExtraField {
        /// 1-based line.
        line: usize,
    },
    /// A field does not parse as a number.
    #[error("motion record line {line}: column `{column}` is not a number")]
    BadNumber {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: &'static str,
    },
    /// A number is NaN or infinite.
    #[error("motion record line {line}: column `{column}` is not finite ({})", Readable(*.value))]
    NotFinite {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value read.
        value: f64,
    },
    /// Times do not strictly increase.
    #[error(
        "motion record line {line}: t = {} s does not increase (previous {} s)",
        Readable(*.value), Readable(*.previous)
    )]
    NonMonotone {
        /// 1-based line.
        line: usize,
        /// The time read \[s\].
        value: f64,
        /// The previous time \[s\].
        previous: f64,
    },
    /// `angle_x` or `angle_y` outside `[−π/2, π/2]`.
    #[error(
        "motion record line {line}: `{column}` = {} rad is outside [-pi/2, pi/2]",
        Readable(*.value)
    )]
    AngleOutOfRange {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value read \[rad\].
        value: f64,
    },
    /// A sample closer to its predecessor than [`MIN_SPACING`] or [`MIN_SPACING_RATIO`]
    /// times the record's mean spacing, whichever is larger.
    #[error(
        "motion record line {line}: spacing {} s to the previous sample is below the \
         minimum {} s (the larger of MIN_SPACING and MIN_SPACING_RATIO of the mean spacing)",
        Readable(*.spacing), Readable(*.min)
    )]
    TooClose {
        /// 1-based line (sample index for `from_samples`) of the later sample.
        line: usize,
        /// Its spacing to the previous sample \[s\].
        spacing: f64,
        /// The smallest accepted spacing \[s\].
        min: f64,
    },
    /// A finite value beyond its documented limit ([`MAX_TIME`] for `t`, [`MAX_CHANNEL`] for
    /// `angle_z`, `x`, `y`, `z`).
    #[error(
        "motion record line {line}: `{column}` = {} exceeds the limit {} in magnitude",
        Readable(*.value), Readable(*.max)
    )]
    OutOfRange {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value read.
        value: f64,
        /// The largest accepted magnitude.
        max: f64,
    },
    /// The spline would leave [`MAX_OVERSHOOT`] sample ranges of the samples on the interval
    /// that ends at `line`.
    #[error(
        "motion record line {line}: the spline of `{column}` may overshoot by {} before \
         this sample, more than {} (MAX_OVERSHOOT x the channel range)",
        Readable(*.bound), Readable(*.max)
    )]
    Overshoot {
        /// 1-based line (sample index for `from_samples`) that ends the interval.
        line: usize,
        /// Column name.
        column: &'static str,
        /// Bound on `|S − linear|` found.
        bound: f64,
        /// The largest accepted (`MAX_OVERSHOOT` times the channel range).
        max: f64,
    },
    /// The interpolant's rate or acceleration on the interval ending at `line` would not be
    /// finite in the float type (an absolute spacing too small for the values, e.g. 1e-42 s
    /// in `f32`).
    #[error(
        "motion record line {line}: the rate or acceleration of `{column}` before this sample \
         overflows the float type"
    )]
    Overflow {
        /// 1-based line (sample index for `from_samples`) that ends the interval.
        line: usize,
        /// Column name.
        column: &'static str,
    },
    /// Fewer than two samples.
    #[error("motion record: {count} sample(s), at least 2 needed")]
    TooShort {
        /// Samples found.
        count: usize,
    },
    /// `times` and `values` of [`RecordedMotion::from_samples`] differ in length.
    #[error("motion record: {times} times but {values} value rows")]
    LengthMismatch {
        /// Number of times.
        times: usize,
        /// Number of value rows.
        values: usize,
    },
}

/// A recorded ship motion, interpolated by natural cubic splines (see the
/// [module docs](self)); a [`ShipMotionSource`].
///
/// # Example
/// ```
/// use ttas::ship::ShipMotionSource;
/// use ttas::ship::RecordedMotion;
/// let csv = "t,angle_x,z\n0,0,0\n1,0.01,0.5\n2,0.02,1.0\n";
/// let rec = RecordedMotion::<f64>::from_csv_str(csv)?;
/// assert_eq!(rec.time_range(), (0.0, 2.0));
/// let s = rec.ship_motion(0.5);
/// // Linear data: the natural spline reproduces it, with exact rates.
/// assert!((s.angle.x - 0.005).abs() < 1e-15);
/// assert!((s.angle_rate.x - 0.01).abs() < 1e-15);
/// assert!((s.translation.velocity.z - 0.5).abs() < 1e-15);
/// # Ok::<(), ttas::ship::RecordError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedMotion<T: Scalar> {
    times: Vec<T>,
    values: Vec<[T; 6]>,
    /// Second derivatives at the knots.
    second: Vec<[T; 6]>,
}

impl<T: Scalar> RecordedMotion<T> {
    /// A record from sample times \[s\] (strictly increasing, at least two) and channel values
    /// `[θ1x, θ1y, θ1z, x1, y1, z1]` \[rad, m\].
    ///
    /// # Errors
    /// [`RecordError`] for mismatched lengths, fewer than two samples, non-finite values,
    /// non-increasing times, `θ1x`, `θ1y` outside `[−π/2, π/2]`, `|t|` above [`MAX_TIME`]
    /// or another channel above [`MAX_CHANNEL`] ([`RecordError::OutOfRange`]), a spacing
    /// below [`MIN_SPACING`] or [`MIN_SPACING_RATIO`] of the mean ([`RecordError::TooClose`]),
    /// or a spline that
    /// would overshoot by more than [`MAX_OVERSHOOT`] ([`RecordError::Overshoot`]) or whose
    /// rate or acceleration would overflow `T` ([`RecordError::Overflow`]) (`line` =
    /// 1-based index).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{RecordError, RecordedMotion};
    /// let e = RecordedMotion::<f64>::from_samples(vec![0.0, 0.0], vec![[0.0; 6]; 2]);
    /// assert_eq!(e.unwrap_err(), RecordError::NonMonotone { line: 2, value: 0.0, previous: 0.0 });
    /// ```
    pub fn from_samples(times: Vec<T>, values: Vec<[T; 6]>) -> Result<Self, RecordError> {
        if times.len() != values.len() {
            return Err(RecordError::LengthMismatch {
                times: times.len(),
                values: values.len(),
            });
        }
        let half_pi = core::f64::consts::FRAC_PI_2;
        let mut previous: Option<f64> = None;
        for (i, (t, row)) in times.iter().zip(values.iter()).enumerate() {
            let line = i + 1;
            let t = to_f64(*t);
            if !t.is_finite() {
                return Err(RecordError::NotFinite {
                    line,
                    column: "t",
                    value: t,
                });
            }
            if let Some(p) = previous
                && t <= p
            {
                return Err(RecordError::NonMonotone {
                    line,
                    value: t,
                    previous: p,
                });
            }
            previous = Some(t);
            for (v, column) in row.iter().zip(CHANNELS) {
                let v = to_f64(*v);
                if !v.is_finite() {
                    return Err(RecordError::NotFinite {
                        line,
                        column,
                        value: v,
                    });
                }
            }
            for (k, column) in [(0, "angle_x"), (1, "angle_y")] {
                let v = to_f64(row[k]);
                if !(-half_pi..=half_pi).contains(&v) {
                    return Err(RecordError::AngleOutOfRange {
                        line,
                        column,
                        value: v,
                    });
                }
            }
        }
        if times.len() < 2 {
            return Err(RecordError::TooShort { count: times.len() });
        }
        for (i, (t, row)) in times.iter().zip(values.iter()).enumerate() {
            let line = i + 1;
            let limits = [(to_f64(*t), "t", MAX_TIME)]
                .into_iter()
                .chain((2..6).map(|k| (to_f64(row[k]), CHANNELS[k], MAX_CHANNEL)));
            for (value, column, max) in limits {
                if value.abs() > max {
                    return Err(RecordError::OutOfRange {
                        line,
                        column,
                        value,
                        max,
                    });
                }
            }
        }
        let n = times.len();
        let span = to_f64(times[n - 1]) - to_f64(times[0]);
        let min = (MIN_SPACING_RATIO * span / (n - 1) as f64).max(MIN_SPACING);
        for (i, w) in times.windows(2).enumerate() {
            // The spacing as `T` computes it (an f32 record rounds its times).
            let spacing = to_f64(w[1] - w[0]);
            if spacing < min {
                return Err(RecordError::TooClose {
                    line: i + 2,
                    spacing,
                    min,
                });
            }
        }
        let second = natural_second_derivatives(&times, &values);
        let mut range = [(f64::INFINITY, f64::NEG_INFINITY); 6];
        for row in &values {
            for (r, v) in range.iter_mut().zip(row) {
                *r = (r.0.min(to_f64(*v)), r.1.max(to_f64(*v)));
            }
        }
        let t_max = T::max_value().map_or(f64::MAX, to_f64) * 0.25;
        for k in 0..n - 1 {
            let h = to_f64(times[k + 1]) - to_f64(times[k]);
            for ch in 0..6 {
                let (m0, m1) = (to_f64(second[k][ch]), to_f64(second[k + 1][ch]));
                // The rate |Δy/h| + (|M_k| + |M_k+1|) h/3 and acceleration max |M| must fit T
                // (a tiny absolute spacing of an f32 record overflows them).
                let dy = to_f64(values[k + 1][ch]) - to_f64(values[k][ch]);
                let rate = dy.abs() / h + (m0.abs() + m1.abs()) * h / 3.0;
                let acc = m0.abs().max(m1.abs());
                if rate.is_nan() || acc.is_nan() || rate.max(acc) > t_max {
                    return Err(RecordError::Overflow {
                        line: k + 2,
                        column: CHANNELS[ch],
                    });
                }
                let bound = spline_deviation(m0, m1) * h * h / 6.0;
                let max = MAX_OVERSHOOT * (range[ch].1 - range[ch].0);
                // Also refuses a NaN bound (an overflowed system).
                if bound.is_nan() || bound > max {
                    return Err(RecordError::Overshoot {
                        line: k + 2,
                        column: CHANNELS[ch],
                        bound,
                        max,
                    });
                }
            }
        }
        Ok(Self {
            times,
            values,
            second,
        })
    }

    /// Parses the CSV format of the [module docs](self).
    ///
    /// # Errors
    /// [`RecordError`] naming the 1-based line and the column.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{RecordError, RecordedMotion};
    /// let e = RecordedMotion::<f64>::from_csv_str("t,roll\n0,0\n1,0\n").unwrap_err();
    /// assert_eq!(e, RecordError::BadColumn { line: 1, position: 2 });
    /// ```
    pub fn from_csv_str(text: &str) -> Result<Self, RecordError> {
        // A byte-order mark (UTF-8 editors on Windows write one) is not part of the first
        // column name; the RAO loader drops it alike.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (header_line, header) = lines
            .next()
            .ok_or(RecordError::MissingColumn { column: "t" })?;
        // map[j] = channel of header column j (0 = t, 1..=6 = CHANNELS).
        let mut map: Vec<usize> = Vec::new();
        for (j, name) in header.split(',').enumerate() {
            let name = name.trim();
            let k = if name == "t" {
                Some(0)
            } else {
                CHANNELS.iter().position(|c| *c == name).map(|k| k + 1)
            };
            match k {
                Some(k) if !map.contains(&k) => map.push(k),
                _ => {
                    return Err(RecordError::BadColumn {
                        line: header_line,
                        position: j + 1,
                    })
                }
            }
        }
        if !map.contains(&0) {
            return Err(RecordError::MissingColumn { column: "t" });
        }
        let name_of = |k: usize| if k == 0 { "t" } else { CHANNELS[k - 1] };
        let mut times = Vec::new();
        let mut values = Vec::new();
        let mut lines_of = Vec::new();
        for (line, l) in lines {
            let mut fields = l.split(',');
            let mut row = [0.0_f64; 7];
            for &k in &map {
                let column = name_of(k);
                let f = fields
                    .next()
                    .ok_or(RecordError::MissingField { line, column })?;
                let v: f64 = f
                    .trim()
                    .parse()
                    .map_err(|_| RecordError::BadNumber { line, column })?;
                row[k] = v;
            }
            if fields.next().is_some() {
                return Err(RecordError::ExtraField { line });
            }
            times.push(lit::<T>(row[0]));
            let mut v = [T::zero(); 6];
            for (vi, r) in v.iter_mut().zip(&row[1..]) {
                *vi = lit(*r);
            }
            values.push(v);
            lines_of.push(line);
        }
        // Re-number the sample-index errors to CSV lines.
        Self::from_samples(times, values).map_err(|e| renumber(e, &lines_of))
    }

    /// First and last sample time \[s\].
    #[must_use]
    pub fn time_range(&self) -> (T, T) {
        // Both exist: construction requires at least two samples.
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always `false` (a record holds at least two samples); for clippy's `len` convention.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Interpolated `[value, rate, acceleration]` of each channel at `t` \[s\], clamped outside
    /// the record (end value, zero rate and acceleration). A NaN `t` gives the first sample.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::RecordedMotion;
    /// let r = RecordedMotion::<f64>::from_samples(vec![0.0, 1.0], vec![[0.0; 6], [1.0; 6]])?;
    /// assert_eq!(r.channels(5.0)[0], [1.0, 0.0, 0.0]);
    /// assert_eq!(r.channels(0.5)[3], [0.5, 1.0, 0.0]);
    /// # Ok::<(), ttas::ship::RecordError>(())
    /// ```
    #[must_use]
    pub fn channels(&self, t: T) -> [[T; 3]; 6] {
        let n = self.times.len();
        let (first, last) = self.time_range();
        let zero = T::zero();
        // `t != t` is NaN (RealField has no `is_nan`).
        #[allow(clippy::eq_op)]
        let nan = t != t;
        if nan || t < first || t > last {
            let k = if t > last { n - 1 } else { 0 };
            return self.values[k].map(|v| [v, zero, zero]);
        }
        // first ≤ t ≤ last: the interval k with t_k ≤ t ≤ t_k+1 exists, 0 ≤ k ≤ n − 2.
        let k = (self.times.partition_point(|&x| x <= t) - 1).min(n - 2);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let h = t1 - t0;
        let a = (t1 - t) / h;
        let b = (t - t0) / h;
        let six = lit::<T>(6.0);
        let three = lit::<T>(3.0);
        let mut out = [[zero; 3]; 6];
        for (c, o) in out.iter_mut().enumerate() {
            let (y0, y1) = (self.values[k][c], self.values[k + 1][c]);
            let (m0, m1) = (self.second[k][c], self.second[k + 1][c]);
            let value =
                a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / six;
            let rate = (y1 - y0) / h
                + (-(three * a * a - T::one()) * m0 + (three * b * b - T::one()) * m1) * h / six;
            let acc = a * m0 + b * m1;
            *o = [value, rate, acc];
        }
        out
    }
}

impl<T: Scalar> ShipMotionSource<T> for RecordedMotion<T> {
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        ShipMotion::from_channels(&self.channels(t))
    }
}

fn renumber(e: RecordError, lines: &[usize]) -> RecordError {
    let map = |i: usize| lines.get(i.wrapping_sub(1)).copied().unwrap_or(i);
    match e {
        RecordError::NotFinite {
            line,
            column,
            value,
        } => RecordError::NotFinite {
            line: map(line),
            column,
            value,
        },
        RecordError::NonMonotone {
            line,
            value,
            previous,
        } => RecordError::NonMonotone {
            line: map(line),
            value,
            previous,
        },
        RecordError::AngleOutOfRange {
            line,
            column,
            value,
        } => RecordError::AngleOutOfRange {
            line: map(line),
            column,
            value,
        },
        RecordError::TooClose { line, spacing, min } => RecordError::TooClose {
            line: map(line),
            spacing,
            min,
        },
        RecordError::OutOfRange {
            line,
            column,
            value,
            max,
        } => RecordError::OutOfRange {
            line: map(line),
            column,
            value,
            max,
        },
        RecordError::Overflow { line, column } => RecordError::Overflow {
            line: map(line),
            column,
        },
        RecordError::Overshoot {
            line,
            column,
            bound,
            max,
        } => RecordError::Overshoot {
            line: map(line),
            column,
            bound,
            max,
        },
        other => other,
    }
}

/// `max over a ∈ [0, 1] of |(a³ − a) m0 + (b³ − b) m1|`, `b = 1 − a`: the largest departure
/// of a spline interval from its chord, in units of `h²/6` (exact: the stationary points solve
/// `3 (m0 − m1) a² + 6 m1 a − (2 m1 + m0) = 0`; the ends contribute 0).
fn spline_deviation(m0: f64, m1: f64) -> f64 {
    // A NaN or overflowed m stays visible to the caller.
    if !(m0.is_finite() && m1.is_finite()) {
        return f64::NAN;
    }
    // Solved on m / max|m|: the discriminant (∝ m²) would underflow for |m| < 1e-154 and
    // hide the extremum (fuzz finding: values of 1e-236 m passed a 120-fold overshoot).
    let scale = m0.abs().max(m1.abs());
    if scale == 0.0 {
        return 0.0;
    }
    let (m0, m1) = (m0 / scale, m1 / scale);
    let f = |a: f64| {
        let b = 1.0 - a;
        ((a * a * a - a) * m0 + (b * b * b - b) * m1).abs()
    };
    let (qa, qb, qc) = (3.0 * (m0 - m1), 6.0 * m1, -(2.0 * m1 + m0));
    let mut best: f64 = 0.0;
    let mut try_root = |a: f64| {
        if (0.0..=1.0).contains(&a) {
            best = best.max(f(a));
        }
    };
    if qa.abs() <= 1e-12 * (qb.abs() + qc.abs()) {
        if qb != 0.0 {
            try_root(-qc / qb);
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let r = disc.sqrt();
            try_root((-qb + r) / (2.0 * qa));
            try_root((-qb - r) / (2.0 * qa));
        }
    }
    best * scale
}

/// Second derivatives of the natural cubic spline through `(times, values)` per channel
/// (Thomas algorithm on the tridiagonal system of the module docs; `times.len() ≥ 2`,
/// strictly increasing, so the system is strictly diagonally dominant).
fn natural_second_derivatives<T: Scalar>(times: &[T], values: &[[T; 6]]) -> Vec<[T; 6]> {
    let n = times.len();
    let zero = T::zero();
    let mut m = vec![[zero; 6]; n];
    if n < 3 {
        return m;
    }
    let two = lit::<T>(2.0);
    let six = lit::<T>(6.0);
    // Unknowns M_1 … M_{n−2}; forward sweep keeps the modified super-diagonal c' and rhs d'.
    let mut c_prime = vec![zero; n];
    let mut d_prime = vec![[zero; 6]; n];
    for i in 1..n - 1 {
        let h0 = times[i] - times[i - 1];
        let h1 = times[i + 1] - times[i];
        let sub = if i == 1 { zero } else { h0 };
        let diag = two * (h0 + h1) - sub * c_prime[i - 1];
        let sup = if i == n - 2 { zero } else { h1 };
        c_prime[i] = sup / diag;
        for ch in 0..6 {
            let r = six
                * ((values[i + 1][ch] - values[i][ch]) / h1
                    - (values[i][ch] - values[i - 1][ch]) / h0);
            d_prime[i][ch] = (r - sub * d_prime[i - 1][ch]) / diag;
        }
    }
    for i in (1..n - 1).rev() {
        for ch in 0..6 {
            m[i][ch] = d_prime[i][ch] - c_prime[i] * m[i + 1][ch];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sine_record(n: usize, t_end: f64) -> RecordedMotion<f64> {
        let times: Vec<f64> = (0..n).map(|i| t_end * i as f64 / (n - 1) as f64).collect();
        let values = times
            .iter()
            .map(|&t| {
                let s = (0.8 * t).sin();
                [0.05 * s, 0.1 * s, 0.02 * s, 0.3 * s, -0.2 * s, s]
            })
            .collect();
        RecordedMotion::from_samples(times, values).unwrap()
    }

    #[test]
    fn interpolates_knots_exactly() {
        let r = sine_record(41, 20.0);
        for (t, v) in r.times.iter().zip(&r.values) {
            let c = r.channels(*t);
            for ch in 0..6 {
                // Knot evaluation: a or b is 0 or 1, rounding only (values ≤ 1).
                assert!((c[ch][0] - v[ch]).abs() < 1e-14, "t = {t}");
            }
        }
    }

    #[test]
    fn natural_ends_and_c2_continuity_at_knots() {
        let r = sine_record(21, 10.0);
        let eps = 1e-9;
        for &t in &r.times[1..r.times.len() - 1] {
            let (lo, hi) = (r.channels(t - eps), r.channels(t + eps));
            for ch in 0..6 {
                // Across ε = 1e-9 each quantity moves by ≤ |next derivative|·2ε (< 1e-8 here);
                // a jump of the spline's piecewise formulas would be O(h²·M) ≈ 1e-2.
                assert!((lo[ch][0] - hi[ch][0]).abs() < 1e-8);
                assert!((lo[ch][1] - hi[ch][1]).abs() < 1e-7);
                assert!((lo[ch][2] - hi[ch][2]).abs() < 1e-6);
            }
        }
        assert!(r.second[0]
            .iter()
            .chain(r.second.last().unwrap())
            .all(|&x| x == 0.0));
    }

    #[test]
    fn converges_to_a_smooth_signal_fourth_order_inside() {
        // Interior error of the spline to sin(0.8 t) scales as h⁴; the natural ends add an
        // O(h²) error that decays away from the ends, so we measure on the middle third.
        let err = |n: usize| {
            let r = sine_record(n, 30.0);
            (0..=200)
                .map(|i| 10.0 + 10.0 * f64::from(i) / 200.0)
                .map(|t| (r.channels(t)[5][0] - (0.8 * t).sin()).abs())
                .fold(0.0_f64, f64::max)
        };
        let (e1, e2) = (err(31), err(61));
        let slope = (e1 / e2).log2();
        assert!(
            slope > 3.5 && slope < 4.5,
            "slope {slope}, errors {e1} {e2}"
        );
    }

    #[test]
    // Exact: clamping returns the stored end sample and literal zeros, no arithmetic.
    #[allow(clippy::float_cmp)]
    fn clamps_outside_and_handles_nan() {
        let r = sine_record(11, 5.0);
        let last = *r.values.last().unwrap();
        let c = r.channels(100.0);
        for ch in 0..6 {
            assert_eq!(c[ch], [last[ch], 0.0, 0.0]);
        }
        assert_eq!(r.channels(f64::NAN)[1], [r.values[0][1], 0.0, 0.0]);
        assert_eq!(r.channels(-1.0)[1], [r.values[0][1], 0.0, 0.0]);
    }

    #[test]
    fn works_in_f32() {
        let r = RecordedMotion::<f32>::from_csv_str("t,angle_y\n0,0\n1,0.1\n2,0\n3,-0.1\n4,0\n")
            .unwrap();
        let s = r.ship_motion(1.0);
        assert!((s.angle.y - 0.1).abs() < 1e-6);
        // Symmetric data about t = 1: the spline's slope there is 0 only approximately
        // (natural ends break the symmetry); it must be far below the chord slope 0.1.
        assert!(s.angle_rate.y.abs() < 0.05);
    }

    #[test]
    fn csv_errors_name_line_and_column() {
        type R = RecordedMotion<f64>;
        assert_eq!(
            R::from_csv_str("").unwrap_err(),
            RecordError::MissingColumn { column: "t" }
        );
        assert_eq!(
            R::from_csv_str("angle_x\n0\n").unwrap_err(),
            RecordError::MissingColumn { column: "t" }
        );
        assert_eq!(
            R::from_csv_str("# c\nt,t\n").unwrap_err(),
            RecordError::BadColumn {
                line: 2,
                position: 2
            }
        );
        assert_eq!(
            R::from_csv_str("t,x\n0,1\n1\n").unwrap_err(),
            RecordError::MissingField {
                line: 3,
                column: "x"
            }
        );
        assert_eq!(
            R::from_csv_str("t,x\n0,1,2\n").unwrap_err(),
            RecordError::ExtraField { line: 2 }
        );
        assert_eq!(
            R::from_csv_str("t,x\n0,1\n\n# gap\n0,2\n").unwrap_err(),
            RecordError::NonMonotone {
                line: 5,
                value: 0.0,
                previous: 0.0
            }
        );
        assert!(matches!(
            R::from_csv_str("t,z\n0,inf\n").unwrap_err(),
            RecordError::NotFinite {
                line: 2,
                column: "z",
                ..
            }
        ));
        assert_eq!(
            R::from_csv_str("t,angle_y\n0,0\n1,2\n").unwrap_err(),
            RecordError::AngleOutOfRange {
                line: 3,
                column: "angle_y",
                value: 2.0
            }
        );
        assert_eq!(
            R::from_csv_str("t\n0\n").unwrap_err(),
            RecordError::TooShort { count: 1 }
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Rates and accelerations are the derivatives of the interpolant: central finite
        /// differences of the value (and of the rate) agree.
        #[test]
        fn derivatives_match_finite_differences(
            steps in prop::collection::vec(0.05f64..2.0, 2..12),
            ys in prop::collection::vec(-1.0f64..1.0, 12),
            frac in 0.02f64..0.98,
        ) {
            let mut times = vec![0.0];
            for h in &steps {
                times.push(times.last().unwrap() + h);
            }
            let values: Vec<[f64; 6]> = (0..times.len())
                .map(|i| [ys[i] * 0.5, ys[(i + 3) % 12], 0.0, ys[(i + 7) % 12], 0.0, 1.0])
                .collect();
            let r = RecordedMotion::from_samples(times.clone(), values).unwrap();
            let t = frac * times.last().unwrap();
            // Stay clear of knots: the spline is only C² there, so FD across a knot of the
            // second derivative would see the jump of the third.
            let near_knot = times.iter().any(|&k| (k - t).abs() < 1e-3);
            prop_assume!(!near_knot);
            let d = 1e-5;
            let (lo, mid, hi) = (r.channels(t - d), r.channels(t), r.channels(t + d));
            for ch in 0..6 {
                // Central differences: truncation ~ d²·|S'''| ≤ 1e-10·(|M| / h ≲ 1e3),
                // rounding ~ 1e-16/d ≈ 1e-11.
                let fd1 = (hi[ch][0] - lo[ch][0]) / (2.0 * d);
                let fd2 = (hi[ch][1] - lo[ch][1]) / (2.0 * d);
                prop_assert!((fd1 - mid[ch][1]).abs() < 1e-6 * (1.0 + mid[ch][1].abs()));
                prop_assert!((fd2 - mid[ch][2]).abs() < 1e-5 * (1.0 + mid[ch][2].abs()));
            }
        }

        /// Linear data are reproduced exactly, with constant rate and zero acceleration.
        #[test]
        fn reproduces_linear_data(
            slope in -0.25f64..0.25, offset in -0.5f64..0.5, t in 0.0f64..4.0,
        ) {
            let times = vec![0.0, 0.7, 1.1, 2.5, 4.0];
            let values = times.iter().map(|&s| [offset + slope * s; 6]).collect();
            let r = RecordedMotion::from_samples(times, values).unwrap();
            let c = r.channels(t);
            // Linear data: the tridiagonal right-hand side is zero up to the rounding of the
            // divided differences (~1e-16/h² ≲ 1e-14 with h ≥ 0.4), so M ≈ 0 (a wrong system
            // would give M of the size of the data's curvature, here exactly none).
            prop_assert!((c[0][0] - (offset + slope * t)).abs() < 1e-14);
            prop_assert!((c[0][1] - slope).abs() < 1e-13);
            prop_assert!(c[0][2].abs() < 1e-12);
        }
    }
}
