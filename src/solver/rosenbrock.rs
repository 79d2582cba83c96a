//! The stiff integrator: ROS34PW2, a four-stage, third-order, L-stable
//! Rosenbrock-W method with an embedded second-order solution for the error
//! estimate and adaptive sub-steps.
//!
//! Linearly implicit: one solve with `I − γhJ` per stage and no Newton
//! iteration, so the cost per sub-step is fixed and small. As a W-method it
//! keeps its order with a Jacobian from an earlier point, so J and the
//! inverse of `I − γhJ` are kept across sub-steps and calls and evaluated
//! anew only after rejected sub-steps (see [`integrate`]). All matrices are
//! stack-allocated (`nalgebra` static sizes): no heap use in the step path.

use std::cell::Cell;

use nalgebra::{Const, DimMin, SMatrix, SVector};

use super::transient::{Kick, Transient};

/// An autonomous ODE `y' = f(y)` with `N` states (inputs are held constant
/// over a communication step; a model that needs time adds it as a state).
/// The first `D` states are the dynamic ones; the other `N − D` are
/// integrals of them (energies, masses) that `f` never reads, so they need
/// no Jacobian column and stay out of the linear solve.
pub trait OdeSystem<const N: usize, const D: usize> {
    fn rhs(&self, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// Scale of dynamic state `j` below which its finite-difference step
    /// stops shrinking (the step is 1e-7·max(|y_j|, scale)).
    fn fd_scale(&self, _j: usize) -> f64 {
        1e-5
    }

    /// Column `j` of ∂f/∂y at `y` in closed form, for the state an input
    /// change kicks (see [`integrate_kicked`]): a model whose input enters
    /// a few known entries saves the evaluation a finite difference costs.
    /// None: by finite difference.
    fn exact_column(&self, _y: &SVector<f64, N>, _j: usize) -> Option<SVector<f64, N>> {
        None
    }
}

/// When a right-hand side is evaluated: stage `i` of the sub-step of size
/// `h` from `t` into the call, at t + C_i·h (a Jacobian's columns: stage 0
/// at t).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stage {
    t: f64,
    h: f64,
    i: usize,
}

impl Stage {
    /// The start of a sub-step from `t`.
    fn start(t: f64) -> Self {
        Stage { t, h: 0.0, i: 0 }
    }
}

/// The system as one call integrates it: its right-hand side at a stage
/// of a sub-step. Two kinds, so that the plain one compiles to the
/// system's own `rhs` (the step of the integrated models is mostly this call).
trait Path<const N: usize, const D: usize> {
    fn rhs(&self, y: &SVector<f64, N>, at: Stage) -> SVector<f64, N>;
    fn fd_scale(&self, j: usize) -> f64;
}

/// The system itself.
struct Plain<'a, S>(&'a S);

impl<S: OdeSystem<N, D>, const N: usize, const D: usize> Path<N, D> for Plain<'_, S> {
    fn rhs(&self, y: &SVector<f64, N>, _at: Stage) -> SVector<f64, N> {
        self.0.rhs(y)
    }

    fn fd_scale(&self, j: usize) -> f64 {
        self.0.fd_scale(j)
    }
}

/// The system for ỹ = y − w(t), a transient w taken out: ỹ' = f(ỹ + w) − w'.
struct Shifted<'a, S, const N: usize> {
    sys: &'a S,
    transient: Transient<N>,
    clock: Cell<Clock>,
}

/// The transient's decay e^{λt} at the start `t` of the last sub-step, and
/// e^{λ·C_i·h} for its size `h`: the stages of a sub-step, and the start
/// of the next (t + h), take their decay from these by a product, so that
/// a sub-step of the last one's size costs no exponential (the call's
/// sub-steps are of one size, see [`substeps`]).
#[derive(Clone, Copy, Debug)]
struct Clock {
    t: f64,
    start: f64,
    h: f64,
    stages: [f64; 4],
}

impl<'a, S, const N: usize> Shifted<'a, S, N> {
    fn new(sys: &'a S, transient: Transient<N>) -> Self {
        Shifted { sys, transient, clock: Cell::new(Clock { t: 0.0, start: 1.0, h: 0.0, stages: [1.0; 4] }) }
    }

    /// e^{λ·(t + C_i·h)} at stage `at`.
    fn decay(&self, at: Stage) -> f64 {
        let lambda = self.transient.lambda();
        let mut clock = self.clock.get();
        if at.t != clock.t {
            let next = at.t == clock.t + clock.h;
            clock.start = if next { clock.start * clock.stages[3] } else { libm::exp(lambda * at.t) };
            clock.t = at.t;
        }
        // A sub-step's start (stage 0, a Jacobian's columns) leaves the
        // factors of the size in use; stages[0] is 1 for every size.
        if at.i != 0 && at.h != clock.h {
            clock.h = at.h;
            clock.stages = C.map(|c| if c == 0.0 { 1.0 } else { libm::exp(lambda * c * at.h) });
        }
        self.clock.set(clock);
        clock.start * clock.stages[at.i]
    }
}

impl<S: OdeSystem<N, D>, const N: usize, const D: usize> Path<N, D> for Shifted<'_, S, N> {
    fn rhs(&self, y: &SVector<f64, N>, at: Stage) -> SVector<f64, N> {
        let (w, rate) = self.transient.at(self.decay(at));
        self.sys.rhs(&(y + w)) - rate
    }

    fn fd_scale(&self, j: usize) -> f64 {
        self.sys.fd_scale(j)
    }
}

/// Forward-difference column j of ∂f/∂u at `y`, where f(y) = `f0`.
fn column<P: Path<N, D>, const N: usize, const D: usize>(
    path: &P,
    y: &SVector<f64, N>,
    t: f64,
    f0: &SVector<f64, N>,
    j: usize,
) -> SVector<f64, N> {
    let delta = 1e-7 * y[j].abs().max(path.fd_scale(j));
    let mut yp = *y;
    yp[j] = y[j] + delta;
    (path.rhs(&yp, Stage::start(t)) - f0) / delta
}

/// Forward-difference Jacobian ∂f/∂u over the dynamic states u: N rows, D
/// columns (the integrals' rows are needed, their columns are zero).
fn jacobian<P: Path<N, D>, const N: usize, const D: usize>(
    path: &P,
    y: &SVector<f64, N>,
    t: f64,
    f0: &SVector<f64, N>,
) -> SMatrix<f64, N, D> {
    let mut jac = SMatrix::<f64, N, D>::zeros();
    for j in 0..D {
        jac.set_column(j, &column(path, y, t, f0, j));
    }
    jac
}

/// What the integrator carries from one call to the next: its settings,
/// the last sub-step size and the Jacobian it last evaluated (part of the
/// model's state, so a restored state steps to the same bits).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Control<const N: usize, const D: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Sub-step [s] that last passed the error test (0: none yet).
    pub h_sub: f64,
    /// Upper bound on sub-steps per call before the step is given up.
    pub max_substeps: u32,
    /// Factor on every absolute tolerance (1; a reference run tightens it
    /// with `rtol`, see [`Control::reference`]).
    pub atol_factor: f64,
    /// The Jacobian last evaluated, with its stage inverse (none yet: None).
    lin: Option<Linearised<N, D>>,
}

/// ∂f/∂u at an earlier point and (I − γ·h·J_uu)⁻¹ for the sub-step `w_h`
/// (0: not yet worked out); the sub-steps accepted with it, and whether the
/// next sub-step is to evaluate it anew (see [`integrate`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Linearised<const N: usize, const D: usize> {
    jac: SMatrix<f64, N, D>,
    w_inv: SMatrix<f64, D, D>,
    w_h: f64,
    age: u32,
    renew: bool,
}

impl<const N: usize, const D: usize> Linearised<N, D> {
    fn new(jac: SMatrix<f64, N, D>) -> Self {
        Linearised { jac, w_inv: SMatrix::zeros(), w_h: 0.0, age: 0, renew: false }
    }

    /// Column k of J anew, and the stage inverse with it by Sherman–Morrison
    /// (the matrix changes by a rank-one term: O(D²) instead of an inverse).
    fn renew_column(&mut self, k: usize, column: SVector<f64, N>) {
        let change = (column - self.jac.column(k)).fixed_rows::<D>(0) * (-GAMMA * self.w_h);
        self.jac.set_column(k, &column);
        // W' = W + change·e_kᵀ: W'⁻¹ = W⁻¹ − (W⁻¹·change)(e_kᵀ·W⁻¹)/(1 + e_kᵀ·W⁻¹·change).
        let w_change = self.w_inv * change;
        let denominator = 1.0 + w_change[k];
        if self.w_h > 0.0 && denominator.abs() > 1e-3 {
            self.w_inv -= w_change * (self.w_inv.row(k) / denominator);
        } else {
            self.w_h = 0.0;
        }
    }

    /// (I − γ·h_w·J_uu)⁻¹ and its h_w, for a sub-step h: kept while J stays
    /// and h is within `REUSE` of h_w (a whole communication step in one
    /// sub-step, call after call, or sub-steps that change by little), or
    /// `None` if singular. As a W-method the scheme may use the matrix
    /// A = J·h_w/h: I − γ·h·A is the kept matrix.
    fn stage_inverse(&mut self, h: f64) -> Option<(SMatrix<f64, D, D>, f64)>
    where
        Const<D>: DimMin<Const<D>, Output = Const<D>>,
    {
        if !(self.w_h > 0.0 && (h / self.w_h - 1.0).abs() <= REUSE) {
            self.w_inv = (SMatrix::<f64, D, D>::identity() - self.jac.fixed_rows::<D>(0) * (GAMMA * h)).try_inverse()?;
            self.w_h = h;
        }
        Some((self.w_inv, self.w_h))
    }
}

impl<const N: usize, const D: usize> Control<N, D> {
    /// The defaults with relative tolerance `rtol`.
    pub fn with_rtol(rtol: f64) -> Self {
        Control { rtol, ..Self::default() }
    }

    /// The settings of a reference run at relative tolerance `rtol`: the
    /// absolute tolerances shrink by the same factor as the relative one.
    pub fn reference(&self, rtol: f64) -> Self {
        Control { max_substeps: 100_000_000, ..self.tolerance(rtol) }
    }

    /// These settings at a host's relative tolerance `rtol` instead, with
    /// the absolute tolerances scaled by the same factor (the model's
    /// choice of scale kept), afresh.
    pub fn tolerance(&self, rtol: f64) -> Self {
        Control { rtol, atol_factor: rtol / self.rtol, ..Self::default() }
    }
}

impl<const N: usize, const D: usize> Default for Control<N, D> {
    fn default() -> Self {
        Control { rtol: 1e-6, h_sub: 0.0, max_substeps: 200_000, atol_factor: 1.0, lin: None }
    }
}

/// The relative tolerances a host may ask of the integrator: tighter than
/// 1e-12 its own rounding is the error; looser than 1e-3 its step-size
/// control no longer follows the stiff modes.
pub const RTOL_RANGE: (f64, f64) = (1e-12, 1e-3);

/// The tolerance the integrator keeps when a host asks for `rtol`.
pub fn kept_tolerance(rtol: f64) -> f64 {
    rtol.clamp(RTOL_RANGE.0, RTOL_RANGE.1)
}

/// Integration stopped early; the state is valid up to `done` [s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveError {
    pub done: f64,
    pub cause: &'static str,
}

/// Integrate `y` over `span` [s]. `atol` gives each state's absolute
/// tolerance (its scale). On error `y` holds the last accepted state.
///
/// The Jacobian is kept from sub-step to sub-step and from call to call
/// (inputs change between calls: the W-method needs no exact one). A
/// rejected sub-step evaluates it anew at the same point if it is older
/// than `REFRESH_AFTER` accepted sub-steps or if the sub-step before was
/// rejected too: a single rejection is the step size's. An accepted sub-step that may
/// not grow while the Jacobian is older than `STALE_AFTER` accepted
/// sub-steps has it evaluated anew before the next one, in this call or
/// the next: a Jacobian that misses a stiff mode which has appeared since
/// (a valve that opened) holds the sub-step at that mode's explicit
/// stability limit, at an error just under the tolerance and no rejection.
pub fn integrate<S: OdeSystem<N, D>, const N: usize, const D: usize>(
    sys: &S,
    y: &mut SVector<f64, N>,
    span: f64,
    atol: &SVector<f64, N>,
    ctrl: &mut Control<N, D>,
) -> Result<(), SolveError>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    integrate_kicked(sys, y, span, atol, ctrl, None)
}

/// [`integrate`] after an input change that has moved a state off its slow
/// motion (`kick`): the Jacobian's column of that state is evaluated anew
/// (the input it depends on changed; in closed form where the system has
/// it, [`OdeSystem::exact_column`]), and the fast mode the kick starts is
/// followed in closed form (`transient`), so the sub-steps need not resolve
/// its decay. Without a kick, exactly [`integrate`].
pub fn integrate_kicked<S: OdeSystem<N, D>, const N: usize, const D: usize>(
    sys: &S,
    y: &mut SVector<f64, N>,
    span: f64,
    atol: &SVector<f64, N>,
    ctrl: &mut Control<N, D>,
    kick: Option<Kick>,
) -> Result<(), SolveError>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    const { assert!(D <= N) };
    let plain = Plain(sys);
    let mut f0 = sys.rhs(y);
    let fresh = ctrl.lin.is_none();
    let lin = ctrl.lin.get_or_insert_with(|| Linearised::new(jacobian(&plain, y, 0.0, &f0)));
    let Some(kick) = kick.filter(|k| k.state < D) else {
        return substeps(&plain, y, f0, span, atol, ctrl, fresh);
    };
    if !fresh {
        let k = kick.state;
        lin.renew_column(k, sys.exact_column(y, k).unwrap_or_else(|| column(&plain, y, 0.0, &f0, k)));
    }
    let Some(transient) = Transient::new(&lin.jac, kick, &f0) else {
        return substeps(&plain, y, f0, span, atol, ctrl, fresh);
    };
    let (w, rate) = transient.at(1.0);
    (*y, f0) = (*y - w, f0 - rate);
    let shifted = Shifted::new(sys, transient);
    let result = substeps(&shifted, y, f0, span, atol, ctrl, fresh);
    let done = result.map_or_else(|e| e.done, |()| span);
    *y += transient.at(shifted.decay(Stage::start(done))).0;
    result
}

/// The sub-steps of one call along `path`, from `y` where its rate is `f0`
/// (`fresh`: the Jacobian was evaluated there).
fn substeps<P: Path<N, D>, const N: usize, const D: usize>(
    path: &P,
    y: &mut SVector<f64, N>,
    mut f0: SVector<f64, N>,
    span: f64,
    atol: &SVector<f64, N>,
    ctrl: &mut Control<N, D>,
    mut fresh: bool,
) -> Result<(), SolveError>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    let atol = atol * ctrl.atol_factor;
    let lin = ctrl.lin.get_or_insert_with(|| Linearised::new(jacobian(path, y, 0.0, &f0)));
    // The last attempt failed.
    let mut again = false;
    let mut t = 0.0;
    let mut h = if ctrl.h_sub > 0.0 { ctrl.h_sub.min(span) } else { span };
    for _ in 0..ctrl.max_substeps {
        if lin.renew {
            *lin = Linearised::new(jacobian(path, y, t, &f0));
            fresh = true;
        }
        let h_try = equal_part(span - t, h);
        match ros_step(path, y, t, &f0, lin, h_try, &atol, ctrl.rtol) {
            Some((y_new, err)) if err <= 1.0 => {
                *y = y_new;
                let at_end = Stage { t, h: h_try, i: 3 };
                t += h_try;
                lin.age += 1;
                lin.renew = lin.age >= STALE_AFTER && growth(err) < STALE_GROWTH;
                h = h_try * growth(err);
                // The next call starts with the size this step proposes.
                ctrl.h_sub = h;
                if span - t <= span * 1e-12 {
                    return Ok(());
                }
                // Stage 3 is at the sub-step's end (C₃ = 1).
                (f0, fresh, again) = (path.rhs(y, at_end), false, false);
                continue;
            }
            // Rejected (err > 1): growth shrinks the step, by 0.2 to 0.9.
            Some((_, err)) => h = h_try * growth(err),
            None => h = h_try * 0.25,
        }
        if !fresh && (again || lin.age >= REFRESH_AFTER) {
            *lin = Linearised::new(jacobian(path, y, t, &f0));
            fresh = true;
        }
        again = true;
        if h < span * 1e-12 || h < 1e-15 {
            return Err(SolveError { done: t, cause: "sub-step size underflow" });
        }
    }
    Err(SolveError { done: t, cause: "too many sub-steps" })
}

/// The sub-step that divides `remaining` [s] into equal parts of at most
/// `h` (within 0.1 %: a sliver is stretched into the last part): the
/// sub-steps to a call's end, and the next call's, keep one size and with
/// it their stage inverse, where sub-steps of the proposed size and a
/// shorter last one would change the size twice a call.
fn equal_part(remaining: f64, h: f64) -> f64 {
    remaining / (remaining / h * 0.999).ceil().max(1.0)
}

/// Accepted sub-steps after which a single rejection evaluates the
/// Jacobian anew (the state has drifted away from it).
const REFRESH_AFTER: u32 = 8;

/// Accepted sub-steps after which a sub-step that may grow by less than
/// `STALE_GROWTH` evaluates the Jacobian anew (an accuracy-limited sub-step
/// pays one evaluation per `STALE_AFTER`).
const STALE_AFTER: u32 = 16;
const STALE_GROWTH: f64 = 1.2;

/// How far a sub-step may differ from the one the stage inverse was worked
/// out for and still use it (relative).
const REUSE: f64 = 0.2;

/// Step-size factor from the scaled error (embedded order 2: local error
/// O(h³), exponent 1/3; in single precision, a third of the cost, far finer
/// than the factor needs).
fn growth(err: f64) -> f64 {
    if err <= 1e-10 {
        5.0
    } else {
        (0.9 / f64::from(libm::cbrtf(err as f32))).clamp(0.2, 5.0)
    }
}

/// ROS34PW2 (Rang & Angermann, BIT Numer. Math. 45, 2005, Table 4.4): four
/// stages, order 3 with an embedded order-2 solution, L-stable, stiffly
/// accurate, and a W-method: it keeps its order with any matrix in place of
/// the Jacobian. Stage i solves
/// (I − γhJ)·k_i = h·f(y + Σ_j α_ij·k_j) + hJ·Σ_j γ_ij·k_j, and
/// y₁ = y + Σ b_i·k_i; the embedded solution uses b̂.
const GAMMA: f64 = 0.435866521508459;
const ALPHA: [[f64; 3]; 4] =
    [[0.0, 0.0, 0.0], [0.871733043016918, 0.0, 0.0], [0.8445706001536942, -0.11299064236484185, 0.0], [0.0, 0.0, 1.0]];
const GAMMA_OFF: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [-0.871733043016918, 0.0, 0.0],
    [-0.9033805701304408, 0.054180672388095326, 0.0],
    [0.24212380706095346, -1.2232505839045147, 0.5452602553351021],
];
/// Stage times c_i = Σ_j α_ij (the stages' time, for a system that reads
/// it; as a W-method the scheme needs no ∂f/∂t).
const C: [f64; 4] = [0.0, 0.871733043016918, 0.8445706001536942 - 0.11299064236484185, 1.0];
const B: [f64; 4] = [0.24212380706095346, -1.2232505839045147, 1.545260255335102, GAMMA];
const B_HAT: [f64; 4] = [0.3781090314581937, -0.09604229221242318, 0.5, 0.2179332607542295];

/// One ROS34PW2 step from y, where f(y) = `f0`: the new state and its scaled error norm
/// (max norm), or `None` if the step produced a non-finite value or a
/// singular matrix. With J = [[J_uu, 0], [J_qu, 0]] the solve of
/// (I − γhJ)·k = r is k_u = (I − γhJ_uu)⁻¹·r_u, k_q = r_q + γh·J_qu·k_u.
#[allow(clippy::too_many_arguments)]
fn ros_step<P: Path<N, D>, const N: usize, const D: usize>(
    path: &P,
    y: &SVector<f64, N>,
    t: f64,
    f0: &SVector<f64, N>,
    lin: &mut Linearised<N, D>,
    h: f64,
    atol: &SVector<f64, N>,
    rtol: f64,
) -> Option<(SVector<f64, N>, f64)>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    // With A = J·h_w/h in place of J: h·A = h_w·J.
    let (w_inv, h_w) = lin.stage_inverse(h)?;
    let gh = GAMMA * h_w;
    let dynamic = |v: &SVector<f64, N>| v.fixed_rows::<D>(0).into_owned();
    let mut k = [SVector::<f64, N>::zeros(); 4];
    for i in 0..4 {
        let (mut stage, mut coupled) = (*y, SVector::<f64, N>::zeros());
        for j in 0..i {
            stage += k[j] * ALPHA[i][j];
            coupled += k[j] * GAMMA_OFF[i][j];
        }
        let f = if i == 0 { *f0 } else { path.rhs(&stage, Stage { t, h, i }) };
        let r = f * h + lin.jac * dynamic(&coupled) * h_w;
        let k_u = w_inv * dynamic(&r);
        k[i] = r + lin.jac * (k_u * gh);
        k[i].fixed_rows_mut::<D>(0).copy_from(&k_u);
    }
    let (mut y_new, mut err_vec) = (*y, SVector::<f64, N>::zeros());
    for i in 0..4 {
        y_new += k[i] * B[i];
        err_vec += k[i] * (B[i] - B_HAT[i]);
    }
    let mut err: f64 = 0.0;
    for i in 0..N {
        if !y_new[i].is_finite() {
            return None;
        }
        let scale = atol[i] + rtol * y[i].abs().max(y_new[i].abs());
        err = err.max(err_vec[i].abs() / scale);
    }
    Some((y_new, err))
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay(f64);
    impl OdeSystem<1, 1> for Decay {
        fn rhs(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
            SVector::<f64, 1>::new(-self.0 * y[0])
        }
    }

    #[test]
    fn matches_exponential_decay() {
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut c = Control::<1, 1>::default();
        integrate(&Decay(3.0), &mut y, 1.0, &SVector::<f64, 1>::new(1e-9), &mut c).unwrap();
        assert!((y[0] - libm::exp(-3.0)).abs() < 1e-6, "{}", y[0]);
    }

    /// A host's tolerance replaces the relative one and scales the absolute
    /// ones by the same factor; a reference run allows many more sub-steps;
    /// the tolerance kept is the host's, within [`RTOL_RANGE`].
    #[test]
    fn tolerances_as_asked_within_the_range() {
        let ctrl = Control::<1, 1>::with_rtol(1e-8);
        assert_eq!((ctrl.rtol, ctrl.max_substeps, ctrl.atol_factor), (1e-8, 200_000, 1.0));
        let host = ctrl.tolerance(1e-10);
        assert_eq!((host.rtol, host.atol_factor, host.max_substeps), (1e-10, 1e-10 / 1e-8, 200_000));
        let reference = ctrl.reference(1e-12);
        assert_eq!((reference.rtol, reference.atol_factor, reference.max_substeps), (1e-12, 1e-12 / 1e-8, 100_000_000));
        assert_eq!([kept_tolerance(1e-15), kept_tolerance(1e-7), kept_tolerance(0.5)], [1e-12, 1e-7, 1e-3]);
    }

    /// The same decay at 1e-4 and 1e-9: the error shrinks with the asked
    /// tolerance (the absolute one follows the relative).
    #[test]
    fn a_tighter_tolerance_gives_a_smaller_error() {
        let error = |rtol: f64| {
            let mut y = SVector::<f64, 1>::new(1.0);
            let mut c = Control::<1, 1>::default().tolerance(rtol);
            integrate(&Decay(3.0), &mut y, 1.0, &SVector::<f64, 1>::new(1e-3), &mut c).unwrap();
            (y[0] - libm::exp(-3.0)).abs()
        };
        let (loose, tight) = (error(1e-4), error(1e-9));
        assert!(tight < 1e-3 * loose, "{tight} at 1e-9 against {loose} at 1e-4");
    }

    /// An oscillator of 100 Hz that counts its evaluations.
    struct Counted(std::cell::Cell<u32>);
    impl OdeSystem<2, 2> for Counted {
        fn rhs(&self, y: &SVector<f64, 2>) -> SVector<f64, 2> {
            self.0.set(self.0.get() + 1);
            let w = 2.0 * std::f64::consts::PI * 100.0;
            SVector::<f64, 2>::new(y[1], -w * w * y[0])
        }
    }

    /// A call starts with the sub-step the last one proposed: the second
    /// of two one-period calls does not repeat the first's rejected tries
    /// of the whole span.
    #[test]
    fn a_call_starts_with_the_last_sub_step() {
        let sys = Counted(std::cell::Cell::new(0));
        let (mut y, atol) = (SVector::<f64, 2>::new(1.0, 0.0), SVector::<f64, 2>::new(1e-6, 1e-3));
        let mut c = Control::<2, 2>::default();
        let mut calls = [0; 2];
        for n in &mut calls {
            sys.0.set(0);
            integrate(&sys, &mut y, 0.01, &atol, &mut c).unwrap();
            *n = sys.0.get();
        }
        assert!(c.h_sub > 0.0 && c.h_sub < 0.01, "{}", c.h_sub);
        // 798 and 784: the 14 of the first call's tries at the whole span
        // (a call that started from the span again would repeat them).
        assert!(calls[1] + 7 <= calls[0], "evaluations per call: {calls:?}");
    }

    /// A fast decay whose right-hand side is undefined below 0 (a square
    /// root, a pressure's logarithm): a stage that overshoots gives NaN.
    struct Guarded;
    impl OdeSystem<1, 1> for Guarded {
        fn rhs(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
            SVector::<f64, 1>::new(if y[0] < 0.0 { f64::NAN } else { -50.0 * y[0] })
        }
    }

    /// A sub-step that gives a non-finite value is retried smaller, and
    /// the integration arrives, at e^(−50·t).
    #[test]
    fn a_non_finite_stage_is_retried_smaller() {
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut c = Control::<1, 1>::default();
        integrate(&Guarded, &mut y, 0.1, &SVector::<f64, 1>::new(1e-9), &mut c).unwrap();
        assert!((y[0] - libm::exp(-5.0)).abs() < 1e-6, "{}", y[0]);
    }

    /// A right-hand side defined at its start alone: no sub-step can be
    /// taken.
    struct Nowhere(std::cell::Cell<u32>);
    impl OdeSystem<1, 1> for Nowhere {
        fn rhs(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
            self.0.set(self.0.get() + 1);
            SVector::<f64, 1>::new(if y[0] == 1.0 { -1.0 } else { f64::NAN })
        }
    }

    /// An integration that cannot proceed quarters its sub-step after
    /// each failed try and stops, having done nothing, once it is below
    /// 1e-12 of the span or 1e-15 s: f(y₀) and the Jacobian, then three
    /// stage evaluations a try.
    #[test]
    fn an_integration_that_cannot_proceed_stops_at_the_underflow() {
        for span in [1e6, 1.0, 1e-6] {
            let sys = Nowhere(std::cell::Cell::new(0));
            let mut y = SVector::<f64, 1>::new(1.0);
            let err = integrate(&sys, &mut y, span, &SVector::<f64, 1>::new(1e-9), &mut Control::<1, 1>::default()).unwrap_err();
            assert_eq!((err.done, err.cause, y[0]), (0.0, "sub-step size underflow", 1.0));
            let (mut h, mut tries) = (span, 0);
            while h >= (span * 1e-12).max(1e-15) {
                (h, tries) = (h * 0.25, tries + 1);
            }
            assert_eq!(sys.0.get(), 2 + 3 * tries, "span {span}");
        }
    }

    /// y' = −y³: its forward difference has the relative error δ/y.
    struct Cubic;
    impl OdeSystem<1, 1> for Cubic {
        fn rhs(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
            SVector::<f64, 1>::new(-y[0] * y[0] * y[0])
        }
    }

    /// The difference step is 1e-7 of the state (of the scale 1e-5 below
    /// it): the Jacobian is −3y² to the step's own 1.0e-7, from a state of
    /// 1e-4 to one of 1e3.
    #[test]
    fn the_jacobian_is_the_derivative_to_its_difference_step() {
        for y0 in [1e-4, 1.0, 1e3] {
            let y = SVector::<f64, 1>::new(y0);
            let jac = jacobian(&Plain(&Cubic), &y, 0.0, &Cubic.rhs(&y));
            let exact = -3.0 * y0 * y0;
            assert!((jac[0] / exact - 1.0).abs() < 2e-7, "y = {y0}: {} against {exact}", jac[0]);
        }
    }

    /// y' = [−y₀·y₁, y₀² − y₁] from (1, 0.5): a nonlinear, non-stiff test.
    struct Coupled;
    impl OdeSystem<2, 2> for Coupled {
        fn rhs(&self, y: &SVector<f64, 2>) -> SVector<f64, 2> {
            SVector::<f64, 2>::new(-y[0] * y[1], y[0] * y[0] - y[1])
        }
    }

    /// Local error of one step of size h with matrix `jac` in place of J,
    /// against the same problem integrated at rtol 1e-13.
    fn local_error(h: f64, jac: SMatrix<f64, 2, 2>) -> f64 {
        let y = SVector::<f64, 2>::new(1.0, 0.5);
        let atol = SVector::<f64, 2>::repeat(1.0);
        let (one, _) = ros_step(&Plain(&Coupled), &y, 0.0, &Coupled.rhs(&y), &mut Linearised::new(jac), h, &atol, 0.0).unwrap();
        let mut exact = y;
        let mut c = Control::<2, 2> { rtol: 1e-13, atol_factor: 1e-13, max_substeps: 10_000_000, ..Control::default() };
        integrate(&Coupled, &mut exact, h, &atol, &mut c).unwrap();
        (one - exact).norm()
    }

    #[test]
    fn third_order_with_any_matrix_for_the_jacobian() {
        // Local error O(h⁴): halving h divides it by 16, with the exact
        // Jacobian and with a wrong one (the W-method property).
        let y = SVector::<f64, 2>::new(1.0, 0.5);
        let exact = SMatrix::<f64, 2, 2>::new(-y[1], -y[0], 2.0 * y[0], -1.0);
        for jac in [exact, SMatrix::zeros(), exact * 3.0] {
            let ratio = local_error(0.02, jac) / local_error(0.01, jac);
            // 15.73, 15.76 and 15.02.
            assert!((ratio / 16.0 - 1.0).abs() < 0.1, "ratio {ratio} with J = {jac}");
        }
    }

    #[test]
    fn stable_when_very_stiff() {
        // h·λ = 1e6: an explicit scheme would explode; L-stability damps it.
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut c = Control::<1, 1>::default();
        integrate(&Decay(1e9), &mut y, 1e-3, &SVector::<f64, 1>::new(1e-9), &mut c).unwrap();
        assert!(y[0].abs() < 1e-9);
    }

    /// A rotor driven by a torque through a generator into a load R
    /// (J = 5e-5 kg·m², k = 0.25, L = 2 mH): [ω, i, ∫R·i² dt], the current's
    /// L/R about 60 µs. It counts its evaluations; `exact`: it gives the
    /// current's column in closed form.
    struct Generator {
        r: f64,
        calls: std::cell::Cell<u32>,
        exact: bool,
    }
    impl OdeSystem<3, 2> for Generator {
        fn rhs(&self, y: &SVector<f64, 3>) -> SVector<f64, 3> {
            self.calls.set(self.calls.get() + 1);
            let (omega, i) = (y[0], y[1]);
            SVector::<f64, 3>::new((0.5 - 0.25 * i) / 5e-5, (0.25 * omega - self.r * i) / 2e-3, self.r * i * i)
        }
        fn fd_scale(&self, j: usize) -> f64 {
            [1.0, 1e-2][j]
        }
        fn exact_column(&self, y: &SVector<f64, 3>, j: usize) -> Option<SVector<f64, 3>> {
            (self.exact && j == 1).then(|| SVector::<f64, 3>::new(-0.25 / 5e-5, -self.r / 2e-3, 2.0 * self.r * y[1]))
        }
    }

    /// Spun up at R = 30 Ω, then 1 ms at R = 30.4 Ω (a commanded load moves
    /// by as much in a step): with the kick the step takes a tenth of the
    /// evaluations that resolving the current's transient takes, one fewer
    /// with the current's column in closed form, and all arrive within
    /// their tolerance of a 1e-12 integration.
    #[test]
    fn a_kicked_load_step_is_cheap_and_as_accurate() {
        let atol = SVector::<f64, 3>::new(1e-4, 1e-5, 1e-5);
        let mut start = SVector::<f64, 3>::zeros();
        let mut warm = Control::<3, 2>::default();
        let before = Generator { r: 30.0, calls: Default::default(), exact: false };
        integrate(&before, &mut start, 0.2, &atol, &mut warm).unwrap();
        let after = |exact: bool| Generator { r: 30.4, calls: Default::default(), exact };
        let mut exact = start;
        integrate(&after(false), &mut exact, 1e-3, &atol, &mut Control::default().reference(1e-12)).unwrap();
        let run = |sys: Generator, kick: Option<Kick>| {
            let (mut y, mut c) = (start, warm);
            integrate_kicked(&sys, &mut y, 1e-3, &atol, &mut c, kick).unwrap();
            (sys.calls.get(), (y - exact).component_div(&atol).amax())
        };
        let kick = Some(Kick { state: 1 });
        let (kicked, closed, plain) = (run(after(false), kick), run(after(true), kick), run(after(false), None));
        // 5 evaluations (f, the current's column, one sub-step), 4 and 82;
        // errors of 0.31, 0.31 and 0.003 of the absolute tolerance.
        assert!(kicked.0 * 10 <= plain.0, "evaluations: {} kicked, {} plain", kicked.0, plain.0);
        assert_eq!(closed.0 + 1, kicked.0, "the closed-form column saves the evaluation of the difference");
        for (name, run) in [("kicked", kicked), ("closed form", closed), ("plain", plain)] {
            assert!(run.1 < 1.0, "{name}: error {} of atol", run.1);
        }
    }

    /// What is left of a call is divided into equal parts of at most the
    /// proposed sub-step; within 0.1 % of one part, one.
    #[test]
    fn a_call_is_divided_into_equal_sub_steps() {
        let span = 1e-3;
        assert_eq!(equal_part(span, 3e-4), span / 4.0);
        assert_eq!(equal_part(span, 0.998e-3), span / 2.0);
        assert_eq!(equal_part(span, 0.9995e-3), span);
        assert_eq!(equal_part(span, 2e-3), span);
        assert_eq!(equal_part(0.7 * span, 3.5e-4), 0.7 * span / 2.0);
    }

    /// Along a call's sub-steps, with a rejection and a Jacobian's start
    /// between them, the transient's decay by products is e^{λ·(t + c_i·h)}
    /// at every stage, to the rounding of the products (measured: at most
    /// 2 ulps).
    #[test]
    fn the_decay_by_products_is_the_exponential_at_each_stage() {
        let jac = SMatrix::<f64, 2, 2>::new(-2e4, 5.0, 2.0, -1.0);
        let transient = Transient::new(&jac, Kick { state: 0 }, &SVector::<f64, 2>::new(1.0, 0.0)).unwrap();
        let shifted = Shifted::new(&Decay(1.0), transient);
        let lambda = transient.lambda();
        let mut worst: f64 = 0.0;
        let mut check = |at: Stage| {
            let exact = libm::exp(lambda * (at.t + C[at.i] * at.h));
            worst = worst.max((shifted.decay(at) / exact - 1.0).abs() / f64::EPSILON);
        };
        let (mut t, h) = (0.0, 1.25e-4);
        for (k, size) in [h, h, 0.5 * h, 0.5 * h, h].into_iter().enumerate() {
            if k == 2 {
                // A rejected try at the full size, then the Jacobian anew there.
                (1..4).for_each(|i| check(Stage { t, h, i }));
                check(Stage::start(t));
            }
            (1..4).for_each(|i| check(Stage { t, h: size, i }));
            t += size;
        }
        check(Stage::start(t));
        assert!(worst <= 4.0, "{worst} ulps");
    }
}
