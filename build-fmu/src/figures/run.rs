//! One model run through the library's own Rust API (the calls the FMI
//! layer makes): what the figures plot is what the packaged binary computes.

use ehsa::model::Silent;
use ehsa::registry::{Model, ModelEntry};
use model_description::Variable;

/// A model of `entry` at its start values, with the Real `parameters`
/// written by name before initialisation.
pub struct Run {
    model: Model,
    variables: Vec<Variable>,
    identifier: &'static str,
    /// Where the next step starts [s].
    time: f64,
}

impl Run {
    pub fn new(entry: &ModelEntry, parameters: &[(&str, f64)]) -> Result<Run, String> {
        let mut run = Run { model: (entry.create)(), variables: (entry.variables)(), identifier: entry.identifier, time: 0.0 };
        for &(name, x) in parameters {
            run.set(name, x)?;
        }
        Ok(run)
    }

    fn vr(&self, name: &str) -> Result<u32, String> {
        model_description::value_reference_of(&self.variables, name).ok_or_else(|| format!("{}: no variable {name}", self.identifier))
    }

    /// Write the Real `name` (the FMI layer's range checks are not made:
    /// the callers write values inside the declared ranges).
    pub fn set(&mut self, name: &str, x: f64) -> Result<(), String> {
        let vr = self.vr(name)?;
        self.model.set_real(vr, x).then_some(()).ok_or_else(|| format!("{}: {name} is not a Real", self.identifier))
    }

    pub fn get(&self, name: &str) -> Result<f64, String> {
        self.model.get_real(self.vr(name)?).ok_or_else(|| format!("{}: {name} is not a Real", self.identifier))
    }

    pub fn initialize(&mut self) -> Result<(), String> {
        self.model.initialize().map_err(|e| format!("{}: {e}", self.identifier))
    }

    /// One step of `h` [s] with the inputs as set; no one watches its events.
    pub fn step(&mut self, h: f64) -> Result<(), String> {
        let t = self.time;
        self.model.do_step(t, h, &mut Silent).map_err(|e| format!("{}: {}", self.identifier, e.reason))?;
        self.time = t + h;
        Ok(())
    }
}
