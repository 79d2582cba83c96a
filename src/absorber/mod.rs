//! One file of physics per published absorber design; none of them knows
//! about C pointers or the FMI state machine.
//!
//! The list below is the set of models this library serves: each line
//! declares the model's module and makes it a variant of the closed
//! [`Model`] enum and an entry of [`MODELS`] (one FMU each). A new absorber
//! is its file plus its line there; so is a system (a model with its own
//! interface, `crate::model::System`, such as the quarter car), in the
//! second list and [`SYSTEMS`]. `crate::registry` finds entries by GUID
//! and describes them to the FMI layer.

use model_description::Variable;

use crate::model::{Notify, StepFailure};

pub mod electromagnetic;
#[cfg(feature = "test-models")]
pub mod faults;

/// One absorber type: what the model description and the documentation
/// say about it, and how to make one.
pub struct ModelEntry {
    pub identifier: &'static str,
    /// Its module in `src/absorber/` (and `docs/models/<module>.md`).
    pub module: &'static str,
    pub description: &'static str,
    /// HTML fragment describing the physics.
    pub doc: &'static str,
    /// All variables in value-reference order. Built on each call: a
    /// static table would be lost when a host unloads the library.
    pub variables: fn() -> Vec<Variable>,
    /// A model at its start values.
    pub create: fn() -> Model,
    /// What the FMI layer offers for it.
    pub capabilities: model_description::Capabilities,
    /// HTML paragraph of the documentation on its interface.
    pub interface: &'static str,
}

/// Writes the [`Model`] enum, its dispatch by `match`, and the entries,
/// from one line per absorber: `module::Type`. Lines before the `;` are
/// served (each also declares its module); lines after it are test models
/// that no list holds (their modules are declared by hand).
macro_rules! absorbers {
    ($($(#[$m:meta])* $module:ident::$ty:ident),* $(,)? ;
     systems: $($spath:ident::$smodule:ident::$sty:ident),* $(,)? ;
     $($(#[$tm:meta])* $tmodule:ident::$tty:ident),* $(,)?) => {
        $($(#[$m])* pub mod $module;)*

        /// One absorber of any type this library serves.
        // One Model per instance, inside the instance's own allocation:
        // boxing the large variants would save nothing and add a pointer
        // to follow on every call.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone)]
        pub enum Model {
            $($(#[$m])* $ty($crate::model::Adapter<$module::$ty>),)*
            $($sty($crate::model::SystemAdapter<$crate::$spath::$smodule::$sty>),)*
            $($(#[$tm])* $tty($crate::model::Adapter<$tmodule::$tty>),)*
        }

        /// The models `build-fmu` packages, in this order.
        pub static MODELS: &[$crate::absorber::ModelEntry] = &[$($(#[$m])* entry!($module::$ty),)*];

        /// The systems `build-fmu` packages after the absorbers, in this order.
        pub static SYSTEMS: &[$crate::absorber::ModelEntry] = &[$(system_entry!($spath::$smodule::$sty),)*];

        /// Models for the tests only (they fail on purpose); no GUID reaches them.
        pub static TEST_MODELS: &[$crate::absorber::ModelEntry] = &[$($(#[$tm])* entry!($tmodule::$tty),)*];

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
                    $($(#[$m])* Model::$ty(_) => $crate::model::Adapter::<$module::$ty>::load(bytes).map(Model::$ty),)*
                    $(Model::$sty(_) => $crate::model::SystemAdapter::<$crate::$spath::$smodule::$sty>::load(bytes).map(Model::$sty),)*
                    $($(#[$tm])* Model::$tty(_) => $crate::model::Adapter::<$tmodule::$tty>::load(bytes).map(Model::$tty),)*
                }
            }
        }
    };
}

/// The entry of `module::Type`, with its variable table built once.
macro_rules! entry {
    ($module:ident::$ty:ident) => {{
        fn create() -> Model {
            Model::$ty($crate::model::Adapter::default())
        }
        use $crate::model::Absorber as _;
        $crate::absorber::ModelEntry {
            identifier: $module::$ty::IDENTIFIER,
            module: stringify!($module),
            description: $module::$ty::DESCRIPTION,
            doc: $module::$ty::DOC,
            variables: $crate::model::Adapter::<$module::$ty>::variables,
            create,
            capabilities: $crate::registry::CAPABILITIES,
            interface: $crate::registry::ABSORBER_INTERFACE,
        }
    }};
}

/// The entry of the system `path::module::Type`.
macro_rules! system_entry {
    ($spath:ident::$smodule:ident::$sty:ident) => {{
        fn create() -> Model {
            Model::$sty($crate::model::SystemAdapter::default())
        }
        use $crate::model::System as _;
        $crate::absorber::ModelEntry {
            identifier: $crate::$spath::$smodule::$sty::IDENTIFIER,
            module: stringify!($smodule),
            description: $crate::$spath::$smodule::$sty::DESCRIPTION,
            doc: $crate::$spath::$smodule::$sty::DOC,
            variables: $crate::model::SystemAdapter::<$crate::$spath::$smodule::$sty>::variables,
            create,
            capabilities: $crate::registry::SYSTEM_CAPABILITIES,
            interface: $crate::registry::SYSTEM_INTERFACE,
        }
    }};
}

absorbers! {
    rack_pinion::RackPinion,
    hydraulic::Hydraulic,
    pneumatic::Pneumatic,
    ball_screw::BallScrew,
    cable::Cable,
    #[cfg(feature = "sixth-model")] viscous::Viscous,
    ;
    systems: vehicle::quarter_car::QuarterCar,
    ;
    #[cfg(feature = "test-models")] faults::HalfWay,
    #[cfg(feature = "test-models")] faults::NanAbove,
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
}

/// What a system answers to a call only absorbers have (the FMI layer
/// refuses such calls by the entry's capabilities before they get here).
fn not_an_absorber() -> StepFailure {
    StepFailure { done: 0.0, reason: "not available for this model (see its capabilities)".into() }
}

#[cfg(test)]
mod tests {
    use model_description::{Causality, Kind};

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
            // The independent variable (time) is the FMI layer's clock, not the model's.
            let of_model = |v: &&model_description::Variable| v.causality != Causality::Independent;
            for (vr, v) in variables.iter().enumerate().filter(|(_, v)| of_model(v)) {
                match v.kind {
                    Kind::Real { .. } => assert!(model.set_real(vr as u32, value(vr)), "{}: {}", entry.identifier, v.name),
                    Kind::Boolean { .. } => assert!(model.set_boolean(vr as u32, vr % 2 == 1), "{}: {}", entry.identifier, v.name),
                    _ => continue,
                }
                written += 1;
            }
            for (vr, v) in variables.iter().enumerate().filter(|(_, v)| of_model(v)) {
                let at = format!("{}: {} (vr {vr})", entry.identifier, v.name);
                match v.kind {
                    // The breakaway speeds are stored as the Stribeck speed √2·v: one rounding.
                    Kind::Real { .. } => {
                        let x = model.get_real(vr as u32).unwrap_or_else(|| panic!("{at}: not readable"));
                        assert!((x - value(vr)).abs() <= 1e-15 * value(vr), "{at}: reads {x}");
                    }
                    Kind::Boolean { .. } => assert_eq!(model.get_boolean(vr as u32), Some(vr % 2 == 1), "{at}"),
                    _ => assert!(model.get_real(vr as u32).is_none() && !model.set_real(vr as u32, 0.0), "{at}: not a Real"),
                }
            }
            assert_eq!(written, variables.len() - 3, "{}: all but steps, model_identifier and time", entry.identifier);
            let time = variables.iter().position(|v| !of_model(&v)).expect("declared") as u32;
            assert!(model.get_real(time).is_none() && !model.set_real(time, 0.0), "{}: time is not the model's", entry.identifier);
            let n = variables.len() as u32;
            assert!(model.get_real(n).is_none() && !model.set_real(n, 0.0) && model.get_boolean(n).is_none());
        }
    }
}
