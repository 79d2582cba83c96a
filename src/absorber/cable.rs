//! Cable-drive electromagnetic absorber CD-EHSA (Bowen, Viñolas,
//! Olazagoitia, Echávarri — paper 004 §III eqs. (4)–(31); paper 003 §4).
//!
//! The piston's skate pulls a pretensioned steel cable wound on the
//! generator pulley (radius R_pg); on its shaft a band pulley (k_pt = 2)
//! drives a multiplier (k_mu = 5) and the generator. The cable is a real
//! compliance (k_c, c_c, eqs. (6)–(7)) between the piston x and the
//! pulley-side travel x₁ = R_pg·θ_pg (eq. (11)); the core behind it is
//! rigid: `m*·dv₁/dt = F_c − (G/η)·kt·i − T_fr(v₁/R_pg)/(η_pg·R_pg)` with
//! `F_c = k_c·(x − x₁) + c_c·(v − v₁)`, G = k_mu·k_pt/R_pg and
//! η = η_pt1·η_pg·η_pt2·η_mu. m* follows from the energy balance of each
//! stage, eqs. (5), (12)–(14) (see `m_star`); the printed eq. (24)/(26)
//! differs from it (`m_star_printed`). The paper's x and F_a are positive
//! in extension: no sign change.
//!
//! With friction off (the default) the drive is linear between diode
//! switches: for the held velocity its step is exact. A held load steps by
//! the matrix exponential of [stretch, v₁, i, v] (`solver::Propagator`,
//! cached per step size and load); a load commanded anew at every step,
//! and a step in which the current changes sign between two different
//! loads (split where it crosses zero), by the eigenvalues of the drive
//! (`solver::Modes`). Friction on and the reference runs integrate with the
//! shared stiff integrator (ROS34PW2).

use model_description::{Value, Variable as V};
use nalgebra::{SMatrix, SVector};

use super::electromagnetic::{DiodeLoad, Friction, Limits, LIMIT_INDICATORS, MAXON_136210, TABLE_5};
use crate::model::{Absorber, Alarm, Design, Io, Notify, StepFailure, Variables};
use crate::physics::dc_generator::{DcGenerator, GeneratorSpec};
use crate::physics::diode::{self, load_on, Side};
use crate::physics::transmission::Transmission;
use crate::solver::{integrate, kept_tolerance, Control, Modes, OdeSystem, Propagator, SolveError, Span};
use crate::validate::{non_negative, positive};

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct Cable {
    /// Generator pulley radius R_pg [m], paper 004 Table 1.
    #[var(V::real("R_pg", "m", "Generator pulley radius R_pg (eq. 11)").parameter(0.01, T1).display("mm"))]
    pub r_pg: f64,
    /// Band-pulley transmission ratio k_pt = R_pt1/R_pt2 [-], eq. (19).
    #[var(V::real("k_pt", "1", "Band-pulley transmission ratio k_pt (eq. 19)").parameter(2.0, T1))]
    pub k_pt: f64,
    /// Multiplier ratio k_mu [-], eq. (18).
    #[var(V::real("k_mu", "1", "Multiplier ratio k_mu (eq. 18)").parameter(5.0, T1))]
    pub k_mu: f64,
    /// Inertias J_pt1, J_pt2, J_pg, J_mu, J_m [kg·m²], paper 004 Table 1.
    #[var(V::real("J_pt1", "kg.m2", "Inertia of the first (large) band pulley J_pt1").parameter(2.33e-5, T1).display("g.cm2").min(0.0))]
    pub j_pt1: f64,
    #[var(V::real("J_pt2", "kg.m2", "Inertia of the second (small) band pulley J_pt2").parameter(8.23e-7, T1).display("g.cm2").min(0.0))]
    pub j_pt2: f64,
    #[var(V::real("J_pg", "kg.m2", "Inertia of the generator pulley J_pg").parameter(8.1e-6, T1).display("g.cm2").min(0.0))]
    pub j_pg: f64,
    #[var(V::real("J_mu", "kg.m2", "Inertia of the multiplier J_mu (turns at (k_mu - 1) times its input, eq. 14)")
        .parameter(1e-5, T1)
        .display("g.cm2")
        .min(0.0))]
    pub j_mu: f64,
    #[var(V::real("J_m", "kg.m2", "Generator rotor inertia J_m").parameter(1.21e-5, T1).display("g.cm2").min(0.0))]
    pub j_m: f64,
    /// Stage efficiencies η_pt1, η_pg, η_pt2, η_mu [-], eqs. (5), (12)–(14).
    #[var(V::real("eta_pt1", "1", "Efficiency of the first band pulley (eq. 12)").parameter(ETA, ETA_SRC).range(0.01, 1.0))]
    pub eta_pt1: f64,
    #[var(V::real("eta_pg", "1", "Efficiency of the cable on the generator pulley (eq. 5)").parameter(ETA, ETA_SRC).range(0.01, 1.0))]
    pub eta_pg: f64,
    #[var(V::real("eta_pt2", "1", "Efficiency of the second band pulley (eq. 13)").parameter(ETA, ETA_SRC).range(0.01, 1.0))]
    pub eta_pt2: f64,
    #[var(V::real("eta_mu", "1", "Efficiency of the multiplier (eq. 14)").parameter(ETA, ETA_SRC).range(0.01, 1.0))]
    pub eta_mu: f64,
    /// Cable stiffness k_c [N/m] and damping c_c [N·s/m], eqs. (6)–(7).
    #[var(V::real("k_c", "N/m", "Cable stiffness k_c (eqs. 6-7)").parameter(1.104e6, T1).display("kN/m"))]
    pub k_c: f64,
    #[var(V::real("c_c", "N.s/m", "Cable damping c_c (eqs. 6-7)").parameter(100.0, T1).min(0.0))]
    pub c_c: f64,
    /// Cable pretension T_p [N], friction coefficient μ [-] and wrap angle θ_s2 [rad], eqs. (2)–(3).
    #[var(V::real("T_p", "N", "Cable pretension T_p (eq. 2)").parameter(1000.0, "assumed: paper 004 gives none").min(0.0))]
    pub t_p: f64,
    #[var(V::real("mu", "1", "Friction coefficient cable on pulley mu (eq. 3)").parameter(0.15, "assumed: steel on aluminium").min(0.0))]
    pub mu: f64,
    #[var(V::real("theta_s2", "rad", "Wrap angle of the cable on the generator pulley theta_s2 (eq. 3)")
        .parameter(6.0 * std::f64::consts::PI, "assumed: three turns on the threaded pulley")
        .display("deg")
        .min(0.0))]
    pub theta_s2: f64,
    /// Core mass m* [kg] from the stage energy balances (eq. (24)/(26) corrected).
    #[var(V::real("m_star", "kg", "Core mass m* from the stage energy balances (eq. 24/26 corrected)").calculated())]
    pub m_star: f64,
    /// m* as eq. (24)/(26) print it [kg], for comparison only.
    #[var(V::real("m_star_printed", "kg", "Core mass m* as eq. 24/26 print it (not used)").calculated())]
    pub m_star_printed: f64,
    /// Generator speed per x₁ travel G = k_mu·k_pt/R_pg and the chain efficiency; derived.
    #[var(ratio => V::real("G", "rad/m", "Generator angle per pulley-side travel k_mu k_pt / R_pg").calculated())]
    #[var(efficiency => V::real("eta", "1", "Chain efficiency eta_pt1 eta_pg eta_pt2 eta_mu").calculated())]
    pub drive: Transmission,
    /// No-slip torque limit M_max [N·m], eq. (2).
    #[var(V::real("M_max", "N.m", "No-slip torque limit 2 T_p R_pg (tau_c - 1)/(tau_c + 1) (eqs. 2-3)").calculated())]
    pub m_max: f64,
    /// States: pulley-side travel x₁ [m], its velocity v₁ [m/s], current i [A].
    #[var(V::real("x_1", "m", "Pulley-side cable travel x1 = R_pg theta_pg (eq. 11)").output().display("mm"))]
    pub x1: f64,
    /// Torque the cable must pass to the generator pulley F_c·R_pg [N·m].
    #[var(V::real("T_pg", "N.m", "Torque the cable passes to the generator pulley F_cable R_pg").output())]
    pub t_pg: f64,
    /// Cable slipping on the pulley: |T_pg| > M_max.
    #[var(on => V::boolean("cable_slip", "Cable torque above the no-slip limit M_max (at the end of the last step; Model Exchange: since the last event)")
        .output())]
    pub slip: Alarm,
    /// Generator (ke, kt, R_i, L), Maxon 218010, paper 004 Table 1.
    #[flatten(CABLE_GEN)]
    pub gen: DcGenerator,
    /// Rated speed and current of the generator, with their alarms.
    #[flatten("Maxon 218010, paper 003 Table 1")]
    pub limits: Limits,
    /// Skate-guide friction (translational) and pulley-shaft friction (rotational), eq. (33).
    #[flatten([0.02, 0.03])]
    pub friction: Friction,
    /// States: cable stretch x − x₁ [m] and core velocity v₁ [m/s] (and the
    /// generator current, `I_gen`).
    #[var(V::real("stretch", "m", "Cable stretch x - x1 (eqs. 6-7), a continuous state").display("mm").state(1e-3, "der(stretch)", "m/s"))]
    pub stretch: f64,
    #[var(V::real("v_1", "m/s", "Pulley-side cable velocity v1 (eq. 11), a continuous state").state(0.1, "der(v_1)", "m/s2"))]
    pub v1: f64,
    /// The side of the diode circuit that conducts (Model Exchange).
    side: Side,
    ctrl: Control<N, 3>,
    /// Integrate with ROS34PW2 even where the step is exact (a reference run).
    reference: bool,
    /// The loads of the last steps of each size: which are commanded.
    loads: LoadHistory,
    /// Exact steps of the last step sizes and loads, and the modes of the
    /// two loads of the diode circuit; rebuilt when missing (after a
    /// restored state too: they follow from the parameters).
    #[serde(skip)]
    exact: Propagators,
    #[serde(skip)]
    modes: ModesCache,
}

/// The ODE over one step: y = [x − x₁, v₁, i, E_elec, E_mech].
struct Ode<'a> {
    m: &'a Cable,
    circuit: DiodeLoad<'a>,
    v: f64,
    /// Skate friction at the held velocity [N].
    f_skate: f64,
}

const N: usize = 5;

impl Cable {
    /// Force through the cable F_c [N], eqs. (6)–(7), at stretch x − x₁ and velocities v, v₁.
    fn cable_force(&self, stretch: f64, v: f64, v1: f64) -> f64 {
        self.k_c * stretch + self.c_c * (v - v1)
    }

    /// Core acceleration dv₁/dt [m/s²] under cable force f and current i.
    fn core_acceleration(&self, f: f64, v1: f64, i: f64) -> f64 {
        let pulley = Transmission { ratio: 1.0 / self.r_pg, efficiency: self.eta_pg };
        let f_fr = pulley.force(self.friction.torque(pulley.omega(v1)));
        (f - self.drive.force(self.gen.torque(i)) - f_fr) / self.m_star
    }

    /// m* from eqs. (5), (12)–(14) applied stage by stage from the
    /// generator back to the cable. The multiplier's J_mu turns at the
    /// relative speed (k_mu − 1)·θ̇_pt2 (eq. (14)), so its share is
    /// J_mu·(k_mu − 1)²/η_mu; the printed eq. (24) expands (k_mu − 1)² and
    /// divides only the k_mu² part by η_mu.
    fn core_mass(&self) -> f64 {
        let k_mu = self.k_mu;
        let relative = k_mu - 1.0;
        let at_pt2 = self.j_pt2 + (self.j_mu * (relative * relative) + k_mu * k_mu * self.j_m) / self.eta_mu;
        let at_pg = self.j_pg + (self.j_pt1 + self.k_pt * self.k_pt * at_pt2 / self.eta_pt2) / self.eta_pt1;
        at_pg / (self.eta_pg * self.r_pg * self.r_pg)
    }

    /// m* exactly as eq. (24) of paper 003 / eq. (26) of paper 004 print it.
    fn core_mass_printed(&self) -> f64 {
        let (k_mu, k_pt) = (self.k_mu, self.k_pt);
        let inner = self.j_pt2 + self.j_mu - 2.0 * self.j_mu * k_mu + k_mu * k_mu * (self.j_mu + self.j_m) / self.eta_mu;
        (self.j_pt1 + self.j_pg + k_pt * k_pt / self.eta_pt2 * inner) / (self.r_pg * self.r_pg * self.eta_pt1 * self.eta_pg)
    }

    /// Maximum torque the cable passes without slip, eqs. (2)–(3).
    fn no_slip_torque(&self) -> f64 {
        let tau_c = libm::exp(self.mu * self.theta_s2);
        2.0 * self.t_p * self.r_pg * (tau_c - 1.0) / (tau_c + 1.0)
    }

    fn check(&self) -> Result<(), String> {
        self.gen.check()?;
        self.limits.check()?;
        self.friction.check()?;
        positive(&[("R_pg", self.r_pg), ("k_pt", self.k_pt), ("k_mu", self.k_mu), ("k_c", self.k_c)])?;
        non_negative(&[("c_c", self.c_c), ("T_p", self.t_p), ("mu", self.mu), ("theta_s2", self.theta_s2)])?;
        non_negative(&[("J_pt1", self.j_pt1), ("J_pt2", self.j_pt2), ("J_pg", self.j_pg), ("J_mu", self.j_mu), ("J_m", self.j_m)])?;
        for eta in [self.eta_pt1, self.eta_pg, self.eta_pt2, self.eta_mu] {
            Transmission { ratio: 1.0, efficiency: eta }.check()?;
        }
        positive(&[("m* (all inertias zero)", self.core_mass())])
    }

    /// Outputs at piston travel `x` [m] with the stored core state, the
    /// diode circuit on `side` (None: by the current's sign).
    fn write(&mut self, io: &mut Io, x: f64, side: Option<Side>) {
        self.x1 = x - self.stretch;
        let f_cable = self.cable_force(self.stretch, io.v, self.v1);
        self.t_pg = f_cable * self.r_pg;
        io.f = f_cable + self.friction.force(io.v);
        let circuit = match side {
            Some(side) => DiodeLoad::on(&self.gen, io, side),
            None => DiodeLoad::new(&self.gen, io),
        };
        circuit.write(io, self.drive.omega(self.v1), io.i_gen);
    }

    /// The ODE of the core and the generator at the present velocity, with
    /// the load by the current's sign (a step) or on `side` (Model Exchange).
    fn ode<'a>(&'a self, io: &Io, side: Option<Side>) -> Ode<'a> {
        let circuit = match side {
            Some(side) => DiodeLoad::on(&self.gen, io, side),
            None => DiodeLoad::new(&self.gen, io),
        };
        Ode { m: self, circuit, v: io.v, f_skate: self.friction.force(io.v) }
    }

    /// The state of [`Ode`] now.
    fn ode_state(&self, io: &Io) -> SVector<f64, N> {
        SVector::<f64, N>::from([self.stretch, self.v1, io.i_gen, io.e_elec, io.e_mech])
    }
}

impl OdeSystem<N, 3> for Ode<'_> {
    fn rhs(&self, y: &SVector<f64, N>) -> SVector<f64, N> {
        let (stretch, v1, i) = (y[0], y[1], y[2]);
        let m = self.m;
        let f = m.cable_force(stretch, self.v, v1);
        let (di, p_elec) = self.circuit.rates(m.drive.omega(v1), i);
        let dv1 = m.core_acceleration(f, v1, i);
        SVector::<f64, N>::from([self.v - v1, dv1, di, p_elec, (f + self.f_skate) * self.v])
    }
}

/// Error scales: 0.1 nm of stretch is 0.1 mN of cable force; 0.1 µA; 0.1 µJ.
const ATOL: SVector<f64, N> = SVector::<f64, N>::new(1e-10, 1e-8, 1e-7, 1e-7, 1e-7);

/// The linear drive's state for the exact step: [x − x₁, v₁, i, v].
type Linear = SVector<f64, 4>;

/// Propagators of the last few (h, R) pairs: a ramped step (input
/// derivatives) uses two step sizes, the diode circuit two loads.
#[derive(Clone, Debug, Default)]
struct Propagators {
    slots: [Option<((f64, f64), Propagator<4>)>; 4],
    next: usize,
}

impl Propagators {
    fn find(&self, h: f64, r: f64) -> Option<&Propagator<4>> {
        self.slots.iter().flatten().find(|(key, _)| *key == (h, r)).map(|(_, p)| p)
    }

    /// Keep `p` for (h, r) in place of the oldest.
    fn insert(&mut self, h: f64, r: f64, p: Propagator<4>) -> &Propagator<4> {
        let k = self.next;
        self.next = (k + 1) % self.slots.len();
        &self.slots[k].insert(((h, r), p)).1
    }
}

/// The load inputs (R_load, R_load_compression) of the last step of one
/// step size (h = 0: none yet), and whether each had changed from the step
/// before.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Loads {
    h: f64,
    r: [f64; 2],
    changed: [bool; 2],
}

/// The last two step sizes' [`Loads`] (a ramped step alternates two). A
/// load is commanded when it changes at two steps in a row of the same
/// size: that step takes the modal step, every other the matrix
/// exponential, so that a load held from the start, or for two steps
/// after a change, steps as it did before the modal step existed.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct LoadHistory {
    last: [Loads; 2],
}

impl LoadHistory {
    /// Record a step of `h` with the loads `r`; whether each is commanded.
    fn update(&mut self, h: f64, r: [f64; 2]) -> [bool; 2] {
        let [a, b] = &mut self.last;
        let l = if a.h == h {
            a
        } else if b.h == h {
            b
        } else {
            self.last = [Loads { h, r, changed: [false; 2] }, self.last[0]];
            return [false; 2];
        };
        // By the bits: the same test, without the floating-point compare's
        // NaN branches.
        let changed = [r[0].to_bits() != l.r[0].to_bits(), r[1].to_bits() != l.r[1].to_bits()];
        if changed == [false; 2] && l.changed == [false; 2] {
            // Held, as at the step before: nothing to record.
            return [false; 2];
        }
        let commanded = [changed[0] && l.changed[0], changed[1] && l.changed[1]];
        *l = Loads { h, r, changed };
        commanded
    }
}

/// The modes of the two loads last held (extension, compression).
#[derive(Clone, Debug, Default)]
struct ModesCache {
    slots: [Option<(f64, Modes)>; 2],
    next: usize,
}

/// Zero crossings of the current located in one step, at most: more send
/// the step to the integrator.
const MAX_SWITCHES: usize = 8;

/// What the linear pieces of a step add up to: the end, ∫[x − x₁, v₁] dt
/// and the load's energy.
struct Pieces {
    end: nalgebra::Vector3<f64>,
    integral: [f64; 2],
    e_load: f64,
}

impl Cable {
    /// System matrix of [x − x₁, v₁, i, v] with friction off and load R [Ω]:
    /// eqs. (6)–(7) for the stretch, the core equation, the generator loop.
    fn linear_system(&self, r: f64) -> SMatrix<f64, 4, 4> {
        let (m, g) = (self.m_star, &self.gen);
        let ratio = self.drive.ratio;
        #[rustfmt::skip]
        let system = SMatrix::<f64, 4, 4>::new(
            0.0, -1.0, 0.0, 1.0,
            self.k_c / m, -self.c_c / m, -self.drive.force(g.torque(1.0)) / m, self.c_c / m,
            0.0, g.emf(ratio) / g.l, -(g.r_i + r) / g.l, 0.0,
            0.0, 0.0, 0.0, 0.0,
        );
        system
    }

    /// The exact step over `h`, or `false` (nothing changed) if the system
    /// is beyond it: by the modes, split where the current crosses zero, if
    /// the load is `commanded` (extension, compression) or the current
    /// changes sign; else, or where the modal form refuses a commanded
    /// load, by the matrix exponential.
    fn exact_step(&mut self, h: f64, io: &mut Io, commanded: [bool; 2]) -> bool {
        let modal = commanded[self.load_index(io.i_gen < 0.0, io)];
        if modal && self.modal_step(h, io, commanded) {
            return true;
        }
        let circuit = DiodeLoad::new(&self.gen, io);
        let r = circuit.load(io.i_gen);
        let y = Linear::new(self.stretch, self.v1, io.i_gen, io.v);
        let span = match self.exact.find(h, r) {
            Some(p) => p.span(&y),
            // The system matrix is needed only to build a propagator; a
            // system beyond it (absurd parameters) takes the integrator.
            None => match Propagator::new::<8>(&self.linear_system(r), h, 2) {
                Some(p) => self.exact.insert(h, r, p).span(&y),
                None => return false,
            },
        };
        if circuit.load(span.end[2]) != r {
            // A switch inside the step: split by the modes (unless they
            // have refused this step already).
            return !modal && self.modal_step(h, io, commanded);
        }
        (self.stretch, self.v1, io.i_gen) = (span.end[0], span.end[1], span.end[2]);
        io.e_elec += r * span.square_integral;
        // F·v with F = F_c + F_skate linear in the state: v times ∫F dt.
        let f_integral = self.k_c * span.integral[0] + self.c_c * (io.v * h - span.integral[1]) + self.friction.force(io.v) * h;
        io.e_mech += f_integral * io.v;
        true
    }

    /// Which of (R_load, R_load_compression) carries a `negative` current.
    fn load_index(&self, negative: bool, io: &Io) -> usize {
        usize::from(negative && io.r_load_compression > 0.0)
    }

    /// The modes of load `r`: kept for a held load, not for a commanded one
    /// (new at every step).
    fn modes_of(&mut self, r: f64, commanded: bool) -> Option<Modes> {
        if let Some((_, m)) = self.modes.slots.iter().flatten().find(|(key, _)| *key == r) {
            return Some(m.clone());
        }
        let (mass, g) = (self.m_star, &self.gen);
        // linear_system's rows for [x − x₁, v₁, i] and its column for v.
        #[rustfmt::skip]
        let block = nalgebra::Matrix3::new(
            0.0, -1.0, 0.0,
            self.k_c / mass, -self.c_c / mass, -self.drive.force(g.torque(1.0)) / mass,
            0.0, g.emf(self.drive.ratio) / g.l, -(g.r_i + r) / g.l,
        );
        let m = Modes::new(&block, &nalgebra::Vector3::new(1.0, self.c_c / mass, 0.0))?;
        if !commanded {
            let k = self.modes.next;
            self.modes.next = (k + 1) % self.modes.slots.len();
            self.modes.slots[k] = Some((r, m.clone()));
        }
        Some(m)
    }

    /// The step over `h` by the modes of the two loads, split where the
    /// current crosses zero; `false` (nothing changed) if a load's drive is
    /// beyond the modal form or the current crosses more than
    /// [`MAX_SWITCHES`] times.
    fn modal_step(&mut self, h: f64, io: &mut Io, commanded: [bool; 2]) -> bool {
        let loads = [io.r_load, load_on(Side::Negative, io.r_load, io.r_load_compression)];
        // Held as options and borrowed: a move would copy each.
        let extension = self.modes_of(loads[0], commanded[0]);
        let compression = if io.r_load_compression > 0.0 { self.modes_of(loads[1], commanded[1]) } else { None };
        let Some(positive) = extension.as_ref() else { return false };
        let negative = match compression.as_ref() {
            Some(m) => m,
            None if io.r_load_compression > 0.0 => return false,
            None => positive,
        };
        let start = nalgebra::Vector3::new(self.stretch, self.v1, io.i_gen);
        let side = Side::of(io.i_gen, self.gen.emf(self.drive.omega(self.v1)));
        let Some(p) = self.pieces(h, io.v, start, side, [positive, negative], loads) else { return false };
        (self.stretch, self.v1, io.i_gen) = (p.end[0], p.end[1], p.end[2]);
        io.e_elec += p.e_load;
        let f_integral = self.k_c * p.integral[0] + self.c_c * (io.v * h - p.integral[1]) + self.friction.force(io.v) * h;
        io.e_mech += f_integral * io.v;
        true
    }

    /// The pieces of a step of `h` at velocity `v` from `z` with the current
    /// on `side`: each runs on its side's modes until the current reaches
    /// zero, where the other side's load takes over.
    fn pieces(&self, h: f64, v: f64, mut z: nalgebra::Vector3<f64>, mut side: Side, modes: [&Modes; 2], loads: [f64; 2]) -> Option<Pieces> {
        let mut p = Pieces { end: z, integral: [0.0; 2], e_load: 0.0 };
        let mut left = h;
        for _ in 0..=MAX_SWITCHES {
            let k = usize::from(side == Side::Negative);
            let path = modes[k].path(&z, v);
            let whole = path.span(left, 2);
            let sign = if k == 0 { 1.0 } else { -1.0 };
            let add = |p: &mut Pieces, span: &Span<3>| {
                p.integral = [p.integral[0] + span.integral[0], p.integral[1] + span.integral[1]];
                p.e_load += loads[k] * span.square_integral;
            };
            // Without a diode circuit the two loads are one: no switch.
            if whole.end[2] * sign >= 0.0 || loads[0] == loads[1] {
                add(&mut p, &whole);
                p.end = whole.end;
                return Some(p);
            }
            let tau = path.zero(2, left, sign, [z[2], whole.end[2]]);
            let part = path.span(tau, 2);
            add(&mut p, &part);
            (z, left) = (part.end, left - tau);
            z[2] = 0.0;
            side = if k == 0 { Side::Negative } else { Side::Positive };
        }
        None
    }

    /// The ROS34PW2 step over `h` (friction on, a reference run, a step
    /// beyond both exact forms).
    fn integrated_step(&mut self, h: f64, io: &mut Io) -> Result<(), SolveError> {
        let mut y = self.ode_state(io);
        let mut ctrl = self.ctrl;
        let result = integrate(&self.ode(io, None), &mut y, h, &ATOL, &mut ctrl);
        self.ctrl = ctrl;
        (self.stretch, self.v1, io.i_gen, io.e_elec, io.e_mech) = (y[0], y[1], y[2], y[3], y[4]);
        result
    }
}

/// The row of the slip limit's event indicator.
const SLIP_INDICATOR: model_description::Variable =
    V::real("z_cable_slip", "N.m", "Event indicator: cable torque less the no-slip limit M_max (cable_slip switches at its zeros)");

const MAXON: &str = "Maxon 218010, paper 004 Table 1";
const CABLE_GEN: GeneratorSpec = GeneratorSpec { sources: [MAXON; 4], ..GeneratorSpec::MAXON_218010 };
const T1: &str = "paper 004 Table 1";
/// Equal split of the calibrated product 0.8031 (docs/models/cable.md, section 4.1).
const ETA: f64 = 0.94666;
/// Paper 003 Table 5: the Focus design, 3 mm/rev with the Maxon 136210,
/// and the Twizy design, 6 mm/rev with the default Maxon 218010. The feed
/// 2π·R_pg/(k_mu·k_pt) is set through the pulley radius R_pg.
const DESIGNS: &[Design] = &[
    Design {
        name: "DesignFocus",
        car: "focus",
        source: TABLE_5,
        values: &[
            &[
                ("R_pg", Value::Real(3e-3 * 10.0 / (2.0 * std::f64::consts::PI))),
                ("R_load", Value::Real(0.7)),
                ("R_load_compression", Value::Real(3.0)),
            ],
            MAXON_136210,
        ],
    },
    Design {
        name: "DesignTwizy",
        car: "twizy",
        source: TABLE_5,
        values: &[&[
            ("R_pg", Value::Real(6e-3 * 10.0 / (2.0 * std::f64::consts::PI))),
            ("R_load", Value::Real(40.0)),
            ("R_load_compression", Value::Real(2.0)),
        ]],
    },
];
const ETA_SRC: &str = "assumed equal split of 0.8031, calibrated to paper 004 Table 2 (docs/models/cable.md, section 4.1)";

impl Absorber for Cable {
    const IDENTIFIER: &'static str = "CableEHSA";
    const DESCRIPTION: &'static str =
        "Cable-drive electromagnetic energy-harvesting shock absorber CD-EHSA (Bowen et al., paper 004 / Energies 2020)";
    const DESIGNS: &'static [Design] = DESIGNS;
    const CURRENT_STATE: bool = true;
    const INDICATORS: &'static [model_description::Variable] =
        &[diode::INDICATOR, LIMIT_INDICATORS[0], LIMIT_INDICATORS[1], SLIP_INDICATOR];

    fn initialize(&mut self, io: &mut Io) -> Result<(), String> {
        self.check()?;
        let ratio = self.k_mu * self.k_pt / self.r_pg;
        let efficiency = self.eta_pt1 * self.eta_pg * self.eta_pt2 * self.eta_mu;
        self.drive = Transmission { ratio, efficiency };
        self.m_star = self.core_mass();
        self.m_star_printed = self.core_mass_printed();
        self.m_max = self.no_slip_torque();
        (self.stretch, self.v1, io.i_gen) = (0.0, 0.0, 0.0);
        (self.ctrl, self.reference, self.exact) = (Control::default(), false, Propagators::default());
        (self.loads, self.modes) = (LoadHistory::default(), ModesCache::default());
        self.write(io, io.x, None);
        self.side = Side::of(io.i_gen, 0.0);
        Ok(())
    }

    fn step(&mut self, h: f64, io: &mut Io, notify: &mut dyn Notify) -> Result<(), StepFailure> {
        let commanded = self.loads.update(h, [io.r_load, io.r_load_compression]);
        let linear = !(self.friction.on || self.reference);
        let result = if linear && self.exact_step(h, io, commanded) { Ok(()) } else { self.integrated_step(h, io) };
        self.write(io, io.x + io.v * h, None);
        self.event(io, notify);
        result.map_err(|e: SolveError| StepFailure { done: e.done, reason: e.cause.to_string() })
    }

    fn outputs(&mut self, io: &mut Io) {
        self.write(io, io.x, Some(self.side));
    }

    fn rates(&self, io: &Io, dx: &mut [f64]) {
        let d = self.ode(io, Some(self.side)).rhs(&self.ode_state(io));
        dx.copy_from_slice(&[d[2], d[0], d[1]]);
    }

    fn indicators(&self, io: &Io, z: &mut [f64]) {
        let [speed, current] = self.limits.indicators(io.omega_gen, io.i_gen);
        z.copy_from_slice(&[diode::indicator(io.i_gen, io.r_load_compression), speed, current, self.t_pg.abs() - self.m_max]);
    }

    fn event(&mut self, io: &Io, notify: &mut dyn Notify) {
        self.side = Side::of(io.i_gen, self.gen.emf(self.drive.omega(self.v1)));
        self.limits.update(io.omega_gen, io.i_gen, notify);
        let (t, t_max) = (self.t_pg, self.m_max);
        self.slip.update(t.abs() > t_max, notify, || {
            format!("cable torque {:.2} N.m exceeds the no-slip limit M_max = {t_max:.2} N.m (eq. 2): the cable would slip (reported once; flag cable_slip)", t.abs())
        });
    }

    fn tolerance(&mut self, rtol: f64) -> Option<f64> {
        let kept = kept_tolerance(rtol);
        self.ctrl = Control::default().tolerance(kept);
        Some(kept)
    }

    fn reference(&mut self, rtol: f64) {
        (self.reference, self.ctrl) = (true, Control::default().reference(rtol));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> Cable {
        let mut fmu = crate::model::Adapter::<Cable>::default();
        let mut io = fmu.io;
        fmu.model.initialize(&mut io).unwrap();
        fmu.model
    }

    #[test]
    fn core_mass_consistent_and_as_printed() {
        let m = defaults();
        // Stage by stage: 23.42 kg; eq. (24) as printed: 23.66 kg (docs/models/cable.md, section 3).
        assert!((m.m_star - 23.420).abs() < 0.005, "{}", m.m_star);
        assert!((m.m_star_printed - 23.664).abs() < 0.005, "{}", m.m_star_printed);
        // With all efficiencies 1 both agree: the difference is only where η_mu divides.
        let mut ideal = m.clone();
        (ideal.eta_pt1, ideal.eta_pg, ideal.eta_pt2, ideal.eta_mu) = (1.0, 1.0, 1.0, 1.0);
        assert!((ideal.core_mass() - ideal.core_mass_printed()).abs() < 1e-12);
    }

    /// F, P_elec and the two energies after each step of `h` over 1 s of a road-like input.
    fn road(fmu: &mut crate::model::Adapter<Cable>, r_load: f64, h: f64) -> Vec<[f64; 4]> {
        let mut quiet = crate::model::Heard::default();
        (0..(1.0 / h).round() as usize)
            .map(|k| {
                let t = k as f64 * h;
                let v =
                    0.2 * libm::sin(2.0 * std::f64::consts::PI * 3.0 * t) + 0.1 * libm::sin(2.0 * std::f64::consts::PI * 11.0 * t + 1.0);
                let [f, p] = fmu.step_physics(v, r_load, h, &mut quiet).unwrap();
                [f, p, fmu.io.e_elec, fmu.io.e_mech]
            })
            .collect()
    }

    #[test]
    fn exact_step_matches_the_tight_integration() {
        // Without the diode circuit every step is exact; with it the steps
        // in which the current changes sign take the ROS34PW2 path. The
        // electrical time constant is 16-46 µs: λh up to 600 at 10 ms.
        for (r_neg, r_load, h) in [(0.0, 10.0, 1e-3), (4.0, 10.0, 1e-3), (0.0, 30.0, 2e-3), (0.0, 100.0, 1e-2)] {
            let mut exact = crate::model::Adapter::<Cable>::default();
            exact.io.r_load_compression = r_neg;
            exact.initialize().unwrap();
            let mut reference = exact.clone();
            reference.model.reference(1e-10);
            let (a, b) = (road(&mut exact, r_load, h), road(&mut reference, r_load, h));
            for j in 0..4 {
                let peak = b.iter().fold(0.0f64, |p, x| p.max(x[j].abs()));
                let err = a.iter().zip(&b).fold(0.0f64, |e, (x, y)| e.max((x[j] - y[j]).abs()));
                assert!(err < 1e-7 * peak, "R_load {r_load}, R_load_compression {r_neg}, h {h}, column {j}: error {err} of peak {peak}");
            }
        }
    }

    /// A road-like piston velocity: 40 sines evenly spaced over 0.5–20 Hz
    /// with fixed pseudo-random phases, 0.25 m/s RMS.
    fn rough(t: f64) -> f64 {
        let mut seed: u32 = 2_463_534_242;
        (0..40)
            .map(|j| {
                seed ^= seed << 13;
                seed ^= seed >> 17;
                seed ^= seed << 5;
                let (f, phase) = (0.5 + 0.5 * j as f64, 2.0 * std::f64::consts::PI * seed as f64 / u32::MAX as f64);
                0.25 * (2.0f64 / 40.0).sqrt() * libm::sin(2.0 * std::f64::consts::PI * f * t + phase)
            })
            .sum()
    }

    /// A load schedule: R_load [Ω] at time t [s].
    type Load = fn(f64) -> f64;

    /// A load commanded anew at every step [Ω].
    fn commanded(t: f64) -> f64 {
        30.0 + 20.0 * libm::sin(2.0 * std::f64::consts::PI * 3.0 * t)
    }

    /// F, P_elec and the two energies after each step of `h` over 1 s of
    /// the rough road with the load `r_load(t)`.
    fn run(fmu: &mut crate::model::Adapter<Cable>, r_load: Load, h: f64) -> Vec<[f64; 4]> {
        let mut quiet = crate::model::Heard::default();
        (0..(1.0 / h).round() as usize)
            .map(|k| {
                let t = k as f64 * h;
                let [f, p] = fmu.step_physics(rough(t), r_load(t), h, &mut quiet).unwrap();
                [f, p, fmu.io.e_elec, fmu.io.e_mech]
            })
            .collect()
    }

    /// A fresh instance with the diode circuit's compression load `r_neg`
    /// (0: none) and its twin in reference mode (ROS34PW2 at rtol 10⁻¹⁰).
    fn twins(r_neg: f64) -> [crate::model::Adapter<Cable>; 2] {
        let mut fmu = crate::model::Adapter::<Cable>::default();
        fmu.io.r_load_compression = r_neg;
        fmu.initialize().unwrap();
        let mut reference = fmu.clone();
        reference.model.reference(1e-10);
        [fmu, reference]
    }

    /// Relative RMS of column `j` of `a` against `b`.
    fn relative_rms(a: &[[f64; 4]], b: &[[f64; 4]], j: usize) -> f64 {
        let square = |x: f64| x * x;
        let err: f64 = a.iter().zip(b).map(|(x, y)| square(x[j] - y[j])).sum();
        (err / b.iter().map(|y| square(y[j])).sum::<f64>()).sqrt()
    }

    #[test]
    fn a_commanded_load_and_the_diode_s_switches_match_the_tight_integration() {
        // The load new at every step takes the modal step; with the diode
        // circuit, the steps in which the current changes sign are split
        // where it crosses zero, on a fixed or commanded extension load.
        // Measured: 3·10⁻¹¹ to 2·10⁻¹⁰ relative RMS, the reference's own error.
        let cases: [(f64, Load, f64); 6] = [
            (0.0, commanded, 1e-3),
            (0.0, commanded, 1e-2),
            (5.0, commanded, 1e-3),
            (5.0, commanded, 1e-2),
            (5.0, |_| 30.0, 1e-3),
            (5.0, |_| 30.0, 1e-2),
        ];
        for (r_neg, r_load, h) in cases {
            let [mut fmu, mut reference] = twins(r_neg);
            let (a, b) = (run(&mut fmu, r_load, h), run(&mut reference, r_load, h));
            for j in 0..4 {
                let rms = relative_rms(&a, &b, j);
                assert!(rms < 1e-9, "R_load_compression {r_neg}, h {h}, column {j}: relative RMS {rms:e}");
                let peak = b.iter().fold(0.0f64, |p, x| p.max(x[j].abs()));
                let err = a.iter().zip(&b).fold(0.0f64, |e, (x, y)| e.max((x[j] - y[j]).abs()));
                assert!(err < 1e-7 * peak, "R_load_compression {r_neg}, h {h}, column {j}: error {err} of peak {peak}");
            }
        }
    }

    /// A load commanded anew at every step takes the modal step, within
    /// 10⁻¹¹ of the matrix exponential built for each step's load (and no
    /// propagator is built past the first two steps, which find it held).
    #[test]
    fn a_commanded_load_steps_as_the_matrix_exponential_of_its_load() {
        for h in [1e-4, 1e-3, 1e-2] {
            let mut fmu = crate::model::Adapter::<Cable>::default();
            fmu.initialize().unwrap();
            let m = fmu.model.clone();
            let (mut y, mut quiet) = (Linear::zeros(), crate::model::Heard::default());
            let n = (0.5 / h) as usize;
            let (mut worst, mut scale) = (Linear::zeros(), Linear::zeros());
            for k in 0..n {
                let (t, v) = (k as f64 * h, rough(k as f64 * h));
                fmu.step_physics(v, commanded(t), h, &mut quiet).unwrap();
                y[3] = v;
                y = Propagator::new::<8>(&m.linear_system(commanded(t)), h, 2).unwrap().span(&y).end;
                let got = Linear::new(fmu.model.stretch, fmu.model.v1, fmu.io.i_gen, v);
                worst = worst.zip_map(&(got - y).abs(), f64::max);
                scale = scale.zip_map(&y.abs(), f64::max);
            }
            for j in 0..3 {
                assert!(worst[j] <= 1e-11 * scale[j], "h {h}, state {j}: {} of {}", worst[j], scale[j]);
            }
            let built: Vec<f64> = fmu.model.exact.slots.iter().flatten().map(|((_, r), _)| *r).collect();
            assert_eq!(built, [commanded(0.0), commanded(h)], "h {h}");
        }
    }

    /// A load held from the start, or changed once and then held, steps by
    /// the matrix exponential to the bit, and so does a load commanded at
    /// every step that the modal form refuses (near open circuit, its
    /// electrical pole 10⁶ times the cable mode's frequency): the drive
    /// stepped here by its own propagators.
    #[test]
    fn a_held_load_steps_by_the_matrix_exponential_to_the_bit() {
        let h = 1e-3;
        let held: Load = |t| if t < 0.3 { 30.0 } else { 10.0 };
        let beyond: Load = |t| 1e6 + 1e5 * libm::sin(2.0 * std::f64::consts::PI * 3.0 * t);
        for load in [held, beyond] {
            let mut fmu = crate::model::Adapter::<Cable>::default();
            fmu.initialize().unwrap();
            let m = fmu.model.clone();
            let (mut y, mut quiet) = (Linear::zeros(), crate::model::Heard::default());
            for k in 0..500 {
                let (t, v) = (k as f64 * h, rough(k as f64 * h));
                fmu.step_physics(v, load(t), h, &mut quiet).unwrap();
                y[3] = v;
                let p = Propagator::new::<8>(&m.linear_system(load(t)), h, 2).unwrap();
                y = p.span(&y).end;
                let got = [fmu.model.stretch, fmu.model.v1, fmu.io.i_gen];
                assert_eq!(got.map(f64::to_bits), [y[0], y[1], y[2]].map(f64::to_bits), "R_load {}, step {k}", load(t));
            }
        }
    }

    /// A state saved in the middle of a commanded-load run with the diode
    /// circuit on (caches not saved) steps on to the original's bits.
    #[test]
    fn a_restored_state_steps_as_the_original() {
        let h = 1e-3;
        let [mut fmu, _] = twins(5.0);
        let mut quiet = crate::model::Heard::default();
        for k in 0..300 {
            let t = k as f64 * h;
            fmu.step_physics(rough(t), commanded(t), h, &mut quiet).unwrap();
        }
        let mut bytes = Vec::new();
        fmu.save(&mut bytes);
        let mut restored = crate::model::Adapter::<Cable>::load(&bytes).unwrap();
        for k in 300..600 {
            let t = k as f64 * h;
            let a = fmu.step_physics(rough(t), commanded(t), h, &mut quiet).unwrap();
            let b = restored.step_physics(rough(t), commanded(t), h, &mut quiet).unwrap();
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "step {k}");
            assert_eq!([fmu.io.e_elec, fmu.io.e_mech].map(f64::to_bits), [restored.io.e_elec, restored.io.e_mech].map(f64::to_bits));
        }
    }

    #[test]
    fn cable_mode_near_34_hz() {
        let m = defaults();
        let f_n = (m.k_c / m.m_star).sqrt() / (2.0 * std::f64::consts::PI);
        // 34.56 Hz.
        assert!((f_n - 34.6).abs() < 0.09, "{f_n}");
    }

    #[test]
    fn no_slip_limit_of_eq_2() {
        let m = defaults();
        let tau_c = libm::exp(0.15 * 6.0 * std::f64::consts::PI);
        assert!((m.m_max - 2.0 * 1000.0 * 0.01 * (tau_c - 1.0) / (tau_c + 1.0)).abs() < 1e-12);
    }
}

#[cfg(test)]
mod beyond_tests {
    use super::Cable;
    use crate::model::{Adapter, Heard};

    /// A torque constant no generator has (kt = 1e150 N·m/A) puts the drive
    /// beyond the exact step: the integrator takes the step instead, in
    /// finite time (not in the matrix exponential, which would not end), and its
    /// result is finite.
    #[test]
    fn an_absurd_generator_takes_the_integrator_not_forever() {
        for kt in [1e150, 1.68e167] {
            let mut fmu = Adapter::<Cable>::default();
            fmu.model.gen.kt = kt;
            fmu.initialize().unwrap();
            fmu.io.v = 0.1;
            let result = fmu.do_step(1e-3, &mut Heard::default());
            assert!(result.is_ok() && fmu.first_non_finite().is_none(), "kt = {kt}: {result:?}");
        }
    }
}
