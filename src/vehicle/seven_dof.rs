//! The 7-DOF full car of paper 003 §5.1 (its Fig. 12, right): a rigid body
//! in heave, pitch and roll on four suspension corners, each wheel on a
//! linear tyre. This file is its physical description and the matrices
//! made from it; `super::full_car` is the FMU around them.
//!
//! q = (z, θ, φ, z_FL, z_FR, z_RL, z_RR): body heave [m] up, pitch θ [rad]
//! nose up, roll φ [rad] left side up, wheel heights [m] up, all from the
//! static equilibrium on a level road (gravity and the absorbers' forces at
//! rest drop out). Corner i sits at (x_i, y_i) from the centre of gravity,
//! x forward and y to the left: FL (a, t_f/2), FR (a, −t_f/2),
//! RL (−b, t_r/2), RR (−b, −t_r/2). Its body point rises z + x_i·θ + y_i·φ
//! (small angles), so its suspension travel is s_i = c_i·q with
//! c_i = e_z + x_i·e_θ + y_i·e_φ − e_i (> 0 extension), and its tyre is
//! compressed by z_r,i − w_i·q with w_i = e_i. Then
//!
//! ```text
//! M·q̈ + C·q̇ + K·q = Σ_i (−F_i·c_i + (k_t·z_r,i + c_t·ż_r,i)·w_i)
//! M = diag(m_body, I_pitch, I_roll, m_u,f, m_u,f, m_u,r, m_u,r) + Σ_i m_a,i·c_i·c_iᵀ
//! K = Σ_i (k_s,i·c_i·c_iᵀ + k_t·w_i·w_iᵀ) + Σ_axles k_arb·d·dᵀ,  d = c_left − c_right
//! C = Σ_i (c_p,i·c_i·c_iᵀ + c_t·w_i·w_iᵀ)
//! ```
//!
//! with F_i the absorber's force less its rest value (> 0 in tension: it
//! pulls body and wheel together), m_a,i its rigid inertia (acting on the
//! corner's relative motion, as in the quarter car) and k_arb an anti-roll
//! bar, a spring on the difference of an axle's two travels (its roll
//! stiffness is k_arb·t²).

use nalgebra::{SMatrix, SVector};

/// Degrees of freedom and corners.
pub const DOF: usize = 7;
pub const CORNERS: usize = 4;
/// States and held inputs of a step: q, q̇, then per corner the force on
/// the suspension, the road height and the road rate.
pub const N: usize = 2 * DOF + 3 * CORNERS;

pub type Q = SVector<f64, DOF>;
pub type Matrix = SMatrix<f64, DOF, DOF>;
pub type System = SMatrix<f64, N, N>;

/// The corners in order, and which side each is on (true: left).
pub const NAMES: [&str; CORNERS] = ["FL", "FR", "RL", "RR"];
const LEFT: [bool; CORNERS] = [true, false, true, false];

/// The car's physical description: the FMU's parameters that enter its
/// equations.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Body {
    pub m_body: f64,
    pub i_pitch: f64,
    pub i_roll: f64,
    /// Centre of gravity to the front and to the rear axle [m].
    pub a: f64,
    pub b: f64,
    pub track_front: f64,
    pub track_rear: f64,
    /// Unsprung mass of one wheel, front and rear [kg].
    pub m_u_front: f64,
    pub m_u_rear: f64,
    /// Suspension spring of one corner, front and rear [N/m].
    pub k_s_front: f64,
    pub k_s_rear: f64,
    pub k_t: f64,
    pub c_t: f64,
    /// Passive damper of one corner in parallel with its absorber [N·s/m].
    pub c_p_front: f64,
    pub c_p_rear: f64,
    /// Anti-roll bar of each axle, as a spring on the two travels' difference [N/m].
    pub k_arb_front: f64,
    pub k_arb_rear: f64,
    /// The absorbers' rigid inertias at the pistons [kg].
    pub m_absorber_fl: f64,
    pub m_absorber_fr: f64,
    pub m_absorber_rl: f64,
    pub m_absorber_rr: f64,
}

impl Body {
    /// Position of corner `i` from the centre of gravity (x forward, y left) [m].
    pub fn position(&self, i: usize) -> (f64, f64) {
        let (x, track) = if i < 2 { (self.a, self.track_front) } else { (-self.b, self.track_rear) };
        (x, if LEFT[i] { 0.5 * track } else { -0.5 * track })
    }

    /// c_i: corner i's suspension travel is c_i·q.
    pub fn corner(&self, i: usize) -> Q {
        let (x, y) = self.position(i);
        let mut c = Q::zeros();
        (c[0], c[1], c[2], c[3 + i]) = (1.0, x, y, -1.0);
        c
    }

    /// w_i: wheel i's height is w_i·q.
    pub fn wheel(i: usize) -> Q {
        Q::from_fn(|k, _| if k == 3 + i { 1.0 } else { 0.0 })
    }

    fn per_corner(front: f64, rear: f64, i: usize) -> f64 {
        if i < 2 {
            front
        } else {
            rear
        }
    }

    /// The absorbers' rigid inertias, in corner order [kg].
    pub fn m_absorber(&self) -> [f64; CORNERS] {
        [self.m_absorber_fl, self.m_absorber_fr, self.m_absorber_rl, self.m_absorber_rr]
    }

    pub fn mass(&self) -> Matrix {
        let diagonal = Q::from([self.m_body, self.i_pitch, self.i_roll, self.m_u_front, self.m_u_front, self.m_u_rear, self.m_u_rear]);
        let m_a = self.m_absorber();
        (0..CORNERS).fold(Matrix::from_diagonal(&diagonal), |m, i| m + m_a[i] * self.corner(i) * self.corner(i).transpose())
    }

    pub fn stiffness(&self) -> Matrix {
        let tyres_and_springs = (0..CORNERS).fold(Matrix::zeros(), |k, i| {
            let (c, w) = (self.corner(i), Self::wheel(i));
            k + Self::per_corner(self.k_s_front, self.k_s_rear, i) * c * c.transpose() + self.k_t * w * w.transpose()
        });
        [(0, self.k_arb_front), (2, self.k_arb_rear)].iter().fold(tyres_and_springs, |k, &(left, k_arb)| {
            let d = self.corner(left) - self.corner(left + 1);
            k + k_arb * d * d.transpose()
        })
    }

    pub fn damping(&self) -> Matrix {
        (0..CORNERS).fold(Matrix::zeros(), |c_m, i| {
            let (c, w) = (self.corner(i), Self::wheel(i));
            c_m + Self::per_corner(self.c_p_front, self.c_p_rear, i) * c * c.transpose() + self.c_t * w * w.transpose()
        })
    }

    /// M⁻¹, if M is regular (the declared ranges keep it so).
    pub fn mass_inverse(&self) -> Option<Matrix> {
        self.mass().try_inverse()
    }

    /// y' = S·y for y = (q, q̇, F, z_r, ż_r), inputs held: q̈ = M⁻¹·(−K·q −
    /// C·q̇ − Σ F_i·c_i + Σ (k_t·z_r,i + c_t·ż_r,i)·w_i), with M⁻¹ =
    /// `mass_inverse`.
    pub fn system_matrix(&self, mass_inverse: &Matrix) -> System {
        let mut forces = SMatrix::<f64, DOF, N>::zeros();
        forces.fixed_view_mut::<DOF, DOF>(0, 0).copy_from(&-self.stiffness());
        forces.fixed_view_mut::<DOF, DOF>(0, DOF).copy_from(&-self.damping());
        for i in 0..CORNERS {
            forces.set_column(2 * DOF + i, &-self.corner(i));
            forces.set_column(2 * DOF + CORNERS + i, &(self.k_t * Self::wheel(i)));
            forces.set_column(2 * DOF + 2 * CORNERS + i, &(self.c_t * Self::wheel(i)));
        }
        let mut s = System::zeros();
        s.fixed_view_mut::<DOF, DOF>(0, DOF).fill_with_identity();
        s.fixed_view_mut::<DOF, N>(DOF, 0).copy_from(&(mass_inverse * forces));
        s
    }

    /// The static equilibrium on roads held at heights `z` [m], one per
    /// corner: K·q = Σ k_t·z_i·w_i. None if K is singular (a body on no
    /// spring).
    pub fn at_rest_on(&self, z: [f64; CORNERS]) -> Option<Q> {
        let load = (0..CORNERS).fold(Q::zeros(), |f, i| f + self.k_t * z[i] * Self::wheel(i));
        self.stiffness().lu().solve(&load)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body() -> Body {
        Body {
            m_body: 1205.0,
            i_pitch: 1950.0,
            i_roll: 450.0,
            a: 1.06,
            b: 1.59,
            track_front: 1.544,
            track_rear: 1.534,
            m_u_front: 45.0,
            m_u_rear: 40.0,
            k_s_front: 24e3,
            k_s_rear: 21e3,
            k_t: 220e3,
            c_t: 100.0,
            c_p_front: 1500.0,
            c_p_rear: 1200.0,
            k_arb_front: 8e3,
            k_arb_rear: 3e3,
            m_absorber_fl: 50.0,
            m_absorber_fr: 50.0,
            m_absorber_rl: 30.0,
            m_absorber_rr: 30.0,
        }
    }

    /// The matrices are those of the energies written corner by corner:
    /// ½·q̇ᵀMq̇ and ½·qᵀKq against the sums of each mass's and each
    /// spring's own, for a random state.
    #[test]
    fn the_matrices_hold_each_part_s_energy() {
        let c = body();
        let q = Q::from([0.01, -0.02, 0.015, 0.003, -0.004, 0.002, 0.001]);
        let qd = Q::from([0.3, 0.1, -0.2, 0.5, -0.4, 0.6, -0.1]);
        let point = |i: usize, v: &Q| {
            let (x, y) = c.position(i);
            v[0] + x * v[1] + y * v[2]
        };
        let travel = |i: usize, v: &Q| point(i, v) - v[3 + i];
        let wheels = [c.m_u_front, c.m_u_front, c.m_u_rear, c.m_u_rear];
        let kinetic = 0.5 * (c.m_body * qd[0] * qd[0] + c.i_pitch * qd[1] * qd[1] + c.i_roll * qd[2] * qd[2])
            + (0..4)
                .map(|i| 0.5 * wheels[i] * qd[3 + i] * qd[3 + i] + 0.5 * c.m_absorber()[i] * travel(i, &qd) * travel(i, &qd))
                .sum::<f64>();
        let springs = [c.k_s_front, c.k_s_front, c.k_s_rear, c.k_s_rear];
        let potential = (0..4).map(|i| 0.5 * springs[i] * travel(i, &q) * travel(i, &q) + 0.5 * c.k_t * q[3 + i] * q[3 + i]).sum::<f64>()
            + 0.5 * c.k_arb_front * (travel(0, &q) - travel(1, &q)) * (travel(0, &q) - travel(1, &q))
            + 0.5 * c.k_arb_rear * (travel(2, &q) - travel(3, &q)) * (travel(2, &q) - travel(3, &q));
        assert!((0.5 * (qd.transpose() * c.mass() * qd)[0] - kinetic).abs() < 1e-12 * kinetic);
        assert!((0.5 * (q.transpose() * c.stiffness() * q)[0] - potential).abs() < 1e-12 * potential);
    }

    /// At rest on a road raised evenly by 20 mm the car stands 20 mm
    /// higher, level, its springs as before; on one raised corner it is in
    /// equilibrium (the forces on every mass balance).
    #[test]
    fn the_rest_state_is_the_equilibrium_on_the_road() {
        let c = body();
        let q = c.at_rest_on([0.02; 4]).unwrap();
        let expected = Q::from([0.02, 0.0, 0.0, 0.02, 0.02, 0.02, 0.02]);
        assert!((q - expected).abs().max() < 1e-15, "{q}");
        let z = [0.03, 0.0, 0.0, 0.0];
        let q = c.at_rest_on(z).unwrap();
        let residual = c.stiffness() * q - (0..4).fold(Q::zeros(), |f, i| f + c.k_t * z[i] * Body::wheel(i));
        assert!(residual.abs().max() < 1e-9, "{residual}");
        assert!(q[1].abs() > 1e-4 && q[2].abs() > 1e-4, "a raised corner pitches and rolls the body: {q}");
    }

    /// The system matrix's acceleration rows solve M·q̈ = forces.
    #[test]
    fn the_system_matrix_is_newton_s_law() {
        let c = body();
        let s = c.system_matrix(&c.mass_inverse().unwrap());
        let y = SVector::<f64, N>::from_fn(|k, _| 0.01 * ((k * 7) % 5) as f64 - 0.02);
        let d = s * y;
        let (q, qd) = (y.fixed_rows::<DOF>(0).into_owned(), y.fixed_rows::<DOF>(DOF).into_owned());
        let forces = (0..4).fold(-c.stiffness() * q - c.damping() * qd, |f, i| {
            f - y[14 + i] * c.corner(i) + (c.k_t * y[18 + i] + c.c_t * y[22 + i]) * Body::wheel(i)
        });
        let qdd = d.fixed_rows::<DOF>(DOF).into_owned();
        assert!((c.mass() * qdd - forces).abs().max() < 1e-9, "{}", c.mass() * qdd - forces);
        assert_eq!(d.fixed_rows::<DOF>(0).into_owned(), qd);
        assert!(d.fixed_rows::<12>(2 * DOF).iter().all(|&x| x == 0.0), "the inputs are held");
    }
}
