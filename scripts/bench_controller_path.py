"""Per-case cost of a controller given by FMU path against the same controller given by name
(aerialfmu.cosim.controllers), interleaved in one run: name, path, name, path, ...

    .venv/bin/python scripts/bench_controller_path.py [--dist dist] [--rounds 7] [--stop 10]

Prints the median wall time of a scenario run each way and their ratio (1.00: a path costs
nothing more), with the load average before and after.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from aerialfmu.cosim import scenario


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dist", type=Path, default=Path("dist"))
    ap.add_argument("--controller", default="Foftsmc")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--stop", type=float, default=10.0)
    args = ap.parse_args()
    specs = {"name": args.controller, "path": str(args.dist / f"{args.controller}.fmu")}
    load = os.getloadavg()[0]
    times: dict[str, list[float]] = {k: [] for k in specs}
    results = {}
    for _ in range(args.rounds):
        for how, spec in specs.items():
            t0 = time.perf_counter()
            results[how] = scenario.run(spec, args.dist, stop_time=args.stop)
            times[how].append(time.perf_counter() - t0)
    same = (results["name"].data.tobytes() == results["path"].data.tobytes()) and (
        results["name"].names == results["path"].names
    )
    med = {k: statistics.median(v) for k, v in times.items()}
    print(
        f"{args.controller}, {args.stop:g} s, {args.rounds} interleaved rounds, load {load:.2f} -> "
        f"{os.getloadavg()[0]:.2f}: by name {med['name'] * 1e3:.1f} ms, by path {med['path'] * 1e3:.1f} ms "
        f"a case (median); path / name = {med['path'] / med['name']:.3f}; same bits: {'yes' if same else 'NO'}"
    )
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
