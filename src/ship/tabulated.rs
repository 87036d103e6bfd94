//! Tabulated ship motion: any [`ShipMotionSource`] (or a harmonic sum advanced by the phasor
//! recurrence of [`FixedStepMotion`]) sampled once on a uniform grid, then evaluated at any
//! time by **quintic Hermite interpolation**, channel by channel. It replaces the harmonic sum of
//! every evaluation (hundreds of components for an irregular sea) by one look-up and one quintic
//! per channel, so an irregular sea costs little more than the paper's sine excitation inside an
//! integrator (figures in `docs/benchmarks.md`, "Design decisions").
//!
//! ```text
//! channels  y = [θ1x, θ1y, θ1z, x1, y1, z1]   (rad, rad, rad, m, m, m; as in `ShipMotion`)
//! nodes     t_k = t0 + k Δ, k = 0 … n−1; at each node the source's exact y_k, y'_k, y''_k
//! on [t_k, t_k+1]:  s = (t − t_k)/Δ ∈ [0, 1]
//!   p(t) = y_k H0(s) + y_k+1 H1(s) + Δ (y'_k G0(s) + y'_k+1 G1(s))
//!                                   + Δ² (y''_k K0(s) + y''_k+1 K1(s))
//!   H0 = 1 − 10s³ + 15s⁴ − 6s⁵      H1 = 10s³ − 15s⁴ + 6s⁵
//!   G0 = s − 6s³ + 8s⁴ − 3s⁵         G1 = −4s³ + 7s⁴ − 3s⁵
//!   K0 = s²(1 − s)³ / 2              K1 = s³(1 − s)² / 2
//! ```
//!
//! `p`, `p'`, `p''` match `y`, `y'`, `y''` at both ends of every interval, so the interpolant is
//! C² and piecewise quintic; it reproduces polynomials of degree ≤ 5 exactly. The rate and
//! acceleration returned are the *exact* first and second derivatives of `p` (consistent with
//! the position, as the crane kinematics assume). The basis values and derivatives depend on
//! `s` only and are computed once per evaluation for all six channels:
//!
//! ```text
//!   p'  = (H1'/Δ) d + G0' y'_k + G1' y'_k+1 + Δ (K0' y''_k + K1' y''_k+1),      d = y_k+1 − y_k
//!   p'' = (H1''/Δ²) d + (G0'' y'_k + G1'' y'_k+1)/Δ + K0'' y''_k + K1'' y''_k+1
//!   H1' = 30s²(1 − s)²            H1'' = 60s(1 − s)(1 − 2s)
//!   G0' = 1 − 18s² + 32s³ − 15s⁴   G0'' = −36s + 96s² − 60s³
//!   G1' = −12s² + 28s³ − 15s⁴      G1'' = −24s + 84s² − 60s³
//!   K0' = s − 9s²/2 + 6s³ − 5s⁴/2  K0'' = 1 − 9s + 18s² − 10s³
//!   K1' = 3s²/2 − 4s³ + 5s⁴/2      K1'' = 3s − 12s² + 10s³
//! ```
//!
//! (every basis term but `G0'`, `K0''` vanishes at `s = 0`, so a node time returns the node).

//! # Error bound
//! For a channel with a bounded sixth derivative the Hermite remainder is
//! `y(t) − p(t) = y⁽⁶⁾(ξ)/6! · (t − t_k)³ (t − t_k+1)³`, and `|s³(1 − s)³| ≤ 1/64`, so
//!
//! ```text
//!   |y − p|     ≤ Δ⁶ max|y⁽⁶⁾| / 46080
//! for one harmonic a cos(ωt + φ) (leading order in ωΔ for the derivatives):
//!   |y − p|     ≤ a     (ωΔ)⁶ / 46080
//!   |y' − p'|   ≈ a ω   (ωΔ)⁵ / 13416      (max |d/ds s³(s−1)³| = 0.05367)
//!   |y'' − p''| ≈ a ω²  (ωΔ)⁴ / 1920       (max |d²/ds² s³(s−1)³| = 3/8)
//! ```
//!
//! and for a harmonic sum the bounds add over the components. Wave-induced ship motion is
//! band-limited (ω ≲ 2–3 rad/s): with Δ = 0.05 s and ω = 2 rad/s (ωΔ = 0.1) the bounds are
//! 2e-11 (position), 7.5e-10 (rate), 5e-8 (acceleration) relative to `a`, `aω`, `aω²` at the
//! *top* of the band. Measured against direct evaluation of the documented irregular sea
//! (`tests/it/waves_tabulated.rs`, 300 s, relative to each channel's `Σ|C| ωʲ`): 8e-14, 7e-12,
//! 1e-9 at Δ = 0.05 s; 9e-15, 8e-13, 2e-10 (rounding-limited) at Δ = 0.02 s.
//!
//! # Rounding
//! The interpolant takes differences of node values: noise `δ` in the node data (the source's
//! own rounding, e.g. of its phase `ωt`, or the ≈ 1e-13 drift of the phasor recurrence) reaches
//! the rate amplified to ≈ 2δ/Δ and the acceleration to ≈ 6δ/Δ² (`max|H1'| = 15/8`,
//! `max|H1''| = 10/√3`). In f64 this stays far below the truncation error for Δ ≳ 0.01 s; in
//! f32 it dominates (δ ≈ a · 1e-7 · ωt, so ≈ 1e-2 relative acceleration error at t ≈ 20 s with
//! Δ = 0.02 s): do not choose Δ smaller than the accuracy needs.
//!
//! # Outside the table
//! Outside `[t_0, t_n−1]` the motion is *clamped*, as for
//! [`RecordedMotion`](super::RecordedMotion): the ship is held at the end node's position with
//! zero rates and accelerations (a step in the rates; size the table to cover the run). A NaN
//! `t` gives the first node, likewise at rest.
//!
//! # Storage
//! The table is generic over its node storage `S: AsRef<[MotionNode<T>]>`: a borrowed slice or
//! an array works in the `no_std` core (nothing is allocated, ever); with `std` a
//! `Vec<MotionNode<T>>` works as well, and [`TabulatedMotion::sample_span`] /
//! [`TabulatedMotion::harmonics_span`] allocate one. Evaluation is O(1)
//! (`k = ⌊(t − t0)/Δ⌋`), allocation-free and without hidden mutable state.

use nalgebra::Vector3;

use crate::frames::PointMotion;
use crate::scalar::{lit, to_f64, Scalar};
use crate::ship::{ShipMotion, ShipMotionSource};
use crate::validate::{check, ParamError};

use super::vessel::{FixedStepMotion, MotionComponent};
use crate::waves::WaveError;

/// One node of a [`TabulatedMotion`]: the six channels `[θ1x, θ1y, θ1z, x1, y1, z1]`
/// (rad, m) with their first and second time derivatives.
///
/// # Example
/// ```
/// use ttas::ship::ShipMotion;
/// use ttas::ship::MotionNode;
/// let s = ShipMotion::sine_xy(0.05_f64, 0.1, 1.0, 0.3);
/// let n = MotionNode::from_motion(&s);
/// assert_eq!(n.value[1], s.angle.y);
/// assert_eq!(n.to_motion(), s);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionNode<T: Scalar> {
    /// `[θ1x, θ1y, θ1z, x1, y1, z1]` \[rad, m\].
    pub value: [T; 6],
    /// Their first time derivatives \[rad/s, m/s\].
    pub rate: [T; 6],
    /// Their second time derivatives \[rad/s², m/s²\].
    pub acc: [T; 6],
}

impl<T: Scalar> MotionNode<T> {
    /// All channels zero (a ship at rest, level, at the origin).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::MotionNode;
    /// assert_eq!(MotionNode::<f32>::zero().value, [0.0; 6]);
    /// ```
    #[must_use]
    pub fn zero() -> Self {
        let z = [T::zero(); 6];
        Self {
            value: z,
            rate: z,
            acc: z,
        }
    }

    /// The node of a ship motion.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::ShipMotion;
    /// use ttas::ship::MotionNode;
    /// let n = MotionNode::from_motion(&ShipMotion::<f64>::at_rest());
    /// assert_eq!(n, MotionNode::zero());
    /// ```
    #[must_use]
    pub fn from_motion(m: &ShipMotion<T>) -> Self {
        let six = |a: &Vector3<T>, b: &Vector3<T>| [a.x, a.y, a.z, b.x, b.y, b.z];
        Self {
            value: six(&m.angle, &m.translation.position),
            rate: six(&m.angle_rate, &m.translation.velocity),
            acc: six(&m.angle_acc, &m.translation.acceleration),
        }
    }

    /// The ship motion of this node.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::MotionNode;
    /// let mut n = MotionNode::<f64>::zero();
    /// n.rate[5] = 0.5; // heave velocity
    /// assert_eq!(n.to_motion().translation.velocity.z, 0.5);
    /// ```
    #[must_use]
    pub fn to_motion(&self) -> ShipMotion<T> {
        let v = |a: &[T; 6], o: usize| Vector3::new(a[o], a[o + 1], a[o + 2]);
        ShipMotion {
            angle: v(&self.value, 0),
            angle_rate: v(&self.rate, 0),
            angle_acc: v(&self.acc, 0),
            translation: PointMotion {
                position: v(&self.value, 3),
                velocity: v(&self.rate, 3),
                acceleration: v(&self.acc, 3),
            },
        }
    }
}

/// Largest number of nodes a table built by [`node_count`] (and so
/// [`TabulatedMotion::sample_span`], [`TabulatedMotion::harmonics_span`]) may hold:
/// 2²² = 4 194 304 (≈ 600 MB of `f64` nodes; one hour at Δ = 1 ms is 3.6 million). Checked
/// before anything is allocated.
pub const MAX_NODES: usize = 1 << 22;

/// The number of nodes `n = ⌈(t_end − t_start)/Δ⌉ + 1` (at least 2) of a table with step `dt`
/// whose span `[t_start, t_start + (n − 1) Δ]` covers `[t_start, t_end]`.
///
/// # Errors
/// [`WaveError::Param`] for non-finite times, `dt ≤ 0`, `t_end ≤ t_start`, or more than
/// [`MAX_NODES`] nodes (`OutOfRange { field: "nodes", max: MAX_NODES }`).
///
/// # Example
/// ```
/// use ttas::ship::tabulated::node_count;
/// assert_eq!(node_count(0.0_f64, 60.0, 0.02)?, 3001);
/// assert_eq!(node_count(0.0_f64, 0.001, 0.02)?, 2);
/// assert!(node_count(1.0_f64, 0.0, 0.02).is_err());
/// # Ok::<(), ttas::waves::WaveError>(())
/// ```
pub fn node_count<T: Scalar>(t_start: T, t_end: T, dt: T) -> Result<usize, WaveError> {
    check::finite("t_start", t_start)?;
    check::finite("t_end", t_end)?;
    check::positive("dt", dt)?;
    if t_end <= t_start {
        return Err(ParamError::Inconsistent {
            field: "t_start",
            value: to_f64(t_start),
            other: "t_end",
            other_value: to_f64(t_end),
        }
        .into());
    }
    let intervals = (t_end - t_start) / dt;
    // Rounding of the span: an interval count within a few ulp of an integer is that integer.
    let whole = intervals.round();
    let tol = (T::default_epsilon() * lit::<T>(16.0)).max(lit::<T>(1e-9)) * whole.max(T::one());
    let intervals = if (intervals - whole).abs() <= tol {
        whole
    } else {
        intervals.ceil()
    };
    let m = to_f64(intervals);
    let max = MAX_NODES as f64;
    // NaN-safe: an incomparable (NaN) count is refused too.
    if m.partial_cmp(&(max - 1.0))
        .is_none_or(|o| o == core::cmp::Ordering::Greater)
    {
        return Err(ParamError::OutOfRange {
            field: "nodes",
            value: m + 1.0,
            min: 2.0,
            max,
        }
        .into());
    }
    Ok((m as usize).max(1) + 1)
}

/// A ship motion tabulated on uniform nodes and interpolated by quintic Hermite polynomials
/// (see the [module docs](self)); a [`ShipMotionSource`]. `S` is the node storage: `&[…]`,
/// `&mut […]`, `[…; N]` or (with `std`) `Vec<…>` of [`MotionNode`].
///
/// # Example
/// ```
/// use ttas::ship::{ShipMotionSource, SineExcitation};
/// use ttas::ship::{MotionNode, TabulatedMotion};
/// let sine = SineExcitation::paper_condition(1)?;
/// let mut nodes = [MotionNode::zero(); 501]; // 10 s at Δ = 0.02 s, no allocation
/// let tab = TabulatedMotion::sample(&sine, 0.0, 0.02, &mut nodes[..])?;
/// assert_eq!(tab.time_range(), (0.0, 10.0));
/// let (a, b) = (tab.ship_motion(3.3333), sine.ship_motion(3.3333));
/// assert!((a.angle - b.angle).norm() < 1e-12);
/// assert!((a.angle_acc - b.angle_acc).norm() < 1e-9);
/// # Ok::<(), ttas::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedMotion<T: Scalar, S> {
    t0: T,
    dt: T,
    inv_dt: T,
    nodes: S,
}

impl<T: Scalar, S: AsRef<[MotionNode<T>]>> TabulatedMotion<T, S> {
    /// A table of already-filled `nodes`, node `k` at `t0 + k dt` \[s\].
    ///
    /// # Errors
    /// [`WaveError::Param`] naming the field and value: `t0` not finite; `dt` not finite or
    /// ≤ 0, or so small that 1/dt² overflows; fewer than 2 nodes (`nodes`); a non-finite node `value`, `rate` or `acc`; an
    /// interpolant that would overflow (`interpolant`: node data too large for `dt`); node
    /// times `t0 + k dt` not resolvable in `T` (`dt` inconsistent with `t0` or `t_end`: the
    /// step is below 64 ulp of the times).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// use ttas::waves::WaveError;
    /// use ttas::ParamError;
    /// let nodes = vec![MotionNode::<f64>::zero(); 3];
    /// let e = TabulatedMotion::new(0.0, -0.1, &nodes[..]).unwrap_err();
    /// assert_eq!(e, WaveError::Param(ParamError::NotPositive { field: "dt", value: -0.1 }));
    /// let tab = TabulatedMotion::new(1.0, 0.5, &nodes[..])?;
    /// assert_eq!(tab.time_range(), (1.0, 2.0));
    /// # Ok::<(), WaveError>(())
    /// ```
    pub fn new(t0: T, dt: T, nodes: S) -> Result<Self, WaveError> {
        Self::check_grid(t0, dt, nodes.as_ref().len())?;
        let tab = Self {
            t0,
            dt,
            inv_dt: T::one() / dt,
            nodes,
        };
        tab.check_nodes()?;
        Ok(tab)
    }

    fn check_grid(t0: T, dt: T, n: usize) -> Result<(), WaveError> {
        check::finite("t0", t0)?;
        check::positive("dt", dt)?;
        if n < 2 {
            return Err(ParamError::OutOfRange {
                field: "nodes",
                value: n as f64,
                min: 2.0,
                max: f64::INFINITY,
            }
            .into());
        }
        // 1/Δ² scales the acceleration basis: it must be finite.
        let inv = T::one() / dt;
        if to_f64(inv * inv).is_infinite() {
            let min = T::max_value().map_or(0.0, |m| 1.0 / to_f64(m.sqrt()));
            return Err(ParamError::OutOfRange {
                field: "dt",
                value: to_f64(dt),
                min,
                max: f64::INFINITY,
            }
            .into());
        }
        let t_end = t0 + dt * lit::<T>((n - 1) as f64);
        check::finite("t_end", t_end)?;
        // The node times must be resolvable: Δ ≥ 64 ulp of the largest |t|.
        let eps = to_f64(T::default_epsilon());
        for (other, t) in [("t0", t0), ("t_end", t_end)] {
            if to_f64(t).abs() * eps * 64.0 > to_f64(dt) {
                return Err(ParamError::Inconsistent {
                    field: "dt",
                    value: to_f64(dt),
                    other,
                    other_value: to_f64(t),
                }
                .into());
            }
        }
        Ok(())
    }

    fn check_nodes(&self) -> Result<(), WaveError> {
        let nodes = self.nodes.as_ref();
        for n in nodes {
            for (field, q) in [("value", &n.value), ("rate", &n.rate), ("acc", &n.acc)] {
                for &x in q {
                    check::finite(field, x)?;
                }
            }
        }
        // Bound |p|, |p'|, |p''| over each interval by the basis maxima (|H1| ≤ 1, |G| ≤ 0.2,
        // |K| ≤ 0.02, |H1'| ≤ 1.875, |G'| ≤ 1, |K'| ≤ 0.07, |H1''| ≤ 5.78, |G''| ≤ 3.95,
        // |K''| ≤ 1 on [0, 1]), times 4 for s ≤ 1 + 3/64 (grid check) and rounding: finite
        // bounds ⇒ every intermediate term and the output are finite.
        let (dt, inv) = (self.dt, self.inv_dt);
        let four = lit::<T>(4.0);
        for w in nodes.windows(2) {
            for ch in 0..6 {
                let d = (w[1].value[ch] - w[0].value[ch]).abs();
                let r = w[0].rate[ch].abs() + w[1].rate[ch].abs();
                let a = w[0].acc[ch].abs() + w[1].acc[ch].abs();
                let y = w[0].value[ch].abs();
                let bounds = [
                    four * (y + d + dt * r + dt * dt * a),
                    four * (lit::<T>(2.0) * d * inv + r + dt * a),
                    four * (lit::<T>(6.0) * d * inv * inv + four * r * inv + a),
                ];
                for b in bounds {
                    check::finite("interpolant", b)?;
                }
            }
        }
        Ok(())
    }

    /// First and last node time `(t0, t0 + (n − 1) dt)` \[s\].
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let nodes = [MotionNode::<f64>::zero(); 11];
    /// let tab = TabulatedMotion::new(-1.0, 0.25, &nodes)?;
    /// assert_eq!(tab.time_range(), (-1.0, 1.5));
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn time_range(&self) -> (T, T) {
        (self.t0, self.node_time(self.len() - 1))
    }

    /// The node spacing Δ \[s\].
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let tab = TabulatedMotion::new(0.0_f32, 0.05, [MotionNode::zero(); 2])?;
    /// assert_eq!(tab.dt(), 0.05);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn dt(&self) -> T {
        self.dt
    }

    /// The time of node `k`, `t0 + k Δ` \[s\] (computed exactly this way everywhere: sampling and
    /// look-up agree bit for bit). `k` past the end gives a time past the span.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let tab = TabulatedMotion::new(1.0_f64, 0.5, [MotionNode::zero(); 4])?;
    /// assert_eq!(tab.node_time(2), 2.0);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[inline]
    #[must_use]
    pub fn node_time(&self, k: usize) -> T {
        grid_time(self.t0, self.dt, k)
    }

    /// The nodes.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let tab = TabulatedMotion::new(0.0_f64, 0.5, vec![MotionNode::zero(); 4])?;
    /// assert_eq!(tab.nodes().len(), 4);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn nodes(&self) -> &[MotionNode<T>] {
        self.nodes.as_ref()
    }

    /// The number of nodes (at least 2).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let tab = TabulatedMotion::new(0.0_f64, 0.5, [MotionNode::zero(); 4])?;
    /// assert_eq!(tab.len(), 4);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.nodes.as_ref().len()
    }

    /// Always `false` (a table holds at least two nodes); for clippy's `len` convention.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let tab = TabulatedMotion::new(0.0_f64, 0.5, [MotionNode::zero(); 2])?;
    /// assert!(!tab.is_empty());
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.nodes.as_ref().is_empty()
    }

    /// Releases the storage.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let tab = TabulatedMotion::new(0.0_f64, 0.5, vec![MotionNode::zero(); 3])?;
    /// assert_eq!(tab.into_nodes().len(), 3);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn into_nodes(self) -> S {
        self.nodes
    }

    /// Interpolated `[value, rate, acceleration]` of each channel `[θ1x, θ1y, θ1z, x1, y1, z1]`
    /// at `t` \[s\]; clamped outside the span (end value, zero rate and acceleration); a NaN `t`
    /// gives the first node at rest. At a node time the node is returned exactly.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// // y = t² on [0, 1]: nodes (0, 0, 2) and (1, 2, 2); reproduced exactly.
    /// let mut n = [MotionNode::<f64>::zero(); 2];
    /// n[0].acc[5] = 2.0;
    /// n[1].value[5] = 1.0;
    /// n[1].rate[5] = 2.0;
    /// n[1].acc[5] = 2.0;
    /// let tab = TabulatedMotion::new(0.0, 1.0, &n)?;
    /// let [v, r, a] = tab.channels(0.5)[5];
    /// assert!((v - 0.25).abs() < 1e-15 && (r - 1.0).abs() < 1e-15 && (a - 2.0).abs() < 1e-15);
    /// assert_eq!(tab.channels(7.0)[5], [1.0, 0.0, 0.0]);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn channels(&self, t: T) -> [[T; 3]; 6] {
        let node = self.node_at(t);
        let mut out = [[T::zero(); 3]; 6];
        match node {
            Lookup::Node(k) => {
                let n = &self.nodes.as_ref()[k];
                for (ch, o) in out.iter_mut().enumerate() {
                    *o = [n.value[ch], n.rate[ch], n.acc[ch]];
                }
            }
            Lookup::AtRest(k) => {
                let n = &self.nodes.as_ref()[k];
                for (ch, o) in out.iter_mut().enumerate() {
                    o[0] = n.value[ch];
                }
            }
            Lookup::Interval(k, s) => {
                let nodes = self.nodes.as_ref();
                let (n0, n1) = (&nodes[k], &nodes[k + 1]);
                let b = basis(s, self.dt, self.inv_dt);
                for (ch, o) in out.iter_mut().enumerate() {
                    *o = eval(n0, n1, ch, &b);
                }
            }
        }
        out
    }

    /// Locates `t`: a node (exact node time, or clamped) or interval `k` with local `s`.
    #[inline]
    fn node_at(&self, t: T) -> Lookup<T> {
        let nodes = self.nodes.as_ref();
        let n = nodes.len();
        let (first, last) = self.time_range();
        // `t != t` is NaN (RealField has no `is_nan`).
        #[allow(clippy::eq_op)]
        let nan = t != t;
        if nan || t < first {
            return Lookup::AtRest(0);
        }
        if t > last {
            return Lookup::AtRest(n - 1);
        }
        if t == last {
            return Lookup::Node(n - 1);
        }
        // first ≤ t < last: 0 ≤ u < n − 1 up to rounding; correct k by one either way so that
        // node_time(k) ≤ t < node_time(k + 1) (the grid validation keeps Δ ≫ ulp(t)).
        // u ≥ 0 up to rounding, so truncation is the floor (no `floor` call: a libm call on
        // the x86-64 baseline; i64 conversions are single instructions, usize ones are not).
        let u = to_f64((t - self.t0) * self.inv_dt);
        let mut k = (u as i64).clamp(0, n as i64 - 2) as usize;
        let mut tk = self.node_time(k);
        if k > 0 && t < tk {
            k -= 1;
            tk = self.node_time(k);
        } else if k + 2 < n && (t - tk) * self.inv_dt >= lit::<T>(0.999) {
            // Only near the next node is its exact time needed.
            let t1 = self.node_time(k + 1);
            if t >= t1 {
                k += 1;
                tk = t1;
            }
        }
        if t == tk {
            return Lookup::Node(k);
        }
        Lookup::Interval(k, (t - tk) * self.inv_dt)
    }
}

enum Lookup<T: Scalar> {
    /// Node `k` exactly.
    Node(usize),
    /// Node `k`'s position, zero rates (clamped).
    AtRest(usize),
    Interval(usize, T),
}

#[inline(always)]
fn grid_time<T: Scalar>(t0: T, dt: T, k: usize) -> T {
    // Through i64 (one instruction); exact, and equal to `FixedStepMotion::time`'s u64 path.
    t0 + dt * lit::<T>(k as i64 as f64)
}

/// The quintic Hermite basis at `s`, scaled by powers of Δ: rows value, rate, acceleration;
/// columns the weights of `[d, y'_k, y'_k+1, y''_k, y''_k+1]` (see the module docs), so that
/// `p = y_k + Σ b[0][j] x_j`, `p' = Σ b[1][j] x_j`, `p'' = Σ b[2][j] x_j`.
#[inline(always)]
fn basis<T: Scalar>(s: T, dt: T, inv_dt: T) -> [[T; 5]; 3] {
    let c = |x: f64| lit::<T>(x);
    let one = T::one();
    let (s2, t) = (s * s, one - s);
    let s3 = s2 * s;
    let t2 = t * t;
    let dt2 = dt * dt;
    let inv2 = inv_dt * inv_dt;
    let h1 = s3 * (c(10.0) + s * (c(-15.0) + s * c(6.0)));
    let g0 = s * (one + s2 * (c(-6.0) + s * (c(8.0) + s * c(-3.0))));
    let g1 = s3 * (c(-4.0) + s * (c(7.0) + s * c(-3.0)));
    let k0 = c(0.5) * s2 * t2 * t;
    let k1 = c(0.5) * s3 * t2;
    let h1d = c(30.0) * s2 * t2;
    let g0d = one + s2 * (c(-18.0) + s * (c(32.0) + s * c(-15.0)));
    let g1d = s2 * (c(-12.0) + s * (c(28.0) + s * c(-15.0)));
    let k0d = s * (one + s * (c(-4.5) + s * (c(6.0) + s * c(-2.5))));
    let k1d = s2 * (c(1.5) + s * (c(-4.0) + s * c(2.5)));
    let h1dd = c(60.0) * s * t * (one - c(2.0) * s);
    let g0dd = s * (c(-36.0) + s * (c(96.0) + s * c(-60.0)));
    let g1dd = s * (c(-24.0) + s * (c(84.0) + s * c(-60.0)));
    let k0dd = one + s * (c(-9.0) + s * (c(18.0) + s * c(-10.0)));
    let k1dd = s * (c(3.0) + s * (c(-12.0) + s * c(10.0)));
    [
        [h1, dt * g0, dt * g1, dt2 * k0, dt2 * k1],
        [h1d * inv_dt, g0d, g1d, dt * k0d, dt * k1d],
        [h1dd * inv2, g0dd * inv_dt, g1dd * inv_dt, k0dd, k1dd],
    ]
}

/// `[p, p', p'']` of channel `ch` with the basis `b` of [`basis`].
#[inline(always)]
fn eval<T: Scalar>(n0: &MotionNode<T>, n1: &MotionNode<T>, ch: usize, b: &[[T; 5]; 3]) -> [T; 3] {
    let x = [
        n1.value[ch] - n0.value[ch],
        n0.rate[ch],
        n1.rate[ch],
        n0.acc[ch],
        n1.acc[ch],
    ];
    let dot = |w: &[T; 5]| w[0] * x[0] + w[1] * x[1] + w[2] * x[2] + w[3] * x[3] + w[4] * x[4];
    [n0.value[ch] + dot(&b[0]), dot(&b[1]), dot(&b[2])]
}

impl<T: Scalar, S: AsRef<[MotionNode<T>]> + AsMut<[MotionNode<T>]>> TabulatedMotion<T, S> {
    /// Samples `source` at the nodes `t_k = t0 + k dt`, `k = 0 … len − 1`, filling `nodes`
    /// (its length sets the span), and builds the table. Each node holds the source's own
    /// value, rate and acceleration at `t_k`.
    ///
    /// # Errors
    /// As [`new`](Self::new) (also if the source returns non-finite motion).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{ShipMotionSource, SineExcitation};
    /// use ttas::ship::{MotionNode, TabulatedMotion};
    /// let sine = SineExcitation::paper_condition(2)?;
    /// let mut buf = vec![MotionNode::zero(); 1001];
    /// let tab = TabulatedMotion::sample(&sine, 0.0, 0.02, &mut buf[..])?;
    /// assert_eq!(tab.ship_motion(0.4), sine.ship_motion(tab.node_time(20)));
    /// # Ok::<(), ttas::Error>(())
    /// ```
    pub fn sample<M: ShipMotionSource<T> + ?Sized>(
        source: &M,
        t0: T,
        dt: T,
        mut nodes: S,
    ) -> Result<Self, WaveError> {
        let buf = nodes.as_mut();
        Self::check_grid(t0, dt, buf.len())?;
        for (k, n) in buf.iter_mut().enumerate() {
            *n = MotionNode::from_motion(&source.ship_motion(grid_time(t0, dt, k)));
        }
        Self::new(t0, dt, nodes)
    }

    /// Samples the harmonic sum `components` at the nodes `t_k = t0 + k dt` by the phasor
    /// recurrence of [`FixedStepMotion`] (capacity `N`, re-anchored every 256 steps; cheaper
    /// per node than direct evaluation, see `docs/benchmarks.md`; ≈ 1e-13 of the amplitude sum
    /// from it), filling `nodes`.
    /// The same evaluator [`VesselMotion::fixed_step`](super::VesselMotion::fixed_step) builds.
    ///
    /// # Errors
    /// [`WaveError::Capacity`] if the components exceed `N` (rounded up to a multiple of 4);
    /// otherwise as [`new`](Self::new).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Complex;
    /// use ttas::ship::ShipMotionSource;
    /// use ttas::ship::{HarmonicShipMotion, MotionComponent, MotionNode, TabulatedMotion};
    /// let mut a = [Complex::new(0.0, 0.0); 6];
    /// a[1] = Complex::new(0.05_f64, 0.02);
    /// let comps = [MotionComponent { omega: 0.9, amplitude: a }];
    /// let mut buf = [MotionNode::zero(); 2001];
    /// let tab = TabulatedMotion::from_harmonics::<4>(&comps, 0.0, 0.02, &mut buf[..])?;
    /// let direct = HarmonicShipMotion::new(&comps)?.ship_motion(12.345);
    /// assert!((tab.ship_motion(12.345).angle - direct.angle).norm() < 1e-13);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    pub fn from_harmonics<const N: usize>(
        components: &[MotionComponent<T>],
        t0: T,
        dt: T,
        mut nodes: S,
    ) -> Result<Self, WaveError> {
        let buf = nodes.as_mut();
        Self::check_grid(t0, dt, buf.len())?;
        let mut fast = FixedStepMotion::<T, N>::new(components, t0, dt, 256)?;
        // `check_grid` guarantees at least two nodes.
        if let Some((first, rest)) = buf.split_first_mut() {
            *first = MotionNode::from_motion(&fast.motion());
            for n in rest {
                *n = MotionNode::from_motion(&fast.advance_and_motion());
            }
        }
        Self::new(t0, dt, nodes)
    }
}

#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
impl<T: Scalar> TabulatedMotion<T, std::vec::Vec<MotionNode<T>>> {
    /// Samples `source` on nodes `t_start + k dt` covering `[t_start, t_end]` (see
    /// [`node_count`]) into a new `Vec`. Needs `std`.
    ///
    /// # Errors
    /// As [`node_count`] and [`sample`](Self::sample).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::SineExcitation;
    /// use ttas::ship::TabulatedMotion;
    /// let tab = TabulatedMotion::sample_span(&SineExcitation::paper_condition(1)?, 0.0, 60.0, 0.02)?;
    /// assert_eq!(tab.len(), 3001);
    /// # Ok::<(), ttas::Error>(())
    /// ```
    pub fn sample_span<M: ShipMotionSource<T> + ?Sized>(
        source: &M,
        t_start: T,
        t_end: T,
        dt: T,
    ) -> Result<Self, WaveError> {
        let n = node_count(t_start, t_end, dt)?;
        Self::sample(source, t_start, dt, std::vec![MotionNode::zero(); n])
    }

    /// Tabulates the harmonic sum `components` (e.g.
    /// [`VesselMotion::components`](super::VesselMotion::components)) on nodes `t_start + k dt`
    /// covering `[t_start, t_end]`, by the phasor recurrence ([`from_harmonics`](Self::from_harmonics)),
    /// into a new `Vec`. Needs `std`.
    ///
    /// # Errors
    /// As [`node_count`] and [`from_harmonics`](Self::from_harmonics).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::ShipMotionSource;
    /// use ttas::ship::{TabulatedMotion, VesselMotion};
    /// let sea = VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED)?;
    /// let tab = TabulatedMotion::harmonics_span::<256>(sea.components(), 0.0, 61.0, 0.02)?;
    /// let (a, b) = (tab.ship_motion(30.123), sea.ship_motion(30.123));
    /// assert!((a.angle - b.angle).norm() < 1e-12);
    /// assert!((a.translation.acceleration - b.translation.acceleration).norm() < 1e-9);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    pub fn harmonics_span<const N: usize>(
        components: &[MotionComponent<T>],
        t_start: T,
        t_end: T,
        dt: T,
    ) -> Result<Self, WaveError> {
        let n = node_count(t_start, t_end, dt)?;
        Self::from_harmonics::<N>(components, t_start, dt, std::vec![MotionNode::zero(); n])
    }
}

impl<T: Scalar, S: AsRef<[MotionNode<T>]>> ShipMotionSource<T> for TabulatedMotion<T, S> {
    #[inline]
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        ShipMotion::from_channels(&self.channels(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ship::SineExcitation;

    /// Channel `ch` of a node from polynomial coefficients `c` (degree 5) at `t`.
    fn poly(c: &[f64; 6], t: f64) -> [f64; 3] {
        let mut v = [0.0; 3];
        for (j, cj) in c.iter().enumerate() {
            let j32 = j as i32;
            v[0] += cj * t.powi(j32);
            if j >= 1 {
                v[1] += cj * j as f64 * t.powi(j32 - 1);
            }
            if j >= 2 {
                v[2] += cj * (j * (j - 1)) as f64 * t.powi(j32 - 2);
            }
        }
        v
    }

    fn poly_nodes(c: &[[f64; 6]; 6], t0: f64, dt: f64, n: usize) -> std::vec::Vec<MotionNode<f64>> {
        (0..n)
            .map(|k| {
                let t = grid_time(t0, dt, k);
                let mut node = MotionNode::zero();
                for (ch, cc) in c.iter().enumerate() {
                    let [v, r, a] = poly(cc, t);
                    node.value[ch] = v;
                    node.rate[ch] = r;
                    node.acc[ch] = a;
                }
                node
            })
            .collect()
    }

    const COEFFS: [[f64; 6]; 6] = [
        [0.01, -0.02, 0.003, 0.0004, -0.00005, 0.000006],
        [-0.03, 0.01, -0.002, 0.0007, 0.00002, -0.000004],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.5, -0.25, 0.125, -0.0625, 0.03125],
        [-2.0, 0.0, 0.1, 0.0, -0.01, 0.001],
        [0.3, -0.2, 0.0, 0.05, 0.0, -0.002],
    ];

    #[test]
    fn reproduces_quintics_and_their_derivatives() {
        let nodes = poly_nodes(&COEFFS, -1.0, 0.37, 12);
        let tab = TabulatedMotion::new(-1.0, 0.37, &nodes[..]).unwrap();
        let (a, b) = tab.time_range();
        for i in 0..=1000 {
            let t = a + (b - a) * f64::from(i) / 1000.0;
            let got = tab.channels(t);
            for ch in 0..6 {
                let want = poly(&COEFFS[ch], t);
                for d in 0..3 {
                    let scale = 1.0 + want[d].abs();
                    assert!(
                        (got[ch][d] - want[d]).abs() <= 1e-13 * scale,
                        "t {t} ch {ch} d {d}: {} vs {}",
                        got[ch][d],
                        want[d]
                    );
                }
            }
        }
    }

    #[test]
    fn node_times_return_the_nodes_exactly() {
        let sine = SineExcitation::paper_condition(1).unwrap();
        let mut buf = [MotionNode::zero(); 301];
        let tab = TabulatedMotion::sample(&sine, 0.1, 0.03, &mut buf[..]).unwrap();
        for k in 0..tab.len() {
            let t = tab.node_time(k);
            assert_eq!(tab.ship_motion(t), sine.ship_motion(t), "node {k}");
            assert_eq!(
                tab.nodes()[k],
                MotionNode::from_motion(&sine.ship_motion(t))
            );
        }
    }

    #[test]
    fn c2_continuous_across_nodes() {
        let sine = SineExcitation::<f64>::paper_condition(3).unwrap();
        let tab = TabulatedMotion::sample_span(&sine, 0.0, 5.0, 0.05).unwrap();
        for k in 1..tab.len() - 1 {
            let t = tab.node_time(k);
            let (l, r) = (tab.channels(t - 1e-12), tab.channels(t + 1e-12));
            for ch in 0..2 {
                for d in 0..3 {
                    assert!((l[ch][d] - r[ch][d]).abs() < 1e-9, "node {k} ch {ch} d {d}");
                }
            }
        }
    }

    #[test]
    fn clamps_outside_and_handles_nan() {
        let nodes = poly_nodes(&COEFFS, 0.0, 0.5, 5);
        let tab = TabulatedMotion::new(0.0, 0.5, &nodes[..]).unwrap();
        let at_rest = |n: &MotionNode<f64>| n.value.map(|v| [v, 0.0, 0.0]);
        for t in [
            -1.0,
            -f64::MIN_POSITIVE,
            f64::NEG_INFINITY,
            f64::NAN,
            -1e300,
        ] {
            assert_eq!(tab.channels(t), at_rest(&nodes[0]), "t = {t}");
        }
        for t in [2.0 + 1e-15, 3.0, f64::INFINITY, f64::MAX] {
            assert_eq!(tab.channels(t), at_rest(&nodes[4]), "t = {t}");
        }
        // The end nodes themselves are returned with their rates.
        assert_eq!(tab.ship_motion(2.0), nodes[4].to_motion());
        assert_eq!(tab.ship_motion(0.0), nodes[0].to_motion());
    }

    #[test]
    fn constructor_errors_name_field_and_value() {
        let nodes = [MotionNode::<f64>::zero(); 4];
        let p = |e: WaveError| match e {
            WaveError::Param(p) => p,
            other => panic!("{other:?}"),
        };
        assert!(matches!(
            p(TabulatedMotion::new(f64::NAN, 0.1, &nodes).unwrap_err()),
            ParamError::NotFinite { field: "t0", .. }
        ));
        assert_eq!(
            p(TabulatedMotion::new(0.0, 0.0, &nodes).unwrap_err()),
            ParamError::NotPositive {
                field: "dt",
                value: 0.0
            }
        );
        assert!(matches!(
            p(TabulatedMotion::new(0.0, f64::INFINITY, &nodes).unwrap_err()),
            ParamError::NotFinite { field: "dt", .. }
        ));
        assert_eq!(
            p(TabulatedMotion::new(0.0, 0.1, &nodes[..1]).unwrap_err()),
            ParamError::OutOfRange {
                field: "nodes",
                value: 1.0,
                min: 2.0,
                max: f64::INFINITY
            }
        );
        assert!(matches!(
            p(TabulatedMotion::new(0.0, 0.1, &nodes[..0]).unwrap_err()),
            ParamError::OutOfRange { field: "nodes", .. }
        ));
        let mut bad = nodes;
        bad[2].rate[4] = f64::NAN;
        assert!(matches!(
            p(TabulatedMotion::new(0.0, 0.1, &bad).unwrap_err()),
            ParamError::NotFinite { field: "rate", .. }
        ));
        let mut bad = nodes;
        bad[3].acc[0] = f64::INFINITY;
        assert!(matches!(
            p(TabulatedMotion::new(0.0, 0.1, &bad).unwrap_err()),
            ParamError::NotFinite { field: "acc", .. }
        ));
        let mut big = nodes;
        big[1].value[0] = 1e308;
        big[2].value[0] = -1e308;
        assert!(matches!(
            p(TabulatedMotion::new(0.0, 0.1, &big).unwrap_err()),
            ParamError::NotFinite {
                field: "interpolant",
                ..
            }
        ));
        // Span end overflows / node times not resolvable.
        assert!(matches!(
            p(TabulatedMotion::new(1e308, 1e308, &nodes).unwrap_err()),
            ParamError::NotFinite { field: "t_end", .. }
        ));
        assert!(matches!(
            p(TabulatedMotion::new(1e15, 0.01, &nodes).unwrap_err()),
            ParamError::Inconsistent {
                field: "dt",
                other: "t0",
                ..
            }
        ));
        // A source returning NaN is refused.
        struct Bad;
        impl ShipMotionSource<f64> for Bad {
            fn ship_motion(&self, _t: f64) -> ShipMotion<f64> {
                let mut s = ShipMotion::at_rest();
                s.angle.x = f64::NAN;
                s
            }
        }
        let mut buf = [MotionNode::zero(); 3];
        assert!(matches!(
            p(TabulatedMotion::sample(&Bad, 0.0, 0.1, &mut buf[..]).unwrap_err()),
            ParamError::NotFinite { field: "value", .. }
        ));
        // Too many harmonics for the capacity.
        let comps = [MotionComponent {
            omega: 1.0,
            amplitude: [nalgebra::Complex::new(0.0, 0.0); 6],
        }; 5];
        assert_eq!(
            TabulatedMotion::from_harmonics::<4>(&comps, 0.0, 0.1, &mut buf[..]).unwrap_err(),
            WaveError::Capacity {
                count: 5,
                capacity: 4
            }
        );
    }

    #[test]
    fn node_count_covers_the_span() {
        assert_eq!(node_count(0.0_f64, 60.0, 0.02).unwrap(), 3001);
        assert_eq!(node_count(0.0_f64, 60.01, 0.02).unwrap(), 3002);
        assert_eq!(node_count(0.0_f32, 60.0, 0.02).unwrap(), 3001);
        assert_eq!(node_count(0.0_f64, 1e-9, 1.0).unwrap(), 2);
        assert!(node_count(0.0_f64, 1.0, 0.0).is_err());
        assert!(node_count(0.0_f64, f64::NAN, 0.1).is_err());
        assert!(node_count(0.0_f64, 0.0, 0.1).is_err());
        assert!(matches!(
            node_count(0.0_f64, 1e300, 1e-300),
            Err(WaveError::Param(ParamError::OutOfRange {
                field: "nodes",
                ..
            }))
        ));
    }

    #[test]
    fn works_in_f32() {
        let sine = SineExcitation::<f32>::paper_condition(1).unwrap();
        let mut buf = [MotionNode::zero(); 1001];
        let tab = TabulatedMotion::sample(&sine, 0.0, 0.02, &mut buf[..]).unwrap();
        let mut worst = [0.0_f32; 3];
        for i in 0..2000 {
            let t = 0.01 * i as f32 + 0.0037;
            let (a, b) = (tab.ship_motion(t), sine.ship_motion(t));
            worst[0] = worst[0].max((a.angle - b.angle).amax());
            worst[1] = worst[1].max((a.angle_rate - b.angle_rate).amax());
            worst[2] = worst[2].max((a.angle_acc - b.angle_acc).amax());
        }
        // Amplitudes 0.1 rad, 0.1 rad/s, 0.11 rad/s². The source's own f32 phase rounding
        // (ulp(ωt) ≈ 2e-6 at t = 20 s) makes node noise δ ≈ 0.1 · 2e-6 = 2e-7, amplified to
        // ≈ 2δ/Δ = 2e-5 in the rate and ≈ 6δ/Δ² = 3e-3 in the acceleration (module docs,
        // "Rounding"); measured 2.8e-7, 2.3e-5, 4.7e-3.
        assert!(
            worst[0] < 1e-6 && worst[1] < 5e-5 && worst[2] < 1e-2,
            "{worst:?}"
        );
    }
}
