"""BallScrewEHSA (paper 003 §3) through fmpy: closed forms eqs. (5)–(7),
Table 5 designs, diode circuit, energy, friction, limits, step sizes.

F leaves out the rigid inertia m_eq (eq. 5), which the vehicle carries in
its mass matrix: the paper's force is F + m_eq·a."""
import math

import numpy as np
import pytest

from em_support import (A, BS_FOCUS, BS_TWIZY, MAXON_218010, assert_passive_with_consistent_energies, assert_table5_design,
                        fine_reference_error, fitted, generator_ck, half_slopes, lead, run_flags, staircase_error,
                        steady_damping)
from support import Sim, sinusoid

ID = "BallScrewEHSA"
ETA = 0.9
J = 1.21e-5 + 1.8e-5  # J_m + J_s [kg·m²], paper 003 Table 2


def m_eq(tau=lead(5.0)):
    """Eq. (5): m_eq = G²·(J_m + J_s)/η_bs, G = 1/τ."""
    return J / (tau * tau * ETA)


def closed(R, f, tau=lead(5.0), **gen):
    """c_eq (eq. 6), k_eq (eq. 7) and the paper's K = k_eq − ω²·m_eq (eq. 5)."""
    c, k = generator_ck(1 / tau, ETA, R, f, **gen)
    return c, k, k - (2 * math.pi * f) ** 2 * m_eq(tau)


def test_check_values_of_eqs_5_and_6(fmi_version):
    # Eqs. (5)–(6) with paper 003 Tables 1–2 (η_bs = 0.9 assumed), evaluated
    # by hand: m_eq = 52.81 kg; c_eq = 1524.6 N·s/m at 15 Ω, 284.88 at 109 Ω.
    # Measured: 52.8133 kg, +2.0e-5 and -3.3e-6: the hand values' rounding.
    sim = Sim(ID, {"R_load": 15.0})
    assert sim.get("m_eq")[0] == pytest.approx(52.81, abs=0.0067)
    sim.free()
    assert steady_damping(ID, {"R_load": 15.0}, 0.05) == pytest.approx(1524.6, rel=4e-5)
    assert steady_damping(ID, {"R_load": 109.0}, 0.05) == pytest.approx(284.88, rel=6.6e-6)


@pytest.mark.parametrize("R", [15.0, 109.0])
@pytest.mark.parametrize("f", [0.5, 1.0, 2.0, 4.0])
def test_fit_matches_eqs_5_to_7(f, R):
    c0, k0, K0 = closed(R, f)
    inertial = (2 * math.pi * f) ** 2 * m_eq()
    # F alone: eqs. (6)–(7) and no mass. Measured: c within 4.7e-8, K within
    # 1.1e-3 of the inertial term (0.5 Hz, 15 Ω).
    c, K = fitted(ID, {"R_load": R}, f, h=1e-4 / f)
    assert c == pytest.approx(c0, rel=9.4e-8)
    assert abs(K - k0) < 2.2e-3 * inertial, f"F holds a mass of {(k0 - K) / (2 * math.pi * f) ** 2:.3f} kg"
    # F plus the FMU's m_eq times the sinusoid's acceleration: the paper's force, eqs. (5)–(7).
    sim = Sim(ID, {"R_load": R})
    fmu_m_eq = sim.get("m_eq")[0]
    sim.free()
    c, K = fitted(ID, {"R_load": R}, f, h=1e-4 / f, inertia=fmu_m_eq)
    assert c == pytest.approx(c0, rel=9.4e-8)
    assert K == pytest.approx(K0, rel=2.2e-3)


@pytest.mark.parametrize("design", [BS_FOCUS, BS_TWIZY], ids=["Focus", "Twizy"])
def test_table5_designs_compression_and_extension(design):
    gen = {k: design[k] for k in ("ke", "kt", "R_i", "L")}
    c_ext = closed(design["R_load"], 0.0, design["tau"], **gen)[0]
    c_comp = closed(design["R_load_compression"], 0.0, design["tau"], **gen)[0]
    fmu_ext, fmu_comp = assert_table5_design(ID, design, c_ext, c_comp)
    # As printed, the FMU's extension damping is only 2.5–17.5 N·s/m
    # (ball_screw.html): the opposite asymmetry of the cable designs.
    assert 2.0 < fmu_ext < 18.0 and fmu_comp > 2000.0


def test_diode_gives_two_slopes():
    c_ext, c_comp = half_slopes(ID, {"R_load": 47.0, "R_load_compression": 15.0})
    assert c_ext == pytest.approx(closed(47.0, 0.5)[0], rel=1.4e-8)  # measured -7.0e-9
    assert c_comp == pytest.approx(closed(15.0, 0.5)[0], rel=9.5e-9)  # measured -4.7e-9
    assert c_comp > 2.0 * c_ext  # (R_i + 47)/(R_i + 15) = 2.48


@pytest.mark.parametrize("friction", [False, True])
def test_passivity_and_energy_integrals(friction):
    # Measured at most 1.63e-4 (E_elec).
    assert_passive_with_consistent_energies(ID, {"R_load": 30.0, "R_load_compression": 10.0, "friction_on": friction},
                                            3.3e-4)


def test_friction_switch_adds_eq_33_nut_and_shaft_friction():
    start = {"R_load": 30.0, "F_c": 5.0, "T_c": 2e-3}
    off = steady_damping(ID, start, 0.05) * 0.05
    on = steady_damping(ID, {**start, "friction_on": True}, 0.05) * 0.05
    # Well above breakaway: F_c plus the shaft's T_c reflected through G/η_bs
    # (measured +1.2e-5: the smooth sign at 0.05 m/s).
    assert on - off == pytest.approx(5.0 + 2e-3 / (lead(5.0) * ETA), rel=2.4e-5)
    # Compression mirrors it (measured: the same bits).
    off_n = steady_damping(ID, start, -0.05) * -0.05
    on_n = steady_damping(ID, {**start, "friction_on": True}, -0.05) * -0.05
    assert on_n - off_n == -(on - off)


def test_speed_and_current_limits_flag_and_are_told_once():
    fast = lambda t: 1.1 if (t % 0.02) < 0.01 else 0.01  # 1.1 m/s · 1257 rad/m = 13 200 rpm
    flags, messages = run_flags(ID, {"R_load": 30.0}, fast, 0.1, 1e-3, ("over_speed", "over_current"))
    assert flags[:, 0].any() and not flags[:, 0].all()
    assert flags[:, 1].any() and not flags[:, 1].all()
    speed = [m for m in messages if "speed" in m[2]]
    current = [m for m in messages if "current" in m[2]]
    assert len(speed) == 1 and len(current) == 1, messages
    assert speed[0][:2] == current[0][:2] == (0, "logEvents")  # fmi2OK: information, not a warning


def test_no_alarm_at_road_speeds():
    flags, messages = run_flags(ID, {"R_load": 30.0}, sinusoid(A, 2.0)[0], 1.0, 1e-3, ("over_speed", "over_current"))
    assert not flags.any() and not messages


def exact_staircase(v_held, h, R, tau=lead(5.0), gen={**MAXON_218010, "ke": 0.137}):  # ke as the FMU default
    """Exact solution for the held inputs: i relaxes exponentially over each
    step; F = (G/η)·kt·i (the inertia is the vehicle's)."""
    G, rt = 1 / tau, R + gen["R_i"]
    decay = math.exp(-h * rt / gen["L"])
    i, F = 0.0, []
    for v in v_held:
        i_ss = gen["ke"] * G * v / rt
        i = i_ss + (i - i_ss) * decay
        F.append(G / ETA * gen["kt"] * i)
    return np.array(F)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 1e-2, 2e-2])
def test_stable_and_exact_at_communication_steps(h):
    # The shared rigid drive solves the loop exactly: measured at most 3.6e-15.
    assert staircase_error(ID, 15.0, h, exact_staircase) < 7.2e-15


@pytest.mark.parametrize("h", [1e-4, 2e-2])
def test_stable_with_the_fast_focus_generator(h):
    # Maxon 136210 on 0.6 Ω: L/(R + R_i) = 75 µs, 270 times shorter than a 20 ms step.
    gen = {k: BS_FOCUS[k] for k in ("ke", "kt", "R_i", "L")}
    start = {**gen, "tau": BS_FOCUS["tau"]}
    exact = lambda v, h, R: exact_staircase(v, h, R, tau=BS_FOCUS["tau"], gen=gen)
    assert staircase_error(ID, 0.6, h, exact, start=start) < 7.2e-15  # measured 3.6e-15


def test_one_ms_within_half_percent_of_fine_reference():
    # From the first step: F holds no acceleration estimate to start up.
    # Measured 0.26 %: the 1 ms hold of the velocity.
    assert fine_reference_error(ID, 15.0, settle=0.0) < 0.005
