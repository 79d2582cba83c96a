//! The `fmi` crate (an independent Rust FMI importer) loads every built
//! .fmu from dist/, instantiates, steps the reference drive, saves and
//! restores the FMU state, and must get bit for bit the results of the
//! library run in-process (so the packaged binary is this code). The run is
//! written to target/tmp/importer-runs/<model>.txt for the Python test that
//! compares fmpy and libcosim with it. Its FMI 3.0 importer does the
//! same with dist/fmi3/<model>.fmu, loading the binary of this platform's
//! tuple (`<model>-fmi3.txt`; the crate has no FMU-state calls for FMI 3.0).
//! Through its FMI 2.0 Model Exchange importer it integrates every model
//! with explicit Euler steps (`common::euler_run`'s calls, events
//! included) and must get the library's bits; an absorber's der(x) is the
//! velocity it was given, exactly.
//! Each model is driven through its own first input and read at its first
//! two outputs (`common::Io`: an absorber's v -> F, P_elec; the quarter
//! car's F_absorber -> v_piston, travel).

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};

use common::{continuous_sizes, euler_run, Host, Io};
use ehsa::registry::{self, by_identifier, ModelEntry};

const H: f64 = 1e-3;
const STEPS: usize = 500;

fn dist() -> PathBuf {
    std::env::var_os("EHSA_DIST").map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../dist"), PathBuf::from)
}

/// The FMI 3.0 archives (one per model, every platform's binary in it).
fn dist3() -> PathBuf {
    dist().join("fmi3")
}

/// The first two outputs (F, P_elec) after each step, through the fmi crate.
fn imported_run(entry: &ModelEntry) -> Vec<(f64, f64)> {
    let path = dist().join(format!("{}.fmu", entry.identifier));
    assert!(path.exists(), "{} missing: build the FMUs first (cargo run --release -p build-fmu)", path.display());
    let import: Fmi2Import = fmi::import::from_path(&path).expect("the fmi crate reads the FMU");
    let md = import.model_description();
    assert_eq!(md.guid, entry.guid(), "dist/ holds an FMU of another build");
    let io = Io::of(entry);
    // By name, as the fmi crate reads them.
    let vref = |vr: u32| {
        md.model_variable_by_name((entry.variables)()[model_description::index_of(vr).expect("a value reference")].name)
            .expect("declared")
            .value_reference
    };
    let (v, f, p) = (vref(io.drive), vref(io.outputs[0]), vref(io.outputs[1]));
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
        inst.set_real(&[v], &[io.drive_at(t)]).expect("set the drive");
        inst.do_step(t, H, true).expect("step");
        let mut y = [0.0; 2];
        inst.get_real(&[f, p], &mut y).expect("get");
        out.push((y[0], y[1]));
    }
    // Back to mid-run and replay the second half: bit-identical.
    assert!(inst.set_fmu_state(saved.as_ref().unwrap()).ok().is_ok());
    for (k, expected) in out.iter().enumerate().skip(STEPS / 2) {
        let t = k as f64 * H;
        inst.set_real(&[v], &[io.drive_at(t)]).unwrap();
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
    let io = Io::of(entry);
    (0..STEPS)
        .map(|k| {
            host.time = k as f64 * H;
            host.set(io.drive, io.drive_at(host.time));
            assert_eq!(host.step(H), 0);
            let y = host.get(&io.outputs);
            (y[0], y[1])
        })
        .collect()
}

/// A copy of the FMI 3.0 archive at `path` that fmi-schema 0.8 (the fmi
/// crate's parser) can read. It departs from the FMI 3.0 schema twice and
/// refuses what the schema allows: it spells the `BaseUnit` attributes `A`
/// (ampere) and `K` (kelvin) `a` and `k`, and its `Float64` element has no
/// `unit`, `displayUnit` or `nominal` attribute. The copy spells the first its way and
/// leaves out the second (metadata the run does not read); everything else,
/// the binaries above all, is the archive's own bytes.
fn readable_by_fmi_schema(path: &std::path::Path, out: &std::path::Path) -> PathBuf {
    use std::io::{Read, Write};
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let copy = out.join(path.file_name().unwrap());
    let mut writer = zip::ZipWriter::new(std::fs::File::create(&copy).unwrap());
    for k in 0..zip.len() {
        let mut member = zip.by_index(k).unwrap();
        let name = member.name().to_string();
        let mut bytes = Vec::new();
        member.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let fixed: Vec<String> = xml.split('\n').map(as_fmi_schema_reads_it).collect();
            bytes = fixed.join("\n").into_bytes();
        }
        writer.start_file(name, zip::write::SimpleFileOptions::default()).unwrap();
        writer.write_all(&bytes).unwrap();
    }
    writer.finish().unwrap();
    copy
}

/// One line of an FMI 3.0 model description as fmi-schema 0.8 reads it
/// (see [`readable_by_fmi_schema`]).
fn as_fmi_schema_reads_it(line: &str) -> String {
    let element = line.trim_start();
    if element.starts_with("<BaseUnit") {
        line.replace(" A=\"", " a=\"").replace(" K=\"", " k=\"")
    } else if element.starts_with("<Float64") {
        ["unit", "displayUnit", "nominal"].iter().fold(line.to_string(), |l, attr| without_attribute(&l, attr))
    } else {
        line.to_string()
    }
}

/// `line` without its ` name="…"` attribute, if it has one.
fn without_attribute(line: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    let Some(start) = line.find(&key) else { return line.to_string() };
    let end = start + key.len() + line[start + key.len()..].find('"').expect("attribute closed");
    format!("{}{}", &line[..start], &line[end + 1..])
}

/// The first two outputs after each step, through the fmi crate's FMI 3.0 importer.
fn imported_run3(entry: &ModelEntry) -> Vec<(f64, f64)> {
    use fmi::fmi3::import::Fmi3Import;
    use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
    let path = dist3().join(format!("{}.fmu", entry.identifier));
    assert!(path.exists(), "{} missing: build the FMUs first (cargo run --release -p build-fmu)", path.display());
    let work = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fmi3-import-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let import: Fmi3Import = fmi::import::from_path(readable_by_fmi_schema(&path, &work)).expect("the fmi crate reads the FMI 3.0 FMU");
    let md = import.model_description();
    assert_eq!(md.instantiation_token, entry.guid(), "dist/fmi3 holds an FMU of another build");
    let io = Io::of(entry);
    for vr in [io.drive, io.outputs[0], io.outputs[1]] {
        let name = (entry.variables)()[model_description::index_of(vr).expect("a value reference")].name;
        let declared = md.model_variables.find_by_name(name).expect("declared").value_reference();
        assert_eq!(declared, vr, "{name}: the FMI 3.0 value reference is the FMI 2.0 one");
    }
    let (v, [f, p]) = (io.drive, io.outputs);
    let mut inst = import.instantiate_cs("rust3", false, true, false, false, &[]).expect("instantiate");
    inst.enter_initialization_mode(None, 0.0, None).expect("enter init");
    inst.exit_initialization_mode().expect("exit init");
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
    let mut out = Vec::with_capacity(STEPS);
    for k in 0..STEPS {
        let t = k as f64 * H;
        inst.set_float64(&[v], &[io.drive_at(t)]).expect("set the drive");
        inst.do_step(t, H, true, &mut event, &mut terminate, &mut early, &mut last).expect("step");
        assert!(!event && !terminate && !early && last == t + H, "step {k}: {event} {terminate} {early} {last}");
        let mut y = [0.0; 2];
        inst.get_float64(&[f, p], &mut y).expect("get");
        out.push((y[0], y[1]));
    }
    inst.terminate().expect("terminate");
    out
}

/// Euler steps of Model Exchange, for `entry`'s FMU through the fmi crate.
const ME_STEPS: usize = 300;
const ME_H: f64 = 1e-6;

/// [`common::euler_run`]'s calls through the fmi crate's FMI 2.0 Model
/// Exchange importer, from initialisation on.
fn imported_me_run(entry: &ModelEntry) -> Vec<u64> {
    use fmi::fmi2::instance::ModelExchange;
    use fmi::EventFlags;
    let import: Fmi2Import = fmi::import::from_path(dist().join(format!("{}.fmu", entry.identifier))).expect("the fmi crate reads the FMU");
    let (io, (nx, nz)) = (Io::of(entry), continuous_sizes(entry));
    assert_eq!((import.model_description().num_states(), import.model_description().num_event_indicators()), (nx, nz));
    let x_row = (entry.variables)().iter().filter(|v| v.state.is_some()).position(|v| v.name == "x");
    let mut inst = import.instantiate_me("rust-me", false, true).expect("instantiate for Model Exchange");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    Common::enter_initialization_mode(&mut inst).expect("enter init");
    Common::exit_initialization_mode(&mut inst).expect("exit init");
    let settle = |inst: &mut fmi::fmi2::instance::InstanceME| {
        let mut flags = EventFlags::default();
        inst.new_discrete_states(&mut flags).expect("new discrete states");
        assert!(!flags.discrete_states_need_update && !flags.terminate_simulation, "{}", entry.identifier);
        inst.enter_continuous_time_mode().expect("continuous-time mode");
    };
    settle(&mut inst);
    let (mut x, mut dx, mut z, mut crossed) = (vec![0.0; nx], vec![0.0; nx], vec![0.0; nz], vec![0.0; nz]);
    inst.get_event_indicators(&mut z).expect("indicators");
    let (mut bits, mut t) = (Vec::new(), 0.0);
    for _ in 0..ME_STEPS {
        let v = io.drive_at(t);
        inst.set_real(&[io.drive], &[v]).expect("set the drive");
        inst.get_continuous_states(&mut x).expect("states");
        inst.get_derivatives(&mut dx).expect("derivatives");
        if let Some(i) = x_row {
            assert_eq!(dx[i], v, "{}: der(x) is the velocity", entry.identifier);
        }
        let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + ME_H * d).collect();
        t += ME_H; // as the library run's clock adds up
        inst.set_time(t).expect("set time");
        inst.set_continuous_states(&next).expect("set states");
        let (mut enter, mut terminate) = (true, true);
        inst.completed_integrator_step(true, &mut enter, &mut terminate).expect("completed step");
        assert!(!enter && !terminate, "{}: a step event", entry.identifier);
        inst.get_event_indicators(&mut crossed).expect("indicators");
        if crossed.iter().zip(&z).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
            inst.enter_event_mode().expect("event mode");
            settle(&mut inst);
        }
        inst.get_event_indicators(&mut z).expect("indicators");
        inst.get_derivatives(&mut dx).expect("derivatives");
        let mut y = [0.0; 2];
        inst.get_real(&io.outputs, &mut y).expect("get");
        bits.extend(dx.iter().chain(&y).map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn the_fmi_crate_model_exchange_importer_integrates_every_built_fmu_like_the_library() {
    for entry in registry::all() {
        let mut host = Host::started_as(entry, "lib-me", ehsa::fmi::state::Interface::ModelExchange);
        host.settle_events();
        let expected = euler_run(&mut host, entry, ME_STEPS, ME_H);
        let imported = imported_me_run(entry);
        assert_eq!(imported.len(), expected.len(), "{}", entry.identifier);
        let first = imported.iter().zip(&expected).position(|(a, b)| a != b);
        assert!(first.is_none(), "{}: differs from the library at value {first:?}", entry.identifier);
    }
}

#[test]
fn the_fmi_crate_importer_runs_every_built_fmu_like_the_library() {
    let runs = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("importer-runs");
    std::fs::create_dir_all(&runs).unwrap();
    for entry in registry::all() {
        let expected = in_process_run(entry);
        for (imported, file) in
            [(imported_run(entry), format!("{}.txt", entry.identifier)), (imported_run3(entry), format!("{}-fmi3.txt", entry.identifier))]
        {
            assert_eq!(imported.len(), STEPS);
            for (k, (a, b)) in imported.iter().zip(&expected).enumerate() {
                assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "{} {file} step {k}", entry.identifier);
            }
            let text: String = imported.iter().map(|(f, p)| format!("{f:.17e} {p:.17e}\n")).collect();
            std::fs::write(runs.join(file), text).unwrap();
        }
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
    for entry in registry::all() {
        assert!(names.iter().any(|n| n == entry.identifier), "no dist/{}.fmu", entry.identifier);
    }
    for name in &names {
        assert!(by_identifier(name).is_some(), "dist/{name}.fmu is not a registered model (an orphan of another build?)");
    }
    assert_eq!(names.len(), registry::all().count(), "{names:?}");
}
