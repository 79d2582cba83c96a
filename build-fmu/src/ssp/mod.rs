//! `<out>/ssp/<Short>QuarterCar.ssp`: one SSP 1.0 archive per absorber, the
//! QuarterCar FMU driving it, with named parameter sets, so that a system
//! can be opened in any SSP tool instead of being rebuilt by hand.
//!
//! Two masters were measured on such archives (fmpy 0.3.32, libcosim 0.0.6)
//! and each reads parameters differently, so every set is written in
//! three files, two ways, with the same values:
//! - `resources/<Set>.ssv`, full names (`absorber.R_load`), bound at system
//!   level: what the standard describes and what fmpy's `parameter_set=`
//!   takes;
//! - `resources/<Set>_<component>.ssv`, names relative to the component,
//!   each the component's only binding: libcosim applies nothing else (only
//!   the first component-level binding, none at system level).
//!
//! A master loads one .ssd, so each set other than `Default` has its own,
//! `<Set>.ssd` in the archive root, identical to `SystemStructure.ssd` but
//! for its bindings.
//!
//! The sets are `sets.rs`, the XML `xml.rs` (quick-xml, as the model
//! descriptions are), the archives this file.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use ehsa::registry::{self, ModelEntry};
use model_description::{Causality, Value};
use zip::write::SimpleFileOptions;

/// Folder of the SSP archives under the output folder.
pub const SSP_DIR: &str = "ssp";
/// The system FMU every archive drives its absorber with.
pub(super) const CAR: &str = "QuarterCar";
/// Name of the absorber's component in every archive.
pub(super) const ABSORBER: &str = "absorber";
/// Communication step of the default experiment [s] of every archive, also
/// the step at which its absorber's inertia is measured (as a master at
/// that step would). The SSP masters (fmpy, libcosim) exchange values once
/// per step from the same communication point (Jacobi), so the absorber's
/// force reaches the car a step late. Against a 50 µs reference that costs,
/// at 1 ms, 13 % of the hydraulic's harvested power and 4.5 % of the
/// pneumatic's, and the cable diverges (its rotor mass m* = 23 kg on the
/// 1.1 MN/m cable against the wheel is a 43 Hz mode, which the delay
/// damps negatively: measured in fmpy, the sets Default, CarTwizy,
/// DesignFocus and DesignTwizy at 1 ms, two of them at 0.5 ms, none at
/// 0.25 ms). At 0.1 ms the coupling error is at most 0.5 % for every
/// absorber (docs/models/quarter_car.md, section 6).
pub(super) const STEP: f64 = 1e-4;

/// Stop time of the default experiment [s].
pub(super) const STOP: f64 = 10.0;

/// The quarter car's connectors: the coupling pair, then outputs declared
/// only so that a master records them (fmpy's results hold connectors only).
pub(super) const CAR_CONNECTORS: [&str; 6] = ["v_piston", "F_absorber", "travel", "a_body", "F_tyre", "z_r"];
/// The absorber's connectors, likewise. R_load is not one: it is a
/// parameter of every set (fmpy would feed a connected input 0 at the
/// first step and wants every declared input connected).
pub(super) const ABSORBER_CONNECTORS: [&str; 5] = ["v", "F", "P_elec", "E_elec", "E_mech"];
/// A connector of a component: (component, connector).
pub(super) type End = (&'static str, &'static str);
/// The connections, from an output to an input.
pub(super) const CONNECTIONS: [(End, End); 2] = [((CAR, "v_piston"), (ABSORBER, "v")), ((ABSORBER, "F"), (CAR, "F_absorber"))];

mod sets;
mod xml;

use sets::parameter_sets;
use xml::{ssd, ssv, unit_of, Component};

/// The archive's name stem: the identifier without "EHSA", then the car.
fn system_name(absorber: &ModelEntry) -> String {
    format!("{}{CAR}", absorber.identifier.strip_suffix("EHSA").unwrap_or(absorber.identifier))
}

/// Every member of the archive of `absorber`: the .ssd files, the .ssv
/// files, then the two FMUs read from `out` (the FMI 2.0 archives).
fn members(absorber: &ModelEntry, car: &ModelEntry, out: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let (avars, cvars) = ((absorber.variables)(), (car.variables)());
    let system = system_name(absorber);
    let components = [
        Component { name: CAR, identifier: car.identifier, vars: &cvars, connectors: &CAR_CONNECTORS },
        Component { name: ABSORBER, identifier: absorber.identifier, vars: &avars, connectors: &ABSORBER_CONNECTORS },
    ];
    let mut files = Vec::new();
    let sets = parameter_sets(absorber, &avars)?;
    for set in &sets {
        let ssd_name = if set.name == "Default" { "SystemStructure.ssd".to_string() } else { format!("{}.ssd", set.name) };
        files.push((ssd_name, ssd(&system, set.name, &components, STEP)?.into_bytes()));
    }
    for set in &sets {
        let car_params: Vec<_> = set.car.iter().map(|(n, x)| (n.to_string(), unit_of(&cvars, n), *x)).collect();
        let abs_params: Vec<_> = set.absorber.iter().map(|(n, x)| (n.to_string(), unit_of(&avars, n), *x)).collect();
        let full = |c: &str, ps: &[(String, Option<&'static str>, Value)]| {
            ps.iter().map(|(n, u, x)| (format!("{c}.{n}"), *u, *x)).collect::<Vec<_>>()
        };
        let all: Vec<_> = full(CAR, &car_params).into_iter().chain(full(ABSORBER, &abs_params)).collect();
        files.push((format!("resources/{}.ssv", set.name), ssv(set.name, &all).into_bytes()));
        files.push((format!("resources/{}_{CAR}.ssv", set.name), ssv(&format!("{}_{CAR}", set.name), &car_params).into_bytes()));
        files.push((format!("resources/{}_{ABSORBER}.ssv", set.name), ssv(&format!("{}_{ABSORBER}", set.name), &abs_params).into_bytes()));
    }
    for c in &components {
        let path = out.join(format!("{}.fmu", c.identifier));
        let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        files.push((format!("resources/{}.fmu", c.identifier), bytes));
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

/// Write `<out>/ssp/<Short>QuarterCar.ssp` for every absorber of `types`
/// whose FMI 2.0 FMU, and the QuarterCar's, this run left in `out` (one
/// line says which are skipped and why), then remove every other `*.ssp`
/// of that folder, as the FMU folders are cleaned: an archive of an
/// earlier run would be tested as if just built.
pub fn write_all(out: &Path, types: &[&ModelEntry]) -> Result<(), String> {
    let dir = out.join(SSP_DIR);
    let car = registry::by_identifier(CAR).ok_or("the registry has no QuarterCar")?;
    let mut written: Vec<PathBuf> = Vec::new();
    for absorber in registry::MODELS.iter().filter(|m| types.iter().any(|t| std::ptr::eq(*t, *m))) {
        let missing: Vec<_> = [car, absorber].iter().map(|e| out.join(format!("{}.fmu", e.identifier))).filter(|p| !p.exists()).collect();
        let path = dir.join(format!("{}.ssp", system_name(absorber)));
        if let Some(m) = missing.first() {
            println!("build-fmu: skipped {} ({} was not written this run)", path.display(), m.display());
            continue;
        }
        let files = members(absorber, car, out)?;
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        write_zip(&path, files)?;
        println!("wrote {}", path.display());
        written.push(path);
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
