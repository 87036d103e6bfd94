//! The envelope's points, cases and runs: what one run is, and its measures.
//!
//! A point is the sensed tracking loop of the sensing study (`SensorSuite::typical` through
//! the estimator, process noise 1e-5, the law's and the estimator's mass prior the same) with
//! sensor errors on top of the suite, a loop latency and, for the irregular cases, a sea
//! state. Each controlled run is measured against its uncontrolled twin (the same case and
//! sea, no control) with `ttas::simulation::measure`.

use std::collections::BTreeMap;

use crate::sensed_cases::{noise_times, EVERY_SENSOR};

use ttas::control::{
    AllocationSettings, NoControl, PlantModel, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::{MruChannel, SensorSuite};
use ttas::ship::{Memo, ShipMotionSource, SineExcitation, VesselMotion};
use ttas::simulation::{
    measure, BusTiming, Centre, MeasuredRun, Sample, Sensing, SimConfig, StopReason, Window,
};
use ttas::swing::{HoistProfile, SwingModel, SwingState};
use ttas::waves::{
    discretise, Discretisation, Jonswap, Normalisation, RaoTable, ResponseModel, SeaOptions,
};

/// Controller sample period \[s\] (`SimConfig::paper`).
pub(crate) const SAMPLE_PERIOD: f64 = 0.02;
/// Process-noise density of the swing filter \[rad²/s³\] (the sensing study's).
pub(crate) const PROCESS_NOISE: f64 = 1e-5;
/// Hoist length of the irregular cases \[m\] (the study's).
pub(crate) const IRREGULAR_HOIST_LENGTH: f64 = 1.2;

/// Sensor errors on top of `SensorSuite::typical(seed)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Errors {
    /// Every noise density and random walk × this factor.
    pub noise: f64,
    /// MRU attitude bias, both axes \[deg\].
    pub mru_bias_deg: f64,
    /// Winch-encoder zero offset, every line \[mm\].
    pub encoder_offset_mm: f64,
    /// Load-cell gain error, every cell \[%\].
    pub load_cell_gain_pct: f64,
}

/// An irregular sea state (JONSWAP γ 3.3, 200 components, long-crested, the sample barge).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeaState {
    /// Significant wave height \[m\].
    pub hs: f64,
    /// Peak period \[s\].
    pub tp: f64,
    /// Wave heading \[deg\].
    pub heading_deg: f64,
}

impl SeaState {
    /// A map key (the bit patterns).
    pub fn key(&self) -> [u64; 3] {
        [self.hs, self.tp, self.heading_deg].map(f64::to_bits)
    }
    /// The barge's motion in this sea, the phases from `phase_seed` (the documented irregular
    /// sea's recipe, `VesselMotion::paper_irregular`, at this Hs, Tp and heading).
    pub fn motion(&self, phase_seed: u64) -> Result<VesselMotion<f64>, ttas::Error> {
        let table = RaoTable::<f64>::sample_barge()?;
        let spec = Jonswap::new(
            self.hs,
            self.tp,
            VesselMotion::<f64>::PAPER_IRREGULAR_GAMMA,
            Normalisation::Exact,
        )?;
        let (lo, hi) = table.frequency_range();
        let sea = discretise(
            &spec,
            Discretisation::EqualDeltaOmega {
                n: VesselMotion::<f64>::PAPER_IRREGULAR_COMPONENTS,
                omega_min: lo,
                omega_max: hi,
                jitter: true,
            },
            &SeaOptions::long_crested(self.heading_deg.to_radians(), phase_seed),
        )?;
        Ok(VesselMotion::new(&sea, &table, table.reference_point())?)
    }
}

/// One point of the envelope: errors, latency and (irregular cases) sea state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    /// Sensor errors.
    pub errors: Errors,
    /// Loop latency in controller samples.
    pub latency_samples: u32,
    /// The irregular cases' sea.
    pub sea: SeaState,
    /// Whether the regular cases run at this point (the sea-state axes run the irregular
    /// cases only: the regular excitation does not depend on the sea state).
    pub regular: bool,
}

impl Point {
    /// Loop latency \[ms\].
    pub fn latency_ms(&self) -> f64 {
        f64::from(self.latency_samples) * SAMPLE_PERIOD * 1e3
    }
}

/// A case: the sea (regular condition and hoist length, or the point's irregular sea) and the
/// initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Case {
    /// `Some((condition, hoist length))` for a regular case, `None` for the irregular sea.
    pub regular: Option<(u8, f64)>,
    /// From a swing (θ 5°, ψ 3°) or from rest.
    pub swing: bool,
}

impl Case {
    /// `C1 l=1.2 from rest`, `irregular from swing`.
    pub fn label(&self) -> String {
        let from = if self.swing { "swing" } else { "rest" };
        match self.regular {
            Some((c, l)) => format!("C{c} l={l:.1} from {from}"),
            None => format!("irregular from {from}"),
        }
    }
    /// The initial swing state.
    pub fn initial(&self) -> SwingState<f64> {
        if self.swing {
            SwingState::new(5f64.to_radians(), 3f64.to_radians(), 0.0, 0.0)
        } else {
            SwingState::zeros()
        }
    }
}

/// Durations and windows \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Timing {
    /// Regular run length and window start.
    pub regular: (f64, f64),
    /// Irregular run length and window start.
    pub irregular: (f64, f64),
}

/// How the controlled law holds the hoist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LawSettings {
    /// The law's (and the estimator prior's) mass error \[%\].
    pub mass_error_pct: f64,
    /// The hard floor's mass interval \[%\] (`None`: the crate's guard alone).
    pub floor_uncertainty_pct: Option<f64>,
    /// The floor's demand margin \[m/s²\] (0: none).
    pub floor_margin: f64,
    /// The estimator's mass estimate feeds the law (the sensing study's loop); off: the law
    /// keeps its fixed, possibly wrong, mass.
    pub mass_feedback: bool,
    /// The bus's timing faults on every run (`BusTiming`; the default: none).
    pub bus: BusFaults,
}

/// The bus's timing faults on every controlled run (`ttas::simulation::BusTiming`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct BusFaults {
    /// Every run's loop latency \[ms\], any duration (`None`: the point's).
    pub latency_ms: Option<f64>,
    /// Loop jitter \[ms\]: each command's latency is the loop latency + U\[0, jitter).
    pub jitter_ms: f64,
    /// Probability of a missed command slot.
    pub missed_slots: f64,
    /// Probability of a dropped measurement frame.
    pub dropped_frames: f64,
    /// Seed of the fault draws.
    pub seed: u64,
}

impl BusFaults {
    /// Whether the bus has a fault (or a latency of its own).
    pub fn any(&self) -> bool {
        self.latency_ms.is_some()
            || self.jitter_ms != 0.0
            || self.missed_slots != 0.0
            || self.dropped_frames != 0.0
    }
}

/// Below this the uncontrolled twin's θ or ψ amplitude \[rad\] or extent \[m\] is not
/// excited (ψ from rest in a long-crested beam sea: the barge does not pitch), and its
/// reduction is not defined.
pub(crate) const NOT_EXCITED: f64 = 1e-6;

/// The measures of one controlled run against its twin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Outcome {
    /// Reductions θ, ψ, trajectory \[%\] (about zero; NaN without a measure).
    pub reduction: [f64; 3],
    /// Whether the twin excites each measure ([`NOT_EXCITED`]): the others have no reduction.
    pub excited: [bool; 3],
    /// The same with the angles' amplitudes about their means \[%\].
    pub about_mean: [f64; 3],
    /// Smallest hoist tension \[N\].
    pub min_hoist: f64,
    /// Tagline tension range \[N\].
    pub tensions: (f64, f64),
    /// Samples with a command at a bound.
    pub saturated: u64,
    /// Samples at which the law gave up swing reduction for the hoist floor.
    pub floor_limited: u64,
    /// Samples of the run.
    pub samples: u64,
    /// Reached its duration.
    pub finished: bool,
}

impl Outcome {
    /// The smallest of the excited measures' reductions (NaN if any of them is NaN).
    pub fn worst(&self) -> f64 {
        let mut w = f64::INFINITY;
        for (r, e) in self.reduction.iter().zip(self.excited) {
            if e {
                if r.is_nan() {
                    return f64::NAN;
                }
                w = w.min(*r);
            }
        }
        w
    }
    /// Reduction `k` if its measure is excited.
    pub fn defined(&self, k: usize) -> Option<f64> {
        self.excited[k].then_some(self.reduction[k])
    }
}

/// `SensorSuite::typical(seed)` with `e` on top: every channel's noise × `e.noise`
/// ([`noise_times`]), then the biases.
pub(crate) fn suite(seed: u64, e: &Errors) -> Result<SensorSuite<f64>, ttas::Error> {
    let typical = SensorSuite::<f64>::typical(seed);
    let noisy = if e.noise == 1.0 {
        typical
    } else {
        noise_times(typical, e.noise, EVERY_SENSOR)?
    };
    let mut m = *noisy.mru();
    if e.mru_bias_deg != 0.0 {
        for a in [MruChannel::AngleX, MruChannel::AngleY] {
            let spec = m.channel_specs()[a as usize].with_bias(e.mru_bias_deg.to_radians())?;
            m = m.with_channel(a, spec);
        }
    }
    let mut enc = *noisy.encoders();
    if e.encoder_offset_mm != 0.0 {
        for l in 0..4 {
            let spec = enc.line_specs()[l].with_bias(e.encoder_offset_mm * 1e-3)?;
            enc = enc.with_line_length(l, spec)?;
        }
    }
    let mut cells = *noisy.load_cells();
    if e.load_cell_gain_pct != 0.0 {
        for k in 0..4 {
            let spec = cells.cell_specs()[k].with_scale(e.load_cell_gain_pct / 100.0)?;
            cells = cells.with_cell(k, spec)?;
        }
    }
    Ok(noisy.with_mru(m).with_encoders(enc).with_load_cells(cells))
}

/// The paper's model of a case on `ship`.
fn model<S: ShipMotionSource<f64>>(ship: S, l: f64) -> Result<SwingModel<f64, S>, ttas::Error> {
    Ok(SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l)?,
        ship,
    ))
}

/// One measured run of `law` in `case` (`sea`: the irregular cases' motion).
fn run_case(
    case: &Case,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
    from: f64,
    sea: &VesselMotion<f64>,
) -> Result<MeasuredRun<f64>, ttas::Error> {
    let window = Window::from_sample(from, config);
    let none = &mut |_: &Sample<f64>| {};
    Ok(match case.regular {
        Some((c, l)) => {
            let m = model(SineExcitation::paper_condition(c)?, l)?;
            measure(&m, law, case.initial(), config, window, none)?
        }
        None => {
            let m = model(Memo::new(sea), IRREGULAR_HOIST_LENGTH)?;
            measure(&m, law, case.initial(), config, window, none)?
        }
    })
}

/// Duration and window start of a case.
fn span(case: &Case, timing: &Timing) -> (f64, f64) {
    if case.regular.is_some() {
        timing.regular
    } else {
        timing.irregular
    }
}

/// The uncontrolled twin of `case` (perfect sensing, no latency: what no control sees does not
/// matter).
pub(crate) fn twin(
    case: &Case,
    timing: &Timing,
    sea: &VesselMotion<f64>,
) -> Result<MeasuredRun<f64>, ttas::Error> {
    let (duration, from) = span(case, timing);
    run_case(
        case,
        &mut NoControl,
        &SimConfig::paper(duration)?,
        from,
        sea,
    )
}

/// The controlled run of `case` at `point` with sensor seed `seed`, against `twin`.
pub(crate) fn controlled(
    case: &Case,
    point: &Point,
    seed: u64,
    law: &LawSettings,
    timing: &Timing,
    sea: &VesselMotion<f64>,
    twin: &MeasuredRun<f64>,
) -> Result<Outcome, ttas::Error> {
    let (duration, from) = span(case, timing);
    let latency = law
        .bus
        .latency_ms
        .map_or(f64::from(point.latency_samples) * SAMPLE_PERIOD, |ms| {
            ms * 1e-3
        });
    let prior = Payload::<f64>::paper()
        .with_mass_error_pct(law.mass_error_pct)?
        .mass();
    let estimator = EstimatorSettings::paper()
        .with_process_noise(PROCESS_NOISE)?
        .with_mass_prior(prior, EstimatorSettings::<f64>::paper().mass_variance())?;
    let mut sensing = Sensing::perfect()
        .with_suite(suite(seed, &point.errors)?, estimator)
        .with_mass_feedback(law.mass_feedback);
    if law.bus.any() {
        let b = &law.bus;
        sensing = sensing.with_bus_timing(
            BusTiming::ideal()
                .with_loop_jitter(b.jitter_ms * 1e-3)?
                .with_missed_commands(b.missed_slots)?
                .with_dropped_frames(b.dropped_frames)?
                .with_seed(b.seed),
        );
    }
    let config = SimConfig::paper(duration)?
        .with_loop_latency(latency)?
        .with_sensing(sensing);
    let mut settings = AllocationSettings::paper()
        .with_plant(PlantModel::paper().with_mass_error_pct(law.mass_error_pct)?);
    if let Some(u) = law.floor_uncertainty_pct {
        settings = settings
            .with_hoist_floor(0.3, u)?
            .with_floor_latency(latency)?;
    }
    if law.floor_margin > 0.0 {
        settings = settings.with_floor_margin(law.floor_margin)?;
    }
    let gains = TrackingGains::default_for(0.1, SAMPLE_PERIOD)?;
    let mut tracking = Tracking::new(settings, gains, SAMPLE_PERIOD)?;
    let m = run_case(case, &mut tracking, &config, from, sea)?;
    let three = |c: Centre| {
        m.reductions(twin, c).map_or([f64::NAN; 3], |r| {
            [
                r.reduction.theta_amplitude,
                r.reduction.psi_amplitude,
                r.reduction.extent,
            ]
        })
    };
    let excited = twin.summary(Centre::Zero).map_or([true; 3], |s| {
        [s.theta_amplitude, s.psi_amplitude, s.extent].map(|x| x.is_nan() || x >= NOT_EXCITED)
    });
    Ok(Outcome {
        reduction: three(Centre::Zero),
        excited,
        about_mean: three(Centre::Mean),
        min_hoist: m.min_hoist_tension(),
        tensions: m.tension_range(),
        saturated: m.saturated_samples(),
        floor_limited: m.floor_limited_samples(),
        samples: m.samples,
        finished: m.report.stop == StopReason::Finished,
    })
}

/// The sea motions of `points` by sea state, built once.
pub(crate) fn seas(
    points: &[Point],
    phase_seed: u64,
) -> Result<BTreeMap<[u64; 3], VesselMotion<f64>>, ttas::Error> {
    let mut out = BTreeMap::new();
    for p in points {
        if let std::collections::btree_map::Entry::Vacant(v) = out.entry(p.sea.key()) {
            v.insert(p.sea.motion(phase_seed)?);
        }
    }
    Ok(out)
}
