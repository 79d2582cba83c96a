//! Exact step of a three-state linear system with a held input,
//! `z' = B·z + f·u`, from the eigenvalues of B: one real (λ₁) and a complex
//! pair (λ₂, λ̄₂). Where [`super::Propagator`] builds matrix exponentials
//! for one span (~3·10⁴ instructions), this costs a few hundred per system
//! and per span, for any span τ: the step of a system seen once (a load
//! that changes at every step) and the state at any time inside a step (a
//! diode switch located inside it).
//!
//! With distinct eigenvalues, e^{Bτ} = Σⱼ e^{λⱼτ}·Pⱼ with the spectral
//! projectors Pⱼ = Πₖ≠ⱼ (B − λₖ)/(λⱼ − λₖ) (Sylvester), so a state's
//! deviation d₀ from the held input's equilibrium z_p moves as
//! d(τ) = e^{λ₁τ}·x₁ + 2·Re(e^{λ₂τ}·x₂) with xⱼ = Pⱼ·d₀ from B·d₀ and B²·d₀
//! alone, and ∫d dt, ∫d_k² dt are sums of (e^{μτ} − 1)/μ over the
//! eigenvalues and their pairwise sums μ, each formed from expm1 so that a
//! short span or a slow mode loses no digits. The projectors' terms cancel
//! more as eigenvalues approach each other: a system whose terms exceed
//! its state by more than [`CONDITION`] (a near-repeated eigenvalue), with
//! three real eigenvalues, or singular, is refused (the caller takes the
//! matrix exponential or its integrator).

use nalgebra::{Complex, Matrix3, Vector3};

use super::Span;

type C = Complex<f64>;

/// Largest ratio of the projectors' terms to the state they split: at most
/// this many times the rounding of B²·d₀ reaches the result (a relative
/// 2·10⁻¹⁰ at most; 10⁻¹⁴ for the cable drive's loads).
pub const CONDITION: f64 = 1e6;

/// The eigen-decomposition of one system matrix, for any span.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    b: Matrix3<f64>,
    /// The equilibrium per unit held input: z_p = −B⁻¹·f·u = unit·u.
    unit: Vector3<f64>,
    l1: f64,
    l2: C,
    /// 1/((λ₁ − λ₂)(λ₁ − λ̄₂)) and 1/((λ₂ − λ₁)(λ₂ − λ̄₂)): the projectors' denominators.
    p1: f64,
    p2: C,
    /// 1/μ for μ = λ₁, λ₂, 2λ₁, λ₁ + λ₂, 2λ₂, 2·Re λ₂ (0 for μ = 0).
    inv: Inverses,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Inverses {
    l1: f64,
    l2: C,
    l1_l1: f64,
    l1_l2: C,
    l2_l2: C,
    l2_conj: f64,
}

/// A state's path under one [`Modes`]: z(τ) = z_p + e^{λ₁τ}·x₁ + 2·Re(e^{λ₂τ}·x₂).
pub struct Path<'a> {
    modes: &'a Modes,
    zp: Vector3<f64>,
    x1: Vector3<f64>,
    x2: Vector3<C>,
}

/// e^{μτ} − 1 for the μ of [`Inverses`], without cancellation.
struct Growth {
    l1: f64,
    l2: C,
    l1_l1: f64,
    l1_l2: C,
    l2_l2: C,
    l2_conj: f64,
}

impl Modes {
    /// The modes of B with the held input entering through `f`; None if B
    /// has three real eigenvalues, a near-repeated one or a zero one.
    pub fn new(b: &Matrix3<f64>, f: &Vector3<f64>) -> Option<Modes> {
        let (c2, c1, c0) = (-b.trace(), principal_minors(b), -b.determinant());
        let l1 = real_root(c2, c1, c0)?;
        // The pair: λ² + b1·λ + b0 = p(λ)/(λ − λ₁).
        let (b1, b0) = (c2 + l1, -c0 / l1);
        let disc = b0 - 0.25 * b1 * b1;
        if !(disc > 0.0 && c0 != 0.0) {
            return None;
        }
        let l2 = C::new(-0.5 * b1, disc.sqrt());
        let l3 = l2.conj();
        let p1 = 1.0 / (l1 - l2).norm_sqr();
        let p2 = ((l2 - l1) * (l2 - l3)).inv();
        // Cayley–Hamilton: B⁻¹ = −(B² + c2·B + c1·I)/c0.
        let bf = b * f;
        let unit = (b * bf + bf * c2 + f * c1) / c0;
        let inv = Inverses {
            l1: 1.0 / l1,
            l2: l2.inv(),
            l1_l1: 0.5 / l1,
            l1_l2: (l2 + l1).inv(),
            l2_l2: 0.5 * l2.inv(),
            l2_conj: if l2.re != 0.0 { 0.5 / l2.re } else { 0.0 },
        };
        let modes = Modes { b: *b, unit, l1, l2, p1, p2, inv };
        (modes.condition() <= CONDITION).then_some(modes)
    }

    /// How much larger the projectors' terms are than the state they act on.
    fn condition(&self) -> f64 {
        let n = self.b.abs().row_sum().max();
        let (l1, l2) = (self.l1, self.l2);
        let first = (n * n + 2.0 * l2.re.abs() * n + l2.norm_sqr()) * self.p1;
        // |z| as √|z|², not hypot: a tenth of the cost, and no overflow here.
        let abs = |z: C| z.norm_sqr().sqrt();
        let second = (n * n + abs(l1 + l2.conj()) * n + abs(l1 * l2)) * abs(self.p2);
        first.max(second)
    }

    /// The path from state `z0` with the input held at `u`.
    pub fn path(&self, z0: &Vector3<f64>, u: f64) -> Path<'_> {
        let zp = self.unit * u;
        let d0 = z0 - zp;
        let bd = self.b * d0;
        let bbd = self.b * bd;
        let (l1, l2, l3) = (self.l1, self.l2, self.l2.conj());
        // (B − λ₂)(B − λ̄₂)·d₀ and (B − λ₁)(B − λ̄₂)·d₀.
        let x1 = (bbd - bd * (2.0 * l2.re) + d0 * l2.norm_sqr()) * self.p1;
        let (s, p) = (l1 + l3, l3 * l1);
        let x2 = Vector3::from_fn(|r, _| (C::from(bbd[r]) - s * bd[r] + p * d0[r]) * self.p2);
        Path { modes: self, zp, x1, x2 }
    }
}

impl Path<'_> {
    /// e^{λ₁τ} and e^{λ₂τ}.
    fn exponentials(&self, tau: f64) -> (f64, C) {
        let (c, s) = sincos(self.modes.l2.im * tau);
        (libm::exp(self.modes.l1 * tau), C::new(c, s) * libm::exp(self.modes.l2.re * tau))
    }

    /// Component `k` and its rate at τ.
    pub fn component(&self, tau: f64, k: usize) -> (f64, f64) {
        let (e1, e2) = self.exponentials(tau);
        let (a1, a2) = (self.x1[k] * e1, self.x2[k] * e2);
        (self.zp[k] + a1 + 2.0 * a2.re, self.modes.l1 * a1 + 2.0 * (self.modes.l2 * a2).re)
    }

    /// The state at τ, ∫₀^τ z dt and ∫₀^τ z_k² dt.
    pub fn span(&self, tau: f64, k: usize) -> Span<3> {
        let g = Growth::new(self.modes, tau);
        let inv = &self.modes.inv;
        let psi1 = g.l1 * inv.l1;
        let psi2 = g.l2 * inv.l2;
        let end = self.zp + self.x1 * (1.0 + g.l1) + self.x2.map(|x| 2.0 * (x * (g.l2 + 1.0)).re);
        let integral = self.zp * tau + self.x1 * psi1 + self.x2.map(|x| 2.0 * (x * psi2).re);
        let (ip, a1, a2) = (self.zp[k], self.x1[k], self.x2[k]);
        let square = a1 * a1 * g.l1_l1 * inv.l1_l1
            + 4.0 * a1 * (a2 * g.l1_l2 * inv.l1_l2).re
            + 2.0 * (a2 * a2 * g.l2_l2 * inv.l2_l2).re
            + 2.0 * a2.norm_sqr() * if inv.l2_conj != 0.0 { g.l2_conj * inv.l2_conj } else { tau };
        let linear = a1 * psi1 + 2.0 * (a2 * psi2).re;
        Span { end, integral, square_integral: (ip * ip * tau + 2.0 * ip * linear + square).max(0.0) }
    }

    /// The first τ in (0, `span`] where component `k` is zero, given that it
    /// leaves τ = 0 with the sign `start` (±1) and has the other at `span`:
    /// Newton's iteration kept inside a shrinking bracket (bisection where
    /// it would leave it), to the last bits of τ.
    pub fn zero(&self, k: usize, span: f64, start: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, span);
        let mut t = 0.5 * span;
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
            if (newton - t).abs() <= 4.0 * f64::EPSILON * span && newton > lo && newton < hi {
                return newton;
            }
            if hi - lo <= 4.0 * f64::EPSILON * span {
                break;
            }
            t = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        }
        hi
    }
}

impl Growth {
    fn new(m: &Modes, tau: f64) -> Growth {
        let l1 = libm::expm1(m.l1 * tau);
        let re = libm::expm1(m.l2.re * tau);
        let (c, s) = sincos(m.l2.im * tau);
        // cos − 1 = −sin²/(1 + cos) while cos > 0, where it cancels.
        let cos_m1 = if c > 0.0 { -s * s / (1.0 + c) } else { c - 1.0 };
        let l2 = C::new(c, s) * re + C::new(cos_m1, s);
        Growth { l1, l2, l1_l1: l1 * (2.0 + l1), l1_l2: l2 * l1 + l2 + l1, l2_l2: l2 * (l2 + 2.0), l2_conj: re * (2.0 + re) }
    }
}

fn sincos(x: f64) -> (f64, f64) {
    let (s, c) = libm::sincos(x);
    (c, s)
}

/// The sum of the principal 2 × 2 minors: p(λ)'s coefficient of λ.
fn principal_minors(b: &Matrix3<f64>) -> f64 {
    let minor = |i: usize, j: usize| b[(i, i)] * b[(j, j)] - b[(i, j)] * b[(j, i)];
    minor(0, 1) + minor(0, 2) + minor(1, 2)
}

/// The real root of λ³ + c2·λ² + c1·λ + c0 left of the others' real
/// parts, by Newton's iteration from the trace −c2 (left of it when the
/// other two have negative real parts: there p is increasing and concave,
/// so the iteration rises to the root). None if it does not settle.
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
        if step.abs() <= 4.0 * f64::EPSILON * l.abs() {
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
                        assert!(close(got.integral[r], want.integral[r], scale), "τ {tau}: ∫ {r}: {} vs {}", got.integral[r], want.integral[r]);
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
        let t = path.zero(2, h, 1.0);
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
