//! Statics of the payload: equilibrium under the hoist rope and three taglines, the
//! one-parameter family of tension sets, its feasible interval under tension bounds, tension
//! allocation for controllers, and the statically holdable workspace (paper §4.3, Eq. 31–40;
//! `docs/model.md` §6).
//!
//! # Equilibrium
//! Inertial frame, `z0` up. With `h = (D − P)/|D − P|` the hoist direction (from the payload
//! `P` towards the jib head `D`), `e_i = (Q_i − P)/|Q_i − P|` the tagline pull directions,
//! `E = [e1 e2 e3]` and the *load* `w = m g z0 − f_ext`:
//!
//! ```text
//! Σ T_i e_i + F_R h + f_ext − m g z0 = 0      ⇔      E·T + F_R·h = w
//! ```
//!
//! Three equations, four unknowns `(T1, T2, T3, F_R)`: a one-parameter family.
//!
//! # Parametrisation (this crate's choice)
//! The parameter is the hoist tension itself, `s = F_R` \[N\]. When `E` is invertible (the three
//! exits and the payload not coplanar):
//!
//! ```text
//! T(s) = a + s·b,     a = E⁻¹·w,     b = −E⁻¹·h,     F_R(s) = s
//! ```
//!
//! `E⁻¹` is the closed-form adjugate: its rows are `(e2×e3, e3×e1, e1×e2)/det`,
//! `det = e1·(e2×e3)`. Conditioning is measured by the Frobenius condition number
//! `κ_F = ‖E‖_F·‖E⁻¹‖_F` (≥ 3 for unit columns); a geometry with `κ_F` above a caller-given limit
//! is a typed error ([`StaticsError::Singular`]) that reports `κ_F`.
//!
//! # Feasible interval
//! Bounds `T_min,i ≤ T_i ≤ T_max,i` (six constraints, linear in `s`) and `F_R ≥ F_R,min`
//! (one) cut the family to an interval `[s_lo, s_hi]`:
//!
//! ```text
//! b_i > 0:  (T_min,i − a_i)/b_i ≤ s ≤ (T_max,i − a_i)/b_i
//! b_i < 0:  (T_max,i − a_i)/b_i ≤ s ≤ (T_min,i − a_i)/b_i
//! b_i = 0:  T_min,i ≤ a_i ≤ T_max,i  (independent of s)
//! s ≥ F_R,min
//! ```
//!
//! `s_lo` is the largest lower bound and `s_hi` the smallest upper bound; the constraints that
//! give them are the *binding* constraints ([`Interval`]). If `s_lo > s_hi` the result is
//! [`Feasibility::Infeasible`] naming the two conflicting constraints and the gap `s_lo − s_hi`
//! \[N\]. It is a result, never an error and never NaN.
//!
//! The paper's symmetric planar case (Eq. 31–40) is in [`planar`], the controller-facing
//! allocation in [`allocation`], the holdable workspace in [`workspace`], a rigid load's
//! force and moment balance about its hook in [`rigid`]. Derivations and the
//! Table 1 numbers: `docs/statics.md`.

use nalgebra::{Matrix3, Vector3};

use crate::crane::CraneKinematics;
use crate::frames::PointMotion;
use crate::payload::Payload;
use crate::scalar::{lit, to_f64, Scalar};
use crate::tagline::{LineState, MIN_LINE_LENGTH};
use crate::validate::{check, ParamError, Readable};

pub mod allocation;
mod bounds;
pub mod planar;
pub mod rigid;
mod swinging;
pub mod workspace;

pub use allocation::{allocate, Allocation, AllocationStatus, Preference, MAX_FORCE};
pub use bounds::TensionBounds;
pub use planar::{Planar, PlanarSpec};
pub use rigid::{HeldPose, Holding, PoseFailure, Posed, RigidHold, Unholdable, MAX_HOLD_TILT};
pub use swinging::margin_while_swinging;
pub use workspace::{Cell, Grid, Workspace};

/// Default limit on the Frobenius condition number `κ_F` of `E = [e1 e2 e3]`: `1e6`.
///
/// Tensions amplify the load by up to `κ_F`; at `1e6` the f64 equilibrium residual of the
/// closed-form inverse stays below about `1e-10` of the load. For `f32` pick a smaller limit
/// (about `1e3`).
pub const DEFAULT_MAX_CONDITION: f64 = 1e6;

/// One of the three taglines (paper: taglines I, II, III; exits F, N, S).
///
/// # Example
/// ```
/// use ttas::statics::Line;
/// assert_eq!(Line::Two.index(), 1);
/// assert_eq!(Line::ALL.map(Line::index), [0, 1, 2]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Line {
    /// Tagline I (exit F).
    One,
    /// Tagline II (exit N).
    Two,
    /// Tagline III (exit S).
    Three,
}

impl Line {
    /// The three lines in order.
    pub const ALL: [Line; 3] = [Line::One, Line::Two, Line::Three];

    /// Zero-based index (`One → 0`).
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::statics::Line::Three.index(), 2);
    /// ```
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            Line::One => 0,
            Line::Two => 1,
            Line::Three => 2,
        }
    }
}

/// A rope of the system: a tagline or the hoist.
///
/// # Example
/// ```
/// use ttas::statics::{Line, Member};
/// assert_ne!(Member::Tagline(Line::One), Member::Hoist);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Member {
    /// A tagline.
    Tagline(Line),
    /// The hoist rope from the payload to the jib head D.
    Hoist,
}

/// One of the seven constraints on the family.
///
/// # Example
/// ```
/// use ttas::statics::{Constraint, Line};
/// let c = Constraint::Max(Line::One);
/// assert!(matches!(c, Constraint::Max(Line::One)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Constraint {
    /// `T_i ≥ T_min,i`.
    Min(Line),
    /// `T_i ≤ T_max,i`.
    Max(Line),
    /// `F_R ≥ F_R,min` (hoist taut).
    Hoist,
}

/// Errors of the statics: inputs for which equilibrium is undefined or numerically meaningless.
///
/// An *infeasible* state (no tensions within bounds) is not an error: see [`Feasibility`].
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::statics::{LineGeometry, StaticsError};
/// let d = Vector3::new(0.0, 0.0, 2.0);
/// let p = Vector3::new(0.0, 0.0, f64::NAN);
/// let e = LineGeometry::from_points(&d, &p, &[d, d, d], 1e6).unwrap_err();
/// assert_eq!(e, StaticsError::NonFinite { field: "payload" });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StaticsError {
    /// An input vector or value was NaN or infinite.
    #[error("non-finite statics input `{field}`")]
    NonFinite {
        /// Which input.
        field: &'static str,
    },
    /// A rope is shorter than [`MIN_LINE_LENGTH`] (payload at an exit point or at the jib head),
    /// or a given direction vector is zero.
    #[error(
        "{member:?} length {} m is below the minimum {} m",
        Readable(*.length), Readable(*.min)
    )]
    ZeroLength {
        /// Which rope.
        member: Member,
        /// The length (or direction norm) found.
        length: f64,
        /// The smallest accepted value.
        min: f64,
    },
    /// The payload is level with or above the jib head: the hoist rope would not hang.
    #[error(
        "payload is not below the jib head (elevation sine {} >= 0)",
        Readable(*.elevation)
    )]
    PayloadAboveJibHead {
        /// `(P − D)·z0 / |P − D|`: sine of the payload's elevation seen from D (≥ 0 here).
        elevation: f64,
    },
    /// The three tagline directions are (nearly) coplanar: `E` is singular or ill-conditioned.
    #[error(
        "tagline directions nearly coplanar: condition number {} > {}",
        Readable(*.condition), Readable(*.max_condition)
    )]
    Singular {
        /// Frobenius condition number `κ_F = ‖E‖_F ‖E⁻¹‖_F` (infinite when `det E = 0`).
        condition: f64,
        /// The accepted limit.
        max_condition: f64,
    },
    /// The geometry is not the paper's symmetric planar case (see [`Planar`]).
    #[error(
        "geometry is not symmetric planar: asymmetry {} > {}",
        Readable(*.asymmetry), Readable(*.tolerance)
    )]
    NotPlanar {
        /// Largest deviation from the symmetry conditions (unit-vector components).
        asymmetry: f64,
        /// The accepted tolerance.
        tolerance: f64,
    },
    /// An invalid parameter.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// The rope directions at the payload and the closed-form inverse of `E = [e1 e2 e3]`.
///
/// Built from inertial points, from unit directions, or from crane kinematics; validated:
/// finite, ropes longer than [`MIN_LINE_LENGTH`], payload below the jib head, and
/// `κ_F(E) ≤ max_condition`.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::statics::{LineGeometry, StaticsError};
/// let d = Vector3::new(0.0, 0.0, 3.0);
/// let p = Vector3::zeros();
/// let exits = [Vector3::new(1.0, 0.0, 2.0), Vector3::new(-1.0, -1.0, 2.0),
///              Vector3::new(-1.0, 1.0, 2.0)];
/// let g = LineGeometry::from_points(&d, &p, &exits, 1e6).unwrap();
/// assert_eq!(g.hoist(), Vector3::z());
/// // Exits in one plane with the payload: singular.
/// let flat = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0),
///             Vector3::new(-1.0, -1.0, 0.0)];
/// assert!(matches!(LineGeometry::from_points(&d, &p, &flat, 1e6),
///                  Err(StaticsError::Singular { .. })));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineGeometry<T: Scalar> {
    hoist: Vector3<T>,
    directions: Matrix3<T>,
    inverse: Matrix3<T>,
    condition: T,
}

/// Unit vector and length of `v`, or the error for rope `member`.
#[inline]
fn unit<T: Scalar>(v: Vector3<T>, member: Member) -> Result<(Vector3<T>, T), StaticsError> {
    let n = v.norm();
    if n.is_finite() {
        if n < lit::<T>(MIN_LINE_LENGTH) {
            return Err(StaticsError::ZeroLength {
                member,
                length: to_f64(n),
                min: MIN_LINE_LENGTH,
            });
        }
        return Ok((v * (T::one() / n), n));
    }
    // ‖v‖² overflowed (beyond 1e154 in f64, 1e19 in f32) or v is not finite: scale by the
    // largest component, so a finite vector still gives its unit vector (and a length that
    // is reported if it overflows the float range).
    let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
    let n = (v / m).norm() * m;
    if !m.is_finite() || !n.is_finite() {
        return Err(StaticsError::NonFinite {
            field: "line vector (point difference overflowed)",
        });
    }
    let u = v / m;
    Ok((u / u.norm(), n))
}

#[inline]
fn finite_vec<T: Scalar>(field: &'static str, v: &Vector3<T>) -> Result<(), StaticsError> {
    if v.x.is_finite() && v.y.is_finite() && v.z.is_finite() {
        Ok(())
    } else {
        Err(StaticsError::NonFinite { field })
    }
}

impl<T: Scalar> LineGeometry<T> {
    /// Largest accepted `max_condition` (κ_F ≤ 10¹²): with unit directions ‖E⁻¹‖ ≤ κ_F, so the
    /// tension family `E⁻¹ w` stays finite in `f32` and `f64` for every load the crate accepts
    /// (a larger bound admitted inverses near 1e308 whose products overflowed).
    pub const MAX_CONDITION_LIMIT: f64 = 1e12;

    /// From inertial points: jib head `D`, payload `P`, exits `Q_1..3` \[m\].
    ///
    /// # Errors
    /// [`StaticsError::NonFinite`] (`jib_head`, `payload`, `exits`),
    /// [`StaticsError::ZeroLength`], [`StaticsError::PayloadAboveJibHead`],
    /// [`StaticsError::Singular`], [`StaticsError::Param`] for a `max_condition` outside
    /// `(0,` [`MAX_CONDITION_LIMIT`](Self::MAX_CONDITION_LIMIT)`]`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{LineGeometry, StaticsError};
    /// let d = Vector3::new(0.0, 0.0, 1.0);
    /// let p = Vector3::new(0.0, 0.0, 2.0); // above D
    /// let q = [Vector3::x(), Vector3::y(), -Vector3::y()];
    /// assert!(matches!(LineGeometry::from_points(&d, &p, &q, 1e6),
    ///                  Err(StaticsError::PayloadAboveJibHead { .. })));
    /// ```
    pub fn from_points(
        jib_head: &Vector3<T>,
        payload: &Vector3<T>,
        exits: &[Vector3<T>; 3],
        max_condition: T,
    ) -> Result<Self, StaticsError> {
        finite_vec("jib_head", jib_head)?;
        finite_vec("payload", payload)?;
        for q in exits {
            finite_vec("exits", q)?;
        }
        let (h, _) = unit(jib_head - payload, Member::Hoist)?;
        let (e1, _) = unit(exits[0] - payload, Member::Tagline(Line::One))?;
        let (e2, _) = unit(exits[1] - payload, Member::Tagline(Line::Two))?;
        let (e3, _) = unit(exits[2] - payload, Member::Tagline(Line::Three))?;
        Self::build(h, [e1, e2, e3], max_condition)
    }

    /// From directions: the hoist direction `h` (payload towards D) and the tagline pull
    /// directions `e_i`; each is normalised (it need not be unit, but must be non-zero).
    ///
    /// # Errors
    /// As [`LineGeometry::from_points`] (`hoist`, `directions`).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::LineGeometry;
    /// let g = LineGeometry::from_directions(&Vector3::new(0.0, 0.0, 2.0),
    ///     &[Vector3::x(), Vector3::new(-1.0, -1.0, 1.0), Vector3::new(-1.0, 1.0, 1.0)], 1e6)
    ///     .unwrap();
    /// assert!(g.condition() >= 3.0);
    /// ```
    pub fn from_directions(
        hoist: &Vector3<T>,
        directions: &[Vector3<T>; 3],
        max_condition: T,
    ) -> Result<Self, StaticsError> {
        finite_vec("hoist", hoist)?;
        for e in directions {
            finite_vec("directions", e)?;
        }
        let (h, _) = unit(*hoist, Member::Hoist)?;
        let (e1, _) = unit(directions[0], Member::Tagline(Line::One))?;
        let (e2, _) = unit(directions[1], Member::Tagline(Line::Two))?;
        let (e3, _) = unit(directions[2], Member::Tagline(Line::Three))?;
        Self::build(h, [e1, e2, e3], max_condition)
    }

    /// From the tagline states of [`crate::tagline::taglines`] and the hoist direction.
    ///
    /// # Errors
    /// As [`LineGeometry::from_directions`].
    ///
    /// # Example
    /// ```
    /// use ttas::frames::PointMotion;
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// use ttas::{crane::Crane, statics::LineGeometry, tagline::taglines};
    /// let k = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
    /// let p = PointMotion::at_rest(k.jib_head.position - nalgebra::Vector3::z() * 1.2);
    /// let lines = taglines(&k.exits, &p).unwrap();
    /// let g = LineGeometry::from_lines(&nalgebra::Vector3::z(), &lines, 1e6).unwrap();
    /// assert!((g.direction(ttas::statics::Line::One) - lines[0].direction).norm() < 1e-15);
    /// ```
    pub fn from_lines(
        hoist: &Vector3<T>,
        lines: &[LineState<T>; 3],
        max_condition: T,
    ) -> Result<Self, StaticsError> {
        Self::from_directions(
            hoist,
            &[lines[0].direction, lines[1].direction, lines[2].direction],
            max_condition,
        )
    }

    /// From crane kinematics (positions of D and of the exits F, N, S) and the payload.
    ///
    /// Only positions are used; for a quasi-static check add the payload's acceleration to the
    /// load with [`Payload::with_inertia`].
    ///
    /// # Errors
    /// As [`LineGeometry::from_points`].
    ///
    /// # Example
    /// ```
    /// use ttas::frames::PointMotion;
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// use ttas::{crane::Crane, statics::LineGeometry};
    /// let k = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
    /// let p = PointMotion::at_rest(k.jib_head.position - nalgebra::Vector3::z() * 1.2);
    /// let g = LineGeometry::from_kinematics(&k, &p, 1e6).unwrap();
    /// assert!((g.hoist() - nalgebra::Vector3::z()).norm() < 1e-15);
    /// ```
    pub fn from_kinematics(
        kinematics: &CraneKinematics<T>,
        payload: &PointMotion<T>,
        max_condition: T,
    ) -> Result<Self, StaticsError> {
        Self::from_points(
            &kinematics.jib_head.position,
            &payload.position,
            &[
                kinematics.exits[0].position,
                kinematics.exits[1].position,
                kinematics.exits[2].position,
            ],
            max_condition,
        )
    }

    #[inline]
    fn build(h: Vector3<T>, e: [Vector3<T>; 3], max_condition: T) -> Result<Self, StaticsError> {
        check::positive("max_condition", max_condition)?;
        check::in_range(
            "max_condition",
            max_condition,
            0.0,
            Self::MAX_CONDITION_LIMIT,
        )?;
        if h.z <= T::zero() {
            return Err(StaticsError::PayloadAboveJibHead {
                elevation: to_f64(-h.z),
            });
        }
        let [e1, e2, e3] = e;
        let r1 = e2.cross(&e3);
        let r2 = e3.cross(&e1);
        let r3 = e1.cross(&e2);
        let det = e1.dot(&r1);
        // ‖E‖_F ‖adj E‖_F with a single square root.
        let num = ((e1.norm_squared() + e2.norm_squared() + e3.norm_squared())
            * (r1.norm_squared() + r2.norm_squared() + r3.norm_squared()))
        .sqrt();
        // κ_F = num/|det|; compared without dividing so that det = 0 needs no special case.
        // `det ≠ 0` also refuses `0 ≤ 0` (a zero column), which would divide by zero below.
        let well_conditioned = det != T::zero() && num <= max_condition * det.abs();
        if !well_conditioned {
            return Err(StaticsError::Singular {
                condition: to_f64(num) / to_f64(det.abs()),
                max_condition: to_f64(max_condition),
            });
        }
        let inv_det = T::one() / det;
        let inverse = Matrix3::from_rows(&[
            (r1 * inv_det).transpose(),
            (r2 * inv_det).transpose(),
            (r3 * inv_det).transpose(),
        ]);
        // A huge `max_condition` may admit a det so small that 1/det overflows.
        if !inverse.iter().all(|x| x.is_finite()) {
            return Err(StaticsError::Singular {
                condition: to_f64(num) / to_f64(det.abs()),
                max_condition: to_f64(max_condition),
            });
        }
        Ok(Self {
            hoist: h,
            directions: Matrix3::from_columns(&[e1, e2, e3]),
            inverse,
            condition: num / det.abs(),
        })
    }

    /// Hoist direction `h = (D − P)/|D − P|` (unit).
    #[must_use]
    pub fn hoist(&self) -> Vector3<T> {
        self.hoist
    }
    /// `E = [e1 e2 e3]`: the unit tagline pull directions as columns.
    #[must_use]
    pub fn directions(&self) -> Matrix3<T> {
        self.directions
    }
    /// Pull direction `e_i` of one tagline (unit).
    #[must_use]
    pub fn direction(&self, line: Line) -> Vector3<T> {
        self.directions.column(line.index()).into_owned()
    }
    /// Closed-form `E⁻¹` (adjugate over determinant).
    #[must_use]
    pub fn inverse(&self) -> Matrix3<T> {
        self.inverse
    }
    /// Frobenius condition number `κ_F = ‖E‖_F ‖E⁻¹‖_F` (≥ 3).
    #[must_use]
    pub fn condition(&self) -> T {
        self.condition
    }
}

/// A validated statics problem: geometry, load and bounds.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::statics::{TensionBounds, Feasibility, LineGeometry, StaticsProblem};
/// use ttas::payload::Payload;
/// let g = LineGeometry::from_directions(&Vector3::z(),
///     &[Vector3::new(1.0, 0.0, 1.0), Vector3::new(-1.0, -1.0, 1.0),
///       Vector3::new(-1.0, 1.0, 1.0)], 1e6).unwrap();
/// let p = StaticsProblem::new(g, Payload::paper(), TensionBounds::uniform(0.0, 500.0, 0.0).unwrap());
/// let Feasibility::Feasible(iv) = p.feasibility() else { panic!() };
/// let t = p.family().tensions(iv.hi);
/// assert!(p.residual(&t, iv.hi).norm() < 1e-9 * 245.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticsProblem<T: Scalar> {
    geometry: LineGeometry<T>,
    load: Payload<T>,
    bounds: TensionBounds<T>,
}

/// The one-parameter family `T(s) = a + s·b`, `F_R(s) = s` (parameter: the hoist tension \[N\]).
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// let f = ttas::statics::Family { offset: Vector3::new(1.0, 2.0, 3.0),
///                                 slope: Vector3::new(-1.0, 0.0, 1.0) };
/// assert_eq!(f.tensions(2.0), Vector3::new(-1.0, 2.0, 5.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Family<T: Scalar> {
    /// `a = E⁻¹ w`: the tensions at `F_R = 0` \[N\].
    pub offset: Vector3<T>,
    /// `b = −E⁻¹ h`: tension change per newton of hoist tension [N/N].
    pub slope: Vector3<T>,
}

impl<T: Scalar> Family<T> {
    /// Tagline tensions `a + s·b` at hoist tension `s` \[N\].
    #[inline]
    #[must_use]
    pub fn tensions(&self, hoist: T) -> Vector3<T> {
        self.offset + self.slope * hoist
    }
}

/// A non-empty feasible interval `[lo, hi]` of the hoist tension and its binding constraints.
///
/// # Example
/// ```
/// use ttas::statics::{Constraint, Interval, Line};
/// let iv = Interval { lo: 1.0, hi: 3.0, lower: Constraint::Hoist,
///                     upper: Constraint::Min(Line::One) };
/// assert_eq!(iv.width(), 2.0);
/// assert!(iv.contains(2.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Interval<T: Scalar> {
    /// Smallest feasible hoist tension `s_lo` \[N\].
    pub lo: T,
    /// Largest feasible hoist tension `s_hi` \[N\].
    pub hi: T,
    /// Constraint active at `lo` (violated just below it).
    pub lower: Constraint,
    /// Constraint active at `hi` (violated just above it).
    pub upper: Constraint,
}

impl<T: Scalar> Interval<T> {
    /// `hi − lo` \[N\].
    #[must_use]
    pub fn width(&self) -> T {
        self.hi - self.lo
    }
    /// Whether `lo ≤ s ≤ hi`.
    #[must_use]
    pub fn contains(&self, s: T) -> bool {
        self.lo <= s && s <= self.hi
    }
    /// `s` clamped into `[lo, hi]` (`lo` if `s` is NaN).
    #[must_use]
    pub fn clamp(&self, s: T) -> T {
        // `max` of RealField returns the non-NaN operand for f32/f64; guard anyway.
        if s >= self.lo {
            s.min(self.hi)
        } else {
            self.lo
        }
    }
}

/// Why the family has no feasible member: the largest lower bound exceeds the smallest upper
/// bound.
///
/// When `lower == upper` the constraint does not depend on the parameter (its line has
/// `b_i = 0`) and is violated for every member by `gap` \[N\].
///
/// # Example
/// ```
/// use ttas::statics::{Conflict, Constraint, Line};
/// let c = Conflict { lower: Constraint::Hoist, upper: Constraint::Min(Line::Two), gap: 3.5 };
/// assert!(c.gap > 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Conflict<T: Scalar> {
    /// The constraint giving the largest lower bound on `s`.
    pub lower: Constraint,
    /// The constraint giving the smallest upper bound on `s`.
    pub upper: Constraint,
    /// `s_lo − s_hi > 0` \[N\]; always finite: a gap beyond the float range (a bound at ±∞,
    /// from a line nearly perpendicular to its share of the load) saturates at the largest
    /// finite value of `T`.
    pub gap: T,
}

/// Whether a family has feasible members.
///
/// # Example
/// ```
/// use ttas::statics::{Constraint, Feasibility, Interval};
/// let f = Feasibility::Feasible(Interval { lo: 0.0, hi: 1.0, lower: Constraint::Hoist,
///                                          upper: Constraint::Hoist });
/// assert!(f.interval().is_some());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Feasibility<T: Scalar> {
    /// The feasible interval of the hoist tension.
    Feasible(Interval<T>),
    /// No member satisfies all bounds.
    Infeasible(Conflict<T>),
}

impl<T: Scalar> Feasibility<T> {
    /// The interval, if feasible.
    #[must_use]
    pub fn interval(&self) -> Option<Interval<T>> {
        match self {
            Feasibility::Feasible(iv) => Some(*iv),
            Feasibility::Infeasible(_) => None,
        }
    }
    /// Whether feasible.
    #[must_use]
    pub fn is_feasible(&self) -> bool {
        matches!(self, Feasibility::Feasible(_))
    }
}

/// Raw 1-D bounds on the parameter before the verdict.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RawBounds<T: Scalar> {
    pub(crate) lo: T,
    pub(crate) lower: Constraint,
    pub(crate) hi: T,
    pub(crate) upper: Constraint,
    /// A parameter-independent violation (`b_i = 0` and `a_i` outside its bounds).
    pub(crate) fixed: Option<(Constraint, T)>,
}

impl<T: Scalar> RawBounds<T> {
    #[inline]
    pub(crate) fn verdict(&self) -> Feasibility<T> {
        if let Some((c, gap)) = self.fixed {
            return Feasibility::Infeasible(Conflict {
                lower: c,
                upper: c,
                gap: saturate(gap),
            });
        }
        if self.lo <= self.hi {
            Feasibility::Feasible(Interval {
                lo: self.lo,
                hi: self.hi,
                lower: self.lower,
                upper: self.upper,
            })
        } else {
            Feasibility::Infeasible(Conflict {
                lower: self.lower,
                upper: self.upper,
                gap: saturate(self.lo - self.hi),
            })
        }
    }
}

/// A gap beyond the float range (a bound at ±∞: a line nearly perpendicular to its share of
/// the load, slope → 0) is reported as the largest finite value of `T`.
#[inline]
fn saturate<T: Scalar>(gap: T) -> T {
    if gap.is_finite() {
        gap
    } else {
        big()
    }
}

/// Lower and upper bound that line `i` puts on `s` for `T_i = k_i + s b_i`.
/// Returns `None` when `b_i = 0` (then the line does not bound `s`).
#[inline]
pub(crate) fn line_bounds<T: Scalar>(
    k: T,
    b: T,
    t_min: T,
    t_max: T,
    line: Line,
) -> Option<((T, Constraint), (T, Constraint))> {
    // One division per line. For a subnormal b, 1/b may overflow: a bound is then ±∞ (ordered
    // correctly) or NaN (0·∞), which every comparison in `raw_bounds` skips, so the interval
    // never becomes NaN.
    let r = T::one() / b;
    if b > T::zero() {
        Some((
            ((t_min - k) * r, Constraint::Min(line)),
            ((t_max - k) * r, Constraint::Max(line)),
        ))
    } else if b < T::zero() {
        Some((
            ((t_max - k) * r, Constraint::Max(line)),
            ((t_min - k) * r, Constraint::Min(line)),
        ))
    } else {
        None
    }
}

/// Largest finite value of `T` (upper bound before any line bounds `s`).
#[inline]
pub(crate) fn big<T: Scalar>() -> T {
    T::max_value().unwrap_or_else(|| lit(f64::MAX))
}

/// The 1-D feasible set of `s` for `T(s) = k + s·b` under `bounds` and `s ≥ F_R,min`.
#[inline]
pub(crate) fn raw_bounds<T: Scalar>(
    k: &Vector3<T>,
    b: &Vector3<T>,
    bounds: &TensionBounds<T>,
) -> RawBounds<T> {
    let mut r = RawBounds {
        lo: bounds.hoist_min,
        lower: Constraint::Hoist,
        // Never returned as is: with E invertible, b = −E⁻¹h ≠ 0, so some line sets `hi`.
        hi: big(),
        upper: Constraint::Hoist,
        fixed: None,
    };
    for line in Line::ALL {
        let i = line.index();
        let (ki, bi) = (k[i], b[i]);
        let (tmin, tmax) = (bounds.t_min[i], bounds.t_max[i]);
        match line_bounds(ki, bi, tmin, tmax, line) {
            Some(((lo, lc), (hi, hc))) => {
                if lo > r.lo {
                    r.lo = lo;
                    r.lower = lc;
                }
                if hi < r.hi {
                    r.hi = hi;
                    r.upper = hc;
                }
            }
            None => {
                if ki < tmin {
                    r.fixed = Some((Constraint::Min(line), tmin - ki));
                } else if ki > tmax {
                    r.fixed = Some((Constraint::Max(line), ki - tmax));
                }
            }
        }
    }
    r
}

/// The parameter `s` in `[lo, hi]` maximising the smallest slack of the seven constraints, and
/// that slack \[N\]. Closed form: the optimum of a concave piecewise-linear function in one
/// variable lies where an increasing slack meets a decreasing one (≤ 4 × 3 candidates).
#[inline]
pub(crate) fn max_margin<T: Scalar>(
    k: &Vector3<T>,
    b: &Vector3<T>,
    bounds: &TensionBounds<T>,
    iv: &Interval<T>,
) -> (T, T) {
    // Slacks σ(s) = α + β s. Increasing ones: hoist and one per line with b ≠ 0; decreasing:
    // one per line with b ≠ 0.
    let mut inc = [(T::zero(), T::zero()); 4];
    let mut dec = [(T::zero(), T::zero()); 3];
    let mut n_inc = 1;
    let mut n_dec = 0;
    inc[0] = (-bounds.hoist_min, T::one());
    for i in 0..3 {
        let (ki, bi) = (k[i], b[i]);
        let low = (ki - bounds.t_min[i], bi); // T_i − T_min
        let high = (bounds.t_max[i] - ki, -bi); // T_max − T_i
        if bi > T::zero() {
            inc[n_inc] = low;
            dec[n_dec] = high;
            n_inc += 1;
            n_dec += 1;
        } else if bi < T::zero() {
            inc[n_inc] = high;
            dec[n_dec] = low;
            n_inc += 1;
            n_dec += 1;
        }
    }
    // max_s min_k σ_k = min over (increasing i, decreasing j) of the value where σ_i = σ_j
    // (LP duality in one variable); the optimum lies inside the interval when it is non-empty.
    let mut best_s = iv.hi;
    let mut best = big::<T>();
    for &(ai, bi) in inc.iter().take(n_inc) {
        for &(aj, bj) in dec.iter().take(n_dec) {
            // ai + bi s = aj + bj s with bi > 0 > bj, so the denominator is > 0.
            let s = (aj - ai) / (bi - bj);
            let v = ai + bi * s;
            if v < best {
                best = v;
                best_s = s;
            }
        }
    }
    let s = iv.clamp(best_s);
    // The reported margin is evaluated at the returned point (also covers lines with b_i = 0).
    (s, bounds.margin(&(k + b * s), s))
}

impl<T: Scalar> StaticsProblem<T> {
    /// Combines validated parts.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, LineGeometry, StaticsProblem};
    /// use ttas::payload::Payload;
    /// let g = LineGeometry::from_directions(&Vector3::z(),
    ///     &[Vector3::x(), Vector3::new(-1.0, -1.0, 1.0), Vector3::new(-1.0, 1.0, 1.0)], 1e6)
    ///     .unwrap();
    /// let p = StaticsProblem::new(g, Payload::paper(), TensionBounds::uniform(0.0, 1e3, 0.0).unwrap());
    /// assert_eq!(p.load().mass(), 25.0);
    /// ```
    #[must_use]
    pub fn new(geometry: LineGeometry<T>, load: Payload<T>, bounds: TensionBounds<T>) -> Self {
        Self {
            geometry,
            load,
            bounds,
        }
    }

    /// The geometry.
    #[must_use]
    pub fn geometry(&self) -> &LineGeometry<T> {
        &self.geometry
    }
    /// The load.
    #[must_use]
    pub fn load(&self) -> &Payload<T> {
        &self.load
    }
    /// The bounds.
    #[must_use]
    pub fn bounds(&self) -> &TensionBounds<T> {
        &self.bounds
    }

    /// The one-parameter family `T(s) = E⁻¹w − s E⁻¹h`, `F_R = s`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, LineGeometry, StaticsProblem};
    /// use ttas::payload::Payload;
    /// let g = LineGeometry::from_directions(&Vector3::z(),
    ///     &[Vector3::x(), Vector3::new(-1.0, -1.0, 1.0), Vector3::new(-1.0, 1.0, 1.0)], 1e6)
    ///     .unwrap();
    /// let p = StaticsProblem::new(g, Payload::paper(), TensionBounds::uniform(0.0, 1e3, 0.0).unwrap());
    /// let f = p.family();
    /// // At F_R = m g the hoist carries everything: no tagline tension.
    /// assert!(f.tensions(245.0).norm() < 1e-12);
    /// ```
    #[must_use]
    pub fn family(&self) -> Family<T> {
        let inv = &self.geometry.inverse;
        Family {
            offset: inv * self.load.demand(),
            slope: -(inv * self.geometry.hoist),
        }
    }

    /// The feasible interval of the hoist tension with its binding constraints, or the
    /// conflict that empties it.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, Constraint, Feasibility, LineGeometry, StaticsProblem};
    /// use ttas::payload::Payload;
    /// let g = LineGeometry::from_directions(&Vector3::z(),
    ///     &[Vector3::x(), Vector3::new(-1.0, -1.0, 1.0), Vector3::new(-1.0, 1.0, 1.0)], 1e6)
    ///     .unwrap();
    /// // A pretension of 250 N per line lifts more than the 245 N payload: the hoist would push.
    /// let p = StaticsProblem::new(g, Payload::paper(), TensionBounds::uniform(250.0, 1e3, 0.0).unwrap());
    /// let Feasibility::Infeasible(c) = p.feasibility() else { panic!() };
    /// assert_eq!(c.lower, Constraint::Hoist);
    /// assert!(matches!(c.upper, Constraint::Min(_)));
    /// assert!(c.gap > 0.0);
    /// ```
    #[must_use]
    pub fn feasibility(&self) -> Feasibility<T> {
        let f = self.family();
        raw_bounds(&f.offset, &f.slope, &self.bounds).verdict()
    }

    /// The feasible hoist tension that maximises the smallest slack, with that slack \[N\]
    /// (`None` if infeasible).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, LineGeometry, StaticsProblem};
    /// use ttas::payload::Payload;
    /// let g = LineGeometry::from_directions(&Vector3::z(),
    ///     &[Vector3::x(), Vector3::new(-1.0, -1.0, 1.0), Vector3::new(-1.0, 1.0, 1.0)], 1e6)
    ///     .unwrap();
    /// let p = StaticsProblem::new(g, Payload::paper(), TensionBounds::uniform(0.0, 1e3, 0.0).unwrap());
    /// let (s, m) = p.best_margin().unwrap();
    /// assert!(m > 0.0 && s > 0.0);
    /// ```
    #[must_use]
    pub fn best_margin(&self) -> Option<(T, T)> {
        let f = self.family();
        let iv = raw_bounds(&f.offset, &f.slope, &self.bounds)
            .verdict()
            .interval()?;
        Some(max_margin(&f.offset, &f.slope, &self.bounds, &iv))
    }

    /// Equilibrium residual `E·T + F_R·h − w` \[N\] of a tension set.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, LineGeometry, StaticsProblem};
    /// use ttas::payload::Payload;
    /// let g = LineGeometry::from_directions(&Vector3::z(),
    ///     &[Vector3::x(), Vector3::new(-1.0, -1.0, 1.0), Vector3::new(-1.0, 1.0, 1.0)], 1e6)
    ///     .unwrap();
    /// let p = StaticsProblem::new(g, Payload::paper(), TensionBounds::uniform(0.0, 1e3, 0.0).unwrap());
    /// assert!(p.residual(&Vector3::zeros(), 245.0).norm() < 1e-12);
    /// ```
    #[must_use]
    pub fn residual(&self, tensions: &Vector3<T>, hoist: T) -> Vector3<T> {
        self.geometry.directions * tensions + self.geometry.hoist * hoist - self.load.demand()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hoist direction with a component at the bottom of the float range puts one line's
    /// bound beyond it (slope ≈ 1e-308 in f64, 1e-38 in f32): the conflict's gap saturates at
    /// the largest finite value instead of being ∞.
    #[test]
    fn gap_is_finite_when_a_bound_overflows() {
        fn check<T: Scalar>(tiny: f64) {
            let h = Vector3::new(T::one(), T::one(), lit(tiny));
            let dirs = [Vector3::x(), Vector3::y(), Vector3::z()];
            let g = LineGeometry::from_directions(&h, &dirs, lit(1e6)).unwrap();
            let bounds = TensionBounds::uniform(lit(5.0), lit(150.0), T::zero()).unwrap();
            let p = StaticsProblem::new(g, crate::payload::Payload::paper(), bounds);
            match p.feasibility() {
                Feasibility::Infeasible(c) => assert!(c.gap.is_finite() && c.gap > T::zero()),
                Feasibility::Feasible(iv) => assert!(iv.lo.is_finite() && iv.hi.is_finite()),
            }
            if let Some((s, m)) = p.best_margin() {
                assert!(s.is_finite() && m.is_finite());
            }
        }
        check::<f64>(1e-308);
        check::<f64>(5e-324);
        check::<f32>(1e-38);
        check::<f32>(1e-45);
        // The f64 case is the saturating one.
        let h = Vector3::new(1.0_f64, 1.0, 1e-308);
        let g = LineGeometry::from_directions(&h, &[Vector3::x(), Vector3::y(), Vector3::z()], 1e6)
            .unwrap();
        let p = StaticsProblem::new(
            g,
            crate::payload::Payload::paper(),
            TensionBounds::uniform(5.0, 150.0, 0.0).unwrap(),
        );
        let Feasibility::Infeasible(c) = p.feasibility() else {
            panic!("expected a conflict")
        };
        assert_eq!(c.gap.to_bits(), f64::MAX.to_bits());
    }

    /// A line with `b_i = 0` does not bound `s`; if its fixed tension violates a bound, the
    /// conflict names that constraint twice and the gap is the violation.
    #[test]
    fn parameter_free_line() {
        let k = Vector3::new(10.0_f64, 5.0, 5.0);
        let b = Vector3::new(0.0, -1.0, -1.0);
        let ok = TensionBounds::uniform(0.0, 100.0, 0.0).unwrap();
        let Feasibility::Feasible(iv) = raw_bounds(&k, &b, &ok).verdict() else {
            panic!()
        };
        assert_eq!((iv.lo, iv.hi), (0.0, 5.0));
        assert_eq!(iv.lower, Constraint::Hoist);
        assert_eq!(iv.upper, Constraint::Min(Line::Two));
        let high_min = TensionBounds::new([20.0, 0.0, 0.0], [100.0; 3], 0.0).unwrap();
        let Feasibility::Infeasible(c) = raw_bounds(&k, &b, &high_min).verdict() else {
            panic!()
        };
        assert_eq!(
            (c.lower, c.upper),
            (Constraint::Min(Line::One), Constraint::Min(Line::One))
        );
        assert!((c.gap - 10.0).abs() < 1e-15);
    }

    /// Max-margin on a hand case: T1 = 10 − s, T2 = T3 = s on [0, 10] with bounds [0, 100]:
    /// the smallest slack is min(10 − s, s), maximal (5) at s = 5.
    #[test]
    fn max_margin_hand_case() {
        let k = Vector3::new(10.0_f64, 0.0, 0.0);
        let b = Vector3::new(-1.0, 1.0, 1.0);
        let bounds = TensionBounds::uniform(0.0, 100.0, 0.0).unwrap();
        let iv = raw_bounds(&k, &b, &bounds).verdict().interval().unwrap();
        let (s, m) = max_margin(&k, &b, &bounds, &iv);
        assert!((s - 5.0).abs() < 1e-12 && (m - 5.0).abs() < 1e-12);
    }

    /// κ_F of an orthonormal frame is exactly 3 (‖E‖_F = ‖E⁻¹‖_F = √3).
    #[test]
    fn condition_of_orthonormal_frame() {
        let g = LineGeometry::from_directions(
            &Vector3::new(0.0_f64, 1.0, 1.0),
            &[Vector3::x(), Vector3::y(), Vector3::z()],
            1e6,
        )
        .unwrap();
        assert!((g.condition() - 3.0).abs() < 1e-12);
        assert_eq!(g.inverse(), Matrix3::identity());
    }
}
