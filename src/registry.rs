//! The models this library serves: the list below, the closed [`Model`]
//! enum it writes (one variant per type, dispatch by `match`), and the
//! entries `build-fmu` packages (one FMU each). `fmi2Instantiate` and
//! `fmi3InstantiateCoSimulation` pick an entry by the GUID they are handed.
//!
//! A new model is its file (an absorber in `src/absorber/`, a system in
//! `src/vehicle/`, declared there as a module) and its line here.

use std::sync::OnceLock;

use model_description::{Capabilities, LogCategory, ModelInfo, Variable};

use crate::model::{Adapter, Notify, StepFailure, SystemAdapter};

/// One model type: what the model description says about it, and how to
/// make one (its documentation is `docs/models/<module>.md`, which
/// `build-fmu` packages: the library carries no documentation text).
pub struct ModelEntry {
    pub identifier: &'static str,
    /// Its module (`src/<folder>/<module>.rs`, `docs/models/<module>.md`).
    pub module: &'static str,
    pub description: &'static str,
    /// All variables in value-reference order. Built on each call: a
    /// static table would be lost when a host unloads the library.
    pub variables: fn() -> Vec<Variable>,
    /// A model at its start values.
    pub create: fn() -> Model,
    /// What the FMI layer offers for it.
    pub capabilities: model_description::Capabilities,
    /// Published designs: parameter sets of the model for a car.
    pub designs: &'static [crate::model::Design],
    /// [`ModelEntry::guid`], worked out on first use: it formats every
    /// variable's declaration, which an instantiation (comparing the GUID it
    /// is handed with each model's) or a serialized state should not pay
    /// again. Bytes, not a `String`: nothing on the heap outlives a host's
    /// unloading of the library.
    guid: OnceLock<[u8; GUID_LEN]>,
}

/// The length of a GUID in its text form, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
const GUID_LEN: usize = 38;

/// Writes the [`Model`] enum, its dispatch by `match`, and the entries,
/// from one line per model: `folder::module::Type`. The absorbers come
/// first, then the systems (models with an interface of their own, such as
/// the vehicles), then the test models, which no list holds.
macro_rules! models {
    (absorbers: $($(#[$m:meta])* $dir:ident::$module:ident::$ty:ident),* $(,)? ;
     systems: $($sdir:ident::$smodule:ident::$sty:ident),* $(,)? ;
     tests: $($(#[$tm:meta])* $tdir:ident::$tmodule:ident::$tty:ident),* $(,)?) => {
        /// One model of any type this library serves.
        // One Model per instance, inside the instance's own allocation:
        // boxing the large variants would save nothing and add a pointer
        // to follow on every call.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone)]
        pub enum Model {
            $($(#[$m])* $ty(Adapter<crate::$dir::$module::$ty>),)*
            $($sty(SystemAdapter<crate::$sdir::$smodule::$sty>),)*
            $($(#[$tm])* $tty(Adapter<crate::$tdir::$tmodule::$tty>),)*
        }

        // The entries are statics of their own (each caches its GUID, and a
        // static may not borrow a temporary that can change); the lists
        // below borrow them.
        static ABSORBER_ENTRIES: [ModelEntry; <[&str]>::len(&[$($(#[$m])* stringify!($ty),)*])] =
            [$($(#[$m])* entry!($dir::$module::$ty),)*];
        static SYSTEM_ENTRIES: [ModelEntry; <[&str]>::len(&[$(stringify!($sty),)*])] = [$(system_entry!($sdir::$smodule::$sty),)*];
        static TEST_ENTRIES: [ModelEntry; <[&str]>::len(&[$($(#[$tm])* stringify!($tty),)*])] =
            [$($(#[$tm])* entry!($tdir::$tmodule::$tty),)*];

        /// The absorbers `build-fmu` packages, in this order.
        pub static MODELS: &[ModelEntry] = &ABSORBER_ENTRIES;

        /// The systems `build-fmu` packages after the absorbers, in this order.
        pub static SYSTEMS: &[ModelEntry] = &SYSTEM_ENTRIES;

        /// Models for the tests only (they fail on purpose); no GUID reaches them.
        pub static TEST_MODELS: &[ModelEntry] = &TEST_ENTRIES;

        /// Each call is the same call on the adapter of the model's type
        /// (`absorbers only` gives what a system answers to a call that
        /// only absorbers have).
        macro_rules! each {
            ($model:expr, $a:ident => $body:expr) => {
                each!($model, $a => $body, systems $a => $body)
            };
            ($model:expr, $a:ident => $body:expr, absorbers only $other:expr) => {
                each!($model, $a => $body, systems _s => $other)
            };
            ($model:expr, $a:ident => $body:expr, systems $sa:pat => $sbody:expr) => {
                match $model {
                    $($(#[$m])* Model::$ty($a) => $body,)*
                    $(Model::$sty($sa) => $sbody,)*
                    $($(#[$tm])* Model::$tty($a) => $body,)*
                }
            };
        }

        impl Model {
            /// A model of the same type as this one from bytes that
            /// [`Model::save`] wrote.
            pub fn load(&self, bytes: &[u8]) -> Result<Model, String> {
                match self {
                    $($(#[$m])* Model::$ty(_) => Adapter::<crate::$dir::$module::$ty>::load(bytes).map(Model::$ty),)*
                    $(Model::$sty(_) => SystemAdapter::<crate::$sdir::$smodule::$sty>::load(bytes).map(Model::$sty),)*
                    $($(#[$tm])* Model::$tty(_) => Adapter::<crate::$tdir::$tmodule::$tty>::load(bytes).map(Model::$tty),)*
                }
            }
        }
    };
}

/// The entry of the absorber `folder::module::Type`.
macro_rules! entry {
    ($dir:ident::$module:ident::$ty:ident) => {{
        fn create() -> Model {
            Model::$ty(Adapter::default())
        }
        use crate::model::Absorber as _;
        ModelEntry {
            identifier: crate::$dir::$module::$ty::IDENTIFIER,
            module: stringify!($module),
            description: crate::$dir::$module::$ty::DESCRIPTION,
            variables: Adapter::<crate::$dir::$module::$ty>::variables,
            create,
            capabilities: CAPABILITIES,
            designs: crate::$dir::$module::$ty::DESIGNS,
            guid: OnceLock::new(),
        }
    }};
}

/// The entry of the system `folder::module::Type`.
macro_rules! system_entry {
    ($dir:ident::$module:ident::$ty:ident) => {{
        fn create() -> Model {
            Model::$ty(SystemAdapter::default())
        }
        use crate::model::System as _;
        ModelEntry {
            identifier: crate::$dir::$module::$ty::IDENTIFIER,
            module: stringify!($module),
            description: crate::$dir::$module::$ty::DESCRIPTION,
            variables: SystemAdapter::<crate::$dir::$module::$ty>::variables,
            create,
            capabilities: SYSTEM_CAPABILITIES,
            designs: &[],
            guid: OnceLock::new(),
        }
    }};
}

models! {
    absorbers:
    absorber::rack_pinion::RackPinion,
    absorber::hydraulic::Hydraulic,
    absorber::pneumatic::Pneumatic,
    absorber::ball_screw::BallScrew,
    absorber::cable::Cable,
    #[cfg(feature = "sixth-model")] absorber::viscous::Viscous,
    ;
    systems:
    vehicle::quarter_car::QuarterCar,
    vehicle::full_car::FullCar,
    ;
    tests:
    #[cfg(feature = "test-models")] absorber::faults::HalfWay,
    #[cfg(feature = "test-models")] absorber::faults::NanAbove,
    #[cfg(feature = "test-models")] absorber::faults::Flicker,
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

    /// [`Self::get_real`] of each of `vrs` into `out`, up to the first that
    /// is not a finite Real: `Err` with its index. One dispatch per call,
    /// not per value (a host's per-step get).
    #[inline(always)]
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), usize> {
        each!(self, a => a.get_reals(vrs, out))
    }

    /// [`Self::set_real`] of each of `values` through `vrs`, in order, each
    /// after `admit(vr, x)` allows it: `Err` with the index of the first it
    /// refuses (the values before it are written). One dispatch per call.
    #[inline(always)]
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64], admit: impl FnMut(u32, f64) -> bool) -> Result<(), usize> {
        each!(self, a => a.set_reals(vrs, values, admit))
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

    /// A communication step from time `t` [s] of `h` [s] (absorbers do not read `t`).
    pub fn do_step(&mut self, t: f64, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        each!(self, a => a.do_step(h, notify), systems s => s.do_step(t, h, notify))
    }

    /// See [`crate::model::Absorber::reference`].
    pub fn reference(&mut self, rtol: f64) {
        each!(self, a => crate::model::Absorber::reference(&mut a.model, rtol), absorbers only ())
    }

    /// The model's own step alone (the benchmark's compute floor).
    pub fn step_physics(&mut self, v: f64, r_load: f64, h: f64, notify: &mut dyn Notify) -> Result<[f64; 2], StepFailure> {
        each!(self, a => a.step_physics(v, r_load, h, notify), absorbers only Err(not_an_absorber()))
    }

    /// Append the complete model state in a pointer-free byte form.
    pub fn save(&self, out: &mut Vec<u8>) {
        each!(self, a => a.save(out))
    }

    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        each!(self, a => a.first_non_finite())
    }

    pub fn input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<bool, String> {
        each!(self, a => a.input_derivative(vr, order, value), absorbers only Err(not_an_absorber().reason))
    }

    pub fn output_slopes(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Result<(), String> {
        each!(self, a => a.output_slopes(vrs, orders, out), absorbers only Err(not_an_absorber().reason))
    }

    pub fn step_jacobian(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64))], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        each!(self, a => a.step_jacobian(unknowns, knowns, dv, out))
    }

    /// J·dv of the equations now (Model Exchange); see `model::derivatives`.
    pub fn partial(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64), f64)], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        each!(self, a => a.partial(unknowns, knowns, dv, out))
    }

    /// Where its continuous states, their derivatives and its event
    /// indicators are (Model Exchange).
    pub fn layout(&self) -> &crate::model::Layout {
        each!(self, a => a.layout())
    }

    /// The continuous states, in state order.
    pub fn continuous_states(&self) -> Vec<f64> {
        each!(self, a => a.continuous_states())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) {
        each!(self, a => a.set_continuous_states(x))
    }

    /// The time of the equations (Model Exchange): what a system that
    /// depends on time reads (absorbers do not).
    pub fn set_time(&mut self, t: f64) {
        each!(self, a => a.set_time(t))
    }

    /// The outputs at the present time, states and inputs.
    pub fn refresh(&mut self) {
        each!(self, a => a.refresh())
    }

    pub fn derivatives(&self) -> Vec<f64> {
        each!(self, a => a.derivatives())
    }

    pub fn indicators(&self) -> Vec<f64> {
        each!(self, a => a.indicators())
    }

    /// An event: the discrete states from the continuous ones.
    pub fn event(&mut self, notify: &mut dyn Notify) {
        each!(self, a => a.event(notify))
    }

    /// Whether Model Exchange can run the present parameters, or why not.
    pub fn model_exchange(&self) -> Result<(), String> {
        each!(self, a => a.model_exchange())
    }

    /// The host's relative tolerance for the steps; see [`crate::model::Absorber::tolerance`].
    pub fn tolerance(&mut self, rtol: f64) -> Option<f64> {
        each!(self, a => a.tolerance(rtol))
    }
}

/// What a system answers to a call only absorbers have (the FMI layer
/// refuses such calls by the entry's capabilities before they get here).
fn not_an_absorber() -> StepFailure {
    StepFailure { done: 0.0, reason: "not available for this model (see its capabilities)".into() }
}

/// What the FMI layer implements, for the model description.
pub const CAPABILITIES: Capabilities = Capabilities {
    model_exchange: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: true,
    provides_adjoint_derivatives: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 1,
};

/// What the FMI layer implements for a system (a model with its own
/// interface): no input derivatives and no output derivatives, which only
/// the absorbers' velocity ramp provides.
pub const SYSTEM_CAPABILITIES: Capabilities =
    Capabilities { can_interpolate_inputs: false, max_output_derivative_order: 0, ..CAPABILITIES };

/// Log categories the FMU uses (the standard names of FMI 2.0 §2.2.4,
/// which FMI 3.0 keeps); the descriptions serve both standards.
pub const LOG_CATEGORIES: &[LogCategory] = &[
    ("logEvents", "Physical events: limits exceeded, end stops, clamps"),
    ("logStatusWarning", "Calls that returned the status Warning"),
    ("logStatusDiscard", "Steps that could be done only partly (status Discard)"),
    ("logStatusError", "Calls that returned the status Error"),
    ("logStatusFatal", "Calls that returned the status Fatal"),
    ("logAll", "All of the above"),
];

impl ModelEntry {
    /// GUID derived from everything the model description declares, so a
    /// changed interface can never be loaded with a stale description.
    pub fn guid(&self) -> &str {
        let text = self.guid.get_or_init(|| {
            let mut bytes = [0; GUID_LEN];
            bytes.copy_from_slice(guid(self.identifier, &(self.variables)(), self.capabilities).as_bytes());
            bytes
        });
        // Hexadecimal digits, hyphens and braces: always UTF-8.
        std::str::from_utf8(text).unwrap_or_default()
    }

    pub fn model_info<'a>(&'a self, guid: &'a str) -> ModelInfo<'a> {
        ModelInfo {
            model_name: self.identifier,
            model_identifier: self.identifier,
            guid,
            description: self.description,
            version: env!("CARGO_PKG_VERSION"),
            generation_tool: concat!("ehsa build-fmu ", env!("CARGO_PKG_VERSION")),
            capabilities: self.capabilities,
            log_categories: LOG_CATEGORIES,
            default_experiment: (0.0, 10.0, 1e-3),
        }
    }
}

/// The GUID of a model `identifier` with these variables and capabilities.
pub fn guid(identifier: &str, variables: &[Variable], capabilities: Capabilities) -> String {
    let first_vr = model_description::value_reference(0);
    let text = format!("{}|{}|{:?}|value references from {first_vr}|{:?}", identifier, env!("CARGO_PKG_VERSION"), capabilities, variables);
    let (a, b) = (fnv1a(text.as_bytes(), 0xcbf2_9ce4_8422_2325), fnv1a(text.as_bytes(), 0x8422_2325_cbf2_9ce4));
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48, b & 0xffff_ffff_ffff)
}

fn fnv1a(bytes: &[u8], seed: u64) -> u64 {
    bytes.iter().fold(seed, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// Every entry an FMU is built for: the absorbers, then the systems.
pub fn all() -> impl Iterator<Item = &'static ModelEntry> {
    MODELS.iter().chain(SYSTEMS)
}

/// The entry whose GUID is `guid`.
pub fn by_guid(guid: &str) -> Option<&'static ModelEntry> {
    all().find(|m| m.guid() == guid)
}

pub fn by_identifier(identifier: &str) -> Option<&'static ModelEntry> {
    all().find(|m| m.identifier == identifier)
}

#[cfg(test)]
mod tests {
    use model_description::{value_reference, Causality, Kind};

    use super::MODELS;

    /// The generated `match`es route every value reference to its own
    /// field: a distinct value written through each Real reads back through
    /// the same reference after all were written (two rows on one field,
    /// or a row on the wrong one, would read another's value).
    #[test]
    fn every_variable_reads_back_what_was_written_through_it() {
        for entry in MODELS {
            let mut model = (entry.create)();
            let variables = (entry.variables)();
            let value = |vr: usize| 1000.0 + vr as f64 / 8.0;
            let mut written = 0;
            // The independent variable (time) is the FMI layer's clock, not the
            // model's; the derivatives and event indicators are computed.
            let layout = model.layout().clone();
            let computed =
                |i: usize| (layout.first_derivative as usize..(layout.first_indicator + layout.indicators) as usize).contains(&i);
            for (i, v) in variables.iter().enumerate().filter(|(i, _)| computed(*i)) {
                let vr = value_reference(i);
                assert!(!model.set_real(vr, 1.0) && model.get_real(vr).is_some(), "{}: {} is computed, and read", entry.identifier, v.name);
            }
            let of_model = |i: usize, v: &model_description::Variable| v.causality != Causality::Independent && !computed(i);
            let rows = || variables.iter().enumerate().filter(|(i, v)| of_model(*i, v)).map(|(i, v)| (value_reference(i), v));
            for (vr, v) in rows() {
                let vr_ = vr as usize;
                match v.kind {
                    Kind::Real { .. } => assert!(model.set_real(vr, value(vr_)), "{}: {}", entry.identifier, v.name),
                    Kind::Boolean { .. } => assert!(model.set_boolean(vr, vr % 2 == 1), "{}: {}", entry.identifier, v.name),
                    _ => continue,
                }
                written += 1;
            }
            for (vr, v) in rows() {
                let at = format!("{}: {} (vr {vr})", entry.identifier, v.name);
                match v.kind {
                    // The breakaway speeds are stored as the Stribeck speed √2·v: one rounding.
                    Kind::Real { .. } => {
                        let x = model.get_real(vr).unwrap_or_else(|| panic!("{at}: not readable"));
                        assert!((x - value(vr as usize)).abs() <= 1e-15 * value(vr as usize), "{at}: reads {x}");
                    }
                    Kind::Boolean { .. } => assert_eq!(model.get_boolean(vr), Some(vr % 2 == 1), "{at}"),
                    _ => assert!(model.get_real(vr).is_none() && !model.set_real(vr, 0.0), "{at}: not a Real"),
                }
            }
            let n_computed = layout.states.len() + layout.indicators as usize;
            assert_eq!(
                written,
                variables.len() - 3 - n_computed,
                "{}: all but steps, model_identifier, time and the computed",
                entry.identifier
            );
            let time = value_reference(variables.iter().position(|v| v.causality == Causality::Independent).expect("declared"));
            assert!(model.get_real(time).is_none() && !model.set_real(time, 0.0), "{}: time is not the model's", entry.identifier);
            let past = value_reference(variables.len());
            for vr in [0, past] {
                assert!(model.get_real(vr).is_none() && !model.set_real(vr, 0.0) && model.get_boolean(vr).is_none(), "vr {vr}");
            }
        }
    }
}
