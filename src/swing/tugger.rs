//! Elastic taglines on length-controlled tuggers ([`ElasticTaglines`]): the winch pays out
//! the line's unstretched length `s_i`, and the tension comes from the line's stretch.
//!
//! ```text
//! L_i, L̇_i                        the geometric length and rate, crane exit N_i → attachment
//! p_i = (EA/s_i)(L_i − s_i) + c (L̇_i − ṡ_i)   (L_i > s_i),   (EA/s_i)(L_i − s_i)   otherwise
//! T_i = max(p_i, 0)               a line never pushes (ElasticRope::pull, the hoist's rope law)
//! ṡ_i = sat_{v_max}( k (T_i − T_cmd,i) )        the tugger's servo [m/s]
//! ```
//!
//! `k` \[m/(N s)\] is the servo's gain: the line is paid out when it pulls harder than the
//! command and hauled in when it is slacker; `k = 0` is a fixed-length tugger. With damping
//! `c > 0` the tension depends on `ṡ_i` and `ṡ_i` on the tension: the pair is the unique fixed
//! point of that loop ([`ElasticTaglines::tension_and_rate`] solves it in closed form; the map
//! `ṡ ↦ sat(k (max(p(ṡ), 0) − T_cmd))` is non-increasing, so `ṡ − sat(…)` has exactly one root).
//! At rest (`L̇_i = ṡ_i = 0`) the servo's fixed point is `T_i = T_cmd,i`.
//!
//! A static start at the tension `T_0` pays out `s_i = L_i / (1 + T_0/EA)`
//! ([`ElasticTaglines::initial_length`]): the stretch `L_i − s_i = s_i T_0/EA` then pulls with
//! exactly `T_0`.
//!
//! The rope law is the elastic hoist rope's ([`ElasticRope`], Kelvin–Voigt: a spring `EA/s`
//! and a dashpot `c` in parallel, the dashpot only while stretched); source: the standard
//! axially elastic cable (H. M. Irvine, *Cable Structures*, MIT Press, 1981).

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

use super::rigid_body::ElasticRope;

/// Largest accepted servo gain `k` \[m/(N s)\]: 1 m/s of pay-out per newton of tension error.
pub const MAX_SERVO_GAIN: f64 = 1.0;
/// Largest accepted pay-out speed `v_max` \[m/s\].
pub const MAX_PAY_OUT_SPEED: f64 = 100.0;
/// The shortest unstretched length the tension law divides by \[m\]: a line hauled in to
/// less than this (never in a physical run: the line tightens long before) pulls as one of
/// this length, and the tugger hauls in no further.
pub const MIN_PAY_OUT: f64 = 1e-3;

/// Three elastic taglines on length-controlled tuggers: the line's rope law (`EA`, `c`,
/// shared by the three lines), the servo gain `k` \[m/(N s)\] and the pay-out speed limit
/// `v_max` \[m/s\].
///
/// ```text
/// p = (EA/s)(L − s) + c (L̇ − ṡ)   (L > s),   (EA/s)(L − s)   otherwise   (ElasticRope::pull)
/// T = max(p, 0)                  ṡ = clamp(k (T − T_cmd), −v_max, v_max)
/// ```
///
/// `(T, ṡ)` is the one fixed point of the pair ([`ElasticTaglines::tension_and_rate`]); at
/// rest it is `T = T_cmd`. `k = 0`: fixed-length lines.
///
/// # Example
/// ```
/// use ttas::swing::{ElasticRope, ElasticTaglines};
/// let lines = ElasticTaglines::new(ElasticRope::new(2e5_f64, 0.0)?, 1e-3, 1.0)?;
/// // At rest the servo holds still where the tension is the command.
/// let s = lines.initial_length(2.0, 40.0);
/// let (t, s_dot) = lines.tension_and_rate(2.0, 0.0, s, 40.0);
/// assert!((t - 40.0).abs() < 1e-9 && s_dot.abs() < 1e-12);
/// // Pulled harder than commanded, the tugger pays out (at most v_max).
/// let (_, s_dot) = lines.tension_and_rate(2.0, 0.0, s, 10.0);
/// assert!(s_dot > 0.0 && s_dot <= 1.0);
/// assert!(ElasticTaglines::new(ElasticRope::new(2e5_f64, 0.0)?, -1.0, 1.0).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticTaglines<T: Scalar> {
    rope: ElasticRope<T>,
    servo_gain: T,
    max_speed: T,
}

impl<T: Scalar> ElasticTaglines<T> {
    /// The lines of rope law `rope`, servo gain `servo_gain` \[m/(N s)\] in
    /// `[0, MAX_SERVO_GAIN]` (0: fixed-length tuggers) and pay-out speed limit `max_speed`
    /// \[m/s\] in `(0, MAX_PAY_OUT_SPEED]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `servo_gain` or `max_speed`.
    ///
    /// # Example
    /// See [`ElasticTaglines`].
    pub fn new(rope: ElasticRope<T>, servo_gain: T, max_speed: T) -> Result<Self, ParamError> {
        check::in_range("servo_gain", servo_gain, 0.0, MAX_SERVO_GAIN)?;
        check::positive("max_speed", max_speed)?;
        check::in_range("max_speed", max_speed, 0.0, MAX_PAY_OUT_SPEED)?;
        Ok(Self {
            rope,
            servo_gain,
            max_speed,
        })
    }

    /// The lines' rope law (`EA`, `c`).
    ///
    /// # Example
    /// ```
    /// use ttas::swing::{ElasticRope, ElasticTaglines};
    /// let rope = ElasticRope::new(2e5_f64, 30.0)?;
    /// assert_eq!(ElasticTaglines::new(rope, 0.0, 1.0)?.rope(), rope);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn rope(&self) -> ElasticRope<T> {
        self.rope
    }

    /// Servo gain `k` \[m/(N s)\].
    #[must_use]
    pub fn servo_gain(&self) -> T {
        self.servo_gain
    }

    /// Pay-out speed limit `v_max` \[m/s\].
    #[must_use]
    pub fn max_speed(&self) -> T {
        self.max_speed
    }

    /// The unstretched length \[m\] that pulls with `tension` \[N\] (≥ 0) at the geometric
    /// length `length` \[m\], at rest: `L / (1 + T_0/EA)` (a negative or non-finite tension
    /// is taken as 0: the line just taut).
    #[must_use]
    pub fn initial_length(&self, length: T, tension: T) -> T {
        let t0 = if tension > T::zero() && tension.is_finite() {
            tension
        } else {
            T::zero()
        };
        length / (T::one() + t0 / self.rope.axial_rigidity())
    }

    /// The tension `T` \[N\] (≥ 0) and the pay-out rate `ṡ` \[m/s\] of a line of geometric
    /// length `length` and rate `rate`, paid out to `paid_out`, under the command `command`
    /// \[N\]: the fixed point of the rope law and the servo (see [`ElasticTaglines`]).
    /// Finite for finite inputs; the unstretched length is taken at least [`MIN_PAY_OUT`].
    #[must_use]
    // `!(a > b)`: a NaN length or pay-out counts as slack, at the floor.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn tension_and_rate(&self, length: T, rate: T, paid_out: T, command: T) -> (T, T) {
        let floor = lit::<T>(MIN_PAY_OUT);
        let at_floor = !(paid_out > floor);
        let s = if at_floor { floor } else { paid_out };
        let (k, v, c) = (self.servo_gain, self.max_speed, self.rope.damping());
        let sat = |x: T| x.max(-v).min(v);
        // At the floor the tugger hauls in no further.
        let limit = |x: T| if at_floor { x.max(T::zero()) } else { x };
        let rope = self.rope;
        let spring = rope.pull(s, T::zero(), length, T::zero());
        let slack_rate = limit(sat(-k * command));
        if !(length > s) {
            // Slack (or just taut): no dashpot, no tension.
            return (spring.max(T::zero()), slack_rate);
        }
        // Taut: p(ṡ) = P0 − c ṡ with P0 the pull at ṡ = 0.
        let p0 = rope.pull(s, T::zero(), length, rate);
        let taut = limit(sat(k * (p0 - command) / (T::one() + c * k)));
        let s_dot = if p0 - c * taut >= T::zero() {
            taut
        } else if p0 - c * slack_rate <= T::zero() {
            slack_rate
        } else {
            // The root lies on the kink p(ṡ) = 0.
            p0 / c
        };
        let tension = rope.pull(s, s_dot, length, rate).max(T::zero());
        (tension, s_dot)
    }
}

#[cfg(test)]
// An exact zero tension is what a slack line gives.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    fn lines(ea: f64, c: f64, k: f64, v: f64) -> ElasticTaglines<f64> {
        ElasticTaglines::new(ElasticRope::new(ea, c).unwrap(), k, v).unwrap()
    }

    /// Zero while slack, never negative, whatever the rates and the command.
    #[test]
    fn slack_lines_pull_nothing_and_never_push() {
        for c in [0.0, 50.0, 1e4] {
            let l = lines(1e5, c, 1e-2, 0.5);
            for length in [0.5, 0.99, 1.0, 1.001, 1.5] {
                for rate in [-3.0, 0.0, 3.0] {
                    for cmd in [0.0, 10.0, 1e3] {
                        let (t, s_dot) = l.tension_and_rate(length, rate, 1.0, cmd);
                        assert!(t >= 0.0 && t.is_finite(), "{length} {rate} {cmd}: {t}");
                        assert!(s_dot.abs() <= 0.5);
                        if length <= 1.0 {
                            assert_eq!(t, 0.0);
                        }
                    }
                }
            }
        }
    }

    /// With zero damping the tension is continuous across the taut/slack boundary: within
    /// `EA/s · δ` of zero at `δ` past it, and zero before it.
    #[test]
    fn continuous_at_the_boundary_without_damping() {
        let l = lines(1e5, 0.0, 1e-2, 0.5);
        for d in [1e-6, 1e-9, 1e-12] {
            let (up, _) = l.tension_and_rate(1.0 + d, 2.0, 1.0, 20.0);
            let (down, _) = l.tension_and_rate(1.0 - d, 2.0, 1.0, 20.0);
            assert_eq!(down, 0.0);
            // The stretch as represented: (1 + δ) − 1.
            let stretch = (1.0 + d) - 1.0;
            assert!(up > 0.0 && up <= 1e5 * stretch * (1.0 + 1e-12), "{d}: {up}");
        }
    }

    /// The servo's fixed point is the commanded tension: at rest it pays out where the line
    /// pulls harder, hauls in where slacker, and stands still at the command; with damping the
    /// returned pair is self-consistent (`ṡ = sat(k (T − T_cmd))`, `T = max(p(ṡ), 0)`).
    #[test]
    fn the_servo_holds_still_at_the_command() {
        for c in [0.0, 80.0, 1e5] {
            let l = lines(2e5, c, 5e-3, 0.8);
            let s = l.initial_length(2.0, 60.0);
            let (t, s_dot) = l.tension_and_rate(2.0, 0.0, s, 60.0);
            assert!((t - 60.0).abs() < 1e-9, "{t}");
            assert!(s_dot.abs() < 1e-12);
            assert!(l.tension_and_rate(2.0, 0.0, s, 30.0).1 > 0.0);
            assert!(l.tension_and_rate(2.0, 0.0, s, 90.0).1 < 0.0);
            for (length, rate, cmd) in [(2.0, 0.3, 60.0), (2.0, -0.3, 10.0), (2.0, -5.0, 60.0)] {
                let (t, s_dot) = l.tension_and_rate(length, rate, s, cmd);
                let want = (5e-3 * (t - cmd)).clamp(-0.8, 0.8);
                let p = l.rope().pull(s, s_dot, length, rate);
                assert!((p.max(0.0) - t).abs() < 1e-9);
                // On the kink (t = 0) the servo's own value may lie above: the root is there.
                assert!(
                    t == 0.0 || (s_dot - want).abs() < 1e-12,
                    "{c} {rate}: {s_dot} {want}"
                );
            }
        }
    }

    #[test]
    fn parameters_are_validated_and_the_law_stays_finite() {
        let rope = ElasticRope::new(1e5, 0.0).unwrap();
        assert!(ElasticTaglines::new(rope, f64::NAN, 1.0).is_err());
        assert!(ElasticTaglines::new(rope, 2.0, 1.0).is_err());
        assert!(ElasticTaglines::new(rope, 0.0, 0.0).is_err());
        assert!(ElasticTaglines::new(rope, 0.0, f64::INFINITY).is_err());
        assert!(ElasticRope::<f64>::new(0.0, 0.0).is_err());
        let huge = lines(1e12, 1e12, 1.0, 100.0);
        for s in [0.0, -1.0, 1e-9, 1.0] {
            let (t, s_dot) = huge.tension_and_rate(1.0, 1.0, s, 1e3);
            assert!(t.is_finite() && t >= 0.0 && s_dot.is_finite());
            if s <= MIN_PAY_OUT {
                assert!(s_dot >= 0.0, "the tugger hauls in no further");
            }
        }
        // Coincident points: a zero length is slack.
        assert_eq!(huge.tension_and_rate(0.0, 0.0, 1.0, 10.0).0, 0.0);
    }
}
