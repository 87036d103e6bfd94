//! The C ABI called as a C program calls it: no allocation in the per-sample calls (a counting
//! global allocator), status codes and last-error messages, NULL handling, reset, statics,
//! the JONSWAP and recorded ship motions, plant states (saved, restored, serialised) and the
//! hoist input.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

use ttas_ffi::*;

/// Counts the allocations of the calling thread (a const-initialised thread-local without a
/// destructor: reading it does not allocate), so the test harness's threads do not count.
struct Counting;
thread_local! {
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}
fn allocations() -> u64 {
    ALLOCS.with(Cell::get)
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;
static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn last_error() -> String {
    let mut buf = [0 as std::ffi::c_char; 512];
    let mut needed = 0usize;
    unsafe { ttas_last_error_message(buf.as_mut_ptr(), buf.len(), &mut needed) };
    let s = unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_str()
        .unwrap()
        .to_owned();
    assert_eq!(needed, s.len() + 1);
    s
}

fn params() -> TtasPlantParams {
    let mut p = std::mem::MaybeUninit::<TtasPlantParams>::uninit();
    assert_eq!(
        unsafe { ttas_plant_params_default(p.as_mut_ptr()) },
        TtasStatus::TTAS_OK
    );
    unsafe { p.assume_init() }
}

fn controller_params() -> TtasControllerParams {
    let mut p = std::mem::MaybeUninit::<TtasControllerParams>::uninit();
    assert_eq!(
        unsafe { ttas_controller_params_default(p.as_mut_ptr()) },
        TtasStatus::TTAS_OK
    );
    unsafe { p.assume_init() }
}

fn new_plant(p: &TtasPlantParams) -> Result<*mut TtasPlant, (TtasStatus, String)> {
    let mut h = null_mut();
    match unsafe { ttas_plant_new(p, &mut h) } {
        TtasStatus::TTAS_OK => Ok(h),
        s => {
            assert!(h.is_null());
            Err((s, last_error()))
        }
    }
}

#[test]
fn step_update_and_output_do_not_allocate() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    for law in [
        TTAS_LAW_NONE,
        TTAS_LAW_PRETENSION,
        TTAS_LAW_LINE_DAMPER,
        TTAS_LAW_AIR_DAMPING,
        TTAS_LAW_TRACKING,
    ] {
        let pp = params();
        let created = allocations();
        let plant = new_plant(&pp).unwrap();
        // The counter sees this thread's allocations (the handle is one).
        assert!(allocations() > created);
        let mut cp = controller_params();
        cp.law = law;
        let mut ctl = null_mut();
        assert_eq!(
            unsafe { ttas_controller_new(&cp, &mut ctl) },
            TtasStatus::TTAS_OK
        );
        let mut meter = null_mut();
        assert_eq!(unsafe { ttas_meter_new(&mut meter) }, TtasStatus::TTAS_OK);
        let mut m = TtasMeasurement::default();
        let mut o = TtasPlantOutput::default();
        let mut cmd = [0.0; 3];
        let mut summary = TtasSwingSummary::default();
        let mut saved = null_mut();
        assert_eq!(
            unsafe { ttas_plant_state_save(plant, &mut saved) },
            TtasStatus::TTAS_OK
        );
        let before = allocations();
        for _ in 0..500 {
            unsafe {
                // A hoist input that holds the length (rate 0: the same profile).
                assert_eq!(ttas_plant_set_hoist(plant, 1.2, 0.0), TtasStatus::TTAS_OK);
                assert_eq!(ttas_meter_push(meter, &o), TtasStatus::TTAS_OK);
                assert_eq!(ttas_meter_summary(meter, &mut summary), TtasStatus::TTAS_OK);
                assert_eq!(ttas_plant_measurement(plant, &mut m), TtasStatus::TTAS_OK);
                assert_eq!(
                    ttas_controller_update(ctl, &m, cmd.as_mut_ptr()),
                    TtasStatus::TTAS_OK
                );
                assert_eq!(
                    ttas_plant_step(plant, pp.sample_period, cmd.as_ptr(), &mut o),
                    TtasStatus::TTAS_OK
                );
                assert_eq!(ttas_plant_output(plant, &mut o), TtasStatus::TTAS_OK);
            }
        }
        // The general state: its dimension, a copy, a reset into it (nothing allocated).
        let (mut dim, mut y) = (0usize, [0.0; 4]);
        unsafe {
            assert_eq!(ttas_plant_state_dim(plant, &mut dim), TtasStatus::TTAS_OK);
            assert_eq!(
                ttas_plant_state_get(plant, y.as_mut_ptr(), y.len()),
                TtasStatus::TTAS_OK
            );
            assert_eq!(
                ttas_plant_reset_state(plant, y.as_ptr(), dim),
                TtasStatus::TTAS_OK
            );
        }
        assert_eq!(
            unsafe { ttas_plant_reset(plant, null()) },
            TtasStatus::TTAS_OK
        );
        assert_eq!(unsafe { ttas_controller_reset(ctl) }, TtasStatus::TTAS_OK);
        assert_eq!(
            unsafe { ttas_plant_state_restore(plant, saved) },
            TtasStatus::TTAS_OK
        );
        let after = allocations();
        unsafe { ttas_plant_state_free(saved) };
        assert_eq!(summary.samples, 500);
        unsafe { ttas_meter_free(meter) };
        assert_eq!(after, before, "{law:?}: {} allocations", after - before);
        assert!((o.t - 10.0).abs() < 1e-12 && o.theta.is_finite());
        if law != TTAS_LAW_NONE {
            assert!(
                o.command.iter().all(|&c| c >= 5.0 - 1e-9),
                "{law:?}: {:?}",
                o.command
            );
        }
        unsafe {
            ttas_controller_free(ctl);
            ttas_plant_free(plant);
        }
    }
}

#[test]
fn errors_are_status_codes_with_messages() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let mut h = null_mut();
    assert_eq!(
        unsafe { ttas_plant_new(null(), &mut h) },
        TtasStatus::TTAS_ERR_NULL
    );
    assert!(last_error().contains("params"));
    assert_eq!(
        unsafe { ttas_plant_new(&params(), null_mut()) },
        TtasStatus::TTAS_ERR_NULL
    );
    let mut p = params();
    p.payload_mass = -1.0;
    let (s, msg) = new_plant(&p).unwrap_err();
    assert_eq!(s, TtasStatus::TTAS_ERR_INVALID);
    assert!(msg.contains("mass") && msg.contains("-1"), "{msg}");
    let mut p = params();
    p.ship.condition = 4;
    let (_, msg) = new_plant(&p).unwrap_err();
    assert!(msg.contains("condition"), "{msg}");
    let mut p = params();
    p.initial_deg[1] = 85.0;
    let (s, msg) = new_plant(&p).unwrap_err();
    assert_eq!(s, TtasStatus::TTAS_ERR_INVALID);
    assert_eq!(
        msg,
        "key `initial.psi_deg`: expected a number in [-80, 80], got 85"
    );
    let mut p = params();
    p.initial_deg[0] = f64::INFINITY;
    assert_eq!(new_plant(&p).unwrap_err().0, TtasStatus::TTAS_ERR_INVALID);

    let plant = new_plant(&params()).unwrap();
    let mut o = TtasPlantOutput::default();
    let cmd = [20.0; 3];
    assert_eq!(
        unsafe { ttas_plant_step(plant, 0.01, cmd.as_ptr(), &mut o) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert!(last_error().contains("dt"));
    assert_eq!(
        unsafe { ttas_plant_step(plant, 0.02, null(), &mut o) },
        TtasStatus::TTAS_ERR_NULL
    );
    assert_eq!(
        unsafe { ttas_plant_step(null_mut(), 0.02, cmd.as_ptr(), &mut o) },
        TtasStatus::TTAS_ERR_NULL
    );
    // Pulling the payload up slackens the hoist rope: the plant stops at the crossing (the
    // winches ramp at 1000 N/s, so F_R falls through 0 inside an interval) with a flag, then
    // refuses to step until reset.
    let big = [1e3; 3];
    let mut stopped = false;
    for k in 0..200 {
        let c = if k < 10 { &cmd } else { &big };
        assert_eq!(
            unsafe { ttas_plant_step(plant, 0.02, c.as_ptr(), &mut o) },
            TtasStatus::TTAS_OK
        );
        if o.flags & TTAS_FLAG_SLACK_ROPE != 0 {
            stopped = true;
            break;
        }
    }
    assert!(stopped && o.hoist_tension.abs() < 1e-6, "{o:?}");
    assert_eq!(
        unsafe { ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o) },
        TtasStatus::TTAS_ERR_STOPPED
    );
    let bad = [f64::INFINITY, 0.0, 0.0, 0.0];
    assert_eq!(
        unsafe { ttas_plant_reset(plant, bad.as_ptr()) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert_eq!(
        unsafe { ttas_plant_reset(plant, null()) },
        TtasStatus::TTAS_OK
    );
    assert_eq!(
        unsafe { ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o) },
        TtasStatus::TTAS_OK
    );
    unsafe { ttas_plant_free(plant) };

    let mut cp = controller_params();
    cp.t_min = 200.0;
    let mut c = null_mut();
    assert_eq!(
        unsafe { ttas_controller_new(&cp, &mut c) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert!(c.is_null() && !last_error().is_empty());
    let cp = controller_params();
    assert_eq!(
        unsafe { ttas_controller_new(&cp, &mut c) },
        TtasStatus::TTAS_OK
    );
    // Garbage in: an error code, or a finite command within the bounds; never NaN with OK.
    let m = TtasMeasurement {
        swing: [f64::NAN; 4],
        line_rate: [f64::NAN; 3],
        ..TtasMeasurement::default()
    };
    let mut out = [0.0; 3];
    let s = unsafe { ttas_controller_update(c, &m, out.as_mut_ptr()) };
    assert!(
        s != TtasStatus::TTAS_OK || out.iter().all(|x| (5.0..=150.0).contains(x)),
        "{s:?} {out:?}"
    );
    unsafe { ttas_controller_free(c) };

    // A small buffer: truncated, NUL-terminated, TTAS_ERR_BUFFER, the full length reported.
    assert_eq!(
        unsafe { ttas_controller_new(null(), &mut c) },
        TtasStatus::TTAS_ERR_NULL
    );
    let mut small = [1 as std::ffi::c_char; 4];
    let mut needed = 0;
    assert_eq!(
        unsafe { ttas_last_error_message(small.as_mut_ptr(), 4, &mut needed) },
        TtasStatus::TTAS_ERR_BUFFER
    );
    assert_eq!(small[3], 0);
    assert!(needed > 4);
}

#[test]
fn plant_equals_the_crates_plant_and_the_other_ship_motions_run() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    // JONSWAP through the bundled RAO table: the same motion as the crate's paper sea.
    let mut p = params();
    p.ship.kind = TTAS_SHIP_JONSWAP;
    let plant = new_plant(&p).unwrap();
    let paper = ttas::ship::VesselMotion::<f64>::paper_irregular(1146).unwrap();
    let mut o = TtasPlantOutput::default();
    let cmd = [20.0; 3];
    for _ in 0..100 {
        assert_eq!(
            unsafe { ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o) },
            TtasStatus::TTAS_OK
        );
    }
    use ttas::ship::ShipMotionSource;
    let want = paper.ship_motion(o.t);
    assert_eq!(o.ship_angle, [want.angle.x, want.angle.y, want.angle.z]);
    assert!(o.ship_angle.iter().any(|a| a.abs() > 1e-4));
    unsafe { ttas_plant_free(plant) };

    // Recorded motion: a slow roll, linear in time.
    let times: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
    let values: Vec<f64> = times
        .iter()
        .flat_map(|&t| [0.01 * t, 0.0, 0.0, 0.0, 0.0, 0.0])
        .collect();
    let mut p = params();
    p.ship.kind = TTAS_SHIP_RECORDED;
    p.ship.record_times = times.as_ptr();
    p.ship.record_values = values.as_ptr();
    p.ship.record_len = times.len();
    let plant = new_plant(&p).unwrap();
    for _ in 0..50 {
        unsafe { ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o) };
    }
    assert!((o.ship_angle[0] - 0.01).abs() < 1e-9, "{:?}", o.ship_angle);
    unsafe { ttas_plant_free(plant) };
    p.ship.record_len = 1;
    assert_eq!(new_plant(&p).unwrap_err().0, TtasStatus::TTAS_ERR_INVALID);
}

#[test]
fn statics_of_the_hanging_payload() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let mut m = TtasMeasurement::default();
    let plant = new_plant(&params()).unwrap();
    unsafe { ttas_plant_measurement(plant, &mut m) };
    let mut o = TtasPlantOutput::default();
    unsafe { ttas_plant_output(plant, &mut o) };
    unsafe { ttas_plant_free(plant) };
    // Exits: the payload minus each line's length along its direction (points from the
    // payload towards the exit).
    let exits: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| o.payload_position[j] + o.line_length[i] * o.line_direction[i][j])
    });
    let input = TtasStaticsInput {
        jib_head: o.jib_head,
        payload: o.payload_position,
        exits,
        mass: 25.0,
        gravity: 9.8,
        t_min: 5.0,
        t_max: 150.0,
        hoist_min: 0.0,
        f_des: [0.0; 3],
        mean_tension: 20.0,
    };
    let mut r = TtasStaticsResult::default();
    assert_eq!(
        unsafe { ttas_statics_solve(&input, &mut r) },
        TtasStatus::TTAS_OK
    );
    assert_eq!(r.feasible, 1, "{r:?}");
    assert!(r.hoist_lo < r.hoist && r.hoist < r.hoist_hi, "{r:?}");
    assert!(r.tensions.iter().all(|t| (5.0..=150.0).contains(t)));
    let bad = TtasStaticsInput {
        mass: f64::NAN,
        ..input
    };
    assert_eq!(
        unsafe { ttas_statics_solve(&bad, &mut r) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert_eq!(
        unsafe { ttas_statics_solve(null(), &mut r) },
        TtasStatus::TTAS_ERR_NULL
    );
}

#[test]
fn out_of_range_enums_are_refused_and_success_clears_the_message() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    for kind in [5, -1, i32::MAX, i32::MIN] {
        let mut p = params();
        p.ship.kind = kind;
        let (s, msg) = new_plant(&p).unwrap_err();
        assert_eq!(s, TtasStatus::TTAS_ERR_INVALID);
        assert!(
            msg.contains("ship.kind") && msg.contains(&kind.to_string()),
            "{msg}"
        );
        // The next successful call clears the message.
        let plant = new_plant(&params()).unwrap();
        assert_eq!(last_error(), "");
        unsafe { ttas_plant_free(plant) };
    }
    for law in [5, -1, 100] {
        let mut cp = controller_params();
        cp.law = law;
        let mut c = null_mut();
        assert_eq!(
            unsafe { ttas_controller_new(&cp, &mut c) },
            TtasStatus::TTAS_ERR_INVALID
        );
        assert!(c.is_null());
        let msg = last_error();
        assert!(
            msg.contains("law") && msg.contains(&law.to_string()),
            "{msg}"
        );
    }
    // Messages are sentences, not Rust debug output.
    let plant = new_plant(&params()).unwrap();
    let mut o = TtasPlantOutput::default();
    for _ in 0..200 {
        unsafe { ttas_plant_step(plant, 0.02, [1e3; 3].as_ptr(), &mut o) };
        if o.flags & TTAS_FLAG_SLACK_ROPE != 0 {
            break;
        }
    }
    assert_eq!(
        unsafe { ttas_plant_step(plant, 0.02, [20.0; 3].as_ptr(), &mut o) },
        TtasStatus::TTAS_ERR_STOPPED
    );
    let msg = last_error();
    assert!(
        msg.starts_with("the plant stopped at t = ") && msg.contains("hoist rope went slack"),
        "{msg}"
    );
    assert!(!msg.contains('{') && !msg.contains("Some("), "{msg}");
    unsafe { ttas_plant_free(plant) };
}

#[test]
fn a_controller_sampled_at_another_period_is_refused() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let mut pp = params();
    pp.sample_period = 0.01;
    let plant = new_plant(&pp).unwrap();
    let cp = controller_params(); // 0.02 s
    let mut ctl = null_mut();
    assert_eq!(
        unsafe { ttas_controller_new(&cp, &mut ctl) },
        TtasStatus::TTAS_OK
    );
    let mut m = TtasMeasurement::default();
    let mut cmd = [0.0; 3];
    let mut statuses = Vec::new();
    let mut msg = String::new();
    for _ in 0..2 {
        unsafe {
            ttas_plant_measurement(plant, &mut m);
            statuses.push(ttas_controller_update(ctl, &m, cmd.as_mut_ptr()));
            msg = last_error();
            ttas_plant_step(plant, 0.01, cmd.as_ptr(), null_mut());
        }
    }
    assert_eq!(
        statuses,
        [TtasStatus::TTAS_OK, TtasStatus::TTAS_ERR_INVALID]
    );
    assert!(msg.contains("0.01 s") && msg.contains("0.02 s"), "{msg}");
    // After a reset the controller starts a new run at any time.
    assert_eq!(unsafe { ttas_controller_reset(ctl) }, TtasStatus::TTAS_OK);
    assert_eq!(
        unsafe { ttas_controller_update(ctl, &m, cmd.as_mut_ptr()) },
        TtasStatus::TTAS_OK
    );
    unsafe {
        ttas_controller_free(ctl);
        ttas_plant_free(plant);
    }
}

#[test]
fn the_margin_is_always_finite_and_the_statics_of_an_infeasible_state_too() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let plant = new_plant(&params()).unwrap();
    let mut o = TtasPlantOutput::default();
    for _ in 0..100 {
        unsafe { ttas_plant_step(plant, 0.02, [20.0; 3].as_ptr(), &mut o) };
        assert!(o.margin.is_finite());
        assert_eq!(o.flags & TTAS_FLAG_NO_MARGIN, 0);
    }
    unsafe { ttas_plant_free(plant) };
    // Bounds no allocation meets: infeasible, every field finite.
    let input = TtasStaticsInput {
        jib_head: [0.0, 0.0, 1.0],
        payload: [0.0, 0.0, 0.0],
        exits: [[1.0, 0.0, 0.5], [-0.5, 0.866, 0.5], [-0.5, -0.866, 0.5]],
        mass: 25.0,
        gravity: 9.8,
        t_min: 5.0,
        t_max: 150.0,
        hoist_min: 1000.0, // four times the weight: no tagline tensions reach it
        f_des: [0.0; 3],
        mean_tension: f64::NAN,
    };
    let mut r = TtasStaticsResult::default();
    assert_eq!(
        unsafe { ttas_statics_solve(&input, &mut r) },
        TtasStatus::TTAS_OK
    );
    assert_eq!(r.feasible, 0, "{r:?}");
    for x in [r.hoist_lo, r.hoist_hi, r.hoist, r.lambda, r.margin]
        .into_iter()
        .chain(r.tensions)
    {
        assert!(x.is_finite(), "{r:?}");
    }
}

#[test]
fn an_input_driven_ship_is_held_with_constant_acceleration() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let mut p = params();
    p.ship.kind = TTAS_SHIP_INPUT;
    let plant = new_plant(&p).unwrap();
    let motion = TtasShipMotion {
        angle: [0.01, 0.02, 0.0],
        angle_rate: [0.1, -0.05, 0.0],
        angle_acc: [-0.2, 0.1, 0.0],
        position: [0.0, 0.0, 0.5],
        velocity: [0.0, 0.0, 0.2],
        acceleration: [0.0, 0.0, -0.3],
    };
    assert_eq!(
        unsafe { ttas_plant_set_ship_motion(plant, &motion) },
        TtasStatus::TTAS_OK
    );
    let mut o = TtasPlantOutput::default();
    assert_eq!(
        unsafe { ttas_plant_step(plant, 0.02, [20.0; 3].as_ptr(), &mut o) },
        TtasStatus::TTAS_OK
    );
    // After one step of τ = 0.02 s, the extrapolated sample (tolerance: rounding, 1e-15).
    let tau = 0.02;
    let want = 0.01 + 0.1 * tau + 0.5 * -0.2 * tau * tau;
    assert!((o.ship_angle[0] - want).abs() < 1e-15, "{:?}", o.ship_angle);
    assert!((o.ship_velocity[2] - (0.2 - 0.3 * tau)).abs() < 1e-15);
    assert_eq!(o.ship_angle_acc, [-0.2, 0.1, 0.0]);
    // Invalid motions and other ship kinds are refused.
    let bad = TtasShipMotion {
        angle: [2.0, 0.0, 0.0],
        ..motion
    };
    assert_eq!(
        unsafe { ttas_plant_set_ship_motion(plant, &bad) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert!(last_error().contains("ship.angle.x"));
    let nan = TtasShipMotion {
        velocity: [f64::NAN, 0.0, 0.0],
        ..motion
    };
    assert_eq!(
        unsafe { ttas_plant_set_ship_motion(plant, &nan) },
        TtasStatus::TTAS_ERR_INVALID
    );
    unsafe { ttas_plant_free(plant) };
    let plant = new_plant(&params()).unwrap();
    assert_eq!(
        unsafe { ttas_plant_set_ship_motion(plant, &motion) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert!(last_error().contains("TTAS_SHIP_INPUT"));
    unsafe { ttas_plant_free(plant) };
    // A meter before any sample: an error, not NaN.
    let mut meter = null_mut();
    unsafe { ttas_meter_new(&mut meter) };
    let mut s = TtasSwingSummary::default();
    assert_eq!(
        unsafe { ttas_meter_summary(meter, &mut s) },
        TtasStatus::TTAS_ERR_INVALID
    );
    unsafe { ttas_meter_free(meter) };
}

/// Steps `plant` under `ctl` `n` times; the outputs after every step.
fn closed_loop(plant: *mut TtasPlant, ctl: *mut TtasController, n: usize) -> Vec<TtasPlantOutput> {
    let mut m = TtasMeasurement::default();
    let mut o = TtasPlantOutput::default();
    let mut cmd = [0.0; 3];
    (0..n)
        .map(|_| unsafe {
            assert_eq!(ttas_plant_measurement(plant, &mut m), TtasStatus::TTAS_OK);
            assert_eq!(
                ttas_controller_update(ctl, &m, cmd.as_mut_ptr()),
                TtasStatus::TTAS_OK
            );
            assert_eq!(
                ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o),
                TtasStatus::TTAS_OK
            );
            o
        })
        .collect()
}

/// Run to 17.3 s, save, run to 60 s, restore, run again: the same outputs bit for bit
/// (`TtasPlantOutput` compared with `==`: no NaN in them); the same from the serialised state
/// in a fresh plant; refused into a plant of other parameters; bytes truncated or corrupted
/// refused; the clone of a plant steps as the plant.
#[test]
fn a_saved_state_replays_the_run_in_the_same_and_a_fresh_plant() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let pp = params();
    let mut cp = controller_params();
    cp.law = TTAS_LAW_TRACKING;
    let plant = new_plant(&pp).unwrap();
    let mut ctl = null_mut();
    assert_eq!(
        unsafe { ttas_controller_new(&cp, &mut ctl) },
        TtasStatus::TTAS_OK
    );
    closed_loop(plant, ctl, 865);
    let (mut saved, mut ctl_saved, mut twin) = (null_mut(), null_mut(), null_mut());
    unsafe {
        assert_eq!(
            ttas_plant_state_save(plant, &mut saved),
            TtasStatus::TTAS_OK
        );
        assert_eq!(
            ttas_controller_clone(ctl, &mut ctl_saved),
            TtasStatus::TTAS_OK
        );
        assert_eq!(ttas_plant_clone(plant, &mut twin), TtasStatus::TTAS_OK);
    }
    let later = closed_loop(plant, ctl, 2135);
    assert!((later.last().unwrap().t - 60.0).abs() < 1e-9);
    let replay = |target: *mut TtasPlant| {
        let mut c = null_mut();
        assert_eq!(
            unsafe { ttas_controller_clone(ctl_saved, &mut c) },
            TtasStatus::TTAS_OK
        );
        let got = closed_loop(target, c, 2135);
        unsafe { ttas_controller_free(c) };
        got
    };
    assert_eq!(
        unsafe { ttas_plant_state_restore(plant, saved) },
        TtasStatus::TTAS_OK
    );
    assert_eq!(replay(plant), later);
    assert_eq!(replay(twin), later);
    // Serialised: the size first, then the bytes; deserialised into a fresh plant.
    let mut needed = 0;
    assert_eq!(
        unsafe { ttas_plant_state_serialize(saved, null_mut(), 0, &mut needed) },
        TtasStatus::TTAS_ERR_BUFFER
    );
    let mut bytes = vec![0u8; needed];
    assert_eq!(
        unsafe { ttas_plant_state_serialize(saved, bytes.as_mut_ptr(), bytes.len(), &mut needed) },
        TtasStatus::TTAS_OK
    );
    assert_eq!(&bytes[..8], b"TTASSTAT");
    eprintln!("a plant state serialises to {} bytes", bytes.len());
    let mut back = null_mut();
    assert_eq!(
        unsafe { ttas_plant_state_deserialize(bytes.as_ptr(), bytes.len(), &mut back) },
        TtasStatus::TTAS_OK
    );
    let fresh = new_plant(&pp).unwrap();
    assert_eq!(
        unsafe { ttas_plant_state_restore(fresh, back) },
        TtasStatus::TTAS_OK
    );
    assert_eq!(replay(fresh), later);
    // Other parameters: refused, the plant unchanged.
    let mut other = pp;
    other.payload_mass = 30.0;
    let other = new_plant(&other).unwrap();
    let mut before = TtasPlantOutput::default();
    unsafe { ttas_plant_output(other, &mut before) };
    assert_eq!(
        unsafe { ttas_plant_state_restore(other, back) },
        TtasStatus::TTAS_ERR_INVALID
    );
    assert!(
        last_error().contains("other parameters"),
        "{}",
        last_error()
    );
    let mut after = TtasPlantOutput::default();
    unsafe { ttas_plant_output(other, &mut after) };
    assert_eq!(before, after);
    // Damaged bytes: each refused with a message, no handle.
    let mut flipped = bytes.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 1;
    let mut version = bytes.clone();
    version[8] = 9;
    for (bad, what) in [
        (&bytes[..bytes.len() - 3], "too few"),
        (&flipped[..], "checksum"),
        (&version[..], "format version 9"),
        (&b"not a state"[..], "TTASSTAT"),
        (&b"TTAS"[..], "too few"),
        (&[0u8; 64][..], "TTASSTAT"),
    ] {
        let mut h = null_mut();
        assert_eq!(
            unsafe { ttas_plant_state_deserialize(bad.as_ptr(), bad.len(), &mut h) },
            TtasStatus::TTAS_ERR_INVALID
        );
        assert!(h.is_null());
        assert!(last_error().contains(what), "{what}: {}", last_error());
    }
    unsafe {
        for p in [plant, twin, fresh, other] {
            ttas_plant_free(p);
        }
        ttas_plant_state_free(saved);
        ttas_plant_state_free(back);
        ttas_plant_state_free(null_mut());
        ttas_controller_free(ctl);
        ttas_controller_free(ctl_saved);
    }
}

/// The hoist input held as `l(t) = l_k + l̇_k (t − t_k)`: driven with the samples of
/// `HoistProfile::linear(1.2, −0.05)`, the plant follows the crate's plant of that profile;
/// out-of-range inputs refused.
#[test]
fn the_hoist_input_follows_a_linear_profile() {
    use ttas::simulation::{Integrator, Plant, SimConfig};
    use ttas::swing::{HoistProfile, SwingModel, SwingState, WinchParams};
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let profile = HoistProfile::linear(1.2, -0.05).unwrap();
    let model = SwingModel::new(
        ttas::crane::Crane::paper(),
        ttas::payload::Payload::new(25.0, 9.8).unwrap(),
        profile,
        ttas::ship::SineExcitation::paper_condition(1).unwrap(),
    );
    let config = SimConfig::paper(1e5)
        .and_then(|c| {
            c.with_integrator(Integrator::Dopri5 {
                rtol: 1e-8,
                atol: 1e-10,
            })
        })
        .unwrap()
        .with_winch(WinchParams::new(0.1, 1000.0).unwrap());
    let mut reference = Plant::new(model, SwingState::zeros(), &config).unwrap();
    let plant = new_plant(&params()).unwrap();
    let mut o = TtasPlantOutput::default();
    let cmd = [30.0; 3];
    let (mut worst_theta, mut worst_hoist) = (0.0_f64, 0.0_f64);
    for _ in 0..500 {
        let [l, rate, _] = profile.at(reference.time());
        unsafe {
            assert_eq!(ttas_plant_set_hoist(plant, l, rate), TtasStatus::TTAS_OK);
            assert_eq!(
                ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o),
                TtasStatus::TTAS_OK
            );
        }
        reference.step(cmd).unwrap();
        let s = reference.sample();
        assert_eq!(o.t, s.t);
        worst_theta = worst_theta.max((o.theta - s.swing[0]).abs());
        worst_hoist = worst_hoist.max((o.hoist[0] - s.hoist_length).abs());
    }
    eprintln!("hoist input vs the crate's linear profile over 10 s: max |dl| = {worst_hoist:.1e} m, max |dtheta| = {worst_theta:.1e} rad");
    // The profile through (t_k, l_k) stores l0 = l_k + 0.05 t_k, 1.2 to an ulp (2.2e-16 m):
    // the lengths agree to that ulp, the swing to its effect (measured: 2.2e-16 m, 5.6e-17
    // rad). The bound 1e-12 rad is far below a modelling difference (a one-step change of
    // command moves theta by ~1e-4 rad) and far above the rounding.
    assert!(worst_hoist <= 1e-15, "{worst_hoist:e}");
    assert!(worst_theta <= 1e-12, "{worst_theta:e}");
    assert!((o.hoist[0] - 0.7).abs() < 1e-12 && o.hoist[1] == -0.05);
    for (l, rate) in [(0.0, 0.0), (f64::NAN, 0.0), (1.2, 1e3), (2e3, 0.0)] {
        assert_eq!(
            unsafe { ttas_plant_set_hoist(plant, l, rate) },
            TtasStatus::TTAS_ERR_INVALID
        );
    }
    unsafe { ttas_plant_free(plant) };
}

/// Damaged states never panic: 3000 copies of a serialised state with a few body bytes changed
/// (the checksum written again, so the body reaches the decoder) are refused or, when they
/// decode and fit the plant, restored and stepped; every call returns a status.
#[test]
fn damaged_state_bytes_are_refused_or_stepped_never_a_panic() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let p = params();
    let mut plant = build_plant(&p).unwrap();
    for _ in 0..20 {
        plant.step(0.02, [25.0; 3]).unwrap();
    }
    let good = plant.save_state().to_bytes().unwrap();
    let body_at = 38 + "TtasPlant".len();
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let (mut decoded, mut restored) = (0, 0);
    for _ in 0..3000 {
        let mut bytes = good.clone();
        for _ in 0..1 + next() % 3 {
            let i = body_at + (next() as usize) % (bytes.len() - body_at);
            bytes[i] = next() as u8;
        }
        let sum = Fnv::default().bytes(&bytes[body_at..]).finish();
        bytes[body_at - 8..body_at].copy_from_slice(&sum.to_le_bytes());
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let Ok(state) = TtasPlantState::from_bytes(&bytes) else {
                return (false, false);
            };
            let mut target = plant.clone();
            if target.restore_state(&state).is_err() {
                return (true, false);
            }
            for _ in 0..5 {
                if target.step(0.02, [25.0; 3]).is_err() {
                    break;
                }
                let _ = target.output();
            }
            (true, true)
        }));
        let (d, r) = outcome.expect("a damaged state made the plant panic");
        decoded += usize::from(d);
        restored += usize::from(r);
    }
    eprintln!("damaged states: {decoded} of 3000 decoded, {restored} restored and stepped");
    assert!(restored > 0);
}
