//! The few facts of a `modelDescription.xml` a host needs to drive the
//! inner loop: GUID (FMI 3.0: instantiation token), model identifier, value
//! references by name and the continuous states (Model Exchange), read with
//! `fmi-schema` (the rust-fmi family's FMI 2.0 schema, as the tests use).

use std::collections::HashMap;

use fmi_schema::fmi2::{Causality, Fmi2ModelDescription, ScalarVariableElement};

pub struct ModelDescription {
    pub guid: String,
    pub model_identifier: String,
    pub generation_tool: String,
    pub value_refs: HashMap<String, u32>,
    /// Value references of the continuous states, in the order of
    /// `<Derivatives>` (empty without Model Exchange).
    pub states: Vec<u32>,
    /// The first Real input: its value reference and name.
    pub drive: Option<(u32, String)>,
}

pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let md: Fmi2ModelDescription = fmi_schema::deserialize(xml).map_err(|e| format!("modelDescription.xml: {e:?}"))?;
    let cs = md.co_simulation.ok_or("not a co-simulation FMU")?;
    let vars = &md.model_variables.variables;
    let state = |index: u32| -> Option<u32> {
        match &vars.get(index.checked_sub(1)? as usize)?.elem {
            ScalarVariableElement::Real(r) => Some(vars.get(r.derivative?.checked_sub(1)? as usize)?.value_reference),
            _ => None,
        }
    };
    let states = match md.model_exchange {
        Some(_) => md
            .model_structure
            .derivatives
            .unknowns
            .iter()
            .map(|u| state(u.index).ok_or("a derivative without its state"))
            .collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    let drive = vars
        .iter()
        .find(|v| v.causality == Causality::Input && matches!(v.elem, ScalarVariableElement::Real(_)))
        .map(|v| (v.value_reference, v.name.clone()));
    let value_refs = md.model_variables.variables.into_iter().map(|v| (v.name, v.value_reference)).collect();
    Ok(ModelDescription {
        guid: md.guid,
        model_identifier: cs.model_identifier,
        generation_tool: md.generation_tool.unwrap_or_else(|| "?".into()),
        value_refs,
        states,
        drive,
    })
}

/// An FMI 3.0 description: the token in `guid`; no states or drive (the
/// FMI 3.0 host runs Co-Simulation steps only). Read with quick-xml:
/// fmi-schema 0.8's FMI 3.0 schema refuses the standard's `BaseUnit`
/// attributes `A` and `K` (it expects `a` and `k`).
pub fn parse3(xml: &str) -> Result<ModelDescription, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut token, mut identifier, mut tool, mut value_refs) = (None, None, None, HashMap::new());
    loop {
        let e = match reader.read_event().map_err(|e| format!("modelDescription.xml: {e}"))? {
            Event::Start(e) | Event::Empty(e) => e,
            Event::Eof => break,
            _ => continue,
        };
        let attr = |name: &str| -> Option<String> {
            e.try_get_attribute(name)
                .ok()
                .flatten()
                .and_then(|a| a.normalized_value(quick_xml::XmlVersion::Implicit1_0).ok())
                .map(|v| v.into_owned())
        };
        match e.name().0 {
            "fmiModelDescription" => (token, tool) = (attr("instantiationToken"), attr("generationTool")),
            "CoSimulation" => identifier = attr("modelIdentifier"),
            _ => {
                if let (Some(name), Some(vr)) = (attr("name"), attr("valueReference")) {
                    value_refs.insert(name, vr.parse().map_err(|_| format!("valueReference {vr}"))?);
                }
            }
        }
    }
    Ok(ModelDescription {
        guid: token.ok_or("no instantiationToken")?,
        model_identifier: identifier.ok_or("not a co-simulation FMU")?,
        generation_tool: tool.unwrap_or_else(|| "?".into()),
        value_refs,
        states: Vec::new(),
        drive: None,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_what_the_host_needs() {
        let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
            <fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" generationTool="t">
            <CoSimulation modelIdentifier="M"/>
            <ModelVariables>
            <ScalarVariable valueReference="7" name="F" causality="output"><Real/></ScalarVariable>
            <ScalarVariable name="v" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
            </ModelVariables>
            <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
            </fmiModelDescription>"#;
        let md = super::parse(xml).unwrap();
        assert_eq!((md.guid.as_str(), md.model_identifier.as_str(), md.generation_tool.as_str()), ("{g}", "M", "t"));
        assert_eq!((md.value_refs["F"], md.value_refs["v"]), (7, 0));
        assert!(md.states.is_empty());
    }

    #[test]
    fn reads_the_states_in_the_order_of_the_derivatives() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
            <ModelExchange modelIdentifier="M"/><CoSimulation modelIdentifier="M"/>
            <ModelVariables>
            <ScalarVariable name="x" valueReference="10" causality="output"><Real/></ScalarVariable>
            <ScalarVariable name="i" valueReference="11"><Real/></ScalarVariable>
            <ScalarVariable name="der(i)" valueReference="12"><Real derivative="2"/></ScalarVariable>
            <ScalarVariable name="der(x)" valueReference="13"><Real derivative="1"/></ScalarVariable>
            </ModelVariables>
            <ModelStructure><Outputs><Unknown index="1"/></Outputs>
            <Derivatives><Unknown index="4"/><Unknown index="3"/></Derivatives></ModelStructure>
            </fmiModelDescription>"#;
        assert_eq!(super::parse(xml).unwrap().states, [10, 11]);
    }

    #[test]
    fn reads_an_fmi3_description() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
            <UnitDefinitions><Unit name="A"><BaseUnit A="1"/></Unit></UnitDefinitions>
            <CoSimulation modelIdentifier="M3"/>
            <ModelVariables><Float64 name="v" valueReference="1" causality="input" start="0"/>
            <Float64 name="F" valueReference="4" causality="output"/></ModelVariables>
            <ModelStructure><Output valueReference="4"/></ModelStructure></fmiModelDescription>"#;
        let md = super::parse3(xml).unwrap();
        assert_eq!((md.guid.as_str(), md.model_identifier.as_str()), ("{t}", "M3"));
        assert_eq!((md.value_refs["v"], md.value_refs["F"]), (1, 4));
    }

    #[test]
    fn refuses_a_model_exchange_only_description() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
            <ModelExchange modelIdentifier="M"/><ModelVariables/><ModelStructure/></fmiModelDescription>"#;
        assert_eq!(super::parse(xml).err().as_deref(), Some("not a co-simulation FMU"));
    }
}
