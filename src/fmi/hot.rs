//! The three calls a host makes on every communication step
//! (`fmi2SetReal`, `fmi2DoStep`, `fmi2GetReal`), compiled once per model
//! type: the export jumps to the function of its instance's model type, so
//! the guard, the checks and the model's dispatch share one frame instead
//! of passing a result through `dyn DynModel`.

use std::any::Any;

use super::exports::{slice, slice_mut};
use super::guard::run;
use super::instance::Instance;
use super::state::Func;
use super::types::{fmi2Real, fmi2Status, fmi2ValueReference};
use crate::model::DynModel;

type SetReal = unsafe fn(&mut Instance, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
type GetReal = unsafe fn(&mut Instance, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
type DoStep = unsafe fn(&mut Instance, f64, f64) -> fmi2Status;

/// The per-step calls of one model type `M`, and the test that a model
/// is an `M`. Made only by [`HotCalls::of`] (private fields), so the four
/// always name the same type.
pub struct HotCalls {
    pub(super) set_real: SetReal,
    pub(super) get_real: GetReal,
    pub(super) do_step: DoStep,
    pub(super) is_own: fn(&dyn DynModel) -> bool,
}

impl HotCalls {
    pub const fn of<M: DynModel>() -> Self {
        HotCalls { set_real: set_real::<M>, get_real: get_real::<M>, do_step: do_step::<M>, is_own: is_own::<M> }
    }
}

fn is_own<M: DynModel>(model: &dyn DynModel) -> bool {
    (model as &dyn Any).is::<M>()
}

// SAFETY (of the three): called only as `inst.entry.hot.*` (the exports),
// so `M` is the type of `inst`'s model; the pointers are the host's arguments.
unsafe fn set_real<M: DynModel>(inst: &mut Instance, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
    run(inst, Func::SetReal, |inst| inst.set_real::<M>(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)) as fmi2Status
}

unsafe fn get_real<M: DynModel>(inst: &mut Instance, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
    run(inst, Func::GetReal, |inst| inst.get_real::<M>(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)) as fmi2Status
}

unsafe fn do_step<M: DynModel>(inst: &mut Instance, t: f64, h: f64) -> fmi2Status {
    run(inst, Func::DoStep, |inst| inst.do_step::<M>(t, h)) as fmi2Status
}
