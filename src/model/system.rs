//! A model that is not an absorber: it declares every variable itself,
//! inputs and outputs included, and steps with its inputs held. The first
//! is the quarter car the absorbers are connected to (`src/vehicle/`).
//! [`SystemAdapter`] gives it what [`super::Adapter`] gives an absorber:
//! the rows every FMU has, the value-reference layout, start values, the
//! check after each step and the state as bytes.

use model_description::{index_of, value_reference, Value, Variable};

use super::adapter::{append_state, common_tail, first_non_finite, get_each, read_state, set_each, start_values, IDENTIFIER, STEPS};
use super::continuous::{append_derivatives_and_indicators, Layout, Row};
use super::{Notify, StepFailure, Variables};

/// One self-contained model. Implementations know nothing of C or of the
/// FMI state machine; their struct is their FMU state (hence serde).
pub trait System: Variables<Spec = ()> + Default + Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// FMI model identifier (also the name of the shared library in the FMU).
    const IDENTIFIER: &'static str;
    /// Human-readable one-line description.
    const DESCRIPTION: &'static str;

    /// Its event indicators (Model Exchange), in the order of [`System::indicators`].
    const INDICATORS: &'static [Variable] = &[];

    /// Check the parameters, set the initial state and the outputs.
    fn initialize(&mut self) -> Result<(), String>;

    /// Advance from time `t` [s] by `h` [s] with the inputs held over the step.
    fn step(&mut self, t: f64, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure>;

    /// Whether Model Exchange can run these parameters, or why not.
    fn model_exchange(&self) -> Result<(), String> {
        Ok(())
    }

    /// The time of the equations (Model Exchange) [s].
    fn set_time(&mut self, t: f64);

    /// The outputs at the present time, states (the rows marked
    /// `.state(..)`) and inputs.
    fn outputs(&mut self);

    /// The time derivatives of the states, in row order, there (after
    /// [`System::outputs`]): the equations the step integrates.
    fn rates(&self, dx: &mut [f64]);

    /// The event indicators there.
    fn indicators(&self, _z: &mut [f64]) {}

    /// An event: the discrete states from the continuous ones.
    fn event(&mut self, _notify: &mut dyn Notify) {}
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
    /// The time now [s]: where the next step starts.
    pub(super) time: f64,
    /// The last initialisation succeeded: the parameters are valid.
    pub(super) ready: bool,
    /// Where the continuous states, their derivatives and the event
    /// indicators sit (Model Exchange); derived from the rows.
    #[serde(skip, default = "layout::<S>")]
    layout: Layout,
}

/// The continuous-time layout of `S`'s table.
fn layout<S: System>() -> Layout {
    Layout::of(&SystemAdapter::<S>::variables(), S::COUNT as usize, S::INDICATORS.len())
}

impl<S: System> Default for SystemAdapter<S> {
    /// A model at the start values of its rows (one source).
    fn default() -> Self {
        let mut adapter = SystemAdapter { model: S::default(), steps: 0, last_h: None, time: 0.0, ready: false, layout: layout::<S>() };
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
        append_derivatives_and_indicators(&mut rows, S::INDICATORS);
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

    /// What a row past the model's own is.
    fn past(&self, vr: u32) -> Option<Row> {
        let k = Self::row(vr)?;
        (k >= S::COUNT).then(|| self.layout.row(k))
    }

    /// Which of the trailing rows `vr` is.
    fn own(&self, vr: u32) -> Option<u32> {
        match self.past(vr)? {
            Row::Tail(k) => Some(k),
            _ => None,
        }
    }

    pub fn get_real(&self, vr: u32) -> Option<f64> {
        match self.past(vr) {
            None => self.model.get_real(Self::row(vr)?),
            Some(Row::Derivative(d)) => Some(self.derivatives()[d]),
            Some(Row::Indicator(z)) => Some(self.indicators()[z]),
            Some(Row::Tail(_)) => None,
        }
    }

    /// Write a Real without checks (the FMI layer checks); false if `vr`
    /// is not a Real.
    pub fn set_real(&mut self, vr: u32, x: f64) -> bool {
        Self::row(vr).is_some_and(|k| k < S::COUNT && self.model.set_real(k, x))
    }

    /// See [`crate::registry::Model::get_reals`].
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), usize> {
        get_each(vrs, out, |vr| self.get_real(vr))
    }

    /// See [`crate::registry::Model::set_reals`].
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64], admit: impl FnMut(u32, f64) -> bool) -> Result<(), usize> {
        set_each(vrs, values, admit, |vr, x| {
            self.set_real(vr, x);
        })
    }

    pub fn get_boolean(&self, vr: u32) -> Option<bool> {
        self.model.get_boolean(Self::row(vr)?)
    }

    pub fn set_boolean(&mut self, vr: u32, b: bool) -> bool {
        Self::row(vr).is_some_and(|k| self.model.set_boolean(k, b))
    }

    pub fn get_integer(&self, vr: u32) -> Option<i32> {
        (self.own(vr) == Some(STEPS)).then_some(self.steps)
    }

    pub fn get_string(&self, vr: u32) -> Option<&'static str> {
        (self.own(vr) == Some(IDENTIFIER)).then_some(S::IDENTIFIER)
    }

    /// The continuous-time layout (Model Exchange).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The continuous states, in state order.
    pub fn continuous_states(&self) -> Vec<f64> {
        self.layout.states.iter().map(|&vr| self.get_real(vr).expect("a state is a Real")).collect()
    }

    /// Write the continuous states (the caller checks their number and
    /// that they are finite).
    pub fn set_continuous_states(&mut self, x: &[f64]) {
        for (&vr, &value) in self.layout.states.clone().iter().zip(x) {
            self.set_real(vr, value);
        }
    }

    /// The time now [s] (the start time at initialisation; Model
    /// Exchange: the time of the equations).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
        self.model.set_time(t);
    }

    /// The outputs at the present time, states and inputs.
    pub fn refresh(&mut self) {
        self.model.outputs();
    }

    /// The time derivatives of the states, in state order; 0 before a
    /// successful initialisation (the equations are not defined then).
    pub fn derivatives(&self) -> Vec<f64> {
        let mut dx = vec![0.0; self.layout.states.len()];
        if self.ready {
            self.model.rates(&mut dx);
        }
        dx
    }

    /// The event indicators (0 before a successful initialisation).
    pub fn indicators(&self) -> Vec<f64> {
        let mut z = vec![0.0; S::INDICATORS.len()];
        if self.ready {
            self.model.indicators(&mut z);
        }
        z
    }

    pub fn event(&mut self, notify: &mut dyn Notify) {
        self.model.event(notify);
    }

    /// A system steps exactly: it keeps no tolerance.
    pub fn tolerance(&mut self, _rtol: f64) -> Option<f64> {
        None
    }

    /// Whether Model Exchange can run these parameters, or why not.
    pub fn model_exchange(&self) -> Result<(), String> {
        self.model.model_exchange()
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

    /// Advance from time `t` [s] by `h` [s] with the inputs held.
    pub fn do_step(&mut self, t: f64, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        self.model.step(t, h, notify)?;
        self.time = t + h;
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
