//! The README.md files of the cross-check layout: one per model folder
//! (the model, the experiment, how the reference was made, the tolerance)
//! and one on the layout as a whole.

use std::path::Path;

use ehsa::registry::ModelEntry;

use super::Variant;

const RULES: &str = "FMI Cross-Check Rules, version 4.1 (`FMI-CROSS-CHECK-RULES.md` of https://github.com/modelica/fmi-cross-check)";

fn kind_name(kind: &str) -> &'static str {
    match kind {
        "me" => "Model Exchange",
        _ => "Co-Simulation",
    }
}

/// The default of `CROSS_CHECK_TOL` in `scripts/cross-check.sh` (the
/// tolerance of its check when not asked for bit-identity).
pub fn script_tolerance(root: &Path) -> Result<String, String> {
    let script =
        std::fs::read_to_string(root.join("scripts/cross-check.sh")).map_err(|e| format!("cannot read scripts/cross-check.sh: {e}"))?;
    let default = script.split("CROSS_CHECK_TOL:-").nth(1).and_then(|s| s.split('}').next());
    default.map(String::from).ok_or_else(|| "scripts/cross-check.sh sets no default CROSS_CHECK_TOL".into())
}

/// What a model folder's README is written from.
pub struct Model<'a> {
    pub entry: &'a ModelEntry,
    pub variant: &'a Variant,
    /// The binary of `variant.platform` in the archive (`binaries/linux64/<id>.so`).
    pub member: &'a str,
    pub generation_tool: &'a str,
    pub opt: &'a str,
    pub in_header: Option<&'a str>,
    pub ref_header: &'a str,
    pub tolerance: &'a str,
}

pub fn model(m: &Model) -> String {
    let id = m.entry.identifier;
    let inputs = m.in_header.map_or_else(
        || "The FMU has no inputs.".to_string(),
        |h| {
            format!(
                "Inputs: `{id}_in.csv`, columns `{h}`, one row per communication point t_k = StartTime + k·StepSize; \
                 the row of t_k is set before the step from t_k and held over it (no input derivatives)."
            )
        },
    );
    format!(
        "# {id}\n\n{desc}.\n\n\
         | | |\n|---|---|\n\
         | FMI version, type | {fmi}, {kind} |\n\
         | Platform | {platform} (`{member}` in `{id}.fmu`) |\n\
         | Exporting tool | {tool} (the FMU's `generationTool`) |\n\
         | Documentation | `documentation/index.html` in `{id}.fmu`: the physics, and every variable with its unit, start value and source |\n\n\
         ## Experiment\n\n`{id}_ref.opt`:\n\n{opt}\n\
         Parameters at their start values. {inputs} \
         Reference: `{id}_ref.csv`, columns `{ref}`, at StartTime and after each step.\n\n\
         How the input signal is built, why its amplitude, and what the run exercises: `cross-check/ReadMe.md` in \
         the project's repository, which holds these reference files.\n\n\
         ## How the reference was made\n\n\
         By a linux64 binary of this model under the repository's plain C host `tests/c/crosscheck.c` \
         (`bash scripts/cross-check.sh generate`, rerun after a change that moves an output; the test command checks \
         that each build's binaries reproduce the file): `fmi2SetupExperiment` with StartTime, StopTime and RelTol of the \
         `.opt`, the first input row set in initialization mode, then {made}; no status but \
         `fmi2OK` and no message logged with another. Every value is written as `%.17g`, which gives back the same \
         double.\n\n\
         ## Tolerance\n\n\
         The test command reproduces `{id}_ref.csv` bit for bit from the linux64, win64 and aarch64 Linux binaries \
         (`CROSS_CHECK_TOL=0 bash scripts/cross-check.sh check PLATFORM`; without it the check allows \
         max|Δ| ≤ {tol} · max|y| per column). {importer}\n",
        made = made(m.variant.kind),
        importer = importer(m.variant.kind),
        desc = m.entry.description.trim_end_matches('.'),
        fmi = m.variant.fmi,
        kind = kind_name(m.variant.kind),
        platform = m.variant.platform,
        member = m.member,
        tool = m.generation_tool,
        opt = m.opt.lines().map(|l| format!("    {l}\n")).collect::<String>(),
        ref = m.ref_header,
        tol = m.tolerance,
    )
}

/// How the host ran the FMU of the rules' type `kind`.
fn made(kind: &str) -> &'static str {
    match kind {
        "me" => {
            "the event iteration and continuous-time mode, and from each t_k to the next the host's own \
             integration: ROS2 (Verwer et al. 1999, second order, L-stable) in steps of at most StepSize/200, \
             the first after each t_k graded from 2⁻²⁰·StepSize up to resolve the transient the input's jump \
             starts, its Jacobian from `fmi2GetDirectionalDerivative` at each t_k, the event indicators compared \
             after each step (an event is located to within the step); the reference is within 2·10⁻⁵ of max|y| \
             of the same integration with eight times as many steps"
        }
        _ => "`fmi2DoStep(t_k, StepSize)`",
    }
}

/// What another importer can expect against the reference.
fn importer(kind: &str) -> &'static str {
    match kind {
        "me" => {
            "An importer integrates with its own solver: its result differs from the reference by both \
             integrations' errors, and the comparison is the rules' epsilon band."
        }
        _ => {
            "An importer that sets each row at its t_k gets the same bits (FMPy does, \
             `tests/python/test_cross_check.py`); one that interpolates the rows linearly, as the rules ask, may \
             differ in the last digits, since a row's decimal time is not exactly the double t_k. For a result of \
             another importer the comparison is the rules' epsilon band."
        }
    }
}

/// The README.md beside `fmus/`: what is here, what is left out and why.
/// `folders`: every model folder written, relative to the layout's root.
pub fn top(folders: &[String], tool: &str) -> String {
    let list: String = folders.iter().map(|f| format!("- `{f}/`\n")).collect();
    format!(
        "# {tool}: FMUs for the FMI Cross-Check\n\n\
         The FMUs of {tool}, laid out as the {RULES} ask an exporting tool to publish them (sections 9.1.4 and \
         9.1.5): one folder `fmus/<FMI version>/<type>/<platform>/<tool>/<tool version>/<model>/` per FMU, holding \
         `<model>.fmu`, `<model>_in.csv`, `<model>_ref.csv`, `<model>_ref.opt` and a README.md on the model, the \
         experiment, how the reference was made and the tolerance. The CSV files follow the rules' Appendix B (the \
         names in double quotes, exactly as in `modelDescription.xml`, `\"time\"` first). Written by this build:\n\n\
         {list}\n\
         `importers.md`: the importing tools, and their versions, that the test command runs on every FMU, with the \
         test files that run each.\n\n\
         `results/2.0/<type>/linux64/FMPy/<version>/<tool>/<tool version>/<model>/` (sections 9.2.3 and 9.2.4): FMPy's \
         import of each linux64 FMU above, per `_ref.opt` with the `_in.csv` inputs, judged by the rules' comparison \
         with `_ref.csv`; `passed` or `failed`, and FMPy's result as `<model>_out.csv`. FMPy interpolates the input \
         rows linearly in Co-Simulation; in Model Exchange it gets each row held until the next, as the reference \
         holds it, since FMPy sets a continuous input only in its root function and at its steps' ends, not in the \
         right-hand side, and CVode then stops on the stiff generator current. Written by the run itself \
         (`tests/python/test_cross_check.py` in the repository), so a result is there only once that test has run on \
         these FMUs; each build removes the results of the FMUs it replaces.\n\n\
         ## Left out\n\n\
         - The FMI 3.0 archives: the rules' FMI versions are 1.0 and 2.0. `importers.md` lists what imports them.\n\
         - The aarch64 Linux FMI 2.0 archive: the rules' platforms are c-code, darwin64, linux32, linux64, win32 and \
         win64, and its binary sits in `binaries/linux64`, which is the x86_64 archive's folder here.\n\
         - darwin64 (a build with `--macos`): nothing in the test command can load a Mach-O binary, so it has never \
         run.\n\
         - A platform this build did not build (`--host-only` builds linux64 alone).\n"
    )
}
