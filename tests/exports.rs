//! Every binary inside every built FMU (dist/*.fmu, the separate aarch64
//! archives and the FMI 3.0 archives in dist/fmi3) exports exactly the 44
//! FMI 2.0 and the 75 FMI 3.0 functions (one library serves both
//! standards, whose function names differ) and imports only system
//! libraries. Each format is read with its own tool: `readelf`
//! for ELF, the mingw `objdump -p` for PE, `llvm-nm` for Mach-O. Needs the
//! FMUs (`cargo run --release -p build-fmu`), which the test command builds
//! first. A macOS binary (`-- --macos`) is checked too: both slices, and
//! their deployment target. The platforms every FMU must carry are EHSA_PLATFORMS
//! (default "linux64 win64 aarch64-linux"; "linux64" after `--host-only`).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use ehsa::registry;

/// The 44 functions of fmi2Functions.h: 25 common, 10 Model Exchange, 9
/// Co-Simulation.
const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The 75 functions of fmi3Functions.h.
const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Shared libraries an ELF binary may need: the C runtime only.
const ELF_SYSTEM_LIBS: [&str; 4] = ["libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux"];

/// DLLs the Windows binary imports, all part of Windows 10 and later.
/// Rust's std links them: bcryptprimitives.dll for `ProcessPrng` (random
/// hash keys; Windows 10+), userenv and ws2_32 for parts of std the FMU
/// never calls. libgcc and winpthread are linked in statically.
const PE_SYSTEM_DLLS: [&str; 7] =
    ["api-ms-win-core-synch-l1-2-0.dll", "bcryptprimitives.dll", "kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll"];

/// macOS libraries the dylib may link.
const MACHO_SYSTEM_LIBS: [&str; 1] = ["/usr/lib/libSystem.B.dylib"];

fn dist() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist")
}

fn required_platforms() -> Vec<String> {
    let list = std::env::var("EHSA_PLATFORMS").unwrap_or_else(|_| "linux64 win64 aarch64-linux".into());
    list.split_whitespace().map(String::from).collect()
}

fn run(cmd: &str, args: &[&str]) -> String {
    let out = Command::new(cmd).args(args).output().unwrap_or_else(|e| panic!("cannot run {cmd}: {e}"));
    assert!(out.status.success(), "{cmd} {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Every `binaries/...` entry of one archive, written out to `dir`.
fn binaries(fmu: &Path, dir: &Path) -> Vec<(String, PathBuf)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().filter(|n| n.starts_with("binaries/")).map(String::from).collect();
    names
        .into_iter()
        .map(|name| {
            let mut bytes = Vec::new();
            zip.by_name(&name).unwrap().read_to_end(&mut bytes).unwrap();
            let path = dir.join(name.replace('/', "_"));
            std::fs::write(&path, bytes).unwrap();
            (name, path)
        })
        .collect()
}

enum Format {
    Elf,
    Pe,
    MachO,
}

fn format_of(path: &Path) -> Format {
    let head = std::fs::read(path).unwrap();
    match head.get(..4) {
        Some([0x7f, b'E', b'L', b'F']) => Format::Elf,
        Some([b'M', b'Z', ..]) => Format::Pe,
        Some([0xca, 0xfe, 0xba, 0xbe] | [0xcf, 0xfa, 0xed, 0xfe]) => Format::MachO,
        other => panic!("{}: unknown binary format {other:?}", path.display()),
    }
}

/// Whether an exported name is an FMI function of either standard.
fn is_fmi(name: &str) -> bool {
    name.starts_with("fmi2") || name.starts_with("fmi3")
}

/// (exported FMI functions, other exported functions, imported libraries).
type Interface = (Vec<String>, Vec<String>, Vec<String>);

fn elf_interface(path: &str) -> Interface {
    let (mut fmi, mut other) = (Vec::new(), Vec::new());
    // readelf reads any architecture's ELF; columns: Num Value Size Type Bind Vis Ndx Name.
    for l in run("readelf", &["-W", "--dyn-syms", path]).lines() {
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() >= 8 && f[3] == "FUNC" && f[4] == "GLOBAL" && f[6] != "UND" {
            let name = f[7].split('@').next().unwrap().to_string();
            if is_fmi(&name) {
                fmi.push(name)
            } else {
                other.push(name)
            }
        }
    }
    let needed = run("readelf", &["-W", "-d", path])
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| Some(l.split('[').nth(1)?.trim_end_matches(']').to_string()))
        .collect();
    (fmi, other, needed)
}

fn pe_interface(path: &str) -> Interface {
    let dump = run("x86_64-w64-mingw32-objdump", &["-p", path]);
    let (mut fmi, mut other, mut imports) = (Vec::new(), Vec::new(), Vec::new());
    let mut in_exports = false;
    for l in dump.lines() {
        if l.starts_with("[Ordinal/Name Pointer] Table") {
            in_exports = true;
        } else if in_exports {
            // Rows look like "\t[   0] fmi2CancelStep"; a blank line ends the table.
            match l.trim().split_once(']') {
                Some((_, name)) => {
                    let name = name.trim().to_string();
                    if is_fmi(&name) {
                        fmi.push(name)
                    } else {
                        other.push(name)
                    }
                }
                None => in_exports = false,
            }
        }
        if let Some(dll) = l.trim().strip_prefix("DLL Name: ") {
            imports.push(dll.to_ascii_lowercase());
        }
    }
    (fmi, other, imports)
}

/// Symbols zig's linker defines in every dylib it makes (the Mach-O header
/// and the DSO handle): data, not functions a host could call.
const MACHO_LINKER_SYMBOLS: [&str; 2] = ["__dso_handle", "_mh_dylib_header"];

/// The x86_64 slice's interface; the arm64 slice must export the same.
fn macho_interface(path: &str) -> Interface {
    let exports = |arch: &str| -> Vec<String> {
        let listing = run("llvm-nm-14", &["--extern-only", "--defined-only", "-j", "--arch", arch, path]);
        // Mach-O C symbols carry one leading underscore.
        let mut names: Vec<String> = listing.lines().map(|n| n.trim().strip_prefix('_').unwrap_or(n).to_string()).collect();
        names.retain(|n| !MACHO_LINKER_SYMBOLS.contains(&n.as_str()));
        names.sort_unstable();
        names
    };
    let (x86, arm) = (exports("x86_64"), exports("arm64"));
    assert_eq!(x86, arm, "{path}: the two slices export different symbols");
    let (fmi, other) = x86.into_iter().partition(|n| is_fmi(n));
    let libs = run("llvm-objdump-14", &["--macho", "--dylibs-used", "--arch", "x86_64", path])
        .lines()
        .skip(1)
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .filter(|l| l != "@rpath/libehsa.dylib") // its own install name
        .collect();
    (fmi, other, libs)
}

/// The minimum macOS version of each slice (LC_BUILD_VERSION `minos`).
fn macho_min_os(path: &str) -> Vec<String> {
    let dump = run("llvm-objdump-14", &["--macho", "--private-headers", "--arch", "all", path]);
    dump.lines().filter_map(|l| l.trim().strip_prefix("minos ").map(|v| v.trim().to_string())).collect()
}

/// The FMI 3.0 platform tuple of a platform name (macOS: its x86_64 slice's).
fn fmi3_tuple(platform: &str) -> &'static str {
    match platform {
        "linux64" => "x86_64-linux",
        "win64" => "x86_64-windows",
        "aarch64-linux" => "aarch64-linux",
        "darwin64" => "x86_64-darwin",
        other => panic!("EHSA_PLATFORMS: unknown platform {other}"),
    }
}

/// Every binary of every archive: (archive, entry in it, file on disk).
fn every_binary(dir: &Path) -> Vec<(PathBuf, String, PathBuf)> {
    let mut archives = Vec::new();
    for entry in registry::all() {
        archives.push(dist().join(format!("{}.fmu", entry.identifier)));
        archives.push(dist().join("aarch64-linux").join(format!("{}.fmu", entry.identifier)));
        archives.push(dist().join("fmi3").join(format!("{}.fmu", entry.identifier)));
    }
    let required = required_platforms();
    let mut out = Vec::new();
    for fmu in archives {
        let aarch64 = fmu.parent().unwrap().ends_with("aarch64-linux");
        let fmi3 = fmu.parent().unwrap().ends_with("fmi3");
        let wanted: Vec<&str> = if fmi3 {
            required.iter().map(|p| fmi3_tuple(p)).collect()
        } else if aarch64 {
            if required.iter().any(|p| p == "aarch64-linux") {
                vec!["linux64"]
            } else {
                vec![]
            }
        } else {
            required.iter().filter(|p| p.as_str() != "aarch64-linux").map(String::as_str).collect()
        };
        if wanted.is_empty() && !fmu.exists() {
            continue;
        }
        assert!(fmu.exists(), "{} missing: run `cargo run --release -p build-fmu`", fmu.display());
        let sub = dir.join(if fmi3 {
            "fmi3"
        } else if aarch64 {
            "aarch64"
        } else {
            "main"
        });
        std::fs::create_dir_all(&sub).unwrap();
        let found = binaries(&fmu, &sub);
        for folder in wanted {
            assert!(found.iter().any(|(n, _)| n.starts_with(&format!("binaries/{folder}/"))), "{} has no {folder}", fmu.display());
        }
        out.extend(found.into_iter().map(|(name, path)| (fmu.clone(), name, path)));
    }
    out
}

#[test]
fn every_binary_exports_exactly_the_fmi2_and_fmi3_functions_and_imports_only_system_libraries() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exports");
    let _ = std::fs::remove_dir_all(&dir);
    let mut expected: Vec<String> = FMI2_FUNCTIONS.iter().chain(&FMI3_FUNCTIONS).map(|s| s.to_string()).collect();
    expected.sort_unstable();
    let found = every_binary(&dir);
    assert!(!found.is_empty());
    for (fmu, name, path) in found {
        let file = path.to_str().unwrap();
        let (mut fmi, other, imports) = match format_of(&path) {
            Format::Elf => elf_interface(file),
            Format::Pe => pe_interface(file),
            Format::MachO => macho_interface(file),
        };
        let at = format!("{} {name}", fmu.display());
        fmi.sort_unstable();
        assert_eq!(fmi, expected, "{at}: FMI exports");
        assert!(other.is_empty(), "{at}: exports beyond FMI: {other:?}");
        let allowed: &[&str] = match format_of(&path) {
            Format::Elf => &ELF_SYSTEM_LIBS,
            Format::Pe => &PE_SYSTEM_DLLS,
            Format::MachO => &MACHO_SYSTEM_LIBS,
        };
        for lib in &imports {
            assert!(allowed.iter().any(|a| lib.starts_with(a)), "{at}: imports {lib}, not a system library");
        }
        assert!(!imports.is_empty(), "{at}: no imports read (tool output changed?)");
        if let Format::MachO = format_of(&path) {
            // Without MACOSX_DEPLOYMENT_TARGET the dylib would need macOS 15.
            assert_eq!(macho_min_os(file), ["11.0", "11.0"], "{at}: deployment target of the two slices");
        }
    }
}
