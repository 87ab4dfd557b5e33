"""The native Rust master (`fmu-master run`, crate master/) against the FMPy master
(aerialfmu.cosim) on the same packaged FMUs: the same algorithm call for call (Gauss-Seidel,
controller first, t = k h, the same initialization and recording), so every common column of
the 40 s scenario must be equal bit for bit (the uint64 bit patterns; fmu-master writes 17
significant digits, which round-trip a double exactly).

The binary is built here (`cargo build --release -p fmu-master`, honouring CARGO_TARGET_DIR,
default <repo>/target); a build failure fails the test.
"""

from __future__ import annotations

import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

from aerialfmu.cosim import scenario
from aerialfmu.cosim.result import Result


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_rust_master_equals_fmpy_master(master_bin, dist, controller, algorithm, tmp_path):
    out = tmp_path / f"{controller}.csv"
    proc = subprocess.run(
        [
            str(master_bin),
            "run",
            "--plant",
            str(dist / "AerialManipulator.fmu"),
            "--controller",
            str(dist / f"{controller}.fmu"),
            "--stop-time",
            "40",
            "--step",
            "1e-3",
            "--algorithm",
            algorithm,
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert proc.returncode == 0, proc.stderr
    rust = Result.read_csv(out)
    fmpy = scenario.run(controller, dist=dist, settings=scenario.Settings(algorithm=algorithm))
    common = [n for n in fmpy.names if n in rust]
    assert len(common) >= 30, f"too few common columns: {common}"
    assert len(rust.time) == len(fmpy.time), (len(rust.time), len(fmpy.time))
    for name in common:
        a, b = rust[name], fmpy[name]
        assert rust.unit(name) == fmpy.unit(name), (name, rust.unit(name), fmpy.unit(name))
        off = np.flatnonzero(a.view(np.uint64) != b.view(np.uint64))
        if off.size:
            k = off[0]
            pytest.fail(f"{controller}.{name}: {off.size} values differ in their bits, first at t = {fmpy.time[k]:g} s")


def test_unknown_variable_is_a_usage_error(master_bin, dist):
    proc = subprocess.run(
        [
            str(master_bin),
            "run",
            "--plant",
            str(dist / "AerialManipulator.fmu"),
            "--controller",
            str(dist / "Pid.fmu"),
            "--set",
            "plant.m_bb=3",
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert proc.returncode == 2, proc
    assert "m_bb" in proc.stderr and "m_b" in proc.stderr, proc.stderr
