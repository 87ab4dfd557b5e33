"""Summary plot: one panel per swept parameter (up to 4), a metric against that parameter
(matplotlib Agg). Axis labels carry units (the parameter's from the modelDescription, the
metric's from cosim.metrics); the legend or colour bar sits outside the axes, so it hides no
point. Lines group the cases by controller when several are swept, else by the values of the
next parameter (up to 8 levels; more: a scatter coloured by it)."""

from __future__ import annotations

import os

import numpy as np

from aerialfmu.cosim import metrics

MAX_LEVELS = 8


def units_of(variables: dict, names: list[str]) -> dict[str, str]:
    """{name: unit} from variable declarations of FMI 2.0 or 3.0 ('1' when dimensionless or undeclared)."""
    from aerialfmu.fmu import unit_of

    return {n: (unit_of(variables[n]) if n in variables else None) or "1" for n in names}


def metric_label(metric: str) -> str:
    """'y.rms@10-20' -> 'y.rms@10-20 [m]'."""
    unit = metrics.UNITS.get(metric.split(".", 1)[0])
    return f"{metric} [{unit}]" if unit else metric


def _label(name: str, units: dict[str, str]) -> str:
    return f"{name} [{units.get(name) or '1'}]"


def summary(
    rows: list[dict],
    parameters: list[str],
    metric: str,
    path: str | os.PathLike,
    title: str = "",
    units: dict[str, str] | None = None,
):
    """Writes the plot to `path` and returns the (closed) matplotlib Figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    units = units or {}
    ok = [r for r in rows if r.get("status") == "ok" and r.get(metric) not in (None, "")]
    controllers = sorted({r.get("controller", "") for r in rows})
    n = max(1, min(len(parameters), 4))
    fig, axes = plt.subplots(1, n, figsize=(5.6 * n, 4.0), squeeze=False)
    for j, p in enumerate(parameters[:n]):
        ax = axes[0][j]
        x = np.array([float(r[p]) for r in ok])
        y = np.array([float(r[metric]) for r in ok])
        others = [q for q in parameters if q != p]
        if len(controllers) > 1:
            group = np.array([r.get("controller", "") for r in ok])
            levels, fmt = controllers, "{}"
        elif others:
            group = np.array([float(r[others[0]]) for r in ok])
            levels, fmt = list(np.unique(group)), f"{others[0]} = {{:g}} {units.get(others[0]) or ''}"
        else:
            group, levels = None, []
        if group is not None and len(levels) > MAX_LEVELS:
            sc = ax.scatter(x, y, c=group, s=14)
            fig.colorbar(sc, ax=ax, label=_label(others[0], units))
        elif group is not None and len(ok):
            for lv in levels:
                sel = group == lv
                o = np.argsort(x[sel])
                ax.plot(x[sel][o], y[sel][o], "o-", ms=4, label=fmt.format(lv).strip())
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        else:
            o = np.argsort(x)
            ax.plot(x[o], y[o], "o-", ms=4)
        ax.set_xlabel(_label(p, units))
        ax.set_ylabel(metric_label(metric))
        ax.grid(True, alpha=0.3)
    n_err = sum(1 for r in rows if r.get("status") != "ok")
    fig.suptitle((title + "  " if title else "") + f"({len(ok)} ok, {n_err} failed)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fig
