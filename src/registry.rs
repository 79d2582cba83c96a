//! The absorber types this library serves. `fmi2Instantiate` picks one by
//! the GUID it is handed; `build-fmu` writes one FMU per entry.

use model_description::{Capabilities, LogCategory, ModelInfo, Variable};

use crate::absorber::hydraulic::Hydraulic;
use crate::absorber::pneumatic::Pneumatic;
use crate::absorber::rack_pinion::RackPinion;
use crate::absorber::ball_screw::BallScrew;
use crate::absorber::cable::Cable;
use crate::fmi::hot::HotCalls;
use crate::model::{Absorber, DynModel, Fmu};

/// One absorber type, type-erased.
pub struct ModelEntry {
    pub identifier: &'static str,
    pub description: &'static str,
    /// HTML fragment describing the physics.
    pub doc: &'static str,
    pub variables: fn() -> Vec<Variable>,
    pub create: fn() -> Box<dyn DynModel>,
    /// The per-step FMI calls compiled for the type `create` makes.
    pub hot: HotCalls,
}

/// The entry of absorber type `A` (also for test models).
pub const fn entry<A: Absorber>() -> ModelEntry {
    fn create<A: Absorber>() -> Box<dyn DynModel> {
        Box::new(Fmu::<A>::new())
    }
    ModelEntry {
        identifier: A::IDENTIFIER,
        description: A::DESCRIPTION,
        doc: A::DOC,
        variables: Fmu::<A>::variables,
        create: create::<A>,
        hot: HotCalls::of::<Fmu<A>>(),
    }
}

pub static MODELS: &[ModelEntry] = &[
    entry::<RackPinion>(),
    entry::<Hydraulic>(),
    entry::<Pneumatic>(),
    entry::<BallScrew>(),
    entry::<Cable>(),
];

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
        let text = format!("{}|{}|{:?}|{:?}", self.identifier, env!("CARGO_PKG_VERSION"), CAPABILITIES, (self.variables)());
        let (a, b) = (fnv1a(text.as_bytes(), 0xcbf2_9ce4_8422_2325), fnv1a(text.as_bytes(), 0x8422_2325_cbf2_9ce4));
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            a >> 32,
            (a >> 16) & 0xffff,
            a & 0xffff,
            b >> 48,
            b & 0xffff_ffff_ffff
        )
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
