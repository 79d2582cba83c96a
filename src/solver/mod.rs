//! The integrators the models share.
//!
//! Every absorber is stiff at a 1 ms communication step (electrical L/R down
//! to microseconds, pneumatic valves ~0.1 ms). Where a model is linear for
//! the held inputs its step is exact (`linear`: by matrix exponentials
//! built once per step and system; `modal`: by eigenvalues, for a system
//! seen once or a time inside the step); otherwise it integrates
//! with an L-stable linearly implicit scheme and adaptive sub-steps
//! (`rosenbrock`).

mod linear;
mod modal;
mod rosenbrock;
mod transient;

pub use linear::{Propagator, Span};
pub use modal::{Modes, Path};
pub use rosenbrock::{integrate, integrate_kicked, kept_tolerance, Control, OdeSystem, SolveError};
pub use transient::Kick;
