//! The plant FMU built from its `plant_spec` string parameter (the whole plant description):
//! the rigid payload of `cli/scenarios/rigid_pipe_spool.toml` and a point mass on a crane
//! other than the paper's (`ffi/tests/spec_crane.toml`) against the C ABI's plant built from
//! the same text (`ttas_ffi::plant_from_spec`) and stepped with the same commands, every
//! output compared bit for bit; the pose and general-state outputs of both models; the FMU
//! state of the rigid body got, set, serialised; a refused description (the parameter
//! unchanged, the instance usable after `fmi2Reset`); the superseded parameters refused when
//! changed; JSON text. (`.ci/fmu_test.py` compares the same FMU with `ttas simulate`'s CSV.)

use std::ffi::{c_void, CStr, CString};

use ttas_fmu::vars::{Model, VarType};
use ttas_fmu::*;

const RIGID: &str = include_str!("../../cli/scenarios/rigid_pipe_spool.toml");
const CRANE: &str = include_str!("../../ffi/tests/spec_crane.toml");

fn instantiate() -> *mut c_void {
    let name = CString::new("spec").unwrap();
    let guid = CString::new(Model::Plant.guid()).unwrap();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_COSIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

fn table() -> &'static [ttas_fmu::vars::Var] {
    static T: std::sync::OnceLock<Vec<ttas_fmu::vars::Var>> = std::sync::OnceLock::new();
    T.get_or_init(|| model_variables(Model::Plant))
}

fn vr(name: &str) -> u32 {
    table().iter().find(|v| v.name == name).unwrap().vr
}

/// Every real output's name, in value-reference order.
fn real_outputs() -> Vec<&'static str> {
    table()
        .iter()
        .filter(|v| v.ty == VarType::Real && v.causality == ttas_fmu::vars::Causality::Output)
        .map(|v| v.name.as_str())
        .collect()
}

fn get(c: *mut c_void, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut out = vec![0.0; vrs.len()];
    assert_eq!(
        unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
        FMI2_OK
    );
    out
}

fn get_int(c: *mut c_void, name: &str) -> i32 {
    let r = [vr(name)];
    let mut x = [0];
    assert_eq!(
        unsafe { fmi2GetInteger(c, r.as_ptr(), 1, x.as_mut_ptr()) },
        FMI2_OK
    );
    x[0]
}

fn set_spec(c: *mut c_void, text: &str) -> Fmi2Status {
    let t = CString::new(text).unwrap();
    let r = [vr("plant_spec")];
    unsafe { fmi2SetString(c, r.as_ptr(), 1, [t.as_ptr()].as_ptr()) }
}

fn get_spec(c: *mut c_void) -> String {
    let r = [vr("plant_spec")];
    let mut p = [std::ptr::null()];
    assert_eq!(
        unsafe { fmi2GetString(c, r.as_ptr(), 1, p.as_mut_ptr()) },
        FMI2_OK
    );
    unsafe { CStr::from_ptr(p[0]) }.to_str().unwrap().to_owned()
}

fn set_commands(c: *mut c_void, cmd: f64) {
    let r: Vec<u32> = (1..=3).map(|i| vr(&format!("T{i}_cmd"))).collect();
    assert_eq!(
        unsafe { fmi2SetReal(c, r.as_ptr(), 3, [cmd; 3].as_ptr()) },
        FMI2_OK
    );
}

/// Sets the real variable `name` to `value`.
fn set_real(c: *mut c_void, name: &str, value: f64) -> Fmi2Status {
    unsafe { fmi2SetReal(c, [vr(name)].as_ptr(), 1, [value].as_ptr()) }
}

/// Sets the integer variable `name` to `value`.
fn set_int(c: *mut c_void, name: &str, value: i32) -> Fmi2Status {
    unsafe { fmi2SetInteger(c, [vr(name)].as_ptr(), 1, [value].as_ptr()) }
}

/// Sets up the experiment from t = 0, enters initialisation (both must succeed) and exits it:
/// the exit's status (where the plant is built).
fn initialise(c: *mut c_void) -> Fmi2Status {
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        fmi2ExitInitializationMode(c)
    }
}

/// An instance of the plant of `text`, initialised with the commands `cmd`.
fn plant_of(text: &str, cmd: f64) -> *mut c_void {
    let c = instantiate();
    assert_eq!(set_spec(c, text), FMI2_OK);
    set_commands(c, cmd);
    assert_eq!(initialise(c), FMI2_OK);
    c
}

/// Steps `k0..k1` of 0.02 s; the real outputs after each.
fn run(c: *mut c_void, k0: u32, k1: u32) -> Vec<Vec<f64>> {
    let names = real_outputs();
    (k0..k1)
        .map(|k| {
            assert_eq!(
                unsafe { fmi2DoStep(c, f64::from(k) * 0.02, 0.02, 1) },
                FMI2_OK
            );
            get(c, &names)
        })
        .collect()
}

/// The C ABI's plant of the same text, stepped with the same held command: the FMU's outputs
/// are its outputs (the same code path: equal bit for bit), the pose outputs its pose (the yaw
/// unwrapped along the run, as `ttas simulate`'s column), the state outputs its state.
fn against_the_c_abi(text: &str, cmd: f64, steps: u32) {
    let c = plant_of(text, cmd);
    let mut reference = ttas_ffi::plant_from_spec(text, ttas_ffi::TTAS_SPEC_TOML, None).unwrap();
    reference.hold([cmd; 3]);
    let names = real_outputs();
    let at = |name: &str| names.iter().position(|n| *n == name).unwrap();
    let mut yaw: Option<f64> = None;
    let dim = reference.state_dim();
    assert_eq!(get_int(c, "state_dim"), dim as i32);
    for (k, fmu) in run(c, 0, steps).into_iter().enumerate() {
        reference.step(0.02, [cmd; 3]).unwrap();
        let o = reference.output();
        let m = ttas_fmu::vars::measurement_to_array(&reference.measurement());
        assert_eq!(fmu[..m.len()], m[..], "measurement, step {k}");
        let extra = ttas_fmu::vars::plant_extra_outputs(&o);
        assert_eq!(
            fmu[at("payload_x")..at("payload_x") + 5],
            extra[..],
            "step {k}"
        );
        assert_eq!(
            fmu[at("payload_vx")..at("payload_vx") + 3],
            o.payload_velocity
        );
        let y = reference.payload_state();
        assert_eq!(
            fmu[at("state_0")..at("state_0") + dim],
            y[..],
            "state, step {k}"
        );
        assert!(fmu[at("state_0") + dim..].iter().all(|x| *x == 0.0));
        let pose = &fmu[at("q_w")..at("q_w") + 11];
        match reference.pose() {
            Some(p) => {
                let unwrapped = yaw.map_or(p.yaw, |prev| ttas::swing::unwrap_angle(prev, p.yaw));
                yaw = Some(unwrapped);
                let want = [
                    p.quaternion[0],
                    p.quaternion[1],
                    p.quaternion[2],
                    p.quaternion[3],
                    unwrapped,
                    p.yaw_rate,
                    p.roll,
                    p.pitch,
                    p.angular_velocity[0],
                    p.angular_velocity[1],
                    p.angular_velocity[2],
                ];
                assert_eq!(pose, want, "pose, step {k}");
                assert_eq!(p.position, o.payload_position); // payload_x..z: the centre of mass
            }
            None => assert_eq!(
                pose,
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            ),
        }
    }
    unsafe { fmi2FreeInstance(c) };
}

/// The rigid pipe spool: 1 s (50 steps; the stiff elastic rope makes longer runs slow in a
/// debug build; `.ci/fmu_test.py` runs the scenario's 20 s against the CLI).
#[test]
fn a_rigid_description_runs_the_rigid_body_as_the_c_abi() {
    against_the_c_abi(RIGID, 20.0, 50);
}

/// A point mass on a crane other than the paper's, a linear hoist and a per-axis sine ship
/// (keys the real parameters cannot carry), 4 s.
#[test]
fn a_point_mass_description_runs_as_the_c_abi() {
    against_the_c_abi(CRANE, 30.0, 200);
    // JSON text (the same tables as objects): the same plant.
    let spec = ttas::spec::PlantSpec::from_text(CRANE, ttas::spec::SpecFormat::Toml).unwrap();
    let json = serde_json::to_string(&spec).unwrap();
    let (a, b) = (plant_of(CRANE, 30.0), plant_of(&json, 30.0));
    assert_eq!(run(a, 0, 20), run(b, 0, 20));
    unsafe {
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
}

/// The rigid body's FMU state: got at 0.5 s, run to 1 s, set, run again: bit-identical; the
/// same through the serialised state in a fresh instance given the same description; refused
/// by an instance of another description and by one of the parameters' plant.
#[test]
fn the_rigid_bodys_fmu_state_replays_the_run() {
    let c = plant_of(RIGID, 20.0);
    run(c, 0, 25);
    let mut s = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(c, &mut s) }, FMI2_OK);
    let later = run(c, 25, 50);
    assert_eq!(unsafe { fmi2SetFMUstate(c, s) }, FMI2_OK);
    assert_eq!(run(c, 25, 50), later);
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
    let fresh = instantiate();
    assert_eq!(set_spec(fresh, RIGID), FMI2_OK);
    let mut d = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh, bytes.as_ptr().cast(), size, &mut d),
            FMI2_OK
        );
        assert_eq!(fmi2SetFMUstate(fresh, d), FMI2_OK);
    }
    assert_eq!(run(fresh, 25, 50), later);
    assert_eq!(get_spec(fresh), RIGID);
    for other in [Some(RIGID.replace("mass = 25.0", "mass = 26.0")), None] {
        let o = instantiate();
        if let Some(text) = &other {
            assert_eq!(set_spec(o, text), FMI2_OK);
        }
        let mut x = std::ptr::null_mut();
        let status = unsafe { fmi2DeSerializeFMUstate(o, bytes.as_ptr().cast(), size, &mut x) };
        assert_eq!(status, FMI2_ERROR);
        assert!(x.is_null());
        unsafe { fmi2FreeInstance(o) };
    }
    unsafe {
        assert_eq!(fmi2FreeFMUstate(c, &mut s), FMI2_OK);
        assert_eq!(fmi2FreeFMUstate(fresh, &mut d), FMI2_OK);
        fmi2FreeInstance(c);
        fmi2FreeInstance(fresh);
    }
}

/// A description the library refuses: `fmi2Error`, the parameter keeps its value, and after
/// `fmi2Reset` a good description runs. A superseded parameter changed from its start: refused
/// at `fmi2ExitInitializationMode`; `hoist = 1` and `excitation = 5` are not superseded.
#[test]
fn a_refused_description_leaves_the_parameter_and_superseded_parameters_are_refused() {
    let c = instantiate();
    assert_eq!(set_spec(c, RIGID), FMI2_OK);
    let bad = RIGID.replace("ea = 1.0e5", "ea = -1.0");
    assert_eq!(set_spec(c, &bad), FMI2_ERROR);
    assert_eq!(get_spec(c), RIGID);
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    assert_eq!(set_spec(c, "[simulation\n"), FMI2_ERROR);
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    assert_eq!(set_spec(c, RIGID), FMI2_OK);
    assert_eq!(set_real(c, "payload_mass", 30.0), FMI2_OK);
    assert_eq!(initialise(c), FMI2_ERROR);
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    // The start value again, and hoist = 1 (the hoist inputs drive the description's plant).
    assert_eq!(set_spec(c, RIGID), FMI2_OK);
    assert_eq!(set_int(c, "hoist", 1), FMI2_OK);
    assert_eq!(set_real(c, "hoist_l_in", 1.25), FMI2_OK);
    set_commands(c, 20.0);
    assert_eq!(initialise(c), FMI2_OK);
    run(c, 0, 2);
    assert_eq!(get(c, &["hoist_l"]), [1.25]);
    assert_eq!(get_int(c, "state_dim"), 13);
    // Fixed after initialisation.
    assert_eq!(set_spec(c, CRANE), FMI2_ERROR);
    // excitation = 5: the ship inputs drive the description's plant in place of its ship.
    assert_eq!(unsafe { fmi2Reset(c) }, FMI2_OK);
    assert_eq!(set_spec(c, RIGID), FMI2_OK);
    assert_eq!(set_int(c, "excitation", 5), FMI2_OK);
    assert_eq!(set_real(c, "ship_rx_in", 0.05), FMI2_OK);
    set_commands(c, 20.0);
    assert_eq!(initialise(c), FMI2_OK);
    run(c, 0, 3);
    // The held roll (no rate): still 0.05 rad, and the description's sine ship is not used.
    assert_eq!(
        get(c, &["ship_rx", "ship_ry", "ship_rx_dot"]),
        [0.05, 0.0, 0.0]
    );
    unsafe { fmi2FreeInstance(c) };
}

/// Without a description the new outputs are the point mass's: the identity attitude, no
/// rotation, the state `[θ, ψ, θ̇, ψ̇]` then zeros.
#[test]
fn the_parameters_plant_has_the_point_mass_pose() {
    let c = instantiate();
    set_commands(c, 30.0);
    assert_eq!(initialise(c), FMI2_OK);
    let names = real_outputs();
    let at = |name: &str| names.iter().position(|n| *n == name).unwrap();
    let last = run(c, 0, 10).pop().unwrap();
    assert_eq!(get_int(c, "state_dim"), 4);
    assert_eq!(last[at("q_w")..at("q_w") + 4], [1.0, 0.0, 0.0, 0.0]);
    let angles = get(c, &["theta", "psi", "theta_dot", "psi_dot"]);
    assert_eq!(last[at("state_0")..at("state_0") + 4], angles[..]);
    assert!(last[at("state_4")..].iter().all(|x| *x == 0.0));
    assert!(last[at("yaw")..at("state_0")].iter().all(|x| *x == 0.0));
    unsafe { fmi2FreeInstance(c) };
}
