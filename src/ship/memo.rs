//! A one-entry memo of a ship-motion source: the last time asked and its motion.
//!
//! An integrator asks for the ship motion at the same instant several times per step (RK4's two
//! midpoint stages, Dormand–Prince's last stage and the event functions at the step's end). For
//! a source that is expensive per call — a direct sum of a few hundred sea harmonics — the memo
//! answers a repeated time from its cache. It compares the bits of `t`, so the answer is the
//! source's own answer for that `t`, bit for bit, and results do not change.

use core::cell::Cell;

use super::{ShipMotion, ShipMotionSource};
use crate::scalar::Scalar;

/// A ship-motion source with a one-entry cache of its last evaluation.
///
/// It holds a [`Cell`], so it is `Send` but not `Sync`: one memo per run (per thread).
///
/// # Example
/// ```
/// use ttas::ship::{Memo, ShipMotionSource, SineExcitation};
/// let sine = SineExcitation::<f64>::paper_condition(1)?;
/// let memo = Memo::new(sine);
/// assert_eq!(memo.ship_motion(0.7), sine.ship_motion(0.7));
/// assert_eq!(memo.ship_motion(0.7), sine.ship_motion(0.7)); // from the cache
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Memo<S, T: Scalar> {
    inner: S,
    /// The last time asked, `None` when the cache is empty. Kept apart from the motion so that a
    /// lookup compares a time without copying the motion out.
    key: Cell<Option<T>>,
    last: Cell<ShipMotion<T>>,
}

impl<T: Scalar, S: ShipMotionSource<T>> Memo<S, T> {
    /// An empty memo over `inner` (owned, or borrowed: `&S` is a source too).
    #[must_use]
    pub fn new(inner: S) -> Self {
        Self {
            inner,
            key: Cell::new(None),
            last: Cell::new(ShipMotion::at_rest()),
        }
    }

    /// The wrapped source.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{Memo, SineExcitation};
    /// let memo = Memo::new(SineExcitation::<f64>::paper_condition(2)?);
    /// assert_eq!(memo.inner().omega(), core::f64::consts::PI / 3.0);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The source, mutable (the cache is cleared: the source may answer differently now).
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{Memo, ShipMotion, ShipMotionSource};
    /// let mut memo = Memo::new(ShipMotion::<f64>::at_rest());
    /// let _ = memo.ship_motion(1.0);
    /// memo.inner_mut().angle.x = 0.1;
    /// assert_eq!(memo.ship_motion(1.0).angle.x, 0.1);
    /// ```
    pub fn inner_mut(&mut self) -> &mut S {
        self.key.set(None);
        &mut self.inner
    }
}

impl<T: Scalar, S: ShipMotionSource<T>> ShipMotionSource<T> for Memo<S, T> {
    // The cache key is the exact `t` asked again: bitwise equality is meant (and a NaN `t`
    // never matches, so it is passed through).
    #[allow(clippy::float_cmp)]
    #[inline]
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        if let Some(t0) = self.key.get()
            && t0 == t
            && (t0.is_sign_negative() == t.is_sign_negative())
        {
            return self.last.get();
        }
        let m = self.inner.ship_motion(t);
        self.key.set(Some(t));
        self.last.set(m);
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::cell::Cell as Counter;

    struct Counting<'a> {
        calls: &'a Counter<u32>,
    }
    impl ShipMotionSource<f64> for Counting<'_> {
        fn ship_motion(&self, t: f64) -> ShipMotion<f64> {
            self.calls.set(self.calls.get() + 1);
            ShipMotion::sine_xy(0.05, 0.1, 1.0, t)
        }
    }

    #[test]
    fn repeated_time_is_served_from_the_cache_and_equal() {
        let calls = Counter::new(0);
        let memo = Memo::new(Counting { calls: &calls });
        let a = memo.ship_motion(0.25);
        let b = memo.ship_motion(0.25);
        assert_eq!(a, b);
        assert_eq!(a, ShipMotion::sine_xy(0.05, 0.1, 1.0, 0.25));
        assert_eq!(calls.get(), 1);
        let _ = memo.ship_motion(0.5);
        let _ = memo.ship_motion(0.25);
        assert_eq!(calls.get(), 3, "one entry: a new time replaces the old one");
        // NaN never matches itself: passed through every time, and the source decides.
        let _ = memo.ship_motion(f64::NAN);
        let _ = memo.ship_motion(f64::NAN);
        assert_eq!(calls.get(), 5);
    }
}
