"""Sweep definitions (TOML) and the deterministic enumeration of their cases.

File format::

    [sweep]
    controller = "Foftsmc"        # Foftsmc | Ftsmc | Pid
    stop_time = 40.0              # s
    step = 1e-3                   # s, communication step
    mode = "grid"                 # "grid" (cartesian product) | "random"
    samples = 20                  # random mode: number of cases
    seed = 1                      # random mode: numpy Generator(PCG64(seed))
    warm_start_until = 9.0        # optional: simulate [0, 9] s once, start every case there

    [fixed]                       # optional: values applied to every case (not swept)
    "controller.h1_x" = 0.05

    [parameters."plant.arm_q1_amplitude"]
    values = [0.2, 0.5, 0.8]      # explicit values (grid or random: uniform choice)
    # min = 0.1, max = 0.9        # random: uniform; grid: with num = N, np.linspace(min, max, N)
    # distribution = "normal", mean = 0.5, std = 0.1   # random mode only

Names are ``plant.NAME`` or ``controller.NAME`` (any parameter or input of that FMU); an
unknown name is a ConfigError (exit 2) with close matches.

Enumeration
-----------
* grid: itertools.product over the parameters in file order, the *last* one varying
  fastest; each parameter's values in the order given (or linspace order).
* random: ``rng = numpy.random.Generator(numpy.random.PCG64(seed))``; for sample i = 0..n-1,
  for each parameter in file order: ``values`` -> ``values[rng.integers(len(values))]``,
  ``min/max`` -> ``rng.uniform(min, max)``, normal -> ``rng.normal(mean, std)``.

Case id: the first 16 hex digits of sha256 over the canonical JSON of {controller,
stop_time, step, fixed, parameters} (floats written with repr, i.e. round-trip exact). It
does not depend on the case's position, the warm start or the FMU build, so a resumed sweep
recognises its finished cases even when cases are added to the file.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cosim.errors import ConfigError, read_toml, unknown_name_message
from cosim.master import check_settable, coerce_value, load_fmu
from cosim.scenario import CONTROLLERS, PLANT, STEP, STOP_TIME

ROLES = ("plant", "controller")
MODES = ("grid", "random")
_SWEEP_KEYS = {"controller", "stop_time", "step", "seed", "mode", "samples", "warm_start_until"}
_PARAM_KEYS = {"values", "min", "max", "num", "distribution", "mean", "std"}


@dataclass(frozen=True)
class Case:
    index: int                      # position in the enumeration
    id: str                         # stable hash of the values (see module doc)
    values: dict                    # {"plant.NAME": value, ...} swept values


@dataclass
class Sweep:
    controller: str
    stop_time: float
    step: float
    mode: str
    seed: int
    samples: int | None
    warm_start_until: float | None
    fixed: dict[str, object]                    # {"plant.NAME": value}
    parameters: dict[str, dict]                 # {"plant.NAME": spec}, file order
    source: str = "<dict>"
    dist: Path = Path("dist")
    variables: dict[str, object] = field(default_factory=dict)  # "plant.NAME" -> ScalarVariable

    @property
    def names(self) -> list[str]:
        return list(self.parameters)

    def fmu_paths(self) -> dict[str, Path]:
        return {"plant": self.dist / f"{PLANT}.fmu", "controller": self.dist / f"{self.controller}.fmu"}

    # ---- warm start eligibility ----

    def warm_start_problem(self) -> str | None:
        """None when every case may start from the common prefix state; else the reason why not.

        Valid only if nothing a case changes acts before the prefix end: every swept variable
        must be a *tunable* parameter, and the prefix must end before the plant's arm_t0 (the
        arm parameters are tunable only until arm_t0)."""
        if self.warm_start_until is None:
            return "no warm_start_until"
        bad = [n for n in self.parameters if self.variables[n].variability != "tunable"]
        if bad:
            kinds = ", ".join(f"{n} ({self.variables[n].causality}, {self.variables[n].variability})" for n in bad)
            return f"swept variables that are not tunable parameters: {kinds}"
        arm_t0 = self.fixed.get("plant.arm_t0", _start(self.variables.get("plant.arm_t0")))
        if arm_t0 is not None and not self.warm_start_until < float(arm_t0):
            return f"warm_start_until = {self.warm_start_until} is not before plant.arm_t0 = {arm_t0}"
        return None

    # ---- enumeration ----

    def cases(self) -> list[Case]:
        combos: list[dict] = []
        if self.mode == "grid":
            axes = [_grid_values(n, s) for n, s in self.parameters.items()]
            for combo in itertools.product(*axes):
                combos.append(dict(zip(self.parameters, combo)))
        else:
            rng = np.random.Generator(np.random.PCG64(self.seed))
            for _ in range(self.samples):
                d = {}
                for n, s in self.parameters.items():
                    if "values" in s:
                        d[n] = s["values"][int(rng.integers(len(s["values"])))]
                    elif s.get("distribution", "uniform") == "normal":
                        d[n] = float(rng.normal(s["mean"], s["std"]))
                    else:
                        d[n] = float(rng.uniform(s["min"], s["max"]))
                combos.append(d)
        out, seen = [], set()
        for d in combos:
            d = {n: _typed(self.variables[n], v) for n, v in d.items()}
            cid = self.case_id(d)
            if cid in seen:  # duplicate grid values or random draws: run once
                continue
            seen.add(cid)
            out.append(Case(len(out), cid, d))
        return out

    def case_id(self, values: dict) -> str:
        doc = {
            "controller": self.controller,
            "stop_time": repr(float(self.stop_time)),
            "step": repr(float(self.step)),
            "fixed": {k: _canon(v) for k, v in sorted(self.fixed.items())},
            "parameters": {k: _canon(v) for k, v in sorted(values.items())},
        }
        text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _start(var):
    if var is None or var.start is None:
        return None
    try:
        return float(var.start)
    except (TypeError, ValueError):
        return None


def _canon(v):
    if isinstance(v, bool):
        return v
    if isinstance(v, float):
        return repr(v)
    return v


def _typed(var, v):
    """The swept value as the variable's Python type, without range checks (a value out of
    range is a failed *case*, not a bad sweep)."""
    if var.type == "Real":
        return float(v)
    if var.type in ("Integer", "Enumeration"):
        return int(v)
    if var.type == "Boolean":
        return bool(v)
    return str(v)


def _grid_values(name, spec) -> list:
    if "values" in spec:
        return list(spec["values"])
    return [float(x) for x in np.linspace(spec["min"], spec["max"], int(spec["num"]))]


def _num(path, where, key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(f"{path}: {where} {key} must be a finite number, got {value!r}")
    return float(value)


def split_name(name: str, where: str) -> tuple[str, str]:
    role, dot, var = name.partition(".")
    if not dot or role not in ROLES or not var:
        raise ConfigError(f"{where}: {name!r} must be plant.NAME or controller.NAME")
    return role, var


def load(path: str | os.PathLike, dist: str | os.PathLike = "dist") -> Sweep:
    path = Path(path)
    return from_dict(read_toml(path, "sweep file"), dist=dist, source=str(path))


def from_dict(doc: dict, dist: str | os.PathLike = "dist", source: str = "<dict>") -> Sweep:
    """Checks a parsed sweep document against the modelDescriptions (ConfigError on anything bad)."""
    p = source
    unknown = set(doc) - {"sweep", "parameters", "fixed"}
    if unknown:
        k = sorted(unknown)[0]
        raise ConfigError(f"{p}: " + unknown_name_message("table", k, "the sweep file", ["sweep", "parameters", "fixed"]))
    sw = doc.get("sweep")
    if not isinstance(sw, dict):
        raise ConfigError(f"{p}: missing [sweep] table")
    unknown = set(sw) - _SWEEP_KEYS
    if unknown:
        k = sorted(unknown)[0]
        raise ConfigError(f"{p}: " + unknown_name_message("key", k, "[sweep]", sorted(_SWEEP_KEYS)))
    controller = sw.get("controller", "Foftsmc")
    if controller not in CONTROLLERS:
        raise ConfigError(f"{p}: " + unknown_name_message("controller", str(controller), "[sweep]", CONTROLLERS))
    stop_time = _num(p, "[sweep]", "stop_time", sw.get("stop_time", STOP_TIME))
    step = _num(p, "[sweep]", "step", sw.get("step", STEP))
    if not (step > 0 and stop_time > 0):
        raise ConfigError(f"{p}: [sweep] step and stop_time must be > 0")
    n = round(stop_time / step)
    if abs(n * step - stop_time) > 1e-9 * max(1.0, stop_time):
        raise ConfigError(f"{p}: [sweep] stop_time / step = {stop_time / step} is not a whole number")
    mode = sw.get("mode", "grid")
    if mode not in MODES:
        raise ConfigError(f"{p}: [sweep] mode must be one of {', '.join(MODES)}, got {mode!r}")
    seed = sw.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(f"{p}: [sweep] seed must be a non-negative integer, got {seed!r}")
    samples = sw.get("samples")
    if mode == "random":
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
            raise ConfigError(f"{p}: [sweep] mode = \"random\" needs samples = N (N >= 1), got {samples!r}")
    warm = sw.get("warm_start_until")
    if warm is not None:
        warm = _num(p, "[sweep]", "warm_start_until", warm)
        k = round(warm / step)
        if not 0 < warm < stop_time or abs(k * step - warm) > 1e-9 * max(1.0, warm):
            raise ConfigError(f"{p}: [sweep] warm_start_until = {warm} must be a multiple of step in (0, stop_time)")

    dist = Path(dist)
    paths = {"plant": dist / f"{PLANT}.fmu", "controller": dist / f"{controller}.fmu"}
    files = {role: load_fmu(path) for role, path in paths.items()}
    variables: dict[str, object] = {}

    def resolve(name: str, where: str):
        role, var = split_name(name, where)
        f = files[role]
        v = check_settable(f, var, f"{role} ({f.model_identifier})")
        variables[name] = v
        return v

    fixed_doc = doc.get("fixed", {})
    if not isinstance(fixed_doc, dict):
        raise ConfigError(f"{p}: [fixed] must be a table of \"plant.NAME\" = value")
    fixed = {}
    for name, value in fixed_doc.items():
        if isinstance(value, dict):
            raise ConfigError(f"{p}: [fixed] {name!r}: write the name quoted: \"{name}.{next(iter(value))}\" = ...")
        var = resolve(name, f"{p}: [fixed]")
        fixed[name] = coerce_value(var, value, split_name(name, p)[0])

    params_doc = doc.get("parameters")
    if not isinstance(params_doc, dict) or not params_doc:
        raise ConfigError(f"{p}: no [parameters.\"plant.NAME\"] table: nothing to sweep")
    parameters: dict[str, dict] = {}
    for name, spec in params_doc.items():
        if isinstance(spec, dict) and spec and all(isinstance(s, dict) for s in spec.values()) \
                and not (set(spec) & _PARAM_KEYS):
            raise ConfigError(f"{p}: [parameters.{name}...]: quote the full name, e.g. [parameters.\"{name}.{next(iter(spec))}\"]")
        where = f"{p}: [parameters.\"{name}\"]"
        if not isinstance(spec, dict):
            raise ConfigError(f"{where} must be a table (values = [...], or min/max, or distribution)")
        var = resolve(name, where)
        if name in fixed:
            raise ConfigError(f"{where}: {name} is also in [fixed]")
        bad = set(spec) - _PARAM_KEYS
        if bad:
            raise ConfigError(f"{where}: " + unknown_name_message("key", sorted(bad)[0], "a parameter table", sorted(_PARAM_KEYS)))
        spec = dict(spec)
        if "values" in spec:
            vals = spec["values"]
            if set(spec) != {"values"}:
                raise ConfigError(f"{where}: values = [...] excludes min/max/distribution")
            if not isinstance(vals, list) or not vals:
                raise ConfigError(f"{where}: values must be a non-empty list")
            for v in vals:
                if isinstance(v, (dict, list)):
                    raise ConfigError(f"{where}: values must be scalars")
                if var.type == "Real":
                    _num(p, where, "values", v)
                elif var.type in ("Integer", "Enumeration") and (isinstance(v, bool) or not isinstance(v, int)):
                    raise ConfigError(f"{where}: {var.type} values must be integers, got {v!r}")
                elif var.type == "Boolean" and not isinstance(v, bool):
                    raise ConfigError(f"{where}: Boolean values must be true/false, got {v!r}")
        else:
            if var.type != "Real":
                raise ConfigError(f"{where}: {var.type} variables are swept with values = [...] only")
            dist_kind = spec.get("distribution", "uniform")
            if dist_kind == "normal":
                if set(spec) - {"distribution", "mean", "std"} or not {"mean", "std"} <= set(spec):
                    raise ConfigError(f"{where}: distribution = \"normal\" takes mean and std (only)")
                if mode != "random":
                    raise ConfigError(f"{where}: distribution = \"normal\" needs mode = \"random\"")
                spec["mean"] = _num(p, where, "mean", spec["mean"])
                spec["std"] = _num(p, where, "std", spec["std"])
                if spec["std"] < 0:
                    raise ConfigError(f"{where}: std must be >= 0")
            elif dist_kind == "uniform":
                if not {"min", "max"} <= set(spec):
                    raise ConfigError(f"{where}: give values = [...], or min and max, or distribution = \"normal\"")
                spec["min"] = _num(p, where, "min", spec["min"])
                spec["max"] = _num(p, where, "max", spec["max"])
                if spec["max"] < spec["min"]:
                    raise ConfigError(f"{where}: max < min")
                if mode == "grid":
                    num = spec.get("num")
                    if isinstance(num, bool) or not isinstance(num, int) or num < 1:
                        raise ConfigError(f"{where}: mode = \"grid\" with min/max needs num = N (N >= 1)")
                elif "num" in spec:
                    raise ConfigError(f"{where}: num is for mode = \"grid\"")
            else:
                raise ConfigError(f"{where}: distribution must be \"uniform\" or \"normal\", got {dist_kind!r}")
        parameters[name] = spec
    return Sweep(controller, stop_time, step, mode, seed, samples if mode == "random" else None, warm,
                 fixed, parameters, source=p, dist=dist, variables=variables)


def check_case_values(sweep: Sweep, values: dict) -> dict[str, dict[str, object]]:
    """{role: {NAME: value}} of a case (fixed + swept), range-checked (ConfigError)."""
    out: dict[str, dict[str, object]] = {"plant": {}, "controller": {}}
    for name, value in {**sweep.fixed, **values}.items():
        role, var = split_name(name, sweep.source)
        out[role][var] = coerce_value(sweep.variables[name], value, role)
    return out
