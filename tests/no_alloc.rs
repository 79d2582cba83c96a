//! No heap allocation in the co-simulation inner loop: after
//! initialisation, fmi2SetReal / fmi2DoStep / fmi2GetReal of every model in
//! the registry run without a single allocation (a counting global
//! allocator sees every one made in this process, the FMU's included: the
//! exported functions are called in-process). Each model is driven through
//! its own inputs (`common::Io`), the quarter car also with its road input on.
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::CString;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

mod common;

use common::Io;
use ehsa::fmi::exports::*;
use ehsa::fmi::types::*;
use ehsa::registry;

struct Counting;

thread_local! {
    // Per thread: the test harness's own threads allocate at any time.
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
/// The test harness runs tests on threads: one counted region at a time.
static REGION: Mutex<()> = Mutex::new(());

// SAFETY: every call is forwarded unchanged to System, so Counting keeps
// System's guarantees; the counting around it (a const-initialised
// thread-local Cell and an atomic) neither allocates nor unwinds.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: the caller's contract for alloc (a non-zero-size layout),
        // passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: by the caller's contract, ptr was allocated by this
        // allocator with layout, i.e. by System (every allocation goes there).
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: by the caller's contract, ptr was allocated by this
        // allocator (so by System) with layout, and size is valid for it.
        unsafe { System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made while `body` runs.
fn allocations_in(body: impl FnOnce()) -> usize {
    let _region = REGION.lock().unwrap();
    ALLOCATIONS.store(0, Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    body();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.load(Ordering::SeqCst)
}

#[test]
fn inner_loop_does_not_allocate() {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    // Every model as built, each with its second input switched on where a
    // Boolean parameter does that (the quarter car's road_input), and each
    // with the diode circuit on where it has one (R_load_compression).
    let has_diode = |entry: &registry::ModelEntry| (entry.variables)().iter().any(|v| v.name == "R_load_compression");
    let runs = registry::all().flat_map(|entry| {
        let switched = Io::of(entry).second_on.map(|vr| (Some(vr), false));
        let diode = has_diode(entry).then_some((None, true));
        [(None, false)].into_iter().chain(switched).chain(diode).map(move |(s, d)| (entry, s, d))
    });
    for (entry, switch, diode) in runs {
        let io = Io::of(entry);
        let (inputs, outputs) = ([io.drive, io.second], io.outputs);
        let (name, guid) = (CString::new("no_alloc").unwrap(), CString::new(entry.guid()).unwrap());
        // SAFETY: name and guid are CStrings and callbacks a local (no
        // logger: the FMU logs nothing), all outliving the instance; c is
        // checked non-null before use and freed once, at the end; inputs,
        // values, outputs and out are 2-element arrays, matching nvr = 2;
        // the switch, the diode's load and their values are one local each,
        // matching nvr = 1.
        unsafe {
            let c = fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, fmi2False, fmi2False);
            assert!(!c.is_null(), "{}: fmi2Instantiate failed", entry.identifier);
            if let Some(vr) = switch {
                assert_eq!(fmi2SetBoolean(c, &vr, 1, &fmi2True), 0);
            }
            if diode {
                let vr = common::vr(entry, "R_load_compression");
                assert_eq!(fmi2SetReal(c, &vr, 1, &5.0), 0);
            }
            assert_eq!(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), 0);
            assert_eq!(fmi2EnterInitializationMode(c), 0);
            assert_eq!(fmi2ExitInitializationMode(c), 0);
            let (h, mut out, mut statuses) = (1e-3, [0.0; 2], 0);
            let mut step = |k: usize| {
                // Rebound and compression, both loads, a load held and one
                // new at every step: every branch of the step path.
                let (drive, second) = (0.3 * (k as f64 * 0.05).sin(), if k % 200 < 100 { 30.0 } else { 5.0 + 0.25 * (k % 100) as f64 });
                let values = [io.drive_value(drive), io.second_value(second)];
                statuses |= fmi2SetReal(c, inputs.as_ptr(), 2, values.as_ptr())
                    | fmi2DoStep(c, k as f64 * h, h, fmi2True)
                    | fmi2GetReal(c, outputs.as_ptr(), 2, out.as_mut_ptr());
            };
            // Warm up over one period of the load pattern: the generator-limit
            // alarms of the electromagnetic models log (and format) their one
            // event there; reaching a limit is physics, so the step is fmi2OK.
            (0..200).for_each(&mut step);
            let count = allocations_in(|| (200..2200).for_each(&mut step));
            assert_eq!(statuses, 0, "{}: a call of the loop returned {statuses}, not fmi2OK", entry.identifier);
            assert!(out.iter().all(|x| x.is_finite()) && out[0] != 0.0, "{}: outputs {out:?}", entry.identifier);
            assert_eq!(count, 0, "{}: {count} heap allocations in 2000 steps of SetReal/DoStep/GetReal", entry.identifier);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn the_counter_sees_allocations() {
    // Guard against a counter that cannot count (the test above would pass vacuously).
    let count = allocations_in(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(count, 1);
}
