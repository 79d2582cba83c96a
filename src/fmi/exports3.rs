//! The 75 exported `fmi3*` symbols of `fmi3Functions.h`. The same
//! [`Instance`] serves them as serves the `fmi2*` ones: each export turns C
//! arguments into Rust ones and runs through [`guarded`]. The functions of
//! features this FMU does not offer (Scheduled Execution, clocks,
//! configuration mode, event mode in Co-Simulation, evaluating discrete
//! states apart, per-element dependencies) are exported as the standard
//! requires and refuse every call with the reason.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::CStr;

use super::exports::{entry, free_instance, guid, new_instance, set_debug_logging};
use super::ffi::{self, element_mut, slice, slice_mut, text};
use super::guard::{guarded, guarded_static, instance as instance_of};
use super::instance::{Failure, FmiResult, Instance};
use super::logger::{Logger, Sink};
use super::state::{Func, Interface};
use super::types::Status;
use super::types3::*;

const VERSION: &CStr = c"3.0";

/// FMI 3.0 arrays carry their own length: every variable here is a scalar,
/// so it must equal the number of value references.
#[inline(always)]
fn same_count(inst: &Instance, func: Func, n_refs: usize, n_values: usize, what: &str) -> Result<(), Failure> {
    scalar_count(n_refs, n_values, what).map_err(|why| inst.fail(func, why))
}

/// Whether `n_values` (named `what`) can go with `n_refs` value
/// references, or why not (inlined: a host's every get and set asks).
#[inline(always)]
fn scalar_count(n_refs: usize, n_values: usize, what: &str) -> Result<(), String> {
    if n_refs == n_values {
        Ok(())
    } else {
        Err(not_scalars(n_refs, n_values, what))
    }
}

#[cold]
#[inline(never)]
fn not_scalars(n_refs: usize, n_values: usize, what: &str) -> String {
    format!("{what} = {n_values}, expected {n_refs} (every variable of this FMU is a scalar)")
}

/// A call this FMU does not offer: an error, with `why`, through the logger.
fn refuse(instance: fmi3Instance, name: &str, why: &str) -> fmi3Status {
    guarded(instance, Func::Unsupported, |inst| inst.unoffered(name, why))
}

/// Event mode is Model Exchange's alone here: a Co-Simulation instance
/// (`hasEventMode = false`) refuses its calls as a feature not offered.
fn co_simulation(instance: fmi3Instance) -> bool {
    instance_of(instance).is_some_and(|inst| inst.interface == Interface::CoSimulation)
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
        let (name, token) = unsafe { (text(instanceName), guid(instantiationToken, "instantiationToken")) };
        let logger = Logger::new(Sink::Fmi3(logMessage), instanceEnvironment, name.unwrap_or("?"), loggingOn);
        let entry = entry(name, token).and_then(|e| match eventModeUsed {
            false => Ok((e, Interface::CoSimulation)),
            true => Err("eventModeUsed = true, but this FMU's Co-Simulation has no event mode (hasEventMode = false)".to_string()),
        });
        new_instance("fmi3InstantiateCoSimulation", entry, logger)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    guarded_static(std::ptr::null_mut(), || {
        // SAFETY: NUL-terminated strings or NULL (FMI 3.0 §2.2.1).
        let (name, token) = unsafe { (text(instanceName), guid(instantiationToken, "instantiationToken")) };
        let logger = Logger::new(Sink::Fmi3(logMessage), instanceEnvironment, name.unwrap_or("?"), loggingOn);
        new_instance("fmi3InstantiateModelExchange", entry(name, token).map(|e| (e, Interface::ModelExchange)), logger)
    })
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
    guarded_static(std::ptr::null_mut(), || {
        // SAFETY: NUL-terminated or NULL (FMI 3.0 §2.2.1).
        let name = unsafe { text(instanceName) }.unwrap_or("?");
        let logger = Logger::new(Sink::Fmi3(logMessage), instanceEnvironment, name, true);
        let why = "this FMU offers Co-Simulation and Model Exchange, not Scheduled Execution";
        new_instance("fmi3InstantiateScheduledExecution", Err(why.into()), logger)
    })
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

/// A get of scalars: `body` gets the value references and as many values.
///
/// # Safety
/// `refs` and `values` are NULL (refused) or hold as many elements as
/// their counts say, valid for the call (FMI 3.0 §2.2.6).
unsafe fn get_values<T>(
    instance: fmi3Instance,
    func: Func,
    refs: (*const fmi3ValueReference, usize),
    values: (*mut T, usize),
    body: impl FnOnce(&mut Instance, &[u32], &mut [T]) -> FmiResult,
) -> fmi3Status {
    guarded(instance, func, |inst| {
        same_count(inst, func, refs.1, values.1, "nValues")?;
        // SAFETY: by this function's contract.
        let (vrs, out) = unsafe { (slice(refs.0, refs.1, "valueReferences[]")?, slice_mut(values.0, values.1, "values[]")?) };
        body(inst, vrs, out)
    })
}

/// A set of scalars, as [`get_values`].
///
/// # Safety
/// As [`get_values`].
unsafe fn set_values<T>(
    instance: fmi3Instance,
    func: Func,
    refs: (*const fmi3ValueReference, usize),
    values: (*const T, usize),
    body: impl FnOnce(&mut Instance, &[u32], &[T]) -> FmiResult,
) -> fmi3Status {
    guarded(instance, func, |inst| {
        same_count(inst, func, refs.1, values.1, "nValues")?;
        // SAFETY: by this function's contract.
        let (vrs, x) = unsafe { (slice(refs.0, refs.1, "valueReferences[]")?, slice(values.0, values.1, "values[]")?) };
        body(inst, vrs, x)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: the host's arrays, as FMI 3.0 §2.2.6 gives them.
    unsafe { get_values(instance, Func::GetReal, (valueReferences, nValueReferences), (values, nValues), Instance::get_real) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: the host's arrays, as FMI 3.0 §2.2.6 gives them.
    unsafe { set_values(instance, Func::SetReal, (valueReferences, nValueReferences), (values, nValues), Instance::set_real) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: the host's arrays, as FMI 3.0 §2.2.6 gives them.
    unsafe { get_values(instance, Func::GetInteger, (valueReferences, nValueReferences), (values, nValues), Instance::get_integer) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    let read_only = |inst: &mut Instance, vrs: &[u32], _: &[i32]| inst.set_read_only(Func::SetInteger, vrs);
    // SAFETY: the host's arrays, as FMI 3.0 §2.2.6 gives them.
    unsafe { set_values(instance, Func::SetInteger, (valueReferences, nValueReferences), (values, nValues), read_only) }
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
    unsafe { get_values(instance, Func::GetBoolean, (valueReferences, nValueReferences), (values, nValues), Instance::get_boolean::<bool>) }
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
    unsafe {
        set_values(
            instance,
            Func::SetBoolean,
            (valueReferences, nValueReferences),
            (values as *const u8, nValues),
            Instance::set_boolean::<u8>,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: the host's arrays, as FMI 3.0 §2.2.6 gives them.
    unsafe { get_values(instance, Func::GetString, (valueReferences, nValueReferences), (values, nValues), Instance::get_string) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    let read_only = |inst: &mut Instance, vrs: &[u32], _: &[fmi3String]| inst.set_read_only(Func::SetString, vrs);
    // SAFETY: the host's arrays, as FMI 3.0 §2.2.6 gives them.
    unsafe { set_values(instance, Func::SetString, (valueReferences, nValueReferences), (values, nValues), read_only) }
}

/// A get or set of a type no variable of this FMU has, allowed where a Get
/// (`rules` [`Func::GetReal`]) or Set ([`Func::SetReal`]) is: the arrays
/// are checked, then any value reference is refused (unknown, or of
/// another type).
///
/// # Safety
/// As for `fmi3GetFloat64`'s arguments; `values` is only checked for NULL.
unsafe fn absent_type<T>(
    instance: fmi3Instance,
    (name, rules): (&str, Func),
    type_name: &str,
    refs: (*const u32, usize),
    values: (*const T, usize),
) -> fmi3Status {
    guarded(instance, Func::Unsupported, |inst| {
        inst.check_state_as(rules, name)?;
        let at = |e: Failure| Failure::error(format!("{name}: {}", e.message));
        scalar_count(refs.1, values.1, "nValues").map_err(|why| Failure::error(format!("{name}: {why}")))?;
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
            unsafe { absent_type(instance, (stringify!($get), Func::GetReal), $type_name, (valueReferences, nValueReferences), (values as *const $t, nValues)) }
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
            unsafe { absent_type(instance, (stringify!($set), Func::SetReal), $type_name, (valueReferences, nValueReferences), (values, nValues)) }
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
    unsafe {
        absent_type(
            instance,
            ("fmi3GetBinary", Func::GetReal),
            "Binary",
            (valueReferences, nValueReferences),
            (values as *const fmi3Binary, nValues),
        )
    }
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
    unsafe { absent_type(instance, ("fmi3SetBinary", Func::SetReal), "Binary", (valueReferences, nValueReferences), (values, nValues)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: the host's arguments, as FMI 3.0 §2.2.7 gives them.
    unsafe { ffi::get_fmu_state(instance, FMUState) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    // SAFETY: as in fmi3GetFMUState.
    unsafe { ffi::set_fmu_state(instance, FMUState) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: as in fmi3GetFMUState.
    unsafe { ffi::free_fmu_state(instance, FMUState) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(instance: fmi3Instance, FMUState: fmi3FMUState, size: *mut usize) -> fmi3Status {
    // SAFETY: as in fmi3GetFMUState.
    unsafe { ffi::serialized_size(instance, FMUState, size) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFMUState.
    unsafe { ffi::serialize(instance, FMUState, serializedState, size) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as in fmi3GetFMUState.
    unsafe { ffi::deserialize(instance, serializedState, size, FMUState) }
}

/// The directional (J·seed) or the adjoint (seedᵀ·J) derivative: the seed
/// has one element per known or per unknown, the sensitivity one per the
/// other.
///
/// # Safety
/// Each array NULL (refused) or as many elements as its count, valid for
/// the call (FMI 3.0 §2.2.10).
unsafe fn derivative(
    instance: fmi3Instance,
    adjoint: bool,
    (unknowns, n_unknowns): (*const fmi3ValueReference, usize),
    (knowns, n_knowns): (*const fmi3ValueReference, usize),
    (seed, n_seed): (*const fmi3Float64, usize),
    (sensitivity, n_sensitivity): (*mut fmi3Float64, usize),
) -> fmi3Status {
    let func = if adjoint { Func::GetAdjointDerivative } else { Func::GetDirectionalDerivative };
    guarded(instance, func, |inst| {
        let (per_seed, per_sensitivity) = if adjoint { (n_unknowns, n_knowns) } else { (n_knowns, n_unknowns) };
        same_count(inst, func, per_seed, n_seed, "nSeed")?;
        same_count(inst, func, per_sensitivity, n_sensitivity, "nSensitivity")?;
        // SAFETY: by this function's contract.
        let (u, k, s, out) = unsafe {
            let u = slice(unknowns, n_unknowns, "unknowns[]")?;
            let k = slice(knowns, n_knowns, "knowns[]")?;
            (u, k, slice(seed, n_seed, "seed[]")?, slice_mut(sensitivity, n_sensitivity, "sensitivity[]")?)
        };
        if adjoint {
            inst.adjoint_derivative(u, k, s, out)
        } else {
            inst.directional_derivative(u, k, s, out)
        }
    })
}

/// The two derivative exports: one signature (the header's), `adjoint` apart.
macro_rules! derivative_exports {
    ($($name:ident: $adjoint:literal;)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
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
            // SAFETY: the host's arrays, as FMI 3.0 §2.2.10 gives them.
            unsafe { derivative(instance, $adjoint, (unknowns, nUnknowns), (knowns, nKnowns), (seed, nSeed), (sensitivity, nSensitivity)) }
        }
    )+};
}

derivative_exports! {
    fmi3GetDirectionalDerivative: false;
    fmi3GetAdjointDerivative: true;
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
        let event = element_mut(eventHandlingNeeded, "eventHandlingNeeded")?;
        let terminate = element_mut(terminateSimulation, "terminateSimulation")?;
        let early = element_mut(earlyReturn, "earlyReturn")?;
        let last = element_mut(lastSuccessfulTime, "lastSuccessfulTime")?;
        let status = inst.do_step(currentCommunicationPoint, communicationStepSize)?;
        // No events, no early return, no reason to stop: a step is done in
        // full or refused.
        (*event, *terminate, *early) = (false, false, false);
        *last = inst.last_successful_time();
        Ok(status)
    })
}

const NO_EVENT_MODE: &str = "this FMU's Co-Simulation has no event mode (hasEventMode = false): after fmi3ExitInitializationMode it is in step mode, and fmi3DoStep never asks for event handling";
const NO_EVALUATE: &str =
    "providesEvaluateDiscreteStates = false: fmi3UpdateDiscreteStates evaluates and updates the discrete states at once";
const NO_CONFIGURATION: &str = "this FMU declares no structural parameters, so it has no configuration or reconfiguration mode";
const NO_DEPENDENCIES: &str = "providesPerElementDependencies = false: the dependencies are the ModelStructure's in modelDescription.xml";
const NO_CLOCKS: &str = "this FMU declares no clocks";
const NOT_SE: &str = "a Scheduled Execution function: this FMU offers Co-Simulation and Model Exchange";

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
        fn fmi3EnterStepMode();
    }
    NO_EVALUATE => {
        fn fmi3EvaluateDiscreteStates();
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
        fn fmi3GetClock(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3Clock);
        fn fmi3SetClock(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3Clock);
        fn fmi3GetIntervalDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3Float64, _q: *mut fmi3IntervalQualifier);
        fn fmi3GetIntervalFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3UInt64, _b: *mut fmi3UInt64, _q: *mut fmi3IntervalQualifier);
        fn fmi3GetShiftDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3Float64);
        fn fmi3GetShiftFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *mut fmi3UInt64, _b: *mut fmi3UInt64);
        fn fmi3SetIntervalDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3Float64);
        fn fmi3SetIntervalFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3UInt64, _b: *const fmi3UInt64);
        fn fmi3SetShiftDecimal(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3Float64);
        fn fmi3SetShiftFraction(_vr: *const fmi3ValueReference, _n: usize, _a: *const fmi3UInt64, _b: *const fmi3UInt64);
    }
    NOT_SE => {
        fn fmi3ActivateModelPartition(_clock: fmi3ValueReference, _t: fmi3Float64);
    }
}

// ---- Model Exchange (FMI 3.0 §3.2)

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    if co_simulation(instance) {
        return refuse(instance, "fmi3EnterEventMode", NO_EVENT_MODE);
    }
    guarded(instance, Func::EnterEventMode, Instance::enter_event_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    if co_simulation(instance) {
        return refuse(instance, "fmi3UpdateDiscreteStates", NO_EVENT_MODE);
    }
    // SAFETY: each output NULL (refused, before the update) or one element.
    guarded(instance, Func::NewDiscreteStates, |inst| unsafe {
        let flags = [
            discreteStatesNeedUpdate,
            terminateSimulation,
            nominalsOfContinuousStatesChanged,
            valuesOfContinuousStatesChanged,
            nextEventTimeDefined,
        ];
        let names = [
            "discreteStatesNeedUpdate",
            "terminateSimulation",
            "nominalsOfContinuousStatesChanged",
            "valuesOfContinuousStatesChanged",
            "nextEventTimeDefined",
        ];
        let mut outs = Vec::with_capacity(flags.len());
        for (p, name) in flags.into_iter().zip(names) {
            outs.push(element_mut(p, name)?);
        }
        let time = element_mut(nextEventTime, "nextEventTime")?;
        let status = inst.update_discrete_states(Func::NewDiscreteStates)?;
        // The discrete states settle in one call; no continuous state is
        // re-initialised and no time event is scheduled.
        outs.iter_mut().for_each(|o| **o = false);
        *time = 0.0;
        Ok(status)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    guarded(instance, Func::EnterContinuousTimeMode, Instance::enter_continuous_time_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    // SAFETY: each output NULL (refused) or one element the host owns for the call.
    guarded(instance, Func::CompletedIntegratorStep, |inst| unsafe {
        let (event, terminate) = (element_mut(enterEventMode, "enterEventMode")?, element_mut(terminateSimulation, "terminateSimulation")?);
        let status = inst.completed_integrator_step()?;
        (*event, *terminate) = (false, false);
        Ok(status)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    guarded(instance, Func::SetTime, |inst| inst.set_time(time))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: NULL (refused) or nContinuousStates elements valid for the call (FMI 3.0 §3.2.3).
    guarded(instance, Func::SetContinuousStates, |inst| unsafe {
        inst.set_continuous_states(slice(continuousStates, nContinuousStates, "continuousStates[]")?)
    })
}

/// The four ME getters of a vector: one signature (the header's), the call apart.
macro_rules! vector_getters {
    ($($name:ident: $func:ident, $method:ident, $arg:literal;)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, values: *mut fmi3Float64, n: usize) -> fmi3Status {
            // SAFETY: NULL (refused) or n writable elements (FMI 3.0 §3.2.3).
            guarded(instance, Func::$func, |inst| unsafe { inst.$method(slice_mut(values, n, $arg)?) })
        }
    )+};
}

vector_getters! {
    fmi3GetContinuousStateDerivatives: GetDerivatives, get_derivatives, "derivatives[]";
    fmi3GetEventIndicators: GetEventIndicators, get_event_indicators, "eventIndicators[]";
    fmi3GetContinuousStates: GetContinuousStates, get_continuous_states, "continuousStates[]";
    fmi3GetNominalsOfContinuousStates: GetNominalsOfContinuousStates, get_nominals, "nominals[]";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(instance: fmi3Instance, nEventIndicators: *mut usize) -> fmi3Status {
    // SAFETY: NULL (refused) or one element.
    guarded(instance, Func::GetNumberOfEventIndicators, |inst| unsafe {
        *element_mut(nEventIndicators, "nEventIndicators")? = inst.number_of_indicators();
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(instance: fmi3Instance, nContinuousStates: *mut usize) -> fmi3Status {
    // SAFETY: NULL (refused) or one element.
    guarded(instance, Func::GetNumberOfContinuousStates, |inst| unsafe {
        *element_mut(nContinuousStates, "nContinuousStates")? = inst.number_of_states();
        Ok(Status::Ok)
    })
}
