//! Hydraulic energy-harvesting absorber (Wu & Xu, Math. Probl. Eng. 2020 —
//! paper 000): double-acting cylinder, hydraulic rectifier of two check
//! valves, accumulator, one-way hydraulic motor, permanent-magnet generator.
//!
//! The oil is incompressible except in one lumped volume V_h (rod-end
//! chamber, hose, motor inlet) with effective bulk modulus β: that volume's
//! pressure, the rotor speed ω and the generator current i are states, so
//! the rotor inertia J_g (eq. (10)) acts through the oil column instead of
//! through an estimated piston acceleration, and sharp reversals give finite
//! forces. Flows by stroke direction follow eqs. (1)–(6); the accumulator
//! eqs. (25)–(27); line eq. (23); valves eq. (24); motor eqs. (7)–(8);
//! generator eqs. (9)–(11). Quasi-statically the force is eq. (40) as
//! corrected in the doc. Pressures are absolute; the force uses gauge ones.
//! Paper "down" chamber = rod end; its F (extension negative) is −ours.

use model_description::{Variable as V, P_ATM};
use nalgebra::SVector;

use super::load_step::{held_load, load_kick};
use crate::model::{Absorber, Alarm, Io, Notify, StepFailure, Variables};
use crate::physics::dc_generator::{DcGenerator, GeneratorSpec};
use crate::physics::diode::{self, load_for, load_on, Side};
use crate::physics::friction::smooth_sign;
use crate::physics::gas::NearPolytrope;
use crate::physics::hydraulics::{laminar_line, smooth_max, CheckValve, Motor};
use crate::solver::{integrate_kicked, kept_tolerance, Control, OdeSystem};
use crate::validate::{non_negative, positive};

/// Width [Pa] of the cavitation floor at 0 Pa absolute (vapour/air release).
const CAVITATION_WIDTH: f64 = 5e3;
/// Accumulator limit stop: the gas volume never falls below this share of V0
/// (the separator bottoms out), reached smoothly over `GAS_WIDTH`·V0.
const GAS_MIN: f64 = 0.05;
const GAS_WIDTH: f64 = 0.01;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct Hydraulic {
    /// Cylinder bore D [m], paper 000 §4.4.
    #[var(V::real("D", "m", "Cylinder bore D (section 4.4)").parameter(0.05, "paper 000 section 4.4").display("mm"))]
    pub d_bore: f64,
    /// Piston-rod diameter d_rod [m], eqs. (20), (33).
    #[var(V::real("d_rod", "m", "Piston-rod diameter d_rod (eqs. 20, 33)").parameter(0.02, "assumed").display("mm"))]
    pub d_rod: f64,
    /// Hydraulic motor (q, η_v, η_m), eqs. (7)–(8).
    #[var(q => V::real("q", "m3/rad", "Motor displacement q (eq. 7), per radian; display per revolution")
        .parameter(1e-5 / std::f64::consts::TAU, "assumed (only ke/q is identifiable)")
        .display("cm3/rev"))]
    #[var(eta_v => V::real("eta_v", "1", "Motor volumetric efficiency eta_v (eq. 7)").parameter(0.95, "assumed").range(0.01, 1.0))]
    #[var(eta_m => V::real("eta_m", "1", "Motor mechanical efficiency eta_m (eq. 8)").parameter(0.92, "assumed").range(0.01, 1.0))]
    pub motor: Motor,
    /// Generator (ke, kt, R_in, L_in), eqs. (9)–(11).
    #[flatten(HYDRAULIC_GEN)]
    pub gen: DcGenerator,
    /// Motor plus generator rotor inertia J_g [kg·m²], eq. (10).
    #[var(V::real("J_g", "kg.m2", "Motor plus generator rotor inertia J_g (eq. 10)").parameter(2e-5, "assumed").display("g.cm2"))]
    pub j_g: f64,
    /// Oil density ρ [kg/m³], eq. (23).
    #[var(V::real("rho", "kg/m3", "Oil density rho (eq. 23)").parameter(870.0, "assumed (ISO VG46)"))]
    pub rho: f64,
    /// Oil kinematic viscosity ν [m²/s], eq. (23).
    #[var(V::real("nu", "m2/s", "Oil kinematic viscosity nu (eq. 23)").parameter(46e-6, "assumed (ISO VG46 at 40 degC)").display("mm2/s"))]
    pub nu: f64,
    /// Line bore d_pi [m], eq. (23).
    #[var(V::real("d_pi", "m", "Hydraulic line bore d_pi (eq. 23)").parameter(6e-3, "assumed").display("mm"))]
    pub d_pi: f64,
    /// Line length L_pi [m], eq. (23).
    #[var(V::real("L_pi", "m", "Hydraulic line length L_pi (eq. 23)").parameter(2.9898, CAL).min(0.0))]
    pub l_pi: f64,
    /// Accumulator gas pressure at x = 0, P0 [Pa absolute], eq. (25).
    #[var(V::real("P0", "Pa", "Accumulator gas pressure at x = 0, absolute (eq. 25)").parameter(1.4777e6 + P_ATM, CAL).display("barg"))]
    pub p0: f64,
    /// Accumulator gas volume at x = 0, V0 [m³], eq. (25).
    #[var(V::real("V0", "m3", "Accumulator gas volume at x = 0 (eq. 25)").parameter(0.25e-3, "assumed").display("l"))]
    pub v0: f64,
    /// Polytropic index n [-], eq. (25).
    #[var(V::real("n", "1", "Polytropic index of the accumulator gas (eq. 25)")
        .parameter(1.4, "assumed (adiabatic nitrogen)")
        .range(1.0, 2.0))]
    pub n_poly: f64,
    /// Check valve 1 (cap → rod end, compression), eq. (24).
    #[var(c_v => V::real("C_v1", "Pa/(m3/s)^(2/3)", "Check valve 1 coefficient, dp = C_v1 Q^(2/3) (eq. 24)")
        .parameter(1.0347e8, CAL)
        .min(0.0))]
    pub valve1: CheckValve,
    /// Check valve 2 (accumulator node → cap end, extension), eq. (24).
    #[var(c_v => V::real("C_v2", "Pa/(m3/s)^(2/3)", "Check valve 2 coefficient, dp = C_v2 Q^(2/3) (eq. 24)")
        .parameter(3.6434e7, CAL)
        .min(0.0))]
    pub valve2: CheckValve,
    /// Effective bulk modulus of oil and hose β [Pa].
    #[var(V::real("beta", "Pa", "Effective bulk modulus of oil and hose in V_h")
        .parameter(1e9, "assumed (oil 1.5 GPa softened by the hose)")
        .display("MPa"))]
    pub beta: f64,
    /// Lumped compliant volume V_h (rod-end chamber, hose, motor inlet) [m³].
    #[var(V::real("V_h", "m3", "Compliant volume: rod-end chamber, hose and motor inlet")
        .parameter(1.8e-4, "assumed (annulus x 60 mm + 6 mm x 3 m hose)")
        .display("l")
        .min(1e-6))]
    pub v_h: f64,
    /// Velocity scale v_ε [m/s] below which the rectifier's valves turn linear.
    #[var(V::real("v_eps", "m/s", "Velocity below which the check valves turn linear (smooth rectifier)")
        .parameter(1e-3, "numerical choice")
        .display("mm/s"))]
    pub v_eps: f64,
    /// Line coefficient k_pi [Pa/(m³/s)], eq. (23); calculated.
    #[var(V::real("k_pi", "Pa/(m3/s)", "Line loss coefficient 128 rho nu L_pi/(pi d_pi^4) (eq. 23)").calculated())]
    pub k_pi: f64,
    /// Outputs: accumulator, rod-end and cap-end pressures [Pa absolute],
    /// motor flow [m³/s], accumulator gas volume [m³].
    #[var(V::real("p_acc", "Pa", "Accumulator pressure P_t, absolute (eq. 27)").output().display("bar"))]
    pub p_acc: f64,
    #[var(V::real("p_rod", "Pa", "Rod-end chamber pressure (P_down), absolute").output().display("bar"))]
    pub p_rod: f64,
    #[var(V::real("p_cap", "Pa", "Cap-end chamber pressure (P_up), absolute").output().display("bar"))]
    pub p_cap: f64,
    #[var(V::real("Q_motor", "m3/s", "Flow through the hydraulic motor (eq. 7)").output().display("l/min"))]
    pub q_motor: f64,
    #[var(V::real("V_gas", "m3", "Accumulator gas volume (eq. 26)").output().display("l"))]
    pub v_gas: f64,
    /// Physical limits at the end of the last step, each told once.
    #[var(on => V::boolean("gas_limit", "Accumulator gas volume at its limit stop, 5 % of V0 (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub gas_limit: Alarm,
    #[var(on => V::boolean("cavitation_rod", "Rod-end pressure held at the cavitation floor, 0 Pa absolute (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub cavitation_rod: Alarm,
    #[var(on => V::boolean("cavitation_cap", "Cap-end pressure held at the cavitation floor, 0 Pa absolute (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub cavitation_cap: Alarm,
    /// States: rod-volume pressure before the cavitation floor [Pa
    /// absolute] and rotor speed ω [rad/s] (and the generator current, `I_gen`).
    #[var(V::real("p_lin", "Pa", "Pressure of the compliant rod-end volume before the cavitation floor, absolute: a continuous state")
        .display("bar")
        .state(1e5, "der(p_lin)", "Pa/s"))]
    pub p_lin: f64,
    #[var(V::real("omega", "rad/s", "Motor and generator speed (omega_gen): a continuous state").display("rpm").state(10.0, "der(omega)", "rad/s2"))]
    pub omega: f64,
    /// The side of the diode circuit that conducts (Model Exchange).
    side: Side,
    /// The load the generator current saw at the end of the last step [Ω]
    /// (0: no step yet).
    r_held: f64,
    ctrl: Control<6, 4>,
}

/// Piston areas [m²]: full face A_g, rod A_r, annulus A_c = A_g − A_r.
#[derive(Clone, Copy)]
struct Areas {
    g: f64,
    r: f64,
    c: f64,
}

/// The circuit at one state and velocity.
struct HydraulicPoint {
    /// Rod-volume pressure before the cavitation floor [Pa absolute].
    p_lin: f64,
    /// Gas volume before the limit stop [m³].
    v_raw: f64,
    v_gas: f64,
    p_acc: f64,
    p_rod: f64,
    /// Cap-end pressure before the cavitation floor [Pa absolute].
    p_cap_raw: f64,
    p_cap: f64,
    q_motor: f64,
    force: f64,
}

/// What the rectifier does at one piston velocity v (held over a step, so
/// worked out once per step, not per evaluation of the right-hand side).
struct Rectifier {
    v: f64,
    /// Share of the extension path, 0.5·(1 + tanh(v/v_ε)): the blend that
    /// keeps the force smooth through v = 0.
    extension: f64,
    /// Pressure drops over check valves 2 and 1 at the flow A_g·v [Pa], eq. (24).
    dp_valve2: f64,
    dp_valve1: f64,
    /// Oil displaced into the rod-end volume [m³/s].
    displaced: f64,
}

/// The ODE over one communication step: y = [x, p_lin, ω, i, E_elec, E_mech].
struct HydraulicOde<'a> {
    m: &'a Hydraulic,
    rectifier: &'a Rectifier,
    /// The accumulator's polytrope near the step's start.
    gas: NearPolytrope,
    r_pos: f64,
    r_neg: f64,
    /// The diode's side (Model Exchange, between events); None: by the current's sign.
    side: Option<Side>,
}

impl Hydraulic {
    fn areas(&self) -> Areas {
        let quarter_pi = std::f64::consts::FRAC_PI_4;
        let (g, r) = (quarter_pi * self.d_bore * self.d_bore, quarter_pi * self.d_rod * self.d_rod);
        Areas { g, r, c: g - r }
    }

    /// Oil displaced into the rod-end volume by the piston [m³/s]: the
    /// annulus in extension (eq. 1), in compression the rod (eq. 5, valve 1
    /// refills the annulus from the cap end, eq. 4).
    fn displaced(&self, v: f64) -> f64 {
        let a = self.areas();
        if v >= 0.0 {
            a.c * v
        } else {
            -a.r * v
        }
    }

    /// Cap end: fed through valve 2 from the accumulator node in extension
    /// (eq. 37), or feeding valve 1 into the rod end in compression
    /// (eq. 39); both valves pass A_g·|v| (eqs. 3, 4).
    fn rectifier(&self, v: f64) -> Rectifier {
        let a = self.areas();
        let factor = CheckValve::flow_factor(a.g * v, a.g * self.v_eps);
        Rectifier {
            v,
            extension: 0.5 * (1.0 + smooth_sign(v, self.v_eps)),
            dp_valve2: self.valve2.pressure_drop_with(a.g * v, factor),
            dp_valve1: self.valve1.pressure_drop_with(a.g * v, factor),
            displaced: self.displaced(v),
        }
    }

    /// Accumulator gas volume before and after its limit stop [m³], eqs.
    /// (25)–(27): it gives oil in extension (eq. 26), less what the
    /// compliant volume has stored beyond its start (mass conservation; 0.1 %
    /// of V0 at most).
    fn gas_volume(&self, a: &Areas, x: f64, p_lin: f64) -> (f64, f64) {
        let v_raw = self.v0 + a.r * x + self.v_h / self.beta * (p_lin - self.p0);
        (v_raw, smooth_max(v_raw, GAS_MIN * self.v0, GAS_WIDTH * self.v0))
    }

    /// The accumulator's polytrope near its state at travel `x` and
    /// rod-volume pressure `p_lin`.
    fn gas_near(&self, x: f64, p_lin: f64) -> NearPolytrope {
        NearPolytrope::through(self.p0, self.v0, self.gas_volume(&self.areas(), x, p_lin).1, self.n_poly)
    }

    fn circuit(&self, x: f64, p_lin: f64, omega: f64, rect: &Rectifier, gas: &NearPolytrope) -> HydraulicPoint {
        let a = self.areas();
        let (v_raw, v_gas) = self.gas_volume(&a, x, p_lin);
        let p_acc = gas.pressure(v_gas);
        let p_rod = smooth_max(p_lin, 0.0, CAVITATION_WIDTH);
        let (p_ext, p_comp) = (p_acc - rect.dp_valve2, p_rod - rect.dp_valve1);
        let p_cap_raw = rect.extension * p_ext + (1.0 - rect.extension) * p_comp;
        let p_cap = smooth_max(p_cap_raw, 0.0, CAVITATION_WIDTH);
        // F = A_c·P_down − A_g·P_up in gauge pressure (eq. 40's first line),
        // which is tension-positive; atmosphere acts on the rod's end.
        let force = a.c * p_rod - a.g * p_cap + a.r * P_ATM;
        HydraulicPoint { p_lin, v_raw, v_gas, p_acc, p_rod, p_cap_raw, p_cap, q_motor: self.motor.flow(omega), force }
    }
}

impl OdeSystem<6, 4> for HydraulicOde<'_> {
    fn rhs(&self, y: &SVector<f64, 6>) -> SVector<f64, 6> {
        let m = self.m;
        let (x, p_lin, omega, i) = (y[0], y[1], y[2], y[3]);
        let c = m.circuit(x, p_lin, omega, self.rectifier, &self.gas);
        // Line and motor in series from the rod-end volume to the
        // accumulator node A: P_down = P_t + ΔP_pi + ΔP_pu (eqs. 36, 38).
        let dp_motor = c.p_rod - c.p_acc - m.k_pi * c.q_motor;
        let domega = (m.motor.torque(dp_motor, omega) - m.gen.torque(i)) / m.j_g;
        let r = self.load(i);
        let di = m.gen.di_dt(omega, i, r);
        let dp_lin = m.beta / m.v_h * (self.rectifier.displaced - c.q_motor);
        SVector::<f64, 6>::from([self.rectifier.v, dp_lin, domega, di, r * i * i, c.force * self.rectifier.v])
    }

    /// The current's column: it enters only the generator's torque, its
    /// own loop equation and the electrical energy R·i² (the load kicks it).
    fn exact_column(&self, y: &SVector<f64, 6>, j: usize) -> Option<SVector<f64, 6>> {
        let (gen, i) = (&self.m.gen, y[3]);
        let r = self.load(i);
        (j == 3).then(|| SVector::<f64, 6>::new(0.0, 0.0, -gen.kt / self.m.j_g, -(gen.r_i + r) / gen.l, 2.0 * r * i, 0.0))
    }
}

impl HydraulicOde<'_> {
    /// The load generator current `i` sees [Ω].
    fn load(&self, i: f64) -> f64 {
        self.side.map_or_else(|| load_for(i, self.r_pos, self.r_neg), |side| load_on(side, self.r_pos, self.r_neg))
    }
}

/// Tolerances per sub-step: 1e-5 relative; 0.1 µm; 1 kPa (2 N on the
/// piston face, ~0.03 % of the peak force); 0.1 rad/s; 0.1 mA (the 30 µs
/// loop after each input step: 1 mA steps over it and lets F deviate by
/// 0.035 % of its peak between h and h/20); 10 mJ; 10 mJ. The integration
/// error of F is 2.1e-5 relative RMS on the bench's road at 1 ms against a
/// 1e-10 reference run (docs/models/hydraulic.md, "Integration").
const RTOL: f64 = 1e-5;
const ATOL: SVector<f64, 6> = SVector::<f64, 6>::new(1e-7, 1e3, 1e-1, 1e-4, 1e-2, 1e-2);

impl Hydraulic {
    /// Write the outputs at the stored state and piston travel `io.x`, the
    /// diode circuit on `side` (None: by the current's sign); the circuit
    /// there, for the limit checks.
    fn set_outputs(&mut self, io: &mut Io, rect: &Rectifier, side: Option<Side>) -> HydraulicPoint {
        let c = self.circuit(io.x, self.p_lin, self.omega, rect, &self.gas_near(io.x, self.p_lin));
        (self.p_acc, self.p_rod, self.p_cap, self.q_motor, self.v_gas) = (c.p_acc, c.p_rod, c.p_cap, c.q_motor, c.v_gas);
        let i = io.i_gen;
        let r = side.map_or_else(|| load_for(i, io.r_load, io.r_load_compression), |side| load_on(side, io.r_load, io.r_load_compression));
        io.f = c.force;
        io.u_gen = r * i;
        io.p_elec = r * i * i;
        io.omega_gen = self.omega;
        c
    }

    /// The ODE at the present inputs and state, the diode on `side` (None:
    /// by sign).
    fn ode<'a>(&'a self, io: &Io, rectifier: &'a Rectifier, side: Option<Side>) -> HydraulicOde<'a> {
        let gas = self.gas_near(io.x, self.p_lin);
        HydraulicOde { m: self, rectifier, gas, r_pos: io.r_load, r_neg: io.r_load_compression, side }
    }

    /// Follow each physical limit at the end-of-step circuit `c` (before
    /// the smooth floors): the flags, and one event each the first time.
    fn report_limits(&mut self, c: &HydraulicPoint, notify: &mut dyn Notify) {
        self.gas_limit.update(c.v_raw < GAS_MIN * self.v0, notify, || {
            "accumulator gas volume reached its limit stop (5 % of V0): piston pushed too far into compression (reported once; flag gas_limit)".into()
        });
        self.cavitation_rod.update(c.p_lin < 0.0, notify, || {
            "cavitation at the rod end: pressure held at 0 Pa absolute while the rotor overruns the oil flow (reported once; flag cavitation_rod)".into()
        });
        self.cavitation_cap.update(c.p_cap_raw < 0.0, notify, || {
            "cavitation at the cap end: check valve 2 cannot refill it, pressure held at 0 Pa absolute (reported once; flag cavitation_cap)".into()
        });
    }

    fn check(&self) -> Result<(), String> {
        self.gen.check()?;
        self.motor.check()?;
        positive(&[
            ("D", self.d_bore),
            ("d_rod", self.d_rod),
            ("J_g", self.j_g),
            ("rho", self.rho),
            ("nu", self.nu),
            ("d_pi", self.d_pi),
            ("P0", self.p0),
            ("V0", self.v0),
            ("beta", self.beta),
            ("V_h", self.v_h),
            ("v_eps", self.v_eps),
        ])?;
        non_negative(&[("L_pi", self.l_pi), ("C_v1", self.valve1.c_v), ("C_v2", self.valve2.c_v)])?;
        if self.d_rod >= self.d_bore {
            return Err(format!("rod diameter {} m must be smaller than the bore {} m", self.d_rod, self.d_bore));
        }
        if !(self.n_poly >= 1.0 && self.n_poly <= 2.0) {
            return Err(format!("polytropic index n = {} must be in [1, 2]", self.n_poly));
        }
        Ok(())
    }
}

/// The rows of the limits' event indicators (each flag switches at its indicator's zeros).
const GAS_INDICATOR: model_description::Variable =
    V::real("z_gas_limit", "m3", "Event indicator: accumulator gas volume less its limit stop (gas_limit switches at its zeros)");
const ROD_INDICATOR: model_description::Variable = V::real(
    "z_cavitation_rod",
    "Pa",
    "Event indicator: rod-end pressure before the cavitation floor (cavitation_rod switches at its zeros)",
);
const CAP_INDICATOR: model_description::Variable = V::real(
    "z_cavitation_cap",
    "Pa",
    "Event indicator: cap-end pressure before the cavitation floor (cavitation_cap switches at its zeros)",
);

const CAL: &str = "calibrated to paper 000 sections 4.1, 4.4 and conclusion 3 (docs/models/hydraulic.md, section 4.1)";
/// Generator of paper 000: ke, kt and R_in calibrated, L_in assumed.
const HYDRAULIC_GEN: GeneratorSpec =
    GeneratorSpec { defaults: [0.39954, 0.39954, 13.204, 2e-3], sources: [CAL, CAL, CAL, "assumed"], names: ["R_in", "L_in"] };

impl Absorber for Hydraulic {
    const IDENTIFIER: &'static str = "HydraulicEHSA";
    const DESCRIPTION: &'static str =
        "Hydraulic energy-harvesting shock absorber with check-valve rectifier, accumulator, motor and generator (Wu & Xu, 2020)";
    const CURRENT_STATE: bool = true;
    const INDICATORS: &'static [model_description::Variable] = &[diode::INDICATOR, GAS_INDICATOR, ROD_INDICATOR, CAP_INDICATOR];

    fn initialize(&mut self, io: &mut Io) -> Result<(), String> {
        self.check()?;
        self.k_pi = laminar_line(self.rho, self.nu, self.l_pi, self.d_pi);
        // At rest every chamber is at the accumulator pressure.
        (self.p_lin, self.omega, io.i_gen) = (self.p0, 0.0, 0.0);
        (self.gas_limit, self.cavitation_rod, self.cavitation_cap, self.side, self.r_held) = Default::default();
        self.ctrl = Control::with_rtol(RTOL);
        self.set_outputs(io, &self.rectifier(io.v), None);
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        let mut y = SVector::<f64, 6>::from([io.x, self.p_lin, self.omega, io.i_gen, io.e_elec, io.e_mech]);
        let mut ctrl = self.ctrl;
        let rectifier = self.rectifier(io.v);
        // y[3] is the generator current.
        let kick = load_kick(io, self.r_held, 3);
        let result = integrate_kicked(&self.ode(io, &rectifier, None), &mut y, h, &ATOL, &mut ctrl, kick);
        self.ctrl = ctrl;
        (self.p_lin, self.omega, io.i_gen, io.e_elec, io.e_mech) = (y[1], y[2], y[3], y[4], y[5]);
        // Outputs at the end of the step: the adapter advances io.x afterwards.
        let x_start = io.x;
        io.x = y[0];
        let c = self.set_outputs(io, &rectifier, None);
        self.report_limits(&c, notify);
        self.side = Side::of(io.i_gen, self.gen.emf(self.omega));
        self.r_held = held_load(io);
        io.x = x_start;
        result.map_err(|e| StepFailure { done: e.done, reason: e.cause.to_string() })
    }

    fn outputs(&mut self, io: &mut Io) {
        self.set_outputs(io, &self.rectifier(io.v), Some(self.side));
    }

    fn rates(&self, io: &Io, dx: &mut [f64]) {
        let rectifier = self.rectifier(io.v);
        let y = SVector::<f64, 6>::from([io.x, self.p_lin, self.omega, io.i_gen, io.e_elec, io.e_mech]);
        let d = self.ode(io, &rectifier, Some(self.side)).rhs(&y);
        dx.copy_from_slice(&[d[3], d[1], d[2]]);
    }

    fn indicators(&self, io: &Io, z: &mut [f64]) {
        let c = self.circuit(io.x, self.p_lin, self.omega, &self.rectifier(io.v), &self.gas_near(io.x, self.p_lin));
        z.copy_from_slice(&[diode::indicator(io.i_gen, io.r_load_compression), c.v_raw - GAS_MIN * self.v0, c.p_lin, c.p_cap_raw]);
    }

    fn event(&mut self, io: &Io, notify: &mut dyn Notify) {
        let c = self.circuit(io.x, self.p_lin, self.omega, &self.rectifier(io.v), &self.gas_near(io.x, self.p_lin));
        self.report_limits(&c, notify);
        self.side = Side::of(io.i_gen, self.gen.emf(self.omega));
    }
    fn tolerance(&mut self, rtol: f64) -> Option<f64> {
        let kept = kept_tolerance(rtol);
        self.ctrl = Control::with_rtol(RTOL).tolerance(kept);
        Some(kept)
    }

    fn reference(&mut self, rtol: f64) {
        self.ctrl = Control::with_rtol(RTOL).reference(rtol);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Adapter, Heard};

    fn started(r_load: f64) -> Adapter<Hydraulic> {
        let mut fmu = Adapter::<Hydraulic>::default();
        fmu.io.r_load = r_load;
        fmu.initialize().unwrap();
        fmu
    }

    /// Force samples at the end of each step for v(t) held over `hold`.
    fn run(fmu: &mut Adapter<Hydraulic>, v: impl Fn(f64) -> f64, t_end: f64, h: f64, hold: f64) -> Vec<f64> {
        let n = (t_end / h).round() as usize;
        let mut log = Heard::default();
        (0..n)
            .map(|k| {
                let t = k as f64 * h;
                fmu.io.v = v((t / hold + 1e-6).floor() * hold);
                fmu.do_step(h, &mut log).unwrap();
                fmu.io.f
            })
            .collect()
    }

    /// The current's closed-form column is the model's own: a central
    /// difference of the right-hand side (linear in i but for R·i², which a
    /// central difference takes exactly) in steady extension and compression.
    #[test]
    fn the_current_column_is_the_central_difference() {
        for v in [0.19, -0.19] {
            let mut fmu = started(10.0);
            run(&mut fmu, |_| v, 0.1, 1e-3, 1e-3);
            let rectifier = fmu.model.rectifier(v);
            let ode = fmu.model.ode(&fmu.io, &rectifier, None);
            let io = &fmu.io;
            let y = SVector::<f64, 6>::from([io.x, fmu.model.p_lin, fmu.model.omega, io.i_gen, io.e_elec, io.e_mech]);
            assert!(y[3].abs() > 1e-2, "a running generator: {y}");
            let d = 1e-6 * y[3].abs();
            let (mut up, mut down) = (y, y);
            (up[3], down[3]) = (y[3] + d, y[3] - d);
            let numeric = (ode.rhs(&up) - ode.rhs(&down)) / (2.0 * d);
            let exact = ode.exact_column(&y, 3).unwrap();
            for r in 0..6 {
                assert!((exact[r] - numeric[r]).abs() <= 1e-7 * numeric[r].abs().max(1.0), "v = {v}, row {r}: {exact} against {numeric}");
            }
            assert_eq!(ode.exact_column(&y, 2), None);
        }
    }

    #[test]
    fn at_rest_the_gas_pushes_the_rod_out() {
        let fmu = started(30.0);
        let a_r = std::f64::consts::FRAC_PI_4 * 0.02 * 0.02;
        assert!((fmu.io.f + a_r * 1.4777e6).abs() < 1e-6, "{}", fmu.io.f);
        let m = &fmu.model;
        assert!((m.p_rod - m.p0).abs() < 1e-6 && (m.p_acc - m.p0).abs() < 1e-6 && (m.p_cap - m.p0).abs() < 1e-6);
    }

    #[test]
    fn uniform_extension_settles_on_eqs_7_to_15_and_23() {
        let mut fmu = started(10.0);
        let v = 0.19;
        run(&mut fmu, |_| v, 0.2, 1e-3, 1e-3);
        let m = &fmu.model;
        let a = m.areas();
        let q = a.c * v;
        let k_pc = m.gen.ke * m.gen.kt * m.motor.eta_v / (m.motor.q * m.motor.q * m.motor.eta_m * (m.gen.r_i + 10.0));
        // Not exact: the accumulator pressure falls as the gas expands, and
        // V_h/β·dp/dt of the flow goes into the compliant volume (3e-4).
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        assert!(rel(m.omega, m.motor.speed(q)) < 5e-4, "eq. (7): {}", rel(m.omega, m.motor.speed(q)));
        assert!(rel(fmu.io.i_gen, m.gen.ke * m.omega / (m.gen.r_i + 10.0)) < 1e-5, "eq. (11)");
        let dp = m.p_rod - m.p_acc;
        assert!(rel(dp, (m.k_pi + k_pc) * q) < 5e-4, "eqs. (15), (23): {}", rel(dp, (m.k_pi + k_pc) * q));
        // Valve 2 feeds the cap end from the accumulator node, eq. (37).
        let dp_v2 = m.p_acc - m.p_cap;
        assert!((dp_v2 / (m.valve2.c_v * libm::pow(a.g * v, 2.0 / 3.0)) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn tight_tolerance_reference_within_1_4e_4_of_the_peak_at_every_step() {
        // Sharp ±0.5 m/s reversals every 0.1 s, then a 1.655 Hz, ±50 mm sine;
        // the reference holds the same input and integrates with rtol 1e-10.
        let v = |t: f64| {
            if t < 0.4 {
                if (t / 0.1).floor() as i64 % 2 == 0 {
                    0.5
                } else {
                    -0.5
                }
            } else {
                0.05 * 2.0 * std::f64::consts::PI * 1.655 * libm::cos(2.0 * std::f64::consts::PI * 1.655 * t)
            }
        };
        for h in [1e-4, 1e-3, 2e-2] {
            let mut fmu = started(53.0);
            let f = run(&mut fmu, v, 1.0, h, h);
            let mut reference = started(53.0);
            reference.model.ctrl.rtol = 1e-10;
            let sub = 10;
            let f_ref = run(&mut reference, v, 1.0, h / sub as f64, h);
            let peak = f_ref.iter().fold(0.0f64, |p, x| p.max(x.abs()));
            let err = f.iter().enumerate().map(|(k, x)| (x - f_ref[(k + 1) * sub - 1]).abs()).fold(0.0, f64::max);
            eprintln!("h = {h}: error {err:.3} N of peak {peak:.0} N");
            // At most 7.0e-5 of the peak (h = 1 ms; 2.2e-5 at 0.1 ms, 2.0e-5 at 20 ms).
            assert!(err < 1.4e-4 * peak, "h = {h}: error {err} N of peak {peak} N");
        }
    }

    #[test]
    fn limits_flag_and_are_reported_once() {
        let mut fmu = started(30.0);
        let mut log = Heard::default();
        fmu.io.v = -0.5;
        for _ in 0..2000 {
            fmu.do_step(1e-3, &mut log).unwrap();
        }
        let m = &fmu.model;
        assert!(m.v_gas > 0.0 && fmu.io.f.is_finite());
        assert!(m.gas_limit.on && !m.cavitation_rod.on && !m.cavitation_cap.on);
        assert_eq!(log.0.len(), 1, "{:?}", log.0);
        assert!(log.0[0].contains("limit stop"));
        fmu.io.v = 0.5; // back to x = -0.7 m: the stop is near -0.8 m (-0.76 m plus the oil's compliance)
        for _ in 0..600 {
            fmu.do_step(1e-3, &mut log).unwrap();
        }
        assert!(!fmu.model.gas_limit.on, "the flag follows the limit");
    }

    #[test]
    fn unphysical_parameters_are_refused() {
        let mut fmu = Adapter::<Hydraulic>::default();
        fmu.model.d_rod = 0.06;
        assert!(fmu.initialize().unwrap_err().contains("rod diameter"));
        let mut fmu = Adapter::<Hydraulic>::default();
        fmu.model.j_g = 0.0;
        assert!(fmu.initialize().unwrap_err().contains("J_g"));
    }
}
