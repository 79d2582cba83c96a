//! Ball-screw electromagnetic absorber BS-EHSA (Bowen, Viñolas,
//! Olazagoitia et al., Energies 2020 — paper 003 §3, eqs. (2)–(7)).
//!
//! The nut turns the screw and the generator rotor rigidly: ω = G·v with
//! G = 1/τ [rad/m] for a lead τ [m/rad] (eq. (4)). The energy balance
//! eq. (2) with the generator eq. (3) gives, with the current as a state,
//! `F = (G/η_bs)·(kt·i + T_fr(ω)) + F_fr(v)`, eqs. (6)–(7) the steady
//! response of the current. Eq. (5)'s mass term G²(J_m + J_s)/η_bs·a is
//! not in F: it is the calculated parameter `m_eq`, which the vehicle
//! carries in its mass matrix. The paper's x and F_a are positive in
//! extension: no sign change. With v held over a step the current's loop
//! is linear: the shared rigid drive solves it exactly (diode switch
//! included); in Model Exchange the host integrates the same loop, the
//! diode's switch and the generator limits being events.

use model_description::{Value, Variable as V};

use super::electromagnetic::{Friction, Limits, Rigid, LIMIT_INDICATORS, MAXON_136210, TABLE_5};
use crate::model::{Absorber, Design, Io, Notify, StepFailure, Variables};
use crate::physics::dc_generator::{DcGenerator, GeneratorSpec};
use crate::physics::diode::{self, Side};
use crate::physics::transmission::Transmission;
use crate::validate::{non_negative, positive};

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct BallScrew {
    /// Screw lead τ [m/rad] (5 mm/rev), paper 003 Table 2.
    #[var(V::real("tau", "m/rad", "Screw lead tau: piston travel per screw angle (eq. 4)")
        .parameter(LEAD, "paper 003 Table 2 (5 mm/rev)")
        .display("mm/rev")
        .min(1e-6))]
    pub tau: f64,
    /// Ball-screw efficiency η_bs [-], eq. (2); not given in the paper.
    #[var(V::real("eta_bs", "1", "Ball-screw efficiency eta_bs (eq. 2)")
        .parameter(0.9, "assumed: paper 003 gives none (typical 0.85-0.95)")
        .range(0.01, 1.0))]
    pub eta_bs: f64,
    /// Generator rotor inertia J_m [kg·m²], paper 003 Table 2.
    #[var(V::real("J_m", "kg.m2", "Generator rotor inertia J_m (eq. 3)").parameter(1.21e-5, "paper 003 Table 2").display("g.cm2").min(0.0))]
    pub j_m: f64,
    /// Screw inertia J_s [kg·m²], paper 003 Table 2.
    #[var(V::real("J_s", "kg.m2", "Screw inertia J_s (eq. 2)").parameter(1.8e-5, "paper 003 Table 2").display("g.cm2").min(0.0))]
    pub j_s: f64,
    /// Equivalent mass m_eq [kg], eq. (5); calculated.
    #[var(V::real("m_eq", "kg", "Rigid inertia at the piston G^2 (J_m + J_s)/eta_bs (eq. 5): not in F, the vehicle carries it").calculated())]
    pub m_eq: f64,
    /// Generator (ke, kt, R_i, L), Maxon 218010, paper 003 Table 1.
    #[flatten(GeneratorSpec::MAXON_218010)]
    pub gen: DcGenerator,
    /// Rated speed and current of the generator, with their alarms.
    #[flatten(MAXON)]
    pub limits: Limits,
    /// Nut friction (translational) and screw-shaft friction (rotational), eq. (33) of paper 004.
    #[flatten([2e-3, 3e-3])]
    pub friction: Friction,
    /// Screw as a transmission G = 1/τ, η_bs; derived.
    pub screw: Transmission,
    /// The side of the diode circuit that conducts (Model Exchange).
    side: Side,
}

impl BallScrew {
    /// The shared exact rigid drive for this step's inputs: its friction
    /// depends on the held velocity only.
    fn drive(&self, io: &Io) -> Rigid {
        let friction = self.friction.force(io.v) + self.screw.force(self.friction.torque(self.screw.omega(io.v)));
        Rigid { gen: self.gen, gear: self.screw, f_mech: friction }
    }

    /// The discrete states (the diode's side, the limit flags) at the
    /// present current, by `drive` at the present velocity: the end of a
    /// step reuses the step's own.
    fn settle(&mut self, drive: &Rigid, io: &Io, notify: &mut dyn Notify) {
        self.side = drive.side(io);
        self.limits.update(io.omega_gen, io.i_gen, notify);
    }
}

const MAXON: &str = "Maxon 218010, paper 003 Table 1";
/// 5 mm/rev as m/rad.
const LEAD: f64 = 5e-3 / (2.0 * std::f64::consts::PI);

/// Paper 003 Table 5: the Focus design, 3.5 mm/rev with the Maxon 136210,
/// and the Twizy design, 6 mm/rev with the default Maxon 218010 (their very
/// low extension damping reproduced as printed).
const DESIGNS: &[Design] = &[
    Design {
        name: "DesignFocus",
        car: "focus",
        source: TABLE_5,
        values: &[
            &[
                ("tau", Value::Real(3.5e-3 / (2.0 * std::f64::consts::PI))),
                ("R_load", Value::Real(1000.0)),
                ("R_load_compression", Value::Real(0.6)),
            ],
            MAXON_136210,
        ],
    },
    Design {
        name: "DesignTwizy",
        car: "twizy",
        source: TABLE_5,
        values: &[&[
            ("tau", Value::Real(6.0e-3 / (2.0 * std::f64::consts::PI))),
            ("R_load", Value::Real(1300.0)),
            ("R_load_compression", Value::Real(3.0)),
        ]],
    },
];

impl Absorber for BallScrew {
    const IDENTIFIER: &'static str = "BallScrewEHSA";
    const DESCRIPTION: &'static str = "Ball-screw electromagnetic energy-harvesting shock absorber BS-EHSA (Bowen et al., Energies 2020)";
    const DESIGNS: &'static [Design] = DESIGNS;
    const CURRENT_STATE: bool = true;
    const INDICATORS: &'static [model_description::Variable] = &[diode::INDICATOR, LIMIT_INDICATORS[0], LIMIT_INDICATORS[1]];

    fn initialize(&mut self, io: &mut Io) -> Result<(), String> {
        self.gen.check()?;
        self.limits.check()?;
        self.friction.check()?;
        positive(&[("tau", self.tau)])?;
        non_negative(&[("J_m", self.j_m), ("J_s", self.j_s)])?;
        self.screw = Transmission { ratio: 1.0 / self.tau, efficiency: self.eta_bs };
        self.screw.check()?;
        self.m_eq = self.screw.reflected_mass(self.j_m + self.j_s);
        let drive = self.drive(io);
        drive.write(io, 0.0);
        self.side = drive.side(io);
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        let drive = self.drive(io);
        drive.step(h, io);
        self.settle(&drive, io, notify);
        Ok(())
    }

    fn outputs(&mut self, io: &mut Io) {
        self.drive(io).write_on(io, self.side);
    }

    fn rates(&self, io: &Io, dx: &mut [f64]) {
        dx[0] = self.drive(io).rate(io, self.side);
    }

    fn indicators(&self, io: &Io, z: &mut [f64]) {
        let [speed, current] = self.limits.indicators(io.omega_gen, io.i_gen);
        z.copy_from_slice(&[self.drive(io).indicator(io), speed, current]);
    }

    fn event(&mut self, io: &Io, notify: &mut dyn Notify) {
        self.settle(&self.drive(io), io, notify);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Adapter, Heard};

    #[test]
    fn closed_form_mass_and_steady_damping() {
        let mut fmu = Adapter::<BallScrew>::default();
        fmu.io.r_load = 15.0;
        fmu.io.v = 0.1;
        fmu.initialize().unwrap();
        // Check values of docs/models/ball_screw.md, section 6: m_eq = 52.81 kg; c_eq(15 Ω) = 1524.6 N·s/m.
        // Met to their printed digits: 52.8133 kg, 1524.63 N·s/m.
        assert!((fmu.model.m_eq - 52.81).abs() < 0.0067, "{}", fmu.model.m_eq);
        let mut q = Heard::default();
        for _ in 0..100 {
            fmu.do_step(1e-3, &mut q).unwrap();
        }
        assert!((fmu.io.f / 0.1 - 1524.6).abs() < 0.06, "{}", fmu.io.f / 0.1);
        assert!(q.0.is_empty(), "{:?}", q.0);
    }

    #[test]
    fn over_speed_is_told_once_and_flags() {
        let mut fmu = Adapter::<BallScrew>::default();
        fmu.io.v = 1.1; // 1.1 m/s · 1257 rad/m = 1382 rad/s > 12 000 rpm
        fmu.initialize().unwrap();
        let mut q = Heard::default();
        for _ in 0..5 {
            fmu.do_step(1e-3, &mut q).unwrap();
        }
        assert!(fmu.model.limits.over_speed.on);
        assert_eq!(q.0.len(), 2, "speed and current each once: {:?}", q.0);
        fmu.io.v = 0.01;
        fmu.do_step(1e-3, &mut q).unwrap();
        assert!(!fmu.model.limits.over_speed.on);
    }
}
