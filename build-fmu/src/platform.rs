//! The platforms an FMU can carry a binary for: the one table of them.
//! Which Rust target builds each, which C compiler links it, where its
//! binary goes in the archives, and how this machine runs its programs.
//! `build-fmu --platforms` prints it for the test scripts, with how this
//! machine runs each, and `build-fmu --cargo PLATFORM ...` runs cargo for
//! it (both in `crate::toolchain`, which finds the tools).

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
    /// How its programs run on this machine (tests, C hosts).
    pub runner: Runner,
}

/// How this machine runs a platform's programs.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Runner {
    Native,
    /// Windows programs under Wine (64-bit).
    Wine,
    /// Under this qemu user-mode emulator, with the target's libc from its C compiler.
    Qemu(&'static str),
    /// Not at all (macOS: nothing here loads a Mach-O).
    None,
}

/// Every platform, the host first. macOS is a universal binary (x86_64 + arm64).
pub const PLATFORMS: &[Platform] = &[
    Platform {
        name: "linux64",
        triple: "x86_64-unknown-linux-gnu",
        archive: Archive::Main,
        linker: None,
        opt_in: false,
        runner: Runner::Native,
    },
    Platform {
        name: "win64",
        triple: "x86_64-pc-windows-gnu",
        archive: Archive::Main,
        linker: Some("x86_64-w64-mingw32-gcc"),
        opt_in: false,
        runner: Runner::Wine,
    },
    Platform {
        name: "aarch64-linux",
        triple: "aarch64-unknown-linux-gnu",
        archive: Archive::Separate("aarch64-linux"),
        linker: Some("aarch64-linux-gnu-gcc"),
        opt_in: false,
        runner: Runner::Qemu("qemu-aarch64-static"),
    },
    Platform {
        name: "darwin64",
        triple: "universal2-apple-darwin",
        archive: Archive::Main,
        linker: None,
        opt_in: true,
        runner: Runner::None,
    },
];

/// The platform called `name`.
pub fn by_name(name: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.name == name)
}

impl Platform {
    fn is_windows(&self) -> bool {
        self.triple.contains("-windows-")
    }

    pub fn is_apple(&self) -> bool {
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

    /// Suffix of its executables (the C hosts).
    pub fn exe_suffix(&self) -> &'static str {
        if self.is_windows() {
            ".exe"
        } else {
            ""
        }
    }

    /// The C compiler that builds its programs: its linker, or the host's `cc`.
    pub fn c_compiler(&self) -> &'static str {
        self.linker.unwrap_or("cc")
    }

    /// The folder of its FMI 2.0 archives under the output folder (`.`: the main one).
    pub fn archive_folder(&self) -> &'static str {
        match self.archive {
            Archive::Main => ".",
            Archive::Separate(folder) => folder,
        }
    }

    /// The triple as cargo's environment variables spell it (`CARGO_TARGET_<THIS>_LINKER`).
    pub fn env_triple(&self) -> String {
        self.triple.to_uppercase().replace('-', "_")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn by_name(name: &str) -> &'static Platform {
        super::by_name(name).unwrap()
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

    /// The scripts take every platform fact from this table: none of them
    /// names a platform's target, C compiler or emulator itself.
    #[test]
    fn the_scripts_repeat_none_of_the_table() {
        let scripts = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts");
        for file in std::fs::read_dir(&scripts).unwrap() {
            let path = file.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            for p in PLATFORMS {
                let qemu = match p.runner {
                    Runner::Qemu(program) => Some(program),
                    _ => None,
                };
                for fact in [Some(p.triple), p.linker, qemu].into_iter().flatten() {
                    assert!(!text.contains(fact), "{} names {fact}: read it from `build-fmu --platforms`", path.display());
                }
            }
        }
    }
}
