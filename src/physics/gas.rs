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

/// The polytrope through one state (`p_ref` [Pa] at `v_ref` [m³]), for
/// volumes near it: p(V) = p_ref·(1 + ρ)^(−n), ρ = V/V_ref − 1, by the
/// binomial series where |ρ| ≤ [`NEAR`] (a dozen products instead of a
/// logarithm and an exponential: a step's gas volume moves by a few per
/// mille), by [`polytropic_pressure`] elsewhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearPolytrope {
    p_ref: f64,
    v_ref: f64,
    n: f64,
    /// The binomial coefficients C(−n, k), k = 0…TERMS−1.
    series: [f64; TERMS],
}

const TERMS: usize = 8;
/// |V/V_ref − 1| up to which the series is used: its first term left out,
/// C(−n, 8)·ρ⁸, is then below 5e-19 of the pressure for n ≤ 2, under the
/// rounding of the exact form (1e-16).
pub const NEAR: f64 = 1.0 / 256.0;

impl NearPolytrope {
    /// The polytrope of the gas at `p0` [Pa] and `v0` [m³] with index `n`,
    /// near the volume `v_ref` [m³].
    pub fn through(p0: f64, v0: f64, v_ref: f64, n: f64) -> Self {
        let mut series = [1.0; TERMS];
        for k in 1..TERMS {
            series[k] = series[k - 1] * (-n - (k - 1) as f64) / k as f64;
        }
        NearPolytrope { p_ref: polytropic_pressure(p0, v0, v_ref, n), v_ref, n, series }
    }

    /// Pressure [Pa] at volume `v` [m³].
    pub fn pressure(&self, v: f64) -> f64 {
        let rho = v / self.v_ref - 1.0;
        if rho.abs() <= NEAR {
            self.p_ref * self.series.iter().rev().fold(0.0, |sum, c| sum * rho + c)
        } else {
            polytropic_pressure(self.p_ref, self.v_ref, v, self.n)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within NEAR of its reference the series is the power to its rounding
    /// (over 2 001 volumes: at most 1.8, 2.9 and 3.8 ulps at n = 1, 1.4
    /// and 2, most of it the rounding of ρ times n; the exp/log form 1.2),
    /// at the reference its pressure, and beyond NEAR the exp/log form.
    #[test]
    fn the_series_near_the_reference_is_the_polytrope() {
        let (p0, v0) = (1.5e6, 2.5e-4);
        for n in [1.0, 1.4, 2.0] {
            let v_ref = 2.2e-4;
            let near = NearPolytrope::through(p0, v0, v_ref, n);
            assert_eq!(near.pressure(v_ref), polytropic_pressure(p0, v0, v_ref, n));
            for k in -1000..=1000 {
                let v = v_ref * (1.0 + NEAR * f64::from(k) / 1000.0);
                let exact = p0 * libm::pow(v0 / v, n);
                let ulps = (near.pressure(v) - exact).abs() / (exact * f64::EPSILON);
                assert!(ulps <= 4.0, "n = {n}, V = {v}: {ulps} ulps");
            }
            let far = v_ref * (1.0 + 2.0 * NEAR);
            assert_eq!(near.pressure(far), polytropic_pressure(near.p_ref, v_ref, far, n));
        }
    }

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
