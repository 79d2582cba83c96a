//! The QuarterCar's figure, from a run of the model at build time: body,
//! wheel and road heights on its generated road.

use ehsa::registry::ModelEntry;

use super::run::Run;
use crate::plot::{Chart, Series};

/// Passive damper [N·s/m] in the absorber's place: paper 002's B2, the
/// damper its quarter car has before the absorber replaces it.
pub const C_P: f64 = 1000.0;
/// Simulated time [s] and step [s].
pub const DURATION: f64 = 4.0;
pub const H: f64 = 1e-3;

/// Road, wheel and body heights [mm] against time [s], and the roughness
/// [m³] and speed [m/s] of the road (the start values).
fn compute(entry: &ModelEntry) -> Result<(Vec<Series>, f64, f64), String> {
    let mut run = Run::new(entry, &[("c_p", C_P)])?;
    run.initialize()?;
    let names = [("road, z_r", "z_r"), ("wheel, z_wheel", "z_wheel"), ("body, z_body", "z_body")];
    let mut series: Vec<Series> = names.iter().map(|(label, _)| Series { label: label.to_string(), points: Vec::new() }).collect();
    for k in 1..=(DURATION / H).round() as usize {
        run.step(H)?;
        for (s, (_, name)) in series.iter_mut().zip(names) {
            s.points.push((k as f64 * H, run.get(name)? * 1e3));
        }
    }
    Ok((series, run.get("G_q")?, run.get("speed")?))
}

pub fn html(entry: &ModelEntry) -> Result<String, String> {
    let (series, g_q, speed) = compute(entry)?;
    let chart = Chart { x_label: "time t [s]", y_label: "height from static equilibrium [mm]", log_x: false, series };
    Ok(format!(
        "<figure>{}<figcaption>The first {DURATION} s of the generated road (G_q = {g_q} m³, {speed:.2} m/s, the start values) under the wheel and \
the body, with no absorber force (F_absorber = 0) and a passive damper c_p = {C_P} N·s/m (paper 002's B2) in the absorber's place, \
the other parameters at their start values, at {} ms steps.</figcaption></figure>\n",
        chart.svg()?,
        H * 1e3
    ))
}
