"""Vehicle-level power study: four ball-screw versus four cable absorbers
(paper 003 §5–6, Figs. 17–18) on a 7-DOF Renault Twizy and Ford Focus.

    python examples/vehicle_study.py [--duration 5] [--all-classes]

Both absorbers use the paper 003 Table 5 designs (feed per revolution,
generator, compression/extension loads on the diode circuit). Writes
validation/vehicle_study.md and validation/vehicle_study.png.

Speed: the absorbers are positively homogeneous (F(λv) = λF(v): linear
generator, diode circuit, friction off), the vehicle is linear and every
class uses the same seeded road profile scaled by √G_q, so the mean power
is exactly proportional to G_q. By default every speed runs on class C and
classes A, B, D are scaled from it; at 120 km/h class D is also
simulated directly and the report shows how far scaling and direct runs
differ (`--all-classes` simulates every cell).
"""
from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import cosim
import road
import vehicles

ABSORBERS = ("BallScrewEHSA", "CableEHSA")
CARS = ("twizy", "focus")
SPEEDS = (30, 60, 90, 120)   # paper: 20–120 km/h; --speeds for more (each costs ~4 s per absorber type)
CLASSES = ("A", "B", "C", "D")
#: Maxon 136210, paper 003 Table 6 (rotor inertia not given: the FMU default).
MAXON_136210 = dict(ke=1 / (364 * 2 * np.pi / 60), kt=0.0263, R_i=0.143, L=0.056e-3, I_max=12.5)


def design(car: str, absorber: str) -> tuple[dict, float]:
    """Start values and extension load R_load [Ω] of the paper 003 Table 5
    designs. The diode circuit gives R_load to positive generator current
    (extension) and R_load_compression to negative current. The cable's
    feed per revolution is set through the generator pulley radius R_pg
    (k_pt, k_mu and the inertias kept: an assumption, the paper gives only
    the feed)."""
    feed, comp, ext, gen = {
        ("focus", "BallScrewEHSA"): (3.5, 0.6, 1000.0, MAXON_136210),
        ("focus", "CableEHSA"): (3.0, 3.0, 0.7, MAXON_136210),
        ("twizy", "BallScrewEHSA"): (6.0, 3.0, 1300.0, {}),
        ("twizy", "CableEHSA"): (6.0, 2.0, 40.0, {}),
    }[(car, absorber)]
    G = 2 * np.pi / (feed * 1e-3)              # generator angle per travel [rad/m]
    start = dict(gen, R_load_compression=comp)
    if absorber == "BallScrewEHSA":
        start["tau"] = 1.0 / G
    else:
        start["R_pg"] = 2.0 * 5.0 / G          # k_pt·k_mu / G with the defaults k_pt = 2, k_mu = 5
    return start, ext


def run(car: str, absorber: str, road_class: str, speed_kmh: float, duration: float,
        h: float = 1e-3, seed: int = 0, dist=cosim.DIST) -> dict:
    """One 7-DOF run with four identical absorbers; returns a summary row."""
    veh = vehicles.full_car(car)
    start, r_ext = design(car, absorber)
    u = road.kmh(speed_kmh)
    z = road.vehicle_inputs(road.roughness(road_class), u, duration, h, veh.wheelbase, seed)
    abs4 = [cosim.Absorber(absorber, start, dist=dist, name=f"{absorber}{i}") for i in range(4)]
    t0 = time.perf_counter()
    try:
        res = cosim.simulate(veh, abs4, z, h, r_load=r_ext, settle=1.0)
    finally:
        for a in abs4:
            a.free()
    s = res.summary()
    sel = res.t >= res.settle
    s.update(car=car, absorber=absorber, road_class=road_class, speed_kmh=speed_kmh,
             inertia_kg=float(res.inertia[0]), wall_s=time.perf_counter() - t0,
             P_front_W=float(np.mean(res.P_elec[sel, :2]) * 2), P_rear_W=float(np.mean(res.P_elec[sel, 2:]) * 2))
    return s


def _run(args):
    return run(*args)


def study(duration=5.0, all_classes=False, workers=2, dist=cosim.DIST, speeds=SPEEDS):
    """All cells; returns {(car, absorber, class, speed): row} with 'scaled'
    rows derived from class C where not simulated directly."""
    jobs = []
    for car in CARS:
        for ab in ABSORBERS:
            for sp in speeds:
                for c in (CLASSES if all_classes else ("C", "D") if sp == max(speeds) else ("C",)):
                    jobs.append((car, ab, c, sp, duration, 1e-3, 0, dist))
    with ProcessPoolExecutor(workers) as ex:
        rows = list(ex.map(_run, jobs))
    direct = {(r["car"], r["absorber"], r["road_class"], r["speed_kmh"]): r for r in rows}
    cells = {}
    for car in CARS:
        for ab in ABSORBERS:
            for sp in speeds:
                base = direct[(car, ab, "C", sp)]
                for c in CLASSES:
                    scale = road.roughness(c) / road.roughness("C")
                    cells[(car, ab, c, sp)] = dict(
                        P_scaled_W=base["P_elec_W"] * scale,
                        P_direct_W=direct[(car, ab, c, sp)]["P_elec_W"] if (car, ab, c, sp) in direct else None,
                        base=base)
    return cells, direct


def power(cell):
    return cell["P_direct_W"] if cell["P_direct_W"] is not None else cell["P_scaled_W"]


def _speeds(cells):
    return sorted({k[3] for k in cells})


def plot(cells, path: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    speeds = _speeds(cells)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, car in zip(axes, CARS):
        for j, c in enumerate(CLASSES):
            for ab, ls, mk in (("BallScrewEHSA", "-", "o"), ("CableEHSA", "--", "s")):
                ax.plot(speeds, [power(cells[(car, ab, c, s)]) for s in speeds], ls, marker=mk, color=f"C{j}",
                        ms=4, label=f"{'BS' if ab.startswith('Ball') else 'CD'}-EHSA, class {c}")
        ax.set_yscale("log")
        ax.set_xlabel("vehicle speed [km/h]")
        ax.set_ylabel("mean harvested power, four absorbers [W]")
        ax.set_title(f"{vehicles.CARS[car]['label']} (7-DOF): BS (solid) vs CD (dashed)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle("Vehicle-level power study, paper 003 Figs. 17–18 conditions (Table 5 designs)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(cells, direct, duration) -> str:
    lines = ["# Vehicle-level power study (paper 003 §5–6, Figs. 17–18)", "",
             f"7-DOF full car (examples/vehicles.py, parameters assumed where paper 003 Fig. 12 is missing), four identical "
             f"absorbers with the paper 003 Table 5 designs, ISO 8608 roads (examples/road.py: profiles of distance, "
             f"independent left/right tracks, rear delayed by eq. (31)), {duration:g} s per run (first 1 s discarded), "
             f"1 ms communication step. "
             f"Power = mean P_elec summed over the four absorbers. Class C simulated at every speed; other classes "
             f"scaled by G_q (exact for these homogeneous absorbers); class D at the top speed also simulated directly.", "",
             "![vehicle study](vehicle_study.png)", "",
             "| car | speed [km/h] | class | BS-EHSA [W] | CD-EHSA [W] | CD/BS − 1 |", "|---|---|---|---|---|---|"]
    ratios = {car: [] for car in CARS}
    speeds = _speeds(cells)
    top = max(speeds)
    for car in CARS:
        for sp in speeds:
            for c in CLASSES:
                pb, pc = power(cells[(car, "BallScrewEHSA", c, sp)]), power(cells[(car, "CableEHSA", c, sp)])
                ratios[car].append(pc / pb - 1)
                mark = "" if cells[(car, "BallScrewEHSA", c, sp)]["P_direct_W"] is not None else " (scaled)"
                lines.append(f"| {car} | {sp} | {c}{mark} | {pb:.1f} | {pc:.1f} | {100 * (pc / pb - 1):+.0f} % |")
    lines += ["", "## Paper figures against the FMUs", "",
              "| quantity | paper value | FMU value | deviation |", "|---|---|---|---|"]
    for car in CARS:
        lo, hi = 100 * min(ratios[car]), 100 * max(ratios[car])
        lines.append(f"| {car}: CD-EHSA power over BS-EHSA | +80 … +110 % | {lo:+.0f} … {hi:+.0f} % | "
                     f"{'within' if lo >= 80 and hi <= 110 else 'outside'} |")
    rows120 = {ab: cells[("focus", ab, "C", top)]["base"]["P_elec_W"] for ab in ABSORBERS}
    for ab in ABSORBERS:
        p100 = rows120[ab] * 100e-6 / road.roughness("C")
        dev = 0.0 if 350 <= p100 <= 500 else (p100 / 350 - 1 if p100 < 350 else p100 / 500 - 1)
        lines.append(f"| Focus, {top:g} km/h (paper: 120), G_q = 100e-6 m³ (German roads), {ab} | 350–500 W | {p100:.0f} W | "
                     f"{100 * dev:+.0f} % from the range |")
        pc = power(cells[("focus", ab, "C", top)])
        dev = 0.0 if 500 <= pc <= 1000 else (pc / 500 - 1 if pc < 500 else pc / 1000 - 1)
        lines.append(f"| Focus, {top:g} km/h (paper: 120), class C, {ab} | 500–1000 W (conclusions) | {pc:.0f} W | {100 * dev:+.0f} % from the range |")
    checks = [(k, cells[k]) for k in cells if cells[k]["P_direct_W"] is not None and k[2] != "C"]
    if checks:
        worst = max(abs(c["P_direct_W"] / c["P_scaled_W"] - 1) for _, c in checks)
        lines += ["", f"Scaling check: {len(checks)} cells simulated directly differ from the G_q-scaled class C "
                      f"value by at most {100 * worst:.2f} %."]
    lines += ["", "## Why the FMUs differ from the paper", "",
              "- Same bench, same generator and feed: cable and ball screw harvest the same power (ratio ≈ 0.99, "
              "docs/models/cable.md, section 6). Any gain must come from the vehicle. With the Table 5 designs the two absorbers "
              "do not even damp the same way: the BS designs load the generator in compression (0.6 / 3 Ω) and almost "
              "not in extension (1000 / 1300 Ω: 2.5–17.5 N·s/m), the CD designs the other way round, so the comparison "
              "mixes two different damping characteristics.",
              "- Reflected inertia grows with the square of the transmission ratio whatever the mechanism: the cable's "
              "Focus design (3 mm/rev) has a higher ratio than the ball screw's (3.5 mm/rev), so its core mass m* is "
              "of the same order (rotor J_m·G²/η dominates). Its only inertial advantage is the cable compliance "
              "(~35 Hz mode), which decouples the core above the wheel-hop band. The paper attributes the 80–110 % to "
              "\"much lower\" inertia; with its own Table 1/Table 5 data the inertias are not much lower.",
              "- Paper 003 Fig. 12 (vehicle data) is an image missing from the text: masses, springs, tyres and "
              "inertias here are assumed (examples/vehicles.py), and the absorber sits at the wheel (motion ratio 1).",
              "- The paper's Figs. 17–18 are plots we do not have, so only the ranges quoted in its text are compared.",
              f"- Runs are short ({duration:g} s, 1 s discarded) to keep the example under two minutes: the CD/BS ratio "
              "carries a few per cent of sampling noise (the same seeded road is used for both absorbers, which "
              "cancels most of it); `--duration 30` tightens it.",
              "", "Rigid inertia the vehicle carries in its mass matrix (kg, per absorber: its m_eq, which its F "
              "leaves out): " +
              ", ".join(f"{car} {ab}: {cells[(car, ab, 'C', top)]['base']['inertia_kg']:.1f}"
                        for car in CARS for ab in ABSORBERS) +
              " (the cable has none: its core's inertia acts through the cable's compliance, inside its F)."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=5.0, help="simulated time per run [s]")
    ap.add_argument("--all-classes", action="store_true", help="simulate every class instead of scaling class C")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--speeds", nargs="+", type=float, default=list(SPEEDS), help="[km/h]")
    ap.add_argument("--out", type=Path, default=cosim.ROOT / "validation")
    a = ap.parse_args(argv)
    missing = [m for m in ABSORBERS if m not in cosim.available()]
    a.out.mkdir(parents=True, exist_ok=True)
    md = a.out / "vehicle_study.md"
    if missing:
        md.write_text("# Vehicle-level power study\n\nNot run: " + ", ".join(missing) + " not built.\n")
        print("not run:", ", ".join(missing), "not built; wrote", md)
        return None
    t0 = time.perf_counter()
    cells, direct = study(a.duration, a.all_classes, a.workers, speeds=tuple(a.speeds))
    plot(cells, a.out / "vehicle_study.png")
    text = report(cells, direct, a.duration)
    md.write_text(text)
    print(text[text.index("## Paper figures"):text.index("## Why")])
    print(f"{len(direct)} runs in {time.perf_counter() - t0:.1f} s; wrote {md} and {a.out / 'vehicle_study.png'}")
    return cells


if __name__ == "__main__":
    main()
