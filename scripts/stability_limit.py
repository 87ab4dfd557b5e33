#!/usr/bin/env python3
"""The closed loop's stability limit against the communication step, per controller and ordering.

The controllers sample at 1 ms; a longer communication step holds the plant's outputs over
several samples. This runs the default scenario (40 s) through the Rust master (`fmu-master run`,
the FMPy master's algorithm call for call) for every controller, communication step and master
ordering, and writes a Markdown table with the RMS and largest errors over [10 s, T] and a verdict:

    stable     the run finished with every position error within 0.5 m and every attitude
               error within 0.2 rad over [10 s, T] (bounded tracking; PID's paper gains give
               0.17 m in x even at 1 ms)
    unstable   the run finished, but beyond those bounds (a growing or large limit cycle)
    diverged   the plant stopped the run (its state left the plant's validity limits)

The stop time is the largest multiple of the step not beyond 40 s (39.999 s for 3 ms).

The stability limit of a controller and ordering is the longest step for which it and every
shorter step are stable.

    .venv/bin/python scripts/stability_limit.py --out docs/stability_limit.md
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
from aerialfmu.cosim import controllers as registry
from aerialfmu.cosim import metrics
from aerialfmu.cosim.result import Result

CONTROLLERS = registry.NAMES
STEPS_MS = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0)
ALGORITHMS = ("gauss-seidel", "jacobi")
WINDOW_START = 10.0
POSITION_BOUND = 0.5  # m
ATTITUDE_BOUND = 0.2  # rad


def master_binary() -> pathlib.Path:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "fmu-master"], cwd=REPO, check=True)
    return target / "release" / "fmu-master"


def run_case(
    binary: pathlib.Path,
    dist: pathlib.Path,
    controller: str,
    step: float,
    algorithm: str,
    stop_time: float,
    workdir: pathlib.Path,
) -> dict:
    """One run; returns its verdict and errors over [WINDOW_START, T]."""
    out = workdir / f"{controller}_{algorithm}_{step:g}.csv"
    stop_time = round(math.floor(stop_time / step + 1e-9) * step, 12)
    proc = subprocess.run(
        [
            str(binary),
            "run",
            "--plant",
            str(dist / "AerialManipulator.fmu"),
            "--controller",
            str(dist / f"{controller}.fmu"),
            "--stop-time",
            repr(stop_time),
            "--step",
            repr(step),
            "--algorithm",
            algorithm,
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    case = {"controller": controller, "step": step, "algorithm": algorithm, "stop_time": stop_time}
    if proc.returncode == 2:
        raise RuntimeError(f"fmu-master refused the request: {proc.stderr.strip()}")
    if proc.returncode != 0:
        reason = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else f"exit {proc.returncode}"
        return case | {"verdict": "diverged", "reason": reason}
    result = Result.read_csv(out)
    out.unlink()
    t = result.time
    errors = metrics.errors(result)
    window = metrics.compute(result, [(WINDOW_START, float(t[-1]))])[metrics.window_label(WINDOW_START, float(t[-1]))]
    sel = t >= WINDOW_START - 1e-12
    worst_position = max(float(np.max(np.abs(errors[a][sel]))) for a in ("x", "y", "z"))
    worst_attitude = max(float(np.max(np.abs(errors[a][sel]))) for a in ("phi", "theta", "psi"))
    stable = worst_position <= POSITION_BOUND and worst_attitude <= ATTITUDE_BOUND
    return case | {
        "verdict": "stable" if stable else "unstable",
        "theta_rms": window["theta"]["rms"],
        "x_rms": window["x"]["rms"],
        "worst_position": worst_position,
        "worst_attitude": worst_attitude,
    }


def stability_limits(cases: list[dict]) -> dict[tuple[str, str], float | None]:
    """{(controller, algorithm): the longest step that is stable with every shorter one}."""
    limits = {}
    for c in {(x["controller"], x["algorithm"]) for x in cases}:
        limit = None
        for x in sorted((x for x in cases if (x["controller"], x["algorithm"]) == c), key=lambda x: x["step"]):
            if x["verdict"] != "stable":
                break
            limit = x["step"]
        limits[c] = limit
    return limits


def markdown(cases: list[dict], stop_time: float, command: str) -> str:
    limits = stability_limits(cases)
    lines = [
        f"Default scenario ({stop_time:g} s), errors over [{WINDOW_START:g} s, {stop_time:g} s]; "
        f"stable = every position error within {POSITION_BOUND:g} m and every attitude error within "
        f"{ATTITUDE_BOUND:g} rad; diverged = the plant stopped the run (the stop time is the largest multiple "
        f"of the step not beyond {stop_time:g} s). Regenerate with `{command}`.",
        "",
        "| controller | ordering | step (ms) | verdict | θ RMS (mrad) | x RMS (m) | worst position error (m) "
        "| worst attitude error (mrad) |",
        "|---|---|---:|---|---:|---:|---:|---:|",
    ]
    for x in cases:
        if x["verdict"] == "diverged":
            numbers = ["-", "-", "-", "-"]
            at = x["reason"].rsplit(" at t = ", 1)
            x = x | {"verdict": f"diverged (t = {float(at[1]):.3g} s)" if len(at) == 2 else "diverged"}
        else:
            numbers = [
                f"{x['theta_rms'] * 1e3:.3g}",
                f"{x['x_rms']:.2g}",
                f"{x['worst_position']:.2g}",
                f"{x['worst_attitude'] * 1e3:.3g}",
            ]
        lines.append(
            f"| {x['controller']} | {x['algorithm']} | {x['step'] * 1e3:g} | {x['verdict']} | "
            + " | ".join(numbers)
            + " |"
        )
    lines += [
        "",
        "Stability limit (longest stable step, with every shorter step stable):",
        "",
        "| controller | " + " | ".join(ALGORITHMS) + " |",
        "|---|" + "---:|" * len(ALGORITHMS),
    ]
    for controller in dict.fromkeys(x["controller"] for x in cases):
        cells = []
        for algorithm in ALGORITHMS:
            limit = limits.get((controller, algorithm))
            cells.append(
                "-" if (controller, algorithm) not in limits else ("none" if limit is None else f"{limit * 1e3:g} ms")
            )
        lines.append(f"| {controller} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dist", default=str(REPO / "dist"), help="folder of the packaged FMUs [dist]")
    parser.add_argument("--controllers", default=",".join(CONTROLLERS))
    parser.add_argument("--steps-ms", default=",".join(f"{s:g}" for s in STEPS_MS), help="communication steps in ms")
    parser.add_argument("--algorithms", default=",".join(ALGORITHMS))
    parser.add_argument("--stop-time", type=float, default=40.0)
    parser.add_argument("--out", help="write the Markdown table here (else print it)")
    args = parser.parse_args(argv)
    dist = pathlib.Path(args.dist)
    controllers = [c for c in args.controllers.split(",") if c]
    algorithms = [a for a in args.algorithms.split(",") if a]
    try:
        steps = [float(s) * 1e-3 for s in args.steps_ms.split(",") if s]
    except ValueError:
        parser.error(f"--steps-ms expects numbers, got {args.steps_ms!r}")
    for a in algorithms:
        if a not in ALGORITHMS:
            parser.error(f"unknown ordering {a!r} (expected {', '.join(ALGORITHMS)})")
    missing = [n for n in ("AerialManipulator", *controllers) if not (dist / f"{n}.fmu").is_file()]
    if missing:
        print(
            f"stability_limit: no {', '.join(missing)}.fmu in {dist} (cargo run --release -p fmu-pack -- build)",
            file=sys.stderr,
        )
        return 1
    binary = master_binary()
    cases = []
    with tempfile.TemporaryDirectory() as tmp:
        for controller in controllers:
            for algorithm in algorithms:
                for step in steps:
                    case = run_case(binary, dist, controller, step, algorithm, args.stop_time, pathlib.Path(tmp))
                    print(
                        f"stability_limit: {controller} {algorithm} {step * 1e3:g} ms: {case['verdict']}",
                        file=sys.stderr,
                    )
                    cases.append(case)
    command = "python scripts/stability_limit.py" + (f" --out {args.out}" if args.out else "")
    text = markdown(cases, args.stop_time, command)
    if args.out:
        pathlib.Path(args.out).write_text(text)
    else:
        print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
