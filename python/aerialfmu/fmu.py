"""FMU files and instances for the Python masters (aerialfmu.cosim.master, aerialfmu.batch.runner).

`load_fmu` extracts an FMI 2.0 or FMI 3.0 Co-Simulation FMU once per process;
`new_instance(name, fmu_file)` returns the instance class of its version, with the same
members either way, so the masters' loops and set-up do not depend on the version:

- `Fmi2Instance` on FMPy's `FMU2Slave`, instantiated with the process's immortal logger
  (aerialfmu.fmpy_logging; FMPy's FMI 2 logger proxy is process-global);
- `Fmi3Instance` on FMPy's `FMU3Slave`, with a logger callback held by the instance (the FMI 3
  logger is not variadic and needs no proxy).

Both offer: `instantiate`, `setup_experiment(start, stop)` then `enter_initialization_mode()`
(FMI 3: the times go to fmi3EnterInitializationMode), `exit_initialization_mode`, `reset`, FMU
states (`get_fmu_state`, `set_fmu_state`, `free_fmu_state`, `serialize_fmu_state`,
`deserialize_fmu_state`), `set_start_values` by type, FMPy calls with the FMU's log in the
error (`call`), `free`; and for the loops the per-step calls `get_real(component, vr, n, buf)`,
`set_real(...)`, `do_step(component, t, h, noSetFMUStatePriorToCurrentPoint)` returning the
status, on buffers allocated once by `prepare_buffers`. For FMI 2.0 they are the ctypes
pointers FMPy loaded; for FMI 3.0 thin closures over fmi3GetFloat64 / fmi3SetFloat64 (nValues
= n appended) and fmi3DoStep (its four out-arguments preallocated once per instance), which
call untyped copies of the functions with prebuilt arguments (see Fmi3Instance: cheaper per
step than FMPy's typed fmi2 pointers). `api` names the C functions for error messages
("fmi3DoStep"). Nothing is allocated per step.

Variable types are named "Real"/"Integer" by FMPy for FMI 2.0 and "Float64"/"Int32" for FMI
3.0, and an FMI 3.0 unit sits on the declared type: `is_real`, `value_kind` and `unit_of` are
the one place that knows. FMPy's private `_functions` is read here only (`typed_functions`).
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import os
import shutil
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aerialfmu import fmpy_logging
from aerialfmu.errors import CosimError

STATUS_NAMES = {0: "OK", 1: "Warning", 2: "Discard", 3: "Error", 4: "Fatal", 5: "Pending"}
#: Statuses above this are failures (fmi2Warning = fmi3Warning = 1).
WARNING = 1
#: What an Fmi3Instance's `do_step` returns when fmi3DoStep returned OK or Warning but asked
#: the master to stop (terminateSimulation) or returned early (earlyReturn, which the
#: instance does not allow): above WARNING, so the loops' one status check catches it.
TERMINATE_SIMULATION = 6
EARLY_RETURN = 7
STATUS_NAMES[TERMINATE_SIMULATION] = "terminateSimulation = true"
STATUS_NAMES[EARLY_RETURN] = "earlyReturn = true (not allowed)"

FMI_VERSIONS = ("2.0", "3.0")

# ---------------------------------------------------------------------------------------
# Variable types of both standards
# ---------------------------------------------------------------------------------------

#: The types exchanged through the per-step double buffers (connections, recorded columns).
REAL_TYPES = frozenset({"Real", "Float64"})
#: Integer types and their ranges. FMI 3.0 enumerations are Int64 (FMI 2.0: fmi2Integer); the
#: check uses the narrower FMI 2.0 range for both.
INTEGER_RANGES = {
    "Integer": (-(2**31), 2**31 - 1),
    "Enumeration": (-(2**31), 2**31 - 1),
    "Int8": (-(2**7), 2**7 - 1),
    "UInt8": (0, 2**8 - 1),
    "Int16": (-(2**15), 2**15 - 1),
    "UInt16": (0, 2**16 - 1),
    "Int32": (-(2**31), 2**31 - 1),
    "UInt32": (0, 2**32 - 1),
    "Int64": (-(2**63), 2**63 - 1),
    "UInt64": (0, 2**64 - 1),
}


def is_real(var) -> bool:
    """A 64-bit floating-point variable: FMI 2.0 Real or FMI 3.0 Float64."""
    return var.type in REAL_TYPES


def value_kind(var) -> str | None:
    """ "real", "integer", "boolean" or "string" for a variable that takes a start value of
    that Python type (FMI 3.0 Float32 is "real"); None for the others (Binary, Clock)."""
    t = var.type
    if t in REAL_TYPES or t == "Float32":
        return "real"
    if t in INTEGER_RANGES:
        return "integer"
    if t == "Boolean":
        return "boolean"
    if t == "String":
        return "string"
    return None


def unit_of(var) -> str | None:
    """The variable's unit: its own attribute (FMI 2.0) or its declared type's (FMI 3.0)."""
    if var.unit:
        return var.unit
    dt = getattr(var, "declaredType", None)
    return getattr(dt, "unit", None) if dt is not None else None


# ---------------------------------------------------------------------------------------
# FMU files
# ---------------------------------------------------------------------------------------


@dataclass
class FmuFile:
    """An extracted FMU and its model description (shared by every instance in the process)."""

    path: Path
    unzipdir: str
    model_description: Any  # fmpy.model_description.ModelDescription
    variables: dict[str, Any]  # name -> fmpy ScalarVariable

    @property
    def model_identifier(self) -> str:
        return self.model_description.coSimulation.modelIdentifier

    @property
    def fmi_version(self) -> str:
        """ "2.0" or "3.0"."""
        return self.model_description.fmiVersion


_EXTRACTED: dict[tuple[str, int, int], FmuFile] = {}


def _cleanup_extracted() -> None:
    for f in _EXTRACTED.values():
        shutil.rmtree(f.unzipdir, ignore_errors=True)
    _EXTRACTED.clear()


atexit.register(_cleanup_extracted)


def load_fmu(path: str | os.PathLike) -> FmuFile:
    """Extracts `path` (once per process and file version) and reads its modelDescription.
    FMI 2.0 and FMI 3.0 Co-Simulation FMUs are accepted."""
    import fmpy

    p = Path(path).resolve()
    if not p.is_file():
        raise CosimError(f"FMU not found: {p}")
    st = p.stat()
    key = (str(p), st.st_mtime_ns, st.st_size)
    cached = _EXTRACTED.get(key)
    if cached is not None:
        return cached
    try:
        md = fmpy.read_model_description(str(p), validate=False)
    except Exception as e:  # noqa: BLE001 - FMPy raises plain Exceptions
        raise CosimError(f"cannot read the modelDescription of {p}: {e}") from e
    if md.fmiVersion not in FMI_VERSIONS or md.coSimulation is None:
        raise CosimError(
            f"{p} is not an FMI 2.0 or 3.0 Co-Simulation FMU (fmiVersion {md.fmiVersion}, "
            f"Co-Simulation {'yes' if md.coSimulation is not None else 'no'})"
        )
    unzipdir = fmpy.extract(str(p))
    f = FmuFile(p, unzipdir, md, {v.name: v for v in md.modelVariables})
    _EXTRACTED[key] = f
    return f


def typed_functions(slave) -> Mapping[str, Callable]:
    """The ctypes function pointers FMPy loaded and typed for an FMU2Slave / FMU3Slave, by C
    name ("fmi2DoStep"). FMPy keeps them in a private attribute; this is the one place that
    reads it."""
    return slave._functions


# ---------------------------------------------------------------------------------------
# Instances
# ---------------------------------------------------------------------------------------


class _Instance:
    """What both versions share: the log, errors, buffers, start values, freeing.

    After `instantiate`: `component` and the per-step calls `get_real(component, vr, n, buf)`,
    `set_real(...)`, `do_step(component, t, h, noSetFMUStatePriorToCurrentPoint)` returning
    the status (above WARNING: failed). After `prepare_buffers`: `out_vr/out_buf/out_np` for
    `out_names` and `in_vr/in_buf/in_np` for `in_names` (numpy views of the ctypes buffers).
    `states` holds FMU state handles that `free` releases with the instance."""

    #: C function names for messages, by neutral name (ExitInitializationMode, Reset, DoStep,
    #: GetReal, SetReal): api["DoStep"] is "fmi2DoStep" or "fmi3DoStep".
    api: dict[str, str] = {}

    def __init__(self, name: str, fmu: FmuFile, log_lines: int = 50):
        self.name = name
        self.file = fmu
        self.slave: Any = None  # FMPy's FMU2Slave / FMU3Slave once instantiated
        self.component: Any = None
        self.log: deque[str] = deque(maxlen=log_lines)
        self.out_names: list[str] = []
        self.in_names: list[str] = []
        self.states: dict[str, object] = {}

    def log_message(self, status: int, category: str, text: str) -> None:
        """The FMU's log sink (subclasses may also print)."""
        self.log.append(f"[{self.name}] {STATUS_NAMES.get(status, status)} {category}: {text}")

    #: The FMI log categories of failures: asked for at instantiation when the FMU declares them,
    #: so that an FMU which logs only what is asked for (PythonFMU) still says why it failed.
    STATUS_CATEGORIES = ("logStatusError", "logStatusFatal")

    def enable_status_logging(self) -> None:
        declared = {c.name for c in (self.file.model_description.logCategories or [])}
        wanted = [c for c in self.STATUS_CATEGORIES if c in declared]
        if wanted:
            self.slave.setDebugLogging(True, wanted)

    def failure(self, message: str) -> str:
        """`message` with the last lines of the FMU's log."""
        tail = "\n".join(list(self.log)[-5:])
        return f"{message}\n{tail}" if tail else message

    def call(self, what: str, fn: Callable, *args):
        """An FMPy high-level call with the FMU's log in the error message."""
        try:
            return fn(*args)
        except Exception as e:  # noqa: BLE001 - FMICallException and friends
            raise CosimError(self.failure(f"{self.name}: {what} failed: {e}")) from e

    # ---- what each version implements ----

    #: The per-step calls (after `instantiate`), each returning the status.
    get_real: Callable[[Any, Any, int, Any], int]
    set_real: Callable[[Any, Any, int, Any], int]
    do_step: Callable[[Any, float, float, int], int]

    def instantiate(self, instance_name: str, logging_on: bool = False) -> None:
        raise NotImplementedError

    def setup_experiment(self, start_time: float, stop_time: float | None) -> None:
        raise NotImplementedError

    def enter_initialization_mode(self) -> None:
        raise NotImplementedError

    def get_fmu_state(self) -> Any:
        raise NotImplementedError

    def set_fmu_state(self, state: Any) -> None:
        raise NotImplementedError

    def free_fmu_state(self, state: Any) -> None:
        raise NotImplementedError

    def _free_state(self, state: Any) -> None:
        raise NotImplementedError

    def serialize_fmu_state(self, state: Any) -> bytes:
        raise NotImplementedError

    def deserialize_fmu_state(self, data: bytes) -> Any:
        raise NotImplementedError

    def _setters(self) -> dict[str, tuple[Callable, Callable]]:
        """{variable type: (FMPy setter, Python cast)}."""
        raise NotImplementedError

    def set_start_values(self, values: Mapping[str, object]) -> None:
        setters = self._setters()
        for name, value in values.items():
            var = self.file.variables[name]
            setter = setters.get(var.type)
            if setter is None:
                raise CosimError(f"{self.name}: {name} is of type {var.type}, which cannot be set")
            fn, cast = setter
            self.call(f"setting {name} = {value}", fn, [var.valueReference], [cast(value)])

    def prepare_buffers(self) -> None:
        """Allocates the value-reference and value arrays of the per-step calls."""
        self.n_out, self.out_vr, self.out_buf, self.out_np = self._buffers(self.out_names)
        self.n_in, self.in_vr, self.in_buf, self.in_np = self._buffers(self.in_names)

    def _buffers(self, names: list[str]):
        vrs = [self.file.variables[n].valueReference for n in names]
        n = len(vrs)
        buf = (ctypes.c_double * n)()
        # ctypes arrays export the buffer protocol; numpy's stubs do not list them.
        view = np.frombuffer(buf, dtype=np.float64) if n else np.zeros(0)  # type: ignore[call-overload]
        return n, (ctypes.c_uint * n)(*vrs), buf, view

    # ---- life cycle, FMU states: each version's FMPy methods ----

    def exit_initialization_mode(self) -> None:
        self.call(self.api["ExitInitializationMode"], self.slave.exitInitializationMode)

    def reset(self) -> None:
        self.call(self.api["Reset"], self.slave.reset)

    def free(self) -> None:
        """Frees the held FMU states and the instance (terminate first; errors ignored: an
        instance in Error is freed all the same)."""
        if self.slave is None:
            return
        for st in self.states.values():
            with contextlib.suppress(Exception):
                self._free_state(st)
        for fn in (self.slave.terminate, self.slave.freeInstance):
            with contextlib.suppress(Exception):
                fn()
        self.states.clear()
        self.slave = None
        self.component = None


class Fmi2Instance(_Instance):
    """One FMI 2.0 Co-Simulation instance (FMPy's FMU2Slave); the per-step calls are the raw
    ctypes pointers fmi2GetReal, fmi2SetReal, fmi2DoStep."""

    api = {
        "ExitInitializationMode": "fmi2ExitInitializationMode",
        "Reset": "fmi2Reset",
        "DoStep": "fmi2DoStep",
        "GetReal": "fmi2GetReal",
        "SetReal": "fmi2SetReal",
    }

    def instantiate(self, instance_name: str, logging_on: bool = False) -> None:
        from fmpy.fmi2 import FMU2Slave

        md = self.file.model_description
        try:
            self.slave = FMU2Slave(
                guid=md.guid,
                unzipDirectory=self.file.unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
            fmpy_logging.register(instance_name, self.log_message)
            self.slave.instantiate(callbacks=fmpy_logging.callbacks(), loggingOn=logging_on)
            if not logging_on:
                self.enable_status_logging()
        except Exception as e:  # noqa: BLE001
            raise CosimError(self.failure(f"cannot instantiate {self.file.path.name}: {e}")) from e
        self.component = self.slave.component
        f = typed_functions(self.slave)
        self.get_real = f["fmi2GetReal"]
        self.set_real = f["fmi2SetReal"]
        self.do_step = f["fmi2DoStep"]

    def _setters(self):
        s = self.slave
        return {
            "Real": (s.setReal, float),
            "Integer": (s.setInteger, int),
            "Enumeration": (s.setInteger, int),
            "Boolean": (s.setBoolean, bool),
            "String": (s.setString, str),
        }

    def setup_experiment(self, start_time: float, stop_time: float | None) -> None:
        self.call("fmi2SetupExperiment", self.slave.setupExperiment, None, start_time, stop_time)

    def enter_initialization_mode(self) -> None:
        self.call("fmi2EnterInitializationMode", self.slave.enterInitializationMode)

    def get_fmu_state(self):
        return self.call("fmi2GetFMUstate", self.slave.getFMUstate)

    def set_fmu_state(self, state) -> None:
        self.call("fmi2SetFMUstate", self.slave.setFMUstate, state)

    def free_fmu_state(self, state) -> None:
        self.call("fmi2FreeFMUstate", self.slave.freeFMUstate, state)

    def _free_state(self, state) -> None:
        self.slave.freeFMUstate(state)

    def serialize_fmu_state(self, state) -> bytes:
        return self.call("fmi2SerializeFMUstate", self.slave.serializeFMUstate, state)

    def deserialize_fmu_state(self, data: bytes):
        return self.call("fmi2DeSerializeFMUstate", self.slave.deSerializeFMUstate, data)


class Fmi3Instance(_Instance):
    """One FMI 3.0 Co-Simulation instance (FMPy's FMU3Slave), instantiated with eventModeUsed
    and earlyReturnAllowed false. The per-step calls keep the FMI 2 signatures:
    `get_real(c, vr, n, buf)` is fmi3GetFloat64(c, vr, n, buf, n), `set_real` likewise, and
    `do_step(c, t, h, no_set)` is fmi3DoStep with its out-arguments allocated once; it returns
    the status, or TERMINATE_SIMULATION / EARLY_RETURN when fmi3DoStep succeeded but set
    terminateSimulation / earlyReturn. eventHandlingNeeded is ignored (no Event Mode) and
    lastSuccessfulTime is only read on request (`last_successful_time`).

    Per-step cost. ctypes converts every argument of a function with `argtypes` through its
    type's from_param, about as much again as the call itself per pointer argument (measured:
    fmi3DoStep, 8 arguments, costs 2-3x fmi2DoStep's 4 through FMPy's typed pointers). So the
    closures call untyped copies of the three functions (argtypes None) with prebuilt ctypes
    arguments: the instance handle, c_double t and h and c_bool no_set set in place, byref()
    out-arguments, and, after `prepare_buffers`, the c_size_t lengths of the prepared buffers.
    A call with other buffers or another component takes FMPy's typed function."""

    api = {
        "ExitInitializationMode": "fmi3ExitInitializationMode",
        "Reset": "fmi3Reset",
        "DoStep": "fmi3DoStep",
        "GetReal": "fmi3GetFloat64",
        "SetReal": "fmi3SetFloat64",
    }

    def __init__(self, name: str, fmu: FmuFile, log_lines: int = 50):
        super().__init__(name, fmu, log_lines)
        self._times: tuple[float, float | None] = (0.0, None)

    def instantiate(self, instance_name: str, logging_on: bool = False) -> None:
        from fmpy.fmi3 import FMU3Slave

        md = self.file.model_description
        sink = self.log_message

        def log(env, status, category, message):
            sink(
                status,
                category.decode("utf-8", "replace") if category else "",
                message.decode("utf-8", "replace") if message else "",
            )

        try:
            self.slave = FMU3Slave(
                guid=md.guid,
                unzipDirectory=self.file.unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
            # FMU3Slave keeps the ctypes callback (slave.logMessage) as long as the slave lives.
            self.slave.instantiate(loggingOn=logging_on, logMessage=log)
            if not logging_on:
                self.enable_status_logging()
        except Exception as e:  # noqa: BLE001
            raise CosimError(self.failure(f"cannot instantiate {self.file.path.name}: {e}")) from e
        self.component = component = self.slave.component
        f = typed_functions(self.slave)
        typed_step = f["fmi3DoStep"]
        self._typed = f["fmi3GetFloat64"], f["fmi3SetFloat64"]
        self._untyped = {}
        for name in ("fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep"):
            fn = self.slave.dll[name]  # a new function object (getattr would share FMPy's)
            fn.restype, fn.argtypes = ctypes.c_int, None
            self._untyped[name] = fn
        handle = self._handle = ctypes.c_void_p(component)

        # terminateSimulation and earlyReturn are the two bytes of one uint16 (fmi3Boolean is
        # a one-byte C bool), so one read per step tells whether either was set.
        event, flags, last = ctypes.c_bool(), ctypes.c_uint16(), ctypes.c_double()
        at = ctypes.addressof(flags)
        bool_p = ctypes.POINTER(ctypes.c_bool)
        p_terminate = ctypes.cast(at, bool_p)
        o1, o2, o3, o4 = ctypes.byref(event), p_terminate, ctypes.cast(at + 1, bool_p), ctypes.byref(last)
        t_arg, h_arg, no_set_arg = ctypes.c_double(), ctypes.c_double(), ctypes.c_bool()
        self._out_args = (event, flags, last)  # kept alive with the pointers
        step = self._untyped["fmi3DoStep"]

        def do_step(c, t, h, no_set):
            if c is component:
                t_arg.value = t
                h_arg.value = h
                no_set_arg.value = no_set
                status = step(handle, t_arg, h_arg, no_set_arg, o1, o2, o3, o4)
            else:
                status = typed_step(c, t, h, no_set, o1, o2, o3, o4)
            if flags.value and status <= WARNING:
                return TERMINATE_SIMULATION if p_terminate[0] else EARLY_RETURN
            return status

        self.do_step = do_step
        self._bind_get_set()

    def prepare_buffers(self) -> None:
        """The buffers (as Fmi2Instance); `get_real` / `set_real` are bound to them (either
        order: before or after `instantiate`)."""
        super().prepare_buffers()
        if self.slave is not None:
            self._bind_get_set()

    def _bind_get_set(self) -> None:
        """`get_real` / `set_real`: for the prepared buffers (if any), the untyped functions with
        prebuilt lengths; for anything else, FMPy's typed ones."""
        component, handle = self.component, self._handle
        typed_get, typed_set = self._typed
        get, put = self._untyped["fmi3GetFloat64"], self._untyped["fmi3SetFloat64"]
        if not hasattr(self, "out_buf"):  # not prepared yet

            def get_any(c, vr, n, buf):
                return typed_get(c, vr, n, buf, n)

            def set_any(c, vr, n, buf):
                return typed_set(c, vr, n, buf, n)

            self.get_real, self.set_real = get_any, set_any
            return
        out_vr, out_buf, n_out, c_out = self.out_vr, self.out_buf, self.n_out, ctypes.c_size_t(self.n_out)
        in_vr, in_buf, n_in, c_in = self.in_vr, self.in_buf, self.n_in, ctypes.c_size_t(self.n_in)

        def get_real(c, vr, n, buf):
            if buf is out_buf and vr is out_vr and n == n_out and c is component:
                return get(handle, out_vr, c_out, out_buf, c_out)
            return typed_get(c, vr, n, buf, n)

        def set_real(c, vr, n, buf):
            if buf is in_buf and vr is in_vr and n == n_in and c is component:
                return put(handle, in_vr, c_in, in_buf, c_in)
            return typed_set(c, vr, n, buf, n)

        self.get_real, self.set_real = get_real, set_real

    @property
    def last_successful_time(self) -> float:
        return self._out_args[2].value

    def _setters(self):
        s = self.slave
        out = {
            "Float64": (s.setFloat64, float),
            "Float32": (s.setFloat32, float),
            "Boolean": (s.setBoolean, bool),
            "String": (s.setString, str),
            "Enumeration": (s.setInt64, int),
        }
        for t in INTEGER_RANGES:
            if t.startswith(("Int", "UInt")) and t != "Integer":
                out[t] = (getattr(s, f"set{t}"), int)
        return out

    def setup_experiment(self, start_time: float, stop_time: float | None) -> None:
        """FMI 3.0 has no fmi3SetupExperiment: the times go to fmi3EnterInitializationMode."""
        self._times = (start_time, stop_time)

    def enter_initialization_mode(self) -> None:
        start, stop = self._times
        self.call("fmi3EnterInitializationMode", self.slave.enterInitializationMode, None, start, stop)

    def get_fmu_state(self):
        return self.call("fmi3GetFMUState", self.slave.getFMUState)

    def set_fmu_state(self, state) -> None:
        self.call("fmi3SetFMUState", self.slave.setFMUState, state)

    def free_fmu_state(self, state) -> None:
        self.call("fmi3FreeFMUState", self.slave.freeFMUState, state)

    def _free_state(self, state) -> None:
        self.slave.freeFMUState(state)

    def serialize_fmu_state(self, state) -> bytes:
        return self.call("fmi3SerializeFMUState", self.slave.serializeFMUState, state)

    def deserialize_fmu_state(self, data: bytes):
        return self.call("fmi3DeserializeFMUState", self.slave.deserializeFMUState, data)


def instance_class(fmu: FmuFile) -> type[_Instance]:
    """Fmi2Instance or Fmi3Instance, by the FMU's fmiVersion."""
    return Fmi3Instance if fmu.fmi_version == "3.0" else Fmi2Instance


_MIXED: dict[tuple[type, type], type] = {}


def _mixed(mixin: type, base: type) -> type:
    """The class deriving from `mixin` and `base` (one per pair, so instances share it)."""
    key = (mixin, base)
    if key not in _MIXED:
        _MIXED[key] = type(f"{mixin.__name__}[{base.__name__}]", (mixin, base), {"__module__": mixin.__module__})
    return _MIXED[key]


def new_instance(name: str, fmu: FmuFile, *, mixin: type | None = None, **kwargs) -> _Instance:
    """An instance of `fmu` of its version's class; with `mixin`, of a class deriving from
    `mixin` first and the version's class second (a master's own logging and errors)."""
    cls = instance_class(fmu)
    return (cls if mixin is None else _mixed(mixin, cls))(name, fmu, **kwargs)
