//! The bus's timing in the loop (`ttas::simulation::BusTiming`): a command delayed by a
//! fraction of a sample acts exactly at its instant; missed command slots keep the previous
//! command at their rate; the sensed loop with every fault allocates nothing and stays
//! finite; the estimator takes readings in any time-stamp order, with gaps and duplicates,
//! without a panic or a non-finite estimate; the swing filter, predicted to each reading's
//! own time stamp over jittered gaps and dropouts, keeps its NEES in the χ² bounds.

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::SineExcitation;
use ttas::simulation::{simulate, BusTiming, Plant, Sample, Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::counting_alloc;

fn model() -> SwingModel<f64, SineExcitation<f64>> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    )
}

/// A command given at `t_1 = 20 ms` with a loop latency of half a sample acts from 30 ms:
/// the winch's tension, `Ṫ = (c − T)/τ` (τ = 0.1 s, the rate limit of 1000 N/s not reached
/// by a 10 N step), stays at the first command up to there and follows the lag from there,
/// so at `t_2` it is `c + (T₀ − c) e^{−(t_2 − 30 ms)/τ}`. Tolerance 1e-7 N: Dopri5 at
/// rtol 1e-8 on tensions of 30 N (a switch 1 ms off would be 0.9 N off).
#[test]
fn a_half_sample_latency_switches_the_command_inside_the_interval() {
    let cfg = SimConfig::paper(1.0)
        .unwrap()
        .with_loop_latency(0.01)
        .unwrap();
    let mut plant = Plant::new(model(), SwingState::zeros(), &cfg).unwrap();
    plant.step([20.0; 3]).unwrap();
    // Up to the first command's own arrival nothing changes.
    assert!((plant.sample().tensions[0] - 20.0).abs() < 1e-9);
    plant.step([30.0; 3]).unwrap();
    let tau: f64 = 0.1;
    let want = 30.0 + (20.0 - 30.0) * (-(0.04 - 0.03) / tau).exp();
    let got = plant.sample().tensions;
    for g in got {
        assert!((g - want).abs() < 1e-7, "{g} against {want}");
    }
    // Had it switched at t_1 or t_2 instead:
    let early = 30.0 + (20.0 - 30.0) * (-0.02 / tau).exp();
    assert!((want - early).abs() > 0.5 && (want - 20.0).abs() > 0.5);
}

/// The ship at rest, ideal actuators, perfect sensing over `bus`, `duration` seconds, one RK4
/// step per interval: the payload's path does not matter to these tests, the commands do.
fn ideal_actuators_on(
    bus: BusTiming<f64>,
    duration: f64,
) -> (SwingModel<f64, ttas::ship::ShipMotion<f64>>, SimConfig<f64>) {
    let cfg = SimConfig::paper(duration)
        .unwrap()
        .with_actuators(ttas::simulation::Actuators::Ideal)
        .with_sensing(Sensing::perfect().with_bus_timing(bus))
        .with_integrator(ttas::simulation::Integrator::Rk4 { step: 0.02 })
        .unwrap();
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        ttas::ship::ShipMotion::<f64>::at_rest(),
    );
    (model, cfg)
}

/// Missed command slots through the engine: with ideal actuators and no latency the tension
/// acting over interval `k` is command `k` unless its slot is missed, when it is the command
/// acting before. Commands `c_k = 10 + k mod 50` tell which one acts. Over 4000 samples at
/// p = 0.25 the fraction of missed slots lies within 4.5 binomial standard errors (6.8e-3).
#[test]
fn missed_slots_keep_the_previous_command_at_their_rate() {
    let p = 0.25;
    let bus = BusTiming::ideal()
        .with_missed_commands(p)
        .unwrap()
        .with_seed(11);
    let (model, cfg) = ideal_actuators_on(bus, 100.0);
    let mut plant = Plant::new(model, SwingState::zeros(), &cfg).unwrap();
    let n = 4000_u64;
    let (mut missed, mut acting) = (0_u64, 0.0);
    for k in 0..n {
        let c = 10.0 + (k % 50) as f64;
        let s = plant.command([c; 3]);
        if k > 0 {
            if s.commands[0] == c {
                acting = c;
            } else {
                // A missed slot: the command acting before goes on acting.
                assert_eq!(s.commands[0], acting, "sample {k}");
                missed += 1;
            }
        } else {
            acting = c;
        }
        plant.advance().unwrap();
    }
    let frac = missed as f64 / (n - 1) as f64;
    let se = (p * (1.0 - p) / (n - 1) as f64).sqrt();
    assert!((frac - p).abs() < 4.5 * se, "{frac} against {p}");
}

/// The engine tells the law of each missed slot as it sends the command, and of no other: a law
/// giving `c_k = 10 + k mod 50` records when it is told; with ideal actuators and no latency the
/// commands acting show which slots were missed (the command before goes on acting). With the
/// latency not known to the loop (`with_known_latency(false)`) it is never told. Exact: the same
/// seeded draws on both sides.
#[test]
fn the_law_is_told_of_each_missed_slot_and_no_other() {
    struct Counting {
        k: u64,
        told: Vec<u64>,
    }
    impl ttas::control::TensionLaw<f64> for Counting {
        fn name(&self) -> &'static str {
            "counting"
        }
        fn command(&mut self, _: &ttas::control::Measurement<f64>) -> [f64; 3] {
            let c = 10.0 + (self.k % 50) as f64;
            self.k += 1;
            [c; 3]
        }
        fn command_missed(&mut self) {
            self.told.push(self.k - 1);
        }
    }
    for known in [true, false] {
        let bus = BusTiming::ideal()
            .with_missed_commands(0.25)
            .unwrap()
            .with_seed(11)
            .with_known_latency(known);
        let (model, cfg) = ideal_actuators_on(bus, 20.0);
        let mut law = Counting { k: 0, told: vec![] };
        let (mut k, mut acting, mut missed) = (0_u64, 0.0, vec![]);
        simulate(
            &model,
            &mut law,
            SwingState::zeros(),
            &cfg,
            &mut |s: &Sample<f64>| {
                let c = 10.0 + (k % 50) as f64;
                if k == 0 || s.commands[0] == c {
                    acting = c;
                } else {
                    assert_eq!(s.commands[0], acting, "sample {k}");
                    missed.push(k);
                }
                k += 1;
            },
        )
        .unwrap();
        assert!(missed.len() > 150, "{} missed of {k}", missed.len());
        if known {
            assert_eq!(law.told, missed);
        } else {
            assert!(law.told.is_empty(), "told {} times", law.told.len());
        }
    }
}

/// The sensed loop with every timing fault on (a latency between samples, jitter, missed
/// slots, dropped frames and sensor outputs) allocates nothing (the binary's per-thread
/// counting allocator), and stays finite.
#[test]
fn the_loop_with_bus_faults_allocates_nothing() {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    for known in [true, false] {
        let bus = BusTiming::ideal()
            .with_loop_jitter(0.02)
            .unwrap()
            .with_missed_commands(0.1)
            .unwrap()
            .with_dropped_frames(0.1)
            .unwrap()
            .with_dropped_readings(0.05)
            .unwrap()
            .with_seed(3)
            .with_known_latency(known);
        let sensing = Sensing::perfect()
            .with_suite(SensorSuite::typical(5), EstimatorSettings::paper())
            .with_bus_timing(bus);
        let cfg = SimConfig::paper(3.0)
            .unwrap()
            .with_sensing(sensing)
            .with_loop_latency(0.07)
            .unwrap();
        let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
        let mut finite = true;
        let before = counting_alloc::count();
        simulate(
            &model(),
            &mut law,
            SwingState::new(0.05, 0.03, 0.0, 0.0),
            &cfg,
            &mut |s: &Sample<f64>| {
                finite &= s.swing.iter().chain(&s.commands).all(|x| x.is_finite());
            },
        )
        .unwrap();
        let n = counting_alloc::count() - before;
        assert_eq!(n, 0, "known {known}: {n} allocations");
        assert!(finite);
    }
}

mod faults {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // Each case is a 1 s sensed run (50 samples) in a debug build: a few tenths of a
        // second each.
        #![proptest_config(ProptestConfig::with_cases(12))]

        /// No loop latency, jitter, missed slot, dropped frame or sensor output panics, and
        /// every measurement the law gets is finite.
        #[test]
        fn any_bus_timing_runs_finite(
            latency in 0.0..0.25_f64,
            jitter in 0.0..0.06_f64,
            missed in 0.0..1.0_f64,
            frames in 0.0..1.0_f64,
            readings in 0.0..1.0_f64,
            seed in any::<u64>(),
            known in any::<bool>(),
        ) {
            let bus = BusTiming::ideal()
                .with_loop_jitter(jitter).unwrap()
                .with_missed_commands(missed).unwrap()
                .with_dropped_frames(frames).unwrap()
                .with_dropped_readings(readings).unwrap()
                .with_seed(seed)
                .with_known_latency(known);
            let sensing = Sensing::perfect()
                .with_suite(SensorSuite::typical(seed), EstimatorSettings::paper())
                .with_bus_timing(bus);
            let cfg = SimConfig::paper(1.0).unwrap()
                .with_sensing(sensing)
                .with_loop_latency(latency).unwrap();
            let mut plant = Plant::new(model(), SwingState::new(0.05, 0.03, 0.0, 0.0), &cfg).unwrap();
            for _ in 0..50 {
                let c = match plant.measure() {
                    Some(m) => {
                        prop_assert!(m.swing.iter().all(|x| x.is_finite()), "{m:?}");
                        prop_assert!(m.t.is_finite());
                        [20.0 + 50.0 * m.swing[0]; 3]
                    }
                    None => [5.0; 3],
                };
                plant.step(c).unwrap();
            }
        }
    }
}

mod timestamps {
    use super::*;
    use nalgebra::{Matrix2, Matrix4, Vector3};
    use proptest::prelude::*;
    use ttas::crane::MountedCrane;
    use ttas::estimation::{Estimator, SwingFilter, SwingInput};
    use ttas::sensors::{NoiseSource, Truth};

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Readings whose sensors carry time stamps in any order (backwards, equal, far
        /// apart, ahead of the call) never panic the estimator, and an `Ok` estimate is
        /// finite.
        #[test]
        fn any_time_stamp_order_gives_finite_or_an_error(
            stamps in prop::collection::vec((-1.0..3.0_f64, -1.0..3.0_f64, -1.0..3.0_f64, -1.0..3.0_f64), 1..12),
            fresh in prop::collection::vec(any::<[bool; 3]>(), 12),
        ) {
            let crane = MountedCrane::new(Crane::paper()).unwrap();
            let m = model();
            let mut suite = SensorSuite::typical(4)
                .with_mru_point(Estimator::jib_head_in_ship(&crane)).unwrap();
            let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
            let q = SwingState::new(0.05, 0.02, 0.1, -0.05);
            let truth = Truth::from_model(&m, 0.0, &q, &[10.0; 3]).unwrap();
            // Fill the sensors' latency rings, then reuse one frame with other stamps.
            let mut r = None;
            for k in 0..5 {
                r = suite.sample(k as f64 * 0.02, &truth).or(r);
            }
            let base = r.unwrap();
            for (i, &(tc, tm, te, tl)) in stamps.iter().enumerate() {
                let mut r = base;
                r.t = tc;
                r.mru.as_mut().unwrap().t = tm;
                r.encoders.as_mut().unwrap().t = te;
                r.load_cells.as_mut().unwrap().t = tl;
                let [a, b, c] = fresh[i];
                r.fresh.mru = a;
                r.fresh.encoders = b;
                r.fresh.load_cells = c;
                if let Ok(e) = est.update(&r) {
                    prop_assert!(e.swing.iter().chain(e.covariance.iter()).all(|x| x.is_finite()), "{e:?}");
                    prop_assert!(e.mass.is_finite());
                }
            }
        }
    }

    /// Monte Carlo NEES of the swing filter under bus timing: the truth follows the filter's
    /// own dynamics on a 2 ms grid with white acceleration noise of density q drawn exactly
    /// from the discrete Q (as `estimation::ekf_nees_is_within_chi2_bounds`); readings of the
    /// angles are taken every 16–24 ms (a 20 ms period with ±4 ms jitter of the time stamp),
    /// 20 % of them dropped, and the filter is predicted to each reading's own time stamp
    /// (gaps of 16 ms to over 100 ms) and updated there. At 60 fixed check times per run
    /// (every 50 ms, the filter's state predicted to that instant) the NEES averaged over
    /// M = 40 runs must lie in the two-sided 95 % χ²(4M)/M interval at ≥ 90 % of the check
    /// times (95 % expected; 60 check times × 40 runs = 2400 samples), and its grand mean
    /// within 4 ± 5 %.
    #[test]
    fn filter_nees_in_chi2_bounds_with_jittered_stamps_and_dropouts() {
        let (m_runs, steps, dt) = (40_usize, 1500_usize, 0.002_f64);
        let check_every = 25;
        let q = 0.02;
        let r_sigma = 0.2_f64.to_radians();
        let r = Matrix2::identity() * (r_sigma * r_sigma);
        let input = |t: f64| SwingInput {
            specific_force: Vector3::new(
                0.3 * (1.1 * t).sin(),
                0.2 * (0.7 * t + 1.0).sin(),
                -9.8 + 0.5 * (1.9 * t).sin(),
            ),
            hoist: [
                1.2 + 0.05 * (0.3 * t).sin(),
                0.015 * (0.3 * t).cos(),
                -0.0045 * (0.3 * t).sin(),
            ],
        };
        let (a, b, c) = (q * dt.powi(3) / 3.0, q * dt * dt / 2.0, q * dt);
        let l11 = a.sqrt();
        let l21 = b / l11;
        let l22 = (c - l21 * l21).sqrt();
        let checks = steps / check_every;
        let mut nees = vec![0.0; checks];
        let mut rng = NoiseSource::new(2022);
        let (mut updates, mut dropped) = (0, 0);
        for _ in 0..m_runs {
            let x0 = SwingState::new(0.1, -0.05, 0.0, 0.1);
            let p0 = Matrix4::from_diagonal(&nalgebra::Vector4::new(1e-4, 1e-4, 1e-2, 1e-2));
            let mut truth = SwingFilter::new(x0, Matrix4::zeros(), 0.0).unwrap();
            let start = x0
                + Matrix4::from_diagonal(&p0.diagonal().map(f64::sqrt))
                    * nalgebra::Vector4::from_fn(|_, _| rng.normal());
            let mut f = SwingFilter::new(start, p0, q).unwrap();
            let mut t_f = 0.0;
            let mut next = 10;
            for k in 1..=steps {
                truth.predict(dt, &input((k - 1) as f64 * dt)).unwrap();
                let mut x = truth.state();
                for axis in 0..2 {
                    let (w1, w2) = (rng.normal(), rng.normal());
                    x[axis] += l11 * w1;
                    x[axis + 2] += l21 * w1 + l22 * w2;
                }
                truth.reset(x, Matrix4::zeros()).unwrap();
                let t = k as f64 * dt;
                if k == next {
                    // 8..=12 steps of 2 ms to the next reading.
                    next += 8 + (rng.next_u64() % 5) as usize;
                    if rng.uniform() < 0.2 {
                        dropped += 1;
                    } else {
                        f.predict(t - t_f, &input(t_f)).unwrap();
                        let z = nalgebra::Vector2::new(
                            x[0] + r_sigma * rng.normal(),
                            x[1] + r_sigma * rng.normal(),
                        );
                        f.update(&z, &r).unwrap();
                        t_f = t;
                        updates += 1;
                    }
                }
                if k % check_every == 0 {
                    let (xp, pp) = f.predicted(t - t_f, &input(t_f)).unwrap();
                    let e = nalgebra::Vector4::from_fn(|i, _| xp[i] - x[i]);
                    let v = e.dot(&(pp.try_inverse().unwrap() * e));
                    nees[k / check_every - 1] += v / m_runs as f64;
                }
            }
        }
        let k4 = 4.0 * m_runs as f64;
        let (lo, hi) = (
            crate::estimation::chi2_quantile(0.025, k4) / m_runs as f64,
            crate::estimation::chi2_quantile(0.975, k4) / m_runs as f64,
        );
        let inside = nees.iter().filter(|&&v| v >= lo && v <= hi).count() as f64 / checks as f64;
        let mean = nees.iter().sum::<f64>() / checks as f64;
        println!(
            "NEES with stamps and dropouts: mean {mean:.3}, {:.1} % of checks in [{lo:.3}, {hi:.3}]; {updates} updates, {dropped} dropped",
            inside * 100.0
        );
        assert!(inside >= 0.90, "only {:.1} % inside", inside * 100.0);
        assert!((mean - 4.0).abs() < 0.2, "mean NEES {mean}");
    }
}
