//! What the sensed loop's study commands (`bias-estimation`, `bus-timing`, `hoist-floor`,
//! `noise-budget`, `sensing-errors`) share: the study's nine regular cases, the tracking law and
//! the estimator settings they run, one run from rest measured over a window, the typical
//! suite with one error on top, and the tallies they print.
//!
//! ```text
//! regular cases   = Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, Table 1 payload, from rest
//! tracking law    = TrackingGains::default_for(τ = 0.1 s, Δt = 0.02 s), AllocationSettings::paper
//! estimator       = EstimatorSettings::paper with process noise 1e-5 rad²/s³
//! window          = the samples from the one at `from` on (Window::from_sample)
//! command step    = rms over the window of T_k(t_i) − T_k(t_{i−1}), every line k
//! ```

use ttas::control::{AllocationSettings, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::metrics::SwingSummary;
use ttas::payload::Payload;
use ttas::sensors::{ChannelSpec, MruChannel, SensorSuite};
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{measure, Centre, Sample, Sensing, SimConfig, SimReport, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

/// The studies' error: whatever failed, as text.
pub(crate) type Error = Box<dyn std::error::Error>;

/// A study's failure as the command's: a run or its output failed (exit status 1).
pub(crate) fn failed_as_cli(r: Result<(), Error>) -> Result<(), crate::error::CliError> {
    r.map_err(|e| crate::error::CliError::Failed(e.to_string()))
}

/// The sensor suite's noise seed in every study.
pub(crate) const SEED: u64 = 1146;

/// One regular case: its label (`C2 l=1.2`) and its model.
pub(crate) type RegularCase = (String, SwingModel<f64, SineExcitation<f64>>);

/// The study's regular cases, Condition by Condition, each rope length in turn.
pub(crate) fn regular_cases() -> Result<Vec<RegularCase>, Error> {
    let mut cases = Vec::new();
    for condition in 1..=3 {
        for l in [0.6, 1.2, 1.8] {
            let model = SwingModel::new(
                Crane::paper(),
                Payload::paper(),
                HoistProfile::constant(l)?,
                SineExcitation::paper_condition(condition)?,
            );
            cases.push((format!("C{condition} l={l:.1}"), model));
        }
    }
    Ok(cases)
}

/// The studies' tracking law on the allocation `settings`.
pub(crate) fn tracking(settings: AllocationSettings<f64>) -> Result<Tracking<f64>, Error> {
    Ok(Tracking::new(
        settings,
        TrackingGains::default_for(0.1, 0.02)?,
        0.02,
    )?)
}

/// The studies' estimator settings.
pub(crate) fn estimator() -> Result<EstimatorSettings<f64>, Error> {
    Ok(EstimatorSettings::paper().with_process_noise(1e-5)?)
}

/// `SimConfig::paper(duration)` with `sensing` and a loop latency \[s\].
pub(crate) fn sensed(
    duration: f64,
    sensing: Sensing<f64>,
    latency: f64,
) -> Result<SimConfig<f64>, Error> {
    Ok(SimConfig::paper(duration)?
        .with_sensing(sensing)
        .with_loop_latency(latency)?)
}

/// One run from rest, measured over the samples from `from` on: the summary about zero and the
/// run's report; `observer` sees each sample of that window.
pub(crate) fn run_observed<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
    from: f64,
    observer: &mut dyn FnMut(&Sample<f64>),
) -> Result<(SwingSummary<f64>, SimReport<f64>), Error> {
    let window = Window::from_sample(from, config);
    let m = measure(
        model,
        law,
        SwingState::zeros(),
        config,
        window,
        &mut |s: &Sample<f64>| {
            if window.contains(s.t) {
                observer(s);
            }
        },
    )?;
    Ok((m.summary(Centre::Zero).ok_or("no samples")?, m.report))
}

/// [`run_observed`] with no observer.
pub(crate) fn run<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
    from: f64,
) -> Result<(SwingSummary<f64>, SimReport<f64>), Error> {
    run_observed(model, law, config, from, &mut |_| {})
}

/// The MRU's channels in the order of `Mru::channel_specs`.
const MRU_CHANNELS: [MruChannel; 7] = [
    MruChannel::AngleX,
    MruChannel::AngleY,
    MruChannel::RateX,
    MruChannel::RateY,
    MruChannel::AccelerationX,
    MruChannel::AccelerationY,
    MruChannel::AccelerationZ,
];

/// `suite` with a bias of `bias` \[rad\] on the MRU's attitude `axes`.
pub(crate) fn mru_bias(
    suite: SensorSuite<f64>,
    axes: &[MruChannel],
    bias: f64,
) -> Result<SensorSuite<f64>, Error> {
    let mut mru = *suite.mru();
    for &a in axes {
        mru = mru.with_channel(a, mru.channel_specs()[a as usize].with_bias(bias)?);
    }
    Ok(suite.with_mru(mru))
}

/// `suite` with a zero offset \[m\] on the encoders of `lines` (0 the hoist, 1–3 the taglines).
pub(crate) fn encoder_offset(
    suite: SensorSuite<f64>,
    lines: &[usize],
    offset: f64,
) -> Result<SensorSuite<f64>, Error> {
    let mut e = *suite.encoders();
    for &l in lines {
        e = e.with_line_length(l, e.line_specs()[l].with_bias(offset)?)?;
    }
    Ok(suite.with_encoders(e))
}

/// `suite` with a gain error `gain` (fraction) on every load cell.
pub(crate) fn cell_gain(suite: SensorSuite<f64>, gain: f64) -> Result<SensorSuite<f64>, Error> {
    let mut c = *suite.load_cells();
    for k in 0..4 {
        c = c.with_cell(k, c.cell_specs()[k].with_scale(gain)?)?;
    }
    Ok(suite.with_load_cells(c))
}

/// Which sensors [`noise_times`] scales: the MRU, the encoders (lengths and speeds), the load
/// cells, the rope-angle sensor.
pub(crate) type NoiseOn = [bool; 4];

/// Every sensor.
pub(crate) const EVERY_SENSOR: NoiseOn = [true; 4];

/// `suite` with the noise of every channel of the sensors `on` × `factor`.
pub(crate) fn noise_times(
    suite: SensorSuite<f64>,
    factor: f64,
    on: NoiseOn,
) -> Result<SensorSuite<f64>, ttas::ParamError> {
    let scale = |c: ChannelSpec<f64>| c.with_noise_factor(factor);
    let mut out = suite;
    if on[0] {
        let mut m = *suite.mru();
        for ch in MRU_CHANNELS {
            m = m.with_channel(ch, scale(m.channel_specs()[ch as usize])?);
        }
        out = out.with_mru(m);
    }
    if on[1] {
        let mut e = *suite.encoders();
        for l in 0..4 {
            e = e.with_line_length(l, scale(e.line_specs()[l])?)?;
            if let Some(s) = e.speed_spec() {
                e = e.with_line_speed(l, scale(s)?)?;
            }
        }
        out = out.with_encoders(e);
    }
    if on[2] {
        let mut c = *suite.load_cells();
        for k in 0..4 {
            c = c.with_cell(k, scale(c.cell_specs()[k])?)?;
        }
        out = out.with_load_cells(c);
    }
    if on[3] {
        if let Some(r) = suite.rope_angle() {
            let mut r = *r;
            for k in 0..2 {
                r = r.with_axis(k, scale(r.axis_specs()[k])?)?;
            }
            out = out.with_rope_angle(Some(r));
        }
    }
    Ok(out)
}

/// The smallest value seen and the case it came from (the first, on a tie).
#[derive(Debug, Clone)]
pub(crate) struct Worst {
    /// The smallest value (∞ before any).
    pub value: f64,
    /// Its case's label.
    pub case: String,
}

impl Worst {
    pub(crate) fn new() -> Self {
        Self {
            value: f64::INFINITY,
            case: String::new(),
        }
    }
    /// Keeps `value` if it is below the smallest so far (a NaN never is).
    pub(crate) fn push(&mut self, value: f64, case: &str) {
        if value < self.value {
            self.value = value;
            case.clone_into(&mut self.case);
        }
    }
}

/// The reductions of θ, ψ amplitude and trajectory extent over a set of cases: their means,
/// the worst of the three in any case, and the worst extent.
#[derive(Debug, Clone)]
pub(crate) struct Tally {
    /// Mean θ, ψ and extent reductions \[%\].
    pub mean: [f64; 3],
    /// The smallest of the three reductions in any case.
    pub worst: Worst,
    /// The smallest extent reduction.
    pub worst_extent: Worst,
    cases: f64,
}

impl Tally {
    /// An empty tally over `cases` cases (the mean's divisor).
    pub(crate) fn new(cases: usize) -> Self {
        Self {
            mean: [0.0; 3],
            worst: Worst::new(),
            worst_extent: Worst::new(),
            cases: cases as f64,
        }
    }
    /// Adds one case's reductions.
    pub(crate) fn push(&mut self, case: &str, red: &SwingSummary<f64>) {
        let r3 = [red.theta_amplitude, red.psi_amplitude, red.extent];
        for (a, b) in self.mean.iter_mut().zip(r3) {
            *a += b / self.cases;
        }
        self.worst
            .push(r3.into_iter().fold(f64::INFINITY, f64::min), case);
        self.worst_extent.push(red.extent, case);
    }
}

/// The rms of the step from one command to the next, every line.
#[derive(Debug, Clone, Default)]
pub(crate) struct StepRms {
    prev: Option<[f64; 3]>,
    sum2: f64,
    n: f64,
}

impl StepRms {
    /// Adds one sample's commands.
    pub(crate) fn push(&mut self, commands: [f64; 3]) {
        if let Some(p) = self.prev {
            for (c, q) in commands.iter().zip(p) {
                self.sum2 += (c - q).powi(2);
                self.n += 1.0;
            }
        }
        self.prev = Some(commands);
    }
    /// The rms \[N\] (NaN before two samples).
    pub(crate) fn rms(&self) -> f64 {
        (self.sum2 / self.n).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_regular_cases_are_the_nine_conditions_and_lengths_in_order() {
        let cases = regular_cases().expect("valid");
        let names: Vec<_> = cases.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "C1 l=0.6", "C1 l=1.2", "C1 l=1.8", "C2 l=0.6", "C2 l=1.2", "C2 l=1.8", "C3 l=0.6",
                "C3 l=1.2", "C3 l=1.8"
            ]
        );
    }

    /// The noise factor reaches exactly the sensors named, and no other.
    #[test]
    fn noise_times_scales_the_sensors_named_only() {
        let typical = SensorSuite::<f64>::typical(SEED);
        let x3 = |c: &ChannelSpec<f64>| c.with_noise_factor(3.0).unwrap();
        assert_eq!(noise_times(typical, 3.0, [false; 4]).unwrap(), typical);
        let mru = noise_times(typical, 3.0, [true, false, false, false]).unwrap();
        assert_eq!(mru.encoders(), typical.encoders());
        assert_eq!(mru.load_cells(), typical.load_cells());
        assert_eq!(mru.rope_angle(), typical.rope_angle());
        let (m, t) = (mru.mru().channel_specs(), typical.mru().channel_specs());
        assert_eq!(*m, t.each_ref().map(x3));
        assert_ne!(m, t);
        let every = noise_times(typical, 3.0, EVERY_SENSOR).unwrap();
        let (e, t) = (every.encoders(), typical.encoders());
        assert_eq!(e.line_specs(), t.line_specs().each_ref().map(x3));
        assert_eq!(
            e.speed_specs(),
            t.speed_specs().map(|s| s.each_ref().map(x3))
        );
        let (c, t) = (every.load_cells(), typical.load_cells());
        assert_eq!(*c.cell_specs(), t.cell_specs().each_ref().map(x3));
        let (r, t) = (every.rope_angle().unwrap(), typical.rope_angle().unwrap());
        assert_eq!(*r.axis_specs(), t.axis_specs().each_ref().map(x3));
    }

    /// Means, worst of three and worst extent over two hand-made cases; a NaN is never worst.
    #[test]
    fn the_tally_keeps_means_and_the_first_smallest() {
        let mut t = Tally::new(3);
        let red = |theta, psi, extent| SwingSummary {
            theta_amplitude: theta,
            psi_amplitude: psi,
            extent,
        };
        t.push("a", &red(90.0, 80.0, 70.0));
        t.push("b", &red(60.0, f64::NAN, 75.0));
        t.push("c", &red(60.0, 90.0, 90.0));
        assert_eq!(t.mean[0], 90.0 / 3.0 + 60.0 / 3.0 + 60.0 / 3.0);
        assert!(t.mean[1].is_nan());
        assert_eq!((t.worst.value, t.worst.case.as_str()), (60.0, "b"));
        assert_eq!(
            (t.worst_extent.value, t.worst_extent.case.as_str()),
            (70.0, "a")
        );
    }

    #[test]
    fn the_step_rms_is_over_every_line_and_step() {
        let mut s = StepRms::default();
        assert!(s.rms().is_nan());
        s.push([1.0, 2.0, 3.0]);
        s.push([2.0, 2.0, 3.0]);
        s.push([2.0, 4.0, 3.0]);
        // Steps 1, 0, 0 and 0, 2, 0: rms √(5/6).
        assert!((s.rms() - (5.0_f64 / 6.0).sqrt()).abs() < 1e-15);
    }
}
