//! A second payload model behind the closed loop's seam, written here from scratch (nothing of
//! the crate's point mass is reused): a pendulum of mass `m` on a rope of constant length `l`,
//! confined to the jib plane x0–z0 (the rope angle ψ held at zero by a frictionless guide that
//! takes the out-of-plane force). State `[θ, θ̇]`.
//!
//! ```text
//! P = D + l (sin θ, 0, −cos θ)
//! l θ̈ = (f·e)/m − g sin θ − (D̈x cos θ + D̈z sin θ),     e = (cos θ, 0, sin θ)
//! F_R = m (f·u/m − g·u_z − D̈·u) + m l θ̇²,               u = (sin θ, 0, −cos θ)
//! ```
//!
//! (Newton's law along the tangent `e` and the rope `u` of a pendulum on an accelerating pivot;
//! `f` the taglines' pull.)

use nalgebra::{SVector, Vector3};
use ttas::crane::{CraneKinematics, CraneView};
use ttas::frames::PointMotion;
use ttas::statics::TensionBounds;
use ttas::swing::{LawForces, PayloadModel, SwingError, SwingOutput, SwingState};
use ttas::tagline::{taglines, LineState};
use ttas::ParamError;

/// The planar pendulum (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct Planar {
    pub mass: f64,
    pub g: f64,
    pub length: f64,
}

impl Planar {
    /// The paper's payload on a 1.2 m rope.
    pub fn paper() -> Self {
        Self {
            mass: 25.0,
            g: 9.8,
            length: 1.2,
        }
    }

    fn basis(theta: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (s, c) = theta.sin_cos();
        (Vector3::new(s, 0.0, -c), Vector3::new(c, 0.0, s))
    }

    /// θ̈ and F_R for the pull `f`, the pivot acceleration `d` and the state.
    fn dynamics(&self, y: &SVector<f64, 2>, f: &Vector3<f64>, d: &Vector3<f64>) -> (f64, f64) {
        let (s, c) = y[0].sin_cos();
        let (u, e) = Self::basis(y[0]);
        let theta_acc = (f.dot(&e) / self.mass - self.g * s - (d.x * c + d.z * s)) / self.length;
        let hoist = self.mass * (f.dot(&u) / self.mass - self.g * u.z - d.dot(&u))
            + self.mass * self.length * y[1] * y[1];
        (theta_acc, hoist)
    }

    fn lines(
        &self,
        t: f64,
        y: &SVector<f64, 2>,
        view: &CraneView<f64>,
    ) -> Result<[LineState<f64>; 3], SwingError> {
        let (u, e) = Self::basis(y[0]);
        let (p_rel, v_rel) = (u * self.length, e * (self.length * y[1]));
        let mut out = [LineState {
            length: 1.0,
            direction: Vector3::zeros(),
            rate: 0.0,
            acceleration: 0.0,
        }; 3];
        for (i, line) in out.iter_mut().enumerate() {
            let r = view.exits[i] - p_rel;
            let n = r.norm();
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(n > ε)` is also true for NaN
            if !(n > 1e-9) {
                return Err(SwingError::NonFinite { t });
            }
            line.length = n;
            line.direction = r / n;
            line.rate = r.dot(&(view.exit_rates[i] - v_rel)) / n;
        }
        Ok(out)
    }
}

impl PayloadModel<f64, 2> for Planar {
    fn name(&self) -> &'static str {
        "planar pendulum"
    }

    fn check_state(&self, y: &SVector<f64, 2>) -> Result<(), ParamError> {
        for x in y.iter() {
            if !x.is_finite() {
                return Err(ParamError::NotFinite {
                    field: "initial_state",
                    value: *x,
                });
            }
        }
        Ok(())
    }

    fn rope_angles(&self, y: &SVector<f64, 2>) -> SwingState<f64> {
        SwingState::new(y[0], 0.0, y[1], 0.0)
    }

    fn hoist(&self, _t: f64) -> [f64; 3] {
        [self.length, 0.0, 0.0]
    }

    fn derivative(
        &self,
        t: f64,
        y: &SVector<f64, 2>,
        view: &CraneView<f64>,
        tensions: &[f64; 3],
        dy: &mut SVector<f64, 2>,
    ) -> Result<(), SwingError> {
        let lines = self.lines(t, y, view)?;
        let f: Vector3<f64> = (0..3).map(|i| lines[i].direction * tensions[i]).sum();
        let (theta_acc, _) = self.dynamics(y, &f, &view.jib_head.acceleration);
        *dy = SVector::<f64, 2>::new(y[1], theta_acc);
        Ok(())
    }

    fn derivative_with<const HOIST: bool, F>(
        &self,
        t: f64,
        y: &SVector<f64, 2>,
        view: &CraneView<f64>,
        tensions: F,
        dy: &mut SVector<f64, 2>,
    ) -> Result<LawForces<f64>, SwingError>
    where
        F: FnOnce(&SwingState<f64>, &[f64; 3], &[LineState<f64>; 3]) -> [f64; 3],
    {
        let lines = self.lines(t, y, view)?;
        let applied = tensions(&self.rope_angles(y), &self.hoist(t), &lines).map(|x| {
            if x > 0.0 {
                x
            } else {
                0.0
            }
        });
        let f: Vector3<f64> = (0..3).map(|i| lines[i].direction * applied[i]).sum();
        let (theta_acc, hoist) = self.dynamics(y, &f, &view.jib_head.acceleration);
        *dy = SVector::<f64, 2>::new(y[1], theta_acc);
        Ok(LawForces {
            applied,
            hoist_tension: if HOIST { hoist } else { 0.0 },
            rates: lines.map(|l| l.rate),
        })
    }

    fn forces(
        &self,
        t: f64,
        y: &SVector<f64, 2>,
        crane: &CraneKinematics<f64>,
        tensions: &[f64; 3],
    ) -> Result<(f64, [f64; 3]), SwingError> {
        let out = self.output(t, y, crane, tensions)?;
        Ok((out.hoist_tension, out.lines.map(|l| l.rate)))
    }

    fn singular_margin(&self, _y: &SVector<f64, 2>, threshold: f64) -> f64 {
        // ψ ≡ 0: |cos ψ| = 1, never singular.
        1.0 - threshold
    }

    fn output(
        &self,
        t: f64,
        y: &SVector<f64, 2>,
        crane: &CraneKinematics<f64>,
        tensions: &[f64; 3],
    ) -> Result<SwingOutput<f64>, SwingError> {
        let (u, e) = Self::basis(y[0]);
        let d = crane.jib_head;
        let mut payload = PointMotion {
            position: d.position + u * self.length,
            velocity: d.velocity + e * (self.length * y[1]),
            acceleration: Vector3::zeros(),
        };
        let lines = taglines(&crane.exits, &payload)
            .map_err(|source| SwingError::Kinematics { t, source })?;
        let applied = tensions.map(|x| x.max(0.0));
        let f: Vector3<f64> = (0..3).map(|i| lines[i].direction * applied[i]).sum();
        let (theta_acc, hoist) = self.dynamics(y, &f, &d.acceleration);
        payload.acceleration =
            d.acceleration + e * (self.length * theta_acc) - u * (self.length * y[1] * y[1]);
        Ok(SwingOutput {
            theta_acc,
            psi_acc: 0.0,
            hoist_tension: hoist,
            payload,
            crane: *crane,
            lines,
            tensions: applied,
            resultant: f,
            hoist: self.hoist(t),
        })
    }

    fn statics_margin(&self, _out: &SwingOutput<f64>, _b: &TensionBounds<f64>) -> Option<f64> {
        None
    }
}
