//! The generic adapter around one absorber: the common inputs and outputs,
//! the value-reference layout, start values, the acceleration estimate and
//! the bookkeeping every model shares. It knows nothing of FMI's rules
//! (which variable may be set when): the FMI layer applies those.

use model_description::{index_of, value_reference, Causality, Kind, Value, Variable};

use super::common::{E_ELEC_ROW, E_MECH_ROW, I_GEN_ROW, V_MAX, X_ROW};
use super::continuous::{append_derivatives_and_indicators, Layout, Row};
use super::{Absorber, Io, Notify, StepFailure, Variables};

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

/// The rows, in value-reference order: the common rows of [`Io`] (an
/// absorber's only), then the model's own, then the three of
/// [`common_tail`], counted here from its first (the third, the independent
/// variable time, is declared there with the others; the FMI layer's clock
/// answers it). Value reference = [`value_reference`] of the row's index.
pub(super) const STEPS: u32 = 0;
pub(super) const IDENTIFIER: u32 = 1;

/// The rows every FMU ends with: the step count, the model identifier
/// (described as `identifier`) and the independent variable.
pub(super) fn common_tail(rows: &mut Vec<Variable>, identifier: &'static str) {
    rows.push(Variable::integer("steps", "Communication steps completed since initialisation").output());
    rows.push(Variable::string("model_identifier", identifier).calculated());
    rows.push(Variable::real("time", "s", "Simulation time, the independent variable").independent());
}

/// The Real and Boolean start values of `rows` by value reference (outputs
/// have none: they are computed).
pub(super) fn start_values(rows: &[Variable]) -> impl Iterator<Item = (u32, Value)> + '_ {
    rows.iter().enumerate().filter_map(|(i, v)| Some((value_reference(i), v.typed_start()?)))
}

/// The name and value of the first Real of `reals` (value reference and
/// value) that is NaN or infinite, named from `rows`.
pub(super) fn first_non_finite(
    rows: impl FnOnce() -> Vec<Variable>,
    reals: impl Iterator<Item = (u32, f64)>,
) -> Option<(&'static str, f64)> {
    let (vr, x) = reals.into_iter().find(|(_, x)| !x.is_finite())?;
    Some((rows()[index_of(vr)?].name, x))
}

/// `get` of each of `vrs` into `out`, up to the first that is not a
/// finite Real: `Err` with its index (the caller decides what it is).
#[inline(always)]
pub(super) fn get_each(vrs: &[u32], out: &mut [f64], get: impl Fn(u32) -> Option<f64>) -> Result<(), usize> {
    for (k, (&vr, out)) in vrs.iter().zip(out.iter_mut()).enumerate() {
        match get(vr) {
            Some(x) if x.is_finite() => *out = x,
            _ => return Err(k),
        }
    }
    Ok(())
}

/// `set` of each of `values` through `vrs`, in order, each after `admit`
/// allows it: `Err` with the index of the first it refuses.
#[inline(always)]
pub(super) fn set_each(
    vrs: &[u32],
    values: &[f64],
    mut admit: impl FnMut(u32, f64) -> bool,
    mut set: impl FnMut(u32, f64),
) -> Result<(), usize> {
    for (k, (&vr, &x)) in vrs.iter().zip(values).enumerate() {
        if !admit(vr, x) {
            return Err(k);
        }
        set(vr, x);
    }
    Ok(())
}

/// Append a model's complete state in a pointer-free byte form.
pub(super) fn append_state<T: serde::Serialize>(state: &T, out: &mut Vec<u8>) {
    *out = postcard::to_extend(state, std::mem::take(out)).expect("serializing to a Vec cannot fail");
}

/// The state that [`append_state`] wrote; the bytes must be used up exactly.
pub(super) fn read_state<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    let (state, rest) = postcard::take_from_bytes::<T>(bytes).map_err(|e| format!("model state does not decode: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("{} bytes left over after the model state", rest.len()));
    }
    Ok(state)
}

/// An absorber with its common inputs and outputs.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct Adapter<A: Absorber> {
    pub io: Io,
    pub model: A,
    /// Communication steps completed since initialisation.
    pub steps: i32,
    /// Velocity and length of the previous step, for the acceleration estimate.
    previous: Option<(f64, f64)>,
    /// dv/dt from `fmi2SetRealInputDerivatives` for the next step [m/s²].
    pub(super) dv: Option<f64>,
    pub(super) last: Option<LastStep>,
    /// The last initialisation succeeded: the parameters are valid.
    pub(super) ready: bool,
    /// Indices in `model` of its outputs and locals: with [`Io`], all that
    /// a step can change, so the check after each step need not walk the
    /// parameters. Derived from the rows, so never serialized.
    #[serde(skip, default = "computed::<A>")]
    computed: Vec<u32>,
    /// Where the continuous states, their derivatives and the event
    /// indicators sit (Model Exchange); derived from the rows.
    #[serde(skip, default = "layout::<A>")]
    layout: Layout,
}

/// The continuous-time layout of `A`'s table.
fn layout<A: Absorber>() -> Layout {
    Layout::of(&Adapter::<A>::variables(), (Io::COUNT + A::COUNT) as usize, A::INDICATORS.len())
}

/// The model's output and local rows.
fn computed<A: Absorber>() -> Vec<u32> {
    let mut rows = Vec::new();
    A::rows(&(), &mut rows);
    let changes = |v: &Variable| matches!(v.causality, Causality::Output | Causality::Local) && matches!(v.kind, Kind::Real { .. });
    (0..A::COUNT).filter(|&k| changes(&rows[k as usize])).collect()
}

/// Where a value reference points (`None`: nowhere, value reference 0).
enum Place {
    Io(u32),
    Model(u32),
    Past(Row),
    None,
}

impl<A: Absorber> Default for Adapter<A> {
    /// A model at its start values (those of the rows: one source).
    fn default() -> Self {
        let mut adapter = Adapter {
            io: Io::default(),
            model: A::default(),
            steps: 0,
            previous: None,
            dv: None,
            last: None,
            ready: false,
            computed: computed::<A>(),
            layout: layout::<A>(),
        };
        adapter.apply_start_values(&Self::variables());
        adapter
    }
}

impl<A: Absorber> Adapter<A> {
    /// All variables in value-reference order.
    pub fn variables() -> Vec<Variable> {
        let mut rows = Vec::new();
        Io::rows(&(), &mut rows);
        if A::CURRENT_STATE {
            let i_gen = &mut rows[I_GEN_ROW as usize];
            *i_gen = i_gen.state(1.0, "der(I_gen)", "A/s");
        }
        A::rows(&(), &mut rows);
        append_derivatives_and_indicators(&mut rows, A::INDICATORS);
        common_tail(&mut rows, "FMI model identifier of this absorber type");
        rows
    }

    pub fn identifier(&self) -> &'static str {
        A::IDENTIFIER
    }

    #[inline(always)]
    fn place(&self, vr: u32) -> Place {
        let Some(k) = index_of(vr) else { return Place::None };
        let k = k as u32;
        if k < Io::COUNT {
            Place::Io(k)
        } else if k - Io::COUNT < A::COUNT {
            Place::Model(k - Io::COUNT)
        } else {
            Place::Past(self.layout.row(k))
        }
    }

    #[inline(always)]
    pub fn get_real(&self, vr: u32) -> Option<f64> {
        match self.place(vr) {
            Place::Io(k) => self.io.get_real(k),
            Place::Model(k) => self.model.get_real(k),
            Place::Past(row) => self.computed_real(row),
            Place::None => None,
        }
    }

    /// A row past the model's own: a state derivative or an event
    /// indicator, worked out when asked (out of line: the get of a
    /// stored value stays small enough to inline).
    #[inline(never)]
    fn computed_real(&self, row: Row) -> Option<f64> {
        match row {
            Row::Derivative(d) => Some(self.derivatives()[d]),
            Row::Indicator(z) => Some(self.indicators()[z]),
            Row::Tail(_) => None,
        }
    }

    /// Write a Real without checks (the FMI layer checks); false if `vr`
    /// is not a Real that can be written (derivatives and indicators are
    /// computed).
    #[inline(always)]
    pub fn set_real(&mut self, vr: u32, x: f64) -> bool {
        match self.place(vr) {
            Place::Io(k) => self.io.set_real(k, x),
            Place::Model(k) => self.model.set_real(k, x),
            Place::Past(_) | Place::None => false,
        }
    }

    /// See [`crate::registry::Model::get_reals`].
    #[inline(always)]
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), usize> {
        get_each(vrs, out, |vr| self.get_real(vr))
    }

    /// See [`crate::registry::Model::set_reals`].
    #[inline(always)]
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64], admit: impl FnMut(u32, f64) -> bool) -> Result<(), usize> {
        set_each(vrs, values, admit, |vr, x| {
            self.set_real(vr, x);
        })
    }

    pub fn get_boolean(&self, vr: u32) -> Option<bool> {
        match self.place(vr) {
            Place::Model(k) => self.model.get_boolean(k),
            _ => None,
        }
    }

    pub fn set_boolean(&mut self, vr: u32, b: bool) -> bool {
        match self.place(vr) {
            Place::Model(k) => self.model.set_boolean(k, b),
            _ => false,
        }
    }

    pub fn get_integer(&self, vr: u32) -> Option<i32> {
        matches!(self.place(vr), Place::Past(Row::Tail(STEPS))).then_some(self.steps)
    }

    pub fn get_string(&self, vr: u32) -> Option<&'static str> {
        matches!(self.place(vr), Place::Past(Row::Tail(IDENTIFIER))).then_some(A::IDENTIFIER)
    }

    /// The continuous-time layout (Model Exchange).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The continuous states, in state order.
    pub fn continuous_states(&self) -> Vec<f64> {
        self.layout.states.iter().map(|&vr| self.get_real(vr).expect("a state is a Real")).collect()
    }

    /// Write the continuous states (the caller checks their number and
    /// that they are finite).
    pub fn set_continuous_states(&mut self, x: &[f64]) {
        for (&vr, &value) in self.layout.states.clone().iter().zip(x) {
            self.set_real(vr, value);
        }
    }

    /// The outputs at the present states and inputs (Model Exchange reads
    /// them there, not at the end of a step).
    pub fn refresh(&mut self) {
        self.model.outputs(&mut self.io);
        self.io.p_mech = self.io.f * self.io.v;
    }

    /// The time derivatives of the states, in state order, at the present
    /// states and inputs (after [`Self::refresh`]): the integrals of [`Io`]
    /// (x, E_elec, E_mech) from the outputs, the model's own from its rates.
    /// Before a successful initialisation the equations are not defined
    /// (their parameters are not checked): the derivatives read 0.
    pub fn derivatives(&self) -> Vec<f64> {
        if !self.ready {
            return vec![0.0; self.layout.states.len()];
        }
        let integral = |vr: u32| -> Option<f64> {
            match index_of(vr)? as u32 {
                X_ROW => Some(self.io.v),
                E_ELEC_ROW => Some(self.io.p_elec),
                E_MECH_ROW => Some(self.io.f * self.io.v),
                _ => None,
            }
        };
        let mut own = vec![0.0; self.layout.states.iter().filter(|&&vr| integral(vr).is_none()).count()];
        self.model.rates(&self.io, &mut own);
        let mut own = own.into_iter();
        self.layout.states.iter().map(|&vr| integral(vr).unwrap_or_else(|| own.next().expect("one rate per own state"))).collect()
    }

    /// The event indicators at the present states and inputs (0 before a
    /// successful initialisation, as the derivatives).
    pub fn indicators(&self) -> Vec<f64> {
        let mut z = vec![0.0; A::INDICATORS.len()];
        if self.ready {
            self.model.indicators(&self.io, &mut z);
        }
        z
    }

    /// An event: the discrete states from the present continuous ones.
    pub fn event(&mut self, notify: &mut dyn Notify) {
        self.model.event(&self.io, notify);
    }

    /// The host's relative tolerance for the integration of the steps.
    pub fn tolerance(&mut self, rtol: f64) -> Option<f64> {
        self.model.tolerance(rtol)
    }

    /// An absorber's equations do not depend on time.
    pub fn set_time(&mut self, _t: f64) {}

    /// An absorber offers Model Exchange with any valid parameters.
    pub fn model_exchange(&self) -> Result<(), String> {
        Ok(())
    }

    /// Outputs are not written: they are computed.
    fn apply_start_values(&mut self, variables: &[Variable]) {
        for (vr, start) in start_values(variables) {
            let _written = match start {
                Value::Real(x) => self.set_real(vr, x),
                Value::Boolean(b) => self.set_boolean(vr, b),
            };
        }
    }

    /// Back to the start values.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// The name and value of the first Real that is NaN or infinite: no
    /// such value may reach the host.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        let reals = (0..(Io::COUNT + A::COUNT) as usize).map(value_reference).filter_map(|vr| Some((vr, self.get_real(vr)?)));
        first_non_finite(Self::variables, reals)
    }

    /// Whether every Real is finite after a step, by a fast test: only what
    /// a step changes, summed (false sends to [`Self::non_finite_step`]).
    #[inline(always)]
    fn step_is_finite(&self) -> bool {
        let computed: f64 = self.computed.iter().filter_map(|&k| self.model.get_real(k)).sum();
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

    /// Check the parameters and set the initial state and outputs; on
    /// failure the model stays unusable until a successful one.
    pub fn initialize(&mut self) -> Result<(), String> {
        let io = self.io;
        self.io = Io { v: io.v, r_load: io.r_load, r_load_compression: io.r_load_compression, ..Io::default() };
        (self.previous, self.last, self.steps, self.ready) = (None, None, 0, false);
        self.model.initialize(&mut self.io)?;
        self.io.p_mech = self.io.f * self.io.v;
        if let Some((name, x)) = self.first_non_finite() {
            return Err(format!("{name} = {x} at initialisation: the parameters are out of the model's range"));
        }
        self.ready = true;
        Ok(())
    }

    /// Advance by `h` [s] with the inputs held, or ramping at the dv/dt
    /// set for this step.
    #[inline(always)]
    pub fn do_step(&mut self, h: f64, notify: &mut dyn Notify) -> Result<(), StepFailure> {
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
        self.steps = self.steps.saturating_add(1);
        let a_before = self.last.map_or(self.io.a, |l| l.a);
        self.last = Some(LastStep::of(&self.io, h, a_before));
        Ok(())
    }

    /// The model's own step alone, with the inputs `v` [m/s] and `r_load`
    /// [Ω] held over `h` [s]: no ramp, no bookkeeping, no checks (the
    /// benchmark's compute floor). It still forms what the equations read:
    /// the acceleration and the piston position. Returns (F, P_elec).
    #[inline(always)]
    pub fn step_physics(&mut self, v: f64, r_load: f64, h: f64, notify: &mut dyn Notify) -> Result<[f64; 2], StepFailure> {
        let io = &mut self.io;
        (io.a, io.v, io.r_load) = ((v - io.v) / h, v, r_load);
        self.model.step(h, io, notify)?;
        io.x += v * h;
        Ok([io.f, io.p_elec])
    }

    /// Append the complete state in a pointer-free byte form.
    pub fn save(&self, out: &mut Vec<u8>) {
        append_state(self, out);
    }

    /// The state that [`Self::save`] wrote; the bytes must be used up exactly.
    pub fn load(bytes: &[u8]) -> Result<Self, String> {
        read_state(bytes)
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

    /// Velocity held over the step, with the acceleration estimate the
    /// output derivatives' probe steps continue: the backward difference of
    /// successive inputs, which uses no future information.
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
            return Err(StepFailure {
                done: 0.0,
                reason: format!("v extrapolated with dv/dt = {s} m/s2 reaches {v_end} m/s, beyond +/-{V_MAX} m/s"),
            });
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
