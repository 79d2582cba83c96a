//! `documentation/index.html`: the model's icon, its figures, its
//! reference document rendered from Markdown, the interface paragraph and
//! the variable table, generated from the same rows as the XML.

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

/// The interface paragraphs, one for every absorber, one for the systems.
const ABSORBER_INTERFACE: &str = include_str!("../../docs/models/interface-absorber.md");
const SYSTEM_INTERFACE: &str = include_str!("../../docs/models/interface-system.md");

/// A model with an interface of its own (the registry's systems), not an absorber's.
pub fn is_system(entry: &ModelEntry) -> bool {
    ehsa::registry::SYSTEMS.iter().any(|s| s.identifier == entry.identifier)
}

/// What the page shows besides the entry's own rows: its reference document
/// (`docs/models/<module>.md`, Markdown) if it has one, its figures (HTML)
/// if it has any, and its icon (SVG).
pub struct Parts<'a> {
    pub model_doc: Option<&'a str>,
    pub figures: Option<&'a str>,
    pub icon_svg: &'a str,
}

pub fn index_html(entry: &ModelEntry, variables: &[Variable], parts: &Parts) -> String {
    let rows: String = variables.iter().enumerate().map(|(i, v)| row(value_reference(i), v)).collect();
    let figures = parts.figures.map_or(String::new(), |f| {
        format!("<h2>Computed by the model</h2>\n<p>Computed when this FMU was built, by the code its binaries are compiled from.</p>\n{f}")
    });
    let reference = match parts.model_doc {
        Some(md) => format!(
            "{}<p>The text above is <code>docs/models/{}.md</code> of the project's repository, also beside this page as \
<code>model.md</code>; the paths it names (<code>src/</code>, <code>tests/</code>, <code>examples/</code>, <code>validation/</code>, \
<code>bench/</code>) are files of that repository.</p>\n",
            crate::markdown::to_html(md),
            entry.module
        ),
        None => "<h2>Model</h2>\n<p>No reference document ships with this model: the description above and the variables below are what it declares.</p>\n".into(),
    };
    let interface = crate::markdown::to_html(if is_system(entry) { SYSTEM_INTERFACE } else { ABSORBER_INTERFACE });
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\n\
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px}}\
header{{display:flex;align-items:center;gap:1em}}header svg{{width:96px;height:96px}}figure{{margin:1em 0}}figure svg{{max-width:100%;height:auto}}\
figcaption{{max-width:640px;font-size:90%}}pre{{background:#f4f4f4;padding:4px 8px;overflow-x:auto}}</style>\n\
</head><body>\n<header>{icon}<h1>{id}</h1></header>\n<p>{desc}</p>\n{figures}{reference}\
{interface}<h2>Variables</h2>\n<table><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th><th>source of the default</th></tr>\n{rows}</table>\n\
</body></html>\n",
        id = entry.identifier,
        desc = escape(entry.description),
        icon = parts.icon_svg,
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
