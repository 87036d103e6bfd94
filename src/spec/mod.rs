//! One description of the whole plant and its run: [`PlantSpec`].
//!
//! A plant specification names everything a closed-loop run is made of — the crane (any
//! crane of the paper's layout: its lengths and angles, the rotation chain, slew and luff),
//! the payload, the hoist profile, where the ship motion comes from (still, a sine per axis,
//! a sea spectrum through a vessel's RAO table, a recorded time series), the winches and the
//! tension range, what the law sees (perfect sensing or a sensor suite through the
//! estimator, and the loop latency), the tension law and its gains, the integrator, the event
//! thresholds, the duration and controller period, the initial state and the output rate —
//! in the terms of the scenario file (`docs/scenarios.md` is its key-by-key reference: SI
//! units, degrees only in `_deg` keys, a `kind` tag on `[hoist]`, `[ship]`, `[controller]`).
//!
//! **Validated once, by the library.** A spec is plain data; [`PlantSpec::build`] hands each
//! value to the validating constructor of the library type it describes ([`CraneGeometry`],
//! [`HoistProfile`], [`SineExcitation`](crate::ship::SineExcitation), [`VesselMotion`](crate::ship::VesselMotion), [`SimConfig`], the laws …) and
//! checks what no single constructor can (a duration that is a whole number of controller
//! periods, a winch key with ideal actuators, a law with memory evaluated continuously, keys
//! that exclude each other). A key left out takes the library preset of the object it
//! describes (`SimConfig::paper`, `CraneGeometrySpec::paper`, `Payload::paper`, the laws'
//! `paper()`, `TrackingGains::default_for`, `VesselMotion::paper_irregular`'s sea,
//! `EstimatorSettings::paper`); no default is restated here. A refusal is a [`SpecError`]
//! naming the key path (`actuator.tau`) and wrapping the library's error, so a reader of a
//! file can point at its line.
//!
//! ```text
//! PlantSpec ──build(base_dir)──► Built { model: SwingModel<f64, AnyShip<f64>>,
//!                                        law: AnyLaw<f64>, config: SimConfig<f64>,
//!                                        initial: SwingState<f64>, output, ship summary }
//! ```
//!
//! **Serde.** `PlantSpec` serialises (a built spec can be written back: every key left out
//! stays out) and, with `std`, deserialises with every table and variant refusing unknown
//! keys. The spec is `f64` only: it describes a run, whose loop is `f64` in every program
//! that reads one.
//!
//! **std.** Reading a spec (the tagged tables are buffered, strings are owned), the RAO
//! table path and the motion record (`ship.kind = "spectrum"`, `"timeseries"`) and
//! [`read_text`] need `std`; paths are resolved against the base directory the caller passes
//! to [`PlantSpec::build`]. Without `std` a spec is written in code (still or sine ship) and
//! built by [`PlantSpec::build_in_memory`].
//!
//! # Example
//! ```
//! use ttas::spec::PlantSpec;
//! use ttas::simulation::simulate;
//!
//! let spec: PlantSpec = toml::from_str(r#"
//!     [simulation]
//!     duration = 2.0
//!     [hoist]
//!     kind = "constant"
//!     length = 1.2
//!     [ship]
//!     kind = "sine"
//!     condition = 1
//!     [controller]
//!     kind = "air_damping"
//! "#)?;
//! let mut built = spec.build(std::path::Path::new("."))?;
//! let report = simulate(&built.model, &mut built.law, built.initial, &built.config, &mut |_| {})?;
//! assert_eq!(report.t_end, 2.0);
//! assert_eq!(built.ship.to_string(), "sine, the paper's Condition 1");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// `SpecError` carries the key, the library error and (std) the path of a file the spec names:
// 136 bytes. It is returned once per build, never per step, and boxing it would need an
// allocator the no_std build does not have.
#![allow(clippy::result_large_err)]

/// A table whose every key is optional (in `sections`, `body` and `ship`): the struct, its
/// derives (`Default` is every key left out), unknown keys refused, and on each field `None`
/// when the key is absent and not written back. Each field's doc comment says what the key
/// means, its unit and its default.
macro_rules! optional_keys {
    (
        $(#[$attr:meta])*
        pub struct $name:ident {
            $($(#[$doc:meta])* pub $key:ident: Option<$ty:ty>,)*
        }
    ) => {
        $(#[$attr])*
        #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
        #[cfg_attr(feature = "std", derive(Deserialize))]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $(
                $(#[$doc])*
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $key: Option<$ty>,
            )*
        }
    };
}

mod body;
mod error;
#[cfg(feature = "std")]
mod files;
mod sections;
mod ship;
#[cfg(feature = "spec-text")]
mod text;

#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use body::BuiltWind;
pub use body::{
    BuiltRigid, HoistRopeSpec, PayloadKind, PayloadSpec, RigidSpec, WindProfileKind, WindSpec,
    WindSpectrumKind,
};
pub use error::{KeyPath, Problem, SpecError};
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use files::{normalise, read_text, MAX_INPUT_BYTES};
pub use sections::{
    ActuatorSpec, AirDampingSpec, Chain, ConstantHoist, ControllerSpec, CraneSpec, HeadingLqrSpec,
    HeadingSpec, HoistSpec, InitialSpec, IntegratorKind, IntegratorSpec, LineDamperSpec,
    LinearHoist, LoadImuKeys, NoKeys, OutputSpec, PretensionSpec, RateReferenceKind, SensorsSpec,
    SimulationSpec, SmoothHoist, SuiteKind, TaglinesSpec, TrackingSpec,
};
pub use sections::{EncoderErrorsSpec, LoadCellErrorsSpec, MruErrorsSpec, StreamsKind};
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use ship::{InterpolationKind, NormKind, SpectrumKind, SpectrumSpec, TimeseriesSpec};
pub use ship::{ShipSpec, ShipSummary, SineSpec};
#[cfg(feature = "spec-text")]
#[cfg_attr(docsrs, doc(cfg(feature = "spec-text")))]
pub use text::{SpecFormat, SpecTextError};

#[cfg(feature = "std")]
use serde::Deserialize;
use serde::Serialize;

use nalgebra::Vector3;

use crate::control::{
    AirDamping, AllocationSettings, AnyLaw, ConstantPretension, HeadingGains, HeadingLqr,
    HeadingTracking, LineDamper, LqrWeights, Measurement, NoControl, PlantModel, RateReference,
    TensionLaw, Tracking, TrackingGains,
};
use crate::crane::{ChainOrder, Crane, CraneConfig, CraneGeometry, CraneGeometrySpec};
use crate::estimation::{BiasSettings, EstimatorSettings};
use crate::payload::Payload;
use crate::sensors::SensorSuite;
use crate::ship::AnyShip;
use crate::simulation::{
    Actuators, AnyPlant, BusTiming, Integrator, LawEvaluation, Plant, Sensing, SimConfig, SimError,
};
use crate::statics::TensionBounds;
use crate::swing::{
    ElasticRope, ElasticTaglines, HoistProfile, PointMass, SwingModel, SwingState, WinchParams,
};
use crate::validate::ParamError;
use error::param;

/// The whole plant and its run, as the scenario file describes it (see the
/// [module docs](self) and `docs/scenarios.md`).
///
/// # Example
/// A spec written in code (every table as a value; `..Default::default()` leaves keys out):
/// ```
/// use ttas::spec::*;
/// let spec = PlantSpec::new(
///     SimulationSpec::new(1.0),
///     HoistSpec::Constant(ConstantHoist { length: 1.2 }),
///     ShipSpec::Sine(SineSpec { condition: Some(2), ..Default::default() }),
///     ControllerSpec::Tracking(TrackingSpec { kp: Some(50.0), ..Default::default() }),
/// );
/// let built = spec.build_in_memory()?;
/// assert_eq!(built.config.sample_period(), 0.02); // SimConfig::paper's
/// assert_eq!(ttas::control::TensionLaw::name(&built.law), "tracking");
/// # Ok::<(), ttas::spec::SpecError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Free text shown in a run's log.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// Duration, controller period, singularity threshold, the loop's modes.
    pub simulation: SimulationSpec,
    /// Initial swing state.
    #[serde(default)]
    pub initial: InitialSpec,
    /// Crane geometry and configuration (defaults: Table 1).
    #[serde(default)]
    pub crane: CraneSpec,
    /// The payload: its model (`model`, default the point mass), the load (the library's own
    /// [`Payload`], read through its validating constructor; missing keys take
    /// [`Payload::paper`], Table 1: 25 kg, 9.8 m/s², no external force) and the rigid model's
    /// keys ([`PayloadSpec`]).
    #[serde(default)]
    pub payload: PayloadSpec,
    /// Hoist length profile.
    pub hoist: HoistSpec,
    /// An elastic hoist rope (the rigid payload only; default inextensible).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hoist_rope: Option<HoistRopeSpec>,
    /// Ship motion.
    pub ship: ShipSpec,
    /// Tension law.
    pub controller: ControllerSpec,
    /// Winches and tension range.
    #[serde(default)]
    pub actuator: ActuatorSpec,
    /// Elastic taglines on length-controlled tuggers (default: tension-controlled winches).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taglines: Option<TaglinesSpec>,
    /// ODE integrator.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Output sampling.
    #[serde(default)]
    pub output: OutputSpec,
    /// What the law sees, and the loop latency.
    #[serde(default)]
    pub sensors: SensorsSpec,
    /// The wind on the payload (the rigid payload only).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindSpec>,
}

/// What a [`PlantSpec`] builds into: the library objects a closed-loop run takes.
///
/// `simulate(&built.model, &mut built.law, built.initial, &built.config, observer)` runs it.
///
/// # Example
/// ```
/// use ttas::spec::*;
/// use ttas::swing::HoistProfile;
/// let spec = PlantSpec::new(SimulationSpec::new(1.0),
///     HoistSpec::Linear(LinearHoist { l0: 1.2, rate: -0.1 }),
///     ShipSpec::Still(NoKeys {}), ControllerSpec::None(NoKeys {}));
/// let built = spec.build_in_memory()?;
/// assert_eq!(*built.model.hoist(), HoistProfile::linear(1.2, -0.1)?);
/// assert_eq!(built.config.duration(), 1.0);
/// assert_eq!(built.ship, ShipSummary::Still);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Built {
    /// The swing model: crane, payload, hoist profile, ship motion.
    pub model: SwingModel<f64, AnyShip<f64>>,
    /// The tension law (`Copy`: a snapshot of the law is a copy).
    pub law: AnyLaw<f64>,
    /// Run settings: duration, period, winches, bounds, integrator, thresholds, sensing.
    pub config: SimConfig<f64>,
    /// Initial swing state.
    pub initial: SwingState<f64>,
    /// Output settings.
    pub output: OutputSettings,
    /// What the ship motion is, every default resolved.
    pub ship: ShipSummary,
    /// The rigid payload and its initial state (`payload.model = "rigid"`); `None` for the
    /// point mass, which `model` and `initial` describe. A rigid run takes `model`'s crane,
    /// hoist and ship and this body ([`Built::plant`]).
    pub rigid: Option<BuiltRigid>,
}

impl Built {
    /// The plant of the payload model the spec names, at its initial state: the point mass
    /// ([`Plant::new`](crate::simulation::Plant::new) of `model`, `initial`, `config`) or the
    /// rigid body ([`Plant::with_model`](crate::simulation::Plant::with_model) of `model`'s
    /// crane and ship and `rigid`'s body and state). The ship motion is cloned.
    ///
    /// # Errors
    /// As [`Plant::new`](crate::simulation::Plant::new).
    ///
    /// # Example
    /// ```
    /// use ttas::spec::*;
    /// let spec = PlantSpec::new(SimulationSpec::new(1.0),
    ///     HoistSpec::Constant(ConstantHoist { length: 1.2 }),
    ///     ShipSpec::Still(NoKeys {}), ControllerSpec::None(NoKeys {}));
    /// let plant = spec.build_in_memory()?.plant()?;
    /// assert_eq!((plant.state_dim(), plant.model_name()), (7, "point mass"));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn plant(&self) -> Result<AnyPlant<f64, AnyShip<f64>>, SimError> {
        match &self.rigid {
            None => Plant::new(self.model.clone(), self.initial, &self.config).map(AnyPlant::from),
            Some(r) => {
                let (rig, _, ship) = self.model.clone().into_parts();
                Plant::with_model(rig, r.body.clone(), ship, r.initial, &self.config)
                    .map(AnyPlant::from)
            }
        }
    }
}

/// A run's output settings (`[output]`).
///
/// # Example
/// ```
/// use ttas::spec::*;
/// let mut spec = PlantSpec::new(SimulationSpec::new(1.0),
///     HoistSpec::Constant(ConstantHoist { length: 1.2 }),
///     ShipSpec::Still(NoKeys {}), ControllerSpec::None(NoKeys {}));
/// spec.output.rate_hz = Some(10.0); // the 50 Hz controller rate divided by 5
/// assert_eq!(spec.build_in_memory()?.output, OutputSettings { every: 5 });
/// # Ok::<(), SpecError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputSettings {
    /// Write every `every`-th controller sample (1: every sample).
    pub every: u64,
}

/// `KeyPath::new` in the builders' terms.
pub(crate) const fn key(table: &'static str, name: &'static str) -> KeyPath {
    KeyPath::new(table, name)
}

fn round(x: f64) -> f64 {
    num_traits::Float::round(x)
}

fn abs(x: f64) -> f64 {
    num_traits::Float::abs(x)
}

impl PlantSpec {
    /// The tables a spec must have (no default).
    pub const REQUIRED_TABLES: [&'static str; 4] = ["simulation", "hoist", "ship", "controller"];

    /// A spec of the four required tables, every optional table left out.
    #[must_use]
    pub fn new(
        simulation: SimulationSpec,
        hoist: HoistSpec,
        ship: ShipSpec,
        controller: ControllerSpec,
    ) -> Self {
        Self {
            #[cfg(feature = "std")]
            title: None,
            simulation,
            initial: InitialSpec::default(),
            crane: CraneSpec::default(),
            payload: PayloadSpec::default(),
            hoist,
            hoist_rope: None,
            ship,
            controller,
            actuator: ActuatorSpec::default(),
            taglines: None,
            integrator: IntegratorSpec::default(),
            output: OutputSpec::default(),
            sensors: SensorsSpec::default(),
            #[cfg(feature = "std")]
            wind: None,
        }
    }

    /// Builds the spec into the library objects of a run; the files it names (an RAO table,
    /// a motion record) are read from `base_dir` when their paths are relative.
    ///
    /// # Errors
    /// [`SpecError`] naming the first key refused (tables in the order simulation, initial,
    /// crane, hoist, actuator, integrator, sensors, output, ship, controller).
    ///
    /// # Example
    /// See the [module docs](self).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    pub fn build(&self, base_dir: &std::path::Path) -> Result<Built, SpecError> {
        self.build_with(ship::Files::In(base_dir))
    }

    /// Builds a spec that names no file (every ship but an RAO table given by path and a
    /// recorded series); available without `std`.
    ///
    /// # Errors
    /// As [`PlantSpec::build`]; a spec naming a file is refused with [`Problem::NeedsFiles`].
    ///
    /// # Example
    /// See [`PlantSpec`].
    pub fn build_in_memory(&self) -> Result<Built, SpecError> {
        self.build_with(ship::Files::Nowhere(core::marker::PhantomData))
    }

    /// Builds a spec whose files (an RAO table at `ship.rao`, a motion record at `ship.path`)
    /// are given as texts in memory: `texts` pairs each name the spec uses with its content
    /// (read as [`read_text`] would read the file). A name not in `texts` is refused with
    /// [`Problem::NeedsFiles`]; the shipped `"sample_barge"` needs none.
    ///
    /// # Errors
    /// As [`PlantSpec::build`].
    ///
    /// # Example
    /// ```
    /// use ttas::spec::*;
    /// let mut spec = PlantSpec::new(SimulationSpec::new(1.0),
    ///     HoistSpec::Constant(ConstantHoist { length: 1.2 }),
    ///     ShipSpec::Timeseries(TimeseriesSpec { path: "ship.csv".into() }),
    ///     ControllerSpec::None(NoKeys {}));
    /// let record = "t,angle_x,angle_y,angle_z,x,y,z\n0,0,0,0,0,0,0\n2,0.01,0,0,0,0,0\n";
    /// let built = spec.build_with_texts(&[("ship.csv", record)])?;
    /// assert!(built.ship.to_string().starts_with("time series ship.csv (2 samples"));
    /// assert!(spec.build_with_texts(&[]).is_err());
    /// # Ok::<(), SpecError>(())
    /// ```
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    pub fn build_with_texts(&self, texts: &[(&str, &str)]) -> Result<Built, SpecError> {
        self.build_with(ship::Files::Texts(texts))
    }

    /// The controller sample period the spec runs at: `simulation.sample_period`, or the
    /// preset's ([`SimConfig::paper`]) when left out (the value is checked by
    /// [`PlantSpec::build`], not here).
    ///
    /// # Errors
    /// The preset's [`ParamError`] (none: the preset is valid).
    ///
    /// # Example
    /// ```
    /// use ttas::spec::*;
    /// let spec = PlantSpec::new(SimulationSpec::new(1.0),
    ///     HoistSpec::Constant(ConstantHoist { length: 1.2 }),
    ///     ShipSpec::Still(NoKeys {}), ControllerSpec::None(NoKeys {}));
    /// assert_eq!(spec.sample_period()?, 0.02);
    /// # Ok::<(), SpecError>(())
    /// ```
    pub fn sample_period(&self) -> Result<f64, SpecError> {
        match self.simulation.sample_period {
            Some(ts) => Ok(ts),
            None => Ok(preset()?.sample_period()),
        }
    }

    #[allow(clippy::too_many_lines)]
    fn build_with(&self, files: ship::Files<'_>) -> Result<Built, SpecError> {
        // [simulation]
        let sim = &self.simulation;
        let duration = sim.checked_duration()?;
        let sk = |e| param("simulation", &[], e);
        // Every default is the library's preset: `SimConfig::paper` and the laws' `paper()`.
        let preset = preset()?;
        let ts = sim.sample_period.unwrap_or(preset.sample_period());
        let mut config = SimConfig::paper(duration)
            .map_err(sk)?
            .with_sample_period(ts)
            .map_err(sk)?;
        if let Some(c) = sim.min_cos_psi {
            config = config.with_min_cos_psi(c).map_err(sk)?;
        }
        if let Some(w) = sim.work_budget {
            config = config.with_work_budget(w).map_err(sk)?;
        }
        let n = duration / ts;
        if abs(n - round(n)) > 1e-9 * n.max(1.0) {
            return Err(SpecError::new(
                key("simulation", "duration"),
                Problem::NotWholePeriods {
                    duration,
                    period: ts,
                },
            ));
        }

        let (crane, crane_config) = self.crane()?;
        let payload = self.payload.payload;
        let hoist = self.hoist(duration)?;
        let initial = self.initial(&PointMass::new(payload, hoist))?;
        let rigid = self.rigid(hoist, &initial)?;

        // [actuator]: defaults from `SimConfig::paper`.
        let a = &self.actuator;
        let ak = |e| param("actuator", &[], e);
        let pb = preset.bounds();
        let bounds = TensionBounds::uniform(
            a.t_min.unwrap_or(pb.t_min()[0]),
            a.t_max.unwrap_or(pb.t_max()[0]),
            pb.hoist_min(),
        )
        .map_err(ak)?;
        let pw = preset.winch();
        let winch = WinchParams::new(
            a.tau.unwrap_or(pw.tau()),
            a.rate_max.unwrap_or(pw.rate_max()),
        )
        .map_err(ak)?;
        config = config
            .with_winch(winch)
            .with_bounds(bounds)
            .with_speed_limit(a.speed_limit.unwrap_or(preset.speed_limit()))
            .map_err(ak)?
            .with_slack_threshold(a.slack_threshold.unwrap_or(preset.slack_threshold()))
            .map_err(ak)?;

        config = self.integrator(config, ts)?;
        config = self.sensing(config)?;

        // [output]
        let every = match self.output.rate_hz {
            None => 1,
            Some(r) => {
                let k = 1.0 / (r * ts);
                if !(r.is_finite() && r > 0.0 && k >= 1.0 - 1e-9 && abs(k - round(k)) < 1e-9 * k) {
                    return Err(SpecError::new(
                        key("output", "rate_hz"),
                        Problem::OutputRate {
                            controller_rate: 1.0 / ts,
                            rate: r,
                        },
                    ));
                }
                round(k) as u64
            }
        };

        let (ship, summary) = ship::build(&self.ship, files, duration)?;
        let crane = crane.with_config(crane_config);
        let law = self.law(crane, bounds, winch, ts, rigid.as_ref())?;
        if matches!(law, AnyLaw::Heading(_) | AnyLaw::HeadingLqr(_))
            && self.sensors.suite.unwrap_or_default() != SuiteKind::Perfect
            && self.sensors.load_imu.is_none()
        {
            return Err(SpecError::new(
                key("controller", "kind"),
                Problem::Conflict(
                    "the heading law needs the load's pose: with a sensor suite fit a load IMU \
                     ([sensors.load_imu]), or remove [sensors] suite, or choose another law",
                ),
            ));
        }
        // The LQR heading law carries its own state across the loop latency through its
        // rigid-body model: with a sensor suite the measurement is handed over unforecast (the
        // pipeline's forecast is the point mass's), the law told the latency in samples (the
        // expected one, with half the jitter).
        let law = match law {
            AnyLaw::HeadingLqr(l) if config.sensing().suite().is_some() => {
                let jitter = config.sensing().bus_timing().loop_jitter();
                let n = round((config.loop_latency() + 0.5 * jitter) / ts) as usize;
                config = config.with_sensing(config.sensing().with_forecast(false));
                AnyLaw::HeadingLqr(
                    l.with_latency(n)
                        .map_err(|e| param("sensors", &[("latency_samples", "latency_s")], e))?,
                )
            }
            other => other,
        };
        if self.sensors.load_imu.is_some() && rigid.is_none() {
            return Err(SpecError::new(
                key("sensors", "load_imu"),
                Problem::Conflict(
                    "a load IMU measures a rigid load's attitude: it needs payload.model = \"rigid\"",
                ),
            ));
        }

        // simulation.actuators / simulation.law: the winch keys need winches, a continuous law
        // a memoryless one.
        let actuators = match (sim.actuators, &self.taglines) {
            (None, Some(_)) => Actuators::Elastic,
            (Some(Actuators::Elastic), None) => {
                return Err(SpecError::new(
                    key("simulation", "actuators"),
                    Problem::Conflict(
                        "actuators = \"elastic\" needs the lines of a [taglines] table",
                    ),
                ));
            }
            (Some(a), Some(_)) if a != Actuators::Elastic => {
                return Err(SpecError::new(
                    KeyPath::table("taglines"),
                    Problem::Conflict(
                        "[taglines] describes elastic lines, but simulation.actuators is not \"elastic\"",
                    ),
                ));
            }
            (a, _) => a.unwrap_or_default(),
        };
        if actuators == Actuators::Elastic
            && let Some((k, _)) = [("tau", a.tau), ("rate_max", a.rate_max)]
                .into_iter()
                .find(|(_, v)| v.is_some())
        {
            return Err(SpecError::new(
                key("actuator", k),
                Problem::Conflict(
                    "a winch parameter, but simulation.actuators = \"elastic\" (the tuggers pay out \
                     length); remove it",
                ),
            ));
        }
        if actuators == Actuators::Ideal
            && let Some((k, _)) = [("tau", a.tau), ("rate_max", a.rate_max)]
                .into_iter()
                .find(|(_, v)| v.is_some())
        {
            return Err(SpecError::new(
                key("actuator", k),
                Problem::WinchKey { key: k },
            ));
        }
        let evaluation = sim.law.unwrap_or_default();
        if evaluation == LawEvaluation::Continuous
            && law.memoryless_command(&Measurement::at_rest(1.0)).is_none()
        {
            return Err(SpecError::new(
                key("simulation", "law"),
                Problem::NotMemoryless { law: law.name() },
            ));
        }
        config = config
            .with_actuators(actuators)
            .with_law_evaluation(evaluation);
        if let Some(t) = &self.taglines {
            if evaluation == LawEvaluation::Continuous {
                return Err(SpecError::new(
                    key("simulation", "law"),
                    Problem::Conflict("elastic taglines take a sampled law (law = \"sampled\")"),
                ));
            }
            let tk = |e| param("taglines", &[("axial_rigidity", "ea")], e);
            let rope = ElasticRope::new(t.ea, t.damping.unwrap_or(0.0)).map_err(tk)?;
            let lines = ElasticTaglines::new(
                rope,
                t.servo_gain.unwrap_or(0.0),
                t.max_speed.unwrap_or(TaglinesSpec::DEFAULT_MAX_SPEED),
            )
            .map_err(tk)?;
            config = config.with_taglines(lines);
        }
        // The winch against the RK4 step (what `Plant::new` checks).
        config.check_winch_step().map_err(ak)?;

        Ok(Built {
            model: SwingModel::new(crane, payload, hoist, ship),
            law,
            config,
            initial,
            output: OutputSettings { every },
            ship: summary,
            rigid,
        })
    }

    /// `[payload]` (rigid keys), `[hoist_rope]`, `[wind]`: the rigid body for the rigid model,
    /// `None` (and no rigid key, rope or wind) for the point mass.
    fn rigid(
        &self,
        hoist: HoistProfile<f64>,
        initial: &SwingState<f64>,
    ) -> Result<Option<BuiltRigid>, SpecError> {
        #[cfg(feature = "std")]
        let wind = self.wind.as_ref();
        #[cfg(not(feature = "std"))]
        let wind: Option<&WindSpec> = None;
        match self.payload.model {
            PayloadKind::PointMass => {
                self.payload.check_point_mass()?;
                for (table, given) in [
                    ("hoist_rope", self.hoist_rope.is_some()),
                    ("wind", wind.is_some()),
                ] {
                    if given {
                        return Err(SpecError::new(
                            KeyPath::table(table),
                            Problem::RigidOnly { key: table },
                        ));
                    }
                }
                Ok(None)
            }
            PayloadKind::Rigid => {
                #[allow(unused_mut)] // mutated with `std` only (the wind)
                let mut built =
                    self.payload
                        .rigid_body(hoist, self.hoist_rope.as_ref(), initial)?;
                #[cfg(feature = "std")]
                if let Some(w) = wind {
                    // Every wind key validated into the library's objects, the drag on the
                    // rigid body's right-hand side.
                    let BuiltWind { wind, drag } = w.build()?;
                    built.body = built.body.with_wind(crate::wind::WindLoad::new(wind, drag));
                }
                let _ = wind;
                Ok(Some(built))
            }
        }
    }

    /// `[initial]`, in the point mass's range ([`PointMass::max_initial_rate`]; ψ within ±80°,
    /// inside the model's `acos(min_cos_psi)`).
    fn initial(&self, pm: &PointMass<f64>) -> Result<SwingState<f64>, SpecError> {
        let i = &self.initial;
        let deg = |x: Option<f64>| x.unwrap_or(0.0).to_radians();
        for (k, v) in [
            ("theta_deg", i.theta_deg),
            ("psi_deg", i.psi_deg),
            ("theta_dot_deg_s", i.theta_dot_deg_s),
            ("psi_dot_deg_s", i.psi_dot_deg_s),
        ] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return Err(SpecError::new(
                    key("initial", k),
                    Problem::NotFinite { value: v },
                ));
            }
        }
        let rate = pm.max_initial_rate().to_degrees();
        for (k, v, max) in [
            ("theta_deg", i.theta_deg, 180.0),
            ("psi_deg", i.psi_deg, 80.0),
            ("theta_dot_deg_s", i.theta_dot_deg_s, rate),
            ("psi_dot_deg_s", i.psi_dot_deg_s, rate),
        ] {
            if let Some(v) = v
                && !(-max..=max).contains(&v)
            {
                return Err(SpecError::new(
                    key("initial", k),
                    Problem::OutOfRange {
                        value: v,
                        min: -max,
                        max,
                    },
                ));
            }
        }
        Ok(SwingState::new(
            deg(i.theta_deg),
            deg(i.psi_deg),
            deg(i.theta_dot_deg_s),
            deg(i.psi_dot_deg_s),
        ))
    }

    /// `[crane]`: the geometry through [`CraneGeometry::new`], the chain and the configuration.
    fn crane(&self) -> Result<(Crane<f64>, CraneConfig<f64>), SpecError> {
        let c = &self.crane;
        let p = CraneGeometrySpec::<f64>::paper();
        let geometry = CraneGeometry::new(CraneGeometrySpec {
            l_o2d: c.l_o2d.unwrap_or(p.l_o2d),
            l_oe: c.l_oe.unwrap_or(p.l_oe),
            l_ef: c.l_ef.unwrap_or(p.l_ef),
            l_oh: c.l_oh.unwrap_or(p.l_oh),
            l_hm: c.l_hm.unwrap_or(p.l_hm),
            l_mn: c.l_mn.unwrap_or(p.l_mn),
            beta1: c.beta1_deg.map_or(p.beta1, f64::to_radians),
            beta2: c.beta2_deg.map_or(p.beta2, f64::to_radians),
            base_offset: c.base_offset.map_or(p.base_offset, Vector3::from),
        })
        .map_err(|e| {
            param(
                "crane",
                &[("beta1", "beta1_deg"), ("beta2", "beta2_deg")],
                e,
            )
        })?;
        let order = match c.chain {
            Some(Chain::Deck) => ChainOrder::Deck,
            Some(Chain::Paper) | None => ChainOrder::default(),
        };
        let paper = CraneConfig::<f64>::paper();
        let config = CraneConfig::new(
            c.slew_deg.map_or(paper.slew(), f64::to_radians),
            c.luff_deg.map_or(paper.luff(), f64::to_radians),
        )
        .map_err(|e| param("crane", &[("slew", "slew_deg"), ("luff", "luff_deg")], e))?;
        Ok((Crane::new(geometry, order, paper), config))
    }

    /// `[hoist]` for a run of `duration` \[s\].
    fn hoist(&self, duration: f64) -> Result<HoistProfile<f64>, SpecError> {
        let hoist = match self.hoist {
            HoistSpec::Constant(ConstantHoist { length }) => HoistProfile::constant(length),
            HoistSpec::Linear(LinearHoist { l0, rate }) => HoistProfile::linear(l0, rate),
            HoistSpec::Smooth(SmoothHoist {
                l0,
                l1,
                t0,
                duration,
            }) => HoistProfile::smooth(l0, l1, t0.unwrap_or(0.0), duration),
        }
        .map_err(|e| param("hoist", &[("hoist_length", "length")], e))?;
        if let HoistSpec::Linear(LinearHoist { l0, rate }) = self.hoist {
            let end = l0 + rate * duration;
            if end <= 0.05 {
                return Err(SpecError::new(
                    key("hoist", "rate"),
                    Problem::HoistTooShort { end },
                ));
            }
        }
        Ok(hoist)
    }

    /// `[integrator]` into the run settings: each field defaults on its own.
    fn integrator(&self, config: SimConfig<f64>, ts: f64) -> Result<SimConfig<f64>, SpecError> {
        let it = &self.integrator;
        let kind = it.kind.unwrap_or_default();
        let foreign: &[(&'static str, Option<f64>)] = match kind {
            IntegratorKind::Dopri5 => &[("step", it.step)],
            IntegratorKind::Rk4 => &[("rtol", it.rtol), ("atol", it.atol)],
        };
        if let Some(&(k, _)) = foreign.iter().find(|(_, v)| v.is_some()) {
            let (owner, this) = match kind {
                IntegratorKind::Dopri5 => ("rk4", "dopri5 (the default kind)"),
                IntegratorKind::Rk4 => ("dopri5", "rk4"),
            };
            return Err(SpecError::new(
                key("integrator", k),
                Problem::OtherIntegrator {
                    key: k,
                    owner,
                    this,
                },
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
        let config = config
            .with_integrator(integrator)
            .map_err(|e| param("integrator", &[], e))?;
        if let Integrator::Rk4 { step } = integrator {
            let k = ts / step;
            if abs(k - round(k)) > 1e-9 * k {
                return Err(SpecError::new(
                    key("integrator", "step"),
                    Problem::StepNotDividing { period: ts, step },
                ));
            }
        }
        Ok(config)
    }

    /// `[sensors]` into the run settings: perfect sensing and no latency unless given.
    fn sensing(&self, config: SimConfig<f64>) -> Result<SimConfig<f64>, SpecError> {
        let se = &self.sensors;
        let sk = |e| param("sensors", &[], e);
        let kind = se.suite.unwrap_or_default();
        let mut config = config;
        match kind {
            SuiteKind::Perfect => {
                let only_typical = [
                    ("seed", se.seed.is_some()),
                    ("rope_angle", se.rope_angle.is_some()),
                    ("mass_prior_error_pct", se.mass_prior_error_pct.is_some()),
                    ("process_noise", se.process_noise.is_some()),
                    ("input_noise", se.input_noise.is_some()),
                    ("mass_feedback", se.mass_feedback.is_some()),
                    ("bias_estimation", se.bias_estimation.is_some()),
                    ("streams", se.streams.is_some()),
                    ("noise_factor", se.noise_factor.is_some()),
                    ("mru", se.mru.is_some()),
                    ("encoders", se.encoders.is_some()),
                    ("load_cells", se.load_cells.is_some()),
                    ("dropped_frames", se.dropped_frames.is_some()),
                    ("dropped_readings", se.dropped_readings.is_some()),
                    ("known_latency", se.known_latency.is_some()),
                    ("load_imu", se.load_imu.is_some()),
                ];
                if let Some(&(k, _)) = only_typical.iter().find(|(_, set)| *set) {
                    return Err(SpecError::new(
                        key("sensors", k),
                        Problem::TypicalOnly { key: k },
                    ));
                }
            }
            SuiteKind::Typical => {
                let mut suite = SensorSuite::typical(se.seed.unwrap_or(SensorsSpec::DEFAULT_SEED));
                if !se.rope_angle.unwrap_or(true) {
                    suite = suite.without_rope_angle();
                }
                suite = sensor_errors(suite, se)?;
                let mut outage = None;
                if let Some(k) = &se.load_imu {
                    let seed = k
                        .seed
                        .unwrap_or(se.seed.unwrap_or(SensorsSpec::DEFAULT_SEED));
                    suite = suite.with_load_imu(Some(load_imu(k, seed)?));
                    outage = k.heading_outage_s;
                }
                let paper = EstimatorSettings::<f64>::paper();
                let prior = self
                    .payload
                    .payload
                    .with_mass_error_pct(se.mass_prior_error_pct.unwrap_or(0.0))
                    .map_err(|e| {
                        param(
                            "sensors",
                            &[
                                ("mass", "mass_prior_error_pct"),
                                ("mass_error_pct", "mass_prior_error_pct"),
                            ],
                            e,
                        )
                    })?
                    .mass();
                let settings = paper
                    .with_mass_prior(prior, paper.mass_variance())
                    .and_then(|s| s.with_gravity(self.payload.payload.gravity()))
                    .and_then(|s| {
                        s.with_process_noise(se.process_noise.unwrap_or(paper.process_noise()))
                    })
                    .map_err(sk)?;
                let settings = match se.input_noise {
                    Some(c) => settings.with_input_noise(Some(c)).map_err(sk)?,
                    None => settings,
                };
                let settings = settings.with_bias_estimation(
                    se.bias_estimation
                        .unwrap_or(false)
                        .then(BiasSettings::typical),
                );
                let mut sensing = Sensing::perfect()
                    .with_suite(suite, settings)
                    .with_mass_feedback(se.mass_feedback.unwrap_or(true));
                if let Some([from, to]) = outage {
                    sensing = sensing.with_heading_outage(from, to).map_err(|e| {
                        param(
                            "sensors.load_imu",
                            &[("heading_outage", "heading_outage_s")],
                            e,
                        )
                    })?;
                }
                config = config.with_sensing(sensing);
            }
        }
        let bus = BusTiming::ideal()
            .with_loop_jitter(se.jitter_s.unwrap_or(0.0))
            .and_then(|b| b.with_missed_commands(se.missed_commands.unwrap_or(0.0)))
            .and_then(|b| b.with_dropped_frames(se.dropped_frames.unwrap_or(0.0)))
            .and_then(|b| b.with_dropped_readings(se.dropped_readings.unwrap_or(0.0)))
            .map_err(|e| param("sensors", &[("loop_jitter", "jitter_s")], e))?
            .with_seed(se.bus_seed.unwrap_or(0))
            .with_known_latency(se.known_latency.unwrap_or(true));
        config = config.with_sensing(config.sensing().with_bus_timing(bus));
        let config = config
            .with_loop_latency(se.latency_s.unwrap_or(0.0))
            .map_err(|e| param("sensors", &[("loop_latency", "latency_s")], e))?;
        crate::simulation::check_loop_jitter(
            config.loop_latency(),
            bus.loop_jitter(),
            config.sample_period(),
        )
        .map_err(|e| param("sensors", &[("loop_jitter", "jitter_s")], e))?;
        Ok(config)
    }

    /// `[controller]`: the law, its plant model built on the spec's crane and payload.
    fn law(
        &self,
        crane: Crane<f64>,
        bounds: TensionBounds<f64>,
        winch: WinchParams<f64>,
        ts: f64,
        rigid: Option<&BuiltRigid>,
    ) -> Result<AnyLaw<f64>, SpecError> {
        let payload = self.payload.payload;
        let plant = |mass_error_pct: Option<f64>| -> Result<PlantModel<f64>, SpecError> {
            let believed = Payload::new(payload.mass(), payload.gravity())
                .map_err(|e| param("payload", &[], e))?;
            PlantModel::new(believed, crane)
                .with_mass_error_pct(mass_error_pct.unwrap_or(0.0))
                .map_err(|e| param("controller", &[("mass", "mass_error_pct")], e))
        };
        let alloc = AllocationSettings::<f64>::paper();
        let settings = |pct, frac: Option<f64>, pre: Option<f64>, floor: Floor| {
            let (fraction, u) = alloc.hoist_floor();
            AllocationSettings::new(
                plant(pct)?,
                bounds,
                frac.unwrap_or(alloc.hoist_min_fraction()),
                pre.unwrap_or(alloc.pretension()),
            )
            .and_then(|s| s.with_hoist_floor(floor.0.unwrap_or(fraction), floor.1.unwrap_or(u)))
            .and_then(|s| s.with_floor_latency(floor.2.unwrap_or(alloc.floor_latency())))
            .and_then(|s| s.with_floor_margin(floor.3.unwrap_or(alloc.floor_margin())))
            .map_err(|e| param("controller", &[("floor_latency", "floor_latency_s")], e))
        };
        let kc = |e: ParamError| param("controller", &[("pretension", "pretension")], e);
        // The heading laws need the rigid payload.
        let rigid_only = |k: &'static str| {
            rigid.ok_or_else(|| {
                SpecError::new(key("controller", "kind"), Problem::RigidOnly { key: k })
            })
        };
        Ok(match self.controller {
            ControllerSpec::None(_) => AnyLaw::None(NoControl),
            ControllerSpec::Pretension(PretensionSpec { tension, tensions }) => {
                let law = match (tension, tensions) {
                    (Some(_), Some(_)) => {
                        return Err(SpecError::new(
                            key("controller", "tensions"),
                            Problem::Conflict(
                                "expected `tension` (every line) or `tensions` (one per line), \
                                 not both",
                            ),
                        ));
                    }
                    (_, Some(t)) => ConstantPretension::per_line(t).map_err(|e| {
                        param(
                            "controller",
                            &[
                                ("pretension[0]", "tensions"),
                                ("pretension[1]", "tensions"),
                                ("pretension[2]", "tensions"),
                            ],
                            e,
                        )
                    })?,
                    (t, None) => {
                        ConstantPretension::new(t.unwrap_or(ConstantPretension::paper().tension()))
                            .map_err(|e| param("controller", &[("pretension", "tension")], e))?
                    }
                };
                AnyLaw::Pretension(law)
            }
            ControllerSpec::LineDamper(LineDamperSpec {
                pretension,
                damping,
                rate_reference,
            }) => {
                let paper = LineDamper::<f64>::paper();
                let law = LineDamper::new(
                    pretension.unwrap_or(paper.pretension()),
                    damping.unwrap_or(paper.damping()),
                    bounds,
                )
                .map_err(kc)?
                .with_reference(match rate_reference {
                    Some(RateReferenceKind::JibHead) => RateReference::JibHead,
                    Some(RateReferenceKind::ExitPoint) => RateReference::ExitPoint,
                    // Left out: the library's default.
                    None => paper.reference(),
                });
                AnyLaw::LineDamper(law)
            }
            ControllerSpec::AirDamping(AirDampingSpec {
                damping,
                pretension,
                hoist_min_fraction,
                mass_error_pct,
                hoist_floor_fraction,
                mass_uncertainty_pct,
                floor_latency_s,
                floor_margin,
            }) => AnyLaw::AirDamping(
                AirDamping::new(
                    settings(
                        mass_error_pct,
                        hoist_min_fraction,
                        pretension,
                        (
                            hoist_floor_fraction,
                            mass_uncertainty_pct,
                            floor_latency_s,
                            floor_margin,
                        ),
                    )?,
                    damping.unwrap_or(AirDamping::<f64>::paper().damping()),
                )
                .map_err(kc)?,
            ),
            ControllerSpec::Tracking(TrackingSpec {
                kp,
                kd,
                ki,
                lead,
                pretension,
                hoist_min_fraction,
                mass_error_pct,
                hoist_floor_fraction,
                mass_uncertainty_pct,
                floor_latency_s,
                floor_margin,
            }) => {
                let d = TrackingGains::default_for(winch.tau(), ts).map_err(kc)?;
                let gains = TrackingGains::new(
                    kp.unwrap_or(d.kp()),
                    kd.unwrap_or(d.kd()),
                    ki.unwrap_or(d.ki()),
                    lead.unwrap_or(d.lead()),
                )
                .map_err(kc)?;
                AnyLaw::Tracking(
                    Tracking::new(
                        settings(
                            mass_error_pct,
                            hoist_min_fraction,
                            pretension,
                            (
                                hoist_floor_fraction,
                                mass_uncertainty_pct,
                                floor_latency_s,
                                floor_margin,
                            ),
                        )?,
                        gains,
                        ts,
                    )
                    .map_err(kc)?,
                )
            }
            ControllerSpec::Heading(HeadingSpec {
                yaw_deg,
                yaw_rate_max_deg_s,
                kp_yaw,
                kd_yaw,
                ki_yaw,
                kp,
                kd,
                ki,
                lead,
                pretension,
                hoist_min_fraction,
                mass_error_pct,
                hoist_floor_fraction,
            }) => {
                let rigid = rigid_only("kind = \"heading\"")?;
                let d = HeadingTracking::<f64>::default_swing_gains();
                let lateral = TrackingGains::new(
                    kp.unwrap_or(d.kp()),
                    kd.unwrap_or(d.kd()),
                    ki.unwrap_or(d.ki()),
                    lead.unwrap_or(d.lead()),
                )
                .map_err(kc)?;
                let hp = HeadingGains::<f64>::paper();
                let heading = HeadingGains::new(
                    kp_yaw.unwrap_or(hp.kp()),
                    kd_yaw.unwrap_or(hp.kd()),
                    ki_yaw.unwrap_or(hp.ki()),
                    yaw_rate_max_deg_s.map_or(hp.max_rate(), f64::to_radians),
                )
                .map_err(|e| param("controller", &[("yaw_rate_max", "yaw_rate_max_deg_s")], e))?;
                let law = HeadingTracking::new(
                    settings(
                        mass_error_pct,
                        hoist_min_fraction,
                        pretension,
                        (hoist_floor_fraction, None, None, None),
                    )?,
                    rigid.body.load(),
                    lateral,
                    heading,
                    ts,
                )
                .map_err(kc)?
                .with_setpoint(yaw_deg.unwrap_or(0.0).to_radians())
                .map_err(|e| param("controller", &[("yaw_setpoint", "yaw_deg")], e))?;
                AnyLaw::Heading(law)
            }
            ControllerSpec::HeadingLqr(HeadingLqrSpec {
                yaw_deg,
                yaw_rate_max_deg_s,
                sigma_position,
                sigma_yaw,
                sigma_tilt,
                sigma_velocity,
                sigma_rate,
                sigma_yaw_integral,
                sigma_command,
                sigma_hoist,
                pretension,
                hoist_min_fraction,
                mass_error_pct,
                hoist_floor_fraction,
            }) => {
                let rigid = rigid_only("kind = \"heading_lqr\"")?;
                let d = LqrWeights::<f64>::default();
                let weights = d
                    .with_position(sigma_position.unwrap_or(d.position()))
                    .and_then(|w| w.with_yaw(sigma_yaw.unwrap_or(d.yaw())))
                    .and_then(|w| w.with_tilt(sigma_tilt.unwrap_or(d.tilt())))
                    .and_then(|w| w.with_velocity(sigma_velocity.unwrap_or(d.velocity())))
                    .and_then(|w| w.with_rate(sigma_rate.unwrap_or(d.rate())))
                    .and_then(|w| {
                        w.with_yaw_integral(sigma_yaw_integral.unwrap_or(d.yaw_integral()))
                    })
                    .and_then(|w| w.with_command(sigma_command.unwrap_or(d.command())))
                    .and_then(|w| w.with_hoist(sigma_hoist.unwrap_or(d.hoist())))
                    // The weights' fields are their keys.
                    .map_err(|e| param("controller", &[], e))?;
                let law = HeadingLqr::new(
                    settings(
                        mass_error_pct,
                        hoist_min_fraction,
                        pretension,
                        (hoist_floor_fraction, None, None, None),
                    )?,
                    rigid.body.load(),
                    yaw_rate_max_deg_s.unwrap_or(2.0).to_radians(),
                    ts,
                )
                .map_err(|e| param("controller", &[("yaw_rate_max", "yaw_rate_max_deg_s")], e))?
                .with_actuator_lag(winch.tau())
                .map_err(|e| param("actuator", &[("actuator_lag", "tau")], e))?
                .with_weights(weights)
                .with_setpoint(yaw_deg.unwrap_or(0.0).to_radians())
                .map_err(|e| param("controller", &[("yaw_setpoint", "yaw_deg")], e))?;
                AnyLaw::HeadingLqr(law)
            }
        })
    }
}

/// The hard hoist floor's keys of `[controller]`: `hoist_floor_fraction`,
/// `mass_uncertainty_pct`, `floor_latency_s`, `floor_margin`.
type Floor = (Option<f64>, Option<f64>, Option<f64>, Option<f64>);

/// The run-settings preset every default of `[simulation]` and `[actuator]` comes from.
fn preset() -> Result<SimConfig<f64>, SpecError> {
    SimConfig::<f64>::paper(1.0).map_err(|e| param("simulation", &[], e))
}

/// The `[sensors]` error keys on top of the typical suite: per-axis, per-line and per-cell
/// biases and scale errors, the MRU's mounting rotation, noise bandwidths, the noise factor and
/// the noise streams. Every error names its key.
/// The load IMU of `[sensors.load_imu]`: [`LoadImu::typical`](crate::sensors::LoadImu::typical)
/// with each key given overriding its figure.
fn load_imu(k: &LoadImuKeys, seed: u64) -> Result<crate::sensors::LoadImu<f64>, SpecError> {
    use crate::sensors::{ChannelSpec, HeadingOutages, LoadImu};
    let deg = core::f64::consts::PI / 180.0;
    let pk = |e| param("sensors.load_imu", &[], e);
    let point = nalgebra::Vector3::from(k.point.unwrap_or([0.0; 3]));
    let typical = LoadImu::typical(point, seed);
    let mut spec = *typical.spec();
    spec.point = point;
    let with = |c: ChannelSpec<f64>, sigma: Option<f64>, bias: Option<f64>| {
        ChannelSpec::new(
            sigma.unwrap_or(c.sigma()),
            bias.unwrap_or(c.bias()),
            c.quantum(),
        )
    };
    for i in 0..3 {
        spec.gyro[i] = with(
            spec.gyro[i],
            k.gyro_sigma_deg_s.map(|s| s[i] * deg),
            k.gyro_bias_deg_s.map(|b| b[i] * deg),
        )
        .map_err(pk)?;
        spec.accelerometer[i] = with(
            spec.accelerometer[i],
            k.accel_sigma.map(|s| s[i]),
            k.accel_bias.map(|b| b[i]),
        )
        .map_err(pk)?;
    }
    spec.heading = with(
        spec.heading,
        k.heading_sigma_deg.map(|s| s * deg),
        k.heading_bias_deg.map(|b| b * deg),
    )
    .map_err(pk)?;
    let imu =
        LoadImu::new(spec, *typical.imu_timing(), *typical.heading_timing(), seed).map_err(pk)?;
    let outages = match (k.heading_mean_up_s, k.heading_mean_down_s) {
        (None, None) => None,
        (up, down) => Some(
            HeadingOutages::new(up.unwrap_or(f64::NAN), down.unwrap_or(f64::NAN)).map_err(|e| {
                param(
                    "sensors.load_imu",
                    &[
                        ("mean_up_s", "heading_mean_up_s"),
                        ("mean_down_s", "heading_mean_down_s"),
                    ],
                    e,
                )
            })?,
        ),
    };
    Ok(imu.with_heading_outages(outages))
}

fn sensor_errors(suite: SensorSuite<f64>, se: &SensorsSpec) -> Result<SensorSuite<f64>, SpecError> {
    use crate::sensors::{ChannelSpec, MruChannel, Timing};
    type Axis = (
        MruChannel,
        Option<f64>,
        Option<f64>,
        &'static str,
        &'static str,
    );
    let deg = core::f64::consts::PI / 180.0;
    let at = |table: &'static str, name: &'static str| {
        move |error: ParamError| {
            let key = key(table, name);
            SpecError::new(
                key,
                Problem::Param {
                    error,
                    key,
                    other: "",
                },
            )
        }
    };
    let noise = |c: ChannelSpec<f64>| match se.noise_factor {
        Some(f) => c
            .with_noise_factor(f)
            .map_err(at("sensors", "noise_factor")),
        None => Ok(c),
    };
    let coloured = |c: ChannelSpec<f64>, b: Option<f64>, table| match b {
        Some(b) => c.with_bandwidth(b).map_err(at(table, "bandwidth_hz")),
        None => Ok(c),
    };
    // One channel's errors from its table's keys: bias, scale, then the noise factor and the
    // noise bandwidth.
    let errors = |c: ChannelSpec<f64>,
                  (bias, bias_key): (Option<f64>, &'static str),
                  (scale, scale_key): (Option<f64>, &'static str),
                  bandwidth: Option<f64>,
                  table: &'static str| {
        let c = match bias {
            Some(b) => c.with_bias(b).map_err(at(table, bias_key))?,
            None => c,
        };
        let c = match scale {
            Some(s) => c.with_scale(s).map_err(at(table, scale_key))?,
            None => c,
        };
        coloured(noise(c)?, bandwidth, table)
    };
    // A sensor's own latency (a duration) and jitter, on its clock.
    let own_timing = |timing: Timing<f64>, latency: Option<f64>, jitter: Option<f64>, table| {
        let timing = match latency {
            Some(l) => timing.with_latency_s(l).map_err(at(table, "latency_s"))?,
            None => timing,
        };
        match jitter {
            Some(j) => timing.with_jitter_s(j).map_err(at(table, "jitter_s")),
            None => Ok(timing),
        }
    };
    // MRU: per axis.
    let mut mru = *suite.mru();
    let m = se.mru.unwrap_or_default();
    let t = "sensors.mru";
    let (ab, asc) = ("angle_bias_deg", "angle_scale");
    let (rb, rsc) = ("rate_bias_deg_s", "rate_scale");
    let (cb, csc) = ("acceleration_bias", "acceleration_scale");
    let axes: [Axis; 7] = [
        (
            MruChannel::AngleX,
            m.angle_bias_deg.map(|b| b[0] * deg),
            m.angle_scale.map(|s| s[0]),
            ab,
            asc,
        ),
        (
            MruChannel::AngleY,
            m.angle_bias_deg.map(|b| b[1] * deg),
            m.angle_scale.map(|s| s[1]),
            ab,
            asc,
        ),
        (
            MruChannel::RateX,
            m.rate_bias_deg_s.map(|b| b[0] * deg),
            m.rate_scale.map(|s| s[0]),
            rb,
            rsc,
        ),
        (
            MruChannel::RateY,
            m.rate_bias_deg_s.map(|b| b[1] * deg),
            m.rate_scale.map(|s| s[1]),
            rb,
            rsc,
        ),
        (
            MruChannel::AccelerationX,
            m.acceleration_bias.map(|b| b[0]),
            m.acceleration_scale.map(|s| s[0]),
            cb,
            csc,
        ),
        (
            MruChannel::AccelerationY,
            m.acceleration_bias.map(|b| b[1]),
            m.acceleration_scale.map(|s| s[1]),
            cb,
            csc,
        ),
        (
            MruChannel::AccelerationZ,
            m.acceleration_bias.map(|b| b[2]),
            m.acceleration_scale.map(|s| s[2]),
            cb,
            csc,
        ),
    ];
    for (ch, bias, scale, bias_key, scale_key) in axes {
        let c = mru.channel_specs()[ch as usize];
        let c = errors(c, (bias, bias_key), (scale, scale_key), m.bandwidth_hz, t)?;
        mru = mru.with_channel(ch, c);
    }
    if let Some(d) = m.misalignment_deg {
        mru = mru
            .with_misalignment(Vector3::new(d[0], d[1], d[2]) * deg)
            .map_err(at(t, "misalignment_deg"))?;
    }
    if m.latency_s.is_some() || m.jitter_s.is_some() {
        mru = mru
            .with_timing(own_timing(*mru.timing(), m.latency_s, m.jitter_s, t)?)
            .map_err(at(t, "latency_s"))?;
    }
    // Encoders: per line (the lengths; the speeds take the noise factor only).
    let mut enc = *suite.encoders();
    let e = se.encoders.unwrap_or_default();
    let t = "sensors.encoders";
    for line in 0..4 {
        let c = errors(
            enc.line_specs()[line],
            (e.offset_m.map(|o| o[line]), "offset_m"),
            (e.scale.map(|s| s[line]), "scale"),
            e.bandwidth_hz,
            t,
        )?;
        enc = enc.with_line_length(line, c).map_err(at(t, "offset_m"))?;
        if let Some(sp) = enc.speed_spec() {
            enc = enc
                .with_line_speed(line, noise(sp)?)
                .map_err(at("sensors", "noise_factor"))?;
        }
    }
    if e.latency_s.is_some() || e.jitter_s.is_some() {
        enc = enc
            .with_timing(own_timing(*enc.timing(), e.latency_s, e.jitter_s, t)?)
            .map_err(at(t, "latency_s"))?;
    }
    // Load cells: per cell.
    let mut lc = *suite.load_cells();
    let l = se.load_cells.unwrap_or_default();
    let t = "sensors.load_cells";
    for cell in 0..4 {
        let c = errors(
            lc.cell_specs()[cell],
            (l.offset_n.map(|o| o[cell]), "offset_n"),
            (l.gain_error.map(|g| g[cell]), "gain_error"),
            l.bandwidth_hz,
            t,
        )?;
        lc = lc.with_cell(cell, c).map_err(at(t, "offset_n"))?;
    }
    if l.latency_s.is_some() || l.jitter_s.is_some() {
        lc = lc
            .with_timing(own_timing(*lc.timing(), l.latency_s, l.jitter_s, t)?)
            .map_err(at(t, "latency_s"))?;
    }
    // The rope-angle sensor takes the noise factor.
    let ra = match suite.rope_angle() {
        Some(r) => {
            let mut r = *r;
            for axis in 0..2 {
                let c = noise(r.axis_specs()[axis])?;
                r = r
                    .with_axis(axis, c)
                    .map_err(at("sensors", "noise_factor"))?;
            }
            Some(r)
        }
        None => None,
    };
    let mut suite = suite
        .with_mru(mru)
        .with_encoders(enc)
        .with_load_cells(lc)
        .with_rope_angle(ra);
    if se.streams.unwrap_or_default() == StreamsKind::PerChannel {
        suite = suite.with_channel_streams();
    }
    Ok(suite)
}
