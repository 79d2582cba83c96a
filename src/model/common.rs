//! The interface every absorber FMU shares: inputs, the diode-circuit
//! parameter and the common outputs, declared once.

use model_description::Variable as V;

use super::Variables;

/// Inputs held over a step and the common outputs at its end.
/// Sign convention: `v > 0` is extension (rebound); `f` is the resisting
/// force, positive in tension, so `f·v > 0` is power absorbed.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
pub struct Io {
    /// Piston velocity v [m/s], input.
    #[var(V::real("v", "m/s", "Piston velocity, > 0 in extension (rebound)").input(0.0).range(-V_MAX, V_MAX))]
    pub v: f64,
    /// Piston acceleration over the step [m/s²], estimated by the adapter
    /// from successive inputs (the output derivatives' probe steps continue
    /// it; no model's force reads it).
    pub a: f64,
    /// External load resistance R_load [Ω], input.
    #[var(V::real("R_load", "Ohm", "External load resistance (load command); with the diode circuit, the load for positive generator current")
        .input(30.0)
        .min(0.0))]
    pub r_load: f64,
    /// Load seen by negative generator current [Ω]; 0 means "same as R_load".
    #[var(V::real("R_load_compression", "Ohm", "Load for negative generator current (diode circuit of papers 001/003/004); 0 = same as R_load")
        .parameter(0.0, "user choice")
        .tunable()
        .min(0.0))]
    pub r_load_compression: f64,
    /// Absorber force F [N].
    #[var(V::real("F", "N", "Absorber force, positive in tension (resisting extension)").display("kN").output())]
    pub f: f64,
    /// Power into the external load P_elec [W].
    #[var(V::real("P_elec", "W", "Electrical power into the external load").output())]
    pub p_elec: f64,
    /// Piston displacement since start x [m] (start of the step while the
    /// model steps; the adapter advances it).
    #[var(V::real("x", "m", "Piston displacement since start, > 0 extended").display("mm").output().state(0.01, "der(x)", "m/s"))]
    pub x: f64,
    /// Generator terminal voltage U_gen [V].
    #[var(V::real("U_gen", "V", "Generator terminal voltage (across the load)").output())]
    pub u_gen: f64,
    /// Generator current I_gen [A].
    #[var(V::real("I_gen", "A", "Generator current").output())]
    pub i_gen: f64,
    /// Generator speed ω_gen [rad/s].
    #[var(V::real("omega_gen", "rad/s", "Generator rotor speed").display("rpm").output())]
    pub omega_gen: f64,
    /// Mechanical input power P_mech = F·v [W].
    #[var(V::real("P_mech", "W", "Mechanical power absorbed, F*v").output())]
    pub p_mech: f64,
    /// Electrical energy into the load since start E_elec [J].
    #[var(V::real("E_elec", "J", "Electrical energy delivered to the load since start").output().state(1.0, "der(E_elec)", "W"))]
    pub e_elec: f64,
    /// Mechanical energy absorbed since start E_mech [J].
    #[var(V::real("E_mech", "J", "Mechanical energy absorbed since start").output().state(1.0, "der(E_mech)", "W"))]
    pub e_mech: f64,
}

impl Io {
    /// Whether every field a step writes is finite (the inputs are finite
    /// however they are written: range-checked sets, start values, checked
    /// deserialisation). A sum is cheap enough for every step and NaN or
    /// ±inf in any term makes it non-finite; a sum that overflows only sends
    /// the caller to its exact (slow) search.
    pub fn step_outputs_sum_is_finite(&self) -> bool {
        let Io { a, f, p_elec, x, u_gen, i_gen, omega_gen, p_mech, e_elec, e_mech, .. } = *self;
        (a + f + p_elec + x + u_gen + i_gen + omega_gen + p_mech + e_elec + e_mech).is_finite()
    }
}

/// Rows of [`Io`] the adapter gives continuous-time meaning: the piston
/// travel x and the energies (integrals of v, P_elec and F·v), and the
/// generator current of the models whose state it is.
pub const X_ROW: u32 = 5;
pub const I_GEN_ROW: u32 = 7;
pub const E_ELEC_ROW: u32 = 10;
pub const E_MECH_ROW: u32 = 11;

/// Largest piston speed an absorber may be driven at [m/s]: well above any
/// suspension (crash-level rates are ~10 m/s), so 1e6 m/s is refused.
pub const V_MAX: f64 = 50.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rows_named_by_constants_are_those_rows() {
        let mut rows = Vec::new();
        Io::rows(&(), &mut rows);
        let name = |k: u32| rows[k as usize].name;
        assert_eq!([name(X_ROW), name(I_GEN_ROW), name(E_ELEC_ROW), name(E_MECH_ROW)], ["x", "I_gen", "E_elec", "E_mech"]);
    }
}
