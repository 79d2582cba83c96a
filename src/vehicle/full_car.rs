//! Full car (7 DOF, paper 003 §5.1): the body in heave, pitch and roll on
//! four corners, each with its spring, its absorber's force and inertia
//! and its wheel on a linear tyre (`super::seven_dof`), driven by two
//! tracks of road, so that four absorber FMUs can be put on a whole car.
//! It is linear, and steps as the quarter car does: the state and the held
//! inputs move by the matrix exponential of the system matrix
//! (`super::exact`), exact at any step; in Model Exchange the host
//! integrates the same system matrix.
//!
//! The car starts at rest on its road at the start time: in the static
//! equilibrium on the four road heights there, every velocity 0. The
//! inputs F_FL … F_RR are our absorbers' forces, > 0 in tension; each
//! absorber's rigid inertia (its `m_eq`, not part of its F) is carried in
//! the mass matrix, its force at rest in the static equilibrium.
//!
//! The generated road is two independent tracks (`physics::road`, the
//! seeds `track_seed(road_seed, 0)` left and `1` right), each a profile of
//! distance read as `super::road` says. The rear wheels run on the front
//! wheels' track a wheelbase behind, at s − (a + b) exactly (paper 003
//! eq. (31) approximates that delay by a Padé filter: a profile of
//! distance needs none), each of their cosines' phases the front's rotated
//! by the wheelbase (`Track::over_and_behind`). For a measured road, the inputs z_road_FL …
//! z_road_RR.
use model_description::Variable as V;
use nalgebra::SVector;

use super::exact::ExactSteps;
use super::presets::PAPER_002_CAR;
use super::road::{self, OverStep, Track};
use super::seven_dof::{Body, Matrix, CORNERS, DOF, N, Q};
use super::{F_MAX, SEED_MAX, Z_MAX};
use crate::model::{Notify, StepFailure, System, Variables};
use crate::physics::road::track_seed;
use crate::solver::Propagator;
use crate::validate::{non_negative, positive};

const P002: &str = "paper 002 Table 1, at each corner";
const GEOMETRY: &str = "assumed: paper 002 gives no car (docs/models/full_car.md, section 5)";
const CORNER_MASSES: &str = "assumed: the body's mass at the corners (docs/models/full_car.md, section 5)";

/// States and held inputs of one step (`super::seven_dof::N`).
type State = SVector<f64, N>;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct FullCar {
    #[var(V::real("F_FL", "N", "Front-left absorber force, positive in tension (pulls body and wheel together): connect its absorber's F")
        .input(0.0)
        .range(-F_MAX, F_MAX))]
    pub f_fl: f64,
    #[var(V::real("z_road_FL", "m", "Road height under the front-left tyre, > 0 up (used when road_input = true; co-simulation holds it over each step)")
        .input(0.0)
        .range(-Z_MAX, Z_MAX))]
    pub z_road_fl: f64,
    #[var(V::real("F_FR", "N", "Front-right absorber force, positive in tension: connect its absorber's F").input(0.0).range(-F_MAX, F_MAX))]
    pub f_fr: f64,
    #[var(V::real("z_road_FR", "m", "Road height under the front-right tyre (used when road_input = true)").input(0.0).range(-Z_MAX, Z_MAX))]
    pub z_road_fr: f64,
    #[var(V::real("F_RL", "N", "Rear-left absorber force, positive in tension: connect its absorber's F").input(0.0).range(-F_MAX, F_MAX))]
    pub f_rl: f64,
    #[var(V::real("z_road_RL", "m", "Road height under the rear-left tyre (used when road_input = true)").input(0.0).range(-Z_MAX, Z_MAX))]
    pub z_road_rl: f64,
    #[var(V::real("F_RR", "N", "Rear-right absorber force, positive in tension: connect its absorber's F").input(0.0).range(-F_MAX, F_MAX))]
    pub f_rr: f64,
    #[var(V::real("z_road_RR", "m", "Road height under the rear-right tyre (used when road_input = true)").input(0.0).range(-Z_MAX, Z_MAX))]
    pub z_road_rr: f64,
    /// The physical description (`super::seven_dof`).
    #[var(m_body => V::real("m_body", "kg", "Sprung mass, the body").parameter(PAPER_002_CAR.m_body, P002).range(1.0, 1e5))]
    #[var(i_pitch => V::real("I_pitch", "kg.m2", "Body pitch inertia about the centre of gravity")
        .parameter(PAPER_002_CAR.i_pitch, CORNER_MASSES)
        .range(0.01, 1e7))]
    #[var(i_roll => V::real("I_roll", "kg.m2", "Body roll inertia about the centre of gravity")
        .parameter(PAPER_002_CAR.i_roll, CORNER_MASSES)
        .range(0.01, 1e7))]
    #[var(a => V::real("a", "m", "Centre of gravity to the front axle").parameter(PAPER_002_CAR.a, GEOMETRY).range(0.01, 50.0))]
    #[var(b => V::real("b", "m", "Centre of gravity to the rear axle").parameter(PAPER_002_CAR.b, GEOMETRY).range(0.01, 50.0))]
    #[var(track_front => V::real("track_front", "m", "Front track").parameter(PAPER_002_CAR.track[0], GEOMETRY).range(0.01, 50.0))]
    #[var(track_rear => V::real("track_rear", "m", "Rear track").parameter(PAPER_002_CAR.track[1], GEOMETRY).range(0.01, 50.0))]
    #[var(m_u_front => V::real("m_u_front", "kg", "Unsprung mass of one front wheel (wheel, hub, brake)")
        .parameter(PAPER_002_CAR.m_u[0], P002)
        .range(0.01, 1e4))]
    #[var(m_u_rear => V::real("m_u_rear", "kg", "Unsprung mass of one rear wheel").parameter(PAPER_002_CAR.m_u[1], P002).range(0.01, 1e4))]
    #[var(k_s_front => V::real("k_s_front", "N/m", "Suspension spring of one front corner").parameter(PAPER_002_CAR.k_s[0], P002).range(1.0, 1e9))]
    #[var(k_s_rear => V::real("k_s_rear", "N/m", "Suspension spring of one rear corner").parameter(PAPER_002_CAR.k_s[1], P002).range(1.0, 1e9))]
    #[var(k_t => V::real("k_t", "N/m", "Tyre vertical stiffness, every wheel").parameter(PAPER_002_CAR.k_t, P002).range(1.0, 1e10))]
    #[var(c_t => V::real("c_t", "N.s/m", "Tyre damping, every wheel").parameter(PAPER_002_CAR.c_t, P002).range(0.0, 1e7))]
    #[var(c_p_front => V::real("c_p_front", "N.s/m", "Passive damper of one front corner in parallel with its absorber (0: the absorber replaces the damper)")
        .parameter(0.0, "user choice")
        .range(0.0, 1e7))]
    #[var(c_p_rear => V::real("c_p_rear", "N.s/m", "Passive damper of one rear corner in parallel with its absorber")
        .parameter(0.0, "user choice")
        .range(0.0, 1e7))]
    #[var(k_arb_front => V::real("k_arb_front", "N/m", "Front anti-roll bar: a spring on the difference of the two front travels (roll stiffness k_arb_front*track_front^2)")
        .parameter(0.0, "user choice")
        .range(0.0, 1e9))]
    #[var(k_arb_rear => V::real("k_arb_rear", "N/m", "Rear anti-roll bar: a spring on the difference of the two rear travels")
        .parameter(0.0, "user choice")
        .range(0.0, 1e9))]
    #[var(m_absorber_fl => V::real("m_absorber_FL", "kg", "Rigid inertia of the front-left absorber (its m_eq, which its F leaves out): carried in this model's mass matrix between body and wheel")
        .parameter(0.0, "set per absorber")
        .range(0.0, 1e5))]
    #[var(m_absorber_fr => V::real("m_absorber_FR", "kg", "Rigid inertia of the front-right absorber (its m_eq)").parameter(0.0, "set per absorber").range(0.0, 1e5))]
    #[var(m_absorber_rl => V::real("m_absorber_RL", "kg", "Rigid inertia of the rear-left absorber (its m_eq)").parameter(0.0, "set per absorber").range(0.0, 1e5))]
    #[var(m_absorber_rr => V::real("m_absorber_RR", "kg", "Rigid inertia of the rear-right absorber (its m_eq)").parameter(0.0, "set per absorber").range(0.0, 1e5))]
    pub body: Body,
    #[var(V::real("F_static_FL", "N", "Front-left absorber's force at rest (gas preload): carried by the static equilibrium, removed from F_FL")
        .parameter(0.0, "set per absorber")
        .range(-F_MAX, F_MAX))]
    pub f_static_fl: f64,
    #[var(V::real("F_static_FR", "N", "Front-right absorber's force at rest").parameter(0.0, "set per absorber").range(-F_MAX, F_MAX))]
    pub f_static_fr: f64,
    #[var(V::real("F_static_RL", "N", "Rear-left absorber's force at rest").parameter(0.0, "set per absorber").range(-F_MAX, F_MAX))]
    pub f_static_rl: f64,
    #[var(V::real("F_static_RR", "N", "Rear-right absorber's force at rest").parameter(0.0, "set per absorber").range(-F_MAX, F_MAX))]
    pub f_static_rr: f64,
    #[var(V::boolean("road_input", "Road from the inputs z_road_FL ... z_road_RR (true) or generated inside as two tracks of a profile of distance from G_q, waviness and road_seed (false)")
        .parameter(0.0, "user choice"))]
    pub road_input: bool,
    #[var(V::real("G_q", "m3", "ISO 8608 roughness G_d(n0) of the generated road (class mean: A 16e-6, B 64e-6, C 256e-6, D 1024e-6)")
        .parameter(256e-6, "ISO 8608 class C")
        .range(0.0, 1.0))]
    pub g_q: f64,
    #[var(V::real("waviness", "1", "ISO 8608 waviness w of the generated road: G_d(n) = G_q (n/n0)^-w").parameter(2.0, "ISO 8608").range(1.0, 3.0))]
    pub waviness: f64,
    #[var(V::real("speed", "m/s", "Vehicle speed over the generated road: the front axle is at distance speed*time, the rear a wheelbase behind")
        .parameter(60.0 / 3.6, "60 km/h")
        .range(0.0, 100.0))]
    pub speed: f64,
    #[var(V::real("road_seed", "1", "Seed of the generated road (a whole number, 0 to 2^53): its left and right tracks are independent")
        .parameter(0.0, "user choice")
        .range(0.0, SEED_MAX))]
    pub road_seed: f64,
    #[var(V::real("v_piston_FL", "m/s", "Front-left suspension extension rate (body point minus wheel), > 0 extension: connect to its absorber's v").output())]
    pub v_piston_fl: f64,
    #[var(V::real("v_piston_FR", "m/s", "Front-right suspension extension rate: connect to its absorber's v").output())]
    pub v_piston_fr: f64,
    #[var(V::real("v_piston_RL", "m/s", "Rear-left suspension extension rate: connect to its absorber's v").output())]
    pub v_piston_rl: f64,
    #[var(V::real("v_piston_RR", "m/s", "Rear-right suspension extension rate: connect to its absorber's v").output())]
    pub v_piston_rr: f64,
    #[var(V::real("travel_FL", "m", "Front-left suspension travel from static equilibrium, > 0 extension").display("mm").output())]
    pub travel_fl: f64,
    #[var(V::real("travel_FR", "m", "Front-right suspension travel from static equilibrium").display("mm").output())]
    pub travel_fr: f64,
    #[var(V::real("travel_RL", "m", "Rear-left suspension travel from static equilibrium").display("mm").output())]
    pub travel_rl: f64,
    #[var(V::real("travel_RR", "m", "Rear-right suspension travel from static equilibrium").display("mm").output())]
    pub travel_rr: f64,
    #[var(V::real("a_heave", "m/s2", "Body heave acceleration at the centre of gravity (co-simulation: the mean over the last step)").output())]
    pub a_heave: f64,
    #[var(V::real("a_pitch", "rad/s2", "Body pitch acceleration, > 0 nose up (co-simulation: the mean over the last step)").output())]
    pub a_pitch: f64,
    #[var(V::real("a_roll", "rad/s2", "Body roll acceleration, > 0 left side up (co-simulation: the mean over the last step)").output())]
    pub a_roll: f64,
    #[var(V::real("F_tyre_FL", "N", "Front-left dynamic tyre load: road contact force minus its static value, > 0 more load").output())]
    pub f_tyre_fl: f64,
    #[var(V::real("F_tyre_FR", "N", "Front-right dynamic tyre load").output())]
    pub f_tyre_fr: f64,
    #[var(V::real("F_tyre_RL", "N", "Rear-left dynamic tyre load").output())]
    pub f_tyre_rl: f64,
    #[var(V::real("F_tyre_RR", "N", "Rear-right dynamic tyre load").output())]
    pub f_tyre_rr: f64,
    #[var(V::real("z_r_FL", "m", "Road height under the front-left tyre, > 0 up").display("mm").output())]
    pub z_r_fl: f64,
    #[var(V::real("z_r_FR", "m", "Road height under the front-right tyre").display("mm").output())]
    pub z_r_fr: f64,
    #[var(V::real("z_r_RL", "m", "Road height under the rear-left tyre").display("mm").output())]
    pub z_r_rl: f64,
    #[var(V::real("z_r_RR", "m", "Road height under the rear-right tyre").display("mm").output())]
    pub z_r_rr: f64,
    #[var(V::real("z_body", "m", "Body heave at the centre of gravity from static equilibrium, > 0 up").display("mm").output().state(0.01, "der(z_body)", "m/s"))]
    pub z_body: f64,
    #[var(V::real("pitch", "rad", "Body pitch from static equilibrium, > 0 nose up").display("deg").output().state(0.01, "der(pitch)", "rad/s"))]
    pub pitch: f64,
    #[var(V::real("roll", "rad", "Body roll from static equilibrium, > 0 left side up").display("deg").output().state(0.01, "der(roll)", "rad/s"))]
    pub roll: f64,
    #[var(V::real("z_wheel_FL", "m", "Front-left wheel height from static equilibrium, > 0 up").display("mm").output().state(0.01, "der(z_wheel_FL)", "m/s"))]
    pub z_wheel_fl: f64,
    #[var(V::real("z_wheel_FR", "m", "Front-right wheel height from static equilibrium").display("mm").output().state(0.01, "der(z_wheel_FR)", "m/s"))]
    pub z_wheel_fr: f64,
    #[var(V::real("z_wheel_RL", "m", "Rear-left wheel height from static equilibrium").display("mm").output().state(0.01, "der(z_wheel_RL)", "m/s"))]
    pub z_wheel_rl: f64,
    #[var(V::real("z_wheel_RR", "m", "Rear-right wheel height from static equilibrium").display("mm").output().state(0.01, "der(z_wheel_RR)", "m/s"))]
    pub z_wheel_rr: f64,
    #[var(V::real("v_body", "m/s", "Body heave velocity, > 0 up").output().state(0.1, "der(v_body)", "m/s2"))]
    pub v_body: f64,
    #[var(V::real("w_pitch", "rad/s", "Body pitch rate, > 0 nose up").output().state(0.1, "der(w_pitch)", "rad/s2"))]
    pub w_pitch: f64,
    #[var(V::real("w_roll", "rad/s", "Body roll rate, > 0 left side up").output().state(0.1, "der(w_roll)", "rad/s2"))]
    pub w_roll: f64,
    #[var(V::real("v_wheel_FL", "m/s", "Front-left wheel vertical velocity, > 0 up").output().state(0.1, "der(v_wheel_FL)", "m/s2"))]
    pub v_wheel_fl: f64,
    #[var(V::real("v_wheel_FR", "m/s", "Front-right wheel vertical velocity").output().state(0.1, "der(v_wheel_FR)", "m/s2"))]
    pub v_wheel_fr: f64,
    #[var(V::real("v_wheel_RL", "m/s", "Rear-left wheel vertical velocity").output().state(0.1, "der(v_wheel_RL)", "m/s2"))]
    pub v_wheel_rl: f64,
    #[var(V::real("v_wheel_RR", "m/s", "Rear-right wheel vertical velocity").output().state(0.1, "der(v_wheel_RR)", "m/s2"))]
    pub v_wheel_rr: f64,
    /// No step taken since initialisation: the first takes the absorbers at rest.
    at_rest: bool,
    /// The time of the equations (Model Exchange) [s].
    time: f64,
    /// Each wheel's road height [m] and rate [m/s] there (Model Exchange
    /// reads them for every evaluation at one time: worked out once per time).
    road_now: [(f64, f64); CORNERS],
    /// Initialised, not yet placed on the road at the start time.
    unplaced: bool,
    /// The generated road's two tracks, left and right (rebuilt when
    /// missing, after a restored state too).
    #[serde(skip)]
    tracks: Option<[Track; 2]>,
    /// The exact steps of the last two step sizes (rebuilt after a restore).
    #[serde(skip)]
    exact: ExactSteps<N>,
}

impl System for FullCar {
    const IDENTIFIER: &'static str = "FullCar";
    const DESCRIPTION: &'static str = "Full car (7 DOF, paper 003) on two ISO 8608 tracks, to drive four absorber FMUs";

    fn initialize(&mut self) -> Result<(), String> {
        let b = &self.body;
        positive(&[
            ("m_body", b.m_body),
            ("I_pitch", b.i_pitch),
            ("I_roll", b.i_roll),
            ("a", b.a),
            ("b", b.b),
            ("track_front", b.track_front),
            ("track_rear", b.track_rear),
            ("m_u_front", b.m_u_front),
            ("m_u_rear", b.m_u_rear),
            ("k_s_front", b.k_s_front),
            ("k_s_rear", b.k_s_rear),
            ("k_t", b.k_t),
        ])?;
        non_negative(&[
            ("c_t", b.c_t),
            ("c_p_front", b.c_p_front),
            ("c_p_rear", b.c_p_rear),
            ("k_arb_front", b.k_arb_front),
            ("k_arb_rear", b.k_arb_rear),
            ("m_absorber_FL", b.m_absorber_fl),
            ("m_absorber_FR", b.m_absorber_fr),
            ("m_absorber_RL", b.m_absorber_rl),
            ("m_absorber_RR", b.m_absorber_rr),
            ("G_q", self.g_q),
        ])?;
        road::check(self.road_seed, self.road_input, self.speed)?;
        // Initialised again in initialization mode after a set (the initial
        // unknowns follow the values set so far): the tracks of the
        // parameters before go (no step has filled the exact steps yet, and
        // `place` sets the time).
        (self.at_rest, self.tracks) = (true, None);
        self.place(0.0);
        self.unplaced = true;
        Ok(())
    }

    fn step(&mut self, t: f64, h: f64, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        // What can fail comes first: a refused step changes nothing.
        let mass_inverse = self.mass_inverse()?;
        let body = self.body;
        let build = |s: &_, h| Propagator::new_on_heap(s, h, 0);
        self.exact.over(h, || body.system_matrix(&mass_inverse), build)?;
        if std::mem::take(&mut self.unplaced) {
            self.place(t);
        }
        // The body's rates at the step's start, before held roads' jumps
        // kick it: the accelerations are the means over the step, the kicks
        // included.
        let start = self.qd();
        let roads = self.roads_over(t, h, &mass_inverse);
        let kick = self.qd() - start;
        let forces = if self.at_rest { [0.0; CORNERS] } else { self.suspension_forces() };
        let y = self.held(forces, roads.map(|r| r.mean), roads.map(|r| r.mean_rate));
        let (end, change) = self.exact.over(h, || body.system_matrix(&mass_inverse), build)?.span(&y);
        self.set_states(&end);
        let mean = |k: usize| (change[DOF + k] + kick[k]) / h;
        (self.a_heave, self.a_pitch, self.a_roll) = (mean(0), mean(1), mean(2));
        self.write(roads.map(|r| (r.end, r.rate)));
        self.at_rest = false;
        Ok(())
    }

    fn model_exchange(&self) -> Result<(), String> {
        road::model_exchange(self.road_input, self.body.c_t)
    }

    /// The first time set after initialisation (or the first step's) is the
    /// start: the car is placed on the road there.
    fn set_time(&mut self, t: f64) {
        if std::mem::take(&mut self.unplaced) {
            self.place(t);
        }
        self.time = t;
        if !self.road_input {
            self.road_now = self.roads_at(t);
        }
    }

    fn outputs(&mut self) {
        let roads = self.road_now();
        let d = self.rates_at(roads);
        (self.a_heave, self.a_pitch, self.a_roll) = (d[DOF], d[DOF + 1], d[DOF + 2]);
        self.write(roads);
    }

    fn rates(&self, dx: &mut [f64]) {
        dx.copy_from_slice(self.rates_at(self.road_now()).as_slice());
    }
}

impl FullCar {
    /// The body's heave, pitch, roll and the wheels' heights.
    fn q(&self) -> Q {
        Q::from([self.z_body, self.pitch, self.roll, self.z_wheel_fl, self.z_wheel_fr, self.z_wheel_rl, self.z_wheel_rr])
    }

    fn qd(&self) -> Q {
        Q::from([self.v_body, self.w_pitch, self.w_roll, self.v_wheel_fl, self.v_wheel_fr, self.v_wheel_rl, self.v_wheel_rr])
    }

    /// Write q and q̇ from the first rows of `y`.
    fn set_states(&mut self, y: &State) {
        [self.z_body, self.pitch, self.roll, self.z_wheel_fl, self.z_wheel_fr, self.z_wheel_rl, self.z_wheel_rr] =
            std::array::from_fn(|k| y[k]);
        [self.v_body, self.w_pitch, self.w_roll, self.v_wheel_fl, self.v_wheel_fr, self.v_wheel_rl, self.v_wheel_rr] =
            std::array::from_fn(|k| y[DOF + k]);
    }

    /// The state and held inputs: q, q̇, the forces on the suspensions and
    /// each wheel's road height and rate.
    fn held(&self, forces: [f64; CORNERS], z: [f64; CORNERS], rate: [f64; CORNERS]) -> State {
        let (q, qd) = (self.q(), self.qd());
        State::from_fn(|k, _| match k {
            k if k < DOF => q[k],
            k if k < 2 * DOF => qd[k - DOF],
            k if k < 2 * DOF + CORNERS => forces[k - 2 * DOF],
            k if k < 2 * DOF + 2 * CORNERS => z[k - 2 * DOF - CORNERS],
            k => rate[k - 2 * DOF - 2 * CORNERS],
        })
    }

    /// The forces on the suspensions [N]: each absorber's force less its
    /// rest value, carried by the static equilibrium the coordinates start
    /// from. At the first step the car is at rest in that equilibrium
    /// (masters differ in what they pass before the absorbers have stepped),
    /// so the step takes the rest values whatever the inputs.
    fn suspension_forces(&self) -> [f64; CORNERS] {
        [self.f_fl - self.f_static_fl, self.f_fr - self.f_static_fr, self.f_rl - self.f_static_rl, self.f_rr - self.f_static_rr]
    }

    fn z_road(&self) -> [f64; CORNERS] {
        [self.z_road_fl, self.z_road_fr, self.z_road_rl, self.z_road_rr]
    }

    fn z_r(&self) -> [f64; CORNERS] {
        [self.z_r_fl, self.z_r_fr, self.z_r_rl, self.z_r_rr]
    }

    fn mass_inverse(&self) -> Result<Matrix, StepFailure> {
        self.body.mass_inverse().ok_or_else(|| StepFailure { done: 0.0, reason: "the mass matrix is singular".to_string() })
    }

    /// The generated road's tracks (built on first use).
    fn tracks(&mut self) -> &mut [Track; 2] {
        let (g_q, w, seed) = (self.g_q, self.waviness, self.road_seed as u64);
        self.tracks.get_or_insert_with(|| [0, 1].map(|side| Track::new(g_q, w, track_seed(seed, side))))
    }

    /// How far the rear wheels run behind the front ones on each track,
    /// the left (FL, RL) and the right (FR, RR) [m].
    fn wheelbase(&self) -> f64 {
        self.body.a + self.body.b
    }

    /// Each wheel's road height [m] and rate [m/s] at time `t` [s]: the
    /// inputs held, or the generated tracks at the wheels' distances.
    fn roads_at(&mut self, t: f64) -> [(f64, f64); CORNERS] {
        if self.road_input {
            return self.z_road().map(|z| (z, 0.0));
        }
        let (speed, l) = (self.speed, self.wheelbase());
        let [left, right] = self.tracks();
        let ([fl, rl], [fr, rr]) = (left.at_and_behind(speed * t, l, speed), right.at_and_behind(speed * t, l, speed));
        [fl, fr, rl, rr]
    }

    /// The road now (Model Exchange): the inputs as set, or the generated
    /// road at the time last set.
    fn road_now(&self) -> [(f64, f64); CORNERS] {
        if self.road_input {
            self.z_road().map(|z| (z, 0.0))
        } else {
            self.road_now
        }
    }

    /// Each wheel's road over a step of `h` from `t` [s]: the inputs held
    /// (their jumps since the last step are the tyre dampers' impulses, see
    /// [`Self::road_jump`]), or the generated tracks as `super::road` reads
    /// them over a step.
    fn roads_over(&mut self, t: f64, h: f64, mass_inverse: &Matrix) -> [OverStep; CORNERS] {
        if self.road_input {
            self.road_jump(mass_inverse);
            return self.z_road().map(|z| OverStep { end: z, rate: 0.0, mean: z, mean_rate: 0.0 });
        }
        let (speed, front, l) = (self.speed, road::end_distance(self.speed, t, h), self.wheelbase());
        let [left, right] = self.tracks();
        let ([fl, rl], [fr, rr]) = (left.over_and_behind(front, l, speed, h), right.over_and_behind(front, l, speed, h));
        [fl, fr, rl, rr]
    }

    /// A held road input moves in steps; each tyre damper turns a step of
    /// Δz into an impulse c_t·Δz on its wheel, which the mass matrix
    /// spreads to the body where absorber inertias couple them.
    fn road_jump(&mut self, mass_inverse: &Matrix) {
        let (z_road, z_r) = (self.z_road(), self.z_r());
        let impulse = (0..CORNERS).fold(Q::zeros(), |p, i| p + self.body.c_t * (z_road[i] - z_r[i]) * Body::wheel(i));
        let kick = mass_inverse * impulse;
        let qd = self.qd() + kick;
        [self.v_body, self.w_pitch, self.w_roll, self.v_wheel_fl, self.v_wheel_fr, self.v_wheel_rl, self.v_wheel_rr] =
            std::array::from_fn(|k| qd[k]);
    }

    /// At rest on the road at time `t` [s]: the static equilibrium on the
    /// four heights there, with the outputs of that state (the tyre dampers
    /// take the road's rates).
    fn place(&mut self, t: f64) {
        let roads = self.roads_at(t);
        // The declared ranges and the checks of initialize keep K regular.
        let q = self.body.at_rest_on(roads.map(|r| r.0)).unwrap_or_else(Q::zeros);
        let mut y = State::zeros();
        y.fixed_rows_mut::<DOF>(0).copy_from(&q);
        self.set_states(&y);
        (self.a_heave, self.a_pitch, self.a_roll) = (0.0, 0.0, 0.0);
        self.write(roads);
        (self.time, self.road_now) = (t, roads);
    }

    /// The time derivatives of (q, q̇) at the present state and inputs, on
    /// the roads `roads` (height, rate): the rows of the system matrix the
    /// step exponentiates.
    fn rates_at(&self, roads: [(f64, f64); CORNERS]) -> SVector<f64, { 2 * DOF }> {
        let Ok(mass_inverse) = self.mass_inverse() else { return SVector::repeat(f64::NAN) };
        let y = self.held(self.suspension_forces(), roads.map(|r| r.0), roads.map(|r| r.1));
        (self.body.system_matrix(&mass_inverse) * y).fixed_rows::<{ 2 * DOF }>(0).into_owned()
    }

    /// The corner outputs of the present state on the roads `roads`
    /// (height, rate): travels, extension rates, dynamic tyre loads and the
    /// road heights.
    fn write(&mut self, roads: [(f64, f64); CORNERS]) {
        let (q, qd) = (self.q(), self.qd());
        let corner = |i: usize| self.body.corner(i);
        [self.travel_fl, self.travel_fr, self.travel_rl, self.travel_rr] = std::array::from_fn(|i| corner(i).dot(&q));
        [self.v_piston_fl, self.v_piston_fr, self.v_piston_rl, self.v_piston_rr] = std::array::from_fn(|i| corner(i).dot(&qd));
        let (k_t, c_t) = (self.body.k_t, self.body.c_t);
        [self.f_tyre_fl, self.f_tyre_fr, self.f_tyre_rl, self.f_tyre_rr] =
            std::array::from_fn(|i| -(k_t * (q[3 + i] - roads[i].0) + c_t * (qd[3 + i] - roads[i].1)));
        [self.z_r_fl, self.z_r_fr, self.z_r_rl, self.z_r_rr] = roads.map(|r| r.0);
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Complex, SMatrix};

    use super::*;
    use crate::model::{Silent, SystemAdapter};
    use crate::physics::road::Profile;
    use crate::vehicle::quarter_car::QuarterCar;

    const NX: usize = 2 * DOF;

    fn car(setup: impl FnOnce(&mut FullCar)) -> FullCar {
        let mut c = SystemAdapter::<FullCar>::default().model;
        setup(&mut c);
        c.initialize().unwrap();
        c
    }

    fn steps(c: &mut FullCar, t0: f64, h: f64, n: usize) {
        for k in 0..n {
            c.step(t0 + k as f64 * h, h, &mut Silent).unwrap();
        }
    }

    /// Initialised again after a parameter set (as in initialization mode,
    /// where the initial unknowns follow the values set so far), the car
    /// drives on the road of the parameters set: the same bits as a car
    /// initialised with them once.
    #[test]
    fn initialised_again_the_car_drives_on_the_road_set_since() {
        let [again, once, first] = crate::vehicle::roads_after_initialising_again(
            |seed| car(|c| c.road_seed = seed),
            |c, seed| c.road_seed = seed,
            |c: &FullCar| c.z_r().to_vec(),
        );
        assert_eq!(again, once);
        assert_ne!(once, first, "the two seeds' roads differ");
    }

    /// Model Exchange's rates are the derivatives of the exact steps' path:
    /// from a moving car on a held road (road_input, c_t = 0: as Model
    /// Exchange runs it), the one-sided second-order difference of steps of δ
    /// and 2δ = 20 µs, to 1.4e-7 of the largest rate (measured; the
    /// difference's own O(δ²) error).
    #[test]
    fn the_model_exchange_rates_are_the_steps_derivatives() {
        let mut c = car(|c| (c.road_input, c.body.c_t) = (true, 0.0));
        // Placed at rest by the first step, then a road that has moved.
        steps(&mut c, 0.0, 1e-3, 1);
        (c.z_road_fl, c.z_road_rr) = (0.02, -0.01);
        steps(&mut c, 1e-3, 1e-3, 29);
        assert_eq!(c.model_exchange(), Ok(()));
        let worst = crate::vehicle::rates_against_steps(&mut c, 0.03, |c: &FullCar| [c.q().as_slice(), c.qd().as_slice()].concat());
        assert!(worst <= 2.8e-7, "{worst} of the largest rate");
    }

    /// Model Exchange is offered unless a road input must give its rate
    /// (road_input with a tyre damper).
    #[test]
    fn model_exchange_is_refused_where_the_road_rate_is_needed() {
        assert_eq!(car(|_| {}).model_exchange(), Ok(()));
        assert_eq!(car(|c| (c.road_input, c.body.c_t) = (true, 0.0)).model_exchange(), Ok(()));
        let refused = car(|c| (c.road_input, c.body.c_t) = (true, 500.0)).model_exchange().unwrap_err();
        assert!(refused.contains("c_t = 500"), "{refused}");
    }

    /// A held road input that jumps kicks the wheels through the tyre
    /// dampers (c_t·Δz), and the body through the absorbers' inertias in
    /// the mass matrix: the step's mean accelerations include the kick, so
    /// each is its rate's whole change over the step over h (to 32 ulps of
    /// the rates, measured: the step's end and its integral of q̈ are two
    /// products of the propagator).
    #[test]
    fn the_mean_accelerations_include_the_road_jumps_kick() {
        let mut c = car(|c| {
            c.road_input = true;
            (c.body.c_t, c.body.m_absorber_fl, c.body.m_absorber_rr) = (500.0, 20.0, 20.0);
        });
        let h = 1e-3;
        // The first step places the car on the road as it is then.
        steps(&mut c, 0.0, h, 1);
        for k in 1..6 {
            c.z_road_fl = 0.01 * k as f64;
            let (v0, w0, r0) = (c.v_body, c.w_pitch, c.w_roll);
            c.step(k as f64 * h, h, &mut Silent).unwrap();
            for (a, before, after) in [(c.a_heave, v0, c.v_body), (c.a_pitch, w0, c.w_pitch), (c.a_roll, r0, c.w_roll)] {
                let (dv, scale) = (after - before, before.abs().max(after.abs()));
                assert!((a * h - dv).abs() <= 64.0 * f64::EPSILON * scale, "step {k}: {a} m/s2 over {h} s against a change of {dv}");
            }
        }
    }

    /// The equations as the FMU evaluates them (Model Exchange), column by
    /// column: ẋ = A·x + B·z_road for the states x = (q, q̇) and the road
    /// heights (road_input, no force).
    fn linearised(c: &FullCar) -> (SMatrix<f64, NX, NX>, SMatrix<f64, NX, CORNERS>) {
        let mut probe = c.clone();
        probe.road_input = true;
        let mut a = SMatrix::<f64, NX, NX>::zeros();
        for k in 0..NX {
            probe.set_states(&State::from_fn(|j, _| if j == k { 1.0 } else { 0.0 }));
            a.set_column(k, &probe.rates_at([(0.0, 0.0); CORNERS]));
        }
        probe.set_states(&State::zeros());
        let b =
            SMatrix::<f64, NX, CORNERS>::from_fn(|j, i| probe.rates_at(std::array::from_fn(|m| (if m == i { 1.0 } else { 0.0 }, 0.0)))[j]);
        (a, b)
    }

    /// The natural frequencies [rad/s] of an undamped car, ascending: from
    /// the eigenvalues −ω² of its equations' acceleration block.
    fn natural_frequencies(c: &FullCar) -> Vec<f64> {
        let (a, _) = linearised(c);
        let block = a.fixed_view::<DOF, DOF>(DOF, 0).into_owned();
        let mut w: Vec<f64> = block.complex_eigenvalues().iter().map(|l| (-l.re).sqrt()).collect();
        w.sort_by(f64::total_cmp);
        w
    }

    /// The two natural frequencies [rad/s] of an undamped quarter car with
    /// an absorber inertia m_a between its masses: det(K − ω²M) = 0 is
    /// a₂ω⁴ + a₁ω² + a₀ = 0.
    fn quarter_car_frequencies(m_s: f64, m_u: f64, m_a: f64, k_s: f64, k_t: f64) -> [f64; 2] {
        let a2 = m_s * m_u + m_a * (m_s + m_u);
        let a1 = -((m_s + m_a) * (k_s + k_t) + k_s * m_u - k_s * m_a);
        let a0 = k_s * k_t;
        let root = (a1 * a1 - 4.0 * a2 * a0).sqrt();
        [((-a1 - root) / (2.0 * a2)).sqrt(), ((-a1 + root) / (2.0 * a2)).sqrt()]
    }

    /// Front and rear apart (I_pitch = m·a·b puts the body's mass at the
    /// axles): an undamped car whose axles differ in everything.
    fn decoupled(c: &mut FullCar) {
        let b = &mut c.body;
        (b.m_body, b.a, b.b, b.i_pitch, b.i_roll) = (1000.0, 1.0, 1.6, 1000.0 * 1.0 * 1.6, 500.0);
        (b.m_u_front, b.m_u_rear, b.k_s_front, b.k_s_rear, b.k_t, b.c_t) = (35.0, 30.0, 20e3, 17e3, 180e3, 0.0);
        (b.m_absorber_fl, b.m_absorber_fr, b.m_absorber_rl, b.m_absorber_rr) = (40.0, 40.0, 25.0, 25.0);
    }

    fn close(x: f64, y: f64, rtol: f64) -> bool {
        (x - y).abs() <= rtol * y.abs()
    }

    /// Heave and pitch: with the body's mass at the axles, the four heave
    /// and pitch frequencies are the front and the rear quarter car's
    /// (each with its share of the body, m·b/(2L) and m·a/(2L), and its
    /// absorber inertia), to 1e-9.
    #[test]
    fn heave_and_pitch_frequencies_are_each_axle_s_quarter_car() {
        let c = car(decoupled);
        let w = natural_frequencies(&c);
        let b = &c.body;
        let l = b.a + b.b;
        let front = quarter_car_frequencies(0.5 * b.m_body * b.b / l, b.m_u_front, b.m_absorber_fl, b.k_s_front, b.k_t);
        let rear = quarter_car_frequencies(0.5 * b.m_body * b.a / l, b.m_u_rear, b.m_absorber_rl, b.k_s_rear, b.k_t);
        for expected in front.into_iter().chain(rear) {
            assert!(w.iter().any(|&x| close(x, expected, 1e-9)), "{expected} rad/s is not among {w:?}");
        }
    }

    /// Roll and warp on a car the same front and rear, with anti-roll bars:
    /// roll is the quarter car of m_s = I_roll/t² on the spring k_s + 2·k_arb,
    /// warp (front and rear rolled against each other) a wheel hop on
    /// k_s + 2·k_arb + k_t with the body still, heave and pitch paper 002's
    /// quarter car twice: all seven frequencies, to 1e-9.
    #[test]
    fn roll_and_warp_frequencies_are_their_closed_forms() {
        let c = car(|c| {
            let b = &mut c.body;
            (b.i_roll, b.c_t, b.k_arb_front, b.k_arb_rear) = (450.0, 0.0, 6e3, 6e3);
            (b.m_absorber_fl, b.m_absorber_fr, b.m_absorber_rl, b.m_absorber_rr) = (30.0, 30.0, 30.0, 30.0);
        });
        let b = &c.body;
        let (m_a, t, k_bar) = (30.0, b.track_front, b.k_s_front + 2.0 * b.k_arb_front);
        let heave = quarter_car_frequencies(300.0, 40.0, m_a, 15e3, 150e3);
        let roll = quarter_car_frequencies(b.i_roll / (t * t), 40.0, m_a, k_bar, 150e3);
        let warp = ((k_bar + 150e3) / (40.0 + m_a)).sqrt();
        let mut expected = vec![heave[0], heave[0], heave[1], heave[1], roll[0], roll[1], warp];
        expected.sort_by(f64::total_cmp);
        let w = natural_frequencies(&c);
        assert!(w.iter().zip(&expected).all(|(x, y)| close(*x, *y, 1e-9)), "{w:?} vs {expected:?}");
    }

    /// The heave and pitch responses to the front road (both front wheels
    /// alike) with passive dampers: the front quarter car's body motion
    /// X_f = −D₁₂·k_t·Z / det D, D the dynamic stiffness on (z_s, z_u),
    /// shared as heave b·X_f/L and pitch X_f/L, from 0.5 to 30 Hz, to 1e-9.
    #[test]
    fn heave_and_pitch_transfer_functions_are_the_front_quarter_car_s() {
        let c = car(|c| {
            decoupled(c);
            (c.body.c_p_front, c.body.c_p_rear) = (1200.0, 1000.0);
        });
        let (a, b) = linearised(&c);
        let body = &c.body;
        let (l, m_s, m_u, m_a, k_s, k_t, c_p) = (
            body.a + body.b,
            0.5 * body.m_body * body.b / (body.a + body.b),
            body.m_u_front,
            body.m_absorber_fl,
            body.k_s_front,
            body.k_t,
            body.c_p_front,
        );
        let front_road = b.column(0) + b.column(1);
        for f in [0.5, 1.2, 3.0, 9.0, 30.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let iw = Complex::new(0.0, w);
            let d11 = k_s + iw * c_p - w * w * (m_s + m_a);
            let d12 = -(k_s + iw * c_p) + w * w * m_a;
            let d22 = k_s + k_t + iw * c_p - w * w * (m_u + m_a);
            let x_f = -d12 * k_t / (d11 * d22 - d12 * d12);
            let resolvent = SMatrix::<Complex<f64>, NX, NX>::identity() * iw - a.map(|x| Complex::new(x, 0.0));
            let x = resolvent.lu().solve(&front_road.map(|x| Complex::new(x, 0.0))).unwrap();
            for (got, expected) in [(x[0], x_f * body.b / l), (x[1], x_f / l)] {
                assert!((got - expected).norm() <= 1e-9 * expected.norm(), "{f} Hz: {got} vs {expected}");
            }
        }
    }

    /// A road the same under both sides, symmetric forces, and the body's
    /// mass at the axles: the car is two quarter cars, front and rear, each
    /// the `QuarterCar` with its share of the body (a random road and force
    /// history, 2 s at 1 ms; to 1e-10 of the peaks).
    #[test]
    fn symmetric_excitation_makes_two_quarter_cars() {
        let full_setup = |c: &mut FullCar| {
            decoupled(c);
            (c.body.c_t, c.body.c_p_front, c.body.c_p_rear, c.road_input) = (150.0, 900.0, 700.0, true);
            (c.f_static_fl, c.f_static_fr, c.f_static_rl, c.f_static_rr) = (-300.0, -300.0, 80.0, 80.0);
        };
        let mut full = car(full_setup);
        let body = full.body;
        let l = body.a + body.b;
        let quarter = |m_s, m_u, m_a, k_s, c_p, f_static| {
            let mut q = SystemAdapter::<QuarterCar>::default().model;
            (q.m_s, q.m_u, q.m_absorber, q.k_s, q.k_t, q.c_t, q.c_p, q.f_static, q.road_input) =
                (m_s, m_u, m_a, k_s, body.k_t, body.c_t, c_p, f_static, true);
            q.initialize().unwrap();
            q
        };
        let mut front = quarter(0.5 * body.m_body * body.b / l, body.m_u_front, body.m_absorber_fl, body.k_s_front, body.c_p_front, -300.0);
        let mut rear = quarter(0.5 * body.m_body * body.a / l, body.m_u_rear, body.m_absorber_rl, body.k_s_rear, body.c_p_rear, 80.0);
        let h = 1e-3;
        let (mut worst, mut peak) = (0.0f64, 0.0f64);
        for k in 0..2000 {
            let t = k as f64 * h;
            let (zf, zr) = (0.02 * libm::sin(7.0 * t) + 0.005 * libm::sin(61.0 * t), 0.015 * libm::sin(5.0 * t + 1.0));
            let (ff, fr) = (-300.0 + 400.0 * libm::sin(23.0 * t), 80.0 + 250.0 * libm::cos(17.0 * t));
            (full.z_road_fl, full.z_road_fr, full.z_road_rl, full.z_road_rr) = (zf, zf, zr, zr);
            (full.f_fl, full.f_fr, full.f_rl, full.f_rr) = (ff, ff, fr, fr);
            (front.z_road, front.f_absorber, rear.z_road, rear.f_absorber) = (zf, ff, zr, fr);
            full.step(t, h, &mut Silent).unwrap();
            front.step(t, h, &mut Silent).unwrap();
            rear.step(t, h, &mut Silent).unwrap();
            let pairs = [
                (full.z_body + body.a * full.pitch, front.z_body),
                (full.z_body - body.b * full.pitch, rear.z_body),
                (full.z_wheel_fr, front.z_wheel),
                (full.z_wheel_rl, rear.z_wheel),
                (full.travel_fl, front.travel),
                (full.travel_rr, rear.travel),
                (full.v_piston_fr, front.v_piston),
                (full.v_piston_rl, rear.v_piston),
            ];
            for (x, y) in pairs {
                (worst, peak) = (worst.max((x - y).abs()), peak.max(y.abs()));
            }
            assert!(
                full.roll.abs() < 1e-12 && (full.f_tyre_fl - front.f_tyre).abs() <= 1e-8 * front.f_tyre.abs().max(1.0),
                "{} {} {}",
                full.roll,
                full.f_tyre_fl,
                front.f_tyre
            );
        }
        assert!(worst <= 1e-10 * peak, "worst {worst} of {peak}");
    }

    /// The absorbers' forces at rest are carried by the equilibrium: with
    /// each passing its rest force, on a level road, the car stays at rest
    /// (1000 steps, the state 0 to the bit).
    #[test]
    fn the_absorbers_rest_forces_are_carried_by_the_equilibrium() {
        let mut c = car(|c| {
            c.road_input = true;
            (c.f_static_fl, c.f_static_fr, c.f_static_rl, c.f_static_rr) = (-464.23, -464.23, 120.0, 35.0);
        });
        (c.f_fl, c.f_fr, c.f_rl, c.f_rr) = (-464.23, -464.23, 120.0, 35.0);
        steps(&mut c, 0.0, 1e-3, 1000);
        assert!(c.q().iter().chain(c.qd().iter()).all(|&x| x == 0.0), "{} {}", c.q(), c.qd());
    }

    /// On a road with one corner raised by δ (a symmetric car), the static
    /// tyre loads are the force method's: corner springs
    /// k_c = k_s·k_t/(k_s + k_t) and a body that stays plane give the
    /// self-equilibrated loads k_c·δ/4·(1, −1, −1, 1), against which the
    /// car settles (to 1e-6 N).
    #[test]
    fn a_raised_corner_loads_the_tyres_as_the_force_method_says() {
        let delta = 0.03;
        let mut c = car(|c| {
            (c.road_input, c.body.c_p_front, c.body.c_p_rear) = (true, 2000.0, 2000.0);
        });
        c.z_road_fl = delta;
        steps(&mut c, 0.0, 0.05, 400);
        let k_c = 15e3 * 150e3 / (15e3 + 150e3);
        let expected = [1.0, -1.0, -1.0, 1.0].map(|s| s * k_c * delta / 4.0);
        let loads = [c.f_tyre_fl, c.f_tyre_fr, c.f_tyre_rl, c.f_tyre_rr];
        assert!(loads.iter().zip(expected).all(|(x, y)| (x - y).abs() < 1e-6), "{loads:?} vs {expected:?}");
        // Placed at rest on that road, it is there at once.
        let d = car(|d| (d.road_input, d.z_road_fl) = (true, delta));
        let placed = [d.f_tyre_fl, d.f_tyre_fr, d.f_tyre_rl, d.f_tyre_rr];
        assert!(placed.iter().zip(expected).all(|(x, y)| (x - y).abs() < 1e-6), "{placed:?} vs {expected:?}");
    }

    /// The road under each wheel: the left and right tracks
    /// (`track_seed(seed, 0)`, `1`) at the front axle's distance, the rears
    /// a wheelbase behind, the same bits at 10 µs, 0.1 ms, 1 ms and 10 ms
    /// steps (every 10 ms over 0.1 s).
    #[test]
    fn the_road_under_each_wheel_is_the_same_at_any_step() {
        let tracks = [0, 1].map(|side| Profile::new(256e-6, 2.0, track_seed(3, side)));
        let mut seen: Vec<Vec<[u64; 4]>> = Vec::new();
        for h in [1e-5, 1e-4, 1e-3, 1e-2f64] {
            let mut c = car(|c| c.road_seed = 3.0);
            let (n, every) = ((0.1 / h).round() as usize, (0.01 / h).round() as usize);
            let mut heights = Vec::new();
            for k in 0..n {
                c.step(k as f64 * h, h, &mut Silent).unwrap();
                if (k + 1) % every == 0 {
                    heights.push(c.z_r().map(f64::to_bits));
                }
            }
            seen.push(heights);
        }
        assert!(seen.iter().all(|s| s == &seen[0]) && seen[0].len() == 10);
        let (speed, l) = (60.0 / 3.6, 2.6);
        for (j, z) in seen[0].iter().enumerate() {
            let s = speed * (0.01 * (j + 1) as f64);
            // The front wheels to the bit; the rear ones, from the front's
            // phases rotated by the wheelbase, to the rounding of the
            // phases (bounded in physics::road's tests: < 4e-15 m here).
            assert_eq!(z[..2], [tracks[0].at(s).0, tracks[1].at(s).0].map(f64::to_bits), "at {} s", 0.01 * (j + 1) as f64);
            for (rear, track) in [(z[2], &tracks[0]), (z[3], &tracks[1])] {
                assert!((f64::from_bits(rear) - track.at(s - l).0).abs() < 4e-15, "at {} s", 0.01 * (j + 1) as f64);
            }
        }
    }

    /// The road is a function of distance: at 30 km/h each wheel meets at
    /// 4t the heights it meets at 120 km/h at t, to the bit (steps of 4 ms
    /// and 1 ms), and at 120 km/h the rear wheels meet the front wheels'
    /// heights a wheelbase later.
    #[test]
    fn the_road_is_the_same_at_any_speed() {
        let run = |kmh: f64, h: f64| {
            let mut c = car(|c| (c.speed, c.road_seed) = (kmh / 3.6, 11.0));
            (0..200)
                .map(|k| {
                    c.step(k as f64 * h, h, &mut Silent).unwrap();
                    c.z_r().map(f64::to_bits)
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(30.0, 4e-3), run(120.0, 1e-3));
        // 120 km/h at 0.1 ms: the wheelbase, 2.6 m, is 78 ms of it.
        let mut c = car(|c| (c.speed, c.road_seed, c.body.a, c.body.b) = (120.0 / 3.6, 11.0, 1.25, 1.25));
        let mut front = Vec::new();
        for k in 0..1500 {
            c.step(k as f64 * 1e-4, 1e-4, &mut Silent).unwrap();
            front.push([c.z_r_fl, c.z_r_fr]);
            if k >= 750 {
                let ahead = front[k - 750];
                assert!((c.z_r_rl - ahead[0]).abs() < 1e-15 && (c.z_r_rr - ahead[1]).abs() < 1e-15, "step {k}");
            }
        }
    }

    /// Every output is continuous down to the shortest steps a master
    /// takes: after 1 ms steps, a step of 10⁻¹³ or 10⁻¹⁵ s gives the
    /// equations' outputs at that state (Model Exchange's), the mean
    /// accelerations the accelerations, the tyre loads with the road's rate.
    #[test]
    fn outputs_are_continuous_down_to_a_femtosecond_step() {
        for h in [1e-13, 1e-15] {
            let mut c = car(|c| c.body.c_p_front = 800.0);
            steps(&mut c, 0.0, 1e-3, 300);
            (c.f_fl, c.f_rr) = (350.0, -200.0);
            let mut me = c.clone();
            me.set_time(0.3);
            me.outputs();
            c.step(0.3, h, &mut Silent).unwrap();
            let scale = |x: f64| 1e-6 * x.abs().max(1e-3);
            let outputs = |c: &FullCar| {
                [c.a_heave, c.a_pitch, c.a_roll, c.f_tyre_fl, c.f_tyre_rr, c.v_piston_fl, c.travel_rl, c.z_r_fr, c.z_body, c.v_wheel_rr]
            };
            for (x, y) in outputs(&c).into_iter().zip(outputs(&me)) {
                assert!(x.is_finite() && (x - y).abs() <= scale(y), "h = {h}: {:?} vs {:?}", outputs(&c), outputs(&me));
            }
        }
    }

    /// Exact: one 20 ms step lands where twenty 1 ms steps do, on a road
    /// input raised at one corner (stiff tyres, damped suspensions).
    #[test]
    fn the_step_is_exact_at_any_size() {
        let setup = |c: &mut FullCar| (c.road_input, c.body.c_p_front, c.body.c_p_rear) = (true, 1500.0, 1500.0);
        let (mut a, mut b) = (car(setup), car(setup));
        (a.z_road_rl, b.z_road_rl) = (0.01, 0.01);
        steps(&mut a, 0.0, 0.02, 1);
        steps(&mut b, 0.0, 0.001, 20);
        let (x, y) = (a.held([0.0; 4], [0.0; 4], [0.0; 4]), b.held([0.0; 4], [0.0; 4], [0.0; 4]));
        assert!((x - y).abs().max() <= 1e-12 * (1.0 + y.abs().max()), "{x} vs {y}");
    }

    /// The car starts at rest on its road at the start time: in the static
    /// equilibrium on the four heights there, every velocity 0, placed once.
    #[test]
    fn the_car_starts_at_rest_on_its_road_at_the_start_time() {
        let t0 = 0.37;
        let mut c = car(|c| c.road_seed = 2.0);
        c.set_time(t0);
        c.outputs();
        let z = c.z_r();
        let q = c.body.at_rest_on(z).unwrap();
        assert_eq!((c.q(), c.qd()), (q, Q::zeros()));
        assert!(z.iter().all(|z| z.abs() > 1e-4) && q.abs().max() > 1e-4, "a road away from 0: {z:?}");
        assert!(c.a_heave.abs() < 1e-9 && c.a_pitch.abs() < 1e-9 && c.a_roll.abs() < 1e-9, "the springs balance the body");
        c.set_time(t0 + 1e-3);
        assert_eq!(c.q(), q, "placed once, at the start");
    }

    /// A step beyond the exact step changes nothing and is refused.
    #[test]
    fn a_step_beyond_range_is_refused_and_changes_nothing() {
        let mut c = car(|c| c.road_input = true);
        c.z_road_fl = 0.01;
        let before = (c.q(), c.qd(), c.at_rest);
        assert!(c.step(0.0, 1e30, &mut Silent).is_err());
        assert_eq!((c.q(), c.qd(), c.at_rest), before);
        assert!(c.step(0.0, 1e-3, &mut Silent).is_ok());
    }
}
