//! The `fmi2…` entry points called in a master's sequence (instantiate, setup, initialise,
//! set/get, step, reset, terminate, free) and the refusals: unknown GUID, Model Exchange, a
//! wrong step size, a fixed parameter after initialisation, the unsupported calls.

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
    model_variables(model)
        .into_iter()
        .find(|v| v.name == name)
        .unwrap()
        .vr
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
    initialise(c);
    // After initialisation the winches hold the first command.
    assert_eq!(get(c, Model::Plant, &["T1", "T2", "T3"]), vec![30.0; 3]);
    assert_eq!(set(c, Model::Plant, "payload_mass", 30.0), FMI2_ERROR);
    assert_eq!(set(c, Model::Plant, "theta", 0.1), FMI2_ERROR); // an output
    let mut t = 0.0;
    let mut first = Vec::new();
    for k in 0..50 {
        assert_eq!(unsafe { fmi2DoStep(c, t, 0.02, 1) }, FMI2_OK);
        t = 0.02 * f64::from(k + 1);
        first.push(get(c, Model::Plant, &["theta", "psi", "F_R"]));
    }
    assert!(first.last().unwrap()[0].abs() > 1e-4);
    assert_eq!(unsafe { fmi2DoStep(c, t, 0.01, 1) }, FMI2_ERROR); // not the sample period
    assert_eq!(unsafe { fmi2DoStep(c, t + 0.5, 0.02, 1) }, FMI2_ERROR); // not the model time
    let mut last = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(c, 2, &mut last) }, FMI2_OK);
    assert!((last - 1.0).abs() < 1e-12);
    let mut s = std::ptr::null_mut();
    assert_eq!(fmi2GetFMUstate(c, &mut s), FMI2_ERROR);
    assert_eq!(fmi2CancelStep(c), FMI2_ERROR);
    // Reset: the same run again.
    unsafe {
        assert_eq!(fmi2Terminate(c), FMI2_OK);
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
