//! A memoryless tension law inside the swing model's right-hand side, as a system of its own
//! ([`ContinuousLaw`], state `[θ, ψ, θ̇, ψ̇]`, the tensions the law's output at every instant):
//! the raw system of the closed loop's continuous mode with ideal actuators
//! ([`LawEvaluation::Continuous`](crate::simulation::LawEvaluation::Continuous) ×
//! [`Actuators::Ideal`](crate::simulation::Actuators::Ideal) in [`Plant`](super::Plant)), usable with any
//! integrator of [`crate::ode`].
//!
//! The measurement the law receives is the perfect-sensor one at `(t, y)`: the true swing state
//! and ship motion, the hoist state, the tagline lengths, directions and rates from the lean
//! right-hand-side path ([`SwingModel::accelerations_with`]; `L̈_i` zero, it depends on the
//! tensions being decided) and, as measured tensions, those set by
//! [`ContinuousLaw::with_measured_tensions`].

use super::report::SimError;
use crate::control::{Measurement, TensionLaw};
use crate::ode::OdeSystem;
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::swing::{SwingError, SwingModel, SwingState};
use crate::tagline::applied_tensions;

/// The swing model with a memoryless tension law evaluated inside the right-hand side and ideal
/// actuators (the tensions are the law's output at every instant): state `[θ, ψ, θ̇, ψ̇]`.
///
/// This is the right-hand side of the closed loop in
/// [`Actuators::Ideal`](crate::simulation::Actuators::Ideal) ×
/// [`LawEvaluation::Continuous`](crate::simulation::LawEvaluation::Continuous), usable on its own with any integrator of [`crate::ode`]. One
/// call is one [`SwingModel::accelerations_with`]: the ship's motion, the crane's jib head and
/// exits (on the [`crate::crane::MountedCrane`] fast path when the crane frame is fixed in the
/// ship), the tagline lengths and rates, the law, and the swing equations, each once.
///
/// # Example
/// ```
/// use ttas::control::LineDamper;
/// use ttas::ode::OdeSystem;
/// use ttas::simulation::ContinuousLaw;
/// use ttas::statics::TensionBounds;
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let law = LineDamper::new(30.0, 200.0, TensionBounds::uniform(5.0, 150.0, 0.0)?)?;
/// let sys = ContinuousLaw::new(&model, &law)?;
/// let mut dy = SwingState::zeros();
/// sys.rhs(0.0_f64, &SwingState::zeros(), &mut dy)?;
/// assert!(dy[2].abs() > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct ContinuousLaw<'a, T: Scalar, S, L: ?Sized> {
    model: &'a SwingModel<T, S>,
    law: &'a L,
    measured: [T; 3],
}

impl<'a, T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized> ContinuousLaw<'a, T, S, L> {
    /// `model` under `law`, evaluated continuously; the law's measured tensions are zero (see
    /// [`ContinuousLaw::with_measured_tensions`]).
    ///
    /// # Errors
    /// [`SimError::NotMemoryless`] for a law with memory (its
    /// [`TensionLaw::memoryless_command`] is `None`).
    ///
    /// # Example
    /// See [`ContinuousLaw`].
    pub fn new(model: &'a SwingModel<T, S>, law: &'a L) -> Result<Self, SimError> {
        check_memoryless(law, model)?;
        Ok(Self {
            model,
            law,
            measured: [T::zero(); 3],
        })
    }

    /// The same system reporting `tensions` \[N\] to the law as the measured tensions (with
    /// ideal actuators the applied tension is the law's output itself; a law that reads its
    /// measured tensions sees these).
    ///
    /// # Example
    /// ```
    /// # use ttas::{control::ConstantPretension, simulation::ContinuousLaw, swing::*};
    /// # use ttas::{crane::Crane, payload::Payload, ship::ShipMotion};
    /// let model = SwingModel::new(Crane::paper(), Payload::paper(),
    ///     HoistProfile::constant(1.2)?, ShipMotion::<f64>::at_rest());
    /// let law = ConstantPretension::new(20.0)?;
    /// let sys = ContinuousLaw::new(&model, &law)?.with_measured_tensions([20.0; 3]);
    /// assert_eq!(sys.tensions(0.0, &SwingState::zeros())?, [20.0; 3]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_measured_tensions(mut self, tensions: [T; 3]) -> Self {
        self.measured = applied_tensions(tensions);
        self
    }

    /// The tensions the law applies at `(t, q)` \[N\] (negative or non-finite outputs as zero).
    ///
    /// # Errors
    /// [`SwingError`] where the model cannot be evaluated.
    ///
    /// # Example
    /// See [`ContinuousLaw::with_measured_tensions`].
    pub fn tensions(&self, t: T, q: &SwingState<T>) -> Result<[T; 3], SwingError> {
        Ok(self.evaluate::<false>(t, q)?.1)
    }

    #[inline(always)]
    fn evaluate<const HOIST: bool>(
        &self,
        t: T,
        q: &SwingState<T>,
    ) -> Result<([T; 3], [T; 3]), SwingError> {
        let (law, measured) = (self.law, self.measured);
        self.model
            .lean_with::<HOIST, _>(t, q, |ship, hoist, lines| {
                law.memoryless_command(&Measurement {
                    t,
                    swing: *q,
                    ship: *ship,
                    hoist: *hoist,
                    lines: *lines,
                    tensions: measured,
                    pose: None,
                })
                .unwrap_or([T::zero(); 3])
            })
    }
}

impl<T: Scalar, S: ShipMotionSource<T>, L: TensionLaw<T> + ?Sized> OdeSystem<T, 4>
    for ContinuousLaw<'_, T, S, L>
{
    type Error = SwingError;
    #[inline]
    fn rhs(&self, t: T, y: &SwingState<T>, dydt: &mut SwingState<T>) -> Result<(), SwingError> {
        let ([theta_acc, psi_acc, _], _) = self.evaluate::<false>(t, y)?;
        *dydt = SwingState::new(y[2], y[3], theta_acc, psi_acc);
        Ok(())
    }
}

/// [`SimError::NotMemoryless`] unless `law` can be evaluated continuously.
fn check_memoryless<T, S, L>(law: &L, model: &SwingModel<T, S>) -> Result<(), SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
{
    let probe = Measurement::at_rest(model.hoist().at(T::zero())[0]);
    match law.memoryless_command(&probe) {
        Some(_) => Ok(()),
        None => Err(SimError::NotMemoryless { law: law.name() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ConstantPretension;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::{HoistProfile, SwingSystem};

    #[test]
    fn the_continuous_law_is_the_models_right_hand_side() {
        let m = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        );
        let law = ConstantPretension::new(20.0).unwrap();
        let q = SwingState::new(0.05, -0.03, 0.1, 0.2);
        let plain = SwingSystem {
            model: m.clone(),
            tensions: [20.0; 3],
        };
        let mut want = SwingState::zeros();
        plain.rhs(1.3, &q, &mut want).unwrap();
        // The continuous path forms the pulls as e_i·T_i, the held one as (Q_i − P)·T_i/L_i:
        // the same derivative to rounding.
        let sys = ContinuousLaw::new(&m, &law).unwrap();
        let mut d = SwingState::zeros();
        sys.rhs(1.3, &q, &mut d).unwrap();
        assert!((d - want).amax() < 1e-12);
    }
}
