//! FMI 2.0 and 3.0 model description from a variable table.
//!
//! A model declares each variable once as a [`Variable`]; the FMU library
//! derives value references and get/set dispatch from the same table, and
//! [`write_xml`] turns it into `modelDescription.xml`. Nothing here knows
//! about absorbers or C pointers.

mod units;
mod variable;
mod xml;

pub use units::P_ATM;
pub use units::{unit, DisplayUnit, Unit, UNITS};
pub use variable::{Causality, Initial, Kind, State, Value, Variability, Variable};
pub use xml::{write_xml, FmiVersion};

/// Capability flags: each must be true exactly where the feature works.
/// They hold for both interfaces where the standards define them for both;
/// the Co-Simulation ones (input and output derivatives) only there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Capabilities {
    /// A `<ModelExchange>` interface beside `<CoSimulation>`.
    pub model_exchange: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    /// FMI 3.0 only (`fmi3GetAdjointDerivative`); FMI 2.0 has no such function.
    pub provides_adjoint_derivatives: bool,
    /// FMI 2.0 only: FMI 3.0 has no attribute for it.
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
}

/// The value reference of the variable at `index` of a model's table: its
/// 1-based position in `ModelVariables`. FMI lets value references be any
/// numbers; position + 1 is what importers that read FMI 3.0's
/// value-reference `dependencies` as FMI 2.0's 1-based indices (OMSimulator)
/// also find there.
pub const fn value_reference(index: usize) -> u32 {
    index as u32 + 1
}

/// The value reference of the variable called `name` in the table `variables`.
pub fn value_reference_of(variables: &[Variable], name: &str) -> Option<u32> {
    variables.iter().position(|v| v.name == name).map(value_reference)
}

/// The table index of value reference `vr` (None for 0, which no variable has).
pub const fn index_of(vr: u32) -> Option<usize> {
    match vr.checked_sub(1) {
        Some(i) => Some(i as usize),
        None => None,
    }
}

/// Log categories, as (name, description).
pub type LogCategory = (&'static str, &'static str);

/// Everything the XML needs besides the variables.
#[derive(Clone, Debug)]
pub struct ModelInfo<'a> {
    pub model_name: &'a str,
    pub model_identifier: &'a str,
    pub guid: &'a str,
    pub description: &'a str,
    pub version: &'a str,
    pub generation_tool: &'a str,
    pub capabilities: Capabilities,
    pub log_categories: &'a [LogCategory],
    /// (startTime, stopTime, stepSize) [s]
    pub default_experiment: (f64, f64, f64),
}
