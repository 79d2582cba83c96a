//! The absorber types this library serves: the closed [`Model`] enum and
//! its entries, listed in `src/absorber/mod.rs` (one line per absorber).
//! `fmi2Instantiate` picks one by the GUID it is handed; `build-fmu` writes
//! one FMU per entry of [`MODELS`].

use model_description::{Capabilities, LogCategory, ModelInfo, Variable};

pub use crate::absorber::{Model, ModelEntry, MODELS, TEST_MODELS};

/// What the FMI layer implements, for the model description.
pub const CAPABILITIES: Capabilities = Capabilities {
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: true,
    provides_adjoint_derivatives: true,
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
        guid(self.identifier, &(self.variables)())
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
