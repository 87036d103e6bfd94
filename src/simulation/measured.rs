//! A measured run: one closed-loop run ([`simulate`]) with the paper's swing measures taken over
//! a window `t ≥ from` ([`SwingMeter`]), and the reductions of a controlled run against its
//! uncontrolled twin (the same model, initial state and window).
//!
//! ```text
//! window            = the samples with t ≥ window start  (Window::at, or Window::from_sample:
//!                     t ≥ from − Δt/2, so that the sample at `from` counts whatever its rounding)
//! θ, ψ amplitude    = mean |x| over the local extrema in the window        (Centre::Zero)
//!                   = (mean of the maxima − mean of the minima) / 2        (Centre::Mean)
//! trajectory extent = max(range(xP − xD), range(yP − yD)) in the window
//! reduction         = 100·(1 − controlled / uncontrolled)   [%]
//! ```
//!
//! Over the whole run (the [`SimReport`]): the actual tagline tensions' range, the smallest hoist
//! tension, the samples with a command at a bound (saturated) and those at which the law gave
//! up swing reduction for the hoist floor. Nothing here allocates.

use crate::control::TensionLaw;
use crate::metrics::{SwingMeter, SwingSummary};
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::swing::{SwingModel, SwingState};

use super::config::SimConfig;
use super::report::{SimError, SimReport};
use super::run::simulate;
use super::sample::Sample;

/// Where the amplitudes of θ and ψ are measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Centre {
    /// About zero: the mean |x| over the extrema (the paper's measure).
    #[default]
    Zero,
    /// About the record's mean: half the difference of the mean maximum and the mean minimum
    /// (a steady offset, e.g. from a biased attitude sensor, is not counted as swing).
    Mean,
}

/// The measured window of a run: the samples with `t ≥ start`.
///
/// # Example
/// ```
/// use ttas::simulation::{SimConfig, Window};
/// let w = Window::from_sample(30.0, &SimConfig::paper(60.0)?);
/// assert!(w.contains(29.995) && !w.contains(29.985));
/// assert!(!Window::at(30.0).contains(29.995));
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window<T: Scalar> {
    start: T,
}

impl<T: Scalar> Window<T> {
    /// The samples with `t ≥ start` exactly.
    #[must_use]
    pub fn at(start: T) -> Self {
        Self { start }
    }
    /// The samples from the one at `from` on: `t ≥ from − Δt/2` with `Δt` the controller sample
    /// period of `config` (sample times are `k·Δt` computed as a product; the half-sample slack
    /// keeps the sample at `from` whatever the rounding).
    #[must_use]
    pub fn from_sample(from: T, config: &SimConfig<T>) -> Self {
        let half: T = nalgebra::convert(0.5);
        Self {
            start: from - half * config.sample_period(),
        }
    }
    /// The window's first time \[s\].
    #[must_use]
    pub fn start(&self) -> T {
        self.start
    }
    /// Whether a sample at `t` is measured.
    #[must_use]
    pub fn contains(&self, t: T) -> bool {
        t >= self.start
    }
}

/// The measures of one run over its window, beside its report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredRun<T: Scalar> {
    /// The run's report (over the whole run).
    pub report: SimReport<T>,
    /// Samples of the whole run.
    pub samples: u64,
    /// Samples in the window.
    pub window_samples: u64,
    meter: SwingMeter<T>,
    max_abs: Option<[T; 2]>,
}

/// What a controlled run achieved against its uncontrolled twin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reductions<T: Scalar> {
    /// Reductions of θ, ψ amplitude and trajectory extent \[%\].
    pub reduction: SwingSummary<T>,
    /// The smallest of the three \[%\] (NaN if any is NaN).
    pub worst: T,
}

impl<T: Scalar> MeasuredRun<T> {
    /// The three measures over the window about `centre`; `None` when the run ended before it.
    #[must_use]
    pub fn summary(&self, centre: Centre) -> Option<SwingSummary<T>> {
        match centre {
            Centre::Zero => self.meter.summary(),
            Centre::Mean => self.meter.summary_about_mean(),
        }
    }
    /// Largest `|θ|` and `|ψ|` over the window \[rad\]; `None` when the window is empty.
    #[must_use]
    pub fn max_abs_angles(&self) -> Option<[T; 2]> {
        self.max_abs
    }
    /// Reductions of this run against the uncontrolled `twin`, both about `centre`; `None` when
    /// either has no measure.
    #[must_use]
    pub fn reductions(&self, twin: &Self, centre: Centre) -> Option<Reductions<T>> {
        let reduction = self.summary(centre)?.reduction_from(&twin.summary(centre)?);
        let r = [
            reduction.theta_amplitude,
            reduction.psi_amplitude,
            reduction.extent,
        ];
        let worst = if r.iter().any(|x| x.partial_cmp(x).is_none()) {
            T::zero() / T::zero()
        } else {
            r[0].min(r[1]).min(r[2])
        };
        Some(Reductions { reduction, worst })
    }
    /// The actual tagline tensions' range over the run `(min, max)` \[N\].
    #[must_use]
    pub fn tension_range(&self) -> (T, T) {
        (self.report.min_tension, self.report.max_tension)
    }
    /// Smallest hoist tension over the run \[N\].
    #[must_use]
    pub fn min_hoist_tension(&self) -> T {
        self.report.min_hoist_tension
    }
    /// Samples with a command at a tension bound ([`SimReport::saturated_samples`]).
    #[must_use]
    pub fn saturated_samples(&self) -> u64 {
        self.report.saturated_samples
    }
    /// Samples at which the law gave up swing reduction for the hoist floor
    /// ([`SimReport::floor_limited_samples`]).
    #[must_use]
    pub fn floor_limited_samples(&self) -> u64 {
        self.report.floor_limited_samples
    }
}

/// One run of `law` from `initial` under `config`, measured over `window`; `observer` sees every
/// sample of the whole run as [`simulate`]'s does.
///
/// # Errors
/// As [`simulate`].
///
/// # Example
/// ```
/// use ttas::control::{AllocationSettings, NoControl, Tracking, TrackingGains};
/// use ttas::simulation::{measure, Centre, SimConfig, Window};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(
///     ttas::crane::Crane::paper(),
///     ttas::payload::Payload::paper(),
///     HoistProfile::constant(1.2)?,
///     ttas::ship::SineExcitation::paper_condition(1)?,
/// );
/// let config = SimConfig::paper(10.0)?;
/// let window = Window::from_sample(5.0, &config);
/// let none = measure(&model, &mut NoControl, SwingState::zeros(), &config, window, &mut |_| {})?;
/// let mut law = Tracking::new(
///     AllocationSettings::paper(),
///     TrackingGains::default_for(0.1, 0.02)?,
///     0.02,
/// )?;
/// let with = measure(&model, &mut law, SwingState::zeros(), &config, window, &mut |_| {})?;
/// let r = with.reductions(&none, Centre::Zero).unwrap();
/// assert!(r.worst > 90.0);
/// assert_eq!(with.window_samples, 251);
/// # Ok::<(), ttas::Error>(())
/// ```
pub fn measure<T, S, L, O>(
    model: &SwingModel<T, S>,
    law: &mut L,
    initial: SwingState<T>,
    config: &SimConfig<T>,
    window: Window<T>,
    observer: &mut O,
) -> Result<MeasuredRun<T>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
    O: FnMut(&Sample<T>) + ?Sized,
{
    let mut meter = SwingMeter::new();
    let mut max_abs: Option<[T; 2]> = None;
    let (mut samples, mut window_samples) = (0_u64, 0_u64);
    let report = simulate(model, law, initial, config, &mut |s: &Sample<T>| {
        samples += 1;
        if window.contains(s.t) {
            window_samples += 1;
            let (th, ps) = (s.swing[0].abs(), s.swing[1].abs());
            max_abs = Some(max_abs.map_or([th, ps], |[a, b]| [a.max(th), b.max(ps)]));
            meter.push(
                s.swing[0],
                s.swing[1],
                s.payload.x - s.jib_head.x,
                s.payload.y - s.jib_head.y,
            );
        }
        observer(s);
    })?;
    Ok(MeasuredRun {
        report,
        samples,
        window_samples,
        meter,
        max_abs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::NoControl;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::ShipMotion;
    use crate::swing::HoistProfile;

    /// The measured run against a hand computation on the same samples: a free pendulum from a
    /// small swing on a still ship, its window's θ record taken from the observer and reduced by
    /// hand (extrema by sign change, the mean of their |θ|; the maxima's and minima's means).
    #[test]
    fn the_window_and_the_measures_match_a_hand_computation() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            ShipMotion::<f64>::at_rest(),
        );
        let config = SimConfig::paper(6.0).unwrap();
        let window = Window::from_sample(2.0, &config);
        let mut rec = Vec::new();
        let m = measure(
            &model,
            &mut NoControl,
            SwingState::new(0.05, 0.03, 0.0, 0.0),
            &config,
            window,
            &mut |s: &Sample<f64>| rec.push((s.t, s.swing[0])),
        )
        .unwrap();
        assert_eq!(m.samples as usize, rec.len());
        assert_eq!(m.samples, 301);
        // 2.0 s is sample 100: samples 100..=300 are in the window.
        assert_eq!(m.window_samples, 201);
        let th: Vec<f64> = rec[100..].iter().map(|r| r.1).collect();
        let (mut ext, mut hi, mut lo) = (vec![], vec![], vec![]);
        for k in 1..th.len() - 1 {
            let (a, b) = (th[k] - th[k - 1], th[k + 1] - th[k]);
            if a > 0.0 && b < 0.0 {
                hi.push(th[k]);
                ext.push(th[k].abs());
            } else if a < 0.0 && b > 0.0 {
                lo.push(th[k]);
                ext.push(th[k].abs());
            }
        }
        // A 1.2 m pendulum (period ≈ 2.2 s) over 4 s: at least three extrema.
        assert!(ext.len() >= 3, "{ext:?}");
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let zero = m.summary(Centre::Zero).unwrap();
        let about = m.summary(Centre::Mean).unwrap();
        // Same samples, same sums, in the same order: equal to rounding of the division.
        assert!((zero.theta_amplitude - mean(&ext)).abs() < 1e-15);
        assert!((about.theta_amplitude - (mean(&hi) - mean(&lo)) / 2.0).abs() < 1e-15);
        let max = th.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        // The same samples' largest |θ|: bit for bit.
        assert_eq!(m.max_abs_angles().unwrap()[0].to_bits(), max.to_bits());
        // Against itself: every reduction is 0 %.
        let r = m.reductions(&m, Centre::Zero).unwrap();
        assert!(r.worst.abs() < 1e-12, "{}", r.worst);
    }

    #[test]
    fn a_run_ended_before_its_window_has_no_measure() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            ShipMotion::<f64>::at_rest(),
        );
        let config = SimConfig::paper(1.0).unwrap();
        let m = measure(
            &model,
            &mut NoControl,
            SwingState::zeros(),
            &config,
            Window::at(5.0),
            &mut |_: &Sample<f64>| {},
        )
        .unwrap();
        assert_eq!(m.window_samples, 0);
        assert!(m.summary(Centre::Zero).is_none() && m.max_abs_angles().is_none());
        assert!(m.reductions(&m, Centre::Mean).is_none());
    }
}
