//! The 44 exported `fmi2*` symbols, Co-Simulation and Model Exchange. Each
//! turns C arguments into Rust ones and runs through [`guarded`]; the
//! semantics live in [`Instance`].
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::CStr;

use super::ffi::{self, element_mut, slice, slice_mut, text};
use super::guard::{guarded, guarded_static};
use super::instance::{FmiResult, Instance};
use super::logger::{Category, Logger, Sink};
use super::state::{Func, Interface};
use super::types::*;
use crate::registry::{self, ModelEntry};

const VERSION: &CStr = c"2.0";
const TYPES_PLATFORM: &CStr = c"default";

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const fmi2Char {
    TYPES_PLATFORM.as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const fmi2Char {
    VERSION.as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guarded_static(std::ptr::null_mut(), || {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: the host passes its callbacks, checked non-null above, and
        // NUL-terminated strings or NULL (FMI 2.0 §2.1.5).
        let (cb, name, guid) = unsafe { (*functions, text(instanceName), guid(fmuGUID, "fmuGUID")) };
        let logger = Logger::new(Sink::Fmi2(cb.logger), cb.componentEnvironment, name.unwrap_or("?"), loggingOn != fmi2False);
        let interface = if fmuType == fmi2CoSimulation {
            Ok(Interface::CoSimulation)
        } else if fmuType == fmi2ModelExchange {
            Ok(Interface::ModelExchange)
        } else {
            Err(format!("fmuType {fmuType} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"))
        };
        new_instance("fmi2Instantiate", interface.and_then(|i| Ok((entry(name, guid)?, i))), logger)
    })
}

/// The boxed instance of `entry` for `interface`, or NULL with the reason
/// logged under `func`.
pub(super) fn new_instance(func: &str, entry: Result<(&'static ModelEntry, Interface), String>, logger: Logger) -> *mut std::ffi::c_void {
    match entry {
        Ok((entry, interface)) => Box::into_raw(Box::new(Instance::new(entry, logger, interface))) as *mut std::ffi::c_void,
        Err(message) => {
            logger.log(Status::Error, Category::StatusError, &format!("{func}: {message}"));
            std::ptr::null_mut()
        }
    }
}

/// The GUID (FMI 2.0) or instantiation token (FMI 3.0) argument, named
/// `arg`, as text, or why it is not usable.
///
/// # Safety
/// As [`text`].
pub(super) unsafe fn guid<'a>(p: fmi2String, arg: &str) -> Result<&'a str, String> {
    if p.is_null() {
        Err(format!("{arg} is NULL"))
    } else {
        // SAFETY: non-null and NUL-terminated by this function's contract.
        unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| format!("{arg} is not UTF-8 (a GUID is ASCII)"))
    }
}

/// The model an instance named `name` (None: NULL or not UTF-8) is asked
/// for by its GUID.
pub(super) fn entry(name: Option<&str>, guid: Result<&str, String>) -> Result<&'static ModelEntry, String> {
    if name.is_none_or(str::is_empty) {
        return Err("instanceName is NULL, empty or not UTF-8".into());
    }
    let guid = guid?;
    registry::by_guid(guid).ok_or_else(|| format!("unknown GUID {guid}: the modelDescription.xml does not belong to this binary"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: an instance of this library or NULL (the standard's contract).
    unsafe { free_instance(c) }
}

/// fmi2FreeInstance and fmi3FreeInstance.
///
/// # Safety
/// `c` is NULL or an instance of this library not freed yet.
pub(super) unsafe fn free_instance(c: fmi2Component) {
    let mut allowed = false;
    guarded(c, Func::FreeInstance, |_| {
        allowed = true;
        Ok(Status::Ok)
    });
    if allowed {
        // SAFETY: `c` is an instance fmi2Instantiate boxed and the host frees
        // once (the standard's contract; `allowed` means it was non-null).
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the host's arguments, as FMI 2.0 gives them.
    unsafe { set_debug_logging(c, loggingOn != fmi2False, nCategories, categories) }
}

/// fmi2SetDebugLogging and fmi3SetDebugLogging.
///
/// # Safety
/// `categories` is NULL or points to `n` strings, each NULL or
/// NUL-terminated, valid for the call (FMI 2.0 §2.1.2, FMI 3.0 §2.2.4).
pub(super) unsafe fn set_debug_logging(c: fmi2Component, on: bool, n: usize, categories: *const fmi2String) -> fmi2Status {
    // SAFETY: by this function's contract.
    guarded(c, Func::SetDebugLogging, |inst| unsafe {
        let ptrs = slice(categories, n, "categories[]")?;
        let names: Option<Vec<&str>> = ptrs.iter().map(|&p| text(p)).collect();
        let names = names.ok_or_else(|| inst.fail(Func::SetDebugLogging, "a category is NULL or not UTF-8"))?;
        let unknown = inst.logger.configure(on, &names);
        if unknown.is_empty() {
            return Ok(Status::Ok);
        }
        let message = format!("{}: unknown log categories {unknown:?} ignored", inst.name(Func::SetDebugLogging));
        inst.logger.log(Status::Warning, Category::StatusWarning, &message);
        Ok(Status::Warning)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let tolerance = (toleranceDefined != fmi2False).then_some(tolerance);
    let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
    guarded(c, Func::SetupExperiment, |inst| inst.setup_experiment(tolerance, startTime, stop))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    guarded(c, Func::EnterInitializationMode, Instance::enter_initialization_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    guarded(c, Func::ExitInitializationMode, Instance::exit_initialization_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    guarded(c, Func::Terminate, Instance::terminate)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    guarded(c, Func::Reset, Instance::reset)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetReal, |inst| unsafe { inst.get_real(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetInteger, |inst| unsafe { inst.get_integer(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetBoolean, |inst| unsafe { inst.get_boolean(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetString, |inst| unsafe { inst.get_string(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::SetReal, |inst| unsafe { inst.set_real(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::SetInteger, |inst| unsafe {
        slice(value, nvr, "value[]")?;
        inst.set_read_only(Func::SetInteger, slice(vr, nvr, "vr[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::SetBoolean, |inst| unsafe { inst.set_boolean(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::SetString, |inst| unsafe {
        slice(value, nvr, "value[]")?;
        inst.set_read_only(Func::SetString, slice(vr, nvr, "vr[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the host's arguments, as FMI 2.0 §2.1.8 gives them.
    unsafe { ffi::get_fmu_state(c, state) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: as in fmi2GetFMUstate.
    unsafe { ffi::set_fmu_state(c, state) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: as in fmi2GetFMUstate.
    unsafe { ffi::free_fmu_state(c, state) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    // SAFETY: as in fmi2GetFMUstate.
    unsafe { ffi::serialized_size(c, state, size) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
    // SAFETY: as in fmi2GetFMUstate; fmi2Byte is a byte.
    unsafe { ffi::serialize(c, state, bytes as *mut u8, size) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: as in fmi2GetFMUstate; fmi2Byte is a byte.
    unsafe { ffi::deserialize(c, bytes as *const u8, size, state) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetDirectionalDerivative, |inst| unsafe {
        let unknowns = slice(vUnknown_ref, nUnknown, "vUnknown_ref[]")?;
        let knowns = slice(vKnown_ref, nKnown, "vKnown_ref[]")?;
        let dv = slice(dvKnown, nKnown, "dvKnown[]")?;
        inst.directional_derivative(unknowns, knowns, dv, slice_mut(dvUnknown, nUnknown, "dvUnknown[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::SetRealInputDerivatives, |inst| unsafe {
        inst.set_input_derivatives(slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?, slice(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetRealOutputDerivatives, |inst| unsafe {
        inst.output_derivatives(slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    guarded(c, Func::DoStep, |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Steps are synchronous, so the state table makes this call an error
    // everywhere (it is allowed only in "step in progress").
    guarded(c, Func::CancelStep, |_| Ok(Status::Ok))
}

/// Status that is not available: steps never return fmi2Pending here.
fn not_available(inst: &Instance, func: Func, kind: fmi2StatusKind) -> FmiResult {
    let message = format!("{}: status kind {kind} is not available (this FMU never returns fmi2Pending)", func.name());
    inst.logger.log(Status::Discard, Category::StatusDiscard, &message);
    Ok(Status::Discard)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetStatus, |inst| unsafe {
        element_mut(value, "value")?;
        not_available(inst, Func::GetStatus, s)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetRealStatus, |inst| unsafe {
        let out = element_mut(value, "value")?;
        if s != fmi2LastSuccessfulTime {
            return not_available(inst, Func::GetRealStatus, s);
        }
        *out = inst.last_successful_time();
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetIntegerStatus, |inst| unsafe {
        element_mut(value, "value")?;
        not_available(inst, Func::GetIntegerStatus, s)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetBooleanStatus, |inst| unsafe {
        let out = element_mut(value, "value")?;
        if s != fmi2Terminated {
            return not_available(inst, Func::GetBooleanStatus, s);
        }
        // The model never asks the master to end the simulation.
        *out = fmi2False;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    // SAFETY: each pointer argument is NULL (refused) or points to as many
    // elements as the standard gives it, valid for the call (FMI 2.0 §2.1.2).
    guarded(c, Func::GetStringStatus, |inst| unsafe {
        element_mut(value, "value")?;
        not_available(inst, Func::GetStringStatus, s)
    })
}

// ---- Model Exchange (FMI 2.0 §3.2)

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    guarded(c, Func::EnterEventMode, Instance::enter_event_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: eventInfo is NULL (refused) or one struct the host owns for the call.
    guarded(c, Func::NewDiscreteStates, |inst| unsafe {
        let info = element_mut(eventInfo, "eventInfo")?;
        let status = inst.update_discrete_states(Func::NewDiscreteStates)?;
        // The discrete states settle in one call; no continuous state is
        // re-initialised and no time event is scheduled.
        *info = fmi2EventInfo::default();
        Ok(status)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    guarded(c, Func::EnterContinuousTimeMode, Instance::enter_continuous_time_mode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: each output NULL (refused) or one element the host owns for the call.
    guarded(c, Func::CompletedIntegratorStep, |inst| unsafe {
        let (event, terminate) = (element_mut(enterEventMode, "enterEventMode")?, element_mut(terminateSimulation, "terminateSimulation")?);
        let status = inst.completed_integrator_step()?;
        (*event, *terminate) = (fmi2False, fmi2False);
        Ok(status)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    guarded(c, Func::SetTime, |inst| inst.set_time(time))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: x is NULL (refused) or nx elements valid for the call (FMI 2.0 §3.2.2).
    guarded(c, Func::SetContinuousStates, |inst| unsafe { inst.set_continuous_states(slice(x, nx, "x[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: derivatives is NULL (refused) or nx writable elements (FMI 2.0 §3.2.2).
    guarded(c, Func::GetDerivatives, |inst| unsafe { inst.get_derivatives(slice_mut(derivatives, nx, "derivatives[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: fmi2Component, eventIndicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    // SAFETY: eventIndicators is NULL (refused) or ni writable elements.
    guarded(c, Func::GetEventIndicators, |inst| unsafe { inst.get_event_indicators(slice_mut(eventIndicators, ni, "eventIndicators[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: x is NULL (refused) or nx writable elements.
    guarded(c, Func::GetContinuousStates, |inst| unsafe { inst.get_continuous_states(slice_mut(x, nx, "x[]")?) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: x_nominal is NULL (refused) or nx writable elements.
    guarded(c, Func::GetNominalsOfContinuousStates, |inst| unsafe { inst.get_nominals(slice_mut(x_nominal, nx, "x_nominal[]")?) })
}
