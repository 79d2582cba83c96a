//! The FMUs laid out as the FMI Cross-Check Rules (version 4.1; the
//! compatibility information fmi-standard.org's tools page links) ask an
//! exporting tool to publish them, in `<out>/cross-check/`:
//! `fmus/<FMI version>/<type>/<platform>/<tool>/<tool version>/<id>/` with
//! `<id>.fmu` (a copy of the archive this run wrote), `<id>_in.csv`,
//! `<id>_ref.csv` and `<id>_ref.opt` (copies of the repository's
//! `cross-check/<id>/`, for Model Exchange `cross-check/me/<id>/`) and a README.md; beside `fmus/`, a README.md on the
//! layout and `importers.md`. The rules' `results/` (an importer's `passed`
//! files) is written by the run of the import,
//! `tests/python/test_cross_check.py`: this removes it, as it vouches for
//! the FMUs of an earlier run.

mod importers;
mod readme;

use std::path::Path;

use ehsa::registry::{self, ModelEntry};

use crate::package::Packaged;

/// The layout's folder under the output folder, and the repository's
/// folder of references (one folder per model).
const DIR: &str = "cross-check";

/// One `fmus/` folder of the rules: FMI version, type and platform. It
/// holds the FMI 2.0 archive with the binary built for `platform` in
/// `binaries/<platform>/` (FMI 2.0's folder names are the rules' names).
pub struct Variant {
    pub fmi: &'static str,
    pub kind: &'static str,
    pub platform: &'static str,
}

/// The folders the rules have and the test command checks against the
/// references: both interfaces of the same archives. Left out, and said so
/// in the layout's README: darwin64 (never run), aarch64 Linux and FMI 3.0
/// (the rules have no folder for them).
const VARIANTS: &[Variant] = &[
    Variant { fmi: "2.0", kind: "cs", platform: "linux64" },
    Variant { fmi: "2.0", kind: "cs", platform: "win64" },
    Variant { fmi: "2.0", kind: "me", platform: "linux64" },
    Variant { fmi: "2.0", kind: "me", platform: "win64" },
];

/// The repository's references of model `id` for the rules' type `kind`:
/// `cross-check/<id>/` (Co-Simulation), `cross-check/me/<id>/`.
fn references(root: &Path, kind: &str, id: &str) -> std::path::PathBuf {
    match kind {
        "me" => root.join(DIR).join("me").join(id),
        _ => root.join(DIR).join(id),
    }
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn copy(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::copy(from, to).map(drop).map_err(|e| format!("cannot copy {} to {}: {e}", from.display(), to.display()))
}

/// The exporting tool, as the FMUs' `generationTool` names it (`ehsa
/// build-fmu 0.1.0`); its folder names are the first word and the version.
struct Tool {
    generation_tool: String,
    name: String,
    version: String,
}

impl Tool {
    fn of(entry: &ModelEntry) -> Tool {
        let generation_tool = entry.model_info(entry.guid()).generation_tool.to_string();
        let name = generation_tool.split(' ').next().unwrap_or_default().to_string();
        let version = generation_tool.rsplit(' ').next().unwrap_or_default().to_string();
        Tool { generation_tool, name, version }
    }
}

/// Write model `entry`'s folder of `variant` under `fmus`, its FMU the
/// archive `row` packaged; its path relative to `fmus`' parent.
fn write_model(
    fmus: &Path,
    root: &Path,
    tool: &Tool,
    variant: &Variant,
    entry: &ModelEntry,
    row: &Packaged,
) -> Result<Option<String>, String> {
    let id = entry.identifier;
    let refs = references(root, variant.kind, id);
    let file = |suffix: &str| format!("{id}{suffix}");
    if !refs.join(file("_ref.csv")).is_file() {
        println!("build-fmu: {id} ({}) left out of the cross-check layout: no {}", variant.kind, refs.join(file("_ref.csv")).display());
        return Ok(None);
    }
    let rel = [variant.fmi, variant.kind, variant.platform, &tool.name, &tool.version, id].join("/");
    let folder = fmus.join(&rel);
    std::fs::create_dir_all(&folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
    copy(&row.archive, &folder.join(file(".fmu")))?;
    let has_input = refs.join(file("_in.csv")).is_file();
    for suffix in ["_ref.csv", "_ref.opt"].into_iter().chain(has_input.then_some("_in.csv")) {
        copy(&refs.join(file(suffix)), &folder.join(file(suffix)))?;
    }
    let header = |suffix: &str| read(&refs.join(file(suffix))).map(|t| t.lines().next().unwrap_or_default().to_string());
    let in_header = if has_input { Some(header("_in.csv")?) } else { None };
    let text = readme::model(&readme::Model {
        entry,
        variant,
        member: &row.member,
        generation_tool: &tool.generation_tool,
        opt: &read(&refs.join(file("_ref.opt")))?,
        in_header: in_header.as_deref(),
        ref_header: &header("_ref.csv")?,
        tolerance: &readme::script_tolerance(root)?,
    });
    let path = folder.join("README.md");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(Some(format!("fmus/{rel}")))
}

/// The FMI 2.0 archive of `variant.platform` for each model, among the
/// binaries this run packaged.
fn archives<'a>(variant: &Variant, packaged: &'a [Packaged]) -> Vec<(&'static ModelEntry, &'a Packaged)> {
    let folder = format!("binaries/{}/", variant.platform);
    let rows = packaged.iter().filter(|p| p.platform == variant.platform && p.member.starts_with(&folder));
    rows.filter_map(|p| Some((registry::by_identifier(&p.archive.file_stem()?.to_string_lossy())?, p))).collect()
}

/// Remove what an earlier run wrote to `dir`: its `fmus/` and `results/`.
fn clear(dir: &Path) -> Result<(), String> {
    for sub in ["fmus", "results"] {
        let path = dir.join(sub);
        if path.exists() {
            std::fs::remove_dir_all(&path).map_err(|e| format!("cannot remove {}: {e}", path.display()))?;
        }
    }
    Ok(())
}

/// Write the layout of the FMI 2.0 archives in `packaged` to `<out>/cross-check/`.
pub fn write(out: &Path, root: &Path, packaged: &[Packaged]) -> Result<(), String> {
    let dir = out.join(DIR);
    let same = |a: &Path, b: &Path| a.canonicalize().ok().is_some_and(|a| b.canonicalize().ok() == Some(a));
    if same(&dir, &root.join(DIR)) {
        return Err(format!("{} is the repository's references folder: choose another --out", dir.display()));
    }
    clear(&dir)?;
    let tool = Tool::of(registry::all().next().ok_or("the registry has no model")?);
    let mut folders = Vec::new();
    for variant in VARIANTS {
        for (entry, row) in archives(variant, packaged) {
            folders.extend(write_model(&dir.join("fmus"), root, &tool, variant, entry, row)?);
        }
    }
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for (name, text) in [("README.md", readme::top(&folders, &tool.generation_tool)), ("importers.md", importers::markdown(root)?)] {
        std::fs::write(dir.join(name), text).map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))?;
    }
    println!("wrote {} ({} FMU folders, README.md, importers.md)", dir.display(), folders.len());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn row(platform: &'static str, archive: &str, member: &str) -> Packaged {
        let archive = PathBuf::from(archive);
        Packaged { platform, archive, member: member.into(), sha256: String::new(), library: PathBuf::new() }
    }

    #[test]
    fn a_folder_takes_the_fmi2_archive_of_its_own_platform_only() {
        let packaged = [
            row("linux64", "dist/CableEHSA.fmu", "binaries/linux64/CableEHSA.so"),
            row("win64", "dist/CableEHSA.fmu", "binaries/win64/CableEHSA.dll"),
            row("aarch64-linux", "dist/aarch64-linux/CableEHSA.fmu", "binaries/linux64/CableEHSA.so"),
            row("linux64", "dist/fmi3/CableEHSA.fmu", "binaries/x86_64-linux/CableEHSA.so"),
            row("linux64", "dist/NoSuchModel.fmu", "binaries/linux64/NoSuchModel.so"),
        ];
        let linux: Vec<_> = archives(&VARIANTS[0], &packaged).into_iter().map(|(e, p)| (e.identifier, p.archive.clone())).collect();
        assert_eq!(linux, [("CableEHSA", PathBuf::from("dist/CableEHSA.fmu"))]);
        let win = archives(&VARIANTS[1], &packaged);
        assert_eq!(win.len(), 1);
        assert_eq!(win[0].1.member, "binaries/win64/CableEHSA.dll");
    }

    fn workspace() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
    }

    #[test]
    fn each_folder_holds_the_fmu_the_references_and_a_readme_and_old_results_go() {
        let root = workspace();
        let out = std::env::temp_dir().join(format!("build-fmu-compat-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let old = out.join("cross-check/results/2.0/cs/linux64/FMPy/0/ehsa/0/CableEHSA");
        std::fs::create_dir_all(&old).unwrap();
        std::fs::write(old.join("passed"), "").unwrap();
        std::fs::write(out.join("CableEHSA.fmu"), b"the archive's bytes").unwrap();
        let packaged = [row("linux64", out.join("CableEHSA.fmu").to_str().unwrap(), "binaries/linux64/CableEHSA.so")];
        write(&out, &root, &packaged).unwrap();

        let rel = format!("fmus/2.0/cs/linux64/ehsa/{}/CableEHSA", env!("CARGO_PKG_VERSION"));
        let folder = out.join("cross-check").join(&rel);
        let bytes = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!(bytes(folder.join("CableEHSA.fmu")), b"the archive's bytes");
        for f in ["CableEHSA_in.csv", "CableEHSA_ref.csv", "CableEHSA_ref.opt"] {
            assert_eq!(bytes(folder.join(f)), bytes(root.join("cross-check/CableEHSA").join(f)), "{f}");
        }
        let readme = String::from_utf8(bytes(folder.join("README.md"))).unwrap();
        let opt = String::from_utf8(bytes(root.join("cross-check/CableEHSA/CableEHSA_ref.opt"))).unwrap();
        assert!(opt.lines().all(|l| readme.contains(&format!("    {l}\n"))), "the .opt is quoted:\n{readme}");
        assert!(readme.contains("`\"time\",\"v\",\"R_load\"`") && readme.contains("`binaries/linux64/CableEHSA.so`"), "{readme}");
        assert!(!out.join("cross-check/results").exists(), "the results of an earlier build are removed");
        let top = String::from_utf8(bytes(out.join("cross-check/README.md"))).unwrap();
        assert!(top.contains(&format!("- `{rel}/`")), "{top}");
        assert!(out.join("cross-check/importers.md").is_file());
        assert!(!out.join("cross-check/fmus/2.0/cs/win64").exists(), "no win64 archive was packaged");
        std::fs::remove_dir_all(&out).unwrap();
    }

    #[test]
    fn the_references_folder_of_the_repository_is_never_the_output() {
        let root = workspace();
        let err = write(&root, &root, &[]).unwrap_err();
        assert!(err.contains("references folder"), "{err}");
        assert!(root.join(DIR).join("CableEHSA/CableEHSA_ref.csv").is_file(), "the references are left alone");
    }
}
