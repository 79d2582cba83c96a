//! The continuous-time view of a model (Model Exchange): which rows are its
//! continuous states, the rows of their derivatives and of its event
//! indicators, all derived from the rows the model declares, so that the
//! XML, the value references and the dispatch agree.

use model_description::{value_reference, Causality, Initial, Variability, Variable};

/// Append to `rows` the derivative row of every row marked as a state, in
/// row order, then the event indicators `indicators` (made local continuous
/// Reals computed by the model).
pub(super) fn append_derivatives_and_indicators(rows: &mut Vec<Variable>, indicators: &[Variable]) {
    let derivatives: Vec<Variable> = rows.iter().enumerate().filter_map(|(i, v)| v.derivative_row(i)).collect();
    rows.extend(derivatives);
    rows.extend(indicators.iter().map(|z| Variable {
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        indicator: true,
        ..*z
    }));
}

/// Where the continuous states, their derivatives and the event indicators
/// sit in a model's table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layout {
    /// Value references of the states, in state order.
    pub states: Vec<u32>,
    /// Their nominal values.
    pub nominals: Vec<f64>,
    /// Table index of the first derivative row (one per state, in state
    /// order), and of the first event indicator row.
    pub first_derivative: u32,
    pub first_indicator: u32,
    pub indicators: u32,
}

/// What a value reference past the model's own rows is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Row {
    /// The derivative of state `k`.
    Derivative(usize),
    /// Event indicator `k`.
    Indicator(usize),
    /// One of the rows every FMU ends with (`k`-th of them).
    Tail(u32),
}

impl Layout {
    /// The layout of `rows`, whose own rows (states included) end at table
    /// index `own_end`, followed by the derivatives and `indicators` event
    /// indicators ([`append_derivatives_and_indicators`]).
    pub fn of(rows: &[Variable], own_end: usize, indicators: usize) -> Layout {
        let marked: Vec<(usize, f64)> = rows[..own_end].iter().enumerate().filter_map(|(i, v)| Some((i, v.state?.nominal))).collect();
        let first_derivative = own_end as u32;
        Layout {
            states: marked.iter().map(|&(i, _)| value_reference(i)).collect(),
            nominals: marked.iter().map(|&(_, n)| n).collect(),
            first_derivative,
            first_indicator: first_derivative + marked.len() as u32,
            indicators: indicators as u32,
        }
    }

    /// Which row past the own rows table index `k` is.
    pub fn row(&self, k: u32) -> Row {
        let n = self.states.len() as u32;
        match k.checked_sub(self.first_derivative) {
            Some(d) if d < n => Row::Derivative(d as usize),
            _ => match k.checked_sub(self.first_indicator) {
                Some(z) if z < self.indicators => Row::Indicator(z as usize),
                _ => Row::Tail(k - self.first_indicator - self.indicators),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_and_indicator_rows_follow_the_own_rows() {
        let mut rows = vec![
            Variable::real("p", "Pa", "").parameter(1.0, "s"),
            Variable::real("x", "m", "").output().state(0.1, "der(x)", "m/s"),
            Variable::real("i", "A", "").state(1.0, "der(i)", "A/s"),
        ];
        append_derivatives_and_indicators(&mut rows, &[Variable::real("z", "A", "")]);
        let names: Vec<&str> = rows.iter().map(|v| v.name).collect();
        assert_eq!(names, ["p", "x", "i", "der(x)", "der(i)", "z"]);
        assert_eq!((rows[3].derivative_of, rows[4].derivative_of), (Some(1), Some(2)));
        assert_eq!((rows[5].causality, rows[5].indicator), (Causality::Local, true));
        let layout = Layout::of(&rows, 3, 1);
        assert_eq!((layout.states.clone(), layout.nominals.clone()), (vec![2, 3], vec![0.1, 1.0]));
        let kinds: Vec<Row> = (3..7).map(|k| layout.row(k)).collect();
        assert_eq!(kinds, [Row::Derivative(0), Row::Derivative(1), Row::Indicator(0), Row::Tail(0)]);
    }
}
