//! Swing metrics of the paper's study (§5) as streaming, allocation-free meters.
//!
//! ```text
//! swing amplitude   = mean of |x| over the local extrema of the sampled record
//! trajectory extent = max(range(xP − xD), range(yP − yD))
//! reduction         = 100·(1 − with / without)   [%]
//! ```
//!
//! A local extremum is an interior sample where the last non-zero difference `x_i − x_{i−1}`
//! and the next non-zero difference change sign; a plateau between them counts once. A record without any extremum (monotone, constant) reports `max |x|`.
//!
//! About the mean (a record offset by a steady bias, e.g. a payload held off the vertical by a
//! biased attitude sensor), the amplitude is read from the same extrema without the offset:
//!
//! ```text
//! amplitude about the mean = (mean of the maxima − mean of the minima) / 2
//! ```
//!
//! which for `c + a·sin(ωt)` is `a` whatever `c`; a record without both a maximum and a
//! minimum reports half its range.

use crate::scalar::Scalar;

/// Streaming swing-amplitude meter: feed samples in time order with [`AmplitudeMeter::push`].
///
/// # Example
/// ```
/// use ttas::metrics::AmplitudeMeter;
/// let mut m = AmplitudeMeter::new();
/// for k in 0..1000 {
///     m.push((k as f64 * 0.01).sin() * 2.0);
/// }
/// assert!((m.amplitude().unwrap() - 2.0).abs() < 1e-3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmplitudeMeter<T: Scalar> {
    prev: Option<T>,
    prev_diff: Option<T>,
    sum: T,
    count: u64,
    max_abs: Option<T>,
    /// Sum and count of the maxima, then of the minima (the amplitude about the mean).
    maxima: (T, u64),
    minima: (T, u64),
    range: RangeMeter<T>,
}

impl<T: Scalar> Default for AmplitudeMeter<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> AmplitudeMeter<T> {
    /// An empty meter.
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::metrics::AmplitudeMeter::<f64>::new().amplitude(), None);
    /// ```
    #[must_use]
    pub fn new() -> Self {
        Self {
            prev: None,
            prev_diff: None,
            sum: T::zero(),
            count: 0,
            max_abs: None,
            maxima: (T::zero(), 0),
            minima: (T::zero(), 0),
            range: RangeMeter::new(),
        }
    }

    /// Adds the next sample (non-finite samples are ignored).
    pub fn push(&mut self, x: T) {
        if !x.is_finite() {
            return;
        }
        self.max_abs = Some(self.max_abs.map_or(x.abs(), |m| m.max(x.abs())));
        self.range.push(x);
        if let Some(p) = self.prev {
            let d = x - p;
            // An extremum is where the last non-zero slope changes sign; a plateau between the
            // two slopes is one extremum (its value is `p`).
            if d != T::zero() {
                if let Some(pd) = self.prev_diff
                    && (pd > T::zero()) != (d > T::zero())
                {
                    self.sum += p.abs();
                    self.count += 1;
                    let side = if pd > T::zero() {
                        &mut self.maxima
                    } else {
                        &mut self.minima
                    };
                    side.0 += p;
                    side.1 += 1;
                }
                self.prev_diff = Some(d);
            }
        }
        self.prev = Some(x);
    }

    /// Number of local extrema found so far.
    #[must_use]
    pub fn extrema(&self) -> u64 {
        self.count
    }

    /// Mean |x| over the local extrema; `max |x|` if there were none; `None` if no sample.
    #[must_use]
    pub fn amplitude(&self) -> Option<T> {
        if self.count > 0 {
            let n: T = nalgebra::convert(self.count as f64);
            Some(self.sum / n)
        } else {
            self.max_abs
        }
    }

    /// The amplitude about the mean: `(mean of the maxima − mean of the minima) / 2`; half the
    /// range without both a maximum and a minimum; `None` if no sample.
    ///
    /// # Example
    /// ```
    /// use ttas::metrics::AmplitudeMeter;
    /// let mut m = AmplitudeMeter::new();
    /// for k in 0..1000 {
    ///     m.push(0.5 + 2.0 * (k as f64 * 0.01).sin());
    /// }
    /// assert!((m.amplitude_about_mean().unwrap() - 2.0).abs() < 1e-3);
    /// ```
    #[must_use]
    pub fn amplitude_about_mean(&self) -> Option<T> {
        let two: T = nalgebra::convert(2.0);
        match (self.maxima, self.minima) {
            ((hi, nh), (lo, nl)) if nh > 0 && nl > 0 => {
                let nh: T = nalgebra::convert(nh as f64);
                let nl: T = nalgebra::convert(nl as f64);
                Some((hi / nh - lo / nl) / two)
            }
            _ => Some(self.range.range()? / two),
        }
    }
}

/// Streaming range meter (`max − min`).
///
/// # Example
/// ```
/// let mut r = ttas::metrics::RangeMeter::new();
/// for x in [1.0, -2.0, 0.5] { r.push(x); }
/// assert_eq!(r.range(), Some(3.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RangeMeter<T: Scalar> {
    min: Option<T>,
    max: Option<T>,
}

impl<T: Scalar> Default for RangeMeter<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> RangeMeter<T> {
    /// An empty meter.
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::metrics::RangeMeter::<f32>::new().range(), None);
    /// ```
    #[must_use]
    pub fn new() -> Self {
        Self {
            min: None,
            max: None,
        }
    }
    /// Adds a sample (non-finite samples are ignored).
    pub fn push(&mut self, x: T) {
        if !x.is_finite() {
            return;
        }
        self.min = Some(self.min.map_or(x, |m| m.min(x)));
        self.max = Some(self.max.map_or(x, |m| m.max(x)));
    }
    /// `max − min`, `None` before the first sample.
    #[must_use]
    pub fn range(&self) -> Option<T> {
        Some(self.max? - self.min?)
    }
    /// Smallest sample.
    #[must_use]
    pub fn min(&self) -> Option<T> {
        self.min
    }
    /// Largest sample.
    #[must_use]
    pub fn max(&self) -> Option<T> {
        self.max
    }
}

/// The paper's three measures of one run: θ amplitude, ψ amplitude and trajectory extent.
///
/// # Example
/// ```
/// use ttas::metrics::SwingMeter;
/// let mut m = SwingMeter::new();
/// for k in 0..500 {
///     let t = k as f64 * 0.02;
///     m.push(0.1 * t.sin(), 0.05 * t.cos(), 0.2 * t.sin(), 0.1 * t.cos());
/// }
/// let s = m.summary().unwrap();
/// assert!((s.theta_amplitude - 0.1).abs() < 1e-3);
/// assert!((s.extent - 0.4).abs() < 1e-3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwingMeter<T: Scalar> {
    theta: AmplitudeMeter<T>,
    psi: AmplitudeMeter<T>,
    x: RangeMeter<T>,
    y: RangeMeter<T>,
}

/// The three measures of one run (see [`SwingMeter`]).
///
/// # Example
/// ```
/// use ttas::metrics::SwingSummary;
/// let without = SwingSummary { theta_amplitude: 0.1_f64, psi_amplitude: 0.2, extent: 0.3 };
/// let with = SwingSummary { theta_amplitude: 0.01, psi_amplitude: 0.02, extent: 0.03 };
/// let r = with.reduction_from(&without);
/// assert!((r.theta_amplitude - 90.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SwingSummary<T: Scalar> {
    /// Mean |θ| over its extrema \[rad\] (or a reduction in %, see [`SwingSummary::reduction_from`]).
    pub theta_amplitude: T,
    /// Mean |ψ| over its extrema \[rad\] (or %).
    pub psi_amplitude: T,
    /// Larger of the x and y ranges of the payload relative to the jib head \[m\] (or %).
    pub extent: T,
}

impl<T: Scalar> SwingSummary<T> {
    /// Reductions `100·(1 − self/without)` in percent, field by field (positive: smaller than
    /// `without`).
    #[must_use]
    pub fn reduction_from(&self, without: &Self) -> Self {
        Self {
            theta_amplitude: reduction_pct(self.theta_amplitude, without.theta_amplitude),
            psi_amplitude: reduction_pct(self.psi_amplitude, without.psi_amplitude),
            extent: reduction_pct(self.extent, without.extent),
        }
    }
}

/// `100·(1 − with/without)` \[%\].
///
/// # Example
/// ```
/// assert_eq!(ttas::metrics::reduction_pct(1.0, 4.0), 75.0);
/// ```
#[must_use]
pub fn reduction_pct<T: Scalar>(with: T, without: T) -> T {
    let hundred: T = nalgebra::convert(100.0);
    hundred * (T::one() - with / without)
}

impl<T: Scalar> SwingMeter<T> {
    /// An empty meter.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::metrics::SwingMeter::<f64>::new().summary().is_none());
    /// ```
    #[must_use]
    pub fn new() -> Self {
        Self {
            theta: AmplitudeMeter::new(),
            psi: AmplitudeMeter::new(),
            x: RangeMeter::new(),
            y: RangeMeter::new(),
        }
    }
    /// Adds one sample: the angles and the payload position relative to the jib head
    /// (`xP − xD`, `yP − yD`).
    pub fn push(&mut self, theta: T, psi: T, dx: T, dy: T) {
        self.theta.push(theta);
        self.psi.push(psi);
        self.x.push(dx);
        self.y.push(dy);
    }
    /// The three measures, `None` before the first sample.
    #[must_use]
    pub fn summary(&self) -> Option<SwingSummary<T>> {
        Some(SwingSummary {
            theta_amplitude: self.theta.amplitude()?,
            psi_amplitude: self.psi.amplitude()?,
            extent: self.x.range()?.max(self.y.range()?),
        })
    }
    /// The three measures with the angles' amplitudes about their means
    /// ([`AmplitudeMeter::amplitude_about_mean`]; the extent is a range, the same either way),
    /// `None` before the first sample.
    #[must_use]
    pub fn summary_about_mean(&self) -> Option<SwingSummary<T>> {
        Some(SwingSummary {
            theta_amplitude: self.theta.amplitude_about_mean()?,
            psi_amplitude: self.psi.amplitude_about_mean()?,
            extent: self.x.range()?.max(self.y.range()?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitude_of_sampled_sine_counts_each_extremum_once() {
        // 10 periods of 0.3 sin(t) sampled at 0.02 s: 20 extrema, each within
        // 0.3·(1 − cos(0.01)) ≈ 1.5e-5 of 0.3 (the sample nearest the peak).
        let mut m = AmplitudeMeter::new();
        let n = (10.0 * core::f64::consts::TAU / 0.02) as usize;
        for k in 0..n {
            m.push(0.3 * (k as f64 * 0.02 + 0.1).sin());
        }
        assert_eq!(m.extrema(), 20);
        assert!((m.amplitude().unwrap() - 0.3).abs() < 2e-5);
    }

    #[test]
    fn plateau_is_one_extremum_and_monotone_record_reports_max() {
        let mut m = AmplitudeMeter::new();
        for x in [0.0, 1.0, 2.0, 2.0, 2.0, 1.0, 0.0, 0.0, 0.5, 0.5, 1.0] {
            m.push(x);
        }
        // One maximum (the plateau at 2) and one minimum (the plateau at 0); the plateau at
        // 0.5 inside a rise is no extremum.
        assert_eq!(m.extrema(), 2);
        assert_eq!(m.amplitude(), Some(1.0));
        let mut mono = AmplitudeMeter::new();
        for x in [0.0, -1.0, -3.0] {
            mono.push(x);
        }
        assert_eq!(mono.extrema(), 0);
        assert_eq!(mono.amplitude(), Some(3.0));
        // Without both a maximum and a minimum: half the range.
        assert_eq!(mono.amplitude_about_mean(), Some(1.5));
    }

    #[test]
    fn amplitude_about_the_mean_removes_the_offset() {
        // 1 + [0, 2, 0, -1, 0, 3, 0]: maxima 3 and 4 (mean 3.5), minimum 0; about zero the
        // mean |x| over the extrema is (3 + 0 + 4) / 3, about the mean (3.5 − 0) / 2.
        let mut m = AmplitudeMeter::new();
        for x in [0.0, 2.0, 0.0, -1.0, 0.0, 3.0, 0.0] {
            m.push(1.0 + x);
        }
        assert_eq!(m.extrema(), 3);
        assert_eq!(m.amplitude(), Some(7.0 / 3.0));
        assert_eq!(m.amplitude_about_mean(), Some(1.75));
    }
}
