//! What an absorber model is, apart from FMI: variables declared once on
//! its struct, an initialisation and a step. [`Adapter`] wraps any
//! [`Absorber`] with the common inputs and outputs and the bookkeeping
//! every model shares.

mod adapter;
mod alarm;
mod common;
mod derivatives;
mod design;
mod system;
mod variables;

pub use adapter::{Adapter, LastStep};
pub use alarm::Alarm;
#[cfg(test)]
pub use alarm::Heard;
pub use common::{Io, V_MAX};
pub use derivatives::A_MAX;
pub use design::Design;
pub use ehsa_derive::Variables;
pub use system::{System, SystemAdapter};
pub use variables::Variables;

/// Sink for what a model wants the user to know during a step.
pub trait Notify {
    /// The model reached a physical limit (an end stop, a rated speed or
    /// current, cavitation): information for the user, not a failure; the
    /// step still succeeds. Models call it through [`Alarm`], once per
    /// instance and limit.
    fn event(&mut self, message: &str);
}

/// Ignores every event: for the steps no user watches (probes and trial
/// steps on clones, benchmarks); the user hears of a limit when a real step
/// reaches it.
pub struct Silent;

impl Notify for Silent {
    fn event(&mut self, _message: &str) {}
}

/// A step that could be done only partly.
#[derive(Clone, Debug, PartialEq)]
pub struct StepFailure {
    /// Time [s] from the step's start up to which the state is valid.
    pub done: f64,
    pub reason: String,
}

/// One absorber model. Implementations know nothing of C or of the FMI state
/// machine; they read inputs from and write common outputs to [`Io`], and
/// declare their own variables with `#[derive(Variables)]`.
///
/// Serde is required because the FMU state (`fmi2GetFMUstate`,
/// `fmi2SerializeFMUstate`) is the model struct itself.
pub trait Absorber: Variables<Spec = ()> + Default + Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// FMI model identifier (also the name of the shared library in the FMU).
    const IDENTIFIER: &'static str;
    /// Human-readable one-line description.
    const DESCRIPTION: &'static str;
    /// Published designs of this absorber (parameter sets for a car).
    const DESIGNS: &'static [Design] = &[];

    /// Check the parameters, derive what follows from them, set the initial
    /// state and the outputs at the start time. `io` holds the start inputs.
    fn initialize(&mut self, io: &mut Io) -> Result<(), String>;

    /// Advance by `h` [s] with the inputs in `io` held over the step. On
    /// return `io` holds the outputs at the end of the step (the adapter
    /// advances `io.x` and `io.p_mech` itself, after this call).
    fn step(&mut self, h: f64, io: &mut Io, notify: &mut dyn Notify) -> Result<(), StepFailure>;

    /// Integrate from now on with the general stiff integrator at relative
    /// tolerance `rtol` instead of the model's own step: the reference of
    /// the integration-error checks (tests, `ehsa-bench`). Call it after
    /// `initialize`. A model whose step is exact ignores it.
    fn reference(&mut self, _rtol: f64) {}
}
