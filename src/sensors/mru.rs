//! Motion reference unit: the ship's attitude angles `θ1x, θ1y`, their rates, and the linear
//! acceleration of its measurement point.
//!
//! ```text
//! truth = [θ1x, θ1y, θ̇1x, θ̇1y, r̈_x, r̈_y, r̈_z],   r = 0P1 + R_ship·p_mru   (inertial axes)
//! r̈ = ö + α × (R p) + ω × (ω × R p)                (crate::frames, exact)
//! ```
//!
//! The acceleration is the kinematic acceleration of the point `p_mru` (ship coordinates) in
//! inertial axes, gravity removed — what an MRU outputs at a configured lever-arm "monitoring
//! point" (Kongsberg Seatex MRUs compute their outputs at user-set lever arms). Placing that
//! point at the jib head D gives an estimator `D̈` directly, the input of the swing equations.
//! Angles are the crate's axis-named angles (`angle.x`, `angle.y`; see `docs/conventions.md`).

use nalgebra::Vector3;

use crate::frames::PointMotion;
use crate::scalar::Scalar;
use crate::sensors::{ChannelSpec, Sensor, Stamped, Timing};
use crate::ship::ShipMotion;
use crate::validate::ParamError;

/// One MRU output.
///
/// # Example
/// ```
/// use ttas::sensors::{Mru, MruSpec, Timing};
/// use ttas::ship::ShipMotion;
/// let mut mru = Mru::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
/// let ship = ShipMotion::<f64>::sine_xy(0.05, 0.1, 1.0, 0.3);
/// let r = mru.sample(0.3, &ship).unwrap();
/// assert_eq!(r.angle, [ship.angle.x, ship.angle.y]);
/// assert!(r.valid);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MruReading<T: Scalar> {
    /// Time of the measured truth \[s\].
    pub t: T,
    /// `[θ1x, θ1y]` \[rad\].
    pub angle: [T; 2],
    /// `[θ̇1x, θ̇1y]` \[rad/s\].
    pub angle_rate: [T; 2],
    /// Acceleration of the measurement point, inertial axes \[m/s²\].
    pub acceleration: Vector3<T>,
    /// All values finite.
    pub valid: bool,
}

impl<T: Scalar> MruReading<T> {
    /// The ship motion this reading implies for the crane kinematics: the two angles and
    /// rates, no yaw, angular accelerations and translation zero (not measured; the positions
    /// of crane points *relative to each other* are exact with this, which is all the position
    /// fix needs).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use ttas::ship::ShipMotion;
    /// let mut mru = Mru::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    /// let ship = ShipMotion::<f64>::sine_xy(0.05, 0.1, 1.0, 0.3);
    /// let s = mru.sample(0.3, &ship).unwrap().ship_motion();
    /// assert_eq!(s.frame().rotation, ship.frame().rotation);
    /// ```
    #[must_use]
    pub fn ship_motion(&self) -> ShipMotion<T> {
        let mut s = ShipMotion::at_rest();
        s.angle.x = self.angle[0];
        s.angle.y = self.angle[1];
        s.angle_rate.x = self.angle_rate[0];
        s.angle_rate.y = self.angle_rate[1];
        s
    }
}

impl<T: Scalar> MruReading<T> {
    /// [`MruReading::ship_motion`] with the angles carried to time `t` with the measured rates,
    /// `θ(t) ≈ θ + θ̇ (t − t_reading)` (to pair an MRU output with a sensor sampled at another
    /// instant); a non-finite `t` gives the reading unchanged.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use ttas::ship::ShipMotion;
    /// let mut mru = Mru::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    /// let r = mru.sample(0.0, &ShipMotion::<f64>::sine_xy(0.0, 0.1, 1.0, 0.0)).unwrap();
    /// assert!((r.ship_motion_at(0.01).angle.y - 0.001).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn ship_motion_at(&self, t: T) -> ShipMotion<T> {
        let mut s = self.ship_motion();
        let dt = t - self.t;
        if dt.is_finite() && !dt.is_zero() {
            s.angle.x += self.angle_rate[0] * dt;
            s.angle.y += self.angle_rate[1] * dt;
        }
        s
    }
}

/// Error models of the MRU's three channel groups.
///
/// # Example
/// ```
/// use ttas::sensors::{ChannelSpec, MruSpec};
/// let s = MruSpec::<f64>::perfect();
/// assert_eq!(s.acceleration, ChannelSpec::perfect());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(default = "MruSpec::perfect", deny_unknown_fields)
)]
pub struct MruSpec<T: Scalar> {
    /// Each attitude angle \[rad\].
    pub angle: ChannelSpec<T>,
    /// Each angle rate \[rad/s\].
    pub angle_rate: ChannelSpec<T>,
    /// Each acceleration component \[m/s²\].
    pub acceleration: ChannelSpec<T>,
    /// The measurement point in ship coordinates \[m\].
    pub point: Vector3<T>,
}

impl<T: Scalar> MruSpec<T> {
    /// All channels perfect, measurement point at the ship origin.
    ///
    /// # Example
    /// See [`MruSpec`].
    #[must_use]
    pub fn perfect() -> Self {
        Self {
            angle: ChannelSpec::perfect(),
            angle_rate: ChannelSpec::perfect(),
            acceleration: ChannelSpec::perfect(),
            point: Vector3::zeros(),
        }
    }
}

/// One channel of the MRU, in the order of its output `[θ1x, θ1y, θ̇1x, θ̇1y, r̈_x, r̈_y, r̈_z]`
/// ([`Mru::with_channel`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MruChannel {
    /// Angle `θ1x` \[rad\].
    AngleX = 0,
    /// Angle `θ1y` \[rad\].
    AngleY = 1,
    /// Rate `θ̇1x` \[rad/s\].
    RateX = 2,
    /// Rate `θ̇1y` \[rad/s\].
    RateY = 3,
    /// Acceleration `r̈_x` \[m/s²\].
    AccelerationX = 4,
    /// Acceleration `r̈_y` \[m/s²\].
    AccelerationY = 5,
    /// Acceleration `r̈_z` \[m/s²\].
    AccelerationZ = 6,
}

/// The motion reference unit model (module docs: [`crate::sensors::mru`]).
///
/// Per-axis errors: [`Mru::with_channel`] (bias, scale, noise of one axis) and
/// [`Mru::with_misalignment`] (the mounting rotation, which couples the axes).
///
/// # Example
/// See [`MruReading`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Mru<T: Scalar> {
    spec: MruSpec<T>,
    sensor: Sensor<T, 7>,
    /// Small mounting rotation `δ` of the MRU's axes against the ship's \[rad\].
    #[cfg_attr(feature = "serde", serde(default = "Vector3::zeros"))]
    misalignment: Vector3<T>,
}

impl<T: Scalar> Mru<T> {
    /// An MRU with the given error models, timing and seed.
    ///
    /// # Errors
    /// [`ParamError`] for a non-finite measurement point or a latency over
    /// [`crate::sensors::LATENCY_CAPACITY`] samples.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let mut spec = MruSpec::<f64>::perfect();
    /// spec.point.x = f64::NAN;
    /// assert!(Mru::new(spec, Timing::every_call(), 0).is_err());
    /// ```
    pub fn new(spec: MruSpec<T>, timing: Timing<T>, seed: u64) -> Result<Self, ParamError> {
        for x in spec.point.iter() {
            crate::validate::check::finite("mru.point", *x)?;
        }
        let mut specs = [spec.angle; 7];
        specs[2..4].fill(spec.angle_rate);
        specs[4..7].fill(spec.acceleration);
        Ok(Self {
            spec,
            sensor: Sensor::new(specs, timing, seed)?,
            misalignment: Vector3::zeros(),
        })
    }

    /// The same MRU with the error model of one channel replaced (a per-axis bias, scale
    /// error or noise: data sheets state them per axis).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use ttas::ship::ShipMotion;
    /// let b = ChannelSpec::<f64>::perfect().with_bias(0.5_f64.to_radians()).unwrap();
    /// let mut m = Mru::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap()
    ///     .with_channel(MruChannel::AngleY, b);
    /// let r = m.sample(0.0, &ShipMotion::at_rest()).unwrap();
    /// assert_eq!(r.angle, [0.0, 0.5_f64.to_radians()]);
    /// assert_eq!(m.channel_specs()[MruChannel::AngleY as usize], b);
    /// ```
    #[must_use]
    pub fn with_channel(mut self, channel: MruChannel, spec: ChannelSpec<T>) -> Self {
        let k = channel as usize;
        let mut specs = *self.sensor.specs();
        specs[k] = spec;
        self.sensor = self.rebuilt(specs);
        self
    }

    /// The same MRU on another clock (rate, latency as samples or a duration, jitter:
    /// [`Timing`]); errors and noise kept, restarted.
    ///
    /// # Errors
    /// A latency beyond [`crate::sensors::LATENCY_CAPACITY`] samples (`latency_samples` or
    /// `latency_s`).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let m = Mru::<f64>::new(MruSpec::perfect(), Timing::new(100.0, 1)?, 5)?;
    /// let m = m.with_timing(Timing::new(100.0, 0)?.with_latency_s(0.01)?.with_jitter_s(0.005)?)?;
    /// assert_eq!((m.timing().latency_seconds(), m.timing().jitter_s(), m.seed()), (0.01, 0.005, 5));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_timing(mut self, timing: Timing<T>) -> Result<Self, ParamError> {
        self.sensor = self.sensor.with_timing(timing)?;
        Ok(self)
    }

    /// The same MRU mounted with the small rotation `δ = [δx, δy, δz]` \[rad\] of its axes
    /// against the ship's (each component at most 0.1 rad; first order in `δ`):
    ///
    /// ```text
    /// θ'x = θx + δx + δz θy,   θ'y = θy + δy − δz θx       (tilt: an offset; yaw: a coupling)
    /// ω'  = ω − δ × ω   on the rates [θ̇x, θ̇y, 0]
    /// a'  = a − δ × a   on the acceleration
    /// ```
    ///
    /// # Errors
    /// [`ParamError`] naming `misalignment` for a component that is not finite or over 0.1.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use ttas::ship::ShipMotion;
    /// let d = nalgebra::Vector3::new(0.0, 0.0, 0.01);
    /// let mut m = Mru::<f64>::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap()
    ///     .with_misalignment(d).unwrap();
    /// let ship = ShipMotion::<f64>::sine_xy(0.1, 0.0, 1.0, 0.25); // θx = 0.1 at t = 0.25
    /// let r = m.sample(0.25, &ship).unwrap();
    /// assert!((r.angle[1] - (-0.01 * ship.angle.x)).abs() < 1e-15);
    /// ```
    pub fn with_misalignment(mut self, delta: Vector3<T>) -> Result<Self, ParamError> {
        for x in delta.iter() {
            crate::validate::check::magnitude("misalignment", *x, 0.1)?;
        }
        self.misalignment = delta;
        Ok(self)
    }

    /// The same MRU measuring the acceleration of `point` (ship coordinates), its per-channel
    /// errors, misalignment and noise streams kept; restarted.
    ///
    /// # Errors
    /// [`ParamError`] for a non-finite point.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let b = ChannelSpec::<f64>::perfect().with_bias(0.01).unwrap();
    /// let m = Mru::<f64>::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap()
    ///     .with_channel(MruChannel::AngleX, b)
    ///     .with_point(nalgebra::Vector3::z()).unwrap();
    /// assert_eq!((m.spec().point.z, m.channel_specs()[0]), (1.0, b));
    /// ```
    pub fn with_point(mut self, point: Vector3<T>) -> Result<Self, ParamError> {
        for x in point.iter() {
            crate::validate::check::finite("mru.point", *x)?;
        }
        self.spec.point = point;
        self.sensor.reset();
        Ok(self)
    }

    /// The mounting rotation ([`Mru::with_misalignment`]).
    #[must_use]
    pub fn misalignment(&self) -> Vector3<T> {
        self.misalignment
    }

    /// The error model of each of the seven channels, in the order of [`MruChannel`].
    #[must_use]
    pub fn channel_specs(&self) -> &[ChannelSpec<T>; 7] {
        self.sensor.specs()
    }

    /// The same MRU with one noise stream per channel ([`Sensor::with_channel_streams`]).
    #[must_use]
    pub fn with_channel_streams(mut self) -> Self {
        self.sensor = self.sensor.with_channel_streams();
        self
    }

    fn rebuilt(&self, specs: [ChannelSpec<T>; 7]) -> Sensor<T, 7> {
        let mut s = self.sensor;
        for (k, spec) in specs.iter().enumerate() {
            // Cannot fail: k < 7.
            if let Ok(n) = s.with_channel(k, *spec) {
                s = n;
            }
        }
        s
    }

    /// Its error models and measurement point.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let m = Mru::<f64>::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    /// assert_eq!(m.spec(), &MruSpec::perfect());
    /// assert_eq!(m.timing().latency_samples(), 0);
    /// ```
    #[must_use]
    pub fn spec(&self) -> &MruSpec<T> {
        &self.spec
    }

    /// Its noise seed (example: [`Mru::spec`]).
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.sensor.seed()
    }

    /// Its timing (example: [`Mru::spec`]).
    #[must_use]
    pub fn timing(&self) -> &Timing<T> {
        self.sensor.timing()
    }

    /// The values it measures before its channel errors: `[θ1x, θ1y, θ̇1x, θ̇1y, r̈]`, through
    /// its mounting rotation ([`Mru::with_misalignment`]; the truth itself when aligned).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use ttas::ship::ShipMotion;
    /// let m = Mru::<f64>::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    /// assert_eq!(m.truth(&ShipMotion::at_rest()), [0.0; 7]);
    /// ```
    #[must_use]
    pub fn truth(&self, ship: &ShipMotion<T>) -> [T; 7] {
        let a = ship
            .frame()
            .carry(&PointMotion::at_rest(self.spec.point))
            .acceleration;
        let d = self.misalignment;
        if d.iter().all(|x| x.is_zero()) {
            return [
                ship.angle.x,
                ship.angle.y,
                ship.angle_rate.x,
                ship.angle_rate.y,
                a.x,
                a.y,
                a.z,
            ];
        }
        let w = Vector3::new(ship.angle_rate.x, ship.angle_rate.y, T::zero());
        let w = w - d.cross(&w);
        let a = a - d.cross(&a);
        [
            ship.angle.x + d.x + d.z * ship.angle.y,
            ship.angle.y + d.y - d.z * ship.angle.x,
            w.x,
            w.y,
            a.x,
            a.y,
            a.z,
        ]
    }

    /// Samples at `t` if due (see [`Sensor::sample`]).
    ///
    /// # Example
    /// See [`MruReading`].
    pub fn sample(&mut self, t: T, ship: &ShipMotion<T>) -> Option<MruReading<T>> {
        let truth = self.truth(ship);
        self.sensor.sample(t, &truth).map(Self::reading)
    }

    /// The last output (held between samples).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let m = Mru::<f64>::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    /// assert!(m.latest().is_none());
    /// ```
    #[must_use]
    pub fn latest(&self) -> Option<MruReading<T>> {
        self.sensor.latest().map(Self::reading)
    }

    /// Restarts clock, ring and noise stream.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use ttas::ship::ShipMotion;
    /// let mut m = Mru::<f64>::new(MruSpec::perfect(), Timing::every_call(), 0).unwrap();
    /// m.sample(0.0, &ShipMotion::at_rest());
    /// m.reset();
    /// assert!(m.latest().is_none());
    /// ```
    pub fn reset(&mut self) {
        self.sensor.reset();
    }

    fn reading(s: Stamped<T, 7>) -> MruReading<T> {
        let v = s.values;
        MruReading {
            t: s.t,
            angle: [v[0], v[1]],
            angle_rate: [v[2], v[3]],
            acceleration: Vector3::new(v[4], v[5], v[6]),
            valid: s.valid,
        }
    }
}
