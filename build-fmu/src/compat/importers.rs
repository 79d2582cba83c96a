//! `importers.md`: the importing tools the test command (`scripts/test.sh`)
//! runs on every FMU, each tool's version read from the one file that pins
//! it, and beside it the files that run it. Before a row is written, each of
//! its files must exist, name the tool and be run by the test command, so
//! the table cannot name a tool no test runs.

use std::path::Path;

/// Where a tool's version is pinned.
enum Pin {
    /// `package==version` in a pip requirements file.
    Python { file: &'static str, package: &'static str },
    /// The `version` of a package in `Cargo.lock`, a dev-dependency of
    /// the crate whose manifest this is.
    Crate { manifest: &'static str, name: &'static str },
    /// This repository's own code: the workspace version.
    Repository,
}

/// A file that runs a tool, and the text by which it names the tool.
struct Runner {
    file: &'static str,
    names: &'static str,
}

struct Importer {
    tool: &'static str,
    pin: Pin,
    fmi: &'static str,
    platforms: &'static str,
    what: &'static str,
    runners: &'static [Runner],
}

const REQUIREMENTS: &str = "requirements-test.txt";

const IMPORTERS: &[Importer] = &[
    Importer {
        tool: "FMPy",
        pin: Pin::Python { file: REQUIREMENTS, package: "FMPy" },
        fmi: "2.0, 3.0",
        platforms: "linux64",
        what: "`fmpy validate` and `simulate_fmu` on every FMU; every capability flag, the FMU state, derivatives \
               and misuse through `FMU2Slave`/`FMU3Slave`; the rules' cross-check run (`results/`)",
        runners: &[
            Runner { file: "tests/python/test_smoke.py", names: "from fmpy import simulate_fmu" },
            Runner { file: "tests/python/support.py", names: "from fmpy.fmi2 import" },
            Runner { file: "tests/python/test_fmi_features.py", names: "from fmpy import read_model_description" },
            Runner { file: "tests/python/test_misuse.py", names: "from fmpy.fmi2 import FMU2Slave" },
            Runner { file: "tests/python/test_fmi3.py", names: "from fmpy.fmi3 import FMU3Slave" },
            Runner { file: "tests/python/test_cross_check.py", names: "from fmpy import simulate_fmu" },
        ],
    },
    Importer {
        tool: "libcosim (libcosimpy)",
        pin: Pin::Python { file: REQUIREMENTS, package: "libcosimpy" },
        fmi: "2.0",
        platforms: "linux64",
        what: "a co-simulation of every FMU; its outputs equal fmpy's and the `fmi` crate's to 1e-9, and FMI Library \
               logs no warning about the model descriptions",
        runners: &[
            Runner { file: "tests/python/libcosim_run.py", names: "from libcosimpy" },
            Runner { file: "tests/python/test_libcosim.py", names: "libcosim_run.py" },
        ],
    },
    Importer {
        tool: "fmutool (fmu-manipulation-toolbox)",
        pin: Pin::Python { file: REQUIREMENTS, package: "fmu-manipulation-toolbox" },
        fmi: "2.0",
        platforms: "any (it reads the archive)",
        what: "`fmutool -check` (XSD conformity and FMI 2.0 semantic checks) reports nothing",
        runners: &[Runner { file: "tests/python/test_fmutool.py", names: "fmutool" }],
    },
    Importer {
        tool: "Rust `fmi` crate",
        pin: Pin::Crate { manifest: "importers/Cargo.toml", name: "fmi" },
        fmi: "2.0, 3.0",
        platforms: "linux64",
        what: "loads every FMU, steps it (Co-Simulation and Model Exchange), saves and restores its state \
               (FMI 2.0); bit for bit the results of the library run in-process",
        runners: &[Runner { file: "importers/tests/rust_importer.rs", names: "use fmi::fmi2::import::Fmi2Import" }],
    },
    Importer {
        tool: "C hosts (this repository)",
        pin: Pin::Repository,
        fmi: "2.0, 3.0",
        platforms: "linux64 (also under valgrind memcheck); win64 under Wine, aarch64 Linux under QEMU",
        what: "a full FMI cycle of every FMU through the plain C API, no status but OK",
        runners: &[
            Runner { file: "tests/c/cycle.c", names: "fmi.do_step(" },
            Runner { file: "tests/c/cycle3.c", names: "fmi3DoStep" },
            Runner { file: "scripts/cross-test.sh", names: "tests/c/cycle3.c" },
            Runner { file: "scripts/valgrind.sh", names: "tests/c/cycle3.c" },
        ],
    },
    Importer {
        tool: "C cross-check host (this repository)",
        pin: Pin::Repository,
        fmi: "2.0",
        platforms: "linux64, win64 under Wine, aarch64 Linux under QEMU",
        what: "the cross-check run of every FMU (`_in.csv`, `_ref.opt`) reproduces `_ref.csv` bit for bit",
        runners: &[
            Runner { file: "tests/c/crosscheck.c", names: "fmi.do_step(" },
            Runner { file: "scripts/cross-check.sh", names: "tests/c/crosscheck.c" },
        ],
    },
    Importer {
        tool: "FMPy on Windows (CPython 3.13 under Wine)",
        pin: Pin::Python { file: "tests/wine/requirements-win64.txt", package: "fmpy" },
        fmi: "2.0, 3.0",
        platforms: "win64",
        what: "simulates every FMU from its Windows binary, bit for bit as FMPy on Linux does from the Linux one",
        runners: &[
            Runner { file: "scripts/wine-fmpy.sh", names: "tests/wine/requirements-win64.txt" },
            Runner { file: "tests/wine/fmpy_run.py", names: "simulate_fmu" },
        ],
    },
];

fn read(root: &Path, file: &str) -> Result<String, String> {
    std::fs::read_to_string(root.join(file)).map_err(|e| format!("cannot read {file}: {e}"))
}

/// The version `pin` pins, read from its file under `root`.
fn version(root: &Path, pin: &Pin) -> Result<String, String> {
    match pin {
        Pin::Python { file, package } => read(root, file)?
            .lines()
            .find_map(|l| l.trim().split_once("==").filter(|(p, _)| p.eq_ignore_ascii_case(package)).map(|(_, v)| v.to_string()))
            .ok_or_else(|| format!("{file} pins no {package}==VERSION")),
        Pin::Crate { name, .. } => {
            let lock = read(root, "Cargo.lock")?;
            let mut lines = lock.lines().skip_while(|l| *l != format!("name = \"{name}\""));
            let line = lines.nth(1).unwrap_or_default();
            line.strip_prefix("version = \"")
                .and_then(|v| v.strip_suffix('"'))
                .map(String::from)
                .ok_or_else(|| format!("Cargo.lock has no version of {name}"))
        }
        Pin::Repository => Ok(env!("CARGO_PKG_VERSION").to_string()),
    }
}

fn pinned_in(pin: &Pin) -> String {
    match pin {
        Pin::Python { file, .. } => format!("`{file}`"),
        Pin::Crate { manifest, .. } => format!("`Cargo.lock` (dev-dependency in `{manifest}`)"),
        Pin::Repository => "workspace version (`Cargo.toml`)".into(),
    }
}

/// The lines of a script or source that do something: no comment, no `echo`.
fn commands(text: &str) -> String {
    let doing = |l: &&str| !(l.trim_start().starts_with('#') || l.trim_start().starts_with("echo "));
    text.lines().filter(doing).collect::<Vec<_>>().join("\n")
}

/// Whether `commands` of a file in folder `dir` name `file`: by its path,
/// or from beside it by its file name or (Python) as a module it imports.
fn names(commands: &str, dir: &str, file: &str) -> bool {
    let (folder, name) = file.rsplit_once('/').unwrap_or(("", file));
    let module = name.strip_suffix(".py").map(|m| [format!("from {m} import"), format!("import {m}\n")]);
    commands.contains(file)
        || (dir == folder && (commands.contains(name) || module.is_some_and(|m| m.iter().any(|m| commands.contains(m.as_str())))))
}

/// `scripts/test.sh` and every script it runs (names in a command), transitively.
fn scripts_run(root: &Path) -> Result<Vec<String>, String> {
    let mut scripts = vec!["scripts/test.sh".to_string()];
    let mut i = 0;
    while i < scripts.len() {
        let text = commands(&read(root, &scripts[i])?);
        for word in text.split(|c: char| !(c.is_ascii_alphanumeric() || "/._-".contains(c))) {
            if word.starts_with("scripts/") && word.ends_with(".sh") && !scripts.iter().any(|s| s == word) && root.join(word).is_file() {
                scripts.push(word.to_string());
            }
        }
        i += 1;
    }
    Ok(scripts)
}

/// Whether the test command runs `file`: `scripts/test.sh` and every script
/// it runs, transitively; the files `cargo test --workspace` and pytest over
/// `tests/python` find by themselves; and any file one of these names.
fn run_by_test_command(root: &Path, file: &str) -> Result<bool, String> {
    let scripts = scripts_run(root)?;
    // The commands of every script the test command runs (pytest and cargo
    // test may sit in any of them).
    let test_sh = scripts.iter().map(|s| read(root, s).map(|t| commands(&t))).collect::<Result<Vec<_>, _>>()?.join("\n");
    let members = workspace_members(root)?;
    // A pytest run over the whole folder (not one file of it) collects every test_*.py.
    let runs_pytest_over_tests_python = test_sh.lines().any(|l| l.contains("pytest") && l.split_whitespace().any(|w| w == "tests/python"));
    let found = |f: &str| {
        (test_sh.contains("cargo test --workspace") && is_integration_test(&members, f))
            || (runs_pytest_over_tests_python && f.starts_with("tests/python/test_") && f.ends_with(".py"))
    };
    if scripts.iter().any(|s| s == file) || found(file) {
        return Ok(true);
    }
    let tests = IMPORTERS.iter().flat_map(|i| i.runners.iter().map(|r| r.file)).filter(|f| found(f));
    for runner in scripts.iter().map(String::as_str).chain(tests) {
        let dir = runner.rsplit_once('/').map_or("", |(d, _)| d);
        if names(&commands(&read(root, runner)?), dir, file) {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The folders of the workspace's members (`.` for the root package), from
/// the `members = [...]` line of the root `Cargo.toml`.
fn workspace_members(root: &Path) -> Result<Vec<String>, String> {
    let manifest = read(root, "Cargo.toml")?;
    let line = manifest.lines().find(|l| l.starts_with("members = [")).ok_or("Cargo.toml has no members line")?;
    Ok(line.split('"').skip(1).step_by(2).map(String::from).collect())
}

/// `file` is an integration test of a workspace member: `<member>/tests/<name>.rs`.
fn is_integration_test(members: &[String], file: &str) -> bool {
    let Some((dir, name)) = file.rsplit_once("/tests/").or_else(|| file.strip_prefix("tests/").map(|n| (".", n))) else {
        return false;
    };
    name.ends_with(".rs") && !name.contains('/') && members.iter().any(|m| m == dir)
}

/// Each runner of `importer` exists, names the tool and is run by the test command.
fn check(root: &Path, importer: &Importer) -> Result<(), String> {
    for r in importer.runners {
        let text = read(root, r.file).map_err(|e| format!("{}: {e}", importer.tool))?;
        if !text.contains(r.names) {
            return Err(format!("{}: {} does not contain {:?}", importer.tool, r.file, r.names));
        }
        if !run_by_test_command(root, r.file)? {
            return Err(format!("{}: scripts/test.sh does not run {}", importer.tool, r.file));
        }
    }
    Ok(())
}

/// The table, from the pins and checked runners under `root`.
pub fn markdown(root: &Path) -> Result<String, String> {
    let mut text = String::from(
        "# Importing tools\n\n\
         The test command (`bash scripts/test.sh` in the repository) runs every tool below on every FMU and fails if \
         any of them fails. Each version is the one its file pins; the test files named run the tool.\n\n\
         | Tool | Version | Pinned in | FMI | Platforms | What passes | Test files |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for importer in IMPORTERS {
        check(root, importer)?;
        let files: Vec<String> = importer.runners.iter().map(|r| format!("`{}`", r.file)).collect();
        text += &format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            importer.tool,
            version(root, &importer.pin)?,
            pinned_in(&importer.pin),
            importer.fmi,
            importer.platforms,
            importer.what,
            files.join(", ")
        );
    }
    text += NOT_RUN;
    Ok(text)
}

/// The masters users load these FMUs in that cannot be run on the build
/// machine, and what is known of each.
const NOT_RUN: &str = "\n## Not run by the test command\n\n\
| Tool | What is known |\n|---|---|\n\
| OMSimulator (OpenModelica) 3.0 | Not installable here. It loads the FMI 2.0 FMUs and their SSP packages. It reads FMI 3.0 `dependencies`, \
which are value references, as FMI 2.0's 1-based indices, and refused FMI 3.0 archives whose value references started at 0 \
(\"Output F has bad dependency on variable with index 0\"). Every value reference is now the variable's 1-based position in \
`ModelVariables`, in both standards, which is what it finds there; that it loads the FMI 3.0 archives since is not tested here. |\n\
| Dymola, Simulink, OpenModelica's `importFMU` | Not available here; not tested. |\n";

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn workspace() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
    }

    /// The cells of the rows of the rendered table of tools the test
    /// command runs (header and rule skipped; the tools not run follow it).
    fn rows(table: &str) -> Vec<Vec<String>> {
        let run = table.split("## Not run").next().unwrap_or_default();
        let lines = run.lines().filter(|l| l.starts_with("| ")).skip(1);
        lines.map(|l| l.trim_matches('|').split(" | ").map(|c| c.trim().to_string()).collect()).collect()
    }

    #[test]
    fn every_tool_listed_is_run_by_test_files_that_exist_and_name_it() {
        let root = workspace();
        for importer in IMPORTERS {
            check(&root, importer).unwrap();
        }
        let table = markdown(&root).unwrap();
        assert_eq!(rows(&table).len(), IMPORTERS.len());
        for r in IMPORTERS.iter().flat_map(|i| i.runners) {
            assert!(table.contains(&format!("`{}`", r.file)), "{} is not in the table", r.file);
        }
        // Scripts the test command does not run are told apart.
        assert!(!run_by_test_command(&root, "scripts/callgrind.sh").unwrap() && !run_by_test_command(&root, "scripts/bench.sh").unwrap());
    }

    #[test]
    fn each_version_in_the_table_is_the_pinned_one() {
        let root = workspace();
        let lock = std::fs::read_to_string(root.join("Cargo.lock")).unwrap();
        let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
        for (importer, row) in IMPORTERS.iter().zip(rows(&markdown(&root).unwrap())) {
            let v = &row[1];
            match importer.pin {
                Pin::Python { file, package } => {
                    let pins = std::fs::read_to_string(root.join(file)).unwrap().to_lowercase();
                    assert!(
                        pins.lines().any(|l| l.trim() == format!("{package}=={v}").to_lowercase()),
                        "{file} does not pin {package}=={v}"
                    );
                }
                Pin::Crate { manifest: crate_manifest, name } => {
                    assert!(lock.contains(&format!("name = \"{name}\"\nversion = \"{v}\"\n")), "Cargo.lock: {name} is not {v}");
                    let crate_manifest = std::fs::read_to_string(root.join(crate_manifest)).unwrap();
                    let dev = crate_manifest.split("[dev-dependencies]").nth(1).unwrap();
                    let req = dev.lines().find(|l| l.starts_with(&format!("{name} ="))).expect("a dev-dependency");
                    let req = req.split("version = \"").nth(1).and_then(|r| r.split('"').next()).unwrap();
                    assert!(v.starts_with(&format!("{req}.")) || v == req, "Cargo.toml asks for {name} {req}, the lock has {v}");
                }
                Pin::Repository => {
                    assert!(manifest.contains(&format!("[workspace.package]\nversion = \"{v}\"")), "workspace version is not {v}")
                }
            }
        }
    }

    /// A scratch copy of the files the table reads, to break one at a time.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("build-fmu-importers-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let files = IMPORTERS.iter().flat_map(|i| i.runners.iter().map(|r| r.file));
        let pins = ["scripts/test.sh", REQUIREMENTS, "tests/wine/requirements-win64.txt", "Cargo.lock", "Cargo.toml"];
        let scripts = std::fs::read_dir(workspace().join("scripts"))
            .unwrap()
            .map(|e| format!("scripts/{}", e.unwrap().file_name().to_string_lossy()));
        for f in files.map(String::from).chain(pins.map(String::from)).chain(scripts) {
            std::fs::create_dir_all(dir.join(&f).parent().unwrap()).unwrap();
            std::fs::copy(workspace().join(&f), dir.join(&f)).unwrap();
        }
        dir
    }

    #[test]
    fn the_versions_are_read_from_the_pins_not_written_here() {
        let dir = scratch("pins");
        let req = std::fs::read_to_string(dir.join(REQUIREMENTS)).unwrap();
        let req: String =
            req.lines().map(|l| if l.starts_with("libcosimpy==") { "libcosimpy==9.8.7\n".into() } else { format!("{l}\n") }).collect();
        std::fs::write(dir.join(REQUIREMENTS), req).unwrap();
        let table = markdown(&dir).unwrap();
        let libcosim = rows(&table).into_iter().find(|r| r[0].starts_with("libcosim")).unwrap();
        assert_eq!(libcosim[1], "9.8.7");
        std::fs::write(dir.join("tests/wine/requirements-win64.txt"), "numpy==2.1.3\n").unwrap();
        assert!(markdown(&dir).unwrap_err().contains("pins no fmpy"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_tool_no_test_runs_or_names_is_refused() {
        let dir = scratch("runners");
        std::fs::remove_file(dir.join("tests/python/test_fmutool.py")).unwrap();
        assert!(markdown(&dir).unwrap_err().contains("test_fmutool.py"));
        std::fs::write(dir.join("tests/python/test_fmutool.py"), "def test_nothing():\n    pass\n").unwrap();
        assert!(markdown(&dir).unwrap_err().contains("does not contain \"fmutool\""));
        std::fs::copy(workspace().join("tests/python/test_fmutool.py"), dir.join("tests/python/test_fmutool.py")).unwrap();
        let valgrind = std::fs::read_to_string(dir.join("scripts/host-checks.sh")).unwrap().replace("bash scripts/valgrind.sh", "true");
        std::fs::write(dir.join("scripts/host-checks.sh"), valgrind).unwrap();
        assert!(markdown(&dir).unwrap_err().contains("does not run scripts/valgrind.sh"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
