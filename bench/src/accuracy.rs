//! Force error vs communication step, in two parts and as a host sees it
//! (docs/speed.md, "Accuracy per cost"):
//!
//! - **integration error**: the model at step h with its default settings
//!   against the same model, same h, same held inputs, in reference mode
//!   (`Model::reference(RTOL_REF)`: the general stiff integrator at a tight
//!   tolerance). It is what the model's own integrator adds. A model whose
//!   step is exact ignores reference mode: its two runs agree to the bit and
//!   the error is 0 by construction ("exact").
//! - **co-simulation error**: the reference-mode model at step h against
//!   the reference-mode model at `H_FINE`: what holding the input over the
//!   step and the acceleration estimate cost, the integration error left out.
//!
//! Both are computed at the model level (the registry's `Model`, initialised,
//! stepped with `step_physics` as the compute floor is), since reference mode
//! is no FMI setting.
//!
//! - **host-seen error**: each FMU at step h against the same FMU at `H_FINE`
//!   (a peer against its twin of ours: same physics), both through the FMI
//!   calls; it holds both parts.
//!
//! Every run is fed the input sampled at its own step, as a host would do.
//! The first `SETTLE` seconds are left out: on its first step a model has no
//! previous input for the acceleration estimate (it uses a = 0).

use std::collections::HashMap;
use std::time::Instant;

use serde_json::{json, Map, Value};

use crate::budget::{Scenario, SCENARIOS};
use crate::host::Fmu;
use crate::signal::{Input, INPUTS};
use crate::{floor, Stepper, PEERS, STEPS};

/// Relative tolerance of the reference mode (absolute tolerances scaled alike).
pub const RTOL_REF: f64 = 1e-10;
/// The fine step of the co-simulation and host-seen references [s].
pub const H_FINE: f64 = 1e-6;
/// Left out at the start of every comparison [s].
pub const SETTLE: f64 = 0.1;

/// How far one run of F is from its reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Error {
    /// RMS of the difference over RMS of the reference.
    pub rel_rms: f64,
    /// Largest absolute difference [N].
    pub max_abs: f64,
}

/// F after each step of `h` over `seconds`.
fn forces(s: &mut dyn Stepper, input: Input, h: f64, seconds: f64) -> Result<Vec<f64>, String> {
    let n = (seconds / h).round() as usize;
    forces_on(s, &crate::signal::drive(input, crate::signal::Load::Fixed, h, n), h)
}

/// F after each step of `h`, one per [v, R_load] of `inputs`.
fn forces_on(s: &mut dyn Stepper, inputs: &[[f64; 2]], h: f64) -> Result<Vec<f64>, String> {
    let mut out = [0.0; 2];
    inputs
        .iter()
        .map(|step| {
            s.steps(std::slice::from_ref(step), h, &mut out)?;
            Ok(out[0])
        })
        .collect()
}

/// F after each step of the registered model `id` (its `step_physics`, as
/// the floor), with its default settings or in reference mode at `rtol`.
pub fn model_forces(id: &str, rtol: Option<f64>, input: Input, h: f64, seconds: f64) -> Result<Vec<f64>, String> {
    let made = match rtol {
        None => floor::for_model(id),
        Some(rtol) => floor::reference_model(id, rtol),
    };
    let mut s = made.ok_or_else(|| format!("{id} is not in ehsa::registry::MODELS"))??;
    forces(s.as_mut(), input, h, seconds)
}

/// The integration error of registry model `id` in `scenario` at step `h`
/// over `seconds`: F with its default settings against F in reference
/// mode, both on the scenario's inputs.
pub fn scenario_integration_error(id: &str, scenario: &Scenario, h: f64, seconds: f64) -> Result<Error, String> {
    let n = (seconds / h).round() as usize;
    let inputs = scenario.inputs(h, n);
    let run = |rtol| -> Result<Vec<f64>, String> {
        let mut s = floor::make(id, rtol, &scenario.parameters()).ok_or_else(|| format!("{id} is not in ehsa::registry::MODELS"))??;
        forces_on(s.as_mut(), &inputs, h)
    };
    Ok(errors(&run(None)?, &run(Some(RTOL_REF))?, h, 1))
}

/// Simulated time of each scenario's integration error [s].
pub const SCENARIO_SECONDS: f64 = 1.0;

/// The table of docs/speed.md: every absorber's integration error in every
/// budget scenario at h = 1 ms, relative RMS of F.
pub fn scenario_table() -> Result<String, String> {
    let mut t = String::from("| FMU |");
    for s in SCENARIOS {
        t += &format!(" {} |", s.name);
    }
    t += "\n|---|";
    t += &"---|".repeat(SCENARIOS.len());
    for entry in ehsa::registry::MODELS {
        t += &format!("\n| `{}` |", entry.identifier);
        for s in SCENARIOS {
            let e = scenario_integration_error(entry.identifier, s, 1e-3, SCENARIO_SECONDS)?;
            t += &if e.rel_rms == 0.0 { " 0 (exact) |".to_string() } else { format!(" {:.1e} |", e.rel_rms) };
        }
    }
    Ok(t + "\n")
}

fn fmu_forces(fmu: &Fmu, input: Input, h: f64, seconds: f64) -> Result<Vec<f64>, String> {
    forces(&mut fmu.instance()?, input, h, seconds)
}

/// `coarse` (step h) against `fine` (step h / `ratio`, same start), compared
/// at the coarse communication points after `SETTLE`.
pub fn errors(coarse: &[f64], fine: &[f64], h: f64, ratio: usize) -> Error {
    let skip = (SETTLE / h).round() as usize;
    let pairs: Vec<(f64, f64)> = coarse.iter().enumerate().skip(skip).map(|(k, &f)| (f, fine[(k + 1) * ratio - 1])).collect();
    let rms = |it: &mut dyn Iterator<Item = f64>| {
        let (sum, n) = it.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
        (sum / n as f64).sqrt()
    };
    let error = rms(&mut pairs.iter().map(|(a, b)| a - b));
    let scale = rms(&mut pairs.iter().map(|(_, b)| *b));
    Error { rel_rms: error / scale, max_abs: pairs.iter().map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) }
}

/// Fine steps per step `h`.
fn ratio(h: f64) -> usize {
    (h / H_FINE).round() as usize
}

/// Adds `<key>_rel_rms`, `<key>_max_abs_n` and `<key>_reference` to `row`,
/// or `<key>_error` when a run failed.
fn record(row: &mut Map<String, Value>, key: &str, reference: String, result: &Result<Error, String>) {
    match result {
        Ok(e) => {
            row.insert(format!("{key}_rel_rms"), json!(e.rel_rms));
            row.insert(format!("{key}_max_abs_n"), json!(e.max_abs));
            row.insert(format!("{key}_reference"), json!(reference));
        }
        Err(e) => {
            row.insert(format!("{key}_error"), json!(e));
        }
    }
}

/// A fine reference, timed (it is the costly part of the table).
fn timed<T>(what: &str, run: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    let start = Instant::now();
    let result = run();
    println!("{what:<50} {:>7.1} s{}", start.elapsed().as_secs_f64(), if result.is_err() { "  FAILED" } else { "" });
    result
}

/// The two parts of the error of registry model `id` at step `h`, `fine`
/// being its reference-mode run at `H_FINE`: the integration error (and
/// whether reference mode changed no bit of F: an exact step) and the
/// co-simulation error.
struct Split {
    integration: Result<(Error, bool), String>,
    cosim: Result<Error, String>,
}

fn split(id: &str, input: Input, h: f64, seconds: f64, fine: &Result<Vec<f64>, String>) -> Split {
    let own = model_forces(id, None, input, h, seconds);
    let reference = model_forces(id, Some(RTOL_REF), input, h, seconds);
    let integration = match (&own, &reference) {
        (Ok(own), Ok(reference)) => Ok((errors(own, reference, h, 1), own == reference)),
        (Err(e), _) | (_, Err(e)) => Err(e.clone()),
    };
    let cosim = match (&reference, fine) {
        (Ok(reference), Ok(fine)) => Ok(errors(reference, fine, h, ratio(h))),
        (Err(e), _) | (_, Err(e)) => Err(e.clone()),
    };
    Split { integration, cosim }
}

fn show(result: &Result<Error, String>) -> String {
    result.as_ref().map_or_else(|_| "FAILED".into(), |e| format!("{:.2e}", e.rel_rms))
}

pub fn table(fmus: &[Fmu], seconds: f64) -> Result<Vec<Value>, String> {
    let by_id: HashMap<&str, &Fmu> = fmus.iter().map(|f| (f.md.model_identifier.as_str(), f)).collect();
    let mut fmu_references: HashMap<(&str, &str), Result<Vec<f64>, String>> = HashMap::new();
    let mut rows = Vec::new();
    for fmu in fmus {
        let id = fmu.md.model_identifier.as_str();
        let twin = PEERS.iter().find(|(peer, _)| *peer == id).map(|(_, ours)| *ours);
        let ref_id = twin.unwrap_or(id);
        let Some(reference) = by_id.get(ref_id) else {
            println!("{id:<22} accuracy skipped: its reference {ref_id} is not in dist/");
            continue;
        };
        for input in INPUTS {
            let name = input.name();
            fmu_references
                .entry((ref_id, name))
                .or_insert_with(|| timed(&format!("{ref_id} FMU, {name}, h = 1 us"), || fmu_forces(reference, input, H_FINE, seconds)));
            // The model-level parts are for our own FMUs (a peer is no
            // registry model; its twin's rows hold them).
            let model_fine = twin.is_none().then(|| {
                timed(&format!("{id} reference mode, {name}, h = 1 us"), || model_forces(id, Some(RTOL_REF), input, H_FINE, seconds))
            });
            for h in STEPS {
                let mut row = Map::new();
                row.insert("identifier".into(), json!(id));
                row.insert("input".into(), json!(name));
                row.insert("h".into(), json!(h));
                row.insert("seconds".into(), json!(seconds));
                row.insert("settle_seconds_excluded".into(), json!(SETTLE));
                let host = match &fmu_references[&(ref_id, name)] {
                    Ok(fine) => fmu_forces(fmu, input, h, seconds).map(|coarse| errors(&coarse, fine, h, ratio(h))),
                    Err(e) => Err(e.clone()),
                };
                record(&mut row, "fmu", format!("{ref_id} FMU at h = 1 us"), &host);
                let mut line = format!("{id:<22} {name:<8} h = {:>6.1} ms  F error rel. RMS:", h * 1e3);
                let mut failures = vec![("FMU", host.as_ref().err().cloned())];
                if let Some(fine) = &model_fine {
                    let Split { integration, cosim } = split(id, input, h, seconds, fine);
                    if let Ok((_, exact)) = &integration {
                        row.insert("integration_exact".into(), json!(exact));
                    }
                    let exact = matches!(integration, Ok((_, true)));
                    let integration = integration.map(|(e, _)| e);
                    let reference = format!("same model, h and held inputs, reference mode rtol = {RTOL_REF:e}");
                    record(&mut row, "integration", reference, &integration);
                    record(&mut row, "cosim", format!("reference mode (rtol = {RTOL_REF:e}) at h = 1 us"), &cosim);
                    line += &format!(
                        " integration {}{}, co-simulation {},",
                        show(&integration),
                        if exact { " (exact)" } else { "" },
                        show(&cosim)
                    );
                    failures.push(("integration", integration.err()));
                    failures.push(("co-simulation", cosim.err()));
                }
                println!("{line} FMU vs {ref_id} FMU at 1 us {}", show(&host));
                for (what, failure) in failures {
                    if let Some(e) = failure {
                        println!("{id:<22} {name:<8} h = {:>6.1} ms  {what} error FAILED: {e}", h * 1e3);
                    }
                }
                rows.push(Value::Object(row));
            }
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed-form model ignores reference mode: its integration error
    /// is exactly zero, to the bit.
    #[test]
    fn integration_error_of_a_closed_form_model_is_exactly_zero() {
        for input in INPUTS {
            let h = 1e-3;
            let default = model_forces("RackPinionEHSA", None, input, h, 0.3).unwrap();
            let reference = model_forces("RackPinionEHSA", Some(RTOL_REF), input, h, 0.3).unwrap();
            assert_eq!(default.len(), 300);
            assert_eq!(default, reference, "{}", input.name());
            assert_eq!(errors(&default, &reference, h, 1), Error { rel_rms: 0.0, max_abs: 0.0 });
        }
    }

    /// Reference mode runs for every registered model and gives finite forces.
    #[test]
    fn reference_mode_steps_every_registered_model() {
        for entry in ehsa::registry::MODELS {
            let f = model_forces(entry.identifier, Some(RTOL_REF), Input::Iso8608, 1e-3, 0.005).unwrap();
            assert!(f.len() == 5 && f.iter().all(|x| x.is_finite()), "{}: {f:?}", entry.identifier);
        }
    }

    /// The comparison picks the fine sample at each coarse communication point.
    #[test]
    fn errors_compare_at_the_communication_points() {
        let h = 1e-2;
        let fine: Vec<f64> = (1..=200 * ratio(h)).map(|k| k as f64 * H_FINE).collect();
        let coarse: Vec<f64> = (1..=200).map(|k| k as f64 * h).collect();
        let e = errors(&coarse, &fine, h, ratio(h));
        assert!(e.rel_rms < 1e-12 && e.max_abs < 1e-12, "{e:?}");
        let off: Vec<f64> = coarse.iter().map(|f| f * 1.01).collect();
        assert!((errors(&off, &fine, h, ratio(h)).rel_rms - 0.01).abs() < 1e-9);
    }
}
