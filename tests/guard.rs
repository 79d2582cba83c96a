//! A panic inside an exported function's body never unwinds into the host:
//! the guard turns it into fmi2Error, a logger message, and the error state.

mod common;

use common::*;
use ehsa::fmi::guard::{guarded, run};
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Func, State};
use ehsa::fmi::types::Status;
use ehsa::registry::MODELS;

#[test]
fn a_panicking_body_gives_error_status_message_and_error_state() {
    let c = initialized(&MODELS[0]);
    take_log();
    let status = guarded(c, Func::DoStep, |_| panic!("boom in the model"));
    assert_eq!(status, Status::Error as u32);
    let log = take_log();
    assert!(
        log.iter().any(|(s, cat, m)| *s == Status::Error as u32 && cat == "logStatusError" && m.contains("boom in the model")),
        "{log:?}"
    );
    // SAFETY: c is a live instance from fmi2Instantiate (an Instance this
    // crate boxed); inst is the only reference to it while it is used, and
    // its last use is before fmi2FreeInstance.
    let inst = unsafe { &mut *(c as *mut Instance) };
    assert_eq!(inst.state, State::Error);
    // The host can still recover the instance.
    assert_eq!(run(inst, Func::Reset, Instance::reset), Status::Ok);
    // SAFETY: c is still the live instance (inst is no longer used), freed
    // once, here.
    unsafe { ehsa::fmi::exports::fmi2FreeInstance(c) };
}

#[test]
fn a_null_instance_is_an_error_not_a_crash() {
    assert_eq!(guarded(std::ptr::null_mut(), Func::DoStep, |_| Ok(Status::Ok)), Status::Error as u32);
}
