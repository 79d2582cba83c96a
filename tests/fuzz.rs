//! Seeded random-sequence fuzzing of the C ABI against every model (the
//! absorbers and the quarter car), instantiated for Co-Simulation and for
//! Model Exchange, with an oracle. Most calls are legal ones (chosen among the calls the state table
//! allows in the instance's state, with valid arguments) so that runs go
//! deep: thousands of steps, with FMU states saved, serialized and restored
//! in between. The rest are wild: any call in any state with random
//! arguments (NULL arrays, unknown value references, NaN/inf/huge values,
//! random and mutated bytes for fmi2DeSerializeFMUstate, states of other
//! instances, models and interfaces, bad instantiations, wrong state-vector
//! lengths, non-finite and far-off continuous states).
//!
//! The oracle mirrors each instance from the calls alone: its state in the
//! FMI 2.0 state table of its interface (`common/table.rs`, the tables
//! state_table.rs walks), its clock, and what makes a call fail (the mirror,
//! the generator and the set rules are `common/fuzz.rs`, which fuzz3.rs
//! shares). Every call's status is checked against it:
//! - a call the table forbids is refused: fmi2Error with a message naming
//!   the call and the state (or the interface the call belongs to);
//! - an allowed call returns fmi2OK, or the status documented for it
//!   (fmi2Warning for ignored log categories and input derivatives,
//!   fmi2Discard for a step done only partly and for status kinds that are
//!   not available, fmi2Discard for Model Exchange values the equations
//!   cannot give at states the generator drove out of range, fmi2Error for the input and output derivatives of a
//!   model that declares it has none; a step that reaches a physical limit is fmi2OK and its
//!   event message is logged with fmi2OK), or fmi2Error for a reason the
//!   generator states (an invalid argument it knows it produced, or a model
//!   it drove out of its range); any other status fails the test;
//! - fmi2Fatal never happens; a bad fmi2Instantiate returns NULL, a good one
//!   an instance;
//! - every Error has a message, and every Warning and Discard one where its
//!   log category is on; no call logs a status worse than it returns;
//! - the instance's state after the call is the mirrored one; every Real
//!   read with fmi2OK is finite; no panic reached the guard;
//! - Model Exchange: an event iteration settles at once (no further
//!   iteration asked, no state re-initialised, no time event), a completed
//!   integrator step asks for no event, the nominals are positive.
//!
//! Bounded run: EHSA_FUZZ_CALLS (default 100 000) calls from seed
//! EHSA_FUZZ_SEED (default 1); a value that is not a number fails the test.
//! With --nocapture the run prints its status counts and depth.
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

mod common;

use std::ffi::CString;

use common::fuzz::*;
use common::table::{refusal, Table};
use common::Host;
use ehsa::fmi::exports::*;
use ehsa::fmi::instance::Instance;
use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types::*;
use ehsa::registry::{self, ModelEntry};
use model_description::{value_reference, Causality, Kind, Variable};

struct Slot {
    host: Host,
    entry: &'static ModelEntry,
    model: usize,
    m: Mirror,
    log_on: [bool; 5],
    states: Vec<(fmi2FMUstate, Mirror)>,
    /// Serialized states: bytes, the model index, the state's mirror.
    bytes: Vec<(Vec<u8>, usize, Mirror)>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    Setup,
    Enter,
    Exit,
    Terminate,
    Reset,
    Logging,
    GetReal,
    SetReal,
    GetInteger,
    SetInteger,
    GetBoolean,
    SetBoolean,
    GetString,
    SetString,
    DoStep,
    GetState,
    SetState,
    FreeState,
    Serialize,
    Deserialize,
    DirDerivative,
    InputDerivative,
    OutputDerivative,
    StatusCall,
    CancelStep,
    Churn,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// One of the vector reads: states, derivatives, event indicators, nominals.
    GetVector,
}

/// The operations of Co-Simulation calls only (a Model Exchange instance
/// refuses them), and of Model Exchange calls only.
const CS_OPS: [Op; 5] = [Op::DoStep, Op::InputDerivative, Op::OutputDerivative, Op::StatusCall, Op::CancelStep];
const ME_OPS: [Op; 7] = [
    Op::EnterEventMode,
    Op::NewDiscreteStates,
    Op::EnterContinuousTimeMode,
    Op::CompletedIntegratorStep,
    Op::SetTime,
    Op::SetContinuousStates,
    Op::GetVector,
];

const ALL_OPS: [Op; 33] = [
    Op::Setup,
    Op::Enter,
    Op::Exit,
    Op::Terminate,
    Op::Reset,
    Op::Logging,
    Op::GetReal,
    Op::SetReal,
    Op::GetInteger,
    Op::SetInteger,
    Op::GetBoolean,
    Op::SetBoolean,
    Op::GetString,
    Op::SetString,
    Op::DoStep,
    Op::GetState,
    Op::SetState,
    Op::FreeState,
    Op::Serialize,
    Op::Deserialize,
    Op::DirDerivative,
    Op::InputDerivative,
    Op::OutputDerivative,
    Op::StatusCall,
    Op::CancelStep,
    Op::Churn,
    Op::EnterEventMode,
    Op::NewDiscreteStates,
    Op::EnterContinuousTimeMode,
    Op::CompletedIntegratorStep,
    Op::SetTime,
    Op::SetContinuousStates,
    Op::GetVector,
];

/// Whether a legal call of `op` exists in an instance of `interface`.
fn serves(op: Op, interface: Interface) -> bool {
    match interface {
        Interface::CoSimulation => !ME_OPS.contains(&op),
        Interface::ModelExchange => !CS_OPS.contains(&op),
    }
}

/// Weights of the legal calls in each state: what a master or an
/// integrator does, so that runs go deep (steps between set/get, state
/// derivatives between new times and states, states saved and restored,
/// resets out of the error and terminated states). The calls of the other
/// interface are left out where an instance of one picks ([`serves`]).
fn legal_ops(state: State) -> &'static [(Op, u32)] {
    use Op::*;
    match state {
        State::Instantiated => &[
            (GetVector, 2),
            (Setup, 20),
            (Enter, 40),
            (SetReal, 15),
            (SetBoolean, 2),
            (SetInteger, 1),
            (SetString, 1),
            (InputDerivative, 3),
            (GetState, 3),
            (SetState, 3),
            (FreeState, 2),
            (Serialize, 2),
            (Deserialize, 2),
            (Logging, 2),
            (Reset, 1),
            (Churn, 1),
        ],
        State::InitializationMode => &[
            (Exit, 40),
            (GetVector, 4),
            (SetReal, 15),
            (GetReal, 8),
            (SetBoolean, 2),
            (GetInteger, 1),
            (GetBoolean, 1),
            (GetString, 1),
            (DirDerivative, 1),
            (InputDerivative, 2),
            (GetState, 2),
            (SetState, 2),
            (FreeState, 1),
            (Serialize, 1),
            (Deserialize, 1),
            (Logging, 1),
            (Reset, 1),
        ],
        State::StepComplete => &[
            (DoStep, 120),
            (SetReal, 60),
            (GetReal, 40),
            (InputDerivative, 6),
            (GetInteger, 3),
            (GetBoolean, 3),
            (GetString, 2),
            (StatusCall, 6),
            (GetState, 6),
            (SetState, 6),
            (FreeState, 4),
            (Serialize, 3),
            (Deserialize, 3),
            (OutputDerivative, 2),
            (DirDerivative, 1),
            (Logging, 2),
            (Terminate, 1),
            (Reset, 1),
            (Churn, 1),
        ],
        State::StepFailed => {
            &[(SetState, 10), (Reset, 8), (GetReal, 4), (StatusCall, 3), (Terminate, 2), (GetState, 1), (OutputDerivative, 1)]
        }
        State::Terminated => {
            &[(Reset, 10), (SetState, 6), (GetReal, 3), (StatusCall, 2), (GetVector, 2), (GetState, 1), (Serialize, 1), (Churn, 1)]
        }
        State::Error | State::StepCanceled => {
            &[(Reset, 10), (SetState, 8), (GetReal, 3), (GetVector, 1), (GetState, 1), (Serialize, 1), (DirDerivative, 1)]
        }
        State::EventMode => &[
            (NewDiscreteStates, 40),
            (EnterContinuousTimeMode, 30),
            (SetReal, 12),
            (GetReal, 8),
            (GetVector, 8),
            (EnterEventMode, 2),
            (SetBoolean, 1),
            (GetInteger, 1),
            (GetBoolean, 1),
            (GetString, 1),
            (GetState, 3),
            (SetState, 3),
            (FreeState, 2),
            (Serialize, 2),
            (Deserialize, 2),
            (DirDerivative, 2),
            (Logging, 1),
            (Terminate, 1),
            (Reset, 1),
            (Churn, 1),
        ],
        State::ContinuousTimeMode => &[
            (SetTime, 50),
            (SetContinuousStates, 40),
            (GetVector, 80),
            (SetReal, 30),
            (GetReal, 20),
            (CompletedIntegratorStep, 20),
            (EnterEventMode, 10),
            (DirDerivative, 3),
            (GetState, 3),
            (SetState, 3),
            (FreeState, 2),
            (Serialize, 2),
            (Deserialize, 2),
            (Logging, 1),
            (Terminate, 1),
            (Reset, 1),
            (Churn, 1),
        ],
        State::StepInProgress | State::Fatal => &[(Reset, 1)],
    }
}

/// What an operation on a slot knows of it when it starts.
#[derive(Clone, Copy)]
struct Call {
    /// The slot.
    i: usize,
    /// Its instance.
    c: fmi2Component,
    /// Its model (index into the fuzzer's models).
    model: usize,
    /// The oracle's mirror of the instance before the operation.
    m: Mirror,
    /// Which set rule applies now.
    phase: Phase,
}

struct Fuzz {
    rng: Rng,
    seed: u64,
    table: Table,
    /// Every model, and its variables: `model` indexes both.
    entries: Vec<&'static ModelEntry>,
    vars: Vec<Vars>,
    slots: Vec<Slot>,
    calls: usize,
    statuses: [usize; 5],
    /// Calls the table forbade (all refused).
    forbidden: usize,
    /// Bad instantiations (all NULL).
    bad_instantiations: usize,
    /// Successful deserializations, restores and steps: the run got deep.
    deserialized: usize,
    restored: usize,
    stepped: usize,
    /// Model Exchange: state derivatives read, event iterations settled.
    evaluations: usize,
    events: usize,
    /// The current call draws wild arguments.
    wild: bool,
}

impl Fuzz {
    fn new(seed: u64) -> Fuzz {
        let mut f = Fuzz {
            rng: Rng(seed),
            seed,
            table: Table::new(),
            entries: registry::all().collect(),
            vars: registry::all().map(Vars::of).collect(),
            slots: Vec::new(),
            calls: 0,
            statuses: [0; 5],
            forbidden: 0,
            bad_instantiations: 0,
            deserialized: 0,
            restored: 0,
            stepped: 0,
            evaluations: 0,
            events: 0,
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
            (Host::started_as(entry, "fuzz", interface), Mirror::started(interface))
        } else {
            (Host::new_as(entry, "fuzz", interface), Mirror::instantiated(interface))
        };
        self.slots.push(Slot { host, entry, model, m, log_on: [true; 5], states: Vec::new(), bytes: Vec::new() });
    }

    fn free_slot(&mut self, i: usize) {
        let mut slot = self.slots.swap_remove(i);
        for (mut s, _) in slot.states.drain(..) {
            assert!(self.table.allows(slot.m.interface, slot.m.state, "FreeFMUstate"));
            // SAFETY: slot.host.c is the slot's live instance (its Host is
            // dropped after this loop); &mut s is a local slot holding one of
            // its live states, each freed once, here.
            assert_eq!(unsafe { fmi2FreeFMUstate(slot.host.c, &mut s) }, OK);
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

    /// 1 to 3 value references out of `pool` (none if it is empty).
    fn some_of(&mut self, pool: &[u32]) -> Vec<u32> {
        if pool.is_empty() {
            return Vec::new();
        }
        (0..self.rng.below(3) + 1).map(|_| pool[self.rng.below(pool.len())]).collect()
    }

    /// Value references of a type: legal ones from `pool`, or wild ones.
    fn vrs_from(&mut self, model: usize, pool: fn(&Vars) -> &Vec<u32>) -> Vec<u32> {
        if self.wild {
            self.wild_vrs(model)
        } else {
            let pool = pool(&self.vars[model]).clone();
            self.some_of(&pool)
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

    /// A state of any instance (with its model and mirror), or NULL.
    fn any_state(&mut self, own_model: Option<usize>) -> (fmi2FMUstate, Option<(usize, Mirror)>) {
        let all: Vec<(fmi2FMUstate, usize, Mirror)> = self
            .slots
            .iter()
            .flat_map(|s| s.states.iter().map(move |(p, m)| (*p, s.model, *m)))
            .filter(|(_, model, _)| own_model.is_none_or(|o| o == *model))
            .collect();
        if all.is_empty() || (self.wild && self.rng.chance(0.05)) {
            (std::ptr::null_mut(), None)
        } else {
            let (p, model, m) = all[self.rng.below(all.len())];
            (p, Some((model, m)))
        }
    }

    /// Bytes for fmi2DeSerializeFMUstate and, if they are a serialized
    /// state as written, its model and mirror. Wild: random bytes, or a
    /// serialized state truncated, extended or with 1 to 3 bits flipped
    /// (CRC-32 detects every such change at these lengths), or of another model.
    fn bytes(&mut self, own_model: usize) -> (Vec<u8>, Option<(usize, Mirror)>) {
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

    /// One FMI call on slot `i`, checked against the oracle: `name` in the
    /// state table, `expect` for where it is allowed (`log_category`: where
    /// a Warning or Discard is logged). Returns the status; on Error the
    /// mirror is in the error state.
    fn checked(&mut self, i: usize, name: &str, expect: Expect, log_category: usize, call: impl FnOnce() -> u32) -> u32 {
        let (interface, state) = (self.slots[i].m.interface, self.slots[i].m.state);
        let allowed = self.table.allows(interface, state, name);
        let expect = if allowed { expect } else { Expect::refused("forbidden by the state table") };
        let status = call();
        self.calls += 1;
        let (seed, calls) = (self.seed, self.calls);
        let at = || format!("seed {seed} call {calls}: fmi2{name} in {state:?} ({})", interface.text());
        assert!(status <= FATAL, "{}: invalid status {status}", at());
        self.statuses[status as usize] += 1;
        assert_ne!(status, FATAL, "{}: fmi2Fatal", at());
        let slot = &mut self.slots[i];
        let log: Vec<(u32, String)> = std::mem::take(&mut *slot.host.log.lock().unwrap());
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
        if !allowed {
            self.forbidden += 1;
            let text = refusal(interface, name, state);
            assert!(log.iter().any(|(_, m)| m.contains(&text)), "{}: refusal without '{text}': {log:?}", at());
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
        // this crate that fmi2Instantiate boxed; no FMI call is running, so
        // nothing else accesses it during this read of one field.
        let actual = unsafe { (*(slot.host.c as *mut Instance)).state };
        assert_eq!(actual, slot.m.state, "seed {} call {}: the instance's state is not the oracle's", self.seed, self.calls);
    }

    /// One operation on slot `i` (one or two FMI calls).
    fn op(&mut self, i: usize) {
        self.wild = self.rng.chance(0.2);
        let slot = &self.slots[i];
        let m = slot.m;
        let call = Call { i, c: slot.host.c, model: slot.model, m, phase: Phase::of(m.state, false) };
        let mut op = self.pick_op(m.interface, m.state);
        if op == Op::DoStep && !self.wild && m.stop.is_some_and(|s| m.time + 1e-2 > s) {
            op = Op::Terminate; // a master ends at the stop time
        }
        match op {
            Op::Setup => self.setup(&call),
            Op::Enter => self.enter(&call),
            Op::Exit => self.exit(&call),
            Op::Terminate => self.terminate(&call),
            Op::Reset => self.reset(&call),
            Op::Logging => self.logging(&call),
            Op::GetReal => self.get_real(&call),
            Op::SetReal => self.set_real(&call),
            Op::GetInteger | Op::GetBoolean | Op::GetString => self.get_other(&call, op),
            Op::SetInteger | Op::SetString => self.set_read_only(&call, op),
            Op::SetBoolean => self.set_boolean(&call),
            Op::DoStep => self.do_step(&call),
            Op::GetState => self.get_state(&call),
            Op::SetState => self.set_state(&call),
            Op::FreeState => self.free_state(&call),
            Op::Serialize => self.serialize(&call),
            Op::Deserialize => self.deserialize(&call),
            Op::DirDerivative => self.directional_derivative(&call),
            Op::InputDerivative => self.input_derivative(&call),
            Op::OutputDerivative => self.output_derivative(&call),
            Op::StatusCall => self.status_call(&call),
            Op::CancelStep => self.cancel_step(&call),
            Op::Churn => {
                self.churn(i);
                return;
            }
            Op::EnterEventMode | Op::EnterContinuousTimeMode => self.mode_change(&call, op),
            Op::NewDiscreteStates => self.new_discrete_states(&call),
            Op::CompletedIntegratorStep => self.completed_integrator_step(&call),
            Op::SetTime => self.set_time(&call),
            Op::SetContinuousStates => self.set_continuous_states(&call),
            Op::GetVector => self.get_vector(&call),
        }
        self.check_state(i);
    }

    /// fmi2SetupExperiment with a valid experiment, or wild tolerance, start and stop times.
    fn setup(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let (tol_on, stop_on) = (self.rng.below(2) as i32, self.rng.below(2) as i32);
        let (tol, start, stop) = if self.wild {
            (self.rng.real(), if self.rng.chance(0.8) { 0.0 } else { self.rng.real() }, self.rng.real())
        } else {
            (1e-6, 0.0, self.rng.uniform(1.0, 100.0))
        };
        let valid =
            start.is_finite() && (stop_on == 0 || (stop.is_finite() && stop >= start)) && (tol_on == 0 || (tol.is_finite() && tol > 0.0));
        let expect = if valid { Expect::ok() } else { Expect::refused("invalid tolerance, start or stop time") };
        // SAFETY: c is slot i's live instance; no other pointer argument.
        let s = self
            .checked(i, "SetupExperiment", expect, STATUS_WARNING, || unsafe { fmi2SetupExperiment(c, tol_on, tol, start, stop_on, stop) });
        if s == OK {
            let m = &mut self.slots[i].m;
            (m.start, m.stop, m.rtol) = (start, (stop_on != 0).then_some(stop), (tol_on != 0).then_some(tol));
        }
    }

    /// fmi2EnterInitializationMode.
    fn enter(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        // SAFETY: c is slot i's live instance; no other pointer argument.
        if self.checked(i, "EnterInitializationMode", Expect::ok(), STATUS_WARNING, || unsafe { fmi2EnterInitializationMode(c) }) == OK {
            self.slots[i].m.state = State::InitializationMode;
        }
    }

    /// fmi2ExitInitializationMode: the parameters set since may be invalid together.
    fn exit(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let expect = if m.dirty { Expect::maybe("parameters were set: they may be invalid together") } else { Expect::ok() };
        // The integrated models keep the host's tolerance within
        // [1e-12, 1e-3] and warn (Co-Simulation) where they clamp it.
        let clamped = m.rtol.is_some_and(|r| !(1e-12..=1e-3).contains(&r)) && m.interface == Interface::CoSimulation;
        let expect = if clamped { expect.or(WARNING) } else { expect };
        let in_init = m.state == State::InitializationMode;
        // SAFETY: c is slot i's live instance; no other pointer argument.
        let s = self.checked(i, "ExitInitializationMode", expect, STATUS_WARNING, || unsafe { fmi2ExitInitializationMode(c) });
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

    /// fmi2Terminate.
    fn terminate(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        // SAFETY: c is slot i's live instance; no other pointer argument.
        if self.checked(i, "Terminate", Expect::ok(), STATUS_WARNING, || unsafe { fmi2Terminate(c) }) == OK {
            self.slots[i].m.state = State::Terminated;
        }
    }

    /// fmi2Reset: back to the start values, whatever the state.
    fn reset(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        // SAFETY: c is slot i's live instance; no other pointer argument.
        if self.checked(i, "Reset", Expect::ok(), STATUS_WARNING, || unsafe { fmi2Reset(c) }) == OK {
            let m = &mut self.slots[i].m;
            *m = Mirror::instantiated(m.interface);
        }
    }

    /// fmi2SetDebugLogging with known, unknown and NULL categories.
    fn logging(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let names = [c"logAll", c"logEvents", c"nonsense", c"logStatusError", c"logStatusWarning", c"logStatusDiscard"];
        let picks: Vec<usize> = (0..self.rng.below(3)).map(|_| self.rng.below(names.len())).collect();
        let cats: Vec<fmi2String> = picks.iter().map(|&k| names[k].as_ptr()).collect();
        let on = self.rng.chance(if self.wild { 0.5 } else { 0.9 });
        let p = self.ptr(&cats);
        // The FMU's rule: no categories = all; otherwise only the
        // named ones (logAll: all), unknown names ignored with a warning.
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
        // The FMU configures its logger, then warns under the new setting.
        if !null && self.table.allows(m.interface, m.state, "SetDebugLogging") {
            self.slots[i].log_on = log_on;
        }
        // SAFETY: c is slot i's live instance; p is cats (cats.len() pointers
        // to static C strings) or, in a wild call, NULL on purpose, which the
        // FMU must refuse without dereferencing.
        self.checked(i, "SetDebugLogging", expect, STATUS_WARNING, || unsafe { fmi2SetDebugLogging(c, on as i32, cats.len(), p) });
    }

    /// fmi2GetReal of Reals, or of wild value references and NULL arrays.
    fn get_real(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let vrs = self.vrs_from(model, reals);
        let mut out = vec![0.0; vrs.len()];
        let (pv, po) = (self.ptr(&vrs), self.mptr(&mut out));
        let vars = &self.vars[model];
        let expect = if (pv.is_null() || po.is_null()) && !vrs.is_empty() {
            Expect::refused("NULL array")
        } else if vrs.iter().any(|&vr| !vars.get(vr).is_some_and(is_real)) {
            Expect::refused("unknown value reference or not a Real")
        } else if m.state == State::InitializationMode && m.dirty {
            Expect::maybe("initial unknowns: parameters were set, they may be invalid")
        } else if m.tainted {
            Expect::maybe("a step or initialisation failed: values may be non-finite")
        } else {
            Expect::ok()
        };
        // Model Exchange: the equations at far-off states may give no value.
        let expect = if m.interface == Interface::ModelExchange && (m.tainted || m.model_may_fail().is_some()) {
            expect.or(DISCARD)
        } else {
            expect
        };
        let init = m.state == State::InitializationMode && ((!pv.is_null() && !po.is_null()) || vrs.is_empty());
        // SAFETY: c is slot i's live instance; pv and po are vrs and out, both
        // of vrs.len() elements, or in a wild call NULL on purpose, which the
        // FMU must refuse without dereferencing.
        let s = self.checked(i, "GetReal", expect, STATUS_WARNING, || unsafe { fmi2GetReal(c, pv, vrs.len(), po) });
        if s == OK {
            assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: non-finite value with fmi2OK: {out:?}", self.seed, self.calls);
        }
        if init {
            self.slots[i].m.initialized_by(s);
        }
    }

    /// fmi2SetReal of values in range, or of wild, non-finite and out-of-range ones.
    fn set_real(&mut self, k: &Call) {
        let Call { i, c, model, m, phase } = *k;
        let vars = &self.vars[model];
        let (vrs, vals): (Vec<u32>, Vec<f64>) = if self.wild {
            let vrs = self.wild_vrs(model);
            let vals = vrs.iter().map(|_| self.rng.real()).collect();
            (vrs, vals)
        } else {
            // A master sets inputs and parameters; a state it sets through
            // fmi2SetContinuousStates.
            let pool: Vec<u32> =
                vars.reals.iter().copied().filter(|&vr| vars.get(vr).is_some_and(|v| settable(v, phase) && v.state.is_none())).collect();
            let inputs: Vec<u32> =
                pool.iter().copied().filter(|&vr| vars.get(vr).expect("a known value reference").causality == Causality::Input).collect();
            // Mostly inputs; a parameter now and then.
            let vrs = if self.rng.chance(0.95) { self.some_of(&inputs) } else { self.some_of(&pool) };
            let metas: Vec<Variable> = vrs.iter().map(|&vr| *self.vars[model].get(vr).expect("a known value reference")).collect();
            let vals = metas.iter().map(|v| legal_value(&mut self.rng, v, m.time)).collect();
            (vrs, vals)
        };
        let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
        let vars = &self.vars[model];
        let valid = |vr: u32, x: f64| {
            vars.get(vr).is_some_and(|v| {
                let (min, max) = v.bounds();
                is_real(v) && settable(v, phase) && x.is_finite() && min <= x && x <= max
            })
        };
        let expect = if (pv.is_null() || px.is_null()) && !vrs.is_empty() {
            Expect::refused("NULL array")
        } else if vrs.iter().zip(&vals).any(|(&vr, &x)| !valid(vr, x)) {
            Expect::refused("unknown, not a Real, not settable now, non-finite or out of range")
        } else {
            Expect::ok()
        };
        // Values before a refused one are set: count them all.
        let touched: Vec<(Variable, f64)> = if pv.is_null() || px.is_null() {
            Vec::new()
        } else {
            vrs.iter()
                .zip(&vals)
                .take_while(|(&vr, &x)| valid(vr, x))
                .map(|(&vr, &x)| (*vars.get(vr).expect("a known value reference"), x))
                .collect()
        };
        // SAFETY: c is slot i's live instance; pv and px are vrs and vals, both
        // of vrs.len() elements, or in a wild call NULL on purpose, which the
        // FMU must refuse without dereferencing.
        self.checked(i, "SetReal", expect, STATUS_WARNING, || unsafe { fmi2SetReal(c, pv, vrs.len(), px) });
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

    /// fmi2GetInteger, fmi2GetBoolean or fmi2GetString, of the variables of that type or others.
    fn get_other(&mut self, k: &Call, op: Op) {
        let Call { i, c, model, .. } = *k;
        let (name, pool): (&str, fn(&Vars) -> &Vec<u32>) = match op {
            Op::GetInteger => ("GetInteger", integers),
            Op::GetBoolean => ("GetBoolean", booleans),
            _ => ("GetString", strings),
        };
        let vrs = self.vrs_from(model, pool);
        let pv = self.ptr(&vrs);
        let mut ints = vec![0i32; vrs.len()];
        let mut texts: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        let (pi, pt) = (self.mptr(&mut ints), self.mptr(&mut texts));
        let of_type = pool(&self.vars[model]);
        let out_null = if op == Op::GetString { pt.is_null() } else { pi.is_null() };
        let expect = if (pv.is_null() || out_null) && !vrs.is_empty() {
            Expect::refused("NULL array")
        } else if vrs.iter().any(|vr| !of_type.contains(vr)) {
            Expect::refused("unknown value reference or not of this type")
        } else {
            Expect::ok()
        };
        // SAFETY: c is slot i's live instance; pv, pi and pt are vrs, ints and
        // texts, each of vrs.len() elements, or in a wild call NULL on
        // purpose, which the FMU must refuse without dereferencing.
        let s = self.checked(i, name, expect, STATUS_WARNING, || unsafe {
            match op {
                Op::GetInteger => fmi2GetInteger(c, pv, vrs.len(), pi),
                Op::GetBoolean => fmi2GetBoolean(c, pv, vrs.len(), pi),
                _ => fmi2GetString(c, pv, vrs.len(), pt),
            }
        });
        if s == OK && op == Op::GetString {
            for p in &texts {
                // SAFETY: non-null (checked first); fmi2GetString returned
                // fmi2OK, so p is a NUL-terminated string the instance
                // keeps until its next fmi2GetString (none in this loop).
                assert!(!p.is_null() && unsafe { std::ffi::CStr::from_ptr(*p) }.to_str().is_ok());
            }
        }
        if s == OK && op == Op::GetBoolean {
            assert!(ints.iter().all(|b| *b == fmi2True || *b == fmi2False), "{ints:?}");
        }
    }

    /// fmi2SetInteger or fmi2SetString: every such variable is read-only.
    fn set_read_only(&mut self, k: &Call, op: Op) {
        let Call { i, c, model, .. } = *k;
        let vrs = if self.wild { self.wild_vrs(model) } else { Vec::new() };
        let pv = self.ptr(&vrs);
        let ints: Vec<i32> = vrs.iter().map(|_| self.rng.next() as i32).collect();
        let texts: Vec<CString> = vrs.iter().map(|_| CString::new("x").unwrap()).collect();
        let ptrs: Vec<fmi2String> = texts.iter().map(|t| t.as_ptr()).collect();
        let (pi, pt) = (self.ptr(&ints), self.ptr(&ptrs));
        let name = if op == Op::SetInteger { "SetInteger" } else { "SetString" };
        let expect = if vrs.is_empty() { Expect::ok() } else { Expect::refused("no Integer or String variable is settable") };
        // SAFETY: c is slot i's live instance; pv, pi and pt are vrs, ints and
        // ptrs (to the live CStrings in texts), each of vrs.len() elements, or
        // in a wild call NULL on purpose, which the FMU must refuse without
        // dereferencing.
        self.checked(i, name, expect, STATUS_WARNING, || unsafe {
            if op == Op::SetInteger {
                fmi2SetInteger(c, pv, vrs.len(), pi)
            } else {
                fmi2SetString(c, pv, vrs.len(), pt)
            }
        });
    }

    /// fmi2SetBoolean of Boolean parameters, settable now or not.
    fn set_boolean(&mut self, k: &Call) {
        let Call { i, c, model, phase, .. } = *k;
        let vars = &self.vars[model];
        let vrs = if self.wild {
            self.wild_vrs(model)
        } else {
            let pool: Vec<u32> =
                vars.booleans.iter().copied().filter(|&vr| settable(vars.get(vr).expect("a known value reference"), phase)).collect();
            self.some_of(&pool)
        };
        let vals: Vec<i32> = vrs.iter().map(|_| self.rng.below(2) as i32).collect();
        let (pv, pb) = (self.ptr(&vrs), self.ptr(&vals));
        let vars = &self.vars[model];
        let valid = |vr: u32| vars.get(vr).is_some_and(|v| matches!(v.kind, Kind::Boolean { .. }) && settable(v, phase));
        let expect = if (pv.is_null() || pb.is_null()) && !vrs.is_empty() {
            Expect::refused("NULL array")
        } else if !vrs.iter().all(|&vr| valid(vr)) {
            Expect::refused("unknown, not a Boolean or not settable now")
        } else {
            Expect::ok()
        };
        let touched = !pv.is_null() && !pb.is_null() && vrs.first().is_some_and(|&vr| valid(vr));
        // SAFETY: c is slot i's live instance; pv and pb are vrs and vals, both
        // of vrs.len() elements, or in a wild call NULL on purpose, which the
        // FMU must refuse without dereferencing.
        self.checked(i, "SetBoolean", expect, STATUS_WARNING, || unsafe { fmi2SetBoolean(c, pv, vrs.len(), pb) });
        if touched {
            self.slots[i].m.dirty = true; // a Boolean parameter changes the physics
        }
    }

    /// fmi2DoStep from the current point with a usual step size, or with wild ones.
    fn do_step(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let (t, h) = if self.wild {
            (if self.rng.chance(0.7) { m.time } else { self.rng.real() }, self.rng.step_size())
        } else {
            (m.time, [1e-3, 1e-3, 1e-3, 1e-3, 1e-4, 2e-3, 1e-2][self.rng.below(7)])
        };
        let scale = |a: f64| 1e-6 * a.abs().max(h.abs());
        let expect = if !(h > 0.0 && h.is_finite()) {
            Expect::refused("step size not > 0 and finite")
        } else if t.is_nan() || (t - m.time).abs() > scale(m.time) {
            Expect::refused("currentCommunicationPoint is not the end of the previous step")
        } else if m.stop.is_some_and(|s| t + h > s + scale(s)) {
            Expect::refused("the step passes the stop time")
        } else if t != m.time || m.stop.is_some_and(|s| t + h > s) {
            Expect::maybe("within rounding of the expected time or the stop time").or(DISCARD)
        } else {
            // A physical limit is no warning: the step is OK (its
            // event is logged with OK, which `checked` holds to the
            // status). A step the model can do only partly is a
            // Discard (documented), expected only where the model
            // was driven out of its range, and for the wild long
            // steps.
            let e = Expect::ok();
            if m.model_may_fail().is_some() || h > 1e-2 {
                e.or(DISCARD)
            } else {
                e
            }
        };
        // SAFETY: c is slot i's live instance; no other pointer argument.
        let s = self.checked(i, "DoStep", expect, EVENTS, || unsafe { fmi2DoStep(c, t, h, fmi2False) });
        let m = &mut self.slots[i].m;
        match s {
            OK => {
                (m.time, m.last_h) = (t + h, h);
                m.stepped(h);
                self.stepped += 1;
            }
            DISCARD => (m.state, m.tainted, m.ramp) = (State::StepFailed, true, None),
            _ => {}
        }
    }

    /// fmi2GetFMUstate into a new slot, or over a state the slot holds.
    fn get_state(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        // Into a new state, or now and then over one of ours (the
        // standard lets the FMU reuse it).
        let n = self.slots[i].states.len();
        let reuse = (n > 0 && (n >= MAX_STATES || self.rng.chance(0.2))).then(|| self.rng.below(n));
        let mut s: fmi2FMUstate = reuse.map_or(std::ptr::null_mut(), |k| self.slots[i].states[k].0);
        let before = s;
        // SAFETY: c is slot i's live instance; &mut s is a local slot holding
        // NULL or one of the slot's live states, to overwrite.
        let st = self.checked(i, "GetFMUstate", Expect::ok(), STATUS_WARNING, || unsafe { fmi2GetFMUstate(c, &mut s) });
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
            assert_eq!(s, before, "a refused fmi2GetFMUstate changed the pointer");
        }
    }

    /// fmi2SetFMUstate of a state of this slot, of another model or of none.
    fn set_state(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let (s, meta) = self.any_state(if self.wild { None } else { Some(model) });
        let expect = match meta {
            None => Expect::refused("the FMU state is NULL"),
            Some((other, _)) if other != model => Expect::refused("a state of another model"),
            Some((_, sm)) if sm.interface != m.interface => Expect::refused("a state of an instance of the other interface"),
            Some(_) => Expect::ok(),
        };
        // SAFETY: c is slot i's live instance; s is NULL (refused without
        // dereferencing) or a live state of some slot (every slot's list holds
        // only states not yet freed).
        if self.checked(i, "SetFMUstate", expect, STATUS_WARNING, || unsafe { fmi2SetFMUstate(c, s) }) == OK {
            self.slots[i].m = meta.expect("a state").1;
            self.restored += 1;
        }
    }

    /// fmi2FreeFMUstate of one of the slot's states.
    fn free_state(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let n = self.slots[i].states.len();
        let k = (n > 0).then(|| self.rng.below(n));
        let mut s = k.map_or(std::ptr::null_mut(), |k| self.slots[i].states[k].0);
        // Freeing NULL is a no-op (the standard).
        // SAFETY: c is slot i's live instance; &mut s is a local slot holding
        // NULL or one of the slot's live states, removed from its list when freed.
        let st = self.checked(i, "FreeFMUstate", Expect::ok(), STATUS_WARNING, || unsafe { fmi2FreeFMUstate(c, &mut s) });
        if let (OK, Some(k)) = (st, k) {
            assert!(s.is_null(), "fmi2FreeFMUstate left the pointer set");
            self.slots[i].states.swap_remove(k);
        }
    }

    /// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate, right or wrong sizes.
    fn serialize(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let (s, meta) = self.any_state(if self.wild { None } else { Some(model) });
        let expect = match meta {
            None => Expect::refused("the FMU state is NULL"),
            // The standard leaves a state of another instance's
            // model undefined here; this FMU serializes it.
            Some((other, sm)) if other != model || sm.interface != m.interface => Expect::maybe("a state of another model or interface"),
            Some(_) => Expect::ok(),
        };
        let mut n = 0usize;
        // SAFETY: c is slot i's live instance; s is NULL (refused without
        // dereferencing) or a live state of some slot; &mut n is a local.
        let st = self.checked(i, "SerializedFMUstateSize", expect, STATUS_WARNING, || unsafe { fmi2SerializedFMUstateSize(c, s, &mut n) });
        if st == OK {
            let short = self.wild && self.rng.chance(0.2);
            let size = if short { n - 1 } else { n };
            let mut buf = vec![0u8; size];
            let expect = if short {
                Expect::refused("size is not the serialized size")
            } else if meta.is_some_and(|(other, sm)| other != model || sm.interface != m.interface) {
                Expect::maybe("a state of another model or interface")
            } else {
                Expect::ok()
            };
            // SAFETY: c and s as above (s non-null: its size was OK);
            // buf holds exactly the size bytes passed (one too few
            // when short, which the FMU must refuse without writing).
            let st = self.checked(i, "SerializeFMUstate", expect, STATUS_WARNING, || unsafe {
                fmi2SerializeFMUstate(c, s, buf.as_mut_ptr() as *mut fmi2Byte, size)
            });
            let slot = &mut self.slots[i];
            if let (OK, Some((other, sm))) = (st, meta) {
                if slot.bytes.len() < 8 {
                    slot.bytes.push((buf, other, sm));
                } else {
                    let k = self.rng.below(8);
                    slot.bytes[k] = (buf, other, sm);
                }
            }
        }
    }

    /// fmi2DeSerializeFMUstate of good, truncated, flipped or foreign bytes.
    fn deserialize(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let (b, meta) = self.bytes(model);
        let pb = self.ptr(&b);
        let n = self.slots[i].states.len();
        let reuse = (n > 0 && (n >= MAX_STATES || self.rng.chance(0.2))).then(|| self.rng.below(n));
        let mut s: fmi2FMUstate = reuse.map_or(std::ptr::null_mut(), |k| self.slots[i].states[k].0);
        let before = s;
        let expect = match meta {
            _ if pb.is_null() && !b.is_empty() => Expect::refused("serializedState is NULL"),
            None => Expect::refused("not a serialized state as written (random, truncated, extended or corrupted)"),
            Some((other, _)) if other != model => Expect::refused("a serialized state of another model"),
            Some((_, sm)) if sm.interface != m.interface => Expect::refused("a serialized state of the other interface"),
            Some(_) => Expect::ok(),
        };
        // SAFETY: c is slot i's live instance; pb is b (b.len() bytes) or in a
        // wild call NULL on purpose, which the FMU must refuse without
        // dereferencing; &mut s is a local slot holding NULL or one of the
        // slot's live states, to overwrite.
        let st = self.checked(i, "DeSerializeFMUstate", expect, STATUS_WARNING, || unsafe {
            fmi2DeSerializeFMUstate(c, pb as *const fmi2Byte, b.len(), &mut s)
        });
        let slot = &mut self.slots[i];
        if st == OK {
            self.deserialized += 1;
            let sm = meta.expect("valid bytes").1;
            match reuse {
                Some(k) => {
                    assert_eq!(s, before);
                    slot.states[k].1 = sm;
                }
                None => slot.states.push((s, sm)),
            }
        } else {
            assert_eq!(s, before, "a refused fmi2DeSerializeFMUstate changed the pointer");
        }
    }

    /// fmi2GetDirectionalDerivative of outputs to inputs (Model Exchange:
    /// also of state derivatives, to states), or of wild references.
    fn directional_derivative(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let me = m.interface == Interface::ModelExchange;
        let (u, k) = if me && self.rng.chance(0.5) {
            (self.vrs_from(model, derivatives), self.vrs_from(model, states))
        } else {
            (self.vrs_from(model, outputs), self.vrs_from(model, inputs))
        };
        let dv: Vec<f64> = k.iter().map(|_| if self.wild { self.rng.real() } else { self.rng.uniform(-1.0, 1.0) }).collect();
        let mut out = vec![0.0; u.len()];
        let (pu, pk, pd, po) = (self.ptr(&u), self.ptr(&k), self.ptr(&dv), self.mptr(&mut out));
        let vars = &self.vars[model];
        let init = m.state == State::InitializationMode;
        let null = ((pu.is_null() || po.is_null()) && !u.is_empty()) || ((pk.is_null() || pd.is_null()) && !k.is_empty());
        let expect = if null {
            Expect::refused("NULL array")
        } else if let Some(unready) = m.unready().filter(|_| !init) {
            unready
        } else if !u.iter().all(|vr| vars.outputs.contains(vr) || (me && vars.derivatives.contains(vr)))
            || !k.iter().all(|vr| vars.inputs.contains(vr) || (me && vars.states.contains(vr)))
        {
            Expect::refused("an unknown that is not a Real output (or state derivative) or a known that is not a Real input (or state)")
        } else if dv.iter().any(|x| !x.is_finite()) {
            Expect::refused("dvKnown not finite")
        } else if dv.iter().any(|x| x.abs() > 1e250) {
            Expect::maybe("dvKnown so large that the result overflows")
        } else if let Some(why) = m.model_may_fail() {
            Expect::maybe(why)
        } else {
            Expect::ok()
        };
        // SAFETY: c is slot i's live instance; pu and po are u and out (u.len()
        // elements), pk and pd are k and dv (k.len() elements), any of them
        // in a wild call NULL on purpose, which the FMU must refuse without
        // dereferencing.
        let s = self.checked(i, "GetDirectionalDerivative", expect, STATUS_WARNING, || unsafe {
            fmi2GetDirectionalDerivative(c, pu, u.len(), pk, k.len(), pd, po)
        });
        if s == OK {
            assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: {out:?}", self.seed, self.calls);
        }
        if init && !null {
            self.slots[i].m.initialized_by(s);
        }
    }

    /// fmi2SetRealInputDerivatives of dv/dt, other inputs and orders, or wild values.
    fn input_derivative(&mut self, k: &Call) {
        let Call { i, c, model, phase, .. } = *k;
        let (vrs, order, vals): (Vec<u32>, Vec<i32>, Vec<f64>) = if self.wild {
            let vrs = self.wild_vrs(model);
            let order = vrs.iter().map(|_| self.rng.below(4) as i32 - 1).collect();
            let vals = vrs.iter().map(|_| self.rng.real()).collect();
            (vrs, order, vals)
        } else {
            let v = self.vars[model].inputs[0];
            (vec![v], vec![1], vec![self.rng.uniform(-10.0, 10.0)])
        };
        let (pv, po, px) = (self.ptr(&vrs), self.ptr(&order), self.ptr(&vals));
        let vars = &self.vars[model];
        let v_ref = vars.inputs[0]; // an absorber's v
        let interpolates = self.entries[model].capabilities.can_interpolate_inputs;
        let null = (pv.is_null() || po.is_null() || px.is_null()) && !vrs.is_empty();
        let valid = |(&vr, (&o, &x)): (&u32, (&i32, &f64))| {
            vars.get(vr).is_some_and(|v| settable(v, phase) && is_real(v) && v.causality == Causality::Input)
                && o >= 1
                && x.is_finite()
                && !(vr == v_ref && o == 1 && x.abs() > 1e6)
        };
        let all_valid = vrs.iter().zip(order.iter().zip(&vals)).all(valid);
        let ignored = vrs.iter().zip(&order).any(|(&vr, &o)| vr != v_ref || o != 1);
        let expect = if null {
            Expect::refused("NULL array")
        } else if !interpolates {
            Expect::refused("canInterpolateInputs = false: no input derivatives")
        } else if !all_valid {
            Expect::refused("not a settable Real input, order < 1, value not finite or |dv/dt| > 1e6")
        } else if ignored {
            Expect::only(WARNING, "only dv/dt (order 1) is used: the others are ignored")
        } else {
            Expect::ok()
        };
        let used: Vec<f64> = if null || !interpolates {
            Vec::new()
        } else {
            vrs.iter()
                .zip(order.iter().zip(&vals))
                .take_while(|&e| valid(e))
                .filter(|(&vr, (&o, _))| vr == v_ref && o == 1)
                .map(|(_, (_, &x))| x)
                .collect()
        };
        // SAFETY: c is slot i's live instance; pv, po and px are vrs, order and
        // vals, each of vrs.len() elements, or in a wild call NULL on purpose,
        // which the FMU must refuse without dereferencing.
        self.checked(i, "SetRealInputDerivatives", expect, STATUS_WARNING, || unsafe {
            fmi2SetRealInputDerivatives(c, pv, vrs.len(), po, px)
        });
        let m = &mut self.slots[i].m;
        if let Some(&x) = used.last() {
            m.ramp = Some(x);
        }
        if used.iter().any(|x| x.abs() > 50.0) {
            m.wild = true;
        }
    }

    /// fmi2GetRealOutputDerivatives of outputs, order 1 or another.
    fn output_derivative(&mut self, k: &Call) {
        let Call { i, c, model, m, .. } = *k;
        let vrs = self.vrs_from(model, outputs);
        let order: Vec<i32> = vrs.iter().map(|_| if self.wild { self.rng.below(3) as i32 } else { 1 }).collect();
        let mut out = vec![0.0; vrs.len()];
        let (pv, po, px) = (self.ptr(&vrs), self.ptr(&order), self.mptr(&mut out));
        let vars = &self.vars[model];
        let expect = if (pv.is_null() || po.is_null() || px.is_null()) && !vrs.is_empty() {
            Expect::refused("NULL array")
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
        // SAFETY: c is slot i's live instance; pv, po and px are vrs, order and
        // out, each of vrs.len() elements, or in a wild call NULL on purpose,
        // which the FMU must refuse without dereferencing.
        let s = self.checked(i, "GetRealOutputDerivatives", expect, STATUS_WARNING, || unsafe {
            fmi2GetRealOutputDerivatives(c, pv, vrs.len(), po, px)
        });
        if s == OK {
            assert!(out.iter().all(|x| x.is_finite()), "seed {} call {}: {out:?}", self.seed, self.calls);
        }
    }

    /// The fmi2Get*Status calls, each status kind.
    fn status_call(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let kind = self.rng.below(5) as u32;
        let which = self.rng.below(5);
        let (mut st, mut r, mut i_, mut b, mut s) = (0u32, f64::NAN, 0, 7, std::ptr::null());
        // Only the last successful time and "terminated" are
        // available; this FMU never returns fmi2Pending.
        let available = (which == 1 && kind == fmi2LastSuccessfulTime) || (which == 3 && kind == fmi2Terminated);
        let expect = if available { Expect::ok() } else { Expect::only(DISCARD, "status kind not available") };
        let name = ["GetStatus", "GetRealStatus", "GetIntegerStatus", "GetBooleanStatus", "GetStringStatus"][which];
        // SAFETY: c is slot i's live instance; each call writes one value to a
        // local of its type (st, r, i_, b, s).
        let status = self.checked(i, name, expect, STATUS_DISCARD, || unsafe {
            match which {
                0 => fmi2GetStatus(c, kind, &mut st),
                1 => fmi2GetRealStatus(c, kind, &mut r),
                2 => fmi2GetIntegerStatus(c, kind, &mut i_),
                3 => fmi2GetBooleanStatus(c, kind, &mut b),
                _ => fmi2GetStringStatus(c, kind, &mut s),
            }
        });
        if status == OK && which == 1 {
            // Between steps, the end of the last one (after a
            // Discard, the time up to which the step was done).
            assert!(r.is_finite() && (m.state != State::StepComplete || r == m.time), "last successful time {r}, mirror {m:?}");
        }
        if status == OK && which == 3 {
            assert_eq!(b, fmi2False);
        }
    }

    /// fmi2CancelStep, which the state table refuses everywhere (steps are synchronous).
    fn cancel_step(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        // Steps are synchronous: never in "step in progress", so
        // the table refuses this everywhere.
        // SAFETY: c is slot i's live instance; no other pointer argument.
        self.checked(i, "CancelStep", Expect::ok(), STATUS_WARNING, || unsafe { fmi2CancelStep(c) });
    }

    /// fmi2EnterEventMode or fmi2EnterContinuousTimeMode.
    fn mode_change(&mut self, k: &Call, op: Op) {
        let Call { i, c, .. } = *k;
        let (name, to) = if op == Op::EnterEventMode {
            ("EnterEventMode", State::EventMode)
        } else {
            ("EnterContinuousTimeMode", State::ContinuousTimeMode)
        };
        // SAFETY: c is slot i's live instance; no other pointer argument.
        let s = self.checked(i, name, Expect::ok(), STATUS_WARNING, || unsafe {
            if op == Op::EnterEventMode {
                fmi2EnterEventMode(c)
            } else {
                fmi2EnterContinuousTimeMode(c)
            }
        });
        if s == OK {
            self.slots[i].m.state = to;
        }
    }

    /// fmi2NewDiscreteStates: every discrete state is a function of the
    /// continuous ones, so one update settles the event, re-initialises no
    /// state and defines no time event.
    fn new_discrete_states(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let mut info = fmi2EventInfo { newDiscreteStatesNeeded: 7, nextEventTime: f64::NAN, ..Default::default() };
        let p = if self.wild && self.rng.chance(0.2) { std::ptr::null_mut() } else { &mut info as *mut fmi2EventInfo };
        let expect = if p.is_null() { Expect::refused("eventInfo is NULL") } else { Expect::ok() };
        // SAFETY: c is slot i's live instance; p is a local's address or, in
        // a wild call, NULL on purpose, which the FMU must refuse without writing.
        if self.checked(i, "NewDiscreteStates", expect, STATUS_WARNING, || unsafe { fmi2NewDiscreteStates(c, p) }) == OK {
            let flags = [
                info.newDiscreteStatesNeeded,
                info.terminateSimulation,
                info.nominalsOfContinuousStatesChanged,
                info.valuesOfContinuousStatesChanged,
                info.nextEventTimeDefined,
            ];
            assert_eq!(flags, [fmi2False; 5], "seed {} call {}: {info:?}", self.seed, self.calls);
            self.events += 1;
        }
    }

    /// fmi2CompletedIntegratorStep: no step event, no termination.
    fn completed_integrator_step(&mut self, k: &Call) {
        let Call { i, c, .. } = *k;
        let (mut enter, mut terminate) = (7, 7);
        let null = self.wild && self.rng.chance(0.2);
        let (pe, pt) =
            if null { (std::ptr::null_mut(), &mut terminate as *mut i32) } else { (&mut enter as *mut i32, &mut terminate as *mut i32) };
        let expect = if null { Expect::refused("enterEventMode is NULL") } else { Expect::ok() };
        // SAFETY: c is slot i's live instance; pe and pt are locals' addresses
        // or, in a wild call, pe NULL on purpose, which the FMU must refuse
        // without writing.
        if self.checked(i, "CompletedIntegratorStep", expect, STATUS_WARNING, || unsafe { fmi2CompletedIntegratorStep(c, 1, pe, pt) }) == OK
        {
            assert_eq!((enter, terminate), (fmi2False, fmi2False), "seed {} call {}", self.seed, self.calls);
        }
    }

    /// fmi2SetTime a little ahead, or at a wild time.
    fn set_time(&mut self, k: &Call) {
        let Call { i, c, m, .. } = *k;
        let t = if self.wild { self.rng.real() } else { m.time + self.rng.uniform(0.0, 1e-3) };
        let expect = if t.is_finite() { Expect::ok() } else { Expect::refused("time not finite") };
        // SAFETY: c is slot i's live instance; no other pointer argument.
        if self.checked(i, "SetTime", expect, STATUS_WARNING, || unsafe { fmi2SetTime(c, t) }) == OK {
            let m = &mut self.slots[i].m;
            m.time = t;
            m.wild |= t.abs() > 1e6;
        }
    }

    /// fmi2SetContinuousStates: the states as read, nudged by a millionth
    /// of their nominals (an integrator's trial), or wild ones: wrong
    /// lengths, NULL, non-finite and far-off values.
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
            Expect::refused("x is NULL")
        } else if x.len() != nx {
            Expect::refused("nx is not the number of states")
        } else if x.iter().any(|v| !v.is_finite()) {
            Expect::refused("a state is not finite")
        } else {
            Expect::ok()
        };
        // SAFETY: c is slot i's live instance; p is x (x.len() elements) or,
        // in a wild call, NULL on purpose, which the FMU must refuse without
        // dereferencing.
        if self.checked(i, "SetContinuousStates", expect, STATUS_WARNING, || unsafe { fmi2SetContinuousStates(c, p, x.len()) }) == OK {
            self.slots[i].m.wild |= !legal || m.wild;
        }
    }

    /// One of the vector reads, checked; the values if it returned fmi2OK.
    /// `which`: 0 the states, 1 their derivatives, 2 the event indicators,
    /// 3 the nominals. Wild: wrong lengths and NULL.
    fn read_vector(&mut self, k: &Call, which: usize) -> Option<Vec<f64>> {
        let Call { i, c, model, m, .. } = *k;
        let vars = &self.vars[model];
        let expected = if which == 2 { vars.indicators } else { vars.states.len() };
        let n = if self.wild { [expected, expected, expected + 1, expected.saturating_sub(1), 0][self.rng.below(5)] } else { expected };
        let mut out = vec![f64::NAN; n];
        let p = self.mptr(&mut out);
        let name = ["GetContinuousStates", "GetDerivatives", "GetEventIndicators", "GetNominalsOfContinuousStates"][which];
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
        let export = [fmi2GetContinuousStates, fmi2GetDerivatives, fmi2GetEventIndicators, fmi2GetNominalsOfContinuousStates][which];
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
            self.evaluations += 1;
        }
        Some(out)
    }

    /// Mostly the derivatives, as an integrator reads them.
    fn get_vector(&mut self, k: &Call) {
        let which = [0, 1, 1, 1, 1, 2, 2, 3][self.rng.below(8)];
        self.read_vector(k, which);
    }

    /// Instantiation with good and bad arguments, then a slot freed or added.
    fn churn(&mut self, i: usize) {
        let entry = self.slots[i].entry;
        let good_guid = !self.wild || self.rng.chance(0.5);
        let guid = CString::new(if good_guid { entry.guid() } else { "{nope}" }).unwrap();
        let good_kind = !self.wild || self.rng.chance(0.5);
        let kind = if good_kind { [fmi2CoSimulation, fmi2ModelExchange][self.rng.below(2)] } else { [2, 7, u32::MAX][self.rng.below(3)] };
        let names = [c"x", c""];
        let good_name = !self.wild || self.rng.chance(0.8);
        let name = if good_name {
            names[0].as_ptr()
        } else if self.rng.chance(0.5) {
            names[1].as_ptr()
        } else {
            std::ptr::null()
        };
        let log: Box<common::Log> = Box::default();
        let funcs = fmi2CallbackFunctions {
            logger: common::env_logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const common::Log as *mut std::ffi::c_void,
        };
        // SAFETY: name is a static C string or, in a wild call, NULL on
        // purpose (the FMU must refuse it without dereferencing); guid is a
        // live CString; funcs and the Log its environment points to are
        // locals that outlive the instance (freed just below if made); the
        // resource location may be NULL (the FMU ignores it).
        let inst = unsafe { fmi2Instantiate(name, kind, guid.as_ptr(), std::ptr::null(), &funcs, 0, 0) };
        self.calls += 1;
        let why = format!(
            "seed {} call {}: fmi2Instantiate (GUID ok {good_guid}, type ok {good_kind}, name ok {good_name})",
            self.seed, self.calls
        );
        if good_guid && good_kind && good_name {
            assert!(!inst.is_null(), "{why}: no instance");
            assert!(log.lock().unwrap().is_empty(), "{why}: {:?}", log.lock().unwrap());
            // SAFETY: inst is the live instance just created, freed once, here.
            unsafe { fmi2FreeInstance(inst) };
        } else {
            self.bad_instantiations += 1;
            assert!(inst.is_null(), "{why}: an instance for bad arguments");
            assert!(log.lock().unwrap().iter().any(|(s, _)| *s == ERROR), "{why}: no message");
        }
        if self.slots.len() > 1 && self.rng.chance(0.5) {
            self.free_slot(i);
        } else if self.slots.len() < 6 {
            self.new_slot();
        }
    }
}

#[test]
fn random_call_sequences_follow_the_state_table_and_the_oracle() {
    let seed: u64 = env_number("EHSA_FUZZ_SEED", 1);
    let calls: usize = env_number("EHSA_FUZZ_CALLS", 100_000);
    assert!(calls >= 1000, "EHSA_FUZZ_CALLS={calls}: at least 1000 calls, for the depth checks");
    let started = std::time::Instant::now();
    let mut f = Fuzz::new(seed);
    while f.calls < calls {
        let i = f.rng.below(f.slots.len());
        f.op(i);
    }
    while !f.slots.is_empty() {
        f.free_slot(0);
    }
    let n = f.calls;
    let s = f.statuses;
    let pct = |k: usize| 100.0 * k as f64 / n as f64;
    eprintln!(
        "fuzz seed {seed}: {n} calls in {:.1} s; OK {} ({:.1} %), Warning {} ({:.1} %), Discard {} ({:.1} %), Error {} ({:.1} %), Fatal {}; \
         {} refused by the state table, {} bad instantiations; {} steps, {} restores, {} deserializations; \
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
        f.forbidden,
        f.bad_instantiations,
        f.stepped,
        f.restored,
        f.deserialized,
        f.evaluations,
        f.events
    );
    assert_eq!(s[4], 0);
    // Deep runs that still explore the refused paths.
    assert!(pct(s[3]) < 30.0, "{:.1} % Error: too few legal calls", pct(s[3]));
    assert!(f.forbidden > n / 100 && s[3] > n / 50, "{} forbidden calls, {} Errors: too few refusals", f.forbidden, s[3]);
    assert!(f.stepped >= n / 50, "{} steps in {n} calls: not deep", f.stepped);
    assert!(f.restored > n / 1000 && f.deserialized > n / 1000, "{} restores, {} deserializations", f.restored, f.deserialized);
    assert!(f.evaluations >= n / 100 && f.events >= n / 200, "Model Exchange: {} derivative reads, {} events", f.evaluations, f.events);
    assert!(s[1] > 0 && s[2] > 0, "no Warning or no Discard: {s:?}");
}
