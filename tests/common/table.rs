//! The FMI 2.0 co-simulation state table (standard §4.2.4), transcribed per
//! state from the standard, independently of `src/fmi/state.rs`: which
//! function the standard allows in which state. One definition for the
//! tests that use it (state_table.rs walks every cell, fuzz.rs checks every
//! random call against it).

use ehsa::fmi::state::State;

pub const GET: [&str; 4] = ["GetReal", "GetInteger", "GetBoolean", "GetString"];
pub const SET: [&str; 4] = ["SetReal", "SetInteger", "SetBoolean", "SetString"];
pub const FMU_STATE: [&str; 6] =
    ["GetFMUstate", "SetFMUstate", "FreeFMUstate", "SerializedFMUstateSize", "SerializeFMUstate", "DeSerializeFMUstate"];
pub const STATUS: [&str; 5] = ["GetStatus", "GetRealStatus", "GetIntegerStatus", "GetBooleanStatus", "GetStringStatus"];

/// Every function that takes an instance (fmi2 prefix dropped).
pub const ALL: [&str; 31] = [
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
];

/// The functions the standard allows in `state`.
pub fn expected_allowed(state: State) -> Vec<&'static str> {
    let mut v: Vec<&str> = Vec::new();
    let common_tail = |v: &mut Vec<&str>| {
        v.extend(["SetDebugLogging", "FreeInstance", "Reset"]);
        v.extend(FMU_STATE);
    };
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
        // Model Exchange's: a co-simulation instance never enters them.
        State::Fatal | State::EventMode | State::ContinuousTimeMode => {}
    }
    v
}

/// The whole table, for lookups per call: `allowed[state][function]`, in
/// the order of [`ehsa::fmi::state::ALL_STATES`] and [`ALL`].
pub struct Table([[bool; 31]; 11]);

impl Default for Table {
    fn default() -> Self {
        Table::new()
    }
}

impl Table {
    pub fn new() -> Table {
        let mut t = [[false; 31]; 11];
        for (row, state) in t.iter_mut().zip(ehsa::fmi::state::ALL_STATES) {
            let allowed = expected_allowed(state);
            for (cell, name) in row.iter_mut().zip(ALL) {
                *cell = allowed.contains(&name);
            }
        }
        Table(t)
    }

    pub fn allows(&self, state: State, name: &str) -> bool {
        let s = ehsa::fmi::state::ALL_STATES.iter().position(|&x| x == state).expect("a state");
        let f = ALL.iter().position(|&x| x == name).unwrap_or_else(|| panic!("no function {name}"));
        self.0[s][f]
    }
}

/// The message of a refusal by the state table: it names the call and the state.
pub fn refusal(name: &str, state: State) -> String {
    format!("fmi2{name} is not allowed in state '{}'", state.name())
}
