//! The FMI 3.0 state machines of Co-Simulation (standard 3.0.2 §4.2, with
//! the common states of §2.3) and Model Exchange (§3.2 with §2.3), as they
//! apply to this FMU, transcribed per state from the standard's "Allowed
//! Function Calls" lists and its super states (FMU State Settable,
//! Initialized), independently of `src/fmi/state.rs`. One definition for
//! the tests that use it (state_table3.rs walks every cell, fuzz3.rs checks
//! every random call against it).
//!
//! FMI 3.0 has no summary table; these rules decide it:
//! - "When detecting illegal arguments or a function call not allowed in the
//!   current state according to the respective state machine, the FMU must
//!   return fmi3Error" (§2.2.3), and "if any function called in super state
//!   FMU State Settable returns fmi3Error, the FMU enters state Terminated"
//!   (§2.3.1): the error state is Terminated, with Terminated's calls. The
//!   FMU keeps it apart internally ([`State::Error`]) and names it
//!   "terminated (after an error)".
//! - fmi3Discard leaves "the FMU in the same state as before the call"
//!   (§2.2.3), so FMI 3.0 has no state for a discarded step; a step the FMU
//!   can do only partly, leaving it in another state, is an fmi3Error (§4.2.1,
//!   `earlyReturn`: "the function must return with an error code").
//! - This FMU is instantiated with `eventModeUsed = false` only (it declares
//!   `hasEventMode = false`), so a Co-Simulation instance is never in event
//!   mode or intermediate update mode; it has no structural parameters, so
//!   never in configuration or reconfiguration mode; after fmi3Fatal the
//!   importer "must not call any other function".
//! - Get{VariableType} in Instantiated: 3.0.2 lists it in that state's table
//!   ("Get variable start values as defined in modelDescription.xml"), and
//!   the standard's development version adds it to the allowed calls.
//! - Step mode: "Calling fmi3Get{VariableType} is not allowed after
//!   fmi3Set{VariableType} without calling fmi3DoStep in between" is the
//!   importer's restriction, there so that an FMU may compute in place; this
//!   FMU does not need it, does not detect it, and answers such a Get with
//!   the values at the communication point (the standard asks for fmi3Error
//!   only where the FMU detects the misuse).
//!
//! The functions of features this FMU does not offer are [`Cell::Unoffered`]
//! in every state but fatal: fmi3Error with the reason. Where the state
//! machine would list such a call (a clock function in initialization or
//! event mode), the refusal is the FMU's choice (it has no clock to act
//! on); everywhere else the standard requires it.

use ehsa::fmi::state::{Interface, State};

/// The FMI 3.0 variable types of the Get/Set functions, Clock apart.
pub const TYPES: [&str; 13] =
    ["Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Boolean", "String", "Binary"];

pub const FMU_STATE: [&str; 6] =
    ["GetFMUState", "SetFMUState", "FreeFMUState", "SerializedFMUStateSize", "SerializeFMUState", "DeserializeFMUState"];

/// Every function that takes an instance (fmi3 prefix dropped), in the
/// order of fmi3Functions.h; the Get/Set of each type are [`TYPES`] after
/// "Get" and "Set".
pub const OTHERS: [&str; 45] = [
    "SetDebugLogging",
    "FreeInstance",
    "EnterInitializationMode",
    "ExitInitializationMode",
    "EnterEventMode",
    "Terminate",
    "Reset",
    "GetClock",
    "SetClock",
    "GetNumberOfVariableDependencies",
    "GetVariableDependencies",
    "GetFMUState",
    "SetFMUState",
    "FreeFMUState",
    "SerializedFMUStateSize",
    "SerializeFMUState",
    "DeserializeFMUState",
    "GetDirectionalDerivative",
    "GetAdjointDerivative",
    "EnterConfigurationMode",
    "ExitConfigurationMode",
    "GetIntervalDecimal",
    "GetIntervalFraction",
    "GetShiftDecimal",
    "GetShiftFraction",
    "SetIntervalDecimal",
    "SetIntervalFraction",
    "SetShiftDecimal",
    "SetShiftFraction",
    "EvaluateDiscreteStates",
    "UpdateDiscreteStates",
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
    "SetTime",
    "SetContinuousStates",
    "GetContinuousStateDerivatives",
    "GetEventIndicators",
    "GetContinuousStates",
    "GetNominalsOfContinuousStates",
    "GetNumberOfEventIndicators",
    "GetNumberOfContinuousStates",
    "EnterStepMode",
    "GetOutputDerivatives",
    "DoStep",
    "ActivateModelPartition",
];

/// The 71 functions that take an instance: the Gets, the Sets, the others.
pub fn all() -> Vec<String> {
    let gets = TYPES.iter().map(|t| format!("Get{t}"));
    let sets = TYPES.iter().map(|t| format!("Set{t}"));
    gets.chain(sets).chain(OTHERS.iter().map(|s| s.to_string())).collect()
}

/// The functions of Model Exchange only ("can only be called in Model
/// Exchange", "not allowed in Co-Simulation"; event mode's functions are
/// Co-Simulation's too, for an FMU with event mode).
pub const ME_ONLY: [&str; 10] = [
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
    "SetTime",
    "SetContinuousStates",
    "GetContinuousStateDerivatives",
    "GetEventIndicators",
    "GetContinuousStates",
    "GetNominalsOfContinuousStates",
    "GetNumberOfEventIndicators",
    "GetNumberOfContinuousStates",
];

/// The functions of Co-Simulation only (and fmi3EnterStepMode, which this
/// FMU refuses as a feature it does not offer, [`unoffered`]).
pub const CS_ONLY: [&str; 2] = ["DoStep", "GetOutputDerivatives"];

/// The clock functions (this FMU declares no clocks).
pub const CLOCKS: [&str; 10] = [
    "GetClock",
    "SetClock",
    "GetIntervalDecimal",
    "GetIntervalFraction",
    "GetShiftDecimal",
    "GetShiftFraction",
    "SetIntervalDecimal",
    "SetIntervalFraction",
    "SetShiftDecimal",
    "SetShiftFraction",
];

/// What the standard and this FMU's documentation say of one call in one state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cell {
    /// Allowed: the status the FMU documents for valid arguments (fmi3OK,
    /// or a capability it declares false refused with its name).
    Allowed,
    /// Forbidden by the state machine: fmi3Error, with a message naming the
    /// call and the state, or the interface the call belongs to.
    Forbidden,
    /// A feature this FMU does not offer: fmi3Error with a message naming
    /// the call and `reason`; `required`: the standard requires the Error in
    /// this state (false: the state machine lists the call, for what this
    /// FMU does not have).
    Unoffered { reason: &'static str, required: bool },
}

/// Why this FMU refuses `name` in every state (the text its message must
/// hold), if it does for an instance of `interface`.
pub fn unoffered(interface: Interface, name: &str) -> Option<&'static str> {
    let no_event_mode = "has no event mode (hasEventMode = false)";
    match name {
        "EnterConfigurationMode" | "ExitConfigurationMode" => Some("declares no structural parameters"),
        "GetNumberOfVariableDependencies" | "GetVariableDependencies" => Some("providesPerElementDependencies = false"),
        "EvaluateDiscreteStates" => Some("providesEvaluateDiscreteStates = false"),
        "ActivateModelPartition" => Some("a Scheduled Execution function"),
        "EnterStepMode" => Some(no_event_mode),
        "EnterEventMode" | "UpdateDiscreteStates" if interface == Interface::CoSimulation => Some(no_event_mode),
        _ if CLOCKS.contains(&name) => Some("declares no clocks"),
        _ => None,
    }
}

/// The states an instance of `interface` can be in (internal names; the
/// standard's are [`name`]).
pub fn states(interface: Interface) -> &'static [State] {
    match interface {
        Interface::CoSimulation => {
            &[State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error, State::Fatal]
        }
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

/// The state's name in FMI 3.0.
pub fn name(state: State) -> &'static str {
    match state {
        State::Instantiated => "instantiated",
        State::InitializationMode => "initialization mode",
        State::StepComplete => "step mode",
        State::EventMode => "event mode",
        State::ContinuousTimeMode => "continuous-time mode",
        State::Terminated => "terminated",
        State::Error => "terminated (after an error)",
        State::Fatal => "fatal",
        other => panic!("{other:?} is no FMI 3.0 state"),
    }
}

/// The calls the state machine lists in `state` of `interface`, for an FMU
/// with this one's capabilities (FMU state, directional and adjoint
/// derivatives; no structural parameters, no event mode in Co-Simulation).
pub fn listed(interface: Interface, state: State) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    let mut add = |names: &[&str]| v.extend(names.iter().map(|s| s.to_string()));
    let gets: Vec<String> = TYPES.iter().map(|t| format!("Get{t}")).collect();
    let sets: Vec<String> = TYPES.iter().map(|t| format!("Set{t}")).collect();
    let gets: Vec<&str> = gets.iter().map(String::as_str).collect();
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let me = interface == Interface::ModelExchange;
    let derivatives = ["GetDirectionalDerivative", "GetAdjointDerivative"];
    // Initialization mode's clock calls (§2.3.3): shifts and intervals.
    let clock_setup = &CLOCKS[2..];
    // Model Exchange's reads of the continuous part (Initialization Mode,
    // Event Mode, Continuous-Time Mode, Terminated).
    let continuous = ["GetContinuousStateDerivatives", "GetContinuousStates", "GetEventIndicators", "GetNominalsOfContinuousStates"];
    if state == State::Fatal {
        return v;
    }
    // Super state FMU State Settable.
    add(&["SetDebugLogging", "Reset", "FreeInstance"]);
    add(&FMU_STATE);
    match state {
        State::Instantiated => {
            add(&sets);
            add(&gets);
            add(&["EnterInitializationMode"]);
            if me {
                add(&["GetNumberOfContinuousStates", "GetNumberOfEventIndicators"]);
            }
        }
        State::InitializationMode => {
            add(&sets);
            add(&gets);
            add(&derivatives);
            add(clock_setup);
            add(&["ExitInitializationMode"]);
            if me {
                add(&continuous);
            }
        }
        // Co-Simulation's step mode, in super state Initialized (Terminate).
        State::StepComplete if !me => {
            add(&sets);
            add(&gets);
            add(&derivatives);
            add(&["GetOutputDerivatives", "DoStep", "Terminate"]);
        }
        // Model Exchange's event mode, in super state Initialized.
        State::EventMode if me => {
            add(&sets);
            add(&gets);
            add(&derivatives);
            add(&continuous);
            add(&["SetClock", "GetClock", "GetIntervalDecimal", "GetIntervalFraction"]);
            add(&["GetNumberOfContinuousStates", "GetNumberOfEventIndicators"]);
            add(&["UpdateDiscreteStates", "EnterContinuousTimeMode", "Terminate"]);
        }
        State::ContinuousTimeMode if me => {
            add(&sets);
            add(&gets);
            add(&derivatives);
            add(&continuous);
            add(&["SetTime", "SetContinuousStates", "CompletedIntegratorStep", "EnterEventMode", "Terminate"]);
        }
        State::Terminated | State::Error => {
            add(&gets);
            add(&derivatives);
            if me {
                add(&continuous);
            } else {
                add(&["GetOutputDerivatives"]);
            }
        }
        other => panic!("{other:?} is not a {} state", interface.text()),
    }
    v
}

/// The cell of `name` in `state` of `interface`.
pub fn cell(interface: Interface, state: State, name: &str) -> Cell {
    let is_listed = listed(interface, state).iter().any(|s| s == name);
    match unoffered(interface, name) {
        _ if state == State::Fatal => Cell::Forbidden,
        Some(reason) => Cell::Unoffered { reason, required: !is_listed },
        None if is_listed => Cell::Allowed,
        None => Cell::Forbidden,
    }
}

/// The whole table, for lookups per call: `cells[interface][state][function]`,
/// states in the order of [`states`], functions in that of [`all`].
pub struct Table {
    names: Vec<String>,
    cells: [Vec<Vec<Cell>>; 2],
}

impl Default for Table {
    fn default() -> Self {
        Table::new()
    }
}

const INTERFACES: [Interface; 2] = [Interface::CoSimulation, Interface::ModelExchange];

impl Table {
    pub fn new() -> Table {
        let names = all();
        let cells = INTERFACES.map(|i| states(i).iter().map(|&s| names.iter().map(|n| cell(i, s, n)).collect()).collect());
        Table { names, cells }
    }

    pub fn cell(&self, interface: Interface, state: State, name: &str) -> Cell {
        let i = INTERFACES.iter().position(|&x| x == interface).expect("an interface");
        let s = states(interface).iter().position(|&x| x == state).unwrap_or_else(|| panic!("{state:?} is no FMI 3.0 state here"));
        let f = self.names.iter().position(|x| x == name).unwrap_or_else(|| panic!("no function fmi3{name}"));
        self.cells[i][s][f]
    }

    pub fn allows(&self, interface: Interface, state: State, name: &str) -> bool {
        self.cell(interface, state, name) == Cell::Allowed
    }
}

/// The texts a refusal's message must hold: the call and the state, or the
/// interface the call belongs to when it is the other one's, or the reason
/// the feature is not offered.
pub fn refusal(interface: Interface, name: &str, state: State) -> Vec<String> {
    match cell(interface, state, name) {
        Cell::Unoffered { reason, .. } => vec![format!("fmi3{name}: not supported: "), reason.to_string()],
        _ if interface == Interface::ModelExchange && CS_ONLY.contains(&name) => {
            vec![format!("fmi3{name} is a Co-Simulation function: this instance was instantiated for Model Exchange")]
        }
        _ if interface == Interface::CoSimulation && ME_ONLY.contains(&name) => {
            vec![format!("fmi3{name} is a Model Exchange function: this instance was instantiated for Co-Simulation")]
        }
        _ => vec![format!("fmi3{name} is not allowed in state '{}'", self::name(state))],
    }
}

/// The state a call of `name` that succeeds (fmi3OK, fmi3Warning) leads to
/// from `state`; fmi3Discard stays, fmi3Error leads to [`State::Error`].
/// fmi3SetFMUState leads to the state's own and fmi3FreeInstance ends the
/// instance: both are the caller's to follow.
pub fn after(interface: Interface, state: State, name: &str) -> State {
    match name {
        "EnterInitializationMode" => State::InitializationMode,
        "ExitInitializationMode" if interface == Interface::CoSimulation => State::StepComplete,
        "ExitInitializationMode" => State::EventMode,
        "Terminate" => State::Terminated,
        "Reset" => State::Instantiated,
        "EnterEventMode" => State::EventMode,
        "EnterContinuousTimeMode" => State::ContinuousTimeMode,
        _ => state,
    }
}
