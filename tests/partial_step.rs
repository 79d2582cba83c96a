//! fmi2Discard for a step done only partly, and the status functions around
//! it (standard §4.2.3), with a test absorber whose solver "fails" half-way
//! through any step driven faster than 1 m/s; FMI 3.0's fmi3Error for it
//! (fmi3Discard would leave the instance as it was before the call).

mod common;

use ehsa::fmi::exports::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::logger::{Logger, Sink};
use ehsa::fmi::types::*;
use ehsa::registry::{ModelEntry, TEST_MODELS};

/// The test absorber whose solver "fails" half-way through any step
/// driven faster than 1 m/s.
fn half_way() -> &'static ModelEntry {
    TEST_MODELS.iter().find(|m| m.identifier == "HalfWay").expect("feature test-models")
}

fn started() -> fmi2Component {
    common::started_test_model(half_way(), 1.0)
}

#[test]
fn a_partial_step_is_discarded_and_reported_with_its_last_successful_time() {
    let c = started();
    let (v, f) = (common::vr(half_way(), "v"), common::vr(half_way(), "F"));
    // SAFETY: c is a live instance from started_test_model, freed once, at
    // the end; every pointer is to a local or a constant (one element each,
    // matching nvr = 1) that outlives its call; before is NULL for
    // fmi2GetFMUstate, then the live state it made until it is freed.
    unsafe {
        assert_eq!(fmi2SetReal(c, &v, 1, &0.5), 0);
        assert_eq!(fmi2DoStep(c, 1.0, 0.1, 0), 0);
        let mut before: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut before), 0);

        assert_eq!(fmi2SetReal(c, &v, 1, &2.0), 0);
        assert_eq!(fmi2DoStep(c, 1.1, 0.1, 0), 2, "fmi2Discard");
        let mut t = 0.0;
        assert_eq!(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t), 0);
        assert!((t - 1.15).abs() < 1e-12, "last successful time {t}");
        let mut terminated = 7;
        assert_eq!(fmi2GetBooleanStatus(c, fmi2Terminated, &mut terminated), 0);
        assert_eq!(terminated, fmi2False, "the FMU does not ask to end the simulation");
        let mut s = 0u32;
        assert_eq!(fmi2GetStatus(c, fmi2DoStepStatus, &mut s), 2, "no asynchronous step: status not available");
        let mut x = 0;
        assert_eq!(fmi2GetIntegerStatus(c, fmi2DoStepStatus, &mut x), 2);
        let mut text: fmi2String = std::ptr::null();
        assert_eq!(fmi2GetStringStatus(c, fmi2PendingStatus, &mut text), 2);
        let mut out = 0.0;
        assert_eq!(fmi2GetReal(c, &f, 1, &mut out), 0, "outputs stay readable in step failed");

        // A master recovers: restore the state before the step, shorter steps.
        assert_eq!(fmi2SetFMUstate(c, before), 0);
        assert_eq!(fmi2SetReal(c, &v, 1, &0.9), 0);
        assert_eq!(fmi2DoStep(c, 1.1, 0.05, 0), 0);
        assert_eq!(fmi2GetReal(c, &f, 1, &mut out), 0);
        assert!((out - 0.15).abs() < 1e-12, "state after recovery {out}");
        assert_eq!(fmi2FreeFMUstate(c, &mut before), 0);
        fmi2FreeInstance(c);
    }
}

#[test]
fn after_a_discard_only_the_allowed_calls_are_accepted() {
    let c = started();
    // SAFETY: c and c2 are live instances from started_test_model, each freed
    // once, at the end; the value pointers are to constants, one element
    // each, matching nvr = 1.
    unsafe {
        assert_eq!(fmi2SetReal(c, &common::vr(half_way(), "v"), 1, &2.0), 0);
        assert_eq!(fmi2DoStep(c, 1.0, 0.1, 0), 2);
        assert_eq!(fmi2DoStep(c, 1.0, 0.1, 0), 3, "no further step in step failed");
        fmi2Reset(c);
        let c2 = started();
        assert_eq!(fmi2SetReal(c2, &common::vr(half_way(), "v"), 1, &2.0), 0);
        assert_eq!(fmi2DoStep(c2, 1.0, 0.1, 0), 2);
        assert_eq!(fmi2Terminate(c2), 0, "terminate is allowed in step failed");
        fmi2FreeInstance(c2);
        fmi2FreeInstance(c);
    }
}

#[test]
fn cancel_step_is_refused_because_steps_are_synchronous() {
    let c = started();
    // SAFETY: c is a live instance from started_test_model, freed once, here;
    // no other pointer argument.
    unsafe {
        assert_eq!(fmi2CancelStep(c), 3, "canRunAsynchronuously=false: no step is ever in progress");
        fmi2FreeInstance(c);
    }
}

#[test]
fn types_platform_and_version_are_the_standard_strings() {
    // SAFETY: both functions return a pointer to a static NUL-terminated
    // string of the library (a C string literal).
    let platform = unsafe { std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()) };
    // SAFETY: as above.
    let version = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
    let version3 = ehsa::fmi::exports3::fmi3GetVersion();
    assert!(!version3.is_null(), "fmi3GetVersion gave NULL");
    // SAFETY: as above, checked non-null.
    let version3 = unsafe { std::ffi::CStr::from_ptr(version3) };
    assert_eq!(platform.to_str().unwrap(), "default");
    assert_eq!(version.to_str().unwrap(), "2.0");
    assert_eq!(version3.to_str().unwrap(), "3.0");
}

#[test]
fn derivatives_of_a_model_that_was_never_initialised_are_refused() {
    let inst = Instance::new(
        half_way(),
        Logger::new(Sink::Fmi2(None), std::ptr::null_mut(), "t", true),
        ehsa::fmi::state::Interface::CoSimulation,
    );
    let c = Box::into_raw(Box::new(inst)) as fmi2Component;
    let (f, v) = (common::vr(half_way(), "F"), common::vr(half_way(), "v"));
    let mut out = 0.0;
    // SAFETY: c is a boxed Instance, as fmi2Instantiate would return it,
    // freed once, at the end; f, v, out and the constants are one element
    // each, matching the counts of 1, and outlive the calls.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 3, "illegal call: the instance goes to the error state");
        // Allowed in the error state by the state table, but there is no valid model to probe.
        assert_eq!(fmi2GetRealOutputDerivatives(c, &f, 1, &1, &mut out), 3);
        assert_eq!(fmi2GetDirectionalDerivative(c, &f, 1, &v, 1, &1.0, &mut out), 3);
        fmi2FreeInstance(c);
    }
}

/// An FMI 3.0 instance of the half-way model, initialised at t = 1 s,
/// logging to the thread's log.
fn started3() -> ehsa::fmi::types3::fmi3Instance {
    use ehsa::fmi::exports3::*;
    let inst = Instance::new(
        half_way(),
        Logger::new(Sink::Fmi3(common::host3::thread_logger()), std::ptr::null_mut(), "t", true),
        ehsa::fmi::state::Interface::CoSimulation,
    );
    let c = Box::into_raw(Box::new(inst)) as ehsa::fmi::types3::fmi3Instance;
    // SAFETY: c is a boxed Instance, as fmi3InstantiateCoSimulation would
    // return it; these calls take no other pointer.
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 1.0, false, 0.0), 0);
        assert_eq!(fmi3ExitInitializationMode(c), 0);
    }
    c
}

#[test]
fn fmi3_a_partial_step_is_an_error_from_which_a_restored_state_recovers() {
    use ehsa::fmi::exports3::*;
    let c = started3();
    let (v, f) = (common::vr(half_way(), "v"), common::vr(half_way(), "F"));
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
    // SAFETY: c is a live instance from started3, freed once, at the end;
    // every pointer is to a local or a constant (one element each, matching
    // the counts of 1) that outlives its call; before is NULL for
    // fmi3GetFMUState, then the live state it made until it is freed.
    unsafe {
        assert_eq!(fmi3SetFloat64(c, &v, 1, &0.5, 1), 0);
        assert_eq!(fmi3DoStep(c, 1.0, 0.1, false, &mut event, &mut terminate, &mut early, &mut last), 0);
        assert_eq!((event, terminate, early), (false, false, false));
        assert!((last - 1.1).abs() < 1e-12, "{last}");
        let mut before: ehsa::fmi::types3::fmi3FMUState = std::ptr::null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut before), 0);

        assert_eq!(fmi3SetFloat64(c, &v, 1, &2.0, 1), 0);
        common::take_log();
        assert_eq!(fmi3DoStep(c, 1.1, 0.1, false, &mut event, &mut terminate, &mut early, &mut last), 3, "fmi3Error");
        let log = common::take_log();
        assert!(
            log.iter().any(|(s, _, m)| *s == 3 && m.contains("fmi3DoStep: step from t = 1.1 s with h = 0.1 s done only up to t = 1.15")),
            "{log:?}"
        );
        assert_eq!((*(c as *mut Instance)).state, ehsa::fmi::state::State::Error, "FMI 3.0: terminated after an error");
        let mut out = 0.0;
        assert_eq!(fmi3GetFloat64(c, &f, 1, &mut out, 1), 0, "values stay readable (for debugging) after the error");
        assert_eq!(fmi3DoStep(c, 1.15, 0.1, false, &mut event, &mut terminate, &mut early, &mut last), 3, "no further step");

        // A master recovers: restore the state before the step, shorter steps.
        assert_eq!(fmi3SetFMUState(c, before), 0);
        assert_eq!(fmi3SetFloat64(c, &v, 1, &0.9, 1), 0);
        assert_eq!(fmi3DoStep(c, 1.1, 0.05, false, &mut event, &mut terminate, &mut early, &mut last), 0);
        assert_eq!((event, terminate, early), (false, false, false));
        assert!((last - 1.15).abs() < 1e-12, "{last}");
        assert_eq!(fmi3GetFloat64(c, &f, 1, &mut out, 1), 0);
        assert!((out - 0.15).abs() < 1e-12, "state after recovery {out}");
        assert_eq!(fmi3FreeFMUState(c, &mut before), 0);
        assert_eq!(fmi3Terminate(c), 0);
        fmi3FreeInstance(c);
    }
}
