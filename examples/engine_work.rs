//! One run of each loop the engine's work is measured on, chosen by the first argument, for an
//! instruction count under callgrind (`docs/benchmarks.md`, "The general driver against the raw
//! path"): 60 s of Condition 1 from θ = 0.05, ψ = 0.03 rad.
//!
//! - `raw`: the damper law `clamp(30 + 200·L̇_i, 5, 150)` inside the right-hand side
//!   ([`ttas::simulation::ContinuousLaw`]) under the bare driver (`ttas::ode::integrate`, RK4
//!   1 ms, no events, no samples);
//! - `engine`: the same problem through the one engine (`simulate` with ideal actuators and the
//!   law continuous, RK4 1 ms): its events, samples and report on top;
//! - `tracking`, `sensed`: the tracking law sampled at 50 Hz with winches under Dormand–Prince
//!   (the study's loop), with perfect sensing or the typical suite and 60 ms.
//!
//! ```sh
//! cargo build --profile bench --example engine_work
//! valgrind --tool=callgrind target/release/examples/engine_work raw
//! valgrind --tool=callgrind target/release/examples/engine_work engine
//! ```
//!
//! Without an argument it runs `raw` and `engine` and checks that they agree (to 1e-12 rad:
//! the same arithmetic in a different order of the law's evaluation).

use ttas::control::{AllocationSettings, LineDamper, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::ode::{integrate, ExplicitRk, Options};
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::SineExcitation;
use ttas::simulation::{
    simulate, Actuators, ContinuousLaw, Integrator, LawEvaluation, Sample, Sensing, SimConfig,
};
use ttas::statics::TensionBounds;
use ttas::swing::{HoistProfile, SwingModel, SwingState};

type Model = SwingModel<f64, SineExcitation<f64>>;

fn damper() -> Result<LineDamper<f64>, Box<dyn std::error::Error>> {
    Ok(LineDamper::new(
        30.0,
        200.0,
        TensionBounds::uniform(5.0, 150.0, 0.0)?,
    )?)
}

fn raw(m: &Model) -> Result<SwingState<f64>, Box<dyn std::error::Error>> {
    let law = damper()?;
    let sys = ContinuousLaw::new(m, &law)?;
    let mut y = SwingState::new(0.05, 0.03, 0.0, 0.0);
    let mut s = ExplicitRk::<f64, 4, 4>::rk4(1e-3)?;
    integrate(
        &mut s,
        &sys,
        0.0,
        &mut y,
        60.0,
        &Options::new(),
        &mut (),
        &(),
    )?;
    Ok(y)
}

fn engine(m: &Model) -> Result<SwingState<f64>, Box<dyn std::error::Error>> {
    let mut law = damper()?;
    let cfg = SimConfig::paper(60.0)?
        .with_integrator(Integrator::Rk4 { step: 1e-3 })?
        .with_actuators(Actuators::Ideal)
        .with_law_evaluation(LawEvaluation::Continuous);
    let mut last = SwingState::zeros();
    simulate(
        m,
        &mut law,
        SwingState::new(0.05, 0.03, 0.0, 0.0),
        &cfg,
        &mut |s: &Sample<f64>| {
            last = s.swing;
        },
    )?;
    Ok(last)
}

fn tracking(m: &Model, sensed: bool) -> Result<u64, Box<dyn std::error::Error>> {
    let gains = TrackingGains::default_for(0.1, 0.02)?;
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02)?;
    let mut cfg = SimConfig::paper(60.0)?;
    if sensed {
        cfg = cfg
            .with_sensing(
                Sensing::perfect()
                    .with_suite(SensorSuite::typical(1146), EstimatorSettings::paper()),
            )
            .with_loop_latency(0.06)?;
    }
    let r = simulate(
        m,
        &mut law,
        SwingState::new(0.087, 0.052, 0.0, 0.0),
        &cfg,
        &mut |_: &Sample<f64>| {},
    )?;
    Ok(r.stats.n_eval)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let m = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2)?,
        SineExcitation::paper_condition(1)?,
    );
    match std::env::args().nth(1).as_deref() {
        Some("raw") => println!("raw: {:?}", raw(&m)?.as_slice()),
        Some("engine") => println!("engine: {:?}", engine(&m)?.as_slice()),
        Some("tracking") => println!("tracking: {} right-hand sides", tracking(&m, false)?),
        Some("sensed") => println!("sensed: {} right-hand sides", tracking(&m, true)?),
        Some(other) => {
            return Err(format!("unknown loop {other:?}: raw, engine, tracking or sensed").into())
        }
        None => {
            let (a, b) = (raw(&m)?, engine(&m)?);
            let d = (a - b).amax();
            println!(
                "raw {:?}\nengine {:?}\nlargest difference {d:.1e} rad",
                a.as_slice(),
                b.as_slice()
            );
            if d.is_nan() || d >= 1e-12 {
                return Err(format!("the engine and the raw path differ by {d:e}").into());
            }
        }
    }
    Ok(())
}
