//! Quarter car (2 DOF): sprung mass on the suspension spring and the
//! absorber, unsprung mass on a linear tyre, driven by the road. It is
//! linear, so each communication step is exact: the state and the held
//! inputs move by the matrix exponential of the system matrix
//! (`super::exact`), stable and exact at any step for any tyre stiffness.
//! In Model Exchange the host integrates the same system matrix.
//!
//! Coordinates: heights z_s (body) and z_u (wheel) > 0 up, from static
//! equilibrium on a level road at height 0 (gravity drops out). The car
//! starts at rest on the road at the start time: both heights the road's
//! there (its static equilibrium on a road held at that height), both
//! velocities 0. The absorber input F_absorber is our
//! absorbers' force, > 0 in tension: it pulls body and wheel together.
//! v_piston = ż_s − ż_u > 0 is extension, as the absorbers' v. The
//! absorber's rigid inertia m_absorber (its `m_eq`, not part of its F) is
//! carried in this model's mass matrix.
//!
//! The road is a profile of distance (`physics::road`, read as
//! `super::road` says): the car at time t is at s = speed·t, on the same
//! heights at any step and any speed; or, for a measured road, the input
//! z_road.
use model_description::Variable as V;
use nalgebra::{SMatrix, SVector};

use super::exact::ExactSteps;
use super::presets::PAPER_002;
use super::road::{self, Track};
use super::{F_MAX, SEED_MAX, Z_MAX};
use crate::model::{Notify, StepFailure, System, Variables};
use crate::solver::Propagator;
use crate::validate::{non_negative, positive};

const P002: &str = "paper 002 Table 1";

/// States and held inputs of one step: z_s, z_u, ż_s, ż_u, then the force
/// on the suspension, the road height and the road rate.
type State = SVector<f64, 7>;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, Variables)]
pub struct QuarterCar {
    /// Absorber force F_absorber [N], > 0 in tension, input.
    #[var(V::real("F_absorber", "N", "Absorber force, positive in tension (pulls body and wheel together): connect the absorber's F")
        .input(0.0)
        .range(-F_MAX, F_MAX))]
    pub f_absorber: f64,
    /// Road height z_road [m] (used when road_input is true), input.
    #[var(V::real("z_road", "m", "Road height under the tyre, > 0 up (used when road_input = true; co-simulation holds it over each step)")
        .input(0.0)
        .range(-Z_MAX, Z_MAX))]
    pub z_road: f64,
    /// Sprung (body) mass of the corner m_s [kg].
    #[var(V::real("m_s", "kg", "Sprung mass carried by this corner").parameter(PAPER_002.m_s, P002).range(0.1, 1e5))]
    pub m_s: f64,
    /// Unsprung (wheel) mass m_u [kg].
    #[var(V::real("m_u", "kg", "Unsprung mass (wheel, hub, brake)").parameter(PAPER_002.m_u, P002).range(0.01, 1e4))]
    pub m_u: f64,
    /// Suspension spring stiffness k_s [N/m].
    #[var(V::real("k_s", "N/m", "Suspension spring stiffness").parameter(PAPER_002.k_s, P002).range(0.0, 1e9))]
    pub k_s: f64,
    /// Tyre stiffness k_t [N/m].
    #[var(V::real("k_t", "N/m", "Tyre vertical stiffness").parameter(PAPER_002.k_t, P002).range(1.0, 1e10))]
    pub k_t: f64,
    /// Tyre damping c_t [N·s/m] (printed "150 N/m" in paper 002, read as N·s/m).
    #[var(V::real("c_t", "N.s/m", "Tyre damping").parameter(PAPER_002.c_t, P002).range(0.0, 1e7))]
    pub c_t: f64,
    /// Passive damper in parallel with the absorber c_p [N·s/m].
    #[var(V::real("c_p", "N.s/m", "Passive damper in parallel with the absorber (0: the absorber replaces the damper)")
        .parameter(0.0, "user choice")
        .range(0.0, 1e7))]
    pub c_p: f64,
    /// Rigid inertia of the absorber at the piston m_absorber [kg].
    #[var(V::real("m_absorber", "kg", "Rigid inertia of the connected absorber (its m_eq, which its F leaves out): carried in this model's mass matrix between body and wheel")
        .parameter(0.0, "set per absorber")
        .range(0.0, 1e5))]
    pub m_absorber: f64,
    /// Absorber force at rest F_static [N] (gas preload).
    #[var(V::real("F_static", "N", "Absorber force at rest (gas preload): carried by the static equilibrium, removed from F_absorber")
        .parameter(0.0, "set per absorber")
        .range(-F_MAX, F_MAX))]
    pub f_static: f64,
    /// Road from the input z_road (true) or generated (false).
    #[var(V::boolean("road_input", "Road from the input z_road (true) or generated inside as a profile of distance from G_q, waviness and road_seed (false)")
        .parameter(0.0, "user choice"))]
    pub road_input: bool,
    /// ISO 8608 roughness G_d(n₀) [m³], paper 003 eq. (30).
    #[var(V::real("G_q", "m3", "ISO 8608 roughness G_d(n0) of the generated road (class mean: A 16e-6, B 64e-6, C 256e-6, D 1024e-6)")
        .parameter(256e-6, "ISO 8608 class C")
        .range(0.0, 1.0))]
    pub g_q: f64,
    /// ISO 8608 waviness w [-]: G_d(n) = G_q·(n/n₀)^(−w).
    #[var(V::real("waviness", "1", "ISO 8608 waviness w of the generated road: G_d(n) = G_q (n/n0)^-w").parameter(2.0, "ISO 8608").range(1.0, 3.0))]
    pub waviness: f64,
    /// Vehicle speed u [m/s].
    #[var(V::real("speed", "m/s", "Vehicle speed over the generated road: the car is at distance speed*time").parameter(60.0 / 3.6, "60 km/h").range(0.0, 100.0))]
    pub speed: f64,
    /// Seed of the generated road (a whole number).
    #[var(V::real("road_seed", "1", "Seed of the generated road (a whole number, 0 to 2^53)").parameter(0.0, "user choice").range(0.0, SEED_MAX))]
    pub road_seed: f64,
    /// Outputs at the end of the last step.
    #[var(V::real("v_piston", "m/s", "Suspension extension rate (body minus wheel), > 0 extension: connect to the absorber's v").output())]
    pub v_piston: f64,
    #[var(V::real("travel", "m", "Suspension travel from static equilibrium (body minus wheel), > 0 extension").display("mm").output())]
    pub travel: f64,
    #[var(V::real("a_body", "m/s2", "Body (sprung mass) heave acceleration (co-simulation: the mean over the last step)").output())]
    pub a_body: f64,
    #[var(V::real("F_tyre", "N", "Dynamic tyre load: road contact force minus its static value, > 0 more load").output())]
    pub f_tyre: f64,
    #[var(V::real("z_body", "m", "Body height from static equilibrium, > 0 up").display("mm").output().state(0.01, "der(z_body)", "m/s"))]
    pub z_body: f64,
    #[var(V::real("z_wheel", "m", "Wheel height from static equilibrium, > 0 up").display("mm").output().state(0.01, "der(z_wheel)", "m/s"))]
    pub z_wheel: f64,
    #[var(V::real("v_body", "m/s", "Body heave velocity, > 0 up").output().state(0.1, "der(v_body)", "m/s2"))]
    pub v_body: f64,
    #[var(V::real("v_wheel", "m/s", "Wheel vertical velocity, > 0 up").output().state(0.1, "der(v_wheel)", "m/s2"))]
    pub v_wheel: f64,
    #[var(V::real("z_r", "m", "Road height under the tyre, > 0 up").display("mm").output())]
    pub z_r: f64,
    /// No step taken since initialisation: the first takes the absorber at rest.
    at_rest: bool,
    /// The time of the equations (Model Exchange) [s].
    time: f64,
    /// The generated road's height and rate there (Model Exchange reads
    /// them for every evaluation at one time, the clones of a directional
    /// derivative too: worked out once per time).
    road_now: (f64, f64),
    /// Initialised, not yet placed on the road at the start time.
    unplaced: bool,
    /// The generated road (rebuilt from G_q, waviness and road_seed when
    /// missing, after a restored state too).
    #[serde(skip)]
    road: Option<Track>,
    /// The exact steps of the last two step sizes (rebuilt after a restore).
    #[serde(skip)]
    exact: ExactSteps<7>,
}

impl System for QuarterCar {
    const IDENTIFIER: &'static str = "QuarterCar";
    const DESCRIPTION: &'static str = "Quarter car (2 DOF) on an ISO 8608 road, to drive an absorber FMU";

    fn initialize(&mut self) -> Result<(), String> {
        positive(&[("m_s", self.m_s), ("m_u", self.m_u), ("k_t", self.k_t)])?;
        non_negative(&[("k_s", self.k_s), ("c_t", self.c_t), ("c_p", self.c_p), ("m_absorber", self.m_absorber), ("G_q", self.g_q)])?;
        road::check(self.road_seed, self.road_input, self.speed)?;
        // Initialised again in initialization mode after a set (the initial
        // unknowns follow the values set so far): the road of the
        // parameters before goes (no step has filled the exact steps yet, and
        // `place` sets the time).
        (self.at_rest, self.road) = (true, None);
        self.place(0.0);
        self.unplaced = true;
        Ok(())
    }

    fn step(&mut self, t: f64, h: f64, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        // What can fail comes first: a refused step changes nothing.
        let mass_inverse = self.mass_inverse()?;
        let system = self.system_matrix(&mass_inverse);
        self.exact.over(h, || system, |s, h| Propagator::new::<14>(s, h, 0))?;
        if std::mem::take(&mut self.unplaced) {
            self.place(t);
        }
        // The body's velocity at the step's start, before a held road's
        // jump kicks it: a_body is the mean over the step, the kick included.
        let v_start = self.v_body;
        let road = self.road_over(t, h, &mass_inverse);
        let force = if self.at_rest { 0.0 } else { self.suspension_force() };
        let y = State::from([self.z_body, self.z_wheel, self.v_body, self.v_wheel, force, road.mean, road.mean_rate]);
        let (end, change) = self.exact.over(h, || system, |s, h| Propagator::new::<14>(s, h, 0))?.span(&y);
        let kick = self.v_body - v_start;
        self.write(&end, (change[2] + kick) / h, road);
        self.at_rest = false;
        Ok(())
    }

    fn model_exchange(&self) -> Result<(), String> {
        road::model_exchange(self.road_input, self.c_t)
    }

    /// The first time set after initialisation (or the first step's) is the
    /// start: the car is placed on the road there.
    fn set_time(&mut self, t: f64) {
        if std::mem::take(&mut self.unplaced) {
            self.place(t);
        }
        self.time = t;
        if !self.road_input {
            self.road_now = self.road_at(t);
        }
    }

    fn outputs(&mut self) {
        let (z_r, rate) = self.road_now();
        let d = self.rates_at(z_r, rate);
        self.z_r = z_r;
        self.a_body = d[2];
        self.travel = self.z_body - self.z_wheel;
        self.v_piston = self.v_body - self.v_wheel;
        self.f_tyre = -(self.k_t * (self.z_wheel - z_r) + self.c_t * (self.v_wheel - rate));
    }

    fn rates(&self, dx: &mut [f64]) {
        let (z_r, rate) = self.road_now();
        dx.copy_from_slice(&self.rates_at(z_r, rate));
    }
}

impl QuarterCar {
    /// The generated road (built on first use).
    fn track(&mut self) -> &mut Track {
        let (g_q, w, seed) = (self.g_q, self.waviness, self.road_seed as u64);
        self.road.get_or_insert_with(|| Track::new(g_q, w, seed))
    }

    /// At rest on the road at time `t` [s], with the outputs of that state
    /// (the tyre damper takes the road's rate).
    fn place(&mut self, t: f64) {
        let (z_r, rate) = self.road_at(t);
        (self.z_body, self.z_wheel, self.v_body, self.v_wheel, self.z_r) = (z_r, z_r, 0.0, 0.0, z_r);
        (self.v_piston, self.travel, self.a_body, self.f_tyre) = (0.0, 0.0, 0.0, self.c_t * rate);
        (self.time, self.road_now) = (t, (z_r, rate));
    }

    /// The road now (Model Exchange): the input as set, or the generated
    /// road at the time last set.
    fn road_now(&self) -> (f64, f64) {
        if self.road_input {
            (self.z_road, 0.0)
        } else {
            self.road_now
        }
    }

    /// The road height [m] and its rate [m/s] at time `t` [s]: the input
    /// held, or the generated profile at distance speed·t.
    fn road_at(&mut self, t: f64) -> (f64, f64) {
        if self.road_input {
            return (self.z_road, 0.0);
        }
        let speed = self.speed;
        self.track().at(speed * t, speed)
    }

    /// The road of a step of `h` from `t` [s]: the input held (its jump
    /// since the last step is the tyre damper's impulse, see
    /// [`Self::road_jump`]), or the generated profile as `super::road`
    /// reads it over a step.
    fn road_over(&mut self, t: f64, h: f64, mass_inverse: &nalgebra::Matrix2<f64>) -> road::OverStep {
        if self.road_input {
            self.road_jump(mass_inverse);
            let z = self.z_road;
            return road::OverStep { end: z, rate: 0.0, mean: z, mean_rate: 0.0 };
        }
        let speed = self.speed;
        self.track().over(road::end_distance(speed, t, h), speed, h)
    }

    /// A held road input moves in steps; the tyre damper turns each step of
    /// Δz into an impulse c_t·Δz on the wheel (and through the mass matrix,
    /// on the body when m_absorber couples them).
    fn road_jump(&mut self, mass_inverse: &nalgebra::Matrix2<f64>) {
        let dz = self.z_road - self.z_r;
        let kick = mass_inverse * nalgebra::Vector2::new(0.0, self.c_t * dz);
        self.v_body += kick[0];
        self.v_wheel += kick[1];
    }

    /// The force on the suspension [N]: the absorber's force less its rest
    /// value, carried by the static equilibrium the coordinates start from.
    /// At the first step the system is at rest in that equilibrium (masters
    /// differ in what they pass before the absorber has stepped: fmpy's
    /// passes 0), so the step takes F_static whatever the input.
    fn suspension_force(&self) -> f64 {
        self.f_absorber - self.f_static
    }

    /// The time derivatives of (z_s, z_u, ż_s, ż_u) at the present state and
    /// inputs, on the road `z_r` [m] rising at `rate` [m/s]: the first rows
    /// of the system matrix the step exponentiates.
    fn rates_at(&self, z_r: f64, rate: f64) -> [f64; 4] {
        let Ok(mass_inverse) = self.mass_inverse() else { return [f64::NAN; 4] };
        let y = State::from([self.z_body, self.z_wheel, self.v_body, self.v_wheel, self.suspension_force(), z_r, rate]);
        let d = self.system_matrix(&mass_inverse) * y;
        [d[0], d[1], d[2], d[3]]
    }

    /// Inverse of the mass matrix on (z_s, z_u) (the absorber's inertia
    /// acts on the relative motion). The declared ranges keep it regular;
    /// a failure is the step's, never a panic.
    fn mass_inverse(&self) -> Result<nalgebra::Matrix2<f64>, StepFailure> {
        let m = self.m_absorber;
        nalgebra::Matrix2::new(self.m_s + m, -m, -m, self.m_u + m).try_inverse().ok_or_else(|| StepFailure {
            done: 0.0,
            reason: format!("the mass matrix of m_s = {}, m_u = {}, m_absorber = {m} is singular", self.m_s, self.m_u),
        })
    }

    /// y' = S·y for y = (z_s, z_u, ż_s, ż_u, F, z_r, ż_r), inputs held:
    /// M·q̈ = −K·q − C·q̇ − F·c + (k_t·z_r + c_t·ż_r)·w with c = (1, −1)
    /// (the suspension) and w = (0, 1) (the tyre).
    fn system_matrix(&self, mass_inverse: &nalgebra::Matrix2<f64>) -> SMatrix<f64, 7, 7> {
        let (ks, kt, cp, ct) = (self.k_s, self.k_t, self.c_p, self.c_t);
        let forces = SMatrix::<f64, 2, 7>::from_row_slice(&[
            -ks,
            ks,
            -cp,
            cp,
            -1.0,
            0.0,
            0.0, //
            ks,
            -ks - kt,
            cp,
            -cp - ct,
            1.0,
            kt,
            ct,
        ]);
        let accel = mass_inverse * forces;
        let mut s = SMatrix::<f64, 7, 7>::zeros();
        (s[(0, 2)], s[(1, 3)]) = (1.0, 1.0);
        s.fixed_view_mut::<2, 7>(2, 0).copy_from(&accel);
        s
    }

    /// The outputs at the end of a step that ended in `end`, with the
    /// body's mean acceleration over it `a_body` and the road there.
    fn write(&mut self, end: &State, a_body: f64, road: road::OverStep) {
        self.a_body = a_body;
        (self.z_body, self.z_wheel, self.v_body, self.v_wheel, self.z_r) = (end[0], end[1], end[2], end[3], road.end);
        self.travel = end[0] - end[1];
        self.v_piston = end[2] - end[3];
        self.f_tyre = -(self.k_t * (end[1] - road.end) + self.c_t * (end[3] - road.rate));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Silent, SystemAdapter};
    use crate::physics::road::Profile;

    fn car(setup: impl FnOnce(&mut QuarterCar)) -> QuarterCar {
        let mut c = SystemAdapter::<QuarterCar>::default().model;
        setup(&mut c);
        c.initialize().unwrap();
        c
    }

    fn state(c: &QuarterCar) -> [f64; 4] {
        [c.z_body, c.z_wheel, c.v_body, c.v_wheel]
    }

    /// `n` steps of `h` from time `t0`.
    fn steps(c: &mut QuarterCar, t0: f64, h: f64, n: usize) {
        for k in 0..n {
            c.step(t0 + k as f64 * h, h, &mut Silent).unwrap();
        }
    }

    /// A held road input that jumps kicks the wheel through the tyre damper
    /// (c_t·Δz), and the body through the absorber's inertia in the mass
    /// matrix: the step's mean body acceleration includes that kick, so it
    /// is the body velocity's whole change over the step over h (to 2.1 ulps
    /// of the velocity, measured; bound 4).
    #[test]
    fn the_mean_body_acceleration_includes_the_road_jumps_kick() {
        let mut c = car(|c| (c.road_input, c.c_t, c.m_absorber) = (true, 500.0, 20.0));
        let h = 1e-3;
        // The first step places the car on the road as it is then.
        steps(&mut c, 0.0, h, 1);
        for k in 1..6 {
            c.z_road = 0.01 * k as f64;
            let before = c.v_body;
            c.step(k as f64 * h, h, &mut Silent).unwrap();
            let (dv, scale) = (c.v_body - before, before.abs().max(c.v_body.abs()));
            assert!(
                (c.a_body * h - dv).abs() <= 4.0 * f64::EPSILON * scale,
                "step {k}: {} m/s2 over {h} s against a change of {dv}",
                c.a_body
            );
        }
    }

    /// Model Exchange's rates are the derivatives of the exact steps' path:
    /// from a moving car on a held road (road_input, c_t = 0: as Model
    /// Exchange runs it), the one-sided second-order difference of steps of δ
    /// and 2δ = 20 µs, to 1.4e-7 of the largest rate (measured; the
    /// difference's own O(δ²) error).
    #[test]
    fn the_model_exchange_rates_are_the_steps_derivatives() {
        let mut c = car(|c| (c.road_input, c.c_t) = (true, 0.0));
        // Placed at rest by the first step, then a road that has moved.
        steps(&mut c, 0.0, 1e-3, 1);
        c.z_road = 0.02;
        steps(&mut c, 1e-3, 1e-3, 29);
        assert_eq!(c.model_exchange(), Ok(()));
        let worst = crate::vehicle::rates_against_steps(&mut c, 0.03, |c: &QuarterCar| state(c).to_vec());
        assert!(worst <= 2.8e-7, "{worst} of the largest rate");
    }

    /// Model Exchange is offered unless a road input must give its rate
    /// (road_input with a tyre damper).
    #[test]
    fn model_exchange_is_refused_where_the_road_rate_is_needed() {
        assert_eq!(car(|_| {}).model_exchange(), Ok(()));
        assert_eq!(car(|c| (c.road_input, c.c_t) = (true, 0.0)).model_exchange(), Ok(()));
        let refused = car(|c| (c.road_input, c.c_t) = (true, 500.0)).model_exchange().unwrap_err();
        assert!(refused.contains("c_t = 500"), "{refused}");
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
            |c: &QuarterCar| vec![c.z_r],
        );
        assert_eq!(again, once);
        assert_ne!(once, first, "the two seeds' roads differ");
    }

    /// Exact: one 20 ms step lands where twenty 1 ms steps do (a stiff
    /// tyre, 61 rad/s, and a damped suspension, from a road step).
    #[test]
    fn the_step_is_exact_at_any_size() {
        let setup = |c: &mut QuarterCar| (c.road_input, c.c_p, c.z_road) = (true, 1500.0, 0.0);
        let (mut a, mut b) = (car(setup), car(setup));
        (a.z_road, b.z_road) = (0.01, 0.01);
        steps(&mut a, 0.0, 0.02, 1);
        steps(&mut b, 0.0, 0.001, 20);
        for (x, y) in state(&a).iter().zip(state(&b)) {
            assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{:?} vs {:?}", state(&a), state(&b));
        }
    }

    /// On a raised road the car settles at the new height (static
    /// equilibrium: both masses up by the step, travel 0).
    #[test]
    fn it_settles_on_a_raised_road() {
        let mut c = car(|c| (c.road_input, c.c_p) = (true, 1500.0));
        c.z_road = 0.02;
        steps(&mut c, 0.0, 0.5, 20);
        assert!((c.z_body - 0.02).abs() < 1e-9 && (c.z_wheel - 0.02).abs() < 1e-9 && c.travel.abs() < 1e-9, "{:?}", state(&c));
        assert!(c.f_tyre.abs() < 1e-6 && c.v_piston.abs() < 1e-9);
    }

    /// A tension force F against v > 0 takes energy out: it pulls body and
    /// wheel together; the first step after initialisation takes the
    /// absorber at rest whatever its input.
    #[test]
    fn the_absorber_force_pulls_body_and_wheel_together() {
        let mut c = car(|c| c.road_input = true);
        steps(&mut c, 0.0, 1e-3, 1);
        c.f_absorber = 100.0;
        steps(&mut c, 1e-3, 1e-3, 1);
        assert!(c.v_body < 0.0 && c.v_wheel > 0.0 && c.v_piston < 0.0, "{:?}", state(&c));
        let mut d = car(|c| c.road_input = true);
        d.f_absorber = 100.0;
        steps(&mut d, 0.0, 1e-3, 1);
        assert_eq!(state(&d), [0.0; 4]);
    }

    /// A step beyond the exact step (10³⁰ s: no 64 halvings bring the
    /// tyre's 61 rad/s into range) is refused and changes nothing.
    #[test]
    fn a_step_beyond_range_is_refused_and_changes_nothing() {
        let mut c = car(|c| c.road_input = true);
        c.z_road = 0.01;
        let before = state(&c);
        assert!(c.step(0.0, 1e30, &mut Silent).is_err());
        assert_eq!((state(&c), c.at_rest), (before, true));
        assert!(c.step(0.0, 1e-3, &mut Silent).is_ok());
    }

    /// The car starts at rest on the road at the start time: no spring
    /// force, the body unaccelerated, the wheel pushed by the tyre damper
    /// alone (c_t times the road's rate), the tyre load its formula's.
    #[test]
    fn the_car_starts_at_rest_on_the_road_at_the_start_time() {
        let t0 = 0.37;
        let mut c = car(|c| (c.road_seed, c.c_t) = (1.0, 150.0));
        c.set_time(t0);
        c.outputs();
        let (z, rate) = c.road_at(t0);
        assert!(z.abs() > 1e-3 && rate.abs() > 1e-3, "a road away from 0 at the start: {z} m, {rate} m/s");
        assert_eq!(state(&c), [z, z, 0.0, 0.0]);
        let mut dx = [0.0; 4];
        c.rates(&mut dx);
        // The spring forces cancel to rounding of the largest, the tyre's k_t·z.
        let (rounding, pushed) = (1e-15 * c.k_t * z.abs(), c.c_t * rate);
        assert!(dx[0] == 0.0 && dx[1] == 0.0 && dx[2].abs() * c.m_s <= rounding, "{dx:?}");
        assert!((dx[3] * c.m_u - pushed).abs() <= rounding, "{dx:?}: m_u·a_u against c_t·rate = {pushed}");
        assert_eq!((c.f_tyre, c.travel, c.v_piston), (pushed, 0.0, 0.0));
        c.set_time(t0 + 1e-3);
        assert_eq!(state(&c), [z, z, 0.0, 0.0], "placed once, at the start");
    }

    /// The generated road is the profile of `physics::road` at distance
    /// speed·t: the same heights at the same times whatever the step.
    #[test]
    fn the_generated_road_is_the_profile_at_speed_times_time() {
        let profile = Profile::new(256e-6, 2.0, 5);
        let (mut a, mut b) = (car(|c| c.road_seed = 5.0), car(|c| c.road_seed = 5.0));
        steps(&mut a, 0.0, 1e-3, 100);
        steps(&mut b, 0.0, 1e-2, 10);
        assert_eq!(a.z_r.to_bits(), b.z_r.to_bits());
        assert_eq!(a.z_r, profile.at(60.0 / 3.6 * 0.1).0);
        assert!(a.z_r != 0.0);
    }

    /// The continuous-time equations are the step's: over a step of 1 µs
    /// the state moves by the rates, to first order.
    #[test]
    fn the_rates_are_the_equations_the_step_integrates() {
        let mut c = car(|c| (c.c_p, c.m_absorber) = (800.0, 50.0));
        steps(&mut c, 0.0, 1e-3, 200);
        c.f_absorber = 300.0;
        c.set_time(0.2);
        c.outputs();
        let mut dx = [0.0; 4];
        c.rates(&mut dx);
        let (before, h) = (state(&c), 1e-6);
        c.step(0.2, h, &mut Silent).unwrap();
        for k in 0..4 {
            let moved = (state(&c)[k] - before[k]) / h;
            assert!((moved - dx[k]).abs() <= 1e-3 * dx[k].abs().max(1e-3), "state {k}: {moved} vs {}", dx[k]);
        }
    }

    /// Every output is continuous down to the shortest steps a master
    /// takes (OMSimulator ends 2000 steps of 1 ms with one of 1.1·10⁻¹³ s):
    /// such a step gives the equations' outputs at that state (Model
    /// Exchange's), the mean acceleration the acceleration, the tyre load
    /// with the road's rate, on the generated road and on a held input.
    #[test]
    fn outputs_are_continuous_down_to_a_femtosecond_step() {
        for (road_input, h) in [(false, 1.0947e-13), (false, 1e-15), (true, 1e-13)] {
            let mut c = car(|c| (c.road_input, c.c_p, c.m_absorber) = (road_input, 800.0, 50.0));
            c.z_road = 0.01;
            let t = 1.9999999999998905;
            steps(&mut c, 0.0, 1e-3, 1999);
            c.step(1.999, t - 1.999, &mut Silent).unwrap();
            c.f_absorber = 350.0;
            let mut me = c.clone();
            me.set_time(t);
            me.outputs();
            c.step(t, h, &mut Silent).unwrap();
            let outputs = |c: &QuarterCar| [c.a_body, c.f_tyre, c.v_piston, c.travel, c.z_r, c.z_body, c.v_wheel];
            for (x, y) in outputs(&c).into_iter().zip(outputs(&me)) {
                assert!(x.is_finite() && (x - y).abs() <= 1e-6 * y.abs().max(1e-3), "h = {h}: {:?} vs {:?}", outputs(&c), outputs(&me));
            }
        }
    }
}
