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
//!   applied on [t_k+n, t_k+n+1):  command_k                                (the loop latency)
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
//! every command by a whole number of controller samples through a fixed ring of
//! [`MAX_LOOP_LATENCY_SAMPLES`] entries.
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
use crate::estimation::{Estimator, EstimatorSettings, SwingInput};
use crate::frames::PointMotion;
use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::{SensorSuite, Truth};
use crate::ship::ShipMotion;
use crate::swing::{SwingOutput, SwingState};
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensing<T: Scalar> {
    suite: Option<(SensorSuite<T>, EstimatorSettings<T>)>,
    mass_feedback: bool,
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
}

impl<T: Scalar> Default for Sensing<T> {
    fn default() -> Self {
        Self::perfect()
    }
}

/// The loop latency \[s\] as a whole number of samples of period `ts`.
///
/// # Errors
/// [`ParamError`] naming `loop_latency` unless it is finite, ≥ 0, within 1e-4 sample of a whole
/// number of samples and at most [`MAX_LOOP_LATENCY_SAMPLES`] samples.
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x <= max)` is also true for NaN
pub(crate) fn latency_samples<T: Scalar>(latency: T, ts: T) -> Result<usize, ParamError> {
    let l = check::non_negative("loop_latency", latency)?;
    // In `T` (its `round`/`abs` work without `std`); the ratio's float type is the run's.
    let n = l / ts;
    let whole = n.round();
    let max = MAX_LOOP_LATENCY_SAMPLES as f64;
    if !(to_f64(whole) <= max) {
        return Err(ParamError::OutOfRange {
            field: "loop_latency",
            value: to_f64(l),
            min: 0.0,
            max: max * to_f64(ts),
        });
    }
    if !(to_f64((n - whole).abs()) <= 1e-4) {
        return Err(ParamError::Inconsistent {
            field: "loop_latency",
            value: to_f64(l),
            other: "sample_period",
            other_value: to_f64(ts),
        });
    }
    Ok(to_f64(whole) as usize)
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
    /// Controller sample period and winch time constant \[s\] (the forecast's winch model).
    ts: T,
    tau: T,
    gravity: T,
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
}

impl<T: Scalar> Pipeline<T> {
    /// The pipeline of a run on `crane` with `sensing`, a loop latency of `delay` samples of
    /// `ts`, holding `hold` until the first estimate; `tau` is the winch time constant (zero:
    /// ideal actuators).
    pub(super) fn new(
        crane: &Crane<T>,
        sensing: &Sensing<T>,
        delay: usize,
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
                Some(Estimating {
                    crane,
                    suite,
                    estimator,
                    jib_head,
                    last: None,
                    mass_feedback: sensing.mass_feedback,
                    ts,
                    tau,
                    gravity: settings.gravity(),
                })
            }
        };
        Ok(Self {
            estimating,
            delay: delay.min(MAX_LOOP_LATENCY_SAMPLES),
            hold,
            ring: [[T::zero(); 3]; RING],
            write: 0,
            primed: false,
        })
    }

    /// Whether `saved`, the pipeline of a saved run state, has this pipeline's structure:
    /// the same loop latency, hold command and estimator presence, its ring index in range.
    pub(super) fn fits(&self, saved: &Self) -> bool {
        self.delay == saved.delay
            && saved.write < RING
            && self.hold == saved.hold
            && self.estimating.is_some() == saved.estimating.is_some()
    }

    /// Whether the law gets the plant's true state (perfect sensing: no estimator).
    pub(super) fn is_perfect(&self) -> bool {
        self.estimating.is_none()
    }

    /// What the law gets at sample `t` from the plant's true state (`rope`, `out`, the actual
    /// tensions `tensions`, the true ship motion `ship`): the perfect measurement, or the
    /// sensors through the estimator forecast across the loop latency, with the mass estimate
    /// to hand to the law; `None` until the estimator's first estimate (the caller then holds
    /// [`Pipeline::hold`]). Called once per sample, before [`Pipeline::commit`].
    pub(super) fn measure(
        &mut self,
        t: T,
        rope: &SwingState<T>,
        out: &SwingOutput<T>,
        tensions: [T; 3],
        ship: ShipMotion<T>,
    ) -> Option<(Measurement<T>, Option<T>)> {
        let Some(est) = self.estimating.as_mut() else {
            return Some((Measurement::from_output(t, rope, ship, out, tensions), None));
        };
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
        est.measure(t, rope, out, tensions, ship, history)
    }

    /// The command held until the estimator's first estimate \[N\].
    pub(super) fn hold(&self) -> [T; 3] {
        self.hold
    }

    /// The command that acts from this sample on if `new` is this sample's command: `new`
    /// delayed by the loop latency (the first command acts until the delayed ones arrive).
    pub(super) fn peek(&self, new: [T; 3]) -> [T; 3] {
        if !self.primed || self.delay == 0 {
            return new;
        }
        self.ring[(self.write + RING - self.delay) % RING]
    }

    /// Enters `new` as this sample's command (once per sample, as the interval starts).
    pub(super) fn commit(&mut self, new: [T; 3]) {
        if !self.primed {
            // The winches start at the first command and hold it until the delayed ones arrive.
            self.ring = [new; RING];
            self.primed = true;
        }
        self.ring[self.write] = new;
        self.write = (self.write + 1) % RING;
    }
}

impl<T: Scalar> Estimating<T> {
    /// The measurement for the law at `t`, forecast to the instant its command will act
    /// (`t + d`, `d = in_flight.len()` samples), with the mass estimate to hand over; the last
    /// measurement (no mass) when nothing new could be estimated, `None` before the first
    /// estimate.
    fn measure(
        &mut self,
        t: T,
        rope: &SwingState<T>,
        out: &SwingOutput<T>,
        tensions: [T; 3],
        ship: ShipMotion<T>,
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
        let fresh = self.suite.sample(t, &truth).and_then(|r| {
            let estimate = self.estimator.update(&r).ok()?;
            let mut m = self.estimator.measurement(&estimate, &r)?;
            let mru = r.mru?;
            let horizon = self.ts * lit::<T>(in_flight.len() as f64);
            m.t = t + horizon;
            m.swing = self.forecast(&estimate, &r, history)?;
            m.ship = self.ship_for_law(mru.ship_motion_at(m.t), mru.acceleration);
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
        for c in in_flight {
            let mut force = nalgebra::Vector3::zeros();
            let mut next = tensions;
            for i in 0..3 {
                let mean = c[i] + (tensions[i] - c[i]) * mean_factor;
                force += dirs[i] * mean.max(T::zero());
                next[i] = c[i] + (tensions[i] - c[i]) * decay;
            }
            tensions = next;
            let input =
                SwingInput::new(force, estimate.mass, self.gravity, mru.acceleration, hoist);
            let dt = if first { self.ts + lag } else { self.ts };
            first = false;
            filter.predict(dt, &input).ok()?;
        }
        Some(filter.state())
    }

    /// Crane points `[D, F, N, S]` (rows) for a ship attitude.
    fn estimator_points(&self, ship: &ShipMotion<T>) -> nalgebra::Matrix4x3<T> {
        self.crane.points(ship).position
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
        assert_eq!(latency_samples(0.06_f64, 0.02), Ok(3));
        assert_eq!(latency_samples(0.06_f32, 0.02), Ok(3));
        // 16 samples: the f32 ratio is off by a few ulps (~1e-6), inside the 1e-4 slack.
        assert_eq!(
            latency_samples(0.32_f32, 0.02),
            Ok(MAX_LOOP_LATENCY_SAMPLES)
        );
        assert_eq!(latency_samples(0.0_f32, 0.02), Ok(0));
        assert!(latency_samples(0.05_f32, 0.02).is_err());
        assert!(latency_samples(0.34_f64, 0.02).is_err());
        assert!(latency_samples(f32::NAN, 0.02).is_err());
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
        let p = Pipeline::new(model.crane(), &sensing, 0, 0.02, hold, 0.1).unwrap();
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
