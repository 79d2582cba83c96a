//! The few facts of a `modelDescription.xml` a host needs to drive the
//! inner loop: GUID, model identifier and value references by name, read
//! with `fmi-schema` (the rust-fmi family's FMI 2.0 schema, as the tests use).

use std::collections::HashMap;

use fmi_schema::fmi2::Fmi2ModelDescription;

pub struct ModelDescription {
    pub guid: String,
    pub model_identifier: String,
    pub generation_tool: String,
    pub value_refs: HashMap<String, u32>,
}

pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let md: Fmi2ModelDescription = fmi_schema::deserialize(xml).map_err(|e| format!("modelDescription.xml: {e:?}"))?;
    let cs = md.co_simulation.ok_or("not a co-simulation FMU")?;
    let value_refs = md.model_variables.variables.into_iter().map(|v| (v.name, v.value_reference)).collect();
    Ok(ModelDescription {
        guid: md.guid,
        model_identifier: cs.model_identifier,
        generation_tool: md.generation_tool.unwrap_or_else(|| "?".into()),
        value_refs,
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
    }

    #[test]
    fn refuses_a_model_exchange_only_description() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
            <ModelExchange modelIdentifier="M"/><ModelVariables/><ModelStructure/></fmiModelDescription>"#;
        assert_eq!(super::parse(xml).err().as_deref(), Some("not a co-simulation FMU"));
    }
}
