//! The platforms an FMU can carry a binary for: which Rust target builds
//! each, where its binary goes in the archive, and which toolchain on this
//! machine can build it (or why none can).

use std::path::{Path, PathBuf};
use std::process::Command;

/// Which archive a platform's binary goes into.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Archive {
    /// `dist/<id>.fmu`, beside the other platforms' binaries.
    Main,
    /// `dist/<folder>/<id>.fmu`: FMI 2.0 has no platform folder that tells
    /// this target apart from another, so it gets an archive of its own.
    Separate(&'static str),
}

/// One platform the FMUs can carry.
pub struct Platform {
    /// Short name used on the command line and in messages.
    pub name: &'static str,
    /// Rust target triple.
    pub triple: &'static str,
    pub archive: Archive,
    /// C compiler cargo links with (none: the host's default).
    pub linker: Option<&'static str>,
    /// Built only when asked for (`--macos`): it cannot be run here.
    pub opt_in: bool,
}

/// Every platform, the host first. macOS is a universal binary (x86_64 + arm64).
pub const PLATFORMS: &[Platform] = &[
    Platform { name: "linux64", triple: "x86_64-unknown-linux-gnu", archive: Archive::Main, linker: None, opt_in: false },
    Platform {
        name: "win64",
        triple: "x86_64-pc-windows-gnu",
        archive: Archive::Main,
        linker: Some("x86_64-w64-mingw32-gcc"),
        opt_in: false,
    },
    Platform {
        name: "aarch64-linux",
        triple: "aarch64-unknown-linux-gnu",
        archive: Archive::Separate("aarch64-linux"),
        linker: Some("aarch64-linux-gnu-gcc"),
        opt_in: false,
    },
    Platform { name: "darwin64", triple: "universal2-apple-darwin", archive: Archive::Main, linker: None, opt_in: true },
];

impl Platform {
    fn is_windows(&self) -> bool {
        self.triple.contains("-windows-")
    }

    fn is_apple(&self) -> bool {
        self.triple.ends_with("-apple-darwin")
    }

    /// FMI 2.0 platform folder under `binaries/`, from the target triple.
    /// aarch64 Linux has none of its own: importers load `linux64` there.
    pub fn fmi2_folder(&self) -> &'static str {
        let arch = self.triple.split('-').next().unwrap_or_default();
        match (arch, self.is_windows(), self.is_apple()) {
            (_, false, true) => "darwin64",
            ("x86_64", true, _) => "win64",
            ("i686", true, _) => "win32",
            ("i686", false, false) => "linux32",
            _ => "linux64",
        }
    }

    /// FMI 3.0 platform tuples (`<arch>-<os>`) of this target's binary: a
    /// universal macOS binary serves both Mac architectures.
    pub fn fmi3_tuples(&self) -> &'static [&'static str] {
        match self.triple {
            "x86_64-unknown-linux-gnu" => &["x86_64-linux"],
            "aarch64-unknown-linux-gnu" => &["aarch64-linux"],
            "x86_64-pc-windows-gnu" => &["x86_64-windows"],
            "universal2-apple-darwin" => &["x86_64-darwin", "aarch64-darwin"],
            other => panic!("no FMI 3.0 platform tuple known for target {other}"),
        }
    }

    /// File name of the library cargo writes for this target.
    pub fn artifact(&self) -> &'static str {
        if self.is_windows() {
            "ehsa.dll"
        } else if self.is_apple() {
            "libehsa.dylib"
        } else {
            "libehsa.so"
        }
    }

    /// Suffix of the binary inside the FMU (`<id><suffix>`).
    pub fn suffix(&self) -> &'static str {
        let artifact = self.artifact();
        &artifact[artifact.rfind('.').unwrap_or(0)..]
    }
}

/// How a platform's library gets built on this machine.
pub enum Toolchain {
    /// The cargo that runs build-fmu, for the machine it runs on.
    Host,
    /// That cargo with a target rustup installed.
    Rustup,
    /// Debian's rustc-web with its std sources, std built from source
    /// (`-Zbuild-std`): for targets rustup cannot provide here.
    DebianBuildStd,
    /// cargo-zigbuild (zig as the Mach-O linker) over Debian's rustc.
    Zig,
}

impl Toolchain {
    pub fn describe(&self) -> &'static str {
        match self {
            Toolchain::Host => "host toolchain",
            Toolchain::Rustup => "rustup target",
            Toolchain::DebianBuildStd => "Debian rustc-web, std built from source",
            Toolchain::Zig => "cargo-zigbuild over Debian rustc-web, untested: no Mach-O can be loaded here",
        }
    }
}

pub const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
pub const DEBIAN_CARGO: &str = "/usr/bin/cargo";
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

/// `program` on PATH, else in one of `extra`.
pub fn find_program(program: &str, extra: &[PathBuf]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path).chain(extra.iter().cloned()).map(|dir| dir.join(program)).find(|p| p.is_file())
}

fn on_path(program: &str) -> bool {
    find_program(program, &[]).is_some()
}

fn rustup_has(triple: &str) -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| l.trim() == triple))
}

/// The std sources `-Zbuild-std` needs, where Debian's rust-web-src puts them.
fn debian_std_sources() -> bool {
    Path::new(DEBIAN_RUSTC).is_file() && Path::new(DEBIAN_CARGO).is_file() && Path::new("/usr/lib/rustlib/src/rust/library/std").is_dir()
}

/// The toolchain that builds `p` here, or why there is none.
pub fn toolchain(p: &Platform, host: &str, root: &Path) -> Result<Toolchain, String> {
    if p.triple == host {
        return Ok(Toolchain::Host);
    }
    if let Some(linker) = p.linker.filter(|l| !on_path(l)) {
        return Err(format!("no linker {linker} ({SETUP_HINT})"));
    }
    if p.is_apple() {
        crate::macos::tools(root)?;
        return if debian_std_sources() { Ok(Toolchain::Zig) } else { Err(format!("no Rust std sources for -Zbuild-std ({SETUP_HINT})")) };
    }
    if rustup_has(p.triple) {
        Ok(Toolchain::Rustup)
    } else if debian_std_sources() {
        Ok(Toolchain::DebianBuildStd)
    } else {
        Err(format!("no Rust std for {} (rustup target add {0}, or {SETUP_HINT})", p.triple))
    }
}

/// The cargo command that builds the library for `p` with `tc` (not
/// macOS: `crate::macos::build` makes that one).
pub fn build_command(p: &Platform, tc: &Toolchain) -> Command {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = match tc {
        Toolchain::DebianBuildStd => debian_cargo(DEBIAN_CARGO),
        _ => Command::new(cargo),
    };
    cmd.args(["build", "--release", "--lib", "-p", "ehsa"]);
    // The library must serve the models this build-fmu packages.
    if cfg!(feature = "sixth-model") {
        cmd.args(["--features", "sixth-model"]);
    }
    if !matches!(tc, Toolchain::Host) {
        cmd.args(["--target", p.triple]);
    }
    if matches!(tc, Toolchain::DebianBuildStd) {
        cmd.arg("-Zbuild-std=std,panic_unwind");
    }
    if let Some(linker) = p.linker {
        cmd.env(format!("CARGO_TARGET_{}_LINKER", p.triple.to_uppercase().replace('-', "_")), linker);
    }
    cmd
}

/// A cargo run with Debian's rustc.
fn debian_cargo(program: &str) -> Command {
    let mut c = Command::new(program);
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut dirs = vec![PathBuf::from("/usr/bin")];
    dirs.extend(std::env::split_paths(&path));
    c.env("PATH", std::env::join_paths(dirs).expect("PATH entries are valid"))
        .env("RUSTC", DEBIAN_RUSTC)
        .env("RUSTC_BOOTSTRAP", "1")
        .env_remove("RUSTUP_TOOLCHAIN");
    c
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

    fn by_name(name: &str) -> &'static Platform {
        PLATFORMS.iter().find(|p| p.name == name).unwrap()
    }

    #[test]
    fn folders_and_names_come_from_the_target() {
        let cases = [
            ("linux64", "linux64", "libehsa.so", ".so"),
            ("win64", "win64", "ehsa.dll", ".dll"),
            ("aarch64-linux", "linux64", "libehsa.so", ".so"),
            ("darwin64", "darwin64", "libehsa.dylib", ".dylib"),
        ];
        for (name, folder, artifact, suffix) in cases {
            let p = by_name(name);
            assert_eq!((p.fmi2_folder(), p.artifact(), p.suffix()), (folder, artifact, suffix), "{name}");
        }
    }

    #[test]
    fn every_platform_has_its_fmi3_tuples() {
        let tuples: Vec<_> = PLATFORMS.iter().map(|p| p.fmi3_tuples()).collect();
        let expected: [&[&str]; 4] = [&["x86_64-linux"], &["x86_64-windows"], &["aarch64-linux"], &["x86_64-darwin", "aarch64-darwin"]];
        assert_eq!(tuples, expected);
    }

    #[test]
    fn only_aarch64_has_an_archive_of_its_own_and_only_macos_is_opt_in() {
        let separate: Vec<_> = PLATFORMS.iter().filter(|p| p.archive != Archive::Main).map(|p| p.name).collect();
        assert_eq!(separate, ["aarch64-linux"]);
        let opt_in: Vec<_> = PLATFORMS.iter().filter(|p| p.opt_in).map(|p| p.name).collect();
        assert_eq!(opt_in, ["darwin64"]);
    }

    #[test]
    fn a_cross_build_names_its_target_and_linker() {
        let p = by_name("win64");
        let cmd = build_command(p, &Toolchain::DebianBuildStd);
        let args: Vec<_> = cmd.get_args().map(|a| a.to_string_lossy().into_owned()).collect();
        assert!(args.windows(2).any(|w| w == ["--target", "x86_64-pc-windows-gnu"]), "{args:?}");
        assert!(args.iter().any(|a| a == "-Zbuild-std=std,panic_unwind"), "{args:?}");
        let linker = cmd.get_envs().find(|(k, _)| *k == "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER");
        assert_eq!(linker.and_then(|(_, v)| v).and_then(|v| v.to_str()), Some("x86_64-w64-mingw32-gcc"));
    }
}
