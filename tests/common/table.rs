//! The FMI 2.0 state tables of Co-Simulation (standard §4.2.4) and Model
//! Exchange (§3.2.3), transcribed per state from the standard,
//! independently of `src/fmi/state.rs`: which function the standard allows
//! in which state. One definition for the tests that use it (state_table.rs
//! walks every cell, fuzz.rs checks every random call against it).

use ehsa::fmi::state::{Interface, State};

pub const GET: [&str; 4] = ["GetReal", "GetInteger", "GetBoolean", "GetString"];
pub const SET: [&str; 4] = ["SetReal", "SetInteger", "SetBoolean", "SetString"];
pub const FMU_STATE: [&str; 6] =
    ["GetFMUstate", "SetFMUstate", "FreeFMUstate", "SerializedFMUstateSize", "SerializeFMUstate", "DeSerializeFMUstate"];
pub const STATUS: [&str; 5] = ["GetStatus", "GetRealStatus", "GetIntegerStatus", "GetBooleanStatus", "GetStringStatus"];

/// The functions of one interface only (fmi2Functions.h's groups).
pub const CS_ONLY: [&str; 9] = [
    "SetRealInputDerivatives",
    "GetRealOutputDerivatives",
    "DoStep",
    "CancelStep",
    "GetStatus",
    "GetRealStatus",
    "GetIntegerStatus",
    "GetBooleanStatus",
    "GetStringStatus",
];
pub const ME_ONLY: [&str; 10] = [
    "EnterEventMode",
    "NewDiscreteStates",
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
    "SetTime",
    "SetContinuousStates",
    "GetEventIndicators",
    "GetContinuousStates",
    "GetDerivatives",
    "GetNominalsOfContinuousStates",
];

/// Every function that takes an instance (fmi2 prefix dropped).
pub const ALL: [&str; 41] = [
    "SetDebugLogging",
    "FreeInstance",
    "SetupExperiment",
    "EnterInitializationMode",
    "ExitInitializationMode",
    "Terminate",
    "Reset",
    "GetReal",
    "GetInteger",
    "GetBoolean",
    "GetString",
    "SetReal",
    "SetInteger",
    "SetBoolean",
    "SetString",
    "GetFMUstate",
    "SetFMUstate",
    "FreeFMUstate",
    "SerializedFMUstateSize",
    "SerializeFMUstate",
    "DeSerializeFMUstate",
    "GetDirectionalDerivative",
    "SetRealInputDerivatives",
    "GetRealOutputDerivatives",
    "DoStep",
    "CancelStep",
    "GetStatus",
    "GetRealStatus",
    "GetIntegerStatus",
    "GetBooleanStatus",
    "GetStringStatus",
    "EnterEventMode",
    "NewDiscreteStates",
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
    "SetTime",
    "SetContinuousStates",
    "GetEventIndicators",
    "GetContinuousStates",
    "GetDerivatives",
    "GetNominalsOfContinuousStates",
];

/// The states an instance of `interface` can be in (the standard's columns).
pub fn states(interface: Interface) -> &'static [State] {
    match interface {
        Interface::CoSimulation => &[
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepInProgress,
            State::StepFailed,
            State::StepCanceled,
            State::Terminated,
            State::Error,
            State::Fatal,
        ],
        Interface::ModelExchange => &[
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::ContinuousTimeMode,
            State::Terminated,
            State::Error,
            State::Fatal,
        ],
    }
}

/// The functions the standard allows in `state` of `interface`.
pub fn expected_allowed(interface: Interface, state: State) -> Vec<&'static str> {
    match interface {
        Interface::CoSimulation => co_simulation(state),
        Interface::ModelExchange => model_exchange(state),
    }
}

/// SetDebugLogging, FreeInstance, Reset and the FMU-state functions: every
/// state but fatal (and, in Co-Simulation, step in progress).
fn common_tail(v: &mut Vec<&str>) {
    v.extend(["SetDebugLogging", "FreeInstance", "Reset"]);
    v.extend(FMU_STATE);
}

/// §4.2.4's table.
fn co_simulation(state: State) -> Vec<&'static str> {
    let mut v: Vec<&str> = Vec::new();
    match state {
        State::Instantiated => {
            common_tail(&mut v);
            v.extend(["SetupExperiment", "EnterInitializationMode", "SetRealInputDerivatives"]);
            v.extend(SET);
        }
        State::InitializationMode => {
            common_tail(&mut v);
            v.extend(["ExitInitializationMode", "GetDirectionalDerivative", "SetRealInputDerivatives"]);
            v.extend(GET);
            v.extend(SET);
        }
        State::StepComplete => {
            common_tail(&mut v);
            v.extend(["Terminate", "GetDirectionalDerivative", "SetRealInputDerivatives", "GetRealOutputDerivatives", "DoStep"]);
            v.extend(GET);
            v.extend(SET);
            v.extend(STATUS);
        }
        State::StepInProgress => {
            v.extend(["SetDebugLogging", "CancelStep"]);
            v.extend(STATUS);
        }
        State::StepFailed => {
            common_tail(&mut v);
            v.extend(["Terminate", "GetDirectionalDerivative", "GetRealOutputDerivatives"]);
            v.extend(GET);
            v.extend(STATUS);
        }
        State::StepCanceled | State::Error => {
            common_tail(&mut v);
            v.extend(["GetDirectionalDerivative", "GetRealOutputDerivatives"]);
            v.extend(GET);
        }
        State::Terminated => {
            common_tail(&mut v);
            v.extend(["GetDirectionalDerivative", "GetRealOutputDerivatives"]);
            v.extend(GET);
            v.extend(STATUS);
        }
        State::Fatal | State::EventMode | State::ContinuousTimeMode => {}
    }
    v
}

/// §3.2.3's table. The numbered conditions the arguments of the tests meet:
/// Get in initialization mode for outputs and states (2), Set of a
/// continuous input in continuous-time mode (5); SetTime in event mode is
/// for pure discrete-time FMUs only (8), and every model here has states.
fn model_exchange(state: State) -> Vec<&'static str> {
    let mut v: Vec<&str> = Vec::new();
    let inquiries =
        ["GetDirectionalDerivative", "GetEventIndicators", "GetContinuousStates", "GetDerivatives", "GetNominalsOfContinuousStates"];
    match state {
        State::Instantiated => {
            common_tail(&mut v);
            v.extend(["SetupExperiment", "EnterInitializationMode", "GetNominalsOfContinuousStates"]);
            v.extend(SET);
        }
        State::InitializationMode => {
            common_tail(&mut v);
            v.push("ExitInitializationMode");
            v.extend(inquiries);
            v.extend(GET);
            v.extend(SET);
        }
        State::EventMode => {
            common_tail(&mut v);
            v.extend(["Terminate", "EnterEventMode", "NewDiscreteStates", "EnterContinuousTimeMode"]);
            v.extend(inquiries);
            v.extend(GET);
            v.extend(SET);
        }
        State::ContinuousTimeMode => {
            common_tail(&mut v);
            v.extend(["Terminate", "EnterEventMode", "CompletedIntegratorStep", "SetTime", "SetContinuousStates", "SetReal"]);
            v.extend(inquiries);
            v.extend(GET);
        }
        State::Terminated | State::Error => {
            common_tail(&mut v);
            v.extend(inquiries);
            v.extend(GET);
        }
        State::Fatal => {}
        _ => panic!("{state:?} is not a Model Exchange state"),
    }
    v
}

/// The whole table, for lookups per call: `allowed[interface][state][function]`,
/// states in the order of [`ehsa::fmi::state::ALL_STATES`], functions in that of [`ALL`].
pub struct Table([[[bool; 41]; 11]; 2]);

impl Default for Table {
    fn default() -> Self {
        Table::new()
    }
}

const INTERFACES: [Interface; 2] = [Interface::CoSimulation, Interface::ModelExchange];

impl Table {
    pub fn new() -> Table {
        let mut t = [[[false; 41]; 11]; 2];
        for (rows, interface) in t.iter_mut().zip(INTERFACES) {
            for (row, state) in rows.iter_mut().zip(ehsa::fmi::state::ALL_STATES) {
                if !states(interface).contains(&state) {
                    continue;
                }
                let allowed = expected_allowed(interface, state);
                for (cell, name) in row.iter_mut().zip(ALL) {
                    *cell = allowed.contains(&name);
                }
            }
        }
        Table(t)
    }

    pub fn allows(&self, interface: Interface, state: State, name: &str) -> bool {
        let i = INTERFACES.iter().position(|&x| x == interface).expect("an interface");
        let s = ehsa::fmi::state::ALL_STATES.iter().position(|&x| x == state).expect("a state");
        let f = ALL.iter().position(|&x| x == name).unwrap_or_else(|| panic!("no function {name}"));
        self.0[i][s][f]
    }
}

/// The message of a refusal by the state table: it names the call, and the
/// state, or the interface the call belongs to when it is the other one's.
pub fn refusal(interface: Interface, name: &str, state: State) -> String {
    match interface {
        Interface::ModelExchange if CS_ONLY.contains(&name) => {
            format!("fmi2{name} is a Co-Simulation function: this instance was instantiated for Model Exchange")
        }
        Interface::CoSimulation if ME_ONLY.contains(&name) => {
            format!("fmi2{name} is a Model Exchange function: this instance was instantiated for Co-Simulation")
        }
        _ => format!("fmi2{name} is not allowed in state '{}'", state.name()),
    }
}
