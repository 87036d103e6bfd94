//! The crate's own closed loop with the co-simulation's sample-and-hold semantics, for the
//! libcosimpy check of `.ci/fmu_test.sh`: the paper's Condition 1 under the air-damping law
//! (the FMUs' defaults), 3000 steps of 0.02 s, the plant ([`ttas::simulation::Plant`]) holding
//! over step k the command the law computed from the measurement at step k − 1 (a fixed-step
//! Jacobi master passes the controller's output on at the next communication point); over
//! the first step, the law's command for the initial measurement (what the controller FMU
//! outputs after initialisation). Prints `t,theta,psi,F_R` after every step, shortest
//! round-trip decimals.
//!
//! ```text
//! cargo run --release -p ttas-fmu --example cosim_reference > reference.csv
//! ```

use ttas::control::{AirDamping, AllocationSettings, PlantModel, TensionLaw};
use ttas::crane::Crane;
use ttas::payload::Payload;
use ttas::ship::SineExcitation;
use ttas::simulation::{Plant, SimConfig};
use ttas::statics::TensionBounds;
use ttas::swing::{HoistProfile, SwingModel, SwingState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::new(25.0, 9.8)?,
        HoistProfile::constant(1.2)?,
        SineExcitation::paper_condition(1)?,
    );
    let mut plant = Plant::new(model, SwingState::zeros(), &SimConfig::paper(60.0)?)?;
    let settings = AllocationSettings::new(
        PlantModel::new(Payload::new(25.0, 9.8)?, Crane::paper()),
        TensionBounds::uniform(5.0, 150.0, 0.0)?,
        0.3,
        20.0,
    )?;
    let mut law = AirDamping::new(settings, 60.0)?;
    // The controller's output after initialisation: the law's command on a copy.
    let mut held = {
        let mut copy = law;
        copy.command(&plant.measurement())
    };
    println!("t,theta,psi,F_R");
    for _ in 0..3000 {
        let command = law.command(&plant.measurement());
        if plant.step(held)?.stop().is_some() {
            return Err("the plant stopped".into());
        }
        held = command;
        let s = plant.sample();
        println!("{},{},{},{}", s.t, s.swing[0], s.swing[1], s.hoist_tension);
    }
    Ok(())
}
