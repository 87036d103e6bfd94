//! `ttas bias-estimation`: the tracking loop under sensor biases, without and with the estimator's online bias
//! estimation (`EstimatorSettings::with_bias_estimation`, `ttas::estimation::bias`): the
//! typical suite with, on top, an MRU attitude bias of 0.5° on both axes, encoder zero
//! offsets of ±5 mm on every line, the hoist encoder's alone, load-cell gain errors of ±5 %,
//! all of them at once, and the noise ×2 (on every sensor, and on each sensor alone).
//!
//! Cases as `ttas sensing-errors`: Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, 60 s from
//! rest measured over 30–60 s; 60 ms loop latency; seed 1146; estimator process noise 1e-5;
//! mass feedback on. Per sensor case and estimator: the worst over the nine cases (the
//! smallest of the θ, ψ and trajectory-extent reductions against the uncontrolled run), the
//! same with the θ and ψ amplitudes measured about their mean over the window ("about the
//! mean": the swing, without the static lean), and the largest static lean `|mean θ|`,
//! `|mean ψ|` \[°\] of the nine.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- bias-estimation [label filter, e.g. "MRU"] [process noise] [unfused]
//! ```

use ttas::control::{AllocationSettings, NoControl, TensionLaw};
use ttas::crane::Crane;
use ttas::estimation::observability::{Observability, ObservabilityModel, ObservabilityPoint};
use ttas::estimation::{BiasSettings, EstimatorSettings};
use ttas::metrics::{reduction_pct, AmplitudeMeter, SwingSummary};
use ttas::payload::Payload;
use ttas::sensors::{MruChannel, SensorSuite};
use ttas::ship::{ShipMotion, ShipMotionSource, SineExcitation, VesselMotion};
use ttas::simulation::{simulate, Sample, Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::sensed_cases::{
    cell_gain, encoder_offset, failed_as_cli, mru_bias, noise_times, regular_cases, run_observed,
    sensed, tracking, Error, EVERY_SENSOR, SEED,
};

/// One run's measures over `[from, end]`: the summary, the θ and ψ amplitudes about their
/// means, and the means \[rad\].
struct Measured {
    summary: SwingSummary<f64>,
    about_mean: [f64; 2],
    mean: [f64; 2],
}

fn run<S: ShipMotionSource<f64>>(
    model: &SwingModel<f64, S>,
    law: &mut dyn TensionLaw<f64>,
    config: &SimConfig<f64>,
    from: f64,
) -> Result<Measured, Error> {
    let mut record = Vec::new();
    let (summary, _) = run_observed(model, law, config, from, &mut |s| {
        record.push([s.swing[0], s.swing[1]]);
    })?;
    let n = record.len() as f64;
    let mean = [0, 1].map(|k| record.iter().map(|r| r[k]).sum::<f64>() / n);
    let about_mean = [0, 1].map(|k| {
        let mut a = AmplitudeMeter::new();
        for r in &record {
            a.push(r[k] - mean[k]);
        }
        a.amplitude().unwrap_or(f64::NAN)
    });
    Ok(Measured {
        summary,
        about_mean,
        mean,
    })
}

/// The sensor cases: a label and the suite.
fn suites() -> Result<Vec<(&'static str, SensorSuite<f64>)>, Error> {
    let typical = SensorSuite::<f64>::typical(SEED);
    let deg = core::f64::consts::PI / 180.0;
    let attitude = |s| mru_bias(s, &[MruChannel::AngleX, MruChannel::AngleY], 0.5 * deg);
    let all_lines = [0, 1, 2, 3];
    let all = cell_gain(encoder_offset(attitude(typical)?, &all_lines, 0.005)?, 0.05)?;
    // The noise ×2 on the sensors `on` = [MRU, encoders, load cells, rope angle].
    let noise_x2 = |on| noise_times(typical, 2.0, on);
    Ok(vec![
        ("typical", typical),
        ("noise x2", noise_x2(EVERY_SENSOR)?),
        ("noise x2 MRU only", noise_x2([true, false, false, false])?),
        (
            "noise x2 encoders only",
            noise_x2([false, true, false, false])?,
        ),
        (
            "noise x2 cells only",
            noise_x2([false, false, true, false])?,
        ),
        ("noise x2 rope only", noise_x2([false, false, false, true])?),
        ("MRU bias 0.5° x,y", attitude(typical)?),
        (
            "encoders -5 mm",
            encoder_offset(typical, &all_lines, -0.005)?,
        ),
        (
            "encoders +5 mm",
            encoder_offset(typical, &all_lines, 0.005)?,
        ),
        ("hoist enc -5 mm", encoder_offset(typical, &[0], -0.005)?),
        ("hoist enc +5 mm", encoder_offset(typical, &[0], 0.005)?),
        ("load cells +5 %", cell_gain(typical, 0.05)?),
        ("load cells -5 %", cell_gain(typical, -0.05)?),
        ("all biases at once", all),
        ("all, no rope angle", all.without_rope_angle()),
    ])
}

/// The observability measures along a run of the tracking law under perfect sensing (l = 1.2
/// m, 60 s, every output sample), with and without the rope-angle sensor: the typical suite's
/// figures (encoders 0.5 mm with their quantisation, rope angle 0.1°), unmodelled
/// acceleration density 1e-5 rad²/s³ × l².
fn observability<S: ShipMotionSource<f64>>(label: &str, ship: S) -> Result<(), Error> {
    let payload = Payload::<f64>::paper();
    let l = 1.2;
    let model = SwingModel::new(Crane::paper(), payload, HoistProfile::constant(l)?, ship);
    let suite = SensorSuite::<f64>::typical(SEED);
    let sigma = suite.encoders().line_specs().map(|c| c.variance().sqrt());
    let ra = suite
        .rope_angle()
        .map(|r| r.axis_specs()[0].variance().sqrt());
    let mut obs = [ra, None].map(|ra| {
        ObservabilityModel::new(payload.mass(), payload.gravity(), sigma, ra, 1e-5 * l * l)
            .map(Observability::new)
    });
    let mut law = tracking(AllocationSettings::paper())?;
    let mut failed = None;
    simulate(
        &model,
        &mut law,
        SwingState::zeros(),
        &SimConfig::paper(60.0)?,
        &mut |s: &Sample<f64>| match model.evaluate(s.t, &s.swing, &s.tensions) {
            Ok(out) => {
                let p = ObservabilityPoint::from_output(s.t, &out);
                for o in obs.iter_mut().flatten() {
                    if let Err(e) = o.push(&p) {
                        failed = Some(e.to_string());
                    }
                }
            }
            Err(e) => failed = Some(e.to_string()),
        },
    )?;
    if let Some(e) = failed {
        return Err(e.into());
    }
    for (o, with) in obs.iter().zip(["rope angle", "no rope angle"]) {
        let r = o
            .as_ref()
            .map_err(|e| e.to_string())?
            .report()
            .ok_or("no samples")?;
        let p = r.posterior_sigma;
        println!(
            "{label:10} {with:13} | {:2}/18 | {:6.3} {:6.3} {:6.3} | {:5.2} {:5.2} {:5.2} {:5.2} | {:5.2} {:5.2} {:5.2} {:5.2} | {:5.2} | {:.1e} {:.1e}",
            r.rank,
            p[6].to_degrees(),
            p[7].to_degrees(),
            p[8].to_degrees(),
            p[9] * 1e3,
            p[10] * 1e3,
            p[11] * 1e3,
            p[12] * 1e3,
            p[13] * 100.0,
            p[14] * 100.0,
            p[15] * 100.0,
            p[16] * 100.0,
            p[17],
            r.eigenvalues[0],
            r.eigenvalues[1],
        );
    }
    Ok(())
}

/// `ttas bias-estimation`: the command line (the arguments as the module docs give them).
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "The tracking loop under sensor biases with and without the estimator's online bias estimation; the observability table"
)]
pub struct Args {
    /// The study's arguments ([observability | CASE] [PROCESS_NOISE] [unfused]: as the module docs).
    #[arg(value_name = "ARG", allow_negative_numbers = true)]
    args: Vec<String>,
}

/// Runs the study and prints its tables.
pub fn main(a: Args) -> Result<(), crate::error::CliError> {
    failed_as_cli(study(&a.args))
}

fn study(args: &[String]) -> Result<(), Error> {
    // "observability" (or no argument): the observability table first.
    let only = args.first().cloned().unwrap_or_default();
    if only.is_empty() || only == "observability" {
        println!("posterior σ after 60 s (priors: MRU 1°, encoders 10 mm, gains 10 %, mass 10 kg)");
        println!(
            "run        sensors       | rank  | MRU roll pitch yaw ° | enc l  L1    L2    L3 mm | gain F_R T1 T2 T3 % | mass kg | λ1 λ2"
        );
        observability("at rest", ShipMotion::at_rest())?;
        for c in 1..=3 {
            observability(&format!("C{c}"), SineExcitation::paper_condition(c)?)?;
        }
        observability(
            "irregular",
            VesselMotion::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED)?,
        )?;
        if only == "observability" {
            return Ok(());
        }
    }
    // An optional second argument: the estimator's process noise (default the study's 1e-5).
    let q = args.get(1).map_or(Ok(1e-5), |a| a.parse::<f64>())?;
    // An optional third argument "unfused": the rope-angle sensor's readings not fused.
    let fuse = args.get(2).is_none_or(|a| a != "unfused");
    let plain = EstimatorSettings::paper()
        .with_process_noise(q)?
        .with_rope_angle(fuse);
    let with_bias = plain.with_bias_estimation(Some(BiasSettings::typical()));
    let mut cases = Vec::new();
    for (name, model) in regular_cases()? {
        let none = run(&model, &mut NoControl, &SimConfig::paper(60.0)?, 30.0)?;
        cases.push((name, model, none));
    }
    println!("60 ms, seed {SEED}, 9 regular cases; worst % (case) of θ, ψ, extent reductions");
    println!(
        "sensors              | estimator | worst %  (case)     | about the mean (case) | lean θ° ψ°"
    );
    // An optional argument keeps the sensor cases whose label contains it.
    for (label, suite) in suites()? {
        if !label.contains(only.as_str()) {
            continue;
        }
        for (name, settings) in [("plain", plain), ("bias est.", with_bias)] {
            let sensed = sensed(60.0, Sensing::perfect().with_suite(suite, settings), 0.06)?;
            let mut worst = (f64::INFINITY, String::new());
            let mut worst_mean = (f64::INFINITY, String::new());
            let mut lean = [0.0_f64; 2];
            for (case, model, none) in &cases {
                let mut law = tracking(AllocationSettings::paper())?;
                let m = run(model, &mut law, &sensed, 30.0)?;
                let red = m.summary.reduction_from(&none.summary);
                let w = red.theta_amplitude.min(red.psi_amplitude).min(red.extent);
                if w < worst.0 {
                    worst = (w, case.clone());
                }
                let wm = reduction_pct(m.about_mean[0], none.about_mean[0])
                    .min(reduction_pct(m.about_mean[1], none.about_mean[1]))
                    .min(red.extent);
                if wm < worst_mean.0 {
                    worst_mean = (wm, case.clone());
                }
                for (l, mean) in lean.iter_mut().zip(m.mean) {
                    *l = l.max(mean.abs().to_degrees());
                }
            }
            println!(
                "{label:22} | {name:9} | {:6.1}  ({:10}) | {:6.1}  ({:10})  | {:.3} {:.3}",
                worst.0, worst.1, worst_mean.0, worst_mean.1, lean[0], lean[1]
            );
        }
    }
    Ok(())
}
