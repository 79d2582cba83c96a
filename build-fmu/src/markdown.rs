//! Markdown of `docs/models/` as HTML for `documentation/index.html`,
//! rendered by `pulldown-cmark` (CommonMark with tables, the syntax the
//! files use), so the text is written once, in Markdown.

use pulldown_cmark::{html, Event, HeadingLevel, Options, Parser, Tag, TagEnd};

/// `markdown` as an HTML fragment, its headings one level down (the page's
/// own `<h1>` is the model's name).
///
/// Links and images with a relative target are rendered as their text:
/// they point into the project's repository (another document, a source
/// file, a picture beside the Markdown), which the FMU does not carry; only
/// `documentation/` travels with it. Absolute links (with a scheme) and
/// links within the page (`#…`) are kept.
pub fn to_html(markdown: &str) -> String {
    let mut dropped = Vec::new();
    let events = Parser::new_ext(markdown, Options::ENABLE_TABLES).filter_map(|event| match event {
        Event::Start(Tag::Heading { level, id, classes, attrs }) => {
            Some(Event::Start(Tag::Heading { level: lower(level), id, classes, attrs }))
        }
        Event::End(TagEnd::Heading(level)) => Some(Event::End(TagEnd::Heading(lower(level)))),
        Event::Start(Tag::Link { ref dest_url, .. } | Tag::Image { ref dest_url, .. }) => {
            dropped.push(is_relative(dest_url));
            (!dropped.last().copied().unwrap_or(false)).then_some(event)
        }
        Event::End(TagEnd::Link | TagEnd::Image) => (!dropped.pop().unwrap_or(false)).then_some(event),
        other => Some(other),
    });
    let mut out = String::new();
    html::push_html(&mut out, events);
    out
}

fn lower(level: HeadingLevel) -> HeadingLevel {
    match level {
        HeadingLevel::H1 => HeadingLevel::H2,
        HeadingLevel::H2 => HeadingLevel::H3,
        HeadingLevel::H3 => HeadingLevel::H4,
        HeadingLevel::H4 => HeadingLevel::H5,
        HeadingLevel::H5 | HeadingLevel::H6 => HeadingLevel::H6,
    }
}

/// A target without a scheme that is not an anchor on the page.
fn is_relative(url: &str) -> bool {
    !url.starts_with('#') && !url.contains(':')
}

#[cfg(test)]
mod tests {
    use super::to_html;

    #[test]
    fn headings_move_down_tables_render_and_relative_links_become_text() {
        let html = to_html(
            "# Title\n\n## Part\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n\
             See [the cable model](cable.md), ![a sketch](sketch.png), [the standard](https://fmi-standard.org/) and [above](#part).\n",
        );
        assert!(html.contains("<h2>Title</h2>") && html.contains("<h3>Part</h3>"), "{html}");
        assert!(html.contains("<table>") && html.contains("<td>1</td>"), "{html}");
        assert!(html.contains("See the cable model, a sketch, "), "{html}");
        assert!(!html.contains("cable.md") && !html.contains("sketch.png"), "{html}");
        assert!(html.contains(r#"<a href="https://fmi-standard.org/">the standard</a>"#), "{html}");
        assert!(html.contains(r##"<a href="#part">above</a>"##), "{html}");
    }
}
