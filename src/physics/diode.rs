//! Diode load circuit (paper 001 §IV-D, Fig. 17; paper 003 Table 5): the two
//! polarities of the generator current are routed to two resistors. The loop
//! equation stays continuous at i = 0 because the resistor only multiplies i.

use model_description::Variable as V;

/// External resistance [Ω] seen by generator current `i`: `r_positive` for
/// i ≥ 0, `r_negative` for i < 0, where `r_negative = 0` means "no diode
/// circuit: same as r_positive".
pub fn load_for(i: f64, r_positive: f64, r_negative: f64) -> f64 {
    load_on(Side::of(i, 0.0), r_positive, r_negative)
}

/// External resistance [Ω] of the conducting side.
pub fn load_on(side: Side, r_positive: f64, r_negative: f64) -> f64 {
    if side == Side::Negative && r_negative > 0.0 {
        r_negative
    } else {
        r_positive
    }
}

/// Which resistor conducts: a discrete state in Model Exchange, switched
/// at the events of [`INDICATOR`], so that the loop equation is smooth
/// between them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Side {
    #[default]
    Positive,
    Negative,
}

impl Side {
    /// The side of current `i` [A]; at i = 0 the side `drive` (the EMF) pushes it into.
    pub fn of(i: f64, drive: f64) -> Side {
        let positive = if i != 0.0 { i > 0.0 } else { drive >= 0.0 };
        if positive {
            Side::Positive
        } else {
            Side::Negative
        }
    }
}

/// The event indicator of the diode circuit: the current, whose sign change
/// switches the load, or 1 without a circuit (`r_negative = 0`: no switch).
pub fn indicator(i: f64, r_negative: f64) -> f64 {
    if r_negative > 0.0 {
        i
    } else {
        1.0
    }
}

/// The row of [`indicator`].
pub const INDICATOR: V =
    V::real("z_diode", "A", "Event indicator: the generator current, whose sign switches the diode circuit (1 when there is none)");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_side_follows_the_current_and_at_zero_the_drive() {
        assert_eq!((Side::of(1e-9, -5.0), Side::of(-1e-9, 5.0)), (Side::Positive, Side::Negative));
        assert_eq!((Side::of(0.0, 5.0), Side::of(0.0, -5.0)), (Side::Positive, Side::Negative));
        assert_eq!((load_on(Side::Negative, 9.0, 4.0), load_on(Side::Negative, 9.0, 0.0)), (4.0, 9.0));
        assert_eq!((load_for(-1.0, 9.0, 4.0), load_for(0.0, 9.0, 4.0)), (4.0, 9.0));
    }
}
