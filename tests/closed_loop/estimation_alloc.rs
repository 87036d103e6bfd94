//! Proves that sampling the sensor suite and running the estimators allocate nothing: 2000
//! control ticks of `SensorSuite::sample` + `Estimator::update` + `Estimator::measurement`
//! under the test binary's counting global allocator (counts are per thread: the other tests
//! running meanwhile do not disturb them).

use ttas::crane::{Crane, MountedCrane};
use ttas::estimation::{Estimator, EstimatorSettings};
use ttas::payload::Payload;
use ttas::sensors::{SensorSuite, Truth};
use ttas::ship::SineExcitation;
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::counting_alloc;

#[test]
fn sensors_and_estimators_allocate_nothing() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    );
    let crane = MountedCrane::new(Crane::paper()).unwrap();
    let mut suite = SensorSuite::typical(1)
        .with_mru_point(Estimator::jib_head_in_ship(&crane))
        .unwrap();
    let mut est = Estimator::new(crane, &suite, EstimatorSettings::paper()).unwrap();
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
    assert!(updates > 990, "{updates} updates"); // 100 Hz readings at 200 Hz calls
}
