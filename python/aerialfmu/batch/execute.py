"""Client side: plan the cases, compute the warm-start prefixes, run on dask (or serially), and
write each result row as it arrives.

Execution
---------
* serial (``--serial``): every case in this process, in enumeration order (the reference).
* default: an embedded LocalCluster, one single-threaded worker process per core;
* ``--scheduler tls://HOST:PORT`` (``tcp://`` on loopback): an existing cluster (batch.cluster:
  both, TLS, and the checks).

The FMU files and the warm-start states travel as bytes inside a WorkerPlugin (BatchAssets),
which the scheduler also hands to workers that join or restart later; it is unregistered when
the sweep ends. Each case is one task, ``client.submit(run_case, task, retries=2)``; a worker
that dies mid-case has its tasks rescheduled by the scheduler (and is reported: the scheduler's
"remove-worker" events), and a task that still fails becomes an error row. Rows are written by
the client as they complete (``distributed.as_completed``), flushed, so nothing finished is
lost; a rerun skips the case ids already in the results file.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aerialfmu.cosim.scenario import PLANT
from aerialfmu.cosim.sensors import SENSORS
from aerialfmu.errors import ConfigError, CosimError

from . import cluster, runner
from . import results as results_mod
from .sweep import Sweep, check_case_values

TRACE_FORMATS = ("parquet", "csv")


@dataclass
class Outcome:
    results_path: Path
    total: int
    skipped: int
    ran: int
    errors: int
    warm: bool
    wall_time_s: float
    notes: list[str] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)  # the rows written by this run
    all_rows: list[dict] = field(default_factory=list)  # every row of this sweep in the results file
    metric: str = ""  # the plotted metric


class Progress:
    """The progress line on stderr: "batch: DONE/TOTAL cases, F failed, R cases/s, eta S s".
    On a terminal it is redrawn in place with \\r; otherwise (a log file, CI) a line is written
    at every 10 % of the cases. Shown by default on a terminal only; enabled=True forces it."""

    def __init__(self, total: int, enabled: bool | None = None):
        self.total = total
        self.tty = sys.stderr.isatty()
        self.enabled = self.tty if enabled is None else enabled
        self.done = self.errors = 0
        self.t0 = time.perf_counter()
        self._last_decile = -1

    def update(self, status: str) -> None:
        self.done += 1
        self.errors += status != "ok"
        if not self.enabled:
            return
        dt = time.perf_counter() - self.t0
        rate = self.done / dt if dt > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        line = f"batch: {self.done}/{self.total} cases, {self.errors} failed, {rate:.2f} cases/s, eta {eta:.0f} s"
        if self.tty:
            sys.stderr.write("\r" + line.ljust(70))
            if self.done == self.total:
                sys.stderr.write("\n")
        else:
            decile = 10 * self.done // max(1, self.total)
            if decile != self._last_decile or self.done == self.total:
                self._last_decile = decile
                sys.stderr.write(line + "\n")
        sys.stderr.flush()


def _note(notes: list[str], text: str) -> None:
    notes.append(text)
    print(f"batch: note: {text}", file=sys.stderr)


def prefix_key(sweep: Sweep, plant_sha: str, ctrl_sha: str, sensors_sha: str | None = None) -> str:
    """The warm-start prefix's identity: the FMU builds, the time grid and the fixed values."""
    doc = {
        "plant": plant_sha,
        "controller": ctrl_sha,
        **({"sensors": sensors_sha} if sensors_sha else {}),
        "stop": repr(sweep.stop_time),
        "step": repr(sweep.step),
        "until": repr(sweep.warm_start_until),
        "fixed": {k: repr(v) for k, v in sorted(sweep.fixed.items())},
        **({"plant_interface": "me", "me_tolerance": repr(sweep.me_rtol)} if sweep.plant_interface == "me" else {}),
    }
    return "warm-" + hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def run_sweep(
    sweep: Sweep,
    out: str | os.PathLike,
    scheduler: str | None = None,
    n_workers: int | None = None,
    serial: bool = False,
    traces: str | os.PathLike | None = None,
    trace_every: int = 1,
    trace_format: str = "parquet",
    cold: bool = False,
    progress: bool | None = None,
    retry_errors: bool = False,
    retries: int = 2,
    plot_metric: str | None = None,
    connect_timeout: float = 10.0,
    plot: bool = True,
    tls: cluster.Tls | None = None,
    case_time_limit: float | None = runner.CASE_TIME_LIMIT,
) -> Outcome:
    """Runs the pending cases of `sweep` into `out`/results.csv (see the module doc).

    plot_metric: the summary plot's metric ('{T}' = the stop time; default
    results.default_metric). traces: a folder for each case's trace, every `trace_every`-th
    step (and the last), as `trace_format` (parquet or csv). case_time_limit: seconds a case may
    run on a Dask worker before its worker is ended (runner.time_limit; None: no limit)."""
    if trace_format not in TRACE_FORMATS:
        raise ConfigError(f"trace format must be one of {', '.join(TRACE_FORMATS)}, got {trace_format!r}")
    if trace_every < 1:
        raise ConfigError(f"--trace-every must be >= 1, got {trace_every}")
    if scheduler and not serial:
        cluster.security(scheduler, tls)  # a bad TLS request fails here, before anything runs
    t_wall = time.perf_counter()
    cols = results_mod.columns(sweep.names, sweep.stop_time)
    metric = (plot_metric or results_mod.default_metric(sweep.stop_time)).replace("{T}", f"{sweep.stop_time:g}")
    if metric not in cols:
        raise ConfigError(
            f"unknown metric {metric!r}; the metrics are '<axis>.<kind>@<window>', e.g. "
            f"{results_mod.default_metric(sweep.stop_time)!r}"
        )
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    notes: list[str] = []
    cases = sweep.cases()
    case_by_id = {c.id: c for c in cases}
    results_path = out / "results.csv"
    if retry_errors:  # the failed cases run again: their rows go first (one row per case)
        failed = {
            r["case_id"]
            for r in results_mod.read(results_path)[1]
            if r["status"] != "ok" and r["case_id"] in case_by_id
        }
        if failed:
            print(f"batch: retrying {len(failed)} failed cases (their rows are replaced)", file=sys.stderr)
            results_mod.drop_rows(results_path, failed)
    writer = results_mod.Writer(results_path, cols)  # checks the columns of an existing file
    done = {r["case_id"] for r in results_mod.read(results_path)[1]}
    pending = [c for c in cases if c.id not in done]
    skipped = len(cases) - len(pending)
    if skipped:
        print(f"batch: resuming: {skipped} of {len(cases)} cases already in {results_path}", file=sys.stderr)
    trace_dir = Path(traces) if traces else None
    if trace_dir:
        trace_dir.mkdir(parents=True, exist_ok=True)

    fmu_bytes = {m: p.read_bytes() for m, p in sweep.fmu_paths().items()}
    shas = {m: runner.sha256(b) for m, b in fmu_bytes.items()}
    assets = {shas[m]: fmu_bytes[m] for m in fmu_bytes}
    runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="batch-client-")))

    written: list[dict] = []
    prog = Progress(len(pending), progress)

    def emit(row: dict, trace=None) -> None:
        row = dict(row)
        case = case_by_id[row["case_id"]]
        row["controller"] = case.controller
        for n in sweep.names:
            row[n] = case.values[n]
        writer.write(row)
        written.append(row)
        if trace is not None and trace_dir is not None:
            if trace_format == "parquet":
                trace.write_parquet(trace_dir / f"{row['case_id']}.parquet")
            else:
                trace.write_csv(trace_dir / f"{row['case_id']}.csv")
        prog.update(row["status"])

    sensors_sha = shas.get(SENSORS) if sweep.sensors else None
    tasks: list[dict[str, Any]] = [
        {
            "id": c.id,
            "index": c.index,
            "values": check_case_values(sweep, c.controller, c.values),
            "stop_time": sweep.stop_time,
            "step": sweep.step,
            "plant_sha": shas[PLANT],
            "ctrl_sha": shas[c.controller],
            "sensors_sha": sensors_sha,
            "warm": None,
            "trace_every": trace_every if trace_dir else None,
            "controller": c.controller,
            "plant_interface": sweep.plant_interface,
            "me_tolerance": sweep.me_tolerance,
            "time_limit": case_time_limit,
        }
        for c in pending
    ]

    # Warm start: the common prefix of each controller once, here.
    warm: dict[str, runner.WarmStart] = {}
    if sweep.warm_start_until is not None and tasks:
        problem = "disabled by --cold" if cold else sweep.warm_start_problem()
        if problem:
            _note(notes, f"cold-starting every case (no warm start): {problem}")
        else:
            for controller in dict.fromkeys(t["controller"] for t in tasks):
                fmus = (shas[PLANT], shas[controller], sensors_sha)
                key = prefix_key(sweep, *fmus)
                s = None
                try:
                    s = runner.session(*fmus, plant_interface=sweep.plant_interface, me_tolerance=sweep.me_tolerance)
                    t0 = time.perf_counter()
                    warm[key] = s.prefix(
                        key,
                        check_case_values(sweep, controller, {}),
                        sweep.stop_time,
                        sweep.step,
                        sweep.warm_start_until,
                    )
                except CosimError as e:
                    if s is not None:
                        runner.drop_session(s)
                    _note(notes, f"cold-starting the {controller} cases: the warm-start prefix failed: {e}")
                    continue
                print(
                    f"batch: warm start ({controller}): prefix [0, {sweep.warm_start_until:g}] s simulated "
                    f"once in {time.perf_counter() - t0:.2f} s; states "
                    f"{', '.join(f'{r} {len(b)} B' for r, b in warm[key].states.items())}",
                    file=sys.stderr,
                )
                for t in tasks:
                    if t["controller"] == controller:
                        t["warm"] = key
            runner.add_warm_starts(warm)

    try:
        if serial or not tasks:
            for t in tasks:
                r = runner.run_case(t)
                emit(r["row"], r["trace"])
        else:

            def lost(worker: str, running: list[dict]) -> None:
                _note(
                    notes,
                    f"lost worker {worker}: {len(running)} running case(s) rescheduled "
                    "on the other workers; the sweep goes on",
                )

            def cluster_failure(t: dict, error: str) -> None:
                emit(
                    {
                        "case_id": t["id"],
                        "index": t["index"],
                        "status": "error",
                        "error": error,
                        "warm_start": bool(t["warm"]),
                        "wall_time_s": 0.0,
                        "worker": "",
                        "pid": "",
                    }
                )

            cluster.run_tasks(
                runner.run_case,
                tasks,
                lambda t: f"batch-case-{t['id']}",
                lambda r: emit(r["row"], r["trace"]),
                cluster_failure,
                runner.BatchAssets(assets, warm),
                scheduler,
                n_workers,
                connect_timeout,
                retries,
                on_lost_worker=lost,
                tls=tls,
            )
    finally:
        writer.close()

    _, file_rows = results_mod.read(results_path)
    all_rows = [r for r in file_rows if r["case_id"] in case_by_id]
    if plot and all_rows:
        from . import plot as plot_mod

        plot_mod.summary(
            all_rows,
            sweep.names,
            metric,
            out / "summary.png",
            title=f"{', '.join(sweep.controllers)}: {Path(sweep.source).name}",
            units=plot_mod.units_of(sweep.variables, sweep.names),
        )
    return Outcome(
        results_path,
        len(cases),
        skipped,
        len(written),
        sum(r["status"] != "ok" for r in written),
        bool(warm),
        time.perf_counter() - t_wall,
        notes,
        written,
        all_rows,
        metric,
    )
