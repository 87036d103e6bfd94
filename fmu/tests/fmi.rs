//! The `fmi2…` entry points called in a master's sequence (instantiate, setup, initialise,
//! set/get, step, reset, terminate, free) and the refusals: unknown GUID, Model Exchange, a
//! step that is no whole number of sample periods, a fixed parameter after initialisation,
//! calls outside the states the FMI 2.0 state table allows, the unsupported calls; the
//! communication points of masters far from t = 0 or accumulating `t += h`; the ship inputs
//! against the crate's own plant driven by the same samples; the Jacobi pair against
//! `simulate` with a loop latency of one sample; the FMU states (got, set, serialised into a
//! fresh instance, refused by one of other parameters); the hoist inputs against the crate's
//! linear hoist profile.

use std::ffi::{c_void, CString};
use std::ptr::null;

use ttas_fmu::vars::Model;
use ttas_fmu::*;

fn instantiate(guid: &str, fmu_type: i32) -> *mut c_void {
    let name = CString::new("test").unwrap();
    let guid = CString::new(guid).unwrap();
    let res = CString::new(format!("file://{}/../data", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            0,
        )
    }
}

fn vr(model: Model, name: &str) -> u32 {
    // The tables, built once (building one evaluates the default plant).
    static TABLES: std::sync::OnceLock<[Vec<ttas_fmu::vars::Var>; 2]> = std::sync::OnceLock::new();
    let tables = TABLES.get_or_init(|| {
        [
            model_variables(Model::Plant),
            model_variables(Model::Controller),
        ]
    });
    let table = &tables[usize::from(model == Model::Controller)];
    table.iter().find(|v| v.name == name).unwrap().vr
}

fn get(c: *mut c_void, model: Model, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(model, n)).collect();
    let mut out = vec![0.0; vrs.len()];
    assert_eq!(
        unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
        FMI2_OK
    );
    out
}

fn set(c: *mut c_void, model: Model, name: &str, x: f64) -> Fmi2Status {
    let r = [vr(model, name)];
    unsafe { fmi2SetReal(c, r.as_ptr(), 1, [x].as_ptr()) }
}

/// Reset, the commands `cmd` on every line, and initialisation.
fn reinitialise(c: *mut c_void, cmd: f64) {
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    for i in 1..=3 {
        assert_eq!(set(c, Model::Plant, &format!("T{i}_cmd"), cmd), FMI2_OK);
    }
    initialise(c);
}

fn initialise(c: *mut c_void) {
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 60.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
    }
}

#[test]
fn plant_sequence_reset_and_refusals() {
    assert!(instantiate("{not-a-guid}", FMI2_COSIMULATION).is_null());
    assert!(instantiate(Model::Plant.guid(), 0).is_null()); // Model Exchange
    let c = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    assert!(!c.is_null());
    for i in 1..=3 {
        assert_eq!(set(c, Model::Plant, &format!("T{i}_cmd"), 30.0), FMI2_OK);
    }
    // Outputs before initialisation: refused (FMI 2.0 allows fmi2GetReal from Initialization
    // Mode on), and the instance is then in the error state until fmi2Reset.
    let theta = [vr(Model::Plant, "theta")];
    let mut x = [0.0];
    assert_eq!(
        unsafe { fmi2GetReal(c, theta.as_ptr(), 1, x.as_mut_ptr()) },
        FMI2_ERROR
    );
    assert_eq!(
        unsafe { fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) },
        FMI2_ERROR
    );
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    for i in 1..=3 {
        assert_eq!(set(c, Model::Plant, &format!("T{i}_cmd"), 30.0), FMI2_OK);
    }
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.02, 1) }, FMI2_ERROR); // not initialised
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    for i in 1..=3 {
        assert_eq!(set(c, Model::Plant, &format!("T{i}_cmd"), 30.0), FMI2_OK);
    }
    initialise(c);
    // After initialisation the winches hold the first command.
    assert_eq!(get(c, Model::Plant, &["T1", "T2", "T3"]), vec![30.0; 3]);
    assert_eq!(set(c, Model::Plant, "payload_mass", 30.0), FMI2_ERROR);
    reinitialise(c, 30.0);
    assert_eq!(set(c, Model::Plant, "theta", 0.1), FMI2_ERROR); // an output
    reinitialise(c, 30.0);
    let mut t = 0.0;
    let mut first = Vec::new();
    for k in 0..50 {
        assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
        t = 0.02 * f64::from(k + 1);
        first.push(get(c, Model::Plant, &["theta", "psi", "F_R"]));
    }
    assert!(first.last().unwrap()[0].abs() > 1e-4);
    let mut last = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(c, 2, &mut last) }, FMI2_OK);
    assert!((last - 1.0).abs() < 1e-12);
    assert_eq!(unsafe { fmi2DoStep(c, t, 0.03, 1) }, FMI2_ERROR); // 1.5 sample periods
                                                                  // In the error state: outputs still readable, stepping and terminating refused.
    assert_eq!(get(c, Model::Plant, &["theta"]).len(), 1);
    assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_ERROR);
    assert_eq!(unsafe { fmi2Terminate(c) }, FMI2_ERROR);
    assert_eq!(unsafe { fmi2GetRealStatus(c, 2, &mut last) }, FMI2_ERROR);
    reinitialise(c, 30.0);
    assert_eq!(unsafe { fmi2DoStep(c, 0.5, 0.02, 1) }, FMI2_ERROR); // not the model time
    reinitialise(c, 30.0);
    // The FMU state is supported: got and freed (the round trips: below).
    let mut s = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(c, &mut s) }, FMI2_OK);
    assert!(!s.is_null());
    assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut s) }, FMI2_OK);
    assert!(s.is_null());
    reinitialise(c, 30.0);
    assert_eq!(fmi2CancelStep(c), FMI2_ERROR);
    // Reset: the same run again.
    unsafe {
        assert_eq!(fmi2Reset(c), FMI2_OK);
    }
    for i in 1..=3 {
        set(c, Model::Plant, &format!("T{i}_cmd"), 30.0);
    }
    initialise(c);
    t = 0.0;
    for (k, want) in first.iter().enumerate() {
        assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
        t = 0.02 * (k + 1) as f64;
        assert_eq!(&get(c, Model::Plant, &["theta", "psi", "F_R"]), want);
    }
    unsafe { fmi2FreeInstance(c) };
    unsafe { fmi2FreeInstance(std::ptr::null_mut()) };
    assert_eq!(
        unsafe { fmi2DoStep(std::ptr::null_mut(), 0.0, 0.02, 1) },
        FMI2_ERROR
    );
}

#[test]
fn jonswap_plant_reads_its_resource_and_a_slack_rope_discards() {
    let c = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    let r = [vr(Model::Plant, "excitation")];
    assert_eq!(
        unsafe { fmi2SetInteger(c, r.as_ptr(), 1, [4].as_ptr()) },
        FMI2_OK
    );
    initialise(c);
    let mut t = 0.0;
    for k in 0..100 {
        assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
        t = 0.02 * f64::from(k + 1);
    }
    let ship = get(c, Model::Plant, &["ship_rx", "ship_ry"]);
    assert!(ship.iter().any(|a| a.abs() > 1e-4), "{ship:?}");
    unsafe { fmi2FreeInstance(c) };

    // Pulling far beyond the weight: the hoist rope goes slack inside a step.
    let c = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    initialise(c);
    let mut status = FMI2_OK;
    t = 0.0;
    for i in 1..=3 {
        set(c, Model::Plant, &format!("T{i}_cmd"), 1000.0);
    }
    for k in 0..200 {
        status = unsafe { fmi2DoStep(c, t, 0.02, 1) };
        if status != FMI2_OK {
            break;
        }
        t = 0.02 * f64::from(k + 1);
    }
    assert_eq!(status, FMI2_DISCARD);
    let mut terminated = 0;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(c, 3, &mut terminated) },
        FMI2_OK
    );
    assert_eq!(terminated, 1);
    let flags = [vr(Model::Plant, "flags")];
    let mut f = [0];
    assert_eq!(
        unsafe { fmi2GetInteger(c, flags.as_ptr(), 1, f.as_mut_ptr()) },
        FMI2_OK
    );
    assert_eq!(f[0] & 1, 1);
    // Step Failed: the status functions and fmi2Terminate are allowed, fmi2DoStep is not.
    assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_ERROR);
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn controller_outputs_follow_the_law() {
    let c = instantiate(Model::Controller.guid(), FMI2_COSIMULATION);
    let law = [vr(Model::Controller, "law")];
    assert_eq!(
        unsafe { fmi2SetInteger(c, law.as_ptr(), 1, [1].as_ptr()) },
        FMI2_OK
    ); // pretension
    assert_eq!(set(c, Model::Controller, "pretension", 42.0), FMI2_OK);
    initialise(c);
    assert_eq!(
        get(c, Model::Controller, &["T1_cmd", "T2_cmd", "T3_cmd"]),
        vec![42.0; 3]
    );
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.02, 1) }, FMI2_OK);
    assert_eq!(get(c, Model::Controller, &["T1_cmd"]), vec![42.0]);
    assert_eq!(fmi2GetBoolean(c, null(), 0, std::ptr::null_mut()), FMI2_OK);
    // A non-finite input: the law's fallback command, with a warning (not OK).
    assert_eq!(set(c, Model::Controller, "theta_dot", f64::NAN), FMI2_OK);
    assert_eq!(unsafe { fmi2DoStep(c, 0.02, 0.02, 1) }, FMI2_WARNING);
    assert_eq!(get(c, Model::Controller, &["T1_cmd"]), vec![42.0]);
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    // An invalid law is refused at the end of initialisation, with the FMU still usable.
    assert_eq!(
        unsafe { fmi2SetInteger(c, law.as_ptr(), 1, [9].as_ptr()) },
        FMI2_OK
    );
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_ERROR);
        fmi2FreeInstance(c);
    }
}

fn set_int(c: *mut c_void, model: Model, name: &str, x: i32) -> Fmi2Status {
    let r = [vr(model, name)];
    unsafe { fmi2SetInteger(c, r.as_ptr(), 1, [x].as_ptr()) }
}

/// A plant at `start` with 30 N on every line, stepped at the communication points `points`
/// (each step from one point to the next); `theta, psi, F_R` after every step.
fn plant_run(start: f64, points: &[f64]) -> Vec<[f64; 3]> {
    let c = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    for i in 1..=3 {
        set(c, Model::Plant, &format!("T{i}_cmd"), 30.0);
    }
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
    }
    let mut out = Vec::new();
    for w in points.windows(2) {
        let s = unsafe { fmi2DoStep(c, w[0], w[1] - w[0], 1) };
        assert_eq!(s, FMI2_OK, "step at {} of {}", w[0], w[1] - w[0]);
        let v = get(c, Model::Plant, &["theta", "psi", "F_R"]);
        out.push([v[0], v[1], v[2]]);
    }
    unsafe { fmi2FreeInstance(c) };
    out
}

#[test]
fn masters_far_from_zero_accumulating_times_or_taking_several_samples_are_accepted() {
    // The model's time is k·sample_period whatever the master's rounding: the same run.
    let grid: Vec<f64> = (0..=1000).map(|k| f64::from(k) * 0.02).collect();
    let reference = plant_run(0.0, &grid);
    // FMPy's points: start + k·h (at 1e6 s the step sizes are 0.02 ± 1.2e-10 s).
    let far: Vec<f64> = (0..=1000).map(|k| 1e6 + f64::from(k) * 0.02).collect();
    assert!(far.windows(2).any(|w| w[1] - w[0] != 0.02));
    assert_eq!(plant_run(1e6, &far), reference);
    // A master accumulating t += 0.02 over 10 000 steps (2e-11 s off by step 9 169).
    let mut acc = vec![0.0];
    for _ in 0..10_000 {
        let t = *acc.last().unwrap() + 0.02;
        acc.push(t);
    }
    let accumulated = plant_run(0.0, &acc);
    assert_eq!(accumulated.len(), 10_000);
    assert_eq!(accumulated[..1000], reference[..]);
    // Four samples per communication step (FMPy's default output interval, 0.08 s): the
    // states at the communication points are those of the 0.02 s run.
    let coarse: Vec<f64> = (0..=250).map(|k| f64::from(k) * 0.08).collect();
    let four = plant_run(0.0, &coarse);
    for (k, x) in four.iter().enumerate() {
        assert_eq!(*x, reference[4 * k + 3], "communication point {}", k + 1);
    }
    // The controller takes n samples of its law with the inputs held.
    let c = instantiate(Model::Controller.guid(), FMI2_COSIMULATION);
    initialise(c);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.08, 1) }, FMI2_OK);
    assert_eq!(unsafe { fmi2DoStep(c, 0.08, 0.08, 1) }, FMI2_OK);
    assert_eq!(unsafe { fmi2DoStep(c, 0.16, 0.05, 1) }, FMI2_ERROR);
    unsafe { fmi2FreeInstance(c) };
}

/// The crate's plant of the C ABI's defaults (`ttas_plant_params_default`) over `ship`.
fn crate_plant<S: ttas::ship::ShipMotionSource<f64>>(ship: S) -> ttas::simulation::Plant<f64, S> {
    use ttas::simulation::{Integrator, Plant, SimConfig};
    let model = ttas::swing::SwingModel::new(
        ttas::crane::Crane::paper(),
        ttas::payload::Payload::new(25.0, 9.8).unwrap(),
        ttas::swing::HoistProfile::constant(1.2).unwrap(),
        ship,
    );
    let config = SimConfig::paper(1e5)
        .and_then(|c| {
            c.with_integrator(Integrator::Dopri5 {
                rtol: 1e-8,
                atol: 1e-10,
            })
        })
        .unwrap()
        .with_winch(ttas::swing::WinchParams::new(0.1, 1000.0).unwrap());
    Plant::new(model, ttas::swing::SwingState::zeros(), &config).unwrap()
}

#[test]
fn ship_inputs_equal_the_crates_held_motion_and_approach_the_recorded_motion() {
    use ttas::ship::{HeldMotion, RecordedMotion, ShipMotion, ShipMotionSource};
    // A recorded motion (10 Hz samples of a roll/pitch sine with heave) sampled at the
    // communication points, as a vessel FMU would send it.
    let times: Vec<f64> = (0..=300).map(|k| f64::from(k) * 0.1).collect();
    let values: Vec<[f64; 6]> = times
        .iter()
        .map(|&t| {
            let s = (std::f64::consts::PI / 3.0 * t).sin();
            [0.05 * s, 0.1 * s, 0.0, 0.0, 0.0, 0.3 * (0.8 * t).sin()]
        })
        .collect();
    let rec = RecordedMotion::from_samples(times, values).unwrap();
    let sample = |t: f64| ShipMotion::from_channels(&rec.channels(t));
    let names = vars_of_ship_inputs();
    let put = |c: *mut c_void, m: &ShipMotion<f64>| {
        let v = [
            m.angle,
            m.angle_rate,
            m.angle_acc,
            m.translation.position,
            m.translation.velocity,
            m.translation.acceleration,
        ];
        for (k, name) in names.iter().enumerate() {
            assert_eq!(set(c, Model::Plant, name, v[k / 3][k % 3]), FMI2_OK);
        }
    };
    let steps = 1000;
    let c = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    assert_eq!(set_int(c, Model::Plant, "excitation", 5), FMI2_OK);
    for i in 1..=3 {
        set(c, Model::Plant, &format!("T{i}_cmd"), 30.0);
    }
    put(c, &sample(0.0));
    initialise(c);
    let mut fmu = Vec::new();
    for k in 0..steps {
        let t = f64::from(k) * 0.02;
        put(c, &sample(t));
        assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
        fmu.push(get(c, Model::Plant, &["theta", "psi", "F_R", "ship_ry"]));
    }
    unsafe { fmi2FreeInstance(c) };
    // The crate's plant over a HeldMotion given the same samples: bit for bit.
    let mut held = crate_plant(HeldMotion::new(0.0, sample(0.0)));
    held.reset(None).unwrap();
    let mut recorded = crate_plant(rec.clone());
    let (mut worst_theta, mut worst_psi) = (0.0_f64, 0.0_f64);
    for (k, got) in fmu.iter().enumerate() {
        let t = held.time();
        held.update_ship(|ship| ship.set(t, sample(t))).unwrap();
        held.step([30.0; 3]).unwrap();
        recorded.step([30.0; 3]).unwrap();
        let (h, r) = (held.sample(), recorded.sample());
        let ship = held.ship().ship_motion(held.time());
        assert_eq!(
            *got,
            vec![h.swing[0], h.swing[1], h.hoist_tension, ship.angle.y],
            "step {k}"
        );
        worst_theta = worst_theta.max((h.swing[0] - r.swing[0]).abs());
        worst_psi = worst_psi.max((h.swing[1] - r.swing[1]).abs());
    }
    let swing = fmu.iter().map(|x| x[0].abs()).fold(0.0, f64::max);
    eprintln!(
        "held samples vs the recorded motion's spline over {steps} steps: max |dtheta| = \
         {worst_theta:.3e} rad, max |dpsi| = {worst_psi:.3e} rad (max |theta| = {swing:.3e} rad)"
    );
    // The second-order hold's error per 20 ms is the third-order term |q'''| tau^3/6 of the
    // motion; the lightly damped swing it drives differed by 0.3 % of its amplitude when
    // measured (3.3e-4 of 0.108 rad). The bound, 1 %, catches a broken hold (holding the angle
    // alone is off by the whole swing).
    assert!(swing > 1e-3);
    assert!(worst_theta < 1e-2 * swing && worst_psi < 1e-2 * swing);
}

fn vars_of_ship_inputs() -> Vec<String> {
    ttas_fmu::vars::ship_input_vars()
        .into_iter()
        .map(|v| v.0)
        .collect()
}

#[test]
fn the_jacobi_pair_equals_simulate_with_one_sample_of_loop_latency() {
    use ttas::control::{
        AirDamping, AllocationSettings, PlantModel, TensionLaw, Tracking, TrackingGains,
    };
    use ttas::simulation::{simulate, Sample, SimConfig};
    let settings = AllocationSettings::new(
        PlantModel::new(
            ttas::payload::Payload::new(25.0, 9.8).unwrap(),
            ttas::crane::Crane::paper(),
        ),
        ttas::statics::TensionBounds::uniform(5.0, 150.0, 0.0).unwrap(),
        0.3,
        20.0,
    )
    .unwrap();
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let laws: [(i32, Box<dyn TensionLaw<f64>>); 2] = [
        (3, Box::new(AirDamping::new(settings, 60.0).unwrap())),
        (4, Box::new(Tracking::new(settings, gains, 0.02).unwrap())),
    ];
    let steps = 1500;
    for (law_code, mut law) in laws {
        let model = ttas::swing::SwingModel::new(
            ttas::crane::Crane::paper(),
            ttas::payload::Payload::new(25.0, 9.8).unwrap(),
            ttas::swing::HoistProfile::constant(1.2).unwrap(),
            ttas::ship::SineExcitation::paper_condition(1).unwrap(),
        );
        let config = SimConfig::paper(f64::from(steps) * 0.02)
            .unwrap()
            .with_loop_latency(0.02)
            .unwrap();
        let mut samples: Vec<Sample<f64>> = Vec::new();
        simulate(
            &model,
            law.as_mut(),
            ttas::swing::SwingState::zeros(),
            &config,
            &mut |s: &Sample<f64>| samples.push(*s),
        )
        .unwrap();
        // The FMU pair under a fixed-step Jacobi master.
        let p = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
        let c = instantiate(Model::Controller.guid(), FMI2_COSIMULATION);
        assert_eq!(set_int(c, Model::Controller, "law", law_code), FMI2_OK);
        let meas: Vec<String> = ttas_fmu::vars::measurement_vars()
            .into_iter()
            .map(|v| v.0)
            .collect();
        let cmds = ["T1_cmd", "T2_cmd", "T3_cmd"];
        let link = |from: *mut c_void, fm: Model, to: *mut c_void, tm: Model, names: &[&str]| {
            let v = get(from, fm, names);
            for (n, x) in names.iter().zip(v) {
                assert_eq!(set(to, tm, n, x), FMI2_OK);
            }
        };
        let meas: Vec<&str> = meas.iter().map(String::as_str).collect();
        for x in [p, c] {
            unsafe {
                assert_eq!(fmi2SetupExperiment(x, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
                assert_eq!(fmi2EnterInitializationMode(x), FMI2_OK);
            }
        }
        link(p, Model::Plant, c, Model::Controller, &meas);
        link(c, Model::Controller, p, Model::Plant, &cmds);
        for x in [p, c] {
            assert_eq!(unsafe { fmi2ExitInitializationMode(x) }, FMI2_OK);
        }
        for k in 0..steps {
            let t = f64::from(k) * 0.02;
            let m = get(p, Model::Plant, &meas);
            let u = get(c, Model::Controller, &cmds);
            for (n, x) in meas.iter().zip(m) {
                set(c, Model::Controller, n, x);
            }
            for (n, x) in cmds.iter().zip(u) {
                set(p, Model::Plant, n, x);
            }
            assert_eq!(unsafe { fmi2DoStep(p, t, 0.02, 1) }, FMI2_OK);
            assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
            let s = &samples[k as usize + 1];
            let want = vec![s.swing[0], s.swing[1], s.hoist_tension, s.tensions[0]];
            assert_eq!(
                get(p, Model::Plant, &["theta", "psi", "F_R", "T1"]),
                want,
                "law {law_code}, step {k}"
            );
        }
        unsafe {
            fmi2FreeInstance(p);
            fmi2FreeInstance(c);
        }
    }
}

/// The plant and controller FMUs under a Jacobi master (as `the_jacobi_pair_…`), stepped from
/// `from` to `to` (step indices of 0.02 s); `theta, psi, F_R, T1` after each step.
fn jacobi(p: *mut c_void, c: *mut c_void, from: u32, to: u32) -> Vec<Vec<f64>> {
    let meas: Vec<String> = ttas_fmu::vars::measurement_vars()
        .into_iter()
        .map(|v| v.0)
        .collect();
    let meas: Vec<&str> = meas.iter().map(String::as_str).collect();
    let cmds = ["T1_cmd", "T2_cmd", "T3_cmd"];
    (from..to)
        .map(|k| {
            let t = f64::from(k) * 0.02;
            let m = get(p, Model::Plant, &meas);
            let u = get(c, Model::Controller, &cmds);
            for (n, x) in meas.iter().zip(m) {
                set(c, Model::Controller, n, x);
            }
            for (n, x) in cmds.iter().zip(u) {
                set(p, Model::Plant, n, x);
            }
            assert_eq!(unsafe { fmi2DoStep(p, t, 0.02, 1) }, FMI2_OK, "step {k}");
            assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK, "step {k}");
            get(p, Model::Plant, &["theta", "psi", "F_R", "T1"])
        })
        .collect()
}

/// A plant and a controller of law `law`, initialised and linked (the plant's `mass`).
fn pair(law: i32, mass: f64) -> (*mut c_void, *mut c_void) {
    let p = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    let c = instantiate(Model::Controller.guid(), FMI2_COSIMULATION);
    assert_eq!(set_int(c, Model::Controller, "law", law), FMI2_OK);
    assert_eq!(set(p, Model::Plant, "payload_mass", mass), FMI2_OK);
    initialise(p);
    initialise(c);
    (p, c)
}

/// The serialised bytes of the FMU state `s` of `c`.
fn serialise(c: *mut c_void, s: *mut c_void) -> Vec<u8> {
    let mut size = 0;
    assert_eq!(
        unsafe { fmi2SerializedFMUstateSize(c, s, &mut size) },
        FMI2_OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr().cast(), size) },
        FMI2_OK
    );
    bytes
}

/// Run to t = 17.3 s, get both FMUs' states, run to 60 s, set them, run again: the same
/// outputs bit for bit (`==` on the values: no NaN in them); the same through serialised states
/// deserialised into fresh instances; a serialised state refused by an instance of other
/// parameters and by the other FMU; for the tracking law (with memory) and air damping.
#[test]
fn fmu_states_replay_the_run_in_the_same_and_fresh_instances() {
    for law in [4, 3] {
        let (p, c) = pair(law, 25.0);
        jacobi(p, c, 0, 865);
        let (mut sp, mut sc) = (std::ptr::null_mut(), std::ptr::null_mut());
        unsafe {
            assert_eq!(fmi2GetFMUstate(p, &mut sp), FMI2_OK);
            assert_eq!(fmi2GetFMUstate(c, &mut sc), FMI2_OK);
        }
        let later = jacobi(p, c, 865, 3000);
        unsafe {
            assert_eq!(fmi2SetFMUstate(p, sp), FMI2_OK);
            assert_eq!(fmi2SetFMUstate(c, sc), FMI2_OK);
        }
        assert_eq!(jacobi(p, c, 865, 3000), later, "law {law}: set state");
        // Serialised, into fresh instances of the same parameters (just instantiated: the
        // state brings the rest).
        let (bp, bc) = (serialise(p, sp), serialise(c, sc));
        let fp = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
        let fc = instantiate(Model::Controller.guid(), FMI2_COSIMULATION);
        assert_eq!(set_int(fc, Model::Controller, "law", law), FMI2_OK);
        let (mut dp, mut dc) = (std::ptr::null_mut(), std::ptr::null_mut());
        unsafe {
            assert_eq!(
                fmi2DeSerializeFMUstate(fp, bp.as_ptr().cast(), bp.len(), &mut dp),
                FMI2_OK
            );
            assert_eq!(
                fmi2DeSerializeFMUstate(fc, bc.as_ptr().cast(), bc.len(), &mut dc),
                FMI2_OK
            );
            assert_eq!(fmi2SetFMUstate(fp, dp), FMI2_OK);
            assert_eq!(fmi2SetFMUstate(fc, dc), FMI2_OK);
        }
        assert_eq!(jacobi(fp, fc, 865, 3000), later, "law {law}: deserialised");
        // Refused: another payload mass, the other FMU's bytes, damaged bytes.
        let other = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
        let mut x = std::ptr::null_mut();
        // After fmi2Reset (out of the error state of the last refusal) with `mass`.
        let refused = |inst: *mut c_void, mass: f64, bytes: &[u8], x: &mut *mut c_void| unsafe {
            assert_eq!(fmi2Reset(inst), FMI2_OK);
            assert_eq!(set(inst, Model::Plant, "payload_mass", mass), FMI2_OK);
            fmi2DeSerializeFMUstate(inst, bytes.as_ptr().cast(), bytes.len(), x)
        };
        assert_eq!(refused(other, 30.0, &bp, &mut x), FMI2_ERROR);
        assert_eq!(refused(other, 25.0, &bc, &mut x), FMI2_ERROR); // the controller's
        let mut damaged = bp.clone();
        let last = damaged.len() - 1;
        damaged[last] ^= 0x40;
        assert_eq!(refused(other, 25.0, &damaged, &mut x), FMI2_ERROR);
        assert!(x.is_null());
        // The same bytes into the same parameters: accepted.
        assert_eq!(refused(other, 25.0, &bp, &mut x), FMI2_OK);
        assert_eq!(unsafe { fmi2FreeFMUstate(other, &mut x) }, FMI2_OK);
        // A plant state into the controller: refused.
        assert_eq!(unsafe { fmi2SetFMUstate(c, sp) }, FMI2_ERROR);
        unsafe {
            for (inst, mut s) in [(p, sp), (fp, dp), (fc, dc)] {
                assert_eq!(fmi2FreeFMUstate(inst, &mut s), FMI2_OK);
            }
            assert_eq!(fmi2Reset(c), FMI2_OK);
            assert_eq!(fmi2FreeFMUstate(c, &mut sc), FMI2_OK);
            for inst in [p, c, fp, fc, other] {
                fmi2FreeInstance(inst);
            }
        }
    }
}

/// A state got before `fmi2Reset` and new parameters: set, it brings its own parameters back
/// (the plant built again) and the run continues as it would have.
#[test]
fn a_state_set_after_a_reset_brings_its_parameters() {
    let p = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    for i in 1..=3 {
        set(p, Model::Plant, &format!("T{i}_cmd"), 30.0);
    }
    initialise(p);
    let step = |p: *mut c_void, k: u32| {
        assert_eq!(
            unsafe { fmi2DoStep(p, f64::from(k) * 0.02, 0.02, 1) },
            FMI2_OK
        );
        get(p, Model::Plant, &["theta", "psi", "F_R", "payload_mass"])
    };
    for k in 0..100 {
        step(p, k);
    }
    let mut s = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(p, &mut s) }, FMI2_OK);
    let later: Vec<_> = (100..200).map(|k| step(p, k)).collect();
    reinitialise(p, 10.0);
    assert_eq!(set(p, Model::Plant, "payload_mass", 40.0), FMI2_ERROR); // fixed now
    assert_eq!(unsafe { fmi2Reset(p) }, FMI2_OK);
    assert_eq!(set(p, Model::Plant, "payload_mass", 40.0), FMI2_OK);
    initialise(p);
    assert_eq!(unsafe { fmi2SetFMUstate(p, s) }, FMI2_OK);
    let again: Vec<_> = (100..200).map(|k| step(p, k)).collect();
    assert_eq!(again, later);
    assert_eq!(later[0][3], 25.0);
    unsafe {
        assert_eq!(fmi2FreeFMUstate(p, &mut s), FMI2_OK);
        fmi2FreeInstance(p);
    }
}

/// `hoist = 1`: the hoist inputs set at each communication point to the samples of
/// `HoistProfile::linear(1.2, −0.05)` give the crate's plant of that profile to the rounding of
/// `l0 = l_k − l̇_k t_k` (1.2 to an ulp at 22 of the first 500 points): the hoist length within
/// an ulp, the swing within 1e-12 rad (measured: 2.2e-16 m and 5.6e-17 rad; the bound is far
/// below a modelling difference, ~1e-4 rad for a one-step change of command, and far above
/// rounding).
#[test]
fn the_hoist_inputs_follow_the_crates_linear_profile() {
    use ttas::swing::HoistProfile;
    let profile = HoistProfile::linear(1.2, -0.05).unwrap();
    let model = ttas::swing::SwingModel::new(
        ttas::crane::Crane::paper(),
        ttas::payload::Payload::new(25.0, 9.8).unwrap(),
        profile,
        ttas::ship::SineExcitation::paper_condition(1).unwrap(),
    );
    let mut reference = crate_plant(ttas::ship::SineExcitation::paper_condition(1).unwrap());
    reference
        .update_model(|pm| pm.set_hoist(*model.hoist()))
        .unwrap();
    reference.reset(None).unwrap();
    let c = instantiate(Model::Plant.guid(), FMI2_COSIMULATION);
    assert_eq!(set_int(c, Model::Plant, "hoist", 1), FMI2_OK);
    for i in 1..=3 {
        set(c, Model::Plant, &format!("T{i}_cmd"), 30.0);
    }
    set(c, Model::Plant, "hoist_l_in", 1.2);
    set(c, Model::Plant, "hoist_l_dot_in", -0.05);
    initialise(c);
    assert_eq!(
        get(c, Model::Plant, &["hoist_l", "hoist_l_dot"]),
        vec![1.2, -0.05]
    );
    let (mut worst_theta, mut worst_l) = (0.0_f64, 0.0_f64);
    for k in 0..500 {
        let t = f64::from(k) * 0.02;
        let [l, rate, _] = profile.at(reference.time());
        set(c, Model::Plant, "hoist_l_in", l);
        set(c, Model::Plant, "hoist_l_dot_in", rate);
        assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
        reference.step([30.0; 3]).unwrap();
        let got = get(c, Model::Plant, &["theta", "hoist_l"]);
        let s = reference.sample();
        worst_theta = worst_theta.max((got[0] - s.swing[0]).abs());
        worst_l = worst_l.max((got[1] - s.hoist_length).abs());
    }
    eprintln!(
        "hoist inputs vs the crate's linear profile over 10 s: max |dl| = {worst_l:.1e} m, \
         max |dtheta| = {worst_theta:.1e} rad"
    );
    assert!(worst_l <= 1e-15, "{worst_l:e}");
    assert!(worst_theta <= 1e-12, "{worst_theta:e}");
    assert!((reference.sample().hoist_length - 0.7).abs() < 1e-12);
    // An input out of range: the step refused with fmi2Error.
    set(c, Model::Plant, "hoist_l_in", 0.0);
    assert_eq!(unsafe { fmi2DoStep(c, 10.0, 0.02, 1) }, FMI2_ERROR);
    unsafe { fmi2FreeInstance(c) };
}
