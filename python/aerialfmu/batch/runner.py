"""Worker side: FMU assets, per-process cached FMU instances, cold and warm-started cases.

Everything here runs in the process that simulates (a dask worker, or the client itself in
serial mode). A worker process keeps one `Session` (plant + controller instances, and a
Sensors FMU's when the sweep has one) per set of FMU files (keyed by the files' sha256), per
algorithm and recorded columns; between cases the instances are reset (fmi2Reset /
fmi3Reset) and every start value of the case is set again (a reset returns all variables to
their defaults). A case that fails discards its session (the instances may be in Error), the
next case instantiates afresh. Either FMU may be an FMI 2.0 or an FMI 3.0 one (mixed pairs
included): aerialfmu.fmu picks the instance class, the loop is the same.

A Session runs the scenario's plan (cosim.scenario.build(...).setup) in the loop of cosim.plan, as the
FMPy master does: controller first (with a Sensors FMU: sensors, controller, plant, wired by
the Sensors naming scheme); the row at t_k is recorded just before the plant steps, with
t_k = k * h computed from the *global* step index k, also after a warm start: a restored case
sees exactly the communication points of a cold one, which keeps warm == cold bit for bit.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
import threading
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aerialfmu import fmpy_logging
from aerialfmu.cosim import metrics, scenario
from aerialfmu.cosim.plan import Loop
from aerialfmu.cosim.result import Result
from aerialfmu.cosim.scenario import PLANT
from aerialfmu.cosim.sensors import SENSORS
from aerialfmu.errors import ConfigError, CosimError
from aerialfmu.fmu import STATUS_NAMES, load_fmu

# ---------------------------------------------------------------------------------------
# Assets: FMU files and warm-start states, shipped as bytes (no shared file system)
# ---------------------------------------------------------------------------------------

_FMU_PATHS: dict[str, Path] = {}  # sha256 -> local .fmu path in this process
_WARM: dict[str, WarmStart] = {}  # warm-start key -> state


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def fmu_path(sha: str) -> Path:
    """The local path of the FMU with this hash (installed by install_assets in this process)."""
    try:
        return _FMU_PATHS[sha]
    except KeyError:
        raise CosimError("FMU assets are not installed in this process (worker plugin missing)") from None


def add_warm_starts(warm: dict[str, WarmStart]) -> None:
    """Registers warm-start states in this process (the client's own, in serial runs)."""
    _WARM.update(warm)


@dataclass
class WarmStart:
    """The common prefix [0, t_w]: every serialized FMU state at t_w = k0 h and the rows
    0..k0-1 recorded on the way (so traces and [0, T] metrics of a warm case are complete)."""

    key: str
    k0: int
    states: dict[str, bytes]  # role -> serialized FMU state (fmi2/fmi3 SerializeFMUstate bytes)
    prefix: np.ndarray  # rows 0..k0-1, columns as the Session records them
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
    WorkerPlugin = object  # type: ignore[misc,assignment]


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
    """Mixed into one FMU instance of a Session (role "plant", "controller" or "sensors"; the
    instance class of the FMU's version, aerialfmu.fmu.new_instance); its errors are one line
    (they go into a results.csv cell) with the last three lines of the FMU's log."""

    @property
    def role(self) -> str:
        return self.name  # type: ignore[attr-defined]

    def log_message(self, status: int, category: str, text: str) -> None:
        self.log.append(f"[{self.role}] {STATUS_NAMES.get(status, status)}: {text}")  # type: ignore[attr-defined]

    def fail(self, what: str, t: float | None = None) -> CosimError:
        at = f" at t = {t!r}" if t is not None else ""
        tail = " | ".join(list(self.log)[-3:])  # type: ignore[attr-defined]
        model = self.file.model_identifier  # type: ignore[attr-defined]
        return CosimError(f"{self.role} ({model}): {what}{at}" + (f" | {tail}" if tail else ""))

    def call(self, what: str, fn, *args):
        try:
            return fn(*args)
        except Exception as e:  # noqa: BLE001 - FMPy raises FMICallException
            raise self.fail(f"{what} failed: {e}") from e

    def call_error(self, fn: str, status: int, t: float) -> CosimError:
        """The error of a per-step call (`fn`: GetReal, SetReal, DoStep), one line."""
        return self.fail(f"{self.api[fn]} returned {STATUS_NAMES.get(status, status)}", t)  # type: ignore[attr-defined]


# ---------------------------------------------------------------------------------------
# The FMUs of a case (plant + controller, or plant -> Sensors -> controller), instantiated
# once per process and reused
# ---------------------------------------------------------------------------------------


class Session:
    """The scenario's plan (cosim.scenario.build(...).setup) on `paths` ({role: .fmu}; with a "sensors"
    role plant -> Sensors -> controller), its instances kept between cases and reset.
    `algorithm` and `record` as the scenario's (default: Gauss-Seidel, the plant outputs and
    the controller's Real outputs). `plant_interface` "me": the plant is hosted through its Model
    Exchange interface, CVode between communication points with relative tolerance
    `me_tolerance` (aerialfmu.cosim.me; None: its default)."""

    def __init__(
        self,
        paths: dict[str, Path],
        algorithm: str = "gauss-seidel",
        record: list[str] | None = None,
        plant_interface: str = "cs",
        me_tolerance: float | None = None,
    ):
        controller = load_fmu(paths["controller"]).model_identifier
        by_model = {PLANT: paths["plant"], controller: paths["controller"]}
        if "sensors" in paths:
            by_model[SENSORS] = paths["sensors"]
        self.setup = scenario.build(
            controller,
            by_model,
            algorithm=algorithm,
            record=record,
            sensors="sensors" in paths,
            plant_interface=plant_interface,
            me_tolerance=me_tolerance,
        ).setup
        self.loop = Loop(self.setup, Unit, log_lines=20)
        self.names = list(self.setup.names)
        self.live = False
        self.cases_run = 0

    def _ready(self) -> None:
        """Fresh instances the first time, reset (fmi2Reset / fmi3Reset) afterwards."""
        fmpy_logging.reassert()
        if not self.live:
            self.loop.instantiate(f"batch.{os.getpid()}.")
            self.live = True
        else:
            self.loop.reset()

    def close(self) -> None:
        self.loop.free()
        self.live = False

    def _finish(self, data: np.ndarray, k0: int, n: int, step: float, stop_time: float) -> Result:
        """Steps k0..n-1 into rows k0.., the final row at the stop time: the case's Result."""
        row = self.loop.run(data, 0.0, step, k0, n, k0)
        self.loop.record_row(data, row, stop_time)
        self.cases_run += 1
        return Result(list(self.names), list(self.setup.units), data)

    def cold(self, values: dict[str, dict], stop_time: float, step: float) -> Result:
        n = round(stop_time / step)
        self._ready()
        data = np.empty((n + 1, len(self.names)))
        self.loop.initialize(0.0, stop_time, values)
        return self._finish(data, 0, n, step, stop_time)

    def prefix(self, key: str, values: dict[str, dict], stop_time: float, step: float, until: float) -> WarmStart:
        """Simulates [0, until] once and serializes every unit's state."""
        k0 = round(until / step)
        self._ready()
        data = np.empty((k0, len(self.names)))
        self.loop.initialize(0.0, stop_time, values)
        self.loop.run(data, 0.0, step, 0, k0, 0)
        states = {}
        for u in self.loop.order:
            st = u.get_fmu_state()
            states[u.name] = u.serialize_fmu_state(st)
            u.free_fmu_state(st)
        self.cases_run += 1
        return WarmStart(key, k0, states, data, list(self.names), values)

    def warm(self, ws: WarmStart, values: dict[str, dict], stop_time: float, step: float) -> Result:
        """Restores the prefix state (SetFMUstate on a reset instance: the restored state is
        StepComplete at t_w), sets the case's values that differ from the prefix's (the swept
        ones: tunable, checked by Sweep.warm_start_problem; the fixed ones are in the state),
        continues to stop_time (t_k = k h from the global step index k: a warm case sees
        exactly the communication points of a cold one)."""
        n = round(stop_time / step)
        if ws.names != self.names:
            raise CosimError("warm-start state was recorded with other columns")
        self._ready()
        for u in self.loop.order:
            st = u.states.get(ws.key)
            if st is None:  # deserialize once per instance, reuse the handle for every case
                st = u.deserialize_fmu_state(ws.states[u.name])
                u.states[ws.key] = st
            u.set_fmu_state(st)
        for u in self.loop.order:
            prefix = ws.values.get(u.name, {})
            u.set_start_values({n: v for n, v in values.get(u.name, {}).items() if n not in prefix or prefix[n] != v})
        self.loop.read_outputs(ws.k0 * step)
        data = np.empty((n + 1, len(self.names)))
        data[: ws.k0] = ws.prefix
        return self._finish(data, ws.k0, n, step, stop_time)


_SESSIONS: dict[tuple, Session] = {}


def session(
    plant_sha: str,
    ctrl_sha: str,
    sensors_sha: str | None = None,
    algorithm: str = "gauss-seidel",
    record: list[str] | None = None,
    plant_interface: str = "cs",
    me_tolerance: float | None = None,
) -> Session:
    """This process's Session of the FMU files with these hashes (a Sensors FMU if given), the
    algorithm, the recorded columns (default: the scenario's) and the plant's interface ("cs",
    or "me" with CVode's relative tolerance `me_tolerance`)."""
    key: tuple = (plant_sha, ctrl_sha, sensors_sha, algorithm, tuple(record) if record is not None else None)
    if plant_interface != "cs":  # the CS key stays as it was
        key += (plant_interface, me_tolerance)
    s = _SESSIONS.get(key)
    if s is None:
        shas = {"plant": plant_sha, "controller": ctrl_sha, **({"sensors": sensors_sha} if sensors_sha else {})}
        paths = {role: fmu_path(sha) for role, sha in shas.items()}
        s = _SESSIONS[key] = Session(paths, algorithm, record, plant_interface, me_tolerance)
    return s


def drop_session(s: Session) -> None:
    """Closes `s` and forgets it (after a failed case: its instances may be in Error)."""
    for key in [k for k, v in _SESSIONS.items() if v is s]:
        del _SESSIONS[key]
    s.close()


# ---------------------------------------------------------------------------------------
# One case
# ---------------------------------------------------------------------------------------


def flat_metrics(result: Result) -> dict[str, float]:
    """metrics.compute as flat columns (metrics.column: '<axis>.<kind>@<window>')."""
    out = {}
    for window, axes in metrics.compute(result).items():
        for axis, m in axes.items():
            for kind in metrics.KINDS:
                out[metrics.column(axis, kind, window)] = m[kind]
    return out


#: Default limit on one case's wall time on a Dask worker (s): far above any shipped loop's.
CASE_TIME_LIMIT = 600.0


def on_dask_worker() -> bool:
    try:
        from distributed import get_worker

        get_worker()
    except Exception:  # noqa: BLE001 - not in a dask worker
        return False
    return True


def add_time_limit_argument(parser) -> None:
    """--case-time-limit S (batch and study run): `args.case_time_limit`, 0 for none."""
    parser.add_argument(
        "--case-time-limit",
        type=float,
        default=CASE_TIME_LIMIT,
        metavar="S",
        help="on Dask, a case running longer than S seconds (a hung FMU) ends its worker and, after "
        f"one rerun, is a failed row (default {CASE_TIME_LIMIT:g}; 0: no limit)",
    )


@contextlib.contextmanager
def time_limit(seconds: float | None):
    """On a Dask worker, ends the worker's process when the case inside runs longer than
    `seconds`: a hung FMU cannot be interrupted inside its doStep, so the process goes, and the
    scheduler reruns the case once on a fresh worker and then reports it failed (KilledWorker;
    cluster.WORKER_CONFIG's allowed-failures), as for a crash. In-process (serial) no limit."""
    if not seconds or not on_dask_worker():
        yield
        return

    def expire() -> None:
        print(f"aerialfmu: a case ran over its time limit of {seconds:g} s: ending this worker", file=sys.stderr)
        sys.stderr.flush()
        os._exit(70)

    timer = threading.Timer(seconds, expire)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()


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
    (return every k-th row and the last) or None, plant_interface: "cs" (default) or "me",
    me_tolerance (optional), time_limit: s on a Dask worker (optional, see time_limit)}"""
    t_start = time.perf_counter()
    row = {
        "case_id": task["id"],
        "index": task["index"],
        "status": "ok",
        "error": "",
        "warm_start": bool(task.get("warm")),
        "worker": worker_name(),
        "pid": os.getpid(),
    }
    trace = None
    try:
        values = task["values"]
        shas = (task["plant_sha"], task["ctrl_sha"], task.get("sensors_sha"))
        s = session(*shas, plant_interface=task.get("plant_interface", "cs"), me_tolerance=task.get("me_tolerance"))
        try:
            with time_limit(task.get("time_limit")):
                if task.get("warm"):
                    ws = _WARM.get(task["warm"])
                    if ws is None:
                        raise CosimError(f"warm-start state {task['warm']} is not installed in this process")
                    result = s.warm(ws, values, task["stop_time"], task["step"])
                else:
                    result = s.cold(values, task["stop_time"], task["step"])
        except Exception:
            drop_session(s)  # instances may be in Error: start afresh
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
