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
pub use variable::{Causality, Initial, Kind, Value, Variability, Variable};
pub use xml::{write_xml, FmiVersion};

/// Co-simulation capability flags: each must be true exactly where the
/// feature works.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Capabilities {
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    /// FMI 3.0 only (`fmi3GetAdjointDerivative`); FMI 2.0 has no such function.
    pub provides_adjoint_derivatives: bool,
    /// FMI 2.0 only: FMI 3.0 has no attribute for it.
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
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
