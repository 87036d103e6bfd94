//! Payload position from the four line lengths.
//!
//! The hoist rope from the jib head `D` and the three taglines from the exits `F, N, S` all end
//! at the payload `P`: four ranges `L_i = |P − Q_i|`, `Q = (D, F, N, S)`, for three unknowns.
//! The weighted least-squares fix minimises `Σ (|P − Q_i| − L_i)² / σ_i²` by Gauss–Newton:
//!
//! ```text
//! r_i = |P − Q_i| − L_i,   J_i = (P − Q_i)ᵀ / |P − Q_i|,   W = diag(1/σ_i²)
//! (Jᵀ W J) δ = −Jᵀ W r,    P ← P + δ          (fixed number of iterations)
//! P₀ = D − l z0                                (the hoist rope hanging vertical)
//! Cov(P) ≈ (Jᵀ W J)⁻¹  at the solution       (linearised; crane points taken as exact)
//! ```
//!
//! The rope angles follow from `r = P − D = l u`, `u = [sinθ cosψ, −sinψ, −cosθ cosψ]`:
//! `θ = atan2(r_x, −r_z)`, `ψ = asin(−r_y/|r|)`, with covariance `G Cov(P) Gᵀ`,
//!
//! ```text
//! ∂θ/∂r = [−r_z, 0, r_x] / (r_x² + r_z²)
//! ∂ψ/∂r = −(e_y − (r_y/|r|²) r) / (|r| cos ψ)        (e_y = [0, 1, 0])
//! ```
//!
//! **Rates.** The line speeds give the payload's velocity relative to the jib head,
//! `v = Ṗ − Ḋ`, by weighted least squares at the fix (`L̇_i = J_i (Ṗ − Q̇_i)`, `Q̇_i − Ḋ` the
//! crane points' velocities relative to D, from the MRU's rates; the ship's translation
//! velocity drops out), and from it the swing rates
//! (`v = l (e_θ θ̇ + e_ψ ψ̇) + l̇ u`, `e_θ·e_θ = cos²ψ`, `e_ψ·e_ψ = 1`, `u ⊥ e_θ, e_ψ`):
//!
//! ```text
//! (Jᵀ W_v J) v = Jᵀ W_v (L̇ + J (Q̇ − Ḋ)),   W_v = diag(1/σ_v,i²),   Cov(v) = (Jᵀ W_v J)⁻¹
//! θ̇ = e_θ·v / (l cos²ψ),   ψ̇ = e_ψ·v / l
//! ```
//!
//! Three ranges alone leave a mirror ambiguity; the fourth removes it unless the four points
//! are coplanar with `P` (the Table 1 crane's D, F, N, S are not coplanar). Positions are in
//! inertial axes with the origin anywhere the crane points are given in (the [`crate::estimation::Estimator`]
//! uses the ship origin, the translation being unmeasured: `P − D` is what matters).

use nalgebra::{Matrix2, Matrix2x3, Matrix3, Matrix4x3, Vector3};

use crate::estimation::EstimationError;
use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::{check, ParamError};

/// A position fix and its linearised uncertainty.
///
/// # Example
/// See [`PositionFixer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionFix<T: Scalar> {
    /// Payload position \[m\].
    pub position: Vector3<T>,
    /// Its covariance `(JᵀWJ)⁻¹` \[m²\].
    pub covariance: Matrix3<T>,
    /// Rope angles `[θ, ψ]` from `P − D` \[rad\].
    pub angles: [T; 2],
    /// Their covariance \[rad²\].
    pub angle_covariance: Matrix2<T>,
    /// `|P − D|` \[m\] (the fitted hoist length).
    pub rope_length: T,
    /// Weighted residual sum of squares `Σ r_i²/σ_i²` (χ² with one degree of freedom for a
    /// consistent fix: a fault detector).
    pub chi2: T,
}

/// The swing rates from the four line speeds at a fix (module docs, "Rates").
///
/// # Example
/// See [`PositionFix::rates`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateFix<T: Scalar> {
    /// The payload's velocity relative to the jib head, `Ṗ − Ḋ` \[m/s\].
    pub velocity: Vector3<T>,
    /// Its covariance `(JᵀWJ)⁻¹` \[m²/s²\].
    pub covariance: Matrix3<T>,
    /// `[θ̇, ψ̇]` \[rad/s\].
    pub rates: [T; 2],
    /// Their covariance \[rad²/s²\].
    pub rate_covariance: Matrix2<T>,
}

impl<T: Scalar> PositionFix<T> {
    /// The swing rates from the measured line speeds `speeds` `[l̇, L̇1, L̇2, L̇3]` (standard
    /// deviations `sigma` > 0) at this fix, with the crane points' positions `points` and
    /// velocities `velocities` (rows D, F, N, S, inertial; only their differences matter, so
    /// an unknown translation velocity of the ship drops out). Weighted least squares on
    /// `L̇_i = J_i (Ṗ − Q̇_i)` (module docs, "Rates").
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite input or a `sigma` not > 0;
    /// [`EstimationError::Degenerate`] for a line of zero length or a near-singular normal
    /// matrix.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix4x3, Vector3};
    /// use ttas::estimation::PositionFixer;
    /// let points = Matrix4x3::new(0.0, 0.0, 1.0,  1.0, 0.0, 0.0,  0.0, 1.0, 0.0,  -1.0, -1.0, 0.0);
    /// let p = Vector3::new(0.05, 0.0, -0.2);
    /// let lengths = [0, 1, 2, 3].map(|i| (p - points.row(i).transpose()).norm());
    /// let fix = PositionFixer::new([1e-3; 4], 10).unwrap().fix(&points, &lengths)?;
    /// // The payload moving along +x at 0.1 m/s, the crane still.
    /// let v = Vector3::new(0.1, 0.0, 0.0);
    /// let speeds = [0, 1, 2, 3].map(|i| {
    ///     let d = p - points.row(i).transpose();
    ///     d.dot(&v) / d.norm()
    /// });
    /// let rates = fix.rates(&points, &Matrix4x3::zeros(), &speeds, &[1e-3; 4])?;
    /// assert!((rates.velocity - v).norm() < 1e-9);
    /// # Ok::<(), ttas::estimation::EstimationError>(())
    /// ```
    pub fn rates(
        &self,
        points: &Matrix4x3<T>,
        velocities: &Matrix4x3<T>,
        speeds: &[T; 4],
        sigma: &[T; 4],
    ) -> Result<RateFix<T>, EstimationError> {
        let finite = points
            .iter()
            .chain(velocities.iter())
            .all(|x| x.is_finite())
            && speeds.iter().all(|x| x.is_finite());
        if !finite || !sigma.iter().all(|s| *s > T::zero() && s.is_finite()) {
            return Err(EstimationError::NonFinite { field: "speeds" });
        }
        let p = self.position;
        let vd: Vector3<T> = velocities.row(0).transpose();
        let mut h = Matrix3::zeros();
        let mut g = Vector3::zeros();
        for i in 0..4 {
            let dv = p - points.row(i).transpose();
            let r = dv.norm();
            if !(r > lit(1e-9)) {
                return Err(EstimationError::Degenerate { rcond: 0.0 });
            }
            let j = dv / r;
            let w = T::one() / (sigma[i] * sigma[i]);
            // Unknown: the velocity relative to D, u = Ṗ − Ḋ; L̇_i = j·(u + Ḋ − Q̇_i).
            let qv: Vector3<T> = velocities.row(i).transpose() - vd;
            h += j * j.transpose() * w;
            g += j * ((speeds[i] + j.dot(&qv)) * w);
        }
        let ev = h.symmetric_eigenvalues();
        let (lo, hi) = (ev.min(), ev.max());
        if !(hi > T::zero()) || !lo.is_finite() || lo < hi * lit(1e-12) {
            return Err(EstimationError::Degenerate {
                rcond: if hi > T::zero() { to_f64(lo / hi) } else { 0.0 },
            });
        }
        let c = h.cholesky().ok_or(EstimationError::Degenerate {
            rcond: to_f64(lo / hi),
        })?;
        let velocity = c.solve(&g);
        let covariance = c.inverse();
        let (st, ct) = self.angles[0].sin_cos();
        let (sp, cp) = self.angles[1].sin_cos();
        let l = self.rope_length;
        let e_t = Vector3::new(ct * cp, T::zero(), st * cp) / (l * cp * cp);
        let e_p = Vector3::new(-st * sp, -cp, ct * sp) / l;
        let gm = Matrix2x3::new(e_t.x, e_t.y, e_t.z, e_p.x, e_p.y, e_p.z);
        let rc = gm * covariance * gm.transpose();
        let out = RateFix {
            velocity,
            covariance,
            rates: [e_t.dot(&velocity), e_p.dot(&velocity)],
            rate_covariance: (rc + rc.transpose()) * lit::<T>(0.5),
        };
        let ok = out.velocity.iter().all(|x| x.is_finite())
            && out.rate_covariance.iter().all(|x| x.is_finite());
        if ok {
            Ok(out)
        } else {
            Err(EstimationError::Diverged { quantity: "rates" })
        }
    }
}

/// The Gauss–Newton fixer: range standard deviations and iteration count.
///
/// # Example
/// ```
/// use nalgebra::{Matrix4x3, Vector3};
/// use ttas::estimation::PositionFixer;
/// use ttas::crane::Crane;
/// use ttas::ship::ShipMotion;
/// let k = Crane::<f64>::paper().kinematics(&ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.4));
/// let rows = [k.jib_head, k.exits[0], k.exits[1], k.exits[2]].map(|q| q.position.transpose());
/// let points = Matrix4x3::from_rows(&rows);
/// let d: Vector3<f64> = points.row(0).transpose();
/// let p = d + Vector3::new(0.1, -0.05, -1.19);
/// let lengths = [0, 1, 2, 3].map(|i| (p - points.row(i).transpose()).norm());
/// let fixer = PositionFixer::new([1e-3; 4], 10).unwrap();
/// let fix = fixer.fix(&points, &lengths)?;
/// assert!((fix.position - p).norm() < 1e-9);
/// assert!(fix.covariance[(0, 0)] > 0.0);
/// # Ok::<(), ttas::estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PositionFixer<T: Scalar> {
    weight: [T; 4],
    iterations: usize,
    min_rcond: T,
}

impl<T: Scalar> PositionFixer<T> {
    /// Standard deviations `sigma` > 0 of the four lengths `[l, L1, L2, L3]` \[m\] and the
    /// number of Gauss–Newton iterations (1 to 50; 8 reach machine precision from the vertical
    /// start for swing angles up to about 60°). Degenerate below a reciprocal condition 1e-12.
    ///
    /// # Errors
    /// [`ParamError`] naming `sigma` or `iterations`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::estimation::PositionFixer::new([1e-3_f64, 0.0, 1e-3, 1e-3], 8).is_err());
    /// ```
    pub fn new(sigma: [T; 4], iterations: usize) -> Result<Self, ParamError> {
        let mut weight = [T::one(); 4];
        for (w, s) in weight.iter_mut().zip(sigma) {
            let s = check::positive("sigma", s)?;
            *w = T::one() / (s * s);
            check::positive("sigma", *w)?;
        }
        if !(1..=50).contains(&iterations) {
            return Err(ParamError::OutOfRange {
                field: "iterations",
                value: iterations as f64,
                min: 1.0,
                max: 50.0,
            });
        }
        Ok(Self {
            weight,
            iterations,
            min_rcond: lit(1e-12),
        })
    }

    /// A fixer for encoders of error model `spec` (σ from [`crate::sensors::ChannelSpec::variance`],
    /// floored at 1 µm so a perfect encoder still gives finite weights), 10 iterations.
    ///
    /// # Example
    /// ```
    /// use ttas::{estimation::PositionFixer, sensors::ChannelSpec};
    /// let f = PositionFixer::for_encoder(&ChannelSpec::<f64>::perfect());
    /// assert_eq!(f.sigma(), [1e-6; 4]);
    /// ```
    #[must_use]
    pub fn for_encoder(spec: &crate::sensors::ChannelSpec<T>) -> Self {
        let s = spec.variance().sqrt().max(lit(1e-6));
        let w = T::one() / (s * s);
        Self {
            weight: [w; 4],
            iterations: 10,
            min_rcond: lit(1e-12),
        }
    }

    /// A fixer for encoders of per-line error models `specs` `[l, L1, L2, L3]` (each as
    /// [`PositionFixer::for_encoder`]), 10 iterations.
    ///
    /// # Example
    /// ```
    /// use ttas::{estimation::PositionFixer, sensors::ChannelSpec};
    /// let p = ChannelSpec::<f64>::perfect();
    /// let f = PositionFixer::for_encoders(&[ChannelSpec::new(1e-3, 0.0, 0.0).unwrap(), p, p, p]);
    /// assert_eq!(f.sigma(), [1e-3, 1e-6, 1e-6, 1e-6]);
    /// ```
    #[must_use]
    pub fn for_encoders(specs: &[crate::sensors::ChannelSpec<T>; 4]) -> Self {
        let weight = specs.map(|spec| {
            let s = spec.variance().sqrt().max(lit(1e-6));
            T::one() / (s * s)
        });
        Self {
            weight,
            iterations: 10,
            min_rcond: lit(1e-12),
        }
    }

    /// The length standard deviations (example: [`PositionFixer::for_encoder`]).
    #[must_use]
    pub fn sigma(&self) -> [T; 4] {
        self.weight.map(|w| T::one() / w.sqrt())
    }

    /// The fix from the crane points `points` (rows D, F, N, S: their inertial positions) and
    /// the measured lengths `[l, L1, L2, L3]`.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite input or a non-positive hoist length;
    /// [`EstimationError::Degenerate`] when an iterate reaches a line's end point or the
    /// normal matrix is near singular; [`EstimationError::Diverged`] if the result is not
    /// finite; [`EstimationError::Singular`] when `|cos ψ|` of the result is below 1e-6.
    ///
    /// # Example
    /// See [`PositionFixer`].
    pub fn fix(
        &self,
        points: &Matrix4x3<T>,
        lengths: &[T; 4],
    ) -> Result<PositionFix<T>, EstimationError> {
        if !points.iter().all(|x| x.is_finite()) {
            return Err(EstimationError::NonFinite { field: "points" });
        }
        if !lengths.iter().all(|x| x.is_finite()) || lengths[0] <= T::zero() {
            return Err(EstimationError::NonFinite { field: "lengths" });
        }
        let q = |i: usize| -> Vector3<T> { points.row(i).transpose() };
        let d = q(0);
        let mut p = d - Vector3::z() * lengths[0];
        let mut normal = Matrix3::zeros();
        let mut chi2 = T::zero();
        // `iterations` steps, then one more evaluation at the solution for the covariance.
        for it in 0..=self.iterations {
            let mut h = Matrix3::zeros();
            let mut g = Vector3::zeros();
            chi2 = T::zero();
            for (i, (&len, &w)) in lengths.iter().zip(&self.weight).enumerate() {
                let dv = p - q(i);
                let r = dv.norm();
                if !(r > lit(1e-9)) {
                    return Err(EstimationError::Degenerate { rcond: 0.0 });
                }
                let j = dv / r;
                let res = r - len;
                h += j * j.transpose() * w;
                g += j * (res * w);
                chi2 += res * res * w;
            }
            let ev = h.symmetric_eigenvalues();
            let (lo, hi) = (ev.min(), ev.max());
            if !(hi > T::zero()) || !lo.is_finite() || lo < hi * self.min_rcond {
                return Err(EstimationError::Degenerate {
                    rcond: if hi > T::zero() { to_f64(lo / hi) } else { 0.0 },
                });
            }
            normal = h;
            if it == self.iterations {
                break;
            }
            let step = h
                .cholesky()
                .ok_or(EstimationError::Degenerate {
                    rcond: to_f64(lo / hi),
                })?
                .solve(&(-g));
            p += step;
            if !p.iter().all(|x| x.is_finite()) {
                return Err(EstimationError::Diverged {
                    quantity: "position",
                });
            }
        }
        let covariance =
            normal
                .cholesky()
                .map(|c| c.inverse())
                .ok_or(EstimationError::Diverged {
                    quantity: "covariance",
                })?;
        let r = p - d;
        let rope_length = r.norm();
        let rxz2 = r.x * r.x + r.z * r.z;
        let cos_psi = rxz2.sqrt() / rope_length;
        if !(cos_psi > lit(1e-6)) {
            return Err(EstimationError::Singular {
                cos_psi: to_f64(cos_psi),
            });
        }
        let theta = r.x.atan2(-r.z);
        let psi = (-r.y / rope_length).asin();
        let l2 = rope_length * rope_length;
        let dpsi = -(Vector3::y() - r * (r.y / l2)) / (rope_length * cos_psi);
        let g = Matrix2x3::new(-r.z / rxz2, T::zero(), r.x / rxz2, dpsi.x, dpsi.y, dpsi.z);
        let angle_covariance = g * covariance * g.transpose();
        let angle_covariance = (angle_covariance + angle_covariance.transpose()) * lit::<T>(0.5);
        let fix = PositionFix {
            position: p,
            covariance,
            angles: [theta, psi],
            angle_covariance,
            rope_length,
            chi2,
        };
        let finite = fix.covariance.iter().all(|x| x.is_finite())
            && fix.angle_covariance.iter().all(|x| x.is_finite())
            && theta.is_finite()
            && psi.is_finite()
            && chi2.is_finite();
        if finite {
            Ok(fix)
        } else {
            Err(EstimationError::Diverged { quantity: "fix" })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::Crane;
    use crate::ship::ShipMotion;

    /// The rates from exact line speeds are the swing rates that made them, on the Table 1
    /// crane with the ship rolling and pitching (the crane points moving) and a common
    /// translation velocity added to every point and the payload (which must drop out):
    /// the payload at `D + l u(θ, ψ)`, its velocity `Ḋ + l (e_θ θ̇ + e_ψ ψ̇) + l̇ u`. 1e-9 is
    /// the fix's and the solve's rounding.
    #[test]
    fn rates_from_exact_speeds_are_the_swing_rates() {
        let mut ship = ShipMotion::<f64>::sine_xy(0.05, 0.07, 1.0, 0.3);
        ship.angle_rate = Vector3::new(0.04, -0.03, 0.0);
        let k = Crane::<f64>::paper().kinematics(&ship);
        let q = [k.jib_head, k.exits[0], k.exits[1], k.exits[2]];
        let drift = Vector3::new(0.3, -0.2, 0.1);
        let points = Matrix4x3::from_rows(&q.map(|p| p.position.transpose()));
        let velocities = Matrix4x3::from_rows(&q.map(|p| (p.velocity + drift).transpose()));
        let (theta, psi, td, pd, l, ld) = (0.1_f64, -0.05_f64, 0.2, -0.1, 1.2, 0.05);
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let u = Vector3::new(st * cp, -sp, -ct * cp);
        let e_t = Vector3::new(ct * cp, 0.0, st * cp);
        let e_p = Vector3::new(-st * sp, -cp, ct * sp);
        let d = k.jib_head.position;
        let p = d + u * l;
        let v = k.jib_head.velocity + drift + (e_t * td + e_p * pd) * l + u * ld;
        let lengths = [0, 1, 2, 3].map(|i| (p - q[i].position).norm());
        let speeds = [0, 1, 2, 3].map(|i| {
            let dv = p - q[i].position;
            dv.dot(&(v - q[i].velocity - drift)) / dv.norm()
        });
        let fix = PositionFixer::new([1e-3; 4], 10)
            .unwrap()
            .fix(&points, &lengths)
            .unwrap();
        let r = fix
            .rates(&points, &velocities, &speeds, &[2e-3; 4])
            .unwrap();
        assert!(
            (r.rates[0] - td).abs() < 1e-9 && (r.rates[1] - pd).abs() < 1e-9,
            "{r:?}"
        );
        assert!((r.velocity - (v - k.jib_head.velocity - drift)).norm() < 1e-9);
        assert!(r.rate_covariance[(0, 0)] > 0.0 && r.rate_covariance[(1, 1)] > 0.0);
        assert!(fix.rates(&points, &velocities, &speeds, &[0.0; 4]).is_err());
    }
}
