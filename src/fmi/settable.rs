//! Which variable a host may set, and when (FMI 2.0 §3.2.3 and §4.2.4, FMI
//! 3.0 §3.2 and §4.2, the notes on the state tables): the FMI rule, decided
//! here from each variable's declared causality, variability and initial,
//! and whether it is a continuous state.

use model_description::{Causality, Initial, Kind, Variability, Variable};

/// When a set happens, as far as the rules tell them apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum When {
    /// Before initialisation ends (instantiated, initialization mode).
    Setup,
    /// Between communication steps, and in FMI 2.0's event mode.
    Running,
    /// FMI 3.0's event mode: also the continuous states (none is re-initialised).
    Event3,
    /// Model Exchange's continuous-time mode.
    Continuous,
}

const ALL: [When; 4] = [When::Setup, When::Running, When::Event3, When::Continuous];

/// Whether a variable may be set `when`: early, the exact/approx start
/// values and the inputs; then inputs and tunable parameters; in
/// continuous-time mode only continuous inputs and the continuous states.
pub fn settable(meta: &Variable, when: When) -> bool {
    let input = meta.causality == Causality::Input;
    let state = meta.state.is_some();
    let now = match when {
        When::Setup => input || matches!(meta.initial, Some(Initial::Exact | Initial::Approx)),
        When::Running => input || meta.variability == Variability::Tunable,
        When::Event3 => input || meta.variability == Variability::Tunable || state,
        When::Continuous => (input && meta.variability == Variability::Continuous) || state,
    };
    (writable(meta) || state) && now
}

/// Settable in some state: parameters and inputs that are not constant.
pub fn writable(meta: &Variable) -> bool {
    matches!(meta.causality, Causality::Parameter | Causality::Input) && meta.variability != Variability::Constant
}

/// The test a Real set must pass, worked out once per variable so that a
/// host's per-step set is an index and three compares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealSet {
    /// Settable, by [`When`]; false for a variable that is not a Real.
    settable: [bool; 4],
    /// Declared bounds, made finite so that the range test also refuses ±inf.
    min: f64,
    max: f64,
}

impl RealSet {
    pub fn of(meta: &Variable) -> Self {
        let real = matches!(meta.kind, Kind::Real { .. });
        let (min, max) = meta.bounds();
        let settable = ALL.map(|when| real && settable(meta, when));
        RealSet { settable, min: min.max(-f64::MAX), max: max.min(f64::MAX) }
    }

    /// Whether `x` may be set now: false for NaN, ±inf, out of range.
    #[inline(always)]
    pub fn admits(&self, x: f64, when: When) -> bool {
        self.settable[when as usize] && self.min <= x && x <= self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(name: &str) -> RealSet {
        let table = crate::registry::by_identifier("RackPinionEHSA").unwrap();
        RealSet::of((table.variables)().iter().find(|v| v.name == name).unwrap())
    }

    #[test]
    fn the_state_rule_of_the_standard() {
        // Setup, Running, Event3, Continuous
        assert_eq!(of("v").settable, [true, true, true, true], "continuous input: always");
        assert_eq!(of("R_load_compression").settable, [true, true, true, false], "tunable parameter: not in continuous time");
        assert_eq!(of("ke").settable, [true, false, false, false], "fixed parameter: only before initialisation ends");
        assert_eq!(of("F").settable, [false, false, false, false], "output");
        assert_eq!(of("m_eq").settable, [false, false, false, false], "calculated parameter");
        assert_eq!(of("I_gen").settable, [false, false, true, true], "continuous state: FMI 3.0 event mode and continuous time");
        assert_eq!(of("der(I_gen)").settable, [false, false, false, false], "a derivative is computed");
    }

    /// The rule's cases the models' own tables do not have: a discrete input
    /// is set at events but not in continuous-time mode (FMI 2.0 §3.2.3, FMI
    /// 3.0 §3.2: there only continuous inputs), and a tunable calculated
    /// parameter, computed by the model, is never set.
    #[test]
    fn discrete_inputs_and_calculated_parameters_by_the_standard() {
        let rule = |v: &Variable| ALL.map(|when| settable(v, when));
        let discrete = Variable { variability: Variability::Discrete, ..Variable::real("u", "1", "").input(0.0) };
        assert_eq!(rule(&discrete), [true, true, true, false]);
        let calculated = Variable::real("c", "1", "").calculated().tunable();
        assert_eq!(rule(&calculated), [false, false, false, false]);
    }

    /// The Integer and String sets refuse every variable of their type as
    /// read-only by the rule alone: every such variable is computed.
    #[test]
    fn no_integer_or_string_variable_is_settable() {
        for entry in crate::registry::all() {
            for v in (entry.variables)().iter().filter(|v| matches!(v.kind, Kind::Integer { .. } | Kind::String { .. })) {
                assert_eq!(ALL.map(|when| settable(v, when)), [false; 4], "{} {}", entry.identifier, v.name);
            }
        }
    }

    #[test]
    fn sets_refuse_non_finite_and_out_of_range_values_even_without_bounds() {
        let r_load = of("R_load"); // min 0, no max
        assert!(r_load.admits(12.5, When::Running));
        for bad in [f64::INFINITY, f64::NAN, -1.0] {
            assert!(!r_load.admits(bad, When::Running), "{bad}");
        }
    }
}
