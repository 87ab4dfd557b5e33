"""Tracking-error metrics of one closed-loop run (the quantities of the paper's Table 3).

Errors, per axis, from the plant's recorded outputs and the scenario's reference
(cosim.reference: the same for every controller, whatever reference it generates itself):

    e_x = x - x_r,  e_y = y - y_r,  e_z = z - z_r       (x_r, y_r, z_r, psi_r: the scenario's)
    e_phi = phi - 0,  e_theta = theta - 0                (deviation from the hover attitude:
                                                          Table 3 reports attitude deviation)
    e_psi = wrap(psi - psi_r)                            (wrapped to (-pi, pi])

For each window [t_a, T] (default [0, T] and [10 s, T]) and axis:

    max   the signed error of largest magnitude (the sample e_k with max |e_k|)
    rms   sqrt(mean_k e_k^2) over the samples in the window (uniform sampling)
    l2    sqrt(integral e^2 dt) over the window, trapezoid rule on the samples

Units: m for x, y, z; rad for phi, theta, psi.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from aerialfmu.errors import ConfigError

from . import controllers
from .reference import PAPER, Reference

AXES = ("x", "y", "z", "phi", "theta", "psi")
UNITS = {"x": "m", "y": "m", "z": "m", "phi": "rad", "theta": "rad", "psi": "rad"}
REFERENCE_OF = {"x": "x_r", "y": "y_r", "z": "z_r", "phi": None, "theta": None, "psi": "psi_r"}
#: What `summarize` gives per axis and window (and the order of the batch results' columns).
KINDS = ("max", "rms", "l2", "t_max")
#: The second default window starts here (the arm moves from 10 s: cosim.scenario).
LATE_WINDOW_START = 10.0


def window_label(t_start: float, t_end: float) -> str:
    return f"{_fmt_time(t_start)}-{_fmt_time(t_end)}"


def _fmt_time(t: float) -> str:
    return f"{t:g}"


def default_windows(t_start: float, t_end: float) -> list[tuple[float, float]]:
    """[t_start, T] and, for runs beyond LATE_WINDOW_START, [LATE_WINDOW_START, T]."""
    late = [(LATE_WINDOW_START, t_end)] if t_end > LATE_WINDOW_START else []
    return [(t_start, t_end), *late]


def column(axis: str, kind: str, window: str) -> str:
    """A metric's flat column name in the results files: '<axis>.<kind>@<window>' (x.rms@10-40)."""
    return f"{axis}.{kind}@{window}"


def columns(windows: Sequence[str], kinds: Sequence[str] = KINDS) -> list[str]:
    """The flat column names of `kinds`, window by window, axis by axis (AXES), kind by kind."""
    return [column(axis, kind, w) for w in windows for axis in AXES for kind in kinds]


def errors(result, reference: Reference = PAPER) -> dict[str, np.ndarray]:
    """{axis: e(t)} from a Result (or anything indexable by column name: time, x, y, z, phi,
    theta, psi), against `reference` (default the paper's scenario)."""
    refs = reference.columns(result)
    out = {}
    for axis in AXES:
        ref = REFERENCE_OF[axis]
        e = np.asarray(result[axis], dtype=float)
        if ref is not None:
            e = e - refs[ref]
        if axis == "psi":
            e = (e + math.pi) % (2 * math.pi) - math.pi
            e = np.where(e == -math.pi, math.pi, e)
        out[axis] = e
    return out


def summarize(t: np.ndarray, e: np.ndarray) -> dict[str, float]:
    """max (signed), rms and l2 of samples `e` at times `t`."""
    if len(e) == 0:
        raise ConfigError("empty metric window")
    k = int(np.argmax(np.abs(e)))
    l2 = math.sqrt(float(np.trapezoid(e * e, t))) if len(e) > 1 else 0.0
    return {"max": float(e[k]), "rms": float(math.sqrt(np.mean(e * e))), "l2": l2, "t_max": float(t[k])}


def compute(
    result, windows: Sequence[tuple[float, float]] | None = None, reference: Reference = PAPER
) -> dict[str, dict[str, dict[str, float]]]:
    """{window label: {axis: {max, rms, l2, t_max}}} for one run, against `reference`.

    Default windows: default_windows(t_0, T), T the last recorded time."""
    t = np.asarray(result["time"], dtype=float)
    T = float(t[-1])
    if windows is None:
        windows = default_windows(float(t[0]), T)
    errs = errors(result, reference)
    out: dict[str, dict[str, dict[str, float]]] = {}
    for a, b in windows:
        sel = (t >= a - 1e-12) & (t <= b + 1e-12)
        out[window_label(a, b)] = {axis: summarize(t[sel], errs[axis][sel]) for axis in AXES}
    return out


def compute_all(results: Mapping[str, object], windows=None, reference: Reference = PAPER) -> dict[str, dict]:
    """{controller: compute(result)} for several runs."""
    return {name: compute(r, windows, reference) for name, r in results.items()}


def ordering(
    metrics: Mapping[str, dict],
    window: str,
    kind: str = "rms",
    order: Sequence[str] = controllers.NAMES,
) -> dict[str, bool]:
    """{axis: True when |metric| strictly increases along `order`} (default the paper's claim
    FOFTSMC < FTSMC < PID)."""
    out = {}
    for axis in AXES:
        vals = [abs(metrics[c][window][axis][kind]) for c in order]
        out[axis] = all(vals[i] < vals[i + 1] for i in range(len(vals) - 1))
    return out
