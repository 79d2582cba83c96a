//! What an absorber model is, apart from FMI: variables declared once on
//! its struct, an initialisation and a step. [`Adapter`] wraps any
//! [`Absorber`] with the common inputs and outputs and the bookkeeping
//! every model shares.

mod adapter;
mod alarm;
mod common;
mod continuous;
mod derivatives;
mod design;
mod system;
mod variables;

pub use adapter::{Adapter, LastStep};
pub use alarm::Alarm;
#[cfg(test)]
pub use alarm::Heard;
pub use common::{Io, V_MAX};
pub use continuous::{Layout, Row};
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
    /// The generator current `I_gen` of [`Io`] is one of its continuous
    /// states (its first, before the rows it marks with `.state(..)`).
    const CURRENT_STATE: bool = false;
    /// Its event indicators (Model Exchange): the rows the host watches for
    /// sign changes, in the order [`Absorber::indicators`] writes them.
    const INDICATORS: &'static [model_description::Variable] = &[];

    /// Check the parameters, derive what follows from them, set the initial
    /// state and the outputs at the start time. `io` holds the start inputs.
    fn initialize(&mut self, io: &mut Io) -> Result<(), String>;

    /// Advance by `h` [s] with the inputs in `io` held over the step. On
    /// return `io` holds the outputs at the end of the step (the adapter
    /// advances `io.x` and `io.p_mech` itself, after this call).
    fn step(&mut self, h: f64, io: &mut Io, notify: &mut dyn Notify) -> Result<(), StepFailure>;

    /// The outputs at the present continuous states (the model's state
    /// rows, `io.i_gen` if [`Absorber::CURRENT_STATE`], `io.x`) and inputs:
    /// what Model Exchange reads at any time a host asks.
    fn outputs(&mut self, io: &mut Io);

    /// The time derivatives of the model's own continuous states (the
    /// current first if it is one, then its state rows in row order) at the
    /// present states and inputs; `io` holds the outputs of
    /// [`Absorber::outputs`] there. The same equations the step integrates.
    fn rates(&self, io: &Io, dx: &mut [f64]);

    /// The event indicators at the present states and inputs.
    fn indicators(&self, _io: &Io, _z: &mut [f64]) {}

    /// An event (Model Exchange event mode, and the end of every step):
    /// the discrete states (which diode conducts, the limit flags) from
    /// the present continuous ones.
    fn event(&mut self, _io: &Io, _notify: &mut dyn Notify) {}

    /// Integrate from now on at the host's relative tolerance `rtol`
    /// (`fmi2SetupExperiment`, `fmi3EnterInitializationMode`), called after
    /// `initialize`; the tolerance the model then keeps (another if `rtol`
    /// is beyond what its integrator can do). A model whose step is exact
    /// keeps none: it meets any tolerance.
    fn tolerance(&mut self, _rtol: f64) -> Option<f64> {
        None
    }

    /// Integrate from now on with the general stiff integrator at relative
    /// tolerance `rtol` instead of the model's own step: the reference of
    /// the integration-error checks (tests, `ehsa-bench`). Call it after
    /// `initialize`. A model whose step is exact ignores it.
    fn reference(&mut self, _rtol: f64) {}
}
