//! The tracking loop under per-channel sensor errors: `SensorSuite::typical` with, on top, one
//! error at a time as a data sheet or an installation gives it — an MRU attitude bias of 0.5°
//! (both axes, or one), a winch-encoder zero offset of ±5 mm (every line, or the hoist's
//! alone), a load-cell gain error of ±5 % (every cell), the noise ×2 and ×5, a 1° MRU yaw
//! misalignment — and the suite with one noise stream per channel.
//!
//! Cases: Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, 60 s from rest measured over 30–60 s (the
//! study's regular cases); 60 ms loop latency; sensor seed 1146; estimator process noise 1e-5
//! (the study's); mass feedback on; Table 1 payload. Per sensor case: the reductions of θ and ψ
//! amplitude and of the trajectory's extent against the uncontrolled run, as the mean over the
//! nine cases and the worst case (the smallest of the three in any case), and the smallest
//! hoist tension against 0.3 m g.
//!
//! ```sh
//! cargo run --release --example sensing_errors
//! ```

use ttas::control::{AllocationSettings, NoControl, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::metrics::SwingSummary;
use ttas::payload::Payload;
use ttas::sensors::{ChannelSpec, MruChannel, SensorSuite};
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{measure, Centre, Sample, Sensing, SimConfig, SimReport, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

type Error = Box<dyn std::error::Error>;

const SEED: u64 = 1146;

/// One run: its measures over `[from, duration]` and its report.
fn run<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
    from: f64,
) -> Result<(SwingSummary<f64>, SimReport<f64>), Error> {
    let m = measure(
        model,
        law,
        SwingState::zeros(),
        config,
        Window::from_sample(from, config),
        &mut |_: &Sample<f64>| {},
    )?;
    Ok((m.summary(Centre::Zero).ok_or("no samples")?, m.report))
}

/// The sensor cases: a label and the suite.
fn suites() -> Result<Vec<(&'static str, SensorSuite<f64>)>, Error> {
    let typical = SensorSuite::<f64>::typical(SEED);
    let deg = core::f64::consts::PI / 180.0;
    let mru_bias = |axes: &[MruChannel]| -> Result<SensorSuite<f64>, Error> {
        let mut mru = *typical.mru();
        for &a in axes {
            mru = mru.with_channel(a, mru.channel_specs()[a as usize].with_bias(0.5 * deg)?);
        }
        Ok(typical.with_mru(mru))
    };
    let enc = |lines: &[usize], offset: f64| -> Result<SensorSuite<f64>, Error> {
        let mut e = *typical.encoders();
        for &l in lines {
            e = e.with_line_length(l, e.line_specs()[l].with_bias(offset)?)?;
        }
        Ok(typical.with_encoders(e))
    };
    let gain = |g: f64| -> Result<SensorSuite<f64>, Error> {
        let mut c = *typical.load_cells();
        for k in 0..4 {
            c = c.with_cell(k, c.cell_specs()[k].with_scale(g)?)?;
        }
        Ok(typical.with_load_cells(c))
    };
    let noise = |f: f64| -> Result<SensorSuite<f64>, Error> {
        let scale = |c: ChannelSpec<f64>| c.with_noise_factor(f);
        let mut m = *typical.mru();
        for (k, a) in [
            MruChannel::AngleX,
            MruChannel::AngleY,
            MruChannel::RateX,
            MruChannel::RateY,
            MruChannel::AccelerationX,
            MruChannel::AccelerationY,
            MruChannel::AccelerationZ,
        ]
        .into_iter()
        .enumerate()
        {
            m = m.with_channel(a, scale(m.channel_specs()[k])?);
        }
        let mut e = *typical.encoders();
        for l in 0..4 {
            e = e.with_line_length(l, scale(e.line_specs()[l])?)?;
            if let Some(s) = e.speed_spec() {
                e = e.with_line_speed(l, scale(s)?)?;
            }
        }
        let mut c = *typical.load_cells();
        for k in 0..4 {
            c = c.with_cell(k, scale(c.cell_specs()[k])?)?;
        }
        let mut r = *typical.rope_angle().ok_or("rope angle")?;
        for k in 0..2 {
            r = r.with_axis(k, scale(r.axis_specs()[k])?)?;
        }
        Ok(typical
            .with_mru(m)
            .with_encoders(e)
            .with_load_cells(c)
            .with_rope_angle(Some(r)))
    };
    let yaw = typical.with_mru(
        typical
            .mru()
            .with_misalignment(nalgebra::Vector3::new(0.0, 0.0, deg))?,
    );
    Ok(vec![
        ("typical", typical),
        ("per-channel streams", typical.with_channel_streams()),
        ("noise x2", noise(2.0)?),
        ("noise x5", noise(5.0)?),
        (
            "MRU bias 0.5° x,y",
            mru_bias(&[MruChannel::AngleX, MruChannel::AngleY])?,
        ),
        ("MRU bias 0.5° x", mru_bias(&[MruChannel::AngleX])?),
        ("MRU bias 0.5° y", mru_bias(&[MruChannel::AngleY])?),
        ("MRU yaw 1°", yaw),
        ("encoders -5 mm", enc(&[0, 1, 2, 3], -0.005)?),
        ("encoders +5 mm", enc(&[0, 1, 2, 3], 0.005)?),
        ("hoist enc -5 mm", enc(&[0], -0.005)?),
        ("hoist enc +5 mm", enc(&[0], 0.005)?),
        ("load cells +5 %", gain(0.05)?),
        ("load cells -5 %", gain(-0.05)?),
    ])
}

fn main() -> Result<(), Error> {
    let payload = Payload::<f64>::paper();
    let floor = 0.3 * payload.mass() * payload.gravity();
    let estimator = EstimatorSettings::paper().with_process_noise(1e-5)?;
    let gains = TrackingGains::default_for(0.1, 0.02)?;
    let mut cases = Vec::new();
    for condition in 1..=3 {
        for l in [0.6, 1.2, 1.8] {
            let model = SwingModel::new(
                Crane::paper(),
                payload,
                HoistProfile::constant(l)?,
                SineExcitation::paper_condition(condition)?,
            );
            let (none, _) = run(&model, &mut NoControl, &SimConfig::paper(60.0)?, 30.0)?;
            cases.push((format!("C{condition} l={l:.1}"), model, none));
        }
    }
    println!("60 ms, seed {SEED}, 9 regular cases; 0.3 m g = {floor:.1} N");
    println!("sensors              | mean θ %  ψ %  traj % | worst %  (case)       | min F_R N");
    for (label, suite) in suites()? {
        let sensed = SimConfig::paper(60.0)?
            .with_sensing(Sensing::perfect().with_suite(suite, estimator))
            .with_loop_latency(0.06)?;
        let (mut sum, mut worst, mut worst_case, mut min_fr) =
            ([0.0; 3], f64::INFINITY, String::new(), f64::INFINITY);
        for (name, model, none) in &cases {
            let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
            let (s, r) = run(model, &mut law, &sensed, 30.0)?;
            let red = s.reduction_from(none);
            let r3 = [red.theta_amplitude, red.psi_amplitude, red.extent];
            for (a, b) in sum.iter_mut().zip(r3) {
                *a += b / cases.len() as f64;
            }
            let m = r3.into_iter().fold(f64::INFINITY, f64::min);
            if m < worst {
                worst = m;
                worst_case = name.clone();
            }
            min_fr = min_fr.min(r.min_hoist_tension);
        }
        println!(
            "{label:20} | {:6.1} {:5.1} {:6.1} | {worst:6.1}  ({worst_case:10}) | {min_fr:7.1}{}",
            sum[0],
            sum[1],
            sum[2],
            if min_fr < floor { " below 0.3 m g" } else { "" }
        );
    }
    Ok(())
}
