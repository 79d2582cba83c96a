"""ISO 8608 random road profiles in the time domain (paper 003 §5.2).

Paper 003 eq. (30) shapes white noise with the first-order filter

    G(s) = 2π n0 √(G_q u) / (s + 2π f0)

(n0 = 0.1 m⁻¹, f0 = 0.0628 Hz as printed, u the speed [m/s]). Above f0 its
output has the one-sided temporal PSD G_q n0² u / f², which is ISO 8608's
displacement PSD G_d(n) = G_q (n/n0)⁻² seen at speed u (G(f) = G_d(f/u)/u),
provided the white noise has a ONE-SIDED PSD of 1 (two-sided 1/2). The paper
does not state the noise normalisation; this one makes the level right.

The filter is discretised exactly (an Ornstein–Uhlenbeck process sampled at
the step h), so the sampled sequence has the continuous process's
autocorrelation and no integration error at any h.

The white noise is the QuarterCar FMU's (`noise`): number k of a seed is
Box–Muller (cosine branch) on SplitMix64 outputs 2k and 2k+1, so the FMU
generating its road inside and this module make the same road from the
same seed (to the last digit or so: numpy's log and cos are not libm's).

The rear wheels see the front profile delayed by τ = (a+b)/u; eq. (31) is the
second-order Padé approximant of that delay (exact in magnitude, so the PSD
is unchanged; its phase is right only below ≈ 1/(2τ) Hz). `delay="pade"`
follows the paper, `delay="exact"` shifts the samples.

Sign: z_r > 0 is the road surface moving up [m].
"""
from __future__ import annotations

import numpy as np
from scipy import signal

#: Reference spatial frequency n0 [1/m], ISO 8608 and paper 003 eq. (30).
N0 = 0.1
#: Cut-off of the shaping filter f0 [Hz], paper 003 eq. (30) as printed.
F0 = 0.0628
#: ISO 8608 classes: G_q(n0) lower, mean, upper [m³] (paper 003 Table 4;
#: classes G and H and the E upper limit 8192 — printed 8492 — from ISO 8608).
CLASSES = {
    "A": (8e-6, 16e-6, 32e-6),
    "B": (32e-6, 64e-6, 128e-6),
    "C": (128e-6, 256e-6, 512e-6),
    "D": (512e-6, 1024e-6, 2048e-6),
    "E": (2048e-6, 4096e-6, 8192e-6),
    "F": (8192e-6, 16384e-6, 32768e-6),
    "G": (32768e-6, 65536e-6, 131072e-6),
    "H": (131072e-6, 262144e-6, 524288e-6),
}


def roughness(road_class: str) -> float:
    """Mean G_q(n0) [m³] of an ISO 8608 class 'A'…'H' (B: 64e-6; paper 003
    Table 4 prints 62e-6, the ISO geometric mean is 64e-6)."""
    return CLASSES[road_class.upper()][1]


def iso_psd(f, gq: float, speed: float):
    """ISO 8608 one-sided temporal PSD of road displacement [m²/Hz] at
    frequency f [Hz] and speed u [m/s]: G_q n0² u / f²."""
    return gq * N0 ** 2 * speed / np.asarray(f, dtype=float) ** 2


def profile(gq: float, speed: float, t_end: float, h: float, seed: int = 0) -> np.ndarray:
    """Road displacement z_r [m] at t = 0, h, …, t_end for roughness gq [m³]
    at speed [m/s]: the exact discretisation of eq. (30), reproducible by seed.
    Starts at z_r = 0 (the filter state is zero at t = 0)."""
    if speed <= 0 or h <= 0 or t_end <= 0 or gq < 0:
        raise ValueError("speed, h and t_end must be positive and gq non-negative")
    a = 2 * np.pi * F0                      # filter pole [1/s]
    g = 2 * np.pi * N0 * np.sqrt(gq * speed)  # filter gain
    phi = np.exp(-a * h)
    # OU process dz = -a z dt + g dW with E[dW²] = dt/2 (two-sided PSD 1/2):
    # one-step variance g²·(1/2)·(1 − φ²)/(2a).
    sd = g * np.sqrt(0.5 * (1 - phi ** 2) / (2 * a))
    n = int(round(t_end / h)) + 1
    xi = noise(seed, np.arange(n, dtype=np.uint64))
    xi[0] = 0.0
    return signal.lfilter([sd], [1.0, -phi], xi)


def _splitmix(seed: int, j: np.ndarray) -> np.ndarray:
    """Output j of SplitMix64 started at seed (uint64 arithmetic wraps)."""
    z = np.uint64(seed) + (j + np.uint64(1)) * np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def noise(seed: int, k: np.ndarray) -> np.ndarray:
    """Standard normal numbers k (uint64 indices) of the stream `seed`: the
    QuarterCar FMU's road noise (src/physics/road.rs)."""
    ulp = 1.0 / 2.0 ** 53
    u1 = ((_splitmix(seed, np.uint64(2) * k) >> np.uint64(11)) + np.uint64(1)).astype(np.float64) * ulp
    u2 = (_splitmix(seed, np.uint64(2) * k + np.uint64(1)) >> np.uint64(11)).astype(np.float64) * ulp
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


def delayed(z: np.ndarray, tau: float, h: float, method: str = "pade") -> np.ndarray:
    """The rear-wheel profile: z delayed by tau [s]. 'pade' is paper 003
    eq. (31) (second-order Padé, discretised by the bilinear transform),
    'exact' shifts by round(tau/h) samples (zeros before the road arrives)."""
    if method == "exact":
        k = int(round(tau / h))
        return np.concatenate([np.zeros(min(k, len(z))), z[:max(len(z) - k, 0)]])
    if method != "pade":
        raise ValueError(f"unknown delay method {method!r}")
    num = [tau ** 2 / 12, -tau / 2, 1.0]
    den = [tau ** 2 / 12, tau / 2, 1.0]
    b, a = signal.bilinear(num, den, fs=1.0 / h)
    return signal.lfilter(b, a, z)


def welch_psd(z: np.ndarray, h: float, seconds_per_segment: float = 20.0):
    """One-sided PSD estimate [m²/Hz] of a sampled profile (Welch, Hann)."""
    nper = min(len(z), int(seconds_per_segment / h))
    return signal.welch(z, fs=1.0 / h, nperseg=nper, detrend="linear")


def psd_check(z: np.ndarray, h: float, gq: float, speed: float,
              n_lo: float = 0.05, n_hi: float = 2.0):
    """Compare a profile with ISO 8608 over spatial frequencies [n_lo, n_hi]
    [1/m] (capped at 50 Hz): returns (slope of a log-log least-squares line,
    ISO −2; mean of PSD/ISO, 1 when the level is right). The level is the
    linear mean of the ratio: a log fit is biased low by the scatter of the
    estimate."""
    f, pxx = welch_psd(z, h)
    sel = (f >= n_lo * speed) & (f <= min(n_hi * speed, 50.0))
    slope = np.polyfit(np.log10(f[sel]), np.log10(pxx[sel]), 1)[0]
    return slope, float(np.mean(pxx[sel] / iso_psd(f[sel], gq, speed)))


def vehicle_inputs(gq: float, speed: float, t_end: float, h: float, wheelbase: float,
                   seed: int = 0, delay: str = "pade") -> np.ndarray:
    """Road inputs for four wheels, rows FL, FR, RL, RR [m]: independent
    left and right tracks (seeds seed, seed+1), rears delayed by wheelbase/u."""
    left = profile(gq, speed, t_end, h, seed)
    right = profile(gq, speed, t_end, h, seed + 1)
    tau = wheelbase / speed
    return np.vstack([left, right, delayed(left, tau, h, delay), delayed(right, tau, h, delay)])


def kmh(speed_kmh: float) -> float:
    """km/h → m/s."""
    return speed_kmh / 3.6


def main(argv=None):
    """Generate classes A–D at one speed, print the ISO 8608 check and plot
    the PSDs against the standard's lines."""
    import argparse
    from pathlib import Path
    ap = argparse.ArgumentParser(description="ISO 8608 road profiles (paper 003 eqs. (30)-(31))")
    ap.add_argument("--speed", type=float, default=60.0, help="vehicle speed [km/h]")
    ap.add_argument("--duration", type=float, default=200.0, help="profile length [s]")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "out" / "road")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    u, h = kmh(a.speed), 1e-3
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    for j, c in enumerate("ABCD"):
        z = profile(roughness(c), u, a.duration, h, seed=j)
        slope, level = psd_check(z, h, roughness(c), u)
        print(f"class {c}: G_q = {roughness(c):.3g} m^3, PSD slope {slope:.3f} (ISO -2), level {level:.3f} x ISO")
        f, p = welch_psd(z, h)
        sel = (f > 0.05 * u) & (f < 50)
        ax[0].loglog(f[sel], p[sel], color=f"C{j}", lw=0.7, label=f"class {c}, generated")
        ax[0].loglog(f[sel], iso_psd(f[sel], roughness(c), u), "k--", lw=0.8)
        t = h * np.arange(len(z))
        ax[1].plot(t[t < 10], 1e3 * z[t < 10], color=f"C{j}", lw=0.7, label=f"class {c}")
    ax[0].plot([], [], "k--", label="ISO 8608 mean of class")
    ax[0].set_xlabel("frequency [Hz]")
    ax[0].set_ylabel("one-sided PSD of z_r [m²/Hz]")
    ax[0].set_title(f"PSD at {a.speed:g} km/h")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("road height z_r [mm]")
    ax[1].set_title("first 10 s of each profile")
    for x in ax:
        x.grid(alpha=0.3, which="both")
        x.legend(fontsize=8)
    fig.suptitle("ISO 8608 road profiles by paper 003 eq. (30)")
    fig.tight_layout()
    a.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out / "road_psd.png", dpi=110)
    print("wrote", a.out / "road_psd.png")


if __name__ == "__main__":
    main()
