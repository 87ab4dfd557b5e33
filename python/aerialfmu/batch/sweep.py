"""Sweep definitions (TOML) and the deterministic enumeration of their cases.

File format::

    [sweep]
    controller = "Foftsmc"        # Foftsmc | Ftsmc | Pid, an FMU path ("my/PdHover.fmu", relative
                                  # to this file), "LABEL=PATH", or a list: a sweep dimension
    stop_time = 40.0              # s
    step = 1e-3                   # s, communication step
    mode = "grid"                 # "grid" (cartesian product) | "random"
    samples = 20                  # random mode: number of cases
    seed = 1                      # random mode: numpy Generator(PCG64(seed))
    warm_start_until = 9.0        # optional: simulate [0, 9] s once, start every case there
    sensors = true                # optional: plant -> Sensors -> controller (dist/Sensors.fmu)
    plant_interface = "me"        # optional: "cs" (default) or "me": the plant's Model Exchange
    me_tolerance = 1e-12          #   interface under CVode (aerialfmu.cosim.me), its rtol

    [fixed]                       # optional: values applied to every case (not swept)
    "controller.h1_x" = 0.05

    [parameters."plant.arm_q1_amplitude"]
    values = [0.2, 0.5, 0.8]      # explicit values (grid or random: uniform choice)
    # min = 0.1, max = 0.9        # random: uniform; grid: with num = N, np.linspace(min, max, N)
    # distribution = "normal", mean = 0.5, std = 0.1   # random mode only

Names are ``plant.NAME`` or ``controller.NAME`` (any parameter or input of that FMU; with
several controllers, of every one of them), and ``sensors.NAME`` with ``sensors = true`` (the
Sensors FMU between plant and controller, wired by its naming scheme: aerialfmu.cosim.sensors;
for example a noise level or ``sensors.seed``); an unknown name is a ConfigError (exit 2) with
close matches. Every value of every case (fixed and swept) is checked against the declared
type and min/max when the file is loaded (ConfigError naming the case), so nothing out of
range is ever submitted.

Enumeration
-----------
* grid: itertools.product over the controllers (outermost, in the order given) and the
  parameters in file order, the *last* one varying fastest; each parameter's values in the
  order given (or linspace order).
* random: ``rng = numpy.random.Generator(numpy.random.PCG64(seed))``; for sample i = 0..n-1:
  with several controllers first ``controllers[rng.integers(len(controllers))]``, then
  for each parameter in file order: ``values`` -> ``values[rng.integers(len(values))]``,
  ``min/max`` -> ``rng.uniform(min, max)``, normal -> ``rng.normal(mean, std)``.

Case id: the first 16 hex digits of sha256 over the canonical JSON of {controller,
stop_time, step, fixed, parameters, and sensors: true when set, plant_interface and
me_tolerance when the plant is an ME unit} (floats written with repr, i.e. round-trip exact). It
does not depend on the case's position, the warm start or the FMU build, so a resumed sweep
recognises its finished cases even when cases are added to the file.

FMUs
----
``dist`` is the folder of the plant and controller FMUs (``dist`` holds the FMI 2.0 ones,
``dist/fmi3`` the FMI 3.0 ones: the CLI's ``--dist``); ``plant_dist`` (``--plant-dist``), when
given, the plant's folder, for a mixed pair. The case id does not depend on the FMI version
either: both give the same numbers (tests/python/test_fmi3_masters.py).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from aerialfmu.cosim import controllers as registry
from aerialfmu.cosim.me import DEFAULT_RELATIVE_TOLERANCE, check_model_exchange
from aerialfmu.cosim.scenario import PLANT, ROLES, STEP, STOP_TIME, check_plant_interface, fmu_paths
from aerialfmu.cosim.sensors import SENSORS
from aerialfmu.cosim.values import check_settable, coerce_value
from aerialfmu.errors import ConfigError, read_toml, unknown_name_message
from aerialfmu.fmu import load_fmu, value_kind

MODES = ("grid", "random")
_SWEEP_KEYS = {
    "controller",
    "stop_time",
    "step",
    "seed",
    "mode",
    "samples",
    "warm_start_until",
    "sensors",
    "plant_interface",
    "me_tolerance",
}
_PARAM_KEYS = {"values", "min", "max", "num", "distribution", "mean", "std"}


@dataclass(frozen=True)
class Case:
    index: int  # position in the enumeration
    id: str  # stable hash of the values (see module doc)
    values: dict  # {"plant.NAME": value, ...} swept values
    controller: str  # the controller's label (cosim.controllers: a shipped name or a modelIdentifier)


@dataclass
class Sweep:
    controllers: list[str]  # labels (cosim.controllers); one, or several: a sweep dimension
    stop_time: float
    step: float
    mode: str
    seed: int
    samples: int | None
    warm_start_until: float | None
    fixed: dict[str, object]  # {"plant.NAME": value}
    parameters: dict[str, dict]  # {"plant.NAME": spec}, file order
    source: str = "<dict>"
    dist: Path = Path("dist")
    plant_dist: Path | None = None  # the plant's folder when not `dist` (mixed pairs)
    sensors: bool = False  # plant -> Sensors (dist/Sensors.fmu) -> controller
    plant_interface: str = "cs"  # "me": the plant's Model Exchange interface under CVode
    me_tolerance: float | None = None  # CVode's relative tolerance (None: cosim.me's default)
    #: controller -> {"plant.NAME" | "controller.NAME": ScalarVariable} of every fixed or swept name
    variables_of: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: label -> FMU of each controller given by path (the shipped ones are in `dist`)
    controller_files: dict[str, Path] = field(default_factory=dict)

    @property
    def names(self) -> list[str]:
        return list(self.parameters)

    @property
    def variables(self) -> dict[str, object]:
        """The declarations of the first controller (names, types and units agree for all)."""
        return self.variables_of[self.controllers[0]]

    def fmu_paths(self) -> dict[str, Path]:
        """key -> .fmu path of the plant, of every controller (its label) and of the Sensors FMU."""
        return fmu_paths(self.dist, self.controller_specs(), self.plant_dist, self.sensors)

    def controller_specs(self) -> list[str]:
        """The controllers as cosim.controllers specs: shipped names, LABEL=PATH for the others."""
        return [f"{c}={self.controller_files[c]}" if c in self.controller_files else c for c in self.controllers]

    # ---- warm start eligibility ----

    @property
    def me_rtol(self) -> float:
        """CVode's relative tolerance of an ME plant (the default when none is given)."""
        return DEFAULT_RELATIVE_TOLERANCE if self.me_tolerance is None else float(self.me_tolerance)

    def set_plant_interface(self, interface: str, me_tolerance: float | None = None) -> None:
        """The plant's interface ("cs" or "me", checked against the plant FMU); the case ids
        follow it (module doc)."""
        check_plant_interface(interface)
        if interface == "me":
            check_model_exchange(load_fmu(self.fmu_paths()[PLANT]), "plant")
        self.plant_interface = interface
        if me_tolerance is not None:
            if not 0.0 < me_tolerance < 1.0:
                raise ConfigError(f"{self.source}: me_tolerance must be in (0, 1), got {me_tolerance}")
            self.me_tolerance = me_tolerance

    def warm_start_problem(self) -> str | None:
        """None when every case may start from the common prefix state; else the reason why not.

        Valid only if nothing a case changes acts before the prefix end: every swept variable
        must be a *tunable* parameter, and the prefix must end before the plant's arm_t0 (the
        arm parameters are tunable only until arm_t0)."""
        if self.warm_start_until is None:
            return "no warm_start_until"
        bad = sorted(
            {
                (n, v.causality, v.variability)
                for variables in self.variables_of.values()
                for n, v in variables.items()
                if n in self.parameters and v.variability != "tunable"
            }
        )
        if bad:
            kinds = ", ".join(f"{n} ({causality}, {variability})" for n, causality, variability in bad)
            return f"swept variables that are not tunable parameters: {kinds}"
        arm_t0: Any = self.fixed.get("plant.arm_t0", _start(self.variables.get("plant.arm_t0")))
        if arm_t0 is not None and not self.warm_start_until < float(arm_t0):
            return f"warm_start_until = {self.warm_start_until} is not before plant.arm_t0 = {arm_t0}"
        return None

    # ---- enumeration ----

    def cases(self) -> list[Case]:
        combos: list[tuple[str, dict]] = []
        if self.mode == "grid":
            axes = [_grid_values(n, s) for n, s in self.parameters.items()]
            for controller in self.controllers:
                for combo in itertools.product(*axes):
                    combos.append((controller, dict(zip(self.parameters, combo))))
        else:
            rng = np.random.Generator(np.random.PCG64(self.seed))
            for _ in range(self.samples or 0):
                controller = self.controllers[0]
                if len(self.controllers) > 1:
                    controller = self.controllers[int(rng.integers(len(self.controllers)))]
                d = {}
                for n, s in self.parameters.items():
                    if "values" in s:
                        d[n] = s["values"][int(rng.integers(len(s["values"])))]
                    elif s.get("distribution", "uniform") == "normal":
                        d[n] = float(rng.normal(s["mean"], s["std"]))
                    else:
                        d[n] = float(rng.uniform(s["min"], s["max"]))
                combos.append((controller, d))
        out: list[Case] = []
        seen: set[str] = set()
        for controller, d in combos:
            d = {n: _typed(self.variables[n], v) for n, v in d.items()}
            cid = self.case_id(controller, d)
            if cid in seen:  # duplicate grid values or random draws: run once
                continue
            seen.add(cid)
            out.append(Case(len(out), cid, d, controller))
        return out

    def case_id(self, controller: str, values: dict) -> str:
        doc = {
            "controller": controller,
            "stop_time": repr(float(self.stop_time)),
            "step": repr(float(self.step)),
            "fixed": {k: _canon(v) for k, v in sorted(self.fixed.items())},
            "parameters": {k: _canon(v) for k, v in sorted(values.items())},
            **({"sensors": True} if self.sensors else {}),  # absent otherwise: earlier ids stay
            **({"plant_interface": "me", "me_tolerance": repr(self.me_rtol)} if self.plant_interface == "me" else {}),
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
    """The swept value as the variable's Python type (ranges: check_case_values)."""
    kind = value_kind(var)
    if kind == "real":
        return float(v)
    if kind == "integer":
        return int(v)
    if kind == "boolean":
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


def split_name(name: str, where: str, sensors: bool = True) -> tuple[str, str]:
    role, dot, var = name.partition(".")
    if not dot or role not in ROLES or not var:
        raise ConfigError(f"{where}: {name!r} must be plant.NAME, controller.NAME or sensors.NAME")
    if role == "sensors" and not sensors:
        raise ConfigError(f"{where}: {name!r} needs the Sensors FMU: add sensors = true to [sweep]")
    return role, var


def load(
    path: str | os.PathLike, dist: str | os.PathLike = "dist", plant_dist: str | os.PathLike | None = None
) -> Sweep:
    path = Path(path)
    return from_dict(read_toml(path, "sweep file"), dist=dist, source=str(path), plant_dist=plant_dist)


def from_dict(
    doc: dict, dist: str | os.PathLike = "dist", source: str = "<dict>", plant_dist: str | os.PathLike | None = None
) -> Sweep:
    """Checks a parsed sweep document against the modelDescriptions (ConfigError on anything bad)."""
    p = source
    unknown = set(doc) - {"sweep", "parameters", "fixed"}
    if unknown:
        k = sorted(unknown)[0]
        raise ConfigError(
            f"{p}: " + unknown_name_message("table", k, "the sweep file", ["sweep", "parameters", "fixed"])
        )
    sw = doc.get("sweep")
    if not isinstance(sw, dict):
        raise ConfigError(f"{p}: missing [sweep] table")
    unknown = set(sw) - _SWEEP_KEYS
    if unknown:
        k = sorted(unknown)[0]
        raise ConfigError(f"{p}: " + unknown_name_message("key", k, "[sweep]", sorted(_SWEEP_KEYS)))
    specs = sw.get("controller", "Foftsmc")
    specs = specs if isinstance(specs, list) else [specs]
    if not specs or not all(isinstance(c, str) for c in specs) or len(set(specs)) != len(specs):
        raise ConfigError(
            f"{p}: [sweep] controller must be a name or FMU path, or a list of distinct ones, got {sw['controller']!r}"
        )
    here = Path(source).parent if source != "<dict>" else Path(".")
    try:
        chosen = registry.resolve_all([_relative_to(c, here) for c in specs], dist)
    except ConfigError as e:
        raise ConfigError(f"{p}: [sweep] controller: {e}") from None
    controllers = [c.key for c in chosen]
    controller_files = {c.key: c.path.resolve() for c in chosen if c.shipped is None}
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
    if mode == "random" and (isinstance(samples, bool) or not isinstance(samples, int) or samples < 1):
        raise ConfigError(f'{p}: [sweep] mode = "random" needs samples = N (N >= 1), got {samples!r}')
    sensors = sw.get("sensors", False)
    if not isinstance(sensors, bool):
        raise ConfigError(f"{p}: [sweep] sensors must be true or false, got {sensors!r}")
    warm = sw.get("warm_start_until")
    if warm is not None:
        warm = _num(p, "[sweep]", "warm_start_until", warm)
        k = round(warm / step)
        if not 0 < warm < stop_time or abs(k * step - warm) > 1e-9 * max(1.0, warm):
            raise ConfigError(f"{p}: [sweep] warm_start_until = {warm} must be a multiple of step in (0, stop_time)")

    dist = Path(dist)
    plant_dist = Path(plant_dist) if plant_dist is not None else None
    files = {}
    specs = [f"{k}={controller_files[k]}" if k in controller_files else k for k in controllers]
    for m, fmu in fmu_paths(dist, specs, plant_dist, sensors).items():
        if not fmu.is_file():
            flag = "--plant-dist" if m == PLANT and plant_dist is not None else "--dist"
            raise ConfigError(
                f"FMU not found: {fmu} ({flag} names the folder of the .fmu files: dist for "
                "FMI 2.0, dist/fmi3 for FMI 3.0; build them with: cargo run --release -p fmu-pack -- build)"
            )
        files[m] = load_fmu(fmu)
    variables_of: dict[str, dict[str, Any]] = {c: {} for c in controllers}

    def resolve(name: str, where: str):
        """The declaration of `name` (in every controller for controller.NAME; same type)."""
        role, var = split_name(name, where, sensors)
        for c in controllers:
            f = files[PLANT if role == "plant" else SENSORS if role == "sensors" else c]
            variables_of[c][name] = check_settable(f, var, f"{role} ({f.model_identifier})")
        types = {variables_of[c][name].type for c in controllers}
        if len(types) > 1:
            raise ConfigError(f"{where}: {name} has different types in {', '.join(controllers)}")
        return variables_of[controllers[0]][name]

    fixed_doc = doc.get("fixed", {})
    if not isinstance(fixed_doc, dict):
        raise ConfigError(f'{p}: [fixed] must be a table of "plant.NAME" = value')
    fixed = {}
    for name, value in fixed_doc.items():
        if isinstance(value, dict):
            raise ConfigError(f'{p}: [fixed] {name!r}: write the name quoted: "{name}.{next(iter(value))}" = ...')
        var = resolve(name, f"{p}: [fixed]")
        fixed[name] = _typed(var, coerce_value(var, value, split_name(name, p)[0]))  # ranges: per controller below

    params_doc = doc.get("parameters")
    if not isinstance(params_doc, dict) or not params_doc:
        raise ConfigError(f'{p}: no [parameters."plant.NAME"] table: nothing to sweep')
    parameters: dict[str, dict] = {}
    for name, spec in params_doc.items():
        if (
            isinstance(spec, dict)
            and spec
            and all(isinstance(s, dict) for s in spec.values())
            and not (set(spec) & _PARAM_KEYS)
        ):
            raise ConfigError(
                f'{p}: [parameters.{name}...]: quote the full name, e.g. [parameters."{name}.{next(iter(spec))}"]'
            )
        where = f'{p}: [parameters."{name}"]'
        if not isinstance(spec, dict):
            raise ConfigError(f"{where} must be a table (values = [...], or min/max, or distribution)")
        var = resolve(name, where)
        if name in fixed:
            raise ConfigError(f"{where}: {name} is also in [fixed]")
        bad = set(spec) - _PARAM_KEYS
        if bad:
            raise ConfigError(
                f"{where}: " + unknown_name_message("key", sorted(bad)[0], "a parameter table", sorted(_PARAM_KEYS))
            )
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
                kind = value_kind(var)
                if kind == "real":
                    _num(p, where, "values", v)
                elif kind == "integer" and (isinstance(v, bool) or not isinstance(v, int)):
                    raise ConfigError(f"{where}: {var.type} values must be integers, got {v!r}")
                elif kind == "boolean" and not isinstance(v, bool):
                    raise ConfigError(f"{where}: Boolean values must be true/false, got {v!r}")
        else:
            if value_kind(var) != "real":
                raise ConfigError(f"{where}: {var.type} variables are swept with values = [...] only")
            dist_kind = spec.get("distribution", "uniform")
            if dist_kind == "normal":
                if set(spec) - {"distribution", "mean", "std"} or not {"mean", "std"} <= set(spec):
                    raise ConfigError(f'{where}: distribution = "normal" takes mean and std (only)')
                if mode != "random":
                    raise ConfigError(f'{where}: distribution = "normal" needs mode = "random"')
                spec["mean"] = _num(p, where, "mean", spec["mean"])
                spec["std"] = _num(p, where, "std", spec["std"])
                if spec["std"] < 0:
                    raise ConfigError(f"{where}: std must be >= 0")
            elif dist_kind == "uniform":
                if not {"min", "max"} <= set(spec):
                    raise ConfigError(f'{where}: give values = [...], or min and max, or distribution = "normal"')
                spec["min"] = _num(p, where, "min", spec["min"])
                spec["max"] = _num(p, where, "max", spec["max"])
                if spec["max"] < spec["min"]:
                    raise ConfigError(f"{where}: max < min")
                if mode == "grid":
                    num = spec.get("num")
                    if isinstance(num, bool) or not isinstance(num, int) or num < 1:
                        raise ConfigError(f'{where}: mode = "grid" with min/max needs num = N (N >= 1)')
                elif "num" in spec:
                    raise ConfigError(f'{where}: num is for mode = "grid"')
            else:
                raise ConfigError(f'{where}: distribution must be "uniform" or "normal", got {dist_kind!r}')
        parameters[name] = spec
    sweep = Sweep(
        controllers,
        stop_time,
        step,
        mode,
        seed,
        samples if mode == "random" else None,
        warm,
        fixed,
        parameters,
        source=p,
        dist=dist,
        plant_dist=plant_dist,
        sensors=sensors,
        variables_of=variables_of,
        controller_files=controller_files,
    )
    interface = sw.get("plant_interface", "cs")
    me_tolerance = sw.get("me_tolerance")
    if me_tolerance is not None:
        me_tolerance = _num(p, "[sweep]", "me_tolerance", me_tolerance)
    if interface != "cs" or me_tolerance is not None:
        try:
            sweep.set_plant_interface(str(interface), me_tolerance)
        except ConfigError as e:
            raise ConfigError(f"{p}: [sweep] plant_interface: {e}") from None
    for c in controllers:
        check_case_values(sweep, c, {})
    for case in sweep.cases():
        try:
            check_case_values(sweep, case.controller, case.values)
        except ConfigError as e:
            raise ConfigError(
                f"{p}: case {case.index} ({case.controller}, "
                f"{', '.join(f'{n} = {v!r}' for n, v in case.values.items())}): {e}"
            ) from None
    return sweep


def _relative_to(spec: str, folder: Path) -> str:
    """A controller spec whose FMU path is relative, taken relative to `folder` (the sweep file's)."""
    label, eq, path = spec.rpartition("=")
    if registry.shipped(spec) is not None or not (eq or spec.endswith(".fmu") or "/" in spec):
        return spec
    p = Path(path if eq else spec)
    p = p if p.is_absolute() else folder / p
    return f"{label}={p}" if eq else str(p)


def check_case_values(sweep: Sweep, controller: str, values: dict) -> dict[str, dict[str, object]]:
    """{role: {NAME: value}} of a case of `controller` (fixed + swept), typed and range-checked
    against that controller's and the plant's declarations (ConfigError)."""
    out: dict[str, dict[str, object]] = {"plant": {}, "controller": {}, **({"sensors": {}} if sweep.sensors else {})}
    for name, value in {**sweep.fixed, **values}.items():
        role, var = split_name(name, sweep.source)
        out[role][var] = coerce_value(sweep.variables_of[controller][name], value, role)
    return out
