//! The generated FMI 2.0 model description of every model reads back
//! through fmi-schema, an independent parser, with the same variables in
//! value-reference order, its outputs, its derivatives (each pointing back
//! at its state) and its event indicators.

use ehsa::registry;
use fmi_schema::fmi2::{Fmi2ModelDescription, ScalarVariableElement};
use model_description::{value_reference, Causality, FmiVersion, Kind};

#[test]
fn model_description_reads_back_in_value_reference_order() {
    for entry in registry::all() {
        let guid = entry.guid();
        let vars = (entry.variables)();
        let xml = model_description::write_xml(&entry.model_info(guid), &vars, FmiVersion::V2);
        let md: Fmi2ModelDescription = fmi_schema::deserialize(&xml).unwrap_or_else(|e| panic!("{}: {e:?}", entry.identifier));
        assert_eq!(md.guid, guid);
        let parsed = &md.model_variables.variables;
        // Every row but the independent variable, time (the last), which FMI 2.0 leaves implicit.
        assert_eq!(vars.last().map(|v| v.causality), Some(Causality::Independent), "{}", entry.identifier);
        assert_eq!(parsed.len(), vars.len() - 1);
        for (i, (p, v)) in parsed.iter().zip(&vars).enumerate() {
            assert_eq!((p.name.as_str(), p.value_reference), (v.name, value_reference(i)));
            let is_real = matches!(p.elem, ScalarVariableElement::Real(_));
            assert_eq!(is_real, matches!(v.kind, Kind::Real { .. }), "{}", v.name);
        }
        let outputs = md.model_structure.outputs.unknowns.len();
        assert_eq!(outputs, vars.iter().filter(|v| v.causality == Causality::Output).count());
        // Model Exchange: one Derivatives unknown per derivative row (FMI 2.0
        // names them by 1-based index), each pointing back at its state.
        let derivatives: Vec<(u32, Option<u32>)> =
            vars.iter().enumerate().filter_map(|(i, v)| Some((i as u32 + 1, Some(v.derivative_of? as u32 + 1)))).collect();
        let listed: Vec<(u32, Option<u32>)> = md
            .model_structure
            .derivatives
            .unknowns
            .iter()
            .map(|u| match &parsed[u.index as usize - 1].elem {
                ScalarVariableElement::Real(r) => (u.index, r.derivative),
                _ => panic!("{}: a derivative is a Real", entry.identifier),
            })
            .collect();
        assert!(!listed.is_empty() && listed == derivatives, "{}: {listed:?}", entry.identifier);
        let indicators = vars.iter().filter(|v| v.indicator).count();
        assert_eq!(md.num_event_indicators(), indicators, "{}", entry.identifier);
        assert!(md.model_exchange.is_some(), "{}", entry.identifier);
    }
}
