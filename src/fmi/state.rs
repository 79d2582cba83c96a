//! The state machines of Co-Simulation (FMI 2.0 §4.2.4, FMI 3.0 §4.2) and
//! Model Exchange (FMI 2.0 §3.2.3, FMI 3.0 §3.2): which call is allowed in
//! which state. One table serves both interfaces and both versions: an
//! instance of one interface only ever enters that interface's states (and
//! the shared ones), each call names the interface it belongs to, and a row
//! carries its FMI 3.0 states where FMI 3.0 allows other ones. The FMI 3.0
//! states this FMU can be in are FMI 2.0 ones under other names (no
//! configuration, event mode in Co-Simulation or intermediate update mode):
//! step complete is FMI 3.0's step mode, and the error state is FMI 3.0's
//! Terminated after an error. FMI 3.0 has no state for a discarded or
//! pending step (fmi3Discard leaves the state as it was), so an FMI 3.0
//! instance never enters step failed, step canceled or step in progress.

/// Which FMI standard a caller uses: it names the functions and states in
/// messages and marks serialized states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub fn text(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }
}

/// Which interface an instance serves (`fmuType`, or the FMI 3.0
/// instantiation function it was made by).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn text(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

/// Instance states, as bits so that a call's allowed set is a mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u16)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
    EventMode = 1 << 9,
    ContinuousTimeMode = 1 << 10,
}

pub const ALL_STATES: [State; 11] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepInProgress,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
    State::Fatal,
    State::EventMode,
    State::ContinuousTimeMode,
];

impl State {
    /// The states an instance of `interface` can be in.
    pub fn of(interface: Interface) -> &'static [State] {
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
}

impl State {
    /// The state's name in the standard of `version`.
    pub fn name_in(self, version: Version) -> &'static str {
        match (version, self) {
            (Version::Fmi3, State::StepComplete) => "step mode",
            (Version::Fmi3, State::Error) => "terminated (after an error)",
            _ => self.name(),
        }
    }

    /// The FMI 2.0 name.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initialization mode",
            State::StepComplete => "step complete",
            State::StepInProgress => "step in progress",
            State::StepFailed => "step failed",
            State::StepCanceled => "step canceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
            State::EventMode => "event mode",
            State::ContinuousTimeMode => "continuous-time mode",
        }
    }
}

macro_rules! funcs {
    ($($f:ident $(/ $fmi3:ident)? [$interface:ident] => $($s:ident)|+ $([fmi3: $($s3:ident)|+])?;)+) => {
        /// The FMI functions that take an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Func { $($f),+ }

        impl Func {
            /// States in which the standard `version` allows the call.
            #[inline(always)]
            pub const fn mask(self, version: Version) -> u16 {
                match (self, version) {
                    $((Func::$f, Version::Fmi3) => mask3!($($s)|+ $(; $($s3)|+)?),
                      (Func::$f, Version::Fmi2) => 0 $(| State::$s as u16)+,)+
                }
            }

            /// The interface the call belongs to (None: both).
            #[inline(always)]
            pub const fn interface(self) -> Option<Interface> {
                match self { $(Func::$f => interface!($interface)),+ }
            }

            /// The FMI 2.0 name.
            pub fn name(self) -> &'static str {
                match self { $(Func::$f => concat!("fmi2", stringify!($f))),+ }
            }

            /// The name in the standard of `version` (FMI 3.0 renamed some).
            pub fn name_in(self, version: Version) -> &'static str {
                match (version, self) {
                    (Version::Fmi2, _) => self.name(),
                    $((Version::Fmi3, Func::$f) => fmi3_name!($f $(, $fmi3)?)),+
                }
            }
        }
    };
}

/// A row's FMI 3.0 states: its own list if it has one, else FMI 2.0's.
macro_rules! mask3 {
    ($($s:ident)|+) => { 0 $(| State::$s as u16)+ };
    ($($s:ident)|+ ; $($s3:ident)|+) => { 0 $(| State::$s3 as u16)+ };
}

macro_rules! interface {
    (cs) => {
        Some(Interface::CoSimulation)
    };
    (me) => {
        Some(Interface::ModelExchange)
    };
    (both) => {
        None
    };
}

macro_rules! fmi3_name {
    ($f:ident) => {
        concat!("fmi3", stringify!($f))
    };
    ($f:ident, $fmi3:ident) => {
        concat!("fmi3", stringify!($fmi3))
    };
}

// Rows of the standards' state tables, with the FMI 3.0 name where it
// differs, the interface ([cs], [me], or [both]), the states, and FMI 3.0's
// states where they differ ([fmi3: ...]). A call of both interfaces lists the states of
// both: an instance is only ever in its own interface's states. FMI 3.0 has
// no SetupExperiment (its arguments go to EnterInitializationMode), no
// input derivatives, no asynchronous steps and no status functions: those
// rows are FMI 2.0 only; GetNumberOfContinuousStates and
// GetNumberOfEventIndicators are FMI 3.0 only. In FMI 3.0 a Get or Set of
// any type is allowed where FMI 3.0's Get{VariableType} and
// Set{VariableType} are (in instantiated too, and in continuous-time mode
// for the variables the standard names, which no Integer, Boolean or
// String is), so the rows of the four types this FMU has serve the others.
// `Unsupported` stands for the FMI 3.0 functions that check the state
// under their own name (the Get and Set of types no variable has, whose
// name is not a row's) or refuse every call with the reason (features this
// FMU does not offer: Scheduled Execution, clocks, configuration mode,
// event mode in Co-Simulation): the guard lets them through in every state.
funcs! {
    SetDebugLogging [both] => Instantiated | InitializationMode | StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    FreeInstance [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    SetupExperiment / EnterInitializationMode [both] => Instantiated;
    EnterInitializationMode [both] => Instantiated;
    ExitInitializationMode [both] => InitializationMode;
    Terminate [both] => StepComplete | StepFailed | EventMode | ContinuousTimeMode;
    Reset [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    GetReal / GetFloat64 [both] => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode [fmi3: Instantiated | InitializationMode | StepComplete | Terminated | Error | EventMode | ContinuousTimeMode];
    GetInteger / GetInt32 [both] => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode [fmi3: Instantiated | InitializationMode | StepComplete | Terminated | Error | EventMode | ContinuousTimeMode];
    GetBoolean [both] => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode [fmi3: Instantiated | InitializationMode | StepComplete | Terminated | Error | EventMode | ContinuousTimeMode];
    GetString [both] => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode [fmi3: Instantiated | InitializationMode | StepComplete | Terminated | Error | EventMode | ContinuousTimeMode];
    SetReal / SetFloat64 [both] => Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode;
    SetInteger / SetInt32 [both] => Instantiated | InitializationMode | StepComplete | EventMode [fmi3: Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode];
    SetBoolean [both] => Instantiated | InitializationMode | StepComplete | EventMode [fmi3: Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode];
    SetString [both] => Instantiated | InitializationMode | StepComplete | EventMode [fmi3: Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode];
    GetFMUstate / GetFMUState [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    SetFMUstate / SetFMUState [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    FreeFMUstate / FreeFMUState [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    SerializedFMUstateSize / SerializedFMUStateSize [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    SerializeFMUstate / SerializeFMUState [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    DeSerializeFMUstate / DeserializeFMUState [both] => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    GetDirectionalDerivative [both] => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    GetAdjointDerivative [both] => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error | EventMode | ContinuousTimeMode;
    SetRealInputDerivatives [cs] => Instantiated | InitializationMode | StepComplete;
    GetRealOutputDerivatives / GetOutputDerivatives [cs] => StepComplete | StepFailed | StepCanceled | Terminated | Error;
    DoStep [cs] => StepComplete;
    CancelStep [cs] => StepInProgress;
    GetStatus [cs] => StepComplete | StepInProgress | StepFailed | Terminated;
    GetRealStatus [cs] => StepComplete | StepInProgress | StepFailed | Terminated;
    GetIntegerStatus [cs] => StepComplete | StepInProgress | StepFailed | Terminated;
    GetBooleanStatus [cs] => StepComplete | StepInProgress | StepFailed | Terminated;
    GetStringStatus [cs] => StepComplete | StepInProgress | StepFailed | Terminated;
    EnterEventMode [me] => EventMode | ContinuousTimeMode [fmi3: ContinuousTimeMode];
    NewDiscreteStates / UpdateDiscreteStates [me] => EventMode;
    EnterContinuousTimeMode [me] => EventMode;
    CompletedIntegratorStep [me] => ContinuousTimeMode;
    SetTime [me] => ContinuousTimeMode;
    SetContinuousStates [me] => ContinuousTimeMode;
    GetEventIndicators [me] => InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error;
    GetContinuousStates [me] => InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error;
    GetDerivatives / GetContinuousStateDerivatives [me] => InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error;
    GetNominalsOfContinuousStates [me] => Instantiated | InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error [fmi3: InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error];
    GetNumberOfContinuousStates [me] => Instantiated | EventMode;
    GetNumberOfEventIndicators [me] => Instantiated | EventMode;
    Unsupported [both] => Instantiated | InitializationMode | StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated | Error | Fatal | EventMode | ContinuousTimeMode;
}

impl Func {
    /// Whether standard `version` allows the call in `state`.
    #[inline(always)]
    pub fn allowed_in(self, state: State, version: Version) -> bool {
        self.mask(version) & state as u16 != 0
    }

    /// Whether the call belongs to `interface`.
    #[inline(always)]
    pub fn serves(self, interface: Interface) -> bool {
        self.interface().is_none_or(|i| i == interface)
    }
}
