import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


def pytest_configure(config):
    # Two kinds of physics test. Validation tests compare with an
    # independent figure: a paper figure the model was not calibrated to, a
    # closed form derived separately or a conservation law. Regression tests
    # pin a figure the model was calibrated to, or its own numbers, so that a
    # change to them is noticed; they carry this marker and say so in their
    # docstring (`-m "not regression"` runs the validation alone).
    config.addinivalue_line("markers", "regression: pins a figure the model was calibrated to or its own output "
                                       "(not a validation against an independent figure)")


# The test command (scripts/test.sh) sets EHSA_NO_SKIPS=1: there every test
# is expected to run, so a skipped (or xfailed) test fails the run, listed
# with its reason. Run directly, pytest skips as usual (a missing FMU, say).
NO_SKIPS = os.environ.get("EHSA_NO_SKIPS") == "1"
_skipped: list[tuple[str, str]] = []


def pytest_runtest_logreport(report):
    if report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(getattr(report, "wasxfail", ""))
        _skipped.append((report.nodeid, reason))


def pytest_sessionfinish(session, exitstatus):
    if NO_SKIPS and _skipped and session.exitstatus == pytest.ExitCode.OK:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter):
    if NO_SKIPS and _skipped:
        terminalreporter.section("skipped, but expected to run (EHSA_NO_SKIPS=1)", red=True)
        for nodeid, reason in _skipped:
            terminalreporter.line(f"{nodeid}: {reason}")


@pytest.fixture(params=[2, 3], ids=["fmi2", "fmi3"])
def fmi_version(request):
    """Run the test through the FMI 2.0 and the FMI 3.0 archive of each
    model: every `Sim` it makes uses that standard."""
    from support import Sim

    Sim.fmi = request.param
    yield request.param
    Sim.fmi = 2
