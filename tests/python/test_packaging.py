"""The packaged FMUs through third-party checkers: FMPy's validation (XSD + ModelStructure
rules), fmu-manipulation-toolbox's `fmutool -check`, and an FMPy simulation.

The FMUs are built once per session by the `dist` fixture in conftest.py (`cargo run -p fmu-pack
-- build --out <tmp>`; a build failure fails the test), and every test taking `fmu_name` runs
for each FMU that `fmu-pack list` reports.
Run from the repository root:
    .venv/bin/python -m pytest tests/python/test_packaging.py -q
"""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys
import zipfile

import fmpy
import pytest
from fmpy.validation import validate_fmu

REPO = pathlib.Path(__file__).resolve().parents[2]
FMUTOOL = pathlib.Path(sys.executable).with_name("fmutool")


# The documentation entries after the binaries (tests/python/test_fmu_documentation.py checks them).
DOCUMENTATION = [
    "documentation/index.html",
    "documentation/licenses/LICENSE-MIT",
    "documentation/licenses/LICENSE-APACHE",
]

# (folder under dist/ and modelDescription/, binaries platform folder, FMI version)
STANDARDS = pytest.mark.parametrize(
    "folder, platform, version", [(".", "linux64", "2.0"), ("fmi3", "x86_64-linux", "3.0")], ids=["fmi2", "fmi3"]
)


@STANDARDS
def test_layout(dist, fmu_name, folder, platform, version):
    with zipfile.ZipFile(dist / folder / f"{fmu_name}.fmu") as z:
        names = z.namelist()
        # The description, the binaries (the host's first; the other platforms' are checked in
        # test_platforms.py), the documentation.
        assert names[0] == "modelDescription.xml"
        assert names[1] == f"binaries/{platform}/{fmu_name}.so"
        assert all(n.startswith("binaries/") for n in names[1 : -len(DOCUMENTATION)])
        assert names[-len(DOCUMENTATION) :] == list(DOCUMENTATION)
        committed = (REPO / "modelDescription" / folder / f"{fmu_name}.xml").read_bytes()
        assert z.read("modelDescription.xml") == committed, "modelDescription/ is stale"
        assert f'fmiVersion="{version}"'.encode() in committed


@STANDARDS
def test_fmpy_validation(dist, fmu_name, folder, platform, version):
    assert validate_fmu(str(dist / folder / f"{fmu_name}.fmu")) == []


@STANDARDS
def test_fmutool_check(dist, fmu_name, folder, platform, version):
    result = subprocess.run(
        [str(FMUTOOL), "-input", str(dist / folder / f"{fmu_name}.fmu"), "-check"], capture_output=True, text=True
    )
    log = result.stdout + result.stderr
    assert result.returncode == 0, log
    assert f"compliant with FMI-{version}" in log, log
    assert "No semantic error" in log, log


def test_fmpy_simulates(dist, fmu_name):
    result = fmpy.simulate_fmu(str(dist / f"{fmu_name}.fmu"), stop_time=1.0)
    assert math.isclose(result["time"][-1], 1.0)
    for field in result.dtype.names:
        assert all(math.isfinite(v) for v in result[field]), field


def test_oscillator_result(dist):
    # m x'' + k x = 0 with m = 1, k = 4, x(0) = 1: x(t) = cos(2 t) (RK4 at 1 ms).
    result = fmpy.simulate_fmu(str(dist / "Oscillator.fmu"), stop_time=1.0)
    assert abs(result["x"][-1] - math.cos(2.0)) < 1e-9
    assert abs(result["v"][-1] + 2.0 * math.sin(2.0)) < 1e-9
