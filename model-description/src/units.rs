//! The SI units the FMUs use, with the display units engineers expect.

/// `value_display = factor · value + offset` (FMI 2.0 §2.2.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// A unit as exponents of the SI base units (kg, m, s, A, K, mol, cd, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    /// None where the exponents are not whole (empirical laws such as a valve's Δp ∝ Q^(2/3)).
    pub exponents: Option<[i32; 8]>,
    pub display: &'static [DisplayUnit],
}

impl Unit {
    /// The non-zero exponents, named as the `BaseUnit` attributes of FMI
    /// and SSP name them (none where the exponents are not whole).
    pub fn base_units(&self) -> Vec<(&'static str, i32)> {
        const NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
        let exponents = self.exponents.unwrap_or_default();
        NAMES.into_iter().zip(exponents).filter(|(_, e)| *e != 0).collect()
    }
}

const fn du(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit { name, factor, offset: 0.0 }
}

const fn u(name: &'static str, exponents: [i32; 8], display: &'static [DisplayUnit]) -> Unit {
    Unit { name, exponents: Some(exponents), display }
}

const RPM_PER_RAD_S: f64 = 60.0 / (2.0 * std::f64::consts::PI);
/// Standard atmosphere [Pa], the zero of gauge pressure.
pub const P_ATM: f64 = 101_325.0;

//                                  kg  m   s   A   K mol cd rad
pub static UNITS: &[Unit] = &[
    u("1", [0, 0, 0, 0, 0, 0, 0, 0], &[du("%", 100.0)]),
    u("s", [0, 0, 1, 0, 0, 0, 0, 0], &[du("ms", 1e3)]),
    u("Hz", [0, 0, -1, 0, 0, 0, 0, 0], &[]),
    u("m", [0, 1, 0, 0, 0, 0, 0, 0], &[du("mm", 1e3)]),
    u("m/s", [0, 1, -1, 0, 0, 0, 0, 0], &[du("mm/s", 1e3)]),
    u("m/s2", [0, 1, -2, 0, 0, 0, 0, 0], &[]),
    u("m/rad", [0, 1, 0, 0, 0, 0, 0, -1], &[du("mm/rev", 1e3 * 2.0 * std::f64::consts::PI)]),
    u("rad/m", [0, -1, 0, 0, 0, 0, 0, 1], &[]),
    u("rad", [0, 0, 0, 0, 0, 0, 0, 1], &[du("deg", 180.0 / std::f64::consts::PI)]),
    u("rad/s", [0, 0, -1, 0, 0, 0, 0, 1], &[du("rpm", RPM_PER_RAD_S)]),
    u("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], &[]),
    u("kg", [1, 0, 0, 0, 0, 0, 0, 0], &[du("g", 1e3)]),
    u("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0], &[du("g.cm2", 1e7)]),
    u("N", [1, 1, -2, 0, 0, 0, 0, 0], &[du("kN", 1e-3)]),
    u("N.m", [1, 2, -2, 0, 0, 0, 0, 0], &[]),
    u("N/m", [1, 0, -2, 0, 0, 0, 0, 0], &[du("kN/m", 1e-3)]),
    u("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0], &[]),
    u("W", [1, 2, -3, 0, 0, 0, 0, 0], &[]),
    u("J", [1, 2, -2, 0, 0, 0, 0, 0], &[du("kJ", 1e-3), du("Wh", 1.0 / 3600.0)]),
    u("V", [1, 2, -3, -1, 0, 0, 0, 0], &[]),
    u("A", [0, 0, 0, 1, 0, 0, 0, 0], &[du("mA", 1e3)]),
    u("Ohm", [1, 2, -3, -2, 0, 0, 0, 0], &[]),
    u("H", [1, 2, -2, -2, 0, 0, 0, 0], &[du("mH", 1e3)]),
    // ke [V·s/rad] and kt [N·m/A] are the same SI unit; rad is kept to show it is per radian.
    u("V.s/rad", [1, 2, -2, -1, 0, 0, 0, -1], &[]),
    u("N.m/A", [1, 2, -2, -1, 0, 0, 0, 0], &[]),
    u(
        "Pa",
        [1, -1, -2, 0, 0, 0, 0, 0],
        &[du("bar", 1e-5), DisplayUnit { name: "barg", factor: 1e-5, offset: -P_ATM * 1e-5 }, du("MPa", 1e-6)],
    ),
    u("Pa/(m3/s)", [1, -4, -1, 0, 0, 0, 0, 0], &[]),
    Unit { name: "Pa/(m3/s)^(2/3)", exponents: None, display: &[] },
    u("m3", [0, 3, 0, 0, 0, 0, 0, 0], &[du("l", 1e3), du("cm3", 1e6)]),
    u("m3/rad", [0, 3, 0, 0, 0, 0, 0, -1], &[du("cm3/rev", 1e6 * 2.0 * std::f64::consts::PI)]),
    u("m3/s", [0, 3, -1, 0, 0, 0, 0, 0], &[du("l/min", 6e4), du("l/s", 1e3)]),
    u("m3/(s.Pa)", [-1, 4, 1, 0, 0, 0, 0, 0], &[]),
    u("kg/s", [1, 0, -1, 0, 0, 0, 0, 0], &[du("g/s", 1e3)]),
    u("kg/m3", [1, -3, 0, 0, 0, 0, 0, 0], &[]),
    u("m2/s", [0, 2, -1, 0, 0, 0, 0, 0], &[du("mm2/s", 1e6)]),
    u("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1], &[]),
    u("K", [0, 0, 0, 0, 1, 0, 0, 0], &[]),
    // Rates of the continuous states (Model Exchange).
    u("A/s", [0, 0, -1, 1, 0, 0, 0, 0], &[]),
    u("Pa/s", [1, -1, -3, 0, 0, 0, 0, 0], &[du("bar/s", 1e-5)]),
    u("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], &[]),
];

/// Look a unit up by name.
pub fn unit(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}
