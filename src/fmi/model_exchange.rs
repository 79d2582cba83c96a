//! The Model Exchange calls of an [`Instance`] (FMI 2.0 §3.2, FMI 3.0
//! §3.2), in safe Rust: the host integrates the model's continuous states;
//! this reads them out, takes them back, and evaluates the model's
//! equations at the time, states and inputs the host sets.

use super::instance::{Events, Failure, FmiResult, Instance};
use super::logger::Category;
use super::state::{Func, State};
use super::types::Status;

/// Discrete updates within one event after which the iteration is given up.
const MAX_EVENT_ITERATIONS: usize = 16;

impl Instance {
    pub fn enter_event_mode(&mut self) -> FmiResult {
        self.state = State::EventMode;
        Ok(Status::Ok)
    }

    pub fn enter_continuous_time_mode(&mut self) -> FmiResult {
        self.state = State::ContinuousTimeMode;
        Ok(Status::Ok)
    }

    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates: the discrete states
    /// (the diode's side, the limit flags) from the continuous ones, to a
    /// fixed point. Each update is a function of the continuous states
    /// alone, so the second finds nothing to change and no further
    /// iteration is asked of the host; a model whose updates do not settle
    /// is refused, its discrete states as they were.
    pub fn update_discrete_states(&mut self, func: Func) -> FmiResult {
        self.fresh();
        let start = self.model.clone();
        for _ in 0..MAX_EVENT_ITERATIONS {
            let before = saved(&self.model);
            self.model.event(&mut Events { logger: &self.logger });
            if saved(&self.model) == before {
                self.dirty = true;
                return Ok(Status::Ok);
            }
        }
        self.model = start;
        Err(self.fail(func, format!("the event iteration did not settle after {MAX_EVENT_ITERATIONS} updates of the discrete states")))
    }

    /// No step event: every switch is located by an event indicator.
    pub fn completed_integrator_step(&mut self) -> FmiResult {
        Ok(Status::Ok)
    }

    pub fn set_time(&mut self, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(self.fail(Func::SetTime, format!("time {t} is not a finite number")));
        }
        self.clock.time = t;
        self.model.set_time(t);
        self.dirty = true;
        Ok(Status::Ok)
    }

    /// The states the host integrated: all finite and as many as the model
    /// has, or nothing changes.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        let func = Func::SetContinuousStates;
        self.count(func, x.len(), self.number_of_states(), "nx")?;
        if let Some((k, bad)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(self.fail(func, format!("state {k} ({}) = {bad} is not a finite number", self.state_name(k))));
        }
        self.model.set_continuous_states(x);
        self.dirty = true;
        Ok(Status::Ok)
    }

    /// The continuous states (in initialization mode, the initial ones of
    /// the parameters set); Discard if one is not finite (a failed
    /// initialisation left it so).
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> FmiResult {
        let func = Func::GetContinuousStates;
        self.count(func, out.len(), self.number_of_states(), "nx")?;
        self.evaluated(func, out, |model| model.continuous_states(), |inst, k| inst.state_name(k))
    }

    pub fn get_nominals(&mut self, out: &mut [f64]) -> FmiResult {
        self.count(Func::GetNominalsOfContinuousStates, out.len(), self.number_of_states(), "nx")?;
        out.copy_from_slice(&self.model.layout().nominals);
        Ok(Status::Ok)
    }

    /// The state derivatives now; Discard, with the variable, if the
    /// equations give a value that is not finite there (no such value
    /// reaches the host).
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> FmiResult {
        let func = Func::GetDerivatives;
        self.count(func, out.len(), self.number_of_states(), "nx")?;
        self.evaluated(func, out, |model| model.derivatives(), |inst, k| format!("der({})", inst.state_name(k)))
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> FmiResult {
        let func = Func::GetEventIndicators;
        self.count(func, out.len(), self.number_of_indicators(), "ni")?;
        self.evaluated(func, out, |model| model.indicators(), |_, k| format!("event indicator {k}"))
    }

    pub fn number_of_states(&self) -> usize {
        self.model.layout().states.len()
    }

    pub fn number_of_indicators(&self) -> usize {
        self.model.layout().indicators as usize
    }

    /// `values` from the equations at the present time, states and inputs.
    fn evaluated(
        &mut self,
        func: Func,
        out: &mut [f64],
        values: impl Fn(&crate::registry::Model) -> Vec<f64>,
        name: impl Fn(&Self, usize) -> String,
    ) -> FmiResult {
        self.refresh_initial()?;
        self.fresh();
        let values = values(&self.model);
        if let Some((k, bad)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Ok(self.out_of_range(func, &name(self, k), *bad));
        }
        out.copy_from_slice(&values);
        Ok(Status::Ok)
    }

    /// Discard, with a message, for `what` = `bad` (not finite): the host's
    /// integrator tried states or a time where the equations fail, and
    /// tries a shorter step (the instance's state is unchanged).
    #[cold]
    pub(super) fn out_of_range(&self, func: Func, what: &str, bad: f64) -> Status {
        let message = format!("{}: {what} = {bad} at t = {} s: the equations are out of their range", self.name(func), self.clock.time);
        self.logger.log(Status::Discard, Category::StatusDiscard, &message);
        Status::Discard
    }

    /// The name of state `k`.
    fn state_name(&self, k: usize) -> String {
        let vr = self.model.layout().states[k];
        self.variables[model_description::index_of(vr).expect("a state's value reference")].name.to_string()
    }

    /// An array of `given` elements where the model has `expected`.
    fn count(&self, func: Func, given: usize, expected: usize, what: &str) -> Result<(), Failure> {
        if given == expected {
            Ok(())
        } else {
            Err(self.fail(func, format!("{what} = {given}, but {} has {expected}", self.entry.identifier)))
        }
    }
}

/// The model's bytes: what an event changed, if anything.
fn saved(model: &crate::registry::Model) -> Vec<u8> {
    let mut bytes = Vec::new();
    model.save(&mut bytes);
    bytes
}
