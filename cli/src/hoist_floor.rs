//! `ttas hoist-floor`: the hoist floor as a hard limit: the tracking law under `SensorSuite::typical` and a 60 ms
//! loop latency, its mass exact or wrong and not corrected (mass feedback off), with today's
//! guard alone (`F_R ≥ 0.35 m̂ g` of the law's mass) and with the hard floor `F_R ≥ 0.3 m g`
//! held over a mass interval `[m̂/(1+u), m̂(1+u)]`
//! ([`AllocationSettings::with_hoist_floor`]) with a margin of 0.04 m/s² for the measured
//! demand's error ([`AllocationSettings::with_floor_margin`]).
//!
//! Cases: the study's regular cases (Conditions 1–3 × l ∈ {0.6, 1.2, 1.8} m, 60 s, measured
//! over 30–60 s), the documented irregular sea (Hs 2.5 m, Tp 8 s, heading 135°, l = 1.2 m) and
//! a beam sea (Hs 3.5 m, Tp 6 s, heading 90°, same RAOs and seed, l = 1.2 m), both 300 s
//! measured over 60–300 s; from rest; sensor seed 1146; Table 1 payload (25 kg). Per run: the
//! smallest hoist tension, the share of commands that gave up swing reduction for the floor
//! (and of those with the floor out of reach), and the reductions against the uncontrolled run.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- hoist-floor            # mass +30 % and exact, u = 30 %
//! cargo run --release -p ttas-cli -- hoist-floor 20 25   # mass error %, u %
//! cargo run --release -p ttas-cli -- hoist-floor 30 30 irregular   # the two seas only
//! ```

use ttas::control::{AllocationSettings, NoControl, PlantModel};
use ttas::crane::Crane;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::{ShipMotionSource, VesselMotion};
use ttas::simulation::{Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel};
use ttas::waves::{
    discretise, Discretisation, Jonswap, Normalisation, RaoTable, ResponseModel, SeaOptions,
};

use crate::sensed_cases::{
    estimator, failed_as_cli, regular_cases, run, sensed, tracking, Error, SEED,
};

/// The floor's allowance for the error of the law's demand along the hoist \[m/s²\]: 4 σ of
/// the typical MRU's acceleration noise (0.01 m/s² per axis), the error that reaches the
/// demand directly (the law takes the jib head's acceleration from the MRU). Without it the
/// beam sea with the mass 30 % high dips to 72.9 N against the 73.5 N floor; with the MRU's
/// acceleration noise alone removed it reaches 73.49 N.
const FLOOR_MARGIN: f64 = 0.04;

/// A long-crested JONSWAP sea (γ 3.3) on the sample barge, as the documented irregular case.
fn sea(hs: f64, tp: f64, heading_deg: f64) -> Result<VesselMotion<f64>, Error> {
    let table = RaoTable::<f64>::sample_barge()?;
    let spec = Jonswap::new(hs, tp, 3.3, Normalisation::Exact)?;
    let (lo, hi) = table.frequency_range();
    let sea = discretise(
        &spec,
        Discretisation::EqualDeltaOmega {
            n: 200,
            omega_min: lo,
            omega_max: hi,
            jitter: true,
        },
        &SeaOptions::long_crested(heading_deg.to_radians(), SEED),
    )?;
    Ok(VesselMotion::new(&sea, &table, table.reference_point())?)
}

/// Every law variant of one case, printed.
fn case<S: ShipMotionSource<f64>>(
    label: &str,
    model: &SwingModel<f64, S>,
    (duration, from): (f64, f64),
    mass_errors: &[f64],
    uncertainty: f64,
) -> Result<(), Error> {
    let payload = model.payload();
    let floor = 0.3 * payload.mass() * payload.gravity();
    let (none, _) = run(model, &mut NoControl, &SimConfig::paper(duration)?, from)?;
    let sensing = Sensing::perfect()
        .with_suite(SensorSuite::typical(SEED), estimator()?)
        .with_mass_feedback(false);
    let sensed = sensed(duration, sensing, 0.06)?;
    for &error in mass_errors {
        let plant = PlantModel::paper().with_mass_error_pct(error)?;
        for u in [None, Some(uncertainty)] {
            let mut alloc = AllocationSettings::paper().with_plant(plant);
            if let Some(u) = u {
                alloc = alloc
                    .with_hoist_floor(0.3, u)?
                    .with_floor_latency(0.06)?
                    .with_floor_margin(FLOOR_MARGIN)?;
            }
            let mut law = tracking(alloc)?;
            let (s, r) = run(model, &mut law, &sensed, from)?;
            let red = s.reduction_from(&none);
            let samples = (duration / 0.02).round();
            // A reduction of a measure the sea does not excite (ψ in a long-crested beam sea:
            // no pitch) is not defined.
            let pct = |x: f64| {
                if x.is_finite() {
                    format!("{x:5.1}")
                } else {
                    "  n/a".to_string()
                }
            };
            println!(
                "{label:11} | {error:+4.0} % | {:6} | {:9.1} | {:6.2} ({:4.2}) | {} {} {}{}",
                u.map_or("guard".to_string(), |u| format!("{u:.0} %")),
                r.min_hoist_tension,
                100.0 * r.floor_limited_samples as f64 / samples,
                100.0 * r.floor_out_of_reach_samples as f64 / samples,
                pct(red.theta_amplitude),
                pct(red.psi_amplitude),
                pct(red.extent),
                if r.min_hoist_tension < floor {
                    "  below 0.3 m g"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}

/// `ttas hoist-floor`: the command line (the arguments as the module docs give them).
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "The hoist floor as a hard limit against the guard alone: mass exact and fixed wrong, regular, irregular and a beam sea"
)]
pub struct Args {
    /// The study's arguments ([MASS_ERROR_PCT] [UNCERTAINTY_PCT] [irregular]).
    #[arg(value_name = "ARG", allow_negative_numbers = true)]
    args: Vec<String>,
}

/// Runs the study and prints its tables.
pub fn main(a: Args) -> Result<(), crate::error::CliError> {
    failed_as_cli(study(&a.args))
}

fn study(args: &[String]) -> Result<(), Error> {
    let mass_error: f64 = args.first().map_or(Ok(30.0), |s| s.parse())?;
    let uncertainty: f64 = args.get(1).map_or(Ok(30.0), |s| s.parse())?;
    let irregular_only = args.get(2).is_some_and(|s| s == "irregular");
    let errors = [0.0, mass_error];
    let payload = Payload::<f64>::paper();
    println!(
        "typical suite, 60 ms, mass feedback off; 0.3 m g = {:.1} N",
        0.3 * payload.mass() * payload.gravity()
    );
    println!("case        | mass   | floor  | min F_R N | floor-limited % (out of reach) | θ %   ψ %   traj %");
    if !irregular_only {
        for (name, model) in regular_cases()? {
            case(&name, &model, (60.0, 30.0), &errors, uncertainty)?;
        }
    }
    for (label, hs, tp, heading) in [
        ("irregular", 2.5, 8.0, 135.0),
        ("beam 3.5/6", 3.5, 6.0, 90.0),
    ] {
        let model = SwingModel::new(
            Crane::paper(),
            payload,
            HoistProfile::constant(1.2)?,
            sea(hs, tp, heading)?,
        );
        case(label, &model, (300.0, 60.0), &errors, uncertainty)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `cargo test -p ttas-cli` runs one case briefly (Condition 1, l = 0.6 m, 4 s): the runs
    /// complete and print.
    #[test]
    fn runs() {
        let cases = crate::sensed_cases::regular_cases().expect("valid");
        let (name, model) = &cases[0];
        super::case(name, model, (4.0, 2.0), &[0.0, 30.0], 30.0).expect("the runs complete");
    }
}
