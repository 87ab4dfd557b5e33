"""Benchmark of the study (aerialfmu.study): the engines' cases/s and the Dask scaling, in one run.

    .venv/bin/python scripts/bench_study.py [--cases 12] [--stop 40] [--dist dist]

Cases: the numerical family's first --cases cases for each controller (40 s at 1 ms by default,
metrics over [10 s, T]), i.e. what the default study runs.

* Engines, in-process (serial): the native engine (aerialfmu_native) against the FMPy engine
  on the same cases, alternating case by case (a load change on the shared machine hits
  both); one warm-up case per engine and controller excluded (FMU loading). Every pair of rows
  must agree bit for bit.
* Dask: the native engine on an embedded LocalCluster with 1 and with 2 single-threaded worker
  processes; cluster start-up and one warm-up case per worker excluded; the time runs from the
  first submit to the last result. The 2-worker rate is compared with twice the in-process
  rate (target >= 85 %).
* Two plain processes (multiprocessing, no Dask) on the same cases: what the machine itself
  gives two CPU-bound processes, so Dask's share of any shortfall can be told from the
  machine's (a 2-vCPU VM's cores may share a physical core or memory bandwidth).
The 1-minute load average is printed before and after.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from aerialfmu.study import cli, families, run


def timed_dask(n_workers: int, tasks: list[dict], assets: dict) -> float:
    """cases/s of `tasks` on a fresh LocalCluster(n_workers), start-up and warm-up excluded."""
    import logging

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        plugin = run.runner.BatchAssets(assets, {})
        client.register_plugin(plugin, name=plugin.name)
        workers = list(client.scheduler_info()["workers"])
        warm = [client.submit(run.run_case, t, workers=[w], pure=False)  # each controller once per worker
                for w in workers for t in tasks[:3]]
        client.gather(warm)
        t0 = time.perf_counter()
        rows = client.gather([client.submit(run.run_case, t, pure=False) for t in tasks])
        dt = time.perf_counter() - t0
    bad = [r for r in rows if r["status"] not in ("stable", "unstable")]
    if bad:
        raise SystemExit(f"bench_study: a case failed on the cluster: {bad[0]['error']}")
    return len(tasks) / dt


def _pool_init(assets: dict, warm: list[dict]) -> None:
    run.runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="bench-study-pool-")))
    for t in warm:
        run.run_case(t)


def timed_processes(n: int, tasks: list[dict], assets: dict) -> float:
    """cases/s of `tasks` on n plain worker processes (multiprocessing, spawn, no Dask): what
    the machine gives n independent processes; start-up and a warm-up case per controller excluded."""
    import multiprocessing

    warm = [next(t for t in tasks if t["case"].controller == c) for c in sorted({t["case"].controller for t in tasks})]
    with multiprocessing.get_context("spawn").Pool(n, initializer=_pool_init, initargs=(assets, warm)) as pool:
        pool.map(abs, range(4 * n))  # every process started and initialized
        t0 = time.perf_counter()
        rows = pool.map(run.run_case, tasks, chunksize=1)
        dt = time.perf_counter() - t0
    if any(r["status"] not in ("stable", "unstable") for r in rows):
        raise SystemExit("bench_study: a case failed in the process pool")
    return len(tasks) / dt


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=12, help="numerical cases per controller (default 12)")
    ap.add_argument("--stop", type=float, default=40.0)
    ap.add_argument("--dist", default="dist")
    args = ap.parse_args()
    if args.cases < 1:
        print("bench_study: --cases must be >= 1", file=sys.stderr)
        return 2
    dist = Path(args.dist)
    cases = [c for c in families.cases(args.cases, 1, ["numerical"], nominal_plant=cli.nominal_plant(dist))
             if c.family == "numerical"]
    shas, assets = run.fmu_assets(dist, sorted({c.controller for c in cases}))
    run.runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="bench-study-")))
    tasks = [{"case": c, "shas": shas, "stop_time": args.stop, "window_start": 10.0} for c in cases]
    load_before = os.getloadavg()[0]

    for controller in {c.controller for c in cases}:  # warm-up: loading, extraction
        t = next(t for t in tasks if t["case"].controller == controller)
        for engine in run.ENGINES:
            run.run_case({**t, "engine": engine})
    spent = dict.fromkeys(run.ENGINES, 0.0)
    for t in tasks:
        rows = {}
        for engine in run.ENGINES:
            t0 = time.perf_counter()
            rows[engine] = run.run_case({**t, "engine": engine})
            spent[engine] += time.perf_counter() - t0
        a, b = ({k: v for k, v in rows[e].items() if "@" in k or k == "status"} for e in run.ENGINES)
        if a != b:
            print(f"bench_study: engines disagree on case {t['case'].id}: {a} vs {b}", file=sys.stderr)
            return 1
    rate = {e: len(tasks) / spent[e] for e in run.ENGINES}
    native_tasks = [{**t, "engine": "native"} for t in tasks]
    one, two = timed_dask(1, native_tasks, assets), timed_dask(2, native_tasks, assets)
    pool_two = timed_processes(2, native_tasks, assets)
    lines = [f"{len(tasks)} cases ({args.cases} numerical cases x 3 controllers) of {args.stop:g} s at 1 ms, "
             f"load average {load_before:.1f} -> {os.getloadavg()[0]:.1f}"]
    lines += [f"in-process {e} engine: {rate[e]:.2f} cases/s ({1 / rate[e]:.3f} s/case)" for e in run.ENGINES]
    lines += [f"ratio native / FMPy: {rate['native'] / rate['fmpy']:.2f}x (target >= 3x)",
              f"Dask, native engine: 1 worker {one:.2f} cases/s, 2 workers {two:.2f} cases/s",
              f"2 workers / (2 x in-process native): {two / (2 * rate['native']):.1%} (target >= 85 %)",
              f"2 plain processes (multiprocessing, no Dask): {pool_two:.2f} cases/s = "
              f"{pool_two / (2 * rate['native']):.1%} of 2 x in-process (what this machine gives two processes); "
              f"Dask 2 workers / 2 plain processes: {two / pool_two:.1%}"]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
