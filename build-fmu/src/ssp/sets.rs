//! The parameter sets of an archive: the cars, the roads, the paper 003
//! Table 5 designs, and the absorber quantities measured in-process for them.

use std::f64::consts::PI;

use ehsa::model::Silent;
use ehsa::registry::{Model, ModelEntry};
use model_description::{Kind, Value, Variable};

use super::*;

/// One quarter car's chassis parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Chassis {
    pub(super) m_s: f64,
    pub(super) m_u: f64,
    pub(super) k_s: f64,
    pub(super) k_t: f64,
    pub(super) c_t: f64,
}

/// Paper 002 Table 1 (the QuarterCar FMU's own start values).
pub(super) const PAPER_002: Chassis = Chassis { m_s: 300.0, m_u: 40.0, k_s: 15_000.0, k_t: 150_000.0, c_t: 150.0 };

/// The full-car data a front corner is taken from: total mass incl. driver
/// [kg], front share of the sprung mass, unsprung mass per wheel front and
/// rear [kg], front ride frequency [Hz], tyre stiffness [N/m] and damping
/// [N·s/m]. Source: `CARS` of `examples/vehicles.py` (makers' wheelbases,
/// tracks and curb masses, the rest assumed typical, as that file says).
pub(super) struct CarData {
    pub(super) m_total: f64,
    pub(super) front: f64,
    pub(super) m_u: (f64, f64),
    pub(super) f_ride_front: f64,
    pub(super) k_t: f64,
    pub(super) c_t: f64,
}

/// Renault Twizy 45 (`CARS["twizy"]`).
pub(super) const TWIZY: CarData =
    CarData { m_total: 450.0 + 75.0, front: 0.43, m_u: (18.0, 22.0), f_ride_front: 1.6, k_t: 130e3, c_t: 100.0 };
/// Ford Focus Mk3 (`CARS["focus"]`).
pub(super) const FOCUS: CarData =
    CarData { m_total: 1300.0 + 75.0, front: 0.60, m_u: (45.0, 40.0), f_ride_front: 1.3, k_t: 220e3, c_t: 100.0 };

/// The front corner, computed in the same operations and order as
/// `quarter_car(preset)` of `examples/vehicles.py`, so both get the same
/// bits: m_s = (m_total − 2·Σm_u)·front/2, k_s = (2π·f_ride)²·m_s.
pub(super) fn front_corner(car: &CarData) -> Chassis {
    let m_s = (car.m_total - 2.0 * (car.m_u.0 + car.m_u.1)) * car.front / 2.0;
    let w = 2.0 * PI * car.f_ride_front;
    Chassis { m_s, m_u: car.m_u.0, k_s: w * w * m_s, k_t: car.k_t, c_t: car.c_t }
}

/// ISO 8608 class means of G_q(n₀) [m³] (the QuarterCar's G_q description).
pub(super) const CLASS_A: f64 = 16e-6;
pub(super) const CLASS_B: f64 = 64e-6;
pub(super) const CLASS_C: f64 = 256e-6;
pub(super) const CLASS_D: f64 = 1024e-6;

/// Maxon 136210, paper 003 Table 6 (`MAXON_136210` of the "Presets" of
/// `src/absorber/ball_screw.html` and `src/absorber/cable.html`).
pub(super) const MAXON_136210: [(&str, f64); 5] = [("ke", 0.026234), ("kt", 0.0263), ("R_i", 0.143), ("L", 0.056e-3), ("I_max", 12.5)];

/// The paper 003 Table 5 designs for the Focus and the Twizy of an
/// absorber that has them, as the "Presets" sections of its documentation
/// print them (the Twizy designs keep the default Maxon 218010).
pub(super) fn designs(identifier: &str) -> Option<[Vec<(&'static str, f64)>; 2]> {
    let with_maxon = |mut v: Vec<(&'static str, f64)>| {
        v.extend(MAXON_136210);
        v
    };
    match identifier {
        // ball_screw.html: FOCUS / TWIZY.
        "BallScrewEHSA" => Some([
            with_maxon(vec![("tau", 3.5e-3 / (2.0 * PI)), ("R_load", 1000.0), ("R_load_compression", 0.6)]),
            vec![("tau", 6.0e-3 / (2.0 * PI)), ("R_load", 1300.0), ("R_load_compression", 3.0)],
        ]),
        // cable.html: FOCUS / TWIZY (3 and 6 mm/rev).
        "CableEHSA" => Some([
            with_maxon(vec![("R_pg", 3e-3 * 10.0 / (2.0 * PI)), ("R_load", 0.7), ("R_load_compression", 3.0)]),
            vec![("R_pg", 6e-3 * 10.0 / (2.0 * PI)), ("R_load", 40.0), ("R_load_compression", 2.0)],
        ]),
        _ => None,
    }
}

/// A named parameter set: the chassis, the road and the absorber's
/// parameters that differ from its start values.
pub(super) struct SetSpec {
    pub(super) name: &'static str,
    pub(super) chassis: Chassis,
    pub(super) g_q: f64,
    pub(super) absorber: Vec<(&'static str, Value)>,
}

/// Every set of the archive of `absorber` (`Default` first).
pub(super) fn set_specs(absorber: &ModelEntry, vars: &[Variable]) -> Result<Vec<SetSpec>, String> {
    let r_load = match vars.iter().find(|v| v.name == "R_load").map(|v| v.kind) {
        Some(Kind::Real { start: Some(r), .. }) => r,
        _ => return Err(format!("{} has no Real R_load with a start value", absorber.identifier)),
    };
    let mut base = vec![("R_load", Value::Real(r_load))];
    // The pneumatic's receiver would otherwise start charged: the energy
    // harvested must come from the road, not from a preset pressure.
    if vars.iter().any(|v| v.name == "start_charged") {
        base.push(("start_charged", Value::Boolean(false)));
    }
    let set = |name, chassis, g_q| SetSpec { name, chassis, g_q, absorber: base.clone() };
    let mut sets = vec![
        set("Default", PAPER_002, CLASS_C),
        set("RoadA", PAPER_002, CLASS_A),
        set("RoadB", PAPER_002, CLASS_B),
        set("RoadD", PAPER_002, CLASS_D),
        set("CarTwizy", front_corner(&TWIZY), CLASS_C),
        set("CarFocus", front_corner(&FOCUS), CLASS_C),
    ];
    if let Some([focus, twizy]) = designs(absorber.identifier) {
        for (name, car, design) in [("DesignFocus", &FOCUS, focus), ("DesignTwizy", &TWIZY, twizy)] {
            let mut values = base.clone();
            for (k, x) in design {
                match values.iter_mut().find(|(n, _)| *n == k) {
                    Some(slot) => slot.1 = Value::Real(x),
                    None => values.push((k, Value::Real(x))),
                }
            }
            sets.push(SetSpec { name, chassis: front_corner(car), g_q: CLASS_C, absorber: values });
        }
    }
    Ok(sets)
}

/// One set as written: the parameters of each component, relative names.
pub(super) struct ParameterSet {
    pub(super) name: &'static str,
    pub(super) car: Vec<(&'static str, Value)>,
    pub(super) absorber: Vec<(&'static str, Value)>,
}

/// Value reference of `name` in `vars` (its index).
pub(super) fn vr(vars: &[Variable], name: &str) -> Option<u32> {
    vars.iter().position(|v| v.name == name).map(|i| i as u32)
}

/// A fresh, initialised model of `entry` with `values` set.
pub(super) fn initialised(entry: &ModelEntry, vars: &[Variable], values: &[(&str, Value)]) -> Result<Model, String> {
    let mut m = (entry.create)();
    for (name, value) in values {
        let vr = vr(vars, name).ok_or_else(|| format!("{} has no variable {name}", entry.identifier))?;
        let ok = match *value {
            Value::Real(x) => m.set_real(vr, x),
            Value::Boolean(b) => m.set_boolean(vr, b),
        };
        if !ok {
            return Err(format!("{}: cannot set {name} = {}", entry.identifier, value.text()));
        }
    }
    m.initialize().map_err(|e| format!("{}: {e}", entry.identifier))?;
    Ok(m)
}

/// The absorber's force at rest F_static [N] and its rigid inertia at the
/// piston m_absorber [kg] with these parameters, measured exactly as
/// `examples/cosim.py` does (`simulate`'s preload: F after initialisation;
/// `Absorber.probe_inertia`: on a fresh instance a step at v = 0, then
/// v = dv for two steps, F₁ and F₂; m = max(0, (F₁ − F₂)·h/dv)). The
/// QuarterCar takes both off F_absorber and carries the inertia in its
/// mass matrix.
pub(super) fn measure(entry: &ModelEntry, vars: &[Variable], values: &[(&str, Value)], h: f64) -> Result<(f64, f64), String> {
    let force = |m: &Model| m.get_real(vr(vars, "F")?);
    let no_force = || format!("{} has no output F", entry.identifier);
    let f_static = force(&initialised(entry, vars, values)?).ok_or_else(no_force)?;
    let mut probe = initialised(entry, vars, values)?;
    let v = vr(vars, "v").ok_or_else(|| format!("{} has no input v", entry.identifier))?;
    let mut step = |x: f64| -> Result<f64, String> {
        probe.set_real(v, x);
        probe.do_step(h, &mut Silent).map_err(|e| format!("{}: inertia probe: {}", entry.identifier, e.reason))?;
        force(&probe).ok_or_else(no_force)
    };
    step(0.0)?;
    let (f1, f2) = (step(DV)?, step(DV)?);
    let m = (f1 - f2) * h / DV;
    // Python's max(0.0, m): 0.0 unless m > 0 (also for −0.0 and NaN).
    Ok((f_static, if m > 0.0 { m } else { 0.0 }))
}

/// The sets as written: every set lists the same parameters (each set is
/// complete, so switching sets in one tool leaves nothing of the last),
/// the absorber's in value-reference order at its start values unless the
/// set says otherwise; the car's parameters include the measured
/// m_absorber and F_static of that set's absorber.
pub(super) fn parameter_sets(absorber: &ModelEntry, vars: &[Variable]) -> Result<Vec<ParameterSet>, String> {
    let specs = set_specs(absorber, vars)?;
    let named: BTreeSet<&str> = specs.iter().flat_map(|s| s.absorber.iter().map(|(n, _)| *n)).collect();
    let mut sets = Vec::new();
    for spec in specs {
        let mut values = Vec::new();
        for v in vars.iter().filter(|v| named.contains(v.name)) {
            let given = spec.absorber.iter().find(|(n, _)| *n == v.name).map(|(_, x)| *x);
            let value =
                given.or_else(|| v.typed_start()).ok_or_else(|| format!("{}: {} has no start value", absorber.identifier, v.name))?;
            values.push((v.name, value));
        }
        if let Some((n, _)) = spec.absorber.iter().find(|(n, _)| vr(vars, n).is_none()) {
            return Err(format!("{} has no parameter {n} (set {})", absorber.identifier, spec.name));
        }
        let (f_static, m_absorber) = measure(absorber, vars, &values, STEP)?;
        let c = spec.chassis;
        let car = vec![
            ("m_s", Value::Real(c.m_s)),
            ("m_u", Value::Real(c.m_u)),
            ("k_s", Value::Real(c.k_s)),
            ("k_t", Value::Real(c.k_t)),
            ("c_t", Value::Real(c.c_t)),
            ("c_p", Value::Real(0.0)),
            ("m_absorber", Value::Real(m_absorber)),
            ("F_static", Value::Real(f_static)),
            ("road_input", Value::Boolean(false)),
            ("G_q", Value::Real(spec.g_q)),
            ("speed", Value::Real(60.0 / 3.6)),
            ("road_seed", Value::Real(0.0)),
        ];
        sets.push(ParameterSet { name: spec.name, car, absorber: values });
    }
    Ok(sets)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_set_of_an_archive_lists_the_same_parameters() {
        for absorber in registry::MODELS {
            let sets = parameter_sets(absorber, &(absorber.variables)()).unwrap();
            let names =
                |s: &ParameterSet| (s.car.iter().map(|p| p.0).collect::<Vec<_>>(), s.absorber.iter().map(|p| p.0).collect::<Vec<_>>());
            assert_eq!(sets[0].name, "Default");
            assert!(sets.iter().all(|s| names(s) == names(&sets[0])), "{}", absorber.identifier);
            assert_eq!(sets.len(), if designs(absorber.identifier).is_some() { 8 } else { 6 });
        }
    }

    #[test]
    fn the_front_corners_are_those_of_the_car_data() {
        let twizy = front_corner(&TWIZY);
        assert_eq!(twizy.m_s, 445.0 * 0.43 / 2.0);
        let w = 2.0 * PI * 1.6;
        assert!((twizy.k_s / twizy.m_s - w * w).abs() < 1e-9);
        assert_eq!((twizy.m_u, twizy.k_t, twizy.c_t), (18.0, 130e3, 100.0));
        assert_eq!(front_corner(&FOCUS).m_s, 1205.0 * 0.6 / 2.0);
    }

    #[test]
    fn reals_are_written_to_round_trip() {
        for x in [60.0 / 3.6, 0.056e-3, 256e-6, 1e300, -0.0] {
            assert_eq!(Value::Real(x).text().parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
        assert_eq!(Value::Boolean(false).text(), "false");
    }
}
