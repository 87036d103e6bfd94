//! The estimator's online bias estimation in the loop (`ttas::estimation::bias`): an MRU
//! attitude bias's static lean removed from the payload's swing, and the augmented estimator
//! allocating nothing.

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::{Crane, MountedCrane};
use ttas::estimation::{BiasSettings, Estimator, EstimatorSettings};
use ttas::payload::Payload;
use ttas::sensors::{MruChannel, SensorSuite, Truth};
use ttas::ship::SineExcitation;
use ttas::simulation::{simulate, Sample, Sensing, SimConfig};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::counting_alloc;

const DEG: f64 = core::f64::consts::PI / 180.0;

fn biased_suite() -> SensorSuite<f64> {
    let typical = SensorSuite::<f64>::typical(1146);
    let mut mru = *typical.mru();
    for a in [MruChannel::AngleX, MruChannel::AngleY] {
        mru = mru.with_channel(
            a,
            mru.channel_specs()[a as usize]
                .with_bias(0.5 * DEG)
                .unwrap(),
        );
    }
    typical.with_mru(mru)
}

/// Condition 1, l = 1.8 m (the MRU bias's worst case of the study's nine), 60 ms latency, the
/// tracking law, 30 s: the static lean over 15–30 s (mean θ, ψ of the true swing) is over
/// 0.2° on one axis without bias estimation (the bias itself is 0.5°) and under 0.1° on both
/// with it (`docs/sensing.md`: 0.06° at most over the nine cases in 60 s runs).
#[test]
fn bias_estimation_removes_the_mru_bias_lean() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.8).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    );
    let plain = EstimatorSettings::paper().with_process_noise(1e-5).unwrap();
    let on = plain.with_bias_estimation(Some(BiasSettings::typical()));
    let mut lean = [[0.0; 2]; 2];
    for (k, settings) in [plain, on].into_iter().enumerate() {
        let config = SimConfig::paper(30.0)
            .unwrap()
            .with_sensing(Sensing::perfect().with_suite(biased_suite(), settings))
            .with_loop_latency(0.06)
            .unwrap();
        let mut law = Tracking::new(
            AllocationSettings::paper(),
            TrackingGains::default_for(0.1, 0.02).unwrap(),
            0.02,
        )
        .unwrap();
        let (mut sum, mut n) = ([0.0; 2], 0.0);
        simulate(
            &model,
            &mut law,
            SwingState::zeros(),
            &config,
            &mut |s: &Sample<f64>| {
                if s.t >= 15.0 {
                    sum[0] += s.swing[0];
                    sum[1] += s.swing[1];
                    n += 1.0;
                }
            },
        )
        .unwrap();
        lean[k] = [sum[0] / n, sum[1] / n];
    }
    let plain_lean = lean[0][0].abs().max(lean[0][1].abs());
    assert!(plain_lean > 0.2 * DEG, "plain lean {}°", plain_lean / DEG);
    for l in lean[1] {
        assert!(
            l.abs() < 0.1 * DEG,
            "lean with bias estimation {}°",
            l / DEG
        );
    }
}

/// 2000 control ticks of sampling, the augmented estimator and the measurement allocate
/// nothing (counted per thread).
#[test]
fn augmented_estimator_allocates_nothing() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    );
    let crane = MountedCrane::new(Crane::paper()).unwrap();
    let mut suite = biased_suite()
        .with_mru_point(Estimator::jib_head_in_ship(&crane))
        .unwrap();
    let settings = EstimatorSettings::paper().with_bias_estimation(Some(BiasSettings::typical()));
    let mut est = Estimator::new(crane, &suite, settings).unwrap();
    let q = SwingState::new(0.05, -0.02, 0.1, 0.0);
    let mut updates = 0;
    let before = counting_alloc::count();
    for k in 0..2000 {
        let t = k as f64 * 0.005;
        let truth = Truth::from_model(&model, t, &q, &[15.0; 3]).unwrap();
        if let Some(r) = suite.sample(t, &truth)
            && let Ok(e) = est.update(&r)
        {
            updates += 1;
            std::hint::black_box(est.measurement(&e, &r));
        }
    }
    let n = counting_alloc::count() - before;
    assert_eq!(n, 0, "{n} allocations");
    assert!(updates > 990, "{updates} updates");
    assert!(est.angle_offset().is_some());
}
