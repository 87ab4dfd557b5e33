"""Cases per second of the native engine (aerialfmu_native: the Rust master in-process) against
the FMPy master (scripts/cosim), in one run, on the same packaged FMUs and cases.

    .venv/bin/python scripts/bench_native.py [--cases 6] [--stop 12] [--controller Foftsmc]

Each case is the closed loop from 0 to --stop s at 1 ms, recording every step (as the
scenario), with a different arm amplitude per case. The engines alternate case by case (so a
load change on the shared machine hits both); one warm-up case each is excluded (FMU
extraction and loading, which the native Engine does once and then keeps). Prints each
engine's cases/s, the ratio, and the 1-minute load average before and after.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import aerialfmu_native  # noqa: E402
from aerialfmu.cosim import scenario  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=6)
    ap.add_argument("--stop", type=float, default=12.0)
    ap.add_argument("--controller", default="Foftsmc", choices=scenario.CONTROLLERS)
    ap.add_argument("--dist", default=str(HERE.parent / "dist"))
    args = ap.parse_args()
    if args.cases < 1:
        print("bench_native: --cases must be >= 1", file=sys.stderr)
        return 2
    plant = os.path.join(args.dist, "AerialManipulator.fmu")
    controller = os.path.join(args.dist, f"{args.controller}.fmu")
    for path in (plant, controller):
        if not os.path.isfile(path):
            print(f"bench_native: {path} not found (run: cargo run --release -p fmu-pack -- build)", file=sys.stderr)
            return 1

    engine = aerialfmu_native.Engine()

    def native(amplitude: float) -> float:
        cols = engine.run_case(plant, controller, {"plant.arm_q1_amplitude": amplitude}, stop_time=args.stop, step=1e-3)
        return float(cols["x"][-1])

    def fmpy(amplitude: float) -> float:
        settings = scenario.Settings()
        settings.add("plant", "arm_q1_amplitude", amplitude)
        return float(scenario.run(args.controller, dist=args.dist, stop_time=args.stop, settings=settings)["x"][-1])

    load_before = os.getloadavg()[0]
    amplitudes = np.linspace(0.1, 0.9, args.cases)
    native(0.5), fmpy(0.5)  # warm-up: loading, extraction
    spent = {"native": 0.0, "fmpy": 0.0}
    for a in amplitudes:
        for name, run in (("native", native), ("fmpy", fmpy)):
            t0 = time.perf_counter()
            x_end = run(float(a))
            spent[name] += time.perf_counter() - t0
            if name == "native":
                x_native = x_end
            elif x_end != x_native:
                print(
                    f"bench_native: engines disagree at amplitude {a}: x({args.stop}) {x_native!r} vs {x_end!r}",
                    file=sys.stderr,
                )
                return 1
    rates = {name: args.cases / t for name, t in spent.items()}
    print(
        f"{args.cases} cases of {args.stop:g} s at 1 ms, {args.controller}, load average "
        f"{load_before:.1f} -> {os.getloadavg()[0]:.1f}"
    )
    print(
        f"native engine (aerialfmu_native): {rates['native']:.2f} cases/s ({spent['native'] / args.cases:.3f} s/case)"
    )
    print(f"FMPy master (scripts/cosim):      {rates['fmpy']:.2f} cases/s ({spent['fmpy'] / args.cases:.3f} s/case)")
    print(f"ratio native / FMPy: {rates['native'] / rates['fmpy']:.2f}x (target >= 3x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
