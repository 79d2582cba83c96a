//! The fast transient an input change starts, taken out of the integration
//! in closed form.
//!
//! A new load resistance moves the generator current's quasi-steady value at
//! once, and the current follows within L/R (tens of microseconds): at a
//! 1 ms step the integrator would have to resolve that exponential with
//! sub-steps of a few microseconds, call after call, although it is the
//! free decay of one fast mode of the linearisation. With that mode's
//! eigenvalue λ, right and left eigenvectors v and u (u·v = 1), the mode's
//! coordinate φ = u·y obeys φ' = u·f: for a linear system exactly
//! φ' = λ·(φ − φ*), so the state is c = u·f(y)/λ off the mode's rest. The
//! integration follows ỹ = y − w(t) instead, where w(t) = c·e^{λt}·v on the
//! dynamic states (and its integral on the others): ỹ' = f(ỹ + w) − w'
//! holds exactly for any c, λ and v, and for the true ones it leaves ỹ
//! without the transient, so the sub-steps are those of the slow motion.

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// An input change that has moved state `state` off its slow motion: the
/// fast mode to take out is the one nearest that state's own rate
/// (∂f_k/∂y_k), and its column of the Jacobian depends on the input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kick {
    pub state: usize,
}

/// w(t) = c·e^{λt}·v: `shape` holds v on the dynamic rows; `rate` holds
/// λ·v there and J_qu·v on the integrals' rows (w' = c·e^{λt}·rate, so
/// the integrals' part of w is c·(e^{λt} − 1)/λ·rate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Transient<const N: usize> {
    lambda: f64,
    c: f64,
    shape: SVector<f64, N>,
    rate: SVector<f64, N>,
    dynamic: usize,
}

/// Power-iteration steps at most, and the relative change of the
/// eigenvalue's estimate at which it has converged: the kicked state is
/// usually the fastest by far (the current: 6·10³ to 3·10⁴/s against at
/// most 10³/s for the hydraulics or the motor), so each step gains one to
/// two digits. The split is exact for any eigenpair (see the module's
/// comment); an eigenvector off by ε leaves c·ε of the fast mode to the
/// integrator, at 10⁻⁷ and a load step's c of 10⁻² A a nA, five orders
/// below the current's absolute tolerance (at 10⁻¹⁰: 1.6 % more
/// instructions a commanded step, for the same integration error to two
/// digits).
const POWER_STEPS: usize = 12;
const CONVERGED: f64 = 1e-7;

/// Inverse-iteration steps, when the power iteration does not converge to
/// the kicked state's mode: the shift is that state's own diagonal entry,
/// within the coupling (a few per mille) of the eigenvalue and far from the
/// others, so each step gains many digits.
const ITERATIONS: usize = 2;

impl<const N: usize> Transient<N> {
    /// The mode of `jac` (∂f/∂u, N rows, D columns) nearest the kicked
    /// state's diagonal entry, with the amount c = u·f/λ of it that a state
    /// where f = `f0` holds; None if the shifted matrix is singular or the
    /// mode is not a decaying one.
    pub(super) fn new<const D: usize>(jac: &SMatrix<f64, N, D>, kick: Kick, f0: &SVector<f64, N>) -> Option<Self>
    where
        Const<D>: DimMin<Const<D>, Output = Const<D>>,
    {
        let j_uu = jac.fixed_rows::<D>(0).into_owned();
        let k = kick.state;
        let (v, u) = dominant(&j_uu, k).or_else(|| nearest(&j_uu, k))?;
        let lambda = (j_uu.row(k) * v)[0];
        let c = u.dot(&f0.fixed_rows::<D>(0)) / (lambda * u.dot(&v));
        if !(lambda < 0.0 && c.is_finite()) {
            return None;
        }
        let mut shape = SVector::<f64, N>::zeros();
        shape.fixed_rows_mut::<D>(0).copy_from(&v);
        let mut rate = jac * v;
        rate.fixed_rows_mut::<D>(0).copy_from(&(v * lambda));
        Some(Transient { lambda, c, shape, rate, dynamic: D })
    }

    /// The mode's eigenvalue λ [1/s].
    pub(super) fn lambda(&self) -> f64 {
        self.lambda
    }

    /// w(t) and w'(t) at a time t into the call where e^{λt} = `decay`:
    /// what the state holds of the transient then, and its rate.
    pub(super) fn at(&self, decay: f64) -> (SVector<f64, N>, SVector<f64, N>) {
        let rate = self.rate * (self.c * decay);
        let mut w = self.shape * (self.c * decay);
        for r in self.dynamic..N {
            w[r] = self.c * (decay - 1.0) / self.lambda * self.rate[r];
        }
        (w, rate)
    }
}

/// Right and left eigenvectors (1 in state `k`) of the dominant mode of
/// `j` by power iteration from state k's column and row, if it converges
/// to the mode of state k (its eigenvalue within half of the diagonal
/// entry): a matrix-vector product a step instead of a factorisation.
fn dominant<const D: usize>(j: &SMatrix<f64, D, D>, k: usize) -> Option<(SVector<f64, D>, SVector<f64, D>)> {
    let diagonal = j[(k, k)];
    let (mut v, mut u) = (j.column(k).into_owned(), j.row(k).transpose());
    let mut lambda = (diagonal, diagonal);
    for _ in 0..POWER_STEPS {
        (v, u) = (v / v[k], u / u[k]);
        let next = (j.row(k).dot(&v.transpose()), j.column(k).dot(&u));
        let converged = |old: f64, new: f64| (new - old).abs() <= CONVERGED * new.abs();
        if converged(lambda.0, next.0) && converged(lambda.1, next.1) {
            return ((next.0 - diagonal).abs() <= 0.5 * diagonal.abs()).then_some((v, u));
        }
        (v, u, lambda) = (j * v, j.tr_mul(&u), next);
    }
    None
}

/// Right and left eigenvectors (1 in state `k`) of the mode of `j` nearest
/// its diagonal entry k, by inverse iteration with that shift.
fn nearest<const D: usize>(j: &SMatrix<f64, D, D>, k: usize) -> Option<(SVector<f64, D>, SVector<f64, D>)>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    let lu = (j - SMatrix::<f64, D, D>::identity() * j[(k, k)]).lu();
    // P·A = L·U: A·x = b is x = U⁻¹·L⁻¹·P·b, and Aᵀ·x = b is
    // x = Pᵀ·L⁻ᵀ·U⁻ᵀ·b (one factorisation for both eigenvectors).
    let (l_t, u_t) = (lu.l().transpose(), lu.u().transpose());
    let left_solve = |b: &SVector<f64, D>| {
        let mut x = l_t.solve_upper_triangular(&u_t.solve_lower_triangular(b)?)?;
        lu.p().inv_permute_rows(&mut x);
        Some(x)
    };
    let (mut v, mut u) = (SVector::<f64, D>::zeros(), SVector::<f64, D>::zeros());
    (v[k], u[k]) = (1.0, 1.0);
    for _ in 0..ITERATIONS {
        v = lu.solve(&v)?;
        u = left_solve(&u)?;
        v /= v[k];
        u /= u[k];
    }
    Some((v, u))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fast mode coupled to a slow one: [[−1000, 5], [2, −1]] (and an
    /// integral row [3, 0.5]); the transient of state 0 found to the
    /// eigenpair of the matrix.
    #[test]
    fn the_mode_nearest_the_kicked_diagonal_is_the_eigenpair() {
        let jac = SMatrix::<f64, 3, 2>::new(-1000.0, 5.0, 2.0, -1.0, 3.0, 0.5);
        let f0 = SVector::<f64, 3>::new(1.0, 0.0, 0.0);
        let tr = Transient::<3>::new(&jac, Kick { state: 0 }, &f0).unwrap();
        let j_uu = jac.fixed_rows::<2>(0).into_owned();
        let lambda = tr.lambda;
        // The eigenvalues of the 2×2 block.
        let (tr2, det): (f64, f64) = (-1001.0, 1000.0 - 10.0);
        let exact = 0.5 * (tr2 - (tr2 * tr2 - 4.0 * det).sqrt());
        // Power iteration to its convergence test (10⁻⁷ a step): 9.8e-12
        // relative for λ, a residual of 2.0e-9·|λ|.
        assert!((lambda / exact - 1.0).abs() < 2e-11, "{lambda} against {exact}");
        let v = tr.shape.fixed_rows::<2>(0).into_owned();
        assert!((j_uu * v - v * lambda).norm() < 4e-9 * lambda.abs());
        // The integral's row of the rate is J_qu·v.
        assert!((tr.rate[2] - (3.0 * v[0] + 0.5 * v[1])).abs() < 1e-12);
        // w' is the derivative of w, on every row.
        let (dt, at) = (1e-7, |t: f64| tr.at(libm::exp(lambda * t)));
        let numeric = (at(1e-3 + dt).0 - at(1e-3 - dt).0) / (2.0 * dt);
        let rate = at(1e-3).1;
        assert!((numeric - rate).norm() < 1e-6 * rate.norm(), "{numeric} against {rate}");
        assert_eq!(tr.at(1.0).0, tr.shape * tr.c);
    }

    /// y' = J·y + b for y₀ off its rest: the transient taken out leaves a
    /// remainder with no fast mode, f(ỹ) has nothing of the fast mode.
    #[test]
    fn what_is_taken_out_leaves_no_fast_mode() {
        let jac = SMatrix::<f64, 2, 2>::new(-1000.0, 5.0, 2.0, -1.0);
        let b = SVector::<f64, 2>::new(3.0, 1.0);
        let y0 = SVector::<f64, 2>::new(0.2, 1.0);
        let f = |y: &SVector<f64, 2>| jac * y + b;
        let tr = Transient::<2>::new(&jac, Kick { state: 0 }, &f(&y0)).unwrap();
        let rest = y0 - tr.at(1.0).0;
        // The left eigenvector of the fast mode, from the transposed matrix.
        let u = SVector::<f64, 2>::new(1.0, 5.0 / (tr.lambda + 1.0));
        // 9.4e-12 of it is left, the eigenvector's error.
        assert!(u.dot(&f(&rest)).abs() < 2e-11 * u.dot(&f(&y0)).abs(), "{} of {}", u.dot(&f(&rest)), u.dot(&f(&y0)));
    }

    /// The eigenpair of a 2×2 block [[a, b], [c, d]] (negative trace)
    /// nearest a, without cancellation: the eigenvalues 0.5·(tr − root)
    /// and det/that, v = (1, c/(λ − d)), u = (1, b/(λ − d)).
    fn eigenpair(a: f64, b: f64, c: f64, d: f64) -> (f64, f64, f64) {
        let (tr, det) = (a + d, a * d - b * c);
        let fast = 0.5 * (tr - (tr * tr - 4.0 * det).sqrt());
        let lambda = [fast, det / fast].into_iter().min_by(|x, y| (x - a).abs().total_cmp(&(y - a).abs())).unwrap();
        (lambda, c / (lambda - d), b / (lambda - d))
    }

    /// The kicked state the fastest (power iteration) or not (the faster
    /// mode is another state's: inverse iteration): either way its own
    /// mode, to the eigenpair: power iteration to its convergence test
    /// (relative errors of λ, v and c: 9.8e-12, 9.8e-7 and 2.9e-11),
    /// inverse iteration to the rounding (2.2e-16, 0 and 2.2e-16).
    #[test]
    fn the_kicked_mode_whether_or_not_it_is_the_fastest() {
        let (power, inverse) = ([2e-11, 2e-6, 6e-11], [4.4e-16, 2.2e-16, 4.4e-16]);
        for ((a, b, c, d), bound) in [((-1000.0, 5.0, 2.0, -1.0), power), ((-1000.0, 5.0, 2.0, -1e5), inverse)] {
            let (lambda, v1, u1) = eigenpair(a, b, c, d);
            let jac = SMatrix::<f64, 2, 2>::new(a, b, c, d);
            let tr = Transient::<2>::new(&jac, Kick { state: 0 }, &SVector::<f64, 2>::new(1.0, 0.0)).unwrap();
            assert!((tr.lambda / lambda - 1.0).abs() <= bound[0], "{} against {lambda}", tr.lambda);
            assert!((tr.shape[1] / v1 - 1.0).abs() <= bound[1], "v: {} against {v1}", tr.shape[1]);
            // c = u·f/(λ·u·v) with f = (1, 0).
            let c_exact = 1.0 / (lambda * (1.0 + u1 * v1));
            assert!((tr.c / c_exact - 1.0).abs() <= bound[2], "c: {} against {c_exact}", tr.c);
        }
    }
}
