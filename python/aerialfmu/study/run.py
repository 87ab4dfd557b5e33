"""Running the study's cases: two engines, in this process or on dask.distributed.

Engines (one per worker process, kept between cases):

* ``native``: the Rust master through the extension ``aerialfmu_native`` (crate
  master/python): one call per case, FMUs loaded once per process, the GIL released.
* ``fmpy``: the FMPy master ``aerialfmu.cosim.master.CoSimulation`` in this process.

Both run the scenario's plant + controller, controller first; with the Sensors FMU: sensors,
controller, plant, wired by the Sensors naming scheme (``aerialfmu.cosim.sensors``, explicit
connections for the FMPy master; ``fmu_master::run_with_sensors`` for the native one). Both
record only the columns the metrics need (RECORD) and give the same bits
(tests/python/test_native_engine.py and test_study.py).

Dask: the batch runner's machinery (aerialfmu.batch): an embedded LocalCluster with one
single-threaded worker process per core, or ``--scheduler``; the FMU files travel as bytes in
the batch package's worker plugin, so no shared file system is needed. One task per case.

Verdicts, as in scripts/stability_limit.py: ``stable`` (the run finished with every position
error within POSITION_BOUND and every attitude error within ATTITUDE_BOUND over the metric
window), ``unstable`` (finished, beyond those bounds), ``diverged`` (the run stopped: an FMU
refused a step, or non-finite outputs), ``error`` (a bad request).
"""

from __future__ import annotations

import csv
import os
import sys
import tempfile
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from aerialfmu.batch import runner
from aerialfmu.cosim import metrics
from aerialfmu.cosim.errors import ConfigError, CosimError
from aerialfmu.cosim.scenario import PLANT, build
from aerialfmu.cosim.sensors import SENSORS, sensors_cosimulation

from .families import Case

ENGINES = ("native", "fmpy")
POSITION_BOUND = 0.5   # m, as scripts/stability_limit.py
ATTITUDE_BOUND = 0.2   # rad
KINDS = ("rms", "max")
#: The recorded columns the metrics need (plant outputs, the reference the controller tracked).
RECORD = [f"plant.{a}" for a in metrics.AXES] + ["controller.x_r", "controller.y_r", "controller.z_r",
                                                  "controller.psi_r"]
BASE_COLUMNS = ["case_id", "family", "configuration", "index", "controller", "engine", "status", "error",
                "wall_time_s", "worker"]


def metric_columns(window: str) -> list[str]:
    return [f"{axis}.{kind}@{window}" for axis in metrics.AXES for kind in KINDS]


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

    def run(self, case: Case, paths: dict[str, Path], stop_time: float):
        parameters = {f"plant.{k}": v for k, v in case.plant.items()}
        sensors = None
        if case.sensors is not None:
            parameters.update({f"sensors.{k}": v for k, v in case.sensors.items()})
            sensors = str(paths[SENSORS])
        return self.engine.run_case(str(paths[PLANT]), str(paths[case.controller]), parameters,
                                    stop_time=stop_time, step=case.step, algorithm=case.algorithm,
                                    record_every=1, sensors_fmu=sensors, record=RECORD)


class FmpyEngine:
    name = "fmpy"

    def run(self, case: Case, paths: dict[str, Path], stop_time: float):
        values = {"plant": dict(case.plant)}
        if case.sensors is None:
            sim = build(case.controller, paths, values, algorithm=case.algorithm, record=RECORD)
        else:
            sim = sensors_cosimulation(paths[PLANT], paths[SENSORS], paths[case.controller], algorithm=case.algorithm,
                                       start_values={**values, "sensors": dict(case.sensors)}, record=RECORD)
        return sim.run(stop_time, case.step, instance_prefix=f"study.{case.controller}.")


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

    task: {case: Case, shas: {modelIdentifier: sha256}, engine, stop_time, window_start}"""
    t0 = time.perf_counter()
    case: Case = task["case"]
    window = metrics.window_label(task["window_start"], task["stop_time"])
    row = {"case_id": case.id, "family": case.family, "configuration": case.configuration, "index": case.index,
           "controller": case.controller, "engine": "", "status": "", "error": "", "worker": runner.worker_name()}
    try:
        paths = {m: runner._FMU_PATHS[sha] for m, sha in task["shas"].items()}
        engine = engine_for(task["engine"])
        row["engine"] = engine.name
        columns = engine.run(case, paths, task["stop_time"])
        if not all(np.all(np.isfinite(columns[n])) for n in ["time", *metrics.AXES]):
            raise CosimError("non-finite values in the recorded outputs")
        m = metrics.compute(columns, [(task["window_start"], task["stop_time"])])[window]
        row["status"] = verdict(m)
        for axis in metrics.AXES:
            for kind in KINDS:
                row[f"{axis}.{kind}@{window}"] = m[axis][kind]
    except (ConfigError, ValueError, KeyError) as e:
        row["status"], row["error"] = "error", f"{type(e).__name__}: {e}"
    except Exception as e:  # noqa: BLE001 - the run stopped (RuntimeError, CosimError): data
        row["status"], row["error"] = "diverged", f"{type(e).__name__}: {str(e).splitlines()[0][:300]}"
    row["wall_time_s"] = time.perf_counter() - t0
    return row


# ---------------------------------------------------------------------------------------
# The study
# ---------------------------------------------------------------------------------------


def fmu_assets(dist: Path, controllers) -> tuple[dict[str, str], dict[str, bytes]]:
    """({modelIdentifier: sha256}, {sha256: bytes}) of the plant, the Sensors FMU and the controllers."""
    shas, assets = {}, {}
    for m in (PLANT, SENSORS, *controllers):
        path = dist / f"{m}.fmu"
        if not path.is_file():
            raise ConfigError(f"FMU not found: {path} (build them with: cargo run --release -p fmu-pack -- build)")
        data = path.read_bytes()
        shas[m] = runner.sha256(data)
        assets[shas[m]] = data
    return shas, assets


def run_study(cases: list[Case], out: Path, dist: Path, engine: str, stop_time: float, window_start: float,
              scheduler: str | None = None, n_workers: int | None = None, serial: bool = False,
              connect_timeout: float = 10.0, progress: bool = True) -> tuple[Path, list[dict], float]:
    """Runs `cases` and writes `out`/results.csv (rows sorted by family, index, controller, so
    the file does not depend on the order of completion). Returns (path, rows, wall time)."""
    if engine not in ENGINES:
        raise ConfigError(f"unknown engine {engine!r}; expected one of {', '.join(ENGINES)}")
    if engine == "native" and not native_available():
        raise ConfigError("--engine native: the extension aerialfmu_native is not installed (scripts/setup builds it)")
    if not stop_time > window_start:
        raise ConfigError(f"stop time {stop_time} must be after the metric window's start {window_start}")
    t_wall = time.perf_counter()
    controllers = sorted({c.controller for c in cases})
    shas, assets = fmu_assets(Path(dist), controllers)
    runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="study-client-")))
    tasks = [{"case": c, "shas": shas, "engine": engine, "stop_time": stop_time, "window_start": window_start}
             for c in cases]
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
        _run_dask(tasks, emit, assets, scheduler, n_workers, connect_timeout)
    order = {c.id: k for k, c in enumerate(cases)}
    rows.sort(key=lambda r: order[r["case_id"]])
    window = metrics.window_label(window_start, stop_time)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "results.csv"
    write_rows(path, rows, window)
    return path, rows, time.perf_counter() - t_wall


def write_rows(path: Path, rows: list[dict], window: str) -> None:
    cols = BASE_COLUMNS + metric_columns(window)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(cols)
        for r in rows:
            w.writerow([repr(r[c]) if isinstance(r.get(c), float) else r.get(c, "") for c in cols])
    tmp.replace(path)


def _run_dask(tasks, emit, assets, scheduler, n_workers, connect_timeout) -> None:
    import logging

    from distributed import Client, LocalCluster, as_completed

    from aerialfmu.batch import execute

    cluster = None
    if scheduler:
        client = execute._connect(scheduler, connect_timeout)
    else:
        with execute._sigint_ignored():
            cluster = LocalCluster(n_workers=n_workers or execute._cores(), threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
        client = Client(cluster, timeout=connect_timeout)
    plugin = runner.BatchAssets(assets, {})
    try:
        client.register_plugin(plugin, name=plugin.name)
        futures = {client.submit(run_case, t, key=f"study-{t['case'].id}-{plugin.nonce}", pure=False, retries=1): t
                   for t in tasks}
        for f in as_completed(futures):
            t = futures[f]
            try:
                emit(f.result())
            except Exception as e:  # noqa: BLE001 - a lost worker, ...: failures are data
                c = t["case"]
                emit({"case_id": c.id, "family": c.family, "configuration": c.configuration, "index": c.index,
                      "controller": c.controller, "engine": t["engine"], "status": "error",
                      "error": f"task failed on the cluster: {type(e).__name__}: {e}", "wall_time_s": 0.0,
                      "worker": ""})
            f.release()
    finally:
        with execute._sigint_ignored():
            for close in (lambda: client.unregister_worker_plugin(plugin.name), client.close,
                          *((cluster.close,) if cluster is not None else ())):
                try:
                    close()
                except Exception:  # noqa: BLE001 - best-effort cleanup
                    pass


def case_to_dict(case: Case) -> dict:
    return asdict(case)
