//! The study's cases, laws and runs: what is simulated, and the measures of one run.

use ttas::control::{
    AirDamping, AllocationSettings, LineDamper, NoControl, PlantModel, TensionLaw, Tracking,
    TrackingGains,
};
use ttas::estimation::EstimatorSettings;
use ttas::sensors::SensorSuite;
use ttas::statics::TensionBounds;

use ttas::crane::Crane;
use ttas::metrics::SwingSummary;
use ttas::payload::Payload;
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{
    measure, Centre, MeasuredRun, Sample, Sensing, SimConfig, SimReport, StopReason, Window,
};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use ttas::ship::Memo;

/// Controller sample period of the study \[s\] (`SimConfig::paper`).
pub const SAMPLE_PERIOD: f64 = 0.02;
/// Winch time constant of the study \[s\] (`SimConfig::paper`), used to tune the tracking lead.
pub const WINCH_TAU: f64 = 0.1;
/// Damping of the paper-principle law and of the line damper \[N·s/m\].
pub const DAMPING: f64 = 60.0;
/// Pretension of the line damper \[N\] (the allocated laws' default pretension).
pub const LINE_DAMPER_PRETENSION: f64 = 20.0;
/// Mass-estimate errors of the model-error study \[%\].
pub const MASS_ERRORS_PCT: [f64; 2] = [-20.0, 20.0];
/// Hoist length of the irregular-sea case \[m\].
pub const IRREGULAR_HOIST_LENGTH: f64 = 1.2;
/// Initial swing of the "swing" initial state \[deg\]: θ, ψ.
pub const INITIAL_SWING_DEG: (f64, f64) = (5.0, 3.0);
/// Seed of the `SensorSuite::typical` noise streams of the sensing study.
pub const SENSOR_SEED: u64 = 1146;
/// Process-noise density of the swing filter in the sensing study \[rad²/s³\] (measured:
/// the estimate's rms angle error is smallest near it, see `docs/reproduction.md`).
pub const PROCESS_NOISE: f64 = 1e-5;
/// Loop latencies of the latency sweep \[controller samples of 20 ms\]: 0–200 ms.
pub const LATENCY_SWEEP_SAMPLES: [u32; 11] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10];
/// Damping coefficients of the paper-principle sweep \[N·s/m\].
pub const DAMPING_SWEEP: [f64; 12] = [
    60.0, 120.0, 250.0, 500.0, 700.0, 1000.0, 1200.0, 1400.0, 1700.0, 2000.0, 2800.0, 4000.0,
];

/// What the law sees in a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sensors {
    /// The true state (`Sensing::perfect`): today's study.
    Perfect,
    /// `SensorSuite::typical(SENSOR_SEED)` through the estimator (`PROCESS_NOISE`).
    Typical,
}

impl Sensors {
    /// The JSON / CSV name.
    pub fn name(self) -> &'static str {
        match self {
            Sensors::Perfect => "perfect",
            Sensors::Typical => "typical",
        }
    }
}

/// How a run senses and how late its commands act (the study's default: perfect, 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Loop {
    /// What the law sees.
    pub sensors: Sensors,
    /// Loop latency in controller samples.
    pub latency_samples: u32,
}

impl Loop {
    /// Perfect sensing, no latency: today's loop.
    pub const PERFECT: Loop = Loop {
        sensors: Sensors::Perfect,
        latency_samples: 0,
    };
    /// Loop latency \[s\].
    pub fn latency_s(self) -> f64 {
        f64::from(self.latency_samples) * SAMPLE_PERIOD
    }
    /// A key suffix: empty for today's loop, e.g. `@typical_60ms` otherwise.
    pub fn suffix(self) -> String {
        if self == Loop::PERFECT {
            String::new()
        } else {
            format!(
                "@{}_{}ms",
                self.sensors.name(),
                self.latency_samples * (SAMPLE_PERIOD * 1000.0) as u32
            )
        }
    }
}

/// The sea of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sea {
    /// Regular excitation: the paper's Condition 1–3 and hoist length \[m\].
    Regular { condition: u8, hoist_length: f64 },
    /// The documented irregular sea (`VesselMotion::paper_irregular`), l = 1.2 m.
    Irregular,
}

/// Initial swing state of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// θ = ψ = 0, at rest relative to the inertial frame.
    Rest,
    /// θ = 5°, ψ = 3°, zero rates.
    Swing,
}

impl Initial {
    /// The JSON / CSV name.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Rest => "rest",
            Initial::Swing => "swing",
        }
    }
    /// The swing state `[θ, ψ, θ̇, ψ̇]`.
    pub fn state(self) -> SwingState<f64> {
        match self {
            Initial::Rest => SwingState::zeros(),
            Initial::Swing => SwingState::new(
                INITIAL_SWING_DEG.0.to_radians(),
                INITIAL_SWING_DEG.1.to_radians(),
                0.0,
                0.0,
            ),
        }
    }
}

/// One case of the study: sea, hoist length and initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// The sea.
    pub sea: Sea,
    /// Initial state.
    pub initial: Initial,
}

impl Case {
    /// Hoist length \[m\].
    pub fn hoist_length(&self) -> f64 {
        match self.sea {
            Sea::Regular { hoist_length, .. } => hoist_length,
            Sea::Irregular => IRREGULAR_HOIST_LENGTH,
        }
    }
    /// A short label, e.g. `C1 l=1.2` or `irregular`.
    pub fn label(&self) -> String {
        match self.sea {
            Sea::Regular {
                condition,
                hoist_length,
            } => format!("C{condition} l={hoist_length:.1}"),
            Sea::Irregular => "irregular".into(),
        }
    }
    /// A file-name stem, e.g. `c1_l1.2_rest` or `irregular_rest`.
    pub fn stem(&self) -> String {
        match self.sea {
            Sea::Regular {
                condition,
                hoist_length,
            } => format!("c{condition}_l{hoist_length:.1}_{}", self.initial.name()),
            Sea::Irregular => format!("irregular_{}", self.initial.name()),
        }
    }
}

/// The laws of the study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// No control (the reference of every reduction).
    None,
    /// The paper's principle: `AirDamping` with c = 60 N·s/m.
    AirDamping,
    /// The best law, `Tracking`, its plant model exact.
    Tracking,
    /// `Tracking` with its mass estimate off by the given percentage.
    TrackingMassError(f64),
    /// The naive per-line damper (only with `--with-line-damper`).
    LineDamper,
    /// The paper's principle at another damping coefficient \[N·s/m\] (the calibration).
    AirDampingAt(f64),
}

impl Law {
    /// The short name used in files and tables.
    pub fn key(&self) -> String {
        match self {
            Law::None => "none".into(),
            Law::AirDamping => "air_damping".into(),
            Law::Tracking => "tracking".into(),
            Law::TrackingMassError(p) => format!("tracking_mass{p:+.0}pct"),
            Law::LineDamper => "line_damper".into(),
            Law::AirDampingAt(c) => format!("air_damping_c{c:.0}"),
        }
    }

    /// The law object, freshly built.
    pub fn build(&self) -> Result<Box<dyn TensionLaw<f64>>, ttas::Error> {
        let gains = TrackingGains::default_for(WINCH_TAU, SAMPLE_PERIOD)?;
        Ok(match *self {
            Law::None => Box::new(NoControl),
            Law::AirDamping => Box::new(AirDamping::new(AllocationSettings::paper(), DAMPING)?),
            Law::Tracking => Box::new(Tracking::new(
                AllocationSettings::paper(),
                gains,
                SAMPLE_PERIOD,
            )?),
            Law::TrackingMassError(p) => {
                let plant = PlantModel::paper().with_mass_error_pct(p)?;
                Box::new(Tracking::new(
                    AllocationSettings::paper().with_plant(plant),
                    gains,
                    SAMPLE_PERIOD,
                )?)
            }
            Law::AirDampingAt(c) => Box::new(AirDamping::new(AllocationSettings::paper(), c)?),
            Law::LineDamper => Box::new(LineDamper::new(
                LINE_DAMPER_PRETENSION,
                DAMPING,
                TensionBounds::actuator_default(),
            )?),
        })
    }
}

/// Durations and measurement windows \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Length of a regular run.
    pub regular_duration: f64,
    /// Start of the measured window of a regular run.
    pub regular_from: f64,
    /// Length of the irregular run.
    pub irregular_duration: f64,
    /// Start of the measured window of the irregular run.
    pub irregular_from: f64,
}

/// One row of a time series (every controller sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Time \[s\].
    pub t: f64,
    /// θ \[rad\].
    pub theta: f64,
    /// ψ \[rad\].
    pub psi: f64,
    /// xP − xD \[m\].
    pub dx: f64,
    /// yP − yD \[m\].
    pub dy: f64,
    /// Hoist tension \[N\].
    pub hoist: f64,
    /// Actual tagline tensions \[N\].
    pub tensions: [f64; 3],
    /// The payload, inertial \[m\] (the replay page draws it).
    pub payload: [f64; 3],
}

/// What one run gives.
#[derive(Debug, Clone)]
pub struct Run {
    /// The case.
    pub case: Case,
    /// The law.
    pub law: Law,
    /// Sensing and loop latency.
    pub sensing: Loop,
    /// The law's `TensionLaw::name()`.
    pub law_name: &'static str,
    /// The three measures over the measured window.
    pub summary: SwingSummary<f64>,
    /// The simulation's report.
    pub report: SimReport<f64>,
    /// Time series (every sample of the whole run).
    pub rows: Vec<Row>,
    /// Start of the measured window \[s\].
    pub window_from: f64,
    /// Wall time of the run \[s\].
    pub wall_s: f64,
}

impl Run {
    /// Whether the run reached its full duration.
    pub fn finished(&self) -> bool {
        self.report.stop == StopReason::Finished
    }
    /// The lookup key of the run's law and loop (the law's key for today's loop).
    pub fn key(&self) -> String {
        self.law.key() + &self.sensing.suffix()
    }
}

/// The study's model for a case (the irregular ship motion is passed in, built once).
fn model<S: ShipMotionSource<f64>>(
    ship: S,
    hoist_length: f64,
) -> Result<SwingModel<f64, S>, ttas::Error> {
    Ok(SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(hoist_length)?,
        ship,
    ))
}

/// The run's `SimConfig`: `SimConfig::paper`, with the sensing of `sensing` (the estimator's
/// mass prior off by the law's own mass error, so that both start from the same wrong mass).
fn sim_config(duration: f64, law: Law, sensing: Loop) -> Result<SimConfig<f64>, ttas::Error> {
    let config = SimConfig::paper(duration)?.with_loop_latency(sensing.latency_s())?;
    Ok(match sensing.sensors {
        Sensors::Perfect => config,
        Sensors::Typical => {
            let prior = match law {
                Law::TrackingMassError(p) => Payload::paper().with_mass_error_pct(p)?.mass(),
                _ => Payload::<f64>::paper().mass(),
            };
            let settings = EstimatorSettings::paper()
                .with_process_noise(PROCESS_NOISE)?
                .with_mass_prior(prior, EstimatorSettings::<f64>::paper().mass_variance())?;
            config.with_sensing(
                Sensing::perfect().with_suite(SensorSuite::typical(SENSOR_SEED), settings),
            )
        }
    })
}

/// Runs one case under one law with the given sensing and loop latency.
pub fn run_with(
    case: Case,
    law: Law,
    sensing: Loop,
    timing: &Timing,
    irregular: &crate::sea::Irregular,
) -> Result<Run, ttas::Error> {
    let start = std::time::Instant::now();
    let mut tension_law = law.build()?;
    let law_name = tension_law.name();
    let (duration, from) = match case.sea {
        Sea::Regular { .. } => (timing.regular_duration, timing.regular_from),
        Sea::Irregular => (timing.irregular_duration, timing.irregular_from),
    };
    let config = sim_config(duration, law, sensing)?;
    let mut rows = Vec::with_capacity((duration / SAMPLE_PERIOD) as usize + 2);
    let mut observe = |s: &Sample<f64>| {
        rows.push(Row {
            t: s.t,
            theta: s.swing[0],
            psi: s.swing[1],
            dx: s.payload.x - s.jib_head.x,
            dy: s.payload.y - s.jib_head.y,
            hoist: s.hoist_tension,
            tensions: s.tensions,
            payload: [s.payload.x, s.payload.y, s.payload.z],
        });
    };
    let initial = case.initial.state();
    let window = Window::from_sample(from, &config);
    let measured: MeasuredRun<f64> = match case.sea {
        Sea::Regular {
            condition,
            hoist_length,
        } => {
            let m = model(SineExcitation::paper_condition(condition)?, hoist_length)?;
            measure(
                &m,
                tension_law.as_mut(),
                initial,
                &config,
                window,
                &mut observe,
            )?
        }
        Sea::Irregular => {
            let m = model(Memo::new(irregular), IRREGULAR_HOIST_LENGTH)?;
            measure(
                &m,
                tension_law.as_mut(),
                initial,
                &config,
                window,
                &mut observe,
            )?
        }
    };
    // A run stopped before its window has no measure: NaN makes every reduction NaN (reported
    // as such, and failing every target) rather than a made-up number.
    let summary = measured.summary(Centre::Zero).unwrap_or(SwingSummary {
        theta_amplitude: f64::NAN,
        psi_amplitude: f64::NAN,
        extent: f64::NAN,
    });
    let report = measured.report;
    Ok(Run {
        case,
        law,
        sensing,
        law_name,
        summary,
        report,
        rows,
        window_from: from,
        wall_s: start.elapsed().as_secs_f64(),
    })
}
