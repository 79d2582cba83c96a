//! The vehicles' own road is a profile of distance: each vehicle FMU gives
//! the same bits of the road under every wheel at steps of 10 µs, 0.1 ms,
//! 1 ms and 10 ms, at 30 and at 120 km/h as a function of distance. The
//! heights are written to target/tmp/road-bits/<model>.txt (or
//! EHSA_ROAD_BITS): the cross tests run this file on win64 and aarch64
//! Linux and compare their files with linux64's, byte for byte.

mod common;

use std::path::PathBuf;

use common::{vr, Host};
use ehsa::fmi::state::Interface;
use ehsa::registry::{self, ModelEntry};
use model_description::Causality;

/// How far each run goes [m].
const METRES: f64 = 2.0;

/// The vehicles: every model with a generated road (a `road_seed`).
fn vehicles() -> Vec<&'static ModelEntry> {
    registry::all().filter(|e| (e.variables)().iter().any(|v| v.name == "road_seed")).collect()
}

/// The road outputs (`z_r`, `z_r_FL`, ...): the height under each wheel.
fn road_outputs(entry: &ModelEntry) -> Vec<u32> {
    let vars = (entry.variables)();
    vars.iter().filter(|v| v.causality == Causality::Output && v.name.starts_with("z_r")).map(|v| vr(entry, v.name)).collect()
}

/// The bits of the road outputs every `every` metres over the first
/// `metres`, at `kmh` with steps of `h`.
fn road_at(entry: &ModelEntry, kmh: f64, h: f64, every: f64, metres: f64) -> Vec<Vec<u64>> {
    let speed = kmh / 3.6;
    let mut host = Host::started_with(entry, "road", Interface::CoSimulation, &[("speed", speed), ("road_seed", 7.0)]);
    let outputs = road_outputs(entry);
    let (steps, per_sample) = ((metres / speed / h).round() as usize, (every / speed / h).round() as usize);
    assert!((per_sample as f64 * h * speed - every).abs() < 1e-9 * every, "{every} m is not a whole number of {h} s steps");
    let mut seen = Vec::new();
    for k in 1..=steps {
        assert!(host.step(h) <= 1, "{}: {:?}", entry.identifier, host.messages());
        if k % per_sample == 0 {
            seen.push(host.get(&outputs).iter().map(|z| z.to_bits()).collect());
        }
    }
    seen
}

#[test]
fn the_road_under_every_wheel_is_the_same_bits_at_any_step_and_speed() {
    let dir =
        std::env::var_os("EHSA_ROAD_BITS").map_or_else(|| PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("road-bits"), PathBuf::from);
    std::fs::create_dir_all(&dir).unwrap();
    let vehicles = vehicles();
    assert!(vehicles.len() >= 2, "the quarter car and the full car");
    for entry in vehicles {
        // 30 km/h: 1/12 m per 10 ms, so samples every 1/3 m meet every step.
        // (2 m: 24 000 steps of 10 µs, the longest part of this under qemu.)
        let reference = road_at(entry, 30.0, 1e-2, 1.0 / 3.0, METRES);
        assert_eq!(reference.len(), 6);
        for h in [1e-5, 1e-4, 1e-3] {
            assert_eq!(road_at(entry, 30.0, h, 1.0 / 3.0, METRES), reference, "{} at {h} s, 30 km/h", entry.identifier);
        }
        for h in [1e-5, 1e-4, 1e-3, 1e-2] {
            // 120 km/h: 1/3 m every 10 ms.
            assert_eq!(road_at(entry, 120.0, h, 1.0 / 3.0, METRES), reference, "{} at {h} s, 120 km/h", entry.identifier);
        }
        let heights: std::collections::BTreeSet<u64> = reference.iter().flatten().copied().collect();
        assert!(heights.len() >= reference.len(), "{}: the road must change from sample to sample", entry.identifier);
        let text: String = reference.iter().map(|row| row.iter().map(|z| format!("{z:016x} ")).collect::<String>() + "\n").collect();
        std::fs::write(dir.join(format!("{}.txt", entry.identifier)), text).unwrap();
    }
}
