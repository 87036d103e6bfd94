//! The filter against a synthetic yawing load: a slender 2 m load hung still by its hook
//! 1.2 m under the jib head, yawing `ψ(t) = ψ0 + 0.3 sin(2π·0.2 t)` about the vertical with a
//! small fixed tilt, sampled by the typical load IMU (100 Hz, heading 10 Hz, each one sample
//! late) and three encoders (σ 0.5 mm, 76.7 µm steps), the hook known to 2 mm.

use super::*;
use crate::payload::Payload;
use crate::sensors::{ChannelSpec, LoadImu, LoadTruth, NoiseSource};
use crate::swing::{Inertia, Pose};
use proptest::prelude::*;

const DT: f64 = 0.01;
const HOOK_SIGMA: f64 = 2e-3;

fn load() -> RigidLoad<f64> {
    RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).unwrap(),
    )
    .with_hook(Vector3::new(0.0, 0.0, 0.1))
    .unwrap()
    .with_attachments([
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, 0.1, 0.0),
        Vector3::new(-1.0, -0.1, 0.0),
    ])
    .unwrap()
}

fn exits() -> [Vector3<f64>; 3] {
    [
        Vector3::new(2.5, 0.0, -0.8),
        Vector3::new(-1.5, 1.8, -0.8),
        Vector3::new(-1.2, -2.4, -0.3),
    ]
}

const HOOK: Vector3<f64> = Vector3::new(0.0, 0.0, -1.2);

fn tilt() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.03, -0.02, 0.0)
}

/// The truth at `t`: attitude, body rate and acceleration.
fn truth(t: f64, yaw0: f64) -> LoadTruth<f64> {
    let w = 2.0 * core::f64::consts::PI * 0.2;
    let (psi, psi_d, psi_dd) = (
        yaw0 + 0.3 * (w * t).sin(),
        0.3 * w * (w * t).cos(),
        -0.3 * w * w * (w * t).sin(),
    );
    let r0 = tilt();
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), psi) * r0;
    let axis = r0.inverse() * Vector3::z();
    let l = load();
    LoadTruth {
        t,
        pose: Pose {
            position: HOOK - q * l.hook(),
            velocity: Vector3::zeros(),
            attitude: q,
            angular_velocity: axis * psi_d,
        },
        angular_acceleration: axis * psi_dd,
        acceleration: Vector3::zeros(),
        gravity: l.payload().gravity(),
    }
}

#[derive(Clone, Copy)]
struct Config {
    gyro: bool,
    heading: bool,
    lines: bool,
    /// Heading forced out over `[from, to)`.
    dropout: Option<(f64, f64)>,
}

const FULL: Config = Config {
    gyro: true,
    heading: true,
    lines: true,
    dropout: None,
};

struct Step {
    t: f64,
    err: f64,
    sigma: f64,
    flags: AttitudeFlags,
    est: LoadAttitudeEstimate<f64>,
}

fn settings() -> LoadAttitudeSettings<f64> {
    let imu = LoadImu::<f64>::typical(Vector3::zeros(), 0);
    let enc = encoder();
    LoadAttitudeSettings::new(&load(), imu.spec(), 100.0, [enc.variance().sqrt(); 3])
        .unwrap()
        .with_hook_sigma(HOOK_SIGMA)
        .unwrap()
        .with_dynamic_sigma(0.05)
        .unwrap()
}

fn encoder() -> ChannelSpec<f64> {
    ChannelSpec::new(5e-4, 0.0, core::f64::consts::PI * 0.1 / 4096.0).unwrap()
}

/// Runs `seconds` with seed `seed`, initial yaw error `yaw_error` (the filter told its yaw σ
/// is `yaw_sigma0`).
fn run(seed: u64, seconds: f64, cfg: Config, yaw_error: f64, yaw_sigma0: f64) -> Vec<Step> {
    let yaw0 = 0.7;
    let mut imu = LoadImu::<f64>::typical(Vector3::zeros(), seed);
    let mut noise = NoiseSource::new(seed ^ 0x5eed);
    let enc = encoder();
    let s = settings()
        .with_initial_sigma(0.05, yaw_sigma0, 0.005)
        .unwrap();
    let q0 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw0 + yaw_error) * tilt();
    let mut f = LoadAttitudeFilter::new(s, q0);
    let l = load();
    let n = (seconds / DT).round() as usize;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * DT;
        let tr = truth(t, yaw0);
        let off = cfg.dropout.is_some_and(|(a, b)| t >= a && t < b);
        imu.set_heading_available(!off);
        let o = imu.sample(t, &tr);
        let lines = cfg.lines.then(|| {
            let rot = tr.pose.attitude;
            let lengths: [f64; 3] = core::array::from_fn(|i| {
                let len = (exits()[i] - HOOK - rot * (l.attachments()[i] - l.hook())).norm();
                enc.apply(len, &mut noise)
            });
            let hook = HOOK + Vector3::from_fn(|_, _| HOOK_SIGMA * noise.normal());
            LineLengths {
                t,
                lengths,
                exits: exits(),
                hook,
            }
        });
        let input = LoadAttitudeInput {
            t,
            imu: o.imu.filter(|_| cfg.gyro),
            heading: o.heading.filter(|_| cfg.heading),
            lines,
        };
        let e = f.update(&input);
        // Compare at the filter's time (the gyro's stamp).
        let true_yaw = truth(e.t, yaw0).pose.yaw();
        out.push(Step {
            t,
            err: crate::sensors::imu::wrap_pi(e.yaw - true_yaw),
            sigma: e.yaw_sigma,
            flags: e.flags,
            est: e,
        });
    }
    out
}

/// The yaw's normalised estimation error squared over M = 16 seeded 12 s runs, at the 9
/// instants t = 4, 5, …, 12 s: the average over the runs of `e²/σ²` (1 degree of freedom, so
/// M times it is χ²(16) for a consistent filter) lies within the two-sided 99 % interval
/// `[χ²₀.₀₀₅(16), χ²₀.₉₉₅(16)]/16 = [0.32, 2.14]` at at least 8 of the 9 instants (expected
/// 9; the instants are correlated), and the average over all 144 values within [0.5, 1.6].
#[test]
fn yaw_nees_within_chi_square_bounds() {
    let m = 16;
    let instants: Vec<usize> = (4..=12).map(|s| s * 100 - 1).collect();
    let mut anees = vec![0.0; instants.len()];
    for seed in 0..m {
        let steps = run(seed, 12.0, FULL, 0.0, 0.01);
        for (j, &k) in instants.iter().enumerate() {
            let s = &steps[k];
            anees[j] += s.err * s.err / (s.sigma * s.sigma) / m as f64;
        }
    }
    let inside = anees.iter().filter(|a| (0.32..=2.14).contains(*a)).count();
    let mean = anees.iter().sum::<f64>() / anees.len() as f64;
    assert!(inside >= 8, "ANEES {anees:?}");
    assert!((0.5..=1.6).contains(&mean), "mean ANEES {mean}");
}

/// From a yaw 40° wrong (told σ = 60°), the estimate is within 0.5° of the truth and within
/// 3σ from 2 s on, with the heading reference; and with the encoders alone (no IMU) within
/// 1° from 2 s on.
#[test]
fn converges_from_a_wrong_yaw() {
    let wrong = 40f64.to_radians();
    for (cfg, tol) in [
        (FULL, 0.5),
        (
            Config {
                gyro: false,
                heading: false,
                ..FULL
            },
            1.0,
        ),
    ] {
        let steps = run(7, 6.0, cfg, wrong, 60f64.to_radians());
        for s in steps.iter().filter(|s| s.t >= 2.0) {
            assert!(
                s.err.abs().to_degrees() < tol,
                "t {} err {}°",
                s.t,
                s.err.to_degrees()
            );
            assert!(s.err.abs() < 3.0 * s.sigma + 1e-3, "t {}", s.t);
        }
    }
}

/// A 30 s heading dropout (t = 10…40 s), with the encoders and on the gyro alone: the
/// coasting flag is set within the 1 s timeout (plus the heading's 0.1 s latency) of the last
/// heading and cleared within 1.5 s of its return; nothing is non-finite; at every sample the
/// yaw error is within 3σ of the reported σ (plus 0.1 mrad) and below 0.5° (a 10 °/h-class
/// bias estimated before the dropout drifts a few hundredths of a degree in 30 s); on the gyro
/// alone σ grows by no more than the gyro's noise and the bias uncertainty allow:
/// σ(40 s)² ≤ 1.5 (σ(10 s)² + N_g² · 30 s + (σ_b · 30 s)²), σ_b the yaw-axis bias σ at the
/// dropout, the factor 1.5 for the tilt coupling.
#[test]
fn coasts_through_a_heading_dropout() {
    let drop = Some((10.0, 40.0));
    for lines in [true, false] {
        let cfg = Config {
            lines,
            dropout: drop,
            ..FULL
        };
        let steps = run(3, 45.0, cfg, 0.0, 0.01);
        for s in &steps {
            let e = &s.est;
            assert!(
                e.yaw.is_finite()
                    && e.yaw_sigma.is_finite()
                    && e.attitude.coords.iter().all(|x| x.is_finite())
            );
            if s.t > 11.2 && s.t < 40.0 {
                assert!(s.flags.coasting, "t {}", s.t);
            }
            if (2.0..9.9).contains(&s.t) || s.t > 41.5 {
                assert!(!s.flags.coasting, "t {}", s.t);
            }
            assert!(
                s.err.abs() < 3.0 * s.sigma + 1e-4,
                "lines {lines} t {}",
                s.t
            );
            assert!(
                s.err.abs().to_degrees() < 0.5,
                "lines {lines} t {} err {}",
                s.t,
                s.err.to_degrees()
            );
        }
        if !lines {
            let at = |t: f64| &steps[(t / DT).round() as usize];
            let s10 = at(10.0).sigma;
            let bias_sigma = at(10.0).est.gyro_bias_sigma.z;
            let gyro_var = settings().gyro_density.powi(2) * 30.0;
            let bound = (s10 * s10 + gyro_var + (bias_sigma * 30.0).powi(2)) * 1.5;
            assert!(at(39.9).sigma.powi(2) <= bound, "σ {}", at(39.9).sigma);
        }
    }
}

/// Offset attachment points make the yaw observable from the lengths: the synthetic
/// geometry's yaw column `∂L/∂ψ` is the lever arm across each line (line 1 runs along its
/// arm: none); the Jacobian has full rank. With every attachment at the hook it is zero.
#[test]
fn line_jacobian_sees_the_yaw_through_offsets() {
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.0);
    let (j, dyaw) = line_length_jacobian(&load(), &q, &HOOK, &exits()).unwrap();
    assert!(dyaw[0].abs() < 1e-12, "{dyaw}");
    assert!(dyaw[1].abs() > 0.5 && dyaw[2].abs() > 0.5, "{dyaw}");
    let sv = j.singular_values();
    assert!(sv.min() > 1e-3, "{sv}");
    // Numerically: a small yaw changes the lengths as the column says.
    let l = load();
    let len = |q: &UnitQuaternion<f64>, i: usize| {
        (exits()[i] - HOOK - q * (l.attachments()[i] - l.hook())).norm()
    };
    let h = 1e-6;
    let qh = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), h) * q;
    for i in 0..3 {
        assert!(((len(&qh, i) - len(&q, i)) / h - dyaw[i]).abs() < 1e-5);
    }
    let centred = RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).unwrap(),
    );
    let (j0, d0) = line_length_jacobian(&centred, &q, &HOOK, &exits()).unwrap();
    assert_eq!((j0.norm(), d0.norm()), (0.0, 0.0));
}

/// A caller faster than the IMU (200 Hz calls, a gyro reading at every other one) gets, bit
/// for bit, the estimates of a caller at the IMU's rate: a call without a new reading while
/// the gyro is alive changes nothing (both fed from the IMU's first output on).
#[test]
fn calls_between_gyro_samples_change_nothing() {
    let yaw0 = 0.7;
    let mut imu = LoadImu::<f64>::typical(Vector3::zeros(), 4);
    let s = settings().with_initial_sigma(0.05, 0.01, 0.005).unwrap();
    let q0 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw0) * tilt();
    let (mut fast, mut slow) = (
        LoadAttitudeFilter::new(s, q0),
        LoadAttitudeFilter::new(s, q0),
    );
    let (mut compared, mut started) = (0, false);
    for k in 0..600 {
        let t = k as f64 * DT / 2.0;
        let o = imu.sample(t, &truth(t, yaw0));
        started |= o.imu.is_some();
        if !started {
            continue;
        }
        let input = LoadAttitudeInput {
            t,
            imu: o.imu,
            heading: o.heading,
            lines: None,
        };
        let e = fast.update(&input);
        if k % 2 == 0 {
            assert_eq!(e, slow.update(&input), "t {t}");
            compared += usize::from(o.imu.is_some());
        } else {
            assert!(o.imu.is_none() && o.heading.is_none());
            assert!(!e.flags.rejected && !e.flags.gyro, "t {t}");
        }
    }
    assert_eq!(compared, 299); // 3 s at 100 Hz, one sample late
}

/// Degenerate geometry is rejected and flagged, the state unchanged: an exit at its
/// attachment point (a line of zero length), lines of non-positive length, a heading and an
/// IMU reading flagged invalid.
#[test]
fn degenerate_readings_are_rejected_and_flagged() {
    let mut f = LoadAttitudeFilter::new(settings(), tilt());
    let l = load();
    let at_attachment = HOOK - tilt() * l.hook() + tilt() * l.attachments()[0];
    let before = f.estimate();
    for (lengths, exit0) in [
        ([1.0; 3], at_attachment),
        ([0.0, 1.0, 1.0], exits()[0]),
        ([-1.0; 3], exits()[0]),
    ] {
        let e = f.update(&LoadAttitudeInput {
            t: 0.0,
            imu: None,
            heading: Some(HeadingReading {
                t: 0.0,
                yaw: 0.1,
                valid: false,
            }),
            lines: Some(LineLengths {
                t: 0.0,
                lengths,
                exits: [exit0, exits()[1], exits()[2]],
                hook: HOOK,
            }),
        });
        assert!(e.flags.rejected && !e.flags.lines && !e.flags.heading);
        assert_eq!(
            (e.attitude, e.gyro_bias),
            (before.attitude, before.gyro_bias)
        );
    }
    let bad = ImuReading {
        t: 0.01,
        angular_rate: Vector3::zeros(),
        specific_force: Vector3::z() * 9.8,
        valid: false,
    };
    let e = f.update(&LoadAttitudeInput {
        t: 0.01,
        imu: Some(bad),
        heading: None,
        lines: None,
    });
    assert!(e.flags.rejected && !e.flags.gyro);
}

/// The filter in `f32`: the synthetic yawing load with the heading converges to its yaw
/// within 0.5° and stays finite (the sensors in `f32` too).
#[test]
fn runs_in_f32() {
    let l32 = RigidLoad::new(
        Payload::<f32>::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).unwrap(),
    );
    let mut imu = LoadImu::<f32>::typical(Vector3::zeros(), 2);
    let s = LoadAttitudeSettings::new(&l32, imu.spec(), 100.0, [5e-4; 3]).unwrap();
    let mut f = LoadAttitudeFilter::new(s, UnitQuaternion::identity());
    let mut e = f.estimate();
    for k in 0..300 {
        let t = k as f32 * 0.01;
        let tr = truth(f64::from(t), 0.7);
        let p = &tr.pose;
        let q = p.attitude.cast::<f32>();
        let truth32 = LoadTruth {
            t,
            pose: Pose {
                position: p.position.cast(),
                velocity: p.velocity.cast(),
                attitude: q,
                angular_velocity: p.angular_velocity.cast(),
            },
            angular_acceleration: tr.angular_acceleration.cast(),
            acceleration: tr.acceleration.cast(),
            gravity: 9.8,
        };
        let o = imu.sample(t, &truth32);
        e = f.update(&LoadAttitudeInput {
            t,
            imu: o.imu,
            heading: o.heading,
            lines: None,
        });
        assert!(e.yaw.is_finite() && e.yaw_sigma.is_finite());
    }
    let true_yaw = truth(f64::from(e.t), 0.7).pose.yaw();
    assert!(
        (f64::from(e.yaw) - true_yaw).abs().to_degrees() < 0.5,
        "{}",
        e.yaw
    );
}

fn arb_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(0.0),
        -1e6..1e6_f64,
        -10.0..10.0_f64,
    ]
}

fn arb_vec() -> impl Strategy<Value = Vector3<f64>> {
    (arb_value(), arb_value(), arb_value()).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn arb_input() -> impl Strategy<Value = LoadAttitudeInput<f64>> {
    (
        arb_value(),
        proptest::option::of((arb_value(), arb_vec(), arb_vec(), any::<bool>())),
        proptest::option::of((arb_value(), arb_value(), any::<bool>())),
        proptest::option::of((arb_value(), arb_vec(), arb_vec(), arb_vec())),
    )
        .prop_map(|(t, imu, hd, lines)| LoadAttitudeInput {
            t,
            imu: imu.map(|(t, w, f, valid)| ImuReading {
                t,
                angular_rate: w,
                specific_force: f,
                valid,
            }),
            heading: hd.map(|(t, yaw, valid)| HeadingReading { t, yaw, valid }),
            lines: lines.map(|(t, l, e, h)| LineLengths {
                t,
                lengths: [l.x, l.y, l.z],
                exits: [e, e * 0.5, -e],
                hook: h,
            }),
        })
}

fn all_finite(e: &LoadAttitudeEstimate<f64>) -> bool {
    e.attitude.coords.iter().all(|x| x.is_finite())
        && e.yaw.is_finite()
        && e.yaw_unwrapped.is_finite()
        && e.yaw_sigma.is_finite()
        && e.attitude_sigma.iter().all(|x| x.is_finite())
        && e.angular_velocity.iter().all(|x| x.is_finite())
        && e.gyro_bias.iter().all(|x| x.is_finite())
        && e.t.is_finite()
        && e.position.is_none_or(|r| r.iter().all(|x| x.is_finite()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    /// Arbitrary readings (NaN, ±inf, huge, missing, flagged, out of order) never give a
    /// non-finite estimate; interleaved with good readings the filter keeps working.
    #[test]
    fn arbitrary_readings_never_give_nan(inputs in proptest::collection::vec(arb_input(), 1..40)) {
        let mut f = LoadAttitudeFilter::new(settings(), tilt());
        for (k, input) in inputs.iter().enumerate() {
            let e = f.update(input);
            prop_assert!(all_finite(&e), "{e:?} after {input:?}");
            let t = 100.0 + k as f64 * DT;
            let good = LoadAttitudeInput {
                t,
                imu: Some(ImuReading { t, angular_rate: Vector3::zeros(),
                    specific_force: tilt().inverse() * Vector3::new(0.0, 0.0, 9.8), valid: true }),
                heading: None,
                lines: None,
            };
            let e = f.update(&good);
            prop_assert!(all_finite(&e), "{e:?}");
        }
    }
}

/// Re-acquisition: a heading 0.2 rad off the estimate fails its gate. While the filter still
/// has a recent heading (within the 1 s timeout) it is rejected and the yaw kept; once the filter
/// coasts (2 s on the gyro alone) the same reading turns the yaw onto it (within 1 mrad), is
/// fused, says so, and the filter no longer coasts. The truth is still (a perfect IMU).
#[test]
fn a_heading_off_the_gate_is_reacquired_only_while_coasting() {
    let l = load();
    let spec = LoadImuSpec::perfect();
    let s = LoadAttitudeSettings::new(&l, &spec, 100.0, [5e-4; 3]).unwrap();
    let imu = |t: f64| ImuReading {
        t,
        angular_rate: Vector3::zeros(),
        specific_force: Vector3::new(0.0, 0.0, 9.8),
        valid: true,
    };
    let heading = |t: f64, yaw: f64| HeadingReading {
        t,
        yaw,
        valid: true,
    };
    let settle = || {
        let mut f = LoadAttitudeFilter::new(s, UnitQuaternion::identity());
        for k in 0..50 {
            let t = f64::from(k) * DT;
            f.update(&LoadAttitudeInput {
                t,
                imu: Some(imu(t)),
                heading: Some(heading(t, 0.3)),
                lines: None,
            });
        }
        f
    };
    // Within the timeout: rejected, the yaw kept.
    let mut f = settle();
    let t = 0.6;
    let e = f.update(&LoadAttitudeInput {
        t,
        imu: Some(imu(t)),
        heading: Some(heading(t, 0.5)),
        lines: None,
    });
    assert!(
        e.flags.rejected && !e.flags.heading && !e.flags.reacquired,
        "{:?}",
        e.flags
    );
    assert!((e.yaw - 0.3).abs() < 1e-3, "{}", e.yaw);
    // Coasting: re-acquired.
    let mut f = settle();
    let mut e = f.estimate();
    for k in 50..250 {
        let t = f64::from(k) * DT;
        e = f.update(&LoadAttitudeInput {
            t,
            imu: Some(imu(t)),
            heading: None,
            lines: None,
        });
    }
    assert!(e.flags.coasting);
    let t = 2.5;
    let e = f.update(&LoadAttitudeInput {
        t,
        imu: Some(imu(t)),
        heading: Some(heading(t, 0.5)),
        lines: None,
    });
    assert!(
        e.flags.reacquired && e.flags.heading && !e.flags.coasting,
        "{:?}",
        e.flags
    );
    assert!((e.yaw - 0.5).abs() < 1e-3, "{}", e.yaw);
    assert!(e.attitude.coords.iter().all(|x| x.is_finite()) && e.yaw_sigma.is_finite());
}
