"""Shared FMPy plumbing for test_fmi_importers.py and the helper scripts it runs in fresh
processes (continue_from_state.py): loading an FMU as an FMPy `FMU2Slave` with a logger that
records the FMU's messages, the deterministic synthetic inputs, and a stepping loop with
preallocated ctypes buffers (FMPy's high-level setReal/getReal build new arrays each call).

Both processes must compute exactly the same inputs, so the input signals live here only.
"""

from __future__ import annotations

import os
import pathlib
import threading
from ctypes import c_double, c_uint
from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2False

from aerialfmu import fmpy_logging

STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


@dataclass
class LoadedFmu:
    """An FMU archive, its parsed modelDescription.xml and where it is extracted."""

    path: pathlib.Path
    unzip_dir: str
    md: object
    name: str
    guid: str
    step_size: float
    real_inputs: list  # ScalarVariable objects
    real_outputs: list

    @classmethod
    def open(cls, fmu_path: pathlib.Path, unzip_dir: str | None = None) -> LoadedFmu:
        md = read_model_description(str(fmu_path))
        if unzip_dir is None:
            unzip_dir = extract(str(fmu_path))
        assert md.coSimulation is not None, f"{fmu_path.name}: no <CoSimulation> element"
        assert md.defaultExperiment is not None and md.defaultExperiment.stepSize, (
            f"{fmu_path.name}: no DefaultExperiment/@stepSize"
        )
        return cls(
            path=pathlib.Path(fmu_path),
            unzip_dir=str(unzip_dir),
            md=md,
            name=md.coSimulation.modelIdentifier,
            guid=md.guid,
            step_size=float(md.defaultExperiment.stepSize),
            real_inputs=[v for v in md.modelVariables if v.causality == "input" and v.type == "Real"],
            real_outputs=[v for v in md.modelVariables if v.causality == "output" and v.type == "Real"],
        )

    def vr(self, name: str) -> int:
        for v in self.md.modelVariables:
            if v.name == name:
                return v.valueReference
        raise KeyError(f"{self.name} has no variable {name!r}")


@dataclass
class Log:
    """The messages an FMU instance sent to its logger: (status, category, message)."""

    messages: list = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def errors(self) -> list:
        return [m for m in self.messages if m[0] >= 3]

    def text(self) -> str:
        return "\n".join(f"[{STATUS[s] if 0 <= s < 6 else s}] {c}: {m}" for s, c, m in self.messages)


def make_callbacks(log: Log) -> fmi2CallbackFunctions:
    """fmi2CallbackFunctions whose logger records into `log`.

    Through aerialfmu.fmpy_logging: FMPy's C proxy (which formats the variadic message) holds
    ONE process-global Python callback, so a callback per instance would be freed while other
    instances still log through the proxy (that crashed a later simulate_fmu in fmi2DoStep)."""

    def sink(status: int, category: str, message: str) -> None:
        with log.lock:
            log.messages.append((status, category, message))

    return fmpy_logging.callbacks(sink=sink)


class Instance:
    """One FMU2Slave instance with a recording logger."""

    def __init__(self, fmu: LoadedFmu, instance_name: str = "instance"):
        self.fmu = fmu
        self.log = Log()
        self.callbacks = make_callbacks(self.log)
        cwd = os.getcwd()
        try:  # FMPy chdirs into binaries/linux64 while loading the library: undo that
            self.slave = FMU2Slave(
                guid=fmu.guid,
                unzipDirectory=fmu.unzip_dir,
                modelIdentifier=fmu.name,
                instanceName=instance_name,
            )
        finally:
            os.chdir(cwd)
        self.slave.instantiate(callbacks=self.callbacks, loggingOn=False)
        self.freed = False
        n_in, n_out = len(fmu.real_inputs), len(fmu.real_outputs)
        self._in_vr = (c_uint * max(n_in, 1))(*[v.valueReference for v in fmu.real_inputs])
        self._in_buf = (c_double * max(n_in, 1))()
        self._in_np = np.frombuffer(self._in_buf, dtype=np.float64)
        self._out_vr = (c_uint * max(n_out, 1))(*[v.valueReference for v in fmu.real_outputs])
        self._out_buf = (c_double * max(n_out, 1))()
        self._out_np = np.frombuffer(self._out_buf, dtype=np.float64)

    def initialize(self, start_time: float = 0.0) -> None:
        s = self.slave
        s.setupExperiment(startTime=start_time)
        s.enterInitializationMode()
        s.exitInitializationMode()

    def outputs(self) -> np.ndarray:
        n = len(self.fmu.real_outputs)
        if n:
            self.slave.fmi2GetReal(self.slave.component, self._out_vr, n, self._out_buf)
        return self._out_np[:n].copy()

    def run(self, k0: int, n: int, variant: int = 0, apply_inputs: bool = True) -> np.ndarray:
        """Steps k0 .. k0+n-1 at the DefaultExperiment step size (communication point k*h,
        inputs set before each step), noSetFMUStatePriorToCurrentPoint = false; returns the
        Real outputs after each step, shape (n, outputs)."""
        s, c, h = self.slave, self.slave.component, self.fmu.step_size
        n_in, n_out = len(self.fmu.real_inputs), len(self.fmu.real_outputs)
        ks = np.arange(k0, k0 + n, dtype=np.float64)
        t = ks * h
        u = input_matrix(self.fmu, t, variant) if (apply_inputs and n_in) else None
        y = np.empty((n, n_out))
        set_real, do_step, get_real = s.fmi2SetReal, s.fmi2DoStep, s.fmi2GetReal
        in_vr, in_buf, in_np = self._in_vr, self._in_buf, self._in_np
        out_vr, out_buf, out_np = self._out_vr, self._out_buf, self._out_np
        for i in range(n):
            if u is not None:
                in_np[:n_in] = u[i]
                set_real(c, in_vr, n_in, in_buf)
            do_step(c, float(t[i]), h, fmi2False)
            if n_out:
                get_real(c, out_vr, n_out, out_buf)
                y[i] = out_np[:n_out]
        return y

    def free(self) -> None:
        if not self.freed:
            self.freed = True
            self.slave.freeInstance()


# ---------------------------------------------------------------------------------------------
# Deterministic synthetic inputs.
#
# The controllers' measurement inputs x..r get a UAV taking off towards hover at 1 m (NED,
# z = -1) with slow lateral and attitude oscillations, velocities/rates consistent with the
# positions/angles; the coupling inputs F_cd_*/tau_cd_* a small oscillating disturbance. Any
# other Real input (the plant's thrust and torques, the Oscillator's force, the external
# reference inputs) gets start + a small oscillation, so every FMU is driven by inputs that
# vary in time. `variant` shifts the phases (used to give concurrent instances different data).


def _measurement(name: str, t: np.ndarray, ph: float):
    s, c, e = np.sin, np.cos, np.exp
    table = {
        "x": lambda: 0.3 * s(0.4 * t + ph),
        "vx": lambda: 0.12 * c(0.4 * t + ph),
        "y": lambda: 0.2 * s(0.3 * t + 1.0 + ph),
        "vy": lambda: 0.06 * c(0.3 * t + 1.0 + ph),
        "z": lambda: -(1.0 - e(-t / 2.0)) + 0.05 * s(0.7 * t + ph),
        "vz": lambda: -0.5 * e(-t / 2.0) + 0.035 * c(0.7 * t + ph),
        "phi": lambda: 0.05 * s(0.9 * t + ph),
        "p": lambda: 0.045 * c(0.9 * t + ph),
        "theta": lambda: 0.04 * s(1.1 * t + 0.5 + ph),
        "q": lambda: 0.044 * c(1.1 * t + 0.5 + ph),
        "psi": lambda: 0.1 * s(0.2 * t + ph),
        "r": lambda: 0.02 * c(0.2 * t + ph),
    }
    if name in table:
        return table[name]()
    if name.startswith("F_cd_"):
        k = "xyz".index(name[-1])
        return 0.5 * s(0.5 * t + k + ph)
    if name.startswith("tau_cd_"):
        k = "xyz".index(name[-1])
        return 0.05 * s(0.6 * t + k + ph)
    return None


def input_matrix(fmu: LoadedFmu, t: np.ndarray, variant: int = 0) -> np.ndarray:
    """The Real inputs at communication points t, shape (len(t), inputs)."""
    ph = 0.37 * variant
    controller = {"x", "y", "z", "phi", "theta", "psi"} <= {v.name for v in fmu.real_inputs}
    cols = []
    for j, v in enumerate(fmu.real_inputs):
        col = _measurement(v.name, t, ph) if controller else None
        if col is None:
            start = float(v.start) if v.start is not None else 0.0
            amplitude = 0.01 * max(1.0, abs(start))
            col = start + amplitude * np.sin(0.5 * t + 0.7 * j + ph)
        cols.append(np.asarray(col, dtype=np.float64))
    return np.stack(cols, axis=1) if cols else np.empty((len(t), 0))


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def first_difference(a: np.ndarray, b: np.ndarray, fmu: LoadedFmu) -> str:
    """A readable description of the first element where a and b differ bitwise."""
    if a.shape != b.shape:
        return f"shapes differ: {a.shape} vs {b.shape}"
    diff = np.argwhere(bits(a) != bits(b))
    if len(diff) == 0:
        return "identical"
    i, j = diff[0]
    name = fmu.real_outputs[j].name
    return f"{len(diff)} elements differ; first at step {i}, output {name!r}: {a[i, j]!r} vs {b[i, j]!r}"


def is_finite_result(y: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(y)))


def steps_for(fmu: LoadedFmu, seconds: float) -> int:
    return int(round(seconds / fmu.step_size))


__all__ = [
    "LoadedFmu",
    "Instance",
    "Log",
    "input_matrix",
    "bits",
    "first_difference",
    "is_finite_result",
    "steps_for",
]
