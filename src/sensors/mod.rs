//! Sensor models: what a real crane measures, at what rate, how late and how badly.
//!
//! Each sensor samples the truth at its own rate, and every channel reads
//!
//! ```text
//! y_k = Q( (1 + s)·x(t_k) + b + n_k ),   Q(v) = q·round(v / q)
//! n_k = σ w_k  (white)   or   n_k = a n_{k−1} + σ √(1 − a²) w_k,  a = exp(−4 B (t_k − t_{k−1}))
//! ```
//!
//! (scale-factor error `s`, bias `b`, noise of standard deviation `σ`, white or coloured by a
//! noise-equivalent bandwidth `B` — a data sheet's density `N` gives `σ = N √B` —, quantisation
//! step `q`, `w_k ~ N(0, 1)`: [`ChannelSpec`]). Each channel has its own error model (per-axis,
//! per-line, per-cell: [`Mru::with_channel`], [`Encoders::with_line_length`],
//! [`LoadCells::with_cell`]), and the MRU a mounting misalignment ([`Mru::with_misalignment`]).
//! The output of sample `k` appears `N` samples later (latency in whole samples of the
//! sensor's own clock, [`Timing`]; [`Timing::from_latency_seconds`] rounds seconds to the
//! nearest sample), through a fixed ring of [`LATENCY_CAPACITY`] samples ([`Sensor`]). The
//! noise is [`NoiseSource`]: xoshiro256** seeded by SplitMix64, normals by the polar method
//! with a portable logarithm — the same sequence on every platform for the same seed; one
//! stream per sensor, or one per channel ([`SensorSuite::with_channel_streams`]). The error
//! models, the discrete-time noise and the seeding are described in `docs/sensing.md`.
//!
//! Sensors ([`SensorSuite`] bundles them, [`SensorSuite::typical`] states the figures):
//! - [`Mru`] — ship attitude `θ1x, θ1y`, their rates, the acceleration of its point;
//! - [`Encoders`] — hoist and tagline lengths `[l, L1, L2, L3]`, optionally their speeds;
//! - [`LoadCells`] — `[F_R, T1, T2, T3]`;
//! - [`RopeAngleSensor`] (optional) — `θ, ψ`; no rate sensor exists: rates are estimated
//!   ([`crate::estimation`]);
//! - [`LoadImu`] (optional, on a rigid load) — gyro, accelerometer and heading reference
//!   from a [`LoadTruth`] ([`SensorSuite::with_load_imu`], [`SensorSuite::sample_with_load`]).
//!
//! Nothing here allocates; all state is fixed-size and `Copy`. A closed loop calls
//! [`SensorSuite::sample`] with the [`Truth`] at every control tick and hands the
//! [`Readings`] to the estimators:
//!
//! ```text
//! every tick t:  truth    = Truth::from_model(&model, t, &q, &applied_tensions)?
//!                readings = suite.sample(t, &truth)          // None: nothing new, hold the command
//!                estimate = estimator.update(&readings)?      // crate::estimation::Estimator
//!                m        = estimator.measurement(&estimate, &readings)
//!                command  = law.command(&m)                   // crate::control::TensionLaw
//! ```

mod channel;
pub mod encoder;
pub mod imu;
pub mod load_cell;
pub mod mru;
mod noise;
pub mod rope_angle;
pub mod suite;

pub use channel::{ChannelSpec, Sensor, Stamped, Timing};
pub use encoder::{EncoderReading, Encoders};
pub use imu::{
    HeadingOutages, HeadingReading, ImuReading, LoadImu, LoadImuOutput, LoadImuSpec, LoadTruth,
};
pub use load_cell::{LoadCellReading, LoadCells};
pub use mru::{Mru, MruChannel, MruReading, MruSpec};
pub use noise::{exp_neg, ln, splitmix64, NoiseSource};
pub use rope_angle::{RopeAngleReading, RopeAngleSensor};
pub use suite::{Fresh, Readings, SensorSuite, Truth};

/// Latency ring capacity of the suite's sensors, in samples (the default `CAP` of [`Sensor`]).
///
/// # Example
/// ```
/// use ttas::sensors::{Mru, MruSpec, Timing, LATENCY_CAPACITY};
/// let too_late = Timing::new(100.0_f64, LATENCY_CAPACITY + 1).unwrap();
/// assert!(Mru::new(MruSpec::perfect(), too_late, 0).is_err());
/// ```
pub const LATENCY_CAPACITY: usize = 16;
