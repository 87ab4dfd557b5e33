"""Compares a result CSV from any tool with a reference CSV, to a tolerance.

    aerialfmu-compare RESULT.csv REFERENCE.csv [--signals x,z,theta] [--dy 0.01] [--dx 20]
                      [--rms-band 0.3] [--max-band 0.5] [--no-metrics] [--json report.json]
    python -m aerialfmu.compare ...                      (the same, without installing)

Signals: the FMI Cross-Check's tube method, as FMPy implements it (`fmpy.util.validate_signal`):
the reference is resampled on `--num` uniform points over its time span (default: as many as
it has samples, so that the tube's grid is a uniformly sampled reference's own; FMPy's default
is 1000), the tube is the running minimum/maximum over `--dx` of those points, widened by
`--dy` times the reference's range (by `--dy` times |value| for a constant signal, by 0.5 for
a signal that is 0 throughout). The result is taken at the reference's times (linear
interpolation, exact where it has those times: a 1 ms run against a 50 ms reference), or every
result sample with `--all-samples` (the cross-check's way; chattering signals sampled finer
than the reference then leave its tube). A signal passes when at most `--allowed-outliers`
(a fraction, default 0) of those samples fall outside the tube; FMPy's own cross-check
accepts up to 10 % (`fmpy.util.validate_result`, the `passed` threshold of
`python -m fmpy.cross_check`) with dx = 20, dy = 0.1. For each signal the report gives the
outliers, the largest distance outside the tube (in the signal's unit), and `dy needed`: the
smallest dy with which the signal would have no outlier at the same dx (from FMPy's tube at
dy = 0). A result identical to the reference needs dy ~ 1e-16 (round-off of the resampling).

Metrics (the closed loop: both files have x..psi and the tracked references x_r, y_r, z_r,
psi_r): the quantities of the paper's Table 3, as aerialfmu.cosim.metrics computes them
(signed max and RMS of the errors of x, y, z, phi, theta, psi over [t0, T] and [10 s, T]),
of the result at the reference's times and of the reference. Each must agree within a relative band:
|m - m_ref| <= band * |m_ref| + `--metric-atol` (per unit: m or rad); the slack may be given per
axis, `--metric-atol x=2e-6,z=5e-4,...` (an axis not named gets 0).

CSVs: line 1 the column names (quotes allowed), first column time; an optional line 2 of
units (ours); then numbers. Columns named `component.name` (SSP tools, container FMUs) are
matched by `name` with `--strip-prefix` (a name that two components share keeps its prefix).

Exit codes: 0 every check passed; 1 a check failed; 2 bad request (file missing or not a CSV,
a signal missing from either file, bad option values).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from aerialfmu.cosim import metrics as table3

#: The cross-check's tube parameters (fmpy.util.validate_signal's defaults).
FMPY_NUM = 1000
DEFAULT_DX = 20
DEFAULT_DY = 0.1
#: Relative bands of the Table 3 metrics (see the README's tolerance table for what passes).
DEFAULT_RMS_BAND = 0.5
DEFAULT_MAX_BAND = 1.0
DEFAULT_METRIC_ATOL = 1e-5
METRIC_KINDS = ("max", "rms")
#: How far (relative) the result's first/last time may miss the reference's.
TIME_SLACK = 1e-9


class BadRequest(Exception):
    """A file, column or option that makes the comparison impossible: exit code 2."""


@dataclass
class Table:
    """One CSV: column names, units (None when the file has no units line), data[:, j]."""

    path: Path
    names: list[str]
    units: list[str] | None
    data: np.ndarray

    def column(self, name: str) -> np.ndarray:
        return self.data[:, self.names.index(name)]

    @property
    def time(self) -> np.ndarray:
        return self.data[:, 0]


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def read_table(path: str | Path, strip_prefix: bool = False) -> Table:
    """Reads a CSV with or without a units line (line 2 is units when it is not all numbers)."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as e:
        raise BadRequest(f"cannot read {path}: {e.strerror or e}") from None
    if len(lines) < 2:
        raise BadRequest(f"{path}: expected a names line and at least one row of numbers")
    names = [n.strip().strip('"') for n in lines[0].split(",")]
    second = [f.strip().strip('"') for f in lines[1].split(",")]
    units = None if all(_is_number(f) for f in second) else second
    if units is not None and len(units) != len(names):
        raise BadRequest(f"{path}: line 2 has {len(units)} fields for {len(names)} names")
    if strip_prefix:  # names that would collide keep their prefix
        short = [n.partition(".")[2] or n for n in names]
        names = [names[0]] + [s if short.count(s) == 1 else n for n, s in zip(names[1:], short[1:])]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise BadRequest(f"{path}: duplicate column names {', '.join(duplicates)}")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1 if units is None else 2, ndmin=2)
    except ValueError as e:
        raise BadRequest(f"{path}: not a CSV of numbers: {e}") from None
    if data.shape[1] != len(names) or len(data) < 2:
        raise BadRequest(f"{path}: {data.shape[1]} columns for {len(names)} names, {len(data)} rows (need >= 2)")
    if np.any(np.diff(data[:, 0]) < 0):
        raise BadRequest(f"{path}: the first column ({names[0]}) must not decrease")
    return Table(path, names, units, data)


# ---- signals: the Cross-Check tube ----------------------------------------------------------


@dataclass
class SignalReport:
    name: str
    passed: bool
    samples: int  # result samples inside the reference's time span
    outliers: int
    worst_excess: float  # largest distance outside the tube (signal unit); 0 when inside
    worst_time: float  # where (s)
    dy_needed: float  # smallest dy without outliers at this dx (inf: a 0 signal off by > 0.5)


def _excess(t, y, t_band, y_min, y_max) -> np.ndarray:
    """Distance of each sample outside the tube (<= 0 inside), NaN outside the tube's span."""
    lo = np.interp(t, t_band, y_min)
    hi = np.interp(t, t_band, y_max)
    e = np.maximum(lo - y, y - hi)
    return np.where((t > t_band[0]) & (t < t_band[-1]), e, np.nan)


def check_signal(name, t, y, t_ref, y_ref, num, dx, dy, allowed_outliers) -> SignalReport:
    from fmpy.util import validate_signal

    # validate_signal nudges duplicate reference times in place: give it copies.
    t_band, y_min, y_max, outliers = validate_signal(t, y, t_ref.copy(), y_ref.copy(), num=num, dx=dx, dy=dy)
    inside = (t > t_band[0]) & (t < t_band[-1])
    excess = _excess(t, y, t_band, y_min, y_max)
    k = int(np.nanargmax(excess)) if inside.any() else 0
    # dy needed: the excess over FMPy's tube at dy = 0 (width w = dy * scale), per unit scale.
    t0, lo0, hi0, _ = validate_signal(t, y, t_ref.copy(), y_ref.copy(), num=num, dx=dx, dy=0.0)
    excess0 = float(np.nanmax(_excess(t, y, t0, lo0, hi0))) if inside.any() else 0.0
    span = float(np.ptp(np.interp(t0, t_ref, y_ref)))
    scale = span if span > 0 else abs(float(y_ref[0]))
    dy_needed = 0.0 if excess0 <= 0 else (excess0 / scale if scale > 0 else math.inf)
    n_out = int(np.sum(outliers))
    n = int(np.sum(inside))
    return SignalReport(
        name, n_out <= allowed_outliers * n, n, n_out, max(float(excess[k]), 0.0) if n else 0.0, float(t[k]), dy_needed
    )


def at_reference_times(result: Table, reference: Table) -> Table:
    """The result linearly interpolated at the reference's times (exact where it has them)."""
    t = reference.time
    data = np.column_stack([t] + [np.interp(t, result.time, result.data[:, j]) for j in range(1, len(result.names))])
    return Table(result.path, result.names, result.units, data)


# ---- metrics: Table 3 -----------------------------------------------------------------------


@dataclass
class MetricReport:
    window: str
    axis: str
    kind: str
    result: float
    reference: float
    band: float
    passed: bool


METRIC_COLUMNS = list(table3.AXES) + [r for r in table3.REFERENCE_OF.values() if r]


def has_metric_columns(table: Table) -> bool:
    return all(c in table.names for c in METRIC_COLUMNS)


def check_metrics(
    result: Table, reference: Table, bands: dict[str, float], atol: float | dict[str, float]
) -> list[MetricReport]:
    """Table 3 metrics of the result, sampled at the reference's times, against the reference's;
    `atol`: one slack for every axis, or {axis: slack} (0 for an axis not given)."""
    slack = atol if isinstance(atol, dict) else dict.fromkeys(table3.AXES, atol)

    def columns(table: Table) -> dict[str, np.ndarray]:
        return {"time": table.time, **{c: table.column(c) for c in METRIC_COLUMNS}}

    ours = table3.compute(columns(at_reference_times(result, reference)))
    theirs = table3.compute(columns(reference))
    out = []
    for window, axes in theirs.items():
        for axis, values in axes.items():
            for kind in METRIC_KINDS:
                a, b = ours[window][axis][kind], values[kind]
                ok = abs(a - b) <= bands[kind] * abs(b) + slack.get(axis, 0.0)
                out.append(MetricReport(window, axis, kind, a, b, bands[kind], ok))
    return out


# ---- the command ----------------------------------------------------------------------------


@dataclass
class Comparison:
    signals: list[SignalReport]
    metrics: list[MetricReport]

    @property
    def passed(self) -> bool:
        return all(s.passed for s in self.signals) and all(m.passed for m in self.metrics)


def compare(
    result: Table,
    reference: Table,
    signals: list[str] | None = None,
    num: int | None = None,
    dx: int = DEFAULT_DX,
    dy: float = DEFAULT_DY,
    allowed_outliers: float = 0.0,
    metrics: bool | None = None,
    rms_band: float = DEFAULT_RMS_BAND,
    max_band: float = DEFAULT_MAX_BAND,
    metric_atol: float | dict[str, float] = DEFAULT_METRIC_ATOL,
    resample: bool = True,
) -> Comparison:
    """Every reference signal (or `signals`) through the tube, sampled at the reference's times
    when `resample`; the metrics when `metrics` is True, or None and both tables have the
    metric columns."""
    names = signals if signals else reference.names[1:]
    for where, table in (("reference", reference), ("result", result)):
        missing = [n for n in names if n not in table.names[1:]]
        if missing:
            raise BadRequest(f"{table.path}: no column {', '.join(repr(m) for m in missing)} in the {where}")
    slack = TIME_SLACK * max(1.0, abs(reference.time[-1]))  # accumulated time (t += h) may fall short
    if result.time[-1] < reference.time[-1] - slack or result.time[0] > reference.time[0] + slack:
        # The tube ignores samples outside the reference's span; a result that stops early
        # must not pass by having fewer samples.
        return Comparison([SignalReport(n, False, 0, 0, math.inf, float(result.time[-1]), math.inf) for n in names], [])
    num = num or len(reference.time)
    if resample:
        result = at_reference_times(result, reference)
    reports = [
        check_signal(
            n, result.time, result.column(n), reference.time, reference.column(n), num, dx, dy, allowed_outliers
        )
        for n in names
    ]
    if metrics is None:
        metrics = has_metric_columns(result) and has_metric_columns(reference)
    elif metrics and not (has_metric_columns(result) and has_metric_columns(reference)):
        raise BadRequest(f"--metrics needs the columns {', '.join(METRIC_COLUMNS)} in both files")
    bands = {"max": max_band, "rms": rms_band}
    return Comparison(reports, check_metrics(result, reference, bands, metric_atol) if metrics else [])


def _print_report(c: Comparison, result: Table, reference: Table, dx: int, dy: float, out=sys.stdout) -> None:
    print(f"result {result.path} vs reference {reference.path}: tube dx = {dx} samples, dy = {dy:g}", file=out)
    print(f"{'signal':<12} {'':4} {'outliers':>14} {'worst excess':>13} {'at t (s)':>9} {'dy needed':>10}", file=out)
    for s in c.signals:
        print(
            f"{s.name:<12} {'ok' if s.passed else 'FAIL':4} {s.outliers:>6} / {s.samples:<6}"
            f" {s.worst_excess:>13.3g} {s.worst_time:>9.4g} {s.dy_needed:>10.3g}",
            file=out,
        )
    failed = [s for s in c.signals if not s.passed]
    if failed:
        w = max(failed, key=lambda s: s.dy_needed)
        print(
            f"worst signal: {w.name}, {w.outliers} samples outside the tube, up to {w.worst_excess:.3g} at "
            f"t = {w.worst_time:g} s (passes from dy = {w.dy_needed:.3g})",
            file=out,
        )
    if c.metrics:
        print("Table 3 metrics (|result - reference| <= band |reference| + metric-atol):", file=out)
        for m in c.metrics:
            rel = abs(m.result - m.reference) / abs(m.reference) if m.reference else math.inf
            print(
                f"  {m.window:<6} {m.axis:<6} {m.kind:<4} {'ok' if m.passed else 'FAIL':4} result {m.result:>11.4g}"
                f"  reference {m.reference:>11.4g}  rel. diff {rel:>8.3g} (band {m.band:g})",
                file=out,
            )
    n_bad = len(failed) + sum(not m.passed for m in c.metrics)
    print("PASS" if c.passed else f"FAIL: {n_bad} checks failed", file=out)


def _fraction(text: str) -> float:
    v = float(text)
    if not 0 <= v < math.inf:
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {text!r}")
    return v


def _atol(text: str) -> float | dict[str, float]:
    """A number >= 0, or AXIS=NUMBER,... (the axes of Table 3)."""
    if "=" not in text:
        return _fraction(text)
    out = {}
    for item in text.split(","):
        axis, _, value = item.partition("=")
        if axis.strip() not in table3.AXES:
            raise argparse.ArgumentTypeError(f"unknown axis {axis.strip()!r} (axes: {', '.join(table3.AXES)})")
        out[axis.strip()] = _fraction(value)
    return out


def _positive_int(text: str) -> int:
    v = int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return v


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="aerialfmu-compare",
        description=__doc__.split("\n\n")[0],
        epilog="Exit codes: 0 pass, 1 fail, 2 bad request.",
    )
    p.add_argument("result", type=Path, help="result CSV (any tool)")
    p.add_argument("reference", type=Path, help="reference CSV, e.g. tests/reference/Foftsmc.csv")
    p.add_argument("--signals", help="comma-separated signals (default: every reference column)")
    p.add_argument(
        "--num",
        type=_positive_int,
        default=None,
        help=f"tube samples (default: the reference's sample count; FMPy's: {FMPY_NUM})",
    )
    p.add_argument("--dx", type=_positive_int, default=DEFAULT_DX, help="tube width in samples (default %(default)s)")
    p.add_argument(
        "--dy", type=_fraction, default=DEFAULT_DY, help="tube height, fraction of the range (default %(default)s)"
    )
    p.add_argument(
        "--allowed-outliers",
        type=_fraction,
        default=0.0,
        help="fraction of samples allowed outside the tube (default 0; FMPy's cross-check: 0.1)",
    )
    p.add_argument(
        "--all-samples",
        dest="resample",
        action="store_false",
        help="test every result sample against the tube (default: the result at the reference's times)",
    )
    p.add_argument("--strip-prefix", action="store_true", help="match result columns 'component.name' by 'name'")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--metrics", dest="metrics", action="store_true", default=None, help="require the Table 3 metrics")
    g.add_argument("--no-metrics", dest="metrics", action="store_false", help="skip the Table 3 metrics")
    p.add_argument(
        "--rms-band", type=_fraction, default=DEFAULT_RMS_BAND, help="relative band of RMS (default %(default)s)"
    )
    p.add_argument(
        "--max-band", type=_fraction, default=DEFAULT_MAX_BAND, help="relative band of max (default %(default)s)"
    )
    p.add_argument(
        "--metric-atol",
        type=_atol,
        default=DEFAULT_METRIC_ATOL,
        help="absolute slack of the metrics, m or rad, or per axis: x=2e-6,phi=1e-4,... (default %(default)s)",
    )
    p.add_argument("--json", type=Path, help="also write the report as JSON")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        result = read_table(args.result, strip_prefix=args.strip_prefix)
        reference = read_table(args.reference)
        signals = [s.strip() for s in args.signals.split(",") if s.strip()] if args.signals else None
        c = compare(
            result,
            reference,
            signals,
            args.num,
            args.dx,
            args.dy,
            args.allowed_outliers,
            args.metrics,
            args.rms_band,
            args.max_band,
            args.metric_atol,
            args.resample,
        )
    except BadRequest as e:
        print(f"aerialfmu-compare: {e}", file=sys.stderr)
        return 2
    _print_report(c, result, reference, args.dx, args.dy)
    if args.json:
        args.json.write_text(
            json.dumps(
                {
                    "passed": c.passed,
                    "signals": [asdict(s) for s in c.signals],
                    "metrics": [asdict(m) for m in c.metrics],
                },
                indent=1,
            )
        )
    return 0 if c.passed else 1


if __name__ == "__main__":
    sys.exit(main())
