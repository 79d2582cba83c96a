//! Which variable a host may set, and when (standard §4.2.4, the notes on
//! the state table): the FMI rule, decided here from each variable's
//! declared causality, variability and initial.

use model_description::{Causality, Initial, Kind, Variability, Variable};

/// Whether a variable may be set now: before initialisation ends
/// (`running == false`) or between steps: exact/approx start values early,
/// then inputs and tunable parameters only.
pub fn settable(meta: &Variable, running: bool) -> bool {
    let now = if running {
        meta.causality == Causality::Input || meta.variability == Variability::Tunable
    } else {
        meta.causality == Causality::Input || matches!(meta.initial, Some(Initial::Exact | Initial::Approx))
    };
    writable(meta) && now
}

/// Settable in some state: parameters and inputs that are not constant.
pub fn writable(meta: &Variable) -> bool {
    matches!(meta.causality, Causality::Parameter | Causality::Input) && meta.variability != Variability::Constant
}

/// The test a Real set must pass, worked out once per variable so that a
/// host's per-step set is an index and three compares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealSet {
    /// Settable, by `running` (between steps rather than before
    /// initialisation ends); false for a variable that is not a Real.
    settable: [bool; 2],
    /// Declared bounds, made finite so that the range test also refuses ±inf.
    min: f64,
    max: f64,
}

impl RealSet {
    pub fn of(meta: &Variable) -> Self {
        let real = matches!(meta.kind, Kind::Real { .. });
        let (min, max) = meta.bounds();
        let settable = [false, true].map(|running| real && settable(meta, running));
        RealSet { settable, min: min.max(-f64::MAX), max: max.min(f64::MAX) }
    }

    /// Whether `x` may be set now: false for NaN, ±inf, out of range.
    #[inline(always)]
    pub fn admits(&self, x: f64, running: bool) -> bool {
        self.settable[running as usize] && self.min <= x && x <= self.max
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
        assert_eq!(of("v").settable, [true, true], "input: always");
        assert_eq!(of("R_load_compression").settable, [true, true], "tunable parameter");
        assert_eq!(of("ke").settable, [true, false], "fixed parameter: only before initialisation ends");
        assert_eq!(of("F").settable, [false, false], "output");
        assert_eq!(of("m_eq").settable, [false, false], "calculated parameter");
    }

    #[test]
    fn sets_refuse_non_finite_and_out_of_range_values_even_without_bounds() {
        let r_load = of("R_load"); // min 0, no max
        assert!(r_load.admits(12.5, true));
        for bad in [f64::INFINITY, f64::NAN, -1.0] {
            assert!(!r_load.admits(bad, true), "{bad}");
        }
    }
}
