"""What Model Exchange costs, per absorber, on a class C road at 60 km/h
(docs/speed.md, "Model Exchange"; not part of the test command: it runs the
pairs under callgrind, some minutes):

- CVODE (fmpy's SUNDIALS, BDF with its dense difference-quotient
  Jacobian, root finding on the event indicators) on the QuarterCar and the
  absorber as one Model Exchange system at rtol 1e-6 (examples/me_host.py's
  pair, output every 1 ms): its steps, right-hand sides (one
  fmi2GetDerivatives of each FMU) and Jacobians per simulated second, and
  the right-hand sides the Jacobians take;
- the FMU instructions of one right-hand side (`ehsa-bench rhs` under
  callgrind: SetReal of the drive, SetTime, SetContinuousStates,
  GetDerivatives, at the states of a 0.1 ms co-simulation path of the
  bench's road velocity), the absorber's and the QuarterCar's;
- the FMU instructions per simulated second of the coupled pair two ways:
  the QuarterCar and the absorber as one Model Exchange system
  (examples/me_host.py, scipy's BDF with the FMUs' directional derivatives
  for its Jacobian) at rtol 1e-6, and the SSP package's Co-Simulation pair
  stepped by Jacobi at the packages' 0.1 ms (tests/python/cs_pair.py's
  loop): callgrind counts inside the host's calls into the FMUs (libffi's
  `ffi_call`, which adds its own few dozen instructions a call to both).

    .venv/bin/python bench/me_cost.py [SECONDS]   (default 1 simulated second)

Writes bench/me_cost.json and prints the table of docs/speed.md."""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "tests" / "python"))
ABSORBERS = ["RackPinionEHSA", "BallScrewEHSA", "CableEHSA", "HydraulicEHSA", "PneumaticEHSA"]
RTOL = 1e-6
BENCH = ROOT / "target" / "release" / "ehsa-bench"


def callgrind(argv: list[str], toggle: str) -> int:
    """Instructions executed inside functions named `toggle` by `argv`."""
    with tempfile.NamedTemporaryFile(suffix=".cg") as out:
        subprocess.run(["valgrind", "--tool=callgrind", f"--toggle-collect={toggle}", f"--callgrind-out-file={out.name}", *argv],
                       check=True, capture_output=True)
        totals = [line for line in Path(out.name).read_text().splitlines() if line.startswith("totals:")]
        return int(totals[0].split()[1])


def pair_instructions(absorber: str, seconds: float, interface: str) -> int:
    """FMU instructions of the coupled pair over `seconds`, one process under callgrind."""
    if interface == "me":
        code = (f"from me_host import simulate; simulate({absorber!r}, duration={seconds}, rtol={RTOL}, "
                f"output_interval=1e-3, road_class='C')")
    else:
        ssp = ROOT / "dist" / "ssp" / f"{absorber.replace('EHSA', '')}QuarterCar.ssp"
        code = f"import cs_pair; cs_pair.energy({str(ssp)!r}, {seconds}, 1e-4, tolerance=None)"
    path = f"import sys; sys.path[:0] = [{str(ROOT / 'examples')!r}, {str(ROOT / 'tests' / 'python')!r}]; "
    return callgrind([sys.executable, "-c", path + code], "ffi_call")


def rhs_instructions(identifier: str, n: int = 2000) -> float:
    """FMU instructions of one right-hand side (`ehsa-bench rhs`)."""
    fmu = ROOT / "dist" / f"{identifier}.fmu"
    return callgrind([str(BENCH), "rhs", "--fmu", str(fmu), "--n", str(n), "--input", "iso8608"], "*measured_rhs*") / n


def cvode_pair(absorber: str, seconds: float) -> dict:
    """fmpy's CVODE (BDF, its dense difference-quotient Jacobian, root
    finding on the event indicators) on the coupled pair as one system at
    rtol 1e-6, output every 1 ms: its counters over the run."""
    from ctypes import POINTER, byref, c_int, c_long, c_void_p

    from fmpy.sundials import CVodeSolver
    from fmpy.sundials.libraries import sundials_cvode
    from me_host import coupled

    def counter(name):
        fn = getattr(sundials_cvode, name)
        fn.argtypes, fn.restype = [c_void_p, POINTER(c_long)], c_int
        return fn

    counters = {"steps": counter("CVodeGetNumSteps"), "rhs": counter("CVodeGetNumRhsEvals"),
                "jacobians": counter("CVodeGetNumJacEvals"), "jacobian_rhs": counter("CVodeGetNumLinRhsEvals")}
    pair = coupled(absorber)
    pair.event_iteration()
    clock = {"t": 0.0}
    y = pair.states()
    nx, nz = len(y), len(pair.indicators(0.0, y))

    def array(p, n):
        return np.ctypeslib.as_array(p, (n,))

    def set_x(p, n):
        y[:] = array(p, n)

    def get_x(p, n):
        array(p, n)[:] = y

    solver = CVodeSolver(nx, nz, get_x, set_x,
                         lambda p, n: array(p, n).__setitem__(slice(None), pair.rhs(clock["t"], y)),
                         lambda p, n: array(p, n).__setitem__(slice(None), pair.indicators(clock["t"], y)),
                         lambda p, n: array(p, n).__setitem__(slice(None), pair.nominals()),
                         lambda t: clock.__setitem__("t", t), type("NoInput", (), {"apply": lambda self, t: None})(),
                         0.0, relativeTolerance=RTOL, maxNumSteps=100_000)
    totals = dict.fromkeys(counters, 0)

    def tally():
        for name, fn in counters.items():
            value = c_long()
            fn(solver.cvode_mem, byref(value))
            totals[name] += value.value

    try:
        t = 0.0
        while t < seconds:
            root, _, t = solver.step(t, min(t + 1e-3, seconds))
            pair.evaluate(t, y)
            if root or pair.completed_step():
                tally()  # CVodeReInit zeroes the counters
                pair.event_iteration()
                y[:] = pair.states()
                solver.reset(t)
        tally()
    finally:
        del solver
        pair.free()
    return totals


def main(argv: list[str]) -> int:
    from me_host import simulate

    seconds = float(argv[0]) if argv else 1.0
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "ehsa-bench"], cwd=ROOT, check=True)
    rows = []
    car_rhs = rhs_instructions("QuarterCar")
    for absorber in ABSORBERS:
        pair = simulate(absorber, duration=seconds, rtol=RTOL, output_interval=1e-3, road_class="C")
        cvode = cvode_pair(absorber, seconds)
        rows.append({
            "absorber": absorber,
            "cvode_per_s": {k: v / seconds for k, v in cvode.items()},
            "rhs_instructions": rhs_instructions(absorber),
            "car_rhs_instructions": car_rhs,
            "me_pair": {"steps_per_s": pair["steps"] / seconds, "rhs_per_s": pair["rhs"] / seconds,
                        "jacobians_per_s": pair["jacobians"] / seconds,
                        "instructions_per_s": pair_instructions(absorber, seconds, "me") / seconds},
            "cs_pair_instructions_per_s": pair_instructions(absorber, seconds, "cs") / seconds,
        })
        print(json.dumps(rows[-1]), flush=True)
    out = {"seconds": seconds, "rtol": RTOL, "road": "ISO 8608 class C, 60 km/h", "rows": rows}
    (ROOT / "bench" / "me_cost.json").write_text(json.dumps(out, indent=1) + "\n")
    print(table(out))
    return 0


def table(data: dict) -> str:
    """The Markdown table of docs/speed.md."""
    lines = ["| absorber | CVODE steps/s | RHS/s | Jacobians/s (their RHS/s) | instructions per RHS (QuarterCar's) | "
             "ME pair: BDF steps/s, RHS/s, FMU instructions/s | CS pair at 0.1 ms: FMU instructions/s |",
             "|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        c, m = r["cvode_per_s"], r["me_pair"]
        lines.append(f"| {r['absorber']} | {c['steps']:.0f} | {c['rhs']:.0f} | {c['jacobians']:.0f} ({c['jacobian_rhs']:.0f}) | "
                     f"{r['rhs_instructions']:.0f} ({r['car_rhs_instructions']:.0f}) | {m['steps_per_s']:.0f}, {m['rhs_per_s']:.0f}, "
                     f"{m['instructions_per_s'] / 1e6:.0f} M | {r['cs_pair_instructions_per_s'] / 1e6:.0f} M |")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
