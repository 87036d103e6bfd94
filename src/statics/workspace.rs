//! The statically holdable workspace: for payload offsets around the hanging position, whether
//! the payload can be held within the tension bounds, the width of the feasible hoist-tension
//! interval and the best margin (paper §4.3; `docs/model.md` §6).
//!
//! # Offsets (this crate's choice)
//! The payload stays on the sphere of radius `l` (hoist rope length) about the jib head `D`,
//! i.e. it is swung out, not hoisted. A horizontal inertial offset `(dx, dy)` with
//! `r² = dx² + dy² < l²` places it at
//!
//! ```text
//! P(dx, dy) = D + (dx, dy, −√(l² − r²))
//! ```
//!
//! `(0, 0)` is the plumb hanging position. Offsets with `r ≥ l` are [`Cell::Unreachable`].
//!
//! # Margin
//! For a holdable offset the *margin* is `max over s ∈ [s_lo, s_hi] of min_k σ_k(s)` \[N\], the
//! largest smallest slack `σ_k` of the seven bounds (see [`super::TensionBounds::slacks`]) over the
//! family: how far the best tension set stays from every bound.

use nalgebra::Vector3;

use super::{
    max_margin, raw_bounds, Conflict, Feasibility, Interval, LineGeometry, StaticsError,
    StaticsProblem, TensionBounds,
};
use crate::crane::CraneKinematics;
use crate::payload::Payload;
use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::{check, ParamError};

/// The statics of one offset.
///
/// # Example
/// ```
/// use ttas::statics::Cell;
/// assert!(Cell::<f64>::Unreachable.margin().is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<T: Scalar> {
    /// The payload can be held.
    Holdable {
        /// Feasible hoist-tension interval.
        interval: Interval<T>,
        /// Best margin \[N\] (see the [module docs](self)).
        margin: T,
        /// Hoist tension at which the best margin is reached \[N\].
        hoist: T,
    },
    /// No tension set within the bounds holds the payload here.
    Infeasible(Conflict<T>),
    /// The offset is outside the rope's reach (`dx² + dy² ≥ l²`).
    Unreachable,
    /// The geometry is degenerate here (coplanar taglines, payload at an exit, …).
    Degenerate(StaticsError),
}

impl<T: Scalar> Cell<T> {
    /// Whether the payload can be held.
    #[must_use]
    pub fn is_holdable(&self) -> bool {
        matches!(self, Cell::Holdable { .. })
    }
    /// Best margin \[N\] if holdable, minus the gap if infeasible, `None` otherwise.
    #[must_use]
    pub fn margin(&self) -> Option<T> {
        match self {
            Cell::Holdable { margin, .. } => Some(*margin),
            Cell::Infeasible(c) => Some(-c.gap),
            Cell::Unreachable | Cell::Degenerate(_) => None,
        }
    }
    /// Width of the feasible interval \[N\] if holdable.
    #[must_use]
    pub fn width(&self) -> Option<T> {
        match self {
            Cell::Holdable { interval, .. } => Some(interval.width()),
            _ => None,
        }
    }
}

/// A rectangular grid of offsets `(dx, dy)` \[m\], row-major (`index = iy·nx + ix`).
///
/// # Example
/// ```
/// let g = ttas::statics::Grid::new(-1.0, 1.0, 3, 0.0, 2.0, 2).unwrap();
/// assert_eq!(g.len(), 6);
/// assert_eq!(g.point(4), Some((0.0, 2.0)));
/// assert_eq!(g.point(6), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid<T: Scalar> {
    x_min: T,
    x_max: T,
    nx: usize,
    y_min: T,
    y_max: T,
    ny: usize,
}

impl<T: Scalar> Grid<T> {
    /// `nx × ny` points spanning `[x_min, x_max] × [y_min, y_max]` inclusive (a single point per
    /// axis sits at the centre).
    ///
    /// # Errors
    /// [`ParamError`]: non-finite limits or limits beyond
    /// `±`[`MAX_POSITION`](crate::validate::MAX_POSITION) (1e7 m, so the extent and the
    /// spacing stay finite), `x_min > x_max` (or y), `nx` or `ny` outside `[1, 1e6]`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::statics::Grid::new(1.0, 0.0, 3, 0.0, 1.0, 3).is_err());
    /// ```
    pub fn new(
        x_min: T,
        x_max: T,
        nx: usize,
        y_min: T,
        y_max: T,
        ny: usize,
    ) -> Result<Self, ParamError> {
        for (field, v) in [
            ("x_min", x_min),
            ("x_max", x_max),
            ("y_min", y_min),
            ("y_max", y_max),
        ] {
            check::magnitude(field, v, crate::validate::MAX_POSITION)?;
        }
        for (field, lo, hi) in [("x_min", x_min, x_max), ("y_min", y_min, y_max)] {
            if lo > hi {
                return Err(ParamError::Inconsistent {
                    field,
                    value: to_f64(lo),
                    other: if field == "x_min" { "x_max" } else { "y_max" },
                    other_value: to_f64(hi),
                });
            }
        }
        for (field, n) in [("nx", nx), ("ny", ny)] {
            if !(1..=1_000_000).contains(&n) {
                return Err(ParamError::OutOfRange {
                    field,
                    value: n as f64,
                    min: 1.0,
                    max: 1e6,
                });
            }
        }
        Ok(Self {
            x_min,
            x_max,
            nx,
            y_min,
            y_max,
            ny,
        })
    }

    /// Number of points `nx·ny`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }
    /// Always `false` (a grid has at least one point).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Points per axis `(nx, ny)`.
    #[must_use]
    pub fn shape(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    fn axis(lo: T, hi: T, n: usize, i: usize) -> T {
        if n <= 1 {
            (lo + hi) * lit::<T>(0.5)
        } else {
            lo + (hi - lo) * lit::<T>(i as f64 / (n - 1) as f64)
        }
    }

    /// Spacing `(Δx, Δy)` \[m\] (the full extent for a single point per axis).
    #[must_use]
    pub fn spacing(&self) -> (T, T) {
        let d = |lo: T, hi: T, n: usize| {
            if n <= 1 {
                hi - lo
            } else {
                (hi - lo) / lit::<T>((n - 1) as f64)
            }
        };
        (
            d(self.x_min, self.x_max, self.nx),
            d(self.y_min, self.y_max, self.ny),
        )
    }

    /// The offset of point `index`, or `None` past the end.
    #[must_use]
    pub fn point(&self, index: usize) -> Option<(T, T)> {
        if index >= self.len() {
            return None;
        }
        let (ix, iy) = (index % self.nx, index / self.nx);
        Some((
            Self::axis(self.x_min, self.x_max, self.nx, ix),
            Self::axis(self.y_min, self.y_max, self.ny, iy),
        ))
    }
}

/// Crane state, rope length, load and bounds for workspace queries.
///
/// # Example
/// ```
/// use ttas::crane::CraneConfig;
/// use ttas::ship::ShipMotion;
/// use ttas::crane::Crane;
/// use ttas::statics::{TensionBounds, Workspace};
/// use ttas::payload::Payload;
/// let k = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
/// let ws = Workspace::from_kinematics(&k, 1.2, Payload::paper(),
///                                     TensionBounds::uniform(0.0, 300.0, 0.0).unwrap(), 1e6).unwrap();
/// assert!(ws.cell(0.0, 0.0).is_holdable());
/// assert!(!ws.cell(1.3, 0.0).is_holdable());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace<T: Scalar> {
    jib_head: Vector3<T>,
    exits: [Vector3<T>; 3],
    rope_length: T,
    load: Payload<T>,
    bounds: TensionBounds<T>,
    max_condition: T,
}

impl<T: Scalar> Workspace<T> {
    /// From inertial points \[m\], the hoist rope length `l` \[m\] in
    /// `[`[`MIN_ROPE_LENGTH`](crate::payload::MIN_ROPE_LENGTH)`,`
    /// [`MAX_ROPE_LENGTH`](crate::payload::MAX_ROPE_LENGTH)`]` (1 mm … 1 km, the hoist's range:
    /// `l²` stays finite in `f32`), load, bounds and the condition limit (see
    /// [`LineGeometry`]).
    ///
    /// # Errors
    /// [`StaticsError::NonFinite`] (`jib_head`, `exits`), [`StaticsError::Param`]
    /// (`rope_length`, `max_condition`).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, Workspace};
    /// use ttas::payload::Payload;
    /// let e = Workspace::new(Vector3::zeros(), [Vector3::x(); 3], -1.0, Payload::paper(),
    ///                        TensionBounds::uniform(0.0, 1.0, 0.0).unwrap(), 1e6);
    /// assert!(e.is_err());
    /// ```
    pub fn new(
        jib_head: Vector3<T>,
        exits: [Vector3<T>; 3],
        rope_length: T,
        load: Payload<T>,
        bounds: TensionBounds<T>,
        max_condition: T,
    ) -> Result<Self, StaticsError> {
        super::finite_vec("jib_head", &jib_head)?;
        for q in &exits {
            super::finite_vec("exits", q)?;
        }
        check::positive("rope_length", rope_length)?;
        check::in_range(
            "rope_length",
            rope_length,
            crate::payload::MIN_ROPE_LENGTH,
            crate::payload::MAX_ROPE_LENGTH,
        )?;
        check::positive("max_condition", max_condition)?;
        Ok(Self {
            jib_head,
            exits,
            rope_length,
            load,
            bounds,
            max_condition,
        })
    }

    /// From crane kinematics (positions of D, F, N, S).
    ///
    /// # Errors
    /// As [`Workspace::new`].
    ///
    /// # Example
    /// See [`Workspace`].
    pub fn from_kinematics(
        kinematics: &CraneKinematics<T>,
        rope_length: T,
        load: Payload<T>,
        bounds: TensionBounds<T>,
        max_condition: T,
    ) -> Result<Self, StaticsError> {
        Self::new(
            kinematics.jib_head.position,
            [
                kinematics.exits[0].position,
                kinematics.exits[1].position,
                kinematics.exits[2].position,
            ],
            rope_length,
            load,
            bounds,
            max_condition,
        )
    }

    /// Payload position for offset `(dx, dy)` \[m\], or `None` if out of reach (`r ≥ l`).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use ttas::statics::{TensionBounds, Workspace};
    /// use ttas::payload::Payload;
    /// let ws = Workspace::new(Vector3::new(0.0, 0.0, 2.0), [Vector3::x(); 3], 1.0,
    ///     Payload::paper(), TensionBounds::uniform(0.0, 1.0, 0.0).unwrap(), 1e6).unwrap();
    /// assert_eq!(ws.payload(0.0, 0.0), Some(Vector3::new(0.0, 0.0, 1.0)));
    /// assert_eq!(ws.payload(1.0, 0.0), None);
    /// ```
    #[must_use]
    pub fn payload(&self, dx: T, dy: T) -> Option<Vector3<T>> {
        let l2 = self.rope_length * self.rope_length;
        let r2 = dx * dx + dy * dy;
        // Also rejects NaN offsets (the comparison is false).
        if r2 < l2 {
            Some(self.jib_head + Vector3::new(dx, dy, -(l2 - r2).sqrt()))
        } else {
            None
        }
    }

    /// The statics at offset `(dx, dy)` \[m\]. A cell whose margin, hoist tension or
    /// infeasibility gap is not finite (a line nearly perpendicular to its share of the load)
    /// is [`Cell::Degenerate`] with [`StaticsError::NonFinite`]: every number returned is finite.
    ///
    /// # Example
    /// See [`Workspace`].
    #[must_use]
    pub fn cell(&self, dx: T, dy: T) -> Cell<T> {
        let Some(p) = self.payload(dx, dy) else {
            return Cell::Unreachable;
        };
        let geometry =
            match LineGeometry::from_points(&self.jib_head, &p, &self.exits, self.max_condition) {
                Ok(g) => g,
                Err(e) => return Cell::Degenerate(e),
            };
        let problem = StaticsProblem::new(geometry, self.load, self.bounds);
        let f = problem.family();
        // A line nearly perpendicular to its share of the load puts a tension bound at ±∞
        // in F_R (slope → 0): such a cell is degenerate, not a finite margin or gap.
        let overflow = Cell::Degenerate(StaticsError::NonFinite {
            field: "workspace cell (tension bound overflowed)",
        });
        match raw_bounds(&f.offset, &f.slope, &self.bounds).verdict() {
            Feasibility::Feasible(interval) => {
                let (hoist, margin) = max_margin(&f.offset, &f.slope, &self.bounds, &interval);
                if !(margin.is_finite() && hoist.is_finite()) {
                    return overflow;
                }
                Cell::Holdable {
                    interval,
                    margin,
                    hoist,
                }
            }
            // A saturated gap (see `Conflict::gap`): a bound overflowed.
            Feasibility::Infeasible(c) if c.gap >= super::big() => overflow,
            Feasibility::Infeasible(c) => Cell::Infeasible(c),
        }
    }

    /// Fills `out` with the cells of `grid` (row-major) and returns how many were written
    /// (`min(out.len(), grid.len())`). `progress(done, total)` is called after each row.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::CraneConfig;
    /// use ttas::ship::ShipMotion;
    /// use ttas::crane::Crane;
    /// use ttas::statics::{TensionBounds, Cell, Grid, Workspace};
    /// use ttas::payload::Payload;
    /// let k = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
    /// let ws = Workspace::from_kinematics(&k, 1.2, Payload::paper(),
    ///                                     TensionBounds::uniform(0.0, 300.0, 0.0).unwrap(), 1e6).unwrap();
    /// let grid = Grid::new(-0.5, 0.5, 5, -0.5, 0.5, 5).unwrap();
    /// let mut out = [Cell::Unreachable; 25];
    /// let mut rows = 0;
    /// assert_eq!(ws.map(&grid, &mut out, |_, _| rows += 1), 25);
    /// assert_eq!(rows, 5);
    /// assert!(out[12].is_holdable()); // the centre: hanging plumb
    /// ```
    pub fn map<F: FnMut(usize, usize)>(
        &self,
        grid: &Grid<T>,
        out: &mut [Cell<T>],
        mut progress: F,
    ) -> usize {
        let total = out.len().min(grid.len());
        let (nx, _) = grid.shape();
        for (i, slot) in out.iter_mut().take(total).enumerate() {
            if let Some((dx, dy)) = grid.point(i) {
                *slot = self.cell(dx, dy);
            }
            if (i + 1) % nx == 0 || i + 1 == total {
                progress(i + 1, total);
            }
        }
        total
    }
}

/// `serde` (feature `serde`): [`Grid`] as `{x_min, x_max, nx, y_min, y_max, ny}`, validated by
/// [`Grid::new`]; every field required.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::Grid;
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Grid",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        x_min: T,
        x_max: T,
        nx: usize,
        y_min: T,
        y_max: T,
        ny: usize,
    }

    impl<T: Scalar> From<&Grid<T>> for Repr<T> {
        fn from(g: &Grid<T>) -> Self {
            Self {
                x_min: g.x_min,
                x_max: g.x_max,
                nx: g.nx,
                y_min: g.y_min,
                y_max: g.y_max,
                ny: g.ny,
            }
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<Grid<T>, ParamError> {
            Grid::new(
                self.x_min, self.x_max, self.nx, self.y_min, self.y_max, self.ny,
            )
        }
    }

    crate::serde_impls::via_repr!(Grid, Repr);
}
