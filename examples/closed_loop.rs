//! The closed loop in one screenful: the paper's crane on a ship in Condition 1, the payload
//! started with a 5° / 3° swing, simulated for 30 s without control and with the tracking law
//! (50 Hz sample-and-hold, winch lag 0.1 s, tensions in [5, 150] N); the swing measures over the
//! last 15 s and the reductions.
//!
//! ```sh
//! cargo run --release --example closed_loop
//! ```
//!
//! The whole study (Conditions 1–3 × three hoist lengths, an irregular sea, five laws) is
//! `cargo run --release -p ttas-cli -- reproduce-paper`.

use ttas::control::{AllocationSettings, NoControl, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::metrics::SwingSummary;
use ttas::payload::Payload;
use ttas::ship::SineExcitation;
use ttas::simulation::{measure, Centre, Sample, SimConfig, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

/// Runs 30 s under `law` and measures the swing over t ≥ 15 s.
fn run(law: &mut dyn TensionLaw<f64>) -> Result<SwingSummary<f64>, Box<dyn std::error::Error>> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2)?,
        SineExcitation::paper_condition(1)?,
    );
    let initial = SwingState::new(5f64.to_radians(), 3f64.to_radians(), 0.0, 0.0);
    let m = measure(
        &model,
        law,
        initial,
        &SimConfig::paper(30.0)?,
        Window::at(15.0),
        &mut |_: &Sample<f64>| {},
    )?;
    let report = m.report;
    println!(
        "  {:<10} stop {:?}, tagline tensions [{:.1}, {:.1}] N, {} RHS evaluations",
        law.name(),
        report.stop,
        report.min_tension,
        report.max_tension,
        report.stats.n_eval
    );
    Ok(m.summary(Centre::Zero)
        .ok_or("the run stopped before the measured window")?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("Condition 1, l = 1.2 m, from θ = 5°, ψ = 3°:");
    let free = run(&mut NoControl)?;
    let gains = TrackingGains::default_for(0.1, 0.02)?;
    let controlled = run(&mut Tracking::new(
        AllocationSettings::paper(),
        gains,
        0.02,
    )?)?;
    let r = controlled.reduction_from(&free);
    println!(
        "swing amplitude θ {:.3}° → {:.4}°, ψ {:.3}° → {:.4}°, extent {:.1} mm → {:.2} mm",
        free.theta_amplitude.to_degrees(),
        controlled.theta_amplitude.to_degrees(),
        free.psi_amplitude.to_degrees(),
        controlled.psi_amplitude.to_degrees(),
        free.extent * 1e3,
        controlled.extent * 1e3
    );
    println!(
        "reductions: θ {:.1} %, ψ {:.1} %, trajectory {:.1} %",
        r.theta_amplitude, r.psi_amplitude, r.extent
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `cargo test --examples` runs the example once.
    #[test]
    fn runs() {
        super::main().expect("the example runs");
    }
}
