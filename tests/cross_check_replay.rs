//! The published Co-Simulation cross-check references (`cross-check/<id>/`)
//! replayed in-process, bit for bit: the call sequence of
//! `tests/c/crosscheck.c` (inputs of the last row at or before t_k held
//! over each step, the tolerance of the `.opt`), each output compared with
//! the reference's `%.17g` text, which round-trips to the same bits.
//! `scripts/cross-check.sh` checks the packaged binaries of every platform
//! against the same files; this runs without a build, so that every change
//! to what a model computes, even in the last bit, fails here until the
//! references are regenerated with the reason.

mod common;

use std::path::{Path, PathBuf};

use ehsa::fmi::exports::*;
use ehsa::registry::{self, ModelEntry};

fn folder(id: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cross-check").join(id)
}

/// (header, rows) of a cross-check CSV: names unquoted, values as f64.
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines.next().expect("a header").split(',').map(|n| n.trim_matches('"').to_string()).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap_or_else(|_| panic!("{x} in {}", path.display()))).collect()).collect();
    (header, rows)
}

/// StartTime, StopTime, StepSize, RelTol of an `.opt` file.
fn options(path: &Path) -> [f64; 4] {
    let text = std::fs::read_to_string(path).unwrap();
    let value = |key: &str| -> f64 {
        let line = text.lines().find(|l| l.starts_with(key)).unwrap_or_else(|| panic!("no {key} in {}", path.display()));
        line.split(',').nth(1).unwrap().trim().parse().unwrap()
    };
    [value("StartTime"), value("StopTime"), value("StepSize"), value("RelTol")]
}

/// The outputs of the reference's columns at every t_k, as the C host
/// computes them.
fn replay(entry: &ModelEntry, inputs: &(Vec<String>, Vec<Vec<f64>>), outputs: &[String], opt: [f64; 4]) -> Vec<Vec<f64>> {
    let [start, stop, h, rtol] = opt;
    let in_vr: Vec<u32> = inputs.0[1..].iter().map(|n| common::vr(entry, n)).collect();
    let out_vr: Vec<u32> = outputs[1..].iter().map(|n| common::vr(entry, n)).collect();
    let c = common::instantiate(entry);
    let n = ((stop - start) / h).round() as usize;
    let mut row = 0;
    let mut y = vec![0.0; out_vr.len()];
    let mut result = Vec::with_capacity(n + 1);
    // SAFETY: c is a live instance; every array passed outlives its call
    // and holds as many values as the count given with it.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 1, rtol, start, 1, stop), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        for k in 0..=n {
            let t = start + k as f64 * h;
            while row + 1 < inputs.1.len() && inputs.1[row + 1][0] <= t + 1e-6 * h {
                row += 1;
            }
            if k == 0 {
                assert_eq!(fmi2SetReal(c, in_vr.as_ptr(), in_vr.len(), inputs.1[row][1..].as_ptr()), 0);
                assert_eq!(fmi2ExitInitializationMode(c), 0);
            } else {
                assert_eq!(fmi2DoStep(c, start + (k - 1) as f64 * h, h, 1), 0, "{} at step {k}", entry.identifier);
            }
            assert_eq!(fmi2GetReal(c, out_vr.as_ptr(), out_vr.len(), y.as_mut_ptr()), 0);
            result.push(std::iter::once(t).chain(y.iter().copied()).collect());
            if k < n {
                assert_eq!(fmi2SetReal(c, in_vr.as_ptr(), in_vr.len(), inputs.1[row][1..].as_ptr()), 0);
            }
        }
        fmi2FreeInstance(c);
    }
    result
}

#[test]
fn every_co_simulation_reference_replays_bit_for_bit() {
    for entry in registry::MODELS.iter().chain(registry::SYSTEMS) {
        let id = entry.identifier;
        let dir = folder(id);
        let inputs = csv(&dir.join(format!("{id}_in.csv")));
        let (names, reference) = csv(&dir.join(format!("{id}_ref.csv")));
        let got = replay(entry, &inputs, &names, options(&dir.join(format!("{id}_ref.opt"))));
        assert_eq!(got.len(), reference.len(), "{id}: rows");
        for (k, (a, b)) in got.iter().zip(&reference).enumerate() {
            for (j, (x, r)) in a.iter().zip(b).enumerate() {
                assert!(x.to_bits() == r.to_bits(), "{id}: {} at row {k} (t = {}): {x:e}, the reference {r:e}", names[j], b[0]);
            }
        }
    }
}
