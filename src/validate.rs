//! Parameter checks the models and components share.

/// Every named value must be finite and > 0.
pub fn positive(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, x)| !(x.is_finite() && *x > 0.0)) {
        Some((name, x)) => Err(format!("parameter {name} = {x} must be > 0")),
        None => Ok(()),
    }
}

/// Every named value must be finite and ≥ 0.
pub fn non_negative(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, x)| !(x.is_finite() && *x >= 0.0)) {
        Some((name, x)) => Err(format!("parameter {name} = {x} must be >= 0")),
        None => Ok(()),
    }
}
