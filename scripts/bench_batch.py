"""Benchmark of aerialfmu.batch: cases per second on a LocalCluster with 1 and 2 workers, and the
speed-up of warm starts.

    .venv/bin/python scripts/bench_batch.py [--cases 16] [--stop 12] [--prefix 9.999]

* Throughput: cold 12 s Foftsmc cases (arm_q1_amplitude over a grid), the batch runner's LocalCluster of n
  workers (aerialfmu.batch.cluster.local_cluster); cluster start-up and one warm-up case per worker
  (FMU extraction, instantiation) are excluded; the time runs from the first submit to the
  last result.
* Warm start: the same cases in-process (serial), cold vs from the prefix state at --prefix s
  (the prefix simulated once, its time reported separately and amortised in the total).
The 1-minute load average is printed before and after: on a shared 2-core machine it decides
what the 2-worker ratio can be.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from aerialfmu.batch import runner

REPO = Path(__file__).resolve().parents[1]


def tasks(n, stop, shas, warm=None):
    amps = np.linspace(0.1, 0.9, n)
    return [
        {
            "id": f"bench{i}",
            "index": i,
            "values": {"plant": {"arm_q1_amplitude": float(a)}, "controller": {}},
            "stop_time": stop,
            "step": 1e-3,
            "plant_sha": shas["plant"],
            "ctrl_sha": shas["controller"],
            "warm": warm,
            "trace": False,
        }
        for i, a in enumerate(amps)
    ]


def throughput(n_workers, ts, assets):
    from distributed import Client, wait

    from aerialfmu.batch import cluster as cluster_mod

    with cluster_mod.local_cluster(n_workers) as cluster, Client(cluster) as client:
        client.register_plugin(runner.BatchAssets(assets, {}), name="bench-assets")
        workers = list(client.scheduler_info()["workers"])
        warm_up = [
            client.submit(runner.run_case, {**ts[0], "id": f"w{i}"}, workers=[w], pure=False)
            for i, w in enumerate(workers)
        ]
        wait(warm_up)
        t0 = time.perf_counter()
        futs = [client.submit(runner.run_case, t, pure=False) for t in ts]
        res = client.gather(futs)
        dt = time.perf_counter() - t0
    assert all(r["row"]["status"] == "ok" for r in res), [r["row"]["error"] for r in res]
    per_worker = {}
    for r in res:
        per_worker[r["row"]["worker"]] = per_worker.get(r["row"]["worker"], 0) + 1
    return len(ts) / dt, dt, per_worker


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=16)
    ap.add_argument("--stop", type=float, default=12.0)
    ap.add_argument("--prefix", type=float, default=9.999, help="warm start at this time (< arm_t0 = 10 s)")
    ap.add_argument("--dist", default=str(REPO / "dist"))
    args = ap.parse_args()
    dist = Path(args.dist)
    fmu = {"plant": (dist / "AerialManipulator.fmu").read_bytes(), "controller": (dist / "Foftsmc.fmu").read_bytes()}
    shas = {k: runner.sha256(v) for k, v in fmu.items()}
    assets = {shas[k]: v for k, v in fmu.items()}
    runner.install_assets(assets, {}, tempfile.mkdtemp(prefix="bench-batch-"))
    ts = tasks(args.cases, args.stop, shas)
    print(f"cores (affinity): {len(os.sched_getaffinity(0))}; load average before: {os.getloadavg()}")

    rates = {}
    for n in (1, 2):
        rate, dt, per = throughput(n, ts, assets)
        rates[n] = rate
        print(
            f"{n} worker(s): {args.cases} cold {args.stop:g} s cases in {dt:.2f} s = {rate:.2f} cases/s "
            f"(cases per worker: {sorted(per.values())}); load average now {os.getloadavg()[0]:.2f}"
        )
    print(f"2-worker / 1-worker throughput: {rates[2] / rates[1]:.2f}x (target >= 1.7x)")

    # Warm starts, in-process.
    s = runner.session(shas["plant"], shas["controller"])
    s.cold({}, args.stop, 1e-3)  # warm-up
    t0 = time.perf_counter()
    cold = [runner.run_case(t) for t in ts]
    t_cold = time.perf_counter() - t0
    t0 = time.perf_counter()
    ws = s.prefix("bench-warm", {"plant": {}, "controller": {}}, args.stop, 1e-3, args.prefix)
    runner.add_warm_starts({ws.key: ws})
    t_prefix = time.perf_counter() - t0
    t0 = time.perf_counter()
    warm = [runner.run_case({**t, "warm": ws.key}) for t in ts]
    t_warm = time.perf_counter() - t0
    same = all(all(a["row"][k] == b["row"][k] for k in a["row"] if "@" in k) for a, b in zip(cold, warm))
    print(
        f"serial, {args.cases} cases of {args.stop:g} s: "
        f"cold {t_cold:.2f} s ({t_cold / args.cases * 1e3:.0f} ms/case); "
        f"warm from {args.prefix:g} s: prefix {t_prefix:.2f} s once + {t_warm:.2f} s "
        f"({t_warm / args.cases * 1e3:.0f} ms/case)"
    )
    print(
        f"warm-start speed-up: {t_cold / t_warm:.2f}x per case, "
        f"{t_cold / (t_warm + t_prefix):.2f}x including the prefix; "
        f"metrics identical: {same}"
    )
    print(f"load average after: {os.getloadavg()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
