"""Every built FMU, FMI 2.0 (dist/) and FMI 3.0 (dist/fmi3/), passes
`fmpy validate` and runs under `fmpy simulate`."""
import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import simulate_fmu

from support import DIST

FMUS = sorted(DIST.glob("*.fmu")) + sorted((DIST / "fmi3").glob("*.fmu"))


def name(fmu: Path) -> str:
    return str(fmu.relative_to(DIST).with_suffix(""))


def test_fmus_were_built():
    assert any(p.stem == "RackPinionEHSA" for p in FMUS), f"no RackPinionEHSA.fmu in {DIST}"


@pytest.mark.parametrize("fmu", FMUS, ids=name)
def test_fmpy_validate_reports_no_problem(fmu):
    fmpy = Path(sys.executable).with_name("fmpy")
    result = subprocess.run([str(fmpy), "validate", str(fmu)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "No problems found" in result.stdout


@pytest.mark.parametrize("fmu", FMUS, ids=name)
def test_fmpy_simulate_runs(fmu):
    result = simulate_fmu(str(fmu), stop_time=0.5, output_interval=1e-3)
    assert len(result) > 100
    for name in result.dtype.names:
        assert (abs(result[name]) < 1e300).all(), name
