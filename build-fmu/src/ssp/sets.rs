//! The parameter sets of an archive: the cars, the roads, the speeds, the
//! paper 003 Table 5 designs, and the absorber quantities measured
//! in-process for them.

use ehsa::physics::road;
use ehsa::registry::{Model, ModelEntry};
use ehsa::vehicle::presets;
use model_description::{Kind, Value, Variable};

use super::*;

/// The ISO 8608 class of a road set, by its class mean of G_q(n₀) [m³].
fn class(letter: char) -> f64 {
    road::CLASSES.iter().find(|(c, _)| *c == letter).map(|(_, g)| *g).expect("ISO 8608 classes A to H")
}

/// The speed of every set but the speed sets [m/s].
const SPEED: f64 = 60.0 / 3.6;

/// A named parameter set: the car (a preset's id), the road, the speed and
/// the absorber's parameters that differ from its start values.
pub(super) struct SetSpec {
    pub(super) name: &'static str,
    pub(super) car: &'static str,
    pub(super) g_q: f64,
    pub(super) speed: f64,
    pub(super) absorber: Vec<(&'static str, Value)>,
}

/// The name of the speed set of `kmh`.
fn speed_set(kmh: f64) -> &'static str {
    match kmh {
        30.0 => "Speed30",
        120.0 => "Speed120",
        _ => unreachable!("a speed set is named here"),
    }
}

/// Every set of the archive of `absorber` on `layout`'s car (`Default` first).
pub(super) fn set_specs(layout: &Layout, absorber: &ModelEntry, vars: &[Variable]) -> Result<Vec<SetSpec>, String> {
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
    let set = |name, car, g_q, speed| SetSpec { name, car, g_q, speed, absorber: base.clone() };
    let mut sets = vec![
        set("Default", "002", class('C'), SPEED),
        set("RoadA", "002", class('A'), SPEED),
        set("RoadB", "002", class('B'), SPEED),
        set("RoadD", "002", class('D'), SPEED),
        set("CarTwizy", presets::TWIZY.id, class('C'), SPEED),
        set("CarFocus", presets::FOCUS.id, class('C'), SPEED),
    ];
    for &kmh in layout.speeds {
        sets.push(set(speed_set(kmh), "002", class('C'), kmh / 3.6));
    }
    for design in absorber.designs {
        let car = presets::car(design.car)
            .ok_or_else(|| format!("{}: design {} names no car {}", absorber.identifier, design.name, design.car))?;
        let mut values = base.clone();
        for (k, x) in design.values() {
            match values.iter_mut().find(|(n, _)| *n == k) {
                Some(slot) => slot.1 = x,
                None => values.push((k, x)),
            }
        }
        sets.push(SetSpec { name: design.name, car: car.id, g_q: class('C'), speed: SPEED, absorber: values });
    }
    Ok(sets)
}

/// One set as written: the parameters of each component, relative names.
pub(super) struct ParameterSet {
    pub(super) name: &'static str,
    pub(super) car: Vec<(&'static str, Value)>,
    pub(super) absorber: Vec<(&'static str, Value)>,
}

/// Value reference of `name` in `vars`.
pub(super) fn vr(vars: &[Variable], name: &str) -> Option<u32> {
    model_description::value_reference_of(vars, name)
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

/// The absorber's force at rest F_static [N] (F after initialisation) and
/// its rigid inertia at the piston m_absorber [kg] (its calculated `m_eq`,
/// which its F leaves out; 0 for an absorber without one) with these
/// parameters: the QuarterCar carries the preload in its equilibrium and
/// the inertia in its mass matrix.
pub(super) fn measure(entry: &ModelEntry, vars: &[Variable], values: &[(&str, Value)]) -> Result<(f64, f64), String> {
    let model = initialised(entry, vars, values)?;
    let read = |name: &str| vr(vars, name).and_then(|vr| model.get_real(vr));
    let f_static = read("F").ok_or_else(|| format!("{} has no output F", entry.identifier))?;
    Ok((f_static, read("m_eq").unwrap_or(0.0)))
}

/// The car's parameters of a set: the preset `car`, no passive damper (the
/// absorbers replace it), the absorbers' measured inertia and force at
/// rest at every corner, the generated road.
fn car_parameters(
    layout: &Layout,
    car: &str,
    m_absorber: f64,
    f_static: f64,
    g_q: f64,
    speed: f64,
) -> Result<Vec<(&'static str, Value)>, String> {
    let real = |name, x| (name, Value::Real(x));
    let mut params = match layout.car {
        "QuarterCar" => {
            let c = presets::QUARTER_CARS.iter().find(|p| p.id == car).ok_or_else(|| format!("no quarter car {car}"))?.corner;
            vec![
                real("m_s", c.m_s),
                real("m_u", c.m_u),
                real("k_s", c.k_s),
                real("k_t", c.k_t),
                real("c_t", c.c_t),
                real("c_p", 0.0),
                real("m_absorber", m_absorber),
                real("F_static", f_static),
            ]
        }
        _ => {
            let c = presets::full_car(car).ok_or_else(|| format!("no full car {car}"))?.chassis;
            let mut params = vec![
                real("m_body", c.m_body),
                real("I_pitch", c.i_pitch),
                real("I_roll", c.i_roll),
                real("a", c.a),
                real("b", c.b),
                real("track_front", c.track[0]),
                real("track_rear", c.track[1]),
                real("m_u_front", c.m_u[0]),
                real("m_u_rear", c.m_u[1]),
                real("k_s_front", c.k_s[0]),
                real("k_s_rear", c.k_s[1]),
                real("k_t", c.k_t),
                real("c_t", c.c_t),
                real("c_p_front", 0.0),
                real("c_p_rear", 0.0),
                real("k_arb_front", 0.0),
                real("k_arb_rear", 0.0),
            ];
            params.extend(["m_absorber_FL", "m_absorber_FR", "m_absorber_RL", "m_absorber_RR"].map(|n| real(n, m_absorber)));
            params.extend(["F_static_FL", "F_static_FR", "F_static_RL", "F_static_RR"].map(|n| real(n, f_static)));
            params
        }
    };
    params.extend([("road_input", Value::Boolean(false)), real("G_q", g_q), real("speed", speed), real("road_seed", 0.0)]);
    Ok(params)
}

/// The sets as written: every set lists the same parameters (each set is
/// complete, so switching sets in one tool leaves nothing of the last),
/// the absorber's in value-reference order at its start values unless the
/// set says otherwise; the car's parameters include the measured
/// inertia and force at rest of that set's absorber.
pub(super) fn parameter_sets(layout: &Layout, absorber: &ModelEntry, vars: &[Variable]) -> Result<Vec<ParameterSet>, String> {
    let specs = set_specs(layout, absorber, vars)?;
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
        let (f_static, m_absorber) = measure(absorber, vars, &values)?;
        let car = car_parameters(layout, spec.car, m_absorber, f_static, spec.g_q, spec.speed)?;
        sets.push(ParameterSet { name: spec.name, car, absorber: values });
    }
    Ok(sets)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_set_of_an_archive_lists_the_same_parameters() {
        for layout in &LAYOUTS {
            let car = registry::by_identifier(layout.car).unwrap();
            let car_vars = (car.variables)();
            for absorber in registry::MODELS {
                let sets = parameter_sets(layout, absorber, &(absorber.variables)()).unwrap();
                let names =
                    |s: &ParameterSet| (s.car.iter().map(|p| p.0).collect::<Vec<_>>(), s.absorber.iter().map(|p| p.0).collect::<Vec<_>>());
                assert_eq!(sets[0].name, "Default");
                assert!(sets.iter().all(|s| names(s) == names(&sets[0])), "{}", absorber.identifier);
                assert_eq!(sets.len(), 6 + layout.speeds.len() + absorber.designs.len());
                // Every parameter of the car's that a set names is one of its parameters.
                assert!(sets[0].car.iter().all(|(n, _)| car_vars.iter().any(|v| v.name == *n && v.causality == Causality::Parameter)));
            }
        }
    }

    /// A master applying no set runs the FMUs' own defaults: the sets'
    /// Default is those defaults but for what the set must give (the
    /// absorber's inertia and preload, the pneumatic's receiver from ambient).
    #[test]
    fn the_default_set_is_the_car_fmu_s_defaults_with_the_absorber_s_inertia() {
        for layout in &LAYOUTS {
            let car = registry::by_identifier(layout.car).unwrap();
            let car_vars = (car.variables)();
            let sets = parameter_sets(layout, &registry::MODELS[0], &(registry::MODELS[0].variables)()).unwrap();
            for (name, value) in &sets[0].car {
                let start = car_vars.iter().find(|v| v.name == *name).and_then(|v| v.typed_start()).unwrap();
                if !(name.starts_with("m_absorber") || name.starts_with("F_static")) {
                    assert_eq!(start.text(), value.text(), "{}: {name}", layout.car);
                }
            }
        }
    }

    /// The paper 003 designs are the ball screw's and the cable's, one per car.
    #[test]
    fn the_designs_are_those_of_the_models() {
        for absorber in registry::MODELS {
            let names: Vec<&str> = absorber.designs.iter().map(|d| d.name).collect();
            let expected: &[&str] =
                if ["BallScrewEHSA", "CableEHSA"].contains(&absorber.identifier) { &["DesignFocus", "DesignTwizy"] } else { &[] };
            assert_eq!(names, expected, "{}", absorber.identifier);
            for layout in &LAYOUTS {
                let sets = set_specs(layout, absorber, &(absorber.variables)()).unwrap();
                for design in absorber.designs {
                    let set = sets.iter().find(|s| s.name == design.name).unwrap();
                    assert_eq!(set.car, design.car);
                    assert!(design.values().all(|(n, x)| set.absorber.contains(&(n, x))), "{}", design.name);
                }
            }
        }
    }

    #[test]
    fn reals_are_written_to_round_trip() {
        for x in [60.0 / 3.6, 0.056e-3, 256e-6, 1e300, -0.0] {
            assert_eq!(Value::Real(x).text().parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
        assert_eq!(Value::Boolean(false).text(), "false");
    }
}
