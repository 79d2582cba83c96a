//! Walks every cell of the FMI 3.0 state machines of Co-Simulation (6
//! states) and Model Exchange (7 states) × the 71 `fmi3*` functions that
//! take an instance, for every model: each function is called through its
//! export in each state of an instance of each interface, with valid
//! arguments, and must
//! - where the state machine forbids it: return fmi3Error with a message
//!   naming the call and the state (or the interface it belongs to), and
//!   leave the instance in FMI 3.0's error state (Terminated);
//! - where this FMU does not offer the feature: return fmi3Error with a
//!   message naming the call and the reason;
//! - elsewhere: return the status this FMU documents (fmi3OK, or fmi3Error
//!   naming `maxOutputDerivativeOrder = 0` for the output derivatives of a
//!   model that declares none) and lead to the state the standard gives.
//!
//! The expected table is the one in `common/table3.rs`, transcribed from the
//! standard independently of `src/fmi/state.rs`.

mod common;

use common::host3::{call_unoffered, initialized3};
use common::table3::{self, after, cell, refusal, states, Cell};
use common::*;
use ehsa::fmi::exports3::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types3::*;
use ehsa::registry::{self, ModelEntry};

const OK: u32 = 0;
const ERROR: u32 = 3;

/// Valid arguments for every call: value references of the model, and an
/// FMU state of the instance with its serialized bytes.
struct Args {
    io: Io,
    steps: u32,
    identifier: u32,
    boolean: Option<u32>,
    saved: fmi3FMUState,
    bytes: Vec<u8>,
    /// The continuous states after initialisation, and a buffer for the
    /// event indicators (Model Exchange).
    x: Vec<f64>,
    z: Vec<f64>,
}

/// A get of no value reference of a type no variable has.
///
/// # Safety
/// `c` is a live instance.
unsafe fn empty_get<T: Default>(c: fmi3Instance, f: unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut T, usize) -> u32) -> u32 {
    let (vr, mut out) = ([0u32], [T::default()]);
    // SAFETY: c is live; both arrays outlive the call and hold more than
    // the 0 elements passed.
    unsafe { f(c, vr.as_ptr(), 0, out.as_mut_ptr(), 0) }
}

/// A set of no value reference, as [`empty_get`].
///
/// # Safety
/// `c` is a live instance.
unsafe fn empty_set<T: Default>(c: fmi3Instance, f: unsafe extern "C" fn(fmi3Instance, *const u32, usize, *const T, usize) -> u32) -> u32 {
    let (vr, values) = ([0u32], [T::default()]);
    // SAFETY: as in empty_get.
    unsafe { f(c, vr.as_ptr(), 0, values.as_ptr(), 0) }
}

/// Get or Set of one of the 13 types (`name` "Get…" or "Set…").
///
/// # Safety
/// `c` is a live instance.
unsafe fn get_set(c: fmi3Instance, name: &str, a: &Args) -> u32 {
    let (vrs, mut r) = ([a.io.outputs[0], a.io.drive], [f64::NAN; 2]);
    let (mut i, mut b, mut s) = (0i32, false, std::ptr::null::<fmi3Char>());
    let (nb, pb) = match &a.boolean {
        Some(vr) => (1, vr as *const u32),
        None => (0, vrs.as_ptr()),
    };
    let (mut size, mut bin, none) = (0usize, std::ptr::null::<u8>(), [0u32]);
    // SAFETY: c is live; every array is a local or a field of `a` holding
    // at least the count passed with it (2 for vrs and r; 1 for the
    // others; the Boolean's with its own count, 0 without one), all
    // outliving their call.
    let status = unsafe {
        match name {
            "GetFloat64" => fmi3GetFloat64(c, vrs.as_ptr(), 2, r.as_mut_ptr(), 2),
            "GetInt32" => fmi3GetInt32(c, &a.steps, 1, &mut i, 1),
            "GetBoolean" => fmi3GetBoolean(c, pb, nb, &mut b, nb),
            "GetString" => fmi3GetString(c, &a.identifier, 1, &mut s, 1),
            "SetFloat64" => fmi3SetFloat64(c, &a.io.drive, 1, &a.io.drive_value(0.1), 1),
            // No Integer or String variable is settable, nor a Boolean in
            // every state: an empty set is the valid call in each.
            "SetInt32" => empty_set(c, fmi3SetInt32),
            "SetBoolean" => empty_set(c, fmi3SetBoolean),
            "SetString" => fmi3SetString(c, none.as_ptr(), 0, &s, 0),
            "GetFloat32" => empty_get(c, fmi3GetFloat32),
            "GetInt8" => empty_get(c, fmi3GetInt8),
            "GetUInt8" => empty_get(c, fmi3GetUInt8),
            "GetInt16" => empty_get(c, fmi3GetInt16),
            "GetUInt16" => empty_get(c, fmi3GetUInt16),
            "GetUInt32" => empty_get(c, fmi3GetUInt32),
            "GetInt64" => empty_get(c, fmi3GetInt64),
            "GetUInt64" => empty_get(c, fmi3GetUInt64),
            "GetBinary" => fmi3GetBinary(c, none.as_ptr(), 0, &mut size, &mut bin, 0),
            "SetFloat32" => empty_set(c, fmi3SetFloat32),
            "SetInt8" => empty_set(c, fmi3SetInt8),
            "SetUInt8" => empty_set(c, fmi3SetUInt8),
            "SetInt16" => empty_set(c, fmi3SetInt16),
            "SetUInt16" => empty_set(c, fmi3SetUInt16),
            "SetUInt32" => empty_set(c, fmi3SetUInt32),
            "SetInt64" => empty_set(c, fmi3SetInt64),
            "SetUInt64" => empty_set(c, fmi3SetUInt64),
            "SetBinary" => fmi3SetBinary(c, none.as_ptr(), 0, &size, &bin, 0),
            other => panic!("no call for fmi3{other}"),
        }
    };
    if status == OK {
        assert!(name != "GetFloat64" || r.iter().all(|x| x.is_finite()), "{name}: {r:?}");
        // SAFETY: non-null, and fmi3GetString returned OK: a NUL-terminated
        // string the instance keeps until its next call.
        assert!(name != "GetString" || !s.is_null() && unsafe { std::ffi::CStr::from_ptr(s) }.to_str().is_ok());
    }
    status
}

/// The derivatives: directional of both outputs to the drive (2 × 1),
/// adjoint of the first output to both inputs (1 × 2).
///
/// # Safety
/// `c` is a live instance.
unsafe fn derivative(c: fmi3Instance, adjoint: bool, a: &Args) -> u32 {
    let (inputs, mut out) = ([a.io.drive, a.io.second], [f64::NAN; 2]);
    // SAFETY: c is live; each array holds the count passed with it.
    let status = unsafe {
        if adjoint {
            fmi3GetAdjointDerivative(c, a.io.outputs.as_ptr(), 1, inputs.as_ptr(), 2, &1.0, 1, out.as_mut_ptr(), 2)
        } else {
            fmi3GetDirectionalDerivative(c, a.io.outputs.as_ptr(), 2, inputs.as_ptr(), 1, &1.0, 1, out.as_mut_ptr(), 2)
        }
    };
    if status == OK {
        assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
    }
    status
}

/// Call `name` on `c`; returns its status (FreeInstance: 0) and any FMU
/// state the call made (for the caller to free).
///
/// # Safety
/// `c` is a live instance (fmi3FreeInstance frees it if allowed), and
/// `a.saved` is NULL or a live state of this library.
unsafe fn call(c: fmi3Instance, name: &str, a: &mut Args) -> (u32, fmi3FMUState) {
    let mut made: fmi3FMUState = std::ptr::null_mut();
    let (mut n, mut r, mut flags) = (0usize, f64::NAN, [true; 6]);
    let (nx, nz) = (a.x.len(), a.z.len());
    let f = a.io.outputs[0];
    let b = flags.as_mut_ptr();
    // SAFETY: c and a.saved are as this function's contract requires; every
    // other pointer is to a local (b: into the six flags), a field of `a`
    // or a constant, each outliving its call and holding at least as many
    // elements as the count passed with it (a.bytes, a.x and a.z with their
    // own lengths).
    let status = unsafe {
        match name {
            _ if name.starts_with("Get") && table3::TYPES.iter().any(|t| name[3..] == **t) => get_set(c, name, a),
            _ if name.starts_with("Set") && table3::TYPES.iter().any(|t| name[3..] == **t) => get_set(c, name, a),
            _ if table3::unoffered(Interface::ModelExchange, name).is_some() => call_unoffered(c, name, f),
            "SetDebugLogging" => fmi3SetDebugLogging(c, true, 0, std::ptr::null()),
            "FreeInstance" => {
                fmi3FreeInstance(c);
                0
            }
            "EnterInitializationMode" => fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            "ExitInitializationMode" => fmi3ExitInitializationMode(c),
            "EnterEventMode" => fmi3EnterEventMode(c),
            "Terminate" => fmi3Terminate(c),
            "Reset" => fmi3Reset(c),
            "GetFMUState" => fmi3GetFMUState(c, &mut made),
            "SetFMUState" => fmi3SetFMUState(c, a.saved),
            "FreeFMUState" => {
                let s = fmi3FreeFMUState(c, &mut a.saved);
                assert!(s != OK || a.saved.is_null(), "fmi3FreeFMUState left the pointer set");
                s
            }
            "SerializedFMUStateSize" => {
                let s = fmi3SerializedFMUStateSize(c, a.saved, &mut n);
                assert!(s != OK || n == a.bytes.len());
                s
            }
            "SerializeFMUState" => {
                let mut buf = vec![0u8; a.bytes.len()];
                let s = fmi3SerializeFMUState(c, a.saved, buf.as_mut_ptr(), buf.len());
                assert!(s != OK || buf == a.bytes);
                s
            }
            "DeserializeFMUState" => fmi3DeserializeFMUState(c, a.bytes.as_ptr(), a.bytes.len(), &mut made),
            "GetDirectionalDerivative" => derivative(c, false, a),
            "GetAdjointDerivative" => derivative(c, true, a),
            "UpdateDiscreteStates" => {
                let s = fmi3UpdateDiscreteStates(c, b, b.add(1), b.add(2), b.add(3), b.add(4), &mut r);
                assert!(s != OK || flags[..5] == [false; 5], "{flags:?}");
                s
            }
            "EnterContinuousTimeMode" => fmi3EnterContinuousTimeMode(c),
            "CompletedIntegratorStep" => {
                let s = fmi3CompletedIntegratorStep(c, true, b, b.add(1));
                assert!(s != OK || flags[..2] == [false; 2], "{flags:?}");
                s
            }
            "SetTime" => fmi3SetTime(c, 0.0),
            "SetContinuousStates" => fmi3SetContinuousStates(c, a.x.as_ptr(), nx),
            "GetContinuousStateDerivatives" => fmi3GetContinuousStateDerivatives(c, a.x.clone().as_mut_ptr(), nx),
            "GetEventIndicators" => fmi3GetEventIndicators(c, a.z.as_mut_ptr(), nz),
            "GetContinuousStates" => fmi3GetContinuousStates(c, a.x.as_mut_ptr(), nx),
            "GetNominalsOfContinuousStates" => {
                let mut nominals = vec![0.0; nx];
                let s = fmi3GetNominalsOfContinuousStates(c, nominals.as_mut_ptr(), nx);
                assert!(s != OK || nominals.iter().all(|&x| x > 0.0), "{nominals:?}");
                s
            }
            "GetNumberOfEventIndicators" => {
                let s = fmi3GetNumberOfEventIndicators(c, &mut n);
                assert!(s != OK || n == nz, "{n} event indicators, {nz} declared");
                s
            }
            "GetNumberOfContinuousStates" => {
                let s = fmi3GetNumberOfContinuousStates(c, &mut n);
                assert!(s != OK || n == nx, "{n} states, {nx} declared");
                s
            }
            "GetOutputDerivatives" => fmi3GetOutputDerivatives(c, &f, 1, &1, &mut r, 1),
            "DoStep" => {
                let s = fmi3DoStep(c, 0.0, 1e-3, false, b, b.add(1), b.add(2), &mut r);
                assert!(s != OK || (flags[..3] == [false; 3] && r == 1e-3), "{flags:?}, last successful time {r}");
                s
            }
            other => panic!("no call for fmi3{other}"),
        }
    };
    (status, made)
}

/// What an allowed call with the arguments of [`call`] returns, and what
/// its message then says (if it must say something).
fn documented(entry: &ModelEntry, name: &str) -> (u32, Option<&'static str>) {
    match name {
        // The capability a model without output derivatives (the quarter car) declares.
        "GetOutputDerivatives" if entry.capabilities.max_output_derivative_order == 0 => (ERROR, Some("maxOutputDerivativeOrder = 0")),
        _ => (OK, None),
    }
}

/// The instance's state.
///
/// # Safety
/// `c` is a live instance of this crate, no FMI call running.
unsafe fn state_of(c: fmi3Instance) -> State {
    // SAFETY: by this function's contract.
    unsafe { (*(c as *mut Instance)).state }
}

/// Walks the cells of one model and interface; the counts of the cells
/// allowed, forbidden and unoffered (required, allowed to refuse).
fn walk(entry: &'static ModelEntry, interface: Interface) -> [usize; 4] {
    let model = entry.identifier;
    let boolean = (entry.variables)().iter().position(|v| matches!(v.kind, model_description::Kind::Boolean { .. }));
    let (nx, nz) = continuous_sizes(entry);
    let mut counts = [0; 4];
    for &state in states(interface) {
        for name in table3::all() {
            let name = name.as_str();
            // Initialised first, so the values behind each state are valid.
            let c = initialized3(entry, interface);
            let mut x = vec![0.0; nx];
            let mut saved: fmi3FMUState = std::ptr::null_mut();
            let mut bytes = Vec::new();
            // SAFETY: c is a live instance from initialized3; &mut saved is a
            // local slot, NULL for the first call, then the live state it
            // made; &mut n is a local; bytes holds the n bytes passed, x the
            // nx states.
            unsafe {
                assert_eq!(fmi3GetFMUState(c, &mut saved), OK);
                let mut n = 0;
                assert_eq!(fmi3SerializedFMUStateSize(c, saved, &mut n), OK);
                bytes.resize(n, 0u8);
                assert_eq!(fmi3SerializeFMUState(c, saved, bytes.as_mut_ptr(), n), OK);
                if interface == Interface::ModelExchange {
                    assert_eq!(fmi3GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
                }
                if name == "FreeInstance" {
                    assert_eq!(fmi3FreeFMUState(c, &mut saved), OK);
                }
            }
            let mut args = Args {
                io: Io::of(entry),
                steps: vr(entry, "steps"),
                identifier: vr(entry, "model_identifier"),
                boolean: boolean.map(model_description::value_reference),
                saved,
                bytes,
                x,
                z: vec![0.0; nz],
            };
            // SAFETY: c is a live instance from fmi3Instantiate… (an Instance
            // this crate boxed); no FMI call is running, so nothing else
            // accesses it during this write of one field.
            unsafe { (*(c as *mut Instance)).state = state };
            take_log();
            // SAFETY: c is live (just set up above); args.saved is NULL (freed
            // above for FreeInstance) or the live state made above.
            let (status, made) = unsafe { call(c, name, &mut args) };
            let log = take_log();
            let at = format!("{model} ({}): fmi3{name} in {state:?}", interface.text());
            let texts = refusal(interface, name, state);
            let refused = log.iter().any(|(s, _, m)| *s == ERROR && texts.iter().all(|t| m.contains(t.as_str())));
            let expected = cell(interface, state, name);
            let freed = name == "FreeInstance" && expected == Cell::Allowed;
            match expected {
                Cell::Allowed => {
                    counts[0] += 1;
                    let (status_wanted, why) = documented(entry, name);
                    assert_eq!(status, status_wanted, "{at}: {log:?}");
                    let worst = log.iter().map(|(s, ..)| *s).max().unwrap_or(OK);
                    assert!(worst <= status, "{at} returned {status} but logged {log:?}");
                    if let Some(why) = why {
                        assert!(log.iter().any(|(s, _, m)| *s == status && m.contains(why)), "{at}: {log:?}");
                    }
                    if !freed && status == OK && name != "SetFMUState" {
                        // SAFETY: c is live (not freed: not FreeInstance); no call running.
                        assert_eq!(unsafe { state_of(c) }, after(interface, state, name), "{at}: the state it leads to");
                    }
                }
                Cell::Forbidden | Cell::Unoffered { .. } => {
                    counts[match expected {
                        Cell::Forbidden => 1,
                        Cell::Unoffered { required: true, .. } => 2,
                        _ => 3,
                    }] += 1;
                    if name != "FreeInstance" {
                        assert_eq!(status, ERROR, "{at} returned {status}");
                    }
                    assert!(refused, "{at}: no message with {texts:?}: {log:?}");
                    if state != State::Fatal {
                        // SAFETY: c is live (a refused FreeInstance frees nothing).
                        assert_eq!(unsafe { state_of(c) }, State::Error, "{at}: not in the error state after a refusal");
                    }
                }
            }
            if !freed {
                // SAFETY: c is still live (not a FreeInstance that was carried
                // out) and freed once, here, after its states; made and
                // args.saved are each NULL (skipped) or a live state the calls
                // above made and did not free; &mut s is a local slot.
                unsafe {
                    (*(c as *mut Instance)).state = State::Error;
                    for mut s in [made, args.saved] {
                        if !s.is_null() {
                            assert_eq!(fmi3FreeFMUState(c, &mut s), OK);
                        }
                    }
                    fmi3FreeInstance(c);
                }
            }
        }
    }
    counts
}

#[test]
fn every_state_function_cell_follows_the_fmi3_standard_in_every_model() {
    let functions = table3::all().len();
    assert_eq!(functions, 71, "the fmi3* functions that take an instance");
    // Cells per model (allowed, forbidden, unoffered where the standard
    // requires the refusal, unoffered where the state machine lists the
    // call): Co-Simulation's 6 states × 71, Model Exchange's 7 × 71. The
    // unoffered calls the state machine lists are the clock functions of
    // initialization mode (8) and, in Model Exchange, of event mode (4).
    let expected = [(Interface::CoSimulation, [164, 167, 87, 8]), (Interface::ModelExchange, [228, 167, 90, 12])];
    let mut models = 0;
    for entry in registry::all() {
        for (interface, counts) in expected {
            assert_eq!(walk(entry, interface), counts, "{} ({})", entry.identifier, interface.text());
            assert_eq!(counts.iter().sum::<usize>(), states(interface).len() * functions);
        }
        models += 1;
    }
    assert!(models > 0);
}
