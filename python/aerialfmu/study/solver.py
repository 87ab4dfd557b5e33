"""The ME plant's Table 3 figures against the study's numerical family (issue 21, item 4).

A figure is one metric of one controller over the study's window [10, 40] s: the RMS or the
largest absolute error per axis (run.REPORTED_KINDS x metrics.AXES). The reference for each:

* the numerical family's 5-95 % range (200 cases per controller, initial state shifted by
  U(-1e-9, 1e-9): how far last-bit differences move the figure), or
* where that range is narrower than RELATIVE_FLOOR relative to the nominal (CS) figure (PID's
  figures do not move), the nominal figure within RELATIVE_FLOOR relative.

The ranges come from a study's results.csv (`numerical_ranges`); the committed
NUMERICAL_RANGES file holds those of the default study (seed 1, 200 cases, native engine:
the bits of docs/study/README.md), written by ``scripts/me_table3.py --write-ranges``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aerialfmu.cosim import metrics

from .report import FINISHED

#: Where the numerical family's range is narrower than this (relative to the nominal figure),
#: the ME figure must equal the nominal one to this relative accuracy instead.
RELATIVE_FLOOR = 1e-6
KINDS = ("rms", "max")
NUMERICAL_RANGES = Path(__file__).with_name("numerical_ranges.json")


def numerical_ranges(rows: list[dict], window: str) -> dict[str, dict[str, dict[str, float]]]:
    """{controller: {"<axis>.<kind>": {"nominal", "q05", "q95", "min", "max", "n"}}} of absolute
    values from a study's rows (the nominal family and the numerical family)."""
    out: dict[str, dict[str, dict[str, float]]] = {}
    for c in sorted({r["controller"] for r in rows}):
        nominal = next(
            (r for r in rows if r["family"] == "nominal" and r["controller"] == c and r["status"] in FINISHED), None
        )
        numerical = [r for r in rows if r["family"] == "numerical" and r["controller"] == c and r["status"] in FINISHED]
        if nominal is None or not numerical:
            continue
        out[c] = {}
        for axis in metrics.AXES:
            for kind in KINDS:
                col = metrics.column(axis, kind, window)
                v = np.array([abs(float(r[col])) for r in numerical])
                q05, q95 = np.quantile(v, [0.05, 0.95])
                out[c][f"{axis}.{kind}"] = {
                    "nominal": abs(float(nominal[col])),
                    "q05": float(q05),
                    "q95": float(q95),
                    "min": float(v.min()),
                    "max": float(v.max()),
                    "n": int(len(v)),
                }
    return out


def load_ranges(path: Path = NUMERICAL_RANGES) -> dict:
    return json.loads(Path(path).read_text())


@dataclass(frozen=True)
class Figure:
    controller: str
    metric: str  # "<axis>.<kind>"
    value: float  # |figure| of the run checked
    nominal: float
    low: float  # the accepted interval of |figure|
    high: float
    criterion: str  # "numerical 5-95 %" or "1e-06 relative"

    @property
    def ok(self) -> bool:
        return self.low <= self.value <= self.high


def accepted_interval(ref: dict[str, float]) -> tuple[float, float, str]:
    """The interval of |figure| that passes (module doc)."""
    floor = RELATIVE_FLOOR * ref["nominal"]
    if ref["q95"] - ref["q05"] < floor:
        return ref["nominal"] - floor, ref["nominal"] + floor, f"{RELATIVE_FLOOR:g} relative"
    return ref["q05"], ref["q95"], "numerical 5-95 %"


def figures_of(columns, window: tuple[float, float] = (10.0, 40.0)) -> dict[str, float]:
    """{"<axis>.<kind>": |value|} of one run's recorded columns over `window`."""
    m = metrics.compute(columns, [window])[metrics.window_label(*window)]
    return {f"{axis}.{kind}": abs(float(m[axis][kind])) for axis in metrics.AXES for kind in KINDS}


def check(controller: str, figures: dict[str, float], ranges: dict) -> list[Figure]:
    """Each figure of `controller` against its accepted interval."""
    out = []
    for metric, value in figures.items():
        ref = ranges[controller][metric]
        low, high, criterion = accepted_interval(ref)
        out.append(Figure(controller, metric, value, ref["nominal"], low, high, criterion))
    return out


@dataclass(frozen=True)
class FamilyFigure:
    """One figure over a family of ME runs (the numerical family's perturbations, one run each)."""

    controller: str
    metric: str
    median: float  # of |figure| over the runs
    low: float  # the numerical family's 5-95 % range (or the 1e-6 relative interval)
    high: float
    criterion: str
    outside: int  # runs whose single figure is outside [low, high]
    runs: int

    @property
    def ok(self) -> bool:
        return self.low <= self.median <= self.high


def check_family(controller: str, runs: list[dict[str, float]], ranges: dict) -> list[FamilyFigure]:
    """A family of ME runs against the CS numerical family, figure by figure: the ME runs'
    median must lie inside the accepted interval. A single run of a sliding-mode controller is
    one more draw of a figure that last-bit differences move by 10-50 %, so 10 % of single
    draws fall outside a 5-95 % range by construction; the median of n draws from the same
    distribution leaves it with probability P(Binomial(n, 0.05) >= n / 2) per side (3.5e-7 for
    n = 16), while a systematic shift (a wrong derivative, a missed event) moves it out."""
    out = []
    for metric in runs[0]:
        values = np.array([r[metric] for r in runs])
        low, high, criterion = accepted_interval(ranges[controller][metric])
        outside = int(np.count_nonzero((values < low) | (values > high)))
        median = float(np.median(values))
        out.append(FamilyFigure(controller, metric, median, low, high, criterion, outside, len(values)))
    return out


def dop853_family(
    dist: Path, controller: str, n: int, seed: int = 1, me_tolerance: float | None = None
) -> list[dict[str, float]]:
    """The figures of `n` Rust-master runs (DOP853, ME plant) of `controller`, run i perturbed as
    case i of the numerical family (seed 1: the default study's), for `check_family`."""
    import aerialfmu_native

    from . import families
    from .run import RECORD

    engine = aerialfmu_native.Engine()
    runs = []
    for i in range(n):
        plant = families.numerical_draw(families.case_rng(seed, "numerical", i))
        columns = engine.run_case(
            str(Path(dist) / "AerialManipulator.fmu"),
            str(Path(dist) / f"{controller}.fmu"),
            {f"plant.{k}": v for k, v in plant.items()},
            record=RECORD,
            plant_interface="me",
            me_tolerance=me_tolerance,
        )
        runs.append(figures_of(columns))
    return runs
