//! The opt-in macOS binary: one dylib per architecture, linked by zig
//! (cargo-zigbuild) over a rustc that ships its std sources, with std built
//! from source, then joined into a universal binary. Untested: nothing here
//! can load a Mach-O.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::toolchain::{BuildStd, ZigTools};

/// The architectures of the universal binary, as Rust targets.
const SLICES: [&str; 2] = ["x86_64-apple-darwin", "aarch64-apple-darwin"];

/// One slice's build: a cdylib only (an rlib beside it would export std's
/// `__isOSVersionAtLeast` from the dylib too).
fn slice_command(zigbuild: &Path, triple: &str, rust: &BuildStd) -> Command {
    let mut c = Command::new(zigbuild);
    crate::toolchain::release_profile(&mut c);
    c.args(["rustc", "-Zbuild-std=std,panic_unwind", "--release", "--lib", "-p", "ehsa", "--crate-type", "cdylib"])
        .args(["--target", triple]);
    // cargo-zigbuild runs `python3 -m ziglang` from its own environment.
    let path = std::env::var_os("PATH").unwrap_or_default();
    let dirs = zigbuild.parent().map(Path::to_path_buf).into_iter().chain(std::env::split_paths(&path));
    c.env("PATH", std::env::join_paths(dirs).expect("PATH entries are valid"))
        .env("CARGO", &rust.cargo)
        .env("RUSTC", &rust.rustc)
        .env("RUSTC_BOOTSTRAP", "1")
        // A probe cached without RUSTC_BOOTSTRAP would refuse -Z for good.
        .env("CARGO_CACHE_RUSTC_INFO", "0")
        // Without it the dylib needs macOS 15.
        .env("MACOSX_DEPLOYMENT_TARGET", "11.0")
        // zig's linker ignores exported-symbol lists: without hidden default
        // visibility every Rust symbol (about 1 800) would be exported. The
        // install name would otherwise be this machine's build path.
        .env("RUSTFLAGS", "-Zdefault-visibility=hidden -Clink-arg=-Wl,-install_name,@rpath/libehsa.dylib")
        // Stripping a Mach-O needs rust-objcopy and removes nothing here.
        .env("CARGO_PROFILE_RELEASE_STRIP", "false")
        .env_remove("RUSTUP_TOOLCHAIN");
    c
}

fn run(mut cmd: Command, what: &str) -> Result<(), String> {
    let status = cmd.status().map_err(|e| format!("cannot run {what}: {e}"))?;
    status.success().then_some(()).ok_or(format!("{what} failed"))
}

/// Build both slices and join them; the universal dylib's path.
pub fn build(root: &Path, target_dir: &Path, rust: &BuildStd, tools: &ZigTools) -> Result<PathBuf, String> {
    let ZigTools { zigbuild, lipo } = tools;
    let mut slices = Vec::new();
    for triple in SLICES {
        let mut cmd = slice_command(zigbuild, triple, rust);
        cmd.current_dir(root).env("CARGO_TARGET_DIR", target_dir);
        run(cmd, &format!("the {triple} build"))?;
        slices.push(target_dir.join(triple).join("release").join("libehsa.dylib"));
    }
    let out = target_dir.join("universal2-apple-darwin").join("release");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let universal = out.join("libehsa.dylib");
    let mut cmd = Command::new(lipo);
    cmd.arg("-create").args(&slices).arg("-output").arg(&universal);
    run(cmd, "llvm-lipo")?;
    Ok(universal)
}
