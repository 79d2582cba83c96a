"""RackPinionEHSA against paper 001 (Li, Zuo et al., IEEE TVT 2013): the
bench figures at 0.5 Hz and 30 mm, the inertia loop of Fig. 10, passivity,
the energy outputs, the step-size study, independent instances and the
diode circuit. Everything is driven through fmpy as a user would.

F leaves out the rigid inertia m_eq (eq. 15), which the vehicle carries in
its mass matrix: paper 001's force, eq. (14), is F + m_eq·a.

Fits: at one frequency F = m·a + c·v + k·x cannot separate m and k
(a = −ω²x), so the least squares over whole cycles identify c and
K = k − ω²m; with k = 0 (no spring in the absorber) the mass is −K/ω²."""
import math

import numpy as np
import pytest

from support import cached, Sim, fit_cycle, sinusoid

ID = "RackPinionEHSA"
A, FREQ = 0.030, 0.5          # paper 001 bench: 30 mm amplitude, 0.5 Hz
H_FIT = 1e-4                  # step of the figure runs [s]
CYCLES = 3                    # one settling cycle, two fitted


@cached
def sine_run(r_load, freq=FREQ, h=H_FIT, r_compression=0.0, cycles=CYCLES):
    """x = A sin(ωt) from mid stroke; returns (t, outputs, the v held over
    each step: v(t − h), sampled as `Sim.run` samples it)."""
    v, _, _ = sinusoid(A, freq)
    sim = Sim(ID, {"R_load": r_load, "R_load_compression": r_compression})
    t, out = sim.run(v, cycles / freq, h, outputs=("F", "P_elec", "x", "P_mech", "E_elec", "E_mech", "I_gen"))
    sim.free()
    return t, out, v(np.arange(len(t)) * h)


def fit(r_load, freq=FREQ, h=H_FIT, inertia=0.0):
    """c [N·s/m] and K [N/m] of F, or of F + inertia·a with a the
    sinusoid's acceleration. The force at the end of a step answers the
    velocity held over it, sampled at the step's start: fit there."""
    t, out, _ = sine_run(r_load, freq, h)
    force = out["F"] + inertia * sinusoid(A, freq)[2](t - h)
    c, K, _ = fit_cycle(t - h, force, A, freq, cycles_to_skip=1)
    return c, K


@cached
def params():
    sim = Sim(ID)
    names = ("G", "eta_g", "ke", "kt", "R_i", "k_v", "m_eq", "k_g", "J_g", "J_m", "m_rc")
    values = dict(zip(names, sim.get(*names)))
    sim.free()
    return values


def m_eq_closed_form():
    """Eq. (15): m_eq = (J_g + J_m·k_g²/η_g)/r² + m_rc, r = k_g/G."""
    p = params()
    r = p["k_g"] / p["G"]
    return (p["J_g"] + p["J_m"] * p["k_g"] ** 2 / p["eta_g"]) / r ** 2 + p["m_rc"]


def c_closed_form(r_load):
    """Eq. (16): c_eq = G²·ke·kt/(η_g·(R_i + R)) + k_v."""
    p = params()
    return p["G"] ** 2 * p["ke"] * p["kt"] / (p["eta_g"] * (p["R_i"] + r_load)) + p["k_v"]


def p_peak_closed_form(r_load):
    """Peak load power R·(ke·G·v_peak/(R_i + R))² (steady current)."""
    p = params()
    i_peak = p["ke"] * p["G"] * A * 2 * math.pi * FREQ / (p["R_i"] + r_load)
    return r_load * i_peak ** 2


def whole_cycles(t, freq, skip=1):
    return t > skip / freq


# --- the four bench figures (Figs. 13 and 14) ------------------------------

def peak_power(r_load):
    t, out, _ = sine_run(r_load)
    return out["P_elec"][whole_cycles(t, FREQ)].max()


@pytest.mark.regression
@pytest.mark.parametrize("r_load, paper, tol", [(30.0, 5000.0, 9.4e-3), (94.0, 1800.0, 1.17e-2)])
def test_equivalent_damping_matches_fig13(r_load, paper, tol, fmi_version):
    """Regression pin, not a validation: G and η_g are calibrated to Figs. 13
    and 14 (predicted from part of them in test_heldout.py). Measured
    -0.47 % and +0.58 %."""
    c, K = fit(r_load)
    print(f"R_load = {r_load} Ohm: c_eq = {c:.1f} N.s/m (paper {paper}, {100 * (c / paper - 1):+.2f} %), K = {K:.1f} N/m")
    assert c == pytest.approx(paper, rel=tol)


@pytest.mark.regression
@pytest.mark.parametrize("r_load, paper, tol", [(42.0, 22.0, 4.3e-2), (94.0, 12.0, 4.4e-2)])
def test_peak_load_power_matches_fig14(r_load, paper, tol):
    """Regression pin, not a validation: calibrated figures, as Fig. 13's.
    Measured +2.13 % and -2.20 %."""
    peak = peak_power(r_load)
    print(f"R_load = {r_load} Ohm: peak P_elec = {peak:.3f} W (paper {paper}, {100 * (peak / paper - 1):+.2f} %)")
    assert peak == pytest.approx(paper, rel=tol)


@pytest.mark.parametrize("r_load", [30.0, 42.0, 94.0])
def test_damping_and_peak_power_are_the_closed_forms(r_load):
    """Eq. (16) and the steady-current peak power R·(ke·G·v̂/(R_i + R))²
    (measured within 8.2e-9 and 1.64e-8, at 30 Ω: the current's L/R settling)."""
    c, _ = fit(r_load)
    peak = peak_power(r_load)
    print(f"R_load = {r_load} Ohm: c_eq {c / c_closed_form(r_load) - 1:+.2e}, peak power "
          f"{peak / p_peak_closed_form(r_load) - 1:+.2e} from the closed forms")
    assert c == pytest.approx(c_closed_form(r_load), rel=1.6e-8)
    assert peak == pytest.approx(p_peak_closed_form(r_load), rel=3.3e-8)


def test_equivalent_mass_is_eq_15_and_not_in_f():
    """Eq. (15): the FMU's m_eq is the closed form of its parameters, ≈ 119 kg;
    F holds no mass (a fit of F gives K = 0 within 0.11 % of m_eq·ω²), and
    F + m_eq·a has eq. (19)'s negative stiffness K = −m_eq·ω² at 0.5 Hz."""
    m_eq, omega = params()["m_eq"], 2 * math.pi * FREQ
    assert m_eq == pytest.approx(m_eq_closed_form(), rel=4.5e-16)  # measured: the same bits
    _, K = fit(30.0)
    _, K_total = fit(30.0, inertia=m_eq)
    print(f"F: K = {K:.2f} N/m ({-K / omega ** 2:.3f} kg); F + m_eq.a: K = {K_total:.1f} N/m "
          f"({-K_total / omega ** 2:.2f} kg, FMU m_eq = {m_eq:.2f} kg)")
    # Measured: |K| 5.5e-4 of m_eq·ω².
    assert abs(K) < 1.1e-3 * m_eq * omega ** 2
    assert -K_total / omega ** 2 == pytest.approx(m_eq, rel=1.1e-3)


# --- Fig. 10: the force–displacement loop tilts with frequency -------------

def test_force_displacement_loop_has_negative_slope_growing_with_frequency():
    """Fig. 10's loops are of the force with the inertia, F + m_eq·a: their
    slope K = −m_eq·ω² grows with frequency. F alone has none at any
    frequency: its loop is the damping ellipse."""
    freqs = (0.5, 1.0, 2.0, 3.0)
    m_eq = params()["m_eq"]
    Ks = []
    for f in freqs:
        omega = 2 * math.pi * f
        c, K = fit(30.0, f)
        c_total, K_total = fit(30.0, f, inertia=m_eq)
        print(f"f = {f} Hz: c = {c:.1f} N.s/m; K of F = {K:.2f} N/m, of F + m_eq.a = {K_total:.1f} N/m "
              f"(-K/w^2 = {-K_total / omega ** 2:.2f} kg)")
        # Measured: |K| 5.5e-4 of m_eq·ω² and c within 2.9e-7 of eq. (16)
        # (3 Hz) at every frequency; c_total is c to 6.7e-16.
        assert abs(K) < 1.1e-3 * m_eq * omega ** 2
        assert K_total < 0
        assert -K_total / omega ** 2 == pytest.approx(m_eq, rel=1.1e-3)
        assert c == pytest.approx(c_closed_form(30.0), rel=6e-7) and c_total == pytest.approx(c, rel=1.4e-15)
        Ks.append(K_total)
        # At the turning points (v = 0) only inertia acts: F + m_eq·a opposes x.
        t, out, v_in = sine_run(30.0, f)
        turning = whole_cycles(t, f) & (np.abs(v_in) < 0.02 * A * 2 * math.pi * f)
        assert turning.sum() > 4
        total = out["F"] + m_eq * sinusoid(A, f)[2](t - H_FIT)
        assert np.all(total[turning] * out["x"][turning] < 0)
    assert all(abs(a) < abs(b) for a, b in zip(Ks, Ks[1:]))


# --- passivity and energy bookkeeping --------------------------------------

@pytest.mark.parametrize("r_load", [30.0, 42.0, 94.0])
def test_passive_and_efficiency_is_gear_times_electrical(r_load):
    t, out, v_in = sine_run(r_load)
    sel = whole_cycles(t, FREQ)
    p_mech = np.mean(out["F"][sel] * v_in[sel])
    p_elec = np.mean(out["P_elec"][sel])
    p = params()
    efficiency = p["eta_g"] * r_load / (r_load + p["R_i"])
    print(f"R_load = {r_load}: mean F.v = {p_mech:.3f} W, mean P_elec = {p_elec:.3f} W, "
          f"efficiency {p_elec / p_mech:.4f} (eta_g R/(R+R_i) = {efficiency:.4f})")
    assert p_mech > 0
    assert p_elec < p_mech
    assert np.all(out["P_elec"] >= 0)
    assert p_elec / p_mech == pytest.approx(efficiency, rel=1.3e-8)  # measured at most 6.5e-9 (30 Ω)
    assert np.array_equal(out["P_mech"], out["F"] * v_in)  # measured: the same bits


@pytest.mark.parametrize("h", [1e-4, 1e-3])
def test_energies_are_the_integrals_of_the_powers(h):
    t, out, v_in = sine_run(30.0, h=h)
    # Over a step the inputs are held and the current settles in ~50 us,
    # so the end-of-step powers times h integrate the step.
    e_elec = np.cumsum(out["P_elec"]) * h
    e_mech = np.cumsum(out["F"] * v_in) * h
    scale_e, scale_m = out["E_elec"][-1], out["E_mech"][-1]
    print(f"h = {h}: E_elec = {scale_e:.4f} J (sum {e_elec[-1]:.4f}), E_mech = {scale_m:.4f} J (sum {e_mech[-1]:.4f})")
    # Measured 1.5e-5 / 1.1e-5 (0.1 ms) and 2.3e-5 / 1.6e-5 (1 ms) of the final energies.
    assert np.max(np.abs(out["E_elec"] - e_elec)) < 4.7e-5 * scale_e
    assert np.max(np.abs(out["E_mech"] - e_mech)) < 3.2e-5 * scale_m
    assert np.all(np.diff(out["E_elec"]) >= 0)
    # x is the integral of the held velocity (measured to 9.4e-17 m: rounding).
    assert np.allclose(out["x"], np.cumsum(v_in) * h, rtol=0, atol=2e-16)


def test_unreachable_total_efficiency_56_percent_at_94_ohm_contradicts_figs_13_and_14():
    """Paper 001 (abstract, §IV): 56 % total (60 % mechanical) efficiency at
    94 Ω. Its own bench figures imply ≈ 73 % (≈ 78 %): Fig. 13's damping
    c = G²·ke·kt/(η_g·(R_i + R)) at 30 and 94 Ω fixes R_i (k_v = 0); with
    ke = kt the peak load power is R·i² = η_g·R/(R + R_i)·c·v_peak², so
    Fig. 14's 22 W at 42 Ω and 12 W at 94 Ω fix η_g; the total efficiency of
    a linear damper over whole cycles is η_g·R/(R + R_i). The model, fitted
    to Figs. 13–14, gives what they imply, not 56 % (validation report)."""
    c30, c94 = 5000.0, 1800.0
    r_i = (c94 * 94.0 - c30 * 30.0) / (c30 - c94)
    c_of = lambda r: c30 * (r_i + 30.0) / (r_i + r)
    v_peak = A * 2 * math.pi * FREQ
    eta_g = np.mean([p / (r / (r + r_i) * c_of(r) * v_peak ** 2) for r, p in ((42.0, 22.0), (94.0, 12.0))])
    implied = eta_g * 94.0 / (94.0 + r_i)
    t, out, v_in = sine_run(94.0)
    sel = whole_cycles(t, FREQ)
    model = np.mean(out["P_elec"][sel]) / np.mean(out["F"][sel] * v_in[sel])
    print(f"Figs. 13-14 imply R_i = {r_i:.2f} Ohm, eta_g = {eta_g:.4f}, total {implied:.4f}; FMU {model:.4f} "
          f"({model / implied - 1:+.1e})")
    assert model == pytest.approx(implied, rel=7.2e-4)  # measured -3.6e-4
    assert 0.56 < 0.8 * model  # the paper's figure is more than 20 % below the model's


# --- step-size study -------------------------------------------------------

def test_step_size_study():
    """Force at 0.1, 1 and 10 ms communication steps against a 10 us run,
    compared at the same times (this includes the one-step hold of the
    velocity input, ≈ c·a·h, which every co-simulation master incurs) and
    aligned on the input sample (the integration error alone)."""
    h_ref = 1e-5
    t_ref, ref, _ = sine_run(30.0, h=h_ref, cycles=1.25)
    peak = np.abs(ref["F"]).max()
    errors = {}
    for h in (1e-4, 1e-3, 1e-2):
        t, out, _ = sine_run(30.0, h=h, cycles=1.25)
        n = round(h / h_ref)
        same = ref["F"][(np.arange(len(t)) + 1) * n - 1]
        assert np.allclose(t_ref[(np.arange(len(t)) + 1) * n - 1], t)
        sel = t > 0.25
        err_same = np.max(np.abs(out["F"] - same)[sel]) / peak
        aligned = np.interp(t - h, t_ref, ref["F"])
        err_aligned = np.max(np.abs(out["F"] - aligned)[sel]) / peak
        errors[h] = err_same
        print(f"h = {h * 1e3:g} ms: max |F - F_ref| = {100 * err_same:.3f} % of peak {peak:.1f} N "
              f"(aligned on the input sample: {100 * err_aligned:.4f} %)")
        assert err_aligned < 3.3e-4  # measured at most 1.6e-4
        # The hold error is at most c·v̇·h, ω·h of the peak viscous force
        # (measured 0.62, 0.95, 0.99 of it), plus the integration's.
        assert err_same < 2 * math.pi * FREQ * h + err_aligned
    assert errors[1e-3] < 0.005  # measured 0.30 %
    assert errors[1e-4] < errors[1e-3] < errors[1e-2]


# --- two instances in one process ------------------------------------------

def test_two_instances_interleaved_are_independent():
    """Different loads stepped alternately in one process give exactly what
    each gives alone; freeing one midway leaves the other untouched."""
    v, _, _ = sinusoid(A, FREQ)
    loads = ({"R_load": 30.0}, {"R_load": 94.0, "R_load_compression": 42.0})
    n, h = 1500, 1e-3

    def steps(sim, rows, k):
        sim.step(h, v=v(k * h))
        rows.append(sim.get("F", "P_elec", "E_mech"))

    expected = []
    for start in loads:
        sim, rows = Sim(ID, start), []
        for k in range(n):
            steps(sim, rows, k)
        sim.free()
        expected.append(np.array(rows))

    a, b = Sim(ID, loads[0], instance_name="a"), Sim(ID, loads[1], instance_name="b")
    rows_a, rows_b = [], []
    for k in range(n):
        if k < n // 2:
            steps(a, rows_a, k)
        elif k == n // 2:
            a.free()
        steps(b, rows_b, k)
    b.free()
    assert np.array_equal(np.array(rows_a), expected[0][: n // 2])
    assert np.array_equal(np.array(rows_b), expected[1])
    assert not np.allclose(expected[0], expected[1], rtol=0.1)


# --- diode circuit (Fig. 17, eq. (21)) -------------------------------------

def fit_direction(t, out, v_in, sign):
    """c and K over the samples moving in one direction (sign of v)."""
    _, x, _ = sinusoid(A, FREQ)
    sel = whole_cycles(t, FREQ) & (np.sign(v_in) == sign) & (np.abs(v_in) > 0.05 * A * 2 * math.pi * FREQ)
    M = np.column_stack([v_in[sel], x(t[sel] - H_FIT)])
    (c, K), *_ = np.linalg.lstsq(M, out["F"][sel], rcond=None)
    return c, K


def test_diode_circuit_gives_two_slopes():
    """R_load serves positive generator current (extension, v > 0),
    R_load_compression the negative one: eq. (21)."""
    t, out, v_in = sine_run(30.0, r_compression=94.0)
    c_ext, _ = fit_direction(t, out, v_in, +1)
    c_comp, _ = fit_direction(t, out, v_in, -1)
    print(f"diode 30/94 Ohm: c_extension = {c_ext:.1f}, c_compression = {c_comp:.1f} N.s/m")
    assert c_ext == pytest.approx(c_closed_form(30.0), rel=1.6e-8)  # measured 8.2e-9
    assert c_comp == pytest.approx(c_closed_form(94.0), rel=2.7e-10)  # measured 1.3e-10
    assert np.all(out["I_gen"][v_in > 0.01] > 0) and np.all(out["I_gen"][v_in < -0.01] < 0)
    # R_load_compression = 0 means the same load both ways (measured: the same bits).
    t, out, v_in = sine_run(30.0)
    assert fit_direction(t, out, v_in, -1)[0] == fit_direction(t, out, v_in, +1)[0]
