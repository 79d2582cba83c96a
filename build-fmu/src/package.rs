//! The .fmu archive: modelDescription.xml, one binary per platform folder,
//! the documentation and the icon; and the manifest of the binaries packaged.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use ehsa::registry::ModelEntry;
use model_description::FmiVersion;
use sha2::{Digest, Sha256};
use zip::write::SimpleFileOptions;

use crate::icon::Icon;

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

/// What an archive carries besides its description and binaries: the
/// documentation and the icon, made once per model for all its archives.
pub struct Documentation {
    index_html: String,
    /// `docs/models/<module>.md`, if the model has one.
    model_md: Option<String>,
    icon: Icon,
    icon_png: Vec<u8>,
}

impl Documentation {
    /// The documentation of `entry`, from `docs/models/` under `root` and
    /// from runs of the model (its figures).
    pub fn of(entry: &ModelEntry, root: &Path) -> Result<Documentation, String> {
        let path = root.join("docs/models").join(format!("{}.md", entry.module));
        let model_md = match std::fs::read_to_string(&path) {
            Ok(md) => Some(md),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
        };
        let icon = Icon::of(entry.module);
        let figures = crate::figures::html(entry)?;
        let parts = crate::docs::Parts { model_doc: model_md.as_deref(), figures: figures.as_deref(), icon_svg: &icon.svg() };
        let index_html = crate::docs::index_html(entry, &(entry.variables)(), &parts);
        Ok(Documentation { index_html, model_md, icon, icon_png: icon.png()? })
    }

    /// The archive members, by name: the icon where standard `version`
    /// looks for it (FMI 3.0 also takes the SVG; its terminalsAndIcons.xml
    /// is optional and left out: the FMU has no terminals, and without
    /// one the icon fills the default coordinate system).
    fn files(&self, version: FmiVersion) -> Vec<(String, Vec<u8>)> {
        let mut files = vec![("documentation/index.html".to_string(), self.index_html.clone().into_bytes())];
        if let Some(md) = &self.model_md {
            files.push(("documentation/model.md".into(), md.clone().into_bytes()));
        }
        match version {
            FmiVersion::V2 => files.push(("model.png".into(), self.icon_png.clone())),
            FmiVersion::V3 => files.extend([
                ("terminalsAndIcons/icon.png".into(), self.icon_png.clone()),
                ("terminalsAndIcons/icon.svg".into(), self.icon.svg().into_bytes()),
            ]),
        }
        files
    }
}

/// Write `<out>/<id>.fmu`, an FMU of standard `version`, holding every
/// binary of `binaries` in that standard's platform folders, the model's
/// documentation and its icon; returns its path and what it packaged.
pub fn write_fmu(
    entry: &ModelEntry,
    documentation: &Documentation,
    version: FmiVersion,
    binaries: &[&Binary],
    out: &Path,
) -> Result<(PathBuf, Vec<Packaged>), String> {
    let guid = entry.guid();
    let variables = (entry.variables)();
    let xml = model_description::write_xml(&entry.model_info(guid), &variables, version);
    let mut files: Vec<(String, Vec<u8>)> = vec![("modelDescription.xml".into(), xml.into_bytes())];
    files.extend(documentation.files(version));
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

/// (file name, SHA-256) of every `.ssp` in `dir`, sorted by name.
pub fn packages(dir: &Path) -> Result<Vec<(String, String)>, String> {
    let mut found = Vec::new();
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(found),
        Err(e) => return Err(format!("cannot read {}: {e}", dir.display())),
    };
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        if path.extension().is_some_and(|e| e == "ssp") {
            let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            found.push((path.file_name().unwrap_or_default().to_string_lossy().into_owned(), sha256_hex(&bytes)));
        }
    }
    found.sort();
    Ok(found)
}

/// The manifest's text: a comment, `sources <sha256>` (of the sources the
/// libraries were built from, [`sources_sha256`]), one line per SSP package,
/// `ssp <sha256> <file>`, then one line per binary,
/// `<sha256> <platform> <archive> <member> <library>`, the archive relative
/// to `out` with `/` separators, the library's path last (it may hold spaces).
pub fn manifest(out: &Path, sources: &str, packaged: &[Packaged], packages: &[(String, String)]) -> String {
    let mut text = format!(
        "# build-fmu: every binary and SSP package the last run wrote, checked by tests/fmu_binaries.rs\n\
         # ssp <sha256> <package in ssp/>; <sha256> <platform> <archive in this folder> <member> <library it was read from>\n\
         sources {sources}\n"
    );
    for (name, sha256) in packages {
        text += &format!("ssp {sha256} {name}\n");
    }
    for p in packaged {
        let archive = p.archive.strip_prefix(out).unwrap_or(&p.archive);
        let archive: Vec<_> = archive.components().map(|c| c.as_os_str().to_string_lossy()).collect();
        text += &format!("{} {} {} {} {}\n", p.sha256, p.platform, archive.join("/"), p.member, p.library.display());
    }
    text
}

#[cfg(test)]
mod tests {
    use model_description::FmiVersion;

    use super::Documentation;

    fn names(doc: &Documentation, version: FmiVersion) -> Vec<String> {
        doc.files(version).into_iter().map(|(name, _)| name).collect()
    }

    /// The page is the Markdown reference rendered, with the icon and the
    /// two figures inline; the icon sits where each standard looks for it.
    #[test]
    fn an_absorber_ships_its_rendered_reference_figures_and_icon() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let entry = ehsa::registry::by_identifier("RackPinionEHSA").unwrap();
        let doc = Documentation::of(entry, root).unwrap();
        let md = std::fs::read_to_string(root.join("docs/models/rack_pinion.md")).unwrap();
        assert_eq!(doc.model_md.as_deref(), Some(md.as_str()));
        let html = &doc.index_html;
        assert!(html.contains("<h2>Rack-pinion absorber (RackPinionEHSA)</h2>") && html.contains("<h3>3. Parameters</h3>"));
        assert!(html.contains("<td>calibrated (3.1)</td>"), "the Markdown tables are rendered");
        assert!(html.contains("<h2>Interface common to every EHSA FMU</h2>"));
        assert_eq!(html.matches("<svg").count(), 3, "icon and two figures");
        assert_eq!(names(&doc, FmiVersion::V2), ["documentation/index.html", "documentation/model.md", "model.png"]);
        let fmi3 = names(&doc, FmiVersion::V3);
        assert_eq!(fmi3[2..], ["terminalsAndIcons/icon.png", "terminalsAndIcons/icon.svg"]);
    }

    /// A model without a reference document still packages, with a
    /// paragraph saying so in its place and no model.md.
    #[test]
    fn a_model_without_a_reference_document_still_packages() {
        let root = std::env::temp_dir().join(format!("build-fmu-nodoc-{}", std::process::id()));
        let entry = ehsa::registry::by_identifier("QuarterCar").unwrap();
        let doc = Documentation::of(entry, &root).unwrap();
        assert!(doc.model_md.is_none() && doc.index_html.contains("No reference document ships with this model"));
        assert!(doc.index_html.contains("<h2>Interface</h2>"), "the system's interface paragraph");
        assert_eq!(names(&doc, FmiVersion::V2), ["documentation/index.html", "model.png"]);
    }
}
