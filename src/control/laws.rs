//! The laws that need no allocation: none, constant pretension (one level or one per line),
//! per-line damper (line rate against the exit point or against the jib head).

use nalgebra::Vector3;

use super::{Measurement, TensionLaw};
use crate::scalar::{lit, Scalar};
use crate::statics::TensionBounds;
use crate::swing::{rope_basis, SwingState};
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
    // Memoryless: the command reads nothing.
    #[inline]
    fn memoryless_command(&self, _m: &Measurement<T>) -> Option<[T; 3]> {
        Some([T::zero(); 3])
    }
    #[inline]
    fn command(&mut self, _m: &Measurement<T>) -> [T; 3] {
        [T::zero(); 3]
    }
}

/// Constant tagline tensions: the same `T0` on every tagline ([`ConstantPretension::new`]) or
/// one per tagline, `[T1, T2, T3]` ([`ConstantPretension::per_line`]).
///
/// # Example
/// ```
/// use ttas::control::{ConstantPretension, Measurement, TensionLaw};
/// assert!(ConstantPretension::new(-1.0_f64).is_err());
/// let mut law = ConstantPretension::per_line([30.0_f64, 20.0, 20.0])?;
/// assert_eq!(law.command(&Measurement::at_rest(1.2)), [30.0, 20.0, 20.0]);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantPretension<T: Scalar> {
    tensions: [T; 3],
}

impl<T: Scalar> ConstantPretension<T> {
    /// Pretension `tension` ≥ 0 \[N\] on every tagline.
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
            tensions: [check::non_negative("pretension", tension)?; 3],
        })
    }

    /// One constant tension ≥ 0 \[N\] per tagline, in the order of taglines 1, 2, 3 (exits F, N,
    /// S).
    ///
    /// # Errors
    /// [`ParamError`] naming `pretension[0]`, `pretension[1]` or `pretension[2]`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::ConstantPretension;
    /// let e = ConstantPretension::per_line([10.0_f64, f64::NAN, 10.0]).unwrap_err();
    /// assert!(matches!(e, ttas::ParamError::NotFinite { field: "pretension[1]", .. }));
    /// ```
    pub fn per_line(tensions: [T; 3]) -> Result<Self, ParamError> {
        for (field, t) in ["pretension[0]", "pretension[1]", "pretension[2]"]
            .into_iter()
            .zip(tensions)
        {
            check::non_negative(field, t)?;
        }
        Ok(Self { tensions })
    }

    /// The tension of each tagline \[N\].
    ///
    /// # Example
    /// ```
    /// let law = ttas::control::ConstantPretension::new(20.0_f64)?;
    /// assert_eq!(law.tensions(), [20.0; 3]);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn tensions(&self) -> [T; 3] {
        self.tensions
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
        Self {
            tensions: [lit(20.0); 3],
        }
    }

    /// The pretension \[N\] of tagline 1 (of every tagline for [`ConstantPretension::new`] and
    /// [`ConstantPretension::paper`]; each tagline's: [`ConstantPretension::tensions`]).
    ///
    /// # Example
    /// ```
    /// let p = ttas::control::ConstantPretension::new(12.5_f64).unwrap();
    /// assert_eq!(p.tension(), 12.5);
    /// ```
    #[must_use]
    pub fn tension(&self) -> T {
        self.tensions[0]
    }
}

impl<T: Scalar> TensionLaw<T> for ConstantPretension<T> {
    fn name(&self) -> &'static str {
        "constant pretension"
    }
    // Memoryless: the command is the law's parameters.
    #[inline]
    fn memoryless_command(&self, _m: &Measurement<T>) -> Option<[T; 3]> {
        Some(self.tensions)
    }
    #[inline]
    fn command(&mut self, _m: &Measurement<T>) -> [T; 3] {
        self.tensions
    }
}

/// What the [`LineDamper`]'s line rate is measured against.
///
/// ```text
/// ExitPoint:  L̇_i = e_i · (Q̇_i − Ṗ)      the tagline's own length rate (exit Q_i moves with the ship)
/// JibHead:    L̇_i = e_i · (Ḋ − Ṗ) = −e_i · (u l̇ + l (e_θ θ̇ + e_ψ ψ̇))
/// ```
/// with `e_i` the tagline's unit pull direction (payload towards exit), `D` the jib head,
/// `u, e_θ, e_ψ` the rope basis ([`crate::swing::rope_basis`]) and `l, l̇` the hoist length and
/// rate: against the jib head the rate sees only the payload's motion relative to D (the
/// swing and the hoisting), not the exit points' motion with the ship.
///
/// # Example
/// ```
/// assert_eq!(ttas::control::RateReference::default(), ttas::control::RateReference::ExitPoint);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RateReference {
    /// The measured length rate of the tagline, against its moving exit point (the default).
    #[default]
    ExitPoint,
    /// The payload's velocity relative to the jib head, along the tagline.
    JibHead,
}

/// Per-tagline damper `T_i = clamp(T0 + c·L̇_i, T_min, T_max)`, with `L̇_i` the measured rate of
/// the tagline's length against its moving exit point ([`RateReference::ExitPoint`], the
/// default) or the rate along the tagline of the payload relative to the jib head
/// ([`RateReference::JibHead`], [`LineDamper::with_reference`]).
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
    reference: RateReference,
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
            reference: RateReference::ExitPoint,
        })
    }

    /// The same damper with its line rate measured against `reference`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{LineDamper, Measurement, RateReference, TensionLaw};
    /// use ttas::statics::TensionBounds;
    /// let bounds = TensionBounds::uniform(0.0, 150.0, 0.0)?;
    /// let mut law = LineDamper::new(20.0_f64, 100.0, bounds)?.with_reference(RateReference::JibHead);
    /// assert_eq!(law.reference(), RateReference::JibHead);
    /// let mut m = Measurement::at_rest(1.2);
    /// m.lines[0].rate = 0.3; // the exit point's motion: ignored against the jib head
    /// m.hoist[1] = 0.1;      // paying out the hoist: the payload sinks along u = −z
    /// // L̇ = −e·u l̇ = −(z·(−z))·0.1 = 0.1 m/s for the vertical taglines of `at_rest`
    /// assert_eq!(law.command(&m), [30.0; 3]);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_reference(mut self, reference: RateReference) -> Self {
        self.reference = reference;
        self
    }

    /// What the line rate is measured against (example: [`LineDamper::with_reference`]).
    #[must_use]
    pub fn reference(&self) -> RateReference {
        self.reference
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
            reference: RateReference::ExitPoint,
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
    // Memoryless: the command reads only the measurement. Forced inline (a few operations):
    // a right-hand side that evaluates the law then never builds the whole `Measurement`.
    #[inline(always)]
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        Some(self.commands(m))
    }
    #[inline(always)]
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        self.commands(m)
    }
}

impl<T: Scalar> LineDamper<T> {
    /// The law's output for `m`. Inlined into a caller's right-hand side (the law evaluated
    /// continuously), so that only the fields it reads are computed and nothing is copied; the
    /// rope basis the jib-head reference needs is computed out of line.
    #[inline(always)]
    fn commands(&self, m: &Measurement<T>) -> [T; 3] {
        let l = &m.lines;
        match self.reference {
            RateReference::ExitPoint => self
                .bounds
                .clamp_lines([0, 1, 2].map(|i| self.pretension + self.damping * l[i].rate)),
            RateReference::JibHead => {
                let v = velocity_from_jib_head(m.swing, m.hoist[0], m.hoist[1]);
                self.bounds.clamp_lines(
                    [0, 1, 2].map(|i| self.pretension - self.damping * l[i].direction.dot(&v)),
                )
            }
        }
    }
}

/// `Ṗ − Ḋ = u l̇ + l (e_θ θ̇ + e_ψ ψ̇)`: the payload's velocity relative to the jib head from the
/// rope angles and rates `q` and the hoist length `l` and rate `l̇` ([`RateReference::JibHead`]).
#[inline(never)]
fn velocity_from_jib_head<T: Scalar>(q: SwingState<T>, l: T, l_dot: T) -> Vector3<T> {
    let (u, e_theta, e_psi) = rope_basis(q[0], q[1]);
    u * l_dot + (e_theta * q[2] + e_psi * q[3]) * l
}

/// `serde` (feature `serde`): [`ConstantPretension`] as `{pretension}` \[N\] (one level) or
/// `{per_line: [T1, T2, T3]}` (one per tagline; exactly one of the two keys; a value
/// serialises as `pretension` when its three tensions are equal) and [`LineDamper`] as
/// `{pretension, damping, bounds, reference}` \[N, N·s/m\], validated by their constructors;
/// `pretension` and `damping` are required, `LineDamper::bounds` defaults to
/// [`TensionBounds::actuator_default`], `reference` ([`RateReference`]: `"ExitPoint"` or
/// `"JibHead"`) to `"ExitPoint"`. [`NoControl`] has no parameters and no serde impls.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{ConstantPretension, LineDamper, RateReference};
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
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pretension: Option<T>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        per_line: Option<[T; 3]>,
    }

    impl<T: Scalar> From<&ConstantPretension<T>> for PretensionRepr<T> {
        fn from(c: &ConstantPretension<T>) -> Self {
            let [a, b, d] = c.tensions;
            let uniform = a == b && b == d;
            Self {
                pretension: uniform.then_some(a),
                per_line: (!uniform).then_some(c.tensions),
            }
        }
    }

    impl<T: Scalar> PretensionRepr<T> {
        fn build(self) -> Result<ConstantPretension<T>, ParamError> {
            match (self.pretension, self.per_line) {
                (Some(t), None) => ConstantPretension::new(t),
                (None, Some(t)) => ConstantPretension::per_line(t),
                // Neither or both: the one level is what is asked for (NaN: "not finite").
                (p, l) => Err(ParamError::Inconsistent {
                    field: "pretension",
                    value: p.map_or(f64::NAN, crate::scalar::to_f64),
                    other: "per_line",
                    other_value: l.map_or(f64::NAN, |t| crate::scalar::to_f64(t[0])),
                }),
            }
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
        #[serde(default)]
        reference: RateReference,
    }

    impl<T: Scalar> From<&LineDamper<T>> for DamperRepr<T> {
        fn from(d: &LineDamper<T>) -> Self {
            Self {
                pretension: d.pretension,
                damping: d.damping,
                bounds: d.bounds,
                reference: d.reference,
            }
        }
    }

    impl<T: Scalar> DamperRepr<T> {
        fn build(self) -> Result<LineDamper<T>, ParamError> {
            Ok(LineDamper::new(self.pretension, self.damping, self.bounds)?
                .with_reference(self.reference))
        }
    }

    crate::serde_impls::via_repr!(LineDamper, DamperRepr);
}
