//! Vane air motor (GAST 1AM class, paper 002 §VIII; docs/models/pneumatic.md):
//! torque `T = η_m·D_m·(p_in − p_a)`, air consumption `ṁ = ρ_in·D_m·ω/η_v`
//! with D_m per radian. A vane motor does not expand the air: the exergy of
//! the admitted air above `(p_in − p_a)·D_m·ω` is lost at the exhaust.

use super::pneumatic::opening;

#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VaneMotor {
    /// Displacement D_m [m³/rad]
    pub d_m: f64,
    /// Mechanical (torque) efficiency η_m (0, 1]
    pub eta_m: f64,
    /// Volumetric efficiency η_v (0, 1]: leakage raises consumption
    pub eta_v: f64,
    /// Pressure band above ambient over which the vanes start to seal Δp_0 [Pa]
    pub dp_start: f64,
}

impl VaneMotor {
    /// Share of the admission that works, 0 at or below ambient, 1 above
    /// Δp_0: below ambient the motor neither draws air nor gives torque.
    fn admission(&self, dp: f64) -> f64 {
        opening(dp, self.dp_start)
    }

    /// Shaft torque [N·m] at gauge inlet pressure dp = p_in − p_a [Pa].
    pub fn torque(&self, dp: f64) -> f64 {
        self.eta_m * self.d_m * dp.max(0.0) * self.admission(dp)
    }

    /// Air consumption [kg/s] at inlet density ρ_in [kg/m³], speed ω
    /// [rad/s] and gauge inlet pressure dp [Pa]; none when turning backwards.
    pub fn mass_flow(&self, rho_in: f64, omega: f64, dp: f64) -> f64 {
        rho_in * self.d_m * omega.max(0.0) / self.eta_v * self.admission(dp)
    }

    pub fn check(&self) -> Result<(), String> {
        crate::validate::positive(&[("D_m", self.d_m), ("dp_motor_start", self.dp_start)])?;
        for (name, eta) in [("eta_m", self.eta_m), ("eta_v", self.eta_v)] {
            if !(eta > 0.0 && eta <= 1.0) {
                return Err(format!("{name} = {eta} must be in (0, 1]"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The calibration of docs/models/pneumatic.md, section 3.1: 4.2 barg gives 0.382 N·m and, at 1000 rpm,
    /// 40 W and 1.25 l/s of free air with isothermal inlet air.
    #[test]
    fn calibrated_operating_point() {
        let m = VaneMotor { d_m: 11.66e-6 / (2.0 * PI), eta_m: 0.49, eta_v: 0.8, dp_start: 5e3 };
        let omega = 1000.0 * 2.0 * PI / 60.0;
        let power = m.torque(4.2e5) * omega;
        // 40 W and 1.25 l/s are met to 1.6e-4 and 1.4e-4.
        assert!((power / 40.0 - 1.0).abs() < 3e-4, "{power}");
        let rho = |p: f64| p / (287.05 * 293.15);
        let q_free = m.mass_flow(rho(5.21325e5), omega, 4.2e5) / rho(101_325.0);
        assert!((q_free / 1.25e-3 - 1.0).abs() < 2.8e-4, "{q_free}");
        assert_eq!(m.mass_flow(rho(1e5), omega, -1e3), 0.0);
        assert_eq!(m.torque(-1e3), 0.0);
    }
}
