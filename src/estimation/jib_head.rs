//! The jib head's acceleration `D̈` from the MRU's accelerometer: a two-state Kalman filter
//! per inertial axis, so that the swing filter's input, the forecast across the loop latency
//! and the tracking law's feedforward get a smooth `D̈` (and its rate, to carry it forward)
//! instead of each sample's white accelerometer noise.
//!
//! **Model** (per axis, `a` the acceleration and `ȧ` its rate; the ship's motion is smooth at
//! the wave frequencies, its jerk a random walk driven by white noise of density `q`
//! \[m²/s⁵\]), discretised as the discrete white-noise-acceleration model over a step `T`
//! between two readings' stamps:
//!
//! ```text
//! x = [a, ȧ],   x ← F x,   F = [[1, T], [0, 1]],   Q = q [[T³/4, T²/2], [T²/2, T]]
//! z = a + v,    v ~ N(0, r)        r: the MRU acceleration channel's variance (data sheet)
//! ```
//!
//! With a constant `T` the gain converges to the α–β filter of Kalata's tracking index
//! `λ = √(q T³ / r)`: `r_k = (4 + λ − √(8λ + λ²))/4`, `α = 1 − r_k²`,
//! `β = 2(2 − α) − 4√(1 − α)`, `K = [α, β/T]` (Y. Bar-Shalom, X. R. Li, T. Kirubarajan,
//! *Estimation with Applications to Tracking and Navigation*, Wiley 2001, §6.5; the unit test
//! checks the filter against it). The estimate `a + ȧ τ` carries the acceleration `τ` seconds
//! past the newest reading's stamp (the sensor's latency and the loop's).
//!
//! The default `q` ([`DEFAULT_JERK_NOISE`]) is the jerk of the ship motions the crate models
//! (a few degrees of roll and pitch at about 1 rad/s give `|ä|` ≈ 0.1 m/s⁴ at the jib head):
//! with the typical MRU's 0.01 m/s² at 50 Hz it is a filter of bandwidth `(q/(r T))^{1/4}`
//! ≈ 8 rad/s, which follows a 1 rad/s motion to 2 % in amplitude and cuts the noise to a
//! third. A perfect accelerometer (`r = 0`) is passed through (gain 1, rate from the
//! readings' differences).

use nalgebra::{Matrix2, Vector2, Vector3};

use crate::estimation::EstimationError;
use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

/// Default jerk noise density `q` \[m²/s⁵\] of the jib-head acceleration filter (module docs).
pub const DEFAULT_JERK_NOISE: f64 = 0.01;

/// The jib head's acceleration filter (module docs: [`crate::estimation::jib_head`]).
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::estimation::JibHeadFilter;
/// let mut f = JibHeadFilter::new(0.01_f64, [1e-4; 3]).unwrap();
/// assert_eq!(f.acceleration_at(0.0), None);
/// for k in 0..200 {
///     let t = 0.02 * k as f64;
///     f.update(t, &Vector3::new(0.1 * t, 0.0, 0.0))?; // a ramp: ȧ = 0.1 m/s³
/// }
/// let a = f.acceleration_at(3.98 + 0.1).unwrap();
/// assert!((a.x - 0.408).abs() < 1e-6);
/// # Ok::<(), ttas::estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JibHeadFilter<T: Scalar> {
    q: T,
    r: [T; 3],
    /// `[a, ȧ]` per axis.
    x: [Vector2<T>; 3],
    /// Their covariances.
    p: [Matrix2<T>; 3],
    /// The newest reading's stamp (`None` before the first).
    t: Option<T>,
}

impl<T: Scalar> JibHeadFilter<T> {
    /// A filter with jerk noise density `q` ≥ 0 \[m²/s⁵\] and the accelerometer's variance
    /// `r` ≥ 0 per inertial axis \[m²/s⁴\].
    ///
    /// # Errors
    /// [`ParamError`] naming `jerk_noise` or `acceleration_variance`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::estimation::JibHeadFilter::new(-1.0_f64, [1e-4; 3]).is_err());
    /// ```
    pub fn new(q: T, r: [T; 3]) -> Result<Self, ParamError> {
        let q = check::non_negative("jerk_noise", q)?;
        for v in r {
            check::non_negative("acceleration_variance", v)?;
        }
        Ok(Self {
            q,
            r,
            x: [Vector2::zeros(); 3],
            p: [Matrix2::zeros(); 3],
            t: None,
        })
    }

    /// The newest reading's stamp \[s\] (`None` before the first).
    ///
    /// # Example
    /// ```
    /// let f = ttas::estimation::JibHeadFilter::new(0.01_f64, [1e-4; 3]).unwrap();
    /// assert_eq!(f.time(), None);
    /// ```
    #[must_use]
    pub fn time(&self) -> Option<T> {
        self.t
    }

    /// The gain `[α, β/T]` of axis `axis` (0–2) at the last update (example: the unit tests).
    #[must_use]
    pub fn gain(&self, axis: usize, dt: T) -> Option<Vector2<T>> {
        let (f, q) = (transition(dt), noise(self.q, dt));
        let p = f * self.p.get(axis)? * f.transpose() + q;
        let s = p[(0, 0)] + self.r[axis];
        (s > T::zero()).then(|| Vector2::new(p[(0, 0)], p[(1, 0)]) / s)
    }

    /// Fuses the acceleration `z` measured at `t` (a reading at or before the last one's
    /// stamp is ignored: the newest is the one used). The first reading starts the filter at
    /// `a = z`, `ȧ = 0` with the variances `r` and `q`·1 s.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite `z` or `t`; [`EstimationError::Diverged`]
    /// if the result is not finite. The filter is unchanged on error.
    ///
    /// # Example
    /// See [`JibHeadFilter`].
    pub fn update(&mut self, t: T, z: &Vector3<T>) -> Result<(), EstimationError> {
        if !(t.is_finite() && z.iter().all(|v| v.is_finite())) {
            return Err(EstimationError::NonFinite {
                field: "acceleration",
            });
        }
        let Some(t0) = self.t else {
            for i in 0..3 {
                self.x[i] = Vector2::new(z[i], T::zero());
                // The rate's prior: a second's worth of the jerk noise, at least a small
                // floor so that a perfect accelerometer's first differences set it.
                self.p[i] = Matrix2::new(self.r[i], T::zero(), T::zero(), self.q.max(lit(1.0)));
            }
            self.t = Some(t);
            return Ok(());
        };
        let dt = t - t0;
        if !(dt > T::zero()) {
            return Ok(());
        }
        let (f, q) = (transition(dt), noise(self.q, dt));
        let (mut x, mut p) = (self.x, self.p);
        for i in 0..3 {
            let xp = f * self.x[i];
            let pp = f * self.p[i] * f.transpose() + q;
            let s = pp[(0, 0)] + self.r[i];
            if !(s > T::zero()) {
                // Nothing uncertain (q = r = 0): the reading is the acceleration.
                x[i] = Vector2::new(z[i], xp[1]);
                p[i] = pp;
                continue;
            }
            let k = Vector2::new(pp[(0, 0)], pp[(1, 0)]) / s;
            x[i] = xp + k * (z[i] - xp[0]);
            // Joseph form with H = [1 0].
            let ikh = Matrix2::new(T::one() - k[0], T::zero(), -k[1], T::one());
            let pn = ikh * pp * ikh.transpose() + k * k.transpose() * self.r[i];
            p[i] = (pn + pn.transpose()) * lit::<T>(0.5);
        }
        let finite = x.iter().all(|v| v.iter().all(|c| c.is_finite()))
            && p.iter().all(|m| m.iter().all(|c| c.is_finite()));
        if !finite {
            return Err(EstimationError::Diverged {
                quantity: "acceleration filter",
            });
        }
        self.x = x;
        self.p = p;
        self.t = Some(t);
        Ok(())
    }

    /// The acceleration carried to `t` from the newest reading's stamp, `a + ȧ (t − t_a)`
    /// (`None` before the first reading or for a non-finite `t`).
    ///
    /// # Example
    /// See [`JibHeadFilter`].
    #[must_use]
    pub fn acceleration_at(&self, t: T) -> Option<Vector3<T>> {
        let t0 = self.t?;
        let h = t - t0;
        if !h.is_finite() {
            return None;
        }
        Some(Vector3::from_fn(|i, _| self.x[i][0] + self.x[i][1] * h))
    }
}

fn transition<T: Scalar>(dt: T) -> Matrix2<T> {
    Matrix2::new(T::one(), dt, T::zero(), T::one())
}

fn noise<T: Scalar>(q: T, dt: T) -> Matrix2<T> {
    let (d2, d3) = (dt * dt, dt * dt * dt);
    Matrix2::new(d3 / lit(4.0), d2 / lit(2.0), d2 / lit(2.0), dt) * q
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With a constant step the filter's gain converges to the α–β gain of Kalata's tracking
    /// index (the closed-form steady state of the two-state Riccati equation for this model),
    /// for three indices from a sluggish to a nearly pass-through filter. 2000 steps are far
    /// past convergence (the error decays like `(1 − α)^k`); 1e-9 is rounding.
    #[test]
    fn steady_state_gain_is_kalatas_alpha_beta() {
        let dt = 0.02_f64;
        for (q, r) in [(1e-4, 1e-2), (0.01, 1e-4), (10.0, 1e-6)] {
            let mut f = JibHeadFilter::new(q, [r; 3]).unwrap();
            for k in 0..2000 {
                f.update(dt * f64::from(k), &Vector3::zeros()).unwrap();
            }
            let k = f.gain(0, dt).unwrap();
            let lambda = (q * dt.powi(3) / r).sqrt();
            let rk = (4.0 + lambda - (8.0 * lambda + lambda * lambda).sqrt()) / 4.0;
            let alpha = 1.0 - rk * rk;
            let beta = 2.0 * (2.0 - alpha) - 4.0 * (1.0 - alpha).sqrt();
            assert!((k[0] - alpha).abs() < 1e-9, "α {} vs {alpha}", k[0]);
            assert!(
                (k[1] - beta / dt).abs() < 1e-9 / dt,
                "β/T {} vs {}",
                k[1],
                beta / dt
            );
        }
    }

    /// The filter follows a sinusoid of the ship's frequency buried in white noise: the
    /// error of its estimate is well below the noise (the typical MRU's 0.01 m/s² at 50 Hz,
    /// 0.1 m/s² at 1 rad/s; seeded, so the figures are fixed: 0.5 of the noise is a margin
    /// of about 1.6 over the measured ratio).
    #[test]
    fn a_noisy_sinusoid_is_followed_below_the_noise() {
        let mut n = crate::sensors::NoiseSource::new(3);
        let mut f = JibHeadFilter::new(DEFAULT_JERK_NOISE, [1e-4; 3]).unwrap();
        let (mut e2, mut raw2) = (0.0, 0.0);
        for k in 0..3000 {
            let t = 0.02 * f64::from(k);
            let truth = 0.1 * t.sin();
            let v = 0.01 * n.normal();
            f.update(t, &Vector3::new(truth + v, 0.0, 0.0)).unwrap();
            if k > 500 {
                e2 += (f.acceleration_at(t).unwrap().x - truth).powi(2);
                raw2 += v * v;
            }
        }
        let ratio = (e2 / raw2).sqrt();
        assert!(ratio < 0.5, "error / noise = {ratio}");
    }

    /// A perfect accelerometer is passed through, an old reading ignored, a non-finite one
    /// refused with the filter unchanged.
    #[test]
    fn perfect_readings_pass_and_bad_ones_change_nothing() {
        let mut f = JibHeadFilter::new(0.0_f32, [0.0; 3]).unwrap();
        f.update(0.0, &Vector3::new(1.0, 2.0, 3.0)).unwrap();
        f.update(0.02, &Vector3::new(1.5, 2.0, 3.0)).unwrap();
        assert_eq!(f.acceleration_at(0.02), Some(Vector3::new(1.5, 2.0, 3.0)));
        let saved = f;
        f.update(0.01, &Vector3::zeros()).unwrap();
        assert_eq!(f, saved);
        assert!(f.update(0.04, &Vector3::new(f32::NAN, 0.0, 0.0)).is_err());
        assert_eq!(f, saved);
        assert_eq!(f.acceleration_at(f32::INFINITY), None);
    }
}
