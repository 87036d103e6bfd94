//! Shared test support: smooth trajectories with known derivatives, proptest strategies,
//! finite-difference stencils and the tolerance constants (each justified where defined).

use nalgebra::Vector3;
use proptest::prelude::*;
use ttas::crane::CraneConfig;
use ttas::frames::PointMotion;
use ttas::ship::ShipMotion;
use ttas::{lit, Scalar};

/// Rounding-level agreement of two evaluations of the same closed form in f64 on metre-sized
/// crane coordinates (|p| ≲ 10 m): a few dozen operations, each with relative error ≤ 2⁻⁵³
/// ≈ 1.1e-16, give ≲ 1e-14 m; 1e-12 m leaves two decades of margin and is still nine decades
/// below anything physical.
pub const CLOSED_FORM_TOL_M: f64 = 1e-12;

/// Orthonormality of a product of up to four rotation matrices: each entry of RᵀR is a sum of
/// three products of entries that carry a few ulp each; 1e-14 ≈ 45 ulp of 1.
pub const ORTHONORMAL_TOL: f64 = 1e-14;

/// Relative agreement of exact velocities/accelerations with the Richardson-extrapolated finite
/// differences below (the 1e-8). The error is measured against
/// `max(|exact|, FD_FLOOR)` so that a point momentarily at rest does not turn rounding noise
/// into a huge relative error.
pub const FD_REL_TOL: f64 = 1e-8;
/// Floor of the relative FD comparison [m/s or m/s²]: below every motion of interest here
/// (the paper's D moves at ~0.1 m/s, accelerates at ~0.1 m/s²).
pub const FD_FLOOR: f64 = 1e-2;
/// Step of the first-derivative stencil [s] ([`d1`], O(h⁶) after two Richardson levels):
/// truncation ≈ h⁶·|f⁽⁷⁾|/140 ≈ 5e-17·|f⁽⁷⁾| at h = 1e-2, rounding ≈ 2·ε·|f|/h ≈ 4e-13
/// for |f| ≈ 10 m; both far below 1e-8·FD_FLOOR = 1e-10.
pub const FD_H1: f64 = 1e-2;
/// Step of the second-derivative stencil [s] ([`d2`], O(h⁶)): rounding ≈ 8·ε·|f|/h² ≈ 4.4e-11
/// for |f| ≈ 10 m at h = 2e-2; truncation ≈ h⁶·|f⁽⁸⁾|/10⁴ ≈ 6e-15·|f⁽⁸⁾|. (A single-level
/// O(h⁴) stencil cannot meet 1e-10: h small enough for its truncation error makes the
/// rounding error ε|f|/h² too large — tried, failed at 5e-9.)
pub const FD_H2: f64 = 2e-2;

/// Step for tagline lengths [s]. Lines are ~1 m long and the relative speed of exit and payload
/// reaches ~3.5 m/s here, so L's derivatives grow like n!·vⁿ/Lⁿ⁻¹ (|L⁽⁷⁾| ≲ 3e7): the O(h⁶)
/// first-derivative stencil needs h ≲ 2e-3 for truncation ≈ h⁶|L⁽⁷⁾|/140 ≈ 1.5e-11; its
/// rounding ≈ 2ε|L|/h ≈ 1e-12. A second difference at such h would be rounding-bound
/// (≈ 23ε|L|/h² ≈ 2e-8), so L̈ is checked as the derivative of L̇ (itself checked against L).
pub const FD_H_LINE: f64 = 2e-3;

/// f32 vs f64 on the same generic body: f32 ε = 1.19e-7; the chain is ~30 dependent operations
/// deep (trig, three rotations, cross products), so ≲ 30·ε ≈ 4e-6 relative error of the
/// quantity's scale; we allow 64·ε ≈ 7.6e-6 times the scale (|p| + 1 m, etc.).
pub const F32_REL_TOL: f64 = 64.0 * f32::EPSILON as f64;

/// `c0 + c1 t + c2 t²/2 + c3 t³/6` and its first two derivatives: a smooth path whose value,
/// rate and acceleration at t = 0 are `c0, c1, c2`.
#[derive(Debug, Clone, Copy)]
pub struct Poly(pub [f64; 4]);

impl Poly {
    /// `(f, f', f'')` at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let [c0, c1, c2, c3] = self.0;
        (
            c0 + c1 * t + c2 * t * t / 2.0 + c3 * t * t * t / 6.0,
            c1 + c2 * t + c3 * t * t / 2.0,
            c2 + c3 * t,
        )
    }
}

/// A smooth ship and crane trajectory: every angle and the ship translation is a cubic in t.
#[derive(Debug, Clone, Copy)]
pub struct Trajectory {
    /// θ1x, θ1y, θ1z [rad].
    pub angle: [Poly; 3],
    /// Ship origin x, y, z [m].
    pub translation: [Poly; 3],
    /// Slew θ2z [rad].
    pub slew: Poly,
    /// Luff θ2y [rad].
    pub luff: Poly,
}

impl Trajectory {
    /// The ship motion at `t`, in `T`.
    pub fn ship_at<T: Scalar>(&self, t: f64) -> ShipMotion<T> {
        let a = self.angle.map(|p| p.eval(t));
        let x = self.translation.map(|p| p.eval(t));
        let v = |f: fn(&(f64, f64, f64)) -> f64, q: &[(f64, f64, f64); 3]| {
            Vector3::new(lit::<T>(f(&q[0])), lit(f(&q[1])), lit(f(&q[2])))
        };
        ShipMotion {
            angle: v(|q| q.0, &a),
            angle_rate: v(|q| q.1, &a),
            angle_acc: v(|q| q.2, &a),
            translation: PointMotion {
                position: v(|q| q.0, &x),
                velocity: v(|q| q.1, &x),
                acceleration: v(|q| q.2, &x),
            },
        }
    }

    /// The crane configuration at `t`, in `T`.
    pub fn config_at<T: Scalar>(&self, t: f64) -> CraneConfig<T> {
        let (s, sd, sdd) = self.slew.eval(t);
        let (l, ld, ldd) = self.luff.eval(t);
        // The luff cubic leaves the valid range [−π/2, π/2] only for |t| of several seconds,
        // where the tests use the configuration for its slew alone (the rotation tests); it is
        // held at the bound there. The derivative tests stay near t = 0, inside the range.
        let l = l.clamp(-core::f64::consts::FRAC_PI_2, core::f64::consts::FRAC_PI_2);
        CraneConfig::new(lit(s), lit(l))
            .and_then(|c| c.with_rates(lit(sd), lit(sdd), lit(ld), lit(ldd)))
            .expect("strategy values are valid")
    }
}

/// A cubic with value in `c0`, rate in `±c1`, acceleration in `±c2`, jerk in `±c3`.
pub fn poly(c0: core::ops::Range<f64>, c1: f64, c2: f64, c3: f64) -> impl Strategy<Value = Poly> {
    (c0, -c1..c1, -c2..c2, -c3..c3).prop_map(|(a, b, c, d)| Poly([a, b, c, d]))
}

/// Random trajectories around sea-going states: tilt within ±0.5 rad (29°), any yaw and slew,
/// luff within ±1.3 rad, rates ≤ 0.5 rad/s, ship translation within ±5 m at ≤ 2 m/s.
pub fn trajectory() -> impl Strategy<Value = Trajectory> {
    use core::f64::consts::PI;
    (
        poly(-0.5..0.5, 0.5, 0.5, 0.5),
        poly(-0.5..0.5, 0.5, 0.5, 0.5),
        poly(-PI..PI, 0.5, 0.5, 0.5),
        [
            poly(-5.0..5.0, 2.0, 2.0, 1.0),
            poly(-5.0..5.0, 2.0, 2.0, 1.0),
            poly(-5.0..5.0, 2.0, 2.0, 1.0),
        ],
        poly(-PI..PI, 0.5, 0.5, 0.5),
        poly(-1.3..1.3, 0.5, 0.5, 0.5),
    )
        .prop_map(|(ax, ay, az, translation, slew, luff)| Trajectory {
            angle: [ax, ay, az],
            translation,
            slew,
            luff,
        })
}

/// A vector with components in `±r`.
pub fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Central first derivative at 0 from f(±h), f(±2h), Richardson-extrapolated once more over
/// h and h/2: `D(h) = [8(f(h) − f(−h)) − (f(2h) − f(−2h))] / 12h` (error O(h⁴)), returned
/// `(16 D(h/2) − D(h)) / 15` (error O(h⁶)).
pub fn d1<F: Fn(f64) -> Vector3<f64>>(f: F, h: f64) -> Vector3<f64> {
    let d = |h: f64| ((f(h) - f(-h)) * 8.0 - (f(2.0 * h) - f(-2.0 * h))) / (12.0 * h);
    (d(h / 2.0) * 16.0 - d(h)) / 15.0
}

/// Central second derivative at 0: `D(h) = [16(f(h) + f(−h)) − (f(2h) + f(−2h)) − 30 f(0)]
/// / 12h²` (error O(h⁴)), returned `(16 D(h/2) − D(h)) / 15` (error O(h⁶)).
pub fn d2<F: Fn(f64) -> Vector3<f64>>(f: F, h: f64) -> Vector3<f64> {
    let f0 = f(0.0);
    let d =
        |h: f64| ((f(h) + f(-h)) * 16.0 - (f(2.0 * h) + f(-2.0 * h)) - f0 * 30.0) / (12.0 * h * h);
    (d(h / 2.0) * 16.0 - d(h)) / 15.0
}

/// The scalar version of [`d1`].
pub fn d1s<F: Fn(f64) -> f64>(f: F, h: f64) -> f64 {
    d1(|t| Vector3::new(f(t), 0.0, 0.0), h).x
}

/// `|a − b| / max(|b|, floor)`.
pub fn rel_err(a: &Vector3<f64>, b: &Vector3<f64>, floor: f64) -> f64 {
    (a - b).norm() / b.norm().max(floor)
}

/// Converts an f32 vector to f64 (exact).
pub fn up(v: &Vector3<f32>) -> Vector3<f64> {
    v.map(f64::from)
}

pub mod counting_alloc;
pub mod rao_headings;
