//! Wall-clock timing of the inner loop (median of several runs), the
//! floors timed the same way, the accuracy table, and bench/results.json.

use std::path::PathBuf;
use std::time::Instant;

use serde_json::{json, Value};

use crate::signal::{self, Input, Load, INPUTS, R_LOAD};
use crate::{accuracy, find_fmus, floor, host, number, option, workspace_root, Stepper, STEPS};

/// Median ns per step over `runs` runs of the whole sequence, after one
/// untimed warm-up run (lazy binding, caches, the initial transient).
fn time_runs(s: &mut dyn Stepper, inputs: &[[f64; 2]], h: f64, runs: usize) -> Result<(f64, Vec<f64>), String> {
    let mut out = [0.0; 2];
    s.steps(inputs, h, &mut out)?;
    let mut samples = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        crate::measured_steps(s, inputs, h, &mut out)?;
        samples.push(start.elapsed().as_nanos() as f64 / inputs.len() as f64);
    }
    let mut sorted = samples.clone();
    sorted.sort_by(f64::total_cmp);
    Ok((sorted[sorted.len() / 2], samples))
}

struct Plan {
    seconds: f64,
    runs: usize,
}

impl Plan {
    fn steps(&self, h: f64) -> usize {
        ((self.seconds / h).round() as usize).max(2000)
    }
}

fn cases<'f>(plan: &Plan, what: &str, make: &mut dyn FnMut() -> Result<Box<dyn Stepper + 'f>, String>) -> Result<Vec<Value>, String> {
    let mut rows = Vec::new();
    for input in INPUTS {
        for h in STEPS {
            let inputs = signal::drive(input, Load::Fixed, h, plan.steps(h));
            // A failing case (fmi2Discard, refused input) is a finding to
            // record, not a reason to lose the other cases.
            let timed = make().and_then(|mut s| time_runs(s.as_mut(), &inputs, h, plan.runs));
            let (ns, samples) = match timed {
                Ok(t) => t,
                Err(e) => {
                    println!("{what:<22} {:<8} h = {:>6.1} ms  FAILED: {e}", input.name(), h * 1e3);
                    rows.push(json!({"input": input.name(), "h": h, "error": e}));
                    continue;
                }
            };
            println!("{what:<22} {:<8} h = {:>6.1} ms  {ns:>10.1} ns/step  {:>12.0} steps/s", input.name(), h * 1e3, 1e9 / ns);
            rows.push(json!({"input": input.name(), "h": h, "steps": inputs.len(), "ns_per_step": ns,
                             "steps_per_s": 1e9 / ns, "ns_per_step_runs": samples}));
        }
    }
    Ok(rows)
}

pub fn run(args: &[String]) -> Result<(), String> {
    let plan = Plan { seconds: number(args, "--seconds", 2.0)?, runs: number(args, "--runs", 5)? };
    let dist = crate::dist(args);
    let out = option(args, "--out").map_or_else(|| workspace_root().join("bench/results.json"), PathBuf::from);
    let paths = find_fmus(&dist);
    if paths.is_empty() {
        return Err(format!("no .fmu in {}: run `cargo run --release -p build-fmu` first", dist.display()));
    }
    let fmus: Vec<host::Fmu> = paths.iter().map(|p| host::Fmu::load(p)).collect::<Result<_, _>>()?;

    let mut fmu_rows = Vec::new();
    for fmu in &fmus {
        let id = fmu.md.model_identifier.clone();
        let rows = cases(&plan, &id, &mut || Ok(Box::new(fmu.instance()?)))?;
        // Relative to the workspace, so that the results name no machine's folders.
        let path = fmu.path.strip_prefix(workspace_root()).unwrap_or(&fmu.path);
        fmu_rows.push(json!({"identifier": id, "path": path, "generation_tool": fmu.md.generation_tool, "cases": rows}));
    }
    let mut floor_rows = Vec::new();
    for entry in ehsa::registry::MODELS {
        if floor::for_model(entry.identifier).is_none() {
            println!("{:<22} no compute floor: add the type in bench/src/floor.rs", entry.identifier);
            continue;
        }
        let what = format!("{} floor", entry.identifier);
        let rows = cases(&plan, &what, &mut || floor::for_model(entry.identifier).expect("listed"))?;
        floor_rows.push(json!({"identifier": entry.identifier, "cases": rows}));
    }
    let accuracy_rows = accuracy::table(&fmus, number(args, "--accuracy-seconds", 1.0)?)?;

    let results = json!({
        "machine": machine(),
        "command": format!("cargo run --release -p ehsa-bench -- {}", args.join(" ")),
        "r_load_ohm": R_LOAD,
        "runs": plan.runs,
        "seconds_per_run": plan.seconds,
        "fmus": fmu_rows,
        "floors": floor_rows,
        "accuracy_reference": {"rtol": accuracy::RTOL_REF, "h_fine_s": accuracy::H_FINE, "settle_s": accuracy::SETTLE},
        "accuracy": accuracy_rows,
    });
    let text = serde_json::to_string_pretty(&results).expect("json");
    std::fs::write(&out, text + "\n").map_err(|e| format!("{}: {e}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(())
}

fn machine() -> Value {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let cpu = cpuinfo.lines().find_map(|l| l.strip_prefix("model name").map(|r| r.trim_start_matches([' ', '\t', ':']).to_string()));
    json!({"cpu": cpu, "nproc": std::thread::available_parallelism().map_or(0, |n| n.get()), "os": std::env::consts::OS})
}

/// Unused input kinds would be a silent gap in the table.
const _: () = assert!(INPUTS.len() == 2 && matches!(INPUTS[0], Input::Sine));
