//! What the electromagnetic absorbers (rack-pinion, ball-screw, cable)
//! share: the generator with its diode load as the electrical state, the
//! rigid converter that drives it, and the generator limits.

use model_description::{Value, Variable as V};
use serde::{Deserialize, Serialize};

use crate::model::{Alarm, Io, Notify, Variables};
use crate::physics::dc_generator::DcGenerator;
use crate::physics::diode::{self, load_for, load_on, Side};
use crate::physics::friction::Stribeck;
use crate::physics::rl_circuit::{self, Span};
use crate::physics::transmission::Transmission;
use crate::validate::positive;

/// The Maxon 136210 of paper 003 Table 6 (its generator for the Focus
/// designs of Table 5): speed constant 364 rpm/V, torque constant
/// 26.3 mN·m/A, 0.143 Ω, 0.056 mH, rated current 12.5 A. Its rotor inertia
/// is not given: the 218010's is kept.
pub const MAXON_136210: &[(&str, Value)] = &[
    ("ke", Value::Real(60.0 / (364.0 * 2.0 * std::f64::consts::PI))),
    ("kt", Value::Real(0.0263)),
    ("R_i", Value::Real(0.143)),
    ("L", Value::Real(0.056e-3)),
    ("I_max", Value::Real(12.5)),
];

/// The source of the paper 003 Table 5 designs.
pub const TABLE_5: &str = "paper 003 Table 5 (R_load: the extension load, R_load_compression: the compression load)";

/// The generator and its diode load circuit (R_load for positive current,
/// R_load_compression for negative): over one communication step, the side
/// by the current's sign; in Model Exchange, the side the last event chose.
#[derive(Clone, Copy)]
pub struct DiodeLoad<'a> {
    pub gen: &'a DcGenerator,
    r_pos: f64,
    r_neg: f64,
    side: Option<Side>,
}

impl<'a> DiodeLoad<'a> {
    /// The load by the current's sign (a communication step).
    pub fn new(gen: &'a DcGenerator, io: &Io) -> Self {
        DiodeLoad { gen, r_pos: io.r_load, r_neg: io.r_load_compression, side: None }
    }

    /// The load of `side` (Model Exchange, between events).
    pub fn on(gen: &'a DcGenerator, io: &Io, side: Side) -> Self {
        DiodeLoad { side: Some(side), ..Self::new(gen, io) }
    }

    /// External load [Ω] seen by current `i` [A].
    pub fn load(&self, i: f64) -> f64 {
        match self.side {
            Some(side) => load_on(side, self.r_pos, self.r_neg),
            None => load_for(i, self.r_pos, self.r_neg),
        }
    }

    /// The diode's event indicator at current `i`.
    pub fn indicator(&self, i: f64) -> f64 {
        diode::indicator(i, self.r_neg)
    }

    /// di/dt [A/s] and the load power R·i² [W] at rotor speed ω [rad/s]:
    /// the electrical rows of every model's ODE.
    pub fn rates(&self, omega: f64, i: f64) -> (f64, f64) {
        let r = self.load(i);
        (self.gen.di_dt(omega, i, r), r * i * i)
    }

    /// The loop over `h` from current `i0` with a constant EMF [V], and the
    /// energy [J] dissipated in the external load: one exact span, or two
    /// if the current crosses zero and the diode circuit switches the load.
    pub fn exact_span(&self, i0: f64, emf: f64, h: f64) -> (Span, f64) {
        let load = |i: f64| self.load(i);
        // At i = 0 the current leaves in the direction of the EMF.
        let first_load = load(if i0 != 0.0 { i0 } else { emf });
        let (r_i, l) = (self.gen.r_i, self.gen.l);
        let whole = rl_circuit::span(i0, emf, r_i + first_load, l, h);
        let second_load = load(emf);
        if whole.i * i0 >= 0.0 || second_load == first_load {
            return (whole, first_load * whole.i2_integral);
        }
        let t_zero = rl_circuit::time_to_zero(i0, emf, r_i + first_load, l).min(h);
        let a = rl_circuit::span(i0, emf, r_i + first_load, l, t_zero);
        let b = rl_circuit::span(0.0, emf, r_i + second_load, l, h - t_zero);
        let span = Span { i: b.i, charge: a.charge + b.charge, i2_integral: a.i2_integral + b.i2_integral };
        (span, first_load * a.i2_integral + second_load * b.i2_integral)
    }

    /// Write I_gen, U_gen = R·i, P_elec = R·i² and omega_gen.
    pub fn write(&self, io: &mut Io, omega: f64, i: f64) {
        let r = self.load(i);
        io.i_gen = i;
        io.u_gen = r * i;
        io.p_elec = r * i * i;
        io.omega_gen = omega;
    }
}

/// A rigid converter ω = G·v driving the generator (paper 001 eq. (14),
/// paper 003 eqs. (2)–(4)): `F = f_mech + (G/η)·kt·i`, where `f_mech` [N]
/// is the current-independent part (viscous damping, friction) at v. The
/// converter's rigid inertia is not in F: it is the model's `m_eq`, which
/// the vehicle carries in its mass matrix. The state is the generator
/// current, `io.i_gen`: `L di/dt = ke·G·v − (R_i + R)·i` (paper 001
/// eq. (8)). Over a step with v held the EMF is constant and this loop
/// linear: it is solved exactly, split at the one possible zero crossing
/// of the current where the diode circuit switches the load. Exact at any
/// h, no sub-steps.
pub struct Rigid {
    pub gen: DcGenerator,
    pub gear: Transmission,
    /// Current-independent force [N] at the present velocity
    pub f_mech: f64,
}

impl Rigid {
    fn force(&self, i: f64) -> f64 {
        self.f_mech + self.gear.force(self.gen.torque(i))
    }

    /// Advance the current over `h`, add the energies and write the
    /// outputs at the end.
    pub fn step(&self, h: f64, io: &mut Io) {
        let emf = self.gen.emf(self.gear.omega(io.v));
        let (span, e_load) = DiodeLoad::new(&self.gen, io).exact_span(io.i_gen, emf, h);
        // F is linear in i, so ∫F·v dt is F at the mean current times v·h.
        io.e_mech += self.force(span.charge / h) * io.v * h;
        io.e_elec += e_load;
        self.write(io, span.i);
    }

    /// F and the electrical outputs for current `i`, by its sign.
    pub fn write(&self, io: &mut Io, i: f64) {
        io.f = self.force(i);
        DiodeLoad::new(&self.gen, io).write(io, self.gear.omega(io.v), i);
    }

    /// F and the electrical outputs at the present current, on `side`.
    pub fn write_on(&self, io: &mut Io, side: Side) {
        io.f = self.force(io.i_gen);
        DiodeLoad::on(&self.gen, io, side).write(io, self.gear.omega(io.v), io.i_gen);
    }

    /// di/dt [A/s] at the present current and velocity, on `side`.
    pub fn rate(&self, io: &Io, side: Side) -> f64 {
        DiodeLoad::on(&self.gen, io, side).rates(self.gear.omega(io.v), io.i_gen).0
    }

    /// The side the current is on at the end of a step or at an event.
    pub fn side(&self, io: &Io) -> Side {
        Side::of(io.i_gen, self.gen.emf(self.gear.omega(io.v)))
    }

    /// The diode's event indicator.
    pub fn indicator(&self, io: &Io) -> f64 {
        DiodeLoad::new(&self.gen, io).indicator(io.i_gen)
    }
}

/// Rated limits of the generator (paper 003 Tables 1 and 6) and their
/// alarms (flag and one event each). The spec is the source of the defaults.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, Variables)]
#[variables(spec = &'static str)]
pub struct Limits {
    /// Maximum permissible speed [rad/s] (12 000 rpm for both Maxon generators)
    #[var(V::real("omega_max", "rad/s", "Maximum permissible generator speed (alarm above)")
        .parameter(400.0 * std::f64::consts::PI, spec)
        .display("rpm"))]
    pub omega_max: f64,
    /// Rated (maximum continuous) current [A]
    #[var(V::real("I_max", "A", "Rated/maximum generator current (alarm above)").parameter(1.38, spec))]
    pub i_max: f64,
    #[var(on => V::boolean("over_speed", "Generator speed above omega_max (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub over_speed: Alarm,
    #[var(on => V::boolean("over_current", "Generator current above I_max (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub over_current: Alarm,
}

/// The rows of [`Limits::indicators`].
pub const LIMIT_INDICATORS: [V; 2] = [
    V::real("z_over_speed", "rad/s", "Event indicator: generator speed less omega_max (over_speed switches at its zeros)"),
    V::real("z_over_current", "A", "Event indicator: generator current less I_max (over_current switches at its zeros)"),
];

impl Limits {
    pub fn check(&self) -> Result<(), String> {
        positive(&[("omega_max", self.omega_max), ("I_max", self.i_max)])
    }

    /// The event indicators of the two limits at speed ω [rad/s] and current i [A].
    pub fn indicators(&self, omega: f64, i: f64) -> [f64; 2] {
        [omega.abs() - self.omega_max, i.abs() - self.i_max]
    }

    /// Compare the end-of-step speed and current with the limits.
    pub fn update(&mut self, omega: f64, i: f64, notify: &mut dyn Notify) {
        let (w_max, i_max) = (self.omega_max, self.i_max);
        let rpm = 60.0 / (2.0 * std::f64::consts::PI);
        self.over_speed.update(omega.abs() > w_max, notify, || {
            format!(
                "generator speed {:.0} rpm exceeds its maximum {:.0} rpm (reported once; flag over_speed)",
                omega.abs() * rpm,
                w_max * rpm
            )
        });
        self.over_current.update(i.abs() > i_max, notify, || {
            format!("generator current {:.3} A exceeds its rated {:.3} A (reported once; flag over_current)", i.abs(), i_max)
        });
    }
}

/// Friction of paper 004 eq. (33) on the translational stage (piston side)
/// and on the rotating shaft (the screw of the ball-screw, the generator
/// pulley of the cable), switched on or off as a whole. The spec is the
/// assumed default torque levels [T_c, T_brk] [N·m] of that shaft.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, Variables)]
#[variables(spec = [f64; 2])]
pub struct Friction {
    /// Friction on (the closed forms of papers 003/004 hold with it off)
    #[var(V::boolean("friction_on", "Switch the Stribeck friction of paper 004 eq. (33) on")
        .parameter(0.0, "off: the closed forms and paper 004 Table 2 exclude friction"))]
    pub on: bool,
    /// Translational law [N] over the piston velocity [m/s]
    #[var(f_c => V::real("F_c", "N", "Coulomb friction of the translational stage (eq. 33)")
        .parameter(5.0, "assumed (paper 004 fits it, gives no value)")
        .min(0.0))]
    #[var(f_brk => V::real("F_brk", "N", "Breakaway friction of the translational stage (eq. 33)").parameter(8.0, "assumed").min(0.0))]
    #[var(get breakaway_velocity, set set_breakaway_velocity => V::real("v_brk", "m/s", "Breakaway velocity of the translational stage (eq. 33)")
        .parameter(0.01, "assumed")
        .min(0.0))]
    #[var(sigma => V::real("f_v", "N.s/m", "Viscous friction of the translational stage (eq. 33)").parameter(0.0, "assumed").min(0.0))]
    pub linear: Stribeck,
    /// Rotational law [N·m] over the shaft speed [rad/s]
    #[var(f_c => V::real("T_c", "N.m", "Coulomb friction torque on the rotating shaft (eq. 33)").parameter(spec[0], "assumed").min(0.0))]
    #[var(f_brk => V::real("T_brk", "N.m", "Breakaway friction torque on the rotating shaft (eq. 33)")
        .parameter(spec[1], "assumed")
        .min(0.0))]
    #[var(get breakaway_velocity, set set_breakaway_velocity => V::real("omega_brk", "rad/s", "Breakaway speed of the rotating shaft (eq. 33)")
        .parameter(1.0, "assumed")
        .min(0.0))]
    #[var(sigma => V::real("t_v", "N.m.s/rad", "Viscous friction on the rotating shaft (eq. 33)").parameter(0.0, "assumed").min(0.0))]
    pub rotary: Stribeck,
}

impl Friction {
    /// Translational friction force [N] at piston velocity v [m/s].
    pub fn force(&self, v: f64) -> f64 {
        if self.on {
            self.linear.force(v)
        } else {
            0.0
        }
    }

    /// Rotational friction torque [N·m] at shaft speed ω [rad/s].
    pub fn torque(&self, omega: f64) -> f64 {
        if self.on {
            self.rotary.force(omega)
        } else {
            0.0
        }
    }

    pub fn check(&self) -> Result<(), String> {
        self.linear.check("translational")?;
        self.rotary.check("rotational")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diode_circuit_routes_each_polarity_to_its_load() {
        let gen = DcGenerator { ke: 0.1, kt: 0.1, r_i: 1.0, l: 1e-3 };
        let io = Io { r_load: 9.0, r_load_compression: 4.0, ..Io::default() };
        let c = DiodeLoad::new(&gen, &io);
        assert_eq!(c.rates(0.0, 2.0), ((0.0 - 10.0 * 2.0) / 1e-3, 9.0 * 4.0));
        assert_eq!(c.rates(0.0, -2.0), ((0.0 + 5.0 * 2.0) / 1e-3, 4.0 * 4.0));
    }

    #[test]
    fn switched_off_friction_is_zero() {
        let law = Stribeck { f_c: 3.0, v_t: 1e-3, ..Default::default() };
        let mut f = Friction { on: false, linear: law, rotary: law };
        assert_eq!((f.force(0.5), f.torque(0.5)), (0.0, 0.0));
        f.on = true;
        assert_eq!((f.force(0.5), f.torque(-0.5)), (law.force(0.5), law.force(-0.5)));
    }
}
