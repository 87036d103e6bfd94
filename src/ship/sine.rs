//! The paper's regular excitation (§5) and its generalisation: the ship rolls and pitches
//! sinusoidally, each axis with its own signed amplitude, frequency and phase.
//!
//! ```text
//! θ1x(t) = ax sin(ωx t + φx),   θ̇1x = ax ωx cos(ωx t + φx),   θ̈1x = −ax ωx² sin(ωx t + φx)
//! θ1y(t) = ay sin(ωy t + φy)    (likewise)
//! ```
//!
//! The paper's Conditions 1–3 ([`SineExcitation::paper_condition`]) are `ωx = ωy = π/3` rad/s,
//! `φx = φy = 0`. With equal frequencies and zero phases the motion is computed by
//! [`ShipMotion::sine_xy`], bit for bit what the two-parameter form always computed.

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

use super::{ShipMotion, ShipMotionSource};

/// One axis of a [`SineExcitation`]: `a sin(ω t + φ)`, before validation (plain data; the
/// ranges are checked by [`SineExcitation::per_axis`]).
///
/// # Example
/// ```
/// use ttas::ship::SineAxis;
/// let x = SineAxis { amplitude: -0.05_f64, omega: 1.0, phase: 0.5 };
/// assert_eq!(SineAxis::still(), SineAxis { amplitude: 0.0_f64, omega: 1.0, phase: 0.0 });
/// # let _ = x;
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineAxis<T: Scalar> {
    /// Signed amplitude `a` \[rad\] ∈ `[−π/2, π/2]` (a negative amplitude is the same motion
    /// half a period later).
    pub amplitude: T,
    /// Angular frequency `ω` \[rad/s\] ∈ `(0,` [`SineExcitation::MAX_OMEGA`]`]`.
    pub omega: T,
    /// Phase `φ` \[rad\] ∈ `[−2π, 2π]`.
    pub phase: T,
}

impl<T: Scalar> SineAxis<T> {
    /// No motion about this axis: amplitude 0, `ω = 1` rad/s, phase 0.
    ///
    /// # Example
    /// See [`SineAxis`].
    #[must_use]
    pub fn still() -> Self {
        Self {
            amplitude: T::zero(),
            omega: T::one(),
            phase: T::zero(),
        }
    }

    /// Angle, rate and acceleration at `t`.
    #[inline(always)]
    fn eval(&self, t: T) -> (T, T, T) {
        let mut arg = self.omega * t;
        if !arg.is_finite() {
            // ωt overflowed for a huge finite t: reduce t modulo the period first (as
            // `ShipMotion::sine_xy` does).
            arg = self.omega * (t % (T::two_pi() / self.omega));
        }
        let (s, c) = crate::trig::sin_cos(arg + self.phase);
        let a = self.amplitude;
        let w = self.omega;
        (a * s, a * w * c, -a * (w * w) * s)
    }
}

/// Regular roll and pitch, each axis with its own signed amplitude, frequency and phase:
///
/// ```text
/// θ1x(t) = ax sin(ωx t + φx),   θ̇1x = ax ωx cos(ωx t + φx),   θ̈1x = −ax ωx² sin(ωx t + φx)
/// θ1y(t) = ay sin(ωy t + φy)    (likewise)
/// ```
///
/// The paper's excitation (§5) is `ωx = ωy`, `φx = φy = 0`; with equal frequencies and zero
/// phases the motion is [`ShipMotion::sine_xy`], bit for bit.
///
/// # Example
/// ```
/// use ttas::ship::{SineAxis, SineExcitation, ShipMotionSource};
/// let c = SineExcitation::new(0.05_f64, -0.1, 1.0).unwrap();
/// assert!(SineExcitation::new(0.05_f64, 0.1, -1.0).is_err());
/// // pitch a quarter period behind roll, at another frequency
/// let e = SineExcitation::per_axis(
///     SineAxis { amplitude: 0.05_f64, omega: 1.0, phase: 0.0 },
///     SineAxis { amplitude: 0.03, omega: 0.8, phase: -core::f64::consts::FRAC_PI_2 },
/// ).unwrap();
/// assert!((e.ship_motion(0.0).angle.y + 0.03).abs() < 1e-15);
/// # let _ = c;
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineExcitation<T: Scalar> {
    x: SineAxis<T>,
    y: SineAxis<T>,
    /// `ωx = ωy` and both phases zero: evaluated by [`ShipMotion::sine_xy`] (the paper's form).
    synchronous: bool,
}

impl<T: Scalar> SineExcitation<T> {
    /// Largest accepted angular frequency \[rad/s\].
    pub const MAX_OMEGA: f64 = 1e3;

    /// Signed amplitudes about x and y \[rad\] (each within `[−π/2, π/2]`), one angular frequency
    /// `0 < omega ≤` [`SineExcitation::MAX_OMEGA`] \[rad/s\] for both axes, no phase (ship motions
    /// are below 10 rad/s; the bound keeps `omega²` and every output finite for every finite
    /// `t`).
    ///
    /// # Errors
    /// [`ParamError`] naming `amp_x`, `amp_y` or `omega`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::ship::SineExcitation::new(f64::NAN, 0.1, 1.0).is_err());
    /// ```
    pub fn new(amp_x: T, amp_y: T, omega: T) -> Result<Self, ParamError> {
        let half_pi = core::f64::consts::FRAC_PI_2;
        check::in_range("amp_x", amp_x, -half_pi, half_pi)?;
        check::in_range("amp_y", amp_y, -half_pi, half_pi)?;
        check::positive("omega", omega)?;
        check::in_range("omega", omega, 0.0, Self::MAX_OMEGA)?;
        let axis = |amplitude| SineAxis {
            amplitude,
            omega,
            phase: T::zero(),
        };
        Ok(Self {
            x: axis(amp_x),
            y: axis(amp_y),
            synchronous: true,
        })
    }

    /// Each axis with its own signed amplitude, frequency and phase ([`SineAxis`]: amplitude
    /// \[rad\] ∈ `[−π/2, π/2]`, `0 < ω ≤` [`SineExcitation::MAX_OMEGA`] \[rad/s\], phase \[rad\] ∈
    /// `[−2π, 2π]`).
    ///
    /// # Errors
    /// [`ParamError`] naming `amp_x`, `omega_x`, `phase_x`, `amp_y`, `omega_y` or `phase_y`.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{SineAxis, SineExcitation};
    /// let x = SineAxis { amplitude: 0.1_f64, omega: 1.0, phase: 0.0 };
    /// let e = SineExcitation::per_axis(x, SineAxis { phase: 7.0, ..x }).unwrap_err();
    /// assert!(matches!(e, ttas::ParamError::OutOfRange { field: "phase_y", .. }));
    /// // equal frequencies, zero phases: the two-parameter form, bit for bit
    /// assert_eq!(SineExcitation::per_axis(x, x)?, SineExcitation::new(0.1, 0.1, 1.0)?);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn per_axis(x: SineAxis<T>, y: SineAxis<T>) -> Result<Self, ParamError> {
        let half_pi = core::f64::consts::FRAC_PI_2;
        let tau = core::f64::consts::TAU;
        for (axis, [amp, omega, phase]) in [
            (&x, ["amp_x", "omega_x", "phase_x"]),
            (&y, ["amp_y", "omega_y", "phase_y"]),
        ] {
            check::in_range(amp, axis.amplitude, -half_pi, half_pi)?;
            check::positive(omega, axis.omega)?;
            check::in_range(omega, axis.omega, 0.0, Self::MAX_OMEGA)?;
            check::in_range(phase, axis.phase, -tau, tau)?;
        }
        // `== 0` also holds for −0: sin(ωt − 0) = sin(ωt) bit for bit.
        let synchronous = x.omega == y.omega && x.phase.is_zero() && y.phase.is_zero();
        let zero_phase = |a: SineAxis<T>| SineAxis {
            phase: if a.phase.is_zero() {
                T::zero()
            } else {
                a.phase
            },
            ..a
        };
        Ok(Self {
            x: zero_phase(x),
            y: zero_phase(y),
            synchronous,
        })
    }

    /// The paper's Conditions 1–3: `(3°, 6°)`, `(6°, 3°)`, `(4°, 4°)` at `ω = π/3` rad/s.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] for a condition other than 1, 2, 3.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::ship::SineExcitation::<f64>::paper_condition(4).is_err());
    /// ```
    pub fn paper_condition(condition: u8) -> Result<Self, ParamError> {
        let (ax, ay) = match condition {
            1 => (3.0, 6.0),
            2 => (6.0, 3.0),
            3 => (4.0, 4.0),
            _ => {
                return Err(ParamError::OutOfRange {
                    field: "condition",
                    value: f64::from(condition),
                    min: 1.0,
                    max: 3.0,
                })
            }
        };
        Self::new(
            lit(f64::to_radians(ax)),
            lit(f64::to_radians(ay)),
            lit(core::f64::consts::PI / 3.0),
        )
    }

    /// The x axis `(amplitude, ω, φ)`.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::{SineAxis, SineExcitation};
    /// let e = SineExcitation::new(0.1_f64, 0.2, 1.0)?;
    /// assert_eq!(e.axis_x(), SineAxis { amplitude: 0.1, omega: 1.0, phase: 0.0 });
    /// assert_eq!(e.axis_y().amplitude, e.amp_y());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn axis_x(&self) -> SineAxis<T> {
        self.x
    }
    /// The y axis `(amplitude, ω, φ)` (example: [`SineExcitation::axis_x`]).
    #[must_use]
    pub fn axis_y(&self) -> SineAxis<T> {
        self.y
    }
    /// Amplitude about x \[rad\] (signed).
    #[must_use]
    pub fn amp_x(&self) -> T {
        self.x.amplitude
    }
    /// Amplitude about y \[rad\] (signed).
    #[must_use]
    pub fn amp_y(&self) -> T {
        self.y.amplitude
    }
    /// Angular frequency of the x axis \[rad/s\] (that of both axes for [`SineExcitation::new`];
    /// the y axis': [`SineExcitation::axis_y`]).
    #[must_use]
    pub fn omega(&self) -> T {
        self.x.omega
    }
}

impl<T: Scalar> ShipMotionSource<T> for SineExcitation<T> {
    #[inline(always)]
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        if self.synchronous {
            return ShipMotion::sine_xy(self.x.amplitude, self.y.amplitude, self.x.omega, t);
        }
        let (ax, rx, accx) = self.x.eval(t);
        let (ay, ry, accy) = self.y.eval(t);
        let mut m = ShipMotion::at_rest();
        m.angle.x = ax;
        m.angle.y = ay;
        m.angle_rate.x = rx;
        m.angle_rate.y = ry;
        m.angle_acc.x = accx;
        m.angle_acc.y = accy;
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ship::ShipMotionSource;

    /// Equal frequencies and zero phases give `ShipMotion::sine_xy` bit for bit; a phase of
    /// zero given as −0 too.
    #[test]
    fn synchronous_is_the_paper_form() {
        let w = core::f64::consts::PI / 3.0;
        let x = SineAxis {
            amplitude: 0.05,
            omega: w,
            phase: -0.0,
        };
        let y = SineAxis {
            amplitude: -0.1,
            ..x
        };
        let e = SineExcitation::per_axis(x, y).unwrap();
        for t in [0.0, 0.3, 1.7, 123.4, 1e300] {
            assert_eq!(e.ship_motion(t), ShipMotion::sine_xy(0.05, -0.1, w, t));
        }
    }

    /// Per-axis frequency and phase against the formulas written out (same `sin_cos`; the only
    /// rounding difference is none: the same operations in the same order, so exact).
    #[test]
    fn per_axis_formulas() {
        let x = SineAxis {
            amplitude: 0.05_f64,
            omega: 1.1,
            phase: 0.4,
        };
        let y = SineAxis {
            amplitude: -0.02,
            omega: 0.7,
            phase: -1.0,
        };
        let e = SineExcitation::per_axis(x, y).unwrap();
        for t in [0.0, 0.5, 9.25] {
            let m = e.ship_motion(t);
            for (a, got) in [
                (x, [m.angle.x, m.angle_rate.x, m.angle_acc.x]),
                (y, [m.angle.y, m.angle_rate.y, m.angle_acc.y]),
            ] {
                let (s, c) = crate::trig::sin_cos(a.omega * t + a.phase);
                let want = [
                    a.amplitude * s,
                    a.amplitude * a.omega * c,
                    -a.amplitude * (a.omega * a.omega) * s,
                ];
                // bit for bit: the same operations in the same order
                assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits));
            }
            assert_eq!(m.angle.z.to_bits(), 0.0_f64.to_bits());
            assert_eq!(m.translation.position, nalgebra::Vector3::zeros());
        }
        // huge t stays finite
        let m = e.ship_motion(f64::MAX);
        assert!(m
            .angle
            .iter()
            .chain(m.angle_acc.iter())
            .all(|v| v.is_finite()));
    }

    /// A negative amplitude is the positive one half a period later.
    #[test]
    fn negative_amplitude_is_a_half_period_shift() {
        let w = 0.9_f64;
        let neg = SineExcitation::new(-0.05, 0.0, w).unwrap();
        let pos = SineExcitation::per_axis(
            SineAxis {
                amplitude: 0.05,
                omega: w,
                phase: core::f64::consts::PI,
            },
            SineAxis {
                amplitude: 0.0,
                omega: w,
                phase: 0.0,
            },
        )
        .unwrap();
        for t in [0.0, 0.4, 2.0] {
            // sin(x + π) = −sin x to within a few ulps of the angle: 1e-16 rad on 0.05 rad.
            assert!((neg.ship_motion(t).angle.x - pos.ship_motion(t).angle.x).abs() < 1e-16);
        }
    }

    #[test]
    fn per_axis_validation_names_the_axis() {
        let ok = SineAxis {
            amplitude: 0.1_f64,
            omega: 1.0,
            phase: 0.0,
        };
        let cases = [
            (
                SineAxis {
                    amplitude: 2.0,
                    ..ok
                },
                ok,
                "amp_x",
            ),
            (ok, SineAxis { omega: 0.0, ..ok }, "omega_y"),
            (SineAxis { omega: 1e4, ..ok }, ok, "omega_x"),
            (
                ok,
                SineAxis {
                    phase: f64::NAN,
                    ..ok
                },
                "phase_y",
            ),
            (SineAxis { phase: -7.0, ..ok }, ok, "phase_x"),
        ];
        for (x, y, field) in cases {
            let got = match SineExcitation::per_axis(x, y).unwrap_err() {
                ParamError::NotFinite { field, .. }
                | ParamError::NotPositive { field, .. }
                | ParamError::OutOfRange { field, .. } => field,
                _ => "other",
            };
            assert_eq!(got, field);
        }
    }
}

/// `serde` (feature `serde`): `{amp_x, amp_y, omega, omega_x, omega_y, phase_x, phase_y}`
/// \[rad, rad/s, rad\], validated by [`SineExcitation::per_axis`]. `amp_x`, `amp_y` are
/// required (signed); `omega` is the frequency of both axes, `omega_x` / `omega_y` override it
/// for one axis (`omega` may be left out when both are given); `phase_x`, `phase_y` default to
/// 0. A value serialises as `{amp_x, amp_y, omega}` when its frequencies are equal (plus the
/// phases that are not zero), else with `omega_x`, `omega_y`.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{SineAxis, SineExcitation};
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "SineExcitation",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        amp_x: T,
        amp_y: T,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        omega: Option<T>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        omega_x: Option<T>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        omega_y: Option<T>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        phase_x: Option<T>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        phase_y: Option<T>,
    }

    impl<T: Scalar> From<&SineExcitation<T>> for Repr<T> {
        fn from(s: &SineExcitation<T>) -> Self {
            let same = s.x.omega == s.y.omega;
            let phase = |p: T| (!p.is_zero()).then_some(p);
            Self {
                amp_x: s.x.amplitude,
                amp_y: s.y.amplitude,
                omega: same.then_some(s.x.omega),
                omega_x: (!same).then_some(s.x.omega),
                omega_y: (!same).then_some(s.y.omega),
                phase_x: phase(s.x.phase),
                phase_y: phase(s.y.phase),
            }
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<SineExcitation<T>, ParamError> {
            // A frequency given nowhere is reported as the missing `omega` (NaN: not finite).
            if let Some(w) = self.omega {
                // Named `omega` (not `omega_x`) when it is the key the document gave.
                crate::validate::check::positive("omega", w)?;
                crate::validate::check::in_range("omega", w, 0.0, SineExcitation::<T>::MAX_OMEGA)?;
            }
            let omega = |axis: Option<T>| axis.or(self.omega);
            let missing = |field| ParamError::NotFinite {
                field,
                value: f64::NAN,
            };
            let x = SineAxis {
                amplitude: self.amp_x,
                omega: omega(self.omega_x).ok_or(missing("omega"))?,
                phase: self.phase_x.unwrap_or_else(T::zero),
            };
            let y = SineAxis {
                amplitude: self.amp_y,
                omega: omega(self.omega_y).ok_or(missing("omega"))?,
                phase: self.phase_y.unwrap_or_else(T::zero),
            };
            SineExcitation::per_axis(x, y)
        }
    }

    crate::serde_impls::via_repr!(SineExcitation, Repr);
}
