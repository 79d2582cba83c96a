//! Armstrong/Stribeck friction (paper 004 eq. (33); paper 003 §3.3) with a
//! smooth sign, so the force is continuous through zero velocity and the
//! implicit integrator meets no discontinuity:
//! `F = √(2e)·(F_brk − F_c)·exp(−(v/v_st)²)·v/v_st + F_c·tanh(v/v_t) + σ·v`
//! with `v_st = √2·v_brk` and `v_t = v_brk/10` in the paper's parametrisation.
//! The same law serves the translational (N, m/s) and the rotational
//! (N·m, rad/s) form of eq. (33).

/// Stribeck friction law; all zero means frictionless.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stribeck {
    /// Coulomb level F_c [N or N·m], eq. (33)
    pub f_c: f64,
    /// Breakaway level F_brk [N or N·m], eq. (33); the Stribeck hump adds F_brk − F_c
    pub f_brk: f64,
    /// Stribeck velocity v_st = √2·v_brk [m/s or rad/s], eq. (33); 0 switches the hump off
    pub v_st: f64,
    /// Viscous coefficient f_v [N·s/m or N·m·s/rad], eq. (33)
    pub sigma: f64,
    /// Width of the smooth sign v_t = v_brk/10 [m/s or rad/s], eq. (33)
    pub v_t: f64,
}

impl Stribeck {
    /// Friction force opposing velocity `v` (same sign as v).
    pub fn force(&self, v: f64) -> f64 {
        self.stribeck(v) + self.coulomb(v) + self.sigma * v
    }

    /// The Coulomb term F_c·smooth_sign(v). Without a Coulomb level it is
    /// a signed zero, the sign of F_c times that of v (the smooth sign
    /// keeps the sign of v, ±0 included): F_c·sign(v) gives the same bits
    /// without the tanh (a rack-pinion's default).
    fn coulomb(&self, v: f64) -> f64 {
        if self.f_c == 0.0 {
            self.f_c * v.signum()
        } else {
            self.f_c * smooth_sign(v, self.v_t)
        }
    }

    /// The hump √(2e)(F_brk − F_c)·exp(−(v/v_st)²)·v/v_st: it peaks at
    /// v = v_st/√2 = v_brk with height F_brk − F_c.
    fn stribeck(&self, v: f64) -> f64 {
        if self.v_st > 0.0 {
            let u = v / self.v_st;
            (2.0 * std::f64::consts::E).sqrt() * (self.f_brk - self.f_c) * libm::exp(-u * u) * u
        } else {
            0.0
        }
    }

    /// Breakaway velocity v_brk [m/s or rad/s] of eq. (33).
    pub fn breakaway_velocity(&self) -> f64 {
        self.v_st / std::f64::consts::SQRT_2
    }

    /// Set v_st and v_t from the breakaway velocity as eq. (33) does.
    pub fn set_breakaway_velocity(&mut self, v_brk: f64) {
        self.v_st = std::f64::consts::SQRT_2 * v_brk;
        self.v_t = v_brk / 10.0;
    }

    pub fn check(&self, name: &str) -> Result<(), String> {
        let all = [self.f_c, self.f_brk, self.v_st, self.sigma, self.v_t];
        if all.iter().all(|x| x.is_finite() && *x >= 0.0) {
            Ok(())
        } else {
            Err(format!("{name} friction parameters must be finite and >= 0, got {self:?}"))
        }
    }
}

/// tanh(v / width): a sign function without a jump (width 0: plain sign).
pub fn smooth_sign(v: f64, width: f64) -> f64 {
    if width > 0.0 {
        libm::tanh(v / width)
    } else {
        v.signum() * (v != 0.0) as u8 as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> Stribeck {
        let mut f = Stribeck { f_c: 10.0, f_brk: 15.0, sigma: 2.0, ..Default::default() };
        f.set_breakaway_velocity(0.01);
        f
    }

    #[test]
    fn breakaway_force_is_reached_at_the_breakaway_velocity() {
        let f = law();
        // tanh(10) = 1 − 4e-9: F(v_brk) = F_brk + f_v·v_brk.
        assert!((f.force(0.01) - (15.0 + 2.0 * 0.01)).abs() < 1e-6, "{}", f.force(0.01));
        // ... and it is the maximum of the hump.
        let peak = (1..2000).map(|k| f.force(k as f64 * 1e-5) - 2.0 * k as f64 * 1e-5).fold(0.0, f64::max);
        assert!((peak - 15.0).abs() < 1e-3, "{peak}");
    }

    #[test]
    fn odd_smooth_and_coulomb_plus_viscous_at_speed() {
        let f = law();
        assert_eq!(f.force(0.0), 0.0);
        assert!((f.force(0.3) + f.force(-0.3)).abs() < 1e-12);
        assert!((f.force(1.0) - 12.0).abs() < 1e-9);
        // Continuous through zero: tiny velocity, tiny force.
        assert!(f.force(1e-9).abs() < 1e-4);
    }

    #[test]
    fn without_a_coulomb_level_the_term_is_the_signed_zero_of_the_smooth_sign() {
        for f_c in [0.0, -0.0] {
            for v_t in [1e-3, 0.0] {
                let law = Stribeck { f_c, v_t, ..Default::default() };
                for v in [0.3, -0.3, 0.0, -0.0, 1e-300, -50.0, f64::INFINITY, f64::NEG_INFINITY] {
                    assert_eq!(law.coulomb(v).to_bits(), (f_c * smooth_sign(v, v_t)).to_bits(), "F_c {f_c}, v_t {v_t}, v {v}");
                }
            }
        }
    }

    #[test]
    fn without_a_hump_it_is_the_smooth_coulomb_law() {
        let f = Stribeck { f_c: 3.0, v_t: 1e-3, ..Default::default() };
        assert_eq!(f.force(2e-3), 3.0 * libm::tanh(2.0));
    }
}
