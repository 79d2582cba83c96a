//! The 75 exported `fmi3*` symbols of `fmi3Functions.h`. The same
//! [`Instance`] serves them as serves the `fmi2*` ones: each export turns C
//! arguments into Rust ones and runs through [`guarded`]. The functions of
//! interfaces this FMU does not offer (Model Exchange, Scheduled Execution,
//! clocks, event and configuration mode) are exported as the standard
//! requires and refuse every call with the reason.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::CStr;

use model_description::Kind;

use super::exports::{entry, free_instance, guid, new_instance, set_debug_logging};
use super::ffi::{free_state, put, serialize_into, slice, slice_mut, snapshot, text};
use super::guard::{guarded, guarded_static};
use super::instance::{Failure, Instance};
use super::logger::{Logger, Sink};
use super::state::Func;
use super::types::Status;
use super::types3::*;

const VERSION: &CStr = c"3.0";

/// FMI 3.0 arrays carry their own length: every variable here is a scalar,
/// so it must equal the number of value references.
fn same_count(inst: &Instance, func: Func, n_refs: usize, n_values: usize, what: &str) -> Result<(), Failure> {
    if n_refs == n_values {
        Ok(())
    } else {
        Err(inst.fail(func, format!("{what} = {n_values}, expected {n_refs} (every variable of this FMU is a scalar)")))
    }
}

/// A call this FMU does not offer: an error, with `why`, through the logger.
fn refuse(instance: fmi3Instance, name: &str, why: &str) -> fmi3Status {
    guarded(instance, Func::Unsupported, |_| Err(Failure::error(format!("{name}: not supported: {why}"))))
}

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const std::ffi::c_char {
    VERSION.as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: the host's arguments, as FMI 3.0 gives them (same as FMI 2.0's).
    unsafe { set_debug_logging(instance, loggingOn, nCategories, categories) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // Early return and intermediate variables need intermediate update,
    // which this FMU does not provide (providesIntermediateUpdate = false):
    // their arguments change nothing.
    guarded_static(std::ptr::null_mut(), || {
        // SAFETY: NUL-terminated strings or NULL (FMI 3.0 §2.2.1).
        let (name, token) = unsafe { (text(instanceName).unwrap_or("?"), guid(instantiationToken, "instantiationToken")) };
        let logger = Logger::new(Sink::Fmi3(logMessage), instanceEnvironment, name, loggingOn);
        let entry = entry(name, token).and_then(|e| match eventModeUsed {
            false => Ok(e),
            true => Err("eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)".to_string()),
        });
        new_instance("fmi3InstantiateCoSimulation", entry, logger)
    })
}

/// Instantiation for an interface this FMU does not offer: NULL, and why.
fn not_co_simulation(func: &str, name: fmi3String, environment: fmi3InstanceEnvironment, log: fmi3LogMessageCallback) -> fmi3Instance {
    guarded_static(std::ptr::null_mut(), || {
        // SAFETY: NUL-terminated or NULL (FMI 3.0 §2.2.1).
        let name = unsafe { text(name) }.unwrap_or("?");
        let logger = Logger::new(Sink::Fmi3(log), environment, name, true);
        new_instance(func, Err("this FMU is Co-Simulation only (use fmi3InstantiateCoSimulation)".into()), logger)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    not_co_simulation("fmi3InstantiateModelExchange", instanceName, instanceEnvironment, logMessage)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    not_co_simulation("fmi3InstantiateScheduledExecution", instanceName, instanceEnvironment, logMessage)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: an instance of this library or NULL (the standard's contract).
    unsafe { free_instance(instance) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let tolerance = toleranceDefined.then_some(tolerance);
    let stop = stopTimeDefined.then_some(stopTime);
    guarded(instance, Func::EnterInitializationMode, |inst| {
        inst.setup_experiment(tolerance, startTime, stop)?;
        inst.enter_initialization_mode()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    guarded(instance, Func::ExitInitializationMode, Instance::exit_initialization_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    guarded(instance, Func::Terminate, Instance::terminate)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    guarded(instance, Func::Reset, Instance::reset)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as its count argument says, valid for the call (FMI 3.0 §2.2.6).
    guarded(instance, Func::GetReal, |inst| unsafe {
        same_count(inst, Func::GetReal, nValueReferences, nValues, "nValues")?;
        inst.get_real(slice(valueReferences, nValueReferences, "valueReferences[]")?, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, Func::SetReal, |inst| unsafe {
        same_count(inst, Func::SetReal, nValueReferences, nValues, "nValues")?;
        inst.set_real(slice(valueReferences, nValueReferences, "valueReferences[]")?, slice(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, Func::GetInteger, |inst| unsafe {
        same_count(inst, Func::GetInteger, nValueReferences, nValues, "nValues")?;
        inst.get_integer(slice(valueReferences, nValueReferences, "valueReferences[]")?, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, Func::SetInteger, |inst| unsafe {
        same_count(inst, Func::SetInteger, nValueReferences, nValues, "nValues")?;
        slice(values, nValues, "values[]")?;
        inst.set_read_only(Func::SetInteger, slice(valueReferences, nValueReferences, "valueReferences[]")?, |k| {
            matches!(k, Kind::Integer { .. })
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64; only `bool` values are written.
    guarded(instance, Func::GetBoolean, |inst| unsafe {
        same_count(inst, Func::GetBoolean, nValueReferences, nValues, "nValues")?;
        inst.get_boolean(slice(valueReferences, nValueReferences, "valueReferences[]")?, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64; the values are read as bytes (a host's
    // C bool may hold any byte, a Rust bool only 0 or 1).
    guarded(instance, Func::SetBoolean, |inst| unsafe {
        same_count(inst, Func::SetBoolean, nValueReferences, nValues, "nValues")?;
        inst.set_boolean(slice(valueReferences, nValueReferences, "valueReferences[]")?, slice(values as *const u8, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, Func::GetString, |inst| unsafe {
        same_count(inst, Func::GetString, nValueReferences, nValues, "nValues")?;
        inst.get_string(slice(valueReferences, nValueReferences, "valueReferences[]")?, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, Func::SetString, |inst| unsafe {
        same_count(inst, Func::SetString, nValueReferences, nValues, "nValues")?;
        slice(values, nValues, "values[]")?;
        inst.set_read_only(Func::SetString, slice(valueReferences, nValueReferences, "valueReferences[]")?, |k| {
            matches!(k, Kind::String { .. })
        })
    })
}

/// A get or set of a type no variable of this FMU has: the arrays are
/// checked, then any value reference is refused (unknown, or of another type).
///
/// # Safety
/// As for `fmi3GetFloat64`'s arguments; `values` is only checked for NULL.
unsafe fn absent_type<T>(
    instance: fmi3Instance,
    name: &str,
    type_name: &str,
    refs: (*const u32, usize),
    values: (*const T, usize),
) -> fmi3Status {
    guarded(instance, Func::Unsupported, |inst| {
        let at = |e: Failure| Failure::error(format!("{name}: {}", e.message));
        if refs.1 != values.1 {
            return Err(Failure::error(format!("{name}: nValues = {}, expected {} (every variable is a scalar)", values.1, refs.1)));
        }
        // SAFETY: by this function's contract.
        let vrs = unsafe { slice(refs.0, refs.1, "valueReferences[]") }.map_err(at)?;
        // SAFETY: by this function's contract.
        unsafe { slice(values.0, values.1, "values[]") }.map_err(at)?;
        inst.no_variable_of_type(name, vrs, type_name)
    })
}

/// The get and set of each FMI 3.0 type that no variable here has.
macro_rules! absent_types {
    ($($get:ident / $set:ident: $t:ty = $type_name:literal;)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: the host's arrays, as fmi3GetFloat64's.
            unsafe { absent_type(instance, stringify!($get), $type_name, (valueReferences, nValueReferences), (values as *const $t, nValues)) }
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: the host's arrays, as fmi3SetFloat64's.
            unsafe { absent_type(instance, stringify!($set), $type_name, (valueReferences, nValueReferences), (values, nValues)) }
        }
    )+};
}

absent_types! {
    fmi3GetFloat32 / fmi3SetFloat32: fmi3Float32 = "Float32";
    fmi3GetInt8 / fmi3SetInt8: fmi3Int8 = "Int8";
    fmi3GetUInt8 / fmi3SetUInt8: fmi3UInt8 = "UInt8";
    fmi3GetInt16 / fmi3SetInt16: fmi3Int16 = "Int16";
    fmi3GetUInt16 / fmi3SetUInt16: fmi3UInt16 = "UInt16";
    fmi3GetUInt32 / fmi3SetUInt32: fmi3UInt32 = "UInt32";
    fmi3GetInt64 / fmi3SetInt64: fmi3Int64 = "Int64";
    fmi3GetUInt64 / fmi3SetUInt64: fmi3UInt64 = "UInt64";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: the host's arrays, as fmi3GetFloat64's.
    unsafe { absent_type(instance, "fmi3GetBinary", "Binary", (valueReferences, nValueReferences), (values as *const fmi3Binary, nValues)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: the host's arrays, as fmi3SetFloat64's.
    unsafe { absent_type(instance, "fmi3SetBinary", "Binary", (valueReferences, nValueReferences), (values, nValues)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Clock,
) -> fmi3Status {
    // SAFETY: the host's arrays; a clock array has one element per reference.
    unsafe { absent_type(instance, "fmi3GetClock", "Clock", (valueReferences, nValueReferences), (values as *const u8, nValueReferences)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Clock,
) -> fmi3Status {
    // SAFETY: as in fmi3GetClock.
    unsafe { absent_type(instance, "fmi3SetClock", "Clock", (valueReferences, nValueReferences), (values as *const u8, nValueReferences)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: NULL (refused) or one state slot, NULL or a live state of this library.
    guarded(instance, Func::GetFMUstate, |inst| unsafe { put(inst, Func::GetFMUstate, FMUState, inst.snapshot()) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    // SAFETY: NULL (refused) or a live state of this library.
    guarded(instance, Func::SetFMUstate, |inst| unsafe { inst.restore(snapshot(inst, Func::SetFMUstate, FMUState)?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: as in fmi3GetFMUState.
    guarded(instance, Func::FreeFMUstate, |inst| unsafe { free_state(inst, Func::FreeFMUstate, FMUState) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(instance: fmi3Instance, FMUState: fmi3FMUState, size: *mut usize) -> fmi3Status {
    // SAFETY: NULL (refused) or a live state of this library; `size` NULL (refused) or one element.
    guarded(instance, Func::SerializedFMUstateSize, |inst| unsafe {
        let out = slice_mut(size, 1, "size")?;
        out[0] = snapshot(inst, Func::SerializedFMUstateSize, FMUState)?.serialize().len();
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3SerializedFMUStateSize; the buffer NULL (refused) or `size` bytes.
    guarded(instance, Func::SerializeFMUstate, |inst| unsafe {
        serialize_into(inst, Func::SerializeFMUstate, FMUState, serializedState, size)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the buffer NULL (refused) or `size` bytes; the slot as in fmi3GetFMUState.
    guarded(instance, Func::DeSerializeFMUstate, |inst| unsafe {
        let new = inst.deserialize(slice(serializedState, size, "serializedState")?)?;
        put(inst, Func::DeSerializeFMUstate, FMUState, new)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    let func = Func::GetDirectionalDerivative;
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, func, |inst| unsafe {
        same_count(inst, func, nKnowns, nSeed, "nSeed")?;
        same_count(inst, func, nUnknowns, nSensitivity, "nSensitivity")?;
        let (u, k) = (slice(unknowns, nUnknowns, "unknowns[]")?, slice(knowns, nKnowns, "knowns[]")?);
        inst.directional_derivative(u, k, slice(seed, nSeed, "seed[]")?, slice_mut(sensitivity, nSensitivity, "sensitivity[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    let func = Func::GetAdjointDerivative;
    // SAFETY: as in fmi3GetFloat64.
    guarded(instance, func, |inst| unsafe {
        same_count(inst, func, nUnknowns, nSeed, "nSeed")?;
        same_count(inst, func, nKnowns, nSensitivity, "nSensitivity")?;
        let (u, k) = (slice(unknowns, nUnknowns, "unknowns[]")?, slice(knowns, nKnowns, "knowns[]")?);
        inst.adjoint_derivative(u, k, slice(seed, nSeed, "seed[]")?, slice_mut(sensitivity, nSensitivity, "sensitivity[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    let func = Func::GetRealOutputDerivatives;
    // SAFETY: as in fmi3GetFloat64; `orders` has one element per reference.
    guarded(instance, func, |inst| unsafe {
        same_count(inst, func, nValueReferences, nValues, "nValues")?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences[]")?;
        inst.output_derivatives(vrs, slice(orders, nValueReferences, "orders[]")?, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: each output NULL (refused, before the step) or one element.
    guarded(instance, Func::DoStep, |inst| unsafe {
        let event = slice_mut(eventHandlingNeeded, 1, "eventHandlingNeeded")?;
        let terminate = slice_mut(terminateSimulation, 1, "terminateSimulation")?;
        let early = slice_mut(earlyReturn, 1, "earlyReturn")?;
        let last = slice_mut(lastSuccessfulTime, 1, "lastSuccessfulTime")?;
        let status = inst.do_step(currentCommunicationPoint, communicationStepSize)?;
        // No events and no early return; a discarded step cannot be
        // continued (the instance only terminates, resets or is restored).
        (event[0], terminate[0], early[0]) = (false, status == Status::Discard, false);
        last[0] = inst.last_successful_time();
        Ok(status)
    })
}

const NO_EVENT_MODE: &str = "this FMU has no event mode (hasEventMode = false): after fmi3ExitInitializationMode it is in step mode, and fmi3DoStep never asks for event handling";
const NO_CONFIGURATION: &str = "this FMU declares no structural parameters, so it has no configuration or reconfiguration mode";
const NO_DEPENDENCIES: &str = "providesPerElementDependencies = false: the dependencies are the ModelStructure's in modelDescription.xml";
const NO_CLOCKS: &str = "this FMU declares no clocks";
const NOT_ME: &str = "a Model Exchange function: this FMU is Co-Simulation only";
const NOT_SE: &str = "a Scheduled Execution function: this FMU is Co-Simulation only";

/// Exports that refuse every call, with the reason: their signatures are
/// the header's, their arguments unused.
macro_rules! refused {
    ($($why:ident => { $(fn $name:ident($($arg:ident: $t:ty),*);)+ })+) => {$($(
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance $(, $arg: $t)*) -> fmi3Status {
            refuse(instance, stringify!($name), $why)
        }
    )+)+};
}

refused! {
    NO_EVENT_MODE => {
        fn fmi3EnterEventMode();
        fn fmi3EnterStepMode();
        fn fmi3EvaluateDiscreteStates();
        fn fmi3UpdateDiscreteStates(_a: *mut fmi3Boolean, _b: *mut fmi3Boolean, _c: *mut fmi3Boolean, _d: *mut fmi3Boolean, _e: *mut fmi3Boolean, _f: *mut fmi3Float64);
    }
    NO_CONFIGURATION => {
        fn fmi3EnterConfigurationMode();
        fn fmi3ExitConfigurationMode();
    }
    NO_DEPENDENCIES => {
        fn fmi3GetNumberOfVariableDependencies(_vr: fmi3ValueReference, _n: *mut usize);
        fn fmi3GetVariableDependencies(_vr: fmi3ValueReference, _a: *mut usize, _b: *mut fmi3ValueReference, _c: *mut usize, _d: *mut fmi3DependencyKind, _n: usize);
    }
    NO_CLOCKS => {
        fn fmi3GetIntervalDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3Float64, _q: *mut fmi3IntervalQualifier);
        fn fmi3GetIntervalFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3UInt64, _b: *mut fmi3UInt64, _q: *mut fmi3IntervalQualifier);
        fn fmi3GetShiftDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3Float64);
        fn fmi3GetShiftFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3UInt64, _b: *mut fmi3UInt64);
        fn fmi3SetIntervalDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3Float64);
        fn fmi3SetIntervalFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3UInt64, _b: *const fmi3UInt64);
        fn fmi3SetShiftDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3Float64);
        fn fmi3SetShiftFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3UInt64, _b: *const fmi3UInt64);
    }
    NOT_ME => {
        fn fmi3EnterContinuousTimeMode();
        fn fmi3CompletedIntegratorStep(_no_set: fmi3Boolean, _a: *mut fmi3Boolean, _b: *mut fmi3Boolean);
        fn fmi3SetTime(_t: fmi3Float64);
        fn fmi3SetContinuousStates(_x: *const fmi3Float64, _n: usize);
        fn fmi3GetContinuousStateDerivatives(_x: *mut fmi3Float64, _n: usize);
        fn fmi3GetEventIndicators(_x: *mut fmi3Float64, _n: usize);
        fn fmi3GetContinuousStates(_x: *mut fmi3Float64, _n: usize);
        fn fmi3GetNominalsOfContinuousStates(_x: *mut fmi3Float64, _n: usize);
        fn fmi3GetNumberOfEventIndicators(_n: *mut usize);
        fn fmi3GetNumberOfContinuousStates(_n: *mut usize);
    }
    NOT_SE => {
        fn fmi3ActivateModelPartition(_clock: fmi3ValueReference, _t: fmi3Float64);
    }
}
