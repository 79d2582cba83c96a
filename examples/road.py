"""ISO 8608 random road profiles as heights over distance (paper 003 §5.2).

ISO 8608 (paper 003 eq. (30)) gives the road's one-sided displacement PSD
over spatial frequency n [cycles/m]:

    G_d(n) = G_d(n0)·(n/n0)^(−w),  n0 = 0.1 m⁻¹,  w the waviness (2 by default)

The profile is a sum of cosines over the standard's band 0.011–2.83
cycles/m (harmonic superposition): the band is split into 256 bins of
equal width in log n, bin k holds one cosine at a frequency n_k drawn
inside it, with amplitude √(2·G_d(n_k)·Δn_k) (the PSD's power over the
bin) and a uniform random phase φ_k:

    z(s) = Σ_k A_k·cos(2π·n_k·s + φ_k)

The draws are SplitMix64 outputs 2k (frequency) and 2k + 1 (phase) of the
stream `seed`, so a height depends on (seed, s) alone: this module and the
QuarterCar FMU (src/physics/road.rs), which generates its road inside, make
the same road from the same seed, to the last bit or so (numpy's exp, pow
and cos are not libm's in the last bit). A car at speed u is at s = u·t;
the FMU takes the step's instants on the grid of whole nanoseconds, as
`profile` does.

The rear wheels run over the front track's road a wheelbase later: at
s − wheelbase exactly, or through paper 003 eq. (31), the second-order
Padé approximant of the delay τ = wheelbase/u (exact in magnitude, so the
PSD is kept; its phase is right only below ≈ 1/(2τ) Hz).

Sign: z_r > 0 is the road surface moving up [m].
"""
from __future__ import annotations

import math

import numpy as np
from scipy import optimize, signal

#: Reference spatial frequency n0 [1/m], ISO 8608 and paper 003 eq. (30).
N0 = 0.1
#: ISO 8608's band of spatial frequencies [1/m] (wavelengths 90 m to 0.35 m).
N_LO, N_HI = 0.011, 2.83
#: Cosines in the band (log-spaced bins).
TERMS = 256
#: ISO 8608 classes: G_d(n0) lower, mean, upper [m³] (paper 003 Table 4;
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
_MASK = (1 << 64) - 1


def roughness(road_class: str) -> float:
    """Mean G_d(n0) [m³] of an ISO 8608 class 'A'…'H' (B: 64e-6; paper 003
    Table 4 prints 62e-6, the ISO geometric mean is 64e-6)."""
    return CLASSES[road_class.upper()][1]


def iso_psd(n, gq: float, waviness: float = 2.0):
    """ISO 8608 displacement PSD G_d(n) [m³] at spatial frequency n [1/m]."""
    return gq * (np.asarray(n, dtype=float) / N0) ** -waviness


def iso_band_power(a: float, b: float, gq: float, waviness: float = 2.0) -> float:
    """∫ G_d(n) dn over [a, b] [m²]: the variance the band contributes."""
    if waviness == 1.0:
        return gq * N0 * math.log(b / a)
    return gq * N0 ** waviness * (a ** (1 - waviness) - b ** (1 - waviness)) / (waviness - 1)


def splitmix(seed: int, j: int) -> int:
    """Output j of SplitMix64 (Steele, Lea, Flood 2014) started at seed."""
    z = (seed + (j + 1) * 0x9E3779B97F4A7C15) & _MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return z ^ (z >> 31)


def uniform(seed: int, k: int) -> float:
    """Uniform number k in [0, 1) of the stream seed (53 bits)."""
    return (splitmix(seed, k) >> 11) / float(1 << 53)


def track_seed(seed: int, track: int) -> int:
    """The seed of track `track` (0 left, 1 right) of the road `seed`: its
    own stream, so the tracks are independent."""
    return splitmix(seed, (_MASK - track) & _MASK)


class Profile:
    """One track of road: the cosines of roughness gq = G_d(n0) [m³],
    waviness w [-] and seed, in the FMU's order and arithmetic."""

    def __init__(self, gq: float, waviness: float = 2.0, seed: int = 0):
        if gq < 0:
            raise ValueError("gq must be non-negative")
        ratio = math.log(N_HI / N_LO) / TERMS
        n, amplitude, phase = (np.empty(TERMS) for _ in range(3))
        for k in range(TERMS):
            lo, hi = N_LO * math.exp(ratio * k), N_LO * math.exp(ratio * (k + 1))
            n[k] = lo * math.exp(ratio * uniform(seed, 2 * k))
            g_d = gq * math.pow(n[k] / N0, -waviness)
            amplitude[k] = math.sqrt(2.0 * g_d * (hi - lo))
            phase[k] = 2.0 * math.pi * uniform(seed, 2 * k + 1)
        self.n, self.amplitude, self.phase = n, amplitude, phase

    def at(self, s) -> np.ndarray:
        """Height z [m] at distances s [m], the terms summed in the FMU's order."""
        s = np.asarray(s, dtype=float)
        z = np.zeros_like(s)
        for n, a, phi in zip(self.n, self.amplitude, self.phase):
            z += a * np.cos(2.0 * math.pi * n * s + phi)
        return z

    def variance(self) -> float:
        """The profile's variance Σ A_k²/2 [m²]."""
        return float(np.sum(self.amplitude ** 2) / 2)


def on_grid(t) -> np.ndarray:
    """Times [s] on the grid of whole nanoseconds, rounded half away from
    zero as the FMU rounds them."""
    ns = np.asarray(t, dtype=float) * 1e9
    return np.sign(ns) * np.floor(np.abs(ns) + 0.5) / 1e9


def profile(gq: float, speed: float, t_end: float, h: float, seed: int = 0, waviness: float = 2.0) -> np.ndarray:
    """Road height z_r [m] under a car at speed [m/s] at t = 0, h, …, t_end
    on the track `seed`: the QuarterCar FMU's z_r at the end of each step."""
    if speed <= 0 or h <= 0 or t_end <= 0 or gq < 0:
        raise ValueError("speed, h and t_end must be positive and gq non-negative")
    t = h * np.arange(int(round(t_end / h)) + 1)
    return Profile(gq, waviness, seed).at(speed * on_grid(t))


def delayed(z: np.ndarray, tau: float, h: float) -> np.ndarray:
    """z delayed by tau [s] through paper 003 eq. (31) (second-order Padé,
    discretised by the bilinear transform), started in steady state at z[0]."""
    num = [tau ** 2 / 12, -tau / 2, 1.0]
    den = [tau ** 2 / 12, tau / 2, 1.0]
    b, a = signal.bilinear(num, den, fs=1.0 / h)
    return signal.lfilter(b, a, z, zi=signal.lfilter_zi(b, a) * z[0])[0]


def psd_check(z: np.ndarray, ds: float, gq: float, waviness: float = 2.0,
              n_lo: float = N_LO, n_hi: float = N_HI, bands: int = 8):
    """Compare a profile sampled every ds [m] (a car's samples: ds = u·h)
    with ISO 8608 over [n_lo, n_hi] [1/m]. The power of a Hann-windowed
    periodogram in `bands` log-spaced bands is fitted with the ISO law's
    band integrals, G·∫(n/n0)^(−w') dn, for G and w'. Returns (slope −w',
    level G/gq, power: the measured band power over ISO's for gq and w)."""
    n, pxx = signal.periodogram(z, fs=1.0 / ds, window="hann", detrend="constant")
    dn = n[1] - n[0]
    n_hi = min(n_hi, 0.5 / ds)
    edges = np.geomspace(n_lo, n_hi, bands + 1)
    measured = np.array([np.sum(pxx[(n >= a) & (n < b)]) * dn for a, b in zip(edges[:-1], edges[1:])])

    def misfit(w):
        log_model = np.log([iso_band_power(a, b, 1.0, w) for a, b in zip(edges[:-1], edges[1:])])
        log_g = np.mean(np.log(measured) - log_model)
        return np.sum((np.log(measured) - log_model - log_g) ** 2), log_g

    w_fit = optimize.minimize_scalar(lambda w: misfit(w)[0], bounds=(0.5, 4.0), method="bounded",
                                     options={"xatol": 1e-6}).x
    power = measured.sum() / iso_band_power(n_lo, n_hi, gq, waviness)
    return -w_fit, math.exp(misfit(w_fit)[1]) / gq, power


def vehicle_inputs(gq: float, speed: float, t_end: float, h: float, wheelbase: float,
                   seed: int = 0, delay: str = "pade", waviness: float = 2.0) -> np.ndarray:
    """Road inputs for four wheels, rows FL, FR, RL, RR [m]: independent left
    and right tracks (`track_seed`), the rears a wheelbase behind, at
    s − wheelbase ('exact') or through eq. (31) ('pade', the paper's)."""
    if delay not in ("pade", "exact"):
        raise ValueError(f"unknown delay method {delay!r}")
    s = speed * on_grid(h * np.arange(int(round(t_end / h)) + 1))
    tracks = [Profile(gq, waviness, track_seed(seed, k)) for k in (0, 1)]
    front = [p.at(s) for p in tracks]
    if delay == "exact":
        rear = [p.at(s - wheelbase) for p in tracks]
    else:
        rear = [delayed(z, wheelbase / speed, h) for z in front]
    return np.vstack(front + rear)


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
        slope, level, power = psd_check(z, u * h, roughness(c))
        print(f"class {c}: G_d(n0) = {roughness(c):.3g} m^3, PSD slope {slope:.3f} (ISO -2), level {level:.3f} x ISO, "
              f"power {power:.3f} x ISO")
        f, p = signal.welch(z, fs=1.0 / h, nperseg=min(len(z), int(20.0 / h)))
        sel = (f >= N_LO * u) & (f <= N_HI * u)
        ax[0].loglog(f[sel], p[sel], color=f"C{j}", lw=0.7, label=f"class {c}, generated")
        ax[0].loglog(f[sel], iso_psd(f[sel] / u, roughness(c)) / u, "k--", lw=0.8)
        t = h * np.arange(len(z))
        ax[1].plot(t[t < 10], 1e3 * z[t < 10], color=f"C{j}", lw=0.7, label=f"class {c}")
    ax[0].plot([], [], "k--", label="ISO 8608 mean of class")
    ax[0].set_xlabel("frequency [Hz]")
    ax[0].set_ylabel("one-sided PSD of z_r [m²/Hz]")
    ax[0].set_title(f"PSD at {a.speed:g} km/h (ISO band {N_LO}–{N_HI} cycles/m)")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("road height z_r [mm]")
    ax[1].set_title("first 10 s of each profile")
    for x in ax:
        x.grid(alpha=0.3, which="both")
        x.legend(fontsize=8)
    fig.suptitle("ISO 8608 road profiles (harmonic superposition, paper 003 eq. (30))")
    fig.tight_layout()
    a.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out / "road_psd.png", dpi=110)
    print("wrote", a.out / "road_psd.png")


if __name__ == "__main__":
    main()
