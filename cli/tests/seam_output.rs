//! A payload model that is not the point mass (the planar pendulum of
//! `tests/it/common/planar.rs`) runs through the one engine and out through the trajectory
//! CSV's own row writer (`ttas_cli::simulate::{HEADER, csv_row}`), unchanged: the CSV parsed
//! back is the samples.

use nalgebra::SVector;
use ttas::control::LineDamper;
use ttas::crane::{Crane, CraneRig};
use ttas::ship::SineExcitation;
use ttas::simulation::{Plant, Sample, SimConfig};
use ttas::statics::TensionBounds;
use ttas_cli::simulate::{csv_row, HEADER};

#[path = "../../tests/it/common/planar.rs"]
mod planar;

#[test]
fn a_second_payload_model_goes_through_the_engine_and_the_csv_writer() {
    let cfg = SimConfig::paper(3.0).unwrap();
    let ship = SineExcitation::paper_condition(2).unwrap();
    let mut plant: Plant<f64, _, planar::Planar, 2, 5> = Plant::with_model(
        CraneRig::new(Crane::paper()),
        planar::Planar::paper(),
        ship,
        SVector::<f64, 2>::new(0.08, 0.0),
        &cfg,
    )
    .unwrap();
    let mut law = LineDamper::new(30.0, 200.0, TensionBounds::actuator_default()).unwrap();
    let mut samples = Vec::new();
    let mut csv = String::from(HEADER);
    csv.push('\n');
    let ts = cfg.sample_period();
    plant
        .run(&mut law, 150, &mut |s: &Sample<f64>| {
            samples.push(*s);
            csv.push_str(&csv_row(s, ts).join(","));
            csv.push('\n');
        })
        .unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let mut n = 0;
    for (line, s) in lines.zip(&samples) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let want = [
            s.t,
            s.swing[0],
            s.swing[1],
            s.swing[2],
            s.swing[3],
            s.payload.x,
            s.payload.y,
            s.payload.z,
            s.hoist_tension,
            s.lengths[0],
            s.lengths[1],
            s.lengths[2],
            s.tensions[0],
            s.tensions[1],
            s.tensions[2],
            s.commands[0],
            s.commands[1],
            s.commands[2],
        ];
        // The time column is the grid time k·T_s written in decimal (0.7, where the loop's
        // `0.02 * 35.0` is 0.7000000000000001): within an ulp of the sample's time.
        assert!(
            (v[0] - want[0]).abs() <= 4.0 * f64::EPSILON * want[0].max(1.0),
            "{line}"
        );
        for (got, want) in v.iter().zip(want).skip(1) {
            // The other columns: the shortest decimal that reads back to the same f64.
            assert_eq!(*got, want, "{line}");
        }
        assert_eq!(v[2], 0.0, "psi is zero for the planar model");
        n += 1;
    }
    assert_eq!(n, 151);
    assert!(samples.iter().any(|s| s.tensions != samples[0].tensions));
}
