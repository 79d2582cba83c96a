//! `cargo run --release -p build-fmu [-- OPTIONS] [TYPE…]`: builds the EHSA
//! library for every platform this machine has a toolchain for and writes
//! one FMI 2.0 and one FMI 3.0 co-simulation FMU per absorber type.

mod compat;
mod docs;
mod figures;
mod icon;
mod macos;
mod markdown;
mod package;
mod platform;
mod plot;
mod ssp;
mod toolchain;
mod vehicles;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use ehsa::registry::{self, ModelEntry};
use model_description::FmiVersion;
use package::Binary;
use platform::{Archive, Platform, PLATFORMS};
use toolchain::Toolchain;

const HELP: &str = "\
build-fmu: build the EHSA shared library for every platform it can and
package FMI 2.0 and FMI 3.0 Co-Simulation FMUs

USAGE:
    cargo run --release -p build-fmu [-- [OPTIONS] [TYPE...]]

OUTPUT:
    dist/<id>.fmu                 linux64 + win64 (x86_64, Windows 10 or later)
                                  [+ darwin64 with --macos]
    dist/aarch64-linux/<id>.fmu   aarch64 Linux binary under binaries/linux64
                                  (FMI 2.0 has no aarch64 folder)
    dist/fmi3/<id>.fmu            FMI 3.0: every platform built, one archive
                                  (x86_64-linux, x86_64-windows, aarch64-linux
                                  [+ x86_64-darwin, aarch64-darwin])
    dist/ssp/<Short>QuarterCar.ssp, dist/ssp/<Short>FullCar.ssp
                                  SSP 1.0: the QuarterCar FMU driving one
                                  absorber's, the FullCar four, with named
                                  parameter sets
    dist/cross-check/             the FMI 2.0 FMUs with their cross-check
                                  references as the FMI Cross-Check Rules
                                  lay them out (fmus/, README.md, importers.md)

Every other .fmu in these three folders is removed (one line each says so),
so they hold only this run's archives. dist/build-manifest.txt lists the
SHA-256 of every binary packaged (tests/fmu_binaries.rs checks it).

OPTIONS:
    --out DIR        folder for the .fmu files (default: dist)
    --host-only      build only for this machine's platform
    --macos          also build darwin64, a universal x86_64 + arm64 dylib
                     (cargo-zigbuild; `bash scripts/cross-toolchains.sh
                     --macos` installs it). UNTESTED: it links here, but
                     nothing here can load a Mach-O, so it has never run.
    --require-all    fail if a default platform cannot be built (the test
                     command uses it)
    --variables-md   print the variable tables of docs/variables.md and exit
    --presets-md     print the car preset tables of docs/models/quarter_car.md and
                     docs/models/full_car.md and exit
    --platforms      print the platform table the test scripts read and exit
    --cargo PLATFORM ARGS...
                     run `cargo ARGS...` for PLATFORM's target with the
                     toolchain build-fmu builds it with, its linker, and
                     its runner (wine, qemu) for what cargo runs; exit with
                     cargo's status (the cross-platform tests use it)
    -h, --help       this text

Cross toolchains: `bash scripts/cross-toolchains.sh` installs them on Debian.
A platform without one is skipped, with the reason on one line.
TYPE is a model identifier; without any, every absorber type is packaged.";

struct Args {
    out: PathBuf,
    types: Vec<&'static ModelEntry>,
    host_only: bool,
    macos: bool,
    require_all: bool,
}

fn parse(args: &[String]) -> Result<Option<Args>, String> {
    let mut a = Args { out: workspace_root().join("dist"), types: Vec::new(), host_only: false, macos: false, require_all: false };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => return Ok(None),
            "--variables-md" => {
                for entry in registry::all() {
                    println!("{}", docs::markdown_table(entry, &(entry.variables)()));
                }
                std::process::exit(0);
            }
            "--presets-md" => {
                print!("{}\n{}", vehicles::markdown_table(), vehicles::full_car_table());
                std::process::exit(0);
            }
            "--platforms" => {
                print!("{}", toolchain::platform_table());
                std::process::exit(0);
            }
            "--cargo" => std::process::exit(cargo_for_platform(it.as_slice())),
            "--out" => a.out = PathBuf::from(it.next().ok_or("--out needs a folder")?),
            "--host-only" => a.host_only = true,
            "--macos" => a.macos = true,
            "--require-all" => a.require_all = true,
            name => a.types.push(registry::by_identifier(name).ok_or_else(|| {
                let known: Vec<_> = registry::all().map(|m| m.identifier).collect();
                format!("unknown model '{name}'; known: {}", known.join(", "))
            })?),
        }
    }
    if a.types.is_empty() {
        a.types = registry::all().collect();
    }
    Ok(Some(a))
}

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("build-fmu sits in the workspace").to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| workspace_root().join("target"), PathBuf::from)
}

/// Where the packaged library of `p` is built, and `--cargo p` builds (the
/// cross tests: they reuse the std and dependencies compiled there): a
/// target folder of its own. build-fmu's own copy of the ehsa crate is built
/// with the features its other dependencies unify onto the shared ones
/// (num-traits, bytemuck), so in one folder each build of the one would
/// make the next of the other start again; and one folder per platform lets
/// the platforms build beside one another (cargo locks a target folder
/// while it builds in it).
fn library_target_dir(p: &Platform) -> PathBuf {
    target_dir().join("fmu").join(p.name)
}

/// Why `p` is not built this run, if it is not.
fn left_out(p: &Platform, host: &str, args: &Args) -> Option<String> {
    if args.host_only && p.triple != host {
        Some("--host-only".into())
    } else if p.opt_in && !args.macos {
        Some("opt-in: --macos".into())
    } else {
        None
    }
}

/// `--cargo PLATFORM ARGS...`: cargo for that platform's target; its exit code.
fn cargo_for_platform(args: &[String]) -> i32 {
    let run = || -> Result<i32, String> {
        let (name, rest) = args.split_first().ok_or("--cargo needs a platform and a cargo subcommand")?;
        let p = platform::by_name(name).ok_or_else(|| format!("unknown platform '{name}'"))?;
        let (subcommand, rest) = rest.split_first().ok_or("--cargo needs a cargo subcommand after the platform")?;
        let tc = toolchain::toolchain(p, &toolchain::host_triple()?, &workspace_root())?;
        let status = toolchain::test_command(p, &tc, subcommand, rest)?
            .current_dir(workspace_root())
            .env("CARGO_TARGET_DIR", library_target_dir(p))
            .status()
            .map_err(|e| format!("cannot run cargo: {e}"))?;
        Ok(status.code().unwrap_or(1))
    };
    run().unwrap_or_else(|e| {
        eprintln!("build-fmu --cargo: {e}");
        2
    })
}

/// Build the library for `p` and return where it is, with what cargo
/// printed.
fn build(p: &Platform, tc: &Toolchain) -> (Result<PathBuf, String>, String) {
    let target_dir = library_target_dir(p);
    if let Toolchain::Zig(rust, tools) = tc {
        return (macos::build(&workspace_root(), &target_dir, rust, tools), String::new());
    }
    let output = match toolchain::build_command(p, tc).current_dir(workspace_root()).env("CARGO_TARGET_DIR", &target_dir).output() {
        Ok(output) => output,
        Err(e) => return (Err(format!("cannot run the {} build: {e}", p.name)), String::new()),
    };
    let printed = String::from_utf8_lossy(&output.stderr).into_owned() + &String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        return (Err(format!("the {} build of the ehsa library failed", p.name)), printed);
    }
    let lib = toolchain::artifact_path(&target_dir, p, tc);
    (lib.exists().then_some(lib.clone()).ok_or_else(|| format!("built library not found at {}", lib.display())), printed)
}

/// Build every platform that can be built, beside one another (each
/// platform's build leaves a core idle in its single-threaded parts: the
/// library's one codegen unit, the link);
/// one line each on what happened, and what cargo printed for a build that
/// failed.
fn build_all(args: &Args) -> Result<Vec<(&'static Platform, Binary)>, String> {
    let mut built = Vec::new();
    let chosen = buildable(args)?;
    let names: Vec<_> = chosen.iter().map(|(p, _)| p.name).collect();
    println!("build-fmu: building {} beside one another", names.join(", "));
    let results: Vec<_> = std::thread::scope(|s| {
        let builds: Vec<_> = chosen.iter().map(|(p, tc)| s.spawn(move || build(p, tc))).collect();
        builds.into_iter().map(|b| b.join().unwrap_or_else(|_| (Err("a build thread panicked".into()), String::new()))).collect()
    });
    for ((p, tc), (library, printed)) in chosen.iter().zip(results) {
        let library = library.inspect_err(|_| eprint!("{printed}"))?;
        println!("build-fmu: built {} ({}, {})", p.name, p.triple, tc.describe());
        built.push((*p, Binary { platform: p.name, folder: p.fmi2_folder(), tuples: p.fmi3_tuples(), suffix: p.suffix(), library }));
    }
    Ok(built)
}

/// The platforms this run builds, with their toolchains; one line on each
/// one it leaves out.
fn buildable(args: &Args) -> Result<Vec<(&'static Platform, Toolchain)>, String> {
    let host = toolchain::host_triple()?;
    let mut chosen = Vec::new();
    for p in PLATFORMS {
        let tc = match left_out(p, &host, args).map_or_else(|| toolchain::toolchain(p, &host, &workspace_root()), Err) {
            Ok(tc) => tc,
            Err(why) => {
                println!("build-fmu: skipped {} ({}): {why}", p.name, p.triple);
                if args.require_all && !p.opt_in && !args.host_only {
                    return Err(format!("--require-all: {} cannot be built", p.name));
                }
                continue;
            }
        };
        chosen.push((p, tc));
    }
    Ok(chosen)
}

/// A platform as an archive holds it: its name, and its folders where they differ.
fn describe(p: &Platform, version: FmiVersion) -> String {
    let folders = match version {
        FmiVersion::V2 => vec![p.fmi2_folder()],
        FmiVersion::V3 => p.fmi3_tuples().to_vec(),
    };
    if folders == [p.name] {
        p.name.to_string()
    } else {
        format!("{} in binaries/{}", p.name, folders.join(" and binaries/"))
    }
}

fn archive_dir(out: &Path, archive: Archive) -> PathBuf {
    match archive {
        Archive::Main => out.to_path_buf(),
        Archive::Separate(folder) => out.join(folder),
    }
}

/// Folder of the FMI 3.0 archives under the output folder.
const FMI3_DIR: &str = "fmi3";

/// Every archive folder of a run, its standard and the platforms it
/// holds: the FMI 2.0 ones (one main, one per platform FMI 2.0 cannot tell
/// apart), then the FMI 3.0 one, whose platform tuples hold every platform.
fn archives(out: &Path, built: &[(&'static Platform, Binary)]) -> Vec<(PathBuf, FmiVersion, Vec<&'static Platform>)> {
    let fmi2 = [Archive::Main].into_iter().chain(PLATFORMS.iter().map(|p| p.archive).filter(|a| *a != Archive::Main));
    let on = |archive: Archive| built.iter().map(|(p, _)| *p).filter(|p| p.archive == archive).collect();
    let mut all: Vec<_> = fmi2.map(|a| (archive_dir(out, a), FmiVersion::V2, on(a))).collect();
    all.push((out.join(FMI3_DIR), FmiVersion::V3, built.iter().map(|(p, _)| *p).collect()));
    all
}

fn run(args: Args) -> Result<(), String> {
    // Hashed before the builds: a source edited while they run leaves the
    // manifest naming the older sources, so the test reports the FMUs stale.
    let sources = package::sources_sha256(&workspace_root())?;
    let built = build_all(&args)?;
    // A manifest of an earlier run would vouch for archives this run may not finish.
    let manifest = args.out.join(package::MANIFEST);
    if manifest.exists() {
        std::fs::remove_file(&manifest).map_err(|e| format!("cannot remove {}: {e}", manifest.display()))?;
    }
    let documentation = args.types.iter().map(|e| package::Documentation::of(e, &workspace_root())).collect::<Result<Vec<_>, _>>()?;
    let mut packaged = Vec::new();
    for (dir, version, platforms) in archives(&args.out, &built) {
        let binaries: Vec<&Binary> = built.iter().filter(|(p, _)| platforms.iter().any(|q| std::ptr::eq(*q, *p))).map(|(_, b)| b).collect();
        let mut written = Vec::new();
        if !binaries.is_empty() {
            for (entry, doc) in args.types.iter().zip(&documentation) {
                let (path, members) = package::write_fmu(entry, doc, version, &binaries, &dir)?;
                let held: Vec<_> = platforms.iter().map(|p| describe(p, version)).collect();
                println!("wrote {} ({})", path.display(), held.join(" + "));
                written.push(entry.identifier);
                packaged.extend(members);
            }
        }
        remove_unbuilt(&dir, &written, !binaries.is_empty())?;
    }
    // SSP archives of each absorber on each car, from the FMI 2.0 FMUs just written.
    ssp::write_all(&args.out, &args.types)?;
    // The FMI 2.0 archives again, as the FMI cross-check rules lay them out.
    compat::write(&args.out, &workspace_root(), &packaged)?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let presets = args.out.join(vehicles::JSON);
    std::fs::write(&presets, vehicles::json()).map_err(|e| format!("cannot write {}: {e}", presets.display()))?;
    println!("wrote {} (the car presets)", presets.display());
    let packages = package::packages(&args.out.join(ssp::SSP_DIR))?;
    std::fs::write(&manifest, package::manifest(&args.out, &sources, &packaged, &packages))
        .map_err(|e| format!("cannot write {}: {e}", manifest.display()))?;
    println!("wrote {} (SHA-256 of the {} binaries packaged)", manifest.display(), packaged.len());
    Ok(())
}

/// Remove every `*.fmu` directly in `dir` (not below it) that this run did
/// not write: an archive of an earlier run (an old model, a type not asked
/// for this time, a platform not built) would be tested as if just built.
/// Nothing else in `dir` is touched, whatever folder `--out` names.
fn remove_unbuilt(dir: &Path, written: &[&str], platform_built: bool) -> Result<(), String> {
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(format!("cannot read {}: {e}", dir.display())),
    };
    let mut stale = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
        let path = entry.path();
        let is_dir = entry.file_type().map_err(|e| format!("cannot stat {}: {e}", path.display()))?.is_dir();
        if is_dir || path.extension().and_then(|e| e.to_str()) != Some("fmu") {
            continue;
        }
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if !written.contains(&stem.as_str()) {
            stale.push((path, stem));
        }
    }
    stale.sort();
    for (path, stem) in stale {
        let why = if registry::by_identifier(&stem).is_none() {
            "no such absorber type"
        } else if !platform_built {
            "its platform was not built"
        } else {
            "not asked for this run"
        };
        std::fs::remove_file(&path).map_err(|e| format!("cannot remove {}: {e}", path.display()))?;
        println!("removed {} ({why})", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse(&args) {
        Ok(None) => {
            println!("{HELP}");
            ExitCode::SUCCESS
        }
        Ok(Some(args)) => match run(args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("build-fmu: {e}");
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprintln!("build-fmu: {e}\n\n{HELP}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_fmu_files_this_run_did_not_write_are_removed() {
        let dir = std::env::temp_dir().join(format!("build-fmu-clean-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("Kept.fmu")).unwrap(); // a folder, not an archive
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let files = ["HydraulicEHSA.fmu", "OldModel.fmu", "CableEHSA.fmu", "notes.txt", "HydraulicEHSA.fmu.bak", "sub/Deep.fmu"];
        for f in files {
            std::fs::write(dir.join(f), b"x").unwrap();
        }
        remove_unbuilt(&dir, &["HydraulicEHSA"], true).unwrap();
        let left = |f: &str| dir.join(f).exists();
        assert!(left("HydraulicEHSA.fmu") && left("notes.txt") && left("HydraulicEHSA.fmu.bak"));
        assert!(left("Kept.fmu") && left("sub/Deep.fmu"), "folders and what is below them are left alone");
        assert!(!left("OldModel.fmu") && !left("CableEHSA.fmu"));
        remove_unbuilt(&dir.join("missing"), &[], false).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
