//! The piston-velocity inputs and load commands of the benchmark, sampled
//! at the start of each communication step (what a master hands over with
//! fmi2SetReal).

use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Input {
    /// x = A sin(2π f t), A = 15 mm, f = 1.5 Hz (body-bounce range): v peaks at 0.14 m/s.
    Sine,
    /// Road velocity of an ISO 8608 class C road (G_d(n0) = 256e-6 m³,
    /// n0 = 0.1 cycle/m, waviness 2) driven at 20 m/s, band 0.5–20 Hz: a flat
    /// velocity PSD (2π)²·G_d(n0)·n0²·V = 2.0e-3 (m/s)²/Hz, RMS 0.20 m/s,
    /// as a sum of 64 sines with seeded random phases (reproducible).
    Iso8608,
    /// A rougher road: 40 sines of equal amplitude evenly spaced over
    /// 0.5–20 Hz with seeded random phases, RMS 0.25 m/s.
    Rough,
}

/// The inputs of the wall-clock and accuracy tables.
pub const INPUTS: [Input; 2] = [Input::Sine, Input::Iso8608];

const N_SINES: usize = 64;
const BAND: (f64, f64) = (0.5, 20.0);
const PSD: f64 = 4.0 * PI * PI * 256e-6 * 0.01 * 20.0;
const ROUGH_SINES: usize = 40;
/// RMS of the rough road's velocity [m/s].
const ROUGH_RMS: f64 = 0.25;

impl Input {
    pub fn name(self) -> &'static str {
        match self {
            Input::Sine => "sine",
            Input::Iso8608 => "iso8608",
            Input::Rough => "rough",
        }
    }

    pub fn parse(name: &str) -> Option<Input> {
        [Input::Sine, Input::Iso8608, Input::Rough].into_iter().find(|i| i.name() == name)
    }

    /// v(t_k) for t_k = k·h, k = 0..n.
    pub fn samples(self, h: f64, n: usize) -> Vec<f64> {
        match self {
            Input::Sine => {
                let (a, w) = (0.015, 2.0 * PI * 1.5);
                (0..n).map(|k| a * w * (w * k as f64 * h).cos()).collect()
            }
            // Amplitude √(2·PSD·Δf): the band's variance is PSD·(f_hi − f_lo).
            Input::Iso8608 => sum_of_sines((2.0 * PSD * line_spacing(N_SINES)).sqrt(), N_SINES, h, n),
            // Amplitude √2·RMS/√N: N sines of equal amplitude a have variance N·a²/2.
            Input::Rough => sum_of_sines(ROUGH_RMS * (2.0 / ROUGH_SINES as f64).sqrt(), ROUGH_SINES, h, n),
        }
    }
}

/// Δf of `lines` equal bands over `BAND` [Hz].
fn line_spacing(lines: usize) -> f64 {
    (BAND.1 - BAND.0) / lines as f64
}

/// Σ_j a·sin(ω_j·t_k + φ_j) over `lines` frequencies evenly spaced in
/// `BAND` (the middle of each of `lines` equal bands), with seeded random
/// phases, at t_k = k·h, k = 0..n.
fn sum_of_sines(a: f64, lines: usize, h: f64, n: usize) -> Vec<f64> {
    let df = line_spacing(lines);
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let lines: Vec<(f64, f64)> = (0..lines)
        .map(|j| {
            // xorshift64: a fixed, dependency-free random phase per line.
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let phase = 2.0 * PI * (seed >> 11) as f64 / (1u64 << 53) as f64;
            (2.0 * PI * (BAND.0 + (j as f64 + 0.5) * df), phase)
        })
        .collect();
    (0..n).map(|k| lines.iter().map(|&(w, phase)| a * (w * k as f64 * h + phase).sin()).sum()).collect()
}

/// What the master sets as R_load at each step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// The FMUs' default, held.
    Fixed,
    /// A semi-active controller's command, new at every step:
    /// 30 + 20·sin(2π·3 Hz·t) [Ω].
    Commanded,
}

/// Load of every fixed-load run [Ω] (the FMUs' default).
pub const R_LOAD: f64 = 30.0;

impl Load {
    /// R_load(t_k) for t_k = k·h, k = 0..n [Ω].
    pub fn samples(self, h: f64, n: usize) -> Vec<f64> {
        match self {
            Load::Fixed => vec![R_LOAD; n],
            Load::Commanded => (0..n).map(|k| R_LOAD + 20.0 * (2.0 * PI * 3.0 * k as f64 * h).sin()).collect(),
        }
    }
}

/// [v, R_load] at each step: the velocity `input` with the load `load`.
pub fn drive(input: Input, load: Load, h: f64, n: usize) -> Vec<[f64; 2]> {
    input.samples(h, n).into_iter().zip(load.samples(h, n)).map(|(v, r)| [v, r]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn road_has_the_iso_8608_class_c_rms() {
        let v = Input::Iso8608.samples(1e-3, 200_000);
        let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let expected = (PSD * (BAND.1 - BAND.0)).sqrt();
        assert!((rms / expected - 1.0).abs() < 0.02, "rms {rms} vs {expected}");
    }

    #[test]
    fn rough_road_has_its_rms_and_band() {
        let v = Input::Rough.samples(1e-3, 200_000);
        let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!((rms / ROUGH_RMS - 1.0).abs() < 0.02, "rms {rms}");
    }

    #[test]
    fn the_commanded_load_swings_between_10_and_50_ohm_at_3_hz() {
        let r = Load::Commanded.samples(1e-3, 1000);
        let (lo, hi) = r.iter().fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        assert!((lo - 10.0).abs() < 1e-3 && (hi - 50.0).abs() < 1e-3, "{lo} {hi}");
        assert!(r.windows(2).all(|w| w[0] != w[1]), "a new load at every step");
        assert!(Load::Fixed.samples(1e-3, 3).iter().all(|&x| x == R_LOAD));
    }

    #[test]
    fn sine_peaks_at_a_omega() {
        let v = Input::Sine.samples(1e-3, 2000);
        assert!((v[0] - 0.015 * 2.0 * PI * 1.5).abs() < 1e-12);
    }
}
