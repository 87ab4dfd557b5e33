"""The native engine (`aerialfmu_native`, crate master/python: the Rust master as a Python
extension, built and installed into .venv by scripts/setup) against the FMPy master
(scripts/cosim): the default 40 s scenario with each controller gives the same bits in every
common column, and one Engine runs many cases in-process with the FMUs loaded once.
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import aerialfmu_native  # built and installed by scripts/setup  # noqa: E402
from aerialfmu.cosim import scenario  # noqa: E402


def fmu(dist: pathlib.Path, name: str) -> str:
    return str(dist / f"{name}.fmu")


@pytest.fixture(scope="module")
def engine():
    return aerialfmu_native.Engine()


def assert_same_bits(native: dict, fmpy, what: str) -> None:
    common = [n for n in fmpy.names if n in native]
    assert len(common) >= 30, f"too few common columns: {sorted(native)}"
    assert len(native["time"]) == len(fmpy.time)
    for name in common:
        a = np.ascontiguousarray(native[name]).view(np.uint64)
        b = np.ascontiguousarray(fmpy[name], dtype=np.float64).view(np.uint64)
        assert np.array_equal(a, b), f"{what}.{name}: first difference at row {np.argmax(a != b)}"


@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_native_engine_equals_fmpy_master_bit_for_bit(dist, engine, controller):
    native = engine.run_case(fmu(dist, "AerialManipulator"), fmu(dist, controller), {}, stop_time=40.0, step=1e-3)
    fmpy = scenario.run(controller, dist=dist)
    assert len(fmpy.time) == 40_001
    assert_same_bits(native, fmpy, controller)


@pytest.mark.parametrize(
    "controller, algorithm, step, record_every",
    [
        ("Ftsmc", "jacobi", 1e-3, 1),
        ("Pid", "jacobi", 2e-3, 1),
        ("Foftsmc", "gauss-seidel", 5e-4, 7),
    ],
)
def test_other_algorithms_and_steps_equal_fmpy_master(dist, engine, controller, algorithm, step, record_every):
    """The co-simulation family of a robustness study (12 s, a parameter set too)."""
    settings = scenario.Settings(algorithm=algorithm)
    settings.add("plant", "arm_q1_amplitude", 0.3)
    native = engine.run_case(
        fmu(dist, "AerialManipulator"),
        fmu(dist, controller),
        {"plant.arm_q1_amplitude": 0.3},
        stop_time=12.0,
        step=step,
        algorithm=algorithm,
        record_every=record_every,
    )
    fmpy = scenario.run(controller, dist=dist, stop_time=12.0, step=step, record_every=record_every, settings=settings)
    assert_same_bits(native, fmpy, f"{controller} {algorithm} {step}")


def test_parameters_and_loaded_fmus_are_kept(dist, engine):
    plant, controller = fmu(dist, "AerialManipulator"), fmu(dist, "Pid")
    base = engine.run_case(plant, controller, {}, stop_time=2.0, step=1e-3, record_every=10)
    assert len(base["time"]) == 201 and base["time"][-1] == 2.0
    moved = engine.run_case(
        plant, controller, {"plant.x0": 0.25, "controller.takeoff_x": 0.25}, stop_time=2.0, step=1e-3, record_every=10
    )
    assert moved["x"][0] == 0.25 and not np.array_equal(moved["x"], base["x"])
    again = engine.run_case(plant, controller, {}, stop_time=2.0, step=1e-3, record_every=10)
    assert all(np.array_equal(again[k], base[k]) for k in base)
    assert plant in map(str, engine.loaded()) and controller in map(str, engine.loaded())


@pytest.mark.parametrize(
    "bad, error, text",
    [
        ({"plant.no_such_parameter": 1.0}, ValueError, "no_such_parameter"),
        ({"pilot.x0": 1.0}, ValueError, "plant.NAME=VALUE"),
        ({"plant.x0": [1.0]}, ValueError, "expected a float"),
    ],
)
def test_bad_requests_raise_value_error(dist, engine, bad, error, text):
    with pytest.raises(error, match=text):
        engine.run_case(fmu(dist, "AerialManipulator"), fmu(dist, "Pid"), bad, stop_time=0.01, step=1e-3)


def test_bad_step_algorithm_and_missing_file(dist, engine, tmp_path):
    plant, controller = fmu(dist, "AerialManipulator"), fmu(dist, "Pid")
    with pytest.raises(ValueError, match="whole number of steps"):
        engine.run_case(plant, controller, {}, stop_time=0.0105, step=1e-3)
    with pytest.raises(ValueError, match="gauss-seidel or jacobi but got 'newton'"):  # main's Algorithm::parse
        engine.run_case(plant, controller, {}, stop_time=0.01, step=1e-3, algorithm="newton")
    with pytest.raises(RuntimeError, match="not found"):
        engine.run_case(str(tmp_path / "missing.fmu"), controller, {}, stop_time=0.01, step=1e-3)


def test_sensors_chain_equals_the_fmpy_master_bit_for_bit(dist, engine):
    """plant -> Sensors -> controller with motion-capture + IMU noise and sample-and-hold
    (the study's sensor family): every column of the native run equals the FMPy master's run
    with the same explicit connections (the study's FMPy engine wiring)."""
    from aerialfmu.cosim.sensors import sensors_cosimulation
    from aerialfmu.study import families

    sensors_start = {**families.SENSOR_PRESET, "seed": 12345}
    paths = {"plant": dist / "AerialManipulator.fmu", "sensors": dist / "Sensors.fmu", "controller": dist / "Ftsmc.fmu"}
    sim = sensors_cosimulation(
        paths["plant"], paths["sensors"], paths["controller"], start_values={"sensors": sensors_start}
    )
    fmpy = sim.run(12.0, 1e-3)
    native = engine.run_case(
        str(paths["plant"]),
        str(paths["controller"]),
        {f"sensors.{k}": v for k, v in sensors_start.items()},
        stop_time=12.0,
        step=1e-3,
        sensors_fmu=str(paths["sensors"]),
    )
    assert sorted(native) == sorted(fmpy.names)  # same columns, same names (plant.x, sensors.x, ...)
    assert_same_bits(native, fmpy, "sensors chain")
    # The noise reaches the controller: its measured x differs from the plant's.
    assert not np.array_equal(native["plant.x"], native["sensors.x"])


def test_record_selects_columns_with_the_same_bits(dist, engine):
    plant, controller = fmu(dist, "AerialManipulator"), fmu(dist, "Foftsmc")
    full = engine.run_case(plant, controller, {}, stop_time=2.0, step=1e-3)
    some = engine.run_case(
        plant, controller, {}, stop_time=2.0, step=1e-3, record=["plant.x", "theta", "controller.x_r"]
    )
    assert list(some) == ["time", "x", "theta", "x_r"]
    assert all(np.array_equal(some[k].view(np.uint64), full[k].view(np.uint64)) for k in some)
    with pytest.raises(ValueError, match="no FMU has a Real output 'nope'"):
        engine.run_case(plant, controller, {}, stop_time=0.01, step=1e-3, record=["nope"])
    with pytest.raises(ValueError, match="sensors_fmu needs a controller_fmu"):
        engine.run_case(plant, None, {}, stop_time=0.01, step=1e-3, sensors_fmu=fmu(dist, "Sensors"))
