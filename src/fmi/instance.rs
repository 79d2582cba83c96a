//! One FMU instance: the FMI semantics of each call in safe Rust. The
//! exports turn C pointers into slices and strings and call these.

use std::ffi::CString;

use model_description::{Kind, Variable};

use super::logger::{Category, Logger};
use super::snapshot::{Clock, Snapshot};
use super::state::{Func, State};
use super::types::{fmi2String, Status};
use crate::model::{settable, DynModel, Notify, StepFailure, VarError};
use crate::registry::ModelEntry;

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
    pub logger: Logger,
    pub entry: &'static ModelEntry,
    /// Always of the type `entry.create` makes (`entry.hot.is_own`): set
    /// only in [`Instance::new`] and [`Instance::restore`], which check it.
    model: Box<dyn DynModel>,
    clock: Clock,
    /// Strings handed out by the last fmi2GetString (valid until the next call).
    strings: Vec<CString>,
}

/// Relative tolerance on communication points: masters accumulate t += h.
const TIME_RTOL: f64 = 1e-9;

/// How far a time near `t` may be off after steps of `h` (a plain compare:
/// `f64::max`'s NaN handling costs a host ~8 instructions a step; `h` is
/// checked finite beside every use).
fn time_slack(t: f64, h: f64) -> f64 {
    TIME_RTOL * if t.abs() > h { t.abs() } else { h }
}

/// Collects model warnings during a step for the logger.
struct Warnings<'a> {
    logger: &'a Logger,
    any: bool,
}

impl Notify for Warnings<'_> {
    fn warning(&mut self, message: &str) {
        self.any = true;
        self.logger.log(Status::Warning, Category::Events, message);
    }
}

#[cold]
#[inline(never)]
fn get_refused(e: VarError) -> Failure {
    match e {
        VarError::NotFinite { name, value } => {
            Failure::error(format!("fmi2GetReal: {name} = {value}: the model failed (a step returned fmi2Discard)"))
        }
        e => Failure::error(format!("fmi2GetReal: {e}")),
    }
}

impl Instance {
    pub fn new(entry: &'static ModelEntry, logger: Logger) -> Self {
        let model = (entry.create)();
        assert!((entry.hot.is_own)(model.as_ref()), "{}: create and hot calls of different types", entry.identifier);
        Instance {
            state: State::Instantiated,
            logger,
            entry,
            model,
            clock: Clock::default(),
            strings: Vec::new(),
        }
    }

    pub fn model(&self) -> &dyn DynModel {
        self.model.as_ref()
    }

    /// Check the state table and tell the user which call, in which state.
    #[inline]
    pub fn check_state(&self, func: Func) -> Result<(), Failure> {
        if func.allowed_in(self.state) {
            Ok(())
        } else {
            Err(self.not_allowed(func))
        }
    }

    #[cold]
    fn not_allowed(&self, func: Func) -> Failure {
        Failure::error(format!("{} is not allowed in state '{}'", func.name(), self.state.name()))
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> FmiResult {
        if !start.is_finite() || stop.is_some_and(|s| !(s.is_finite() && s >= start)) {
            return Err(Failure::error(format!("fmi2SetupExperiment: invalid start {start} / stop {stop:?}")));
        }
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(Failure::error(format!("fmi2SetupExperiment: invalid tolerance {tol}")));
        }
        self.clock = Clock { rtol: tolerance, start_time: start, stop_time: stop, ..self.clock };
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.state = State::InitializationMode;
        Ok(Status::Ok)
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.initialize()?;
        self.clock.time = self.clock.start_time;
        self.clock.last_successful_time = self.clock.start_time;
        self.state = State::StepComplete;
        Ok(Status::Ok)
    }

    fn initialize(&mut self) -> Result<(), Failure> {
        self.model.initialize().map_err(|e| Failure::error(format!("invalid parameters: {e}")))
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.state = State::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> FmiResult {
        self.model.reset();
        self.state = State::Instantiated;
        self.clock = Clock::default();
        Ok(Status::Ok)
    }

    /// The model as its own type, without a test per call.
    ///
    /// # Safety
    /// `M` is the type of this instance's entry (the one of `entry.hot`).
    #[inline(always)]
    unsafe fn own<M: DynModel>(model: &mut dyn DynModel) -> &mut M {
        debug_assert!((model as &dyn std::any::Any).is::<M>());
        // SAFETY: the model is of its entry's type (see the field), which is `M`.
        &mut *(model as *mut dyn DynModel as *mut M)
    }

    /// # Safety
    /// As [`Self::own`].
    #[inline(always)]
    pub(super) unsafe fn get_real<M: DynModel>(&mut self, vrs: &[u32], values: &mut [f64]) -> FmiResult {
        if self.state == State::InitializationMode {
            // Initial unknowns reflect the values set so far.
            self.initialize()?;
        }
        Self::own::<M>(self.model.as_mut()).get_reals(vrs, values).map_err(get_refused)?;
        Ok(Status::Ok)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> FmiResult {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = self.model.get_boolean(*vr).map_err(|e| Failure::error(format!("fmi2GetBoolean: {e}")))? as i32;
        }
        Ok(Status::Ok)
    }

    /// Which variables may be set now (standard §4.2.4, notes on the table).
    fn check_settable(&self, func: Func, vr: u32) -> Result<(), Failure> {
        let Some(meta) = self.model.variable(vr) else {
            return Err(Failure::error(format!("{}: unknown value reference {vr}", func.name())));
        };
        if settable(meta, self.running()) {
            Ok(())
        } else {
            Err(self.not_settable_now(func, meta))
        }
    }

    /// Between steps (rather than before initialisation ends).
    fn running(&self) -> bool {
        self.state == State::StepComplete
    }

    fn not_settable_now(&self, func: Func, meta: &Variable) -> Failure {
        let (name, causality, variability) = (meta.name, meta.causality, meta.variability);
        let state = self.state.name();
        Failure::error(format!("{}: variable '{name}' ({causality:?}, {variability:?}) cannot be set in state '{state}'", func.name()))
    }

    /// # Safety
    /// As [`Self::own`].
    #[inline(always)]
    pub(super) unsafe fn set_real<M: DynModel>(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        let running = self.running();
        Self::own::<M>(self.model.as_mut()).set_reals(vrs, values, running).map_err(|e| self.set_refused(e))?;
        Ok(Status::Ok)
    }

    #[cold]
    #[inline(never)]
    fn set_refused(&self, e: VarError) -> Failure {
        match e {
            VarError::NotSettableNow(meta) => self.not_settable_now(Func::SetReal, meta),
            e => Failure::error(format!("fmi2SetReal: {e}")),
        }
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        for (&vr, &b) in vrs.iter().zip(values) {
            self.check_settable(Func::SetBoolean, vr)?;
            self.model.set_boolean(vr, b != 0).map_err(|e| Failure::error(format!("fmi2SetBoolean: {e}")))?;
        }
        Ok(Status::Ok)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> FmiResult {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = self.model.get_integer(*vr).map_err(|e| Failure::error(format!("fmi2GetInteger: {e}")))?;
        }
        Ok(Status::Ok)
    }

    /// The strings stay valid until the next fmi2GetString on this instance.
    pub fn get_string(&mut self, vrs: &[u32], values: &mut [fmi2String]) -> FmiResult {
        let texts: Result<Vec<&str>, _> = vrs.iter().map(|&vr| self.model.get_string(vr)).collect();
        let texts = texts.map_err(|e| Failure::error(format!("fmi2GetString: {e}")))?;
        self.strings = texts.iter().map(|t| CString::new(t.replace('\0', "")).expect("NULs removed")).collect();
        for (s, out) in self.strings.iter().zip(values.iter_mut()) {
            *out = s.as_ptr();
        }
        Ok(Status::Ok)
    }

    /// Integer and String variables are all computed (read-only): a set is
    /// refused with the reason the state table or the variable gives.
    pub fn set_read_only(&self, func: Func, vrs: &[u32], type_name: &str) -> FmiResult {
        let Some(&vr) = vrs.first() else { return Ok(Status::Ok) };
        self.check_settable(func, vr)?;
        let meta = self.model.variable(vr).expect("checked");
        let same_type = matches!((meta.kind, type_name), (Kind::Integer { .. }, "Integer") | (Kind::String { .. }, "String"));
        let why = if same_type { "is read-only" } else { "is not of this type" };
        Err(Failure::error(format!("{}: variable '{}' {why}", func.name(), meta.name)))
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot::new(self.entry, self.state, self.clock, self.model.clone_box())
    }

    /// fmi2SetFMUstate: the snapshot must be of this model.
    pub fn restore(&mut self, s: &Snapshot) -> FmiResult {
        if !std::ptr::eq(s.entry, self.entry) {
            return Err(Failure::error(format!(
                "fmi2SetFMUstate: the FMU state is of model {}, this instance is {}",
                s.entry.identifier, self.entry.identifier
            )));
        }
        let model = s.model.clone_box();
        if !(self.entry.hot.is_own)(model.as_ref()) {
            return Err(Failure::error("fmi2SetFMUstate: internal error: the FMU state holds a model of another type"));
        }
        (self.state, self.clock, self.model) = (s.state, s.clock, model);
        Ok(Status::Ok)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot, Failure> {
        Snapshot::deserialize(bytes, self.entry, self.model.as_ref())
            .map_err(|e| Failure::error(format!("fmi2DeSerializeFMUstate: refused: {e}")))
    }

    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> FmiResult {
        self.check_settable_all(Func::SetRealInputDerivatives, vrs)?;
        let mut ignored = Vec::new();
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let used = self.model.set_input_derivative(vr, order, x);
            if !used.map_err(|e| Failure::error(format!("fmi2SetRealInputDerivatives: {e}")))? {
                ignored.push(format!("{} (order {order})", self.model.variable(vr).expect("checked").name));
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

    pub fn output_derivatives(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> FmiResult {
        self.model
            .output_derivatives(vrs, orders, out)
            .map_err(|e| Failure::error(format!("fmi2GetRealOutputDerivatives: {e}")))?;
        Ok(Status::Ok)
    }

    pub fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv: &[f64], out: &mut [f64]) -> FmiResult {
        if self.state == State::InitializationMode {
            self.initialize()?;
        }
        self.model
            .directional_derivative(unknowns, knowns, dv, out)
            .map_err(|e| Failure::error(format!("fmi2GetDirectionalDerivative: {e}")))?;
        Ok(Status::Ok)
    }

    /// # Safety
    /// As [`Self::own`].
    #[inline(always)]
    pub(super) unsafe fn do_step<M: DynModel>(&mut self, t: f64, h: f64) -> FmiResult {
        self.check_step(t, h)?;
        let model = Self::own::<M>(self.model.as_mut());
        let mut warnings = Warnings { logger: &self.logger, any: false };
        match model.do_step(h, &mut warnings) {
            Ok(()) => {
                let status = if warnings.any { Status::Warning } else { Status::Ok };
                self.clock.time = t + h;
                self.clock.last_successful_time = self.clock.time;
                Ok(status)
            }
            Err(failure) => Ok(self.partly_done(t, h, failure)),
        }
    }

    #[cold]
    #[inline(never)]
    fn partly_done(&mut self, t: f64, h: f64, failure: StepFailure) -> Status {
        self.clock.last_successful_time = t + failure.done;
        self.state = State::StepFailed;
        let message = format!(
            "fmi2DoStep: step from t = {t} s with h = {h} s done only up to t = {} s: {}",
            self.clock.last_successful_time, failure.reason
        );
        self.logger.log(Status::Discard, Category::StatusDiscard, &message);
        Status::Discard
    }

    #[inline]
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
        Failure::error(if !h_valid {
            format!("fmi2DoStep: communicationStepSize = {h} must be > 0 and finite")
        } else if !on_time {
            format!("fmi2DoStep: currentCommunicationPoint = {t} s, expected {time} s (the end of the previous step)")
        } else {
            let stop = self.clock.stop_time.unwrap_or(f64::INFINITY);
            format!("fmi2DoStep: step to {} s passes the stop time {stop} s", t + h)
        })
    }

    pub fn last_successful_time(&self) -> f64 {
        self.clock.last_successful_time
    }

    pub fn tolerance(&self) -> Option<f64> {
        self.clock.rtol
    }
}
