"""Every packaged FMU through FMI 2.0 importers, beyond the packaging checks of
test_packaging.py: the exported symbol table, FMPy's FMU2Slave driven by hand (lifecycle,
illegal calls, state rollback, serialized state restored in a fresh process, corrupted and
foreign states), libcosim (libcosimpy, a multi-threaded master) and two instances stepped
from two threads.

All tests are parametrized over `fmu-pack list` (conftest.py) and use the FMUs the session's
`dist` fixture builds. Run from the repository root:
    .venv/bin/python -m pytest tests/python/test_fmi_importers.py -q
"""

from __future__ import annotations

import json
import math
import pathlib
import shutil
import struct
import subprocess
import sys
import threading
import zipfile
import zlib
from ctypes import byref

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

HERE = pathlib.Path(__file__).resolve().parent
HELPERS = HERE / "helpers"
sys.path.insert(0, str(HELPERS))

from fmi_harness import Instance, LoadedFmu, bits, first_difference, steps_for  # noqa: E402

PYTHON = sys.executable
CONTROLLERS = {"Foftsmc", "Ftsmc", "Pid"}

# The FMI 2.0 functions an FMI 2.0 Co-Simulation FMU must export: 27 common + 7 CS ones.
FMI2_COMMON = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
]
FMI2_CS = [
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
]
FMI2_CS_EXPORTS = FMI2_COMMON + FMI2_CS
assert len(FMI2_CS_EXPORTS) == 34 and len(set(FMI2_CS_EXPORTS)) == 34
# Every function of FMI 3.0.1's fmi3Functions.h (the standard requires all of them, even for
# interface types the FMU lacks): the same library serves the FMI 3.0 archive (dist/fmi3/).
FMI3_EXPORTS = [
    "fmi3" + name
    for name in [
        "GetVersion",
        "SetDebugLogging",
        "InstantiateModelExchange",
        "InstantiateCoSimulation",
        "InstantiateScheduledExecution",
        "FreeInstance",
        "EnterInitializationMode",
        "ExitInitializationMode",
        "EnterEventMode",
        "Terminate",
        "Reset",
        "GetFloat32",
        "GetFloat64",
        "GetInt8",
        "GetUInt8",
        "GetInt16",
        "GetUInt16",
        "GetInt32",
        "GetUInt32",
        "GetInt64",
        "GetUInt64",
        "GetBoolean",
        "GetString",
        "GetBinary",
        "GetClock",
        "SetFloat32",
        "SetFloat64",
        "SetInt8",
        "SetUInt8",
        "SetInt16",
        "SetUInt16",
        "SetInt32",
        "SetUInt32",
        "SetInt64",
        "SetUInt64",
        "SetBoolean",
        "SetString",
        "SetBinary",
        "SetClock",
        "GetNumberOfVariableDependencies",
        "GetVariableDependencies",
        "GetFMUState",
        "SetFMUState",
        "FreeFMUState",
        "SerializedFMUStateSize",
        "SerializeFMUState",
        "DeserializeFMUState",
        "GetDirectionalDerivative",
        "GetAdjointDerivative",
        "EnterConfigurationMode",
        "ExitConfigurationMode",
        "GetIntervalDecimal",
        "GetIntervalFraction",
        "GetShiftDecimal",
        "GetShiftFraction",
        "SetIntervalDecimal",
        "SetIntervalFraction",
        "SetShiftDecimal",
        "SetShiftFraction",
        "EvaluateDiscreteStates",
        "UpdateDiscreteStates",
        "EnterContinuousTimeMode",
        "CompletedIntegratorStep",
        "SetTime",
        "SetContinuousStates",
        "GetContinuousStateDerivatives",
        "GetEventIndicators",
        "GetContinuousStates",
        "GetNominalsOfContinuousStates",
        "GetNumberOfEventIndicators",
        "GetNumberOfContinuousStates",
        "EnterStepMode",
        "GetOutputDerivatives",
        "DoStep",
        "ActivateModelPartition",
    ]
]
assert len(FMI3_EXPORTS) == 75 and len(set(FMI3_EXPORTS)) == 75
EXPORTS = FMI2_CS_EXPORTS + FMI3_EXPORTS
# FMI 2.0 exports per interface: an FMU that declares <ModelExchange> also exports these.
FMI2_ME_EXPORTS = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
]


# ------------------------------------------------------------------------------------------
# fixtures


@pytest.fixture(scope="session")
def loaded(dist, tmp_path_factory):
    """name -> LoadedFmu, each FMU extracted once per session."""
    cache: dict[str, LoadedFmu] = {}

    def get(name: str) -> LoadedFmu:
        if name not in cache:
            unzip = tmp_path_factory.mktemp(f"unzipped-{name}")
            extract(str(dist / f"{name}.fmu"), str(unzip))
            cache[name] = LoadedFmu.open(dist / f"{name}.fmu", str(unzip))
        return cache[name]

    return get


@pytest.fixture
def fmu(loaded, fmu_name) -> LoadedFmu:
    return loaded(fmu_name)


def fresh(fmu: LoadedFmu, name: str = "instance", init: bool = True) -> Instance:
    inst = Instance(fmu, name)
    if init:
        inst.initialize()
    return inst


def assert_no_errors(inst: Instance) -> None:
    assert not inst.log.errors(), f"{inst.fmu.name} logged errors:\n{inst.log.text()}"


def assert_bit_identical(a: np.ndarray, b: np.ndarray, fmu: LoadedFmu, what: str) -> None:
    assert a.shape == b.shape, f"{what}: shapes {a.shape} vs {b.shape}"
    assert np.array_equal(bits(a), bits(b)), f"{what}: {first_difference(a, b, fmu)}"


# The controllers' issue asks for 20 s + 20 s at 1 ms; every FMU gets the same windows.
ROLLBACK_SECONDS = 20.0


# ------------------------------------------------------------------------------------------
# 1. exported symbols


@pytest.mark.parametrize("archive, so_dir", [(".", "linux64"), ("fmi3", "x86_64-linux")])
def test_exports_exactly_the_fmi2_cs_and_fmi3_functions(dist, fmu_name, tmp_path, archive, so_dir):
    nm = shutil.which("nm")
    assert nm, "nm (binutils) is not installed: run scripts/setup"
    so = f"binaries/{so_dir}/{fmu_name}.so"
    with zipfile.ZipFile(dist / archive / f"{fmu_name}.fmu") as z:
        z.extract(so, tmp_path)
    out = subprocess.run([nm, "-D", "--defined-only", str(tmp_path / so)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    defined: dict[str, str] = {}
    for line in out.stdout.splitlines():
        parts = line.split()
        assert len(parts) == 3, f"unexpected nm line: {line!r}"
        _, kind, name = parts
        if kind in ("w", "U"):
            continue
        defined[name.split("@")[0]] = kind
    model_exchange = read_model_description(str(dist / f"{fmu_name}.fmu")).modelExchange is not None
    exports = EXPORTS + (FMI2_ME_EXPORTS if model_exchange else [])
    missing = sorted(set(exports) - set(defined))
    extra = sorted(f"{n} ({k})" for n, k in defined.items() if n not in exports)
    assert not missing, f"{fmu_name}.so does not export {missing}"
    assert not extra, f"{fmu_name}.so exports more than the FMI 2.0 CS (and ME, if declared) and FMI 3.0 APIs: {extra}"
    wrong_kind = {n: k for n, k in defined.items() if k != "T"}
    assert not wrong_kind, f"FMI functions that are not global text symbols: {wrong_kind}"


# ------------------------------------------------------------------------------------------
# 2. lifecycle by hand, and illegal calls


def test_lifecycle_by_hand(fmu):
    inst = Instance(fmu, "lifecycle")
    s = inst.slave
    s.setupExperiment(startTime=0.0, stopTime=2.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    y0 = inst.outputs()
    assert np.all(np.isfinite(y0)), f"non-finite initial outputs {y0}"
    n = min(steps_for(fmu, 1.0), 1000)
    y = inst.run(0, n)
    assert y.shape == (n, len(fmu.real_outputs))
    bad = np.argwhere(~np.isfinite(y))
    assert len(bad) == 0, f"non-finite {fmu.real_outputs[bad[0][1]].name} at step {bad[0][0]}"
    assert not s.getBooleanStatus(3), "fmi2Terminated reported true during a normal run"
    if fmu.real_outputs:
        assert np.any(np.ptp(np.vstack([y0, y]), axis=0) > 0), "no Real output changed in 1 s"
    s.terminate()
    assert_no_errors(inst)
    inst.free()


def expect_error(call, inst: Instance, needle: str | None = None) -> None:
    """`call` must make FMPy raise FMICallException (status Error/Fatal), with a logged reason."""
    before = len(inst.log.messages)
    with pytest.raises(FMICallException) as exc:
        call()
    assert "status 3" in str(exc.value) or "status 4" in str(exc.value), str(exc.value)
    logged = [m for m in inst.log.messages[before:] if m[0] >= 3]
    assert logged, f"{exc.value} but nothing logged at Error/Fatal"
    if needle:
        assert any(needle in m[2] for m in logged), f"expected {needle!r} in {logged}"


def test_illegal_calls_raise_and_the_process_survives(fmu):
    h = fmu.step_size
    reference = fresh(fmu, "reference")
    y_ref = reference.run(0, 10)
    reference.free()

    # doStep before initialization: Error; the instance stays unusable except freeInstance.
    a = fresh(fmu, "early", init=False)
    expect_error(lambda: a.slave.doStep(0.0, h), a, "Illegal call sequence")
    expect_error(lambda: a.slave.doStep(0.0, h), a)
    expect_error(lambda: a.slave.setupExperiment(startTime=0.0), a)
    a.free()

    # exitInitializationMode without enter; doStep at the wrong communication point;
    # non-positive step; unknown value reference; setting an output.
    cases = {
        "exit before enter": lambda i: i.slave.exitInitializationMode(),
        "wrong communication point": lambda i: (i.initialize(), i.slave.doStep(0.5, h)),
        "zero step": lambda i: (i.initialize(), i.slave.doStep(0.0, 0.0)),
        "negative step": lambda i: (i.initialize(), i.slave.doStep(0.0, -h)),
        "NaN step": lambda i: (i.initialize(), i.slave.doStep(0.0, math.nan)),
        "unknown value reference": lambda i: (
            i.initialize(),
            i.slave.getReal([max(v.valueReference for v in fmu.md.modelVariables) + 1000]),
        ),
    }
    if fmu.real_outputs:
        cases["setReal on an output"] = lambda i: (
            i.initialize(),
            i.slave.setReal([fmu.real_outputs[0].valueReference], [1.0]),
        )
    fixed = [
        v for v in fmu.md.modelVariables if v.causality == "parameter" and v.variability == "fixed" and v.type == "Real"
    ]
    if fixed:
        cases["setReal on a fixed parameter after initialization"] = lambda i: (
            i.initialize(),
            i.slave.setReal([fixed[0].valueReference], [float(fixed[0].start)]),
        )
    for what, call in cases.items():
        inst = fresh(fmu, what, init=False)
        try:
            expect_error(lambda call=call, inst=inst: call(inst), inst)
        except AssertionError as e:
            raise AssertionError(f"{what}: {e}") from None
        inst.free()

    # The process survived, and a new instance runs exactly like the reference.
    b = fresh(fmu, "after-errors")
    assert_bit_identical(b.run(0, 10), y_ref, fmu, "instance created after the failed ones")
    assert_no_errors(b)
    b.free()


# ------------------------------------------------------------------------------------------
# 3. state rollback


def test_state_rollback_is_bit_identical(fmu):
    """Run 20 s, getFMUstate, run 20 s more; setFMUstate, run the same 20 s again with the same
    inputs: bit-identical. Also: getFMUstate has no side effect (a straight 40 s run of a fresh
    instance gives the same bits), and fmi2GetFMUstate reuses a non-NULL state."""
    n1 = steps_for(fmu, ROLLBACK_SECONDS)
    n2 = n1
    a = fresh(fmu, "rollback")
    a.run(0, n1)
    state = a.slave.getFMUstate()
    first = a.run(n1, n2)
    assert np.all(np.isfinite(first)), "non-finite outputs"
    assert np.any(np.ptp(first, axis=0) > 0), "outputs constant over the window: the test exercises nothing"

    # Reuse: writing the end state into a second, existing state object keeps its handle.
    end = a.slave.getFMUstate()
    handle = end.value
    a.slave.fmi2GetFMUstate(a.slave.component, byref(end))
    assert end.value == handle, "fmi2GetFMUstate did not reuse the non-NULL *FMUstate"
    after_end = a.run(n1 + n2, 5)

    a.slave.setFMUstate(state)
    second = a.run(n1, n2)
    assert_bit_identical(second, first, fmu, "rerun after setFMUstate")

    a.slave.setFMUstate(end)
    assert_bit_identical(a.run(n1 + n2, 5), after_end, fmu, "restoring the reused end state")

    straight = fresh(fmu, "straight")
    y = straight.run(0, n1 + n2)
    assert_bit_identical(y[n1:], first, fmu, "fresh instance without getFMUstate")
    straight.free()

    a.slave.freeFMUstate(state)
    a.slave.freeFMUstate(end)
    assert state.value is None or state.value == 0, "fmi2FreeFMUstate did not set *FMUstate to NULL"
    a.slave.terminate()
    assert_no_errors(a)
    a.free()


# ------------------------------------------------------------------------------------------
# 4. serialized state: fresh process, corruption, foreign FMU


def serialized_state_at(fmu: LoadedFmu, k: int, name: str = "source") -> tuple[Instance, bytes]:
    inst = fresh(fmu, name)
    inst.run(0, k)
    state = inst.slave.getFMUstate()
    blob = inst.slave.serializeFMUstate(state)
    inst.slave.freeFMUstate(state)
    return inst, blob


@pytest.mark.parametrize("init", [True, False], ids=["initialized", "instantiated-only"])
def test_serialized_state_continues_in_a_fresh_process(fmu, tmp_path, init):
    """Serialize at t1, restore in a NEW Python process into a new instance (initialized, or
    only instantiated), continue N steps: outputs and the serialized end state are
    bit-identical to the parent's own continuation."""
    k1 = steps_for(fmu, 5.0)
    n = steps_for(fmu, 5.0)
    a, blob = serialized_state_at(fmu, k1)
    assert blob[:8] == b"RSFMI2ST", blob[:16]
    assert fmu.guid.encode() in blob[:64], "the serialized state does not carry the GUID"
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(blob)
    mine = a.run(k1, n)
    end_state = a.slave.getFMUstate()
    my_end_blob = a.slave.serializeFMUstate(end_state)
    a.slave.freeFMUstate(end_state)
    assert_no_errors(a)
    a.free()

    out, out_state = tmp_path / "outputs.npy", tmp_path / "end.bin"
    cmd = [
        PYTHON,
        str(HELPERS / "continue_from_state.py"),
        str(fmu.path),
        str(state_file),
        str(k1),
        str(n),
        str(out),
        str(out_state),
    ] + ([] if init else ["--no-init"])
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"helper failed (rc {proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
    theirs = np.load(out)
    assert_bit_identical(theirs, mine, fmu, "continuation in a fresh process")
    assert out_state.read_bytes() == my_end_blob, "serialized end states differ between the processes"


def test_corrupted_serialized_state_is_rejected(fmu):
    """Truncated blobs and every single flipped byte are rejected with fmi2Error (FMPy raises);
    afterwards the instance can still be restarted from a stored state (FMI 2.0 section
    2.1.3: after fmi2Error, fmi2SetFMUstate may be tried) and continues bit-identically."""
    k1 = steps_for(fmu, 1.0)
    a, blob = serialized_state_at(fmu, k1)
    good = a.slave.getFMUstate()
    expected = a.run(k1, 20)

    def rejected(data: bytes, what: str) -> None:
        before = len(a.log.messages)
        try:
            st = a.slave.deSerializeFMUstate(data)
        except FMICallException:
            msgs = [m for m in a.log.messages[before:] if m[0] >= 3]
            assert msgs and "rejected" in msgs[-1][2], f"{what}: no rejection logged: {msgs}"
            return
        a.slave.freeFMUstate(st)
        pytest.fail(f"{a.fmu.name} accepted a serialized state with {what}")

    for length in sorted({0, 1, 8, 16, len(blob) // 2, len(blob) - 4, len(blob) - 1}):
        rejected(blob[:length], f"truncation to {length} of {len(blob)} bytes")
    rejected(blob + b"\0", "one byte appended")
    for pos in range(len(blob)):
        flipped = bytearray(blob)
        flipped[pos] ^= 0xFF
        rejected(bytes(flipped), f"byte {pos} of {len(blob)} flipped")

    a.slave.setFMUstate(good)
    assert_bit_identical(a.run(k1, 20), expected, fmu, "continuation after the rejected states")
    a.slave.freeFMUstate(good)
    a.free()


def other_fmu(name: str, names: tuple[str, ...]) -> str:
    """The FMU whose state we feed to `name`: Ftsmc <-> Foftsmc (same law, same library),
    otherwise the next registered FMU."""
    pairs = {"Foftsmc": "Ftsmc", "Ftsmc": "Foftsmc"}
    if name in pairs and pairs[name] in names:
        return pairs[name]
    return names[(names.index(name) + 1) % len(names)]


def test_state_of_another_fmu_is_rejected(fmu, loaded, fmu_names):
    names = fmu_names
    assert len(names) > 1, "need two FMUs"
    donor = loaded(other_fmu(fmu.name, names))
    d, blob = serialized_state_at(donor, steps_for(donor, 1.0), "donor")
    d.free()
    a = fresh(fmu, "receiver")
    expect_error(lambda: a.slave.deSerializeFMUstate(blob), a, "GUID")
    a.free()


# ------------------------------------------------------------------------------------------
# 5. libcosim


def test_libcosim_runs_the_fmu(fmu, tmp_path):
    """libcosim (via libcosimpy, in a subprocess) loads two instances of the FMU into one
    execution, runs 1 s at the FMU's DefaultExperiment step; both instances agree bit for bit,
    and its last values of every Real output equal FMPy's (same FMU,
    same steps, inputs at their start values) to round-off; for Oscillator x(1) = cos(2)."""
    step_ns = int(round(fmu.step_size * 1e9))
    stop_ns = 1_000_000_000
    vrs = [v.valueReference for v in fmu.real_outputs]
    out = tmp_path / "libcosim.json"
    cmd = [PYTHON, str(HELPERS / "libcosim_run.py"), str(fmu.path), str(step_ns), str(stop_ns), str(out), "2"]
    proc = subprocess.run(cmd + [str(v) for v in vrs], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, (
        f"libcosim run failed with rc {proc.returncode} (negative = killed by signal)\n"
        f"stdout:\n{proc.stdout[-4000:]}\nstderr:\n{proc.stderr[-4000:]}"
    )
    result = json.loads(out.read_text())
    assert min(result["added"]) >= 0, result
    assert result["observer_added"] is True, result
    assert result["ok"] is True, result
    assert result["status"]["current_time"] == stop_ns, result
    both = np.array(result["last"], dtype=np.float64)
    assert both.shape == (2, len(vrs))
    assert np.all(np.isfinite(both)), both
    # Two instances in one execution, stepped on libcosim's thread pool: identical.
    assert_bit_identical(both[:1], both[1:], fmu, "the two libcosim instances")
    last = both[0]

    ref = fresh(fmu, "fmpy-reference")
    y = ref.run(0, stop_ns // step_ns, apply_inputs=False)
    ref.free()
    # libcosim passes t and h converted from integer nanoseconds (h = 10^7 ns * 1e-9 is not the
    # double 0.01), so agreement is to round-off, not to the bit.
    scale = np.maximum(np.abs(y[-1]), 1.0)
    err = np.abs(last - y[-1]) / scale
    worst = int(np.argmax(err))
    assert err[worst] < 1e-10, (
        f"libcosim vs FMPy at t = 1 s: {fmu.real_outputs[worst].name} = {last[worst]!r} vs {y[-1][worst]!r}"
    )

    if fmu.name == "Oscillator":
        assert abs(last[[v.name for v in fmu.real_outputs].index("x")] - math.cos(2.0)) < 1e-9
    if fmu.name in CONTROLLERS:
        f = last[[v.name for v in fmu.real_outputs].index("F")]
        assert 0.0 <= f <= 65.78586000000001 + 1e-9, f"thrust {f} outside [thrust_min, thrust_max]"


# ------------------------------------------------------------------------------------------
# 6. two instances, two threads


def test_two_instances_in_two_threads(fmu):
    """Two instances of the same FMU, different input phases, stepped concurrently from two
    threads (ctypes releases the GIL during the FMU calls), give exactly the outputs of
    sequential runs."""
    n = min(steps_for(fmu, 5.0), 5000)
    sequential = []
    for variant in (0, 1):
        inst = fresh(fmu, f"sequential-{variant}")
        sequential.append(inst.run(0, n, variant=variant))
        inst.free()
    assert not np.array_equal(bits(sequential[0]), bits(sequential[1])), "variants must differ"

    instances = [fresh(fmu, f"threaded-{v}") for v in (0, 1)]
    results: list = [None, None]
    barrier = threading.Barrier(2)

    def work(v: int) -> None:
        try:
            barrier.wait()
            out = []
            for k in range(0, n, 100):  # chunks, so that the threads interleave
                out.append(instances[v].run(k, min(100, n - k), variant=v))
            results[v] = np.vstack(out)
        except BaseException as e:  # report in the main thread
            results[v] = e

    threads = [threading.Thread(target=work, args=(v,)) for v in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
        assert not t.is_alive(), "a stepping thread hangs"
    for v in (0, 1):
        assert isinstance(results[v], np.ndarray), f"thread {v} failed: {results[v]!r}"
        assert_bit_identical(results[v], sequential[v], fmu, f"threaded instance {v}")
        assert_no_errors(instances[v])
        instances[v].free()


# ------------------------------------------------------------------------------------------
# 7. a well-formed but out-of-range serialized state (found while fuzzing; see the report)


@pytest.mark.parametrize("controller", sorted(CONTROLLERS))
def test_state_with_out_of_range_parameter_is_rejected_not_hanging(loaded, fmu_names, controller, tmp_path):
    """A serialized state whose envelope is valid (magic, version, GUID, lengths, CRC-32
    recomputed) but whose sample_period is negative -- a value fmi2SetReal refuses as outside
    [1e-5, 0.1] -- must be rejected by fmi2DeSerializeFMUstate/fmi2SetFMUstate or at least make
    fmi2DoStep return an error; it must not make fmi2DoStep loop forever."""
    assert controller in fmu_names, f"{controller} is not registered"
    fmu = loaded(controller)
    marker = 0.00123456789  # a sample_period with a distinctive bit pattern
    inst = Instance(fmu, "crafted")
    inst.slave.setReal([fmu.vr("sample_period")], [marker])
    inst.initialize()
    inst.run(0, 10)
    state = inst.slave.getFMUstate()
    blob = bytearray(inst.slave.serializeFMUstate(state))
    inst.free()
    needle = struct.pack("<d", marker)
    assert blob.count(needle) >= 1, "sample_period not found in the serialized state"
    # Only the first copy: the field ControllerFmu::sample_period (it follows the law's
    # parameters). The built law's own copies are left alone: the sliding-mode laws' decoder
    # refuses a negative period in them by itself ("payload does not decode"), which would
    # hide whether the declared-range check of the restored parameters works.
    body = bytes(blob[:-4]).replace(needle, struct.pack("<d", -marker), 1)
    crafted = tmp_path / "crafted.bin"
    crafted.write_bytes(body + struct.pack("<I", zlib.crc32(body)))
    script = tmp_path / "try_crafted.py"
    script.write_text(
        "import sys, pathlib\n"
        f"sys.path.insert(0, {str(HELPERS)!r})\n"
        "from fmi_harness import Instance, LoadedFmu\n"
        "from fmpy.fmi1 import FMICallException\n"
        f"inst = Instance(LoadedFmu.open(pathlib.Path({str(fmu.path)!r})), 'crafted')\n"
        "inst.initialize()\n"
        "try:\n"
        f"    st = inst.slave.deSerializeFMUstate(pathlib.Path({str(crafted)!r}).read_bytes())\n"
        "    inst.slave.setFMUstate(st)\n"
        "    inst.run(10, 1)\n"
        "    print('accepted and stepped')\n"
        "except FMICallException as e:\n"
        "    print('rejected:', e, inst.log.errors())\n"
    )
    # The timeout only guards against a hang (a broken build would loop in fmi2DoStep); what
    # is asserted is the refusal and its reason.
    try:
        proc = subprocess.run([PYTHON, str(script)], capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        pytest.fail(
            f"{controller}: a CRC-valid serialized state with sample_period = {-marker} was accepted by "
            "fmi2DeSerializeFMUstate + fmi2SetFMUstate and the next fmi2DoStep did not return "
            "(ControllerFmu::advance: t_k = next_sample * sample_period never reaches t + h)"
        )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("rejected"), f"{controller}: {proc.stdout}"
    # The reason, not any error: the log names the variable, its value and its declared range.
    assert f"'sample_period' = {-marker}" in proc.stdout and "declared range" in proc.stdout, proc.stdout
