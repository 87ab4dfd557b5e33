"""aerialfmu-batch: parameter sweeps of the closed loop on dask.distributed (also ``python -m aerialfmu.batch``).

    aerialfmu-batch run SWEEP.toml --out DIR [--dist DIR] [--plant-dist DIR]
                    [--plant-interface cs|me [--me-tolerance RTOL]]
                    [--scheduler tls://HOST:PORT [--tls-ca-file CA --tls-cert CERT --tls-key KEY]
                     | --workers N | --serial]
                    [--traces DIR [--trace-every K] [--trace-format parquet|csv]] [--cold]
                    [--retry-errors] [--metric NAME] [--progress | --no-progress] [--strict]
    aerialfmu-batch cases SWEEP.toml           # list the enumerated cases (id and values), run nothing
    aerialfmu-batch plot DIR [--metric NAME]   # summary.png again from DIR/results.csv

Exit codes (EXIT_CODES): 0 the sweep ran (failed cases, if not all, are rows with status
error); 1 every case run failed, or a co-simulation or cluster failure stopped the sweep; 2 a
bad request (unknown name, value out of range, malformed file, missing FMU folder, bad or
unreachable scheduler address, a TLS connection refused); 3 --strict and at least one case
failed; 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from aerialfmu.cosim.cli import positive_float, positive_int
from aerialfmu.cosim.scenario import PLANT, PLANT_INTERFACES
from aerialfmu.errors import ConfigError, run_command

from . import cluster, runner
from . import results as results_mod
from . import sweep as sweep_mod

EXIT_CODES = """\
exit codes:
  0    the sweep ran; cases that failed (not all) are rows with status = error
  1    every case that ran failed, or a co-simulation or cluster failure stopped the sweep
  2    bad request: unknown name, value outside its declared range, malformed sweep file,
       missing FMU, bad or unreachable --scheduler address, TLS refused (certificate, CA)
  3    --strict and at least one case failed
  130  interrupted (Ctrl-C): finished cases are in the results file; rerun to resume
"""

PROGRESS_HELP = (
    "show the progress line on stderr, 'batch: DONE/TOTAL cases, F failed, R cases/s, eta S s' "
    "(redrawn in place on a terminal, else one line per 10%% of the cases); default: only when "
    "stderr is a terminal"
)


def _dist_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--dist", default="dist", help="directory of the FMUs: dist (FMI 2.0, the default) or dist/fmi3 (FMI 3.0)"
    )
    p.add_argument(
        "--plant-dist",
        default=None,
        metavar="DIR",
        help="directory of the plant FMU when not --dist (a mixed pair, e.g. --plant-dist dist/fmi3)",
    )
    p.add_argument(
        "--plant-interface",
        choices=PLANT_INTERFACES,
        default=None,
        help="cs: the plant's fmi2DoStep (its RK4); me: its Model Exchange interface under FMPy's "
        "SUNDIALS CVode between communication points (default: the sweep's [sweep] plant_interface, else cs)",
    )
    p.add_argument(
        "--me-tolerance",
        type=positive_float,
        default=None,
        help="CVode's relative tolerance for an ME plant (default: the sweep's me_tolerance, else 1e-12)",
    )


def _load(args) -> sweep_mod.Sweep:
    sw = sweep_mod.load(args.sweep, args.dist, args.plant_dist)
    if args.plant_interface is not None or args.me_tolerance is not None:
        sw.set_plant_interface(args.plant_interface or sw.plant_interface, args.me_tolerance)
    return sw


def _parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    ap = argparse.ArgumentParser(
        prog="aerialfmu-batch",
        description="Batch co-simulation sweeps on dask.distributed",
        epilog=EXIT_CODES,
        formatter_class=fmt,
    )
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a sweep", epilog=EXIT_CODES, formatter_class=fmt)
    r.add_argument("sweep", help="sweep definition (TOML)")
    r.add_argument("--out", required=True, help="output directory: results.csv, summary.png")
    _dist_options(r)
    cluster.add_where_arguments(r)
    r.add_argument(
        "--workers", type=positive_int, default=None, help="LocalCluster size (default: the number of cores)"
    )
    r.add_argument(
        "--connect-timeout",
        type=positive_float,
        default=10.0,
        help="seconds to wait for the scheduler and its first worker (default 10)",
    )
    cluster.add_tls_arguments(r)
    r.add_argument("--traces", help="directory for the trace of every case (<case_id>.parquet or .csv)")
    r.add_argument(
        "--trace-every",
        type=positive_int,
        default=1,
        help="record every K-th communication step in the traces, and the last (default 1)",
    )
    r.add_argument(
        "--trace-format",
        choices=("parquet", "csv"),
        default="parquet",
        help="traces as Parquet (zstd, pyarrow; units in the field metadata; default) or as the "
        "cosim CSV (names line, units line, %%.17g rows)",
    )
    r.add_argument("--cold", action="store_true", help="no warm start even if the sweep allows one")
    r.add_argument(
        "--retry-errors", action="store_true", help="on resume, run failed cases again (their old rows are replaced)"
    )
    r.add_argument("--retries", type=int, default=2, help="dask retries per task (default 2)")
    runner.add_time_limit_argument(r)
    r.add_argument(
        "--metric",
        default=None,
        help="metric of the summary plot and table ({T} = stop time; default y.rms@10-{T}, "
        "or y.rms@0-{T} when T <= 10 s)",
    )
    r.add_argument("--strict", action="store_true", help="exit 3 when a case failed")
    pr = r.add_mutually_exclusive_group()
    pr.add_argument("--progress", dest="progress", action="store_true", default=None, help=PROGRESS_HELP)
    pr.add_argument("--no-progress", dest="progress", action="store_false", help="no progress line")
    c = sub.add_parser(
        "cases",
        help="list the cases of a sweep (values checked against the FMUs)",
        epilog=EXIT_CODES,
        formatter_class=fmt,
    )
    c.add_argument("sweep")
    _dist_options(c)
    p = sub.add_parser("plot", help="summary plot from a results directory", epilog=EXIT_CODES, formatter_class=fmt)
    p.add_argument("out")
    p.add_argument("--metric", default=None, help="default: as for run")
    p.add_argument("--dist", default="dist", help="directory of the FMUs, for the parameters' units (default: dist)")
    return ap


def _cmd_cases(args) -> int:
    sw = _load(args)
    for c in sw.cases():
        print(json.dumps({"index": c.index, "case_id": c.id, "controller": c.controller, **c.values}))
    problem = sw.warm_start_problem()
    print(
        f"# {sw.mode}: {len(sw.cases())} cases; warm start: "
        f"{'at ' + format(sw.warm_start_until, 'g') + ' s' if not problem else 'no (' + problem + ')'}",
        file=sys.stderr,
    )
    return 0


def _cmd_plot(args) -> int:
    from aerialfmu.fmu import load_fmu

    from . import plot

    header, rows = results_mod.read(Path(args.out) / "results.csv")
    if header is None:
        raise ConfigError(f"no results in {args.out}")
    params = [h for h in header if h.startswith(("plant.", "controller.", "sensors."))]
    stop = max(float(h.rsplit("-", 1)[1]) for h in header if "@" in h)
    metric = (args.metric or results_mod.default_metric(stop)).replace("{T}", f"{stop:g}")
    if metric not in header:
        raise ConfigError(f"unknown metric {metric!r}")
    variables = {}
    for role, model in [("plant", PLANT), ("sensors", "Sensors")] + [
        ("controller", c) for c in sorted({r["controller"] for r in rows})
    ]:
        path = Path(args.dist) / f"{model}.fmu"
        if path.is_file():
            f = load_fmu(path)
            variables.update(
                {
                    n: f.variables[n.split(".", 1)[1]]
                    for n in params
                    if n.startswith(role + ".") and n.split(".", 1)[1] in f.variables
                }
            )
    plot.summary(rows, params, metric, Path(args.out) / "summary.png", units=plot.units_of(variables, params))
    print(Path(args.out) / "summary.png")
    return 0


def _cmd_run(args) -> int:
    from . import plot
    from .execute import run_sweep

    sw = _load(args)
    o = run_sweep(
        sw,
        args.out,
        scheduler=args.scheduler,
        n_workers=args.workers,
        serial=args.serial,
        traces=args.traces,
        trace_every=args.trace_every,
        trace_format=args.trace_format,
        cold=args.cold,
        progress=args.progress,
        retry_errors=args.retry_errors,
        retries=args.retries,
        case_time_limit=args.case_time_limit or None,
        plot_metric=args.metric,
        connect_timeout=args.connect_timeout,
        tls=cluster.tls_of(args),
    )
    print(
        f"batch: {o.total} cases: {o.ran} run now ({o.errors} failed), {o.skipped} already done; "
        f"warm start: {'yes' if o.warm else 'no'}; {o.wall_time_s:.1f} s; results {o.results_path}"
    )
    if o.all_rows:
        unit = plot.metric_label(o.metric)[len(o.metric) :].strip(" []")
        print(results_mod.summary_table(o.all_rows, o.metric, sw.names, unit))
    if o.ran and o.errors == o.ran:
        print(f"batch: error: every case that ran failed ({o.errors})", file=sys.stderr)
        return 1
    return 3 if args.strict and o.errors else 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    commands = {"cases": _cmd_cases, "plot": _cmd_plot, "run": _cmd_run}
    return run_command(
        "batch",
        lambda: commands[args.cmd](args),
        "batch: interrupted; the finished cases are in the results file: rerun the same command to resume",
    )
