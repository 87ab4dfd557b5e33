"""aerialfmu-study: Table 3 as a distribution, a seeded Monte Carlo study (also ``python -m aerialfmu.study``).

    aerialfmu-study run --out DIR [--cases N] [--family-cases FAMILY=N] [--seed S]
                        [--families numerical,model,sensor,cosim[,solver]]
                        [--controllers Foftsmc,Ftsmc,Pid] [--stop-time T] [--window-start A]
                        [--engine native|fmpy] [--workers N | --serial | --scheduler tls://HOST:PORT
                        [--tls-ca-file CA --tls-cert CERT --tls-key KEY]]
                        [--report DIR | --no-report]
    aerialfmu-study cases [--cases N] [--seed S] ...   # list the cases (JSON lines), run nothing
    aerialfmu-study report DIR [--report OUT]          # the report again from DIR/results.csv

The default study: 200 cases per controller and family, seed 1, 40 s, metrics over [10 s, T],
the native engine when installed, on an embedded LocalCluster. DIR/results.csv holds one row
per run (sorted: independent of the order of completion); the report (default DIR/report) is
a Markdown file with one box-plot PNG per family. The optional family ``solver`` (the plant's
Model Exchange interface under FMPy's CVode, always on the FMPy engine) runs only when
``--families`` names it, e.g. ``--families numerical,solver --family-cases solver=20``.

Exit codes: 0 the study ran (cases that diverged are data), 1 every case failed or the run
stopped, 2 a bad request (unknown family or controller, missing FMU, bad engine or scheduler).
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from dataclasses import asdict
from pathlib import Path

from aerialfmu.batch import cluster, runner
from aerialfmu.cosim import controllers as registry
from aerialfmu.cosim.cli import positive_float, positive_int
from aerialfmu.cosim.scenario import CONTROLLERS, PLANT, STOP_TIME
from aerialfmu.errors import ConfigError, run_command
from aerialfmu.fmu import is_real, load_fmu

from . import families as families_mod

DEFAULT_CASES = 200
DEFAULT_SEED = 1
WINDOW_START = 10.0


def _names(text: str, allowed, what: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in allowed]
    if bad or not names:
        raise ConfigError(f"unknown {what} {bad[0] if bad else text!r}; expected some of {', '.join(allowed)}")
    return names


def nominal_plant(dist: Path) -> dict[str, float]:
    """The plant's Real parameter start values (the model family scales them)."""
    f = load_fmu(dist / f"{PLANT}.fmu")
    return {
        v.name: float(v.start)
        for v in f.model_description.modelVariables
        if v.causality == "parameter" and is_real(v) and v.start is not None
    }


def chosen_controllers(args) -> list[registry.Controller]:
    """The --controllers specs resolved (shipped names, FMU paths, LABEL=PATH)."""
    specs = [n.strip() for n in args.controllers.split(",") if n.strip()]
    if not specs:
        raise ConfigError(f"--controllers: expected a comma-separated list, e.g. {','.join(CONTROLLERS)}")
    return registry.resolve_all(specs, Path(args.dist))


def plan(args) -> list[families_mod.Case]:
    fams = _names(args.families, families_mod.ALL_FAMILIES, "family")
    controllers = [c.key for c in chosen_controllers(args)]
    dist = Path(args.dist)
    if not (dist / f"{PLANT}.fmu").is_file():
        raise ConfigError(
            f"FMU not found: {dist / f'{PLANT}.fmu'} (build them with: cargo run --release -p fmu-pack -- build)"
        )
    family_cases = {}
    for item in args.family_cases:
        family, eq, n = item.partition("=")
        if family not in families_mod.ALL_FAMILIES or not eq or not n.isdigit() or int(n) < 1:
            raise ConfigError(
                f"--family-cases {item!r}: expected FAMILY=N (N >= 1), "
                f"FAMILY one of {', '.join(families_mod.ALL_FAMILIES)}"
            )
        family_cases[family] = int(n)
    return families_mod.cases(args.cases, args.seed, fams, controllers, nominal_plant(dist), family_cases)


def _add_plan_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--cases",
        type=positive_int,
        default=DEFAULT_CASES,
        help=f"cases per controller and family (default {DEFAULT_CASES})",
    )
    p.add_argument(
        "--family-cases",
        action="append",
        default=[],
        metavar="FAMILY=N",
        help="another number of cases for one family, e.g. sensor=50 (repeatable)",
    )
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, help=f"seed of every draw (default {DEFAULT_SEED})")
    p.add_argument(
        "--families",
        default=",".join(families_mod.FAMILIES),
        help=f"comma-separated (default {','.join(families_mod.FAMILIES)}; also: "
        f"{','.join(families_mod.OPTIONAL_FAMILIES)}, the ME plant under CVode)",
    )
    p.add_argument(
        "--controllers",
        default=",".join(CONTROLLERS),
        help=f"shipped names, FMU paths or LABEL=PATH, comma-separated (default {','.join(CONTROLLERS)})",
    )
    p.add_argument("--dist", default="dist", help="directory of the FMUs (default: dist)")


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="aerialfmu-study",
        description=__doc__.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run the study and write its report")
    _add_plan_options(r)
    r.add_argument("--out", required=True, help="output directory: results.csv (and report/ by default)")
    r.add_argument("--stop-time", type=positive_float, default=STOP_TIME, help=f"s (default {STOP_TIME:g})")
    r.add_argument(
        "--window-start",
        type=float,
        default=WINDOW_START,
        help=f"start of the metric window [A, T] in s (default {WINDOW_START:g})",
    )
    r.add_argument(
        "--engine",
        choices=("native", "fmpy"),
        default=None,
        help="native (the Rust master, aerialfmu_native; default when installed) or fmpy",
    )
    cluster.add_where_arguments(r)
    r.add_argument("--workers", type=positive_int, default=None, help="LocalCluster size (default: the cores)")
    r.add_argument("--connect-timeout", type=positive_float, default=10.0, help="s (default 10)")
    runner.add_time_limit_argument(r)
    cluster.add_tls_arguments(r)
    rp = r.add_mutually_exclusive_group()
    rp.add_argument("--report", help="report directory (default OUT/report)")
    rp.add_argument("--no-report", action="store_true", help="results.csv only")
    c = sub.add_parser("cases", help="list the cases, run nothing")
    _add_plan_options(c)
    p = sub.add_parser("report", help="the report from a results directory")
    p.add_argument("out", help="directory holding results.csv")
    p.add_argument("--report", help="report directory (default OUT/report)")
    p.add_argument("--command", default="", help="the command that produced the results (printed in the report)")
    return ap


def _cmd_cases(args) -> int:
    for case in plan(args):
        print(json.dumps({"case_id": case.id, **asdict(case)}))
    return 0


def _cmd_run(args, argv) -> int:
    from . import report
    from .run import native_available, run_study

    engine = args.engine or ("native" if native_available() else "fmpy")
    cases = plan(args)
    path, rows, wall = run_study(
        cases,
        Path(args.out),
        Path(args.dist),
        engine,
        args.stop_time,
        args.window_start,
        scheduler=args.scheduler,
        n_workers=args.workers,
        serial=args.serial,
        connect_timeout=args.connect_timeout,
        tls=cluster.tls_of(args),
        controller_files={c.key: c.path for c in chosen_controllers(args) if c.shipped is None},
        case_time_limit=args.case_time_limit or None,
    )
    failed = sum(r["status"] == "error" for r in rows)
    print(f"study: {len(rows)} runs ({failed} errors) in {wall:.1f} s, engine {engine}: {path}")
    if not args.no_report:
        command = "aerialfmu-study " + " ".join(shlex.quote(a) for a in argv)
        out = report.write(path, Path(args.report or Path(args.out) / "report"), command, wall)
        print(f"study: report {out}")
    return 1 if rows and failed == len(rows) else 0


def _cmd_report(args) -> int:
    from . import report

    results = Path(args.out) / "results.csv"
    if not results.is_file():
        raise ConfigError(f"no results: {results} does not exist")
    print(report.write(results, Path(args.report or Path(args.out) / "report"), args.command))
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = _parser().parse_args(argv)
    if args.cmd == "run":
        return run_command("study", lambda: _cmd_run(args, argv))
    commands = {"cases": _cmd_cases, "report": _cmd_report}
    return run_command("study", lambda: commands[args.cmd](args))
