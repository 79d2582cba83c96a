//! Input derivatives, output derivatives and directional derivatives, for
//! any model: in Co-Simulation by stepping clones of the adapter (the
//! models stay pure "step with held inputs" code), in Model Exchange by
//! evaluating clones of the equations.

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

/// Size of an input or state perturbation for the Jacobian of the
/// equations (Model Exchange), relative to max(|u|, its nominal): the
/// equations are smooth to rounding, so central differences with 1e-6 err
/// by ~1e-10 relative from rounding and far less from truncation.
const PARTIAL: f64 = 1e-6;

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

    /// See [`partial`].
    pub fn partial(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64), f64)], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        partial(self, unknowns, knowns, dv, out)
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

    fn now(&mut self, vr: u32, u: f64) {
        self.set_real(vr, u);
        self.refresh();
    }
}

impl<S: System> Trial for SystemAdapter<S> {
    fn check_ready(&self) -> Result<(), String> {
        ready(self.ready)
    }

    fn trial_step(&mut self, vr: u32, u: f64) -> Result<(), String> {
        self.set_real(vr, u);
        self.do_step(self.time, self.last_h.unwrap_or(H_DEFAULT), &mut Silent).map_err(|e| format!("trial step failed: {}", e.reason))
    }

    fn real(&self, vr: u32) -> Option<f64> {
        self.get_real(vr)
    }

    fn now(&mut self, vr: u32, u: f64) {
        self.set_real(vr, u);
        self.refresh();
    }
}

impl<S: System> SystemAdapter<S> {
    /// See [`step_jacobian`].
    pub fn step_jacobian(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64))], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        step_jacobian(self, unknowns, knowns, dv, out)
    }

    /// See [`partial`].
    pub fn partial(&self, unknowns: &[u32], knowns: &[(u32, (f64, f64), f64)], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        partial(self, unknowns, knowns, dv, out)
    }
}

/// What the directional derivatives need of an adapter: trial steps of
/// the last step size, or evaluations of the equations now, on clones.
trait Trial: Clone {
    fn check_ready(&self) -> Result<(), String>;
    /// Set Real input `vr` to `u`, then step.
    fn trial_step(&mut self, vr: u32, u: f64) -> Result<(), String>;
    fn real(&self, vr: u32) -> Option<f64>;
    /// Set Real input or state `vr` to `u`, then work out the outputs now.
    fn now(&mut self, vr: u32, u: f64);
}

/// The unknowns of `model` after `change` on a clone.
fn unknowns_after<T: Trial>(model: &T, unknowns: &[u32], change: impl FnOnce(&mut T) -> Result<(), String>) -> Result<Vec<f64>, String> {
    let mut c = model.clone();
    change(&mut c)?;
    unknowns.iter().map(|&u| c.real(u).ok_or_else(|| format!("value reference {u} is not a Real"))).collect()
}

/// J·dv, J the step map's Jacobian of the Real outputs `unknowns` to the
/// Real inputs `knowns`: central differences of the step map, one input at
/// a time (one-sided second order where the input's range ends),
/// perturbation [`PERTURB`]·max(|u|, 1). The trial steps start from the
/// same state and solver sub-step as the real next step would. Each known
/// comes with its declared [min, max].
fn step_jacobian<T: Trial>(model: &T, unknowns: &[u32], knowns: &[(u32, (f64, f64))], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
    let knowns: Vec<(u32, (f64, f64), f64)> = knowns.iter().map(|&(vr, bounds)| (vr, bounds, 1.0)).collect();
    product(model, unknowns, &knowns, dv, out, PERTURB, |m, vr, x| unknowns_after(m, unknowns, |c| c.trial_step(vr, x)))
}

/// J·dv, J the Jacobian of the equations now (Model Exchange): of the Real
/// outputs and state derivatives `unknowns` to the Real inputs and states
/// `knowns` (each with its declared [min, max] and its scale, a state's
/// nominal), by central differences with perturbation
/// [`PARTIAL`]·max(|u|, scale).
fn partial<T: Trial>(model: &T, unknowns: &[u32], knowns: &[(u32, (f64, f64), f64)], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
    product(model, unknowns, knowns, dv, out, PARTIAL, |m, vr, x| {
        unknowns_after(m, unknowns, |c| {
            c.now(vr, x);
            Ok(())
        })
    })
}

/// Σ_j column_j·dv_j over the knowns with dv_j ≠ 0, each column by
/// differences of `y` (the unknowns with known `vr` at `x`), perturbation
/// `relative`·max(|u|, scale).
fn product<T: Trial>(
    model: &T,
    unknowns: &[u32],
    knowns: &[(u32, (f64, f64), f64)],
    dv: &[f64],
    out: &mut [f64],
    relative: f64,
    y: impl Fn(&T, u32, f64) -> Result<Vec<f64>, String>,
) -> Result<(), String> {
    model.check_ready()?;
    if let Some(bad) = dv.iter().find(|x| !x.is_finite()) {
        return Err(format!("dvKnown {bad} is not finite"));
    }
    out.iter_mut().take(unknowns.len()).for_each(|x| *x = 0.0);
    for (&(vr, bounds, scale), &d) in knowns.iter().zip(dv).filter(|(_, &d)| d != 0.0) {
        let u = model.real(vr).ok_or_else(|| format!("value reference {vr} is not a Real"))?;
        let column = difference(u, relative * u.abs().max(scale), bounds, |x| y(model, vr, x))?;
        out.iter_mut().zip(column).for_each(|(o, j)| *o += j * d);
    }
    finite(out)
}

/// The derivative of `y` at `u` by central differences of step `h`, or
/// one-sided second-order ones where the range [min, max] ends.
fn difference(u: f64, h: f64, (min, max): (f64, f64), y: impl Fn(f64) -> Result<Vec<f64>, String>) -> Result<Vec<f64>, String> {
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
