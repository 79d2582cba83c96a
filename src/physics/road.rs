//! ISO 8608 random road profile as a height over distance, z(s) (paper 003
//! §5.2 gives the displacement PSD G_d(n) = G_d(n₀)·(n/n₀)^(−w), eq. (30)):
//! a sum of cosines over the standard's band of spatial frequencies, each
//! with the power of the PSD over its share of the band and a random phase
//! (harmonic superposition, Shinozuka's spectral representation).
//!
//! A height depends on (seed, s) alone: the same at any step, any speed,
//! after an FMU state restore and on every platform (libm gives the same
//! bits everywhere), and any point can be made again with no memory of the
//! path. `examples/road.py` makes the same road in numpy.
//!
//! The band [`N_LO`, `N_HI`] is split into [`TERMS`] bins of equal width in
//! log n; bin k holds one cosine at a frequency drawn inside it (so the
//! profile repeats nowhere) with amplitude √(2·G_d(n_k)·Δn_k), so the power
//! per bin is the PSD's, and the profile's mean is 0 and its variance
//! Σ A_k²/2 ≈ ∫ G_d dn over the band.

use std::f64::consts::PI;

/// Reference spatial frequency n₀ [1/m], ISO 8608 and paper 003 eq. (30).
pub const N0: f64 = 0.1;
/// ISO 8608's band of spatial frequencies [1/m] (wavelengths 90 m to 0.35 m).
pub const N_LO: f64 = 0.011;
pub const N_HI: f64 = 2.83;
/// Cosines in the band (log-spaced bins): about 106 per decade.
pub const TERMS: usize = 256;

/// ISO 8608 road classes and the geometric mean of each class's range of
/// G_d(n₀) [m³] (A: 16·10⁻⁶, each class 4 times the one before).
pub const CLASSES: [(char, f64); 8] =
    [('A', 16e-6), ('B', 64e-6), ('C', 256e-6), ('D', 1024e-6), ('E', 4096e-6), ('F', 16384e-6), ('G', 65536e-6), ('H', 262144e-6)];

/// One track of road: its cosines.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Spatial frequency [1/m], amplitude [m] and phase [rad] of each cosine.
    terms: Vec<(f64, f64, f64)>,
}

impl Profile {
    /// The track `seed` of roughness `g_q` = G_d(n₀) [m³] and waviness `w` [-].
    pub fn new(g_q: f64, w: f64, seed: u64) -> Self {
        let ratio = libm::log(N_HI / N_LO) / TERMS as f64;
        let terms = (0..TERMS as u64)
            .map(|k| {
                let (lo, hi) = (N_LO * libm::exp(ratio * k as f64), N_LO * libm::exp(ratio * (k + 1) as f64));
                let n = lo * libm::exp(ratio * uniform(seed, 2 * k));
                let g_d = g_q * libm::pow(n / N0, -w);
                (n, (2.0 * g_d * (hi - lo)).sqrt(), 2.0 * PI * uniform(seed, 2 * k + 1))
            })
            .collect();
        Profile { terms }
    }

    /// Height z [m] (> 0 up) and slope dz/ds [-] at distance `s` [m].
    pub fn at(&self, s: f64) -> (f64, f64) {
        self.terms.iter().fold((0.0, 0.0), |(z, dz), &(n, a, phi)| {
            let k = 2.0 * PI * n;
            let (sin, cos) = libm::sincos(k * s + phi);
            (z + a * cos, dz - a * k * sin)
        })
    }

    /// [`Profile::at`] at `s` (the same bits) and at `s − l`, the phase
    /// behind rotated as in [`Profile::at_with_rise_and_behind`].
    pub fn at_and_behind(&self, s: f64, behind: &[(f64, f64)]) -> [(f64, f64); 2] {
        self.terms.iter().zip(behind).fold([(0.0, 0.0); 2], |[ahead, back], (&(n, a, phi), &(sin_l, cos_l))| {
            let k = 2.0 * PI * n;
            let (sin, cos) = libm::sincos(k * s + phi);
            let (sin_r, cos_r) = (sin * cos_l - cos * sin_l, cos * cos_l + sin * sin_l);
            [(ahead.0 + a * cos, ahead.1 - a * k * sin), (back.0 + a * cos_r, back.1 - a * k * sin_r)]
        })
    }

    /// The sine and cosine of half the phase each cosine turns through
    /// over a distance `ds` [m] (β_k = π·n_k·ds), written into `out` (no
    /// allocation once it holds [`TERMS`]): what [`Profile::at_with_rise`]
    /// takes, made once per ds.
    pub fn half_turns(&self, ds: f64, out: &mut Vec<(f64, f64)>) {
        out.clear();
        out.extend(self.terms.iter().map(|&(n, _, _)| libm::sincos(PI * n * ds)));
    }

    /// [`Profile::at`] at `s` (the same bits), and the rise
    /// z(s) − z(s − ds) over the distance ds before it, from `half` =
    /// [`Profile::half_turns`] of ds. Each cosine's rise is
    /// cos θ − cos(θ − 2β) = −2·sin(θ − β)·sin β: no difference of two
    /// heights, so the rise keeps its digits for any ds down to 0 (its
    /// ratio to ds tends to the slope), and it costs no cosine more than
    /// the height.
    pub fn at_with_rise(&self, s: f64, half: &[(f64, f64)]) -> (f64, f64, f64) {
        self.terms.iter().zip(half).fold((0.0, 0.0, 0.0), |sum, (&(n, a, phi), &b)| {
            let k = 2.0 * PI * n;
            with_term(sum, a, k, libm::sincos(k * s + phi), b)
        })
    }

    /// [`Profile::at_with_rise`] at `s` (the same bits) and at `s − l`, a
    /// wheel on the same track `l` behind, from one sine and cosine per
    /// cosine: `behind` = [`Profile::half_turns`] of 2·l, the sine and
    /// cosine of each cosine's phase over l, and the phase behind is
    /// θ − k·l, rotated: cos(θ − kl) = cos θ·cos kl + sin θ·sin kl. The
    /// wheel behind costs four products a cosine instead of a sine and a
    /// cosine, and differs from `at_with_rise(s − l)` by rounding alone.
    pub fn at_with_rise_and_behind(&self, s: f64, half: &[(f64, f64)], behind: &[(f64, f64)]) -> [(f64, f64, f64); 2] {
        let terms = self.terms.iter().zip(half).zip(behind);
        terms.fold([(0.0, 0.0, 0.0); 2], |[ahead, back], ((&(n, a, phi), &b), &(sin_l, cos_l))| {
            let k = 2.0 * PI * n;
            let (sin, cos) = libm::sincos(k * s + phi);
            let rotated = (sin * cos_l - cos * sin_l, cos * cos_l + sin * sin_l);
            [with_term(ahead, a, k, (sin, cos), b), with_term(back, a, k, rotated, b)]
        })
    }

    /// The expected displacement PSD G_d(n) of a road of roughness `g_q`
    /// and waviness `w` [m³].
    pub fn psd(n: f64, g_q: f64, w: f64) -> f64 {
        g_q * libm::pow(n / N0, -w)
    }
}

/// `sum` of (height, slope, rise) with one cosine of amplitude `a` [m] and
/// wavenumber `k` [rad/m] added, its phase's sine and cosine `phase` and
/// its half turn's `half` ([`Profile::at_with_rise`]).
fn with_term(sum: (f64, f64, f64), a: f64, k: f64, (sin, cos): (f64, f64), (sin_b, cos_b): (f64, f64)) -> (f64, f64, f64) {
    (sum.0 + a * cos, sum.1 - a * k * sin, sum.2 - 2.0 * a * (sin * cos_b - cos * sin_b) * sin_b)
}

/// The seed of track `track` (0 left, 1 right, …) of the road `seed`: its
/// own stream, so the tracks are independent.
pub fn track_seed(seed: u64, track: u64) -> u64 {
    splitmix(seed, u64::MAX - track)
}

/// Uniform number `k` in [0, 1) of the stream `seed`.
fn uniform(seed: u64, k: u64) -> f64 {
    (splitmix(seed, k) >> 11) as f64 / (1u64 << 53) as f64
}

/// Output `j` of SplitMix64 (Steele, Lea, Flood 2014) started at `seed`.
fn splitmix(seed: u64, j: u64) -> u64 {
    let mut z = seed.wrapping_add(j.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The variance is the PSD's integral over the band (the profile's
    /// own, Σ A²/2, within 0.28 % of the closed form ∫ G_q·(n/n₀)^−w dn), and
    /// the profile's measured variance over 20 km approaches it.
    #[test]
    fn the_variance_is_the_psd_s_integral() {
        let (g_q, w) = (256e-6, 2.0);
        let p = Profile::new(g_q, w, 4);
        let sum: f64 = p.terms.iter().map(|t| t.1 * t.1 / 2.0).sum();
        let closed = g_q * N0 * N0 * (1.0 / N_LO - 1.0 / N_HI);
        // Σ A²/2 is within 0.14 % of the closed form (the band's discretisation).
        assert!((sum / closed - 1.0).abs() < 2.8e-3, "{sum} vs {closed}");
        let n = 200_000;
        let measured = (0..n).map(|k| p.at(0.1 * k as f64).0).map(|z| z * z).sum::<f64>() / n as f64;
        // Measured over 20 km: 1.0 % from it.
        assert!((measured / sum - 1.0).abs() < 0.02, "{measured} vs {sum}");
    }

    /// The slope is the height's derivative (central differences).
    #[test]
    fn the_slope_is_the_derivative_of_the_height() {
        let p = Profile::new(1024e-6, 2.0, 9);
        for s in [0.0, 3.7, 1234.5] {
            let d = 1e-5;
            let fd = (p.at(s + d).0 - p.at(s - d).0) / (2.0 * d);
            assert!((p.at(s).1 - fd).abs() < 1e-6, "s = {s}: {} vs {fd}", p.at(s).1);
        }
    }

    /// The rise is the difference of the heights where that keeps its
    /// digits (1 m), tends to slope·ds as ds → 0 (where the difference has
    /// none left), and leaves the height and slope the bits of `at`.
    #[test]
    fn the_rise_is_the_change_of_height_at_any_distance() {
        let p = Profile::new(1024e-6, 2.0, 3);
        let mut half = Vec::with_capacity(TERMS);
        for s in [0.0, 12.5, 1234.5] {
            p.half_turns(1.0, &mut half);
            let (z, dz, rise) = p.at_with_rise(s, &half);
            assert_eq!((z.to_bits(), dz.to_bits()), (p.at(s).0.to_bits(), p.at(s).1.to_bits()));
            // Both round each phase k·s (to 4e-12 rad at s = 1234.5 m).
            let difference = p.at(s).0 - p.at(s - 1.0).0;
            assert!((rise - difference).abs() < 1e-13, "s = {s}: {rise} vs {difference}");
            for ds in [1e-6, 1e-12, 1e-17] {
                p.half_turns(ds, &mut half);
                let rise = p.at_with_rise(s, &half).2;
                // The slope at the middle of the interval, to second order.
                let slope = p.at(s - 0.5 * ds).1;
                assert!((rise / ds - slope).abs() <= 1e-9 * slope.abs(), "s = {s}, ds = {ds}: {} vs {slope}", rise / ds);
            }
        }
    }

    /// The wheel behind, from the rotated phase, is the profile at s − l
    /// but for the rounding of the phases (each cosine's phase, near k·s,
    /// is known to a few ulps of its size: 4ε·(k·(s + l) + 2π) rad), and the
    /// wheel ahead is `at_with_rise` to the bit.
    #[test]
    fn the_wheel_behind_is_the_profile_a_wheelbase_back() {
        let p = Profile::new(1024e-6, 2.0, 5);
        let (mut half, mut behind) = (Vec::new(), Vec::new());
        for (s, l, ds) in [(3.0, 2.6, 0.1), (1234.5, 2.47, 1e-3), (0.0, 1.0, 0.5)] {
            p.half_turns(ds, &mut half);
            p.half_turns(2.0 * l, &mut behind);
            let [ahead, back] = p.at_with_rise_and_behind(s, &half, &behind);
            let direct = p.at_with_rise(s, &half);
            assert_eq!([ahead.0, ahead.1, ahead.2].map(f64::to_bits), [direct.0, direct.1, direct.2].map(f64::to_bits));
            let [at_ahead, at_back] = p.at_and_behind(s, &behind);
            assert_eq!((at_ahead.0.to_bits(), at_ahead.1.to_bits()), (p.at(s).0.to_bits(), p.at(s).1.to_bits()));
            assert_eq!((at_back.0.to_bits(), at_back.1.to_bits()), (back.0.to_bits(), back.1.to_bits()));
            let there = p.at_with_rise(s - l, &half);
            let phase = |&(n, _, _): &(f64, f64, f64)| 4.0 * f64::EPSILON * (2.0 * PI * n * (s + l) + 2.0 * PI);
            let height: f64 = p.terms.iter().map(|t| t.1 * (phase(t) + 4.0 * f64::EPSILON)).sum();
            let slope: f64 = p.terms.iter().map(|t| t.1 * 2.0 * PI * t.0 * (phase(t) + 4.0 * f64::EPSILON)).sum();
            assert!((back.0 - there.0).abs() <= height, "height at s = {s}, l = {l}: {} vs {}", back.0, there.0);
            assert!((back.2 - there.2).abs() <= 2.0 * height, "rise at s = {s}, l = {l}: {} vs {}", back.2, there.2);
            assert!((back.1 - there.1).abs() <= slope, "slope at s = {s}, l = {l}: {} vs {}", back.1, there.1);
        }
    }

    #[test]
    fn seeds_and_tracks_give_other_roads_and_the_same_seed_the_same_bits() {
        let (a, b) = (Profile::new(256e-6, 2.0, 1), Profile::new(256e-6, 2.0, 1));
        assert_eq!(a.at(17.3).0.to_bits(), b.at(17.3).0.to_bits());
        let (left, right) = (Profile::new(256e-6, 2.0, track_seed(1, 0)), Profile::new(256e-6, 2.0, track_seed(1, 1)));
        assert_ne!(left.at(17.3).0, right.at(17.3).0);
        assert_ne!(a.at(17.3).0, Profile::new(256e-6, 2.0, 2).at(17.3).0);
    }
}
