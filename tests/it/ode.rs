//! Integration tests of the `ode` module: convergence orders, Hairer's reference problems,
//! events against closed forms, dense output, the driver's sample/stop-time contract, errors,
//! and no-panic properties.

// The Arenstorf constants are quoted with all the digits Hairer publishes.
#![allow(clippy::excessive_precision)]

use core::convert::Infallible;

use nalgebra::SVector;
use proptest::prelude::*;
use ttas::ode::{
    integrate, Action, Direction, Dopri5, Event, EventFunction, ExplicitRk, Observer, OdeError,
    OdeSystem, Options, Reason, StepControl, StepInfo, Stepper, Tableau, Tolerances,
};
use ttas::{lit, Scalar};

// ---------------------------------------------------------------------------------------------
// Problems with closed-form solutions.

/// `y' = y cos t`, `y(0) = 1`: `y = exp(sin t)` (nonlinear in t, not a polynomial).
struct ExpSin;
impl<T: Scalar> OdeSystem<T, 1> for ExpSin {
    type Error = Infallible;
    fn rhs(&self, t: T, y: &SVector<T, 1>, d: &mut SVector<T, 1>) -> Result<(), Infallible> {
        *d = *y * t.cos();
        Ok(())
    }
}

/// Harmonic oscillator `x'' = −ω² x`.
struct Oscillator<T> {
    omega: T,
}
impl<T: Scalar> OdeSystem<T, 2> for Oscillator<T> {
    type Error = Infallible;
    fn rhs(&self, _t: T, y: &SVector<T, 2>, d: &mut SVector<T, 2>) -> Result<(), Infallible> {
        *d = SVector::<T, 2>::new(y[1], -self.omega * self.omega * y[0]);
        Ok(())
    }
}

/// Arenstorf orbit (Hairer I, Eq. 0.1): restricted three-body problem, periodic.
struct Arenstorf;
const MU: f64 = 0.012277471;
const ARENSTORF_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
fn arenstorf_y0() -> SVector<f64, 4> {
    SVector::<f64, 4>::new(0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24)
}
impl OdeSystem<f64, 4> for Arenstorf {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &SVector<f64, 4>, d: &mut SVector<f64, 4>) -> Result<(), Infallible> {
        let md = 1.0 - MU;
        let r1 = ((y[0] + MU).powi(2) + y[1].powi(2)).powf(1.5);
        let r2 = ((y[0] - md).powi(2) + y[1].powi(2)).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = y[0] + 2.0 * y[3] - md * (y[0] + MU) / r1 - MU * (y[0] - md) / r2;
        d[3] = y[1] - 2.0 * y[2] - md * y[1] / r1 - MU * y[1] / r2;
        Ok(())
    }
}

/// Pendulum `θ'' = −(g/L) sin θ`.
struct Pendulum {
    w2: f64,
}
impl OdeSystem<f64, 2> for Pendulum {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>, d: &mut SVector<f64, 2>) -> Result<(), Infallible> {
        *d = SVector::<f64, 2>::new(y[1], -self.w2 * y[0].sin());
        Ok(())
    }
}

/// Falling ball `h'' = −g`.
struct Ball;
const G: f64 = 9.81;
impl OdeSystem<f64, 2> for Ball {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>, d: &mut SVector<f64, 2>) -> Result<(), Infallible> {
        *d = SVector::<f64, 2>::new(y[1], -G);
        Ok(())
    }
}

/// A model that fails outside `y < 1` (as a slack rope would).
struct Bounded;
#[derive(Debug, Clone, Copy, PartialEq)]
struct OutOfDomain;
impl OdeSystem<f64, 1> for Bounded {
    type Error = OutOfDomain;
    fn rhs(
        &self,
        _t: f64,
        y: &SVector<f64, 1>,
        d: &mut SVector<f64, 1>,
    ) -> Result<(), OutOfDomain> {
        if y[0] >= 1.0 {
            return Err(OutOfDomain);
        }
        d[0] = 1.0;
        Ok(())
    }
}

/// Blow-up `y' = y²`, `y(0) = 1`: `y = 1/(1 − t)`.
struct BlowUp;
impl OdeSystem<f64, 1> for BlowUp {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>, d: &mut SVector<f64, 1>) -> Result<(), Infallible> {
        d[0] = y[0] * y[0];
        Ok(())
    }
}

/// Least-squares slope of `log(err)` against `log(h)`.
fn slope(h: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Global error at t = 5 of a fixed-step stepper on `ExpSin` with `n` steps.
fn fixed_step_error<St: Stepper<f64, 1>>(st: &mut St) -> f64 {
    let mut y = SVector::<f64, 1>::new(1.0);
    integrate(st, &ExpSin, 0.0, &mut y, 5.0, &Options::new(), &mut (), &()).unwrap();
    (y[0] - 5f64.sin().exp()).abs()
}

// ---------------------------------------------------------------------------------------------
// Convergence orders.

#[test]
fn fixed_step_methods_converge_with_their_order() {
    let ns = [50_u32, 100, 200, 400, 800];
    let hs: Vec<f64> = ns.iter().map(|&n| 5.0 / f64::from(n)).collect();
    let order = |make: &dyn Fn(f64) -> f64| {
        let e: Vec<f64> = hs.iter().map(|&h| make(h)).collect();
        slope(&hs, &e)
    };
    let rk4 = order(&|h| fixed_step_error(&mut ExplicitRk::rk4(h).unwrap()));
    let rk38 = order(&|h| fixed_step_error(&mut ExplicitRk::new(&Tableau::RK38, h).unwrap()));
    let heun = order(&|h| fixed_step_error(&mut ExplicitRk::heun(h).unwrap()));
    let mid = order(&|h| fixed_step_error(&mut ExplicitRk::new(&Tableau::MIDPOINT, h).unwrap()));
    let euler = order(&|h| fixed_step_error(&mut ExplicitRk::euler(h).unwrap()));
    println!(
        "slopes: rk4 {rk4:.3} rk38 {rk38:.3} heun {heun:.3} midpoint {mid:.3} euler {euler:.3}"
    );
    // The acceptance band for RK4 is 4 ± 0.2; the others get ±0.2 around their order.
    assert!((rk4 - 4.0).abs() < 0.2, "RK4 slope {rk4}");
    assert!((rk38 - 4.0).abs() < 0.2, "RK38 slope {rk38}");
    assert!((heun - 2.0).abs() < 0.2, "Heun slope {heun}");
    assert!((mid - 2.0).abs() < 0.2, "midpoint slope {mid}");
    assert!((euler - 1.0).abs() < 0.2, "Euler slope {euler}");
}

/// Dopri5 forced onto a fixed step `h` (hint `h`, `h_max = h`, tolerances so loose that no step
/// is rejected): the global error of its fifth-order solution.
fn dopri5_fixed_error(h: f64) -> f64 {
    let ctl = StepControl::default().with_h_max(h).unwrap();
    let mut s = Dopri5::with_control(Tolerances::new(1e3, 1e3).unwrap(), ctl);
    s.set_step_hint(h).unwrap();
    let e = fixed_step_error(&mut s);
    assert_eq!(s.stats().n_rejected, 0);
    e
}

#[test]
fn dopri5_converges_with_order_five() {
    let hs: Vec<f64> = [40_u32, 80, 160, 320]
        .iter()
        .map(|&n| 5.0 / f64::from(n))
        .collect();
    let e: Vec<f64> = hs.iter().map(|&h| dopri5_fixed_error(h)).collect();
    let p = slope(&hs, &e);
    println!("dopri5 errors {e:?}, slope {p:.3}");
    assert!((p - 5.0).abs() < 0.3, "Dopri5 slope {p}");
}

#[test]
fn dopri5_global_error_follows_the_tolerance() {
    // Tolerance proportionality: the global error shrinks with the tolerance; at rtol = atol =
    // 1e-10 it is within 100× the tolerance on this smooth problem (a loose, honest bound: the
    // error per unit step is controlled, not the global error).
    let mut prev = f64::INFINITY;
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let mut s = Dopri5::new(Tolerances::new(tol, tol).unwrap());
        let e = fixed_step_error(&mut s);
        assert!(e < prev, "error must decrease with the tolerance");
        assert!(e < 100.0 * tol, "tol {tol}: error {e}");
        prev = e;
    }
}

// ---------------------------------------------------------------------------------------------
// Hairer's reference problems.

/// Final state and statistics of a transcription of Hairer's `dopri5.f` (russell_ode's test
/// `test_dopri5_arenstorf`, which checks them against the Fortran code): Arenstorf orbit over
/// one period, rtol = atol = 1e-7, initial step 1e-4.
const HAIRER_Y_T: [f64; 4] = [
    0.994_002_170_403_741_5,
    9.040_893_396_741_956e-6,
    0.001_459_758_688_544_532_4,
    -2.001_245_515_728_924_4,
];

#[test]
fn arenstorf_matches_hairers_dopri5_step_for_step() {
    let mut s = Dopri5::new(Tolerances::new(1e-7, 1e-7).unwrap());
    s.set_step_hint(1e-4).unwrap();
    let mut y = arenstorf_y0();
    let out = integrate(
        &mut s,
        &Arenstorf,
        0.0,
        &mut y,
        ARENSTORF_T,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap();
    println!("{:?}, y = {y:?}", out.stats);
    // Same algorithm, same operations up to association order: the counts must agree exactly,
    // the state to 1e-9 (russell's own tolerance for this comparison).
    assert_eq!(out.stats.n_accepted, 217);
    assert_eq!(out.stats.n_rejected, 21);
    assert_eq!(out.stats.n_eval, 1429);
    for (a, b) in y.iter().zip(HAIRER_Y_T.iter()) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

#[test]
fn arenstorf_orbit_closes_after_one_period() {
    // At rtol = atol = 1e-12 the orbit returns to its start: position within 1e-6 and velocity
    // within 1e-4 (the velocity is most sensitive near the close approach to the Earth just
    // before t = T).
    let mut s = Dopri5::new(Tolerances::new(1e-12, 1e-12).unwrap());
    let mut y = arenstorf_y0();
    integrate(
        &mut s,
        &Arenstorf,
        0.0,
        &mut y,
        ARENSTORF_T,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap();
    let d = y - arenstorf_y0();
    println!("return error {d:?}, {:?}", s.stats());
    assert!(d[0].hypot(d[1]) < 1e-6, "position {d:?}");
    assert!(d[2].hypot(d[3]) < 1e-4, "velocity {d:?}");
}

#[test]
fn arenstorf_costs_within_five_percent_of_ode_solvers() {
    use ode_solvers::{OutputType, System, Vector4};
    struct Ar;
    impl System<f64, Vector4<f64>> for Ar {
        fn system(&self, t: f64, y: &Vector4<f64>, dy: &mut Vector4<f64>) {
            let _ = Arenstorf.rhs(t, y, dy);
        }
    }
    for tol in [1e-7, 1e-10] {
        let mut theirs =
            ode_solvers::Dopri5::new(Ar, 0.0, ARENSTORF_T, 1.0, arenstorf_y0(), tol, tol);
        theirs.set_output(OutputType::Sparse);
        let st = theirs.integrate().unwrap();
        let y_theirs = *theirs.y_out().last().unwrap();
        let mut ours = Dopri5::new(Tolerances::new(tol, tol).unwrap());
        let mut y = arenstorf_y0();
        let out = integrate(
            &mut ours,
            &Arenstorf,
            0.0,
            &mut y,
            ARENSTORF_T,
            &Options::new(),
            &mut (),
            &(),
        )
        .unwrap();
        println!(
            "tol {tol:e}: ours {:?}; ode_solvers evals {} accepted {} rejected {}",
            out.stats, st.num_eval, st.accepted_steps, st.rejected_steps
        );
        let ratio = out.stats.n_eval as f64 / f64::from(st.num_eval);
        assert!((ratio - 1.0).abs() <= 0.05, "evaluation ratio {ratio}");
        // Equal accuracy: both solutions agree to well within the tolerance-driven error.
        assert!((y - y_theirs).norm() < 1e3 * tol, "{y:?} vs {y_theirs:?}");
    }
}

#[test]
fn rk4_energy_drift_matches_its_amplification_factor() {
    // RK4 on x'' = −x: |R(ih)|² = 1 − h⁶/72 + O(h⁸), so the energy decays by the factor
    // (1 − h⁶/72)^(T/h) ≈ 1 − T h⁵/72 — a closed form independent of the implementation.
    let h = 0.05;
    let t_end = 200.0 * core::f64::consts::PI; // 100 periods
    let mut rk4 = ExplicitRk::rk4(h).unwrap();
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let osc = Oscillator { omega: 1.0 };
    integrate(
        &mut rk4,
        &osc,
        0.0,
        &mut y,
        t_end,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap();
    let drift = 1.0 - y.norm_squared();
    let predicted = t_end * h.powi(5) / 72.0;
    println!("RK4 energy drift {drift:e}, predicted {predicted:e}");
    // O(h⁸) terms and the shortened last step: agreement to 2 %.
    assert!(
        (drift / predicted - 1.0).abs() < 0.02,
        "{drift} vs {predicted}"
    );
}

#[test]
fn dopri5_energy_drift_is_bounded_by_the_tolerance() {
    // Over 100 periods at rtol = atol = 1e-10 the energy error stays below 1e-7 (linear growth
    // of ~1e-10 per unit time of local errors over 628 time units, with margin).
    let mut s = Dopri5::new(Tolerances::new(1e-10, 1e-10).unwrap());
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let osc = Oscillator { omega: 1.0 };
    let mut worst = 0.0_f64;
    let mut obs = |_t: f64, y: &SVector<f64, 2>| worst = worst.max((y.norm_squared() - 1.0).abs());
    let opts = Options::new().with_sample_period(0.0, 0.1).unwrap();
    integrate(
        &mut s,
        &osc,
        0.0,
        &mut y,
        200.0 * core::f64::consts::PI,
        &opts,
        &mut obs,
        &(),
    )
    .unwrap();
    println!("Dopri5 worst energy error {worst:e}");
    assert!(worst < 1e-7 && worst > 0.0);
}

// ---------------------------------------------------------------------------------------------
// Events.

/// Complete elliptic integral of the first kind K(k) by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        let (an, bn) = ((a + b) / 2.0, (a * b).sqrt());
        a = an;
        b = bn;
    }
    core::f64::consts::PI / (2.0 * a)
}

#[test]
fn pendulum_zero_crossing_matches_the_elliptic_quarter_period() {
    let (w2, theta0) = (9.81_f64 / 2.0, 1.2_f64);
    let quarter = elliptic_k((theta0 / 2.0).sin()) / w2.sqrt();
    let mut s = Dopri5::new(Tolerances::new(1e-10, 1e-10).unwrap());
    let mut y = SVector::<f64, 2>::new(theta0, 0.0);
    let zero = Event::new(
        |_t: f64, y: &SVector<f64, 2>| y[0],
        Direction::Falling,
        Action::Stop,
    );
    let out = integrate(
        &mut s,
        &Pendulum { w2 },
        0.0,
        &mut y,
        10.0,
        &Options::new(),
        &mut (),
        &[zero],
    )
    .unwrap();
    println!("pendulum crossing error {:e}", out.t - quarter);
    assert!((out.t - quarter).abs() <= 1e-10, "{} vs {quarter}", out.t);
    assert!(y[0].abs() < 1e-10);
    assert!(matches!(out.reason, Reason::Event { index: 0, t, .. } if t == out.t));
}

#[test]
fn bouncing_ball_impacts_match_the_geometric_series() {
    // Dropped from h0 = 5 m, restitution e = 0.8: impacts at t1 = sqrt(2h0/g) and then every
    // 2 e^n v1 / g later. Each impact is a Stop event; the caller flips the velocity and resumes
    // from the returned state, which must not re-fire the same event.
    let (h0, e) = (5.0_f64, 0.8_f64);
    let v1 = (2.0 * G * h0).sqrt();
    let ground = Event::new(
        |_t: f64, y: &SVector<f64, 2>| y[0],
        Direction::Falling,
        Action::Stop,
    );
    let mut s = Dopri5::new(Tolerances::new(1e-10, 1e-10).unwrap());
    let (mut t, mut y) = (0.0, SVector::<f64, 2>::new(h0, 0.0));
    let mut expected = v1 / G;
    for n in 0..5 {
        let out = integrate(
            &mut s,
            &Ball,
            t,
            &mut y,
            100.0,
            &Options::new(),
            &mut (),
            &[ground],
        )
        .unwrap();
        assert!(matches!(out.reason, Reason::Event { .. }));
        assert!(
            (out.t - expected).abs() <= 1e-10,
            "impact {n}: {} vs {expected}",
            out.t
        );
        t = out.t;
        y[1] *= -e;
        expected += 2.0 * e.powi(n + 1) * v1 / G;
    }
}

#[test]
fn event_at_a_stop_time_is_reported_once() {
    struct Count(Vec<(usize, f64)>);
    impl Observer<f64, 2> for Count {
        fn event(&mut self, i: usize, t: f64, _y: &SVector<f64, 2>) {
            self.0.push((i, t));
        }
    }
    let at_half = Event::new(
        |t: f64, _y: &SVector<f64, 2>| t - 0.5,
        Direction::Both,
        Action::Continue,
    );
    let stops = [0.25, 0.5, 0.75];
    for stepper in 0..2 {
        let mut log = Count(Vec::new());
        let opts = Options::new().with_stop_times(&stops).unwrap();
        let mut y = SVector::<f64, 2>::new(1.0, 0.0);
        let osc = Oscillator { omega: 1.0 };
        if stepper == 0 {
            let mut s = Dopri5::new(Tolerances::new(1e-8, 1e-8).unwrap());
            integrate(&mut s, &osc, 0.0, &mut y, 1.0, &opts, &mut log, &[at_half]).unwrap();
        } else {
            let mut s = ExplicitRk::rk4(0.1).unwrap();
            integrate(&mut s, &osc, 0.0, &mut y, 1.0, &opts, &mut log, &[at_half]).unwrap();
        }
        assert_eq!(log.0, vec![(0, 0.5)], "stepper {stepper}");
    }
    // A Stop event exactly at a stop time ends there; resuming does not fire it again.
    let stop_half = Event::new(
        |t: f64, _y: &SVector<f64, 2>| t - 0.5,
        Direction::Both,
        Action::Stop,
    );
    let opts = Options::new().with_stop_times(&stops).unwrap();
    let mut s = Dopri5::new(Tolerances::new(1e-8, 1e-8).unwrap());
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let osc = Oscillator { omega: 1.0 };
    let out = integrate(&mut s, &osc, 0.0, &mut y, 1.0, &opts, &mut (), &[stop_half]).unwrap();
    assert_eq!(out.t, 0.5);
    let out = integrate(
        &mut s,
        &osc,
        out.t,
        &mut y,
        1.0,
        &opts,
        &mut (),
        &[stop_half],
    )
    .unwrap();
    assert_eq!((out.t, out.reason), (1.0, Reason::Finished));
}

#[test]
fn several_events_in_one_step_come_in_time_order_with_samples_between() {
    #[derive(Default)]
    struct Log(Vec<(char, f64)>);
    impl Observer<f64, 1> for Log {
        fn sample(&mut self, t: f64, _y: &SVector<f64, 1>) {
            self.0.push(('s', t));
        }
        fn event(&mut self, i: usize, t: f64, y: &SVector<f64, 1>) {
            // y' = 1 from 0: the state at the event equals its time.
            assert!((y[0] - t).abs() < 1e-12);
            self.0.push((char::from(b'0' + i as u8), t));
        }
    }
    /// y' = 1: Dopri5 takes one huge step, so all crossings fall in one step.
    struct Unit;
    impl OdeSystem<f64, 1> for Unit {
        type Error = Infallible;
        fn rhs(
            &self,
            _t: f64,
            _y: &SVector<f64, 1>,
            d: &mut SVector<f64, 1>,
        ) -> Result<(), Infallible> {
            d[0] = 1.0;
            Ok(())
        }
    }
    let at = |c: f64, action| {
        Event::new(
            move |_t: f64, y: &SVector<f64, 1>| y[0] - c,
            Direction::Rising,
            action,
        )
    };
    let events = [
        at(0.6, Action::Stop),
        at(0.3, Action::Continue),
        at(0.1, Action::Continue),
        at(0.8, Action::Continue),
    ];
    let samples = [0.0, 0.2, 0.5, 0.7, 0.9];
    let opts = Options::new().with_samples(&samples).unwrap();
    let mut s = Dopri5::new(Tolerances::new(1e-6, 1e-6).unwrap());
    s.set_step_hint(10.0).unwrap();
    let mut log = Log::default();
    let mut y = SVector::<f64, 1>::new(0.0);
    let out = integrate(&mut s, &Unit, 0.0, &mut y, 1.0, &opts, &mut log, &events).unwrap();
    assert_eq!(out.stats.n_accepted, 1, "one step must cover all events");
    let order: String = log.0.iter().map(|(c, _)| *c).collect();
    assert_eq!(order, "s2s1s0", "{:?}", log.0);
    for ((_, t), want) in log.0.iter().zip([0.0, 0.1, 0.2, 0.3, 0.5, 0.6]) {
        assert!((t - want).abs() < 1e-12, "{t} vs {want}");
    }
    assert!((out.t - 0.6).abs() < 1e-12 && (y[0] - 0.6).abs() < 1e-12);
}

#[test]
fn mixed_event_types_through_tuples_and_trait_objects() {
    struct Above(f64);
    impl EventFunction<f64, 2> for Above {
        fn value(&self, _t: f64, y: &SVector<f64, 2>) -> f64 {
            y[0] - self.0
        }
        fn action(&self) -> Action {
            Action::Continue
        }
    }
    let closure = Event::new(
        |t: f64, _y: &SVector<f64, 2>| t - 2.0,
        Direction::Rising,
        Action::Stop,
    );
    let osc = Oscillator { omega: 1.0 };
    let mut n = 0;
    let mut count = |_t: f64, _y: &SVector<f64, 2>| n += 1;
    let mut s = Dopri5::new(Tolerances::new(1e-9, 1e-9).unwrap());
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let out = integrate(
        &mut s,
        &osc,
        0.0,
        &mut y,
        5.0,
        &Options::new(),
        &mut count,
        &(Above(0.0), closure),
    )
    .unwrap();
    assert!((out.t - 2.0).abs() < 1e-12);
    let dyns: [&dyn EventFunction<f64, 2>; 2] = [&Above(0.0), &closure];
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let out2 = integrate(
        &mut s,
        &osc,
        0.0,
        &mut y,
        5.0,
        &Options::new(),
        &mut (),
        &dyns,
    )
    .unwrap();
    assert_eq!(out.t, out2.t);
    assert_eq!(n, 0, "no samples were requested");
}

// ---------------------------------------------------------------------------------------------
// Dense output.

/// Exact flow of the unit oscillator over time `dt`.
fn rotate(y: &SVector<f64, 2>, dt: f64) -> SVector<f64, 2> {
    let (s, c) = dt.sin_cos();
    SVector::<f64, 2>::new(c * y[0] + s * y[1], -s * y[0] + c * y[1])
}

#[test]
fn dopri5_dense_output_error_is_within_the_step_error_estimate() {
    // On each step compare the dense output with the exact local flow from the step's start;
    // measure it in the same scaled norm as the step's error estimate `err` (≤ 1). The
    // interpolant is fourth order like the embedded solution, so its error is O(err); we
    // require it below the estimate itself, times 1 (no fudge factor).
    let osc = Oscillator { omega: 1.0 };
    for tol in [1e-5, 1e-8] {
        let mut s = Dopri5::new(Tolerances::new(tol, tol).unwrap());
        let (mut t, mut y) = (0.0, SVector::<f64, 2>::new(1.0, 0.0));
        let mut worst = 0.0_f64;
        while t < 20.0 {
            let y0 = y;
            let info: StepInfo<f64> = s.step(&osc, &mut t, &mut y, 20.0).unwrap();
            let mut max_err = 0.0_f64;
            for theta in [0.2, 0.4, 0.5, 0.6, 0.8] {
                let ts = info.t_prev + theta * info.h;
                let mut yd = SVector::zeros();
                s.interpolate(&osc, ts, &mut yd).unwrap();
                let exact = rotate(&y0, theta * info.h);
                let sk = |i: usize| tol + tol * y0[i].abs().max(y[i].abs());
                let e = (((yd[0] - exact[0]) / sk(0)).powi(2)
                    + ((yd[1] - exact[1]) / sk(1)).powi(2))
                    / 2.0;
                max_err = max_err.max(e.sqrt());
            }
            worst = worst.max(max_err / info.err.max(1e-3));
            assert!(
                max_err <= info.err.max(1e-3),
                "dense error {max_err} vs estimate {}",
                info.err
            );
            // The interpolant passes through both ends.
            let mut ye = SVector::zeros();
            s.interpolate(&osc, t, &mut ye).unwrap();
            assert!((ye - y).norm() < 1e-14);
        }
        println!("tol {tol:e}: worst dense/estimate ratio {worst:.3}");
    }
}

#[test]
fn hermite_dense_output_of_rk4_is_third_order_and_costs_nothing_extra() {
    // Hermite interpolation error on a step is O(h⁴): halving h divides it by ~16.
    let osc = Oscillator { omega: 1.0 };
    let mut errs = Vec::new();
    for h in [0.2, 0.1, 0.05] {
        let mut s = ExplicitRk::rk4(h).unwrap();
        let (mut t, mut y) = (0.0, SVector::<f64, 2>::new(1.0, 0.0));
        let y0 = y;
        s.step(&osc, &mut t, &mut y, 10.0).unwrap();
        let mut yd = SVector::zeros();
        s.interpolate(&osc, 0.5 * h, &mut yd).unwrap();
        errs.push((yd - rotate(&y0, 0.5 * h)).norm());
        // The end derivative evaluated for interpolation is the next step's first stage.
        let before = s.stats().n_eval;
        s.step(&osc, &mut t, &mut y, 10.0).unwrap();
        assert_eq!(s.stats().n_eval - before, 3);
    }
    let p = slope(&[0.2, 0.1, 0.05], &errs);
    println!("Hermite local errors {errs:?}, slope {p:.2}");
    assert!((p - 4.0).abs() < 0.3, "slope {p}");
}

// ---------------------------------------------------------------------------------------------
// Driver contract.

#[test]
fn stop_times_are_landed_on_exactly_and_samples_are_interpolated() {
    let stops: Vec<f64> = (1..50).map(|k| f64::from(k) * 0.02).collect();
    let samples: Vec<f64> = (0..=100).map(|k| f64::from(k) * 0.01).collect();
    struct Rec {
        steps: Vec<f64>,
        samples: Vec<(f64, SVector<f64, 2>)>,
    }
    impl Observer<f64, 2> for Rec {
        fn sample(&mut self, t: f64, y: &SVector<f64, 2>) {
            self.samples.push((t, *y));
        }
        fn step(&mut self, _i: &StepInfo<f64>, t: f64, _y: &SVector<f64, 2>) {
            self.steps.push(t);
        }
    }
    let osc = Oscillator { omega: 3.0 };
    let opts = Options::new()
        .with_samples(&samples)
        .unwrap()
        .with_stop_times(&stops)
        .unwrap();
    let mut rec = Rec {
        steps: vec![],
        samples: vec![],
    };
    let mut s = Dopri5::new(Tolerances::new(1e-10, 1e-10).unwrap());
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let out = integrate(&mut s, &osc, 0.0, &mut y, 1.0, &opts, &mut rec, &()).unwrap();
    assert_eq!(out.t, 1.0);
    for st in &stops {
        assert!(rec.steps.contains(st), "stop time {st} not landed on");
    }
    assert_eq!(rec.samples.len(), samples.len());
    for ((t, ys), want) in rec.samples.iter().zip(&samples) {
        assert_eq!(t, want);
        let exact = SVector::<f64, 2>::new((3.0 * t).cos(), -3.0 * (3.0 * t).sin());
        assert!((ys - exact).norm() < 1e-8, "sample at {t}");
    }
}

#[test]
fn integrating_interval_by_interval_equals_one_call_with_stop_times() {
    // The 50 Hz sample-and-hold pattern with an unchanged system and `keep_derivative`: the
    // same steps, bit for bit, as one call landing on the same stop times.
    let osc = Oscillator { omega: 2.0 };
    let stops: Vec<f64> = (1..50).map(|k| f64::from(k) * 0.02).collect();
    let mut a = Dopri5::new(Tolerances::new(1e-9, 1e-9).unwrap());
    let mut ya = SVector::<f64, 2>::new(1.0, 0.5);
    let opts = Options::new().with_stop_times(&stops).unwrap();
    integrate(&mut a, &osc, 0.0, &mut ya, 1.0, &opts, &mut (), &()).unwrap();

    let mut b = Dopri5::new(Tolerances::new(1e-9, 1e-9).unwrap());
    let mut yb = SVector::<f64, 2>::new(1.0, 0.5);
    let mut t = 0.0;
    let keep = Options::new().keep_derivative(true);
    for &t_next in stops.iter().chain(core::iter::once(&1.0)) {
        t = integrate(&mut b, &osc, t, &mut yb, t_next, &keep, &mut (), &())
            .unwrap()
            .t;
        assert_eq!(t, t_next);
    }
    assert_eq!(ya, yb);
    assert_eq!(a.stats(), b.stats());
    // Without keep_derivative every call re-evaluates f at its start (the input may have
    // changed): exactly one extra evaluation per call after the first.
    let mut c = Dopri5::new(Tolerances::new(1e-9, 1e-9).unwrap());
    let mut yc = SVector::<f64, 2>::new(1.0, 0.5);
    let mut t = 0.0;
    for &t_next in stops.iter().chain(core::iter::once(&1.0)) {
        t = integrate(
            &mut c,
            &osc,
            t,
            &mut yc,
            t_next,
            &Options::new(),
            &mut (),
            &(),
        )
        .unwrap()
        .t;
    }
    assert_eq!(c.stats().n_eval, b.stats().n_eval + stops.len() as u64);
    assert!((yc - yb).norm() < 1e-14);
}

#[test]
fn rk4_at_one_millisecond_lands_on_controller_samples() {
    let osc = Oscillator { omega: 1.0 };
    let mut s = ExplicitRk::rk4(1e-3).unwrap();
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let mut t = 0.0;
    for k in 1..=500 {
        let t_next = f64::from(k) * 0.02;
        let out = integrate(
            &mut s,
            &osc,
            t,
            &mut y,
            t_next,
            &Options::new(),
            &mut (),
            &(),
        )
        .unwrap();
        assert_eq!(out.t, t_next);
        assert_eq!(out.stats.n_accepted, 20, "interval {k}");
        assert_eq!(out.stats.n_eval, 80);
        t = out.t;
    }
    // RK4 at h = 1 ms for 10 s: global error ~ 10 · h⁴ / 120 scale; 1e-11 bounds it.
    assert!((y[0] - 10f64.cos()).abs() < 1e-11);
}

#[test]
fn f32_and_f64_run_the_same_generic_code() {
    fn run<T: Scalar>(rtol: f64) -> (f64, f64) {
        let mut s = Dopri5::<T, 1>::new(Tolerances::new(lit(rtol), lit(rtol)).unwrap());
        let mut y = SVector::<T, 1>::new(T::one());
        integrate(
            &mut s,
            &ExpSin,
            T::zero(),
            &mut y,
            lit(5.0),
            &Options::new(),
            &mut (),
            &(),
        )
        .unwrap();
        let e1 = (ttas::to_f64(y[0]) - 5f64.sin().exp()).abs();
        let mut r = ExplicitRk::<T, 1, 4>::rk4(lit(0.01)).unwrap();
        let mut y = SVector::<T, 1>::new(T::one());
        integrate(
            &mut r,
            &ExpSin,
            T::zero(),
            &mut y,
            lit(5.0),
            &Options::new(),
            &mut (),
            &(),
        )
        .unwrap();
        (e1, (ttas::to_f64(y[0]) - 5f64.sin().exp()).abs())
    }
    let (d32, r32) = run::<f32>(1e-5);
    let (d64, r64) = run::<f64>(1e-10);
    println!("f32: dopri5 {d32:e} rk4 {r32:e}; f64: dopri5 {d64:e} rk4 {r64:e}");
    // f32: ~500 steps of rounding at ε ≈ 6e-8 on |y| ≤ e → 1e-4 bound; f64 far tighter.
    assert!(d32 < 1e-4 && r32 < 1e-4);
    assert!(d64 < 1e-8 && r64 < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Errors.

#[test]
fn errors_are_typed_and_leave_a_valid_state() {
    let osc = Oscillator { omega: 1.0 };
    let mut s = Dopri5::new(Tolerances::new(1e-8, 1e-8).unwrap());
    // NaN initial state.
    let mut y = SVector::<f64, 2>::new(f64::NAN, 0.0);
    let e = integrate(
        &mut s,
        &osc,
        0.0,
        &mut y,
        1.0,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap_err();
    assert_eq!(e, OdeError::NonFinite { t: 0.0 });
    // Backwards.
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let e = integrate(
        &mut s,
        &osc,
        1.0,
        &mut y,
        0.0,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap_err();
    assert!(matches!(e, OdeError::InvalidParam(_)));
    // Step limit: the state is the solution at the reported t, and the run can resume.
    let opts = Options::new().with_max_steps(3).unwrap();
    let e = integrate(&mut s, &osc, 0.0, &mut y, 10.0, &opts, &mut (), &()).unwrap_err();
    let OdeError::StepLimit { t, steps } = e else {
        panic!("{e:?}")
    };
    assert_eq!(steps, 3);
    assert!((y[0] - t.cos()).abs() < 1e-7);
    integrate(&mut s, &osc, t, &mut y, 10.0, &Options::new(), &mut (), &()).unwrap();
    assert!((y[0] - 10f64.cos()).abs() < 1e-6);
    // Model error with the time of the failing evaluation.
    let mut y = SVector::<f64, 1>::new(0.0);
    let mut r = ExplicitRk::rk4(0.3).unwrap();
    let e = integrate(
        &mut r,
        &Bounded,
        0.0,
        &mut y,
        2.0,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap_err();
    assert!(
        matches!(e, OdeError::Model { error: OutOfDomain, t } if t > 0.6 && t <= 1.2),
        "{e:?}"
    );
    assert!(y[0] < 1.0 && y[0] > 0.5, "state at the last accepted step");
    // Blow-up: the step size underflows near t = 1.
    let mut y = SVector::<f64, 1>::new(1.0);
    let mut s1 = Dopri5::new(Tolerances::new(1e-8, 1e-8).unwrap());
    let e = integrate(
        &mut s1,
        &BlowUp,
        0.0,
        &mut y,
        2.0,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap_err();
    match e {
        OdeError::StepSizeUnderflow { t, .. } | OdeError::NonFinite { t } => {
            assert!((t - 1.0).abs() < 1e-3, "{e:?}")
        }
        _ => panic!("{e:?}"),
    }
    // Non-finite event function.
    let bad = Event::new(
        |_t: f64, _y: &SVector<f64, 2>| f64::NAN,
        Direction::Both,
        Action::Stop,
    );
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let e = integrate(
        &mut s,
        &osc,
        0.0,
        &mut y,
        1.0,
        &Options::new(),
        &mut (),
        &[bad],
    )
    .unwrap_err();
    assert_eq!(e, OdeError::EventNotFinite { index: 0, t: 0.0 });
    // Dense output before any step.
    let mut fresh = ExplicitRk::<f64, 2, 4>::rk4(0.1).unwrap();
    assert_eq!(fresh.interpolate(&osc, 0.0, &mut y), Err(OdeError::NoStep));
}

// ---------------------------------------------------------------------------------------------
// Properties.

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -1e3..1e3_f64,
        1 => prop::num::f64::ANY,
        1 => Just(f64::NAN),
        1 => Just(0.0),
        1 => 1e-300..1e-200_f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Arbitrary tolerances, step sizes, states and end times: `Ok` or `Err`, never a panic or an
    /// endless loop (the step limit bounds the work of each call).
    #[test]
    fn never_panics(rtol in any_f64(), atol in any_f64(), h in any_f64(), y0 in any_f64(),
                    v0 in any_f64(), t_end in any_f64(), omega in any_f64(),
                    start in any_f64(),
                    period in prop_oneof![1e-2..10.0_f64, Just(f64::NAN), Just(0.0), -1.0..0.0_f64]) {
        let osc = Oscillator { omega };
        let mut opts = Options::new().with_max_steps(2000).unwrap();
        if let Ok(o) = opts.with_sample_period(start, period) {
            opts = o;
        }
        let ev = Event::new(|_t: f64, y: &SVector<f64, 2>| y[0], Direction::Both, Action::Continue);
        if let Ok(tol) = Tolerances::new(rtol, atol) {
            let mut s = Dopri5::new(tol);
            let _ = s.set_step_hint(h);
            let mut y = SVector::<f64, 2>::new(y0, v0);
            let r = integrate(&mut s, &osc, 0.0, &mut y, t_end, &opts, &mut (), &[ev]);
            if y0.is_nan() || v0.is_nan() {
                prop_assert!(r.is_err());
            }
        }
        if let Ok(mut s) = ExplicitRk::rk4(h) {
            let mut y = SVector::<f64, 2>::new(y0, v0);
            let r = integrate(&mut s, &osc, 0.0, &mut y, t_end, &opts, &mut (), &[ev]);
            if y0.is_nan() || v0.is_nan() {
                prop_assert!(r.is_err());
            }
        }
    }

    /// A linear state `y = y0 + a t` crossing `c`: the located event time is `(c − y0)/a` to
    /// 1e-12 (dense output is exact for linear solutions; only location rounding remains).
    #[test]
    fn linear_crossings_are_located_exactly(y0 in -10.0..10.0_f64, a in 0.1..10.0_f64,
                                             c in -10.0..10.0_f64) {
        struct Lin(f64);
        impl OdeSystem<f64, 1> for Lin {
            type Error = Infallible;
            fn rhs(&self, _t: f64, _y: &SVector<f64, 1>, d: &mut SVector<f64, 1>) -> Result<(), Infallible> {
                d[0] = self.0;
                Ok(())
            }
        }
        prop_assume!(c > y0 + 1e-6);
        let ev = Event::new(move |_t: f64, y: &SVector<f64, 1>| y[0] - c, Direction::Rising, Action::Stop);
        let mut s = Dopri5::new(Tolerances::new(1e-6, 1e-6).unwrap());
        let mut y = SVector::<f64, 1>::new(y0);
        let out = integrate(&mut s, &Lin(a), 0.0, &mut y, 1e3, &Options::new(), &mut (), &[ev]).unwrap();
        let want = (c - y0) / a;
        prop_assert!((out.t - want).abs() <= 1e-12 * want.max(1.0), "{} vs {}", out.t, want);
        prop_assert!(y[0] >= c - 1e-12);
    }

    /// Samples arrive in order, exactly at the requested times in [t0, t_end], once each.
    #[test]
    fn samples_arrive_once_in_order(mut times in prop::collection::vec(-1.0..3.0_f64, 0..40),
                                     t0 in 0.0..1.0_f64, len in 0.0..2.0_f64) {
        times.sort_by(f64::total_cmp);
        let opts = Options::new().with_samples(&times).unwrap();
        let mut got = Vec::new();
        let mut s = Dopri5::new(Tolerances::new(1e-6, 1e-6).unwrap());
        let mut y = SVector::<f64, 2>::new(1.0, 0.0);
        integrate(&mut s, &Oscillator { omega: 1.0 }, t0, &mut y, t0 + len, &opts,
                  &mut |t: f64, _y: &SVector<f64, 2>| got.push(t), &()).unwrap();
        let want: Vec<f64> = times.iter().copied().filter(|&t| t >= t0 && t <= t0 + len).collect();
        prop_assert_eq!(got, want);
    }

    /// Dopri5's evaluation count: 6 per attempted step, plus f(t0) and HINIT's trial on a fresh
    /// stepper (FSAL saves the seventh).
    #[test]
    fn dopri5_evaluation_count(tol in 1e-12..1e-3_f64, omega in 0.1..20.0_f64) {
        let mut s = Dopri5::new(Tolerances::new(tol, tol).unwrap());
        let mut y = SVector::<f64, 2>::new(1.0, 0.0);
        let out = integrate(&mut s, &Oscillator { omega }, 0.0, &mut y, 3.0, &Options::new(), &mut (), &())
            .unwrap();
        let st = out.stats;
        prop_assert_eq!(st.n_eval, 2 + 6 * (st.n_accepted + st.n_rejected));
    }
}
