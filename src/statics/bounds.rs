//! Tension bounds: per tagline `0 ≤ T_min,i ≤ T_i ≤ T_max,i` and the hoist minimum
//! `F_R ≥ F_R,min ≥ 0` (paper Eq. 39–40), the one type the statics, the controllers and the
//! closed loop share.

use nalgebra::Vector3;

use crate::scalar::{lit, to_f64, Scalar};
use crate::validate::{check, ParamError};

const T_MIN_NAMES: [&str; 3] = ["t_min[0]", "t_min[1]", "t_min[2]"];
const T_MAX_NAMES: [&str; 3] = ["t_max[0]", "t_max[1]", "t_max[2]"];

/// Tension bounds: per tagline `0 ≤ T_min,i ≤ T_i ≤ T_max,i` (finite) and the hoist minimum
/// `F_R ≥ F_R,min ≥ 0` \[N\].
///
/// Taglines only pull, so `T_min,i ≥ 0`; `F_R,min = 0` is the paper's `F_Rz ≥ 0` (Eq. 39).
///
/// # Example
/// ```
/// use ttas::{statics::TensionBounds, ParamError};
/// let b = TensionBounds::uniform(5.0, 400.0, 0.0).unwrap();
/// assert_eq!(b.t_max(), [400.0; 3]);
/// let e = TensionBounds::new([0.0, 50.0, 0.0], [100.0, 40.0, 100.0], 0.0).unwrap_err();
/// assert!(matches!(e, ParamError::Inconsistent { field: "t_min[1]", other: "t_max[1]", .. }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionBounds<T: Scalar> {
    pub(super) t_min: [T; 3],
    pub(super) t_max: [T; 3],
    pub(super) hoist_min: T,
}

impl<T: Scalar> TensionBounds<T> {
    /// Builds and validates the bounds \[N\].
    ///
    /// # Errors
    /// [`ParamError`] naming `t_min[i]` (not finite or negative), `t_max[i]` (not finite),
    /// `t_min[i]`/`t_max[i]` ([`ParamError::Inconsistent`] if `T_min > T_max`) or `hoist_min`.
    ///
    /// # Example
    /// ```
    /// use ttas::{statics::TensionBounds, ParamError};
    /// let e = TensionBounds::new([-1.0, 0.0, 0.0], [9.0; 3], 0.0).unwrap_err();
    /// assert_eq!(e, ParamError::Negative { field: "t_min[0]", value: -1.0 });
    /// ```
    pub fn new(t_min: [T; 3], t_max: [T; 3], hoist_min: T) -> Result<Self, ParamError> {
        for i in 0..3 {
            check::non_negative(T_MIN_NAMES[i], t_min[i])?;
            check::finite(T_MAX_NAMES[i], t_max[i])?;
            if t_min[i] > t_max[i] {
                return Err(ParamError::Inconsistent {
                    field: T_MIN_NAMES[i],
                    value: to_f64(t_min[i]),
                    other: T_MAX_NAMES[i],
                    other_value: to_f64(t_max[i]),
                });
            }
        }
        check::non_negative("hoist_min", hoist_min)?;
        Ok(Self {
            t_min,
            t_max,
            hoist_min,
        })
    }

    /// The same bounds on all three taglines.
    ///
    /// # Errors
    /// As [`TensionBounds::new`], naming `t_min`, `t_max` (one value for all three lines) or
    /// `hoist_min`.
    ///
    /// # Example
    /// ```
    /// use ttas::{statics::TensionBounds, ParamError};
    /// let b = TensionBounds::uniform(0.0, 100.0, 10.0).unwrap();
    /// assert_eq!(b.hoist_min(), 10.0);
    /// assert!(matches!(TensionBounds::uniform(10.0, 5.0, 0.0),
    ///                  Err(ParamError::Inconsistent { field: "t_min", other: "t_max", .. })));
    /// ```
    pub fn uniform(t_min: T, t_max: T, hoist_min: T) -> Result<Self, ParamError> {
        check::non_negative("t_min", t_min)?;
        check::finite("t_max", t_max)?;
        if t_min > t_max {
            return Err(ParamError::Inconsistent {
                field: "t_min",
                value: to_f64(t_min),
                other: "t_max",
                other_value: to_f64(t_max),
            });
        }
        Self::new([t_min; 3], [t_max; 3], hoist_min)
    }

    /// Lower tagline bounds `T_min,i` \[N\].
    #[must_use]
    pub fn t_min(&self) -> [T; 3] {
        self.t_min
    }
    /// Upper tagline bounds `T_max,i` \[N\].
    #[must_use]
    pub fn t_max(&self) -> [T; 3] {
        self.t_max
    }
    /// Hoist minimum `F_R,min` \[N\].
    #[must_use]
    pub fn hoist_min(&self) -> T {
        self.hoist_min
    }

    /// The seven slacks of a state (≥ 0 when satisfied) \[N\]:
    /// `[T1−T_min,1, T2−T_min,2, T3−T_min,3, T_max,1−T1, T_max,2−T2, T_max,3−T3, F_R−F_R,min]`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let b = ttas::statics::TensionBounds::uniform(0.0, 10.0, 1.0).unwrap();
    /// let s = b.slacks(&Vector3::new(1.0, 2.0, 3.0), 4.0);
    /// assert_eq!(s, [1.0, 2.0, 3.0, 9.0, 8.0, 7.0, 3.0]);
    /// ```
    #[must_use]
    pub fn slacks(&self, tensions: &Vector3<T>, hoist: T) -> [T; 7] {
        let t = tensions;
        [
            t.x - self.t_min[0],
            t.y - self.t_min[1],
            t.z - self.t_min[2],
            self.t_max[0] - t.x,
            self.t_max[1] - t.y,
            self.t_max[2] - t.z,
            hoist - self.hoist_min,
        ]
    }

    /// The smallest of the seven [`slacks`](Self::slacks) \[N\]: ≥ 0 iff the state satisfies every
    /// bound.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let b = ttas::statics::TensionBounds::uniform(0.0, 10.0, 1.0).unwrap();
    /// assert_eq!(b.margin(&Vector3::new(1.0, 2.0, 3.0), 4.0), 1.0);
    /// assert_eq!(b.margin(&Vector3::new(1.0, 12.0, 3.0), 4.0), -2.0);
    /// ```
    #[must_use]
    pub fn margin(&self, tensions: &Vector3<T>, hoist: T) -> T {
        let s = self.slacks(tensions, hoist);
        s.iter().fold(s[6], |m, &x| m.min(x))
    }

    /// The actuator range of this crate's studies: `\[5, 150\]` N on every tagline, no hoist
    /// minimum (`F_R,min = 0`, the paper's Eq. 39).
    ///
    /// # Example
    /// ```
    /// let b = ttas::statics::TensionBounds::<f64>::actuator_default();
    /// assert_eq!((b.t_min(), b.t_max(), b.hoist_min()), ([5.0; 3], [150.0; 3], 0.0));
    /// ```
    #[must_use]
    pub fn actuator_default() -> Self {
        Self {
            t_min: [lit(5.0); 3],
            t_max: [lit(150.0); 3],
            hoist_min: T::zero(),
        }
    }

    /// The same tagline bounds with another hoist minimum `F_R,min` \[N\].
    ///
    /// # Errors
    /// [`ParamError`] naming `hoist_min` (not finite or negative).
    ///
    /// # Example
    /// ```
    /// let b = ttas::statics::TensionBounds::<f64>::actuator_default().with_hoist_min(73.5)?;
    /// assert_eq!(b.hoist_min(), 73.5);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_hoist_min(mut self, hoist_min: T) -> Result<Self, ParamError> {
        self.hoist_min = check::non_negative("hoist_min", hoist_min)?;
        Ok(self)
    }

    /// Tension `x` of tagline `line` (0–2) clamped into `\[T_min, T_max\]`; NaN maps to
    /// `T_min` (a controller's command is never NaN). A `line` beyond 2 uses tagline 3's bounds.
    ///
    /// # Example
    /// ```
    /// let b = ttas::statics::TensionBounds::new([5.0, 0.0, 0.0], [150.0, 90.0, 90.0], 0.0)?;
    /// assert_eq!(b.clamp_line(0, 200.0_f64), 150.0);
    /// assert_eq!(b.clamp_line(1, 200.0), 90.0);
    /// assert_eq!(b.clamp_line(0, f64::NAN), 5.0);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    #[inline]
    pub fn clamp_line(&self, line: usize, x: T) -> T {
        let i = line.min(2);
        let (lo, hi) = (self.t_min[i], self.t_max[i]);
        // Comparisons rather than `max`/`min`, whose NaN rule costs instructions on every call:
        // NaN and ±∞ take the `else` branch.
        if x.is_finite() {
            let x = if x > lo { x } else { lo };
            if x < hi {
                x
            } else {
                hi
            }
        } else {
            lo
        }
    }

    /// The three tensions clamped into their bounds ([`TensionBounds::clamp_line`] each).
    ///
    /// # Example
    /// ```
    /// let b = ttas::statics::TensionBounds::<f64>::actuator_default();
    /// assert_eq!(b.clamp_lines([0.0, 20.0, 1e9]), [5.0, 20.0, 150.0]);
    /// ```
    #[must_use]
    #[inline]
    pub fn clamp_lines(&self, t: [T; 3]) -> [T; 3] {
        [
            self.clamp_line(0, t[0]),
            self.clamp_line(1, t[1]),
            self.clamp_line(2, t[2]),
        ]
    }

    /// Whether any non-zero command is at a bound: `T_i ≥ T_max,i`, or `0 < T_i ≤ T_min,i` (a
    /// zero command is a slack line, not a tension held at its lower bound).
    ///
    /// # Example
    /// ```
    /// let b = ttas::statics::TensionBounds::<f64>::actuator_default();
    /// assert!(b.is_saturated(&[5.0, 20.0, 20.0]) && b.is_saturated(&[20.0, 150.0, 20.0]));
    /// assert!(!b.is_saturated(&[0.0, 20.0, 20.0]));
    /// ```
    #[must_use]
    pub fn is_saturated(&self, commands: &[T; 3]) -> bool {
        (0..3).any(|i| {
            let c = commands[i];
            c >= self.t_max[i] || (c <= self.t_min[i] && c > T::zero())
        })
    }

    /// Clamps each tension into its bounds and the hoist tension to `≥ F_R,min`.
    #[inline]
    pub(crate) fn clamp(&self, t: &Vector3<T>, hoist: T) -> (Vector3<T>, T) {
        (
            Vector3::new(
                t.x.max(self.t_min[0]).min(self.t_max[0]),
                t.y.max(self.t_min[1]).min(self.t_max[1]),
                t.z.max(self.t_min[2]).min(self.t_max[2]),
            ),
            hoist.max(self.hoist_min),
        )
    }
}

/// `serde` (feature `serde`): `{t_min, t_max, hoist_min}` \[N\] (`t_min`, `t_max` arrays of
/// three), validated by [`TensionBounds::new`]; missing fields take
/// [`TensionBounds::actuator_default`].
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::TensionBounds;
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "TensionBounds",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        t_min: [T; 3],
        t_max: [T; 3],
        hoist_min: T,
    }

    impl<T: Scalar> From<&TensionBounds<T>> for Repr<T> {
        fn from(b: &TensionBounds<T>) -> Self {
            Self {
                t_min: b.t_min,
                t_max: b.t_max,
                hoist_min: b.hoist_min,
            }
        }
    }

    impl<T: Scalar> Default for Repr<T> {
        fn default() -> Self {
            Self::from(&TensionBounds::actuator_default())
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<TensionBounds<T>, ParamError> {
            TensionBounds::new(self.t_min, self.t_max, self.hoist_min)
        }
    }

    crate::serde_impls::via_repr!(TensionBounds, Repr);
}

#[cfg(test)]
mod tests {
    use super::TensionBounds;

    /// `clamp_line` is written with comparisons: it equals `max`/`min` clamping for every finite
    /// input (bounds themselves, just inside and outside them, signed zeros, the extremes) and
    /// gives `T_min` for NaN and both infinities.
    #[test]
    #[allow(clippy::float_cmp)] // exact equality is the claim (signed zeros compare equal)
    fn clamp_line_is_max_min_clamping_and_t_min_for_non_finite() {
        let b = TensionBounds::new([5.0, 0.0, 2.5], [150.0, 90.0, 2.5], 0.0).unwrap();
        let xs = [
            -f64::MAX,
            -1e9,
            -1.0,
            -0.0,
            0.0,
            1e-300,
            2.5,
            4.999_999,
            5.0,
            5.000_001,
            20.0,
            89.999,
            90.0,
            90.001,
            149.999,
            150.0,
            150.001,
            1e9,
            f64::MAX,
        ];
        for line in 0..4 {
            let i = line.min(2);
            for x in xs {
                let want = x.max(b.t_min()[i]).min(b.t_max()[i]);
                let got = b.clamp_line(line, x);
                // equal as numbers; a bound of 0 may come back as +0 where max gives −0
                assert_eq!(got, want, "line {line}, x {x}");
                assert!(got >= b.t_min()[i] && got <= b.t_max()[i]);
            }
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(b.clamp_line(line, x).to_bits(), b.t_min()[i].to_bits());
            }
        }
    }
}
