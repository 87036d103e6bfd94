//! Elastic taglines on length-controlled tuggers (`Actuators::Elastic`): the static
//! equilibrium of fixed-length lines against an independent Newton solve, energy conservation
//! without damping, the stiff high-gain limit against the tension-controlled winch, the rigid
//! body on elastic lines, and the refusals and edge cases that must not panic.
// The three lines are indexed together across several arrays.
#![allow(clippy::needless_range_loop)]

use nalgebra::{UnitQuaternion, Vector3};
use ttas::crane::{Crane, CraneRig};
use ttas::payload::Payload;
use ttas::ship::{ShipMotion, SineExcitation};
use ttas::simulation::{Actuators, Integrator, LawEvaluation, Plant, Sample, SimConfig, SimError};
use ttas::swing::{
    ElasticRope, ElasticTaglines, HoistProfile, Inertia, PointMass, RigidBody, RigidLoad,
    SwingState,
};

fn lines(ea: f64, c: f64, k: f64) -> ElasticTaglines<f64> {
    ElasticTaglines::new(ElasticRope::new(ea, c).unwrap(), k, 1.0).unwrap()
}

fn point_plant<S: ttas::ship::ShipMotionSource<f64>>(
    ship: S,
    initial: SwingState<f64>,
    cfg: &SimConfig<f64>,
) -> Plant<f64, S> {
    let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap());
    Plant::with_model(CraneRig::new(Crane::paper()), pm, ship, initial, cfg).unwrap()
}

/// The payload's position on the hoist sphere at rope angles `(θ, ψ)` (the crate's
/// convention: `u = [sinθ cosψ, −sinψ, −cosθ cosψ]`, `P = D + l u`).
fn on_sphere(d: Vector3<f64>, l: f64, theta: f64, psi: f64) -> Vector3<f64> {
    d + l * Vector3::new(
        theta.sin() * psi.cos(),
        -psi.sin(),
        -theta.cos() * psi.cos(),
    )
}

/// A point mass hung from fixed exits on three elastic lines of fixed length (`k = 0`), ship
/// at rest: the damped run settles where an independent Newton solve of the tangential force
/// balance (gravity and the three stretch tensions `EA/s (|N_i − P| − s)⁺` along the lines)
/// puts it.
///
/// Tolerance 1e-8 rad: the line dashpot (`c = 1000` N s/m against the line stiffness
/// `EA/s ≈ 3.8e4` N/m and 25 kg: damping ratio 0.5) damps every mode with a decay rate above
/// 2 /s (the run's rates are below 1e-10 rad/s after 2 s), so after 10 s the transient is
/// below 1e-9 of the 0.05 rad start; what remains is the integrator's (Dopri5 at rtol 1e-8 on
/// angles below 0.05 rad, atol 1e-10) and the Newton solve's (converged to 1e-13).
#[test]
fn fixed_lines_settle_at_the_static_equilibrium() {
    let (ea, c) = (5e4, 1000.0);
    let cfg = SimConfig::paper(10.0)
        .unwrap()
        .with_taglines(lines(ea, c, 0.0));
    let mut plant = point_plant(
        ShipMotion::at_rest(),
        SwingState::new(0.05, -0.03, 0.0, 0.0),
        &cfg,
    );
    let first = plant.command([30.0, 20.0, 25.0]);
    let s = first.pay_out.unwrap();
    // Paid out to pull with the first command at rest.
    for i in 0..3 {
        let want = [30.0, 20.0, 25.0][i];
        assert!(
            (first.tensions[i] - want).abs() < 1e-9,
            "{:?}",
            first.tensions
        );
    }
    for _ in 0..500 {
        plant.step([30.0, 20.0, 25.0]).unwrap();
    }
    let end = *plant.sample();
    // The lines kept their lengths (k = 0).
    assert_eq!(end.pay_out.unwrap(), s);

    // The independent solve.
    let kin = CraneRig::new(Crane::<f64>::paper()).kinematics(&ShipMotion::at_rest());
    let d = kin.jib_head.position;
    let exits = kin.exits.map(|e| e.position);
    let payload = Payload::<f64>::paper();
    let (m, g, l) = (payload.mass(), payload.gravity(), 1.2);
    let force = |p: Vector3<f64>| {
        let mut f = Vector3::new(0.0, 0.0, -m * g);
        for i in 0..3 {
            let r = exits[i] - p;
            let len = r.norm();
            f += (ea / s[i] * (len - s[i])).max(0.0) * r / len;
        }
        f
    };
    let residual = |x: [f64; 2]| {
        let p = on_sphere(d, l, x[0], x[1]);
        let h = 1e-7;
        let e_theta = (on_sphere(d, l, x[0] + h, x[1]) - on_sphere(d, l, x[0] - h, x[1])) / h;
        let e_psi = (on_sphere(d, l, x[0], x[1] + h) - on_sphere(d, l, x[0], x[1] - h)) / h;
        let f = force(p);
        [f.dot(&e_theta), f.dot(&e_psi)]
    };
    let mut x = [0.0, 0.0];
    for _ in 0..50 {
        let r = residual(x);
        let h = 1e-6;
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            let mut xp = x;
            let mut xm = x;
            xp[k] += h;
            xm[k] -= h;
            let (rp, rm) = (residual(xp), residual(xm));
            for i in 0..2 {
                j[i][k] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let dx = [
            (j[1][1] * r[0] - j[0][1] * r[1]) / det,
            (j[0][0] * r[1] - j[1][0] * r[0]) / det,
        ];
        x = [x[0] - dx[0], x[1] - dx[1]];
        if dx[0].abs().max(dx[1].abs()) < 1e-13 {
            break;
        }
    }
    let r = residual(x);
    assert!(
        r[0].abs().max(r[1].abs()) < 1e-6,
        "Newton did not converge: {r:?}"
    );
    let err = (end.swing[0] - x[0]).abs().max((end.swing[1] - x[1]).abs());
    assert!(err < 1e-8, "settled at {:?}, equilibrium {x:?}", end.swing);
    // Not a trivial balance: the lines moved the payload off the plumb line.
    assert!(x[0].abs() > 1e-4, "{x:?}");
    let p = on_sphere(d, l, x[0], x[1]);
    for i in 0..3 {
        let len = (exits[i] - p).norm();
        let want = ea / s[i] * (len - s[i]);
        assert!(
            (end.tensions[i] - want).abs() < 1e-3,
            "{i}: {}",
            end.tensions[i]
        );
    }
}

/// The total energy of one sample: kinetic, gravity and the lines' strain energy
/// `Σ ½ EA/s_i (L_i − s_i)²` while taut.
fn energy(s: &Sample<f64>, ea: f64) -> f64 {
    let payload = Payload::<f64>::paper();
    let (m, g) = (payload.mass(), payload.gravity());
    let pay = s.pay_out.unwrap();
    let strain: f64 = (0..3)
        .map(|i| {
            let x = (s.lengths[i] - pay[i]).max(0.0);
            0.5 * ea / pay[i] * x * x
        })
        .sum();
    0.5 * m * s.payload_velocity.norm_squared() + m * g * s.payload.z + strain
}

/// No damping, `k = 0`, the ship still, a constant hoist: the energy is conserved to RK4's
/// order. On an oscillation of frequency `ω` RK4 multiplies the energy by
/// `|R(iωh)|² = 1 − (ωh)⁶/72` per step, so the drift over a fixed time is of order `h⁵`: the
/// largest over 4 s is 4.2e-10 J at h = 1 ms (the lines' 50 rad/s mode, the bound set at
/// 1e-8 J) and falls by 32 (2⁵, within 25 %) at h = 0.5 ms, the lines taut throughout (a
/// slack crossing would make the force's slope jump and cost the order).
#[test]
fn energy_is_conserved_without_damping() {
    let ea = 5e4;
    let mut drift = Vec::new();
    for h in [1e-3, 5e-4] {
        let cfg = SimConfig::paper(4.0)
            .unwrap()
            .with_integrator(Integrator::Rk4 { step: h })
            .unwrap()
            .with_taglines(lines(ea, 0.0, 0.0));
        let mut plant = point_plant(
            ShipMotion::at_rest(),
            SwingState::new(0.002, 0.001, 0.0, 0.0),
            &cfg,
        );
        let e0 = energy(&plant.command([60.0; 3]), ea);
        let mut worst = 0.0_f64;
        let mut slack = false;
        for _ in 0..200 {
            plant.step([60.0; 3]).unwrap();
            let s = plant.sample();
            worst = worst.max((energy(s, ea) - e0).abs());
            slack |= s.tensions.contains(&0.0);
        }
        assert!(!slack, "the lines went slack: the test means them taut");
        eprintln!("h = {h}: energy drift {worst:e} J");
        drift.push(worst);
    }
    let ratio = drift[0] / drift[1];
    assert!(drift[0] < 1e-8, "{drift:?}");
    assert!((24.0..40.0).contains(&ratio), "{drift:?}: ratio {ratio}");
}

/// The stiff, high-gain limit: a tugger servo tracking a constant command holds the tension
/// within `|L̇|/k` of it (the quasi-static servo error: `ṡ = k (T − c)` must follow `L̇`
/// for the stretch to stay put), so as `k` grows the elastic run approaches the
/// tension-controlled winch's run under the same constant command (whose tension is the
/// command throughout). Checked on the paper's condition 1: the error bound is met at two
/// gains, and the swing's distance from the winch run shrinks with the gain.
#[test]
fn stiff_high_gain_lines_approach_the_winch() {
    let ship = SineExcitation::paper_condition(1).unwrap();
    let cmd = [30.0, 20.0, 25.0];
    let run = |cfg: SimConfig<f64>| {
        let mut plant = point_plant(ship, SwingState::zeros(), &cfg);
        let mut samples = vec![plant.command(cmd)];
        for _ in 0..100 {
            plant.step(cmd).unwrap();
            samples.push(*plant.sample());
        }
        samples
    };
    let winch = run(SimConfig::paper(2.0).unwrap());
    let mut swing_error = Vec::new();
    for k in [2e-3, 2e-2] {
        let ea = 2e5;
        let elastic = run(SimConfig::paper(2.0)
            .unwrap()
            .with_taglines(lines(ea, 0.0, k)));
        let mut worst_swing = 0.0_f64;
        for (e, w) in elastic.iter().zip(&winch) {
            assert_eq!(w.tensions, cmd);
            let max_rate = e.rates.iter().fold(0.0_f64, |a, r| a.max(r.abs()));
            for i in 0..3 {
                // The quasi-static error plus the servo's lag behind a changing L̇
                // (time constant s/(k EA) ≤ 3 ms here): 50 % margin on |L̇|/k, 0.5 N floor.
                let bound = 1.5 * max_rate / k + 0.5;
                assert!(
                    (e.tensions[i] - cmd[i]).abs() <= bound,
                    "k = {k}, t = {}: {:?} against {bound}",
                    e.t,
                    e.tensions
                );
            }
            worst_swing = worst_swing.max((e.swing[0] - w.swing[0]).abs());
        }
        eprintln!("k = {k}: largest swing distance from the winch run {worst_swing:e} rad");
        swing_error.push(worst_swing);
    }
    assert!(
        swing_error[1] < 0.3 * swing_error[0],
        "the swing does not approach the winch's: {swing_error:?}"
    );
}

/// The rigid body on elastic lines: the lines attach at its attachment points, the tensions
/// are their stretch tensions and the run is finite.
#[test]
fn a_rigid_load_runs_on_elastic_lines() {
    let load = RigidLoad::new(
        Payload::paper(),
        Inertia::from_principal([0.3, 0.5, 0.7]).unwrap(),
    );
    let body = RigidBody::new(load, HoistProfile::constant(1.2).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::new(0.05, -0.03, 0.0, 0.0),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let cfg = SimConfig::paper(1.0)
        .unwrap()
        .with_taglines(lines(2e5, 0.0, 5e-3));
    let mut plant: Plant<f64, _, RigidBody<f64>, 13, 16> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        body,
        SineExcitation::paper_condition(2).unwrap(),
        y0,
        &cfg,
    )
    .unwrap();
    let first = plant.command([30.0; 3]);
    assert!(
        first.tensions.iter().all(|t| (t - 30.0).abs() < 1e-6),
        "{first:?}"
    );
    for _ in 0..50 {
        plant.step([30.0; 3]).unwrap();
        let s = plant.sample();
        let pay = s.pay_out.unwrap();
        for i in 0..3 {
            // Without damping the tension is the spring's of the line to its attachment point.
            let spring = (2e5 / pay[i] * (s.lengths[i] - pay[i])).max(0.0);
            assert!(
                (s.tensions[i] - spring).abs() <= 1e-9 * (1.0 + spring),
                "{s:?}"
            );
        }
    }
    assert_eq!(plant.stopped(), None);
}

/// Refusals and edge cases: no lines, a continuous law, a zero or huge `EA`, slack lines and a
/// command of zero give typed errors or finite runs, never a panic or a NaN.
#[test]
fn edge_cases_are_typed_or_finite() {
    let at_rest = ShipMotion::at_rest();
    let pm = PointMass::new(Payload::paper(), HoistProfile::constant(1.2).unwrap());
    let rig = CraneRig::new(Crane::paper());
    let bare = SimConfig::paper(1.0)
        .unwrap()
        .with_actuators(Actuators::Elastic);
    let e = Plant::<f64, _>::with_model(rig, pm, at_rest, SwingState::zeros(), &bare).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::Unsupported {
                setting: "actuators",
                ..
            }
        ),
        "{e}"
    );
    let continuous = SimConfig::paper(1.0)
        .unwrap()
        .with_taglines(lines(1e5, 0.0, 0.0))
        .with_law_evaluation(LawEvaluation::Continuous);
    let e = Plant::<f64, _>::with_model(rig, pm, at_rest, SwingState::zeros(), &continuous)
        .unwrap_err();
    assert!(
        matches!(
            e,
            SimError::Unsupported {
                setting: "law_evaluation",
                ..
            }
        ),
        "{e}"
    );
    assert!(ElasticRope::<f64>::new(0.0, 0.0).is_err());
    assert!(ElasticRope::<f64>::new(f64::NAN, 0.0).is_err());

    // Slack lines: a zero command with a servo pays them out; the tensions stay finite and
    // non-negative, and the payload hangs on the hoist.
    let cfg = SimConfig::paper(2.0)
        .unwrap()
        .with_taglines(lines(1e5, 100.0, 1e-2));
    let mut plant = point_plant(at_rest, SwingState::new(0.1, 0.0, 0.0, 0.0), &cfg);
    for _ in 0..100 {
        plant.step([0.0; 3]).unwrap();
        let s = plant.sample();
        assert!(s.tensions.iter().all(|t| t.is_finite() && *t >= 0.0));
        assert!(s.pay_out.unwrap().iter().all(|p| p.is_finite() && *p > 0.0));
    }
    // Slack at the end: the lines were paid out beyond their lengths.
    let s = plant.sample();
    assert!(s.tensions.contains(&0.0), "{s:?}");

    // The stiffest accepted line: a typed error (the work budget) or a finite run.
    let cfg = SimConfig::paper(0.2)
        .unwrap()
        .with_taglines(lines(1e12, 1e12, 1.0));
    let mut plant = point_plant(at_rest, SwingState::new(0.1, 0.0, 0.0, 0.0), &cfg);
    for _ in 0..10 {
        match plant.step([30.0; 3]) {
            Ok(_) => {
                let s = plant.sample();
                assert!(s.tensions.iter().all(|t| t.is_finite() && *t >= 0.0));
            }
            Err(e) => {
                assert!(
                    matches!(e, SimError::WorkBudget { .. } | SimError::Ode(_)),
                    "{e}"
                );
                break;
            }
        }
    }
}

/// Elastic taglines under a loop latency between samples (1.5 controller samples), loop
/// jitter and missed command slots: the held command switches inside the interval as with the
/// winches; the tensions stay finite and never negative, the delay changes the run, and with
/// a constant command both runs' tensions follow the command within the servo's lag.
///
/// Bound over the second half (past the start transient of the first command arriving late):
/// the servo's fixed point is the command while the line length is steady; Condition 1 keeps
/// the lines moving, and the servo's lag behind `L̇` is `|T − c| ≈ |L̇|/k` (k = 2e-2 m/(N s)):
/// the high-gain test's bound `1.5 |L̇|/k + 0.5 N` at each sample.
#[test]
fn elastic_lines_run_under_bus_timing_faults() {
    use ttas::simulation::{BusTiming, Sensing};
    let ship = SineExcitation::paper_condition(1).unwrap();
    let cmd = [30.0, 20.0, 25.0];
    let base = SimConfig::paper(4.0)
        .unwrap()
        .with_taglines(lines(2e5, 200.0, 2e-2));
    let faulty = base.with_loop_latency(0.03).unwrap().with_sensing(
        Sensing::perfect().with_bus_timing(
            BusTiming::ideal()
                .with_loop_jitter(0.01)
                .unwrap()
                .with_missed_commands(0.1)
                .unwrap()
                .with_seed(7),
        ),
    );
    let run = |cfg: SimConfig<f64>| {
        let mut plant = point_plant(ship, SwingState::zeros(), &cfg);
        let mut samples = vec![plant.command(cmd)];
        for _ in 0..200 {
            plant.step(cmd).unwrap();
            samples.push(*plant.sample());
        }
        samples
    };
    let plain = run(base);
    let late = run(faulty);
    for s in plain.iter().chain(&late) {
        assert!(
            s.tensions.iter().all(|t| t.is_finite() && *t >= 0.0),
            "{s:?}"
        );
        assert!(s.swing.iter().all(|x| x.is_finite()));
    }
    assert!(
        plain
            .iter()
            .zip(&late)
            .any(|(a, b)| a.tensions != b.tensions),
        "the delay changed nothing"
    );
    // The second half of both runs (past the late first command's transient).
    for s in plain[100..].iter().chain(&late[100..]) {
        let max_rate = s.rates.iter().fold(0.0_f64, |a, r| a.max(r.abs()));
        let bound = 1.5 * max_rate / 2e-2 + 0.5;
        for i in 0..3 {
            assert!(
                (s.tensions[i] - cmd[i]).abs() <= bound,
                "t = {}: {:?} against {bound}",
                s.t,
                s.tensions
            );
        }
    }
}
