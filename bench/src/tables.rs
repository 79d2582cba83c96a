//! The speed tables of the README and of docs/speed.md, written from
//! bench/budgets.json between their markers (`budget --record` rewrites
//! them; a test checks they are the file's), and docs/speed.md's table of
//! the integration error in the same scenarios (`integration --write`).

use std::path::Path;

use crate::budget::{Budgets, Row, H, SCENARIOS};

/// The line before a generated speed table.
const BEGIN: &str = "<!-- speed table: written from bench/budgets.json by `bash scripts/budgets.sh --record` -->";
/// The line before the integration-error table.
pub const BEGIN_ERRORS: &str = "<!-- integration-error table: written by `cargo run --release -p ehsa-bench -- integration --write` -->";
/// The line after a generated table.
const END: &str = "<!-- end of generated table -->";

/// 12345.6 as "12 346": whole instructions, thousands apart.
fn count(x: f64) -> String {
    let digits = format!("{:.0}", x);
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

fn find<'a>(b: &'a Budgets, fmu: &str, fmi: u8, scenario: &str, h: f64) -> Option<&'a Row> {
    b.rows.iter().find(|r| r.fmu == fmu && r.fmi == fmi && r.scenario == scenario && r.h == h)
}

/// Cost per simulated second at 10 ms over that at 1 ms, the largest of
/// every scenario and FMI version of `fmu`.
fn worst_ratio(b: &Budgets, fmu: &str) -> f64 {
    let ratios = b.rows.iter().filter(|r| r.fmu == fmu && r.h == H[1]).filter_map(|slow| {
        let fast = find(b, fmu, slow.fmi, &slow.scenario, H[0])?;
        Some(slow.instructions as f64 / fast.instructions as f64)
    });
    ratios.fold(0.0, f64::max)
}

/// The README's table: instructions per step at 1 ms, FMI 2.0 / 3.0, per scenario.
pub fn readme(b: &Budgets) -> String {
    let mut t = String::from("| FMU | goal at 1 ms |");
    for s in SCENARIOS {
        t += &format!(" {} |", s.name);
    }
    t += " 10 ms per simulated second, against 1 ms (worst case) |\n|---|---|";
    t += &"---|".repeat(SCENARIOS.len() + 1);
    for (fmu, goal) in &b.goals {
        t += &format!("\n| `{fmu}` | {} |", count(*goal));
        for s in SCENARIOS {
            let cell = |fmi| find(b, fmu, fmi, s.name, H[0]).map_or("–".into(), |r| count(r.per_step()));
            let above = if b.above_goal.contains_key(&(fmu.clone(), s.name.to_string())) { " (above the goal)" } else { "" };
            t += &format!(" {} / {}{above} |", cell(2), cell(3));
        }
        t += &format!(" {:.2} |", worst_ratio(b, fmu));
    }
    t + "\n"
}

/// docs/speed.md's table: every row of the file.
pub fn speed_md(b: &Budgets) -> String {
    let mut t = String::from(
        "| FMU | scenario | FMI | h = 1 ms | h = 10 ms | 10 ms per simulated second / 1 ms | goal at 1 ms |\n|---|---|---|---|---|---|---|",
    );
    for fmu in b.goals.keys() {
        for s in SCENARIOS {
            for fmi in [2, 3] {
                let (Some(fast), Some(slow)) = (find(b, fmu, fmi, s.name, H[0]), find(b, fmu, fmi, s.name, H[1])) else { continue };
                t += &format!(
                    "\n| `{fmu}` | {} | {fmi}.0 | {} | {} | {:.2} | {} |",
                    s.name,
                    count(fast.per_step()),
                    count(slow.per_step()),
                    slow.instructions as f64 / fast.instructions as f64,
                    count(b.goals[fmu])
                );
            }
        }
    }
    t + "\n"
}

/// `text` with the table between `begin` and the end marker after it
/// replaced by `table`, or None without both markers.
pub fn splice(text: &str, begin: &str, table: &str) -> Option<String> {
    let start = text.find(begin)? + begin.len();
    let end = start + text[start..].find(END)?;
    Some(format!("{}\n{table}{}", &text[..start], &text[end..]))
}

/// The generated tables with the file they go in, relative to the workspace.
pub fn all(b: &Budgets) -> [(&'static str, String); 2] {
    [("README.md", readme(b)), ("docs/speed.md", speed_md(b))]
}

/// Write every speed table into its file.
pub fn write(b: &Budgets, root: &Path) -> Result<(), String> {
    for (file, table) in all(b) {
        write_one(&root.join(file), BEGIN, &table)?;
    }
    Ok(())
}

/// Put `table` between `begin` and the end marker in the file at `path`.
pub fn write_one(path: &Path, begin: &str, table: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let new = splice(&text, begin, table).ok_or_else(|| format!("{}: no markers {begin}", path.display()))?;
    std::fs::write(path, new).map_err(|e| format!("{}: {e}", path.display()))
}

/// `ehsa-bench integration [--write]`: the integration-error table, printed
/// or written into docs/speed.md.
pub fn integration(args: &[String]) -> Result<(), String> {
    let table = crate::accuracy::scenario_table()?;
    if args.iter().any(|a| a == "--write") {
        write_one(&crate::workspace_root().join("docs/speed.md"), BEGIN_ERRORS, &table)
    } else {
        print!("{table}");
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::budget_file;
    use crate::workspace_root;

    #[test]
    fn counts_are_grouped_by_thousands() {
        assert_eq!(
            (count(809.4), count(12058.2), count(151741.0), count(1000.0)),
            ("809".into(), "12 058".into(), "151 741".into(), "1 000".into())
        );
    }

    #[test]
    fn a_table_replaces_only_what_is_between_the_markers() {
        let text = format!("a\n{BEGIN}\nold\n{END}\nb\n");
        assert_eq!(splice(&text, BEGIN, "new\n").unwrap(), format!("a\n{BEGIN}\nnew\n{END}\nb\n"));
        assert!(splice("no markers", BEGIN, "x").is_none());
    }

    /// The README's and docs/speed.md's tables are the budget file's.
    #[test]
    fn the_speed_tables_are_written_from_the_budget_file() {
        let b = Budgets::read(&budget_file()).unwrap();
        for (file, table) in all(&b) {
            let text = std::fs::read_to_string(workspace_root().join(file)).unwrap();
            assert_eq!(splice(&text, BEGIN, &table).as_deref(), Some(text.as_str()), "{file}: run `bash scripts/budgets.sh --record`");
        }
    }

    /// In every budget scenario at 1 ms, every absorber's integration error
    /// (F against the same model in reference mode, rtol 1e-10, on the same
    /// held inputs) is at most 1e-3 relative RMS, and docs/speed.md shows
    /// the figures.
    #[test]
    fn the_integration_error_of_every_scenario_is_below_1e_3_and_documented() {
        let table = crate::accuracy::scenario_table().unwrap();
        for cell in table.lines().skip(2).flat_map(|l| l.split('|').skip(2)).map(str::trim).filter(|c| !c.is_empty()) {
            let e: f64 = cell.trim_end_matches(" (exact)").parse().unwrap();
            assert!(e <= 1e-3, "{table}");
        }
        let text = std::fs::read_to_string(workspace_root().join("docs/speed.md")).unwrap();
        let start = text.find(BEGIN_ERRORS).expect("docs/speed.md has the table's markers") + BEGIN_ERRORS.len() + 1;
        let documented = &text[start..start + text[start..].find(END).expect("its end marker")];
        assert_eq!(documented, table, "run `cargo run --release -p ehsa-bench -- integration --write`");
    }
}
