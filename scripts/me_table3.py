#!/usr/bin/env python3
"""Table 3 with the ME plant: the 40 s scenario of each controller with the plant hosted through
its Model Exchange interface, integrated between communication points by

* FMPy's SUNDIALS CVode (aerialfmu.cosim.me, the FMPy master), and
* DOP853 of the Rust master (fmu_master::me, through aerialfmu_native),

each figure (RMS and |max| error per axis over [10, 40] s) against the study's numerical-family
5-95 % range, or the CS figure within 1e-6 relative where that range is narrower
(aerialfmu.study.solver). Prints one Markdown table per controller; exit 1 if a figure is
outside.

    .venv/bin/python scripts/me_table3.py [--dist dist] [--controllers Foftsmc,Ftsmc,Pid]
        [--rtol 1e-12] [--rust-rtol 1e-12] [--no-rust]
    .venv/bin/python scripts/me_table3.py --family 16 [--controllers Foftsmc,Ftsmc]
        # DOP853 over the numerical family's first 16 perturbations (case i of the default
        # study, seed 1): each figure's median against the CS family's 5-95 % range
        # (aerialfmu.study.solver.check_family)
    .venv/bin/python scripts/me_table3.py --write-ranges STUDY/results.csv
        # the numerical family's ranges (python/aerialfmu/study/numerical_ranges.json) from a
        # study run with --families numerical (seed 1, 200 cases: the default study's)
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from aerialfmu.cosim import scenario
from aerialfmu.cosim.metrics import window_label
from aerialfmu.study import report, run, solver

LABELS = {"x": "x (m)", "y": "y (m)", "z": "z (m)", "phi": "φ (rad)", "theta": "θ (rad)", "psi": "ψ (rad)"}


def _rel(value: float, nominal: float) -> str:
    return f"{(value - nominal) / nominal:+.1e}"


def write_ranges(results: Path) -> None:
    rows = report.read_results(results)
    window = window_label(10.0, 40.0)
    ranges = solver.numerical_ranges(rows, window)
    doc = {
        "source": "aerialfmu-study run --families numerical (seed 1, 200 cases per controller, "
        "native engine, window [10, 40] s): the default study's numerical family",
        "window": window,
        **ranges,
    }
    solver.NUMERICAL_RANGES.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"wrote {solver.NUMERICAL_RANGES}")


def fmpy_run(controller: str, dist: str, rtol: float):
    settings = scenario.Settings(plant_interface="me", me_tolerance=rtol)
    t0 = time.perf_counter()
    r = scenario.run(controller, dist, settings=settings)
    return solver.figures_of(r), time.perf_counter() - t0


def rust_run(controller: str, dist: str, rtol: float):
    """The Rust master's DOP853 run."""
    import aerialfmu_native

    t0 = time.perf_counter()
    columns = aerialfmu_native.Engine().run_case(
        str(Path(dist) / "AerialManipulator.fmu"),
        str(Path(dist) / f"{controller}.fmu"),
        {},
        record=run.RECORD,
        plant_interface="me",
        me_tolerance=rtol,
    )
    return solver.figures_of(columns), time.perf_counter() - t0


def rust_family(controller: str, dist: str, rtol: float, n: int, seed: int = 1) -> int:
    """DOP853 over the numerical family's perturbations 0..n-1; prints a table, returns the
    number of figures whose median is outside."""
    t0 = time.perf_counter()
    runs = solver.dop853_family(Path(dist), controller, n, seed, rtol)
    wall = time.perf_counter() - t0
    ranges = solver.load_ranges()
    checked = solver.check_family(controller, runs, ranges)
    print(
        f"\n### {report.CONTROLLER_LABELS[controller]}: ME plant, Rust DOP853 rtol {rtol:g}, "
        f"the numerical family's perturbations 0-{n - 1} ({wall:.1f} s)\n"
    )
    print("| figure [10, 40] s | CS (nominal) | CS family 5-95 % | ME runs: median | single runs outside | in |")
    print("|---|---:|---:|---:|---:|:-:|")
    nominal = ranges[controller]
    for f in checked:
        axis, kind = f.metric.split(".")
        print(
            f"| {kind.upper() if kind == 'rms' else '|max|'} {LABELS[axis]} | {nominal[f.metric]['nominal']:.6g} | "
            f"{f.low:.6g} - {f.high:.6g} | {f.median:.6g} | {f.outside}/{f.runs} | {'yes' if f.ok else 'NO'} |"
        )
    total_outside = sum(f.outside for f in checked)
    print(f"\nsingle-run figures outside: {total_outside}/{n * len(checked)} (10 % expected of draws of the CS family)")
    return sum(not f.ok for f in checked)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dist", default="dist")
    ap.add_argument("--controllers", default=",".join(scenario.CONTROLLERS))
    ap.add_argument("--rtol", type=float, default=None, help="CVode's relative tolerance (default: cosim.me's)")
    ap.add_argument("--rust-rtol", type=float, default=None, help="DOP853's (default: fmu_master::me's)")
    ap.add_argument("--no-rust", action="store_true", help="FMPy's CVode only")
    ap.add_argument("--write-ranges", type=Path, default=None, metavar="RESULTS.csv")
    ap.add_argument("--family", type=int, default=0, metavar="N", help="DOP853 over N numerical perturbations")
    args = ap.parse_args()
    if args.write_ranges is not None:
        write_ranges(args.write_ranges)
        return 0
    from aerialfmu.cosim.me import DEFAULT_RELATIVE_TOLERANCE

    rtol = args.rtol or DEFAULT_RELATIVE_TOLERANCE
    rust_rtol = args.rust_rtol or DEFAULT_RELATIVE_TOLERANCE
    if args.family > 0:
        failed = sum(rust_family(c, args.dist, rust_rtol, args.family) for c in args.controllers.split(","))
        print(f"\n{failed} median(s) outside their accepted interval", file=sys.stderr)
        return 1 if failed else 0
    ranges = solver.load_ranges()
    failed = 0
    for c in args.controllers.split(","):
        fig, wall = fmpy_run(c, args.dist, rtol)
        checked = solver.check(c, fig, ranges)
        rust = None
        if not args.no_rust:
            rfig, rwall = rust_run(c, args.dist, rust_rtol)
            rust = {f.metric: f for f in solver.check(c, rfig, ranges)}
        print(
            f"\n### {report.CONTROLLER_LABELS[c]}: ME plant, FMPy CVode rtol {rtol:g} ({wall:.1f} s)"
            + ("" if rust is None else f", Rust DOP853 rtol {rust_rtol:g} ({rwall:.1f} s)")
            + "\n"
        )
        head = "| figure [10, 40] s | CS (nominal) | accepted | criterion | FMPy CVode | vs CS | in |"
        sep = "|---|---:|---:|---|---:|---:|:-:|"
        if rust is not None:
            head += " Rust DOP853 | vs CS | in |"
            sep += "---:|---:|:-:|"
        print(head)
        print(sep)
        for f in checked:
            axis, kind = f.metric.split(".")
            line = (
                f"| {kind.upper() if kind == 'rms' else '|max|'} {LABELS[axis]} | {f.nominal:.6g} | "
                f"{f.low:.6g} - {f.high:.6g} | {f.criterion} | {f.value:.6g} | {_rel(f.value, f.nominal)} | "
                f"{'yes' if f.ok else 'NO'} |"
            )
            failed += not f.ok
            if rust is not None:
                g = rust[f.metric]
                line += f" {g.value:.6g} | {_rel(g.value, g.nominal)} | {'yes' if g.ok else 'NO'} |"
                failed += not g.ok
            print(line)
    print(f"\n{failed} figure(s) outside their accepted interval", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
