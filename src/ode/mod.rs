//! ODE integration: the system and stepper traits, explicit Runge–Kutta methods from Butcher
//! tableaux, adaptive Dormand–Prince 5(4) with dense output, a driver with sample and stop times,
//! and located events.
//!
//! # What it models
//! The initial value problem `y' = f(t, y)`, `y(t0) = y0`, with `y ∈ R^N` fixed at compile time
//! ([`OdeSystem`]). Everything works on `nalgebra::SVector<T, N>` for `T = f32, f64` and
//! allocates nothing (checked by a counting allocator test).
//!
//! ```text
//! explicit RK (Tableau)   k_i = f(t + c_i h, y + h Σ_{j<i} a_ij k_j),  y1 = y + h Σ b_i k_i
//! Dopri5 error norm       err = sqrt( mean_i ( h Σ_j e_j k_j,i / (atol + rtol max(|y0_i|, |y1_i|)) )² )
//! PI step control         fac = clamp(err^(0.2 − 0.75β) / err_old^β / safety, 1/fac_max, 1/fac_min),  h_new = h / fac
//! Dopri5 dense output     y(t0 + θh) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))   (Hairer CONTD5)
//! Hermite dense output    u(θ) = (1−θ)y0 + θy1 + θ(θ−1)((1−2θ)(y1−y0) + (θ−1)h f0 + θ h f1)
//! ```
//! References: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed.),
//! §II.1 (Butcher tableaux, Eq. 1.8), §II.4 (error norm Eq. 4.11, initial step, Arenstorf orbit
//! Eq. 0.1), §II.5 (Dormand–Prince Table 5.2), §II.6 (dense output, Hermite Eq. 6.7), and §IV.2
//! (PI control); Hairer's `dopri5.f` (constants, `HINIT`, `CONTD5`). The TTAS paper (Sun et al.
//! 2022) integrates its swing model (Eq. 41–56) numerically without naming a method.
//!
//! # Pieces
//! - [`OdeSystem`]: `f(t, y)`, fallible, by shared reference (a model's input, such as a held
//!   controller tension, is a field the caller changes *between* integration calls; a model that
//!   needs memory keeps it as extra state components).
//! - [`Stepper`]: one step at a time, driven by the caller; the stepper owns only its workspace,
//!   never the state. [`ExplicitRk`] runs any explicit [`Tableau`] ([`Tableau::EULER`],
//!   [`Tableau::HEUN`], [`Tableau::RK4`], …) with a fixed step; [`Dopri5`] is adaptive.
//! - [`integrate`]: from `t0` to `t_end`, landing exactly on stop times, delivering samples
//!   at given times by dense output (never by shortening steps), locating events
//!   ([`EventFunction`], [`EventSet`]) and returning the state at a stopping event.
//!
//! # Usage with a sample-and-hold controller
//! A controller samples at 50 Hz and holds its output; the model's input is constant on each
//! interval. Integrate one interval per call, change the input, and call again: [`integrate`]
//! resets the stepper's cached derivative at entry (the RHS changed), while [`Dopri5`] keeps its
//! step-size proposal from the previous interval, so no interval restarts the initial-step
//! heuristic.
//!
//! ```
//! use nalgebra::SVector;
//! use ttas::ode::{integrate, Dopri5, OdeSystem, Options, Tolerances};
//!
//! /// x'' = u − x with a held input u.
//! struct Plant { u: f64 }
//! impl OdeSystem<f64, 2> for Plant {
//!     type Error = core::convert::Infallible;
//!     fn rhs(&self, _t: f64, y: &SVector<f64, 2>, d: &mut SVector<f64, 2>) -> Result<(), Self::Error> {
//!         *d = SVector::<f64, 2>::new(y[1], self.u - y[0]);
//!         Ok(())
//!     }
//! }
//!
//! let mut plant = Plant { u: 0.0 };
//! let mut stepper = Dopri5::new(Tolerances::new(1e-9, 1e-9)?);
//! let (mut t, dt, mut y) = (0.0, 0.02, SVector::<f64, 2>::new(1.0, 0.0));
//! for _ in 0..50 {
//!     plant.u = -0.5 * y[1];                        // the controller, sampled at t
//!     let out = integrate(&mut stepper, &plant, t, &mut y, t + dt, &Options::new(), &mut (), &())?;
//!     t = out.t;                                    // lands exactly on t + dt
//! }
//! assert!((t - 1.0).abs() < 1e-12);
//! assert!(y.norm() < 1.0);                           // damped by the controller
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! For a fixed-step real-time loop use `ExplicitRk::rk4(h)`: its steps cost four RHS calls
//! plus a few nanoseconds; dense output (only when samples or events need it) is the cubic
//! Hermite interpolant, whose end derivative is reused as the next step's first stage.

// Checks are written `!(a > b)` on purpose: NaN fails every comparison, so a NaN argument is
// rejected by the same test as an out-of-range one.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod dopri5;
mod driver;
mod error;
mod events;
mod explicit;
mod tableau;

pub use dopri5::{Dopri5, StepControl, Tolerances};
pub use driver::{
    integrate, Observer, Options, Outcome, Reason, DEFAULT_MAX_SAMPLES, DEFAULT_MAX_STEPS,
};
pub use error::OdeError;
pub use events::{Action, Direction, Event, EventFunction, EventSet};
pub use explicit::ExplicitRk;
pub use tableau::Tableau;

use nalgebra::SVector;

use crate::scalar::Scalar;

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

    /// Projects an accepted step's end state back onto the system's manifold (a unit
    /// quaternion renormalised, say); [`integrate`] calls it once after each accepted step,
    /// before the events and the observer see the state. The default leaves `y` unchanged.
    #[inline(always)]
    fn project(&self, y: &mut SVector<T, N>) {
        let _ = y;
    }
}

/// Counters of a stepper (cumulative since it was built) or of one driver call.
///
/// # Example
/// ```
/// use ttas::ode::Stats;
/// let s = Stats { n_eval: 10, n_accepted: 2, n_rejected: 1 };
/// assert_eq!(s.since(&Stats { n_eval: 4, n_accepted: 1, n_rejected: 0 }).n_eval, 6);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Number of right-hand-side evaluations.
    pub n_eval: u64,
    /// Number of accepted steps.
    pub n_accepted: u64,
    /// Number of rejected step attempts.
    pub n_rejected: u64,
}

impl Stats {
    /// The counts accumulated after `earlier` (saturating).
    #[must_use]
    pub fn since(&self, earlier: &Stats) -> Stats {
        Stats {
            n_eval: self.n_eval.saturating_sub(earlier.n_eval),
            n_accepted: self.n_accepted.saturating_sub(earlier.n_accepted),
            n_rejected: self.n_rejected.saturating_sub(earlier.n_rejected),
        }
    }
}

/// What one accepted step did.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{ExplicitRk, OdeSystem, Stepper};
/// struct Decay;
/// impl OdeSystem<f64, 1> for Decay {
///     type Error = core::convert::Infallible;
///     fn rhs(&self, _t: f64, y: &SVector<f64, 1>, d: &mut SVector<f64, 1>) -> Result<(), Self::Error> {
///         *d = -*y;
///         Ok(())
///     }
/// }
/// let mut rk4 = ExplicitRk::rk4(0.1)?;
/// let (mut t, mut y) = (0.0, SVector::<f64, 1>::new(1.0));
/// let info = rk4.step(&Decay, &mut t, &mut y, f64::INFINITY)?;
/// assert_eq!((info.t_prev, info.h, info.landed), (0.0, 0.1, false));
/// assert!((y[0] - (-0.1f64).exp()).abs() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo<T> {
    /// Start time of the step \[s\].
    pub t_prev: T,
    /// Size of the step \[s\].
    pub h: T,
    /// Error norm of the accepted step (≤ 1 for adaptive methods; 0 for fixed-step methods).
    pub err: T,
    /// Rejected attempts before this step was accepted.
    pub rejected: u32,
    /// The step was shortened (or stretched by at most 1 %) to end exactly on `t_limit`.
    pub landed: bool,
}

/// A one-step integrator the caller drives.
///
/// The stepper owns only its workspace (stages, the last step's data for dense output, its
/// step-size proposal); the caller owns `t` and `y`. A stepper may reuse the derivative at the
/// end of its last step as the next step's first stage (FSAL) when it is called again at exactly
/// that `(t, y)`; call [`reset`](Stepper::reset) when the system changed in between (a new held
/// input), or when you changed `y` to a value equal to the old one by other means.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{Dopri5, OdeSystem, Stepper, Tolerances};
/// struct Osc;
/// impl OdeSystem<f64, 2> for Osc {
///     type Error = core::convert::Infallible;
///     fn rhs(&self, _t: f64, y: &SVector<f64, 2>, d: &mut SVector<f64, 2>) -> Result<(), Self::Error> {
///         *d = SVector::<f64, 2>::new(y[1], -y[0]);
///         Ok(())
///     }
/// }
/// let mut s = Dopri5::new(Tolerances::new(1e-10, 1e-10)?);
/// let (mut t, mut y) = (0.0, SVector::<f64, 2>::new(1.0, 0.0));
/// while t < 1.0 {
///     s.step(&Osc, &mut t, &mut y, 1.0)?;            // never steps past 1.0, lands on it
/// }
/// assert_eq!(t, 1.0);
/// assert!((y[0] - 1f64.cos()).abs() < 1e-9);
/// let mut mid = SVector::zeros();
/// s.interpolate(&Osc, 0.99, &mut mid)?;              // dense output on the last step
/// assert!((mid[0] - 0.99f64.cos()).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Stepper<T: Scalar, const N: usize> {
    /// Takes one accepted step from `(t, y)`, updating both, never past `t_limit`.
    ///
    /// A step that would end within its method's landing margin of `t_limit` (or beyond it) ends
    /// exactly on it (`*t = t_limit`, bit for bit). `t_limit = +∞` means no limit. On error, `t`
    /// and `y` are unchanged.
    ///
    /// # Errors
    /// [`OdeError::InvalidParam`] unless `t` is finite and `t_limit > t`;
    /// [`OdeError::NonFinite`] for a non-finite `y` or derivative at an accepted point;
    /// [`OdeError::Model`] when the system fails; [`OdeError::StepSizeUnderflow`] when no
    /// acceptable step is possible.
    fn step<S: OdeSystem<T, N> + ?Sized>(
        &mut self,
        sys: &S,
        t: &mut T,
        y: &mut SVector<T, N>,
        t_limit: T,
    ) -> Result<StepInfo<T>, OdeError<S::Error>>;

    /// Dense output: the solution at time `s` on the last accepted step, written to `out`.
    ///
    /// `s` should lie in `[t_prev, t]` of that step (outside it the polynomial extrapolates).
    /// `sys` must be the system of that step; a method that needs `f(t, y)` at the step end
    /// evaluates it here once and reuses it as the next step's first stage.
    ///
    /// # Errors
    /// [`OdeError::NoStep`] before the first accepted step or after a failed one;
    /// [`OdeError::Model`] if that end-point evaluation fails.
    fn interpolate<S: OdeSystem<T, N> + ?Sized>(
        &mut self,
        sys: &S,
        s: T,
        out: &mut SVector<T, N>,
    ) -> Result<(), OdeError<S::Error>>;

    /// Forgets the cached derivative (FSAL), keeping the step-size proposal: the next step
    /// evaluates `f(t, y)` afresh. Call it when the system changed discontinuously.
    fn reset(&mut self);

    /// Cumulative counters since the stepper was built.
    fn stats(&self) -> Stats;
}

/// `true` when every component is finite.
#[inline]
pub(crate) fn all_finite<T: Scalar, const N: usize>(v: &SVector<T, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}
