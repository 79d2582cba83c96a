//! The integrators the models share.
//!
//! Every absorber is stiff at a 1 ms communication step (electrical L/R down
//! to microseconds, pneumatic valves ~0.1 ms). Where a model is linear for
//! the held inputs its step is exact (`linear`); otherwise it integrates
//! with an L-stable linearly implicit scheme and adaptive sub-steps
//! (`rosenbrock`).

mod linear;
mod rosenbrock;
mod transient;

pub use linear::{Propagator, Span};
pub use rosenbrock::{integrate, integrate_kicked, kept_tolerance, Control, OdeSystem, SolveError};
pub use transient::Kick;
