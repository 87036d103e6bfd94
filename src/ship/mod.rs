//! Ship motion: the ship's attitude and translation with their rates ([`ShipMotion`]), the trait
//! every source of ship motion implements ([`ShipMotionSource`]), and the sources: the paper's
//! sine excitation ([`SineExcitation`]), the vessel's response to a sea ([`VesselMotion`], its
//! harmonic sum and phasor evaluators), a quintic Hermite table of any source
//! ([`TabulatedMotion`]), a recorded time series ([`RecordedMotion`]), a motion supplied by the
//! caller sample by sample and held over each interval ([`HeldMotion`]), a memo of the last
//! evaluated time ([`Memo`]) and the run-time choice among them ([`AnyShip`]).
//!
//! # Angles (named by axis)
//! The ship attitude is three rotations about the ship's x, y and z axes, `θ1x`, `θ1y`, `θ1z`,
//! composed as
//!
//! ```text
//! R_ship = Rz(θ1z) · Ry(θ1y) · Rx(θ1x)        (1 about x − 2 about y − 3 about z)
//! ```
//!
//! with `Rx, Ry, Rz` the right-handed *active* rotation matrices. With `θ1z = 0` this is the
//! paper's `Ry(θ1y)·Rx(θ1x)`. **Naming warning:** the paper calls the rotation about x "pitch"
//! and the rotation about y "roll" — the reverse of the usual ship convention (x forward, so the
//! rotation about x is roll). This crate therefore never says roll or pitch in its API: angles are
//! named by axis (`angle.x`, `angle.y`, `angle.z`).
//!
//!
//! # Ship frame
//! `x1y1z1` ship-fixed, origin `O1` at `0P1` (the ship translation: surge, sway, heave, in
//! inertial coordinates). For `R_ship = Rz(c)Ry(b)Rx(a)`:
//! `ω = ċ z0 + ḃ Rz(c) y0 + ȧ Rz(c)Ry(b) x0`, and `α = dω/dt` is differentiated analytically
//! ([`ShipMotion::frame`]).

use nalgebra::{Matrix3, Vector3};

use crate::frames::{sin_cos, FrameMotion, PointMotion};
use crate::scalar::Scalar;
use crate::validate::{check, ParamError};

mod any;
mod held;
mod memo;
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub mod recorded;
mod sine;
pub mod tabulated;
pub mod vessel;

pub use any::AnyShip;
pub use held::HeldMotion;
pub use memo::Memo;
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use recorded::{RecordError, RecordedMotion};
pub use sine::{SineAxis, SineExcitation};
pub use tabulated::{MotionNode, TabulatedMotion, MAX_NODES};
pub use vessel::{
    paper_from_table, table_from_paper, FixedStepMotion, HarmonicShipMotion, MotionComponent,
};
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use vessel::{response_significant_amplitude, VesselMotion};

/// Largest accepted attitude rate component of [`ShipMotion::validate`] \[rad/s\]: 1e4. Ships
/// roll below 1 rad/s; the crate's own sources stay below `π/2 ·` [`SineExcitation::MAX_OMEGA`]
/// ≈ 1.6e3 rad/s.
pub const MAX_ANGLE_RATE: f64 = 1e4;
/// Largest accepted attitude acceleration component \[rad/s²\]: 1e8 (the sine source reaches
/// `π/2 · 1e6`).
pub const MAX_ANGLE_ACC: f64 = 1e8;
/// Largest accepted velocity component of the ship origin \[m/s\]: 1e4.
pub const MAX_VELOCITY: f64 = 1e4;
/// Largest accepted acceleration component of the ship origin \[m/s²\]: 1e8.
pub const MAX_ACCELERATION: f64 = 1e8;

/// The ship's rigid-body motion: three attitude angles about the ship's x, y, z axes with their
/// first and second time derivatives, and the translation `0P1` of the ship origin with its
/// derivatives.
///
/// The attitude is `R_ship = Rz(angle.z)·Ry(angle.y)·Rx(angle.x)`; see the [module docs](self)
/// for the paper's (swapped) roll/pitch naming.
///
/// Fields are public because this is a per-step state, not a parameter set; use
/// [`ShipMotion::validate`] on values that come from outside. Non-finite values never panic:
/// they propagate to non-finite results.
///
/// # Example
/// ```
/// use ttas::ship::ShipMotion;
/// // The paper's Condition 1 at t = 1.5 s (θ1x = 3° sin(πt/3), θ1y = 6° sin(πt/3)).
/// let ship = ShipMotion::<f64>::sine_xy(3f64.to_radians(), 6f64.to_radians(),
///                                       core::f64::consts::PI / 3.0, 1.5);
/// assert!((ship.angle.y - 6f64.to_radians()).abs() < 1e-15);
/// assert!(ship.angle_rate.y.abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ShipMotion<T: Scalar> {
    /// `[θ1x, θ1y, θ1z]` rotations about the ship's x, y, z axes \[rad\].
    pub angle: Vector3<T>,
    /// Their first time derivatives \[rad/s\].
    pub angle_rate: Vector3<T>,
    /// Their second time derivatives \[rad/s²\].
    pub angle_acc: Vector3<T>,
    /// Translation `0P1` of the ship origin (surge, sway, heave) \[m\], its velocity and
    /// acceleration, in inertial coordinates.
    pub translation: PointMotion<T>,
}

impl<T: Scalar> ShipMotion<T> {
    /// The ship at rest, level, at the inertial origin.
    ///
    /// # Example
    /// ```
    /// let s = ttas::ship::ShipMotion::<f64>::at_rest();
    /// assert_eq!(s.frame().rotation, nalgebra::Matrix3::identity());
    /// ```
    #[must_use]
    pub fn at_rest() -> Self {
        Self {
            angle: Vector3::zeros(),
            angle_rate: Vector3::zeros(),
            angle_acc: Vector3::zeros(),
            translation: PointMotion::at_rest(Vector3::zeros()),
        }
    }

    /// From the six motion channels `[θ1x, θ1y, θ1z, x1, y1, z1]`, each as
    /// `[value, rate, acceleration]` (the layout of recorded and tabulated motions).
    ///
    /// # Example
    /// ```
    /// let mut c = [[0.0_f64; 3]; 6];
    /// c[0] = [0.1, 0.2, 0.3];
    /// c[5] = [1.0, 2.0, 3.0];
    /// let s = ttas::ship::ShipMotion::from_channels(&c);
    /// assert_eq!((s.angle.x, s.angle_rate.x, s.angle_acc.x), (0.1, 0.2, 0.3));
    /// assert_eq!(s.translation.acceleration.z, 3.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_channels(c: &[[T; 3]; 6]) -> Self {
        let v = |i: usize| Vector3::new(c[0][i], c[1][i], c[2][i]);
        let p = |i: usize| Vector3::new(c[3][i], c[4][i], c[5][i]);
        Self {
            angle: v(0),
            angle_rate: v(1),
            angle_acc: v(2),
            translation: PointMotion {
                position: p(0),
                velocity: p(1),
                acceleration: p(2),
            },
        }
    }

    /// The paper's regular excitation (§5): `θ1x = ax sin(ωt)`, `θ1y = ay sin(ωt)` with exact
    /// rates `ax ω cos ωt` and accelerations `−ax ω² sin ωt`; no yaw, no translation.
    /// Amplitudes in radians, `omega` in rad/s, `t` in s.
    ///
    /// # Example
    /// ```
    /// let s = ttas::ship::ShipMotion::<f64>::sine_xy(0.1, 0.0, 1.0, 0.0);
    /// assert_eq!(s.angle_rate.x, 0.1);
    /// ```
    #[must_use]
    #[inline(always)]
    pub fn sine_xy(ax: T, ay: T, omega: T, t: T) -> Self {
        let mut phase = omega * t;
        if !phase.is_finite() {
            // ωt overflowed for a huge finite t: reduce t modulo the period first (exact fmod),
            // so finite inputs keep giving finite angles. Ordinary t never takes this branch.
            phase = omega * (t % (T::two_pi() / omega));
        }
        let (s, c) = crate::trig::sin_cos(phase);
        let w2 = omega * omega;
        Self {
            angle: Vector3::new(ax * s, ay * s, T::zero()),
            angle_rate: Vector3::new(ax * omega * c, ay * omega * c, T::zero()),
            angle_acc: Vector3::new(-ax * w2 * s, -ay * w2 * s, T::zero()),
            translation: PointMotion::at_rest(Vector3::zeros()),
        }
    }

    /// Checks that every value is finite, that the x and y angles lie in `[−π/2, π/2]` and
    /// that every other value is within its bound (`angle.z` enters only through its sine and
    /// cosine and may be any finite value): rates within
    /// [`MAX_ANGLE_RATE`], angular accelerations within [`MAX_ANGLE_ACC`], the translation
    /// within [`MAX_POSITION`](crate::validate::MAX_POSITION) (1e7 m), [`MAX_VELOCITY`],
    /// [`MAX_ACCELERATION`] (per component).
    ///
    /// The bounds make every derived quantity finite in `f32` and `f64`: a motion that passes
    /// gives a finite [`ShipMotion::frame`], and with a validated crane a finite
    /// [`Crane::kinematics`](crate::crane::Crane::kinematics) (`ω²` up to 3e8 s⁻² times crane
    /// lengths up to [`MAX_LENGTH`](crate::crane::MAX_LENGTH)).
    ///
    /// # Errors
    /// [`ParamError`] naming the first offending field.
    ///
    /// # Example
    /// ```
    /// let mut s = ttas::ship::ShipMotion::<f64>::at_rest();
    /// s.angle.x = 2.0;
    /// assert!(s.validate().is_err());
    /// s.angle.x = 0.1;
    /// s.angle_rate.x = -2e203; // ω² would overflow
    /// assert!(s.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), ParamError> {
        let half_pi = core::f64::consts::FRAC_PI_2;
        check::in_range("ship.angle.x", self.angle.x, -half_pi, half_pi)?;
        check::in_range("ship.angle.y", self.angle.y, -half_pi, half_pi)?;
        check::finite("ship.angle.z", self.angle.z)?;
        let names = [
            ("ship.angle_rate", &self.angle_rate, MAX_ANGLE_RATE),
            ("ship.angle_acc", &self.angle_acc, MAX_ANGLE_ACC),
            (
                "ship.translation.position",
                &self.translation.position,
                crate::validate::MAX_POSITION,
            ),
            (
                "ship.translation.velocity",
                &self.translation.velocity,
                MAX_VELOCITY,
            ),
            (
                "ship.translation.acceleration",
                &self.translation.acceleration,
                MAX_ACCELERATION,
            ),
        ];
        for (field, v, max) in names {
            for x in v.iter() {
                check::magnitude(field, *x, max)?;
            }
        }
        Ok(())
    }

    /// The ship frame's motion: `R = Rz(c)Ry(b)Rx(a)`, `ω`, `α` and the origin `0P1`.
    ///
    /// ```text
    /// ω = ċ z0 + ḃ Rz(c) y0 + ȧ Rz(c) Ry(b) x0
    /// α = c̈ z0 + b̈ Rz y0 + ḃ (ċ z0 × Rz y0) + ä RzRy x0 + ȧ (ω_zy × RzRy x0),
    ///     ω_zy = ċ z0 + ḃ Rz y0
    /// ```
    ///
    /// # Example
    /// ```
    /// use ttas::ship::ShipMotion;
    /// let mut s = ShipMotion::<f64>::at_rest();
    /// s.angle_rate.x = 0.2;
    /// assert_eq!(s.frame().omega, nalgebra::Vector3::new(0.2, 0.0, 0.0));
    /// ```
    #[must_use]
    #[inline(always)]
    pub fn frame(&self) -> FrameMotion<T> {
        let (sa, ca) = sin_cos(self.angle.x);
        let (sb, cb) = sin_cos(self.angle.y);
        if self.angle.z.is_zero() && self.angle_rate.z.is_zero() && self.angle_acc.z.is_zero() {
            // No yaw (the paper's and most crane cases): the general formulas below with
            // sin c = 0, cos c = 1, ċ = c̈ = 0, written without the terms that vanish. Every
            // dropped term is an exact zero or an exact factor 1, so the result is the same
            // bit for bit (checked in the unit tests).
            let rotation = Matrix3::new(
                cb,
                sb * sa,
                sb * ca,
                T::zero(),
                ca,
                -sa,
                -sb,
                cb * sa,
                cb * ca,
            );
            let (ad, bd) = (self.angle_rate.x, self.angle_rate.y);
            let (add, bdd) = (self.angle_acc.x, self.angle_acc.y);
            // ex = Ry(b)·x0 = (cb, 0, −sb); y0 × ex = (−sb, 0, −cb).
            let omega = Vector3::new(cb * ad, bd, -sb * ad);
            let alpha = Vector3::new(cb * add - sb * bd * ad, bdd, -sb * add - cb * bd * ad);
            return FrameMotion {
                origin: self.translation,
                rotation,
                omega,
                alpha,
            };
        }
        self.frame_general(sa, ca, sb, cb)
    }

    /// [`ShipMotion::frame`] for any yaw, given the roll and pitch trig.
    #[inline]
    fn frame_general(&self, sa: T, ca: T, sb: T, cb: T) -> FrameMotion<T> {
        let (sc, cc) = sin_cos(self.angle.z);
        // Rz(c)·Ry(b)·Rx(a) written out (the generic product costs four times the flops);
        // checked against the product of `rot_z`, `rot_y`, `rot_x` in the unit tests.
        let (sc_sb, cc_sb) = (sc * sb, cc * sb);
        let rotation = Matrix3::new(
            cc * cb,
            cc_sb * sa - sc * ca,
            cc_sb * ca + sc * sa,
            sc * cb,
            sc_sb * sa + cc * ca,
            sc_sb * ca - cc * sa,
            -sb,
            cb * sa,
            cb * ca,
        );
        let ez = Vector3::z();
        let ey = Vector3::new(-sc, cc, T::zero()); // Rz(c)·y0
        let ex = rotation.column(0).into_owned(); // Rz(c)·Ry(b)·x0 (Rx leaves x0 fixed)
        let (ad, bd, cd) = (self.angle_rate.x, self.angle_rate.y, self.angle_rate.z);
        let (add, bdd, cdd) = (self.angle_acc.x, self.angle_acc.y, self.angle_acc.z);
        let w_z = ez * cd;
        let w_zy = w_z + ey * bd;
        let omega = w_zy + ex * ad;
        let alpha = ez * cdd + ey * bdd + w_z.cross(&ey) * bd + ex * add + w_zy.cross(&ex) * ad;
        FrameMotion {
            origin: self.translation,
            rotation,
            omega,
            alpha,
        }
    }
}

/// Anything that gives the ship's motion at a time `t` \[s\]: the paper's sine laws
/// ([`SineExcitation`]), the sea-state module's vessel motion, a recorded time series.
///
/// Implementations must not allocate and must return finite values for finite `t`: the
/// crate's sources are exact for `|t| ≤` [`MAX_TIME`](crate::validate::MAX_TIME) and clamp
/// beyond it (the sine excitation is exact at every finite `t`).
///
/// # Example
/// ```
/// use ttas::ship::{ShipMotionSource, SineExcitation};
/// let c1 = SineExcitation::<f64>::paper_condition(1).unwrap();
/// let s = c1.ship_motion(1.5);
/// assert!((s.angle.y - 6f64.to_radians()).abs() < 1e-15);
/// ```
pub trait ShipMotionSource<T: Scalar> {
    /// The ship motion at time `t` \[s\].
    fn ship_motion(&self, t: T) -> ShipMotion<T>;
}

impl<T: Scalar, S: ShipMotionSource<T> + ?Sized> ShipMotionSource<T> for &S {
    #[inline]
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        (**self).ship_motion(t)
    }
}

/// A frozen ship motion is a (constant) motion source: `ShipMotion::at_rest()` models a fixed
/// crane base. Non-zero rates in a frozen motion are returned as given (they are not integrated).
///
/// # Example
/// ```
/// use ttas::ship::{ShipMotion, ShipMotionSource};
/// let still = ShipMotion::<f64>::at_rest();
/// assert_eq!(still.ship_motion(12.0), still);
/// ```
impl<T: Scalar> ShipMotionSource<T> for ShipMotion<T> {
    #[inline]
    fn ship_motion(&self, _t: T) -> ShipMotion<T> {
        *self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{rot_x, rot_y, rot_z};
    use crate::scalar::lit;

    fn max_abs<T: Scalar>(m: &Matrix3<T>) -> f64 {
        m.iter()
            .fold(0.0, |a, x| a.max(crate::scalar::to_f64(x.abs())))
    }

    /// The written-out R_ship equals the product of the elementary matrices; both chains equal
    /// their defining products. Tolerance: a few ulp of 1 (8 ε).
    fn closed_forms_equal_products<T: Scalar>() {
        let eps = 8.0 * crate::scalar::to_f64(T::default_epsilon());
        for (a, b, c) in [(0.1, -0.2, 2.5), (-1.2, 1.4, -3.0), (0.0, 0.0, 0.0)] {
            let mut ship = ShipMotion::<T>::at_rest();
            ship.angle = Vector3::new(lit(a), lit(b), lit(c));
            let f = ship.frame();
            let r = rot_z(ship.angle.z) * rot_y(ship.angle.y) * rot_x(ship.angle.x);
            assert!(max_abs(&(f.rotation - r)) <= eps);
        }
    }

    /// The no-yaw branch of `ShipMotion::frame` drops only exact zeros and exact factors 1 of
    /// the general formulas: equal bit for bit (up to the sign of zero, which `==` ignores).
    #[test]
    fn no_yaw_branch_equals_general_formulas() {
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..10_000 {
            let mut s = ShipMotion::<f64>::at_rest();
            s.angle = Vector3::new(1.5 * next(), 1.5 * next(), 0.0);
            s.angle_rate = Vector3::new(next(), next(), 0.0);
            s.angle_acc = Vector3::new(next(), next(), 0.0);
            let (sa, ca) = sin_cos(s.angle.x);
            let (sb, cb) = sin_cos(s.angle.y);
            let (lean, general) = (s.frame(), s.frame_general(sa, ca, sb, cb));
            assert!(lean.rotation == general.rotation, "{s:?}");
            assert!(
                lean.omega == general.omega && lean.alpha == general.alpha,
                "{s:?}"
            );
        }
    }

    #[test]
    fn closed_forms_equal_products_f64() {
        closed_forms_equal_products::<f64>();
    }

    #[test]
    fn closed_forms_equal_products_f32() {
        closed_forms_equal_products::<f32>();
    }

    /// ω for single-axis motions is that axis scaled by the rate; a constant-rate rotation
    /// about one fixed axis has α = 0.
    #[test]
    fn single_axis_rates() {
        let mut s = ShipMotion::<f64>::at_rest();
        s.angle.y = 0.3;
        s.angle_rate.y = 0.5;
        let f = s.frame();
        assert_eq!(f.omega, Vector3::new(0.0, 0.5, 0.0));
        assert_eq!(f.alpha, Vector3::zeros());
        // Yaw rotates the y axis of the pitch rotation: ω = ḃ·Rz(c)·y0.
        s.angle.z = core::f64::consts::FRAC_PI_2;
        let w = s.frame().omega;
        assert!((w - Vector3::new(-0.5, 0.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn sine_xy_finite_for_huge_t() {
        for t in [f64::MAX, -f64::MAX, 1e300] {
            let s = ShipMotion::sine_xy(0.1, 0.2, core::f64::consts::PI / 3.0, t);
            assert!(s
                .angle
                .iter()
                .chain(s.angle_rate.iter())
                .all(|x| x.is_finite()));
        }
        let s = ShipMotion::sine_xy(0.1_f32, 0.2, 1.0, f32::MAX);
        assert!(s.angle.iter().all(|x| x.is_finite()));
        // Ordinary t are untouched by the reduction branch.
        let s = ShipMotion::sine_xy(0.1_f64, 0.2, 2.0, 1.25);
        assert_eq!(
            s.angle.x.to_bits(),
            (0.1 * crate::trig::sin_cos(2.5f64).0).to_bits()
        );
    }

    #[test]
    fn excitation_validation() {
        assert!(SineExcitation::new(0.1, 0.1, SineExcitation::<f64>::MAX_OMEGA).is_ok());
        assert!(matches!(
            SineExcitation::new(0.1, 0.1, 1e4_f64),
            Err(ParamError::OutOfRange { field: "omega", .. })
        ));
        // Signed amplitudes: −0.1 is accepted, beyond −π/2 is not.
        assert!(SineExcitation::new(-0.1, 0.1, 1.0_f64).is_ok());
        assert!(matches!(
            SineExcitation::new(-1.6, 0.1, 1.0_f64),
            Err(ParamError::OutOfRange { field: "amp_x", .. })
        ));
        let c = SineExcitation::<f64>::paper_condition(2).unwrap();
        assert!((c.amp_x() - 6f64.to_radians()).abs() < 1e-16);
    }

    #[test]
    fn validate_names_the_field() {
        let mut s = ShipMotion::<f64>::at_rest();
        s.translation.velocity.z = f64::NAN;
        assert!(matches!(
            s.validate(),
            Err(ParamError::NotFinite {
                field: "ship.translation.velocity",
                ..
            })
        ));
    }
}
