"""fmpy over one fixed input, shared by the Linux and the Windows side of
scripts/wine-fmpy.sh (which runs it under the Linux venv's python and under
a Windows CPython in wine), and the comparison of the two.

  python fmpy_run.py run [--platform P] OUTDIR FMU...   one OUTDIR/<id>.txt each
  python fmpy_run.py compare DIR_A DIR_B ID...          exit 1 unless bit-identical
  python fmpy_run.py me [--platform P] FMU...           exit 1 unless ME has CS's physics

The input has to be the same bits on both sides: v = A sin(2 pi 3 t) is
computed here from +, -, *, / only (math.sin is the platform's libm, glibc
on one side and the UCRT on the other, which may differ in the last bit),
and R_load steps 30 -> 10 Ohm at t = 0.5 s (the QuarterCar takes the same
sine as F_absorber, on its generated road). The recorded columns include
the inputs as the FMU sees them, so an input that differed would show. Values
are written as float.hex: equal text is equal bits.

`me` runs each absorber through Model Exchange (fmpy's CVODE, rtol 1e-8)
and Co-Simulation (relative tolerance 1e-10) on the same input held over
each step (a staircase, which fmpy's input table states with repeated time
points), and asks that F and P_elec agree to 1e-5 of their peaks at the
step ends: the check of tests/python/test_model_exchange.py, on this
platform's fmpy and binary. (CVODE is fmpy's own build on each platform,
so ME results are compared with CS, not across platforms.)"""
import struct
import sys
from pathlib import Path

if sys.platform == "win32":
    # Windows CPython's platform module asks WMI for the OS version, and
    # Wine 8 lacks propsys.VariantToString: make it take its fallback.
    sys.modules["_wmi"] = None

STOP, DT = 1.0, 1e-3
N = 1000  # communication steps, t_k = k / N
R_STEP = (0.5, 30.0, 10.0)  # at 0.5 s, 30 -> 10 Ohm
# BallScrewEHSA and CableEHSA exceed their generator's rated current above
# about 0.1 m/s at 10 Ohm (a logged event): a smaller stroke for them.
AMPLITUDE = {"BallScrewEHSA": 0.08, "CableEHSA": 0.08, "QuarterCar": 500.0, "FullCar": 500.0}
AMPLITUDE_DEFAULT = 0.3
FREQ = 3  # Hz: 3 full periods in 1 s
OUTPUTS = ["v", "R_load", "F", "P_elec", "x", "U_gen", "I_gen", "E_elec"]
#: A system has its own interface: its driven input, its other inputs (given
#: as 0: the car's road is generated, z_road unused), the columns recorded.
SYSTEMS = {
    "QuarterCar": ("F_absorber", ["z_road"], ["F_absorber", "v_piston", "travel", "a_body", "F_tyre", "z_r"]),
    "FullCar": ("F_FL", ["z_road_FL", "F_FR", "z_road_FR", "F_RL", "z_road_RL", "F_RR", "z_road_RR"],
                ["F_FL", "v_piston_FL", "travel_FL", "travel_RR", "a_heave", "a_pitch", "a_roll", "F_tyre_FL", "z_r_FL",
                 "z_r_RR"]),
}


def sin_turns(n, d):
    """sin(2 pi n / d) for integers 0 <= n < d, from basic arithmetic only."""
    sign = 1.0
    if 2 * n >= d:  # sin(a + pi) = -sin(a)
        n, sign = n - d // 2, -1.0 if d % 2 == 0 else sign
        assert d % 2 == 0
    if 4 * n > d:  # sin(pi - a) = sin(a)
        n = d // 2 - n
    x = 2.0 * 3.141592653589793 * n / d  # 0 <= x <= pi/2
    term, total, j = x, x, 0
    while True:
        term *= -x * x / ((2 * j + 2) * (2 * j + 3))
        if total + term == total:
            return sign * total
        total += term
        j += 1


def input_signals(model):
    import numpy as np
    a = AMPLITUDE.get(model, AMPLITUDE_DEFAULT)
    t_step, r0, r1 = R_STEP
    rows = []
    for k in range(N + 1):
        t = k / N
        v = a * sin_turns((FREQ * k) % N, N)
        if t < t_step:
            rows.append((t, v, r0))
        elif t == t_step:
            rows += [(t, v, r0), (t, v, r1)]
        else:
            rows.append((t, v, r1))
    if model in SYSTEMS:
        drive, others, _ = SYSTEMS[model]
        dtype = [("time", np.float64), (drive, np.float64)] + [(o, np.float64) for o in others]
        return np.array([(r[0], r[1]) + (0.0,) * len(others) for r in rows], dtype=dtype)
    return np.array(rows, dtype=[("time", np.float64), ("v", np.float64), ("R_load", np.float64)])


ME_RTOL, CS_RTOL, ME_BOUND = 1e-8, 1e-10, 1e-5


def staircase(model):
    """`input_signals`, each value held until the next time point. The
    times are k·DT, as fmpy's output points are: k/N can differ from them
    in the last bit, and fmpy would then stop at both."""
    import numpy as np
    table = input_signals(model)
    table = table[np.append(table["time"][1:] != table["time"][:-1], True)]  # the value after a jump
    held = np.repeat(table, 2)[:-1]
    held["time"][1::2] = table["time"][1:]
    held["time"] = np.rint(held["time"] / DT) * DT
    return held


def me_check(fmus, expect_platform=None):
    """ME against CS for each absorber FMU; returns the number that fail."""
    import fmpy
    import numpy as np
    from fmpy import simulate_fmu
    if expect_platform is not None and fmpy.platform != expect_platform:
        sys.exit(f"fmpy.platform is {fmpy.platform!r}, expected {expect_platform!r}")
    failed = 0
    for fmu in fmus:
        model = Path(fmu).stem
        if model in SYSTEMS:
            continue
        inputs, out = staircase(model), ["F", "P_elec"]
        common = dict(stop_time=STOP, output_interval=DT, input=inputs, output=out, remote_platform=None)
        me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=ME_RTOL, **common)
        cs = simulate_fmu(fmu, fmi_type="CoSimulation", step_size=DT, relative_tolerance=CS_RTOL, **common)
        k = np.rint(me["time"] / DT)
        me = me[np.abs(me["time"] - k * DT) < 1e-12]
        me = me[np.unique(np.rint(me["time"] / DT), return_index=True)[1]]  # the first sample at each step end
        assert np.array_equal(np.rint(me["time"] / DT), np.rint(cs["time"] / DT)), (model, len(me), len(cs))
        errors = {n: float(np.max(np.abs(me[n] - cs[n])) / np.max(np.abs(cs[n]))) for n in out}
        ok = all(e <= ME_BOUND for e in errors.values())
        failed += not ok
        print(f"   {model}: ME against CS, max |d|/peak " + ", ".join(f"{n} {e:.2e}" for n, e in errors.items())
              + (f" (bound {ME_BOUND:g})" if ok else f" FAIL, bound {ME_BOUND:g}"), flush=True)
    return failed


def run(outdir, fmus, expect_platform=None):
    import fmpy
    import numpy as np
    from fmpy import simulate_fmu
    print(f"   python {sys.version.split()[0]} ({sys.platform}, {8 * struct.calcsize('P')}-bit), "
          f"fmpy {fmpy.__version__} (platform {fmpy.platform}), numpy {np.__version__}", flush=True)
    if expect_platform is not None and fmpy.platform != expect_platform:
        sys.exit(f"fmpy.platform is {fmpy.platform!r}, expected {expect_platform!r}")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for fmu in fmus:
        model = Path(fmu).stem
        result = simulate_fmu(
            fmu, fmi_type="CoSimulation", start_time=0.0, stop_time=STOP, step_size=DT,
            output_interval=DT, input=input_signals(model), output=SYSTEMS[model][2] if model in SYSTEMS else OUTPUTS,
            remote_platform=None)  # the FMU's own binary for this platform, no remoting
        names = result.dtype.names
        assert len(result) == N + 1, (model, len(result))
        with open(outdir / f"{model}.txt", "w", newline="\n") as f:
            f.write(f"# {model} fmpy {fmpy.__version__} {fmpy.platform} python {sys.version.split()[0]}\n")
            f.write(" ".join(names) + "\n")
            for row in result:
                f.write(" ".join(float(row[n]).hex() for n in names) + "\n")
        print(f"   {model}: {len(result)} rows, {fmpy.platform}", flush=True)


def read(path):
    lines = [l for l in Path(path).read_text().splitlines() if not l.startswith("#")]
    return lines[0].split(), [l.split() for l in lines[1:]]


def compare(dir_a, dir_b, models):
    failed = 0
    for model in models:
        (names_a, a), (names_b, b) = read(Path(dir_a) / f"{model}.txt"), read(Path(dir_b) / f"{model}.txt")
        if names_a != names_b or len(a) != len(b):
            print(f"{model}: FAIL, different columns or rows ({names_a}, {len(a)}) vs ({names_b}, {len(b)})")
            failed += 1
            continue
        if a == b:
            print(f"{model}: bit-identical ({len(a)} rows x {len(names_a)} columns)")
            continue
        worst, where = 0.0, ""
        for i, name in enumerate(names_a):
            ya = [float.fromhex(r[i]) for r in a]
            yb = [float.fromhex(r[i]) for r in b]
            scale = max(abs(y) for y in ya) or 1.0
            d = max(abs(p - q) for p, q in zip(ya, yb)) / scale
            n_diff = sum(p != q for p, q in zip(ya, yb))
            if n_diff and d >= worst:
                worst, where = d, f"{name}, {n_diff} of {len(a)} values differ"
        print(f"{model}: FAIL, not bit-identical: max |d|/max|y| = {worst:.3g} ({where})")
        failed += 1
    return failed


def main(argv):
    if argv[:1] == ["run"]:
        args, expect = argv[1:], None
        if args[:1] == ["--platform"]:
            expect, args = args[1], args[2:]
        run(args[0], args[1:], expect)
    elif argv[:1] == ["compare"]:
        sys.exit(1 if compare(argv[1], argv[2], argv[3:]) else 0)
    elif argv[:1] == ["me"]:
        args, expect = argv[1:], None
        if args[:1] == ["--platform"]:
            expect, args = args[1], args[2:]
        sys.exit(1 if me_check(args, expect) else 0)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
