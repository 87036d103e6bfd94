//! Proves that a closed-loop run *with sensors* allocates nothing: `SensorSuite::typical`
//! sampled at every controller sample, the estimator, the forecast across the loop latency,
//! the latency ring and the law, under the test binary's counting global allocator (counts are
//! per thread: the other tests running meanwhile do not disturb them).

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::estimation::EstimatorSettings;
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::SineExcitation;
use ttas::simulation::{measure, Centre, Sample, Sensing, SimConfig, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::counting_alloc;

#[test]
fn closed_loop_with_sensors_allocates_nothing() {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f64>::paper_condition(1).unwrap(),
    );
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    for latency in [0.0, 0.06] {
        let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
        let sensing =
            Sensing::perfect().with_suite(SensorSuite::typical(5), EstimatorSettings::paper());
        let cfg = SimConfig::paper(5.0)
            .unwrap()
            .with_sensing(sensing)
            .with_loop_latency(latency)
            .unwrap();
        let before = counting_alloc::count();
        // The measured run (window from the start) allocates nothing either.
        let m = measure(
            &model,
            &mut law,
            SwingState::new(0.05, 0.03, 0.0, 0.0),
            &cfg,
            Window::at(0.0),
            &mut |_: &Sample<f64>| {},
        )
        .unwrap();
        let n = counting_alloc::count() - before;
        assert_eq!(n, 0, "latency {latency} s: {n} allocations");
        assert!(m.summary(Centre::Zero).unwrap().theta_amplitude.is_finite());
    }
}
