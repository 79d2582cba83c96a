//! The figures of an absorber, from runs of the model at build time: its
//! force–velocity loops on a sinusoidal stroke, and the mean electrical
//! power into the load over a sweep of R_load.

use std::f64::consts::PI;

use ehsa::registry::ModelEntry;

use super::run::Run;
use crate::plot::{Chart, Series};

/// Stroke amplitude [m] about mid stroke: within every design's travel (the
/// pneumatic cylinder's is ±50 mm) and long enough that its chambers reach
/// the receiver pressure and deliver.
pub const AMPLITUDE: f64 = 0.04;
/// Frequencies [Hz] of the force–velocity loops.
pub const FREQUENCIES: [f64; 3] = [0.5, 1.0, 2.0];
/// Frequency [Hz] of the load sweep.
pub const SWEEP_FREQUENCY: f64 = 1.0;
/// Loads [Ω] of the sweep: 1 Ω to 1 kΩ, four a decade.
pub fn loads() -> impl Iterator<Item = f64> {
    (0..=12).map(|k| libm::pow(10.0, k as f64 / 4.0))
}
/// Communication step [s], as a master would run the FMU.
pub const H: f64 = 1e-3;
/// A run is steady once the mean powers of a period are within this share
/// of the period before's (or of the larger of the two, where they are
/// near 0); the figures show that period.
pub const SETTLED: f64 = 0.01;
/// Periods run at most; a run that has not settled by then shows its last.
pub const MAX_PERIODS: usize = 40;

/// The period of one stroke that the figures show.
pub struct Period {
    /// (v [m/s], F [N]) after each step, v the velocity held over the step.
    pub points: Vec<(f64, f64)>,
    /// Mean electrical power into the load [W] (ΔE_elec over the period).
    pub p_elec: f64,
    /// Mean mechanical power absorbed, F·v [W] (ΔE_mech over the period).
    pub p_mech: f64,
    /// Periods run from the start values, this one the last.
    pub periods: usize,
}

impl Period {
    /// Steady after `before`: the same mean powers within [`SETTLED`].
    fn settled(&self, before: &Period) -> bool {
        let near = |a: f64, b: f64| (a - b).abs() <= SETTLED * a.abs().max(b.abs()).max(1e-3);
        near(self.p_elec, before.p_elec) && near(self.p_mech, before.p_mech)
    }
}

/// A sinusoidal stroke x = AMPLITUDE·sin(2π·f·t) at `frequency` [Hz], the
/// model at its start values but `parameters` (and R_load [Ω] if given),
/// run period by period until it is steady.
pub fn stroke(entry: &ModelEntry, parameters: &[(&str, f64)], frequency: f64, r_load: Option<f64>) -> Result<Period, String> {
    let w = 2.0 * PI * frequency;
    let v = |t: f64| AMPLITUDE * w * libm::cos(w * t);
    let mut run = Run::new(entry, parameters)?;
    if let Some(r) = r_load {
        run.set("R_load", r)?;
    }
    run.set("v", v(0.0))?;
    run.initialize()?;
    let n = (1.0 / (frequency * H)).round() as usize;
    let mut last: Option<Period> = None;
    for periods in 1..=MAX_PERIODS {
        let start = (run.get("E_elec")?, run.get("E_mech")?);
        let mut points = Vec::with_capacity(n);
        for k in (periods - 1) * n..periods * n {
            // The velocity at mid step, held over it: x follows the sinusoid.
            let vk = v((k as f64 + 0.5) * H);
            run.set("v", vk)?;
            run.step(H)?;
            points.push((vk, run.get("F")?));
        }
        let time = n as f64 * H;
        let (p_elec, p_mech) = ((run.get("E_elec")? - start.0) / time, (run.get("E_mech")? - start.1) / time);
        let period = Period { points, p_elec, p_mech, periods };
        if last.as_ref().is_some_and(|before| period.settled(before)) {
            return Ok(period);
        }
        last = Some(period);
    }
    last.ok_or_else(|| "no period run".into())
}

/// What the two figures of an absorber plot.
pub struct Figures {
    /// R_load [Ω] of the loops (the input's start value).
    pub r_load: f64,
    /// One loop per entry of [`FREQUENCIES`].
    pub loops: Vec<Period>,
    /// (R_load [Ω], the period at [`SWEEP_FREQUENCY`]) for each of [`loads`].
    pub sweep: Vec<(f64, Period)>,
}

impl Figures {
    /// Run `entry` with `parameters` set before initialisation.
    pub fn compute(entry: &ModelEntry, parameters: &[(&str, f64)]) -> Result<Figures, String> {
        let r_load = Run::new(entry, parameters)?.get("R_load")?;
        let loops = FREQUENCIES.iter().map(|&f| stroke(entry, parameters, f, None)).collect::<Result<_, _>>()?;
        let sweep = loads().map(|r| Ok((r, stroke(entry, parameters, SWEEP_FREQUENCY, Some(r))?))).collect::<Result<_, String>>()?;
        Ok(Figures { r_load, loops, sweep })
    }

    pub fn loops_chart(&self) -> Chart {
        let series = FREQUENCIES.iter().zip(&self.loops).map(|(f, p)| Series { label: format!("{f} Hz"), points: p.points.clone() });
        Chart { x_label: "piston velocity v [m/s]", y_label: "absorber force F [N]", log_x: false, series: series.collect() }
    }

    pub fn power_chart(&self) -> Chart {
        let line = |label: &str, of: fn(&Period) -> f64| Series {
            label: label.into(),
            points: self.sweep.iter().map(|(r, p)| (*r, of(p))).collect(),
        };
        Chart {
            x_label: "load resistance R_load [Ω]",
            y_label: "mean power [W]",
            log_x: true,
            series: vec![line("P_elec, into the load", |p| p.p_elec), line("F·v, absorbed", |p| p.p_mech)],
        }
    }

    /// The two figures with their captions, for `documentation/index.html`.
    pub fn html(&self) -> Result<String, String> {
        let mm = AMPLITUDE * 1e3;
        let freqs = listed(FREQUENCIES.iter());
        let periods = listed(self.loops.iter().map(|p| p.periods));
        Ok(format!(
            "<figure>{}<figcaption>Force against velocity over one period of a sinusoidal stroke of ±{mm} mm at {} Hz, R_load = {} Ω, \
the other parameters at their start values, at {} ms steps. Each run starts from the start values and goes on period by period until \
the mean electrical and mechanical powers of a period are within {} % of the period before's (here after {} periods); that period is \
shown. v &gt; 0 is extension and F &gt; 0 tension, so an absorber's loops lie mostly where F·v &gt; 0.</figcaption></figure>\n\
<figure>{}<figcaption>Mean electrical power into the load and mean mechanical power absorbed (F·v) against R_load, over the steady \
period (as above) of a sinusoidal stroke of ±{mm} mm at {SWEEP_FREQUENCY} Hz, the other parameters at their start values.</figcaption></figure>\n",
            self.loops_chart().svg()?,
            freqs,
            self.r_load,
            H * 1e3,
            SETTLED * 100.0,
            periods,
            self.power_chart().svg()?,
        ))
    }
}

/// "a, b and c".
fn listed<T: std::fmt::Display>(items: impl Iterator<Item = T>) -> String {
    let items: Vec<String> = items.map(|x| x.to_string()).collect();
    match items.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use ehsa::registry::{self, ModelEntry};

    use super::{Figures, Run, AMPLITUDE, FREQUENCIES, MAX_PERIODS, SWEEP_FREQUENCY};

    fn rack_pinion() -> &'static ModelEntry {
        registry::by_identifier("RackPinionEHSA").expect("registered")
    }

    /// c_eq of the rack-pinion by paper 001 eq. (16) [N·s/m] at `r` [Ω],
    /// from the model's own parameters with `parameters` set.
    fn damping(parameters: &[(&str, f64)], r: f64) -> f64 {
        let mut run = Run::new(rack_pinion(), parameters).unwrap();
        run.initialize().unwrap();
        let p = |name| run.get(name).unwrap();
        p("G") * p("G") * p("ke") * p("kt") / (p("eta_g") * (p("R_i") + r)) + p("k_v")
    }

    /// The plotted loops of the rack-pinion are F = c_eq·v (its rigid
    /// inertia m_eq is the vehicle's to carry, not in F): each loop's peak
    /// force is V·c_eq of the closed form, at the default G and at twice
    /// it, where c_eq grows as G² (but for the viscous k_v), so the peak
    /// force grows by the closed form's ratio c_eq(2G)/c_eq(G) ≈ 4.
    #[test]
    fn the_plotted_loops_follow_the_closed_form_and_grow_with_the_gear_ratio() {
        let g = Run::new(rack_pinion(), &[]).unwrap().get("G").unwrap();
        let (mut peaks, mut dampings) = (Vec::new(), Vec::new());
        for parameters in [vec![("G", g)], vec![("G", 2.0 * g)]] {
            let figures = Figures::compute(rack_pinion(), &parameters).unwrap();
            let c = damping(&parameters, figures.r_load);
            dampings.push(c);
            let chart = figures.loops_chart();
            let mut at = Vec::new();
            for (f, series) in FREQUENCIES.iter().zip(&chart.series) {
                let expected = AMPLITUDE * 2.0 * PI * f * c;
                let plotted = series.points.iter().fold(0.0_f64, |m, p| m.max(p.1.abs()));
                // The 1 ms samples miss the crest by up to half a step:
                // 1 − cos(ω·h/2) = 2·10⁻⁵ at 2 Hz.
                assert!(
                    (plotted / expected - 1.0).abs() < 4e-5,
                    "G = {}, {f} Hz: plotted {plotted} N, closed form {expected} N",
                    parameters[0].1
                );
                at.push(plotted);
            }
            peaks.push(at);
        }
        for (k, f) in FREQUENCIES.iter().enumerate() {
            let (ratio, expected) = (peaks[1][k] / peaks[0][k], dampings[1] / dampings[0]);
            assert!(
                expected > 3.9 && (ratio / expected - 1.0).abs() < 4e-5,
                "{f} Hz: twice G multiplies the peak force by {ratio}, the closed form by {expected}"
            );
        }
    }

    /// The plotted mean electrical power of the rack-pinion is the
    /// generator law's, R·(ke·G·V)²/(2·(R_i + R)²) (the inductance changes
    /// it by under 10⁻⁵ at 1 Hz), at every load of the sweep: most at the
    /// matched load R = R_i.
    #[test]
    fn the_plotted_power_sweep_is_the_generator_law() {
        let figures = Figures::compute(rack_pinion(), &[]).unwrap();
        let run = Run::new(rack_pinion(), &[]).unwrap();
        let p = |name| run.get(name).unwrap();
        let emf = p("ke") * p("G") * AMPLITUDE * 2.0 * PI * SWEEP_FREQUENCY;
        let chart = figures.power_chart();
        for &(r, plotted) in &chart.series[0].points {
            let expected = r * emf * emf / (2.0 * (p("R_i") + r) * (p("R_i") + r));
            assert!((plotted / expected - 1.0).abs() < 1e-4, "{r} Ω: plotted {plotted} W, generator law {expected} W");
        }
    }

    /// Every absorber's figures show a steady period that absorbs power
    /// (F·v > 0 on average: the sign convention, F in tension for v > 0 in
    /// extension) and delivers less than it absorbs.
    #[test]
    fn every_absorber_absorbs_more_than_it_delivers_in_its_figures() {
        for entry in registry::MODELS {
            let figures = Figures::compute(entry, &[]).unwrap();
            let periods = figures.loops.iter().chain(figures.sweep.iter().map(|(_, p)| p));
            for (k, p) in periods.enumerate() {
                let at = format!("{} run {k}: P_elec {} W, F·v {} W", entry.identifier, p.p_elec, p.p_mech);
                assert!(p.periods < MAX_PERIODS, "{at}: not steady after {} periods", p.periods);
                assert!(p.p_mech > 0.0 && p.p_elec >= 0.0 && p.p_elec < p.p_mech, "{at}");
            }
        }
    }
}
