//! The wind load of a rigid payload: a [`Wind`] (mean profile and seeded turbulence) and the
//! load's [`DragLoad`], evaluated together at the load's pose and twist:
//!
//! ```text
//! r_cp = r + R c                 the centre of pressure (inertial; c in body axes)
//! v_cp = v + R (ω_b × c)         its velocity (DragLoad::cop_velocity)
//! w    = wind(t, z of r_cp)      the wind there (Wind::velocity_at_z: inertial, ship-independent)
//! F, M_b = DragLoad::wrench(R, v_cp, w)
//! ```
//!
//! `r`, `v` are the centre of mass's inertial position and velocity, `R` the attitude (body →
//! inertial) and `ω_b` the body angular velocity: the wind frame is the inertial frame
//! (`docs/conventions.md`, "Wind"), so a ship's motion changes the load's relative wind only
//! through the load's own motion. This is what [`RigidBody::with_wind`](crate::swing::RigidBody::with_wind)
//! adds to the rigid body's Newton–Euler equations.

use nalgebra::{Matrix3, Vector3};

use crate::scalar::Scalar;
use crate::validate::ParamError;

use super::{DragLoad, DragWrench, Wind};

/// The wind on a load: the wind field and the load's drag (the [module](self) docs).
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// use ttas::wind::{DragLoad, MeanWind, Wind, WindLoad, WindProfile};
/// let mean = MeanWind::new(10.0_f64, 0.0, WindProfile::uniform())?;
/// let drag = DragLoad::new(Vector3::new(0.5, 1.0, 1.0), Vector3::zeros())?;
/// let load = WindLoad::new(Wind::steady(mean), drag);
/// let w = load.wrench(0.0, &Matrix3::identity(), &Vector3::new(0.0, 0.0, 20.0),
///                     &Vector3::zeros(), &Vector3::zeros())?;
/// assert!((w.force.x - 0.5 * 1.226 * 0.5 * 100.0).abs() < 1e-12);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WindLoad<T: Scalar> {
    wind: Wind<T>,
    drag: DragLoad<T>,
}

impl<T: Scalar> WindLoad<T> {
    /// The wind `wind` on a load with drag `drag` (both valid by construction).
    ///
    /// # Example
    /// See [`WindLoad`].
    #[must_use]
    pub fn new(wind: Wind<T>, drag: DragLoad<T>) -> Self {
        Self { wind, drag }
    }

    /// The wind field.
    #[must_use]
    pub fn wind(&self) -> &Wind<T> {
        &self.wind
    }

    /// The load's drag.
    #[must_use]
    pub fn drag(&self) -> &DragLoad<T> {
        &self.drag
    }

    /// The drag's force (inertial) and moment about the centre of mass at time `t` \[s\] on a
    /// load with attitude `rotation` (body → inertial), its centre of mass at `position` moving
    /// with `velocity` (inertial) and turning with `omega_body` (body axes).
    ///
    /// # Errors
    /// As [`DragLoad::wrench`] (a relative wind beyond
    /// [`MAX_RELATIVE_SPEED`](super::MAX_RELATIVE_SPEED) or not finite).
    #[inline]
    pub fn wrench(
        &self,
        t: T,
        rotation: &Matrix3<T>,
        position: &Vector3<T>,
        velocity: &Vector3<T>,
        omega_body: &Vector3<T>,
    ) -> Result<DragWrench<T>, ParamError> {
        let c = self.drag.centre_of_pressure();
        let z_cp = position.z + rotation.row(2).transpose().dot(&c);
        let v_cp = self.drag.cop_velocity(rotation, velocity, omega_body);
        let w = self.wind.velocity_at_z(t, z_cp);
        self.drag.wrench(rotation, &v_cp, &w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::rot_z;
    use crate::wind::{MeanWind, WindProfile};

    /// The centre of pressure's height decides the wind: below the sea it is zero.
    #[test]
    fn wind_is_taken_at_the_centre_of_pressure() {
        let mean = MeanWind::new(10.0_f64, 0.0, WindProfile::open_sea()).unwrap();
        let drag = DragLoad::new(Vector3::new(1.0, 1.0, 1.0), Vector3::new(0.0, 0.0, 2.0)).unwrap();
        let load = WindLoad::new(Wind::steady(mean), drag);
        let r = rot_z(0.3);
        let zero = Vector3::zeros();
        // centre of mass 1 m below the sea, centre of pressure 1 m above it
        let w = load
            .wrench(0.0, &r, &Vector3::new(0.0, 0.0, -1.0), &zero, &zero)
            .unwrap();
        let u = mean.speed_at(1.0);
        let want = drag.wrench(&r, &zero, &Vector3::new(u, 0.0, 0.0)).unwrap();
        assert_eq!(w, want);
        let below = load
            .wrench(0.0, &r, &Vector3::new(0.0, 0.0, -3.0), &zero, &zero)
            .unwrap();
        assert_eq!(below.force, Vector3::zeros());
    }
}
