//! One row of a model's variable table.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    /// The independent variable, time: FMI 3.0 requires exactly one.
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Type, with its type-specific attributes and start value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real {
        /// Name of a unit in [`crate::UNITS`] (SI).
        unit: &'static str,
        /// Display unit engineers expect (must belong to `unit`).
        display_unit: Option<&'static str>,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<&'static str>,
    },
}

/// A Real or Boolean value: the start value of such a variable, or what a
/// parameter set gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Boolean(bool),
}

impl Value {
    /// Reals in Rust's shortest round-trip form, so a reader gets the same
    /// bits; Booleans in the lowercase xs:boolean form.
    pub fn text(self) -> String {
        match self {
            Value::Real(x) => {
                assert!(x.is_finite(), "a parameter value must be finite");
                format!("{x:?}")
            }
            Value::Boolean(b) => b.to_string(),
        }
    }
}

/// What makes a Real a continuous state (Model Exchange): its nominal
/// magnitude, which a host's error control weighs it by, and the name and
/// unit of its time derivative, a row of its own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub nominal: f64,
    pub derivative: &'static str,
    pub derivative_unit: &'static str,
}

/// A scalar variable. Its value reference is [`crate::value_reference`] of
/// its position in the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub kind: Kind,
    /// Where the default comes from (paper table, calibration); documentation only.
    pub source: &'static str,
    /// A continuous state: its nominal value and its derivative.
    pub state: Option<State>,
    /// This row is the time derivative of the state at this table index.
    pub derivative_of: Option<usize>,
    /// This row is an event indicator (Model Exchange).
    pub indicator: bool,
}

impl Variable {
    /// A local variable of the given type (the builders below refine it).
    const fn local(name: &'static str, description: &'static str, variability: Variability, kind: Kind) -> Self {
        Variable {
            name,
            description,
            causality: Causality::Local,
            variability,
            initial: None,
            kind,
            source: "",
            state: None,
            derivative_of: None,
            indicator: false,
        }
    }

    pub const fn real(name: &'static str, unit: &'static str, description: &'static str) -> Self {
        let kind = Kind::Real { unit, display_unit: None, start: None, min: None, max: None };
        Self::local(name, description, Variability::Continuous, kind)
    }

    pub const fn boolean(name: &'static str, description: &'static str) -> Self {
        Self::local(name, description, Variability::Discrete, Kind::Boolean { start: None })
    }

    pub const fn integer(name: &'static str, description: &'static str) -> Self {
        Self::local(name, description, Variability::Discrete, Kind::Integer { start: None, min: None, max: None })
    }

    pub const fn string(name: &'static str, description: &'static str) -> Self {
        Self::local(name, description, Variability::Fixed, Kind::String { start: None })
    }

    /// Continuous input with a start value.
    pub const fn input(self, start: f64) -> Self {
        self.causality(Causality::Input).start(start)
    }

    /// The independent variable (no start value, no initial: the
    /// importer's clock gives it).
    pub const fn independent(self) -> Self {
        self.causality(Causality::Independent)
    }

    /// Continuous output computed by the model.
    pub const fn output(self) -> Self {
        let v = self.causality(Causality::Output);
        Variable { initial: Some(Initial::Calculated), ..v }
    }

    /// Fixed parameter with a start value and the source of that value.
    pub const fn parameter(self, start: f64, source: &'static str) -> Self {
        let v = self.causality(Causality::Parameter).start(start);
        Variable { variability: Variability::Fixed, initial: Some(Initial::Exact), source, ..v }
    }

    /// Parameter computed from the others at initialisation.
    pub const fn calculated(self) -> Self {
        let v = self.causality(Causality::CalculatedParameter);
        Variable { variability: Variability::Fixed, initial: Some(Initial::Calculated), ..v }
    }

    /// A continuous state of nominal magnitude `nominal`, whose time
    /// derivative is the row `derivative` [`unit`] (written by the table's
    /// owner after the model's rows).
    pub const fn state(self, nominal: f64, derivative: &'static str, unit: &'static str) -> Self {
        // A state's value comes from the model at initialisation.
        let initial = match self.initial {
            None => Some(Initial::Calculated),
            given => given,
        };
        Variable { state: Some(State { nominal, derivative, derivative_unit: unit }), initial, ..self }
    }

    /// The row of the time derivative of `self` at table index `index`: a
    /// local continuous Real computed from the states and inputs.
    pub fn derivative_row(&self, index: usize) -> Option<Self> {
        let s = self.state?;
        let v = Variable::real(
            s.derivative,
            s.derivative_unit,
            "Time derivative of a continuous state (the state it derives is named in parentheses)",
        );
        Some(Variable { initial: Some(Initial::Calculated), derivative_of: Some(index), ..v })
    }

    /// Make a parameter tunable (it may change between steps).
    pub const fn tunable(self) -> Self {
        Variable { variability: Variability::Tunable, ..self }
    }

    pub const fn causality(self, causality: Causality) -> Self {
        Variable { causality, ..self }
    }

    pub const fn start(self, value: f64) -> Self {
        match self.kind {
            Kind::Real { unit, display_unit, min, max, .. } => {
                Variable { kind: Kind::Real { unit, display_unit, start: Some(value), min, max }, ..self }
            }
            Kind::Boolean { .. } => Variable { kind: Kind::Boolean { start: Some(value != 0.0) }, ..self },
            _ => self,
        }
    }

    pub const fn range(self, lo: f64, hi: f64) -> Self {
        match self.kind {
            Kind::Real { unit, display_unit, start, .. } => {
                Variable { kind: Kind::Real { unit, display_unit, start, min: Some(lo), max: Some(hi) }, ..self }
            }
            _ => self,
        }
    }

    pub const fn min(self, lo: f64) -> Self {
        match self.kind {
            Kind::Real { unit, display_unit, start, max, .. } => {
                Variable { kind: Kind::Real { unit, display_unit, start, min: Some(lo), max }, ..self }
            }
            _ => self,
        }
    }

    pub const fn display(self, display: &'static str) -> Self {
        match self.kind {
            Kind::Real { unit, start, min, max, .. } => {
                Variable { kind: Kind::Real { unit, display_unit: Some(display), start, min, max }, ..self }
            }
            _ => self,
        }
    }

    /// Start value as f64 for Real and Boolean, if any.
    pub fn start_value(&self) -> Option<f64> {
        match self.kind {
            Kind::Real { start, .. } => start,
            Kind::Boolean { start } => start.map(|b| b as u8 as f64),
            Kind::Integer { start, .. } => start.map(f64::from),
            Kind::String { .. } => None,
        }
    }

    /// The start value of a Real or Boolean, if it has one.
    pub fn typed_start(&self) -> Option<Value> {
        match self.kind {
            Kind::Real { start: Some(x), .. } => Some(Value::Real(x)),
            Kind::Boolean { start: Some(b) } => Some(Value::Boolean(b)),
            _ => None,
        }
    }

    /// Declared [min, max] of a Real (infinite where undeclared).
    pub fn bounds(&self) -> (f64, f64) {
        match self.kind {
            Kind::Real { min, max, .. } => (min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY)),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    pub fn unit(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Real { unit, .. } => Some(unit),
            _ => None,
        }
    }
}
