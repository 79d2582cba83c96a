"""Helpers shared by the electromagnetic-absorber tests (ball screw, cable):
the acceptance runs, the generator's closed form and the presets of
paper 003 (Tables 1, 5, 6) as fmpy start-value dicts."""
from __future__ import annotations

import math

import numpy as np

from support import Sim, fit_cycle, sinusoid, status_of

A = 0.01      # m: 10 mm amplitude of the acceptance runs
SETTLE = 2.0  # s: start transients (current, cable mode) die out before fitting
RPM = 2 * math.pi / 60

# Generator presets (paper 003 Table 1 / Table 6); rotor inertia of the 136210 is not given.
MAXON_218010 = {"ke": 60 / (69.7 * 2 * math.pi), "kt": 0.137, "R_i": 6.6, "L": 1.7e-3,
                "I_max": 1.38, "omega_max": 12000 * RPM}
MAXON_136210 = {"ke": 60 / (364 * 2 * math.pi), "kt": 0.0263, "R_i": 0.143, "L": 0.056e-3,
                "I_max": 12.5, "omega_max": 12000 * RPM}


def lead(mm_per_rev: float) -> float:
    """Feed per revolution [mm/rev] as the FMUs' SI lead [m/rad]."""
    return mm_per_rev * 1e-3 / (2 * math.pi)


# Paper 003 Table 5: R_load is the extension (positive-current) load, R_load_compression the other.
BS_FOCUS = {"tau": lead(3.5), "R_load": 1000.0, "R_load_compression": 0.6, **MAXON_136210}
BS_TWIZY = {"tau": lead(6.0), "R_load": 1300.0, "R_load_compression": 3.0, **MAXON_218010}
# The cable's feed is 2π·R_pg/(k_mu·k_pt): R_pg sets it with k_mu = 5, k_pt = 2 kept.
CD_FOCUS = {"R_pg": lead(3.0) * 10, "R_load": 0.7, "R_load_compression": 3.0, **MAXON_136210}
CD_TWIZY = {"R_pg": lead(6.0) * 10, "R_load": 40.0, "R_load_compression": 2.0, **MAXON_218010}


def generator_ck(G: float, eta: float, R: float, f: float, ke=0.137, kt=0.137, R_i=6.6, L=1.7e-3, **_):
    """Damping and stiffness of a generator behind a transmission G/η with
    load R at frequency f (paper 003 eqs. (6)–(7), (25)–(26))."""
    w = 2 * math.pi * f
    rt = R + R_i
    d = rt * rt + (L * w) ** 2
    return G * G * ke * kt * rt / (eta * d), G * G * ke * kt * L * w * w / (eta * d)


def sine_run(sim: Sim, f: float, h: float, t_end: float | None = None, outputs=("F",), amplitude=A):
    """x = A sin(2πft), the velocity sampled at mid-step: the held input is
    then a second-order approximation of the continuous motion."""
    v, _, _ = sinusoid(amplitude, f)
    return sim.run(lambda t: v(t + h / 2), t_end or SETTLE + 2 / f, h, outputs=outputs)


def fitted(identifier: str, start: dict, f: float, h: float = 1e-4, inertia: float = 0.0):
    """c and K = k − ω²m fitted over whole cycles after SETTLE to F, or to
    F + inertia·a with a the acceleration of the sinusoid (the force with
    a rigid inertia the FMU leaves to the vehicle)."""
    sim = Sim(identifier, start)
    t, out = sine_run(sim, f, h)
    sim.free()
    force = out["F"] + inertia * sinusoid(A, f)[2](t)
    c, K, _ = fit_cycle(t, force, A, f, cycles_to_skip=math.ceil(SETTLE * f))
    return c, K


def steady_damping(identifier: str, start: dict, v: float, t_end: float = 1.5, h: float = 1e-3):
    """F/v after a constant velocity v [m/s] has been held for t_end."""
    sim = Sim(identifier, start)
    _, out = sim.run(lambda t: v, t_end, h, outputs=("F",))
    sim.free()
    return out["F"][-1] / v


# Table 5 designs: the documentation (docs/models/ball_screw.md, cable.md)
# claims the closed-form damping (ω → 0) is met within 0.1 %; measured:
# ball screw 0.0000 %, cable at most 0.062 % (Focus, compression).
TABLE5_TOL = 0.001


def assert_table5_design(identifier: str, design: dict, closed_ext: float, closed_comp: float):
    """Steady damping at ±0.05 m/s against the closed forms, per direction;
    returns the FMU's (extension, compression) damping."""
    measured = []
    for v, c in ((0.05, closed_ext), (-0.05, closed_comp)):
        measured.append(steady_damping(identifier, design, v))
        print(f"{identifier} {v:+} m/s: {measured[-1]:.4f} N·s/m, closed form {c:.4f} ({100 * (measured[-1] / c - 1):+.4f} %)")
        assert abs(measured[-1] / c - 1) < TABLE5_TOL, (v, measured[-1], c)
    return tuple(measured)


def half_slopes(identifier: str, start: dict, f: float = 0.5, h: float = 1e-4):
    """Slopes of F over v fitted on the extension (v > 0) and compression
    (v < 0) halves of whole cycles: F = c v + K x on each."""
    sim = Sim(identifier, start)
    t, out = sine_run(sim, f, h)
    sim.free()
    v, x, _ = sinusoid(A, f)
    n = math.floor((t[-1] - SETTLE) * f)
    sel = t > t[-1] - n / f
    slopes = []
    for half in (v(t) > 0, v(t) < 0):
        s = sel & half
        (c, _), *_ = np.linalg.lstsq(np.column_stack([v(t[s]), x(t[s])]), out["F"][s], rcond=None)
        slopes.append(c)
    return tuple(slopes)


def energy_balance(identifier: str, start: dict, f: float = 1.0, h: float = 1e-3):
    """(E_elec, ∫P_elec dt, E_mech, ∫F·v dt, mean P_elec, mean F·v) over a sine run;
    the integrals use the held velocity of each step and the trapezoid rule on F and P."""
    v, _, _ = sinusoid(A, f)
    sim = Sim(identifier, {**start, "v": v(h / 2)})
    f0, p0 = sim.get("F", "P_elec")  # outputs at the start, for the first trapezoid
    t, out = sine_run(sim, f, h, t_end=4 / f, outputs=("F", "P_elec", "E_elec", "E_mech"))
    sim.free()
    v_held = v(t - h / 2)  # the input held over the step that ends at t
    F = np.concatenate([[f0], out["F"]])
    P = np.concatenate([[p0], out["P_elec"]])
    int_p = np.sum(h / 2 * (P[:-1] + P[1:]))
    int_fv = np.sum(h / 2 * (F[:-1] + F[1:]) * v_held)
    cycles = t > t[-1] - 2 / f
    return (out["E_elec"][-1], int_p, out["E_mech"][-1], int_fv,
            out["P_elec"][cycles].mean(), (out["F"] * v_held)[cycles].mean())


def assert_passive_with_consistent_energies(identifier: str, start: dict, tol: float):
    """E_elec and E_mech match the integrals of P_elec and F·v (the
    trapezoid rule's error) within tol; P_elec < F·v on average."""
    e_elec, int_p, e_mech, int_fv, p_elec, p_mech = energy_balance(identifier, start)
    print(f"{identifier}: E_elec {e_elec / int_p - 1:+.2e}, E_mech {e_mech / int_fv - 1:+.2e} from the integrals")
    assert abs(e_elec / int_p - 1) < tol, (e_elec, int_p)
    assert abs(e_mech / int_fv - 1) < tol, (e_mech, int_fv)
    assert 0 < p_elec < p_mech


def run_flags(identifier: str, start: dict, velocity, t_end: float, h: float, flags):
    """Step with v = velocity(t); returns the Boolean outputs per step and
    the logger messages. Every step is fmi2OK: a limit is no warning."""
    sim = Sim(identifier, start)
    seen = []
    for k in range(int(round(t_end / h))):
        status = status_of(lambda: sim.step(h, v=velocity(k * h)))
        assert status == 0, f"step {k}: status {status}, expected fmi2OK; {sim.messages}"
        seen.append(sim.get_bool(*flags))
    sim.free()
    return np.array(seen), sim.messages


def staircase_error(identifier: str, R: float, h: float, exact, f: float = 1.0, t_end: float = 3.0, start=None):
    """Max |F − exact(v_held, h, R)| over the peak of exact: the FMU's
    integration against the exact solution for the same held inputs."""
    sim = Sim(identifier, {**(start or {}), "R_load": R})
    t, out = sine_run(sim, f, h, t_end=t_end)
    sim.free()
    assert np.isfinite(out["F"]).all()
    ref = exact(sinusoid(A, f)[0](t - h / 2), h, R)
    return np.abs(out["F"] - ref).max() / np.abs(ref).max()


def fine_reference_error(identifier: str, R: float, settle: float, f: float = 1.0, t_end: float = 3.0):
    """Max force difference of a 1 ms run against a 10 µs run of the same
    sinusoid at the 1 ms points after `settle` s, over the reference's peak."""
    runs = []
    for h in (1e-5, 1e-3):
        sim = Sim(identifier, {"R_load": R})
        runs.append(sine_run(sim, f, h, t_end=t_end))
        sim.free()
    (t_f, ref), (t, out) = runs
    F_ref = ref["F"][99::100]
    assert np.allclose(t, t_f[99::100])
    return np.abs(out["F"] - F_ref)[t > settle].max() / np.abs(F_ref).max()
