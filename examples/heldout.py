"""Held-out predictions: each calibrated absorber is calibrated again on
part of the published figures its defaults were fitted to, through the FMU
with start values (its defaults are not changed), and then predicts the
rest. The prediction error is what the model's physics, not its fit, gets
right.

    python examples/heldout.py

- CableEHSA: the chain efficiency η (the four stage factors equal) from two
  rows of paper 004 Table 2, 2 and 10 Ω, predicting 25 and 100 Ω.
- RackPinionEHSA: G and η_g from the two figures at the lower loads, the
  damping at 30 Ω (Fig. 13) and the peak power at 42 Ω (Fig. 14),
  predicting both figures at 94 Ω. Fig. 13 alone cannot predict Fig. 14:
  the damping fixes G²/η_g only, the power G alone.
- HydraulicEHSA: the six calibrated parameters from six figures: the 1.655
  Hz, 53 Ω point (extension and compression peaks, peak power), the power
  at a uniform 0.19 m/s and the extension peaks at 10 Ω, 0.62 and 0.23 Hz;
  predicting the extension peaks at 100 Ω at both frequencies. The 1.655 Hz
  point alone cannot: the extension force near mid stroke,
  −A_r·P0 + A_c²·(k_pi + k_pc)·v̂ + A_g·C_v2·(A_g·v̂)^(2/3), takes three
  frequencies to separate P0, k_pi and C_v2, and a second load at one
  frequency adds nothing (its difference is the generator's, fixed by the
  powers). The start of the fit is the quasi-static solution of these six
  figures (docs/models/hydraulic.md, section 4.1, steps 1 to 3).

The pneumatic motor's D_m and η_m (and its nominal load) are three unknowns
fitted to the three figures of its one operating point, and the ball screw
has no calibrated parameter: neither has a figure to hold out.

Every figure is measured as the validation report measures it (`bench`:
1 ms steps, the mean velocity of each step, the last cycle).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np
from scipy.optimize import least_squares

import bench
import cosim

P_ATM = 101_325.0
STROKE = 0.05  # paper 000's ±50 mm


@dataclass
class Figure:
    """A published figure: what it is, its value, and the FMU's (or the
    prediction's) value."""
    name: str
    paper: float
    model: float = float("nan")

    @property
    def error(self) -> float:
        return self.model / self.paper - 1


@dataclass
class Heldout:
    """One model's split: the parameters fitted on `calibration`, the
    figures they predict in `predicted`."""
    model: str
    parameters: dict
    calibration: list[Figure]
    predicted: list[Figure]
    note: str = ""


def _measure(figures: list[Figure], values) -> list[Figure]:
    return [Figure(f.name, f.paper, v) for f, v in zip(figures, values)]


# ------------------------------------------------------------------ cable
CABLE_TABLE2 = {2.0: 2720.0, 10.0: 1405.0, 25.0: 738.0, 100.0: 220.0}  # paper 004 Table 2 [N·s/m]
CABLE_STAGES = ("eta_pt1", "eta_pg", "eta_pt2", "eta_mu")


def cable_damping(eta: float, r_load: float, dist=cosim.DIST) -> float:
    """c_eq [N·s/m] at 10 mm, 0.5 Hz with the chain efficiency eta."""
    start = {k: eta ** 0.25 for k in CABLE_STAGES}
    return float(bench.sine("CableEHSA", 0.01, 0.5, 3, r_load, start=start, dist=dist).fit()[0])


def cable(dist=cosim.DIST, fitted=(2.0, 10.0)) -> Heldout:
    """η from the Table 2 rows `fitted`: c_eq ∝ 1/η, so the product that
    zeroes the mean relative residual, found by fixed-point iteration."""
    eta = 0.8  # a round start: the iteration converges from anywhere near
    for _ in range(4):
        eta *= np.mean([cable_damping(eta, r, dist) / CABLE_TABLE2[r] for r in fitted])
    held = [r for r in CABLE_TABLE2 if r not in fitted]
    figure = lambda r: Figure(f"c_eq at {r:g} Ω [N·s/m], Table 2", CABLE_TABLE2[r])  # noqa: E731
    return Heldout("CableEHSA", {"eta": eta},
                   _measure([figure(r) for r in fitted], [cable_damping(eta, r, dist) for r in fitted]),
                   _measure([figure(r) for r in held], [cable_damping(eta, r, dist) for r in held]),
                   "Each row alone gives η = 0.8024, 0.8047, 0.8048, 0.8003 (docs/models/cable.md, section 4.1): "
                   "the errors are that spread.")


# ------------------------------------------------------------------ rack-pinion
def rack_pinion_figures(G: float, eta_g: float, dist=cosim.DIST):
    """(c_eq at 30 Ω, peak P_elec at 42 Ω, c_eq at 94 Ω, peak P_elec at
    94 Ω) on paper 001's bench, 30 mm, 0.5 Hz."""
    run = lambda r: bench.sine("RackPinionEHSA", 0.03, 0.5, 3, r, start={"G": G, "eta_g": eta_g}, dist=dist)  # noqa: E731
    r30, r42, r94 = run(30.0), run(42.0), run(94.0)
    peak = lambda r: float(np.max(r.P[r.last(1)]))  # noqa: E731
    return float(r30.fit()[0]), peak(r42), float(r94.fit()[0]), peak(r94)


def rack_pinion(dist=cosim.DIST) -> Heldout:
    """The peak power R·(ke·G·v̂/(R_i + R))² depends on G alone and the
    damping G²·ke·kt/(η_g·(R_i + R)) on G²/η_g: each is scaled onto its
    figure in turn."""
    c30, p42 = 5000.0, 22.0
    G, eta_g = 2700.0, 0.8  # round starts
    for _ in range(4):
        c, p, *_ = rack_pinion_figures(G, eta_g, dist)
        scale = np.sqrt(p42 / p)
        G, eta_g = G * scale, eta_g * c / c30 * scale ** 2
    c, p, c94, p94 = rack_pinion_figures(G, eta_g, dist)
    return Heldout("RackPinionEHSA", {"G": G, "eta_g": eta_g},
                   [Figure("c_eq at 30 Ω [N·s/m], Fig. 13", c30, c), Figure("peak P_elec at 42 Ω [W], Fig. 14", p42, p)],
                   [Figure("c_eq at 94 Ω [N·s/m], Fig. 13", 1800.0, c94), Figure("peak P_elec at 94 Ω [W], Fig. 14", 12.0, p94)],
                   "The two power figures need G = 2724 and 2784 rad/m (docs/models/rack_pinion.md, section 3.1): a G "
                   "fitted at 42 Ω misses the 94 Ω power by their ratio squared, about 4 %.")


# ------------------------------------------------------------------ hydraulic
HYDRAULIC = ("ke", "R_in", "L_pi", "P0", "C_v1", "C_v2")  # the calibrated parameters (ke = kt)
HYDRAULIC_FITTED = [Figure("extension peak, 1.655 Hz, 53 Ω [N], Fig. 6", 6972.0),
                    Figure("compression peak, 1.655 Hz, 53 Ω [N], Fig. 6", 2768.0),
                    Figure("peak power, 1.655 Hz, 53 Ω [W], Fig. 6", 505.52),
                    Figure("power at uniform 0.19 m/s, 10 Ω [W], conclusions", 103.7),
                    Figure("extension peak, 0.62 Hz, 10 Ω [N], Fig. 4", 3393.0),
                    Figure("extension peak, 0.23 Hz, 10 Ω [N], Fig. 4", 1023.0)]
HYDRAULIC_HELD = [Figure("extension peak, 0.62 Hz, 100 Ω [N], Fig. 4", 2210.0),
                  Figure("extension peak, 0.23 Hz, 100 Ω [N], Fig. 4", 583.0)]


def _start(parameters: dict) -> dict:
    return {**parameters, "kt": parameters["ke"]}


def extension_peak(parameters: dict, freq: float, r_load: float, dist=cosim.DIST) -> float:
    r = bench.sine("HydraulicEHSA", STROKE, freq, 3, r_load, start=_start(parameters), dist=dist)
    return float(np.max(r.F[r.last(1)]))


def hydraulic_fitted(parameters: dict, dist=cosim.DIST) -> list[float]:
    """The FMU's values of the six fitted figures."""
    r = bench.sine("HydraulicEHSA", STROKE, 1.655, 4, 53.0, start=_start(parameters), dist=dist)
    s = r.last(1)
    u = bench.triangle("HydraulicEHSA", STROKE, 0.19, 3, 10.0, start=_start(parameters), dist=dist)
    steady = u.last(1) & (u.v > 0)
    return [float(np.max(r.F[s])), float(-np.min(r.F[s])), float(np.max(r.P[s])), float(np.median(u.P[steady])),
            extension_peak(parameters, 0.62, 10.0, dist), extension_peak(parameters, 0.23, 10.0, dist)]


def hydraulic_quasi_static(dist=cosim.DIST) -> dict:
    """The six parameters from the six fitted figures by the quasi-static
    forms of docs/models/hydraulic.md (section 3), with the FMU's assumed
    geometry, motor and oil: ke and R_in from the two powers, P0, k_pi and
    C_v2 from the three extension peaks, C_v1 from the compression peak."""
    ab = cosim.Absorber("HydraulicEHSA", dist=dist)
    D, d_rod, q, eta_v, eta_m, rho, nu, d_pi = (ab.start(k) for k in ("D", "d_rod", "q", "eta_v", "eta_m", "rho", "nu", "d_pi"))
    ab.free()
    a_g, a_r = np.pi / 4 * D ** 2, np.pi / 4 * d_rod ** 2
    a_c = a_g - a_r
    speed = lambda f: STROKE * 2 * np.pi * f  # noqa: E731
    ext, comp, power, uniform, p062, p023 = (f.paper for f in HYDRAULIC_FITTED)
    a1, a2 = np.sqrt(uniform / 10.0) / 0.19, np.sqrt(power / 53.0) / speed(1.655)
    r_in = (53.0 * a2 - 10.0 * a1) / (a1 - a2)
    ke = a1 * (r_in + 10.0) * q / (eta_v * a_c)
    k_pc = lambda r: ke * ke * eta_v / (q * q * eta_m * (r_in + r))  # noqa: E731
    valve = lambda v: a_g * (a_g * v) ** (2 / 3)  # noqa: E731
    rows = [(f, r, peak) for f, r, peak in ((0.62, 10.0, p062), (0.23, 10.0, p023), (1.655, 53.0, ext))]
    matrix = [[-a_r, a_c ** 2 * speed(f), valve(speed(f))] for f, _, _ in rows]
    rhs = [peak - a_c ** 2 * k_pc(r) * speed(f) for f, r, peak in rows]
    p0g, k_pi, c_v2 = np.linalg.solve(matrix, rhs)
    v = speed(1.655)
    c_v1 = (comp - a_r * p0g - a_r ** 2 * (k_pi + k_pc(53.0)) * v) / valve(v)
    l_pi = k_pi * np.pi * d_pi ** 4 / (128 * rho * nu)
    return dict(zip(HYDRAULIC, (ke, r_in, l_pi, p0g + P_ATM, c_v1, c_v2)))


def hydraulic(dist=cosim.DIST) -> Heldout:
    """The quasi-static start refined on the FMU itself: the six relative
    residuals zeroed by Levenberg–Marquardt in the logarithms of the
    parameters."""
    start = hydraulic_quasi_static(dist)
    names, x0 = list(start), np.log(list(start.values()))
    paper = np.array([f.paper for f in HYDRAULIC_FITTED])
    of = lambda x: dict(zip(names, np.exp(x)))  # noqa: E731
    fit = least_squares(lambda x: np.array(hydraulic_fitted(of(x), dist)) / paper - 1, x0, method="lm",
                        diff_step=1e-4, xtol=1e-10, ftol=1e-10)
    parameters = of(fit.x)
    held = [extension_peak(parameters, 0.62, 100.0, dist), extension_peak(parameters, 0.23, 100.0, dist)]
    return Heldout("HydraulicEHSA", parameters, _measure(HYDRAULIC_FITTED, hydraulic_fitted(parameters, dist)),
                   _measure(HYDRAULIC_HELD, held),
                   "A 100 Ω peak differs from the 10 Ω one by the generator's share, which the two powers fix: the "
                   "paper's load sweeps follow the generator law (docs/models/hydraulic.md, section 4.1, step 4).")


#: Per FMU: its held-out split.
SPLITS = {"CableEHSA": cable, "RackPinionEHSA": rack_pinion, "HydraulicEHSA": hydraulic}


def markdown(results: list[Heldout]) -> str:
    """The report's part: per model the parameters fitted, then every
    figure, fitted or predicted, with its error."""
    lines = []
    for h in results:
        params = ", ".join(f"{k} = {v:.5g}" for k, v in h.parameters.items())
        lines += [f"{h.model}, fitted: {params}.", "", "| figure | paper | FMU | error | role |", "|---|---|---|---|---|"]
        for role, figures in (("fitted", h.calibration), ("**predicted**", h.predicted)):
            lines += [f"| {f.name} | {f.paper:g} | {f.model:.5g} | {100 * f.error:+.2f} % | {role} |" for f in figures]
        lines += ["", h.note, ""]
    return "\n".join(lines)


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.parse_args(argv)
    results = [split() for m, split in SPLITS.items() if m in cosim.available()]
    print(markdown(results))
    return results


if __name__ == "__main__":
    main()
