//! The one guard every exported function runs its body through: null
//! checks, the state table, and `catch_unwind` so that no panic crosses the
//! C ABI. A panic becomes `fmi2Error`, a logger message, and the error state
//! (from which the host may still reset or free the instance); nothing of
//! it reaches the host's stderr.

use std::any::Any;
use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::OnceLock;

use super::instance::{Failure, FmiResult, Instance};
use super::logger::Category;
use super::state::{Func, State};
use super::types::{fmi2Component, fmi2Status, Status};

/// Run `body` on the instance behind `c` if `func` is allowed in its state.
/// Inlined into each export: on the per-step calls a host makes millions
/// of times, a call layer costs as much as the checks.
#[inline(always)]
pub fn guarded(c: fmi2Component, func: Func, body: impl FnOnce(&mut Instance) -> FmiResult) -> fmi2Status {
    match instance(c) {
        Some(instance) => run(instance, func, body) as fmi2Status,
        None => Status::Error as fmi2Status,
    }
}

/// The instance behind `c`, `None` for NULL.
#[inline(always)]
pub fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    // SAFETY: a non-null fmi2Component is one that fmi2Instantiate returned
    // and fmi2FreeInstance has not freed (the standard's contract).
    (!c.is_null()).then(|| unsafe { &mut *(c as *mut Instance) })
}

/// The guard proper, on a Rust reference (unit-testable).
#[inline(always)]
pub fn run(instance: &mut Instance, func: Func, body: impl FnOnce(&mut Instance) -> FmiResult) -> Status {
    // The refusal is handled inside, so that only a status crosses
    // `catch_unwind` (and a panic while logging is caught too).
    let outcome = quietly(|| {
        if !instance.admits(func) {
            return refused(instance, instance.refusal(func));
        }
        match body(instance) {
            Ok(status) => status,
            Err(failure) => refused(instance, failure),
        }
    });
    outcome.unwrap_or_else(|panic| panicked(instance, func, panic))
}

thread_local! {
    /// This thread is inside a guarded call. Per thread, so that the hook
    /// silences only the panics of guarded calls, whatever other threads
    /// do (a host's, or a Rust program's linking the library); it costs a
    /// `__tls_get_addr` call per FMI call in the shared library, about 35
    /// instructions of a step's three calls.
    static GUARDED: Cell<bool> = const { Cell::new(false) };
}

/// The panic hook this library replaced, called for the panics outside a
/// guarded call.
type Hook = Box<dyn Fn(&std::panic::PanicHookInfo<'_>) + Sync + Send + 'static>;
static PREVIOUS: OnceLock<Hook> = OnceLock::new();

/// `catch_unwind` without the panic hook's report: the default hook writes
/// a panic's message (and a backtrace) to stderr before the unwinding
/// reaches `catch_unwind`, and the host's stderr is not ours to write to.
/// The hook installed here keeps quiet inside a guarded call and hands any
/// other panic of the process to the hook it replaced. The replaced hook is
/// kept in a static and the new one captures nothing, so that installing
/// it allocates nothing a host's leak checker would see lost when the
/// library is unloaded (std's own default hook is zero-sized too).
#[inline(always)]
fn quietly<T>(body: impl FnOnce() -> T) -> std::thread::Result<T> {
    PREVIOUS.get_or_init(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(quiet_hook));
        previous
    });
    let outer = GUARDED.with(|g| g.replace(true));
    let outcome = catch_unwind(AssertUnwindSafe(body));
    GUARDED.with(|g| g.set(outer));
    outcome
}

/// The installed hook: silent inside a guarded call, the replaced hook's
/// report outside one.
fn quiet_hook(info: &std::panic::PanicHookInfo<'_>) {
    if !GUARDED.with(Cell::get) {
        if let Some(previous) = PREVIOUS.get() {
            previous(info);
        }
    }
}

/// The refusal path, out of line so that the per-step calls stay small.
#[cold]
#[inline(never)]
fn refused(instance: &mut Instance, failure: Failure) -> Status {
    instance.state = if failure.status == Status::Fatal { State::Fatal } else { State::Error };
    instance.logger.log(failure.status, Category::for_status(failure.status), &failure.message);
    failure.status
}

#[cold]
#[inline(never)]
fn panicked(instance: &mut Instance, func: Func, panic: Box<dyn Any + Send>) -> Status {
    instance.state = State::Error;
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    let message = format!("{}: internal error (panic: {what}); the instance is in the error state", func.name());
    instance.logger.log(Status::Error, Category::StatusError, &message);
    Status::Error
}

/// For the calls that have no instance yet: a panic yields `fallback`.
pub fn guarded_static<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    quietly(body).unwrap_or(fallback)
}
