//! The FMI 2.0 co-simulation state machine (standard §4.2.4): which call is
//! allowed in which state.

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
    ($($f:ident => $($s:ident)|+;)+) => {
        /// The FMI functions that take an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Func { $($f),+ }

        impl Func {
            /// States in which the standard allows the call.
            pub fn mask(self) -> u16 {
                match self { $(Func::$f => 0 $(| State::$s as u16)+),+ }
            }

            pub fn name(self) -> &'static str {
                match self { $(Func::$f => concat!("fmi2", stringify!($f))),+ }
            }
        }
    };
}

// Rows of the standard's co-simulation state table.
funcs! {
    SetDebugLogging => Instantiated | InitializationMode | StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated | Error;
    FreeInstance => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetupExperiment => Instantiated;
    EnterInitializationMode => Instantiated;
    ExitInitializationMode => InitializationMode;
    Terminate => StepComplete | StepFailed;
    Reset => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetReal => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetInteger => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetBoolean => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetString => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetReal => Instantiated | InitializationMode | StepComplete;
    SetInteger => Instantiated | InitializationMode | StepComplete;
    SetBoolean => Instantiated | InitializationMode | StepComplete;
    SetString => Instantiated | InitializationMode | StepComplete;
    GetFMUstate => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetFMUstate => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    FreeFMUstate => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SerializedFMUstateSize => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SerializeFMUstate => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    DeSerializeFMUstate => Instantiated | InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    GetDirectionalDerivative => InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error;
    SetRealInputDerivatives => Instantiated | InitializationMode | StepComplete;
    GetRealOutputDerivatives => StepComplete | StepFailed | StepCanceled | Terminated | Error;
    DoStep => StepComplete;
    CancelStep => StepInProgress;
    GetStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetRealStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetIntegerStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetBooleanStatus => StepComplete | StepInProgress | StepFailed | Terminated;
    GetStringStatus => StepComplete | StepInProgress | StepFailed | Terminated;
}

impl Func {
    pub fn allowed_in(self, state: State) -> bool {
        self.mask() & state as u16 != 0
    }
}
