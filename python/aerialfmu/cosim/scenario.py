"""The paper's scenario (section 4.1): plant `AerialManipulator` + one controller FMU.

Take-off from the origin to hover at z = -1 m (the controllers' built-in 5 s C3 reference),
arm motion by eq. (26) from t = 10 s (the plant's defaults), t in [0, 40] s, h = 1 ms,
Gauss-Seidel with the controller stepped first (see master.py).

Start values are addressed by role: ``plant.NAME`` for the plant, ``controller.NAME`` for
every selected controller that declares NAME (an error if none does), or
``<modelIdentifier>.NAME`` (``Foftsmc.h1_x``) for one controller only.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .errors import ConfigError, read_toml, unknown_name_message
from .master import ALGORITHMS, CoSimulation, Connection, Result, check_settable, coerce_value, is_real, load_fmu

PLANT = "AerialManipulator"
CONTROLLERS = ("Foftsmc", "Ftsmc", "Pid")
ROLES = ("plant", "controller")
STOP_TIME = 40.0
STEP = 1e-3
DISTURBANCE_START = 10.0

PLANT_OUTPUTS = [
    "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r",
    "q1", "q2", "q3", "q4", "F_cd_x", "F_cd_y", "F_cd_z", "tau_cd_x", "tau_cd_y", "tau_cd_z",
    "r_oc_x", "r_oc_y", "r_oc_z",
]
CONTROLLER_COMMANDS = ["F", "tau_x", "tau_y", "tau_z"]
CONTROLLER_REFERENCE = ["x_r", "y_r", "z_r", "psi_r"]
#: The columns of the committed reference CSVs (tests/reference/<controller>.csv).
REFERENCE_COLUMNS = PLANT_OUTPUTS + CONTROLLER_COMMANDS + CONTROLLER_REFERENCE
REFERENCE_EVERY = 0.05  # s


@dataclass
class Settings:
    """Start values by target ('plant', 'controller' or a controller's modelIdentifier),
    connections and master options, merged from a TOML file and the command line."""

    values: dict[str, dict[str, object]] = field(default_factory=dict)
    connections: list[str] = field(default_factory=list)
    auto_connect: bool = True
    algorithm: str = "gauss-seidel"
    master: dict[str, object] = field(default_factory=dict)

    def add(self, target: str, name: str, value: object) -> None:
        self.values.setdefault(target, {})[name] = value


def parse_set(items: Iterable[str], settings: Settings | None = None) -> Settings:
    """Parses ``--set target.name=value`` items (later ones win)."""
    settings = settings or Settings()
    for item in items:
        lhs, eq, value = item.partition("=")
        target, dot, name = lhs.strip().partition(".")
        if not eq or not dot or not target or not name:
            raise ConfigError(f"--set {item!r}: expected TARGET.NAME=VALUE, e.g. plant.arm_t0=12 or controller.h1_x=0.05")
        if value.strip() == "":
            raise ConfigError(f"--set {item!r}: empty value")
        settings.add(target, name.strip(), value.strip())
    return settings


_MASTER_KEYS = {"stop_time", "step", "record_every", "algorithm", "connections", "auto_connect"}


def load_config(path: str | os.PathLike, settings: Settings | None = None) -> Settings:
    """Reads a TOML file::

        [plant]                # start values of the plant
        arm_t0 = 12.0
        [controller]           # every selected controller that declares the name
        takeoff_duration = 4.0
        [Foftsmc]              # one controller only
        h1_x = 0.05
        [master]               # optional: stop_time, step, record_every, algorithm,
        step = 1e-3            #   connections = ["src.var->dst.var", ...], auto_connect
    """
    settings = settings or Settings()
    path = Path(path)
    doc = read_toml(path, "config file")
    for table, body in doc.items():
        if not isinstance(body, dict):
            raise ConfigError(f"{path}: top-level key {table!r} must be a table ([plant], [controller], [master], ...)")
        if table == "master":
            unknown = set(body) - _MASTER_KEYS
            if unknown:
                k = sorted(unknown)[0]
                raise ConfigError(f"{path}: " + unknown_name_message("key", k, "[master]", sorted(_MASTER_KEYS)))
            settings.master.update(body)
            if "connections" in body:
                if not isinstance(body["connections"], list) or not all(isinstance(c, str) for c in body["connections"]):
                    raise ConfigError(f"{path}: [master] connections must be a list of 'src.var->dst.var' strings")
                settings.connections += body["connections"]
            if "auto_connect" in body:
                settings.auto_connect = bool(body["auto_connect"])
            if "algorithm" in body:
                settings.algorithm = str(body["algorithm"])
            continue
        for name, value in body.items():
            if isinstance(value, (dict, list)):
                raise ConfigError(f"{path}: [{table}] {name} must be a scalar value, not {type(value).__name__}")
            settings.add(table, name, value)
    return settings


def fmu_paths(dist: str | os.PathLike, controllers: Sequence[str],
              plant_dist: str | os.PathLike | None = None) -> dict[str, Path]:
    """{modelIdentifier: path} of the plant and the controllers: the controllers in `dist`, the
    plant in `plant_dist` (default: `dist`). `dist` holds the FMI 2.0 FMUs, `dist/fmi3` the FMI
    3.0 ones; a plant folder of the other version makes a mixed pair. An unknown controller
    name is a ConfigError, a missing file a CosimError (from load_fmu later)."""
    dist = Path(dist)
    plant = Path(plant_dist) if plant_dist is not None else dist
    for c in controllers:
        if c not in CONTROLLERS:
            raise ConfigError(unknown_name_message("controller", c, "this scenario", CONTROLLERS))
    return {PLANT: plant / f"{PLANT}.fmu", **{c: dist / f"{c}.fmu" for c in controllers}}


def resolve_start_values(settings: Settings, paths: Mapping[str, Path]) -> dict[str, dict[str, dict[str, object]]]:
    """{controller: {role: {name: value}}}: the start values of each run, checked against the
    modelDescriptions (ConfigError on unknown targets/names, non-numeric values)."""
    controllers = [k for k in paths if k != PLANT]
    files = {k: load_fmu(p) for k, p in paths.items()}
    runs: dict[str, dict[str, dict[str, object]]] = {c: {"plant": {}, "controller": {}} for c in controllers}
    targets = list(ROLES) + list(CONTROLLERS) + ["master"]
    for target, values in settings.values.items():
        if target == "plant" or target == PLANT:
            for name, value in values.items():
                var = check_settable(files[PLANT], name, f"plant ({PLANT})")
                v = coerce_value(var, value, "plant")
                for c in controllers:
                    runs[c]["plant"][name] = v
        elif target == "controller":
            for name, value in values.items():
                having = [c for c in controllers if name in files[c].variables]
                if not having:
                    pool = sorted({v.name for c in controllers for v in files[c].model_description.modelVariables
                                   if v.causality in ("parameter", "input")})
                    raise ConfigError(unknown_name_message(
                        "variable", name, f"controller ({', '.join(controllers)})", pool))
                for c in having:
                    var = check_settable(files[c], name, f"controller ({c})")
                    runs[c]["controller"][name] = coerce_value(var, value, f"controller ({c})")
                missing = [c for c in controllers if c not in having]
                if missing:
                    print(f"cosim: note: controller.{name} does not exist in {', '.join(missing)}: not set there",
                          file=sys.stderr)
        elif target in CONTROLLERS:
            if target not in controllers:
                print(f"cosim: note: settings for {target} ignored: it is not among the selected controllers",
                      file=sys.stderr)
                for name, value in values.items():  # still check them if the file exists
                    p = Path(paths[PLANT]).with_name(f"{target}.fmu")
                    if p.is_file():
                        f = load_fmu(p)
                        coerce_value(check_settable(f, name, target), value, target)
                continue
            for name, value in values.items():
                var = check_settable(files[target], name, target)
                runs[target]["controller"][name] = coerce_value(var, value, target)
        else:
            raise ConfigError(unknown_name_message("target", target, "--set/--config", targets))
    return runs


def build(
    controller: str,
    paths: Mapping[str, Path],
    start_values: Mapping[str, Mapping[str, object]] | None = None,
    connections: Sequence[str | Connection] = (),
    auto_connect: bool = True,
    algorithm: str = "gauss-seidel",
    record: Sequence[str] | None = None,
) -> CoSimulation:
    """The co-simulation of `controller` with the plant, stepped controller first."""
    if algorithm not in ALGORITHMS:
        raise ConfigError(f"unknown algorithm {algorithm!r}; expected one of {', '.join(ALGORITHMS)}")
    if record is None:
        record = [f"plant.{n}" for n in PLANT_OUTPUTS] + [
            f"controller.{v.name}" for v in load_fmu(paths[controller]).model_description.modelVariables
            if v.causality == "output" and is_real(v)
        ]
    return CoSimulation(
        {"controller": paths[controller], "plant": paths[PLANT]},
        connections=connections,
        auto_connect=auto_connect,
        algorithm=algorithm,
        order=["controller", "plant"],
        start_values=start_values or {},
        record=record,
    )


def run(
    controller: str,
    dist: str | os.PathLike = "dist",
    stop_time: float = STOP_TIME,
    step: float = STEP,
    record_every: int = 1,
    settings: Settings | None = None,
    progress: Callable[[float, float], None] | None = None,
    record: Sequence[str] | None = None,
    plant_dist: str | os.PathLike | None = None,
) -> Result:
    """One run of the scenario (convenience for tests and notebooks). `dist`: the folder of the
    FMUs (dist/fmi3 for FMI 3.0); `plant_dist`: the plant's, when not `dist` (a mixed pair)."""
    settings = settings or Settings()
    paths = fmu_paths(dist, [controller], plant_dist)
    values = resolve_start_values(settings, paths)[controller]
    sim = build(controller, paths, values, settings.connections, settings.auto_connect, settings.algorithm, record)
    result = sim.run(stop_time, step, record_every=record_every, progress=progress, instance_prefix=f"{controller}.")
    result.info["controller"] = controller
    return result
