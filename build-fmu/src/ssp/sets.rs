//! The parameter sets of an archive: the cars, the roads, the paper 003
//! Table 5 designs, and the absorber quantities measured in-process for them.

use ehsa::physics::road;
use ehsa::registry::{Model, ModelEntry};
use ehsa::vehicle::presets::{self, Corner};
use model_description::{Kind, Value, Variable};

use super::*;

/// The ISO 8608 class of a road set, by its class mean of G_q(n₀) [m³].
fn class(letter: char) -> f64 {
    road::CLASSES.iter().find(|(c, _)| *c == letter).map(|(_, g)| *g).expect("ISO 8608 classes A to H")
}

/// A named parameter set: the chassis, the road and the absorber's
/// parameters that differ from its start values.
pub(super) struct SetSpec {
    pub(super) name: &'static str,
    pub(super) chassis: Corner,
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
    let paper_002 = presets::PAPER_002;
    let mut sets = vec![
        set("Default", paper_002, class('C')),
        set("RoadA", paper_002, class('A')),
        set("RoadB", paper_002, class('B')),
        set("RoadD", paper_002, class('D')),
        set("CarTwizy", presets::TWIZY.corner(0), class('C')),
        set("CarFocus", presets::FOCUS.corner(0), class('C')),
    ];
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
        sets.push(SetSpec { name: design.name, chassis: car.corner(0), g_q: class('C'), absorber: values });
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
        let (f_static, m_absorber) = measure(absorber, vars, &values)?;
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
            assert_eq!(sets.len(), 6 + absorber.designs.len());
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
            let sets = set_specs(absorber, &(absorber.variables)()).unwrap();
            for design in absorber.designs {
                let set = sets.iter().find(|s| s.name == design.name).unwrap();
                assert_eq!(set.chassis, presets::car(design.car).unwrap().corner(0));
                assert!(design.values().all(|(n, x)| set.absorber.contains(&(n, x))), "{}", design.name);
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
