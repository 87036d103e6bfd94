//! The rigid-body payload: a load of mass `m` and inertia tensor `I` (about its centre of mass,
//! body axes) hung by its hook point from the hoist rope and pulled by three taglines at three
//! body points; a second [`PayloadModel`](super::PayloadModel) beside the point mass, so the
//! load can yaw, tilt and swing about its hook.
//!
//! The state, the equations (Newton–Euler, the rope's constraint force or elastic pull, the
//! quaternion kinematics), their stabilisation, the outputs and the sources are documented on
//! [`RigidBody`] (this module is private; its items are re-exported by [`crate::swing`]).

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3};

use crate::crane::{CraneKinematics, CraneView};
use crate::frames::PointMotion;
use crate::payload::Payload;
use crate::scalar::{lit, to_f64, Scalar};
use crate::statics::{margin_while_swinging, TensionBounds};
use crate::tagline::{tagline, KinematicsError, LineState, MIN_LINE_LENGTH};
use crate::validate::{check, ParamError};
#[cfg(feature = "std")]
use crate::wind::WindLoad;

use super::hoist::HoistProfile;
use super::payload_model::{LawForces, PayloadModel, Pose, PoseAcceleration};
use super::{SwingError, SwingOutput, SwingState};

/// The rigid body's state `[r, v, q (w, x, y, z), ω (body)]` (see [`RigidBody`]).
pub type RigidState<T> = SVector<T, 13>;

/// Largest accepted principal moment of inertia \[kg m²\]: the heaviest payload
/// ([`crate::payload::MAX_MASS`]) at the longest rope length, `1e9 · 1e3²`.
pub const MAX_INERTIA: f64 = 1e15;
/// Largest accepted ratio of the largest to the smallest principal moment: beyond it the
/// rotation about the smallest axis is too stiff to integrate alongside the others.
pub const MAX_INERTIA_RATIO: f64 = 1e9;
/// Largest accepted distance of a body point from the centre of mass, per coordinate \[m\].
pub const MAX_BODY_POINT: f64 = 1e3;

/// The inertia tensor about the centre of mass in body axes \[kg m²\]: symmetric, positive
/// definite, its principal moments obeying the triangle inequality (`I_a + I_b ≥ I_c`; a body
/// of real mass has it), valid by construction.
///
/// # Example
/// ```
/// use ttas::swing::Inertia;
/// let crate_box = Inertia::<f64>::solid_box(25.0, [1.2, 0.8, 0.6])?;
/// assert!((crate_box.matrix()[(2, 2)] - 25.0 * (1.44 + 0.64) / 12.0).abs() < 1e-12);
/// assert!(Inertia::<f64>::from_principal([1.0, 1.0, 3.0]).is_err()); // 1 + 1 < 3
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia<T: Scalar> {
    matrix: Matrix3<T>,
    inverse: Matrix3<T>,
    /// Every off-diagonal entry of `matrix` and `inverse` exactly zero (the principal axes
    /// along the body axes): the products are then three multiplications, not nine and six
    /// additions of exact zeros (the same numbers).
    diagonal: bool,
}

/// Field names of the off-diagonal pairs, for the symmetry error.
const OFF_DIAGONAL: [(usize, usize, &str, &str); 3] = [
    (0, 1, "inertia_xy", "inertia_yx"),
    (0, 2, "inertia_xz", "inertia_zx"),
    (1, 2, "inertia_yz", "inertia_zy"),
];

impl<T: Scalar> Inertia<T> {
    /// The tensor `matrix` \[kg m²\] (body axes, about the centre of mass).
    ///
    /// Symmetric to `1e-9` of its largest entry (it is then symmetrised exactly); its
    /// principal moments `λ1 ≤ λ2 ≤ λ3` (computed in `f64`) positive, `λ3 ≤` [`MAX_INERTIA`],
    /// `λ3/λ1 ≤` [`MAX_INERTIA_RATIO`] and `λ3 ≤ (λ1 + λ2)(1 + 1e-9)` (the triangle inequality,
    /// with room for rounding: a thin plate has `λ3 = λ1 + λ2`).
    ///
    /// A tensor with a zero principal moment (a point, a thin rod) is refused rather than
    /// having that rotation frozen: with the hook or an attachment off the axis the moment about
    /// it would need an infinite angular acceleration. A point-like load is
    /// [`PointMass`](super::PointMass), or a small positive inertia with every point at the
    /// centre of mass (where the rotation decouples).
    ///
    /// # Errors
    /// [`ParamError`] naming `inertia` (an entry not finite: `NotFinite`; the smallest moment
    /// not positive: `NotPositive`; above the range: `OutOfRange`; the ratio too large:
    /// `NotAbove` with the smallest moment and its bound), `inertia_xy` … (`Inconsistent`: not
    /// symmetric) or `inertia_largest_moment` (`Inconsistent` with `inertia_sum_of_others`:
    /// the triangle inequality).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Matrix3;
    /// use ttas::{swing::Inertia, ParamError};
    /// let m = Matrix3::new(2.0, 0.1, 0.0, 0.1, 2.0, 0.0, 0.0, 0.0, 3.0_f64);
    /// assert_eq!(Inertia::new(m)?.matrix(), m);
    /// let skew = Matrix3::new(2.0, 0.1, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0_f64);
    /// assert!(matches!(Inertia::new(skew), Err(ParamError::Inconsistent { field: "inertia_xy", .. })));
    /// assert!(matches!(Inertia::new(Matrix3::<f64>::zeros()),
    ///                  Err(ParamError::NotPositive { field: "inertia", .. })));
    /// # Ok::<(), ParamError>(())
    /// ```
    pub fn new(matrix: Matrix3<T>) -> Result<Self, ParamError> {
        for x in matrix.iter() {
            check::finite("inertia", *x)?;
        }
        let m64: Matrix3<f64> = matrix.map(to_f64);
        let largest = m64.amax();
        for (i, j, a, b) in OFF_DIAGONAL {
            let (x, y) = (m64[(i, j)], m64[(j, i)]);
            if (x - y).abs() > 1e-9 * largest {
                return Err(ParamError::Inconsistent {
                    field: a,
                    value: x,
                    other: b,
                    other_value: y,
                });
            }
        }
        let sym64 = (m64 + m64.transpose()) * 0.5;
        // Bounded iterations (a 3 × 3 converges in a few): no input can hang the constructor.
        let l = sym64
            .try_symmetric_eigen(f64::EPSILON, 1000)
            .map(|e| e.eigenvalues)
            .ok_or(ParamError::NotFinite {
                field: "inertia",
                value: f64::NAN,
            })?;
        let l1 = l.min();
        let l3 = l.max();
        let l2 = l.sum() - l1 - l3;
        let positive = l1 > 0.0; // false for NaN
        if !positive {
            return Err(ParamError::NotPositive {
                field: "inertia",
                value: l1,
            });
        }
        if l3 > MAX_INERTIA {
            return Err(ParamError::OutOfRange {
                field: "inertia",
                value: l3,
                min: 0.0,
                max: MAX_INERTIA,
            });
        }
        if l3 > l1 * MAX_INERTIA_RATIO {
            return Err(ParamError::NotAbove {
                field: "inertia",
                value: l1,
                min: l3 / MAX_INERTIA_RATIO,
            });
        }
        if l3 > (l1 + l2) * (1.0 + 1e-9) {
            return Err(ParamError::Inconsistent {
                field: "inertia_largest_moment",
                value: l3,
                other: "inertia_sum_of_others",
                other_value: l1 + l2,
            });
        }
        let inv64 = sym64.try_inverse().ok_or(ParamError::NotPositive {
            field: "inertia",
            value: l1,
        })?;
        let matrix = (matrix + matrix.transpose()) * lit::<T>(0.5);
        let inverse = inv64.map(lit::<T>);
        for x in inverse.iter() {
            // Representable in f64 but not in T (f32 with moments near its range).
            check::finite("inertia", *x)?;
        }
        let off_zero = |m: &Matrix3<T>| {
            OFF_DIAGONAL
                .iter()
                .all(|&(i, j, _, _)| m[(i, j)] == T::zero() && m[(j, i)] == T::zero())
        };
        let diagonal = off_zero(&matrix) && off_zero(&inverse);
        Ok(Self {
            matrix,
            inverse,
            diagonal,
        })
    }

    /// `I v` (the diagonal's three products when the tensor is diagonal: the same value, the
    /// dropped terms being exact zeros).
    #[inline(always)]
    fn apply(&self, v: &Vector3<T>) -> Vector3<T> {
        if self.diagonal {
            let m = &self.matrix;
            Vector3::new(m[(0, 0)] * v.x, m[(1, 1)] * v.y, m[(2, 2)] * v.z)
        } else {
            self.matrix * v
        }
    }

    /// `I⁻¹ v` (as [`Inertia::apply`]).
    #[inline(always)]
    fn apply_inverse(&self, v: &Vector3<T>) -> Vector3<T> {
        if self.diagonal {
            let m = &self.inverse;
            Vector3::new(m[(0, 0)] * v.x, m[(1, 1)] * v.y, m[(2, 2)] * v.z)
        } else {
            self.inverse * v
        }
    }

    /// A tensor with principal moments `moments` \[kg m²\] along the body axes (diagonal).
    ///
    /// # Errors
    /// As [`Inertia::new`].
    ///
    /// # Example
    /// ```
    /// let i = ttas::swing::Inertia::<f64>::from_principal([1.0, 2.0, 2.5])?;
    /// assert_eq!(i.matrix()[(1, 1)], 2.0);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn from_principal(moments: [T; 3]) -> Result<Self, ParamError> {
        Self::new(Matrix3::from_diagonal(&Vector3::from(moments)))
    }

    /// A tensor with principal moments `moments` \[kg m²\] about the principal axes rotated
    /// by `axes` from the body axes: `I = R diag(moments) Rᵀ`.
    ///
    /// # Errors
    /// As [`Inertia::new`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3_f64);
    /// let i = ttas::swing::Inertia::from_principal_axes([1.0, 2.0, 2.5], &yawed)?;
    /// assert!(i.matrix()[(0, 1)] != 0.0 && (i.matrix().trace() - 5.5).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn from_principal_axes(
        moments: [T; 3],
        axes: &UnitQuaternion<T>,
    ) -> Result<Self, ParamError> {
        let r = axes.to_rotation_matrix().into_inner();
        Self::new(r * Matrix3::from_diagonal(&Vector3::from(moments)) * r.transpose())
    }

    /// A homogeneous solid box of mass `mass` \[kg\] and side lengths `sides = [a, b, c]` \[m\]
    /// along the body x, y, z axes, centred on the centre of mass:
    /// `I = m/12 · diag(b² + c², a² + c², a² + b²)` (J. L. Meriam, L. G. Kraige, *Engineering
    /// Mechanics: Dynamics*, Wiley, the table of properties of homogeneous solids: rectangular
    /// parallelepiped).
    ///
    /// # Errors
    /// [`ParamError`] naming `mass` or `sides` (not finite or not positive), or as
    /// [`Inertia::new`].
    ///
    /// # Example
    /// See [`Inertia`].
    pub fn solid_box(mass: T, sides: [T; 3]) -> Result<Self, ParamError> {
        let m = check::positive("mass", mass)?;
        for s in sides {
            check::positive("sides", s)?;
        }
        let [a, b, c] = sides.map(|s| s * s);
        let k = m / lit::<T>(12.0);
        Self::from_principal([k * (b + c), k * (a + c), k * (a + b)])
    }

    /// A homogeneous solid cylinder of mass `mass` \[kg\], radius `radius` and height `height`
    /// \[m\], its axis along the body z axis, centred on the centre of mass:
    /// `I_z = m r²/2`, `I_x = I_y = m (3r² + h²)/12` (Meriam & Kraige, as
    /// [`Inertia::solid_box`]: circular cylinder).
    ///
    /// # Errors
    /// [`ParamError`] naming `mass`, `radius` or `height`, or as [`Inertia::new`].
    ///
    /// # Example
    /// ```
    /// let i = ttas::swing::Inertia::<f64>::solid_cylinder(10.0, 0.5, 2.0)?;
    /// assert!((i.matrix()[(2, 2)] - 1.25).abs() < 1e-12);
    /// assert!((i.matrix()[(0, 0)] - 10.0 * (0.75 + 4.0) / 12.0).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn solid_cylinder(mass: T, radius: T, height: T) -> Result<Self, ParamError> {
        let m = check::positive("mass", mass)?;
        let r2 = check::positive("radius", radius)? * radius;
        let h2 = check::positive("height", height)? * height;
        let side = m * (lit::<T>(3.0) * r2 + h2) / lit::<T>(12.0);
        Self::from_principal([side, side, m * r2 * lit::<T>(0.5)])
    }

    /// The tensor \[kg m²\] (example: [`Inertia::new`]).
    #[must_use]
    pub fn matrix(&self) -> Matrix3<T> {
        self.matrix
    }

    /// Its inverse \[1/(kg m²)\] (computed once, in `f64`).
    ///
    /// # Example
    /// ```
    /// let i = ttas::swing::Inertia::<f64>::from_principal([1.0, 2.0, 2.5])?;
    /// assert!((i.inverse() * i.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-15);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn inverse(&self) -> Matrix3<T> {
        self.inverse
    }
}

/// Field names of the attachment points' coordinates.
const ATTACHMENT_FIELDS: [[&str; 3]; 3] = [
    ["attachment_1.x", "attachment_1.y", "attachment_1.z"],
    ["attachment_2.x", "attachment_2.y", "attachment_2.z"],
    ["attachment_3.x", "attachment_3.y", "attachment_3.z"],
];

fn body_point<T: Scalar>(
    names: [&'static str; 3],
    p: Vector3<T>,
) -> Result<Vector3<T>, ParamError> {
    for (name, x) in names.into_iter().zip(p.iter()) {
        check::magnitude(name, *x, MAX_BODY_POINT)?;
    }
    Ok(p)
}

/// The rigid load's parameters: mass, gravity and external force ([`Payload`]), the
/// [`Inertia`] about the centre of mass, the hook point and the three tagline attachment
/// points in body coordinates relative to the centre of mass \[m\]; valid by construction
/// (builder from [`RigidLoad::new`], every point at the centre of mass).
///
/// Coincident points are allowed (several lines on one padeye, or every point at the centre
/// of mass).
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::{payload::Payload, swing::{Inertia, RigidLoad}, ParamError};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [1.2, 0.8, 0.6])?)
///     .with_hook(Vector3::new(0.0, 0.0, 0.3))?
///     .with_attachments([Vector3::new(0.6, 0.0, 0.0), Vector3::new(-0.6, -0.4, 0.0),
///                        Vector3::new(-0.6, 0.4, 0.0)])?;
/// assert_eq!(load.hook().z, 0.3);
/// assert!(matches!(load.with_hook(Vector3::new(f64::NAN, 0.0, 0.0)),
///                  Err(ParamError::NotFinite { field: "hook.x", .. })));
/// # Ok::<(), ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidLoad<T: Scalar> {
    payload: Payload<T>,
    inertia: Inertia<T>,
    hook: Vector3<T>,
    attachments: [Vector3<T>; 3],
}

impl<T: Scalar> RigidLoad<T> {
    /// The load `payload` (mass, gravity, external force at the centre of mass) with inertia
    /// `inertia`, its hook and attachments at the centre of mass.
    ///
    /// # Example
    /// See [`RigidLoad`].
    #[must_use]
    pub fn new(payload: Payload<T>, inertia: Inertia<T>) -> Self {
        Self {
            payload,
            inertia,
            hook: Vector3::zeros(),
            attachments: [Vector3::zeros(); 3],
        }
    }

    /// With the hook point at `hook` (body coordinates from the centre of mass \[m\], each within
    /// ±[`MAX_BODY_POINT`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `hook.x`, `hook.y` or `hook.z`.
    ///
    /// # Example
    /// See [`RigidLoad`].
    pub fn with_hook(mut self, hook: Vector3<T>) -> Result<Self, ParamError> {
        self.hook = body_point(["hook.x", "hook.y", "hook.z"], hook)?;
        Ok(self)
    }

    /// With the attachment points of taglines 1, 2, 3 at `points` (body coordinates from the
    /// centre of mass \[m\], each within ±[`MAX_BODY_POINT`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `attachment_1.x` … `attachment_3.z`.
    ///
    /// # Example
    /// See [`RigidLoad`].
    pub fn with_attachments(mut self, points: [Vector3<T>; 3]) -> Result<Self, ParamError> {
        for (k, p) in points.iter().enumerate() {
            body_point(ATTACHMENT_FIELDS[k], *p)?;
        }
        self.attachments = points;
        Ok(self)
    }

    /// Mass, gravity and external force (example: [`RigidLoad::inertia`]).
    #[must_use]
    pub fn payload(&self) -> &Payload<T> {
        &self.payload
    }

    /// The inertia tensor about the centre of mass.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::{Inertia, RigidLoad}};
    /// let i = Inertia::<f64>::from_principal([1.0, 1.0, 1.5])?;
    /// let load = RigidLoad::new(Payload::paper(), i);
    /// assert_eq!((load.inertia(), load.payload().mass()), (&i, 25.0));
    /// assert_eq!(load.attachments()[2], nalgebra::Vector3::zeros());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn inertia(&self) -> &Inertia<T> {
        &self.inertia
    }

    /// The hook point (body coordinates from the centre of mass, example: [`RigidLoad`]).
    #[must_use]
    pub fn hook(&self) -> Vector3<T> {
        self.hook
    }

    /// The attachment points of taglines 1–3 (example: [`RigidLoad::inertia`]).
    #[must_use]
    pub fn attachments(&self) -> [Vector3<T>; 3] {
        self.attachments
    }
}

/// `wrapped + 2πk` nearest to `previous` (an unwrapped angle): unwraps a sampled angle, such
/// as [`Pose::yaw`], along a run. Correct while the angle moves less than π between samples.
/// A non-finite `previous` returns `wrapped`.
///
/// # Example
/// ```
/// use core::f64::consts::PI;
/// let a = ttas::swing::unwrap_angle(3.0, -3.0); // crossed +π: 2π − 3
/// assert!((a - (2.0 * PI - 3.0)).abs() < 1e-15);
/// assert_eq!(ttas::swing::unwrap_angle(0.0, 0.5), 0.5);
/// ```
#[must_use]
pub fn unwrap_angle<T: Scalar>(previous: T, wrapped: T) -> T {
    if !previous.is_finite() || !wrapped.is_finite() {
        return wrapped;
    }
    let two_pi = T::two_pi();
    let turns = ((previous - wrapped) / two_pi).round();
    wrapped + turns * two_pi
}

/// Largest accepted axial rigidity `EA` of an elastic hoist rope \[N\] (a 200 mm steel wire rope
/// is near 5e9 N).
pub const MAX_AXIAL_RIGIDITY: f64 = 1e12;
/// Largest accepted damping coefficient of an elastic hoist rope \[N s/m\].
pub const MAX_ROPE_DAMPING: f64 = 1e12;

/// An elastic hoist rope: axial rigidity `EA` \[N\] and a dashpot `c` \[N s/m\] in parallel
/// (Kelvin–Voigt). Paid out to the unstretched length `l(t)` (the [`HoistProfile`]), it pulls
/// the hook with
///
/// ```text
/// s = |H − D| − l                       stretch
/// ṡ = n·(Ḣ − Ḋ) − l̇                     stretch rate
/// p = (EA/l) s + c ṡ   (s > 0),  (EA/l) s  (s ≤ 0)      the pull
/// F_R = max(p, 0)                        a rope never pushes
/// ```
///
/// `p` is the function whose zeros are the rope's events: falling through zero the rope goes
/// slack (with damping, before the stretch is gone: the dashpot cannot push either), rising
/// through zero it snaps taut again ([`RigidBody::rope_force`]).
///
/// # Example
/// ```
/// let rope = ttas::swing::ElasticRope::new(1e7_f64, 500.0)?;
/// assert!((rope.pull(1.0, 0.0, 1.001, 0.0) - 1e4).abs() < 1e-6);
/// assert!((rope.pull(1.0, 0.0, 1.001, 0.1) - (1e4 + 50.0)).abs() < 1e-6);
/// assert!((rope.pull(1.0, 0.0, 0.999, 2.0) + 1e4).abs() < 1e-6); // slack: no dashpot
/// assert!(ttas::swing::ElasticRope::new(0.0_f64, 1.0).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticRope<T: Scalar> {
    axial_rigidity: T,
    damping: T,
}

impl<T: Scalar> ElasticRope<T> {
    /// Axial rigidity `EA` \[N\] in `(0, 1e12]` and damping `c` \[N s/m\] in `[0, 1e12]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `axial_rigidity` or `damping`.
    ///
    /// # Example
    /// See [`ElasticRope`].
    pub fn new(axial_rigidity: T, damping: T) -> Result<Self, ParamError> {
        check::positive("axial_rigidity", axial_rigidity)?;
        Ok(Self {
            axial_rigidity: check::in_range(
                "axial_rigidity",
                axial_rigidity,
                0.0,
                MAX_AXIAL_RIGIDITY,
            )?,
            damping: check::in_range("damping", damping, 0.0, MAX_ROPE_DAMPING)?,
        })
    }

    /// `EA` \[N\] (example: [`ElasticRope`]).
    #[must_use]
    pub fn axial_rigidity(&self) -> T {
        self.axial_rigidity
    }

    /// `c` \[N s/m\] (example: [`ElasticRope`]).
    #[must_use]
    pub fn damping(&self) -> T {
        self.damping
    }

    /// The pull `p` \[N\] for the unstretched length `l` and its rate `l_dot`, the distance
    /// `rho = |H − D|` and its rate `rho_dot` (see [`ElasticRope`]; the tension is `max(p, 0)`).
    #[must_use]
    pub fn pull(&self, l: T, l_dot: T, rho: T, rho_dot: T) -> T {
        let stretch = rho - l;
        let spring = self.axial_rigidity / l * stretch;
        if stretch > T::zero() {
            spring + self.damping * (rho_dot - l_dot)
        } else {
            spring
        }
    }
}

/// The hoist rope of a [`RigidBody`]: inextensible (a constraint, the default) or elastic.
///
/// # Example
/// ```
/// use ttas::{payload::Payload, swing::*};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
/// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
/// assert_eq!(b.hoist_rope(), HoistRope::Inextensible);
/// let elastic = HoistRope::Elastic(ElasticRope::new(1e7, 100.0)?);
/// assert_eq!(b.with_hoist_rope(elastic).hoist_rope(), elastic);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HoistRope<T: Scalar> {
    /// `|H − D| = l(t)` held by the constraint force (Baumgarte-stabilised).
    Inextensible,
    /// An elastic rope paid out to `l(t)`.
    Elastic(ElasticRope<T>),
}

/// The elastic rope's state and the functions its events watch (see
/// [`RigidBody::rope_force`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RopeForce<T: Scalar> {
    /// Stretch `s = |H − D| − l` \[m\] (the constraint's drift for an inextensible rope).
    pub stretch: T,
    /// Its rate `ṡ` \[m/s\].
    pub stretch_rate: T,
    /// The pull `p` \[N\] (the constraint force for an inextensible rope): slack where it
    /// falls through zero, re-tensioned where it rises through zero.
    pub pull: T,
    /// Its rate `ṗ` \[N/s\] along the motion (elastic rope; zero for an inextensible one): a
    /// snap's peak tension is where it falls through zero with `p > 0`.
    pub pull_rate: T,
    /// The tension `max(p, 0)` \[N\].
    pub tension: T,
}

/// The rigid-body payload on its hoist rope: [`RigidLoad`], the hoist profile, the rope
/// ([`HoistRope`]) and the stabilisation rates.
///
/// # State
///
/// `y = [r − D, v − Ḋ, q, ω]` (13 components, [`RigidState`]): the centre of mass `r` and its
/// velocity `v` relative to the jib head `D` (inertial axes, `y[0..3]`, `y[3..6]`; so the
/// state alone fixes the rope, as the point mass's angles do, and neither the ship's
/// translation nor an absolute position is formed on the hot path), the attitude as a unit quaternion
/// `q = (w, x, y, z)` (scalar first, `y[6..10]`; the active rotation `R(q)` maps body to inertial
/// coordinates, nalgebra's `Quaternion::new(w, x, y, z)`), and the body angular velocity `ω`
/// (body coordinates, `y[10..13]`). The body points — hook `h`, tagline attachments `a_i` — are
/// given in body coordinates relative to the centre of mass ([`RigidLoad`]).
///
/// # Equations (Newton–Euler with the rope as a constraint force)
///
/// ```text
/// H = r + R h                 the hook; the rope runs from the jib head D to H
/// A_i = r + R a_i             the attachments; tagline i pulls F_i = T_i (Q_i − A_i)/|Q_i − A_i|
/// e = H − D,  n = e/|e|       the rope pulls the hook with −F_R n
/// F = Σ F_i + f_ext − m g z0 + F_w   applied force;  τ = Σ Rᵀ((R a_i) × F_i) + M_w   moment (body)
///
/// m v̇        = F − F_R n                                      Newton (state: v̇ − D̈)
/// I ω̇ + ω × Iω = τ − F_R (h × Rᵀn)                            Euler (gyroscopic term ω × Iω)
/// q̇          = ½ q ⊗ (0, ω) + λ_q (1 − |q|²) q                quaternion kinematics
/// ```
///
/// The rope is inextensible: `|H − D| = l(t)` ([`HoistProfile`]). With `g = (e·e − l²)/2`, the
/// accelerations are affine in `F_R`, so the twice-differentiated constraint
/// `g̈ + 2α ġ + α² g = 0` (Baumgarte stabilisation, critically damped at rate `α`) is one scalar
/// linear equation for `F_R`:
///
/// ```text
/// Ḣ = v + ω_w × (R h),   ë = Ḧ − D̈,   Ḧ = v̇ + R(ω̇ × h) + ω_w × (ω_w × R h)   (ω_w = R ω)
/// ġ = e·ė − l l̇,         g̈ = ė·ė + e·ë − l̇² − l l̈
/// c = h × Rᵀn,           μ = 1/m + c·I⁻¹c                     (the hook's inverse mass along n)
/// F_R = (e·(Ḧ₀ − D̈) + ė·ė − l̇² − l l̈ + 2α ġ + α² g) / (|e| μ)
/// ```
///
/// where `Ḧ₀` is the hook's acceleration without the rope (`F_R = 0`). `μ ≥ 1/m > 0`, so the
/// equation is never singular; with the hook at the centre of mass (`h = 0`) it is the point
/// mass's `F_R` (module docs of [`crate::swing`]). In KaTeX:
///
/// $$m\dot{\mathbf v} = \mathbf F - F_R\thinspace\mathbf n,\qquad
/// \mathbf I\dot{\boldsymbol\omega} + \boldsymbol\omega\times\mathbf I\boldsymbol\omega =
/// \boldsymbol\tau - F_R\thinspace\mathbf h\times R^\top\mathbf n,\qquad
/// \dot q = \tfrac12\thinspace q\otimes(0,\boldsymbol\omega) + \lambda_q(1-|q|^2)\thinspace q$$
///
/// **Wind.** With [`RigidBody::with_wind`], `F_w` and `M_w` are the drag's force (inertial)
/// and moment about the centre of mass (body axes) of the [`WindLoad`]: the wind (inertial,
/// ship-independent) at the centre of pressure's height, the relative velocity of the centre
/// of pressure `v + R(ω × c) − w`, quadratic drag per body axis ([`crate::wind`]). Without a
/// wind both are zero (and not evaluated).
///
/// **Constraint drift.** The Baumgarte term brings `g` and `ġ` back to zero at rate
/// `α` ([`RigidBody::with_baumgarte`], default [`RigidBody::DEFAULT_BAUMGARTE`] = 10 s⁻¹, well
/// above the pendulum's ~3 rad/s and well inside the stability of explicit steps: `αh = 0.2`
/// at a 20 ms RK4 step, whose limit is `αh ≈ 2.8`). On the exact constraint manifold it adds nothing, so it changes neither the
/// energy nor the momenta of the exact solution. The initial state should satisfy the
/// constraint ([`RigidBody::state_from_rope`] builds one that does); one that does not is drawn
/// onto it with the same rate.
///
/// **Elastic rope.** With [`HoistRope::Elastic`] the rope is a spring of axial rigidity `EA`
/// and a dashpot `c` paid out to the unstretched length `l(t)`: `F_R = max(p, 0)`,
/// `p = (EA/l) s + c ṡ` while stretched (`s = |H − D| − l > 0`), `(EA/l) s` otherwise
/// ([`ElasticRope`]); there is no constraint and no Baumgarte term. The rope goes slack where
/// `p` falls through zero and snaps taut where it rises through zero; a snap's peak tension is
/// where `ṗ` falls through zero ([`RigidBody::rope_force`] gives `p`, `ṗ` and the stretch, the
/// functions a driver locates these events on). In the closed loop the elastic rope's slack
/// does not end the run: the events see the signed pull `p` (the seam's `F_R` of
/// [`PayloadModel::forces`] and of `derivative_with`), so the slack and the snap are located
/// where it crosses the slack threshold, and each peak where its rate falls through zero; the
/// report counts the slack and snap events and gives the largest snap peak
/// ([`SimReport`](crate::simulation::SimReport): a load dropped onto the rope snaps at the
/// analytic times with the analytic peak tension, `tests/it/rigid_body.rs`).
///
/// **Attitude drift.** The rotation matrix is formed from `q/|q|` (the formula scaled by
/// `2/|q|²`), so the dynamics do not depend on `|q|`; the radial term `λ_q (1 − |q|²) q`
/// ([`RigidBody::QUATERNION_GAIN`] = 1 s⁻¹, [`RigidBody::with_quaternion_gain`]) only changes
/// `|q|`, and pulls it back to 1 at rate `2λ_q`: the integrator's norm error (RK4 does not
/// keep the quadratic invariant `|q|²`) does not accumulate. Measured over 10⁶ RK4 steps of
/// 1 ms of a crate tumbling on its rope: without the term `|q|` drifts linearly (9e-11 after
/// 10⁶ steps); with it `||q| − 1|` stays below 5e-12 (4.2e-12 at most; 2.4e-11 at
/// `λ_q = 10 s⁻¹`, whose own truncation error is larger; 1.3e-12 for a crate yawing smoothly).
/// Every use of `q` normalises it (`R(q/|q|)`, [`RigidBody::pose_of`]), so the attitude itself
/// is unit to rounding. **Renormalisation**: the closed loop's integrator projects the state
/// after each accepted step ([`PayloadModel::project`], here [`RigidBody::normalise`],
/// `q ← q/|q|`), so in a run `||q| − 1|` is a few rounding errors (below 1e-12 over 10⁶ RK4
/// steps, `tests/it/rigid_body.rs`); the radial term keeps a caller's own integration (without
/// the projection) from drifting. `2λ_q h < 2.78` keeps an RK4 step of `h` stable (any step below 1 s).
///
/// # Outputs
///
/// The [`SwingOutput`] of the seam: the centre of mass's motion (`payload`), the rope's angles
/// θ/ψ with the definitions of [`crate::swing`] from the rope vector `H − D` (not from the
/// centre of mass), the hoist tension and state, and every tagline from its attachment point
/// (length, direction, rate, second derivative, tension). The pose and twist are
/// [`PayloadModel::pose`](super::PayloadModel::pose) ([`Pose`]); the load's yaw is
/// [`Pose::yaw`] (the heading of the body x axis in the horizontal plane), unwrapped along a
/// run with [`unwrap_angle`] (`docs/conventions.md`).
///
/// Sources: the Newton–Euler equations with the gyroscopic term and the constraint force of a
/// holonomic constraint, A. A. Shabana, *Dynamics of Multibody Systems*, Cambridge University
/// Press; Baumgarte's stabilisation, J. Baumgarte, "Stabilization
/// of constraints and integrals of motion in dynamical systems", Comput. Methods Appl. Mech.
/// Eng. 1 (1972) 1–16; the quaternion kinematics, J. Diebel, "Representing attitude: Euler
/// angles, unit quaternions, and rotation vectors", Stanford University 2006 (written here for
/// the active body-to-inertial rotation).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use ttas::crane::{Crane, CraneRig};
/// use ttas::payload::Payload;
/// use ttas::ship::ShipMotion;
/// use ttas::swing::{HoistProfile, Inertia, PayloadModel, RigidBody, RigidLoad, RigidState, SwingState};
/// let load = RigidLoad::new(Payload::paper(), Inertia::solid_box(25.0, [0.6, 0.4, 0.3])?)
///     .with_hook(Vector3::new(0.0, 0.0, 0.15))?;
/// let body = RigidBody::new(load, HoistProfile::constant(1.2)?);
/// let rig = CraneRig::new(Crane::<f64>::paper());
/// let ship = ShipMotion::at_rest();
/// let k = rig.kinematics(&ship);
/// let y = body.state_from_rope(0.0, &SwingState::zeros(), &UnitQuaternion::identity(),
///     &Vector3::zeros());
/// // Hanging still: the rope carries the weight and nothing moves.
/// let out = body.output(0.0, &y, &k, &[0.0; 3])?;
/// assert!((out.hoist_tension - 25.0 * 9.8).abs() < 1e-9);
/// let mut dy = RigidState::zeros();
/// body.derivative(0.0, &y, &rig.view::<false>(&ship), &[0.0; 3], &mut dy)?;
/// assert!(dy.norm() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody<T: Scalar> {
    load: RigidLoad<T>,
    /// The wind on the load (`None`: no wind, the equations without drag).
    #[cfg(feature = "std")]
    wind: Option<WindLoad<T>>,
    hoist: HoistProfile<T>,
    rope: HoistRope<T>,
    baumgarte: T,
    quaternion_gain: T,
    /// `1/m`.
    inv_mass: T,
    /// `f_ext/m − g z0`.
    specific_force: Vector3<T>,
}

/// What one evaluation of the equations gives.
#[derive(Debug, Clone, Copy)]
struct Core<T: Scalar> {
    hoist_tension: T,
    /// The events' function: `F_R` for the inextensible rope, the elastic rope's signed pull.
    pull: T,
    applied: [T; 3],
    lines: [LineState<T>; 3],
    resultant: Vector3<T>,
    hoist: [T; 3],
    /// `R(q)`.
    rot: Matrix3<T>,
    /// `H − D` and its rate.
    e: Vector3<T>,
    e_dot: Vector3<T>,
    /// The inertial angular velocity `R ω`.
    omega_w: Vector3<T>,
}

/// The rope's angles and rates from `e = H − D` and `ė`, with the basis used.
#[derive(Debug, Clone, Copy)]
struct Rope<T: Scalar> {
    angles: SwingState<T>,
    rho: T,
    u: Vector3<T>,
    e_theta: Vector3<T>,
    e_psi: Vector3<T>,
    sin_psi: T,
    cos_psi: T,
}

/// Below this `cos ψ` the rope's θ is undefined; its rates use this value instead (outputs
/// only: the dynamics have no such singularity).
const TINY_COS_PSI: f64 = 1e-12;

impl<T: Scalar> Rope<T> {
    /// `u = e/|e| = [sinθ cosψ, −sinψ, −cosθ cosψ]`: `θ = atan2(u_x, −u_z)`,
    /// `ψ = atan2(−u_y, √(u_x² + u_z²))`; `e_θ = [−u_z, 0, u_x]`, `e_ψ = ∂u/∂ψ`;
    /// `θ̇ = ė·e_θ/(ρ cos²ψ)`, `ψ̇ = ė·e_ψ/ρ`.
    fn new(e: &Vector3<T>, e_dot: &Vector3<T>) -> Self {
        let rho = e.norm();
        let u = e / rho;
        let cos_psi = (u.x * u.x + u.z * u.z).sqrt();
        let sin_psi = -u.y;
        let theta = u.x.atan2(-u.z);
        let psi = sin_psi.atan2(cos_psi);
        let c = cos_psi.max(lit(TINY_COS_PSI));
        let (st, ct) = (u.x / c, -u.z / c);
        let e_theta = Vector3::new(-u.z, T::zero(), u.x);
        let e_psi = Vector3::new(-st * sin_psi, -cos_psi, ct * sin_psi);
        let theta_dot = e_dot.dot(&e_theta) / (rho * c * c);
        let psi_dot = e_dot.dot(&e_psi) / rho;
        Self {
            angles: SwingState::new(theta, psi, theta_dot, psi_dot),
            rho,
            u,
            e_theta,
            e_psi,
            sin_psi,
            cos_psi: c,
        }
    }

    /// `(θ̈, ψ̈)` for `ë = Ḧ − D̈`: the point mass's identities with `l → ρ = |e|`,
    /// `l̇ → ρ̇ = u·ė` (kinematic, whatever the forces).
    fn accelerations(&self, e_dot: &Vector3<T>, e_ddot: &Vector3<T>) -> (T, T) {
        let two = lit::<T>(2.0);
        let (theta_dot, psi_dot) = (self.angles[2], self.angles[3]);
        let k = two * self.u.dot(e_dot) / self.rho;
        let (s, c) = (self.sin_psi, self.cos_psi);
        let theta_acc = e_ddot.dot(&self.e_theta) / (self.rho * c * c) - k * theta_dot
            + two * s / c * theta_dot * psi_dot;
        let psi_acc =
            e_ddot.dot(&self.e_psi) / self.rho - k * psi_dot - s * c * theta_dot * theta_dot;
        (theta_acc, psi_acc)
    }
}

impl<T: Scalar> RigidBody<T> {
    /// Default Baumgarte rate `α` \[1/s\] (see [`RigidBody`]).
    pub const DEFAULT_BAUMGARTE: f64 = 10.0;
    /// Largest accepted Baumgarte rate \[1/s\].
    pub const MAX_BAUMGARTE: f64 = 1e4;
    /// The quaternion norm's restoring gain `λ_q` \[1/s\].
    pub const QUATERNION_GAIN: f64 = 1.0;
    /// Largest accepted quaternion gain \[1/s\].
    pub const MAX_QUATERNION_GAIN: f64 = 1e3;

    /// The load `load` on a hoist rope of profile `hoist` (Baumgarte rate
    /// [`RigidBody::DEFAULT_BAUMGARTE`]).
    ///
    /// # Example
    /// See [`RigidBody`].
    #[must_use]
    pub fn new(load: RigidLoad<T>, hoist: HoistProfile<T>) -> Self {
        let payload = load.payload;
        let inv_mass = T::one() / payload.mass();
        Self {
            load,
            #[cfg(feature = "std")]
            wind: None,
            hoist,
            rope: HoistRope::Inextensible,
            baumgarte: lit(Self::DEFAULT_BAUMGARTE),
            quaternion_gain: lit(Self::QUATERNION_GAIN),
            inv_mass,
            specific_force: payload.external_force() * inv_mass - Vector3::z() * payload.gravity(),
        }
    }

    /// With the Baumgarte rate `alpha` \[1/s\] in `[0, `[`MAX_BAUMGARTE`](Self::MAX_BAUMGARTE)`]`
    /// (0: no stabilisation; the constraint then drifts with the integration error).
    ///
    /// # Errors
    /// [`ParamError`] naming `baumgarte`.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// assert_eq!(b.baumgarte(), 10.0);
    /// assert_eq!(b.clone().with_baumgarte(0.0)?.baumgarte(), 0.0);
    /// assert!(b.with_baumgarte(-1.0).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_baumgarte(mut self, alpha: T) -> Result<Self, ParamError> {
        self.baumgarte = check::in_range("baumgarte", alpha, 0.0, Self::MAX_BAUMGARTE)?;
        Ok(self)
    }

    /// The Baumgarte rate \[1/s\] (example: [`RigidBody::with_baumgarte`]).
    #[must_use]
    pub fn baumgarte(&self) -> T {
        self.baumgarte
    }

    /// With the quaternion norm's restoring gain `lambda` \[1/s\] in
    /// `[0, `[`MAX_QUATERNION_GAIN`](Self::MAX_QUATERNION_GAIN)`]` (default
    /// [`QUATERNION_GAIN`](Self::QUATERNION_GAIN); see [`RigidBody`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `quaternion_gain`.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// assert_eq!(b.clone().with_quaternion_gain(2.0)?.quaternion_gain(), 2.0);
    /// assert!(b.with_quaternion_gain(f64::NAN).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_quaternion_gain(mut self, lambda: T) -> Result<Self, ParamError> {
        self.quaternion_gain =
            check::in_range("quaternion_gain", lambda, 0.0, Self::MAX_QUATERNION_GAIN)?;
        Ok(self)
    }

    /// The quaternion gain \[1/s\] (example: [`RigidBody::with_quaternion_gain`]).
    #[must_use]
    pub fn quaternion_gain(&self) -> T {
        self.quaternion_gain
    }

    /// With the wind `wind` on the load: its drag's force and moment about the centre of mass
    /// enter the Newton–Euler equations as applied loads (`F += F_w`, `τ += M_w`, see
    /// [`RigidBody`] and [`WindLoad`]), evaluated at the load's inertial pose and twist and the
    /// inertial wind at the centre of pressure's height. Without it (the default) the equations
    /// are those without drag, bit for bit; so are they wherever the drag is exactly zero (no
    /// drag area, or no relative wind). A calm wind still damps a moving load (still air).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use ttas::{crane::{Crane, CraneRig}, payload::Payload, ship::ShipMotion, swing::*};
    /// use ttas::wind::{DragLoad, MeanWind, Wind, WindLoad, WindProfile};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let mean = MeanWind::new(15.0, 0.0, WindProfile::uniform())?;
    /// let wind = Wind::steady(mean).with_sea_level(-100.0)?;
    /// let drag = DragLoad::new(Vector3::new(0.4, 0.4, 0.4), Vector3::zeros())?;
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?)
    ///     .with_wind(WindLoad::new(wind, drag));
    /// let y = b.state_from_rope(0.0, &SwingState::zeros(), &UnitQuaternion::identity(),
    ///     &Vector3::zeros());
    /// let mut dy = RigidState::zeros();
    /// let view = CraneRig::new(Crane::paper()).view::<false>(&ShipMotion::at_rest());
    /// b.derivative(0.0, &y, &view, &[0.0; 3], &mut dy)?;
    /// let drag_acc = 0.5 * 1.226 * 0.4 * 15.0 * 15.0 / 25.0; // ½ρ C_dA W² / m, downwind
    /// assert!((dy[3] - drag_acc).abs() < 1e-12);
    /// assert!(b.wind().is_some());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[must_use]
    pub fn with_wind(mut self, wind: WindLoad<T>) -> Self {
        self.wind = Some(wind);
        self
    }

    /// The wind on the load, if any (example: [`RigidBody::with_wind`]).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[must_use]
    pub fn wind(&self) -> Option<&WindLoad<T>> {
        self.wind.as_ref()
    }

    /// With the hoist rope `rope` (example: [`HoistRope`]).
    #[must_use]
    pub fn with_hoist_rope(mut self, rope: HoistRope<T>) -> Self {
        self.rope = rope;
        self
    }

    /// The hoist rope (example: [`HoistRope`]).
    #[must_use]
    pub fn hoist_rope(&self) -> HoistRope<T> {
        self.rope
    }

    /// The rope's stretch, pull and their rates at `(t, y)` for the crane `view` (with rates)
    /// and the tagline tensions: the event functions of an elastic rope (slack: `pull` falling
    /// through zero; snap: rising through zero; a snap's peak: `pull_rate` falling through
    /// zero while `pull > 0`).
    ///
    /// # Errors
    /// As [`RigidBody::evaluate`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use ttas::{crane::{Crane, CraneRig}, payload::Payload, ship::ShipMotion, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let rope = HoistRope::Elastic(ElasticRope::new(1e6, 0.0)?);
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?).with_hoist_rope(rope);
    /// let mut y = b.state_from_rope(0.0, &SwingState::zeros(), &UnitQuaternion::identity(),
    ///     &Vector3::zeros());
    /// y[2] -= 1e-3; // 1 mm of stretch, falling at 0.1 m/s
    /// y[5] = -0.1;
    /// let view = CraneRig::new(Crane::paper()).view::<true>(&ShipMotion::at_rest());
    /// let f = b.rope_force(0.0, &y, &view, &[0.0; 3])?;
    /// assert!((f.stretch - 1e-3).abs() < 1e-12 && (f.tension - 1e6 / 1.2 * 1e-3).abs() < 1e-6);
    /// assert!((f.pull_rate - 1e6 / 1.2 * 0.1).abs() < 1e-6);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn rope_force(
        &self,
        t: T,
        y: &RigidState<T>,
        view: &CraneView<T>,
        tensions: &[T; 3],
    ) -> Result<RopeForce<T>, SwingError> {
        let mut dy = RigidState::zeros();
        let c = self.core::<false, _>(t, y, view, |_, _, _, _| *tensions, &mut dy)?;
        let [l, l_dot, l_dd] = c.hoist;
        let rho = c.e.norm();
        let n = c.e / rho;
        let rho_dot = n.dot(&c.e_dot);
        let (pull, pull_rate) = match self.rope {
            HoistRope::Inextensible => (c.hoist_tension, T::zero()),
            HoistRope::Elastic(rope) => {
                // ë = Ḧ − D̈ from the derivative: v̇ − D̈ is the state's, plus the rotation's.
                let h_w = c.rot * self.load.hook;
                let alpha_w = c.rot * Vector3::new(dy[10], dy[11], dy[12]);
                let e_dd = Vector3::new(dy[3], dy[4], dy[5])
                    + alpha_w.cross(&h_w)
                    + c.omega_w.cross(&c.omega_w.cross(&h_w));
                let rho_dd = (c.e_dot.norm_squared() + c.e.dot(&e_dd) - rho_dot * rho_dot) / rho;
                let k = rope.axial_rigidity / l;
                let stretch = rho - l;
                let spring_rate = k * (rho_dot - l_dot) - k * l_dot / l * stretch;
                let rate = if stretch > T::zero() {
                    spring_rate + rope.damping * (rho_dd - l_dd)
                } else {
                    spring_rate
                };
                (rope.pull(l, l_dot, rho, rho_dot), rate)
            }
        };
        Ok(RopeForce {
            stretch: rho - l,
            stretch_rate: rho_dot - l_dot,
            pull,
            pull_rate,
            tension: c.hoist_tension,
        })
    }

    /// The load's parameters.
    ///
    /// # Example
    /// ```
    /// use ttas::{payload::Payload, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// assert_eq!((b.load(), b.hoist().at(0.0)[0]), (&load, 1.2));
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn load(&self) -> &RigidLoad<T> {
        &self.load
    }

    /// The hoist profile (example: [`RigidBody::load`]).
    #[must_use]
    pub fn hoist(&self) -> &HoistProfile<T> {
        &self.hoist
    }

    /// Replaces the hoist profile (as [`PointMass::set_hoist`](super::PointMass::set_hoist)).
    pub fn set_hoist(&mut self, hoist: HoistProfile<T>) {
        self.hoist = hoist;
    }

    /// The state with the hook on the rope at time `t`: the rope at the angles and rates
    /// `rope = [θ, ψ, θ̇, ψ̇]` (the definitions of [`crate::swing`]; the hook at `D + l u`,
    /// moving at `Ḋ + l̇ u + l (e_θ θ̇ + e_ψ ψ̇)`), the attitude `attitude` and the body angular
    /// velocity `omega` \[rad/s\]; the centre of mass at `H − R h`, moving at
    /// `Ḣ − (R ω) × (R h)`. It satisfies the constraint (to rounding).
    ///
    /// # Example
    /// See [`RigidBody`].
    #[must_use]
    pub fn state_from_rope(
        &self,
        t: T,
        rope: &SwingState<T>,
        attitude: &UnitQuaternion<T>,
        omega: &Vector3<T>,
    ) -> RigidState<T> {
        let at_d = PointMotion::at_rest(Vector3::zeros());
        let hook = super::payload_motion(
            &at_d,
            [rope[0], rope[1], rope[2], rope[3]],
            self.hoist.at(t),
        );
        let rot = attitude.to_rotation_matrix().into_inner();
        let h_w = rot * self.load.hook;
        let r = hook.position - h_w;
        let v = hook.velocity - (rot * omega).cross(&h_w);
        let q = attitude.quaternion();
        let mut y = RigidState::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&r);
        y.fixed_rows_mut::<3>(3).copy_from(&v);
        y[6] = q.w;
        y[7] = q.i;
        y[8] = q.j;
        y[9] = q.k;
        y.fixed_rows_mut::<3>(10).copy_from(omega);
        y
    }

    /// The pose and twist in state `y` with the jib head at `jib_head` (the attitude
    /// normalised).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use ttas::{frames::PointMotion, payload::Payload, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// let mut y = RigidState::zeros();
    /// let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.0);
    /// y[2] = -1.2; y[6] = yawed.w; y[9] = yawed.k; // (w, x, y, z)
    /// let pose = b.pose_of(&y, &PointMotion::at_rest(Vector3::new(0.0, 0.0, 5.0)));
    /// assert!((pose.yaw() - 2.0).abs() < 1e-15);
    /// assert!((pose.position.z - 3.8).abs() < 1e-15);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn pose_of(&self, y: &RigidState<T>, jib_head: &PointMotion<T>) -> Pose<T> {
        let q = UnitQuaternion::from_quaternion(Quaternion::new(y[6], y[7], y[8], y[9]));
        Pose {
            position: Vector3::new(y[0], y[1], y[2]) + jib_head.position,
            velocity: Vector3::new(y[3], y[4], y[5]) + jib_head.velocity,
            attitude: q,
            angular_velocity: Vector3::new(y[10], y[11], y[12]),
        }
    }

    /// The rope's angles and rates `[θ, ψ, θ̇, ψ̇]` in state `y` (from `H − D`; the definitions
    /// of [`crate::swing`]).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use ttas::{payload::Payload, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?)
    ///     .with_hook(Vector3::new(0.1, 0.0, 0.2))?;
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// let rope = SwingState::new(0.2, -0.1, 0.3, 0.05);
    /// let tilted = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    /// let y = b.state_from_rope(0.0, &rope, &tilted, &Vector3::new(0.5, -0.2, 1.0));
    /// assert!((b.rope_of(&y) - rope).norm() < 1e-14);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn rope_of(&self, y: &RigidState<T>) -> SwingState<T> {
        let (rot, _) = Self::rotation(y);
        let h_w = rot * self.load.hook;
        let omega_w = rot * Vector3::new(y[10], y[11], y[12]);
        let e = Vector3::new(y[0], y[1], y[2]) + h_w;
        let e_dot = Vector3::new(y[3], y[4], y[5]) + omega_w.cross(&h_w);
        Rope::new(&e, &e_dot).angles
    }

    /// Kinetic plus potential energy `½ m |v|² + ½ ωᵀIω + m g r_z` \[J\] in state `y` with
    /// the jib head at `jib_head` (with the taglines slack, no external force and a still jib
    /// head it is conserved).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::{frames::PointMotion, payload::Payload, swing::*};
    /// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::from_principal([1.0, 1.0, 1.0])?);
    /// let b = RigidBody::new(load, HoistProfile::constant(1.2)?);
    /// let mut y = RigidState::zeros();
    /// y[2] = -1.0; y[6] = 1.0; y[10] = 2.0;
    /// let d = PointMotion::at_rest(Vector3::new(0.0, 0.0, 2.0));
    /// assert!((b.energy(&y, &d) - (25.0 * 9.8 + 2.0)).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn energy(&self, y: &RigidState<T>, jib_head: &PointMotion<T>) -> T {
        let p = &self.load.payload;
        let v = Vector3::new(y[3], y[4], y[5]) + jib_head.velocity;
        let w = Vector3::new(y[10], y[11], y[12]);
        let half = lit::<T>(0.5);
        half * p.mass() * v.norm_squared()
            + half * w.dot(&(self.load.inertia.matrix * w))
            + p.mass() * p.gravity() * (y[2] + jib_head.position.z)
    }

    /// Renormalises the quaternion of `y` in place, `q ← q/|q|` (what the closed loop does after
    /// each accepted step, through [`PayloadModel::project`]); a zero or non-finite
    /// quaternion is left as it is (the right-hand side reports it).
    ///
    /// # Example
    /// ```
    /// use ttas::swing::{RigidBody, RigidState};
    /// let mut y = RigidState::<f64>::zeros();
    /// y[6] = 2.0; y[9] = 2.0;
    /// RigidBody::normalise(&mut y);
    /// assert!((y[6] - 0.5_f64.sqrt()).abs() < 1e-15 && y[6] == y[9]);
    /// ```
    #[inline]
    pub fn normalise(y: &mut RigidState<T>) {
        let n = (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
        let usable = n > T::zero() && n.is_finite(); // false for NaN
        if usable {
            let inv = T::one() / n;
            for k in 6..10 {
                y[k] *= inv;
            }
        }
    }

    /// `R(q)` for `q = y[6..10]` of any norm (the rotation of `q/|q|`).
    #[inline(always)]
    fn rotation(y: &RigidState<T>) -> (Matrix3<T>, T) {
        let (w, x, yq, z) = (y[6], y[7], y[8], y[9]);
        let n2 = w * w + x * x + yq * yq + z * z;
        let s = lit::<T>(2.0) / n2;
        let (xx, yy, zz) = (x * x * s, yq * yq * s, z * z * s);
        let (xy, xz, yz) = (x * yq * s, x * z * s, yq * z * s);
        let (wx, wy, wz) = (w * x * s, w * yq * s, w * z * s);
        let one = T::one();
        (
            Matrix3::new(
                one - (yy + zz),
                xy - wz,
                xz + wy,
                xy + wz,
                one - (xx + zz),
                yz - wx,
                xz - wy,
                yz + wx,
                one - (xx + yy),
            ),
            n2,
        )
    }

    /// The equations of [`RigidBody`] at `(t, y)` for the crane `view`, with the tensions
    /// from `tensions(lines)` (the lines' rates only with `RATES`; `L̈_i` zero).
    #[inline(always)]
    fn core<const RATES: bool, F>(
        &self,
        t: T,
        y: &RigidState<T>,
        view: &CraneView<T>,
        tensions: F,
        dy: &mut RigidState<T>,
    ) -> Result<Core<T>, SwingError>
    where
        F: FnOnce(&[LineState<T>; 3], &Vector3<T>, &Vector3<T>, &[T; 3]) -> [T; 3],
    {
        let tf = || to_f64(t);
        let hoist = self.hoist.at(t);
        let [l, l_dot, l_dd] = hoist;
        let positive = l > T::zero(); // false for NaN
        if !positive {
            return Err(SwingError::HoistLength {
                t: tf(),
                length: to_f64(l),
            });
        }
        let (rot, n2) = Self::rotation(y);
        let r_rel = Vector3::new(y[0], y[1], y[2]);
        let v_rel = Vector3::new(y[3], y[4], y[5]);
        let omega = Vector3::new(y[10], y[11], y[12]);
        let omega_w = rot * omega;
        let h_w = rot * self.load.hook;
        let e = r_rel + h_w;
        let e_dot = v_rel + omega_w.cross(&h_w);
        let rope_len = e.norm();
        let long_enough = rope_len >= lit::<T>(MIN_LINE_LENGTH); // false for NaN
        if !long_enough {
            return Err(if rope_len.is_finite() {
                SwingError::HoistLength {
                    t: tf(),
                    length: to_f64(rope_len),
                }
            } else {
                SwingError::NonFinite { t: tf() }
            });
        }

        // The taglines from the attachment points.
        let mut lines = [LineState {
            length: T::one(),
            direction: Vector3::zeros(),
            rate: T::zero(),
            acceleration: T::zero(),
        }; 3];
        let mut arms = [Vector3::zeros(); 3];
        for (k, line) in lines.iter_mut().enumerate() {
            let a_w = rot * self.load.attachments[k];
            arms[k] = a_w;
            let d = view.exits[k] - (r_rel + a_w);
            let n = d.norm();
            let long_enough = n >= lit::<T>(MIN_LINE_LENGTH); // false for NaN
            if !long_enough {
                return Err(if n.is_finite() {
                    SwingError::Kinematics {
                        t: tf(),
                        source: KinematicsError::ZeroLength {
                            length: to_f64(n),
                            min: MIN_LINE_LENGTH,
                        },
                    }
                } else {
                    SwingError::NonFinite { t: tf() }
                });
            }
            let inv_n = T::one() / n;
            line.length = n;
            line.direction = d * inv_n;
            if RATES {
                let a_dot = v_rel + omega_w.cross(&a_w);
                line.rate = d.dot(&(view.exit_rates[k] - a_dot)) * inv_n;
            }
        }
        let applied = crate::tagline::applied_tensions(tensions(&lines, &e, &e_dot, &hoist));

        // Applied force (per unit mass) and moment (inertial).
        let mut resultant = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for k in 0..3 {
            let f = lines[k].direction * applied[k];
            resultant += f;
            moment += arms[k].cross(&f);
        }
        #[allow(unused_mut)] // the wind adds to both (feature `std`)
        let mut acc0 = resultant * self.inv_mass + self.specific_force;
        #[allow(unused_mut)]
        let mut tau_b = rot.tr_mul(&moment);
        #[cfg(feature = "std")]
        if let Some(wind) = &self.wind {
            let dw = wind
                .wrench(
                    t,
                    &rot,
                    &(r_rel + view.jib_head.position),
                    &(v_rel + view.jib_head.velocity),
                    &omega,
                )
                .map_err(|_| SwingError::NonFinite { t: tf() })?;
            // An exactly zero drag leaves the equations bit for bit as without wind (adding
            // +0 would turn a −0 into +0).
            if dw.force != Vector3::zeros() {
                acc0 += dw.force * self.inv_mass;
            }
            if dw.moment_body != Vector3::zeros() {
                tau_b += dw.moment_body;
            }
        }

        // Euler without the rope: I ω̇₀ = τ − ω × Iω (body).
        let inertia = &self.load.inertia;
        let gyro = omega.cross(&inertia.apply(&omega));
        let omega_dot0 = inertia.apply_inverse(&(tau_b - gyro));

        // The rope's force: the constraint force, or the elastic rope's pull.
        let inv_len = T::one() / rope_len;
        let n = e * inv_len;
        let n_b = rot.tr_mul(&n);
        let c = self.load.hook.cross(&n_b);
        let i_inv_c = inertia.apply_inverse(&c);
        let hoist_tension: T = match self.rope {
            HoistRope::Inextensible => {
                let mu = self.inv_mass + c.dot(&i_inv_c);
                // e·Ḧ₀ without forming Ḧ₀: the rotation's part e·R(ω̇₀ × h) is |e| c·ω̇₀
                // (c = h × Rᵀn), the centripetal part e·(ω_w × (ω_w × R h)) is
                // (e·ω_w)(ω_w·R h) − |ω_w|² (e·R h); the same value as the vectors' (to
                // rounding), some forty operations fewer.
                let e_hook_acc0 = e.dot(&(acc0 - view.jib_head.acceleration))
                    + rope_len * c.dot(&omega_dot0)
                    + e.dot(&omega_w) * omega_w.dot(&h_w)
                    - omega_w.norm_squared() * e.dot(&h_w);
                let g = (e.norm_squared() - l * l) * lit::<T>(0.5);
                let g_dot = e.dot(&e_dot) - l * l_dot;
                let alpha = self.baumgarte;
                let rhs = e_hook_acc0 + e_dot.norm_squared() - l_dot * l_dot - l * l_dd
                    + lit::<T>(2.0) * alpha * g_dot
                    + alpha * alpha * g;
                rhs * inv_len / mu
            }
            HoistRope::Elastic(rope) => rope.pull(l, l_dot, rope_len, n.dot(&e_dot)),
        };
        // The constraint force is what it is (the slack event stops a run where it falls
        // through its threshold); an elastic rope never pushes.
        let pull = hoist_tension;
        let hoist_tension = match self.rope {
            HoistRope::Inextensible => hoist_tension,
            HoistRope::Elastic(_) => hoist_tension.max(T::zero()),
        };

        let acc = acc0 - n * (hoist_tension * self.inv_mass) - view.jib_head.acceleration;
        let omega_dot = omega_dot0 - i_inv_c * hoist_tension;

        // q̇ = ½ q ⊗ (0, ω) + λ_q (1 − |q|²) q.
        let (w, x, yq, z) = (y[6], y[7], y[8], y[9]);
        let half = lit::<T>(0.5);
        let radial = self.quaternion_gain * (T::one() - n2);
        let (ox, oy, oz) = (omega.x, omega.y, omega.z);
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = acc.x;
        dy[4] = acc.y;
        dy[5] = acc.z;
        dy[6] = half * (-x * ox - yq * oy - z * oz) + radial * w;
        dy[7] = half * (w * ox + yq * oz - z * oy) + radial * x;
        dy[8] = half * (w * oy + z * ox - x * oz) + radial * yq;
        dy[9] = half * (w * oz + x * oy - yq * ox) + radial * z;
        dy[10] = omega_dot.x;
        dy[11] = omega_dot.y;
        dy[12] = omega_dot.z;
        // `x·0` is ±0 for a finite `x` and NaN otherwise: the sum is 0 exactly when every
        // component and the tension are finite (no branch per component).
        let zero = T::zero();
        let probe = dy.iter().fold(hoist_tension * zero, |s, v| s + *v * zero);
        if probe != zero {
            return Err(SwingError::NonFinite { t: tf() });
        }
        Ok(Core {
            hoist_tension,
            pull,
            applied,
            lines,
            resultant,
            hoist,
            rot,
            e,
            e_dot,
            omega_w,
        })
    }

    /// The crane view of the kinematics `crane` (with rates).
    fn view_of(crane: &CraneKinematics<T>) -> CraneView<T> {
        let d = crane.jib_head;
        CraneView {
            jib_head: d,
            exits: crane.exits.map(|q| q.position - d.position),
            exit_rates: crane.exits.map(|q| q.velocity - d.velocity),
        }
    }

    /// The full output at `(t, y)` for the crane's kinematics `crane` and the tensions (see
    /// [`SwingOutput`]; the tagline second derivatives included).
    ///
    /// # Errors
    /// [`SwingError`]: non-positive hoist length, a rope or tagline of zero length, `cos ψ`
    /// of the rope below 1e-12 (`Singular`: θ undefined), a non-finite state or result. A
    /// slack rope is not an error (`hoist_tension < 0` is returned).
    ///
    /// # Example
    /// See [`RigidBody`].
    pub fn evaluate(
        &self,
        t: T,
        y: &RigidState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError> {
        if !(y.iter().all(|x| x.is_finite()) && t.is_finite()) {
            return Err(SwingError::NonFinite { t: to_f64(t) });
        }
        let view = Self::view_of(crane);
        let mut dy = RigidState::zeros();
        let c = self.core::<true, _>(t, y, &view, |_, _, _, _| *tensions, &mut dy)?;
        let rope = Rope::new(&c.e, &c.e_dot);
        if rope.cos_psi <= lit(TINY_COS_PSI) {
            return Err(SwingError::Singular {
                t: to_f64(t),
                cos_psi: to_f64(rope.cos_psi),
            });
        }
        let d = crane.jib_head;
        let acc = Vector3::new(dy[3], dy[4], dy[5]) + d.acceleration;
        let alpha_w = c.rot * Vector3::new(dy[10], dy[11], dy[12]);
        let r = Vector3::new(y[0], y[1], y[2]) + d.position;
        let v = Vector3::new(y[3], y[4], y[5]) + d.velocity;
        let point = |b: &Vector3<T>| {
            let p_w = c.rot * b;
            let w_p = c.omega_w.cross(&p_w);
            PointMotion {
                position: r + p_w,
                velocity: v + w_p,
                acceleration: acc + alpha_w.cross(&p_w) + c.omega_w.cross(&w_p),
            }
        };
        let hook = point(&self.load.hook);
        let (theta_acc, psi_acc) =
            rope.accelerations(&c.e_dot, &(hook.acceleration - d.acceleration));
        let kin = |source| SwingError::Kinematics {
            t: to_f64(t),
            source,
        };
        let attachments = self.load.attachments;
        let lines = [
            tagline(&crane.exits[0], &point(&attachments[0])).map_err(kin)?,
            tagline(&crane.exits[1], &point(&attachments[1])).map_err(kin)?,
            tagline(&crane.exits[2], &point(&attachments[2])).map_err(kin)?,
        ];
        let out = SwingOutput {
            theta_acc,
            psi_acc,
            hoist_tension: c.hoist_tension,
            payload: PointMotion {
                position: r,
                velocity: v,
                acceleration: acc,
            },
            crane: *crane,
            lines,
            tensions: c.applied,
            resultant: c.resultant,
            hoist: c.hoist,
        };
        if !(theta_acc.is_finite() && psi_acc.is_finite()) {
            return Err(SwingError::NonFinite { t: to_f64(t) });
        }
        Ok(out)
    }
}

impl<T: Scalar> PayloadModel<T, 13> for RigidBody<T> {
    fn name(&self) -> &'static str {
        "rigid body"
    }

    /// Finite components and a quaternion of norm within `1e-6` of 1 (`OutOfRange` naming
    /// `initial_state` with the norm).
    fn check_state(&self, y: &RigidState<T>) -> Result<(), ParamError> {
        for x in y.iter() {
            check::finite("initial_state", *x)?;
        }
        let norm = to_f64((Vector3::new(y[7], y[8], y[9]).norm_squared() + y[6] * y[6]).sqrt());
        if (norm - 1.0).abs() > 1e-6 {
            return Err(ParamError::OutOfRange {
                field: "initial_state",
                value: norm,
                min: 1.0 - 1e-6,
                max: 1.0 + 1e-6,
            });
        }
        Ok(())
    }

    fn rope_angles(&self, y: &RigidState<T>) -> SwingState<T> {
        self.rope_of(y)
    }

    fn hoist(&self, t: T) -> [T; 3] {
        self.hoist.at(t)
    }

    #[inline(always)]
    fn derivative(
        &self,
        t: T,
        y: &RigidState<T>,
        view: &CraneView<T>,
        tensions: &[T; 3],
        dy: &mut RigidState<T>,
    ) -> Result<(), SwingError> {
        self.core::<false, _>(t, y, view, |_, _, _, _| *tensions, dy)?;
        Ok(())
    }

    #[inline(always)]
    fn derivative_with<const HOIST: bool, F>(
        &self,
        t: T,
        y: &RigidState<T>,
        view: &CraneView<T>,
        tensions: F,
        dy: &mut RigidState<T>,
    ) -> Result<LawForces<T>, SwingError>
    where
        F: FnOnce(&SwingState<T>, &[T; 3], &[LineState<T>; 3]) -> [T; 3],
    {
        let c = self.core::<true, _>(
            t,
            y,
            view,
            |lines, e, e_dot, hoist| tensions(&Rope::new(e, e_dot).angles, hoist, lines),
            dy,
        )?;
        Ok(LawForces {
            applied: c.applied,
            hoist_tension: if HOIST { c.pull } else { T::zero() },
            rates: c.lines.map(|l| l.rate),
        })
    }

    /// `F_R` is the events' function: the constraint force for the inextensible rope, the
    /// signed pull `p` for an elastic one (negative while slack: its zeros are the slack and
    /// snap events; the tension itself is `max(p, 0)`). So is `hoist_tension` of
    /// [`derivative_with`](PayloadModel::derivative_with).
    fn forces(
        &self,
        t: T,
        y: &RigidState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<(T, [T; 3]), SwingError> {
        let mut dy = RigidState::zeros();
        let c =
            self.core::<true, _>(t, y, &Self::view_of(crane), |_, _, _, _| *tensions, &mut dy)?;
        Ok((c.pull, c.lines.map(|l| l.rate)))
    }

    /// `|cos ψ|` of the rope less `threshold`: the dynamics have no singular coordinates, but
    /// the rope's θ/ψ outputs (and a law's input) are singular at `cos ψ = 0`, so the loop
    /// stops there as it does for the point mass.
    fn singular_margin(&self, y: &RigidState<T>, threshold: T) -> T {
        let (rot, _) = Self::rotation(y);
        let e = Vector3::new(y[0], y[1], y[2]) + rot * self.load.hook;
        let n2 = e.norm_squared();
        // |cos ψ| = √(u_x² + u_z²); NaN for a zero rope vector (the loop reports it).
        ((e.x * e.x + e.z * e.z) / n2).sqrt() - threshold
    }

    fn output(
        &self,
        t: T,
        y: &RigidState<T>,
        crane: &CraneKinematics<T>,
        tensions: &[T; 3],
    ) -> Result<SwingOutput<T>, SwingError> {
        self.evaluate(t, y, crane, tensions)
    }

    /// The crate's statics margin is a force balance at a point on the rope's end
    /// ([`margin_while_swinging`]): with the hook at the centre of mass it is the load's force
    /// balance (the moments are not part of it); with the hook elsewhere the output does not
    /// carry the rope's end, and the margin is `None`.
    fn statics_margin(&self, out: &SwingOutput<T>, bounds: &TensionBounds<T>) -> Option<T> {
        if self.load.hook != Vector3::zeros() {
            return None;
        }
        margin_while_swinging(
            &out.crane.jib_head,
            &out.payload,
            &out.lines.map(|l| l.direction),
            out.hoist,
            &self.load.payload,
            bounds,
        )
    }

    fn pose(&self, y: &RigidState<T>, jib_head: &PointMotion<T>) -> Option<Pose<T>> {
        Some(self.pose_of(y, jib_head))
    }

    /// `ω̇` from the state's derivative, `a_cm = (v̇ − D̈) + D̈`.
    fn pose_acceleration(
        &self,
        t: T,
        y: &RigidState<T>,
        view: &CraneView<T>,
        tensions: &[T; 3],
    ) -> Result<Option<PoseAcceleration<T>>, SwingError> {
        let mut dy = RigidState::zeros();
        self.derivative(t, y, view, tensions, &mut dy)?;
        Ok(Some(PoseAcceleration {
            angular: Vector3::new(dy[10], dy[11], dy[12]),
            linear: Vector3::new(dy[3], dy[4], dy[5]) + view.jib_head.acceleration,
        }))
    }

    fn rigid_load(&self) -> Option<&RigidLoad<T>> {
        Some(self.load())
    }

    /// Renormalises the quaternion, `q ← q/|q|` ([`RigidBody::normalise`]).
    #[inline]
    fn project(&self, y: &mut RigidState<T>) {
        Self::normalise(y);
    }

    /// An elastic rope goes slack and snaps taut again: its slack does not end a run.
    fn slack_ends_run(&self) -> bool {
        matches!(self.rope, HoistRope::Inextensible)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::{Crane, CraneRig};
    use crate::ship::{ShipMotionSource, SineExcitation};

    fn body() -> RigidBody<f64> {
        let load = RigidLoad::new(
            Payload::paper(),
            Inertia::solid_box(25.0, [0.6, 0.4, 0.3]).unwrap(),
        )
        .with_hook(Vector3::new(0.05, -0.02, 0.2))
        .unwrap()
        .with_attachments([
            Vector3::new(0.3, 0.0, -0.15),
            Vector3::new(-0.3, -0.2, -0.15),
            Vector3::new(-0.3, 0.2, -0.15),
        ])
        .unwrap();
        RigidBody::new(load, HoistProfile::linear(1.2, -0.05).unwrap())
    }

    fn state(b: &RigidBody<f64>, t: f64) -> RigidState<f64> {
        b.state_from_rope(
            t,
            &SwingState::new(0.2, -0.1, 0.3, 0.2),
            &UnitQuaternion::from_euler_angles(0.2, -0.3, 1.1),
            &Vector3::new(0.4, -0.7, 1.3),
        )
    }

    /// `R(q)` of a quaternion of any norm is nalgebra's rotation of `q/|q|`.
    #[test]
    fn rotation_of_any_norm_is_the_normalised_rotation() {
        let q = UnitQuaternion::from_euler_angles(0.3, -1.2, 2.5_f64);
        let mut y = RigidState::zeros();
        for (k, c) in [q.w, q.i, q.j, q.k].into_iter().enumerate() {
            y[6 + k] = 3.0 * c;
        }
        let (r, n2) = RigidBody::rotation(&y);
        assert!((n2 - 9.0).abs() < 1e-13);
        assert!((r - q.to_rotation_matrix().into_inner()).norm() < 1e-15);
    }

    /// On the constraint, the hook's acceleration from the output meets the twice-differentiated
    /// constraint `e·ë + ė·ė = l̇² + l l̈` (to rounding): `F_R` is the constraint force. Hoisting
    /// in, on a moving ship, under tensions.
    #[test]
    fn the_rope_force_keeps_the_hook_on_the_rope() {
        let b = body();
        let t = 0.7;
        let y = state(&b, t);
        let ship = SineExcitation::paper_condition(2).unwrap().ship_motion(t);
        let k = CraneRig::new(Crane::paper()).kinematics(&ship);
        let view = RigidBody::view_of(&k);
        let mut dy = RigidState::zeros();
        let c = b
            .core::<true, _>(t, &y, &view, |_, _, _, _| [40.0, 20.0, 30.0], &mut dy)
            .unwrap();
        let [l, l_dot, l_dd] = c.hoist;
        assert!((c.e.norm() - l).abs() < 1e-14 && (c.e.dot(&c.e_dot) - l * l_dot).abs() < 1e-14);
        let out = b.evaluate(t, &y, &k, &[40.0, 20.0, 30.0]).unwrap();
        let rot = c.rot;
        let h_w = rot * b.load.hook;
        let alpha_w = rot * Vector3::new(dy[10], dy[11], dy[12]);
        let hook_acc = out.payload.acceleration
            + alpha_w.cross(&h_w)
            + c.omega_w.cross(&c.omega_w.cross(&h_w));
        let e_dd = hook_acc - k.jib_head.acceleration;
        let residual = c.e.dot(&e_dd) + c.e_dot.norm_squared() - l_dot * l_dot - l * l_dd;
        assert!(residual.abs() < 1e-12, "{residual:e}");
        assert!(out.hoist_tension > 100.0);
        // The rope's θ̈ is the derivative of θ̇ along the solution (central difference).
        let h = 1e-5;
        let rate = |s: f64| {
            let ys = y + dy * s;
            b.rope_of(&ys)[2]
        };
        let fd = (rate(h) - rate(-h)) / (2.0 * h);
        assert!(
            (fd - out.theta_acc).abs() < 1e-6,
            "{fd} vs {}",
            out.theta_acc
        );
    }

    /// The law path (`derivative_with`) with the same tensions is the plain path, and hands the
    /// law the rope angles and the line rates of the output.
    #[test]
    fn the_law_path_is_the_plain_path() {
        let b = body();
        let t = 1.1;
        let y = state(&b, t);
        let ship = SineExcitation::paper_condition(3).unwrap().ship_motion(t);
        let rig = CraneRig::new(Crane::paper());
        let mut d1 = RigidState::zeros();
        b.derivative(
            t,
            &y,
            &rig.view::<false>(&ship),
            &[10.0, 20.0, 30.0],
            &mut d1,
        )
        .unwrap();
        let mut d2 = RigidState::zeros();
        let mut seen = (SwingState::zeros(), [0.0; 3]);
        let f = b
            .derivative_with::<true, _>(
                t,
                &y,
                &rig.view::<true>(&ship),
                |rope, _, lines| {
                    seen = (*rope, lines.map(|l| l.rate));
                    [10.0, 20.0, 30.0]
                },
                &mut d2,
            )
            .unwrap();
        assert!((d1 - d2).norm() < 1e-12);
        let out = b
            .evaluate(t, &y, &rig.kinematics(&ship), &[10.0, 20.0, 30.0])
            .unwrap();
        assert!((f.hoist_tension - out.hoist_tension).abs() < 1e-9);
        assert!((seen.0 - b.rope_of(&y)).norm() < 1e-15);
        for k in 0..3 {
            assert!((seen.1[k] - out.lines[k].rate).abs() < 1e-12);
            assert!((f.rates[k] - out.lines[k].rate).abs() < 1e-12);
        }
    }

    /// A diagonal tensor's three products give the full products' values (the dropped terms
    /// are exact zeros): the derivative with the fast path equals the one through the full
    /// matrices, component for component; a tensor with products of inertia takes the full path.
    #[test]
    #[allow(clippy::float_cmp)] // equality of values is what is stated
    fn the_diagonal_inertia_path_is_the_full_products() {
        let b = body();
        assert!(b.load.inertia.diagonal);
        let mut full = b.clone();
        full.load.inertia.diagonal = false;
        let t = 0.7;
        let ship = SineExcitation::paper_condition(2).unwrap().ship_motion(t);
        let view = CraneRig::new(Crane::paper()).view::<false>(&ship);
        for (k, omega) in [
            Vector3::new(0.4, -0.7, 1.3),
            Vector3::new(-3.0, 0.0, 2e-9),
            Vector3::zeros(),
        ]
        .into_iter()
        .enumerate()
        {
            let y = b.state_from_rope(
                t,
                &SwingState::new(0.2, -0.1, 0.3, 0.2),
                &UnitQuaternion::from_euler_angles(0.2, -0.3, 1.1 + f64::from(k as u8)),
                &omega,
            );
            let (mut fast, mut slow) = (RigidState::zeros(), RigidState::zeros());
            b.derivative(t, &y, &view, &[40.0, 20.0, 30.0], &mut fast)
                .unwrap();
            full.derivative(t, &y, &view, &[40.0, 20.0, 30.0], &mut slow)
                .unwrap();
            for i in 0..13 {
                assert!(fast[i] == slow[i], "{k} {i}: {} vs {}", fast[i], slow[i]);
            }
        }
        let tilted = Inertia::<f64>::from_principal_axes(
            [1.0, 2.0, 2.5],
            &UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        )
        .unwrap();
        assert!(!tilted.diagonal);
        let v = Vector3::new(0.3, -1.2, 0.7);
        assert_eq!(tilted.apply(&v), tilted.matrix() * v);
        assert_eq!(tilted.apply_inverse(&v), tilted.inverse() * v);
    }

    #[test]
    fn unwrap_follows_the_nearest_branch() {
        let pi = core::f64::consts::PI;
        let mut a = 0.0;
        for k in 0..100 {
            let exact = 0.3 * f64::from(k);
            a = unwrap_angle(a, exact.sin().atan2(exact.cos()));
            assert!((a - exact).abs() < 1e-12);
        }
        assert_eq!(unwrap_angle(f64::NAN, 1.0).to_bits(), 1.0_f64.to_bits());
        assert!((unwrap_angle(-3.0, 3.0) - (3.0 - 2.0 * pi)).abs() < 1e-15);
    }
}
