//! Refusals no other test reaches: a fixed Boolean parameter set after
//! initialisation (every model that has one), a step whose model produces a
//! non-finite value, and a Model Exchange event iteration that never
//! settles (test absorbers that do so on demand), Model Exchange arrays of
//! another length than the model's and non-finite states (named in the
//! message), FMI 3.0 arrays whose counts do not match their value
//! references (each count named in the message), Integer and String sets
//! (every such variable is computed; a settable one is of another type),
//! instance names (NULL and empty refused, any other taken), tolerances
//! (refused unless positive and finite, a Warning where the model keeps
//! another) and communication points (off the instance's time by more than
//! 1e-9 of the larger of the time and the step refused), and each reason a
//! Real set or a Boolean get is refused for, named in the message; step
//! sizes and the stop time; Model Exchange derivatives of variables of
//! another role.

mod common;

use ehsa::fmi::exports::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types::*;
use ehsa::registry::{self, ModelEntry, TEST_MODELS};
use model_description::{Causality, Kind, Variability};

use common::host3::Host3;
use common::{Host, Io};
use ehsa::fmi::exports3::*;
use ehsa::fmi::types3::*;

#[test]
fn a_fixed_boolean_parameter_is_refused_after_initialisation() {
    let mut refused = 0;
    for entry in registry::all() {
        for (vr, var) in (entry.variables)().iter().enumerate() {
            let fixed = var.causality == Causality::Parameter && var.variability == Variability::Fixed;
            if !(fixed && matches!(var.kind, Kind::Boolean { .. })) {
                continue;
            }
            let h = Host::started(entry, "bool");
            let (vr, on) = (model_description::value_reference(vr), fmi2True);
            // SAFETY: h.c is the Host's live instance; vr and on are one
            // local each, matching nvr = 1.
            assert_eq!(unsafe { fmi2SetBoolean(h.c, &vr, 1, &on) }, 3, "{} {}", entry.identifier, var.name);
            let log = h.messages();
            assert!(log.iter().any(|(s, m)| *s == 3 && m.contains(var.name)), "{} {}: {log:?}", entry.identifier, var.name);
            refused += 1;
        }
    }
    // friction_on (ball-screw, cable), start_charged (pneumatic), road_input (quarter car), ...
    assert!(refused >= 4, "only {refused} fixed Boolean parameters found");
}

/// The test absorber that gives F = NaN in any step driven faster than 1 m/s.
fn nan_above() -> &'static ModelEntry {
    TEST_MODELS.iter().find(|m| m.identifier == "NanAbove").expect("feature test-models")
}

#[test]
fn a_step_that_produces_a_non_finite_value_is_not_ok_and_never_reaches_the_host() {
    let c = common::started_test_model(nan_above(), 0.0);
    let (v, f) = (common::vr(nan_above(), "v"), common::vr(nan_above(), "F"));
    // SAFETY: c is a live instance from started_test_model, freed once, at
    // the end; every pointer is to a local or a constant (one element each,
    // matching nvr = 1) that outlives its call.
    unsafe {
        assert_eq!(fmi2SetReal(c, &v, 1, &0.5), 0);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 0);
        let mut out = 0.0;
        assert_eq!(fmi2GetReal(c, &f, 1, &mut out), 0);
        assert_eq!(out, 0.5);

        assert_eq!(fmi2SetReal(c, &v, 1, &2.0), 0);
        let status = fmi2DoStep(c, 0.1, 0.1, 0);
        assert!(status == 2 || status == 3, "a NaN force must not step with status {status}");
        out = 0.0;
        let read = fmi2GetReal(c, &f, 1, &mut out);
        assert!(read != 0 || out.is_finite(), "fmi2GetReal gave F = {out} with fmi2OK");
        fmi2FreeInstance(c);
    }
}

/// The test absorber whose discrete state changes at every update.
fn flicker() -> &'static ModelEntry {
    TEST_MODELS.iter().find(|m| m.identifier == "Flicker").expect("feature test-models")
}

#[test]
fn an_event_iteration_that_never_settles_is_refused_and_changes_no_state() {
    let log: Box<common::Log> = Box::default();
    let c = common::started_test_model_as(flicker(), 0.0, Interface::ModelExchange, &*log);
    let flips = common::vr(flicker(), "flips");
    let mut info = fmi2EventInfo::default();
    let (mut before, mut after) = (f64::NAN, f64::NAN);
    // SAFETY: c is a live instance from started_test_model_as (its log
    // outlives it), freed once, at the end; every pointer is to a local.
    unsafe {
        assert_eq!(fmi2GetReal(c, &flips, 1, &mut before), 0);
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), 3);
        assert_eq!((*(c as *mut Instance)).state, State::Error);
        assert_eq!(fmi2GetReal(c, &flips, 1, &mut after), 0);
        fmi2FreeInstance(c);
    }
    assert_eq!(after, before, "the refused iteration kept its updates");
    let messages = log.lock().unwrap().clone();
    assert!(messages.iter().any(|(s, m)| *s == 3 && m.contains("did not settle after 16 updates")), "{messages:?}");
}

type Vector = unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;

/// A Model Exchange instance of `entry` in continuous-time mode.
fn continuous(entry: &ModelEntry) -> Host {
    let host = Host::started_as(entry, "me", Interface::ModelExchange);
    host.settle_events();
    host
}

/// `status` is fmi2Error and the host's log holds an error containing `why`.
fn assert_error(host: &Host, status: fmi2Status, why: &str) {
    assert_logged_error(status, &host.messages(), why);
}

/// [`assert_error`] for an FMI 3.0 host (its log taken).
fn assert_error3(host: &Host3, status: fmi3Status, why: &str) {
    assert_logged_error(status, &host.take_log(), why);
}

fn assert_logged_error(status: u32, log: &[(u32, String)], why: &str) {
    assert_eq!(status, 3, "{why}: {log:?}");
    assert!(log.iter().any(|(s, m)| *s == 3 && m.contains(why)), "{why}: {log:?}");
}

#[test]
fn model_exchange_arrays_of_another_length_are_refused_with_both_lengths() {
    for entry in registry::all() {
        let (nx, nz) = common::continuous_sizes(entry);
        let reads: [(Vector, usize, &str); 4] = [
            (fmi2GetContinuousStates, nx, "nx"),
            (fmi2GetDerivatives, nx, "nx"),
            (fmi2GetNominalsOfContinuousStates, nx, "nx"),
            (fmi2GetEventIndicators, nz, "ni"),
        ];
        for (read, n, what) in reads {
            let host = continuous(entry);
            let mut out = vec![0.0; n + 1];
            // SAFETY: host.c is the Host's live instance; out holds the n + 1 elements passed.
            let status = unsafe { read(host.c, out.as_mut_ptr(), n + 1) };
            assert_error(&host, status, &format!("{what} = {}, but {} has {n}", n + 1, entry.identifier));
        }
        for given in [nx + 1, nx.saturating_sub(1)].into_iter().filter(|&g| g != nx) {
            let host = continuous(entry);
            let x = vec![1e-3; given];
            // SAFETY: host.c is the Host's live instance; x holds the `given` elements passed.
            let status = unsafe { fmi2SetContinuousStates(host.c, x.as_ptr(), given) };
            assert_error(&host, status, &format!("nx = {given}, but {} has {nx}", entry.identifier));
        }
    }
}

#[test]
fn a_non_finite_continuous_state_is_refused_by_its_name() {
    for entry in registry::all() {
        let states: Vec<&str> = (entry.variables)().iter().filter(|v| v.state.is_some()).map(|v| v.name).collect();
        for (k, name) in states.iter().enumerate() {
            let host = continuous(entry);
            let mut x = host.vector(fmi2GetContinuousStates, states.len());
            x[k] = f64::NAN;
            // SAFETY: host.c is the Host's live instance; x holds the states.len() elements passed.
            let status = unsafe { fmi2SetContinuousStates(host.c, x.as_ptr(), x.len()) };
            assert_error(&host, status, &format!("state {k} ({name}) = NaN is not a finite number"));
        }
    }
}

/// FMI 3.0 array call `call` of an instance `c` of the model of `io`: the
/// value references one input (v) or two outputs (a derivative's
/// unknowns, one known: v), `n` values or seed elements and `m`
/// sensitivities (at most 3 each).
fn counted(c: fmi3Instance, io: &Io, call: &str, n: usize, m: usize) -> fmi3Status {
    let (known, unknowns, seed, orders, mut out) = ([io.drive], io.outputs, [0.1; 3], [1], [0.0; 3]);
    assert!(n <= 3 && m <= 3, "counts up to the arrays' 3 elements");
    // SAFETY: c is a live instance; the reference arrays hold the 1 or 2
    // passed, seed and out hold 3, at least n and m.
    unsafe {
        match call {
            "GetFloat64" => fmi3GetFloat64(c, known.as_ptr(), 1, out.as_mut_ptr(), n),
            "SetFloat64" => fmi3SetFloat64(c, known.as_ptr(), 1, seed.as_ptr(), n),
            "GetOutputDerivatives" => fmi3GetOutputDerivatives(c, unknowns.as_ptr(), 1, orders.as_ptr(), out.as_mut_ptr(), n),
            "GetDirectionalDerivative" => {
                fmi3GetDirectionalDerivative(c, unknowns.as_ptr(), 2, known.as_ptr(), 1, seed.as_ptr(), n, out.as_mut_ptr(), m)
            }
            "GetAdjointDerivative" => {
                fmi3GetAdjointDerivative(c, unknowns.as_ptr(), 2, known.as_ptr(), 1, seed.as_ptr(), n, out.as_mut_ptr(), m)
            }
            other => panic!("fmi3{other}: not an array call of this test"),
        }
    }
}

/// FMI 3.0 passes each array's length: every variable here is a scalar, so
/// a value array must have one element per value reference, a seed one per
/// known (directional) or unknown (adjoint), a sensitivity one per the
/// other. Each count one off is refused, in a fresh instance, with fmi3Error
/// and a message giving both counts.
#[test]
fn fmi3_counts_that_do_not_match_the_value_references_are_refused() {
    let cases = [
        ("GetFloat64", 2, 0, "nValues = 2, expected 1"),
        ("SetFloat64", 2, 0, "nValues = 2, expected 1"),
        ("GetOutputDerivatives", 0, 0, "nValues = 0, expected 1"),
        ("GetDirectionalDerivative", 2, 2, "nSeed = 2, expected 1"),
        ("GetDirectionalDerivative", 1, 3, "nSensitivity = 3, expected 2"),
        ("GetAdjointDerivative", 3, 1, "nSeed = 3, expected 2"),
        ("GetAdjointDerivative", 2, 2, "nSensitivity = 2, expected 1"),
    ];
    for entry in registry::all() {
        let io = Io::of(entry);
        for (call, n, m, why) in cases {
            let host = Host3::started(entry, Interface::CoSimulation);
            assert_error3(&host, counted(host.c, &io, call, n, m), why);
        }
    }
}

/// fmi2SetInteger and fmi2SetString, and their FMI 3.0 forms, on the drive
/// input (settable, a Real) are refused as of another type; on the
/// communication-step counter (an Integer output) as not settable.
#[test]
fn integer_and_string_sets_are_refused_with_the_reason() {
    let (one, text) = ([1i32], [c"x".as_ptr()]);
    for entry in registry::all() {
        let (drive, steps) = (Io::of(entry).drive, common::vr(entry, "steps"));
        for (vr, why) in [(drive, "is not of this type"), (steps, "cannot be set")] {
            for string in [false, true] {
                let host = Host::started(entry, "set");
                // SAFETY: host.c is the Host's live instance; vr, one and text
                // are locals of one element each, matching nvr = 1.
                let status = unsafe {
                    if string {
                        fmi2SetString(host.c, &vr, 1, text.as_ptr())
                    } else {
                        fmi2SetInteger(host.c, &vr, 1, one.as_ptr())
                    }
                };
                assert_error(&host, status, why);
                let host = Host3::started(entry, Interface::CoSimulation);
                // SAFETY: as above, for the FMI 3.0 instance.
                let status = unsafe {
                    if string {
                        fmi3SetString(host.c, &vr, 1, text.as_ptr(), 1)
                    } else {
                        fmi3SetInt32(host.c, &vr, 1, one.as_ptr(), 1)
                    }
                };
                assert_error3(&host, status, why);
            }
        }
    }
}

/// An instance needs a name: NULL and the empty name are refused (NULL
/// handed back, the reason logged), through both standards and both
/// interfaces; any other name is taken, "?" among them.
#[test]
fn an_instance_name_that_is_null_or_empty_is_refused() {
    use common::host3::{instantiate_with, thread_logger};
    use std::ffi::{CStr, CString};
    let why = "instanceName is NULL, empty or not UTF-8";
    let entry = registry::all().next().expect("a model");
    let (guid, callbacks) = (CString::new(entry.guid()).unwrap(), common::callbacks());
    // An instance made exactly when the name is taken, the reason logged exactly when not.
    let made = |instance: bool, taken: bool, what: &str| {
        let log = common::take_log();
        assert_eq!(instance, taken, "{what}: {log:?}");
        assert_eq!(log.iter().any(|(s, _, m)| *s == 3 && m.contains(why)), !taken, "{what}: {log:?}");
    };
    for (name, taken) in [(None, false), (Some(c""), false), (Some(c"?"), true), (Some(c"x"), true)] {
        let p = name.map_or(std::ptr::null(), CStr::as_ptr);
        // SAFETY: p is NULL or a NUL-terminated literal; guid and callbacks
        // are locals that outlive the call; no resource location.
        let c = unsafe { fmi2Instantiate(p, fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, fmi2False, fmi2True) };
        made(!c.is_null(), taken, &format!("{name:?}"));
        // SAFETY: c is NULL or the live instance just made, freed once, here.
        unsafe { fmi2FreeInstance(c) };
        let Some(name) = name else { continue };
        for interface in [Interface::CoSimulation, Interface::ModelExchange] {
            // SAFETY: the thread's logger takes no environment.
            let c = unsafe { instantiate_with(entry, name, interface, std::ptr::null_mut(), thread_logger()) };
            made(!c.is_null(), taken, &format!("{name:?} {interface:?}"));
            // SAFETY: c is NULL or the live instance just made, freed once, here.
            unsafe { fmi3FreeInstance(c) };
        }
    }
}

/// fmi2SetupExperiment with `tolerance` (defined) and `start`; its status.
fn setup(host: &Host, tolerance: f64, start: f64) -> fmi2Status {
    // SAFETY: host.c is the Host's live instance; no other pointer.
    unsafe { fmi2SetupExperiment(host.c, fmi2True, tolerance, start, fmi2False, 0.0) }
}

/// Initialisation mode entered and left; the status of the exit.
fn initialised(host: &Host) -> fmi2Status {
    // SAFETY: host.c is the Host's live instance; no other pointer.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(host.c), 0);
        fmi2ExitInitializationMode(host.c)
    }
}

/// A tolerance must be positive and finite (FMI 2.0 §2.1.6); one the
/// integrated models keep (1e-6, within what their integrator offers)
/// initialises with fmi2OK, one they cannot (0.1) with a Warning naming the
/// tolerance kept.
#[test]
fn tolerances_are_refused_unless_positive_and_warned_about_where_another_is_kept() {
    let mut warned = 0;
    for entry in registry::all() {
        for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
            let host = Host::new(entry, "tol");
            assert_error(&host, setup(&host, bad, 0.0), "invalid tolerance");
        }
        let host = Host::new(entry, "tol");
        assert_eq!((setup(&host, 1e-6, 0.0), initialised(&host)), (0, 0), "{}: {:?}", entry.identifier, host.messages());
        let host = Host::new(entry, "tol");
        assert_eq!(setup(&host, 0.1, 0.0), 0);
        match initialised(&host) {
            0 => {}
            1 => {
                let why = "relative tolerance 1e-3, the nearest it offers to the 1e-1 asked for";
                assert!(host.messages().iter().any(|(s, m)| *s == 1 && m.contains(why)), "{}: {:?}", entry.identifier, host.messages());
                warned += 1;
            }
            other => panic!("{}: status {other}: {:?}", entry.identifier, host.messages()),
        }
    }
    assert!(warned >= 3, "{warned} models warned: the hydraulic, pneumatic and cable absorbers integrate their steps");
}

/// A master's communication points drift (t += h): a step is on time within
/// 1e-9 of the larger of |t| and h. At t = 1000 s with h = 1 ms that is
/// 1e-6 s: 0.5e-6 s off is taken, 2e-6 s off refused.
#[test]
fn a_communication_point_is_on_time_within_1e_9_of_the_larger_of_time_and_step() {
    let entry = registry::all().next().expect("a model");
    for (off, taken) in [(0.5e-6, true), (-0.5e-6, true), (2e-6, false)] {
        let host = Host::new(entry, "drift");
        assert_eq!((setup(&host, 1e-6, 1000.0), initialised(&host)), (0, 0));
        // SAFETY: host.c is the Host's live instance; no other pointer.
        let status = unsafe { fmi2DoStep(host.c, 1000.0 + off, 1e-3, fmi2True) };
        if taken {
            assert_eq!(status, 0, "{off}: {:?}", host.messages());
        } else {
            assert_error(&host, status, "expected 1000 s (the end of the previous step)");
        }
    }
}

/// fmi2SetReal in step mode refused, each for its reason: an unknown value
/// reference, a variable of another type, an output, a fixed parameter, a
/// value not finite, a value outside the declared range; fmi2GetBoolean of
/// a Real, of another type.
#[test]
fn real_sets_and_boolean_gets_are_refused_with_the_reason() {
    use model_description::{value_reference, Variable};
    for entry in registry::all() {
        let vars = (entry.variables)();
        let first = |is: &dyn Fn(&Variable) -> bool| vars.iter().position(is).map(|i| (value_reference(i), &vars[i]));
        let real = |v: &Variable| matches!(v.kind, Kind::Real { .. });
        let drive = Io::of(entry).drive;
        let drive_name = common::name_of(entry, drive);
        let mut cases = vec![(u32::MAX, 1.0, format!("unknown value reference {}", u32::MAX))];
        cases.push((drive, f64::NAN, format!("{drive_name} = NaN is not a finite number")));
        if let Some((vr, v)) = first(&|v| matches!(v.kind, Kind::Boolean { .. })) {
            cases.push((vr, 1.0, format!("variable '{}' is not of type Real", v.name)));
        }
        if let Some((vr, v)) = first(&|v| real(v) && v.causality == Causality::Output) {
            cases.push((vr, 1.0, format!("variable '{}' cannot be set", v.name)));
        }
        if let Some((vr, v)) = first(&|v| real(v) && v.causality == Causality::Parameter && v.variability == Variability::Fixed) {
            cases.push((
                vr,
                v.start_value().unwrap(),
                format!("variable '{}' (Parameter, Fixed) cannot be set in state 'step complete'", v.name),
            ));
        }
        let tunable = |v: &Variable| v.causality == Causality::Input || v.variability == Variability::Tunable;
        if let Some((vr, v)) = first(&|v| real(v) && tunable(v) && v.bounds().0.is_finite()) {
            let x = v.bounds().0 - 1.0;
            cases.push((vr, x, format!("{} = {x} is outside its declared range", v.name)));
        }
        assert!(cases.len() >= 5, "{}: {} reasons found", entry.identifier, cases.len());
        for (vr, x, why) in cases {
            let host = Host::started(entry, "set");
            assert_error(&host, host.set(vr, x), &why);
        }
        let host = Host::started(entry, "get");
        let mut b = fmi2False;
        // SAFETY: host.c is the Host's live instance; drive and b are one local each, matching nvr = 1.
        let status = unsafe { fmi2GetBoolean(host.c, &drive, 1, &mut b) };
        assert_error(&host, status, &format!("variable '{drive_name}' is not of type Boolean"));
    }
}

/// fmi2DoStep of `h` from `t`; its status.
fn step(host: &Host, t: f64, h: f64) -> fmi2Status {
    // SAFETY: host.c is the Host's live instance; no other pointer.
    unsafe { fmi2DoStep(host.c, t, h, fmi2True) }
}

/// A step size must be positive and finite; steps end at the stop time at
/// the latest, within 1e-9 of the larger of the stop time and the step
/// (1e-9 s here), and one past it is refused.
#[test]
fn step_sizes_and_the_stop_time_are_checked() {
    let entry = registry::all().next().expect("a model");
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let host = Host::started(entry, "h");
        assert_error(&host, step(&host, 0.0, h), &format!("communicationStepSize = {h} must be > 0 and finite"));
    }
    for (last, taken) in [(0.5, true), (0.5 + 1e-10, true), (0.5 + 1e-8, false)] {
        let host = Host::new(entry, "stop");
        // SAFETY: host.c is the Host's live instance; no other pointer.
        assert_eq!(unsafe { fmi2SetupExperiment(host.c, fmi2False, 0.0, 0.0, fmi2True, 1.0) }, 0);
        assert_eq!(initialised(&host), 0);
        assert_eq!(step(&host, 0.0, 0.5), 0, "{:?}", host.messages());
        if taken {
            assert_eq!(step(&host, 0.5, last), 0, "{last}: {:?}", host.messages());
        } else {
            assert_error(&host, step(&host, 0.5, last), "passes the stop time 1 s");
        }
    }
}

/// Model Exchange's directional derivative is of Real outputs or state
/// derivatives to Real inputs or continuous states: an input as the unknown
/// and an output as the known are refused by name.
#[test]
fn model_exchange_derivatives_of_variables_of_another_role_are_refused() {
    for entry in registry::all() {
        let io = Io::of(entry);
        let name = |vr| common::name_of(entry, vr);
        let cases = [
            (
                io.drive,
                io.drive,
                format!("variable '{}' (value reference {}) is not a Real output or state derivative", name(io.drive), io.drive),
            ),
            (
                io.outputs[0],
                io.outputs[0],
                format!("variable '{}' (value reference {}) is not a Real input or continuous state", name(io.outputs[0]), io.outputs[0]),
            ),
        ];
        for (unknown, known, why) in cases {
            let host = continuous(entry);
            let (dv, mut out) = (1.0, 0.0);
            // SAFETY: host.c is the Host's live instance; every array is one local, matching the counts of 1.
            let status = unsafe { fmi2GetDirectionalDerivative(host.c, &unknown, 1, &known, 1, &dv, &mut out) };
            assert_error(&host, status, &why);
        }
    }
}
