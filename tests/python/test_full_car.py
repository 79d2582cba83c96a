"""The FullCar FMU against oracles that share nothing with its code: the
7-DOF car's matrices made here from its energies, written corner by corner
in physical terms (Lagrange's equations of a quadratic kinetic energy,
potential and dissipation), scipy's generalised eigenproblem for its modes,
the closed-form frequency response (K − ω²M + iωC)⁻¹·f, scipy's DOP853 on
the continuous equations, two QuarterCar FMUs for a car driven alike on
both sides, the lever rule for its statics, and the Python vehicle of
examples/cosim.py on examples/road.py's road.

Coordinates q = (z, θ, φ, z_FL, z_FR, z_RL, z_RR): body heave [m] up, pitch
θ [rad] nose up, roll φ [rad] left side up, wheel heights [m] up, from the
static equilibrium. Corner i sits at (x_i, y_i) from the centre of gravity
(x forward, y left); its body point rises z + x_i·θ + y_i·φ, and its travel
is that less its wheel's height (> 0 extension). The absorber's force F_i
(> 0 in tension) does the work −F_i·δtravel_i; its rigid inertia m_a,i
moves with the travel; an anti-roll bar is a spring on the difference of
an axle's two travels."""
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import eigh, solve

from me_support import ME

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import cosim  # noqa: E402
import road  # noqa: E402
import vehicles  # noqa: E402

pytestmark = pytest.mark.skipif(not (cosim.DIST / "FullCar.fmu").exists(), reason="FullCar.fmu not built")

CORNERS = ("FL", "FR", "RL", "RR")
G = 9.81
#: Paper 003's Ford Focus (dist/vehicles.json) with absorber inertias that
#: differ front and rear, anti-roll bars and passive dampers.
FOCUS = {**{k: v for k, v in vehicles.presets()["full_cars"]["focus"].items() if k not in ("label", "source", "assumed")}}
CAR = dict(m_body=FOCUS["m_body"], I_pitch=FOCUS["I_pitch"], I_roll=FOCUS["I_roll"], a=FOCUS["a"], b=FOCUS["b"],
           track_front=FOCUS["track"][0], track_rear=FOCUS["track"][1], m_u_front=FOCUS["m_u"][0], m_u_rear=FOCUS["m_u"][1],
           k_s_front=FOCUS["k_s"][0], k_s_rear=FOCUS["k_s"][1], k_t=FOCUS["k_t"], c_t=FOCUS["c_t"],
           c_p_front=1800.0, c_p_rear=1400.0, k_arb_front=9000.0, k_arb_rear=4000.0,
           m_absorber_FL=60.0, m_absorber_FR=60.0, m_absorber_RL=35.0, m_absorber_RR=35.0)
STATES = ("z_body", "pitch", "roll", *(f"z_wheel_{c}" for c in CORNERS),
          "v_body", "w_pitch", "w_roll", *(f"v_wheel_{c}" for c in CORNERS))


# ----------------------------------------------------------------- the oracle
def positions(p: dict) -> list[tuple[float, float]]:
    tf, tr = p["track_front"], p["track_rear"]
    return [(p["a"], tf / 2), (p["a"], -tf / 2), (-p["b"], tr / 2), (-p["b"], -tr / 2)]


def travel(p: dict, q, i: int) -> float:
    x, y = positions(p)[i]
    return q[0] + x * q[1] + y * q[2] - q[3 + i]


def per_corner(p: dict, name: str, i: int) -> float:
    return p[f"{name}_front"] if i < 2 else p[f"{name}_rear"]


def kinetic(p: dict, qd) -> float:
    body = 0.5 * (p["m_body"] * qd[0] ** 2 + p["I_pitch"] * qd[1] ** 2 + p["I_roll"] * qd[2] ** 2)
    wheels = sum(0.5 * per_corner(p, "m_u", i) * qd[3 + i] ** 2 for i in range(4))
    absorbers = sum(0.5 * p[f"m_absorber_{c}"] * travel(p, qd, i) ** 2 for i, c in enumerate(CORNERS))
    return body + wheels + absorbers


def potential(p: dict, q) -> float:
    """Springs and tyres on a level road at 0 (gravity is in the origin)."""
    s = [travel(p, q, i) for i in range(4)]
    springs = sum(0.5 * per_corner(p, "k_s", i) * s[i] ** 2 for i in range(4))
    tyres = sum(0.5 * p["k_t"] * q[3 + i] ** 2 for i in range(4))
    bars = 0.5 * p["k_arb_front"] * (s[0] - s[1]) ** 2 + 0.5 * p["k_arb_rear"] * (s[2] - s[3]) ** 2
    return springs + tyres + bars


def dissipation(p: dict, qd) -> float:
    return sum(0.5 * per_corner(p, "c_p", i) * travel(p, qd, i) ** 2 + 0.5 * p["c_t"] * qd[3 + i] ** 2 for i in range(4))


def form(energy) -> np.ndarray:
    """The matrix X of a quadratic form energy(q) = ½·qᵀ·X·q, from its values
    at the unit vectors and their pairwise sums."""
    e = np.eye(7)
    X = np.array([[energy(e[i] + e[j]) - energy(e[i]) - energy(e[j]) for j in range(7)] for i in range(7)])
    return X + np.diag([2 * energy(e[i]) for i in range(7)]) - np.diag(np.diag(X))


def matrices(p: dict):
    """M, C, K and the generalised forces of unit inputs: per corner the
    absorber force (−∂travel_i/∂q), the road height (k_t on wheel i) and
    the road rate (c_t on wheel i)."""
    M, C, K = (form(lambda v, f=f: f(p, v)) for f in (kinetic, dissipation, potential))
    e = np.eye(7)
    force = np.array([[-travel(p, e[k], i) for i in range(4)] for k in range(7)])
    height = p["k_t"] * e[:, 3:]
    rate = p["c_t"] * e[:, 3:]
    return M, C, K, force, height, rate


def first_order(p: dict):
    """ẋ = A·x + B·u for x = (q, q̇), u = (F, z_r, ż_r) per corner."""
    M, C, K, force, height, rate = matrices(p)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((7, 7)), np.eye(7)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((7, 12)), Minv @ np.hstack([force, height, rate])])
    return A, B


# ----------------------------------------------------------------- the FMU's linearisation
def linearised(p: dict, road_input: bool = False):
    """The FMU's own equations through Model Exchange, column by column:
    (A, B_F) with A from unit states and B_F from unit absorber forces; with
    `road_input` (c_t must be 0 there) also B_z from unit road heights."""
    me = ME("FullCar", {**p, "road_input": road_input, "G_q": 0.0})
    try:
        assert me.states_names == list(STATES)
        me.set_time(0.0)
        A = np.empty((14, 14))
        for k in range(14):
            me.set_states(np.eye(14)[k])
            A[:, k] = me.derivatives()
        me.set_states(np.zeros(14))
        columns = []
        for inputs in ([f"F_{c}" for c in CORNERS], [f"z_road_{c}" for c in CORNERS] if road_input else []):
            for name in inputs:
                me.set(**{name: 1.0})
                columns.append(me.derivatives())
                me.set(**{name: 0.0})
        return A, np.array(columns).T
    finally:
        me.free()


def rel_err(got, expected) -> float:
    return float(np.max(np.abs(got - expected)) / np.max(np.abs(expected)))


# ----------------------------------------------------------------- modes
def body_modes(p: dict):
    """The oracle's undamped modes: frequencies [Hz] ascending and, for the
    three body modes (the lowest three), which of heave, pitch and roll
    each is (the largest of z, θ·L/2, φ·t/2 in its shape)."""
    M, _, K, *_ = matrices(p)
    w2, shapes = eigh(K, M)
    f = np.sqrt(w2) / (2 * np.pi)
    half = np.array([1.0, (p["a"] + p["b"]) / 2, p["track_front"] / 2])
    names = [("heave", "pitch", "roll")[int(np.argmax(np.abs(shapes[:3, k]) * half))] for k in range(3)]
    return f, names


@pytest.mark.parametrize("preset", ["002", "twizy", "focus"])
@pytest.mark.parametrize("extras", [False, True], ids=["bare", "inertias_and_bars"])
def test_natural_frequencies_are_those_of_the_energies(preset, extras):
    """Undamped (c_p = c_t = 0): the eigenvalues of the FMU's linearised
    equations are ±i·2π·f for the seven roots of det(K − ω²M) = 0, with the
    absorbers' inertias and anti-roll bars or without, for every preset."""
    c = vehicles.presets()["full_cars"][preset]
    p = dict(m_body=c["m_body"], I_pitch=c["I_pitch"], I_roll=c["I_roll"], a=c["a"], b=c["b"], track_front=c["track"][0],
             track_rear=c["track"][1], m_u_front=c["m_u"][0], m_u_rear=c["m_u"][1], k_s_front=c["k_s"][0],
             k_s_rear=c["k_s"][1], k_t=c["k_t"], c_t=0.0, c_p_front=0.0, c_p_rear=0.0,
             k_arb_front=0.0, k_arb_rear=0.0, **{f"m_absorber_{k}": 0.0 for k in CORNERS})
    if extras:
        p.update({k: CAR[k] for k in CAR if k.startswith(("m_absorber", "k_arb"))})
    f, names = body_modes(p)
    A, _ = linearised(p)
    lam = np.linalg.eigvals(A)
    got = np.sort(np.abs(lam.imag[lam.imag > 0])) / (2 * np.pi)
    err = np.max(np.abs(got - f) / f)
    print(f"{preset}{' with inertias and bars' if extras else ''}: body {dict(zip(names, np.round(f[:3], 4)))} Hz, "
          f"wheels {np.round(f[3:], 3)} Hz; max error {err:.2e}; max |Re λ| {np.max(np.abs(lam.real)):.1e}")
    if np.min(np.diff(f[:3])) > 1e-3:  # distinct body modes (paper 002's bare car has one triple)
        assert sorted(names) == ["heave", "pitch", "roll"]
    assert np.max(np.abs(lam.real)) < 1e-9 * np.max(np.abs(lam))  # undamped: no decay
    assert err < 1e-13  # measured at most 6.0e-15


def test_the_equations_are_lagrange_s():
    """The FMU's linearised equations, every column, against A and B of
    the energies: the focus with inertias, bars and dampers (the road's
    columns with c_t = 0, where Model Exchange takes a road input)."""
    A, B = first_order(CAR)
    A_fmu, B_f = linearised(CAR)
    assert rel_err(A_fmu, A) < 1e-14 and rel_err(B_f, B[:, :4]) < 1e-14
    no_tyre_damper = {**CAR, "c_t": 0.0}
    A, B = first_order(no_tyre_damper)
    A_fmu, B_fz = linearised(no_tyre_damper, road_input=True)
    print(f"A: {rel_err(A_fmu, A):.1e}, B_F: {rel_err(B_fz[:, :4], B[:, :4]):.1e}, B_z: {rel_err(B_fz[:, 4:], B[:, 4:8]):.1e}")
    assert rel_err(A_fmu, A) < 1e-14 and rel_err(B_fz, B[:, :8]) < 1e-14  # measured at most 3e-16


# ----------------------------------------------------------------- transfer functions
FREQUENCIES = np.array([0.3, 1.0, 1.4, 2.0, 5.0, 9.0, 12.0, 30.0])  # Hz: through the body modes and the wheel hops


def closed_form(p: dict, inputs: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Heave and pitch per unit input, (K − ω²M + iωC)⁻¹·(generalised force)."""
    M, C, K, *_ = matrices(p)
    out = []
    for w in 2 * np.pi * f:
        q = np.linalg.solve(K - w * w * M + 1j * w * C, inputs(w))
        out.append(q[:2])
    return np.array(out)


def fmu_response(A: np.ndarray, b: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Heave and pitch of the FMU's linearisation ẋ = A·x + b·u per unit u:
    the first two rows of (iωI − A)⁻¹·b (scipy.linalg.solve)."""
    return np.array([solve(2j * np.pi * fk * np.eye(14) - A, b.astype(complex))[:2] for fk in f])


def test_heave_and_pitch_transfer_functions():
    """The body's heave and pitch from the road under both front wheels
    (c_t = 0: the road's rate enters no equation) and from a pair of front
    absorber forces, the FMU's linearisation through scipy against the
    closed form, 0.3 to 30 Hz."""
    _, _, _, force, height, _ = matrices(CAR)
    A_fmu, B_f = linearised(CAR)
    from_force = closed_form(CAR, lambda w: force[:, 0] + force[:, 1], FREQUENCIES)
    got_force = fmu_response(A_fmu, B_f[:, 0] + B_f[:, 1], FREQUENCIES)
    p = {**CAR, "c_t": 0.0}
    _, _, _, _, height, _ = matrices(p)
    A_fmu, B_fz = linearised(p, road_input=True)
    from_road = closed_form(p, lambda w: height[:, 0] + height[:, 1], FREQUENCIES)
    got_road = fmu_response(A_fmu, B_fz[:, 4] + B_fz[:, 5], FREQUENCIES)
    err = [np.max(np.abs(g - e) / np.abs(e)) for g, e in ((got_force, from_force), (got_road, from_road))]
    print(f"|heave/z_front| at 1.4 Hz {abs(from_road[2, 0]):.3f}, |pitch/z_front| {abs(from_road[2, 1]):.3f} rad/m; "
          f"max error from the force {err[0]:.1e}, from the road {err[1]:.1e}")
    assert max(err) < 2e-12  # measured at most 3e-13


# ----------------------------------------------------------------- Co-Simulation against DOP853
def car_cs(p: dict, z0=(0.0, 0.0, 0.0, 0.0)) -> cosim.Instance:
    inputs = [n for c in CORNERS for n in (f"F_{c}", f"z_road_{c}")]
    start = {**p, "road_input": True, **{f"z_road_{c}": z for c, z in zip(CORNERS, z0)}}
    outputs = (*STATES, *(f"travel_{c}" for c in CORNERS), *(f"F_tyre_{c}" for c in CORNERS), "a_heave", "a_pitch", "a_roll")
    return cosim.Instance(cosim.DIST / "FullCar.fmu", start, inputs, outputs, "car")


def reference(p: dict, z0, z: np.ndarray, force: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The continuous equations on the staircase roads, DOP853 at rtol
    1e-12 over each step with its inputs held; at each step's start a
    road's jump Δz gives its tyre damper's impulse c_t·Δz. The car starts
    at rest on the heights z0, and its first step takes the absorbers at
    rest. Rows: the 14 states at each step's end."""
    M, C, K, fmat, height, rate = matrices(p)
    Minv = np.linalg.inv(M)
    q0 = np.linalg.solve(K, height @ np.asarray(z0))
    y, before, rows = np.concatenate([q0, np.zeros(7)]), np.asarray(z0), []
    for k, (z_k, h_k) in enumerate(zip(z, h)):
        y[7:] += Minv @ rate @ (z_k - before)
        f = np.zeros(4) if k == 0 else force[k] - np.array([p.get(f"F_static_{c}", 0.0) for c in CORNERS])
        load = fmat @ f + height @ z_k

        def rates(_, x):
            return np.concatenate([x[7:], Minv @ (load - K @ x[:7] - C @ x[7:])])

        y = solve_ivp(rates, (0.0, h_k), y, method="DOP853", rtol=1e-12, atol=1e-15).y[:, -1]
        rows.append(y.copy())
        before = z_k
    return np.array(rows)


def test_held_roads_and_forces_are_the_continuous_equations_on_a_staircase():
    """Four roads of sines and noise held over steps of 2, 5 and 7 ms in
    turn, random absorber forces with preloads, from roads held at other
    heights at initialisation: the FMU's states against `reference`."""
    rng = np.random.default_rng(11)
    p = {**CAR, **{f"F_static_{c}": x for c, x in zip(CORNERS, (-300.0, -300.0, 120.0, 40.0))}}
    h = np.resize([2e-3, 5e-3, 7e-3], 240)
    t = np.concatenate([[0.0], np.cumsum(h)[:-1]])
    phases = np.array([0.0, 1.0, 2.0, 3.0])
    z = (0.02 * np.sin(2 * np.pi * 1.3 * t[:, None] + phases) + 0.008 * np.sin(2 * np.pi * 8 * t[:, None] - phases)
         + 0.002 * rng.standard_normal((len(t), 4)))
    force = np.array([p[f"F_static_{c}"] for c in CORNERS]) + 500.0 * rng.standard_normal((len(t), 4))
    z0 = (0.01, -0.005, 0.0, 0.012)
    c = car_cs(p, z0)
    got = np.array([list(c._step(tuple(x for pair in zip(f_k, z_k) for x in pair), h_k))[:14] for f_k, z_k, h_k in zip(force, z, h)])
    c.free()
    ref = reference(p, z0, z, force, h)
    err = np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)
    print("max error over the peak:", ", ".join(f"{n} {e:.1e}" for n, e in zip(STATES, err)))
    assert err.max() < 1e-11  # measured at most 1.2e-12
    assert np.abs(ref[:, 2]).max() > 1e-3  # the roads and forces rolled the body


# ----------------------------------------------------------------- two quarter cars
def test_a_car_driven_alike_on_both_sides_is_two_quarter_cars():
    """Roads the same under left and right, forces the same on both sides,
    I_pitch = m·a·b (the body's mass at the axles): heave and pitch part
    into a front and a rear quarter car, each the QuarterCar FMU with its
    share of the body (m·b/(2L) and m·a/(2L)) and its corner's spring,
    damper and absorber; the body does not roll."""
    L = CAR["a"] + CAR["b"]
    p = {**CAR, "I_pitch": CAR["m_body"] * CAR["a"] * CAR["b"], "F_static_FL": -200.0, "F_static_FR": -200.0}
    quarter = {axle: cosim.Instance(cosim.DIST / "QuarterCar.fmu",
                                    dict(m_s=p["m_body"] * (p["b"] if axle == "front" else p["a"]) / (2 * L),
                                         m_u=p[f"m_u_{axle}"], k_s=p[f"k_s_{axle}"], k_t=p["k_t"], c_t=p["c_t"],
                                         c_p=p[f"c_p_{axle}"], m_absorber=p[f"m_absorber_{'FL' if axle == 'front' else 'RL'}"],
                                         F_static=-200.0 if axle == "front" else 0.0, road_input=True),
                                    ("F_absorber", "z_road"), ("z_body", "z_wheel", "v_body", "v_wheel", "travel", "F_tyre"), axle)
               for axle in ("front", "rear")}
    full = car_cs(p)
    rng = np.random.default_rng(5)
    h, n = 1e-3, 2000
    t = h * np.arange(n)
    zf, zr = 0.02 * np.sin(7 * t) + 0.004 * rng.standard_normal(n), 0.015 * np.sin(5 * t + 1)
    ff, fr = -200.0 + 400 * rng.standard_normal(n), 300 * np.cos(17 * t)
    worst, peak, roll = 0.0, 0.0, 0.0
    for k in range(n):
        o = dict(zip(full.outputs, full._step((ff[k], zf[k], ff[k], zf[k], fr[k], zr[k], fr[k], zr[k]), h)))
        front = dict(zip(quarter["front"].outputs, quarter["front"]._step((ff[k], zf[k]), h)))
        rear = dict(zip(quarter["rear"].outputs, quarter["rear"]._step((fr[k], zr[k]), h)))
        pairs = [(o["z_body"] + p["a"] * o["pitch"], front["z_body"]), (o["z_body"] - p["b"] * o["pitch"], rear["z_body"]),
                 (o["z_wheel_FR"], front["z_wheel"]), (o["z_wheel_RL"], rear["z_wheel"]),
                 (o["travel_FL"], front["travel"]), (o["travel_RR"], rear["travel"]),
                 (o["F_tyre_FR"] / 1e4, front["F_tyre"] / 1e4), (o["F_tyre_RL"] / 1e4, rear["F_tyre"] / 1e4)]
        for x, y in pairs:
            worst, peak = max(worst, abs(x - y)), max(peak, abs(y))
        roll = max(roll, abs(o["roll"]), abs(o["z_wheel_FL"] - o["z_wheel_FR"]))
    for c in (full, *quarter.values()):
        c.free()
    print(f"worst difference {worst:.2e} of {peak:.3g}; roll and left-right difference at most {roll:.1e}")
    assert worst <= 1e-10 * peak  # measured 2.8e-13 of 0.336
    assert roll < 1e-12  # measured 3.6e-15 (rounding)


# ----------------------------------------------------------------- statics
def test_static_equilibrium_under_gravity_is_the_lever_rule():
    """Loaded by gravity (each mass's weight as a force: on z and on the
    wheels), the FMU's equations stand still where the tyres carry the
    whole weight, split between the axles by the lever rule (front
    m·g·b/L plus its wheels), left and right alike. The absorbers' rest
    forces act inside the corners: with them the tyres still carry the
    weight with the same moments about the centre of gravity; only the
    split between the diagonals, which four supports leave to the
    stiffnesses, moves."""
    A, B_f = linearised(CAR)
    M, *_ = matrices(CAR)
    weights = -G * np.array([CAR["m_body"], 0.0, 0.0, CAR["m_u_front"], CAR["m_u_front"], CAR["m_u_rear"], CAR["m_u_rear"]])
    x = np.array([x for x, _ in positions(CAR)])
    y = np.array([y for _, y in positions(CAR)])
    L = CAR["a"] + CAR["b"]
    front = CAR["m_body"] * G * CAR["b"] / L + 2 * CAR["m_u_front"] * G
    rear = CAR["m_body"] * G * CAR["a"] / L + 2 * CAR["m_u_rear"] * G
    lever = np.array([front, front, rear, rear]) / 2
    for preload in (np.zeros(4), np.array([-464.0, -464.0, 150.0, 80.0])):
        # At rest the FMU's accelerations A·(q, 0) + B_F·F vanish against the weights' M⁻¹·W.
        q = np.linalg.solve(-A[7:, :7], np.linalg.solve(M, weights) + B_f[7:] @ preload)
        tyres = -CAR["k_t"] * q[3:]  # each tyre's load [N], > 0 pressing on the road
        print(f"preload {preload}: tyre loads {np.round(tyres, 3)} N, lever rule {np.round(lever, 3)} N")
        assert abs(np.sum(tyres) - np.sum(lever)) < 1e-9 * np.sum(lever)
        assert abs(x @ tyres - x @ lever) < 1e-9 * np.sum(lever) and abs(y @ tyres) < 1e-9 * np.sum(lever)
        if not preload.any():
            assert np.max(np.abs(tyres - lever)) < 1e-9 * np.sum(lever)


def test_at_rest_with_the_rest_forces_the_car_stays_at_its_equilibrium():
    """Each absorber passing its rest force on a level road: the car stays
    at rest, every state 0 to the bit, over 1000 steps."""
    preload = (-464.23, -464.23, 150.0, 35.0)
    p = {**CAR, **{f"F_static_{c}": x for c, x in zip(CORNERS, preload)}}
    c = car_cs(p)
    inputs = tuple(x for f in preload for x in (f, 0.0))
    states = np.array([list(c._step(inputs, 1e-3))[:14] for _ in range(1000)])
    c.free()
    assert np.all(states == 0.0)


def test_a_raised_corner_and_a_pushing_absorber_settle_where_the_oracle_says():
    """On a road raised by δ at one corner the car starts at rest at
    K⁻¹·(k_t·δ on that wheel); an absorber pushing ΔF beyond its rest force
    moves it to K⁻¹·(−ΔF·∂travel/∂q), where the tyre loads cancel (the
    force is inside the car), reached after 20 s with the dampers."""
    M, C, K, force, height, _ = matrices(CAR)
    delta = 0.03
    c = car_cs(CAR, (delta, 0.0, 0.0, 0.0))
    q_road = np.linalg.solve(K, height[:, 0] * delta)
    assert rel_err(np.array(c.get(*STATES[:7])), q_road) < 1e-12
    dF = 500.0
    for _ in range(400):
        out = c._step((dF, delta, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.05)
    q_push = q_road + np.linalg.solve(K, force[:, 0] * dF)
    got = np.array(out[:7])
    tyres = np.array(c.get(*(f"F_tyre_{k}" for k in CORNERS)))
    c.free()
    print(f"settled: max error {rel_err(got, q_push):.1e}; tyre loads {np.round(tyres, 6)} N")
    assert rel_err(got, q_push) < 1e-9
    # At rest the dynamic tyre loads sum to 0: the weight they carry is unchanged.
    assert abs(np.sum(tyres)) < 1e-6 and np.max(np.abs(tyres)) > 10.0


# ----------------------------------------------------------------- the generated road
@pytest.mark.parametrize("kmh", [30, 120])
def test_the_road_under_each_wheel_is_the_same_at_any_step_as_a_function_of_distance(kmh):
    """The generated road under every wheel at the end of each step:
    the same bits at steps of 10 µs, 0.1 ms, 1 ms and 10 ms at the shared
    instants, and road.py's two tracks at the front axle's distance, the
    rears a wheelbase behind (road.vehicle_inputs, exact delay)."""
    u, seconds, seed = kmh / 3.6, 0.2, 7
    seen = {}
    for h in (1e-5, 1e-4, 1e-3, 1e-2):
        c = cosim.Instance(cosim.DIST / "FullCar.fmu", {"speed": u, "road_seed": seed, "G_q": road.roughness("C")},
                           ("F_FL",), tuple(f"z_r_{k}" for k in CORNERS), "car")
        n, every = round(seconds / h), round(1e-2 / h)
        seen[h] = np.array([list(c._step((0.0,), h)) for _ in range(n)])[every - 1::every]
        c.free()
    assert all(np.array_equal(z.view(np.uint64), seen[1e-2].view(np.uint64)) for z in seen.values())
    default = vehicles.presets()["full_cars"]["002"]  # the FMU's defaults
    expected = road.vehicle_inputs(road.roughness("C"), u, seconds, 1e-2, default["a"] + default["b"], seed, delay="exact")
    assert np.max(np.abs(seen[1e-2] - expected[:, 1:].T)) < 1e-15


# ----------------------------------------------------------------- the Python vehicle
def test_the_full_car_fmu_is_the_python_vehicle_open_loop():
    """The FMU against the exact ZOH vehicle of cosim.py (scipy's expm,
    another implementation) on road.py's two tracks with the rears a
    wheelbase behind, random forces, the absorbers' inertias in the mass
    matrix and preloads: the states agree to 1e-10 of their peaks."""
    h, n = 1e-3, 2000
    veh = vehicles.full_car("focus")
    gq, u, seed = road.roughness("D"), road.kmh(80), 3
    inertia = [60.0, 60.0, 35.0, 35.0]
    preload = np.array([-300.0, -300.0, 80.0, 80.0])
    c = FOCUS
    p = dict(m_body=c["m_body"], I_pitch=c["I_pitch"], I_roll=c["I_roll"], a=c["a"], b=c["b"], track_front=c["track"][0],
             track_rear=c["track"][1], m_u_front=c["m_u"][0], m_u_rear=c["m_u"][1], k_s_front=c["k_s"][0],
             k_s_rear=c["k_s"][1], k_t=c["k_t"], c_t=c["c_t"], G_q=gq, speed=u, road_seed=seed,
             **{f"m_absorber_{k}": m for k, m in zip(CORNERS, inertia)}, **{f"F_static_{k}": f for k, f in zip(CORNERS, preload)})
    car = cosim.Instance(cosim.DIST / "FullCar.fmu", p, tuple(f"F_{k}" for k in CORNERS),
                         (*STATES, *(f"z_r_{k}" for k in CORNERS)), "car")
    force = preload + 400.0 * np.random.default_rng(1).standard_normal((n, 4))
    out = np.array([list(car._step(tuple(f), h)) for f in force])
    car.free()
    z = road.vehicle_inputs(gq, u, n * h, h, veh.wheelbase, seed, delay="exact")
    Ad, Bf, Bz, Bzd = cosim.discretise(veh, h, inertia)
    X, ref = cosim.at_rest_on(veh, z[:, 0]), np.empty((n, 14))
    for k in range(n):
        f = np.zeros(4) if k == 0 else force[k] - preload
        X = Ad @ X + Bf @ f + Bz @ (0.5 * (z[:, k] + z[:, k + 1])) + Bzd @ ((z[:, k + 1] - z[:, k]) / h)
        ref[k] = X
    err = np.max(np.abs(out[:, :14] - ref), axis=0) / np.max(np.abs(ref), axis=0)
    print(f"max error over the peak {err.max():.1e}; road {np.max(np.abs(out[:, 14:] - z[:, 1:].T)):.1e} m")
    assert err.max() < 1e-10
    assert np.max(np.abs(out[:, 14:] - z[:, 1:].T)) < 1e-14
    assert np.max(np.abs(ref[:, 2])) > 1e-3  # the road rolled the body
