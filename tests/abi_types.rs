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
