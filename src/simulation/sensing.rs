//! What the law sees in a closed-loop run, and how late its command acts: the sensing pipeline
//! between the plant and the [`TensionLaw`].
//!
//! ```text
//! every controller sample t_k  (d = n·T_s the loop latency, c_j the commands in flight):
//!   truth     = Truth(t_k, ship, q, lengths, rates, [F_R, T1, T2, T3])    (the plant)
//!   readings  = suite.sample(t_k, truth)                 crate::sensors (noise, rates, latency)
//!   estimate  = estimator.update(readings)               crate::estimation: fix, swing EKF, mass
//!   x̂(t_k+d)  = the filter's state carried over [t_k, t_k + d] by the swing model with
//!               A = f/m̂ − g z0 − D̈,  f = Σ T̄_i e_i,  T̄_i the mean over each sample of the
//!               winch lag  T_i → c_j,i  (T_i(t_k) from the load cells, brought forward from
//!               their time stamp through the commands that acted since)
//!   m         = estimator.measurement(estimate, readings) with x̂(t_k+d), the MRU's attitude
//!               carried to t_k + d and its D̈
//!   command_k = law.command(m)                           (law.set_mass_estimate(m̂) first)
//!   applied on [t_k+n, t_k+n+1):  command_k         (the loop latency; timed path: below)
//! ```
//!
//! This is a Smith-predictor-like forecast: the law acts on the state its command will meet.
//! The winch rate limit and the tagline directions' change over the horizon are not modelled.
//!
//! [`Sensing::perfect`] (the default of [`super::SimConfig`]) is the plant's own state: the law
//! gets [`Measurement::from_output`] of the true state (rates included), no filter runs, and
//! with zero loop latency the run is bit for bit the plain loop. [`Sensing::with_suite`] puts a
//! [`SensorSuite`] and an [`Estimator`] between the plant and the law. The loop latency `d`
//! (computation, bus and winch-drive dead time, on top of each sensor's own latency) delays
//! every command; a whole number of controller samples goes through a fixed ring of
//! [`MAX_LOOP_LATENCY_SAMPLES`] entries (every earlier run, bit for bit).
//!
//! **Timing on a real bus** ([`BusTiming`], the timed path; taken for a latency between
//! samples or any bus fault):
//!
//! ```text
//! command c_k (computed at t_k) acts from  t_k + d_k,   d_k = d + u_k,  u_k ~ U[0, j)
//!   (missed slot, probability p_c: never; a stale one, arriving after a newer one: ignored)
//! engine: integrates [t_k, t_{k+1}] piecewise, the held command switching at each arrival
//! frame at t_k dropped (probability p_f), or one sensor's output (p_r): it never arrives;
//!   the estimator runs on the outputs that arrived last, each at its own time stamp
//!   (the filter predicted to the encoders' stamp, then over the gap to t_k)
//! forecast: x̂ carried over [t_k, t_k + h] through the commands acting on each piece,
//!   h = d_k and the actual arrivals (known latency, the default), or
//!   h = d̄ = d + j/2 and every command acting from t_j + d̄ (a controller told nothing)
//! ```
//!
//! Readings are used at their own time stamps by propagating the filter to them (no fixed-lag
//! reprocessing); the newest output of each sensor is the one used, so an output older than
//! one already used is superseded. All buffers are fixed-size: the commands of the last
//! `2·MAX_LOOP_LATENCY_SAMPLES + 4` samples and the last output of each sensor.
//!
//! **The configuration is `Copy` and holds specifications and seeds only**: [`Sensing`] lives
//! in [`super::SimConfig`]; every run builds its own stateful sensors (reset to their seeds),
//! estimator and ring, so that two runs of the same configuration are identical and a
//! configuration can be shared between threads.
//!
//! Sensors are sampled at the controller's instants only (the truth is not evaluated between
//! them): a sensor faster than the controller gives one output per controller sample, and a
//! latency of `N` of its samples delays its output by `N` controller samples (20 ms each at
//! 50 Hz, twice the 10 ms the [`SensorSuite::typical`] MRU and load cells state: conservative).
//! Until the estimator has its first estimate (the sensors' latency rings filling) the winches
//! hold the lower tension bound of the run ([`super::SimConfig::with_bounds`]), taut and slack
//! of nothing. The suite's MRU is placed at the jib head of the model's crane (the estimator
//! needs `D̈`); an estimation error at a sample (a degenerate fix, a reading flagged invalid)
//! holds the last measurement. The estimated payload mass is handed to the law
//! ([`TensionLaw::set_mass_estimate`]) unless [`Sensing::with_mass_feedback`] turns it off.
//!
//! Nothing here allocates: the ring and every estimator state are fixed-size.

use crate::control::Measurement;
use crate::crane::{Crane, MountedCrane};
use crate::estimation::{
    Estimator, EstimatorSettings, LoadAttitudeEstimate, LoadAttitudeFilter, LoadAttitudeInput,
    LoadAttitudeSettings, SwingInput, TensionObserver,
};
use crate::frames::PointMotion;
use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::{
    EncoderReading, LoadCellReading, LoadTruth, MruReading, NoiseSource, Readings, SensorSuite,
    Truth,
};
use crate::ship::ShipMotion;
use crate::swing::{payload_motion, Pose, RigidLoad, SwingOutput, SwingState};
use crate::validate::{check, ParamError};

/// Largest loop latency, in controller samples (0.32 s at the crate's 50 Hz).
///
/// # Example
/// ```
/// use ttas::simulation::{SimConfig, MAX_LOOP_LATENCY_SAMPLES};
/// let c = SimConfig::<f64>::paper(10.0).unwrap();
/// let too_late = 0.02 * (MAX_LOOP_LATENCY_SAMPLES + 1) as f64;
/// assert!(c.with_loop_latency(too_late).is_err());
/// ```
pub const MAX_LOOP_LATENCY_SAMPLES: usize = 16;

/// Ring length: the commands of the last `MAX_LOOP_LATENCY_SAMPLES` samples and the new one.
const RING: usize = MAX_LOOP_LATENCY_SAMPLES + 1;

/// What the law sees: the plant's true state, or a sensor suite through the estimator.
///
/// # Example
/// ```
/// use ttas::estimation::EstimatorSettings;
/// use ttas::sensors::SensorSuite;
/// use ttas::simulation::Sensing;
/// assert!(Sensing::<f64>::perfect().suite().is_none());
/// let s = Sensing::<f64>::perfect()
///     .with_suite(SensorSuite::typical(7), EstimatorSettings::paper());
/// assert!(s.suite().is_some() && s.mass_feedback());
/// ```
#[derive(Clone, Copy, PartialEq)]
pub struct Sensing<T: Scalar> {
    suite: Option<(SensorSuite<T>, EstimatorSettings<T>)>,
    mass_feedback: bool,
    bus: BusTiming<T>,
    heading_outage: Option<(T, T)>,
    forecast: bool,
}

impl<T: Scalar> Sensing<T> {
    /// Perfect sensing: the law gets the plant's true state (today's loop, no filter).
    ///
    /// # Example
    /// See [`Sensing`].
    #[must_use]
    pub fn perfect() -> Self {
        Self {
            suite: None,
            mass_feedback: true,
            bus: BusTiming::ideal(),
            heading_outage: None,
            forecast: true,
        }
    }

    /// The law sees `suite` through an [`Estimator`] tuned by `settings` (its MRU is moved to
    /// the jib head of the run's crane).
    ///
    /// # Example
    /// See [`Sensing`].
    #[must_use]
    pub fn with_suite(mut self, suite: SensorSuite<T>, settings: EstimatorSettings<T>) -> Self {
        self.suite = Some((suite, settings));
        self
    }

    /// Whether the estimator's payload mass is handed to the law at every estimate (default
    /// `true`; no effect with perfect sensing).
    ///
    /// # Example
    /// ```
    /// let s = ttas::simulation::Sensing::<f64>::perfect().with_mass_feedback(false);
    /// assert!(!s.mass_feedback());
    /// ```
    #[must_use]
    pub fn with_mass_feedback(mut self, on: bool) -> Self {
        self.mass_feedback = on;
        self
    }

    /// Whether the measurement is forecast across the loop latency before the law sees it
    /// (default `true`: the `simulation::sensing` module docs' `x̂(t_k+d)`, the swing model's forecast). With
    /// `false` the law gets the estimate at the sample's instant (`m.t = t_k`, the rope angles
    /// and rates as filtered, the ship as the MRU last saw it, the load's pose at `t_k`), for a
    /// law that carries its own state across the latency through its own model (a rigid
    /// load's [`HeadingLqr::with_latency`](crate::control::HeadingLqr::with_latency): the
    /// point-mass forecast is not a rigid load's motion). No effect with perfect sensing.
    ///
    /// # Example
    /// ```
    /// let s = ttas::simulation::Sensing::<f64>::perfect();
    /// assert!(s.forecast() && !s.with_forecast(false).forecast());
    /// ```
    #[must_use]
    pub fn with_forecast(mut self, on: bool) -> Self {
        self.forecast = on;
        self
    }

    /// Whether the measurement is forecast across the loop latency (example:
    /// [`Sensing::with_forecast`]).
    #[must_use]
    pub fn forecast(&self) -> bool {
        self.forecast
    }

    /// The suite and estimator settings, `None` for perfect sensing (example: [`Sensing`]).
    #[must_use]
    pub fn suite(&self) -> Option<&(SensorSuite<T>, EstimatorSettings<T>)> {
        self.suite.as_ref()
    }

    /// Whether the mass estimate is fed to the law (example: [`Sensing::with_mass_feedback`]).
    #[must_use]
    pub fn mass_feedback(&self) -> bool {
        self.mass_feedback
    }

    /// With the bus's timing faults ([`BusTiming`]; with perfect sensing too: the jitter and
    /// missed slots act on the commands, the drops on nothing).
    ///
    /// # Example
    /// ```
    /// use ttas::simulation::{BusTiming, Sensing};
    /// let bus = BusTiming::<f64>::ideal().with_missed_commands(0.1).unwrap();
    /// assert_eq!(Sensing::perfect().with_bus_timing(bus).bus_timing(), bus);
    /// ```
    #[must_use]
    pub fn with_bus_timing(mut self, bus: BusTiming<T>) -> Self {
        self.bus = bus;
        self
    }

    /// The bus's timing faults (example: [`Sensing::with_bus_timing`]).
    #[must_use]
    pub fn bus_timing(&self) -> BusTiming<T> {
        self.bus
    }

    /// With the load IMU's heading reference out over `[from_s, to_s)` \[s\] of the run (a
    /// GNSS shadow: [`crate::sensors::LoadImu::set_heading_available`] at every sample; no
    /// effect without a load IMU).
    ///
    /// # Errors
    /// [`ParamError`] naming `heading_outage` unless `0 ≤ from_s < to_s`, both finite.
    ///
    /// # Example
    /// ```
    /// let s = ttas::simulation::Sensing::<f64>::perfect().with_heading_outage(20.0, 40.0)?;
    /// assert_eq!(s.heading_outage(), Some((20.0, 40.0)));
    /// assert!(s.with_heading_outage(5.0, 5.0).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_heading_outage(mut self, from_s: T, to_s: T) -> Result<Self, ParamError> {
        let from = check::non_negative("heading_outage", from_s)?;
        let to = check::finite("heading_outage", to_s)?;
        if to <= from {
            return Err(ParamError::Inconsistent {
                field: "heading_outage",
                value: to_f64(to),
                other: "its start",
                other_value: to_f64(from),
            });
        }
        self.heading_outage = Some((from, to));
        Ok(self)
    }

    /// The heading reference's outage window \[s\] (example: [`Sensing::with_heading_outage`]).
    #[must_use]
    pub fn heading_outage(&self) -> Option<(T, T)> {
        self.heading_outage
    }
}

/// Timing faults of the bus between the sensors, the controller and the winch drives: the
/// loop's jitter, missed command slots, dropped measurement frames and dropped sensor
/// messages, each drawn from its own seeded stream (the draws of sample `k` are a function of
/// the seed and `k` only, so turning one fault on does not move the others).
///
/// * Loop jitter `j` \[s\]: command `c_k`, computed at `t_k`, acts from `t_k + d + u_k`,
///   `u_k ~ U[0, j)`, `d` the loop latency ([`super::SimConfig::with_loop_latency`], any
///   duration). `d + j` is at most [`MAX_LOOP_LATENCY_SAMPLES`] samples. A command that
///   arrives after a newer one is stale and ignored (the drive takes the newest).
/// * Missed command slots, probability `p_c`: command `c_k` never reaches the winches, which
///   keep the command they act on (the first command always arrives: it sets the winches).
/// * Dropped frames, probability `p_f`: nothing the sensors output at `t_k` arrives; the
///   estimator predicts over the gap.
/// * Dropped readings, probability `p_r`: each sensor's output at `t_k` is lost on its own.
///
/// [`BusTiming::ideal`] (the default) has none of them.
///
/// # Example
/// ```
/// use ttas::simulation::BusTiming;
/// let bus = BusTiming::<f64>::ideal()
///     .with_loop_jitter(0.02)?
///     .with_missed_commands(0.1)?
///     .with_seed(7);
/// assert_eq!((bus.loop_jitter(), bus.missed_commands(), bus.seed()), (0.02, 0.1, 7));
/// assert!(!bus.is_ideal());
/// assert!(BusTiming::<f64>::ideal().with_dropped_frames(1.5).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BusTiming<T: Scalar> {
    jitter: T,
    missed: T,
    frames: T,
    readings: T,
    seed: u64,
    known: bool,
}

impl<T: Scalar> BusTiming<T> {
    /// No jitter, no missed slot, no drop (seed 0).
    ///
    /// # Example
    /// See [`BusTiming`].
    #[must_use]
    pub fn ideal() -> Self {
        Self {
            jitter: T::zero(),
            missed: T::zero(),
            frames: T::zero(),
            readings: T::zero(),
            seed: 0,
            known: true,
        }
    }

    /// With loop jitter `jitter` \[s\] ≥ 0: each command's latency is `d + U[0, jitter)`.
    ///
    /// # Errors
    /// [`ParamError`] naming `loop_jitter` (negative or not finite; its sum with the latency
    /// is checked when a run starts).
    ///
    /// # Example
    /// See [`BusTiming`].
    pub fn with_loop_jitter(mut self, jitter: T) -> Result<Self, ParamError> {
        self.jitter = check::non_negative("loop_jitter", jitter)?;
        Ok(self)
    }

    /// With a probability `p` ∈ \[0, 1\] that a command slot is missed.
    ///
    /// # Errors
    /// [`ParamError`] naming `missed_commands`.
    ///
    /// # Example
    /// See [`BusTiming`].
    pub fn with_missed_commands(mut self, p: T) -> Result<Self, ParamError> {
        self.missed = check::in_range("missed_commands", p, 0.0, 1.0)?;
        Ok(self)
    }

    /// With a probability `p` ∈ \[0, 1\] that a whole measurement frame is dropped.
    ///
    /// # Errors
    /// [`ParamError`] naming `dropped_frames`.
    ///
    /// # Example
    /// See [`BusTiming`].
    pub fn with_dropped_frames(mut self, p: T) -> Result<Self, ParamError> {
        self.frames = check::in_range("dropped_frames", p, 0.0, 1.0)?;
        Ok(self)
    }

    /// With a probability `p` ∈ \[0, 1\] that one sensor's output is dropped (each sensor on
    /// its own).
    ///
    /// # Errors
    /// [`ParamError`] naming `dropped_readings`.
    ///
    /// # Example
    /// ```
    /// let b = ttas::simulation::BusTiming::<f64>::ideal().with_dropped_readings(0.05).unwrap();
    /// assert_eq!(b.dropped_readings(), 0.05);
    /// ```
    pub fn with_dropped_readings(mut self, p: T) -> Result<Self, ParamError> {
        self.readings = check::in_range("dropped_readings", p, 0.0, 1.0)?;
        Ok(self)
    }

    /// With the seed of the fault streams.
    ///
    /// # Example
    /// See [`BusTiming`].
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Whether the forecast knows each command's actual latency and the missed slots (`true`,
    /// the default: a time-triggered bus schedules, and time-stamps, when each setpoint takes
    /// effect, and a missed slot is the controller's own overrun, so the loop knows both when
    /// it sends the command); `false`: it assumes the expected latency `d + j/2` for every
    /// command and every slot delivered (a controller told nothing by the bus).
    ///
    /// # Example
    /// ```
    /// let b = ttas::simulation::BusTiming::<f64>::ideal().with_known_latency(false);
    /// assert!(!b.known_latency() && b.is_ideal());
    /// ```
    #[must_use]
    pub fn with_known_latency(mut self, known: bool) -> Self {
        self.known = known;
        self
    }

    /// Whether the forecast knows the actual latencies (example:
    /// [`BusTiming::with_known_latency`]).
    #[must_use]
    pub fn known_latency(&self) -> bool {
        self.known
    }

    /// Loop jitter \[s\] (example: [`BusTiming`]).
    #[must_use]
    pub fn loop_jitter(&self) -> T {
        self.jitter
    }
    /// Probability of a missed command slot (example: [`BusTiming`]).
    #[must_use]
    pub fn missed_commands(&self) -> T {
        self.missed
    }
    /// Probability of a dropped frame (example: [`BusTiming`]).
    #[must_use]
    pub fn dropped_frames(&self) -> T {
        self.frames
    }
    /// Probability of a dropped sensor output (example: [`BusTiming::with_dropped_readings`]).
    #[must_use]
    pub fn dropped_readings(&self) -> T {
        self.readings
    }
    /// Seed of the fault streams (example: [`BusTiming`]).
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Whether there is no fault at all (example: [`BusTiming`]).
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        self.jitter.is_zero()
            && self.missed.is_zero()
            && self.frames.is_zero()
            && self.readings.is_zero()
    }

    /// Whether command `k` is missed, and the latency it meets beyond `d` (its jitter).
    pub(crate) fn command_draw(&self, k: u64) -> (bool, T) {
        let mut n = NoiseSource::new(self.seed).fork(k);
        let (u_miss, u_jit) = (n.uniform(), n.uniform());
        let missed = k > 0 && lit::<T>(u_miss) < self.missed;
        (missed, self.jitter * lit::<T>(u_jit))
    }

    /// Whether the frame of sample `k` is dropped, and which of the sensors' outputs
    /// (MRU, encoders, load cells, rope angle) are dropped on their own.
    pub(crate) fn frame_draw(&self, k: u64) -> (bool, [bool; 4]) {
        let mut n = NoiseSource::new(self.seed ^ FRAME_STREAM).fork(k);
        let frame = lit::<T>(n.uniform()) < self.frames;
        let each = core::array::from_fn(|_| lit::<T>(n.uniform()) < self.readings);
        (frame, each)
    }
}

/// Salt of the frame-drop stream (so that it differs from the command stream of one seed).
const FRAME_STREAM: u64 = 0x6a09_e667_f3bc_c908;

impl<T: Scalar> Default for BusTiming<T> {
    fn default() -> Self {
        Self::ideal()
    }
}

/// The bus's timing is shown only when it is not the default (a configuration's debug text,
/// and the snapshot fingerprint made from it, are those of earlier runs without it).
impl<T: Scalar> core::fmt::Debug for Sensing<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let mut d = f.debug_struct("Sensing");
        d.field("suite", &self.suite)
            .field("mass_feedback", &self.mass_feedback);
        if self.bus != BusTiming::ideal() {
            d.field("bus", &self.bus);
        }
        if let Some(w) = &self.heading_outage {
            d.field("heading_outage", w);
        }
        if !self.forecast {
            d.field("forecast", &self.forecast);
        }
        d.finish()
    }
}

impl<T: Scalar> Default for Sensing<T> {
    fn default() -> Self {
        Self::perfect()
    }
}

/// The loop latency \[s\] in samples of period `ts`: `Some(n)` when it lies within 1e-4 sample
/// of a whole number `n` (the whole-sample ring of every earlier run), `None` for a latency
/// between samples (the timed path, [`BusTiming`]).
///
/// # Errors
/// [`ParamError`] naming `loop_latency` unless it is finite, ≥ 0 and at most
/// [`MAX_LOOP_LATENCY_SAMPLES`] samples.
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x <= max)` is also true for NaN
pub(crate) fn latency_samples<T: Scalar>(latency: T, ts: T) -> Result<Option<usize>, ParamError> {
    let l = check::non_negative("loop_latency", latency)?;
    // In `T` (its `round`/`abs` work without `std`); the ratio's float type is the run's.
    let n = l / ts;
    let whole = n.round();
    let max = MAX_LOOP_LATENCY_SAMPLES as f64;
    if !(to_f64(n) <= max + 1e-4) {
        return Err(ParamError::OutOfRange {
            field: "loop_latency",
            value: to_f64(l),
            min: 0.0,
            max: max * to_f64(ts),
        });
    }
    if !(to_f64((n - whole).abs()) <= 1e-4) {
        return Ok(None);
    }
    Ok(Some(to_f64(whole) as usize))
}

/// The yaw standard deviation \[rad\] (3°) below which the load attitude filter's pose is
/// first handed to the law; from then on it is handed at every sample (coasting or not).
const POSE_YAW_SIGMA: f64 = 0.052;

/// Hook position standard deviation \[m\] the load attitude filter is told (the swing
/// estimate's hook, from the hoist encoder and the estimated rope angles).
const HOOK_SIGMA: f64 = 0.02;

/// The unmodelled acceleration the load attitude filter's accelerometer update is told
/// \[m/s²\] (a load swinging under the taglines' pull).
const DYNAMIC_SIGMA: f64 = 1.0;

/// Smallest tagline-length standard deviation \[m\] the load attitude filter is told (perfect
/// encoders read exactly; the filter needs a positive one).
const MIN_LENGTH_SIGMA: f64 = 1e-4;

/// What the loop's load attitude filter has done in a run (a rigid load with a
/// [`crate::sensors::LoadImu`] in the suite; [`super::Plant::load_attitude`]).
///
/// # Example
/// See [`super::Plant::load_attitude`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadAttitudeStatus<T: Scalar> {
    /// The filter's last estimate (its flags those of the last sample).
    pub estimate: LoadAttitudeEstimate<T>,
    /// Controller samples the filter has run at.
    pub samples: u64,
    /// Of those, the samples that ended coasting (no heading fused within the filter's
    /// heading timeout: the yaw held by the gyro and the tagline lengths alone).
    pub coasting_samples: u64,
    /// Whether the pose is handed to the law (from the first sample whose yaw σ was within
    /// 3° on).
    pub pose_given: bool,
}

/// The load attitude filter beside the swing estimator, and the load's hook in body axes. The
/// plant holds it beside its run state (not in a snapshot: a plant with one refuses to
/// restore a saved state).
#[derive(Debug, Clone, Copy)]
pub(super) struct LoadLoop<T: Scalar> {
    filter: LoadAttitudeFilter<T>,
    hook: nalgebra::Vector3<T>,
    /// The tagline attachments from the hook, `a_i − h` (body axes).
    arms: [nalgebra::Vector3<T>; 3],
    /// Whether the filter has started (at the first heading reading, level at its yaw).
    started: bool,
    status: LoadAttitudeStatus<T>,
    /// The heading reference's outage window \[s\] ([`Sensing::with_heading_outage`]).
    outage: Option<(T, T)>,
}

impl<T: Scalar> LoadLoop<T> {
    /// What the filter has done so far.
    pub(super) fn status(&self) -> LoadAttitudeStatus<T> {
        self.status
    }

    /// The filter of a run with `sensing` on a payload whose rigid load is `load` (controller
    /// period `ts`), seen by the suite's load IMU and tagline encoders: `None` without a rigid
    /// load, a suite, or a load IMU in it.
    ///
    /// # Errors
    /// [`ParamError`] from the filter's settings.
    pub(super) fn for_run(
        sensing: &Sensing<T>,
        load: Option<&RigidLoad<T>>,
        ts: T,
    ) -> Result<Option<Self>, ParamError> {
        let (Some(load), Some((suite, _))) = (load, sensing.suite()) else {
            return Ok(None);
        };
        let outage = sensing.heading_outage;
        let Some(imu) = suite.load_imu() else {
            return Ok(None);
        };
        let rate = imu.imu_timing().rate_hz().unwrap_or_else(|| T::one() / ts);
        let specs = suite.encoders().line_specs();
        let sigma = [1, 2, 3].map(|i| specs[i].variance().sqrt().max(lit(MIN_LENGTH_SIGMA)));
        let settings = LoadAttitudeSettings::new(load, imu.spec(), rate, sigma)?
            .with_hook_sigma(lit(HOOK_SIGMA))?
            .with_dynamic_sigma(lit(DYNAMIC_SIGMA))?;
        let filter = LoadAttitudeFilter::new(settings, nalgebra::UnitQuaternion::identity());
        Ok(Some(Self {
            filter,
            outage,
            hook: load.hook(),
            arms: load.attachments().map(|a| a - load.hook()),
            started: false,
            status: LoadAttitudeStatus {
                estimate: filter.estimate(),
                samples: 0,
                coasting_samples: 0,
                pose_given: false,
            },
        }))
    }
}

/// The serde default of [`Estimating::forecast`] (a snapshot from before the setting).
#[cfg(feature = "serde")]
fn forecast_default() -> bool {
    true
}

/// The estimating part of a run's pipeline.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Estimating<T: Scalar> {
    suite: SensorSuite<T>,
    estimator: Estimator<T>,
    /// The crane (fixed in the ship) and its jib head in ship coordinates (where the MRU
    /// measures).
    crane: MountedCrane<T>,
    jib_head: nalgebra::Vector3<T>,
    last: Option<Measurement<T>>,
    mass_feedback: bool,
    /// Whether the measurement is forecast across the latency ([`Sensing::with_forecast`]).
    #[cfg_attr(feature = "serde", serde(default = "forecast_default"))]
    forecast: bool,
    /// Controller sample period and winch time constant \[s\] (the forecast's winch model).
    ts: T,
    tau: T,
    gravity: T,
    /// The tagline tensions from the commands and the load cells (`None`: the cells as read).
    #[cfg_attr(
        feature = "serde",
        serde(default = "Option::default", skip_serializing_if = "Option::is_none")
    )]
    tension: Option<TensionObserver<T>>,
}

/// One run's sensing pipeline (stateful; built by the run from the configuration; `Copy`, so a
/// plant's snapshot holds the sensors' noise generators, the estimator and the latency ring).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Pipeline<T: Scalar> {
    estimating: Option<Estimating<T>>,
    /// Loop latency in samples.
    delay: usize,
    /// The command held until the first estimate.
    hold: [T; 3],
    ring: [[T; 3]; RING],
    write: usize,
    primed: bool,
    /// The timed path (a latency between samples, or bus faults); `None`: the whole-sample
    /// ring above.
    #[cfg_attr(
        feature = "serde",
        serde(default = "no_timed", skip_serializing_if = "Option::is_none")
    )]
    timed: Option<Timed<T>>,
}

/// The loop latency and jitter together within [`MAX_LOOP_LATENCY_SAMPLES`] samples of `ts`.
///
/// # Errors
/// [`ParamError::OutOfRange`] naming `loop_jitter`.
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x <= max)` is also true for NaN
pub(crate) fn check_loop_jitter<T: Scalar>(latency: T, jitter: T, ts: T) -> Result<(), ParamError> {
    let max = lit::<T>(MAX_LOOP_LATENCY_SAMPLES as f64) * ts;
    if !(latency + jitter <= max * lit::<T>(1.0 + 1e-9)) {
        return Err(ParamError::OutOfRange {
            field: "loop_jitter",
            value: to_f64(jitter),
            min: 0.0,
            max: to_f64(max - latency).max(0.0),
        });
    }
    Ok(())
}

/// A saved pipeline of the whole-sample path has no timed state.
#[cfg(feature = "serde")]
fn no_timed<T: Scalar>() -> Option<Timed<T>> {
    None
}

/// Commands the timed path remembers: those in flight (up to `MAX_LOOP_LATENCY_SAMPLES + 1`
/// samples) and the history that late load-cell readings are brought forward through.
const SENT: usize = 2 * MAX_LOOP_LATENCY_SAMPLES + 4;

/// The held command's switches inside one controller interval: the offset from the interval's
/// start \[s\] and the command that acts from there (at most one per command in flight).
#[derive(Debug, Clone, Copy)]
pub(super) struct Switches<T: Scalar> {
    at: [(T, [T; 3]); SENT],
    n: usize,
}

impl<T: Scalar> Switches<T> {
    fn none() -> Self {
        Self {
            at: [(T::zero(), [T::zero(); 3]); SENT],
            n: 0,
        }
    }

    /// The switches in time order.
    pub(super) fn as_slice(&self) -> &[(T, [T; 3])] {
        &self.at[..self.n]
    }
}

/// The sensor outputs that arrived last (the estimator's input while nothing new arrives).
/// Not part of a snapshot: a restored run holds nothing until the next outputs arrive.
#[derive(Debug, Clone, Copy)]
struct Arrived<T: Scalar> {
    mru: Option<MruReading<T>>,
    encoders: Option<EncoderReading<T>>,
    load_cells: Option<LoadCellReading<T>>,
}

impl<T: Scalar> Default for Arrived<T> {
    fn default() -> Self {
        Self {
            mru: None,
            encoders: None,
            load_cells: None,
        }
    }
}

/// The timed path's state: the bus faults, the commands sent with the latency each meets
/// (negative: missed), and the command acting.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: Scalar + serde::Serialize",
        deserialize = "T: Scalar + serde::Deserialize<'de>"
    ))
)]
struct Timed<T: Scalar> {
    /// Loop latency `d` \[s\] and the bus faults ([`BusTiming`]'s figures).
    latency: T,
    jitter: T,
    missed: T,
    frames: T,
    readings: T,
    seed: u64,
    known: bool,
    ts: T,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    sent: [[T; 3]; SENT],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    delay: [T; SENT],
    /// Commands sent so far (the next one is command `count`, of sample `count`).
    count: u64,
    first: [T; 3],
    acting: [T; 3],
    acting_seq: u64,
    #[cfg_attr(feature = "serde", serde(skip))]
    arrived: Arrived<T>,
}

impl<T: Scalar> Timed<T> {
    fn bus(&self) -> BusTiming<T> {
        BusTiming {
            jitter: self.jitter,
            missed: self.missed,
            frames: self.frames,
            readings: self.readings,
            seed: self.seed,
            known: self.known,
        }
    }

    /// The latency command `k` meets (negative: missed).
    fn draw_delay(&self, k: u64) -> T {
        let (missed, jitter) = self.bus().command_draw(k);
        if missed {
            -T::one()
        } else {
            self.latency + jitter
        }
    }

    /// The sample `k + n` a command of sample `k` with latency `delay` arrives in, and the
    /// offset `δ ∈ [0, T_s)` from that sample's start (within 1e-9 sample of a sample instant:
    /// at that instant).
    fn arrival(&self, k: u64, delay: T) -> (u64, T) {
        let x = to_f64(delay / self.ts);
        // `floor` is exact in every implementation (std's or libm's): no_std gives the same bits.
        let mut n = libm::floor(x);
        let mut off = x - n;
        if off >= 1.0 - 1e-9 {
            n += 1.0;
            off = 0.0;
        } else if off <= 1e-9 {
            off = 0.0;
        }
        // `n` ≤ MAX_LOOP_LATENCY_SAMPLES (checked when the run starts).
        (k + n.max(0.0) as u64, lit::<T>(off) * self.ts)
    }

    /// The command at `j` (the new one, not yet stored, at `count`) with its latency.
    fn slot(&self, j: u64, new: [T; 3], new_delay: T) -> ([T; 3], T) {
        if j == self.count {
            (new, new_delay)
        } else {
            let i = (j % SENT as u64) as usize;
            (self.sent[i], self.delay[i])
        }
    }

    /// The command acting from the start of sample `count` if `new` is its command: the newest
    /// of the acting one and those arriving at that instant.
    fn at_start(&self, new: [T; 3], new_delay: T) -> ([T; 3], u64) {
        let k = self.count;
        let (mut c, mut seq) = (self.acting, self.acting_seq);
        for j in k.saturating_sub(SENT as u64 - 1)..=k {
            let (cmd, delay) = self.slot(j, new, new_delay);
            if delay < T::zero() || j <= seq {
                continue;
            }
            let (a, off) = self.arrival(j, delay);
            if a == k && off.is_zero() {
                (c, seq) = (cmd, j);
            }
        }
        (c, seq)
    }

    /// Enters command `new` of sample `count`: the command acting from the interval's start,
    /// and the switches inside it, stale arrivals (older than the acting command) skipped.
    fn commit(&mut self, new: [T; 3]) -> Switches<T> {
        let k = self.count;
        let delay = self.draw_delay(k);
        (self.acting, self.acting_seq) = self.at_start(new, delay);
        let i = (k % SENT as u64) as usize;
        self.sent[i] = new;
        self.delay[i] = delay;
        self.count += 1;
        // The arrivals inside (t_k, t_{k+1}), by time then by sequence.
        let mut sw = Switches::none();
        let mut cand = [(T::zero(), 0_u64); SENT];
        let mut n = 0;
        for j in k.saturating_sub(SENT as u64 - 1)..=k {
            let d = self.delay[(j % SENT as u64) as usize];
            if d < T::zero() || j <= self.acting_seq {
                continue;
            }
            let (a, off) = self.arrival(j, d);
            if a == k && off > T::zero() && n < SENT {
                cand[n] = (off, j);
                n += 1;
            }
        }
        // Insertion sort: at most a few entries.
        for a in 1..n {
            let mut b = a;
            while b > 0
                && (cand[b].0 < cand[b - 1].0
                    || cand[b].0 == cand[b - 1].0 && cand[b].1 < cand[b - 1].1)
            {
                cand.swap(b, b - 1);
                b -= 1;
            }
        }
        for &(off, j) in &cand[..n] {
            if j > self.acting_seq {
                self.acting_seq = j;
                self.acting = self.sent[(j % SENT as u64) as usize];
                sw.at[sw.n] = (off, self.acting);
                sw.n += 1;
            }
        }
        sw
    }

    /// The command believed to act on `[t_j + d̄, t_{j+1} + d̄)`: command `j` (the hold
    /// command before the first command, the first before the run's start).
    fn believed(&self, j: i64, primed: bool, hold: [T; 3]) -> [T; 3] {
        if !primed || self.count == 0 {
            return hold;
        }
        if j < 0 {
            return self.first;
        }
        let j = (j as u64).min(self.count - 1);
        let j = j.max(self.count.saturating_sub(SENT as u64));
        self.sent[(j % SENT as u64) as usize]
    }

    /// The expected latency `d̄ = d + j/2`.
    fn expected(&self) -> T {
        self.latency + self.jitter * lit::<T>(0.5)
    }

    /// The forecast's horizon for the command of sample `count`: its actual latency when
    /// known (the expected one for a missed slot), else the expected latency.
    fn horizon(&self) -> T {
        if self.known {
            let d = self.draw_delay(self.count);
            if d >= T::zero() {
                return d;
            }
        }
        self.expected()
    }

    /// The command acting at `s` by the actual arrivals (the newest arrived by `s`), and the
    /// next arrival after `s` (capped at `to`).
    fn actual_at(&self, s: T, to: T, primed: bool, hold: [T; 3]) -> ([T; 3], T) {
        if !primed || self.count == 0 {
            return (hold, to);
        }
        let tiny = self.ts * lit::<T>(1e-9);
        let lo = self.count.saturating_sub(SENT as u64);
        let (mut best, mut seq) = (None, 0);
        let mut next = to;
        for j in lo..self.count {
            let i = (j % SENT as u64) as usize;
            let d = self.delay[i];
            if d < T::zero() && j > 0 {
                continue;
            }
            let a = lit::<T>(j as f64) * self.ts + d.max(T::zero());
            if a <= s + tiny {
                if best.is_none() || j > seq {
                    (best, seq) = (Some(self.sent[i]), j);
                }
            } else if a < next {
                next = a;
            }
        }
        let c = best.unwrap_or(if lo == 0 {
            self.first
        } else {
            self.sent[(lo % SENT as u64) as usize]
        });
        (c, next)
    }
}

/// The commands a forecast believes in: every command sent acting from its expected arrival
/// `t_j + d̄` (a real controller knows neither a command's jitter nor whether its slot will be
/// missed when it sends it).
#[derive(Clone, Copy)]
struct Schedule<'a, T: Scalar> {
    timed: &'a Timed<T>,
    primed: bool,
    hold: [T; 3],
}

impl<T: Scalar> Schedule<'_, T> {
    /// Calls `f(h, c)` for each piece `[s, s + h)` of `[from, to)` on which one command `c` is
    /// believed to act, in order (at most `SENT` pieces; an earlier start is cut to them).
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x < y)` is also true for NaN
    fn walk(&self, from: T, to: T, mut f: impl FnMut(T, [T; 3]) -> Option<()>) -> Option<()> {
        let (ts, dbar) = (self.timed.ts, self.timed.expected());
        let span = ts * lit::<T>((SENT / 2) as f64);
        let mut s = from.max(to - span);
        if self.timed.known {
            let tiny = ts * lit::<T>(1e-9);
            for _ in 0..SENT + 2 {
                if !(s < to) {
                    break;
                }
                let (c, next) = self.timed.actual_at(s, to, self.primed, self.hold);
                if next - s > tiny {
                    f(next - s, c)?;
                }
                if !(next > s) {
                    break;
                }
                s = next;
            }
            return Some(());
        }
        let x = to_f64(((s - dbar) / ts).floor());
        if !x.is_finite() || !to_f64(to).is_finite() {
            return None;
        }
        let tiny = ts * lit::<T>(1e-9);
        for j in (x as i64..).take(SENT + 2) {
            if s >= to {
                break;
            }
            let b = (lit::<T>((j + 1) as f64) * ts + dbar).min(to);
            if b - s > tiny {
                f(b - s, self.timed.believed(j, self.primed, self.hold))?;
            }
            s = s.max(b);
        }
        Some(())
    }
}

impl<T: Scalar> Pipeline<T> {
    /// The pipeline of a run on `crane` with `sensing`, a loop latency of `latency` \[s\]
    /// (controller period `ts`), holding `hold` until the first estimate; `tau` is the winch
    /// time constant (zero: ideal actuators).
    ///
    /// # Errors
    /// [`ParamError`] naming `loop_latency` ([`latency_samples`]), `loop_jitter` (the latency
    /// and the jitter over [`MAX_LOOP_LATENCY_SAMPLES`] samples), or the suite's.
    pub(super) fn new(
        crane: &Crane<T>,
        sensing: &Sensing<T>,
        latency: T,
        ts: T,
        hold: [T; 3],
        tau: T,
    ) -> Result<Self, ParamError> {
        let estimating = match sensing.suite {
            None => None,
            Some((suite, settings)) => {
                let crane = MountedCrane::new(*crane).ok_or(ParamError::Inconsistent {
                    field: "sensing",
                    value: 1.0,
                    other: "crane slew (the estimator needs a crane fixed in the ship)",
                    other_value: to_f64(crane.config().slew()),
                })?;
                let jib_head = Estimator::jib_head_in_ship(&crane);
                let mut suite = suite.with_mru_point(jib_head)?;
                suite.reset();
                let estimator = Estimator::new(crane, &suite, settings)?;
                let tension = match settings.tension_noise() {
                    Some(q) if tau > T::zero() => {
                        let specs = suite.load_cells().cell_specs();
                        let r = [1, 2, 3].map(|i| specs[i].variance());
                        Some(TensionObserver::new(tau, q, r)?)
                    }
                    _ => None,
                };
                Some(Estimating {
                    tension,
                    crane,
                    suite,
                    estimator,
                    jib_head,
                    last: None,
                    mass_feedback: sensing.mass_feedback,
                    forecast: sensing.forecast,
                    ts,
                    tau,
                    gravity: settings.gravity(),
                })
            }
        };
        let whole = latency_samples(latency, ts)?;
        let bus = sensing.bus;
        let timed = match whole {
            Some(_) if bus.is_ideal() => None,
            _ => {
                check_loop_jitter(latency, bus.jitter, ts)?;
                Some(Timed {
                    latency,
                    jitter: bus.jitter,
                    missed: bus.missed,
                    frames: bus.frames,
                    readings: bus.readings,
                    seed: bus.seed,
                    known: bus.known,
                    ts,
                    sent: [hold; SENT],
                    delay: [T::zero(); SENT],
                    count: 0,
                    first: hold,
                    acting: hold,
                    acting_seq: 0,
                    arrived: Arrived::default(),
                })
            }
        };
        let delay = match (&timed, whole) {
            (None, Some(n)) => n.min(MAX_LOOP_LATENCY_SAMPLES),
            _ => 0,
        };
        Ok(Self {
            estimating,
            delay,
            hold,
            ring: [[T::zero(); 3]; RING],
            write: 0,
            primed: false,
            timed,
        })
    }

    /// Whether `saved`, the pipeline of a saved run state, has this pipeline's structure:
    /// the same loop latency, hold command and estimator presence, its ring index in range.
    pub(super) fn fits(&self, saved: &Self) -> bool {
        self.delay == saved.delay
            && saved.write < RING
            && self.hold == saved.hold
            && self.estimating.is_some() == saved.estimating.is_some()
            && match (&self.timed, &saved.timed) {
                (None, None) => true,
                (Some(a), Some(b)) => a.bus() == b.bus() && a.latency == b.latency && a.ts == b.ts,
                _ => false,
            }
    }

    /// Whether the law gets the plant's true state (perfect sensing: no estimator).
    pub(super) fn is_perfect(&self) -> bool {
        self.estimating.is_none()
    }

    /// What the law gets at sample `t` from the plant's true state (`rope`, `out`, the actual
    /// tensions `tensions`, the true ship motion `ship`): the perfect measurement, or the
    /// sensors through the estimator forecast across the loop latency, with the mass estimate
    /// to hand to the law; `None` until the estimator's first estimate (the caller then holds
    /// [`Pipeline::hold`]). `load` is the load's truth for a load IMU and `filter` the load
    /// attitude filter (`None` for a payload without an attitude, or no load IMU). Called once
    /// per sample, before [`Pipeline::commit`].
    #[allow(clippy::too_many_arguments)]
    pub(super) fn measure(
        &mut self,
        t: T,
        rope: &SwingState<T>,
        out: &SwingOutput<T>,
        tensions: [T; 3],
        ship: ShipMotion<T>,
        load: Option<&LoadTruth<T>>,
        filter: &mut Option<LoadLoop<T>>,
    ) -> Option<(Measurement<T>, Option<T>)> {
        let Some(est) = self.estimating.as_mut() else {
            return Some((Measurement::from_output(t, rope, ship, out, tensions), None));
        };
        if let Some(timed) = self.timed.as_mut() {
            let (primed, hold) = (self.primed, self.hold);
            return est.measure_timed(
                t,
                rope,
                out,
                tensions,
                ship,
                (load, filter),
                timed,
                primed,
                hold,
            );
        }
        // The commands already on their way: the one acting on [t + j T_s, t + (j+1) T_s) for
        // j < delay (computed `delay − j` samples ago); and the ones that acted on
        // [t − (j+1) T_s, t − j T_s) (history, for load-cell readings older than t). Before
        // the first command every entry is the hold command.
        let delay = self.delay;
        let mut in_flight = [self.hold; MAX_LOOP_LATENCY_SAMPLES];
        let mut applied = [self.hold; MAX_LOOP_LATENCY_SAMPLES];
        if self.primed {
            for (j, c) in in_flight.iter_mut().take(delay).enumerate() {
                *c = self.ring[(self.write + RING - delay + j) % RING];
            }
            for (j, c) in applied.iter_mut().take(RING - 1 - delay).enumerate() {
                *c = self.ring[(self.write + 2 * RING - 1 - j - delay) % RING];
            }
        }
        let history = (&in_flight[..delay], &applied[..RING - 1 - delay]);
        est.measure(t, rope, out, tensions, ship, (load, filter), history)
    }

    /// The command held until the estimator's first estimate \[N\].
    pub(super) fn hold(&self) -> [T; 3] {
        self.hold
    }

    /// Whether this sample's command will be lost on the bus, as the controller knows when it
    /// sends it: a missed slot on the timed path with the latency known
    /// ([`BusTiming::with_known_latency`]); `false` everywhere else.
    pub(super) fn misses_this_command(&self) -> bool {
        self.timed
            .as_ref()
            .is_some_and(|t| self.primed && t.known && t.draw_delay(t.count) < T::zero())
    }

    /// The command that acts from this sample on if `new` is this sample's command: `new`
    /// delayed by the loop latency (the first command acts until the delayed ones arrive).
    pub(super) fn peek(&self, new: [T; 3]) -> [T; 3] {
        if let Some(timed) = &self.timed {
            if !self.primed {
                return new;
            }
            return timed.at_start(new, timed.draw_delay(timed.count)).0;
        }
        if !self.primed || self.delay == 0 {
            return new;
        }
        self.ring[(self.write + RING - self.delay) % RING]
    }

    /// Enters `new` as this sample's command (once per sample, as the interval starts), and
    /// returns the switches of the held command inside the interval (none but on the timed
    /// path: a latency between samples, or jitter).
    pub(super) fn commit(&mut self, new: [T; 3]) -> Switches<T> {
        if let Some(timed) = self.timed.as_mut() {
            if !self.primed {
                self.primed = true;
                timed.first = new;
                timed.acting = new;
                timed.acting_seq = 0;
            }
            return timed.commit(new);
        }
        if !self.primed {
            // The winches start at the first command and hold it until the delayed ones arrive.
            self.ring = [new; RING];
            self.primed = true;
        }
        self.ring[self.write] = new;
        self.write = (self.write + 1) % RING;
        Switches::none()
    }
}

impl<T: Scalar> Estimating<T> {
    /// The measurement for the law at `t`, forecast to the instant its command will act
    /// (`t + d`, `d = in_flight.len()` samples), with the mass estimate to hand over; the last
    /// measurement (no mass) when nothing new could be estimated, `None` before the first
    /// estimate.
    #[allow(clippy::too_many_arguments)]
    fn measure(
        &mut self,
        t: T,
        rope: &SwingState<T>,
        out: &SwingOutput<T>,
        tensions: [T; 3],
        ship: ShipMotion<T>,
        (load, filter): (Option<&LoadTruth<T>>, &mut Option<LoadLoop<T>>),
        history: (&[[T; 3]], &[[T; 3]]),
    ) -> Option<(Measurement<T>, Option<T>)> {
        let in_flight = history.0;
        let [a, b, c] = out.lines;
        let truth = Truth {
            t,
            ship,
            swing: *rope,
            line_lengths: [out.hoist[0], a.length, b.length, c.length],
            line_rates: [out.hoist[1], a.rate, b.rate, c.rate],
            tensions: [out.hoist_tension, tensions[0], tensions[1], tensions[2]],
        };
        self.schedule_heading(filter.as_ref(), t);
        let fresh = self
            .suite
            .sample_with_load(t, &truth, load)
            .and_then(|mut r| {
                self.observe_tensions(&mut r, history.1);
                self.update_load(filter.as_mut(), &r);
                let estimate = self.estimator.update(&r).ok()?;
                let mut m = self.estimator.measurement(&estimate, &r)?;
                let mru = r.mru?;
                if self.forecast {
                    let horizon = self.ts * lit::<T>(in_flight.len() as f64);
                    m.t = t + horizon;
                    m.swing = self.forecast(&estimate, &r, history)?;
                } else {
                    m.t = t;
                }
                m.ship = self.ship_for_law(mru.ship_motion_at(m.t), self.jib_head_acc(&mru, m.t));
                m.pose = self.pose_for_law(filter.as_ref(), &m);
                let valid = m.swing.iter().all(|x| x.is_finite()) && estimate.mass.is_finite();
                valid.then_some((m, estimate.mass))
            });
        match fresh {
            Some((m, mass)) => {
                self.last = Some(m);
                Some((m, self.mass_feedback.then_some(mass)))
            }
            None => self.last.map(|m| (m, None)),
        }
    }

    /// [`Estimating::measure`] on the timed path: the sensors' outputs of this sample arrive
    /// unless the bus drops them (the frame, or one sensor's output); the estimator runs on the
    /// outputs that arrived last, each at its own time stamp (it predicts over a gap), and the
    /// forecast carries its state across the expected latency `d̄` through the commands
    /// believed to act ([`Schedule`]).
    #[allow(clippy::too_many_arguments)]
    fn measure_timed(
        &mut self,
        t: T,
        rope: &SwingState<T>,
        out: &SwingOutput<T>,
        tensions: [T; 3],
        ship: ShipMotion<T>,
        (load, filter): (Option<&LoadTruth<T>>, &mut Option<LoadLoop<T>>),
        timed: &mut Timed<T>,
        primed: bool,
        hold: [T; 3],
    ) -> Option<(Measurement<T>, Option<T>)> {
        let [a, b, c] = out.lines;
        let truth = Truth {
            t,
            ship,
            swing: *rope,
            line_lengths: [out.hoist[0], a.length, b.length, c.length],
            line_rates: [out.hoist[1], a.rate, b.rate, c.rate],
            tensions: [out.hoist_tension, tensions[0], tensions[1], tensions[2]],
        };
        let (frame, each) = timed.bus().frame_draw(timed.count);
        self.schedule_heading(filter.as_ref(), t);
        let sampled = self.suite.sample_with_load(t, &truth, load);
        let mut fresh = crate::sensors::Fresh::default();
        let mut rope_angle = None;
        // The load IMU's outputs arrive with their frame (its own drops are not drawn: the
        // four sensors' draws stay those of runs without it).
        let (mut load_imu, mut heading) = (None, None);
        if let Some(r) = sampled.filter(|_| !frame) {
            if r.fresh.load_imu {
                load_imu = r.load_imu;
                fresh.load_imu = true;
            }
            if r.fresh.heading {
                heading = r.heading;
                fresh.heading = true;
            }
            let got = &mut timed.arrived;
            if r.fresh.mru && !each[0] {
                got.mru = r.mru;
                fresh.mru = true;
            }
            if r.fresh.encoders && !each[1] {
                got.encoders = r.encoders;
                fresh.encoders = true;
            }
            if r.fresh.load_cells && !each[2] {
                got.load_cells = r.load_cells;
                fresh.load_cells = true;
            }
            if r.fresh.rope_angle && !each[3] {
                rope_angle = r.rope_angle;
                fresh.rope_angle = true;
            }
        }
        if fresh.load_cells {
            self.observe_tensions_timed(timed, primed, hold);
        }
        let r = Readings {
            t,
            mru: timed.arrived.mru,
            encoders: timed.arrived.encoders,
            load_cells: timed.arrived.load_cells,
            rope_angle,
            load_imu,
            heading,
            fresh,
        };
        let schedule = Schedule {
            timed,
            primed,
            hold,
        };
        self.update_load(filter.as_mut(), &r);
        let estimate = self.estimator.update(&r).ok();
        let fresh = estimate.and_then(|estimate| {
            let mut m = self.estimator.measurement(&estimate, &r)?;
            let mru = r.mru?;
            if self.forecast {
                m.t = t + timed.horizon();
                m.swing = self.forecast_timed(&estimate, &r, &schedule)?;
            } else {
                m.t = t;
            }
            m.ship = self.ship_for_law(mru.ship_motion_at(m.t), self.jib_head_acc(&mru, m.t));
            m.pose = self.pose_for_law(filter.as_ref(), &m);
            let valid = m.swing.iter().all(|x| x.is_finite()) && estimate.mass.is_finite();
            valid.then_some((m, estimate.mass))
        });
        match fresh {
            Some((m, mass)) => {
                self.last = Some(m);
                Some((m, self.mass_feedback.then_some(mass)))
            }
            None => self.last.map(|m| (m, None)),
        }
    }

    /// [`Estimating::forecast`] on the timed path: the load cells' tensions brought from their
    /// time stamp to `t` and then across `[t, t + d̄]` through the winch lag, piece by piece of
    /// the commands `schedule` believes to act, the filter predicted over each piece (the
    /// first one from the filter's own time stamp).
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` is also true for NaN
    fn forecast_timed(
        &self,
        estimate: &crate::estimation::Estimate<T>,
        r: &Readings<T>,
        schedule: &Schedule<'_, T>,
    ) -> Option<SwingState<T>> {
        let horizon = schedule.timed.horizon();
        if !(horizon > T::zero()) {
            return Some(estimate.swing);
        }
        let (mru, enc, lc) = (r.mru?, r.encoders?, r.load_cells?);
        let tau = self.tau;
        let decay = |h: T| {
            if tau > T::zero() {
                (-h / tau).exp()
            } else {
                T::zero()
            }
        };
        let mut filter = *self.estimator.filter();
        let points = self.estimator_points(&mru.ship_motion_at(r.t));
        let dirs = [1, 2, 3].map(|i| {
            let v: nalgebra::Vector3<T> = points.row(i).transpose() - estimate.payload;
            let n = v.norm();
            if n > lit(1e-9) {
                v / n
            } else {
                nalgebra::Vector3::zeros()
            }
        });
        let hoist = [
            enc.lengths[0],
            enc.speeds.map_or(T::zero(), |s| s[0]),
            T::zero(),
        ];
        // The filter's state is at the encoders' stamp (older than `t` after a dropped frame
        // or output): the tensions are brought to it from the load cells' stamp, and the
        // filter is carried from it across the gap and the horizon, piece by piece of the
        // commands acting (those that acted in the gap, then those believed to act).
        let from = enc.t.min(r.t);
        let mut tensions = lc.taglines;
        if lc.t < from {
            schedule.walk(lc.t, from, |h, c| {
                let e = decay(h);
                for i in 0..3 {
                    tensions[i] = c[i] + (tensions[i] - c[i]) * e;
                }
                Some(())
            })?;
        }
        // The walk covers at most `SENT / 2` samples: a longer gap's start is predicted with
        // the first piece's input.
        let span = schedule.timed.ts * lit::<T>((SENT / 2) as f64);
        let begin = from.max(r.t + horizon - span);
        let mut pending = begin - from;
        let (mass, gravity) = (estimate.mass, self.gravity);
        let mut start = from;
        schedule.walk(begin, r.t + horizon, |h, c| {
            let e = decay(h);
            // The mean of c + (T − c) e^{−s/τ} over the piece.
            let mean_factor = if tau > T::zero() {
                tau / h * (T::one() - e)
            } else {
                T::zero()
            };
            let mut force = nalgebra::Vector3::zeros();
            for i in 0..3 {
                let mean = c[i] + (tensions[i] - c[i]) * mean_factor;
                force += dirs[i] * mean.max(T::zero());
                tensions[i] = c[i] + (tensions[i] - c[i]) * e;
            }
            let step = pending + h;
            let acc = self.jib_head_acc(&mru, start + step * lit::<T>(0.5));
            let input = SwingInput::new(force, mass, gravity, acc, hoist);
            filter.predict(step, &input).ok()?;
            start += step;
            pending = T::zero();
            Some(())
        })?;
        Some(filter.state())
    }

    /// The swing state at `t + d`: the estimate at `t` carried across the loop latency with
    /// the swing model, driven by the tensions the commands in flight will produce through the
    /// winch lag (`T → c` with time constant `τ`, averaged over each sample; the rate limit is
    /// not modelled), the tagline directions of the last fix and the MRU's `D̈` held.
    fn forecast(
        &self,
        estimate: &crate::estimation::Estimate<T>,
        r: &crate::sensors::Readings<T>,
        (in_flight, applied): (&[[T; 3]], &[[T; 3]]),
    ) -> Option<crate::swing::SwingState<T>> {
        if in_flight.is_empty() {
            return Some(estimate.swing);
        }
        let (mru, enc, lc) = (r.mru?, r.encoders?, r.load_cells?);
        let decay = (-self.ts / self.tau).exp();
        let mean_factor = self.tau / self.ts * (T::one() - decay);
        let mut filter = *self.estimator.filter();
        // The filter's state is at the encoders' time stamp; bring it to t first if needed.
        let points = self.estimator_points(&mru.ship_motion_at(r.t));
        let dirs = [1, 2, 3].map(|i| {
            let v: nalgebra::Vector3<T> = points.row(i).transpose() - estimate.payload;
            let n = v.norm();
            if n > lit(1e-9) {
                v / n
            } else {
                nalgebra::Vector3::zeros()
            }
        });
        let hoist = [
            enc.lengths[0],
            enc.speeds.map_or(T::zero(), |s| s[0]),
            T::zero(),
        ];
        // The load cells' reading is `age` samples old: bring it to t through the commands
        // that acted since.
        let mut tensions = lc.taglines;
        let age = to_f64(((r.t - lc.t) / self.ts).round());
        let age = if age.is_finite() && age > 0.0 {
            (age as usize).min(applied.len())
        } else {
            0
        };
        for c in applied[..age].iter().rev() {
            for i in 0..3 {
                tensions[i] = c[i] + (tensions[i] - c[i]) * decay;
            }
        }
        let lag = (r.t - enc.t).max(T::zero());
        let mut first = true;
        let mut start = r.t - lag;
        for c in in_flight {
            let mut force = nalgebra::Vector3::zeros();
            let mut next = tensions;
            for i in 0..3 {
                let mean = c[i] + (tensions[i] - c[i]) * mean_factor;
                force += dirs[i] * mean.max(T::zero());
                next[i] = c[i] + (tensions[i] - c[i]) * decay;
            }
            tensions = next;
            let dt = if first { self.ts + lag } else { self.ts };
            let acc = self.jib_head_acc(&mru, start + dt * lit::<T>(0.5));
            let input = SwingInput::new(force, estimate.mass, self.gravity, acc, hoist);
            first = false;
            start += dt;
            filter.predict(dt, &input).ok()?;
        }
        Some(filter.state())
    }

    /// The whole-sample path's tension observer: a fresh load-cell reading newer than the
    /// observer's estimate is fused after the estimate is carried to its stamp through the
    /// commands that acted (`applied[j]` on `[t − (j+1) T_s, t − j T_s)`); the readings then
    /// carry the estimate (the same reading seen again: the estimate at its stamp).
    fn observe_tensions(&mut self, r: &mut Readings<T>, applied: &[[T; 3]]) {
        let (Some(obs), Some(lc)) = (self.tension.as_mut(), r.load_cells.as_mut()) else {
            return;
        };
        if !lc.valid {
            return;
        }
        match obs.time() {
            Some(t0) if t0 == lc.t => {
                if let Some(x) = obs.tensions() {
                    lc.taglines = x;
                }
            }
            Some(t0) if t0 > lc.t => {}
            _ if !r.fresh.load_cells => {}
            t0 => {
                if let Some(t0) = t0 {
                    let samples = |s: T| {
                        let k = to_f64(((r.t - s) / self.ts).round());
                        if k.is_finite() && k > 0.0 {
                            k as usize
                        } else {
                            0
                        }
                    };
                    let (from, to) = (samples(t0), samples(lc.t));
                    for j in (to..from).rev() {
                        let c = applied
                            .get(j)
                            .or(applied.last())
                            .copied()
                            .unwrap_or(lc.taglines);
                        obs.predict(self.ts, c);
                    }
                }
                lc.taglines = obs.update(lc.t, lc.taglines);
            }
        }
    }

    /// The timed path's tension observer: the newly arrived load-cell reading fused after the
    /// estimate is carried to its stamp through the commands that acted (by the actual
    /// arrivals when known, [`Schedule`]); the arrived reading then carries the estimate.
    fn observe_tensions_timed(&mut self, timed: &mut Timed<T>, primed: bool, hold: [T; 3]) {
        let (Some(obs), Some(mut lc)) = (self.tension.as_mut(), timed.arrived.load_cells) else {
            return;
        };
        if !lc.valid || obs.time().is_some_and(|t0| t0 >= lc.t) {
            return;
        }
        if let Some(t0) = obs.time() {
            let schedule = Schedule {
                timed: &*timed,
                primed,
                hold,
            };
            let _ = schedule.walk(t0, lc.t, |h, c| {
                obs.predict(h, c);
                Some(())
            });
        }
        lc.taglines = obs.update(lc.t, lc.taglines);
        timed.arrived.load_cells = Some(lc);
    }

    /// The jib head's acceleration at `t`: the estimator's filtered `D̈` carried there, or
    /// the MRU's reading (the filter off).
    fn jib_head_acc(&self, mru: &MruReading<T>, t: T) -> nalgebra::Vector3<T> {
        self.estimator
            .jib_head_acceleration_at(t)
            .unwrap_or(mru.acceleration)
    }

    /// The heading reference out at `t` inside the outage window (if any), back after it.
    fn schedule_heading(&mut self, filter: Option<&LoadLoop<T>>, t: T) {
        let Some((from, to)) = filter.and_then(|l| l.outage) else {
            return;
        };
        if let Some(imu) = self.suite.load_imu_mut() {
            imu.set_heading_available(!(t >= from && t < to));
        }
    }

    /// Runs the load attitude filter (if any) on this sample's readings (the load IMU's gyro,
    /// accelerometer and heading when new) and hands the estimator the tagline attachments'
    /// offsets from the hook at the estimated attitude, `R̂ (a_i − h)`, once the pose is given
    /// ([`Estimator::set_line_offsets`]: its position fix then finds the hook). The filter's
    /// own tagline-length update is not used: the lengths already fix the hook through these
    /// offsets, and fusing them again would count them twice.
    fn update_load(&mut self, filter: Option<&mut LoadLoop<T>>, r: &Readings<T>) {
        let Some(l) = filter else {
            return;
        };
        let heading = r
            .heading
            .filter(|h| r.fresh.heading && h.valid && h.yaw.is_finite());
        if !l.started {
            // Level at the first heading's yaw: the filter's updates then start near the
            // truth (from its initial yaw σ the first heading update lands degrees off).
            let Some(h) = heading else {
                return;
            };
            let yaw =
                nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), h.yaw);
            l.filter = LoadAttitudeFilter::new(*l.filter.settings(), yaw);
            l.started = true;
        }
        let input = LoadAttitudeInput {
            t: r.t,
            imu: r.load_imu.filter(|_| r.fresh.load_imu),
            heading,
            lines: None,
        };
        let e = l.filter.update(&input);
        let s = &mut l.status;
        s.estimate = e;
        s.samples += 1;
        s.coasting_samples += u64::from(e.flags.coasting);
        if e.yaw_sigma <= lit(POSE_YAW_SIGMA) {
            s.pose_given = true;
        }
        let offsets = s.pose_given.then(|| l.arms.map(|a| e.attitude * a));
        self.estimator.set_line_offsets(offsets);
    }

    /// The load's pose for the law at the forecast instant `m.t` (`None` without a load
    /// attitude filter, or before its yaw σ first fell within 3°): the filter's attitude
    /// carried from its time stamp to `m.t` with its body rate `ω̂` (held), the body rate
    /// `ω̂`; the centre of mass `H − R h` and its velocity `Ḣ − (R ω̂) × (R h)`, the hook `H`
    /// and `Ḣ` from the measurement's forecast rope angles and hoist state on the jib head of
    /// the law's kinematics (`m.ship`).
    fn pose_for_law(&self, filter: Option<&LoadLoop<T>>, m: &Measurement<T>) -> Option<Pose<T>> {
        let l = filter?;
        if !l.status.pose_given {
            return None;
        }
        let e = &l.status.estimate;
        let w = e.angular_velocity;
        let ahead = (m.t - e.t).max(T::zero());
        let attitude = e.attitude * nalgebra::UnitQuaternion::from_scaled_axis(w * ahead);
        let kin = self.crane.crane().kinematics(&m.ship);
        let q = [m.swing[0], m.swing[1], m.swing[2], m.swing[3]];
        let hook = payload_motion(&kin.jib_head, q, m.hoist);
        let arm = attitude * l.hook;
        let pose = Pose {
            position: hook.position - arm,
            velocity: hook.velocity - (attitude * w).cross(&arm),
            attitude,
            angular_velocity: w,
        };
        let finite = pose
            .position
            .iter()
            .chain(pose.velocity.iter())
            .all(|x| x.is_finite())
            && attitude.coords.iter().all(|x| x.is_finite());
        finite.then_some(pose)
    }

    /// Crane points `[D, F, N, S]` (rows) for a ship attitude, each exit moved by its line's
    /// attachment offset for a rigid load ([`Estimator::set_line_offsets`]): the tagline
    /// directions run from the attachments.
    fn estimator_points(&self, ship: &ShipMotion<T>) -> nalgebra::Matrix4x3<T> {
        let mut points = self.crane.points(ship).position;
        if let Some(o) = self.estimator.line_offsets() {
            for (i, v) in o.iter().enumerate() {
                for j in 0..3 {
                    points[(i + 1, j)] -= v[j];
                }
            }
        }
        points
    }

    /// The MRU's attitude and rates with the translation acceleration set so that the jib head
    /// accelerates as the MRU measured: the laws' kinematics then give `D̈` = the measurement
    /// (the MRU does not measure the angular accelerations; they are taken as zero).
    fn ship_for_law(
        &self,
        mut ship: ShipMotion<T>,
        measured: nalgebra::Vector3<T>,
    ) -> ShipMotion<T> {
        ship.translation = PointMotion::at_rest(nalgebra::Vector3::zeros());
        let rotational = ship
            .frame()
            .carry(&PointMotion::at_rest(self.jib_head))
            .acceleration;
        ship.translation.acceleration = measured - rotational;
        ship
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::{HoistProfile, SwingModel};

    #[test]
    fn latency_in_whole_samples_for_f32_and_f64() {
        assert_eq!(latency_samples(0.06_f64, 0.02), Ok(Some(3)));
        assert_eq!(latency_samples(0.06_f32, 0.02), Ok(Some(3)));
        // 16 samples: the f32 ratio is off by a few ulps (~1e-6), inside the 1e-4 slack.
        assert_eq!(
            latency_samples(0.32_f32, 0.02),
            Ok(Some(MAX_LOOP_LATENCY_SAMPLES))
        );
        assert_eq!(latency_samples(0.0_f32, 0.02), Ok(Some(0)));
        assert_eq!(latency_samples(0.05_f32, 0.02), Ok(None));
        assert!(latency_samples(0.34_f64, 0.02).is_err());
        assert!(latency_samples(f32::NAN, 0.02).is_err());
    }

    /// The bus's draws over 200 000 seeded samples: the fractions of missed slots, dropped
    /// frames and dropped sensor outputs within 4.5 binomial standard errors
    /// (`√(p(1−p)/n)`: 6.7e-4 at p = 0.1; a false failure has odds of about 1e-5 per
    /// figure), and drops of different sensors independent (the joint fraction against
    /// `p²`, same bound); the jitter's mean `j/2` and standard deviation `j/√12` within 4.5
    /// of their standard errors (`σ/√n`, and `σ √0.8 / (2√n)` for the spread: the
    /// uniform's kurtosis is 1.8).
    #[test]
    fn bus_draws_have_the_statistics_they_are_given() {
        let (p_c, p_f, p_r, j) = (0.1, 0.05, 0.2, 0.02);
        let bus = BusTiming::<f64>::ideal()
            .with_missed_commands(p_c)
            .unwrap()
            .with_dropped_frames(p_f)
            .unwrap()
            .with_dropped_readings(p_r)
            .unwrap()
            .with_loop_jitter(j)
            .unwrap()
            .with_seed(99);
        let n = 200_000_u64;
        let (mut missed, mut frames, mut each, mut both) = (0.0, 0.0, [0.0; 4], 0.0);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for k in 1..=n {
            let (m, u) = bus.command_draw(k);
            missed += f64::from(u8::from(m));
            assert!((0.0..j).contains(&u));
            sum += u;
            sum2 += u * u;
            let (f, e) = bus.frame_draw(k);
            frames += f64::from(u8::from(f));
            for (a, b) in each.iter_mut().zip(e) {
                *a += f64::from(u8::from(b));
            }
            both += f64::from(u8::from(e[0] && e[1]));
        }
        let nf = n as f64;
        let close = |count: f64, p: f64, what: &str| {
            let se = (p * (1.0 - p) / nf).sqrt();
            let got = count / nf;
            assert!(
                (got - p).abs() < 4.5 * se,
                "{what}: {got} against {p} (se {se})"
            );
        };
        close(missed, p_c, "missed slots");
        close(frames, p_f, "dropped frames");
        for (i, c) in each.iter().enumerate() {
            close(*c, p_r, &format!("sensor {i}"));
        }
        close(both, p_r * p_r, "two sensors together");
        let mean = sum / nf;
        let sd = (sum2 / nf - mean * mean).sqrt();
        let sigma = j / 12.0_f64.sqrt();
        assert!(
            (mean - j / 2.0).abs() < 4.5 * sigma / nf.sqrt(),
            "mean {mean}"
        );
        let se_sd = sigma * (0.8 / (4.0 * nf)).sqrt();
        assert!((sd - sigma).abs() < 4.5 * se_sd, "sd {sd} against {sigma}");
        // The first command always arrives; the ideal bus draws nothing.
        assert!(!bus.with_missed_commands(1.0).unwrap().command_draw(0).0);
        assert_eq!(BusTiming::<f64>::ideal().command_draw(5), (false, 0.0));
        assert_eq!(BusTiming::<f64>::ideal().frame_draw(5), (false, [false; 4]));
    }

    /// The ship motion handed to the law makes the law's own kinematics give the MRU's
    /// jib-head acceleration (the MRU does not measure angular accelerations).
    #[test]
    fn the_laws_kinematics_see_the_measured_jib_head_acceleration() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(3).unwrap(),
        );
        let hold = [5.0; 3];
        let sensing =
            Sensing::perfect().with_suite(SensorSuite::typical(2), EstimatorSettings::paper());
        let p = Pipeline::new(model.crane(), &sensing, 0.0, 0.02, hold, 0.1).unwrap();
        let est = p.estimating.as_ref().unwrap();
        let mut ship = ShipMotion::<f64>::at_rest();
        ship.angle = nalgebra::Vector3::new(0.04, -0.06, 0.0);
        ship.angle_rate = nalgebra::Vector3::new(0.2, 0.1, 0.0);
        let measured = nalgebra::Vector3::new(0.3, -0.2, 0.05);
        let for_law = est.ship_for_law(ship, measured);
        let d_acc = model.crane().kinematics(&for_law).jib_head.acceleration;
        // One rigid-body evaluation each way: rounding only.
        assert!((d_acc - measured).norm() < 1e-12, "{d_acc:?}");
        assert_eq!(for_law.angle, ship.angle);
    }
}
