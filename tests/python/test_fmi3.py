"""The FMI 3.0 FMUs (dist/fmi3/) through FMPy: simulation, and the same numbers
as the FMI 2.0 FMUs (dist/) bit for bit, with plain FMPy loops on FMU3Slave and FMU2Slave:

- the open-loop plant and the closed loop (plant + each controller, the paper's 40 s at 1 ms,
  Gauss-Seidel with the controller first, wired by name);
- an FMI 3.0 serialized state (plant and controller) restored in a fresh Python process
  continues bit for bit (this file is also that process's script: `python test_fmi3.py
  continue ...`);
- a further FMI 3.0 importer from PyPI, fmu-manipulation-toolbox's container runtime, runs
  the closed loop.

Run from the repository root:
    .venv/bin/python -m pytest tests/python/test_fmi3.py -q
"""

from __future__ import annotations

import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

CONTROLLERS = ("Foftsmc", "Ftsmc", "Pid")
STEP = 1e-3
# The paper's scenario: 40 s at 1 ms (the arm moves from t = 10 s).
SCENARIO_STEPS = 40_000


class Unit:
    """One FMU instance behind FMPy's FMI 2.0 or FMI 3.0 API: initialize, get, set, step."""

    def __init__(self, path: pathlib.Path, name: str):
        self.md = read_model_description(str(path))
        self.version = 3 if self.md.fmiVersion.startswith("3") else 2
        cls = FMU3Slave if self.version == 3 else FMU2Slave
        self.slave = cls(
            guid=self.md.guid,
            unzipDirectory=extract(str(path)),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate()
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"]
        self.inputs = [v.name for v in self.md.modelVariables if v.causality == "input"]
        if self.version == 3:
            self.get, self.set = self.slave.getFloat64, self.slave.setFloat64
        else:
            self.get, self.set = self.slave.getReal, self.slave.setReal

    def initialize(self) -> None:
        if self.version == 3:
            self.slave.enterInitializationMode(startTime=0.0)
        else:
            self.slave.setupExperiment(startTime=0.0)
            self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def step(self, t: float, h: float) -> None:
        if self.version == 3:
            event, terminate, early, last = self.slave.doStep(t, h)
            # lastSuccessfulTime is the FMU's own time (start + the sum of the steps): t + h
            # within the round-off that the FMU tolerates on currentCommunicationPoint.
            reached = abs(last - (t + h)) <= 1e-9 * max(1.0, abs(t))
            assert (event, terminate, early) == (False, False, False) and reached, (event, terminate, early, last)
        else:
            self.slave.doStep(t, h)

    def get_state(self) -> bytes:
        if self.version == 3:
            state = self.slave.getFMUState()
            data = self.slave.serializeFMUState(state)
            self.slave.freeFMUState(state)
        else:
            state = self.slave.getFMUstate()
            data = self.slave.serializeFMUstate(state)
            self.slave.freeFMUstate(state)
        return data

    def set_state(self, data: bytes) -> None:
        if self.version == 3:
            self.slave.setFMUState(self.slave.deserializeFMUState(data))
        else:
            self.slave.setFMUstate(self.slave.deSerializeFMUstate(data))

    def free(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()


class Loop:
    """Plant + controller wired by name, Gauss-Seidel with the controller first."""

    def __init__(self, plant: Unit, controller: Unit):
        self.plant, self.controller = plant, controller
        self.to_controller = [n for n in controller.inputs if n in plant.vr and n in plant.outputs]
        self.to_plant = [n for n in plant.inputs if n in controller.outputs]
        assert self.to_controller and self.to_plant, "no connections by name"
        self.plant_out = [plant.vr[n] for n in self.to_controller]
        self.controller_in = [controller.vr[n] for n in self.to_controller]
        self.controller_out = [controller.vr[n] for n in self.to_plant]
        self.plant_in = [plant.vr[n] for n in self.to_plant]
        self.recorded = [plant.vr[n] for n in plant.outputs]

    def run(self, k0: int, n: int) -> np.ndarray:
        rows = np.empty((n, len(self.recorded) + len(self.to_plant)))
        for row, k in enumerate(range(k0, k0 + n)):
            t = k * STEP
            self.controller.set(self.controller_in, self.plant.get(self.plant_out))
            self.controller.step(t, STEP)
            command = self.controller.get(self.controller_out)
            self.plant.set(self.plant_in, command)
            self.plant.step(t, STEP)
            rows[row, : len(self.recorded)] = self.plant.get(self.recorded)
            rows[row, len(self.recorded) :] = command
        return rows


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def assert_bit_identical(a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert a.shape == b.shape, f"{what}: shapes {a.shape} vs {b.shape}"
    differ = np.argwhere(bits(a) != bits(b))
    assert differ.size == 0, (
        f"{what}: first difference at (step, column) {tuple(differ[0])}: "
        f"{a[tuple(differ[0])]!r} vs {b[tuple(differ[0])]!r}"
    )


def fmu_path(dist: pathlib.Path, name: str, version: int) -> pathlib.Path:
    return dist / "fmi3" / f"{name}.fmu" if version == 3 else dist / f"{name}.fmu"


def closed_loop(dist: pathlib.Path, controller: str, plant_version: int, controller_version: int, n: int) -> np.ndarray:
    plant = Unit(fmu_path(dist, "AerialManipulator", plant_version), "plant")
    law = Unit(fmu_path(dist, controller, controller_version), "controller")
    plant.initialize()
    law.initialize()
    rows = Loop(plant, law).run(0, n)
    plant.free()
    law.free()
    return rows


# ------------------------------------------------------------------------------------------
# importers: validation and simulation


# Layout, FMPy validation and fmutool -check of both archives: test_packaging.py.


def test_fmi3_description_matches_fmi2(dist, fmu_name):
    """Same token/GUID, same variables and value references; `time` is added."""
    md2 = read_model_description(str(dist / f"{fmu_name}.fmu"))
    md3 = read_model_description(str(dist / "fmi3" / f"{fmu_name}.fmu"))
    assert md3.fmiVersion == "3.0" and md3.guid == md2.guid

    def unit(v):  # FMI 3.0: through the declared type
        return v.unit or (v.declaredType.unit if v.declaredType is not None else None)

    names3 = {v.name: (v.valueReference, v.causality, v.variability, unit(v)) for v in md3.modelVariables}
    time = names3.pop("time")
    assert time == (len(md2.modelVariables), "independent", "continuous", "s")
    assert names3 == {v.name: (v.valueReference, v.causality, v.variability, v.unit) for v in md2.modelVariables}
    cs = md3.coSimulation
    # FMPy keeps its FMI 2.0 attribute names (canGetAndSetFMUstate) for the FMI 3.0 flags.
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.canHandleVariableCommunicationStepSize
    assert not cs.providesIntermediateUpdate and not cs.hasEventMode


def test_fmpy_simulate_fmu_gives_the_fmi2_result(dist, fmu_name):
    """simulate_fmu on both versions (default experiment, first 2 s): the same numbers."""
    results = [
        simulate_fmu(str(fmu_path(dist, fmu_name, version)), stop_time=2.0, output_interval=0.01) for version in (2, 3)
    ]
    names = [n for n in results[0].dtype.names if n != "time"]
    assert names and names == [n for n in results[1].dtype.names if n != "time"]
    for name in names:
        assert_bit_identical(results[0][name], results[1][name], f"{fmu_name}.{name}")


# ------------------------------------------------------------------------------------------
# the same numbers: open loop and closed loop, FMPy FMU3Slave vs FMU2Slave


def test_open_loop_plant_bit_identical(dist):
    """The plant alone (default inputs, arm motion from 10 s), 12 s at 1 ms."""
    traces = []
    for version in (2, 3):
        plant = Unit(fmu_path(dist, "AerialManipulator", version), "plant")
        plant.initialize()
        recorded = [plant.vr[n] for n in plant.outputs]
        rows = np.empty((12_000, len(recorded)))
        for k in range(rows.shape[0]):
            plant.step(k * STEP, STEP)
            rows[k] = plant.get(recorded)
        plant.free()
        traces.append(rows)
    assert_bit_identical(traces[0], traces[1], "open-loop plant, FMI 2.0 vs FMI 3.0")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_closed_loop_scenario_bit_identical(dist, controller):
    """The paper's scenario, 40 s at 1 ms: FMI 3.0 plant + controller against FMI 2.0 ones."""
    fmi2 = closed_loop(dist, controller, 2, 2, SCENARIO_STEPS)
    fmi3 = closed_loop(dist, controller, 3, 3, SCENARIO_STEPS)
    assert np.isfinite(fmi2).all()
    assert_bit_identical(fmi2, fmi3, f"{controller} closed loop, FMI 2.0 vs FMI 3.0")


def test_mixed_pair_bit_identical(dist):
    """An FMI 3.0 plant with an FMI 2.0 controller (and the reverse), 5 s."""
    reference = closed_loop(dist, "Foftsmc", 2, 2, 5000)
    assert_bit_identical(reference, closed_loop(dist, "Foftsmc", 3, 2, 5000), "FMI 3.0 plant + FMI 2.0 Foftsmc")
    assert_bit_identical(reference, closed_loop(dist, "Foftsmc", 2, 3, 5000), "FMI 2.0 plant + FMI 3.0 Foftsmc")


def test_serialized_state_continues_in_a_fresh_process(dist, tmp_path):
    """Foftsmc closed loop: 2 s, serialize both FMI 3.0 states, continue 2 s here and in a new
    Python process from the bytes: the same numbers."""
    plant = Unit(fmu_path(dist, "AerialManipulator", 3), "plant")
    law = Unit(fmu_path(dist, "Foftsmc", 3), "controller")
    plant.initialize()
    law.initialize()
    loop = Loop(plant, law)
    loop.run(0, 2000)
    (tmp_path / "plant.bin").write_bytes(plant.get_state())
    (tmp_path / "controller.bin").write_bytes(law.get_state())
    here = loop.run(2000, 2000)
    plant.free()
    law.free()
    out = tmp_path / "continued.npy"
    args = [str(fmu_path(dist, "AerialManipulator", 3)), str(fmu_path(dist, "Foftsmc", 3)), str(tmp_path), str(out)]
    done = subprocess.run([sys.executable, __file__, "continue", *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert_bit_identical(here, np.load(out), "continued in a fresh process")


# ------------------------------------------------------------------------------------------
# a further FMI 3.0 importer: fmu-manipulation-toolbox's container runtime (C, PyPI)


def container(dist: pathlib.Path, version: int, work: pathlib.Path) -> np.ndarray:
    """Plant + Foftsmc wired by name inside an FMU container of FMI version `version` (its C
    runtime imports and steps both FMUs every 1 ms, Jacobi), simulated by FMPy for 40 s."""
    from fmu_manipulation_toolbox.container import FMUContainer

    fmus = work / f"fmi{version}"
    fmus.mkdir()
    for name in ("AerialManipulator", "Foftsmc"):
        (fmus / f"{name}.fmu").write_bytes(fmu_path(dist, name, version).read_bytes())
    c = FMUContainer(f"Loop{version}", fmus, fmi_version=version)
    c.get_fmu("Foftsmc.fmu")
    c.get_fmu("AerialManipulator.fmu")
    for name in ("z", "x", "theta"):
        c.add_output("AerialManipulator.fmu", name, f"plant_{name}")
    c.add_implicit_rule(auto_input=False, auto_output=True, auto_link=True)
    c.make_fmu(f"Loop{version}.fmu", step_size=STEP)
    path = fmus / f"Loop{version}.fmu"
    assert validate_fmu(str(path)) == []
    return simulate_fmu(str(path), stop_time=40.0, output_interval=0.05)


def test_fmu_container_runs_the_closed_loop(dist, tmp_path):
    """The FMI 3.0 container (embedding the FMI 3.0 FMUs) hovers at 1 m through the arm
    motion, and gives the FMI 2.0 container's numbers bit for bit."""
    fmi3 = container(dist, 3, tmp_path)
    fmi2 = container(dist, 2, tmp_path)
    after_take_off = fmi3["time"] >= 5.0
    assert np.abs(fmi3["plant_z"][after_take_off] + 1.0).max() < 0.01
    assert np.abs(fmi3["plant_theta"]).max() < 0.01
    assert fmi3.dtype.names == fmi2.dtype.names
    for name in fmi3.dtype.names:
        assert_bit_identical(np.asarray(fmi2[name], dtype=np.float64), np.asarray(fmi3[name], dtype=np.float64), name)


def continue_in_this_process(plant_fmu: str, controller_fmu: str, state_dir: str, out: str) -> None:
    """The fresh process: restore both states and run steps 2000..3999."""
    plant = Unit(pathlib.Path(plant_fmu), "plant")
    law = Unit(pathlib.Path(controller_fmu), "controller")
    plant.initialize()
    law.initialize()
    plant.set_state((pathlib.Path(state_dir) / "plant.bin").read_bytes())
    law.set_state((pathlib.Path(state_dir) / "controller.bin").read_bytes())
    np.save(out, Loop(plant, law).run(2000, 2000))
    plant.free()
    law.free()


if __name__ == "__main__" and sys.argv[1:2] == ["continue"]:
    continue_in_this_process(*sys.argv[2:6])
