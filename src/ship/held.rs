//! A ship motion supplied from outside one sample at a time (a vessel model in another
//! co-simulation unit, an MRU read by the caller), held over each interval by
//! constant-acceleration extrapolation from the last sample.
//!
//! ```text
//! sample at t0:   q0, q̇0, q̈0      (each of the six channels θ1x, θ1y, θ1z, x1, y1, z1)
//! for any t:      τ = t − t0
//!                 q(t)  = q0 + q̇0 τ + ½ q̈0 τ²
//!                 q̇(t)  = q̇0 + q̈0 τ
//!                 q̈(t)  = q̈0
//! at t = t0:      the sample itself, bit for bit
//! ```
//!
//! This is the second-order hold of the sample: it uses only what is known at the interval's
//! start, so a plant stepped from `t0` to `t0 + T` can be driven by a source that gives one
//! sample per communication point (the usual co-simulation contract: no future input). A
//! source that interpolates between samples (such as [`RecordedMotion`](super::RecordedMotion)'s
//! spline) would need the sample at `t0 + T` before the interval is integrated. The channels'
//! rates and accelerations are the caller's: they are not differentiated from the angles, and
//! a caller that sends inconsistent ones gets a motion that is not the derivative of itself
//! (as with a frozen [`ShipMotion`]).
//!
//! In a closed loop the caller replaces the sample between intervals through
//! [`Plant::update_ship`](crate::simulation::Plant::update_ship), which also clears the loop's
//! memo of the ship motion and refreshes the outputs at the current time.

use nalgebra::Vector3;

use super::{ShipMotion, ShipMotionSource};
use crate::frames::PointMotion;
use crate::scalar::{lit, Scalar};
use crate::validate::check;

/// A ship motion set by the caller before each interval ([`HeldMotion::set`]) and extrapolated
/// with constant acceleration from that sample; a [`ShipMotionSource`].
///
/// ```text
/// τ = t − t0:   q(t) = q0 + q̇0 τ + ½ q̈0 τ²,   q̇(t) = q̇0 + q̈0 τ,   q̈(t) = q̈0
/// ```
///
/// for each of the six channels; at `t = t0` the sample itself. It needs only the sample at
/// the interval's start (no future input, as in a co-simulation); an interpolating source such
/// as [`RecordedMotion`](super::RecordedMotion) would need the next sample too. Times are
/// taken within the crate's range `±`[`MAX_TIME`](crate::validate::MAX_TIME) (clamped beyond):
/// a sample that passes [`ShipMotion::validate`] gives finite values at every finite `t`.
///
/// # Example
/// ```
/// use ttas::ship::{HeldMotion, ShipMotion, ShipMotionSource};
/// let mut m = ShipMotion::<f64>::at_rest();
/// m.angle.x = 0.01;
/// m.angle_rate.x = 0.02;
/// m.angle_acc.x = -0.04;
/// let held = HeldMotion::new(1.0, m);
/// assert_eq!(held.ship_motion(1.0), m); // the sample itself
/// let s = held.ship_motion(1.5);       // τ = 0.5 s
/// assert!((s.angle.x - (0.01 + 0.02 * 0.5 - 0.5 * 0.04 * 0.25)).abs() < 1e-17);
/// assert!((s.angle_rate.x - (0.02 - 0.04 * 0.5)).abs() < 1e-17);
/// assert_eq!(s.angle_acc.x, -0.04);
/// let mut held = held;
/// held.set(2.0, ShipMotion::at_rest());
/// assert_eq!(held.ship_motion(2.3), ShipMotion::at_rest());
/// ```
#[derive(Debug, Clone)]
pub struct HeldMotion<T: Scalar> {
    sample: (T, ShipMotion<T>),
}

impl<T: Scalar> HeldMotion<T> {
    /// A source holding `motion`, sampled at `t0` \[s\].
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{HeldMotion, ShipMotion};
    /// let held = HeldMotion::new(0.0_f64, ShipMotion::at_rest());
    /// assert_eq!(held.sample(), (0.0, ShipMotion::at_rest()));
    /// ```
    #[must_use]
    pub fn new(t0: T, motion: ShipMotion<T>) -> Self {
        Self {
            sample: (t0, motion),
        }
    }

    /// Replaces the sample by `motion` at `t0` \[s\]. Values are taken as given; check outside
    /// values with [`ShipMotion::validate`] first.
    ///
    /// # Example
    /// See [`HeldMotion`].
    pub fn set(&mut self, t0: T, motion: ShipMotion<T>) {
        self.sample = (t0, motion);
    }

    /// The sample held now: its time \[s\] and motion.
    ///
    /// # Example
    /// See [`HeldMotion::new`].
    #[must_use]
    pub fn sample(&self) -> (T, ShipMotion<T>) {
        self.sample
    }
}

/// `q0 + q̇0 τ + ½ q̈0 τ²`, `q̇0 + q̈0 τ`, `q̈0` for each component.
#[inline]
fn hold<T: Scalar>(
    q: &Vector3<T>,
    dq: &Vector3<T>,
    ddq: &Vector3<T>,
    tau: T,
) -> (Vector3<T>, Vector3<T>) {
    let half_tau2 = lit::<T>(0.5) * tau * tau;
    (q + dq * tau + ddq * half_tau2, dq + ddq * tau)
}

impl<T: Scalar> ShipMotionSource<T> for HeldMotion<T> {
    // `tau == 0` is meant exactly: at the sample's own time the sample is returned unchanged.
    #[allow(clippy::float_cmp)]
    #[inline]
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        let (t0, m) = self.sample;
        // The crate's time range: both times clamped to ±MAX_TIME, so a sample that passes
        // `ShipMotion::validate` gives finite values at every finite `t` (exact within it).
        let tau = check::clamp_time(t) - check::clamp_time(t0);
        if tau == T::zero() {
            return m;
        }
        let (angle, angle_rate) = hold(&m.angle, &m.angle_rate, &m.angle_acc, tau);
        let p = &m.translation;
        let (position, velocity) = hold(&p.position, &p.velocity, &p.acceleration, tau);
        ShipMotion {
            angle,
            angle_rate,
            angle_acc: m.angle_acc,
            translation: PointMotion {
                position,
                velocity,
                acceleration: p.acceleration,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> ShipMotion<f64> {
        let mut m = ShipMotion::at_rest();
        m.angle = Vector3::new(0.01, -0.02, 0.003);
        m.angle_rate = Vector3::new(0.1, 0.05, -0.01);
        m.angle_acc = Vector3::new(-0.2, 0.3, 0.02);
        m.translation.position = Vector3::new(1.0, -2.0, 0.5);
        m.translation.velocity = Vector3::new(0.3, 0.0, -0.4);
        m.translation.acceleration = Vector3::new(0.0, 0.1, 1.5);
        m
    }

    /// The hold is exact for motions of constant acceleration: a quadratic in time is
    /// reproduced from its sample at any τ (tolerance: a few ulp of the values, 1e-14); the
    /// accelerations are held exactly (compared bit for bit).
    #[allow(clippy::float_cmp)]
    #[test]
    fn quadratic_motion_is_reproduced() {
        let m = sample();
        let held = HeldMotion::new(3.0, m);
        for tau in [-0.5, 0.01, 0.02, 0.3, 2.0] {
            let s = held.ship_motion(3.0 + tau);
            for i in 0..3 {
                let q = m.angle[i] + m.angle_rate[i] * tau + 0.5 * m.angle_acc[i] * tau * tau;
                assert!((s.angle[i] - q).abs() < 1e-14, "{tau} {i}");
                let v = m.angle_rate[i] + m.angle_acc[i] * tau;
                assert!((s.angle_rate[i] - v).abs() < 1e-14);
                assert_eq!(s.angle_acc[i], m.angle_acc[i]);
                let p = &m.translation;
                let x = p.position[i] + p.velocity[i] * tau + 0.5 * p.acceleration[i] * tau * tau;
                assert!((s.translation.position[i] - x).abs() < 1e-14);
                assert_eq!(s.translation.acceleration[i], p.acceleration[i]);
            }
        }
    }

    #[test]
    fn the_sample_time_gives_the_sample_bit_for_bit_and_set_replaces_it() {
        let mut m = sample();
        m.angle.x = -0.0;
        let mut held = HeldMotion::new(0.7, m);
        let s = held.ship_motion(0.7);
        assert_eq!(s, m);
        assert!(s.angle.x.is_sign_negative());
        held.set(1.0, ShipMotion::at_rest());
        assert_eq!(held.sample(), (1.0, ShipMotion::at_rest()));
        assert_eq!(held.ship_motion(5.0), ShipMotion::at_rest());
    }

    #[test]
    fn f32_and_non_finite_values_never_panic() {
        let held = HeldMotion::new(0.0_f32, ShipMotion::at_rest());
        assert_eq!(held.ship_motion(1.0), ShipMotion::at_rest());
        let mut m = ShipMotion::<f64>::at_rest();
        m.angle_rate.y = f64::NAN;
        let held = HeldMotion::new(0.0, m);
        assert!(held.ship_motion(0.5).angle.y.is_nan());
        assert!(held.ship_motion(f64::NAN).angle.x.is_nan());
    }
}
