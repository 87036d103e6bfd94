//! The laws that need no allocation: none, constant pretension, per-line damper.

use super::{Measurement, TensionLaw};
use crate::scalar::{lit, Scalar};
use crate::statics::TensionBounds;
use crate::validate::{check, ParamError};

/// No control: all taglines slack (zero tension) — the paper's "without control".
///
/// # Example
/// ```
/// use ttas::control::{Measurement, NoControl, TensionLaw};
/// assert_eq!(NoControl.command(&Measurement::<f64>::at_rest(1.2)), [0.0; 3]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NoControl;

impl<T: Scalar> TensionLaw<T> for NoControl {
    fn name(&self) -> &'static str {
        "none"
    }
    // Memoryless: `command` reads only the measurement (the copy is the law's parameters).
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        let mut law = *self;
        Some(law.command(m))
    }
    fn command(&mut self, _m: &Measurement<T>) -> [T; 3] {
        [T::zero(); 3]
    }
}

/// The same constant tension `T0` on every tagline.
///
/// # Example
/// ```
/// use ttas::control::ConstantPretension;
/// assert!(ConstantPretension::new(-1.0_f64).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantPretension<T: Scalar> {
    tension: T,
}

impl<T: Scalar> ConstantPretension<T> {
    /// Pretension `tension` ≥ 0 \[N\].
    ///
    /// # Errors
    /// [`ParamError`] naming `pretension`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::control::ConstantPretension::new(10.0_f32).is_ok());
    /// ```
    pub fn new(tension: T) -> Result<Self, ParamError> {
        Ok(Self {
            tension: check::non_negative("pretension", tension)?,
        })
    }

    /// The crate's preset: 20 N on every line (the preferred mean tagline tension of
    /// [`AllocationSettings::paper`](crate::control::AllocationSettings::paper)).
    ///
    /// # Example
    /// ```
    /// let p = ttas::control::ConstantPretension::<f64>::paper();
    /// assert_eq!(p.tension(), 20.0);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self { tension: lit(20.0) }
    }

    /// The pretension \[N\].
    ///
    /// # Example
    /// ```
    /// let p = ttas::control::ConstantPretension::new(12.5_f64).unwrap();
    /// assert_eq!(p.tension(), 12.5);
    /// ```
    #[must_use]
    pub fn tension(&self) -> T {
        self.tension
    }
}

impl<T: Scalar> TensionLaw<T> for ConstantPretension<T> {
    fn name(&self) -> &'static str {
        "constant pretension"
    }
    // Memoryless: `command` reads only the measurement (the copy is the law's parameters).
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        let mut law = *self;
        Some(law.command(m))
    }
    fn command(&mut self, _m: &Measurement<T>) -> [T; 3] {
        [self.tension; 3]
    }
}

/// Per-tagline damper `T_i = clamp(T0 + c·L̇_i, T_min, T_max)`, with `L̇_i` the measured rate of
/// the tagline's length (against its moving exit point).
///
/// This is the naive reading of the paper's "air damping". It is kept as a reference: in the
/// paper's cases it *increases* the swing (see `docs/reproduction.md` for the measured figures),
/// because `L̇_i` is dominated by the exit points' motion with the ship, not by the swing.
///
/// # Example
/// ```
/// use ttas::control::{LineDamper, Measurement, TensionLaw};
/// use ttas::statics::TensionBounds;
/// let mut law = LineDamper::new(20.0_f64, 100.0, TensionBounds::uniform(5.0, 150.0, 0.0).unwrap()).unwrap();
/// let mut m = Measurement::at_rest(1.2);
/// m.lines[0].rate = 0.1;
/// m.lines[1].rate = -1.0;
/// assert_eq!(law.command(&m), [30.0, 5.0, 20.0]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineDamper<T: Scalar> {
    pretension: T,
    damping: T,
    bounds: TensionBounds<T>,
}

impl<T: Scalar> LineDamper<T> {
    /// Pretension `T0` ≥ 0 \[N\], damping `c` ≥ 0 \[N·s/m\], bounds.
    ///
    /// # Errors
    /// [`ParamError`] naming `pretension` or `damping`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::LineDamper;
    /// use ttas::statics::TensionBounds;
    /// assert!(LineDamper::new(20.0_f64, -1.0, TensionBounds::actuator_default()).is_err());
    /// ```
    pub fn new(pretension: T, damping: T, bounds: TensionBounds<T>) -> Result<Self, ParamError> {
        Ok(Self {
            pretension: check::non_negative("pretension", pretension)?,
            damping: check::non_negative("damping", damping)?,
            bounds,
        })
    }

    /// The crate's preset: `T0` = 20 N, `c` = 100 N·s/m, bounds
    /// [`TensionBounds::actuator_default`] (\[5, 150\] N).
    ///
    /// # Example
    /// ```
    /// let d = ttas::control::LineDamper::<f64>::paper();
    /// assert_eq!((d.pretension(), d.damping()), (20.0, 100.0));
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self {
            pretension: lit(20.0),
            damping: lit(100.0),
            bounds: TensionBounds::actuator_default(),
        }
    }

    /// Pretension `T0` \[N\].
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::control::LineDamper::<f32>::paper().pretension(), 20.0);
    /// ```
    #[must_use]
    pub fn pretension(&self) -> T {
        self.pretension
    }

    /// Damping `c` \[N·s/m\].
    ///
    /// # Example
    /// ```
    /// assert_eq!(ttas::control::LineDamper::<f32>::paper().damping(), 100.0);
    /// ```
    #[must_use]
    pub fn damping(&self) -> T {
        self.damping
    }
}

impl<T: Scalar> TensionLaw<T> for LineDamper<T> {
    fn name(&self) -> &'static str {
        "line damper"
    }
    // Memoryless: `command` reads only the measurement (the copy is the law's parameters).
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        let mut law = *self;
        Some(law.command(m))
    }
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        let l = &m.lines;
        self.bounds
            .clamp_lines([0, 1, 2].map(|i| self.pretension + self.damping * l[i].rate))
    }
}

/// `serde` (feature `serde`): [`ConstantPretension`] as `{pretension}` \[N\] and
/// [`LineDamper`] as `{pretension, damping, bounds}` \[N, N·s/m\], validated by their
/// constructors; `pretension` and `damping` are required, `LineDamper::bounds` defaults to
/// [`TensionBounds::actuator_default`]. [`NoControl`] has no parameters and no serde impls.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{ConstantPretension, LineDamper};
    use crate::scalar::Scalar;
    use crate::statics::TensionBounds;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "ConstantPretension",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct PretensionRepr<T: Scalar> {
        pretension: T,
    }

    impl<T: Scalar> From<&ConstantPretension<T>> for PretensionRepr<T> {
        fn from(c: &ConstantPretension<T>) -> Self {
            Self {
                pretension: c.tension,
            }
        }
    }

    impl<T: Scalar> PretensionRepr<T> {
        fn build(self) -> Result<ConstantPretension<T>, ParamError> {
            ConstantPretension::new(self.pretension)
        }
    }

    crate::serde_impls::via_repr!(ConstantPretension, PretensionRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "LineDamper",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct DamperRepr<T: Scalar> {
        pretension: T,
        damping: T,
        #[serde(default = "TensionBounds::actuator_default")]
        bounds: TensionBounds<T>,
    }

    impl<T: Scalar> From<&LineDamper<T>> for DamperRepr<T> {
        fn from(d: &LineDamper<T>) -> Self {
            Self {
                pretension: d.pretension,
                damping: d.damping,
                bounds: d.bounds,
            }
        }
    }

    impl<T: Scalar> DamperRepr<T> {
        fn build(self) -> Result<LineDamper<T>, ParamError> {
            LineDamper::new(self.pretension, self.damping, self.bounds)
        }
    }

    crate::serde_impls::via_repr!(LineDamper, DamperRepr);
}
