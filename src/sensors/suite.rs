//! The sensor suite: MRU, winch encoders, load cells and an optional rope-angle sensor,
//! sampled together from one [`Truth`].

use crate::scalar::{lit, Scalar};
use crate::sensors::{
    ChannelSpec, EncoderReading, Encoders, HeadingReading, ImuReading, LoadCellReading, LoadCells,
    LoadImu, LoadTruth, Mru, MruReading, MruSpec, NoiseSource, RopeAngleReading, RopeAngleSensor,
    Timing,
};
use crate::ship::{ShipMotion, ShipMotionSource};
use crate::swing::{SwingError, SwingModel, SwingState};
use crate::validate::ParamError;

/// What the sensors look at: the true state of crane, ship and payload at one instant.
///
/// # Example
/// ```
/// use ttas::sensors::Truth;
/// let t = Truth::<f64>::at_rest(1.2, 25.0 * 9.8);
/// assert_eq!(t.line_lengths[0], 1.2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth<T: Scalar> {
    /// Time \[s\].
    pub t: T,
    /// Ship motion.
    pub ship: ShipMotion<T>,
    /// Swing state `[θ, ψ, θ̇, ψ̇]`.
    pub swing: SwingState<T>,
    /// `[l, L1, L2, L3]` \[m\] (hoist rope, taglines to F, N, S).
    pub line_lengths: [T; 4],
    /// `[l̇, L̇1, L̇2, L̇3]` \[m/s\].
    pub line_rates: [T; 4],
    /// `[F_R, T1, T2, T3]` \[N\].
    pub tensions: [T; 4],
}

impl<T: Scalar> Truth<T> {
    /// A payload hanging still under a level ship at rest: hoist length `l`, hoist tension
    /// `hoist_tension`, taglines of length 1 m and slack.
    ///
    /// # Example
    /// See [`Truth`].
    #[must_use]
    pub fn at_rest(l: T, hoist_tension: T) -> Self {
        Self {
            t: T::zero(),
            ship: ShipMotion::at_rest(),
            swing: SwingState::zeros(),
            line_lengths: [l, T::one(), T::one(), T::one()],
            line_rates: [T::zero(); 4],
            tensions: [hoist_tension, T::zero(), T::zero(), T::zero()],
        }
    }

    /// The truth of a swing model at time `t`, state `q` and tagline tensions `tensions`
    /// (through [`SwingModel::evaluate`]).
    ///
    /// # Errors
    /// As [`SwingModel::evaluate`].
    ///
    /// # Example
    /// ```
    /// use ttas::swing::*; use ttas::payload::Payload; use ttas::frames::*; use ttas::crane::*; use ttas::ship::*; use ttas::crane::Crane;
    /// use ttas::sensors::Truth;
    /// let m = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
    /// let truth = Truth::from_model(&m, 0.5_f64, &SwingState::zeros(), &[10.0; 3])?;
    /// assert_eq!(truth.line_lengths[0], 1.2);
    /// assert_eq!(truth.tensions[1], 10.0);
    /// # Ok::<(), SwingError>(())
    /// ```
    pub fn from_model<S: ShipMotionSource<T>>(
        model: &SwingModel<T, S>,
        t: T,
        q: &SwingState<T>,
        tensions: &[T; 3],
    ) -> Result<Self, SwingError> {
        let out = model.evaluate(t, q, tensions)?;
        let [a, b, c] = out.lines;
        Ok(Self {
            t,
            ship: model.ship().ship_motion(t),
            swing: *q,
            line_lengths: [out.hoist[0], a.length, b.length, c.length],
            line_rates: [out.hoist[1], a.rate, b.rate, c.rate],
            tensions: [
                out.hoist_tension,
                out.tensions[0],
                out.tensions[1],
                out.tensions[2],
            ],
        })
    }
}

/// Which sensors produced a new output at this call.
///
/// # Example
/// ```
/// let f = ttas::sensors::Fresh::default();
/// assert!(!f.any());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fresh {
    /// The MRU.
    pub mru: bool,
    /// The encoders.
    pub encoders: bool,
    /// The load cells.
    pub load_cells: bool,
    /// The rope-angle sensor.
    pub rope_angle: bool,
    /// The load IMU's gyro and accelerometer.
    pub load_imu: bool,
    /// The load IMU's heading reference.
    pub heading: bool,
}

impl Fresh {
    /// Whether any sensor has a new output (example: [`Fresh`]).
    #[must_use]
    pub fn any(&self) -> bool {
        self.mru
            || self.encoders
            || self.load_cells
            || self.rope_angle
            || self.load_imu
            || self.heading
    }
}

/// Everything the sensors say at one call: the latest output of each sensor (held; `None`
/// until its first output), which of them are new, and the call time.
///
/// # Example
/// ```
/// use ttas::sensors::{SensorSuite, Truth};
/// let mut suite = SensorSuite::<f64>::perfect();
/// let r = suite.sample(0.0, &Truth::at_rest(1.2, 245.0)).unwrap();
/// assert_eq!(r.encoders.unwrap().lengths[0], 1.2);
/// assert!(r.fresh.mru && r.rope_angle.is_some());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings<T: Scalar> {
    /// Call time \[s\].
    pub t: T,
    /// Latest MRU output.
    pub mru: Option<MruReading<T>>,
    /// Latest encoder output.
    pub encoders: Option<EncoderReading<T>>,
    /// Latest load-cell output.
    pub load_cells: Option<LoadCellReading<T>>,
    /// Latest rope-angle output (always `None` without the sensor).
    pub rope_angle: Option<RopeAngleReading<T>>,
    /// Latest load-IMU gyro/accelerometer output (always `None` without a load IMU).
    pub load_imu: Option<ImuReading<T>>,
    /// Latest heading output of the load IMU (held through an outage: `fresh.heading` says
    /// whether it is new; always `None` without a load IMU).
    pub heading: Option<HeadingReading<T>>,
    /// Which outputs are new at this call.
    pub fresh: Fresh,
}

/// The sensors of the crane, sampled together (see the [module docs](crate::sensors)).
///
/// # Example
/// ```
/// use ttas::sensors::{SensorSuite, Truth};
/// let mut suite = SensorSuite::<f64>::typical(42);
/// let truth = Truth::at_rest(1.2, 245.0);
/// let mut got = 0;
/// for k in 0..100 {
///     if let Some(r) = suite.sample(k as f64 * 0.005, &truth) {
///         got += 1;
///         if let Some(lc) = r.load_cells { assert!((lc.hoist - 245.0).abs() < 10.0); }
///     }
/// }
/// assert_eq!(got, 50); // the 100 Hz sensors give a new output every other 5 ms call
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SensorSuite<T: Scalar> {
    mru: Mru<T>,
    encoders: Encoders<T>,
    load_cells: LoadCells<T>,
    rope_angle: Option<RopeAngleSensor<T>>,
    /// The load-mounted IMU (`None`: not fitted, the default).
    #[cfg_attr(
        feature = "serde",
        serde(default = "no_load_imu", skip_serializing_if = "Option::is_none")
    )]
    load_imu: Option<LoadImu<T>>,
}

/// A suite read without a `load_imu` field has none.
#[cfg(feature = "serde")]
fn no_load_imu<T: Scalar>() -> Option<LoadImu<T>> {
    None
}

impl<T: Scalar> SensorSuite<T> {
    /// Bundles the sensors.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let p = ChannelSpec::<f64>::perfect();
    /// let t = Timing::every_call();
    /// let suite = SensorSuite::new(Mru::new(MruSpec::perfect(), t, 0).unwrap(),
    ///     Encoders::new(p, None, t, 1).unwrap(), LoadCells::new(p, p, t, 2).unwrap(), None);
    /// assert!(suite.rope_angle().is_none());
    /// ```
    #[must_use]
    pub fn new(
        mru: Mru<T>,
        encoders: Encoders<T>,
        load_cells: LoadCells<T>,
        rope_angle: Option<RopeAngleSensor<T>>,
    ) -> Self {
        Self {
            mru,
            encoders,
            load_cells,
            rope_angle,
            load_imu: None,
        }
    }

    /// No noise, no bias, no quantisation, no latency, a sample at every call: every reading
    /// is the truth bit for bit (the MRU acceleration is that of its point, the ship origin).
    ///
    /// # Example
    /// See [`Readings`].
    #[must_use]
    pub fn perfect() -> Self {
        let p = ChannelSpec::perfect();
        let t = Timing::every_call();
        // Cannot fail: zero latency, finite point.
        let mru = Mru::new(MruSpec::perfect(), t, 0).ok();
        let enc = Encoders::new(p, Some(p), t, 0).ok();
        let lc = LoadCells::new(p, p, t, 0).ok();
        let ra = RopeAngleSensor::new(p, t, 0).ok();
        match (mru, enc, lc, ra) {
            (Some(mru), Some(encoders), Some(load_cells), rope_angle) => Self {
                mru,
                encoders,
                load_cells,
                rope_angle,
                load_imu: None,
            },
            _ => unreachable!("perfect sensors are valid"),
        }
    }

    /// A typical suite for the crate's lab-scale crane (Table 1: 1.2 m rope, 25 kg payload),
    /// each sensor with its own noise stream derived from `seed`:
    ///
    /// | sensor | rate | latency (samples) | σ | step | basis |
    /// |---|---|---|---|---|---|
    /// | MRU angles | 100 Hz | 1 | 0.01° | — | Kongsberg Seatex MRU 5 class roll/pitch accuracy, 0.01° (figure as given in this project's brief; not re-checked against a current data sheet) |
    /// | MRU rates | 100 Hz | 1 | 0.05°/s | — | Xsens MTi 1-series gyro noise density 0.007 °/s/√Hz over a 50 Hz bandwidth (0.05 °/s) |
    /// | MRU accelerations | 100 Hz | 1 | 0.01 m/s² | — | Xsens MTi 1-series accelerometer noise density 120 µg/√Hz over 50 Hz (8.4 mm/s²), rounded up |
    /// | encoder lengths | 100 Hz | 0 | 0.5 mm | 76.7 µm | a 12-bit (4096 counts/turn) absolute encoder on a 0.1 m drum, `π·0.1/4096`; σ for rope stretch and drum layering (assumption) |
    /// | encoder speeds | 100 Hz | 0 | 2 mm/s | — | count differencing at 100 Hz, filtered (assumption) |
    /// | hoist load cell | 100 Hz | 1 | 1 N | 0.015 N | 0.1 % of a 1 kN cell; OIML R 60 class C3 allows steps of 1/3000 of capacity (0.033 %) statically, 0.1 % allows for dynamic load and sheave friction (assumption); 16-bit ADC over capacity |
    /// | tagline load cells | 100 Hz | 1 | 0.2 N | 0.003 N | the same class on 200 N cells (tensions ≤ 150 N) |
    /// | rope angle | 50 Hz | 2 | 0.1° | — | a 0.1°-class two-axis inclinometer or camera tracker, 40 ms processing delay (assumption) |
    ///
    /// Latencies are in samples of each sensor's own clock (1 sample = 10 ms at 100 Hz).
    /// Biases are zero so that the estimators' tests measure noise only; set them with
    /// [`SensorSuite::new`]. The MRU point is the ship origin; use [`SensorSuite::with_mru_point`]
    /// to place it (at the jib head, for an estimator that wants `D̈`).
    ///
    /// # Example
    /// See [`SensorSuite`].
    #[must_use]
    pub fn typical(seed: u64) -> Self {
        let root = NoiseSource::new(seed);
        let s = |i: u64| root.fork(i).next_u64();
        let deg = core::f64::consts::PI / 180.0;
        let spec = |sigma: f64, quantum: f64| {
            ChannelSpec::new(lit::<T>(sigma), T::zero(), lit::<T>(quantum))
                .unwrap_or_else(|_| ChannelSpec::perfect())
        };
        let timing = |rate: f64, lat: usize| {
            Timing::new(lit::<T>(rate), lat).unwrap_or_else(|_| Timing::every_call())
        };
        let mru_spec = MruSpec {
            angle: spec(0.01 * deg, 0.0),
            angle_rate: spec(0.05 * deg, 0.0),
            acceleration: spec(0.01, 0.0),
            point: nalgebra::Vector3::zeros(),
        };
        let quantum = core::f64::consts::PI * 0.1 / 4096.0;
        let mru = Mru::new(mru_spec, timing(100.0, 1), s(0));
        let enc = Encoders::new(
            spec(0.5e-3, quantum),
            Some(spec(2e-3, 0.0)),
            timing(100.0, 0),
            s(1),
        );
        let lc = LoadCells::new(
            spec(1.0, 1000.0 / 65536.0),
            spec(0.2, 200.0 / 65536.0),
            timing(100.0, 1),
            s(2),
        );
        let ra = RopeAngleSensor::new(spec(0.1 * deg, 0.0), timing(50.0, 2), s(3));
        match (mru, enc, lc, ra) {
            (Ok(mru), Ok(encoders), Ok(load_cells), ra) => Self {
                mru,
                encoders,
                load_cells,
                rope_angle: ra.ok(),
                load_imu: None,
            },
            _ => unreachable!("the typical figures are valid"),
        }
    }

    /// The same suite with the MRU measuring the acceleration of `point` (ship coordinates;
    /// its per-channel errors kept, [`Mru::with_point`]).
    ///
    /// # Errors
    /// [`ParamError`] for a non-finite point.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let s = SensorSuite::<f64>::perfect().with_mru_point(nalgebra::Vector3::z()).unwrap();
    /// assert_eq!(s.mru().spec().point.z, 1.0);
    /// ```
    pub fn with_mru_point(mut self, point: nalgebra::Vector3<T>) -> Result<Self, ParamError> {
        self.mru = self.mru.with_point(point)?;
        Ok(self)
    }

    /// The same suite with its MRU replaced (per-axis errors: [`Mru::with_channel`],
    /// [`Mru::with_misalignment`]).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let s = SensorSuite::<f64>::typical(1);
    /// let b = s.mru().channel_specs()[0].with_bias(0.5_f64.to_radians()).unwrap();
    /// let s = s.with_mru(s.mru().with_channel(MruChannel::AngleX, b));
    /// assert_eq!(s.mru().channel_specs()[0].bias(), 0.5_f64.to_radians());
    /// assert_eq!(s.mru().channel_specs()[1].bias(), 0.0);
    /// ```
    #[must_use]
    pub fn with_mru(mut self, mru: Mru<T>) -> Self {
        self.mru = mru;
        self
    }

    /// The same suite with its encoders replaced (per-line errors:
    /// [`Encoders::with_line_length`]).
    #[must_use]
    pub fn with_encoders(mut self, encoders: Encoders<T>) -> Self {
        self.encoders = encoders;
        self
    }

    /// The same suite with its load cells replaced (per-cell errors: [`LoadCells::with_cell`]).
    #[must_use]
    pub fn with_load_cells(mut self, load_cells: LoadCells<T>) -> Self {
        self.load_cells = load_cells;
        self
    }

    /// The same suite with its rope-angle sensor replaced (`None`: not fitted).
    #[must_use]
    pub fn with_rope_angle(mut self, rope_angle: Option<RopeAngleSensor<T>>) -> Self {
        self.rope_angle = rope_angle;
        self
    }

    /// The same suite with a load-mounted IMU (`None`: not fitted, the default of every
    /// constructor). Its readings need the load's truth: [`SensorSuite::sample_with_load`].
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let imu = LoadImu::<f64>::typical(nalgebra::Vector3::zeros(), 9);
    /// let s = SensorSuite::typical(1).with_load_imu(Some(imu));
    /// assert_eq!(s.load_imu().unwrap().spec(), imu.spec());
    /// ```
    #[must_use]
    pub fn with_load_imu(mut self, imu: Option<LoadImu<T>>) -> Self {
        self.load_imu = imu;
        self
    }

    /// The load-mounted IMU, if fitted.
    #[must_use]
    pub fn load_imu(&self) -> Option<&LoadImu<T>> {
        self.load_imu.as_ref()
    }

    /// The load-mounted IMU, if fitted, mutable (its heading availability input:
    /// [`LoadImu::set_heading_available`]).
    #[must_use]
    pub fn load_imu_mut(&mut self) -> Option<&mut LoadImu<T>> {
        self.load_imu.as_mut()
    }

    /// The same suite with one noise stream per channel in every sensor: channel `k` of a
    /// sensor of seed `s` draws from `NoiseSource::new(s).fork(k)`, the sensor seeds being those
    /// of the suite ([`SensorSuite::typical`]: `NoiseSource::new(seed).fork(i).next_u64()` for
    /// the MRU, encoders, load cells, rope-angle sensor, `i = 0..3`). A run stays reproducible
    /// from the suite's one seed, and changing one channel's errors leaves the noise of every
    /// other channel as it was. The noise sequences differ from those of the default (one stream
    /// per sensor).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let truth = Truth::at_rest(1.2, 245.0);
    /// let mut a = SensorSuite::<f64>::typical(5).with_channel_streams();
    /// let mut b = SensorSuite::<f64>::typical(5).with_channel_streams();
    /// let c = b.load_cells().cell_specs()[0].with_bias(3.0).unwrap();
    /// b = b.with_load_cells(b.load_cells().with_cell(0, c).unwrap());
    /// for k in 0..3 {
    ///     let t = k as f64 * 0.01; // the load cells' output appears one sample late
    ///     let (ra, rb) = (a.sample(t, &truth).unwrap(), b.sample(t, &truth).unwrap());
    ///     assert_eq!(ra.encoders, rb.encoders);
    ///     if let (Some(ca), Some(cb)) = (ra.load_cells, rb.load_cells) {
    ///         assert_eq!(ca.taglines, cb.taglines); // the other cells' noise unchanged
    ///         assert!((cb.hoist - ca.hoist - 3.0).abs() < 0.02); // the bias, to the ADC step
    ///     }
    /// }
    /// ```
    #[must_use]
    pub fn with_channel_streams(mut self) -> Self {
        self.mru = self.mru.with_channel_streams();
        self.encoders = self.encoders.with_channel_streams();
        self.load_cells = self.load_cells.with_channel_streams();
        self.rope_angle = self.rope_angle.map(RopeAngleSensor::with_channel_streams);
        self
    }

    /// The same suite without the rope-angle sensor.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// assert!(SensorSuite::<f64>::typical(1).without_rope_angle().rope_angle().is_none());
    /// ```
    #[must_use]
    pub fn without_rope_angle(mut self) -> Self {
        self.rope_angle = None;
        self
    }

    /// The MRU.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let s = SensorSuite::<f64>::typical(1);
    /// assert_eq!(s.mru().timing().rate_hz(), Some(100.0));
    /// assert_eq!(s.encoders().timing().latency_samples(), 0);
    /// assert_eq!(s.load_cells().hoist_spec().sigma(), 1.0);
    /// assert_eq!(s.rope_angle().unwrap().timing().latency_samples(), 2);
    /// ```
    #[must_use]
    pub fn mru(&self) -> &Mru<T> {
        &self.mru
    }
    /// The encoders (example: [`SensorSuite::mru`]).
    #[must_use]
    pub fn encoders(&self) -> &Encoders<T> {
        &self.encoders
    }
    /// The load cells (example: [`SensorSuite::mru`]).
    #[must_use]
    pub fn load_cells(&self) -> &LoadCells<T> {
        &self.load_cells
    }
    /// The rope-angle sensor, if fitted (example: [`SensorSuite::mru`]).
    #[must_use]
    pub fn rope_angle(&self) -> Option<&RopeAngleSensor<T>> {
        self.rope_angle.as_ref()
    }

    /// Samples every sensor at `t`; `Some` when at least one has a new output (the others'
    /// latest outputs are held), `None` otherwise. Call it every control tick.
    ///
    /// # Example
    /// See [`SensorSuite`].
    pub fn sample(&mut self, t: T, truth: &Truth<T>) -> Option<Readings<T>> {
        self.sample_with_load(t, truth, None)
    }

    /// [`SensorSuite::sample`] with the load's truth for the load IMU (`None`, or no IMU
    /// fitted: the IMU is not sampled, its readings held). Without a load IMU it is
    /// [`SensorSuite::sample`] exactly.
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*; use nalgebra::{UnitQuaternion, Vector3};
    /// let imu = LoadImu::<f64>::typical(Vector3::zeros(), 9);
    /// let mut s = SensorSuite::perfect().with_load_imu(Some(imu));
    /// let load = LoadTruth::still(UnitQuaternion::identity(), 9.81);
    /// let mut n = 0;
    /// for k in 0..30 {
    ///     let r = s.sample_with_load(k as f64 * 0.01, &Truth::at_rest(1.2, 245.0), Some(&load)).unwrap();
    ///     n += usize::from(r.fresh.load_imu);
    /// }
    /// assert_eq!(n, 29); // 100 Hz, one sample late
    /// ```
    pub fn sample_with_load(
        &mut self,
        t: T,
        truth: &Truth<T>,
        load: Option<&LoadTruth<T>>,
    ) -> Option<Readings<T>> {
        let imu_out = match (self.load_imu.as_mut(), load) {
            (Some(imu), Some(load)) => Some(imu.sample(t, load)),
            _ => None,
        };
        let fresh = Fresh {
            mru: self.mru.sample(t, &truth.ship).is_some(),
            encoders: self
                .encoders
                .sample(t, &truth.line_lengths, &truth.line_rates)
                .is_some(),
            load_cells: self.load_cells.sample(t, &truth.tensions).is_some(),
            rope_angle: match self.rope_angle.as_mut() {
                Some(s) => s.sample(t, truth.swing[0], truth.swing[1]).is_some(),
                None => false,
            },
            load_imu: imu_out.is_some_and(|o| o.imu.is_some()),
            heading: imu_out.is_some_and(|o| o.heading.is_some()),
        };
        fresh.any().then(|| Readings {
            t,
            mru: self.mru.latest(),
            encoders: self.encoders.latest(),
            load_cells: self.load_cells.latest(),
            rope_angle: self.rope_angle.as_ref().and_then(RopeAngleSensor::latest),
            load_imu: self.load_imu.as_ref().and_then(LoadImu::latest_imu),
            heading: self.load_imu.as_ref().and_then(LoadImu::latest_heading),
            fresh,
        })
    }

    /// Restarts every sensor (clocks, rings, noise streams).
    ///
    /// # Example
    /// ```
    /// # use ttas::sensors::*;
    /// let mut s = SensorSuite::<f64>::typical(3);
    /// let a = s.sample(0.0, &Truth::at_rest(1.2, 245.0));
    /// s.reset();
    /// assert_eq!(s.sample(0.0, &Truth::at_rest(1.2, 245.0)), a);
    /// ```
    pub fn reset(&mut self) {
        self.mru.reset();
        self.encoders.reset();
        self.load_cells.reset();
        if let Some(s) = self.rope_angle.as_mut() {
            s.reset();
        }
        if let Some(s) = self.load_imu.as_mut() {
            s.reset();
        }
    }
}
