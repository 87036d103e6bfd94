//! Extended Kalman filter on the swing state `x = [θ, ψ, θ̇, ψ̇]`: rope angles from the
//! position fix or a rope-angle sensor, rates estimated.
//!
//! **Model.** The swing equations of [`crate::swing`] with the specific force `A` as a known
//! input ([`SwingInput`]):
//!
//! ```text
//! A  = f/m − g z0 − D̈                 f = Σ T_i e_i (load cells, directions from the fix),
//!                                      D̈ from the MRU at the jib head
//! θ̈ = (A·e_θ)/(l cos²ψ) − 2 (l̇/l) θ̇ + 2 tanψ θ̇ ψ̇
//! ψ̈ = (A·e_ψ)/l − 2 (l̇/l) ψ̇ − sinψ cosψ θ̇²
//! ```
//!
//! with `A` held over a prediction step and `l(τ) = l + l̇τ + l̈τ²/2`. Unmodelled accelerations
//! (errors of `A`, of `m̂`, the input's variation over the step) are white noise of spectral
//! density `q` \[rad²/s³\] on each of `θ̈, ψ̈`.
//!
//! **Discretisation** over a step `Δ` (split into substeps of at most `max_step`): the mean by
//! classical RK4; the covariance `P ← Φ P Φᵀ + Q` with `Φ = I + JΔ + (JΔ)²/2` (`J = ∂f/∂x`
//! analytic, at the start of the substep) and, per axis, `Q = q [[Δ³/3, Δ²/2], [Δ²/2, Δ]]`.
//!
//! ```text
//! ∂θ̈/∂θ = A·∂_θe_θ/(l c²)      ∂θ̈/∂ψ = A·∂_ψe_θ/(l c²) + 2 s (A·e_θ)/(l c³) + 2 θ̇ψ̇/c²
//! ∂θ̈/∂θ̇ = −2l̇/l + 2 tanψ ψ̇   ∂θ̈/∂ψ̇ = 2 tanψ θ̇
//! ∂ψ̈/∂θ = A·∂_θe_ψ/l           ∂ψ̈/∂ψ = A·∂_ψe_ψ/l − (c² − s²) θ̇²
//! ∂ψ̈/∂θ̇ = −2 s c θ̇            ∂ψ̈/∂ψ̇ = −2l̇/l                  (s, c = sin ψ, cos ψ)
//! ```
//!
//! **Update** with angles `z = [θ, ψ] + v`, `v ~ N(0, R)`: `H = [I 0]`, Joseph form. A
//! measurement of the angles `τ` seconds *before* the filter's time is fused with
//! `H = [I −τI]` (`x(t − τ) ≈ x(t) − τ ẋ(t)`, first order in `τ`; [`SwingFilter::update_delayed`]).
//!
//! **Latency.** [`SwingFilter::predicted`] propagates a copy of the estimate forward by a known
//! latency (the age of the newest measurement) without changing the filter: the estimate the
//! law should act on "now".

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector3};

use crate::estimation::EstimationError;
use crate::scalar::{lit, to_f64, Scalar};
use crate::swing::SwingState;
use crate::validate::{check, ParamError};

/// The known input of a prediction step: the specific force `A` and the hoist state.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::estimation::SwingInput;
/// let u = SwingInput::new(Vector3::zeros(), 25.0_f64, 9.8, Vector3::zeros(), [1.2, 0.0, 0.0]);
/// assert_eq!(u.specific_force, Vector3::new(0.0, 0.0, -9.8));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SwingInput<T: Scalar> {
    /// `A = f/m − g z0 − D̈` \[m/s²\], inertial.
    pub specific_force: Vector3<T>,
    /// `[l, l̇, l̈]` \[m, m/s, m/s²\].
    pub hoist: [T; 3],
}

impl<T: Scalar> SwingInput<T> {
    /// `A = f/m − g z0 − D̈` from the tagline resultant `f` \[N\] (plus any known external
    /// force), mass `m`, gravity `g` and jib-head acceleration `D̈`; hoist `[l, l̇, l̈]`.
    ///
    /// # Example
    /// See [`SwingInput`].
    #[must_use]
    pub fn new(
        force: Vector3<T>,
        mass: T,
        gravity: T,
        jib_head_acc: Vector3<T>,
        hoist: [T; 3],
    ) -> Self {
        Self {
            specific_force: force / mass - Vector3::z() * gravity - jib_head_acc,
            hoist,
        }
    }

    fn is_finite(&self) -> bool {
        self.specific_force.iter().all(|x| x.is_finite())
            && self.hoist.iter().all(|x| x.is_finite())
    }
}

/// `(x, P, Φ)` of a prediction.
type Propagated<T> = (SwingState<T>, Matrix4<T>, Matrix4<T>);

/// An update's innovation: residual, its covariance and the normalised innovation squared.
///
/// # Example
/// See [`SwingFilter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Innovation<T: Scalar> {
    /// `z − H x̂` \[rad\].
    pub residual: Vector2<T>,
    /// `S = H P Hᵀ + R`.
    pub covariance: Matrix2<T>,
    /// `residualᵀ S⁻¹ residual` (χ² with 2 degrees of freedom when consistent).
    pub nis: T,
}

/// The swing EKF (module docs: [`crate::estimation::kalman`]).
///
/// # Example
/// ```
/// use nalgebra::{Matrix2, Matrix4, Vector2, Vector3};
/// use ttas::estimation::{SwingFilter, SwingInput};
/// use ttas::swing::SwingState;
/// let mut f = SwingFilter::new(SwingState::zeros(), Matrix4::identity() * 0.01, 1e-4).unwrap();
/// let input = SwingInput::new(Vector3::zeros(), 25.0_f64, 9.8, Vector3::zeros(), [1.2, 0.0, 0.0]);
/// f.predict(0.01, &input)?;
/// let inn = f.update(&Vector2::new(0.01, 0.0), &(Matrix2::identity() * 1e-6))?;
/// assert!(inn.nis > 0.0 && f.state()[0] > 0.009);
/// # Ok::<(), ttas::estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SwingFilter<T: Scalar> {
    x: SwingState<T>,
    p: Matrix4<T>,
    q: T,
    max_step: T,
    min_cos_psi: T,
}

impl<T: Scalar> SwingFilter<T> {
    /// A filter from the initial estimate `x0`, its covariance `p0` (symmetric, non-negative
    /// diagonal) and the process-noise density `q` ≥ 0 \[rad²/s³\]; substeps of at most 10 ms,
    /// singular below `|cos ψ| = 0.05` (as [`crate::swing::SwingModel::min_cos_psi`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `x0`, `p0` or `q`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Matrix4;
    /// use ttas::{estimation::SwingFilter, swing::SwingState};
    /// assert!(SwingFilter::new(SwingState::zeros(), -Matrix4::<f64>::identity(), 1.0).is_err());
    /// ```
    pub fn new(x0: SwingState<T>, p0: Matrix4<T>, q: T) -> Result<Self, ParamError> {
        for v in x0.iter() {
            check::finite("x0", *v)?;
        }
        for v in p0.iter() {
            check::finite("p0", *v)?;
        }
        for i in 0..4 {
            check::non_negative("p0", p0[(i, i)])?;
            for j in 0..i {
                if p0[(i, j)] != p0[(j, i)] {
                    return Err(ParamError::Inconsistent {
                        field: "p0",
                        value: to_f64(p0[(i, j)]),
                        other: "p0 (transposed)",
                        other_value: to_f64(p0[(j, i)]),
                    });
                }
            }
        }
        Ok(Self {
            x: x0,
            p: p0,
            q: check::non_negative("q", q)?,
            max_step: lit(0.01),
            min_cos_psi: lit(0.05),
        })
    }

    /// The same filter with substeps of at most `max_step` \[s\] (in `(0, 1]`).
    ///
    /// # Errors
    /// [`ParamError`] naming `max_step`.
    ///
    /// # Example
    /// ```
    /// # use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let f = SwingFilter::new(SwingState::zeros(), nalgebra::Matrix4::identity(), 1.0_f64).unwrap();
    /// assert!(f.with_max_step(0.0).is_err());
    /// assert_eq!(f.with_max_step(0.002).unwrap().max_step(), 0.002);
    /// ```
    pub fn with_max_step(mut self, max_step: T) -> Result<Self, ParamError> {
        self.max_step = check::in_range("max_step", max_step, 1e-9, 1.0)?;
        Ok(self)
    }

    /// Substep bound \[s\] (example: [`SwingFilter::with_max_step`]).
    #[must_use]
    pub fn max_step(&self) -> T {
        self.max_step
    }

    /// The estimate `[θ, ψ, θ̇, ψ̇]` (example: [`SwingFilter`]).
    #[must_use]
    pub fn state(&self) -> SwingState<T> {
        self.x
    }

    /// Its covariance.
    ///
    /// # Example
    /// ```
    /// # use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let f = SwingFilter::new(SwingState::zeros(), nalgebra::Matrix4::identity(), 1.0_f64).unwrap();
    /// assert_eq!(f.covariance(), nalgebra::Matrix4::identity());
    /// assert_eq!(f.process_noise(), 1.0);
    /// ```
    #[must_use]
    pub fn covariance(&self) -> Matrix4<T> {
        self.p
    }

    /// Process-noise density `q` (example: [`SwingFilter::covariance`]).
    #[must_use]
    pub fn process_noise(&self) -> T {
        self.q
    }

    /// Sets the process-noise density `q` ≥ 0 \[rad²/s³\] of the following predictions (the
    /// estimate and its covariance are kept).
    ///
    /// # Errors
    /// [`ParamError`] naming `q`; the filter is then unchanged.
    ///
    /// # Example
    /// ```
    /// # use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let mut f = SwingFilter::new(SwingState::zeros(), nalgebra::Matrix4::identity(), 1.0_f64).unwrap();
    /// f.set_process_noise(2e-5).unwrap();
    /// assert_eq!(f.process_noise(), 2e-5);
    /// assert!(f.set_process_noise(f64::NAN).is_err() && f.process_noise() == 2e-5);
    /// ```
    pub fn set_process_noise(&mut self, q: T) -> Result<(), ParamError> {
        self.q = check::non_negative("q", q)?;
        Ok(())
    }

    /// Restarts from `x0`, `p0` (same checks as [`SwingFilter::new`]).
    ///
    /// # Errors
    /// As [`SwingFilter::new`].
    ///
    /// # Example
    /// ```
    /// # use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let mut f = SwingFilter::new(SwingState::zeros(), nalgebra::Matrix4::identity(), 1.0_f64).unwrap();
    /// f.reset(SwingState::new(0.1, 0.0, 0.0, 0.0), nalgebra::Matrix4::identity()).unwrap();
    /// assert_eq!(f.state()[0], 0.1);
    /// ```
    pub fn reset(&mut self, x0: SwingState<T>, p0: Matrix4<T>) -> Result<(), ParamError> {
        let fresh = Self::new(x0, p0, self.q)?;
        self.x = fresh.x;
        self.p = fresh.p;
        Ok(())
    }

    /// Normalised estimation error squared `(x − x̂)ᵀ P⁻¹ (x − x̂)` against a known truth
    /// (χ² with 4 degrees of freedom for a consistent filter); `None` if `P` is not positive
    /// definite.
    ///
    /// # Example
    /// ```
    /// # use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let f = SwingFilter::new(SwingState::zeros(), nalgebra::Matrix4::identity() * 4.0, 1.0_f64).unwrap();
    /// assert_eq!(f.nees(&SwingState::new(2.0, 0.0, 0.0, 0.0)), Some(1.0));
    /// ```
    #[must_use]
    pub fn nees(&self, truth: &SwingState<T>) -> Option<T> {
        let e = truth - self.x;
        let c = self.p.cholesky()?;
        Some(e.dot(&c.solve(&e)))
    }

    /// Propagates the estimate by `dt` ≥ 0 \[s\] with the input held.
    ///
    /// # Errors
    /// [`EstimationError::Time`] for a negative, non-finite or absurd (over 10⁵ substeps) `dt`;
    /// [`EstimationError::NonFinite`] for a non-finite input or a non-positive hoist length;
    /// [`EstimationError::Singular`] at `|cos ψ|` below its threshold;
    /// [`EstimationError::Diverged`] if the result is not finite. The filter is unchanged on
    /// error.
    ///
    /// # Example
    /// See [`SwingFilter`].
    pub fn predict(&mut self, dt: T, input: &SwingInput<T>) -> Result<(), EstimationError> {
        let (x, p) = self.propagate(dt, input)?;
        self.x = x;
        self.p = p;
        Ok(())
    }

    /// The estimate and covariance `horizon` seconds ahead (latency compensation), the filter
    /// unchanged.
    ///
    /// # Errors
    /// As [`SwingFilter::predict`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix4, Vector3};
    /// use ttas::{estimation::{SwingFilter, SwingInput}, swing::SwingState};
    /// let f = SwingFilter::new(SwingState::new(0.0, 0.0, 0.1, 0.0), Matrix4::identity() * 1e-4, 0.0).unwrap();
    /// let u = SwingInput::new(Vector3::zeros(), 1.0_f64, 9.8, Vector3::zeros(), [1.2, 0.0, 0.0]);
    /// let (x, _) = f.predicted(0.04, &u)?;
    /// assert!((x[0] - 0.004).abs() < 1e-4); // θ advanced by about θ̇·τ
    /// assert_eq!(f.state()[0], 0.0);
    /// # Ok::<(), ttas::estimation::EstimationError>(())
    /// ```
    pub fn predicted(
        &self,
        horizon: T,
        input: &SwingInput<T>,
    ) -> Result<(SwingState<T>, Matrix4<T>), EstimationError> {
        self.propagate(horizon, input)
    }

    /// Fuses a measurement `z = [θ, ψ]` with covariance `r` at the filter's time.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite `z` or `r`;
    /// [`EstimationError::Diverged`] if `S` is not positive definite or the result is not
    /// finite. The filter is unchanged on error.
    ///
    /// # Example
    /// See [`SwingFilter`].
    pub fn update(
        &mut self,
        z: &Vector2<T>,
        r: &Matrix2<T>,
    ) -> Result<Innovation<T>, EstimationError> {
        self.update_delayed(z, r, T::zero())
    }

    /// Fuses a measurement of the angles taken `tau` ≥ 0 seconds before the filter's time
    /// (`H = [I −τI]`, see the module docs).
    ///
    /// # Errors
    /// As [`SwingFilter::update`]; [`EstimationError::Time`] for a negative or non-finite `tau`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix2, Matrix4, Vector2};
    /// use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let mut f = SwingFilter::new(SwingState::new(0.0, 0.0, 0.1, 0.0), Matrix4::identity() * 1e-6, 0.0).unwrap();
    /// // 40 ms ago θ was −0.004 if θ̇ = 0.1: consistent, tiny residual.
    /// let inn = f.update_delayed(&Vector2::new(-0.004, 0.0), &(Matrix2::identity() * 1e-6), 0.04_f64)?;
    /// assert!(inn.residual.norm() < 1e-12);
    /// # Ok::<(), ttas::estimation::EstimationError>(())
    /// ```
    pub fn update_delayed(
        &mut self,
        z: &Vector2<T>,
        r: &Matrix2<T>,
        tau: T,
    ) -> Result<Innovation<T>, EstimationError> {
        if !z.iter().all(|v| v.is_finite()) {
            return Err(EstimationError::NonFinite { field: "z" });
        }
        if !r.iter().all(|v| v.is_finite()) {
            return Err(EstimationError::NonFinite { field: "r" });
        }
        if !tau.is_finite() || tau < T::zero() {
            return Err(EstimationError::Time { dt: to_f64(tau) });
        }
        let (o, l) = (T::one(), T::zero());
        let h = Matrix2x4::new(o, l, -tau, l, l, o, l, -tau);
        self.update_with(&h, z, r)
    }

    /// Fuses a measurement of the rates `z = [θ̇, ψ̇]` with covariance `r` at the filter's
    /// time (`H = [0 I]`: the line speeds' rates, [`crate::estimation::PositionFix::rates`]).
    ///
    /// # Errors
    /// As [`SwingFilter::update`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix2, Matrix4, Vector2};
    /// use ttas::{estimation::SwingFilter, swing::SwingState};
    /// let mut f = SwingFilter::new(SwingState::zeros(), Matrix4::<f64>::identity() * 1e-2, 0.0).unwrap();
    /// f.update_rates(&Vector2::new(0.1, 0.0), &(Matrix2::identity() * 1e-8))?;
    /// assert!((f.state()[2] - 0.1).abs() < 1e-6 && f.state()[0] == 0.0);
    /// # Ok::<(), ttas::estimation::EstimationError>(())
    /// ```
    pub fn update_rates(
        &mut self,
        z: &Vector2<T>,
        r: &Matrix2<T>,
    ) -> Result<Innovation<T>, EstimationError> {
        if !z.iter().all(|v| v.is_finite()) {
            return Err(EstimationError::NonFinite { field: "z" });
        }
        if !r.iter().all(|v| v.is_finite()) {
            return Err(EstimationError::NonFinite { field: "r" });
        }
        let (o, l) = (T::one(), T::zero());
        let h = Matrix2x4::new(l, l, o, l, l, l, l, o);
        self.update_with(&h, z, r)
    }

    /// The Joseph-form update with a measurement matrix `h` (inputs checked finite).
    fn update_with(
        &mut self,
        h: &Matrix2x4<T>,
        z: &Vector2<T>,
        r: &Matrix2<T>,
    ) -> Result<Innovation<T>, EstimationError> {
        let h = *h;
        let residual = z - h * self.x;
        let ph = self.p * h.transpose();
        let s = h * ph + r;
        let s = (s + s.transpose()) * lit::<T>(0.5);
        let c = s.cholesky().ok_or(EstimationError::Diverged {
            quantity: "innovation covariance",
        })?;
        let s_inv = c.inverse();
        let k = ph * s_inv;
        let x = self.x + k * residual;
        let ikh = Matrix4::identity() - k * h;
        let p = ikh * self.p * ikh.transpose() + k * r * k.transpose();
        let p = (p + p.transpose()) * lit::<T>(0.5);
        let nis = residual.dot(&(s_inv * residual));
        if !(x.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite()) && nis.is_finite())
        {
            return Err(EstimationError::Diverged { quantity: "update" });
        }
        self.x = x;
        self.p = p;
        Ok(Innovation {
            residual,
            covariance: s,
            nis,
        })
    }

    /// [`SwingFilter::predict`], returning the step's transition matrix `Φ` (the product of
    /// the substeps' `I + JΔ + (JΔ)²/2`): what a filter augmented with constant states needs to
    /// carry its cross-covariances ([`crate::estimation::bias`]). The state and covariance are
    /// those of `predict`, bit for bit.
    pub(crate) fn predict_transition(
        &mut self,
        dt: T,
        input: &SwingInput<T>,
    ) -> Result<Matrix4<T>, EstimationError> {
        let (x, p, phi) = self.propagate_phi(dt, input)?;
        self.x = x;
        self.p = p;
        Ok(phi)
    }

    /// Replaces the state and covariance (already checked finite and symmetric by the caller:
    /// the augmented filter's joint update).
    pub(crate) fn set(&mut self, x: SwingState<T>, p: Matrix4<T>) {
        self.x = x;
        self.p = p;
    }

    /// `(x, P)` after `dt`.
    fn propagate(
        &self,
        dt: T,
        input: &SwingInput<T>,
    ) -> Result<(SwingState<T>, Matrix4<T>), EstimationError> {
        self.propagate_phi(dt, input).map(|(x, p, _)| (x, p))
    }

    /// `(x, P, Φ)` after `dt`.
    fn propagate_phi(
        &self,
        dt: T,
        input: &SwingInput<T>,
    ) -> Result<Propagated<T>, EstimationError> {
        if !dt.is_finite() || dt < T::zero() {
            return Err(EstimationError::Time { dt: to_f64(dt) });
        }
        if !input.is_finite() {
            return Err(EstimationError::NonFinite { field: "input" });
        }
        if !(input.hoist[0] > T::zero()) {
            return Err(EstimationError::NonFinite {
                field: "input.hoist",
            });
        }
        let mut x = self.x;
        let mut p = self.p;
        let mut phi_total = Matrix4::identity();
        if dt.is_zero() {
            return Ok((x, p, phi_total));
        }
        let n = (dt / self.max_step).ceil();
        if !(n <= lit(1e5)) {
            return Err(EstimationError::Time { dt: to_f64(dt) });
        }
        let n_steps = to_f64(n).max(1.0) as usize;
        let h = dt / lit::<T>(n_steps as f64);
        let a = input.specific_force;
        let [l0, ld0, ldd] = input.hoist;
        let hoist_at = |tau: T| {
            (
                l0 + ld0 * tau + ldd * tau * tau * lit::<T>(0.5),
                ld0 + ldd * tau,
            )
        };
        let half = lit::<T>(0.5);
        for k in 0..n_steps {
            let t0 = h * lit::<T>(k as f64);
            let (l, ld) = hoist_at(t0);
            let (f0, jac) = self.rhs_jac(&x, &a, l, ld)?;
            let (lm, ldm) = hoist_at(t0 + h * half);
            let f1 = self.rhs(&(x + f0 * (h * half)), &a, lm, ldm)?;
            let f2 = self.rhs(&(x + f1 * (h * half)), &a, lm, ldm)?;
            let (le, lde) = hoist_at(t0 + h);
            let f3 = self.rhs(&(x + f2 * h), &a, le, lde)?;
            x += (f0 + (f1 + f2) * lit::<T>(2.0) + f3) * (h / lit::<T>(6.0));
            let jh = jac * h;
            let phi = Matrix4::identity() + jh + jh * jh * half;
            let (q3, q2, q1) = (
                self.q * h * h * h / lit::<T>(3.0),
                self.q * h * h * half,
                self.q * h,
            );
            let mut qd = Matrix4::zeros();
            for i in 0..2 {
                qd[(i, i)] = q3;
                qd[(i, i + 2)] = q2;
                qd[(i + 2, i)] = q2;
                qd[(i + 2, i + 2)] = q1;
            }
            p = phi * p * phi.transpose() + qd;
            p = (p + p.transpose()) * half;
            phi_total = phi * phi_total;
        }
        if !(x.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite())) {
            return Err(EstimationError::Diverged {
                quantity: "prediction",
            });
        }
        Ok((x, p, phi_total))
    }

    /// `ẋ` of the module docs.
    fn rhs(
        &self,
        x: &SwingState<T>,
        a: &Vector3<T>,
        l: T,
        ld: T,
    ) -> Result<SwingState<T>, EstimationError> {
        self.rhs_jac(x, a, l, ld).map(|(f, _)| f)
    }

    /// `ẋ` and `∂ẋ/∂x`.
    fn rhs_jac(
        &self,
        x: &SwingState<T>,
        a: &Vector3<T>,
        l: T,
        ld: T,
    ) -> Result<(SwingState<T>, Matrix4<T>), EstimationError> {
        if !(l > T::zero()) {
            return Err(EstimationError::NonFinite {
                field: "hoist length",
            });
        }
        let (st, ct) = x[0].sin_cos();
        let (sp, cp) = x[1].sin_cos();
        if !(cp.abs() >= self.min_cos_psi) {
            return Err(EstimationError::Singular {
                cos_psi: to_f64(cp),
            });
        }
        let (td, pd) = (x[2], x[3]);
        let z = T::zero();
        let e_t = Vector3::new(ct * cp, z, st * cp);
        let e_p = Vector3::new(-st * sp, -cp, ct * sp);
        let de_t_dt = Vector3::new(-st * cp, z, ct * cp);
        let de_t_dp = Vector3::new(-ct * sp, z, -st * sp);
        let de_p_dt = de_t_dp;
        let de_p_dp = Vector3::new(-st * cp, sp, ct * cp);
        let (a_t, a_p) = (a.dot(&e_t), a.dot(&e_p));
        let c2 = cp * cp;
        let tan = sp / cp;
        let two = lit::<T>(2.0);
        let damp = two * ld / l;
        let theta_acc = a_t / (l * c2) - damp * td + two * tan * td * pd;
        let psi_acc = a_p / l - damp * pd - sp * cp * td * td;
        let f = SwingState::new(td, pd, theta_acc, psi_acc);
        let mut j = Matrix4::zeros();
        j[(0, 2)] = T::one();
        j[(1, 3)] = T::one();
        j[(2, 0)] = a.dot(&de_t_dt) / (l * c2);
        j[(2, 1)] =
            a.dot(&de_t_dp) / (l * c2) + two * sp * a_t / (l * c2 * cp) + two * td * pd / c2;
        j[(2, 2)] = -damp + two * tan * pd;
        j[(2, 3)] = two * tan * td;
        j[(3, 0)] = a.dot(&de_p_dt) / l;
        j[(3, 1)] = a.dot(&de_p_dp) / l - (c2 - sp * sp) * td * td;
        j[(3, 2)] = -two * sp * cp * td;
        j[(3, 3)] = -damp;
        Ok((f, j))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic Jacobian against central differences (test-only), at states away from
    /// the singularity, with every term of the equations active.
    #[test]
    fn jacobian_matches_central_differences() {
        let f = SwingFilter::new(SwingState::zeros(), Matrix4::identity(), 0.0_f64).unwrap();
        let a = Vector3::new(0.7, -0.4, -9.3);
        for x in [
            SwingState::new(0.3, -0.4, 0.5, -0.7),
            SwingState::new(-0.8, 0.9, -1.2, 0.3),
            SwingState::new(0.0, 0.0, 0.0, 0.0),
        ] {
            let (_, j) = f.rhs_jac(&x, &a, 1.3, 0.2).unwrap();
            let h = 1e-6;
            for c in 0..4 {
                let mut xp = x;
                let mut xm = x;
                xp[c] += h;
                xm[c] -= h;
                let d = (f.rhs(&xp, &a, 1.3, 0.2).unwrap() - f.rhs(&xm, &a, 1.3, 0.2).unwrap())
                    / (2.0 * h);
                for r in 0..4 {
                    assert!(
                        (d[r] - j[(r, c)]).abs() < 1e-7,
                        "J[{r},{c}] = {} vs {}",
                        j[(r, c)],
                        d[r]
                    );
                }
            }
        }
    }

    /// The filter's equations are those of `crate::swing`: with `A` from the model's own
    /// resultant and jib-head acceleration, θ̈ and ψ̈ agree with `SwingModel::evaluate`.
    #[test]
    fn rhs_equals_the_swing_model() {
        use crate::crane::Crane;
        use crate::payload::Payload;
        use crate::ship::SineExcitation;
        use crate::swing::{HoistProfile, SwingModel};
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::linear(1.2, 0.05).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        );
        let q = SwingState::<f64>::new(0.2, -0.1, 0.3, -0.2);
        let out = model.evaluate(0.8, &q, &[20.0, 15.0, 12.0]).unwrap();
        let input = SwingInput::new(
            out.resultant,
            25.0,
            9.8,
            out.crane.jib_head.acceleration,
            out.hoist,
        );
        let f = SwingFilter::new(SwingState::zeros(), Matrix4::identity(), 0.0).unwrap();
        let d = f
            .rhs(&q, &input.specific_force, out.hoist[0], out.hoist[1])
            .unwrap();
        assert!((d[2] - out.theta_acc).abs() < 1e-12 && (d[3] - out.psi_acc).abs() < 1e-12);
    }
}
