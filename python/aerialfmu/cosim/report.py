"""Table 3 (Markdown, the paper's numbers beside ours) and Figure 3 (PNG) of the paper.

The paper's Table 3 is read from a Markdown file holding it as printed (default
``aerialfmu/cosim/paper_table3.md``, copied from the paper; ``--paper`` takes the paper itself). Its
columns are x, y (x 10^-3 m), z (m, unscaled), Phi (x 10^-3 rad), psi (x 10^-5 rad),
theta (x 10^-3 rad), each "max / root". Its z column is self-inconsistent: "root" (1.030 to
1.040) exceeds "max" (1.005 to 1.006), impossible for an RMS of the same signal, and both are
close to the 1 m altitude itself (docs/scenario.md); it is shown as printed.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from aerialfmu.errors import CosimError

from . import controllers as registry
from .metrics import AXES, REFERENCE_OF, errors, ordering
from .reference import PAPER, Reference

DEFAULT_PAPER = Path(__file__).resolve().parent / "paper_table3.md"  # the table as printed, committed

#: Paper row label -> our controller name.
PAPER_ROWS = {s.label: s.name for s in registry.SHIPPED}
AXIS_LABEL = {"x": "x", "y": "y", "z": "z", "phi": "φ", "theta": "θ", "psi": "ψ"}
SI_UNIT = {"x": "m", "y": "m", "z": "m", "phi": "rad", "theta": "rad", "psi": "rad"}
_PAPER_AXES = {
    r"$x$": "x",
    r"$y$": "y",
    r"$z$": "z",
    r"$\Phi$": "phi",
    r"$\phi$": "phi",
    r"$\theta$": "theta",
    r"$\Theta$": "theta",
    r"$\psi$": "psi",
    r"$\Psi$": "psi",
}


def paper_table3(path: str | os.PathLike = DEFAULT_PAPER) -> dict:
    """{"scale": {axis: exponent}, "rows": {controller: {axis: (max, root)}}} with the values
    as printed (multiply by 10**scale for SI units). Raises CosimError when the table is not found."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise CosimError(f"cannot read the paper: {e}") from e
    try:
        start = next(i for i, line in enumerate(lines) if "Table 3." in line)
    except StopIteration:
        raise CosimError(f"{path}: no 'Table 3.' caption") from None
    rows = [line for line in lines[start + 1 : start + 12] if line.strip().startswith("|")]
    header = [c.strip() for c in rows[0].strip().strip("|").split("|")]
    axes, scale = [], {}
    for cell in header[1:]:
        sym = next((s for s in _PAPER_AXES if cell.startswith(s)), None)
        if sym is None:
            raise CosimError(f"{path}: Table 3 column {cell!r} is not an axis")
        axis = _PAPER_AXES[sym]
        axes.append(axis)
        m = re.search(r"10\^\{?(-?\d+)\}?", cell)
        scale[axis] = int(m.group(1)) if m else 0
    table: dict[str, dict[str, tuple[float, float]]] = {}
    for line in rows[1:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        name = cells[0]
        if name not in PAPER_ROWS:
            continue
        vals = {}
        for axis, cell in zip(axes, cells[1:]):
            parts = [p.strip() for p in cell.split("/")]
            vals[axis] = (float(parts[0]), float(parts[1]))
        table[PAPER_ROWS[name]] = vals
    if set(table) != set(PAPER_ROWS.values()):
        raise CosimError(f"{path}: Table 3 rows found: {sorted(table)}")
    return {"scale": scale, "rows": table, "source": str(path)}


def _g(x: float, digits: int = 3) -> str:
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    return f"{x:.{digits}g}"


def table3_markdown(
    metrics: Mapping[str, dict],
    paper: dict | None,
    controllers: Sequence[str],
    windows: Sequence[str] | None = None,
    info: str = "",
) -> str:
    """Markdown: per axis and controller, the paper's max/root and our max, RMS, sqrt(int e^2)
    over each window, all in the paper's scale of that axis."""
    controllers = list(controllers)
    first = metrics[controllers[0]]
    windows = list(windows or first.keys())
    scale = paper["scale"] if paper else {"x": -3, "y": -3, "z": 0, "phi": -3, "psi": -5, "theta": -3}
    head = ["axis (unit)", "controller", "paper max", "paper root"]
    for w in windows:
        lo, hi = w.split("-")
        head += [f"max [{lo}, {hi}] s", f"RMS [{lo}, {hi}] s", f"√∫e² [{lo}, {hi}] s"]
    out = ["# Table 3: error analysis, the paper's values beside ours", ""]
    if info:
        out += [info, ""]
    out += [
        "Errors: e_x = x − x_r, e_y = y − y_r, e_z = z − z_r (the scenario's reference, the same for every "
        "controller), e_φ = φ, e_θ = θ (deviation from the hover attitude, as Table 3 reports attitude deviation), "
        "e_ψ = ψ − ψ_r. *max* is the signed error of largest magnitude; *RMS* = sqrt(mean e²) over the "
        "samples; *√∫e²* = sqrt(∫e² dt) (trapezoid), in unit·√s. Values in the unit of the axis "
        "column, the paper's scaling.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "|".join(["---"] * 2 + ["---:"] * (len(head) - 2)) + "|",
    ]
    for axis in AXES:
        k = scale.get(axis, 0)
        unit = SI_UNIT[axis] if k == 0 else f"10^{k} {SI_UNIT[axis]}"
        for c in controllers:
            row = [f"{AXIS_LABEL[axis]} ({unit})", registry.label(c)]
            if paper and c in paper["rows"]:
                pm, pr = paper["rows"][c][axis]
                row += [f"{pm:g}", f"{pr:g}"]
            else:
                row += ["", ""]
            for w in windows:
                m = metrics[c][w][axis]
                f = 10.0 ** (-k)
                row += [_g(m["max"] * f), _g(m["rms"] * f), _g(m["l2"] * f)]
            out.append("| " + " | ".join(row) + " |")
    out.append("")
    # The ordering claim.
    if all(c in controllers for c in registry.NAMES):
        out += [
            "## Ordering FOFTSMC < FTSMC < PID (|RMS|)",
            "",
            "| window | " + " | ".join(AXIS_LABEL[a] for a in AXES) + " |",
            "|---|" + "|".join([":---:"] * len(AXES)) + "|",
        ]
        for w in windows:
            o = ordering(metrics, w, "rms")
            out.append(f"| [{w.replace('-', ', ')}] s | " + " | ".join("yes" if o[a] else "no" for a in AXES) + " |")
        out.append("")
    # The best controller per axis and window, whoever is in the table.
    if len(controllers) > 1:
        out += [
            "## Best per axis (smallest |RMS|)",
            "",
            "| window | " + " | ".join(AXIS_LABEL[a] for a in AXES) + " |",
            "|---|" + "|".join([":---:"] * len(AXES)) + "|",
        ]
        for w in windows:
            best = [
                registry.label(min(controllers, key=lambda c: abs(metrics[c][w][a]["rms"])))  # noqa: B023
                for a in AXES
            ]
            out.append(f"| [{w.replace('-', ', ')}] s | " + " | ".join(best) + " |")
        out.append("")
    notes = [
        "## Notes",
        "",
        '- The paper\'s z column is self-inconsistent: its "root" (1.030 to 1.040) exceeds its "max" '
        "(1.005 to 1.006), impossible for an RMS of one signal; both are about the 1 m altitude itself, not "
        "an error. It is shown as printed; compare our z errors on their own.",
        '- The paper does not define its "root" (RMS over which window, or sqrt of an integral); hence both '
        "RMS and sqrt(∫e² dt), over the whole run and over the disturbance window from 10 s.",
        "- φ and θ errors are measured against 0 (the hover attitude), not against the attitude the "
        "position loop commands.",
    ]
    if paper:
        notes.append(f"- Paper values from `{Path(paper['source']).name}`, Table 3.")
    out += notes + [""]
    return "\n".join(out)


def figure3(
    results: Mapping[str, Any],
    path: str | os.PathLike,
    t_zoom: float = 10.0,
    title: str = "Figure 3: closed-loop co-simulation (FMUs through FMPy)",
    reference: Reference = PAPER,
) -> None:
    """PNG: rows 1-2 x, y, z, φ, θ, ψ vs time (each controller + the reference, black dashed;
    φ and θ against 0); rows 3-4 the error magnitudes over t >= t_zoom (the arm-motion
    window) in mm and mrad on a log scale, so that the SMCs' micrometre-level errors and the
    PID's centimetre-level ones are visible in one panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not results:
        raise CosimError("no results to plot")
    fig, axs = plt.subplots(4, 3, figsize=(15, 14), constrained_layout=True)
    names = list(results)
    colors = registry.colors(names)
    ref = results[names[0]]
    ref_columns = reference.columns(ref)
    for i, axis in enumerate(AXES):
        ax = axs[i // 3][i % 3]
        for n in names:
            r = results[n]
            ax.plot(r["time"], r[axis], color=colors[n], lw=1.0, label=registry.label(n))
        rc = REFERENCE_OF[axis]
        t = ref["time"]
        ax.plot(t, ref_columns[rc] if rc else np.zeros_like(t), color="k", lw=0.9, ls="--", label="reference")
        unit = SI_UNIT[axis]
        ax.set_title(f"({'abcdef'[i]}) {AXIS_LABEL[axis]}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{AXIS_LABEL[axis]} ({unit}{', NED' if axis in 'xyz' else ''})")
        ax.grid(True, alpha=0.3)
        if i == 0:
            ax.legend(loc="best", fontsize=8)
    for i, axis in enumerate(AXES):
        ax = axs[2 + i // 3][i % 3]
        for n in names:
            r = results[n]
            t = np.asarray(r["time"])
            sel = t >= t_zoom
            e = np.abs(errors(r, reference)[axis][sel]) * 1e3
            ax.semilogy(t[sel], np.maximum(e, 1e-9), color=colors[n], lw=0.8, label=registry.label(n))
        u = "mm" if axis in ("x", "y", "z") else "mrad"
        ax.set_title(f"|e_{AXIS_LABEL[axis]}|, t ≥ {t_zoom:g} s (arm motion), log scale")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"|e| ({u})")
        ax.grid(True, which="both", alpha=0.3)
        lo = min(
            max(
                float(
                    np.percentile(
                        np.abs(errors(results[n], reference)[axis][np.asarray(results[n]["time"]) >= t_zoom]), 5
                    )
                )
                * 1e3,
                1e-9,
            )
            for n in names
        )
        ax.set_ylim(bottom=max(lo, 1e-9))
        if i == 0:
            ax.legend(loc="best", fontsize=8)
    fig.suptitle(title)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
