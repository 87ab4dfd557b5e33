"""Which controllers a run compares: the three shipped ones (the registry) and any controller
FMU a user brings, FMI 2.0 or 3.0, from any exporter (docs/your-controller.md).

A controller is chosen by a *spec*:

* the name of a shipped controller (``Foftsmc``): ``<dist>/Foftsmc.fmu``;
* the path of an FMU file (``my/PdHover.fmu``): labelled by its ``modelIdentifier``;
* ``LABEL=PATH`` (``pd=my/PdHover.fmu``): the same, labelled LABEL.

The label is the controller's key everywhere after that: the results' rows, ``<out>/<LABEL>.csv``,
Table 3's rows, Figure 3's legend, the study's rows and its paired comparisons.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from aerialfmu.errors import ConfigError, unknown_name_message


@dataclass(frozen=True)
class Shipped:
    """A controller this repository ships: its FMU's modelIdentifier, its label in the paper,
    its colour in Figure 3 (the paper's) and in the study's plots."""

    name: str
    label: str
    color: str
    study_color: str


#: The registry, in the order of the paper's claim (FOFTSMC < FTSMC < PID in tracking error).
SHIPPED = (
    Shipped("Foftsmc", "FOFTSMC", "#e377c2", "tab:blue"),
    Shipped("Ftsmc", "FTSMC", "#1f77b4", "tab:orange"),
    Shipped("Pid", "PID", "#d62728", "tab:green"),
)
NAMES = tuple(s.name for s in SHIPPED)
_BY_NAME = {s.name: s for s in SHIPPED}
#: Colours of the other controllers, in the order they are given (none of the shipped ones').
OTHER_COLORS = ("#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf", "#bcbd22", "#7f7f7f")
OTHER_STUDY_COLORS = ("tab:red", "tab:purple", "tab:brown", "tab:cyan", "tab:olive", "tab:gray", "tab:pink")


@dataclass(frozen=True)
class Controller:
    """A chosen controller: its key (label), its FMU, and its registry entry when shipped."""

    key: str
    path: Path
    shipped: Shipped | None = None


def shipped(key: str) -> Shipped | None:
    return _BY_NAME.get(key)


def label(key: str) -> str:
    """The display label: the paper's for a shipped controller, else the key itself."""
    s = _BY_NAME.get(key)
    return s.label if s else key


def colors(keys: Iterable[str], study: bool = False) -> dict[str, str]:
    """{key: colour}: the registry's for shipped controllers, the others in turn."""
    out, others = {}, iter(OTHER_STUDY_COLORS if study else OTHER_COLORS)
    for k in keys:
        s = _BY_NAME.get(k)
        out[k] = (s.study_color if study else s.color) if s else next(others, "black")
    return out


def model_identifier(path: str | os.PathLike) -> str:
    """The Co-Simulation modelIdentifier of an FMU file (FMI 2.0 or 3.0)."""
    from aerialfmu.fmu import load_fmu

    f = load_fmu(Path(path))
    cs = f.model_description.coSimulation
    if cs is None:
        raise ConfigError(f"{path}: not a Co-Simulation FMU (a controller must offer Co-Simulation)")
    return str(cs.modelIdentifier)


def _is_path(spec: str) -> bool:
    return spec.endswith(".fmu") or os.sep in spec or "/" in spec


def resolve(spec: str, dist: str | os.PathLike = "dist") -> Controller:
    """The controller of one spec (see the module's text). ConfigError on a name that is neither
    shipped nor an FMU file."""
    spec = spec.strip()
    lab, eq, rest = spec.partition("=")
    if eq:
        if not lab or not rest:
            raise ConfigError(f"controller {spec!r}: expected LABEL=PATH, e.g. pd=my/PdHover.fmu")
        if not lab.replace("_", "").replace("-", "").isalnum():
            raise ConfigError(f"controller label {lab!r}: use letters, digits, '_' and '-' only (it names files)")
        path = Path(rest)
        if not path.is_file():
            raise ConfigError(f"controller {lab}: FMU not found: {path}")
        return Controller(lab, path, None)
    if spec in _BY_NAME:
        return Controller(spec, Path(dist) / f"{spec}.fmu", _BY_NAME[spec])
    if _is_path(spec) or Path(spec).is_file():
        path = Path(spec)
        if not path.is_file():
            raise ConfigError(f"controller FMU not found: {path}")
        return Controller(model_identifier(path), path, None)
    raise ConfigError(
        unknown_name_message("controller", spec, "the shipped controllers", NAMES)
        + "; or give the path of a controller FMU (PATH.fmu or LABEL=PATH)"
    )


def resolve_all(specs: Sequence[str], dist: str | os.PathLike = "dist") -> list[Controller]:
    """resolve() of each spec; ConfigError when two give the same label (give LABEL=PATH)."""
    out = [resolve(s, dist) for s in specs]
    seen: dict[str, str] = {}
    for spec, c in zip(specs, out):
        if c.key in seen:
            raise ConfigError(
                f"controllers {seen[c.key]!r} and {spec!r} both have the label {c.key!r}: "
                "name one of them with LABEL=PATH"
            )
        seen[c.key] = spec
    return out


def paper_order(keys: Iterable[str]) -> list[str]:
    """The shipped controllers among `keys`, in the order of the paper's claim."""
    ks = set(keys)
    return [n for n in NAMES if n in ks]
