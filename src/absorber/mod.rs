//! One file of physics per published absorber design; none of them knows
//! about C pointers or the FMI state machine. `crate::registry` lists the
//! ones the library serves.

pub mod ball_screw;
pub mod cable;
pub mod electromagnetic;
#[cfg(feature = "test-models")]
pub mod faults;
pub mod hydraulic;
mod load_step;
pub mod pneumatic;
pub mod rack_pinion;
#[cfg(feature = "sixth-model")]
pub mod viscous;
