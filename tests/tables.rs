//! The variable tables are well formed, every model has its documentation,
//! the FMI 3.0 description keeps the value references, and the GUIDs are
//! the released ones. (The FMI 2.0 description read back by fmi-schema, an
//! independent parser: importers/tests/schema_readback.rs.)

use ehsa::registry::{self, guid, CAPABILITIES, MODELS};
use model_description::{unit, value_reference, Causality, FmiVersion, Kind, Variable};

#[test]
fn every_table_is_well_formed() {
    for entry in registry::all() {
        let vars = (entry.variables)();
        for (i, v) in vars.iter().enumerate() {
            let at = format!("{}.{}", entry.identifier, v.name);
            assert!(vars[..i].iter().all(|w| w.name != v.name), "{at}: duplicate name");
            assert!(!v.description.is_empty(), "{at}: no description");
            if let Kind::Real { unit: u, display_unit, start, min, max } = v.kind {
                let known = unit(u).unwrap_or_else(|| panic!("{at}: unit {u} not in UNITS"));
                if let Some(d) = display_unit {
                    assert!(known.display.iter().any(|x| x.name == d), "{at}: display unit {d}");
                }
                if let Some(s) = start {
                    assert!(min.is_none_or(|m| s >= m) && max.is_none_or(|m| s <= m), "{at}: start outside range");
                }
            }
            match v.causality {
                Causality::Parameter => {
                    assert!(v.start_value().is_some(), "{at}: parameter without start");
                    assert!(!v.source.is_empty(), "{at}: parameter without the source of its default");
                }
                Causality::Output | Causality::CalculatedParameter => {
                    assert!(v.start_value().is_none(), "{at}: calculated variable with a start value")
                }
                _ => {}
            }
            if let Some(k) = v.derivative_of {
                derivative_is_of_its_state(&at, &vars[k], v);
            }
            if v.indicator {
                assert!(matches!(v.kind, Kind::Real { .. }) && v.causality == Causality::Local, "{at}: indicator kind");
            }
        }
        let states = vars.iter().filter(|v| v.state.is_some()).count();
        assert_eq!(states, vars.iter().filter(|v| v.derivative_of.is_some()).count(), "{}: derivatives", entry.identifier);
    }
}

/// A derivative row names its state as der(state), and its unit is the
/// state's per second (compared by SI exponents, seconds third).
fn derivative_is_of_its_state(at: &str, state: &Variable, derivative: &Variable) {
    assert!(state.state.is_some(), "{at}: derives {}, which is no state", state.name);
    assert_eq!(derivative.name, format!("der({})", state.name), "{at}");
    let exponents = |v: &Variable| match v.kind {
        Kind::Real { unit: u, .. } => unit(u).and_then(|u| u.exponents).expect("whole exponents"),
        _ => panic!("{at}: a state and its derivative are Reals"),
    };
    let mut per_second = exponents(state);
    per_second[2] -= 1;
    assert_eq!(exponents(derivative), per_second, "{at}: unit is not {}'s per second", state.name);
    assert!(state.causality != Causality::Input && state.causality != Causality::Parameter, "{at}: state causality");
}

/// Every served model has its reference document, and what the FMU says
/// of its defaults points into the repository (a paper or docs/models/),
/// never to notes users do not get.
#[test]
fn every_model_has_its_documentation_and_cites_only_what_ships() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for entry in registry::all() {
        let doc = root.join("docs/models").join(format!("{}.md", entry.module));
        let text = std::fs::read_to_string(&doc).unwrap_or_else(|e| panic!("{}: {}: {e}", entry.identifier, doc.display()));
        assert!(text.len() > 5000, "{}: {} is a stub", entry.identifier, doc.display());
        let variables = (entry.variables)();
        let texts = variables.iter().flat_map(|v| [v.source, v.description]).chain([entry.description]);
        for t in texts.chain([text.as_str()]) {
            for internal in ["MODELS.md", "TOOLS.md", "shared/"] {
                assert!(!t.contains(internal), "{}: cites {internal}: {t}", entry.identifier);
            }
            for cited in t.split("docs/models/").skip(1).map(|rest| rest.split(".md").next().unwrap_or("")) {
                assert!(
                    root.join("docs/models").join(format!("{cited}.md")).exists(),
                    "{}: cites docs/models/{cited}.md",
                    entry.identifier
                );
            }
        }
    }
}

/// The FMI 3.0 description of every model names each variable by the FMI
/// 2.0 value reference (its table index), as a Float64 for each Real, and
/// its ModelStructure names outputs by value reference. fmi-schema 0.8 cannot
/// read it back (its FMI 3.0 Float64 has no `unit` attribute and its
/// BaseUnit spells `A`, `K` as `a`, `k`), so this reads the lines; the
/// XML against the standard's schema is checked by hand (xmlschema, fmpy).
#[test]
fn fmi3_model_description_keeps_the_value_references() {
    for entry in registry::all() {
        let guid = entry.guid();
        let vars = (entry.variables)();
        let xml = model_description::write_xml(&entry.model_info(guid), &vars, FmiVersion::V3);
        assert!(xml.contains(&format!(r#"fmiVersion="3.0" modelName="{}" instantiationToken="{guid}""#, entry.identifier)));
        let adjoint = format!(r#"providesAdjointDerivatives="{}""#, entry.capabilities.provides_adjoint_derivatives);
        assert!(xml.contains(&adjoint), "{}", entry.identifier);
        for (vr, v) in vars.iter().enumerate().map(|(i, v)| (value_reference(i), v)) {
            let tag = match v.kind {
                Kind::Real { .. } => "Float64",
                Kind::Integer { .. } => "Int32",
                Kind::Boolean { .. } => "Boolean",
                Kind::String { .. } => "String",
            };
            let element = format!(r#"<{tag} name="{}" valueReference="{vr}" "#, v.name);
            assert!(xml.contains(&element), "{}: no {element}", entry.identifier);
        }
        let outputs: Vec<u32> =
            vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| value_reference(i)).collect();
        let written: Vec<u32> = xml
            .lines()
            .filter_map(|l| l.trim_start().strip_prefix(r#"<Output valueReference=""#))
            .map(|rest| rest[..rest.find('"').expect("closing quote")].parse().expect("a number"))
            .collect();
        assert_eq!(written, outputs, "{}", entry.identifier);
    }
}

/// The GUIDs as released. A GUID changes with the model's interface (its
/// variable table, the capabilities, the crate version): when this test
/// fails, the change must be deliberate, and then these literals are
/// updated with it (an FMU of the old GUID no longer loads this binary).
const PINNED_GUIDS: [(&str, &str); 7] = [
    ("RackPinionEHSA", "{3e61ad30-8e4e-eae0-7c81-58d1c71ef6df}"),
    ("HydraulicEHSA", "{4d88b500-7940-230a-2768-a02df08c14e3}"),
    ("PneumaticEHSA", "{1f1518d3-cf83-36cb-9858-3833b66bc1b2}"),
    ("BallScrewEHSA", "{cd787129-f791-0f86-348b-52bb4f7e9e57}"),
    ("CableEHSA", "{a401af2e-b888-27fc-8176-4c41b547b06f}"),
    ("QuarterCar", "{e6239361-9a78-74a7-a4f1-1b6f51316e20}"),
    ("FullCar", "{04811b24-726c-b949-76e7-a825ade73aa8}"),
];

#[test]
fn guids_are_the_pinned_ones_and_distinct() {
    let guids: Vec<(&str, &str)> = registry::all().map(|m| (m.identifier, m.guid())).collect();
    assert_eq!(guids, PINNED_GUIDS, "the GUIDs changed: if the interface change is deliberate, update PINNED_GUIDS");
    for (i, (_, g)) in guids.iter().enumerate() {
        assert!(guids[..i].iter().all(|(_, h)| h != g), "duplicate GUID {g}");
    }
}

/// The first model's table with one description changed.
fn changed_description() -> Vec<Variable> {
    let mut vars = (MODELS[0].variables)().to_vec();
    vars[0].description = "changed";
    vars
}

/// The first model's table with one start value changed.
fn changed_start() -> Vec<Variable> {
    let mut vars = (MODELS[0].variables)().to_vec();
    let i = vars.iter().position(|v| v.causality == Causality::Parameter).expect("a parameter");
    if let Kind::Real { start: Some(s), .. } = &mut vars[i].kind {
        *s += 1.0;
    } else {
        panic!("{}: not a Real parameter", vars[i].name);
    }
    vars
}

#[test]
fn a_guid_changes_when_its_table_changes() {
    let base = &MODELS[0];
    for (what, variables) in [("a description", changed_description as fn() -> Vec<Variable>), ("a start value", changed_start)] {
        assert_ne!(guid(base.identifier, &variables(), base.capabilities), base.guid(), "changing {what} kept the GUID");
    }
    assert_eq!(guid(base.identifier, &(base.variables)(), base.capabilities), base.guid(), "the same table gives the same GUID");
    // A system's capabilities differ from the absorbers', and so does its GUID.
    for system in registry::SYSTEMS {
        assert_ne!(
            guid(system.identifier, &(system.variables)(), CAPABILITIES),
            system.guid(),
            "{}: capabilities left out",
            system.identifier
        );
    }
}
