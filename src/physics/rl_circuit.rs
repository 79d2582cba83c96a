//! Exact response of the generator loop `L di/dt = e − R·i` (paper 001
//! eq. (8)) over a span in which the EMF e and the loop resistance R are
//! constant — the case of a velocity input held over a communication step
//! with rigid kinematics. Exact at any span: no sub-steps, no error control.
//!
//! With λ = R/L, x = λ·T, b = e/L and φ₁(x) = (1 − e^{−x})/x:
//! `i(T) = i₀·e^{−x} + b·T·φ₁(x)`,
//! `∫i dt = i₀·T·φ₁(x) + b·T²·φ₂(x)`, φ₂(x) = (1 − φ₁(x))/x,
//! `∫i² dt = (e·∫i dt − L·(i(T)² − i₀²)/2) / R` (the loop's energy balance).
//! Near x = 0 the last two lose digits, so a Taylor form takes over there.

/// The loop over one span.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Span {
    /// Current at the end i(T) [A].
    pub i: f64,
    /// Charge ∫i dt [A·s].
    pub charge: f64,
    /// ∫i² dt [A²·s] (times a resistance: the energy it dissipated).
    pub i2_integral: f64,
}

/// Below this x = R·T/L the Taylor forms are used (their truncation error
/// is O(x³) relative; the closed forms lose about ε/x there).
const X_SERIES: f64 = 1e-4;

/// The span of length `t` [s] from current `i0` [A] with EMF `emf` [V],
/// loop resistance `r` ≥ 0 [Ω] and inductance `l` > 0 [H].
pub fn span(i0: f64, emf: f64, r: f64, l: f64, t: f64) -> Span {
    let (lambda, b) = (r / l, emf / l);
    let x = lambda * t;
    let one_minus_q = -libm::expm1(-x);
    let phi1 = if x > 0.0 { one_minus_q / x } else { 1.0 };
    let i = i0 * (1.0 - one_minus_q) + b * t * phi1;
    if x >= X_SERIES {
        let phi2 = (1.0 - phi1) / x;
        let charge = i0 * t * phi1 + b * t * t * phi2;
        let i2_integral = (emf * charge - 0.5 * l * (i * i - i0 * i0)) / r;
        return Span { i, charge, i2_integral: i2_integral.max(0.0) };
    }
    // i(s) ≈ i0 + c1·s + c2·s² (+ O(λ²) terms below the truncation error).
    let c1 = b - lambda * i0;
    let c2 = -0.5 * lambda * c1;
    let charge = t * (i0 + t * (c1 / 2.0 + t * c2 / 3.0));
    let i2_integral = t * (i0 * i0 + t * (i0 * c1 + t * ((c1 * c1 + 2.0 * i0 * c2) / 3.0 + t * (c1 * c2 / 2.0 + t * c2 * c2 / 5.0))));
    Span { i, charge, i2_integral }
}

/// Time [s] for the current to reach zero from `i0` when the EMF drives it
/// the other way (sign(emf) ≠ sign(i0)); infinite if it never does.
pub fn time_to_zero(i0: f64, emf: f64, r: f64, l: f64) -> f64 {
    if i0 == 0.0 {
        return 0.0;
    }
    if emf == 0.0 || emf.signum() == i0.signum() {
        return f64::INFINITY;
    }
    // i(t) = 0 ⇔ e^{−λt} = s/(s − i0), s = e/R: t = ln(1 + z)/λ, z = −i0·R/e > 0.
    let z = -i0 * r / emf;
    let ratio = if z > 0.0 { libm::log1p(z) / z } else { 1.0 };
    -i0 * l / emf * ratio
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fine explicit midpoint integration of the loop, for comparison.
    fn numeric(i0: f64, emf: f64, r: f64, l: f64, t: f64) -> Span {
        let n = 200_000;
        let dt = t / n as f64;
        let di = |i: f64| (emf - r * i) / l;
        let mut s = Span { i: i0, ..Span::default() };
        for _ in 0..n {
            let mid = s.i + 0.5 * dt * di(s.i);
            let end = s.i + dt * di(mid);
            // Simpson over the sub-interval for the integrals.
            s.charge += dt * (s.i + 4.0 * mid + end) / 6.0;
            s.i2_integral += dt * (s.i * s.i + 4.0 * mid * mid + end * end) / 6.0;
            s.i = end;
        }
        s
    }

    fn close(a: Span, b: Span, rtol: f64) {
        for (x, y) in [(a.i, b.i), (a.charge, b.charge), (a.i2_integral, b.i2_integral)] {
            assert!((x - y).abs() <= rtol * y.abs().max(1e-12), "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn matches_fine_integration_in_both_regimes() {
        // Rack-pinion loop (36.6 Ω, 1.7 mH): x = 21.5 at 1 ms, 2e-5 at 1 ns.
        for (i0, emf, r, t) in [(0.0, 37.7, 36.6, 1e-3), (1.2, -20.0, 36.6, 1e-4), (-0.5, 3.0, 36.6, 1e-9), (0.3, 5.0, 1e-3, 1e-3)] {
            close(span(i0, emf, r, 1.7e-3, t), numeric(i0, emf, r, 1.7e-3, t), 1e-8);
        }
    }

    #[test]
    fn no_resistance_is_a_pure_inductor() {
        // i = 1 + 4t: i(3) = 13, ∫i = 21, ∫i² = (13³ − 1)/12 = 183.
        let s = span(1.0, 2.0, 0.0, 0.5, 3.0);
        assert_eq!((s.i, s.charge), (13.0, 21.0));
        assert!((s.i2_integral - 183.0).abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn zero_crossing_time_zeroes_the_current() {
        let (i0, emf, r, l) = (1.5, -30.0, 36.6, 1.7e-3);
        let t = time_to_zero(i0, emf, r, l);
        assert!(t > 0.0 && span(i0, emf, r, l, t).i.abs() < 1e-12, "{t}");
        assert_eq!(time_to_zero(i0, 30.0, r, l), f64::INFINITY);
        assert!((time_to_zero(1.0, -2.0, 0.0, 0.5) - 0.25).abs() < 1e-15);
    }
}
