//! FMI 2.0 and FMI 3.0 Co-Simulation FMUs of energy-harvesting shock absorbers.
//!
//! Layers, each knowing only the one below it:
//! - [`fmi`]: the C ABIs (the 34 `fmi2*` and 75 `fmi3*` symbols), the standards' state
//!   machine, logging and the panic guard. Knows nothing of absorbers.
//! - [`model`]: the FMI-agnostic contract of an absorber (variable table,
//!   step) and the generic adapter the FMI layer drives.
//! - [`absorber`]: one file of physics per published design.
//! - [`physics`], [`solver`]: components and the stiff integrator they share.
//! - [`registry`]: the list of absorber types this library serves.

// Every transcendental function goes through the pure-Rust `libm` crate, not
// std's f64 methods (the platform's libm): outputs are bit-identical on
// linux64, win64 and aarch64. clippy.toml lists the methods this denies.
#![deny(clippy::disallowed_methods)]

pub mod absorber;
pub mod fmi;
pub mod model;
pub mod physics;
pub mod registry;
pub mod solver;
pub mod validate;
pub mod vehicle;
