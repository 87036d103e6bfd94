//! The closed loop under real sensors (`ttas::simulation::Sensing`, the loop latency): the
//! default and `Sensing::perfect()` at zero latency are the plain loop bit for bit; the latency
//! delays every command by exactly its samples; the law sees the suite's estimate (close to
//! the truth, not equal to it); the mass estimate reaches the law; invalid settings are typed
//! errors; and no combination of settings, seed or initial state panics or commands NaN.

use proptest::prelude::*;
use ttas::control::{
    AllocationSettings, Measurement, NoControl, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::{Crane, CraneConfig};
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::SineExcitation;
use ttas::simulation::{simulate, Sample, Sensing, SimConfig, SimError, MAX_LOOP_LATENCY_SAMPLES};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

fn model(condition: u8, l: f64) -> SwingModel<f64, SineExcitation<f64>> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        SineExcitation::paper_condition(condition).unwrap(),
    )
}

fn tracking() -> Tracking<f64> {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap()
}

fn typical(seed: u64) -> Sensing<f64> {
    Sensing::perfect().with_suite(SensorSuite::typical(seed), EstimatorSettings::paper())
}

fn samples(
    cfg: &SimConfig<f64>,
    law: &mut dyn TensionLaw<f64>,
    q0: SwingState<f64>,
) -> Vec<Sample<f64>> {
    let mut v = Vec::new();
    simulate(&model(1, 1.2), law, q0, cfg, &mut |s: &Sample<f64>| {
        v.push(*s)
    })
    .unwrap();
    v
}

#[test]
fn perfect_sensing_at_zero_latency_is_the_plain_loop_bit_for_bit() {
    let q0 = SwingState::new(0.08, 0.05, 0.0, 0.0);
    let plain = SimConfig::paper(10.0).unwrap();
    let explicit = plain
        .with_sensing(Sensing::perfect())
        .with_loop_latency(0.0)
        .unwrap();
    assert_eq!(plain, explicit);
    let a = samples(&plain, &mut tracking(), q0);
    let b = samples(&explicit, &mut tracking(), q0);
    assert_eq!(a.len(), 501);
    // `Sample` equality is bit equality of every float (no tolerance: the path is the same).
    assert_eq!(a, b);
    // And a loop through the estimator is a different loop (the test could fail).
    let c = samples(
        &plain.with_sensing(
            Sensing::perfect().with_suite(SensorSuite::perfect(), EstimatorSettings::paper()),
        ),
        &mut tracking(),
        q0,
    );
    assert_ne!(a, c);
}

/// Commands `10 + 100 t` N: the command acting at sample k tells when it was computed.
struct Clock;
impl TensionLaw<f64> for Clock {
    fn name(&self) -> &'static str {
        "clock"
    }
    fn command(&mut self, m: &Measurement<f64>) -> [f64; 3] {
        [10.0 + 100.0 * m.t; 3]
    }
}

#[test]
fn loop_latency_delays_every_command_by_its_samples() {
    for n in [0usize, 1, 3, MAX_LOOP_LATENCY_SAMPLES] {
        let cfg = SimConfig::paper(1.0)
            .unwrap()
            .with_loop_latency(0.02 * n as f64)
            .unwrap();
        let v = samples(&cfg, &mut Clock, SwingState::zeros());
        for (k, s) in v.iter().enumerate() {
            // Before the first delayed command arrives the winches hold the first one (t = 0).
            let computed_at = 0.02 * k.saturating_sub(n) as f64;
            let want = 10.0 + 100.0 * computed_at;
            // The law sees m.t = k·0.02 computed as a product: 1e-9 N covers its rounding.
            assert!(
                (s.commands[0] - want).abs() < 1e-9,
                "latency {n}: sample {k}: {} vs {want}",
                s.commands[0]
            );
        }
    }
}

#[test]
fn invalid_latencies_are_typed_errors() {
    let c = SimConfig::<f64>::paper(1.0).unwrap();
    for bad in [
        -0.02,
        f64::NAN,
        f64::INFINITY,
        0.02 * (MAX_LOOP_LATENCY_SAMPLES + 1) as f64,
    ] {
        let e = c.with_loop_latency(bad).unwrap_err();
        assert!(e.to_string().contains("loop_latency"), "{bad}: {e}");
    }
    // A latency between samples is a latency (the held command switches inside the interval).
    assert!(c.with_loop_latency(0.03).is_ok());
    // A sample period set after the latency that makes it too many samples: refused by the run.
    let c = c
        .with_loop_latency(0.3)
        .unwrap()
        .with_sample_period(0.01)
        .unwrap();
    let r = simulate(
        &model(1, 1.2),
        &mut NoControl,
        SwingState::zeros(),
        &c,
        &mut |_: &Sample<f64>| {},
    );
    assert!(matches!(r, Err(SimError::Param(_))), "{r:?}");
}

#[test]
fn a_crane_that_slews_relative_to_the_ship_cannot_be_estimated() {
    let m = SwingModel::new(
        Crane::paper().with_config(CraneConfig::new(0.3, 0.7).unwrap()),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::paper_condition(1).unwrap(),
    );
    let cfg = SimConfig::paper(1.0).unwrap().with_sensing(typical(1));
    let r = simulate(
        &m,
        &mut NoControl,
        SwingState::zeros(),
        &cfg,
        &mut |_: &Sample<f64>| {},
    );
    assert!(matches!(r, Err(SimError::Param(_))), "{r:?}");
}

/// Records what the law was shown.
#[derive(Default)]
struct Spy {
    seen: Vec<(f64, SwingState<f64>)>,
    masses: Vec<f64>,
}
impl TensionLaw<f64> for Spy {
    fn name(&self) -> &'static str {
        "spy"
    }
    fn command(&mut self, m: &Measurement<f64>) -> [f64; 3] {
        self.seen.push((m.t, m.swing));
        [20.0; 3]
    }
    fn set_mass_estimate(&mut self, mass: f64) {
        self.masses.push(mass);
    }
}

#[test]
fn the_law_sees_the_estimate_and_the_estimated_mass() {
    let settings = EstimatorSettings::paper()
        .with_mass_prior(30.0, 100.0)
        .unwrap();
    let sensing = Sensing::perfect().with_suite(SensorSuite::typical(9), settings);
    let cfg = SimConfig::paper(10.0).unwrap().with_sensing(sensing);
    let mut spy = Spy::default();
    let mut truth = Vec::new();
    simulate(
        &model(1, 1.2),
        &mut spy,
        SwingState::new(0.05, 0.03, 0.0, 0.0),
        &cfg,
        &mut |s: &Sample<f64>| truth.push((s.t, s.swing)),
    )
    .unwrap();
    // The sensors' latency rings fill first (one controller sample): then one measurement per
    // sample, at the sample's time (no loop latency).
    assert_eq!(spy.seen.len(), truth.len() - 1);
    let mut worst: f64 = 0.0;
    let mut differs = false;
    for ((tm, m), (ts, q)) in spy.seen.iter().zip(&truth[1..]) {
        assert_eq!(tm, ts);
        if *ts > 1.0 {
            worst = worst.max((m[0] - q[0]).abs()).max((m[1] - q[1]).abs());
        }
        differs |= m != q;
    }
    assert!(differs, "the law was shown the truth");
    // The fix's angle error is about 2e-4 rad rms with the typical encoders and MRU
    // (docs/reproduction.md); 2e-3 rad is ten of those, and a tenth of the 1.15° swing.
    assert!(worst < 2e-3, "angle error {worst} rad");
    // The mass estimate reaches the law and leaves the 30 kg prior for the true 25 kg:
    // RLS on the hoist load cell (σ 1 N), 2 % of the mass is the estimator's own test bound.
    assert!(spy.masses.len() > 400);
    let last = *spy.masses.last().unwrap();
    assert!((last - 25.0).abs() < 0.5, "mass estimate {last} kg");
}

#[test]
fn forecast_across_the_latency_keeps_the_tracking_law_stable() {
    // With the forecast, 100 ms of loop latency does not let the swing grow (the plain
    // delayed law does: docs/reproduction.md). A run of 30 s from a 5° swing must end below
    // a tenth of it; without control it keeps about its amplitude.
    let cfg = SimConfig::paper(30.0)
        .unwrap()
        .with_sensing(typical(3))
        .with_loop_latency(0.1)
        .unwrap();
    let v = samples(
        &cfg,
        &mut tracking(),
        SwingState::new(0.087, 0.05, 0.0, 0.0),
    );
    assert_eq!(v.len(), 1501);
    let late = v
        .iter()
        .filter(|s| s.t > 20.0)
        .map(|s| s.swing[0].abs())
        .fold(0.0, f64::max);
    assert!(late < 0.0087, "θ after 20 s: {late} rad");
    assert!(v.iter().all(|s| s
        .tensions
        .iter()
        .all(|t| (5.0 - 1e-9..=150.0 + 1e-9).contains(t))));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    /// Any latency, seed, sea and initial state (including ones that end the run early):
    /// the run returns (Ok or a typed error) and every command is finite and ≥ 0.
    #[test]
    fn sensed_runs_never_panic_and_command_finite_tensions(
        latency in 0usize..=MAX_LOOP_LATENCY_SAMPLES,
        seed in any::<u64>(),
        condition in 1u8..=3,
        l in 0.3f64..2.5,
        theta in -1.2f64..1.2,
        psi in -1.2f64..1.2,
        rate in -3.0f64..3.0,
        rope_angle in any::<bool>(),
    ) {
        let suite = if rope_angle { SensorSuite::typical(seed) } else { SensorSuite::typical(seed).without_rope_angle() };
        let cfg = SimConfig::paper(1.0).unwrap()
            .with_sensing(Sensing::perfect().with_suite(suite, EstimatorSettings::paper()))
            .with_loop_latency(0.02 * latency as f64).unwrap();
        let mut law = tracking();
        let mut ok = true;
        let r = simulate(&model(condition, l), &mut law, SwingState::new(theta, psi, rate, -rate), &cfg,
            &mut |s: &Sample<f64>| ok &= s.commands.iter().all(|c| c.is_finite() && *c >= 0.0));
        prop_assert!(ok);
        if let Ok(rep) = r {
            let stopped_in_time = rep.stop.time().is_none_or(|t| (0.0..=1.0 + 1e-9).contains(&t));
            prop_assert!(stopped_in_time && rep.t_end.is_finite());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4, ..ProptestConfig::default() })]
    /// The hard hoist floor under sensor errors, a wrong mass and latency: the tracking law with
    /// `F_R ≥ 0.3 m g` over a ±30 % mass interval, 60 ms look-ahead and a 0.04 m/s² demand
    /// margin (`AllocationSettings::with_floor_margin`), fed by the typical suite with an MRU
    /// attitude bias, encoder zero offsets and load-cell gain errors of data-sheet size, keeps
    /// the true hoist tension at or above the floor in every run (sine seas of the three
    /// conditions, 6 s from rest; a few runs, for CI time).
    #[test]
    fn the_hoist_floor_holds_under_sensor_errors_and_a_wrong_mass(
        seed in any::<u64>(),
        condition in 1u8..=3,
        l in 0.6f64..1.8,
        mass_error in -23.0f64..30.0,
        bias_deg in -0.5f64..0.5,
        offset in -0.005f64..0.005,
        gain in -0.05f64..0.05,
    ) {
        use ttas::control::PlantModel;
        use ttas::sensors::MruChannel;
        let s = SensorSuite::<f64>::typical(seed);
        let mut mru = *s.mru();
        for a in [MruChannel::AngleX, MruChannel::AngleY] {
            mru = mru.with_channel(a, mru.channel_specs()[a as usize].with_bias(bias_deg.to_radians()).unwrap());
        }
        let mut enc = *s.encoders();
        let mut cells = *s.load_cells();
        for k in 0..4 {
            enc = enc.with_line_length(k, enc.line_specs()[k].with_bias(offset).unwrap()).unwrap();
            cells = cells.with_cell(k, cells.cell_specs()[k].with_scale(gain).unwrap()).unwrap();
        }
        let suite = s.with_mru(mru).with_encoders(enc).with_load_cells(cells);
        let sensing = Sensing::perfect()
            .with_suite(suite, EstimatorSettings::paper().with_process_noise(1e-5).unwrap())
            .with_mass_feedback(false);
        let cfg = SimConfig::paper(6.0).unwrap().with_sensing(sensing).with_loop_latency(0.06).unwrap();
        let alloc = AllocationSettings::paper()
            .with_plant(PlantModel::paper().with_mass_error_pct(mass_error).unwrap())
            .with_hoist_floor(0.3, 30.0).unwrap()
            .with_floor_latency(0.06).unwrap()
            .with_floor_margin(0.04).unwrap();
        let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
        let mut law = Tracking::new(alloc, gains, 0.02).unwrap();
        let r = simulate(&model(condition, l), &mut law, SwingState::zeros(), &cfg, &mut |_: &Sample<f64>| {}).unwrap();
        let p = Payload::<f64>::paper();
        let floor = 0.3 * p.mass() * p.gravity();
        prop_assert!(r.min_hoist_tension >= floor, "min F_R {} < {floor}", r.min_hoist_tension);
    }
}
