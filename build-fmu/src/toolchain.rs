//! What this machine has to build and run each platform's binaries: the
//! Rust toolchain that builds it, the program that runs it here, and the
//! paths those need. Everything is looked up (PATH, `rustc --print
//! sysroot`, the C compiler, the package database), never assumed.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platform::{Platform, Runner};

/// How a platform's library gets built on this machine.
pub enum Toolchain {
    /// The cargo that runs build-fmu, for the machine it runs on.
    Host,
    /// That cargo with a target rustup installed.
    Rustup,
    /// A rustc that ships its own std sources (Debian's `rustc-web` with
    /// `rust-web-src`, or rustup's with `rust-src`), building std from
    /// source (`-Zbuild-std`): for targets rustup cannot provide here.
    BuildStd(BuildStd),
    /// cargo-zigbuild (zig as the Mach-O linker) over a [`BuildStd`] rustc.
    Zig(BuildStd, ZigTools),
}

impl Toolchain {
    pub fn describe(&self) -> &'static str {
        match self {
            Toolchain::Host => "host toolchain",
            Toolchain::Rustup => "rustup target",
            Toolchain::BuildStd(_) => "std built from source",
            Toolchain::Zig(..) => "cargo-zigbuild, std built from source, untested: no Mach-O can be loaded here",
        }
    }
}

/// A rustc whose sysroot holds its own std sources, and the cargo beside it.
#[derive(Clone, Debug)]
pub struct BuildStd {
    pub rustc: PathBuf,
    pub cargo: PathBuf,
}

impl BuildStd {
    /// A cargo command of this toolchain: its rustc first on PATH, and
    /// unstable `-Z` flags allowed (`-Zbuild-std` needs them).
    pub fn cargo(&self) -> Command {
        let mut c = Command::new(&self.cargo);
        let path = std::env::var_os("PATH").unwrap_or_default();
        let dirs = self.rustc.parent().map(Path::to_path_buf).into_iter().chain(std::env::split_paths(&path));
        c.env("PATH", std::env::join_paths(dirs).expect("PATH entries are valid"))
            .env("RUSTC", &self.rustc)
            .env("RUSTC_BOOTSTRAP", "1")
            .env_remove("RUSTUP_TOOLCHAIN");
        c
    }
}

const SETUP_HINT: &str = "bash scripts/cross-toolchains.sh installs it";

/// The target triple of the machine build-fmu runs on.
pub fn host_triple() -> Result<String, String> {
    let out = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .arg("-vV")
        .output()
        .map_err(|e| format!("cannot run rustc: {e}"))?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
        .ok_or_else(|| "rustc -vV names no host triple".into())
}

/// Every `program` on PATH, in PATH order, then in `extra`.
fn programs<'a>(program: &'a str, extra: &'a [PathBuf]) -> impl Iterator<Item = PathBuf> + 'a {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let dirs: Vec<PathBuf> = std::env::split_paths(&path).chain(extra.iter().cloned()).collect();
    dirs.into_iter().map(move |dir| dir.join(program)).filter(|p| p.is_file())
}

/// `program` on PATH, else in one of `extra`.
pub fn find_program(program: &str, extra: &[PathBuf]) -> Option<PathBuf> {
    programs(program, extra).next()
}

fn output(cmd: &mut Command) -> Option<String> {
    let out = cmd.output().ok().filter(|o| o.status.success())?;
    Some(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn rustup_has(triple: &str) -> bool {
    output(Command::new("rustup").args(["target", "list", "--installed"])).is_some_and(|list| list.lines().any(|l| l.trim() == triple))
}

/// The first rustc on PATH whose sysroot holds its std sources, with the
/// cargo in the same folder.
pub fn build_std() -> Option<BuildStd> {
    programs("rustc", &[]).find_map(|rustc| {
        let sysroot = output(Command::new(&rustc).args(["--print", "sysroot"]))?;
        let sources = Path::new(&sysroot).join("lib/rustlib/src/rust/library/std");
        let cargo = rustc.with_file_name("cargo");
        (sources.is_dir() && cargo.is_file()).then_some(BuildStd { rustc, cargo })
    })
}

/// What the macOS build links and joins with: cargo-zigbuild (zig as the
/// Mach-O linker) and llvm-lipo (one universal binary of two slices).
#[derive(Clone, Debug)]
pub struct ZigTools {
    pub zigbuild: PathBuf,
    pub lipo: PathBuf,
}

/// Where the project's own set-up puts cargo-zigbuild and zig
/// (`scripts/cross-toolchains.sh --macos`), when they are not on PATH.
fn zig_dir(root: &Path) -> PathBuf {
    root.join(".venv-zig").join("bin")
}

/// cargo-zigbuild and llvm-lipo, or why they are missing.
fn zig_tools(root: &Path) -> Result<ZigTools, String> {
    let hint = "bash scripts/cross-toolchains.sh --macos installs it";
    let zigbuild = find_program("cargo-zigbuild", &[zig_dir(root)]).ok_or(format!("no cargo-zigbuild ({hint})"))?;
    let lipo = find_program("llvm-lipo", &[]).or_else(|| find_program("llvm-lipo-14", &[]));
    Ok(ZigTools { zigbuild, lipo: lipo.ok_or(format!("no llvm-lipo ({hint})"))? })
}

fn on_path(program: &str) -> bool {
    find_program(program, &[]).is_some()
}

/// The toolchain that builds `p` here, or why there is none.
pub fn toolchain(p: &Platform, host: &str, root: &Path) -> Result<Toolchain, String> {
    if p.triple == host {
        return Ok(Toolchain::Host);
    }
    if let Some(linker) = p.linker.filter(|l| !on_path(l)) {
        return Err(format!("no linker {linker} ({SETUP_HINT})"));
    }
    let no_std = || format!("no Rust std for {} (rustup target add {0}, or {SETUP_HINT})", p.triple);
    if p.is_apple() {
        let tools = zig_tools(root)?;
        return build_std().map(|rust| Toolchain::Zig(rust, tools)).ok_or_else(no_std);
    }
    if rustup_has(p.triple) {
        Ok(Toolchain::Rustup)
    } else {
        build_std().map(Toolchain::BuildStd).ok_or_else(no_std)
    }
}

/// A cargo command of the toolchain `tc` for `p`, with `p`'s linker (the
/// subcommand and [`target_args`] follow).
pub fn cargo_for(p: &Platform, tc: &Toolchain) -> Command {
    let mut cmd = match tc {
        Toolchain::BuildStd(b) | Toolchain::Zig(b, _) => b.cargo(),
        _ => Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())),
    };
    if let Some(linker) = p.linker {
        cmd.env(format!("CARGO_TARGET_{}_LINKER", p.env_triple()), linker);
    }
    cmd
}

/// The arguments that make a cargo subcommand build for `p` with `tc`.
pub fn target_args(p: &Platform, tc: &Toolchain) -> Vec<String> {
    let mut args = Vec::new();
    if !matches!(tc, Toolchain::Host) {
        args.extend(["--target".to_string(), p.triple.to_string()]);
    }
    if matches!(tc, Toolchain::BuildStd(_)) {
        args.push("-Zbuild-std=std,panic_unwind".into());
    }
    args
}

/// A packaged library, and the tests of a platform that reuse its folder,
/// are always built with the workspace's release profile, whatever the
/// environment says of profiles.
pub fn release_profile(cmd: &mut Command) {
    for (key, _) in std::env::vars_os() {
        if key.to_string_lossy().starts_with("CARGO_PROFILE_") {
            cmd.env_remove(key);
        }
    }
}

/// The cargo command that builds the library for `p` with `tc` (not
/// macOS: `crate::macos::build` makes that one).
pub fn build_command(p: &Platform, tc: &Toolchain) -> Command {
    let mut cmd = cargo_for(p, tc);
    release_profile(&mut cmd);
    cmd.args(["build", "--release", "--lib", "-p", "ehsa"]);
    // The library must serve the models this build-fmu packages.
    if cfg!(feature = "sixth-model") {
        cmd.args(["--features", "sixth-model"]);
    }
    cmd.args(target_args(p, tc));
    cmd
}

/// `cargo SUBCOMMAND ARGS` for `p`'s target, set up to run what it builds
/// here: the platform's runner as cargo's target runner.
pub fn test_command(p: &Platform, tc: &Toolchain, subcommand: &str, args: &[String]) -> Result<Command, String> {
    let mut cmd = cargo_for(p, tc);
    release_profile(&mut cmd);
    cmd.arg(subcommand).args(target_args(p, tc)).args(args);
    let runner = run_prefix(p)?;
    if !runner.is_empty() {
        cmd.env(format!("CARGO_TARGET_{}_RUNNER", p.env_triple()), runner.join(" "));
    }
    Ok(cmd)
}

/// The command words that run one of `p`'s programs on this machine
/// (empty: it runs natively).
pub fn run_prefix(p: &Platform) -> Result<Vec<String>, String> {
    match p.runner {
        Runner::Native => Ok(Vec::new()),
        Runner::Wine => wine().map(|w| vec![w.display().to_string()]),
        Runner::Qemu(qemu) => {
            let qemu = find_program(qemu, &[]).ok_or(format!("no {qemu} ({SETUP_HINT})"))?;
            let linker = p.linker.ok_or("a qemu platform names its C compiler")?;
            let sysroot = c_sysroot(linker).ok_or(format!("{linker} names no target libc ({SETUP_HINT})"))?;
            Ok(vec![qemu.display().to_string(), "-L".into(), sysroot.display().to_string()])
        }
        Runner::None => Err(format!("{} programs cannot be run on this machine", p.name)),
    }
}

/// The 64-bit wine loader: on PATH, else where the installed `wine64`
/// package put it (Debian installs it outside PATH).
fn wine() -> Result<PathBuf, String> {
    find_program("wine64", &[]).or_else(|| packaged_file("wine64", "/wine64")).ok_or_else(|| format!("no wine64 ({SETUP_HINT})"))
}

/// A file of the installed Debian package `package` whose path ends in `suffix`.
fn packaged_file(package: &str, suffix: &str) -> Option<PathBuf> {
    let files = output(Command::new("dpkg-query").args(["-L", package]))?;
    files.lines().map(PathBuf::from).find(|p| p.to_string_lossy().ends_with(suffix) && p.is_file())
}

/// The target root a cross C compiler links against (where its libc
/// lives: `<root>/lib/libc.so.6`), which qemu needs for the dynamic loader.
pub fn c_sysroot(cc: &str) -> Option<PathBuf> {
    let libc = output(Command::new(cc).arg("-print-file-name=libc.so.6"))?;
    let libc = std::fs::canonicalize(libc).ok()?;
    let root = libc.parent()?.parent()?.to_path_buf();
    (root != Path::new("/")).then_some(root)
}

/// The table the test scripts read (`build-fmu --platforms`): a comment,
/// then one tab-separated line per platform that is built by default,
/// `name triple archive-folder fmi2-folder fmi3-tuple library-suffix
/// exe-suffix c-compiler runner`, no field empty ("-" for none), where the
/// runner is the command words that
/// run its programs here, space-separated ("-" if it runs natively; the
/// line says `unavailable: <why>` there if this machine cannot run it).
pub fn platform_table() -> String {
    let mut text = String::from("# name\ttriple\tarchive\tfmi2\tfmi3\tlib\texe\tcc\trunner\n");
    for p in crate::platform::PLATFORMS.iter().filter(|p| !p.opt_in) {
        let runner = match run_prefix(p) {
            Ok(words) if words.is_empty() => "-".to_string(),
            Ok(words) => words.join(" "),
            Err(why) => format!("unavailable: {why}"),
        };
        let exe = if p.exe_suffix().is_empty() { "-" } else { p.exe_suffix() };
        let fields = [p.name, p.triple, p.archive_folder(), p.fmi2_folder(), p.fmi3_tuples()[0], p.suffix(), exe, p.c_compiler()];
        text += &format!("{}\t{runner}\n", fields.join("\t"));
    }
    text
}

/// Where cargo leaves the library of `p` built by `tc`.
pub fn artifact_path(target_dir: &Path, p: &Platform, tc: &Toolchain) -> PathBuf {
    let dir = match tc {
        Toolchain::Host => target_dir.join("release"),
        _ => target_dir.join(p.triple).join("release"),
    };
    dir.join(p.artifact())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::platform::by_name;

    #[test]
    fn a_cross_build_names_its_target_and_linker() {
        let p = by_name("win64").unwrap();
        let tc = Toolchain::BuildStd(BuildStd { rustc: "rustc".into(), cargo: "cargo".into() });
        let cmd = build_command(p, &tc);
        let args: Vec<_> = cmd.get_args().map(|a| a.to_string_lossy().into_owned()).collect();
        assert!(args.windows(2).any(|w| w == ["--target", "x86_64-pc-windows-gnu"]), "{args:?}");
        assert!(args.iter().any(|a| a == "-Zbuild-std=std,panic_unwind"), "{args:?}");
        let linker = cmd.get_envs().find(|(k, _)| *k == "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER");
        assert_eq!(linker.and_then(|(_, v)| v).and_then(|v| v.to_str()), Some("x86_64-w64-mingw32-gcc"));
    }

    #[test]
    fn a_packaged_library_and_a_platform_s_tests_ignore_the_environment_s_profile() {
        // A developer's setting: it would give the tests other compiled
        // dependencies than the packaged library's, and that library other code.
        std::env::set_var("CARGO_PROFILE_RELEASE_LTO", "fat");
        let p = by_name("linux64").unwrap();
        let tests = test_command(p, &Toolchain::Host, "test", &[]).unwrap();
        for cmd in [build_command(p, &Toolchain::Host), tests] {
            let removed: Vec<_> = cmd.get_envs().filter(|(_, v)| v.is_none()).map(|(k, _)| k.to_string_lossy().into_owned()).collect();
            assert!(removed.iter().any(|k| k == "CARGO_PROFILE_RELEASE_LTO"), "{removed:?}");
        }
    }

    #[test]
    fn the_table_lists_every_default_platform_once_with_its_folders() {
        let table = platform_table();
        let rows: Vec<Vec<&str>> = table.lines().skip(1).map(|l| l.split('\t').collect()).collect();
        let names: Vec<&str> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(names, ["linux64", "win64", "aarch64-linux"]);
        assert!(rows.iter().all(|r| r.len() == 9), "{table}");
        assert_eq!(
            &rows[2][..8],
            [
                "aarch64-linux",
                "aarch64-unknown-linux-gnu",
                "aarch64-linux",
                "linux64",
                "aarch64-linux",
                ".so",
                "-",
                "aarch64-linux-gnu-gcc"
            ]
        );
        assert_eq!(&rows[1][2..8], [".", "win64", "x86_64-windows", ".dll", ".exe", "x86_64-w64-mingw32-gcc"]);
        assert_eq!(rows[0][8], "-", "linux64 runs natively");
    }

    #[test]
    fn the_host_needs_no_target_and_runs_natively() {
        let p = by_name("linux64").unwrap();
        assert!(target_args(p, &Toolchain::Host).is_empty());
        assert_eq!(run_prefix(p), Ok(Vec::new()));
    }
}
