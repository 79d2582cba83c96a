//! The absorber types this library serves, as one closed `enum`.
//! `fmi2Instantiate` picks one by the GUID it is handed; `build-fmu` writes
//! one FMU per entry of [`MODELS`]. The list itself is the one
//! [`absorbers!`] call in `src/absorber/mod.rs`: a new absorber is its
//! file plus its line there.

use model_description::{Capabilities, LogCategory, ModelInfo, Variable};

use crate::absorber::each;
pub use crate::absorber::{Model, MODELS, TEST_MODELS};
use crate::model::{Notify, StepFailure};

/// One absorber type: what the model description and the documentation
/// say about it, and how to make one.
pub struct ModelEntry {
    pub identifier: &'static str,
    /// Its module in `src/absorber/` (and `docs/models/<module>.md`).
    pub module: &'static str,
    pub description: &'static str,
    /// HTML fragment describing the physics.
    pub doc: &'static str,
    /// All variables in value-reference order (built once per type).
    pub variables: fn() -> &'static [Variable],
    /// A model at its start values.
    pub create: fn() -> Model,
}

/// Writes the [`Model`] enum, its dispatch by `match`, and the entries,
/// from one line per absorber: `module::Type`. Lines before the `;` are
/// served (each also declares its module); lines after it are test models
/// that no list holds (their modules are declared by hand).
macro_rules! absorbers {
    ($($(#[$m:meta])* $module:ident::$ty:ident),* $(,)? ; $($(#[$tm:meta])* $tmodule:ident::$tty:ident),* $(,)?) => {
        $($(#[$m])* pub mod $module;)*

        /// One absorber of any type this library serves.
        #[derive(Clone)]
        pub enum Model {
            $($(#[$m])* $ty($crate::model::Adapter<$module::$ty>),)*
            $($(#[$tm])* $tty($crate::model::Adapter<$tmodule::$tty>),)*
        }

        /// The models `build-fmu` packages, in this order.
        pub static MODELS: &[$crate::registry::ModelEntry] = &[$($(#[$m])* $crate::registry::entry!($module::$ty),)*];

        /// Models for the tests only (they fail on purpose); no GUID reaches them.
        pub static TEST_MODELS: &[$crate::registry::ModelEntry] = &[$($(#[$tm])* $crate::registry::entry!($tmodule::$tty),)*];

        /// Each call is the same call on the adapter of the model's type.
        macro_rules! each {
            ($model:expr, $a:ident => $body:expr) => {
                match $model {
                    $($(#[$m])* Model::$ty($a) => $body,)*
                    $($(#[$tm])* Model::$tty($a) => $body,)*
                }
            };
        }
        pub(crate) use each;

        impl Model {
            /// A model of the same type as this one from bytes that
            /// [`Model::save`] wrote.
            pub fn load(&self, bytes: &[u8]) -> Result<Model, String> {
                match self {
                    $($(#[$m])* Model::$ty(_) => $crate::model::Adapter::<$module::$ty>::load(bytes).map(Model::$ty),)*
                    $($(#[$tm])* Model::$tty(_) => $crate::model::Adapter::<$tmodule::$tty>::load(bytes).map(Model::$tty),)*
                }
            }
        }
    };
}
pub(crate) use absorbers;

/// The entry of `module::Type`, with its variable table built once.
macro_rules! entry {
    ($module:ident::$ty:ident) => {{
        fn variables() -> &'static [::model_description::Variable] {
            static ROWS: ::std::sync::OnceLock<Vec<::model_description::Variable>> = ::std::sync::OnceLock::new();
            ROWS.get_or_init($crate::model::Adapter::<$module::$ty>::variables)
        }
        fn create() -> Model {
            Model::$ty($crate::model::Adapter::default())
        }
        use $crate::model::Absorber as _;
        $crate::registry::ModelEntry {
            identifier: $module::$ty::IDENTIFIER,
            module: stringify!($module),
            description: $module::$ty::DESCRIPTION,
            doc: $module::$ty::DOC,
            variables,
            create,
        }
    }};
}
pub(crate) use entry;

/// What the FMI layer implements, for the model description.
pub const CAPABILITIES: Capabilities = Capabilities {
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 1,
};

/// Log categories the FMU uses (standard names of FMI 2.0 §2.2.4).
pub const LOG_CATEGORIES: &[LogCategory] = &[
    ("logEvents", "Physical events: limits exceeded, end stops, clamps"),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    ("logStatusDiscard", "Steps that could be done only partly (fmi2Discard)"),
    ("logStatusError", "Calls that returned fmi2Error"),
    ("logStatusFatal", "Calls that returned fmi2Fatal"),
    ("logAll", "All of the above"),
];

impl ModelEntry {
    /// GUID derived from everything the model description declares, so a
    /// changed interface can never be loaded with a stale description.
    pub fn guid(&self) -> String {
        guid(self.identifier, (self.variables)())
    }

    pub fn model_info<'a>(&'a self, guid: &'a str) -> ModelInfo<'a> {
        ModelInfo {
            model_name: self.identifier,
            model_identifier: self.identifier,
            guid,
            description: self.description,
            version: env!("CARGO_PKG_VERSION"),
            generation_tool: concat!("ehsa build-fmu ", env!("CARGO_PKG_VERSION")),
            capabilities: CAPABILITIES,
            log_categories: LOG_CATEGORIES,
            default_experiment: (0.0, 10.0, 1e-3),
        }
    }
}

/// The GUID of a model `identifier` with these variables.
pub fn guid(identifier: &str, variables: &[Variable]) -> String {
    let text = format!("{}|{}|{:?}|{:?}", identifier, env!("CARGO_PKG_VERSION"), CAPABILITIES, variables);
    let (a, b) = (fnv1a(text.as_bytes(), 0xcbf2_9ce4_8422_2325), fnv1a(text.as_bytes(), 0x8422_2325_cbf2_9ce4));
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48, b & 0xffff_ffff_ffff)
}

fn fnv1a(bytes: &[u8], seed: u64) -> u64 {
    bytes.iter().fold(seed, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The entry whose GUID is `guid`.
pub fn by_guid(guid: &str) -> Option<&'static ModelEntry> {
    MODELS.iter().find(|m| m.guid() == guid)
}

pub fn by_identifier(identifier: &str) -> Option<&'static ModelEntry> {
    MODELS.iter().find(|m| m.identifier == identifier)
}

/// The adapter's calls, on whichever type the model is.
impl Model {
    /// The FMI model identifier of the model's type.
    pub fn identifier(&self) -> &'static str {
        each!(self, a => a.identifier())
    }

    pub fn get_real(&self, vr: u32) -> Option<f64> {
        each!(self, a => a.get_real(vr))
    }

    pub fn set_real(&mut self, vr: u32, x: f64) -> bool {
        each!(self, a => a.set_real(vr, x))
    }

    pub fn get_boolean(&self, vr: u32) -> Option<bool> {
        each!(self, a => a.get_boolean(vr))
    }

    pub fn set_boolean(&mut self, vr: u32, b: bool) -> bool {
        each!(self, a => a.set_boolean(vr, b))
    }

    pub fn get_integer(&self, vr: u32) -> Option<i32> {
        each!(self, a => a.get_integer(vr))
    }

    pub fn get_string(&self, vr: u32) -> Option<&'static str> {
        each!(self, a => a.get_string(vr))
    }

    pub fn reset(&mut self) {
        each!(self, a => a.reset())
    }

    pub fn initialize(&mut self) -> Result<(), String> {
        each!(self, a => a.initialize())
    }

    pub fn do_step(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        each!(self, a => a.do_step(h, notify))
    }

    /// The model's own step alone (the benchmark's compute floor).
    pub fn step_physics(&mut self, v: f64, r_load: f64, h: f64, notify: &mut dyn Notify) -> Result<[f64; 2], StepFailure> {
        each!(self, a => a.step_physics(v, r_load, h, notify))
    }

    /// Append the complete model state in a pointer-free byte form.
    pub fn save(&self, out: &mut Vec<u8>) {
        each!(self, a => a.save(out))
    }

    pub fn first_non_finite(&self) -> Option<(u32, f64)> {
        each!(self, a => a.first_non_finite())
    }

    pub fn input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<bool, String> {
        each!(self, a => a.input_derivative(vr, order, value))
    }

    pub fn output_slopes(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Result<(), String> {
        each!(self, a => a.output_slopes(vrs, orders, out))
    }

    pub fn step_jacobian(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        bounds: &[(f64, f64)],
        dv: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        each!(self, a => a.step_jacobian(unknowns, knowns, bounds, dv, out))
    }
}
