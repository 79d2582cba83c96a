//! Seeded random-sequence fuzzing of the FMI 3.0 C ABI against every
//! model, with instances made by `fmi3InstantiateCoSimulation` and (40 %)
//! `fmi3InstantiateModelExchange`, and an oracle: fuzz.rs's for FMI 2.0,
//! with FMI 3.0's state machine (`common/table3.rs`, the tables
//! state_table3.rs walks) and FMI 3.0's arguments. Most calls are legal
//! ones (chosen among the calls the table allows in the instance's state,
//! with valid arguments), so that runs go deep; the rest are wild: any call
//! in any state, the calls of the other interface and of the features this
//! FMU does not offer among them, with random arguments (NULL arrays,
//! unknown value references, NaN/inf/huge values, wrong `nValues`, `nSeed`
//! and `nSensitivity` counts, random and mutated bytes, FMU states of other
//! models, interfaces and of FMI 2.0 instances, bad instantiations).
//!
//! What FMI 3.0 adds to the checks of fuzz.rs:
//! - a call the table forbids returns fmi3Error with a message naming the
//!   call and the state (or the interface it belongs to), a call of a
//!   feature not offered fmi3Error with the reason, and either leaves the
//!   instance in FMI 3.0's error state (Terminated);
//! - Get and Set of every type carry `nValues`, refused where it is not the
//!   number of value references, on the set and the get paths alike; the
//!   types no variable has accept an empty call where Get and Set are
//!   allowed;
//! - directional and adjoint derivatives are rectangular (1 to 4 unknowns
//!   and knowns, duplicates allowed; in Model Exchange of outputs and state
//!   derivatives to inputs and states), and an adjoint with the seed eₘ
//!   gives row m of the Jacobian, which the directional derivative of the
//!   same unknowns and knowns must agree with: (J·d)ₘ = Σⱼ Jₘⱼ dⱼ for a
//!   random d, to 1e-9 relative (the duality of the two calls);
//! - the stop time of fmi3EnterInitializationMode: a step that reaches it
//!   is done, one that passes it is refused, and a master ends there;
//! - fmi3DoStep's outputs: no event, no termination request, no early
//!   return, `lastSuccessfulTime` the end of the step; a step done only
//!   partly is an fmi3Error (FMI 3.0 has no discarded-step state);
//! - fmi3UpdateDiscreteStates settles at once, fmi3CompletedIntegratorStep
//!   asks for no event, fmi3GetNumberOfContinuousStates and
//!   fmi3GetNumberOfEventIndicators give the declared numbers.
//!
//! Bounded run: EHSA_FUZZ_CALLS (default 100 000) calls from seed
//! EHSA_FUZZ_SEED (default 1); a value that is not a number fails the test.
//! With --nocapture the run prints its status counts and depth.
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

mod common;

use std::ffi::{c_void, CString};

use common::fuzz::*;
use common::host3::{call_unoffered, Host3};
use common::table3::{self, refusal, Cell, Table};
use common::{Host, Log};
use ehsa::fmi::exports3::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types::fmi2FMUstate;
use ehsa::fmi::types3::*;
use ehsa::registry::{self, ModelEntry};
use model_description::{value_reference, Causality, Kind, Variable};

/// The types no variable has, whose Get and Set take any value array.
const ABSENT: [&str; 9] = ["Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "Int64", "UInt64", "Binary"];

struct Slot {
    host: Host3,
    entry: &'static ModelEntry,
    model: usize,
    m: Mirror,
    log_on: [bool; 5],
    states: Vec<(fmi3FMUState, Mirror)>,
    /// Serialized states: bytes, the model index, the state's mirror.
    bytes: Vec<(Vec<u8>, usize, Mirror)>,
}

/// An FMU state taken through FMI 2.0, of each model: an FMI 3.0 instance
/// must refuse it, and its bytes.
struct Foreign {
    host: Host,
    state: fmi2FMUstate,
    bytes: Vec<u8>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    Enter,
    Exit,
    Terminate,
    Reset,
    Logging,
    GetFloat64,
    SetFloat64,
    GetOther,
    SetReadOnly,
    SetBoolean,
    Absent,
    DoStep,
    GetState,
    SetState,
    FreeState,
    Serialize,
    Deserialize,
    Derivatives,
    OutputDerivatives,
    Churn,
    Unoffered,
    EnterEventMode,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetVector,
    GetNumber,
}

const CS_OPS: [Op; 2] = [Op::DoStep, Op::OutputDerivatives];
const ME_OPS: [Op; 8] = [
    Op::EnterEventMode,
    Op::UpdateDiscreteStates,
    Op::EnterContinuousTimeMode,
    Op::CompletedIntegratorStep,
    Op::SetTime,
    Op::SetContinuousStates,
    Op::GetVector,
    Op::GetNumber,
];

const ALL_OPS: [Op; 29] = [
    Op::Enter,
    Op::Exit,
    Op::Terminate,
    Op::Reset,
    Op::Logging,
    Op::GetFloat64,
    Op::SetFloat64,
    Op::GetOther,
    Op::SetReadOnly,
    Op::SetBoolean,
    Op::Absent,
    Op::DoStep,
    Op::GetState,
    Op::SetState,
    Op::FreeState,
    Op::Serialize,
    Op::Deserialize,
    Op::Derivatives,
    Op::OutputDerivatives,
    Op::Churn,
    Op::Unoffered,
    Op::EnterEventMode,
    Op::UpdateDiscreteStates,
    Op::EnterContinuousTimeMode,
    Op::CompletedIntegratorStep,
    Op::SetTime,
    Op::SetContinuousStates,
    Op::GetVector,
    Op::GetNumber,
];

/// Whether a legal call of `op` exists in an instance of `interface`.
fn serves(op: Op, interface: Interface) -> bool {
    match interface {
        Interface::CoSimulation => !ME_OPS.contains(&op),
        Interface::ModelExchange => !CS_OPS.contains(&op),
    }
}

/// Weights of the legal calls in each state, as fuzz.rs's: what a master
/// or an integrator does, so that runs go deep.
fn legal_ops(state: State) -> &'static [(Op, u32)] {
    use Op::*;
    match state {
        State::Instantiated => &[
            (Enter, 40),
            (SetFloat64, 15),
            (GetFloat64, 4),
            (GetNumber, 2),
            (SetBoolean, 2),
            (SetReadOnly, 1),
            (GetOther, 1),
            (Absent, 1),
            (GetState, 3),
            (SetState, 3),
            (FreeState, 2),
            (Serialize, 2),
            (Deserialize, 2),
            (Logging, 2),
            (Reset, 1),
            (Churn, 1),
            (Unoffered, 1),
        ],
        State::InitializationMode => &[
            (Exit, 40),
            (SetFloat64, 15),
            (GetFloat64, 8),
            (GetVector, 4),
            (SetBoolean, 2),
            (GetOther, 3),
            (Derivatives, 2),
            (Absent, 1),
            (GetState, 2),
            (SetState, 2),
            (FreeState, 1),
            (Serialize, 1),
            (Deserialize, 1),
            (Logging, 1),
            (Reset, 1),
            (Unoffered, 1),
        ],
        State::StepComplete => &[
            (DoStep, 120),
            (SetFloat64, 60),
            (GetFloat64, 40),
            (GetOther, 8),
            (Derivatives, 4),
            (OutputDerivatives, 3),
            (Absent, 2),
            (GetState, 6),
            (SetState, 6),
            (FreeState, 4),
            (Serialize, 3),
            (Deserialize, 3),
            (Logging, 2),
            (Terminate, 2),
            (Reset, 1),
            (Churn, 1),
            (Unoffered, 1),
        ],
        State::Terminated => &[
            (Reset, 5),
            (SetState, 4),
            (GetFloat64, 4),
            (GetOther, 2),
            (GetVector, 2),
            (Derivatives, 1),
            (OutputDerivatives, 1),
            (Absent, 1),
            (GetState, 1),
            (Serialize, 1),
            (Logging, 1),
            (Churn, 1),
            (Unoffered, 1),
        ],
        State::Error => &[(Reset, 10), (SetState, 8), (GetFloat64, 3), (GetVector, 1), (GetState, 1), (Serialize, 1), (Derivatives, 1)],
        State::EventMode => &[
            (UpdateDiscreteStates, 40),
            (EnterContinuousTimeMode, 30),
            (SetFloat64, 12),
            (GetFloat64, 8),
            (GetVector, 8),
            (Derivatives, 3),
            (GetNumber, 2),
            (SetBoolean, 1),
            (GetOther, 2),
            (Absent, 1),
            (GetState, 3),
            (SetState, 3),
            (FreeState, 2),
            (Serialize, 2),
            (Deserialize, 2),
            (Logging, 1),
            (Terminate, 2),
            (Reset, 1),
            (Churn, 1),
        ],
        State::ContinuousTimeMode => &[
            (SetTime, 50),
            (SetContinuousStates, 40),
            (GetVector, 80),
            (SetFloat64, 30),
            (GetFloat64, 20),
            (CompletedIntegratorStep, 20),
            (EnterEventMode, 10),
            (Derivatives, 4),
            (GetState, 3),
            (SetState, 3),
            (FreeState, 2),
            (Serialize, 2),
            (Deserialize, 2),
            (Logging, 1),
            (Terminate, 3),
            (Reset, 1),
            (Churn, 1),
        ],
        other => panic!("{other:?} is no FMI 3.0 state"),
    }
}

/// What an operation on a slot knows of it when it starts.
#[derive(Clone, Copy)]
struct Call {
    i: usize,
    c: fmi3Instance,
    model: usize,
    m: Mirror,
    phase: Phase,
}

/// Counts of what the run did.
#[derive(Default)]
struct Depth {
    forbidden: usize,
    unoffered: usize,
    bad_instantiations: usize,
    wrong_counts: usize,
    stepped: usize,
    to_stop: usize,
    past_stop: usize,
    partial: usize,
    restored: usize,
    deserialized: usize,
    foreign_refused: usize,
    derivatives: usize,
    dual: usize,
    evaluations: usize,
    events: usize,
    /// The (interface, state, function) cells of the table the run called.
    cells: std::collections::HashSet<(bool, u16, String)>,
}

struct Fuzz {
    rng: Rng,
    seed: u64,
    table: Table,
    entries: Vec<&'static ModelEntry>,
    vars: Vec<Vars>,
    slots: Vec<Slot>,
    /// One FMI 2.0 instance per model, with a state and its bytes.
    foreign: Vec<Foreign>,
    calls: usize,
    statuses: [usize; 5],
    depth: Depth,
    wild: bool,
}

impl Fuzz {
    fn new(seed: u64) -> Fuzz {
        let foreign = registry::all()
            .map(|entry| {
                let host = Host::started(entry, "fmi2");
                let state = host.get_state();
                let bytes = host.serialize(state);
                Foreign { host, state, bytes }
            })
            .collect();
        let mut f = Fuzz {
            rng: Rng(seed),
            seed,
            table: Table::new(),
            entries: registry::all().collect(),
            vars: registry::all().map(Vars::of).collect(),
            slots: Vec::new(),
            foreign,
            calls: 0,
            statuses: [0; 5],
            depth: Depth::default(),
            wild: false,
        };
        for _ in 0..3 {
            f.new_slot();
        }
        f
    }

    fn new_slot(&mut self) {
        let model = self.rng.below(self.entries.len());
        let entry = self.entries[model];
        let interface = if self.rng.chance(0.4) { Interface::ModelExchange } else { Interface::CoSimulation };
        let (host, m) = if self.rng.chance(0.5) {
            (Host3::started(entry, interface), Mirror::started(interface))
        } else {
            (Host3::new(entry, interface), Mirror::instantiated(interface))
        };
        self.slots.push(Slot { host, entry, model, m, log_on: [true; 5], states: Vec::new(), bytes: Vec::new() });
    }

    fn free_slot(&mut self, i: usize) {
        let mut slot = self.slots.swap_remove(i);
        for (mut s, _) in slot.states.drain(..) {
            assert!(self.table.allows(slot.m.interface, slot.m.state, "FreeFMUState"));
            // SAFETY: slot.host.c is the slot's live instance (its Host3 is
            // dropped after this loop); &mut s is a local slot holding one of
            // its live states, each freed once, here.
            assert_eq!(unsafe { fmi3FreeFMUState(slot.host.c, &mut s) }, OK);
        }
    }

    /// Value references for a wild call: mostly known ones, some unknown.
    fn wild_vrs(&mut self, model: usize) -> Vec<u32> {
        let n = self.vars[model].all.len();
        (0..self.rng.below(5))
            .map(|_| match self.rng.below(10) {
                0 => u32::MAX,
                1 => value_reference(n + self.rng.below(3)),
                2 => 0,
                _ => value_reference(self.rng.below(n)),
            })
            .collect()
    }

    /// 1 to `most` value references out of `pool` (none if it is empty).
    fn some_of(&mut self, pool: &[u32], most: usize) -> Vec<u32> {
        if pool.is_empty() {
            return Vec::new();
        }
        (0..self.rng.below(most) + 1).map(|_| pool[self.rng.below(pool.len())]).collect()
    }

    /// Value references of a type: legal ones from `pool`, or wild ones.
    fn vrs_from(&mut self, model: usize, pool: fn(&Vars) -> &Vec<u32>) -> Vec<u32> {
        if self.wild {
            self.wild_vrs(model)
        } else {
            let pool = pool(&self.vars[model]).clone();
            self.some_of(&pool, 3)
        }
    }

    /// The count a host passes with `n` elements: `n`, or in a wild call now
    /// and then one more or one less.
    fn count(&mut self, n: usize) -> usize {
        if self.wild && self.rng.chance(0.15) {
            if n > 0 && self.rng.chance(0.5) {
                n - 1
            } else {
                n + 1
            }
        } else {
            n
        }
    }

    /// Pointer to `v`, or in a wild call NULL now and then even though n > 0.
    fn ptr<T>(&mut self, v: &[T]) -> *const T {
        if self.wild && self.rng.chance(0.05) {
            std::ptr::null()
        } else {
            v.as_ptr()
        }
    }

    fn mptr<T>(&mut self, v: &mut [T]) -> *mut T {
        if self.wild && self.rng.chance(0.05) {
            std::ptr::null_mut()
        } else {
            v.as_mut_ptr()
        }
    }

    /// A state of any instance (with its model and mirror), or NULL, or in
    /// a wild call now and then one taken through FMI 2.0 (its model, no mirror).
    fn any_state(&mut self, own_model: Option<usize>) -> (fmi3FMUState, Option<(usize, Option<Mirror>)>) {
        if self.wild && self.rng.chance(0.1) {
            let k = self.rng.below(self.foreign.len());
            return (self.foreign[k].state, Some((k, None)));
        }
        let all: Vec<(fmi3FMUState, usize, Mirror)> = self
            .slots
            .iter()
            .flat_map(|s| s.states.iter().map(move |(p, m)| (*p, s.model, *m)))
            .filter(|(_, model, _)| own_model.is_none_or(|o| o == *model))
            .collect();
        if all.is_empty() || (self.wild && self.rng.chance(0.05)) {
            (std::ptr::null_mut(), None)
        } else {
            let (p, model, m) = all[self.rng.below(all.len())];
            (p, Some((model, Some(m))))
        }
    }

    /// Bytes for fmi3DeserializeFMUState and, if they are a serialized state
    /// of an FMI 3.0 instance as written, its model and mirror. Wild: random
    /// bytes, a serialized state truncated, extended or with 1 to 3 bits
    /// flipped, of another model, or taken through FMI 2.0.
    fn bytes(&mut self, own_model: usize) -> (Vec<u8>, Option<(usize, Mirror)>) {
        if self.wild && self.rng.chance(0.1) {
            let k = self.rng.below(self.foreign.len());
            return (self.foreign[k].bytes.clone(), None);
        }
        let pool: Vec<(Vec<u8>, usize, Mirror)> =
            self.slots.iter().flat_map(|s| s.bytes.iter().cloned()).filter(|(_, model, _)| self.wild || *model == own_model).collect();
        if pool.is_empty() || (self.wild && self.rng.chance(0.3)) {
            let n = self.rng.below(600);
            return ((0..n).map(|_| self.rng.next() as u8).collect(), None);
        }
        let (good, model, m) = pool[self.rng.below(pool.len())].clone();
        let mut b = good.clone();
        if self.wild {
            match self.rng.below(4) {
                0 => b.truncate(self.rng.below(b.len() + 1)),
                1 => b.extend((0..self.rng.below(8) + 1).map(|_| self.rng.next() as u8)),
                2 => {
                    for _ in 0..self.rng.below(3) + 1 {
                        let i = self.rng.below(b.len());
                        b[i] ^= 1 << self.rng.below(8);
                    }
                }
                _ => {}
            }
        }
        let meta = (b == good).then_some((model, m));
        (b, meta)
    }

    fn pick_op(&mut self, interface: Interface, state: State) -> Op {
        if self.wild {
            return ALL_OPS[self.rng.below(ALL_OPS.len())];
        }
        let ops: Vec<(Op, u32)> = legal_ops(state).iter().copied().filter(|&(op, _)| serves(op, interface)).collect();
        let total: u32 = ops.iter().map(|(_, w)| w).sum();
        let mut x = self.rng.below(total as usize) as u32;
        for (op, w) in ops {
            if x < w {
                return op;
            }
            x -= w;
        }
        unreachable!()
    }

    /// One FMI call on slot `i`, checked against the oracle: `name` (fmi3
    /// prefix dropped) in the state table, `expect` for where it is allowed
    /// (`log_category`: where a Warning or Discard is logged). Returns the
    /// status; on Error the mirror is in the error state.
    fn checked(&mut self, i: usize, name: &str, expect: Expect, log_category: usize, call: impl FnOnce() -> u32) -> u32 {
        let (interface, state) = (self.slots[i].m.interface, self.slots[i].m.state);
        let cell = self.table.cell(interface, state, name);
        let expect = match cell {
            Cell::Allowed => expect,
            Cell::Forbidden => Expect::refused("forbidden by the state table"),
            Cell::Unoffered { .. } => Expect::refused("a feature this FMU does not offer"),
        };
        let status = call();
        self.calls += 1;
        self.depth.cells.insert((interface == Interface::ModelExchange, state as u16, name.to_string()));
        let (seed, calls) = (self.seed, self.calls);
        let at = || format!("seed {seed} call {calls}: fmi3{name} in {state:?} ({})", interface.text());
        assert!(status <= FATAL, "{}: invalid status {status}", at());
        self.statuses[status as usize] += 1;
        assert_ne!(status, FATAL, "{}: fmi3Fatal", at());
        let slot = &mut self.slots[i];
        let log = slot.host.take_log();
        assert!(!log.iter().any(|(_, m)| m.contains("panic")), "{}: a panic reached the guard: {log:?}", at());
        assert!(
            expect.statuses & bit(status) != 0,
            "{}: status {status}, expected one of {:05b} ({}); log {log:?}",
            at(),
            expect.statuses,
            expect.why
        );
        let worst = log.iter().map(|(s, _)| *s).max().unwrap_or(OK);
        assert!(worst <= status, "{}: returned {status} but logged {log:?}", at());
        let logged = |s: u32| log.iter().any(|(t, _)| *t == s);
        match status {
            ERROR => assert!(logged(ERROR), "{}: Error without a message", at()),
            WARNING if slot.log_on[log_category] => assert!(logged(WARNING), "{}: Warning without a message", at()),
            DISCARD if slot.log_on[STATUS_DISCARD] => assert!(logged(DISCARD), "{}: Discard without a message", at()),
            _ => {}
        }
        match cell {
            Cell::Allowed => {}
            Cell::Forbidden => self.depth.forbidden += 1,
            Cell::Unoffered { .. } => self.depth.unoffered += 1,
        }
        if cell != Cell::Allowed {
            let texts = refusal(interface, name, state);
            assert!(log.iter().any(|(_, m)| texts.iter().all(|t| m.contains(t.as_str()))), "{}: refusal without {texts:?}: {log:?}", at());
        }
        if status == ERROR {
            slot.m.state = State::Error;
        }
        status
    }

    /// The mirrored state is the instance's.
    fn check_state(&self, i: usize) {
        let slot = &self.slots[i];
        // SAFETY: slot.host.c is the slot's live instance, an Instance of
        // this crate that fmi3Instantiate… boxed; no FMI call is running, so
        // nothing else accesses it during this read of one field.
        let actual = unsafe { (*(slot.host.c as *mut Instance)).state };
        assert_eq!(actual, slot.m.state, "seed {} call {}: the instance's state is not the oracle's", self.seed, self.calls);
    }

    /// One operation on slot `i` (one to three FMI calls).
    fn op(&mut self, i: usize) {
        self.wild = self.rng.chance(0.2);
        let slot = &self.slots[i];
        let m = slot.m;
        let call = Call { i, c: slot.host.c, model: slot.model, m, phase: Phase::of(m.state, true) };
        let op = self.pick_op(m.interface, m.state);
        match op {
            Op::Enter => self.enter(&call),
            Op::Exit => self.exit(&call),
            Op::Terminate => self.terminate(&call),
            Op::Reset => self.reset(&call),
            Op::Logging => self.logging(&call),
            Op::GetFloat64 => self.get_float64(&call),
            Op::SetFloat64 => self.set_float64(&call),
            Op::GetOther => self.get_other(&call),
            Op::SetReadOnly => self.set_read_only(&call),
            Op::SetBoolean => self.set_boolean(&call),
            Op::Absent => self.absent(&call),
            Op::DoStep => self.do_step(&call),
            Op::GetState => self.get_state(&call),
            Op::SetState => self.set_state(&call),
            Op::FreeState => self.free_state(&call),
            Op::Serialize => self.serialize(&call),
            Op::Deserialize => self.deserialize(&call),
            Op::Derivatives => self.derivatives(&call),
            Op::OutputDerivatives => self.output_derivatives(&call),
            Op::Churn => {
                self.churn(i);
                return;
            }
            Op::Unoffered => self.unoffered(&call),
            Op::EnterEventMode | Op::EnterContinuousTimeMode => self.mode_change(&call, op == Op::EnterContinuousTimeMode),
            Op::UpdateDiscreteStates => self.update_discrete_states(&call),
            Op::CompletedIntegratorStep => self.completed_integrator_step(&call),
            Op::SetTime => self.set_time(&call),
            Op::SetContinuousStates => self.set_continuous_states(&call),
            Op::GetVector => self.get_vector(&call),
            Op::GetNumber => self.get_number(&call),
        }
        self.check_state(i);
    }

    /// fmi3EnterInitializationMode with a valid experiment (a stop time
    /// within a few hundred steps half of the time), or wild tolerance,
    /// start and stop times.
    fn enter(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let (tol_on, stop_on) = (self.rng.chance(0.5), self.rng.chance(0.5));
        let (tol, start, stop) = if self.wild {
            (self.rng.real(), if self.rng.chance(0.8) { 0.0 } else { self.rng.real() }, self.rng.real())
        } else {
            let stop = if self.rng.chance(0.5) { self.rng.uniform(0.005, 0.05) } else { self.rng.uniform(1.0, 100.0) };
            (1e-6, 0.0, stop)
        };
        let valid = start.is_finite() && (!stop_on || (stop.is_finite() && stop >= start)) && (!tol_on || (tol.is_finite() && tol > 0.0));
        let expect = if valid { Expect::ok() } else { Expect::refused("invalid tolerance, start or stop time") };
        // SAFETY: c is slot i's live instance; no pointer argument.
        let s = self.checked(i, "EnterInitializationMode", expect, STATUS_WARNING, || unsafe {
            fmi3EnterInitializationMode(c, tol_on, tol, start, stop_on, stop)
        });
        if s == OK {
            let m = &mut self.slots[i].m;
            (m.state, m.start, m.stop, m.rtol) = (State::InitializationMode, start, stop_on.then_some(stop), tol_on.then_some(tol));
        }
    }

    /// fmi3ExitInitializationMode: the parameters set since may be invalid together.
    fn exit(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let expect = if m.dirty { Expect::maybe("parameters were set: they may be invalid together") } else { Expect::ok() };
        // The integrated models keep the host's tolerance within
        // [1e-12, 1e-3] and warn (Co-Simulation) where they clamp it.
        let clamped = m.rtol.is_some_and(|r| !(1e-12..=1e-3).contains(&r)) && m.interface == Interface::CoSimulation;
        let expect = if clamped { expect.or(WARNING) } else { expect };
        let in_init = m.state == State::InitializationMode;
        // SAFETY: c is slot i's live instance; no pointer argument.
        let s = self.checked(i, "ExitInitializationMode", expect, STATUS_WARNING, || unsafe { fmi3ExitInitializationMode(c) });
        let m = &mut self.slots[i].m;
        if s == OK || s == WARNING {
            (m.state, m.time, m.ready, m.tainted, m.last_h, m.prev, m.last) =
                (after_initialization(m.interface), m.start, Some(true), false, 1e-3, None, None);
        } else if in_init {
            // Model Exchange checks the parameters for continuous time
            // after initialising: a refusal may leave a valid model.
            let ready = if m.interface == Interface::ModelExchange { None } else { Some(false) };
            (m.ready, m.tainted) = (ready, true);
        }
    }

    fn terminate(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        // SAFETY: c is slot i's live instance; no pointer argument.
        if self.checked(i, "Terminate", Expect::ok(), STATUS_WARNING, || unsafe { fmi3Terminate(c) }) == OK {
            self.slots[i].m.state = State::Terminated;
        }
    }

    fn reset(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        // SAFETY: c is slot i's live instance; no pointer argument.
        if self.checked(i, "Reset", Expect::ok(), STATUS_WARNING, || unsafe { fmi3Reset(c) }) == OK {
            let m = &mut self.slots[i].m;
            *m = Mirror::instantiated(m.interface);
        }
    }

    /// fmi3SetDebugLogging with known, unknown and NULL categories.
    fn logging(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let names = [c"logAll", c"logEvents", c"nonsense", c"logStatusError", c"logStatusWarning", c"logStatusDiscard"];
        let picks: Vec<usize> = (0..self.rng.below(3)).map(|_| self.rng.below(names.len())).collect();
        let cats: Vec<fmi3String> = picks.iter().map(|&k| names[k].as_ptr()).collect();
        let on = self.rng.chance(if self.wild { 0.5 } else { 0.9 });
        let p = self.ptr(&cats);
        // The FMU's rule: no categories = all; otherwise only the named
        // ones (logAll: all), unknown names ignored with a warning.
        let mut log_on = [false; 5];
        let mut unknown = false;
        if cats.is_empty() {
            log_on = [on; 5];
        }
        for &k in &picks {
            match names[k].to_str().unwrap() {
                "logAll" => log_on = [on; 5],
                name => match CATEGORIES.iter().position(|c| *c == name) {
                    Some(j) => log_on[j] = on,
                    None => unknown = true,
                },
            }
        }
        let null = p.is_null() && !cats.is_empty();
        let expect = if null {
            Expect::refused("categories is NULL")
        } else if unknown {
            Expect::only(WARNING, "unknown log category")
        } else {
            Expect::ok()
        };
        if !null && self.table.allows(m.interface, m.state, "SetDebugLogging") {
            self.slots[i].log_on = log_on;
        }
        // SAFETY: c is slot i's live instance; p is cats (cats.len() pointers
        // to static C strings) or, in a wild call, NULL on purpose, which the
        // FMU must refuse without dereferencing.
        self.checked(i, "SetDebugLogging", expect, STATUS_WARNING, || unsafe { fmi3SetDebugLogging(c, on, cats.len(), p) });
    }

    /// What a Get or Set must return for its value references, `n_values`
    /// and pointers, before what the variables decide; None if they pass.
    fn shape(&mut self, n_refs: usize, n_values: usize, nulls: bool) -> Option<Expect> {
        if n_values != n_refs {
            self.depth.wrong_counts += 1;
            Some(Expect::refused("nValues is not the number of value references"))
        } else if nulls && n_refs > 0 {
            Some(Expect::refused("NULL array"))
        } else {
            None
        }
    }

    /// fmi3GetFloat64 of Reals, or of wild value references, counts and NULL arrays.
    fn get_float64(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let vrs = self.vrs_from(model, reals);
        let n = self.count(vrs.len());
        let mut out = vec![0.0; n];
        let (pv, po) = (self.ptr(&vrs), self.mptr(&mut out));
        let shape = self.shape(vrs.len(), n, pv.is_null() || po.is_null());
        let vars = &self.vars[model];
        let expect = if let Some(e) = shape {
            e
        } else if vrs.iter().any(|&vr| !vars.get(vr).is_some_and(is_real)) {
            Expect::refused("unknown value reference or not a Real")
        } else if m.state == State::InitializationMode && m.dirty {
            Expect::maybe("initial unknowns: parameters were set, they may be invalid")
        } else if m.tainted {
            Expect::maybe("a step or initialisation failed: values may be non-finite")
        } else {
            Expect::ok()
        };
        let expect = if m.interface == Interface::ModelExchange && (m.tainted || m.model_may_fail().is_some()) {
            expect.or(DISCARD)
        } else {
            expect
        };
        let init = m.state == State::InitializationMode && shape.is_none();
        // SAFETY: c is slot i's live instance; pv is vrs (vrs.len() elements)
        // and po out (n elements), each passed with its own length, or in a
        // wild call NULL on purpose or with a wrong n, which the FMU must
        // refuse without dereferencing.
        let s = self.checked(i, "GetFloat64", expect, STATUS_WARNING, || unsafe { fmi3GetFloat64(c, pv, vrs.len(), po, n) });
        if s == OK {
            assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: non-finite value with fmi3OK: {out:?}", self.seed, self.calls);
        }
        if init {
            self.slots[i].m.initialized_by(s);
        }
    }

    /// fmi3SetFloat64 of values in range, or of wild, non-finite and
    /// out-of-range ones, wrong counts and NULL arrays.
    fn set_float64(&mut self, k: &Call) {
        let Call { i, c, model, m, phase } = *k;
        let vars = &self.vars[model];
        let (vrs, vals): (Vec<u32>, Vec<f64>) = if self.wild {
            let vrs = self.wild_vrs(model);
            let vals = vrs.iter().map(|_| self.rng.real()).collect();
            (vrs, vals)
        } else {
            // A master sets inputs and parameters; a state it sets through
            // fmi3SetContinuousStates.
            let pool: Vec<u32> =
                vars.reals.iter().copied().filter(|&vr| vars.get(vr).is_some_and(|v| settable(v, phase) && v.state.is_none())).collect();
            let inputs: Vec<u32> =
                pool.iter().copied().filter(|&vr| vars.get(vr).expect("a known value reference").causality == Causality::Input).collect();
            let vrs = if self.rng.chance(0.95) { self.some_of(&inputs, 3) } else { self.some_of(&pool, 3) };
            let metas: Vec<Variable> = vrs.iter().map(|&vr| *self.vars[model].get(vr).expect("a known value reference")).collect();
            let vals = metas.iter().map(|v| legal_value(&mut self.rng, v, m.time)).collect();
            (vrs, vals)
        };
        let n = self.count(vals.len());
        let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
        let shape = self.shape(vrs.len(), n, pv.is_null() || px.is_null());
        let vars = &self.vars[model];
        let valid = |vr: u32, x: f64| {
            vars.get(vr).is_some_and(|v| {
                let (min, max) = v.bounds();
                is_real(v) && settable(v, phase) && x.is_finite() && min <= x && x <= max
            })
        };
        let expect = if let Some(e) = shape {
            e
        } else if vrs.iter().zip(&vals).any(|(&vr, &x)| !valid(vr, x)) {
            Expect::refused("unknown, not a Real, not settable now, non-finite or out of range")
        } else {
            Expect::ok()
        };
        // Values before a refused one are set: count them all.
        let touched: Vec<(Variable, f64)> = if shape.is_some() {
            Vec::new()
        } else {
            vrs.iter()
                .zip(&vals)
                .take_while(|(&vr, &x)| valid(vr, x))
                .map(|(&vr, &x)| (*vars.get(vr).expect("a known value reference"), x))
                .collect()
        };
        // SAFETY: c is slot i's live instance; pv is vrs and px vals (both of
        // vrs.len() elements; n may be off by one in a wild call, which the
        // FMU must refuse before reading), or in a wild call NULL on purpose.
        self.checked(i, "SetFloat64", expect, STATUS_WARNING, || unsafe { fmi3SetFloat64(c, pv, vrs.len(), px, n) });
        let m = &mut self.slots[i].m;
        for (v, x) in touched {
            if v.name == "v" {
                m.v = x;
            }
            if v.state.is_some() {
                m.wild = true; // any value: the equations may leave their range
            } else if v.causality == Causality::Input || v.name == "R_load_compression" {
                m.wild |= !sane(&v, x);
            } else {
                m.dirty = true;
            }
        }
    }

    /// fmi3GetInt32, fmi3GetBoolean or fmi3GetString, of the variables of
    /// that type or others, with right or wrong counts.
    fn get_other(&mut self, k: &Call) {
        let Call { i, c, model, .. } = *k;
        let which = self.rng.below(3);
        let (name, pool): (&str, fn(&Vars) -> &Vec<u32>) = match which {
            0 => ("GetInt32", integers),
            1 => ("GetBoolean", booleans),
            _ => ("GetString", strings),
        };
        let vrs = self.vrs_from(model, pool);
        let n = self.count(vrs.len());
        let pv = self.ptr(&vrs);
        let (mut ints, mut bools) = (vec![0i32; n], vec![false; n]);
        let mut texts: Vec<fmi3String> = vec![std::ptr::null(); n];
        let (pi, pb, pt) = (self.mptr(&mut ints), self.mptr(&mut bools), self.mptr(&mut texts));
        let out_null = [pi.is_null(), pb.is_null(), pt.is_null()][which];
        let of_type = pool(&self.vars[model]).clone();
        let expect = match self.shape(vrs.len(), n, pv.is_null() || out_null) {
            Some(e) => e,
            None if vrs.iter().any(|vr| !of_type.contains(vr)) => Expect::refused("unknown value reference or not of this type"),
            None => Expect::ok(),
        };
        // SAFETY: c is slot i's live instance; pv is vrs (vrs.len()
        // elements), pi, pb and pt are ints, bools and texts (n elements
        // each), or in a wild call NULL on purpose or with a wrong n, which
        // the FMU must refuse without dereferencing.
        let s = self.checked(i, name, expect, STATUS_WARNING, || unsafe {
            match which {
                0 => fmi3GetInt32(c, pv, vrs.len(), pi, n),
                1 => fmi3GetBoolean(c, pv, vrs.len(), pb, n),
                _ => fmi3GetString(c, pv, vrs.len(), pt, n),
            }
        });
        if s == OK && which == 2 {
            for p in &texts {
                // SAFETY: non-null (checked first); fmi3GetString returned
                // fmi3OK, so p is a NUL-terminated string the instance keeps
                // until its next fmi3GetString (none in this loop).
                assert!(!p.is_null() && unsafe { std::ffi::CStr::from_ptr(*p) }.to_str().is_ok());
            }
        }
    }

    /// fmi3SetInt32 or fmi3SetString: every such variable is read-only.
    fn set_read_only(&mut self, k: &Call) {
        let Call { i, c, model, .. } = *k;
        let vrs = if self.wild { self.wild_vrs(model) } else { Vec::new() };
        let n = self.count(vrs.len());
        let pv = self.ptr(&vrs);
        let ints: Vec<i32> = (0..n).map(|_| self.rng.next() as i32).collect();
        let texts: Vec<CString> = (0..n).map(|_| CString::new("x").unwrap()).collect();
        let ptrs: Vec<fmi3String> = texts.iter().map(|t| t.as_ptr()).collect();
        let (pi, pt) = (self.ptr(&ints), self.ptr(&ptrs));
        let string = self.rng.chance(0.5);
        let expect = match self.shape(vrs.len(), n, pv.is_null() || if string { pt.is_null() } else { pi.is_null() }) {
            Some(e) => e,
            None if vrs.is_empty() => Expect::ok(),
            None => Expect::refused("no Int32 or String variable is settable"),
        };
        let name = if string { "SetString" } else { "SetInt32" };
        // SAFETY: c is slot i's live instance; pv is vrs (vrs.len()
        // elements), pi and pt are ints and ptrs (to the live CStrings in
        // texts), n elements each, or in a wild call NULL on purpose or with
        // a wrong n, which the FMU must refuse without dereferencing.
        self.checked(i, name, expect, STATUS_WARNING, || unsafe {
            if string {
                fmi3SetString(c, pv, vrs.len(), pt, n)
            } else {
                fmi3SetInt32(c, pv, vrs.len(), pi, n)
            }
        });
    }

    /// fmi3SetBoolean of Boolean parameters, settable now or not.
    fn set_boolean(&mut self, k: &Call) {
        let Call { i, c, model, phase, .. } = *k;
        let vars = &self.vars[model];
        let vrs = if self.wild {
            self.wild_vrs(model)
        } else {
            let pool: Vec<u32> =
                vars.booleans.iter().copied().filter(|&vr| settable(vars.get(vr).expect("a known value reference"), phase)).collect();
            self.some_of(&pool, 3)
        };
        let n = self.count(vrs.len());
        let vals: Vec<bool> = (0..n).map(|_| self.rng.chance(0.5)).collect();
        let (pv, pb) = (self.ptr(&vrs), self.ptr(&vals));
        let shape = self.shape(vrs.len(), n, pv.is_null() || pb.is_null());
        let vars = &self.vars[model];
        let valid = |vr: u32| vars.get(vr).is_some_and(|v| matches!(v.kind, Kind::Boolean { .. }) && settable(v, phase));
        let expect = match shape {
            Some(e) => e,
            None if !vrs.iter().all(|&vr| valid(vr)) => Expect::refused("unknown, not a Boolean or not settable now"),
            None => Expect::ok(),
        };
        let touched = shape.is_none() && vrs.first().is_some_and(|&vr| valid(vr));
        // SAFETY: c is slot i's live instance; pv is vrs (vrs.len()
        // elements), pb vals (n elements), or in a wild call NULL on purpose
        // or with a wrong n, which the FMU must refuse without dereferencing.
        self.checked(i, "SetBoolean", expect, STATUS_WARNING, || unsafe { fmi3SetBoolean(c, pv, vrs.len(), pb, n) });
        if touched {
            self.slots[i].m.dirty = true; // a Boolean parameter changes the physics
        }
    }

    /// A Get or Set of a type no variable has: empty (valid where Get and
    /// Set are allowed), or of wild value references and counts.
    fn absent(&mut self, k: &Call) {
        let Call { i, c, model, .. } = *k;
        let (t, set) = (ABSENT[self.rng.below(ABSENT.len())], self.rng.chance(0.5));
        let vrs = if self.wild { self.wild_vrs(model) } else { Vec::new() };
        let n = self.count(vrs.len());
        // Eight bytes per value: room for the widest type.
        let mut buf = vec![0u64; n];
        let mut sizes = vec![0usize; n];
        let (pv, pb) = (self.ptr(&vrs), self.mptr(&mut buf));
        let expect = match self.shape(vrs.len(), n, pv.is_null() || pb.is_null()) {
            Some(e) => e,
            None if vrs.is_empty() => Expect::ok(),
            None => Expect::refused("no variable of this type"),
        };
        let name = format!("{}{t}", if set { "Set" } else { "Get" });
        let p = pb as *mut c_void;
        let (nr, ps) = (vrs.len(), sizes.as_mut_ptr());
        // SAFETY: c is slot i's live instance; pv is vrs (nr elements); p
        // points to n values of 8 bytes, as many of any type (each at most 8
        // bytes, aligned to 8), ps to n sizes; or in a wild call p is NULL on
        // purpose, or n wrong, which the FMU must refuse without dereferencing.
        self.checked(i, &name, expect, STATUS_WARNING, || unsafe {
            match (t, set) {
                ("Float32", false) => fmi3GetFloat32(c, pv, nr, p.cast(), n),
                ("Int8", false) => fmi3GetInt8(c, pv, nr, p.cast(), n),
                ("UInt8", false) => fmi3GetUInt8(c, pv, nr, p.cast(), n),
                ("Int16", false) => fmi3GetInt16(c, pv, nr, p.cast(), n),
                ("UInt16", false) => fmi3GetUInt16(c, pv, nr, p.cast(), n),
                ("UInt32", false) => fmi3GetUInt32(c, pv, nr, p.cast(), n),
                ("Int64", false) => fmi3GetInt64(c, pv, nr, p.cast(), n),
                ("UInt64", false) => fmi3GetUInt64(c, pv, nr, p.cast(), n),
                ("Binary", false) => fmi3GetBinary(c, pv, nr, ps, p.cast(), n),
                ("Float32", true) => fmi3SetFloat32(c, pv, nr, p.cast(), n),
                ("Int8", true) => fmi3SetInt8(c, pv, nr, p.cast(), n),
                ("UInt8", true) => fmi3SetUInt8(c, pv, nr, p.cast(), n),
                ("Int16", true) => fmi3SetInt16(c, pv, nr, p.cast(), n),
                ("UInt16", true) => fmi3SetUInt16(c, pv, nr, p.cast(), n),
                ("UInt32", true) => fmi3SetUInt32(c, pv, nr, p.cast(), n),
                ("Int64", true) => fmi3SetInt64(c, pv, nr, p.cast(), n),
                ("UInt64", true) => fmi3SetUInt64(c, pv, nr, p.cast(), n),
                _ => fmi3SetBinary(c, pv, nr, ps, p.cast(), n),
            }
        });
    }

    /// fmi3DoStep from the current point with a usual step size; near the
    /// stop time a step to it, one past it, or the end; or wild arguments
    /// and NULL outputs.
    fn do_step(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let near_stop = m.stop.filter(|s| !self.wild && m.time + 1e-2 > *s);
        let (t, h) = match near_stop {
            Some(s) if s - m.time > 1e-9 && self.rng.chance(0.5) => (m.time, s - m.time),
            Some(s) if self.rng.chance(0.5) => (m.time, (s - m.time).max(0.0) + 1e-3),
            Some(_) => return self.terminate(k), // a master ends at the stop time
            None if self.wild => (if self.rng.chance(0.7) { m.time } else { self.rng.real() }, self.rng.step_size()),
            None => (m.time, [1e-3, 1e-3, 1e-3, 1e-3, 1e-4, 2e-3, 1e-2][self.rng.below(7)]),
        };
        let (mut flags, mut last) = ([true; 3], f64::NAN);
        let null = self.wild && self.rng.chance(0.05);
        let scale = |a: f64| 1e-6 * a.abs().max(h.abs());
        let reaches = m.stop.is_some_and(|s| t + h >= s - scale(s));
        let passes = m.stop.is_some_and(|s| t + h > s + scale(s));
        let expect = if null {
            Expect::refused("an output argument is NULL")
        } else if !(h > 0.0 && h.is_finite()) {
            Expect::refused("step size not > 0 and finite")
        } else if t.is_nan() || (t - m.time).abs() > scale(m.time) {
            Expect::refused("currentCommunicationPoint is not the end of the previous step")
        } else if passes {
            Expect::refused("the step passes the stop time")
        } else if t != m.time || m.stop.is_some_and(|s| t + h > s) {
            Expect::maybe("within rounding of the expected time or the stop time")
        } else if m.model_may_fail().is_some() || h > 1e-2 {
            // A step the model can do only partly is an Error (FMI 3.0 has
            // no discarded-step state), expected only where the model was
            // driven out of its range, and for the wild long steps.
            Expect::maybe("a step of a model out of its range, or a long one, may be done only partly")
        } else {
            Expect::ok()
        };
        let f = flags.as_mut_ptr();
        let lp = if null { std::ptr::null_mut() } else { &mut last as *mut f64 };
        // SAFETY: c is slot i's live instance; f points to three flags and
        // lp to a local (or, in a wild call, NULL on purpose, which the FMU
        // must refuse without writing).
        let s = self.checked(i, "DoStep", expect, EVENTS, || unsafe { fmi3DoStep(c, t, h, false, f, f.add(1), f.add(2), lp) });
        let m = &mut self.slots[i].m;
        if s == OK {
            assert_eq!((flags, last), ([false; 3], t + h), "seed {} call {}: fmi3DoStep's outputs", self.seed, self.calls);
            (m.time, m.last_h) = (t + h, h);
            m.stepped(h);
            self.depth.stepped += 1;
            self.depth.to_stop += reaches as usize;
        } else if passes {
            self.depth.past_stop += 1;
        } else if expect.statuses & bit(OK) != 0 {
            m.tainted = true; // done only partly: values may be non-finite
            self.depth.partial += 1;
        }
    }

    /// fmi3GetFMUState into a new slot, or over a state the slot holds.
    fn get_state(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let n = self.slots[i].states.len();
        let reuse = (n > 0 && (n >= MAX_STATES || self.rng.chance(0.2))).then(|| self.rng.below(n));
        let mut s: fmi3FMUState = reuse.map_or(std::ptr::null_mut(), |k| self.slots[i].states[k].0);
        let before = s;
        // SAFETY: c is slot i's live instance; &mut s is a local slot holding
        // NULL or one of the slot's live states, to overwrite.
        let st = self.checked(i, "GetFMUState", Expect::ok(), STATUS_WARNING, || unsafe { fmi3GetFMUState(c, &mut s) });
        let slot = &mut self.slots[i];
        if st == OK {
            assert!(!s.is_null());
            match reuse {
                Some(k) => {
                    assert_eq!(s, before, "the reused state was replaced");
                    slot.states[k].1 = m;
                }
                None => slot.states.push((s, m)),
            }
        } else {
            assert_eq!(s, before, "a refused fmi3GetFMUState changed the pointer");
        }
    }

    /// fmi3SetFMUState of a state of this slot, of another model or
    /// interface, of an FMI 2.0 instance, or of none.
    fn set_state(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let (s, meta) = self.any_state(if self.wild { None } else { Some(model) });
        let expect = match meta {
            None => Expect::refused("the FMU state is NULL"),
            Some((_, None)) => Expect::refused("a state taken through FMI 2.0"),
            Some((other, _)) if other != model => Expect::refused("a state of another model"),
            Some((_, Some(sm))) if sm.interface != m.interface => Expect::refused("a state of an instance of the other interface"),
            Some(_) => Expect::ok(),
        };
        // SAFETY: c is slot i's live instance; s is NULL (refused without
        // dereferencing) or a live state of some slot or FMI 2.0 host (their
        // lists hold only states not yet freed).
        let st = self.checked(i, "SetFMUState", expect, STATUS_WARNING, || unsafe { fmi3SetFMUState(c, s) });
        match (st, meta) {
            (OK, Some((_, Some(sm)))) => {
                self.slots[i].m = sm;
                self.depth.restored += 1;
            }
            (ERROR, Some((_, None))) => self.depth.foreign_refused += 1,
            _ => {}
        }
    }

    /// fmi3FreeFMUState of one of the slot's states.
    fn free_state(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let n = self.slots[i].states.len();
        let k = (n > 0).then(|| self.rng.below(n));
        let mut s = k.map_or(std::ptr::null_mut(), |k| self.slots[i].states[k].0);
        // SAFETY: c is slot i's live instance; &mut s is a local slot holding
        // NULL (a no-op) or one of the slot's live states, removed from its
        // list when freed.
        let st = self.checked(i, "FreeFMUState", Expect::ok(), STATUS_WARNING, || unsafe { fmi3FreeFMUState(c, &mut s) });
        if let (OK, Some(k)) = (st, k) {
            assert!(s.is_null(), "fmi3FreeFMUState left the pointer set");
            self.slots[i].states.swap_remove(k);
        }
    }

    /// fmi3SerializedFMUStateSize and fmi3SerializeFMUState, right or wrong sizes.
    fn serialize(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let (s, meta) = self.any_state(if self.wild { None } else { Some(model) });
        let foreign = |meta: Option<(usize, Option<Mirror>)>| match meta {
            Some((other, Some(sm))) => other != model || sm.interface != m.interface,
            _ => true,
        };
        let expect = match meta {
            None => Expect::refused("the FMU state is NULL"),
            // The standard leaves a state of another instance's model (or
            // standard) undefined here; this FMU serializes it.
            _ if foreign(meta) => Expect::maybe("a state of another model, interface or standard"),
            Some(_) => Expect::ok(),
        };
        let mut n = 0usize;
        // SAFETY: c is slot i's live instance; s is NULL (refused without
        // dereferencing) or a live state; &mut n is a local.
        let st = self.checked(i, "SerializedFMUStateSize", expect, STATUS_WARNING, || unsafe { fmi3SerializedFMUStateSize(c, s, &mut n) });
        if st != OK {
            return;
        }
        let short = self.wild && self.rng.chance(0.2);
        let size = if short { n - 1 } else { n };
        let mut buf = vec![0u8; size];
        let expect = if short {
            Expect::refused("size is not the serialized size")
        } else if foreign(meta) {
            Expect::maybe("a state of another model, interface or standard")
        } else {
            Expect::ok()
        };
        // SAFETY: c and s as above (s non-null: its size was OK); buf holds
        // exactly the size bytes passed (one too few when short, which the
        // FMU must refuse without writing).
        let st =
            self.checked(i, "SerializeFMUState", expect, STATUS_WARNING, || unsafe { fmi3SerializeFMUState(c, s, buf.as_mut_ptr(), size) });
        if let (OK, Some((other, Some(sm)))) = (st, meta) {
            let slot = &mut self.slots[i];
            if slot.bytes.len() < 8 {
                slot.bytes.push((buf, other, sm));
            } else {
                let k = self.rng.below(8);
                slot.bytes[k] = (buf, other, sm);
            }
        }
    }

    /// fmi3DeserializeFMUState of good, truncated, flipped, foreign or FMI 2.0 bytes.
    fn deserialize(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let (b, meta) = self.bytes(model);
        let pb = self.ptr(&b);
        let n = self.slots[i].states.len();
        let reuse = (n > 0 && (n >= MAX_STATES || self.rng.chance(0.2))).then(|| self.rng.below(n));
        let mut s: fmi3FMUState = reuse.map_or(std::ptr::null_mut(), |k| self.slots[i].states[k].0);
        let before = s;
        let expect = match meta {
            _ if pb.is_null() && !b.is_empty() => Expect::refused("serializedState is NULL"),
            None => Expect::refused("not a serialized FMI 3.0 state as written (random, corrupted or taken through FMI 2.0)"),
            Some((other, _)) if other != model => Expect::refused("a serialized state of another model"),
            Some((_, sm)) if sm.interface != m.interface => Expect::refused("a serialized state of the other interface"),
            Some(_) => Expect::ok(),
        };
        // SAFETY: c is slot i's live instance; pb is b (b.len() bytes) or in
        // a wild call NULL on purpose; &mut s is a local slot holding NULL or
        // one of the slot's live states, to overwrite.
        let st =
            self.checked(i, "DeserializeFMUState", expect, STATUS_WARNING, || unsafe { fmi3DeserializeFMUState(c, pb, b.len(), &mut s) });
        let slot = &mut self.slots[i];
        if st == OK {
            self.depth.deserialized += 1;
            let sm = meta.expect("valid bytes").1;
            match reuse {
                Some(k) => {
                    assert_eq!(s, before);
                    slot.states[k].1 = sm;
                }
                None => slot.states.push((s, sm)),
            }
        } else {
            assert_eq!(s, before, "a refused fmi3DeserializeFMUState changed the pointer");
        }
    }

    /// Unknowns and knowns of a derivative: outputs to inputs (Model
    /// Exchange: also state derivatives to states, mixed), 1 to 4 of each,
    /// or wild ones.
    fn derivative_refs(&mut self, model: usize, me: bool) -> (Vec<u32>, Vec<u32>) {
        if self.wild {
            return (self.wild_vrs(model), self.wild_vrs(model));
        }
        let v = &self.vars[model];
        let (mut u, mut k) = (v.outputs.clone(), v.inputs.clone());
        if me {
            u.extend(&v.derivatives);
            k.extend(&v.states);
        }
        (self.some_of(&u, 4), self.some_of(&k, 4))
    }

    /// One derivative call, checked: the adjoint (`adjoint`) or the
    /// directional derivative of `u` to `k` with `seed`; counts as given
    /// (wrong ones refused). The sensitivities if it returned fmi3OK.
    fn derivative(&mut self, k: &Call, adjoint: bool, (u, kn): (&[u32], &[u32]), seed: &[f64]) -> Option<Vec<f64>> {
        let Call { i, c, model, m, .. } = *k;
        let me = m.interface == Interface::ModelExchange;
        let (per_seed, per_sens) = if adjoint { (u.len(), kn.len()) } else { (kn.len(), u.len()) };
        let (n_seed, n_sens) = (seed.len(), self.count(per_sens));
        let mut out = vec![f64::NAN; n_sens];
        let (pu, pk, ps, po) = (self.ptr(u), self.ptr(kn), self.ptr(seed), self.mptr(&mut out));
        let vars = &self.vars[model];
        let init = m.state == State::InitializationMode;
        let counts_right = n_seed == per_seed && n_sens == per_sens;
        let null = (pu.is_null() && !u.is_empty())
            || (pk.is_null() && !kn.is_empty())
            || (ps.is_null() && n_seed > 0)
            || (po.is_null() && n_sens > 0);
        let roles = u.iter().all(|vr| vars.outputs.contains(vr) || (me && vars.derivatives.contains(vr)))
            && kn.iter().all(|vr| vars.inputs.contains(vr) || (me && vars.states.contains(vr)));
        let expect = if !counts_right {
            self.depth.wrong_counts += 1;
            Expect::refused("nSeed or nSensitivity is not the number of knowns or unknowns")
        } else if null {
            Expect::refused("NULL array")
        } else if let Some(unready) = m.unready().filter(|_| !init) {
            unready
        } else if !roles {
            Expect::refused("an unknown that is not a Real output (or state derivative) or a known that is not a Real input (or state)")
        } else if seed.iter().any(|x| !x.is_finite()) {
            Expect::refused("a seed is not finite")
        } else if seed.iter().any(|x| x.abs() > 1e250) {
            Expect::maybe("a seed so large that the result overflows")
        } else if let Some(why) = m.model_may_fail() {
            Expect::maybe(why)
        } else {
            Expect::ok()
        };
        let (name, export) = if adjoint {
            ("GetAdjointDerivative", fmi3GetAdjointDerivative as unsafe extern "C" fn(_, _, _, _, _, _, _, _, _) -> _)
        } else {
            ("GetDirectionalDerivative", fmi3GetDirectionalDerivative as unsafe extern "C" fn(_, _, _, _, _, _, _, _, _) -> _)
        };
        // SAFETY: c is slot i's live instance; pu, pk and ps are u, kn and
        // seed (each with its own length), po out (n_sens elements), or in
        // a wild call NULL on purpose or with a wrong count, which the FMU
        // must refuse without dereferencing.
        let s = self.checked(i, name, expect, STATUS_WARNING, || unsafe { export(c, pu, u.len(), pk, kn.len(), ps, n_seed, po, n_sens) });
        if init && counts_right && !null {
            self.slots[i].m.initialized_by(s);
        }
        self.depth.derivatives += 1;
        (s == OK).then(|| {
            assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: {name} gave {out:?}", self.seed, self.calls);
            out
        })
    }

    /// Rectangular derivatives: a directional or an adjoint one with random
    /// seeds; or row m of the Jacobian by the adjoint with the seed eₘ, then
    /// the directional derivative with a random d, whose element m must be
    /// the row times d.
    fn derivatives(&mut self, k: &Call) {
        let me = k.m.interface == Interface::ModelExchange;
        let (u, kn) = self.derivative_refs(k.model, me);
        let random =
            |f: &mut Fuzz, n: usize| -> Vec<f64> { (0..n).map(|_| if f.wild { f.rng.real() } else { f.rng.uniform(-1.0, 1.0) }).collect() };
        if self.wild || u.is_empty() || self.rng.chance(0.5) {
            let adjoint = self.rng.chance(0.5);
            let n = self.count(if adjoint { u.len() } else { kn.len() });
            let seed = random(self, n);
            self.derivative(k, adjoint, (&u, &kn), &seed);
            return;
        }
        let row_of = self.rng.below(u.len());
        let unit: Vec<f64> = (0..u.len()).map(|j| if j == row_of { 1.0 } else { 0.0 }).collect();
        let Some(row) = self.derivative(k, true, (&u, &kn), &unit) else { return };
        let d = random(self, kn.len());
        let k = Call { m: self.slots[k.i].m, ..*k };
        let Some(column) = self.derivative(&k, false, (&u, &kn), &d) else { return };
        let terms: Vec<f64> = row.iter().zip(&d).map(|(j, d)| j * d).collect();
        let (dual, scale) = (terms.iter().sum::<f64>(), terms.iter().map(|t| t.abs()).sum::<f64>());
        assert!(
            (column[row_of] - dual).abs() <= 1e-9 * scale + f64::MIN_POSITIVE,
            "seed {} call {}: (J·d)[{row_of}] = {} but row·d = {dual} (row {row:?}, d {d:?}, J·d {column:?})",
            self.seed,
            self.calls,
            column[row_of]
        );
        self.depth.dual += 1;
    }

    /// fmi3GetOutputDerivatives of outputs, order 1 or another, right or wrong counts.
    fn output_derivatives(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let vrs = self.vrs_from(model, outputs);
        let order: Vec<i32> = vrs.iter().map(|_| if self.wild { self.rng.below(3) as i32 } else { 1 }).collect();
        let n = self.count(vrs.len());
        let mut out = vec![0.0; n];
        let (pv, po, px) = (self.ptr(&vrs), self.ptr(&order), self.mptr(&mut out));
        let shape = self.shape(vrs.len(), n, pv.is_null() || po.is_null() || px.is_null());
        let vars = &self.vars[model];
        let expect = if let Some(e) = shape {
            e
        } else if self.entries[model].capabilities.max_output_derivative_order == 0 {
            Expect::refused("maxOutputDerivativeOrder = 0: no output derivatives")
        } else if let Some(unready) = m.unready() {
            unready
        } else if !vrs.iter().zip(&order).all(|(vr, &o)| vars.outputs.contains(vr) && o == 1) {
            Expect::refused("not a Real output, or an order other than 1")
        } else if let Some(why) = m.probes_may_fail() {
            Expect::maybe(why)
        } else {
            Expect::ok()
        };
        // SAFETY: c is slot i's live instance; pv and po are vrs and order
        // (vrs.len() elements), px out (n elements), or in a wild call NULL
        // on purpose or with a wrong n, which the FMU must refuse without
        // dereferencing.
        let s = self.checked(i, "GetOutputDerivatives", expect, STATUS_WARNING, || unsafe {
            fmi3GetOutputDerivatives(c, pv, vrs.len(), po, px, n)
        });
        if s == OK {
            assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: {out:?}", self.seed, self.calls);
        }
    }

    /// A function of a feature this FMU does not offer, with well-formed
    /// arguments: refused with the reason in every state.
    fn unoffered(&mut self, k: &Call) {
        let Call { i, c, model, .. } = *k;
        let names: Vec<String> = table3::all().into_iter().filter(|n| table3::unoffered(Interface::ModelExchange, n).is_some()).collect();
        let name = names[self.rng.below(names.len())].clone();
        let vr = self.vars[model].outputs[0];
        // SAFETY: c is slot i's live instance.
        self.checked(i, &name, Expect::refused("not offered"), STATUS_WARNING, || unsafe { call_unoffered(c, &name, vr) });
    }

    /// fmi3EnterEventMode or fmi3EnterContinuousTimeMode (`to_continuous`).
    fn mode_change(&mut self, k: &Call, to_continuous: bool) {
        let Call { i, c, .. } = *k;
        let (name, to) =
            if to_continuous { ("EnterContinuousTimeMode", State::ContinuousTimeMode) } else { ("EnterEventMode", State::EventMode) };
        // SAFETY: c is slot i's live instance; no pointer argument.
        let s = self.checked(i, name, Expect::ok(), STATUS_WARNING, || unsafe {
            if to_continuous {
                fmi3EnterContinuousTimeMode(c)
            } else {
                fmi3EnterEventMode(c)
            }
        });
        if s == OK {
            self.slots[i].m.state = to;
        }
    }

    /// fmi3UpdateDiscreteStates: one update settles the event, re-initialises
    /// no state, changes no nominal and defines no time event.
    fn update_discrete_states(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let (mut flags, mut next) = ([true; 5], f64::NAN);
        let null = self.wild && self.rng.chance(0.2);
        let f = flags.as_mut_ptr();
        let pn = if null { std::ptr::null_mut() } else { &mut next as *mut f64 };
        let expect = if null { Expect::refused("nextEventTime is NULL") } else { Expect::ok() };
        // SAFETY: c is slot i's live instance; f points to five flags, pn to
        // a local or, in a wild call, NULL on purpose, which the FMU must
        // refuse without writing.
        let s = self.checked(i, "UpdateDiscreteStates", expect, STATUS_WARNING, || unsafe {
            fmi3UpdateDiscreteStates(c, f, f.add(1), f.add(2), f.add(3), f.add(4), pn)
        });
        if s == OK {
            assert_eq!(flags, [false; 5], "seed {} call {}: fmi3UpdateDiscreteStates' outputs", self.seed, self.calls);
            self.depth.events += 1;
        }
    }

    /// fmi3CompletedIntegratorStep: no step event, no termination.
    fn completed_integrator_step(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let mut flags = [true; 2];
        let null = self.wild && self.rng.chance(0.2);
        let pe = if null { std::ptr::null_mut() } else { flags.as_mut_ptr() };
        let expect = if null { Expect::refused("enterEventMode is NULL") } else { Expect::ok() };
        let pt = flags[1..].as_mut_ptr();
        // SAFETY: c is slot i's live instance; pe and pt point into a local
        // pair (pe, in a wild call, NULL on purpose, which the FMU must
        // refuse without writing).
        if self.checked(i, "CompletedIntegratorStep", expect, STATUS_WARNING, || unsafe { fmi3CompletedIntegratorStep(c, true, pe, pt) })
            == OK
        {
            assert_eq!(flags, [false; 2], "seed {} call {}", self.seed, self.calls);
        }
    }

    /// fmi3SetTime a little ahead, or at a wild time.
    fn set_time(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let t = if self.wild { self.rng.real() } else { m.time + self.rng.uniform(0.0, 1e-3) };
        let expect = if t.is_finite() { Expect::ok() } else { Expect::refused("time not finite") };
        // SAFETY: c is slot i's live instance; no pointer argument.
        if self.checked(i, "SetTime", expect, STATUS_WARNING, || unsafe { fmi3SetTime(c, t) }) == OK {
            let m = &mut self.slots[i].m;
            m.time = t;
            m.wild |= t.abs() > 1e6;
        }
    }

    /// fmi3SetContinuousStates: the states as read, nudged by a millionth of
    /// their nominals, or wild ones (wrong lengths, NULL, non-finite and
    /// far-off values).
    fn set_continuous_states(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let nx = self.vars[model].states.len();
        let (x, legal) = if self.wild {
            let n = [nx, nx, nx + 1, nx.saturating_sub(1), 0][self.rng.below(5)];
            ((0..n).map(|_| self.rng.real()).collect::<Vec<f64>>(), false)
        } else {
            let Some(mut x) = self.read_vector(k, 0) else { return };
            let nominals = self.read_vector(&Call { m: self.slots[i].m, ..*k }, 3).unwrap_or_else(|| vec![1.0; nx]);
            for (x, n) in x.iter_mut().zip(nominals) {
                *x += n * 1e-6 * self.rng.uniform(-1.0, 1.0);
            }
            (x, true)
        };
        let p = self.ptr(&x);
        let expect = if p.is_null() && !x.is_empty() {
            Expect::refused("continuousStates is NULL")
        } else if x.len() != nx {
            Expect::refused("nContinuousStates is not the number of states")
        } else if x.iter().any(|v| !v.is_finite()) {
            Expect::refused("a state is not finite")
        } else {
            Expect::ok()
        };
        // SAFETY: c is slot i's live instance; p is x (x.len() elements) or,
        // in a wild call, NULL on purpose, which the FMU must refuse without
        // dereferencing.
        if self.checked(i, "SetContinuousStates", expect, STATUS_WARNING, || unsafe { fmi3SetContinuousStates(c, p, x.len()) }) == OK {
            self.slots[i].m.wild |= !legal || m.wild;
        }
    }

    /// One of the vector reads, checked; the values if it returned fmi3OK.
    /// `which`: 0 the states, 1 their derivatives, 2 the event indicators,
    /// 3 the nominals. Wild: wrong lengths and NULL.
    fn read_vector(&mut self, k: &Call, which: usize) -> Option<Vec<f64>> {
        let Call { i, c, model, m, .. } = *k;
        let vars = &self.vars[model];
        let expected = if which == 2 { vars.indicators } else { vars.states.len() };
        let n = if self.wild { [expected, expected, expected + 1, expected.saturating_sub(1), 0][self.rng.below(5)] } else { expected };
        let mut out = vec![f64::NAN; n];
        let p = self.mptr(&mut out);
        let name = ["GetContinuousStates", "GetContinuousStateDerivatives", "GetEventIndicators", "GetNominalsOfContinuousStates"][which];
        let init = m.interface == Interface::ModelExchange
            && m.state == State::InitializationMode
            && which != 3
            && n == expected
            && !(p.is_null() && n > 0);
        let expect = if p.is_null() && n > 0 {
            Expect::refused("NULL array")
        } else if n != expected {
            Expect::refused("the length is not the model's")
        } else if which == 3 {
            Expect::ok()
        } else if init && m.dirty {
            Expect::maybe("initial values: parameters were set, they may be invalid").or(DISCARD)
        } else if m.tainted || m.model_may_fail().is_some() {
            Expect::ok().or(DISCARD)
        } else {
            Expect::ok()
        };
        let export =
            [fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, fmi3GetNominalsOfContinuousStates][which];
        // SAFETY: c is slot i's live instance; p is out (n elements) or, in a
        // wild call, NULL on purpose, which the FMU must refuse without writing.
        let s = self.checked(i, name, expect, STATUS_DISCARD, || unsafe { export(c, p, n) });
        if init {
            self.slots[i].m.initialized_by(s);
        }
        if s != OK {
            return None;
        }
        assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: {name} gave {out:?}", self.seed, self.calls);
        if which == 3 {
            assert!(out.iter().all(|&x| x > 0.0), "seed {} call {}: nominals {out:?}", self.seed, self.calls);
        }
        if which == 1 {
            self.depth.evaluations += 1;
        }
        Some(out)
    }

    /// Mostly the derivatives, as an integrator reads them.
    fn get_vector(&mut self, k: &Call) {
        let which = [0, 1, 1, 1, 1, 2, 2, 3][self.rng.below(8)];
        self.read_vector(k, which);
    }

    /// fmi3GetNumberOfContinuousStates or fmi3GetNumberOfEventIndicators:
    /// the declared numbers.
    fn get_number(&mut self, k: &Call) {
        let Call { i, c, model, .. } = *k;
        let states = self.rng.chance(0.5);
        let (mut n, null) = (usize::MAX, self.wild && self.rng.chance(0.2));
        let p = if null { std::ptr::null_mut() } else { &mut n as *mut usize };
        let expect = if null { Expect::refused("the count's pointer is NULL") } else { Expect::ok() };
        let name = if states { "GetNumberOfContinuousStates" } else { "GetNumberOfEventIndicators" };
        // SAFETY: c is slot i's live instance; p is a local's address or, in
        // a wild call, NULL on purpose, which the FMU must refuse without writing.
        let s = self.checked(i, name, expect, STATUS_WARNING, || unsafe {
            if states {
                fmi3GetNumberOfContinuousStates(c, p)
            } else {
                fmi3GetNumberOfEventIndicators(c, p)
            }
        });
        if s == OK {
            let vars = &self.vars[model];
            assert_eq!(n, if states { vars.states.len() } else { vars.indicators }, "seed {} call {}: {name}", self.seed, self.calls);
        }
    }

    /// Instantiation with good and bad arguments (token, name,
    /// `eventModeUsed`, Scheduled Execution), then a slot freed or added.
    fn churn(&mut self, i: usize) {
        let entry = self.slots[i].entry;
        let good_token = !self.wild || self.rng.chance(0.5);
        let token = CString::new(if good_token { entry.guid() } else { "{nope}" }).unwrap();
        let good_name = !self.wild || self.rng.chance(0.8);
        let names = [c"x", c""];
        let name = if good_name {
            names[0].as_ptr()
        } else if self.rng.chance(0.5) {
            names[1].as_ptr()
        } else {
            std::ptr::null()
        };
        // 0: Co-Simulation, 1: Model Exchange, 2: Co-Simulation with event
        // mode (refused), 3: Scheduled Execution (refused).
        let kind = if self.wild { self.rng.below(4) } else { self.rng.below(2) };
        let log: Box<Log> = Box::default();
        let env = &*log as *const Log as *mut c_void;
        let logger = common::host3::env_logger();
        // SAFETY: name is a static C string or, in a wild call, NULL on
        // purpose (the FMU must refuse it without dereferencing); token is a
        // live CString; env is the boxed Log, which outlives the instance
        // (freed just below if made); no resource path, no intermediate
        // variables, no callbacks but the logger.
        let inst = unsafe {
            match kind {
                0 | 2 => fmi3InstantiateCoSimulation(
                    name,
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    kind == 2,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    logger,
                    None,
                ),
                1 => fmi3InstantiateModelExchange(name, token.as_ptr(), std::ptr::null(), false, false, env, logger),
                _ => fmi3InstantiateScheduledExecution(name, token.as_ptr(), std::ptr::null(), false, false, env, logger, None, None, None),
            }
        };
        self.calls += 1;
        let why = format!("seed {} call {}: instantiation {kind} (token ok {good_token}, name ok {good_name})", self.seed, self.calls);
        if good_token && good_name && kind < 2 {
            assert!(!inst.is_null(), "{why}: no instance");
            assert!(log.lock().unwrap().is_empty(), "{why}: {:?}", log.lock().unwrap());
            // SAFETY: inst is the live instance just made, freed once, here.
            unsafe { fmi3FreeInstance(inst) };
        } else {
            self.depth.bad_instantiations += 1;
            assert!(inst.is_null(), "{why}: an instance for bad arguments");
            assert!(log.lock().unwrap().iter().any(|(s, _)| *s == ERROR), "{why}: no message");
        }
        if self.slots.len() > 1 && self.rng.chance(0.5) {
            self.free_slot(i);
        } else if self.slots.len() < 6 {
            self.new_slot();
        }
    }

    /// Frees every slot and the FMI 2.0 states.
    fn finish(&mut self) {
        while !self.slots.is_empty() {
            self.free_slot(0);
        }
        for f in self.foreign.drain(..) {
            f.host.free_state(f.state);
        }
    }
}

#[test]
fn random_fmi3_call_sequences_follow_the_state_table_and_the_oracle() {
    let seed: u64 = env_number("EHSA_FUZZ_SEED", 1);
    let calls: usize = env_number("EHSA_FUZZ_CALLS", 100_000);
    assert!(calls >= 1000, "EHSA_FUZZ_CALLS={calls}: at least 1000 calls, for the depth checks");
    let started = std::time::Instant::now();
    let mut f = Fuzz::new(seed);
    while f.calls < calls {
        let i = f.rng.below(f.slots.len());
        f.op(i);
    }
    f.finish();
    let (n, s, d) = (f.calls, f.statuses, &f.depth);
    let pct = |k: usize| 100.0 * k as f64 / n as f64;
    eprintln!(
        "fuzz3 seed {seed}: {n} calls in {:.1} s; OK {} ({:.1} %), Warning {} ({:.1} %), Discard {} ({:.1} %), Error {} ({:.1} %), Fatal {}; \
         {} of the table's cells called, {} refused by the state table, {} unoffered, {} wrong counts, {} bad instantiations; {} steps ({} to the stop time, {} past it refused, {} done only partly), \
         {} restores, {} deserializations, {} FMI 2.0 states refused; {} derivatives, {} duality checks; \
         Model Exchange: {} derivative reads, {} event iterations",
        started.elapsed().as_secs_f64(),
        s[0],
        pct(s[0]),
        s[1],
        pct(s[1]),
        s[2],
        pct(s[2]),
        s[3],
        pct(s[3]),
        s[4],
        d.cells.len(),
        d.forbidden,
        d.unoffered,
        d.wrong_counts,
        d.bad_instantiations,
        d.stepped,
        d.to_stop,
        d.past_stop,
        d.partial,
        d.restored,
        d.deserialized,
        d.foreign_refused,
        d.derivatives,
        d.dual,
        d.evaluations,
        d.events
    );
    assert_eq!(s[4], 0);
    // Deep runs that still explore the refused paths.
    assert!(pct(s[3]) < 30.0, "{:.1} % Error: too few legal calls", pct(s[3]));
    assert!(
        d.forbidden > n / 100 && d.unoffered > n / 1000 && s[3] > n / 50,
        "{} forbidden, {} unoffered, {} Errors",
        d.forbidden,
        d.unoffered,
        s[3]
    );
    assert!(
        d.stepped >= n / 50 && d.to_stop >= n / 5000 && d.past_stop >= n / 5000 && d.partial >= n / 5000,
        "{} steps, {} to the stop time, {} past it, {} done only partly",
        d.stepped,
        d.to_stop,
        d.past_stop,
        d.partial
    );
    assert!(
        d.restored > n / 1000 && d.deserialized > n / 1000 && d.foreign_refused >= n / 5000,
        "{} restores, {} deserializations, {} FMI 2.0 states refused",
        d.restored,
        d.deserialized,
        d.foreign_refused
    );
    assert!(d.wrong_counts > n / 1000 && d.dual > n / 1000, "{} wrong counts, {} duality checks", d.wrong_counts, d.dual);
    assert!(d.evaluations >= n / 100 && d.events >= n / 200, "Model Exchange: {} derivative reads, {} events", d.evaluations, d.events);
    assert!(s[1] > 0, "no Warning: {s:?}");
    // Every cell an instance can reach is the walk's to call; a run of the
    // default length reaches nearly all of them (13 states × 70 functions,
    // fatal and fmi3FreeInstance apart: 770).
    if n >= 100_000 {
        assert!(d.cells.len() >= 720, "{} of the table's cells called", d.cells.len());
    }
}
