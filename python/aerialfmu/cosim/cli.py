"""Command line: ``aerialfmu-scenario {run,report,reference} ...`` (also ``python -m aerialfmu.cosim``).

Relative paths, the defaults (dist, out, tests/reference) included, are relative to the working
directory: run it from the repository's root (scripts/run does).

Exit codes: 0 success; 1 the co-simulation failed (missing FMU, an FMU call returned Error);
2 bad request (unknown option, controller, variable or target; non-numeric value; bad mapping).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

from aerialfmu.errors import ConfigError, CosimError, run_command

from . import metrics as metrics_mod
from . import report, scenario
from .plan import ALGORITHMS
from .result import Result

EPILOG_SET = """\
start values:
  --set plant.NAME=VALUE        a plant parameter/input start value (e.g. plant.arm_t0=12)
  --set controller.NAME=VALUE   every selected controller that declares NAME (e.g. controller.h1_x=0.05)
  --set Foftsmc.NAME=VALUE      one controller only (its label: Foftsmc, Ftsmc, Pid, or yours)
  --set sensors.NAME=VALUE      the Sensors FMU (needs --sensors), e.g. sensors.sigma_position=5e-4
  --set reference.NAME=VALUE    the scenario's reference, which every run is scored against:
                                target_x, target_y, target_z, target_yaw, start, duration
                                (the shipped controllers follow it)
  --config FILE.toml            tables [plant], [controller], [LABEL], [sensors], [reference], and
                                [master] (stop_time, step, record_every, algorithm,
                                connections = ["src.var->dst.var"], auto_connect,
                                plant_interface = "cs" | "me", me_tolerance);
                                the command line overrides the file.
connections:
  outputs and inputs of the same name are connected automatically (plant.x->controller.x,
  controller.F->plant.F, ...); --connect SRC.VAR->DST.VAR adds or replaces one (units are
  'plant' and 'controller'); --no-auto-connect keeps only the explicit ones.
sensors:
  --sensors puts <dist>/Sensors.fmu between plant and controller, stepped sensors, controller,
  plant and wired by its naming scheme (docs/models.md, "The sensors"): plant.NAME -> sensors.NAME_true,
  sensors.NAME -> controller.NAME for each Sensors input NAME_true, the other controller inputs
  from the plant; these replace the automatic connections (--connect adds to or replaces them,
  unit 'sensors' included). The same loop as 'fmu-master run --sensors', bit for bit.
"""


def positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {v}")
    return v


def positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {v}")
    return v


def _controllers(text: str) -> list[str]:
    names = [c.strip() for c in text.split(",") if c.strip()]
    if not names:
        raise argparse.ArgumentTypeError("expected a comma-separated list, e.g. Foftsmc,Ftsmc,Pid")
    return names


CONTROLLERS_HELP = (
    "comma-separated controllers: shipped names, FMU paths (FMI 2.0 or 3.0, any exporter; labelled by "
    f"their modelIdentifier) or LABEL=PATH (default: {','.join(scenario.CONTROLLERS)}; docs/your-controller.md)"
)


def _add_sim_options(p: argparse.ArgumentParser, record_every_default: int | None) -> None:
    p.add_argument(
        "--controllers",
        type=_controllers,
        default=list(scenario.CONTROLLERS),
        help=CONTROLLERS_HELP,
    )
    p.add_argument("--stop-time", type=positive_float, default=None, help="stop time in s (default: 40)")
    p.add_argument("--step", type=positive_float, default=None, help="communication step in s (default: 1e-3)")
    p.add_argument(
        "--dist",
        type=Path,
        default=Path("dist"),
        help="folder of the .fmu files: dist (FMI 2.0, the default) or dist/fmi3 (FMI 3.0)",
    )
    p.add_argument(
        "--plant-dist",
        type=Path,
        default=None,
        metavar="DIR",
        help="folder of the plant FMU when not --dist, e.g. dist/fmi3 with --dist dist: an FMI 3.0 "
        "plant with FMI 2.0 controllers",
    )
    p.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="TARGET.NAME=VALUE",
        help="start value of a parameter or input (repeatable; see below)",
    )
    p.add_argument(
        "--config", type=Path, default=None, metavar="FILE.toml", help="TOML file of start values and master options"
    )
    p.add_argument(
        "--connect", action="append", default=[], metavar="SRC.VAR->DST.VAR", help="explicit connection (repeatable)"
    )
    p.add_argument("--no-auto-connect", action="store_true", help="connect only what --connect/[master] lists")
    p.add_argument(
        "--sensors",
        action="store_true",
        help="the Sensors FMU (<dist>/Sensors.fmu) between plant and controller (see below)",
    )
    p.add_argument(
        "--plant-interface",
        choices=scenario.PLANT_INTERFACES,
        default=None,
        help="cs (default: the plant's fmi2DoStep, its own RK4) or me (its Model Exchange interface, "
        "integrated by FMPy's SUNDIALS CVode between communication points)",
    )
    p.add_argument(
        "--me-tolerance",
        type=positive_float,
        default=None,
        help="CVode's relative tolerance for --plant-interface me (default: 1e-12)",
    )
    p.add_argument(
        "--algorithm",
        choices=ALGORITHMS,
        default=None,
        help="gauss-seidel (default: controller, then plant with the fresh command) or jacobi "
        "(both from the previous point: one step of delay)",
    )
    if record_every_default is not None:
        p.add_argument(
            "--record-every",
            type=positive_int,
            default=None,
            help=f"record every N communication steps (default: {record_every_default})",
        )
    prog = p.add_mutually_exclusive_group()
    prog.add_argument(
        "--progress",
        dest="progress",
        action="store_true",
        default=None,
        help="show a progress bar on stderr (default: when stderr is a terminal)",
    )
    prog.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="aerialfmu-scenario",
        description="Closed-loop co-simulation of the aerial-manipulator plant FMU with the Foftsmc, "
        "Ftsmc and Pid controller FMUs (the paper's section 4 scenario) through FMPy.",
        epilog="Run 'aerialfmu-scenario COMMAND --help' for the options of a command. Exit codes: 0 ok, "
        "1 co-simulation failed, 2 bad request.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    fmt = argparse.RawDescriptionHelpFormatter

    p = sub.add_parser(
        "run",
        help="run the scenario per controller; write CSVs, Table 3, Figure 3, metrics",
        description="Runs the scenario for each controller and writes out/<controller>.csv, "
        "out/table3.md, out/figure3.png, out/metrics.json; prints Table 3.",
        epilog=EPILOG_SET,
        formatter_class=fmt,
    )
    _add_sim_options(p, 1)
    p.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: %(default)s)")
    p.add_argument(
        "--paper",
        type=Path,
        default=report.DEFAULT_PAPER,
        help="the paper's Markdown file (for Table 3's values; default: %(default)s)",
    )
    p.add_argument("--no-figure", action="store_true", help="do not write figure3.png")
    p.add_argument(
        "--record",
        dest="records",
        action="append",
        default=[],
        metavar="UNIT.NAME[,...]",
        help="more columns for the CSVs (repeatable, comma-separated): UNIT.NAME with UNIT plant, "
        "controller or sensors, e.g. --record sensors.x,sensors.theta; appended to the default "
        "columns (plant outputs, controller outputs, which keep their names) and named UNIT.NAME",
    )

    p = sub.add_parser(
        "report",
        help="Table 3, Figure 3 and metrics from result CSVs (this tool's, fmu-master's or another tool's)",
        description="Table 3, Figure 3 and metrics.json of runs given as CSV files: each RUN is "
        "[LABEL=]FILE.csv (the label defaults to the file's stem), with a column 'time' and the plant's "
        "x, y, z, phi, theta, psi (aerialfmu-scenario run, fmu-master run, or another master's result; "
        "'component.name' columns are matched by their last part). Without RUN: <out>/<label>.csv of "
        "--controllers. Every run is scored against the scenario's reference.",
    )
    p.add_argument("runs", nargs="*", metavar="RUN", help="[LABEL=]FILE.csv (repeatable)")
    p.add_argument(
        "--controllers",
        type=_controllers,
        default=None,
        help=f"labels of the CSVs <out>/<label>.csv to read when no RUN is given "
        f"(default: {','.join(scenario.CONTROLLERS)})",
    )
    p.add_argument(
        "--out", type=Path, default=Path("out"), help="folder of the CSVs and the outputs (default: %(default)s)"
    )
    p.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="reference.NAME=VALUE",
        help="the scenario's reference, as for run (repeatable)",
    )
    p.add_argument("--paper", type=Path, default=report.DEFAULT_PAPER, help="the paper's Markdown file")
    p.add_argument("--no-figure", action="store_true", help="do not write figure3.png")

    p = sub.add_parser(
        "reference",
        help="write the decimated reference CSVs of the tests",
        description="Runs the default scenario for each controller and writes "
        "<out>/<controller>.csv every 50 ms with the plant outputs, the command "
        "and the tracked reference (the files tests/python/test_closed_loop.py "
        "compares against).",
        epilog=EPILOG_SET,
        formatter_class=fmt,
    )
    _add_sim_options(p, None)
    p.add_argument("--out", type=Path, default=Path("tests/reference"), help="folder (default: %(default)s)")
    return parser


class ProgressBar:
    """A one-line bar on stderr, redrawn in place with a carriage return."""

    def __init__(self, label: str, enabled: bool, width: int = 30):
        self.label, self.enabled, self.width = label, enabled, width
        self.t0 = time.perf_counter()
        self.last = -1.0

    def __call__(self, t: float, stop: float) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self.last < 0.1 and t < stop:  # redraw at most 10 times a second
            return
        self.last = now
        frac = min(1.0, t / stop if stop > 0 else 1.0)
        n = int(round(frac * self.width))
        wall = time.perf_counter() - self.t0
        sys.stderr.write(
            f"\r{self.label:<8} [{'#' * n}{'.' * (self.width - n)}] {frac * 100:5.1f}%  "
            f"t = {t:6.2f} / {stop:g} s  {wall:6.1f} s wall"
        )
        sys.stderr.flush()

    def done(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _settings(args) -> scenario.Settings:
    settings = scenario.Settings()
    if args.config is not None:
        scenario.load_config(args.config, settings)
    scenario.parse_set(args.sets, settings)
    settings.connections += args.connect
    if args.no_auto_connect:
        settings.auto_connect = False
    if args.algorithm is not None:
        settings.algorithm = args.algorithm
    if args.plant_interface is not None:
        settings.plant_interface = args.plant_interface
    if args.me_tolerance is not None:
        settings.me_tolerance = args.me_tolerance
    return settings


def _master_option(args, settings, name, default, cast):
    v = getattr(args, name, None)
    if v is not None:
        return v
    if name in settings.master:
        try:
            v = cast(settings.master[name])
        except (TypeError, ValueError):
            raise ConfigError(f"[master] {name}: invalid value {settings.master[name]!r}") from None
        if not v > 0:
            raise ConfigError(f"[master] {name}: must be positive, got {v}")
        return v
    return default


def _simulate(args, record_every: int, record=None) -> dict[str, Result]:
    settings = _settings(args)
    stop = _master_option(args, settings, "stop_time", scenario.STOP_TIME, float)
    step = _master_option(args, settings, "step", scenario.STEP, float)
    extra = [c.strip() for item in getattr(args, "records", []) for c in item.split(",") if c.strip()]
    paths = scenario.fmu_paths(args.dist, args.controllers, args.plant_dist, sensors=args.sensors)
    for p in paths.values():
        if not p.is_file():
            raise CosimError(f"FMU not found: {p} (build them with: cargo run --release -p fmu-pack -- build)")
    values = scenario.resolve_start_values(settings, paths)
    # Build (and so check) every co-simulation before running the first one.
    keys = [k for k in paths if k not in (scenario.PLANT, scenario.SENSORS)]
    sims = {
        c: scenario.build(
            c,
            paths,
            values[c],
            settings.connections,
            settings.auto_connect,
            settings.algorithm,
            record,
            sensors=args.sensors,
            extra_record=extra,
            plant_interface=settings.plant_interface,
            me_tolerance=settings.me_tolerance,
        )
        for c in keys
    }
    show = sys.stderr.isatty() if args.progress is None else args.progress
    results = {}
    for c, sim in sims.items():
        bar = ProgressBar(c, show)
        r = sim.run(stop, step, record_every=record_every, progress=bar, instance_prefix=f"{c}.")
        bar.done()
        r.info["controller"] = c
        results[c] = r
        print(
            f"cosim: {c}: {r.info['n_steps']} steps of {step:g} s in {r.info['wall_time_loop_s']:.2f} s "
            f"(+{r.info['wall_time_init_s']:.3f} s set-up), {settings.algorithm}"
            + (", with Sensors" if args.sensors else "")
            + (", ME plant (CVode)" if settings.plant_interface == "me" else ""),
            file=sys.stderr,
        )
    return results


def _paper(path: Path):
    try:
        return report.paper_table3(path)
    except CosimError as e:
        print(f"cosim: warning: {e}; Table 3 without the paper's values", file=sys.stderr)
        return None


def _write_reports(
    results: dict[str, Result], out: Path, paper_path: Path, figure: bool, reference=scenario.PAPER
) -> str:
    m = metrics_mod.compute_all(results, reference=reference)
    first = next(iter(results.values()))
    info = (
        (
            f"Co-simulation through FMPy: {first.info.get('algorithm', '?')}, step {first.info.get('step', '?')} s, "
            f"t in [0, {first['time'][-1]:g}] s, {len(first.time)} recorded points."
        )
        if first.info
        else ""
    )
    table = report.table3_markdown(m, _paper(paper_path), list(results), info=info)
    out.mkdir(parents=True, exist_ok=True)
    (out / "table3.md").write_text(table, encoding="utf-8")
    runs = {c: r.info for c, r in results.items()}
    doc = {
        "definitions": {
            "error": "x - x_r, y - y_r, z - z_r, phi - 0, theta - 0, wrap(psi - psi_r); x_r, y_r, z_r, psi_r "
            "the scenario's reference (aerialfmu.cosim.reference)",
            "reference": dataclasses.asdict(reference),
            "max": "signed error of largest magnitude",
            "rms": "sqrt(mean(e^2)) over the samples",
            "l2": "sqrt(integral e^2 dt), trapezoid",
            "t_max": "time of max",
            "units": metrics_mod.UNITS,
        },
        "metrics": m,
        "runs": runs,
    }
    (out / "metrics.json").write_text(json.dumps(doc, indent=2, default=str) + "\n", encoding="utf-8")
    if figure:
        report.figure3(results, out / "figure3.png", reference=reference)
    return table


def cmd_run(args) -> int:
    settings_probe = _settings(args)
    record_every = _master_option(args, settings_probe, "record_every", 1, int)
    results = _simulate(args, record_every)
    args.out.mkdir(parents=True, exist_ok=True)
    for c, r in results.items():
        r.write_csv(args.out / f"{c}.csv")
    table = _write_reports(results, args.out, args.paper, not args.no_figure, settings_probe.reference)
    print(table)
    written = (
        [f"{c}.csv" for c in results] + ["table3.md", "metrics.json"] + ([] if args.no_figure else ["figure3.png"])
    )
    print(f"cosim: wrote {', '.join(str(args.out / w) for w in written)}", file=sys.stderr)
    return 0


PLANT_AXES = ("x", "y", "z", "phi", "theta", "psi")


def read_run(path: Path) -> Result:
    """A result CSV of any master: this package's (names, units, rows), or a plain CSV with one
    header line (FMPy, OMSimulator, fmusim: 'time' first; 'a.b.x' columns matched by their
    last part when that is unambiguous)."""
    if not path.is_file():
        raise CosimError(f"{path} not found")
    try:
        r = Result.read_csv(path)
    except (CosimError, ValueError):
        import numpy as np

        with open(path) as f:
            names = [n.strip().strip('"') for n in f.readline().split(",")]
        try:
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        except ValueError as e:
            raise CosimError(f"{path}: not a CSV of numbers after one header line: {e}") from None
        if not names or names[0].lower() != "time":
            raise CosimError(f"{path}: the first column must be 'time', got {names[0]!r}") from None
        r = Result(["time", *names[1:]], ["s"] + ["1"] * (len(names) - 1), data)
    missing = [a for a in PLANT_AXES if a not in r]
    if missing:
        tails: dict[str, list[int]] = {}
        for i, n in enumerate(r.names):
            tails.setdefault(n.rsplit(".", 1)[-1], []).append(i)
        names = list(r.names)
        for a in missing:
            if len(tails.get(a, [])) == 1:
                names[tails[a][0]] = a
        r = Result(names, r.units, r.data, r.info)
        still = [a for a in PLANT_AXES if a not in r]
        if still:
            raise CosimError(f"{path}: no column for the plant's {', '.join(still)} (columns: {', '.join(r.names)})")
    return r


def cmd_report(args) -> int:
    settings = scenario.parse_set(args.sets)
    unknown = [t for t in settings.values if t != "reference"]
    if unknown:
        raise ConfigError(f"report: --set takes only reference.NAME=VALUE, got {unknown[0]}.…")
    results = {}
    if args.runs:
        if args.controllers is not None:
            raise ConfigError("report: give either RUN files or --controllers, not both")
        for item in args.runs:
            label, eq, file = item.rpartition("=")
            path = Path(file)
            results[label if eq else path.stem] = read_run(path)
    else:
        for c in args.controllers or list(scenario.CONTROLLERS):
            p = args.out / f"{c}.csv"
            if not p.is_file():
                raise CosimError(
                    f"{p} not found: write it with 'aerialfmu-scenario run --controllers {c} --out {args.out}', "
                    f"or give any master's CSV as a RUN: 'aerialfmu-scenario report --out {args.out} {c}=FILE.csv'"
                )
            results[c] = read_run(p)
    print(_write_reports(results, args.out, args.paper, not args.no_figure, settings.reference))
    return 0


def cmd_reference(args) -> int:
    step = args.step or scenario.STEP
    every = round(scenario.REFERENCE_EVERY / step)
    if every < 1 or abs(every * step - scenario.REFERENCE_EVERY) > 1e-12:
        raise ConfigError(f"the reference grid ({scenario.REFERENCE_EVERY} s) must be a multiple of the step ({step})")
    record = [f"plant.{n}" for n in scenario.PLANT_OUTPUTS] + [
        f"controller.{n}" for n in scenario.CONTROLLER_COMMANDS + scenario.CONTROLLER_REFERENCE
    ]
    results = _simulate(args, every, record)
    for c, r in results.items():
        r.write_csv(args.out / f"{c}.csv")
        print(f"cosim: wrote {args.out / f'{c}.csv'} ({len(r.time)} rows)", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    commands = {"run": cmd_run, "report": cmd_report, "reference": cmd_reference}
    return run_command("cosim", lambda: commands[args.command](args), "\ncosim: interrupted")
