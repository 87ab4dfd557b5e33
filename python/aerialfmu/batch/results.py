"""The results file: one CSV row per case, appended and flushed as each case completes.

Columns: case_id, index, controller, status (ok | error), error, warm_start, wall_time_s, worker, pid, then
the swept parameters (their full names, e.g. plant.arm_q1_amplitude), then the metrics
'<axis>.<kind>@<window>' (axis x y z phi theta psi; kind max rms l2 t_max; window '0-T' and
'10-T', see cosim.metrics). Floats are written with repr (shortest round-trip form), so a value
read back is bit-identical to the computed one. An error row leaves the metrics empty. The file
holds one row per case: ``--retry-errors`` first rewrites it without the error rows it retries.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Any

from aerialfmu.cosim import metrics
from aerialfmu.errors import ConfigError

BASE = ["case_id", "index", "controller", "status", "error", "warm_start", "wall_time_s", "worker", "pid"]


def default_metric(stop_time: float) -> str:
    """The summary's metric: y RMS over the last default window ([10 s, T]: the arm moves from
    10 s; [0, T] for runs that end by 10 s)."""
    return metrics.column("y", "rms", metrics.window_label(*metrics.default_windows(0.0, stop_time)[-1]))


def columns(parameter_names: list[str], stop_time: float) -> list[str]:
    """The results file's columns: BASE, the swept parameters, every metric of the default windows."""
    windows = [metrics.window_label(a, b) for a, b in metrics.default_windows(0.0, stop_time)]
    return BASE + list(parameter_names) + metrics.columns(windows)


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def read(path: str | os.PathLike) -> tuple[list[str] | None, list[dict]]:
    """(header, rows) of an existing results file; rows of a torn last line are dropped."""
    path = Path(path)
    if not path.is_file() or path.stat().st_size == 0:
        return None, []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        rows = []
        for rec in reader:
            if header is not None and len(rec) == len(header):
                rows.append(dict(zip(header, rec)))
    return header, rows


def drop_rows(path: str | os.PathLike, case_ids: set[str]) -> int:
    """Rewrites `path` without the rows of `case_ids` (atomically: a temporary file, then
    rename); returns the number of rows dropped."""
    path = Path(path)
    header, rows = read(path)
    kept = [r for r in rows if r["case_id"] not in case_ids]
    if header is None or len(kept) == len(rows):
        return 0
    write_table(path, header, kept)
    return len(rows) - len(kept)


def write_table(path: str | os.PathLike, cols: list[str], rows: list[dict]) -> None:
    """Writes `path` with the header `cols` and one line per row (values formatted as the
    Writer does; a missing one empty), atomically: a temporary file, fsync, then rename."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(cols)
        w.writerows([_fmt(r.get(c)) for c in cols] for r in rows)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)


class Writer:
    """Appends rows to `path`, writing the header with the first row when the file is new (a run
    that writes no row, e.g. a refused cluster connection, leaves no file); checks that an
    existing file has the same columns (else ConfigError: another sweep or an older layout,
    which cannot be resumed)."""

    def __init__(self, path: str | os.PathLike, cols: list[str]):
        self.path = Path(path)
        self.cols = cols
        self.path.parent.mkdir(parents=True, exist_ok=True)
        header, _ = read(self.path)
        if header is not None and header != cols:
            missing = [c for c in cols if c not in header]
            extra = [c for c in header if c not in cols]
            differ = (
                "; ".join(
                    part
                    for part in (
                        f"missing {', '.join(missing[:4])}{' ...' if len(missing) > 4 else ''}" if missing else "",
                        f"not expected {', '.join(extra[:4])}{' ...' if len(extra) > 4 else ''}" if extra else "",
                    )
                    if part
                )
                or "the same columns in another order"
            )
            raise ConfigError(
                f"{self.path} holds results with other columns ({differ}): another sweep, or an older "
                "aerialfmu-batch layout, which cannot be resumed; choose another --out, or delete the file "
                "to run every case again"
            )
        if self.path.is_file() and self.path.stat().st_size:
            # A torn last line (the process died mid-write): cut it before appending.
            with open(self.path, "rb+") as f:
                data = f.read()
                if not data.endswith(b"\n"):
                    f.truncate(data.rfind(b"\n") + 1)
        self.f: Any = None
        self.w: Any = None

    def _open(self) -> None:
        new = not self.path.is_file() or self.path.stat().st_size == 0
        self.f = open(self.path, "a", newline="")  # noqa: SIM115 - open until close(), one row per write
        self.w = csv.writer(self.f, lineterminator="\n")
        if new:
            self.w.writerow(self.cols)

    def write(self, row: dict) -> None:
        if self.f is None:
            self._open()
        self.w.writerow([_fmt(row.get(c)) for c in self.cols])
        self.f.flush()
        os.fsync(self.f.fileno())

    def close(self) -> None:
        if self.f is not None:
            self.f.close()


def distinct_errors(rows: list[dict], n: int = 3) -> list[tuple[str, int]]:
    """The first `n` distinct error messages (first line, in case order) and how many cases had each."""
    counts: dict[str, int] = {}
    for r in sorted(rows, key=lambda r: int(r["index"])):
        if r["status"] != "ok":
            text = (r["error"] or "(no message)").splitlines()[0][:240]
            counts[text] = counts.get(text, 0) + 1
    return list(counts.items())[:n]


def summary_table(rows: list[dict], metric: str, parameters: list[str], unit: str = "") -> str:
    """The end-of-run summary: cases ok and failed, the best and the worst case for `metric`
    (smallest and largest |value|: the metrics are tracking errors), the first distinct errors."""
    ok = [r for r in rows if r["status"] == "ok" and r.get(metric) not in (None, "")]
    lines = [f"batch: summary: {len(rows)} cases: {len(ok)} ok, {len(rows) - len(ok)} failed"]
    if ok:
        ranked = sorted(ok, key=lambda r: abs(float(r[metric])))
        width = max(len(metric) + len(unit) + 3, 10)
        for label, r in (("best", ranked[0]), ("worst", ranked[-1])):
            values = ", ".join(f"{p} = {r[p]}" for p in parameters)
            lines.append(
                f"  {label:<5} {metric + (f' [{unit}]' if unit else ''):<{width}} = "
                f"{float(r[metric]):<12.4g} case {r['case_id']} ({r.get('controller', '')}; {values})"
            )
    errors = distinct_errors(rows)
    if errors:
        lines.append(f"  first errors ({len(errors)} distinct shown):")
        lines += [f"    [{count} case{'s' if count > 1 else ''}] {text}" for text, count in errors]
    return "\n".join(lines)
