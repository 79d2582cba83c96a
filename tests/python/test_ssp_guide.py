"""The examples of docs/ssp.md ("Use the systems in any SSP tool") run as
written, in fmpy and in libcosim, and print the figure the page states."""
import re
import subprocess
import sys

import pytest

from support import DIST, ROOT

PAGE = ROOT.joinpath("docs", "ssp.md").read_text()
BLOCKS = re.findall(r"```python\n(.*?)```", PAGE, re.S)
STATED = re.search(r"Both print ([0-9.]+) W", PAGE)


def test_the_page_has_an_fmpy_and_a_libcosim_example_and_states_their_figure():
    assert len(BLOCKS) == 2 and "fmpy" in BLOCKS[0] and "libcosim" in BLOCKS[1]
    assert all(len(b.strip().splitlines()) <= 12 for b in BLOCKS)
    assert STATED, "the page says what both print"


@pytest.mark.parametrize("block", [0, 1], ids=["fmpy", "libcosim"])
@pytest.mark.regression
def test_the_example_prints_the_stated_figure(block):
    """Regression pin, not a validation: the page's figure is the model's own
    output, which the examples must print to the digit."""
    code = BLOCKS[block].replace('"dist/', f'"{DIST.as_posix()}/')
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    printed = [line for line in r.stdout.splitlines() if "W harvested on average" in line]
    assert len(printed) == 1, r.stdout[-2000:]
    assert printed[0].split()[0] == STATED.group(1)
