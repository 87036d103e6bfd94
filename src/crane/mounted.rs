//! The fast path for a crane whose frame is fixed in the ship: its points in ship coordinates,
//! computed once, carried by the ship's motion.

use nalgebra::{ArrayStorage, Matrix4x3, Vector3};

use crate::frames::{FrameMotion, PointMotion};
use crate::scalar::{lit, Scalar};
use crate::ship::ShipMotion;
use crate::tagline::lengths_and_rates_rows;

use super::{ChainOrder, Crane};

/// A crane at a fixed configuration whose frame moves with the ship: its jib head D and exit
/// points F, N, S are expressed in ship coordinates once, at construction, so that each state
/// costs only the ship's rotation and the rigid-body transport
///
/// ```text
/// r = 0P1 + R p,   ṙ = 0Ṗ1 + ω×Rp + R ṗ,   r̈ = 0P̈1 + α×Rp + ω×(ω×Rp) + 2ω×Rṗ + R p̈
/// ```
///
/// (paper Eq. 25–27 with `p`, `ṗ`, `p̈` the point's motion relative to the ship, from the slew and
/// luff rates; all zero for the paper's fixed crane). Possible for the deck chain, and for the
/// paper chain when the crane does not slew (`θ2z = θ̇2z = θ̈2z = 0`, the paper's cases): with a
/// slew, the paper chain's crane frame `Rz(θ2z)·R_ship` is not fixed in the ship.
///
/// Results equal [`Crane::kinematics`] to rounding (`tests/it/frames.rs`).
///
/// # Example
/// ```
/// use ttas::crane::{Crane, MountedCrane};
/// use ttas::crane::CraneConfig;
/// use ttas::ship::ShipMotion;
/// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
/// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
/// let (d, exits) = mounted.kinematics(&ship);
/// let general = Crane::paper().kinematics(&ship);
/// assert!((d.acceleration - general.jib_head.acceleration).norm() < 1e-14);
/// assert!((exits[1].velocity - general.exits[1].velocity).norm() < 1e-14);
/// // A slewed crane on the paper chain is not fixed in the ship:
/// assert!(MountedCrane::new(Crane::paper().with_config(CraneConfig::new(0.3, 0.7).unwrap())).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MountedCrane<T: Scalar> {
    crane: Crane<T>,
    /// D, F, N, S relative to the ship frame (origin O1, ship axes).
    points: [PointMotion<T>; 4],
    /// `F − D`, `N − D`, `S − D` in ship axes (the tagline exits seen from the jib head).
    offsets: [Vector3<T>; 3],
    /// `points` as coordinate rows `[x, y, z][D, F, N, S]`: position, velocity, acceleration.
    rows: [[[T; 4]; 3]; 3],
    /// Whether the points move relative to the ship (non-zero slew or luff rates).
    moving: bool,
}

impl<T: Scalar> MountedCrane<T> {
    /// Mounts `crane` at `config`; `None` when its frame is not fixed in the ship (the paper
    /// chain with a non-zero slew angle, rate or acceleration).
    ///
    /// # Example
    /// See [`MountedCrane`].
    #[must_use]
    pub fn new(crane: Crane<T>) -> Option<Self> {
        let config = &crane.config;
        let ship_fixed = crane.order == ChainOrder::Deck
            || (config.slew.is_zero() && config.slew_rate.is_zero() && config.slew_acc.is_zero());
        if !ship_fixed {
            return None;
        }
        // The general chain with the ship at rest at the inertial origin: ship coordinates.
        let k = crane.kinematics(&ShipMotion::at_rest());
        let points = [k.jib_head, k.exits[0], k.exits[1], k.exits[2]];
        let moving = points.iter().any(|p| {
            !(p.velocity.iter().all(|x| x.is_zero()) && p.acceleration.iter().all(|x| x.is_zero()))
        });
        let offsets = [1, 2, 3].map(|k| points[k].position - points[0].position);
        let row = |f: fn(&PointMotion<T>) -> Vector3<T>| {
            [0, 1, 2].map(|c| [0, 1, 2, 3].map(|i| f(&points[i])[c]))
        };
        let rows = [
            row(|p| p.position),
            row(|p| p.velocity),
            row(|p| p.acceleration),
        ];
        Some(Self {
            crane,
            points,
            offsets,
            rows,
            moving,
        })
    }

    /// The crane.
    ///
    /// # Example
    /// ```
    /// # use ttas::crane::{Crane, MountedCrane}; use ttas::crane::CraneConfig;
    /// let m = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// assert_eq!(*m.crane(), Crane::paper());
    /// assert_eq!(*m.crane().config(), CraneConfig::paper());
    /// ```
    #[must_use]
    pub fn crane(&self) -> &Crane<T> {
        &self.crane
    }

    /// Inertial motion of a ship-frame point `p` (index into `points`); `MOVING` adds the
    /// terms of the point's motion relative to the ship. The flag is a const parameter so each
    /// caller branches once and every point's code is straight-line (a per-point branch costs a
    /// measurable share of the RHS; `docs/benchmarks.md`, "Design decisions").
    #[inline(always)]
    fn carry<const MOVING: bool>(&self, ship: &FrameMotion<T>, k: usize) -> PointMotion<T> {
        let p = &self.points[k];
        let r = &ship.rotation;
        let o = &ship.origin;
        let rp = r * p.position;
        let w_rp = ship.omega.cross(&rp);
        let mut m = PointMotion {
            position: o.position + rp,
            velocity: o.velocity + w_rp,
            acceleration: o.acceleration + ship.alpha.cross(&rp) + ship.omega.cross(&w_rp),
        };
        if MOVING {
            let rv = r * p.velocity;
            m.velocity += rv;
            m.acceleration += ship.omega.cross(&rv) * lit::<T>(2.0) + r * p.acceleration;
        }
        m
    }

    /// Jib head D and exits F, N, S (position, velocity, acceleration, inertial) for a ship
    /// motion, point by point: [`MountedCrane::points`] read back as [`PointMotion`]s.
    ///
    /// # Example
    /// See [`MountedCrane`].
    #[inline]
    #[must_use]
    pub fn kinematics(&self, ship: &ShipMotion<T>) -> (PointMotion<T>, [PointMotion<T>; 3]) {
        let p = self.points(ship);
        (p.jib_head(), p.exits())
    }

    /// Jib head D (position, velocity, acceleration, inertial) and the exits seen from it,
    /// `Q_i − D` (inertial axes) for `Q_i = F, N, S`: the ship's translation cancels from the
    /// differences, so a right-hand side that needs the tagline vectors
    /// `Q_i − P = (Q_i − D) − l·u` never forms the exits' absolute positions.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, MountedCrane};
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
    /// let (d, exits) = mounted.kinematics(&ship);
    /// let (d2, offsets) = mounted.jib_head_and_exit_offsets(&ship.frame());
    /// assert!((d.acceleration - d2.acceleration).norm() < 1e-14);
    /// for (q, o) in exits.iter().zip(&offsets) {
    ///     assert!((q.position - d.position - o).norm() < 1e-14);
    /// }
    /// ```
    #[inline(always)]
    #[must_use]
    pub fn jib_head_and_exit_offsets(
        &self,
        ship: &FrameMotion<T>,
    ) -> (PointMotion<T>, [Vector3<T>; 3]) {
        let r = &ship.rotation;
        let d = if self.moving {
            self.carry::<true>(ship, 0)
        } else {
            self.carry::<false>(ship, 0)
        };
        (d, self.offsets.map(|o| r * o))
    }

    /// [`MountedCrane::jib_head_and_exit_offsets`] with the offsets' rates `d(Q_i − D)/dt`
    /// (inertial axes): `ω × R(q_i − d)`, plus `R(q̇_i − ḋ)` when the crane slews or luffs. What
    /// a right-hand side needs for the tagline length rates
    /// `L̇_i = e_i·(d(Q_i − D)/dt − (Ṗ − Ḋ))`, without the exits' absolute motion.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, MountedCrane};
    /// use ttas::ship::ShipMotion;
    /// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
    /// let (d, exits) = mounted.kinematics(&ship);
    /// let (_, _, rates) = mounted.jib_head_exit_offsets_and_rates(&ship.frame());
    /// for (q, r) in exits.iter().zip(&rates) {
    ///     assert!((q.velocity - d.velocity - r).norm() < 1e-14);
    /// }
    /// ```
    #[inline(always)]
    #[must_use]
    pub fn jib_head_exit_offsets_and_rates(
        &self,
        ship: &FrameMotion<T>,
    ) -> (PointMotion<T>, [Vector3<T>; 3], [Vector3<T>; 3]) {
        let (d, offsets) = self.jib_head_and_exit_offsets(ship);
        let mut rates = offsets.map(|o| ship.omega.cross(&o));
        if self.moving {
            for (k, rate) in rates.iter_mut().enumerate() {
                *rate += ship.rotation * (self.points[k + 1].velocity - self.points[0].velocity);
            }
        }
        (d, offsets, rates)
    }

    /// Inertial position, velocity and acceleration of D, F, N, S for a ship motion, as the
    /// rows of a [`CranePoints`]: the same quantities as [`MountedCrane::kinematics`] (equal to
    /// rounding, `tests/it/frames.rs`), computed with the four points side by side.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, MountedCrane};
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
    /// let points = mounted.points(&ship);
    /// let (d, exits) = mounted.kinematics(&ship);
    /// assert!((points.jib_head().acceleration - d.acceleration).norm() < 1e-14);
    /// assert!((points.exits()[2].velocity - exits[2].velocity).norm() < 1e-14);
    /// ```
    #[inline]
    #[must_use]
    pub fn points(&self, ship: &ShipMotion<T>) -> CranePoints<T> {
        let mut out = CranePoints::zeros();
        self.points_to(ship, &mut out);
        out
    }

    /// [`MountedCrane::points`] written into `out` (as nalgebra's `*_to` methods): a control
    /// loop keeps one [`CranePoints`] and the 36 values are stored once, not returned and copied.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{CranePoints, Crane, MountedCrane};
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let mut out = CranePoints::zeros();
    /// mounted.points_to(&ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3), &mut out);
    /// assert!(out.position.row(0).norm() > 1.0); // D, over a metre from the ship origin
    /// ```
    #[inline]
    pub fn points_to(&self, ship: &ShipMotion<T>, out: &mut CranePoints<T>) {
        let [p, v, a] = self.transport(&ship.frame());
        *out = CranePoints::from_rows(p, v, a);
    }

    /// [`MountedCrane::points_to`] and [`CranePoints::line_lengths_and_rates`] in one pass:
    /// the lines are formed from the points while they are in registers. `out` holds the
    /// points whatever the result.
    ///
    /// # Errors
    /// As [`CranePoints::line_lengths_and_rates`].
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{CranePoints, Crane, MountedCrane};
    /// use ttas::frames::PointMotion;
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
    /// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
    /// let mut out = CranePoints::zeros();
    /// let payload = PointMotion::at_rest(nalgebra::Vector3::new(1.0, 0.0, 0.5));
    /// let (lengths, rates) = mounted.points_and_lines_to(&ship, &payload, &mut out).unwrap();
    /// assert_eq!((lengths, rates), out.line_lengths_and_rates(&payload).unwrap());
    /// ```
    #[inline]
    pub fn points_and_lines_to(
        &self,
        ship: &ShipMotion<T>,
        payload: &PointMotion<T>,
        out: &mut CranePoints<T>,
    ) -> Result<([T; 4], [T; 4]), crate::tagline::KinematicsError> {
        let [p, v, a] = self.transport(&ship.frame());
        *out = CranePoints::from_rows(p, v, a);
        match lengths_and_rates_rows(&p, &v, payload) {
            Some(lines) => Ok(lines),
            None => out.diagnose_lines(payload),
        }
    }

    /// Position, velocity, acceleration rows of D, F, N, S for a ship frame.
    #[inline(always)]
    fn transport(&self, f: &FrameMotion<T>) -> [[[T; 4]; 3]; 3] {
        if self.moving {
            self.points_rows::<true>(f)
        } else {
            self.points_rows::<false>(f)
        }
    }

    /// The transport of [`MountedCrane::points_to`], one loop over the four points per formula
    /// (the compiler runs each on SIMD pairs).
    // Index loops on purpose: the point index is the lane the compiler vectorises over.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn points_rows<const MOVING: bool>(&self, f: &FrameMotion<T>) -> [[[T; 4]; 3]; 3] {
        // Plain arrays indexed [coordinate][point]: each statement is then the same operation
        // on the four points, which the compiler packs into SIMD pairs.
        let m = &f.rotation;
        let r: [[T; 3]; 3] = [0, 1, 2].map(|k| [m[(k, 0)], m[(k, 1)], m[(k, 2)]]);
        let w = [f.omega.x, f.omega.y, f.omega.z];
        let al = [f.alpha.x, f.alpha.y, f.alpha.z];
        let rotate = |q: &[[T; 4]; 3]| {
            let mut out = [[T::zero(); 4]; 3];
            for i in 0..4 {
                for k in 0..3 {
                    out[k][i] = r[k][0] * q[0][i] + r[k][1] * q[1][i] + r[k][2] * q[2][i];
                }
            }
            out
        };
        // u × p for every point: p as coordinate rows.
        let cross = |u: &[T; 3], p: &[[T; 4]; 3]| {
            let mut out = [[T::zero(); 4]; 3];
            for i in 0..4 {
                out[0][i] = u[1] * p[2][i] - u[2] * p[1][i];
                out[1][i] = u[2] * p[0][i] - u[0] * p[2][i];
                out[2][i] = u[0] * p[1][i] - u[1] * p[0][i];
            }
            out
        };
        let add = |a: &mut [[T; 4]; 3], b: &[[T; 4]; 3]| {
            for i in 0..4 {
                for k in 0..3 {
                    a[k][i] += b[k][i];
                }
            }
        };
        let rp = rotate(&self.rows[0]);
        let mut vel = cross(&w, &rp);
        let mut acc = cross(&al, &rp);
        add(&mut acc, &cross(&w, &vel));
        if MOVING {
            // The points' motion relative to the ship: R ṗ, and 2 ω × R ṗ + R p̈.
            let rv = rotate(&self.rows[1]);
            let coriolis = cross(&w, &rv);
            add(&mut vel, &rv);
            add(&mut acc, &coriolis);
            add(&mut acc, &coriolis);
            add(&mut acc, &rotate(&self.rows[2]));
        }
        let o = &f.origin;
        let shift = |mut a: [[T; 4]; 3], by: &Vector3<T>| {
            let c = [by.x, by.y, by.z];
            for i in 0..4 {
                for k in 0..3 {
                    a[k][i] += c[k];
                }
            }
            a
        };
        [
            shift(rp, &o.position),
            shift(vel, &o.velocity),
            shift(acc, &o.acceleration),
        ]
    }
}

/// Inertial motion of the jib head D and the tagline exits F, N, S, with the points as rows
/// (in that order) and the coordinates x, y, z as columns. The storage is column-major, so each
/// coordinate of the four points is contiguous: the layout [`MountedCrane::points_to`] computes
/// in (four points per formula) and [`CranePoints::line_lengths_and_rates`] reads.
///
/// # Example
/// ```
/// use ttas::crane::{CranePoints, Crane, MountedCrane};
/// use ttas::frames::PointMotion;
/// use ttas::crane::CraneConfig;
/// use ttas::ship::ShipMotion;
/// let mounted = MountedCrane::new(Crane::<f64>::paper()).unwrap();
/// let points = mounted.points(&ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3));
/// let d = points.jib_head();
/// let payload = PointMotion::at_rest(d.position - nalgebra::Vector3::z() * 1.2);
/// let (lengths, rates) = points.line_lengths_and_rates(&payload).unwrap();
/// assert!(lengths.iter().all(|&l| l > 0.1) && rates.iter().all(|r| r.is_finite()));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CranePoints<T: Scalar> {
    /// Positions \[m\]: row `i` is point `i` (D, F, N, S).
    pub position: Matrix4x3<T>,
    /// Velocities \[m/s\].
    pub velocity: Matrix4x3<T>,
    /// Accelerations \[m/s²\].
    pub acceleration: Matrix4x3<T>,
}

impl<T: Scalar> CranePoints<T> {
    /// All zero (a buffer for [`MountedCrane::points_to`]).
    ///
    /// # Example
    /// ```
    /// let p = ttas::crane::CranePoints::<f32>::zeros();
    /// assert_eq!(p.position.sum(), 0.0);
    /// ```
    #[must_use]
    pub fn zeros() -> Self {
        Self {
            position: Matrix4x3::zeros(),
            velocity: Matrix4x3::zeros(),
            acceleration: Matrix4x3::zeros(),
        }
    }

    /// Point `i` (0 = D, 1 = F, 2 = N, 3 = S) as a [`PointMotion`]; `None` for `i > 3`.
    ///
    /// # Example
    /// ```
    /// let p = ttas::crane::CranePoints::<f64>::zeros();
    /// assert_eq!(p.point(2).unwrap().velocity, nalgebra::Vector3::zeros());
    /// assert!(p.point(4).is_none());
    /// ```
    #[must_use]
    pub fn point(&self, i: usize) -> Option<PointMotion<T>> {
        (i < 4).then(|| self.row(i))
    }

    /// The jib head D.
    ///
    /// # Example
    /// See [`CranePoints`].
    #[must_use]
    pub fn jib_head(&self) -> PointMotion<T> {
        self.row(0)
    }

    /// The tagline exits F, N, S.
    ///
    /// # Example
    /// ```
    /// let p = ttas::crane::CranePoints::<f64>::zeros();
    /// assert_eq!(p.exits().len(), 3);
    /// ```
    #[must_use]
    pub fn exits(&self) -> [PointMotion<T>; 3] {
        [self.row(1), self.row(2), self.row(3)]
    }

    /// Row `i < 4`.
    fn row(&self, i: usize) -> PointMotion<T> {
        PointMotion {
            position: self.position.row(i).transpose(),
            velocity: self.velocity.row(i).transpose(),
            acceleration: self.acceleration.row(i).transpose(),
        }
    }

    /// Lengths `L_i = |Q_i − P|` and rates `L̇_i = (Q_i − P)·(Q̇_i − Ṗ)/L_i` of the lines from
    /// the payload `P` to D (the hoist rope: `l`, `l̇`), F, N and S (the three taglines, Eq.
    /// 15–16), in that order: the four points at once, two SIMD pairs per formula.
    ///
    /// # Errors
    /// As [`crate::tagline::length_and_rate`], for the first line that fails (D's first: a
    /// payload at the jib head is an error too):
    /// [`KinematicsError::NonFinite`](crate::tagline::KinematicsError::NonFinite),
    /// [`KinematicsError::ZeroLength`](crate::tagline::KinematicsError::ZeroLength) below
    /// [`crate::tagline::MIN_LINE_LENGTH`],
    /// [`KinematicsError::Overflow`](crate::tagline::KinematicsError::Overflow).
    ///
    /// # Example
    /// See [`CranePoints`].
    #[inline]
    pub fn line_lengths_and_rates(
        &self,
        payload: &PointMotion<T>,
    ) -> Result<([T; 4], [T; 4]), crate::tagline::KinematicsError> {
        let rows = |m: &Matrix4x3<T>| m.data.0;
        match lengths_and_rates_rows(&rows(&self.position), &rows(&self.velocity), payload) {
            Some(lines) => Ok(lines),
            None => self.diagnose_lines(payload),
        }
    }

    /// From coordinate rows `[x, y, z][D, F, N, S]`.
    #[inline(always)]
    fn from_rows(p: [[T; 4]; 3], v: [[T; 4]; 3], a: [[T; 4]; 3]) -> Self {
        Self {
            position: Matrix4x3::from_data(ArrayStorage(p)),
            velocity: Matrix4x3::from_data(ArrayStorage(v)),
            acceleration: Matrix4x3::from_data(ArrayStorage(a)),
        }
    }

    /// The error of the first failing line, by the scalar function (same errors, same order).
    #[cold]
    #[inline(never)]
    pub(crate) fn diagnose_lines(
        &self,
        payload: &PointMotion<T>,
    ) -> Result<([T; 4], [T; 4]), crate::tagline::KinematicsError> {
        let mut out = ([T::zero(); 4], [T::zero(); 4]);
        let [f, n, s] = self.exits();
        for (k, point) in [self.jib_head(), f, n, s].iter().enumerate() {
            let (l, r) = crate::tagline::length_and_rate(point, payload)?;
            out.0[k] = l;
            out.1[k] = r;
        }
        Ok(out)
    }
}
