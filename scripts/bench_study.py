"""Benchmark of the study (aerialfmu.study): the engines' cases/s and the Dask scaling, in one run.

    .venv/bin/python scripts/bench_study.py [--cases 12] [--rounds 5] [--stop 40] [--dist dist]

Cases: the numerical family's first --cases cases for each controller (40 s at 1 ms by default,
metrics over [10 s, T]), i.e. what the default study runs.

* Engines, in-process (serial): the native engine (aerialfmu_native) against the FMPy engine
  on the same cases, alternating case by case (a load change on the shared machine hits
  both); one warm-up case per engine and controller excluded (FMU loading). Every pair of rows
  must agree bit for bit.
* Scaling, in --rounds interleaved rounds (this VM switches between a fast and a slow state
  every few seconds, so one block per setup measures the machine's state as much as the
  setup): each round runs the same cases in this process, on an embedded LocalCluster of 1
  and of 2 single-threaded worker processes, and on 2 plain processes (multiprocessing, no
  Dask: what the machine gives two CPU-bound processes, so Dask's share of a shortfall can be
  told from the machine's). Start-up and a warm-up case per controller and worker excluded.
  The ratios are taken per round (2 workers against twice the same round's in-process rate:
  target >= 85 %) and their median printed with the range.
The 1-minute load average is printed before and after.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from aerialfmu.batch import runner
from aerialfmu.study import cli, families, run


def _pool_init(assets: dict, warm: list[dict]) -> None:
    runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="bench-study-pool-")))
    for t in warm:
        run.run_case(t)


def _check(rows: list[dict], where: str) -> None:
    bad = [r for r in rows if r["status"] not in ("stable", "unstable")]
    if bad:
        raise SystemExit(f"bench_study: a case failed ({where}): {bad[0]['error']}")


def scaling_rounds(tasks: list[dict], assets: dict, rounds: int) -> dict[str, list[float]]:
    """cases/s of the same block of `tasks`, per round, four ways one after the other: in this
    process (serial), on a LocalCluster of 1 and of 2 single-threaded workers, and on 2 plain
    processes (multiprocessing, spawn). Start-up and a warm-up case per controller and worker
    are excluded; the idle setups wait while another one runs."""
    import logging
    import multiprocessing

    from distributed import Client, LocalCluster

    warm = [next(t for t in tasks if t["case"].controller == c) for c in sorted({t["case"].controller for t in tasks})]
    rates: dict[str, list[float]] = {k: [] for k in ("in-process", "dask 1", "dask 2", "pool 2")}
    kw = dict(
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",
        silence_logs=logging.ERROR,
    )
    with (
        LocalCluster(n_workers=1, **kw) as c1,
        Client(c1) as k1,
        LocalCluster(n_workers=2, **kw) as c2,
        Client(c2) as k2,
        multiprocessing.get_context("spawn").Pool(2, _pool_init, (assets, warm)) as pool,
    ):
        for client in (k1, k2):
            plugin = runner.BatchAssets(assets, {})
            client.register_plugin(plugin, name=plugin.name)
            client.gather(
                [
                    client.submit(run.run_case, t, workers=[w], pure=False)
                    for w in client.scheduler_info()["workers"]
                    for t in warm
                ]
            )
        pool.map(abs, range(8))  # both processes started and warmed up
        for _ in range(rounds):
            t0 = time.perf_counter()
            _check([run.run_case(t) for t in tasks], "in-process")
            rates["in-process"].append(len(tasks) / (time.perf_counter() - t0))
            for key, client in (("dask 1", k1), ("dask 2", k2)):
                t0 = time.perf_counter()
                _check(client.gather([client.submit(run.run_case, t, pure=False) for t in tasks]), key)
                rates[key].append(len(tasks) / (time.perf_counter() - t0))
            t0 = time.perf_counter()
            _check(pool.map(run.run_case, tasks, chunksize=1), "pool")
            rates["pool 2"].append(len(tasks) / (time.perf_counter() - t0))
    return rates


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=12, help="numerical cases per controller (default 12)")
    ap.add_argument("--stop", type=float, default=40.0)
    ap.add_argument("--dist", default="dist")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved scaling rounds (default 5)")
    args = ap.parse_args()
    if args.cases < 1:
        print("bench_study: --cases must be >= 1", file=sys.stderr)
        return 2
    dist = Path(args.dist)
    cases = [
        c
        for c in families.cases(args.cases, 1, ["numerical"], nominal_plant=cli.nominal_plant(dist))
        if c.family == "numerical"
    ]
    shas, assets = run.fmu_assets(dist, sorted({c.controller for c in cases}))
    runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="bench-study-")))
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
    r = scaling_rounds(native_tasks, assets, args.rounds)
    per_round = {
        "dask 1 / in-process": [d / i for d, i in zip(r["dask 1"], r["in-process"])],
        "dask 2 / (2 x in-process)": [d / (2 * i) for d, i in zip(r["dask 2"], r["in-process"])],
        "pool 2 / (2 x in-process)": [p / (2 * i) for p, i in zip(r["pool 2"], r["in-process"])],
        "dask 2 / pool 2": [d / p for d, p in zip(r["dask 2"], r["pool 2"])],
    }
    lines = [
        f"{len(tasks)} cases ({args.cases} numerical cases x 3 controllers) of {args.stop:g} s at 1 ms, "
        f"load average {load_before:.1f} -> {os.getloadavg()[0]:.1f}"
    ]
    lines += [f"in-process {e} engine: {rate[e]:.2f} cases/s ({1 / rate[e]:.3f} s/case)" for e in run.ENGINES]
    lines += [f"ratio native / FMPy: {rate['native'] / rate['fmpy']:.2f}x (target >= 3x)"]
    lines += [
        f"scaling, native engine, {args.rounds} interleaved rounds of the {len(tasks)} cases "
        "(median [min-max] of the rounds):"
    ]
    lines += [f"  {k:<12} {statistics.median(v):6.2f} cases/s [{min(v):.2f}-{max(v):.2f}]" for k, v in r.items()]
    lines += [
        f"  {k:<26} {statistics.median(v):6.1%} [{min(v):.1%}-{max(v):.1%}]"
        + (" (target >= 85 %)" if k.startswith("dask 2 / (2") else "")
        for k, v in per_round.items()
    ]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
