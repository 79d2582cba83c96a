//! A model that is not an absorber: it declares every variable itself,
//! inputs and outputs included, and steps with its inputs held. The first
//! is the quarter car the absorbers are connected to (`src/vehicle/`).
//! [`SystemAdapter`] gives it what [`super::Adapter`] gives an absorber:
//! the rows every FMU has, the value-reference layout, start values, the
//! check after each step and the state as bytes.

use model_description::{index_of, value_reference, Value, Variable};

use super::adapter::{append_state, common_tail, first_non_finite, read_state, start_values, IDENTIFIER, STEPS};
use super::{Notify, StepFailure, Variables};

/// One self-contained model. Implementations know nothing of C or of the
/// FMI state machine; their struct is their FMU state (hence serde).
pub trait System: Variables<Spec = ()> + Default + Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// FMI model identifier (also the name of the shared library in the FMU).
    const IDENTIFIER: &'static str;
    /// Human-readable one-line description.
    const DESCRIPTION: &'static str;

    /// Check the parameters, set the initial state and the outputs.
    fn initialize(&mut self) -> Result<(), String>;

    /// Advance by `h` [s] with the inputs held over the step.
    fn step(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure>;
}

/// A [`System`] with the bookkeeping every FMU shares.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct SystemAdapter<S: System> {
    pub model: S,
    /// Communication steps completed since initialisation.
    pub steps: i32,
    /// The last step's size [s], for directional derivatives.
    pub(super) last_h: Option<f64>,
    /// The last initialisation succeeded: the parameters are valid.
    pub(super) ready: bool,
}

impl<S: System> Default for SystemAdapter<S> {
    /// A model at the start values of its rows (one source).
    fn default() -> Self {
        let mut adapter = SystemAdapter { model: S::default(), steps: 0, last_h: None, ready: false };
        for (vr, start) in start_values(&Self::variables()) {
            let _written = match start {
                Value::Real(x) => adapter.set_real(vr, x),
                Value::Boolean(b) => adapter.set_boolean(vr, b),
            };
        }
        adapter
    }
}

impl<S: System> SystemAdapter<S> {
    /// All variables in value-reference order.
    pub fn variables() -> Vec<Variable> {
        let mut rows = Vec::new();
        S::rows(&(), &mut rows);
        common_tail(&mut rows, "FMI model identifier of this model");
        rows
    }

    pub fn identifier(&self) -> &'static str {
        S::IDENTIFIER
    }

    /// The model's row of value reference `vr`.
    fn row(vr: u32) -> Option<u32> {
        index_of(vr).map(|k| k as u32)
    }

    /// Which of the trailing rows `vr` is.
    fn own(vr: u32) -> Option<u32> {
        Self::row(vr)?.checked_sub(S::COUNT)
    }

    pub fn get_real(&self, vr: u32) -> Option<f64> {
        self.model.get_real(Self::row(vr)?)
    }

    /// Write a Real without checks (the FMI layer checks); false if `vr`
    /// is not a Real.
    pub fn set_real(&mut self, vr: u32, x: f64) -> bool {
        Self::row(vr).is_some_and(|k| self.model.set_real(k, x))
    }

    pub fn get_boolean(&self, vr: u32) -> Option<bool> {
        self.model.get_boolean(Self::row(vr)?)
    }

    pub fn set_boolean(&mut self, vr: u32, b: bool) -> bool {
        Self::row(vr).is_some_and(|k| self.model.set_boolean(k, b))
    }

    pub fn get_integer(&self, vr: u32) -> Option<i32> {
        (Self::own(vr) == Some(STEPS)).then_some(self.steps)
    }

    pub fn get_string(&self, vr: u32) -> Option<&'static str> {
        (Self::own(vr) == Some(IDENTIFIER)).then_some(S::IDENTIFIER)
    }

    /// Back to the start values.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// The name and value of the first Real that is NaN or infinite: no
    /// such value may reach the host.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        let reals = (0..S::COUNT as usize).map(value_reference).filter_map(|vr| Some((vr, self.get_real(vr)?)));
        first_non_finite(Self::variables, reals)
    }

    /// Check the parameters and set the initial state and outputs; on
    /// failure the model stays unusable until a successful one.
    pub fn initialize(&mut self) -> Result<(), String> {
        (self.steps, self.last_h, self.ready) = (0, None, false);
        self.model.initialize()?;
        if let Some((name, x)) = self.first_non_finite() {
            return Err(format!("{name} = {x} at initialisation: the parameters are out of the model's range"));
        }
        self.ready = true;
        Ok(())
    }

    /// Advance by `h` [s] with the inputs held.
    pub fn do_step(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        self.model.step(h, notify)?;
        if let Some((name, x)) = self.first_non_finite() {
            return Err(StepFailure { done: 0.0, reason: format!("the model produced {name} = {x}") });
        }
        self.steps = self.steps.saturating_add(1);
        self.last_h = Some(h);
        Ok(())
    }

    /// Append the complete state in a pointer-free byte form.
    pub fn save(&self, out: &mut Vec<u8>) {
        append_state(self, out);
    }

    /// The state that [`Self::save`] wrote; the bytes must be used up exactly.
    pub fn load(bytes: &[u8]) -> Result<Self, String> {
        read_state(bytes)
    }
}
