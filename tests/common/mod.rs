//! In-process FMI host for the Rust tests: calls the exported functions of
//! the rlib directly and records what the FMU logs.
#![allow(dead_code)]
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

pub mod fuzz;
pub mod host3;
pub mod table;
pub mod table3;

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use ehsa::fmi::exports::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::logger::{Logger, Sink};
use ehsa::fmi::state::Interface;
use ehsa::fmi::types::*;
use ehsa::registry::ModelEntry;

/// One logged message: status, category, text.
pub type Message = (u32, String, String);

thread_local! {
    static LOG: RefCell<Vec<Message>> = const { RefCell::new(Vec::new()) };
}

/// The logger as the FMU calls it. Declared without the trailing `...`
/// (stable Rust cannot define C-variadic functions): on x86-64 System V a
/// variadic call to it is ABI-compatible, and the FMU passes no varargs.
extern "C" fn record(_env: *mut c_void, _name: fmi2String, status: fmi2Status, category: fmi2String, message: fmi2String) {
    // SAFETY: the FMU passes its category and its message as NUL-terminated
    // strings valid for the duration of this call (FMI 2.0 §2.1.5).
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    LOG.with(|l| l.borrow_mut().push((status, text(category), text(message))));
}

pub fn callbacks() -> fmi2CallbackFunctions {
    type Plain = extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String);
    // SAFETY: see `record`.
    let logger = unsafe {
        std::mem::transmute::<Plain, unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>(record)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// Messages logged since the last call.
pub fn take_log() -> Vec<Message> {
    LOG.with(|l| std::mem::take(&mut *l.borrow_mut()))
}

pub fn instantiate(entry: &ModelEntry) -> fmi2Component {
    instantiate_as(entry, Interface::CoSimulation)
}

/// The `fmuType` of `interface`.
pub fn fmu_type(interface: Interface) -> fmi2Type {
    match interface {
        Interface::CoSimulation => fmi2CoSimulation,
        Interface::ModelExchange => fmi2ModelExchange,
    }
}

pub fn instantiate_as(entry: &ModelEntry, interface: Interface) -> fmi2Component {
    let name = CString::new("test").unwrap();
    let guid = CString::new(entry.guid()).unwrap();
    let cb = callbacks();
    // SAFETY: name and guid are NUL-terminated CStrings and cb a local, all
    // outliving the call; the resource location may be NULL (the FMU ignores it).
    let c = unsafe { fmi2Instantiate(name.as_ptr(), fmu_type(interface), guid.as_ptr(), std::ptr::null(), &cb, 0, 1) };
    assert!(!c.is_null(), "instantiate {}", entry.identifier);
    c
}

/// Instantiate, set up at t = 0, initialise: ready for fmi2DoStep.
pub fn initialized(entry: &ModelEntry) -> fmi2Component {
    initialized_as(entry, Interface::CoSimulation)
}

/// Instantiate for `interface`, set up at t = 0, initialise: ready for
/// fmi2DoStep, or in Model Exchange's event mode.
pub fn initialized_as(entry: &ModelEntry, interface: Interface) -> fmi2Component {
    let c = instantiate_as(entry, interface);
    // SAFETY: c is a live instance from fmi2Instantiate (checked non-null);
    // these calls take no other pointer.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
    }
    c
}

pub fn vr(entry: &ModelEntry, name: &str) -> u32 {
    model_description::value_reference_of(&(entry.variables)(), name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// The name of the variable of `entry` at value reference `vr`.
pub fn name_of(entry: &ModelEntry, vr: u32) -> &'static str {
    let index = model_description::index_of(vr).unwrap_or_else(|| panic!("value reference {vr}"));
    (entry.variables)()[index].name
}

// ---- Host: an instance whose log goes to its own environment pointer
// (thread-safe, so one host per thread in the concurrency test).

/// Messages the FMU logged: (status, text).
pub type Log = Mutex<Vec<(u32, String)>>;

unsafe extern "C" fn record_env(env: *mut c_void, _name: *const c_char, status: u32, _cat: *const c_char, msg: *const c_char) {
    // SAFETY: env_logger's users (Host::new, fuzz.rs's churn) set the
    // componentEnvironment to a boxed Log that outlives the instance, and the
    // FMU passes it back unchanged.
    let log = unsafe { &*(env as *const Log) };
    // SAFETY: the FMU passes its message as a NUL-terminated string valid
    // for the duration of this call (FMI 2.0 §2.1.5).
    let text = unsafe { CStr::from_ptr(msg) }.to_string_lossy().replace("%%", "%");
    log.lock().unwrap().push((status, text));
}

/// The logger as the variadic type FMI declares. Stable Rust cannot define
/// a variadic function; on the C ABIs FMI targets a callee that ignores the
/// varargs is called correctly (our FMU passes none: it pre-formats).
pub fn env_logger() -> fmi2CallbackLogger {
    type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char);
    // SAFETY: see above; the signatures agree on every fixed argument.
    Some(unsafe {
        std::mem::transmute::<Plain, unsafe extern "C" fn(*mut c_void, fmi2String, u32, fmi2String, fmi2String, ...)>(record_env)
    })
}

/// One instance with its log.
pub struct Host {
    pub c: fmi2Component,
    pub log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
    pub time: f64,
}

// SAFETY: the component is only ever used by the thread that owns the Host,
// and nothing else points to the instance behind it: moving the Host moves
// sole ownership of the instance. The instance uses no thread-locals; its
// logger's environment is this Host's boxed Log, a Mutex.
unsafe impl Send for Host {}

impl Host {
    pub fn new(entry: &ModelEntry, name: &str) -> Host {
        Host::new_as(entry, name, Interface::CoSimulation)
    }

    pub fn new_as(entry: &ModelEntry, name: &str, interface: Interface) -> Host {
        let log: Box<Log> = Box::default();
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: env_logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let (name, guid) = (CString::new(name).unwrap(), CString::new(entry.guid()).unwrap());
        // SAFETY: name and guid are NUL-terminated CStrings that outlive the
        // call; callbacks is boxed and kept in the Host as long as the
        // instance; the resource location may be NULL (the FMU ignores it).
        let c = unsafe {
            fmi2Instantiate(name.as_ptr(), fmu_type(interface), guid.as_ptr(), std::ptr::null(), &*callbacks, fmi2False, fmi2True)
        };
        assert!(!c.is_null(), "fmi2Instantiate failed for {}", entry.identifier);
        Host { c, log, _callbacks: callbacks, time: 0.0 }
    }

    /// Instantiated and initialised at t = 0.
    pub fn started(entry: &ModelEntry, name: &str) -> Host {
        Host::started_as(entry, name, Interface::CoSimulation)
    }

    /// Instantiated for `interface` and initialised at t = 0 (Model
    /// Exchange: in event mode).
    pub fn started_as(entry: &ModelEntry, name: &str, interface: Interface) -> Host {
        Host::started_with(entry, name, interface, &[])
    }

    /// Instantiated for `interface`, the real variables named in
    /// `parameters` set, then initialised at t = 0.
    pub fn started_with(entry: &ModelEntry, name: &str, interface: Interface, parameters: &[(&str, f64)]) -> Host {
        let h = Host::new_as(entry, name, interface);
        for &(p, x) in parameters {
            assert_eq!(h.set(vr(entry, p), x), 0, "{}: {p} = {x}: {:?}", entry.identifier, h.messages());
        }
        // SAFETY: h.c is a live instance from fmi2Instantiate (Host::new
        // checked it non-null); these calls take no other pointer.
        unsafe {
            assert_eq!(fmi2SetupExperiment(h.c, fmi2False, 0.0, 0.0, fmi2False, 0.0), 0);
            assert_eq!(fmi2EnterInitializationMode(h.c), 0);
            assert_eq!(fmi2ExitInitializationMode(h.c), 0);
        }
        h
    }

    pub fn set(&self, vr: u32, x: f64) -> u32 {
        // SAFETY: self.c is the Host's live instance; vr and x are one
        // element each, matching nvr = 1.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }

    pub fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: self.c is the Host's live instance; vrs and out both hold
        // vrs.len() elements.
        assert_eq!(unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, 0);
        out
    }

    pub fn step(&mut self, h: f64) -> u32 {
        // SAFETY: self.c is the Host's live instance; no other pointer.
        let s = unsafe { fmi2DoStep(self.c, self.time, h, fmi2True) };
        if s <= 1 {
            self.time += h;
        }
        s
    }

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: self.c is the Host's live instance; &mut s is a local slot
        // holding NULL, so the FMU allocates a new state into it.
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, 0);
        s
    }

    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: self.c is the Host's live instance; every caller passes as
        // s a live state of this library (from get_state or a
        // deserialization, not yet freed); &mut n is a local.
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut n) }, 0);
        let mut buf = vec![0u8; n];
        // SAFETY: as above; buf holds exactly the n bytes passed as size.
        assert_eq!(unsafe { fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr() as *mut fmi2Byte, n) }, 0);
        buf
    }

    pub fn free_state(&self, mut s: fmi2FMUstate) {
        // SAFETY: self.c is the Host's live instance; &mut s is a local slot
        // holding what every caller passes: a live state of this library,
        // freed once, here.
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, 0);
    }

    pub fn messages(&self) -> Vec<(u32, String)> {
        self.log.lock().unwrap().clone()
    }

    /// Model Exchange: event iterations until no new discrete states are
    /// needed (at most 16), then continuous-time mode; the last event info.
    pub fn settle_events(&self) -> fmi2EventInfo {
        let mut info = fmi2EventInfo::default();
        for _ in 0..16 {
            // SAFETY: self.c is the Host's live instance; &mut info is a local.
            assert_eq!(unsafe { fmi2NewDiscreteStates(self.c, &mut info) }, 0, "{:?}", self.messages());
            if info.newDiscreteStatesNeeded == fmi2False {
                // SAFETY: self.c is the Host's live instance; no other pointer.
                assert_eq!(unsafe { fmi2EnterContinuousTimeMode(self.c) }, 0);
                return info;
            }
        }
        panic!("the event iteration does not converge: {:?}", self.messages())
    }

    /// Model Exchange: the `n` continuous states, their derivatives, their
    /// nominals, or `n` event indicators (`which`: the export to call).
    pub fn vector(&self, which: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status, n: usize) -> Vec<f64> {
        let mut out = vec![0.0; n.max(1)];
        // SAFETY: self.c is the Host's live instance; out holds at least n elements.
        assert_eq!(unsafe { which(self.c, out.as_mut_ptr(), n) }, 0, "{:?}", self.messages());
        out.truncate(n);
        out
    }

    /// Model Exchange: set time and the continuous states.
    pub fn set_continuous(&mut self, t: f64, x: &[f64]) {
        self.time = t;
        // SAFETY: self.c is the Host's live instance; x holds x.len() elements.
        unsafe {
            assert_eq!(fmi2SetTime(self.c, t), 0);
            assert_eq!(fmi2SetContinuousStates(self.c, x.as_ptr(), x.len()), 0, "{:?}", self.messages());
        }
    }
}

/// Model Exchange: `n` explicit Euler steps of `h` from the host's time
/// (in continuous-time mode), the drive input at each step's start, an
/// event iteration wherever an event indicator changes sign; the bits of
/// the derivatives and the first two outputs after each step.
pub fn euler_run(host: &mut Host, entry: &ModelEntry, n: usize, h: f64) -> Vec<u64> {
    let (io, (nx, nz)) = (Io::of(entry), continuous_sizes(entry));
    let mut bits = Vec::new();
    let mut z = host.vector(fmi2GetEventIndicators, nz);
    for _ in 0..n {
        assert_eq!(host.set(io.drive, io.drive_at(host.time)), 0);
        let x = host.vector(fmi2GetContinuousStates, nx);
        let dx = host.vector(fmi2GetDerivatives, nx);
        let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
        host.set_continuous(host.time + h, &next);
        let (mut enter, mut terminate) = (0, 0);
        // SAFETY: host.c is the Host's live instance; enter and terminate are locals.
        assert_eq!(unsafe { fmi2CompletedIntegratorStep(host.c, fmi2True, &mut enter, &mut terminate) }, 0);
        let crossed = host.vector(fmi2GetEventIndicators, nz);
        if crossed.iter().zip(&z).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
            // SAFETY: host.c is the Host's live instance; no other pointer.
            assert_eq!(unsafe { fmi2EnterEventMode(host.c) }, 0);
            host.settle_events();
        }
        z = host.vector(fmi2GetEventIndicators, nz);
        bits.extend(host.vector(fmi2GetDerivatives, nx).iter().chain(&host.get(&io.outputs)).map(|x| x.to_bits()));
    }
    bits
}

/// The numbers of continuous states and event indicators `entry` declares.
pub fn continuous_sizes(entry: &ModelEntry) -> (usize, usize) {
    let vars = (entry.variables)();
    (vars.iter().filter(|v| v.state.is_some()).count(), vars.iter().filter(|v| v.indicator).count())
}

impl Drop for Host {
    fn drop(&mut self) {
        // SAFETY: self.c is the Host's live instance, freed once, here; the
        // log and callbacks it uses are dropped only after this call.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// The reference drive: x = A sin(ωt), A = 10 mm, 2 Hz. The libm crate's
/// cos, so every platform's test runs feed the same bits (compared in
/// scripts/cross-test.sh).
pub fn velocity(t: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * 2.0;
    0.01 * w * libm::cos(w * t)
}

/// What the tests of FMI behaviour every model has drive and read, from its
/// variable table (as tests/python/support.py's `Interface`): the first
/// Real input (an absorber's v, the quarter car's F_absorber), the second
/// (R_load; z_road), the first two Real outputs (F and P_elec; v_piston and
/// travel), and the Boolean parameter under which the second input acts, if
/// its description names one ("used when road_input = true").
pub struct Io {
    pub drive: u32,
    pub second: u32,
    pub outputs: [u32; 2],
    pub second_on: Option<u32>,
    drive_scale: f64,
    second_scale: f64,
}

impl Io {
    pub fn of(entry: &ModelEntry) -> Io {
        use model_description::{value_reference, Causality, Kind};
        let vars = (entry.variables)();
        let real = |causality: Causality| -> Vec<usize> {
            (0..vars.len()).filter(|&i| vars[i].causality == causality && matches!(vars[i].kind, Kind::Real { .. })).collect()
        };
        let (inputs, outputs) = (real(Causality::Input), real(Causality::Output));
        let (drive, second) = (inputs[0], inputs[1]);
        let switch = vars[second].description.split("used when ").nth(1).and_then(|rest| rest.split(" = true").next());
        let scale = |i: usize| match vars[i].kind {
            Kind::Real { unit, .. } => unit_scale(unit),
            _ => unreachable!("a Real"),
        };
        Io {
            drive: value_reference(drive),
            second: value_reference(second),
            outputs: [value_reference(outputs[0]), value_reference(outputs[1])],
            second_on: switch.map(|name| vr(entry, name)),
            drive_scale: scale(drive),
            second_scale: scale(second),
        }
    }

    /// The drive input at `t`: the reference [`velocity`] in the input's
    /// unit (see [`unit_scale`]).
    pub fn drive_at(&self, t: f64) -> f64 {
        self.drive_value(velocity(t))
    }

    /// `x` in an absorber's velocity unit [m/s] as a value of the drive input.
    pub fn drive_value(&self, x: f64) -> f64 {
        self.drive_scale * x
    }

    /// `x` in an absorber's load unit [Ω] as a value of the second input.
    pub fn second_value(&self, x: f64) -> f64 {
        self.second_scale * x
    }
}

/// The tests' input values are written for an absorber's v [m/s] and
/// R_load [Ω]; an input in another unit takes them times this: the
/// reference drive of 0.13 m/s is a force of 2.5 kN, a load of 30 Ω a road
/// 30 mm high (the same table as tests/python/support.py's UNIT_SCALE).
pub fn unit_scale(unit: &str) -> f64 {
    match unit {
        "m/s" | "Ohm" => 1.0,
        "N" => 2e4,
        "m" => 1e-3,
        other => panic!("no test scale for the unit {other}"),
    }
}

/// An instance of a test model (an entry no GUID reaches), without a
/// logger, set up at `start` and initialised: ready for fmi2DoStep.
pub fn started_test_model(entry: &'static ModelEntry, start: f64) -> fmi2Component {
    started_test_model_as(entry, start, Interface::CoSimulation, std::ptr::null())
}

/// The same for `interface`, logging to `log` (or nowhere if NULL): ready
/// for fmi2DoStep, or in Model Exchange's event mode.
pub fn started_test_model_as(entry: &'static ModelEntry, start: f64, interface: Interface, log: *const Log) -> fmi2Component {
    let sink = Sink::Fmi2(if log.is_null() { None } else { env_logger() });
    let inst = Instance::new(entry, Logger::new(sink, log as *mut c_void, "t", true), interface);
    let c = Box::into_raw(Box::new(inst)) as fmi2Component;
    // SAFETY: c is a boxed Instance, as fmi2Instantiate would return it;
    // these calls take no other pointer.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
    }
    c
}
