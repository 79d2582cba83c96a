import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))


def pytest_configure(config):
    # Two kinds of physics test (issue 16). Validation tests compare with an
    # independent figure: a paper figure, a closed form derived separately
    # or a conservation law. Regression tests pin the model's own numbers so
    # that a change to them is noticed; they are named test_regression_* and
    # carry this marker (`-m "not regression"` runs the validation alone).
    config.addinivalue_line("markers", "regression: pins the model's own output (not a validation against an "
                                       "independent figure); named test_regression_*")
