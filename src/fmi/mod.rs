//! The FMI 2.0 Co-Simulation C ABI and the standard's rules: the state
//! table, which variable may be set when, the call order. It drives a
//! [`crate::registry::Model`] and knows nothing of absorbers. `unsafe`
//! lives in `exports` (C pointers in), `guard` (the instance handle),
//! `snapshot` (the state handle) and `logger` (the callback) only.

pub mod exports;
pub mod guard;
pub mod instance;
pub mod logger;
pub mod settable;
pub mod snapshot;
pub mod state;
pub mod types;
