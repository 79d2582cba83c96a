//! Pneumatic energy-harvesting absorber (Zakaria & Sahari, IJSRET 6(11),
//! 2017 — paper 002): a double-acting cylinder pumps air through check
//! valves into a receiver; a regulator feeds a vane air motor that drives a
//! DC generator. The paper gives only the static figures Q = A·v and
//! F = P·A (§III–IV); this is the dynamic model of its Fig. 2 circuit.
//!
//! Chamber 1 is the cap end (full bore A₁, grows in extension), chamber 2
//! the rod end (annulus A₂). Resisting force, positive in tension:
//! `F = A₂(p₂ − p_a) − A₁(p₁ − p_a) + F_seal(v) + c_p·v`.
//! States: p₁, p₂, p_r (polytropic chamber equation), motor speed ω,
//! generator current i, piston travel x, and the energy integrals.

use model_description::Variable as V;
use nalgebra::SVector;
use std::f64::consts::PI;

use super::load_step::{held_load, load_kick};
use crate::model::{Absorber, Alarm, Io, Notify, StepFailure, Variables};
use crate::physics::air_motor::VaneMotor;
use crate::physics::dc_generator::{DcGenerator, GeneratorSpec};
use crate::physics::diode::{self, load_for, load_on, Side};
use crate::physics::friction::Stribeck;
use crate::physics::pneumatic::{opening, Air, Iso6358, Polytrope, Regulator};
use crate::solver::{integrate_kicked, kept_tolerance, Control, OdeSystem};
use crate::validate::{non_negative, positive};

/// Number of states: [p₁, p₂, p_r, ω, i, x, E_mech, E_elec, E_loss, m_del].
const N: usize = 10;
/// The generator current's place among them.
const CURRENT: usize = 4;
/// States the right-hand side depends on (the rest are integrals).
const DYNAMIC: usize = 6;
/// Floor [Pa] under which pressures are not evaluated (never reached
/// physically: it only keeps the algebra finite on a rejected trial step).
const P_FLOOR: f64 = 1.0;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct Pneumatic {
    /// Bore D [m], JOUCOMATIC CIS 63 NA 100, paper 002 §III.
    #[var(V::real("D", "m", "Cylinder bore D (paper 002 section III)")
        .parameter(0.063, "paper 002 section III (JOUCOMATIC CIS 63 NA 100)")
        .display("mm"))]
    pub bore: f64,
    /// Rod diameter d [m] (ISO 15552 for a 63 mm bore), assumed.
    #[var(V::real("d", "m", "Rod diameter d")
        .parameter(0.020, "assumed: ISO 15552 rod of a 63 mm bore (docs/models/pneumatic.md, section 3)")
        .display("mm"))]
    pub rod: f64,
    /// Stroke s [m], paper 002 §III (CIS 63 NA 100).
    #[var(V::real("stroke", "m", "Cylinder stroke; x = 0 is mid stroke")
        .parameter(0.100, "paper 002 section III (CIS 63 NA 100)")
        .display("mm"))]
    pub stroke: f64,
    /// Dead length at each end l₀ [m]: dead volume A·l₀, assumed.
    #[var(V::real("l_dead", "m", "Dead length at each end (dead volume A*l_dead)")
        .parameter(0.002, "assumed: port and cushion volume (docs/models/pneumatic.md, section 3)")
        .display("mm"))]
    pub dead: f64,
    /// Receiver volume V_r [m³], assumed.
    #[var(V::real("V_r", "m3", "Receiver volume")
        .parameter(1e-3, "assumed: paper 002 gives no receiver size (docs/models/pneumatic.md, section 3)")
        .display("l"))]
    pub v_r: f64,
    /// Chamber polytropic index n [-].
    #[var(V::real("n", "1", "Polytropic index of the chambers")
        .parameter(1.2, "assumed: between isothermal and adiabatic (docs/models/pneumatic.md, section 3)")
        .range(1.0, 1.67))]
    pub n: f64,
    /// Receiver polytropic index n_r [-] (1: walls keep it at ambient temperature).
    #[var(V::real("n_r", "1", "Polytropic index of the receiver (1: walls keep it at ambient temperature)")
        .parameter(1.0, "assumed: residence time of seconds; isothermal motor air as in the motor calibration (docs/models/pneumatic.md, section 3.1)")
        .range(1.0, 1.67))]
    pub n_r: f64,
    /// Ambient pressure p_a [Pa] and temperature T_a [K].
    #[var(V::real("p_a", "Pa", "Ambient pressure").parameter(ATM, "standard atmosphere").display("bar"))]
    pub p_a: f64,
    #[var(V::real("T_a", "K", "Ambient temperature").parameter(293.15, "ISO 8778 reference"))]
    pub t_a: f64,
    /// Intake check valves (atmosphere → chamber), ISO 6358.
    #[var(c => V::real("C_intake", "m3/(s.Pa)", "ISO 6358 sonic conductance of each intake check valve").parameter(3e-8, VALVE).min(0.0))]
    #[var(b => V::real("b_intake", "1", "ISO 6358 critical pressure ratio of the intake valves").parameter(0.3, VALVE).range(0.0, 0.99))]
    pub intake: Iso6358,
    /// Delivery check valves (chamber → receiver), ISO 6358.
    #[var(c => V::real("C_delivery", "m3/(s.Pa)", "ISO 6358 sonic conductance of each delivery check valve")
        .parameter(3e-8, VALVE)
        .min(0.0))]
    #[var(b => V::real("b_delivery", "1", "ISO 6358 critical pressure ratio of the delivery valves")
        .parameter(0.3, VALVE)
        .range(0.0, 0.99))]
    pub delivery: Iso6358,
    /// Relief valve (receiver → atmosphere), ISO 6358 when fully open.
    #[var(c => V::real("C_relief", "m3/(s.Pa)", "ISO 6358 sonic conductance of the fully open relief valve")
        .parameter(3e-8, VALVE)
        .min(0.0))]
    #[var(b => V::real("b_relief", "1", "ISO 6358 critical pressure ratio of the relief valve").parameter(0.3, VALVE).range(0.0, 0.99))]
    pub relief: Iso6358,
    /// Relief cracking pressure p_relief [Pa] (absolute) and band to full opening [Pa].
    #[var(V::real("p_relief", "Pa", "Relief cracking pressure (absolute)")
        .parameter(6e5 + ATM, "assumed: 6 barg (paper 002 section VI)")
        .display("barg"))]
    pub p_relief: f64,
    #[var(V::real("dp_relief", "Pa", "Pressure rise from cracking to full relief opening").parameter(0.2e5, "assumed").display("bar"))]
    pub dp_relief: f64,
    /// Regulator to the air motor, set point 4.2 barg (paper 002 §VIII).
    #[var(p_set => V::real("p_set", "Pa", "Regulator set point (absolute)").parameter(4.2e5 + ATM, P2).display("barg"))]
    #[var(width => V::real("dp_reg", "Pa", "Width of the regulator's smooth min (droop band)")
        .parameter(0.1e5, "numerical choice")
        .display("bar"))]
    pub regulator: Regulator,
    /// Vane air motor, GAST 1AM class (paper 002 §VIII).
    #[var(d_m => V::real("D_m", "m3/rad", "Air-motor displacement").parameter(11.66e-6 / (2.0 * PI), CAL).display("cm3/rev"))]
    #[var(eta_m => V::real("eta_m", "1", "Air-motor mechanical (torque) efficiency").parameter(0.490, CAL).range(0.01, 1.0))]
    #[var(eta_v => V::real("eta_v", "1", "Air-motor volumetric efficiency")
        .parameter(0.8, "assumed: leakage of a small vane motor (docs/models/pneumatic.md, section 3.1)")
        .range(0.01, 1.0))]
    #[var(dp_start => V::real("dp_motor_start", "Pa", "Gauge pressure band over which the motor starts to take air")
        .parameter(5e3, "numerical choice")
        .display("bar"))]
    pub motor: VaneMotor,
    /// Motor bearing/vane friction beyond η_m [N·m], rotational Stribeck.
    #[var(f_c => V::real("T_c_motor", "N.m", "Coulomb friction of motor and generator beyond eta_m")
        .parameter(0.0, "none: eta_m is calibrated with it")
        .min(0.0))]
    #[var(sigma => V::real("b_motor", "N.m.s/rad", "Viscous friction of motor and generator beyond eta_m")
        .parameter(0.0, "none: eta_m is calibrated with it")
        .min(0.0))]
    #[var(v_t => V::real("omega_t", "rad/s", "Width of the motor friction's smooth sign").parameter(1.0, "numerical choice").min(0.0))]
    pub motor_friction: Stribeck,
    /// Rotor inertia of motor plus generator J [kg·m²].
    #[var(V::real("J", "kg.m2", "Rotor inertia of air motor plus generator").parameter(5e-5, GEN).display("g.cm2"))]
    pub j: f64,
    #[flatten(PNEUMATIC_GEN)]
    pub gen: DcGenerator,
    /// Piston and rod seal friction (paper 002 §V neglects it).
    #[var(f_c => V::real("F_c", "N", "Coulomb seal friction of piston and rod (smooth sign)")
        .parameter(0.0, "paper 002 section V: negligible")
        .min(0.0))]
    #[var(sigma => V::real("sigma_seal", "N.s/m", "Viscous seal friction").parameter(0.0, "paper 002 section V: negligible").min(0.0))]
    #[var(v_t => V::real("v_t", "m/s", "Width of the seal friction's smooth sign").parameter(1e-3, "numerical choice").min(0.0))]
    pub seal: Stribeck,
    /// Parallel passive damper c_p [N·s/m] (paper 002 §V configuration).
    #[var(V::real("c_p", "N.s/m", "Parallel passive damper beside the cylinder (paper 002 section V)")
        .parameter(0.0, "off by default")
        .min(0.0))]
    pub c_p: f64,
    /// Start with the receiver at the regulated pressure (else at ambient).
    #[var(V::boolean("start_charged", "Start with the receiver at the regulator set point (false: at ambient pressure)")
        .parameter(1.0, "user choice"))]
    pub start_charged: bool,
    /// Quantities reported at the end of the last step.
    #[var(p1 => V::real("p_1", "Pa", "Cap-end chamber pressure").output().display("barg").state(1e5, "der(p_1)", "Pa/s"))]
    #[var(p2 => V::real("p_2", "Pa", "Rod-end chamber pressure").output().display("barg").state(1e5, "der(p_2)", "Pa/s"))]
    #[var(p_r => V::real("p_receiver", "Pa", "Receiver pressure").output().display("barg").state(1e5, "der(p_receiver)", "Pa/s"))]
    #[var(p_motor => V::real("p_motor", "Pa", "Regulated air-motor inlet pressure").output().display("barg"))]
    #[var(omega => V::real("omega_motor", "rad/s", "Air-motor speed (coupled to the generator)")
        .output()
        .display("rpm")
        .state(10.0, "der(omega_motor)", "rad/s2"))]
    #[var(p_shaft => V::real("P_shaft", "W", "Air-motor shaft power into the generator").output())]
    #[var(mdot_delivered => V::real("mdot_delivered", "kg/s", "Air mass flow delivered to the receiver").output().display("g/s"))]
    #[var(q_free => V::real("Q_free", "m3/s", "Delivered flow as free air (ambient density)").output().display("l/s"))]
    #[var(q_swept => V::real("Q_swept", "m3/s", "Swept volume rate of the compressing chamber (paper 002 Q = A v)")
        .output()
        .display("l/s"))]
    #[var(m_delivered => V::real("m_delivered", "kg", "Air mass delivered to the receiver since start")
        .output()
        .display("g")
        .state(1e-3, "der(m_delivered)", "kg/s"))]
    #[var(e_stored => V::real("E_stored", "J", "Stored energy: available energy of chambers and receiver, rotor and inductor").output())]
    #[var(e_loss => V::real("E_loss", "J", "Energy lost since start (valves, regulator, motor, friction, windings, relief, damper, end stop)")
        .output()
        .state(1.0, "der(E_loss)", "W"))]
    pub out: Report,
    /// The piston rests on an end stop at the end of the last step (told once).
    #[var(on => V::boolean("end_stop", "Piston on an end stop, travel x at or beyond +-stroke/2 (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub end_stop: Alarm,
    /// Piston areas A₁ (cap end) and A₂ (rod end) [m²], from D and d.
    pub a1: f64,
    pub a2: f64,
    /// The side of the diode circuit that conducts (Model Exchange).
    side: Side,
    /// The load the generator current saw at the end of the last step [Ω]
    /// (0: no step yet).
    r_held: f64,
    ctrl: Control<N, DYNAMIC>,
}

/// What the model reports: its states (p₁, p₂, p_r, ω, the delivered mass
/// and the lost energy) and what follows from them.
#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Report {
    pub p1: f64,
    pub p2: f64,
    pub p_r: f64,
    pub p_motor: f64,
    pub omega: f64,
    pub mdot_delivered: f64,
    pub q_free: f64,
    pub q_swept: f64,
    pub p_shaft: f64,
    pub m_delivered: f64,
    pub e_stored: f64,
    pub e_loss: f64,
}

/// The ODE over one communication step, with the inputs held.
struct PneumaticOde<'a> {
    m: &'a Pneumatic,
    v: f64,
    r_pos: f64,
    r_neg: f64,
    /// The diode's side (Model Exchange, between events); None: by the
    /// current's sign, and the end stop by the travel (a step).
    side: Option<Side>,
}

impl Pneumatic {
    fn chamber_gas(&self) -> Polytrope {
        Polytrope { n: self.n, p_a: self.p_a, t_a: self.t_a }
    }

    fn receiver_gas(&self) -> Polytrope {
        Polytrope { n: self.n_r, p_a: self.p_a, t_a: self.t_a }
    }

    /// Piston position inside the stroke and its velocity: on the end
    /// stop (`stopped`) the piston rests.
    fn piston(&self, x: f64, v: f64, stopped: bool) -> (f64, f64) {
        let half = 0.5 * self.stroke;
        (x.clamp(-half, half), if stopped { 0.0 } else { v })
    }

    /// Whether the piston rests on an end stop at imposed travel x [m].
    fn on_end_stop(&self, x: f64) -> bool {
        let half = 0.5 * self.stroke;
        !(x > -half && x < half)
    }

    /// Chamber volumes V₁, V₂ [m³] at piston position x_p.
    fn volumes(&self, x_p: f64) -> (f64, f64) {
        let half = 0.5 * self.stroke;
        (self.a1 * (self.dead + half + x_p), self.a2 * (self.dead + half - x_p))
    }
}

/// The circuit at one state: pressures, flows, torques and forces, from
/// which the derivatives, losses and reportables follow.
struct AirPoint {
    /// Chambers 1, 2, the receiver and the motor inlet.
    air: [Air; 4],
    volumes: (f64, f64),
    dv: (f64, f64),
    v_p: f64,
    /// Intake and delivery flows of chambers 1 and 2 [kg/s].
    intake: (f64, f64),
    delivery: (f64, f64),
    relief: f64,
    mdot_motor: f64,
    torque: f64,
    t_fric: f64,
    omega: f64,
    i: f64,
    r: f64,
    f_gas: f64,
    f_seal: f64,
    force: f64,
}

impl PneumaticOde<'_> {
    /// The load generator current `i` sees [Ω].
    fn load(&self, i: f64) -> f64 {
        self.side.map_or_else(|| load_for(i, self.r_pos, self.r_neg), |side| load_on(side, self.r_pos, self.r_neg))
    }

    fn circuit(&self, y: &SVector<f64, N>) -> AirPoint {
        let m = self.m;
        let (gas, rgas, p_a) = (m.chamber_gas(), m.receiver_gas(), m.p_a);
        let (p1, p2, pr) = (y[0].max(P_FLOOR), y[1].max(P_FLOOR), y[2].max(P_FLOOR));
        let (omega, i) = (y[3], y[4]);
        // Model Exchange: the end stop is a discrete state, switched at the
        // events z_end_stop locates; a step tests the travel itself.
        let stopped = if self.side.is_some() { m.end_stop.on } else { m.on_end_stop(y[5]) };
        let (x_p, v_p) = m.piston(y[5], self.v, stopped);
        // Check valves: intake from the atmosphere, delivery to the receiver.
        let intake = (m.intake.mass_flow(p_a, p1, m.t_a), m.intake.mass_flow(p_a, p2, m.t_a));
        let (air1, air2, air_r) = (gas.at(p1), gas.at(p2), rgas.at(pr));
        let delivery = (m.delivery.mass_flow(p1, pr, air1.t), m.delivery.mass_flow(p2, pr, air2.t));
        let relief_open = opening(pr - m.p_relief, m.dp_relief);
        let relief = if relief_open > 0.0 { relief_open * m.relief.mass_flow(pr, p_a, air_r.t) } else { 0.0 };
        // Regulator and motor: throttling keeps the receiver's polytrope.
        let p_in = m.regulator.outlet(pr);
        let air_in = rgas.at(p_in);
        let f_gas = m.a2 * (p2 - p_a) - m.a1 * (p1 - p_a);
        let f_seal = m.seal.force(v_p);
        AirPoint {
            air: [air1, air2, air_r, air_in],
            volumes: m.volumes(x_p),
            dv: (m.a1 * v_p, -m.a2 * v_p),
            v_p,
            intake,
            delivery,
            relief,
            mdot_motor: m.motor.mass_flow(air_in.rho, omega, p_in - p_a),
            torque: m.motor.torque(p_in - p_a),
            t_fric: m.motor_friction.force(omega),
            omega,
            i,
            r: self.load(i),
            f_gas,
            f_seal,
            force: f_gas + f_seal + m.c_p * self.v,
        }
    }

    /// Sum of the component losses [W]. Each is a non-negative power of its
    /// own component, except the end stop's (work on the travel the piston
    /// cannot follow) and a generator with ke ≠ kt.
    fn losses(&self, c: &AirPoint) -> f64 {
        let (m, v) = (self.m, self.v);
        let [h1, h2, hr, h_in] = c.air.map(|a| a.h);
        let valves = -c.intake.0 * h1 - c.intake.1 * h2
            + c.delivery.0 * (h1 - hr)
            + c.delivery.1 * (h2 - hr)
            + c.relief * hr
            + c.mdot_motor * (hr - h_in);
        let motor = c.mdot_motor * h_in - c.torque * c.omega + c.t_fric * c.omega;
        let generator = m.gen.r_i * c.i * c.i + (m.gen.kt - m.gen.ke) * c.i * c.omega;
        let mechanical = c.f_seal * c.v_p + m.c_p * v * v + (c.f_gas + c.f_seal) * (v - c.v_p);
        valves + motor + generator + mechanical
    }

    fn derivatives(&self, c: &AirPoint) -> SVector<f64, N> {
        let m = self.m;
        let (gas, rgas) = (m.chamber_gas(), m.receiver_gas());
        let [air1, air2, air_r, _] = &c.air;
        let delivered = c.delivery.0 + c.delivery.1;
        SVector::<f64, N>::from([
            gas.dp_dt(air1, c.volumes.0, c.dv.0, c.intake.0 - c.delivery.0),
            gas.dp_dt(air2, c.volumes.1, c.dv.1, c.intake.1 - c.delivery.1),
            rgas.dp_dt(air_r, m.v_r, 0.0, delivered - c.mdot_motor - c.relief),
            (c.torque - c.t_fric - m.gen.torque(c.i)) / m.j,
            m.gen.di_dt(c.omega, c.i, c.r),
            self.v,
            c.force * self.v,
            c.r * c.i * c.i,
            self.losses(c),
            delivered,
        ])
    }

    /// Available energy of the air plus rotor and inductor energy [J].
    fn stored(&self, c: &AirPoint) -> f64 {
        let m = self.m;
        let (gas, rgas) = (m.chamber_gas(), m.receiver_gas());
        gas.energy(&c.air[0], c.volumes.0)
            + gas.energy(&c.air[1], c.volumes.1)
            + rgas.energy(&c.air[2], m.v_r)
            + 0.5 * m.j * c.omega * c.omega
            + 0.5 * m.gen.l * c.i * c.i
    }
}

/// Finite-difference scale of each dynamic state (the default's 1e-5 floor
/// is far below a pascal or a millimetre).
const FD_SCALE: [f64; DYNAMIC] = [1e3, 1e3, 1e3, 1.0, 1e-2, 1e-3];

impl OdeSystem<N, DYNAMIC> for PneumaticOde<'_> {
    fn rhs(&self, y: &SVector<f64, N>) -> SVector<f64, N> {
        self.derivatives(&self.circuit(y))
    }

    fn fd_scale(&self, j: usize) -> f64 {
        FD_SCALE[j]
    }

    /// The current's column: it enters only the generator's torque, its own
    /// loop equation, the electrical energy R·i² and the generator's losses
    /// R_i·i² + (k_t − k_e)·i·ω (the load kicks it).
    fn exact_column(&self, y: &SVector<f64, N>, j: usize) -> Option<SVector<f64, N>> {
        let (gen, omega, i) = (&self.m.gen, y[3], y[CURRENT]);
        let r = self.load(i);
        (j == CURRENT).then(|| {
            let mut column = SVector::<f64, N>::zeros();
            column[3] = -gen.kt / self.m.j;
            column[CURRENT] = -(gen.r_i + r) / gen.l;
            column[7] = 2.0 * r * i;
            column[8] = 2.0 * gen.r_i * i + (gen.kt - gen.ke) * omega;
            column
        })
    }
}

/// Absolute tolerances: pressures to 1 Pa, speed, current, travel, energy, mass.
const ATOL: SVector<f64, N> =
    SVector::<f64, N>::from_array_storage(nalgebra::ArrayStorage([[0.1, 0.1, 0.1, 1e-4, 1e-5, 1e-9, 1e-5, 1e-5, 1e-5, 1e-10]]));

impl Pneumatic {
    /// The ODE at the present inputs, the diode on `side` (None: by sign).
    fn step_system(&self, io: &Io, side: Option<Side>) -> PneumaticOde<'_> {
        PneumaticOde { m: self, v: io.v, r_pos: io.r_load, r_neg: io.r_load_compression, side }
    }

    /// The ODE's state with the piston at travel `x` [m].
    fn state_vector(&self, io: &Io, x: f64) -> SVector<f64, N> {
        let o = &self.out;
        SVector::<f64, N>::from([o.p1, o.p2, o.p_r, o.omega, io.i_gen, x, io.e_mech, io.e_elec, o.e_loss, o.m_delivered])
    }

    /// The outputs with the piston at travel `x` [m], the diode on `side`.
    fn set_outputs(&mut self, io: &mut Io, x: f64, side: Option<Side>) {
        let y = self.state_vector(io, x);
        let step = self.step_system(io, side);
        let c = step.circuit(&y);
        let delivered = c.delivery.0 + c.delivery.1;
        let report = Report {
            p1: y[0],
            p2: y[1],
            p_r: y[2],
            p_motor: c.air[3].p,
            omega: y[3],
            mdot_delivered: delivered,
            q_free: delivered / self.chamber_gas().rho_a(),
            q_swept: self.a1 * (-c.v_p).max(0.0) + self.a2 * c.v_p.max(0.0),
            p_shaft: (c.torque - c.t_fric) * c.omega,
            m_delivered: y[9],
            e_stored: step.stored(&c),
            e_loss: y[8],
        };
        (io.f, io.i_gen, io.u_gen, io.p_elec, io.omega_gen) = (c.force, c.i, c.r * c.i, c.r * c.i * c.i, c.omega);
        self.out = report;
    }

    fn check(&self) -> Result<(), String> {
        positive(&[
            ("D", self.bore),
            ("d", self.rod),
            ("stroke", self.stroke),
            ("l_dead", self.dead),
            ("V_r", self.v_r),
            ("p_a", self.p_a),
            ("T_a", self.t_a),
            ("J", self.j),
            ("dp_relief", self.dp_relief),
            ("dp_reg", self.regulator.width),
        ])?;
        non_negative(&[("c_p", self.c_p), ("F_c", self.seal.f_c), ("v_t", self.seal.v_t), ("T_c", self.motor_friction.f_c)])?;
        if self.rod >= self.bore {
            return Err(format!("rod diameter {} must be smaller than the bore {}", self.rod, self.bore));
        }
        for (name, n) in [("n", self.n), ("n_r", self.n_r)] {
            if !(1.0..=1.67).contains(&n) {
                return Err(format!("polytropic index {name} = {n} must be in [1, 1.67]"));
            }
        }
        if self.regulator.p_set <= self.p_a || self.p_relief <= self.p_a {
            return Err("regulator set point and relief pressure must be above ambient".into());
        }
        self.intake.check("intake valve")?;
        self.delivery.check("delivery valve")?;
        self.relief.check("relief valve")?;
        self.motor.check()?;
        self.gen.check()
    }

    /// Follow the end stop at the step's end travel `x1` [m]: x is linear
    /// in a step, so a step touches a stop only where it ends or where the
    /// step before ended.
    fn watch_end_stop(&mut self, x1: f64, notify: &mut dyn Notify) {
        let half = 0.5 * self.stroke;
        self.end_stop.update(self.on_end_stop(x1), notify, || {
            format!(
                "PneumaticEHSA: piston travel x = {x1:.4} m reached the end of the stroke (+-{half} m): the piston rests on its end stop, the extra travel does no work on the air (reported once; flag end_stop)"
            )
        });
    }
}

/// The row of the end stop's event indicator.
const END_STOP_INDICATOR: model_description::Variable = V::real(
    "z_end_stop",
    "m",
    "Event indicator: distance of the piston from the nearer end stop, stroke/2 - |x| (end_stop switches at its zeros)",
);

const P2: &str = "paper 002 section VIII";
const CAL: &str =
    "calibrated to paper 002 section VIII (GAST 1AM at 4.2 barg: 1000 rpm, 40 W, 1.25 l/s; docs/models/pneumatic.md, section 3.1)";
/// A ~50 W DC generator matched to the air motor (assumed).
const PNEUMATIC_GEN: GeneratorSpec = GeneratorSpec { defaults: [0.25, 0.25, 2.0, 2e-3], sources: [GEN; 4], names: ["R_i", "L"] };
const GEN: &str = "assumed: paper 002 names no generator (docs/models/pneumatic.md, section 3)";
const VALVE: &str = "assumed: 3/8 in check-valve class (docs/models/pneumatic.md, section 3)";
const ATM: f64 = 101_325.0;

impl Absorber for Pneumatic {
    const IDENTIFIER: &'static str = "PneumaticEHSA";
    const DESCRIPTION: &'static str =
        "Pneumatic energy-harvesting shock absorber: double-acting cylinder, receiver, regulator, vane air motor and DC generator (Zakaria & Sahari, IJSRET 2017)";
    const CURRENT_STATE: bool = true;
    const INDICATORS: &'static [model_description::Variable] = &[diode::INDICATOR, END_STOP_INDICATOR];

    fn initialize(&mut self, io: &mut Io) -> Result<(), String> {
        self.check()?;
        self.a1 = 0.25 * PI * self.bore * self.bore;
        self.a2 = 0.25 * PI * (self.bore * self.bore - self.rod * self.rod);
        let p_r = if self.start_charged { self.regulator.p_set } else { self.p_a };
        self.out = Report { p1: self.p_a, p2: self.p_a, p_r, ..Report::default() };
        io.i_gen = 0.0;
        (self.end_stop, self.side, self.r_held) = Default::default();
        self.ctrl = Control::default();
        self.set_outputs(io, io.x, None);
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        let mut y = self.state_vector(io, io.x);
        let mut ctrl = self.ctrl;
        let kick = load_kick(io, self.r_held, CURRENT);
        let result = integrate_kicked(&self.step_system(io, None), &mut y, h, &ATOL, &mut ctrl, kick);
        self.ctrl = ctrl;
        let o = &mut self.out;
        (o.p1, o.p2, o.p_r, o.omega, io.i_gen, io.e_mech, io.e_elec, o.e_loss, o.m_delivered) =
            (y[0], y[1], y[2], y[3], y[4], y[6], y[7], y[8], y[9]);
        self.watch_end_stop(y[5], notify);
        self.set_outputs(io, y[5], None);
        self.side = Side::of(io.i_gen, self.gen.emf(self.out.omega));
        self.r_held = held_load(io);
        result.map_err(|e| StepFailure { done: e.done, reason: e.cause.to_string() })
    }

    fn outputs(&mut self, io: &mut Io) {
        self.set_outputs(io, io.x, Some(self.side));
    }

    fn rates(&self, io: &Io, dx: &mut [f64]) {
        let d = self.step_system(io, Some(self.side)).rhs(&self.state_vector(io, io.x));
        dx.copy_from_slice(&[d[4], d[0], d[1], d[2], d[3], d[9], d[8]]);
    }

    fn indicators(&self, io: &Io, z: &mut [f64]) {
        z.copy_from_slice(&[diode::indicator(io.i_gen, io.r_load_compression), 0.5 * self.stroke - io.x.abs()]);
    }

    fn event(&mut self, io: &Io, notify: &mut dyn Notify) {
        self.watch_end_stop(io.x, notify);
        self.side = Side::of(io.i_gen, self.gen.emf(self.out.omega));
    }
    fn tolerance(&mut self, rtol: f64) -> Option<f64> {
        let kept = kept_tolerance(rtol);
        self.ctrl = Control::default().tolerance(kept);
        Some(kept)
    }

    fn reference(&mut self, rtol: f64) {
        self.ctrl = Control::default().reference(rtol);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Adapter, Heard};

    fn model() -> Adapter<Pneumatic> {
        let mut fmu = Adapter::<Pneumatic>::default();
        fmu.io.r_load = 15.135;
        fmu.initialize().unwrap();
        fmu
    }

    /// Sinusoid x = X sin(2πft) with mean |v| = 4Xf, stepped at h.
    fn run(fmu: &mut Adapter<Pneumatic>, amp: f64, f: f64, t_end: f64, h: f64, sink: &mut Heard) {
        let w = 2.0 * PI * f;
        let steps = (t_end / h).round() as usize;
        for k in 0..steps {
            fmu.io.v = amp * w * libm::cos(w * k as f64 * h);
            fmu.do_step(h, sink).unwrap();
        }
    }

    /// The current's closed-form column is the model's own: a central
    /// difference of the right-hand side (linear in i but for R·i², which a
    /// central difference takes exactly) on the road's operating point.
    #[test]
    fn the_current_column_is_the_central_difference() {
        let mut fmu = model();
        fmu.model.gen.ke = 0.9 * fmu.model.gen.kt;
        fmu.initialize().unwrap();
        run(&mut fmu, 0.02, 2.0, 0.3, 1e-3, &mut Heard::default());
        let ode = fmu.model.step_system(&fmu.io, None);
        let y = fmu.model.state_vector(&fmu.io, 0.0);
        assert!(y[CURRENT].abs() > 1e-3 && y[3].abs() > 1.0, "a running generator: {y}");
        let d = 1e-6 * y[CURRENT].abs();
        let (mut up, mut down) = (y, y);
        (up[CURRENT], down[CURRENT]) = (y[CURRENT] + d, y[CURRENT] - d);
        let numeric = (ode.rhs(&up) - ode.rhs(&down)) / (2.0 * d);
        let exact = ode.exact_column(&y, CURRENT).unwrap();
        for r in 0..N {
            assert!((exact[r] - numeric[r]).abs() <= 1e-7 * numeric[r].abs().max(1.0), "row {r}: {exact} against {numeric}");
        }
        assert_eq!(ode.exact_column(&y, 3), None);
    }

    #[test]
    fn geometry_matches_the_paper() {
        let fmu = model();
        assert!((fmu.model.a1 * 0.4 / 1.247e-3 - 1.0).abs() < 1e-3);
        assert!((fmu.model.a1 * 4.2e5 / 1309.0 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn energy_balances_and_pressures_stay_positive() {
        let mut fmu = Adapter::<Pneumatic>::default();
        fmu.io.r_load = 15.135;
        fmu.model.start_charged = false;
        fmu.model.seal.f_c = 20.0;
        fmu.model.c_p = 100.0;
        fmu.initialize().unwrap();
        let e0 = fmu.model.out.e_stored;
        let mut sink = Heard::default();
        run(&mut fmu, 0.045, 0.4 / (4.0 * 0.045), 1.0, 1e-3, &mut sink);
        let (io, out) = (fmu.io, fmu.model.out);
        let residual = io.e_mech - io.e_elec - (out.e_stored - e0) - out.e_loss;
        // Closes to 3.2e-6 of the work done.
        assert!(residual.abs() < 6e-6 * io.e_mech, "residual {residual} of {}", io.e_mech);
        assert!(out.p1 > 0.0 && out.p2 > 0.0 && out.p_r > fmu.model.p_a);
        assert!(sink.0.is_empty(), "{:?}", sink.0);
    }

    #[test]
    fn end_stop_flags_and_is_told_once_not_fatal() {
        // x = 0.08 sin(2πt) leaves the ±50 mm stroke twice a period.
        let mut fmu = model();
        let (mut sink, w, h) = (Heard::default(), 2.0 * PI, 1e-3);
        let mut seen = [false; 2];
        for k in 0..2000 {
            fmu.io.v = 0.08 * w * libm::cos(w * k as f64 * h);
            fmu.do_step(h, &mut sink).unwrap();
            let (on, x) = (fmu.model.end_stop.on, fmu.io.x.abs());
            assert!(if on { x > 0.0499 } else { x < 0.0501 }, "end_stop {on} at |x| = {x}");
            seen[on as usize] = true;
        }
        assert_eq!(seen, [true; 2]);
        assert_eq!(sink.0.len(), 1, "{:?}", sink.0);
        assert!(sink.0[0].contains("end stop"));
        assert!(fmu.io.f.is_finite() && fmu.model.out.p1 > 0.0);
    }

    /// Inside the stroke with ke = kt every loss path dissipates: the sum
    /// is ≥ 0 at any state (a simple LCG spreads the samples).
    #[test]
    fn losses_are_never_negative_inside_the_stroke() {
        let mut fmu = model();
        fmu.model.seal.f_c = 15.0;
        fmu.model.c_p = 50.0;
        fmu.model.motor_friction.f_c = 0.01;
        let mut seed = 12345u64;
        let mut rand = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let step = PneumaticOde { m: &fmu.model, v: 4.0 * rand() - 2.0, r_pos: 15.0, r_neg: 0.0, side: None };
            let y = SVector::<f64, N>::from([
                0.3e5 + 8e5 * rand(),
                0.3e5 + 8e5 * rand(),
                1e5 + 7e5 * rand(),
                300.0 * rand() - 20.0,
                4.0 * rand() - 1.0,
                0.099 * rand() - 0.0495,
                0.0,
                0.0,
                0.0,
                0.0,
            ]);
            let c = step.circuit(&y);
            assert!(step.losses(&c) >= 0.0, "{y:?}");
        }
    }
}
