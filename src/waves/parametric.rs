//! A parametric vessel for users without panel-code data: roll and pitch as damped 1-DOF
//! oscillators driven by the wave slope.
//!
//! ```text
//! k = ω²/g (deep water),  r = ω/ωn,  D(ω) = 1 / (1 − r² + 2iζr)
//! H_roll(ω, β)  = −i · k sin β · D_roll(ω)        (rad per metre of wave amplitude)
//! H_pitch(ω, β) = +i · k cos β · D_pitch(ω)
//! ```
//! At long waves this is the wave slope with a 90° lag, the limit the sample table shows
//! (roll(90°)/k = 1.01 at +π/2 lag; pitch(180°)/k = 0.99 at +π/2 lag). Surge, sway, heave and
//! yaw are zero.

use nalgebra::{Complex, Vector3};

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

use super::dispersion::G_STANDARD;
use super::response::{Dof, ResponseModel};
use super::WaveError;

/// Accepted natural periods of [`ParametricVessel::new`] \[s\]: `[0.1, 1000]`.
pub const PERIOD_RANGE: (f64, f64) = (0.1, 1000.0);

/// Roll and pitch as damped oscillators (natural period, damping ratio); see the
/// [module docs](self).
///
/// # Example
/// ```
/// use ttas::waves::{Dof, ParametricVessel, ResponseModel};
/// let v = ParametricVessel::new(6.96_f64, 0.05, 5.67, 0.1)?;
/// // beam sea at the roll resonance: |H| = k / (2ζ)
/// let w = 2.0 * core::f64::consts::PI / 6.96;
/// let h = v.response(w, core::f64::consts::FRAC_PI_2)?[Dof::Roll.index()];
/// assert!((h.norm() - w * w / 9.81 / 0.1).abs() < 1e-12);
/// # Ok::<(), ttas::waves::WaveError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParametricVessel<T: Scalar> {
    roll_wn: T,
    roll_zeta: T,
    pitch_wn: T,
    pitch_zeta: T,
    g: T,
    /// The periods given (the natural frequencies above are derived from them), kept so that
    /// a serialised vessel rebuilds the same frequencies bit for bit.
    periods: [T; 2],
}

impl<T: Scalar> ParametricVessel<T> {
    /// Roll natural period `roll_period` \[s\] ∈ [`PERIOD_RANGE`] (`[0.1, 1000]` s) and damping
    /// ratio `roll_damping` ∈ (0, 2], pitch likewise; `g` = [`G_STANDARD`] (9.81 m/s²; another
    /// value: [`ParametricVessel::with_gravity`]) in the wavenumber `k = ω²/g`. The response is
    /// defined on `[0,` [`MAX_OMEGA`](super::MAX_OMEGA)`]` rad/s (its
    /// [`frequency_range`](ResponseModel::frequency_range)).
    ///
    /// # Errors
    /// [`ParamError`] naming the offending field.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::waves::ParametricVessel::new(7.0_f64, 0.0, 5.0, 0.1).is_err());
    /// ```
    pub fn new(
        roll_period: T,
        roll_damping: T,
        pitch_period: T,
        pitch_damping: T,
    ) -> Result<Self, ParamError> {
        check::positive("roll_period", roll_period)?;
        check::in_range("roll_period", roll_period, PERIOD_RANGE.0, PERIOD_RANGE.1)?;
        check::positive("roll_damping", roll_damping)?;
        check::in_range("roll_damping", roll_damping, 0.0, 2.0)?;
        check::positive("pitch_period", pitch_period)?;
        check::in_range("pitch_period", pitch_period, PERIOD_RANGE.0, PERIOD_RANGE.1)?;
        check::positive("pitch_damping", pitch_damping)?;
        check::in_range("pitch_damping", pitch_damping, 0.0, 2.0)?;
        Ok(Self {
            roll_wn: T::two_pi() / roll_period,
            roll_zeta: roll_damping,
            pitch_wn: T::two_pi() / pitch_period,
            pitch_zeta: pitch_damping,
            g: lit(G_STANDARD),
            periods: [roll_period, pitch_period],
        })
    }

    /// The same vessel with gravity `g` [m/s²] ∈ `[1e-3, 1e3]` in the deep-water wavenumber
    /// `k = ω²/g` of the wave slope.
    ///
    /// # Errors
    /// [`ParamError`] naming `g`.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Dof, ParametricVessel, ResponseModel};
    /// let standard = ParametricVessel::new(6.96_f64, 0.05, 5.67, 0.1)?;
    /// let v = standard.with_gravity(9.8)?;
    /// assert_eq!(v.g(), 9.8);
    /// let roll = |v: &ParametricVessel<f64>| v.response(0.5, 1.0).map(|h| h[Dof::Roll.index()].norm());
    /// // the wave slope k = ω²/g scales the response by 9.81/9.8
    /// assert!((roll(&v)? / roll(&standard)? - 9.81 / 9.8).abs() < 1e-14);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_gravity(mut self, g: T) -> Result<Self, ParamError> {
        self.g = check::in_range("g", g, 1.0e-3, 1.0e3)?;
        Ok(self)
    }

    /// Gravity in the wavenumber [m/s²] (example: [`ParametricVessel::with_gravity`]).
    #[must_use]
    pub fn g(&self) -> T {
        self.g
    }

    fn oscillator(omega: T, wn: T, zeta: T) -> Complex<T> {
        let r = omega / wn;
        Complex::new(T::one() - r * r, lit::<T>(2.0) * zeta * r).inv()
    }
}

impl<T: Scalar> ResponseModel<T> for ParametricVessel<T> {
    fn response(&self, omega: T, heading: T) -> Result<[Complex<T>; 6], WaveError> {
        check::non_negative("omega", omega)?;
        if omega > lit::<T>(super::MAX_OMEGA) {
            return Err(WaveError::OutOfTable {
                field: "omega",
                value: crate::scalar::to_f64(omega),
                min: 0.0,
                max: super::MAX_OMEGA,
            });
        }
        check::finite("heading", heading)?;
        let k = omega * omega / self.g;
        let (s, c) = heading.sin_cos();
        let minus_i = Complex::new(T::zero(), -T::one());
        let z = Complex::new(T::zero(), T::zero());
        let mut h = [z; 6];
        h[Dof::Roll.index()] =
            minus_i * Self::oscillator(omega, self.roll_wn, self.roll_zeta) * (k * s);
        h[Dof::Pitch.index()] =
            -minus_i * Self::oscillator(omega, self.pitch_wn, self.pitch_zeta) * (k * c);
        Ok(h)
    }
    fn reference_point(&self) -> Vector3<T> {
        Vector3::zeros()
    }
    fn frequency_range(&self) -> (T, T) {
        (T::zero(), lit(super::MAX_OMEGA))
    }
}

/// `serde` (feature `serde`): `{roll_period, roll_damping, pitch_period, pitch_damping, g}`
/// \[s, –, m/s²\], validated by [`ParametricVessel::new`] and
/// [`ParametricVessel::with_gravity`]; `g` defaults to [`G_STANDARD`], the other fields are
/// required.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::ParametricVessel;
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "ParametricVessel",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct Repr<T: Scalar> {
        roll_period: T,
        roll_damping: T,
        pitch_period: T,
        pitch_damping: T,
        #[serde(default = "g_standard")]
        g: T,
    }

    fn g_standard<T: Scalar>() -> T {
        crate::scalar::lit(super::G_STANDARD)
    }

    impl<T: Scalar> From<&ParametricVessel<T>> for Repr<T> {
        fn from(v: &ParametricVessel<T>) -> Self {
            Self {
                roll_period: v.periods[0],
                roll_damping: v.roll_zeta,
                pitch_period: v.periods[1],
                pitch_damping: v.pitch_zeta,
                g: v.g,
            }
        }
    }

    impl<T: Scalar> Repr<T> {
        fn build(self) -> Result<ParametricVessel<T>, ParamError> {
            ParametricVessel::new(
                self.roll_period,
                self.roll_damping,
                self.pitch_period,
                self.pitch_damping,
            )?
            .with_gravity(self.g)
        }
    }

    crate::serde_impls::via_repr!(ParametricVessel, Repr);
}
