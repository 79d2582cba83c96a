//! `modelDescription.xml` writer (FMI 2.0 or 3.0; Co-Simulation, and Model
//! Exchange where the capabilities say so).
//!
//! Both versions are written from the same table by the same functions:
//! only what the standards spell differently (root and interface
//! attributes, the variable element, how `ModelStructure` refers to a
//! variable and lists event indicators) depends on [`FmiVersion`].

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::variable::{Causality, Initial, Kind, Variability, Variable};
use crate::{unit, value_reference, ModelInfo, Unit};

type W = Writer<Vec<u8>>;

/// Which standard's `modelDescription.xml` to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

/// The whole model description. The value reference of each variable is
/// [`value_reference`] of its index in `variables`, in both versions, so the
/// ABI's dispatch and this file cannot disagree.
///
/// Panics if a variable names a unit or display unit that [`crate::UNITS`]
/// does not define: a programming error caught by the unit tests.
pub fn write_xml(info: &ModelInfo, variables: &[Variable], version: FmiVersion) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    root(&mut w, info, declared(variables, version), version).expect("writing to a Vec cannot fail");
    String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8")
}

/// The variables a description of `version` declares. FMI 3.0 requires
/// exactly one independent variable; FMI 2.0 makes a missing one implicit
/// (time, in s), and FMI Library, libcosim's parser, refuses a declared one
/// without a start value, which FMI 2.0 forbids it to have. So FMI 2.0
/// leaves it out. It must be the last row, so that leaving it out moves no
/// other variable's index or value reference.
fn declared(variables: &[Variable], version: FmiVersion) -> &[Variable] {
    let independent = variables.iter().position(|v| v.causality == Causality::Independent);
    match (version, independent) {
        (FmiVersion::V2, Some(i)) => {
            assert_eq!(i + 1, variables.len(), "the independent variable must be the last row");
            &variables[..i]
        }
        _ => variables,
    }
}

fn root(w: &mut W, info: &ModelInfo, vars: &[Variable], version: FmiVersion) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    // FMI 3.0 renamed the GUID to instantiationToken and dropped
    // numberOfEventIndicators (event indicators are listed in ModelStructure).
    let (fmi_version, token) = match version {
        FmiVersion::V2 => ("2.0", "guid"),
        FmiVersion::V3 => ("3.0", "instantiationToken"),
    };
    let mut attrs = vec![
        ("fmiVersion", fmi_version),
        ("modelName", info.model_name),
        (token, info.guid),
        ("description", info.description),
        ("version", info.version),
        ("generationTool", info.generation_tool),
        ("variableNamingConvention", "flat"),
    ];
    let indicators = vars.iter().filter(|v| v.indicator).count().to_string();
    if version == FmiVersion::V2 {
        attrs.push(("numberOfEventIndicators", indicators.as_str()));
    }
    w.create_element("fmiModelDescription").with_attributes(attrs).write_inner_content(|w| {
        if info.capabilities.model_exchange {
            model_exchange(w, info, version)?;
        }
        co_simulation(w, info, version)?;
        unit_definitions(w, vars)?;
        log_categories(w, info)?;
        default_experiment(w, info)?;
        model_variables(w, vars, version)?;
        model_structure(w, vars, version)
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

/// The capability flags in each standard's spelling and schema order. FMI
/// 3.0 has no canInterpolateInputs (intermediate input smoothness replaced
/// it) and FMI 2.0 no adjoint derivatives, so each version leaves out the
/// flag it cannot express.
fn co_simulation(w: &mut W, info: &ModelInfo, version: FmiVersion) -> io::Result<()> {
    let c = &info.capabilities;
    let order = c.max_output_derivative_order.to_string();
    let order = order.as_str();
    let attrs = match version {
        FmiVersion::V2 => vec![
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", flag(c.can_interpolate_inputs)),
            ("maxOutputDerivativeOrder", order),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(c.can_serialize_fmu_state)),
            ("providesDirectionalDerivative", flag(c.provides_directional_derivative)),
        ],
        FmiVersion::V3 => vec![
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUState", flag(c.can_serialize_fmu_state)),
            ("providesDirectionalDerivatives", flag(c.provides_directional_derivative)),
            ("providesAdjointDerivatives", flag(c.provides_adjoint_derivatives)),
            ("providesPerElementDependencies", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", order),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ],
    };
    w.create_element("CoSimulation").with_attributes(attrs).write_empty()?;
    Ok(())
}

/// The Model Exchange flags in each standard's spelling and schema order:
/// no step event is ever signalled through fmi2CompletedIntegratorStep
/// (every switch has its event indicator), so hosts may skip that call.
fn model_exchange(w: &mut W, info: &ModelInfo, version: FmiVersion) -> io::Result<()> {
    let c = &info.capabilities;
    let attrs = match version {
        FmiVersion::V2 => vec![
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            ("completedIntegratorStepNotNeeded", "true"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(c.can_serialize_fmu_state)),
            ("providesDirectionalDerivative", flag(c.provides_directional_derivative)),
        ],
        FmiVersion::V3 => vec![
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUState", flag(c.can_serialize_fmu_state)),
            ("providesDirectionalDerivatives", flag(c.provides_directional_derivative)),
            ("providesAdjointDerivatives", flag(c.provides_adjoint_derivatives)),
            ("providesPerElementDependencies", "false"),
            ("needsCompletedIntegratorStep", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ],
    };
    w.create_element("ModelExchange").with_attributes(attrs).write_empty()?;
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
        if u.exponents.is_some() {
            let attrs: Vec<(&str, String)> = u.base_units().into_iter().map(|(n, e)| (n, e.to_string())).collect();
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
        Causality::Independent => "independent",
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

fn model_variables(w: &mut W, vars: &[Variable], version: FmiVersion) -> io::Result<()> {
    w.create_element("ModelVariables").write_inner_content(|w| {
        for (i, v) in vars.iter().enumerate() {
            match version {
                FmiVersion::V2 => scalar_variable(w, value_reference(i), v)?,
                FmiVersion::V3 => typed_variable(w, value_reference(i), v)?,
            }
        }
        Ok(())
    })?;
    Ok(())
}

/// The attributes every variable has, whatever its type.
fn common_attributes(vr: &str, v: &Variable) -> Vec<(&'static str, String)> {
    let mut attrs = vec![
        ("name", v.name.to_string()),
        ("valueReference", vr.to_string()),
        ("description", v.description.to_string()),
        ("causality", causality(v.causality).to_string()),
        ("variability", variability(v.variability).to_string()),
    ];
    attrs.extend(v.initial.map(|i| ("initial", initial(i).to_string())));
    attrs
}

/// quick-xml wants borrowed pairs; the attribute lists own their values.
fn as_str<'a>(attrs: &'a [(&'static str, String)]) -> impl Iterator<Item = (&'a str, &'a str)> {
    attrs.iter().map(|(n, v)| (*n, v.as_str()))
}

/// FMI 2.0: `<ScalarVariable …><Real …/></ScalarVariable>`.
fn scalar_variable(w: &mut W, vr: u32, v: &Variable) -> io::Result<()> {
    let common = common_attributes(&vr.to_string(), v);
    w.create_element("ScalarVariable").with_attributes(as_str(&common)).write_inner_content(|w| {
        let typed = type_attributes(v);
        w.create_element(type_name(&v.kind, FmiVersion::V2)).with_attributes(as_str(&typed)).write_empty()?;
        Ok(())
    })?;
    Ok(())
}

/// FMI 3.0: one element per variable, named after its type and carrying the
/// type's attributes itself; a String has none but its start, which is a
/// child `<Start value="…"/>` (a String may be an array of several starts).
fn typed_variable(w: &mut W, vr: u32, v: &Variable) -> io::Result<()> {
    let mut attrs = common_attributes(&vr.to_string(), v);
    let string_start = match v.kind {
        Kind::String { start } => start,
        _ => {
            attrs.extend(type_attributes(v));
            None
        }
    };
    let e = w.create_element(type_name(&v.kind, FmiVersion::V3)).with_attributes(as_str(&attrs));
    match string_start {
        None => e.write_empty()?,
        Some(value) => e.write_inner_content(|w| {
            w.create_element("Start").with_attribute(("value", value)).write_empty()?;
            Ok(())
        })?,
    };
    Ok(())
}

fn type_name(kind: &Kind, version: FmiVersion) -> &'static str {
    match (kind, version) {
        (Kind::Real { .. }, FmiVersion::V2) => "Real",
        (Kind::Real { .. }, FmiVersion::V3) => "Float64",
        (Kind::Integer { .. }, FmiVersion::V2) => "Integer",
        (Kind::Integer { .. }, FmiVersion::V3) => "Int32",
        (Kind::Boolean { .. }, _) => "Boolean",
        (Kind::String { .. }, _) => "String",
    }
}

/// The type-specific attributes, in schema order (unit, displayUnit, min,
/// max, nominal, start, derivative), the same in both versions: a state's
/// nominal, and on a derivative the state it derives, by its 1-based
/// position, which is its value reference too ([`value_reference`]).
fn type_attributes(v: &Variable) -> Vec<(&'static str, String)> {
    let mut attrs: Vec<(&'static str, String)> = Vec::new();
    match v.kind {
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
            attrs.extend(v.state.map(|s| ("nominal", num(s.nominal))));
            attrs.extend(start.map(|x| ("start", num(x))));
            attrs.extend(v.derivative_of.map(|i| ("derivative", value_reference(i).to_string())));
        }
        Kind::Integer { start, min, max } => {
            attrs.extend(min.map(|x| ("min", x.to_string())));
            attrs.extend(max.map(|x| ("max", x.to_string())));
            attrs.extend(start.map(|x| ("start", x.to_string())));
        }
        Kind::Boolean { start } => attrs.extend(start.map(|x| ("start", flag(x).to_string()))),
        Kind::String { start } => attrs.extend(start.map(|x| ("start", x.to_string()))),
    }
    attrs
}

/// One entry of `ModelStructure`: the variable's position in the table and
/// the positions it depends on (`None`: attribute left out, which the
/// standards read as "depends on all knowns").
struct Unknown {
    var: usize,
    dependencies: Option<Vec<usize>>,
}

/// The outputs. A Real output depends on the inputs, and in Model Exchange
/// on the states: its dependencies are left out, which says "on every
/// known" and is true of the equations and of the co-simulation step map
/// alike (every Real output after a step depends on every input held over
/// it). Other outputs (counters) depend on none.
fn outputs(vars: &[Variable]) -> Vec<Unknown> {
    let depends = |i: usize| if matches!(vars[i].kind, Kind::Real { .. }) { None } else { Some(Vec::new()) };
    positions(vars, |v| v.causality == Causality::Output).map(|var| Unknown { var, dependencies: depends(var) }).collect()
}

/// The derivatives of the continuous states, in state order (the order of
/// their rows), each depending on every known.
fn derivatives(vars: &[Variable]) -> Vec<Unknown> {
    positions(vars, |v| v.derivative_of.is_some()).map(|var| Unknown { var, dependencies: None }).collect()
}

/// The event indicators (FMI 3.0 lists them; FMI 2.0 counts them).
fn indicators(vars: &[Variable]) -> Vec<Unknown> {
    positions(vars, |v| v.indicator).map(|var| Unknown { var, dependencies: None }).collect()
}

/// Initial unknowns (the same rule in FMI 2.0 §2.2.8 and 3.0 §2.4.8):
/// outputs and calculated parameters computed at initialisation, and the
/// continuous states and their derivatives whose initial is approx or
/// calculated, once each, in table order; they depend on the start values
/// and the inputs, their dependency lists are left out.
fn initial_unknowns(vars: &[Variable]) -> Vec<Unknown> {
    positions(vars, |v| {
        let computed = matches!(v.initial, Some(Initial::Approx | Initial::Calculated));
        let kind =
            matches!(v.causality, Causality::Output | Causality::CalculatedParameter) || v.state.is_some() || v.derivative_of.is_some();
        computed && kind && !v.indicator
    })
    .map(|var| Unknown { var, dependencies: None })
    .collect()
}

fn positions(vars: &[Variable], pred: fn(&Variable) -> bool) -> impl Iterator<Item = usize> + '_ {
    vars.iter().enumerate().filter(move |(_, v)| pred(v)).map(|(i, _)| i)
}

/// FMI 2.0 wraps each list (`<Outputs><Unknown index="…"/>`) and refers to a
/// variable by its 1-based position in ModelVariables; FMI 3.0 names each
/// entry (`<Output valueReference="…"/>`) and refers by value reference
/// (which is that position too, [`value_reference`]). FMI 3.0 lists the
/// event indicators last; FMI 2.0 only counts them (the root's
/// numberOfEventIndicators).
fn model_structure(w: &mut W, vars: &[Variable], version: FmiVersion) -> io::Result<()> {
    let mut lists = vec![
        ("Outputs", "Output", outputs(vars)),
        ("Derivatives", "ContinuousStateDerivative", derivatives(vars)),
        ("InitialUnknowns", "InitialUnknown", initial_unknowns(vars)),
    ];
    if version == FmiVersion::V3 {
        lists.push(("", "EventIndicator", indicators(vars)));
    }
    w.create_element("ModelStructure").write_inner_content(|w| {
        for (list, entry, unknowns) in &lists {
            match version {
                FmiVersion::V2 if !unknowns.is_empty() => {
                    w.create_element(*list).write_inner_content(|w| unknowns.iter().try_for_each(|u| unknown(w, "Unknown", u, version)))?;
                }
                FmiVersion::V2 => {}
                FmiVersion::V3 => unknowns.iter().try_for_each(|u| unknown(w, entry, u, version))?,
            }
        }
        Ok(())
    })?;
    Ok(())
}

fn unknown(w: &mut W, tag: &str, u: &Unknown, version: FmiVersion) -> io::Result<()> {
    let (attribute, reference): (&str, fn(usize) -> String) = match version {
        FmiVersion::V2 => ("index", |i| (i + 1).to_string()),
        FmiVersion::V3 => ("valueReference", |i| value_reference(i).to_string()),
    };
    let mut e = w.create_element(tag).with_attribute((attribute, reference(u.var).as_str()));
    if let Some(deps) = &u.dependencies {
        let deps: Vec<String> = deps.iter().map(|&i| reference(i)).collect();
        e = e.with_attribute(("dependencies", deps.join(" ").as_str()));
    }
    e.write_empty()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two inputs, a Real output and an Integer output (a counter).
    fn table() -> [Variable; 4] {
        [
            Variable::real("v", "m/s", "").input(0.0),
            Variable::real("R", "Ohm", "").input(1.0),
            Variable::real("F", "N", "").output(),
            Variable::integer("n", "").output(),
        ]
    }

    fn info(capabilities: crate::Capabilities) -> ModelInfo<'static> {
        ModelInfo {
            model_name: "M",
            model_identifier: "M",
            guid: "{0}",
            description: "",
            version: "0",
            generation_tool: "t",
            capabilities,
            log_categories: &[],
            default_experiment: (0.0, 1.0, 1e-3),
        }
    }

    #[test]
    fn real_outputs_depend_on_every_known_and_counters_on_none() {
        let xml = write_xml(&info(Default::default()), &table(), FmiVersion::V2);
        assert!(xml.contains(r#"<Unknown index="3"/>"#), "{xml}");
        assert!(xml.contains(r#"<Unknown index="4" dependencies=""/>"#), "{xml}");
    }

    /// A state, its derivative and an event indicator: the Model Exchange
    /// element first, the derivative naming its state, the state's
    /// nominal, the lists of each standard.
    #[test]
    fn model_exchange_declares_states_derivatives_and_indicators() {
        let mut vars = vec![Variable::real("v", "m/s", "").input(0.0), Variable::real("i", "A", "").output().state(1.0, "der(i)", "A/s")];
        let der = vars[1].derivative_row(1).unwrap();
        vars.push(der);
        vars.push(Variable { indicator: true, ..Variable::real("z", "A", "") });
        let caps = crate::Capabilities { model_exchange: true, ..Default::default() };
        let v2 = write_xml(&info(caps), &vars, FmiVersion::V2);
        assert!(v2.contains(r#"numberOfEventIndicators="1""#) && v2.find("<ModelExchange") < v2.find("<CoSimulation"), "{v2}");
        assert!(v2.contains(r#"<Real unit="A" nominal="1.0"/>"#) && v2.contains(r#"<Real unit="A/s" derivative="2"/>"#), "{v2}");
        assert!(v2.contains("<Derivatives>\n      <Unknown index=\"3\"/>"), "{v2}");
        assert!(
            v2.contains("<InitialUnknowns>\n      <Unknown index=\"2\"/>\n      <Unknown index=\"3\"/>\n    </InitialUnknowns>"),
            "{v2}"
        );
        let v3 = write_xml(&info(caps), &vars, FmiVersion::V3);
        let order =
            ["<Output ", "<ContinuousStateDerivative valueReference=\"3\"/>", "<InitialUnknown ", "<EventIndicator valueReference=\"4\"/>"];
        let at: Vec<usize> = order.iter().map(|t| v3.find(t).unwrap_or_else(|| panic!("{t} in {v3}"))).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]) && !v3.contains("numberOfEventIndicators"), "{v3}");
    }

    /// FMI 3.0 refers by value reference: the 1-based position, as FMI
    /// 2.0's indices.
    #[test]
    fn fmi3_model_structure_uses_value_references() {
        let xml = write_xml(&info(Default::default()), &table(), FmiVersion::V3);
        assert!(xml.contains(r#"<Float64 name="v" valueReference="1""#), "{xml}");
        assert!(xml.contains(r#"<Output valueReference="3"/>"#), "{xml}");
        assert!(xml.contains(r#"<Output valueReference="4" dependencies=""/>"#), "{xml}");
        assert!(xml.contains(r#"<InitialUnknown valueReference="3"/>"#), "{xml}");
        assert!(!xml.contains("index=") && !xml.contains("<Outputs>"), "{xml}");
    }

    /// FMI 3.0 declares the independent variable; FMI 2.0 leaves it implicit.
    #[test]
    fn only_fmi3_declares_the_independent_variable() {
        let mut vars = table().to_vec();
        vars.push(Variable::real("time", "s", "").independent());
        let v3 = write_xml(&info(Default::default()), &vars, FmiVersion::V3);
        assert!(
            v3.contains(
                r#"<Float64 name="time" valueReference="5" description="" causality="independent" variability="continuous" unit="s"/>"#
            ),
            "{v3}"
        );
        let v2 = write_xml(&info(Default::default()), &vars, FmiVersion::V2);
        assert!(!v2.contains("independent") && v2 == write_xml(&info(Default::default()), &table(), FmiVersion::V2), "{v2}");
    }

    #[test]
    fn fmi3_variables_carry_their_type_attributes() {
        let vars = [Variable::real("x", "m", "d").display("mm").range(-1.0, 1.0).parameter(0.5, "")];
        let xml = write_xml(&info(Default::default()), &vars, FmiVersion::V3);
        let expected = r#"<Float64 name="x" valueReference="1" description="d" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="-1.0" max="1.0" start="0.5"/>"#;
        assert!(xml.contains(expected), "{xml}");
        assert!(!xml.contains("ScalarVariable"), "{xml}");
    }

    #[test]
    fn fmi3_string_start_is_a_child_element() {
        let mut s = Variable::string("s", "").causality(Causality::Parameter);
        s.kind = Kind::String { start: Some("a&b") };
        let xml = write_xml(&info(Default::default()), &[s], FmiVersion::V3);
        let expected = "<String name=\"s\" valueReference=\"1\" description=\"\" causality=\"parameter\" variability=\"fixed\">\n      <Start value=\"a&amp;b\"/>\n    </String>";
        assert!(xml.contains(expected), "{xml}");
    }

    #[test]
    fn fmi3_root_has_an_instantiation_token_and_no_guid() {
        let xml = write_xml(&info(Default::default()), &table(), FmiVersion::V3);
        assert!(xml.contains(r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{0}""#), "{xml}");
        assert!(!xml.contains("guid=") && !xml.contains("numberOfEventIndicators"), "{xml}");
    }

    /// canInterpolateInputs is an FMI 2.0 flag; adjoint derivatives exist only in FMI 3.0.
    #[test]
    fn each_version_writes_only_its_own_capability_flags() {
        let all = crate::Capabilities { can_interpolate_inputs: true, provides_adjoint_derivatives: true, ..Default::default() };
        let v2 = write_xml(&info(all), &table(), FmiVersion::V2);
        let v3 = write_xml(&info(all), &table(), FmiVersion::V3);
        assert!(v2.contains(r#"canInterpolateInputs="true""#) && !v2.contains("providesAdjointDerivatives"), "{v2}");
        assert!(v3.contains(r#"providesAdjointDerivatives="true""#) && !v3.contains("canInterpolateInputs"), "{v3}");
    }
}
