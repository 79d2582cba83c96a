"""The QuarterCar FMU against oracles that share nothing with its code: the
closed forms of the linear two-degree-of-freedom quarter car, written here
from Newton's law on each mass (its characteristic polynomial, its natural
frequencies, its transfer functions from the road and from the absorber
force), and scipy's adaptive Runge–Kutta on the continuous equations.

Equations (heights from static equilibrium, F the absorber's force, > 0 in
tension, pulling body and wheel together):

    m_s·z̈_s = −S(z_s − z_u) − F
    m_u·z̈_u =  S(z_s − z_u) + F − k_t·(z_u − z_r) − c_t·(ż_u − ż_r)

where S is the suspension: the spring k_s, the passive damper c_p and the
absorber's rigid inertia m_absorber, which acts on the relative motion (an
inerter). In Laplace form S(s) = m_absorber·s² + c_p·s + k_s and the tyre
T(s) = c_t·s + k_t.

With `road_input = true` the FMU holds z_road over each step: the road is a
staircase. The tyre spring sees the held height; the tyre damper sees the
staircase's rate, zero inside a step and an impulse c_t·Δz on the wheel at
each step's start (shared with the body through the mass matrix when
m_absorber > 0). The car starts at rest on the road height it holds at
initialisation."""
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import polynomial as poly
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import cosim  # noqa: E402

pytestmark = pytest.mark.skipif(not (cosim.DIST / "QuarterCar.fmu").exists(), reason="QuarterCar.fmu not built")

#: Paper 002's car (the FMU's defaults, set here explicitly so that the
#: closed forms read the same numbers) with a passive damper.
CAR = dict(m_s=300.0, m_u=40.0, k_s=15_000.0, k_t=150_000.0, c_t=150.0, c_p=2000.0, m_absorber=0.0)
OUTPUTS = ("z_body", "z_wheel", "v_body", "v_wheel", "F_tyre", "travel", "v_piston", "a_body", "z_r")


def car(p: dict, z0: float = 0.0) -> cosim.Instance:
    """A QuarterCar on the input road, held at z0 at initialisation."""
    return cosim.Instance(cosim.DIST / "QuarterCar.fmu", {**p, "road_input": True, "z_road": z0},
                          ("z_road", "F_absorber"), OUTPUTS, "car")


# ----------------------------------------------------------------- closed forms
def characteristic(p: dict) -> np.ndarray:
    """Coefficients (rising powers of s) of the characteristic polynomial
    Δ(s) = (m_s s² + S)(m_u s² + S + T) − S²."""
    suspension, tyre = [p["k_s"], p["c_p"], p["m_absorber"]], [p["k_t"], p["c_t"]]
    body = poly.polyadd([0.0, 0.0, p["m_s"]], suspension)
    wheel = poly.polyadd(poly.polyadd([0.0, 0.0, p["m_u"]], suspension), tyre)
    return poly.polysub(poly.polymul(body, wheel), poly.polymul(suspension, suspension))


def undamped_frequencies(p: dict) -> np.ndarray:
    """Body bounce and wheel hop [Hz] without dampers or inertia: the roots
    of m_s·m_u·ω⁴ − (m_s·(k_s + k_t) + m_u·k_s)·ω² + k_s·k_t = 0."""
    b = p["m_s"] * (p["k_s"] + p["k_t"]) + p["m_u"] * p["k_s"]
    root = np.sqrt(b * b - 4 * p["m_s"] * p["m_u"] * p["k_s"] * p["k_t"])
    return np.sqrt((b + np.array([-root, root])) / (2 * p["m_s"] * p["m_u"])) / (2 * np.pi)


def transfer(p: dict, w: float):
    """At ω [rad/s]: (a_body, F_tyre) per unit road height [m] and per unit
    absorber force [N]. From the road: z_s = S·T·z_r/Δ and
    z_u − z_r = −s²·(m_s·m_u·s² + (m_s + m_u)·S)·z_r/Δ; from the force:
    z_s = −(m_u s² + T)·F/Δ and z_u = m_s s²·F/Δ."""
    s = 1j * w
    susp, tyre = p["m_absorber"] * s * s + p["c_p"] * s + p["k_s"], p["c_t"] * s + p["k_t"]
    delta = poly.polyval(s, characteristic(p))
    road = (s * s * susp * tyre / delta,
            tyre * s * s * (p["m_s"] * p["m_u"] * s * s + (p["m_s"] + p["m_u"]) * susp) / delta)
    force = (-s * s * (p["m_u"] * s * s + tyre) / delta, -tyre * p["m_s"] * s * s / delta)
    return road, force


def phasor(t: np.ndarray, y: np.ndarray, w: float) -> complex:
    """The complex amplitude H of y = Im(H·e^{iωt}), least squares."""
    (a, b), *_ = np.linalg.lstsq(np.column_stack([np.sin(w * t), np.cos(w * t)]), y, rcond=None)
    return a + 1j * b


# ----------------------------------------------------------------- modes
def poles_of_the_step_response(p: dict, h: float = 0.01, n: int = 200) -> np.ndarray:
    """The FMU's poles [1/s]: after a road step the states ring freely,
    each a sum of e^{λ·t}, so at a fixed step they obey one recurrence
    x_{k+4} = Σ a_j·x_{k+j} (Prony's method, over the four states at once),
    whose roots are e^{λ·h}."""
    c = car(p)
    c._step((0.0, 0.0), h)
    x = np.array([list(c._step((0.01, 0.0), h))[:4] for _ in range(n)])
    c.free()
    x[:, :2] -= 0.01  # the new equilibrium
    rows = np.vstack([np.column_stack([x[j:n - 4 + j, i] for j in range(4)]) for i in range(4)])
    a, *_ = np.linalg.lstsq(rows, np.concatenate([x[4:, i] for i in range(4)]), rcond=None)
    return np.log(np.roots(np.concatenate([[1.0], -a[::-1]])).astype(complex)) / h


def nearest_errors(got: np.ndarray, expected: np.ndarray) -> np.ndarray:
    return np.array([np.min(np.abs(got - e)) / np.abs(e) for e in expected])


def test_body_bounce_and_wheel_hop_are_the_natural_frequencies():
    """Undamped (c_p = c_t = 0): the FMU rings at ±i·2π·f for the two roots
    of the frequency equation, 1.072 Hz and 10.228 Hz."""
    p = {**CAR, "c_p": 0.0, "c_t": 0.0}
    f = undamped_frequencies(p)
    lam = poles_of_the_step_response(p)
    err = nearest_errors(lam, np.concatenate([2j * np.pi * f, -2j * np.pi * f]))
    print(f"natural frequencies {f} Hz; FMU poles {np.sort_complex(lam)}; max error {err.max():.2e}")
    assert err.max() < 6.6e-13  # measured 3.3e-13


@pytest.mark.parametrize("m_absorber", [0.0, 50.0])
def test_damped_poles_are_the_roots_of_the_characteristic_polynomial(m_absorber):
    """With the dampers and the absorber's inertia in the suspension: the
    FMU's four poles are the roots of Δ(s)."""
    p = {**CAR, "m_absorber": m_absorber}
    roots = poly.polyroots(characteristic(p))
    lam = poles_of_the_step_response(p)
    err = nearest_errors(lam, roots)
    print(f"m_absorber {m_absorber} kg: Δ roots {np.sort_complex(roots)}; max error {err.max():.2e}")
    assert err.max() < 2.3e-12  # measured 1.05e-12 (0 kg), 1.15e-12 (50 kg)


# ----------------------------------------------------------------- frequency responses
FREQUENCIES = (0.5, 1.1, 3.0, 10.0, 15.0)  # Hz: around body bounce (1.06 Hz) and wheel hop (9.3 Hz)
SETTLE = 6.0  # s: the slowest pole decays as e^(-2.9 t), to 2e-8 in 6 s


def sine_response(p: dict, f: float, drive: str, h: float, cycles: int = 3, amplitude: float = 1.0):
    """Drive the road (drive = "road", z_road [m]) or the absorber force
    ("force", F_absorber [N]) with amplitude·sin(ωt), held over each step
    at its value at mid step, from rest; the outputs over the last cycles
    with the mid-step and step-end times and the input at mid step."""
    w = 2 * np.pi * f
    n_cycles = int(round(cycles / (f * h)))
    n = int(round(SETTLE / h)) + n_cycles
    mid = (np.arange(n) + 0.5) * h
    u = amplitude * np.sin(w * mid)
    c = car(p)
    out = np.array([list(c._step((x, 0.0) if drive == "road" else (0.0, x), h)) for x in u])
    c.free()
    keep = slice(n - n_cycles, n)
    return mid[keep], mid[keep] + h / 2, u[keep], {name: out[keep, j] for j, name in enumerate(OUTPUTS)}


@pytest.mark.parametrize("m_absorber", [0.0, 50.0])
@pytest.mark.parametrize("f", FREQUENCIES)
def test_frequency_response_from_the_road(f, m_absorber):
    """a_body (the mean over each step, fitted at mid step) and F_tyre
    against the closed forms. The FMU's F_tyre is the contact force of its
    staircase road: −k_t·(z_u − z_held) − c_t·ż_u at the step's end, where
    the closed form's smooth road has the height z_r(t) and the rate ż_r(t)
    there; the difference k_t·(z_held − z_r) − c_t·ż_r is added to the
    closed form. Steps of a thousandth of the period, at most 0.2 ms: the
    hold's error (ωh)²/12 is 1e-6 or less, and the wheel velocity's
    sawtooth from the tyre damper's impulses small."""
    p, w, z = {**CAR, "m_absorber": m_absorber}, 2 * np.pi * f, 0.01
    mid, end, u, o = sine_response(p, f, "road", min(1e-3 / f, 2e-4), amplitude=z)
    (a_cf, f_cf), _ = transfer(p, w)
    a_fmu = phasor(mid, o["a_body"], w) / z
    held = p["k_t"] * (u - z * np.sin(w * end)) - p["c_t"] * z * w * np.cos(w * end)
    f_fmu = phasor(end, o["F_tyre"] - held, w) / z
    err_a, err_f = abs(a_fmu / a_cf - 1), abs(f_fmu / f_cf - 1)
    print(f"{f} Hz: |a_body/z_r| = {abs(a_cf):.4g} 1/s², error {err_a:.2e}; |F_tyre/z_r| = {abs(f_cf):.4g} N/m, "
          f"error {err_f:.2e}")
    assert np.array_equal(o["z_r"], u)  # the held height
    # Measured at most 3.1e-6 (10 and 15 Hz) without the absorber's inertia,
    # 2.3e-4 (15 Hz) with 50 kg: through the inertia the held road's jumps
    # kick the body too, and the staircase's error reaches a_body.
    assert err_a < (6.2e-6 if m_absorber == 0 else 4.6e-4)
    assert err_f < 9.3e-5  # measured at most 4.65e-5 (0.5 Hz: the sawtooth)


@pytest.mark.parametrize("m_absorber", [0.0, 50.0])
@pytest.mark.parametrize("f", FREQUENCIES)
def test_frequency_response_from_the_absorber_force(f, m_absorber):
    """a_body and F_tyre per unit absorber force against the closed forms,
    with and without the absorber's inertia in the suspension; steps of a
    thousandth of the period."""
    p, w, force = {**CAR, "m_absorber": m_absorber}, 2 * np.pi * f, 500.0
    mid, end, _, o = sine_response(p, f, "force", 1e-3 / f, amplitude=force)
    _, (a_cf, f_cf) = transfer(p, w)
    err_a = abs(phasor(mid, o["a_body"], w) / force / a_cf - 1)
    err_f = abs(phasor(end, o["F_tyre"], w) / force / f_cf - 1)
    print(f"{f} Hz, m_absorber {m_absorber} kg: |a_body/F| = {abs(a_cf):.4g} 1/kg, error {err_a:.2e}; "
          f"|F_tyre/F| = {abs(f_cf):.4g}, error {err_f:.2e}")
    # Measured at most 3.41e-5 (a_body at 10 Hz, beside its zero at
    # √(k_t/m_u) = 9.7 Hz) and 1.84e-5 (F_tyre at 0.5 Hz).
    assert err_a < 6.8e-5
    assert err_f < 3.7e-5


# ----------------------------------------------------------------- reference runs
def reference(p: dict, z0: float, z: np.ndarray, force: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The continuous equations on the staircase road, integrated by
    scipy's DOP853 at rtol 1e-12 over each step with its inputs held; at
    each step's start the road's jump gives the tyre damper's impulse. The
    first step takes the absorber at rest (F = F_static). Rows: z_body,
    z_wheel, v_body, v_wheel, F_tyre, travel, v_piston at each step's end."""
    mass = np.array([[p["m_s"] + p["m_absorber"], -p["m_absorber"]], [-p["m_absorber"], p["m_u"] + p["m_absorber"]]])
    inverse = np.linalg.inv(mass)

    def rates(_, y, z_held, f):
        z_s, z_u, v_s, v_u = y
        suspension = p["k_s"] * (z_s - z_u) + p["c_p"] * (v_s - v_u) + f
        tyre = p["k_t"] * (z_u - z_held) + p["c_t"] * v_u
        return [v_s, v_u, *(inverse @ [-suspension, suspension - tyre])]

    y, before, rows = np.array([z0, z0, 0.0, 0.0]), z0, []
    for k, (z_k, h_k) in enumerate(zip(z, h)):
        y[2:] += inverse @ [0.0, p["c_t"] * (z_k - before)]
        f = 0.0 if k == 0 else force[k] - p["F_static"]
        y = solve_ivp(rates, (0.0, h_k), y, method="DOP853", rtol=1e-12, atol=1e-15, args=(z_k, f)).y[:, -1]
        rows.append([*y, -(p["k_t"] * (y[1] - z_k) + p["c_t"] * y[3]), y[0] - y[1], y[2] - y[3]])
        before = z_k
    return np.array(rows)


@pytest.mark.parametrize("p", [{**CAR, "c_p": 800.0, "m_absorber": 60.0, "F_static": -300.0},
                               {**CAR, "k_s": 9669.37, "m_s": 95.675, "m_u": 18.0, "k_t": 130_000.0, "c_t": 100.0,
                                "c_p": 1500.0, "m_absorber": 119.0, "F_static": 0.0}], ids=["002", "twizy"])
def test_held_road_input_is_the_continuous_equations_on_a_staircase(p):
    """A road of two sines and noise, held over steps of 2, 5 and 7 ms in
    turn, and a random absorber force with a preload, from a road held at
    10 mm at initialisation: the FMU against `reference`."""
    rng = np.random.default_rng(7)
    h = np.resize([2e-3, 5e-3, 7e-3], 300)
    t = np.concatenate([[0.0], np.cumsum(h)[:-1]])
    z = 0.02 * np.sin(2 * np.pi * 1.5 * t) + 0.01 * np.sin(2 * np.pi * 7 * t + 1) + 0.003 * rng.standard_normal(len(t))
    force = p["F_static"] + 400.0 * rng.standard_normal(len(t))
    c = car(p, z0=0.01)
    got = np.array([list(c._step((z_k, f_k), h_k)) for z_k, f_k, h_k in zip(z, force, h)])
    c.free()
    ref = reference(p, 0.01, z, force, h)
    err = np.abs(got[:, :7] - ref).max(axis=0) / np.abs(ref).max(axis=0)
    print("max error over the peak:", ", ".join(f"{name} {e:.1e}" for name, e in zip(OUTPUTS, err)))
    assert err.max() < 1e-12  # measured at most 5.0e-13
    assert np.array_equal(got[:, 8], z)  # z_r: the held height
    assert np.abs(ref[:, 6]).max() > 0.05  # the road and the force moved the suspension
