//! The FMI 2.0 Co-Simulation C ABI. Generic over the model: it drives a
//! [`crate::model::DynModel`] and knows nothing of absorbers.

pub mod exports;
pub mod guard;
pub mod hot;
pub mod instance;
pub mod logger;
pub mod snapshot;
pub mod state;
pub mod types;
