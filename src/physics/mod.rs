//! Components shared by the absorber models, each written once.

pub mod air_motor;
pub mod dc_generator;
pub mod diode;
pub mod friction;
pub mod gas;
pub mod hydraulics;
pub mod pneumatic;
pub mod rl_circuit;
pub mod road;
pub mod transmission;
