//! Exact step of a linear time-invariant system `y' = M·y` over a span h,
//! with the integrals a step's energy bookkeeping needs: `∫y dt` (work of
//! a force linear in y) and `∫y_k² dt` (loss in a resistor carrying y_k).
//! A held input is a state with a zero row in M.
//!
//! All three come from matrix exponentials of block matrices (Van Loan,
//! IEEE Trans. Autom. Control 23(3), 1978): with E = exp([[M, I], [0, 0]]·τ),
//! e^{Mτ} and ∫₀^τ e^{Mt} dt are its two top blocks; with
//! G = exp([[−Mᵀ, W], [0, M]]·τ) and W = e_k·e_kᵀ,
//! ∫₀^τ e^{Mᵀt}·W·e^{Mt} dt = (e^{Mτ})ᵀ·G₁₂. The block −Mᵀ grows like
//! e^{+λτ}, so for a stiff M the product cancels catastrophically: the
//! exponentials are taken over τ = h/2^s with Σ|M_ij|·τ ≤ 1/2, and the span is
//! doubled s times (Φ ← Φ², Ψ ← Ψ + Φ·Ψ, Q ← Q + Φᵀ·Q·Φ), every step of
//! which only contracts. That costs ~3·10⁴ instructions (4 states, 1 ms), once per (h, M): a
//! step then costs three small matrix products.

use nalgebra::{Const, DMatrix, DimMin, SMatrix, SVector};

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
    /// `k`. `N2` is 2·N, the size of the block matrices. None if Σ|M_ij|·h
    /// is not finite or beyond 2⁶³ (no parameter set within a model's
    /// declared ranges gets there): then the exponential of the blocks is
    /// no longer cheap or accurate, and the caller steps otherwise or
    /// refuses the step.
    pub fn new<const N2: usize>(m: &SMatrix<f64, N, N>, h: f64, k: usize) -> Option<Self>
    where
        Const<N2>: DimMin<Const<N2>, Output = Const<N2>>,
    {
        let (tau, doublings) = Self::scaling(m, h)?;
        Some(Self::doubled(Self::short::<N2>(m, tau, k), doublings))
    }

    /// [`Propagator::new`] with the block matrices on the heap, for a large
    /// system: nalgebra's exponential of a 52 × 52 matrix on the stack (a
    /// system of 26 states) needs more than the 512 KiB a thread may have
    /// (macOS's secondary threads), while this one needs a few kilobytes
    /// of stack. It allocates, once per (h, M).
    pub fn new_on_heap(m: &SMatrix<f64, N, N>, h: f64, k: usize) -> Option<Self> {
        let (tau, doublings) = Self::scaling(m, h)?;
        Some(Self::doubled(Self::short_on_heap(m, tau, k), doublings))
    }

    /// The span τ = h/2^s with Σ|M_ij|·τ ≤ 1/2 and the number s of
    /// doublings back to h; None if no 64 halvings get there.
    fn scaling(m: &SMatrix<f64, N, N>, h: f64) -> Option<(f64, i32)> {
        let (mut tau, mut doublings) = (h, 0);
        let size = m.abs().sum();
        while size * tau > 0.5 && doublings < 64 {
            (tau, doublings) = (tau * 0.5, doublings + 1);
        }
        (size.is_finite() && size * tau <= 0.5).then_some((tau, doublings))
    }

    /// The span doubled `doublings` times.
    fn doubled(mut p: Self, doublings: i32) -> Self {
        for _ in 0..doublings {
            let Propagator { phi, psi, q } = p;
            p = Propagator { phi: phi * phi, psi: psi + phi * psi, q: q + phi.transpose() * q * phi };
        }
        // Symmetric by construction; make it so to the bit.
        p.q = (p.q + p.q.transpose()) * 0.5;
        p
    }

    /// The three over a span τ with Σ|M_ij|·τ ≤ 1/2, from the block exponentials.
    fn short<const N2: usize>(m: &SMatrix<f64, N, N>, tau: f64, k: usize) -> Self
    where
        Const<N2>: DimMin<Const<N2>, Output = Const<N2>>,
    {
        const { assert!(N2 == 2 * N) };
        let mut block = SMatrix::<f64, N2, N2>::zeros();
        block.fixed_view_mut::<N, N>(0, 0).copy_from(&(m * tau));
        block.fixed_view_mut::<N, N>(0, N).fill_with_identity();
        block.fixed_view_mut::<N, N>(0, N).scale_mut(tau);
        let e = block.exp();
        let phi = e.fixed_view::<N, N>(0, 0).into_owned();
        let psi = e.fixed_view::<N, N>(0, N).into_owned();
        let mut van_loan = SMatrix::<f64, N2, N2>::zeros();
        van_loan.fixed_view_mut::<N, N>(0, 0).copy_from(&(-m.transpose() * tau));
        van_loan[(k, N + k)] = tau;
        van_loan.fixed_view_mut::<N, N>(N, N).copy_from(&(m * tau));
        let g = van_loan.exp();
        let q = phi.transpose() * g.fixed_view::<N, N>(0, N);
        Propagator { phi, psi, q }
    }

    /// [`Propagator::short`] with the blocks on the heap.
    fn short_on_heap(m: &SMatrix<f64, N, N>, tau: f64, k: usize) -> Self {
        let mt = DMatrix::from_column_slice(N, N, (m * tau).as_slice());
        let mut block = DMatrix::<f64>::zeros(2 * N, 2 * N);
        block.view_mut((0, 0), (N, N)).copy_from(&mt);
        block.view_mut((0, N), (N, N)).fill_diagonal(tau);
        let e = block.exp();
        let phi = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, j)]);
        let psi = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, N + j)]);
        let mut van_loan = DMatrix::<f64>::zeros(2 * N, 2 * N);
        van_loan.view_mut((0, 0), (N, N)).copy_from(&(-mt.transpose()));
        van_loan[(k, N + k)] = tau;
        van_loan.view_mut((N, N), (N, N)).copy_from(&mt);
        let g = van_loan.exp();
        let q = phi.transpose() * SMatrix::<f64, N, N>::from_fn(|i, j| g[(i, N + j)]);
        Propagator { phi, psi, q }
    }

    /// ∫₀ʰ e^{Mt} dt: the map from the state at the start to its integral
    /// over the span.
    pub fn integral_map(&self) -> &SMatrix<f64, N, N> {
        &self.psi
    }

    pub fn span(&self, y: &SVector<f64, N>) -> Span<N> {
        Span { end: self.phi * y, integral: self.psi * y, square_integral: (self.q * y).dot(y).max(0.0) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decay_with_a_held_input_mild_and_stiff() {
        // y' = −λ·y + u, u held: y(h) = y₀·e^{−λh} + u·(1 − e^{−λh})/λ;
        // λh from 2 to 10⁴ (a generator loop of 16 µs over a 20 ms step
        // is λh = 1250: Van Loan's blocks alone lose every digit there).
        for (lambda, h) in [(3.0, 0.7), (5e4, 2e-3), (1e6, 1e-2)] {
            let (y0, u) = (2.0, 1.5 * lambda);
            let m = SMatrix::<f64, 2, 2>::new(-lambda, 1.0, 0.0, 0.0);
            let p = Propagator::<2>::new::<4>(&m, h, 0).unwrap();
            let s = p.span(&SVector::<f64, 2>::new(y0, u));
            let q = libm::exp(-lambda * h);
            let (yinf, c) = (u / lambda, y0 - u / lambda);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
            assert!(close(s.end[0], y0 * q + yinf * (1.0 - q)), "λh = {}: {} ", lambda * h, s.end[0]);
            assert_eq!(s.end[1], u);
            let integral = yinf * h + c * (1.0 - q) / lambda;
            assert!(close(s.integral[0], integral), "λh = {}: {} vs {integral}", lambda * h, s.integral[0]);
            // ∫(yinf + c·e^{−λt})² dt
            let square = yinf * yinf * h + 2.0 * yinf * c * (1.0 - q) / lambda + c * c * (1.0 - q * q) / (2.0 * lambda);
            assert!(close(s.square_integral, square), "λh = {}: {} vs {square}", lambda * h, s.square_integral);
        }
    }

    /// A matrix no 64 halvings bring into range, or not finite, is refused
    /// rather than exponentiated (nalgebra's exp would take its time).
    #[test]
    fn a_system_beyond_range_is_refused() {
        let stiff = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1e150, 0.0);
        assert!(Propagator::<2>::new::<4>(&stiff, 1e-3, 0).is_none());
        let nan = SMatrix::<f64, 2, 2>::new(0.0, 1.0, f64::NAN, 0.0);
        assert!(Propagator::<2>::new::<4>(&nan, 1e-3, 0).is_none());
        assert!(Propagator::<2>::new::<4>(&SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1e6, 0.0), 1e-3, 0).is_some());
    }

    /// The span is the longest h/2^s with Σ|M_ij|·τ ≤ 1/2 (at exactly 1/2
    /// no halving), after at most 64 halvings: Σ|M|·h = 1.5·2^63 needs 65
    /// and is refused, 2^63 takes exactly 64.
    #[test]
    fn the_span_is_the_longest_within_the_bound_after_at_most_64_halvings() {
        let diagonal = |x: f64| SMatrix::<f64, 2, 2>::new(x, 0.0, 0.0, 0.0);
        let two_63 = (1u64 << 63) as f64;
        assert_eq!(Propagator::<2>::scaling(&diagonal(2.0), 0.25), Some((0.25, 0)));
        assert_eq!(Propagator::<2>::scaling(&diagonal(2.0), 0.5), Some((0.25, 1)));
        assert_eq!(Propagator::<2>::scaling(&diagonal(-two_63), 1.0), Some((0.5 / two_63, 64)));
        assert_eq!(Propagator::<2>::scaling(&diagonal(1.5 * two_63), 1.0), None);
    }

    /// The heap's blocks give what the stack's give, and need little stack:
    /// a 26-state system builds in a thread of 128 KiB.
    #[test]
    fn the_heap_s_blocks_are_the_stack_s() {
        let m = SMatrix::<f64, 3, 3>::new(0.0, 1.0, 0.0, -4e4, -30.0, 2.0, 0.0, 0.0, 0.0);
        let (a, b) = (Propagator::<3>::new::<6>(&m, 1e-3, 1).unwrap(), Propagator::<3>::new_on_heap(&m, 1e-3, 1).unwrap());
        for (x, y) in [(a.phi, b.phi), (a.psi, b.psi), (a.q, b.q)] {
            assert!((x - y).abs().max() <= 1e-15 * x.abs().max(), "{x} vs {y}");
        }
        let large = std::thread::Builder::new().stack_size(128 << 10).spawn(|| {
            let m = SMatrix::<f64, 26, 26>::from_fn(|i, j| {
                if j == (i + 1) % 26 {
                    1.0
                } else if i == j {
                    -1e3
                } else {
                    0.0
                }
            });
            Propagator::<26>::new_on_heap(&m, 1e-3, 0).is_some()
        });
        assert!(large.unwrap().join().unwrap());
    }

    #[test]
    fn oscillator_keeps_its_energy() {
        // y'' = −y: y₀ = 1, v₀ = 0 gives cos t; ∫cos² over 2π is π.
        let m = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0);
        let p = Propagator::<2>::new::<4>(&m, 2.0 * std::f64::consts::PI, 0).unwrap();
        let s = p.span(&SVector::<f64, 2>::new(1.0, 0.0));
        assert!((s.end[0] - 1.0).abs() < 1e-12 && s.end[1].abs() < 1e-12);
        assert!(s.integral[0].abs() < 1e-12);
        assert!((s.square_integral - std::f64::consts::PI).abs() < 1e-12);
    }
}
