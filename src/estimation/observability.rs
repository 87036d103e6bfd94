//! Observability of the sensor biases along a run: which of them the suite's redundancy
//! determines, and how well.
//!
//! **Augmented state** (18): the payload relative to the jib head `r = P − D` and its rate
//! `ṙ`, in the estimator's frame (the ship's attitude as the MRU reads it), and the candidate
//! biases, all constants:
//!
//! ```text
//! x = [ r (3), ṙ (3), β = MRU attitude bias [roll, pitch, yaw] (3),
//!       δ = encoder zero offsets [l, L1, L2, L3] (4), s = load-cell gains [F_R, T1, T2, T3] (4),
//!       μ = mass error (1) ]
//! ```
//!
//! **Model** (what the estimator knows: the crane points `Q'` from the MRU, the measured forces
//! `y_j = (1 + s_j) F_j`, the MRU's `D̈`, gravity; an attitude bias rotates the estimator's
//! frame by `β` against the inertial one, so that in it gravity and `D̈` appear rotated):
//!
//! ```text
//! r̈  = (1/m) Σ_j y_j/(1 + s_j) u_j(r) + R(β)(g − D̈) + w      u_0 = −r/|r|, u_j = (Q'_j − D' − r)/|…|
//! L_0 = |r| + δ_0,  L_j = |Q'_j − D' − r| + δ_j                (the four ranges: no β)
//! [θ, ψ] = angles(R(β)ᵀ r) + v                                  (rope-angle sensor, inertial)
//! ```
//!
//! linearised about the true run (`β, δ, s, μ = 0`):
//! `∂r̈/∂r = (1/m) Σ F_j ∂u_j/∂r`, `∂u/∂r = −(I − u uᵀ)/|…|`, `∂r̈/∂β = −[g − D̈]×`,
//! `∂r̈/∂s_j = −F_j u_j/m`, `∂r̈/∂μ = −Σ F_j u_j/m²`, `∂angles/∂β = G [r]×` (`G` of
//! [`crate::estimation::position_fix`]). Discretised between samples with
//! `Φ = I + AΔ + (AΔ)²/2`; the unmodelled acceleration `w` has density `q_a` \[m²/s³\].
//!
//! **Measures.** (1) The observability Gramian of the deterministic part,
//! `W = Σ_k Φ(k,0)ᵀ Hₖᵀ R⁻¹ Hₖ Φ(k,0)`, scaled by the prior standard deviations
//! `W̃ = S W S`: its eigenvalues (the squared singular values of the scaled, whitened
//! observability matrix) — a direction with eigenvalue below 1 is determined no better by the
//! run than by the prior; [`ObservabilityReport::rank`] counts those above 1.
//! (2) The posterior standard deviation of each state after the run, from the Kalman
//! covariance recursion with the process noise (`P ← Φ P Φᵀ + Q`, Joseph update): how well an
//! optimal estimator would know each bias, against its prior.

use nalgebra::{Matrix3, Matrix4x3, SMatrix, Vector3};

use crate::estimation::EstimationError;
use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::{check, ParamError};

/// Number of augmented states.
pub const STATES: usize = 18;

/// Names of the augmented states, in order (module docs).
pub const STATE_NAMES: [&str; STATES] = [
    "r_x",
    "r_y",
    "r_z",
    "v_x",
    "v_y",
    "v_z",
    "MRU roll bias",
    "MRU pitch bias",
    "MRU yaw bias",
    "encoder offset l",
    "encoder offset L1",
    "encoder offset L2",
    "encoder offset L3",
    "load-cell gain F_R",
    "load-cell gain T1",
    "load-cell gain T2",
    "load-cell gain T3",
    "mass",
];

type Mat<T> = SMatrix<T, STATES, STATES>;

/// One sample of the true run: the crane points, the payload, the forces, `D̈`.
///
/// # Example
/// See [`Observability`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservabilityPoint<T: Scalar> {
    /// Time \[s\].
    pub t: T,
    /// Rows `D, F, N, S` \[m\] (inertial).
    pub points: Matrix4x3<T>,
    /// Payload position `P` \[m\].
    pub payload: Vector3<T>,
    /// True forces `[F_R, T1, T2, T3]` \[N\].
    pub forces: [T; 4],
    /// Jib-head acceleration `D̈` \[m/s²\].
    pub jib_head_acceleration: Vector3<T>,
}

impl<T: Scalar> ObservabilityPoint<T> {
    /// The sample of a swing model's output ([`crate::swing::SwingOutput`]) at `t`.
    ///
    /// # Example
    /// See [`Observability`].
    #[must_use]
    pub fn from_output(t: T, out: &crate::swing::SwingOutput<T>) -> Self {
        let c = &out.crane;
        let rows = [
            c.jib_head.position,
            c.exits[0].position,
            c.exits[1].position,
            c.exits[2].position,
        ]
        .map(|p| p.transpose());
        Self {
            t,
            points: Matrix4x3::from_rows(&rows),
            payload: out.payload.position,
            forces: [
                out.hoist_tension,
                out.tensions[0],
                out.tensions[1],
                out.tensions[2],
            ],
            jib_head_acceleration: c.jib_head.acceleration,
        }
    }
}

/// What is measured and how well: the model's constants, valid by construction.
///
/// # Example
/// See [`Observability`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservabilityModel<T: Scalar> {
    mass: T,
    gravity: T,
    length_sigma: [T; 4],
    rope_angle_sigma: Option<T>,
    accel_noise: T,
    prior: [T; STATES],
}

impl<T: Scalar> ObservabilityModel<T> {
    /// Payload mass \[kg\] > 0, gravity \[m/s²\] > 0, the four length standard deviations
    /// \[m\] > 0, the rope-angle sensor's \[rad\] (> 0, or `None` without one) and the
    /// unmodelled acceleration density `q_a` \[m²/s³\] ≥ 0. Priors (standard deviations):
    /// `r` 0.1 m, `ṙ` 0.1 m/s, MRU bias 1°, encoder offsets 10 mm, gains 10 %, mass 10 kg.
    ///
    /// # Errors
    /// [`ParamError`] naming the field.
    ///
    /// # Example
    /// ```
    /// use ttas::estimation::observability::ObservabilityModel;
    /// assert!(ObservabilityModel::new(25.0, 9.8, [5e-4; 4], None, 0.0).is_ok());
    /// assert!(ObservabilityModel::new(25.0, 9.8, [0.0; 4], None, 0.0).is_err());
    /// ```
    pub fn new(
        mass: T,
        gravity: T,
        length_sigma: [T; 4],
        rope_angle_sigma: Option<T>,
        accel_noise: T,
    ) -> Result<Self, ParamError> {
        for s in length_sigma {
            check::positive("length_sigma", s)?;
        }
        if let Some(s) = rope_angle_sigma {
            check::positive("rope_angle_sigma", s)?;
        }
        let deg = lit::<T>(core::f64::consts::PI / 180.0);
        let mut prior = [lit::<T>(0.1); STATES];
        for p in &mut prior[6..9] {
            *p = deg;
        }
        for p in &mut prior[9..13] {
            *p = lit(0.01);
        }
        prior[17] = lit(10.0);
        Ok(Self {
            mass: check::positive("mass", mass)?,
            gravity: check::positive("gravity", gravity)?,
            length_sigma,
            rope_angle_sigma,
            accel_noise: check::non_negative("accel_noise", accel_noise)?,
            prior,
        })
    }

    /// The prior standard deviations, in [`STATE_NAMES`]' order.
    #[must_use]
    pub fn prior(&self) -> [T; STATES] {
        self.prior
    }
}

/// The observability measures along a run (module docs: [`crate::estimation::observability`]).
///
/// # Example
/// ```
/// use ttas::estimation::observability::{Observability, ObservabilityModel, ObservabilityPoint};
/// use ttas::{crane::Crane, payload::Payload, ship::ShipMotion, swing::*};
/// let model = SwingModel::new(Crane::<f64>::paper(), Payload::paper(),
///     HoistProfile::constant(1.2).unwrap(), ShipMotion::at_rest());
/// let m = ObservabilityModel::new(25.0, 9.8, [5e-4; 4], Some(1.7e-3), 1e-5).unwrap();
/// let mut obs = Observability::new(m);
/// for k in 0..100 {
///     let t = k as f64 * 0.01;
///     let out = model.evaluate(t, &SwingState::zeros(), &[10.0; 3]).unwrap();
///     obs.push(&ObservabilityPoint::from_output(t, &out))?;
/// }
/// let r = obs.report().unwrap();
/// // At rest a common load-cell gain and the mass are one unknown, the MRU's yaw is unseen:
/// assert!(r.rank < 18);
/// assert!(r.posterior_sigma[8] > 0.9 * r.prior_sigma[8]);
/// # Ok::<(), ttas::estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observability<T: Scalar> {
    model: ObservabilityModel<T>,
    gramian: Mat<T>,
    phi: Mat<T>,
    p: Mat<T>,
    last: Option<ObservabilityPoint<T>>,
    samples: usize,
}

/// The result: the scaled Gramian's eigenvalues and each state's posterior standard deviation.
///
/// # Example
/// See [`Observability`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservabilityReport<T: Scalar> {
    /// Eigenvalues of the prior-scaled Gramian `W̃`, ascending.
    pub eigenvalues: [T; STATES],
    /// How many exceed 1 (directions the run determines better than the prior).
    pub rank: usize,
    /// Posterior standard deviations, in [`STATE_NAMES`]' order.
    pub posterior_sigma: [T; STATES],
    /// The priors, likewise.
    pub prior_sigma: [T; STATES],
    /// Samples pushed.
    pub samples: usize,
}

fn skew<T: Scalar>(w: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -w.z, w.y, w.z, z, -w.x, -w.y, w.x, z)
}

impl<T: Scalar> Observability<T> {
    /// Nothing pushed yet: the Gramian zero, the covariance the prior.
    ///
    /// # Example
    /// See [`Observability`].
    #[must_use]
    pub fn new(model: ObservabilityModel<T>) -> Self {
        let mut p = Mat::zeros();
        for (i, s) in model.prior.iter().enumerate() {
            p[(i, i)] = *s * *s;
        }
        Self {
            model,
            gramian: Mat::zeros(),
            phi: Mat::identity(),
            p,
            last: None,
            samples: 0,
        }
    }

    /// `A = ∂ẋ/∂x` at a sample.
    fn dynamics(&self, s: &ObservabilityPoint<T>) -> Result<Mat<T>, EstimationError> {
        let m = &self.model;
        let d: Vector3<T> = s.points.row(0).transpose();
        let r = s.payload - d;
        let mut a = Mat::zeros();
        for i in 0..3 {
            a[(i, i + 3)] = T::one();
        }
        let mut force = Vector3::zeros();
        let mut dadr = Matrix3::zeros();
        for j in 0..4 {
            let w = if j == 0 {
                -r
            } else {
                s.points.row(j).transpose() - s.payload
            };
            let n = w.norm();
            if !(n > lit(1e-9)) {
                return Err(EstimationError::Degenerate { rcond: 0.0 });
            }
            let u = w / n;
            let f = s.forces[j];
            force += u * f;
            dadr -= (Matrix3::identity() - u * u.transpose()) * (f / (n * m.mass));
            let col = -u * (f / m.mass);
            a.fixed_view_mut::<3, 1>(3, 13 + j).copy_from(&col);
        }
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&dadr);
        let g = Vector3::new(T::zero(), T::zero(), -m.gravity);
        a.fixed_view_mut::<3, 3>(3, 6)
            .copy_from(&(-skew(&(g - s.jib_head_acceleration))));
        a.fixed_view_mut::<3, 1>(3, 17)
            .copy_from(&(-force / (m.mass * m.mass)));
        Ok(a)
    }

    /// `H` and `R⁻¹` (diagonal) at a sample; the angle rows zero without the sensor.
    fn measurement(
        &self,
        s: &ObservabilityPoint<T>,
    ) -> Result<(SMatrix<T, 6, STATES>, [T; 6]), EstimationError> {
        let m = &self.model;
        let d: Vector3<T> = s.points.row(0).transpose();
        let r = s.payload - d;
        let mut h = SMatrix::<T, 6, STATES>::zeros();
        let mut rinv = [T::zero(); 6];
        for j in 0..4 {
            let w = if j == 0 {
                r
            } else {
                s.payload - s.points.row(j).transpose()
            };
            let n = w.norm();
            if !(n > lit(1e-9)) {
                return Err(EstimationError::Degenerate { rcond: 0.0 });
            }
            h.fixed_view_mut::<1, 3>(j, 0)
                .copy_from(&(w / n).transpose());
            h[(j, 9 + j)] = T::one();
            rinv[j] = T::one() / (m.length_sigma[j] * m.length_sigma[j]);
        }
        if let Some(sa) = m.rope_angle_sigma {
            let l = r.norm();
            let rxz2 = r.x * r.x + r.z * r.z;
            let cos_psi = rxz2.sqrt() / l;
            if !(cos_psi > lit(1e-6)) {
                return Err(EstimationError::Singular {
                    cos_psi: to_f64(cos_psi),
                });
            }
            let dpsi = -(Vector3::y() - r * (r.y / (l * l))) / (l * cos_psi);
            let gm = nalgebra::Matrix2x3::new(
                -r.z / rxz2,
                T::zero(),
                r.x / rxz2,
                dpsi.x,
                dpsi.y,
                dpsi.z,
            );
            h.fixed_view_mut::<2, 3>(4, 0).copy_from(&gm);
            h.fixed_view_mut::<2, 3>(4, 6).copy_from(&(gm * skew(&r)));
            rinv[4] = T::one() / (sa * sa);
            rinv[5] = rinv[4];
        }
        Ok((h, rinv))
    }

    /// Adds one sample of the run (samples in increasing time).
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite sample, [`EstimationError::Time`] when
    /// time does not advance, [`EstimationError::Degenerate`] / [`EstimationError::Singular`]
    /// for a line of zero length or the rope horizontal. Nothing changes on error.
    pub fn push(&mut self, s: &ObservabilityPoint<T>) -> Result<(), EstimationError> {
        let finite = s.t.is_finite()
            && s.points.iter().all(|v| v.is_finite())
            && s.payload.iter().all(|v| v.is_finite())
            && s.forces.iter().all(|v| v.is_finite())
            && s.jib_head_acceleration.iter().all(|v| v.is_finite());
        if !finite {
            return Err(EstimationError::NonFinite { field: "sample" });
        }
        let mut next = *self;
        if let Some(prev) = self.last {
            let dt = s.t - prev.t;
            if !(dt > T::zero()) {
                return Err(EstimationError::Time { dt: to_f64(dt) });
            }
            let ad = self.dynamics(&prev)? * dt;
            let step = Mat::identity() + ad + ad * ad * lit::<T>(0.5);
            next.phi = step * self.phi;
            let q = self.model.accel_noise;
            let mut qd = Mat::zeros();
            for i in 0..3 {
                qd[(i, i)] = q * dt * dt * dt / lit(3.0);
                qd[(i, i + 3)] = q * dt * dt / lit(2.0);
                qd[(i + 3, i)] = qd[(i, i + 3)];
                qd[(i + 3, i + 3)] = q * dt;
            }
            let p = step * self.p * step.transpose() + qd;
            next.p = (p + p.transpose()) * lit::<T>(0.5);
        }
        let (h, rinv) = self.measurement(s)?;
        let hp = h * next.phi;
        for (k, &w) in rinv.iter().enumerate() {
            if w > T::zero() {
                let row = hp.row(k);
                next.gramian += row.transpose() * row * w;
            }
        }
        // Joseph update, one scalar measurement at a time (R diagonal).
        for (k, &w) in rinv.iter().enumerate() {
            if !(w > T::zero()) {
                continue;
            }
            let hk = h.row(k);
            let ph = next.p * hk.transpose();
            let sk = (hk * ph)[(0, 0)] + T::one() / w;
            let kg = ph / sk;
            let ikh = Mat::identity() - kg * hk;
            let p = ikh * next.p * ikh.transpose() + kg * kg.transpose() / w;
            next.p = (p + p.transpose()) * lit::<T>(0.5);
        }
        if !(next.p.iter().all(|v| v.is_finite()) && next.gramian.iter().all(|v| v.is_finite())) {
            return Err(EstimationError::Diverged {
                quantity: "observability",
            });
        }
        next.last = Some(*s);
        next.samples += 1;
        *self = next;
        Ok(())
    }

    /// The (unscaled) observability Gramian `W` so far, in [`STATE_NAMES`]' order.
    #[must_use]
    pub fn gramian(&self) -> &SMatrix<T, STATES, STATES> {
        &self.gramian
    }

    /// The measures so far; `None` before any sample.
    ///
    /// # Example
    /// See [`Observability`].
    #[must_use]
    pub fn report(&self) -> Option<ObservabilityReport<T>> {
        if self.samples == 0 {
            return None;
        }
        let s = Mat::from_diagonal(&SMatrix::<T, STATES, 1>::from_fn(|i, _| {
            self.model.prior[i]
        }));
        let w = s * self.gramian * s;
        let w = (w + w.transpose()) * lit::<T>(0.5);
        let ev = w.symmetric_eigenvalues();
        let mut eigenvalues = [T::zero(); STATES];
        for (e, v) in eigenvalues.iter_mut().zip(ev.iter()) {
            *e = *v;
        }
        eigenvalues.sort_unstable_by(|a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
        let rank = eigenvalues.iter().filter(|e| **e > T::one()).count();
        let mut posterior_sigma = [T::zero(); STATES];
        for (i, p) in posterior_sigma.iter_mut().enumerate() {
            *p = self.p[(i, i)].max(T::zero()).sqrt();
        }
        Some(ObservabilityReport {
            eigenvalues,
            rank,
            posterior_sigma,
            prior_sigma: self.model.prior,
            samples: self.samples,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::{ShipMotion, ShipMotionSource, SineExcitation};
    use crate::swing::{HoistProfile, SwingModel, SwingState};

    const DEG: f64 = core::f64::consts::PI / 180.0;

    /// 10 s at 20 Hz of a swing `θ = a sin(ωt)`, `ψ = a cos(ωt)/2` (`a = 0` at rest) under
    /// `ship`, tensions 10/12/14 N, the typical suite's figures.
    fn run<S: ShipMotionSource<f64>>(ship: S, a: f64, rope_angle: bool) -> Observability<f64> {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            ship,
        );
        let m = ObservabilityModel::new(
            25.0,
            9.8,
            [5e-4; 4],
            rope_angle.then_some(0.1 * DEG),
            1e-5 * 1.44,
        )
        .unwrap();
        let mut obs = Observability::new(m);
        let w = core::f64::consts::TAU / 2.2;
        for k in 0..200 {
            let t = k as f64 * 0.05;
            let (s, c) = (w * t).sin_cos();
            let q = SwingState::new(a * s, 0.5 * a * c, a * w * c, -0.5 * a * w * s);
            let out = model.evaluate(t, &q, &[10.0, 12.0, 14.0]).unwrap();
            obs.push(&ObservabilityPoint::from_output(t, &out)).unwrap();
        }
        obs
    }

    /// At rest the MRU's yaw is not observable (a rotation about the vertical changes no range,
    /// no force balance and, with the rope vertical, no rope angle): its posterior keeps 99 %
    /// of its prior. A swing under the Condition 2 sea makes it observable (below half).
    #[test]
    fn yaw_needs_motion() {
        let rest = run(ShipMotion::at_rest(), 0.0, true).report().unwrap();
        assert!(rest.posterior_sigma[8] > 0.99 * rest.prior_sigma[8]);
        assert!(rest.rank < STATES);
        let sea = run(SineExcitation::paper_condition(2).unwrap(), 5.0 * DEG, true)
            .report()
            .unwrap();
        assert!(sea.posterior_sigma[8] < 0.5 * sea.prior_sigma[8]);
        assert!(sea.rank > rest.rank);
    }

    /// A common load-cell gain and the mass are one unknown: `s_j = ε` for every cell with
    /// `μ = −m ε` leaves every prediction unchanged to first order, so the Gramian has (almost)
    /// no information along it — against at least 1e6 times more along the gain of one cell
    /// alone — on any run.
    #[test]
    fn common_gain_and_mass_are_one_unknown() {
        let obs = run(SineExcitation::paper_condition(1).unwrap(), 5.0 * DEG, true);
        let w = obs.gramian();
        let mut v = SMatrix::<f64, STATES, 1>::zeros();
        for j in 13..17 {
            v[j] = 0.01;
        }
        v[17] = -25.0 * 0.01;
        let along = (v.transpose() * w * v)[(0, 0)];
        let mut one = SMatrix::<f64, STATES, 1>::zeros();
        one[14] = 0.01;
        let single = (one.transpose() * w * one)[(0, 0)];
        assert!(along < 1e-6 * single, "{along} vs {single}");
        let r = obs.report().unwrap();
        assert!(r.eigenvalues[0] < 1.0);
    }

    /// The rope-angle sensor adds information: every posterior σ is no larger with it.
    /// At rest, the MRU roll/pitch bias and the encoder offsets are confounded (only the
    /// rope's lean they cause together is seen): neither is known better than 0.3° or 5 mm.
    #[test]
    fn rope_angle_sensor_adds_information() {
        let with = run(ShipMotion::at_rest(), 0.0, true).report().unwrap();
        let without = run(ShipMotion::at_rest(), 0.0, false).report().unwrap();
        for i in 0..STATES {
            assert!(with.posterior_sigma[i] <= without.posterior_sigma[i] * (1.0 + 1e-9));
        }
        assert!(with.posterior_sigma[6] > 0.3 * DEG && with.posterior_sigma[9] > 5e-3);
    }

    /// Invalid samples are refused and change nothing.
    #[test]
    fn invalid_samples_change_nothing() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            ShipMotion::at_rest(),
        );
        let out = model
            .evaluate(0.0, &SwingState::zeros(), &[10.0; 3])
            .unwrap();
        let m = ObservabilityModel::new(25.0, 9.8, [5e-4; 4], Some(1e-3), 0.0).unwrap();
        let mut obs = Observability::new(m);
        assert!(obs.report().is_none());
        let p = ObservabilityPoint::from_output(0.0, &out);
        obs.push(&p).unwrap();
        let before = obs;
        assert!(matches!(obs.push(&p), Err(EstimationError::Time { .. })));
        let mut bad = p;
        bad.t = 0.01;
        bad.forces[1] = f64::NAN;
        assert!(matches!(
            obs.push(&bad),
            Err(EstimationError::NonFinite { .. })
        ));
        let mut flat = p;
        flat.t = 0.01;
        flat.payload = flat.points.row(0).transpose();
        assert!(obs.push(&flat).is_err());
        assert_eq!(obs, before);
    }
}
