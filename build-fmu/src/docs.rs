//! `documentation/index.html`: the model's own physics text plus the
//! variable table, generated from the same rows as the XML.

use ehsa::registry::ModelEntry;
use model_description::{value_reference, Kind, Variable};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v}")).unwrap_or_default()
}

fn row(vr: u32, v: &Variable) -> String {
    let (unit, start, min, max) = match v.kind {
        Kind::Real { unit, start, min, max, .. } => (unit.to_string(), opt(start), opt(min), opt(max)),
        Kind::Boolean { start } => ("".into(), start.map(|b| b.to_string()).unwrap_or_default(), "".into(), "".into()),
        Kind::Integer { start, .. } => ("".into(), start.map(|b| b.to_string()).unwrap_or_default(), "".into(), "".into()),
        Kind::String { start } => ("".into(), start.unwrap_or_default().to_string(), "".into(), "".into()),
    };
    format!(
        "<tr><td>{vr}</td><td><code>{}</code></td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{start}</td><td>{min}</td><td>{max}</td><td>{}</td><td>{}</td></tr>\n",
        escape(v.name),
        v.causality,
        v.variability,
        escape(&unit),
        escape(v.description),
        escape(v.source)
    )
}

/// `model_doc`: the FMU carries `documentation/model.md` (equations,
/// every default's derivation and source, the papers' errors).
pub fn index_html(entry: &ModelEntry, variables: &[Variable], model_doc: bool) -> String {
    let rows: String = variables.iter().enumerate().map(|(i, v)| row(value_reference(i), v)).collect();
    let reference = if model_doc {
        format!(
            "<p>The model reference, <a href=\"model.md\">model.md</a> beside this page (<code>docs/models/{}.md</code> in the project's repository, \
the name the sources below cite), gives the equations implemented with their paper numbers, how each default was derived and from which \
source, the errors found in the papers, and the published figures the model reaches and those it cannot.</p>\n",
            entry.module
        )
    } else {
        String::new()
    };
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\n\
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px}}</style>\n\
</head><body>\n<h1>{id}</h1>\n<p>{desc}</p>\n{doc}\n{reference}\
{interface}<h3>Variables</h3>\n<table><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th><th>source of the default</th></tr>\n{rows}</table>\n\
</body></html>\n",
        id = entry.identifier,
        desc = escape(entry.description),
        doc = entry.doc,
        interface = entry.interface,
    )
}

/// The variable table of one FMU in `docs/variables.md` (`build-fmu --variables-md`).
pub fn markdown_table(entry: &ModelEntry, variables: &[Variable]) -> String {
    let mut md =
        format!("#### {}\n\n| vr | name | causality | unit | start | description |\n|---|---|---|---|---|---|\n", entry.identifier);
    for (vr, v) in variables.iter().enumerate().map(|(i, v)| (value_reference(i), v)) {
        let (unit, start) = match v.kind {
            Kind::Real { unit, start, .. } => (unit.to_string(), opt(start)),
            Kind::Boolean { start } => ("".into(), start.map(|b| b.to_string()).unwrap_or_default()),
            Kind::Integer { start, .. } => ("".into(), start.map(|b| b.to_string()).unwrap_or_default()),
            Kind::String { start } => ("".into(), start.unwrap_or_default().to_string()),
        };
        let causality = format!("{:?}", v.causality).to_lowercase();
        md += &format!("| {vr} | `{}` | {causality} | {unit} | {start} | {} |\n", v.name, v.description.replace('|', "/"));
    }
    md
}

#[cfg(test)]
mod tests {
    /// The tables of docs/variables.md are the generated ones: regenerate
    /// them with `python3 scripts/variable-tables.py` when a table changes.
    #[test]
    fn docs_variable_tables_match_the_model_tables() {
        let page = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/variables.md")).unwrap();
        for entry in ehsa::registry::all() {
            let table = super::markdown_table(entry, &(entry.variables)());
            assert!(page.contains(&table), "docs/variables.md lacks the current table of {}:\n{table}", entry.identifier);
        }
    }
}
