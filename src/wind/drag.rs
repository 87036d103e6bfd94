//! Quadratic drag of the load in the relative wind, with drag areas per body axis and a centre
//! of pressure (DNV-RP-C205 §5.1: the wind force `½ ρ C A U²` on a member, here per body axis):
//!
//! ```text
//! u_b = Rᵀ (w − v_cp)                      relative wind in body axes at the centre of pressure
//! F_b = ½ ρ Σₖ C_dAₖ |u_b,ₖ| u_b,ₖ eₖ         k = x, y, z (body axes)
//! F   = R F_b                              the force (inertial)
//! M_b = r_cp × F_b                         the moment about the centre of mass (body axes)
//! ```
//!
//! `R` maps body to inertial coordinates (the rigid body's attitude), `w` the wind velocity at
//! the centre of pressure and `v_cp = v_cm + R (ω_b × r_cp)` the load's velocity there (both
//! inertial, [`DragLoad::cop_velocity`]), `r_cp` the centre of pressure in body coordinates
//! from the centre of mass, `C_dAₖ` the drag coefficient times the area the flow along `eₖ`
//! meets \[m²\], `ρ` the air density (DNV-RP-C205 §5.1: 1.226 kg/m³, dry air at 15 °C).
//!
//! Only drag: no lift and no moment of the flow about the centre of pressure itself, so the
//! yaw moment of a slender load comes from the centre of pressure lying off the centre of mass
//! — a load whose centre of pressure sits along its long axis weathervanes: the heading with
//! the centre of pressure downwind is stable, the opposite one unstable.

use nalgebra::{Matrix3, Vector3};

use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::{check, ParamError};

/// Density of air \[kg/m³\]: 1.226 kg/m³, DNV-RP-C205 §5.1 (dry air at 15 °C, sea level).
pub const AIR_DENSITY: f64 = 1.226;

/// Largest accepted drag area `C_dA` per axis \[m²\]: 1e4 m² (a 100 m × 100 m face).
pub const MAX_DRAG_AREA: f64 = 1.0e4;

/// Largest accepted body-axis component of the relative wind \[m/s\]: 1e4 m/s (far above any
/// wind; the bound keeps every force and moment finite in `f32`).
pub const MAX_RELATIVE_SPEED: f64 = 1.0e4;

/// Largest accepted distance of the centre of pressure from the centre of mass per axis \[m\].
pub const MAX_LEVER: f64 = 1.0e3;

/// The drag of the load: air density, drag area per body axis and centre of pressure. Valid by
/// construction.
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// use ttas::wind::DragLoad;
/// let d = DragLoad::new(Vector3::new(0.5_f64, 4.0, 2.0), Vector3::zeros())?;
/// let w = d.wrench(&Matrix3::identity(), &Vector3::zeros(), &Vector3::new(10.0, 0.0, 0.0))?;
/// assert!((w.force.x - 0.5 * 1.226 * 0.5 * 100.0).abs() < 1e-12);
/// assert_eq!(w.moment_body, Vector3::zeros()); // pressure at the centre of mass
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragLoad<T: Scalar> {
    air_density: T,
    drag_areas: Vector3<T>,
    centre_of_pressure: Vector3<T>,
}

/// The drag's force and moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragWrench<T: Scalar> {
    /// The force, inertial \[N\].
    pub force: Vector3<T>,
    /// The force in body axes \[N\].
    pub force_body: Vector3<T>,
    /// The moment about the centre of mass in body axes \[N·m\].
    pub moment_body: Vector3<T>,
    /// The moment about the centre of mass, inertial \[N·m\].
    pub moment: Vector3<T>,
}

impl<T: Scalar> DragLoad<T> {
    /// Drag areas `C_dA` per body axis \[m²\], each in `[0,` [`MAX_DRAG_AREA`]`]` (0: no drag
    /// along that axis), and the centre of pressure in body coordinates from the centre of mass
    /// \[m\], each component within `±`[`MAX_LEVER`]; air density [`AIR_DENSITY`].
    ///
    /// # Errors
    /// [`ParamError`] naming `drag_areas.x` … or `centre_of_pressure.x` ….
    pub fn new(drag_areas: Vector3<T>, centre_of_pressure: Vector3<T>) -> Result<Self, ParamError> {
        for (field, a) in ["drag_areas.x", "drag_areas.y", "drag_areas.z"]
            .into_iter()
            .zip(drag_areas.iter())
        {
            check::in_range(field, *a, 0.0, MAX_DRAG_AREA)?;
        }
        for (field, r) in [
            "centre_of_pressure.x",
            "centre_of_pressure.y",
            "centre_of_pressure.z",
        ]
        .into_iter()
        .zip(centre_of_pressure.iter())
        {
            check::magnitude(field, *r, MAX_LEVER)?;
        }
        Ok(Self {
            air_density: lit(AIR_DENSITY),
            drag_areas,
            centre_of_pressure,
        })
    }

    /// The air density \[kg/m³\] in `(0, 10]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `air_density`.
    pub fn with_air_density(mut self, air_density: T) -> Result<Self, ParamError> {
        check::positive("air_density", air_density)?;
        check::in_range("air_density", air_density, 0.0, 10.0)?;
        self.air_density = air_density;
        Ok(self)
    }

    /// The air density \[kg/m³\].
    #[must_use]
    pub fn air_density(&self) -> T {
        self.air_density
    }

    /// The drag areas per body axis \[m²\].
    #[must_use]
    pub fn drag_areas(&self) -> Vector3<T> {
        self.drag_areas
    }

    /// The centre of pressure (body coordinates from the centre of mass) \[m\].
    #[must_use]
    pub fn centre_of_pressure(&self) -> Vector3<T> {
        self.centre_of_pressure
    }

    /// The velocity of the centre of pressure (inertial) \[m/s\] of a body whose centre of
    /// mass moves with `v_cm` (inertial) and turns with `omega_body` (body axes):
    /// `v_cm + R (ω_b × r_cp)`.
    #[must_use]
    pub fn cop_velocity(
        &self,
        rotation: &Matrix3<T>,
        v_cm: &Vector3<T>,
        omega_body: &Vector3<T>,
    ) -> Vector3<T> {
        v_cm + rotation * omega_body.cross(&self.centre_of_pressure)
    }

    /// The force and the moment about the centre of mass of the wind `wind` (inertial, at the
    /// centre of pressure) on the load with attitude `rotation` (body → inertial) whose centre
    /// of pressure moves with `cop_velocity` (inertial). A pure function of its arguments.
    /// Exactly zero when the relative velocity is zero or every area is zero.
    ///
    /// # Errors
    /// [`ParamError`] naming `relative_velocity` when a body-axis component of `Rᵀ(w − v_cp)`
    /// is not finite or exceeds [`MAX_RELATIVE_SPEED`] (a non-finite or absurd argument):
    /// every `Ok` is finite for a rotation with entries within ±2.
    pub fn wrench(
        &self,
        rotation: &Matrix3<T>,
        cop_velocity: &Vector3<T>,
        wind: &Vector3<T>,
    ) -> Result<DragWrench<T>, ParamError> {
        for r in rotation.iter() {
            check::magnitude("rotation", *r, 2.0)?;
        }
        let u = rotation.transpose() * (wind - cop_velocity);
        for c in u.iter() {
            let within = matches!(
                to_f64(c.abs()).partial_cmp(&MAX_RELATIVE_SPEED),
                Some(core::cmp::Ordering::Less | core::cmp::Ordering::Equal)
            );
            if !within {
                return Err(ParamError::OutOfRange {
                    field: "relative_velocity",
                    value: to_f64(*c),
                    min: -MAX_RELATIVE_SPEED,
                    max: MAX_RELATIVE_SPEED,
                });
            }
        }
        let half_rho = lit::<T>(0.5) * self.air_density;
        let force_body = Vector3::from_fn(|k, _| half_rho * self.drag_areas[k] * u[k].abs() * u[k]);
        let moment_body = self.centre_of_pressure.cross(&force_body);
        Ok(DragWrench {
            force: rotation * force_body,
            force_body,
            moment_body,
            moment: rotation * moment_body,
        })
    }
}

/// `serde` (feature `serde`): `{drag_areas, centre_of_pressure, air_density}` (`air_density`
/// defaults to [`AIR_DENSITY`]), validated by [`DragLoad::new`] and
/// [`DragLoad::with_air_density`].
#[cfg(feature = "serde")]
mod serde_impl {
    use nalgebra::Vector3;
    use serde::{Deserialize, Serialize};

    use super::DragLoad;
    use crate::scalar::{lit, Scalar};
    use crate::validate::ParamError;

    fn air<T: Scalar>() -> T {
        lit(super::AIR_DENSITY)
    }

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "DragLoad",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        drag_areas: Vector3<T>,
        centre_of_pressure: Vector3<T>,
        #[serde(default = "air")]
        air_density: T,
    }

    impl<T: Scalar> From<&DragLoad<T>> for Repr<T> {
        fn from(d: &DragLoad<T>) -> Self {
            Self {
                drag_areas: d.drag_areas,
                centre_of_pressure: d.centre_of_pressure,
                air_density: d.air_density,
            }
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<DragLoad<T>, ParamError> {
            DragLoad::new(self.drag_areas, self.centre_of_pressure)?
                .with_air_density(self.air_density)
        }
    }

    crate::serde_impls::via_repr!(DragLoad, Repr);
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact zeros and exact values are what is stated
mod tests {
    use super::*;
    use crate::frames::rot_z;

    /// A slender load: long along body x (small C_dA on x), broad along y; the centre of
    /// pressure 0.5 m along +x from the centre of mass.
    fn slender() -> DragLoad<f64> {
        DragLoad::new(Vector3::new(0.2, 6.0, 3.0), Vector3::new(0.5, 0.0, 0.0)).unwrap()
    }

    /// Wind towards +x0, load at yaw ψ: the yaw moment is −½ρ C_dA_y d W² |sin ψ| sin ψ, so it
    /// turns the load towards ψ = 0 (centre of pressure downwind) from every other heading;
    /// ψ = 0 and ψ = π are the equilibria (π unstable: the moment pushes away from it).
    #[test]
    fn slender_load_weathervanes() {
        let d = slender();
        let wind = Vector3::new(12.0, 0.0, 0.0);
        for i in 1..36 {
            let psi = -core::f64::consts::PI + i as f64 * core::f64::consts::TAU / 36.0;
            let w = d.wrench(&rot_z(psi), &Vector3::zeros(), &wind).unwrap();
            let want = -0.5 * AIR_DENSITY * 6.0 * 0.5 * 144.0 * psi.sin().abs() * psi.sin();
            assert!(
                (w.moment_body.z - want).abs() < 1e-9,
                "{psi}: {}",
                w.moment_body.z
            );
            if psi.abs() > 1e-9 && (psi.abs() - core::f64::consts::PI).abs() > 1e-9 {
                assert!(
                    w.moment_body.z * psi.sin() < 0.0,
                    "turns towards 0 at {psi}"
                );
            }
            // moment about z0 equals the body-z moment (yaw only, level load)
            assert!((w.moment.z - w.moment_body.z).abs() < 1e-9);
        }
        assert!(
            d.wrench(&rot_z(0.0), &Vector3::zeros(), &wind)
                .unwrap()
                .moment_body
                .z
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn zero_relative_velocity_and_zero_areas_give_exact_zeros() {
        let d = slender();
        let v = Vector3::new(3.0, -1.0, 0.5);
        let w = d.wrench(&rot_z(0.7), &v, &v).unwrap();
        assert_eq!(
            (w.force, w.moment, w.moment_body),
            (Vector3::zeros(), Vector3::zeros(), Vector3::zeros())
        );
        let none = DragLoad::new(Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0)).unwrap();
        let w = none
            .wrench(
                &rot_z(0.2),
                &Vector3::zeros(),
                &Vector3::new(30.0, 5.0, 1.0),
            )
            .unwrap();
        assert_eq!((w.force, w.moment), (Vector3::zeros(), Vector3::zeros()));
    }

    /// Quadratic in the relative speed, odd in its sign, and the same for moving air as for a
    /// moving load (only the relative velocity counts).
    #[test]
    fn quadratic_odd_and_relative() {
        let d = DragLoad::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, -0.2, 0.3)).unwrap();
        let r = rot_z(0.4) * crate::frames::rot_x(0.3);
        let u = Vector3::new(4.0, -2.0, 1.0);
        let w1 = d.wrench(&r, &Vector3::zeros(), &u).unwrap();
        let w2 = d.wrench(&r, &Vector3::zeros(), &(u * 2.0)).unwrap();
        let wm = d.wrench(&r, &Vector3::zeros(), &(-u)).unwrap();
        let moving = d.wrench(&r, &(-u), &Vector3::zeros()).unwrap();
        assert!((w2.force - w1.force * 4.0).norm() < 1e-12 * w2.force.norm());
        assert!((w2.moment - w1.moment * 4.0).norm() < 1e-12 * w2.moment.norm());
        assert!((wm.force + w1.force).norm() < 1e-12);
        assert!((moving.force - w1.force).norm() < 1e-12);
        // the force opposes the load's motion through the air: F · (w − v) > 0
        assert!(w1.force.dot(&u) > 0.0);
        // inertial and body views agree
        assert!((r * w1.force_body - w1.force).norm() < 1e-12);
        assert!((r * d.centre_of_pressure().cross(&w1.force_body) - w1.moment).norm() < 1e-12);
    }

    /// A load symmetric under a half turn about z (centre of pressure on the z axis) sees the
    /// same force, turned, when it and the wind are turned together.
    #[test]
    fn turning_load_and_wind_together_turns_the_wrench() {
        let d = DragLoad::new(Vector3::new(1.0, 3.0, 2.0), Vector3::new(0.0, 0.0, 0.4)).unwrap();
        let wind = Vector3::new(7.0, 2.0, -1.0);
        let base = d
            .wrench(&Matrix3::identity(), &Vector3::zeros(), &wind)
            .unwrap();
        for a in [0.3, 1.0, 2.5] {
            let q = rot_z(a);
            let w = d.wrench(&q, &Vector3::zeros(), &(q * wind)).unwrap();
            assert!((w.force - q * base.force).norm() < 1e-12);
            assert!((w.moment - q * base.moment).norm() < 1e-12);
            assert!((w.moment_body - base.moment_body).norm() < 1e-12);
        }
        // the half turn maps the load onto itself
        let h = rot_z(core::f64::consts::PI);
        let w = d.wrench(&h, &Vector3::zeros(), &wind).unwrap();
        assert!((w.force - base.force).norm() < 1e-12);
    }

    #[test]
    fn cop_velocity_adds_the_rotation() {
        let d = slender();
        let v = d.cop_velocity(
            &rot_z(core::f64::consts::FRAC_PI_2),
            &Vector3::zeros(),
            &Vector3::z(),
        );
        // ω × r = z × 0.5 x = 0.5 y (body), turned a quarter: −0.5 x0
        assert!((v - Vector3::new(-0.5, 0.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn refuses_bad_inputs() {
        assert!(matches!(
            DragLoad::new(Vector3::new(-1.0_f64, 0.0, 0.0), Vector3::zeros()),
            Err(ParamError::OutOfRange {
                field: "drag_areas.x",
                ..
            })
        ));
        assert!(matches!(
            DragLoad::new(Vector3::zeros(), Vector3::new(0.0_f64, f64::NAN, 0.0)),
            Err(ParamError::NotFinite {
                field: "centre_of_pressure.y",
                ..
            })
        ));
        let d = slender();
        assert!(d.with_air_density(0.0).is_err());
        let bad = d.wrench(
            &Matrix3::identity(),
            &Vector3::zeros(),
            &Vector3::new(f64::NAN, 0.0, 0.0),
        );
        assert!(matches!(
            bad,
            Err(ParamError::OutOfRange {
                field: "relative_velocity",
                ..
            })
        ));
        assert!(d
            .wrench(
                &Matrix3::identity(),
                &Vector3::zeros(),
                &Vector3::new(2e4, 0.0, 0.0)
            )
            .is_err());
        assert!(d
            .wrench(
                &(Matrix3::identity() * f64::INFINITY),
                &Vector3::zeros(),
                &Vector3::zeros()
            )
            .is_err());
        // f32 at the bounds stays finite
        let d32 = DragLoad::new(
            Vector3::repeat(MAX_DRAG_AREA as f32),
            Vector3::repeat(MAX_LEVER as f32),
        )
        .unwrap()
        .with_air_density(10.0)
        .unwrap();
        let w = d32
            .wrench(
                &(Matrix3::identity() * 2.0),
                &Vector3::zeros(),
                &Vector3::repeat(5e3_f32),
            )
            .unwrap();
        assert!(w.force.iter().chain(w.moment.iter()).all(|x| x.is_finite()));
    }
}
