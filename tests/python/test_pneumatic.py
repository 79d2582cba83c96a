"""PneumaticEHSA (paper 002) through fmpy: geometry, operating point,
force, charging from empty, energy balance, step-size robustness, passivity.

Validation tests compare with an independent figure (a paper figure, the
motor law, mass conservation, A·p); tests marked `regression` pin the
model's own numbers or the figures its motor is calibrated to (the motor
alone at 4.2 barg; its two parameters and nominal load are fitted to those
three figures, so none is left to predict)."""

import numpy as np
import pytest

from support import cached, Sim, sinusoid

ID = "PneumaticEHSA"
P_ATM = 101_325.0
BARG = 1e5
RPM = 60 / (2 * np.pi)
RHO_A = P_ATM / (287.05 * 293.15)
R_NOMINAL = 15.135  # nominal load: 1000 rpm at 4.2 barg (PneumaticEHSA documentation)
AMP = 0.049  # sinusoid amplitude [m]: almost the full 100 mm stroke
A1 = np.pi / 4 * 0.063**2
A2 = np.pi / 4 * (0.063**2 - 0.020**2)
# Delivering force against P·A (paper 002 §IV): measured +2.08 % (cap end)
# and +2.59 % (rod end) at 4.2 ± 0.1 barg, the delivery valves' drop.
FORCE_TOL = 0.04
# Mean receiver pressure at 1, 5 and 20 ms against the 0.1 ms run: measured
# -0.0027 / -0.0161 / -0.0185 %.
STEP_TOL = 3.5e-4
OUTS = ("F", "x", "p_1", "p_2", "p_receiver", "p_motor", "omega_motor", "P_shaft", "P_elec", "m_delivered",
        "Q_free", "mdot_delivered", "E_mech", "E_elec", "E_stored", "E_loss")


def start(charged=True, **reals):
    """A started instance; start_charged is a Boolean parameter."""
    sim = Sim(ID, initialize=False)
    sim.slave.setBoolean([sim.vr["start_charged"]], [charged])
    sim.set(**{"R_load": R_NOMINAL, **reals})
    sim.slave.setupExperiment(startTime=0.0)
    sim.slave.enterInitializationMode()
    sim.slave.exitInitializationMode()
    return sim


def stroke(mean_speed, t_end, h=1e-3, charged=True, **reals):
    """Sinusoid of amplitude AMP with mean |v| = 4·AMP·f = mean_speed."""
    sim = start(charged, **reals)
    f = mean_speed / (4 * AMP)
    e0 = sim.get("E_stored")[0]
    v = sinusoid(AMP, f)[0]
    # Velocity at mid step: the held input then gives the exact x at step ends.
    t, out = sim.run(lambda time: v(time + h / 2), t_end, h, outputs=OUTS)
    sim.free()
    return f, e0, t, out, sim


@cached
def cached_stroke(mean_speed, t_end, h=1e-3):
    """`stroke` from a charged receiver, run once per argument set."""
    return stroke(mean_speed, t_end, h)


@cached
def params():
    """Default parameters of the FMU the motor law and the geometry need."""
    sim = Sim(ID)
    names = ("D", "d", "p_a", "T_a", "D_m", "eta_m", "eta_v", "ke", "kt", "R_i", "p_set")
    values = dict(zip(names, sim.get(*names)))
    sim.free()
    return values


def motor_law(dp, r_load=R_NOMINAL):
    """Steady vane motor on the generator (paper 002 §VIII motor, PneumaticEHSA
    documentation): torque T = η_m·D_m·Δp balances kt·i with i = ke·ω/(R_i + R),
    so ω = T·(R_i + R)/(ke·kt); shaft power T·ω; free air drawn
    (p_in/p_a)·D_m·ω/η_v (isothermal inlet air). Returns (rpm, W, m³/s)."""
    p = params()
    torque = p["eta_m"] * p["D_m"] * dp
    omega = torque * (p["R_i"] + r_load) / (p["ke"] * p["kt"])
    return omega * RPM, torque * omega, (p["p_a"] + dp) / p["p_a"] * p["D_m"] * omega / p["eta_v"]


def last_cycles(t, f, n):
    return t > t[-1] - n / f - 1e-9


def steady_means(f, t, out, n=5):
    sel = last_cycles(t, f, n)
    ts = t[sel]
    dm = out["m_delivered"][sel][-1] - out["m_delivered"][sel][0]
    return dict(
        p_r=(out["p_receiver"][sel].mean() - P_ATM) / BARG,
        rpm=out["omega_motor"][sel].mean() * RPM,
        p_shaft=out["P_shaft"][sel].mean(),
        p_elec=out["P_elec"][sel].mean(),
        q_free=dm / (ts[-1] - ts[0]) / RHO_A,
    )


@pytest.fixture(scope="module")
def paper_reading():
    """Mean |v| = 0.4 m/s (paper 002 conclusion), charged, nominal R_load."""
    return cached_stroke(0.40, 20.0)


@pytest.fixture(scope="module")
def operating_point():
    """Mean |v| = 0.45 m/s: where this model reaches the paper's figures."""
    return cached_stroke(0.45, 20.0)


def test_swept_flow_at_0_4_m_s_is_paper_1_25_l_s(fmi_version):
    sim = start()
    sim.step(1e-3, v=-0.4)  # compression: the full bore sweeps, paper 002 §III
    q_full, = sim.get("Q_swept")
    sim.step(1e-3, v=0.4)  # extension: the rod-end annulus sweeps
    q_rod, = sim.get("Q_swept")
    sim.free()
    assert q_full == pytest.approx(1.25e-3, rel=5e-3)  # measured -0.25 % (the paper rounds A1·v = 1.247 l/s)
    assert q_rod == A2 * 0.4  # measured: the same bits


@pytest.mark.regression
def test_operating_point_reached_at_mean_speed_0_45(operating_point):
    """Regression pin, not a validation: the paper's operating point where
    this model reaches it, at a mean |v| of 0.45 m/s chosen for that
    (measured -0.77 %, -1.81 %, -3.58 %, -3.20 %)."""
    f, _, t, out, _ = operating_point
    m = steady_means(f, t, out)
    assert m["p_r"] == pytest.approx(4.2, rel=1.6e-2)
    assert m["rpm"] == pytest.approx(1000, rel=3.7e-2)
    assert m["p_shaft"] == pytest.approx(40, rel=7.2e-2)
    assert m["q_free"] == pytest.approx(1.25e-3, rel=6.4e-2)


@pytest.mark.regression
def test_motor_alone_fed_4_2_barg_gives_1000_rpm_40_w_1_25_l_s():
    """Regression pin, not a validation: D_m, η_m and the nominal load are
    calibrated to these three figures.

    Paper 002 §VIII: the GAST motor at 4.2 barg turns at 1000 rpm, gives
    40 W and uses 1.25 l/s of free air. The motor alone: the piston held
    (v = 0, no delivery), a 100 l receiver charged to the set point so that
    its pressure hardly falls, and a regulator band of 1 Pa so that the motor
    is fed 4.2 barg. The draw is read from mass conservation in the
    isothermal receiver (n_r = 1): Q_free = −(V_r/p_a)·dp_r/dt."""
    v_r, h = 0.1, 1e-3
    sim = start(V_r=v_r, dp_reg=1.0)
    t, out = sim.run(lambda time: 0.0, 0.3, h, outputs=("p_receiver", "p_motor", "omega_motor", "P_shaft",
                                                          "mdot_delivered"))
    sim.free()
    settled = t >= 0.1 - 1e-9  # the rotor settles in J·(R_i + R)/(ke·kt) = 14 ms
    p_in = out["p_motor"][settled]
    assert np.all(np.abs(p_in - P_ATM - 4.2 * BARG) < 1e-3 * 4.2 * BARG)  # fed 4.2 barg (receiver falls 0.03 %)
    assert np.abs(out["mdot_delivered"]).max() < 1e-12  # no delivery: the receiver only feeds the motor
    rpm = out["omega_motor"][settled][-1] * RPM
    shaft = out["P_shaft"][settled][-1]
    ts, pr = t[settled], out["p_receiver"][settled]
    q_free = -v_r / P_ATM * (pr[-1] - pr[0]) / (ts[-1] - ts[0])
    print(f"motor alone at 4.2 barg: {rpm:.1f} rpm, {shaft:.2f} W, {1e3 * q_free:.4f} l/s")
    assert rpm == pytest.approx(1000, rel=0.01)
    assert shaft == pytest.approx(40, rel=0.01)
    assert q_free == pytest.approx(1.25e-3, rel=0.01)


def test_paper_reading_0_4_mean_falls_short_by_mass_conservation(paper_reading):
    """At mean |v| 0.4 m/s a 20 mm rod limits the swept free air to
    ρ_a·(A1+A2)/2·0.4 = 1.18 l/s, less than the 1.25 l/s the motor law
    draws at 4.2 barg; the draw rises with the inlet pressure, so the
    receiver must settle below 4.2 barg (documented deviation). The steady
    state is checked against the motor law and mass conservation; the
    model's own figures there are pinned in test_regression_*."""
    f, _, t, out, _ = paper_reading
    m = steady_means(f, t, out)
    bound = (A1 + A2) / 2 * 0.4
    assert m["q_free"] < bound < motor_law(4.2 * BARG)[2]
    assert m["p_r"] < 4.2
    sel = last_cycles(t, f, 5)
    dp_in = out["p_motor"][sel].mean() - P_ATM
    rpm, shaft, q_motor = motor_law(dp_in)
    print(f"0.40 m/s against the motor law: rpm {m['rpm'] / rpm - 1:+.2e}, shaft {m['p_shaft'] / shaft - 1:+.2e}, "
          f"delivered free air against the draw {m['q_free'] / q_motor - 1:+.2e}")
    # The rotor filters the 4 Hz pressure ripple: the means obey the (linear)
    # torque law. Measured: rpm +1.3e-6, shaft power +1.8e-4 (the ripple).
    assert m["rpm"] == pytest.approx(rpm, rel=2.7e-6)
    assert m["p_shaft"] == pytest.approx(shaft, rel=3.6e-4)
    # Receiver in periodic steady state: what is delivered, the motor draws
    # (measured +1.3e-4).
    assert m["q_free"] == pytest.approx(q_motor, rel=2.5e-4)


@pytest.mark.regression
def test_regression_pneumatic_figures_at_mean_speed_0_40(paper_reading):
    """Regression pin, not a validation: the model's own steady figures at
    mean |v| 0.4 m/s (validation report, PneumaticEHSA table) and its
    equivalent damping there, F·v mean over v² mean (measured within 6e-5
    of the values written; the shaft power and the damping within 1.4e-6
    and 9.4e-8)."""
    f, _, t, out, _ = paper_reading
    m = steady_means(f, t, out)
    assert m["p_r"] == pytest.approx(3.887, rel=1.2e-4)
    assert m["rpm"] == pytest.approx(923.4, rel=4e-5)
    # 34.11 until a call's sub-steps were of one size (+1.7e-7 then).
    assert m["p_shaft"] == pytest.approx(34.112, rel=2.8e-6)
    assert m["q_free"] == pytest.approx(1.0831e-3, rel=2e-5)
    sel = last_cycles(t, f, 5)
    v = sinusoid(AMP, f)[0](t[sel] - 1e-3 / 2)  # the velocity held over each step
    # 1090.74 until the integrator renewed its Jacobian by the sub-step's
    # growth (+5.4e-5: the integration error at 1 ms, 3.0e-5 rel. RMS of F
    # before against reference mode, 7.8e-6 after), 1090.798 until a call's
    # sub-steps were of one size (-2.1e-6; 5.8e-6 now; docs/speed.md).
    assert np.mean(out["F"][sel] * v) / np.mean(v * v) == pytest.approx(1090.796, rel=1.9e-7)


def test_force_when_a_chamber_delivers_at_4_2_barg(operating_point):
    f, _, t, out, _ = operating_point
    sel = last_cycles(t, f, 5)
    p1, p2, pr, F = (out[k][sel] for k in ("p_1", "p_2", "p_receiver", "F"))
    near = lambda p: np.abs(p - P_ATM - 4.2 * BARG) < 0.1 * BARG
    cap = near(p1) & (p1 > pr)  # cap end delivering: compression, F < 0
    rod = near(p2) & (p2 > pr)  # rod end delivering: extension, F > 0
    assert cap.sum() > 10 and rod.sum() > 10
    # Paper 002 §IV: F = P·A, 1309 N on the full bore at 4.2 barg (and A2·P on the annulus).
    cap_dev, rod_dev = np.median(-F[cap]) / (A1 * 4.2 * BARG) - 1, np.median(F[rod]) / (A2 * 4.2 * BARG) - 1
    print(f"delivering force vs P·A: cap {100 * cap_dev:+.2f} %, rod {100 * rod_dev:+.2f} %")
    # The chamber stands above the receiver by the delivery valve's drop: F exceeds P·A.
    assert 0 < cap_dev < FORCE_TOL and 0 < rod_dev < FORCE_TOL


def test_unreachable_damping_3273_assumes_full_pressure_over_the_whole_stroke(paper_reading):
    """Paper 002 §IV's quasi-static c = 3273 N·s/m and 523.6 W are F = P·A
    at the full 4.2 barg on the full bore over the whole stroke at 0.4 m/s.
    In the model a chamber must first be compressed from ambient to the
    receiver pressure and then re-expands its dead volume: it delivers over
    part of the stroke only, so it absorbs less than its own receiver
    pressure times the mean area and speed, and the paper's figure cannot
    be reached (documented; validation report)."""
    f, _, t, out, _ = paper_reading
    sel = last_cycles(t, f, 5)
    v = sinusoid(AMP, f)[0](t[sel] - 1e-3 / 2)  # the velocity held over each step
    F, p1, p2, pr = (out[k][sel] for k in ("F", "p_1", "p_2", "p_receiver"))
    delivering = ((p1 > pr) | (p2 > pr)).mean()
    absorbed = np.mean(F * v)
    c = absorbed / np.mean(v * v)
    full = (A1 + A2) / 2 * (pr.mean() - P_ATM) * np.mean(np.abs(v))
    print(f"0.40 m/s: delivering {100 * delivering:.1f} % of the time, absorbed {absorbed:.1f} W "
          f"(full-pressure bound at the model's receiver {full:.1f} W), c = {c:.0f} N·s/m")
    # Measured: delivering 34 % of the time, 215 W against 460 W at full
    # pressure; the model's c (pinned by the regression test above) a third of 3273.
    assert delivering < 0.5
    assert absorbed < 0.6 * full
    assert c < 0.4 * A1 * 4.2 * BARG / 0.4


def test_empty_start_charges_monotonically_to_the_regulated_level():
    f, _, t, out, _ = stroke(0.45, 20.0, charged=False)
    n = int(round(1 / f / 1e-3))
    means = np.array([out["p_receiver"][k:k + n].mean() for k in range(0, len(t) - n + 1, n)])
    assert (means[0] - P_ATM) / BARG < 1.0
    assert np.all(np.diff(means) > 0)
    assert (means[-1] - P_ATM) / BARG == pytest.approx(4.2, rel=1.6e-2)  # measured -0.81 % (still charging)


@pytest.mark.parametrize("charged", [True, False])
def test_energy_balance(charged):
    # Seal friction and a parallel damper on, so every loss path is used.
    f, e0, t, out, _ = stroke(0.45, 5.0, charged=charged, F_c=20.0, c_p=200.0)
    e_mech = out["E_mech"][-1]
    closure = out["E_elec"][-1] + (out["E_stored"][-1] - e0) + out["E_loss"][-1]
    assert e_mech > 500
    assert closure == pytest.approx(e_mech, rel=5.8e-6)  # measured -2.9e-6 (charged), -2.0e-6 (from empty)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 5e-3, 2e-2])
def test_stable_at_communication_steps(h):
    """Valve openings and reversals at every step size: finite, positive
    pressures, no chattering (force variation per cycle as at 1 ms), the
    mean receiver pressure of the finest step (0.1 ms) and the energy balance."""
    t_end = 2.0
    f, e0, t, out, sim = cached_stroke(0.45, t_end, h)
    for name, series in out.items():
        assert np.all(np.isfinite(series)), name
    assert min(out["p_1"].min(), out["p_2"].min()) > 0.3 * P_ATM
    assert not any(status >= 2 for status, _, _ in sim.messages), sim.messages
    sel = last_cycles(t, f, 2)
    # Per cycle F rises once and falls once: over the two cycles its total
    # variation is at most twice its range (measured 1.978 to 1.9993 times);
    # any chattering would add to it.
    variation = np.abs(np.diff(out["F"][sel])).sum() / 2
    span = out["F"][sel].max() - out["F"][sel].min()
    assert variation <= 2.0 * span
    f_ref, _, t_ref, ref, _ = cached_stroke(0.45, t_end, 1e-4)
    p_mean = out["p_receiver"][sel].mean() - P_ATM
    p_ref = ref["p_receiver"][last_cycles(t_ref, f_ref, 2)].mean() - P_ATM
    print(f"h = {h}: mean receiver pressure {p_mean / BARG:.5f} barg, {100 * (p_mean / p_ref - 1):+.4f} % of the 0.1 ms run")
    assert p_mean == pytest.approx(p_ref, rel=STEP_TOL)
    closure = out["E_elec"][-1] + out["E_stored"][-1] - e0 + out["E_loss"][-1]
    assert closure == pytest.approx(out["E_mech"][-1], rel=1.2e-5)  # measured at most 5.9e-6 (0.1 ms)


def test_passive_under_random_motion():
    rng = np.random.default_rng(5)
    freqs, amps, phases = rng.uniform(0.5, 8, 6), rng.uniform(2e-3, 8e-3, 6), rng.uniform(0, 2 * np.pi, 6)
    v = lambda t: float(np.sum(amps * 2 * np.pi * freqs * np.cos(2 * np.pi * freqs * t + phases)))
    sim = start(charged=False)
    t, out = sim.run(v, 5.0, 1e-3, outputs=OUTS)
    sim.free()
    assert np.abs(out["x"]).max() < 0.05
    assert np.all(np.diff(out["E_loss"]) > -1e-9)
    assert out["E_mech"][-1] > out["E_elec"][-1] > 0
    assert np.all(out["E_mech"] > -1e-9)


def test_end_stop_is_logged_once_and_the_run_goes_on():
    sim = start()
    t, out = sim.run(sinusoid(0.08, 1.0)[0], 2.0, 1e-3, outputs=OUTS)
    stops = [m for _, _, m in sim.messages if "end stop" in m]
    sim.free()
    assert len(stops) == 1
    for series in out.values():
        assert np.all(np.isfinite(series))
    assert out["p_1"].min() > 0 and out["p_2"].min() > 0


def test_bad_parameters_and_inputs_are_refused_not_fatal():
    sim = Sim(ID, initialize=False)
    sim.set(d=0.07)  # rod wider than the bore
    sim.slave.setupExperiment(startTime=0.0)
    sim.slave.enterInitializationMode()
    with pytest.raises(Exception):
        sim.slave.exitInitializationMode()
    assert any("rod" in m for _, _, m in sim.messages)
    sim = start()
    sim.step(1e-3, v=49.0)  # violent but legal speed: fmpy raises on error
    assert all(np.isfinite(sim.get(*OUTS)))
    assert sim.get("p_1")[0] > 0
    sim.free()
