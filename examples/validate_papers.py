"""Paper-validation report: every absorber FMU present in dist/ on the bench
conditions of its paper.

    python examples/validate_papers.py [--out validation]

Writes validation/report.md (one table per paper: quantity | paper value |
FMU value | deviation | note) and PNGs (force–displacement loops,
force–velocity, power and efficiency against load). Paper values and
conditions: the papers (000–004, cited in each model's documentation) and
the check values of docs/models/<type>.md; figures the model cannot reach
are listed with the reason.
Sign convention: F > 0 is tension (resisting extension); paper 000 plots
extension force negative, so its "−6972 N" is our +6972 N.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import bench
import cosim
from bench import pct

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


RPM = 60 / (2 * np.pi)


class Section:
    def __init__(self, model: str, title: str, conditions: str):
        self.model, self.title, self.conditions = model, title, conditions
        self.rows: list[tuple[str, str, str, str, str]] = []
        self.figures: list[Path] = []
        self.notes: list[str] = []

    def row(self, quantity, paper, fmu, deviation="", note=""):
        self.rows.append((quantity, paper, fmu, deviation, note))

    def plots(self, out: Path, prefix: str, loops: dict, load: dict, title: str, inertia: float = 0.0):
        """The two standard figures: loops of some runs (of F + inertia·a),
        power/efficiency vs load."""
        self.figures.append(loops_figure(loops, title, out / f"{prefix}_loops.png", "", inertia))
        self.figures.append(load_figure(load, title, out / f"{prefix}_load.png"))

    def markdown(self, base: Path) -> str:
        out = [f"## {self.title}", "", self.conditions, "",
               "| quantity | paper value | FMU value | deviation | note |", "|---|---|---|---|---|"]
        # A '|' inside a cell (mean |v|) would split the Markdown column.
        out += [f"| {' | '.join(c.replace('|', chr(92) + '|') for c in r)} |" for r in self.rows]
        out += [""] + [f"- {n}" for n in self.notes] + [""]
        out += [f"![{f.stem}]({f.relative_to(base)})" for f in self.figures]
        return "\n".join(out) + "\n"


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _finish(fig, axes, title: str, path: Path, which="major") -> Path:
    for a in axes:
        a.grid(alpha=0.3, which=which)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)
    return path


def loops_figure(runs: dict, title: str, path: Path, label="R_load", inertia: float = 0.0):
    """Force–displacement and force–velocity of the last cycle per run: of
    F, or with a rigid inertia [kg] of F + inertia·a (the papers' force)."""
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    for key, r in runs.items():
        s = r.last(1)
        ax[0].plot(1e3 * r.x[s], 1e-3 * r.total(inertia)[s], label=f"{label} {key}")
        ax[1].plot(r.v[s], 1e-3 * r.total(inertia)[s], label=f"{label} {key}")
    ax[0].set_xlabel("displacement x [mm] (> 0 extended)")
    ax[1].set_xlabel("velocity v [m/s] (> 0 extension)")
    force = f"F + m_eq·a, m_eq = {inertia:.1f} kg" if inertia else "F"
    for a, name in zip(ax, ("force–displacement", "force–velocity")):
        a.set_ylabel(f"force {force} [kN] (> 0 tension)")
        a.set_title(name)
    return _finish(fig, ax, title, path)


def load_figure(runs: dict, title: str, path: Path):
    """Mean/peak P_elec and efficiency against R_load."""
    plt = _plt()
    R = np.array(sorted(runs))
    mean = [np.mean(runs[r].P[runs[r].last(2)]) for r in R]
    peak = [np.max(runs[r].P[runs[r].last(2)]) for r in R]
    eff = [100 * runs[r].efficiency() for r in R]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    ax[0].plot(R, peak, "o-", label="peak P_elec")
    ax[0].plot(R, mean, "s-", label="mean P_elec")
    ax[0].set_ylabel("electrical power [W]")
    ax[0].set_title("power vs load")
    ax[1].plot(R, eff, "o-", color="C2", label="P_elec / (F·v), cycle mean")
    ax[1].set_ylabel("efficiency [%]")
    ax[1].set_title("efficiency vs load")
    for a in ax:
        a.set_xscale("log")
        a.set_xlabel("external load R_load [Ω]")
    return _finish(fig, ax, title, path, "both")


def peak_last(r: bench.Run) -> float:
    return float(np.max(r.P[r.last(1)]))


def check_rack_pinion(sec: Section, out: Path, dist):
    """Paper 001 damping and peak power (Figs. 13–14), efficiencies, m_eq."""
    m = sec.model
    runs = {R: bench.sine(m, 0.03, 0.5, 3, R, dist=dist, extra=("omega_gen", "I_gen"))
            for R in (10, 20, 30, 42, 60, 94, 150)}
    for R, paper in ((30, 5000), (94, 1800)):
        c = runs[R].fit()[0]
        sec.row(f"equivalent damping at {R} Ω [N·s/m]", f"{paper}", f"{c:.0f}", pct(c, paper), "Fig. 13")
    for R, paper in ((42, 22), (94, 12)):
        p = peak_last(runs[R])
        sec.row(f"peak electrical power at {R} Ω [W]", f"{paper}", f"{p:.1f}", pct(p, paper), "Fig. 14")
    ab = cosim.Absorber(m, dist=dist)
    ke, m_eq = ab.start("ke"), ab.get("m_eq")[0]
    G, eta_g, k_g, J_g, J_m, m_rc = (ab.start(k) for k in ("G", "eta_g", "k_g", "J_g", "J_m", "m_rc"))
    ab.free()
    r = runs[94]
    s = r.last(2)
    eta = r.efficiency()
    sec.row("total efficiency at 94 Ω [%]", "56", f"{100 * eta:.1f}", pct(eta, 0.56),
            "not reproducible: the paper's own damping and power figures (Figs. 13–14) imply ≈ 73 %; "
            "test_rack_pinion.py::test_unreachable_total_efficiency_56_percent_at_94_ohm_contradicts_figs_13_and_14")
    # Generator power ke·ω·i over absorbed power: the gear train's share.
    mech = float(np.mean(ke * r.extra["omega_gen"][s] * r.extra["I_gen"][s]) / np.mean(r.F[s] * r.v[s]))
    sec.row("mechanical efficiency at 94 Ω [%]", "60", f"{100 * mech:.1f}", pct(mech, 0.60),
            "not reproducible: implied η_g ≈ 78 % (same test)")
    m_cf = (J_g + J_m * k_g ** 2 / eta_g) / (k_g / G) ** 2 + m_rc
    sec.row("equivalent mass m_eq [kg]", f"{m_cf:.2f} (eq. 15)", f"{m_eq:.2f}", pct(m_eq, m_cf),
            "calculated parameter; the vehicle carries it, so F leaves it out")
    K, K_total = r.fit()[1], r.fit(inertia=m_eq)[1]
    sec.row("mass in F, from K = −ω² m [kg]", "0", f"{-K / (np.pi ** 2):.3f}", "",
            f"the loops below are of F + m_eq·a, with Fig. 10's negative slope K = {K_total:.0f} N/m = "
            f"−ω²·{-K_total / np.pi ** 2:.1f} kg")
    sec.plots(out, "rack_pinion", {f"{R} Ω": runs[R] for R in (30, 42, 94)}, runs,
              f"{m}: 30 mm, 0.5 Hz (paper 001 Figs. 10–14)", inertia=m_eq)


def closed_form_c(G, kt, ke, eta, R, Ri, L, w):
    """Paper 003 eq. (6) [N·s/m] (G = 2π/τ)."""
    Rt = R + Ri
    return G ** 2 * kt * ke * Rt / (eta * (Rt ** 2 + (L * w) ** 2))


def check_ball_screw(sec: Section, out: Path, dist):
    """Paper 003 eqs. (5)–(6) on the bench and the Table 5 designs' damping."""
    m = sec.model
    ab = cosim.Absorber(m, dist=dist)
    p = {k: ab.start(k) for k in ("tau", "eta_bs", "J_m", "J_s", "ke", "kt", "R_i", "L")}
    m_eq = ab.get("m_eq")[0]
    ab.free()
    G, w = 1 / p["tau"], 2 * np.pi
    runs = {R: bench.sine(m, 0.01, 1.0, 3, R, dist=dist) for R in (5, 15, 47, 62, 94, 109, 300)}
    for R in (15, 47, 109):
        c = runs[R].fit()[0]
        cf = closed_form_c(G, p["kt"], p["ke"], p["eta_bs"], R, p["R_i"], p["L"], w)
        sec.row(f"c_eq at {R} Ω [N·s/m]", f"{cf:.1f} (eq. 6)", f"{c:.1f}", pct(c, cf))
    m_cf = G ** 2 * (p["J_m"] + p["J_s"]) / p["eta_bs"]
    K = runs[15].fit()[1]
    Rt = 15 + p["R_i"]
    k_cf = G ** 2 * p["kt"] * p["ke"] * p["L"] * w ** 2 / (p["eta_bs"] * (Rt ** 2 + (p["L"] * w) ** 2))
    sec.row("equivalent mass m_eq [kg]", f"{m_cf:.2f} (eq. 5)", f"{m_eq:.2f}", pct(m_eq, m_cf),
            "calculated parameter; the vehicle carries it, so F leaves it out")
    sec.row("mass in F, from K = k_eq − ω² m at 15 Ω [kg]", "0", f"{(k_cf - K) / w ** 2:.3f}", "",
            f"F + m_eq·a: {(k_cf - runs[15].fit(inertia=m_eq)[1]) / w ** 2:.2f} kg (eq. 5's term)")
    for car in ("twizy", "focus"):
        start, r_ext = design(car, m)
        for direction, v in (("extension", 0.1), ("compression", -0.1)):
            r = bench.drive(m, lambda t: v, 0.3, r_ext, start, dist=dist)
            c = r.F[-1] / v
            R = r_ext if v > 0 else start["R_load_compression"]
            cf = closed_form_c(2 * np.pi / (start["tau"] * 2 * np.pi), start.get("kt", p["kt"]), start.get("ke", p["ke"]),
                               p["eta_bs"], R, start.get("R_i", p["R_i"]), start.get("L", p["L"]), 0.0)
            sec.row(f"Table 5 {car} design, {direction} damping at {R:g} Ω [N·s/m]", f"{cf:.1f} (eq. 6)",
                    f"{c:.1f}", pct(c, cf), "as printed: extension almost undamped" if v > 0 else "")
    sec.plots(out, "ball_screw", {f"{R} Ω": runs[R] for R in (15, 47, 109)}, runs, f"{m}: 10 mm, 1 Hz (paper 003 Fig. 6)",
              inertia=m_eq)


def check_cable(sec: Section, out: Path, dist):
    """Paper 004 Table 2 damping, its bench powers and efficiency; m* of eq. (24)."""
    m = sec.model
    table2 = {2: 2720, 10: 1405, 25: 738, 100: 220}
    runs = {R: bench.sine(m, 0.01, 0.5, 3, R, dist=dist) for R in table2}
    for R, paper in table2.items():
        c = runs[R].fit()[0]
        sec.row(f"c_eq at {R} Ω [N·s/m]", f"{paper}", f"{c:.0f}", pct(c, paper), "Table 2")
    c0 = bench.sine(m, 0.01, 0.5, 3, 0.0, dist=dist).fit()[0]
    sec.row("c_eq at R_load = 0 [N·s/m]", "< 3500 (§III)", f"{c0:.0f}", pct(c0, 3500),
            "short circuit G²·ke·kt/(η·R_i), 1.2 % above the paper's bound (met from ≈ 0.08 Ω of load); "
            "test_cable.py::test_deviation_damping_at_zero_load_exceeds_the_papers_3500_bound_by_1_2_percent")
    for R, paper in ((15, 1.4), (109, 0.5)):
        p = peak_last(bench.sine(m, 0.015, 1.0, 3, R, dist=dist))
        sec.row(f"peak electrical power at {R} Ω, 15 mm, 1 Hz [W]", f"{paper}", f"{p:.2f}", pct(p, paper),
                "not reproducible: the FMU's peak is η·R/(R + R_i)·c_eq·v² of its Table 2 damping; the paper's would need "
                "c_eq ≈ 283 / 74 N·s/m, and its ratio 2.8 is not the generator law's 3.94 at any speed; "
                "test_cable.py::test_unreachable_bench_peak_power_follows_from_c_eq_not_the_papers")
    r = bench.sine(m, 0.01, 1.0, 3, 25.0, start={"R_load_compression": 20.0}, dist=dist)
    eta = r.efficiency()
    sec.row("efficiency, 25 Ω ext / 20 Ω comp [%]", "≈ 60", f"{100 * eta:.1f}", pct(eta, 0.60), "§VI, eq. (37)")
    ab = cosim.Absorber(m, dist=dist)
    if "m_star" in ab.variables and "m_star_printed" in ab.variables:
        ms, mp = ab.get("m_star", "m_star_printed")
        sec.row("core mass m* [kg]", "23.66 (eq. 24 as printed)", f"{ms:.2f}", pct(ms, 23.66),
                f"the FMU derives m* from stage energy balances; its m_star_printed = {mp:.2f} kg")
    ab.free()
    sec.plots(out, "cable", {f"{R} Ω": runs[R] for R in runs}, runs, f"{m}: 10 mm, 0.5 Hz (paper 004 Table 2)")


def eq41_efficiency(r, amplitude: float, freq: float) -> float:
    """Paper 000 eq. (41): peak extension power over peak extension force times peak speed."""
    s = r.last(1)
    return float(np.max(r.P[s]) / (np.max(r.F[s]) * amplitude * 2 * np.pi * freq))


def check_hydraulic(sec: Section, out: Path, dist):
    """Paper 000 peak forces and powers (Figs. 4–6), the uniform-speed test and efficiencies."""
    m = sec.model
    runs = {}
    for f, R, paper in ((0.62, 10, 3393), (0.62, 100, 2210), (0.23, 10, 1023), (0.23, 100, 583)):
        runs[(f, R)] = r = bench.sine(m, 0.05, f, 3, R, dist=dist)
        fmax = float(np.max(r.F[r.last(1)]))
        sec.row(f"extension peak force, {f} Hz, {R} Ω [N]", f"{paper}", f"{fmax:.0f}", pct(fmax, paper), "Fig. 4")
    comp = -float(np.min(runs[(0.23, 10)].F[runs[(0.23, 10)].last(1)]))
    sec.row("compression peak force, 0.23 Hz, 10 Ω [N]", "< 1000", f"{comp:.0f}", pct(comp, 1000),
            "not reproducible: A_r·P_t plus the valve-1 drop alone exceed 1 kN; "
            "test_hydraulic.py::test_deviation_compression_peak_at_023_hz_is_above_1_kn_by_the_static_bound")
    r = bench.sine(m, 0.05, 1.655, 4, 53, dist=dist)
    s = r.last(1)
    for q, val, paper in (("extension peak force [N]", np.max(r.F[s]), 6972), ("compression peak force [N]", -np.min(r.F[s]), 2768),
                          ("peak electrical power [W]", np.max(r.P[s]), 505.52)):
        sec.row(f"{q}, 1.655 Hz, 53 Ω", f"{paper}", f"{val:.1f}", pct(val, paper), "Fig. 6")
    eta = eq41_efficiency(r, 0.05, 1.655)
    sec.row("efficiency eq. (41), 1.655 Hz, 53 Ω [%]", "14.5", f"{100 * eta:.2f}", pct(eta, 0.145),
            "the paper's own force and power figures give 13.95 % (docs/models/hydraulic.md)")
    sec.row("energy efficiency mean P_elec / mean F·v, 1.655 Hz, 53 Ω [%]", "—", f"{100 * r.efficiency(1):.1f}", "",
            "not a paper figure: eq. (41) divides peak values")
    u = bench.triangle(m, 0.05, 0.19, 3, 10, dist=dist)
    s = u.last(1) & (u.v > 0)
    p = float(np.median(u.P[s]))
    sec.row("power at uniform 0.19 m/s, 10 Ω [W]", "103.7", f"{p:.1f}", pct(p, 103.7),
            f"conclusions (3): steady extension stroke (median; {np.max(u.P[u.last(1)]):.0f} W peak at reversal)")
    loads = {R: bench.sine(m, 0.05, 0.62, 3, R, dist=dist) for R in (10, 30, 50, 100)}
    effs = ", ".join(f"{100 * eq41_efficiency(loads[R], 0.05, 0.62):.1f} %" for R in loads)
    sec.row("efficiency eq. (41) at 10/30/50/100 Ω, 0.62 Hz", "8–18 %, rising as the load falls", effs, "",
            "within 8–18 %, but not monotonic: the model peaks near 30 Ω (docs/models/hydraulic.md)")
    sec.plots(out, "hydraulic", {f"{R} Ω": loads[R] for R in loads}, loads, f"{m}: ±50 mm, 0.62 Hz (paper 000 Figs. 4–5)")


def check_pneumatic(sec: Section, out: Path, dist):
    """Paper 002 §VIII operating point (4.2 barg, 1000 rpm, 40 W, 1.25 l/s) and §III's quasi-static figures."""
    m = sec.model
    extra = ("p_receiver", "omega_motor", "P_shaft", "Q_free")
    ab = cosim.Absorber(m, dist=dist)
    have = [e for e in extra if e in ab.variables]
    p_a = ab.start("p_a") if "p_a" in ab.variables else 101325.0
    R = 15.135   # nominal load: 1000 rpm at 4.2 barg (docs/models/pneumatic.md, section 3.1)
    ab.free()
    runs = {}
    amp = 0.049
    for label, f in (("mean |v| 0.4 m/s", 0.4 / (4 * amp)), ("mean |v| 0.45 m/s, where the tests check it", 0.45 / (4 * amp)),
                     ("peak v 0.4 m/s", 0.4 / (2 * np.pi * amp))):
        n = int(round(20 * f))
        runs[label] = r = bench.sine(m, amp, f, n, R, extra=tuple(have), dist=dist)
        s = r.t > r.t[-1] - 5
        vals = {k: float(np.mean(r.extra[k][s])) for k in have}
        tag = f" ({label})"
        if "p_receiver" in vals:
            g = (vals["p_receiver"] - p_a) / 1e5
            sec.row("receiver pressure [barg]" + tag, "4.2", f"{g:.2f}", pct(g, 4.2), "§VIII")
        if "omega_motor" in vals:
            sec.row("air-motor speed [rpm]" + tag, "1000", f"{vals['omega_motor'] * RPM:.0f}", pct(vals["omega_motor"] * RPM, 1000))
        if "P_shaft" in vals:
            sec.row("motor shaft power [W]" + tag, "40", f"{vals['P_shaft']:.1f}", pct(vals["P_shaft"], 40))
        pe = float(np.mean(r.P[s]))
        sec.row("electrical power P_elec [W]" + tag, "40 (\"power output\")", f"{pe:.1f}", pct(pe, 40),
                "the paper's 40 W is the motor's rating; the generator loses the rest")
        if "Q_free" in vals:
            sec.row("delivered free air [l/s]" + tag, "1.25", f"{1e3 * vals['Q_free']:.3f}", pct(1e3 * vals["Q_free"], 1.25))
    r = runs["mean |v| 0.4 m/s"]
    s = r.t > r.t[-1] - 5
    c = float(np.mean(r.F[s] * r.v[s]) / np.mean(r.v[s] ** 2))
    sec.row("equivalent damping [N·s/m]", "3273 (quasi-static)", f"{c:.0f}", pct(c, 3273),
            "not reproducible: the paper's figure is A₁·4.2 barg/0.4 m/s, full receiver pressure over the whole stroke; "
            "the FMU's chambers deliver over part of it only; "
            "test_pneumatic.py::test_unreachable_damping_3273_assumes_full_pressure_over_the_whole_stroke")
    pm = float(np.mean(r.F[s] * r.v[s]))
    sec.row("absorbed power [W]", "523.6 (quasi-static)", f"{pm:.1f}", pct(pm, 523.6), "same assumption")
    sec.notes.append("Where the receiver stays below 4.2 barg at a mean |v| of 0.4 m/s: the delivered free air is bounded "
                     "by mass conservation (swept volume of the annular and full-bore chambers), below the 1.25 l/s the "
                     "motor takes at 4.2 barg; see the PneumaticEHSA documentation.")
    sec.figures.append(pneumatic_figure(runs, p_a, out / "pneumatic_bench.png"))


def pneumatic_figure(runs, p_a, path):
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    for label, r in runs.items():
        if "p_receiver" in r.extra:
            ax[0].plot(r.t, (r.extra["p_receiver"] - p_a) / 1e5, label=label)
        s = r.last(1)
        ax[1].plot(1e3 * r.x[s], 1e-3 * r.F[s], label=label)
    ax[0].axhline(4.2, color="k", ls="--", lw=0.8, label="paper: 4.2 barg")
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel("receiver pressure [barg]")
    ax[0].set_title("receiver pressure")
    ax[1].set_xlabel("displacement x [mm] (> 0 extended)")
    ax[1].set_ylabel("force F [kN] (> 0 tension)")
    ax[1].set_title("force–displacement, last cycle")
    return _finish(fig, ax, "PneumaticEHSA: 49 mm sinusoid (paper 002 §VIII operating point)", path)


#: Per FMU: the check, the section title and the bench conditions.
CHECKS = {
    "RackPinionEHSA": (check_rack_pinion,
        "RackPinionEHSA — paper 001 (Li, Zuo et al., IEEE TVT 2013)",
        "Bench: sinusoid 30 mm amplitude, 0.5 Hz (paper 001 §IV, Figs. 10–14), 3 cycles, last 2 fitted; "
        "c from the least-squares fit F = c·v + K·x + f0. F leaves the rigid inertia m_eq to the vehicle: "
        "the paper's force, eq. (14), is F + m_eq·a."),
    "BallScrewEHSA": (check_ball_screw,
        "BallScrewEHSA — paper 003 §3 (BS-EHSA), eqs. (5)–(7), Tables 1, 2, 5",
        "Bench: sinusoid 10 mm, 1 Hz (paper 003 Fig. 6), friction off (default). Paper values are the "
        "closed forms of eqs. (5)–(6) with Table 1/2 data; the paper's measured curves are images. F leaves "
        "the rigid inertia m_eq to the vehicle: the paper's force is F + m_eq·a."),
    "CableEHSA": (check_cable,
        "CableEHSA — paper 004 (Bowen et al.), Table 2, §V; paper 003 §4",
        "Table 2: sinusoid 10 mm, 0.5 Hz, friction off (default); powers: 15 mm, 1 Hz (paper 004 Fig. 13); "
        "efficiency: 10 mm, 1 Hz, 25 Ω extension / 20 Ω compression (paper 004 §VI)."),
    "HydraulicEHSA": (check_hydraulic,
        "HydraulicEHSA — paper 000 (Wu & Xu 2020), §4, Figs. 4–6, conclusions",
        "Bench: sinusoid ±50 mm (paper 000 Table 1); uniform excitation for the 0.19 m/s test. Extension "
        "force = max F (tension), compression force = −min F."),
    "PneumaticEHSA": (check_pneumatic,
        "PneumaticEHSA — paper 002 (Zakaria & Sahari 2017), §III, §VIII",
        "Bench: sinusoid 49 mm amplitude (almost the full 100 mm stroke) at 2.04 Hz, i.e. mean |v| = 0.4 m/s "
        "(the conclusions' \"average velocity\"), 20 s from a charged receiver, means over the last 5 s; "
        "second run with 0.4 m/s as the peak velocity (§III's formula), 1.30 Hz. R_load = 15.135 Ω (nominal load: 1000 rpm at 4.2 barg, docs/models/pneumatic.md)."),
}


def heldout_section(present, only) -> list[str]:
    """The held-out predictions of examples/heldout.py for the models built."""
    import heldout
    results = [split() for m, split in heldout.SPLITS.items() if m in present and (not only or m in only)]
    if not results:
        return []
    return ["## Held-out predictions", "",
            "Each calibrated model fitted again, through its FMU with start values and without changing its defaults "
            "(`examples/heldout.py`), on part of the published figures its defaults were fitted to; the others are "
            "predicted. `tests/python/test_heldout.py` holds each prediction to twice its error here. The pneumatic "
            "motor's two parameters and nominal load are fitted to the three figures of its one operating point and "
            "the ball screw has no calibrated parameter: neither has a figure to hold out.", "",
            heldout.markdown(results)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=cosim.ROOT / "validation")
    ap.add_argument("--only", nargs="+", default=None, help="run only these FMUs")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    present = cosim.available()
    parts = ["# Paper validation report", "",
             "Generated by `python examples/validate_papers.py` from the FMUs in dist/. Deviation = FMU / paper − 1. "
             "Sign convention: F > 0 tension (resisting extension), v > 0 extension.", ""]
    absent = [m for m in cosim.MODELS if m not in present]
    unpublished = [m for m in present if m not in CHECKS]
    parts += [f"FMUs checked: {', '.join(m for m in present if m in CHECKS) or 'none'}. Not built: {', '.join(absent) or 'none'}."
              + (f" No published figures to check: {', '.join(unpublished)}." if unpublished else ""), ""]
    for m in cosim.MODELS:
        if m not in present or m not in CHECKS or (a.only and m not in a.only):
            continue
        check, title, conditions = CHECKS[m]
        sec = Section(m, title, conditions)
        check(sec, a.out, cosim.DIST)
        parts.append(sec.markdown(a.out))
        print(f"== {sec.title}")
        for q, paper, fmu, dev, _ in sec.rows:
            print(f"  {q:55s} paper {paper:>28s}  FMU {fmu:>22s}  {dev}")
    parts += heldout_section(present, a.only)
    parts += ["## Vehicle-level power study (paper 003 Figs. 17–18)", "",
              "Written by `python examples/vehicle_study.py` to [vehicle_study.md](vehicle_study.md) "
              "(four ball-screw vs four cable absorbers on a 7-DOF Twizy and Focus; \"cable harvests 80–110 % "
              "more\"; Focus 350–500 W at 120 km/h)."]
    report = a.out / "report.md"
    report.write_text("\n".join(parts) + "\n")
    print("wrote", report)


if __name__ == "__main__":
    main()
