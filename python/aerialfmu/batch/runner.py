"""Worker side: FMU assets, per-process cached FMU instances, cold and warm-started cases.

Everything here runs in the process that simulates (a dask worker, or the client itself in
serial mode). A worker process keeps one `Session` (plant + controller instances, and a
Sensors FMU's when the sweep has one) per set of FMU files, keyed by the files' sha256; between cases the instances are reset (fmi2Reset /
fmi3Reset) and every start value of the case is set again (a reset returns all variables to
their defaults). A case that fails discards its session (the instances may be in Error), the
next case instantiates afresh. Either FMU may be an FMI 2.0 or an FMI 3.0 one (mixed pairs
included): aerialfmu.fmu picks the instance class, the loop is the same.

The loop is the same Gauss-Seidel step as cosim.master, controller first (with a Sensors FMU:
sensors, controller, plant, wired by the Sensors naming scheme); the row at t_k is recorded
just before the plant steps, with t_k = k * h computed from the *global* step index
k, also after a warm start: a restored case sees exactly the communication points of a cold
one, which keeps warm == cold bit for bit.
"""

from __future__ import annotations

import hashlib
import os
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aerialfmu.cosim import fmpy_logging, metrics
from aerialfmu.cosim.errors import ConfigError, CosimError
from aerialfmu.cosim.master import Result, gauss_seidel_steps, step_plan
from aerialfmu.cosim.scenario import PLANT_OUTPUTS
from aerialfmu.cosim.sensors import SENSORS_ORDER, sensors_connections
from aerialfmu.fmu import STATUS_NAMES, is_real, load_fmu, new_instance, unit_of

ORDER = ("controller", "plant")

# ---------------------------------------------------------------------------------------
# Assets: FMU files and warm-start states, shipped as bytes (no shared file system)
# ---------------------------------------------------------------------------------------

_FMU_PATHS: dict[str, Path] = {}       # sha256 -> local .fmu path in this process
_WARM: dict[str, "WarmStart"] = {}      # warm-start key -> state


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@dataclass
class WarmStart:
    """The common prefix [0, t_w]: every serialized FMU state at t_w = k0 h and the rows
    0..k0-1 recorded on the way (so traces and [0, T] metrics of a warm case are complete)."""

    key: str
    k0: int
    states: dict[str, bytes]      # role -> serialized FMU state (fmi2/fmi3 SerializeFMUstate bytes)
    prefix: np.ndarray            # rows 0..k0-1, columns as the Session records them
    names: list[str]
    values: dict[str, dict] = field(default_factory=dict)  # the start values the prefix ran with


def install_assets(fmus: dict[str, bytes], warm: dict[str, WarmStart], directory: str | os.PathLike) -> None:
    """Writes each FMU under `directory` (once per process and hash) and registers the warm states."""
    d = Path(directory) / "batch-fmus"
    d.mkdir(parents=True, exist_ok=True)
    for sha, data in fmus.items():
        if sha in _FMU_PATHS and _FMU_PATHS[sha].is_file():
            continue
        if sha256(data) != sha:
            raise CosimError(f"FMU bytes do not match their hash {sha[:12]}")
        path = d / f"{sha}.fmu"
        if not path.is_file():
            tmp = path.with_suffix(f".tmp{os.getpid()}")
            tmp.write_bytes(data)
            tmp.replace(path)
        _FMU_PATHS[sha] = path
    _WARM.update(warm)


try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # pragma: no cover - serial use without distributed
    WorkerPlugin = object


class BatchAssets(WorkerPlugin):
    """Ships the FMU bytes and warm states to every worker, including workers that join or are
    restarted later (the scheduler re-sends registered plugins to new workers). One per sweep
    run (a random nonce: two runs on one scheduler do not share it); unregistered at its end,
    when teardown drops its warm states from the worker."""

    def __init__(self, fmus: dict[str, bytes], warm: dict[str, WarmStart]):
        self.fmus = fmus
        self.warm = warm
        self.nonce = os.urandom(4).hex()
        self.name = f"batch-assets-{sha256(''.join(sorted(fmus) + sorted(warm)).encode())[:12]}-{self.nonce}"

    def setup(self, worker):
        install_assets(self.fmus, self.warm, worker.local_directory)

    def teardown(self, worker):
        for key in self.warm:
            _WARM.pop(key, None)


# ---------------------------------------------------------------------------------------
# One FMU instance
# ---------------------------------------------------------------------------------------


class Unit:
    """Mixed into one FMU instance of a Session (role "plant" or "controller"; the instance
    class of the FMU's version, aerialfmu.fmu.new_instance); its errors are one line (they go
    into a results.csv cell) with the last three lines of the FMU's log. `unit(role, path)`
    makes one."""

    @property
    def role(self) -> str:
        return self.name

    def log_message(self, status: int, category: str, text: str) -> None:
        self.log.append(f"[{self.role}] {STATUS_NAMES.get(status, status)}: {text}")

    def fail(self, what: str, t: float | None = None) -> CosimError:
        at = f" at t = {t!r}" if t is not None else ""
        tail = " | ".join(list(self.log)[-3:])
        return CosimError(f"{self.role} ({self.file.model_identifier}): {what}{at}" + (f" | {tail}" if tail else ""))

    def call(self, what: str, fn, *args):
        try:
            return fn(*args)
        except Exception as e:  # noqa: BLE001 - FMPy raises FMICallException
            raise self.fail(f"{what} failed: {e}") from e

    def get(self, t: float) -> None:
        if self.n_out and self.get_real(self.component, self.out_vr, self.n_out, self.out_buf) > 1:
            raise self.call_error("GetReal", 3, t)

    def set(self, t: float) -> None:
        if self.n_in and self.set_real(self.component, self.in_vr, self.n_in, self.in_buf) > 1:
            raise self.call_error("SetReal", 3, t)

    def call_error(self, fn: str, status: int, t: float) -> CosimError:
        """The error of a per-step call (`fn`: GetReal, SetReal, DoStep), one line."""
        return self.fail(f"{self.api[fn]} returned {STATUS_NAMES.get(status, status)}", t)


def unit(role: str, path: Path) -> Unit:
    """The Unit of `role` for the FMU at `path` (FMI 2.0 or 3.0)."""
    return new_instance(role, load_fmu(path), mixin=Unit, log_lines=20)


# ---------------------------------------------------------------------------------------
# The FMUs of a case (plant + controller, or plant -> Sensors -> controller), instantiated
# once per process and reused
# ---------------------------------------------------------------------------------------


def _connections(files: dict) -> list[tuple[str, str, str, str]]:
    """(src role, src var, dst role, dst var): by name for plant + controller (as cosim's
    automatic connections: Real output -> Real input of the same name), by the Sensors naming
    scheme (aerialfmu.cosim.sensors) with a Sensors FMU."""
    if "sensors" in files:
        text = sensors_connections(files["plant"], files["sensors"], files["controller"])
        return [tuple(x for side in c.split("->") for x in side.split(".", 1)) for c in text]
    out = []
    for dst, src in (("controller", "plant"), ("plant", "controller")):
        for v in files[dst].model_description.modelVariables:
            sv = files[src].variables.get(v.name)
            if v.causality == "input" and is_real(v) and sv is not None and sv.causality == "output" and is_real(sv):
                out.append((src, v.name, dst, v.name))
    return out


class Session:
    """The units of `paths` ({role: .fmu}) stepped in ORDER (SENSORS_ORDER with a "sensors"
    role), each unit's inputs set from the latest outputs of the others before it steps."""

    def __init__(self, paths: dict[str, Path]):
        self.order = SENSORS_ORDER if "sensors" in paths else ORDER
        self.units = {role: unit(role, paths[role]) for role in self.order}
        connections = _connections({role: u.file for role, u in self.units.items()})
        for src, src_var, dst, dst_var in connections:
            self.units[dst].in_names.append(dst_var)
            if src_var not in self.units[src].out_names:
                self.units[src].out_names.append(src_var)
        # Recorded columns: the scenario's default (plant outputs, then controller outputs).
        ctrl = self.units["controller"]
        self.columns = [("plant", n) for n in PLANT_OUTPUTS] + [
            ("controller", v.name) for v in ctrl.file.model_description.modelVariables
            if v.causality == "output" and is_real(v)]
        for role, n in self.columns:
            if n not in self.units[role].out_names:
                self.units[role].out_names.append(n)
        for u in self.units.values():
            u.prepare_buffers()
        # Gathers: per destination, per source unit, (source out index, destination in index).
        self.gathers: dict[str, list[tuple[object, np.ndarray, np.ndarray]]] = {}
        for dst in self.order:
            d = self.units[dst]
            for src in self.order:
                pairs = [(self.units[src].out_names.index(sv), d.in_names.index(dv))
                         for s_role, sv, d_role, dv in connections if (s_role, d_role) == (src, dst)]
                if pairs:
                    self.gathers.setdefault(dst, []).append(
                        (self.units[src], np.array([p[0] for p in pairs], dtype=np.intp),
                         np.array([p[1] for p in pairs], dtype=np.intp)))
        count: dict[str, int] = {}
        for _, n in self.columns:
            count[n] = count.get(n, 0) + 1
        self.names = ["time"] + [n if count[n] == 1 else f"{r}.{n}" for r, n in self.columns]
        self.units_of = ["s"] + [unit_of(self.units[r].file.variables[n]) or "1" for r, n in self.columns]
        self.rec = []
        for role in ("plant", "controller"):
            u = self.units[role]
            si = [u.out_names.index(n) for r, n in self.columns if r == role]
            di = [1 + j for j, (r, _) in enumerate(self.columns) if r == role]
            self.rec.append((u.out_np, np.array(si, dtype=np.intp), np.array(di, dtype=np.intp)))
        self.live = False
        self.cases_run = 0

    def _ready(self) -> None:
        """Fresh instances the first time, reset (fmi2Reset / fmi3Reset) afterwards."""
        fmpy_logging.reassert()
        if not self.live:
            for role in self.order:
                self.units[role].instantiate(f"batch.{role}.{os.getpid()}")
            self.live = True
        else:
            for role in self.order:
                self.units[role].reset()

    def close(self) -> None:
        for u in self.units.values():
            u.free()
        self.live = False

    def _gather(self, u) -> None:
        for src, si, di in self.gathers.get(u.role, ()):
            u.in_np[di] = src.out_np[si]

    def _init(self, values: dict[str, dict], stop_time: float) -> None:
        order = [self.units[r] for r in self.order]
        for u in order:
            u.setup_experiment(0.0, stop_time)
            u.set_start_values(values.get(u.role, {}))
            u.enter_initialization_mode()
        for u in order:
            u.get(0.0)
        for u in order:
            self._gather(u)
            u.set(0.0)
        for u in order:
            u.exit_initialization_mode()
            u.get(0.0)

    def _loop(self, data: np.ndarray, k0: int, k1: int, h: float, row: int) -> int:
        """Steps k0..k1-1 (t_k = k h), recording row (k - k0 + row) before the plant (the last
        unit) steps: cosim.master's Gauss-Seidel step."""
        plan = step_plan([self.units[r] for r in self.order], self.gathers)
        return gauss_seidel_steps(plan, self.rec, data, 0.0, h, k0, k1, row)

    def _final_row(self, data: np.ndarray, row: int, t: float) -> None:
        r = data[row]
        r[0] = t
        for src, si, di in self.rec:
            r[di] = src[si]

    def cold(self, values: dict[str, dict], stop_time: float, step: float) -> Result:
        n = round(stop_time / step)
        self._ready()
        data = np.empty((n + 1, len(self.names)))
        self._init(values, stop_time)
        row = self._loop(data, 0, n, step, 0)
        self._final_row(data, row, stop_time)
        self.cases_run += 1
        return Result(list(self.names), list(self.units_of), data)

    def prefix(self, key: str, values: dict[str, dict], stop_time: float, step: float, until: float) -> WarmStart:
        """Simulates [0, until] once and serializes both states."""
        k0 = round(until / step)
        self._ready()
        data = np.empty((k0, len(self.names)))
        self._init(values, stop_time)
        self._loop(data, 0, k0, step, 0)
        states = {}
        for role in self.order:
            u = self.units[role]
            st = u.get_fmu_state()
            states[role] = u.serialize_fmu_state(st)
            u.free_fmu_state(st)
        self.cases_run += 1
        return WarmStart(key, k0, states, data, list(self.names), values)

    def warm(self, ws: WarmStart, values: dict[str, dict], stop_time: float, step: float) -> Result:
        """Restores the prefix state (SetFMUstate on a reset instance: the restored state is
        StepComplete at t_w), sets the case's values that differ from the prefix's (the swept
        ones: tunable, checked by Sweep.warm_start_problem; the fixed ones are in the state),
        continues to stop_time."""
        n = round(stop_time / step)
        if ws.names != self.names:
            raise CosimError("warm-start state was recorded with other columns")
        self._ready()
        for role in self.order:
            u = self.units[role]
            st = u.states.get(ws.key)
            if st is None:  # deserialize once per instance, reuse the handle for every case
                st = u.deserialize_fmu_state(ws.states[role])
                u.states[ws.key] = st
            u.set_fmu_state(st)
        for role in self.order:
            prefix = ws.values.get(role, {})
            self.units[role].set_start_values({n: v for n, v in values.get(role, {}).items()
                                               if n not in prefix or prefix[n] != v})
        t0 = ws.k0 * step
        for role in self.order:
            self.units[role].get(t0)
        data = np.empty((n + 1, len(self.names)))
        data[: ws.k0] = ws.prefix
        row = self._loop(data, ws.k0, n, step, ws.k0)
        self._final_row(data, row, stop_time)
        self.cases_run += 1
        return Result(list(self.names), list(self.units_of), data)


_SESSIONS: dict[tuple[str, str, str | None], Session] = {}


def session(plant_sha: str, ctrl_sha: str, sensors_sha: str | None = None) -> Session:
    """This process's Session of the FMU files with these hashes (a Sensors FMU if given)."""
    key = (plant_sha, ctrl_sha, sensors_sha)
    s = _SESSIONS.get(key)
    if s is None:
        shas = {"plant": plant_sha, "controller": ctrl_sha, **({"sensors": sensors_sha} if sensors_sha else {})}
        try:
            paths = {role: _FMU_PATHS[sha] for role, sha in shas.items()}
        except KeyError:
            raise CosimError("FMU assets are not installed in this process (worker plugin missing)") from None
        s = _SESSIONS[key] = Session(paths)
    return s


def drop_session(plant_sha: str, ctrl_sha: str, sensors_sha: str | None = None) -> None:
    s = _SESSIONS.pop((plant_sha, ctrl_sha, sensors_sha), None)
    if s is not None:
        s.close()


# ---------------------------------------------------------------------------------------
# One case
# ---------------------------------------------------------------------------------------


def flat_metrics(result: Result) -> dict[str, float]:
    """metrics.compute as flat columns '<axis>.<kind>@<window>' (kind max, rms, l2, t_max)."""
    out = {}
    for window, axes in metrics.compute(result).items():
        for axis, m in axes.items():
            for kind in ("max", "rms", "l2", "t_max"):
                out[f"{axis}.{kind}@{window}"] = m[kind]
    return out


def worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except Exception:  # noqa: BLE001 - not in a dask worker
        return f"local:{os.getpid()}"


def run_case(task: dict) -> dict:
    """Runs one case; never raises for a failing simulation: the row carries status/error.

    task: {id, index, values: {role: {NAME: checked value}}, stop_time, step, plant_sha, ctrl_sha,
    sensors_sha (optional: plant -> Sensors -> controller), warm: key or None, trace_every: k
    (return every k-th row and the last) or None}"""
    t_start = time.perf_counter()
    row = {"case_id": task["id"], "index": task["index"], "status": "ok", "error": "",
           "warm_start": bool(task.get("warm")), "worker": worker_name(), "pid": os.getpid()}
    trace = None
    try:
        values = task["values"]
        shas = (task["plant_sha"], task["ctrl_sha"], task.get("sensors_sha"))
        s = session(*shas)
        try:
            if task.get("warm"):
                ws = _WARM.get(task["warm"])
                if ws is None:
                    raise CosimError(f"warm-start state {task['warm']} is not installed in this process")
                result = s.warm(ws, values, task["stop_time"], task["step"])
            else:
                result = s.cold(values, task["stop_time"], task["step"])
        except Exception:
            drop_session(*shas)  # instances may be in Error: start afresh
            raise
        if not np.all(np.isfinite(result.data)):
            raise CosimError("diverged: non-finite values in the recorded outputs")
        row.update(flat_metrics(result))
        if task.get("trace_every"):
            trace = result.thinned(task["trace_every"])  # thinned here: less to send back
    except (CosimError, ConfigError) as e:
        row["status"], row["error"] = "error", str(e)
    except Exception as e:  # noqa: BLE001 - failures are data
        row["status"], row["error"] = "error", f"{type(e).__name__}: {e} ({traceback.format_exc(limit=2)!r})"
    row["wall_time_s"] = time.perf_counter() - t_start
    return {"row": row, "trace": trace}
