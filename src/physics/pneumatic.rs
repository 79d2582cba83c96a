//! Compressed-air components (the circuit of paper 002 Fig. 2,
//! docs/models/pneumatic.md): air on a polytrope through the ambient state, the ISO 6358
//! valve, a pressure regulator and a smooth valve opening.
//!
//! Every gas volume follows its own polytrope `p = p_a·(ρ/ρ_a)^n` through the
//! ambient state (a barotropic model: the polytropic index stands for the
//! heat exchange with the walls). That gives each volume an exact energy
//! function, so every throttling loss is a computed, non-negative power:
//! a mass flow ṁ from a volume at `h_u` into one at `h_d` dissipates
//! `ṁ·(h_u − h_d)`, with `h(p) = ∫_{p_a}^{p} dp/ρ` the flow exergy.

/// Specific gas constant of dry air R [J/(kg·K)].
pub const R_AIR: f64 = 287.05;
/// Reference density ρ₀ [kg/m³] of ISO 6358 conductances (ISO 8778 ANR air).
pub const RHO_ANR: f64 = 1.185;
/// Reference temperature T₀ [K] of ISO 6358 conductances (ISO 8778).
pub const T_ANR: f64 = 293.15;
/// Pressure ratio above which the ISO 6358 flow function is linearised, so
/// the flow has a finite slope at zero pressure difference (docs/models/pneumatic.md, section 2).
pub const R_LINEAR: f64 = 0.999;

/// Air on the polytrope `p/ρⁿ = p_a/ρ_aⁿ` through the ambient state.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Polytrope {
    /// Polytropic index n [-] (1 isothermal, 1.4 adiabatic)
    pub n: f64,
    /// Ambient pressure p_a [Pa]
    pub p_a: f64,
    /// Ambient temperature T_a [K]
    pub t_a: f64,
}

impl Polytrope {
    /// Ambient density ρ_a = p_a/(R·T_a) [kg/m³].
    pub fn rho_a(&self) -> f64 {
        self.p_a / (R_AIR * self.t_a)
    }

    /// The air at pressure p [Pa]: one logarithm and one `expm1` give
    /// T(p) = T_a·(p/p_a)^k, ρ(p) = p/(R·T) = ρ_a·(p/p_a)^(1/n) and the flow
    /// exergy h(p) = ∫_{p_a}^{p} dp/ρ = R·T_a·((p/p_a)^k − 1)/k, k = (n−1)/n
    /// (R·T_a·ln(p/p_a) at n = 1).
    pub fn at(&self, p: f64) -> Air {
        let k = (self.n - 1.0) / self.n;
        let ln_r = libm::log(p / self.p_a);
        let (g, t) = if k.abs() < 1e-12 {
            (ln_r, self.t_a)
        } else {
            let e = libm::expm1(k * ln_r);
            (e / k, self.t_a * (1.0 + e))
        };
        Air { p, rho: p / (R_AIR * t), h: R_AIR * self.t_a * g, t }
    }

    /// Available energy of a volume V [m³] of `air`: E = V·(ρ·h − (p − p_a)) [J],
    /// the work it gives expanding to ambient along its polytrope less the
    /// work of pushing back the atmosphere; ≥ 0, zero at p = p_a. Along the
    /// chamber equation `dE/dt = h·ṁ − (p − p_a)·dV/dt`.
    pub fn energy(&self, air: &Air, v: f64) -> f64 {
        v * (air.rho * air.h - (air.p - self.p_a))
    }

    /// Polytropic chamber equation dp/dt = n·p/V·(ṁ/ρ − dV/dt) [Pa/s] for a
    /// volume V [m³] changing at dV/dt [m³/s] with net inflow ṁ [kg/s].
    pub fn dp_dt(&self, air: &Air, v: f64, dv_dt: f64, mdot: f64) -> f64 {
        self.n * air.p / v * (mdot / air.rho - dv_dt)
    }
}

/// Air at one pressure on its polytrope ([`Polytrope::at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Air {
    /// Pressure p [Pa]
    pub p: f64,
    /// Density ρ [kg/m³]
    pub rho: f64,
    /// Flow exergy h [J/kg]
    pub h: f64,
    /// Temperature T [K]
    pub t: f64,
}

/// ISO 6358 valve: sonic conductance C and critical pressure ratio b.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Iso6358 {
    /// Sonic conductance C [m³/(s·Pa)]
    pub c: f64,
    /// Critical pressure ratio b [-]
    pub b: f64,
}

impl Iso6358 {
    /// Flow function ψ(r) of the pressure ratio r = p_d/p_u: 1 when choked
    /// (r ≤ b), the ISO 6358 ellipse above, linear to 0 for r > R_LINEAR.
    pub fn flow_function(&self, r: f64) -> f64 {
        let ellipse = |r: f64| {
            let s = (r - self.b) / (1.0 - self.b);
            (1.0 - s * s).max(0.0).sqrt()
        };
        if r <= self.b {
            1.0
        } else if r <= R_LINEAR {
            ellipse(r)
        } else if r < 1.0 {
            ellipse(R_LINEAR) * (1.0 - r) / (1.0 - R_LINEAR)
        } else {
            0.0
        }
    }

    /// Mass flow [kg/s] from p_u to p_d [Pa] with upstream temperature t_u
    /// [K]: ṁ = C·p_u·ρ₀·√(T₀/T_u)·ψ(p_d/p_u); zero when p_d ≥ p_u, so the
    /// same law is a check valve.
    pub fn mass_flow(&self, p_u: f64, p_d: f64, t_u: f64) -> f64 {
        if !Self::passes(p_u, p_d) {
            return 0.0;
        }
        self.c * p_u * RHO_ANR * (T_ANR / t_u).sqrt() * self.flow_function(p_d / p_u)
    }

    /// Whether air flows from p_u to p_d (not for p_u ≤ 0 or p_d ≥ p_u).
    fn passes(p_u: f64, p_d: f64) -> bool {
        !(p_u <= 0.0 || p_d >= p_u)
    }

    pub fn check(&self, name: &str) -> Result<(), String> {
        if !(self.c.is_finite() && self.c >= 0.0) {
            return Err(format!("sonic conductance C of the {name} = {} must be >= 0", self.c));
        }
        if !(0.0..R_LINEAR).contains(&self.b) {
            return Err(format!("critical pressure ratio b = {} must be in [0, {R_LINEAR})", self.b));
        }
        Ok(())
    }
}

/// Pressure regulator: outlet = smooth min(upstream, set point) over a
/// droop width, never above either.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Regulator {
    /// Set point p_set [Pa] (absolute)
    pub p_set: f64,
    /// Width of the smooth min Δp_reg [Pa]
    pub width: f64,
}

impl Regulator {
    /// Outlet pressure [Pa]: ½(p + p_set − √((p − p_set)² + Δp_reg²)).
    pub fn outlet(&self, p: f64) -> f64 {
        let d = p - self.p_set;
        0.5 * (p + self.p_set - (d * d + self.width * self.width).sqrt())
    }
}

/// Smooth opening in [0, 1]: 0 for x ≤ 0, 1 for x ≥ band, cubic between
/// (continuous slope, so the integrator meets no jump).
pub fn opening(x: f64, band: f64) -> f64 {
    let s = (x / band).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    const AIR: Polytrope = Polytrope { n: 1.2, p_a: 101_325.0, t_a: 293.15 };

    #[test]
    fn enthalpy_is_the_integral_of_dp_over_rho() {
        for gas in [AIR, Polytrope { n: 1.0, ..AIR }] {
            let (p, steps) = (5.2e5, 100_000);
            let dp = (p - gas.p_a) / steps as f64;
            let integral: f64 = (0..steps).map(|k| dp / gas.at(gas.p_a + (k as f64 + 0.5) * dp).rho).sum();
            assert!((gas.at(p).h / integral - 1.0).abs() < 1e-8);
        }
    }

    #[test]
    fn energy_is_zero_at_ambient_and_positive_elsewhere() {
        assert!(AIR.energy(&AIR.at(AIR.p_a), 1e-3).abs() < 1e-12);
        assert!(AIR.energy(&AIR.at(0.5e5), 1e-3) > 0.0 && AIR.energy(&AIR.at(5e5), 1e-3) > 0.0);
    }

    #[test]
    fn energy_rate_follows_the_chamber_equation() {
        // dE/dt = h·ṁ − (p − p_a)·dV/dt along dp/dt of the same volume.
        let (p, v, dv, mdot, dt) = (3e5, 2e-4, -1e-4, 2e-3, 1e-7);
        let dp = AIR.dp_dt(&AIR.at(p), v, dv, mdot);
        let de = (AIR.energy(&AIR.at(p + dp * dt), v + dv * dt) - AIR.energy(&AIR.at(p - dp * dt), v - dv * dt)) / (2.0 * dt);
        let expected = AIR.at(p).h * mdot - (p - AIR.p_a) * dv;
        assert!((de / expected - 1.0).abs() < 1e-6, "{de} vs {expected}");
    }

    #[test]
    fn iso6358_chokes_below_b_and_is_continuous_near_zero_dp() {
        let valve = Iso6358 { c: 3e-8, b: 0.3 };
        let choked = valve.mass_flow(5e5, 1e5, T_ANR);
        assert!((choked - 3e-8 * 5e5 * RHO_ANR).abs() < 1e-12);
        assert_eq!(valve.mass_flow(5e5, 0.5e5, T_ANR), choked);
        assert_eq!(valve.mass_flow(1e5, 1.1e5, T_ANR), 0.0);
        let tiny = valve.mass_flow(1e5 + 1e-3, 1e5, T_ANR);
        assert!(tiny > 0.0 && tiny < 1e-8);
        let (below, above) = (valve.flow_function(R_LINEAR - 1e-12), valve.flow_function(R_LINEAR + 1e-12));
        assert!((below - above).abs() < 1e-9);
    }

    #[test]
    fn regulator_never_exceeds_inlet_or_set_point() {
        let reg = Regulator { p_set: 5.2e5, width: 1e4 };
        for p in [1e5, 5.0e5, 5.2e5, 5.4e5, 7e5] {
            assert!(reg.outlet(p) <= p.min(reg.p_set));
        }
        assert!((reg.outlet(7e5) - 5.2e5).abs() < 200.0);
    }
}
