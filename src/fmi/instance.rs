//! One FMU instance: the FMI semantics of each call in safe Rust. The
//! exports turn C pointers into slices and strings and call these.

use std::ffi::CString;

use model_description::{index_of, value_reference, Causality, Kind, Variable};

use super::logger::{Category, Logger};
use super::settable::{settable, writable, RealSet, When};
use super::snapshot::{Clock, Snapshot};
use super::state::{Func, Interface, State, Version};
use super::types::{fmi2String, Status};
use crate::model::{Notify, StepFailure};
use crate::registry::{Model, ModelEntry};

/// A refused call: the status (Error or Fatal) and what to tell the user.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Self {
        Failure { status: Status::Error, message: message.into() }
    }
}

pub type FmiResult = Result<Status, Failure>;

pub struct Instance {
    pub state: State,
    /// The interface it was instantiated for.
    pub interface: Interface,
    pub logger: Logger,
    pub entry: &'static ModelEntry,
    /// The entry's variables, by table index (`index_of` a value reference).
    pub(super) variables: Vec<Variable>,
    /// The set rule of each variable, by table index.
    sets: Vec<RealSet>,
    pub(super) model: Model,
    pub(super) clock: Clock,
    /// Strings handed out by the last fmi2GetString (valid until the next call).
    strings: Vec<CString>,
    /// In initialization mode: values were set since the model last
    /// initialised, so the initial unknowns must be worked out again.
    stale: bool,
    /// Model Exchange: the time, a state or an input changed since the
    /// outputs were last worked out.
    pub(super) dirty: bool,
    /// Value reference of the independent variable (time), which the
    /// clock answers rather than the model.
    time_vr: Option<u32>,
    /// The last step length and its length on the nanosecond grid.
    grid: Grid,
}

/// The length a step is integrated over: `h` on the grid of whole
/// nanoseconds when it lies within 10 ps of it, else `h` as it is (1/3 ms).
/// Masters that count time in integer nanoseconds (libcosim) hand over the
/// difference of two converted time points, 0.0009999999999999974 s or
/// 0.0010000000000000009 s for 1 ms, off by up to two units in the last
/// place of t (4 fs at 10 s, 4 ps at 10⁴ s), and a model's results
/// should not depend on the last bits of a time conversion (an adaptive
/// integrator's step decisions do): the same system then gives the same
/// bits in every master. A length written as a decimal of whole
/// nanoseconds (0.001) is its own grid value.
fn on_nanosecond_grid(h: f64) -> f64 {
    let ns = (h * 1e9).round();
    if ns >= 1.0 && (h * 1e9 - ns).abs() <= 1e-2 {
        ns / 1e9
    } else {
        h
    }
}

/// A step length and [`on_nanosecond_grid`] of it, kept for the next
/// step: a host nearly always steps with the same length, and the rounding
/// is a libm call. Exact: the same length gives the same bits.
#[derive(Clone, Copy)]
struct Grid {
    h: f64,
    on_grid: f64,
}

impl Grid {
    fn new() -> Self {
        Grid { h: 0.0, on_grid: on_nanosecond_grid(0.0) }
    }

    #[inline(always)]
    fn of(&mut self, h: f64) -> f64 {
        if h.to_bits() != self.h.to_bits() {
            *self = Grid { h, on_grid: on_nanosecond_grid(h) };
        }
        self.on_grid
    }
}

/// Relative tolerance on communication points: masters accumulate t += h.
const TIME_RTOL: f64 = 1e-9;

/// How far a time near `t` may be off after steps of `h` (a plain compare:
/// `f64::max`'s NaN handling costs a host ~8 instructions a step; `h` is
/// checked finite beside every use).
fn time_slack(t: f64, h: f64) -> f64 {
    TIME_RTOL * if t.abs() > h { t.abs() } else { h }
}

/// Passes the model's events during a step to the logger: information
/// (fmi2OK, category logEvents), since reaching a physical limit is not a
/// numerical problem and the step still succeeds.
pub(super) struct Events<'a> {
    pub(super) logger: &'a Logger,
}

impl Notify for Events<'_> {
    fn event(&mut self, message: &str) {
        self.logger.log(Status::Ok, Category::Events, message);
    }
}

impl Instance {
    pub fn new(entry: &'static ModelEntry, logger: Logger, interface: Interface) -> Self {
        let variables = (entry.variables)();
        let time_vr = variables.iter().position(|v| v.causality == Causality::Independent).map(value_reference);
        Instance {
            time_vr,
            state: State::Instantiated,
            interface,
            dirty: true,
            logger,
            entry,
            sets: variables.iter().map(RealSet::of).collect(),
            variables,
            model: (entry.create)(),
            clock: Clock::default(),
            strings: Vec::new(),
            stale: true,
            grid: Grid::new(),
        }
    }

    fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(index_of(vr)?)
    }

    /// Whether the state table allows `func` now (and `func` belongs to
    /// this instance's interface). Inlined into each export, where `func`
    /// is a constant and its rows fold to two masks.
    #[inline(always)]
    pub fn admits(&self, func: Func) -> bool {
        func.serves(self.interface) && func.allowed_in(self.state, self.version())
    }

    /// The refusal of a call [`Self::admits`] does not allow: which call,
    /// in which state (or which interface the call belongs to).
    #[cold]
    #[inline(never)]
    pub fn refusal(&self, func: Func) -> Failure {
        self.not_allowed(func, func.name_in(self.version()))
    }

    /// The state table's check of `func`'s row for a call named `name`
    /// (an FMI 3.0 Get or Set of a type no variable has, which FMI 3.0
    /// allows where the Get or Set of every other type is).
    pub fn check_state_as(&self, func: Func, name: &str) -> Result<(), Failure> {
        if self.admits(func) {
            Ok(())
        } else {
            Err(self.not_allowed(func, name))
        }
    }

    #[cold]
    fn not_allowed(&self, func: Func, name: &str) -> Failure {
        match func.interface().filter(|&i| i != self.interface) {
            Some(other) => Failure::error(format!(
                "{name} is a {} function: this instance was instantiated for {}",
                other.text(),
                self.interface.text()
            )),
            None => Failure::error(format!("{name} is not allowed in state '{}'", self.state.name_in(self.version()))),
        }
    }

    /// A call named `name` of a feature this FMU does not offer: refused
    /// with `why`, and in the fatal state as every call is there.
    #[cold]
    pub fn unoffered(&self, name: &str, why: &str) -> FmiResult {
        if self.state == State::Fatal {
            return Err(self.not_allowed(Func::Unsupported, name));
        }
        Err(Failure::error(format!("{name}: not supported: {why}")))
    }

    /// The standard the host called through.
    #[inline(always)]
    pub fn version(&self) -> Version {
        self.logger.version()
    }

    /// `func`'s name in that standard.
    pub fn name(&self, func: Func) -> &'static str {
        func.name_in(self.version())
    }

    /// A refusal of `func`, for `reason`.
    pub fn fail(&self, func: Func, reason: impl std::fmt::Display) -> Failure {
        Failure::error(format!("{}: {reason}", self.name(func)))
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> FmiResult {
        if !start.is_finite() || stop.is_some_and(|s| !(s.is_finite() && s >= start)) {
            return Err(self.fail(Func::SetupExperiment, format!("invalid start {start} / stop {stop:?}")));
        }
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(self.fail(Func::SetupExperiment, format!("invalid tolerance {tol}")));
        }
        self.clock = Clock { rtol: tolerance, start_time: start, stop_time: stop, ..self.clock };
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.state = State::InitializationMode;
        self.stale = true;
        Ok(Status::Ok)
    }

    /// Co-Simulation goes to step mode, Model Exchange to event mode.
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.initialize()?;
        let start = self.clock.start_time;
        (self.clock.time, self.clock.last_successful_time) = (start, start);
        self.model.set_time(start);
        match self.interface {
            Interface::CoSimulation => {
                self.state = State::StepComplete;
                Ok(self.apply_tolerance())
            }
            Interface::ModelExchange => {
                let offered = self.model.model_exchange();
                offered
                    .map_err(|why| self.fail(Func::ExitInitializationMode, format!("Model Exchange cannot run these parameters: {why}")))?;
                (self.state, self.dirty) = (State::EventMode, true);
                Ok(Status::Ok)
            }
        }
    }

    /// The host's relative tolerance (fmi2SetupExperiment, fmi3EnterInitializationMode)
    /// for the integration of the steps; Warning, with the reason, where
    /// the model keeps another.
    fn apply_tolerance(&mut self) -> Status {
        let Some(asked) = self.clock.rtol else { return Status::Ok };
        match self.model.tolerance(asked) {
            Some(kept) if kept != asked => {
                let message = format!(
                    "{}: the model integrates its steps at relative tolerance {kept:e}, the nearest it offers to the {asked:e} asked for",
                    self.name(Func::ExitInitializationMode)
                );
                self.logger.log(Status::Warning, Category::StatusWarning, &message);
                Status::Warning
            }
            _ => Status::Ok,
        }
    }

    fn initialize(&mut self) -> Result<(), Failure> {
        self.model.initialize().map_err(|e| Failure::error(format!("invalid parameters: {e}")))?;
        self.stale = false;
        Ok(())
    }

    /// In initialization mode the initial unknowns reflect the values set
    /// so far: initialise again if any were set since the last time.
    pub(super) fn refresh_initial(&mut self) -> Result<(), Failure> {
        if self.state == State::InitializationMode && self.stale {
            self.initialize()?;
        }
        Ok(())
    }

    /// A set changed the model: in initialization mode, the initial
    /// unknowns must be worked out again; in Model Exchange, the outputs.
    pub(super) fn changed(&mut self) {
        (self.stale, self.dirty) = (true, true);
    }

    /// Model Exchange: the outputs at the present time, states and inputs
    /// (worked out only when one of them changed).
    pub(super) fn fresh(&mut self) {
        if self.interface == Interface::ModelExchange && self.dirty && matches!(self.state, State::EventMode | State::ContinuousTimeMode) {
            self.model.refresh();
            self.dirty = false;
        }
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.state = State::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> FmiResult {
        self.model.reset();
        self.state = State::Instantiated;
        self.clock = Clock::default();
        self.changed();
        Ok(Status::Ok)
    }

    /// Inlined into the exports, as [`Self::set_real`] and
    /// [`Self::do_step`]: the three calls of a host's every step.
    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> FmiResult {
        self.refresh_initial()?;
        self.fresh();
        match self.model.get_reals(vrs, values) {
            Ok(()) => Ok(Status::Ok),
            Err(k) => self.get_real_from(k, vrs, values),
        }
    }

    /// [`Self::get_real`] on from the `k`-th value, the first the model did
    /// not give as a finite Real: the time is the clock's, Model Exchange
    /// may be out of its range, anything else is refused.
    #[cold]
    #[inline(never)]
    fn get_real_from(&self, k: usize, vrs: &[u32], values: &mut [f64]) -> FmiResult {
        for (&vr, out) in vrs.iter().zip(values.iter_mut()).skip(k) {
            match self.model.get_real(vr) {
                Some(x) if x.is_finite() => *out = x,
                _ if Some(vr) == self.time_vr => *out = self.clock.time,
                // Model Exchange: the equations at states the host set.
                Some(x) if self.interface == Interface::ModelExchange => {
                    return Ok(self.out_of_range(Func::GetReal, self.variable(vr).map_or("a variable", |v| v.name), x));
                }
                _ => return Err(self.get_refused(vr)),
            }
        }
        Ok(Status::Ok)
    }

    #[cold]
    #[inline(never)]
    fn get_refused(&self, vr: u32) -> Failure {
        let Some(meta) = self.variable(vr) else {
            return self.fail(Func::GetReal, format!("unknown value reference {vr}"));
        };
        match self.model.get_real(vr) {
            Some(x) => self.fail(Func::GetReal, format!("{} = {x}: the model failed (a step was discarded)", meta.name)),
            None => self.fail(Func::GetReal, format!("variable '{}' is not of type Real", meta.name)),
        }
    }

    /// Into `fmi2Boolean` (int) or `fmi3Boolean` (bool) values.
    pub fn get_boolean<T: From<bool>>(&mut self, vrs: &[u32], values: &mut [T]) -> FmiResult {
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = self.model.get_boolean(vr).ok_or_else(|| self.wrong_type(Func::GetBoolean, vr, "Boolean"))?.into();
        }
        Ok(Status::Ok)
    }

    /// Why a get of type `expected` was refused for `vr`.
    #[cold]
    fn wrong_type(&self, func: Func, vr: u32, expected: &str) -> Failure {
        self.fail(func, self.not_of_type(vr, expected))
    }

    fn not_of_type(&self, vr: u32, expected: &str) -> String {
        match self.variable(vr) {
            Some(meta) => format!("variable '{}' is not of type {expected}", meta.name),
            None => format!("unknown value reference {vr}"),
        }
    }

    /// Which variables may be set now (the notes on the standards' tables).
    fn check_settable(&self, func: Func, vr: u32) -> Result<(), Failure> {
        let Some(meta) = self.variable(vr) else {
            return Err(self.fail(func, format!("unknown value reference {vr}")));
        };
        if settable(meta, self.when()) {
            Ok(())
        } else {
            Err(self.not_settable_now(func, meta))
        }
    }

    /// Which rule of settable variables holds in the present state.
    fn when(&self) -> When {
        match (self.state, self.version()) {
            (State::StepComplete, _) | (State::EventMode, Version::Fmi2) => When::Running,
            (State::EventMode, Version::Fmi3) => When::Event3,
            (State::ContinuousTimeMode, _) => When::Continuous,
            _ => When::Setup,
        }
    }

    fn not_settable_now(&self, func: Func, meta: &Variable) -> Failure {
        let (name, causality, variability) = (meta.name, meta.causality, meta.variability);
        let state = self.state.name_in(self.version());
        self.fail(func, format!("variable '{name}' ({causality:?}, {variability:?}) cannot be set in state '{state}'"))
    }

    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        let (when, sets) = (self.when(), &self.sets);
        let admit = |vr: u32, x: f64| index_of(vr).and_then(|i| sets.get(i)).is_some_and(|rule| rule.admits(x, when));
        if let Err(k) = self.model.set_reals(vrs, values, admit) {
            return Err(self.set_refused(vrs[k], values[k]));
        }
        self.changed();
        Ok(Status::Ok)
    }

    /// Why [`Self::set_real`] refused `x` for `vr` (the slow path).
    #[cold]
    #[inline(never)]
    fn set_refused(&self, vr: u32, x: f64) -> Failure {
        let Some(meta) = self.variable(vr) else {
            return self.fail(Func::SetReal, format!("unknown value reference {vr}"));
        };
        let name = meta.name;
        if !matches!(meta.kind, Kind::Real { .. }) {
            return self.fail(Func::SetReal, format!("variable '{name}' is not of type Real"));
        }
        if !writable(meta) && meta.state.is_none() {
            return self.fail(Func::SetReal, format!("variable '{name}' cannot be set"));
        }
        if !settable(meta, self.when()) {
            return self.not_settable_now(Func::SetReal, meta);
        }
        if !x.is_finite() {
            return self.fail(Func::SetReal, format!("{name} = {x} is not a finite number"));
        }
        let (min, max) = meta.bounds();
        self.fail(Func::SetReal, format!("{name} = {x} is outside its declared range [{min}, {max}]"))
    }

    /// From `fmi2Boolean` (int) or FMI 3.0 bytes: anything but 0 is true.
    pub fn set_boolean<T: Copy + Default + PartialEq>(&mut self, vrs: &[u32], values: &[T]) -> FmiResult {
        for (&vr, &b) in vrs.iter().zip(values) {
            self.check_settable(Func::SetBoolean, vr)?;
            if !self.model.set_boolean(vr, b != T::default()) {
                return Err(self.wrong_type(Func::SetBoolean, vr, "Boolean"));
            }
            self.changed();
        }
        Ok(Status::Ok)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> FmiResult {
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = self.model.get_integer(vr).ok_or_else(|| self.wrong_type(Func::GetInteger, vr, "Integer"))?;
        }
        Ok(Status::Ok)
    }

    /// The strings stay valid until the next fmi2GetString on this instance.
    pub fn get_string(&mut self, vrs: &[u32], values: &mut [fmi2String]) -> FmiResult {
        let texts: Result<Vec<&str>, _> =
            vrs.iter().map(|&vr| self.model.get_string(vr).ok_or_else(|| self.wrong_type(Func::GetString, vr, "String"))).collect();
        let texts = texts?;
        self.strings = texts.iter().map(|t| CString::new(t.replace('\0', "")).expect("NULs removed")).collect();
        for (s, out) in self.strings.iter().zip(values.iter_mut()) {
            *out = s.as_ptr();
        }
        Ok(Status::Ok)
    }

    /// Integer and String variables are all computed (an output, a
    /// calculated parameter), so none is settable: a set is refused with the
    /// reason the state table or the variable gives, or, for a variable
    /// that may be set, because it is of another type.
    pub fn set_read_only(&self, func: Func, vrs: &[u32]) -> FmiResult {
        let Some(&vr) = vrs.first() else { return Ok(Status::Ok) };
        self.check_settable(func, vr)?;
        let name = self.variable(vr).expect("checked").name;
        Err(self.fail(func, format!("variable '{name}' is not of this type")))
    }

    /// A get or set of an FMI 3.0 type no variable here has (Float32,
    /// Int8, Binary, Clock, ...): fine for no value reference, else refused
    /// for the first one.
    pub fn no_variable_of_type(&self, name: &str, vrs: &[u32], type_name: &str) -> FmiResult {
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(&vr) => Err(Failure::error(format!("{name}: {}", self.not_of_type(vr, type_name)))),
        }
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot::new(self.entry, self.version(), self.interface, self.state, self.clock, self.model.clone())
    }

    /// fmi2SetFMUstate: the snapshot must be of this model, taken through
    /// the same standard (its state-machine state is that standard's).
    pub fn restore(&mut self, s: &Snapshot) -> FmiResult {
        let func = Func::SetFMUstate;
        if !std::ptr::eq(s.entry, self.entry) {
            let why = format!("the FMU state is of model {}, this instance is {}", s.entry.identifier, self.entry.identifier);
            return Err(self.fail(func, why));
        }
        if s.version != self.version() {
            let why = format!("the FMU state was taken through {}, this instance is {}", s.version.text(), self.version().text());
            return Err(self.fail(func, why));
        }
        if s.interface != self.interface {
            let why = format!("the FMU state is of a {} instance, this one is {}", s.interface.text(), self.interface.text());
            return Err(self.fail(func, why));
        }
        if s.model.identifier() != self.entry.identifier {
            return Err(self.fail(func, "internal error: the FMU state holds a model of another type"));
        }
        (self.state, self.clock, self.model) = (s.state, s.clock, s.model.clone());
        self.changed();
        Ok(Status::Ok)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot, Failure> {
        Snapshot::deserialize(bytes, self.entry, self.version(), self.interface, &self.model)
            .map_err(|e| self.fail(Func::DeSerializeFMUstate, format!("refused: {e}")))
    }

    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> FmiResult {
        if !self.entry.capabilities.can_interpolate_inputs {
            let message = format!("{} declares canInterpolateInputs = false: its inputs are held over each step", self.entry.identifier);
            return Err(self.fail(Func::SetRealInputDerivatives, message));
        }
        self.check_settable_all(Func::SetRealInputDerivatives, vrs)?;
        let mut ignored = Vec::new();
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let func = Func::SetRealInputDerivatives;
            self.real_with(func, vr, Causality::Input)?;
            let used = self.model.input_derivative(vr, order, x).map_err(|e| self.fail(func, e))?;
            if !used {
                ignored.push(format!("{} (order {order})", self.variable(vr).expect("checked").name));
            }
        }
        if ignored.is_empty() {
            return Ok(Status::Ok);
        }
        let message = format!(
            "fmi2SetRealInputDerivatives: only dv/dt (order 1) is used; ignored {}: the other inputs are held over each step",
            ignored.join(", ")
        );
        self.logger.log(Status::Warning, Category::StatusWarning, &message);
        Ok(Status::Warning)
    }

    fn check_settable_all(&self, func: Func, vrs: &[u32]) -> Result<(), Failure> {
        vrs.iter().try_for_each(|&vr| self.check_settable(func, vr))
    }

    /// Derivatives are defined for Real inputs (the knowns) and Real
    /// outputs (the unknowns) only: the variable, if it is one.
    fn real_with(&self, func: Func, vr: u32, causality: Causality) -> Result<&Variable, Failure> {
        let role = if causality == Causality::Input { "input" } else { "output" };
        match self.variable(vr) {
            Some(v) if v.causality == causality && matches!(v.kind, Kind::Real { .. }) => Ok(v),
            Some(v) => Err(self.fail(func, format!("variable '{}' (value reference {vr}) is not a Real {role}", v.name))),
            None => Err(self.fail(func, format!("unknown value reference {vr}"))),
        }
    }

    pub fn output_derivatives(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> FmiResult {
        let func = Func::GetRealOutputDerivatives;
        if self.entry.capabilities.max_output_derivative_order == 0 {
            return Err(self.fail(
                func,
                format!("{} declares maxOutputDerivativeOrder = 0: it provides no output derivatives", self.entry.identifier),
            ));
        }
        vrs.iter().try_for_each(|&vr| self.real_with(func, vr, Causality::Output).map(drop))?;
        self.model.output_slopes(vrs, orders, out).map_err(|e| self.fail(func, e))?;
        Ok(Status::Ok)
    }

    pub fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv: &[f64], out: &mut [f64]) -> FmiResult {
        self.derivative(Func::GetDirectionalDerivative, unknowns, knowns, dv, out)
    }

    /// J·dv for the call `func`. Co-Simulation: J is the step map's
    /// Jacobian of the Real outputs `unknowns` to the Real inputs `knowns`
    /// held over the next step. Model Exchange: J is the Jacobian of the
    /// equations now, of outputs and state derivatives to inputs and states.
    fn derivative(&mut self, func: Func, unknowns: &[u32], knowns: &[u32], dv: &[f64], out: &mut [f64]) -> FmiResult {
        self.refresh_initial()?;
        if self.interface == Interface::ModelExchange {
            return self.partial_derivative(func, unknowns, knowns, dv, out);
        }
        unknowns.iter().try_for_each(|&vr| self.real_with(func, vr, Causality::Output).map(drop))?;
        let knowns: Vec<(u32, (f64, f64))> =
            knowns.iter().map(|&vr| self.real_with(func, vr, Causality::Input).map(|v| (vr, v.bounds()))).collect::<Result<_, _>>()?;
        self.model.step_jacobian(unknowns, &knowns, dv, out).map_err(|e| self.fail(func, e))?;
        Ok(Status::Ok)
    }

    /// Model Exchange's J·dv: outputs and state derivatives to inputs and
    /// states, at the present time.
    fn partial_derivative(&mut self, func: Func, unknowns: &[u32], knowns: &[u32], dv: &[f64], out: &mut [f64]) -> FmiResult {
        self.fresh();
        let role = |vr: u32, what: &str, ok: fn(&Variable) -> bool| match self.variable(vr) {
            Some(v) if ok(v) => Ok(v),
            Some(v) => Err(self.fail(func, format!("variable '{}' (value reference {vr}) is not {what}", v.name))),
            None => Err(self.fail(func, format!("unknown value reference {vr}"))),
        };
        fn real(v: &Variable) -> bool {
            matches!(v.kind, Kind::Real { .. })
        }
        for &vr in unknowns {
            role(vr, "a Real output or state derivative", |v| real(v) && (v.causality == Causality::Output || v.derivative_of.is_some()))?;
        }
        let mut scaled = Vec::with_capacity(knowns.len());
        for &vr in knowns {
            let v = role(vr, "a Real input or continuous state", |v| real(v) && (v.causality == Causality::Input || v.state.is_some()))?;
            scaled.push((vr, v.bounds(), v.state.map_or(1.0, |s| s.nominal)));
        }
        self.model.partial(unknowns, &scaled, dv, out).map_err(|e| self.fail(func, e))?;
        Ok(Status::Ok)
    }

    /// The adjoint product seedᵀ·J (FMI 3.0): one directional derivative
    /// per known, each a column of J, dotted with the seed. The unknowns,
    /// the model and the seed are checked as the directional derivative
    /// checks them, with no known too, and the result must be finite.
    pub fn adjoint_derivative(&mut self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> FmiResult {
        let func = Func::GetAdjointDerivative;
        let mut column = vec![0.0; unknowns.len()];
        self.derivative(func, unknowns, &[], &[], &mut column)?;
        if let Some(bad) = seed.iter().find(|x| !x.is_finite()) {
            return Err(self.fail(func, format!("seed {bad} is not finite")));
        }
        for (&known, sensitivity) in knowns.iter().zip(out.iter_mut()) {
            self.derivative(func, unknowns, &[known], &[1.0], &mut column)?;
            *sensitivity = column.iter().zip(seed).map(|(j, s)| j * s).sum();
        }
        match out.iter().find(|x| !x.is_finite()) {
            Some(x) => Err(self.fail(func, format!("the result {x} is not finite (arguments out of range)"))),
            None => Ok(Status::Ok),
        }
    }

    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        self.check_step(t, h)?;
        match self.model.do_step(t, self.grid.of(h), &mut Events { logger: &self.logger }) {
            Ok(()) => {
                self.clock.time = t + h;
                self.clock.last_successful_time = self.clock.time;
                Ok(Status::Ok)
            }
            Err(failure) => self.partly_done(t, h, failure),
        }
    }

    /// A step done only up to `failure.done`. FMI 2.0: fmi2Discard and the
    /// step failed state, from which the host reads how far it got. FMI
    /// 3.0 has no such state: fmi3Discard would leave the instance as it was
    /// before the call, and the model has moved, so the standard asks for
    /// fmi3Error (§4.2.1, `earlyReturn`), after which the host restores an
    /// FMU state or resets.
    #[cold]
    #[inline(never)]
    fn partly_done(&mut self, t: f64, h: f64, failure: StepFailure) -> FmiResult {
        self.clock.last_successful_time = t + failure.done;
        let message = format!(
            "{}: step from t = {t} s with h = {h} s done only up to t = {} s: {}",
            self.name(Func::DoStep),
            self.clock.last_successful_time,
            failure.reason
        );
        if self.version() == Version::Fmi3 {
            return Err(Failure::error(message));
        }
        self.state = State::StepFailed;
        self.logger.log(Status::Discard, Category::StatusDiscard, &message);
        Ok(Status::Discard)
    }

    #[inline(always)]
    fn check_step(&self, t: f64, h: f64) -> Result<(), Failure> {
        let time = self.clock.time;
        let h_valid = h > 0.0 && h <= f64::MAX;
        let on_time = (t - time).abs() <= time_slack(time, h);
        let before_stop = self.clock.stop_time.is_none_or(|s| t + h <= s + time_slack(s, h));
        if h_valid && on_time && before_stop {
            Ok(())
        } else {
            Err(self.bad_step(t, h, h_valid, on_time))
        }
    }

    /// What [`Self::check_step`] found wrong, in its order.
    #[cold]
    #[inline(never)]
    fn bad_step(&self, t: f64, h: f64, h_valid: bool, on_time: bool) -> Failure {
        let time = self.clock.time;
        self.fail(
            Func::DoStep,
            if !h_valid {
                format!("communicationStepSize = {h} must be > 0 and finite")
            } else if !on_time {
                format!("currentCommunicationPoint = {t} s, expected {time} s (the end of the previous step)")
            } else {
                let stop = self.clock.stop_time.unwrap_or(f64::INFINITY);
                format!("step to {} s passes the stop time {stop} s", t + h)
            },
        )
    }

    pub fn last_successful_time(&self) -> f64 {
        self.clock.last_successful_time
    }
}

#[cfg(test)]
mod tests {
    use super::{on_nanosecond_grid, Grid};

    #[test]
    fn the_kept_grid_length_is_always_that_of_the_length_asked_for() {
        let mut grid = Grid::new();
        for h in [1e-3, 1e-3, 0.0009999999999999992, 0.0009999999999999992, 1e-3 / 3.0, 1e-3, 0.0, -0.0, 2e-2, 1e-3] {
            assert_eq!(grid.of(h).to_bits(), on_nanosecond_grid(h).to_bits(), "{h}");
        }
    }

    #[test]
    fn step_lengths_snap_to_whole_nanoseconds_only_when_that_close() {
        for h in [1e-3, 5e-4, 2e-2, 1e-6, 3.3e-4, 1.0, 10.0] {
            assert_eq!(on_nanosecond_grid(h).to_bits(), h.to_bits(), "{h} is its own grid value");
        }
        // libcosim's 1 ms from integer-nanosecond time points, early and late
        assert_eq!(on_nanosecond_grid(0.0009999999999999992), 1e-3);
        assert_eq!(on_nanosecond_grid(0.0010000000000000009), 1e-3);
        for k in [1u64, 9_999, 9_999_999] {
            let (t0, t1) = ((k * 1_000_000) as f64 / 1e9, ((k + 1) * 1_000_000) as f64 / 1e9);
            assert_eq!(on_nanosecond_grid(t1 - t0), 1e-3, "k = {k}: {}", t1 - t0);
        }
        for h in [1e-3 / 3.0, 1e-10, 2.5e-10, 1e300, f64::MIN_POSITIVE] {
            assert_eq!(on_nanosecond_grid(h).to_bits(), h.to_bits(), "{h} is off the grid");
        }
    }
}
