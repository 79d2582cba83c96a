//! Generic adapter: value-reference dispatch, start values, the acceleration
//! estimate, and the bookkeeping every model shares.

use model_description::{Kind, Variable};

use super::common::V_MAX;
use super::dispatch::{self, settable, Dispatch, RealAccess, Slot};
use super::{Absorber, Access, Io, Notify, StepFailure, Var, COMMON};

/// Why a get or set was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum VarError {
    Unknown(u32),
    WrongType { name: &'static str, expected: &'static str },
    NotSettable(&'static str),
    /// Settable, but not in the instance's present state.
    NotSettableNow(&'static Variable),
    OutOfRange { name: &'static str, value: f64, min: f64, max: f64 },
    NotFinite { name: &'static str, value: f64 },
}

impl std::fmt::Display for VarError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VarError::Unknown(vr) => write!(f, "unknown value reference {vr}"),
            VarError::WrongType { name, expected } => write!(f, "variable '{name}' is not of type {expected}"),
            VarError::NotSettable(name) => write!(f, "variable '{name}' cannot be set"),
            VarError::NotSettableNow(v) => write!(f, "variable '{}' ({:?}, {:?}) cannot be set", v.name, v.causality, v.variability),
            VarError::OutOfRange { name, value, min, max } => {
                write!(f, "{name} = {value} is outside its declared range [{min}, {max}]")
            }
            VarError::NotFinite { name, value } => write!(f, "{name} = {value} is not a finite number"),
        }
    }
}

/// The object-safe face of a model, as the FMI layer sees it (`Any`: the
/// FMI layer checks a model's type where it compiles calls for that type).
pub trait DynModel: Send + std::any::Any {
    fn variable(&self, vr: u32) -> Option<&'static Variable>;
    fn get_real(&self, vr: u32) -> Result<f64, VarError>;
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), VarError>;
    /// The host's fmi2GetReal: every value finite, or the first refusal.
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), VarError>;
    /// The host's fmi2SetReal, before initialisation ends (`running ==
    /// false`) or between steps; values before a refused one are set.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64], running: bool) -> Result<(), VarError>;
    fn get_boolean(&self, vr: u32) -> Result<bool, VarError>;
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), VarError>;
    fn get_integer(&self, vr: u32) -> Result<i32, VarError>;
    fn get_string(&self, vr: u32) -> Result<&'static str, VarError>;
    /// Back to the start values.
    fn reset(&mut self);
    fn initialize(&mut self) -> Result<(), String>;
    fn do_step(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure>;
    /// A deep copy (the FMU state of `fmi2GetFMUstate`).
    fn clone_box(&self) -> Box<dyn DynModel>;
    /// Append the complete model state in a pointer-free byte form.
    fn save(&self, out: &mut Vec<u8>);
    /// A model of the same type from bytes that [`DynModel::save`] wrote;
    /// the bytes must be used up exactly.
    fn load(&self, bytes: &[u8]) -> Result<Box<dyn DynModel>, String>;
    /// `fmi2SetRealInputDerivatives` for one input: Ok(true) if used,
    /// Ok(false) if accepted but ignored (the caller warns).
    fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<bool, String>;
    /// First time derivatives of Real outputs at the current communication point.
    fn output_derivatives(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Result<(), String>;
    /// `Δunknowns = J·Δknowns` with J the derivative of the outputs after the
    /// next step with respect to the inputs held over it.
    fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], dv: &[f64], out: &mut [f64]) -> Result<(), String>;
    /// The first Real that is NaN or infinite, if any.
    fn non_finite(&self) -> Option<(&'static str, f64)>;
}

/// Counters and names the adapter adds to every model (value references
/// after the model's own).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Extra {
    /// Communication steps completed since initialisation.
    pub steps: i32,
    /// The model identifier (restored from the type, never serialized).
    #[serde(skip)]
    pub identifier: &'static str,
}

/// The adapter's own variables.
pub static EXTRA: [Var<Extra>; 2] = [
    Var::integer(Variable::integer("steps", "Communication steps completed since initialisation").output(), |e| e.steps),
    Var::string(Variable::string("model_identifier", "FMI model identifier of this absorber type").calculated(), |e| e.identifier),
];

/// The last completed step, for output derivatives and directional
/// derivatives. Only the inputs are kept: between steps nothing else of
/// [`Io`] changes, and copying all of it costs a host on every step.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct LastStep {
    /// Inputs over the step: v [m/s], R_load [Ω], R_load_compression [Ω].
    pub inputs: [f64; 3],
    /// Acceleration over the step [m/s²].
    pub a: f64,
    /// Step size [s].
    pub h: f64,
    /// Acceleration over the step before [m/s²] (`a` itself after the first).
    pub a_before: f64,
}

impl LastStep {
    pub fn of(io: &Io, h: f64, a_before: f64) -> Self {
        LastStep { inputs: [io.v, io.r_load, io.r_load_compression], a: io.a, h, a_before }
    }

    /// Rate of the acceleration over the last two steps [m/s³] (0 after the
    /// first), worked out when asked rather than on every step.
    pub fn jerk(&self) -> f64 {
        (self.a - self.a_before) / self.h
    }

    /// `now` (the outputs at the end of the step) with the step's inputs.
    pub fn io(&self, now: &Io) -> Io {
        let [v, r_load, r_load_compression] = self.inputs;
        Io { v, r_load, r_load_compression, ..*now }
    }
}

/// An absorber with its common inputs/outputs.
#[derive(Clone, Default, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct Fmu<A: Absorber> {
    pub io: Io,
    pub model: A,
    pub extra: Extra,
    /// Velocity and length of the previous step, for the acceleration estimate.
    previous: Option<(f64, f64)>,
    /// dv/dt from `fmi2SetRealInputDerivatives` for the next step [m/s²].
    pub(super) dv: Option<f64>,
    pub(super) last: Option<LastStep>,
    /// The last initialisation succeeded: the parameters are valid.
    pub(super) ready: bool,
    #[serde(skip)]
    dispatch: Dispatch<A>,
}

/// Borrow of one table row with the struct it applies to, for the
/// non-Real variables (Reals go through [`Dispatch`]; the common ones are
/// all Real).
enum Row<A: 'static> {
    Common,
    Model(&'static Var<A>),
    Extra(&'static Var<Extra>),
}

impl<A: Absorber> Fmu<A> {
    /// A model at its start values (those of the variable table: one source).
    pub fn new() -> Self {
        let mut fmu = Fmu::<A> { extra: Extra { steps: 0, identifier: A::IDENTIFIER }, ..Fmu::default() };
        fmu.apply_start_values();
        fmu
    }

    /// All variables in value-reference order.
    pub fn variables() -> Vec<Variable> {
        let common = COMMON.iter().map(|v| v.meta);
        common.chain(A::VARIABLES.iter().map(|v| v.meta)).chain(EXTRA.iter().map(|v| v.meta)).collect()
    }

    fn row(vr: u32) -> Option<Row<A>> {
        let vr = vr as usize;
        let n = COMMON.len() + A::VARIABLES.len();
        if vr < COMMON.len() {
            Some(Row::Common)
        } else if vr < n {
            Some(Row::Model(&A::VARIABLES[vr - COMMON.len()]))
        } else {
            EXTRA.get(vr - n).map(Row::Extra)
        }
    }

    pub(super) fn n_variables() -> u32 {
        (COMMON.len() + A::VARIABLES.len() + EXTRA.len()) as u32
    }

    /// Whether every Real is finite after a step, by a fast test: only what
    /// a step changes, summed (false sends to [`Self::non_finite_step`]).
    #[inline(always)]
    fn step_is_finite(&self) -> bool {
        let computed: f64 = self.dispatch.computed.iter().map(|get| get(&self.model)).sum();
        self.io.step_outputs_sum_is_finite() && computed.is_finite()
    }

    /// The step's failure if a Real is NaN or infinite after it; a sum can
    /// also overflow with every term finite, and then the step stands.
    #[cold]
    #[inline(never)]
    fn non_finite_step(&self) -> Result<(), StepFailure> {
        match self.first_non_finite() {
            Some((name, x)) => Err(StepFailure { done: 0.0, reason: format!("the model produced {name} = {x}") }),
            None => Ok(()),
        }
    }

    /// The first Real that is NaN or infinite: no such value may reach the host.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        (0..Self::n_variables())
            .filter_map(|vr| self.get_real(vr).ok().map(|x| (vr, x)))
            .find(|(_, x)| !x.is_finite())
            .map(|(vr, x)| (self.variable(vr).expect("in range").name, x))
    }

    fn apply_start_values(&mut self) {
        for vr in 0..Self::n_variables() {
            let slot = self.dispatch.slots[vr as usize];
            match slot.meta.kind {
                Kind::Real { start: Some(x), .. } => {
                    if let Some(access) = slot.real {
                        self.write_real(access, x);
                    }
                }
                Kind::Boolean { start: Some(b) } => self.write_boolean(vr, b),
                _ => {}
            }
        }
    }

    /// Write through the setter if the variable has one (start values of
    /// outputs are not written: outputs are computed); false if it has none.
    #[inline(always)]
    fn write_real(&mut self, access: RealAccess<A>, x: f64) -> bool {
        access.write(&mut self.io, &mut self.model, x)
    }

    fn write_boolean(&mut self, vr: u32, b: bool) {
        if let Some(Row::Model(Var { access: Access::Boolean { set: Some(set), .. }, .. }))  = Self::row(vr) {
            set(&mut self.model, b)
        }
    }
}

/// Settable in some state, or why not.
fn writable(meta: &'static Variable) -> Result<(), VarError> {
    if dispatch::writable(meta) {
        Ok(())
    } else {
        Err(VarError::NotSettable(meta.name))
    }
}

impl<A: Absorber> DynModel for Fmu<A> {
    fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.dispatch.slots.get(vr as usize).map(|slot| slot.meta)
    }

    fn get_real(&self, vr: u32) -> Result<f64, VarError> {
        match self.dispatch.slots.get(vr as usize) {
            Some(slot) => match slot.real {
                Some(access) => Ok(access.read(&self.io, &self.model)),
                None => Err(VarError::WrongType { name: slot.meta.name, expected: "Real" }),
            },
            None => Err(VarError::Unknown(vr)),
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), VarError> {
        self.set_reals(&[vr], &[value], false)
    }

    #[inline]
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), VarError> {
        // Plain fields here; from the first other value (or a non-finite
        // one) on, the general path, out of line: the loop makes no call.
        for k in 0..vrs.len().min(out.len()) {
            match self.dispatch.slots.get(vrs[k] as usize).and_then(|s| s.place).map(|place| place.read(self)) {
                Some(x) if x.is_finite() => out[k] = x,
                _ => return self.get_reals_slowly(&vrs[k..], &mut out[k..]),
            }
        }
        Ok(())
    }

    #[inline]
    fn set_reals(&mut self, vrs: &[u32], values: &[f64], running: bool) -> Result<(), VarError> {
        for k in 0..vrs.len().min(values.len()) {
            let (vr, x) = (vrs[k], values[k]);
            match self.dispatch.slots.get(vr as usize).copied() {
                Some(slot @ Slot { place: Some(place), .. }) if slot.admits(x, running) => place.write(self, x),
                _ => return self.set_reals_slowly(&vrs[k..], &values[k..], running),
            }
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, VarError> {
        match Self::row(vr) {
            Some(Row::Model(Var { access: Access::Boolean { get, .. }, .. }))  => Ok(get(&self.model)),
            Some(_) => Err(VarError::WrongType { name: self.variable(vr).unwrap().name, expected: "Boolean" }),
            None => Err(VarError::Unknown(vr)),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), VarError> {
        let meta = self.variable(vr).ok_or(VarError::Unknown(vr))?;
        if !matches!(meta.kind, Kind::Boolean { .. }) {
            return Err(VarError::WrongType { name: meta.name, expected: "Boolean" });
        }
        writable(meta)?;
        self.write_boolean(vr, value);
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, VarError> {
        match Self::row(vr) {
            Some(Row::Extra(Var { access: Access::Integer { get }, .. })) => Ok(get(&self.extra)),
            Some(Row::Model(Var { access: Access::Integer { get }, .. })) => Ok(get(&self.model)),
            Some(_) => Err(VarError::WrongType { name: self.variable(vr).unwrap().name, expected: "Integer" }),
            None => Err(VarError::Unknown(vr)),
        }
    }

    fn get_string(&self, vr: u32) -> Result<&'static str, VarError> {
        match Self::row(vr) {
            Some(Row::Extra(Var { access: Access::String { get }, .. })) => Ok(get(&self.extra)),
            Some(Row::Model(Var { access: Access::String { get }, .. })) => Ok(get(&self.model)),
            Some(_) => Err(VarError::WrongType { name: self.variable(vr).unwrap().name, expected: "String" }),
            None => Err(VarError::Unknown(vr)),
        }
    }

    fn reset(&mut self) {
        *self = Self::new();
    }

    fn initialize(&mut self) -> Result<(), String> {
        let io = self.io;
        self.io = Io { v: io.v, r_load: io.r_load, r_load_compression: io.r_load_compression, ..Io::default() };
        (self.previous, self.last, self.extra.steps, self.ready) = (None, None, 0, false);
        self.model.initialize(&mut self.io)?;
        self.io.p_mech = self.io.f * self.io.v;
        if let Some((name, x)) = self.first_non_finite() {
            return Err(format!("{name} = {x} at initialisation: the parameters are out of the model's range"));
        }
        self.ready = true;
        Ok(())
    }

    #[inline(always)]
    fn do_step(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        let (v0, x0) = (self.io.v, self.io.x);
        let slope = self.dv.take();
        let result = match slope {
            None => self.step_held(h, notify),
            Some(s) => self.step_ramp(h, s, notify),
        };
        self.previous = Some((v0, h));
        let s = slope.unwrap_or(0.0);
        if let Err(failure) = result {
            return Err(self.stopped_early(x0, v0, s, failure));
        }
        self.advance(x0, v0, s, h);
        if !self.step_is_finite() {
            self.non_finite_step()?;
        }
        self.extra.steps = self.extra.steps.saturating_add(1);
        let a_before = self.last.map_or(self.io.a, |l| l.a);
        self.last = Some(LastStep::of(&self.io, h, a_before));
        Ok(())
    }

    fn clone_box(&self) -> Box<dyn DynModel> {
        Box::new(self.clone())
    }

    fn save(&self, out: &mut Vec<u8>) {
        let bytes = postcard::to_extend(self, std::mem::take(out)).expect("serializing to a Vec cannot fail");
        *out = bytes;
    }

    fn load(&self, bytes: &[u8]) -> Result<Box<dyn DynModel>, String> {
        let (mut fmu, rest) = postcard::take_from_bytes::<Self>(bytes).map_err(|e| format!("model state does not decode: {e}"))?;
        if !rest.is_empty() {
            return Err(format!("{} bytes left over after the model state", rest.len()));
        }
        fmu.extra.identifier = A::IDENTIFIER;
        Ok(Box::new(fmu))
    }

    fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<bool, String> {
        self.input_derivative(vr, order, value)
    }

    fn output_derivatives(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Result<(), String> {
        self.output_slopes(vrs, orders, out)
    }

    fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], dv: &[f64], out: &mut [f64]) -> Result<(), String> {
        self.step_jacobian(unknowns, knowns, dv, out)
    }

    fn non_finite(&self) -> Option<(&'static str, f64)> {
        self.first_non_finite()
    }
}

impl<A: Absorber> Fmu<A> {
    /// [`DynModel::get_reals`] through the accessors, with the refusals.
    #[cold]
    #[inline(never)]
    fn get_reals_slowly(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), VarError> {
        for (&vr, out) in vrs.iter().zip(out) {
            let x = self.get_real(vr)?;
            if !x.is_finite() {
                return Err(VarError::NotFinite { name: self.dispatch.slots[vr as usize].meta.name, value: x });
            }
            *out = x;
        }
        Ok(())
    }

    /// [`DynModel::set_reals`] through the accessors, with the refusals.
    #[cold]
    #[inline(never)]
    fn set_reals_slowly(&mut self, vrs: &[u32], values: &[f64], running: bool) -> Result<(), VarError> {
        for (&vr, &x) in vrs.iter().zip(values) {
            let access = self.dispatch.slots.get(vr as usize).filter(|s| s.admits(x, running)).and_then(|s| s.real);
            if !access.is_some_and(|access| self.write_real(access, x)) {
                return Err(self.refusal(vr, x, running));
            }
        }
        Ok(())
    }

    /// Why [`DynModel::set_reals`] refused `x` for `vr` (the slow path).
    #[cold]
    fn refusal(&self, vr: u32, x: f64, running: bool) -> VarError {
        let Some(meta) = self.variable(vr) else { return VarError::Unknown(vr) };
        if !matches!(meta.kind, Kind::Real { .. }) {
            return VarError::WrongType { name: meta.name, expected: "Real" };
        }
        if let Err(e) = writable(meta) {
            return e;
        }
        if !settable(meta, running) {
            return VarError::NotSettableNow(meta);
        }
        if !x.is_finite() {
            return VarError::NotFinite { name: meta.name, value: x };
        }
        let (min, max) = meta.bounds();
        VarError::OutOfRange { name: meta.name, value: x, min, max }
    }

    /// Piston position and mechanical power after `done` seconds of a step
    /// that started at `x0` with velocity `v0` and slope `s`.
    #[inline(always)]
    fn advance(&mut self, x0: f64, v0: f64, s: f64, done: f64) {
        self.io.x = x0 + v0 * done + 0.5 * s * done * done;
        self.io.p_mech = self.io.f * self.io.v;
    }

    /// A step the model could do only partly: the state is that at `failure.done`.
    #[cold]
    #[inline(never)]
    fn stopped_early(&mut self, x0: f64, v0: f64, s: f64, failure: StepFailure) -> StepFailure {
        self.advance(x0, v0, s, failure.done);
        failure
    }

    /// Velocity held over the step: the inertial force needs the piston
    /// acceleration, and the backward difference of successive inputs is
    /// the estimate that uses no future information.
    fn step_held(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        self.io.a = match self.previous {
            Some((v_prev, h_prev)) => (self.io.v - v_prev) / h_prev,
            None => 0.0,
        };
        self.model.step(h, &mut self.io, notify)
    }

    /// Velocity ramping at the master's dv/dt `s` (fmi2SetRealInputDerivatives).
    /// The model holds its inputs over a call, so the step runs in two
    /// pieces: (1 − ε)·h at the piece's mean velocity (exact displacement
    /// and second-order state for a linear ramp), then ε·h at the end
    /// velocity, so that the outputs at the end are evaluated at v(t + h).
    fn step_ramp(&mut self, h: f64, s: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        const TAIL: f64 = 1e-3;
        let v0 = self.io.v;
        let v_end = v0 + s * h;
        if v_end.is_nan() || v_end.abs() > V_MAX {
            return Err(StepFailure { done: 0.0, reason: format!("v extrapolated with dv/dt = {s} m/s2 reaches {v_end} m/s, beyond +/-{V_MAX} m/s") });
        }
        let h1 = h * (1.0 - TAIL);
        self.io.a = s;
        self.io.v = v0 + 0.5 * s * h1;
        self.model.step(h1, &mut self.io, notify)?;
        self.io.x += self.io.v * h1; // the second piece starts where the first ended
        self.io.v = v_end;
        self.model.step(h - h1, &mut self.io, notify).map_err(|e| StepFailure { done: h1 + e.done, ..e })
    }
}
