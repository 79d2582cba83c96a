//! A test-only sixth absorber (feature `sixth-model`): a linear viscous
//! damper whose harvester turns a fixed share of the absorbed power into
//! electrical power. Declared exactly as the five published designs are,
//! so that the tests can show what adding an absorber takes: this file,
//! its module line in `src/absorber/mod.rs` and its line in `src/registry.rs`.

use model_description::Variable as V;

use crate::model::{Absorber, Io, Notify, StepFailure, Variables};
use crate::validate::{non_negative, positive};

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct Viscous {
    /// Damping coefficient c [N·s/m].
    #[var(V::real("c", "N.s/m", "Damping coefficient: F = c*v").parameter(1500.0, "test model"))]
    pub c: f64,
    /// Share of the absorbed power that reaches the load η [-].
    #[var(V::real("eta", "1", "Share of the absorbed power delivered to the load").parameter(0.5, "test model").range(0.0, 1.0))]
    pub eta: f64,
}

impl Absorber for Viscous {
    const IDENTIFIER: &'static str = "ViscousTestEHSA";
    const DESCRIPTION: &'static str = "Test-only linear viscous absorber (not a published design)";

    fn initialize(&mut self, io: &mut Io) -> Result<(), String> {
        positive(&[("c", self.c)])?;
        non_negative(&[("eta", self.eta)])?;
        self.write(io);
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        self.write(io);
        io.e_mech += io.f * io.v * h;
        io.e_elec += io.p_elec * h;
        Ok(())
    }

    fn outputs(&mut self, io: &mut Io) {
        self.write(io);
    }

    /// No state of its own: x and the energies are the adapter's.
    fn rates(&self, _io: &Io, _dx: &mut [f64]) {}
}

impl Viscous {
    fn write(&self, io: &mut Io) {
        io.f = self.c * io.v;
        io.p_elec = self.eta * io.f * io.v;
    }
}
