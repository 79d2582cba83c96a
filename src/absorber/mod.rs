//! One file of physics per published absorber design. None of them knows
//! about C pointers or the FMI state machine.
//!
//! The list below is the registry: each line declares the model's module
//! and makes it an FMU (`crate::registry`).

pub mod electromagnetic;
#[cfg(feature = "test-models")]
pub mod faults;

crate::registry::absorbers! {
    rack_pinion::RackPinion,
    hydraulic::Hydraulic,
    pneumatic::Pneumatic,
    ball_screw::BallScrew,
    cable::Cable,
    #[cfg(feature = "sixth-model")] viscous::Viscous,
    ;
    #[cfg(feature = "test-models")] faults::HalfWay,
    #[cfg(feature = "test-models")] faults::NanAbove,
}
