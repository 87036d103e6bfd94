//! The payload: its mass, gravity and a constant external force, and the quasi-static load of
//! the payload swinging on its rope (paper §4.3, Eq. 28–30; §4.4).
//!
//! At rest the taglines and the hoist rope balance the load vector
//!
//! ```text
//! w = m g z0 − f_ext                                   (Eq. 28–30, z0 up)
//! ```
//!
//! A payload that moves is held quasi-statically when the inertial force joins the external
//! force: `f_ext → f_ext − m a`. For the payload swinging on a rope of length `l(t)` from the jib
//! head `D(t)`, with the rope's unit vector `u` (from D to the payload) and the swing rate
//! `ω² = cos²ψ θ̇² + ψ̇²`, the acceleration along and across the rope gives
//!
//! ```text
//! f_ext,swing = f_ext − m D̈ + (m l ω² − m l̈) u
//! ```
//!
//! so that the statics hoist tension along `h = −u` is the dynamic hoist tension of
//! [`crate::swing`], `F_R = m (A·u) + m l ω² − m l̈` (its `A` without the taglines' pull). The
//! statics feasibility check of a closed-loop state and the controllers' hoist-tension guard both
//! use [`Payload::swinging`].
//!
//! # Example
//! ```
//! use nalgebra::Vector3;
//! use ttas::payload::Payload;
//! let p = Payload::<f64>::paper();
//! assert!((p.weight() - 245.0).abs() < 1e-12);
//! // Swinging at ω² = 0.5 rad²/s² on a 1.2 m rope under a still jib head:
//! let s = p.swinging(&Vector3::zeros(), &-Vector3::z(), 1.2, 0.0, 0.5)?;
//! assert!((s.demand().z - (245.0 + 25.0 * 1.2 * 0.5)).abs() < 1e-12);
//! # Ok::<(), ttas::ParamError>(())
//! ```

use nalgebra::Vector3;

use crate::scalar::Scalar;
use crate::validate::{check, ParamError};

/// Shortest accepted hoist rope length \[m\]: 1 mm. The swing frequency grows as `√(g/l)`: a
/// rope of 1e-12 m made an adaptive integration take 3.5 s of wall time per 0.1 s simulated;
/// at 1 mm it is 100 rad/s, well within the integrators' reach. The bound of every rope length
/// the crate takes ([`HoistProfile`](crate::swing::HoistProfile),
/// [`Workspace`](crate::statics::Workspace)).
pub const MIN_ROPE_LENGTH: f64 = 1e-3;
/// Longest accepted hoist rope length \[m\]: 1 km (offshore cranes reach 3000 m only with
/// subsea winches the rigid-rope pendulum model does not describe; 1 km keeps `l θ̇²` and `l²`
/// finite in `f32`).
pub const MAX_ROPE_LENGTH: f64 = 1e3;

/// Largest accepted payload mass \[kg\].
pub const MAX_MASS: f64 = 1e9;
/// Largest accepted gravity \[m/s²\].
pub const MAX_GRAVITY: f64 = 1e3;
/// Largest accepted magnitude of each external-force component \[N\] (also the bound of the
/// quasi-static load's).
pub const MAX_FORCE: f64 = 1e12;

/// The payload: mass `m` \[kg\] in `(0, 1e9]`, gravity `g` \[m/s²\] in `(0, 1e3]` and a constant
/// external force `f_ext` \[N\] (wind, current; inertial coordinates) with components within
/// `±1e12` N, valid by construction. The bounds keep the weight and the load vector finite in
/// `f32` (the heaviest crane lifts are near 2e7 kg).
///
/// # Example
/// ```
/// use ttas::{payload::Payload, ParamError};
/// let p = Payload::new(25.0_f64, 9.8)?.with_external_force(nalgebra::Vector3::x())?;
/// assert_eq!(p.external_force().x, 1.0);
/// assert_eq!(Payload::new(-2.0_f64, 9.8).unwrap_err(),
///            ParamError::NotPositive { field: "mass", value: -2.0 });
/// # Ok::<(), ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload<T: Scalar> {
    mass: T,
    gravity: T,
    external_force: Vector3<T>,
}

impl<T: Scalar> Payload<T> {
    /// Mass \[kg\] in `(0, 1e9]` and gravity \[m/s²\] in `(0, 1e3]`, no external force.
    ///
    /// # Errors
    /// [`ParamError`] naming `mass` or `gravity` (not finite, not positive, or too large).
    ///
    /// # Example
    /// ```
    /// assert!(ttas::payload::Payload::new(25.0_f32, 0.0).is_err());
    /// ```
    pub fn new(mass: T, gravity: T) -> Result<Self, ParamError> {
        check::positive("mass", mass)?;
        check::positive("gravity", gravity)?;
        Ok(Self {
            mass: check::in_range("mass", mass, 0.0, MAX_MASS)?,
            gravity: check::in_range("gravity", gravity, 0.0, MAX_GRAVITY)?,
            external_force: Vector3::zeros(),
        })
    }

    /// The paper's payload (Table 1): `m = 25 kg`, `g = 9.8 m/s²`, no external force.
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::payload::Payload::<f64>::paper().mass(), 25.0);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self {
            mass: crate::scalar::lit(25.0),
            gravity: crate::scalar::lit(9.8),
            external_force: Vector3::zeros(),
        }
    }

    /// The same payload under a constant external force \[N\] (inertial coordinates).
    ///
    /// # Errors
    /// [`ParamError`] naming `external_force.x|y|z` (not finite, or beyond ±1e12 N).
    ///
    /// # Example
    /// ```
    /// let p = ttas::payload::Payload::<f64>::paper();
    /// assert!(p.with_external_force(nalgebra::Vector3::new(0.0, f64::NAN, 0.0)).is_err());
    /// assert!(p.with_external_force(nalgebra::Vector3::new(0.0, 0.0, 1e13)).is_err());
    /// ```
    pub fn with_external_force(mut self, force: Vector3<T>) -> Result<Self, ParamError> {
        check::in_range("external_force.x", force.x, -MAX_FORCE, MAX_FORCE)?;
        check::in_range("external_force.y", force.y, -MAX_FORCE, MAX_FORCE)?;
        check::in_range("external_force.z", force.z, -MAX_FORCE, MAX_FORCE)?;
        self.external_force = force;
        Ok(self)
    }

    /// The same payload with its mass scaled by `1 + pct/100` (a controller's mass estimate
    /// off by `pct` percent: `−20` is 20 % too low).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `mass_error_pct` unless `−100 < pct ≤ 1000` (the mass
    /// stays positive and finite); the value named is the percentage given.
    ///
    /// # Example
    /// ```
    /// let p = ttas::payload::Payload::<f64>::paper();
    /// assert!((p.with_mass_error_pct(-20.0)?.mass() - 20.0).abs() < 1e-12);
    /// assert!(p.with_mass_error_pct(-100.0).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_mass_error_pct(mut self, pct: T) -> Result<Self, ParamError> {
        let v = check::in_range("mass_error_pct", pct, -100.0, 1000.0)?;
        let f = T::one() + v / crate::scalar::lit::<T>(100.0);
        if f <= T::zero() {
            return Err(ParamError::NotAbove {
                field: "mass_error_pct",
                value: crate::scalar::to_f64(pct),
                min: -100.0,
            });
        }
        self.mass = check::positive("mass", self.mass * f)?;
        Ok(self)
    }

    /// Mass `m` \[kg\].
    #[must_use]
    pub fn mass(&self) -> T {
        self.mass
    }
    /// Gravity `g` \[m/s²\].
    #[must_use]
    pub fn gravity(&self) -> T {
        self.gravity
    }
    /// External force `f_ext` \[N\].
    #[must_use]
    pub fn external_force(&self) -> Vector3<T> {
        self.external_force
    }
    /// Weight `m g` \[N\], the scale of the statics tolerances.
    #[must_use]
    pub fn weight(&self) -> T {
        self.mass * self.gravity
    }

    /// The load vector `w = m g z0 − f_ext` \[N\] that taglines and hoist must balance.
    ///
    /// # Example
    /// ```
    /// let w = ttas::payload::Payload::<f64>::paper().demand();
    /// assert!((w.z - 245.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn demand(&self) -> Vector3<T> {
        Vector3::new(T::zero(), T::zero(), self.weight()) - self.external_force
    }

    /// The same payload with the inertial force of an acceleration `a` \[m/s²\] added:
    /// `f_ext − m a`.
    ///
    /// # Errors
    /// [`ParamError`] naming `external_force.x|y|z` if the result is not finite or beyond
    /// [`MAX_FORCE`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let p = ttas::payload::Payload::<f64>::paper().with_inertia(&Vector3::x())?;
    /// assert_eq!(p.external_force(), Vector3::new(-25.0, 0.0, 0.0));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_inertia(self, acceleration: &Vector3<T>) -> Result<Self, ParamError> {
        let f = self.external_force - acceleration * self.mass;
        self.with_external_force(f)
    }

    /// The quasi-static load of the payload swinging on its rope (see the
    /// [module docs](self)): `f_ext − m D̈ + (m l ω² − m l̈) u` as the external force.
    ///
    /// `jib_head_acc` is `D̈` \[m/s²\], `u` the rope's unit vector from D to the payload, `l` and
    /// `l_ddot` the rope length \[m\] and its second derivative \[m/s²\], `omega2` the squared
    /// swing rate `cos²ψ θ̇² + ψ̇²` \[rad²/s²\].
    ///
    /// # Errors
    /// [`ParamError`] naming `external_force.x|y|z` if an input is not finite or the result is
    /// beyond [`MAX_FORCE`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let p = ttas::payload::Payload::<f64>::paper();
    /// // A jib head accelerating at 1 m/s² along x: the load leans back, −m D̈.
    /// let s = p.swinging(&Vector3::x(), &-Vector3::z(), 1.2, 0.0, 0.0)?;
    /// assert_eq!(s.external_force(), Vector3::new(-25.0, 0.0, 0.0));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn swinging(
        self,
        jib_head_acc: &Vector3<T>,
        u: &Vector3<T>,
        l: T,
        l_ddot: T,
        omega2: T,
    ) -> Result<Self, ParamError> {
        let m = self.mass;
        let f = self.external_force - jib_head_acc * m + u * (m * l * omega2 - m * l_ddot);
        self.with_external_force(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The swinging load is the rope-direction balance of a payload on a circular path: with
    /// the rope horizontal-free (u = −z0), a still jib head and ω² > 0, the demand along the
    /// rope is `m g + m l ω²` (the centripetal term), and a hoist decelerating (`l̈ < 0`,
    /// lowering slowing down) adds `−m l̈`.
    #[test]
    fn swinging_load_on_a_vertical_rope() {
        let p = Payload::<f64>::paper();
        let u = -Vector3::z();
        let s = p.swinging(&Vector3::zeros(), &u, 2.0, -0.5, 0.25).unwrap();
        let expected = 25.0 * 9.8 + 25.0 * 2.0 * 0.25 + 25.0 * 0.5;
        assert!((s.demand().z - expected).abs() < 1e-12, "{}", s.demand());
        assert!(s.demand().x.abs() < 1e-15 && s.demand().y.abs() < 1e-15);
    }

    #[test]
    fn validation_names_fields() {
        assert!(matches!(
            Payload::new(25.0_f64, f64::NAN),
            Err(ParamError::NotFinite {
                field: "gravity",
                ..
            })
        ));
        // An overflowing load is not finite; a finite one beyond the bound is out of range.
        let p = Payload::<f64>::paper();
        let u = Vector3::z();
        assert!(matches!(
            p.swinging(&Vector3::new(f64::MAX, 0.0, 0.0), &u, 1.0, 0.0, 0.0),
            Err(ParamError::NotFinite {
                field: "external_force.x",
                ..
            })
        ));
        assert!(matches!(
            p.swinging(&Vector3::new(1e11, 0.0, 0.0), &u, 1.0, 0.0, 0.0),
            Err(ParamError::OutOfRange {
                field: "external_force.x",
                ..
            })
        ));
        assert_eq!(
            Payload::<f64>::paper().with_mass_error_pct(-150.0),
            Err(ParamError::OutOfRange {
                field: "mass_error_pct",
                value: -150.0,
                min: -100.0,
                max: 1000.0
            })
        );
    }
}

/// `serde` (feature `serde`): `{mass, gravity, external_force}`, validated by
/// [`Payload::new`] and [`Payload::with_external_force`]; missing fields take
/// [`Payload::paper`].
#[cfg(feature = "serde")]
mod serde_impl {
    use nalgebra::Vector3;
    use serde::{Deserialize, Serialize};

    use super::Payload;
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Payload",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        mass: T,
        gravity: T,
        external_force: Vector3<T>,
    }

    impl<T: Scalar> From<&Payload<T>> for Repr<T> {
        fn from(p: &Payload<T>) -> Self {
            Self {
                mass: p.mass,
                gravity: p.gravity,
                external_force: p.external_force,
            }
        }
    }

    impl<T: Scalar> Default for Repr<T> {
        fn default() -> Self {
            Self::from(&Payload::paper())
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<Payload<T>, ParamError> {
            Payload::new(self.mass, self.gravity)?.with_external_force(self.external_force)
        }
    }

    crate::serde_impls::via_repr!(Payload, Repr);
}
