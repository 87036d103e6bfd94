//! The rigid load's attitude and angular velocity from a load-mounted IMU
//! ([`crate::sensors::LoadImu`]) and the three tagline encoders: a multiplicative
//! (error-state) extended Kalman filter on the unit quaternion with the gyro bias.
//!
//! **State.** The nominal attitude `q̂` (body → inertial, `R̂ = R(q̂)`) and gyro bias `b̂`; the
//! error state `δx = [δθ, δb]` (6) with the true attitude `R = R̂ Exp(δθ)` (the error in body
//! axes, Sola's local error) and covariance `P` (6 × 6).
//!
//! **Propagation** with the gyro `ω_m = ω + b + n_g` (`n_g` of density `N_g`, the bias a
//! random walk of density `N_b`) over `Δ` to the gyro sample's time:
//!
//! ```text
//! ω̂ = ω_m − b̂,   q̂ ← q̂ ⊗ Exp(½(ω̂_k−1 + ω̂_k) Δ)          (the rate at the step's midpoint)
//! Φ = [[Exp(ω̂Δ)ᵀ, −IΔ], [0, I]],   Q = diag(N_g² Δ I, N_b² Δ I),   P ← Φ P Φᵀ + Q
//! ```
//!
//! Without a gyro (none fused for 0.5 s) the attitude is held and `P` grows by a random walk of
//! density `N_w` ([`LoadAttitudeSettings::with_attitude_walk`]): what the encoders alone can
//! do. A call without a new gyro reading while the gyro is alive propagates nothing.
//!
//! **Updates** (each a Joseph-form update, iterated as a Gauss–Newton step for the heading and
//! the taglines, gated by its Mahalanobis distance `νᵀS⁻¹ν` against the χ² quantile 1 − 10⁻⁴
//! of its dimension; the error injected as `q̂ ← q̂ ⊗ Exp(δθ)`,
//! `b̂ ← b̂ + δb`, and `P ← G P Gᵀ`, `G = diag(I − [δθ/2]×, I)`):
//!
//! ```text
//! accelerometer   f̂ = g R̂ᵀz0 + ω̂ × (ω̂ × r_p)                 H = [[f̂ − ω̂×(ω̂×r_p)]×, 0]
//! heading         ψ̂ = atan2(x_y, x_x),  x = R̂ e_x                H = [∂ψ/∂x · (−R̂ [e_x]×), 0]
//! tagline i       L̂_i = |N_i − H − R̂ (a_i − h)| = |d_i|          H_i = [ûᵢᵀ R̂ [a_i − h]×, 0]
//! ```
//!
//! The accelerometer sees gravity when the load's acceleration is small: its noise is the
//! unit's `σ_a` with an unmodelled dynamic acceleration `σ_dyn` added in quadrature (the
//! pendulum's acceleration, its angular acceleration at the lever arm), and a reading whose
//! magnitude is more than `4 σ_dyn` from `g` is skipped. It fixes the two tilts, never the yaw
//! (`H` annihilates the vertical). The tagline lengths `L_i` are ranges from the exits `N_i`
//! (from the crane kinematics, seen from the jib head D) to the attachment points
//! `r + R a_i`, with the centre of mass `r = H − R h` from the hook `H` on the rope (an input:
//! the hoist length and the rope angles, e.g. [`crate::sensors::RopeAngleSensor`], give
//! `H = D + l u(θ, ψ)`); the hook's error (isotropic, `σ_H`) is common to the three lines, so
//! their noise covariance is `diag(σ_Li²) + σ_H² [ûᵢ·ûⱼ]`. The taglines are assumed taut (a
//! tension-controlled tagline is). With offset attachment points (`a_i ≠ h`) the lengths
//! depend on the yaw: `∂L_i/∂ψ = −ûᵢ·(z0 × R̂ (a_i − h))`, the lever arm's horizontal
//! component across the line; a line that runs along its lever arm, or lever arms at the hook,
//! give no yaw (`docs/sensing.md`, "The load's attitude").
//!
//! **Latency.** Every reading carries the time of its truth. The filter keeps the last
//! [`HISTORY`] attitudes (at its gyro steps) and evaluates each measurement at the attitude of
//! its own time (the nearest earlier one carried by its rate, or the current one carried
//! forward); the correction is applied to the current state (the rotation of the error over
//! the delay, `ω̂ τ`, is neglected: 3 mrad at 0.3 rad/s over 10 ms).
//!
//! **Robustness.** A non-finite, flagged or absurd reading (a rate over 100 rad/s, a specific
//! force over 1000 m/s², a length not positive or over 1e4 m), a degenerate line (an
//! attachment at its exit), a reading older than the history or time going backwards is
//! rejected and flagged; an update whose result is not finite is undone and flagged. The
//! estimate is always finite. When no heading reference has been fused for
//! [`LoadAttitudeSettings::heading_timeout`] the estimate says it is coasting on the gyro and
//! the encoders ([`AttitudeFlags::coasting`]). A valid heading that fails its gate while the
//! filter coasts re-acquires it: the yaw has walked off, so the attitude and its history are
//! turned about the vertical onto the reading, the yaw's variance is reset to its initial σ,
//! and the reading is fused ([`AttitudeFlags::reacquired`]); without it a filter whose yaw
//! had drifted past the gate would never take the heading again.
//!
//! Sources: J. Solà, *Quaternion kinematics for the error-state Kalman filter*, arXiv:1711.02508
//! (2017), §§5–7 (local error, its dynamics, injection and reset); F. L. Markley and
//! J. L. Crassidis, *Fundamentals of Spacecraft Attitude Determination and Control*, Springer
//! 2014, §6.2 (the multiplicative EKF with gyro bias).

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};

use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::{HeadingReading, ImuReading, LoadImuSpec};
use crate::swing::{unwrap_angle, RigidLoad};
use crate::validate::{check, ParamError};

/// Attitudes kept for measurements that arrive late (0.64 s at 100 Hz).
pub const HISTORY: usize = 64;

type M6<T> = SMatrix<T, 6, 6>;

/// Largest accepted gyro rate \[rad/s\], specific force \[m/s²\], line length \[m\].
const MAX_RATE: f64 = 100.0;
const MAX_FORCE: f64 = 1000.0;
const MAX_LENGTH: f64 = 1e4;
/// A gyro reading older than this \[s\] at a call without one: the gyro is taken to be
/// absent and the attitude walks.
const GYRO_TIMEOUT: f64 = 0.5;
/// Largest propagation step \[s\]: a longer gap is propagated as this (and flagged).
const MAX_STEP: f64 = 1.0;
/// χ² quantiles 1 − 10⁻⁴ for 1, 2, 3 degrees of freedom.
const GATE: [f64; 3] = [15.14, 18.42, 21.11];
/// Gauss–Newton iterations of the tagline update (its lengths are far from linear in a yaw
/// error of tens of degrees).
const LINE_ITERATIONS: usize = 12;

/// The filter's noise model and the load's geometry, valid by construction.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::{estimation::LoadAttitudeSettings, payload::Payload, sensors::LoadImuSpec, swing::*};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [2.0, 0.2, 0.2])?);
/// let s = LoadAttitudeSettings::new(&load, &LoadImuSpec::typical(Vector3::zeros()), 100.0, [5e-4; 3])?;
/// assert!(s.clone().with_hook_sigma(-1.0).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadAttitudeSettings<T: Scalar> {
    hook: Vector3<T>,
    /// `a_i − h`.
    arms: [Vector3<T>; 3],
    imu_point: Vector3<T>,
    gravity: T,
    gyro_density: T,
    bias_walk: T,
    accel_var: T,
    dynamic_sigma: T,
    heading_var: T,
    length_var: [T; 3],
    hook_var: T,
    attitude_walk: T,
    heading_timeout: T,
    initial_sigma: [T; 3],
}

impl<T: Scalar> LoadAttitudeSettings<T> {
    /// Settings for `load` (hook, attachments, gravity) carrying the IMU `imu` (mounting point;
    /// each group's largest channel variance; the gyro's density `σ_g/√f_s` at its rate
    /// `imu_rate_hz`) and tagline encoders of standard deviations `length_sigma` \[m\].
    /// Defaults: gyro bias walk 1e-5 rad/s/√s, dynamic acceleration 0.3 m/s², hook σ 5 mm,
    /// attitude walk without a gyro 0.1 rad/√s, heading timeout 1 s, initial σ 0.1 rad on each
    /// tilt and π/2 on the yaw, gyro bias 0.01 rad/s.
    ///
    /// # Errors
    /// [`ParamError`] naming `imu_rate_hz` or `length_sigma`.
    pub fn new(
        load: &RigidLoad<T>,
        imu: &LoadImuSpec<T>,
        imu_rate_hz: T,
        length_sigma: [T; 3],
    ) -> Result<Self, ParamError> {
        let rate = check::positive("imu_rate_hz", imu_rate_hz)?;
        let rate = check::in_range("imu_rate_hz", rate, 0.0, 1e6)?;
        let mut length_var = [T::zero(); 3];
        for (v, s) in length_var.iter_mut().zip(length_sigma) {
            let s = check::positive("length_sigma", s)?;
            *v = check::in_range("length_sigma", s, 0.0, 1e3)?.powi(2);
        }
        let max_var = |c: &[crate::sensors::ChannelSpec<T>]| {
            c.iter().map(|c| c.variance()).fold(T::zero(), T::max)
        };
        let tiny = lit::<T>(1e-12);
        let gyro_var = max_var(&imu.gyro).max(tiny);
        let h = load.hook();
        Ok(Self {
            hook: h,
            arms: load.attachments().map(|a| a - h),
            imu_point: imu.point,
            gravity: load.payload().gravity(),
            gyro_density: (gyro_var / rate).sqrt(),
            bias_walk: lit(1e-5),
            accel_var: max_var(&imu.accelerometer).max(tiny),
            dynamic_sigma: lit(0.3),
            heading_var: imu.heading.variance().max(tiny),
            length_var,
            hook_var: lit(25e-6),
            attitude_walk: lit(0.1),
            heading_timeout: T::one(),
            initial_sigma: [lit(0.1), lit(core::f64::consts::FRAC_PI_2), lit(0.01)],
        })
    }

    /// With the unmodelled acceleration `sigma` \[m/s²\] ∈ `[0, 100]` on the accelerometer.
    ///
    /// # Errors
    /// [`ParamError`] naming `dynamic_sigma`.
    pub fn with_dynamic_sigma(mut self, sigma: T) -> Result<Self, ParamError> {
        self.dynamic_sigma = check::in_range("dynamic_sigma", sigma, 0.0, 100.0)?;
        Ok(self)
    }

    /// With the hook position's standard deviation `sigma` \[m\] ∈ `[0, 100]` (per axis).
    ///
    /// # Errors
    /// [`ParamError`] naming `hook_sigma`.
    pub fn with_hook_sigma(mut self, sigma: T) -> Result<Self, ParamError> {
        self.hook_var = check::in_range("hook_sigma", sigma, 0.0, 100.0)?.powi(2);
        Ok(self)
    }

    /// With the attitude's random-walk density without a gyro `walk` \[rad/√s\] ∈ `(0, 100]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `attitude_walk`.
    pub fn with_attitude_walk(mut self, walk: T) -> Result<Self, ParamError> {
        let w = check::positive("attitude_walk", walk)?;
        self.attitude_walk = check::in_range("attitude_walk", w, 0.0, 100.0)?;
        Ok(self)
    }

    /// With the gyro bias's random-walk density `walk` \[rad/s/√s\] ∈ `[0, 1]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `bias_walk`.
    pub fn with_bias_walk(mut self, walk: T) -> Result<Self, ParamError> {
        self.bias_walk = check::in_range("bias_walk", walk, 0.0, 1.0)?;
        Ok(self)
    }

    /// With the initial standard deviations: each tilt `tilt` \[rad\], the yaw `yaw` \[rad\],
    /// each gyro bias `bias` \[rad/s\], each in `(0, 10]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `initial_tilt_sigma`, `initial_yaw_sigma` or
    /// `initial_bias_sigma`.
    pub fn with_initial_sigma(mut self, tilt: T, yaw: T, bias: T) -> Result<Self, ParamError> {
        let f = |name, x| -> Result<T, ParamError> {
            check::in_range(name, check::positive(name, x)?, 0.0, 10.0)
        };
        self.initial_sigma = [
            f("initial_tilt_sigma", tilt)?,
            f("initial_yaw_sigma", yaw)?,
            f("initial_bias_sigma", bias)?,
        ];
        Ok(self)
    }

    /// With the heading timeout `timeout` \[s\] ∈ `(0, 1e6]` (no heading fused for longer:
    /// coasting).
    ///
    /// # Errors
    /// [`ParamError`] naming `heading_timeout`.
    pub fn with_heading_timeout(mut self, timeout: T) -> Result<Self, ParamError> {
        let t = check::positive("heading_timeout", timeout)?;
        self.heading_timeout = check::in_range("heading_timeout", t, 0.0, 1e6)?;
        Ok(self)
    }

    /// The heading timeout \[s\].
    #[must_use]
    pub fn heading_timeout(&self) -> T {
        self.heading_timeout
    }
}

/// The tagline lengths and the geometry they are measured in, all seen from the jib head D
/// (inertial axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineLengths<T: Scalar> {
    /// Time of the measured truth \[s\].
    pub t: T,
    /// `[L1, L2, L3]` \[m\].
    pub lengths: [T; 3],
    /// `N_i − D` \[m\] (the exits F, N, S; [`crate::crane::CraneView::exits`]).
    pub exits: [Vector3<T>; 3],
    /// The hook `H − D` \[m\].
    pub hook: Vector3<T>,
}

/// One update's readings (each `None` when absent or not new).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadAttitudeInput<T: Scalar> {
    /// Call time \[s\].
    pub t: T,
    /// A new gyro/accelerometer reading.
    pub imu: Option<ImuReading<T>>,
    /// A new heading reading.
    pub heading: Option<HeadingReading<T>>,
    /// New tagline lengths.
    pub lines: Option<LineLengths<T>>,
}

/// What an update did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[allow(clippy::struct_excessive_bools)] // one flag per reading and outcome
pub struct AttitudeFlags {
    /// Propagated with the gyro (else held, or random walk without a gyro).
    pub gyro: bool,
    /// The accelerometer's gravity direction fused.
    pub accelerometer: bool,
    /// The heading fused.
    pub heading: bool,
    /// The tagline lengths fused.
    pub lines: bool,
    /// No heading fused within the heading timeout: coasting on the gyro and the encoders.
    pub coasting: bool,
    /// A reading was rejected (non-finite, flagged, absurd, degenerate, out of time, or
    /// failing its gate) or an update was undone.
    pub rejected: bool,
    /// Coasting, a heading reading failed its gate: the yaw was turned onto it and its
    /// variance reset, and the reading fused (the filter re-acquired the heading).
    pub reacquired: bool,
}

/// The filter's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadAttitudeEstimate<T: Scalar> {
    /// The filter's time \[s\] (the last gyro sample's, or the call's without a gyro).
    pub t: T,
    /// Attitude (body → inertial).
    pub attitude: UnitQuaternion<T>,
    /// Yaw \[rad\] in `(−π, π]` ([`crate::swing::Pose::yaw`]).
    pub yaw: T,
    /// The yaw unwrapped along the run \[rad\].
    pub yaw_unwrapped: T,
    /// Standard deviation of the yaw \[rad\].
    pub yaw_sigma: T,
    /// Standard deviations of the attitude error `δθ` (body axes) \[rad\].
    pub attitude_sigma: Vector3<T>,
    /// Body angular velocity, bias corrected \[rad/s\] (zero without a gyro).
    pub angular_velocity: Vector3<T>,
    /// Gyro bias \[rad/s\].
    pub gyro_bias: Vector3<T>,
    /// Standard deviations of the gyro bias \[rad/s\].
    pub gyro_bias_sigma: Vector3<T>,
    /// Centre of mass seen from D, `H − R̂ h` \[m\], from the last tagline update's hook.
    pub position: Option<Vector3<T>>,
    /// What this update did.
    pub flags: AttitudeFlags,
}

/// The load-attitude filter (module docs: [`crate::estimation::load_attitude`]).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use ttas::{estimation::*, payload::Payload, sensors::*, swing::*};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [2.0, 0.2, 0.2])?);
/// let spec = LoadImuSpec::perfect();
/// let s = LoadAttitudeSettings::new(&load, &spec, 100.0, [5e-4; 3])?;
/// let mut f = LoadAttitudeFilter::new(s, UnitQuaternion::identity());
/// let imu = ImuReading { t: 0.0, angular_rate: Vector3::zeros(),
///     specific_force: Vector3::new(0.0, 0.0, 9.8), valid: true };
/// let heading = HeadingReading { t: 0.0, yaw: 0.3, valid: true };
/// let mut e = f.estimate();
/// for k in 0..50 {
///     let t = k as f64 * 0.01;
///     let input = LoadAttitudeInput { t, imu: Some(ImuReading { t, ..imu }),
///         heading: Some(HeadingReading { t, ..heading }), lines: None };
///     e = f.update(&input);
/// }
/// assert!((e.yaw - 0.3).abs() < 1e-3 && !e.flags.coasting);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadAttitudeFilter<T: Scalar> {
    settings: LoadAttitudeSettings<T>,
    q: UnitQuaternion<T>,
    bias: Vector3<T>,
    p: M6<T>,
    t: Option<T>,
    omega: Vector3<T>,
    /// `(t, q, ω̂)` at the last gyro steps (a ring).
    history: [(T, UnitQuaternion<T>, Vector3<T>); HISTORY],
    hist_len: usize,
    hist_next: usize,
    last_heading: Option<T>,
    /// Stamp of the last gyro reading fused.
    last_gyro: Option<T>,
    yaw_unwrapped: T,
    position: Option<Vector3<T>>,
    flags: AttitudeFlags,
}

impl<T: Scalar> LoadAttitudeFilter<T> {
    /// A filter starting at attitude `attitude` (a non-finite one is replaced by the
    /// identity), gyro bias zero, covariance from the settings' initial σ.
    #[must_use]
    pub fn new(settings: LoadAttitudeSettings<T>, attitude: UnitQuaternion<T>) -> Self {
        let q = if attitude.coords.iter().all(|x| x.is_finite()) {
            attitude
        } else {
            UnitQuaternion::identity()
        };
        let [tilt, yaw, bias] = settings.initial_sigma;
        let mut p = M6::zeros();
        p[(0, 0)] = tilt * tilt;
        p[(1, 1)] = tilt * tilt;
        p[(2, 2)] = yaw * yaw;
        for i in 3..6 {
            p[(i, i)] = bias * bias;
        }
        let mut f = Self {
            settings,
            q,
            bias: Vector3::zeros(),
            p,
            t: None,
            omega: Vector3::zeros(),
            history: [(T::zero(), q, Vector3::zeros()); HISTORY],
            hist_len: 0,
            hist_next: 0,
            last_heading: None,
            last_gyro: None,
            yaw_unwrapped: T::zero(),
            position: None,
            flags: AttitudeFlags::default(),
        };
        f.yaw_unwrapped = yaw_of(&f.q);
        f
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &LoadAttitudeSettings<T> {
        &self.settings
    }

    /// The error-state covariance `P` (`[δθ, δb]`).
    #[must_use]
    pub fn covariance(&self) -> M6<T> {
        self.p
    }

    /// The current estimate (flags of the last update).
    #[must_use]
    pub fn estimate(&self) -> LoadAttitudeEstimate<T> {
        let jy = yaw_jacobian(&self.q);
        let pt = self.p.fixed_view::<3, 3>(0, 0).into_owned();
        let yaw_var = (jy * pt * jy.transpose())[(0, 0)];
        LoadAttitudeEstimate {
            t: self.t.unwrap_or_else(T::zero),
            attitude: self.q,
            yaw: yaw_of(&self.q),
            yaw_unwrapped: self.yaw_unwrapped,
            yaw_sigma: yaw_var.max(T::zero()).sqrt(),
            attitude_sigma: Vector3::new(pt[(0, 0)], pt[(1, 1)], pt[(2, 2)])
                .map(|v| v.max(T::zero()).sqrt()),
            angular_velocity: self.omega,
            gyro_bias: self.bias,
            gyro_bias_sigma: Vector3::new(self.p[(3, 3)], self.p[(4, 4)], self.p[(5, 5)])
                .map(|v| v.max(T::zero()).sqrt()),
            position: self.position,
            flags: self.flags,
        }
    }

    /// Fuses one call's readings (module docs) and returns the estimate. Never fails: a
    /// reading it cannot use is rejected and flagged.
    ///
    /// # Example
    /// See [`LoadAttitudeFilter`].
    pub fn update(&mut self, input: &LoadAttitudeInput<T>) -> LoadAttitudeEstimate<T> {
        let saved = *self;
        self.flags = AttitudeFlags::default();
        self.step(input);
        let finite = self.q.coords.iter().all(|x| x.is_finite())
            && self.bias.iter().all(|x| x.is_finite())
            && self.p.iter().all(|x| x.is_finite())
            && self.omega.iter().all(|x| x.is_finite())
            && self
                .position
                .is_none_or(|r| r.iter().all(|x| x.is_finite()));
        if !finite {
            *self = saved;
            self.flags = AttitudeFlags {
                rejected: true,
                ..AttitudeFlags::default()
            };
        }
        let yaw = yaw_of(&self.q);
        self.yaw_unwrapped = unwrap_angle(self.yaw_unwrapped, yaw);
        if !self.yaw_unwrapped.is_finite() {
            self.yaw_unwrapped = yaw;
        }
        let now = self.t.unwrap_or(input.t);
        self.flags.coasting = match self.last_heading {
            Some(th) => !(now - th <= self.settings.heading_timeout),
            None => true,
        };
        self.estimate()
    }

    fn step(&mut self, input: &LoadAttitudeInput<T>) {
        if !input.t.is_finite() {
            self.flags.rejected = true;
            return;
        }
        let imu = input.imu.filter(|r| {
            let ok = r.valid
                && r.t.is_finite()
                && r.angular_rate.iter().all(|x| finite_within(*x, MAX_RATE))
                && r.specific_force
                    .iter()
                    .all(|x| finite_within(*x, MAX_FORCE));
            self.flags.rejected |= !ok;
            ok
        });
        let mut fresh_imu = None;
        match imu {
            Some(r) => {
                let rate = r.angular_rate - self.bias;
                match self.t {
                    None => {
                        self.t = Some(r.t);
                        self.omega = rate;
                        self.last_gyro = Some(r.t);
                        fresh_imu = Some(r);
                    }
                    Some(t0) => {
                        let dt = r.t - t0;
                        if dt > T::zero() {
                            let max = lit::<T>(MAX_STEP);
                            if dt > max {
                                self.flags.rejected = true;
                            }
                            // The rate at the step's midpoint (trapezoid): the end's rate alone
                            // lags the attitude by ω̇Δ/2 per step.
                            let mid = (rate + self.omega) * lit::<T>(0.5);
                            self.propagate(mid, dt.min(max), true);
                            self.t = Some(r.t);
                            self.last_gyro = Some(r.t);
                            self.omega = rate;
                            self.flags.gyro = true;
                            fresh_imu = Some(r);
                        } else if dt < T::zero() {
                            let alive = self
                                .last_gyro
                                .is_some_and(|tg| r.t - tg <= lit::<T>(GYRO_TIMEOUT));
                            if alive {
                                self.flags.rejected = true;
                            } else {
                                // The gyro starts (or returns) behind a walked attitude: its
                                // timeline restarts at its stamp (P already grew over it).
                                self.t = Some(r.t);
                                self.omega = rate;
                                self.last_gyro = Some(r.t);
                                self.hist_len = 0;
                                fresh_imu = Some(r);
                            }
                        }
                    }
                }
            }
            None => {
                // A gyro fused within GYRO_TIMEOUT: nothing new this call. Otherwise (no gyro,
                // or it stopped, or its reading was rejected for that long) hold the attitude
                // and grow P by the walk, at the call's time.
                let recent = self
                    .last_gyro
                    .is_some_and(|tg| input.t - tg <= lit::<T>(GYRO_TIMEOUT));
                match self.t {
                    None => self.t = Some(input.t),
                    Some(_) if recent => {}
                    Some(t0) => {
                        let dt = input.t - t0;
                        if dt > T::zero() {
                            self.propagate(Vector3::zeros(), dt.min(lit(MAX_STEP)), false);
                            self.t = Some(input.t);
                            self.omega = Vector3::zeros();
                        } else if dt < T::zero() && input.imu.is_none() {
                            self.flags.rejected = true;
                        }
                    }
                }
            }
        }
        if let Some(t) = self.t {
            self.push_history(t);
        }
        if let Some(r) = fresh_imu {
            self.flags.accelerometer = self.accelerometer(&r);
        }
        if let Some(h) = input.heading {
            let used = self.heading(&h);
            self.flags.heading = used;
            self.flags.rejected |= !used;
        }
        if let Some(l) = input.lines {
            let used = self.lines(&l);
            self.flags.lines = used;
            self.flags.rejected |= !used;
        }
        if let Some(t) = self.t {
            // The history's newest entry carries the corrected attitude.
            let last = (self.hist_next + HISTORY - 1) % HISTORY;
            self.history[last] = (t, self.q, self.omega);
        }
    }

    fn propagate(&mut self, rate: Vector3<T>, dt: T, gyro: bool) {
        let rot = UnitQuaternion::from_scaled_axis(rate * dt);
        self.q = renormalised(self.q * rot);
        let mut phi = M6::identity();
        phi.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&rot.to_rotation_matrix().into_inner().transpose());
        let s = &self.settings;
        let mut q = M6::zeros();
        if gyro {
            phi.fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(-Matrix3::identity() * dt));
            let qt = s.gyro_density * s.gyro_density * dt;
            let qb = s.bias_walk * s.bias_walk * dt;
            for i in 0..3 {
                q[(i, i)] = qt;
                q[(i + 3, i + 3)] = qb;
            }
        } else {
            let qt = s.attitude_walk * s.attitude_walk * dt;
            for i in 0..3 {
                q[(i, i)] = qt;
            }
        }
        self.p = phi * self.p * phi.transpose() + q;
        self.symmetrise();
    }

    fn push_history(&mut self, t: T) {
        let newest = (self.hist_next + HISTORY - 1) % HISTORY;
        if self.hist_len > 0 && self.history[newest].0 == t {
            self.history[newest] = (t, self.q, self.omega);
            return;
        }
        self.history[self.hist_next] = (t, self.q, self.omega);
        self.hist_next = (self.hist_next + 1) % HISTORY;
        self.hist_len = (self.hist_len + 1).min(HISTORY);
    }

    /// The attitude at time `tm` (module docs, latency), `None` when older than the history
    /// or more than one step ahead of the filter.
    fn attitude_at(&self, tm: T) -> Option<UnitQuaternion<T>> {
        let t = self.t?;
        if !tm.is_finite() {
            return None;
        }
        if tm >= t {
            let ahead = tm - t;
            return (ahead <= lit(MAX_STEP)).then(|| {
                renormalised(self.q * UnitQuaternion::from_scaled_axis(self.omega * ahead))
            });
        }
        for k in 0..self.hist_len {
            let i = (self.hist_next + HISTORY - 1 - k) % HISTORY;
            let (tk, qk, wk) = self.history[i];
            if tk <= tm {
                return Some(renormalised(
                    qk * UnitQuaternion::from_scaled_axis(wk * (tm - tk)),
                ));
            }
        }
        None
    }

    fn accelerometer(&mut self, r: &ImuReading<T>) -> bool {
        let s = self.settings;
        let f = r.specific_force;
        let g = s.gravity;
        let w = self.omega;
        let centripetal = w.cross(&w.cross(&s.imu_point));
        let dyn_sigma = s.dynamic_sigma;
        let lim = lit::<T>(4.0) * dyn_sigma + lit::<T>(4.0) * s.accel_var.sqrt();
        if !((f.norm() - g).abs() <= lim) {
            return false;
        }
        let r = Matrix3::identity() * (s.accel_var + dyn_sigma * dyn_sigma);
        let q = self.q;
        let ok = self.correct::<3, _>(1, GATE[2], |dtheta| {
            let qj = q * UnitQuaternion::from_scaled_axis(*dtheta);
            let grav = qj.inverse() * (Vector3::z() * g);
            let mut h = SMatrix::<T, 3, 6>::zeros();
            h.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&grav));
            Some((f - (grav + centripetal), h, r))
        });
        self.flags.rejected |= !ok;
        ok
    }

    fn heading(&mut self, hd: &HeadingReading<T>) -> bool {
        if !(hd.valid && hd.yaw.is_finite() && hd.t.is_finite()) {
            return false;
        }
        let Some(qm) = self.attitude_at(hd.t) else {
            return false;
        };
        if self.fuse_heading(&qm, hd) {
            self.last_heading = Some(self.t.unwrap_or(hd.t).max(hd.t));
            return true;
        }
        // Re-acquisition: coasting (no heading fused within the timeout) and a valid reading
        // failing its gate, the yaw has walked off: the attitude (and its history) is turned
        // about the vertical onto the reading, the yaw's variance reset to its initial σ
        // (cross terms zeroed), and the reading fused again.
        let coasting = self
            .last_heading
            .is_some_and(|th| !(hd.t - th <= self.settings.heading_timeout));
        if !coasting {
            return false;
        }
        let e = crate::sensors::imu::wrap_pi(hd.yaw - yaw_of(&qm));
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), e);
        let saved = (self.q, self.p, self.history);
        self.q = renormalised(turn * self.q);
        for h in &mut self.history {
            h.1 = renormalised(turn * h.1);
        }
        let yaw0 = self.settings.initial_sigma[1];
        for i in 0..6 {
            self.p[(2, i)] = T::zero();
            self.p[(i, 2)] = T::zero();
        }
        self.p[(2, 2)] = yaw0 * yaw0;
        let Some(qm) = self.attitude_at(hd.t) else {
            (self.q, self.p, self.history) = saved;
            return false;
        };
        let ok = self.fuse_heading(&qm, hd);
        if ok {
            self.last_heading = Some(self.t.unwrap_or(hd.t).max(hd.t));
            self.flags.reacquired = true;
        } else {
            (self.q, self.p, self.history) = saved;
        }
        ok
    }

    /// The heading's update at the attitude `qm` of its time (gated).
    fn fuse_heading(&mut self, qm: &UnitQuaternion<T>, hd: &HeadingReading<T>) -> bool {
        let r = SMatrix::<T, 1, 1>::new(self.settings.heading_var);
        self.correct::<1, _>(2, GATE[0], |dtheta| {
            let qj = qm * UnitQuaternion::from_scaled_axis(*dtheta);
            let innov = crate::sensors::imu::wrap_pi(hd.yaw - yaw_of(&qj));
            let mut h = SMatrix::<T, 1, 6>::zeros();
            h.fixed_view_mut::<1, 3>(0, 0).copy_from(&yaw_jacobian(&qj));
            Some((SVector::<T, 1>::new(innov), h, r))
        })
    }

    fn lines(&mut self, l: &LineLengths<T>) -> bool {
        let s = self.settings;
        let geometry_ok = l
            .lengths
            .iter()
            .all(|x| *x > T::zero() && finite_within(*x, MAX_LENGTH))
            && l.exits
                .iter()
                .all(|e| e.iter().all(|x| finite_within(*x, MAX_LENGTH)))
            && l.hook.iter().all(|x| finite_within(*x, MAX_LENGTH))
            && l.t.is_finite();
        if !geometry_ok {
            return false;
        }
        let Some(qm) = self.attitude_at(l.t) else {
            return false;
        };
        let tiny = lit::<T>(1e-6);
        let ok = self.correct::<3, _>(LINE_ITERATIONS, GATE[2], |dtheta| {
            let rot = (qm * UnitQuaternion::from_scaled_axis(*dtheta))
                .to_rotation_matrix()
                .into_inner();
            let mut innov = SVector::<T, 3>::zeros();
            let mut h = SMatrix::<T, 3, 6>::zeros();
            let mut u = [Vector3::zeros(); 3];
            for i in 0..3 {
                let d = l.exits[i] - l.hook - rot * s.arms[i];
                let n = d.norm();
                if !(n > tiny) {
                    return None;
                }
                u[i] = d / n;
                innov[i] = l.lengths[i] - n;
                let row = u[i].transpose() * rot * skew(&s.arms[i]);
                h.fixed_view_mut::<1, 3>(i, 0).copy_from(&row);
            }
            let mut r = Matrix3::zeros();
            for i in 0..3 {
                for j in 0..3 {
                    r[(i, j)] = s.hook_var * u[i].dot(&u[j]);
                }
                r[(i, i)] += s.length_var[i];
            }
            Some((innov, h, r))
        });
        if ok {
            self.position = Some(l.hook - self.q * s.hook);
        }
        ok
    }

    /// One iterated (Gauss–Newton) Joseph-form update with gating and the error's injection
    /// and reset: `measure(δθ_j)` gives the innovation `z − h(x_j)`, `H_j` and `R` at the
    /// iterate `q̂ ⊗ Exp(δθ_j)`; `δ_{j+1} = K_j (ν_j + H_j δ_j)` (Bell and Cathey's iterated
    /// EKF), at most `iterations` times (until a step moves `δ` by less than 1e-9); the gate on `ν + H δ` at the last iterate.
    fn correct<const M: usize, F>(&mut self, iterations: usize, gate: f64, measure: F) -> bool
    where
        F: Fn(&Vector3<T>) -> Option<(SVector<T, M>, SMatrix<T, M, 6>, SMatrix<T, M, M>)>,
    {
        let mut dx = SVector::<T, 6>::zeros();
        let mut last = None;
        for _ in 0..iterations.max(1) {
            let dtheta = Vector3::new(dx[0], dx[1], dx[2]);
            let Some((innov, h, r)) = measure(&dtheta) else {
                return false;
            };
            if !(innov.iter().all(|x| x.is_finite()) && h.iter().all(|x| x.is_finite())) {
                return false;
            }
            let ph = self.p * h.transpose();
            let s = h * ph + r;
            let Some(chol) = s.cholesky() else {
                return false;
            };
            let nu = innov + h * dx;
            // K = P Hᵀ S⁻¹ (S symmetric: Kᵀ = S⁻¹ H P).
            let k = chol.solve(&ph.transpose()).transpose();
            let d2 = to_f64(nu.dot(&chol.solve(&nu)));
            let next = k * nu;
            let moved = to_f64((next - dx).norm());
            dx = next;
            last = Some((k, h, r, d2));
            if !(moved > 1e-9) {
                break;
            }
        }
        let Some((k, h, r, d2)) = last else {
            return false;
        };
        if !(d2 <= gate) {
            return false;
        }
        let ikh = M6::identity() - k * h;
        self.p = ikh * self.p * ikh.transpose() + k * r * k.transpose();
        let dtheta = Vector3::new(dx[0], dx[1], dx[2]);
        self.q = renormalised(self.q * UnitQuaternion::from_scaled_axis(dtheta));
        self.bias += Vector3::new(dx[3], dx[4], dx[5]);
        let mut g = M6::identity();
        g.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() - skew(&(dtheta * lit::<T>(0.5)))));
        self.p = g * self.p * g.transpose();
        self.symmetrise();
        true
    }

    fn symmetrise(&mut self) {
        self.p = (self.p + self.p.transpose()) * lit::<T>(0.5);
    }
}

/// `[v]×`, the cross-product matrix (`[v]× w = v × w`).
fn skew<T: Scalar>(v: &Vector3<T>) -> Matrix3<T> {
    Matrix3::new(
        T::zero(),
        -v.z,
        v.y,
        v.z,
        T::zero(),
        -v.x,
        -v.y,
        v.x,
        T::zero(),
    )
}

fn finite_within<T: Scalar>(x: T, max: f64) -> bool {
    x.is_finite() && to_f64(x).abs() <= max
}

fn renormalised<T: Scalar>(q: UnitQuaternion<T>) -> UnitQuaternion<T> {
    UnitQuaternion::new_normalize(q.into_inner())
}

/// The yaw of attitude `q` (as [`crate::swing::Pose::yaw`]).
fn yaw_of<T: Scalar>(q: &UnitQuaternion<T>) -> T {
    let x = q * Vector3::x();
    if x.x * x.x + x.y * x.y > T::zero() {
        x.y.atan2(x.x)
    } else {
        T::zero()
    }
}

/// `∂ψ/∂δθ` for `R = R(q) Exp(δθ)`: `∂ψ/∂x · (−R [e_x]×)`, `∂ψ/∂x = [−x_y, x_x, 0]/(x_x² + x_y²)`.
fn yaw_jacobian<T: Scalar>(q: &UnitQuaternion<T>) -> SMatrix<T, 1, 3> {
    let rot = q.to_rotation_matrix().into_inner();
    let x = rot * Vector3::x();
    let h2 = x.x * x.x + x.y * x.y;
    if !(h2 > lit::<T>(1e-12)) {
        return SMatrix::<T, 1, 3>::zeros();
    }
    let dpsi = SMatrix::<T, 1, 3>::new(-x.y / h2, x.x / h2, T::zero());
    -(dpsi * rot * skew(&Vector3::x()))
}

/// The line-length Jacobian with respect to the attitude error, `∂L_i/∂δθ = ûᵢᵀ R [a_i − h]×`
/// (rows: taglines 1–3), and its yaw column in inertial terms `∂L_i/∂ψ = −ûᵢ·(z0 × R(a_i − h))`
/// (a yaw about the inertial vertical), for the load `load` at attitude `attitude` with the
/// hook at `hook` and the exits at `exits` (all seen from D). `None` for a line of zero length.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use ttas::{estimation::line_length_jacobian, payload::Payload, swing::*};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [2.0, 0.2, 0.2])?)
///     .with_attachments([Vector3::new(1.0, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0), Vector3::zeros()])?;
/// let exits = [Vector3::new(1.0, 2.0, -1.0), Vector3::new(-1.0, 2.0, -1.0), Vector3::new(0.0, 2.0, -1.0)];
/// let (_, dyaw) = line_length_jacobian(&load, &UnitQuaternion::identity(), &Vector3::new(0.0, 0.0, -1.0), &exits).unwrap();
/// // Lines across their lever arms (pulling along y, arms along x): the first two see the yaw.
/// assert!((dyaw[0] + 1.0).abs() < 1e-12 && (dyaw[1] - 1.0).abs() < 1e-12 && dyaw[2] == 0.0);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[must_use]
pub fn line_length_jacobian<T: Scalar>(
    load: &RigidLoad<T>,
    attitude: &UnitQuaternion<T>,
    hook: &Vector3<T>,
    exits: &[Vector3<T>; 3],
) -> Option<(Matrix3<T>, Vector3<T>)> {
    let rot = attitude.to_rotation_matrix().into_inner();
    let h = load.hook();
    let mut j = Matrix3::zeros();
    let mut dyaw = Vector3::zeros();
    for (i, a) in load.attachments().iter().enumerate() {
        let arm = a - h;
        let d = exits[i] - hook - rot * arm;
        let n = d.norm();
        if !(n > T::zero()) {
            return None;
        }
        let u = d / n;
        j.fixed_view_mut::<1, 3>(i, 0)
            .copy_from(&(u.transpose() * rot * skew(&arm)));
        // d(N − H − R arm)/dψ = −z0 × R arm, so ∂|d|/∂ψ = −u·(z0 × R arm).
        dyaw[i] = -u.dot(&Vector3::z().cross(&(rot * arm)));
    }
    Some((j, dyaw))
}

#[cfg(test)]
mod tests;
