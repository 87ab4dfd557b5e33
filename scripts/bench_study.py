"""Benchmark of the study (aerialfmu.study) and of the Dask worker path, in one run.

    .venv/bin/python scripts/bench_study.py [--cases 12] [--rounds 5] [--stop 40] [--dist dist]
                                            [--batch-cases 6]

Cases: the numerical family's first --cases cases for each controller (40 s at 1 ms by default,
metrics over [10 s, T]), i.e. what the default study runs.

* Engines, in-process (serial): the native engine (aerialfmu_native) against the FMPy engine
  on the same cases, alternating case by case (a load change on the shared machine hits
  both); one warm-up case per engine and controller excluded (FMU loading). Every pair of rows
  must agree bit for bit.
* Worker path, in --rounds rounds (this VM switches between a fast and a slow state every
  few seconds, so only measurements close in time compare): each case runs, one after the
  other (the order rotated from case to case),
  - in this process (``--serial``),
  - on the embedded LocalCluster of 1 worker (aerialfmu.batch.cluster.local_cluster: the
    study's and the batch runner's, with cluster.WORKER_CONFIG),
  - on a LocalCluster of 1 worker with Dask's default configuration (the worker path before
    WORKER_CONFIG).
  Per case: wall_time_s (the row's, measured inside the task), the task thread's CPU time and
  its minor page faults. Printed per round (the pairs): the medians over the round's cases
  and the 1-worker / in-process ratio (target <= 1.10). Then the same for the batch runner's
  worker path (aerialfmu.batch.runner.run_case, the FMPy Session): --batch-cases cold 12 s
  Foftsmc cases.
* Scaling, in the same rounds: a block of the cases in this process, on the embedded
  LocalCluster of 2 workers, and on 2 plain processes (multiprocessing, no Dask, started
  before any Dask nanny: what the machine gives two CPU-bound processes, so Dask's share of a
  shortfall can be told from the machine's); the 2-worker rate against twice the same round's
  in-process rate (target >= 85 %) and against the 2 plain processes.
Start-up and a warm-up case per controller and worker are excluded. Every row of every setup
must equal the in-process row of its case (status and metrics, bit for bit).
The 1-minute load average is printed before and after.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import resource
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from aerialfmu.batch import cluster, runner
from aerialfmu.cosim.scenario import PLANT
from aerialfmu.study import cli, families, run

PER_CASE_TARGET = 1.10
TWO_WORKER_TARGET = 0.85
DASK_DEFAULTS = "1 worker, Dask defaults"


def measured(fn: Callable[[dict], dict], task: dict) -> dict:
    """fn(task) (run.run_case or runner.run_case) with the calling thread's CPU time and minor
    page faults; the row under "row"."""
    faults0 = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt
    cpu0 = time.thread_time()
    out = fn(task)
    cpu = time.thread_time() - cpu0
    faults = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt - faults0
    return {"row": out.get("row", out), "cpu_s": cpu, "faults": faults}


def study_case(task: dict) -> dict:
    return measured(run.run_case, task)


def batch_case(task: dict) -> dict:
    return measured(runner.run_case, task)


def trim_threshold() -> str | None:
    """This process's MALLOC_TRIM_THRESHOLD_ (run on the workers)."""
    return os.environ.get("MALLOC_TRIM_THRESHOLD_")


def results_of(row: dict) -> dict:
    """What must be bit-identical wherever a case runs: the status and the metrics."""
    return {k: v for k, v in row.items() if "@" in k or k in ("status", "error")}


def batch_tasks(n: int, shas: dict[str, str]) -> list[dict]:
    """n cold 12 s Foftsmc cases of the batch runner (arm_q1_amplitude from 0.1 to 0.9)."""
    return [
        {
            "id": f"bench{i}",
            "index": i,
            "values": {"plant": {"arm_q1_amplitude": 0.1 + 0.8 * i / max(1, n - 1)}, "controller": {}},
            "stop_time": 12.0,
            "step": 1e-3,
            "plant_sha": shas[PLANT],
            "ctrl_sha": shas["Foftsmc"],
            "warm": None,
            "trace_every": None,
        }
        for i in range(n)
    ]


def _pool_init(assets: dict, warm: list[dict]) -> None:
    runner.install_assets(assets, {}, Path(tempfile.mkdtemp(prefix="bench-study-pool-")))
    for t in warm:
        run.run_case(t)


class Block:
    """One setup's measurements, round by round: the rate of a block of the study cases, and
    the per-case medians of the study cases and of the batch cases."""

    def __init__(self):
        self.rate: list[float] = []  # cases/s of the block
        self.wall: list[float] = []  # median wall_time_s per case
        self.cpu: list[float] = []  # median task-thread CPU s per case
        self.faults: list[float] = []  # median minor page faults per case
        self.batch_wall: list[float] = []
        self.batch_cpu: list[float] = []
        self.batch_faults: list[float] = []

    def add(self, measurements: list[dict]) -> None:
        self.wall.append(statistics.median(m["row"]["wall_time_s"] for m in measurements))
        self.cpu.append(statistics.median(m["cpu_s"] for m in measurements))
        self.faults.append(statistics.median(m["faults"] for m in measurements))

    def add_batch(self, measurements: list[dict]) -> None:
        self.batch_wall.append(statistics.median(m["row"]["wall_time_s"] for m in measurements))
        self.batch_cpu.append(statistics.median(m["cpu_s"] for m in measurements))
        self.batch_faults.append(statistics.median(m["faults"] for m in measurements))


def alternating(fn: Callable[[dict], dict], tasks: list[dict], clients: dict) -> dict[str, list[dict]]:
    """Each task in this process and on each 1-worker client, one after the other (the order
    rotated from task to task), so that every setup sees the machine's state of the moment:
    {"in-process" | client key: [measured(fn, task)]}."""
    setups = ["in-process", *clients]
    out: dict[str, list[dict]] = {k: [] for k in setups}
    for k, t in enumerate(tasks):
        for key in setups[k % len(setups) :] + setups[: k % len(setups)]:
            out[key].append(fn(t) if key == "in-process" else clients[key].submit(fn, t, pure=False).result())
    return out


def _check(measurements: list[dict], reference: list[dict] | None, where: str) -> None:
    """Every case ran (stable/unstable, or ok) and, against `reference` (the in-process rows of
    the same cases), gave the same status and metrics bit for bit."""
    rows = [m["row"] for m in measurements]
    bad = [r for r in rows if r["status"] not in ("stable", "unstable", "ok")]
    if bad:
        raise SystemExit(f"bench_study: a case failed ({where}): {bad[0]['error']}")
    if reference is not None:
        for r, ref in zip(rows, reference):
            if results_of(r) != results_of(ref["row"]):
                raise SystemExit(f"bench_study: {where} differs from in-process on a case: {r} vs {ref['row']}")


@contextlib.contextmanager
def dask_defaults_cluster(n_workers: int):
    """A LocalCluster as the runners made it before cluster.WORKER_CONFIG (Dask's defaults).
    Its nanny writes MALLOC_TRIM_THRESHOLD_ into this process's environment (so that the worker
    inherits it); that is undone at once, so that processes started later here do not inherit it."""
    from distributed import LocalCluster

    before = os.environ.get("MALLOC_TRIM_THRESHOLD_")
    try:
        c = LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.ERROR,
        )
    finally:
        if before is None:
            os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)
        else:
            os.environ["MALLOC_TRIM_THRESHOLD_"] = before
    with c:
        yield c


def rounds(tasks: list[dict], btasks: list[dict], assets: dict, n_rounds: int) -> tuple[dict[str, Block], dict]:
    """The interleaved rounds of the module doc: {setup: Block}, and the worker environments."""
    import multiprocessing

    from distributed import Client

    warm = [next(t for t in tasks if t["case"].controller == c) for c in sorted({t["case"].controller for t in tasks})]
    blocks = {k: Block() for k in ("in-process", "1 worker", DASK_DEFAULTS, "2 workers", "2 processes")}
    with contextlib.ExitStack() as stack:
        # The pool first: started before any nanny has touched this process's environment.
        pool = stack.enter_context(multiprocessing.get_context("spawn").Pool(2, _pool_init, (assets, warm)))
        clients = {
            "1 worker": stack.enter_context(Client(stack.enter_context(cluster.local_cluster(1)))),
            "2 workers": stack.enter_context(Client(stack.enter_context(cluster.local_cluster(2)))),
            DASK_DEFAULTS: stack.enter_context(Client(stack.enter_context(dask_defaults_cluster(1)))),
        }
        environments = {}
        for key, client in clients.items():
            plugin = runner.BatchAssets(assets, {})
            client.register_plugin(plugin, name=plugin.name)
            client.gather(
                [
                    client.submit(f, t, workers=[w], pure=False)
                    for w in client.scheduler_info()["workers"]
                    for f, t in [(run.run_case, t) for t in warm] + [(runner.run_case, btasks[0])]
                ]
            )
            environments[key] = sorted(set(client.run(trim_threshold).values()), key=str)
        pool.map(abs, range(8))  # both processes started and warmed up
        runner.run_case(btasks[0])  # this process's batch Session
        for t in warm:
            run.run_case(t)
        singles = {k: clients[k] for k in ("1 worker", DASK_DEFAULTS)}
        for _ in range(n_rounds):
            # The per-case costs: the study's cases, then the batch runner's, alternating.
            got = alternating(study_case, tasks, singles)
            reference = got["in-process"]
            _check(reference, None, "in-process")
            for key, measurements in got.items():
                _check(measurements, reference, key)
                blocks[key].add(measurements)
            got = alternating(batch_case, btasks, singles)
            _check(got["in-process"], None, "batch in-process")
            for key, measurements in got.items():
                _check(measurements, got["in-process"], f"batch, {key}")
                blocks[key].add_batch(measurements)
            # The rates: a block of the cases per setup.
            t0 = time.perf_counter()
            got_in = [study_case(t) for t in tasks]
            blocks["in-process"].rate.append(len(tasks) / (time.perf_counter() - t0))
            _check(got_in, reference, "in-process block")
            t0 = time.perf_counter()
            got_in = clients["2 workers"].gather(
                [clients["2 workers"].submit(study_case, t, pure=False) for t in tasks]
            )
            blocks["2 workers"].rate.append(len(tasks) / (time.perf_counter() - t0))
            blocks["2 workers"].add(got_in)
            _check(got_in, reference, "2 workers")
            t0 = time.perf_counter()
            got_in = pool.map(study_case, tasks, chunksize=1)
            blocks["2 processes"].rate.append(len(tasks) / (time.perf_counter() - t0))
            blocks["2 processes"].add(got_in)
            _check(got_in, reference, "2 processes")
    return blocks, environments


def _spread(values: list[float], fmt: str) -> str:
    return f"{format(statistics.median(values), fmt)} [{format(min(values), fmt)}-{format(max(values), fmt)}]"


def _pair_lines(walls, cpus, faults) -> list[str]:
    """One line per round: (in-process, 1 worker, Dask defaults) wall, ratios, CPU, faults."""
    lines = []
    for k, ((i, o, d), (ci, co, cd), (fi, fo, fd)) in enumerate(zip(zip(*walls), zip(*cpus), zip(*faults))):
        lines.append(
            f"  {k + 1:>5}  {i:9.3f}s  {o:9.3f}s  {o / i:6.3f}  {d:12.3f}s  {d / i:6.3f}"
            f"  {ci:8.3f} / {co:.3f} / {cd:.3f}  {fi:5.0f}/{fo:5.0f}/{fd:5.0f}"
        )
    return lines


def report(blocks: dict[str, Block], environments: dict, n_tasks: int, n_batch: int) -> list[str]:
    inp, one, dflt = blocks["in-process"], blocks["1 worker"], blocks[DASK_DEFAULTS]
    lines = [
        "worker path, per case, each case in-process, in 1 worker and in 1 worker of Dask's defaults in turn "
        "(median over the round's cases; wall_time_s, task-thread CPU s, minor page faults):",
        f"  {'round':>5}  {'in-process':>10}  {'1 worker':>10}  {'ratio':>6}  {'Dask defaults':>13}  {'ratio':>6}"
        f"  {'CPU in-proc / 1 w / defaults':>28}  {'faults':>17}",
    ]
    lines += _pair_lines(
        (inp.wall, one.wall, dflt.wall), (inp.cpu, one.cpu, dflt.cpu), (inp.faults, one.faults, dflt.faults)
    )
    ratio = [o / i for o, i in zip(one.wall, inp.wall)]
    cpu_ratio = [o / i for o, i in zip(one.cpu, inp.cpu)]
    lines += [
        f"  1 worker / in-process, wall:  {_spread(ratio, '.3f')} (target <= {PER_CASE_TARGET:.2f})"
        f" {'met' if statistics.median(ratio) <= PER_CASE_TARGET else 'NOT met'}",
        f"  1 worker / in-process, CPU:   {_spread(cpu_ratio, '.3f')}",
        f"  Dask defaults / in-process, wall: {_spread([d / i for d, i in zip(dflt.wall, inp.wall)], '.3f')}, "
        f"CPU: {_spread([d / i for d, i in zip(dflt.cpu, inp.cpu)], '.3f')}",
        "  MALLOC_TRIM_THRESHOLD_ in the workers: " + ", ".join(f"{k}: {v}" for k, v in environments.items()),
        f"batch runner (FMPy Session), {n_batch} cold 12 s Foftsmc cases per round, per case:",
    ]
    lines += _pair_lines(
        (inp.batch_wall, one.batch_wall, dflt.batch_wall),
        (inp.batch_cpu, one.batch_cpu, dflt.batch_cpu),
        (inp.batch_faults, one.batch_faults, dflt.batch_faults),
    )
    batch_ratio = [o / i for o, i in zip(one.batch_wall, inp.batch_wall)]
    lines += [
        f"  1 worker / in-process, wall:  {_spread(batch_ratio, '.3f')} (target <= {PER_CASE_TARGET:.2f})"
        f" {'met' if statistics.median(batch_ratio) <= PER_CASE_TARGET else 'NOT met'}",
        f"  1 worker / in-process, CPU:   {_spread([o / i for o, i in zip(one.batch_cpu, inp.batch_cpu)], '.3f')}",
        f"scaling, native engine, {len(inp.rate)} interleaved rounds of the {n_tasks} cases "
        "(median [min-max] of the rounds):",
    ]
    lines += [
        f"  {k:<24} {_spread(b.rate, '.2f')} cases/s"
        + (f", per case {_spread(b.wall, '.3f')} s wall, {_spread(b.cpu, '.3f')} s CPU" if k != "in-process" else "")
        for k, b in blocks.items()
        if b.rate
    ]
    two, pool = blocks["2 workers"], blocks["2 processes"]
    per_round = {
        "2 workers / (2 x in-process)": [d / (2 * i) for d, i in zip(two.rate, inp.rate)],
        "2 processes / (2 x in-process)": [p / (2 * i) for p, i in zip(pool.rate, inp.rate)],
        "2 workers / 2 processes": [d / p for d, p in zip(two.rate, pool.rate)],
    }
    lines += [
        f"  {k:<30} {_spread(v, '.1%')}"
        + (f" (target >= {TWO_WORKER_TARGET:.0%})" if k.startswith("2 workers / (2") else "")
        for k, v in per_round.items()
    ]
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=12, help="numerical cases per controller (default 12)")
    ap.add_argument("--stop", type=float, default=40.0)
    ap.add_argument("--dist", default="dist")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    ap.add_argument("--batch-cases", type=int, default=6, help="batch-runner cases per round (default 6)")
    args = ap.parse_args()
    if args.cases < 1 or args.rounds < 1 or args.batch_cases < 1:
        print("bench_study: --cases, --rounds and --batch-cases must be >= 1", file=sys.stderr)
        return 2
    dist = Path(args.dist)
    cases = [
        c
        for c in families.cases(args.cases, 1, ["numerical"], nominal_plant=cli.nominal_plant(dist))
        if c.family == "numerical"
    ]
    shas, assets = run.fmu_assets(dist, sorted({c.controller for c in cases} | {"Foftsmc"}))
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
    blocks, environments = rounds(native_tasks, batch_tasks(args.batch_cases, shas), assets, args.rounds)
    lines = [
        f"{len(tasks)} cases ({args.cases} numerical cases x 3 controllers) of {args.stop:g} s at 1 ms, "
        f"load average {load_before:.2f} -> {os.getloadavg()[0]:.2f}"
    ]
    lines += [f"in-process {e} engine: {rate[e]:.2f} cases/s ({1 / rate[e]:.3f} s/case)" for e in run.ENGINES]
    lines += [f"ratio native / FMPy: {rate['native'] / rate['fmpy']:.2f}x (target >= 3x)"]
    lines += report(blocks, environments, len(tasks), args.batch_cases)
    lines += ["every row of every setup equals its in-process row (status and metrics, bit for bit)"]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
