//! Integration tests of `ttas::ship::TabulatedMotion` (quintic Hermite table of a ship
//! motion): exactness for quintic motion, accuracy against direct evaluation of the documented
//! irregular sea with tolerances from the (ωΔ)⁶ bound of the module docs, rate/value
//! consistency, exact nodes, and no panic / finite output for any time.

use nalgebra::Vector3;
use proptest::prelude::*;
use ttas::frames::PointMotion;
use ttas::ship::{MotionNode, TabulatedMotion, VesselMotion};
use ttas::ship::{ShipMotion, ShipMotionSource, SineExcitation};
use ttas::waves::WaveError;
use ttas::ParamError;

/// A ship motion whose six channels are quintic polynomials in t, with exact derivatives.
struct Quintic([[f64; 6]; 6]);

impl Quintic {
    fn channel(&self, ch: usize, t: f64) -> [f64; 3] {
        let c = &self.0[ch];
        let v = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
        let r = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
        let a = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
        [v, r, a]
    }
}

impl ShipMotionSource<f64> for Quintic {
    fn ship_motion(&self, t: f64) -> ShipMotion<f64> {
        let q: Vec<[f64; 3]> = (0..6).map(|ch| self.channel(ch, t)).collect();
        let v = |o: usize, d: usize| Vector3::new(q[o][d], q[o + 1][d], q[o + 2][d]);
        ShipMotion {
            angle: v(0, 0),
            angle_rate: v(0, 1),
            angle_acc: v(0, 2),
            translation: PointMotion {
                position: v(3, 0),
                velocity: v(3, 1),
                acceleration: v(3, 2),
            },
        }
    }
}

fn quintic() -> Quintic {
    Quintic([
        [0.02, -0.01, 0.004, -3e-4, 2e-5, -4e-7],
        [-0.01, 0.03, -0.002, 1e-4, 5e-6, -2e-7],
        [0.005, 0.0, 1e-3, 0.0, -1e-5, 3e-7],
        [0.5, -0.2, 0.05, -0.004, 1e-4, -1e-6],
        [-1.0, 0.1, 0.0, 0.002, -5e-5, 6e-7],
        [0.2, 0.3, -0.03, 0.001, 0.0, -5e-7],
    ])
}

fn channels(s: &ShipMotion<f64>) -> [[f64; 3]; 6] {
    let n = MotionNode::from_motion(s);
    core::array::from_fn(|c| [n.value[c], n.rate[c], n.acc[c]])
}

/// Deterministic uniform numbers in [0, 1) (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// (1) The interpolant is exact for degree ≤ 5: a quintic motion over 20 s is reproduced to
/// ≤ 1e-12 (absolute, the channels are O(1) and their derivatives O(0.1)) in value, rate and
/// acceleration, at random times and at Δ = 0.5 s (no smallness of Δ needed).
#[test]
fn reproduces_quintic_motion_exactly() {
    let q = quintic();
    let tab = TabulatedMotion::sample_span(&q, -5.0, 15.0, 0.5).unwrap();
    let mut rng = Rng(7);
    let mut worst = 0.0_f64;
    for _ in 0..20_000 {
        let t = -5.0 + 20.0 * rng.next();
        let got = tab.channels(t);
        for (ch, g) in got.iter().enumerate() {
            let want = q.channel(ch, t);
            for d in 0..3 {
                worst = worst.max((g[d] - want[d]).abs());
            }
        }
    }
    println!("quintic: worst abs error {worst:.2e}");
    assert!(worst <= 1e-12, "{worst:e}");
}

/// Per-channel scales `Σ|C| ω^j` and the leading-order error bounds
/// `Σ|C| ω^j (ωΔ)^(6−j) / K_j`, K = [46080, 13416, 1920] (module docs).
fn scales_and_bounds(sea: &VesselMotion<f64>, dt: f64) -> ([[f64; 3]; 6], [[f64; 3]; 6]) {
    const K: [f64; 3] = [46080.0, 13416.0, 1920.0];
    let mut scale = [[0.0; 3]; 6];
    let mut bound = [[0.0; 3]; 6];
    for c in sea.components() {
        let w = c.omega;
        for ch in 0..6 {
            let a = c.amplitude[ch].norm();
            for j in 0..3 {
                scale[ch][j] += a * w.powi(j as i32);
                bound[ch][j] += a * w.powi(j as i32) * (w * dt).powi(6 - j as i32) / K[j];
            }
        }
    }
    (scale, bound)
}

/// Worst error over random times in [0, span] of each channel/derivative, relative to scale.
fn worst_relative(
    tab: &impl ShipMotionSource<f64>,
    sea: &VesselMotion<f64>,
    span: f64,
    samples: usize,
    scale: &[[f64; 3]; 6],
) -> [[f64; 3]; 6] {
    let mut rng = Rng(1146);
    let mut worst = [[0.0_f64; 3]; 6];
    for _ in 0..samples {
        let t = span * rng.next();
        let (g, w) = (channels(&tab.ship_motion(t)), channels(&sea.ship_motion(t)));
        for ch in 0..6 {
            for d in 0..3 {
                if scale[ch][d] > 0.0 {
                    let e = (g[ch][d] - w[ch][d]).abs() / scale[ch][d];
                    worst[ch][d] = worst[ch][d].max(e);
                }
            }
        }
    }
    worst
}

/// (2) Against direct evaluation of the documented irregular sea over 300 s at 20 000 random
/// times. Per channel c and derivative j the error relative to the scale `Σ|C_ci| ωᵢʲ` must stay
/// below 1.5 × the leading-order bound `Σ|C_ci| ωᵢʲ (ωᵢΔ)^(6−j)/K_j / scale` plus a rounding
/// floor (node noise δ ≈ 1e-13 of the amplitude sum, amplified by 2/Δ and 6/Δ²; module docs).
/// Checked at Δ = 0.2 s (the benches' choice) and 0.1 s (the truncation term dominates and the
/// (ωΔ)⁶ law is visible), 0.05 s and 0.02 s, with nodes sampled directly and by the phasor
/// recurrence.
#[test]
fn matches_direct_evaluation_of_the_irregular_sea() {
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    let w_max = sea.components().iter().fold(0.0_f64, |m, c| m.max(c.omega));
    assert!(w_max <= 2.0 + 1e-12, "band top {w_max}");
    let span = 300.0;
    for dt in [0.2, 0.1, 0.05, 0.02] {
        let (scale, bound) = scales_and_bounds(&sea, dt);
        let direct = TabulatedMotion::sample_span(&sea, 0.0, span, dt).unwrap();
        let phasor =
            TabulatedMotion::harmonics_span::<256>(sea.components(), 0.0, span, dt).unwrap();
        for (name, tab) in [("direct nodes", &direct), ("phasor nodes", &phasor)] {
            let worst = worst_relative(tab, &sea, span, 20_000, &scale);
            let mut line = String::new();
            for ch in 0..6 {
                if scale[ch][0] == 0.0 {
                    continue;
                }
                for d in 0..3 {
                    let floor =
                        [1e-13, 2e-13 / dt, 6e-13 / (dt * dt)][d] * scale[ch][0] / scale[ch][d];
                    let tol = 1.5 * bound[ch][d] / scale[ch][d] + floor;
                    assert!(
                        worst[ch][d] <= tol,
                        "Δ {dt} {name} ch {ch} d {d}: {:.3e} > tol {tol:.3e}",
                        worst[ch][d]
                    );
                }
                line += &format!(
                    " ch{ch} {:.1e}/{:.1e}/{:.1e} (bound {:.1e}/{:.1e}/{:.1e});",
                    worst[ch][0],
                    worst[ch][1],
                    worst[ch][2],
                    bound[ch][0] / scale[ch][0],
                    bound[ch][1] / scale[ch][1],
                    bound[ch][2] / scale[ch][2]
                );
            }
            println!("Δ = {dt} s, {name}: value/rate/acc rel. errors{line}");
        }
    }
}

/// (3) Consistency: the returned rate is the derivative of the returned value and the returned
/// acceleration that of the rate. Over any sub-range [a, b] of one interval, 3-point
/// Gauss–Legendre quadrature (exact for degree ≤ 5) of the quartic rate equals the change of
/// the quintic value, and of the cubic acceleration the change of the rate, to rounding; plus
/// central differences at random times (h = 1e-4 s: truncation ≈ h²/6 |p'''| ≪ 1e-8).
#[test]
fn rate_and_acceleration_are_the_derivatives_of_the_value() {
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    let dt = 0.05;
    let tab = TabulatedMotion::harmonics_span::<256>(sea.components(), 0.0, 100.0, dt).unwrap();
    let (scale, _) = scales_and_bounds(&sea, dt);
    let gauss = [
        (-(0.6_f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6_f64).sqrt(), 5.0 / 9.0),
    ];
    let mut rng = Rng(42);
    let mut worst_q = [0.0_f64; 2];
    let mut worst_fd = [0.0_f64; 2];
    for _ in 0..5000 {
        // A sub-range of one interval.
        let k = (rng.next() * 1999.0) as usize;
        let tk = tab.node_time(k);
        let (u, v) = (rng.next(), rng.next());
        let (a, b) = (tk + dt * u.min(v), tk + dt * u.max(v));
        let (ca, cb) = (tab.channels(a), tab.channels(b));
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let mut integral = [[0.0; 2]; 6];
        for (x, w) in gauss {
            let c = tab.channels(mid + half * x);
            for ch in 0..6 {
                integral[ch][0] += w * half * c[ch][1];
                integral[ch][1] += w * half * c[ch][2];
            }
        }
        for ch in 0..6 {
            if scale[ch][0] == 0.0 {
                continue;
            }
            for d in 0..2 {
                let change = cb[ch][d] - ca[ch][d];
                let e = (change - integral[ch][d]).abs() / scale[ch][d];
                worst_q[d] = worst_q[d].max(e);
            }
        }
        // Central differences at a random time.
        let t = 1.0 + 98.0 * rng.next();
        let h = 1e-4;
        let (cm, c0, cp) = (tab.channels(t - h), tab.channels(t), tab.channels(t + h));
        for ch in 0..6 {
            if scale[ch][0] == 0.0 {
                continue;
            }
            for d in 0..2 {
                let fd = (cp[ch][d] - cm[ch][d]) / (2.0 * h);
                let e = (fd - c0[ch][d + 1]).abs() / scale[ch][d + 1];
                worst_fd[d] = worst_fd[d].max(e);
            }
        }
    }
    println!(
        "consistency: quadrature {:.1e} {:.1e}, central differences {:.1e} {:.1e}",
        worst_q[0], worst_q[1], worst_fd[0], worst_fd[1]
    );
    assert!(
        worst_q[0] < 1e-13 && worst_q[1] < 1e-12,
        "quadrature {worst_q:?}"
    );
    assert!(worst_fd[0] < 1e-8 && worst_fd[1] < 1e-8, "fd {worst_fd:?}");
}

/// (5) At the node times the table returns the source's motion bit for bit (direct nodes), and
/// its stored nodes are the source's values, rates and accelerations there.
#[test]
fn node_values_equal_the_source_exactly() {
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    let mut buf = vec![MotionNode::zero(); 1501];
    let tab = TabulatedMotion::sample(&sea, 3.7, 0.02, &mut buf[..]).unwrap();
    for k in 0..tab.len() {
        let t = tab.node_time(k);
        assert_eq!(t, 3.7 + 0.02 * k as f64);
        let want = sea.ship_motion(t);
        assert_eq!(tab.ship_motion(t), want, "node {k}");
        assert_eq!(tab.nodes()[k], MotionNode::from_motion(&want), "node {k}");
    }
}

/// Outside the span the table holds the end node's position with zero rates (documented).
#[test]
fn clamps_outside_the_span() {
    let sine = SineExcitation::<f64>::paper_condition(1).unwrap();
    let tab = TabulatedMotion::sample_span(&sine, 0.0, 10.0, 0.02).unwrap();
    let end = sine.ship_motion(10.0);
    let after = tab.ship_motion(10.5);
    assert_eq!(after.angle, end.angle);
    assert_eq!(after.angle_rate, Vector3::zeros());
    assert_eq!(after.angle_acc, Vector3::zeros());
    let before = tab.ship_motion(-1.0);
    assert_eq!(before.angle, sine.ship_motion(0.0).angle);
    assert_eq!(before.angle_rate, Vector3::zeros());
}

fn any_time() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
        Just(-0.0),
        -1e3..1e3_f64,
        -1e300..1e300_f64,
        any::<f64>(),
    ]
}

fn finite(s: &ShipMotion<f64>) -> bool {
    channels(s).iter().flatten().all(|x| x.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// (4) No panic and finite output for any t (NaN, ±inf, huge, subnormal), for tables of
    /// any valid grid (t0, Δ, length) over a sine source; f32 as well.
    #[test]
    fn never_panics_and_stays_finite(
        t in any_time(),
        t0 in -1e4..1e4_f64,
        dt in 1e-3..10.0_f64,
        n in 2usize..200,
    ) {
        let sine = SineExcitation::<f64>::paper_condition(1).unwrap();
        let mut buf = vec![MotionNode::zero(); n];
        let tab = TabulatedMotion::sample(&sine, t0, dt, &mut buf[..]).unwrap();
        prop_assert!(finite(&tab.ship_motion(t)));
        let s32 = SineExcitation::<f32>::paper_condition(1).unwrap();
        let mut b32 = vec![MotionNode::<f32>::zero(); n];
        // In f32 a fine step far from t = 0 is refused (node times not resolvable, Δ < 64 ulp).
        match TabulatedMotion::sample(&s32, t0 as f32, dt as f32, &mut b32[..]) {
            Ok(tab32) => {
                let n32 = MotionNode::from_motion(&tab32.ship_motion(t as f32));
                let all = n32.value.iter().chain(&n32.rate).chain(&n32.acc);
                prop_assert!(all.copied().all(f32::is_finite));
            }
            Err(e) => {
                let ok = matches!(
                    e,
                    WaveError::Param(ParamError::Inconsistent { field: "dt", .. })
                );
                prop_assert!(ok, "{:?}", e);
            }
        }
    }

    /// (4) Any node data the constructor accepts give finite output at any t, and whatever it
    /// is given, the constructor returns (never panics).
    #[test]
    fn constructor_never_panics_and_accepted_tables_are_finite(
        t0 in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), -1e20..1e20_f64, any::<f64>()],
        dt in prop_oneof![Just(0.0), Just(-1.0), Just(f64::NAN), 1e-12..1e6_f64, any::<f64>()],
        values in proptest::collection::vec(
            prop_oneof![-1e3..1e3_f64, Just(f64::NAN), Just(1e300), any::<f64>()], 0..40),
        t in any_time(),
    ) {
        let nodes: Vec<MotionNode<f64>> = values
            .chunks(3)
            .map(|c| {
                let mut n = MotionNode::zero();
                n.value[0] = c[0];
                n.rate[0] = c.get(1).copied().unwrap_or(0.0);
                n.acc[5] = c.get(2).copied().unwrap_or(0.0);
                n
            })
            .collect();
        if let Ok(tab) = TabulatedMotion::new(t0, dt, &nodes[..]) {
            prop_assert!(finite(&tab.ship_motion(t)));
        }
    }

    /// (4) Constructor errors name the field and the value.
    #[test]
    fn constructor_errors_for_bad_grids(
        bad_dt in prop_oneof![Just(0.0), -1e6..0.0_f64, Just(f64::NAN), Just(f64::INFINITY)],
        bad_t0 in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        n in 0usize..2,
    ) {
        let nodes = vec![MotionNode::<f64>::zero(); 4];
        match TabulatedMotion::new(0.0, bad_dt, &nodes[..]).unwrap_err() {
            WaveError::Param(ParamError::NotPositive { field: "dt", value }) => {
                prop_assert!(value <= 0.0 && value == bad_dt);
            }
            WaveError::Param(ParamError::NotFinite { field: "dt", .. }) => {
                prop_assert!(!bad_dt.is_finite());
            }
            other => prop_assert!(false, "{other:?}"),
        }
        let e = TabulatedMotion::new(bad_t0, 0.1, &nodes[..]).unwrap_err();
        let ok = matches!(e, WaveError::Param(ParamError::NotFinite { field: "t0", .. }));
        prop_assert!(ok, "{:?}", e);
        prop_assert_eq!(
            TabulatedMotion::new(0.0, 0.1, &nodes[..n]).unwrap_err(),
            WaveError::Param(ParamError::OutOfRange {
                field: "nodes",
                value: n as f64,
                min: 2.0,
                max: f64::INFINITY,
            })
        );
    }
}

/// (4) What the table's error does to the swing: 60 s of the payload on the paper's crane in
/// the documented irregular sea (all six degrees of freedom, constant tensions), Dopri5 at
/// rtol 1e-10, the ship motion evaluated directly or from tables at Δ = 0.1 s and 0.2 s.
/// Measured (θ, ψ every 0.5 s, swing ≈ 0.05 rad): 2.8e-11 rad (Δ 0.1 s) and 5.2e-10 rad
/// (Δ 0.2 s) from the direct run, while the direct run at rtol 1e-8 is 5.1e-9 rad from it. So
/// at the benches' rtol 1e-8 the table is not the accuracy limit even at Δ = 0.2 s: asserted
/// as Δ 0.2 s closer to the reference than the rtol 1e-8 run, and both below bounds ≈ 5× the
/// measured figures.
#[test]
fn swing_driven_by_tables_follows_direct_evaluation() {
    use ttas::crane::Crane;
    use ttas::ode::{integrate, Dopri5, Options, Tolerances};
    use ttas::payload::Payload;
    use ttas::swing::{HoistProfile, SwingModel, SwingState, SwingSystem};
    fn history<S: ShipMotionSource<f64>>(ship: S, rtol: f64) -> Vec<[f64; 2]> {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            ship,
        );
        let sys = SwingSystem {
            model,
            tensions: [20.0, 15.0, 12.0],
        };
        let mut s = Dopri5::new(Tolerances::new(rtol, rtol * 1e-2).unwrap());
        let (mut t, mut y) = (0.0, SwingState::zeros());
        let mut out = Vec::new();
        for k in 1..=120 {
            let t_next = 0.5 * f64::from(k);
            t = integrate(
                &mut s,
                &sys,
                t,
                &mut y,
                t_next,
                &Options::new(),
                &mut (),
                &(),
            )
            .unwrap()
            .t;
            out.push([y[0], y[1]]);
        }
        out
    }
    let worst = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
            .fold(0.0, f64::max)
    };
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    let direct = history(&sea, 1e-10);
    let amplitude = direct
        .iter()
        .map(|x| x[0].abs().max(x[1].abs()))
        .fold(0.0, f64::max);
    let table =
        |dt| TabulatedMotion::harmonics_span::<256>(sea.components(), 0.0, 61.0, dt).unwrap();
    let d01 = worst(&direct, &history(table(0.1), 1e-10));
    let d02 = worst(&direct, &history(table(0.2), 1e-10));
    let d_rtol = worst(&direct, &history(&sea, 1e-8));
    println!(
        "swing amplitude {amplitude:.3} rad; table Δ 0.1 s: {d01:.1e} rad, Δ 0.2 s: {d02:.1e} rad; \
         direct at rtol 1e-8: {d_rtol:.1e} rad"
    );
    assert!(amplitude > 1e-2, "the sea moves the payload: {amplitude}");
    assert!(d01 < 2e-10, "Δ 0.1 s: {d01:e}");
    assert!(d02 < 3e-9, "Δ 0.2 s: {d02:e}");
    assert!(d02 < d_rtol, "Δ 0.2 s {d02:e} vs rtol 1e-8 {d_rtol:e}");
}
