//! Force error vs communication step: each FMU against itself at 1 µs
//! steps (a peer against its twin of ours: same physics), both driven with
//! the input sampled at their own step, as a host would. The error so
//! includes the input's zero-order hold, which no exporter can avoid. The
//! first `SETTLE` seconds are left out: on its first step an FMU has no
//! previous input for the acceleration estimate (it uses a = 0).

use std::collections::HashMap;

use serde_json::{json, Value};

use crate::host::Fmu;
use crate::signal::{Input, INPUTS};
use crate::{Stepper, PEERS, R_LOAD, STEPS};

const H_REF: f64 = 1e-6;
const SETTLE: f64 = 0.1;

/// F after each step of `h` over `seconds`.
fn forces(fmu: &Fmu, input: Input, h: f64, seconds: f64) -> Result<Vec<f64>, String> {
    let n = (seconds / h).round() as usize;
    let mut inst = fmu.instance()?;
    let mut out = [0.0; 2];
    input
        .samples(h, n)
        .iter()
        .map(|&v| {
            inst.steps(&[v], R_LOAD, h, &mut out)?;
            Ok(out[0])
        })
        .collect()
}

/// Relative RMS error and max abs error [N] of `coarse` (step h) vs `fine` (step H_REF).
fn errors(coarse: &[f64], fine: &[f64], h: f64) -> (f64, f64) {
    let ratio = (h / H_REF).round() as usize;
    let skip = (SETTLE / h).round() as usize;
    let pairs: Vec<(f64, f64)> = coarse.iter().enumerate().skip(skip).map(|(k, &f)| (f, fine[(k + 1) * ratio - 1])).collect();
    let rms = |it: &mut dyn Iterator<Item = f64>| {
        let (sum, n) = it.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
        (sum / n as f64).sqrt()
    };
    let error = rms(&mut pairs.iter().map(|(a, b)| a - b));
    let scale = rms(&mut pairs.iter().map(|(_, b)| *b));
    (error / scale, pairs.iter().map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
}

pub fn table(fmus: &[Fmu], seconds: f64) -> Result<Vec<Value>, String> {
    let by_id: HashMap<&str, &Fmu> = fmus.iter().map(|f| (f.md.model_identifier.as_str(), f)).collect();
    let mut references: HashMap<(&str, &str), Result<Vec<f64>, String>> = HashMap::new();
    let mut rows = Vec::new();
    for fmu in fmus {
        let id = fmu.md.model_identifier.as_str();
        let ref_id = PEERS.iter().find(|(peer, _)| *peer == id).map_or(id, |(_, ours)| *ours);
        let Some(reference) = by_id.get(ref_id) else {
            println!("{id:<22} accuracy skipped: its reference {ref_id} is not in dist/");
            continue;
        };
        for input in INPUTS {
            references.entry((ref_id, input.name())).or_insert_with(|| forces(reference, input, H_REF, seconds));
            for h in STEPS {
                let run = references[&(ref_id, input.name())]
                    .as_ref()
                    .map_err(String::clone)
                    .and_then(|fine| Ok((forces(fmu, input, h, seconds)?, fine)));
                let (coarse, fine) = match run {
                    Ok(pair) => pair,
                    Err(e) => {
                        println!("{id:<22} {:<8} h = {:>6.1} ms  accuracy FAILED: {e}", input.name(), h * 1e3);
                        rows.push(json!({"identifier": id, "input": input.name(), "h": h, "error": e}));
                        continue;
                    }
                };
                let (rel_rms, max_abs) = errors(&coarse, fine, h);
                println!(
                    "{id:<22} {:<8} h = {:>6.1} ms  F error: {:>9.2e} rel. RMS, {:>9.3} N max",
                    input.name(),
                    h * 1e3,
                    rel_rms,
                    max_abs
                );
                rows.push(json!({"identifier": id, "reference": format!("{ref_id} at h = 1 us"), "input": input.name(),
                                 "h": h, "seconds": seconds, "settle_seconds_excluded": SETTLE, "force_rel_rms_error": rel_rms, "force_max_abs_error_n": max_abs}));
            }
        }
    }
    Ok(rows)
}
