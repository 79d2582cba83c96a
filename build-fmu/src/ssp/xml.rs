//! The SSD and SSV documents of an archive, written with quick-xml, as the
//! model descriptions are.

use std::collections::BTreeSet;
use std::io;

use model_description::{Value, Variable};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use super::*;

pub(super) type W = Writer<Vec<u8>>;

pub(super) const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub(super) const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub(super) const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
pub(super) const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// The namespace OMSimulator writes and reads its annotations in.
pub(super) const NS_OMS: &str = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";
pub(super) const GENERATION_TOOL: &str = concat!("ehsa build-fmu ", env!("CARGO_PKG_VERSION"));

pub(super) fn document(body: impl FnOnce(&mut W) -> io::Result<()>) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .and_then(|_| body(&mut w))
        .expect("writing to a Vec cannot fail");
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// `<ssc:Unit>` (or `<ssv:Unit>`, `prefix`) definitions of the named units,
/// from the SI exponents of `model_description::UNITS`.
pub(super) fn units(w: &mut W, prefix: &str, names: &BTreeSet<&str>) -> io::Result<()> {
    if names.is_empty() {
        return Ok(());
    }
    w.create_element(format!("{prefix}:Units")).write_inner_content(|w| {
        for name in names {
            let u = model_description::unit(name).expect("every variable's unit is in UNITS");
            w.create_element("ssc:Unit").with_attribute(("name", *name)).write_inner_content(|w| {
                let exps: Vec<(&str, String)> = u.base_units().into_iter().map(|(n, e)| (n, e.to_string())).collect();
                w.create_element("ssc:BaseUnit").with_attributes(exps.iter().map(|(n, e)| (*n, e.as_str()))).write_empty()?;
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The unit of variable `name`, if it is a Real.
pub(super) fn unit_of(vars: &[Variable], name: &str) -> Option<&'static str> {
    vars.iter().find(|v| v.name == name).and_then(|v| v.unit())
}

/// An .ssv file: `params` are (name as written, unit, value), each
/// written `<ssv:Real value=… unit=…/>` or `<ssv:Boolean value=…/>`.
pub(super) fn ssv(set: &str, params: &[(String, Option<&'static str>, Value)]) -> String {
    document(|w| {
        let attrs = [("xmlns:ssc", NS_SSC), ("xmlns:ssv", NS_SSV), ("version", "1.0"), ("name", set)];
        w.create_element("ssv:ParameterSet").with_attributes(attrs).write_inner_content(|w| {
            w.create_element("ssv:Parameters").write_inner_content(|w| {
                for (name, unit, value) in params {
                    w.create_element("ssv:Parameter").with_attribute(("name", name.as_str())).write_inner_content(|w| {
                        let text = value.text();
                        let mut e = w.create_element(match value {
                            Value::Real(_) => "ssv:Real",
                            Value::Boolean(_) => "ssv:Boolean",
                        });
                        e = e.with_attribute(("value", text.as_str()));
                        if let (Value::Real(_), Some(u)) = (value, unit) {
                            e = e.with_attribute(("unit", *u));
                        }
                        e.write_empty()?;
                        Ok(())
                    })?;
                }
                Ok(())
            })?;
            let used: BTreeSet<&str> = params.iter().filter(|(_, _, v)| matches!(v, Value::Real(_))).filter_map(|(_, u, _)| *u).collect();
            units(w, "ssv", &used)
        })?;
        Ok(())
    })
}

/// A component of the system: its name, FMU variables and connectors.
pub(super) struct Component<'a> {
    pub(super) name: &'static str,
    pub(super) identifier: &'static str,
    pub(super) vars: &'a [Variable],
    pub(super) connectors: &'a [&'static str],
}

/// Kind and unit of connector `name` of `c`, checked against the FMU: a
/// Real input or output.
pub(super) fn connector(c: &Component, name: &str) -> Result<(&'static str, &'static str), String> {
    let v = c.vars.iter().find(|v| v.name == name).ok_or_else(|| format!("{} has no variable {name}", c.identifier))?;
    let kind = match v.causality {
        Causality::Input => "input",
        Causality::Output => "output",
        other => return Err(format!("{}.{name} is {other:?}, not an input or output", c.identifier)),
    };
    let unit = v.unit().ok_or_else(|| format!("{}.{name} is not a Real", c.identifier))?;
    Ok((kind, unit))
}

/// A `SystemStructure.ssd` (or `<Set>.ssd`) binding the set `set`, with
/// the default experiment at step `h`.
pub(super) fn ssd(system: &str, set: &str, components: &[Component], connections: &[(End, End)], h: f64) -> Result<String, String> {
    let mut typed = Vec::new();
    for c in components {
        let list: Result<Vec<_>, String> = c.connectors.iter().map(|n| connector(c, n).map(|(k, u)| (*n, k, u))).collect();
        typed.push(list?);
    }
    let used: BTreeSet<&str> = typed.iter().flatten().map(|(_, _, u)| *u).collect();
    Ok(document(|w| {
        let attrs = [
            ("xmlns:ssc", NS_SSC),
            ("xmlns:ssd", NS_SSD),
            ("xmlns:osp", NS_OSP),
            ("xmlns:oms", NS_OMS),
            ("name", system),
            ("version", "1.0"),
            ("generationTool", GENERATION_TOOL),
        ];
        w.create_element("ssd:SystemStructureDescription").with_attributes(attrs).write_inner_content(|w| {
            w.create_element("ssd:System").with_attribute(("name", system)).write_inner_content(|w| {
                bindings(w, &format!("resources/{set}.ssv"))?;
                w.create_element("ssd:Elements").write_inner_content(|w| {
                    components.iter().zip(&typed).try_for_each(|(c, connectors)| component(w, c, connectors, set))
                })?;
                w.create_element("ssd:Connections").write_inner_content(|w| {
                    for &((a, ac), (b, bc)) in connections {
                        let attrs = [("startElement", a), ("startConnector", ac), ("endElement", b), ("endConnector", bc)];
                        w.create_element("ssd:Connection").with_attributes(attrs).write_empty()?;
                    }
                    Ok(())
                })?;
                fixed_step_master(w, h)
            })?;
            units(w, "ssd", &used)?;
            default_experiment(w, h)
        })?;
        Ok(())
    }))
}

/// One `<ssd:Component>`: its FMU, its typed connectors (name, kind,
/// unit) and its binding to `resources/<set>_<component>.ssv`.
pub(super) fn component(w: &mut W, c: &Component, connectors: &[(&str, &str, &str)], set: &str) -> io::Result<()> {
    let source = format!("resources/{}.fmu", c.identifier);
    let attrs = [("name", c.name), ("source", source.as_str()), ("type", "application/x-fmu-sharedlibrary")];
    w.create_element("ssd:Component").with_attributes(attrs).write_inner_content(|w| {
        w.create_element("ssd:Connectors").write_inner_content(|w| {
            for (name, kind, unit) in connectors {
                w.create_element("ssd:Connector").with_attributes([("name", *name), ("kind", *kind)]).write_inner_content(|w| {
                    w.create_element("ssc:Real").with_attribute(("unit", *unit)).write_empty()?;
                    Ok(())
                })?;
            }
            Ok(())
        })?;
        bindings(w, &format!("resources/{set}_{}.ssv", c.name))
    })?;
    Ok(())
}

/// `<ssd:DefaultExperiment>` from 0 to [`STOP`], with the OSP annotation
/// of the step `h`: libcosim takes its step from there (and crashes
/// without one).
pub(super) fn default_experiment(w: &mut W, h: f64) -> io::Result<()> {
    let (stop, step) = (STOP.to_string(), format!("{h:?}"));
    let attrs = [("startTime", "0"), ("stopTime", stop.as_str())];
    w.create_element("ssd:DefaultExperiment").with_attributes(attrs).write_inner_content(|w| {
        let path = ["osp:Algorithm", "osp:FixedStepAlgorithm"];
        annotation(w, "com.opensimulationplatform", &path, &[("baseStepSize", step.as_str())])
    })?;
    Ok(())
}

/// The system's OpenModelica annotation: OMSimulator takes the kind of a
/// system from its master, and refuses a system without one ("[NewSystem]
/// internal error"). The tolerances are those OMSimulator writes itself;
/// a fixed-step master does not use them.
pub(super) fn fixed_step_master(w: &mut W, h: f64) -> io::Result<()> {
    let step = format!("{h:?}");
    let path = ["oms:Annotations", "oms:SimulationInformation", "oms:FixedStepMaster"];
    let attrs = [("description", "oms-ma"), ("stepSize", step.as_str()), ("absoluteTolerance", "0.0001"), ("relativeTolerance", "0.0001")];
    annotation(w, "org.openmodelica", &path, &attrs)
}

/// `<ssd:Annotations><ssc:Annotation type="kind">` around the elements of
/// `path`, each inside the one before, the last empty with `attrs`.
fn annotation(w: &mut W, kind: &str, path: &[&str], attrs: &[(&str, &str)]) -> io::Result<()> {
    w.create_element("ssd:Annotations").write_inner_content(|w| {
        w.create_element("ssc:Annotation").with_attribute(("type", kind)).write_inner_content(|w| nested(w, path, attrs))?;
        Ok(())
    })?;
    Ok(())
}

fn nested(w: &mut W, path: &[&str], attrs: &[(&str, &str)]) -> io::Result<()> {
    match path {
        [] => Ok(()),
        [leaf] => {
            w.create_element(*leaf).with_attributes(attrs.iter().copied()).write_empty()?;
            Ok(())
        }
        [outer, inner @ ..] => {
            w.create_element(*outer).write_inner_content(|w| nested(w, inner, attrs))?;
            Ok(())
        }
    }
}

pub(super) fn bindings(w: &mut W, source: &str) -> io::Result<()> {
    w.create_element("ssd:ParameterBindings").write_inner_content(|w| {
        w.create_element("ssd:ParameterBinding").with_attribute(("source", source)).write_empty()?;
        Ok(())
    })?;
    Ok(())
}
