//! Models of what the absorbers are built into: systems with their own
//! interface (`crate::model::System`), listed in `crate::registry` after
//! the absorbers.

pub mod presets;
pub mod quarter_car;
