//! The closed loop of `ffi/tests/c/closed_loop.c`, run with the `ttas` crate directly
//! (`ttas::simulation::simulate`): 60 s of the paper's Condition 1 under the air-damping and
//! the line-damper law, printed in the C programs' format (after every step: the bit patterns
//! of the state at the step's end and of the command held over the step; after each run the
//! swing measures of those samples, `ttas::metrics::SwingMeter`). `ffi/tests/run_c.sh` checks
//! the C and C++ programs print the same bytes.
//!
//! ```text
//! cargo run --release -p ttas-ffi --example ffi_reference > rust.txt
//! ```

use ttas::control::{AirDamping, AllocationSettings, LineDamper, PlantModel, TensionLaw};
use ttas::crane::Crane;
use ttas::metrics::SwingMeter;
use ttas::payload::Payload;
use ttas::ship::SineExcitation;
use ttas::simulation::{simulate, Sample, SimConfig};
use ttas::statics::TensionBounds;
use ttas::swing::{HoistProfile, SwingModel, SwingState};

fn run(law: &mut dyn TensionLaw<f64>, name: &str) -> Result<(), Box<dyn std::error::Error>> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::new(25.0, 9.8)?,
        HoistProfile::constant(1.2)?,
        SineExcitation::paper_condition(1)?,
    );
    let mut samples: Vec<Sample<f64>> = Vec::new();
    simulate(
        &model,
        law,
        SwingState::zeros(),
        &SimConfig::paper(60.0)?,
        &mut |s: &Sample<f64>| samples.push(*s),
    )?;
    println!("# {name}");
    let mut line = String::new();
    for w in samples.windows(2) {
        let (held, s) = (&w[0], &w[1]);
        line.clear();
        let mut fields = vec![
            s.t,
            s.swing[0],
            s.swing[1],
            s.swing[2],
            s.swing[3],
            s.hoist_tension,
        ];
        fields.extend(s.tensions);
        fields.extend([s.payload.x, s.payload.y, s.payload.z]);
        fields.extend(s.lengths);
        fields.extend(held.commands);
        for x in fields {
            line.push_str(&format!(" {:016x}", x.to_bits()));
        }
        println!("{line}");
    }
    // The swing measures of the samples after each step (what the C programs push).
    let mut meter = SwingMeter::new();
    for s in &samples[1..] {
        let d = s.payload - s.jib_head;
        meter.push(s.swing[0], s.swing[1], d.x, d.y);
    }
    let m = meter.summary().ok_or("no sample")?;
    let bits: String = [m.theta_amplitude, m.psi_amplitude, m.extent]
        .iter()
        .map(|x| format!(" {:016x}", x.to_bits()))
        .collect();
    println!("# metrics{bits} {}", samples.len() - 1);
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The controller defaults of `ttas_controller_params_default`.
    let bounds = TensionBounds::uniform(5.0, 150.0, 0.0)?;
    let settings = AllocationSettings::new(
        PlantModel::new(Payload::new(25.0, 9.8)?, Crane::paper()),
        bounds,
        0.3,
        20.0,
    )?;
    run(&mut AirDamping::new(settings, 60.0)?, "air_damping")?;
    run(&mut LineDamper::new(20.0, 100.0, bounds)?, "line_damper")?;
    Ok(())
}
