"""The study's report: statistics per family, controller and axis, paired comparisons, plots.

Statistics (over the cases that finished, verdict stable or unstable), for the RMS and the
largest absolute error over the metric window:
  mean, median, 5 % and 95 % quantiles (numpy, linear interpolation), and a 95 % confidence
  interval of the mean: ``scipy.stats.bootstrap`` (percentile method, 2000 resamples, seeded;
  the percentile method, not BCa, because a family can hold identical values, where BCa is
  undefined).
Paired comparisons: for each case index i run by both controllers, the indicator
  ``RMS_FOFTSMC(i) < RMS_other(i)`` (a run that diverged counts as an infinite error, so it
  loses to any finished run; two diverged runs are not a win); the probability is the mean of
  the indicator, with a 95 % Wilson score interval (``scipy.stats.binomtest(...).proportion_ci``).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from aerialfmu.cosim import controllers as registry
from aerialfmu.cosim.metrics import AXES

from .families import ALL_FAMILIES, COSIM_CONFIGURATIONS

#: Axis -> (label, scale, unit of the scaled values) as in docs/table3.md (z in 10^-3 m here:
#: these are errors, not the altitude).
AXIS_UNITS = {
    "x": ("x", 1e3, "10^-3 m"),
    "y": ("y", 1e3, "10^-3 m"),
    "z": ("z", 1e3, "10^-3 m"),
    "phi": ("φ", 1e3, "10^-3 rad"),
    "theta": ("θ", 1e3, "10^-3 rad"),
    "psi": ("ψ", 1e5, "10^-5 rad"),
}
FINISHED = ("stable", "unstable")
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 12


def read_results(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def window_of(rows: list[dict]) -> str:
    return next(k for k in rows[0] if k.startswith("x.rms@")).split("@", 1)[1]


def groups(rows: list[dict]) -> list[tuple[str, str, list[dict]]]:
    """[(family, configuration, rows)] in report order: nominal, then each family (cosim: one
    group per master configuration)."""
    out = []
    nominal = [r for r in rows if r["family"] == "nominal"]
    if nominal:
        out.append(("nominal", nominal[0]["configuration"], nominal))
    for family in ALL_FAMILIES:
        fam = [r for r in rows if r["family"] == family]
        if not fam:
            continue
        configs = (
            [f"{a} {h * 1e3:g} ms" for a, h in COSIM_CONFIGURATIONS] if family == "cosim" else [fam[0]["configuration"]]
        )
        for config in configs:
            sel = [r for r in fam if r["configuration"] == config]
            if sel:
                out.append((family, config, sel))
    return out


def values(rows: list[dict], controller: str, metric: str) -> np.ndarray:
    return np.array([abs(float(r[metric])) for r in rows if r["controller"] == controller and r["status"] in FINISHED])


def describe(v: np.ndarray) -> dict[str, float]:
    """n, mean, median, q05, q95 and the bootstrap 95 % interval of the mean."""
    from scipy import stats

    if len(v) == 0:
        return {"n": 0}
    out = {
        "n": len(v),
        "mean": float(np.mean(v)),
        "median": float(np.median(v)),
        "q05": float(np.quantile(v, 0.05)),
        "q95": float(np.quantile(v, 0.95)),
    }
    if len(v) >= 2 and np.ptp(v) > 0:
        ci = stats.bootstrap(
            (v,),
            np.mean,
            confidence_level=0.95,
            n_resamples=BOOTSTRAP_RESAMPLES,
            method="percentile",
            rng=np.random.default_rng(BOOTSTRAP_SEED),
        ).confidence_interval
        out["ci_low"], out["ci_high"] = float(ci.low), float(ci.high)
    else:  # identical values (or one): the mean is known exactly
        out["ci_low"] = out["ci_high"] = out["mean"]
    return out


def paired(rows: list[dict], a: str, b: str, metric: str) -> dict[str, float]:
    """P(|metric_a| < |metric_b|) over the case indices both ran, with its Wilson 95 % interval."""
    from scipy import stats

    def by_index(controller):
        return {
            r["index"]: (abs(float(r[metric])) if r["status"] in FINISHED else math.inf)
            for r in rows
            if r["controller"] == controller and r["status"] != "error"
        }

    va, vb = by_index(a), by_index(b)
    common = sorted(set(va) & set(vb), key=int)
    if not common:
        return {"n": 0}
    wins = sum(va[i] < vb[i] for i in common)
    ci = stats.binomtest(wins, len(common)).proportion_ci(confidence_level=0.95, method="wilson")
    return {"n": len(common), "k": wins, "p": wins / len(common), "ci_low": float(ci.low), "ci_high": float(ci.high)}


def _g(x: float) -> str:
    return f"{x:.3g}"


def _stat_cells(d: dict, scale: float) -> list[str]:
    if d["n"] == 0:
        return ["0"] + ["-"] * 5
    return (
        [str(d["n"])]
        + [_g(d[k] * scale) for k in ("mean", "median", "q05", "q95")]
        + [f"[{_g(d['ci_low'] * scale)}, {_g(d['ci_high'] * scale)}]"]
    )


def _verdicts(rows: list[dict], controller: str) -> str:
    sel = [r["status"] for r in rows if r["controller"] == controller]
    counts = {s: sel.count(s) for s in ("stable", "unstable", "diverged", "error") if sel.count(s)}
    return ", ".join(f"{n} {s}" for s, n in counts.items())


def stats_table(rows: list[dict], window: str, kind: str, controllers: list[str]) -> list[str]:
    head = "| axis (unit) | controller | n | mean | median | 5 % | 95 % | 95 % CI of the mean |"
    lines = [head, "|---|---|---:|---:|---:|---:|---:|---:|"]
    for axis in AXES:
        label, scale, unit = AXIS_UNITS[axis]
        for c in controllers:
            d = describe(values(rows, c, f"{axis}.{kind}@{window}"))
            lines.append(f"| {label} ({unit}) | {registry.label(c)} | " + " | ".join(_stat_cells(d, scale)) + " |")
    return lines


def _p_cell(d: dict) -> str:
    if d["n"] == 0:
        return "-"
    return f"{d['p']:.2f} [{d['ci_low']:.2f}, {d['ci_high']:.2f}] ({d['k']}/{d['n']})"


def pairs(controllers: list[str]) -> list[tuple[str, str]]:
    """The paired comparisons: the shipped controllers among themselves in the paper's order
    (FOFTSMC-FTSMC, FOFTSMC-PID, FTSMC-PID), then each other controller against each shipped one."""
    shipped = registry.paper_order(controllers)
    out = [(a, b) for i, a in enumerate(shipped) for b in shipped[i + 1 :]]
    return out + [(c, s) for c in controllers if registry.shipped(c) is None for s in shipped]


def paired_table(rows: list[dict], window: str, kind: str, controllers: list[str]) -> list[str]:
    ps = pairs(controllers)
    lines = [
        "| axis | " + " | ".join(f"P({registry.label(a)} < {registry.label(b)})" for a, b in ps) + " |",
        "|---|" + "---:|" * len(ps),
    ]
    for axis in AXES:
        m = f"{axis}.{kind}@{window}"
        cells = [_p_cell(paired(rows, a, b, m)) for a, b in ps]
        lines.append(f"| {AXIS_UNITS[axis][0]} | " + " | ".join(cells) + " |")
    return lines


def sensitivity_table(rows: list[dict], window: str, controllers: list[str]) -> list[str]:
    """The single run of Table 3 (nominal) against the numerical family's distribution."""
    nominal = {r["controller"]: r for r in rows if r["family"] == "nominal" and r["status"] in FINISHED}
    numerical = [r for r in rows if r["family"] == "numerical"]
    lines = [
        "| axis (unit) | controller | nominal RMS | numerical 5-95 % | spread (95 % - 5 %) / median | "
        "nominal's percentile |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for axis in AXES:
        label, scale, unit = AXIS_UNITS[axis]
        m = f"{axis}.rms@{window}"
        for c in controllers:
            v = values(numerical, c, m)
            if c not in nominal or len(v) == 0:
                continue
            x = abs(float(nominal[c][m]))
            q05, q50, q95 = np.quantile(v, [0.05, 0.5, 0.95])
            spread = (q95 - q05) / q50 if q50 > 0 else 0.0
            pct = 100.0 * float(np.mean(v < x) + 0.5 * np.mean(v == x))
            lines.append(
                f"| {label} ({unit}) | {registry.label(c)} | {_g(x * scale)} | "
                f"{_g(q05 * scale)} - {_g(q95 * scale)} | {spread:.1%} | {pct:.0f} |"
            )
    return lines


def box_plots(rows: list[dict], window: str, controllers: list[str], path: Path, title: str) -> None:
    """One panel per axis: a box per (configuration, controller) of the RMS error, log scale."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    configs = list(dict.fromkeys(r["configuration"] for r in rows))
    colors = registry.colors(controllers, study=True)
    fig, axs = plt.subplots(2, 3, figsize=(13 if len(configs) > 1 else 10, 6.5), constrained_layout=True)
    for ax, axis in zip(axs.flat, AXES):
        label, scale, unit = AXIS_UNITS[axis]
        data, pos, cols = [], [], []
        for k, config in enumerate(configs):
            sel = [r for r in rows if r["configuration"] == config]
            for j, c in enumerate(controllers):
                v = values(sel, c, f"{axis}.rms@{window}") * scale
                if len(v):
                    data.append(v)
                    pos.append(k * (len(controllers) + 1) + j)
                    cols.append(colors[c])
        if data:
            bp = ax.boxplot(
                data,
                positions=pos,
                widths=0.7,
                whis=(5, 95),
                showfliers=True,
                patch_artist=True,
                flierprops={"markersize": 2},
            )
            for patch, color in zip(bp["boxes"], cols):
                patch.set_facecolor(color)
                patch.set_alpha(0.6)
        if all(np.all(d > 0) for d in data) and data:
            ax.set_yscale("log")
        ax.set_title(f"{label}: RMS [{window.replace('-', ', ')}] s")
        ax.set_ylabel(unit)
        centre = (len(controllers) - 1) / 2
        ax.set_xticks([k * (len(controllers) + 1) + centre for k in range(len(configs))])
        ax.set_xticklabels(configs if len(configs) > 1 else [""], rotation=30 if len(configs) > 1 else 0, fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
    handles = [plt.Rectangle((0, 0), 1, 1, color=colors[c], alpha=0.6) for c in controllers]
    fig.legend(handles, [registry.label(c) for c in controllers], loc="outside right upper")
    fig.suptitle(f"{title} (boxes: quartiles, whiskers: 5-95 %)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


FAMILY_TEXT = {
    "nominal": "The unperturbed run of each controller (Table 3's single run).",
    "numerical": "Initial position and attitude shifted by U(-1e-9, 1e-9) m, rad: last-bit differences.",
    "model": "The plant's true parameters drawn (link masses, inertia tensors and COM offsets ±20 %, UAV "
    "mass ±10 %, UAV inertia ±20 %, uniform); the controllers keep the nominal ones.",
    "sensor": "Plant -> Sensors -> controller with the motion capture + IMU noise preset (README, 'The "
    "sensors'); a noise seed per case, the same for every controller.",
    "cosim": "Master ordering and communication step, each case with the numerical family's perturbation of its index.",
    "solver": "The plant through its Model Exchange interface, integrated between communication points by "
    "FMPy's SUNDIALS CVode (BDF, restarted at each communication point, stopping at the plant's time events) "
    "in place of its own RK4; each case with the numerical family's perturbation of its index (engine: fmpy).",
}


def claim_table(all_groups, window: str) -> list[str]:
    """One line per family (cosim: per configuration): P(FOFTSMC < FTSMC) / P(FTSMC < PID) of
    the RMS error on each axis, the paper's ordering holding where both are near 1."""
    lines = ["| family | " + " | ".join(AXIS_UNITS[a][0] for a in AXES) + " |", "|---|" + "---:|" * len(AXES)]
    for family, config, sel in all_groups:
        if family == "nominal":
            continue
        cells = []
        for axis in AXES:
            m = f"{axis}.rms@{window}"
            first, second, third = registry.NAMES  # the paper's order
            ft, tp = paired(sel, first, second, m), paired(sel, second, third, m)
            cells.append(f"{ft['p']:.2f} / {tp['p']:.2f}" if ft["n"] and tp["n"] else "-")
        lines.append(f"| {family if family != 'cosim' else 'cosim ' + config} | " + " | ".join(cells) + " |")
    return lines


def nominal_table(sel: list[dict], window: str, controllers: list[str]) -> list[str]:
    lines = [
        "| axis (unit) | "
        + " | ".join(f"{registry.label(c)} RMS | {registry.label(c)} max" for c in controllers)
        + " |",
        "|---|" + "---:|---:|" * len(controllers),
    ]
    for axis in AXES:
        label, scale, unit = AXIS_UNITS[axis]
        cells = []
        for c in controllers:
            r = next((r for r in sel if r["controller"] == c and r["status"] in FINISHED), None)
            cells += [_g(float(r[f"{axis}.{k}@{window}"]) * scale) if r else "-" for k in ("rms", "max")]
        lines.append(f"| {label} ({unit}) | " + " | ".join(cells) + " |")
    return lines


def group_section(family: str, config: str, sel: list[dict], window: str, controllers: list[str]) -> list[str]:
    title = f"cosim: {config}" if family == "cosim" else family
    lines = [
        f"## {title}",
        "",
        FAMILY_TEXT[family] + f" Master: {config}.",
        "",
        "Verdicts: " + "; ".join(f"{registry.label(c)} {_verdicts(sel, c)}" for c in controllers),
        "",
    ]
    if family == "nominal":
        return lines + nominal_table(sel, window, controllers) + [""]
    return lines + [
        "Paired comparison of the RMS error:",
        "",
        *paired_table(sel, window, "rms", controllers),
        "",
        "RMS error:",
        "",
        *stats_table(sel, window, "rms", controllers),
        "",
        "|max| error:",
        "",
        *stats_table(sel, window, "max", controllers),
        "",
    ]


def write(results: Path, out: Path, command: str = "", wall_time_s: float | None = None) -> Path:
    """docs-style Markdown report `out`/README.md with one box-plot PNG per family."""
    rows = read_results(results)
    if not rows:
        raise ValueError(f"no results in {results}")
    out.mkdir(parents=True, exist_ok=True)
    window = window_of(rows)
    present = list(dict.fromkeys(r["controller"] for r in rows))
    controllers = registry.paper_order(present) + [c for c in present if registry.shipped(c) is None]
    engines = sorted({r["engine"] for r in rows if r["engine"]})
    per_family: dict[str, set[str]] = {}
    for r in rows:
        if r["family"] != "nominal":
            per_family.setdefault(r["family"], set()).add(r["index"])
    lines = ["# Table 3 as a distribution: the Monte Carlo study", ""]
    if command:
        lines += ["Regenerate with:", "", "```sh", command, "```", ""]
    lines += [
        f"Metric window [{window.replace('-', ', ')}] s; {len(rows)} runs; engines: {', '.join(engines)}; "
        + ", ".join(f"{f}: {len(ix)} cases per controller" for f, ix in per_family.items())
        + (f"; wall time {wall_time_s:.0f} s" if wall_time_s is not None else "")
        + ".",
        "",
        "Statistics over the runs that finished (stable or unstable); `|max|` is the largest absolute error. "
        "CI of the mean: `scipy.stats.bootstrap`, percentile method, 2000 resamples. Paired probabilities: "
        "share of case indices where the first controller's RMS is smaller, a diverged run counting as an "
        "infinite error; 95 % Wilson score interval (`scipy.stats.binomtest(...).proportion_ci`), "
        "wins/pairs in parentheses.",
        "",
    ]
    if any(r["family"] == "nominal" for r in rows) and any(r["family"] == "numerical" for r in rows):
        lines += [
            "## How sensitive is each single-run figure (nominal run vs the numerical family)",
            "",
            *sensitivity_table(rows, window, controllers),
            "",
        ]
    all_groups = groups(rows)
    if len(registry.paper_order(controllers)) == len(registry.NAMES):
        lines += [
            "## The paper's ordering FOFTSMC < FTSMC < PID, per family and axis",
            "",
            "P(FOFTSMC < FTSMC) / P(FTSMC < PID), paired, RMS error (intervals in the family sections):",
            "",
            *claim_table(all_groups, window),
            "",
        ]
    for family in ["nominal", *ALL_FAMILIES]:
        for fam, config, sel in [g for g in all_groups if g[0] == family]:
            lines += group_section(fam, config, sel, window, controllers)
        if family in per_family:
            box_plots(
                [r for r in rows if r["family"] == family],
                window,
                controllers,
                out / f"{family}.png",
                f"{family} family",
            )
            lines += [f"![{family}]({family}.png)", ""]
    path = out / "README.md"
    path.write_text("\n".join(lines))
    return path
