"""The step an SSP master needs: each absorber on the paper 002 quarter car,
coupled as an SSP master couples it (Jacobi: the absorber's force reaches
the car one step late) at steps from 1 ms down to 10 µs, against the same
system coupled Gauss–Seidel at 10 µs, on one road: examples/road.py's
profile of distance, the same heights at every step (class C, 60 km/h,
seed 0, 5 s), each absorber's default load, the pneumatic's receiver from
ambient as in examples/quarter_car.py, the rigid inertias carried by the
car (examples/cosim.py).

Prints, per absorber and step, the relative error of the mean harvested
power after the first second and of the RMS body acceleration. The vehicle
is advanced exactly, so every error is the coupling's; it is first order
in the step once the step is below the coupled system's stability limit.

    python examples/coupling_study.py [--absorber ID ...] [--seconds 5]
"""
from __future__ import annotations

import argparse
import math

from fmpy.fmi1 import FMICallException

import cosim
import road
import vehicles
from quarter_car import ROAD_START

#: Jacobi steps of the study [s], coarse to fine.
STEPS = (1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5)
#: The reference: Gauss–Seidel at this step [s].
REFERENCE = 1e-5


def run(identifier: str, h: float, coupling: str, seconds: float) -> dict | None:
    """Mean harvested power [W] and RMS body acceleration [m/s²] after the
    first second; None if the coupled system diverges."""
    z = road.profile(road.roughness("C"), road.kmh(60.0), seconds, h, 0)
    ab = cosim.Absorber(identifier, ROAD_START.get(identifier))
    try:
        s = cosim.simulate(vehicles.quarter_car("002"), [ab], z[None, :], h, coupling=coupling).summary()
    except (FloatingPointError, FMICallException):
        return None  # diverged: non-finite, or a velocity the absorber refuses as outside its range
    finally:
        ab.free()
    if not all(math.isfinite(x) for x in s.values()):
        return None
    return {"P_elec": s["P_elec_W"], "acc_rms": s["acc_rms_mps2"]}


def study(identifier: str, seconds: float = 5.0, steps=STEPS) -> dict:
    """{"reference": run at REFERENCE (Gauss–Seidel), h: {quantity: relative
    error} or None (diverged), for h in `steps` (Jacobi)}."""
    ref = run(identifier, REFERENCE, "gauss-seidel", seconds)
    out = {"reference": ref}
    for h in steps:
        r = run(identifier, h, "jacobi", seconds)
        out[h] = None if r is None else {k: r[k] / ref[k] - 1.0 for k in ref}
    return out


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--absorber", nargs="*", default=None, help="identifiers (default: every absorber in dist/)")
    ap.add_argument("--seconds", type=float, default=5.0)
    a = ap.parse_args(argv)
    results = {}
    print("| absorber | reference P_elec [W] | " + " | ".join(f"{h * 1e3:g} ms" for h in STEPS) + " |")
    print("|---|---|" + "---|" * len(STEPS))
    for identifier in a.absorber or cosim.available():
        r = results[identifier] = study(identifier, a.seconds)
        cells = ["diverges" if r[h] is None else f"{100 * r[h]['P_elec']:+.2g} % ({100 * r[h]['acc_rms']:+.2g} %)"
                 for h in STEPS]
        print(f"| {identifier} | {r['reference']['P_elec']:.4g} | " + " | ".join(cells) + " |")
    print("each cell: error of the mean harvested power (of the RMS body acceleration), Jacobi at that step "
          f"against Gauss–Seidel at {REFERENCE * 1e6:g} µs")
    return results


if __name__ == "__main__":
    main()
