//! Adaptive Dormand–Prince 5(4) with Hairer's error norm, PI step control, FSAL and the
//! fourth-order dense output of Shampine (1986), as in Hairer's `dopri5.f`.
//!
//! ```text
//! stages       k1 … k7 with the coefficients of Hairer I, Table 5.2 (k7 = f(t1, y1): FSAL)
//! solution     y1 = y0 + h (35/384 k1 + 500/1113 k3 + 125/192 k4 − 2187/6784 k5 + 11/84 k6)
//! error        err = sqrt( (1/N) Σ_i ( h Σ_j e_j k_j,i / sk_i )² ),  sk_i = atol + rtol max(|y0_i|, |y1_i|)
//! PI control   fac = clamp( err^(0.2 − 0.75 β) / err_old^β / safety, 1/fac_max, 1/fac_min ),  h_new = h / fac
//!              accepted iff err ≤ 1; after a rejection h_new ≤ h; a rejection uses
//!              h_new = h / min(1/fac_min, err^(0.2 − 0.75 β) / safety)
//! dense        y(t0 + θh) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))      (CONTD5)
//!              r1 = y0, r2 = y1 − y0, r3 = h k1 − r2, r4 = r2 − h k7 − r3,
//!              r5 = h (d1 k1 + d3 k3 + d4 k4 + d5 k5 + d6 k6 + d7 k7)
//! initial h    Hairer's HINIT (one extra evaluation), used when no step size is known
//! ```
//! References: Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4 (Eq. 4.11, starting step),
//! §II.5 (Table 5.2), §II.6 (dense output), §IV.2 (PI control, β = 0.04); `dopri5.f`.
//!
//! Departures from `dopri5.f`, for robustness: a non-finite error estimate is a rejection with
//! the smallest allowed factor; a step is an underflow after `max_rejects` consecutive
//! rejections; `h_min` is honoured; the stiffness test is not implemented; rejections are counted
//! from the first attempt (`dopri5.f` counts them only after the first accepted step).

use nalgebra::SVector;

use super::explicit::{check_step_args, model};
use super::{all_finite, OdeError, OdeSystem, Stats, StepInfo, Stepper};
use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::check;
use crate::validate::ParamError;

// Dormand–Prince 5(4) coefficients (Hairer I, Table 5.2; dopri5.f).
const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output of Shampine (1986), dopri5.f.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Error tolerances of an adaptive method: component `i` is scaled by
/// `atol + rtol · max(|y0_i|, |y1_i|)`.
///
/// # Example
/// ```
/// use ttas::ode::Tolerances;
/// let tol = Tolerances::new(1e-8, 1e-10)?;
/// assert_eq!((tol.rtol(), tol.atol()), (1e-8, 1e-10));
/// assert!(Tolerances::new(0.0, 0.0).is_err());
/// assert!(Tolerances::new(f64::NAN, 1e-6).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<T> {
    rtol: T,
    atol: T,
}

impl<T: Scalar> Tolerances<T> {
    /// Relative tolerance `rtol` \[-\] and absolute tolerance `atol` \[units of y\], both ≥ 0 and
    /// not both zero.
    ///
    /// # Errors
    /// [`ParamError::NotFinite`] / [`ParamError::Negative`] for a bad value,
    /// [`ParamError::Inconsistent`] when both are zero.
    pub fn new(rtol: T, atol: T) -> Result<Self, ParamError> {
        let rtol = check::non_negative("rtol", rtol)?;
        let atol = check::non_negative("atol", atol)?;
        if !(rtol + atol > T::zero()) {
            return Err(ParamError::Inconsistent {
                field: "rtol",
                value: to_f64(rtol),
                other: "atol",
                other_value: to_f64(atol),
            });
        }
        Ok(Self { rtol, atol })
    }

    /// The relative tolerance.
    #[must_use]
    pub fn rtol(&self) -> T {
        self.rtol
    }

    /// The absolute tolerance.
    #[must_use]
    pub fn atol(&self) -> T {
        self.atol
    }
}

/// Step-size control of [`Dopri5`]; the defaults are Hairer's.
///
/// | field | default | accepted range |
/// |---|---|---|
/// | `safety` | 0.9 | (0, 1] |
/// | `beta` (PI, Hairer's β) | 0.04 | [0, 0.2] |
/// | `fac_min` (smallest `h_new / h`) | 0.2 | (0, 1] |
/// | `fac_max` (largest `h_new / h`) | 10 | [1, 1e6] |
/// | `h_min` \[s\] | 0 | ≥ 0, ≤ `h_max` |
/// | `h_max` \[s\] | +∞ | > 0 |
/// | `max_rejects` (consecutive, per step) | 100 | ≥ 1 |
///
/// # Example
/// ```
/// use ttas::ode::StepControl;
/// let c = StepControl::<f64>::default().with_h_max(0.01)?.with_beta(0.0)?;
/// assert_eq!(c.h_max(), 0.01);
/// assert!(StepControl::<f64>::default().with_safety(1.5).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepControl<T> {
    safety: T,
    beta: T,
    fac_min: T,
    fac_max: T,
    h_min: T,
    h_max: T,
    max_rejects: u32,
}

impl<T: Scalar> Default for StepControl<T> {
    fn default() -> Self {
        Self {
            safety: lit(0.9),
            beta: lit(0.04),
            fac_min: lit(0.2),
            fac_max: lit(10.0),
            h_min: T::zero(),
            h_max: lit(f64::INFINITY),
            max_rejects: 100,
        }
    }
}

impl<T: Scalar> StepControl<T> {
    /// Sets the safety factor.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] / [`ParamError::NotPositive`] outside (0, 1].
    pub fn with_safety(mut self, safety: T) -> Result<Self, ParamError> {
        self.safety = check::in_range("safety", check::positive("safety", safety)?, 0.0, 1.0)?;
        Ok(self)
    }

    /// Sets the PI coefficient β (0 gives the classical I controller).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] outside [0, 0.2].
    pub fn with_beta(mut self, beta: T) -> Result<Self, ParamError> {
        self.beta = check::in_range("beta", beta, 0.0, 0.2)?;
        Ok(self)
    }

    /// Sets the smallest step ratio `h_new / h`.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] / [`ParamError::NotPositive`] outside (0, 1].
    pub fn with_fac_min(mut self, fac_min: T) -> Result<Self, ParamError> {
        self.fac_min = check::in_range("fac_min", check::positive("fac_min", fac_min)?, 0.0, 1.0)?;
        Ok(self)
    }

    /// Sets the largest step ratio `h_new / h`.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] outside [1, 1e6].
    pub fn with_fac_max(mut self, fac_max: T) -> Result<Self, ParamError> {
        self.fac_max = check::in_range("fac_max", fac_max, 1.0, 1e6)?;
        Ok(self)
    }

    /// Sets the smallest step size \[s\]; a shorter step (other than one landing on a stop time)
    /// is a [`OdeError::StepSizeUnderflow`].
    ///
    /// # Errors
    /// [`ParamError::Negative`] / [`ParamError::NotFinite`], or [`ParamError::Inconsistent`]
    /// when above `h_max`.
    pub fn with_h_min(mut self, h_min: T) -> Result<Self, ParamError> {
        let h_min = check::non_negative("h_min", h_min)?;
        if h_min > self.h_max {
            return Err(inconsistent_h(h_min, self.h_max));
        }
        self.h_min = h_min;
        Ok(self)
    }

    /// Sets the largest step size \[s\] (`+∞` allowed).
    ///
    /// # Errors
    /// [`ParamError::NotPositive`] unless `h_max > 0` (NaN included), or
    /// [`ParamError::Inconsistent`] when below `h_min`.
    pub fn with_h_max(mut self, h_max: T) -> Result<Self, ParamError> {
        if !(h_max > T::zero()) {
            return Err(ParamError::NotPositive {
                field: "h_max",
                value: to_f64(h_max),
            });
        }
        if h_max < self.h_min {
            return Err(inconsistent_h(self.h_min, h_max));
        }
        self.h_max = h_max;
        Ok(self)
    }

    /// Sets the number of consecutive rejections after which a step is an underflow.
    ///
    /// # Errors
    /// [`ParamError::NotPositive`] for 0.
    pub fn with_max_rejects(mut self, max_rejects: u32) -> Result<Self, ParamError> {
        if max_rejects == 0 {
            return Err(ParamError::NotPositive {
                field: "max_rejects",
                value: 0.0,
            });
        }
        self.max_rejects = max_rejects;
        Ok(self)
    }

    /// The largest step size \[s\].
    #[must_use]
    pub fn h_max(&self) -> T {
        self.h_max
    }

    /// The smallest step size \[s\].
    #[must_use]
    pub fn h_min(&self) -> T {
        self.h_min
    }
}

fn inconsistent_h<T: Scalar>(h_min: T, h_max: T) -> ParamError {
    ParamError::Inconsistent {
        field: "h_min",
        value: to_f64(h_min),
        other: "h_max",
        other_value: to_f64(h_max),
    }
}

/// Coefficients converted to `T` once.
#[derive(Debug, Clone, Copy)]
struct Coeffs<T> {
    c: [T; 4],
    a2: T,
    a3: [T; 2],
    a4: [T; 3],
    a5: [T; 4],
    a6: [T; 5],
    a7: [T; 5],
    e: [T; 6],
    d: [T; 6],
}

impl<T: Scalar> Coeffs<T> {
    fn new() -> Self {
        Self {
            c: [lit(C2), lit(C3), lit(C4), lit(C5)],
            a2: lit(A21),
            a3: [lit(A31), lit(A32)],
            a4: [lit(A41), lit(A42), lit(A43)],
            a5: [lit(A51), lit(A52), lit(A53), lit(A54)],
            a6: [lit(A61), lit(A62), lit(A63), lit(A64), lit(A65)],
            a7: [lit(A71), lit(A73), lit(A74), lit(A75), lit(A76)],
            e: [lit(E1), lit(E3), lit(E4), lit(E5), lit(E6), lit(E7)],
            d: [lit(D1), lit(D3), lit(D4), lit(D5), lit(D6), lit(D7)],
        }
    }
}

/// The adaptive Dormand–Prince 5(4) stepper.
///
/// Keeps its step-size proposal across calls ([`next_step`](Dopri5::next_step)), so a caller
/// integrating one controller interval at a time does not restart the initial-step heuristic;
/// [`Stepper::reset`] forgets only the cached derivative.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// use ttas::ode::{Dopri5, OdeSystem, Stepper, Tolerances};
/// struct Decay;
/// impl OdeSystem<f64, 1> for Decay {
///     type Error = core::convert::Infallible;
///     fn rhs(&self, _t: f64, y: &SVector<f64, 1>, d: &mut SVector<f64, 1>) -> Result<(), Self::Error> {
///         *d = -*y;
///         Ok(())
///     }
/// }
/// let mut s = Dopri5::new(Tolerances::new(1e-9, 1e-12)?);
/// let (mut t, mut y) = (0.0, SVector::<f64, 1>::new(1.0));
/// while t < 2.0 {
///     s.step(&Decay, &mut t, &mut y, 2.0)?;
/// }
/// assert!((y[0] - (-2.0f64).exp()).abs() < 1e-9);
/// assert!(s.next_step().is_some());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dopri5<T: Scalar, const N: usize> {
    tol: Tolerances<T>,
    ctl: StepControl<T>,
    #[cfg_attr(feature = "serde", serde(skip, default = "Coeffs::new"))]
    co: Coeffs<T>,
    /// Stages of the last attempt; after an accepted step, those of that step.
    k: [SVector<T, N>; 7],
    t0: T,
    t1: T,
    y0: SVector<T, N>,
    y1: SVector<T, N>,
    h_last: T,
    rcont: [SVector<T, N>; 5],
    rcont_valid: bool,
    has_step: bool,
    /// `k[6] = f(t1, y1)` is valid.
    fsal_valid: bool,
    h_next: Option<T>,
    fac_old: T,
    last_rejected: bool,
    stats: Stats,
}

impl<T: Scalar, const N: usize> Dopri5<T, N> {
    /// A stepper with tolerances `tol` and Hairer's default step control.
    #[must_use]
    pub fn new(tol: Tolerances<T>) -> Self {
        Self::with_control(tol, StepControl::default())
    }

    /// A stepper with tolerances `tol` and step control `ctl`.
    ///
    /// # Example
    /// ```
    /// use ttas::ode::{Dopri5, StepControl, Tolerances};
    /// let s = Dopri5::<f64, 4>::with_control(
    ///     Tolerances::new(1e-7, 1e-7)?,
    ///     StepControl::default().with_h_max(0.5)?,
    /// );
    /// assert_eq!(s.next_step(), None);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_control(tol: Tolerances<T>, ctl: StepControl<T>) -> Self {
        Self {
            tol,
            ctl,
            co: Coeffs::new(),
            k: [SVector::zeros(); 7],
            t0: T::zero(),
            t1: T::zero(),
            y0: SVector::zeros(),
            y1: SVector::zeros(),
            h_last: T::zero(),
            rcont: [SVector::zeros(); 5],
            rcont_valid: false,
            has_step: false,
            fsal_valid: false,
            h_next: None,
            fac_old: lit(1e-4),
            last_rejected: false,
            stats: Stats::default(),
        }
    }

    /// The step size the next step will try \[s\], once known (after a step, or a hint).
    #[must_use]
    pub fn next_step(&self) -> Option<T> {
        self.h_next
    }

    /// Sets the step size the next step tries (e.g. the last accepted step of an earlier run).
    ///
    /// # Errors
    /// [`ParamError::NotPositive`] unless `h > 0` and finite.
    pub fn set_step_hint(&mut self, h: T) -> Result<(), ParamError> {
        self.h_next = Some(check::positive("h", h)?);
        Ok(())
    }

    /// Forgets the cached derivative, the step-size proposal and the controller memory: the
    /// next step starts like a fresh stepper (initial step by `HINIT`). Statistics are kept.
    pub fn restart(&mut self) {
        self.fsal_valid = false;
        self.h_next = None;
        self.fac_old = lit(1e-4);
        self.last_rejected = false;
    }

    /// The tolerances.
    #[must_use]
    pub fn tolerances(&self) -> Tolerances<T> {
        self.tol
    }

    /// The size of the last accepted step \[s\], if any.
    #[must_use]
    pub fn last_step(&self) -> Option<T> {
        self.has_step.then_some(self.h_last)
    }

    /// Hairer's `HINIT`: starting step from `f0 = k[0]` and one explicit Euler trial.
    fn hinit<S: OdeSystem<T, N> + ?Sized>(
        &mut self,
        sys: &S,
        t: T,
        y: &SVector<T, N>,
        h_cap: T,
    ) -> Result<T, OdeError<S::Error>> {
        let (rtol, atol) = (self.tol.rtol, self.tol.atol);
        let f0 = self.k[0];
        let mut dnf = T::zero();
        let mut dny = T::zero();
        for (yi, fi) in y.iter().zip(f0.iter()) {
            let sk = atol + rtol * yi.abs();
            dnf += (*fi / sk) * (*fi / sk);
            dny += (*yi / sk) * (*yi / sk);
        }
        let tiny: T = lit(1e-10);
        let mut h = if dnf <= tiny || dny <= tiny {
            lit(1e-6)
        } else {
            (dny / dnf).sqrt() * lit(0.01)
        };
        h = h.min(h_cap);
        let y1 = *y + f0 * h;
        let mut f1 = SVector::<T, N>::zeros();
        let th = t + h;
        sys.rhs(th, &y1, &mut f1).map_err(model(th))?;
        self.stats.n_eval += 1;
        let mut der2 = T::zero();
        for ((yi, fi0), fi1) in y.iter().zip(f0.iter()).zip(f1.iter()) {
            let sk = atol + rtol * yi.abs();
            let d = (*fi1 - *fi0) / sk;
            der2 += d * d;
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= lit(1e-15) {
            (h * lit(1e-3)).max(lit(1e-6))
        } else {
            (lit::<T>(0.01) / der12).powf(lit(0.2))
        };
        let h = (h * lit(100.0)).min(h1).min(h_cap);
        // A non-finite trial derivative leaves NaN here; fall back to a cautious start.
        Ok(if h.is_finite() && h > T::zero() {
            h
        } else {
            h_cap.min(lit(1e-6))
        })
    }

    /// Dense-output coefficients of the last accepted step (CONTD5), computed on demand.
    fn ensure_rcont(&mut self) {
        if self.rcont_valid {
            return;
        }
        let h = self.h_last;
        let k = &self.k;
        let d = &self.co.d;
        let ydiff = self.y1 - self.y0;
        let bspl = k[0] * h - ydiff;
        self.rcont = [
            self.y0,
            ydiff,
            bspl,
            ydiff - k[6] * h - bspl,
            (k[0] * d[0] + k[2] * d[1] + k[3] * d[2] + k[4] * d[3] + k[5] * d[4] + k[6] * d[5]) * h,
        ];
        self.rcont_valid = true;
    }
}

impl<T: Scalar, const N: usize> Stepper<T, N> for Dopri5<T, N> {
    fn step<S: OdeSystem<T, N> + ?Sized>(
        &mut self,
        sys: &S,
        t: &mut T,
        y: &mut SVector<T, N>,
        t_limit: T,
    ) -> Result<StepInfo<T>, OdeError<S::Error>> {
        check_step_args(*t, y, t_limit)?;
        let t_start = *t;
        // FSAL: reuse f(t1, y1) when continuing from exactly the last step's end.
        // Exact comparison intended: the cache is valid only at the very same point.
        #[allow(clippy::float_cmp)]
        let reuse = self.fsal_valid && t_start == self.t1 && *y == self.y1;
        self.has_step = false;
        self.rcont_valid = false;
        if reuse {
            self.k[0] = self.k[6];
        } else {
            sys.rhs(t_start, y, &mut self.k[0])
                .map_err(model(t_start))?;
            self.stats.n_eval += 1;
            if !all_finite(&self.k[0]) {
                return Err(OdeError::NonFinite { t: to_f64(t_start) });
            }
        }
        self.fsal_valid = false;
        let h_cap = self.ctl.h_max.min(t_limit - t_start);
        let mut h = match self.h_next {
            Some(h) => h,
            None => self.hinit(sys, t_start, y, h_cap)?,
        };
        h = h.min(self.ctl.h_max);

        let co = self.co;
        let (rtol, atol) = (self.tol.rtol, self.tol.atol);
        let one = T::one();
        let expo1 = lit::<T>(0.2) - self.ctl.beta * lit(0.75);
        let facc1 = one / self.ctl.fac_min;
        let facc2 = one / self.ctl.fac_max;
        let eps = T::default_epsilon();
        let landing: T = lit(1.01);
        let n_inv = one / lit::<T>(N.max(1) as f64);
        let mut rejected = 0_u32;
        loop {
            let h_proposed = h;
            let landed = t_start + landing * h >= t_limit;
            if landed {
                h = t_limit - t_start;
            }
            let too_small = !landed && h < self.ctl.h_min;
            if too_small
                || !(lit::<T>(0.1) * h > eps * t_start.abs())
                || rejected >= self.ctl.max_rejects
            {
                return Err(OdeError::StepSizeUnderflow {
                    t: to_f64(t_start),
                    h: to_f64(h),
                });
            }
            // Stages 2..7.
            let k = &mut self.k;
            let [c2, c3, c4, c5] = co.c;
            let y2 = *y + k[0] * (h * co.a2);
            let t2 = t_start + c2 * h;
            sys.rhs(t2, &y2, &mut k[1]).map_err(model(t2))?;
            let y3 = *y + (k[0] * co.a3[0] + k[1] * co.a3[1]) * h;
            let t3 = t_start + c3 * h;
            sys.rhs(t3, &y3, &mut k[2]).map_err(model(t3))?;
            let y4 = *y + (k[0] * co.a4[0] + k[1] * co.a4[1] + k[2] * co.a4[2]) * h;
            let t4 = t_start + c4 * h;
            sys.rhs(t4, &y4, &mut k[3]).map_err(model(t4))?;
            let y5 =
                *y + (k[0] * co.a5[0] + k[1] * co.a5[1] + k[2] * co.a5[2] + k[3] * co.a5[3]) * h;
            let t5 = t_start + c5 * h;
            sys.rhs(t5, &y5, &mut k[4]).map_err(model(t5))?;
            let y6 = *y
                + (k[0] * co.a6[0]
                    + k[1] * co.a6[1]
                    + k[2] * co.a6[2]
                    + k[3] * co.a6[3]
                    + k[4] * co.a6[4])
                    * h;
            let t6 = t_start + h;
            sys.rhs(t6, &y6, &mut k[5]).map_err(model(t6))?;
            let y_new = *y
                + (k[0] * co.a7[0]
                    + k[2] * co.a7[1]
                    + k[3] * co.a7[2]
                    + k[4] * co.a7[3]
                    + k[5] * co.a7[4])
                    * h;
            let t_new = if landed { t_limit } else { t_start + h };
            sys.rhs(t_new, &y_new, &mut k[6]).map_err(model(t_new))?;
            self.stats.n_eval += 6;
            let err_vec = (k[0] * co.e[0]
                + k[2] * co.e[1]
                + k[3] * co.e[2]
                + k[4] * co.e[3]
                + k[5] * co.e[4]
                + k[6] * co.e[5])
                * h;
            let mut err = T::zero();
            for ((ei, y0i), y1i) in err_vec.iter().zip(y.iter()).zip(y_new.iter()) {
                let sk = atol + rtol * y0i.abs().max(y1i.abs());
                err += (*ei / sk) * (*ei / sk);
            }
            let err = (err * n_inv).sqrt();

            if err.is_finite() && err <= one {
                // Accepted.
                let fac11 = err.powf(expo1);
                let fac = (fac11 / self.fac_old.powf(self.ctl.beta) / self.ctl.safety)
                    .min(facc1)
                    .max(facc2);
                let mut h_new = (h / fac).min(self.ctl.h_max);
                self.fac_old = err.max(lit(1e-4));
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                if landed {
                    // A step shortened to land says nothing against the longer proposal.
                    h_new = h_new.max(h_proposed.min(self.ctl.h_max));
                }
                self.last_rejected = false;
                self.h_next = Some(h_new);
                if !all_finite(&y_new) || !all_finite(&self.k[6]) {
                    return Err(OdeError::NonFinite { t: to_f64(t_new) });
                }
                self.t0 = t_start;
                self.y0 = *y;
                self.t1 = t_new;
                self.y1 = y_new;
                self.h_last = h;
                self.has_step = true;
                self.fsal_valid = true;
                self.stats.n_accepted += 1;
                *t = t_new;
                *y = y_new;
                return Ok(StepInfo {
                    t_prev: t_start,
                    h,
                    err,
                    rejected,
                    landed,
                });
            }
            // Rejected.
            rejected += 1;
            self.stats.n_rejected += 1;
            self.last_rejected = true;
            h = if err.is_finite() {
                let fac11 = err.powf(expo1);
                h / facc1.min(fac11 / self.ctl.safety)
            } else {
                h * self.ctl.fac_min
            };
        }
    }

    fn interpolate<S: OdeSystem<T, N> + ?Sized>(
        &mut self,
        _sys: &S,
        s: T,
        out: &mut SVector<T, N>,
    ) -> Result<(), OdeError<S::Error>> {
        if !self.has_step {
            return Err(OdeError::NoStep);
        }
        self.ensure_rcont();
        let theta = (s - self.t0) / self.h_last;
        let theta1 = T::one() - theta;
        let r = &self.rcont;
        *out = r[0] + (r[1] + (r[2] + (r[3] + r[4] * theta1) * theta) * theta1) * theta;
        Ok(())
    }

    fn reset(&mut self) {
        self.fsal_valid = false;
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}

/// `serde` (feature `serde`): [`Tolerances`] as `{rtol, atol}` (both required, validated by
/// [`Tolerances::new`]); [`StepControl`] as `{safety, beta, fac_min, fac_max, h_min, h_max,
/// max_rejects}`, validated by its `with_*` setters, missing fields from
/// [`StepControl::default`]. An unlimited `h_max` (+∞, the default) is written as an absent
/// field (JSON has no infinity); an absent or `null` `h_max` reads as +∞.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{StepControl, Tolerances};
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Tolerances",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct TolRepr<T: Scalar> {
        rtol: T,
        atol: T,
    }

    impl<T: Scalar> From<&Tolerances<T>> for TolRepr<T> {
        fn from(t: &Tolerances<T>) -> Self {
            Self {
                rtol: t.rtol,
                atol: t.atol,
            }
        }
    }

    impl<T: Scalar> TolRepr<T> {
        fn build(self) -> Result<Tolerances<T>, ParamError> {
            Tolerances::new(self.rtol, self.atol)
        }
    }

    crate::serde_impls::via_repr!(Tolerances, TolRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "StepControl",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct ControlRepr<T: Scalar> {
        safety: T,
        beta: T,
        fac_min: T,
        fac_max: T,
        h_min: T,
        #[serde(skip_serializing_if = "Option::is_none")]
        h_max: Option<T>,
        max_rejects: u32,
    }

    impl<T: Scalar> From<&StepControl<T>> for ControlRepr<T> {
        fn from(c: &StepControl<T>) -> Self {
            Self {
                safety: c.safety,
                beta: c.beta,
                fac_min: c.fac_min,
                fac_max: c.fac_max,
                h_min: c.h_min,
                h_max: if c.h_max.is_finite() {
                    Some(c.h_max)
                } else {
                    None
                },
                max_rejects: c.max_rejects,
            }
        }
    }

    impl<T: Scalar> Default for ControlRepr<T> {
        fn default() -> Self {
            Self::from(&StepControl::default())
        }
    }

    impl<T: Scalar> ControlRepr<T> {
        fn build(self) -> Result<StepControl<T>, ParamError> {
            let mut c = StepControl::default()
                .with_safety(self.safety)?
                .with_beta(self.beta)?
                .with_fac_min(self.fac_min)?
                .with_fac_max(self.fac_max)?;
            if let Some(h_max) = self.h_max {
                c = c.with_h_max(h_max)?;
            }
            c.with_h_min(self.h_min)?.with_max_rejects(self.max_rejects)
        }
    }

    crate::serde_impls::via_repr!(StepControl, ControlRepr);
}
