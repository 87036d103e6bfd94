//! Snapshots of a running plant: [`Plant::save_state`] returns a [`PlantState`], which
//! [`Plant::restore_state`] puts back into the same plant or into another plant of the same
//! configuration; stepping on from there gives the samples the original gave, bit for bit.
//!
//! ```text
//! a plant = configuration (fixed at Plant::new)         + run state (changes as it runs)
//!           SimConfig, the crane, the ship source's       the engine's loop state: the integrated
//!           fixed part (a sea's harmonics, a record),     state, time and sample count, the
//!           the payload model's fixed part (mass,         integrator (its step-size controller
//!           gravity)                                      included), the sensors with their
//!                                                         noise generators and latency rings, the
//!                                                         estimator, the loop-latency ring, the
//!                                                         held and pending commands, the event
//!                                                         counters and report tallies, the cached
//!                                                         outputs; the ship source's and the
//!                                                         model's mutable part (Restorable)
//! PlantState = run state + a fingerprint of the configuration (SimConfig and crane)
//! ```
//!
//! A [`PlantState`] holds the run state only: it is small (a few kB with a sensor suite), its
//! size does not depend on the ship source, and saving one does not allocate. Restoring checks
//! the fingerprint (a 64-bit FNV-1a hash of the configuration's and the crane's `Debug` text,
//! which writes every parameter with round-trip precision) and refuses a state saved by a plant
//! of another configuration or crane with [`SimError::State`], as it refuses a state that no
//! plant of this configuration can be in (another integrator, a latency ring index out of range).
//! A plant clone ([`Plant`] is `Clone`) is the other snapshot: complete, but it copies the ship
//! source too (a recorded motion, a sea's harmonics).
//!
//! What a state does not hold:
//! - the memo of the ship motion: it answers a repeated time with the source's own answer, bit
//!   for bit, so it changes no result; a restore clears it;
//! - the tension law's memory: the law is the caller's. Clone it beside the state
//!   ([`crate::control::TensionLaw`] implementations are `Clone`), or save its memory
//!   ([`crate::control::Tracking::memory`]);
//! - the fixed parts of the ship source and the model, which a restore leaves as they are (the
//!   mutable parts are [`Restorable::State`]; the fingerprint covers the configuration and the
//!   crane, not the ship's or the payload's parameters: embedders that change those hash them
//!   too, as the C ABI and the FMUs do).
//!
//! With the `serde` feature a [`PlantState`] is `Serialize` and `Deserialize` (a state in any
//! serde format; the C ABI and the FMUs write CBOR), and so are the engine's parts it holds (the
//! integrators, the sensors, the estimator, the meters): their parameters deserialise through
//! their validating constructors, their running values as written. JSON has no NaN or
//! infinity: a state that holds one (a non-finite reading of a sensor) needs a format that has
//! them, such as CBOR.

use core::fmt::{self, Write};

use super::plant::Plant;
use super::report::{SimError, StopReason};
use super::sample::Sample;
use crate::scalar::Scalar;
use crate::ship::{
    AnyShip, HeldMotion, ShipMotion, ShipMotionSource, SineExcitation, TabulatedMotion,
};
use crate::swing::{HoistProfile, PayloadModel, PointMass, RigidBody};

#[cfg(feature = "std")]
use crate::ship::{RecordedMotion, VesselMotion};

/// The part of a ship-motion source or a payload model that can change while a plant runs
/// (through [`Plant::update_ship`] or [`Plant::update_model`]), which a [`PlantState`] carries.
///
/// | type | `State` |
/// |---|---|
/// | [`HeldMotion`] | its sample `(t0, motion)` |
/// | [`ShipMotion`], [`SineExcitation`] | the value itself (small, `Copy`) |
/// | [`AnyShip`] | [`AnyShipState`]: the kind, with the sample or the value above |
/// | `RecordedMotion`, `VesselMotion`, [`TabulatedMotion`] | `()`: fixed at construction |
/// | [`PointMass`] | its [`HoistProfile`] ([`PointMass::set_hoist`]) |
///
/// # Example
/// ```
/// use ttas::ship::{HeldMotion, ShipMotion};
/// use ttas::simulation::Restorable;
/// let mut held = HeldMotion::new(0.0_f64, ShipMotion::at_rest());
/// let saved = held.save();
/// let mut tilted = ShipMotion::at_rest();
/// tilted.angle.x = 0.1;
/// held.set(1.0, tilted);
/// held.restore(&saved)?;
/// assert_eq!(held.sample(), (0.0, ShipMotion::at_rest()));
/// # Ok::<(), ttas::simulation::SimError>(())
/// ```
pub trait Restorable<T: Scalar> {
    /// The mutable part.
    type State: Clone + fmt::Debug + PartialEq;
    /// The mutable part now.
    fn save(&self) -> Self::State;
    /// Sets the mutable part to `state`.
    ///
    /// # Errors
    /// [`SimError::State`] when `state` cannot be this value's (another kind of source); the
    /// value is then unchanged.
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError>;
}

impl<T: Scalar> Restorable<T> for HeldMotion<T> {
    type State = (T, ShipMotion<T>);
    fn save(&self) -> Self::State {
        self.sample()
    }
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError> {
        self.set(state.0, state.1);
        Ok(())
    }
}

impl<T: Scalar> Restorable<T> for ShipMotion<T> {
    type State = ShipMotion<T>;
    fn save(&self) -> Self::State {
        *self
    }
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError> {
        *self = *state;
        Ok(())
    }
}

impl<T: Scalar> Restorable<T> for SineExcitation<T> {
    type State = SineExcitation<T>;
    fn save(&self) -> Self::State {
        *self
    }
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError> {
        *self = *state;
        Ok(())
    }
}

/// Sources fixed at construction: nothing to save.
#[cfg(feature = "std")]
macro_rules! fixed_source {
    ($($ty:ty),*) => {$(
        impl<T: Scalar> Restorable<T> for $ty {
            type State = ();
            fn save(&self) -> Self::State {}
            fn restore(&mut self, _state: &Self::State) -> Result<(), SimError> {
                Ok(())
            }
        }
    )*};
}

#[cfg(feature = "std")]
fixed_source!(RecordedMotion<T>, VesselMotion<T>);

impl<T: Scalar, S: AsRef<[crate::ship::MotionNode<T>]>> Restorable<T> for TabulatedMotion<T, S> {
    type State = ();
    fn save(&self) -> Self::State {}
    fn restore(&mut self, _state: &Self::State) -> Result<(), SimError> {
        Ok(())
    }
}

/// The mutable part of an [`AnyShip`]: its kind, with the held sample of
/// [`AnyShip::Held`] or the value of [`AnyShip::Sine`]. Restoring into a source of another kind
/// is refused.
///
/// # Example
/// ```
/// use ttas::ship::{AnyShip, SineExcitation};
/// use ttas::simulation::{AnyShipState, Restorable};
/// let sine = SineExcitation::<f64>::paper_condition(1)?;
/// assert_eq!(AnyShip::Sine(sine).save(), AnyShipState::Sine(sine));
/// assert!(AnyShip::<f64>::Still.restore(&AnyShipState::Sine(sine)).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum AnyShipState<T: Scalar> {
    /// [`AnyShip::Still`].
    Still,
    /// [`AnyShip::Sine`] and its value.
    Sine(SineExcitation<T>),
    /// `AnyShip::Vessel` (fixed).
    Vessel,
    /// `AnyShip::Table` (fixed).
    Table,
    /// `AnyShip::Recorded` (fixed).
    Recorded,
    /// [`AnyShip::Held`] and its sample `(t0, motion)`.
    Held(T, ShipMotion<T>),
}

impl<T: Scalar> Restorable<T> for AnyShip<T> {
    type State = AnyShipState<T>;
    fn save(&self) -> Self::State {
        match self {
            AnyShip::Still => AnyShipState::Still,
            AnyShip::Sine(s) => AnyShipState::Sine(*s),
            #[cfg(feature = "std")]
            AnyShip::Vessel(_) => AnyShipState::Vessel,
            #[cfg(feature = "std")]
            AnyShip::Recorded(_) => AnyShipState::Recorded,
            AnyShip::Table(_) => AnyShipState::Table,
            AnyShip::Held(h) => {
                let (t0, m) = h.sample();
                AnyShipState::Held(t0, m)
            }
        }
    }
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError> {
        match (self, state) {
            (AnyShip::Sine(s), AnyShipState::Sine(v)) => *s = *v,
            (AnyShip::Held(h), AnyShipState::Held(t0, m)) => h.set(*t0, *m),
            (AnyShip::Still, AnyShipState::Still) | (AnyShip::Table(_), AnyShipState::Table) => {}
            #[cfg(feature = "std")]
            (AnyShip::Vessel(_), AnyShipState::Vessel)
            | (AnyShip::Recorded(_), AnyShipState::Recorded) => {}
            _ => {
                return Err(SimError::State {
                    what: "it was saved by a plant with another kind of ship motion",
                })
            }
        }
        Ok(())
    }
}

impl<T: Scalar> Restorable<T> for PointMass<T> {
    type State = HoistProfile<T>;
    fn save(&self) -> Self::State {
        *self.hoist()
    }
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError> {
        self.set_hoist(*state);
        Ok(())
    }
}

/// The rigid body's mutable part is its hoist profile, as the point mass's (the load, the rope
/// model and the stabilisation gains are parameters, fixed for a run).
impl<T: Scalar> Restorable<T> for RigidBody<T> {
    type State = HoistProfile<T>;
    fn save(&self) -> Self::State {
        *self.hoist()
    }
    fn restore(&mut self, state: &Self::State) -> Result<(), SimError> {
        self.set_hoist(*state);
        Ok(())
    }
}

/// The run state of a [`Plant`] (see the [module docs](crate::simulation)): what [`Plant::save_state`]
/// saves and [`Plant::restore_state`] restores. `S` and `M` are the plant's ship source and
/// payload model, `Q` and `N` its state dimensions. Always `Clone`; with the `serde` feature
/// `Serialize` and `Deserialize`.
///
/// # Example
/// See [`Plant::save_state`].
pub struct PlantState<
    T: Scalar,
    S: Restorable<T>,
    M: Restorable<T> = PointMass<T>,
    const Q: usize = 4,
    const N: usize = 7,
> {
    pub(super) fingerprint: u64,
    pub(super) ship: S::State,
    pub(super) model: M::State,
    pub(super) run: super::plant::LoopState<T, Q, N>,
}

impl<T: Scalar, S: Restorable<T>, M: Restorable<T>, const Q: usize, const N: usize> Clone
    for PlantState<T, S, M, Q, N>
{
    fn clone(&self) -> Self {
        Self {
            fingerprint: self.fingerprint,
            ship: self.ship.clone(),
            model: self.model.clone(),
            run: self.run.clone(),
        }
    }
}

impl<T: Scalar, S: Restorable<T>, M: Restorable<T>, const Q: usize, const N: usize> fmt::Debug
    for PlantState<T, S, M, Q, N>
{
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PlantState")
            .field("t", &self.run.t)
            .field("steps", &self.run.k)
            .field("fingerprint", &self.fingerprint)
            .field("ship", &self.ship)
            .field("model", &self.model)
            .finish_non_exhaustive()
    }
}

impl<T: Scalar, S: Restorable<T>, M: Restorable<T>, const Q: usize, const N: usize>
    PlantState<T, S, M, Q, N>
{
    /// The plant's time when the state was saved \[s\] (example: [`Plant::save_state`]).
    #[must_use]
    pub fn time(&self) -> T {
        self.run.t
    }

    /// Completed sample intervals when the state was saved.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.run.k
    }

    /// The stop reason of the saved plant, `None` while it ran.
    #[must_use]
    pub fn stopped(&self) -> Option<StopReason<T>> {
        self.run.stop
    }

    /// The saved plant's sample.
    #[must_use]
    pub fn sample(&self) -> &Sample<T> {
        &self.run.sample
    }

    /// The ship source's mutable part ([`Restorable::State`]).
    #[must_use]
    pub fn ship(&self) -> &S::State {
        &self.ship
    }

    /// The payload model's mutable part ([`Restorable::State`]).
    #[must_use]
    pub fn model(&self) -> &M::State {
        &self.model
    }

    /// The fingerprint of the saving plant's configuration and crane (see the
    /// [module docs](crate::simulation)).
    #[must_use]
    pub fn fingerprint(&self) -> u64 {
        self.fingerprint
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::scalar::Scalar;
    use crate::simulation::plant::LoopState;
    use crate::simulation::snapshot::{PlantState, Restorable};

    #[derive(Serialize, Deserialize)]
    #[serde(rename = "PlantState", deny_unknown_fields)]
    struct Repr<SS, MS, R> {
        fingerprint: u64,
        ship: SS,
        model: MS,
        run: R,
    }

    /// `serde` (feature `serde`): `{fingerprint, ship, model, run}`; `run` holds the engine's
    /// loop state field by field.
    impl<T, S, M, const Q: usize, const N: usize> Serialize for PlantState<T, S, M, Q, N>
    where
        T: Scalar + Serialize,
        S: Restorable<T>,
        M: Restorable<T>,
        S::State: Serialize,
        M::State: Serialize,
    {
        fn serialize<Se: Serializer>(&self, serializer: Se) -> Result<Se::Ok, Se::Error> {
            Repr {
                fingerprint: self.fingerprint,
                ship: &self.ship,
                model: &self.model,
                run: &self.run,
            }
            .serialize(serializer)
        }
    }

    impl<'de, T, S, M, const Q: usize, const N: usize> Deserialize<'de> for PlantState<T, S, M, Q, N>
    where
        T: Scalar + Deserialize<'de>,
        S: Restorable<T>,
        M: Restorable<T>,
        S::State: Deserialize<'de>,
        M::State: Deserialize<'de>,
    {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            let r = Repr::<S::State, M::State, LoopState<T, Q, N>>::deserialize(deserializer)?;
            Ok(Self {
                fingerprint: r.fingerprint,
                ship: r.ship,
                model: r.model,
                run: r.run,
            })
        }
    }
}

/// FNV-1a (64 bit) of the text written into it.
pub(super) struct Fingerprint(u64);

impl Fingerprint {
    pub(super) fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    pub(super) fn finish(&self) -> u64 {
        self.0
    }
}

impl Write for Fingerprint {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for b in s.bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
        Ok(())
    }
}

impl<T, S, M, const Q: usize, const N: usize> Plant<T, S, M, Q, N>
where
    T: Scalar,
    S: ShipMotionSource<T> + Restorable<T>,
    M: PayloadModel<T, Q> + Restorable<T>,
{
    /// The run state now (see the [module docs](crate::simulation)): restore it with
    /// [`Plant::restore_state`] into this plant or another of the same configuration. Does not
    /// allocate.
    ///
    /// # Example
    /// ```
    /// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
    /// use ttas::simulation::{Plant, SimConfig, SimError};
    /// use ttas::swing::{HoistProfile, SwingModel, SwingState};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
    /// let config = SimConfig::paper(10.0)?;
    /// let mut plant = Plant::new(model.clone(), SwingState::zeros(), &config)?;
    /// for _ in 0..20 { plant.step([25.0; 3])?; }
    /// let saved = plant.save_state();
    /// assert_eq!(saved.time(), plant.time());
    /// for _ in 0..30 { plant.step([30.0; 3])?; }
    /// let later = *plant.sample();
    /// // Back to 0.4 s: the same 30 steps give the same sample, bit for bit.
    /// plant.restore_state(&saved)?;
    /// for _ in 0..30 { plant.step([30.0; 3])?; }
    /// assert_eq!(*plant.sample(), later);
    /// // Into a fresh plant of the same configuration, too; not into another one.
    /// let mut fresh = Plant::new(model.clone(), SwingState::zeros(), &config)?;
    /// fresh.restore_state(&saved)?;
    /// assert_eq!(fresh.time(), saved.time());
    /// let other = SimConfig::paper(10.0)?.with_sample_period(0.01)?;
    /// let mut other = Plant::new(model, SwingState::zeros(), &other)?;
    /// assert!(matches!(other.restore_state(&saved), Err(SimError::State { .. })));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn save_state(&self) -> PlantState<T, S, M, Q, N> {
        PlantState {
            fingerprint: self.fingerprint,
            ship: self.ship.inner().save(),
            model: self.model.save(),
            run: self.s.clone(),
        }
    }

    /// Puts the plant into the saved run state `state` (see the [module docs](crate::simulation)): stepped
    /// on, it gives the samples the saving plant gave from there. Does not allocate.
    ///
    /// # Errors
    /// [`SimError::State`] when `state` was saved by a plant of another configuration or crane
    /// (the fingerprints differ), with another kind of ship source, or holds what no plant of
    /// this configuration holds (another integrator, a latency ring index out of range, a time
    /// that is not finite); the plant is then unchanged.
    ///
    /// # Example
    /// See [`Plant::save_state`].
    pub fn restore_state(&mut self, state: &PlantState<T, S, M, Q, N>) -> Result<(), SimError> {
        if state.fingerprint != self.fingerprint {
            return Err(SimError::State {
                what: "it was saved by a plant of another configuration or crane",
            });
        }
        self.s.check_fits(&state.run)?;
        if self.load.is_some() {
            return Err(SimError::State {
                what: "this plant runs a load attitude filter (a rigid load with a load IMU), \
                       which a saved state does not hold",
            });
        }
        let old_ship = self.ship.inner().save();
        // `inner_mut` clears the memo of the ship motion.
        self.ship.inner_mut().restore(&state.ship)?;
        if let Err(e) = self.model.restore(&state.model) {
            let _ = self.ship.inner_mut().restore(&old_ship);
            return Err(e);
        }
        self.s = state.run.clone();
        Ok(())
    }
}

/// The fingerprint of a plant's configuration and crane.
pub(super) fn fingerprint<T: Scalar>(
    config: &super::config::SimConfig<T>,
    crane: &crate::crane::Crane<T>,
    q: usize,
    n: usize,
) -> u64 {
    let mut f = Fingerprint::new();
    let _ = write!(f, "{config:?}|{crane:?}|{q}|{n}");
    f.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{AllocationSettings, LineDamper, TensionLaw, Tracking, TrackingGains};
    use crate::crane::Crane;
    use crate::estimation::EstimatorSettings;
    use crate::payload::Payload;
    use crate::sensors::SensorSuite;
    use crate::simulation::{Actuators, Integrator, LawEvaluation, Sensing, SimConfig};
    use crate::statics::TensionBounds;
    use crate::swing::{SwingModel, SwingState};
    use std::vec::Vec;

    fn model(condition: u8) -> SwingModel<f64, AnyShip<f64>> {
        SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            AnyShip::Sine(SineExcitation::paper_condition(condition).unwrap()),
        )
    }

    fn sensed(seed: u64) -> Sensing<f64> {
        Sensing::perfect().with_suite(SensorSuite::typical(seed), EstimatorSettings::paper())
    }

    fn tracking() -> Tracking<f64> {
        let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
        Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap()
    }

    /// Steps `plant` under `law` `n` times; the samples.
    fn run<L: TensionLaw<f64>>(
        plant: &mut Plant<f64, AnyShip<f64>>,
        law: &mut L,
        n: usize,
    ) -> Vec<Sample<f64>> {
        (0..n)
            .map(|_| {
                plant.step_law(law).unwrap();
                *plant.sample()
            })
            .collect()
    }

    /// Every mode of the loop: a state saved at a sample and restored (into the same plant
    /// and into a fresh one) steps on as a clone taken there, bit for bit (`==` on the
    /// samples: no NaN in these runs), with sensing and noise on and a loop latency.
    #[allow(clippy::float_cmp)] // exact values are meant
    #[test]
    fn a_restored_state_steps_on_as_the_clone() {
        let base = SimConfig::paper(10.0).unwrap();
        let configs = [
            base.with_sensing(sensed(5))
                .with_loop_latency(0.06)
                .unwrap(),
            base.with_integrator(Integrator::Rk4 { step: 2e-3 })
                .unwrap()
                .with_sensing(sensed(9)),
            base.with_actuators(Actuators::Ideal),
            base.with_law_evaluation(LawEvaluation::Continuous),
            base.with_law_evaluation(LawEvaluation::Continuous)
                .with_actuators(Actuators::Ideal),
        ];
        for (i, config) in configs.iter().enumerate() {
            let continuous = config.law_evaluation() == LawEvaluation::Continuous;
            let x0 = SwingState::new(0.05, 0.02, 0.0, 0.0);
            let mut plant = Plant::new(model(3), x0, config).unwrap();
            let mut fresh = Plant::new(model(3), x0, config).unwrap();
            let damper = LineDamper::new(20.0, 60.0, TensionBounds::actuator_default()).unwrap();
            let (mut a, mut b) = (tracking(), damper);
            let first: Vec<Sample<f64>> = if continuous {
                run(&mut plant, &mut b.clone(), 40)
            } else {
                run(&mut plant, &mut a, 40)
            };
            let saved = plant.save_state();
            let (clone, law_a, law_b) = (plant.clone(), a, b);
            let later = if continuous {
                run(&mut plant, &mut b, 60)
            } else {
                run(&mut plant, &mut a, 60)
            };
            for target in [&mut plant, &mut fresh] {
                target.restore_state(&saved).unwrap();
                let (mut a, mut b) = (law_a, law_b);
                let again = if continuous {
                    run(target, &mut b, 60)
                } else {
                    run(target, &mut a, 60)
                };
                assert_eq!(again, later, "config {i}");
                assert_eq!(target.report(), {
                    let mut c = clone.clone();
                    let (mut a, mut b) = (law_a, law_b);
                    if continuous {
                        run(&mut c, &mut b, 60);
                    } else {
                        run(&mut c, &mut a, 60);
                    }
                    c.report()
                });
            }
            assert!(first.last().unwrap().swing[0] != later.last().unwrap().swing[0]);
        }
    }

    #[allow(clippy::float_cmp)] // exact values are meant
    #[test]
    fn a_state_of_another_configuration_or_ship_is_refused_and_the_plant_kept() {
        let config = SimConfig::paper(10.0).unwrap();
        let mut plant = Plant::new(model(1), SwingState::zeros(), &config).unwrap();
        plant.step([20.0; 3]).unwrap();
        let saved = plant.save_state();
        let cases = [
            config.with_sample_period(0.01).unwrap(),
            config.with_sensing(sensed(1)),
            config.with_actuators(Actuators::Ideal),
            config.with_slack_threshold(1.0).unwrap(),
        ];
        for other in cases {
            let mut p = Plant::new(model(1), SwingState::zeros(), &other).unwrap();
            p.step([30.0; 3]).unwrap();
            let before = *p.sample();
            assert!(matches!(
                p.restore_state(&saved),
                Err(SimError::State { .. })
            ));
            assert_eq!(*p.sample(), before);
        }
        // Another crane.
        let crane = Crane::paper().with_config(crate::crane::CraneConfig::new(0.0, 0.6).unwrap());
        let m = SwingModel::new(
            crane,
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            AnyShip::Sine(SineExcitation::paper_condition(1).unwrap()),
        );
        let mut p = Plant::new(m, SwingState::zeros(), &config).unwrap();
        assert!(p.restore_state(&saved).is_err());
        // Another kind of ship source: refused, the plant unchanged.
        let still = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            AnyShip::Still,
        );
        let mut p = Plant::new(still, SwingState::zeros(), &config).unwrap();
        let before = *p.sample();
        let e = p.restore_state(&saved).unwrap_err();
        assert!(e.to_string().contains("another kind of ship motion"), "{e}");
        assert_eq!(*p.sample(), before);
        assert_eq!(p.time(), 0.0);
    }

    /// The held ship sample and a hoist profile set from outside are part of the state.
    #[allow(clippy::float_cmp)] // exact values are meant
    #[test]
    fn the_held_ship_sample_and_the_hoist_profile_are_restored() {
        let m = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            AnyShip::Held(HeldMotion::new(0.0, ShipMotion::at_rest())),
        );
        let config = SimConfig::paper(10.0).unwrap();
        let mut plant = Plant::new(m, SwingState::zeros(), &config).unwrap();
        let drive = |p: &mut Plant<f64, AnyShip<f64>>, n: usize| -> Vec<Sample<f64>> {
            (0..n)
                .map(|_| {
                    let t = p.time();
                    let motion = ShipMotion::sine_xy(0.05, 0.1, 1.2, t);
                    p.update_ship(|s| {
                        if let AnyShip::Held(h) = s {
                            h.set(t, motion);
                        }
                    })
                    .unwrap();
                    let hoist = HoistProfile::linear_through(t, 1.2 - 0.01 * t, -0.01).unwrap();
                    p.update_model(|pm| pm.set_hoist(hoist)).unwrap();
                    p.step([25.0; 3]).unwrap();
                    *p.sample()
                })
                .collect()
        };
        drive(&mut plant, 30);
        let saved = plant.save_state();
        assert!(matches!(saved.ship(), AnyShipState::Held(t, _) if *t == plant.time() - 0.02));
        assert!(matches!(saved.model(), HoistProfile::Linear { .. }));
        // The plant's sample right after the restore is the saved one, the ship and hoist its.
        let at_save = *plant.sample();
        let later = drive(&mut plant, 20);
        let mut fresh = Plant::new(
            SwingModel::new(
                Crane::paper(),
                Payload::paper(),
                HoistProfile::constant(1.2).unwrap(),
                AnyShip::Held(HeldMotion::new(0.0, ShipMotion::at_rest())),
            ),
            SwingState::zeros(),
            &config,
        )
        .unwrap();
        fresh.restore_state(&saved).unwrap();
        assert_eq!(*fresh.sample(), at_save);
        assert_eq!(fresh.model().hoist(), saved.model());
        assert_eq!(drive(&mut fresh, 20), later);
    }

    #[allow(clippy::float_cmp)] // exact values are meant
    #[test]
    fn hoist_profile_through_a_sample() {
        // Exact at t0 where the representation holds it, whatever l0 becomes.
        for (t0, l, v) in [(30.0, 1.0, 0.05), (2.32, 1.084, -0.05), (0.0, 1.2, 0.0)] {
            let h = HoistProfile::linear_through(t0, l, v).unwrap();
            assert_eq!(h.at(t0), [l, v, 0.0], "{t0} {l} {v}");
        }
        assert!(HoistProfile::linear_through(f64::NAN, 1.0, 0.0).is_err());
        assert!(HoistProfile::linear_through(0.0, 1.0, 1e3).is_err());
        assert!(HoistProfile::linear_through(0.0, 2e3, 0.0).is_err());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn a_state_through_json_restores_the_same_run() {
        let config = SimConfig::paper(10.0)
            .unwrap()
            .with_sensing(sensed(3))
            .with_loop_latency(0.04)
            .unwrap();
        let x0 = SwingState::new(0.05, 0.0, 0.0, 0.0);
        let mut plant = Plant::new(model(2), x0, &config).unwrap();
        let mut law = tracking();
        run(&mut plant, &mut law, 50);
        let saved = plant.save_state();
        let text = serde_json::to_string(&saved).unwrap();
        let back: PlantState<f64, AnyShip<f64>> = serde_json::from_str(&text).unwrap();
        let memory = law.memory();
        let later = run(&mut plant, &mut law, 50);
        let mut fresh = Plant::new(model(2), x0, &config).unwrap();
        fresh.restore_state(&back).unwrap();
        let mut law = tracking();
        law.set_memory(memory).unwrap();
        assert_eq!(run(&mut fresh, &mut law, 50), later);
        // A ring index out of range is refused (edited in the text).
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["run"]["pipeline"]["write"] = serde_json::json!(99);
        let bad: PlantState<f64, AnyShip<f64>> = serde_json::from_value(v).unwrap();
        let e = fresh.restore_state(&bad).unwrap_err();
        assert!(e.to_string().contains("sensing pipeline"), "{e}");
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::simulation::SimConfig;
    use crate::swing::{SwingModel, SwingState};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        /// For any save point and commands: restoring the saved state and stepping equals
        /// stepping the clone taken at the save point, bit for bit.
        #[test]
        fn restore_then_step_equals_the_clone(
            save_at in 0usize..40,
            commands in proptest::collection::vec(proptest::array::uniform3(0.0..120.0_f64), 60),
            theta0 in -0.2..0.2_f64,
        ) {
            let model = SwingModel::new(Crane::paper(), Payload::paper(),
                HoistProfile::constant(1.2).unwrap(), SineExcitation::paper_condition(1).unwrap());
            let config = SimConfig::paper(10.0).unwrap();
            let mut plant = Plant::new(model, SwingState::new(theta0, 0.0, 0.0, 0.0), &config)
                .unwrap();
            for c in &commands[..save_at] {
                if plant.step(*c).unwrap().stop().is_some() { break; }
            }
            let saved = plant.save_state();
            let mut clone = plant.clone();
            for c in &commands[save_at..] {
                let _ = plant.step(*c);
            }
            plant.restore_state(&saved).unwrap();
            for c in &commands[save_at..] {
                let a = plant.step(*c);
                let b = clone.step(*c);
                prop_assert_eq!(a, b);
                prop_assert_eq!(plant.sample(), clone.sample());
            }
            prop_assert_eq!(plant.report(), clone.report());
        }
    }
}
