//! A change of load between steps, for the two integrated models with a
//! generator (hydraulic, pneumatic).

use crate::model::Io;
use crate::physics::diode::load_for;
use crate::solver::Kick;

/// The kick a change of load gives the generator current, state `state` of
/// the model's integration (`solver::integrate_kicked`), with `r_held` the
/// load the current saw at the end of the last step (0: none yet): None
/// when the load of its side is the same, so that a step at a held load is
/// bit for bit the one without.
pub fn load_kick(io: &Io, r_held: f64, state: usize) -> Option<Kick> {
    let r_now = load_for(io.i_gen, io.r_load, io.r_load_compression);
    (r_held > 0.0 && r_now != r_held).then_some(Kick { state })
}

/// The load the current sees at the end of a step [Ω]: the next step's `r_held`.
pub fn held_load(io: &Io) -> f64 {
    load_for(io.i_gen, io.r_load, io.r_load_compression)
}
