"""The packaged FMUs through third-party checkers: FMPy's validation (XSD + ModelStructure
rules), fmu-manipulation-toolbox's `fmutool -check`, and an FMPy simulation.

The FMUs are built here with `cargo run -p fmu-pack -- build --out <tmp>` (a build failure
fails the test), so the test checks what the packager writes now, not a stale dist/.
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


def registered_fmus() -> list[str]:
    out = subprocess.run(
        ["cargo", "run", "-q", "-p", "fmu-pack", "--", "list"],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout
    return [line.split()[0] for line in out.splitlines()[1:] if line.strip()]


@pytest.fixture(scope="module")
def dist(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("dist")
    subprocess.run(["cargo", "run", "-q", "-p", "fmu-pack", "--", "build", "--out", str(out)], cwd=REPO, check=True)
    return out


@pytest.mark.parametrize("name", registered_fmus())
def test_layout(dist, name):
    with zipfile.ZipFile(dist / f"{name}.fmu") as z:
        assert z.namelist() == ["modelDescription.xml", f"binaries/linux64/{name}.so"]
        committed = (REPO / "modelDescription" / f"{name}.xml").read_bytes()
        assert z.read("modelDescription.xml") == committed, "modelDescription/ is stale"


@pytest.mark.parametrize("name", registered_fmus())
def test_fmpy_validation(dist, name):
    assert validate_fmu(str(dist / f"{name}.fmu")) == []


@pytest.mark.parametrize("name", registered_fmus())
def test_fmutool_check(dist, name):
    result = subprocess.run(
        [str(FMUTOOL), "-input", str(dist / f"{name}.fmu"), "-check"], capture_output=True, text=True
    )
    log = result.stdout + result.stderr
    assert result.returncode == 0, log
    assert "compliant with FMI-2.0" in log, log
    assert "No semantic error" in log, log


@pytest.mark.parametrize("name", registered_fmus())
def test_fmpy_simulates(dist, name):
    result = fmpy.simulate_fmu(str(dist / f"{name}.fmu"), stop_time=1.0)
    assert math.isclose(result["time"][-1], 1.0)
    for field in result.dtype.names:
        assert all(math.isfinite(v) for v in result[field]), field


def test_oscillator_result(dist):
    # m x'' + k x = 0 with m = 1, k = 4, x(0) = 1: x(t) = cos(2 t) (RK4 at 1 ms).
    result = fmpy.simulate_fmu(str(dist / "Oscillator.fmu"), stop_time=1.0)
    assert abs(result["x"][-1] - math.cos(2.0)) < 1e-9
    assert abs(result["v"][-1] + 2.0 * math.sin(2.0)) < 1e-9
