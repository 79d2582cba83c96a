//! Polytropic gas (paper 000 eqs. (25)–(27); the pneumatic chambers):
//! `p·V^n = const`.

/// Pressure [Pa] of a gas at volume `v` [m³] that was at `p0` [Pa] and
/// `v0` [m³], compressed or expanded with polytropic index `n`.
///
/// As exp(n·ln(V0/V)): the libm crate's `pow` carries its logarithm in
/// double-double to be correctly rounded, at twice the cost of a logarithm
/// and an exponential; these are within |n·ln(V0/V)| + 1 ulps of it.
pub fn polytropic_pressure(p0: f64, v0: f64, v: f64, n: f64) -> f64 {
    p0 * libm::exp(n * libm::log(v0 / v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_v_to_the_n_stays_constant() {
        let (p0, v0, n) = (1.5e6, 2.5e-4, 1.4);
        for v in [1.0e-4, 2.0e-4, 2.5e-4, 4.0e-4] {
            let p = polytropic_pressure(p0, v0, v, n);
            let invariant = p * libm::pow(v, n) / (p0 * libm::pow(v0, n));
            assert!((invariant - 1.0).abs() < 1e-14, "{v}: {invariant}");
        }
        assert!(polytropic_pressure(p0, v0, 2.0e-4, n) > p0, "compression raises the pressure");
    }
}
