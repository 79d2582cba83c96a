//! The documentation holds: every relative link reaches a file (and a
//! heading, where it names one), ARCHITECTURE.md names paths and functions
//! that exist and a layering that `src/` keeps, and the README stays a short
//! front door with the set-up commands and an example near its top.

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The Markdown files whose links must resolve, relative to the root.
fn markdown_files() -> Vec<PathBuf> {
    let root = root();
    let mut files: Vec<PathBuf> =
        ["README.md", "ARCHITECTURE.md", "examples/README.md", "cross-check/ReadMe.md"].iter().map(|f| root.join(f)).collect();
    for dir in ["bench", "validation"] {
        files.extend(with_extension(&root.join(dir), "md", false));
    }
    files.extend(with_extension(&root.join("docs"), "md", true));
    files.sort();
    files
}

/// Files in `dir` (and below it, if `deep`) whose name ends in `.ext`.
fn with_extension(dir: &Path, ext: &str, deep: bool) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if deep {
                found.extend(with_extension(&path, ext, deep));
            }
        } else if path.extension().is_some_and(|e| e == ext) {
            found.push(path);
        }
    }
    found
}

/// The text with fenced code blocks blanked out (line count kept): neither
/// their links nor their `#` comments are Markdown.
fn outside_fences(text: &str) -> String {
    let mut fenced = false;
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let fence = line.trim_start().starts_with("```") || line.trim_start().starts_with("~~~");
        if !fenced && !fence {
            out.push_str(line);
        }
        if fence {
            fenced = !fenced;
        }
        out.push('\n');
    }
    out
}

/// Inline code spans of `text` (outside fences), and the text with each
/// span's content blanked out (newlines kept). A span may cross lines.
fn code_spans(text: &str) -> (Vec<String>, String) {
    let chars: Vec<char> = text.chars().collect();
    let (mut spans, mut prose) = (Vec::new(), String::with_capacity(text.len()));
    let mut i = 0;
    while i < chars.len() {
        if chars[i] != '`' {
            prose.push(chars[i]);
            i += 1;
            continue;
        }
        let run = chars[i..].iter().take_while(|&&c| c == '`').count();
        let close = (i + run..chars.len())
            .find(|&j| chars[j..].iter().take_while(|&&c| c == '`').count() == run && (j == 0 || chars[j - 1] != '`'));
        match close {
            Some(j) => {
                let content: String = chars[i + run..j].iter().collect();
                prose.extend(content.chars().map(|c| if c == '\n' { '\n' } else { ' ' }));
                spans.push(content.split_whitespace().collect::<Vec<_>>().join(" "));
                i = j + run;
            }
            None => {
                prose.extend(&chars[i..i + run]);
                i += run;
            }
        }
    }
    (spans, prose)
}

/// Link destinations of Markdown prose: inline links and images
/// `[text](dest)`, and reference definitions `[label]: dest`.
fn link_destinations(prose: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = prose;
    while let Some(at) = rest.find("](") {
        let after = &rest[at + 2..];
        let mut depth = 0;
        let end = after
            .char_indices()
            .find(|&(_, c)| match c {
                '(' => {
                    depth += 1;
                    false
                }
                ')' if depth == 0 => true,
                ')' => {
                    depth -= 1;
                    false
                }
                c => c.is_whitespace(),
            })
            .map_or(after.len(), |(k, _)| k);
        found.push(after[..end].trim_matches(['<', '>']).to_string());
        rest = &after[end..];
    }
    for line in prose.lines() {
        let line = line.trim_start();
        if let Some(label_end) = line.strip_prefix('[').and_then(|l| l.find("]:")) {
            if let Some(dest) = line[label_end + 3..].split_whitespace().next() {
                found.push(dest.trim_matches(['<', '>']).to_string());
            }
        }
    }
    found
}

/// GitHub's anchor for a heading: the rendered text lower-cased, every
/// character but letters, digits, `-`, `_` and spaces dropped, spaces
/// turned into `-`.
fn slug(heading: &str) -> String {
    // The rendered text keeps a code span's content and a link's text.
    let rendered = link_texts(&heading.replace('`', "")).replace('*', "");
    rendered
        .to_lowercase()
        .chars()
        .filter(|&c| c.is_alphanumeric() || c == '-' || c == '_' || c == ' ')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// `[text](dest)` as `text`.
fn link_texts(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(open) = rest.find('[') {
        let Some(mid) = rest[open..].find("](").map(|m| open + m) else { break };
        let Some(close) = rest[mid..].find(')').map(|c| mid + c) else { break };
        out.push_str(&rest[..open]);
        out.push_str(&rest[open + 1..mid]);
        rest = &rest[close + 1..];
    }
    out + rest
}

/// The anchors of a Markdown file's headings, with GitHub's `-1`, `-2` …
/// for repeats.
fn anchors(text: &str) -> Vec<String> {
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut found = Vec::new();
    for line in outside_fences(text).lines() {
        let indent = line.len() - line.trim_start_matches(' ').len();
        let hashes = line.trim_start().chars().take_while(|&c| c == '#').count();
        let after = &line.trim_start()[hashes..];
        if indent > 3 || !(1..=6).contains(&hashes) || !(after.is_empty() || after.starts_with(' ')) {
            continue;
        }
        let base = slug(after.trim().trim_end_matches('#').trim_end());
        let n = seen.entry(base.clone()).or_insert(0);
        found.push(if *n == 0 { base.clone() } else { format!("{base}-{n}") });
        *n += 1;
    }
    found
}

/// Why the relative link `dest` of `file` does not resolve, if it does not.
fn broken(file: &Path, dest: &str) -> Option<String> {
    let external = ["http://", "https://", "mailto:"].iter().any(|s| dest.starts_with(s));
    if external || dest.is_empty() {
        return None;
    }
    let (path, anchor) = dest.split_once('#').unwrap_or((dest, ""));
    let target = if path.is_empty() { file.to_path_buf() } else { file.parent().unwrap().join(path.replace("%20", " ")) };
    let Ok(target) = target.canonicalize() else {
        return Some(format!("{dest}: no such file"));
    };
    if !target.starts_with(root().canonicalize().unwrap()) {
        return Some(format!("{dest}: outside the repository"));
    }
    if anchor.is_empty() || target.extension().is_none_or(|e| e != "md") {
        return None;
    }
    let known = anchors(&read(&target));
    (!known.iter().any(|a| a == anchor)).then(|| format!("{dest}: no heading #{anchor} in {}", target.display()))
}

#[test]
fn every_relative_link_in_the_documentation_reaches_a_file_or_heading() {
    let mut problems = Vec::new();
    let mut checked = 0;
    for file in markdown_files() {
        let (_, prose) = code_spans(&outside_fences(&read(&file)));
        for dest in link_destinations(&prose) {
            checked += 1;
            if let Some(why) = broken(&file, &dest) {
                problems.push(format!("{}: {why}", file.strip_prefix(root()).unwrap().display()));
            }
        }
    }
    assert!(checked > 100, "only {checked} links found: the link reader is broken");
    assert!(problems.is_empty(), "broken links:\n{}", problems.join("\n"));
}

const ARCHITECTURE: &str = "ARCHITECTURE.md";

/// Folders of the repository a path named in backticks can start with.
const TRACKED_FOLDERS: &[&str] = &[
    "src/",
    "tests/",
    "build-fmu/",
    "scripts/",
    "docs/",
    "derive/",
    "model-description/",
    "bench/",
    "examples/",
    "validation/",
    "cross-check/",
    ".ci/",
];

/// The repository path a code span names, if it names one: a path in a
/// tracked folder, or a file at the root; a placeholder (`<name>`, `*`)
/// leaves the folder before it to check.
fn repository_path(span: &str) -> Option<&str> {
    let root_file = !span.contains('/')
        && [".md", ".toml", ".lock", ".txt"].iter().any(|e| span.ends_with(e))
        && span.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
    if span.contains(char::is_whitespace) || !(root_file || TRACKED_FOLDERS.iter().any(|f| span.starts_with(f))) {
        return None;
    }
    match span.find(['<', '*', '…']) {
        Some(k) => Some(&span[..span[..k].rfind('/').map_or(0, |s| s + 1)]),
        None => Some(span),
    }
}

#[test]
fn every_path_architecture_md_names_exists() {
    let (spans, _) = code_spans(&outside_fences(&read(&root().join(ARCHITECTURE))));
    let paths: Vec<&str> = spans.iter().filter_map(|s| repository_path(s)).collect();
    assert!(paths.len() > 40, "only {} paths found: the path reader is broken", paths.len());
    let missing: Vec<&&str> = paths.iter().filter(|p| !root().join(p).exists()).collect();
    assert!(missing.is_empty(), "ARCHITECTURE.md names paths that do not exist: {missing:?}");
}

/// The (file, function) pairs of the call-flow tables: rows of
/// `| step | file | function | what happens |` under "## Call flow".
fn call_flow(text: &str) -> Vec<(String, String)> {
    let section = text.split("\n## Call flow").nth(1).expect("ARCHITECTURE.md has a call-flow section");
    let section = section.split("\n## ").next().unwrap();
    let code = |cell: &str| cell.trim().strip_prefix('`')?.strip_suffix('`').map(str::to_string);
    section
        .lines()
        .filter_map(|row| {
            let cells: Vec<&str> = row.split('|').collect();
            (cells.len() == 6).then(|| Some((code(cells[2])?, code(cells[3])?))).flatten()
        })
        .collect()
}

#[test]
fn every_function_of_the_call_flow_is_defined_where_architecture_md_says() {
    let steps = call_flow(&read(&root().join(ARCHITECTURE)));
    assert!(steps.len() >= 15, "only {} call-flow steps found: the table reader is broken", steps.len());
    for (file, function) in steps {
        let name = function.rsplit("::").next().unwrap();
        let source = read(&root().join(&file));
        let defined = source.match_indices(&format!("fn {name}")).any(|(at, m)| {
            source[at + m.len()..].starts_with(['(', '<']) && (at == 0 || !source[..at].ends_with(|c: char| c.is_alphanumeric()))
        });
        assert!(defined, "ARCHITECTURE.md: `{function}` is not defined in {file}");
    }
}

/// The layers of `src/` each may use, as ARCHITECTURE.md states them:
/// `fmi` → `registry` → `absorber`/`vehicle` → `model`, `physics`, `solver`.
fn allowed(layer: &str) -> &'static [&'static str] {
    match layer {
        "fmi" => &["fmi", "registry", "model"],
        "registry" => &["model", "absorber", "vehicle"],
        "absorber" | "vehicle" => &["absorber", "vehicle", "model", "physics", "solver", "validate"],
        "physics" => &["physics", "model", "validate"],
        "model" => &["model"],
        "solver" => &["solver"],
        "validate" => &[],
        other => panic!("src/{other}: a layer ARCHITECTURE.md does not name"),
    }
}

/// The crate modules that the code (not the comments, not the unit tests)
/// of a Rust file names through `crate::`.
fn crate_paths(source: &str) -> Vec<String> {
    let code: String = source
        .split("#[cfg(test)]\nmod tests")
        .next()
        .unwrap()
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    let ident = |s: &str| s.chars().take_while(|&c| c.is_alphanumeric() || c == '_').collect::<String>();
    let mut found = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        let rest = &code[at + "crate::".len()..];
        if code[..at].ends_with('$') || rest.starts_with('$') {
            continue; // a macro's own `$crate`, or a path a macro is handed
        }
        match rest.strip_prefix('{') {
            Some(group) => found.extend(group.split('}').next().unwrap().split(',').map(|p| ident(p.trim()))),
            None => found.push(ident(rest)),
        }
    }
    found.retain(|m| !m.is_empty());
    found
}

#[test]
fn the_layers_of_src_depend_one_way_as_architecture_md_says() {
    let src = root().join("src");
    let mut checked = 0;
    for file in with_extension(&src, "rs", true) {
        let relative = file.strip_prefix(&src).unwrap();
        let first = relative.components().next().unwrap().as_os_str().to_str().unwrap();
        let layer = first.trim_end_matches(".rs");
        if layer == "lib" {
            continue; // declares the modules
        }
        for module in crate_paths(&read(&file)) {
            checked += 1;
            assert!(allowed(layer).contains(&module.as_str()), "src/{}: the {layer} layer uses crate::{module}", relative.display());
        }
    }
    assert!(checked > 50, "only {checked} crate paths found: the path reader is broken");
}

/// The lines of the README, fences kept.
fn readme() -> Vec<String> {
    read(&root().join("README.md")).lines().map(str::to_string).collect()
}

#[test]
fn the_readme_is_a_short_front_door() {
    let lines = readme();
    assert!(lines.len() <= 200, "README.md has {} lines (at most 200)", lines.len());
    let within = |n: usize, wanted: &str| lines.iter().take(n).any(|l| l.trim() == wanted);
    assert!(within(60, "cargo run --release -p build-fmu"), "the build command is not in the README's first 60 lines");
    assert!(within(60, "bash scripts/test.sh"), "the test command is not in the README's first 60 lines");
    assert!(
        lines.iter().take(60).any(|l| l.contains("fresh clone")),
        "the README's first 60 lines do not say the commands work from a fresh clone"
    );
    assert!(lines.iter().take(120).any(|l| l.trim() == "```python"), "no fmpy example in the README's first 120 lines");
    let mut fenced = false;
    for (n, line) in lines.iter().enumerate() {
        fenced ^= line.trim_start().starts_with("```");
        let prose = !fenced && !line.trim_start().starts_with('|') && !line.trim_start().starts_with("```");
        assert!(!prose || line.chars().count() <= 112, "README.md:{}: {} characters of prose (wrap at ~110)", n + 1, line.chars().count());
    }
}

#[test]
fn ci_runs_exactly_the_test_command() {
    let script = read(&root().join(".ci/run"));
    let commands: Vec<&str> = script
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#') && !l.starts_with("set ") && !l.starts_with("cd "))
        .collect();
    assert_eq!(commands, ["exec bash scripts/test.sh"], ".ci/run must run the README's test command and nothing else");
}

#[test]
fn github_anchors_follow_githubs_rules() {
    // Punctuation goes, spaces become hyphens: an em dash between spaces
    // leaves two.
    assert_eq!(slug("FMI 3.0"), "fmi-30");
    assert_eq!(slug("Set-up on a fresh clone"), "set-up-on-a-fresh-clone");
    assert_eq!(slug("4. The absorber's inertia and preload"), "4-the-absorbers-inertia-and-preload");
    assert_eq!(slug("`fmi3DoStep` and **more**"), "fmi3dostep-and-more");
    assert_eq!(slug("See [the guide](docs/README.md) — now"), "see-the-guide--now");
    assert_eq!(anchors("# A\n## A\n```\n# not a heading\n```\n### A\n"), ["a", "a-1", "a-2"]);
    // A link into a heading that is not there is reported.
    let file = root().join("README.md");
    assert!(broken(&file, "docs/fmi.md#fmi-30").is_none());
    assert!(broken(&file, "docs/fmi.md#no-such-heading").is_some());
    assert!(broken(&file, "docs/no-such-page.md").is_some());
    assert!(broken(&file, "https://ssp-standard.org").is_none());
}
