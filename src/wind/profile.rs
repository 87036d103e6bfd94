//! The mean wind: speed `U10` at the reference height `H` = 10 m, direction, and the vertical
//! profile (DNV-RP-C205 §2.3.2, wind speed profiles):
//!
//! ```text
//! logarithmic  U(h) = U10 (1 + ln(h/H) / ln(H/z0))   for h > z0,  0 for h ≤ z0
//! power law    U(h) = U10 (h/H)^α                     for h > 0,   0 for h ≤ 0
//! uniform      U(h) = U10                             for h > 0,   0 for h ≤ 0
//! ```
//!
//! `h` is the height above the still-water level \[m\] and `z0` the roughness length \[m\]
//! (the standard tabulates 1e-4 m for open sea without waves and 1e-4 to 1e-2 m with waves);
//! `α` the power-law exponent (0.12 for open sea: [`WindProfile::open_sea`]). The logarithmic
//! law is the neutral-stability one, `ln(h/z0)/ln(H/z0)` rewritten; below `z0` the air is
//! taken at rest (the law would turn negative). The direction `β` is the one the wind blows
//! **towards**, from `x0` towards `y0` (the [module](super) conventions).

use nalgebra::Vector3;

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

use super::{is_nan, MAX_WIND_SPEED, REFERENCE_HEIGHT};

/// Range of accepted roughness lengths `z0` \[m\]: `[1e-6, 1]` (calm sea to rough land; below
/// the reference height, so the logarithmic law is increasing).
pub const Z0_RANGE: (f64, f64) = (1.0e-6, 1.0);

/// The vertical profile of the mean wind speed. Valid by construction.
///
/// # Example
/// ```
/// use ttas::wind::WindProfile;
/// let p = WindProfile::<f64>::power(0.12)?;
/// assert_eq!(p.factor(10.0), 1.0);
/// assert!((p.factor(20.0) - 2f64.powf(0.12)).abs() < 1e-15);
/// assert!(WindProfile::<f64>::logarithmic(0.0).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindProfile<T: Scalar> {
    kind: ProfileKind<T>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum ProfileKind<T: Scalar> {
    Logarithmic { z0: T, inv_ln_h_z0: T },
    Power { alpha: T },
    Uniform,
}

impl<T: Scalar> WindProfile<T> {
    /// The logarithmic profile with roughness length `z0` \[m\] in [`Z0_RANGE`].
    ///
    /// # Errors
    /// [`ParamError`] naming `z0`.
    pub fn logarithmic(z0: T) -> Result<Self, ParamError> {
        check::in_range("z0", z0, Z0_RANGE.0, Z0_RANGE.1)?;
        let h = lit::<T>(REFERENCE_HEIGHT);
        Ok(Self {
            kind: ProfileKind::Logarithmic {
                z0,
                inv_ln_h_z0: T::one() / (h / z0).ln(),
            },
        })
    }

    /// The power law with exponent `alpha` in `[0, 1]`.
    ///
    /// # Errors
    /// [`ParamError`] naming `alpha`.
    pub fn power(alpha: T) -> Result<Self, ParamError> {
        check::in_range("alpha", alpha, 0.0, 1.0)?;
        Ok(Self {
            kind: ProfileKind::Power { alpha },
        })
    }

    /// The same speed at every height above the sea (a lab or a short load path).
    #[must_use]
    pub fn uniform() -> Self {
        Self {
            kind: ProfileKind::Uniform,
        }
    }

    /// The power law with `α = 0.12`, DNV-RP-C205 §2.3.2's exponent for the open sea.
    ///
    /// # Example
    /// ```
    /// let p = ttas::wind::WindProfile::<f64>::open_sea();
    /// assert_eq!(p.alpha(), Some(0.12));
    /// ```
    #[must_use]
    pub fn open_sea() -> Self {
        Self {
            kind: ProfileKind::Power { alpha: lit(0.12) },
        }
    }

    /// The roughness length of a logarithmic profile \[m\].
    #[must_use]
    pub fn z0(&self) -> Option<T> {
        match self.kind {
            ProfileKind::Logarithmic { z0, .. } => Some(z0),
            _ => None,
        }
    }

    /// The exponent of a power law.
    #[must_use]
    pub fn alpha(&self) -> Option<T> {
        match self.kind {
            ProfileKind::Power { alpha } => Some(alpha),
            _ => None,
        }
    }

    /// `U(h)/U10` at the height `h` \[m\] above the still-water level: 1 at 10 m, exactly 0
    /// at and below the surface (and below `z0` for the logarithmic law); `h` beyond
    /// [`MAX_POSITION`](crate::validate::MAX_POSITION) is clamped (finite at every finite
    /// `h`), NaN propagates.
    #[must_use]
    pub fn factor(&self, height: T) -> T {
        if is_nan(height) {
            return height;
        }
        let h = check::clamp_position(height);
        let big_h = lit::<T>(REFERENCE_HEIGHT);
        match self.kind {
            ProfileKind::Logarithmic { z0, inv_ln_h_z0 } => {
                if h > z0 {
                    T::one() + (h / big_h).ln() * inv_ln_h_z0
                } else {
                    T::zero()
                }
            }
            ProfileKind::Power { alpha } => {
                if h > T::zero() {
                    (h / big_h).powf(alpha)
                } else {
                    T::zero()
                }
            }
            ProfileKind::Uniform => {
                if h > T::zero() {
                    T::one()
                } else {
                    T::zero()
                }
            }
        }
    }
}

/// The mean wind: speed `U10` \[m/s\] at the reference height, direction `β` \[rad\] (blowing
/// towards, from `x0` towards `y0`) and profile. Valid by construction.
///
/// # Example
/// ```
/// use ttas::wind::{MeanWind, WindProfile};
/// // 12 m/s from the west (blowing towards +x0), power law
/// let w = MeanWind::new(12.0_f64, 0.0, WindProfile::open_sea())?;
/// let v = w.velocity(10.0);
/// assert_eq!((v.x, v.y, v.z), (12.0, 0.0, 0.0));
/// assert_eq!(w.velocity(0.0).norm(), 0.0); // at the surface
/// assert!(MeanWind::new(-1.0_f64, 0.0, WindProfile::uniform()).is_err());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanWind<T: Scalar> {
    speed: T,
    direction: T,
    profile: WindProfile<T>,
    unit: Vector3<T>,
}

impl<T: Scalar> MeanWind<T> {
    /// `speed` \[m/s\] in `[0,` [`MAX_WIND_SPEED`]`]` at 10 m, `direction` \[rad\] finite.
    ///
    /// # Errors
    /// [`ParamError`] naming `speed` or `direction`.
    pub fn new(speed: T, direction: T, profile: WindProfile<T>) -> Result<Self, ParamError> {
        check::in_range("speed", speed, 0.0, MAX_WIND_SPEED)?;
        check::finite("direction", direction)?;
        let (s, c) = crate::trig::sin_cos(direction);
        Ok(Self {
            speed,
            direction,
            profile,
            unit: Vector3::new(c, s, T::zero()),
        })
    }

    /// No wind: zero speed, uniform profile.
    #[must_use]
    pub fn calm() -> Self {
        Self {
            speed: T::zero(),
            direction: T::zero(),
            profile: WindProfile::uniform(),
            unit: Vector3::x(),
        }
    }

    /// The speed at 10 m \[m/s\].
    #[must_use]
    pub fn speed(&self) -> T {
        self.speed
    }

    /// The direction the wind blows towards \[rad\].
    #[must_use]
    pub fn direction(&self) -> T {
        self.direction
    }

    /// The profile.
    #[must_use]
    pub fn profile(&self) -> &WindProfile<T> {
        &self.profile
    }

    /// The unit vector of the direction, `(cos β, sin β, 0)` (inertial).
    #[must_use]
    pub fn unit(&self) -> Vector3<T> {
        self.unit
    }

    /// The mean speed `U(h)` \[m/s\] at the height `h` above the still-water level
    /// ([`WindProfile::factor`]).
    #[must_use]
    pub fn speed_at(&self, height: T) -> T {
        self.speed * self.profile.factor(height)
    }

    /// The mean wind velocity at the height `h` (inertial) \[m/s\].
    #[must_use]
    pub fn velocity(&self, height: T) -> Vector3<T> {
        self.unit * self.speed_at(height)
    }
}

/// `serde` (feature `serde`): [`WindProfile`] as `{"Logarithmic": {"z0": …}}`,
/// `{"Power": {"alpha": …}}` or `"Uniform"`; [`MeanWind`] as `{speed, direction, profile}`
/// (every field required; the unit vector is rebuilt). Both validated by their constructors.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{MeanWind, ProfileKind, WindProfile};
    use crate::scalar::Scalar;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "WindProfile",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    enum ProfileRepr<T: Scalar> {
        Logarithmic { z0: T },
        Power { alpha: T },
        Uniform,
    }

    impl<T: Scalar> From<&WindProfile<T>> for ProfileRepr<T> {
        fn from(p: &WindProfile<T>) -> Self {
            match p.kind {
                ProfileKind::Logarithmic { z0, .. } => Self::Logarithmic { z0 },
                ProfileKind::Power { alpha } => Self::Power { alpha },
                ProfileKind::Uniform => Self::Uniform,
            }
        }
    }

    impl<T: Scalar> ProfileRepr<T> {
        fn build(self) -> Result<WindProfile<T>, ParamError> {
            match self {
                Self::Logarithmic { z0 } => WindProfile::logarithmic(z0),
                Self::Power { alpha } => WindProfile::power(alpha),
                Self::Uniform => Ok(WindProfile::uniform()),
            }
        }
    }

    crate::serde_impls::via_repr!(WindProfile, ProfileRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "MeanWind",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct MeanRepr<T: Scalar> {
        speed: T,
        direction: T,
        profile: WindProfile<T>,
    }

    impl<T: Scalar> From<&MeanWind<T>> for MeanRepr<T> {
        fn from(m: &MeanWind<T>) -> Self {
            Self {
                speed: m.speed,
                direction: m.direction,
                profile: m.profile,
            }
        }
    }

    impl<T: Scalar> MeanRepr<T> {
        fn build(self) -> Result<MeanWind<T>, ParamError> {
            MeanWind::new(self.speed, self.direction, self.profile)
        }
    }

    crate::serde_impls::via_repr!(MeanWind, MeanRepr);
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact zeros and exact values are what is stated
mod tests {
    use super::*;

    #[test]
    fn logarithmic_law_is_dnv_form() {
        let z0 = 1e-3_f64;
        let p = WindProfile::logarithmic(z0).unwrap();
        for h in [0.5, 2.0, 10.0, 30.0, 100.0] {
            // the equivalent form ln(h/z0)/ln(H/z0)
            let want = (h / z0).ln() / (10.0 / z0).ln();
            assert!((p.factor(h) - want).abs() < 1e-14, "{h}");
        }
        assert_eq!(p.factor(10.0), 1.0);
        assert_eq!(p.factor(z0), 0.0);
        assert_eq!(p.factor(-3.0), 0.0);
        assert!(p.factor(f64::NAN).is_nan());
        assert!(p.factor(f64::MAX).is_finite());
    }

    #[test]
    fn power_and_uniform_profiles() {
        let p = WindProfile::power(0.2_f64).unwrap();
        assert!((p.factor(40.0) - 4f64.powf(0.2)).abs() < 1e-15);
        assert_eq!(p.factor(0.0), 0.0);
        assert_eq!(p.factor(-1.0), 0.0);
        assert!(p.factor(1e300).is_finite());
        let u = WindProfile::<f32>::uniform();
        assert_eq!((u.factor(0.1), u.factor(0.0)), (1.0, 0.0));
        assert_eq!(
            WindProfile::power(1.5_f64),
            Err(ParamError::OutOfRange {
                field: "alpha",
                value: 1.5,
                min: 0.0,
                max: 1.0
            })
        );
    }

    #[test]
    fn mean_wind_direction_is_towards() {
        let w = MeanWind::new(
            10.0_f64,
            core::f64::consts::FRAC_PI_2,
            WindProfile::uniform(),
        )
        .unwrap();
        let v = w.velocity(5.0);
        assert!(v.x.abs() < 1e-15 && (v.y - 10.0).abs() < 1e-15 && v.z == 0.0);
        assert_eq!(MeanWind::<f64>::calm().velocity(10.0), Vector3::zeros());
        assert!(matches!(
            MeanWind::new(1.0_f64, f64::NAN, WindProfile::uniform()),
            Err(ParamError::NotFinite {
                field: "direction",
                ..
            })
        ));
        assert!(MeanWind::new(101.0_f64, 0.0, WindProfile::uniform()).is_err());
    }
}
