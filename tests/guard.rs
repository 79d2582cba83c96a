//! A panic inside an exported function's body never unwinds into the host:
//! the guard turns it into fmi2Error, a logger message, and the error state,
//! and writes nothing to the host's stderr.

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

/// Run in a child process of this test binary (the panic hook is the
/// process's): a panic in a guarded call writes nothing to stderr, and a
/// panic outside one still reaches the hook that was there before.
#[test]
fn a_caught_panic_writes_nothing_to_stderr() {
    if std::env::var_os("EHSA_GUARD_CHILD").is_some() {
        let c = initialized(&MODELS[0]);
        assert_eq!(guarded(c, Func::DoStep, |_| panic!("boom in the model")), Status::Error as u32);
        assert_eq!(ehsa::fmi::guard::guarded_static(7, || -> i32 { panic!("boom before an instance") }), 7);
        // SAFETY: c is the live instance from initialized, freed once, here.
        unsafe { ehsa::fmi::exports::fmi2FreeInstance(c) };
        assert!(std::panic::catch_unwind(|| panic!("outside the guard")).is_err());
        return;
    }
    // Under an emulator of one process (qemu-user) the child needs it too:
    // EHSA_CHILD_RUNNER is its command line (scripts/cross-test.sh).
    let runner = std::env::var("EHSA_CHILD_RUNNER").unwrap_or_default();
    let mut argv: Vec<String> = runner.split_whitespace().map(String::from).collect();
    argv.push(std::env::current_exe().unwrap().display().to_string());
    let child = std::process::Command::new(&argv[0])
        .args(&argv[1..])
        .args(["--exact", "a_caught_panic_writes_nothing_to_stderr", "--nocapture", "--test-threads=1"])
        .env("EHSA_GUARD_CHILD", "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&child.stderr);
    assert!(child.status.success(), "{stderr}");
    assert!(!stderr.contains("boom"), "a caught panic reached stderr: {stderr}");
    assert!(stderr.contains("outside the guard"), "the panic outside the guard lost its hook: {stderr}");
}
