//! Fixed-step explicit Runge–Kutta methods run from a [`Tableau`].
//!
//! ```text
//! k_i = f(t + c_i h, y + h Σ_{j<i} a_ij k_j),   y1 = y + h Σ_i b_i k_i      (Hairer I, Eq. 1.8)
//! ```
//!
//! The step is fixed; it is shortened only to land on `t_limit` (a stop time or the end), and
//! stretched by at most 0.1 % to reach `t_limit` rather than leave a sliver step behind.
//! Dense output is the cubic Hermite interpolant on `(y0, f0, y1, f1)` (Hairer I, Eq. 6.7),
//! third order; `f1 = f(t1, y1)` is evaluated only when dense output is asked for and then
//! reused as the next step's first stage, so a step costs `S` evaluations either way.

use nalgebra::SVector;

use super::{all_finite, OdeError, OdeSystem, Stats, StepInfo, Stepper, Tableau};
use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::check;
use crate::validate::ParamError;

/// Relative stretch allowed to land on `t_limit` instead of leaving a step shorter than 0.1 % of
/// `h` (which would only add rounding noise and an extra set of evaluations).
const LANDING_STRETCH: f64 = 1e-3;

/// A fixed-step explicit Runge–Kutta stepper for an `S`-stage [`Tableau`].
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{ExplicitRk, OdeSystem, Stepper, Tableau};
/// struct Decay;
/// impl OdeSystem<f32, 1> for Decay {
///     type Error = core::convert::Infallible;
///     fn rhs(&self, _t: f32, y: &SVector<f32, 1>, d: &mut SVector<f32, 1>) -> Result<(), Self::Error> {
///         *d = -*y;
///         Ok(())
///     }
/// }
/// let mut rk38 = ExplicitRk::new(&Tableau::RK38, 0.01_f32)?;
/// let (mut t, mut y) = (0.0_f32, SVector::<f32, 1>::new(1.0));
/// while t < 1.0 {
///     rk38.step(&Decay, &mut t, &mut y, 1.0)?;
/// }
/// assert_eq!(t, 1.0);
/// assert!((y[0] - (-1.0_f32).exp()).abs() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExplicitRk<T: Scalar, const N: usize, const S: usize> {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array2"))]
    a: [[T; S]; S],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    b: [T; S],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_impls::array"))]
    c: [T; S],
    h: T,
    stretch: T,
    /// `f(t0, y0)` of the last step (Hermite dense output; first stage).
    f0: SVector<T, N>,
    /// Start and end of the last accepted step.
    t0: T,
    t1: T,
    y0: SVector<T, N>,
    y1: SVector<T, N>,
    /// `f(t1, y1)`, valid when `f1_valid`.
    f1: SVector<T, N>,
    f1_valid: bool,
    has_step: bool,
    stats: Stats,
}

impl<T: Scalar, const N: usize, const S: usize> ExplicitRk<T, N, S> {
    /// A stepper for `tableau` with fixed step `h` \[s\].
    ///
    /// # Errors
    /// [`ParamError::NotPositive`] (field `h`) unless `h > 0` and finite; the tableau's own
    /// validation errors ([`Tableau::validate`]).
    pub fn new(tableau: &Tableau<S>, h: T) -> Result<Self, ParamError> {
        tableau.validate()?;
        let h = check::positive("h", h)?;
        Ok(Self {
            a: tableau.a().map(|row| row.map(lit::<T>)),
            b: tableau.b().map(lit::<T>),
            c: tableau.c().map(lit::<T>),
            h,
            stretch: lit(1.0 + LANDING_STRETCH),
            f0: SVector::zeros(),
            t0: T::zero(),
            t1: T::zero(),
            y0: SVector::zeros(),
            y1: SVector::zeros(),
            f1: SVector::zeros(),
            f1_valid: false,
            has_step: false,
            stats: Stats::default(),
        })
    }

    /// The fixed step size \[s\].
    #[must_use]
    pub fn step_size(&self) -> T {
        self.h
    }

    /// Changes the fixed step size \[s\].
    ///
    /// # Errors
    /// [`ParamError::NotPositive`] unless `h > 0` and finite (the old `h` is kept).
    pub fn set_step_size(&mut self, h: T) -> Result<(), ParamError> {
        self.h = check::positive("h", h)?;
        Ok(())
    }
}

impl<T: Scalar, const N: usize> ExplicitRk<T, N, 1> {
    /// Explicit Euler with step `h` \[s\].
    ///
    /// # Errors
    /// As [`ExplicitRk::new`].
    pub fn euler(h: T) -> Result<Self, ParamError> {
        Self::new(&Tableau::EULER, h)
    }
}

impl<T: Scalar, const N: usize> ExplicitRk<T, N, 2> {
    /// Heun's method with step `h` \[s\].
    ///
    /// # Errors
    /// As [`ExplicitRk::new`].
    pub fn heun(h: T) -> Result<Self, ParamError> {
        Self::new(&Tableau::HEUN, h)
    }
}

impl<T: Scalar, const N: usize> ExplicitRk<T, N, 4> {
    /// The classical fourth-order Runge–Kutta method with step `h` \[s\].
    ///
    /// # Errors
    /// As [`ExplicitRk::new`].
    pub fn rk4(h: T) -> Result<Self, ParamError> {
        Self::new(&Tableau::RK4, h)
    }
}

/// Wraps a model error with the time of the failing evaluation.
#[inline]
pub(crate) fn model<T: Scalar, E>(t: T) -> impl FnOnce(E) -> OdeError<E> {
    move |error| OdeError::Model {
        t: to_f64(t),
        error,
    }
}

/// Checks the common preconditions of a step.
pub(crate) fn check_step_args<T: Scalar, const N: usize, E>(
    t: T,
    y: &SVector<T, N>,
    t_limit: T,
) -> Result<(), OdeError<E>> {
    check::finite("t", t)?;
    // `t_limit` may be +inf; NaN fails the comparison.
    if !(t_limit > t) {
        return Err(ParamError::Inconsistent {
            field: "t_limit",
            value: to_f64(t_limit),
            other: "t",
            other_value: to_f64(t),
        }
        .into());
    }
    if !all_finite(y) {
        return Err(OdeError::NonFinite { t: to_f64(t) });
    }
    Ok(())
}

impl<T: Scalar, const N: usize, const S: usize> Stepper<T, N> for ExplicitRk<T, N, S> {
    fn step<Sys: OdeSystem<T, N> + ?Sized>(
        &mut self,
        sys: &Sys,
        t: &mut T,
        y: &mut SVector<T, N>,
        t_limit: T,
    ) -> Result<StepInfo<T>, OdeError<Sys::Error>> {
        check_step_args(*t, y, t_limit)?;
        let t_start = *t;
        let (h, landed) = if t_start + self.h * self.stretch >= t_limit {
            (t_limit - t_start, true)
        } else {
            (self.h, false)
        };
        if !(t_start + h > t_start) {
            return Err(OdeError::StepSizeUnderflow {
                t: to_f64(t_start),
                h: to_f64(h),
            });
        }
        // Reuse f(t1, y1) if it was computed for dense output and we continue from there.
        // Exact comparison intended: the cache is valid only at the very same point.
        #[allow(clippy::float_cmp)]
        let reuse = self.f1_valid && t_start == self.t1 && *y == self.y1;
        self.has_step = false;
        self.f1_valid = false;
        if reuse {
            self.f0 = self.f1;
        } else {
            sys.rhs(t_start, y, &mut self.f0).map_err(model(t_start))?;
            self.stats.n_eval += 1;
            if !all_finite(&self.f0) {
                return Err(OdeError::NonFinite { t: to_f64(t_start) });
            }
        }
        // Stages 2..S in a local array (registers after unrolling); index loops with bounds
        // fixed by `S` unroll completely, which iterator chains over a triangle do not.
        // `S ≥ 1`: `new` rejects empty tableaux, so `k[0]` exists.
        let mut k = [SVector::<T, N>::zeros(); S];
        k[0] = self.f0;
        #[allow(clippy::needless_range_loop)]
        for i in 1..S {
            let mut yi = *y;
            for j in 0..i {
                let aij = self.a[i][j];
                // Skip structural zeros (RK4 has three): a predictable branch is cheaper than
                // a vector multiply-add.
                if aij != T::zero() {
                    yi += k[j] * (h * aij);
                }
            }
            let ti = t_start + self.c[i] * h;
            sys.rhs(ti, &yi, &mut k[i]).map_err(model(ti))?;
        }
        self.stats.n_eval += (S - 1) as u64;
        let mut y1 = *y;
        for (kj, &bj) in k.iter().zip(self.b.iter()) {
            y1 += kj * (h * bj);
        }
        let t_end = if landed { t_limit } else { t_start + h };
        if !all_finite(&y1) {
            return Err(OdeError::NonFinite { t: to_f64(t_end) });
        }
        self.t0 = t_start;
        self.y0 = *y;
        self.t1 = t_end;
        self.y1 = y1;
        self.has_step = true;
        self.stats.n_accepted += 1;
        *t = t_end;
        *y = y1;
        Ok(StepInfo {
            t_prev: t_start,
            h,
            err: T::zero(),
            rejected: 0,
            landed,
        })
    }

    fn interpolate<Sys: OdeSystem<T, N> + ?Sized>(
        &mut self,
        sys: &Sys,
        s: T,
        out: &mut SVector<T, N>,
    ) -> Result<(), OdeError<Sys::Error>> {
        if !self.has_step {
            return Err(OdeError::NoStep);
        }
        if !self.f1_valid {
            sys.rhs(self.t1, &self.y1, &mut self.f1)
                .map_err(model(self.t1))?;
            self.stats.n_eval += 1;
            self.f1_valid = true;
        }
        let h = self.t1 - self.t0;
        let theta = (s - self.t0) / h;
        let one = T::one();
        let two = one + one;
        let dy = self.y1 - self.y0;
        let f0 = self.f0;
        // u(θ) = (1−θ)y0 + θy1 + θ(θ−1)((1−2θ)(y1−y0) + (θ−1)h f0 + θ h f1)
        let bracket = dy * (one - two * theta) + f0 * ((theta - one) * h) + self.f1 * (theta * h);
        *out = self.y0 * (one - theta) + self.y1 * theta + bracket * (theta * (theta - one));
        Ok(())
    }

    fn reset(&mut self) {
        self.f1_valid = false;
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
