//! Rack–pinion electromagnetic absorber (Li, Zuo et al., IEEE TVT 2013 —
//! paper 001): rack and pinion, bevel and planetary gears, DC generator.
//!
//! Kinematics are rigid: ω_gen = G·v with G = k_g/r. The generator current
//! is the state (`L di/dt = ke·G·v − (R_i + R)·i`, eqs. (6)–(8)); the force
//! is eq. (14) with the current instead of its steady value and without its
//! inertial term: `F = (G/η_g)·kt·i + k_v·v + F_fr(v)`. The inertia
//! `m_eq = (J_g + J_m·k_g²/η_g)/r² + m_rc` (eq. (15)) is the calculated
//! parameter `m_eq`, which the vehicle carries in its mass matrix (eq. (14)'s
//! full force is F + m_eq·dv/dt). The paper's x > 0 is also extension; its
//! force is the driving force on the absorber, which is our resisting
//! force: no sign change.
//!
//! Over a communication step v is held, so the loop equation is linear
//! with constant coefficients: the shared rigid drive ([`Rigid`], with
//! [`crate::physics::rl_circuit`]) solves it exactly, split at the one
//! possible zero crossing of the current where the diode circuit switches
//! the load. Exact at any h, and ~3000× fewer instructions than ROS2
//! sub-stepping at rtol 1e-6 (docs/speed.md). In Model Exchange the host
//! integrates the same loop equation; the diode's switch is an event.

use model_description::Variable as V;

use super::electromagnetic::Rigid;
use crate::model::{Absorber, Io, Notify, StepFailure, Variables};
use crate::physics::dc_generator::{DcGenerator, GeneratorSpec};
use crate::physics::diode::{self, Side};
use crate::physics::friction::Stribeck;
use crate::physics::transmission::Transmission;
use crate::validate::{non_negative, positive};

const MAXON: &str = "Maxon 218010, paper 003 Table 2";
const FIGS: &str = "calibrated to paper 001 Figs. 13-14 (docs/models/rack_pinion.md, section 3.1)";

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct RackPinion {
    /// Overall gear transmission G = k_g/r [rad/m] and efficiency η_g, eq. (14).
    #[var(ratio => V::real("G", "rad/m", "Overall transmission G = k_g/r, rotor angle per piston travel (eq. 14)").parameter(2753.0, FIGS))]
    #[var(efficiency => V::real("eta_g", "1", "Overall gear efficiency eta_g (eq. 14)").parameter(0.781, FIGS).range(0.01, 1.0))]
    pub gear: Transmission,
    /// Overall gear ratio k_g [-], paper 001 §II-C.
    #[var(V::real("k_g", "1", "Overall gear ratio pinion to rotor k_g (sets r = k_g/G)").parameter(50.0, "paper 001 section II-C"))]
    pub k_g: f64,
    /// Gear-train inertia at the pinion shaft J_g [kg·m²], eq. (15).
    #[var(V::real("J_g", "kg.m2", "Gear-train inertia at the pinion shaft J_g (eq. 15)")
        .parameter(2e-5, "assumed")
        .display("g.cm2")
        .min(0.0))]
    pub j_g: f64,
    /// Generator rotor inertia J_m [kg·m²], paper 003 Table 1.
    #[var(V::real("J_m", "kg.m2", "Generator rotor inertia J_m (eq. 15)").parameter(1.21e-5, MAXON).display("g.cm2").min(0.0))]
    pub j_m: f64,
    /// Rack plus moving casing mass m_r + m_c [kg], eq. (15).
    #[var(V::real("m_rc", "kg", "Rack plus moving casing mass m_r + m_c (eq. 15)").parameter(1.5, "assumed").min(0.0))]
    pub m_rc: f64,
    /// Viscous damping between the cylinders k_v [N·s/m], eq. (14).
    #[var(V::real("k_v", "N.s/m", "Viscous damping between the cylinders k_v (eq. 14)")
        .parameter(0.0, "calibration needs none (paper 001 Fig. 13)")
        .min(0.0))]
    pub k_v: f64,
    /// Generator (ke, kt, R_i, L), Maxon 218010, paper 003 Table 1.
    #[flatten(GeneratorSpec::MAXON_218010)]
    pub gen: DcGenerator,
    /// Seal friction (off by default; paper 001 reports it small).
    #[var(f_c => V::real("F_c", "N", "Coulomb seal friction (smooth sign)")
        .parameter(0.0, "off by default: paper 001 reports small dry friction")
        .min(0.0))]
    #[var(v_t => V::real("v_t", "m/s", "Width of the friction's smooth sign").parameter(1e-3, "numerical choice").min(0.0))]
    pub friction: Stribeck,
    /// Equivalent mass m_eq [kg], eq. (15); calculated.
    #[var(V::real("m_eq", "kg", "Rigid inertia at the piston (J_g + J_m k_g^2/eta_g)/r^2 + m_rc (eq. 15): not in F, the vehicle carries it")
        .calculated())]
    pub m_eq: f64,
    /// The side of the diode circuit that conducts (Model Exchange).
    side: Side,
}

impl RackPinion {
    /// The part of the force [N] of eq. (14) that does not depend on the
    /// current: viscous damping and friction (the inertia is the
    /// vehicle's). Held over a step, so computed once per step.
    fn mechanical_force(&self, io: &Io) -> f64 {
        self.k_v * io.v + self.friction.force(io.v)
    }

    /// The shared exact rigid drive for this step's inputs.
    fn drive(&self, io: &Io) -> Rigid {
        Rigid { gen: self.gen, gear: self.gear, f_mech: self.mechanical_force(io) }
    }
}

impl Absorber for RackPinion {
    const IDENTIFIER: &'static str = "RackPinionEHSA";
    const DESCRIPTION: &'static str = "Rack-pinion electromagnetic energy-harvesting shock absorber (Li, Zuo et al., IEEE TVT 2013)";
    const CURRENT_STATE: bool = true;
    const INDICATORS: &'static [model_description::Variable] = &[diode::INDICATOR];

    fn initialize(&mut self, io: &mut Io) -> Result<(), String> {
        self.gen.check()?;
        self.gear.check()?;
        positive(&[("k_g", self.k_g)])?;
        non_negative(&[("J_g", self.j_g), ("J_m", self.j_m), ("m_rc", self.m_rc), ("k_v", self.k_v)])?;
        let r = self.k_g / self.gear.ratio;
        self.m_eq = (self.j_g + self.j_m * self.k_g * self.k_g / self.gear.efficiency) / (r * r) + self.m_rc;
        let drive = self.drive(io);
        drive.write(io, 0.0);
        self.side = drive.side(io);
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        let drive = self.drive(io);
        drive.step(h, io);
        self.side = drive.side(io);
        Ok(())
    }

    fn outputs(&mut self, io: &mut Io) {
        self.drive(io).write_on(io, self.side);
    }

    fn rates(&self, io: &Io, dx: &mut [f64]) {
        dx[0] = self.drive(io).rate(io, self.side);
    }

    fn indicators(&self, io: &Io, z: &mut [f64]) {
        z[0] = self.drive(io).indicator(io);
    }

    fn event(&mut self, io: &Io, _notify: &mut dyn Notify) {
        self.side = self.drive(io).side(io);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Adapter, Heard};

    fn model(r_i: f64, r_load: f64, r_compression: f64) -> Adapter<RackPinion> {
        let mut fmu = Adapter::<RackPinion>::default();
        fmu.model.gen.r_i = r_i;
        (fmu.io.r_load, fmu.io.r_load_compression) = (r_load, r_compression);
        fmu.initialize().unwrap();
        fmu
    }

    #[test]
    fn energy_balances_through_diode_switching() {
        // Massless and without internal resistance: η·E_mech = E_elec + L·i²/2
        // (all the generator power reaches a load or the inductance),
        // whatever the zero crossings and load switches did within the steps.
        let mut fmu = model(0.0, 30.0, 4.0);
        (fmu.model.j_g, fmu.model.j_m, fmu.model.m_rc) = (0.0, 0.0, 0.0);
        fmu.initialize().unwrap();
        let mut crossings = 0;
        for k in 0..3000 {
            let i_before = fmu.io.i_gen;
            fmu.io.v = 0.2 * libm::sin(k as f64 * 0.013) + 0.05 * libm::sin(k as f64 * 0.21);
            fmu.do_step(1e-3, &mut Heard::default()).unwrap();
            crossings += (i_before * fmu.io.i_gen < 0.0) as usize;
        }
        let m = &fmu.model;
        let i = fmu.io.i_gen;
        let balance = m.gear.efficiency * fmu.io.e_mech - fmu.io.e_elec - 0.5 * m.gen.l * i * i;
        assert!(crossings > 10, "the test must exercise the diode switch ({crossings} crossings)");
        assert!(balance.abs() < 1e-9 * fmu.io.e_elec, "{balance} J of {} J", fmu.io.e_elec);
    }

    #[test]
    fn extreme_inputs_give_finite_outputs() {
        for (v, r, rc, h) in [
            (50.0, 0.0, 0.0, 1e-3),
            (-50.0, 1e12, 0.0, 1e-12),
            (50.0, 1e-9, 1e9, 100.0),
            (1e-300, 30.0, 5.0, 1e-3),
            (-50.0, 0.0, 1e-300, 1.0),
        ] {
            let mut fmu = model(6.6, r, rc);
            for sign in [1.0, -1.0, 1.0] {
                fmu.io.v = sign * v;
                fmu.do_step(h, &mut Heard::default()).unwrap();
                let io = fmu.io;
                assert!([io.f, io.p_elec, io.u_gen, io.i_gen, io.e_elec, io.e_mech].iter().all(|x| x.is_finite()), "{io:?}");
            }
        }
    }

    #[test]
    fn steady_force_is_the_eq_16_damping() {
        let mut fmu = Adapter::<RackPinion>::default();
        fmu.io.r_load = 30.0;
        fmu.io.v = 0.1;
        let (mut m, mut io) = (fmu.model.clone(), fmu.io);
        m.initialize(&mut io).unwrap();
        for _ in 0..100 {
            m.step(1e-3, &mut io, &mut Heard::default()).unwrap();
        }
        let c_eq = 2753.0 * 2753.0 * 0.137 * 0.137 / (0.781 * (6.6 + 30.0));
        assert!((io.f / 0.1 - c_eq).abs() < 1e-6 * c_eq, "{} vs {c_eq}", io.f / 0.1);
        // 4976 N·s/m: paper 001 Fig. 13 gives about 5000 at 30 Ω (0.47 % apart).
        assert!((c_eq - 5000.0).abs() < 0.009 * 5000.0, "{c_eq}");
    }

    #[test]
    fn m_eq_is_eq_15() {
        let mut fmu = Adapter::<RackPinion>::default();
        let (mut m, mut io) = (fmu.model.clone(), fmu.io);
        m.initialize(&mut io).unwrap();
        fmu.model = m;
        let r = 50.0 / 2753.0;
        let expected = (2e-5 + 1.21e-5 * 2500.0 / 0.781) / (r * r) + 1.5;
        assert!((fmu.model.m_eq - expected).abs() < 1e-9 * expected);
        assert!((fmu.model.m_eq - 119.0).abs() < 1.0, "docs/models/rack_pinion.md, section 6: m_eq ≈ 119 kg");
    }
}
