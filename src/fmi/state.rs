//! The co-simulation state machine: which call is allowed in which state
//! (FMI 2.0 §4.2.4, FMI 3.0 §4.2). One table serves both versions: the
//! FMI 3.0 states this FMU can be in (no event, configuration or
//! intermediate-update mode) are the FMI 2.0 ones under other names, and
//! the asynchronous-step states are never entered by either.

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
}

pub const ALL_STATES: [State; 9] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepInProgress,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
    State::Fatal,
];

impl State {
    /// The state's name in the standard of `version`.
    pub fn name_in(self, version: Version) -> &'static str {
        match (version, self) {
            (Version::Fmi3, State::StepComplete) => "step mode",
            (Version::Fmi3, State::StepFailed) => "step discarded",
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
        }
    }
}

macro_rules! funcs {
    ($($f:ident $(/ $fmi3:ident)? => $($s:ident)|+;)+) => {
        /// The FMI functions that take an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Func { $($f),+ }

        impl Func {
            /// States in which the standard allows the call.
            pub fn mask(self) -> u16 {
                match self { $(Func::$f => 0 $(| State::$s as u16)+),+ }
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

macro_rules! fmi3_name {
    ($f:ident) => {
        concat!("fmi3", stringify!($f))
    };
    ($f:ident, $fmi3:ident) => {
        concat!("fmi3", stringify!($fmi3))
    };
}

// Rows of the standard's co-simulation state table, with the FMI 3.0 name
// where it differs. FMI 3.0 has no SetupExperiment (its arguments go to
// EnterInitializationMode), no input derivatives, no asynchronous steps
// and no status functions: those rows are FMI 2.0 only. `Unsupported`
// stands for the FMI 3.0 functions of interfaces this FMU does not offer
// (Model Exchange, Scheduled Execution, clocks, event and configuration
// mode): they reach their body, which refuses them with the reason.
funcs! {
    SetDebugLogging => Instantiated | InitializationMode | StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated | Error;
    FreeInstance => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetupExperiment / EnterInitializationMode => Instantiated;
    EnterInitializationMode => Instantiated;
    ExitInitializationMode => InitializationMode;
    Terminate => StepComplete | StepFailed;
    Reset => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetReal / GetFloat64 => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetInteger / GetInt32 => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetBoolean => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetString => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetReal / SetFloat64 => Instantiated | InitializationMode | StepComplete;
    SetInteger / SetInt32 => Instantiated | InitializationMode | StepComplete;
    SetBoolean => Instantiated | InitializationMode | StepComplete;
    SetString => Instantiated | InitializationMode | StepComplete;
    GetFMUstate / GetFMUState => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetFMUstate / SetFMUState => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    FreeFMUstate / FreeFMUState => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SerializedFMUstateSize / SerializedFMUStateSize => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SerializeFMUstate / SerializeFMUState => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    DeSerializeFMUstate / DeserializeFMUState => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetDirectionalDerivative => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetRealInputDerivatives => Instantiated | InitializationMode | StepComplete;
    GetRealOutputDerivatives / GetOutputDerivatives => StepComplete | StepFailed | StepCanceled | Terminated | Error;
    DoStep => StepComplete;
    CancelStep => StepInProgress;
    GetStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetRealStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetIntegerStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetBooleanStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetStringStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetAdjointDerivative => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    Unsupported => Instantiated | InitializationMode | StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated | Error;
}

impl Func {
    pub fn allowed_in(self, state: State) -> bool {
        self.mask() & state as u16 != 0
    }
}
