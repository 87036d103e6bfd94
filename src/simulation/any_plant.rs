//! One plant type for every driver: [`AnyPlant`], the closed loop of either payload model —
//! the point mass ([`PointMass`], state `[θ, ψ, θ̇, ψ̇]`, `Q = 4`) or the rigid body
//! ([`RigidBody`], state `[r, v, q, ω]`, `Q = 13`) — behind one set of methods, so a program
//! that reads a plant description ([`crate::spec::PlantSpec`]) runs whichever model it names.
//!
//! Each method is a `match` on the variant delegating to [`Plant`]'s method of the same name:
//! no allocation, no copy of the state, the point-mass path the plant's own (its results are
//! the plant's, bit for bit). What differs between the models is read through general
//! outputs: the [`Sample`] (rope angles, payload position, lines, tensions), the integrated
//! state as a slice ([`AnyPlant::state`], [`AnyPlant::state_dim`]) and the pose
//! ([`AnyPlant::pose`], `None` for the point mass).

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3};

use super::config::SimConfig;
use super::plant::{intervals, Advance, Plant};
use super::report::{SimError, SimReport, StopReason};
use super::sample::Sample;
use super::snapshot::{PlantState, Restorable};
use crate::control::{Measurement, TensionLaw};
use crate::crane::Crane;
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::swing::{PointMass, Pose, RigidBody};

/// The closed loop of either payload model: the point mass or the rigid body, each method a
/// `match` on the variant delegating to [`Plant`]'s method of the same name (no allocation, the
/// point mass's results the plant's bit for bit). General outputs: the [`Sample`], the state as
/// a slice ([`AnyPlant::state`]) and the pose ([`AnyPlant::pose`], `None` for the point mass).
///
/// # Example
/// ```
/// use ttas::spec::PlantSpec;
/// let text = r#"
///     [simulation]
///     duration = 1.0
///     [payload]
///     model = "rigid"
///     mass = 400.0
///     box_sides = [6.0, 0.4, 0.4]
///     hook = [0.0, 0.0, 0.5]
///     attachments = [[3.0, 0.0, 0.0], [-3.0, 0.0, 0.0], [0.0, 0.2, 0.0]]
///     [hoist]
///     kind = "constant"
///     length = 1.5
///     [ship]
///     kind = "sine"
///     condition = 1
///     [controller]
///     kind = "pretension"
///     tension = 30.0
/// "#;
/// let spec: PlantSpec = toml::from_str(text)?;
/// let mut built = spec.build(std::path::Path::new("."))?;
/// let mut plant = built.plant()?;
/// assert_eq!(plant.state_dim(), 13 + 3);
/// for _ in 0..10 {
///     let c = ttas::control::TensionLaw::command(&mut built.law, &plant.measurement());
///     plant.step(c)?;
/// }
/// assert_eq!(plant.steps(), 10);
/// let pose = plant.pose().expect("a rigid payload has a pose");
/// assert!(pose.yaw().abs() < 0.1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub enum AnyPlant<T: Scalar, S> {
    /// The point mass.
    PointMass(Plant<T, S, PointMass<T>, 4, 7>),
    /// The rigid body.
    Rigid(Plant<T, S, RigidBody<T>, 13, 16>),
}

/// A saved [`AnyPlant`] (what [`AnyPlant::save_state`] returns). With `serde` and `std` it
/// serialises as the saved plant's [`PlantState`] itself (no tag: a point-mass plant's state
/// reads and writes as it does without this wrapper); reading tries the point mass's, then
/// the rigid body's.
#[derive(Debug, Clone)]
// (`untagged` buffers the input: std's allocation.)
#[cfg_attr(
    all(feature = "serde", feature = "std"),
    derive(serde::Serialize, serde::Deserialize)
)]
#[cfg_attr(
    all(feature = "serde", feature = "std"),
    serde(
        untagged,
        bound(
            serialize = "PlantState<T, S, PointMass<T>, 4, 7>: serde::Serialize, \
                         PlantState<T, S, RigidBody<T>, 13, 16>: serde::Serialize",
            deserialize = "PlantState<T, S, PointMass<T>, 4, 7>: serde::Deserialize<'de>, \
                           PlantState<T, S, RigidBody<T>, 13, 16>: serde::Deserialize<'de>"
        )
    )
)]
pub enum AnyPlantState<T: Scalar, S: Restorable<T>> {
    /// Of a point-mass plant.
    PointMass(PlantState<T, S, PointMass<T>, 4, 7>),
    /// Of a rigid-body plant.
    Rigid(PlantState<T, S, RigidBody<T>, 13, 16>),
}

impl<T: Scalar, S: Restorable<T>> AnyPlantState<T, S> {
    /// The plant's time when the state was saved \[s\].
    #[must_use]
    pub fn time(&self) -> T {
        match self {
            Self::PointMass(s) => s.time(),
            Self::Rigid(s) => s.time(),
        }
    }

    /// Completed sample intervals when the state was saved.
    #[must_use]
    pub fn steps(&self) -> u64 {
        match self {
            Self::PointMass(s) => s.steps(),
            Self::Rigid(s) => s.steps(),
        }
    }
}

/// `$p.$call` on whichever plant `$self` holds.
macro_rules! each {
    ($self:expr, $p:ident => $e:expr) => {
        match $self {
            AnyPlant::PointMass($p) => $e,
            AnyPlant::Rigid($p) => $e,
        }
    };
}

impl<T: Scalar, S> From<Plant<T, S, PointMass<T>, 4, 7>> for AnyPlant<T, S> {
    fn from(p: Plant<T, S, PointMass<T>, 4, 7>) -> Self {
        Self::PointMass(p)
    }
}

impl<T: Scalar, S> From<Plant<T, S, RigidBody<T>, 13, 16>> for AnyPlant<T, S> {
    fn from(p: Plant<T, S, RigidBody<T>, 13, 16>) -> Self {
        Self::Rigid(p)
    }
}

impl<T: Scalar, S: ShipMotionSource<T>> AnyPlant<T, S> {
    /// The payload model's name ([`PayloadModel::name`](crate::swing::PayloadModel::name)).
    #[must_use]
    pub fn model_name(&self) -> &'static str {
        use crate::swing::PayloadModel;
        each!(self, p => p.model().name())
    }

    /// [`Plant::step`].
    ///
    /// # Errors
    /// As [`Plant::step`].
    pub fn step(&mut self, command: [T; 3]) -> Result<Advance<T>, SimError> {
        each!(self, p => p.step(command))
    }

    /// [`Plant::step_law`].
    ///
    /// # Errors
    /// As [`Plant::step_law`].
    pub fn step_law<L: TensionLaw<T> + ?Sized>(
        &mut self,
        law: &mut L,
    ) -> Result<Advance<T>, SimError> {
        each!(self, p => p.step_law(law))
    }

    /// [`Plant::command`].
    pub fn command(&mut self, command: [T; 3]) -> Sample<T> {
        each!(self, p => p.command(command))
    }

    /// [`Plant::advance`].
    ///
    /// # Errors
    /// As [`Plant::advance`].
    pub fn advance(&mut self) -> Result<Advance<T>, SimError> {
        each!(self, p => p.advance())
    }

    /// [`Plant::run`].
    ///
    /// # Errors
    /// As [`Plant::run`].
    pub fn run<L, O>(
        &mut self,
        law: &mut L,
        n: u64,
        observer: &mut O,
    ) -> Result<SimReport<T>, SimError>
    where
        L: TensionLaw<T> + ?Sized,
        O: FnMut(&Sample<T>) + ?Sized,
    {
        each!(self, p => p.run(law, n, observer))
    }

    /// The number of controller intervals of the configuration's duration (what
    /// [`simulate`](super::simulate) runs).
    #[must_use]
    pub fn intervals(&self) -> u64 {
        intervals(self.config())
    }

    /// The whole run of the configuration's duration from the current sample
    /// ([`Plant::run`] for the configuration's number of intervals, as
    /// [`simulate`](super::simulate) runs it).
    ///
    /// # Errors
    /// As [`Plant::run`].
    pub fn run_to_end<L, O>(
        &mut self,
        law: &mut L,
        observer: &mut O,
    ) -> Result<SimReport<T>, SimError>
    where
        L: TensionLaw<T> + ?Sized,
        O: FnMut(&Sample<T>) + ?Sized,
    {
        let n = self.intervals();
        self.run(law, n, observer)
    }

    /// [`Plant::measure`].
    pub fn measure(&mut self) -> Option<Measurement<T>> {
        each!(self, p => p.measure())
    }

    /// [`Plant::measurement`].
    #[must_use]
    pub fn measurement(&self) -> Measurement<T> {
        each!(self, p => p.measurement())
    }

    /// [`Plant::sample`].
    #[must_use]
    pub fn sample(&self) -> &Sample<T> {
        each!(self, p => p.sample())
    }

    /// [`Plant::time`].
    #[must_use]
    pub fn time(&self) -> T {
        each!(self, p => p.time())
    }

    /// [`Plant::steps`].
    #[must_use]
    pub fn steps(&self) -> u64 {
        each!(self, p => p.steps())
    }

    /// [`Plant::stopped`].
    #[must_use]
    pub fn stopped(&self) -> Option<StopReason<T>> {
        each!(self, p => p.stopped())
    }

    /// [`Plant::report`].
    #[must_use]
    pub fn report(&self) -> SimReport<T> {
        each!(self, p => p.report())
    }

    /// [`Plant::config`].
    #[must_use]
    pub fn config(&self) -> &SimConfig<T> {
        each!(self, p => p.config())
    }

    /// [`Plant::crane`].
    #[must_use]
    pub fn crane(&self) -> &Crane<T> {
        each!(self, p => p.crane())
    }

    /// [`Plant::ship`].
    #[must_use]
    pub fn ship(&self) -> &S {
        each!(self, p => p.ship())
    }

    /// [`Plant::update_ship`].
    ///
    /// # Errors
    /// As [`Plant::update_ship`].
    pub fn update_ship<R>(&mut self, f: impl FnOnce(&mut S) -> R) -> Result<R, SimError> {
        each!(self, p => p.update_ship(f))
    }

    /// The integrated state: the payload model's components, then the three tensions
    /// ([`Plant::state`] as a slice).
    #[must_use]
    pub fn state(&self) -> &[T] {
        each!(self, p => p.state().as_slice())
    }

    /// The integrated state's dimension: 7 for the point mass, 16 for the rigid body.
    #[must_use]
    pub fn state_dim(&self) -> usize {
        match self {
            Self::PointMass(_) => 7,
            Self::Rigid(_) => 16,
        }
    }

    /// The payload model's state dimension `Q`: 4 for the point mass, 13 for the rigid body.
    #[must_use]
    pub fn payload_dim(&self) -> usize {
        self.state_dim() - 3
    }

    /// [`Plant::load_attitude`].
    #[must_use]
    pub fn load_attitude(&self) -> Option<super::sensing::LoadAttitudeStatus<T>> {
        each!(self, p => p.load_attitude())
    }

    /// The payload's pose and twist now, for a model with an attitude (the rigid body: its
    /// centre of mass from the sample, the normalised attitude and the body angular velocity
    /// from the state); `None` for the point mass.
    #[must_use]
    pub fn pose(&self) -> Option<Pose<T>> {
        match self {
            Self::PointMass(_) => None,
            Self::Rigid(p) => {
                let y = p.state();
                let s = p.sample();
                Some(Pose {
                    position: s.payload,
                    velocity: s.payload_velocity,
                    attitude: UnitQuaternion::from_quaternion(Quaternion::new(
                        y[6], y[7], y[8], y[9],
                    )),
                    angular_velocity: Vector3::new(y[10], y[11], y[12]),
                })
            }
        }
    }

    /// [`Plant::reset`] with the payload state `initial` given as a slice of the payload's
    /// dimension ([`AnyPlant::payload_dim`]), or the plant's own initial state (`None`).
    ///
    /// # Errors
    /// As [`Plant::reset`]; [`SimError::State`] for a slice of another length.
    pub fn reset(&mut self, initial: Option<&[T]>) -> Result<(), SimError> {
        fn of<T: Scalar, const Q: usize>(y: &[T]) -> Result<SVector<T, Q>, SimError> {
            if y.len() == Q {
                Ok(SVector::from_column_slice(y))
            } else {
                Err(SimError::State {
                    what: "the initial state has another dimension than the payload model's",
                })
            }
        }
        match self {
            Self::PointMass(p) => p.reset(initial.map(of::<T, 4>).transpose()?),
            Self::Rigid(p) => p.reset(initial.map(of::<T, 13>).transpose()?),
        }
    }
}

impl<T: Scalar, S: ShipMotionSource<T> + Restorable<T>> AnyPlant<T, S> {
    /// [`Plant::save_state`].
    #[must_use]
    pub fn save_state(&self) -> AnyPlantState<T, S> {
        match self {
            Self::PointMass(p) => AnyPlantState::PointMass(p.save_state()),
            Self::Rigid(p) => AnyPlantState::Rigid(p.save_state()),
        }
    }

    /// [`Plant::restore_state`].
    ///
    /// # Errors
    /// As [`Plant::restore_state`]; [`SimError::State`] for a state saved by a plant of the
    /// other payload model.
    pub fn restore_state(&mut self, state: &AnyPlantState<T, S>) -> Result<(), SimError> {
        match (self, state) {
            (Self::PointMass(p), AnyPlantState::PointMass(s)) => p.restore_state(s),
            (Self::Rigid(p), AnyPlantState::Rigid(s)) => p.restore_state(s),
            _ => Err(SimError::State {
                what: "it was saved by a plant of the other payload model",
            }),
        }
    }
}

#[cfg(test)]
// The values compared are stored as given or copied: exact equality is the claim.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::control::NoControl;
    use crate::crane::CraneRig;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::{HoistProfile, Inertia, RigidLoad, SwingModel, SwingState};
    use nalgebra::Vector3;

    fn point_mass() -> AnyPlant<f64, SineExcitation<f64>> {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(2).unwrap(),
        );
        Plant::new(
            model,
            SwingState::new(0.1, 0.0, 0.0, 0.0),
            &SimConfig::paper(1.0).unwrap(),
        )
        .unwrap()
        .into()
    }

    fn rigid() -> AnyPlant<f64, SineExcitation<f64>> {
        let load = RigidLoad::new(
            Payload::paper(),
            Inertia::solid_box(25.0, [1.2, 0.4, 0.4]).unwrap(),
        )
        .with_hook(Vector3::new(0.0, 0.0, 0.3))
        .unwrap()
        .with_attachments([
            Vector3::new(0.6, 0.0, 0.0),
            Vector3::new(-0.6, 0.0, 0.0),
            Vector3::new(0.0, 0.2, 0.0),
        ])
        .unwrap();
        let body = RigidBody::new(load, HoistProfile::constant(1.2).unwrap());
        let y = body.state_from_rope(
            0.0,
            &SwingState::new(0.1, 0.0, 0.0, 0.0),
            &UnitQuaternion::identity(),
            &Vector3::zeros(),
        );
        Plant::with_model(
            CraneRig::new(Crane::paper()),
            body,
            SineExcitation::paper_condition(2).unwrap(),
            y,
            &SimConfig::paper(1.0).unwrap(),
        )
        .unwrap()
        .into()
    }

    #[test]
    fn the_point_mass_variant_is_the_plant_bit_for_bit() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(2).unwrap(),
        );
        let mut plain = Plant::new(
            model,
            SwingState::new(0.1, 0.0, 0.0, 0.0),
            &SimConfig::paper(1.0).unwrap(),
        )
        .unwrap();
        let mut any = point_mass();
        for k in 0..20 {
            let c = [20.0 + f64::from(k), 25.0, 30.0];
            plain.step(c).unwrap();
            any.step(c).unwrap();
            assert_eq!(any.sample(), plain.sample());
            assert_eq!(any.state(), plain.state().as_slice());
        }
        assert!(any.pose().is_none());
        assert_eq!((any.state_dim(), any.payload_dim()), (7, 4));
    }

    #[test]
    fn both_variants_step_and_replay_their_snapshots_bit_for_bit() {
        for mut plant in [point_mass(), rigid()] {
            for _ in 0..5 {
                plant.step([25.0; 3]).unwrap();
            }
            let saved = plant.save_state();
            let mut first = Vec::new();
            for _ in 0..10 {
                plant.step([30.0, 20.0, 25.0]).unwrap();
                first.push((*plant.sample(), plant.state().to_vec()));
            }
            plant.restore_state(&saved).unwrap();
            assert_eq!(plant.steps(), 5);
            for (sample, state) in &first {
                plant.step([30.0, 20.0, 25.0]).unwrap();
                assert_eq!(plant.sample(), sample);
                assert_eq!(plant.state(), state.as_slice());
            }
            assert_eq!(plant.state().len(), plant.state_dim());
            assert!(plant.time() > 0.29);
        }
    }

    #[test]
    fn a_snapshot_of_the_other_model_and_a_state_of_the_wrong_length_are_refused() {
        let mut pm = point_mass();
        let mut rb = rigid();
        assert!(matches!(
            pm.restore_state(&rb.save_state()),
            Err(SimError::State { .. })
        ));
        assert!(matches!(
            rb.restore_state(&pm.save_state()),
            Err(SimError::State { .. })
        ));
        assert!(matches!(
            rb.reset(Some(&[0.0; 4])),
            Err(SimError::State { .. })
        ));
        pm.reset(Some(&[0.05, 0.0, 0.0, 0.0])).unwrap();
        assert_eq!(pm.sample().swing[0], 0.05);
    }

    #[test]
    fn the_rigid_pose_is_the_sample_and_the_state() {
        let mut rb = rigid();
        let report = rb.run(&mut NoControl, 25, &mut |_| {}).unwrap();
        assert_eq!(report.stop, StopReason::Finished);
        let pose = rb.pose().unwrap();
        assert_eq!(pose.position, rb.sample().payload);
        assert!((pose.attitude.quaternion().norm() - 1.0).abs() < 1e-15);
        assert_eq!(rb.model_name(), "rigid body");
        assert_eq!(point_mass().model_name(), "point mass");
    }
}
