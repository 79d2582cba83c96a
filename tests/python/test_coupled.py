"""The strongly coupled Model Exchange host (examples/me_host.py: the
QuarterCar and an absorber as one state vector, BDF at rtol 1e-8, the
connections solved inside every right-hand side) against the limit of
co-simulation: the same system as its SSP package (dist/ssp), its two
FMUs exchanged once per step (Jacobi) at 10 µs and 20 µs, Richardson's
2·E(10 µs) − E(20 µs), which removes Jacobi's first-order error. A 40 µs
run checks that premise: the differences E(40) − E(20) and E(20) − E(10)
halve with h.

The host's harvested energy over 3 s of a class C road agrees with that
limit to a few 1e-6 (AGREE) whatever the interval at which it records its outputs
(1 ms, 10 ms): it steps by its error control, not by the output grid.

The co-simulation runs in a process of its own (tests/python/cs_pair.py:
525 000 steps of the pair per package, about 6 s each), started
when the first test needs it, while the host runs here.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from support import DIST

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import me_host  # noqa: E402

ABSORBERS = ["RackPinionEHSA", "BallScrewEHSA", "CableEHSA", "HydraulicEHSA", "PneumaticEHSA"]
SECONDS, RTOL = 3.0, 1e-8
#: |E_elec(ME) / limit − 1| allowed over the 3 s, twice what is measured
#: (rack 1.8e-6, ball 3.2e-6, cable 7.9e-6, hydraulic 1.4e-7, pneumatic
#: 8.1e-7; the same at both output intervals).
AGREE = {"RackPinionEHSA": 3.7e-6, "BallScrewEHSA": 6.4e-6, "CableEHSA": 1.6e-5, "HydraulicEHSA": 2.9e-7,
         "PneumaticEHSA": 1.6e-6}
STEPS = (10e-6, 20e-6, 40e-6)


def ssp(identifier: str) -> Path:
    return DIST / "ssp" / f"{identifier.removesuffix('EHSA')}QuarterCar.ssp"


class Limits:
    """The co-simulation runs of every package, one JSON line each, read
    as the tests ask for them."""

    def __init__(self):
        packages = [str(ssp(a)) for a in ABSORBERS]
        self.proc = subprocess.Popen([sys.executable, str(Path(__file__).with_name("cs_pair.py")), str(SECONDS),
                                      *map(str, STEPS), "--", *packages], stdout=subprocess.PIPE, text=True)
        self.done: dict[str, dict] = {}

    def of(self, identifier: str) -> dict:
        while ssp(identifier).name not in self.done:
            line = self.proc.stdout.readline()
            assert line, f"cs_pair.py ended (exit {self.proc.wait()}) before {identifier}"
            run = json.loads(line)
            self.done[run["ssp"]] = run
        return self.done[ssp(identifier).name]


@pytest.fixture(scope="module")
def limits():
    runs = Limits()
    yield runs
    runs.proc.kill()
    runs.proc.wait()


@pytest.mark.parametrize("output_interval", [1e-3, 1e-2], ids=["1ms", "10ms"])
@pytest.mark.parametrize("identifier", ABSORBERS)
def test_the_coupled_model_exchange_pair_reaches_the_co_simulation_limit(identifier, output_interval, limits):
    res = me_host.simulate(identifier, duration=SECONDS, rtol=RTOL, output_interval=output_interval, road_class="C")
    assert res["time"][-1] == pytest.approx(SECONDS) and len(res["time"]) == round(SECONDS / output_interval) + 1
    cs = limits.of(identifier)
    e10, e20, e40 = cs["E_elec"]
    ratio = (e40 - e20) / (e20 - e10)
    # 1.95 to 2.11 measured.
    assert 1.8 < ratio < 2.2, f"Jacobi's error is not first order in h here: ratio {ratio}, E = {cs['E_elec']}"
    limit = 2 * e10 - e20
    me = res["E_elec"][-1]
    assert abs(me - limit) <= AGREE[identifier] * abs(limit), f"ME {me} J, CS limit {limit} J: {(me - limit) / limit:.2e}"
