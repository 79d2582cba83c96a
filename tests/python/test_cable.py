"""CableEHSA (paper 004 §III, paper 003 §4) through fmpy: series closed
forms eqs. (24)–(29), paper 004 Table 2, the cable mode, Table 5 designs,
diode circuit, energy, friction, no-slip limit, step sizes."""
import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import curve_fit

from em_support import (A, CD_FOCUS, CD_TWIZY, MAXON_218010, SETTLE, assert_passive_with_consistent_energies,
                        assert_table5_design, energy_balance, fine_reference_error, fitted, generator_ck, half_slopes,
                        run_flags, sine_run, staircase_error, steady_damping)
from support import Sim, fit_cycle, sinusoid

ID = "CableEHSA"
K_C, C_C = 1.104e6, 100.0                        # paper 004 Table 1
ETA1 = 0.94666                                   # each stage; product 0.8031
ETA = ETA1 ** 4
TABLE1 = dict(R_pg=0.01, k_pt=2.0, k_mu=5.0, J_pt1=233e-7, J_pt2=8.23e-7, J_pg=81e-7, J_mu=100e-7, J_m=121e-7)


def m_star(R_pg=0.01, k_pt=2.0, k_mu=5.0, J_pt1=233e-7, J_pt2=8.23e-7, J_pg=81e-7, J_mu=100e-7, J_m=121e-7):
    """Core mass from the energy balance of each stage, eqs. (5), (12)–(14):
    the multiplier's J_mu turns at (k_mu − 1) times its input speed."""
    at_pt2 = J_pt2 + (J_mu * (k_mu - 1) ** 2 + k_mu ** 2 * J_m) / ETA1
    at_pg = J_pg + (J_pt1 + k_pt ** 2 * at_pt2 / ETA1) / ETA1
    return at_pg / (ETA1 * R_pg ** 2)


def m_star_printed(R_pg=0.01, k_pt=2.0, k_mu=5.0, J_pt1=233e-7, J_pt2=8.23e-7, J_pg=81e-7, J_mu=100e-7, J_m=121e-7):
    """Eq. (24) of paper 003 (= eq. (26) of paper 004) as printed."""
    inner = J_pt2 + J_mu - 2 * J_mu * k_mu + k_mu ** 2 * (J_mu + J_m) / ETA1
    return (J_pt1 + J_pg + k_pt ** 2 / ETA1 * inner) / (R_pg ** 2 * ETA1 ** 2)


def closed(R, f, R_pg=0.01, **gen):
    """c_eq and K = k_eq − ω² m_eq of the series connection, eqs. (25)–(29) as printed, with m* consistent."""
    w = 2 * math.pi * f
    m = m_star(R_pg=R_pg)
    c, k = generator_ck(10 / R_pg, ETA, R, f, **gen)
    D = (k + K_C - m * w * w) ** 2 + (c + C_C) ** 2 * w * w
    m_eq = ((m * C_C ** 2 - m * m * K_C) * w * w + 2 * m * k * K_C + m * K_C ** 2 - c * c * K_C - k * C_C ** 2) / D
    c_eq = ((c * c * C_C + c * C_C ** 2 - 2 * k * C_C * m) * w * w + m * m * C_C * w ** 4 + c * K_C ** 2 + C_C * k * k) / D
    k_eq = (k * k * K_C + k * K_C ** 2) / D
    return c_eq, k_eq - w * w * m_eq


def series(R, f):
    """c_eq and K of the core (m*, the generator's c and k) and the cable
    (k_c, c_c) in series: the impedance Z_core·Z_cable/(Z_core + Z_cable)."""
    w = 2 * math.pi * f
    c, k = generator_ck(1000.0, ETA, R, f)
    core, cable = k - w * w * m_star() + 1j * w * c, K_C + 1j * w * C_C
    Z = core * cable / (core + cable)
    return Z.imag / w, Z.real


def test_core_mass_outputs():
    """The FMU's calculated parameters are the closed forms of its Table 1
    defaults (measured: the same bits, η within one rounding)."""
    sim = Sim(ID)
    ms, printed, G, eta = sim.get("m_star", "m_star_printed", "G", "eta")
    sim.free()
    assert ms == pytest.approx(m_star(), rel=4.5e-16) and printed == pytest.approx(m_star_printed(), rel=4.5e-16)
    assert G == pytest.approx(TABLE1["k_mu"] * TABLE1["k_pt"] / TABLE1["R_pg"], rel=4.5e-16)
    assert eta == pytest.approx(ETA, rel=4.5e-16)


@pytest.mark.parametrize("R", [15.0, 100.0])
@pytest.mark.parametrize("f", [0.5, 1.0, 2.0, 4.0])
def test_fit_matches_series_closed_form(f, R):
    """The fitted c and K against eqs. (27)–(29) as printed and against the
    series connection derived here: the two oracles agree, and the FMU with
    both. Measured: c within 3.1e-7, K 2.5e-4 to 2.7e-4 below."""
    c, K = fitted(ID, {"R_load": R}, f)
    for c0, K0 in (closed(R, f), series(R, f)):
        assert c == pytest.approx(c0, rel=6.2e-7)
        assert K == pytest.approx(K0, rel=5.4e-4)


@pytest.mark.regression
@pytest.mark.parametrize("R, c_paper, tol", [(2.0, 2720.0, 1.2e-3), (10.0, 1405.0, 4.9e-3), (25.0, 738.0, 5.1e-3),
                                             (100.0, 220.0, 6.2e-3)])
def test_paper_004_table_2(R, c_paper, tol, fmi_version):
    """Regression pin, not a validation: the chain efficiency is calibrated
    to these four rows (two predict the others in test_heldout.py).
    Measured -0.058 %, +0.243 %, +0.254 %, -0.307 %."""
    c, _ = fitted(ID, {"R_load": R}, 0.5)
    assert c == pytest.approx(c_paper, rel=tol)


def test_deviation_damping_at_zero_load_exceeds_the_papers_3500_bound_by_1_2_percent():
    # Paper 004 §III: "a damping coefficient of less than 3500 N/(m/s) can be
    # achieved". The short circuit (R_load = 0) is the largest damping the
    # generator gives: G²·ke·kt/(η·R_i) = 3542 N·s/m with Table 1 data and the
    # η calibrated to Table 2, 1.2 % above the paper's bound (documented
    # deviation, validation report).
    c0 = 1e6 * 0.137 ** 2 / (ETA * 6.6)
    c = steady_damping(ID, {"R_load": 0.0}, 0.05)
    assert c == pytest.approx(c0, rel=8e-13)  # measured -3.9e-13
    assert 3500 < c < 3500 * 1.02
    # c falls as 1/(R_i + R): the bound holds from about 0.08 Ω of load up.
    assert steady_damping(ID, {"R_load": 0.1}, 0.05) < 3500


def core_eigenvalue(R):
    """The oscillatory eigenvalue of core + cable with the piston held: states x1, v1, i."""
    m, g = m_star(), MAXON_218010
    M = np.array([[0, 1, 0],
                  [-K_C / m, -C_C / m, -1000.0 * g["kt"] / (ETA * m)],
                  [0, g["ke"] * 1000.0 / g["L"], -(R + g["R_i"]) / g["L"]]])
    lam = np.linalg.eigvals(M)
    return lam[np.argmax(lam.imag)]


@pytest.mark.parametrize("R", [100.0, 2.0])
def test_cable_mode_rings_at_34_hz(R):
    """After the drive stops, F rings at the oscillatory eigenvalue of core
    and cable with the piston held: 34.5 Hz with a damping ratio 0.031 at
    100 Ω, 33.6 Hz and 0.28 at 2 Ω."""
    h = 1e-4
    sim = Sim(ID, {"R_load": R})
    t, out = sim.run(lambda t: 0.05 if t < 0.3 else 0.0, 0.45, h, outputs=("F",))
    sim.free()
    sel = t > 0.3 + 0.003
    tt = t[sel] - t[sel][0]
    ring = lambda t, a, s, w, p: a * np.exp(-s * t) * np.cos(w * t + p)
    (a, s, w, p), _ = curve_fit(ring, tt, out["F"][sel], p0=[out["F"][sel][0], 50.0, 217.0, 0.0])
    lam = core_eigenvalue(R)
    print(f"{R} Ohm: {w / (2 * math.pi):.3f} Hz ({w / lam.imag - 1:+.1e}), damping ratio {s / math.hypot(s, w):.4f} "
          f"(decay {s / -lam.real - 1:+.1e})")
    assert w == pytest.approx(lam.imag, rel=5.9e-6)  # measured at most 2.9e-6 (2 Ω)
    assert s == pytest.approx(-lam.real, rel=8.2e-5)  # measured at most -4.1e-5 (2 Ω)


@pytest.mark.parametrize("design", [CD_FOCUS, CD_TWIZY], ids=["Focus", "Twizy"])
def test_table5_designs_compression_and_extension(design):
    gen = {k: design[k] for k in ("ke", "kt", "R_i", "L")}
    damping = [closed(design[load], 0.0, design["R_pg"], **gen)[0] for load in ("R_load", "R_load_compression")]
    assert_table5_design(ID, design, *damping)


def test_diode_gives_two_slopes():
    c_ext, c_comp = half_slopes(ID, {"R_load": 40.0, "R_load_compression": 2.0})
    assert c_ext == pytest.approx(closed(40.0, 0.5)[0], rel=1.3e-5)  # measured +6.3e-6
    assert c_comp == pytest.approx(closed(2.0, 0.5)[0], rel=3.2e-6)  # measured -1.6e-6
    assert c_comp > 4 * c_ext


@pytest.mark.parametrize("friction", [False, True])
def test_passivity_and_energy_integrals(friction):
    # Measured at most 6.0e-5 (E_mech, friction off).
    assert_passive_with_consistent_energies(ID, {"R_load": 25.0, "R_load_compression": 20.0, "friction_on": friction},
                                            1.2e-4)


def test_efficiency_eq_37_at_25_and_20_ohm():
    # Paper 004 §VI: "with 25 Ω for extension and 20 Ω for compression ... around 60 %".
    # Bounds from the parameters: the transmission passes η of the power, the
    # winding R/(R + R_i), and each half cycle works into one load, so the
    # whole-cycle efficiency lies between η·20/26.6 = 0.604 and
    # η·25/31.6 = 0.635 (the core inertia returns what it takes; the cable
    # damper loses a little more). The assertion's floor is the paper's
    # 0.60 itself, just under the derived 0.604; the model gives 0.619.
    *_, p_elec, p_mech = energy_balance(ID, {"R_load": 25.0, "R_load_compression": 20.0})
    lower, upper = (ETA * r / (r + MAXON_218010["R_i"]) for r in (20.0, 25.0))
    print(f"efficiency {p_elec / p_mech:.4f} (bounds {lower:.4f}-{upper:.4f})")
    assert 0.60 <= p_elec / p_mech <= upper


def test_unreachable_bench_peak_power_follows_from_c_eq_not_the_papers():
    """Paper 004 Fig. 13: peak powers 1.4 W / 0.5 W at 15 / 109 Ω, 15 mm,
    1 Hz. With ke = kt the load takes R·i² = η·R/(R + R_i)·c·v₁² of the
    generator's damping c, so the peak follows from c_eq and the peak speed.
    The model's peak does; the paper's figures would need a c_eq far below
    the model's (a fraction of its 738 N·s/m at 25 Ω for both loads), and
    their ratio 2.8 is not the generator law's: the model's ratio is
    (R/(R + R_i)²)₁₅/(R/(R + R_i)²)₁₀₉ = 3.94 with c_eq ∝ 1/(R + R_i), at
    any speed (validation report)."""
    amp, f, h = 0.015, 1.0, 1e-4
    v_peak = amp * 2 * math.pi * f
    peaks = {}
    for R, paper in ((15.0, 1.4), (109.0, 0.5)):
        sim = Sim(ID, {"R_load": R})
        t, out = sine_run(sim, f, h, outputs=("F", "P_elec"), amplitude=amp)
        sim.free()
        c, _, _ = fit_cycle(t, out["F"], amp, f, cycles_to_skip=math.ceil(SETTLE * f))
        share = ETA * R / (R + MAXON_218010["R_i"])
        peaks[R] = out["P_elec"][t > SETTLE].max()
        print(f"{R} Ohm: peak {peaks[R]:.3f} W, from c_eq {c:.1f}: {share * c * v_peak ** 2:.3f} W "
              f"({peaks[R] / (share * c * v_peak ** 2) - 1:+.1e}); the paper's {paper} W needs c_eq "
              f"{paper / (share * v_peak ** 2):.0f} N·s/m")
        assert peaks[R] == pytest.approx(share * c * v_peak ** 2, rel=8e-6)  # measured -4.0e-6 / -2.7e-6
        assert paper / (share * v_peak ** 2) < 0.4 * c
    law = lambda r: r / (r + MAXON_218010["R_i"]) ** 2  # noqa: E731
    ratio = peaks[15.0] / peaks[109.0]
    print(f"peak ratio 15/109 Ohm: model {ratio:.4f}, generator law {law(15.0) / law(109.0):.4f} "
          f"({ratio / (law(15.0) / law(109.0)) - 1:+.1e}), paper {1.4 / 0.5}")
    assert ratio == pytest.approx(law(15.0) / law(109.0), rel=1e-4)  # measured -4.9e-5: c_eq at 1 Hz
    assert ratio > 1.3 * 1.4 / 0.5


def test_friction_switch_adds_eq_33_skate_and_pulley_friction():
    start = {"R_load": 30.0, "F_c": 5.0, "T_c": 0.02}
    off = steady_damping(ID, start, 0.05) * 0.05
    on = steady_damping(ID, {**start, "friction_on": True}, 0.05) * 0.05
    # Well above breakaway: F_c on the skate plus T_c on the pulley shaft
    # through η_pg·R_pg (measured +1.75e-5: the smooth sign at 0.05 m/s).
    assert on - off == pytest.approx(5.0 + 0.02 / (ETA1 * 0.01), rel=3.5e-5)


def test_no_slip_limit_flags_and_is_told_once():
    sim = Sim(ID, {"T_p": 50.0})
    m_max = sim.get("M_max")[0]
    sim.free()
    tau_c = math.exp(0.15 * 6 * math.pi)
    assert m_max == pytest.approx(2 * 50.0 * 0.01 * (tau_c - 1) / (tau_c + 1), rel=1e-12)
    flags, messages = run_flags(ID, {"T_p": 50.0, "R_load": 2.0}, sinusoid(A, 2.0)[0], 1.0, 1e-3, ("cable_slip",))
    assert flags.any() and not flags.all()
    slip = [m for m in messages if "slip" in m[2]]
    assert len(slip) == 1 and slip[0][:2] == (0, "logEvents"), messages  # fmi2OK: information


def test_no_slip_or_limit_alarm_with_defaults_on_the_bench():
    # (At 1-2 Hz the 2 Ω load draws 1.4-2 A, above the rated 1.38 A: that alarm is real.)
    flags, messages = run_flags(ID, {"R_load": 2.0}, sinusoid(A, 0.5)[0], 1.0, 1e-3,
                                ("cable_slip", "over_speed", "over_current"))
    assert not flags.any() and not messages


def test_speed_limit_flags_and_is_told_once():
    fast = lambda t: 1.4 if (t % 0.1) < 0.05 else 0.0  # 1.4 m/s · 1000 rad/m = 13 400 rpm
    flags, messages = run_flags(ID, {"R_load": 1000.0}, fast, 0.3, 1e-3, ("over_speed", "over_current"))
    assert flags[:, 0].any() and not flags[:, 0].all()
    assert len([m for m in messages if "speed" in m[2]]) == 1, messages


def exact_staircase(v_held, h, R, gen={**MAXON_218010, "ke": 0.137}):  # ke as the FMU default
    """Exact solution of the linear model for the held inputs: the matrix
    exponential over each step of z = [x, x1, v1, i, v] (v constant)."""
    m, G = m_star(), 1000.0
    M = np.zeros((5, 5))
    M[0, 4] = 1.0
    M[1, 2] = 1.0
    M[2] = [K_C / m, -K_C / m, -C_C / m, -G * gen["kt"] / (ETA * m), C_C / m]
    M[3, 2], M[3, 3] = gen["ke"] * G / gen["L"], -(R + gen["R_i"]) / gen["L"]
    step = expm(M * h)
    z, F = np.zeros(5), []
    for v in v_held:
        z[4] = v
        z = step @ z
        F.append(K_C * (z[0] - z[1]) + C_C * (v - z[2]))
    return np.array(F)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 1e-2, 2e-2])
def test_stable_and_exact_at_communication_steps(h):
    # The exact linear step: measured at most 4.9e-13 of the peak (20 ms).
    assert staircase_error(ID, 15.0, h, exact_staircase) < 1e-12


def test_one_ms_within_half_percent_of_fine_reference():
    # Skip 1.0 s: the start transient rings the cable mode differently at
    # each step size. Measured 1.7e-4 of the peak: the 1 ms hold.
    assert fine_reference_error(ID, 15.0, settle=1.0) < 3.4e-4
