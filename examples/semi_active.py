"""Semi-active load command versus fixed loads: energy against comfort.

    python examples/semi_active.py [--absorber RackPinionEHSA] [--road C] [--speed 60]

A skyhook-like switching law commands R_load from the body velocity: when
the body moves in the direction the absorber extends (ż_s·v > 0) the
absorber force would push the body toward rest, so the load is low (high
damping, R_low); otherwise the load is high (little damping, R_high).
The same road (seeded) is driven with several fixed loads; the plot shows
mean harvested power against RMS body acceleration for all of them.

What it shows with the project's absorbers (class C, 60 km/h): the on-off
law does not beat the best fixed load. Each switch is a force step that
adds high-frequency body acceleration (unweighted RMS), and with the
rack-pinion the 119 kg inertia (carried by the car), which no load can
switch, dominates the absorber's total force F + m_eq·a.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cosim
import quarter_car


def skyhook(r_low: float, r_high: float):
    """Load command r(t, qd, v): R_low when ż_s·v > 0, else R_high."""
    def command(t, qd, v):
        return r_low if qd[0] * v[0] > 0.0 else r_high
    return command


def study(absorber, fixed_loads, switched, road_class="C", speed=60.0, duration=8.0, preset="002"):
    """Rows (label, kind, summary) for fixed loads and (R_low, R_high) pairs."""
    rows = []
    for r in fixed_loads:
        res = quarter_car.run(absorber, preset, road_class, speed, r, duration)
        rows.append((f"{r:g} Ω", "fixed", res.summary()))
    for lo, hi in switched:
        res = quarter_car.run(absorber, preset, road_class, speed, skyhook(lo, hi), duration)
        s = res.summary()
        s["switch_fraction"] = float((res.R_load[:, 0] == lo).mean())
        rows.append((f"skyhook {lo:g}/{hi:g} Ω", "skyhook", s))
    return rows


def plot(rows, title, path: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    fixed = [r for r in rows if r[1] == "fixed"]
    ax.plot([r[2]["acc_rms_mps2"] for r in fixed], [r[2]["P_elec_W"] for r in fixed], "o-",
            label="fixed R_load")
    for label, _, s in fixed:
        ax.annotate(label, (s["acc_rms_mps2"], s["P_elec_W"]), textcoords="offset points", xytext=(5, 4), fontsize=8)
    for i, (label, kind, s) in enumerate(r for r in rows if r[1] == "skyhook"):
        ax.plot(s["acc_rms_mps2"], s["P_elec_W"], "*", ms=14, color=f"C{i + 1}", label=label)
    ax.set_xlabel("RMS body acceleration [m/s²] (lower = more comfortable)")
    ax.set_ylabel("mean harvested power P_elec [W]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    avail = cosim.available()
    ap.add_argument("--absorber", default=avail[0] if avail else "RackPinionEHSA")
    ap.add_argument("--road", default="C")
    ap.add_argument("--speed", type=float, default=60.0, help="[km/h]")
    ap.add_argument("--duration", type=float, default=8.0, help="simulated time per run [s]")
    ap.add_argument("--fixed", nargs="+", type=float, default=[3, 10, 30, 100, 300], help="fixed loads [Ohm]")
    ap.add_argument("--switch", nargs=2, type=float, action="append", metavar=("R_LOW", "R_HIGH"),
                    help="skyhook load pair [Ohm] (repeatable; default 30/300 and 10/100)")
    ap.add_argument("--out", type=Path, default=cosim.ROOT / "out" / "semi_active")
    a = ap.parse_args(argv)
    rows = study(a.absorber, a.fixed, a.switch or [(30, 300), (10, 100)], a.road, a.speed, a.duration)
    print(f"{a.absorber}, quarter car 002, class {a.road}, {a.speed:g} km/h, {a.duration:g} s")
    print(f"{'load':>22} {'P_elec [W]':>11} {'acc RMS [m/s2]':>15} {'tyre RMS [N]':>13}")
    for label, _, s in rows:
        print(f"{label:>22} {s['P_elec_W']:11.2f} {s['acc_rms_mps2']:15.3f} {s['tyre_rms_N']:13.1f}")
    png = a.out / "semi_active.png"
    plot(rows, f"{a.absorber}: harvested power vs comfort\nquarter car 002, class {a.road}, {a.speed:g} km/h", png)
    print("wrote", png)
    return rows


if __name__ == "__main__":
    main()
