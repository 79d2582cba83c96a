//! The FMI 2.0 and 3.0 C ABIs, Co-Simulation and Model Exchange, and the standards' rules: the state
//! table, which variable may be set when, the call order. It drives a
//! [`crate::registry::Model`] and knows nothing of absorbers. `unsafe`
//! lives in `exports` and `exports3` (C pointers in), `ffi` (their shared checks), `guard` (the instance handle),
//! `snapshot` (the state handle) and `logger` (the callback) only.

pub mod exports;
pub mod exports3;
pub mod ffi;
pub mod guard;
pub mod instance;
pub mod logger;
pub mod model_exchange;
pub mod settable;
pub mod snapshot;
pub mod state;
pub mod types;
pub mod types3;
