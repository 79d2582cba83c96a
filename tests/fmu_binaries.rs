//! The binary inside every FMU is the library just built. The GUID hashes
//! the variable tables, not the code, so it cannot tell; this test can.
//!
//! `build-fmu` writes `dist/build-manifest.txt`: for every binary it packaged,
//! the SHA-256 of the library it read, the platform, the archive and member
//! it went to, and the library's path. Over `dist/*.fmu`,
//! `dist/aarch64-linux/*.fmu` and the FMI 3.0 `dist/fmi3/*.fmu`:
//! - the archives present are exactly those of the manifest (no archive of
//!   an earlier run, no orphan of an old model);
//! - each archive's `binaries/` members are exactly the manifest's, and each
//!   hashes to the manifest's SHA-256 (the archive is the one that run wrote);
//! - a platform's binary is the same bytes in every archive (one library per
//!   platform per run);
//! - the sources the archives were built from (the `sources` line: a
//!   SHA-256 over `src/`, `model-description/`, `build-fmu/`, `Cargo.toml` and
//!   `Cargo.lock`) are the sources now: an FMU packaged before a change to
//!   the code fails.
//!
//! Why not compare with the library `cargo test` builds: it is built with
//! the dev-dependencies' features unified in (typenum's `const-generics`,
//! syn's), which changes the crate hashes and so the bytes. The same sources
//! give other bytes there than in build-fmu's `cargo build --lib`, so the
//! one robust "just built" check is: the archive holds what build-fmu read
//! from cargo's output (the SHA-256 per member), built from these sources.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Read;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

const MANIFEST: &str = "build-manifest.txt";
/// The folders build-fmu writes the separate aarch64 archives and the
/// FMI 3.0 archives to.
const SUBFOLDERS: [&str; 2] = ["aarch64-linux", "fmi3"];

fn dist() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist")
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

struct Row {
    sha256: String,
    platform: String,
}

/// archive (relative to dist, `/`-separated) → member → row.
fn manifest() -> BTreeMap<String, BTreeMap<String, Row>> {
    let path = dist().join(MANIFEST);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}: run `cargo run --release -p build-fmu`", path.display()));
    let mut out: BTreeMap<String, BTreeMap<String, Row>> = BTreeMap::new();
    let skip = |l: &str| l.starts_with('#') || l.starts_with("sources ") || l.starts_with("ssp ") || l.trim().is_empty();
    for line in text.lines().filter(|l| !skip(l)) {
        let f: Vec<&str> = line.splitn(5, ' ').collect();
        let [sha256, platform, archive, member, _library] = f[..] else { panic!("{MANIFEST}: malformed line {line:?}") };
        assert!(sha256.len() == 64 && sha256.bytes().all(|b| b.is_ascii_hexdigit()), "{MANIFEST}: bad hash in {line:?}");
        let row = Row { sha256: sha256.into(), platform: platform.into() };
        let old = out.entry(archive.into()).or_default().insert(member.into(), row);
        assert!(old.is_none(), "{MANIFEST}: {archive} {member} listed twice");
    }
    assert!(!out.is_empty(), "{}: lists no binary", path.display());
    out
}

/// Every `.fmu` in dist and its subfolders, relative to dist.
fn archives_present() -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let subfolders = SUBFOLDERS.iter().map(|s| (dist().join(s), format!("{s}/")));
    for (dir, prefix) in std::iter::once((dist(), String::new())).chain(subfolders) {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            if path.is_file() && path.extension().is_some_and(|e| e == "fmu") {
                found.insert(format!("{prefix}{}", path.file_name().unwrap().to_string_lossy()));
            }
        }
    }
    found
}

/// The SHA-256 of every `binaries/…` member of an archive.
fn member_hashes(archive: &Path) -> BTreeMap<String, String> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().filter(|n| n.starts_with("binaries/") && !n.ends_with('/')).map(String::from).collect();
    names
        .into_iter()
        .map(|name| {
            let mut bytes = Vec::new();
            zip.by_name(&name).unwrap().read_to_end(&mut bytes).unwrap();
            (name, sha256_hex(&bytes))
        })
        .collect()
}

#[test]
fn every_archive_holds_exactly_the_binaries_the_last_build_packaged() {
    let manifest = manifest();
    let listed: BTreeSet<String> = manifest.keys().cloned().collect();
    let present = archives_present();
    assert_eq!(present, listed, "the FMUs in dist/ are not those the last build-fmu run wrote (rerun it)");
    let mut per_platform: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for (archive, rows) in &manifest {
        let got = member_hashes(&dist().join(archive));
        let want: BTreeMap<String, String> = rows.iter().map(|(m, r)| (m.clone(), r.sha256.clone())).collect();
        assert_eq!(got, want, "{archive}: its binaries are not those build-fmu packaged (rerun it)");
        for row in rows.values() {
            per_platform.entry(&row.platform).or_default().insert(&row.sha256);
        }
    }
    for (platform, hashes) in per_platform {
        assert_eq!(hashes.len(), 1, "{platform}: the archives carry {} different libraries", hashes.len());
    }
}

/// The SHA-256 of the sources, as build-fmu's `package::sources_sha256`
/// computes it: every file under these paths (any `target/` skipped), in
/// path order, as its `/`-separated path, a NUL, its length (8 bytes, little
/// endian) and its bytes.
fn sources_sha256() -> String {
    fn walk(root: &Path, rel: &str, files: &mut Vec<String>) {
        let path = root.join(rel);
        if path.is_dir() {
            for entry in std::fs::read_dir(&path).unwrap() {
                let name = entry.unwrap().file_name().to_string_lossy().into_owned();
                if name != "target" {
                    walk(root, &format!("{rel}/{name}"), files);
                }
            }
        } else if path.is_file() {
            files.push(rel.to_string());
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for rel in ["src", "derive", "model-description", "build-fmu", "docs", "Cargo.toml", "Cargo.lock"] {
        walk(root, rel, &mut files);
    }
    files.sort();
    let mut hash = Sha256::new();
    for rel in files {
        let bytes = std::fs::read(root.join(&rel)).unwrap();
        hash.update(rel.as_bytes());
        hash.update([0]);
        hash.update((bytes.len() as u64).to_le_bytes());
        hash.update(&bytes);
    }
    hash.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn the_fmus_were_built_from_the_current_sources() {
    let path = dist().join(MANIFEST);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}: run `cargo run --release -p build-fmu`", path.display()));
    let recorded: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("sources ")).collect();
    assert_eq!(recorded.len(), 1, "{MANIFEST}: one `sources` line expected");
    assert_eq!(
        recorded[0],
        sources_sha256(),
        "the FMUs in dist/ were built from other sources than these (src/, model-description/, build-fmu/, \
         Cargo.toml, Cargo.lock): they are stale, rerun `cargo run --release -p build-fmu`"
    );
}

/// The SSP packages in dist/ssp/ are those the last build wrote, byte for
/// byte, and every FMU inside one is the build's own archive of that name.
#[test]
fn every_ssp_package_is_the_last_builds_and_holds_its_fmus() {
    let text = std::fs::read_to_string(dist().join(MANIFEST)).expect("the manifest: run build-fmu");
    let listed: BTreeMap<String, String> = text
        .lines()
        .filter_map(|l| l.strip_prefix("ssp "))
        .map(|l| {
            let (sha256, name) = l.split_once(' ').expect("ssp <sha256> <file>");
            (name.to_string(), sha256.to_string())
        })
        .collect();
    let dir = dist().join("ssp");
    let present: BTreeMap<String, String> = std::fs::read_dir(&dir)
        .map(|entries| {
            entries
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "ssp"))
                .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), sha256_hex(&std::fs::read(&p).unwrap())))
                .collect()
        })
        .unwrap_or_default();
    assert!(!listed.is_empty(), "the manifest lists no SSP package");
    assert_eq!(present, listed, "dist/ssp/ is not what the last build-fmu run wrote (rerun it)");
    for name in listed.keys() {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(dir.join(name)).unwrap()).unwrap();
        let fmus: Vec<String> = zip.file_names().filter(|n| n.ends_with(".fmu")).map(String::from).collect();
        assert!(fmus.len() >= 2, "{name}: {fmus:?}");
        for member in fmus {
            let mut bytes = Vec::new();
            zip.by_name(&member).unwrap().read_to_end(&mut bytes).unwrap();
            let file = member.rsplit('/').next().unwrap();
            assert!(bytes == std::fs::read(dist().join(file)).unwrap(), "{name}: {member} is not dist/{file}");
        }
    }
}
