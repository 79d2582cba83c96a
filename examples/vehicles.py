"""Vehicle presets: a 2-DOF quarter car and a 7-DOF full car.

Quarter car q = [z_s, z_u]; full car q = [z, θ, φ, z_u,FL, z_u,FR, z_u,RL,
z_u,RR] (heave [m] up, pitch θ [rad] nose up, roll φ [rad] left side up).
The absorber sits at the wheel (motion ratio 1, assumed for every preset)
and replaces the passive damper (c_p = 0 unless asked for).

The numbers and their sources are the project's one table of car presets
(src/vehicle/presets.rs), which build-fmu writes to dist/vehicles.json:
"002" is paper 002 Table 1; the Renault Twizy 45 and Ford Focus Mk3 carry
the makers' wheelbases, tracks and curb masses, the rest assumed typical
(paper 003 uses both in a 7-DOF model, but its parameter table, Fig. 12, is
missing from its text).
"""
from __future__ import annotations

import json

import numpy as np

from cosim import DIST, G, Corner, Vehicle


def presets(dist=DIST) -> dict:
    """dist/vehicles.json: {"quarter_cars": {id: {...}}, "cars": {id: {...}}}."""
    path = dist / "vehicles.json"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: build the FMUs first (cargo run --release -p build-fmu)")
    return json.loads(path.read_text())


#: Full-car data by id: total mass [kg] incl. driver, front share of sprung
#: mass, wheelbase [m], tracks [m], unsprung mass per wheel F/R [kg], pitch
#: and roll inertia [kg·m²], ride frequency F/R [Hz], tyre stiffness [N/m].
CARS = presets()["cars"]


def quarter_car(preset: str = "002", passive_damping: float = 0.0, dist=DIST) -> Vehicle:
    """2-DOF quarter car: '002' (paper 002 Table 1), 'twizy', 'focus' (the
    front corner of the full-car presets)."""
    cars = presets(dist)["quarter_cars"]
    if preset not in cars:
        raise ValueError(f"unknown quarter-car preset {preset!r} ({', '.join(cars)})")
    p = cars[preset]
    m_s, m_u, k_s, k_t, c_t = (p[k] for k in ("m_s", "m_u", "k_s", "k_t", "c_t"))
    source = "; ".join(x for x in (p["label"], p["source"], p["assumed"]) if x)
    corner = Corner(c=np.array([1.0, -1.0]), w=np.array([0.0, 1.0]), k_s=k_s, k_t=k_t, c_t=c_t,
                    c_p=passive_damping, static_load=(m_s + m_u) * G)
    info = dict(m_s=m_s, m_u=m_u, k_s=k_s, k_t=k_t, c_t=c_t, c_p=passive_damping)
    return Vehicle(f"quarter car {preset}", np.diag([m_s, m_u]), [corner], source, 0.0, info)


def _corner_sprung(car):
    """Sprung mass carried by one front and one rear corner [kg]."""
    m_s = car["m_total"] - 2 * sum(car["m_u"])
    return m_s * car["front"] / 2, m_s * (1 - car["front"]) / 2


def full_car(preset: str) -> Vehicle:
    """7-DOF full car (corners FL, FR, RL, RR) from CARS[preset]."""
    car = CARS[preset]
    m_f, m_r = _corner_sprung(car)
    m_s = 2 * (m_f + m_r)
    L = car["wheelbase"]
    a = L * (1 - car["front"])            # CG to front axle [m]
    b = L - a
    positions = [(a, car["track"][0] / 2), (a, -car["track"][0] / 2),
                 (-b, car["track"][1] / 2), (-b, -car["track"][1] / 2)]
    corners = []
    for i, (x, y) in enumerate(positions):
        front = i < 2
        m_corner, m_u = (m_f, car["m_u"][0]) if front else (m_r, car["m_u"][1])
        f_ride = car["f_ride"][0 if front else 1]
        c = np.zeros(7)
        c[0], c[1], c[2], c[3 + i] = 1.0, x, y, -1.0   # body point z + x·θ + y·φ minus wheel
        w = np.zeros(7)
        w[3 + i] = 1.0
        corners.append(Corner(c=c, w=w, k_s=(2 * np.pi * f_ride) ** 2 * m_corner, k_t=car["k_t"],
                              c_t=car["c_t"], static_load=(m_corner + m_u) * G))
    mass = np.diag([m_s, car["I_pitch"], car["I_roll"], car["m_u"][0], car["m_u"][0],
                    car["m_u"][1], car["m_u"][1]])
    return Vehicle(car["label"], mass, corners, car["source"], L, dict(car))
