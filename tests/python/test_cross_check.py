"""The FMI cross-check of every FMU as the FMI Cross-Check Rules (4.1) run
it, FMPy the importing tool, on the layout build-fmu writes
(dist/cross-check/fmus/2.0/cs/linux64/<tool>/<version>/<id>/):
- the folder passes FMPy's validation of a tool's published FMUs
  (fmpy.cross_check.validate_vendor_repo: the model description, the .opt,
  CSV files whose names are the model description's), and its FMU is the
  archive dist/<id>.fmu;
- FMPy simulates it per `_ref.opt` with the `_in.csv` inputs (interpolated
  linearly, as the rules ask) and the rules' comparison with `_ref.csv` (its
  epsilon band) passes. The run is written as the rules' importer result,
  results/2.0/cs/linux64/FMPy/<fmpy version>/<tool>/<version>/<id>/: `passed`
  or `failed`, and `<id>_out.csv`, which FMPy's validation of results
  checks again;
- with each input row at the double t_k = StartTime + k·StepSize, the row
  the reference's C host sets at t_k, FMPy's result is `_ref.csv` bit for
  bit."""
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
FOLDER = ("2.0", "cs", "linux64")
# FMPy's band comparison imports from scipy.ndimage.filters, which scipy
# deprecates (one warning per signal compared).
pytestmark = pytest.mark.filterwarnings("ignore:Please import `m:DeprecationWarning")
IDS = sorted(p.name for p in (ROOT / "cross-check").iterdir() if (p / f"{p.name}_ref.csv").is_file())


def model_dir(identifier):
    found = sorted(LAYOUT.joinpath("fmus", *FOLDER).glob(f"*/*/{identifier}"))
    assert len(found) == 1, f"no single {'/'.join(FOLDER)}/<tool>/<version>/{identifier}/ in {LAYOUT}: run build-fmu"
    return found[0]


def result_dir(folder):
    tool, version = folder.parts[-3:-1]
    return LAYOUT.joinpath("results", *FOLDER, "FMPy", fmpy.__version__, tool, version, folder.name)


def run(folder, inputs):
    """FMPy's co-simulation of the folder's FMU per its `_ref.opt`, recording
    the columns of its `_ref.csv`."""
    identifier = folder.name
    opt = read_ref_opt_file(folder / f"{identifier}_ref.opt")
    names = read_csv(folder / f"{identifier}_ref.csv").dtype.names[1:]
    return simulate_fmu(str(folder / f"{identifier}.fmu"), start_time=opt["StartTime"], stop_time=opt["StopTime"],
                        output_interval=opt["StepSize"], relative_tolerance=opt["RelTol"], input=inputs,
                        output=list(names))


@pytest.mark.parametrize("identifier", IDS)
def test_the_published_folder_is_valid_and_holds_the_built_fmu(identifier):
    folder = model_dir(identifier)
    assert validate_test_fmu(str(folder)) == []
    assert (folder / f"{identifier}.fmu").read_bytes() == (DIST / f"{identifier}.fmu").read_bytes()
    for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
        name = f"{identifier}{suffix}"
        assert (folder / name).read_bytes() == (ROOT / "cross-check" / identifier / name).read_bytes(), name


@pytest.mark.parametrize("identifier", IDS)
def test_fmpy_passes_the_rules_cross_check_and_records_it(identifier):
    folder = model_dir(identifier)
    opt = read_ref_opt_file(folder / f"{identifier}_ref.opt")
    result = run(folder, read_csv(folder / f"{identifier}_in.csv"))
    problem = validate_result(result, read_csv(folder / f"{identifier}_ref.csv"), opt["StartTime"], opt["StopTime"])
    out = result_dir(folder)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    write_csv(out / f"{identifier}_out.csv", result)
    (out / ("failed" if problem else "passed")).write_text("")
    assert problem is None, problem
    assert validate_cross_check_result(str(out)) == []


@pytest.mark.parametrize("identifier", IDS)
def test_fmpy_gives_the_reference_bits_with_the_rows_at_the_communication_points(identifier):
    folder = model_dir(identifier)
    opt = read_ref_opt_file(folder / f"{identifier}_ref.opt")
    inputs = read_csv(folder / f"{identifier}_in.csv")
    k = np.round((inputs["time"] - opt["StartTime"]) / opt["StepSize"])
    inputs["time"] = opt["StartTime"] + k * opt["StepSize"]
    result = run(folder, inputs)
    reference = read_csv(folder / f"{identifier}_ref.csv")
    assert len(result) == len(reference)
    for name in reference.dtype.names:
        differ = np.flatnonzero(result[name] != reference[name])
        assert differ.size == 0, f"{name}: first differs at t = {reference['time'][differ[0]]}"


def test_the_whole_layout_passes_fmpys_validation():
    fmus, _, problems = validate_repo(str(LAYOUT))
    assert problems == []
    assert fmus == len(list(LAYOUT.glob("fmus/*/*/*/*/*/*"))) >= len(IDS)
