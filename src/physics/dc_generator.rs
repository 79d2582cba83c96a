//! Permanent-magnet DC generator with armature inductance (paper 001
//! eqs. (6)–(8)): `L di/dt = ke·ω − (Ri + R)·i`, torque `τ = kt·i`.

use model_description::Variable as V;

use crate::model::Variables;
use crate::validate::{non_negative, positive};

/// Generator constants, declared once for every model that has a generator.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
#[variables(spec = GeneratorSpec)]
pub struct DcGenerator {
    /// Voltage constant ke [V·s/rad]
    #[var(V::real("ke", "V.s/rad", "Generator voltage constant ke: back EMF = ke*omega_gen").parameter(spec.defaults[0], spec.sources[0]))]
    pub ke: f64,
    /// Torque constant kt [N·m/A]
    #[var(V::real("kt", "N.m/A", "Generator torque constant kt: torque = kt*I_gen").parameter(spec.defaults[1], spec.sources[1]))]
    pub kt: f64,
    /// Armature (internal) resistance Ri [Ω]
    #[var(V::real(spec.names[0], "Ohm", "Generator internal (armature) resistance").parameter(spec.defaults[2], spec.sources[2]).min(0.0))]
    pub r_i: f64,
    /// Armature inductance L [H]
    #[var(V::real(spec.names[1], "H", "Generator (armature) inductance").parameter(spec.defaults[3], spec.sources[3]).display("mH"))]
    pub l: f64,
}

impl DcGenerator {
    /// Back EMF U_emf = ke·ω [V], paper 001 eq. (8).
    pub fn emf(&self, omega: f64) -> f64 {
        self.ke * omega
    }

    /// di/dt [A/s] for rotor speed ω and external load R, paper 001 eq. (8).
    pub fn di_dt(&self, omega: f64, i: f64, r_load: f64) -> f64 {
        (self.emf(omega) - (self.r_i + r_load) * i) / self.l
    }

    /// Electromagnetic torque τ = kt·i [N·m], paper 001 eq. (6).
    pub fn torque(&self, i: f64) -> f64 {
        self.kt * i
    }

    pub fn check(&self) -> Result<(), String> {
        positive(&[("ke", self.ke), ("kt", self.kt), ("L", self.l)])?;
        non_negative(&[("R_i", self.r_i)])
    }
}

/// A model's generator defaults, their sources, and the paper's names for
/// R_i and L.
pub struct GeneratorSpec {
    /// ke [V·s/rad], kt [N·m/A], R_i [Ω], L [H]
    pub defaults: [f64; 4],
    /// Source of each default, in the same order
    pub sources: [&'static str; 4],
    /// Names of R_i and L (paper 000 writes R_in and L_in)
    pub names: [&'static str; 2],
}

impl GeneratorSpec {
    /// The Maxon 218010 of paper 003 Table 1, the generator of the
    /// rack-pinion, ball-screw and cable models.
    pub const MAXON_218010: GeneratorSpec =
        GeneratorSpec { defaults: [0.137, 0.137, 6.6, 1.7e-3], sources: ["Maxon 218010, paper 003 Table 1"; 4], names: ["R_i", "L"] };
}
