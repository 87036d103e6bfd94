//! A load-mounted inertial measurement unit: a three-axis gyro (body rates), a three-axis
//! accelerometer (specific force in body axes at its mounting point) and a heading reference
//! (the load's yaw: a dual-antenna GNSS compass or a magnetometer) that can drop out.
//!
//! ```text
//! gyro            ω_m = ω                                                 (body axes)
//! accelerometer   f_m = Rᵀ(a_cm + g z0) + ω̇ × r_p + ω × (ω × r_p)         (body axes)
//! heading         ψ_m = wrap(yaw(R)),  yaw(R) = atan2(x_w,y, x_w,x),  x_w = R e_x
//! ```
//!
//! `R` maps body to inertial axes (the rigid body's attitude, [`crate::swing::Pose`]), `ω`
//! and `ω̇` are the body angular velocity and acceleration, `a_cm` the inertial acceleration of
//! the centre of mass, `r_p` the accelerometer's mounting point (body coordinates from the
//! centre of mass: its lever arm), `z0` the inertial up axis and `g` the gravity magnitude. A
//! load hanging still reads `f_m = g Rᵀ z0` (upwards, `+g` on a level unit's z axis: the
//! reaction to gravity, the sign every accelerometer data sheet uses). Each of the seven
//! channels then passes through its own [`ChannelSpec`] (scale, bias, noise, quantisation,
//! the channel model of [`crate::sensors`]); the heading's output is wrapped back into
//! `(−π, π]` after its errors.
//!
//! The gyro and accelerometer share one clock and latency (one unit, [`Timing`]), each with
//! its own noise stream; the heading reference has its own clock, latency and stream, and an
//! availability: an explicit input ([`LoadImu::set_heading_available`]: a GNSS shadow under
//! the jib) and, optionally, a seeded two-state outage model ([`HeadingOutages`]: at each
//! heading sample an available reference drops out with probability `1 − exp(−Δt/T_up)`, an
//! absent one returns with probability `1 − exp(−Δt/T_down)` — exponential up and down
//! times of means `T_up`, `T_down`). While it is out no heading output appears.
//!
//! The truth is a [`LoadTruth`]: pose, twist, angular acceleration and centre-of-mass
//! acceleration of the load at the sample; [`LoadTruth::from_rigid_body`] forms it from a
//! [`RigidBody`] state through the model's own derivative.
//!
//! Axes and signs: `docs/conventions.md` ("Load-mounted IMU").

use nalgebra::{UnitQuaternion, Vector3};

use crate::crane::CraneView;
use crate::scalar::{lit, Scalar};
use crate::sensors::{ChannelSpec, NoiseSource, Sensor, Timing};
use crate::swing::{PayloadModel, Pose, RigidBody, RigidState, SwingError};
use crate::validate::{check, ParamError};

/// The load's motion at one instant, what a load-mounted IMU looks at.
///
/// # Example
/// ```
/// use ttas::sensors::LoadTruth;
/// let t = LoadTruth::<f64>::still(nalgebra::UnitQuaternion::identity(), 9.81);
/// assert_eq!(t.gravity, 9.81);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadTruth<T: Scalar> {
    /// Time \[s\].
    pub t: T,
    /// Pose and twist (centre of mass, attitude body → inertial, body angular velocity).
    pub pose: Pose<T>,
    /// Body angular acceleration `ω̇` \[rad/s²\] (body axes).
    pub angular_acceleration: Vector3<T>,
    /// Acceleration of the centre of mass \[m/s²\] (inertial axes).
    pub acceleration: Vector3<T>,
    /// Gravity magnitude `g` \[m/s²\] (gravity is `−g z0`).
    pub gravity: T,
}

impl<T: Scalar> LoadTruth<T> {
    /// A load at rest at the origin with attitude `attitude` under gravity `g`.
    ///
    /// # Example
    /// See [`LoadTruth`].
    #[must_use]
    pub fn still(attitude: UnitQuaternion<T>, g: T) -> Self {
        Self {
            t: T::zero(),
            pose: Pose {
                position: Vector3::zeros(),
                velocity: Vector3::zeros(),
                attitude,
                angular_velocity: Vector3::zeros(),
            },
            angular_acceleration: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            gravity: g,
        }
    }

    /// The truth of rigid body `body` at time `t` in state `y`, for the crane `view` and the
    /// applied tagline tensions `tensions`: the pose from [`RigidBody::pose_of`], the
    /// accelerations from the model's derivative (`v̇ = (v̇ − D̈) + D̈`, `ω̇` as the state's).
    ///
    /// # Errors
    /// As [`PayloadModel::derivative`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use ttas::{crane::{Crane, CraneRig}, payload::Payload, ship::ShipMotion, swing::*};
    /// use ttas::sensors::LoadTruth;
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [2.0, 0.2, 0.2])?)
    ///     .with_hook(Vector3::new(0.0, 0.0, 0.1))?;
    /// let body = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// let y = body.state_from_rope(0.0, &SwingState::zeros(), &UnitQuaternion::identity(),
    ///     &Vector3::zeros());
    /// let view = CraneRig::new(Crane::paper()).view::<false>(&ShipMotion::at_rest());
    /// let truth = LoadTruth::from_rigid_body(&body, 0.0, &y, &view, &[0.0; 3])?;
    /// assert!(truth.acceleration.norm() < 1e-9); // hanging still
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_rigid_body(
        body: &RigidBody<T>,
        t: T,
        y: &RigidState<T>,
        view: &CraneView<T>,
        tensions: &[T; 3],
    ) -> Result<Self, SwingError> {
        let mut dy = RigidState::zeros();
        body.derivative(t, y, view, tensions, &mut dy)?;
        Ok(Self {
            t,
            pose: body.pose_of(y, &view.jib_head),
            angular_acceleration: Vector3::new(dy[10], dy[11], dy[12]),
            acceleration: Vector3::new(dy[3], dy[4], dy[5]) + view.jib_head.acceleration,
            gravity: body.load().payload().gravity(),
        })
    }

    /// The specific force at body point `r_p` in body axes,
    /// `Rᵀ(a_cm + g z0) + ω̇ × r_p + ω × (ω × r_p)` (module docs).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let t = ttas::sensors::LoadTruth::<f64>::still(UnitQuaternion::identity(), 9.81);
    /// assert_eq!(t.specific_force(&Vector3::x()), Vector3::new(0.0, 0.0, 9.81));
    /// ```
    #[must_use]
    pub fn specific_force(&self, r_p: &Vector3<T>) -> Vector3<T> {
        let w = &self.pose.angular_velocity;
        let up = Vector3::z() * self.gravity;
        self.pose.attitude.inverse() * (self.acceleration + up)
            + self.angular_acceleration.cross(r_p)
            + w.cross(&w.cross(r_p))
    }
}

/// One gyro and accelerometer output.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImuReading<T: Scalar> {
    /// Time of the measured truth \[s\].
    pub t: T,
    /// Body angular rate \[rad/s\] (body axes).
    pub angular_rate: Vector3<T>,
    /// Specific force \[m/s²\] (body axes, at the mounting point).
    pub specific_force: Vector3<T>,
    /// All values finite.
    pub valid: bool,
}

/// One heading-reference output.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HeadingReading<T: Scalar> {
    /// Time of the measured truth \[s\].
    pub t: T,
    /// Yaw \[rad\] in `(−π, π]`.
    pub yaw: T,
    /// Finite.
    pub valid: bool,
}

/// The fresh outputs of one [`LoadImu::sample`] call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadImuOutput<T: Scalar> {
    /// A new gyro/accelerometer output.
    pub imu: Option<ImuReading<T>>,
    /// A new heading output (none while the reference is out).
    pub heading: Option<HeadingReading<T>>,
}

/// The seeded outage model of the heading reference (module docs): mean available time
/// `mean_up_s` and mean outage `mean_down_s` \[s\], both in `(0, 1e9]`.
///
/// # Example
/// ```
/// let o = ttas::sensors::HeadingOutages::new(30.0_f64, 5.0).unwrap();
/// assert!((o.availability() - 30.0 / 35.0).abs() < 1e-15);
/// assert!(ttas::sensors::HeadingOutages::new(0.0_f64, 5.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HeadingOutages<T: Scalar> {
    mean_up: T,
    mean_down: T,
}

impl<T: Scalar> HeadingOutages<T> {
    /// The model (see [`HeadingOutages`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `mean_up_s` or `mean_down_s`.
    pub fn new(mean_up_s: T, mean_down_s: T) -> Result<Self, ParamError> {
        let up = check::positive("mean_up_s", mean_up_s)?;
        let down = check::positive("mean_down_s", mean_down_s)?;
        Ok(Self {
            mean_up: check::in_range("mean_up_s", up, 0.0, 1e9)?,
            mean_down: check::in_range("mean_down_s", down, 0.0, 1e9)?,
        })
    }

    /// The long-run fraction of time available, `T_up/(T_up + T_down)`.
    #[must_use]
    pub fn availability(&self) -> T {
        self.mean_up / (self.mean_up + self.mean_down)
    }
}

/// Error models and mounting of a [`LoadImu`].
///
/// # Example
/// ```
/// let s = ttas::sensors::LoadImuSpec::<f64>::perfect();
/// assert_eq!(s.point, nalgebra::Vector3::zeros());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LoadImuSpec<T: Scalar> {
    /// Gyro x, y, z \[rad/s\].
    pub gyro: [ChannelSpec<T>; 3],
    /// Accelerometer x, y, z \[m/s²\].
    pub accelerometer: [ChannelSpec<T>; 3],
    /// Heading reference \[rad\].
    pub heading: ChannelSpec<T>,
    /// The accelerometer's mounting point (body coordinates from the centre of mass) \[m\].
    pub point: Vector3<T>,
}

impl<T: Scalar> LoadImuSpec<T> {
    /// Every channel perfect, mounted at the centre of mass.
    #[must_use]
    pub fn perfect() -> Self {
        let p = ChannelSpec::perfect();
        Self {
            gyro: [p; 3],
            accelerometer: [p; 3],
            heading: p,
            point: Vector3::zeros(),
        }
    }

    /// The figures of [`LoadImu::typical`] (its table), mounted at `point`.
    ///
    /// # Example
    /// ```
    /// let s = ttas::sensors::LoadImuSpec::<f64>::typical(nalgebra::Vector3::zeros());
    /// assert!((s.heading.sigma() - 0.3_f64.to_radians()).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn typical(point: Vector3<T>) -> Self {
        let deg = core::f64::consts::PI / 180.0;
        let spec = |sigma: f64, bias: f64| {
            ChannelSpec::new(lit::<T>(sigma), lit::<T>(bias), T::zero())
                .unwrap_or_else(|_| ChannelSpec::perfect())
        };
        // ARW 0.1 °/√h = 0.1/60 °/√s; white at 100 Hz behind a 50 Hz filter: σ = N √50.
        let sqrt_50 = 7.071_067_811_865_475; // √50, written out for no_std
        let gyro_sigma = 0.1 / 60.0 * deg * sqrt_50;
        let gyro_bias = 10.0 * deg / 3600.0;
        // VRW 0.02 m/s/√h = 0.02/60 m/s²/√Hz.
        let acc_sigma = 0.02 / 60.0 * sqrt_50;
        let acc_bias = 3e-3;
        Self {
            gyro: [
                spec(gyro_sigma, gyro_bias),
                spec(gyro_sigma, -0.8 * gyro_bias),
                spec(gyro_sigma, 0.6 * gyro_bias),
            ],
            accelerometer: [
                spec(acc_sigma, acc_bias),
                spec(acc_sigma, -0.7 * acc_bias),
                spec(acc_sigma, 0.5 * acc_bias),
            ],
            heading: spec(0.3 * deg, 0.0),
            point,
        }
    }
}

/// The load-mounted IMU (module docs: [`crate::sensors::imu`]).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use ttas::sensors::{LoadImu, LoadImuSpec, LoadTruth, Timing};
/// let t = Timing::every_call();
/// let mut imu = LoadImu::new(LoadImuSpec::perfect(), t, t, 0).unwrap();
/// let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4_f64);
/// let out = imu.sample(0.0, &LoadTruth::still(yawed, 9.81));
/// assert_eq!(out.imu.unwrap().specific_force, Vector3::new(0.0, 0.0, 9.81));
/// assert!((out.heading.unwrap().yaw - 0.4).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LoadImu<T: Scalar> {
    spec: LoadImuSpec<T>,
    gyro: Sensor<T, 3>,
    accelerometer: Sensor<T, 3>,
    heading: Sensor<T, 1>,
    outages: Option<HeadingOutages<T>>,
    outage_seed: u64,
    outage_noise: NoiseSource,
    /// The outage model's state (true: the reference is up).
    up: bool,
    /// Time of the outage model's last step.
    last_heading_t: Option<T>,
    /// The explicit availability input.
    forced_available: bool,
    latest_imu: Option<ImuReading<T>>,
    latest_heading: Option<HeadingReading<T>>,
}

impl<T: Scalar> LoadImu<T> {
    /// An IMU with error models `spec`, the gyro/accelerometer clock `imu_timing`, the
    /// heading reference's clock `heading_timing` and noise seed `seed` (the gyro,
    /// accelerometer, heading and outage streams are `NoiseSource::new(seed).fork(i)`,
    /// `i = 0..3`, as in [`crate::sensors::SensorSuite::typical`]). No outages.
    ///
    /// # Errors
    /// [`ParamError`] for a non-finite mounting point or a latency over
    /// [`crate::sensors::LATENCY_CAPACITY`] samples.
    pub fn new(
        spec: LoadImuSpec<T>,
        imu_timing: Timing<T>,
        heading_timing: Timing<T>,
        seed: u64,
    ) -> Result<Self, ParamError> {
        for (x, name) in spec
            .point
            .iter()
            .zip(["imu.point.x", "imu.point.y", "imu.point.z"])
        {
            check::finite(name, *x)?;
        }
        let root = NoiseSource::new(seed);
        let s = |i: u64| root.fork(i).next_u64();
        Ok(Self {
            spec,
            gyro: Sensor::new(spec.gyro, imu_timing, s(0))?,
            accelerometer: Sensor::new(spec.accelerometer, imu_timing, s(1))?,
            heading: Sensor::new([spec.heading], heading_timing, s(2))?,
            outages: None,
            outage_seed: s(3),
            outage_noise: NoiseSource::new(s(3)),
            up: true,
            last_heading_t: None,
            forced_available: true,
            latest_imu: None,
            latest_heading: None,
        })
    }

    /// A tactical-grade MEMS IMU with a GNSS compass, mounted at `point` on the load, noise
    /// streams from `seed`:
    ///
    /// | channel | rate | latency | noise | bias | basis |
    /// |---|---|---|---|---|---|
    /// | gyro | 100 Hz | 1 sample | ARW 0.1 °/√h: σ = 0.0118 °/s white (density over a 50 Hz filter) | +10, −8, +6 °/h | tactical-grade MEMS class (ARW 0.05–0.15 °/√h, in-run bias instability 0.5–1 °/h, e.g. the ADIS16495 / HG4930 class); the bias is the turn-on residual after calibration, an order above the in-run instability (assumption) |
    /// | accelerometer | 100 Hz | 1 sample | VRW 0.02 m/s/√h: σ = 2.4 mm/s² | +3.0, −2.1, +1.5 mm/s² | the same class (VRW 0.01–0.03 m/s/√h, bias 0.1–0.3 mg residual) |
    /// | heading | 10 Hz | 1 sample (0.1 s) | 0.3° | 0 | a dual-antenna GNSS compass on a ~1 m baseline (0.2–0.5° rms class); a magnetometer near steel is worse (1–2°) (assumption) |
    ///
    /// Figures are those of the device class as stated, not of one re-checked data sheet.
    /// Bias instability (a slow random walk of the bias) is not modelled: the bias is constant.
    ///
    /// # Example
    /// ```
    /// let imu = ttas::sensors::LoadImu::<f64>::typical(nalgebra::Vector3::zeros(), 7);
    /// assert_eq!(imu.imu_timing().rate_hz(), Some(100.0));
    /// assert_eq!(imu.heading_timing().rate_hz(), Some(10.0));
    /// ```
    #[must_use]
    pub fn typical(point: Vector3<T>, seed: u64) -> Self {
        let timing = |rate: f64| Timing::new(lit::<T>(rate), 1).unwrap_or(Timing::every_call());
        let point = if point.iter().all(|x| x.is_finite()) {
            point
        } else {
            Vector3::zeros()
        };
        match Self::new(
            LoadImuSpec::typical(point),
            timing(100.0),
            timing(10.0),
            seed,
        ) {
            Ok(s) => s,
            Err(_) => unreachable!("the typical figures are valid"),
        }
    }

    /// The same IMU with the seeded heading outage model `outages` (`None`: none); restarted.
    #[must_use]
    pub fn with_heading_outages(mut self, outages: Option<HeadingOutages<T>>) -> Self {
        self.outages = outages;
        self.reset();
        self
    }

    /// The explicit availability of the heading reference (`false`: no heading output until
    /// it is set back; the outage model, if any, runs on beneath it).
    pub fn set_heading_available(&mut self, available: bool) {
        self.forced_available = available;
    }

    /// Whether the heading reference is available now (the input and the outage model).
    #[must_use]
    pub fn heading_available(&self) -> bool {
        self.forced_available && self.up
    }

    /// Error models and mounting point.
    #[must_use]
    pub fn spec(&self) -> &LoadImuSpec<T> {
        &self.spec
    }

    /// The gyro/accelerometer clock.
    #[must_use]
    pub fn imu_timing(&self) -> &Timing<T> {
        self.gyro.timing()
    }

    /// The heading reference's clock.
    #[must_use]
    pub fn heading_timing(&self) -> &Timing<T> {
        self.heading.timing()
    }

    /// The outage model, if any.
    #[must_use]
    pub fn outages(&self) -> Option<&HeadingOutages<T>> {
        self.outages.as_ref()
    }

    /// The values measured before the channel errors: `(ω, f at the mounting point, yaw)`.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use nalgebra::{UnitQuaternion, Vector3};
    /// let imu = LoadImu::<f64>::typical(Vector3::zeros(), 1);
    /// let (w, f, yaw) = imu.truth(&LoadTruth::still(UnitQuaternion::identity(), 9.81));
    /// assert_eq!((w, f.z, yaw), (Vector3::zeros(), 9.81, 0.0));
    /// ```
    #[must_use]
    pub fn truth(&self, truth: &LoadTruth<T>) -> (Vector3<T>, Vector3<T>, T) {
        (
            truth.pose.angular_velocity,
            truth.specific_force(&self.spec.point),
            truth.pose.yaw(),
        )
    }

    /// Samples every channel due at `t` (see [`Sensor::sample`]); the fresh outputs.
    ///
    /// # Example
    /// See [`LoadImu`].
    pub fn sample(&mut self, t: T, truth: &LoadTruth<T>) -> LoadImuOutput<T> {
        let (w, f, yaw) = self.truth(truth);
        let g = self.gyro.sample(t, &[w.x, w.y, w.z]);
        let a = self.accelerometer.sample(t, &[f.x, f.y, f.z]);
        let imu = match (g, a) {
            (Some(g), Some(a)) => {
                let [wx, wy, wz] = g.values;
                let [fx, fy, fz] = a.values;
                Some(ImuReading {
                    t: g.t,
                    angular_rate: Vector3::new(wx, wy, wz),
                    specific_force: Vector3::new(fx, fy, fz),
                    valid: g.valid && a.valid,
                })
            }
            _ => None,
        };
        if imu.is_some() {
            self.latest_imu = imu;
        }
        let heading = self.heading.sample(t, &[yaw]).and_then(|h| {
            self.step_outage(h.t);
            let yaw = wrap_pi(h.values[0]);
            let out = HeadingReading {
                t: h.t,
                yaw,
                valid: h.valid && yaw.is_finite(),
            };
            self.heading_available().then_some(out)
        });
        if heading.is_some() {
            self.latest_heading = heading;
        }
        LoadImuOutput { imu, heading }
    }

    /// Steps the outage model to time `t`.
    fn step_outage(&mut self, t: T) {
        let Some(o) = self.outages else {
            return;
        };
        let dt = self.last_heading_t.map_or(T::zero(), |t0| t - t0);
        self.last_heading_t = Some(t);
        let mean = if self.up { o.mean_up } else { o.mean_down };
        let x = crate::scalar::to_f64(dt / mean);
        let p = if x > 0.0 && x.is_finite() {
            1.0 - crate::sensors::exp_neg(x)
        } else {
            0.0
        };
        if self.outage_noise.uniform() < p {
            self.up = !self.up;
        }
    }

    /// The last gyro/accelerometer output (held between samples).
    #[must_use]
    pub fn latest_imu(&self) -> Option<ImuReading<T>> {
        self.latest_imu
    }

    /// The last heading output (held through an outage: its `t` says how old it is).
    #[must_use]
    pub fn latest_heading(&self) -> Option<HeadingReading<T>> {
        self.latest_heading
    }

    /// Restarts clocks, rings, noise streams and the outage model (the explicit availability
    /// is kept).
    pub fn reset(&mut self) {
        self.gyro.reset();
        self.accelerometer.reset();
        self.heading.reset();
        self.outage_noise = NoiseSource::new(self.outage_seed);
        self.up = true;
        self.last_heading_t = None;
        self.latest_imu = None;
        self.latest_heading = None;
    }
}

/// `x` wrapped into `(−π, π]` (non-finite `x` returned as it is).
pub(crate) fn wrap_pi<T: Scalar>(x: T) -> T {
    if !x.is_finite() {
        return x;
    }
    let pi = T::pi();
    let two_pi = pi + pi;
    let mut y = x - two_pi * ((x + pi) / two_pi).floor();
    // y ∈ [−π, π): move −π to π.
    if y <= -pi {
        y += two_pi;
    }
    if y > pi {
        y -= two_pi;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(xs: &[f64]) -> (f64, f64) {
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
        (m, v)
    }

    /// Each channel against its statistics over 20 000 seeded samples of a still, yawed,
    /// tilted load: mean = truth + bias within 5 standard errors (σ/√N), variance within 5 %
    /// of σ² (the sample variance's relative standard deviation is √(2/N) = 1 %).
    #[test]
    fn channels_match_their_statistics() {
        let q = UnitQuaternion::from_euler_angles(0.05, -0.03, 1.0);
        let truth = LoadTruth::still(q, 9.81);
        let mut imu = LoadImu::<f64>::typical(Vector3::zeros(), 11);
        let (w0, f0, yaw0) = imu.truth(&truth);
        let spec = *imu.spec();
        let n = 20_000;
        let mut g = [vec![], vec![], vec![]];
        let mut a = [vec![], vec![], vec![]];
        let mut h = vec![];
        for k in 0..n * 10 {
            let out = imu.sample(k as f64 * 0.01, &truth);
            if let Some(r) = out.imu.filter(|_| g[0].len() < n) {
                for i in 0..3 {
                    g[i].push(r.angular_rate[i]);
                    a[i].push(r.specific_force[i]);
                }
            }
            if let Some(r) = out.heading {
                h.push(r.yaw);
            }
            if h.len() >= n {
                break;
            }
        }
        let check = |xs: &[f64], truth: f64, c: &ChannelSpec<f64>, what: &str| {
            let (m, v) = stats(xs);
            let se = c.sigma() / (xs.len() as f64).sqrt();
            assert!((m - truth - c.bias()).abs() < 5.0 * se, "{what}: mean {m}");
            let r = v / (c.sigma() * c.sigma());
            assert!((r - 1.0).abs() < 0.05, "{what}: variance ratio {r}");
        };
        for i in 0..3 {
            check(&g[i], w0[i], &spec.gyro[i], "gyro");
            check(&a[i], f0[i], &spec.accelerometer[i], "accelerometer");
        }
        check(&h, yaw0, &spec.heading, "heading");
    }

    /// Independent check of the sign: a still load reads `+g` along the body axis that is up;
    /// a load pitched by 90° about y (body x pointing down) reads `f_x = −g`, whatever its
    /// lever arm.
    #[test]
    fn still_load_specific_force_is_up() {
        let g = 9.81;
        let pitched =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), core::f64::consts::FRAC_PI_2);
        // R e_x = −z0: the body x axis points down, so up is −x_b.
        let f = LoadTruth::still(pitched, g).specific_force(&Vector3::new(0.3, 0.2, 0.1));
        assert!((f - Vector3::new(-g, 0.0, 0.0)).norm() < 1e-12, "{f}");
        // A spinning load adds the centripetal term at its lever arm: ω × (ω × r) = −ω² r⊥.
        let mut t = LoadTruth::still(UnitQuaternion::identity(), g);
        t.pose.angular_velocity = Vector3::new(0.0, 0.0, 2.0);
        let f = t.specific_force(&Vector3::new(0.5, 0.0, 0.0));
        assert!((f - Vector3::new(-2.0, 0.0, g)).norm() < 1e-12, "{f}");
    }

    /// The heading wraps into (−π, π] after its errors, and drops out under the input and
    /// the outage model (the long-run availability within 3 % of T_up/(T_up + T_down)).
    #[test]
    fn heading_wraps_and_drops_out() {
        let mut imu = LoadImu::<f64>::typical(Vector3::zeros(), 3);
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::PI);
        let truth = LoadTruth::still(q, 9.81);
        let mut got = 0;
        for k in 0..1000 {
            if let Some(h) = imu.sample(k as f64 * 0.01, &truth).heading {
                assert!(h.yaw > -core::f64::consts::PI && h.yaw <= core::f64::consts::PI);
                got += 1;
            }
        }
        assert!(got >= 98);
        imu.set_heading_available(false);
        assert!((1000..1100).all(|k| imu.sample(k as f64 * 0.01, &truth).heading.is_none()));
        imu.set_heading_available(true);
        let o = HeadingOutages::new(2.0, 0.5).unwrap();
        let mut imu = imu.with_heading_outages(Some(o));
        let (mut up, mut total) = (0, 0);
        for k in 0..40_000 {
            let t = k as f64 * 0.1; // one heading sample per call, 4000 s
            let before = imu.heading.latest().map(|h| h.t);
            let out = imu.sample(t, &truth);
            if imu.heading.latest().map(|h| h.t) != before {
                total += 1;
                up += usize::from(out.heading.is_some());
            }
        }
        let frac = up as f64 / total as f64;
        assert!((frac - 0.8).abs() < 0.03, "availability {frac}");
    }

    /// In the suite: no IMU (the default) samples as before; a fitted IMU leaves every other
    /// sensor's readings bit for bit as they were (its streams are its own) and reports its
    /// outputs only when given the load's truth.
    #[test]
    fn suite_with_and_without_the_imu() {
        use crate::sensors::{SensorSuite, Truth};
        let truth = Truth::at_rest(1.2, 245.0);
        let load = LoadTruth::still(UnitQuaternion::identity(), 9.81);
        let imu = LoadImu::<f64>::typical(Vector3::zeros(), 5);
        let mut plain = SensorSuite::<f64>::typical(2);
        let mut fitted = SensorSuite::<f64>::typical(2).with_load_imu(Some(imu));
        assert_eq!(SensorSuite::<f64>::typical(2).with_load_imu(None), plain);
        let (mut imu_n, mut heading_n) = (0, 0);
        for k in 0..200 {
            let t = k as f64 * 0.005;
            let a = plain.sample(t, &truth);
            let b = fitted.sample_with_load(t, &truth, Some(&load));
            let (Some(a), Some(b)) = (a, b) else {
                assert_eq!(
                    a.is_none(),
                    b.is_none_or(|b| !b.fresh.mru && !b.fresh.encoders)
                );
                continue;
            };
            assert_eq!(
                (a.mru, a.encoders, a.load_cells, a.rope_angle),
                (b.mru, b.encoders, b.load_cells, b.rope_angle)
            );
            assert!(a.load_imu.is_none() && a.heading.is_none() && !a.fresh.load_imu);
            imu_n += usize::from(b.fresh.load_imu);
            heading_n += usize::from(b.fresh.heading);
        }
        assert_eq!((imu_n, heading_n), (99, 9)); // 1 s at 100 Hz and 10 Hz, one sample late
                                                 // Without the load's truth the IMU is not sampled.
        let r = fitted.sample_with_load(1.0, &truth, None).unwrap();
        assert!(!r.fresh.load_imu && !r.fresh.heading);
    }

    #[test]
    fn wrap_is_exact_at_the_bounds() {
        let pi = core::f64::consts::PI;
        assert_eq!(wrap_pi(pi).to_bits(), pi.to_bits());
        assert_eq!(wrap_pi(-pi).to_bits(), pi.to_bits());
        assert!((wrap_pi(3.0 * pi + 0.1) - (-pi + 0.1)).abs() < 1e-12);
        assert!(wrap_pi(f64::NAN).is_nan());
    }
}
