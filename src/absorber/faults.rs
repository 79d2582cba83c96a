//! Test-only absorbers that fail on purpose (feature `test-models`): no
//! list holds them and no GUID reaches them; the tests instantiate them
//! directly to reach the FMI layer's failure paths.

use model_description::Variable as V;

use crate::model::{Absorber, Io, Notify, StepFailure, Variables};

/// Its solver "fails" half-way through any step driven faster than 1 m/s.
#[derive(Clone, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct HalfWay {
    /// Time integrated so far [s]: the "state".
    t: f64,
}

impl Absorber for HalfWay {
    const IDENTIFIER: &'static str = "HalfWay";
    const DESCRIPTION: &'static str = "test absorber";

    fn initialize(&mut self, _io: &mut Io) -> Result<(), String> {
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        if io.v > 1.0 {
            self.t += h / 2.0;
            return Err(StepFailure { done: h / 2.0, reason: "solver gave up".into() });
        }
        self.t += h;
        io.f = self.t;
        Ok(())
    }

    fn outputs(&mut self, io: &mut Io) {
        io.f = self.t;
    }

    fn rates(&self, _io: &Io, _dx: &mut [f64]) {}
}

/// Gives F = NaN in any step driven faster than 1 m/s.
#[derive(Clone, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct NanAbove {}

impl Absorber for NanAbove {
    const IDENTIFIER: &'static str = "NanAbove";
    const DESCRIPTION: &'static str = "test absorber";

    fn initialize(&mut self, _io: &mut Io) -> Result<(), String> {
        Ok(())
    }

    fn step(&mut self, _h: f64, io: &mut Io, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        self.outputs(io);
        Ok(())
    }

    fn outputs(&mut self, io: &mut Io) {
        io.f = if io.v > 1.0 { f64::NAN } else { io.v };
    }

    fn rates(&self, _io: &Io, _dx: &mut [f64]) {}
}

/// Its discrete state changes at every update, whatever the continuous
/// ones: a Model Exchange event iteration never settles.
#[derive(Clone, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct Flicker {
    /// Updates of the discrete state so far.
    #[var(V::real("flips", "1", "Updates of the discrete state so far").output())]
    pub flips: f64,
}

impl Absorber for Flicker {
    const IDENTIFIER: &'static str = "Flicker";
    const DESCRIPTION: &'static str = "test absorber";

    fn initialize(&mut self, _io: &mut Io) -> Result<(), String> {
        Ok(())
    }

    fn step(&mut self, _h: f64, _io: &mut Io, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        Ok(())
    }

    fn outputs(&mut self, _io: &mut Io) {}

    fn rates(&self, _io: &Io, _dx: &mut [f64]) {}

    fn event(&mut self, _io: &Io, _notify: &mut dyn Notify) {
        self.flips += 1.0;
    }
}
