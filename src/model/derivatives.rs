//! Input derivatives, output derivatives and directional derivatives, for
//! any absorber, by stepping clones of the adapter (the models stay pure
//! "step with held inputs" code).

use super::adapter::LastStep;
use super::{Absorber, Adapter, Silent, System, SystemAdapter};

/// Largest |dv/dt| accepted as an input derivative [m/s²] (10⁵ g: far
/// beyond crash pulses, so only nonsense is refused).
pub const A_MAX: f64 = 1e6;

/// Step size assumed before the first step [s] (the default experiment's).
const H_DEFAULT: f64 = 1e-3;

/// Size of an input perturbation for the directional derivative, relative
/// to max(|u|, 1 SI unit). The step map is smooth only down to the solver's
/// error control (rtol 1e-6 of the outputs), so the perturbation must be
/// well above that: 1e-4 gives ~1e-5 relative noise and, for the
/// near-linear absorbers, a truncation error far below it.
const PERTURB: f64 = 1e-4;

/// Value reference of `v` (the first row of [`super::Io`]).
const V_REF: u32 = model_description::value_reference(0);

/// The value references handed to these functions are the caller's to
/// check: Real inputs for `knowns` and input derivatives, Real outputs for
/// `unknowns` and output derivatives.
impl<A: Absorber> Adapter<A> {
    /// Only dv/dt is used; R_load is a command held over each step.
    /// Ok(true) if used, Ok(false) if accepted but ignored.
    pub fn input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<bool, String> {
        if order < 1 {
            return Err(format!("derivative order {order} must be >= 1"));
        }
        if !value.is_finite() {
            return Err(format!("derivative value {value} is not finite"));
        }
        if vr != V_REF || order != 1 {
            return Ok(false);
        }
        if value.abs() > A_MAX {
            return Err(format!("dv/dt = {value} m/s2 is beyond +/-{A_MAX} m/s2"));
        }
        self.dv = Some(value);
        Ok(true)
    }

    /// The last step, or the present state before any step.
    fn last_step(&self) -> LastStep {
        self.last.unwrap_or(LastStep::of(&self.io, H_DEFAULT, self.io.a))
    }

    /// The output trend: three probe steps of the last step size on a
    /// clone, continuing the velocity with the acceleration of the last
    /// step (the master's dv/dt, or the backward-difference estimate) and
    /// its rate over the last two steps (so the inertial force's rate
    /// m·da/dt is part of the trend): with a the acceleration at the start
    /// of the last step, probe j = 1, 2, 3 ramps at a + jerk·(j + ½)·h, its
    /// mid-interval value, which keeps v(t) exact for constant jerk. Then the derivative at the
    /// present point of the parabola through the three results,
    /// (−5/2·y₁ + 4·y₂ − 3/2·y₃)/h. The probes share the ramp scheme's
    /// discretisation, so their differences carry the trend and not the
    /// scheme's lag; the error is O(h²·y‴) plus the jerk estimate's O(h).
    pub fn output_slopes(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Result<(), String> {
        ready(self.ready)?;
        for &order in orders.iter().take(vrs.len()) {
            if order != 1 {
                return Err(format!("derivative order {order} is not available (maxOutputDerivativeOrder=\"1\")"));
            }
        }
        let last = self.last_step();
        let mut probe = self.clone();
        probe.io = last.io(&self.io);
        let mut y = [vec![0.0; vrs.len()], vec![0.0; vrs.len()], vec![0.0; vrs.len()]];
        for (j, yj) in y.iter_mut().enumerate() {
            let a = last.a + last.jerk() * (j as f64 + 1.5) * last.h;
            probe.dv = Some(a.clamp(-A_MAX, A_MAX));
            probe.do_step(last.h, &mut Silent).map_err(|e| format!("probe step failed: {}", e.reason))?;
            for (slot, &vr) in yj.iter_mut().zip(vrs) {
                *slot = probe.get_real(vr).ok_or_else(|| format!("value reference {vr} is not a Real"))?;
            }
        }
        for (k, slot) in out.iter_mut().enumerate().take(vrs.len()) {
            *slot = (-2.5 * y[0][k] + 4.0 * y[1][k] - 1.5 * y[2][k]) / last.h;
        }
        finite(out)
    }

    /// See [`step_jacobian`].
    pub fn step_jacobian(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64))], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        step_jacobian(self, unknowns, knowns, dv, out)
    }
}

impl<A: Absorber> Trial for Adapter<A> {
    fn check_ready(&self) -> Result<(), String> {
        ready(self.ready)
    }

    /// The adapter's own step: same acceleration estimate, same ramp if
    /// one is pending.
    fn trial_step(&mut self, vr: u32, u: f64) -> Result<(), String> {
        self.set_real(vr, u);
        let h = self.last_step().h;
        self.do_step(h, &mut Silent).map_err(|e| format!("trial step failed: {}", e.reason))
    }

    fn real(&self, vr: u32) -> Option<f64> {
        self.get_real(vr)
    }
}

impl<S: System> Trial for SystemAdapter<S> {
    fn check_ready(&self) -> Result<(), String> {
        ready(self.ready)
    }

    fn trial_step(&mut self, vr: u32, u: f64) -> Result<(), String> {
        self.set_real(vr, u);
        self.do_step(self.last_h.unwrap_or(H_DEFAULT), &mut Silent).map_err(|e| format!("trial step failed: {}", e.reason))
    }

    fn real(&self, vr: u32) -> Option<f64> {
        self.get_real(vr)
    }
}

impl<S: System> SystemAdapter<S> {
    /// See [`step_jacobian`].
    pub fn step_jacobian(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64))], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        step_jacobian(self, unknowns, knowns, dv, out)
    }
}

/// What the directional derivative needs of an adapter: trial steps of
/// the last step size, on clones, from the present state.
trait Trial: Clone {
    fn check_ready(&self) -> Result<(), String>;
    /// Set Real input `vr` to `u`, then step.
    fn trial_step(&mut self, vr: u32, u: f64) -> Result<(), String>;
    fn real(&self, vr: u32) -> Option<f64>;
}

/// The outputs `unknowns` after a trial step with input `vr` set to `u`.
fn outputs_after_step<T: Trial>(model: &T, vr: u32, u: f64, unknowns: &[u32]) -> Result<Vec<f64>, String> {
    let mut c = model.clone();
    c.trial_step(vr, u)?;
    unknowns.iter().map(|&u| c.real(u).ok_or_else(|| format!("value reference {u} is not a Real"))).collect()
}

/// J·dv, J the step map's Jacobian of the Real outputs `unknowns` to the
/// Real inputs `knowns`: central differences of the step map, one input at
/// a time (one-sided second order where the input's range ends),
/// perturbation [`PERTURB`]·max(|u|, 1). The trial steps start from the
/// same state and solver sub-step as the real next step would. Each known
/// comes with its declared [min, max].
fn step_jacobian<T: Trial>(model: &T, unknowns: &[u32], knowns: &[(u32, (f64, f64))], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
    model.check_ready()?;
    if let Some(bad) = dv.iter().find(|x| !x.is_finite()) {
        return Err(format!("dvKnown {bad} is not finite"));
    }
    out.iter_mut().for_each(|x| *x = 0.0);
    for (&(vr, bounds), &d) in knowns.iter().zip(dv).filter(|(_, &d)| d != 0.0) {
        let column = jacobian_column(model, vr, bounds, unknowns)?;
        out.iter_mut().zip(column).for_each(|(o, j)| *o += j * d);
    }
    finite(out)
}

fn jacobian_column<T: Trial>(model: &T, vr: u32, (min, max): (f64, f64), unknowns: &[u32]) -> Result<Vec<f64>, String> {
    let u = model.real(vr).ok_or_else(|| format!("value reference {vr} is not a Real"))?;
    let h = PERTURB * u.abs().max(1.0);
    let y = |x: f64| outputs_after_step(model, vr, x, unknowns);
    if u - h >= min && u + h <= max {
        let (lo, hi) = (y(u - h)?, y(u + h)?);
        return Ok(lo.iter().zip(&hi).map(|(lo, hi)| (hi - lo) / (2.0 * h)).collect());
    }
    let d = if u + 2.0 * h <= max { h } else { -h };
    let (a, b, c) = (y(u)?, y(u + d)?, y(u + 2.0 * d)?);
    Ok(a.iter().zip(&b).zip(&c).map(|((a, b), c)| (-3.0 * a + 4.0 * b - c) / (2.0 * d)).collect())
}

/// Derivatives step clones of the model: only a validly initialised one.
fn ready(ready: bool) -> Result<(), String> {
    if ready {
        Ok(())
    } else {
        Err("the model has not been initialised successfully (fmi2ExitInitializationMode failed or was not called)".into())
    }
}

/// Results overflow only for absurd arguments (dvKnown ~ 1e300): refuse them.
fn finite(out: &[f64]) -> Result<(), String> {
    match out.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(format!("the result {x} is not finite (arguments out of range)")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::V_REF;
    use crate::absorber::rack_pinion::RackPinion;
    use crate::model::Adapter;

    #[test]
    fn the_velocity_is_where_the_derivatives_look_for_it() {
        assert_eq!(Adapter::<RackPinion>::variables()[model_description::index_of(V_REF).unwrap()].name, "v");
    }
}
