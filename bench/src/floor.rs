//! The compute floor: each model's own `Absorber::step` called directly —
//! the same equations and integrator as in the FMU, without the FMI layer
//! (no guard, state checks, value-reference dispatch, range checks) and
//! without the adapter's bookkeeping (P_mech, the NaN/inf check, the step
//! counter, the record for output derivatives). It still forms what the
//! model's equations read: the acceleration and the piston position.
//!
//! Every model of the registry has one: none is named here.

use std::hint::black_box;

use ehsa::model::Silent;
use ehsa::registry::{self, Model};

use crate::Stepper;

/// The floor of the model with FMI identifier `identifier`, initialised
/// at its start values, or `None` for a type the registry does not list.
pub fn for_model(identifier: &str) -> Option<Result<Box<dyn Stepper>, String>> {
    make(identifier, None, &[])
}

/// [`for_model`] with `parameters` (name, value) set before initialisation.
pub fn with_parameters(identifier: &str, parameters: &[(&str, f64)]) -> Option<Result<Box<dyn Stepper>, String>> {
    make(identifier, None, parameters)
}

/// The same, switched to reference mode after `initialize`
/// ([`Model::reference`]: the general stiff integrator at relative
/// tolerance `rtol`; a model whose step is exact ignores it). The
/// accuracy table's reference of the integration error.
pub fn reference_model(identifier: &str, rtol: f64) -> Option<Result<Box<dyn Stepper>, String>> {
    make(identifier, Some(rtol), &[])
}

/// The model of `identifier` with `parameters` (name, value) set before
/// initialisation, with its default settings or (`rtol`) in reference mode.
pub fn make(identifier: &str, rtol: Option<f64>, parameters: &[(&str, f64)]) -> Option<Result<Box<dyn Stepper>, String>> {
    let entry = registry::by_identifier(identifier)?;
    let mut model = (entry.create)();
    let variables = (entry.variables)();
    for &(name, value) in parameters {
        let Some(vr) = model_description::value_reference_of(&variables, name) else {
            return Some(Err(format!("{identifier} has no variable {name}")));
        };
        if !model.set_real(vr, value) {
            return Some(Err(format!("{identifier}: {name} = {value} refused")));
        }
    }
    Some(model.initialize().map(|()| {
        if let Some(rtol) = rtol {
            model.reference(rtol);
        }
        Box::new(Floor { model, identifier: entry.identifier }) as Box<dyn Stepper>
    }))
}

struct Floor {
    model: Model,
    identifier: &'static str,
}

impl Stepper for Floor {
    fn steps(&mut self, inputs: &[[f64; 2]], h: f64, out: &mut [f64; 2]) -> Result<(), String> {
        for &[v, r_load] in inputs {
            let outputs = self.model.step_physics(v, r_load, h, &mut Silent).map_err(|e| format!("{}: {}", self.identifier, e.reason))?;
            *out = black_box(outputs);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    /// Every registered model has a floor, and it steps.
    #[test]
    fn every_registry_model_has_a_floor_that_steps() {
        for entry in ehsa::registry::MODELS {
            let mut floor = super::for_model(entry.identifier).expect("registered").unwrap();
            let mut out = [0.0; 2];
            floor
                .steps(&[[0.1, crate::signal::R_LOAD], [0.12, crate::signal::R_LOAD], [0.13, crate::signal::R_LOAD]], 1e-3, &mut out)
                .unwrap();
            assert!(out[0] > 0.0 && out[1] > 0.0, "{}: F, P_elec = {out:?} at v > 0", entry.identifier);
        }
    }
}
