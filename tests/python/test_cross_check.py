"""The FMI cross-check of every FMU as the FMI Cross-Check Rules (4.1) run
it, FMPy the importing tool, on the layout build-fmu writes
(dist/cross-check/fmus/2.0/<cs|me>/linux64/<tool>/<version>/<id>/), for
Co-Simulation and for Model Exchange:
- the folder passes FMPy's validation of a tool's published FMUs
  (fmpy.cross_check.validate_vendor_repo: the model description, the .opt,
  CSV files whose names are the model description's), and its FMU is the
  archive dist/<id>.fmu;
- FMPy simulates it per `_ref.opt` with the `_in.csv` inputs (interpolated
  linearly, as the rules ask; Model Exchange, FMPy's CVode at the `.opt`'s
  RelTol: each row held until the next, as the reference holds it, `held`)
  and the rules' comparison with `_ref.csv` (its epsilon band) passes. The
  run is written as the rules' importer result,
  results/2.0/<cs|me>/linux64/FMPy/<fmpy version>/<tool>/<version>/<id>/:
  `passed` or `failed`, and `<id>_out.csv`, which FMPy's validation of
  results checks again;
- Co-Simulation: with each input row at the double t_k = StartTime +
  k·StepSize, the row the reference's C host sets at t_k, FMPy's result is
  `_ref.csv` bit for bit;
- the Model Exchange references (the C host's own ROS2 integration) agree
  with the Co-Simulation ones (each model's own step) to within the two
  integrations' errors, for every absorber."""
import shutil

import fmpy
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import validate_cross_check_result, validate_repo, validate_test_fmu
from fmpy.util import read_csv, read_ref_opt_file, write_csv

from support import DIST, ROOT

LAYOUT = DIST / "cross-check"
KINDS = ("cs", "me")
# FMPy's band comparison imports from scipy.ndimage.filters, which scipy
# deprecates (one warning per signal compared).
pytestmark = pytest.mark.filterwarnings("ignore:Please import `m:DeprecationWarning")
IDS = sorted(p.name for p in (ROOT / "cross-check").iterdir() if (p / f"{p.name}_ref.csv").is_file())
ABSORBERS = [i for i in IDS if i.endswith("EHSA")]


def references(identifier, kind):
    """The repository's reference folder of `identifier` for `kind`."""
    return ROOT / "cross-check" / ("me" if kind == "me" else "") / identifier


def model_dir(identifier, kind):
    found = sorted(LAYOUT.joinpath("fmus", "2.0", kind, "linux64").glob(f"*/*/{identifier}"))
    assert len(found) == 1, f"no single 2.0/{kind}/linux64/<tool>/<version>/{identifier}/ in {LAYOUT}: run build-fmu"
    return found[0]


def result_dir(folder, kind):
    tool, version = folder.parts[-3:-1]
    return LAYOUT.joinpath("results", "2.0", kind, "linux64", "FMPy", fmpy.__version__, tool, version, folder.name)


def run(folder, inputs, kind):
    """FMPy's simulation of the folder's FMU per its `_ref.opt` through the
    interface `kind` (Model Exchange: CVode), recording the columns of its
    `_ref.csv`."""
    identifier = folder.name
    opt = read_ref_opt_file(folder / f"{identifier}_ref.opt")
    names = read_csv(folder / f"{identifier}_ref.csv").dtype.names[1:]
    return simulate_fmu(str(folder / f"{identifier}.fmu"), start_time=opt["StartTime"], stop_time=opt["StopTime"],
                        output_interval=opt["StepSize"], relative_tolerance=opt["RelTol"], input=inputs,
                        output=list(names), fmi_type="ModelExchange" if kind == "me" else "CoSimulation")


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("identifier", IDS)
def test_the_published_folder_is_valid_and_holds_the_built_fmu(identifier, kind):
    folder = model_dir(identifier, kind)
    assert validate_test_fmu(str(folder)) == []
    assert (folder / f"{identifier}.fmu").read_bytes() == (DIST / f"{identifier}.fmu").read_bytes()
    for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
        name = f"{identifier}{suffix}"
        assert (folder / name).read_bytes() == (references(identifier, kind) / name).read_bytes(), name


def held(rows):
    """The input rows as steps: each row's values from its time to the next
    row's (two rows at each time, an input event to FMPy). FMPy's Model
    Exchange sets a continuous input only in its root function and at the
    end of each solver step, not in the right-hand side, so with the rows
    interpolated linearly the right-hand side sees the input of whichever
    time was set last; the stiff generator current then makes CVode stop at
    mxstep (the ball-screw at t = 3 ms). A held input is the same at every
    time of an interval."""
    steps = np.repeat(rows, 2)[:-1]
    steps["time"][1::2] = rows["time"][1:]
    return steps


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("identifier", IDS)
def test_fmpy_passes_the_rules_cross_check_and_records_it(identifier, kind):
    folder = model_dir(identifier, kind)
    opt = read_ref_opt_file(folder / f"{identifier}_ref.opt")
    rows = read_csv(folder / f"{identifier}_in.csv")
    result = run(folder, held(rows) if kind == "me" else rows, kind)
    problem = validate_result(result, read_csv(folder / f"{identifier}_ref.csv"), opt["StartTime"], opt["StopTime"])
    out = result_dir(folder, kind)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    write_csv(out / f"{identifier}_out.csv", result)
    (out / ("failed" if problem else "passed")).write_text("")
    assert problem is None, problem
    assert validate_cross_check_result(str(out)) == []


@pytest.mark.parametrize("identifier", IDS)
def test_fmpy_gives_the_reference_bits_with_the_rows_at_the_communication_points(identifier):
    folder = model_dir(identifier, "cs")
    opt = read_ref_opt_file(folder / f"{identifier}_ref.opt")
    inputs = read_csv(folder / f"{identifier}_in.csv")
    k = np.round((inputs["time"] - opt["StartTime"]) / opt["StepSize"])
    inputs["time"] = opt["StartTime"] + k * opt["StepSize"]
    result = run(folder, inputs, "cs")
    reference = read_csv(folder / f"{identifier}_ref.csv")
    assert len(result) == len(reference)
    for name in reference.dtype.names:
        differ = np.flatnonzero(result[name] != reference[name])
        assert differ.size == 0, f"{name}: first differs at t = {reference['time'][differ[0]]}"


# max|ME − CS| / max|CS| per column, worst column, measured 2026-12: the
# cable's F 1.9e-5, the hydraulic's U_gen 1.4e-5, the pneumatic's E_mech
# 9.3e-6, the rack-pinion's and ball-screw's E_elec 7.4e-6 (the ROS2 error
# of the Model Exchange reference dominates: cross-check/ReadMe.md). The
# bound is twice the worst. The cars are left out: their Co-Simulation step
# holds the road's mean over each 2 ms step and gives the body's mean
# accelerations over it (measured: 0.3 % in the states and tyre loads, 2 to
# 3 % in the accelerations).
ME_VS_CS = 4e-5


@pytest.mark.parametrize("identifier", ABSORBERS)
def test_the_model_exchange_references_agree_with_the_co_simulation_ones(identifier):
    me = read_csv(references(identifier, "me") / f"{identifier}_ref.csv")
    cs = read_csv(references(identifier, "cs") / f"{identifier}_ref.csv")
    assert me.dtype.names == cs.dtype.names and np.array_equal(me["time"], cs["time"])
    worst = {name: np.abs(me[name] - cs[name]).max() / np.abs(cs[name]).max()
             for name in cs.dtype.names[1:] if np.abs(cs[name]).max() > 0}
    name = max(worst, key=worst.get)
    assert worst[name] <= ME_VS_CS, f"{name}: {worst[name]:.2e}"


def test_the_whole_layout_passes_fmpys_validation():
    fmus, _, problems = validate_repo(str(LAYOUT))
    assert problems == []
    assert fmus == len(list(LAYOUT.glob("fmus/*/*/*/*/*/*"))) >= len(IDS)
