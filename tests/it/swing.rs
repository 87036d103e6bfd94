//! Swing model checks against closed forms: energy conservation on a fixed base, small- and
//! large-amplitude pendulum periods (elliptic integral), and the located events of the
//! closed-loop runner.

use nalgebra::Vector3;
use ttas::crane::Crane;
use ttas::ode::{
    integrate, Action, Direction, Dopri5, Event, Observer, OdeSystem, Options, Tolerances,
};
use ttas::payload::Payload;
use ttas::ship::ShipMotion;
use ttas::swing::{
    payload_motion, HoistProfile, SwingError, SwingModel, SwingState, SwingSystem, PSI, THETA,
};

const G: f64 = 9.8;
const M: f64 = 25.0;

fn fixed_base(l: f64) -> SwingSystem<f64, ShipMotion<f64>> {
    SwingSystem {
        model: SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(l).unwrap(),
            ShipMotion::at_rest(),
        ),
        tensions: [0.0; 3],
    }
}

fn energy(sys: &SwingSystem<f64, ShipMotion<f64>>, y: &SwingState<f64>) -> f64 {
    let d = sys.model.crane_kinematics(0.0).jib_head;
    let l = sys.model.hoist().at(0.0)[0];
    let p = payload_motion(&d, [y[0], y[1], y[2], y[3]], [l, 0.0, 0.0]);
    0.5 * M * p.velocity.norm_squared() + M * G * p.position.z
}

#[test]
fn fixed_base_energy_is_conserved() {
    // Free 3-D swing (no taglines) on a fixed crane: E = ½ m |Ṗ|² + m g z_P is constant.
    let sys = fixed_base(1.2);
    let mut y = SwingState::new(0.5, 0.3, 0.2, -0.4);
    let e0 = energy(&sys, &y);
    let mut stepper = Dopri5::new(Tolerances::new(1e-13, 1e-13).unwrap());
    let mut worst = 0.0f64;
    let mut obs = |_t: f64, s: &SwingState<f64>| {
        worst = worst.max(((energy(&sys, s) - e0) / e0).abs());
    };
    let opts = Options::new().with_sample_period(0.0, 0.1).unwrap();
    integrate(&mut stepper, &sys, 0.0, &mut y, 20.0, &opts, &mut obs, &()).unwrap();
    // Dopri5 at rtol 1e-13 over ~7 periods: measured drift 2.6e-12 relative; 1e-10 is the
    // issue's bound, well above the observed drift and far below any modelling error (a wrong
    // Coriolis term changes E at the 1e-3 level).
    eprintln!("fixed base: relative energy drift {worst:.2e}");
    assert!(worst < 1e-10, "relative energy drift {worst:e}");
}

/// Collects the times of recorded events.
struct Times(Vec<f64>);
impl Observer<f64, 4> for Times {
    fn event(&mut self, _index: usize, t: f64, _y: &SwingState<f64>) {
        self.0.push(t);
    }
}

/// Period of a planar swing (ψ = 0) released at rest from θ0: twice the time between the
/// first two zero crossings of θ.
fn measured_period(l: f64, theta0: f64) -> f64 {
    let sys = fixed_base(l);
    let mut y = SwingState::new(theta0, 0.0, 0.0, 0.0);
    let mut stepper = Dopri5::new(Tolerances::new(1e-13, 1e-14).unwrap());
    let crossing = Event::new(
        |_t: f64, y: &SwingState<f64>| y[THETA],
        Direction::Both,
        Action::Continue,
    );
    let opts = Options::new().with_event_tolerance(1e-14).unwrap();
    let mut times = Times(Vec::new());
    let t_end = 3.0 * 2.0 * std::f64::consts::PI * (l / G).sqrt();
    integrate(
        &mut stepper,
        &sys,
        0.0,
        &mut y,
        t_end,
        &opts,
        &mut times,
        &[crossing],
    )
    .unwrap();
    assert!(times.0.len() >= 3, "crossings: {:?}", times.0);
    times.0[2] - times.0[0]
}

/// Complete elliptic integral of the first kind by the arithmetic–geometric mean:
/// K(k) = π / (2 AGM(1, √(1 − k²))).
fn ellip_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        let (a1, b1) = (0.5 * (a + b), (a * b).sqrt());
        a = a1;
        b = b1;
    }
    std::f64::consts::PI / (2.0 * a)
}

#[test]
fn small_swing_period_is_two_pi_sqrt_l_over_g() {
    for l in [0.6, 1.2, 1.8] {
        let t = measured_period(l, 1e-3);
        let t0 = 2.0 * std::f64::consts::PI * (l / G).sqrt();
        // The finite amplitude lengthens the period by θ0²/16 = 6.3e-8 relative: 1e-6 leaves
        // room for that and the event tolerance, far below the error of a wrong g/l (≥ 1e-2).
        eprintln!("small swing l = {l}: (T − T0)/T0 = {:.2e}", (t - t0) / t0);
        assert!(((t - t0) / t0).abs() < 1e-6, "l = {l}: {t} vs {t0}");
    }
}

#[test]
fn large_swing_period_matches_elliptic_integral() {
    for theta0_deg in [30.0f64, 60.0, 80.0] {
        let theta0 = theta0_deg.to_radians();
        let l = 1.2;
        let t = measured_period(l, theta0);
        let exact = 4.0 * (l / G).sqrt() * ellip_k((theta0 / 2.0).sin());
        // Events located to 1e-14 s on a dense output accurate to ~1e-12: 1e-9 s (the issue's
        // bound) is met with margin.
        eprintln!(
            "large swing θ0 = {theta0_deg}°: T − T_elliptic = {:.2e} s",
            t - exact
        );
        assert!(
            (t - exact).abs() < 1e-9,
            "θ0 = {theta0_deg}°: {t} vs {exact}"
        );
    }
}

#[test]
fn out_of_plane_swing_is_the_same_pendulum() {
    // Released from ψ0 with θ = 0 the swing stays in the y–z plane with the same period.
    let l = 1.2;
    let psi0 = 40f64.to_radians();
    let sys = fixed_base(l);
    let mut y = SwingState::new(0.0, psi0, 0.0, 0.0);
    let mut stepper = Dopri5::new(Tolerances::new(1e-13, 1e-14).unwrap());
    let crossing = Event::new(
        |_t: f64, y: &SwingState<f64>| y[PSI],
        Direction::Both,
        Action::Continue,
    );
    let opts = Options::new().with_event_tolerance(1e-14).unwrap();
    let mut times = Times(Vec::new());
    integrate(
        &mut stepper,
        &sys,
        0.0,
        &mut y,
        8.0,
        &opts,
        &mut times,
        &[crossing],
    )
    .unwrap();
    let exact = 4.0 * (l / G).sqrt() * ellip_k((psi0 / 2.0).sin());
    assert!((times.0[2] - times.0[0] - exact).abs() < 1e-9);
    assert!(y[THETA].abs() < 1e-12, "θ stays 0: {}", y[THETA]);
}

#[test]
fn hanging_payload_tension_is_weight_and_rope_is_vertical() {
    let sys = fixed_base(1.2);
    let out = sys
        .model
        .evaluate(0.0, &SwingState::zeros(), &[0.0; 3])
        .unwrap();
    assert!((out.hoist_tension - M * G).abs() < 1e-9);
    let d = out.crane.jib_head.position;
    assert!((out.payload.position - (d - Vector3::z() * 1.2)).norm() < 1e-15);
}

mod generic {
    use proptest::prelude::*;
    use ttas::control::{AllocationSettings, Tracking, TrackingGains};

    use ttas::crane::Crane;
    use ttas::ode::OdeSystem;
    use ttas::payload::Payload;
    use ttas::ship::SineExcitation;
    use ttas::simulation::{simulate, Integrator, Sample, SimConfig};
    use ttas::swing::{HoistProfile, SwingModel, SwingState, SwingSystem};
    use ttas::{lit, Scalar};

    /// θ at every 0.02 s sample of 10 s of Condition 1 under the tracking law from an initial
    /// swing, in the float type `T`.
    fn theta_series<T: Scalar>(rtol: f64) -> Vec<f64> {
        let model = SwingModel::new(
            Crane::<T>::paper(),
            Payload::paper(),
            HoistProfile::constant(lit(1.2)).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        );
        let gains = TrackingGains::default_for(lit(0.1), lit(0.02)).unwrap();
        let mut law = Tracking::new(AllocationSettings::paper(), gains, lit(0.02)).unwrap();
        let cfg = SimConfig::paper(lit(10.0))
            .unwrap()
            .with_integrator(Integrator::Dopri5 {
                rtol: lit(rtol),
                atol: lit(rtol * 1e-2),
            })
            .unwrap();
        let mut out = Vec::new();
        let init = SwingState::new(lit(0.08), lit(0.05), T::zero(), T::zero());
        simulate(&model, &mut law, init, &cfg, &mut |s: &Sample<T>| {
            out.push(ttas::to_f64(s.swing[0]));
        })
        .unwrap();
        out
    }

    #[test]
    fn f32_closed_loop_follows_f64() {
        let a = theta_series::<f64>(1e-10);
        let b = theta_series::<f32>(1e-5);
        assert_eq!(a.len(), b.len());
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        // f32 carries ~7 digits; the run is integrated at rtol 1e-5 (the tightest tolerance f32
        // supports with margin) through 500 controller samples whose commands round to f32: a
        // 1e-4 rad bound is 0.1 % of the 0.08 rad initial swing, well above f32's rounding and
        // integration error and well below the swing itself (a wrong law or model in f32 would
        // show errors of order 1e-2 rad).
        eprintln!("f32 vs f64 closed loop: max |Δθ| = {worst:.2e} rad");
        assert!(worst < 1e-4, "f32 vs f64 θ differs by {worst:e} rad");
    }

    fn any_float() -> impl Strategy<Value = f64> {
        prop_oneof![
            -10.0..10.0f64,
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(f64::MAX),
            Just(f64::MIN_POSITIVE),
            Just(0.0),
            Just(core::f64::consts::FRAC_PI_2),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// The model never panics: Ok with finite accelerations, or a typed error; and the lean
        /// RHS path agrees with the full evaluation.
        #[test]
        fn model_never_panics(t in any_float(), th in any_float(), ps in any_float(),
                              td in any_float(), pd in any_float(),
                              t1 in any_float(), t2 in any_float(), t3 in any_float()) {
            let model = SwingModel::new(
                Crane::<f64>::paper(),
                Payload::paper(),
                HoistProfile::constant(1.2).unwrap(),
                SineExcitation::paper_condition(2).unwrap(),
            );
            let q = SwingState::new(th, ps, td, pd);
            let tens = [t1, t2, t3];
            let full = model.evaluate(t, &q, &tens);
            let lean = model.accelerations(t, &q, &tens);
            prop_assert_eq!(full.is_ok(), lean.is_ok());
            // The ODE right-hand side (no up-front input check, no F_R) fails exactly when the
            // checked path does on its θ̈/ψ̈ (F_R alone may overflow for huge tensions).
            let sys = SwingSystem { model: model.borrowed(), tensions: tens };
            let mut d = SwingState::zeros();
            let rhs = sys.rhs(t, &q, &mut d);
            // θ̈ is a sum of terms (the forces over l cos²ψ, the Coriolis-like product); the two
            // paths round the tagline vectors differently (Q − P from inertial points, or from
            // the jib head's frame), so they agree to a few ε of the largest term, not of θ̈
            // itself (which may cancel). 1e-9 of that scale is ≈ 10⁷ ε.
            let theta_scale = |f: &ttas::swing::SwingOutput<f64>| {
                let (l, c) = (f.hoist[0], q[1].cos());
                let forces = f.resultant.norm() / model.payload().mass()
                    + model.payload().gravity()
                    + f.crane.jib_head.acceleration.norm();
                1.0 + f.theta_acc.abs()
                    + forces / (l * c * c)
                    + (2.0 * q[1].tan() * q[2] * q[3]).abs()
            };
            if let Ok(f) = &full {
                prop_assert!(rhs.is_ok());
                prop_assert!(d[2] == f.theta_acc || (d[2] - f.theta_acc).abs() <= 1e-9 * theta_scale(f));
            } else if !q.iter().chain([t].iter()).all(|x| x.is_finite()) {
                // A typed error (NonFinite, or Singular for ψ = ±90° whatever t is).
                prop_assert!(rhs.is_err());
            }
            if let (Ok(f), Ok(l)) = (full, lean)
                && f.theta_acc.is_finite() {
                    prop_assert!((f.theta_acc - l[0]).abs() <= 1e-9 * theta_scale(&f));
                }
        }
    }
}

/// The RHS path skips the up-front finiteness check of `t` and the state: every non-finite
/// component must still end in `SwingError::NonFinite` (IEEE propagation through θ̈, ψ̈), from
/// states where many terms vanish (θ = ψ = 0, rates zero: the products a NaN could hide in).
#[test]
fn rhs_rejects_every_non_finite_input() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        ttas::ship::SineExcitation::paper_condition(1).unwrap(),
    );
    let sys = SwingSystem {
        model,
        tensions: [20.0, 15.0, 12.0],
    };
    let bases = [
        (0.0, SwingState::zeros()),
        (0.0, SwingState::new(0.1, -0.2, 0.0, 0.0)),
        (1.3, SwingState::new(0.0, 0.0, 0.3, -0.1)),
    ];
    for (t0, q0) in bases {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..5 {
                let (mut t, mut q) = (t0, q0);
                if k == 4 {
                    t = bad
                } else {
                    q[k] = bad
                }
                let mut d = SwingState::zeros();
                let r = sys.rhs(t, &q, &mut d);
                assert!(
                    matches!(r, Err(SwingError::NonFinite { .. })),
                    "t {t}, q {q:?}: {r:?}"
                );
            }
        }
    }
}

mod newton {
    //! The θ/ψ equations checked instant by instant against Newton's law, independently of
    //! their derivation: along the path `P(t0 + s) = D(t0 + s) + l(t0 + s) u(θ(s), ψ(s))` with
    //! `θ(s) = θ + θ̇ s + ½ θ̈ s²` (θ̈, ψ̈ from the model), the payload acceleration is taken by
    //! Richardson-extrapolated central differences of *positions only* (the jib head's position
    //! from the rotation chain, no D̈), and `m P̈` must equal the forces: taglines (directions
    //! recomputed here from the exit points), the hoist rope `−F_R u` with the model's `F_R`, and
    //! gravity.

    use nalgebra::Vector3;
    use proptest::prelude::*;
    use ttas::crane::Crane;
    use ttas::crane::CraneConfig;
    use ttas::payload::Payload;
    use ttas::ship::{ShipMotionSource, SineExcitation};
    use ttas::swing::{rope_basis, HoistProfile, SwingModel, SwingState};

    const M: f64 = 25.0;
    const G: f64 = 9.8;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn model_satisfies_newton(theta in -0.6..0.6f64, psi in -0.6..0.6f64,
                                  theta_dot in -1.5..1.5f64, psi_dot in -1.5..1.5f64,
                                  ax in 0.0..0.15f64, ay in 0.0..0.15f64, w in 0.3..2.0f64,
                                  t0 in 0.0..1.0f64, l0 in 0.7..2.0f64, rate in -0.3..0.3f64,
                                  t1 in 0.0..60.0f64, t2 in 0.0..60.0f64, t3 in 0.0..60.0f64) {
            let ship = SineExcitation::new(ax, ay, w).unwrap();
            let hoist = HoistProfile::linear(l0, rate).unwrap();
            let crane = Crane::paper();
            let config = CraneConfig::paper();
            let model = SwingModel::new(crane.with_config(config), Payload::paper(), hoist, ship);
            let tensions = [t1, t2, t3];
            let q = SwingState::new(theta, psi, theta_dot, psi_dot);
            let Ok(out) = model.evaluate(t0, &q, &tensions) else {
                // Taglines of zero length are the only admissible failure here.
                return Ok(());
            };
            let position = |s: f64| {
                let t = t0 + s;
                let d = crane.with_config(config).kinematics(&ship.ship_motion(t)).jib_head.position;
                let th = theta + theta_dot * s + 0.5 * out.theta_acc * s * s;
                let ps = psi + psi_dot * s + 0.5 * out.psi_acc * s * s;
                d + rope_basis(th, ps).0 * hoist.at(t)[0]
            };
            let second = |h: f64| (position(h) - position(0.0) * 2.0 + position(-h)) / (h * h);
            let h = 1e-3;
            let p_dd = (second(h) * 4.0 - second(2.0 * h)) / 3.0;
            let p = position(0.0);
            let k = crane.with_config(config).kinematics(&ship.ship_motion(t0));
            let mut f = Vector3::zeros();
            for (q_i, t_i) in k.exits.iter().zip(tensions) {
                let v = q_i.position - p;
                f += v / v.norm() * t_i;
            }
            let u = rope_basis(theta, psi).0;
            let forces = f - u * out.hoist_tension - Vector3::z() * (M * G);
            let residual = (p_dd * M - forces).norm();
            // The rope stays ≥ 0.4 m (t0 ≤ 1 s, |l̇| ≤ 0.3 m/s), so |θ̈| ≲ 15 rad/s² and
            // |P⁽⁶⁾| ≲ l·|θ̈|³ ≈ 2e3 m/s⁶: the Richardson error h⁴·|P⁽⁶⁾|/360 ≈ 6e-12 m/s²;
            // rounding ≈ 5ε|P|/h² ≈ 1e-9 m/s². ×25 kg: ≲ 3e-8 N. 1e-6 N (4e-9 of the weight)
            // still exposes any wrong term (a wrong factor in one term gives ~1 N: measured
            // 2.3 N for a halved Coriolis term).
            prop_assert!(residual < 1e-6, "Newton residual {residual:e} N");
        }
    }
}
