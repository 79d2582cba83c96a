//! Models of what the absorbers are built into: systems with their own
//! interface (`crate::model::System`), registered beside the absorbers in
//! `src/absorber/mod.rs`.

pub mod quarter_car;
