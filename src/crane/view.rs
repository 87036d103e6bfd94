//! The crane as a payload model sees it at one instant: the jib head's motion and the tagline
//! exits seen from it ([`CraneView`]), computed by a [`CraneRig`] on the fast path when the crane
//! frame is fixed in the ship ([`MountedCrane`]) and through the general chain otherwise.
//!
//! ```text
//! D, Ḋ, D̈                  jib head (inertial)
//! o_i = Q_i − D            exits F, N, S seen from the jib head (inertial axes)
//! ȯ_i = d(Q_i − D)/dt      their rates (only when asked for: RATES = true)
//! ```
//!
//! A payload model needs no more than this for its right-hand side: the tagline vectors are
//! `Q_i − P = o_i − (P − D)` and their rates `ȯ_i − (Ṗ − Ḋ)`, so neither the ship's translation
//! nor the exits' absolute positions are formed. The closed loop computes the view once per
//! right-hand-side evaluation and hands it to the payload model
//! ([`crate::swing::PayloadModel`]).
//!
//! The two ways to get the crane's points, one per purpose: [`Crane::kinematics`] (the clear
//! one: every point's inertial position, velocity and acceleration, and the crane frame) and
//! [`CraneRig::view`] (the fast one, what a right-hand side needs).

use nalgebra::Vector3;

use super::{Crane, CraneKinematics, MountedCrane};
use crate::frames::PointMotion;
use crate::scalar::Scalar;
use crate::ship::ShipMotion;

/// The jib head and the exits seen from it at one instant (see [`crate::crane`] and `CraneRig::view`).
///
/// # Example
/// ```
/// use ttas::crane::{Crane, CraneRig};
/// use ttas::ship::ShipMotion;
/// let rig = CraneRig::new(Crane::<f64>::paper());
/// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
/// let view = rig.view::<true>(&ship);
/// let k = Crane::paper().kinematics(&ship);
/// for i in 0..3 {
///     assert!((k.exits[i].position - k.jib_head.position - view.exits[i]).norm() < 1e-14);
///     assert!((k.exits[i].velocity - k.jib_head.velocity - view.exit_rates[i]).norm() < 1e-14);
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraneView<T: Scalar> {
    /// Jib head D: position, velocity, acceleration (inertial).
    pub jib_head: PointMotion<T>,
    /// `Q_i − D` for the exits F, N, S (inertial axes) \[m\].
    pub exits: [Vector3<T>; 3],
    /// `d(Q_i − D)/dt` \[m/s\]; zero when the view was computed without rates.
    pub exit_rates: [Vector3<T>; 3],
}

/// A crane with its fast path: the [`MountedCrane`] precomputed when the crane frame is fixed in
/// the ship, the general chain otherwise.
///
/// # Example
/// See [`CraneView`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraneRig<T: Scalar> {
    crane: Crane<T>,
    mount: Option<MountedCrane<T>>,
}

impl<T: Scalar> CraneRig<T> {
    /// The rig of `crane` (mounted when its frame is fixed in the ship).
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, CraneConfig, CraneRig};
    /// assert!(CraneRig::new(Crane::<f64>::paper()).mounted().is_some());
    /// let slewed = Crane::paper().with_config(CraneConfig::new(0.3, 0.7).unwrap());
    /// assert!(CraneRig::new(slewed).mounted().is_none());
    /// ```
    #[must_use]
    pub fn new(crane: Crane<T>) -> Self {
        Self {
            mount: MountedCrane::new(crane),
            crane,
        }
    }

    /// The crane.
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, CraneRig};
    /// assert_eq!(*CraneRig::new(Crane::<f64>::paper()).crane(), Crane::paper());
    /// ```
    #[must_use]
    pub fn crane(&self) -> &Crane<T> {
        &self.crane
    }

    /// The mounted crane, when its frame is fixed in the ship (example: [`CraneRig::new`]).
    #[must_use]
    pub fn mounted(&self) -> Option<&MountedCrane<T>> {
        self.mount.as_ref()
    }

    /// Every point's motion and the crane frame: [`Crane::kinematics`].
    ///
    /// # Example
    /// ```
    /// use ttas::crane::{Crane, CraneRig};
    /// use ttas::ship::ShipMotion;
    /// let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.3);
    /// let rig = CraneRig::new(Crane::<f64>::paper());
    /// assert_eq!(rig.kinematics(&ship), Crane::paper().kinematics(&ship));
    /// ```
    #[inline]
    #[must_use]
    pub fn kinematics(&self, ship: &ShipMotion<T>) -> CraneKinematics<T> {
        self.crane.kinematics(ship)
    }

    /// The view a right-hand side needs; `RATES = false` leaves [`CraneView::exit_rates`] zero.
    ///
    /// # Example
    /// See [`CraneView`].
    #[inline(always)]
    #[must_use]
    pub fn view<const RATES: bool>(&self, ship: &ShipMotion<T>) -> CraneView<T> {
        match &self.mount {
            Some(mount) => {
                let frame = ship.frame();
                if RATES {
                    let (jib_head, exits, exit_rates) =
                        mount.jib_head_exit_offsets_and_rates(&frame);
                    CraneView {
                        jib_head,
                        exits,
                        exit_rates,
                    }
                } else {
                    let (jib_head, exits) = mount.jib_head_and_exit_offsets(&frame);
                    CraneView {
                        jib_head,
                        exits,
                        exit_rates: [Vector3::zeros(); 3],
                    }
                }
            }
            None => self.general_view::<RATES>(*ship),
        }
    }

    /// The view through the general chain (a slewing crane on the paper chain). Out of line, so
    /// the mounted path's code stays small (inlined, it slows the mounted right-hand side;
    /// `docs/benchmarks.md`, "Design decisions"); the ship's motion by value, so the mounted
    /// path keeps it in registers.
    #[inline(never)]
    fn general_view<const RATES: bool>(&self, ship: ShipMotion<T>) -> CraneView<T> {
        let k = self.crane.kinematics(&ship);
        let d = k.jib_head;
        CraneView {
            jib_head: d,
            exits: k.exits.map(|q| q.position - d.position),
            exit_rates: if RATES {
                k.exits.map(|q| q.velocity - d.velocity)
            } else {
                [Vector3::zeros(); 3]
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::CraneConfig;

    /// The mounted and the general path give the same view to rounding.
    #[test]
    fn mounted_and_general_views_agree() {
        let ship = ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.7);
        let mounted = CraneRig::new(Crane::<f64>::paper());
        let general = CraneRig {
            crane: Crane::paper(),
            mount: None,
        };
        let (a, b) = (mounted.view::<true>(&ship), general.view::<true>(&ship));
        assert!((a.jib_head.acceleration - b.jib_head.acceleration).norm() < 1e-13);
        for i in 0..3 {
            assert!((a.exits[i] - b.exits[i]).norm() < 1e-13);
            assert!((a.exit_rates[i] - b.exit_rates[i]).norm() < 1e-13);
        }
        assert_eq!(
            mounted.view::<false>(&ship).exit_rates,
            [Vector3::zeros(); 3]
        );
        // A slewing crane takes the general path.
        let slewed = Crane::paper().with_config(CraneConfig::new(0.3, 0.7).unwrap());
        let v = CraneRig::new(slewed).view::<false>(&ship);
        let k = slewed.kinematics(&ship);
        assert_eq!(v.jib_head, k.jib_head);
    }
}
