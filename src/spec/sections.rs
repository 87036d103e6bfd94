//! The tables of a plant specification other than `[ship]` (see `ship.rs`): what each key
//! means, its unit and its default. Every table and every variant refuses unknown keys; an
//! absent key is `None` and takes the library preset named on it when the spec is built.

#[cfg(feature = "std")]
use serde::Deserialize;
use serde::Serialize;

use super::error::{KeyPath, Problem, SpecError};
use crate::simulation::{Actuators, LawEvaluation};

/// `[simulation]`: duration, controller period, singularity threshold and the loop's modes.
///
/// # Example
/// ```
/// use ttas::spec::SimulationSpec;
/// let s = SimulationSpec { sample_period: Some(0.01), ..SimulationSpec::new(10.0) };
/// assert_eq!(s.duration, 10.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time \[s\] (required): in `(0, 86400]`, a whole number of controller periods.
    pub duration: f64,
    /// Controller sample period \[s\] (default: `SimConfig::paper`'s, 0.02).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_period: Option<f64>,
    /// Stop when `|cos ψ|` falls below this (default: `SimConfig::paper`'s, 0.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_cos_psi: Option<f64>,
    /// `"winch"` (default: lag and rate limit of `[actuator]`), `"ideal"` (tension = command)
    /// or `"elastic"` (elastic taglines on length-controlled tuggers, the lines of
    /// `[taglines]`; the default when `[taglines]` is given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<Actuators>,
    /// `"sampled"` (default: once per controller period, held) or `"continuous"` (inside the
    /// right-hand side; memoryless laws only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub law: Option<LawEvaluation>,
    /// Evaluations the integrator may spend per simulated second, in `[10³, 10¹²]` (default:
    /// `SimConfig::DEFAULT_WORK_BUDGET`, 10⁶); a run that needs more fails with
    /// `SimError::WorkBudget` instead of running on (see `SimConfig::with_work_budget`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub work_budget: Option<u64>,
}

impl SimulationSpec {
    /// The longest run a spec describes \[s\] (one day).
    pub const MAX_DURATION: f64 = 86_400.0;

    /// A run of `duration` \[s\], every other key left out.
    #[must_use]
    pub fn new(duration: f64) -> Self {
        Self {
            duration,
            sample_period: None,
            min_cos_psi: None,
            actuators: None,
            law: None,
            work_budget: None,
        }
    }

    /// The duration if it lies in `(0, MAX_DURATION]` (the first check of
    /// [`PlantSpec::build`](super::PlantSpec::build); whether it is a whole number of
    /// controller periods is checked there).
    ///
    /// # Errors
    /// [`Problem::Duration`] at `simulation.duration`.
    ///
    /// # Example
    /// ```
    /// use ttas::spec::SimulationSpec;
    /// assert_eq!(SimulationSpec::new(60.0).checked_duration()?, 60.0);
    /// assert!(SimulationSpec::new(0.0).checked_duration().is_err());
    /// # Ok::<(), ttas::spec::SpecError>(())
    /// ```
    pub fn checked_duration(&self) -> Result<f64, SpecError> {
        let d = self.duration;
        if d.is_finite() && d > 0.0 && d <= Self::MAX_DURATION {
            Ok(d)
        } else {
            Err(SpecError::new(
                KeyPath::new("simulation", "duration"),
                Problem::Duration { value: d },
            ))
        }
    }
}

optional_keys! {
    /// `[initial]`: the initial swing state, in degrees (each 0 when left out).
    ///
    /// # Example
    /// ```
    /// use ttas::spec::InitialSpec;
    /// let i = InitialSpec { psi_deg: Some(3.0), ..Default::default() };
    /// assert_eq!(i.theta_deg, None); // 0 when built
    /// ```
    pub struct InitialSpec {
        /// θ(0) \[deg\], in `[−180, 180]`.
        pub theta_deg: Option<f64>,
        /// ψ(0) \[deg\], in `[−80, 80]`.
        pub psi_deg: Option<f64>,
        /// θ̇(0) \[deg/s\], within ± the point mass's
        /// [`max_initial_rate`](crate::swing::PointMass::max_initial_rate) (`10 √(2 g / l(0))`:
        /// ±2316 deg/s on a 1.2 m rope).
        pub theta_dot_deg_s: Option<f64>,
        /// ψ̇(0) \[deg/s\], as θ̇(0).
        pub psi_dot_deg_s: Option<f64>,
    }
}

optional_keys! {
    /// `[crane]`: any crane of the paper's layout. Each length and angle left out takes
    /// [`CraneGeometrySpec::paper`](crate::crane::CraneGeometrySpec::paper)'s value (Table 1),
    /// the slew and luff [`CraneConfig::paper`](crate::crane::CraneConfig::paper)'s; the values
    /// are validated together by [`CraneGeometry::new`](crate::crane::CraneGeometry::new) and
    /// [`CraneConfig::new`](crate::crane::CraneConfig::new).
    ///
    /// # Example
    /// ```
    /// use ttas::spec::{Chain, CraneSpec};
    /// let c: CraneSpec = toml::from_str("l_mn = 0.6\nchain = \"deck\"\nluff_deg = 40.0")?;
    /// assert_eq!((c.l_mn, c.chain, c.l_oe), (Some(0.6), Some(Chain::Deck), None));
    /// assert!(toml::from_str::<CraneSpec>("l_mm = 0.6").is_err()); // unknown key
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct CraneSpec {
        /// O2 to the jib head D \[m\].
        pub l_o2d: Option<f64>,
        /// O2 to E, the root of knuckle jib I \[m\].
        pub l_oe: Option<f64>,
        /// Knuckle jib I, E to F \[m\].
        pub l_ef: Option<f64>,
        /// O2 to H, the root of knuckle jibs II and III \[m\].
        pub l_oh: Option<f64>,
        /// H to M and H to R \[m\].
        pub l_hm: Option<f64>,
        /// Knuckle jibs II and III \[m\].
        pub l_mn: Option<f64>,
        /// Knuckle jib I angle β1 \[deg\].
        pub beta1_deg: Option<f64>,
        /// Knuckle jibs II/III angle β2 \[deg\].
        pub beta2_deg: Option<f64>,
        /// Crane base `1P2` in ship coordinates \[m\].
        pub base_offset: Option<[f64; 3]>,
        /// Slew θ2z \[deg\].
        pub slew_deg: Option<f64>,
        /// Luff θ2y \[deg\].
        pub luff_deg: Option<f64>,
        /// The rotation chain (default `"paper"`).
        pub chain: Option<Chain>,
    }
}

/// `crane.chain`: [`ChainOrder`](crate::crane::ChainOrder) as the file spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum Chain {
    /// The paper's chain.
    Paper,
    /// Slew about the deck normal.
    Deck,
}

/// `[hoist]`, tagged by `kind`: the hoist rope length over time
/// ([`HoistProfile`](crate::swing::HoistProfile)).
///
/// # Example
/// ```
/// use ttas::spec::{HoistSpec, SmoothHoist};
/// let h: HoistSpec = toml::from_str("kind = \"smooth\"\nl0 = 1.8\nl1 = 0.6\nduration = 20.0")?;
/// assert_eq!(h, HoistSpec::Smooth(SmoothHoist { l0: 1.8, l1: 0.6, t0: None, duration: 20.0 }));
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HoistSpec {
    /// `kind = "constant"`.
    Constant(ConstantHoist),
    /// `kind = "linear"`.
    Linear(LinearHoist),
    /// `kind = "smooth"`.
    Smooth(SmoothHoist),
}

/// `hoist.kind = "constant"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct ConstantHoist {
    /// Rope length \[m\] (required).
    pub length: f64,
}

/// `hoist.kind = "linear"`: `l(t) = l0 + rate·t`, staying above 0.05 m over the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct LinearHoist {
    /// Length at t = 0 \[m\] (required).
    pub l0: f64,
    /// Rate \[m/s\] (required; < 0 hoists).
    pub rate: f64,
}

/// `hoist.kind = "smooth"`: a quintic transfer from `l0` to `l1` over `[t0, t0 + duration]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct SmoothHoist {
    /// Start length \[m\] (required).
    pub l0: f64,
    /// End length \[m\] (required).
    pub l1: f64,
    /// Start time \[s\] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t0: Option<f64>,
    /// Transfer time \[s\] (required).
    pub duration: f64,
}

/// A variant without keys (`ship.kind = "still"`, `controller.kind = "none"`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct NoKeys {}

/// `[controller]`, tagged by `kind`: the tension law and its gains. Each gain left out takes
/// the law's `paper()` preset ([`TrackingGains::default_for`](crate::control::TrackingGains::default_for)
/// for the tracking law); the allocated laws' settings default to
/// [`AllocationSettings::paper`](crate::control::AllocationSettings::paper), with the
/// scenario's crane, payload and `[actuator]` bounds.
///
/// # Example
/// ```
/// use ttas::spec::{ControllerSpec, PretensionSpec};
/// let c: ControllerSpec = toml::from_str("kind = \"pretension\"\ntensions = [30.0, 20.0, 20.0]")?;
/// assert_eq!(c, ControllerSpec::Pretension(PretensionSpec {
///     tension: None,
///     tensions: Some([30.0, 20.0, 20.0]),
/// }));
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// `kind = "none"`: taglines slack.
    None(NoKeys),
    /// `kind = "pretension"`.
    Pretension(PretensionSpec),
    /// `kind = "line_damper"`.
    LineDamper(LineDamperSpec),
    /// `kind = "air_damping"`.
    AirDamping(AirDampingSpec),
    /// `kind = "tracking"`.
    Tracking(TrackingSpec),
    /// `kind = "heading"`: a rigid load's yaw and swing
    /// ([`HeadingTracking`](crate::control::HeadingTracking)).
    Heading(HeadingSpec),
    /// `kind = "heading_lqr"`: a rigid load's yaw and swing by LQR state feedback
    /// ([`HeadingLqr`](crate::control::HeadingLqr)).
    HeadingLqr(HeadingLqrSpec),
}

optional_keys! {
    /// `controller.kind = "heading_lqr"` (the rigid payload; defaults: the weights
    /// [`LqrWeights::default`](crate::control::LqrWeights), the design's winch lag the
    /// scenario's `[actuator]` one, `AllocationSettings::paper`).
    pub struct HeadingLqrSpec {
        /// The yaw setpoint \[deg\] (default 0).
        pub yaw_deg: Option<f64>,
        /// The setpoint's largest rate \[deg/s\] (default 2).
        pub yaw_rate_max_deg_s: Option<f64>,
        /// The hook's horizontal offset's weight `σ_p` \[m\].
        pub sigma_position: Option<f64>,
        /// The yaw's weight `σ_ψ` \[rad\].
        pub sigma_yaw: Option<f64>,
        /// The tilt's weight `σ_t`.
        pub sigma_tilt: Option<f64>,
        /// The hook's horizontal velocity's weight `σ_v` \[m/s\].
        pub sigma_velocity: Option<f64>,
        /// The yaw and tilt rates' weight `σ_ω` \[rad/s\].
        pub sigma_rate: Option<f64>,
        /// The yaw error integral's weight `σ_iψ` \[rad s\].
        pub sigma_yaw_integral: Option<f64>,
        /// The command's weight `σ_T` \[N\].
        pub sigma_command: Option<f64>,
        /// The hoist's share of a command `σ_h` \[N\].
        pub sigma_hoist: Option<f64>,
        /// The tension the holding search aims every line at \[N\].
        pub pretension: Option<f64>,
        /// Hoist guard `F_R ≥ fraction·m̂·g`.
        pub hoist_min_fraction: Option<f64>,
        /// The law's mass estimate off by this percentage (default 0).
        pub mass_error_pct: Option<f64>,
        /// Hard hoist floor `F_R ≥ fraction·m̂·g` (default 0.3).
        pub hoist_floor_fraction: Option<f64>,
    }
}

optional_keys! {
    /// `controller.kind = "heading"` (the rigid payload with perfect sensing; defaults:
    /// [`HeadingGains::paper`](crate::control::HeadingGains::paper), the swing gains
    /// `TrackingGains::default_for(tau, sample_period)`, `AllocationSettings::paper`).
    pub struct HeadingSpec {
        /// The yaw setpoint \[deg\] (default 0).
        pub yaw_deg: Option<f64>,
        /// The setpoint's largest rate \[deg/s\].
        pub yaw_rate_max_deg_s: Option<f64>,
        /// Yaw proportional gain \[1/s²\].
        pub kp_yaw: Option<f64>,
        /// Yaw derivative gain \[1/s\].
        pub kd_yaw: Option<f64>,
        /// Yaw integral gain \[1/s³\].
        pub ki_yaw: Option<f64>,
        /// Swing proportional gain \[1/s²\].
        pub kp: Option<f64>,
        /// Swing derivative gain \[1/s\].
        pub kd: Option<f64>,
        /// Swing integral gain \[1/s³\].
        pub ki: Option<f64>,
        /// Lead on the command \[samples\].
        pub lead: Option<f64>,
        /// The tension the holding search aims every line at \[N\].
        pub pretension: Option<f64>,
        /// Hoist guard `F_R ≥ fraction·m̂·g`.
        pub hoist_min_fraction: Option<f64>,
        /// The law's mass estimate off by this percentage (default 0).
        pub mass_error_pct: Option<f64>,
        /// Hard hoist floor `F_R ≥ fraction·m̂·g` (default 0.3).
        pub hoist_floor_fraction: Option<f64>,
    }
}

optional_keys! {
    /// `controller.kind = "pretension"`: `tension` (every line) or `tensions` (one per line), not
    /// both (default: `ConstantPretension::paper`).
    pub struct PretensionSpec {
        /// One tension for every line \[N\].
        pub tension: Option<f64>,
        /// `[T1, T2, T3]` \[N\].
        pub tensions: Option<[f64; 3]>,
    }
}

optional_keys! {
    /// `controller.kind = "line_damper"` (defaults: `LineDamper::paper`).
    pub struct LineDamperSpec {
        /// Pretension T0 \[N\].
        pub pretension: Option<f64>,
        /// Damping c \[N·s/m\].
        pub damping: Option<f64>,
        /// What the line rate is measured against.
        pub rate_reference: Option<RateReferenceKind>,
    }
}

/// `controller.rate_reference` of the line damper ([`RateReference`](crate::control::RateReference)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum RateReferenceKind {
    /// Against the moving exit point.
    ExitPoint,
    /// Against the jib head D.
    JibHead,
}

optional_keys! {
    /// `controller.kind = "air_damping"` (defaults: `AirDamping::paper`, `AllocationSettings::paper`).
    pub struct AirDampingSpec {
        /// Damping c \[N·s/m\].
        pub damping: Option<f64>,
        /// Preferred mean tagline tension \[N\].
        pub pretension: Option<f64>,
        /// Hoist guard `F_R ≥ fraction·m̂·g`.
        pub hoist_min_fraction: Option<f64>,
        /// The law's mass estimate off by this percentage (default 0).
        pub mass_error_pct: Option<f64>,
        /// Hard hoist floor `F_R ≥ fraction·m·g` of the true mass (default 0.3;
        /// [`AllocationSettings::with_hoist_floor`](crate::control::AllocationSettings::with_hoist_floor)).
        pub hoist_floor_fraction: Option<f64>,
        /// The mass uncertainty the floor holds for \[%\]: true mass in `[m̂/(1+u), m̂(1+u)]`
        /// (default 0).
        pub mass_uncertainty_pct: Option<f64>,
        /// The loop latency the floor looks ahead by \[s\] (default 0;
        /// [`AllocationSettings::with_floor_latency`](crate::control::AllocationSettings::with_floor_latency)).
        pub floor_latency_s: Option<f64>,
        /// The error in the law's demand along the hoist the floor allows \[m/s²\] (default 0;
        /// [`AllocationSettings::with_floor_margin`](crate::control::AllocationSettings::with_floor_margin)).
        pub floor_margin: Option<f64>,
    }
}

optional_keys! {
    /// `controller.kind = "tracking"` (defaults: `TrackingGains::default_for(tau, sample_period)`,
    /// `AllocationSettings::paper`).
    pub struct TrackingSpec {
        /// Proportional gain \[1/s²\].
        pub kp: Option<f64>,
        /// Derivative gain \[1/s\].
        pub kd: Option<f64>,
        /// Integral gain \[1/s³\].
        pub ki: Option<f64>,
        /// Lead on the command \[samples\].
        pub lead: Option<f64>,
        /// Preferred mean tagline tension \[N\].
        pub pretension: Option<f64>,
        /// Hoist guard `F_R ≥ fraction·m̂·g`.
        pub hoist_min_fraction: Option<f64>,
        /// The law's mass estimate off by this percentage (default 0).
        pub mass_error_pct: Option<f64>,
        /// Hard hoist floor `F_R ≥ fraction·m·g` of the true mass (default 0.3;
        /// [`AllocationSettings::with_hoist_floor`](crate::control::AllocationSettings::with_hoist_floor)).
        pub hoist_floor_fraction: Option<f64>,
        /// The mass uncertainty the floor holds for \[%\]: true mass in `[m̂/(1+u), m̂(1+u)]`
        /// (default 0).
        pub mass_uncertainty_pct: Option<f64>,
        /// The loop latency the floor looks ahead by \[s\] (default 0;
        /// [`AllocationSettings::with_floor_latency`](crate::control::AllocationSettings::with_floor_latency)).
        pub floor_latency_s: Option<f64>,
        /// The error in the law's demand along the hoist the floor allows \[m/s²\] (default 0;
        /// [`AllocationSettings::with_floor_margin`](crate::control::AllocationSettings::with_floor_margin)).
        pub floor_margin: Option<f64>,
    }
}

optional_keys! {
    /// `[actuator]`: the winches and the tension range (defaults: `SimConfig::paper`'s).
    ///
    /// # Example
    /// ```
    /// use ttas::spec::ActuatorSpec;
    /// let a = ActuatorSpec { tau: Some(0.2), ..Default::default() };
    /// assert_eq!(a.t_max, None); // SimConfig::paper's 150 N when built
    /// ```
    pub struct ActuatorSpec {
        /// Lowest tagline tension \[N\] (every line).
        pub t_min: Option<f64>,
        /// Highest tagline tension \[N\] (every line).
        pub t_max: Option<f64>,
        /// Winch first-order lag \[s\].
        pub tau: Option<f64>,
        /// Winch tension rate limit \[N/s\].
        pub rate_max: Option<f64>,
        /// Winch speed limit \[m/s\] (crossings are counted).
        pub speed_limit: Option<f64>,
        /// The run stops when the hoist tension falls through this \[N\].
        pub slack_threshold: Option<f64>,
    }
}

/// `[taglines]`: elastic taglines on length-controlled tuggers
/// ([`ElasticTaglines`](crate::swing::ElasticTaglines): the tension from the line's stretch,
/// `EA (L − s)/s` plus a dashpot while taut, the tugger paying out `s` at
/// `ṡ = sat(k (T − T_cmd), ±v_max)`); it selects `simulation.actuators = "elastic"`.
///
/// # Example
/// ```
/// let t: ttas::spec::TaglinesSpec = toml::from_str("ea = 2.0e5\nservo_gain = 1e-3")?;
/// assert_eq!((t.ea, t.damping, t.servo_gain), (2.0e5, None, Some(1e-3)));
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct TaglinesSpec {
    /// Axial rigidity `EA` of each line \[N\] (required), in `(0, 1e12]`.
    pub ea: f64,
    /// Line damping `c` \[N s/m\] (default 0), in `[0, 1e12]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// The tugger servo's gain `k` \[m/(N s)\] (default 0: fixed-length lines), in `[0, 1]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_gain: Option<f64>,
    /// The tugger's pay-out speed limit `v_max` \[m/s\] (default 2, `SimConfig::paper`'s
    /// winch speed limit), in `(0, 100]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
}

impl TaglinesSpec {
    /// The default pay-out speed limit \[m/s\].
    pub const DEFAULT_MAX_SPEED: f64 = 2.0;
}

optional_keys! {
    /// `[integrator]`: every field defaults on its own (kind `dopri5` with
    /// [`Integrator::dopri5_default`](crate::simulation::Integrator::dopri5_default)'s tolerances,
    /// `rk4` with [`Integrator::rk4_default`](crate::simulation::Integrator::rk4_default)'s step).
    /// `rtol`/`atol` belong to `dopri5`, `step` to `rk4`; a key of the other kind is refused.
    ///
    /// # Example
    /// ```
    /// use ttas::spec::{IntegratorKind, IntegratorSpec};
    /// let i: IntegratorSpec = toml::from_str("kind = \"rk4\"\nstep = 0.002")?;
    /// assert_eq!((i.kind, i.step, i.rtol), (Some(IntegratorKind::Rk4), Some(0.002), None));
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct IntegratorSpec {
        /// `dopri5` (default) or `rk4`.
        pub kind: Option<IntegratorKind>,
        /// Dopri5 relative tolerance.
        pub rtol: Option<f64>,
        /// Dopri5 absolute tolerance.
        pub atol: Option<f64>,
        /// RK4 step \[s\], dividing the controller period.
        pub step: Option<f64>,
    }
}

/// `integrator.kind`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Adaptive Dormand–Prince 5(4).
    #[default]
    Dopri5,
    /// Classical RK4, fixed step.
    Rk4,
}

optional_keys! {
    /// `[output]`: output sampling.
    pub struct OutputSpec {
        /// Output rate \[Hz\]; the controller rate divided by a whole number (default: the
        /// controller rate).
        pub rate_hz: Option<f64>,
    }
}

optional_keys! {
    /// `[sensors]`: what the law sees. Every field defaults on its own (perfect sensing, no
    /// latency: the plain loop); the keys of the typical suite are refused with the perfect one.
    ///
    /// # Example
    /// ```
    /// use ttas::spec::{SensorsSpec, SuiteKind};
    /// let s: SensorsSpec = toml::from_str("suite = \"typical\"\nlatency_s = 0.06")?;
    /// assert_eq!((s.suite, s.seed), (Some(SuiteKind::Typical), None)); // seed: DEFAULT_SEED
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct SensorsSpec {
        /// `perfect` (default: the law sees the true state) or `typical`
        /// ([`SensorSuite::typical`](crate::sensors::SensorSuite::typical) through the estimator).
        pub suite: Option<SuiteKind>,
        /// Noise seed of the typical suite (default [`SensorsSpec::DEFAULT_SEED`]).
        pub seed: Option<u64>,
        /// Loop latency \[s\]: any duration up to
        /// [`MAX_LOOP_LATENCY_SAMPLES`](crate::simulation::MAX_LOOP_LATENCY_SAMPLES) controller
        /// periods (default 0).
        pub latency_s: Option<f64>,
        /// Loop jitter \[s\]: each command's latency is `latency_s + U[0, jitter_s)` (default 0;
        /// [`BusTiming::with_loop_jitter`](crate::simulation::BusTiming::with_loop_jitter)).
        pub jitter_s: Option<f64>,
        /// Probability that a command slot is missed (default 0).
        pub missed_commands: Option<f64>,
        /// Probability that a whole measurement frame is dropped (typical suite; default 0).
        pub dropped_frames: Option<f64>,
        /// Probability that one sensor's output is dropped (typical suite; default 0).
        pub dropped_readings: Option<f64>,
        /// Seed of the bus faults' streams (default 0).
        pub bus_seed: Option<u64>,
        /// Whether the forecast knows each command's actual latency and missed slot (typical
        /// suite; default true; false: it assumes the expected latency).
        pub known_latency: Option<bool>,
        /// Fit the rope-angle sensor (typical suite; default true).
        pub rope_angle: Option<bool>,
        /// The estimator's initial payload mass off by this percentage (default 0).
        pub mass_prior_error_pct: Option<f64>,
        /// Process-noise density of the swing filter \[rad²/s³\] (default:
        /// [`EstimatorSettings::paper`](crate::estimation::EstimatorSettings::paper)'s).
        pub process_noise: Option<f64>,
        /// Factor `c` ≥ 0 of the sensed inputs' noise in the swing filter's process noise
        /// (default: [`DEFAULT_INPUT_NOISE`](crate::estimation::DEFAULT_INPUT_NOISE); 0: the
        /// process noise alone,
        /// [`EstimatorSettings::with_input_noise`](crate::estimation::EstimatorSettings::with_input_noise)).
        pub input_noise: Option<f64>,
        /// Hand the estimated mass to the law (default true).
        pub mass_feedback: Option<bool>,
        /// Estimate the fix's constant rope-angle offset online (typical suite; default false:
        /// [`EstimatorSettings::with_bias_estimation`](crate::estimation::EstimatorSettings::with_bias_estimation)
        /// with [`BiasSettings::typical`](crate::estimation::BiasSettings::typical)).
        pub bias_estimation: Option<bool>,
        /// `per_sensor` (default: one noise stream per sensor, the typical suite's sequences) or
        /// `per_channel` (one stream per channel, [`SensorSuite::with_channel_streams`](crate::sensors::SensorSuite::with_channel_streams)).
        pub streams: Option<StreamsKind>,
        /// Every channel's noise standard deviation times this factor ≥ 0 (default 1).
        pub noise_factor: Option<f64>,
        /// `[sensors.mru]`: per-axis MRU errors on top of the typical suite's.
        pub mru: Option<MruErrorsSpec>,
        /// `[sensors.encoders]`: per-line encoder errors on top of the typical suite's.
        pub encoders: Option<EncoderErrorsSpec>,
        /// `[sensors.load_cells]`: per-cell load-cell errors on top of the typical suite's.
        pub load_cells: Option<LoadCellErrorsSpec>,
        /// `[sensors.load_imu]`: a load-mounted IMU (typical suite, rigid payload): its load
        /// attitude filter gives the law the load's pose.
        pub load_imu: Option<LoadImuKeys>,
    }
}

optional_keys! {
    /// `[sensors.load_imu]`: the load-mounted IMU ([`LoadImu::typical`](crate::sensors::LoadImu::typical)'s
    /// figures and clocks, each key overriding them; every key defaults on its own).
    ///
    /// # Example
    /// ```
    /// let s: ttas::spec::LoadImuKeys = toml::from_str("point = [0.5, 0.0, 0.1]\nheading_outage_s = [20.0, 40.0]")?;
    /// assert_eq!(s.heading_outage_s, Some([20.0, 40.0]));
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct LoadImuKeys {
        /// Mounting point of the accelerometer, body coordinates from the centre of mass \[m\]
        /// (default the centre of mass).
        pub point: Option<[f64; 3]>,
        /// Noise seed (default the suite's seed).
        pub seed: Option<u64>,
        /// Gyro noise σ per axis \[°/s\].
        pub gyro_sigma_deg_s: Option<[f64; 3]>,
        /// Gyro bias per axis \[°/s\].
        pub gyro_bias_deg_s: Option<[f64; 3]>,
        /// Accelerometer noise σ per axis \[m/s²\].
        pub accel_sigma: Option<[f64; 3]>,
        /// Accelerometer bias per axis \[m/s²\].
        pub accel_bias: Option<[f64; 3]>,
        /// Heading reference noise σ \[°\].
        pub heading_sigma_deg: Option<f64>,
        /// Heading reference bias \[°\].
        pub heading_bias_deg: Option<f64>,
        /// Random heading outages: mean time up \[s\] (with `heading_mean_down_s`;
        /// [`HeadingOutages`](crate::sensors::HeadingOutages)).
        pub heading_mean_up_s: Option<f64>,
        /// Random heading outages: mean time down \[s\] (with `heading_mean_up_s`).
        pub heading_mean_down_s: Option<f64>,
        /// The heading reference out over `[from, to)` \[s\] of the run
        /// ([`Sensing::with_heading_outage`](crate::simulation::Sensing::with_heading_outage)).
        pub heading_outage_s: Option<[f64; 2]>,
    }
}

/// `sensors.streams`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum StreamsKind {
    /// One noise stream per sensor, drawn channel by channel (the typical suite's).
    #[default]
    PerSensor,
    /// One noise stream per channel.
    PerChannel,
}

optional_keys! {
    /// `[sensors.mru]`: per-axis errors of the MRU (each key defaults to none).
    ///
    /// # Example
    /// ```
    /// let s: ttas::spec::MruErrorsSpec = toml::from_str("angle_bias_deg = [0.5, 0.5]")?;
    /// assert_eq!(s.angle_bias_deg, Some([0.5, 0.5]));
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct MruErrorsSpec {
        /// Bias of `[θ1x, θ1y]` \[°\].
        pub angle_bias_deg: Option<[f64; 2]>,
        /// Scale-factor error of `[θ1x, θ1y]` (fraction).
        pub angle_scale: Option<[f64; 2]>,
        /// Bias of `[θ̇1x, θ̇1y]` \[°/s\].
        pub rate_bias_deg_s: Option<[f64; 2]>,
        /// Scale-factor error of `[θ̇1x, θ̇1y]` (fraction).
        pub rate_scale: Option<[f64; 2]>,
        /// Bias of the acceleration `[x, y, z]` \[m/s²\].
        pub acceleration_bias: Option<[f64; 3]>,
        /// Scale-factor error of the acceleration `[x, y, z]` (fraction).
        pub acceleration_scale: Option<[f64; 3]>,
        /// Mounting rotation `[δx, δy, δz]` of the MRU against the ship \[°\] (each ≤ 5.7°).
        pub misalignment_deg: Option<[f64; 3]>,
        /// Noise-equivalent bandwidth of every MRU channel's noise \[Hz\] (σ kept; default white).
        pub bandwidth_hz: Option<f64>,
        /// The sensor's own latency as a duration \[s\], replacing the typical suite's whole
        /// samples ([`Timing::with_latency_s`](crate::sensors::Timing::with_latency_s)).
        pub latency_s: Option<f64>,
        /// The sensor's own jitter \[s\]: each output's latency lengthened by `U[0, jitter_s)`
        /// ([`Timing::with_jitter_s`](crate::sensors::Timing::with_jitter_s)).
        pub jitter_s: Option<f64>,
    }
}

optional_keys! {
    /// `[sensors.encoders]`: per-line errors of the winch encoders `[l, L1, L2, L3]`.
    ///
    /// # Example
    /// ```
    /// let s: ttas::spec::EncoderErrorsSpec = toml::from_str("offset_m = [-0.005, 0, 0, 0]")?;
    /// assert_eq!(s.offset_m, Some([-0.005, 0.0, 0.0, 0.0]));
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct EncoderErrorsSpec {
        /// Zero offset of each length \[m\].
        pub offset_m: Option<[f64; 4]>,
        /// Scale error of each length (fraction: a drum diameter off by this).
        pub scale: Option<[f64; 4]>,
        /// Noise-equivalent bandwidth of the length noise \[Hz\] (σ kept; default white).
        pub bandwidth_hz: Option<f64>,
        /// The sensor's own latency as a duration \[s\], replacing the typical suite's whole
        /// samples ([`Timing::with_latency_s`](crate::sensors::Timing::with_latency_s)).
        pub latency_s: Option<f64>,
        /// The sensor's own jitter \[s\]: each output's latency lengthened by `U[0, jitter_s)`
        /// ([`Timing::with_jitter_s`](crate::sensors::Timing::with_jitter_s)).
        pub jitter_s: Option<f64>,
    }
}

optional_keys! {
    /// `[sensors.load_cells]`: per-cell errors of the load cells `[F_R, T1, T2, T3]`.
    ///
    /// # Example
    /// ```
    /// let s: ttas::spec::LoadCellErrorsSpec = toml::from_str("gain_error = [0.05, 0.05, 0.05, 0.05]")?;
    /// assert_eq!(s.gain_error, Some([0.05; 4]));
    /// # Ok::<(), toml::de::Error>(())
    /// ```
    pub struct LoadCellErrorsSpec {
        /// Zero offset of each cell \[N\].
        pub offset_n: Option<[f64; 4]>,
        /// Gain error of each cell (fraction: 0.05 reads 5 % high).
        pub gain_error: Option<[f64; 4]>,
        /// Noise-equivalent bandwidth of every cell's noise \[Hz\] (σ kept; default white).
        pub bandwidth_hz: Option<f64>,
        /// The sensor's own latency as a duration \[s\], replacing the typical suite's whole
        /// samples ([`Timing::with_latency_s`](crate::sensors::Timing::with_latency_s)).
        pub latency_s: Option<f64>,
        /// The sensor's own jitter \[s\]: each output's latency lengthened by `U[0, jitter_s)`
        /// ([`Timing::with_jitter_s`](crate::sensors::Timing::with_jitter_s)).
        pub jitter_s: Option<f64>,
    }
}

impl SensorsSpec {
    /// The noise seed of the typical suite when `seed` is left out.
    pub const DEFAULT_SEED: u64 = 1;
}

/// `sensors.suite`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum SuiteKind {
    /// The law sees the true state.
    #[default]
    Perfect,
    /// `SensorSuite::typical` through the estimator.
    Typical,
}
