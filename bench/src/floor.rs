//! The compute floor: each model's own `Absorber::step` called directly —
//! the same equations and integrator as in the FMU, without the FMI layer
//! (no guard, state checks, value-reference dispatch, range checks) and
//! without the adapter's bookkeeping (P_mech, the NaN/inf check, the step
//! counter, the record for output derivatives). It still forms what the
//! model's equations read: the acceleration and the piston position.
//!
//! The one place that names the concrete model types: add a line per type.

use std::hint::black_box;

use ehsa::absorber::ball_screw::BallScrew;
use ehsa::absorber::cable::Cable;
use ehsa::absorber::hydraulic::Hydraulic;
use ehsa::absorber::pneumatic::Pneumatic;
use ehsa::absorber::rack_pinion::RackPinion;
use ehsa::model::{Absorber, DynModel, Fmu, Io, Notify};

use crate::Stepper;

/// The floor of the model with FMI identifier `identifier`, initialised
/// at its start values, or `None` for a type not listed here.
pub fn for_model(identifier: &str) -> Option<Result<Box<dyn Stepper>, String>> {
    Some(match identifier {
        "RackPinionEHSA" => Floor::<RackPinion>::boxed(),
        "HydraulicEHSA" => Floor::<Hydraulic>::boxed(),
        "PneumaticEHSA" => Floor::<Pneumatic>::boxed(),
        "BallScrewEHSA" => Floor::<BallScrew>::boxed(),
        "CableEHSA" => Floor::<Cable>::boxed(),
        _ => return None,
    })
}

struct Quiet;

impl Notify for Quiet {
    fn warning(&mut self, _message: &str) {}
}

struct Floor<A: Absorber> {
    model: A,
    io: Io,
}

impl<A: Absorber> Floor<A> {
    fn boxed() -> Result<Box<dyn Stepper>, String> {
        let mut fmu = Fmu::<A>::new();
        fmu.initialize()?;
        Ok(Box::new(Floor { model: fmu.model, io: fmu.io }))
    }
}

impl<A: Absorber> Stepper for Floor<A> {
    fn steps(&mut self, velocity: &[f64], r_load: f64, h: f64, out: &mut [f64; 2]) -> Result<(), String> {
        let io = &mut self.io;
        for &v in velocity {
            (io.a, io.v, io.r_load) = ((v - io.v) / h, v, r_load);
            self.model.step(h, io, &mut Quiet).map_err(|e| format!("{}: {}", A::IDENTIFIER, e.reason))?;
            io.x += v * h; // the models read the stroke position (chamber volumes, cable stretch)
            *out = black_box([io.f, io.p_elec]);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    /// A model added to the registry without its line above would drop out
    /// of the floor column silently: fail instead.
    #[test]
    fn every_registry_model_has_a_floor_that_steps() {
        for entry in ehsa::registry::MODELS {
            let mut floor = super::for_model(entry.identifier)
                .unwrap_or_else(|| panic!("{}: add it to bench/src/floor.rs", entry.identifier))
                .unwrap();
            let mut out = [0.0; 2];
            floor.steps(&[0.1, 0.12, 0.13], crate::R_LOAD, 1e-3, &mut out).unwrap();
            assert!(out[0] > 0.0 && out[1] > 0.0, "{}: F, P_elec = {out:?} at v > 0", entry.identifier);
        }
    }
}
