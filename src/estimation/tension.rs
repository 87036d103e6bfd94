//! The tagline tensions from the commands and the load cells: a scalar Kalman filter per line
//! on the winch's first-order lag, so that the swing filter's input and the forecast start from
//! a tension estimate rather than each sample's load-cell noise.
//!
//! **Model** (per line; the winch follows its command `c` with time constant `τ`, the commands
//! known to the loop, unmodelled tension changes white with density `q` \[N²/s\]):
//!
//! ```text
//! over a piece of length h with command c:   T ← c + (T − c) a,   a = e^{−h/τ}
//!                                             P ← a² P + q h
//! load cell:   z = T + v,  v ~ N(0, r)        K = P/(P + r),  T ← T + K (z − T),  P ← (1 − K) P
//! ```
//!
//! The error `T − T̂` decays with the lag itself, so even a small `q` keeps the filter
//! consistent. With a constant step `T_s` (`a = e^{−T_s/τ}`, `q_s = q T_s`) the predicted
//! variance converges to the positive root of the scalar Riccati equation
//! `P⁻² + (r (1 − a²) − q_s) P⁻ − q_s r = 0` (the unit test checks the filter against it).
//! The winch's rate limit is not modelled (a command step beyond it is then an error the load
//! cells correct at the filter's gain). [`DEFAULT_TENSION_NOISE`] is the default `q`.

use crate::scalar::Scalar;
use crate::validate::{check, ParamError};

/// Default density `q` \[N²/s\] of the unmodelled tension changes (module docs): 0.1 N²/s,
/// a 0.045 N standard deviation per 20 ms sample, against the typical load cells' 0.2 N.
pub const DEFAULT_TENSION_NOISE: f64 = 0.1;

/// The tension observer of the three taglines (module docs: [`crate::estimation::tension`]).
///
/// # Example
/// ```
/// use ttas::estimation::TensionObserver;
/// let mut o = TensionObserver::new(0.1_f64, 0.1, [0.04; 3]).unwrap();
/// o.update(0.0, [20.0; 3]);
/// o.predict(0.02, [30.0; 3]);
/// // The lag moves the estimate 18 % of the way to the command in 20 ms.
/// assert!((o.tensions().unwrap()[0] - (30.0 - 10.0 * (-0.2_f64).exp())).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TensionObserver<T: Scalar> {
    tau: T,
    q: T,
    r: [T; 3],
    x: [T; 3],
    p: [T; 3],
    /// The estimate's time (`None` before the first reading).
    t: Option<T>,
}

impl<T: Scalar> TensionObserver<T> {
    /// An observer of winches with time constant `tau` > 0 \[s\], unmodelled tension noise
    /// density `q` ≥ 0 \[N²/s\] and load-cell variances `r` ≥ 0 \[N²\].
    ///
    /// # Errors
    /// [`ParamError`] naming `tau`, `tension_noise` or `load_cell_variance`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::estimation::TensionObserver::new(0.0_f64, 0.1, [0.04; 3]).is_err());
    /// ```
    pub fn new(tau: T, q: T, r: [T; 3]) -> Result<Self, ParamError> {
        let tau = check::positive("tau", tau)?;
        let q = check::non_negative("tension_noise", q)?;
        for v in r {
            check::non_negative("load_cell_variance", v)?;
        }
        Ok(Self {
            tau,
            q,
            r,
            x: [T::zero(); 3],
            p: [T::zero(); 3],
            t: None,
        })
    }

    /// The estimate's time \[s\] (`None` before the first reading).
    #[must_use]
    pub fn time(&self) -> Option<T> {
        self.t
    }

    /// The tension estimates \[N\] (`None` before the first reading; example:
    /// [`TensionObserver`]).
    #[must_use]
    pub fn tensions(&self) -> Option<[T; 3]> {
        self.t.map(|_| self.x)
    }

    /// The estimates' variances \[N²\].
    #[must_use]
    pub fn variances(&self) -> [T; 3] {
        self.p
    }

    /// Carries the estimate over a piece of `h` ≥ 0 seconds on which `command` acts (nothing
    /// before the first reading, or for a negative or non-finite `h` or command).
    pub fn predict(&mut self, h: T, command: [T; 3]) {
        let Some(t) = self.t else {
            return;
        };
        if !(h > T::zero() && h.is_finite() && command.iter().all(|c| c.is_finite())) {
            return;
        }
        let a = (-h / self.tau).exp();
        for ((x, p), c) in self.x.iter_mut().zip(&mut self.p).zip(command) {
            *x = c + (*x - c) * a;
            *p = a * a * *p + self.q * h;
        }
        self.t = Some(t + h);
    }

    /// Fuses the load cells' tensions `z` measured at `t` (the estimate is taken to be at `t`:
    /// predict it there first); the first reading starts the filter at `z` with the variances
    /// `r`. Returns the estimate; a non-finite reading changes nothing.
    pub fn update(&mut self, t: T, z: [T; 3]) -> [T; 3] {
        if !(t.is_finite() && z.iter().all(|v| v.is_finite())) {
            return self.x;
        }
        if self.t.is_none() {
            self.x = z;
            self.p = self.r;
        } else {
            for (((x, p), r), z) in self.x.iter_mut().zip(&mut self.p).zip(self.r).zip(z) {
                let s = *p + r;
                if s > T::zero() {
                    let k = *p / s;
                    *x += k * (z - *x);
                    *p = (T::one() - k) * *p;
                } else {
                    *x = z;
                }
            }
        }
        self.t = Some(t);
        self.x
    }
}

/// The steady-state predicted variance of the module docs' scalar Riccati equation.
#[cfg(test)]
fn riccati(a: f64, q_s: f64, r: f64) -> f64 {
    let b = r * (1.0 - a * a) - q_s;
    (-b + (b * b + 4.0 * q_s * r).sqrt()) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The filter's predicted variance after many constant steps is the root of the scalar
    /// Riccati equation solved by hand (the quadratic's formula), for three noise ratios; 400
    /// steps are far past convergence (each step shrinks the error by `a²(1 − K)` < 0.7).
    #[test]
    fn steady_state_variance_solves_the_scalar_riccati_equation() {
        let (tau, ts) = (0.1_f64, 0.02);
        let a = (-ts / tau).exp();
        for (q, r) in [(0.1, 0.04), (10.0, 0.04), (1e-3, 1.0)] {
            let mut o = TensionObserver::new(tau, q, [r; 3]).unwrap();
            o.update(0.0, [10.0; 3]);
            for k in 1..400 {
                o.predict(ts, [10.0; 3]);
                o.update(ts * f64::from(k), [10.0; 3]);
            }
            o.predict(ts, [10.0; 3]);
            let want = riccati(a, q * ts, r);
            assert!(
                (o.variances()[0] - want).abs() < 1e-12 * want.max(1.0),
                "{} vs {want}",
                o.variances()[0]
            );
        }
    }

    /// Noisy readings of a winch following its commands: the estimate's error is well below the
    /// load cells' noise (seeded: a fixed figure, 0.5 a margin of about 1.5 over it).
    #[test]
    fn the_estimate_is_better_than_the_load_cells() {
        let (tau, ts) = (0.1_f64, 0.02);
        let mut n = crate::sensors::NoiseSource::new(5);
        let mut o = TensionObserver::new(tau, DEFAULT_TENSION_NOISE, [0.04; 3]).unwrap();
        let (mut truth, mut e2, mut v2) = (20.0, 0.0, 0.0);
        for k in 0..2000 {
            let c = 20.0 + 5.0 * (0.05 * f64::from(k)).sin();
            o.predict(ts, [c; 3]);
            truth = c + (truth - c) * (-ts / tau).exp();
            let v = 0.2 * n.normal();
            let est = o.update(ts * f64::from(k), [truth + v; 3]);
            if k > 100 {
                e2 += (est[0] - truth).powi(2);
                v2 += v * v;
            }
        }
        let ratio = (e2 / v2).sqrt();
        assert!(ratio < 0.5, "error / noise = {ratio}");
    }

    /// Bad inputs change nothing; before the first reading nothing is predicted.
    #[test]
    fn bad_inputs_change_nothing() {
        let mut o = TensionObserver::new(0.1_f32, 0.1, [0.04; 3]).unwrap();
        o.predict(0.02, [1.0; 3]);
        assert_eq!(o.tensions(), None);
        o.update(0.0, [5.0; 3]);
        let saved = o;
        o.predict(-1.0, [1.0; 3]);
        o.predict(0.02, [f32::NAN; 3]);
        o.update(0.02, [f32::INFINITY; 3]);
        assert_eq!(o, saved);
    }
}
