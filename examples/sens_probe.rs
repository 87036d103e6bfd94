use ttas::control::*;
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::metrics::SwingMeter;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::SineExcitation;
use ttas::simulation::*;
use ttas::swing::*;

fn amp(
    law: &mut dyn TensionLaw<f64>,
    cond: u8,
    l: f64,
    init: SwingState<f64>,
    sensing: Sensing<f64>,
    lat: f64,
) -> (f64, f64, f64, SimReport<f64>) {
    let m = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        SineExcitation::paper_condition(cond).unwrap(),
    );
    let cfg = SimConfig::paper(60.0)
        .unwrap()
        .with_sensing(sensing)
        .with_loop_latency(lat)
        .unwrap();
    let mut meter = SwingMeter::new();
    let rep = simulate(&m, law, init, &cfg, &mut |s: &Sample<f64>| {
        if s.t >= 29.99 {
            meter.push(
                s.swing[0],
                s.swing[1],
                s.payload.x - s.jib_head.x,
                s.payload.y - s.jib_head.y,
            );
        }
    })
    .unwrap();
    let s = meter.summary().unwrap();
    (s.theta_amplitude, s.psi_amplitude, s.extent, rep)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cond: u8 = args.get(1).map_or(1, |s| s.parse().unwrap());
    let l: f64 = args.get(2).map_or(1.2, |s| s.parse().unwrap());
    let swing = args.get(3).map_or(false, |s| s == "swing");
    let init = if swing {
        SwingState::new(5f64.to_radians(), 3f64.to_radians(), 0.0, 0.0)
    } else {
        SwingState::zeros()
    };
    let (n0, n1, n2, _) = amp(&mut NoControl, cond, l, init, Sensing::perfect(), 0.0);
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    use ttas::sensors::*;
    let typ = SensorSuite::<f64>::typical(1);
    let p = ChannelSpec::<f64>::perfect();
    let every = Timing::<f64>::every_call();
    let perfect_enc = SensorSuite::new(
        *typ.mru(),
        Encoders::new(p, Some(p), *typ.encoders().timing(), 5).unwrap(),
        *typ.load_cells(),
        typ.rope_angle().copied(),
    );
    let perfect_mru = SensorSuite::new(
        Mru::new(MruSpec::perfect(), *typ.mru().timing(), 5).unwrap(),
        *typ.encoders(),
        *typ.load_cells(),
        typ.rope_angle().copied(),
    );
    let perfect_lc = SensorSuite::new(
        *typ.mru(),
        *typ.encoders(),
        LoadCells::new(p, p, *typ.load_cells().timing(), 5).unwrap(),
        typ.rope_angle().copied(),
    );
    let timing_only = SensorSuite::new(
        Mru::new(MruSpec::perfect(), *typ.mru().timing(), 5).unwrap(),
        Encoders::new(p, Some(p), *typ.encoders().timing(), 5).unwrap(),
        LoadCells::new(p, p, *typ.load_cells().timing(), 5).unwrap(),
        Some(RopeAngleSensor::new(p, *typ.rope_angle().unwrap().timing(), 3).unwrap()),
    );
    let _ = every;
    let q: f64 = std::env::var("Q").map_or(1e-3, |s| s.parse().unwrap());
    let es = EstimatorSettings::paper().with_process_noise(q).unwrap();
    let t1 = Timing::<f64>::new(100.0, 1).unwrap();
    let t0 = Timing::<f64>::new(100.0, 0).unwrap();
    let lc_late = SensorSuite::new(
        Mru::new(MruSpec::perfect(), t0, 5).unwrap(),
        Encoders::new(p, Some(p), t0, 5).unwrap(),
        LoadCells::new(p, p, t1, 5).unwrap(),
        None,
    );
    let mru_late = SensorSuite::new(
        Mru::new(MruSpec::perfect(), t1, 5).unwrap(),
        Encoders::new(p, Some(p), t0, 5).unwrap(),
        LoadCells::new(p, p, t0, 5).unwrap(),
        None,
    );
    let none_late = SensorSuite::new(
        Mru::new(MruSpec::perfect(), t0, 5).unwrap(),
        Encoders::new(p, Some(p), t0, 5).unwrap(),
        LoadCells::new(p, p, t0, 5).unwrap(),
        None,
    );
    let sel = std::env::var("SEL").unwrap_or_default();
    if std::env::var("EST").is_ok() {
        for q in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
            print!("typical q={q:e} ");
            est_errors(cond, l, typ, es.with_process_noise(q).unwrap());
        }
        return;
    }
    for (name, sens) in [
        ("typical", Sensing::perfect().with_suite(typ, es)),
        (
            "perfect_enc",
            Sensing::perfect().with_suite(perfect_enc, es),
        ),
        (
            "perfect_mru",
            Sensing::perfect().with_suite(perfect_mru, es),
        ),
        ("perfect_lc", Sensing::perfect().with_suite(perfect_lc, es)),
        (
            "timing_only",
            Sensing::perfect().with_suite(timing_only, es),
        ),
        ("lc_late", Sensing::perfect().with_suite(lc_late, es)),
        ("mru_late", Sensing::perfect().with_suite(mru_late, es)),
        ("none_late", Sensing::perfect().with_suite(none_late, es)),
        (
            "typ_nomassfb",
            Sensing::perfect()
                .with_suite(typ, es)
                .with_mass_feedback(false),
        ),
    ] {
        if !sel.is_empty() && !sel.split(',').any(|x| x == name) {
            continue;
        }
        for lat in [0.0, 0.06, 0.16] {
            let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
            let (a, b, c, rep) = amp(&mut law, cond, l, init, sens, lat);
            println!("{name:14} lat {lat:.2}: th {:6.1} ps {:6.1} ex {:6.1}  minT {:.2} maxT {:.2} minFR {:.1} sat {}", 100.0*(1.0-a/n0), 100.0*(1.0-b/n1), 100.0*(1.0-c/n2), rep.min_tension, rep.max_tension, rep.min_hoist_tension, rep.saturated_samples);
        }
    }
}

/// RMS estimation errors of a suite + estimator fed the truth of a perfect-sensing Tracking run.
#[allow(dead_code)]
pub fn est_errors(
    cond: u8,
    l: f64,
    suite: ttas::sensors::SensorSuite<f64>,
    es: EstimatorSettings<f64>,
) {
    use ttas::crane::MountedCrane;
    use ttas::estimation::Estimator;
    use ttas::sensors::Truth;
    use ttas::ship::ShipMotionSource;
    let m = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(l).unwrap(),
        SineExcitation::paper_condition(cond).unwrap(),
    );
    let cfg = SimConfig::paper(30.0).unwrap();
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    let crane = MountedCrane::new(Crane::paper()).unwrap();
    let mut suite = suite
        .with_mru_point(Estimator::jib_head_in_ship(&crane))
        .unwrap();
    let mut est = Estimator::new(crane, &suite, es).unwrap();
    let mut se = [0.0f64; 4];
    let mut n = 0.0;
    let mut tr = [0.0f64; 4];
    let mut mass_err = 0.0f64;
    simulate(
        &m,
        &mut law,
        SwingState::new(0.05, 0.03, 0.0, 0.0),
        &cfg,
        &mut |s: &Sample<f64>| {
            let truth = Truth {
                t: s.t,
                ship: m.ship().ship_motion(s.t),
                swing: s.swing,
                line_lengths: [s.hoist_length, s.lengths[0], s.lengths[1], s.lengths[2]],
                line_rates: [0.0, s.rates[0], s.rates[1], s.rates[2]],
                tensions: [s.hoist_tension, s.tensions[0], s.tensions[1], s.tensions[2]],
            };
            if let Some(r) = suite.sample(s.t, &truth) {
                if let Ok(e) = est.update(&r) {
                    if s.t > 5.0 {
                        for i in 0..4 {
                            se[i] += (e.swing[i] - s.swing[i]).powi(2);
                            tr[i] += s.swing[i].powi(2);
                        }
                        n += 1.0;
                        mass_err = mass_err.max((e.mass - 25.0).abs());
                    }
                }
            }
        },
    )
    .unwrap();
    println!("rms err th {:.2e} ps {:.2e} thd {:.2e} psd {:.2e} rad(/s); rms truth {:.2e} {:.2e} {:.2e} {:.2e}; max mass err {:.3} kg", (se[0]/n).sqrt(), (se[1]/n).sqrt(), (se[2]/n).sqrt(), (se[3]/n).sqrt(), (tr[0]/n).sqrt(), (tr[1]/n).sqrt(), (tr[2]/n).sqrt(), (tr[3]/n).sqrt(), mass_err);
}
