"""Initialization Mode semantics of the packaged FMUs, as importers nobody on the team wrote use them.

FMI 2.0 lets a master set inputs and read calculated outputs between fmi2EnterInitializationMode
and fmi2ExitInitializationMode. Masters differ: ours exchange values there; FMPy's simulate_fmu
and fmusim first read after fmi2ExitInitializationMode. These tests check that

- every output read in Initialization Mode is the value the model computes from the current
  parameters, inputs and initial state (the same bits as right after exit), never a placeholder;
- the controllers' outputs there are the command of the first sample, and computing them does
  not advance the law's memory (the first doStep gives the same command from the same inputs);
- a plain FMPy loop that exchanges values during initialization and one that does not give the
  same closed-loop trajectory bit for bit, and both reproduce the committed references.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = pathlib.Path(__file__).resolve().parents[2]
REFERENCE = REPO / "tests" / "reference"
CONTROLLERS = ("Foftsmc", "Ftsmc", "Pid")
STEP = 1e-3


class Unit:
    """One FMU instance driven through FMPy's FMU2Slave, addressed by variable name."""

    def __init__(self, fmu_path: pathlib.Path, start: dict[str, float] | None = None):
        self.md = read_model_description(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.inputs = [v.name for v in self.md.modelVariables if v.causality == "input" and v.type == "Real"]
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output" and v.type == "Real"]
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=extract(str(fmu_path)),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=fmu_path.stem,
        )
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        for name, value in (start or {}).items():
            self.slave.setReal([self.vr[name]], [value])

    def get(self, names: list[str]) -> list[float]:
        return list(self.slave.getReal([self.vr[n] for n in names]))

    def set(self, values: dict[str, float]) -> None:
        if values:
            self.slave.setReal([self.vr[n] for n in values], list(values.values()))

    def close(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()


def closed_loop(
    dist: pathlib.Path, controller: str, stop_time: float, record_every: int, exchange_during_initialization: bool
) -> dict[str, np.ndarray]:
    """Gauss-Seidel, controller first, rows as aerialfmu.cosim records them (before the plant steps)."""
    plant = Unit(dist / "AerialManipulator.fmu")
    ctrl = Unit(dist / f"{controller}.fmu")
    to_ctrl = [n for n in ctrl.inputs if n in plant.outputs]
    to_plant = [n for n in plant.inputs if n in ctrl.outputs]
    for u in (plant, ctrl):
        u.slave.enterInitializationMode()
    if exchange_during_initialization:
        ctrl.set(dict(zip(to_ctrl, plant.get(to_ctrl))))
        plant.set(dict(zip(to_plant, ctrl.get(to_plant))))
    for u in (plant, ctrl):
        u.slave.exitInitializationMode()
    columns = ["time"] + plant.outputs + ctrl.outputs
    rows = []
    n_steps = round(stop_time / STEP)
    for k in range(n_steps):
        t = k * STEP
        ctrl.set(dict(zip(to_ctrl, plant.get(to_ctrl))))
        ctrl.slave.doStep(t, STEP)
        plant.set(dict(zip(to_plant, ctrl.get(to_plant))))
        if k % record_every == 0:
            rows.append([t] + plant.get(plant.outputs) + ctrl.get(ctrl.outputs))
        plant.slave.doStep(t, STEP)
    plant.close()
    ctrl.close()
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(columns)}


def read_reference(controller: str) -> dict[str, np.ndarray]:
    path = REFERENCE / f"{controller}.csv"
    names = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=2)
    return {name: data[:, i] for i, name in enumerate(names)}


def test_plant_outputs_in_initialization_mode_are_computed(dist):
    """The issue's example: x0 = 1, z0 = -2, phi0 = 0.1 read back in Initialization Mode."""
    start = {"x0": 1.0, "z0": -2.0, "phi0": 0.1}
    plant = Unit(dist / "AerialManipulator.fmu", start)
    plant.slave.enterInitializationMode()
    during = plant.get(plant.outputs)
    value = dict(zip(plant.outputs, during))
    assert (value["x"], value["z"], value["phi"]) == (1.0, -2.0, 0.1)
    assert value["q3"] == pytest.approx(-math.pi / 2, abs=1e-15)
    assert value["F_cd_x"] != 0.0 and value["tau_cd_y"] != 0.0 and value["r_oc_x"] != 0.0
    plant.slave.exitInitializationMode()
    after = plant.get(plant.outputs)
    plant.close()
    assert during == after, [(n, a, b) for n, a, b in zip(plant.outputs, during, after) if a != b]


def test_plant_outputs_follow_inputs_set_in_initialization_mode(dist):
    """F_cd depends on the thrust: a thrust set in Initialization Mode changes it at once."""
    plant = Unit(dist / "AerialManipulator.fmu", {"phi0": 0.1})
    plant.slave.enterInitializationMode()
    hover = plant.get(["F_cd_x", "F_cd_z"])
    plant.set({"F": 0.0})
    free_fall = plant.get(["F_cd_x", "F_cd_z"])
    plant.slave.exitInitializationMode()
    after = plant.get(["F_cd_x", "F_cd_z"])
    plant.close()
    assert hover != free_fall
    assert free_fall == after
    # In free fall with the arm at rest the coupling force vanishes (to round-off).
    assert max(abs(f) for f in free_fall) < 1e-12 < max(abs(f) for f in hover)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_controller_outputs_in_initialization_mode_are_the_first_command(dist, controller):
    """The command read in Initialization Mode is the first sample's, from the inputs set there,
    and computing it advances nothing: the first doStep with the same inputs gives the same bits."""
    ctrl = Unit(dist / f"{controller}.fmu")
    measurement = {"z": -0.01, "vz": 0.02, "phi": 0.003, "theta": -0.002, "p": 0.01, "F_cd_x": 0.2}
    ctrl.slave.enterInitializationMode()
    before_inputs = ctrl.get(["F", "tau_x", "tau_y"])
    ctrl.set(measurement)
    during = ctrl.get(ctrl.outputs)
    assert ctrl.get(["F", "tau_x", "tau_y"]) != before_inputs, "the command ignores inputs set in Initialization Mode"
    assert all(math.isfinite(v) for v in during)
    ctrl.slave.exitInitializationMode()
    assert ctrl.get(ctrl.outputs) == during
    ctrl.slave.doStep(0.0, STEP)
    first_step = ctrl.get(ctrl.outputs)
    ctrl.close()
    assert first_step == during, [(n, a, b) for n, a, b in zip(ctrl.outputs, during, first_step) if a != b]


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_masters_with_and_without_initialization_exchange_agree_with_the_reference(dist, controller):
    """Default scenario, 40 s: the two kinds of master give the same trajectory bit for bit,
    and both reproduce the committed reference (every 50 ms) bit for bit."""
    reference = read_reference(controller)
    record_every = round((reference["time"][1] - reference["time"][0]) / STEP)
    stop_time = float(reference["time"][-1])
    exchanging = closed_loop(dist, controller, stop_time, record_every, exchange_during_initialization=True)
    plain = closed_loop(dist, controller, stop_time, record_every, exchange_during_initialization=False)
    for name, values in exchanging.items():
        assert np.array_equal(values, plain[name]), (
            f"{name}: masters differ, first at row {np.argmax(values != plain[name])}"
        )
    # The reference's last row is the stop time (held outputs); the loops record the rows before it.
    n = len(plain["time"])
    common = [name for name in reference if name in plain]
    assert len(common) == len(reference), sorted(set(reference) - set(common))
    for name in common:
        differs = reference[name][:n] != plain[name]
        assert not differs.any(), (
            f"{name}: differs from the reference, first at t = {plain['time'][np.argmax(differs)]}"
        )
