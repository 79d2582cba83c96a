"""Vehicle-level power study through the FullCar SSP packages: four
ball-screw versus four cable absorbers (paper 003 §5–6, Figs. 17–18) on the
Renault Twizy and the Ford Focus, against the paper's quoted ranges and
against four times the quarter car.

    python examples/vehicle_study.py [--duration 5] [--all-classes] [--speeds 30 60 90 120] [--no-coupling]

Each cell is dist/ssp/<Absorber>FullCar.ssp run by libcosim (libcosimpy) with
the car's paper 003 Table 5 design set (`DesignTwizy`, `DesignFocus`: the
car, the design's lead or pulley, generator and loads at all four corners),
the road class and the speed set on the FullCar component (its G_q and
speed), at the package's step. Power = the four absorbers' harvested energy
after the first second over the time left. "4 × quarter car" is the same
set of dist/ssp/<Absorber>QuarterCar.ssp (the car's front corner) times four.
Writes validation/vehicle_study.md and validation/vehicle_study.png.

The exchange step is the package's (0.1 ms) for the ball screw and 25 µs
for the cable (`STEP`), whose coupling error grows with the speed: on the
Focus at 120 km/h on class C it is 1.3 % of the harvested power at 0.1 ms,
0.45 % at 50 µs and 0.15 % at 25 µs. The study measures it again (unless
--no-coupling): both cars at the top speed on class C, both absorbers,
again at 10 µs.

Speed: the absorbers are positively homogeneous (F(λv) = λF(v): linear
generator, diode circuit, friction off), the vehicle is linear and every
class uses the same seeded road profile scaled by √G_q, so the mean power is
proportional to G_q. By default every speed runs on class C and classes A, B,
D are scaled from it; at the top speed class D is also simulated directly and
the report shows how far scaling and direct runs differ (`--all-classes`
simulates every cell).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
import zipfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import cosim
import road
import vehicles

ABSORBERS = ("BallScrewEHSA", "CableEHSA")
CARS = ("twizy", "focus")
SPEEDS = (30, 60, 90, 120)   # paper: 20–120 km/h
CLASSES = ("A", "B", "C", "D")
SETTLE = 1.0  # s: the start on the road, left out of the mean
REFERENCE_STEP = 1e-5  # s: the coupling error's reference
#: The study's exchange step [s] where it is not the package's.
STEP = {"CableEHSA": 2.5e-5}


def package(absorber: str, car_fmu: str, dist=cosim.DIST) -> Path:
    return Path(dist) / "ssp" / f"{absorber.removesuffix('EHSA')}{car_fmu}.ssp"


def package_step(ssp: Path, set_name: str) -> float:
    """The step of the set's .ssd (its OSP FixedStepAlgorithm) [s]."""
    import xml.etree.ElementTree as ET

    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(f"{set_name}.ssd"))
    return float(next(root.iter("{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm")).get("baseStepSize"))


def run(car: str, absorber: str, road_class: str, speed_kmh: float, duration: float,
        car_fmu: str = "FullCar", h: float | None = None, dist=cosim.DIST) -> dict:
    """One package run in libcosim: the car's Design set, the road and the
    speed set on the car FMU, at the package's step (or `h`). Returns the
    mean harvested power of every absorber [W] after SETTLE."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    set_name = "DesignTwizy" if car == "twizy" else "DesignFocus"
    ssp = package(absorber, car_fmu, dist)
    h = package_step(ssp, set_name) if h is None else h
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="ehsa_study_") as tmp:
        with zipfile.ZipFile(ssp) as z:
            z.extractall(tmp)
        ex = CosimExecution.from_ssp_file(str(Path(tmp) / f"{set_name}.ssd"), step_size=round(h * 1e9))
        index = {i.name.decode(): i.index for i in ex.slave_infos()}
        refs = {c: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for c, i in index.items()}
        ex.real_initial_value(index[car_fmu], refs[car_fmu]["G_q"], road.roughness(road_class))
        ex.real_initial_value(index[car_fmu], refs[car_fmu]["speed"], road.kmh(speed_kmh))
        observer = CosimObserver.create_last_value()
        ex.add_observer(observer)
        absorbers = sorted(c for c in index if c.startswith("absorber"))
        energy = []
        for t in (SETTLE, duration):
            if not ex.simulate_until(round(t * 1e9)):
                raise RuntimeError(f"libcosim failed on {ssp} ({set_name}) before {t} s")
            energy.append([observer.last_real_values(index[c], [refs[c]["E_elec"]])[0] for c in absorbers])
    power = (np.array(energy[1]) - np.array(energy[0])) / (duration - SETTLE)
    return dict(car=car, absorber=absorber, road_class=road_class, speed_kmh=speed_kmh, car_fmu=car_fmu, h=h,
                P_corners_W=dict(zip(absorbers, power)), P_elec_W=float(np.sum(power)), wall_s=time.perf_counter() - t0)


def _run(args):
    return run(*args)


def study(duration=5.0, all_classes=False, workers=2, dist=cosim.DIST, speeds=SPEEDS, coupling=True):
    """All cells; returns (cells, direct, quarter, reference): cells by (car,
    absorber, class, speed) with 'scaled' values derived from class C where
    not simulated directly, the direct FullCar runs, the QuarterCar runs
    (class C) and the runs at the reference step."""
    top = max(speeds)
    jobs = [(car, ab, c, sp, duration, "FullCar", STEP.get(ab), dist) for car in CARS for ab in ABSORBERS for sp in speeds
            for c in (CLASSES if all_classes else ("C", "D") if sp == top else ("C",))]
    jobs += [(car, ab, "C", sp, duration, "QuarterCar", STEP.get(ab), dist) for car in CARS for ab in ABSORBERS for sp in speeds]
    if coupling:
        jobs += [(car, ab, "C", top, duration, "FullCar", REFERENCE_STEP, dist) for car in CARS for ab in ABSORBERS]
    with ProcessPoolExecutor(workers) as ex:
        rows = list(ex.map(_run, jobs))
    key = lambda r: (r["car"], r["absorber"], r["road_class"], r["speed_kmh"])  # noqa: E731
    direct = {key(r): r for r in rows if r["car_fmu"] == "FullCar" and r["h"] != REFERENCE_STEP}
    quarter = {key(r): r for r in rows if r["car_fmu"] == "QuarterCar"}
    reference = {key(r): r for r in rows if r["h"] == REFERENCE_STEP}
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
                        P_quarter_W=4 * quarter[(car, ab, "C", sp)]["P_elec_W"] * scale, base=base)
    return cells, direct, quarter, reference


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
        ax.set_title(f"{vehicles.CARS[car]['label']} (FullCar): BS (solid) vs CD (dashed)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle("Vehicle-level power study through the FullCar packages, paper 003 Figs. 17–18 conditions (Table 5 designs)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def against(x: float, lo: float, hi: float) -> str:
    """Where x lies against [lo, hi]: within, or how far outside, relative to the nearer end."""
    if lo <= x <= hi:
        return "within"
    return f"{100 * (x / lo - 1 if x < lo else x / hi - 1):+.0f} % from the range"


def report(cells, direct, quarter, reference, duration) -> str:
    speeds = _speeds(cells)
    top = max(speeds)
    steps = {ab: next(r["h"] for r in direct.values() if r["absorber"] == ab) for ab in ABSORBERS}
    lines = ["# Vehicle-level power study (paper 003 §5–6, Figs. 17–18)", "",
             "Through the SSP packages `dist/ssp/<Absorber>FullCar.ssp` in libcosim: the `FullCar` FMU (7 DOF, "
             "[docs/models/full_car.md](../docs/models/full_car.md); parameters assumed where paper 003 Fig. 12 is "
             "missing) with four absorber FMUs, each car's paper 003 Table 5 design set (`DesignTwizy`, `DesignFocus`), "
             "ISO 8608 roads generated by the FullCar (two independent tracks, the rear wheels a wheelbase behind), "
             f"{duration:g} s per run (the first {SETTLE:g} s left out), exchange step "
             f"{', '.join(f'{h * 1e6:g} µs for the {ab}' for ab, h in steps.items())} (the coupling error below). "
             "Power = mean P_elec summed over the four absorbers. "
             "Class C simulated at every speed; other classes scaled by G_q (exact for these homogeneous absorbers); "
             "class D at the top speed also simulated directly. 4 × QC: the same set of "
             "`dist/ssp/<Absorber>QuarterCar.ssp` (the car's front corner) times four.", "",
             "![vehicle study](vehicle_study.png)", "",
             "| car | speed [km/h] | class | BS-EHSA [W] | CD-EHSA [W] | CD/BS − 1 | BS 4 × QC [W] | CD 4 × QC [W] |",
             "|---|---|---|---|---|---|---|---|"]
    ratios = {car: [] for car in CARS}
    for car in CARS:
        for sp in speeds:
            for c in CLASSES:
                bs, cd = cells[(car, "BallScrewEHSA", c, sp)], cells[(car, "CableEHSA", c, sp)]
                pb, pc = power(bs), power(cd)
                ratios[car].append(pc / pb - 1)
                mark = "" if bs["P_direct_W"] is not None else " (scaled)"
                lines.append(f"| {car} | {sp:g} | {c}{mark} | {pb:.1f} | {pc:.1f} | {100 * (pc / pb - 1):+.0f} % | "
                             f"{bs['P_quarter_W']:.1f} | {cd['P_quarter_W']:.1f} |")
    lines += ["", "## Paper figures against the FMUs", "",
              "| quantity | paper value | FMU value | deviation |", "|---|---|---|---|"]
    for car in CARS:
        lo, hi = 100 * min(ratios[car]), 100 * max(ratios[car])
        lines.append(f"| {car}: CD-EHSA power over BS-EHSA | +80 … +110 % | {lo:+.0f} … {hi:+.0f} % | "
                     f"{'within' if lo >= 80 and hi <= 110 else 'outside'} |")
    for ab in ABSORBERS:
        cell = cells[("focus", ab, "C", top)]
        for label, gq, lo, hi in (("German roads", 100e-6, 350, 500), ("Chinese roads", 270e-6, 400, 700),
                                  ("Eastern European roads", 400e-6, 700, 1200)):
            p = cell["base"]["P_elec_W"] * gq / road.roughness("C")
            lines.append(f"| Focus, {top:g} km/h (paper: 120), G_q = {gq * 1e6:g}e-6 m³ ({label}), {ab} | {lo}–{hi} W | "
                         f"{p:.0f} W | {against(p, lo, hi)} |")
        pc = power(cell)
        lines.append(f"| Focus, {top:g} km/h (paper: 120), class C, {ab} | 500–1000 W (conclusions) | {pc:.0f} W | "
                     f"{against(pc, 500, 1000)} |")
    lines += ["", "## The full car against four quarter cars", "",
              "| car | absorber | speed [km/h] | FullCar [W] | 4 × QuarterCar [W] | FullCar / (4 × QC) − 1 |",
              "|---|---|---|---|---|---|"]
    for car in CARS:
        for ab in ABSORBERS:
            for sp in speeds:
                cell = cells[(car, ab, "C", sp)]
                lines.append(f"| {car} | {ab} | {sp:g} | {power(cell):.1f} | {cell['P_quarter_W']:.1f} | "
                             f"{100 * (power(cell) / cell['P_quarter_W'] - 1):+.1f} % |")
    lines += ["", "4 × QC puts the car's front corner (its share of the body, its spring, its wheel) at all four "
              "corners: it has no pitch or roll, its rear corners are copies of the front one, and every corner meets "
              "one track alike, where the full car's two tracks differ left and right and its rear wheels meet the "
              "front wheels' road a wheelbase later."]
    checks = [(k, cells[k]) for k in cells if cells[k]["P_direct_W"] is not None and k[2] != "C"]
    if checks:
        worst = max(abs(c["P_direct_W"] / c["P_scaled_W"] - 1) for _, c in checks)
        lines += ["", f"Scaling check: {len(checks)} cells simulated directly differ from the G_q-scaled class C "
                      f"value by at most {100 * worst:.2g} %."]
    if reference:
        lines += ["", "## Coupling error of the exchange step", "",
                  f"The same runs at {REFERENCE_STEP * 1e6:g} µs (libcosim exchanges values once per step, so each "
                  "absorber's force reaches the car one step late):", "",
                  "| cell | step | P at the step [W] | P at 10 µs [W] | error of the sum | worst absorber |", "|---|---|---|---|---|---|"]
        for k, ref in sorted(reference.items()):
            run_ = direct[k]
            worst = max(ref["P_corners_W"], key=lambda c: abs(run_["P_corners_W"][c] / ref["P_corners_W"][c] - 1))
            lines.append(f"| {k[0]} {k[1]} class {k[2]} {k[3]:g} km/h | {run_['h'] * 1e6:g} µs | {run_['P_elec_W']:.2f} | "
                         f"{ref['P_elec_W']:.2f} | {100 * (run_['P_elec_W'] / ref['P_elec_W'] - 1):+.3f} % | "
                         f"{worst} {100 * (run_['P_corners_W'][worst] / ref['P_corners_W'][worst] - 1):+.3f} % |")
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
              "inertias here are assumed (docs/models/full_car.md, section 5), and the absorber sits at the wheel "
              "(motion ratio 1).",
              "- The paper delays the rear wheels' road by eq. (31), a Padé filter whose phase departs from the delay "
              "above a few hertz; the FullCar reads the rear wheels' road a wheelbase behind, exactly "
              "(docs/models/full_car.md, section 3).",
              "- The paper's Figs. 17–18 are plots we do not have, so only the ranges quoted in its text are compared.",
              f"- Runs are short ({duration:g} s, {SETTLE:g} s left out) to keep the example to a few minutes: the CD/BS "
              "ratio carries a few per cent of sampling noise (the same seeded road is used for both absorbers, which "
              "cancels most of it); `--duration 30` tightens it."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=5.0, help="simulated time per run [s]")
    ap.add_argument("--all-classes", action="store_true", help="simulate every class instead of scaling class C")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--speeds", nargs="+", type=float, default=list(SPEEDS), help="[km/h]")
    ap.add_argument("--no-coupling", action="store_true", help="skip the runs at the reference step")
    ap.add_argument("--out", type=Path, default=cosim.ROOT / "validation")
    a = ap.parse_args(argv)
    missing = [m for m in ABSORBERS if m not in cosim.available() or not package(m, "FullCar").exists()]
    a.out.mkdir(parents=True, exist_ok=True)
    md = a.out / "vehicle_study.md"
    if missing:
        md.write_text("# Vehicle-level power study\n\nNot run: " + ", ".join(missing) + " not built.\n")
        print("not run:", ", ".join(missing), "not built; wrote", md)
        return None
    t0 = time.perf_counter()
    cells, direct, quarter, reference = study(a.duration, a.all_classes, a.workers, speeds=tuple(a.speeds),
                                              coupling=not a.no_coupling)
    plot(cells, a.out / "vehicle_study.png")
    text = report(cells, direct, quarter, reference, a.duration)
    md.write_text(text)
    print(text[text.index("## Paper figures"):text.index("## The full car")])
    print(f"{len(direct) + len(quarter) + len(reference)} runs in {time.perf_counter() - t0:.1f} s; wrote {md} and "
          f"{a.out / 'vehicle_study.png'}")
    return cells


if __name__ == "__main__":
    main()
