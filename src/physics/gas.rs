//! Polytropic gas (paper 000 eqs. (25)–(27); the pneumatic chambers):
//! `p·V^n = const`.

/// Pressure [Pa] of a gas at volume `v` [m³] that was at `p0` [Pa] and
/// `v0` [m³], compressed or expanded with polytropic index `n`.
pub fn polytropic_pressure(p0: f64, v0: f64, v: f64, n: f64) -> f64 {
    p0 * libm::pow(v0 / v, n)
}

/// Work [J] the gas does on its boundary going from `v0` to `v` along the
/// same polytrope (∫p dV, n ≠ 1): stored energy is its negative.
pub fn polytropic_work(p0: f64, v0: f64, v: f64, n: f64) -> f64 {
    let p = polytropic_pressure(p0, v0, v, n);
    (p0 * v0 - p * v) / (n - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn work_is_the_integral_of_pressure() {
        let (p0, v0, v, n) = (1.5e6, 2.5e-4, 2.0e-4, 1.4);
        let steps = 100_000;
        let dv = (v - v0) / steps as f64;
        let integral: f64 = (0..steps).map(|k| polytropic_pressure(p0, v0, v0 + (k as f64 + 0.5) * dv, n) * dv).sum();
        assert!((polytropic_work(p0, v0, v, n) - integral).abs() < 1e-6 * integral.abs());
    }
}
