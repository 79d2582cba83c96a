"""The archives carry the platforms docs/platforms.md promises, each binary built
for the machine its folder names: dist/<id>.fmu holds linux64 (x86-64 ELF)
and win64 (x86-64 PE), dist/aarch64-linux/<id>.fmu the aarch64 ELF under
binaries/linux64 (FMI 2.0 has no aarch64 folder) with the same model
description. That these binaries run, and agree with linux64, is shown by
scripts/cross-test.sh (wine, qemu)."""
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import supported_platforms

from support import DIST

FMUS = sorted(DIST.glob("*.fmu"))
AARCH64 = DIST / "aarch64-linux"

ELF_MACHINE = {62: "x86_64", 183: "aarch64"}
PE_MACHINE = {0x8664: "x86_64"}


def machine(binary: bytes) -> str:
    """The CPU a binary is built for, read from its header."""
    if binary[:4] == b"\x7fELF":
        return "elf-" + ELF_MACHINE[struct.unpack_from("<H", binary, 18)[0]]
    if binary[:2] == b"MZ":
        pe = struct.unpack_from("<I", binary, 0x3C)[0]
        assert binary[pe:pe + 4] == b"PE\0\0"
        return "pe-" + PE_MACHINE[struct.unpack_from("<H", binary, pe + 4)[0]]
    raise AssertionError(f"unknown binary format {binary[:4]!r}")


def binaries(fmu: Path) -> dict:
    with zipfile.ZipFile(fmu) as z:
        return {n: machine(z.read(n)) for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")}


def test_every_absorber_has_both_archives():
    assert len(FMUS) >= 5, FMUS
    assert sorted(p.name for p in AARCH64.glob("*.fmu")) == [p.name for p in FMUS]


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_main_archive_holds_linux64_and_win64_for_x86_64(fmu):
    assert set(supported_platforms(str(fmu))) in ({"linux64", "win64"}, {"linux64", "win64", "darwin64"})
    found = binaries(fmu)
    assert found[f"binaries/linux64/{fmu.stem}.so"] == "elf-x86_64"
    assert found[f"binaries/win64/{fmu.stem}.dll"] == "pe-x86_64"


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_aarch64_archive_holds_the_aarch64_binary_under_linux64(fmu):
    arm = AARCH64 / fmu.name
    assert supported_platforms(str(arm)) == ["linux64"]
    assert binaries(arm) == {f"binaries/linux64/{fmu.stem}.so": "elf-aarch64"}
    with zipfile.ZipFile(fmu) as a, zipfile.ZipFile(arm) as b:
        assert a.read("modelDescription.xml") == b.read("modelDescription.xml")
        assert a.read("documentation/index.html") == b.read("documentation/index.html")


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_fmpy_validate_passes_on_the_aarch64_archive(fmu):
    fmpy = Path(sys.executable).with_name("fmpy")
    result = subprocess.run([str(fmpy), "validate", str(AARCH64 / fmu.name)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "No problems found" in result.stdout
