//! ROS2: the two-stage, second-order, L-stable Rosenbrock method of Verwer,
//! Spee, Blom & Hundsdorfer (SIAM J. Sci. Comput. 20, 1999), with the
//! linearly implicit Euler solution embedded for the error estimate.
//!
//! Linearly implicit: one LU of `I − γhJ` per sub-step and no Newton
//! iteration, so the cost per sub-step is fixed and small. All matrices are
//! stack-allocated (`nalgebra` static sizes): no heap use in the step path.

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// γ = 1 + 1/√2 makes ROS2 L-stable.
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// An autonomous ODE `y' = f(y)` with `N` states (inputs are held constant
/// over a communication step; a model that needs time adds it as a state).
pub trait OdeSystem<const N: usize> {
    fn rhs(&self, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// Jacobian ∂f/∂y. The default uses forward differences; models with a
    /// cheap exact Jacobian override it.
    fn jacobian(&self, y: &SVector<f64, N>, f0: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let mut jac = SMatrix::<f64, N, N>::zeros();
        let mut yp = *y;
        for j in 0..N {
            let delta = 1e-7 * y[j].abs().max(1e-5);
            yp[j] = y[j] + delta;
            jac.set_column(j, &((self.rhs(&yp) - f0) / delta));
            yp[j] = y[j];
        }
        jac
    }
}

/// Error-control settings and the sub-step carried from one call to the next.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Control {
    /// Relative tolerance.
    pub rtol: f64,
    /// Sub-step [s] that last passed the error test (0: none yet).
    pub h_sub: f64,
    /// Upper bound on sub-steps per call before the step is given up.
    pub max_substeps: u32,
    /// Factor on every absolute tolerance (1; a reference run tightens it
    /// with `rtol`, see [`Control::reference`]).
    pub atol_factor: f64,
}

impl Control {
    /// The settings of a reference run at relative tolerance `rtol`: the
    /// absolute tolerances shrink by the same factor as the relative one.
    pub fn reference(rtol: f64) -> Control {
        let default = Control::default();
        Control { rtol, atol_factor: rtol / default.rtol, ..default }
    }
}

impl Default for Control {
    fn default() -> Self {
        Control { rtol: 1e-6, h_sub: 0.0, max_substeps: 200_000, atol_factor: 1.0 }
    }
}

/// Integration stopped early; the state is valid up to `done` [s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveError {
    pub done: f64,
    pub cause: &'static str,
}

/// Integrate `y` over `span` [s]. `atol` gives each state's absolute
/// tolerance (its scale). On error `y` holds the last accepted state.
pub fn integrate<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    y: &mut SVector<f64, N>,
    span: f64,
    atol: &SVector<f64, N>,
    ctrl: &mut Control,
) -> Result<(), SolveError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let mut t = 0.0;
    let mut h = if ctrl.h_sub > 0.0 { ctrl.h_sub.min(span) } else { span };
    for _ in 0..ctrl.max_substeps {
        let remaining = span - t;
        if remaining <= span * 1e-12 {
            return Ok(());
        }
        // Stretch the last sub-step instead of leaving a sliver.
        let h_try = if h >= remaining * 0.999 { remaining } else { h };
        match ros2_step(sys, y, h_try, &(atol * ctrl.atol_factor), ctrl.rtol) {
            Some((y_new, err)) if err <= 1.0 => {
                *y = y_new;
                t += h_try;
                if h_try < remaining {
                    ctrl.h_sub = h_try;
                }
                h = h_try * growth(err);
            }
            Some((_, err)) => h = h_try * growth(err).min(0.9),
            None => h = h_try * 0.25,
        }
        if h < span * 1e-12 || h < 1e-15 {
            return Err(SolveError { done: t, cause: "sub-step size underflow" });
        }
    }
    Err(SolveError { done: t, cause: "too many sub-steps" })
}

/// Step-size factor from the scaled error (order 2: exponent 1/2).
fn growth(err: f64) -> f64 {
    if err <= 1e-10 {
        5.0
    } else {
        (0.9 / err.sqrt()).clamp(0.2, 5.0)
    }
}

/// One ROS2 step: the new state and its scaled error norm (max norm), or
/// `None` if the step produced a non-finite value or a singular matrix.
fn ros2_step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    y: &SVector<f64, N>,
    h: f64,
    atol: &SVector<f64, N>,
    rtol: f64,
) -> Option<(SVector<f64, N>, f64)>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let f0 = sys.rhs(y);
    let jac = sys.jacobian(y, &f0);
    let lu = (SMatrix::<f64, N, N>::identity() - jac * (GAMMA * h)).lu();
    let k1 = lu.solve(&f0)?;
    let k2 = lu.solve(&(sys.rhs(&(y + k1 * h)) - k1 * 2.0))?;
    let y_new = y + k1 * (1.5 * h) + k2 * (0.5 * h);
    // ROS2 minus the embedded linearly implicit Euler solution y + h·k1.
    let err_vec = (k1 + k2) * (0.5 * h);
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
    impl OdeSystem<1> for Decay {
        fn rhs(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
            SVector::<f64, 1>::new(-self.0 * y[0])
        }
    }

    #[test]
    fn matches_exponential_decay() {
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut c = Control::default();
        integrate(&Decay(3.0), &mut y, 1.0, &SVector::<f64, 1>::new(1e-9), &mut c).unwrap();
        assert!((y[0] - libm::exp(-3.0)).abs() < 1e-6, "{}", y[0]);
    }

    #[test]
    fn stable_when_very_stiff() {
        // h·λ = 1e6: an explicit scheme would explode; L-stability damps it.
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut c = Control::default();
        integrate(&Decay(1e9), &mut y, 1e-3, &SVector::<f64, 1>::new(1e-9), &mut c).unwrap();
        assert!(y[0].abs() < 1e-9);
    }
}
