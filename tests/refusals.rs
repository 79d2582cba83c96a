//! Refusals no other test reaches: a fixed Boolean parameter set after
//! initialisation (every model that has one), a step whose model produces a
//! non-finite value, and a Model Exchange event iteration that never
//! settles (test absorbers that do so on demand).

mod common;

use ehsa::fmi::exports::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types::*;
use ehsa::registry::{self, ModelEntry, TEST_MODELS};
use model_description::{Causality, Kind, Variability};

use common::Host;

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
