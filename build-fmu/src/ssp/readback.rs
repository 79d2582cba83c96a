//! The archives read back: `write_all` into a scratch folder, then every
//! member, element and value checked against what it must be, with the
//! model declarations (causality, unit, range) and the SSP standard's
//! structure as the oracles, not the writer's own helpers.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Read;

use ehsa::registry::{self, ModelEntry};
use model_description::{Causality, Kind, Variable};
use quick_xml::events::Event;

use super::{write_all, LAYOUTS, SSP_DIR};

/// One element of a document: its name and its attributes.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: BTreeMap<String, String>,
}

fn elements(xml: &str) -> Vec<Element> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => out.push(element(&e)),
            Event::Eof => return out,
            _ => {}
        }
    }
}

fn element(e: &quick_xml::events::BytesStart) -> Element {
    let attrs = e
        .attributes()
        .map(|a| {
            let a = a.unwrap();
            (a.key.0.to_string(), a.normalized_value(quick_xml::XmlVersion::Implicit1_0).unwrap().into_owned())
        })
        .collect();
    Element { name: e.name().0.to_string(), attrs }
}

fn named<'a>(doc: &'a [Element], name: &str) -> Vec<&'a Element> {
    doc.iter().filter(|e| e.name == name).collect()
}

fn var<'a>(vars: &'a [Variable], name: &str) -> &'a Variable {
    vars.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// A scratch output folder with placeholder FMUs for the cars and two
/// absorbers (the archive carries them as they are), a stale archive, a
/// file and a folder that are not archives.
fn scratch(test: &str) -> std::path::PathBuf {
    let out = std::env::temp_dir().join(format!("ehsa-ssp-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(out.join(SSP_DIR).join("folder.ssp")).unwrap();
    for id in ["QuarterCar", "FullCar", "RackPinionEHSA", "PneumaticEHSA", "CableEHSA"] {
        std::fs::write(out.join(format!("{id}.fmu")), format!("the {id} FMU")).unwrap();
    }
    std::fs::write(out.join(SSP_DIR).join("Stale.ssp"), "an archive of an earlier run").unwrap();
    std::fs::write(out.join(SSP_DIR).join("notes.txt"), "not an archive").unwrap();
    out
}

type Archive = BTreeMap<String, (Vec<u8>, zip::CompressionMethod)>;

fn read_archive(path: &std::path::Path) -> Archive {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().to_string(), (bytes, f.compression()))
        })
        .collect()
}

fn text(archive: &Archive, name: &str) -> String {
    String::from_utf8(archive.get(name).unwrap_or_else(|| panic!("no member {name}")).0.clone()).unwrap()
}

/// The sets every archive has, then the full car's speed sets, then the
/// absorber's designs.
fn set_names(car: &str, absorber: &ModelEntry) -> Vec<String> {
    let mut names: Vec<String> = ["Default", "RoadA", "RoadB", "RoadD", "CarTwizy", "CarFocus"].map(String::from).to_vec();
    if car == "FullCar" {
        names.extend(["Speed30", "Speed120"].map(String::from));
    }
    names.extend(absorber.designs.iter().map(|d| d.name.to_string()));
    names
}

/// The written archives, one per car and absorber asked for (the cable's
/// FMU is there but not asked for); the stale one removed, the others kept.
#[test]
fn the_archives_written_are_those_asked_for_and_only_stale_archives_go() {
    let out = scratch("written");
    let types = [registry::by_identifier("RackPinionEHSA").unwrap(), registry::by_identifier("PneumaticEHSA").unwrap()];
    write_all(&out, &types).unwrap();
    let mut found: Vec<String> =
        std::fs::read_dir(out.join(SSP_DIR)).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    found.sort();
    let expected =
        ["PneumaticFullCar.ssp", "PneumaticQuarterCar.ssp", "RackPinionFullCar.ssp", "RackPinionQuarterCar.ssp", "folder.ssp", "notes.txt"];
    assert_eq!(found, expected);
    std::fs::remove_dir_all(&out).unwrap();
}

/// An ssp path that cannot be listed (a file) is an error, not an empty folder.
#[test]
fn an_ssp_path_that_is_no_folder_is_an_error() {
    let out = std::env::temp_dir().join(format!("ehsa-ssp-file-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join(SSP_DIR), "a file where the folder goes").unwrap();
    assert!(write_all(&out, &[]).is_err());
    std::fs::remove_dir_all(&out).unwrap();
}

/// Nothing to write and no ssp folder: no error, no folder.
#[test]
fn an_empty_run_without_a_folder_is_no_error() {
    let out = std::env::temp_dir().join(format!("ehsa-ssp-none-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    write_all(&out, &[]).unwrap();
    assert!(!out.join(SSP_DIR).exists());
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn every_member_element_and_value_of_the_archives_is_what_it_must_be() {
    let out = scratch("readback");
    let absorbers = [registry::by_identifier("RackPinionEHSA").unwrap(), registry::by_identifier("PneumaticEHSA").unwrap()];
    write_all(&out, &absorbers).unwrap();
    for layout in &LAYOUTS {
        let car = registry::by_identifier(layout.car).unwrap();
        for absorber in absorbers {
            let short = absorber.identifier.strip_suffix("EHSA").unwrap();
            let system = format!("{short}{}", layout.car);
            let archive = read_archive(&out.join(SSP_DIR).join(format!("{system}.ssp")));
            check_members(&archive, layout, car, absorber);
            let step = if absorber.identifier == "PneumaticEHSA" { "5e-5" } else { "0.0001" };
            for set in set_names(layout.car, absorber) {
                let ssd = if set == "Default" { "SystemStructure.ssd".to_string() } else { format!("{set}.ssd") };
                check_ssd(&elements(&text(&archive, &ssd)), &system, &set, layout, car, absorber, step);
                check_ssv(&archive, &set, layout, car, absorber);
            }
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
}

fn check_members(archive: &Archive, layout: &super::Layout, car: &ModelEntry, absorber: &ModelEntry) {
    let sets = set_names(layout.car, absorber);
    let mut expected = BTreeSet::new();
    for set in &sets {
        expected.insert(if set == "Default" { "SystemStructure.ssd".to_string() } else { format!("{set}.ssd") });
        expected.insert(format!("resources/{set}.ssv"));
        expected.insert(format!("resources/{set}_{}.ssv", layout.car));
        for corner in layout.corners {
            expected.insert(format!("resources/{set}_{}.ssv", corner.absorber));
        }
    }
    for id in [car.identifier, absorber.identifier] {
        let (bytes, method) = &archive[&format!("resources/{id}.fmu")];
        assert_eq!((bytes.as_slice(), *method), (format!("the {id} FMU").as_bytes(), zip::CompressionMethod::Stored));
        expected.insert(format!("resources/{id}.fmu"));
    }
    assert_eq!(archive.keys().cloned().collect::<BTreeSet<_>>(), expected);
    assert!(archive.iter().filter(|(n, _)| !n.ends_with(".fmu")).all(|(_, (_, m))| *m == zip::CompressionMethod::Deflated));
}

/// The structure: the system, its components and their connectors typed
/// as the FMUs declare them, the connections of every corner, the bindings
/// of `set`, the units, the default experiment and the masters' step.
fn check_ssd(doc: &[Element], system: &str, set: &str, layout: &super::Layout, car: &ModelEntry, absorber: &ModelEntry, step: &str) {
    let root = &named(doc, "ssd:SystemStructureDescription")[0];
    assert_eq!((root.attrs["name"].as_str(), root.attrs["version"].as_str()), (system, "1.0"));
    assert_eq!(named(doc, "ssd:System")[0].attrs["name"], system);
    let components = named(doc, "ssd:Component");
    let mut expected: Vec<(String, &str)> = vec![(layout.car.into(), car.identifier)];
    expected.extend(layout.corners.iter().map(|c| (c.absorber.to_string(), absorber.identifier)));
    let got: Vec<(String, String)> = components.iter().map(|c| (c.attrs["name"].clone(), c.attrs["source"].clone())).collect();
    assert_eq!(got, expected.iter().map(|(n, id)| (n.clone(), format!("resources/{id}.fmu"))).collect::<Vec<_>>());
    // Every connector is a Real input or output of its FMU, with its unit.
    let unit_of = |owner: &str, name: &str| -> (String, String) {
        let vars = if owner == layout.car { (car.variables)() } else { (absorber.variables)() };
        let v = var(&vars, name);
        let kind = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            other => panic!("{owner}.{name} is {other:?}"),
        };
        (kind.to_string(), v.unit().expect("a Real").to_string())
    };
    let connectors = named(doc, "ssd:Connector");
    let units = named(doc, "ssc:Real");
    assert_eq!(connectors.len(), units.len());
    // By name: the car's and the absorbers' connectors have different names.
    let mut declared = BTreeMap::new();
    for (c, u) in connectors.iter().zip(&units) {
        declared.insert(c.attrs["name"].clone(), (c.attrs["kind"].clone(), u.attrs["unit"].clone()));
    }
    for corner in layout.corners {
        for name in [corner.velocity, corner.force] {
            assert_eq!(declared.get(name), Some(&unit_of(layout.car, name)), "{system}: car connector {name}");
        }
    }
    for name in ["v", "F", "P_elec"] {
        assert_eq!(declared.get(name), Some(&unit_of(layout.corners[0].absorber, name)), "{system}: absorber connector {name}");
    }
    // One connection each way per corner: the car's piston velocity to
    // the absorber's v, the absorber's F to the car's force input.
    let connections: BTreeSet<(String, String, String, String)> = named(doc, "ssd:Connection")
        .iter()
        .map(|c| ["startElement", "startConnector", "endElement", "endConnector"].map(|k| c.attrs[k].clone()).into())
        .collect();
    let mut wanted = BTreeSet::new();
    for c in layout.corners {
        wanted.insert((layout.car.to_string(), c.velocity.to_string(), c.absorber.to_string(), "v".to_string()));
        wanted.insert((c.absorber.to_string(), "F".to_string(), layout.car.to_string(), c.force.to_string()));
    }
    assert_eq!(connections, wanted, "{system}");
    // The set's bindings: the system's and one per component.
    let bindings: Vec<&str> = named(doc, "ssd:ParameterBinding").iter().map(|b| b.attrs["source"].as_str()).collect();
    let mut sources = vec![format!("resources/{set}.ssv")];
    sources.extend(expected.iter().map(|(n, _)| format!("resources/{set}_{n}.ssv")));
    assert_eq!(bindings, sources);
    // Every unit a connector names is defined.
    let defined: BTreeSet<&str> = named(doc, "ssc:Unit").iter().map(|u| u.attrs["name"].as_str()).collect();
    assert!(units.iter().all(|u| defined.contains(u.attrs["unit"].as_str())), "{system}: {defined:?}");
    let experiment = &named(doc, "ssd:DefaultExperiment")[0];
    assert_eq!((experiment.attrs["startTime"].as_str(), experiment.attrs["stopTime"].as_str()), ("0", "10"));
    assert_eq!(named(doc, "osp:FixedStepAlgorithm")[0].attrs["baseStepSize"], step, "{system}");
    assert_eq!(named(doc, "oms:FixedStepMaster")[0].attrs["stepSize"], step, "{system}");
}

/// The values of `set`: the same in the system's file and in each
/// component's; each a parameter of its FMU, with its unit, within its
/// range; the speed sets at their speed; the car's preload and inertia
/// those of the absorber with the set's values.
fn check_ssv(archive: &Archive, set: &str, layout: &super::Layout, car: &ModelEntry, absorber: &ModelEntry) {
    let values = |file: &str| -> BTreeMap<String, (String, Option<String>)> {
        let doc = elements(&text(archive, file));
        assert_eq!(named(&doc, "ssv:ParameterSet")[0].attrs["name"], set, "{file}");
        let names = named(&doc, "ssv:Parameter");
        let typed: Vec<&Element> = doc.iter().filter(|e| e.name == "ssv:Real" || e.name == "ssv:Boolean").collect();
        assert_eq!(names.len(), typed.len(), "{file}");
        let defined: BTreeSet<&str> = named(&doc, "ssc:Unit").iter().map(|u| u.attrs["name"].as_str()).collect();
        for t in &typed {
            assert!(t.attrs.get("unit").is_none_or(|u| defined.contains(u.as_str())), "{file}: unit {:?} undefined", t.attrs.get("unit"));
        }
        names.iter().zip(typed).map(|(n, t)| (n.attrs["name"].clone(), (t.attrs["value"].clone(), t.attrs.get("unit").cloned()))).collect()
    };
    let system = values(&format!("resources/{set}.ssv"));
    let mut components = vec![(layout.car, (car.variables)())];
    components.extend(layout.corners.iter().map(|c| (c.absorber, (absorber.variables)())));
    let mut total = 0;
    for (name, vars) in &components {
        let own = values(&format!("resources/{set}_{name}.ssv"));
        total += own.len();
        for (param, (value, unit)) in &own {
            assert_eq!(system.get(&format!("{name}.{param}")), Some(&(value.clone(), unit.clone())), "{set}: {name}.{param}");
            let v = var(vars, param);
            // A parameter, or an input no connection feeds (R_load).
            assert!(matches!(v.causality, Causality::Parameter | Causality::Input), "{set}: {name}.{param} is {:?}", v.causality);
            assert_eq!(unit.as_deref(), v.unit(), "{set}: {name}.{param}");
            if let Kind::Real { min, max, .. } = v.kind {
                let x: f64 = value.parse().unwrap();
                assert!(min.is_none_or(|m| x >= m) && max.is_none_or(|m| x <= m), "{set}: {name}.{param} = {x} outside [{min:?}, {max:?}]");
            }
        }
    }
    assert_eq!(system.len(), total, "{set}: the system's file holds every component's values");
    // The Default set is the absorber's declared start values, but for the
    // pneumatic's receiver, which starts from ambient there.
    if set == "Default" {
        let avars = (absorber.variables)();
        for (param, (value, _)) in values(&format!("resources/{set}_{}.ssv", layout.corners[0].absorber)) {
            let start = if param == "start_charged" { "false".to_string() } else { var(&avars, &param).typed_start().unwrap().text() };
            assert_eq!(value, start, "Default: {param}");
        }
    }
    let real = |key: &str| -> f64 { system[key].0.parse().unwrap() };
    let kmh = match set {
        "Speed30" => 30.0,
        "Speed120" => 120.0,
        _ => 60.0,
    };
    assert!((real(&format!("{}.speed", layout.car)) - kmh / 3.6).abs() < 1e-12, "{set}: speed");
    // The absorber as the set configures it, initialised: its force at
    // rest and its inertia at the piston are what the car is given.
    let avars = (absorber.variables)();
    let mut model = (absorber.create)();
    for (param, (value, _)) in &values(&format!("resources/{set}_{}.ssv", layout.corners[0].absorber)) {
        let vr = model_description::value_reference_of(&avars, param).unwrap();
        assert!(match value.as_str() {
            "true" | "false" => model.set_boolean(vr, value == "true"),
            x => model.set_real(vr, x.parse().unwrap()),
        });
    }
    model.initialize().unwrap();
    let get = |name| model.get_real(model_description::value_reference_of(&avars, name).unwrap()).unwrap();
    let suffixes: Vec<String> =
        if layout.car == "FullCar" { ["_FL", "_FR", "_RL", "_RR"].map(String::from).to_vec() } else { vec![String::new()] };
    for s in &suffixes {
        assert_eq!(real(&format!("{}.F_static{s}", layout.car)), get("F"), "{set}: F_static{s}");
        let m_eq = if avars.iter().any(|v| v.name == "m_eq") { get("m_eq") } else { 0.0 };
        assert_eq!(real(&format!("{}.m_absorber{s}", layout.car)), m_eq, "{set}: m_absorber{s}");
    }
}
