//! Proves that a closed-loop run allocates nothing: the swing model's RHS, the tension law
//! (statics allocation inside), the ODE driver with the model's events, and the sample
//! observer — for the regular sine excitation and for the irregular sea's vessel motion (whose
//! harmonics were built beforehand). The test binary's counting global allocator wraps the system
//! one and counts per thread, so the other tests running meanwhile do not disturb the count.

use ttas::control::{AllocationSettings, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::payload::Payload;
use ttas::ship::VesselMotion;
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{measure, Centre, Integrator, Sample, SimConfig, Window};
use ttas::swing::{HoistProfile, SwingModel, SwingState};

use crate::counting_alloc;

fn run<S: ShipMotionSource<f64>>(ship: S, integrator: Integrator<f64>) -> (usize, f64) {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        ship,
    );
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    let cfg = SimConfig::paper(5.0)
        .unwrap()
        .with_integrator(integrator)
        .unwrap();
    let initial = SwingState::new(0.05, 0.03, 0.0, 0.0);
    let before = counting_alloc::count();
    // The measured run (window from the start) allocates nothing either.
    let m = measure(
        &model,
        &mut law,
        initial,
        &cfg,
        Window::at(0.0),
        &mut |_: &Sample<f64>| {},
    )
    .unwrap();
    let n = counting_alloc::count() - before;
    (n, m.summary(Centre::Zero).unwrap().theta_amplitude)
}

#[test]
fn closed_loop_runs_allocate_nothing() {
    let sine = SineExcitation::<f64>::paper_condition(1).unwrap();
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    let dopri = Integrator::Dopri5 {
        rtol: 1e-8,
        atol: 1e-10,
    };
    let rk4 = Integrator::Rk4 { step: 1e-3 };
    for (name, (n, amp)) in [
        ("sine, Dopri5", run(sine, dopri)),
        ("sine, RK4", run(sine, rk4)),
        ("irregular sea (owned), Dopri5", run(sea.clone(), dopri)),
        ("irregular sea (borrowed), RK4", run(&sea, rk4)),
    ] {
        assert_eq!(n, 0, "{name}: {n} allocations");
        assert!(amp.is_finite(), "{name}: the run produced samples");
    }
}
