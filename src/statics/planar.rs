//! The paper's symmetric planar statics (§4.3, Eq. 31–40; `docs/model.md` §6).
//!
//! The payload `P` hangs plumb below the jib head `D` (hoist vertical), tagline I lies in the
//! vertical `x0z0` plane through `P` and `D` (`i1y = 0`), taglines II and III are mirror images
//! (`i3x = i2x`, `i3y = −i2y`, `i3z = i2z`) and carry equal tension `T2 = T3`. No external force.
//! With `i_k = (i_kx, i_ky, i_kz)` the unit pull directions:
//!
//! ```text
//! x:  T1 i1x + 2 T2 i2x = 0                    ⇒  T2 = −T1 i1x / (2 i2x)       (Eq. 34, 37)
//! z:  T1 i1z + 2 T2 i2z + F_Rz − m g = 0       ⇒  F_Rz = m g + T1 (i1x i2z − i2x i1z) / i2x
//!                                                                               (Eq. 35, 38)
//! F_Rz ≥ 0  ⇔  T1 (i1z − i1x i2z / i2x) ≤ m g                                  (Eq. 39–40)
//! ```
//!
//! So with `κ = i1z − i1x i2z / i2x > 0` the hoist stays taut for `0 ≤ T1 ≤ m g / κ`
//! ([`Planar::t1_max`]). For Table 1 (`l = 1.2 m`, `m = 25 kg`) this is
//! `0 ≤ T1 ≤ 173.9 N`, with `T2 = T3 = 0.4739 T1` (numbers in `docs/statics.md`).

use nalgebra::Vector3;

use super::{LineGeometry, StaticsError};
use crate::crane::Crane;
use crate::payload::Payload;
use crate::scalar::{lit, to_f64, Scalar};
use crate::ship::ShipMotion;
use crate::validate::{check, ParamError};

/// The named values of a [`Planar`] case before validation: what [`Planar::new`] takes (plain
/// data; the ranges are checked there).
///
/// # Example
/// ```
/// use ttas::statics::{Planar, PlanarSpec};
/// let spec = PlanarSpec { i1x: 0.6_f64, i1z: 0.8, i2x: -0.6, i2z: 0.8, weight: 100.0 };
/// assert_eq!(Planar::new(spec)?.spec(), spec);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarSpec<T: Scalar> {
    /// x component of tagline I's unit pull direction, ∈ `[−1, 1]`.
    pub i1x: T,
    /// z component of tagline I's unit pull direction, ∈ `[−1, 1]`.
    pub i1z: T,
    /// x component of tagline II's (and III's) unit pull direction, ∈ `[−1, 1]`, `|i2x| ≥ 1e-9`.
    pub i2x: T,
    /// z component of tagline II's (and III's) unit pull direction, ∈ `[−1, 1]`.
    pub i2z: T,
    /// The weight `m g` \[N\] ∈ `(0, 1e12]`.
    pub weight: T,
}

/// The paper's planar case: the x and z components of the pull directions of taglines I and
/// II, and the weight `m g`.
///
/// # Example
/// ```
/// let p = ttas::statics::Planar::<f64>::paper();
/// let t1 = p.t1_max().unwrap();
/// assert!((t1 - 173.88).abs() < 0.01);
/// assert!(p.hoist(t1).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar<T: Scalar> {
    i1x: T,
    i1z: T,
    i2x: T,
    i2z: T,
    weight: T,
}

impl<T: Scalar> Planar<T> {
    /// From named direction components (unit vectors' x and z parts) and the weight `m g` \[N\]
    /// ([`PlanarSpec`]).
    ///
    /// # Errors
    /// [`ParamError`]: a component outside `[−1, 1]` (they are unit-vector components) or not
    /// finite, `weight` outside `(0, 1e12]` N, or `|i2x| < 1e-9` (field
    /// `abs(i2x)`: the closed form divides by `i2x`).
    ///
    /// # Example
    /// ```
    /// use ttas::statics::{Planar, PlanarSpec};
    /// let spec = PlanarSpec { i1x: 0.6, i1z: 0.8, i2x: -0.6, i2z: 0.8, weight: 100.0 };
    /// let p = Planar::new(spec).unwrap();
    /// assert_eq!(p.t2(10.0), 5.0);
    /// assert!(Planar::new(PlanarSpec { i2x: 0.0, i2z: 1.0, ..spec }).is_err());
    /// ```
    pub fn new(spec: PlanarSpec<T>) -> Result<Self, ParamError> {
        let PlanarSpec {
            i1x,
            i1z,
            i2x,
            i2z,
            weight,
        } = spec;
        check::in_range("i1x", i1x, -1.0, 1.0)?;
        check::in_range("i1z", i1z, -1.0, 1.0)?;
        check::in_range("i2x", i2x, -1.0, 1.0)?;
        check::in_range("i2z", i2z, -1.0, 1.0)?;
        check::positive("weight", weight)?;
        check::in_range("weight", weight, 0.0, 1e12)?;
        if i2x.abs() < lit::<T>(1e-9) {
            return Err(ParamError::NotPositive {
                field: "abs(i2x)",
                value: to_f64(i2x.abs()),
            });
        }
        Ok(Self {
            i1x,
            i1z,
            i2x,
            i2z,
            weight,
        })
    }

    /// From a general geometry that is symmetric planar within `tolerance` (unit-vector
    /// components; for the load, `|f_ext| / (m g)`).
    ///
    /// # Errors
    /// [`StaticsError::NotPlanar`] with the largest asymmetry found (hoist not vertical,
    /// `i1y ≠ 0`, lines II/III not mirror images, an external force);
    /// [`StaticsError::Param`] as [`Planar::new`] or for a negative tolerance.
    ///
    /// # Example
    /// ```
    /// use ttas::statics::{LineGeometry, Planar};
    /// use ttas::payload::Payload;
    /// use nalgebra::Vector3;
    /// let g = LineGeometry::from_directions(&Vector3::z(),
    ///     &[Vector3::new(0.6, 0.0, 0.8), Vector3::new(-0.6, -0.5, 0.8),
    ///       Vector3::new(-0.6, 0.5, 0.8)], 1e6).unwrap();
    /// assert!(Planar::from_geometry(&g, &Payload::paper(), 1e-12).is_ok());
    /// ```
    pub fn from_geometry(
        geometry: &LineGeometry<T>,
        load: &Payload<T>,
        tolerance: T,
    ) -> Result<Self, StaticsError> {
        check::non_negative("tolerance", tolerance)?;
        let h = geometry.hoist();
        let e = geometry.directions();
        let (e1, e2, e3) = (e.column(0), e.column(1), e.column(2));
        let deviations = [
            h.x.abs(),
            h.y.abs(),
            e1.y.abs(),
            (e2.x - e3.x).abs(),
            (e2.y + e3.y).abs(),
            (e2.z - e3.z).abs(),
            load.external_force().norm() / load.weight(),
        ];
        let asymmetry = deviations.iter().fold(T::zero(), |m, &d| m.max(d));
        let symmetric = asymmetry <= tolerance;
        if !symmetric {
            return Err(StaticsError::NotPlanar {
                asymmetry: to_f64(asymmetry),
                tolerance: to_f64(tolerance),
            });
        }
        Ok(Self::new(PlanarSpec {
            i1x: e1.x,
            i1z: e1.z,
            i2x: e2.x,
            i2z: e2.z,
            weight: load.weight(),
        })?)
    }

    /// The paper's Table 1 configuration: crane at rest (`θ2y = 45°`, `θ2z = 0`, `β1 = 0`),
    /// payload plumb `l = 1.2 m` below D, `m = 25 kg`, `g = 9.8 m/s²`.
    ///
    /// # Example
    /// ```
    /// let p = ttas::statics::Planar::<f64>::paper();
    /// assert!((p.i1() - nalgebra::Vector2::new(5.0 / 13.0, 12.0 / 13.0)).norm() < 1e-12);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        let k = Crane::<T>::paper().kinematics(&ShipMotion::at_rest());
        let p = k.jib_head.position - Vector3::z() * lit::<T>(1.2);
        // F − P = (0.5, 0, 1.2) m and N − P ≈ (−0.53, −0.99, 0.67) m: both norms > 1 m, so the
        // normalisations are finite.
        let e1 = (k.exits[0].position - p).normalize();
        let e2 = (k.exits[1].position - p).normalize();
        Self {
            i1x: e1.x,
            i1z: e1.z,
            i2x: e2.x,
            i2z: e2.z,
            weight: lit::<T>(25.0 * 9.8),
        }
    }

    /// Its named values: `Planar::new(p.spec())` rebuilds `p`.
    ///
    /// # Example
    /// See [`PlanarSpec`].
    #[must_use]
    pub fn spec(&self) -> PlanarSpec<T> {
        PlanarSpec {
            i1x: self.i1x,
            i1z: self.i1z,
            i2x: self.i2x,
            i2z: self.i2z,
            weight: self.weight,
        }
    }

    /// `(i1x, i1z)`.
    #[must_use]
    pub fn i1(&self) -> nalgebra::Vector2<T> {
        nalgebra::Vector2::new(self.i1x, self.i1z)
    }
    /// `(i2x, i2z)` (equal to `(i3x, i3z)`).
    #[must_use]
    pub fn i2(&self) -> nalgebra::Vector2<T> {
        nalgebra::Vector2::new(self.i2x, self.i2z)
    }
    /// Weight `m g` \[N\].
    #[must_use]
    pub fn weight(&self) -> T {
        self.weight
    }

    /// `T2 = T3 = −T1 i1x / (2 i2x)` \[N\] (Eq. 37).
    ///
    /// `T1` is taken within `±`[`MAX_FORCE`](super::MAX_FORCE) (1e12 N, the crate's force
    /// range): a larger `|T1|` gives the value at the bound, so every finite `T1` gives a
    /// finite result (as for [`Planar::hoist`] and [`Planar::tensions`]). NaN propagates.
    ///
    /// # Example
    /// ```
    /// let p = ttas::statics::Planar::<f64>::paper();
    /// assert!((p.t2(100.0) - 47.39).abs() < 0.01);
    /// assert_eq!(p.t2(f64::MAX), p.t2(1e12));
    /// ```
    #[must_use]
    pub fn t2(&self, t1: T) -> T {
        -clamp_force(t1) * self.i1x / (lit::<T>(2.0) * self.i2x)
    }

    /// Hoist tension `F_Rz = m g + T1 (i1x i2z − i2x i1z) / i2x` \[N\] (Eq. 38), `T1` within
    /// `±`[`MAX_FORCE`](super::MAX_FORCE) as for [`Planar::t2`].
    ///
    /// # Example
    /// ```
    /// let p = ttas::statics::Planar::<f64>::paper();
    /// assert!((p.hoist(0.0) - 245.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn hoist(&self, t1: T) -> T {
        self.weight + clamp_force(t1) * (self.i1x * self.i2z - self.i2x * self.i1z) / self.i2x
    }

    /// `κ = i1z − i1x i2z / i2x`: the hoist tension lost per newton of `T1`.
    ///
    /// # Example
    /// ```
    /// let p = ttas::statics::Planar::<f64>::paper();
    /// assert!((p.coefficient() - 1.409).abs() < 1e-3);
    /// ```
    #[must_use]
    pub fn coefficient(&self) -> T {
        self.i1z - self.i1x * self.i2z / self.i2x
    }

    /// The largest `T1` with `F_Rz ≥ 0`: `m g / κ` (Eq. 40), or `None` if `κ ≤ 0` (pulling
    /// tagline I never slackens the hoist) or `m g / κ` is not finite in `T`.
    ///
    /// # Example
    /// ```
    /// let p = ttas::statics::Planar::<f64>::paper();
    /// assert!((p.t1_max().unwrap() - 245.0 / p.coefficient()).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn t1_max(&self) -> Option<T> {
        let k = self.coefficient();
        let t1 = self.weight / k;
        // `None` also when κ is so small that `m g / κ` overflows (no finite bound).
        if k > T::zero() && t1.is_finite() {
            Some(t1)
        } else {
            None
        }
    }

    /// Tagline tensions `(T1, T2, T2)` \[N\], `T1` within `±`[`MAX_FORCE`](super::MAX_FORCE)
    /// as for [`Planar::t2`].
    ///
    /// # Example
    /// ```
    /// let p = ttas::statics::Planar::<f64>::paper();
    /// let t = p.tensions(10.0);
    /// assert_eq!(t.y, t.z);
    /// ```
    #[must_use]
    pub fn tensions(&self, t1: T) -> Vector3<T> {
        let t1 = clamp_force(t1);
        let t2 = self.t2(t1);
        Vector3::new(t1, t2, t2)
    }
}

/// `t1` within `±MAX_FORCE` (NaN unchanged).
fn clamp_force<T: Scalar>(t1: T) -> T {
    let hi = lit::<T>(super::MAX_FORCE);
    if t1 > hi {
        hi
    } else if t1 < -hi {
        -hi
    } else {
        t1
    }
}

/// `serde` (feature `serde`): `{i1x, i1z, i2x, i2z, weight}`, validated by [`Planar::new`];
/// missing fields take [`Planar::paper`].
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::Planar;
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Planar",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        i1x: T,
        i1z: T,
        i2x: T,
        i2z: T,
        weight: T,
    }

    impl<T: Scalar> From<&Planar<T>> for Repr<T> {
        fn from(p: &Planar<T>) -> Self {
            Self {
                i1x: p.i1x,
                i1z: p.i1z,
                i2x: p.i2x,
                i2z: p.i2z,
                weight: p.weight,
            }
        }
    }

    impl<T: Scalar> Default for Repr<T> {
        fn default() -> Self {
            Self::from(&Planar::paper())
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<Planar<T>, ParamError> {
            Planar::new(super::PlanarSpec {
                i1x: self.i1x,
                i1z: self.i1z,
                i2x: self.i2x,
                i2z: self.i2z,
                weight: self.weight,
            })
        }
    }

    crate::serde_impls::via_repr!(Planar, Repr);
}
