//! The absorber types this library serves: the closed [`Model`] enum and
//! its entries, listed in `src/absorber/mod.rs` (one line per absorber).
//! `fmi2Instantiate` picks one by the GUID it is handed; `build-fmu` writes
//! one FMU per entry of [`MODELS`].

use model_description::{Capabilities, LogCategory, ModelInfo, Variable};

pub use crate::absorber::{Model, ModelEntry, MODELS, SYSTEMS, TEST_MODELS};

/// What the FMI layer implements, for the model description.
pub const CAPABILITIES: Capabilities = Capabilities {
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

/// The FMU documentation's paragraph on the interface every absorber shares.
pub const ABSORBER_INTERFACE: &str = "<h3>Interface common to every EHSA FMU</h3>\n<p>Inputs v [m/s] and R_load [Ω]; outputs F [N], P_elec [W] and the internal quantities below. Outputs are computed by fmi2DoStep from the inputs held over the step (fmi2GetReal after fmi2SetReal returns the last step's outputs). With fmi2SetRealInputDerivatives (dv/dt, order 1) v ramps over the step and the inertial force uses the master's acceleration. fmi2GetRealOutputDerivatives (order 1) gives the output trend; fmi2GetDirectionalDerivative the sensitivity of the outputs after the next step to the inputs held over it. The FMU state can be saved, restored and serialized (versioned, checksummed, pointer-free). Errors, warnings and events are reported through the FMI logger.</p>\n";

/// The FMU documentation's paragraph on what a system offers.
pub const SYSTEM_INTERFACE: &str =
    "<h3>Interface</h3>\n<p>Inputs and outputs as listed below; they are computed by fmi2DoStep from the inputs held over the step. \
fmi2GetDirectionalDerivative gives the sensitivity of the outputs after the next step to the inputs held over it; the inputs cannot ramp \
(canInterpolateInputs = false) and no output derivatives are provided. The FMU state can be saved, restored and serialized (versioned, \
checksummed, pointer-free). Errors, warnings and events are reported through the FMI logger.</p>\n";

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
        guid(self.identifier, &(self.variables)(), self.capabilities)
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
    let text = format!("{}|{}|{:?}|{:?}", identifier, env!("CARGO_PKG_VERSION"), capabilities, variables);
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
