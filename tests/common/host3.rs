//! The FMI 3.0 side of the in-process host: instances made by
//! `fmi3InstantiateCoSimulation` and `fmi3InstantiateModelExchange`, their
//! log recorded as for FMI 2.0 (the thread's log, or an instance's own).

use std::ffi::{c_char, c_void, CStr, CString};

use ehsa::fmi::exports3::*;
use ehsa::fmi::state::Interface;
use ehsa::fmi::types3::*;
use ehsa::registry::ModelEntry;

use super::{Log, LOG};

/// The text of a string the FMU passes to its logger.
///
/// # Safety
/// `p` is a NUL-terminated string valid for the call (FMI 3.0 §2.3.1).
unsafe fn text(p: *const c_char) -> String {
    // SAFETY: by this function's contract.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The logger of [`instantiate3`]: into the thread's log.
unsafe extern "C" fn record(_env: *mut c_void, status: fmi3Status, category: fmi3String, message: fmi3String) {
    // SAFETY: the FMU passes its category and message as NUL-terminated
    // strings valid for the duration of this call.
    let (category, message) = unsafe { (text(category), text(message)) };
    LOG.with(|l| l.borrow_mut().push((status, category, message)));
}

/// The logger of a [`Host3`]: into the [`Log`] its environment points to.
unsafe extern "C" fn record_env(env: *mut c_void, status: fmi3Status, _category: fmi3String, message: fmi3String) {
    // SAFETY: Host3 sets the instance environment to its boxed Log, which
    // outlives the instance, and the FMU passes it back unchanged.
    let log = unsafe { &*(env as *const Log) };
    // SAFETY: the FMU passes its message as a NUL-terminated string valid
    // for the duration of this call.
    log.lock().unwrap().push((status, unsafe { text(message) }));
}

/// The logger of a [`Host3`], for an instance whose environment is a
/// boxed [`Log`] that outlives it.
pub fn env_logger() -> fmi3LogMessageCallback {
    Some(record_env)
}

/// The logger that records into the thread's log ([`super::take_log`]).
pub fn thread_logger() -> fmi3LogMessageCallback {
    Some(record)
}

/// An instance of `entry` for `interface` through its FMI 3.0
/// instantiation function, logging to `logger` with `env`; NULL if refused.
///
/// # Safety
/// `env` is what `logger` expects, valid as long as the instance.
pub unsafe fn instantiate_with(
    entry: &ModelEntry,
    name: &CStr,
    interface: Interface,
    env: *mut c_void,
    logger: fmi3LogMessageCallback,
) -> fmi3Instance {
    let token = CString::new(entry.guid()).unwrap();
    // SAFETY: name and token are NUL-terminated and outlive the call; no
    // resource path, no intermediate variables and no intermediate-update
    // callback (NULL with a count of 0); env as this function's contract.
    unsafe {
        match interface {
            Interface::CoSimulation => fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                env,
                logger,
                None,
            ),
            Interface::ModelExchange => {
                fmi3InstantiateModelExchange(name.as_ptr(), token.as_ptr(), std::ptr::null(), false, true, env, logger)
            }
        }
    }
}

/// An instance logging to the thread's log ([`super::take_log`]).
pub fn instantiate3(entry: &ModelEntry, interface: Interface) -> fmi3Instance {
    // SAFETY: the thread's logger takes no environment.
    let c = unsafe { instantiate_with(entry, c"test", interface, std::ptr::null_mut(), thread_logger()) };
    assert!(!c.is_null(), "instantiate {} for {}", entry.identifier, interface.text());
    c
}

/// [`instantiate3`], initialised at t = 0 (no tolerance, no stop time):
/// in step mode, or in Model Exchange's event mode.
pub fn initialized3(entry: &ModelEntry, interface: Interface) -> fmi3Instance {
    let c = instantiate3(entry, interface);
    // SAFETY: c is a live instance (checked non-null); no other pointer.
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), 0);
        assert_eq!(fmi3ExitInitializationMode(c), 0);
    }
    c
}

/// One FMI 3.0 instance with its own log.
pub struct Host3 {
    pub c: fmi3Instance,
    pub log: Box<Log>,
}

// SAFETY: as for `super::Host`: the instance is used only by the thread
// that owns the Host3, and its logger's environment is the Host3's Mutex.
unsafe impl Send for Host3 {}

impl Host3 {
    pub fn new(entry: &ModelEntry, interface: Interface) -> Host3 {
        let log: Box<Log> = Box::default();
        let env = &*log as *const Log as *mut c_void;
        // SAFETY: env is the boxed Log, kept in the Host3 as long as the instance.
        let c = unsafe { instantiate_with(entry, c"fuzz", interface, env, env_logger()) };
        assert!(!c.is_null(), "fmi3 instantiation failed for {}", entry.identifier);
        Host3 { c, log }
    }

    /// Instantiated and initialised at t = 0.
    pub fn started(entry: &ModelEntry, interface: Interface) -> Host3 {
        let h = Host3::new(entry, interface);
        // SAFETY: h.c is a live instance; no other pointer.
        unsafe {
            assert_eq!(fmi3EnterInitializationMode(h.c, false, 0.0, 0.0, false, 0.0), 0);
            assert_eq!(fmi3ExitInitializationMode(h.c), 0);
        }
        h
    }

    /// The messages logged since the last call.
    pub fn take_log(&self) -> Vec<(u32, String)> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }
}

impl Drop for Host3 {
    fn drop(&mut self) {
        // SAFETY: self.c is the Host3's live instance, freed once, here; the
        // log it uses is dropped only after this call.
        unsafe { fmi3FreeInstance(self.c) }
    }
}

/// A call of a function of a feature this FMU does not offer in either
/// interface ([`super::table3::unoffered`] for Model Exchange; fmi3 prefix
/// dropped) with well-formed arguments: no clock (none exists), value
/// reference `vr` for the dependencies; its status.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn call_unoffered(c: fmi3Instance, name: &str, vr: u32) -> u32 {
    let (none, mut flag, mut r, mut n) = ([0u32], [false], [0.0f64], 0usize);
    let (mut sizes, mut fraction, mut kinds) = ([0usize; 2], [0u64; 2], [0u32; 2]);
    // SAFETY: c is live by this function's contract; every array is a local
    // holding more than the count passed with it (0 for the clock and
    // dependency arrays), each outliving its call.
    unsafe {
        match name {
            "EnterConfigurationMode" => fmi3EnterConfigurationMode(c),
            "ExitConfigurationMode" => fmi3ExitConfigurationMode(c),
            "GetNumberOfVariableDependencies" => fmi3GetNumberOfVariableDependencies(c, vr, &mut n),
            "GetVariableDependencies" => {
                let (a, b) = sizes.split_at_mut(1);
                fmi3GetVariableDependencies(c, vr, a.as_mut_ptr(), kinds.as_mut_ptr(), b.as_mut_ptr(), kinds[1..].as_mut_ptr(), 0)
            }
            "EvaluateDiscreteStates" => fmi3EvaluateDiscreteStates(c),
            "ActivateModelPartition" => fmi3ActivateModelPartition(c, vr, 0.0),
            "EnterStepMode" => fmi3EnterStepMode(c),
            "GetClock" => fmi3GetClock(c, none.as_ptr(), 0, flag.as_mut_ptr()),
            "SetClock" => fmi3SetClock(c, none.as_ptr(), 0, flag.as_ptr()),
            "GetIntervalDecimal" => fmi3GetIntervalDecimal(c, none.as_ptr(), 0, r.as_mut_ptr(), kinds.as_mut_ptr()),
            "GetIntervalFraction" => {
                let (a, b) = fraction.split_at_mut(1);
                fmi3GetIntervalFraction(c, none.as_ptr(), 0, a.as_mut_ptr(), b.as_mut_ptr(), kinds.as_mut_ptr())
            }
            "GetShiftDecimal" => fmi3GetShiftDecimal(c, none.as_ptr(), 0, r.as_mut_ptr()),
            "GetShiftFraction" => {
                let (a, b) = fraction.split_at_mut(1);
                fmi3GetShiftFraction(c, none.as_ptr(), 0, a.as_mut_ptr(), b.as_mut_ptr())
            }
            "SetIntervalDecimal" => fmi3SetIntervalDecimal(c, none.as_ptr(), 0, r.as_ptr()),
            "SetIntervalFraction" => fmi3SetIntervalFraction(c, none.as_ptr(), 0, fraction.as_ptr(), fraction[1..].as_ptr()),
            "SetShiftDecimal" => fmi3SetShiftDecimal(c, none.as_ptr(), 0, r.as_ptr()),
            "SetShiftFraction" => fmi3SetShiftFraction(c, none.as_ptr(), 0, fraction.as_ptr(), fraction[1..].as_ptr()),
            other => panic!("fmi3{other} is not a function of a feature not offered"),
        }
    }
}
