//! The `fmi` crate (an independent Rust FMI 2.0 importer) loads every built
//! .fmu from dist/, instantiates, steps the reference drive, saves and
//! restores the FMU state, and must get bit for bit the results of the
//! library run in-process (so the packaged binary is this code). The run is
//! written to target/tmp/importer-runs/<model>.txt (or EHSA_IMPORTER_RUNS)
//! for the Python test that compares fmpy and libcosim with it, and for the
//! cross-platform comparison with linux64.

mod common;

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};

use common::{velocity, vr, Host};
use ehsa::registry::{by_identifier, ModelEntry, MODELS};

const H: f64 = 1e-3;
const STEPS: usize = 500;

fn dist() -> PathBuf {
    std::env::var_os("EHSA_DIST").map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist"), PathBuf::from)
}

/// (F, P_elec) after each step, through the fmi crate.
fn imported_run(entry: &ModelEntry) -> Vec<(f64, f64)> {
    let path = dist().join(format!("{}.fmu", entry.identifier));
    assert!(path.exists(), "{} missing: build the FMUs first (cargo run --release -p build-fmu)", path.display());
    let import: Fmi2Import = fmi::import::from_path(&path).expect("the fmi crate reads the FMU");
    let md = import.model_description();
    assert_eq!(md.guid, entry.guid(), "dist/ holds an FMU of another build");
    let vref = |name: &str| md.model_variable_by_name(name).expect("declared").value_reference;
    let (v, f, p) = (vref("v"), vref("F"), vref("P_elec"));
    let mut inst = import.instantiate_cs("rust", false, true).expect("instantiate");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    Common::enter_initialization_mode(&mut inst).expect("enter init");
    Common::exit_initialization_mode(&mut inst).expect("exit init");
    let mut out = Vec::with_capacity(STEPS);
    let mut saved = None;
    for k in 0..STEPS {
        let t = k as f64 * H;
        if k == STEPS / 2 {
            // Save, serialize, deserialize and restore: must not change the run.
            let s = inst.get_fmu_state().expect("get state");
            let bytes = inst.serialize_fmu_state(&s).expect("serialize");
            let s2 = inst.deserialize_fmu_state(&bytes).expect("deserialize");
            assert!(inst.set_fmu_state(&s2).ok().is_ok());
            saved = Some(s);
        }
        inst.set_real(&[v], &[velocity(t)]).expect("set v");
        inst.do_step(t, H, true).expect("step");
        let mut y = [0.0; 2];
        inst.get_real(&[f, p], &mut y).expect("get");
        out.push((y[0], y[1]));
    }
    // Back to mid-run and replay the second half: bit-identical.
    assert!(inst.set_fmu_state(saved.as_ref().unwrap()).ok().is_ok());
    for (k, expected) in out.iter().enumerate().skip(STEPS / 2) {
        let t = k as f64 * H;
        inst.set_real(&[v], &[velocity(t)]).unwrap();
        inst.do_step(t, H, true).unwrap();
        let mut y = [0.0; 2];
        inst.get_real(&[f, p], &mut y).unwrap();
        assert_eq!((y[0].to_bits(), y[1].to_bits()), (expected.0.to_bits(), expected.1.to_bits()), "replay at step {k}");
    }
    assert_eq!(inst.last_successful_time().unwrap(), (STEPS - 1) as f64 * H + H);
    assert!(!inst.terminated().unwrap());
    out
}

fn in_process_run(entry: &ModelEntry) -> Vec<(f64, f64)> {
    let mut host = Host::started(entry, "lib");
    let (v, f, p) = (vr(entry, "v"), vr(entry, "F"), vr(entry, "P_elec"));
    (0..STEPS)
        .map(|k| {
            host.time = k as f64 * H;
            host.set(v, velocity(host.time));
            assert_eq!(host.step(H), 0);
            let y = host.get(&[f, p]);
            (y[0], y[1])
        })
        .collect()
}

#[test]
fn the_fmi_crate_importer_runs_every_built_fmu_like_the_library() {
    // EHSA_IMPORTER_RUNS keeps another platform's runs apart (the cross tests).
    let runs = std::env::var_os("EHSA_IMPORTER_RUNS")
        .map_or_else(|| PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("importer-runs"), PathBuf::from);
    std::fs::create_dir_all(&runs).unwrap();
    for entry in MODELS {
        let imported = imported_run(entry);
        let expected = in_process_run(entry);
        assert_eq!(imported.len(), STEPS);
        for (k, (a, b)) in imported.iter().zip(&expected).enumerate() {
            assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "{} step {k}", entry.identifier);
        }
        let text: String = imported.iter().map(|(f, p)| format!("{f:.17e} {p:.17e}\n")).collect();
        std::fs::write(runs.join(format!("{}.txt", entry.identifier)), text).unwrap();
    }
}

/// Both directions: each registered model has its FMU in dist/, and each
/// FMU in dist/ is a registered model (an orphan left by an older build
/// would otherwise be tested by the Python suite as if it were current).
#[test]
fn dist_holds_exactly_the_registered_models() {
    let names: Vec<String> = std::fs::read_dir(dist())
        .expect("dist/ exists")
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "fmu").then(|| path.file_stem()?.to_str().map(String::from))?
        })
        .collect();
    for entry in MODELS {
        assert!(names.iter().any(|n| n == entry.identifier), "no dist/{}.fmu", entry.identifier);
    }
    for name in &names {
        assert!(by_identifier(name).is_some(), "dist/{name}.fmu is not a registered model (an orphan of another build?)");
    }
    assert_eq!(names.len(), MODELS.len(), "{names:?}");
}
