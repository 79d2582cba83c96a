//! What both fuzzers (fuzz.rs through the fmi2* exports, fuzz3.rs through
//! the fmi3* ones) share: the seeded generator, the expected statuses, the
//! variables of each model sorted for the generator, the set rules, and
//! the oracle's mirror of an instance (the model's side of it, which the
//! two standards share: one library serves both).
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

use ehsa::fmi::state::{Interface, State};
use ehsa::fmi::types::Status;
use ehsa::registry::ModelEntry;
use model_description::{index_of, value_reference, Causality, Initial, Kind, Variability, Variable};

pub const OK: u32 = Status::Ok as u32;
pub const WARNING: u32 = Status::Warning as u32;
pub const DISCARD: u32 = Status::Discard as u32;
pub const ERROR: u32 = Status::Error as u32;
pub const FATAL: u32 = Status::Fatal as u32;

/// Logger categories, in the order of the FMU's LOG_CATEGORIES.
pub const CATEGORIES: [&str; 5] = ["logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal"];
pub const EVENTS: usize = 0;
pub const STATUS_WARNING: usize = 1;
pub const STATUS_DISCARD: usize = 2;

pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() > 1.0 - p
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn real(&mut self) -> f64 {
        const SPECIAL: [f64; 12] = [0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 30.0, 0.1, 1e-3];
        match self.below(4) {
            0 => SPECIAL[self.below(SPECIAL.len())],
            1 => f64::from_bits(self.next()),
            _ => (self.unit() - 0.5) * 10f64.powi(self.below(8) as i32 - 3),
        }
    }
    pub fn step_size(&mut self) -> f64 {
        [1e-3, 1e-3, 1e-4, 1e-2, 0.0, -1e-3, f64::NAN, 1e-9, 10.0][self.below(9)]
    }
}

/// When a set happens, as the standard's set rules tell them apart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Before initialisation ends.
    Setup,
    /// Between steps, and in FMI 2.0's event mode.
    Running,
    /// FMI 3.0's event mode (Model Exchange).
    Event3,
    /// Model Exchange's continuous-time mode.
    Continuous,
}

impl Phase {
    /// The rule of `state` in FMI 2.0 (`fmi3` false) or FMI 3.0.
    pub fn of(state: State, fmi3: bool) -> Phase {
        match state {
            State::EventMode if fmi3 => Phase::Event3,
            State::StepComplete | State::EventMode => Phase::Running,
            State::ContinuousTimeMode => Phase::Continuous,
            _ => Phase::Setup,
        }
    }
}

/// The standard's rule for which variables may be set (FMI 2.0 §3.2.3 and
/// §4.2.4, the notes on the state tables; FMI 3.0's conditions of
/// Set{VariableType} per state): inputs always (in continuous time,
/// continuous ones); before initialisation ends, variables with an exact or
/// approx start value; between steps and in event mode, tunable
/// parameters; in continuous time (and in FMI 3.0's event mode, where none
/// is re-initialised by the FMU) the continuous states too. Never a
/// constant or a computed variable.
pub fn settable(v: &Variable, phase: Phase) -> bool {
    let writable = matches!(v.causality, Causality::Parameter | Causality::Input) && v.variability != Variability::Constant;
    let input = v.causality == Causality::Input;
    match phase {
        Phase::Setup => writable && (input || matches!(v.initial, Some(Initial::Exact | Initial::Approx))),
        Phase::Running => writable && (input || v.variability == Variability::Tunable),
        Phase::Event3 => (writable && (input || v.variability == Variability::Tunable)) || v.state.is_some(),
        Phase::Continuous => (writable && input && v.variability == Variability::Continuous) || v.state.is_some(),
    }
}

pub fn reals(v: &Vars) -> &Vec<u32> {
    &v.reals
}
pub fn integers(v: &Vars) -> &Vec<u32> {
    &v.integers
}
pub fn booleans(v: &Vars) -> &Vec<u32> {
    &v.booleans
}
pub fn strings(v: &Vars) -> &Vec<u32> {
    &v.strings
}
pub fn inputs(v: &Vars) -> &Vec<u32> {
    &v.inputs
}
pub fn outputs(v: &Vars) -> &Vec<u32> {
    &v.outputs
}
pub fn states(v: &Vars) -> &Vec<u32> {
    &v.states
}
pub fn derivatives(v: &Vars) -> &Vec<u32> {
    &v.derivatives
}

pub fn is_real(v: &Variable) -> bool {
    matches!(v.kind, Kind::Real { .. })
}

/// What the oracle knows of one instance (and of each FMU state taken of
/// it: a state restores all of it).
#[derive(Clone, Copy, Debug)]
pub struct Mirror {
    /// The interface of the instance (kept by a reset, refused across by a restore).
    pub interface: Interface,
    pub state: State,
    pub start: f64,
    pub stop: Option<f64>,
    /// The relative tolerance of fmi2SetupExperiment, if defined.
    pub rtol: Option<f64>,
    /// The current communication point.
    pub time: f64,
    /// The model's last initialisation succeeded (derivatives need it);
    /// None: not known (a call that fails for two reasons at once).
    pub ready: Option<bool>,
    /// A parameter was set since the last reset: the parameter set may be
    /// invalid, so initialisation may be refused and steps may fail.
    pub dirty: bool,
    /// An initialisation failed or a step was discarded: values may be non-finite.
    pub tainted: bool,
    /// Inputs (or an input derivative) outside the ranges of the legal
    /// generator were set: the model may be driven out of its range.
    pub wild: bool,
    /// Size of the last step (1 ms before the first, as the FMU assumes):
    /// derivatives probe with steps of this size.
    pub last_h: f64,
    /// The velocity input as set, and the dv/dt pending for the next step.
    pub v: f64,
    pub ramp: Option<f64>,
    /// The adapter's acceleration estimate: (v, h) of the previous step,
    /// and (a, h, a of the step before, v at its end) of the last one.
    pub prev: Option<(f64, f64)>,
    pub last: Option<(f64, f64, f64, f64)>,
}

impl Mirror {
    pub fn instantiated(interface: Interface) -> Mirror {
        Mirror {
            interface,
            state: State::Instantiated,
            start: 0.0,
            stop: None,
            rtol: None,
            time: 0.0,
            ready: Some(false),
            dirty: false,
            tainted: false,
            wild: false,
            last_h: 1e-3,
            v: 0.0,
            ramp: None,
            prev: None,
            last: None,
        }
    }

    pub fn started(interface: Interface) -> Mirror {
        Mirror { state: after_initialization(interface), ready: Some(true), ..Mirror::instantiated(interface) }
    }

    /// After a call in initialization mode that initialises the model
    /// first (fmi2GetReal, fmi2GetDirectionalDerivative) and returned `s`:
    /// without parameters set, the initialisation succeeded whatever the
    /// call did next; with them, an Error may be either's.
    pub fn initialized_by(&mut self, s: u32) {
        if s == OK || !self.dirty {
            (self.ready, self.tainted, self.last_h, self.prev, self.last) = (Some(true), false, 1e-3, None, None);
        } else {
            (self.ready, self.tainted) = (None, true);
        }
    }

    /// A step of `h` done: the adapter's acceleration estimate (the
    /// master's dv/dt, else the backward difference of the velocity).
    pub fn stepped(&mut self, h: f64) {
        let v0 = self.v;
        let a = match self.ramp.take() {
            Some(s) => {
                self.v = v0 + s * h;
                s
            }
            None => self.prev.map_or(0.0, |(vp, hp)| (v0 - vp) / hp),
        };
        let a_before = self.last.map_or(a, |l| l.0);
        (self.prev, self.last) = (Some((v0, h)), Some((a, h, a_before, self.v)));
    }

    /// Why fmi2GetRealOutputDerivatives' probe steps may fail: they continue
    /// the last step's acceleration and its rate, and an input jump makes
    /// them extrapolate the velocity far out of the drive's range.
    pub fn probes_may_fail(&self) -> Option<&'static str> {
        let (a, h, a_before, mut v) = self.last.unwrap_or((0.0, 1e-3, 0.0, self.v));
        let jerk = (a - a_before) / h;
        for j in 0..3 {
            v += (a + jerk * (j as f64 + 1.5) * h).clamp(-1e6, 1e6) * h;
            if v.is_nan() || v.abs() > 5.0 {
                return Some("the probe steps extrapolate the velocity beyond 5 m/s");
            }
        }
        self.model_may_fail()
    }

    /// What the derivative calls, which probe a validly initialised model,
    /// must return if the model may not be one; None if it is.
    pub fn unready(&self) -> Option<Expect> {
        match self.ready {
            Some(true) => None,
            Some(false) => Some(Expect::refused("the model has not been initialised successfully")),
            None => Some(Expect::maybe("the model's initialisation may have failed")),
        }
    }

    /// Why a model-dependent computation (a trial or probe step, an
    /// overflow) may fail in this instance, if it may.
    pub fn model_may_fail(&self) -> Option<&'static str> {
        if self.dirty {
            Some("parameters were set: the model may be out of its range")
        } else if self.tainted {
            Some("a step or initialisation failed: values may be non-finite")
        } else if self.wild {
            Some("inputs out of the sane range were set: the model may fail")
        } else if self.last_h > 1e-2 {
            Some("the last step was long: probe steps of its size may leave the model's range")
        } else {
            None
        }
    }
}

/// The state fmi2ExitInitializationMode enters: step complete, or Model
/// Exchange's event mode (FMI 2.0 §3.2.3).
pub fn after_initialization(interface: Interface) -> State {
    match interface {
        Interface::CoSimulation => State::StepComplete,
        Interface::ModelExchange => State::EventMode,
    }
}

/// The statuses a call may return, and why an Error would be right.
#[derive(Clone, Copy, Debug)]
pub struct Expect {
    /// Bit s set: status s is acceptable.
    pub statuses: u8,
    pub why: &'static str,
}

pub fn bit(s: u32) -> u8 {
    1 << s
}

impl Expect {
    pub fn ok() -> Expect {
        Expect { statuses: bit(OK), why: "valid call" }
    }
    pub fn only(s: u32, why: &'static str) -> Expect {
        Expect { statuses: bit(s), why }
    }
    pub fn refused(why: &'static str) -> Expect {
        Expect::only(ERROR, why)
    }
    /// Success, or Error for `why`.
    pub fn maybe(why: &'static str) -> Expect {
        Expect { statuses: bit(OK) | bit(ERROR), why }
    }
    pub fn or(mut self, s: u32) -> Expect {
        self.statuses |= bit(s);
        self
    }
}

/// The variables of one model, sorted by what the generator needs.
pub struct Vars {
    pub all: Vec<Variable>,
    pub reals: Vec<u32>,
    pub integers: Vec<u32>,
    pub booleans: Vec<u32>,
    pub strings: Vec<u32>,
    pub inputs: Vec<u32>,
    pub outputs: Vec<u32>,
    /// Model Exchange: the continuous states and their derivatives, in
    /// state order, and the number of event indicators.
    pub states: Vec<u32>,
    pub derivatives: Vec<u32>,
    pub indicators: usize,
}

impl Vars {
    pub fn of(entry: &ModelEntry) -> Vars {
        let all = (entry.variables)();
        let pick = |f: &dyn Fn(&Variable) -> bool| (0..all.len()).filter(|&i| f(&all[i])).map(value_reference).collect::<Vec<u32>>();
        Vars {
            reals: pick(&is_real),
            integers: pick(&|v| matches!(v.kind, Kind::Integer { .. })),
            booleans: pick(&|v| matches!(v.kind, Kind::Boolean { .. })),
            strings: pick(&|v| matches!(v.kind, Kind::String { .. })),
            inputs: pick(&|v| is_real(v) && v.causality == Causality::Input),
            outputs: pick(&|v| is_real(v) && v.causality == Causality::Output),
            states: pick(&|v| v.state.is_some()),
            derivatives: pick(&|v| v.derivative_of.is_some()),
            indicators: all.iter().filter(|v| v.indicator).count(),
            all: all.to_vec(),
        }
    }

    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.all.get(index_of(vr)?)
    }
}

/// Inputs within these ranges keep the model in its range (the legal
/// generator's), for the absorbers' common inputs and tunable load, and the
/// quarter car's inputs.
pub fn sane(v: &Variable, x: f64) -> bool {
    match v.name {
        "v" => x.abs() <= 2.0,
        "R_load" => (0.5..=1e4).contains(&x),
        "R_load_compression" => x == 0.0 || (0.5..=1e4).contains(&x),
        "F_absorber" => x.abs() <= 2e4,
        "z_road" => x.abs() <= 0.1,
        _ => false,
    }
}

/// FMU states an instance keeps at most (then a new one overwrites one).
pub const MAX_STATES: usize = 16;
/// A number from the environment, or `default` if the variable is unset;
/// anything else fails the test (a typo must not silently run the defaults).
pub fn env_number<T: std::str::FromStr>(name: &str, default: T) -> T
where
    T::Err: std::fmt::Display,
{
    match std::env::var(name) {
        Err(std::env::VarError::NotPresent) => default,
        Err(e) => panic!("{name}: {e}"),
        Ok(s) => s.trim().parse().unwrap_or_else(|e| panic!("{name}={s:?} is not a valid number: {e}")),
    }
}

/// A legal value for a settable Real at time `t`: the velocity of a 2 Hz
/// drive with a little noise (a master's smooth input; for the car the
/// absorber force), the load and the road in their sane ranges, parameters
/// near their start value within their bounds.
pub fn legal_value(rng: &mut Rng, v: &Variable, t: f64) -> f64 {
    match v.name {
        "v" => 0.5 * (4.0 * std::f64::consts::PI * t).sin() + rng.uniform(-0.01, 0.01),
        "F_absorber" => 1e4 * (4.0 * std::f64::consts::PI * t).sin() + rng.uniform(-200.0, 200.0),
        "z_road" => rng.uniform(-0.05, 0.05),
        "R_load" => rng.uniform(1.0, 100.0),
        "R_load_compression" => {
            if rng.chance(0.5) {
                0.0
            } else {
                rng.uniform(1.0, 100.0)
            }
        }
        _ => {
            let (min, max) = v.bounds();
            let start = match v.kind {
                Kind::Real { start: Some(s), .. } => s,
                _ => 1.0,
            };
            (start * rng.uniform(0.8, 1.25)).clamp(min, max)
        }
    }
}
