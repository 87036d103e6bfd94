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
//! The plant is the library's plant description (`ttas::spec::PlantSpec`): the whole of it as
//! text in the String parameter `plant_spec` (TOML, the scenario file, or JSON; built through
//! [`ttas_ffi::plant_from_spec`], the C ABI's text constructor, so the point mass or the rigid
//! body), or, with `plant_spec` empty, the real and integer parameters read into it. Its outputs
//! after the measurement serve both payload models: the pose (quaternion, unwrapped yaw, roll,
//! pitch, body rates; the point mass's identity attitude) and the model's general state
//! (`state_dim` components of `state_0…state_12`).
//!
//! Semantics: the plant holds its inputs `T1_cmd…T3_cmd` \[N\] (with `excitation = 5`, the
//! ship motion of its `ship_*_in` inputs, extrapolated with constant acceleration:
//! [`ttas::ship::HeldMotion`]; with `hoist = 1`, the hoist length and rate of `hoist_l_in`,
//! `hoist_l_dot_in`, held as `l(t) = l_k + l̇_k (t − t_k)`:
//! [`ttas::swing::HoistProfile::linear_through`]) over each `fmi2DoStep` and integrates `n`
//! sample periods for a communication step of `n·sample_period`; its outputs are the state at
//! the step's end. The controller computes its command in `fmi2DoStep` from the inputs set at
//! the step's start (the measurement at `currentCommunicationPoint`, held over the `n` samples
//! of its law); during initialisation its outputs are what the law would command for the
//! current inputs (without changing the law's state); non-finite inputs give the law's
//! fallback command with `fmi2Warning` and a logged warning. Communication points and step
//! sizes are compared to the rounding of times ([`ttas_ffi::TIME_RTOL`]). Calls are refused
//! (`fmi2Error`, the instance then in the error state) outside the states where the FMI 2.0
//! Co-Simulation state table allows them. The FMU state is got, set and serialised (`state.rs`:
//! what it holds, the serialised layout). Not supported: directional and output derivatives,
//! input derivatives, cancelling a step (all return `fmi2Error`). No panic
//! crosses the boundary: every entry point catches it and returns `fmi2Fatal`.

mod state;
pub mod vars;

pub use state::{
    fmi2DeSerializeFMUstate, fmi2FreeFMUstate, fmi2GetFMUstate, fmi2SerializeFMUstate,
    fmi2SerializedFMUstateSize, fmi2SetFMUstate,
};

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use ttas_ffi::{
    build_controller, build_plant, stop_sentence, times_agree, whole_periods, FfiError,
    TtasController, TtasControllerParams, TtasPlant, TtasPlantParams, TtasStatus,
};
use vars::{
    measurement_from_slice, measurement_to_array, plant_extra_outputs, pose_outputs,
    ship_motion_from_slice, variables, Causality, Model, Var, VarType, CONTROLLER_PARAMS, INT_BASE,
    N_HOIST_INPUTS, N_MEASUREMENT, N_SHIP_INPUTS, PLANT_INT_PARAMS, PLANT_PARAMS, STRING_BASE,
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

/// The states of the FMI 2.0 Co-Simulation state machine an instance can be in (`stepInProgress`
/// and `stepCanceled` never occur: `fmi2DoStep` is synchronous).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Instantiated,
    Initialisation,
    StepComplete,
    /// `fmi2DoStep` returned `fmi2Discard` (the plant stopped on an event).
    StepFailed,
    Terminated,
    /// A call returned `fmi2Error`: only the getters, `fmi2Reset` and `fmi2FreeInstance`.
    Error,
}

use State::{Error as SError, Initialisation, Instantiated, StepComplete, StepFailed, Terminated};

/// The states in which the standard allows each call (FMI 2.0, the Co-Simulation state table).
mod allowed {
    use super::State::{self, *};
    /// `fmi2SetupExperiment`, `fmi2EnterInitializationMode`.
    pub const SETUP: &[State] = &[Instantiated];
    /// `fmi2ExitInitializationMode`.
    pub const EXIT_INIT: &[State] = &[Initialisation];
    /// `fmi2Terminate`.
    pub const TERMINATE: &[State] = &[StepComplete, StepFailed];
    /// `fmi2GetReal/Integer/Boolean/String`, `fmi2GetDirectionalDerivative`.
    pub const GET: &[State] = &[Initialisation, StepComplete, StepFailed, Terminated, Error];
    /// `fmi2SetReal/Integer/Boolean/String`, `fmi2SetRealInputDerivatives`.
    pub const SET: &[State] = &[Instantiated, Initialisation, StepComplete];
    /// `fmi2GetRealOutputDerivatives`.
    pub const OUTPUT_DERIVATIVES: &[State] = &[StepComplete, StepFailed, Terminated, Error];
    /// `fmi2DoStep`.
    pub const DO_STEP: &[State] = &[StepComplete];
    /// `fmi2CancelStep` (`stepInProgress`, which never occurs).
    pub const CANCEL: &[State] = &[];
    /// `fmi2GetStatus`, `fmi2Get…Status`.
    pub const STATUS: &[State] = &[StepComplete, StepFailed, Terminated];
    /// `fmi2Reset`, `fmi2FreeInstance`, `fmi2SetDebugLogging`, the FMU-state functions.
    pub const ANY: &[State] = &[
        Instantiated,
        Initialisation,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
}

/// Layout of the plant's reals: parameters, command inputs, ship-motion inputs, hoist inputs,
/// measurement outputs, extra outputs, pose and general-state outputs.
const P_INPUTS: usize = PLANT_PARAMS.len();
const P_SHIP: usize = P_INPUTS + 3;
const P_HOIST: usize = P_SHIP + N_SHIP_INPUTS;
const P_MEAS: usize = P_HOIST + N_HOIST_INPUTS;
const P_EXTRA: usize = P_MEAS + N_MEASUREMENT;
const P_POSE: usize = P_EXTRA + 5;
/// The plant's `yaw` output (unwrapped from the previous one).
const P_YAW: usize = P_POSE + 7;
/// The plant's `sample_period` parameter.
const P_SAMPLE_PERIOD: usize = 8;
/// The plant's `excitation` value that takes the ship motion from the inputs.
const EXCITATION_INPUT: i32 = 5;
/// The plant's integers: parameters `excitation`, `seed`, `components`, `hoist`, `chain`,
/// outputs `flags`, `speed_events`, `state_dim`.
const I_EXCITATION: usize = 0;
const I_SEED: usize = 1;
const I_COMPONENTS: usize = 2;
const I_HOIST: usize = 3;
const I_CHAIN: usize = 4;
const I_FLAGS: usize = PLANT_INT_PARAMS.len();
const I_SPEED_EVENTS: usize = I_FLAGS + 1;
const I_STATE_DIM: usize = I_SPEED_EVENTS + 1;
/// The plant's string `plant_spec` (index in the strings).
const S_PLANT_SPEC: usize = 0;
/// The plant's `hoist` value that takes the hoist length and rate from the inputs.
const HOIST_INPUT: i32 = 1;
/// Layout of the controller's reals: parameters, inputs, outputs.
const C_INPUTS: usize = CONTROLLER_PARAMS.len();
const C_OUTPUTS: usize = C_INPUTS + N_MEASUREMENT;
/// The controller's `sample_period` parameter.
const C_SAMPLE_PERIOD: usize = 11;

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
    /// The string parameters' values (`fmi2GetString` hands out pointers into them).
    strings: Vec<CString>,
    resources: Option<PathBuf>,
    start_time: f64,
    plant: Option<TtasPlant>,
    controller: Option<TtasController>,
    /// Controller samples taken since the start (the controller's model time is
    /// `samples · sample_period`).
    controller_samples: u64,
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

/// Whether the plant parameter `name` is superseded by a `plant_spec` description (all of
/// them but `hoist`, whose 1 drives any plant's hoist from the hoist inputs; `excitation` but
/// its 5, the ship inputs in place of the description's ship).
fn superseded(name: &str) -> bool {
    name != "hoist" && name != "plant_spec"
}

/// The plant of a `plant_spec` text: TOML (the scenario file), or JSON when its first
/// non-blank character is `{`; the files it names read from `resources`. Built by the library
/// through `ttas_ffi::plant_from_spec` (the C ABI's text constructor), after the checks of
/// what the plant FMU cannot carry (a sensor suite, a loop latency, a continuously evaluated
/// law). `ship_inputs`: the ship motion from the ship inputs (`excitation = 5`), the
/// description's `[ship]` checked but not used. Errors: the library's sentence naming the key.
fn plant_of_spec(
    text: &str,
    resources: Option<&std::path::Path>,
    ship_inputs: bool,
) -> Result<TtasPlant, String> {
    use ttas::spec::{PlantSpec, SpecFormat, SuiteKind};
    let (format, sf) = if text.trim_start().starts_with('{') {
        (ttas_ffi::TTAS_SPEC_JSON, SpecFormat::Json)
    } else {
        (ttas_ffi::TTAS_SPEC_TOML, SpecFormat::Toml)
    };
    // Parsed first for the keys the FMU cannot carry (a parse error is the library's message,
    // as from the build below).
    let spec = PlantSpec::from_text(text, sf).map_err(|e| e.to_string())?;
    if spec.sensors.suite == Some(SuiteKind::Typical) {
        return Err(
            "key `sensors.suite`: the plant FMU's measurement outputs are the true \
                    state; a sensor suite is not carried (leave it out, or \"perfect\")"
                .into(),
        );
    }
    if let Some(l) = spec.sensors.latency_s.filter(|l| *l != 0.0) {
        return Err(format!(
            "key `sensors.latency_s`: the plant FMU has no loop latency (the master's \
             connections delay the command), got {l}"
        ));
    }
    if spec.simulation.law == Some(ttas::simulation::LawEvaluation::Continuous) {
        return Err(
            "key `simulation.law`: the plant FMU holds its command inputs over each \
                    step; a law evaluated inside the right-hand side is not carried"
                .into(),
        );
    }
    let dir = match resources {
        Some(d) => Some(
            CString::new(d.to_string_lossy().as_bytes())
                .map_err(|e| format!("the resources location: {e}"))?,
        ),
        None => None,
    };
    if ship_inputs {
        ttas_ffi::plant_from_spec_with_ship_input(text, format, dir.as_deref())
    } else {
        ttas_ffi::plant_from_spec(text, format, dir.as_deref())
    }
    .map_err(|e| e.message)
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
    /// Calls the master's logger. Messages of status `fmi2OK` (the `logAll` category) only
    /// when logging is on; warnings and errors whatever `loggingOn` (so a refused call or a
    /// replaced input is never silent).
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

    /// Logs `message` as an error and enters the error state (FMI 2.0: after `fmi2Error` the
    /// simulation cannot continue with this instance; `fmi2Reset` or `fmi2FreeInstance`).
    fn fail(&mut self, message: &str) -> Fmi2Status {
        self.log(FMI2_ERROR, "logStatusError", message);
        self.state = SError;
        FMI2_ERROR
    }

    /// `None` when `function` may be called in the current state; otherwise the refusal
    /// (logged, the error state entered).
    fn refuse_unless(&mut self, function: &str, states: &[State]) -> Option<Fmi2Status> {
        if states.contains(&self.state) {
            return None;
        }
        let now = self.state;
        Some(self.fail(&format!(
            "{function} is not allowed in the state {} (FMI 2.0 Co-Simulation state machine)",
            state_name(now)
        )))
    }

    fn reset_values(&mut self) {
        let count = |ty| self.vars.iter().filter(|v| v.ty == ty).count();
        self.reals = vec![0.0; count(VarType::Real)];
        self.ints = vec![0; count(VarType::Integer)];
        self.strings = vec![CString::default(); count(VarType::String)];
        for v in &self.vars {
            match v.ty {
                VarType::Integer => self.ints[(v.vr - INT_BASE) as usize] = v.start as i32,
                VarType::Real => self.reals[v.vr as usize] = v.start,
                VarType::String => {}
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
        self.controller_samples = 0;
        self.dirty = true;
        self.start_time = 0.0;
        self.last_successful_time = 0.0;
        self.terminated = false;
    }

    /// The plant description of the parameters: the library's preset plant
    /// (`ttas_ffi::default_plant_params`) with each parameter's key set ([`vars::plant_param`]),
    /// the ship and chain from the integers; built (and checked) by the library through
    /// `ttas_ffi::build_plant`. Only the integers' enumerations are checked here.
    fn plant_params(&self) -> Result<(TtasPlantParams, Option<CString>), FfiError> {
        let mut p = ttas_ffi::default_plant_params()?;
        for (i, x) in self.reals[..P_INPUTS].iter().enumerate() {
            if let Some((field, factor)) = vars::plant_param(&mut p, i) {
                *field = *x * factor;
            }
        }
        let invalid = |m: String| FfiError {
            status: TtasStatus::TTAS_ERR_INVALID,
            message: m,
        };
        let mut rao = None;
        match self.ints[I_EXCITATION] {
            0 => p.ship.kind = ttas_ffi::TTAS_SHIP_STILL,
            c @ 1..=3 => {
                p.ship.kind = ttas_ffi::TTAS_SHIP_SINE;
                p.ship.condition = c as u32;
            }
            4 => {
                p.ship.kind = ttas_ffi::TTAS_SHIP_JONSWAP;
                let dir = self.resources.as_ref().ok_or_else(|| {
                    invalid(
                        "excitation = 4 needs the FMU's resources, and no resource location \
                         was given"
                            .into(),
                    )
                })?;
                let path = dir.join("raos_barge80.csv");
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| invalid(format!("cannot read {}: {e}", path.display())))?;
                rao = Some(CString::new(text).map_err(|e| invalid(e.to_string()))?);
            }
            EXCITATION_INPUT => p.ship.kind = ttas_ffi::TTAS_SHIP_INPUT,
            e => return Err(invalid(format!("excitation: expected 0 to 5, got {e}"))),
        }
        p.ship.seed = u64::try_from(self.ints[I_SEED])
            .map_err(|_| invalid(format!("seed: expected >= 0, got {}", self.ints[I_SEED])))?;
        p.ship.components = u32::try_from(self.ints[I_COMPONENTS]).map_err(|_| {
            invalid(format!(
                "components: expected >= 1, got {}",
                self.ints[I_COMPONENTS]
            ))
        })?;
        if !matches!(self.ints[I_HOIST], 0 | HOIST_INPUT) {
            return Err(invalid(format!(
                "hoist: expected 0 (the constant hoist_length) or 1 (the hoist inputs), got {}",
                self.ints[I_HOIST]
            )));
        }
        p.crane.chain = match self.ints[I_CHAIN] {
            0 => ttas_ffi::TTAS_CHAIN_PAPER,
            1 => ttas_ffi::TTAS_CHAIN_DECK,
            c => {
                return Err(invalid(format!(
                    "chain: expected 0 (the paper's) or 1 (slew about the deck normal), got {c}"
                )))
            }
        };
        if let Some(text) = &rao {
            p.ship.rao_csv = text.as_ptr();
        }
        Ok((p, rao))
    }

    /// The plant: from the `plant_spec` description when it is set (the plant parameters it
    /// supersedes must hold their start values), else from the parameters
    /// ([`Instance::plant_params`]).
    fn build_plant(&self) -> Result<TtasPlant, String> {
        let text = self.plant_spec();
        if text.is_empty() {
            let (p, _rao) = self.plant_params().map_err(|e| e.message)?;
            return build_plant(&p).map_err(|e| e.message);
        }
        let changed: Vec<String> = self
            .vars
            .iter()
            .filter(|v| v.causality == Causality::Parameter && superseded(&v.name))
            .filter(|v| !(v.name == "excitation" && self.ship_from_inputs()))
            .filter_map(|v| {
                let now = match v.ty {
                    VarType::Real => self.reals[v.vr as usize],
                    VarType::Integer => f64::from(self.ints[(v.vr - INT_BASE) as usize]),
                    VarType::String => return None,
                };
                (now.to_bits() != v.start.to_bits()).then(|| format!("{} = {now}", v.name))
            })
            .collect();
        if !changed.is_empty() {
            return Err(format!(
                "plant_spec is set, and it supersedes the plant parameters, but {} changed \
                 from the start value: leave them at their starts and set the description's \
                 keys instead",
                changed.join(", ")
            ));
        }
        plant_of_spec(text, self.resources.as_deref(), self.ship_from_inputs())
    }

    /// The `plant_spec` parameter's text (empty: none).
    fn plant_spec(&self) -> &str {
        self.strings
            .get(S_PLANT_SPEC)
            .and_then(|s| s.to_str().ok())
            .unwrap_or("")
    }

    fn controller_params(&self) -> TtasControllerParams {
        let r = &self.reals;
        TtasControllerParams {
            law: self.ints[0],
            pretension: r[0],
            damping: r[1],
            hoist_min_fraction: r[2],
            t_min: r[3],
            t_max: r[4],
            payload_mass: r[5],
            // The controller FMU has no gravity parameter: the preset payload's.
            gravity: ttas::payload::Payload::<f64>::paper().gravity(),
            kp: r[6],
            kd: r[7],
            ki: r[8],
            lead: r[9],
            winch_tau: r[10],
            sample_period: r[C_SAMPLE_PERIOD],
        }
    }

    /// Builds the plant or the law from the parameters when they changed.
    fn ensure_built(&mut self) -> Result<(), String> {
        if !self.dirty {
            return Ok(());
        }
        match self.model {
            Model::Plant => {
                let plant = self.build_plant()?;
                self.plant = Some(plant);
                // A new plant: its yaw starts on its own branch.
                self.reals[P_YAW] = f64::NAN;
                self.update_plant_outputs();
            }
            Model::Controller => {
                let p = self.controller_params();
                self.controller = Some(build_controller(&p).map_err(|e| e.message)?);
            }
        }
        self.dirty = false;
        Ok(())
    }

    fn ship_from_inputs(&self) -> bool {
        self.model == Model::Plant && self.ints[I_EXCITATION] == EXCITATION_INPUT
    }

    fn hoist_from_inputs(&self) -> bool {
        self.model == Model::Plant && self.ints[I_HOIST] == HOIST_INPUT
    }

    /// The hoist inputs as the plant's linear hoist profile from its current time (`hoist = 1`).
    fn set_hoist_from_inputs(&mut self) -> Result<(), String> {
        if !self.hoist_from_inputs() {
            return Ok(());
        }
        let (l, rate) = (self.reals[P_HOIST], self.reals[P_HOIST + 1]);
        if let Some(p) = self.plant.as_mut() {
            p.set_hoist(l, rate).map_err(|e| {
                format!(
                    "{} (hoist_l_in = {l} m, hoist_l_dot_in = {rate} m/s)",
                    e.message
                )
            })?;
        }
        Ok(())
    }

    /// The ship inputs as the plant's held sample at its current time (`excitation = 5`).
    fn set_ship_from_inputs(&mut self) -> Result<(), String> {
        if !self.ship_from_inputs() {
            return Ok(());
        }
        let motion = ship_motion_from_slice(&self.reals[P_SHIP..P_MEAS]).to_ship_motion();
        if let Some(p) = self.plant.as_mut() {
            p.set_ship_motion(&motion).map_err(|e| e.message)?;
        }
        Ok(())
    }

    /// Before the first step: the plant at t = 0 for the current inputs (the ship sample of
    /// the inputs, the winches at the commands), its outputs updated.
    fn plant_at_start(&mut self) -> Result<(), String> {
        self.ensure_built()?;
        self.set_ship_from_inputs()?;
        self.set_hoist_from_inputs()?;
        let from_inputs = self.ship_from_inputs() || self.hoist_from_inputs();
        let cmd = self.plant_inputs();
        if let Some(p) = self.plant.as_mut() {
            if from_inputs {
                // Re-evaluates the state at t = 0 with the ship sample and hoist just set.
                p.reset(None).map_err(|e| e.message)?;
            }
            p.hold(cmd);
        }
        self.update_plant_outputs();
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
            self.reals[P_EXTRA..P_POSE].copy_from_slice(&plant_extra_outputs(&o));
            let pose = pose_outputs(plant, self.reals[P_YAW]);
            self.reals[P_POSE..].copy_from_slice(&pose);
            self.ints[I_FLAGS] = o.flags as i32;
            self.ints[I_SPEED_EVENTS] = i32::try_from(o.speed_events).unwrap_or(i32::MAX);
            self.ints[I_STATE_DIM] = i32::try_from(plant.state_dim()).unwrap_or(i32::MAX);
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

    fn var(&self, vr: c_uint, integer: bool) -> Option<&Var> {
        let ty = if integer {
            VarType::Integer
        } else {
            VarType::Real
        };
        self.vars.iter().find(|v| v.vr == vr && v.ty == ty)
    }

    /// Outputs are computed on demand during initialisation.
    fn before_outputs(&mut self) -> Result<(), String> {
        if self.state == Initialisation {
            match self.model {
                Model::Plant => self.plant_at_start()?,
                Model::Controller => self.preview_controller()?,
            }
        }
        Ok(())
    }

    fn set(&mut self, vr: c_uint, integer: bool, value: f64) -> Result<(), String> {
        let i = self
            .var_index(vr, integer)
            .ok_or_else(|| format!("there is no variable with value reference {vr}"))?;
        let (name, causality) = match self.var(vr, integer) {
            Some(v) => (v.name.clone(), v.causality),
            None => return Err(format!("there is no variable with value reference {vr}")),
        };
        match causality {
            Causality::Parameter => {
                if !matches!(self.state, Instantiated | Initialisation) {
                    return Err(format!(
                        "the parameter {name} is fixed: set it before \
                         fmi2ExitInitializationMode"
                    ));
                }
                self.dirty = true;
            }
            Causality::Input => {}
            Causality::Output => return Err(format!("{name} is an output: it cannot be set")),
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
        match self.model {
            Model::Controller => self.preview_controller()?,
            Model::Plant => self.plant_at_start()?,
        }
        self.last_successful_time = self.start_time;
        Ok(())
    }

    /// The model's time now \[s\] (the experiment's start time plus the plant's or the
    /// controller's time).
    fn model_time(&self) -> f64 {
        match self.model {
            Model::Plant => self.start_time + self.plant.as_ref().map_or(0.0, |p| p.inner().time()),
            Model::Controller => {
                self.start_time + self.reals[C_SAMPLE_PERIOD] * self.controller_samples as f64
            }
        }
    }

    fn do_step(&mut self, t: f64, h: f64) -> Fmi2Status {
        if let Some(refused) = self.refuse_unless("fmi2DoStep", allowed::DO_STEP) {
            return refused;
        }
        let ts = match self.model {
            // The built plant's (the parameter's, or the description's `sample_period`).
            Model::Plant => self
                .plant
                .as_ref()
                .map_or(self.reals[P_SAMPLE_PERIOD], |p| {
                    p.inner().config().sample_period()
                }),
            Model::Controller => self.reals[C_SAMPLE_PERIOD],
        };
        let now = self.model_time();
        if !times_agree(t, now, ts) {
            return self.fail(&format!(
                "fmi2DoStep: the communication point {t} s is not the model's time {now} s (the \
                 previous point plus its step)"
            ));
        }
        let Some(n) = whole_periods(h, ts, t) else {
            return self.fail(&format!(
                "fmi2DoStep: the communication step size {h} s is not a whole number of the \
                 sample period {ts} s (the parameter sample_period, or plant_spec's \
                 simulation.sample_period)"
            ));
        };
        match self.model {
            Model::Plant => self.plant_step(t, n, ts),
            Model::Controller => self.controller_step(t, n, ts),
        }
    }

    fn plant_step(&mut self, t: f64, n: u64, ts: f64) -> Fmi2Status {
        if self.terminated {
            return self.fail("fmi2DoStep: the plant has stopped (see the last message)");
        }
        if let Err(e) = self.set_ship_from_inputs() {
            return self.fail(&format!("fmi2DoStep at t = {t} s: the ship inputs: {e}"));
        }
        if let Err(e) = self.set_hoist_from_inputs() {
            return self.fail(&format!("fmi2DoStep at t = {t} s: the hoist inputs: {e}"));
        }
        let cmd = self.plant_inputs();
        let Some(plant) = self.plant.as_mut() else {
            return self.fail("fmi2DoStep: no plant (not initialised)");
        };
        if plant.inner().steps() == 0 {
            // Still at t = 0: the command held over the first step is the one the winches
            // start at (as in the crate's loop), whatever the inputs were at
            // fmi2ExitInitializationMode.
            if let Err(e) = plant.reset(None) {
                return self.fail(&format!("fmi2DoStep: {}", e.message));
            }
        }
        let mut result = Ok(());
        for _ in 0..n {
            result = plant.step(ts, cmd);
            if result.is_err() || plant.inner().stopped().is_some() {
                break;
            }
        }
        let stop = plant.inner().stopped();
        let reached = self.start_time + plant.inner().time();
        self.update_plant_outputs();
        if let Err(e) = result {
            return self.fail(&format!("fmi2DoStep at t = {t} s: {}", e.message));
        }
        self.last_successful_time = reached;
        if let Some(stop) = stop {
            self.terminated = true;
            self.state = StepFailed;
            self.log(
                FMI2_WARNING,
                "logStatusWarning",
                &format!(
                    "{} (model time; the experiment's time {reached} s)",
                    stop_sentence(&stop)
                ),
            );
            return FMI2_DISCARD;
        }
        self.log(FMI2_OK, "logAll", &format!("fmi2DoStep to t = {reached} s"));
        FMI2_OK
    }

    fn controller_step(&mut self, t: f64, n: u64, ts: f64) -> Fmi2Status {
        let mut inputs = [0.0; N_MEASUREMENT];
        inputs.copy_from_slice(&self.reals[C_INPUTS..C_OUTPUTS]);
        let bad: Vec<&str> = self
            .vars
            .iter()
            .filter(|v| v.causality == Causality::Input && v.ty == VarType::Real)
            .filter(|v| !self.reals[v.vr as usize].is_finite())
            .map(|v| v.name.as_str())
            .collect();
        let mut status = FMI2_OK;
        if !bad.is_empty() {
            let list = bad.iter().take(6).copied().collect::<Vec<_>>().join(", ");
            let more = if bad.len() > 6 {
                format!(" and {} more", bad.len() - 6)
            } else {
                String::new()
            };
            let message = format!(
                "fmi2DoStep at t = {t} s: the inputs {list}{more} are not finite; the law \
                 commands its fallback (the pretension on every line) for this step"
            );
            self.log(FMI2_WARNING, "logStatusWarning", &message);
            status = FMI2_WARNING;
        }
        let Some(c) = self.controller.as_mut() else {
            return self.fail("fmi2DoStep: no controller (not initialised)");
        };
        let mut cmd = [0.0; 3];
        for _ in 0..n {
            // The controller's own sample times k·T_s (the plant's grid), inputs held.
            let m = measurement_from_slice(ts * self.controller_samples as f64, &inputs);
            match c.update(&m) {
                Ok(c) => cmd = c,
                Err(e) => return self.fail(&format!("fmi2DoStep at t = {t} s: {}", e.message)),
            }
            self.controller_samples += 1;
        }
        self.reals[C_OUTPUTS..].copy_from_slice(&cmd);
        self.last_successful_time = self.model_time();
        status
    }
}

/// The standard's name of a state (for messages).
fn state_name(s: State) -> &'static str {
    match s {
        Instantiated => "Instantiated",
        Initialisation => "Initialization Mode",
        StepComplete => "Step Complete",
        StepFailed => "Step Failed",
        Terminated => "Terminated",
        SError => "Error",
    }
}

/// Runs an entry point's body; a panic becomes `fmi2Fatal`.
fn guarded<F: FnOnce() -> Fmi2Status>(f: F) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(FMI2_FATAL)
}

/// The body of an FMI call on the instance `c`: an error for a NULL instance, the call refused
/// (by name) outside the `states` it is allowed in, else `f` on the instance.
fn in_states(
    c: *mut c_void,
    what: &str,
    states: &[State],
    f: impl FnOnce(&mut Instance) -> Fmi2Status,
) -> Fmi2Status {
    guarded(|| match instance(c) {
        Some(i) => i.refuse_unless(what, states).unwrap_or_else(|| f(i)),
        None => FMI2_ERROR,
    })
}

/// The body of the `fmi2Get…`/`fmi2Set…` calls on `n` values: as [`in_states`], then no
/// values is a success and a NULL array (`any_null`) an error naming the call.
fn on_values(
    c: *mut c_void,
    what: &str,
    states: &[State],
    n: usize,
    any_null: bool,
    f: impl FnOnce(&mut Instance) -> Fmi2Status,
) -> Fmi2Status {
    in_states(c, what, states, |i| {
        if n == 0 {
            FMI2_OK
        } else if any_null {
            i.fail(&format!("{what}: a NULL array for {n} values"))
        } else {
            f(i)
        }
    })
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
            state: Instantiated,
            vars: Vec::new(),
            reals: Vec::new(),
            ints: Vec::new(),
            strings: Vec::new(),
            resources: cstr(fmu_resource_location).and_then(file_uri_to_path),
            start_time: 0.0,
            plant: None,
            controller: None,
            controller_samples: 0,
            dirty: true,
            last_successful_time: 0.0,
            terminated: false,
        };
        if model.is_none() {
            inst.log(
                FMI2_ERROR,
                "logStatusError",
                &format!(
                    "fmi2Instantiate: the GUID {} is neither ttas_plant's {} nor \
                     ttas_controller's {} (a modelDescription.xml from another build?)",
                    cstr(fmu_guid).unwrap_or("(none)"),
                    Model::Plant.guid(),
                    Model::Controller.guid()
                ),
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

/// `fmi2SetDebugLogging`: switches the `logAll` messages on or off (warnings and errors are
/// always logged).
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
    in_states(c, "fmi2SetupExperiment", allowed::SETUP, |i| {
        if !start_time.is_finite() {
            return i.fail(&format!(
                "fmi2SetupExperiment: the start time must be finite, got {start_time}"
            ));
        }
        i.start_time = start_time;
        i.last_successful_time = start_time;
        FMI2_OK
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    in_states(c, "fmi2EnterInitializationMode", allowed::SETUP, |i| {
        i.state = Initialisation;
        FMI2_OK
    })
}

/// `fmi2ExitInitializationMode`: builds the plant (or the law) from the parameters.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    in_states(
        c,
        "fmi2ExitInitializationMode",
        allowed::EXIT_INIT,
        |i| match i.exit_initialisation() {
            Ok(()) => {
                i.state = StepComplete;
                FMI2_OK
            }
            Err(e) => i.fail(&format!("fmi2ExitInitializationMode: {e}")),
        },
    )
}

/// `fmi2Terminate`.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    in_states(c, "fmi2Terminate", allowed::TERMINATE, |i| {
        i.state = Terminated;
        FMI2_OK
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
            i.state = Instantiated;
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
    let function = if integer {
        "fmi2GetInteger"
    } else {
        "fmi2GetReal"
    };
    on_values(
        c,
        function,
        allowed::GET,
        n,
        vr.is_null() || value.is_null(),
        |i| {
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
                    None => {
                        return i.fail(&format!(
                            "{function}: there is no variable with value reference {r}"
                        ))
                    }
                }
            }
            FMI2_OK
        },
    )
}

unsafe fn set_values<T: Copy>(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const T,
    integer: bool,
    conv: fn(T) -> f64,
) -> Fmi2Status {
    let function = if integer {
        "fmi2SetInteger"
    } else {
        "fmi2SetReal"
    };
    on_values(
        c,
        function,
        allowed::SET,
        n,
        vr.is_null() || value.is_null(),
        |i| {
            // SAFETY: FMI contract: `n` value references and `n` values.
            let (vrs, vals) = unsafe {
                (
                    std::slice::from_raw_parts(vr, n),
                    std::slice::from_raw_parts(value, n),
                )
            };
            for (&r, &x) in vrs.iter().zip(vals) {
                if let Err(e) = i.set(r, integer, conv(x)) {
                    return i.fail(&format!("{function}: {e}"));
                }
            }
            FMI2_OK
        },
    )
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

fn no_variables(c: *mut c_void, n: usize, what: &str, states: &[State]) -> Fmi2Status {
    in_states(c, what, states, |i| {
        if n == 0 {
            FMI2_OK
        } else {
            i.fail(&format!("{what}: the model has no variables of this type"))
        }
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
    no_variables(c, n, "fmi2GetBoolean", allowed::GET)
}

/// `fmi2SetBoolean` (no Boolean variables).
#[no_mangle]
pub extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *const c_int,
) -> Fmi2Status {
    no_variables(c, n, "fmi2SetBoolean", allowed::SET)
}

/// `fmi2GetString`: the plant's `plant_spec` (the controller has no String variables). The
/// pointers stay valid until the string is set again or the instance is freed or reset.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut *const c_char,
) -> Fmi2Status {
    on_values(
        c,
        "fmi2GetString",
        allowed::GET,
        n,
        vr.is_null() || value.is_null(),
        |i| {
            // SAFETY: FMI contract: `n` value references and `n` writable pointers.
            let (vrs, out) = unsafe {
                (
                    std::slice::from_raw_parts(vr, n),
                    std::slice::from_raw_parts_mut(value, n),
                )
            };
            for (k, &r) in vrs.iter().enumerate() {
                match i.string_index(r) {
                    Some(j) => out[k] = i.strings[j].as_ptr(),
                    None => {
                        return i.fail(&format!(
                            "fmi2GetString: there is no String variable with value reference {r}"
                        ))
                    }
                }
            }
            FMI2_OK
        },
    )
}

/// `fmi2SetString`: the plant's `plant_spec` (a parameter: in Instantiated or Initialization
/// Mode). The description is built when set: one the library refuses is refused (`fmi2Error`,
/// the message naming its key), the parameter keeping its previous value; `fmi2Reset` then
/// makes the instance usable again.
///
/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const *const c_char,
) -> Fmi2Status {
    on_values(
        c,
        "fmi2SetString",
        allowed::SET,
        n,
        vr.is_null() || value.is_null(),
        |i| {
            // SAFETY: FMI contract: `n` value references and `n` string pointers.
            let (vrs, vals) = unsafe {
                (
                    std::slice::from_raw_parts(vr, n),
                    std::slice::from_raw_parts(value, n),
                )
            };
            for (&r, &p) in vrs.iter().zip(vals) {
                if let Err(e) = i.set_string(r, p) {
                    return i.fail(&format!("fmi2SetString: {e}"));
                }
            }
            FMI2_OK
        },
    )
}

impl Instance {
    fn string_index(&self, vr: c_uint) -> Option<usize> {
        let i = vr.checked_sub(STRING_BASE)? as usize;
        (i < self.strings.len()).then_some(i)
    }

    /// Sets the string parameter `vr` to the C string `p` (NULL: the empty string), the
    /// description checked by building it.
    fn set_string(&mut self, vr: c_uint, p: *const c_char) -> Result<(), String> {
        let j = self
            .string_index(vr)
            .ok_or_else(|| format!("there is no String variable with value reference {vr}"))?;
        if !matches!(self.state, Instantiated | Initialisation) {
            return Err("the parameter plant_spec is fixed: set it before \
                        fmi2ExitInitializationMode"
                .into());
        }
        let value = if p.is_null() {
            CString::default()
        } else {
            // SAFETY: a NUL-terminated string (FMI contract).
            unsafe { CStr::from_ptr(p) }.to_owned()
        };
        let text = value
            .to_str()
            .map_err(|e| format!("plant_spec: not UTF-8: {e}"))?;
        if !text.is_empty() {
            plant_of_spec(text, self.resources.as_deref(), false)
                .map_err(|e| format!("plant_spec: {e}"))?;
        }
        self.strings[j] = value;
        self.dirty = true;
        Ok(())
    }
}

fn unsupported(c: *mut c_void, what: &str, states: &[State]) -> Fmi2Status {
    in_states(c, what, states, |i| {
        i.fail(&format!(
            "{what} is not supported (see the capability flags in modelDescription.xml)"
        ))
    })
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
    unsupported(c, "fmi2GetDirectionalDerivative", allowed::GET)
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
    unsupported(c, "fmi2SetRealInputDerivatives", allowed::SET)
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
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        allowed::OUTPUT_DERIVATIVES,
    )
}

/// `fmi2DoStep`: one communication step of `communication_step_size` = `n·sample_period`
/// \[s\] (`n ≥ 1`; the plant takes `n` samples with its inputs held, the controller `n`
/// samples of its law with its inputs held) from `current_communication_point` (the model's
/// time). Both are compared to the rounding of times ([`ttas_ffi::TIME_RTOL`]: 1e-9 relative to
/// `max(|t|, step)`). `fmi2Discard` when the plant stops on an event inside the step
/// (`fmi2GetRealStatus(fmi2LastSuccessfulTime)` gives the event time;
/// `fmi2GetBooleanStatus(fmi2Terminated)` is then true).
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
    unsupported(c, "fmi2CancelStep", allowed::CANCEL)
}

/// `fmi2GetStatus`: `fmi2Discard` (no asynchronous step).
#[no_mangle]
pub extern "C" fn fmi2GetStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    status_query(c, "fmi2GetStatus", |_| FMI2_DISCARD)
}

/// The body of the `fmi2Get…Status` functions: refused outside their states, else `f`.
fn status_query(c: *mut c_void, what: &str, f: impl FnOnce(&Instance) -> Fmi2Status) -> Fmi2Status {
    in_states(c, what, allowed::STATUS, |i| f(i))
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
    status_query(c, "fmi2GetRealStatus", |i| {
        if kind == FMI2_LAST_SUCCESSFUL_TIME && !value.is_null() {
            // SAFETY: a valid pointer (checked non-NULL; FMI contract).
            unsafe { *value = i.last_successful_time };
            FMI2_OK
        } else {
            FMI2_DISCARD
        }
    })
}

/// `fmi2GetIntegerStatus`: `fmi2Discard` (no such status).
#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    status_query(c, "fmi2GetIntegerStatus", |_| FMI2_DISCARD)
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
    status_query(c, "fmi2GetBooleanStatus", |i| {
        if kind == FMI2_TERMINATED && !value.is_null() {
            // SAFETY: a valid pointer (checked non-NULL; FMI contract).
            unsafe { *value = c_int::from(i.terminated) };
            FMI2_OK
        } else {
            FMI2_DISCARD
        }
    })
}

/// `fmi2GetStringStatus`: `fmi2Discard` (no such status).
#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Fmi2Status {
    status_query(c, "fmi2GetStringStatus", |_| FMI2_DISCARD)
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

    /// The description's refusals name the key, in the library's sentence (no debug form);
    /// what the plant FMU cannot carry is refused by key; a run may go past the description's
    /// `simulation.duration` (the master's stop time rules).
    #[test]
    fn plant_spec_refusals_name_the_key() {
        let base = "[simulation]\nduration = 0.1\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
                    [ship]\nkind = \"still\"\n[controller]\nkind = \"none\"\n";
        let e = plant_of_spec(&format!("{base}[crane]\nl_mn = -0.6\n"), None, false).unwrap_err();
        assert_eq!(e, "key `crane.l_mn`: expected a number >= 0, got -0.6");
        let e = plant_of_spec(
            &format!("{base}[sensors]\nsuite = \"typical\"\n"),
            None,
            false,
        );
        assert!(e.unwrap_err().starts_with("key `sensors.suite`: "));
        let e = plant_of_spec(&format!("{base}[sensors]\nlatency_s = 0.02\n"), None, false);
        assert!(e.unwrap_err().starts_with("key `sensors.latency_s`: "));
        let e = plant_of_spec(
            &base.replace("0.1\n", "0.1\nlaw = \"continuous\"\n"),
            None,
            false,
        );
        assert!(e.unwrap_err().starts_with("key `simulation.law`: "));
        let e = plant_of_spec("[simulation]\nduration = \"x\"\n", None, false).unwrap_err();
        // A parse error: the parser's message with the line and column.
        assert!(e.starts_with("TOML, line 2, column 12: "), "{e}");
        let e = plant_of_spec("{\"simulation\": 3}", None, false).unwrap_err();
        assert!(e.starts_with("JSON, line 1, "), "{e}");
        let mut plant = plant_of_spec(base, None, false).unwrap();
        for _ in 0..20 {
            plant.step(0.02, [20.0; 3]).unwrap();
        }
        assert!((plant.output().t - 0.4).abs() < 1e-12);
    }

    #[test]
    fn variable_layout_matches_the_offsets() {
        let p = model_variables(Model::Plant);
        assert_eq!(p[P_INPUTS].name, "T1_cmd");
        assert_eq!(p[P_SHIP].name, "ship_rx_in");
        assert_eq!(p[P_HOIST - 1].name, "ship_z_ddot_in");
        assert_eq!(p[P_HOIST].name, "hoist_l_in");
        assert_eq!(p[P_MEAS - 1].name, "hoist_l_dot_in");
        let int = |i: usize| {
            p.iter()
                .filter(|v| v.ty == VarType::Integer)
                .nth(i)
                .unwrap()
                .name
                .as_str()
        };
        assert_eq!(
            [
                int(I_EXCITATION),
                int(I_HOIST),
                int(I_FLAGS),
                int(I_SPEED_EVENTS)
            ],
            ["excitation", "hoist", "flags", "speed_events"]
        );
        assert_eq!(p[P_MEAS].name, "theta");
        assert_eq!(p[P_SAMPLE_PERIOD].name, "sample_period");
        assert_eq!(
            model_variables(Model::Controller)[C_SAMPLE_PERIOD].name,
            "sample_period"
        );
        assert_eq!(p[P_EXTRA + 3].name, "F_R");
        assert_eq!(p[P_POSE].name, "payload_vx");
        assert_eq!(p[P_YAW].name, "yaw");
        assert_eq!(p[P_YAW + 7 + vars::N_STATE - 1].name, "state_12");
        assert_eq!(
            p.iter().filter(|v| v.ty == VarType::Real).count(),
            P_YAW + 20
        );
        assert_eq!(int(I_STATE_DIM), "state_dim");
        let strings: Vec<&Var> = p.iter().filter(|v| v.ty == VarType::String).collect();
        assert_eq!(strings.len(), 1);
        assert_eq!(
            (strings[0].name.as_str(), strings[0].vr),
            ("plant_spec", STRING_BASE)
        );
        let c = model_variables(Model::Controller);
        assert_eq!(c[C_INPUTS].name, "theta");
        assert_eq!(c[C_OUTPUTS].name, "T1_cmd");
        for vars in [&p, &c] {
            let reals: Vec<u32> = vars
                .iter()
                .filter(|v| v.ty == VarType::Real)
                .map(|v| v.vr)
                .collect();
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
