//! The run-time choice of a ship-motion source, for programs that read the ship from a file.

use super::{HeldMotion, ShipMotion, ShipMotionSource, SineExcitation, TabulatedMotion};
use crate::scalar::Scalar;

#[cfg(feature = "std")]
use super::{RecordedMotion, VesselMotion};

/// Any of the crate's ship-motion sources, chosen at run time (a scenario file's `[ship]`).
///
/// Static dispatch through a `match`: no allocation, no virtual call. The table variant holds
/// its nodes in a `Vec` (with `std`) or a borrowed slice.
///
/// # Example
/// ```
/// use ttas::ship::{AnyShip, ShipMotion, ShipMotionSource, SineExcitation};
/// let sine = SineExcitation::<f64>::paper_condition(1)?;
/// let ships = [AnyShip::Still, AnyShip::Sine(sine)];
/// assert_eq!(ships[0].ship_motion(3.0), ShipMotion::at_rest());
/// assert_eq!(ships[1].ship_motion(3.0), sine.ship_motion(3.0));
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum AnyShip<T: Scalar> {
    /// Level, at rest (a fixed crane base).
    Still,
    /// The paper's regular excitation.
    Sine(SineExcitation<T>),
    /// A sea spectrum through the vessel's RAOs, summed directly.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Vessel(VesselMotion<T>),
    /// A quintic Hermite table of any source.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Table(TabulatedMotion<T, Vec<super::MotionNode<T>>>),
    /// A recorded time series.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Recorded(RecordedMotion<T>),
    /// A motion the caller sets sample by sample, held over each interval (a vessel model in
    /// another co-simulation unit).
    Held(HeldMotion<T>),
    /// A table over borrowed nodes (no_std).
    #[cfg(not(feature = "std"))]
    Table(TabulatedMotion<T, &'static [super::MotionNode<T>]>),
}

impl<T: Scalar> ShipMotionSource<T> for AnyShip<T> {
    #[inline]
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        match self {
            AnyShip::Still => ShipMotion::at_rest(),
            AnyShip::Sine(s) => s.ship_motion(t),
            #[cfg(feature = "std")]
            AnyShip::Vessel(v) => v.ship_motion(t),
            AnyShip::Table(m) => m.ship_motion(t),
            AnyShip::Held(h) => h.ship_motion(t),
            #[cfg(feature = "std")]
            AnyShip::Recorded(r) => r.ship_motion(t),
        }
    }
}
