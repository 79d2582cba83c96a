//! `<out>/ssp/<Short><Car>.ssp`: SSP 1.0 archives of every absorber on each
//! car FMU, with named parameter sets, so that a system can be opened in
//! any SSP tool instead of being rebuilt by hand: `<Short>QuarterCar.ssp`
//! (the QuarterCar driving one absorber) and `<Short>FullCar.ssp` (the
//! FullCar driving four, one per corner).
//!
//! Two masters were measured on such archives (fmpy 0.3.32, libcosim 0.0.6)
//! and each reads parameters differently, so every set is written in
//! several files, two ways, with the same values:
//! - `resources/<Set>.ssv`, full names (`absorber.R_load`), bound at system
//!   level: what the standard describes and what fmpy's `parameter_set=`
//!   takes;
//! - `resources/<Set>_<component>.ssv`, names relative to the component,
//!   each the component's only binding: libcosim applies nothing else (only
//!   the first component-level binding, none at system level).
//!
//! Every file of a set names its parameter set the same, `<Set>`: a master
//! that selects a parameter set by its name then applies the whole set, to
//! every component, in one selection.
//!
//! A master loads one .ssd, so each set other than `Default` has its own,
//! `<Set>.ssd` in the archive root, identical to `SystemStructure.ssd` but
//! for its bindings (one .ssd binding every set would make a master that
//! applies every binding it finds, as OMSimulator does, end on the last).
//!
//! The packages are `layout.rs`, the sets `sets.rs`, the XML `xml.rs`
//! (quick-xml, as the model descriptions are), the archives this file.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use ehsa::registry::{self, ModelEntry};
use model_description::{Causality, Value};
use zip::write::SimpleFileOptions;

/// Folder of the SSP archives under the output folder.
pub const SSP_DIR: &str = "ssp";

/// Stop time of the default experiment [s].
pub(super) const STOP: f64 = 10.0;

/// The absorber's connectors: the coupling pair, then outputs declared
/// only so that a master records them (fmpy's results hold connectors
/// only). R_load is not one: it is a parameter of every set (fmpy would
/// feed a connected input 0 at the first step and wants every declared
/// input connected).
pub(super) const ABSORBER_CONNECTORS: [&str; 5] = ["v", "F", "P_elec", "E_elec", "E_mech"];
/// A connector of a component: (component, connector).
pub(super) type End = (&'static str, &'static str);

mod layout;
#[cfg(test)]
mod readback;
mod sets;
mod xml;

pub(super) use layout::{Layout, LAYOUTS};
use sets::parameter_sets;
use xml::{ssd, ssv, unit_of, Component};

/// The archive's name stem: the absorber's identifier without "EHSA", then the car.
fn system_name(layout: &Layout, absorber: &ModelEntry) -> String {
    format!("{}{}", absorber.identifier.strip_suffix("EHSA").unwrap_or(absorber.identifier), layout.car)
}

/// Every member of the archive of `absorber` on `layout`'s car: the .ssd
/// files, the .ssv files, then the FMUs read from `out` (the FMI 2.0
/// archives).
fn members(layout: &Layout, absorber: &ModelEntry, car: &ModelEntry, out: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let (avars, cvars) = ((absorber.variables)(), (car.variables)());
    let system = system_name(layout, absorber);
    let car_connectors = layout.car_connectors();
    let mut components = vec![Component { name: layout.car, identifier: car.identifier, vars: &cvars, connectors: &car_connectors }];
    for corner in layout.corners {
        components.push(Component {
            name: corner.absorber,
            identifier: absorber.identifier,
            vars: &avars,
            connectors: &ABSORBER_CONNECTORS,
        });
    }
    let connections = layout.connections();
    let mut files = Vec::new();
    let sets = parameter_sets(layout, absorber, &avars)?;
    for set in &sets {
        let ssd_name = if set.name == "Default" { "SystemStructure.ssd".to_string() } else { format!("{}.ssd", set.name) };
        files.push((ssd_name, ssd(&system, set.name, &components, &connections, layout::step(absorber))?.into_bytes()));
    }
    for set in &sets {
        let typed = |vars, params: &[(&'static str, Value)]| -> Vec<_> {
            params.iter().map(|(n, x)| (n.to_string(), unit_of(vars, n), *x)).collect()
        };
        let car_params = typed(&cvars, &set.car);
        let abs_params = typed(&avars, &set.absorber);
        let full = |c: &str, ps: &[(String, Option<&'static str>, Value)]| {
            ps.iter().map(|(n, u, x)| (format!("{c}.{n}"), *u, *x)).collect::<Vec<_>>()
        };
        let mut all = full(layout.car, &car_params);
        for corner in layout.corners {
            all.extend(full(corner.absorber, &abs_params));
        }
        files.push((format!("resources/{}.ssv", set.name), ssv(set.name, &all).into_bytes()));
        files.push((format!("resources/{}_{}.ssv", set.name, layout.car), ssv(set.name, &car_params).into_bytes()));
        for corner in layout.corners {
            files.push((format!("resources/{}_{}.ssv", set.name, corner.absorber), ssv(set.name, &abs_params).into_bytes()));
        }
    }
    for identifier in [car.identifier, absorber.identifier] {
        let path = out.join(format!("{identifier}.fmu"));
        let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        files.push((format!("resources/{identifier}.fmu"), bytes));
    }
    Ok(files)
}

fn write_zip(path: &Path, files: Vec<(String, Vec<u8>)>) -> Result<(), String> {
    let file = File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    // The FMUs are compressed archives already.
    let stored = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in files {
        zip.start_file(name.as_str(), if name.ends_with(".fmu") { stored } else { deflated }).map_err(|e| format!("zip: {e}"))?;
        zip.write_all(&bytes).map_err(|e| format!("zip: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(())
}

/// Write `<out>/ssp/<Short><Car>.ssp` for every absorber of `types` and
/// every car whose FMI 2.0 FMUs this run left in `out` (one line says which
/// are skipped and why), then remove every other `*.ssp` of that folder, as
/// the FMU folders are cleaned: an archive of an earlier run would be
/// tested as if just built.
pub fn write_all(out: &Path, types: &[&ModelEntry]) -> Result<(), String> {
    let dir = out.join(SSP_DIR);
    let mut written: Vec<PathBuf> = Vec::new();
    for layout in &LAYOUTS {
        let car = registry::by_identifier(layout.car).ok_or_else(|| format!("the registry has no {}", layout.car))?;
        for absorber in registry::MODELS.iter().filter(|m| types.iter().any(|t| std::ptr::eq(*t, *m))) {
            let missing: Vec<_> =
                [car, absorber].iter().map(|e| out.join(format!("{}.fmu", e.identifier))).filter(|p| !p.exists()).collect();
            let path = dir.join(format!("{}.ssp", system_name(layout, absorber)));
            if let Some(m) = missing.first() {
                println!("build-fmu: skipped {} ({} was not written this run)", path.display(), m.display());
                continue;
            }
            let files = members(layout, absorber, car, out)?;
            std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            write_zip(&path, files)?;
            println!("wrote {}", path.display());
            written.push(path);
        }
    }
    let entries = match std::fs::read_dir(&dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(format!("cannot read {}: {e}", dir.display())),
    };
    let mut stale = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("cannot read {}: {e}", dir.display()))?.path();
        if path.is_file() && path.extension().and_then(|e| e.to_str()) == Some("ssp") && !written.contains(&path) {
            stale.push(path);
        }
    }
    stale.sort();
    for path in stale {
        std::fs::remove_file(&path).map_err(|e| format!("cannot remove {}: {e}", path.display()))?;
        println!("removed {} (not written this run)", path.display());
    }
    Ok(())
}
