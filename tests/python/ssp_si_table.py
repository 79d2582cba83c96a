"""What every parameter set of the SSP archives should hold, in SI, written
here from the sources in their own units (mm/rev, rpm/V, mH, km/h, ride
frequencies), with the conversions done here and not by build-fmu: a unit
lost in build-fmu's sets makes test_ssp_table.py fail.

Each figure carries the digits it is printed with; `PRINTED` is the
relative precision the comparison allows for a figure converted from a
printed one (69.7 rpm/V is 0.1370 V·s/rad to its three digits, where the
model takes kt's 0.137).
"""
from __future__ import annotations

import math

#: Half a unit in the third printed digit, relative (the papers' motor
#: tables print three digits).
PRINTED = 5e-4

#: Standard atmosphere [Pa]: the hydraulic's gauge precharge is P0 − p_atm.
P_ATM = 101_325.0

# ---------------------------------------------------------------- the cars

#: Paper 002 Table 1 (its passive damper left out; the tyre damping printed
#: "150 N/m" read as N·s/m).
PAPER_002 = {"m_s": 300.0, "m_u": 40.0, "k_s": 15_000.0, "k_t": 150_000.0, "c_t": 150.0}

#: The two cars of paper 003 as the project assumes them: the makers'
#: wheelbase and tracks front and rear [mm] and curb mass, plus a 75 kg
#: driver [kg]; assumed: the front share of the sprung mass, unsprung mass
#: front and rear [kg], pitch and roll inertia [kg·m²], ride frequency front
#: and rear [Hz], tyre stiffness [kN/m] and damping [N·s/m].
CARS = {
    "twizy": {"wheelbase_mm": 1686.0, "tracks_mm": (1094.0, 1080.0), "curb": 450.0, "driver": 75.0, "front": 0.43,
              "m_u": (18.0, 22.0), "I_pitch": 180.0, "I_roll": 60.0, "f_ride": (1.6, 1.6), "k_t_kN": 130.0, "c_t": 100.0},
    "focus": {"wheelbase_mm": 2648.0, "tracks_mm": (1544.0, 1534.0), "curb": 1300.0, "driver": 75.0, "front": 0.60,
              "m_u": (45.0, 40.0), "I_pitch": 1950.0, "I_roll": 450.0, "f_ride": (1.3, 1.45), "k_t_kN": 220.0, "c_t": 100.0},
}
#: Paper 002's quarter car at each corner of an assumed car: wheelbase and
#: track [m], the centre of gravity midway.
PAPER_002_CAR = {"wheelbase": 2.6, "track": 1.5}


def front_corner(car: str) -> dict:
    """A car's front corner as a quarter car: its share of the sprung mass
    (the total less four wheels), the spring that gives the ride frequency
    on it, the tyre in N/m."""
    c = CARS[car]
    sprung = c["curb"] + c["driver"] - 2 * sum(c["m_u"])
    m_s = sprung * c["front"] / 2
    return {"m_s": m_s, "m_u": c["m_u"][0], "k_s": (2 * math.pi * c["f_ride"][0]) ** 2 * m_s,
            "k_t": c["k_t_kN"] * 1e3, "c_t": c["c_t"]}


def full_car(car: str | None) -> dict:
    """A whole car as the FullCar takes it (None: paper 002's). The body is
    the sprung mass; the front axle carries its front share, which puts the
    centre of gravity a = wheelbase·(1 − share) behind it; each corner's
    spring gives its axle's ride frequency on its share of the body."""
    if car is None:
        q, L, t = PAPER_002, PAPER_002_CAR["wheelbase"], PAPER_002_CAR["track"]
        m = 4 * q["m_s"]
        return {"m_body": m, "I_pitch": m * (L / 2) ** 2, "I_roll": m * (t / 2) ** 2, "a": L / 2, "b": L / 2,
                "track_front": t, "track_rear": t, "m_u_front": q["m_u"], "m_u_rear": q["m_u"],
                "k_s_front": q["k_s"], "k_s_rear": q["k_s"], "k_t": q["k_t"], "c_t": q["c_t"]}
    c = CARS[car]
    m = c["curb"] + c["driver"] - 2 * sum(c["m_u"])
    L = c["wheelbase_mm"] * 1e-3
    shares = (c["front"], 1 - c["front"])
    k_s = [(2 * math.pi * f) ** 2 * m * share / 2 for f, share in zip(c["f_ride"], shares)]
    return {"m_body": m, "I_pitch": c["I_pitch"], "I_roll": c["I_roll"], "a": L * (1 - c["front"]), "b": L * c["front"],
            "track_front": c["tracks_mm"][0] * 1e-3, "track_rear": c["tracks_mm"][1] * 1e-3,
            "m_u_front": c["m_u"][0], "m_u_rear": c["m_u"][1], "k_s_front": k_s[0], "k_s_rear": k_s[1],
            "k_t": c["k_t_kN"] * 1e3, "c_t": c["c_t"]}


# ---------------------------------------------------------------- the roads

#: ISO 8608 class means of G_d(n₀), n₀ = 0.1 cycle/m [10⁻⁶ m³].
ISO_8608 = {"A": 16.0, "B": 64.0, "C": 256.0, "D": 1024.0}
#: Set name → (car: None for paper 002's, the road's class, the speed [km/h]).
SETS = {
    "Default": (None, "C", 60.0), "RoadA": (None, "A", 60.0), "RoadB": (None, "B", 60.0), "RoadD": (None, "D", 60.0),
    "CarTwizy": ("twizy", "C", 60.0), "CarFocus": ("focus", "C", 60.0),
    "DesignTwizy": ("twizy", "C", 60.0), "DesignFocus": ("focus", "C", 60.0),
    "Speed30": (None, "C", 30.0), "Speed120": (None, "C", 120.0),
}
#: The absorbers' components of each car FMU, and the suffix of each one's
#: parameters on the car.
CORNERS = {"QuarterCar": {"absorber": ""},
           "FullCar": {"absorber_FL": "_FL", "absorber_FR": "_FR", "absorber_RL": "_RL", "absorber_RR": "_RR"}}

# ---------------------------------------------------------------- the designs

#: Paper 003 Table 1 (Maxon 218010) and Table 6 (Maxon 136210): torque
#: constant [N·m/A], voltage constant 1/k_re [rpm/V], internal resistance
#: [Ω] and inductance [mH], rated/max current [A].
MOTORS = {
    "218010": {"kt": 0.137, "rpm_per_V": 69.7, "R_i": 6.6, "L_mH": 1.7, "I_max": 1.38},
    "136210": {"kt": 0.0263, "rpm_per_V": 364.0, "R_i": 0.143, "L_mH": 0.056, "I_max": 12.5},
}

#: Paper 003 Table 5: transmission factor [mm/rev], external load in
#: compression and extension [Ω], generator. Extension is v > 0, the load
#: the FMUs call R_load; compression is R_load_compression.
TABLE_5 = {
    ("BallScrewEHSA", "focus"): (3.5, 0.6, 1000.0, "136210"),
    ("BallScrewEHSA", "twizy"): (6.0, 3.0, 1300.0, "218010"),
    ("CableEHSA", "focus"): (3.0, 3.0, 0.7, "136210"),
    ("CableEHSA", "twizy"): (6.0, 2.0, 40.0, "218010"),
}


def motor_si(name: str) -> dict:
    m = MOTORS[name]
    return {"kt": m["kt"], "ke": 60.0 / (2 * math.pi * m["rpm_per_V"]), "R_i": m["R_i"], "L": m["L_mH"] * 1e-3,
            "I_max": m["I_max"]}


def design(identifier: str, car: str, start: dict) -> dict:
    """The absorber parameters of a Table 5 design, in SI. The ball screw's
    lead becomes τ [m/rad]; the cable's feed 2π·R_pg/(k_mu·k_pt) per
    generator-pulley turn sets R_pg, with the FMU's own k_mu and k_pt."""
    feed_mm, r_compression, r_extension, motor = TABLE_5[(identifier, car)]
    feed = feed_mm * 1e-3  # m per revolution
    out = {"R_load": r_extension, "R_load_compression": r_compression, **motor_si(motor)}
    if identifier == "BallScrewEHSA":
        out["tau"] = feed / (2 * math.pi)
    else:
        out["R_pg"] = feed * start["k_mu"] * start["k_pt"] / (2 * math.pi)
    return out


# ---------------------------------------------------------------- derived

def inertia(identifier: str, p: dict) -> float:
    """The rigid inertia between the absorber's ends [kg] from its
    parameters: paper 003 eq. (5) for the ball screw, paper 001 eq. (15)
    for the rack-pinion; the others have none the car carries."""
    if identifier == "BallScrewEHSA":
        return (p["J_m"] + p["J_s"]) / (p["eta_bs"] * p["tau"] ** 2)
    if identifier == "RackPinionEHSA":
        r = p["k_g"] / p["G"]
        return (p["J_g"] + p["J_m"] * p["k_g"] ** 2 / p["eta_g"]) / r ** 2 + p["m_rc"]
    return 0.0


def force_at_rest(identifier: str, p: dict) -> float:
    """The absorber's force at rest [N]: the hydraulic's precharge on its
    rod, pushing it out (negative: F is positive in tension)."""
    if identifier == "HydraulicEHSA":
        return -math.pi / 4 * p["d_rod"] ** 2 * (p["P0"] - P_ATM)
    return 0.0


def expected(identifier: str, set_name: str, start: dict, vehicle: str = "QuarterCar") -> dict:
    """Every parameter of the set by its SSP name in the package of the
    absorber on `vehicle` (QuarterCar or FullCar), from the sources above
    and the absorber FMU's start values `start` (name → float or bool) for
    what the set does not change."""
    car, road, kmh = SETS[set_name]
    absorber = {"R_load": start["R_load"]}
    if "start_charged" in start:
        absorber["start_charged"] = False  # the energy must come from the road
    if (identifier, "focus") in TABLE_5:
        # Every set of an absorber with designs lists what its designs
        # change, at the FMU's start values where the set is not a design.
        absorber |= {k: start[k] for k in design(identifier, "focus", start)}
    if set_name.startswith("Design"):
        absorber |= design(identifier, car, start)
    params = {**start, **absorber}
    if vehicle == "QuarterCar":
        chassis = {**(PAPER_002 if car is None else front_corner(car)), "c_p": 0.0}
    else:
        chassis = {**full_car(car), "c_p_front": 0.0, "c_p_rear": 0.0, "k_arb_front": 0.0, "k_arb_rear": 0.0}
    for suffix in CORNERS[vehicle].values():
        chassis |= {f"m_absorber{suffix}": inertia(identifier, params), f"F_static{suffix}": force_at_rest(identifier, params)}
    chassis |= {"road_input": False, "G_q": ISO_8608[road] * 1e-6, "speed": kmh / 3.6, "road_seed": 0.0}
    out = {f"{vehicle}.{k}": v for k, v in chassis.items()}
    for component in CORNERS[vehicle]:
        out |= {f"{component}.{k}": v for k, v in absorber.items()}
    return out
