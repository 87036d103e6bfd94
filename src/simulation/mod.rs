//! Closed-loop simulation: a payload model on the moving crane with its winches, a tension law
//! sampled and held at a fixed controller rate (or evaluated continuously), the sensors and the
//! loop latency between them, the ODE integrators, and the model's events — written once, in
//! the engine [`Plant`], which every front end drives ([`simulate`], the CLI, the C ABI, the
//! FMUs).
//!
//! ```text
//! k = 0, 1, …:   measure at t_k → law → command (acts on [t_k+n, t_k+n+1), n the loop latency)
//!                stop if an ending event already holds at t_k (F_R ≤ F_R,min, singular angle)
//!                integrate [q, T1, T2, T3] over [t_k, t_k+1], landing on t_k+1 exactly,
//!                with the events of [`SwingEvent`] located on the dense output
//! ```
//!
//! The parts have a home each:
//!
//! | file | what |
//! |---|---|
//! | `plant.rs` | the engine [`Plant`], [`Advance`]: every mode, snapshots (`Clone`) |
//! | `snapshot.rs` | the run state saved and restored: [`PlantState`], [`Restorable`], [`AnyShipState`] |
//! | `system.rs` | the loop's one ODE system and one event set |
//! | `config.rs` | [`SimConfig`], [`Integrator`], [`Actuators`], [`LawEvaluation`] |
//! | `sensing.rs` | what the law sees and how late its command acts: [`Sensing`], [`MAX_LOOP_LATENCY_SAMPLES`] |
//! | `events.rs` | [`SwingEvent`] |
//! | `sample.rs` | [`Sample`] |
//! | `report.rs` | [`SimReport`], [`StopReason`], [`SimError`] |
//! | `run.rs` | [`simulate`], the whole-run driver |
//! | `measured.rs` | a measured run: [`measure`] over a [`Window`], its [`MeasuredRun`] and the [`Reductions`] against the uncontrolled twin |
//! | `columns.rs` | a run's output columns (name, unit, long name, value) and its logged events: [`columns`] |
//! | `continuous.rs` | [`ContinuousLaw`], the continuous law's raw right-hand side on its own |
//!
//! The payload is behind a seam ([`crate::swing::PayloadModel`]): the loop knows its state
//! dimension, its right-hand side given the crane's points and the tensions, its events and its
//! outputs, not that it is a point with two rope angles.
//!
//! Tension commands at `T_min` or `T_max` are counted at the sample instants (commands are
//! piecewise constant, so that is exact). Nothing here allocates: the observer receives each
//! [`Sample`] by reference.

mod any_plant;
pub mod columns;
mod config;
mod continuous;
mod events;
mod measured;
mod plant;
mod report;
mod run;
mod sample;
mod sensing;
mod snapshot;
mod system;

pub use any_plant::{AnyPlant, AnyPlantState};
pub use config::{Actuators, Integrator, LawEvaluation, SimConfig};
pub use continuous::ContinuousLaw;
pub use events::SwingEvent;
pub use measured::{measure, Centre, MeasuredRun, Reductions, Window};
pub use plant::{Advance, Plant};
pub use report::{SimError, SimReport, StopReason};
pub use run::simulate;
pub use sample::Sample;
#[cfg(feature = "serde")]
pub(crate) use sensing::check_loop_jitter;
pub use sensing::{BusTiming, LoadAttitudeStatus, Sensing, MAX_LOOP_LATENCY_SAMPLES};
pub use snapshot::{AnyShipState, PlantState, Restorable};
