//! ODE integration: the system and stepper traits, explicit Runge–Kutta methods, adaptive
//! Dormand–Prince 5(4) with dense output, a driver with sample and stop times, and events.
//!
//! (Being built: see issue 4. The [`OdeSystem`] trait below is the fixed interface the rest of
//! the crate builds on.)

use nalgebra::SVector;

use crate::Scalar;

/// A first-order ODE system `y' = f(t, y)` of fixed dimension `N`.
///
/// `rhs` writes `f(t, y)` into `dydt`; it must not allocate. A model that leaves its domain
/// (a slack rope, a singular coordinate) returns its own error, which the integrators pass on.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::OdeSystem;
/// struct Decay;
/// impl OdeSystem<f64, 1> for Decay {
///     type Error = core::convert::Infallible;
///     fn rhs(&self, _t: f64, y: &SVector<f64, 1>, dydt: &mut SVector<f64, 1>)
///         -> Result<(), Self::Error> {
///         *dydt = -*y;
///         Ok(())
///     }
/// }
/// let mut d = SVector::<f64, 1>::zeros();
/// Decay.rhs(0.0, &SVector::<f64, 1>::new(2.0), &mut d).unwrap();
/// assert_eq!(d[0], -2.0);
/// ```
pub trait OdeSystem<T: Scalar, const N: usize> {
    /// The model's own evaluation error.
    type Error: core::fmt::Debug + Clone;
    /// Evaluates `dydt = f(t, y)`.
    ///
    /// # Errors
    /// The model's own error when `(t, y)` is outside its domain.
    fn rhs(&self, t: T, y: &SVector<T, N>, dydt: &mut SVector<T, N>) -> Result<(), Self::Error>;
}
