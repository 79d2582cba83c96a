//! Adding an absorber is its file, its module line in `src/absorber/mod.rs`
//! and its line in `src/registry.rs`. The test-only sixth model
//! (`src/absorber/viscous.rs`, feature `sixth-model`) is registered that way and nowhere else; here the library
//! serves it like the five: by its GUID, through the C ABI, with its own
//! variables after the common ones. `scripts/sixth-model.sh` runs this
//! with build-fmu, the bench, the Python tests and the examples.
#![cfg(feature = "sixth-model")]

mod common;

use ehsa::fmi::exports::*;
use ehsa::registry::{self, MODELS};

const ID: &str = "ViscousTestEHSA";

#[test]
fn the_sixth_model_is_registered_by_its_line_alone() {
    assert_eq!(MODELS.len(), 6);
    assert_eq!(MODELS.last().map(|m| m.identifier), Some(ID), "its line comes last among the absorbers in src/registry.rs");
    let entry = registry::by_identifier(ID).unwrap();
    assert_eq!(registry::by_guid(&entry.guid()).map(|m| m.identifier), Some(ID));
    assert_eq!(entry.module, "viscous");
    let names: Vec<&str> = (entry.variables)().iter().map(|v| v.name).collect();
    let common = (MODELS[0].variables)().iter().take_while(|v| v.name != "G").count();
    assert_eq!(&names[..common], &(MODELS[0].variables)().iter().map(|v| v.name).collect::<Vec<_>>()[..common]);
    // Its own parameters, then the derivatives of the adapter's states
    // (x and the two energies: the viscous damper has none of its own), then
    // the common tail.
    assert_eq!(&names[common..], ["c", "eta", "der(x)", "der(E_elec)", "der(E_mech)", "steps", "model_identifier", "time"]);
}

#[test]
fn the_sixth_model_steps_through_the_c_abi() {
    let entry = registry::by_identifier(ID).unwrap();
    let c = common::instantiate(entry);
    let (v, f, p, damping) = (common::vr(entry, "v"), common::vr(entry, "F"), common::vr(entry, "P_elec"), common::vr(entry, "c"));
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2SetReal(c, &damping, 1, &2000.0), 0, "a declared parameter, settable before initialisation ends");
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        assert_eq!(fmi2SetReal(c, &v, 1, &0.2), 0);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), 0);
        let mut out = [0.0; 2];
        assert_eq!(fmi2GetReal(c, [f, p].as_ptr(), 2, out.as_mut_ptr()), 0);
        assert_eq!(out, [2000.0 * 0.2, 0.5 * 2000.0 * 0.2 * 0.2], "F = c v, P_elec = eta F v");
        assert_eq!(fmi2SetReal(c, &damping, 1, &1000.0), 3, "fixed after initialisation: the FMI rule holds for it too");
        fmi2FreeInstance(c);
    }
}
