//! The closed-loop runner's located events against the times an independent Cartesian model
//! (state P, Ṗ; rope as an exact constraint force) finds for the same physics.

use nalgebra::{SVector, Vector3};
use ttas::control::{Measurement, NoControl, TensionLaw};
use ttas::crane::Crane;
use ttas::frames::PointMotion;
use ttas::payload::Payload;
use ttas::ship::{ShipMotion, ShipMotionSource, SineExcitation};
use ttas::simulation::{simulate, Integrator, Sample, SimConfig, StopReason};
use ttas::statics::LineGeometry;
use ttas::swing::{payload_motion, HoistProfile, SwingModel, SwingState};
use ttas::tagline::taglines;

const M: f64 = 25.0;
const G: f64 = 9.8;

/// Fixed tagline tensions.
struct Fixed([f64; 3]);
impl TensionLaw<f64> for Fixed {
    fn name(&self) -> &'static str {
        "fixed"
    }
    fn command(&mut self, _m: &Measurement<f64>) -> [f64; 3] {
        self.0
    }
}

/// Cartesian model with fixed tensions; returns the derivative and F_R, L̇_i.
fn cartesian<S: ShipMotionSource<f64>>(
    ship: &S,
    l: f64,
    tensions: [f64; 3],
    t: f64,
    y: &SVector<f64, 6>,
) -> (SVector<f64, 6>, f64, [f64; 3]) {
    let k = Crane::paper().kinematics(&ship.ship_motion(t));
    let p = Vector3::new(y[0], y[1], y[2]);
    let v = Vector3::new(y[3], y[4], y[5]);
    let lines = taglines(
        &k.exits,
        &PointMotion {
            position: p,
            velocity: v,
            acceleration: Vector3::zeros(),
        },
    )
    .unwrap();
    let f: Vector3<f64> = (0..3).map(|i| lines[i].direction * tensions[i]).sum();
    let a_free = f / M - Vector3::z() * G - k.jib_head.acceleration;
    let r = p - k.jib_head.position;
    let rd = v - k.jib_head.velocity;
    let rn = r.norm();
    // Constant rope length l: F_R = m (r·a_free + ṙ·ṙ)/|r| (the l l̈ + l̇² terms vanish).
    let _ = l;
    let f_r = M * (r.dot(&a_free) + rd.dot(&rd)) / rn;
    let acc = a_free + k.jib_head.acceleration - r / rn * (f_r / M);
    (
        SVector::<f64, 6>::from_column_slice(&[v.x, v.y, v.z, acc.x, acc.y, acc.z]),
        f_r,
        [lines[0].rate, lines[1].rate, lines[2].rate],
    )
}

/// An event function of the Cartesian state: `g(F_R, L̇, y)`.
type CartesianEvent<'a> = &'a dyn Fn(f64, [f64; 3], &SVector<f64, 6>) -> f64;

/// Integrates the Cartesian model with RK4 at `h` until `g(F_R, L̇, y)` changes sign from
/// positive to non-positive; returns the crossing time by linear interpolation.
fn cartesian_crossing<S: ShipMotionSource<f64>>(
    ship: &S,
    l: f64,
    tensions: [f64; 3],
    q0: [f64; 4],
    t_end: f64,
    h: f64,
    g: CartesianEvent<'_>,
) -> Option<f64> {
    let d0 = Crane::paper().kinematics(&ship.ship_motion(0.0)).jib_head;
    let p0 = payload_motion(&d0, q0, [l, 0.0, 0.0]);
    let mut y = SVector::<f64, 6>::from_column_slice(&[
        p0.position.x,
        p0.position.y,
        p0.position.z,
        p0.velocity.x,
        p0.velocity.y,
        p0.velocity.z,
    ]);
    let f = |t: f64, y: &SVector<f64, 6>| cartesian(ship, l, tensions, t, y).0;
    let value = |t: f64, y: &SVector<f64, 6>| {
        let (_, fr, rates) = cartesian(ship, l, tensions, t, y);
        g(fr, rates, y)
    };
    let mut g_prev = value(0.0, &y);
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        let k1 = f(t, &y);
        let k2 = f(t + h / 2.0, &(y + k1 * (h / 2.0)));
        let k3 = f(t + h / 2.0, &(y + k2 * (h / 2.0)));
        let k4 = f(t + h, &(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        let g_now = value(t + h, &y);
        if g_prev > 0.0 && g_now <= 0.0 {
            return Some(t + h * g_prev / (g_prev - g_now));
        }
        g_prev = g_now;
    }
    None
}

/// The paper's crane and payload on a rope of constant length `l` under `ship`.
fn paper_model<S: ShipMotionSource<f64>>(l: f64, ship: S) -> SwingModel<f64, S> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        ship,
    )
}

fn tight() -> Integrator<f64> {
    Integrator::Dopri5 {
        rtol: 1e-11,
        atol: 1e-12,
    }
}

// Tolerance on event times: the Cartesian crossing is RK4 at h = 1e-4 s (state error ~1e-14)
// with linear interpolation of g between steps (time error ≤ h²·|g''|/(8|g'|) ≈ 1e-8 s for
// these smooth signals); the runner locates on Dopri5's dense output at rtol 1e-11. 1e-6 s is
// far below any modelling difference (a wrong F_R term moves the crossing by ≥ 1e-3 s).
const EVENT_TIME_TOL: f64 = 1e-6;

#[test]
fn slack_rope_event_matches_cartesian() {
    // Taglines carrying 235 N of the 245 N weight with zero horizontal resultant at rest: a
    // brisk ship motion (10° about x and y at 2 rad/s) makes the hoist go slack.
    let ship = SineExcitation::<f64>::new(10f64.to_radians(), 10f64.to_radians(), 2.0).unwrap();
    let l = 1.2;
    let k = Crane::paper().kinematics(&ship.ship_motion(0.0));
    let p = k.jib_head.position - Vector3::z() * l;
    let exits = k.exits.map(|q| q.position);
    let geo = LineGeometry::from_points(&k.jib_head.position, &p, &exits, 1e6).unwrap();
    let t = geo.inverse() * Vector3::z() * 235.0;
    let tensions = [t[0], t[1], t[2]];
    assert!(tensions.iter().all(|&x| x > 0.0), "{tensions:?}");
    let model = paper_model(l, ship);
    let cfg = SimConfig::paper(10.0)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_bounds(ttas::statics::TensionBounds::uniform(0.0, 1e4, 0.0).unwrap());
    let mut min_fr = f64::MAX;
    let report = simulate(
        &model,
        &mut Fixed(tensions),
        SwingState::zeros(),
        &cfg,
        &mut |s: &Sample<f64>| min_fr = min_fr.min(s.hoist_tension),
    )
    .unwrap();
    let StopReason::SlackRope { t: t_event } = report.stop else {
        panic!(
            "expected a slack rope, got {:?} (min F_R {min_fr})",
            report.stop
        );
    };
    // The runner never delivers a state with F_R below the threshold (beyond the location
    // tolerance).
    assert!(min_fr > -1e-6, "min F_R delivered {min_fr}");
    let t_cart = cartesian_crossing(&ship, l, tensions, [0.0; 4], 10.0, 1e-4, &|fr, _, _| fr)
        .expect("Cartesian model goes slack too");
    assert!(
        (t_event - t_cart).abs() < EVENT_TIME_TOL,
        "slack at {t_event} s vs Cartesian {t_cart} s"
    );
    eprintln!(
        "slack at {t_event} s vs Cartesian {t_cart} s (Δ = {:.1e} s)",
        t_event - t_cart
    );
}

#[test]
fn singularity_event_matches_cartesian() {
    // Fixed base, released at ψ = 0 with ψ̇ large enough to climb to ψ ≈ 88°: the runner stops
    // where |cos ψ| falls through 0.1, i.e. |u_y| = sin ψ = √(1 − 0.01).
    let l = 1.2;
    let psi_max = 88f64.to_radians();
    let psi_dot0 = (2.0 * G * (1.0 - psi_max.cos()) / l).sqrt();
    let ship = ShipMotion::<f64>::at_rest();
    let model = paper_model(l, ship);
    let cfg = SimConfig::paper(3.0)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_min_cos_psi(0.1)
        .unwrap();
    let report = simulate(
        &model,
        &mut NoControl,
        SwingState::new(0.0, 0.0, 0.0, psi_dot0),
        &cfg,
        &mut |_s: &Sample<f64>| {},
    )
    .unwrap();
    let StopReason::Singular { t: t_event } = report.stop else {
        panic!("expected a singularity stop, got {:?}", report.stop);
    };
    let d = Crane::paper().kinematics(&ship).jib_head.position;
    let t_cart = cartesian_crossing(
        &ship,
        l,
        [0.0; 3],
        [0.0, 0.0, 0.0, psi_dot0],
        3.0,
        1e-4,
        &|_, _, y| {
            let u = (Vector3::new(y[0], y[1], y[2]) - d).normalize();
            (1.0 - u.y * u.y).sqrt() - 0.1
        },
    )
    .expect("Cartesian model reaches cos ψ = 0.1");
    assert!(
        (t_event - t_cart).abs() < EVENT_TIME_TOL,
        "singular at {t_event} s vs Cartesian {t_cart} s"
    );
    eprintln!(
        "singular at {t_event} s vs Cartesian {t_cart} s (Δ = {:.1e} s)",
        t_event - t_cart
    );
}

#[test]
fn winch_speed_event_matches_cartesian() {
    // No control in Condition 1: the first time any |L̇_i| exceeds 0.05 m/s.
    let ship = SineExcitation::<f64>::paper_condition(1).unwrap();
    let l = 1.2;
    let model = paper_model(l, ship);
    let limit = 0.05;
    let cfg = SimConfig::paper(5.0)
        .unwrap()
        .with_integrator(tight())
        .unwrap()
        .with_speed_limit(limit)
        .unwrap();
    let report = simulate(
        &model,
        &mut NoControl,
        SwingState::zeros(),
        &cfg,
        &mut |_s: &Sample<f64>| {},
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::Finished);
    let (t_event, line) = report.first_speed_event.expect("a speed-limit crossing");
    assert!(report.speed_limit_events >= 1);
    // At t = 0 line 3 already moves at 0.103 m/s (> limit), so the first *crossing* is a line
    // falling below and rising above again; the Cartesian scan looks for the same sign change of
    // limit − |L̇_line|, starting where that line is below the limit.
    let t_cart = cartesian_crossing(&ship, l, [0.0; 3], [0.0; 4], 5.0, 1e-4, &|_, r, _| {
        limit - r[line].abs()
    });
    let t_cart = t_cart.expect("Cartesian crossing");
    assert!(
        (t_event - t_cart).abs() < EVENT_TIME_TOL,
        "speed limit on line {line} at {t_event} s vs Cartesian {t_cart} s"
    );
    eprintln!(
        "speed limit on line {line} at {t_event} s vs Cartesian {t_cart} s (Δ = {:.1e} s)",
        t_event - t_cart
    );
}

/// A rope slack from the first sample has no crossing to locate; the run reports it at t = 0
/// and stops, delivering the one sample (an external force lifting the payload beyond its
/// weight, and a pretension pulling it up with 3 × 900 N).
#[test]
fn slack_from_the_start_is_reported() {
    let still = ShipMotion::at_rest();
    let lifted = Payload::paper()
        .with_external_force(Vector3::new(0.0, 0.0, 300.0))
        .unwrap();
    let cases: [(Payload<f64>, [f64; 3]); 2] = [(lifted, [0.0; 3]), (Payload::paper(), [900.0; 3])];
    for (payload, tensions) in cases {
        let model = SwingModel::new(
            Crane::paper(),
            payload,
            HoistProfile::constant(1.2).unwrap(),
            still,
        );
        let mut rows = Vec::new();
        let report = simulate(
            &model,
            &mut Fixed(tensions),
            SwingState::zeros(),
            &SimConfig::paper(5.0).unwrap(),
            &mut |s: &Sample<f64>| rows.push(s.hoist_tension),
        )
        .unwrap();
        assert_eq!(
            report.stop,
            StopReason::SlackRope { t: 0.0 },
            "{tensions:?}"
        );
        assert_eq!(report.t_end, 0.0);
        assert_eq!(rows.len(), 1);
        assert!(rows[0] < 0.0, "F_R = {}", rows[0]);
    }
}
