//! The point-mass payload on its hoist rope: the equations of the [module docs](super) for a
//! given crane view (jib head and exits), the crate's first [`PayloadModel`](super::PayloadModel).
//!
//! State `[θ, ψ, θ̇, ψ̇]` (the rope angles and their rates, inertial). Everything here is a pure
//! function of the parameters, the state, the crane's points and the tensions; the ship and
//! the crane are evaluated by the caller ([`super::SwingModel`] or the closed loop) and handed
//! in, so one evaluation of the crane serves the payload, the events and the law.

use nalgebra::Vector3;

use crate::crane::{CraneKinematics, CraneView};
use crate::frames::PointMotion;
use crate::payload::Payload;
use crate::scalar::{lit, to_f64, Scalar};
use crate::tagline::{length_and_rate, pull, taglines, KinematicsError, LineState};
use crate::validate::{check, ParamError};

use super::hoist::HoistProfile;
use super::{SwingError, SwingOutput, SwingState};

/// The point-mass payload: mass and gravity ([`Payload`]), the hoist rope's length profile and
/// the model's validity threshold on `|cos ψ|`.
///
/// # Example
/// ```
/// use ttas::crane::{Crane, CraneRig};
/// use ttas::payload::Payload;
/// use ttas::ship::ShipMotion;
/// use ttas::swing::{HoistProfile, PointMass, SwingState};
/// let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2)?);
/// let ship = ShipMotion::<f64>::at_rest();
/// let k = CraneRig::new(Crane::paper()).kinematics(&ship);
/// let out = pm.evaluate(0.0, &SwingState::zeros(), &k, &[0.0; 3])?;
/// assert!((out.hoist_tension - 25.0 * 9.8).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass<T: Scalar> {
    payload: Payload<T>,
    /// `1/m`, so the RHS multiplies instead of dividing.
    inv_mass: T,
    /// `f_ext/m − g z0`: the constant part of the payload's specific force.
    specific_force: Vector3<T>,
    min_cos_psi: T,
    hoist: HoistProfile<T>,
}

impl<T: Scalar> PointMass<T> {
    /// The point mass `payload` on a hoist rope of profile `hoist`; validity threshold
    /// `|cos ψ| ≥ 0.05`.
    ///
    /// # Example
    /// See [`PointMass`].
    #[must_use]
    pub fn new(payload: Payload<T>, hoist: HoistProfile<T>) -> Self {
        let inv_mass = T::one() / payload.mass();
        Self {
            payload,
            inv_mass,
            specific_force: payload.external_force() * inv_mass - Vector3::z() * payload.gravity(),
            min_cos_psi: lit(0.05),
            hoist,
        }
    }

    /// With another validity threshold on `|cos ψ|` (in `\[1e-6, 0.99\]`; default 0.05: ψ within
    /// ±87.1°).
    ///
    /// # Errors
    /// [`ParamError`] naming `min_cos_psi`.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PointMass}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// assert!(pm.with_min_cos_psi(0.0).is_err());
    /// assert_eq!(pm.with_min_cos_psi(0.2)?.min_cos_psi(), 0.2);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_min_cos_psi(mut self, c: T) -> Result<Self, ParamError> {
        self.min_cos_psi = check::in_range("min_cos_psi", c, 1e-6, 0.99)?;
        Ok(self)
    }

    /// The payload parameters (example: [`PointMass::hoist`]).
    #[must_use]
    pub fn payload(&self) -> &Payload<T> {
        &self.payload
    }

    /// The hoist profile.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{HoistProfile, PointMass}};
    /// let pm = PointMass::<f64>::new(Payload::paper(), HoistProfile::constant(1.2)?);
    /// assert_eq!(pm.hoist().at(3.0)[0], 1.2);
    /// assert_eq!(pm.payload().mass(), 25.0);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn hoist(&self) -> &HoistProfile<T> {
        &self.hoist
    }

    /// Replaces the hoist profile (example: [`crate::simulation::Plant::update_model`]).
    pub fn set_hoist(&mut self, hoist: HoistProfile<T>) {
        self.hoist = hoist;
    }

    /// The validity threshold on `|cos ψ|` (example: [`PointMass::with_min_cos_psi`]).
    #[must_use]
    pub fn min_cos_psi(&self) -> T {
        self.min_cos_psi
    }

    /// θ̈, ψ̈ and (with `HOIST`) `F_R` for the crane `view` and the tensions applied as given:
    /// the lean right-hand-side path (the pulls formed as `(Q_i − P)·T_i/L_i`). It does not
    /// check `t` and `q` up front: a non-finite input reaches θ̈ or ψ̈ through IEEE arithmetic
    /// and is reported there.
    #[inline(always)]
    pub(crate) fn lean<const HOIST: bool>(
        &self,
        t: T,
        q: &SwingState<T>,
        view: &CraneView<T>,
        tensions: &[T; 3],
    ) -> Result<[T; 3], SwingError> {
        let pre = self.prepare::<false>(t, q)?;
        // The lines from the jib head's frame: Q_i − P = (Q_i − D) − l·u (the ship's
        // translation and D's position drop out).
        let lu = pre.u * pre.hoist[0];
        let mut resultant = Vector3::zeros();
        for (o_i, &t_i) in view.exits.iter().zip(tensions) {
            resultant += pull(&(o_i - lu), t_i).map_err(|e| match e {
                KinematicsError::ZeroLength { .. } => SwingError::Kinematics {
                    t: to_f64(t),
                    source: e,
                },
                _ => SwingError::NonFinite { t: to_f64(t) },
            })?;
        }
        let (theta_acc, psi_acc, hoist_tension, _) =
            self.dynamics(q, &pre, &view.jib_head.acceleration, &resultant);
        let hoist_tension = if HOIST { hoist_tension } else { T::zero() };
        if !(theta_acc.is_finite() && psi_acc.is_finite() && hoist_tension.is_finite()) {
            return Err(SwingError::NonFinite { t: to_f64(t) });
        }
        Ok([theta_acc, psi_acc, hoist_tension])
    }

    /// θ̈, ψ̈ and (with `HOIST`) `F_R` with the tensions a function of the state's line
    /// kinematics: `tensions(rope, hoist, lines)` receives the rope angles and rates, the hoist
    /// state and the three taglines (length, unit direction towards the exit, rate; `L̈_i`
    /// zero) and returns the tensions; negative or non-finite ones are applied as zero. Returns
    /// `([θ̈, ψ̈, F_R], tensions applied, line rates)`. `view` must carry the exit rates.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    pub(crate) fn lean_with<const HOIST: bool, F>(
        &self,
        t: T,
        q: &SwingState<T>,
        view: &CraneView<T>,
        tensions: F,
    ) -> Result<([T; 3], [T; 3], [T; 3]), SwingError>
    where
        F: FnOnce(&SwingState<T>, &[T; 3], &[LineState<T>; 3]) -> [T; 3],
    {
        let pre = self.prepare::<false>(t, q)?;
        let [l, l_dot, _] = pre.hoist;
        let lu = pre.u * l;
        // Ṗ − Ḋ = l̇ u + l (e_θ θ̇ + e_ψ ψ̇).
        let v_rel = pre.u * l_dot + (pre.e_theta * q[2] + pre.e_psi * q[3]) * l;
        let mut lines = [LineState {
            length: T::one(),
            direction: Vector3::zeros(),
            rate: T::zero(),
            acceleration: T::zero(),
        }; 3];
        for (k, line) in lines.iter_mut().enumerate() {
            let r = view.exits[k] - lu;
            let n = r.norm();
            let long_enough = n >= lit::<T>(crate::tagline::MIN_LINE_LENGTH); // false for NaN
            if !long_enough {
                return Err(if n.is_finite() {
                    SwingError::Kinematics {
                        t: to_f64(t),
                        source: KinematicsError::ZeroLength {
                            length: to_f64(n),
                            min: crate::tagline::MIN_LINE_LENGTH,
                        },
                    }
                } else {
                    SwingError::NonFinite { t: to_f64(t) }
                });
            }
            // One division per line (three would wait on each other's divider); the rate's dot
            // product is formed with `r` while the square root and the division are in flight.
            let inv_n = T::one() / n;
            line.length = n;
            line.rate = r.dot(&(view.exit_rates[k] - v_rel)) * inv_n;
            line.direction = r * inv_n;
        }
        let applied = crate::tagline::applied_tensions(tensions(q, &pre.hoist, &lines));
        let resultant = lines[0].direction * applied[0]
            + lines[1].direction * applied[1]
            + lines[2].direction * applied[2];
        let (theta_acc, psi_acc, hoist_tension, _) =
            self.dynamics(q, &pre, &view.jib_head.acceleration, &resultant);
        let hoist_tension = if HOIST { hoist_tension } else { T::zero() };
        if !(theta_acc.is_finite() && psi_acc.is_finite() && hoist_tension.is_finite()) {
            return Err(SwingError::NonFinite { t: to_f64(t) });
        }
        Ok((
            [theta_acc, psi_acc, hoist_tension],
            applied,
            lines.map(|l| l.rate),
        ))
    }

    /// Lengths and rates `(L_i, L̇_i)` of the taglines for the crane's kinematics `crane`.
    pub(crate) fn line_lengths_and_rates(
        &self,
        t: T,
        q: &SwingState<T>,
        crane: &CraneKinematics<T>,
    ) -> Result<[(T, T); 3], SwingError> {
        let pre = self.prepare::<true>(t, q)?;
        let payload = pre.payload(&crane.jib_head, q);
        let line = |k: usize| {
            length_and_rate(&crane.exits[k], &payload).map_err(|source| SwingError::Kinematics {
                t: to_f64(t),
                source,
            })
        };
        Ok([line(0)?, line(1)?, line(2)?])
    }

    /// The full output at `(t, q)` for the crane's kinematics `crane` and the tensions: every
    /// quantity of [`SwingOutput`], the tagline second derivatives included.
    ///
    /// # Errors
    /// [`SwingError`]: singular coordinates, non-positive hoist length, zero-length tagline,
    /// non-finite state. A slack rope is not an error (`hoist_tension < 0` is returned).
    ///
    /// # Example
    /// See [`PointMass`].
    pub fn evaluate(
        &self,
        t: T,
        q: &SwingState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError> {
        let mut out = self.evaluate_core(t, q, crane, tensions)?;
        // The tagline second derivatives need the payload acceleration: recompute the lines
        // now that it is known (the RHS path skips this).
        out.lines =
            taglines(&out.crane.exits, &out.payload).map_err(|source| SwingError::Kinematics {
                t: to_f64(t),
                source,
            })?;
        Ok(out)
    }

    /// Everything but the tagline second derivatives (`lines[i].acceleration` is computed with
    /// the payload acceleration taken as zero): what event functions need (`F_R`, `L̇_i`).
    #[inline]
    pub(crate) fn evaluate_core(
        &self,
        t: T,
        q: &SwingState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError> {
        let pre = self.prepare::<true>(t, q)?;
        let d = crane.jib_head;
        let mut payload = pre.payload(&d, q);
        let lines = taglines(&crane.exits, &payload).map_err(|source| SwingError::Kinematics {
            t: to_f64(t),
            source,
        })?;
        let tensions = tensions.map(|x| x.max(T::zero()));
        // `(Q_i − P)·(T_i/L_i)`, the same expression as the RHS path, so both overflow alike
        // (a tension beyond `L_i·f64::MAX` is an error in both).
        let pull = |k: usize| {
            (crane.exits[k].position - payload.position) * (tensions[k] / lines[k].length)
        };
        let resultant = pull(0) + pull(1) + pull(2);
        let (theta_acc, psi_acc, hoist_tension, a) =
            self.dynamics(q, &pre, &d.acceleration, &resultant);
        payload.acceleration = a + d.acceleration - pre.u * (hoist_tension / self.payload.mass());
        if !(theta_acc.is_finite() && psi_acc.is_finite() && hoist_tension.is_finite()) {
            return Err(SwingError::NonFinite { t: to_f64(t) });
        }
        Ok(SwingOutput {
            theta_acc,
            psi_acc,
            hoist_tension,
            payload,
            crane: *crane,
            lines,
            tensions,
            resultant,
            hoist: pre.hoist,
        })
    }

    /// Validation and the rope basis shared by both paths.
    ///
    /// `CHECK_INPUT = false` (the RHS path) skips the up-front finiteness check of `t` and `q`:
    /// a non-finite input still ends in [`SwingError::NonFinite`], because every input enters
    /// θ̈ and ψ̈ through a product or a trig function, so IEEE arithmetic carries a NaN or an
    /// infinity to them (tested for every component in `tests/it/swing.rs`).
    #[inline(always)]
    fn prepare<const CHECK_INPUT: bool>(
        &self,
        t: T,
        q: &SwingState<T>,
    ) -> Result<Prepared<T>, SwingError> {
        let tf = to_f64(t);
        if CHECK_INPUT && (!q.iter().all(|x| x.is_finite()) || !t.is_finite()) {
            return Err(SwingError::NonFinite { t: tf });
        }
        let (sin_theta, cos_theta) = crate::trig::sin_cos(q[0]);
        let (sin_psi, cos_psi) = crate::trig::sin_cos(q[1]);
        if cos_psi.abs() < self.min_cos_psi {
            return Err(SwingError::Singular {
                t: tf,
                cos_psi: to_f64(cos_psi),
            });
        }
        let hoist = self.hoist.at(t);
        // `!(l > 0)` also catches NaN; an infinite length ends in `NonFinite` (see above).
        let positive = hoist[0] > T::zero(); // false for NaN
        if !positive || (CHECK_INPUT && !hoist[0].is_finite()) {
            return Err(SwingError::HoistLength {
                t: tf,
                length: to_f64(hoist[0]),
            });
        }
        Ok(Prepared {
            u: Vector3::new(sin_theta * cos_psi, -sin_psi, -cos_theta * cos_psi),
            e_theta: Vector3::new(cos_theta * cos_psi, T::zero(), sin_theta * cos_psi),
            e_psi: Vector3::new(-sin_theta * sin_psi, -cos_psi, cos_theta * sin_psi),
            sin_psi,
            cos_psi,
            hoist,
        })
    }

    /// The equations of the module docs: `(θ̈, ψ̈, F_R, A)` for the tagline resultant `f` and
    /// the jib head's acceleration.
    #[inline]
    fn dynamics(
        &self,
        q: &SwingState<T>,
        pre: &Prepared<T>,
        d_acc: &Vector3<T>,
        resultant: &Vector3<T>,
    ) -> (T, T, T, Vector3<T>) {
        let (theta_dot, psi_dot) = (q[2], q[3]);
        let [l, l_dot, l_dd] = pre.hoist;
        let (sin_psi, cos_psi) = (pre.sin_psi, pre.cos_psi);
        let m = self.payload.mass();
        // a = (f + f_ext)/m − g z0 − D̈, with the constant part precomputed.
        let a = resultant * self.inv_mass + (self.specific_force - d_acc);
        let inv_l = T::one() / l;
        let two = lit::<T>(2.0);
        // 1/(l cos²ψ) needs ψ and l only: computed alongside the tagline forces, so no
        // division waits for the resultant.
        let inv_l_cos2 = inv_l / (cos_psi * cos_psi);
        let mut theta_acc =
            a.dot(&pre.e_theta) * inv_l_cos2 + two * sin_psi / cos_psi * theta_dot * psi_dot;
        let mut psi_acc = a.dot(&pre.e_psi) * inv_l - sin_psi * cos_psi * theta_dot * theta_dot;
        if !l_dot.is_zero() {
            // Hoisting or lowering: −2 l̇/l θ̇ and −2 l̇/l ψ̇ (zero for a constant length).
            let k = two * l_dot * inv_l;
            theta_acc -= k * theta_dot;
            psi_acc -= k * psi_dot;
        }
        let omega2 = cos_psi * cos_psi * theta_dot * theta_dot + psi_dot * psi_dot;
        let hoist_tension = m * a.dot(&pre.u) + m * l * omega2 - m * l_dd;
        (theta_acc, psi_acc, hoist_tension, a)
    }
}

/// The rope basis and hoist state of one evaluation.
#[derive(Debug, Clone, Copy)]
struct Prepared<T: Scalar> {
    u: Vector3<T>,
    e_theta: Vector3<T>,
    e_psi: Vector3<T>,
    sin_psi: T,
    cos_psi: T,
    hoist: [T; 3],
}

impl<T: Scalar> Prepared<T> {
    /// Payload position and velocity `P = D + l u`, `Ṗ = Ḋ + l̇ u + l (e_θ θ̇ + e_ψ ψ̇)`
    /// (acceleration zero: it needs the forces).
    #[inline]
    fn payload(&self, d: &PointMotion<T>, q: &SwingState<T>) -> PointMotion<T> {
        let [l, l_dot, _] = self.hoist;
        PointMotion {
            position: d.position + self.u * l,
            velocity: d.velocity + self.u * l_dot + (self.e_theta * q[2] + self.e_psi * q[3]) * l,
            acceleration: Vector3::zeros(),
        }
    }
}
