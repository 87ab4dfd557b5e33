"""The Sensors FMU between plant and controller, through FMPy.

- Wiring by the naming scheme (docs/models.md, "The sensors"): for every Sensors input `NAME_true`,
  plant.NAME -> sensors.NAME_true and sensors.NAME -> controller.NAME; every other controller
  input from the plant output of the same name; controller outputs -> plant inputs by name.
- With zero noise the plant -> Sensors -> controller loop is bit-identical to plant ->
  controller (the Sensors outputs follow their inputs directly at each sample).
- With noise: reproducible by seed, different across seeds, and the noise is exactly the
  documented algorithm (SplitMix64 -> Xoshiro256++ -> polar method, reimplemented below).
- A serialized state restored in a fresh process continues the noise sequence bit for bit.

The generic tests (test_fmi_importers.py, test_packaging.py: FMPy validation, lifecycle,
corrupted states, ...) cover Sensors as a registered FMU.
"""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

H = 1e-3
STEPS = 3000  # 3 s: take-off, while the fractional memories fill and the loops react to noise

# Motion capture + IMU (the preset of docs/models.md, the `sensors::motion_capture_imu()` values).
NOISY = {
    "sigma_position": 5e-4,
    "sample_period_position": 5e-3,
    "sigma_attitude": 1e-3,
    "sample_period_attitude": 5e-3,
    "sigma_velocity": 1e-2,
    "sample_period_velocity": 5e-3,
    "sigma_rate": 2.6e-3,
    "sample_period_rate": 1e-3,
}


class Unit:
    """One FMU2Slave with name -> value reference and its start values applied."""

    def __init__(self, dist: pathlib.Path, name: str, tmp: pathlib.Path, start: dict | None = None):
        path = dist / f"{name}.fmu"
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=extract(str(path), str(tmp / name)),
            modelIdentifier=name,
            instanceName=name,
        )
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        for key, value in (start or {}).items():
            if self.types[key] == "Integer":
                self.slave.setInteger([self.vr[key]], [int(value)])
            else:
                self.slave.setReal([self.vr[key]], [float(value)])

    def names(self, causality: str) -> list[str]:
        return [v.name for v in self.md.modelVariables if v.causality == causality and v.type == "Real"]


def sensor_wiring(plant: Unit, sensors: Unit | None, controller: Unit):
    """(source unit, output, destination unit, input) in the order the loop sets them."""
    to_sensors, to_controller = [], []
    measured = set()
    if sensors is not None:
        for name in sensors.names("input"):
            assert name.endswith("_true"), name
            measured.add(name[: -len("_true")])
            to_sensors.append((plant, name[: -len("_true")], sensors, name))
    for name in controller.names("input"):
        source = sensors if name in measured else plant
        if name in source.vr:
            to_controller.append((source, name, controller, name))
    to_plant = [(controller, n, plant, n) for n in plant.names("input") if n in controller.vr]
    return to_sensors, to_controller, to_plant


def batched(connections):
    """The connections as one (source, output vrs, destination, input vrs) per unit pair."""
    groups: dict[tuple[int, int], tuple] = {}
    for src, out, dst, inp in connections:
        group = groups.setdefault((id(src), id(dst)), (src, [], dst, []))
        group[1].append(src.vr[out])
        group[3].append(dst.vr[inp])
    return list(groups.values())


def transfer(batches) -> None:
    for src, outs, dst, ins in batches:
        dst.slave.setReal(ins, src.slave.getReal(outs))


def closed_loop(dist, tmp, controller_name: str, sensors_start: dict | None, steps: int = STEPS) -> np.ndarray:
    """Gauss-Seidel, fixed step, controller first; Sensors (if any) between plant and
    controller. Returns the plant's Real outputs after each step, shape (steps, outputs)."""
    plant = Unit(dist, "AerialManipulator", tmp)
    controller = Unit(dist, controller_name, tmp)
    sensors = Unit(dist, "Sensors", tmp, sensors_start) if sensors_start is not None else None
    units = [u for u in (controller, sensors, plant) if u is not None]
    to_sensors, to_controller, to_plant = map(batched, sensor_wiring(plant, sensors, controller))
    for u in units:
        u.slave.enterInitializationMode()
    for u in units:
        u.slave.exitInitializationMode()
    plant_out = [plant.vr[n] for n in plant.names("output")]
    rows = np.empty((steps, len(plant_out)))
    for k in range(steps):
        t = k * H
        transfer(to_sensors)
        transfer(to_controller)
        controller.slave.doStep(t, H)
        transfer(to_plant)
        plant.slave.doStep(t, H)
        if sensors is not None:
            sensors.slave.doStep(t, H)
        rows[k] = plant.slave.getReal(plant_out)
    for u in units:
        u.slave.terminate()
        u.slave.freeInstance()
    return rows


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def test_sensors_fmu_validates(dist):
    problems = validate_fmu(str(dist / "Sensors.fmu"))
    assert problems == [], problems


def test_outputs_declare_their_inputs(dist):
    md = read_model_description(str(dist / "Sensors.fmu"))
    deps = {u.variable.name: [d.name for d in u.dependencies] for u in md.outputs}
    assert len(deps) == 12
    assert all(inputs == [f"{out}_true"] for out, inputs in deps.items()), deps


@pytest.mark.parametrize("controller", ["Foftsmc", "Pid"])
def test_zero_noise_is_bit_identical_to_the_direct_loop(dist, tmp_path, controller):
    direct = closed_loop(dist, tmp_path / "direct", controller, None)
    through = closed_loop(dist, tmp_path / "through", controller, {"seed": 12345})
    assert np.isfinite(direct).all()
    assert np.array_equal(bits(direct), bits(through)), "the zero-noise Sensors FMU changed the loop"


def test_noise_is_reproducible_by_seed(dist, tmp_path):
    a = closed_loop(dist, tmp_path / "a", "Foftsmc", {"seed": 7, **NOISY})
    b = closed_loop(dist, tmp_path / "b", "Foftsmc", {"seed": 7, **NOISY})
    c = closed_loop(dist, tmp_path / "c", "Foftsmc", {"seed": 8, **NOISY})
    clean = closed_loop(dist, tmp_path / "clean", "Foftsmc", None)
    assert np.array_equal(bits(a), bits(b)), "same seed, different trajectories"
    assert not np.array_equal(a, c), "different seeds gave the same trajectory"
    assert np.isfinite(a).all() and np.isfinite(c).all()
    # The noise moves the trajectory, but the loop still flies: within 5 cm of the clean run.
    z = [
        v.name
        for v in read_model_description(str(dist / "AerialManipulator.fmu")).modelVariables
        if v.causality == "output" and v.type == "Real"
    ].index("z")
    deviation = np.abs(a[:, z] - clean[:, z]).max()
    print(f"largest z deviation from the clean run: {deviation:.3e} m")
    assert 0.0 < deviation < 0.05, deviation


# ---- The documented algorithm, reimplemented independently ---------------------------------

MASK = (1 << 64) - 1


def _rotl(x: int, k: int) -> int:
    return ((x << k) | (x >> (64 - k))) & MASK


def reference_normals(seed: int, stream: int, count: int) -> list[float]:
    """SplitMix64 seeding, `stream` jumps of Xoshiro256++, polar method (pairs)."""
    s, state = seed, []
    for _ in range(4):  # SplitMix64
        s = (s + 0x9E3779B97F4A7C15) & MASK
        z = ((s ^ (s >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        state.append(z ^ (z >> 31))

    def next_u64() -> int:
        result = (_rotl((state[0] + state[3]) & MASK, 23) + state[0]) & MASK
        t = (state[1] << 17) & MASK
        state[2] ^= state[0]
        state[3] ^= state[1]
        state[1] ^= state[2]
        state[0] ^= state[3]
        state[2] ^= t
        state[3] = _rotl(state[3], 45)
        return result

    jump = (0x180EC6D33CFD0ABA, 0xD5A61266F0C9392C, 0xA9582618E03FC9AA, 0x39ABDC4529B1661C)
    for _ in range(stream):  # the generator's jump(): 2^128 steps
        acc = [0, 0, 0, 0]
        for word in jump:
            for b in range(64):
                if (word >> b) & 1:
                    acc = [a ^ x for a, x in zip(acc, state)]
                next_u64()
        state[:] = acc
    out: list[float] = []
    while len(out) < count:
        a = 2.0 * ((next_u64() >> 11) * 2.0**-53) - 1.0
        b = 2.0 * ((next_u64() >> 11) * 2.0**-53) - 1.0
        r = a * a + b * b
        if 0.0 < r < 1.0:
            f = math.sqrt(-2.0 * math.log(r) / r)
            out += [a * f, b * f]
    return out


def test_noise_is_the_documented_algorithm(dist, tmp_path):
    """Inputs 0, sigma 1, every communication point: the outputs are the normal numbers, three
    per group and sample from stream g (the fourth of each two pairs discarded)."""
    groups = ["position", "attitude", "velocity", "rate"]
    sensors = Unit(dist, "Sensors", tmp_path, {"seed": 2024, **{f"sigma_{g}": 1.0 for g in groups}})
    outputs = sensors.names("output")
    sensors.slave.enterInitializationMode()
    sensors.slave.exitInitializationMode()
    n = 50
    got = np.empty((n, 12))
    for k in range(n):
        got[k] = sensors.slave.getReal([sensors.vr[o] for o in outputs])
        sensors.slave.doStep(k * H, H)
    for g in range(4):
        ref = np.array(reference_normals(2024, g, 4 * n)).reshape(n, 4)[:, :3]
        # Python's math.log is glibc's, the FMU's the libm crate's (musl's algorithm, the same
        # on every platform): they differ in the last bit for a few arguments (measured: 8 of
        # 600 numbers by 1-2 ulp). Same signs, so the bit patterns' distance is the ulp count.
        ulps = np.abs(bits(got[:, 3 * g : 3 * g + 3]).astype(np.int64) - bits(ref).astype(np.int64))
        assert ulps.max() <= 4 and (ulps == 0).mean() > 0.9, (groups[g], ulps.max(), (ulps != 0).sum())
    assert abs(got.mean()) < 0.1 and 0.85 < got.std() < 1.15


FRESH_PROCESS = r"""
import sys, numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
path, state_file, k0, n, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
md = read_model_description(path)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier="Sensors", instanceName="fresh")
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode(); s.exitInitializationMode()
s.setFMUstate(s.deSerializeFMUstate(open(state_file, "rb").read()))
ins = [vr[v.name] for v in md.modelVariables if v.causality == "input"]
outs = [vr[v.name] for v in md.modelVariables if v.causality == "output"]
rows = []
for k in range(k0, k0 + n):
    s.setReal(ins, [0.01 * k + j for j in range(len(ins))])
    rows.append(s.getReal(outs))
    s.doStep(k * 1e-3, 1e-3)
np.save(out, np.array(rows))
"""


def test_serialized_state_continues_the_noise_in_a_fresh_process(dist, tmp_path):
    sensors = Unit(dist, "Sensors", tmp_path, {"seed": 99, **NOISY})
    ins, outs = sensors.names("input"), sensors.names("output")
    sensors.slave.enterInitializationMode()
    sensors.slave.exitInitializationMode()

    def steps(k0: int, n: int) -> np.ndarray:
        rows = []
        for k in range(k0, k0 + n):
            sensors.slave.setReal([sensors.vr[i] for i in ins], [0.01 * k + j for j in range(len(ins))])
            rows.append(sensors.slave.getReal([sensors.vr[o] for o in outs]))
            sensors.slave.doStep(k * H, H)
        return np.array(rows)

    steps(0, 123)  # mid-way between two 5 ms samples
    state = sensors.slave.getFMUstate()
    (tmp_path / "state.bin").write_bytes(sensors.slave.serializeFMUstate(state))
    mine = steps(123, 200)
    out = tmp_path / "theirs.npy"
    proc = subprocess.run(
        [
            sys.executable,
            "-c",
            FRESH_PROCESS,
            str(dist / "Sensors.fmu"),
            str(tmp_path / "state.bin"),
            "123",
            "200",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    theirs = np.load(out)
    assert np.array_equal(bits(mine), bits(theirs))
    assert len(np.unique(mine[:, 0])) > 30, "no noise in the continuation"
    # In-process rollback too.
    sensors.slave.setFMUstate(state)
    assert np.array_equal(bits(steps(123, 200)), bits(mine))
