//! The library defines the FMI 2.0 C types itself (so building an FMU needs
//! no libclang). This test holds them to fmi-sys's bindgen output of the
//! official headers: every exported function must coerce to the header's
//! `fmi2…TYPE`, and the callback struct and constants must match.

use std::mem::{align_of, offset_of, size_of};

use ehsa::fmi::exports::*;
use ehsa::fmi::types as ours;
use fmi_sys::fmi2 as sys;

#[test]
fn exported_functions_have_the_header_signatures() {
    // Each line fails to compile if a signature drifts from the header.
    let _: sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: sys::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: sys::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: sys::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: sys::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: sys::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: sys::fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: sys::fmi2ResetTYPE = Some(fmi2Reset);
    let _: sys::fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: sys::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: sys::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: sys::fmi2GetStringTYPE = Some(fmi2GetString);
    let _: sys::fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: sys::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: sys::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: sys::fmi2SetStringTYPE = Some(fmi2SetString);
    let _: sys::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: sys::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: sys::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: sys::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: sys::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: sys::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: sys::fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: sys::fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: sys::fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: sys::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: sys::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: sys::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: sys::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
    // Model Exchange (fmi2NewDiscreteStates: below, with its struct).
    let _: sys::fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
    let _: sys::fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
    let _: sys::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
    let _: sys::fmi2SetTimeTYPE = Some(fmi2SetTime);
    let _: sys::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
    let _: sys::fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
    let _: sys::fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
    let _: sys::fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
    let _: sys::fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
}

#[test]
fn new_discrete_states_matches_the_header_given_the_same_event_info_layout() {
    use ours::fmi2EventInfo as Ours;
    use sys::fmi2EventInfo as Sys;
    assert_eq!((size_of::<Ours>(), align_of::<Ours>()), (size_of::<Sys>(), align_of::<Sys>()));
    assert_eq!(offset_of!(Ours, newDiscreteStatesNeeded), offset_of!(Sys, newDiscreteStatesNeeded));
    assert_eq!(offset_of!(Ours, terminateSimulation), offset_of!(Sys, terminateSimulation));
    assert_eq!(offset_of!(Ours, nominalsOfContinuousStatesChanged), offset_of!(Sys, nominalsOfContinuousStatesChanged));
    assert_eq!(offset_of!(Ours, valuesOfContinuousStatesChanged), offset_of!(Sys, valuesOfContinuousStatesChanged));
    assert_eq!(offset_of!(Ours, nextEventTimeDefined), offset_of!(Sys, nextEventTimeDefined));
    assert_eq!(offset_of!(Ours, nextEventTime), offset_of!(Sys, nextEventTime));
    type OurNewDiscreteStates = unsafe extern "C" fn(ours::fmi2Component, *mut Ours) -> ours::fmi2Status;
    let f: OurNewDiscreteStates = fmi2NewDiscreteStates;
    // SAFETY: identical argument layouts, checked above.
    let _: sys::fmi2NewDiscreteStatesTYPE =
        unsafe { std::mem::transmute::<Option<OurNewDiscreteStates>, sys::fmi2NewDiscreteStatesTYPE>(Some(f)) };
}

#[test]
fn instantiate_matches_the_header_given_the_same_callback_layout() {
    // fmi2Instantiate takes our struct; it is the header's if the layouts agree.
    assert_eq!(size_of::<ours::fmi2CallbackFunctions>(), size_of::<sys::fmi2CallbackFunctions>());
    assert_eq!(align_of::<ours::fmi2CallbackFunctions>(), align_of::<sys::fmi2CallbackFunctions>());
    assert_eq!(offset_of!(ours::fmi2CallbackFunctions, logger), offset_of!(sys::fmi2CallbackFunctions, logger));
    assert_eq!(offset_of!(ours::fmi2CallbackFunctions, allocateMemory), offset_of!(sys::fmi2CallbackFunctions, allocateMemory));
    assert_eq!(offset_of!(ours::fmi2CallbackFunctions, freeMemory), offset_of!(sys::fmi2CallbackFunctions, freeMemory));
    assert_eq!(offset_of!(ours::fmi2CallbackFunctions, stepFinished), offset_of!(sys::fmi2CallbackFunctions, stepFinished));
    assert_eq!(offset_of!(ours::fmi2CallbackFunctions, componentEnvironment), offset_of!(sys::fmi2CallbackFunctions, componentEnvironment));
    type OurInstantiate = unsafe extern "C" fn(
        ours::fmi2String,
        ours::fmi2Type,
        ours::fmi2String,
        ours::fmi2String,
        *const ours::fmi2CallbackFunctions,
        ours::fmi2Boolean,
        ours::fmi2Boolean,
    ) -> ours::fmi2Component;
    let f: OurInstantiate = fmi2Instantiate;
    // SAFETY: identical argument layouts, checked above.
    let _: sys::fmi2InstantiateTYPE = unsafe { std::mem::transmute::<Option<OurInstantiate>, sys::fmi2InstantiateTYPE>(Some(f)) };
    // The logger callback type is the header's exactly: no conversion needed.
    let logger: ours::fmi2CallbackLogger = None;
    let _: sys::fmi2CallbackLogger = logger;
}

#[test]
fn constants_match_the_header() {
    use ours::Status;
    assert_eq!(Status::Ok as u32, sys::fmi2Status_fmi2OK);
    assert_eq!(Status::Warning as u32, sys::fmi2Status_fmi2Warning);
    assert_eq!(Status::Discard as u32, sys::fmi2Status_fmi2Discard);
    assert_eq!(Status::Error as u32, sys::fmi2Status_fmi2Error);
    assert_eq!(Status::Fatal as u32, sys::fmi2Status_fmi2Fatal);
    assert_eq!(ours::fmi2CoSimulation, sys::fmi2Type_fmi2CoSimulation);
    assert_eq!(ours::fmi2ModelExchange, sys::fmi2Type_fmi2ModelExchange);
    assert_eq!(ours::fmi2DoStepStatus, sys::fmi2StatusKind_fmi2DoStepStatus);
    assert_eq!(ours::fmi2PendingStatus, sys::fmi2StatusKind_fmi2PendingStatus);
    assert_eq!(ours::fmi2LastSuccessfulTime, sys::fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(ours::fmi2Terminated, sys::fmi2StatusKind_fmi2Terminated);
    assert_eq!(ours::fmi2True as u32, sys::fmi2True);
    assert_eq!(ours::fmi2False as u32, sys::fmi2False);
    // SAFETY: both functions return a pointer to a static NUL-terminated
    // string of the library (a C string literal).
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) }.to_bytes_with_nul(), sys::fmi2Version);
    // SAFETY: as above.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()) }.to_bytes_with_nul(), sys::fmi2TypesPlatform);
}

/// Every exported `fmi3*` function coerces to the header's `fmi3…TYPE`
/// (fmi-sys binds the FMI 3.0 typedefs as function-pointer options).
#[test]
fn exported_fmi3_functions_have_the_header_signatures() {
    use ehsa::fmi::exports3::*;
    use fmi_sys::fmi3 as sys3;
    let _: sys3::fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: sys3::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: sys3::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: sys3::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: sys3::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: sys3::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: sys3::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: sys3::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: sys3::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: sys3::fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: sys3::fmi3ResetTYPE = Some(fmi3Reset);
    let _: sys3::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: sys3::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: sys3::fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: sys3::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: sys3::fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: sys3::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: sys3::fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: sys3::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: sys3::fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: sys3::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: sys3::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: sys3::fmi3GetStringTYPE = Some(fmi3GetString);
    let _: sys3::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: sys3::fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: sys3::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: sys3::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: sys3::fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: sys3::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: sys3::fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: sys3::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: sys3::fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: sys3::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: sys3::fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: sys3::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: sys3::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: sys3::fmi3SetStringTYPE = Some(fmi3SetString);
    let _: sys3::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: sys3::fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: sys3::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: sys3::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: sys3::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: sys3::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: sys3::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: sys3::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: sys3::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: sys3::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: sys3::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: sys3::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: sys3::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: sys3::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: sys3::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: sys3::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: sys3::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: sys3::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: sys3::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: sys3::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: sys3::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: sys3::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: sys3::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: sys3::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
    let _: sys3::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: sys3::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: sys3::fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: sys3::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: sys3::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: sys3::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: sys3::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: sys3::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: sys3::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: sys3::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: sys3::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: sys3::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: sys3::fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: sys3::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
}

#[test]
fn fmi3_types_and_constants_match_the_header() {
    use ehsa::fmi::types3 as ours3;
    use fmi_sys::fmi3 as sys3;
    use ours::Status;
    assert_eq!(Status::Ok as u32, sys3::fmi3Status_fmi3OK);
    assert_eq!(Status::Warning as u32, sys3::fmi3Status_fmi3Warning);
    assert_eq!(Status::Discard as u32, sys3::fmi3Status_fmi3Discard);
    assert_eq!(Status::Error as u32, sys3::fmi3Status_fmi3Error);
    assert_eq!(Status::Fatal as u32, sys3::fmi3Status_fmi3Fatal);
    // The callback types are the header's exactly: no conversion needed.
    let log: ours3::fmi3LogMessageCallback = None;
    let _: sys3::fmi3LogMessageCallback = log;
    let update: ours3::fmi3IntermediateUpdateCallback = None;
    let _: sys3::fmi3IntermediateUpdateCallback = update;
    // SAFETY: a pointer to a static NUL-terminated string (a C string literal).
    let version = unsafe { std::ffi::CStr::from_ptr(ehsa::fmi::exports3::fmi3GetVersion()) };
    assert_eq!(version.to_bytes_with_nul(), sys3::fmi3Version);
}
