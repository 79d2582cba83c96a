//! The .fmu archive: modelDescription.xml, one binary per platform folder,
//! and the documentation; and the manifest of the binaries packaged.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use ehsa::registry::ModelEntry;
use model_description::FmiVersion;
use sha2::{Digest, Sha256};
use zip::write::SimpleFileOptions;

/// File in the output folder that lists every binary the last run packaged
/// (`tests/fmu_binaries.rs` checks each archive against it).
pub const MANIFEST: &str = "build-manifest.txt";

/// A built library and where it goes in an archive.
pub struct Binary {
    /// Platform name (`linux64`, `win64`, `aarch64-linux`, `darwin64`).
    pub platform: &'static str,
    /// FMI 2.0 platform folder under `binaries/`.
    pub folder: &'static str,
    /// FMI 3.0 platform tuples under `binaries/` (two for a universal
    /// macOS binary, which serves both architectures).
    pub tuples: &'static [&'static str],
    /// File suffix of the binary (`.so`, `.dll`, `.dylib`).
    pub suffix: &'static str,
    pub library: PathBuf,
}

/// One binary as packaged: which platform, where in which archive, its
/// SHA-256, and the library it was read from.
pub struct Packaged {
    pub platform: &'static str,
    pub archive: PathBuf,
    pub member: String,
    pub sha256: String,
    pub library: PathBuf,
}

pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// What an archive is built from, relative to the workspace root: the
/// sources of the ehsa library and its derive macro, of model-description
/// and of build-fmu (the XML and the documentation), the model
/// documentation, the manifests and the lock file (`tests/fmu_binaries.rs`
/// lists the same).
pub const SOURCES: [&str; 7] = ["src", "derive", "model-description", "build-fmu", "docs", "Cargo.toml", "Cargo.lock"];

/// SHA-256 over every file of [`SOURCES`] (folders walked, any `target/`
/// skipped), in path order: each file's `/`-separated path, a NUL, its
/// length as 8 little-endian bytes, then its bytes.
pub fn sources_sha256(root: &Path) -> Result<String, String> {
    fn walk(root: &Path, rel: &str, files: &mut Vec<String>) -> Result<(), String> {
        let path = root.join(rel);
        if path.is_dir() {
            let entries = std::fs::read_dir(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            for entry in entries {
                let name = entry.map_err(|e| format!("cannot read {}: {e}", path.display()))?.file_name();
                let name = name.to_string_lossy();
                if name != "target" {
                    walk(root, &format!("{rel}/{name}"), files)?;
                }
            }
        } else if path.is_file() {
            files.push(rel.to_string());
        }
        Ok(())
    }
    let mut files = Vec::new();
    for rel in SOURCES {
        walk(root, rel, &mut files)?;
    }
    files.sort();
    let mut hash = Sha256::new();
    for rel in files {
        let bytes = std::fs::read(root.join(&rel)).map_err(|e| format!("cannot read {rel}: {e}"))?;
        hash.update(rel.as_bytes());
        hash.update([0]);
        hash.update((bytes.len() as u64).to_le_bytes());
        hash.update(&bytes);
    }
    Ok(hash.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Write `<out>/<id>.fmu`, an FMU of standard `version`, holding every
/// binary of `binaries` in that standard's platform folders and the
/// model's documentation (`docs/models/<module>.md` under `root`, as
/// `documentation/model.md`, if the model has one); returns its path and
/// what it packaged.
pub fn write_fmu(
    entry: &ModelEntry,
    version: FmiVersion,
    binaries: &[&Binary],
    root: &Path,
    out: &Path,
) -> Result<(PathBuf, Vec<Packaged>), String> {
    let guid = entry.guid();
    let variables = (entry.variables)();
    let xml = model_description::write_xml(&entry.model_info(&guid), &variables, version);
    let model_doc = std::fs::read(root.join("docs/models").join(format!("{}.md", entry.module))).ok();
    let html = crate::docs::index_html(entry, &variables, model_doc.is_some());
    let mut files: Vec<(String, Vec<u8>)> =
        vec![("modelDescription.xml".into(), xml.into_bytes()), ("documentation/index.html".into(), html.into_bytes())];
    if let Some(doc) = model_doc {
        files.push(("documentation/model.md".into(), doc));
    }
    let path = out.join(format!("{}.fmu", entry.identifier));
    let mut packaged = Vec::new();
    for b in binaries {
        let bytes = std::fs::read(&b.library).map_err(|e| format!("cannot read {}: {e}", b.library.display()))?;
        let folders = match version {
            FmiVersion::V2 => std::slice::from_ref(&b.folder),
            FmiVersion::V3 => b.tuples,
        };
        for folder in folders {
            let member = format!("binaries/{folder}/{}{}", entry.identifier, b.suffix);
            packaged.push(Packaged {
                platform: b.platform,
                archive: path.clone(),
                member: member.clone(),
                sha256: sha256_hex(&bytes),
                library: b.library.clone(),
            });
            files.push((member, bytes.clone()));
        }
    }

    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let file = File::create(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in files {
        zip.start_file(name, opts).map_err(|e| format!("zip: {e}"))?;
        zip.write_all(&bytes).map_err(|e| format!("zip: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok((path, packaged))
}

/// The manifest's text: a comment, `sources <sha256>` (of the sources the
/// libraries were built from, [`sources_sha256`]), then one line per binary,
/// `<sha256> <platform> <archive> <member> <library>`, the archive relative
/// to `out` with `/` separators, the library's path last (it may hold spaces).
pub fn manifest(out: &Path, sources: &str, packaged: &[Packaged]) -> String {
    let mut text = format!(
        "# build-fmu: every binary the last run packaged, checked by tests/fmu_binaries.rs\n\
         # <sha256> <platform> <archive in this folder> <member> <library it was read from>\n\
         sources {sources}\n"
    );
    for p in packaged {
        let archive = p.archive.strip_prefix(out).unwrap_or(&p.archive);
        let archive: Vec<_> = archive.components().map(|c| c.as_os_str().to_string_lossy()).collect();
        text += &format!("{} {} {} {} {}\n", p.sha256, p.platform, archive.join("/"), p.member, p.library.display());
    }
    text
}
