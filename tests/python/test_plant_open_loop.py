"""The packaged plant FMU through FMPy, open loop, against the plant model driven directly in
Rust (`cargo run --example open_loop -p aerial-manipulator`): the same inputs (functions of
time, held over each step; the example prints the ones it applied and the FMU gets exactly
those), 12 s at 1 ms so that the eq. (26) arm motion starts at 10 s. The
FMU steps from its own time and computes exactly what the model computes: bit for bit.
"""

from __future__ import annotations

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


def fmpy_run(fmu_path: pathlib.Path, applied_inputs: np.ndarray) -> np.ndarray:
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
    for k in range(round(STOP / H)):
        fmu.setReal(inputs, list(applied_inputs[k]))
        fmu.doStep(t, H)
        t += H
        rows.append([t] + fmu.getReal(outputs))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows)


def test_fmpy_open_loop_equals_the_rust_model(dist):
    direct_with_inputs = rust_model()
    direct, applied_inputs = direct_with_inputs[:, : 1 + len(COLUMNS)], direct_with_inputs[:, 1 + len(COLUMNS) :]
    assert applied_inputs.shape == (round(STOP / H), 4)
    through_fmpy = fmpy_run(pathlib.Path(dist) / "AerialManipulator.fmu", applied_inputs)
    assert direct.shape == through_fmpy.shape == (round(STOP / H), 1 + len(COLUMNS))
    # The arm moved and the UAV reacted: the comparison is not of constants.
    assert np.ptp(direct[:, COLUMNS.index("tau_cd_y") + 1]) > 0.1
    different = np.flatnonzero(np.any(direct.view(np.uint64) != through_fmpy.view(np.uint64), axis=1))
    assert different.size == 0, (
        f"first difference at t = {direct[different[0], 0]}: {direct[different[0]]} vs {through_fmpy[different[0]]}"
    )
