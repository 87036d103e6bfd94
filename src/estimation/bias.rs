//! Online estimation of the observable sensor biases: the constant offset of the position
//! fix's rope angles.
//!
//! **What is observable** (the table of `docs/sensing.md`). Of the candidate biases — the MRU's roll/pitch/yaw attitude
//! bias, the four encoders' zero offsets, the four load cells' gains — the data (four line
//! lengths for three position coordinates, the pendulum's dynamics driven by the measured
//! forces, the rope-angle sensor) determine well only what makes the fix's rope angles lean:
//!
//! - an MRU roll/pitch bias `b` rotates every crane point, hence the fix `P − D`, by `b`
//!   about the ship origin: the fix's angles are off by a constant `c ≈ M b`;
//! - encoder zero offsets `δL` move the fix by `(JᵀWJ)⁻¹JᵀW δL`: the part along the rope
//!   changes the rope length, the part across it is again a constant angle offset `c`. The
//!   part of `δL` the least squares rejects (one combination of four, the fix's residual) is
//!   seen instantly but harms nothing; the part that moves the fix is not seen by the ranges
//!   at all, only by what measures the angles otherwise;
//! - the offset `c`, whatever its cause, is observed twice over: the rope-angle sensor
//!   measures the inertial angles directly, and the pendulum hangs along the specific force
//!   `A` (known from gravity, the load cells and the MRU), so a fix that keeps showing it
//!   leaning against `A` has an offset.
//!
//! The MRU bias and the encoder offsets are confounded in what they do to the fix (at rest
//! neither is known to better than about half its prior, [`crate::estimation::observability`]),
//! but their sum `c` is determined within seconds: `c` is what is estimated.
//!
//! Not estimated, stated as limits: the rope-length part of encoder offsets (seen only through
//! the pendulum's frequency, weakly, and harmless to the law beside the angles); a common
//! load-cell gain (indistinguishable from the mass: every force and `m̂` scale alike, and
//! `A = f/m̂` is unchanged); differential tagline gains (seen only through the force balance,
//! to about 5 % in a minute: no better than the data sheet); the MRU's yaw (a rotation about
//! the vertical changes no range and no force balance: unseen at rest, seen by the rope-angle
//! sensor only while the rope swings). A constant unmodelled horizontal force (a steady wind)
//! leans the pendulum as an offset would: against the dynamics alone it reads as `c`; the
//! rope-angle sensor separates the two.
//!
//! **The augmented filter.** The swing EKF's state ([`crate::estimation::kalman`]) augmented
//! with the offset, `x = [θ, ψ, θ̇, ψ̇, c_θ, c_ψ]`, `c` a random walk of density `q_c`
//! (\[rad²/s\], small: a bias, not a signal):
//!
//! ```text
//! predict:  x_s ← f(x_s) (the swing EKF's RK4),  c ← c
//!           P_ss ← Φ P_ss Φᵀ + Q,   P_sc ← Φ P_sc,   P_cc ← P_cc + q_c Δ I
//! fix:      z = [θ, ψ] + c + v,           H = [I 0 I]
//! sensor:   z = [θ, ψ](t − τ) + v,        H = [I −τI 0]      (rope-angle sensor, inertial)
//! start:    x_s = [z − c₀, 0, 0],  P_θθ = R + P_cc,  P_θc = −P_cc    (first fix)
//! ```
//!
//! with the joint Joseph-form update. The swing state is then the fix corrected by the
//! estimated offset: what the law gets. Without information the offset stays at its prior
//! (`c₀ = 0`, covariance `σ₀² I` growing only by `q_c t`): an unobservable offset is held,
//! not drifting.

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Matrix4x2, SMatrix, Vector2};

use crate::estimation::{EstimationError, Innovation, SwingFilter, SwingInput};
use crate::scalar::{lit, to_f64, Scalar};
use crate::swing::SwingState;
use crate::validate::{check, ParamError};

/// Tuning of the angle-offset estimation, valid by construction.
///
/// # Example
/// ```
/// use ttas::estimation::BiasSettings;
/// let s = BiasSettings::<f64>::typical();
/// assert_eq!(s.prior_sigma(), 1f64.to_radians());
/// assert!(BiasSettings::new(0.0_f64, 1e-12).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasSettings<T: Scalar> {
    prior_sigma: T,
    drift: T,
}

impl<T: Scalar> BiasSettings<T> {
    /// Prior standard deviation of each angle offset `σ₀` \[rad\] > 0 and its random-walk
    /// density `q_c` \[rad²/s\] ≥ 0.
    ///
    /// # Errors
    /// [`ParamError`] naming `prior_sigma` or `drift`.
    pub fn new(prior_sigma: T, drift: T) -> Result<Self, ParamError> {
        Ok(Self {
            prior_sigma: check::positive("prior_sigma", prior_sigma)?,
            drift: check::non_negative("drift", drift)?,
        })
    }

    /// `σ₀ = 1°` (twice the 0.5° attitude bias of an MRU's data sheet, and the offset 5 mm
    /// encoder offsets give on a 0.6 m rope), `q_c = 1e-12 rad²/s` (0.0005° of drift
    /// over a minute).
    ///
    /// # Example
    /// See [`BiasSettings`].
    #[must_use]
    pub fn typical() -> Self {
        Self {
            prior_sigma: lit(core::f64::consts::PI / 180.0),
            drift: lit(1e-12),
        }
    }

    /// `σ₀` \[rad\].
    #[must_use]
    pub fn prior_sigma(&self) -> T {
        self.prior_sigma
    }

    /// `q_c` \[rad²/s\].
    #[must_use]
    pub fn drift(&self) -> T {
        self.drift
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::BiasSettings;
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "BiasSettings",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        prior_sigma: T,
        drift: T,
    }

    impl<T: Scalar> From<&BiasSettings<T>> for Repr<T> {
        fn from(s: &BiasSettings<T>) -> Self {
            Self {
                prior_sigma: s.prior_sigma,
                drift: s.drift,
            }
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<BiasSettings<T>, ParamError> {
            BiasSettings::new(self.prior_sigma, self.drift)
        }
    }

    crate::serde_impls::via_repr!(BiasSettings, Repr);
}

/// The offset part of the augmented filter (module docs: [`crate::estimation::bias`]): the
/// offset, its covariance and its cross-covariance with the swing state of the
/// [`SwingFilter`] it is used with.
///
/// # Example
/// ```
/// use nalgebra::{Matrix2, Matrix4, Vector2, Vector3};
/// use ttas::estimation::{AngleOffset, BiasSettings, SwingFilter, SwingInput};
/// use ttas::swing::SwingState;
/// let mut f = SwingFilter::new(SwingState::zeros(), Matrix4::identity() * 1e-4, 1e-6).unwrap();
/// let mut c = AngleOffset::new(BiasSettings::<f64>::typical());
/// let r = Matrix2::identity() * 1e-8;
/// // A pendulum at rest whose fix keeps reading θ = 0.01: the offset takes it.
/// c.start(&mut f, &Vector2::new(0.01, 0.0), &r)?;
/// let u = SwingInput::new(Vector3::zeros(), 25.0, 9.8, Vector3::zeros(), [1.2, 0.0, 0.0]);
/// for _ in 0..500 {
///     c.predict(&mut f, 0.01, &u)?;
///     c.update_fix(&mut f, &Vector2::new(0.01, 0.0), &r)?;
/// }
/// assert!((c.offset()[0] - 0.01).abs() < 1e-4 && f.state()[0].abs() < 1e-4);
/// # Ok::<(), ttas::estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AngleOffset<T: Scalar> {
    settings: BiasSettings<T>,
    c: Vector2<T>,
    pcc: Matrix2<T>,
    psc: Matrix4x2<T>,
}

impl<T: Scalar> AngleOffset<T> {
    /// The prior: zero offset, covariance `σ₀² I`, uncorrelated with the swing state.
    ///
    /// # Example
    /// See [`AngleOffset`].
    #[must_use]
    pub fn new(settings: BiasSettings<T>) -> Self {
        let s2 = settings.prior_sigma * settings.prior_sigma;
        Self {
            settings,
            c: Vector2::zeros(),
            pcc: Matrix2::identity() * s2,
            psc: Matrix4x2::zeros(),
        }
    }

    /// The estimated offset `[c_θ, c_ψ]` of the fix's angles \[rad\].
    #[must_use]
    pub fn offset(&self) -> Vector2<T> {
        self.c
    }

    /// Its covariance \[rad²\].
    #[must_use]
    pub fn covariance(&self) -> Matrix2<T> {
        self.pcc
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> BiasSettings<T> {
        self.settings
    }

    /// Starts `filter` from the first fix `z` (covariance `r`): angles `z − c`, rates zero
    /// with the filter's own rate covariance, the offset's uncertainty added to the angles'
    /// and their correlation `−P_cc`.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite `z` or `r`. Nothing changes on error.
    pub fn start(
        &mut self,
        filter: &mut SwingFilter<T>,
        z: &Vector2<T>,
        r: &Matrix2<T>,
    ) -> Result<(), EstimationError> {
        if !(z.iter().chain(r.iter()).all(|v| v.is_finite())) {
            return Err(EstimationError::NonFinite { field: "fix" });
        }
        let a = z - self.c;
        let mut p = filter.covariance();
        for i in 0..4 {
            for j in 0..4 {
                if i < 2 || j < 2 {
                    p[(i, j)] = T::zero();
                }
            }
        }
        let angles = r + self.pcc;
        p.fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&((angles + angles.transpose()) * lit::<T>(0.5)));
        let mut psc = Matrix4x2::zeros();
        psc.fixed_view_mut::<2, 2>(0, 0).copy_from(&(-self.pcc));
        filter.set(SwingState::new(a[0], a[1], T::zero(), T::zero()), p);
        self.psc = psc;
        Ok(())
    }

    /// Predicts `filter` by `dt` with `input` and carries the cross-covariance with its
    /// transition; the offset's covariance grows by `q_c dt`.
    ///
    /// # Errors
    /// Those of [`SwingFilter::predict`]. Nothing changes on error.
    pub fn predict(
        &mut self,
        filter: &mut SwingFilter<T>,
        dt: T,
        input: &SwingInput<T>,
    ) -> Result<(), EstimationError> {
        let mut f = *filter;
        let phi = f.predict_transition(dt, input)?;
        let psc = phi * self.psc;
        let pcc = self.pcc + Matrix2::identity() * (self.settings.drift * dt);
        if !(psc.iter().chain(pcc.iter()).all(|v| v.is_finite())) {
            return Err(EstimationError::Diverged {
                quantity: "prediction",
            });
        }
        *filter = f;
        self.psc = psc;
        self.pcc = pcc;
        Ok(())
    }

    /// Fuses the fix's angles `z = [θ, ψ] + c` (covariance `r`) at the filter's time.
    ///
    /// # Errors
    /// As [`SwingFilter::update`]. Nothing changes on error.
    pub fn update_fix(
        &mut self,
        filter: &mut SwingFilter<T>,
        z: &Vector2<T>,
        r: &Matrix2<T>,
    ) -> Result<Innovation<T>, EstimationError> {
        self.update(filter, z, r, T::zero(), true)
    }

    /// Fuses an inertial measurement of the angles (the rope-angle sensor) taken `tau` ≥ 0
    /// seconds before the filter's time (`H = [I −τI 0]`).
    ///
    /// # Errors
    /// As [`SwingFilter::update_delayed`]. Nothing changes on error.
    pub fn update_inertial(
        &mut self,
        filter: &mut SwingFilter<T>,
        z: &Vector2<T>,
        r: &Matrix2<T>,
        tau: T,
    ) -> Result<Innovation<T>, EstimationError> {
        self.update(filter, z, r, tau, false)
    }

    /// The normalised estimation error squared of the augmented state against a known truth
    /// (χ² with 6 degrees of freedom for a consistent filter); `None` if the joint covariance
    /// is not positive definite.
    ///
    /// # Example
    /// ```
    /// # use ttas::estimation::*; use ttas::swing::SwingState;
    /// let f = SwingFilter::new(SwingState::zeros(), nalgebra::Matrix4::identity(), 0.0_f64).unwrap();
    /// let c = AngleOffset::new(BiasSettings::new(0.5, 0.0).unwrap());
    /// let e = c.nees(&f, &SwingState::zeros(), &nalgebra::Vector2::new(1.0, 0.0));
    /// assert!((e.unwrap() - 4.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn nees(
        &self,
        filter: &SwingFilter<T>,
        swing: &SwingState<T>,
        offset: &Vector2<T>,
    ) -> Option<T> {
        let p = self.joint(filter);
        let (xs, c) = (filter.state(), self.c);
        let e = SMatrix::<T, 6, 1>::from_fn(|i, _| {
            if i < 4 {
                swing[i] - xs[i]
            } else {
                offset[i - 4] - c[i - 4]
            }
        });
        let ch = p.cholesky()?;
        Some(e.dot(&ch.solve(&e)))
    }

    /// The joint covariance `[[P_ss, P_sc], [P_scᵀ, P_cc]]`.
    fn joint(&self, filter: &SwingFilter<T>) -> SMatrix<T, 6, 6> {
        let mut p = SMatrix::<T, 6, 6>::zeros();
        p.fixed_view_mut::<4, 4>(0, 0)
            .copy_from(&filter.covariance());
        p.fixed_view_mut::<4, 2>(0, 4).copy_from(&self.psc);
        p.fixed_view_mut::<2, 4>(4, 0)
            .copy_from(&self.psc.transpose());
        p.fixed_view_mut::<2, 2>(4, 4).copy_from(&self.pcc);
        p
    }

    fn update(
        &mut self,
        filter: &mut SwingFilter<T>,
        z: &Vector2<T>,
        r: &Matrix2<T>,
        tau: T,
        offset_enters: bool,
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
        let hs = Matrix2x4::new(o, l, -tau, l, l, o, l, -tau);
        let hc = if offset_enters {
            Matrix2::identity()
        } else {
            Matrix2::zeros()
        };
        let mut h = SMatrix::<T, 2, 6>::zeros();
        h.fixed_view_mut::<2, 4>(0, 0).copy_from(&hs);
        h.fixed_view_mut::<2, 2>(0, 4).copy_from(&hc);
        let xs = filter.state();
        let x = SMatrix::<T, 6, 1>::from_fn(|i, _| if i < 4 { xs[i] } else { self.c[i - 4] });
        let p = self.joint(filter);
        let residual = z - h * x;
        let ph = p * h.transpose();
        let s = h * ph + r;
        let s = (s + s.transpose()) * lit::<T>(0.5);
        let s_inv = s
            .cholesky()
            .ok_or(EstimationError::Diverged {
                quantity: "innovation covariance",
            })?
            .inverse();
        let k = ph * s_inv;
        let x = x + k * residual;
        let ikh = SMatrix::<T, 6, 6>::identity() - k * h;
        let p = ikh * p * ikh.transpose() + k * r * k.transpose();
        let p = (p + p.transpose()) * lit::<T>(0.5);
        let nis = residual.dot(&(s_inv * residual));
        if !(x.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite()) && nis.is_finite())
        {
            return Err(EstimationError::Diverged { quantity: "update" });
        }
        let pss: Matrix4<T> = p.fixed_view::<4, 4>(0, 0).into_owned();
        filter.set(SwingState::new(x[0], x[1], x[2], x[3]), pss);
        self.c = Vector2::new(x[4], x[5]);
        self.psc = p.fixed_view::<4, 2>(0, 4).into_owned();
        self.pcc = p.fixed_view::<2, 2>(4, 4).into_owned();
        Ok(Innovation {
            residual,
            covariance: s,
            nis,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::NoiseSource;
    use nalgebra::Vector3;

    const DT: f64 = 0.01;

    /// A synthetic run of `steps` fix periods: the truth a pendulum of the filter's own
    /// equations (l = 1.2 m) driven by a known swaying specific force plus white accelerations
    /// of density `q_true`; the fix reads `θ + c + N(0, σ_fix²)` every 10 ms, the rope-angle
    /// sensor (if `sigma_ra`) `θ + N(0, σ_ra²)` every 20 ms. Returns the filter, the offset
    /// states and the final true state.
    struct Run {
        filter: SwingFilter<f64>,
        offset: AngleOffset<f64>,
        truth: SwingState<f64>,
    }

    fn input(t: f64) -> SwingInput<f64> {
        let a = Vector3::new(0.3 * (1.3 * t).sin(), 0.2 * (0.9 * t).cos(), 0.0);
        SwingInput::new(a * 25.0, 25.0, 9.8, Vector3::zeros(), [1.2, 0.0, 0.0])
    }

    #[allow(clippy::too_many_arguments)]
    fn simulate(
        seed: u64,
        c_true: Vector2<f64>,
        q_true: f64,
        q_filter: f64,
        sigma_fix: f64,
        sigma_ra: Option<f64>,
        steps: usize,
        mut each: impl FnMut(usize, &Run),
    ) -> Run {
        let mut noise = NoiseSource::new(seed);
        let mut truth_model = SwingFilter::new(SwingState::zeros(), Matrix4::zeros(), 0.0).unwrap();
        truth_model
            .reset(SwingState::new(0.02, -0.01, 0.0, 0.0), Matrix4::zeros())
            .unwrap();
        let p0 = Matrix4::from_diagonal(&nalgebra::Vector4::new(4e-4, 4e-4, 4e-2, 4e-2));
        let mut run = Run {
            filter: SwingFilter::new(SwingState::zeros(), p0, q_filter).unwrap(),
            offset: AngleOffset::new(BiasSettings::typical()),
            truth: truth_model.state(),
        };
        let r_fix = Matrix2::identity() * (sigma_fix * sigma_fix);
        let fix = |x: &SwingState<f64>, n: &mut NoiseSource| {
            Vector2::new(x[0], x[1]) + c_true + Vector2::new(n.normal(), n.normal()) * sigma_fix
        };
        let z = fix(&run.truth, &mut noise);
        run.offset.start(&mut run.filter, &z, &r_fix).unwrap();
        for k in 1..=steps {
            let t0 = (k - 1) as f64 * DT;
            let u = input(t0);
            truth_model.predict(DT, &u).unwrap();
            let mut x = truth_model.state();
            for i in 0..2 {
                let (n1, n2) = (noise.normal(), noise.normal());
                x[i + 2] += (q_true * DT).sqrt() * n1;
                x[i] += (q_true * DT * DT * DT).sqrt() * (0.5 * n1 + n2 / 12f64.sqrt());
            }
            truth_model.reset(x, Matrix4::zeros()).unwrap();
            run.truth = x;
            run.offset.predict(&mut run.filter, DT, &u).unwrap();
            let z = fix(&x, &mut noise);
            run.offset.update_fix(&mut run.filter, &z, &r_fix).unwrap();
            if let Some(s) = sigma_ra
                && k % 2 == 0
            {
                let z = Vector2::new(x[0], x[1]) + Vector2::new(noise.normal(), noise.normal()) * s;
                let r = Matrix2::identity() * (s * s);
                run.offset
                    .update_inertial(&mut run.filter, &z, &r, 0.0)
                    .unwrap();
            }
            each(k, &run);
        }
        run
    }

    const DEG: f64 = core::f64::consts::PI / 180.0;

    /// With the rope-angle sensor (0.1°, 50 Hz) beside a fix of 0.02° offset by
    /// (0.5°, −0.3°), the offset is known to 0.01° (1σ, the filter's own) within 10 s and the
    /// error is inside 4σ; the swing estimate is then the inertial angle, not the fix's.
    /// Expected: 500 sensor samples of 0.1° give σ ≈ 0.1°/√500 = 0.0045° alone.
    #[test]
    fn offset_converges_with_the_rope_angle_sensor() {
        let c = Vector2::new(0.5 * DEG, -0.3 * DEG);
        let run = simulate(
            1,
            c,
            1e-5,
            1e-5,
            0.02 * DEG,
            Some(0.1 * DEG),
            1000,
            |_, _| {},
        );
        let (e, p) = (run.offset.offset() - c, run.offset.covariance());
        for i in 0..2 {
            let s = p[(i, i)].sqrt();
            assert!(s < 0.01 * DEG, "σ_c[{i}] = {}°", s / DEG);
            assert!(
                e[i].abs() < 4.0 * s,
                "error {}° vs σ {}°",
                e[i] / DEG,
                s / DEG
            );
        }
        let x = run.filter.state();
        assert!((x[0] - run.truth[0]).abs() < 0.02 * DEG);
        assert!((x[1] - run.truth[1]).abs() < 0.02 * DEG);
    }

    /// Without the rope-angle sensor the pendulum's dynamics alone reveal the offset: the fix
    /// keeps showing the rope leaning against the specific force. Process noise 1e-5
    /// rad²/s³ (the study's): known to 0.01° (1σ) within 10 s, the error inside 4σ.
    #[test]
    fn offset_converges_from_the_dynamics_alone() {
        let c = Vector2::new(0.5 * DEG, -0.3 * DEG);
        let run = simulate(2, c, 1e-5, 1e-5, 0.02 * DEG, None, 1000, |_, _| {});
        let (e, p) = (run.offset.offset() - c, run.offset.covariance());
        for i in 0..2 {
            let s = p[(i, i)].sqrt();
            assert!(s < 0.01 * DEG, "σ_c[{i}] = {}°", s / DEG);
            assert!(
                e[i].abs() < 4.0 * s,
                "error {}° vs σ {}°",
                e[i] / DEG,
                s / DEG
            );
        }
    }

    /// Where nothing tells the offset from the swing (a fix-only filter whose process noise,
    /// 10 rad²/s³, lets unmodelled accelerations explain any lean), the offset is held at its
    /// prior: over 30 s its estimate stays under 0.1 σ₀ = 0.1° although the true offset is
    /// 0.5°, and its standard deviation keeps at least 90 % of σ₀.
    #[test]
    fn unobservable_offset_is_held_at_its_prior() {
        let c = Vector2::new(0.5 * DEG, -0.5 * DEG);
        let s0 = BiasSettings::<f64>::typical().prior_sigma();
        let mut worst: f64 = 0.0;
        let run = simulate(3, c, 1e-5, 10.0, 0.02 * DEG, None, 3000, |_, r| {
            worst = worst.max(r.offset.offset().amax());
        });
        assert!(worst < 0.1 * s0, "offset reached {}°", worst / DEG);
        let p = run.offset.covariance();
        assert!(p[(0, 0)].sqrt() > 0.9 * s0 && p[(1, 1)].sqrt() > 0.9 * s0);
    }

    /// Consistency: over 20 seeded runs of 10 s (rope-angle sensor on, truth and filter with
    /// the same process noise 1e-4 rad²/s³) the augmented state's NEES at the end sums to a
    /// χ² with 120 degrees of freedom: its 99 % interval [83.85, 163.65].
    #[test]
    fn nees_within_chi2_bounds() {
        let c = Vector2::new(0.4 * DEG, 0.2 * DEG);
        let mut sum = 0.0;
        for seed in 0..20 {
            let run = simulate(
                100 + seed,
                c,
                1e-4,
                1e-4,
                0.05 * DEG,
                Some(0.1 * DEG),
                1000,
                |_, _| {},
            );
            sum += run.offset.nees(&run.filter, &run.truth, &c).unwrap();
        }
        assert!((83.85..=163.65).contains(&sum), "Σ NEES = {sum}");
    }

    /// Invalid input: an error, and nothing changes.
    #[test]
    fn non_finite_input_changes_nothing() {
        let mut f =
            SwingFilter::new(SwingState::zeros(), Matrix4::identity() * 1e-4, 1e-5).unwrap();
        let mut c = AngleOffset::new(BiasSettings::<f64>::typical());
        let r = Matrix2::identity() * 1e-8;
        c.start(&mut f, &Vector2::new(0.01, 0.0), &r).unwrap();
        let (f0, c0) = (f, c);
        assert!(c.start(&mut f, &Vector2::new(f64::NAN, 0.0), &r).is_err());
        assert!(c
            .update_fix(&mut f, &Vector2::new(f64::NAN, 0.0), &r)
            .is_err());
        assert!(c
            .update_fix(&mut f, &Vector2::zeros(), &(r * f64::INFINITY))
            .is_err());
        assert!(c
            .update_inertial(&mut f, &Vector2::zeros(), &r, -1.0)
            .is_err());
        assert!(c.predict(&mut f, f64::NAN, &input(0.0)).is_err());
        let mut bad = input(0.0);
        bad.hoist[0] = 0.0;
        assert!(c.predict(&mut f, 0.01, &bad).is_err());
        // A singular innovation covariance (zero R, zero covariance).
        let mut z0 = SwingFilter::new(SwingState::zeros(), Matrix4::zeros(), 0.0).unwrap();
        let mut c1 = AngleOffset::new(BiasSettings::new(1e-300, 0.0).unwrap());
        let before = (z0, c1);
        assert!(c1
            .update_inertial(&mut z0, &Vector2::zeros(), &Matrix2::zeros(), 0.0)
            .is_err());
        assert_eq!((z0, c1), before);
        assert_eq!((f, c), (f0, c0));
    }

    /// The whole estimator on the typical suite with an MRU attitude bias of 0.5° on both
    /// axes, the payload hanging still (no tagline tension, the true state zero): without bias
    /// estimation the swing estimate leans by about the bias; with it the lean is under 0.05°
    /// (a tenth of the bias) after 20 s, and the estimated offset is within 0.05° of the fix's
    /// lean (the angles of its `P − D`).
    #[test]
    fn estimator_removes_the_mru_bias_lean() {
        use crate::crane::{Crane, MountedCrane};
        use crate::estimation::{Estimator, EstimatorSettings};
        use crate::payload::Payload;
        use crate::sensors::{MruChannel, SensorSuite, Truth};
        use crate::ship::ShipMotion;
        use crate::swing::{HoistProfile, SwingModel};
        let crane = MountedCrane::new(Crane::<f64>::paper()).unwrap();
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            ShipMotion::at_rest(),
        );
        let typical = SensorSuite::typical(7)
            .with_mru_point(Estimator::jib_head_in_ship(&crane))
            .unwrap();
        let mut mru = *typical.mru();
        for a in [MruChannel::AngleX, MruChannel::AngleY] {
            mru = mru.with_channel(
                a,
                mru.channel_specs()[a as usize]
                    .with_bias(0.5 * DEG)
                    .unwrap(),
            );
        }
        let suite = typical.with_mru(mru);
        let plain = EstimatorSettings::paper().with_process_noise(1e-5).unwrap();
        let on = plain.with_bias_estimation(Some(BiasSettings::typical()));
        let mut lean = [[0.0; 2]; 2];
        let mut fix = [0.0; 2];
        let mut offset = Vector2::zeros();
        for (k, settings) in [plain, on].into_iter().enumerate() {
            let mut s = suite;
            let mut est = Estimator::new(crane, &s, settings).unwrap();
            for i in 0..2000 {
                let t = i as f64 * 0.01;
                let truth = Truth::from_model(&model, t, &SwingState::zeros(), &[0.0; 3]).unwrap();
                if let Ok(e) = est.update(&s.sample(t, &truth).unwrap()) {
                    lean[k] = [e.swing[0], e.swing[1]];
                    let r = e.payload - e.jib_head;
                    fix = [r.x.atan2(-r.z), (-r.y / r.norm()).asin()];
                }
            }
            if let Some(o) = est.angle_offset() {
                offset = o.offset();
            }
        }
        let plain_lean = lean[0][0].abs().max(lean[0][1].abs());
        assert!(plain_lean > 0.3 * DEG, "plain lean {}°", plain_lean / DEG);
        for i in 0..2 {
            assert!(lean[1][i].abs() < 0.05 * DEG, "lean {}°", lean[1][i] / DEG);
            assert!(
                (offset[i] - fix[i]).abs() < 0.05 * DEG,
                "{} vs {}",
                offset[i],
                fix[i]
            );
        }
    }

    /// With bias estimation off the settings serialise as before (no `bias` key); on, they
    /// round-trip; an invalid prior is refused by the deserializer, naming the field.
    #[cfg(feature = "serde")]
    #[test]
    fn serde_off_is_unchanged_and_on_round_trips() {
        use crate::estimation::EstimatorSettings;
        let off = EstimatorSettings::<f64>::paper();
        let text = serde_json::to_string(&off).unwrap();
        assert!(!text.contains("bias"), "{text}");
        let on = off.with_bias_estimation(Some(BiasSettings::typical()));
        let back: EstimatorSettings<f64> =
            serde_json::from_str(&serde_json::to_string(&on).unwrap()).unwrap();
        assert_eq!(back, on);
        let bad = r#"{"prior_sigma": -1.0, "drift": 0.0}"#;
        let e = serde_json::from_str::<BiasSettings<f64>>(bad).unwrap_err();
        assert!(e.to_string().contains("prior_sigma"), "{e}");
    }
}
