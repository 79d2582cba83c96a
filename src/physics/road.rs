//! ISO 8608 random road profile in the time domain (paper 003 §5.2,
//! eq. (30)): white noise shaped by G(s) = 2π·n₀·√(G_q·u) / (s + 2π·f₀),
//! discretised exactly (an Ornstein–Uhlenbeck process sampled at each
//! step), so the samples have the continuous process's statistics at any
//! step size. The white noise has a one-sided PSD of 1, which makes the
//! level ISO 8608's G_d(n) = G_q·(n/n₀)⁻² above f₀.
//!
//! The noise is a counter-based stream (SplitMix64 of the sample index,
//! Box–Muller), so that any sample can be made again from (seed, index)
//! alone: in a restored FMU state, on another platform (libm gives the same
//! bits everywhere) and in a few lines of numpy (`examples/road.py`).

/// Reference spatial frequency n₀ [1/m], ISO 8608 and paper 003 eq. (30).
pub const N0: f64 = 0.1;
/// Cut-off of the shaping filter f₀ [Hz], paper 003 eq. (30) as printed.
pub const F0: f64 = 0.0628;

/// ISO 8608 road classes and the geometric mean of each class's range of
/// G_d(n₀) [m³] (A: 16·10⁻⁶, each class 4 times the one before).
pub const CLASSES: [(char, f64); 8] =
    [('A', 16e-6), ('B', 64e-6), ('C', 256e-6), ('D', 1024e-6), ('E', 4096e-6), ('F', 16384e-6), ('G', 65536e-6), ('H', 262144e-6)];

/// The road height after a step of `h` [s] from `z` [m], for roughness
/// `g_q` [m³] at speed `u` [m/s], with `xi` a standard normal number:
/// z' = φ·z + σ·ξ, φ = e^{−2πf₀h}, σ² = g²·(1 − φ²)/(4·2πf₀) (the
/// one-step variance of dz = −2πf₀·z dt + g dW with E[dW²] = dt/2).
pub fn next(z: f64, h: f64, g_q: f64, u: f64, xi: f64) -> f64 {
    let a = 2.0 * std::f64::consts::PI * F0;
    let g = 2.0 * std::f64::consts::PI * N0 * (g_q * u).sqrt();
    let phi = libm::exp(-a * h);
    phi * z + g * (0.5 * (1.0 - phi * phi) / (2.0 * a)).sqrt() * xi
}

/// Standard normal number `k` of the stream `seed`: Box–Muller on the
/// uniforms 2k and 2k + 1 (the cosine branch only, so each number depends
/// on its own index alone).
pub fn normal(seed: u64, k: u64) -> f64 {
    const ULP: f64 = 1.0 / (1u64 << 53) as f64;
    let u1 = ((splitmix(seed, 2 * k) >> 11) + 1) as f64 * ULP; // (0, 1]: ln is finite
    let u2 = (splitmix(seed, 2 * k + 1) >> 11) as f64 * ULP;
    (-2.0 * libm::log(u1)).sqrt() * libm::cos(2.0 * std::f64::consts::PI * u2)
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

    #[test]
    fn the_noise_is_standard_normal() {
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|k| normal(7, k)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        let kurt = xs
            .iter()
            .map(|x| {
                let d2 = (x - mean) * (x - mean);
                d2 * d2
            })
            .sum::<f64>()
            / n as f64
            / (var * var);
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01 && (kurt - 3.0).abs() < 0.05, "{mean} {var} {kurt}");
        // neighbours and seeds are uncorrelated
        let lag1 = xs.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / n as f64;
        let cross = (0..n).map(|k| normal(7, k) * normal(8, k)).sum::<f64>() / n as f64;
        assert!(lag1.abs() < 0.01 && cross.abs() < 0.01, "{lag1} {cross}");
    }

    #[test]
    fn the_process_has_the_ornstein_uhlenbeck_variance() {
        // Stationary variance g²/(4a) at any step size.
        let (g_q, u): (f64, f64) = (256e-6, 60.0 / 3.6);
        let a = 2.0 * std::f64::consts::PI * F0;
        let g = 2.0 * std::f64::consts::PI * N0 * (g_q * u).sqrt();
        for h in [1e-3, 0.5] {
            let mut z = 0.0;
            let (mut sum2, n) = (0.0, 400_000u64);
            for k in 0..n {
                z = next(z, h, g_q, u, normal(3, k));
                sum2 += z * z;
            }
            let var = sum2 / n as f64;
            let expected = g * g / (4.0 * a);
            // the samples are correlated over 1/a = 2.5 s: n·h/2.5 s independent ones
            let rel = 4.0 / ((n as f64 * h / 2.5).sqrt());
            assert!((var / expected - 1.0).abs() < rel.max(0.05), "h = {h}: {var} vs {expected}");
        }
    }
}
