//! The estimators wired to the sensor suite's readings.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector3};

use crate::control::Measurement;
use crate::crane::MountedCrane;
use crate::estimation::{
    mass_regressor, AngleOffset, BiasSettings, EstimationError, JibHeadFilter, MassEstimator,
    PositionFixer, SwingFilter, SwingInput,
};
use crate::scalar::{lit, to_f64, Scalar};
use crate::sensors::{Readings, SensorSuite};
use crate::ship::ShipMotion;
use crate::swing::SwingState;
use crate::tagline::LineState;
use crate::validate::{check, ParamError};

/// The factor `c` of the sensed inputs' noise in the swing filter's process noise in
/// [`EstimatorSettings::paper`] ([`EstimatorSettings::with_input_noise`]). Measured over ten
/// sensor seeds of the study's 20 cases with the typical suite at 60 ms (the sensing guide,
/// `docs/sensing.md`; each case run with the process noise this `c` gives it, held fixed): the
/// worst case's trajectory reduction moves by less than 0.1 point for `c` from 3 to 7 at noise
/// ×2 and by less than 0.4 point at noise ×1; 5 lies in the middle.
pub const DEFAULT_INPUT_NOISE: f64 = 5.0;

/// Tuning of an [`Estimator`], valid by construction: start from [`EstimatorSettings::paper`]
/// and change what differs with the validating `with_*` methods.
///
/// # Example
/// ```
/// use ttas::estimation::EstimatorSettings;
/// let s = EstimatorSettings::<f64>::paper();
/// assert_eq!((s.mass_prior(), s.gravity()), (25.0, 9.8));
/// let heavier = s.with_mass_prior(30.0, 25.0)?;
/// assert_eq!(heavier.mass_prior(), 30.0);
/// assert!(s.with_forgetting(1.5).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(default = "EstimatorSettings::paper", deny_unknown_fields)
)]
pub struct EstimatorSettings<T: Scalar> {
    mass_prior: T,
    mass_variance: T,
    forgetting: T,
    gravity: T,
    process_noise: T,
    initial_sigma: [T; 4],
    use_rope_angle: bool,
    /// Online estimation of the fix's angle offset ([`crate::estimation::bias`]); off (`None`)
    /// by default.
    #[cfg_attr(
        feature = "serde",
        serde(default = "Option::default", skip_serializing_if = "Option::is_none")
    )]
    bias: Option<BiasSettings<T>>,
    /// Jerk noise density of the jib-head acceleration filter \[m²/s⁵\]
    /// ([`crate::estimation::jib_head`]); `None`: the MRU's raw acceleration is used.
    jerk_noise: Option<T>,
    /// Whether the encoders' line speeds are fused as swing rates
    /// ([`crate::estimation::PositionFix::rates`]).
    use_line_speeds: bool,
    /// Density of the unmodelled tension changes of the loop's tension observer \[N²/s\]
    /// ([`crate::estimation::tension`]); `None`: the load cells' tensions are used as read.
    tension_noise: Option<T>,
    /// Factor `c` of the sensed inputs' noise in the swing filter's process noise
    /// ([`EstimatorSettings::with_input_noise`]); `None`: the process noise is `q` alone.
    input_noise: Option<T>,
}

impl<T: Scalar> EstimatorSettings<T> {
    /// Table 1 payload (25 kg, g = 9.8) as prior with a 10 kg standard deviation, `λ = 0.995`
    /// (2 s memory at 100 Hz), `q = 0.001 rad²/s³`, initial σ `[0.02, 0.02, 0.2, 0.2]`, rope
    /// angle fused, the jib head's acceleration filtered with the default jerk noise
    /// ([`crate::estimation::jib_head::DEFAULT_JERK_NOISE`]).
    ///
    /// # Example
    /// See [`EstimatorSettings`].
    #[must_use]
    pub fn paper() -> Self {
        Self {
            mass_prior: lit(25.0),
            mass_variance: lit(100.0),
            forgetting: lit(0.995),
            gravity: lit(9.8),
            process_noise: lit(0.001),
            initial_sigma: [lit(0.02), lit(0.02), lit(0.2), lit(0.2)],
            use_rope_angle: true,
            bias: None,
            jerk_noise: Some(lit(crate::estimation::jib_head::DEFAULT_JERK_NOISE)),
            use_line_speeds: true,
            tension_noise: Some(lit(crate::estimation::tension::DEFAULT_TENSION_NOISE)),
            input_noise: Some(lit(DEFAULT_INPUT_NOISE)),
        }
    }

    /// Prior payload mass \[kg\] > 0 and its variance \[kg²\] > 0.
    ///
    /// # Errors
    /// [`ParamError`] naming `mass_prior` or `mass_variance`.
    pub fn with_mass_prior(mut self, mass: T, variance: T) -> Result<Self, ParamError> {
        self.mass_prior = check::positive("mass_prior", mass)?;
        self.mass_variance = check::positive("mass_variance", variance)?;
        Ok(self)
    }
    /// RLS forgetting factor `λ` in `(0, 1]` (1: no forgetting).
    ///
    /// # Errors
    /// [`ParamError`] naming `forgetting`.
    pub fn with_forgetting(mut self, lambda: T) -> Result<Self, ParamError> {
        let l = check::in_range("forgetting", lambda, 0.0, 1.0)?;
        self.forgetting = check::positive("forgetting", l)?;
        Ok(self)
    }
    /// Gravity \[m/s²\] > 0.
    ///
    /// # Errors
    /// [`ParamError`] naming `gravity`.
    pub fn with_gravity(mut self, g: T) -> Result<Self, ParamError> {
        self.gravity = check::positive("gravity", g)?;
        Ok(self)
    }
    /// Process-noise density of the swing filter \[rad²/s³\] ≥ 0.
    ///
    /// # Errors
    /// [`ParamError`] naming `process_noise`.
    pub fn with_process_noise(mut self, q: T) -> Result<Self, ParamError> {
        self.process_noise = check::non_negative("process_noise", q)?;
        Ok(self)
    }
    /// Initial standard deviations of `[θ, ψ, θ̇, ψ̇]` (each ≥ 0; rates start at 0).
    ///
    /// # Errors
    /// [`ParamError`] naming `initial_sigma`.
    pub fn with_initial_sigma(mut self, sigma: [T; 4]) -> Result<Self, ParamError> {
        for s in sigma {
            check::non_negative("initial_sigma", s)?;
        }
        self.initial_sigma = sigma;
        Ok(self)
    }
    /// Whether to fuse the rope-angle sensor when the suite has one.
    #[must_use]
    pub fn with_rope_angle(mut self, fuse: bool) -> Self {
        self.use_rope_angle = fuse;
        self
    }
    /// Online estimation of the observable sensor biases — the constant offset of the fix's
    /// rope angles, [`crate::estimation::bias`] — with `settings`, or none (`None`, the
    /// default: the estimator of every earlier run, bit for bit).
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::{BiasSettings, EstimatorSettings};
    /// let s = EstimatorSettings::<f64>::paper();
    /// assert_eq!(s.bias_estimation(), None);
    /// let b = s.with_bias_estimation(Some(BiasSettings::typical()));
    /// assert_eq!(b.bias_estimation(), Some(BiasSettings::typical()));
    /// ```
    #[must_use]
    pub fn with_bias_estimation(mut self, settings: Option<BiasSettings<T>>) -> Self {
        self.bias = settings;
        self
    }
    /// The jib head's acceleration `D̈` filtered from the MRU's accelerometer with jerk noise
    /// density `q` ≥ 0 \[m²/s⁵\] ([`crate::estimation::jib_head`]: the swing filter's input,
    /// the forecast and the law's feedforward take the filtered `D̈`), or the raw reading of
    /// each sample (`None`).
    ///
    /// # Errors
    /// [`ParamError`] naming `jerk_noise`.
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::EstimatorSettings;
    /// let s = EstimatorSettings::<f64>::paper();
    /// assert_eq!(s.jerk_noise(), Some(0.01));
    /// assert_eq!(s.with_jerk_noise(None)?.jerk_noise(), None);
    /// assert!(s.with_jerk_noise(Some(-1.0)).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_jerk_noise(mut self, q: Option<T>) -> Result<Self, ParamError> {
        if let Some(q) = q {
            check::non_negative("jerk_noise", q)?;
        }
        self.jerk_noise = q;
        Ok(self)
    }
    /// Whether to fuse the encoders' line speeds as swing rates when the suite's encoders
    /// have speed channels (`true` in [`EstimatorSettings::paper`]; off with angle-offset
    /// estimation, whose augmented filter takes the angles only).
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::EstimatorSettings;
    /// let s = EstimatorSettings::<f64>::paper();
    /// assert!(s.use_line_speeds() && !s.with_line_speeds(false).use_line_speeds());
    /// ```
    #[must_use]
    pub fn with_line_speeds(mut self, fuse: bool) -> Self {
        self.use_line_speeds = fuse;
        self
    }
    /// Whether the line speeds are fused (example: [`EstimatorSettings::with_line_speeds`]).
    #[must_use]
    pub fn use_line_speeds(&self) -> bool {
        self.use_line_speeds
    }
    /// The closed loop's tagline tensions estimated from the commands (through the winch
    /// lag) and the load cells, with unmodelled tension noise density `q` ≥ 0 \[N²/s\]
    /// ([`crate::estimation::tension`]; used by [`crate::simulation::Sensing`]'s pipeline,
    /// which knows the commands), or the load cells as read (`None`).
    ///
    /// # Errors
    /// [`ParamError`] naming `tension_noise`.
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::EstimatorSettings;
    /// let s = EstimatorSettings::<f64>::paper();
    /// assert_eq!(s.tension_noise(), Some(0.1));
    /// assert_eq!(s.with_tension_noise(None)?.tension_noise(), None);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_tension_noise(mut self, q: Option<T>) -> Result<Self, ParamError> {
        if let Some(q) = q {
            check::non_negative("tension_noise", q)?;
        }
        self.tension_noise = q;
        Ok(self)
    }
    /// The swing filter's process noise grows with the noise of its sensed inputs: each
    /// prediction takes
    ///
    /// ```text
    /// q_eff = q + c (S_D̈ + S_T / m̂²) / l²      S_D̈ = mean(σ²_ax, σ²_ay) / f_MRU
    ///                                           S_T = mean(σ²_T1..T3) / f_cells
    /// ```
    ///
    /// — the white-noise densities \[(m/s²)²·s\] of the MRU's horizontal accelerations and of
    /// the tagline load cells (each channel's stated variance over its sample rate; a channel
    /// sampled on every call, without a rate, adds nothing) taken as unmodelled accelerations
    /// of the payload, which the swing angles see divided by the hoist length `l` (from the
    /// encoders, at least 0.1 m), with the mass estimate `m̂`. `c` ≥ 0 (`None`: `q` alone).
    /// The filter's inputs are the filtered `D̈` and the observed tensions, whose errors are
    /// correlated over many samples, so their effective density exceeds the raw channels'
    /// white density: `c` is the one tuned figure ([`DEFAULT_INPUT_NOISE`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `input_noise`.
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::{EstimatorSettings, DEFAULT_INPUT_NOISE};
    /// let s = EstimatorSettings::<f64>::paper();
    /// assert_eq!(s.input_noise(), Some(DEFAULT_INPUT_NOISE));
    /// assert_eq!(s.with_input_noise(None)?.input_noise(), None);
    /// assert!(s.with_input_noise(Some(-1.0)).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_input_noise(mut self, c: Option<T>) -> Result<Self, ParamError> {
        if let Some(c) = c {
            check::non_negative("input_noise", c)?;
        }
        self.input_noise = c;
        Ok(self)
    }
    /// The factor of the inputs' noise in the swing filter's process noise, `None` when off
    /// (example: [`EstimatorSettings::with_input_noise`]).
    #[must_use]
    pub fn input_noise(&self) -> Option<T> {
        self.input_noise
    }
    /// The tension observer's noise density, `None` when off (example:
    /// [`EstimatorSettings::with_tension_noise`]).
    #[must_use]
    pub fn tension_noise(&self) -> Option<T> {
        self.tension_noise
    }
    /// The jib-head acceleration filter's jerk noise density, `None` when off (example:
    /// [`EstimatorSettings::with_jerk_noise`]).
    #[must_use]
    pub fn jerk_noise(&self) -> Option<T> {
        self.jerk_noise
    }
    /// The bias estimation's settings, `None` when off.
    #[must_use]
    pub fn bias_estimation(&self) -> Option<BiasSettings<T>> {
        self.bias
    }

    /// Prior payload mass \[kg\].
    #[must_use]
    pub fn mass_prior(&self) -> T {
        self.mass_prior
    }
    /// Variance of the prior mass \[kg²\].
    #[must_use]
    pub fn mass_variance(&self) -> T {
        self.mass_variance
    }
    /// RLS forgetting factor.
    #[must_use]
    pub fn forgetting(&self) -> T {
        self.forgetting
    }
    /// Gravity \[m/s²\].
    #[must_use]
    pub fn gravity(&self) -> T {
        self.gravity
    }
    /// Process-noise density \[rad²/s³\].
    #[must_use]
    pub fn process_noise(&self) -> T {
        self.process_noise
    }
    /// Initial standard deviations of `[θ, ψ, θ̇, ψ̇]`.
    #[must_use]
    pub fn initial_sigma(&self) -> [T; 4] {
        self.initial_sigma
    }
    /// Whether the rope-angle sensor is fused.
    #[must_use]
    pub fn use_rope_angle(&self) -> bool {
        self.use_rope_angle
    }
}

/// What the estimators know at one call, propagated to the call time.
///
/// # Example
/// See [`Estimator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate<T: Scalar> {
    /// The call time the estimate is propagated to \[s\].
    pub t: T,
    /// `[θ, ψ, θ̇, ψ̇]` at `t`.
    pub swing: SwingState<T>,
    /// Its covariance.
    pub covariance: Matrix4<T>,
    /// Payload position from the last fix \[m\] (inertial axes, origin at the ship origin).
    pub payload: Vector3<T>,
    /// Jib head `D` in the same frame \[m\].
    pub jib_head: Vector3<T>,
    /// Payload mass \[kg\].
    pub mass: T,
    /// Its variance \[kg²\].
    pub mass_variance: T,
    /// The last fix's weighted residual (`χ²`, 1 degree of freedom), if a fix was made now.
    pub fix_chi2: Option<T>,
    /// The normalised innovation squared of the position-fix update, if one was made now.
    pub nis: Option<T>,
}

/// Position fix, swing EKF and mass RLS driven by [`Readings`] (module docs:
/// [`crate::estimation`]).
///
/// At each call with fresh encoder readings: the crane points from the MRU's attitude, the
/// position fix from the four lengths, the filter predicted to the encoders' time stamp with
/// `A = f/m̂ − g z0 − D̈` (`f` from the load cells and the fixed directions, `D̈` from the MRU,
/// which must measure at the jib head) and updated with the fix's angles; the rope-angle
/// reading, when fresh, fused as a delayed measurement; the mass updated from the hoist load
/// cell. With [`EstimatorSettings::paper`]'s noise rejection, `D̈` is the jib-head filter's
/// ([`crate::estimation::jib_head`], carried to the encoders' stamp) rather than the MRU's raw
/// reading, and the encoders' line speeds are fused as swing rates after the angles
/// ([`crate::estimation::PositionFix::rates`]). The estimate is then propagated to the call
/// time (latency compensation). The MRU's
/// attitude is carried to the encoders' time stamp with its rates first
/// ([`crate::sensors::MruReading::ship_motion_at`]), so that the crane points and the lengths
/// of the fix belong to the same instant. On error nothing changes.
///
/// # Example
/// ```
/// use ttas::estimation::{Estimator, EstimatorSettings};
/// use ttas::crane::{Crane, MountedCrane};
/// use ttas::crane::CraneConfig;
/// use ttas::sensors::{SensorSuite, Truth};
/// use ttas::swing::*; use ttas::payload::Payload;
/// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2).unwrap(), ttas::ship::ShipMotion::at_rest());
/// let mut suite = SensorSuite::perfect().with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
/// let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
/// let q = SwingState::new(0.05, -0.02, 0.0, 0.0);
/// let truth = Truth::from_model(&model, 0.0, &q, &[10.0; 3]).unwrap();
/// let e = est.update(&suite.sample(0.0, &truth).unwrap())?;
/// assert!((e.swing[0] - 0.05).abs() < 1e-6 && (e.mass - 25.0).abs() < 0.5);
/// # Ok::<(), ttas::estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Estimator<T: Scalar> {
    crane: MountedCrane<T>,
    settings: EstimatorSettings<T>,
    fixer: PositionFixer<T>,
    rope_angle_r: Option<Matrix2<T>>,
    filter: SwingFilter<T>,
    mass: MassEstimator<T>,
    /// Time of the filter's state (`None` before the first fix).
    t_filter: Option<T>,
    payload: Vector3<T>,
    input: Option<SwingInput<T>>,
    /// The offset states augmenting the filter, with bias estimation on.
    #[cfg_attr(
        feature = "serde",
        serde(default = "Option::default", skip_serializing_if = "Option::is_none")
    )]
    offset: Option<AngleOffset<T>>,
    /// A rigid load's tagline attachments from its hook, `R̂ (a_i − h)` (inertial axes; `None`:
    /// the point mass, the lines meet at the payload).
    #[cfg_attr(
        feature = "serde",
        serde(default = "Option::default", skip_serializing_if = "Option::is_none")
    )]
    line_offsets: Option<[Vector3<T>; 3]>,
    /// The jib head's acceleration filter (`None`: the raw MRU acceleration).
    #[cfg_attr(
        feature = "serde",
        serde(default = "Option::default", skip_serializing_if = "Option::is_none")
    )]
    jib_head: Option<JibHeadFilter<T>>,
    /// The white-noise densities `[S_D̈, S_T]` of the swing filter's inputs
    /// ([`EstimatorSettings::with_input_noise`]).
    input_density: [T; 2],
    /// The line speeds' standard deviations `[l̇, L̇1, L̇2, L̇3]` when they are fused.
    #[cfg_attr(
        feature = "serde",
        serde(default = "Option::default", skip_serializing_if = "Option::is_none")
    )]
    speed_sigma: Option<[T; 4]>,
}

impl<T: Scalar> Estimator<T> {
    /// An estimator for `crane` fed by `suite` (its error models give the fix's weights, the
    /// rope-angle `R` and the hoist-tension noise).
    ///
    /// # Errors
    /// [`ParamError`] for invalid settings, or [`ParamError::Inconsistent`] on `mru.point` when
    /// the suite's MRU does not measure at the jib head (more than 1 mm away).
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*; use ttas::crane::CraneConfig;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let suite = ttas::sensors::SensorSuite::typical(1); // MRU at the ship origin
    /// assert!(Estimator::new(crane, &suite, EstimatorSettings::paper()).is_err());
    /// ```
    pub fn new(
        crane: MountedCrane<T>,
        suite: &SensorSuite<T>,
        settings: EstimatorSettings<T>,
    ) -> Result<Self, ParamError> {
        let d = Self::jib_head_in_ship(&crane);
        let offset = (suite.mru().spec().point - d).norm();
        if !(offset <= lit(1e-3)) {
            return Err(ParamError::Inconsistent {
                field: "mru.point",
                value: to_f64(offset),
                other: "jib head",
                other_value: 0.0,
            });
        }
        check::positive("gravity", settings.gravity)?;
        let mut p0 = Matrix4::zeros();
        for (i, s) in settings.initial_sigma.iter().enumerate() {
            let s = check::non_negative("initial_sigma", *s)?;
            p0[(i, i)] = s * s;
        }
        let filter = SwingFilter::new(SwingState::zeros(), p0, settings.process_noise)?;
        let hoist_sigma = suite.load_cells().cell_specs()[0]
            .variance()
            .sqrt()
            .max(lit(1e-3));
        let mass = MassEstimator::new(
            settings.mass_prior,
            settings.mass_variance,
            settings.forgetting,
            hoist_sigma,
        )?;
        let rope_angle_r = suite
            .rope_angle()
            .filter(|_| settings.use_rope_angle)
            .map(|s| {
                let [a, b] = s.axis_specs().map(|c| c.variance().max(lit(1e-12)));
                Matrix2::new(a, T::zero(), T::zero(), b)
            });
        let jib_head = match settings.jerk_noise {
            Some(q) => {
                let specs = suite.mru().channel_specs();
                let r = [4, 5, 6].map(|i| specs[i].variance());
                Some(JibHeadFilter::new(q, r)?)
            }
            None => None,
        };
        let speed_sigma = suite
            .encoders()
            .speed_specs()
            .filter(|_| settings.use_line_speeds && settings.bias.is_none())
            .map(|specs| specs.map(|c| c.variance().sqrt().max(lit(1e-6))));
        let density = |specs: &[crate::sensors::ChannelSpec<T>], rate: Option<T>| {
            let mean = specs.iter().fold(T::zero(), |a, c| a + c.variance())
                / lit::<T>(specs.len() as f64);
            rate.filter(|r| *r > T::zero())
                .map_or(T::zero(), |r| mean / r)
        };
        let mru_specs = suite.mru().channel_specs();
        let input_density = [
            density(&mru_specs[4..6], suite.mru().timing().rate_hz()),
            density(
                &suite.load_cells().cell_specs()[1..4],
                suite.load_cells().timing().rate_hz(),
            ),
        ];
        Ok(Self {
            input_density,
            speed_sigma,
            jib_head,
            crane,
            settings,
            fixer: PositionFixer::for_encoders(&suite.encoders().line_specs()),
            rope_angle_r,
            filter,
            mass,
            t_filter: None,
            payload: Vector3::zeros(),
            input: None,
            offset: settings.bias.map(AngleOffset::new),
            line_offsets: None,
        })
    }

    /// With a rigid load's tagline attachments offset from its hook by `offsets`
    /// `= R̂ (a_i − h)` (inertial axes, from an attitude estimate; `None`: the lines meet at
    /// the payload, the point mass). The position fix then solves for the hook with each exit
    /// moved by its offset (`|N_i − R̂(a_i − h) − H| = L_i`), and the tagline directions run
    /// from the attachments.
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let suite = ttas::sensors::SensorSuite::perfect().with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
    /// let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
    /// est.set_line_offsets(Some([nalgebra::Vector3::x(); 3]));
    /// assert_eq!(est.line_offsets(), Some([nalgebra::Vector3::x(); 3]));
    /// ```
    pub fn set_line_offsets(&mut self, offsets: Option<[Vector3<T>; 3]>) {
        self.line_offsets = offsets.filter(|o| o.iter().all(|v| v.iter().all(|x| x.is_finite())));
    }

    /// The tagline attachments' offsets from the hook (example: [`Estimator::set_line_offsets`]).
    #[must_use]
    pub fn line_offsets(&self) -> Option<[Vector3<T>; 3]> {
        self.line_offsets
    }

    /// The crane points `[D, F, N, S]` (rows) with each exit moved by its line's offset.
    fn shifted(&self, mut points: nalgebra::Matrix4x3<T>) -> nalgebra::Matrix4x3<T> {
        if let Some(o) = &self.line_offsets {
            for (i, v) in o.iter().enumerate() {
                for j in 0..3 {
                    points[(i + 1, j)] -= v[j];
                }
            }
        }
        points
    }

    /// The jib head `D` in ship coordinates: where the MRU must measure for this estimator
    /// ([`SensorSuite::with_mru_point`]).
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*; use ttas::crane::CraneConfig;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let d = Estimator::jib_head_in_ship(&crane);
    /// assert!((d.z - (0.42 + 1.2 * 45f64.to_radians().sin())).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn jib_head_in_ship(crane: &MountedCrane<T>) -> Vector3<T> {
        crane
            .points(&ShipMotion::at_rest())
            .position
            .row(0)
            .transpose()
    }

    /// Fuses the encoders' line speeds as swing rates at `fix` (nothing without speeds or
    /// with the fusion off).
    fn fuse_speeds(
        &mut self,
        fix: &crate::estimation::PositionFix<T>,
        ship: &ShipMotion<T>,
        enc: &crate::sensors::EncoderReading<T>,
    ) -> Result<(), EstimationError> {
        let (Some(sigma), Some(speeds)) = (self.speed_sigma, enc.speeds) else {
            return Ok(());
        };
        if self.line_offsets.is_some() {
            // A rigid load's attachments move with its rotation: not in this model.
            return Ok(());
        }
        let pts = self.crane.points(ship);
        let rates = fix.rates(&self.shifted(pts.position), &pts.velocity, &speeds, &sigma)?;
        let z = Vector2::new(rates.rates[0], rates.rates[1]);
        let rz = rates.rate_covariance + Matrix2::identity() * lit::<T>(1e-14);
        self.filter.update_rates(&z, &rz)?;
        Ok(())
    }

    /// The jib head's acceleration \[m/s²\] carried to `t` by the jib-head filter
    /// ([`crate::estimation::jib_head`]), `None` with the filter off
    /// ([`EstimatorSettings::with_jerk_noise`]) or before the first MRU reading.
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let suite = ttas::sensors::SensorSuite::perfect()
    ///     .with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
    /// let est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
    /// assert_eq!(est.jib_head_acceleration_at(0.0), None);
    /// ```
    #[must_use]
    pub fn jib_head_acceleration_at(&self, t: T) -> Option<Vector3<T>> {
        self.jib_head.as_ref()?.acceleration_at(t)
    }

    /// The swing filter (example: [`Estimator::mass_estimator`]).
    #[must_use]
    pub fn filter(&self) -> &SwingFilter<T> {
        &self.filter
    }

    /// The angle-offset states ([`crate::estimation::bias`]), `None` with bias estimation off.
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*; use ttas::crane::CraneConfig;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let suite = ttas::sensors::SensorSuite::perfect()
    ///     .with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
    /// let on = EstimatorSettings::paper().with_bias_estimation(Some(BiasSettings::typical()));
    /// let est = Estimator::new(crane, &suite, on).unwrap();
    /// assert_eq!(est.angle_offset().unwrap().offset(), nalgebra::Vector2::zeros());
    /// ```
    #[must_use]
    pub fn angle_offset(&self) -> Option<&AngleOffset<T>> {
        self.offset.as_ref()
    }

    /// The mass estimator.
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*; use ttas::crane::CraneConfig;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let suite = ttas::sensors::SensorSuite::perfect()
    ///     .with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
    /// let est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
    /// assert_eq!(est.mass_estimator().mass(), 25.0);
    /// assert_eq!(est.filter().state(), ttas::swing::SwingState::zeros());
    /// ```
    #[must_use]
    pub fn mass_estimator(&self) -> &MassEstimator<T> {
        &self.mass
    }

    /// One estimation step from the suite's readings (see [`Estimator`]).
    ///
    /// # Errors
    /// [`EstimationError::Missing`] before the MRU, encoders and load cells have all reported;
    /// [`EstimationError::NonFinite`] for a reading flagged invalid; the errors of the fix, the
    /// filter and the mass estimator. The estimator is unchanged on error.
    ///
    /// # Example
    /// See [`Estimator`].
    pub fn update(&mut self, r: &Readings<T>) -> Result<Estimate<T>, EstimationError> {
        let mru = r.mru.ok_or(EstimationError::Missing { sensor: "mru" })?;
        let enc = r
            .encoders
            .ok_or(EstimationError::Missing { sensor: "encoders" })?;
        let lc = r.load_cells.ok_or(EstimationError::Missing {
            sensor: "load cells",
        })?;
        for (ok, field) in [
            (mru.valid, "mru"),
            (enc.valid, "encoders"),
            (lc.valid, "load cells"),
        ] {
            if !ok {
                return Err(EstimationError::NonFinite { field });
            }
        }
        if !r.t.is_finite() {
            return Err(EstimationError::Time { dt: to_f64(r.t) });
        }
        let mut next = *self;
        if let Some(f) = next.jib_head.as_mut()
            && (r.fresh.mru || f.time().is_none())
        {
            f.update(mru.t, &mru.acceleration)?;
        }
        // The jib head's acceleration at the encoders' stamp: filtered and carried there, or
        // the MRU's reading.
        let d_acc = next
            .jib_head_acceleration_at(enc.t)
            .unwrap_or(mru.acceleration);
        // The attitude carried to the encoders' time stamp with the measured rates (the MRU
        // is usually a sample or two late relative to the encoders).
        let ship = mru.ship_motion_at(enc.t);
        let points = self.shifted(self.crane.points(&ship).position);
        let d: Vector3<T> = points.row(0).transpose();
        let hoist = [
            enc.lengths[0],
            enc.speeds.map_or(T::zero(), |s| s[0]),
            T::zero(),
        ];
        let mut fix_chi2 = None;
        let mut nis = None;
        if r.fresh.encoders || next.t_filter.is_none() {
            let fix = self.fixer.fix(&points, &enc.lengths)?;
            fix_chi2 = Some(fix.chi2);
            next.payload = fix.position;
            let mut force = Vector3::zeros();
            for i in 0..3 {
                let v: Vector3<T> = points.row(i + 1).transpose() - fix.position;
                let n = v.norm();
                if n > lit(1e-9) {
                    force += v * (lc.taglines[i].max(T::zero()) / n);
                }
            }
            let input =
                SwingInput::new(force, next.mass.mass(), self.settings.gravity, d_acc, hoist);
            if let Some(c) = self.settings.input_noise {
                let l = enc.lengths[0].max(lit(0.1));
                let m = next.mass.mass().max(lit(1e-3));
                let [sa, st] = self.input_density;
                let q = self.settings.process_noise + c * (sa + st / (m * m)) / (l * l);
                if q.is_finite() {
                    next.filter
                        .set_process_noise(q)
                        .map_err(|_| EstimationError::NonFinite { field: "q" })?;
                }
            }
            let z = Vector2::new(fix.angles[0], fix.angles[1]);
            let rz = fix.angle_covariance + Matrix2::identity() * lit::<T>(1e-14);
            match next.t_filter {
                None if next.offset.is_some() => {
                    if let Some(o) = next.offset.as_mut() {
                        o.start(&mut next.filter, &z, &rz)?;
                    }
                }
                None => {
                    let mut p0 = self.filter.covariance();
                    p0.fixed_view_mut::<2, 2>(0, 0).copy_from(&rz);
                    next.filter
                        .reset(SwingState::new(z[0], z[1], T::zero(), T::zero()), p0)
                        .map_err(|_| EstimationError::NonFinite { field: "fix" })?;
                }
                Some(t0) => {
                    let dt = enc.t - t0;
                    if dt < T::zero() || !dt.is_finite() {
                        return Err(EstimationError::Time { dt: to_f64(dt) });
                    }
                    if let Some(o) = next.offset.as_mut() {
                        o.predict(&mut next.filter, dt, &input)?;
                        nis = Some(o.update_fix(&mut next.filter, &z, &rz)?.nis);
                    } else {
                        next.filter.predict(dt, &input)?;
                        nis = Some(next.filter.update(&z, &rz)?.nis);
                        next.fuse_speeds(&fix, &ship, &enc)?;
                    }
                }
            }
            next.t_filter = Some(enc.t);
            next.input = Some(input);
            // Mass from the hoist load cell, with the tagline force and the swing estimate.
            if r.fresh.load_cells {
                let s = next.filter.state();
                let (y, phi) = mass_regressor(
                    lc.hoist,
                    &force,
                    self.settings.gravity,
                    &d_acc,
                    hoist,
                    &[s[0], s[1], s[2], s[3]],
                );
                next.mass.update(y, phi)?;
            }
        }
        let t_f = next.t_filter.unwrap_or(enc.t);
        if let (Some(ra), Some(rr)) = (
            r.rope_angle.filter(|_| r.fresh.rope_angle),
            self.rope_angle_r,
        ) && ra.valid
            && ra.t <= t_f
        {
            let z = Vector2::new(ra.theta, ra.psi);
            if let Some(o) = next.offset.as_mut() {
                o.update_inertial(&mut next.filter, &z, &rr, t_f - ra.t)?;
            } else {
                next.filter.update_delayed(&z, &rr, t_f - ra.t)?;
            }
        }
        let horizon = (r.t - t_f).max(T::zero());
        let (swing, covariance) = match next.input {
            Some(input) => next.filter.predicted(horizon, &input)?,
            None => (next.filter.state(), next.filter.covariance()),
        };
        *self = next;
        Ok(Estimate {
            t: r.t,
            swing,
            covariance,
            payload: self.payload,
            jib_head: d,
            mass: self.mass.mass(),
            mass_variance: self.mass.variance(),
            fix_chi2,
            nis,
        })
    }

    /// The [`Measurement`] a tension law takes, from an estimate and the readings it came from:
    /// estimated swing state, the MRU's ship motion, hoist `[l, l̇, 0]`, line lengths and
    /// speeds from the encoders with directions from the fix, measured tensions.
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::crane::*; use ttas::crane::CraneConfig;
    /// # use ttas::sensors::*; use ttas::swing::*; use ttas::payload::Payload;
    /// let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), ttas::ship::ShipMotion::at_rest());
    /// let mut suite = SensorSuite::perfect().with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
    /// let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
    /// let truth = Truth::from_model(&model, 0.0, &SwingState::zeros(), &[10.0; 3]).unwrap();
    /// let r = suite.sample(0.0, &truth).unwrap();
    /// let e = est.update(&r).unwrap();
    /// let m = est.measurement(&e, &r).unwrap();
    /// assert_eq!(m.tensions, [10.0; 3]);
    /// assert!((m.lines[0].length - truth.line_lengths[1]).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn measurement(&self, e: &Estimate<T>, r: &Readings<T>) -> Option<Measurement<T>> {
        let (mru, enc, lc) = (r.mru?, r.encoders?, r.load_cells?);
        let ship = mru.ship_motion();
        let points = self.shifted(self.crane.points(&ship).position);
        let speeds = enc.speeds.unwrap_or([T::zero(); 4]);
        let line = |i: usize| {
            let v: Vector3<T> = points.row(i + 1).transpose() - e.payload;
            let n = v.norm();
            LineState {
                length: enc.lengths[i + 1],
                direction: if n > lit(1e-9) { v / n } else { Vector3::z() },
                rate: speeds[i + 1],
                acceleration: T::zero(),
            }
        };
        Some(Measurement {
            t: e.t,
            swing: e.swing,
            ship,
            hoist: [enc.lengths[0], speeds[0], T::zero()],
            lines: [line(0), line(1), line(2)],
            tensions: lc.taglines,
            pose: None,
        })
    }
}
