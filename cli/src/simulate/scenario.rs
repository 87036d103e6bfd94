//! The scenario file (TOML) and its translation into library objects. Every key is documented
//! in `docs/scenarios.md`; degrees only in `_deg` keys, SI units elsewhere. Every table and
//! every variant rejects unknown keys; values are validated by the library constructors, whose
//! [`ttas::ParamError`] is mapped back to the TOML key.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;
use ttas::control::{
    AirDamping, AllocationSettings, ConstantPretension, LineDamper, NoControl, PlantModel,
    RateReference, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::{ChainOrder, CraneConfig};
use ttas::crane::{Crane, CraneGeometry};
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::{RecordedMotion, VesselMotion};
use ttas::ship::{SineAxis, SineExcitation};
use ttas::simulation::{Actuators, Integrator, LawEvaluation, Sensing, SimConfig};
use ttas::statics::TensionBounds;
use ttas::swing::{HoistProfile, SwingModel, SwingState, WinchParams};
use ttas::waves::{
    discretise, Discretisation, Jonswap, Normalisation, PiersonMoskowitz, RaoFormat,
    RaoInterpolation, RaoTable, ResponseModel, SeaOptions, Torsethaugen, WaveError,
};

use super::input_error::{file_error, fmt_num, InputError, Source};
use ttas::ship::AnyShip;

/// The top-level tables a scenario must have (no default).
pub const REQUIRED_TABLES: [&str; 4] = ["simulation", "hoist", "ship", "controller"];

/// The whole scenario file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free text shown in the log.
    pub title: Option<String>,
    /// Duration, controller period, singularity threshold.
    pub simulation: SimulationSection,
    /// Initial swing state.
    #[serde(default)]
    pub initial: InitialSection,
    /// Crane geometry and configuration (defaults: Table 1).
    #[serde(default)]
    pub crane: CraneSection,
    /// Payload: the library's own type, read through its validating constructor; missing keys
    /// take the library's preset (Table 1: 25 kg, 9.8 m/s², no external force).
    #[serde(default = "Payload::paper")]
    pub payload: Payload<f64>,
    /// Hoist length profile.
    pub hoist: HoistSection,
    /// Ship motion.
    pub ship: ShipSection,
    /// Tension law.
    pub controller: ControllerSection,
    /// Winches and tension range.
    #[serde(default)]
    pub actuator: ActuatorSection,
    /// ODE integrator.
    #[serde(default)]
    pub integrator: IntegratorSection,
    /// Output sampling.
    #[serde(default)]
    pub output: OutputSection,
    /// What the law sees: perfect sensing (default) or a sensor suite through the estimator,
    /// and the loop latency.
    #[serde(default)]
    pub sensors: SensorsSection,
}

/// `[sensors]`: every field defaults on its own (perfect sensing, no latency: the plain loop).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsSection {
    /// `perfect` (default: the law sees the true state) or `typical`
    /// (`SensorSuite::typical` through the estimator).
    pub suite: Option<SuiteKind>,
    /// Noise seed of the typical suite (default 1).
    pub seed: Option<u64>,
    /// Loop latency \[s\]: a whole number of controller periods, at most 16 (default 0).
    pub latency_s: Option<f64>,
    /// Fit the rope-angle sensor (typical suite; default true).
    pub rope_angle: Option<bool>,
    /// The estimator's initial payload mass off by this percentage (default 0).
    pub mass_prior_error_pct: Option<f64>,
    /// Process-noise density of the swing filter \[rad²/s³\] (default: the library's).
    pub process_noise: Option<f64>,
    /// Hand the estimated mass to the law (default true).
    pub mass_feedback: Option<bool>,
}

/// `sensors.suite`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum SuiteKind {
    #[default]
    Perfect,
    Typical,
}

/// `[simulation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Simulated time \[s\] (required).
    pub duration: f64,
    /// Controller sample period \[s\] (default 0.02).
    pub sample_period: Option<f64>,
    /// Stop when `|cos ψ|` falls below this (default 0.1).
    pub min_cos_psi: Option<f64>,
    /// `"winch"` (default: lag and rate limit of `[actuator]`) or `"ideal"` (tension = command).
    pub actuators: Option<Actuators>,
    /// `"sampled"` (default: once per controller period, held) or `"continuous"` (inside the
    /// right-hand side; memoryless laws only).
    pub law: Option<LawEvaluation>,
}

/// `[initial]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// θ(0) \[deg\].
    pub theta_deg: Option<f64>,
    /// ψ(0) \[deg\].
    pub psi_deg: Option<f64>,
    /// θ̇(0) \[deg/s\].
    pub theta_dot_deg_s: Option<f64>,
    /// ψ̇(0) \[deg/s\].
    pub psi_dot_deg_s: Option<f64>,
}

/// `[crane]`: each length overrides Table 1.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct CraneSection {
    pub l_o2d: Option<f64>,
    pub l_oe: Option<f64>,
    pub l_ef: Option<f64>,
    pub l_oh: Option<f64>,
    pub l_hm: Option<f64>,
    pub l_mn: Option<f64>,
    pub beta1_deg: Option<f64>,
    pub beta2_deg: Option<f64>,
    pub base_offset: Option<[f64; 3]>,
    pub slew_deg: Option<f64>,
    pub luff_deg: Option<f64>,
    pub chain: Option<Chain>,
}

/// `crane.chain`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Chain {
    /// The paper's chain.
    Paper,
    /// Slew about the deck normal.
    Deck,
}

/// `[hoist]`, tagged by `kind`.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[allow(missing_docs)]
pub enum HoistSection {
    Constant(HoistConstant),
    Linear(HoistLinear),
    Smooth(HoistSmooth),
}

/// `hoist.kind = "constant"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct HoistConstant {
    pub length: f64,
}

/// `hoist.kind = "linear"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct HoistLinear {
    pub l0: f64,
    pub rate: f64,
}

/// `hoist.kind = "smooth"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct HoistSmooth {
    pub l0: f64,
    pub l1: f64,
    pub t0: Option<f64>,
    pub duration: f64,
}

/// `[ship]`, tagged by `kind`.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[allow(missing_docs)]
pub enum ShipSection {
    Still(Empty),
    Sine(ShipSine),
    Spectrum(ShipSpectrum),
    Timeseries(ShipTimeseries),
}

/// A variant without keys.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Empty {}

/// `ship.kind = "sine"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ShipSine {
    pub condition: Option<u8>,
    pub amp_x_deg: Option<f64>,
    pub amp_y_deg: Option<f64>,
    pub omega: Option<f64>,
    pub period: Option<f64>,
    pub omega_x: Option<f64>,
    pub omega_y: Option<f64>,
    pub phase_x_deg: Option<f64>,
    pub phase_y_deg: Option<f64>,
}

/// `ship.kind = "spectrum"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ShipSpectrum {
    pub spectrum: Option<SpectrumKind>,
    pub hs: Option<f64>,
    pub tp: Option<f64>,
    pub gamma: Option<f64>,
    pub normalisation: Option<NormKind>,
    pub heading_deg: Option<f64>,
    pub seed: Option<u64>,
    pub components: Option<usize>,
    pub omega_min: Option<f64>,
    pub omega_max: Option<f64>,
    pub jitter: Option<bool>,
    pub rao: Option<String>,
    pub damping_case: Option<String>,
    pub rao_interpolation: Option<InterpolationKind>,
    pub origin: Option<[f64; 3]>,
}

/// `ship.rao_interpolation`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum InterpolationKind {
    ModulusPhase,
    Complex,
}

/// `ship.kind = "timeseries"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ShipTimeseries {
    pub path: String,
}

/// `ship.spectrum`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum SpectrumKind {
    Jonswap,
    PiersonMoskowitz,
    Torsethaugen,
}

/// `ship.normalisation`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum NormKind {
    Exact,
    Dnv,
}

/// `[controller]`, tagged by `kind`.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[allow(missing_docs)]
pub enum ControllerSection {
    None(Empty),
    Pretension(CtlPretension),
    LineDamper(CtlLineDamper),
    AirDamping(CtlAirDamping),
    Tracking(CtlTracking),
}

/// `controller.kind = "pretension"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct CtlPretension {
    pub tension: Option<f64>,
    pub tensions: Option<[f64; 3]>,
}

/// `controller.kind = "line_damper"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct CtlLineDamper {
    pub pretension: Option<f64>,
    pub damping: Option<f64>,
    pub rate_reference: Option<RateReferenceKind>,
}

/// `controller.rate_reference` of the line damper.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum RateReferenceKind {
    ExitPoint,
    JibHead,
}

/// `controller.kind = "air_damping"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct CtlAirDamping {
    pub damping: Option<f64>,
    pub pretension: Option<f64>,
    pub hoist_min_fraction: Option<f64>,
    pub mass_error_pct: Option<f64>,
}

/// `controller.kind = "tracking"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct CtlTracking {
    pub kp: Option<f64>,
    pub kd: Option<f64>,
    pub ki: Option<f64>,
    pub lead: Option<f64>,
    pub pretension: Option<f64>,
    pub hoist_min_fraction: Option<f64>,
    pub mass_error_pct: Option<f64>,
}

/// `[actuator]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ActuatorSection {
    pub t_min: Option<f64>,
    pub t_max: Option<f64>,
    pub tau: Option<f64>,
    pub rate_max: Option<f64>,
    pub speed_limit: Option<f64>,
    pub slack_threshold: Option<f64>,
}

/// `[integrator]`: every field defaults on its own (kind `dopri5` with the library's
/// tolerances, [`Integrator::dopri5_default`]; `rk4` with [`Integrator::rk4_default`]'s step).
/// `rtol`/`atol` belong to `dopri5`, `step` to `rk4`; a key of the other kind is refused.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSection {
    /// `dopri5` (default) or `rk4`.
    pub kind: Option<IntegratorKind>,
    /// Dopri5 relative tolerance.
    pub rtol: Option<f64>,
    /// Dopri5 absolute tolerance.
    pub atol: Option<f64>,
    /// RK4 step \[s\].
    pub step: Option<f64>,
}

/// `integrator.kind`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum IntegratorKind {
    #[default]
    Dopri5,
    Rk4,
}

/// Re-reads one tagged table (`[hoist]`, `[ship]`, `[controller]`) of
/// kind `kind` as its variant's own struct, for a precise error (the tagged enum buffers its
/// content, which loses the field name and position of a wrong type). `snippet` is the table's
/// body with its `kind` line blanked; returns the variant's error, if any.
pub fn refine(section: &str, kind: &str, snippet: &str) -> Option<toml::de::Error> {
    fn check<T: serde::de::DeserializeOwned>(s: &str) -> Option<toml::de::Error> {
        toml::from_str::<T>(s).err()
    }
    match (section, kind) {
        ("hoist", "constant") => check::<HoistConstant>(snippet),
        ("hoist", "linear") => check::<HoistLinear>(snippet),
        ("hoist", "smooth") => check::<HoistSmooth>(snippet),
        ("ship", "still") | ("controller", "none") => check::<Empty>(snippet),
        ("ship", "sine") => check::<ShipSine>(snippet),
        ("ship", "spectrum") => check::<ShipSpectrum>(snippet),
        ("ship", "timeseries") => check::<ShipTimeseries>(snippet),
        ("controller", "pretension") => check::<CtlPretension>(snippet),
        ("controller", "line_damper") => check::<CtlLineDamper>(snippet),
        ("controller", "air_damping") => check::<CtlAirDamping>(snippet),
        ("controller", "tracking") => check::<CtlTracking>(snippet),
        _ => None,
    }
}

/// `[output]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Output rate \[Hz\]; the controller rate divided by a whole number (default: the
    /// controller rate).
    pub rate_hz: Option<f64>,
}

/// What a scenario builds into.
pub struct Built {
    /// The swing model.
    pub model: SwingModel<f64, AnyShip<f64>>,
    /// The tension law.
    pub law: Box<dyn TensionLaw<f64>>,
    /// Whether the law works within the tension bounds (saturation is logged only then).
    pub law_uses_bounds: bool,
    /// Run settings.
    pub config: SimConfig<f64>,
    /// Initial swing state.
    pub initial: SwingState<f64>,
    /// Write every `output_every`-th controller sample.
    pub output_every: u64,
    /// Tension bounds \[N\].
    pub bounds: TensionBounds<f64>,
    /// Winch speed limit \[m/s\].
    pub speed_limit: f64,
    /// One-line description of the ship motion.
    pub ship_text: String,
}

/// Builds the scenario; `duration_override` replaces `simulation.duration` (`--duration`).
/// Relative paths are taken from the scenario file's folder `base`.
pub fn build(
    s: &Scenario,
    src: &Source<'_>,
    base: &Path,
    duration_override: Option<f64>,
) -> Result<Built, InputError> {
    // [simulation]
    let sim = &s.simulation;
    let (duration, duration_key) = match duration_override {
        Some(d) => (d, "--duration"),
        None => (sim.duration, "simulation.duration"),
    };
    let err_duration = |msg: String| {
        if duration_override.is_some() {
            InputError {
                file: "command line".into(),
                line: None,
                key: Some("--duration".into()),
                message: msg,
            }
        } else {
            src.at(duration_key, msg)
        }
    };
    if !(duration.is_finite() && duration > 0.0 && duration <= 86_400.0) {
        return Err(err_duration(format!(
            "expected a number in (0, 86400] s, got {}",
            fmt_num(duration)
        )));
    }
    // Every default is the library's preset: `SimConfig::paper` and the laws' `paper()`.
    let preset = SimConfig::<f64>::paper(1.0).map_err(pe(src, "simulation", &[]))?;
    let ts = sim.sample_period.unwrap_or(preset.sample_period());
    if duration_override.is_some() && ts.is_finite() && ts > 0.0 && ts > duration {
        return Err(err_duration(format!(
            "{} s is shorter than one controller period (simulation.sample_period = {} s)",
            fmt_num(duration),
            fmt_num(ts)
        )));
    }
    let mut config = SimConfig::paper(duration)
        .map_err(pe(src, "simulation", &[]))?
        .with_sample_period(ts)
        .map_err(pe(src, "simulation", &[]))?;
    if let Some(c) = sim.min_cos_psi {
        config = config
            .with_min_cos_psi(c)
            .map_err(pe(src, "simulation", &[]))?;
    }
    let n = duration / ts;
    if (n - n.round()).abs() > 1e-9 * n.max(1.0) {
        return Err(err_duration(format!(
            "expected a whole number of controller periods ({} s), got {} s",
            fmt_num(ts),
            fmt_num(duration)
        )));
    }

    // [initial]
    let i = &s.initial;
    let deg = |x: Option<f64>| x.unwrap_or(0.0).to_radians();
    let initial = SwingState::new(
        deg(i.theta_deg),
        deg(i.psi_deg),
        deg(i.theta_dot_deg_s),
        deg(i.psi_dot_deg_s),
    );
    for (key, v) in [
        ("initial.theta_deg", i.theta_deg),
        ("initial.psi_deg", i.psi_deg),
        ("initial.theta_dot_deg_s", i.theta_dot_deg_s),
        ("initial.psi_dot_deg_s", i.psi_dot_deg_s),
    ] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(src.at(key, format!("expected a finite number, got {v}")));
            }
        }
    }
    if let Some(psi) = i.psi_deg {
        if !(-80.0..=80.0).contains(&psi) {
            return Err(src.at(
                "initial.psi_deg",
                format!("expected a number in [-80, 80], got {}", fmt_num(psi)),
            ));
        }
    }

    // [crane]
    let c = &s.crane;
    let ck = pe(
        src,
        "crane",
        &[("beta1", "beta1_deg"), ("beta2", "beta2_deg")],
    );
    let mut g = CraneGeometry::<f64>::paper();
    if let Some(v) = c.l_o2d {
        g = g.with_l_o2d(v).map_err(&ck)?;
    }
    if let Some(v) = c.l_oe {
        g = g.with_l_oe(v).map_err(&ck)?;
    }
    if let Some(v) = c.l_ef {
        g = g.with_l_ef(v).map_err(&ck)?;
    }
    if let Some(v) = c.l_oh {
        g = g.with_l_oh(v).map_err(&ck)?;
    }
    if let Some(v) = c.l_hm {
        g = g.with_l_hm(v).map_err(&ck)?;
    }
    if let Some(v) = c.l_mn {
        g = g.with_l_mn(v).map_err(&ck)?;
    }
    if let Some(v) = c.beta1_deg {
        g = g.with_beta1(v.to_radians()).map_err(&ck)?;
    }
    if let Some(v) = c.beta2_deg {
        g = g.with_beta2(v.to_radians()).map_err(&ck)?;
    }
    if let Some(v) = c.base_offset {
        g = g.with_base_offset(Vector3::from(v)).map_err(&ck)?;
    }
    let crane = Crane::paper().with_geometry(g).with_order(match c.chain {
        Some(Chain::Deck) => ChainOrder::Deck,
        _ => ChainOrder::Paper,
    });
    let paper = CraneConfig::<f64>::paper();
    let crane_config = CraneConfig::new(
        c.slew_deg.map_or(paper.slew(), f64::to_radians),
        c.luff_deg.map_or(paper.luff(), f64::to_radians),
    )
    .map_err(pe(
        src,
        "crane",
        &[("slew", "slew_deg"), ("luff", "luff_deg")],
    ))?;

    // [payload]: validated when the file was read.
    let params = s.payload;

    // [hoist]
    let hk = pe(src, "hoist", &[("hoist_length", "length")]);
    let hoist = match s.hoist {
        HoistSection::Constant(HoistConstant { length }) => HoistProfile::constant(length),
        HoistSection::Linear(HoistLinear { l0, rate }) => HoistProfile::linear(l0, rate),
        HoistSection::Smooth(HoistSmooth {
            l0,
            l1,
            t0,
            duration,
        }) => HoistProfile::smooth(l0, l1, t0.unwrap_or(0.0), duration),
    }
    .map_err(&hk)?;
    if let HoistSection::Linear(HoistLinear { l0, rate }) = s.hoist {
        let end = l0 + rate * duration;
        if end <= 0.05 {
            return Err(src.at(
                "hoist.rate",
                format!(
                    "the rope length reaches {} m at the end of the run; expected it to stay \
                     above 0.05 m",
                    fmt_num(end)
                ),
            ));
        }
    }

    // [actuator]: defaults from `SimConfig::paper`.
    let a = &s.actuator;
    let ak = pe(src, "actuator", &[]);
    let pb = preset.bounds();
    let bounds = TensionBounds::uniform(
        a.t_min.unwrap_or(pb.t_min()[0]),
        a.t_max.unwrap_or(pb.t_max()[0]),
        pb.hoist_min(),
    )
    .map_err(&ak)?;
    let pw = preset.winch();
    let winch = WinchParams::new(
        a.tau.unwrap_or(pw.tau()),
        a.rate_max.unwrap_or(pw.rate_max()),
    )
    .map_err(&ak)?;
    let speed_limit = a.speed_limit.unwrap_or(preset.speed_limit());
    config = config
        .with_winch(winch)
        .with_bounds(bounds)
        .with_speed_limit(speed_limit)
        .map_err(&ak)?
        .with_slack_threshold(a.slack_threshold.unwrap_or(preset.slack_threshold()))
        .map_err(&ak)?;

    // [integrator]: each field defaults on its own.
    let it = &s.integrator;
    let kind = it.kind.unwrap_or_default();
    let foreign: &[(&str, Option<f64>)] = match kind {
        IntegratorKind::Dopri5 => &[("step", it.step)],
        IntegratorKind::Rk4 => &[("rtol", it.rtol), ("atol", it.atol)],
    };
    if let Some((key, _)) = foreign.iter().find(|(_, v)| v.is_some()) {
        let (owner, this) = match kind {
            IntegratorKind::Dopri5 => ("rk4", "dopri5 (the default kind)"),
            IntegratorKind::Rk4 => ("dopri5", "rk4"),
        };
        return Err(src.at(
            &format!("integrator.{key}"),
            format!("`{key}` applies to kind = \"{owner}\", but the integrator is {this}"),
        ));
    }
    let integrator = match (kind, Integrator::<f64>::dopri5_default()) {
        (IntegratorKind::Dopri5, Integrator::Dopri5 { rtol, atol }) => Integrator::Dopri5 {
            rtol: it.rtol.unwrap_or(rtol),
            atol: it.atol.unwrap_or(atol),
        },
        _ => match Integrator::<f64>::rk4_default() {
            Integrator::Rk4 { step } => Integrator::Rk4 {
                step: it.step.unwrap_or(step),
            },
            other => other,
        },
    };
    config = config
        .with_integrator(integrator)
        .map_err(pe(src, "integrator", &[]))?;
    if let Integrator::Rk4 { step } = integrator {
        let k = ts / step;
        if (k - k.round()).abs() > 1e-9 * k {
            return Err(src.at(
                "integrator.step",
                format!(
                    "expected the controller period {} s divided by a whole number, got {} s",
                    fmt_num(ts),
                    fmt_num(step)
                ),
            ));
        }
    }

    // [sensors]: perfect sensing and no latency unless given.
    config = sensing(&s.sensors, &params, src, config)?;

    // [output]
    let output_every = match s.output.rate_hz {
        None => 1,
        Some(r) => {
            let k = 1.0 / (r * ts);
            if !(r.is_finite() && r > 0.0 && k >= 1.0 - 1e-9 && (k - k.round()).abs() < 1e-9 * k) {
                return Err(src.at(
                    "output.rate_hz",
                    format!(
                        "expected the controller rate {} Hz divided by a whole number, got {}",
                        fmt_num(1.0 / ts),
                        fmt_num(r)
                    ),
                ));
            }
            k.round() as u64
        }
    };

    // [ship]
    let (ship, ship_text) = build_ship(&s.ship, src, base, duration)?;

    // [controller]
    let plant = |mass_error_pct: Option<f64>| -> Result<PlantModel<f64>, InputError> {
        let believed =
            Payload::new(params.mass(), params.gravity()).map_err(pe(src, "payload", &[]))?;
        let m = PlantModel::new(believed, crane.with_config(crane_config));
        m.with_mass_error_pct(mass_error_pct.unwrap_or(0.0))
            .map_err(pe(src, "controller", &[("mass", "mass_error_pct")]))
    };
    let alloc = AllocationSettings::<f64>::paper();
    let settings = |pct, frac: Option<f64>, pre: Option<f64>| -> Result<_, InputError> {
        AllocationSettings::new(
            plant(pct)?,
            bounds,
            frac.unwrap_or(alloc.hoist_min_fraction()),
            pre.unwrap_or(alloc.pretension()),
        )
        .map_err(pe(src, "controller", &[]))
    };
    let kc = pe(src, "controller", &[("pretension", "pretension")]);
    let (law, law_uses_bounds): (Box<dyn TensionLaw<f64>>, bool) = match s.controller {
        ControllerSection::None(_) => (Box::new(NoControl), false),
        ControllerSection::Pretension(CtlPretension { tension, tensions }) => {
            let law =
                match (tension, tensions) {
                    (Some(_), Some(_)) => return Err(src.at(
                        "controller.tensions",
                        "expected `tension` (every line) or `tensions` (one per line), not both",
                    )),
                    (_, Some(t)) => ConstantPretension::per_line(t).map_err(pe(
                        src,
                        "controller",
                        &[
                            ("pretension[0]", "tensions"),
                            ("pretension[1]", "tensions"),
                            ("pretension[2]", "tensions"),
                        ],
                    ))?,
                    (t, None) => {
                        ConstantPretension::new(t.unwrap_or(ConstantPretension::paper().tension()))
                            .map_err(pe(src, "controller", &[("pretension", "tension")]))?
                    }
                };
            (Box::new(law), false)
        }
        ControllerSection::LineDamper(CtlLineDamper {
            pretension,
            damping,
            rate_reference,
        }) => (
            Box::new(
                LineDamper::new(
                    pretension.unwrap_or(LineDamper::<f64>::paper().pretension()),
                    damping.unwrap_or(LineDamper::<f64>::paper().damping()),
                    bounds,
                )
                .map_err(&kc)?
                .with_reference(match rate_reference {
                    Some(RateReferenceKind::JibHead) => RateReference::JibHead,
                    Some(RateReferenceKind::ExitPoint) => RateReference::ExitPoint,
                    // Left out: the library's default.
                    None => LineDamper::<f64>::paper().reference(),
                }),
            ),
            true,
        ),
        ControllerSection::AirDamping(CtlAirDamping {
            damping,
            pretension,
            hoist_min_fraction,
            mass_error_pct,
        }) => (
            Box::new(
                AirDamping::new(
                    settings(mass_error_pct, hoist_min_fraction, pretension)?,
                    damping.unwrap_or(AirDamping::<f64>::paper().damping()),
                )
                .map_err(&kc)?,
            ),
            true,
        ),
        ControllerSection::Tracking(CtlTracking {
            kp,
            kd,
            ki,
            lead,
            pretension,
            hoist_min_fraction,
            mass_error_pct,
        }) => {
            let d = TrackingGains::default_for(winch.tau(), ts).map_err(&kc)?;
            let gains = TrackingGains::new(
                kp.unwrap_or(d.kp()),
                kd.unwrap_or(d.kd()),
                ki.unwrap_or(d.ki()),
                lead.unwrap_or(d.lead()),
            )
            .map_err(&kc)?;
            (
                Box::new(
                    Tracking::new(
                        settings(mass_error_pct, hoist_min_fraction, pretension)?,
                        gains,
                        ts,
                    )
                    .map_err(&kc)?,
                ),
                true,
            )
        }
    };

    // simulation.actuators / simulation.law: the winch keys need winches, a continuous law a
    // memoryless one.
    let actuators = sim.actuators.unwrap_or_default();
    if actuators == Actuators::Ideal {
        if let Some((key, _)) = [("tau", a.tau), ("rate_max", a.rate_max)]
            .into_iter()
            .find(|(_, v)| v.is_some())
        {
            return Err(src.at(
                &format!("actuator.{key}"),
                format!(
                    "`{key}` is a winch parameter, but simulation.actuators = \"ideal\" (no winch \
                     dynamics); remove it or use actuators = \"winch\""
                ),
            ));
        }
    }
    let evaluation = sim.law.unwrap_or_default();
    if evaluation == LawEvaluation::Continuous
        && law
            .memoryless_command(&ttas::control::Measurement::at_rest(1.0))
            .is_none()
    {
        return Err(src.at(
            "simulation.law",
            format!(
                "controller \"{}\" keeps state between samples and cannot be evaluated \
                 continuously; law = \"continuous\" takes none, pretension, line_damper or \
                 air_damping",
                law.name()
            ),
        ));
    }
    config = config
        .with_actuators(actuators)
        .with_law_evaluation(evaluation);

    Ok(Built {
        model: SwingModel::new(crane.with_config(crane_config), params, hoist, ship),
        law,
        law_uses_bounds,
        config,
        initial,
        output_every,
        bounds,
        speed_limit,
        ship_text,
    })
}

/// `[sensors]` into the run settings.
fn sensing(
    se: &SensorsSection,
    payload: &Payload<f64>,
    src: &Source<'_>,
    config: SimConfig<f64>,
) -> Result<SimConfig<f64>, InputError> {
    let sk = pe(src, "sensors", &[]);
    let kind = se.suite.unwrap_or_default();
    if kind == SuiteKind::Perfect {
        let only_typical = [
            ("seed", se.seed.is_some()),
            ("rope_angle", se.rope_angle.is_some()),
            ("mass_prior_error_pct", se.mass_prior_error_pct.is_some()),
            ("process_noise", se.process_noise.is_some()),
            ("mass_feedback", se.mass_feedback.is_some()),
        ];
        if let Some((key, _)) = only_typical.iter().find(|(_, set)| *set) {
            return Err(src.at(
                &format!("sensors.{key}"),
                format!(
                    "`{key}` applies to suite = \"typical\", but the sensing is perfect (the \
                     default suite)"
                ),
            ));
        }
    }
    let mut config = config;
    if kind == SuiteKind::Typical {
        let mut suite = SensorSuite::typical(se.seed.unwrap_or(1));
        if !se.rope_angle.unwrap_or(true) {
            suite = suite.without_rope_angle();
        }
        let paper = EstimatorSettings::<f64>::paper();
        let prior = payload
            .with_mass_error_pct(se.mass_prior_error_pct.unwrap_or(0.0))
            .map_err(pe(
                src,
                "sensors",
                &[
                    ("mass", "mass_prior_error_pct"),
                    ("mass_error_pct", "mass_prior_error_pct"),
                ],
            ))?
            .mass();
        let settings = paper
            .with_mass_prior(prior, paper.mass_variance())
            .and_then(|s| s.with_gravity(payload.gravity()))
            .and_then(|s| s.with_process_noise(se.process_noise.unwrap_or(paper.process_noise())))
            .map_err(&sk)?;
        config = config.with_sensing(
            Sensing::perfect()
                .with_suite(suite, settings)
                .with_mass_feedback(se.mass_feedback.unwrap_or(true)),
        );
    }
    config
        .with_loop_latency(se.latency_s.unwrap_or(0.0))
        .map_err(pe(src, "sensors", &[("loop_latency", "latency_s")]))
}

fn resolve(base: &Path, path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}

fn build_ship(
    ship: &ShipSection,
    src: &Source<'_>,
    base: &Path,
    duration: f64,
) -> Result<(AnyShip<f64>, String), InputError> {
    match ship {
        ShipSection::Still(_) => Ok((AnyShip::Still, "still (level, at rest)".into())),
        ShipSection::Sine(ShipSine {
            condition,
            amp_x_deg,
            amp_y_deg,
            omega,
            period,
            omega_x,
            omega_y,
            phase_x_deg,
            phase_y_deg,
        }) => {
            let sk = pe(
                src,
                "ship",
                &[
                    ("amp_x", "amp_x_deg"),
                    ("amp_y", "amp_y_deg"),
                    ("phase_x", "phase_x_deg"),
                    ("phase_y", "phase_y_deg"),
                ],
            );
            if let Some(c) = condition {
                for (k, given) in [
                    ("ship.amp_x_deg", amp_x_deg.is_some()),
                    ("ship.amp_y_deg", amp_y_deg.is_some()),
                    ("ship.omega", omega.is_some()),
                    ("ship.period", period.is_some()),
                    ("ship.omega_x", omega_x.is_some()),
                    ("ship.omega_y", omega_y.is_some()),
                    ("ship.phase_x_deg", phase_x_deg.is_some()),
                    ("ship.phase_y_deg", phase_y_deg.is_some()),
                ] {
                    if given {
                        return Err(src.at(
                            k,
                            "expected either `condition` or amplitudes and frequency, not both",
                        ));
                    }
                }
                let e = SineExcitation::paper_condition(*c).map_err(sk)?;
                return Ok((AnyShip::Sine(e), format!("sine, the paper's Condition {c}")));
            }
            let both_axes = omega_x.is_some() && omega_y.is_some();
            let omega = match (omega, period) {
                (Some(_), Some(_)) => {
                    return Err(src.at("ship.period", "expected `omega` or `period`, not both"))
                }
                (Some(w), None) => Some(*w),
                (None, Some(t)) => {
                    if !(t.is_finite() && *t > 0.0) {
                        return Err(src.at(
                            "ship.period",
                            format!("expected a number > 0, got {}", fmt_num(*t)),
                        ));
                    }
                    Some(2.0 * std::f64::consts::PI / t)
                }
                (None, None) if both_axes => None,
                (None, None) => {
                    return Err(src.at(
                        "ship",
                        "missing field `condition` (or `omega`/`period`, or `omega_x` and \
                         `omega_y`, with `amp_x_deg`, `amp_y_deg`)",
                    ))
                }
            };
            let (ax, ay) = (amp_x_deg.unwrap_or(0.0), amp_y_deg.unwrap_or(0.0));
            let per_axis = omega_x.is_some()
                || omega_y.is_some()
                || phase_x_deg.is_some()
                || phase_y_deg.is_some();
            if !per_axis {
                // The paper's form: one frequency, no phase (the library's two-parameter
                // constructor; `omega` is always set here).
                let w = omega.unwrap_or_default();
                let e = SineExcitation::new(ax.to_radians(), ay.to_radians(), w).map_err(sk)?;
                return Ok((
                    AnyShip::Sine(e),
                    format!(
                        "sine, {}° about x, {}° about y, ω = {} rad/s",
                        fmt_num(ax),
                        fmt_num(ay),
                        fmt_num(w)
                    ),
                ));
            }
            // `omega`/`period` is set unless both per-axis frequencies are (checked above).
            let axis = |amp: f64, w: Option<f64>, phase: Option<f64>| SineAxis {
                amplitude: amp.to_radians(),
                omega: w.or(omega).unwrap_or_default(),
                phase: phase.unwrap_or(0.0).to_radians(),
            };
            let x = axis(ax, *omega_x, *phase_x_deg);
            let y = axis(ay, *omega_y, *phase_y_deg);
            let e = SineExcitation::per_axis(x, y).map_err(sk)?;
            let (px, py) = (phase_x_deg.unwrap_or(0.0), phase_y_deg.unwrap_or(0.0));
            Ok((
                AnyShip::Sine(e),
                format!(
                    "sine, {}° about x at ω = {} rad/s, phase {}°; {}° about y at ω = {} rad/s, \
                     phase {}°",
                    fmt_num(ax),
                    fmt_num(x.omega),
                    fmt_num(px),
                    fmt_num(ay),
                    fmt_num(y.omega),
                    fmt_num(py)
                ),
            ))
        }
        ShipSection::Spectrum(ShipSpectrum {
            spectrum,
            hs,
            tp,
            gamma,
            normalisation,
            heading_deg,
            seed,
            components,
            omega_min,
            omega_max,
            jitter,
            rao,
            damping_case,
            rao_interpolation,
            origin,
        }) => {
            let sk = |e| {
                src.param(
                    "ship",
                    &[("n", "components"), ("heading", "heading_deg")],
                    e,
                )
            };
            // Default: the shipped table's documented damping case.
            let case = damping_case
                .as_deref()
                .or(RaoFormat::sample().damping_case)
                .unwrap_or_default();
            let rao_name = rao.as_deref().unwrap_or("sample_barge");
            let table = if rao_name == "sample_barge" {
                RaoTable::<f64>::sample_barge_case(case).map_err(|e| match e {
                    WaveError::Empty => src.at(
                        "ship.damping_case",
                        format!("expected `potential_only` or `roll_5pct_critical`, got `{case}`"),
                    ),
                    other => src.at("ship.rao", other.to_string()),
                })?
            } else {
                let path = resolve(base, rao_name);
                let text = super::input_error::read_text(&path).map_err(|e| {
                    file_error(&path, None, Some("ship.rao"), format!("cannot read: {e}"))
                })?;
                let mut fmt = RaoFormat::sample();
                fmt.damping_case = Some(case);
                RaoTable::from_csv_str(&text, &fmt).map_err(|e| {
                    let line = wave_line(&e);
                    file_error(&path, line, Some("ship.rao"), e.to_string())
                })?
            };
            // Left out: the library's default interpolation.
            let table = match rao_interpolation {
                Some(InterpolationKind::Complex) => {
                    table.with_interpolation(RaoInterpolation::Complex)
                }
                Some(InterpolationKind::ModulusPhase) => {
                    table.with_interpolation(RaoInterpolation::ModulusPhase)
                }
                None => table,
            };
            let (lo, hi) = table.frequency_range();
            let kind = spectrum.unwrap_or(SpectrumKind::Jonswap);
            let norm = match normalisation {
                Some(NormKind::Dnv) => Normalisation::Dnv,
                _ => Normalisation::Exact,
            };
            // Defaults: the library's documented irregular case (`VesselMotion::paper_irregular`).
            type Paper = VesselMotion<f64>;
            let hs = hs.unwrap_or(Paper::PAPER_IRREGULAR_HS);
            let tp = tp.unwrap_or(Paper::PAPER_IRREGULAR_TP);
            let components = components.unwrap_or(Paper::PAPER_IRREGULAR_COMPONENTS);
            let seed = seed.unwrap_or(Paper::PAPER_IRREGULAR_SEED);
            if gamma.is_some() && !matches!(kind, SpectrumKind::Jonswap) {
                return Err(src.at(
                    "ship.gamma",
                    "`gamma` applies to `spectrum = \"jonswap\"` only",
                ));
            }
            let heading = heading_deg.unwrap_or(Paper::PAPER_IRREGULAR_HEADING_DEG);
            let options = SeaOptions::long_crested(heading.to_radians(), seed);
            let method = Discretisation::EqualDeltaOmega {
                n: components,
                omega_min: omega_min.unwrap_or(lo),
                omega_max: omega_max.unwrap_or(hi),
                jitter: jitter.unwrap_or(true),
            };
            if components > 5000 {
                return Err(src.at(
                    "ship.components",
                    format!("expected at most 5000, got {components}"),
                ));
            }
            let sea = match kind {
                SpectrumKind::Jonswap => {
                    let s =
                        Jonswap::new(hs, tp, gamma.unwrap_or(Paper::PAPER_IRREGULAR_GAMMA), norm)
                            .map_err(sk)?;
                    discretise(&s, method, &options)
                }
                SpectrumKind::PiersonMoskowitz => {
                    let s = PiersonMoskowitz::new(hs, tp).map_err(sk)?;
                    discretise(&s, method, &options)
                }
                SpectrumKind::Torsethaugen => {
                    let s = Torsethaugen::new(hs, tp, norm).map_err(sk)?;
                    discretise(&s, method, &options)
                }
            }
            .map_err(sk)?;
            let origin = origin.map_or_else(|| table.reference_point(), Vector3::from);
            let motion = VesselMotion::new(&sea, &table, origin).map_err(|e| match e {
                WaveError::OutOfTable {
                    value, min, max, ..
                } => src.at(
                    if value < min {
                        "ship.omega_min"
                    } else {
                        "ship.omega_max"
                    },
                    format!(
                        "expected a band within the RAO table's [{}, {}] rad/s, got a component \
                         at {} rad/s",
                        fmt_num(min),
                        fmt_num(max),
                        fmt_num(value)
                    ),
                ),
                WaveError::Param(pe) => src.param("ship", &[], pe),
                other => src.at("ship", other.to_string()),
            })?;
            Ok((
                AnyShip::Vessel(motion),
                format!(
                    "{kind:?} Hs = {} m, Tp = {} s, heading {}°, {} components, seed {}, RAOs \
                     {rao_name} ({case})",
                    fmt_num(hs),
                    fmt_num(tp),
                    fmt_num(heading),
                    components,
                    seed
                ),
            ))
        }
        ShipSection::Timeseries(ShipTimeseries { path }) => {
            let full = resolve(base, path);
            let text = super::input_error::read_text(&full).map_err(|e| {
                file_error(&full, None, Some("ship.path"), format!("cannot read: {e}"))
            })?;
            let rec = RecordedMotion::<f64>::from_csv_str(&text).map_err(|e| {
                file_error(&full, record_line(&e), Some("ship.path"), e.to_string())
            })?;
            let (t0, t1) = rec.time_range();
            if t0 > 0.0 || t1 < duration {
                return Err(file_error(
                    &full,
                    None,
                    Some("ship.path"),
                    format!(
                        "expected a record covering the run [0, {}] s, got [{}, {}] s",
                        fmt_num(duration),
                        fmt_num(t0),
                        fmt_num(t1)
                    ),
                ));
            }
            let text = format!(
                "time series {} ({} samples, {}–{} s)",
                full.display(),
                rec.len(),
                fmt_num(t0),
                fmt_num(t1)
            );
            Ok((AnyShip::Recorded(rec), text))
        }
    }
}

fn pe<'a>(
    src: &'a Source<'a>,
    section: &'static str,
    keys: &'static [(&'static str, &'static str)],
) -> impl Fn(ttas::ParamError) -> InputError + 'a {
    move |e| src.param(section, keys, e)
}

fn record_line(e: &ttas::ship::RecordError) -> Option<usize> {
    use ttas::ship::RecordError as R;
    match *e {
        R::BadColumn { line, .. }
        | R::MissingField { line, .. }
        | R::ExtraField { line }
        | R::BadNumber { line, .. }
        | R::NotFinite { line, .. }
        | R::NonMonotone { line, .. }
        | R::AngleOutOfRange { line, .. } => Some(line),
        _ => None,
    }
}

fn wave_line(e: &WaveError) -> Option<usize> {
    match *e {
        WaveError::MissingField { line, .. }
        | WaveError::BadNumber { line, .. }
        | WaveError::NotFinite { line, .. }
        | WaveError::Negative { line, .. }
        | WaveError::UnknownDof { line }
        | WaveError::UnknownUnit { line }
        | WaveError::BadColumn { line, .. }
        | WaveError::SameHeading { line, .. }
        | WaveError::NonMonotone { line, .. }
        | WaveError::Duplicate { line } => Some(line),
        _ => None,
    }
}
