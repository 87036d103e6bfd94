//! Proves that stepping and the driver's loop allocate nothing: a counting global allocator
//! wraps the system one and counts per thread, so no other test disturbs the count.

use core::convert::Infallible;

use nalgebra::SVector;
use ttas::ode::{
    integrate, Action, Direction, Dopri5, Event, ExplicitRk, OdeSystem, Options, Stepper,
    Tolerances,
};

use crate::common::counting_alloc;

/// Allocations made while running `f`.
fn allocations(f: impl FnOnce()) -> usize {
    let before = counting_alloc::count();
    f();
    counting_alloc::count() - before
}

/// A damped pendulum, 7 states wide like the full swing model (the extra states are passive).
struct Swing;
impl OdeSystem<f64, 7> for Swing {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &SVector<f64, 7>, d: &mut SVector<f64, 7>) -> Result<(), Infallible> {
        d.fill(0.0);
        d[0] = y[1];
        d[1] = -9.81 * y[0].sin() - 0.1 * y[1];
        d[2] = y[3];
        d[3] = -4.0 * y[2];
        Ok(())
    }
}

// One test function only: the counter is global, and the test harness runs tests in parallel
// threads (which allocate).
#[test]
fn stepping_and_the_driver_allocate_nothing() {
    let y0 = SVector::<f64, 7>::from_column_slice(&[0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let samples: Vec<f64> = (0..=500).map(|k| f64::from(k) * 0.02).collect();
    let stops: Vec<f64> = (1..500).map(|k| f64::from(k) * 0.02).collect();
    let opts = Options::new()
        .with_samples(&samples)
        .unwrap()
        .with_stop_times(&stops)
        .unwrap();
    let events = (
        Event::new(
            |_t: f64, y: &SVector<f64, 7>| y[0],
            Direction::Both,
            Action::Continue,
        ),
        Event::new(
            |_t: f64, y: &SVector<f64, 7>| y[2],
            Direction::Rising,
            Action::Continue,
        ),
        Event::new(
            |t: f64, _y: &SVector<f64, 7>| t - 9.5,
            Direction::Rising,
            Action::Stop,
        ),
    );
    let mut dopri = Dopri5::new(Tolerances::new(1e-9, 1e-9).unwrap());
    let mut rk4 = ExplicitRk::rk4(1e-3).unwrap();
    let mut sum = 0.0;

    // The counter sees allocations (otherwise the zero counts below would prove nothing).
    assert!(allocations(|| drop(std::hint::black_box(vec![1_u8; 16]))) >= 1);

    // Warm-up outside the counted region (lazy statics of the runtime, if any).
    let mut y = y0;
    integrate(
        &mut dopri,
        &Swing,
        0.0,
        &mut y,
        0.1,
        &opts,
        &mut |_t: f64, y: &SVector<f64, 7>| sum += y[0],
        &events,
    )
    .unwrap();

    // Raw steps.
    let n = allocations(|| {
        let (mut t, mut y) = (0.0, y0);
        for _ in 0..1000 {
            dopri.step(&Swing, &mut t, &mut y, f64::INFINITY).unwrap();
            let mut out = SVector::zeros();
            dopri.interpolate(&Swing, t, &mut out).unwrap();
        }
        let (mut t, mut y) = (0.0, y0);
        for _ in 0..1000 {
            rk4.step(&Swing, &mut t, &mut y, f64::INFINITY).unwrap();
        }
    });
    assert_eq!(n, 0, "Stepper::step allocated {n} times");

    // Full driver runs with samples, stop times, events (two Continue, one Stop) and a sample
    // callback.
    let mut events_seen = 0;
    let n = allocations(|| {
        for stepper in 0..2 {
            let mut y = y0;
            let mut obs = |_t: f64, y: &SVector<f64, 7>| sum += y[0];
            let out = if stepper == 0 {
                integrate(
                    &mut dopri, &Swing, 0.0, &mut y, 10.0, &opts, &mut obs, &events,
                )
            } else {
                integrate(
                    &mut rk4, &Swing, 0.0, &mut y, 10.0, &opts, &mut obs, &events,
                )
            }
            .unwrap();
            if (out.t - 9.5).abs() < 1e-9 {
                events_seen += 1;
            }
        }
    });
    assert_eq!(n, 0, "the driver allocated {n} times");
    assert_eq!(events_seen, 2, "both runs must stop at the t = 9.5 event");
    assert!(sum.is_finite());
}
