//! Walks every cell of the FMI 2.0 state tables of Co-Simulation (standard
//! §4.2.4) and Model Exchange (§3.2.3) for every model: each function is
//! called in each state of an instance of each interface with
//! valid arguments, and must be refused (fmi2Error plus a message naming the
//! call and the state, or the interface it belongs to) exactly where the
//! standard forbids it, and elsewhere
//! return the status it documents (fmi2OK, or fmi2Discard with a message
//! for the status kinds this FMU never has, or fmi2Error with a message
//! naming the capability for the input and output derivatives of a model
//! that declares it does not offer them). The expected table is the one
//! in `common/table.rs`, transcribed from the standard independently of
//! `src/fmi/state.rs`.

mod common;

use common::table::{expected_allowed, refusal, states, ALL};
use common::*;
use ehsa::fmi::exports::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types::*;
use ehsa::registry::{self, ModelEntry};

/// What a call with the arguments of [`call`] returns where it is allowed,
/// and what its message then says (if it must say something).
fn documented(entry: &ModelEntry, name: &str) -> (u32, Option<&'static str>) {
    let capabilities = entry.capabilities;
    match name {
        // This FMU never returns fmi2Pending: these kinds are not available.
        "GetStatus" | "GetIntegerStatus" | "GetStringStatus" => (Status::Discard as u32, Some("not available")),
        // The capabilities a model without input ramps (the quarter car) declares false.
        "SetRealInputDerivatives" if !capabilities.can_interpolate_inputs => (Status::Error as u32, Some("canInterpolateInputs = false")),
        "GetRealOutputDerivatives" if capabilities.max_output_derivative_order == 0 => {
            (Status::Error as u32, Some("maxOutputDerivativeOrder = 0"))
        }
        _ => (Status::Ok as u32, None),
    }
}

/// Valid arguments for every call: value references of the model, and an
/// FMU state of the instance with its serialized bytes.
struct Args {
    f: u32,
    v: u32,
    steps: u32,
    identifier: u32,
    boolean: Option<u32>,
    saved: fmi2FMUstate,
    bytes: Vec<u8>,
    /// The continuous states after initialisation, and a buffer for
    /// the event indicators (Model Exchange).
    x: Vec<f64>,
    z: Vec<f64>,
}

/// Call `name` on `c`; returns its status (FreeInstance: 0) and any FMU
/// state the call made (for the caller to free).
///
/// # Safety
/// `c` is a live instance (from fmi2Instantiate, not freed; FreeInstance
/// frees it if allowed), and `a.saved` is NULL or a live state of this
/// library.
unsafe fn call(c: fmi2Component, name: &str, a: &mut Args) -> (u32, fmi2FMUstate) {
    let (mut r, mut i, mut b, mut s, mut st) = (0.0f64, 0i32, 0i32, std::ptr::null::<fmi2Char>(), 0u32);
    let mut made: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let order = 1i32;
    let (nx, nz) = (a.x.len(), a.z.len());
    let mut info = fmi2EventInfo::default();
    let (mut enter, mut terminate) = (0, 0);
    let null_vr = std::ptr::null::<u32>();
    let (nb, pb) = match &a.boolean {
        Some(vr) => (1, vr as *const u32),
        None => (0, null_vr),
    };
    // SAFETY: c and a.saved are as this function's contract requires; every
    // other pointer is to a local of this function, a field of `a` or a
    // constant, each outliving its call and holding as many elements as the
    // count passed with it (1 for the value arrays; buf, a.bytes, a.x and
    // a.z go with their own lengths); the NULL arrays (categories, null_vr, pb without a
    // Boolean) go only with a count of 0.
    let status = unsafe {
        match name {
            "SetDebugLogging" => fmi2SetDebugLogging(c, 1, 0, std::ptr::null()),
            "FreeInstance" => {
                fmi2FreeInstance(c);
                0
            }
            "SetupExperiment" => fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            "EnterInitializationMode" => fmi2EnterInitializationMode(c),
            "ExitInitializationMode" => fmi2ExitInitializationMode(c),
            "Terminate" => fmi2Terminate(c),
            "Reset" => fmi2Reset(c),
            "GetReal" => fmi2GetReal(c, &a.f, 1, &mut r),
            "GetInteger" => fmi2GetInteger(c, &a.steps, 1, &mut i),
            "GetBoolean" => fmi2GetBoolean(c, pb, nb, &mut b),
            "GetString" => fmi2GetString(c, &a.identifier, 1, &mut s),
            "SetReal" => fmi2SetReal(c, &a.v, 1, &0.1),
            // No Integer or String variable is settable, nor a Boolean in every
            // state: an empty set is the valid call in each.
            "SetInteger" => fmi2SetInteger(c, null_vr, 0, &i),
            "SetBoolean" => fmi2SetBoolean(c, null_vr, 0, &b),
            "SetString" => fmi2SetString(c, null_vr, 0, &s),
            "GetFMUstate" => fmi2GetFMUstate(c, &mut made),
            "SetFMUstate" => fmi2SetFMUstate(c, a.saved),
            "FreeFMUstate" => {
                let s = fmi2FreeFMUstate(c, &mut a.saved);
                if s == 0 {
                    assert!(a.saved.is_null(), "fmi2FreeFMUstate left the pointer set");
                }
                s
            }
            "SerializedFMUstateSize" => {
                let s = fmi2SerializedFMUstateSize(c, a.saved, &mut size);
                if s == 0 {
                    assert_eq!(size, a.bytes.len());
                }
                s
            }
            "SerializeFMUstate" => {
                let mut buf = vec![0u8; a.bytes.len()];
                let s = fmi2SerializeFMUstate(c, a.saved, buf.as_mut_ptr() as *mut fmi2Byte, buf.len());
                if s == 0 {
                    assert_eq!(buf, a.bytes);
                }
                s
            }
            "DeSerializeFMUstate" => fmi2DeSerializeFMUstate(c, a.bytes.as_ptr() as *const fmi2Byte, a.bytes.len(), &mut made),
            "GetDirectionalDerivative" => fmi2GetDirectionalDerivative(c, &a.f, 1, &a.v, 1, &1.0, &mut r),
            "SetRealInputDerivatives" => fmi2SetRealInputDerivatives(c, &a.v, 1, &order, &0.0),
            "GetRealOutputDerivatives" => fmi2GetRealOutputDerivatives(c, &a.f, 1, &order, &mut r),
            "DoStep" => fmi2DoStep(c, 0.0, 1e-3, 1),
            "CancelStep" => fmi2CancelStep(c),
            "GetStatus" => fmi2GetStatus(c, fmi2DoStepStatus, &mut st),
            "GetRealStatus" => fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut r),
            "GetIntegerStatus" => fmi2GetIntegerStatus(c, fmi2DoStepStatus, &mut i),
            "GetBooleanStatus" => fmi2GetBooleanStatus(c, fmi2Terminated, &mut b),
            "GetStringStatus" => fmi2GetStringStatus(c, fmi2PendingStatus, &mut s),
            "EnterEventMode" => fmi2EnterEventMode(c),
            "NewDiscreteStates" => fmi2NewDiscreteStates(c, &mut info),
            "EnterContinuousTimeMode" => fmi2EnterContinuousTimeMode(c),
            "CompletedIntegratorStep" => fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
            "SetTime" => fmi2SetTime(c, 0.0),
            "SetContinuousStates" => fmi2SetContinuousStates(c, a.x.as_ptr(), nx),
            "GetEventIndicators" => fmi2GetEventIndicators(c, a.z.as_mut_ptr(), nz),
            "GetContinuousStates" => fmi2GetContinuousStates(c, a.x.as_mut_ptr(), nx),
            "GetDerivatives" => fmi2GetDerivatives(c, a.x.clone().as_mut_ptr(), nx),
            "GetNominalsOfContinuousStates" => fmi2GetNominalsOfContinuousStates(c, a.x.clone().as_mut_ptr(), nx),
            other => panic!("no call for {other}"),
        }
    };
    if status == 0 {
        assert!(r.is_finite(), "{name} gave {r}");
    }
    (status, made)
}

fn walk(entry: &'static ModelEntry, interface: Interface) -> usize {
    let model = entry.identifier;
    let boolean = (entry.variables)().iter().position(|v| matches!(v.kind, model_description::Kind::Boolean { .. }));
    let (nx, nz) = continuous_sizes(entry);
    let mut checked = 0;
    for &state in states(interface) {
        let allowed = expected_allowed(interface, state);
        for name in ALL {
            // Initialised first, so the values behind each state are valid.
            let c = initialized_as(entry, interface);
            let mut x = vec![0.0; nx];
            let mut saved: fmi2FMUstate = std::ptr::null_mut();
            let mut bytes = Vec::new();
            // SAFETY: c is a live instance from initialized_as; &mut saved is
            // a local slot, NULL for the first call, then the live state it
            // made; &mut n is a local; bytes holds the n bytes passed, x the
            // nx states.
            unsafe {
                assert_eq!(fmi2GetFMUstate(c, &mut saved), 0);
                let mut n = 0;
                assert_eq!(fmi2SerializedFMUstateSize(c, saved, &mut n), 0);
                bytes.resize(n, 0u8);
                assert_eq!(fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr() as *mut fmi2Byte, n), 0);
                if interface == Interface::ModelExchange {
                    assert_eq!(fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), 0);
                }
                if name == "FreeInstance" {
                    assert_eq!(fmi2FreeFMUstate(c, &mut saved), 0);
                }
            }
            let io = Io::of(entry);
            let mut args = Args {
                f: io.outputs[0],
                v: io.drive,
                steps: vr(entry, "steps"),
                identifier: vr(entry, "model_identifier"),
                boolean: boolean.map(model_description::value_reference),
                saved,
                bytes,
                x,
                z: vec![0.0; nz],
            };
            // SAFETY: c is a live instance from fmi2Instantiate (an Instance
            // this crate boxed); no FMI call is running, so nothing else
            // accesses it during this write of one field.
            unsafe { (*(c as *mut Instance)).state = state };
            take_log();
            // SAFETY: c is live (just set up above); args.saved is NULL (freed
            // above for FreeInstance) or the live state made above.
            let (status, made) = unsafe { call(c, name, &mut args) };
            let log = take_log();
            let refused = log.iter().any(|(s, _, m)| *s == Status::Error as u32 && m.contains(&refusal(interface, name, state)));
            let at = format!("{model} ({}): {name} in {state:?}", interface.text());
            if allowed.contains(&name) {
                assert!(!refused, "{at} was refused: {log:?}");
                let (expected, why) = documented(entry, name);
                assert_eq!(status, expected, "{at}: {log:?}");
                let worst = log.iter().map(|(s, ..)| *s).max().unwrap_or(0);
                assert!(worst <= status, "{at} returned {status} but logged {log:?}");
                if let Some(why) = why {
                    assert!(log.iter().any(|(s, _, m)| *s == status && m.contains(why)), "{at}: {log:?}");
                }
            } else {
                if name != "FreeInstance" {
                    assert_eq!(status, Status::Error as u32, "{at} returned {status}");
                }
                assert!(refused, "{at}: no message naming the call and state: {log:?}");
            }
            if name != "FreeInstance" || refused {
                // SAFETY: c is still live (not a FreeInstance that was
                // carried out) and freed once, here, after its states; made
                // and args.saved are each NULL (skipped) or a live state the
                // calls above made and did not free; &mut s is a local slot.
                unsafe {
                    (*(c as *mut Instance)).state = State::Error;
                    for mut s in [made, args.saved] {
                        if !s.is_null() {
                            assert_eq!(fmi2FreeFMUstate(c, &mut s), 0);
                        }
                    }
                    fmi2FreeInstance(c);
                }
            }
            checked += 1;
        }
    }
    checked
}

#[test]
fn every_state_function_cell_follows_the_standard_in_every_model() {
    assert!(registry::all().next().is_some());
    for entry in registry::all() {
        assert_eq!(walk(entry, Interface::CoSimulation), 9 * ALL.len(), "{}", entry.identifier);
        assert_eq!(walk(entry, Interface::ModelExchange), 7 * ALL.len(), "{}", entry.identifier);
    }
}

#[test]
fn a_refused_call_leaves_the_instance_in_the_error_state() {
    for entry in registry::all() {
        let c = instantiate(entry);
        // SAFETY: c is a live instance from fmi2Instantiate (an Instance this
        // crate boxed), freed once, at the end; the field reads happen
        // between FMI calls, so nothing else accesses it then.
        unsafe {
            assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), Status::Error as u32);
            assert_eq!((*(c as *mut Instance)).state, State::Error);
            assert_eq!(fmi2Reset(c), Status::Ok as u32);
            assert_eq!((*(c as *mut Instance)).state, State::Instantiated);
            fmi2FreeInstance(c);
        }
    }
}
