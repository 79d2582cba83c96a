//! `modelDescription.xml` writer (FMI 2.0, co-simulation only).

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::variable::{Causality, Initial, Kind, Variability, Variable};
use crate::{unit, ModelInfo, Unit};

type W = Writer<Vec<u8>>;

/// The whole model description. Value reference of each variable = its index
/// in `variables`, so the ABI's dispatch and this file cannot disagree.
///
/// Panics if a variable names a unit or display unit that [`crate::UNITS`]
/// does not define: a programming error caught by the unit tests.
pub fn write_xml(info: &ModelInfo, variables: &[Variable]) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    root(&mut w, info, variables).expect("writing to a Vec cannot fail");
    String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8")
}

fn root(w: &mut W, info: &ModelInfo, vars: &[Variable]) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", info.model_name),
            ("guid", info.guid),
            ("description", info.description),
            ("version", info.version),
            ("generationTool", info.generation_tool),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|w| {
            co_simulation(w, info)?;
            unit_definitions(w, vars)?;
            log_categories(w, info)?;
            default_experiment(w, info)?;
            model_variables(w, vars)?;
            model_structure(w, vars)
        })?;
    Ok(())
}

fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// Shortest text that reads back as the same f64.
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn co_simulation(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let c = &info.capabilities;
    let order = c.max_output_derivative_order.to_string();
    w.create_element("CoSimulation")
        .with_attributes([
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", flag(c.can_interpolate_inputs)),
            ("maxOutputDerivativeOrder", order.as_str()),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(c.can_serialize_fmu_state)),
            ("providesDirectionalDerivative", flag(c.provides_directional_derivative)),
        ])
        .write_empty()?;
    Ok(())
}

/// The units the variables use, in the order of first use.
fn used_units(vars: &[Variable]) -> Vec<&'static Unit> {
    let mut used: Vec<&'static Unit> = Vec::new();
    for name in vars.iter().filter_map(Variable::unit) {
        let u = unit(name).unwrap_or_else(|| panic!("unit '{name}' is not in UNITS"));
        if !used.iter().any(|x| x.name == u.name) {
            used.push(u);
        }
    }
    used
}

fn unit_definitions(w: &mut W, vars: &[Variable]) -> io::Result<()> {
    w.create_element("UnitDefinitions").write_inner_content(|w| {
        for u in used_units(vars) {
            unit_element(w, u)?;
        }
        Ok(())
    })?;
    Ok(())
}

fn unit_element(w: &mut W, u: &Unit) -> io::Result<()> {
    w.create_element("Unit").with_attribute(("name", u.name)).write_inner_content(|w| {
        if let Some(exp) = u.exponents {
            let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
            let attrs: Vec<(&str, String)> = names.iter().zip(exp).filter(|(_, e)| *e != 0).map(|(n, e)| (*n, e.to_string())).collect();
            w.create_element("BaseUnit").with_attributes(attrs.iter().map(|(n, v)| (*n, v.as_str()))).write_empty()?;
        }
        for d in u.display {
            let mut e = w.create_element("DisplayUnit").with_attribute(("name", d.name)).with_attribute(("factor", num(d.factor).as_str()));
            if d.offset != 0.0 {
                e = e.with_attribute(("offset", num(d.offset).as_str()));
            }
            e.write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn log_categories(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in info.log_categories {
            w.create_element("Category").with_attributes([("name", *name), ("description", *description)]).write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn default_experiment(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let (start, stop, step) = info.default_experiment;
    w.create_element("DefaultExperiment")
        .with_attributes([("startTime", num(start).as_str()), ("stopTime", num(stop).as_str()), ("stepSize", num(step).as_str())])
        .write_empty()?;
    Ok(())
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

fn model_variables(w: &mut W, vars: &[Variable]) -> io::Result<()> {
    w.create_element("ModelVariables").write_inner_content(|w| {
        for (vr, v) in vars.iter().enumerate() {
            scalar_variable(w, vr, v)?;
        }
        Ok(())
    })?;
    Ok(())
}

fn scalar_variable(w: &mut W, vr: usize, v: &Variable) -> io::Result<()> {
    let vr = vr.to_string();
    let mut e = w.create_element("ScalarVariable").with_attributes([
        ("name", v.name),
        ("valueReference", vr.as_str()),
        ("description", v.description),
        ("causality", causality(v.causality)),
        ("variability", variability(v.variability)),
    ]);
    if let Some(i) = v.initial {
        e = e.with_attribute(("initial", initial(i)));
    }
    e.write_inner_content(|w| type_element(w, &v.kind))?;
    Ok(())
}

fn type_element(w: &mut W, kind: &Kind) -> io::Result<()> {
    let mut attrs: Vec<(&str, String)> = Vec::new();
    let tag = match *kind {
        Kind::Real { unit, display_unit, start, min, max } => {
            attrs.push(("unit", unit.to_string()));
            if let Some(d) = display_unit {
                assert!(
                    crate::unit(unit).is_some_and(|u| u.display.iter().any(|x| x.name == d)),
                    "display unit '{d}' does not belong to '{unit}'"
                );
                attrs.push(("displayUnit", d.to_string()));
            }
            attrs.extend(min.map(|x| ("min", num(x))));
            attrs.extend(max.map(|x| ("max", num(x))));
            attrs.extend(start.map(|x| ("start", num(x))));
            "Real"
        }
        Kind::Integer { start, min, max } => {
            attrs.extend(min.map(|x| ("min", x.to_string())));
            attrs.extend(max.map(|x| ("max", x.to_string())));
            attrs.extend(start.map(|x| ("start", x.to_string())));
            "Integer"
        }
        Kind::Boolean { start } => {
            attrs.extend(start.map(|x| ("start", flag(x).to_string())));
            "Boolean"
        }
        Kind::String { start } => {
            attrs.extend(start.map(|x| ("start", x.to_string())));
            "String"
        }
    };
    w.create_element(tag).with_attributes(attrs.iter().map(|(n, v)| (*n, v.as_str()))).write_empty()?;
    Ok(())
}

/// Outputs are computed by `fmi2DoStep` from the inputs held over the step:
/// a Real output at the end of a step depends on every input held over it,
/// and that step map is what `fmi2GetDirectionalDerivative` differentiates,
/// so each Real output lists every input. Other outputs (counters) depend on
/// none. Initial unknowns depend on the start values and the inputs; their
/// dependency list is left out, which the standard reads as "depends on all
/// knowns".
fn model_structure(w: &mut W, vars: &[Variable]) -> io::Result<()> {
    let index = |pred: fn(&Variable) -> bool| -> Vec<String> {
        vars.iter().enumerate().filter(|(_, v)| pred(v)).map(|(i, _)| (i + 1).to_string()).collect()
    };
    let outputs = index(|v| v.causality == Causality::Output);
    let inputs = index(|v| v.causality == Causality::Input).join(" ");
    let initial_unknowns = index(|v| {
        matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
            && matches!(v.initial, Some(Initial::Approx | Initial::Calculated))
    });
    let dependencies = |i: &str| -> &str {
        let v = &vars[i.parse::<usize>().expect("own index") - 1];
        if matches!(v.kind, Kind::Real { .. }) {
            inputs.as_str()
        } else {
            ""
        }
    };
    w.create_element("ModelStructure").write_inner_content(|w| {
        if !outputs.is_empty() {
            w.create_element("Outputs").write_inner_content(|w| {
                for i in &outputs {
                    w.create_element("Unknown")
                        .with_attributes([("index", i.as_str()), ("dependencies", dependencies(i))])
                        .write_empty()?;
                }
                Ok(())
            })?;
        }
        if !initial_unknowns.is_empty() {
            w.create_element("InitialUnknowns").write_inner_content(|w| {
                for i in &initial_unknowns {
                    w.create_element("Unknown").with_attribute(("index", i.as_str())).write_empty()?;
                }
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_outputs_depend_on_every_input_and_counters_on_none() {
        let vars = [
            Variable::real("v", "m/s", "").input(0.0),
            Variable::real("R", "Ohm", "").input(1.0),
            Variable::real("F", "N", "").output(),
            Variable::integer("n", "").output(),
        ];
        let info = ModelInfo {
            model_name: "M",
            model_identifier: "M",
            guid: "{0}",
            description: "",
            version: "0",
            generation_tool: "t",
            capabilities: Default::default(),
            log_categories: &[],
            default_experiment: (0.0, 1.0, 1e-3),
        };
        let xml = write_xml(&info, &vars);
        assert!(xml.contains(r#"<Unknown index="3" dependencies="1 2"/>"#), "{xml}");
        assert!(xml.contains(r#"<Unknown index="4" dependencies=""/>"#), "{xml}");
    }
}
