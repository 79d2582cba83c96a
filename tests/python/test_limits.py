"""Reaching a physical limit (an end stop, the generator's rated speed or
current, cable slip, the accumulator's limit stop, cavitation) is physics,
not a numerical problem: every fmi2DoStep and fmi3DoStep returns OK
(OMSimulator stops at the first step that returns anything else), the
limit's Boolean output holds exactly while the limit does, and one logEvents
message with status OK tells the user, once per instance and kind of limit.

Each drive takes one FMU with its default parameters through its inputs
only, into the limit and out again. `assert_limits(path, drive, run)`
checks a drive on the FMU file `path` with the runner `run` of its FMI
version; the test is parametrised over VERSIONS, FMI 2.0 and FMI 3.0."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

from support import Sim, fmu_path, status_of

OK = 0
# A smooth floor max(y, floor) over width w (src/physics/hydraulics.rs
# smooth_max) gives floor + w·ln 2 where y reaches the floor: below that
# output value the floored quantity is past its limit.
LN2 = math.log(2.0)
CAVITATION_WIDTH = 5e3  # Pa, src/absorber/hydraulic.rs (not a parameter)


@dataclass(frozen=True)
class Limit:
    flag: str  # the Boolean output
    told: str  # a fragment of its one event message
    # Signed distance into the limit from one step's outputs and the
    # parameters (> 0: the limit holds), in the unit of `scale`.
    margin: Callable[[dict, dict], float]
    scale: str | float  # the size of `margin`: a parameter's name or a value


@dataclass(frozen=True)
class Drive:
    name: str
    identifier: str
    velocity: Callable[[float], float]  # v [m/s] over the step from t [s]
    t_end: float  # s
    limits: tuple[Limit, ...]
    outputs: tuple[str, ...]  # the Reals the margins read
    parameters: tuple[str, ...] = ()
    start: dict = field(default_factory=dict)  # other inputs (R_load), from the start
    h: float = 1e-3  # s


@dataclass
class Run:
    parameters: dict
    statuses: list[int]  # of each step's calls (set v, do step), the worst
    flags: np.ndarray  # step × limit
    outputs: list[dict]  # per step
    messages: list[tuple[int, str, str]]  # (status, category, text)


def run_fmi(fmi: int, path: Path, drive: Drive) -> Run:
    """The drive through fmpy's FMI 2.0 or 3.0 co-simulation interface."""
    sim = Sim(path, drive.start, fmi=fmi)
    parameters = dict(zip(drive.parameters, sim.get(*drive.parameters)))
    statuses, flags, outputs = [], [], []
    for _ in range(int(round(drive.t_end / drive.h))):
        t = sim.time
        statuses.append(status_of(lambda: sim.step(drive.h, v=drive.velocity(t))))
        flags.append(sim.get_bool(*(limit.flag for limit in drive.limits)))
        outputs.append(dict(zip(drive.outputs, sim.get(*drive.outputs))))
    sim.free()
    return Run(parameters, statuses, np.array(flags), outputs, sim.messages)


# FMI version: (FMU path of an identifier, runner)
VERSIONS = {
    "2.0": (fmu_path, lambda path, drive: run_fmi(2, path, drive)),
    "3.0": (lambda identifier: fmu_path(identifier, 3), lambda path, drive: run_fmi(3, path, drive)),
}


def pulses(high: float, low: float, period: float) -> Callable[[float], float]:
    """v = high over the first half of each period, low over the second."""
    return lambda t: high if (t % period) < period / 2 else low


def there_and_back(v: float, t_turn: float) -> Callable[[float], float]:
    return lambda t: v if t < t_turn - 1e-9 else -v


END_STOP = Limit("end_stop", "end stop", lambda o, p: abs(o["x"]) - p["stroke"] / 2, "stroke")
OVER_SPEED = Limit("over_speed", "generator speed", lambda o, p: abs(o["omega_gen"]) - p["omega_max"], "omega_max")
OVER_CURRENT = Limit("over_current", "generator current", lambda o, p: abs(o["I_gen"]) - p["I_max"], "I_max")
GAS_LIMIT = Limit("gas_limit", "limit stop",
                  lambda o, p: (0.05 + 0.01 * LN2) * p["V0"] - o["V_gas"], "V0")  # GAS_MIN, GAS_WIDTH of V0
CAVITATION_ROD = Limit("cavitation_rod", "cavitation at the rod end",
                       lambda o, p: CAVITATION_WIDTH * LN2 - o["p_rod"], CAVITATION_WIDTH)
CAVITATION_CAP = Limit("cavitation_cap", "cavitation at the cap end",
                       lambda o, p: CAVITATION_WIDTH * LN2 - o["p_cap"], CAVITATION_WIDTH)
CABLE_SLIP = Limit("cable_slip", "slip", lambda o, p: abs(o["T_pg"]) - p["M_max"], "M_max")

GENERATOR = dict(outputs=("omega_gen", "I_gen"), parameters=("omega_max", "I_max"))
DRIVES = [
    # 0.1 m/s from mid stroke reaches the +50 mm end stop at 0.5 s; back at 1.1 s.
    Drive("pneumatic end stop", "PneumaticEHSA", there_and_back(0.1, 0.8), 1.6, (END_STOP,), ("x",), ("stroke",)),
    # 1.1 m/s · 1257 rad/m = 13 200 rpm > 12 000 rpm; 30 Ω draws 3.6 A > 1.38 A.
    Drive("ball-screw generator limits", "BallScrewEHSA", pulses(1.1, 0.01, 0.02), 0.1, (OVER_SPEED, OVER_CURRENT),
          **GENERATOR, start={"R_load": 30.0}),
    # 1.4 m/s · 1000 rad/m = 13 400 rpm, 1000 Ω keeps the current rated; the jumps of v
    # accelerate the core through the cable, which then passes more than M_max = 17.8 N·m.
    Drive("cable over-speed and slip", "CableEHSA", pulses(1.4, 0.0, 0.1), 0.3, (OVER_SPEED, CABLE_SLIP),
          ("omega_gen", "T_pg"), ("omega_max", "M_max"), start={"R_load": 1000.0}),
    # 0.5 m/s in compression for 2 s: below x = -0.95 V0/A_r = -0.76 m, plus what the
    # compliant volume takes at ~100 MPa, the gas is at its stop; back out by 2.4 s.
    Drive("hydraulic gas limit", "HydraulicEHSA", there_and_back(-0.5, 2.0), 2.6, (GAS_LIMIT,), ("V_gas",), ("V0",),
          start={"R_load": 30.0}),
    # Reversals of ±2 m/s: the rotor overruns the oil flow.
    Drive("hydraulic cavitation at the rod end", "HydraulicEHSA", pulses(2.0, -2.0, 0.1), 0.5, (CAVITATION_ROD,),
          ("p_rod",), start={"R_load": 30.0}),
    # 5 m/s in extension: valve 2 cannot refill the cap end, and the rotor, stopped
    # with the piston, overruns the flow; then at rest.
    Drive("hydraulic cavitation at both ends", "HydraulicEHSA", lambda t: 5.0 if t < 0.05 - 1e-9 else 0.0, 0.1,
          (CAVITATION_CAP, CAVITATION_ROD), ("p_cap", "p_rod"), start={"R_load": 30.0}),
]


def assert_limits(path: Path, drive: Drive, run: Callable[[Path, Drive], Run]):
    r = run(path, drive)
    not_ok = [(k, s) for k, s in enumerate(r.statuses) if s != OK]
    assert not not_ok, f"(step, status) not OK: {not_ok[:5]}; {r.messages}"
    for j, limit in enumerate(drive.limits):
        flag = r.flags[:, j]
        assert flag.any() and not flag.all(), f"{limit.flag}: the drive must reach the limit and leave it"
        for k, outputs in enumerate(r.outputs):
            margin = limit.margin(outputs, r.parameters)
            size = r.parameters[limit.scale] if isinstance(limit.scale, str) else limit.scale
            if abs(margin) > 1e-9 * size:  # not at the limit within rounding
                assert flag[k] == (margin > 0), f"{limit.flag} = {flag[k]} at step {k}, margin {margin}"
    assert all(status == OK for status, _, _ in r.messages), r.messages  # information, not warnings
    events = [m for m in r.messages if m[1] == "logEvents"]
    for limit in drive.limits:
        told = [text for _, _, text in events if limit.told in text]
        assert len(told) == 1, f"{limit.flag}: {len(told)} messages, expected one: {events}"
        assert limit.flag in told[0], told[0]  # the message names the flag to watch
    assert len(events) == len(drive.limits), events  # no other limit reached


@pytest.mark.parametrize("drive", DRIVES, ids=lambda d: d.name)
@pytest.mark.parametrize("standard", VERSIONS)
def test_a_physical_limit_steps_ok_flags_and_is_told_once(standard, drive):
    path_of, run = VERSIONS[standard]
    assert_limits(path_of(drive.identifier), drive, run)
