"""Running the study's cases: two engines, in this process or on dask.distributed.

Engines (one per worker process, kept between cases):

* ``native``: the Rust master through the extension ``aerialfmu_native`` (crate
  master/python): one call per case, FMUs loaded once per process, the GIL released.
* ``fmpy``: the batch runner's FMPy Session (``aerialfmu.batch.runner``: the scenario's plan
  in the loop of ``aerialfmu.cosim.plan``), instances kept per process and reset between cases.

A case of the ``solver`` family (an ME plant: case.plant_interface "me") runs on the FMPy engine
whatever the study's engine: CVode between communication points is FMPy's (aerialfmu.cosim.me).

Both run the scenario's plant + controller, controller first; with the Sensors FMU: sensors,
controller, plant, wired by the Sensors naming scheme (``aerialfmu.cosim.sensors``;
``fmu_master::run_with_sensors`` for the native one). Both record only the columns the metrics
need (RECORD) and give the same bits (tests/python/test_native_engine.py and test_study.py).

Dask: the batch runner's (aerialfmu.batch.cluster): an embedded LocalCluster with one
single-threaded worker process per core, or ``--scheduler``; the FMU files travel as bytes in
the batch package's worker plugin, so no shared file system is needed. One task per case.

Verdicts, as in scripts/stability_limit.py: ``stable`` (the run finished with every position
error within POSITION_BOUND and every attitude error within ATTITUDE_BOUND over the metric
window), ``unstable`` (finished, beyond those bounds), ``diverged`` (the run stopped: an FMU
refused a step, or non-finite outputs), ``error`` (a bad request).
"""

from __future__ import annotations

import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path

import numpy as np

from aerialfmu.batch import cluster, runner
from aerialfmu.batch.results import write_table
from aerialfmu.cosim import metrics
from aerialfmu.cosim.plan import check_start_values
from aerialfmu.cosim.scenario import PLANT
from aerialfmu.cosim.sensors import SENSORS
from aerialfmu.errors import ConfigError, CosimError

from .families import Case

ENGINES = ("native", "fmpy")
POSITION_BOUND = 0.5  # m, as scripts/stability_limit.py
ATTITUDE_BOUND = 0.2  # rad
#: The metrics reported per axis (of metrics.KINDS).
REPORTED_KINDS = ("rms", "max")
#: The recorded columns the metrics need: the plant's outputs (the reference is the scenario's,
#: cosim.reference, whatever the controller publishes).
RECORD = [f"plant.{a}" for a in metrics.AXES]
BASE_COLUMNS = [
    "case_id",
    "family",
    "configuration",
    "index",
    "controller",
    "engine",
    "status",
    "error",
    "wall_time_s",
    "worker",
]


def native_available() -> bool:
    try:
        import aerialfmu_native  # noqa: F401
    except ImportError:
        return False
    return True


# ---------------------------------------------------------------------------------------
# Engines
# ---------------------------------------------------------------------------------------


class NativeEngine:
    name = "native"

    def __init__(self):
        import aerialfmu_native

        self.engine = aerialfmu_native.Engine()

    def run(self, case: Case, shas: dict[str, str], stop_time: float):
        parameters = {f"plant.{k}": v for k, v in case.plant.items()}
        sensors = None
        if case.sensors is not None:
            parameters.update({f"sensors.{k}": v for k, v in case.sensors.items()})
            sensors = str(runner.fmu_path(shas[SENSORS]))
        return self.engine.run_case(
            str(runner.fmu_path(shas[PLANT])),
            str(runner.fmu_path(shas[case.controller])),
            parameters,
            stop_time=stop_time,
            step=case.step,
            algorithm=case.algorithm,
            record_every=1,
            sensors_fmu=sensors,
            record=RECORD,
        )


class FmpyEngine:
    """The batch runner's Session of the case's FMUs, algorithm and RECORD (one per process)."""

    name = "fmpy"

    def run(self, case: Case, shas: dict[str, str], stop_time: float):
        key = (
            shas[PLANT],
            shas[case.controller],
            shas[SENSORS] if case.sensors is not None else None,
            case.algorithm,
            RECORD,
        )
        s = runner.session(*key, plant_interface=case.plant_interface, me_tolerance=case.me_tolerance)
        values = {"plant": dict(case.plant), **({"sensors": dict(case.sensors)} if case.sensors is not None else {})}
        try:
            return s.cold(check_start_values(s.setup.files, values), stop_time, case.step)
        except Exception:
            runner.drop_session(s)  # instances may be in Error: start afresh
            raise


_ENGINES: dict[str, object] = {}


def engine_for(name: str):
    """This process's engine `name`."""
    if name not in _ENGINES:
        _ENGINES[name] = NativeEngine() if name == "native" else FmpyEngine()
    return _ENGINES[name]


# ---------------------------------------------------------------------------------------
# One case
# ---------------------------------------------------------------------------------------


def verdict(m: dict[str, dict[str, float]]) -> str:
    position = max(abs(m[a]["max"]) for a in ("x", "y", "z"))
    attitude = max(abs(m[a]["max"]) for a in ("phi", "theta", "psi"))
    return "stable" if position <= POSITION_BOUND and attitude <= ATTITUDE_BOUND else "unstable"


def run_case(task: dict) -> dict:
    """One case (never raises for a failing simulation: the row carries status and error).

    task: {case: Case, shas: {label: sha256}, engine, stop_time, window_start, time_limit (s on
    a Dask worker, optional: batch.runner.time_limit)}"""
    t0 = time.perf_counter()
    case: Case = task["case"]
    window = metrics.window_label(task["window_start"], task["stop_time"])
    row = {
        "case_id": case.id,
        "family": case.family,
        "configuration": case.configuration,
        "index": case.index,
        "controller": case.controller,
        "engine": "",
        "status": "",
        "error": "",
        "worker": runner.worker_name(),
    }
    try:
        engine = engine_for("fmpy" if case.plant_interface == "me" else task["engine"])
        row["engine"] = engine.name
        with runner.time_limit(task.get("time_limit")):
            columns = engine.run(case, task["shas"], task["stop_time"])
        if not all(np.all(np.isfinite(columns[n])) for n in ["time", *metrics.AXES]):
            raise CosimError("non-finite values in the recorded outputs")
        m = metrics.compute(columns, [(task["window_start"], task["stop_time"])])[window]
        row["status"] = verdict(m)
        for axis in metrics.AXES:
            for kind in REPORTED_KINDS:
                row[metrics.column(axis, kind, window)] = m[axis][kind]
    except (ConfigError, ValueError, KeyError) as e:
        row["status"], row["error"] = "error", f"{type(e).__name__}: {e}"
    except Exception as e:  # noqa: BLE001 - the run stopped (RuntimeError, CosimError): data
        row["status"], row["error"] = "diverged", f"{type(e).__name__}: {str(e).splitlines()[0][:300]}"
    row["wall_time_s"] = time.perf_counter() - t0
    return row


# ---------------------------------------------------------------------------------------
# The study
# ---------------------------------------------------------------------------------------


def fmu_assets(dist: Path, controllers: Mapping[str, Path] | Sequence[str]) -> tuple[dict[str, str], dict[str, bytes]]:
    """({key: sha256}, {sha256: bytes}) of the plant, the Sensors FMU (in `dist`) and the
    controllers: {label: FMU}, or names of FMUs in `dist`."""
    shas, assets = {}, {}
    if not isinstance(controllers, Mapping):
        controllers = {c: dist / f"{c}.fmu" for c in controllers}
    files = {PLANT: dist / f"{PLANT}.fmu", SENSORS: dist / f"{SENSORS}.fmu", **controllers}
    for m, path in files.items():
        if not path.is_file():
            raise ConfigError(f"FMU not found: {path} (build them with: cargo run --release -p fmu-pack -- build)")
        data = path.read_bytes()
        shas[m] = runner.sha256(data)
        assets[shas[m]] = data
    return shas, assets


def run_study(
    cases: list[Case],
    out: Path,
    dist: Path,
    engine: str,
    stop_time: float,
    window_start: float,
    scheduler: str | None = None,
    n_workers: int | None = None,
    serial: bool = False,
    connect_timeout: float = 10.0,
    progress: bool = True,
    tls: cluster.Tls | None = None,
    controller_files: Mapping[str, Path] | None = None,
    case_time_limit: float | None = runner.CASE_TIME_LIMIT,
) -> tuple[Path, list[dict], float]:
    """Runs `cases` and writes `out`/results.csv (rows sorted by family, index, controller, so
    the file does not depend on the order of completion). Returns (path, rows, wall time).
    `controller_files`: {label: FMU} of the controllers not shipped in `dist`."""
    if scheduler and not serial:
        cluster.security(scheduler, tls)  # a bad TLS request fails here, before anything runs
    if engine not in ENGINES:
        raise ConfigError(f"unknown engine {engine!r}; expected one of {', '.join(ENGINES)}")
    if engine == "native" and not native_available():
        raise ConfigError("--engine native: the extension aerialfmu_native is not installed (scripts/setup builds it)")
    if not stop_time > window_start:
        raise ConfigError(f"stop time {stop_time} must be after the metric window's start {window_start}")
    t_wall = time.perf_counter()
    files = dict(controller_files or {})
    controllers = {c: files.get(c, Path(dist) / f"{c}.fmu") for c in sorted({c.controller for c in cases})}
    shas, assets = fmu_assets(Path(dist), controllers)
    runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="study-client-")))
    tasks = [
        {
            "case": c,
            "shas": shas,
            "engine": engine,
            "stop_time": stop_time,
            "window_start": window_start,
            "time_limit": case_time_limit,
        }
        for c in cases
    ]
    rows: list[dict] = []
    report_every = max(1, len(tasks) // 10)

    def emit(row: dict) -> None:
        rows.append(row)
        if progress and (len(rows) % report_every == 0 or len(rows) == len(tasks)):
            dt = time.perf_counter() - t_wall
            print(f"study: {len(rows)}/{len(tasks)} cases, {len(rows) / dt:.1f} cases/s", file=sys.stderr)

    if serial:
        for t in tasks:
            emit(run_case(t))
    else:
        _run_dask(tasks, emit, assets, scheduler, n_workers, connect_timeout, tls)
    order = {c.id: k for k, c in enumerate(cases)}
    rows.sort(key=lambda r: order[r["case_id"]])
    window = metrics.window_label(window_start, stop_time)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "results.csv"
    write_rows(path, rows, window)
    return path, rows, time.perf_counter() - t_wall


def write_rows(path: Path, rows: list[dict], window: str) -> None:
    write_table(path, BASE_COLUMNS + metrics.columns([window], REPORTED_KINDS), rows)


def _run_dask(tasks, emit, assets, scheduler, n_workers, connect_timeout, tls) -> None:
    def failed(t: dict, error: str) -> None:
        c = t["case"]
        emit(
            {
                "case_id": c.id,
                "family": c.family,
                "configuration": c.configuration,
                "index": c.index,
                "controller": c.controller,
                "engine": t["engine"],
                "status": "error",
                "error": error,
                "wall_time_s": 0.0,
                "worker": "",
            }
        )

    cluster.run_tasks(
        run_case,
        tasks,
        lambda t: f"study-{t['case'].id}",
        emit,
        failed,
        runner.BatchAssets(assets, {}),
        scheduler,
        n_workers,
        connect_timeout,
        retries=1,
        tls=tls,
    )


def case_to_dict(case: Case) -> dict:
    return asdict(case)
