//! Instruction budgets: every absorber FMU × FMI 2.0 and 3.0 × the load
//! scenarios × h = 1 and 10 ms, counted under callgrind in one process per
//! FMI version, checked against `bench/budgets.json` (a regression of more
//! than its `tolerance` over a recorded figure fails, and so does a figure
//! above its model's goal), and the speed tables of the README and
//! docs/speed.md written from that file. docs/speed.md, "Budgets".

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{json, Value};

use crate::host::Fmu;
use crate::host3::Fmu3;
use crate::signal::{self, Input, Load};
use crate::{find_fmus, measured_steps, workspace_root, Stepper};

/// How a master drives the absorber in one case.
pub struct Scenario {
    pub name: &'static str,
    input: Input,
    load: Load,
    /// R_load_compression [Ω] (the diode circuit on), or 0: off.
    r_compression: f64,
}

impl Scenario {
    /// [v, R_load] at each of `n` steps of `h` [s].
    pub fn inputs(&self, h: f64, n: usize) -> Vec<[f64; 2]> {
        signal::drive(self.input, self.load, h, n)
    }

    /// The parameters the scenario sets before initialisation.
    pub fn parameters(&self) -> [(&'static str, f64); 1] {
        [("R_load_compression", self.r_compression)]
    }
}

/// Load for negative generator current in the diode scenarios [Ω].
const DIODE_R: f64 = 5.0;

pub const SCENARIOS: &[Scenario] = &[
    Scenario { name: "road", input: Input::Iso8608, load: Load::Fixed, r_compression: 0.0 },
    Scenario { name: "rough", input: Input::Rough, load: Load::Fixed, r_compression: 0.0 },
    Scenario { name: "commanded", input: Input::Rough, load: Load::Commanded, r_compression: 0.0 },
    Scenario { name: "diode", input: Input::Rough, load: Load::Fixed, r_compression: DIODE_R },
    Scenario { name: "diode commanded", input: Input::Rough, load: Load::Commanded, r_compression: DIODE_R },
];

/// Communication steps of the budgets [s].
pub const H: [f64; 2] = [1e-3, 1e-2];
/// Simulated time of each case, after the warm-up [s]: every h covers the
/// same stretch of input, so the figures compare per simulated second.
const SECONDS: f64 = 2.0;
/// Simulated time stepped before the count starts [s].
const WARM_UP: f64 = 0.1;

/// One counted case.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub fmu: String,
    pub fmi: u8,
    pub scenario: String,
    pub h: f64,
    pub steps: u64,
    pub instructions: u64,
}

impl Row {
    pub fn per_step(&self) -> f64 {
        self.instructions as f64 / self.steps as f64
    }

    fn key(&self) -> (String, u8, String, u64) {
        (self.fmu.clone(), self.fmi, self.scenario.clone(), self.h.to_bits())
    }

    fn to_json(&self) -> Value {
        json!({"fmu": self.fmu, "fmi": self.fmi, "scenario": self.scenario, "h": self.h, "steps": self.steps,
               "instructions": self.instructions, "instructions_per_step": (self.per_step() * 10.0).round() / 10.0})
    }

    fn from_json(v: &Value) -> Option<Row> {
        Some(Row {
            fmu: v["fmu"].as_str()?.into(),
            fmi: v["fmi"].as_u64()? as u8,
            scenario: v["scenario"].as_str()?.into(),
            h: v["h"].as_f64()?,
            steps: v["steps"].as_u64()?,
            instructions: v["instructions"].as_u64()?,
        })
    }
}

/// The absorber FMUs of `dist` (FMI 2.0) or `dist/fmi3`: those with the
/// inputs v and R_load.
fn absorbers(dist: &Path, fmi: u8) -> Vec<PathBuf> {
    let dir = if fmi == 2 { dist.to_path_buf() } else { dist.join("fmi3") };
    let is_absorber =
        |p: &PathBuf| p.file_stem().and_then(|s| s.to_str()).is_some_and(|s| ehsa::registry::MODELS.iter().any(|m| m.identifier == s));
    find_fmus(&dir).into_iter().filter(|p| p.parent() == Some(dir.as_path()) && is_absorber(p)).collect()
}

/// `ehsa-bench cases --fmi 2|3 [--dist DIR]`: every case of that FMI
/// version, one `measured_steps` call each, in the order printed.
pub fn run_cases(args: &[String]) -> Result<(), String> {
    let fmi: u8 = crate::number(args, "--fmi", 2)?;
    let dist = crate::dist(args);
    for path in absorbers(&dist, fmi) {
        let id = path.file_stem().and_then(|s| s.to_str()).unwrap_or("?");
        match fmi {
            2 => {
                let fmu = Fmu::load(&path)?;
                fmu_cases(id, fmi, &|p| Ok(Box::new(fmu.instance_with(p)?)))?;
            }
            3 => {
                let fmu = Fmu3::load(&path)?;
                fmu_cases(id, fmi, &|p| Ok(Box::new(fmu.instance_with(p)?)))?;
            }
            _ => return Err("--fmi: 2 or 3".into()),
        }
    }
    Ok(())
}

/// A new instance with the given parameters (name, value) set.
type Make<'a> = dyn Fn(&[(&str, f64)]) -> Result<Box<dyn Stepper + 'a>, String> + 'a;

/// Every scenario and step of one FMU, each on a new instance.
fn fmu_cases(id: &str, fmi: u8, make: &Make<'_>) -> Result<(), String> {
    for scenario in SCENARIOS {
        for h in H {
            let (warm_up, n) = ((WARM_UP / h).round() as usize, (SECONDS / h).round() as usize);
            let inputs = scenario.inputs(h, warm_up + n);
            let mut s = make(&scenario.parameters())?;
            let mut out = [0.0; 2];
            s.steps(&inputs[..warm_up], h, &mut out)?;
            measured_steps(s.as_mut(), &inputs[warm_up..], h, &mut out)?;
            println!("case\t{id}\t{fmi}\t{}\t{h}\t{n}", scenario.name);
        }
    }
    Ok(())
}

/// Count every case of FMI version `fmi` under callgrind: the cases
/// `run_cases` prints, each with the instructions of its own dump.
fn count(dist: &Path, fmi: u8, scratch: &Path) -> std::io::Result<std::process::Child> {
    let exe = std::env::current_exe()?;
    Command::new("valgrind")
        .args(["--tool=callgrind", "--toggle-collect=ehsa_bench::measured_steps", "--dump-after=ehsa_bench::measured_steps"])
        .arg(format!("--callgrind-out-file={}", scratch.join(format!("cg{fmi}")).display()))
        .arg("--log-file=".to_string() + &scratch.join(format!("valgrind{fmi}.log")).display().to_string())
        .arg(exe)
        .args(["cases", "--fmi", &fmi.to_string(), "--dist"])
        .arg(dist)
        .stdout(std::process::Stdio::piped())
        .spawn()
}

/// The rows of one `cases` run: its printed cases, in order, each with the
/// `totals:` of the dump that followed it (`cg<fmi>.1`, `.2`, …).
fn rows_of(printed: &str, scratch: &Path, fmi: u8) -> Result<Vec<Row>, String> {
    let mut rows = Vec::new();
    for (k, line) in printed.lines().filter(|l| l.starts_with("case\t")).enumerate() {
        let f: Vec<&str> = line.split('\t').collect();
        let dump = scratch.join(format!("cg{fmi}.{}", k + 1));
        let text = std::fs::read_to_string(&dump).map_err(|e| format!("{}: {e}", dump.display()))?;
        let instructions = text
            .lines()
            .find_map(|l| l.strip_prefix("totals:").or_else(|| l.strip_prefix("summary:")))
            .and_then(|t| t.split_whitespace().next()?.parse().ok())
            .ok_or_else(|| format!("{}: no totals", dump.display()))?;
        let parse = |s: &str| s.parse::<f64>().map_err(|e| format!("{line}: {e}"));
        rows.push(Row { fmu: f[1].into(), fmi, scenario: f[3].into(), h: parse(f[4])?, steps: parse(f[5])? as u64, instructions });
    }
    Ok(rows)
}

/// Every case of both FMI versions, counted beside one another.
fn measure(dist: &Path) -> Result<Vec<Row>, String> {
    let scratch = std::env::temp_dir().join(format!("ehsa-budget-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let result = (|| {
        let children: Vec<_> = [2u8, 3]
            .iter()
            .map(|&fmi| count(dist, fmi, &scratch).map(|c| (fmi, c)))
            .collect::<Result<_, _>>()
            .map_err(|e| format!("valgrind: {e}"))?;
        let mut rows = Vec::new();
        for (fmi, child) in children {
            let out = child.wait_with_output().map_err(|e| e.to_string())?;
            if !out.status.success() {
                let log = std::fs::read_to_string(scratch.join(format!("valgrind{fmi}.log"))).unwrap_or_default();
                return Err(format!("the FMI {fmi}.0 cases under callgrind failed ({}):\n{log}", out.status));
            }
            rows.extend(rows_of(&String::from_utf8_lossy(&out.stdout), &scratch, fmi)?);
        }
        Ok(rows)
    })();
    let _ = std::fs::remove_dir_all(&scratch);
    result
}

/// The budget file: tolerance, goals per FMU at 1 ms, the cases known to
/// be above their goal (FMU and scenario, with the reason), recorded rows.
pub struct Budgets {
    pub tolerance: f64,
    pub goals: BTreeMap<String, f64>,
    pub above_goal: BTreeMap<(String, String), String>,
    pub rows: Vec<Row>,
}

pub fn budget_file() -> PathBuf {
    workspace_root().join("bench/budgets.json")
}

impl Budgets {
    pub fn read(path: &Path) -> Result<Budgets, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let goals = v["goals"]
            .as_object()
            .ok_or("no goals")?
            .iter()
            .map(|(k, g)| Some((k.clone(), g.as_f64()?)))
            .collect::<Option<_>>()
            .ok_or("a goal that is no number")?;
        let rows = v["rows"].as_array().ok_or("no rows")?.iter().map(Row::from_json).collect::<Option<_>>().ok_or("a malformed row")?;
        let open =
            |o: &Value| Some(((o["fmu"].as_str()?.to_string(), o["scenario"].as_str()?.to_string()), o["why"].as_str()?.to_string()));
        let above_goal = match v.get("above_goal") {
            Some(list) => list
                .as_array()
                .ok_or("above_goal: no list")?
                .iter()
                .map(open)
                .collect::<Option<_>>()
                .ok_or("above_goal: a malformed entry")?,
            None => BTreeMap::new(),
        };
        Ok(Budgets { tolerance: v["tolerance"].as_f64().ok_or("no tolerance")?, goals, above_goal, rows })
    }

    fn write(&self, path: &Path, tool: &str) -> Result<(), String> {
        let v = json!({
            "about": "Instructions per step of every absorber FMU under callgrind (`bash scripts/budgets.sh`; docs/speed.md, Budgets). The test command fails on a figure more than `tolerance` above its recorded one, or above its FMU's goal (instructions per step at h = 1 ms; at 10 ms, ten times it: no more per simulated second).",
            "tool": tool,
            "tolerance": self.tolerance,
            "goals": self.goals,
            "above_goal": self.above_goal.iter().map(|((fmu, scenario), why)| json!({"fmu": fmu, "scenario": scenario, "why": why})).collect::<Vec<_>>(),
            "rows": self.rows.iter().map(Row::to_json).collect::<Vec<_>>(),
        });
        std::fs::write(path, serde_json::to_string_pretty(&v).expect("json") + "\n").map_err(|e| format!("{}: {e}", path.display()))
    }

    /// What is wrong with `measured` against these budgets, one line each:
    /// a figure more than `tolerance` above its recorded one, a case that
    /// is not recorded or not measured, a figure above its goal that the
    /// file does not list as such, a listed one that is within it.
    pub fn check(&self, measured: &[Row]) -> Vec<String> {
        let recorded: BTreeMap<_, _> = self.rows.iter().map(|r| (r.key(), r)).collect();
        let mut problems = Vec::new();
        for m in measured {
            let what = format!("{} FMI {}.0 {} h = {} ms", m.fmu, m.fmi, m.scenario, m.h * 1e3);
            match recorded.get(&m.key()) {
                None => problems.push(format!("{what}: {:.0} instructions/step, not in the budget file (record it)", m.per_step())),
                Some(r) if m.per_step() > r.per_step() * (1.0 + self.tolerance) => problems.push(format!(
                    "{what}: {:.0} instructions/step, {:.1} % over the recorded {:.0} (budget {:.0})",
                    m.per_step(),
                    (m.per_step() / r.per_step() - 1.0) * 100.0,
                    r.per_step(),
                    r.per_step() * (1.0 + self.tolerance)
                )),
                Some(_) => {}
            }
            if let Some(goal) = self.goal(&m.fmu, m.h) {
                let listed = self.above_goal.contains_key(&(m.fmu.clone(), m.scenario.clone()));
                if m.per_step() > goal && !listed {
                    problems.push(format!("{what}: {:.0} instructions/step, above the goal {goal:.0}", m.per_step()));
                }
                if listed && m.h == H[0] && m.per_step() <= goal {
                    problems
                        .push(format!("{what}: {:.0} instructions/step, within the goal {goal:.0}: take it off above_goal", m.per_step()));
                }
            }
        }
        let keys: std::collections::BTreeSet<_> = measured.iter().map(Row::key).collect();
        for r in self.rows.iter().filter(|r| !keys.contains(&r.key())) {
            problems.push(format!("{} FMI {}.0 {} h = {} ms: recorded but not measured", r.fmu, r.fmi, r.scenario, r.h * 1e3));
        }
        problems
    }

    /// The goal of `fmu` at step `h`: its 1 ms goal per millisecond of step.
    pub fn goal(&self, fmu: &str, h: f64) -> Option<f64> {
        self.goals.get(fmu).map(|g| g * h / 1e-3)
    }
}

/// `ehsa-bench budget [--record] [--dist DIR]`: measure every case, then
/// check it against bench/budgets.json or (`--record`) write the figures
/// there, keeping its tolerance and goals.
pub fn run(args: &[String]) -> Result<(), String> {
    let dist = crate::dist(args);
    let measured = measure(&dist)?;
    if measured.is_empty() {
        return Err(format!("no absorber FMU in {}: run `cargo run --release -p build-fmu` first", dist.display()));
    }
    let path = budget_file();
    let mut budgets = Budgets::read(&path)?;
    for m in &measured {
        println!("{:<16} FMI {}.0  {:<16} h = {:>2} ms  {:>10.0} instructions/step", m.fmu, m.fmi, m.scenario, m.h * 1e3, m.per_step());
    }
    if args.iter().any(|a| a == "--record") {
        budgets.rows = measured;
        let tool = String::from_utf8_lossy(&Command::new("valgrind").arg("--version").output().map_err(|e| e.to_string())?.stdout)
            .trim()
            .to_string();
        budgets.write(&path, &tool)?;
        crate::tables::write(&budgets, &workspace_root())?;
        println!("recorded {} cases in {} and its tables in README.md and docs/speed.md", budgets.rows.len(), path.display());
        return Ok(());
    }
    let problems = budgets.check(&measured);
    if problems.is_empty() {
        println!("{} cases within {:.0} % of bench/budgets.json and within their goals", measured.len(), budgets.tolerance * 100.0);
        Ok(())
    } else {
        Err(format!("instruction budgets:\n  {}", problems.join("\n  ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(fmu: &str, scenario: &str, h: f64, per_step: u64) -> Row {
        let steps = (2.0 / h).round() as u64;
        Row { fmu: fmu.into(), fmi: 2, scenario: scenario.into(), h, steps, instructions: per_step * steps }
    }

    fn budgets() -> Budgets {
        let goals = [("CableEHSA".to_string(), 3000.0)].into();
        Budgets {
            tolerance: 0.05,
            goals,
            above_goal: BTreeMap::new(),
            rows: vec![row("CableEHSA", "road", 1e-3, 1000), row("CableEHSA", "road", 1e-2, 1000)],
        }
    }

    #[test]
    fn a_figure_within_five_percent_passes_and_one_above_fails_with_both_figures() {
        let b = budgets();
        assert!(b.check(&[row("CableEHSA", "road", 1e-3, 1049), row("CableEHSA", "road", 1e-2, 900)]).is_empty());
        let problems = b.check(&[row("CableEHSA", "road", 1e-3, 1051), row("CableEHSA", "road", 1e-2, 1000)]);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(
            problems[0].contains("1051") && problems[0].contains("recorded 1000") && problems[0].contains("budget 1050"),
            "{}",
            problems[0]
        );
    }

    #[test]
    fn a_figure_above_its_goal_fails_and_the_goal_scales_with_the_step() {
        let mut b = budgets();
        b.rows[0].instructions = 4000 * 2000;
        let problems = b.check(&[row("CableEHSA", "road", 1e-3, 3100), row("CableEHSA", "road", 1e-2, 1000)]);
        assert!(problems.len() == 1 && problems[0].contains("above the goal 3000"), "{problems:?}");
        assert_eq!(b.goal("CableEHSA", 1e-2), Some(30000.0));
    }

    /// A case the file lists as above its goal passes above it (the 5 %
    /// still holds), and fails once within it, so that the list stays true.
    #[test]
    fn a_case_listed_above_its_goal_passes_above_it_and_fails_within_it() {
        let mut b = budgets();
        b.above_goal.insert(("CableEHSA".into(), "road".into()), "a reason".into());
        (b.rows[0].instructions, b.rows[1].instructions) = (4000 * 2000, 4000 * 200);
        assert!(b.check(&[row("CableEHSA", "road", 1e-3, 4100), row("CableEHSA", "road", 1e-2, 4000)]).is_empty());
        let regression = b.check(&[row("CableEHSA", "road", 1e-3, 4300), row("CableEHSA", "road", 1e-2, 4000)]);
        assert!(regression.len() == 1 && regression[0].contains("over the recorded"), "{regression:?}");
        let within = b.check(&[row("CableEHSA", "road", 1e-3, 2900), row("CableEHSA", "road", 1e-2, 4000)]);
        assert!(within.len() == 1 && within[0].contains("take it off above_goal"), "{within:?}");
    }

    #[test]
    fn an_unrecorded_or_unmeasured_case_fails() {
        let problems = budgets().check(&[row("CableEHSA", "road", 1e-3, 1000), row("CableEHSA", "rough", 1e-3, 1000)]);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].contains("not in the budget file") && problems[1].contains("recorded but not measured"));
    }

    /// The file in the repository parses, has a goal for every absorber and
    /// a row for every absorber × FMI version × scenario × step.
    #[test]
    fn the_budget_file_covers_every_case() {
        let b = Budgets::read(&budget_file()).unwrap();
        for m in ehsa::registry::MODELS {
            assert!(b.goals.contains_key(m.identifier), "no goal for {}", m.identifier);
            for fmi in [2, 3] {
                for s in SCENARIOS {
                    for h in H {
                        let found = b.rows.iter().any(|r| r.fmu == m.identifier && r.fmi == fmi && r.scenario == s.name && r.h == h);
                        assert!(found, "{} FMI {fmi} {} h = {h}: no row", m.identifier, s.name);
                    }
                }
            }
        }
    }
}
