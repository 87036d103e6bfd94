//! How crane software embeds `ttas`: the 50 Hz control task in one generic function, run for
//! `f32` and `f64`, with fixed-size types only and no allocation inside the loop (a counting
//! global allocator checks it, counting per thread: the test harness's own threads allocate
//! while the example runs as a test, and those allocations are not the loop's). Each step
//! does what the crane's control task does:
//!
//! ```text
//! 1. read the sensors       rope angles/rates, ship motion (MRU), hoist, tagline encoders and
//!                           load cells → ttas::control::Measurement
//! 2. call the tension law   Tracking::command(&measurement) → three tension set points
//! 3. write the set points   to the winch drives (here: the simulated plant's held command)
//! ```
//!
//! The "sensors" read a plant simulated alongside (`SwingWithWinches`: swing, hoist rope, three
//! winches with lag), stepped by classical RK4 over each 20 ms sample.
//!
//! ```sh
//! cargo run --release --example embed_realtime
//! ```
//!
//! Latency percentiles, pacing and CSVs: `cargo run --release -p ttas-cli -- embed-bench`;
//! error handling and the no_std build: `docs/embedding.md`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use ttas::control::{AllocationSettings, Measurement, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::ode::{ExplicitRk, Stepper};
use ttas::payload::Payload;
use ttas::ship::SineExcitation;
use ttas::simulation::SimError;
use ttas::swing::{HoistProfile, SwingModel, SwingState, SwingWithWinches};
use ttas::swing::{WinchParams, WinchState, TENSION};
use ttas::{lit, to_f64, Scalar};

/// Counts allocations (and reallocations) made through the global allocator, per thread.
struct Counting;

thread_local! {
    /// Allocations so far on this thread (const-initialised: touching it never allocates).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: during thread teardown the slot may be gone; such allocations are not ours.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// Allocations so far on the calling thread.
fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards every call unchanged to `System`, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

/// 10 s at 50 Hz from θ = 5°, ψ = −3° in Condition 2: returns the largest |θ|, |ψ| [deg] over
/// the last 5 s and the allocations made inside the loop.
fn control_loop<T: Scalar>() -> Result<(f64, u64), ttas::Error> {
    // Set-up (may allocate; runs once at start-up).
    let ts: T = lit(0.02);
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(lit(1.2))?,
        SineExcitation::<T>::paper_condition(2)?,
    );
    let winch = WinchParams::new(lit(0.1), lit(1000.0))?;
    let mut plant = SwingWithWinches {
        model,
        winch,
        command: [T::zero(); 3],
    };
    let mut rk4 = ExplicitRk::<T, 7, 4>::rk4(lit(0.005))?;
    let mut law = Tracking::new(
        AllocationSettings::paper(),
        TrackingGains::default_for(lit(0.1), ts)?,
        ts,
    )?;
    let mut y = WinchState::<T>::zeros();
    y[0] = lit(5f64.to_radians());
    y[1] = lit((-3f64).to_radians());
    let (mut t, mut late_swing) = (T::zero(), 0.0_f64);

    // The loop: fixed-size values only, no allocation from here on.
    let before = allocations();
    for k in 1..=500_u32 {
        // 1. Sensors (here: the simulated plant, perfect sensors).
        let swing = SwingState::new(y[0], y[1], y[2], y[3]);
        let tensions = [y[TENSION], y[TENSION + 1], y[TENSION + 2]];
        let m = Measurement::perfect(&plant.model, t, &swing, &tensions)?;
        // 2. The law (infallible; bounded, finite tensions). 3. Write the set points.
        plant.command = law.command(&m);
        // The simulated world: RK4 over [t, t + ts], landing exactly on the next sample.
        let t_next = ts * lit::<T>(f64::from(k));
        rk4.reset(); // the held command changed: forget the cached derivative
        while t < t_next {
            rk4.step(&plant, &mut t, &mut y, t_next)
                .map_err(SimError::from)?;
        }
        if k > 250 {
            late_swing = late_swing.max(to_f64(y[0]).abs()).max(to_f64(y[1]).abs());
        }
    }
    Ok((late_swing.to_degrees(), allocations() - before))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (swing32, alloc32) = control_loop::<f32>()?;
    let (swing64, alloc64) = control_loop::<f64>()?;
    println!("f32: max swing over 5-10 s {swing32:.4}°, allocations in the loop {alloc32}");
    println!("f64: max swing over 5-10 s {swing64:.4}°, allocations in the loop {alloc64}");
    if alloc32 + alloc64 > 0 {
        return Err("the control loop allocated".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `cargo test --examples` runs the example once.
    #[test]
    fn runs() {
        super::main().expect("the example runs without allocating");
    }

    /// The counter sees an allocation made on this thread (so `runs` could fail), and none
    /// made by another thread meanwhile (so the harness's threads cannot make it fail).
    #[test]
    fn the_counter_is_per_thread() {
        use std::sync::atomic::{AtomicU8, Ordering};
        use std::sync::Arc;
        let before = super::allocations();
        let v = std::hint::black_box(vec![1u8; 16]);
        assert!(super::allocations() > before && v.len() == 16);
        // 0: wait, 1: allocate now, 2: done. Waiting on an atomic (yielding) allocates nothing.
        let state = Arc::new(AtomicU8::new(0));
        let other = {
            let state = Arc::clone(&state);
            std::thread::spawn(move || {
                while state.load(Ordering::Acquire) == 0 {
                    std::thread::yield_now();
                }
                let v: Vec<Vec<u8>> = (0..100).map(|k| vec![0u8; k + 1]).collect();
                state.store(2, Ordering::Release);
                v.len()
            })
        };
        let before = super::allocations();
        state.store(1, Ordering::Release);
        while state.load(Ordering::Acquire) != 2 {
            std::thread::yield_now();
        }
        let after = super::allocations();
        assert_eq!(
            after, before,
            "another thread's allocations were counted here"
        );
        assert_eq!(other.join().expect("thread"), 100);
    }
}
