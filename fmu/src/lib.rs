//! FMI 2.0 Co-Simulation FMUs of the `ttas` crate: `ttas_plant` (the closed loop's plant,
//! [`ttas::simulation::Plant`] through the C ABI crate `ttas-ffi`) and `ttas_controller` (the
//! crate's tension laws). One shared library exports the `fmi2…` functions for both; it is
//! copied into each FMU as `binaries/linux64/<modelIdentifier>.so` and tells the two apart by
//! the GUID passed to `fmi2Instantiate`. The builder is the `build-fmus` binary.
//!
//! The types and the calling sequence follow the FMI 2.0 standard's headers
//! (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`): `fmi2Component` is an opaque pointer,
//! `fmi2Boolean` and the enumerations are C `int`s, `fmi2ValueReference` is `unsigned int`.
//!
//! Semantics: the plant holds its inputs `T1_cmd…T3_cmd` \[N\] over each `fmi2DoStep` and
//! integrates exactly one `sample_period` (the communication step must equal it); its outputs
//! are the state at the step's end. The controller computes its command in `fmi2DoStep` from
//! the inputs set at the step's start (the measurement at `currentCommunicationPoint`); during
//! initialisation its outputs are what the law would command for the current inputs (without
//! changing the law's state). Not supported: FMU state get/set/serialisation, directional and
//! output derivatives, input derivatives, cancelling a step (all return `fmi2Error`).
//! No panic crosses the boundary: every entry point catches it and returns `fmi2Fatal`.

pub mod vars;

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use ttas_ffi::{
    build_controller, build_plant, FfiError, TtasController, TtasControllerParams, TtasLaw,
    TtasPlant, TtasPlantParams, TtasShipKind, TtasStatus,
};
use vars::{
    measurement_from_slice, measurement_to_array, plant_extra_outputs, variables, Causality, Model,
    Var, CONTROLLER_PARAMS, INT_BASE, N_MEASUREMENT, PLANT_PARAMS,
};

/// `fmi2Status`.
pub type Fmi2Status = c_int;
/// `fmi2OK`.
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = 4;
/// `fmi2CoSimulation` (`fmi2Type`).
pub const FMI2_COSIMULATION: c_int = 1;
/// `fmi2LastSuccessfulTime` (`fmi2StatusKind`).
const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2Terminated` (`fmi2StatusKind`).
const FMI2_TERMINATED: c_int = 3;

/// `fmi2CallbackLogger` (variadic: the message is a printf format).
pub type Fmi2Logger = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct Fmi2CallbackFunctions {
    /// `logger`.
    pub logger: Option<Fmi2Logger>,
    /// `allocateMemory` (not used: the FMU allocates with the Rust allocator).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (not used).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (not used: `fmi2DoStep` is synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    /// `componentEnvironment`.
    pub component_environment: *mut c_void,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Instantiated,
    Initialisation,
    StepComplete,
    Terminated,
    Error,
}

/// Layout of the plant's reals: parameters, inputs, measurement outputs, extra outputs.
const P_INPUTS: usize = PLANT_PARAMS.len();
const P_MEAS: usize = P_INPUTS + 3;
const P_EXTRA: usize = P_MEAS + N_MEASUREMENT;
/// Layout of the controller's reals: parameters, inputs, outputs.
const C_INPUTS: usize = CONTROLLER_PARAMS.len();
const C_OUTPUTS: usize = C_INPUTS + N_MEASUREMENT;

/// One FMU instance (an `fmi2Component`).
struct Instance {
    model: Model,
    name: CString,
    logger: Option<Fmi2Logger>,
    env: *mut c_void,
    logging_on: bool,
    state: State,
    vars: Vec<Var>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    resources: Option<PathBuf>,
    start_time: f64,
    plant: Option<TtasPlant>,
    controller: Option<TtasController>,
    dirty: bool,
    last_successful_time: f64,
    terminated: bool,
}

/// The plant's initial measurement with the default parameters (the controller's input start
/// values, so that a controller alone starts from a physical state).
#[must_use]
pub fn default_measurement() -> [f64; N_MEASUREMENT] {
    let mut p = std::mem::MaybeUninit::<TtasPlantParams>::uninit();
    // SAFETY: a valid pointer to writable memory; the call initialises every field.
    let p = unsafe {
        ttas_ffi::ttas_plant_params_default(p.as_mut_ptr());
        p.assume_init()
    };
    build_plant(&p).map_or([0.0; N_MEASUREMENT], |plant| {
        measurement_to_array(&plant.measurement())
    })
}

/// The variables of `model` as the FMU declares them.
#[must_use]
pub fn model_variables(model: Model) -> Vec<Var> {
    variables(model, &default_measurement())
}

/// The OSP system structure of the pair (`docs/OspSystemStructure.xml`; the FMUs beside it):
/// the plant's measurement outputs to the controller's inputs of the same names, the
/// controller's `T1_cmd…T3_cmd` to the plant's, a fixed step of 0.02 s.
#[must_use]
pub fn osp_system_structure() -> String {
    use std::fmt::Write;
    let mut x = String::from(
        r#"<?xml version="1.0" encoding="utf-8"?>
<!-- The ttas plant and controller FMUs in closed loop (generated by `build-fmus`, which writes
     it beside the FMUs; docs/OspSystemStructure.xml is a copy). The controller samples the
     plant's measurement at each communication point and its command reaches the plant at the
     next one (fixed-step Jacobi master: one step of delay). -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.02</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="plant" source="ttas_plant.fmu" stepSize="0.02">
      <InitialValues>
        <InitialValue variable="excitation"><Integer value="1"/></InitialValue>
        <InitialValue variable="hoist_length"><Real value="1.2"/></InitialValue>
        <InitialValue variable="payload_mass"><Real value="25.0"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="controller" source="ttas_controller.fmu" stepSize="0.02">
      <InitialValues>
        <InitialValue variable="law"><Integer value="3"/></InitialValue>
        <InitialValue variable="damping"><Real value="60.0"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
"#,
    );
    let mut link = |from: &str, a: &str, to: &str, b: &str| {
        let _ = write!(
            x,
            "    <VariableConnection>\n      <Variable simulator=\"{from}\" name=\"{a}\"/>\n      \
             <Variable simulator=\"{to}\" name=\"{b}\"/>\n    </VariableConnection>\n"
        );
    };
    for (name, _, _) in vars::measurement_vars() {
        link("plant", &name, "controller", &name);
    }
    for i in 1..=3 {
        let n = format!("T{i}_cmd");
        link("controller", &n, "plant", &n);
    }
    x.push_str("  </Connections>\n</OspSystemStructure>\n");
    x
}

fn file_uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    // `file://host/path`: only an empty host or localhost.
    let rest = if rest.starts_with('/') {
        rest
    } else {
        rest.strip_prefix("localhost")?
    };
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok().map(PathBuf::from)
}

impl Instance {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if status == FMI2_OK && !self.logging_on {
            return;
        }
        if let Some(logger) = self.logger {
            let cat = CString::new(category).unwrap_or_default();
            let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the master's logger with a "%s" format and one C string argument.
            unsafe {
                logger(
                    self.env,
                    self.name.as_ptr(),
                    status,
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                );
            }
        }
    }

    fn fail(&mut self, message: &str) -> Fmi2Status {
        self.log(FMI2_ERROR, "logStatusError", message);
        FMI2_ERROR
    }

    fn reset_values(&mut self) {
        let n_real = self.vars.iter().filter(|v| !v.integer).count();
        let n_int = self.vars.len() - n_real;
        self.reals = vec![0.0; n_real];
        self.ints = vec![0; n_int];
        for v in &self.vars {
            if v.integer {
                self.ints[(v.vr - INT_BASE) as usize] = v.start as i32;
            } else {
                self.reals[v.vr as usize] = v.start;
            }
        }
        if self.model == Model::Plant {
            // Outputs before the plant is built: NaN (never read: built on demand).
            for x in &mut self.reals[P_MEAS..] {
                *x = f64::NAN;
            }
        }
        self.plant = None;
        self.controller = None;
        self.dirty = true;
        self.start_time = 0.0;
        self.last_successful_time = 0.0;
        self.terminated = false;
    }

    fn plant_params(&self) -> Result<(TtasPlantParams, Option<CString>), FfiError> {
        let mut p = std::mem::MaybeUninit::<TtasPlantParams>::uninit();
        // SAFETY: valid writable memory; the call initialises every field.
        let mut p = unsafe {
            ttas_ffi::ttas_plant_params_default(p.as_mut_ptr());
            p.assume_init()
        };
        let r = &self.reals;
        p.hoist_length = r[0];
        p.payload_mass = r[1];
        p.ship.hs = r[2];
        p.ship.tp = r[3];
        p.ship.gamma = r[4];
        p.ship.heading_deg = r[5];
        p.initial = [r[6], r[7], 0.0, 0.0];
        p.sample_period = r[8];
        let invalid = |m: String| FfiError {
            status: TtasStatus::TTAS_ERR_INVALID,
            message: m,
        };
        let mut rao = None;
        match self.ints[0] {
            0 => p.ship.kind = TtasShipKind::TTAS_SHIP_STILL,
            c @ 1..=3 => {
                p.ship.kind = TtasShipKind::TTAS_SHIP_SINE;
                p.ship.condition = c as u32;
            }
            4 => {
                p.ship.kind = TtasShipKind::TTAS_SHIP_JONSWAP;
                let dir = self.resources.as_ref().ok_or_else(|| {
                    invalid(
                        "excitation = 4 needs the FMU's resources (no resource location)".into(),
                    )
                })?;
                let path = dir.join("raos_barge80.csv");
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| invalid(format!("cannot read {}: {e}", path.display())))?;
                rao = Some(CString::new(text).map_err(|e| invalid(e.to_string()))?);
            }
            e => return Err(invalid(format!("excitation: expected 0 to 4, got {e}"))),
        }
        p.ship.seed = u64::try_from(self.ints[1])
            .map_err(|_| invalid(format!("seed: expected >= 0, got {}", self.ints[1])))?;
        p.ship.components = u32::try_from(self.ints[2])
            .map_err(|_| invalid(format!("components: expected >= 1, got {}", self.ints[2])))?;
        if let Some(text) = &rao {
            p.ship.rao_csv = text.as_ptr();
        }
        Ok((p, rao))
    }

    fn controller_params(&self) -> Result<TtasControllerParams, FfiError> {
        let r = &self.reals;
        let law = match self.ints[0] {
            0 => TtasLaw::TTAS_LAW_NONE,
            1 => TtasLaw::TTAS_LAW_PRETENSION,
            2 => TtasLaw::TTAS_LAW_LINE_DAMPER,
            3 => TtasLaw::TTAS_LAW_AIR_DAMPING,
            4 => TtasLaw::TTAS_LAW_TRACKING,
            l => {
                return Err(FfiError {
                    status: TtasStatus::TTAS_ERR_INVALID,
                    message: format!("law: expected 0 to 4, got {l}"),
                })
            }
        };
        Ok(TtasControllerParams {
            law,
            pretension: r[0],
            damping: r[1],
            hoist_min_fraction: r[2],
            t_min: r[3],
            t_max: r[4],
            payload_mass: r[5],
            gravity: 9.8,
            kp: r[6],
            kd: r[7],
            ki: r[8],
            lead: r[9],
            winch_tau: r[10],
            sample_period: r[11],
        })
    }

    /// Builds the plant or the law from the parameters when they changed.
    fn ensure_built(&mut self) -> Result<(), String> {
        if !self.dirty {
            return Ok(());
        }
        match self.model {
            Model::Plant => {
                let (p, _rao) = self.plant_params().map_err(|e| e.message)?;
                let plant = build_plant(&p).map_err(|e| e.message)?;
                self.plant = Some(plant);
                self.update_plant_outputs();
            }
            Model::Controller => {
                let p = self.controller_params().map_err(|e| e.message)?;
                self.controller = Some(build_controller(&p).map_err(|e| e.message)?);
            }
        }
        self.dirty = false;
        Ok(())
    }

    fn plant_inputs(&self) -> [f64; 3] {
        [
            self.reals[P_INPUTS],
            self.reals[P_INPUTS + 1],
            self.reals[P_INPUTS + 2],
        ]
    }

    fn update_plant_outputs(&mut self) {
        if let Some(plant) = &self.plant {
            let o = plant.output();
            let m = measurement_to_array(&plant.measurement());
            self.reals[P_MEAS..P_EXTRA].copy_from_slice(&m);
            self.reals[P_EXTRA..].copy_from_slice(&plant_extra_outputs(&o));
            self.ints[3] = o.flags as i32;
            self.ints[4] = i32::try_from(o.speed_events).unwrap_or(i32::MAX);
        }
    }

    /// The controller's outputs before the first step: the law's command for the current
    /// inputs, computed on a copy (the law's state is unchanged).
    fn preview_controller(&mut self) -> Result<(), String> {
        self.ensure_built()?;
        if let Some(c) = &self.controller {
            let m = measurement_from_slice(0.0, &self.reals[C_INPUTS..C_OUTPUTS]);
            let cmd = c.clone().update(&m).map_err(|e| e.message)?;
            self.reals[C_OUTPUTS..].copy_from_slice(&cmd);
        }
        Ok(())
    }

    fn var_index(&self, vr: c_uint, integer: bool) -> Option<usize> {
        if integer {
            let i = vr.checked_sub(INT_BASE)? as usize;
            (i < self.ints.len()).then_some(i)
        } else {
            let i = vr as usize;
            (i < self.reals.len()).then_some(i)
        }
    }

    fn causality(&self, vr: c_uint, integer: bool) -> Option<Causality> {
        self.vars
            .iter()
            .find(|v| v.vr == vr && v.integer == integer)
            .map(|v| v.causality)
    }

    fn before_outputs(&mut self) -> Result<(), String> {
        if matches!(self.state, State::Instantiated | State::Initialisation) {
            match self.model {
                Model::Plant => self.ensure_built()?,
                Model::Controller => self.preview_controller()?,
            }
        }
        Ok(())
    }

    fn set(&mut self, vr: c_uint, integer: bool, value: f64) -> Result<(), String> {
        let i = self
            .var_index(vr, integer)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        match self.causality(vr, integer) {
            Some(Causality::Parameter) => {
                if !matches!(self.state, State::Instantiated | State::Initialisation) {
                    return Err(format!(
                        "parameter (value reference {vr}) is fixed: set it before \
                         fmi2ExitInitializationMode"
                    ));
                }
                self.dirty = true;
            }
            Some(Causality::Input) => {}
            _ => {
                return Err(format!(
                    "value reference {vr} is an output: it cannot be set"
                ))
            }
        }
        if integer {
            self.ints[i] = value as i32;
        } else {
            self.reals[i] = value;
        }
        Ok(())
    }

    fn exit_initialisation(&mut self) -> Result<(), String> {
        // Build afresh: the law starts in its initial state, the plant at t = 0.
        self.dirty = true;
        self.ensure_built()?;
        match self.model {
            Model::Controller => self.preview_controller()?,
            Model::Plant => {
                // The winches start at the first command: the inputs now (the first
                // `fmi2DoStep` starts them afresh should its inputs differ).
                let cmd = self.plant_inputs();
                if let Some(p) = self.plant.as_mut() {
                    p.hold(cmd);
                }
                self.update_plant_outputs();
            }
        }
        self.last_successful_time = self.start_time;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Fmi2Status {
        if self.state != State::StepComplete {
            return self.fail("fmi2DoStep: call fmi2ExitInitializationMode first");
        }
        let ts = self.reals[if self.model == Model::Plant { 8 } else { 11 }];
        let close = (h - ts).abs() <= 1e-9 * ts;
        if !close {
            return self.fail(&format!(
                "fmi2DoStep: the communication step size {h} s must equal the parameter \
                 sample_period = {ts} s"
            ));
        }
        match self.model {
            Model::Plant => {
                let Some(plant) = self.plant.as_mut() else {
                    return self.fail("fmi2DoStep: no plant");
                };
                let now = self.start_time + plant.inner().time();
                let close = (t - now).abs() <= 1e-9 * ts;
                if !close {
                    return self.fail(&format!(
                        "fmi2DoStep: currentCommunicationPoint {t} s differs from the model time \
                         {now} s"
                    ));
                }
                if self.terminated {
                    return self.fail("fmi2DoStep: the plant has stopped (see the last message)");
                }
                let cmd = [
                    self.reals[P_INPUTS],
                    self.reals[P_INPUTS + 1],
                    self.reals[P_INPUTS + 2],
                ];
                if plant.inner().steps() == 0 {
                    // Still at t = 0: the command held over the first step is the one the
                    // winches start at (as in the crate's loop), whatever the inputs were at
                    // fmi2ExitInitializationMode.
                    if let Err(e) = plant.reset(None) {
                        return self.fail(&format!("fmi2DoStep: {}", e.message));
                    }
                }
                let r = plant.step(ts, cmd);
                let stop = plant.inner().stopped();
                let reached = self.start_time + plant.inner().time();
                self.update_plant_outputs();
                if let Err(e) = r {
                    self.state = State::Error;
                    return self.fail(&format!("fmi2DoStep at t = {t} s: {}", e.message));
                }
                self.last_successful_time = reached;
                if let Some(stop) = stop {
                    self.terminated = true;
                    self.log(
                        FMI2_WARNING,
                        "logAll",
                        &format!("the plant stopped at t = {reached} s: {stop:?}"),
                    );
                    return FMI2_DISCARD;
                }
                self.log(FMI2_OK, "logAll", &format!("fmi2DoStep to t = {reached} s"));
                FMI2_OK
            }
            Model::Controller => {
                let m =
                    measurement_from_slice(t - self.start_time, &self.reals[C_INPUTS..C_OUTPUTS]);
                let Some(c) = self.controller.as_mut() else {
                    return self.fail("fmi2DoStep: no controller");
                };
                match c.update(&m) {
                    Ok(cmd) => {
                        self.reals[C_OUTPUTS..].copy_from_slice(&cmd);
                        self.last_successful_time = t + h;
                        FMI2_OK
                    }
                    Err(e) => self.fail(&format!("fmi2DoStep at t = {t} s: {}", e.message)),
                }
            }
        }
    }
}

/// Runs an entry point's body; a panic becomes `fmi2Fatal`.
fn guarded<F: FnOnce() -> Fmi2Status>(f: F) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(FMI2_FATAL)
}

fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    // SAFETY: `c` is NULL or a component from `fmi2Instantiate` not yet freed (FMI contract).
    unsafe { c.cast::<Instance>().as_mut() }
}

fn cstr<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the master passes NUL-terminated strings (FMI contract).
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// `fmi2GetTypesPlatform`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: the plant or the controller by GUID; NULL for an unknown GUID, Model
/// Exchange, or missing callbacks.
///
/// # Safety
/// FMI 2.0 contract: valid strings and callbacks.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract.
        let f = unsafe { functions.as_ref() };
        let name = CString::new(cstr(instance_name).unwrap_or("ttas")).unwrap_or_default();
        let model = cstr(fmu_guid).and_then(Model::from_guid);
        let mut inst = Instance {
            model: model.unwrap_or(Model::Plant),
            name,
            logger: f.and_then(|f| f.logger),
            env: f.map_or(std::ptr::null_mut(), |f| f.component_environment),
            logging_on: logging_on != 0,
            state: State::Instantiated,
            vars: Vec::new(),
            reals: Vec::new(),
            ints: Vec::new(),
            resources: cstr(fmu_resource_location).and_then(file_uri_to_path),
            start_time: 0.0,
            plant: None,
            controller: None,
            dirty: true,
            last_successful_time: 0.0,
            terminated: false,
        };
        if model.is_none() {
            inst.log(
                FMI2_ERROR,
                "logStatusError",
                &format!("fmi2Instantiate: unknown GUID {:?}", cstr(fmu_guid)),
            );
            return std::ptr::null_mut();
        }
        if fmu_type != FMI2_COSIMULATION {
            inst.log(
                FMI2_ERROR,
                "logStatusError",
                "fmi2Instantiate: only Co-Simulation is supported",
            );
            return std::ptr::null_mut();
        }
        inst.vars = model_variables(inst.model);
        inst.reset_values();
        inst.log(FMI2_OK, "logAll", "fmi2Instantiate");
        Box::into_raw(Box::new(inst)).cast::<c_void>()
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` NULL or from `fmi2Instantiate`, freed once.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: from `Box::into_raw` in `fmi2Instantiate`.
            drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
        }));
    }
}

/// `fmi2SetDebugLogging`: switches the `logAll` messages on or off (errors are always logged).
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) => {
            i.logging_on = logging_on != 0;
            FMI2_OK
        }
        None => FMI2_ERROR,
    })
}

/// `fmi2SetupExperiment`: the start time (the model's t = 0); tolerance and stop time are not
/// used (the integrator's tolerances are fixed: rtol 1e-8, atol 1e-10).
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) if i.state == State::Instantiated => {
            if !start_time.is_finite() {
                return i.fail("fmi2SetupExperiment: the start time must be finite");
            }
            i.start_time = start_time;
            i.last_successful_time = start_time;
            FMI2_OK
        }
        Some(i) => i.fail("fmi2SetupExperiment: only after fmi2Instantiate"),
        None => FMI2_ERROR,
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) if i.state == State::Instantiated => {
            i.state = State::Initialisation;
            FMI2_OK
        }
        Some(i) => i.fail("fmi2EnterInitializationMode: only after fmi2Instantiate/fmi2Reset"),
        None => FMI2_ERROR,
    })
}

/// `fmi2ExitInitializationMode`: builds the plant (or the law) from the parameters.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) if i.state == State::Initialisation => match i.exit_initialisation() {
            Ok(()) => {
                i.state = State::StepComplete;
                FMI2_OK
            }
            Err(e) => i.fail(&format!("fmi2ExitInitializationMode: {e}")),
        },
        Some(i) => i.fail("fmi2ExitInitializationMode: call fmi2EnterInitializationMode first"),
        None => FMI2_ERROR,
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) => {
            i.state = State::Terminated;
            FMI2_OK
        }
        None => FMI2_ERROR,
    })
}

/// `fmi2Reset`: back to the state after `fmi2Instantiate` (start values restored).
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) => {
            i.reset_values();
            i.state = State::Instantiated;
            FMI2_OK
        }
        None => FMI2_ERROR,
    })
}

unsafe fn get_values<T: Copy>(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut T,
    integer: bool,
    conv: fn(f64, i32) -> T,
) -> Fmi2Status {
    guarded(|| {
        let Some(i) = instance(c) else {
            return FMI2_ERROR;
        };
        if n == 0 {
            return FMI2_OK;
        }
        if vr.is_null() || value.is_null() {
            return i.fail("fmi2Get…: NULL array");
        }
        if let Err(e) = i.before_outputs() {
            return i.fail(&e);
        }
        // SAFETY: FMI contract: `n` value references and `n` writable values.
        let (vrs, out) = unsafe {
            (
                std::slice::from_raw_parts(vr, n),
                std::slice::from_raw_parts_mut(value, n),
            )
        };
        for (k, &r) in vrs.iter().enumerate() {
            match i.var_index(r, integer) {
                Some(j) => {
                    out[k] = if integer {
                        conv(0.0, i.ints[j])
                    } else {
                        conv(i.reals[j], 0)
                    };
                }
                None => return i.fail(&format!("fmi2Get…: unknown value reference {r}")),
            }
        }
        FMI2_OK
    })
}

unsafe fn set_values<T: Copy>(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const T,
    integer: bool,
    conv: fn(T) -> f64,
) -> Fmi2Status {
    guarded(|| {
        let Some(i) = instance(c) else {
            return FMI2_ERROR;
        };
        if n == 0 {
            return FMI2_OK;
        }
        if vr.is_null() || value.is_null() {
            return i.fail("fmi2Set…: NULL array");
        }
        // SAFETY: FMI contract: `n` value references and `n` values.
        let (vrs, vals) = unsafe {
            (
                std::slice::from_raw_parts(vr, n),
                std::slice::from_raw_parts(value, n),
            )
        };
        for (&r, &x) in vrs.iter().zip(vals) {
            if let Err(e) = i.set(r, integer, conv(x)) {
                return i.fail(&format!("fmi2Set…: {e}"));
            }
        }
        FMI2_OK
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut f64,
) -> Fmi2Status {
    unsafe { get_values(c, vr, n, value, false, |x, _| x) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe { get_values(c, vr, n, value, true, |_, k| k) }
}

/// `fmi2SetReal`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> Fmi2Status {
    unsafe { set_values(c, vr, n, value, false, |x| x) }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const c_int,
) -> Fmi2Status {
    unsafe { set_values(c, vr, n, value, true, f64::from) }
}

fn no_variables(c: *mut c_void, n: usize, what: &str) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(_) if n == 0 => FMI2_OK,
        Some(i) => i.fail(&format!("{what}: the model has no such variables")),
        None => FMI2_ERROR,
    })
}

/// `fmi2GetBoolean` (no Boolean variables).
#[no_mangle]
pub extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *mut c_int,
) -> Fmi2Status {
    no_variables(c, n, "fmi2GetBoolean")
}

/// `fmi2SetBoolean` (no Boolean variables).
#[no_mangle]
pub extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *const c_int,
) -> Fmi2Status {
    no_variables(c, n, "fmi2SetBoolean")
}

/// `fmi2GetString` (no String variables).
#[no_mangle]
pub extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    no_variables(c, n, "fmi2GetString")
}

/// `fmi2SetString` (no String variables).
#[no_mangle]
pub extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    no_variables(c, n, "fmi2SetString")
}

fn unsupported(c: *mut c_void, what: &str) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) => i.fail(&format!(
            "{what} is not supported (see modelDescription.xml)"
        )),
        None => FMI2_ERROR,
    })
}

/// `fmi2GetFMUstate`: not supported (`canGetAndSetFMUstate="false"`).
#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(c: *mut c_void, _s: *mut *mut c_void) -> Fmi2Status {
    unsupported(c, "fmi2GetFMUstate")
}
/// `fmi2SetFMUstate`: not supported.
#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: *mut c_void, _s: *mut c_void) -> Fmi2Status {
    unsupported(c, "fmi2SetFMUstate")
}
/// `fmi2FreeFMUstate`: not supported.
#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(c: *mut c_void, _s: *mut *mut c_void) -> Fmi2Status {
    unsupported(c, "fmi2FreeFMUstate")
}
/// `fmi2SerializedFMUstateSize`: not supported (`canSerializeFMUstate="false"`).
#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    _s: *mut c_void,
    _size: *mut usize,
) -> Fmi2Status {
    unsupported(c, "fmi2SerializedFMUstateSize")
}
/// `fmi2SerializeFMUstate`: not supported.
#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    _s: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> Fmi2Status {
    unsupported(c, "fmi2SerializeFMUstate")
}
/// `fmi2DeSerializeFMUstate`: not supported.
#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    _bytes: *const c_char,
    _size: usize,
    _s: *mut *mut c_void,
) -> Fmi2Status {
    unsupported(c, "fmi2DeSerializeFMUstate")
}
/// `fmi2GetDirectionalDerivative`: not supported (`providesDirectionalDerivative="false"`).
#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _unknown: *const c_uint,
    _n_unknown: usize,
    _known: *const c_uint,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    unsupported(c, "fmi2GetDirectionalDerivative")
}
/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    unsupported(c, "fmi2SetRealInputDerivatives")
}
/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    unsupported(c, "fmi2GetRealOutputDerivatives")
}

/// `fmi2DoStep`: one communication step of `communication_step_size` = `sample_period` \[s\]
/// from `current_communication_point` (the model's time). `fmi2Discard` when the plant stops
/// on an event inside the step (`fmi2GetRealStatus(fmi2LastSuccessfulTime)` gives the event
/// time; `fmi2GetBooleanStatus(fmi2Terminated)` is then true).
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: c_int,
) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) => i.do_step(current_communication_point, communication_step_size),
        None => FMI2_ERROR,
    })
}

/// `fmi2CancelStep`: not supported (`fmi2DoStep` is synchronous).
#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: *mut c_void) -> Fmi2Status {
    unsupported(c, "fmi2CancelStep")
}

/// `fmi2GetStatus`: `fmi2Discard` (no asynchronous step).
#[no_mangle]
pub extern "C" fn fmi2GetStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    guarded(|| {
        if instance(c).is_some() {
            FMI2_DISCARD
        } else {
            FMI2_ERROR
        }
    })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` \[s\].
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) if kind == FMI2_LAST_SUCCESSFUL_TIME && !value.is_null() => {
            // SAFETY: a valid pointer (checked non-NULL; FMI contract).
            unsafe { *value = i.last_successful_time };
            FMI2_OK
        }
        Some(_) => FMI2_DISCARD,
        None => FMI2_ERROR,
    })
}

/// `fmi2GetIntegerStatus`: `fmi2Discard` (no such status).
#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    guarded(|| {
        if instance(c).is_some() {
            FMI2_DISCARD
        } else {
            FMI2_ERROR
        }
    })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (true once the plant stopped on an event).
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) if kind == FMI2_TERMINATED && !value.is_null() => {
            // SAFETY: a valid pointer (checked non-NULL; FMI contract).
            unsafe { *value = c_int::from(i.terminated) };
            FMI2_OK
        }
        Some(_) => FMI2_DISCARD,
        None => FMI2_ERROR,
    })
}

/// `fmi2GetStringStatus`: `fmi2Discard` (no such status).
#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Fmi2Status {
    guarded(|| {
        if instance(c).is_some() {
            FMI2_DISCARD
        } else {
            FMI2_ERROR
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        assert_eq!(
            file_uri_to_path("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(
            file_uri_to_path("file:/tmp/x"),
            Some(PathBuf::from("/tmp/x"))
        );
        assert_eq!(
            file_uri_to_path("file://localhost/tmp/x"),
            Some(PathBuf::from("/tmp/x"))
        );
        assert_eq!(file_uri_to_path("http://x/y"), None);
        assert_eq!(
            file_uri_to_path("file:///bad%2"),
            Some(PathBuf::from("/bad%2"))
        );
    }

    #[test]
    fn variable_layout_matches_the_offsets() {
        let p = model_variables(Model::Plant);
        assert_eq!(p[P_INPUTS].name, "T1_cmd");
        assert_eq!(p[P_MEAS].name, "theta");
        assert_eq!(p[P_EXTRA + 3].name, "F_R");
        let c = model_variables(Model::Controller);
        assert_eq!(c[C_INPUTS].name, "theta");
        assert_eq!(c[C_OUTPUTS].name, "T1_cmd");
        for vars in [&p, &c] {
            let reals: Vec<u32> = vars.iter().filter(|v| !v.integer).map(|v| v.vr).collect();
            assert_eq!(reals, (0..reals.len() as u32).collect::<Vec<_>>());
        }
        // The tracking defaults written as start values are the crate's.
        let d = ttas::control::TrackingGains::<f64>::default_for(0.1, 0.02).unwrap();
        let start = |n: &str| c.iter().find(|v| v.name == n).unwrap().start;
        assert_eq!(
            [start("kp"), start("kd"), start("ki"), start("lead")],
            [d.kp(), d.kd(), d.ki(), d.lead()]
        );
    }
}
