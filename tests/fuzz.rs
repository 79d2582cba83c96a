//! Seeded random-sequence fuzzing of the C ABI against every model: random
//! calls in random order with random arguments (NULL arrays, unknown value
//! references, NaN/inf/huge values, wrong states, random and mutated bytes
//! for fmi2DeSerializeFMUstate, states of other instances and models).
//!
//! Invariants after every call: a valid fmi2Status; every fmi2Error or
//! fmi2Fatal comes with a logger message; no panic reached the guard; every
//! Real read with fmi2OK is finite. Bounded run: EHSA_FUZZ_CALLS (default
//! 100 000) calls from seed EHSA_FUZZ_SEED (default 1).
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

mod common;

use std::ffi::CString;

use common::Host;
use ehsa::fmi::exports::*;
use ehsa::fmi::types::*;
use ehsa::registry::{ModelEntry, MODELS};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 > 1.0 - p
    }
    fn real(&mut self) -> f64 {
        const SPECIAL: [f64; 12] = [0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 30.0, 0.1, 1e-3];
        match self.below(4) {
            0 => SPECIAL[self.below(SPECIAL.len())],
            1 => f64::from_bits(self.next()),
            _ => ((self.next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(self.below(8) as i32 - 3),
        }
    }
    fn step_size(&mut self) -> f64 {
        [1e-3, 1e-3, 1e-4, 1e-2, 0.0, -1e-3, f64::NAN, 1e-9, 10.0][self.below(9)]
    }
}

struct Slot {
    host: Host,
    entry: &'static ModelEntry,
    states: Vec<fmi2FMUstate>,
    bytes: Vec<Vec<u8>>,
}

struct Fuzz {
    rng: Rng,
    slots: Vec<Slot>,
    calls: usize,
    /// Successful deserializations, restores and steps: the run got deep.
    deserialized: usize,
    restored: usize,
    stepped: usize,
}

impl Fuzz {
    fn vrs(&mut self, entry: &ModelEntry) -> Vec<u32> {
        let n = (entry.variables)().len() as u32;
        (0..self.rng.below(5))
            .map(|_| match self.rng.below(10) {
                0 => u32::MAX,
                1 => n + self.rng.below(3) as u32,
                _ => self.rng.below(n as usize) as u32,
            })
            .collect()
    }

    /// Pointer to `v`, or NULL now and then even though n > 0.
    fn ptr<T>(&mut self, v: &[T]) -> *const T {
        if self.rng.chance(0.03) { std::ptr::null() } else { v.as_ptr() }
    }

    fn mptr<T>(&mut self, v: &mut [T]) -> *mut T {
        if self.rng.chance(0.03) { std::ptr::null_mut() } else { v.as_mut_ptr() }
    }

    fn new_slot(&mut self) {
        let entry = &MODELS[self.rng.below(MODELS.len())];
        let host = if self.rng.chance(0.5) { Host::started(entry, "fuzz") } else { Host::new(entry, "fuzz") };
        self.slots.push(Slot { host, entry, states: Vec::new(), bytes: Vec::new() });
    }

    fn free_slot(&mut self, i: usize) {
        let mut slot = self.slots.swap_remove(i);
        for mut s in slot.states.drain(..) {
            // Reset first: FreeFMUstate is refused in some states (fatal).
            unsafe { fmi2Reset(slot.host.c) };
            assert_eq!(unsafe { fmi2FreeFMUstate(slot.host.c, &mut s) }, 0);
        }
    }

    /// Bytes for fmi2DeSerializeFMUstate: random, or a valid buffer
    /// truncated, extended or with bytes flipped, or valid as is.
    fn bytes(&mut self) -> Vec<u8> {
        let pool: Vec<Vec<u8>> = self.slots.iter().flat_map(|s| s.bytes.iter().cloned()).collect();
        if pool.is_empty() || self.rng.chance(0.3) {
            let n = self.rng.below(600);
            return (0..n).map(|_| self.rng.next() as u8).collect();
        }
        let mut b = pool[self.rng.below(pool.len())].clone();
        match self.rng.below(4) {
            0 => b.truncate(self.rng.below(b.len() + 1)),
            1 => b.extend((0..self.rng.below(8) + 1).map(|_| self.rng.next() as u8)),
            2 => {
                for _ in 0..self.rng.below(4) + 1 {
                    let i = self.rng.below(b.len());
                    b[i] ^= 1 << self.rng.below(8);
                }
            }
            _ => {}
        }
        b
    }

    fn any_state(&mut self) -> fmi2FMUstate {
        let all: Vec<fmi2FMUstate> = self.slots.iter().flat_map(|s| s.states.iter().copied()).collect();
        if all.is_empty() || self.rng.chance(0.05) { std::ptr::null_mut() } else { all[self.rng.below(all.len())] }
    }

    fn call(&mut self, i: usize) -> (u32, Vec<f64>) {
        let c = self.slots[i].host.c;
        let entry = self.slots[i].entry;
        let mut reals = Vec::new();
        let op = self.rng.below(32);
        let status = unsafe {
            match op {
                0 => {
                    let (tol, start, stop) = (self.rng.real(), if self.rng.chance(0.8) { 0.0 } else { self.rng.real() }, self.rng.real());
                    fmi2SetupExperiment(c, self.rng.below(2) as i32, tol, start, self.rng.below(2) as i32, stop)
                }
                1 => fmi2EnterInitializationMode(c),
                2 => fmi2ExitInitializationMode(c),
                3 => fmi2Terminate(c),
                4 => {
                    self.slots[i].host.time = 0.0;
                    fmi2Reset(c)
                }
                5 => {
                    let names = [c"logAll", c"logEvents", c"nonsense", c"logStatusError"];
                    let cats: Vec<fmi2String> = (0..self.rng.below(3)).map(|_| names[self.rng.below(4)].as_ptr()).collect();
                    fmi2SetDebugLogging(c, self.rng.below(2) as i32, cats.len(), self.ptr(&cats))
                }
                6 | 7 => {
                    let vrs = self.vrs(entry);
                    let mut out = vec![0.0; vrs.len()];
                    let (pv, po) = (self.ptr(&vrs), self.mptr(&mut out));
                    let s = fmi2GetReal(c, pv, vrs.len(), po);
                    reals = out;
                    s
                }
                8..=10 => {
                    let vrs = self.vrs(entry);
                    let vals: Vec<f64> = vrs.iter().map(|_| self.rng.real()).collect();
                    fmi2SetReal(c, self.ptr(&vrs), vrs.len(), self.ptr(&vals))
                }
                11 => {
                    let vrs = self.vrs(entry);
                    let mut out = vec![0; vrs.len()];
                    fmi2GetInteger(c, self.ptr(&vrs), vrs.len(), self.mptr(&mut out))
                }
                12 => {
                    let vrs = self.vrs(entry);
                    let vals: Vec<i32> = vrs.iter().map(|_| self.rng.next() as i32).collect();
                    fmi2SetInteger(c, self.ptr(&vrs), vrs.len(), self.ptr(&vals))
                }
                13 => {
                    let vrs = self.vrs(entry);
                    let mut out = vec![0; vrs.len()];
                    fmi2GetBoolean(c, self.ptr(&vrs), vrs.len(), self.mptr(&mut out))
                }
                14 => {
                    let vrs = self.vrs(entry);
                    let vals: Vec<i32> = vrs.iter().map(|_| self.rng.below(3) as i32).collect();
                    fmi2SetBoolean(c, self.ptr(&vrs), vrs.len(), self.ptr(&vals))
                }
                15 => {
                    let vrs = self.vrs(entry);
                    let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
                    let s = fmi2GetString(c, self.ptr(&vrs), vrs.len(), self.mptr(&mut out));
                    if s == 0 {
                        for p in out.iter().filter(|p| !p.is_null()) {
                            assert!(std::ffi::CStr::from_ptr(*p).to_str().is_ok());
                        }
                    }
                    s
                }
                16 => {
                    let vrs = self.vrs(entry);
                    let texts: Vec<CString> = vrs.iter().map(|_| CString::new("x").unwrap()).collect();
                    let ptrs: Vec<fmi2String> = texts.iter().map(|t| t.as_ptr()).collect();
                    fmi2SetString(c, self.ptr(&vrs), vrs.len(), self.ptr(&ptrs))
                }
                17..=20 => {
                    let v = [0u32];
                    if self.rng.chance(0.7) {
                        let x = self.rng.real().clamp(-1.0, 1.0);
                        let x = if x.is_nan() { 0.0 } else { x };
                        fmi2SetReal(c, v.as_ptr(), 1, &x);
                    }
                    let t = if self.rng.chance(0.9) { self.slots[i].host.time } else { self.rng.real() };
                    let h = self.rng.step_size();
                    let s = fmi2DoStep(c, t, h, fmi2False);
                    if s <= 1 {
                        self.slots[i].host.time = t + h;
                        self.stepped += 1;
                    }
                    s
                }
                21 => {
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    let st = fmi2GetFMUstate(c, &mut s);
                    if st == 0 {
                        self.slots[i].states.push(s);
                    } else {
                        assert!(s.is_null());
                    }
                    st
                }
                22 => {
                    let s = self.any_state();
                    let st = fmi2SetFMUstate(c, s);
                    let mut t = 0.0;
                    if st == 0 {
                        self.restored += 1;
                        if fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t) == 0 {
                            self.slots[i].host.time = t;
                        }
                    }
                    st
                }
                23 => match self.slots[i].states.len() {
                    0 => 0,
                    n => {
                        let mut s = self.slots[i].states.swap_remove(self.rng.below(n));
                        let st = fmi2FreeFMUstate(c, &mut s);
                        if st != 0 {
                            self.slots[i].states.push(s); // refused: still ours to free
                        }
                        st
                    }
                },
                24 => {
                    let s = self.any_state();
                    let mut n = 0usize;
                    let st = fmi2SerializedFMUstateSize(c, s, &mut n);
                    if st == 0 {
                        let n = if self.rng.chance(0.1) { n.saturating_sub(1) } else { n };
                        let mut buf = vec![0u8; n];
                        let st2 = fmi2SerializeFMUstate(c, s, buf.as_mut_ptr() as *mut fmi2Byte, n);
                        if st2 == 0 && self.slots[i].bytes.len() < 8 {
                            self.slots[i].bytes.push(buf);
                        }
                        st2
                    } else {
                        st
                    }
                }
                25 | 26 => {
                    let b = self.bytes();
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    let st = fmi2DeSerializeFMUstate(c, self.ptr(&b) as *const fmi2Byte, b.len(), &mut s);
                    if st == 0 {
                        self.deserialized += 1;
                        self.slots[i].states.push(s);
                    } else {
                        assert!(s.is_null());
                    }
                    st
                }
                27 => {
                    let (u, k) = (self.vrs(entry), self.vrs(entry));
                    let dv: Vec<f64> = k.iter().map(|_| self.rng.real()).collect();
                    let mut out = vec![0.0; u.len()];
                    let st = fmi2GetDirectionalDerivative(c, self.ptr(&u), u.len(), self.ptr(&k), k.len(), self.ptr(&dv), self.mptr(&mut out));
                    reals = out;
                    st
                }
                28 => {
                    let vrs = self.vrs(entry);
                    let order: Vec<i32> = vrs.iter().map(|_| self.rng.below(4) as i32 - 1).collect();
                    let vals: Vec<f64> = vrs.iter().map(|_| self.rng.real()).collect();
                    fmi2SetRealInputDerivatives(c, self.ptr(&vrs), vrs.len(), self.ptr(&order), self.ptr(&vals))
                }
                29 => {
                    let vrs = self.vrs(entry);
                    let order: Vec<i32> = vrs.iter().map(|_| self.rng.below(3) as i32).collect();
                    let mut out = vec![0.0; vrs.len()];
                    let st = fmi2GetRealOutputDerivatives(c, self.ptr(&vrs), vrs.len(), self.ptr(&order), self.mptr(&mut out));
                    reals = out;
                    st
                }
                30 => {
                    let kind = self.rng.below(5) as u32;
                    let (mut st, mut r, mut i_, mut b, mut s) = (0u32, 0.0, 0, 0, std::ptr::null());
                    match self.rng.below(6) {
                        0 => fmi2GetStatus(c, kind, &mut st),
                        1 => fmi2GetRealStatus(c, kind, &mut r),
                        2 => fmi2GetIntegerStatus(c, kind, &mut i_),
                        3 => fmi2GetBooleanStatus(c, kind, &mut b),
                        4 => fmi2GetStringStatus(c, kind, &mut s),
                        _ => fmi2CancelStep(c),
                    }
                }
                _ => {
                    // Instance churn, and instantiation with bad arguments.
                    let guid = CString::new(if self.rng.chance(0.5) { entry.guid() } else { "{nope}".into() }).unwrap();
                    let kind = if self.rng.chance(0.5) { fmi2CoSimulation } else { 0 };
                    let funcs = fmi2CallbackFunctions {
                        logger: None,
                        allocateMemory: None,
                        freeMemory: None,
                        stepFinished: None,
                        componentEnvironment: std::ptr::null_mut(),
                    };
                    let bad = fmi2Instantiate(c"x".as_ptr(), kind, guid.as_ptr(), std::ptr::null(), &funcs, 0, 0);
                    if !bad.is_null() {
                        fmi2FreeInstance(bad);
                    }
                    if self.slots.len() > 1 && self.rng.chance(0.5) {
                        self.free_slot(i);
                    } else if self.slots.len() < 6 {
                        self.new_slot();
                    }
                    return (0, Vec::new());
                }
            }
        };
        (status, reals)
    }

    fn check(&mut self, i: usize, status: u32, reals: &[f64]) {
        assert!(status <= 4, "invalid status {status}");
        let log: Vec<(u32, String)> = std::mem::take(&mut *self.slots[i].host.log.lock().unwrap());
        assert!(!log.iter().any(|(_, m)| m.contains("panic")), "a panic reached the guard: {log:?}");
        if status >= 3 {
            assert!(log.iter().any(|(s, _)| *s == status), "status {status} without a message (call {})", self.calls);
        }
        if status == 0 {
            assert!(reals.iter().all(|x| x.is_finite()), "non-finite value with fmi2OK: {reals:?}");
        }
    }
}

#[test]
fn random_call_sequences_never_crash_and_always_explain_errors() {
    let seed = std::env::var("EHSA_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    let calls = std::env::var("EHSA_FUZZ_CALLS").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let mut f = Fuzz { rng: Rng(seed), slots: Vec::new(), calls: 0, deserialized: 0, restored: 0, stepped: 0 };
    for _ in 0..3 {
        f.new_slot();
    }
    let mut statuses = [0usize; 5];
    while f.calls < calls {
        let i = f.rng.below(f.slots.len());
        let (status, reals) = f.call(i);
        f.calls += 1;
        if i < f.slots.len() {
            f.check(i, status, &reals);
            // A master resets after an error; so do we, mostly, to get deep.
            if status == 3 && f.rng.chance(0.7) {
                f.slots[i].host.time = 0.0;
                unsafe { fmi2Reset(f.slots[i].host.c) };
                if f.rng.chance(0.5) {
                    let c = f.slots[i].host.c;
                    unsafe {
                        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
                        fmi2EnterInitializationMode(c);
                        fmi2ExitInitializationMode(c);
                    }
                }
                f.slots[i].host.log.lock().unwrap().clear();
            }
        }
        statuses[status as usize] += 1;
    }
    while !f.slots.is_empty() {
        f.free_slot(0);
    }
    eprintln!(
        "fuzz seed {seed}: {calls} calls, statuses OK/Warning/Discard/Error/Fatal = {statuses:?}; {} steps, {} restores, {} deserializations",
        f.stepped, f.restored, f.deserialized
    );
    // The run explored both the happy and the refused paths.
    assert!(statuses[0] > calls / 4 && statuses[3] > calls / 100, "{statuses:?}");
    assert!(f.deserialized > 0 && f.restored > 0 && f.stepped > calls / 50, "{} {} {}", f.deserialized, f.restored, f.stepped);
}
