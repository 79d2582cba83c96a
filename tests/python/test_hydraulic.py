"""HydraulicEHSA (paper 000, Wu & Xu 2020) through fmpy: the published force
and power figures, the closed form, accumulator effects, step-size accuracy,
limits and passivity. Paper plots extension force negative: its figures are
compared with our tension-positive F (extension peak = max F, compression
peak = -min F).

Tests named test_deviation_* assert the principled part where the paper
cannot be met: the direction of the deviation and bounds computed from the
parameters (reasons in docs/models/hydraulic.md, section 6). Tests marked
`regression` pin the model's own numbers: the eight figures its defaults
were calibrated to (docs/models/hydraulic.md, section 4.1), whose held-out
counterparts are in test_heldout.py, and figures it merely produces."""

import numpy as np
import pytest

from support import cached, Sim, sinusoid

ID = "HydraulicEHSA"
A = 0.05  # stroke amplitude of every paper figure [m]
P_ATM = 101325.0
# Closed form: hydraulic.html claims agreement "within 0.74 % of peak"; the
# test measures 0.111 / 0.234 / 0.739 % (1.655 Hz 53 Ω, 0.62 Hz 10 Ω,
# 0.23 Hz 100 Ω) and the peaks themselves within 0.002 %.
CLOSED_FORM_TOL = 0.0075
CLOSED_FORM_PEAK_TOL = 1e-4
# Step size: hydraulic.html claims < 0.01 % against a reference with rtol
# 1e-10; against this test's h/20 run (which carries its own error) the
# model achieves at most 0.0165 % (sine, 1 ms): tolerance 2x that.
STEP_TOL = 3.3e-4
OUT = ("F", "P_elec", "x", "v", "E_elec", "E_mech", "p_acc", "p_rod", "p_cap", "Q_motor", "omega_gen")


def cycle(freq, r_load, h=1e-3, cycles=3, start=None, amplitude=A):
    """Run `cycles` periods of x = A sin(2πft); outputs of the last period."""
    sim = Sim(ID, start)
    v, _, _ = sinusoid(amplitude, freq)
    t, out = sim.run(v, cycles / freq, h, outputs=OUT, R_load=r_load)
    msgs = sim.messages
    sim.free()
    sel = t > t[-1] - 1.0 / freq + 1e-9
    return t[sel], {k: o[sel] for k, o in out.items()}, msgs


@cached
def peaks(freq, r_load, **kw):
    _, o, _ = cycle(freq, r_load, **kw)
    return o["F"].max(), -o["F"].min(), o["P_elec"].max()


@cached
def efficiency(freq, r_load):
    """Eq. (41): peak extension power over peak extension force times peak speed."""
    f_ext, _, p_peak = peaks(freq, r_load)
    return p_peak / (f_ext * A * 2 * np.pi * freq)


def close(value, target, rel):
    return abs(value / target - 1.0) <= rel


# --- the calibration's figures: pins, each to twice its residual ----------

@pytest.mark.regression
def test_target_characteristic_1655hz_53ohm(fmi_version):
    """Regression pin, not a validation: the defaults are calibrated to these
    figures. Measured +0.080 %, -0.025 %, +0.132 %."""
    f_ext, f_comp, p_peak = peaks(1.655, 53.0)
    print(f"1.655 Hz 53 Ohm: {f_ext:.1f} N ext, {f_comp:.1f} N comp, {p_peak:.2f} W")
    assert close(f_ext, 6972.0, 1.6e-3), f_ext
    assert close(f_comp, 2768.0, 5e-4), f_comp
    assert close(p_peak, 505.52, 2.6e-3), p_peak


@pytest.mark.regression
@pytest.mark.parametrize("freq, r_load, target, tol", [(0.62, 10.0, 3393.0, 8e-4), (0.62, 100.0, 2210.0, 2e-3),
                                                        (0.23, 10.0, 1023.0, 1e-3), (0.23, 100.0, 583.0, 4.1e-3)])
def test_load_sweep_extension_peaks(freq, r_load, target, tol):
    """Regression pin, not a validation: calibrated figures (the 100 Ω ones
    are predicted in test_heldout.py). Measured +0.039 %, +0.099 %,
    -0.051 %, +0.205 %."""
    f_ext, _, _ = peaks(freq, r_load)
    print(f"{freq} Hz {r_load} Ohm: extension peak {f_ext:.1f} N (paper {target}, {100 * (f_ext / target - 1):+.3f} %)")
    assert close(f_ext, target, tol), f_ext


def test_extension_peak_rises_as_load_falls():
    for freq in (0.62, 0.23):
        ext = [peaks(freq, r)[0] for r in (100.0, 50.0, 30.0, 10.0)]
        assert all(np.diff(ext) > 0), (freq, ext)


@pytest.mark.regression
def test_uniform_019_mps_10ohm_power():
    """Regression pin, not a validation: a calibrated figure. Measured +0.085 %."""
    sim = Sim(ID)
    _, out = sim.run(lambda t: 0.19, 0.3, 1e-3, outputs=("P_elec", "F"), R_load=10.0)
    sim.free()
    print(f"uniform 0.19 m/s, 10 Ohm: {out['P_elec'][-1]:.2f} W")
    assert close(out["P_elec"][-1], 103.7, 1.7e-3), out["P_elec"][-1]


def test_extension_larger_than_compression_at_062_and_1655_hz():
    for freq in (0.62, 1.655):
        for r in (10.0, 30.0, 53.0, 100.0):
            f_ext, f_comp, _ = peaks(freq, r)
            assert f_ext > f_comp, (freq, r, f_ext, f_comp)


def test_efficiency_within_8_to_18_percent_over_loads_at_062_hz():
    etas = [efficiency(0.62, r) for r in (10.0, 30.0, 50.0, 100.0)]
    print("efficiency at 0.62 Hz, 10/30/50/100 Ohm:", [f"{e:.4f}" for e in etas])
    assert all(0.08 <= e <= 0.18 for e in etas), etas


# --- expected deviations: direction and bounds from the parameters ----------

@pytest.mark.regression
def test_deviation_characteristic_efficiency_is_13_96_not_14_5_percent():
    """Regression pin, not a validation: the model meets the paper's own
    505.52 W / (6972 N * 0.52 m/s) = 13.95 %, not its 14.5 %, because it is
    calibrated to those two figures. Measured 7.3e-5 above it."""
    eta = efficiency(1.655, 53.0)
    paper_own = 505.52 / (6972.0 * A * 2 * np.pi * 1.655)
    print(f"eq. (41) efficiency {eta:.5f}, the paper's figures' {paper_own:.5f}")
    assert abs(eta - paper_own) < 1.5e-4, eta
    assert eta < 0.145


def test_deviation_efficiency_peaks_near_30_ohm_not_monotonic():
    # Paper: rising monotonically as the load falls. The model's eq. (41)
    # efficiency falls again below 30 Ω (hydraulic.html, "Known deviations").
    etas = [efficiency(0.62, r) for r in (10.0, 30.0, 50.0, 100.0)]
    assert np.argmax(etas) == 1, etas
    assert etas[0] < etas[1], etas


def test_deviation_efficiency_depends_on_speed_by_more_than_the_papers_2_points():
    etas = [efficiency(f, 30.0) for f in (0.62, 0.45, 0.35, 0.23)]
    # Paper: about 2 points. The gas force −A_r·P_t does not depend on speed
    # and lowers the extension peak in eq. (41)'s denominator, relatively
    # more at low speed: the model's efficiency rises as the speed falls.
    assert np.all(np.diff(etas) > 0), etas
    assert max(etas) - min(etas) > 0.02, etas


def compression_bound(freq):
    """Lower bound of the compression peak from the parameters alone: in
    compression P_cap = P_rod + ΔP_v1 and P_rod = P_t + ΔP_pu + ΔP_pi ≥ P_t
    (motor and pipe drops are positive while the rotor is driven), so
    −F = A_r·P_rod + A_g·ΔP_v1 ≥ A_r·P_t + A_g·C_v1·(A_g·|v|)^(2/3). At
    mid stroke (x = 0, P_t = P0) |v| is the peak A·ω."""
    sim = Sim(ID)
    d, d_rod, p0, c_v1 = sim.get("D", "d_rod", "P0", "C_v1")
    sim.free()
    a_g, a_r = np.pi / 4 * d ** 2, np.pi / 4 * d_rod ** 2
    static = a_r * (p0 - P_ATM)
    valve = a_g * c_v1 * (a_g * A * 2 * np.pi * freq) ** (2 / 3)
    return static, valve


def test_deviation_compression_peak_at_023_hz_is_above_1_kn_by_the_static_bound():
    # Paper: compression below 1 kN at 0.23 Hz. The static gas force A_r·P_t
    # plus valve 1 alone exceed 1 kN, so no load can bring it below.
    static, valve = compression_bound(0.23)
    print(f"0.23 Hz compression bound: A_r·P_t = {static:.1f} N + valve 1 = {valve:.1f} N")
    assert static + valve > 1000.0
    for r in (10.0, 100.0):
        f_ext, f_comp, _ = peaks(0.23, r)
        assert f_comp >= static + valve, (r, f_comp, static + valve)
        assert f_comp > f_ext, (r, f_ext, f_comp)


# --- regression pins: the model's own figures (validation report) -----------

@pytest.mark.regression
def test_regression_hydraulic_efficiencies_over_load_and_speed():
    """Regression pin, not a validation: eq. (41) efficiencies at 0.62 Hz over
    10/30/50/100 Ω and at 30 Ω over 0.62/0.45/0.35/0.23 Hz (measured within
    9.5e-5 of the four-digit values, the spread 2.2e-5 from 0.0552)."""
    etas = [efficiency(0.62, r) for r in (10.0, 30.0, 50.0, 100.0)]
    assert np.allclose(etas, [0.1650, 0.1792, 0.1539, 0.1064], rtol=0, atol=1.9e-4), etas
    etas = [efficiency(f, 30.0) for f in (0.62, 0.45, 0.35, 0.23)]
    assert np.allclose(etas, [0.1792, 0.1884, 0.1997, 0.2344], rtol=0, atol=1.9e-4), etas
    assert max(etas) - min(etas) == pytest.approx(0.0552, abs=4.4e-5)


@pytest.mark.regression
def test_regression_hydraulic_compression_peaks_at_023_hz():
    """Regression pin, not a validation: the model's 0.23 Hz compression peaks
    (measured -0.15 N and +0.09 N from the values)."""
    for r, expected in ((10.0, 1066.0), (100.0, 1050.0)):
        _, f_comp, _ = peaks(0.23, r)
        assert abs(f_comp - expected) < 0.3, (r, f_comp)


# --- closed form, eqs. (20)/(33)/(40) corrected ------------------------------

def closed_form(x, v, r_load, p):
    """Eq. (40) with pi^4/4 (eq. 14), kinematic viscosity, the compression
    signs fixed and valve 1 in compression; tension positive, gauge pressure."""
    a_g, a_r = np.pi / 4 * p["D"] ** 2, np.pi / 4 * p["d_rod"] ** 2
    a_c = a_g - a_r
    k_pi = 128 * p["rho"] * p["nu"] * p["L_pi"] / (np.pi * p["d_pi"] ** 4)
    k_pc = p["ke"] * p["kt"] * p["eta_v"] / (p["q"] ** 2 * p["eta_m"] * (p["R_in"] + r_load))
    p_t = p["P0"] * (p["V0"] / (p["V0"] + a_r * x)) ** p["n"] - P_ATM
    ext = a_c * (k_pi + k_pc) * a_c * v + a_g * p["C_v2"] * np.abs(a_g * v) ** (2 / 3)
    comp = a_r * (k_pi + k_pc) * a_r * v - a_g * p["C_v1"] * np.abs(a_g * v) ** (2 / 3)
    return -a_r * p_t + np.where(v >= 0, ext, comp)


@pytest.mark.parametrize("freq, r_load", [(1.655, 53.0), (0.62, 10.0), (0.23, 100.0)])
def test_closed_form_agrees_without_inertia_inductance_compliance(freq, r_load):
    start = {"J_g": 1e-9, "L_in": 1e-6, "beta": 1e12}
    sim = Sim(ID, start)
    p = {n: sim.get(n)[0] for n in ("D", "d_rod", "rho", "nu", "L_pi", "d_pi", "ke", "kt", "eta_v", "eta_m",
                                      "q", "R_in", "P0", "V0", "n", "C_v1", "C_v2")}
    v, _, _ = sinusoid(A, freq)
    t, out = sim.run(v, 2 / freq, 1e-4, outputs=("F", "x", "v"), R_load=r_load)
    sim.free()
    sel = t > t[-1] - 1 / freq
    ref = closed_form(out["x"][sel], out["v"][sel], r_load, p)
    err = np.abs(out["F"][sel] - ref).max() / np.abs(ref).max()
    print(f"{freq} Hz {r_load} Ohm: closed-form max deviation {100 * err:.3f} % of peak; peaks "
          f"{100 * (out['F'][sel].max() / ref.max() - 1):+.3f} % / {100 * (out['F'][sel].min() / ref.min() - 1):+.3f} %")
    assert err < CLOSED_FORM_TOL, err
    assert close(out["F"][sel].max(), ref.max(), CLOSED_FORM_PEAK_TOL) and close(out["F"][sel].min(), ref.min(), CLOSED_FORM_PEAK_TOL)


# --- accumulator effects (section 4.1) ---------------------------------------

def half_asymmetry(freq, r_load, start=None):
    """Force difference between x = +A/2 and x = -A/2 at equal |v|, within
    extension and within compression, relative to the extension peak."""
    t, o, _ = cycle(freq, r_load, h=1e-4, start=start)
    ext, comp = o["v"] > 0, o["v"] < 0
    def at(mask, x0):
        k = np.argmin(np.abs(o["x"][mask] - x0))
        return o["F"][mask][k]
    peak = o["F"].max()
    return ((at(ext, A / 2) - at(ext, -A / 2)) / peak,      # second half - first half of extension
            (at(comp, -A / 2) - at(comp, A / 2)) / peak)   # second half - first half of compression (F < 0)


def test_accumulator_builds_compression_force_and_releases_in_extension():
    ext_low, comp_low = half_asymmetry(0.23, 30.0)
    ext_high, comp_high = half_asymmetry(0.62, 30.0)
    print(f"asymmetry ext/comp: 0.23 Hz {ext_low:.4f}/{comp_low:.4f}, 0.62 Hz {ext_high:.4f}/{comp_high:.4f}")
    # Compression: the accumulator charges, so at equal speed the force is
    # larger (more negative) in the second half than in the first.
    assert comp_low < -0.02 and comp_high < -0.01
    # Extension: the gas releases, so the second half resists more than the
    # first at equal speed, and relatively more at the lower frequency.
    assert ext_low > 0.02 and ext_high > 0.01
    assert ext_low > 1.5 * ext_high


def test_accumulator_effect_vanishes_with_a_huge_accumulator():
    p0 = 1.4777e6 + P_ATM
    ext, comp = half_asymmetry(0.23, 30.0, start={"V0": 0.25, "P0": p0})
    assert abs(ext) < 2.1e-3 and abs(comp) < 2.1e-3, (ext, comp)  # measured -1.04e-3 and 1.6e-5


def test_first_half_of_compression_force_grows_and_power_is_small():
    t, o, _ = cycle(0.62, 30.0)
    first = (o["v"] < 0) & (o["x"] > 0)
    f = -o["F"][first]
    assert np.all(np.diff(f) > -1.0), "force magnitude builds up over the first half of compression"
    assert o["P_elec"][first].max() < 0.1 * o["P_elec"].max()


# --- accuracy and stability over communication steps -------------------------

def held(fn, hold):
    return lambda t: fn(np.floor(t / hold + 1e-6) * hold)


def square(t):
    return 0.5 if (t % 0.2) < 0.1 - 1e-9 else -0.5


@pytest.mark.parametrize("h", [1e-4, 1e-3, 5e-3, 2e-2])
@pytest.mark.parametrize("shape", ["sine", "square"])
def test_step_size_accuracy_against_tight_reference(h, shape):
    """Same (held) input; reference steps h/20: differences are the solver's."""
    fn = sinusoid(A, 1.655)[0] if shape == "sine" else square
    vin = held(fn, h)
    results = []
    for step in (h, h / 20):
        sim = Sim(ID)
        t, out = sim.run(vin, 1.2, step, outputs=("F",), R_load=53.0)
        sim.free()
        results.append((t, out["F"]))
    (t, f), (t_ref, f_ref) = results
    assert np.all(np.isfinite(f))
    f_ref_at = f_ref[np.searchsorted(t_ref, t - 1e-12)]
    settled = t > 0.6
    peak = np.abs(f_ref[t_ref > 0.6]).max()
    err = np.abs(f - f_ref_at).max() / peak
    print(f"{shape} h={h}: max deviation {100 * err:.4f} % of peak {peak:.0f} N")
    assert err < STEP_TOL, err
    assert np.abs(f[settled]).max() < 2 * peak


def test_rotor_inertia_acts_through_the_oil_column():
    """A 0.3 m/s velocity step must first spin up J_g: force overshoot, and
    on the stop the overrunning rotor pumps the rod-end volume down."""
    ratios = []
    for start in (None, {"J_g": 1e-9}):
        sim = Sim(ID, start)
        t, o = sim.run(lambda t: 0.3 if 0.05 <= t < 0.15 else 0.0, 0.25, 1e-4, outputs=("F", "p_rod", "p_acc"),
                       R_load=30.0)
        sim.free()
        on = (t > 0.05) & (t < 0.15)
        steady = o["F"][(t > 0.14) & (t < 0.15)].mean()
        ratios.append(o["F"][on].max() / steady)
        after = t > 0.15
        dip = (o["p_acc"][after] - o["p_rod"][after]).max()
        if start is None:
            assert dip > 5e5, dip
    print("overshoot ratio default / tiny J_g:", ratios)
    assert ratios[0] > 1.3 and ratios[1] < 1.01, ratios


@pytest.mark.parametrize("h", [1e-3, 2e-2])
def test_small_velocities_reverse_without_chattering(h):
    sim = Sim(ID)
    v, _, _ = sinusoid(1e-5, 5.0)  # |v| <= 0.3 mm/s, below v_eps: 4 settled cycles
    t, out = sim.run(v, 1.0, h, outputs=("F", "v"), R_load=30.0)
    sim.free()
    f = out["F"][t > 0.2]
    extrema = np.sum(np.diff(np.sign(np.diff(f))) != 0)
    assert extrema <= 2 * 4 + 1, f"force reverses {extrema} times in 4 cycles"
    assert 5.0 < np.ptp(f) < 50.0
    if h == 1e-3:
        assert np.abs(np.diff(f, 2)).max() < 0.01 * np.ptp(f)


# --- limits, logging, passivity ----------------------------------------------

def test_accumulator_limit_stop_is_logged_once_and_stays_finite():
    sim = Sim(ID)
    t, out = sim.run(lambda t: -0.5, 2.0, 1e-3, outputs=("F", "V_gas", "p_acc"), R_load=30.0)
    sim.free()
    assert out["V_gas"].min() > 0.04 * 0.25e-3
    assert np.all(np.isfinite(out["F"])) and np.all(np.isfinite(out["p_acc"]))
    logged = [m for m in sim.messages if "limit stop" in m[2]]
    assert len(logged) == 1, sim.messages


def test_cavitation_is_clamped_and_logged():
    sim = Sim(ID)
    fast = lambda t: 2.0 if (t % 0.1) < 0.05 else -2.0
    _, rod = sim.run(fast, 0.5, 1e-3, outputs=("p_rod", "F"), R_load=30.0)
    sim.free()
    assert sum("cavitation at the rod end" in m[2] for m in sim.messages) == 1, sim.messages
    sim = Sim(ID)
    _, cap = sim.run(lambda t: 5.0, 0.05, 1e-3, outputs=("p_cap", "F"), R_load=30.0)
    sim.free()
    assert sum("cavitation at the cap end" in m[2] for m in sim.messages) == 1, sim.messages
    assert rod["p_rod"].min() >= 0.0 and cap["p_cap"].min() >= 0.0
    assert np.all(np.isfinite(rod["F"])) and np.all(np.isfinite(cap["F"]))


def test_passive_and_energy_integrals_consistent():
    for freq, r in ((1.655, 53.0), (0.62, 10.0)):
        sim = Sim(ID)
        v, _, _ = sinusoid(A, freq)
        t, o = sim.run(v, 3 / freq, 1e-4, outputs=OUT, R_load=r)
        sim.free()
        # Whole cycles from x = 0 back to x = 0: the gas holds no net energy.
        e_mech, e_elec = o["E_mech"][-1], o["E_elec"][-1]
        assert e_mech > e_elec > 0.0
        # Measured -7.4e-5 / -1.07e-4 (1.655 Hz), -3.1e-5 / -4.0e-5 (0.62 Hz).
        assert close(e_mech, np.sum(o["F"] * o["v"]) * 1e-4, 1.5e-4)
        assert close(e_elec, np.sum(o["P_elec"]) * 1e-4, 2.2e-4)


def test_random_input_never_creates_energy():
    rng = np.random.default_rng(4)
    vs = rng.normal(0.0, 0.4, 400)
    vs -= vs.mean()  # back to x = 0, the start state of the gas
    sim = Sim(ID)
    t, o = sim.run(lambda t: vs[min(int(t / 5e-3 + 1e-6), 399)], 2.0, 5e-3, outputs=("E_mech", "E_elec", "x", "F"),
                   R_load=20.0)
    sim.free()
    assert abs(o["x"][-1]) < 1e-9
    assert np.all(np.isfinite(o["F"]))
    assert o["E_mech"][-1] - o["E_elec"][-1] > 0.0
