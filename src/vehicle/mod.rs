//! Models of what the absorbers are built into: systems with their own
//! interface (`crate::model::System`), listed in `crate::registry` after
//! the absorbers.

pub mod exact;
pub mod full_car;
pub mod presets;
pub mod quarter_car;
pub mod road;
pub mod seven_dof;

/// Largest absorber force accepted [N]: 1 MN is beyond any suspension.
const F_MAX: f64 = 1e6;
/// Largest road height accepted [m].
const Z_MAX: f64 = 10.0;
/// Largest seed: every whole number up to it is exact in an f64.
const SEED_MAX: f64 = 9_007_199_254_740_992.0;
