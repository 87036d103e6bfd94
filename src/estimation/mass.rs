//! Payload mass online from the hoist load cell: recursive least squares with forgetting.
//!
//! Newton's law along the rope (the hoist-tension equation of [`crate::swing`], with
//! `A = (f + f_ext)/m − g z0 − D̈`) is *linear in the mass*:
//!
//! ```text
//! F_R = m (A·u) + m l (cos²ψ θ̇² + ψ̇²) − m l̈
//!  ⇒  y = F_R − (f + f_ext)·u  =  m φ,
//!     φ = −(g z0 + D̈)·u + l (cos²ψ θ̇² + ψ̇²) − l̈            [m/s²]
//! ```
//!
//! (for a payload hanging still, `φ = g` and `m = F_R/g`). [`mass_regressor`] forms `(y, φ)`
//! from the measured hoist tension, the tagline resultant, `D̈`, the hoist state and the swing
//! estimate; [`MassEstimator`] runs the scalar RLS with forgetting factor `λ`:
//!
//! ```text
//! k = P φ / (λ σ² + φ² P),   m̂ ← m̂ + k (y − φ m̂),   P ← (1 − k φ) P / λ = P σ² / (λ σ² + φ² P)
//! ```
//!
//! with `σ` the tension noise (so `P` is the mass variance in kg², `λ = 1` the exact
//! least-squares estimate, `λ < 1` a memory of about `1/(1 − λ)` samples). A sample with
//! `|φ|` below `min_excitation` (slack rope, free fall) is skipped.

use nalgebra::Vector3;

use crate::estimation::EstimationError;
use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

/// The mass regression pair `(y, φ)` of the module docs: `y = F_R − f·u` \[N\],
/// `φ = −(g z0 + D̈)·u + l (cos²ψ θ̇² + ψ̇²) − l̈` \[m/s²\], from the hoist tension `hoist_tension`,
/// the tagline (plus known external) force `force`, gravity, `D̈`, the hoist state `[l, l̇, l̈]`
/// and the swing state `[θ, ψ, θ̇, ψ̇]`.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// let (y, phi) = ttas::estimation::mass_regressor(245.0_f64, &Vector3::zeros(), 9.8,
///     &Vector3::zeros(), [1.2, 0.0, 0.0], &[0.0; 4]);
/// assert!((y - 245.0).abs() < 1e-12 && (phi - 9.8).abs() < 1e-12);
/// ```
#[must_use]
pub fn mass_regressor<T: Scalar>(
    hoist_tension: T,
    force: &Vector3<T>,
    gravity: T,
    jib_head_acc: &Vector3<T>,
    hoist: [T; 3],
    swing: &[T; 4],
) -> (T, T) {
    let (u, _, _) = crate::swing::rope_basis(swing[0], swing[1]);
    let cp = swing[1].cos();
    let y = hoist_tension - force.dot(&u);
    let phi = -(Vector3::z() * gravity + jib_head_acc).dot(&u)
        + hoist[0] * (cp * cp * swing[2] * swing[2] + swing[3] * swing[3])
        - hoist[2];
    (y, phi)
}

/// Scalar recursive least squares with forgetting on `y = m φ` (module docs:
/// [`crate::estimation::mass`]).
///
/// # Example
/// ```
/// use ttas::estimation::MassEstimator;
/// let mut est = MassEstimator::new(10.0_f64, 100.0, 0.99, 1.0).unwrap();
/// for _ in 0..50 { est.update(25.0 * 9.8, 9.8).unwrap(); }
/// assert!((est.mass() - 25.0).abs() < 1e-3); // the prior's weight is all but forgotten
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MassEstimator<T: Scalar> {
    mass: T,
    variance: T,
    lambda: T,
    noise_var: T,
    min_excitation: T,
}

impl<T: Scalar> MassEstimator<T> {
    /// Prior mass `m0` > 0 \[kg\] and its variance `p0` > 0 \[kg²\], forgetting factor
    /// `lambda ∈ [0.5, 1]`, hoist-tension noise `sigma` > 0 \[N\]; samples with `|φ| < 1 m/s²`
    /// are skipped.
    ///
    /// # Errors
    /// [`ParamError`] naming `m0`, `p0`, `lambda` or `sigma`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::estimation::MassEstimator::new(10.0_f64, 1.0, 1.5, 1.0).is_err());
    /// ```
    pub fn new(m0: T, p0: T, lambda: T, sigma: T) -> Result<Self, ParamError> {
        let sigma = check::positive("sigma", sigma)?;
        let noise_var = check::positive("sigma", sigma * sigma)?;
        Ok(Self {
            mass: check::positive("m0", m0)?,
            variance: check::positive("p0", p0)?,
            lambda: check::in_range("lambda", lambda, 0.5, 1.0)?,
            noise_var,
            min_excitation: T::one(),
        })
    }

    /// The estimate \[kg\] (example: [`MassEstimator`]).
    #[must_use]
    pub fn mass(&self) -> T {
        self.mass
    }

    /// Its variance \[kg²\] (for `λ = 1` and a consistent `σ`).
    ///
    /// # Example
    /// ```
    /// let e = ttas::estimation::MassEstimator::new(10.0_f64, 4.0, 1.0, 1.0).unwrap();
    /// assert_eq!(e.variance(), 4.0);
    /// ```
    #[must_use]
    pub fn variance(&self) -> T {
        self.variance
    }

    /// One RLS step with the pair `(y, φ)` of [`mass_regressor`]; returns the new estimate.
    /// A sample with `|φ|` below the excitation threshold leaves the estimate unchanged.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite `y` or `φ`;
    /// [`EstimationError::Diverged`] if the update would give a non-finite or non-positive
    /// mass or variance. The estimator is unchanged on error.
    ///
    /// # Example
    /// See [`MassEstimator`].
    pub fn update(&mut self, y: T, phi: T) -> Result<T, EstimationError> {
        if !y.is_finite() || !phi.is_finite() {
            return Err(EstimationError::NonFinite {
                field: "mass regressor",
            });
        }
        if phi.abs() < self.min_excitation {
            return Ok(self.mass);
        }
        let p = self.variance;
        let denom = self.lambda * self.noise_var + phi * phi * p;
        let k = p * phi / denom;
        let mass = self.mass + k * (y - phi * self.mass);
        // (1 − kφ) P / λ = P σ² / (λσ² + φ²P): the same without the cancellation of 1 − kφ.
        let variance = p * self.noise_var / denom;
        if !(mass.is_finite() && mass > T::zero() && variance.is_finite() && variance > T::zero()) {
            return Err(EstimationError::Diverged { quantity: "mass" });
        }
        // Keep the variance from growing without bound under forgetting with no excitation.
        self.variance = variance.min(lit(1e12));
        self.mass = mass;
        Ok(mass)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::{HoistProfile, SwingModel, SwingState};

    /// With the true state, `y = m φ` holds exactly (to rounding) against the swing model's
    /// hoist tension, on a moving ship with a hoisting rope and pulling taglines.
    #[test]
    fn regressor_is_exact_on_the_swing_model() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::smooth(1.2, 1.5, 0.0, 2.0).unwrap(),
            SineExcitation::paper_condition(2).unwrap(),
        );
        for (t, q) in [
            (0.7, SwingState::<f64>::new(0.2, -0.1, 0.3, -0.2)),
            (1.3, SwingState::new(-0.4, 0.3, -0.5, 0.6)),
        ] {
            let out = model.evaluate(t, &q, &[20.0, 15.0, 12.0]).unwrap();
            let (y, phi) = mass_regressor(
                out.hoist_tension,
                &out.resultant,
                9.8,
                &out.crane.jib_head.acceleration,
                out.hoist,
                &[q[0], q[1], q[2], q[3]],
            );
            assert!(
                (y - 25.0 * phi).abs() < 1e-10 * y.abs(),
                "y {y}, 25 φ {}",
                25.0 * phi
            );
        }
    }
}
