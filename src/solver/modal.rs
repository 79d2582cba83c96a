//! Exact step of a three-state linear system with a held input,
//! `z' = B·z + f·u`, from the eigenvalues of B: one real (λ₁) and a complex
//! pair (λ₂, λ̄₂). Where [`super::Propagator`] builds matrix exponentials
//! for one span (~3·10⁴ instructions), this costs about 300 instructions
//! per system and 600 per span, for any span τ: the step of a system seen
//! once (a load that changes at every step) and the state at any time
//! inside a step (a diode switch located inside it).
//!
//! With distinct eigenvalues, e^{Bτ} = Σⱼ e^{λⱼτ}·Pⱼ with the spectral
//! projectors Pⱼ = Πₖ≠ⱼ (B − λₖ)/(λⱼ − λₖ) (Sylvester), so a state's
//! deviation d₀ from the held input's equilibrium z_p moves as
//! d(τ) = e^{λ₁τ}·x₁ + 2·Re(e^{λ₂τ}·x₂) with xⱼ = Pⱼ·d₀ from B·d₀ and B²·d₀
//! alone, and ∫d dt, ∫d_k² dt are sums of (e^{μτ} − 1)/μ over the
//! eigenvalues and their pairwise sums μ, each formed from expm1 so that a
//! short span or a slow mode loses no digits. The projectors' terms cancel
//! more as eigenvalues approach each other, or as one moves far beyond
//! the others: a system whose terms exceed its state by more than
//! [`CONDITION`], with three real eigenvalues, or singular, is refused (the
//! caller takes the matrix exponential or its integrator).

use nalgebra::{Complex, Matrix3, Vector3};

use super::Span;

type C = Complex<f64>;

/// Largest ratio of the projectors' terms to the state they split,
/// 4·ρ(B)²/(|λⱼ − λₖ|·|λⱼ − λₗ|) at most: no more than this many roundings
/// of B²·d₀ reach the result, a relative 2·10⁻¹⁰ at most (the cable drive
/// at loads up to 100 Ω: below 10³).
pub const CONDITION: f64 = 1e6;

/// The eigen-decomposition of one system matrix, for any span.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    b: Matrix3<f64>,
    /// The equilibrium per unit held input: z_p = −B⁻¹·f·u = unit·u.
    unit: Vector3<f64>,
    /// λ₁, and λ₂ = a + i·w (w > 0).
    l1: f64,
    l2: C,
    /// 1/|λ₁ − λ₂|² and 1/((λ₂ − λ₁)(λ₂ − λ̄₂)): the projectors' denominators.
    p1: f64,
    p2: C,
    /// 1/λ₁, 1/λ₂, 1/(λ₁ + λ₂): the spans' (e^{μτ} − 1)/μ (halved for 2λ).
    inv_l1: f64,
    inv_l2: C,
    inv_sum: C,
}

/// A state's path under one [`Modes`]: z(τ) = z_p + e^{λ₁τ}·x₁ + 2·Re(e^{λ₂τ}·x₂).
pub struct Path<'a> {
    modes: &'a Modes,
    zp: Vector3<f64>,
    x1: Vector3<f64>,
    x2: [C; 3],
}

impl Modes {
    /// The modes of B with the held input entering through `f`; None if B
    /// has three real eigenvalues, a near-repeated one or a zero one.
    pub fn new(b: &Matrix3<f64>, f: &Vector3<f64>) -> Option<Modes> {
        let (c2, c1, c0) = (-b.trace(), principal_minors(b), -b.determinant());
        let l1 = real_root(c2, c1, c0)?;
        // The pair: λ² + b1·λ + |λ₂|² = p(λ)/(λ − λ₁); NaN if λ₁ = 0.
        let (b1, norm2) = (c2 + l1, -c0 / l1);
        let w2 = norm2 - 0.25 * b1 * b1;
        if w2.is_nan() || w2 <= 0.0 {
            return None;
        }
        let l2 = C::new(-0.5 * b1, w2.sqrt());
        let d = l1 - l2.re;
        let q1 = d * d + l2.im * l2.im;
        // (λ₂ − λ₁)(λ₂ − λ̄₂) = −2w·(w + i·d).
        let t = 0.5 / (l2.im * q1);
        let p2 = C::new(-l2.im * t, d * t);
        let spectral_radius2 = (l1 * l1).max(norm2);
        let condition = 4.0 * spectral_radius2 * (1.0 / q1).max(t * q1.sqrt());
        if condition.is_nan() || condition > CONDITION {
            return None;
        }
        // Cayley–Hamilton: B⁻¹ = −(B² + c2·B + c1·I)/c0.
        let bf = b * f;
        let unit = (b * bf + bf * c2 + f * c1) / c0;
        let sum = l2 + l1;
        Some(Modes {
            b: *b,
            unit,
            l1,
            l2,
            p1: 1.0 / q1,
            p2,
            inv_l1: 1.0 / l1,
            inv_l2: l2.conj() / norm2,
            inv_sum: sum.conj() / sum.norm_sqr(),
        })
    }

    /// The path from state `z0` with the input held at `u`.
    pub fn path(&self, z0: &Vector3<f64>, u: f64) -> Path<'_> {
        let zp = self.unit * u;
        let d = z0 - zp;
        let bd = self.b * d;
        let bbd = self.b * bd;
        let (l1, C { re: a, im: w }) = (self.l1, self.l2);
        // (B − λ₂)(B − λ̄₂)·d and (B − λ₁)(B − λ̄₂)·d.
        let x1 = (bbd - bd * (2.0 * a) + d * self.l2.norm_sqr()) * self.p1;
        let x2 = std::array::from_fn(|r| C::new(bbd[r] - (l1 + a) * bd[r] + l1 * a * d[r], w * (bd[r] - l1 * d[r])) * self.p2);
        Path { modes: self, zp, x1, x2 }
    }
}

impl Path<'_> {
    /// Component `k` and its rate at τ.
    pub fn component(&self, tau: f64, k: usize) -> (f64, f64) {
        let m = self.modes;
        let (s, c) = libm::sincos(m.l2.im * tau);
        let a1 = self.x1[k] * libm::exp(m.l1 * tau);
        let a2 = self.x2[k] * C::new(c, s) * libm::exp(m.l2.re * tau);
        (self.zp[k] + a1 + 2.0 * a2.re, m.l1 * a1 + 2.0 * (m.l2 * a2).re)
    }

    /// The state at τ, ∫₀^τ z dt and ∫₀^τ z_k² dt.
    pub fn span(&self, tau: f64, k: usize) -> Span<3> {
        let m = self.modes;
        // e^{μτ} − 1 for μ = λ₁, λ₂, Re λ₂ from expm1, without cancellation:
        // cos − 1 = −sin²/(1 + cos) while cos > 0.
        let g1 = libm::expm1(m.l1 * tau);
        let ga = libm::expm1(m.l2.re * tau);
        let (s, c) = libm::sincos(m.l2.im * tau);
        let cos_m1 = if c > 0.0 { -s * s / (1.0 + c) } else { c - 1.0 };
        let g2 = C::new(c * ga + cos_m1, s * (1.0 + ga));
        let (e1, e2) = (1.0 + g1, g2 + 1.0);
        let (psi1, psi2) = (g1 * m.inv_l1, g2 * m.inv_l2);
        let twice_re = |x: &[C; 3], y: C| Vector3::new(2.0 * (x[0] * y).re, 2.0 * (x[1] * y).re, 2.0 * (x[2] * y).re);
        let end = self.zp + self.x1 * e1 + twice_re(&self.x2, e2);
        let integral = self.zp * tau + self.x1 * psi1 + twice_re(&self.x2, psi2);
        // z_k − z_p,k = a1·e^{λ₁t} + 2·Re(a2·e^{λ₂t}), squared and integrated
        // term by term: e^{2λ₁t}, e^{(λ₁+λ₂)t}, e^{2λ₂t} and e^{2·Re λ₂·t}.
        let (ip, a1, a2) = (self.zp[k], self.x1[k], self.x2[k]);
        let slow = if m.l2.re != 0.0 { ga * (2.0 + ga) / m.l2.re } else { 2.0 * tau };
        let square = 0.5 * a1 * a1 * g1 * (2.0 + g1) * m.inv_l1
            + 4.0 * a1 * (a2 * (g2 * e1 + g1) * m.inv_sum).re
            + (a2 * a2 * g2 * (g2 + 2.0) * m.inv_l2).re
            + a2.norm_sqr() * slow;
        let linear = a1 * psi1 + 2.0 * (a2 * psi2).re;
        Span { end, integral, square_integral: (ip * ip * tau + 2.0 * ip * linear + square).max(0.0) }
    }

    /// The first τ in (0, `span`] where component `k` is zero, given that it
    /// leaves τ = 0 at `ends[0]` with the sign `start` (±1) and ends at
    /// `ends[1]` with the other: Newton's iteration from the secant's zero,
    /// kept inside a shrinking bracket (bisection where it would leave
    /// it), until its step is below 10⁻⁹ of the span. It converges
    /// quadratically, so the zero is then within the rounding of τ, and a
    /// switch that far off moves the state by the square of the offset
    /// (the current is zero there).
    pub fn zero(&self, k: usize, span: f64, start: f64, ends: [f64; 2]) -> f64 {
        let (mut lo, mut hi) = (0.0, span);
        let secant = span * ends[0] / (ends[0] - ends[1]);
        let mut t = if secant > 0.0 && secant < span { secant } else { 0.5 * span };
        for _ in 0..128 {
            let (y, dy) = self.component(t, k);
            if y == 0.0 {
                return t;
            }
            if y * start > 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let newton = t - y / dy;
            let inside = newton > lo && newton < hi;
            if inside && (newton - t).abs() <= 1e-9 * span {
                return newton;
            }
            if hi - lo <= 4.0 * f64::EPSILON * span {
                break;
            }
            t = if inside { newton } else { 0.5 * (lo + hi) };
        }
        hi
    }
}

/// The sum of the principal 2 × 2 minors: p(λ)'s coefficient of λ.
fn principal_minors(b: &Matrix3<f64>) -> f64 {
    let minor = |i: usize, j: usize| b[(i, i)] * b[(j, j)] - b[(i, j)] * b[(j, i)];
    minor(0, 1) + minor(0, 2) + minor(1, 2)
}

/// The real root of λ³ + c2·λ² + c1·λ + c0 left of the others' real
/// parts, by Newton's iteration from the trace −c2 (left of it when the
/// other two have negative real parts: there p is increasing and concave,
/// so the iteration rises to the root). It converges quadratically: after
/// a step below 10⁻⁸ of the root, the next would be below its rounding.
/// None if it does not settle.
fn real_root(c2: f64, c1: f64, c0: f64) -> Option<f64> {
    let mut l = -c2;
    for _ in 0..64 {
        let p = ((l + c2) * l + c1) * l + c0;
        let dp = (3.0 * l + 2.0 * c2) * l + c1;
        let step = p / dp;
        if !step.is_finite() {
            return None;
        }
        l -= step;
        if step.abs() <= 1e-8 * l.abs() {
            return Some(l);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use nalgebra::{SMatrix, SVector};

    use super::super::Propagator;
    use super::*;

    /// The cable drive's block at 2 and 100 Ω (paper 004 Table 1) and a
    /// mild oscillator with a slow real mode.
    fn systems() -> Vec<(Matrix3<f64>, Vector3<f64>)> {
        let drive = |r: f64| {
            let (m, l) = (23.42, 1.7e-3);
            Matrix3::new(0.0, -1.0, 0.0, 1.104e6 / m, -100.0 / m, -170.6 / m, 0.0, 137.0 / l, -(6.6 + r) / l)
        };
        let f = Vector3::new(1.0, 100.0 / 23.42, 0.0);
        let mild = Matrix3::new(-0.3, 1.0, 0.0, -4.0, -0.5, 0.2, 0.1, 0.0, -9.0);
        vec![(drive(2.0), f), (drive(100.0), f), (mild, Vector3::new(0.0, 1.0, 0.5))]
    }

    /// The same span from Van Loan's exponentials, the held input as a fourth state.
    fn van_loan(b: &Matrix3<f64>, f: &Vector3<f64>, z0: &Vector3<f64>, u: f64, tau: f64, k: usize) -> Span<4> {
        let mut a = SMatrix::<f64, 4, 4>::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(b);
        a.fixed_view_mut::<3, 1>(0, 3).copy_from(f);
        Propagator::<4>::new::<8>(&a, tau, k).unwrap().span(&SVector::<f64, 4>::new(z0[0], z0[1], z0[2], u))
    }

    #[test]
    fn every_span_is_the_matrix_exponential_s() {
        for (b, f) in systems() {
            let modes = Modes::new(&b, &f).unwrap();
            let (z0, u) = (Vector3::new(2e-4, 0.3, -0.8), 0.25);
            for tau in [1e-7, 3.3e-5, 1e-3, 1e-2, 2.5] {
                for k in 0..3 {
                    let (got, want) = (modes.path(&z0, u).span(tau, k), van_loan(&b, &f, &z0, u, tau, k));
                    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-11 * scale;
                    for r in 0..3 {
                        let scale = want.end.abs().max().max(z0.abs().max());
                        assert!(close(got.end[r], want.end[r], scale), "τ {tau}: end {r}: {} vs {}", got.end[r], want.end[r]);
                        let scale = want.integral.abs().max();
                        assert!(
                            close(got.integral[r], want.integral[r], scale),
                            "τ {tau}: ∫ {r}: {} vs {}",
                            got.integral[r],
                            want.integral[r]
                        );
                    }
                    // ∫(z_p + d)² cancels where z stays far below z_p: the
                    // error is one of z_p's square's over the span.
                    let zp = b.lu().solve(&(f * -u)).unwrap();
                    let (a, w) = (got.square_integral, want.square_integral);
                    assert!(close(a, w, w.max(zp[k] * zp[k] * tau)), "τ {tau}: ∫z{k}²: {a} vs {w}");
                }
            }
        }
    }

    #[test]
    fn the_component_and_its_rate_are_the_span_s() {
        for (b, f) in systems() {
            let modes = Modes::new(&b, &f).unwrap();
            let path = modes.path(&Vector3::new(-1e-4, 0.1, 0.4), -0.2);
            for tau in [0.0, 1e-4, 3e-3] {
                let (y, dy) = path.component(tau, 2);
                let end = path.span(tau, 2).end;
                assert!((y - end[2]).abs() <= 1e-13 * end.abs().max(), "{y} vs {}", end[2]);
                let rate = b * end + f * -0.2;
                assert!((dy - rate[2]).abs() <= 1e-9 * rate.abs().max(), "{dy} vs {}", rate[2]);
            }
        }
    }

    /// A current leaving zero upward and driven negative later: the zero
    /// found is a root of the component to rounding, between the two signs.
    #[test]
    fn the_zero_is_where_the_component_changes_sign() {
        let (b, f) = systems()[1];
        let modes = Modes::new(&b, &f).unwrap();
        let path = modes.path(&Vector3::new(0.0, 0.01, 1.0), -0.3);
        let h = 5e-3;
        assert!(path.component(h, 2).0 < 0.0);
        let t = path.zero(2, h, 1.0, [1.0, path.component(h, 2).0]);
        let (before, after) = (path.component(t * (1.0 - 1e-9), 2).0, path.component(t * (1.0 + 1e-9), 2).0);
        assert!(t > 0.0 && t < h && before > 0.0 && after <= 0.0, "{t}: {before}, {after}");
    }

    /// Three real eigenvalues, a double one, a zero one: refused.
    #[test]
    fn systems_beyond_the_form_are_refused() {
        let f = Vector3::new(1.0, 0.0, 0.0);
        let real = Matrix3::from_diagonal(&Vector3::new(-1.0, -2.0, -3.0));
        let double = Matrix3::new(-5.0, 1.0, 0.0, -1.0, -3.0, 0.0, 0.0, 0.0, -1.0);
        let singular = Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for b in [real, double, singular] {
            assert!(Modes::new(&b, &f).is_none(), "{b}");
        }
        // Nearly critical damping: the pair 10⁻⁷ apart is refused too.
        let near = Matrix3::new(0.0, 1.0, 0.0, -1.0, -2.0 + 1e-14, 0.0, 0.0, 0.0, -10.0);
        assert!(Modes::new(&near, &f).is_none());
    }
}
