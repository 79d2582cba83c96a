//! Exact step of a linear time-invariant system `y' = M·y` over a span h,
//! with the integrals a step's energy bookkeeping needs: `∫y dt` (work of
//! a force linear in y) and `∫y_k² dt` (loss in a resistor carrying y_k).
//! A held input is a state with a zero row in M.
//!
//! All three come from matrix exponentials of block matrices (Van Loan,
//! IEEE Trans. Autom. Control 23(3), 1978): with E = exp([[M, I], [0, 0]]·h),
//! e^{Mh} and ∫₀ʰ e^{Mt} dt are its two top blocks; with
//! G = exp([[−Mᵀ, W], [0, M]]·h) and W = e_k·e_kᵀ,
//! ∫₀ʰ e^{Mᵀt}·W·e^{Mt} dt = (e^{Mh})ᵀ·G₁₂. The exponentials (nalgebra's
//! scaling and squaring) cost ~10⁵ instructions, once per (h, M): a step
//! then costs three small matrix products.

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// The exact step over one span for one system matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Propagator<const N: usize> {
    /// e^{Mh}: the state at the end from the state at the start.
    phi: SMatrix<f64, N, N>,
    /// ∫₀ʰ e^{Mt} dt: the state's integral over the span.
    psi: SMatrix<f64, N, N>,
    /// ∫₀ʰ e^{Mᵀt}·e_k·e_kᵀ·e^{Mt} dt: y₀ᵀ·q·y₀ = ∫₀ʰ y_k² dt.
    q: SMatrix<f64, N, N>,
}

/// What one span gives: the end state, ∫y dt and ∫y_k² dt.
pub struct Span<const N: usize> {
    pub end: SVector<f64, N>,
    pub integral: SVector<f64, N>,
    pub square_integral: f64,
}

impl<const N: usize> Propagator<N> {
    /// The propagator of `m` over `h` [s], with the square integral of state
    /// `k`. `N2` is 2·N, the size of the block matrices.
    pub fn new<const N2: usize>(m: &SMatrix<f64, N, N>, h: f64, k: usize) -> Self
    where
        Const<N2>: DimMin<Const<N2>, Output = Const<N2>>,
    {
        const { assert!(N2 == 2 * N) };
        let mut block = SMatrix::<f64, N2, N2>::zeros();
        block.fixed_view_mut::<N, N>(0, 0).copy_from(&(m * h));
        block.fixed_view_mut::<N, N>(0, N).fill_with_identity();
        block.fixed_view_mut::<N, N>(0, N).scale_mut(h);
        let e = block.exp();
        let phi = e.fixed_view::<N, N>(0, 0).into_owned();
        let psi = e.fixed_view::<N, N>(0, N).into_owned();
        let mut van_loan = SMatrix::<f64, N2, N2>::zeros();
        van_loan.fixed_view_mut::<N, N>(0, 0).copy_from(&(-m.transpose() * h));
        van_loan[(k, N + k)] = h;
        van_loan.fixed_view_mut::<N, N>(N, N).copy_from(&(m * h));
        let g = van_loan.exp();
        let q = phi.transpose() * g.fixed_view::<N, N>(0, N);
        // Symmetric by construction; make it so to the bit.
        let q = (q + q.transpose()) * 0.5;
        Propagator { phi, psi, q }
    }

    pub fn span(&self, y: &SVector<f64, N>) -> Span<N> {
        Span { end: self.phi * y, integral: self.psi * y, square_integral: (self.q * y).dot(y).max(0.0) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decay_with_a_held_input() {
        // y' = −λ·y + u, u held: y(h) = y₀·e^{−λh} + u·(1 − e^{−λh})/λ.
        let (lambda, h, y0, u) = (3.0, 0.7, 2.0, 1.5);
        let m = SMatrix::<f64, 2, 2>::new(-lambda, 1.0, 0.0, 0.0);
        let p = Propagator::<2>::new::<4>(&m, h, 0);
        let s = p.span(&SVector::<f64, 2>::new(y0, u));
        let q = libm::exp(-lambda * h);
        let (yinf, c) = (u / lambda, y0 - u / lambda);
        assert!((s.end[0] - (y0 * q + yinf * (1.0 - q))).abs() < 1e-14);
        assert_eq!(s.end[1], u);
        let integral = yinf * h + c * (1.0 - q) / lambda;
        assert!((s.integral[0] - integral).abs() < 1e-14, "{} vs {integral}", s.integral[0]);
        // ∫(yinf + c·e^{−λt})² dt
        let square = yinf * yinf * h + 2.0 * yinf * c * (1.0 - q) / lambda + c * c * (1.0 - q * q) / (2.0 * lambda);
        assert!((s.square_integral - square).abs() < 1e-13, "{} vs {square}", s.square_integral);
    }

    #[test]
    fn oscillator_keeps_its_energy() {
        // y'' = −y: y₀ = 1, v₀ = 0 gives cos t; ∫cos² over 2π is π.
        let m = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0);
        let p = Propagator::<2>::new::<4>(&m, 2.0 * std::f64::consts::PI, 0);
        let s = p.span(&SVector::<f64, 2>::new(1.0, 0.0));
        assert!((s.end[0] - 1.0).abs() < 1e-12 && s.end[1].abs() < 1e-12);
        assert!(s.integral[0].abs() < 1e-12);
        assert!((s.square_integral - std::f64::consts::PI).abs() < 1e-12);
    }
}
