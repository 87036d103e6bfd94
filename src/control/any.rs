//! The run-time choice of a tension law, for programs that read the law from a description
//! (a plant specification, a scenario file): [`AnyLaw`].
//!
//! Static dispatch through a `match` on the crate's laws: no allocation, no virtual call, and
//! the value is `Copy`, so a run's law (with its state: a tracking law's integral and previous
//! command) can be copied for a snapshot and embedded in `no_std` code.

use super::{
    AirDamping, ConstantPretension, HeadingLqr, HeadingTracking, LineDamper, Measurement,
    NoControl, TensionLaw, Tracking,
};
use crate::scalar::Scalar;

/// Any of the crate's tension laws, chosen at run time.
///
/// Every [`TensionLaw`] method delegates to the law held; [`AnyLaw::uses_bounds`] tells
/// whether the law works within tension bounds (`LineDamper`, `AirDamping`, `Tracking`,
/// `Heading`, `HeadingLqr`) or
/// ignores them (`NoControl`, `ConstantPretension`).
///
/// # Example
/// ```
/// use ttas::control::{AnyLaw, ConstantPretension, Measurement, NoControl, TensionLaw};
/// let mut laws = [AnyLaw::from(NoControl), ConstantPretension::new(20.0_f64)?.into()];
/// let m = Measurement::at_rest(1.2);
/// assert_eq!(laws[0].command(&m), [0.0; 3]);
/// assert_eq!(laws[1].command(&m), [20.0; 3]);
/// assert_eq!(laws[1].name(), "constant pretension");
/// assert!(!laws[1].uses_bounds());
/// let snapshot = laws[1]; // `Copy`: the law and its state
/// assert_eq!(snapshot, laws[1]);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AnyLaw<T: Scalar> {
    /// Taglines slack.
    None(NoControl),
    /// Constant tensions.
    Pretension(ConstantPretension<T>),
    /// The per-line damper.
    LineDamper(LineDamper<T>),
    /// The paper's principle, allocated.
    AirDamping(AirDamping<T>),
    /// Holds the payload under the jib head.
    Tracking(Tracking<T>),
    /// Holds a rigid load's heading and damps its swing, channel by channel.
    Heading(HeadingTracking<T>),
    /// Holds a rigid load's heading and damps its swing by LQR state feedback.
    HeadingLqr(HeadingLqr<T>),
}

impl<T: Scalar> AnyLaw<T> {
    /// Whether the law works within the tension bounds (its commands saturate at them):
    /// `false` for [`NoControl`] and [`ConstantPretension`], which ignore the bounds.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AnyLaw, LineDamper};
    /// assert!(AnyLaw::from(LineDamper::<f64>::paper()).uses_bounds());
    /// ```
    #[must_use]
    pub fn uses_bounds(&self) -> bool {
        !matches!(self, AnyLaw::None(_) | AnyLaw::Pretension(_))
    }
}

impl<T: Scalar> TensionLaw<T> for AnyLaw<T> {
    #[inline]
    fn name(&self) -> &'static str {
        match self {
            AnyLaw::None(l) => TensionLaw::<T>::name(l),
            AnyLaw::Pretension(l) => l.name(),
            AnyLaw::LineDamper(l) => l.name(),
            AnyLaw::AirDamping(l) => l.name(),
            AnyLaw::Tracking(l) => l.name(),
            AnyLaw::Heading(l) => l.name(),
            AnyLaw::HeadingLqr(l) => l.name(),
        }
    }
    #[inline]
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        match self {
            AnyLaw::None(l) => l.command(m),
            AnyLaw::Pretension(l) => l.command(m),
            AnyLaw::LineDamper(l) => l.command(m),
            AnyLaw::AirDamping(l) => l.command(m),
            AnyLaw::Tracking(l) => l.command(m),
            AnyLaw::Heading(l) => l.command(m),
            AnyLaw::HeadingLqr(l) => l.command(m),
        }
    }
    #[inline]
    fn reset(&mut self) {
        match self {
            AnyLaw::None(l) => TensionLaw::<T>::reset(l),
            AnyLaw::Pretension(l) => l.reset(),
            AnyLaw::LineDamper(l) => l.reset(),
            AnyLaw::AirDamping(l) => l.reset(),
            AnyLaw::Tracking(l) => l.reset(),
            AnyLaw::Heading(l) => l.reset(),
            AnyLaw::HeadingLqr(l) => l.reset(),
        }
    }
    #[inline]
    fn set_mass_estimate(&mut self, mass: T) {
        match self {
            AnyLaw::None(l) => l.set_mass_estimate(mass),
            AnyLaw::Pretension(l) => l.set_mass_estimate(mass),
            AnyLaw::LineDamper(l) => l.set_mass_estimate(mass),
            AnyLaw::AirDamping(l) => l.set_mass_estimate(mass),
            AnyLaw::Tracking(l) => l.set_mass_estimate(mass),
            AnyLaw::Heading(l) => l.set_mass_estimate(mass),
            AnyLaw::HeadingLqr(l) => l.set_mass_estimate(mass),
        }
    }
    #[inline]
    fn command_missed(&mut self) {
        match self {
            AnyLaw::None(l) => TensionLaw::<T>::command_missed(l),
            AnyLaw::Pretension(l) => l.command_missed(),
            AnyLaw::LineDamper(l) => l.command_missed(),
            AnyLaw::AirDamping(l) => l.command_missed(),
            AnyLaw::Tracking(l) => l.command_missed(),
            AnyLaw::Heading(l) => l.command_missed(),
            AnyLaw::HeadingLqr(l) => l.command_missed(),
        }
    }
    #[inline]
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        match self {
            AnyLaw::None(l) => l.memoryless_command(m),
            AnyLaw::Pretension(l) => l.memoryless_command(m),
            AnyLaw::LineDamper(l) => l.memoryless_command(m),
            AnyLaw::AirDamping(l) => l.memoryless_command(m),
            AnyLaw::Tracking(l) => l.memoryless_command(m),
            AnyLaw::Heading(l) => l.memoryless_command(m),
            AnyLaw::HeadingLqr(l) => l.memoryless_command(m),
        }
    }
    #[inline]
    fn last_limit(&self) -> super::CommandLimit {
        match self {
            AnyLaw::None(l) => TensionLaw::<T>::last_limit(l),
            AnyLaw::Pretension(l) => l.last_limit(),
            AnyLaw::LineDamper(l) => l.last_limit(),
            AnyLaw::AirDamping(l) => l.last_limit(),
            AnyLaw::Tracking(l) => l.last_limit(),
            AnyLaw::Heading(l) => l.last_limit(),
            AnyLaw::HeadingLqr(l) => l.last_limit(),
        }
    }
}

impl<T: Scalar> From<NoControl> for AnyLaw<T> {
    fn from(l: NoControl) -> Self {
        AnyLaw::None(l)
    }
}

impl<T: Scalar> From<ConstantPretension<T>> for AnyLaw<T> {
    fn from(l: ConstantPretension<T>) -> Self {
        AnyLaw::Pretension(l)
    }
}

impl<T: Scalar> From<LineDamper<T>> for AnyLaw<T> {
    fn from(l: LineDamper<T>) -> Self {
        AnyLaw::LineDamper(l)
    }
}

impl<T: Scalar> From<AirDamping<T>> for AnyLaw<T> {
    fn from(l: AirDamping<T>) -> Self {
        AnyLaw::AirDamping(l)
    }
}

impl<T: Scalar> From<Tracking<T>> for AnyLaw<T> {
    fn from(l: Tracking<T>) -> Self {
        AnyLaw::Tracking(l)
    }
}

impl<T: Scalar> From<HeadingTracking<T>> for AnyLaw<T> {
    fn from(l: HeadingTracking<T>) -> Self {
        AnyLaw::Heading(l)
    }
}

impl<T: Scalar> From<HeadingLqr<T>> for AnyLaw<T> {
    fn from(l: HeadingLqr<T>) -> Self {
        AnyLaw::HeadingLqr(l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{AllocationSettings, TrackingGains};

    /// Every law behind the enum commands exactly what it commands alone, sample after sample
    /// (state included), and says the same about being memoryless.
    #[test]
    #[allow(clippy::float_cmp)] // the same law on the same input: bit for bit
    fn delegates_to_the_law_held() {
        let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
        let tracking = Tracking::new(AllocationSettings::<f64>::paper(), gains, 0.02).unwrap();
        let mut m = Measurement::at_rest(1.2);
        m.swing[0] = 0.05;
        m.swing[2] = 0.1;
        let mut alone = tracking;
        let mut any = AnyLaw::from(tracking);
        for _ in 0..5 {
            assert_eq!(any.command(&m), alone.command(&m));
        }
        assert_eq!(any, AnyLaw::Tracking(alone));
        assert_eq!(any.memoryless_command(&m), None);
        any.reset();
        alone.reset();
        assert_eq!(any, AnyLaw::Tracking(alone));
        any.set_mass_estimate(30.0);
        alone.set_mass_estimate(30.0);
        assert_eq!(any.command(&m), alone.command(&m));

        let damper = AirDamping::<f64>::paper();
        let any = AnyLaw::from(damper);
        assert_eq!(any.memoryless_command(&m), damper.memoryless_command(&m));
        assert!(any.memoryless_command(&m).is_some());
        assert_eq!(any.name(), "air damping (paper principle)");
        assert!(any.uses_bounds());
        assert!(!AnyLaw::<f64>::from(NoControl).uses_bounds());
        assert_eq!(AnyLaw::<f64>::from(NoControl).name(), "none");
    }
}
