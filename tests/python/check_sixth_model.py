"""The examples pick up the test-only sixth absorber with no edit of theirs:
run by scripts/sixth-model.sh with EHSA_DIST holding the FMUs build-fmu made
with the feature `sixth-model` (not collected by the main pytest run: the
name does not start with test_)."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))

import cosim  # noqa: E402
import quarter_car  # noqa: E402
import validate_papers  # noqa: E402

SIXTH = "ViscousTestEHSA"


def test_the_examples_list_the_sixth_model():
    assert cosim.MODELS[-1] == SIXTH, cosim.MODELS
    assert SIXTH in cosim.available()
    assert len(cosim.MODELS) == 6


def test_a_quarter_car_runs_on_the_sixth_model():
    res = quarter_car.run(SIXTH, "002", "C", 60.0, 30.0, duration=2.0)
    f, v = res.F[:, 0], res.v[:, 0]
    assert np.all(np.isfinite(f)) and np.mean(f * v) > 0, "a damper absorbs power"
    assert np.allclose(f, 1500.0 * v), "F = c v with the declared default c"


def test_the_validation_report_says_it_has_no_published_figures(tmp_path):
    validate_papers.main(["--out", str(tmp_path), "--only", SIXTH])
    assert f"No published figures to check: {SIXTH}." in (tmp_path / "report.md").read_text()
