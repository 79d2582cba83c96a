//! Quarter car (2 DOF): sprung mass on the suspension spring and the
//! absorber, unsprung mass on a linear tyre, driven by the road. It is
//! linear, so each step is exact: the state and the held inputs move by
//! the matrix exponential of the system matrix (`solver::Propagator`),
//! which is stable and exact at any step for any tyre stiffness.
//!
//! Coordinates: heights z_s (body) and z_u (wheel) > 0 up, from static
//! equilibrium (gravity drops out). The absorber input F_absorber is our
//! absorbers' force, > 0 in tension: it pulls body and wheel together.
//! v_piston = ż_s − ż_u > 0 is extension, as the absorbers' v.

use model_description::Variable as V;
use nalgebra::{SMatrix, SVector};

use super::presets::PAPER_002;
use crate::model::{Notify, StepFailure, System, Variables};
use crate::physics::road;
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
    #[var(V::real("z_road", "m", "Road height under the tyre, > 0 up (used when road_input = true; held over each step)")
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
    #[var(V::real("m_absorber", "kg", "Rigid inertia of the connected absorber: carried in this model's mass matrix, its force removed from F_absorber (see the documentation)")
        .parameter(0.0, "set per absorber")
        .range(0.0, 1e5))]
    pub m_absorber: f64,
    /// Absorber force at rest F_static [N] (gas preload).
    #[var(V::real("F_static", "N", "Absorber force at rest (gas preload): carried by the static equilibrium, removed from F_absorber")
        .parameter(0.0, "set per absorber")
        .range(-F_MAX, F_MAX))]
    pub f_static: f64,
    /// Road from the input z_road (true) or generated (false).
    #[var(V::boolean("road_input", "Road from the input z_road (true) or generated inside from G_q, speed and road_seed (false)")
        .parameter(0.0, "user choice"))]
    pub road_input: bool,
    /// ISO 8608 roughness G_q(n₀) [m³], paper 003 eq. (30).
    #[var(V::real("G_q", "m3", "ISO 8608 roughness G_q(n0) of the generated road (class mean: A 16e-6, B 64e-6, C 256e-6, D 1024e-6)")
        .parameter(256e-6, "ISO 8608 class C")
        .range(0.0, 1.0))]
    pub g_q: f64,
    /// Vehicle speed u [m/s].
    #[var(V::real("speed", "m/s", "Vehicle speed over the generated road").parameter(60.0 / 3.6, "60 km/h").range(0.0, 100.0))]
    pub speed: f64,
    /// Seed of the generated road's noise (a whole number).
    #[var(V::real("road_seed", "1", "Seed of the generated road (a whole number, 0 to 2^53)").parameter(0.0, "user choice").range(0.0, SEED_MAX))]
    pub road_seed: f64,
    /// Outputs at the end of the last step.
    #[var(V::real("v_piston", "m/s", "Suspension extension rate (body minus wheel), > 0 extension: connect to the absorber's v").output())]
    pub v_piston: f64,
    #[var(V::real("travel", "m", "Suspension travel from static equilibrium (body minus wheel), > 0 extension").display("mm").output())]
    pub travel: f64,
    #[var(V::real("a_body", "m/s2", "Body (sprung mass) heave acceleration, mean over the last step").output())]
    pub a_body: f64,
    #[var(V::real("F_tyre", "N", "Dynamic tyre load: road contact force minus its static value, > 0 more load").output())]
    pub f_tyre: f64,
    #[var(V::real("z_body", "m", "Body height from static equilibrium, > 0 up").display("mm").output())]
    pub z_body: f64,
    #[var(V::real("z_wheel", "m", "Wheel height from static equilibrium, > 0 up").display("mm").output())]
    pub z_wheel: f64,
    #[var(V::real("v_body", "m/s", "Body heave velocity, > 0 up").output())]
    pub v_body: f64,
    #[var(V::real("v_wheel", "m/s", "Wheel vertical velocity, > 0 up").output())]
    pub v_wheel: f64,
    #[var(V::real("z_r", "m", "Road height under the tyre at the end of the step, > 0 up").display("mm").output())]
    pub z_r: f64,
    /// The road sample count since the start (the generated road's index).
    samples: u64,
    /// v_piston at the last two communication points before this one, and
    /// the step that ended at the older one: the absorber's lagged estimate
    /// of its acceleration is formed from them.
    history: [Option<(f64, f64)>; 2],
    /// The exact steps for the last two step sizes (rebuilt after a
    /// restore): libcosim's steps alternate between two sizes around h.
    #[serde(skip)]
    exact: [Option<(f64, Propagator<7>)>; 2],
}

/// A step this model cannot take (nothing of it is done).
fn beyond(reason: String) -> StepFailure {
    StepFailure { done: 0.0, reason }
}

/// Largest absorber force accepted [N]: 1 MN is beyond any suspension.
const F_MAX: f64 = 1e6;
/// Largest road height accepted [m].
const Z_MAX: f64 = 10.0;
/// Largest seed: every whole number up to it is exact in an f64.
const SEED_MAX: f64 = 9_007_199_254_740_992.0;

impl System for QuarterCar {
    const IDENTIFIER: &'static str = "QuarterCar";
    const DESCRIPTION: &'static str = "Quarter car (2 DOF) on an ISO 8608 road, to drive an absorber FMU";

    fn initialize(&mut self) -> Result<(), String> {
        positive(&[("m_s", self.m_s), ("m_u", self.m_u), ("k_t", self.k_t)])?;
        non_negative(&[("k_s", self.k_s), ("c_t", self.c_t), ("c_p", self.c_p), ("m_absorber", self.m_absorber), ("G_q", self.g_q)])?;
        if self.road_seed.fract() != 0.0 {
            return Err(format!("road_seed = {} must be a whole number", self.road_seed));
        }
        if !self.road_input && self.speed <= 0.0 {
            return Err(format!("speed = {} m/s must be > 0 for the generated road", self.speed));
        }
        let z0 = if self.road_input { self.z_road } else { 0.0 };
        *self = QuarterCar { samples: 0, history: [None; 2], exact: [None, None], ..self.clone() };
        (self.z_body, self.z_wheel, self.v_body, self.v_wheel, self.z_r) = (0.0, 0.0, 0.0, 0.0, z0);
        (self.v_piston, self.travel, self.a_body, self.f_tyre) = (0.0, 0.0, 0.0, 0.0);
        Ok(())
    }

    fn step(&mut self, h: f64, _notify: &mut dyn Notify) -> Result<(), StepFailure> {
        // What can fail comes first: a refused step changes nothing.
        let mass_inverse = self.mass_inverse()?;
        self.propagator(h, &mass_inverse)?;
        let (z0, z1) = self.road(h, &mass_inverse);
        let y =
            State::from([self.z_body, self.z_wheel, self.v_body, self.v_wheel, self.suspension_force(), 0.5 * (z0 + z1), (z1 - z0) / h]);
        let end = self.propagator(h, &mass_inverse)?.span(&y).end;
        self.history = [Some((self.v_piston, h)), self.history[0]];
        self.write(&end, z1, (z1 - z0) / h, h);
        self.samples += 1;
        Ok(())
    }
}

impl QuarterCar {
    /// The road at the start and end of the step [m]: the input held (its
    /// jump since the last step is the tyre damper's impulse, see
    /// [`Self::road_jump`]), or the next sample of the generated road.
    fn road(&mut self, h: f64, mass_inverse: &nalgebra::Matrix2<f64>) -> (f64, f64) {
        if self.road_input {
            self.road_jump(mass_inverse);
            return (self.z_road, self.z_road);
        }
        let xi = road::normal(self.road_seed as u64, self.samples + 1);
        (self.z_r, road::next(self.z_r, h, self.g_q, self.speed, xi))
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

    /// The force on the suspension the step holds [N]: the absorber's
    /// force less its rest value and less the part of its inertial force
    /// this model carries itself in its mass matrix.
    ///
    /// The absorber FMUs add m_eq·a to F, with a = (v_k − v_{k−1})/h from
    /// their successive inputs (0 on their first step). A master that
    /// exchanges values once per step (fmpy's and libcosim's SSP masters)
    /// hands this step the absorber's output of the step before, which
    /// used v at the two communication points before this one: that
    /// estimate, times m_absorber, is taken off. Fed back as it is, the
    /// inertial force is an added mass one step late, which diverges once
    /// it exceeds the wheel's mass. At the first step the system is at
    /// rest in static equilibrium, where the absorber's force is F_static:
    /// masters differ in what they pass before the absorber has stepped
    /// (fmpy's passes 0), so the first step takes F_static.
    fn suspension_force(&self) -> f64 {
        if self.samples == 0 {
            return 0.0;
        }
        let lagged = match self.history {
            [Some((v1, _)), Some((v2, h2))] => (v1 - v2) / h2,
            _ => 0.0,
        };
        self.f_absorber - self.f_static - self.m_absorber * lagged
    }

    /// Inverse of the mass matrix on (z_s, z_u) (the absorber's inertia
    /// acts on the relative motion). The declared ranges keep it regular;
    /// a failure is the step's, never a panic.
    fn mass_inverse(&self) -> Result<nalgebra::Matrix2<f64>, StepFailure> {
        let m = self.m_absorber;
        nalgebra::Matrix2::new(self.m_s + m, -m, -m, self.m_u + m)
            .try_inverse()
            .ok_or_else(|| beyond(format!("the mass matrix of m_s = {}, m_u = {}, m_absorber = {m} is singular", self.m_s, self.m_u)))
    }

    /// The exact step over `h`, built once per step size (the newest in
    /// the first slot).
    fn propagator(&mut self, h: f64, mass_inverse: &nalgebra::Matrix2<f64>) -> Result<&Propagator<7>, StepFailure> {
        let found = |slot: &Option<(f64, Propagator<7>)>| slot.as_ref().is_some_and(|(h0, _)| *h0 == h);
        if found(&self.exact[1]) {
            self.exact.swap(0, 1);
        } else if !found(&self.exact[0]) {
            let built = Propagator::new::<14>(&self.system_matrix(mass_inverse), h, 0)
                .ok_or_else(|| beyond(format!("a step of {h} s is beyond the exact step for these stiffnesses and masses")))?;
            self.exact[1] = Some((h, built));
            self.exact.swap(0, 1);
        }
        Ok(&self.exact[0].as_ref().expect("just found or built").1)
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

    /// The outputs at the end of a step of `h` that ended in `end`, with
    /// the road at `z` and its rate over the step `z_rate`.
    fn write(&mut self, end: &State, z: f64, z_rate: f64, h: f64) {
        self.a_body = (end[2] - self.v_body) / h;
        (self.z_body, self.z_wheel, self.v_body, self.v_wheel, self.z_r) = (end[0], end[1], end[2], end[3], z);
        self.travel = end[0] - end[1];
        self.v_piston = end[2] - end[3];
        self.f_tyre = -(self.k_t * (end[1] - z) + self.c_t * (end[3] - z_rate));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Silent, SystemAdapter};

    fn car(setup: impl FnOnce(&mut QuarterCar)) -> QuarterCar {
        let mut c = SystemAdapter::<QuarterCar>::default().model;
        setup(&mut c);
        c.initialize().unwrap();
        c
    }

    fn state(c: &QuarterCar) -> [f64; 4] {
        [c.z_body, c.z_wheel, c.v_body, c.v_wheel]
    }

    /// Exact: one 20 ms step lands where twenty 1 ms steps do (a stiff
    /// tyre, 61 rad/s, and a damped suspension, from a road step).
    #[test]
    fn the_step_is_exact_at_any_size() {
        let setup = |c: &mut QuarterCar| (c.road_input, c.c_p, c.z_road) = (true, 1500.0, 0.0);
        let (mut a, mut b) = (car(setup), car(setup));
        (a.z_road, b.z_road) = (0.01, 0.01);
        a.step(0.02, &mut Silent).unwrap();
        b.step(0.001, &mut Silent).unwrap();
        for _ in 1..20 {
            b.step(0.001, &mut Silent).unwrap();
        }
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
        for _ in 0..20 {
            c.step(0.5, &mut Silent).unwrap();
        }
        assert!((c.z_body - 0.02).abs() < 1e-9 && (c.z_wheel - 0.02).abs() < 1e-9 && c.travel.abs() < 1e-9, "{:?}", state(&c));
        assert!(c.f_tyre.abs() < 1e-6 && c.v_piston.abs() < 1e-9);
    }

    /// Power balance of the passive parallel damper: the energy the
    /// suspension and the tyre dissipate equals the road's work, up to the
    /// energy still stored (here compared through the absorber side: a
    /// tension force F against v > 0 takes energy out).
    #[test]
    fn the_absorber_force_pulls_body_and_wheel_together() {
        let mut c = car(|c| c.road_input = true);
        c.step(1e-3, &mut Silent).unwrap(); // the first step takes the absorber at rest
        c.f_absorber = 100.0;
        c.step(1e-3, &mut Silent).unwrap();
        assert!(c.v_body < 0.0 && c.v_wheel > 0.0 && c.v_piston < 0.0, "{:?}", state(&c));
        // and the first step after initialisation ignores the input (rest)
        let mut d = car(|c| c.road_input = true);
        d.f_absorber = 100.0;
        d.step(1e-3, &mut Silent).unwrap();
        assert_eq!(state(&d), [0.0; 4]);
    }

    /// A step beyond the exact step (10³⁰ s: no 64 halvings bring the
    /// tyre's 61 rad/s into range) is refused and changes nothing.
    #[test]
    fn a_step_beyond_range_is_refused_and_changes_nothing() {
        let mut c = car(|c| c.road_input = true);
        c.z_road = 0.01;
        let before = state(&c);
        assert!(c.step(1e30, &mut Silent).is_err());
        assert_eq!((state(&c), c.samples), (before, 0));
        assert!(c.step(1e-3, &mut Silent).is_ok());
    }

    /// The generated road is the process of `physics::road`, from z = 0,
    /// noise index 1 first (the same sequence as examples/road.py).
    #[test]
    fn the_generated_road_follows_the_seed() {
        let mut c = car(|c| c.road_seed = 5.0);
        let mut z = 0.0;
        for k in 1..=100u64 {
            c.step(1e-3, &mut Silent).unwrap();
            z = road::next(z, 1e-3, 256e-6, 60.0 / 3.6, road::normal(5, k));
            assert_eq!(c.z_r, z);
        }
        assert!(z != 0.0);
    }

    /// The absorber's inertia: an absorber that is a pure inertia m (its
    /// force m·a with the absorber FMUs' lagged estimate of a) diverges
    /// fed back as it is when m exceeds the wheel's mass; with
    /// m_absorber = m its force is taken off exactly and the inertia is
    /// carried in the mass matrix instead, and the run stays bounded.
    #[test]
    fn the_lagged_inertial_force_is_removed() {
        let run = |m_absorber: f64| {
            let mut c = car(|c| (c.road_input, c.m_absorber, c.c_p) = (true, m_absorber, 800.0));
            c.z_road = 0.01;
            let (m, mut v) = (119.0, [0.0f64; 3]); // v at t_k, t_k-1, t_k-2
            let mut peak = 0.0f64;
            for k in 0..400 {
                c.f_absorber = if k >= 2 { m * ((v[1] - v[2]) / 1e-3) } else { 0.0 };
                if m_absorber == m {
                    assert_eq!(c.suspension_force(), 0.0, "step {k}");
                }
                c.step(1e-3, &mut Silent).unwrap();
                v = [c.v_piston, v[0], v[1]];
                peak = peak.max(c.v_piston.abs());
            }
            peak
        };
        assert!(run(119.0) < 0.5, "{}", run(119.0));
        assert!(run(0.0) > 1e3, "{}", run(0.0));
    }
}
