//! Oil-circuit components (paper 000 §3): laminar line, spring-loaded check
//! valve, positive-displacement motor, and the smooth floors that keep
//! pressures and gas volumes physical. Regularisations are smooth so the
//! implicit integrator and a co-simulation master meet no kink or jump.

/// Laminar (Hagen–Poiseuille) line coefficient k_pi = 128·ρ·ν·L/(π·d⁴)
/// [Pa/(m³/s)], paper 000 eq. (23) with kinematic viscosity ν [m²/s]
/// (ρ·ν is the dynamic viscosity the law needs).
pub fn laminar_line(rho: f64, nu: f64, length: f64, bore: f64) -> f64 {
    let bore2 = bore * bore;
    128.0 * rho * nu * length / (std::f64::consts::PI * (bore2 * bore2))
}

/// Spring-loaded check valve, paper 000 eq. (24) read consistently: the
/// opening grows with Δp against the spring (x = A·Δp/K) and the orifice
/// passes Q = C_d·B·x·√(2Δp/ρ), so Δp = C_v·Q^(2/3) with
/// C_v = (K·√(ρ/2)/(C_d·B·A))^(2/3).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CheckValve {
    /// Valve coefficient C_v [Pa/(m³/s)^(2/3)]
    pub c_v: f64,
}

impl CheckValve {
    /// Pressure drop [Pa] at flow `q` [m³/s], odd in q. Q^(2/3) has an
    /// infinite slope at Q = 0; below the flow scale `q_eps` the law turns
    /// linear (the leakage regime of a nearly closed valve):
    /// Δp = C_v·Q·(Q² + Q_ε²)^(−1/6).
    pub fn pressure_drop(&self, q: f64, q_eps: f64) -> f64 {
        self.pressure_drop_with(q, Self::flow_factor(q, q_eps))
    }

    /// The factor (Q² + Q_ε²)^(−1/6) of [`Self::pressure_drop`]: valves that
    /// pass the same flow share one: one `pow` for all of them (the optimiser
    /// merges calls to std's pow, an intrinsic it knows to be pure, but cannot
    /// be relied on to merge calls into the libm crate).
    pub fn flow_factor(q: f64, q_eps: f64) -> f64 {
        // x^(-1/6) as 1/cbrt(sqrt(x)): half the cost of the libm crate's
        // pow, within an ulp of it.
        1.0 / libm::cbrt((q * q + q_eps * q_eps).sqrt())
    }

    /// [`Self::pressure_drop`] from a [`Self::flow_factor`] at the same `q`.
    pub fn pressure_drop_with(&self, q: f64, factor: f64) -> f64 {
        self.c_v * q * factor
    }
}

/// Hydraulic motor with volumetric and mechanical efficiency, paper 000
/// eqs. (7)–(8), displacement per radian (q/2π of the paper).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Motor {
    /// Displacement q/(2π) [m³/rad]
    pub q: f64,
    /// Volumetric efficiency η_v (0, 1]
    pub eta_v: f64,
    /// Mechanical efficiency η_m (0, 1]
    pub eta_m: f64,
}

/// Scale [Pa·rad/s] of Δp·ω over which the motor's efficiency passes from
/// the pumping to the motoring quadrant (operation is at ~1e9).
const QUADRANT_SCALE: f64 = 1e4;

impl Motor {
    /// Flow through the motor Q = q·ω/η_v [m³/s] at speed ω [rad/s], eq. (7).
    pub fn flow(&self, omega: f64) -> f64 {
        self.q * omega / self.eta_v
    }

    /// Speed ω = η_v·Q/q [rad/s] the flow Q drives, eq. (7).
    pub fn speed(&self, flow: f64) -> f64 {
        self.eta_v * flow / self.q
    }

    /// Shaft torque [N·m] from pressure difference Δp [Pa] at speed ω.
    /// Motoring (Δp·ω > 0): T = η_m·q·Δp, eq. (8). Pumping (the rotor's
    /// inertia drives the oil, Δp·ω < 0): the losses are on the other side,
    /// T = q·Δp/(η_v²·η_m), so the hydraulic power returned is η_v·η_m of the
    /// shaft power and the motor never creates energy. The factor passes
    /// between the two monotonically through 1/η_v at Δp·ω = 0, where the
    /// loss Δp·Q − T·ω stays ≥ 0.
    pub fn torque(&self, dp: f64, omega: f64) -> f64 {
        let s = dp * omega;
        let excess = if s >= 0.0 { 1.0 / self.eta_v - self.eta_m } else { 1.0 / (self.eta_v * self.eta_v * self.eta_m) - 1.0 / self.eta_v };
        let factor = 1.0 / self.eta_v - excess * libm::tanh(s / QUADRANT_SCALE);
        self.q * dp * factor
    }

    pub fn check(&self) -> Result<(), String> {
        if !(self.q.is_finite() && self.q > 0.0) {
            return Err(format!("motor displacement q = {} must be > 0", self.q));
        }
        for (name, eta) in [("eta_v", self.eta_v), ("eta_m", self.eta_m)] {
            if !(eta > 0.0 && eta <= 1.0) {
                return Err(format!("motor efficiency {name} = {eta} must be in (0, 1]"));
            }
        }
        Ok(())
    }
}

/// Smooth max(x, floor) over a transition `width`: floor + w·ln(1 + e^((x−floor)/w)).
/// Equal to x within 1e-13·w once x − floor > 30·w; never below floor.
pub fn smooth_max(x: f64, floor: f64, width: f64) -> f64 {
    let z = (x - floor) / width;
    let softplus = if z > 30.0 { z } else { libm::log1p(libm::exp(z)) };
    floor + width * softplus
}

#[cfg(test)]
mod tests {
    use super::*;

    const MOTOR: Motor = Motor { q: 1e-5 / (2.0 * std::f64::consts::PI), eta_v: 0.95, eta_m: 0.92 };

    #[test]
    fn motor_follows_eqs_7_and_8_when_motoring() {
        let (dp, omega) = (2e6, 400.0);
        assert!((MOTOR.torque(dp, omega) - 0.92 * MOTOR.q * dp).abs() < 1e-12);
        assert!((MOTOR.speed(MOTOR.flow(omega)) - omega).abs() < 1e-9);
        // Hydraulic power in exceeds shaft power out by 1/(η_v·η_m).
        let ratio = dp * MOTOR.flow(omega) / (MOTOR.torque(dp, omega) * omega);
        assert!((ratio - 1.0 / (0.95 * 0.92)).abs() < 1e-9);
    }

    #[test]
    fn motor_never_creates_energy() {
        for &dp in &[-3e6, -1e3, -1.0, 0.0, 1.0, 1e3, 3e6] {
            for &omega in &[-500.0, -1.0, -1e-3, 0.0, 1e-3, 1.0, 500.0] {
                let loss = dp * MOTOR.flow(omega) - MOTOR.torque(dp, omega) * omega;
                assert!(loss >= -1e-12 * (dp * omega).abs(), "dp {dp} omega {omega} loss {loss}");
            }
        }
    }

    #[test]
    fn valve_is_two_thirds_power_above_its_flow_scale_and_linear_below() {
        let v = CheckValve { c_v: 1e8 };
        let q = 1e-3;
        assert!((v.pressure_drop(q, 2e-6) / (1e8 * libm::pow(q, 2.0 / 3.0)) - 1.0).abs() < 1e-5);
        assert_eq!(v.pressure_drop(-q, 2e-6), -v.pressure_drop(q, 2e-6));
        let slope0 = v.pressure_drop(1e-12, 2e-6) / 1e-12;
        assert!((slope0 - 1e8 * libm::pow(2e-6, -1.0 / 3.0)).abs() < 1e-6 * slope0);
    }

    #[test]
    fn laminar_line_is_hagen_poiseuille() {
        // 128·μ·L/(π d⁴) with μ = ρν = 0.04002 Pa·s, L = 2.9898 m, d = 6 mm.
        let k = laminar_line(870.0, 46e-6, 2.9898, 6e-3);
        assert!((k / (128.0 * 870.0 * 46e-6 * 2.9898 / (std::f64::consts::PI * (6e-3 * 6e-3 * (6e-3 * 6e-3)))) - 1.0).abs() < 1e-14);
        assert!((k - 3.7616e9).abs() < 1e6, "{k}");
    }

    #[test]
    fn smooth_max_is_a_floor() {
        assert_eq!(smooth_max(10.0, 0.0, 0.1), 10.0);
        assert!(smooth_max(-10.0, 0.0, 0.1) > 0.0);
        assert!((smooth_max(0.0, 1.0, 0.5) - (1.0 + 0.5 * libm::log1p(libm::exp(-2.0)))).abs() < 1e-15);
    }
}
