//! The .fmu archive: modelDescription.xml, one binary per platform folder,
//! and the documentation.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use ehsa::registry::ModelEntry;
use zip::write::SimpleFileOptions;

/// A built library and where it goes in an archive.
pub struct Binary {
    /// FMI 2.0 platform folder under `binaries/`.
    pub folder: &'static str,
    /// File suffix of the binary (`.so`, `.dll`, `.dylib`).
    pub suffix: &'static str,
    pub library: PathBuf,
}

/// Write `<out>/<id>.fmu` holding every binary of `binaries`.
pub fn write_fmu(entry: &ModelEntry, binaries: &[&Binary], out: &Path) -> Result<PathBuf, String> {
    let guid = entry.guid();
    let variables = (entry.variables)();
    let xml = model_description::write_xml(&entry.model_info(&guid), &variables);
    let html = crate::docs::index_html(entry, &variables);
    let mut files: Vec<(String, Vec<u8>)> =
        vec![("modelDescription.xml".into(), xml.into_bytes()), ("documentation/index.html".into(), html.into_bytes())];
    for b in binaries {
        let bytes = std::fs::read(&b.library).map_err(|e| format!("cannot read {}: {e}", b.library.display()))?;
        files.push((format!("binaries/{}/{}{}", b.folder, entry.identifier, b.suffix), bytes));
    }

    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let path = out.join(format!("{}.fmu", entry.identifier));
    let file = File::create(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in files {
        zip.start_file(name, opts).map_err(|e| format!("zip: {e}"))?;
        zip.write_all(&bytes).map_err(|e| format!("zip: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(path)
}
