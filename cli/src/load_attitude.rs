//! `ttas load-attitude`: how well a rigid load's yaw is known, with the load IMU and without it
//! (`docs/sensing.md`, "The load's attitude").
//!
//! A slender 2 m, 25 kg load (a 2 × 0.2 × 0.2 m box, its hook 0.1 m above the centre of mass,
//! tagline 1 at one end, taglines 2 and 3 at the other, 0.1 m either side) on the paper's crane
//! (1.2 m of hoist rope) in the paper's Condition 1, the taglines held at constant tensions
//! `[20, 15, 12]` N (RK4 at 1 ms on the rigid body's own equations). The typical sensor suite
//! (`SensorSuite::typical`) with the typical load IMU (`LoadImu::typical`, mounted on top of
//! the load, 0.5 m from the centre) samples it at 100 Hz; the filter
//! (`ttas::estimation::LoadAttitudeFilter`) starts 10° off in yaw (told σ = 20°) and runs with
//!
//! - IMU + heading + encoders,
//! - IMU without the heading reference (gyro, accelerometer, encoders),
//! - encoders alone (no IMU: the attitude a random walk between tagline updates),
//! - IMU + heading without the encoders,
//! - the first and the last with the heading reference out over 20–50 s,
//!
//! the tagline updates using the hook from the hoist encoder and the rope-angle sensor
//! (`H = D + l u(θ, ψ)`, σ_H = 1 cm: the sensor's 0.1° and its 40 ms latency at the hook's
//! speed) and the exits from the crane kinematics. It prints the yaw error (rms, worst, after
//! the first 10 s) and the filter's own σ, and along the run the line-length Jacobian's
//! sensitivity to yaw `‖∂L/∂ψ‖`, its singular values, and the yaw σ one sample of the three
//! lengths gives with the tilt known and with it unknown.
//!
//! Prints the table and the Jacobian's figures; `--csv FILE` writes the table (one row per
//! sensor set: rms, worst, mean σ, the share within 3σ, the outage's worst error and σ).
//!
//! ```sh
//! cargo run --release -p ttas-cli -- load-attitude                 # 60 s, seed 1
//! cargo run --release -p ttas-cli -- load-attitude --seconds 120 --seed 7 --csv yaw.csv
//! ```

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use ttas::crane::{Crane, CraneRig, CraneView};
use ttas::estimation::{
    line_length_jacobian, LineLengths, LoadAttitudeFilter, LoadAttitudeInput, LoadAttitudeSettings,
};
use ttas::frames::PointMotion;
use ttas::payload::Payload;
use ttas::sensors::{LoadImu, LoadTruth, Readings, SensorSuite, Truth};
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::swing::{
    payload_motion, HoistProfile, Inertia, PayloadModel, RigidBody, RigidLoad, RigidState,
    SwingState,
};

use std::path::PathBuf;

use crate::csv_out::{num, write_table};
use crate::error::CliError;

type Res<T> = Result<T, CliError>;

/// `ttas load-attitude`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "How well a rigid load's yaw is known: the load attitude filter with the load IMU, the tagline encoders, both, and a heading outage"
)]
pub struct Args {
    /// Run length [s] (the statistics start at 10 s; the outage rows need 50 s).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = seconds)]
    seconds: f64,
    /// Noise seed of the sensors (the load IMU's is this + 1000).
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// Write the table as CSV here.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// A run length of 12 s to a day.
fn seconds(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (12.0..=86_400.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{x} is not in [12, 86400] s"))
    }
}

/// A library error of this study.
fn lib<E: Into<ttas::Error>>(e: E) -> CliError {
    CliError::Ttas(e.into())
}

const TENSIONS: [f64; 3] = [20.0, 15.0, 12.0];
const STEP: f64 = 1e-3;
const SAMPLE: f64 = 0.01;
const SETTLE: f64 = 10.0;

fn slender() -> Res<RigidLoad<f64>> {
    RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).map_err(lib)?,
    )
    .with_hook(Vector3::new(0.0, 0.0, 0.1))
    .map_err(lib)?
    .with_attachments([
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, -0.1, 0.0),
        Vector3::new(-1.0, 0.1, 0.0),
    ])
    .map_err(lib)
}

/// One sample of the truth and of the sensors.
struct Frame {
    t: f64,
    attitude: UnitQuaternion<f64>,
    hook: Vector3<f64>,
    view: CraneView<f64>,
    readings: Readings<f64>,
}

fn simulate(seconds: f64, seed: u64) -> Res<(RigidLoad<f64>, Vec<Frame>)> {
    let load = slender()?;
    let body = RigidBody::new(load, HoistProfile::constant(1.2).map_err(lib)?);
    let rig = CraneRig::new(Crane::paper());
    let ship = SineExcitation::paper_condition(1).map_err(lib)?;
    let mut y = body.state_from_rope(
        0.0,
        &SwingState::new(0.05, -0.03, 0.0, 0.0),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    let imu = LoadImu::typical(Vector3::new(0.5, 0.0, 0.1), seed.wrapping_add(1000));
    let mut suite = SensorSuite::typical(seed).with_load_imu(Some(imu));
    let f = |t: f64, y: &RigidState<f64>| -> Res<RigidState<f64>> {
        let view = rig.view::<false>(&ship.ship_motion(t));
        let mut dy = RigidState::zeros();
        body.derivative(t, y, &view, &TENSIONS, &mut dy)
            .map_err(lib)?;
        Ok(dy)
    };
    let per_sample = (SAMPLE / STEP).round() as usize;
    let n = (seconds / SAMPLE).round() as usize;
    let mut frames = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * SAMPLE;
        let motion = ship.ship_motion(t);
        let view = rig.view::<false>(&motion);
        let lt = LoadTruth::from_rigid_body(&body, t, &y, &view, &TENSIONS).map_err(lib)?;
        let rot = lt.pose.attitude;
        let r = Vector3::new(y[0], y[1], y[2]);
        let hook = r + rot * load.hook();
        let lengths: [f64; 3] =
            core::array::from_fn(|i| (view.exits[i] - (r + rot * load.attachments()[i])).norm());
        let truth = Truth {
            t,
            ship: motion,
            swing: body.rope_of(&y),
            line_lengths: [hook.norm(), lengths[0], lengths[1], lengths[2]],
            line_rates: [0.0; 4],
            tensions: [25.0 * 9.8, TENSIONS[0], TENSIONS[1], TENSIONS[2]],
        };
        if let Some(readings) = suite.sample_with_load(t, &truth, Some(&lt)) {
            frames.push(Frame {
                t,
                attitude: rot,
                hook,
                view,
                readings,
            });
        }
        for j in 0..per_sample {
            let s = t + j as f64 * STEP;
            let k1 = f(s, &y)?;
            let k2 = f(s + STEP / 2.0, &(y + k1 * (STEP / 2.0)))?;
            let k3 = f(s + STEP / 2.0, &(y + k2 * (STEP / 2.0)))?;
            let k4 = f(s + STEP, &(y + k3 * STEP))?;
            y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (STEP / 6.0);
            RigidBody::normalise(&mut y);
        }
    }
    Ok((load, frames))
}

#[derive(Clone, Copy)]
struct Config {
    name: &'static str,
    imu: bool,
    heading: bool,
    lines: bool,
    /// The heading reference out over this window \[s\].
    dropout: Option<(f64, f64)>,
}

fn yaw(q: &UnitQuaternion<f64>) -> f64 {
    let x = q * Vector3::x();
    x.y.atan2(x.x)
}

fn wrap(x: f64) -> f64 {
    let pi = std::f64::consts::PI;
    (x + pi).rem_euclid(2.0 * pi) - pi
}

/// Yaw error statistics after the settling time.
struct Stats {
    /// rms, worst, mean σ \[°\].
    rms: f64,
    worst: f64,
    sigma: f64,
    /// Share of samples within 3σ.
    inside: f64,
    /// Worst error \[°\] and largest σ \[°\] within the dropout window.
    dropout: Option<(f64, f64)>,
}

#[allow(clippy::cast_precision_loss)] // sample counts
fn estimate(load: &RigidLoad<f64>, frames: &[Frame], cfg: Config) -> Res<Stats> {
    let imu_spec = LoadImu::<f64>::typical(Vector3::new(0.5, 0.0, 0.1), 0);
    let enc = SensorSuite::<f64>::typical(0).encoders().length_spec();
    let settings =
        LoadAttitudeSettings::new(load, imu_spec.spec(), 100.0, [enc.variance().sqrt(); 3])
            .and_then(|s| s.with_hook_sigma(0.01))
            .and_then(|s| s.with_dynamic_sigma(0.5))
            .and_then(|s| s.with_initial_sigma(0.1, 20f64.to_radians(), 0.01))
            .map_err(lib)?;
    let q0 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 10f64.to_radians())
        * frames[0].attitude;
    let mut filter = LoadAttitudeFilter::new(settings, q0);
    let (mut sum2, mut worst, mut sum_sigma, mut inside, mut n) = (0.0, 0.0_f64, 0.0, 0, 0);
    let mut window = None;
    for (k, fr) in frames.iter().enumerate() {
        let r = &fr.readings;
        let lines = match (cfg.lines, r.encoders, r.rope_angle) {
            (true, Some(e), Some(a)) if r.fresh.encoders => {
                let d = PointMotion::at_rest(Vector3::zeros());
                let hook = payload_motion(&d, [a.theta, a.psi, 0.0, 0.0], [e.lengths[0], 0.0, 0.0])
                    .position;
                Some(LineLengths {
                    t: e.t,
                    lengths: [e.lengths[1], e.lengths[2], e.lengths[3]],
                    exits: fr.view.exits,
                    hook,
                })
            }
            _ => None,
        };
        let input = LoadAttitudeInput {
            t: fr.t,
            imu: r.load_imu.filter(|_| cfg.imu && r.fresh.load_imu),
            heading: r.heading.filter(|h| {
                let out = cfg.dropout.is_some_and(|(a, b)| h.t >= a && h.t < b);
                cfg.heading && r.fresh.heading && !out
            }),
            lines,
        };
        let e = filter.update(&input);
        // The truth at the filter's time (the IMU's stamp, one sample late).
        let lag = ((fr.t - e.t) / SAMPLE).round() as usize;
        let truth = &frames[k.saturating_sub(lag)];
        let err = wrap(e.yaw - yaw(&truth.attitude)).to_degrees();
        if cfg.dropout.is_some_and(|(a, b)| fr.t >= a && fr.t < b) {
            let (w, s) = window.unwrap_or((0.0_f64, 0.0_f64));
            window = Some((w.max(err.abs()), s.max(e.yaw_sigma.to_degrees())));
        }
        if fr.t >= SETTLE {
            sum2 += err * err;
            worst = worst.max(err.abs());
            let sigma = e.yaw_sigma.to_degrees();
            sum_sigma += sigma;
            inside += usize::from(err.abs() <= 3.0 * sigma);
            n += 1;
        }
    }
    let n = n.max(1) as f64;
    Ok(Stats {
        rms: (sum2 / n).sqrt(),
        worst,
        sigma: sum_sigma / n,
        inside: inside as f64 / n,
        dropout: window,
    })
}

fn percentile(xs: &mut [f64], p: f64) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[((xs.len() - 1) as f64 * p).round() as usize]
}

/// Runs the load, the six filters and the Jacobian's figures; prints them.
pub fn run(args: Args) -> Res<()> {
    let (seconds, seed) = (args.seconds, args.seed);
    let (load, frames) = simulate(seconds, seed)?;
    let yaws: Vec<f64> = frames
        .iter()
        .map(|f| yaw(&f.attitude).to_degrees())
        .collect();
    let (lo, hi) = yaws
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(*y), b.max(*y))
        });
    println!(
        "slender 2 m load, Condition 1, {seconds} s, seed {seed}: true yaw in [{lo:.2}°, {hi:.2}°]"
    );
    println!();
    println!("| sensors | yaw error rms | worst | filter σ (mean) | within 3σ | in the dropout: worst error / largest σ |");
    println!("|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for cfg in [
        Config {
            name: "IMU + heading + encoders",
            imu: true,
            heading: true,
            lines: true,
            dropout: None,
        },
        Config {
            name: "IMU without heading + encoders",
            imu: true,
            heading: false,
            lines: true,
            dropout: None,
        },
        Config {
            name: "encoders alone",
            imu: false,
            heading: false,
            lines: true,
            dropout: None,
        },
        Config {
            name: "IMU + heading, no encoders",
            imu: true,
            heading: true,
            lines: false,
            dropout: None,
        },
        Config {
            name: "IMU + heading out over 20–50 s + encoders",
            imu: true,
            heading: true,
            lines: true,
            dropout: Some((20.0, 50.0)),
        },
        Config {
            name: "IMU + heading out over 20–50 s, no encoders (gyro coast)",
            imu: true,
            heading: true,
            lines: false,
            dropout: Some((20.0, 50.0)),
        },
    ] {
        let st = estimate(&load, &frames, cfg)?;
        let window = st
            .dropout
            .map_or("—".to_owned(), |(w, s)| format!("{w:.3}° / {s:.3}°"));
        println!(
            "| {} | {:.3}° | {:.3}° | {:.3}° | {:.1} % | {window} |",
            cfg.name,
            st.rms,
            st.worst,
            st.sigma,
            st.inside * 100.0
        );
        // No outage in the row (or none within the run): empty fields.
        let (w, s) = st
            .dropout
            .map_or((String::new(), String::new()), |(w, s)| (num(w), num(s)));
        rows.push([
            cfg.name.to_owned(),
            num(st.rms),
            num(st.worst),
            num(st.sigma),
            num(st.inside * 100.0),
            w,
            s,
        ]);
    }
    if let Some(path) = &args.csv {
        crate::error::create_parent(path)?;
        write_table(
            path,
            "sensors,yaw_rms_deg,yaw_worst_deg,sigma_mean_deg,within_3sigma_pct,outage_worst_deg,outage_max_sigma_deg",
            rows,
        )?;
    }
    // The line-length Jacobian along the run.
    let enc = SensorSuite::<f64>::typical(0).encoders().length_spec();
    let sl = enc.variance().sqrt();
    let (mut sens, mut smin, mut smax, mut known, mut unknown) =
        (vec![], vec![], vec![], vec![], vec![]);
    for fr in frames.iter().step_by(10) {
        let Some((j, dyaw)) = line_length_jacobian(&load, &fr.attitude, &fr.hook, &fr.view.exits)
        else {
            continue;
        };
        let sv = j.singular_values();
        sens.push(dyaw.norm());
        smin.push(sv.min());
        smax.push(sv.max());
        known.push((sl / dyaw.norm()).to_degrees());
        // Tilt unknown: the yaw direction (the inertial vertical in body axes) of (JᵀJ)⁻¹ σ².
        let zb = fr.attitude.inverse() * Vector3::z();
        let info: Matrix3<f64> = j.transpose() * j / (sl * sl);
        let var = info
            .try_inverse()
            .map_or(f64::INFINITY, |c| (zb.transpose() * c * zb)[(0, 0)]);
        unknown.push(var.sqrt().to_degrees());
    }
    println!();
    println!(
        "line-length Jacobian along the run (min / median / max), σ_L = {:.3} mm:",
        sl * 1e3
    );
    for (name, xs) in [
        ("‖∂L/∂ψ‖ [m/rad]", &mut sens),
        ("smallest singular value of ∂L/∂δθ [m/rad]", &mut smin),
        ("largest singular value [m/rad]", &mut smax),
        ("yaw σ from one sample, tilt known [°]", &mut known),
        ("yaw σ from one sample, tilt unknown [°]", &mut unknown),
    ] {
        let (a, b, c) = (
            percentile(xs, 0.0),
            percentile(xs, 0.5),
            percentile(xs, 1.0),
        );
        println!("  {name}: {a:.4} / {b:.4} / {c:.4}");
    }
    Ok(())
}
