"""Quarter car on an ISO 8608 road with an absorber FMU as its damper.

    python examples/quarter_car.py [--absorber RackPinionEHSA] [--preset 002]
        [--road C] [--speed 60] [--R-load 94] [--duration 10] [--out out/quarter_car]

Prints mean harvested power, RMS body acceleration and RMS tyre-load
variation; writes time-series, force–velocity and power-histogram PNGs.
From Python, `run(..., r_load=callable)` takes a load command
r_load(t, qd, v) (qd: vehicle velocities, v: absorber velocity).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import cosim
import road
import vehicles


#: Start values for road runs by model: the pneumatic receiver starts at
#: ambient, so the harvested energy comes from the road, not from a
#: pre-charged receiver (its 2–25 s time constant needs long runs to settle).
ROAD_START = {"PneumaticEHSA": {"start_charged": False}}


def ssp_file(absorber: str, dist=cosim.DIST) -> Path:
    """The SSP package build-fmu writes for an absorber."""
    return Path(dist) / "ssp" / f"{Path(absorber).stem.removesuffix('EHSA')}QuarterCar.ssp"


def coupling_step(absorber: str, dist=cosim.DIST) -> float:
    """The communication step [s] of the absorber's SSP package (its
    DefaultExperiment's fixed step), 1 ms if it was not built. One exchange
    per step delays the absorber's force by a step: the cable's 1.1 MN/m
    against the wheel then needs 0.1 ms, see docs/models/quarter_car.md."""
    import re
    import zipfile
    path = ssp_file(absorber, dist)
    if not path.exists():
        return 1e-3
    with zipfile.ZipFile(path) as z:
        ssd = z.read("SystemStructure.ssd").decode()
    return float(re.search(r'baseStepSize="([^"]+)"', ssd).group(1))


def run(absorber: str, preset: str = "002", road_class: str = "C", speed_kmh: float = 60.0,
        r_load=None, duration: float = 10.0, h: float | None = None, seed: int = 0, settle: float = 1.0,
        start_values: dict | None = None, dist=cosim.DIST, passive_damping: float = 0.0):
    """One quarter-car run through the QuarterCar FMU (its ISO 8608 road
    generated inside); returns the cosim.Result. This is the system that
    dist/ssp/<absorber>QuarterCar.ssp runs in any SSP tool; h defaults to
    its step (`coupling_step`)."""
    h = coupling_step(absorber, dist) if h is None else h
    veh = vehicles.quarter_car(preset, passive_damping)
    road_params = {"G_q": road.roughness(road_class), "speed": road.kmh(speed_kmh), "road_seed": seed}
    path = cosim.fmu_file(absorber, dist)
    start = {**ROAD_START.get(path.stem, {}), **(start_values or {})}
    ab = cosim.Absorber(path, start, dist=dist)
    try:
        return cosim.simulate_car(veh, ab, road_params, int(round(duration / h)), h, r_load=r_load, settle=settle)
    finally:
        ab.free()


def plot(res, title: str, out: Path) -> list[Path]:
    """Time series, force–velocity and power histogram PNGs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    sel = res.t >= res.settle
    t = res.t
    files = []

    fig, ax = plt.subplots(4, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(t, 1e3 * res.z_r[:, 0], lw=0.8, label="road z_r")
    ax[0].plot(t, 1e3 * res.q[:, 0], lw=0.8, label="body z_s")
    ax[0].set_ylabel("displacement [mm]")
    ax[1].plot(t, res.body_acc(), lw=0.6, color="C2", label="body acceleration")
    ax[1].set_ylabel("acceleration [m/s²]")
    ax[2].plot(t, 1e-3 * res.F[:, 0], lw=0.6, color="C3", label="absorber force F (tension > 0)")
    ax[2].set_ylabel("force [kN]")
    ax[3].plot(t, res.P_elec[:, 0], lw=0.6, color="C4", label="harvested power P_elec")
    ax[3].set_ylabel("power [W]")
    ax[3].set_xlabel("time [s]")
    for a in ax:
        a.legend(loc="upper right", fontsize=8)
        a.grid(alpha=0.3)
    fig.suptitle(f"{title}: time series")
    fig.tight_layout()
    files.append(out / "quarter_car_timeseries.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    h = t[1] - t[0]
    acc = np.diff(res.v[:, 0], prepend=0.0) / h
    ax.plot(res.v[sel, 0], 1e-3 * res.F[sel, 0], ".", ms=1.5, alpha=0.4, label="F (FMU output)")
    if res.inertia[0] > 0:
        ax.plot(res.v[sel, 0], 1e-3 * (res.F[sel, 0] + res.inertia[0] * acc[sel]), ".", ms=1.5, alpha=0.4,
                label=f"F + m_eq·a (with the {res.inertia[0]:.1f} kg inertia the car carries)")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("absorber velocity v [m/s] (> 0 extension)")
    ax.set_ylabel("absorber force F [kN] (> 0 tension)")
    ax.set_title(f"{title}\nforce–velocity", fontsize=10)
    ax.legend(markerscale=6)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    files.append(out / "quarter_car_force_velocity.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    p = res.P_elec[sel, 0]
    ax.hist(p, bins=60, color="C4", alpha=0.8, label="instantaneous P_elec")
    ax.axvline(p.mean(), color="k", ls="--", label=f"mean {p.mean():.1f} W")
    ax.set_xlabel("harvested power P_elec [W]")
    ax.set_ylabel("samples [-]")
    ax.set_yscale("log")
    ax.set_title(f"{title}\npower histogram", fontsize=10)
    ax.legend()
    fig.tight_layout()
    files.append(out / "quarter_car_power_hist.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    return files


def report(res) -> str:
    s = res.summary()
    return (f"mean harvested power     {s['P_elec_W']:10.2f} W\n"
            f"mean absorbed power      {s['P_mech_W']:10.2f} W\n"
            f"RMS body acceleration    {s['acc_rms_mps2']:10.3f} m/s^2\n"
            f"RMS tyre-load variation  {s['tyre_rms_N']:10.1f} N ({100 * s['tyre_rel']:.1f} % of static)\n"
            f"RMS / peak absorber speed {s['v_rms_mps']:9.3f} / {s['v_peak_mps']:.3f} m/s\n"
            f"absorber inertia carried by the car {res.inertia[0]:.2f} kg (its m_eq)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    avail = cosim.available()
    ap.add_argument("--absorber", default=avail[0] if avail else "RackPinionEHSA",
                    help=f"FMU identifier in dist/ (present: {', '.join(avail) or 'none'})")
    ap.add_argument("--preset", default="002", choices=["002", "twizy", "focus"])
    ap.add_argument("--road", default="C", choices=list(road.CLASSES))
    ap.add_argument("--speed", type=float, default=60.0, help="vehicle speed [km/h]")
    ap.add_argument("--R-load", type=float, default=None, help="load [Ohm] (default: the FMU's start value)")
    ap.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    ap.add_argument("--step", type=float, default=None, help="communication step [s] (default: the SSP package's)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=cosim.ROOT / "out" / "quarter_car")
    a = ap.parse_args(argv)
    res = run(a.absorber, a.preset, a.road, a.speed, a.R_load, a.duration, a.step, a.seed,
              settle=min(1.0, a.duration / 4))
    r = a.R_load if a.R_load is not None else res.R_load[0, 0]
    title = f"{a.absorber}, quarter car {a.preset}, class {a.road}, {a.speed:g} km/h, R_load {r:g} Ω"
    print(title)
    print(report(res))
    for f in plot(res, title, a.out):
        print("wrote", f)
    return res


if __name__ == "__main__":
    main()
