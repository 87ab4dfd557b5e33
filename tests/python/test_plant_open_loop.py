"""The packaged plant FMU through FMPy, open loop, against the plant model driven directly in
Rust (`cargo run --example open_loop -p aerial-manipulator`): the same inputs (functions of
time, held over each step), 12 s at 1 ms so that the eq. (26) arm motion starts at 10 s. The
FMU steps from its own time and computes exactly what the model computes: bit for bit.
"""

from __future__ import annotations

import math
import os
import pathlib
import subprocess

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = pathlib.Path(__file__).resolve().parents[2]
COLUMNS = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "phi",
    "theta",
    "psi",
    "p",
    "q",
    "r",
    "F_cd_x",
    "F_cd_y",
    "F_cd_z",
    "tau_cd_x",
    "tau_cd_y",
    "tau_cd_z",
]
STOP, H = 12.0, 1e-3


def inputs_at(t: float) -> list[float]:
    """The same functions as `inputs_at` in fmu-plant/model/examples/open_loop.rs."""
    return [
        32.9 + 0.3 * math.sin(1.3 * t),
        0.002 * math.sin(0.7 * t),
        -0.93 * max(math.sin(0.2 * t), 0.0) * 0.01,
        0.001 * math.cos(0.5 * t),
    ]


def rust_model() -> np.ndarray:
    proc = subprocess.run(
        [
            "cargo",
            "run",
            "--release",
            "-q",
            "-p",
            "aerial-manipulator",
            "--example",
            "open_loop",
            "--",
            str(STOP),
            str(H),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        env=os.environ,
    )
    assert proc.returncode == 0, f"the open_loop example failed:\n{proc.stderr}"
    return np.array([[float(v) for v in line.split()] for line in proc.stdout.splitlines()])


def fmpy_run(fmu_path: pathlib.Path) -> np.ndarray:
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(str(fmu_path))
    fmu = FMU2Slave(
        guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="open-loop"
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    inputs = [vr[n] for n in ("F", "tau_x", "tau_y", "tau_z")]
    outputs = [vr[n] for n in COLUMNS]
    rows = []
    t = 0.0
    for _ in range(round(STOP / H)):
        fmu.setReal(inputs, inputs_at(t))
        fmu.doStep(t, H)
        t += H
        rows.append([t] + fmu.getReal(outputs))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows)


def test_fmpy_open_loop_equals_the_rust_model(dist):
    direct = rust_model()
    through_fmpy = fmpy_run(pathlib.Path(dist) / "AerialManipulator.fmu")
    assert direct.shape == through_fmpy.shape == (round(STOP / H), 1 + len(COLUMNS))
    # The arm moved and the UAV reacted: the comparison is not of constants.
    assert np.ptp(direct[:, COLUMNS.index("tau_cd_y") + 1]) > 0.1
    different = np.flatnonzero(np.any(direct.view(np.uint64) != through_fmpy.view(np.uint64), axis=1))
    assert different.size == 0, (
        f"first difference at t = {direct[different[0], 0]}: {direct[different[0]]} vs {through_fmpy[different[0]]}"
    )
