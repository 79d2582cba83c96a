//! `cargo run --release -p ehsa-bench [-- OPTIONS]`: the per-step cost of
//! every FMU in dist/ (and the PythonFMU peer in dist/peer/) driven like a
//! host drives it, the compute floor of every model, and the force error vs
//! the communication step (integration and co-simulation errors apart).
//! Writes bench/results.json. See docs/speed.md.
// Host-side code: std's math is fine here (clippy.toml's rule is for the FMU
// code in src/, which must give the same bits on every platform).
#![allow(clippy::disallowed_methods)]

mod accuracy;
mod budget;
mod floor;
mod host;
mod host3;
mod md;
mod signal;
mod tables;
mod timing;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use signal::{Input, Load};

/// Anything that runs the inner loop over a sequence of inputs.
pub trait Stepper {
    /// One step of `h` [s] per [v [m/s], R_load [Ω]] of `inputs`; `out`
    /// gets (F, P_elec) after each step.
    fn steps(&mut self, inputs: &[[f64; 2]], h: f64, out: &mut [f64; 2]) -> Result<(), String>;
}
/// Communication steps of the benchmark [s].
pub const STEPS: [f64; 3] = [1e-4, 1e-3, 1e-2];
/// An FMU that is a peer's twin of one of ours: (peer, ours). The accuracy
/// reference of a peer is our twin at 1 µs (same physics, 40× cheaper).
pub const PEERS: &[(&str, &str)] = &[("RackPinionPythonFMU", "RackPinionEHSA")];

const HELP: &str = "\
ehsa-bench: cost per step of the EHSA FMUs as a host sees it

USAGE:
    cargo run --release -p ehsa-bench [-- [--dist DIR] [--seconds T] [--runs N] [--accuracy-seconds A] [--out FILE]]
        time SetReal(v, R_load) + DoStep(h) + GetReal(F, P_elec) for every .fmu in DIR
        (default dist/) and DIR/peer/, h = 0.1, 1, 10 ms, sine and ISO 8608 inputs, T
        simulated seconds per run (default 2, at least 2000 steps), median of N runs
        (default 5); the compute floor of every model; force error vs h over A
        simulated seconds (default 1): integration error (vs reference mode, same h),
        co-simulation error (reference mode vs reference mode at 1 us), FMU vs itself
        at 1 us. Writes FILE (default bench/results.json).
    ehsa-bench steps --fmu PATH --h H --n N [--input sine|iso8608|rough] [--load fixed|commanded] [--r-compression R]
    ehsa-bench floor --model ID --h H --n N [--input sine|iso8608|rough] [--load fixed|commanded] [--r-compression R]
        N steps of the inner loop (FMU) or of the model's own step (floor) inside
        `measured_steps`, after 0.1 s of warm-up steps: for scripts/callgrind.sh.
        R_load held at 30 Ohm or commanded, 30 + 20 sin(2 pi 3 Hz t); R_load_compression
        R (default 0: the diode circuit off).
    ehsa-bench rhs --fmu PATH --n N [--input sine|iso8608]
        N Model Exchange right-hand sides (SetReal of the drive, SetTime,
        SetContinuousStates, GetDerivatives) inside `measured_rhs`, at the states
        after each 0.1 ms Co-Simulation step of the same input (the path an
        integrator follows), after 0.1 s of warm-up: for scripts/callgrind.sh.
    ehsa-bench budget [--record] [--dist DIR]
        instructions per step of every absorber FMU in DIR (FMI 2.0) and DIR/fmi3
        under callgrind, scenarios road, rough, commanded, diode and diode commanded
        at h = 1 and 10 ms, checked against bench/budgets.json (fails on a figure
        more than its tolerance over the recorded one or above its goal), or written
        there with --record; run by scripts/budgets.sh
    ehsa-bench integration [--write]
        the integration error of every absorber in every budget scenario at h = 1 ms
        (F against reference mode, rtol 1e-10, same held inputs, 1 s), printed or
        written into docs/speed.md
    ehsa-bench cases --fmi 2|3 [--dist DIR]
        the budget's cases of one FMI version, one `measured_steps` each, as
        `budget` runs them under callgrind
    ehsa-bench list
        the FMUs found and the models with a floor, one per line";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("-h" | "--help") => {
            println!("{HELP}");
            Ok(())
        }
        Some("steps") => fixed_steps(&args[1..], false),
        Some("floor") => fixed_steps(&args[1..], true),
        Some("rhs") => right_hand_sides(&args[1..]),
        Some("cases") => budget::run_cases(&args[1..]),
        Some("budget") => budget::run(&args[1..]),
        Some("integration") => tables::integration(&args[1..]),
        Some("list") => list(&args[1..]),
        _ => timing::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ehsa-bench: {e}\n\n{HELP}");
            ExitCode::FAILURE
        }
    }
}

/// The value after `--name`, if given.
pub fn option<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(String::as_str)
}

pub fn number<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> Result<T, String> {
    option(args, name).map_or(Ok(default), |s| s.parse().map_err(|_| format!("{name}: not a number: {s}")))
}

pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("bench sits in the workspace").to_path_buf()
}

/// Every .fmu in `dist` and `dist/peer`, ours first, sorted by name.
pub fn find_fmus(dist: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for dir in [dist.to_path_buf(), dist.join("peer")] {
        let mut here: Vec<PathBuf> = std::fs::read_dir(&dir)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "fmu"))
            .collect();
        here.sort();
        found.extend(here);
    }
    found
}

/// The folder of `--dist`, or the workspace's dist/.
pub fn dist(args: &[String]) -> PathBuf {
    option(args, "--dist").map_or_else(|| workspace_root().join("dist"), PathBuf::from)
}

fn list(args: &[String]) -> Result<(), String> {
    for path in find_fmus(&dist(args)) {
        println!("fmu {}", path.display());
    }
    for entry in ehsa::registry::MODELS {
        if floor::for_model(entry.identifier).is_some() {
            println!("floor {}", entry.identifier);
        }
    }
    Ok(())
}

/// Warm-up outside, then exactly `n` steps inside [`measured_steps`].
fn fixed_steps(args: &[String], floor: bool) -> Result<(), String> {
    let h: f64 = number(args, "--h", 1e-3)?;
    let n: usize = number(args, "--n", 2000)?;
    let input = Input::parse(option(args, "--input").unwrap_or("sine")).ok_or("--input: sine, iso8608 or rough")?;
    let load = match option(args, "--load").unwrap_or("fixed") {
        "fixed" => Load::Fixed,
        "commanded" => Load::Commanded,
        other => return Err(format!("--load: fixed or commanded, not {other}")),
    };
    let parameters = [("R_load_compression", number(args, "--r-compression", 0.0)?)];
    // The same simulated warm-up at every h, so that runs of n·h seconds
    // at different h measure the same stretch of input.
    let warm_up = ((WARM_UP_SECONDS / h).round() as usize).max(1);
    let inputs = signal::drive(input, load, h, n + warm_up);
    let mut out = [0.0; 2];
    let run = |s: &mut dyn Stepper, out: &mut [f64; 2]| -> Result<(), String> {
        s.steps(&inputs[..warm_up], h, out)?;
        measured_steps(s, &inputs[warm_up..], h, out)
    };
    if floor {
        let id = option(args, "--model").ok_or("--model ID needed")?;
        let mut s = floor::with_parameters(id, &parameters).ok_or(format!("no model {id} in the registry"))??;
        run(s.as_mut(), &mut out)?;
    } else {
        let fmu = host::Fmu::load(Path::new(option(args, "--fmu").ok_or("--fmu PATH needed")?))?;
        run(&mut fmu.instance_with(&parameters)?, &mut out)?;
    }
    println!("{n} steps, h = {h} s, last F = {} N, P_elec = {} W", out[0], out[1]);
    Ok(())
}

/// Step of the path the right-hand sides are evaluated on [s].
const RHS_PATH_STEP: f64 = 1e-4;

/// The drive of the benchmark inputs (written for a velocity [m/s]) in the
/// unit of the FMU's first input: the quarter car's absorber force takes
/// 0.13 m/s as 2.5 kN (as the tests scale it).
fn drive_scale(name: &str) -> Result<f64, String> {
    match name {
        "v" => Ok(1.0),
        "F_absorber" => Ok(2e4),
        other => Err(format!("no benchmark scale for the input {other}")),
    }
}

/// Warm-up outside, then exactly `n` right-hand sides inside [`measured_rhs`].
fn right_hand_sides(args: &[String]) -> Result<(), String> {
    let n: usize = number(args, "--n", 2000)?;
    let input = Input::parse(option(args, "--input").unwrap_or("sine")).ok_or("--input: sine or iso8608")?;
    let fmu = host::Fmu::load(Path::new(option(args, "--fmu").ok_or("--fmu PATH needed")?))?;
    let (drive, name) = fmu.md.drive.clone().ok_or("the FMU has no Real input")?;
    let warm_up = (WARM_UP_SECONDS / RHS_PATH_STEP).round() as usize;
    let scale = drive_scale(&name)?;
    let u: Vec<f64> = input.samples(RHS_PATH_STEP, n + warm_up).iter().map(|v| scale * v).collect();
    let path = fmu.states_along(drive, &u, RHS_PATH_STEP)?;
    let mut me = fmu.me_instance()?;
    let mut dx = vec![0.0; fmu.md.states.len()];
    for (k, (&uk, x)) in u.iter().zip(&path).enumerate() {
        let t = (k + 1) as f64 * RHS_PATH_STEP;
        if k < warm_up {
            me.rhs(drive, uk, t, x, &mut dx)?;
        } else {
            measured_rhs(&mut me, drive, uk, t, x, &mut dx)?;
        }
    }
    println!("{n} right-hand sides, last derivatives {dx:?}");
    Ok(())
}

/// The right-hand side whose instructions callgrind counts (`--toggle-collect`).
#[inline(never)]
pub fn measured_rhs(me: &mut host::MeInstance, drive: u32, u: f64, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), String> {
    me.rhs(drive, u, t, x, dx)
}

/// Simulated time [s] stepped before `measured_steps` starts.
const WARM_UP_SECONDS: f64 = 0.1;

/// The steps whose instructions callgrind counts (`--toggle-collect`).
#[inline(never)]
pub fn measured_steps(s: &mut dyn Stepper, inputs: &[[f64; 2]], h: f64, out: &mut [f64; 2]) -> Result<(), String> {
    s.steps(inputs, h, out)
}
