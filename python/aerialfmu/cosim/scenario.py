"""The paper's scenario (section 4.1): plant `AerialManipulator` + one controller FMU.

Take-off from the origin to hover at z = -1 m (the controllers' built-in 5 s C3 reference),
arm motion by eq. (26) from t = 10 s (the plant's defaults), t in [0, 40] s, h = 1 ms,
Gauss-Seidel with the controller stepped first (see cosim.plan).

Controllers are chosen by name (the shipped ones) or by FMU path, from any exporter
(cosim.controllers); each is keyed by its label after that.

The reference every run is scored against is the scenario's (cosim.reference), set with
``reference.NAME`` (``reference.duration=4``). The shipped controllers carry their own copy of
it (parameters ``takeoff_*``): the scenario sets those from its reference, so
that they track what they are scored against, unless the user sets them on purpose (a note on
stderr then names both values).

Start values are addressed by role: ``plant.NAME`` for the plant, ``controller.NAME`` for
every selected controller that declares NAME (an error if none does), or
``<label>.NAME`` (``Foftsmc.h1_x``) for one controller only; ``sensors.NAME`` for the
Sensors FMU, which is only there when asked for (``sensors=True``, CLI ``--sensors``).

With the Sensors FMU (``<dist>/Sensors.fmu``) the loop is plant -> Sensors -> controller, wired
by the naming scheme of aerialfmu.cosim.sensors (the connections of ``sensors_connections``, in
place of the automatic ones) and stepped sensors, controller, plant: the loop of
``fmu-master run --sensors`` and of the study, bit for bit.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from aerialfmu.errors import ConfigError, read_toml, unknown_name_message
from aerialfmu.fmu import is_real, load_fmu

from . import controllers as registry
from .master import CoSimulation
from .plan import ALGORITHMS
from .reference import COLUMNS as REFERENCE_NAMES
from .reference import PAPER, TakeoffReference
from .result import Result
from .sensors import SENSORS, SENSORS_ORDER, sensors_connections
from .values import Connection, check_settable, coerce_value

PLANT = "AerialManipulator"
CONTROLLERS = registry.NAMES
ROLES = ("plant", "controller", "sensors")
STOP_TIME = 40.0
STEP = 1e-3
DISTURBANCE_START = 10.0

PLANT_OUTPUTS = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "phi",
    "theta",
    "psi",
    "p",
    "q",
    "r",
    "q1",
    "q2",
    "q3",
    "q4",
    "F_cd_x",
    "F_cd_y",
    "F_cd_z",
    "tau_cd_x",
    "tau_cd_y",
    "tau_cd_z",
    "r_oc_x",
    "r_oc_y",
    "r_oc_z",
]
CONTROLLER_COMMANDS = ["F", "tau_x", "tau_y", "tau_z"]
#: The reference the shipped controllers publish (their copy of cosim.reference's).
CONTROLLER_REFERENCE = list(REFERENCE_NAMES)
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
    plant_interface: str = "cs"  # PLANT_INTERFACES
    me_tolerance: float | None = None  # CVode's relative tolerance of an ME plant (None: default)

    def add(self, target: str, name: str, value: object) -> None:
        self.values.setdefault(target, {})[name] = value

    @property
    def reference(self) -> TakeoffReference:
        """The scenario's reference: the paper's, with the ``reference.NAME`` settings."""
        return PAPER.with_settings(self.values.get("reference", {}))


def parse_set(items: Iterable[str], settings: Settings | None = None) -> Settings:
    """Parses ``--set target.name=value`` items (later ones win)."""
    settings = settings or Settings()
    for item in items:
        lhs, eq, value = item.partition("=")
        target, dot, name = lhs.strip().partition(".")
        if not eq or not dot or not target or not name:
            raise ConfigError(
                f"--set {item!r}: expected TARGET.NAME=VALUE, e.g. plant.arm_t0=12 or controller.h1_x=0.05"
            )
        if value.strip() == "":
            raise ConfigError(f"--set {item!r}: empty value")
        settings.add(target, name.strip(), value.strip())
    return settings


_MASTER_KEYS = {
    "stop_time",
    "step",
    "record_every",
    "algorithm",
    "connections",
    "auto_connect",
    "plant_interface",
    "me_tolerance",
}
#: How the plant is hosted: "cs" its Co-Simulation interface (fmi2DoStep: the plant's own RK4),
#: "me" its Model Exchange interface integrated by CVode between communication points (cosim.me).
PLANT_INTERFACES = ("cs", "me")


def check_plant_interface(interface: str) -> str:
    if interface not in PLANT_INTERFACES:
        raise ConfigError(f"unknown plant interface {interface!r}; expected one of {', '.join(PLANT_INTERFACES)}")
    return interface


def load_config(path: str | os.PathLike, settings: Settings | None = None) -> Settings:
    """Reads a TOML file::

    [plant]                # start values of the plant
    arm_t0 = 12.0
    [controller]           # every selected controller that declares the name
    takeoff_duration = 4.0
    [Foftsmc]              # one controller only (its label)
    h1_x = 0.05
    [reference]            # the scenario's reference (cosim.reference)
    duration = 4.0
    [sensors]              # the Sensors FMU (only with --sensors / sensors=True)
    sigma_position = 5e-4
    [master]               # optional: stop_time, step, record_every, algorithm,
    step = 1e-3            #   connections = ["src.var->dst.var", ...], auto_connect,
    plant_interface = "me" #   plant_interface ("cs" or "me"), me_tolerance (CVode's rtol)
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
                if not isinstance(body["connections"], list) or not all(
                    isinstance(c, str) for c in body["connections"]
                ):
                    raise ConfigError(f"{path}: [master] connections must be a list of 'src.var->dst.var' strings")
                settings.connections += body["connections"]
            if "auto_connect" in body:
                settings.auto_connect = bool(body["auto_connect"])
            if "algorithm" in body:
                settings.algorithm = str(body["algorithm"])
            if "plant_interface" in body:
                settings.plant_interface = check_plant_interface(str(body["plant_interface"]))
            if "me_tolerance" in body:
                try:
                    settings.me_tolerance = float(body["me_tolerance"])
                except (TypeError, ValueError):
                    raise ConfigError(f"{path}: [master] me_tolerance must be a number") from None
            continue
        for name, value in body.items():
            if isinstance(value, (dict, list)):
                raise ConfigError(f"{path}: [{table}] {name} must be a scalar value, not {type(value).__name__}")
            settings.add(table, name, value)
    return settings


def fmu_paths(
    dist: str | os.PathLike,
    controllers: Sequence[str],
    plant_dist: str | os.PathLike | None = None,
    sensors: bool = False,
) -> dict[str, Path]:
    """{key: path} of the plant (key PLANT), the controllers (key: their label) and, with
    `sensors`, of the Sensors FMU (key SENSORS). `controllers`: names of shipped controllers
    (in `dist`) or FMU paths (cosim.controllers.resolve). The plant is in `plant_dist`
    (default: `dist`). `dist` holds the FMI 2.0 FMUs, `dist/fmi3` the FMI 3.0 ones; a plant
    folder of the other version makes a mixed pair. An unknown controller is a ConfigError, a
    missing shipped FMU a CosimError (from load_fmu later)."""
    dist = Path(dist)
    plant = Path(plant_dist) if plant_dist is not None else dist
    chosen = registry.resolve_all(controllers, dist)
    for c in chosen:
        if c.key in (PLANT, SENSORS, *ROLES, "reference", "master"):
            raise ConfigError(f"controller label {c.key!r} is reserved: give the FMU with LABEL=PATH")
    paths = {PLANT: plant / f"{PLANT}.fmu", **{c.key: c.path for c in chosen}}
    if sensors:
        paths[SENSORS] = dist / f"{SENSORS}.fmu"
    return paths


def resolve_start_values(settings: Settings, paths: Mapping[str, Path]) -> dict[str, dict[str, dict[str, object]]]:
    """{controller: {role: {name: value}}}: the start values of each run, checked against the
    modelDescriptions (ConfigError on unknown targets/names, non-numeric values). Roles: plant,
    controller, and sensors when `paths` holds the Sensors FMU (fmu_paths(..., sensors=True));
    sensors.NAME without it is a ConfigError."""
    controllers = [k for k in paths if k not in (PLANT, SENSORS)]
    files = {k: load_fmu(p) for k, p in paths.items()}
    roles = ("plant", "controller", "sensors") if SENSORS in paths else ("plant", "controller")
    runs: dict[str, dict[str, dict[str, object]]] = {c: {r: {} for r in roles} for c in controllers}
    targets = list(ROLES) + sorted(set(controllers) | set(CONTROLLERS)) + ["reference", "master"]
    reference = settings.reference  # checks the reference.NAME settings
    for target, values in settings.values.items():
        if target == "reference":
            continue
        if target in ("sensors", SENSORS):
            if SENSORS not in paths:
                first = next(iter(values), "NAME")
                raise ConfigError(
                    f"sensors.{first} is set (--set sensors.NAME=VALUE or a [sensors] table) but the "
                    f"Sensors FMU is not in the loop: add --sensors (API: sensors=True)"
                )
            for name, value in values.items():
                var = check_settable(files[SENSORS], name, f"sensors ({SENSORS})")
                v = coerce_value(var, value, "sensors")
                for c in controllers:
                    runs[c]["sensors"][name] = v
        elif target == "plant" or target == PLANT:
            for name, value in values.items():
                var = check_settable(files[PLANT], name, f"plant ({PLANT})")
                v = coerce_value(var, value, "plant")
                for c in controllers:
                    runs[c]["plant"][name] = v
        elif target == "controller":
            for name, value in values.items():
                having = [c for c in controllers if name in files[c].variables]
                if not having:
                    pool = sorted(
                        {
                            v.name
                            for c in controllers
                            for v in files[c].model_description.modelVariables
                            if v.causality in ("parameter", "input")
                        }
                    )
                    raise ConfigError(
                        unknown_name_message("variable", name, f"controller ({', '.join(controllers)})", pool)
                    )
                for c in having:
                    var = check_settable(files[c], name, f"controller ({c})")
                    runs[c]["controller"][name] = coerce_value(var, value, f"controller ({c})")
                missing = [c for c in controllers if c not in having]
                if missing:
                    print(
                        f"cosim: note: controller.{name} does not exist in {', '.join(missing)}: not set there",
                        file=sys.stderr,
                    )
        elif target in controllers or target in CONTROLLERS:
            if target not in controllers:
                print(
                    f"cosim: note: settings for {target} ignored: it is not among the selected controllers",
                    file=sys.stderr,
                )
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
    plant_values = dict(runs[controllers[0]]["plant"]) if controllers else {}
    plant_model = plant_knowledge(files[PLANT], plant_values)
    for c in controllers:
        if registry.shipped(files[c].model_description.coSimulation.modelIdentifier) is not None:
            # Their model of the scenario: its reference (scored against it) and the plant.
            values = runs[c]["controller"]
            _follow(c, files[c], reference.controller_parameters(), "the scenario's reference", values, True)
            _follow(c, files[c], plant_model.values, "the plant's parameters", values, plant_model.changed)
        if plant_model.changed and "F" not in runs[c]["plant"]:
            runs[c]["plant"]["F"] = plant_model.hover_thrust  # the start thrust follows the mass
    return runs


@dataclass(frozen=True)
class PlantKnowledge:
    """What a model-based controller knows of the plant, from the plant's parameters: the total
    mass m_UAM (the UAV's m_b and the four link masses), gravity and the UAV's inertia diagonal;
    `changed` when the user set any of the parameters they come from."""

    values: dict[str, float]
    hover_thrust: float
    changed: bool


#: Controller parameter -> the plant parameters it is computed from (the shipped controllers).
PLANT_SOURCES = {
    "mass": ("m_b", "link1_mass", "link2_mass", "link3_mass", "link4_mass"),
    "gravity": ("gravity",),
    "J_xx": ("J_b_xx",),
    "J_yy": ("J_b_yy",),
    "J_zz": ("J_b_zz",),
}


def plant_knowledge(plant, values: Mapping[str, object]) -> PlantKnowledge:
    def get(name: str) -> float:
        return float(values[name] if name in values else plant.variables[name].start)  # type: ignore[arg-type]

    known = {param: sum(get(n) for n in sources) for param, sources in PLANT_SOURCES.items()}
    changed = any(n in values for sources in PLANT_SOURCES.values() for n in sources)
    return PlantKnowledge(known, known["mass"] * known["gravity"], changed)


def _follow(key: str, fmu, wanted: Mapping[str, float], source: str, values: dict[str, object], apply: bool) -> None:
    """Sets the parameters `wanted` ({name: value}) that the controller `fmu` declares and the
    user did not set, when `apply`; a value the user set on purpose is kept (a mismatch study),
    with a one-line note naming both values when they differ. `source` says where the wanted
    values come from."""
    derived: list[str] = []
    for name, want in wanted.items():
        var = fmu.variables.get(name)
        if var is None:
            continue
        if name in values:
            if float(values[name]) != want:  # type: ignore[arg-type]
                print(
                    f"cosim: note: {key}.{name} = {values[name]} differs from {source} ({want:.6g}): kept as set",
                    file=sys.stderr,
                )
        elif apply and (var.start is None or float(var.start) != want):
            values[name] = want
            derived.append(f"{name} = {want:.6g}")
    if derived:
        print(f"cosim: note: {key} follows {source}: {', '.join(derived)}", file=sys.stderr)


def build(
    controller: str,
    paths: Mapping[str, Path],
    start_values: Mapping[str, Mapping[str, object]] | None = None,
    connections: Sequence[str | Connection] = (),
    auto_connect: bool = True,
    algorithm: str = "gauss-seidel",
    record: Sequence[str] | None = None,
    *,
    sensors: bool = False,
    extra_record: Sequence[str] = (),
    plant_interface: str = "cs",
    me_tolerance: float | None = None,
) -> CoSimulation:
    """The co-simulation of `controller` with the plant, stepped controller first.

    `record`: the columns (CoSimulation's `record`); default the plant outputs PLANT_OUTPUTS and
    the controller's Real outputs, under their bare names. `extra_record`: more columns, as
    "unit.NAME" (unit plant, controller or sensors), appended and named "unit.NAME" whatever
    the other columns are (so sensors.x does not rename the plant's x); one already recorded is
    not repeated.

    `sensors`: put the Sensors FMU (paths[SENSORS]) between plant and controller, stepped
    sensors, controller, plant (SENSORS_ORDER) and wired by the naming scheme
    (sensors_connections); then `auto_connect` means those connections, `connections` add to or
    replace them (by destination), and auto_connect=False keeps only `connections`.

    `plant_interface`: "cs" (the plant's fmi2DoStep) or "me" (its Model Exchange interface,
    integrated by CVode between communication points with relative tolerance `me_tolerance`,
    default cosim.me.DEFAULT_RELATIVE_TOLERANCE; see cosim.me)."""
    check_plant_interface(plant_interface)
    model_exchange = {"plant": me_tolerance} if plant_interface == "me" else None
    if algorithm not in ALGORITHMS:
        raise ConfigError(f"unknown algorithm {algorithm!r}; expected one of {', '.join(ALGORITHMS)}")
    if record is None:
        record = [f"plant.{n}" for n in PLANT_OUTPUTS] + [
            f"controller.{v.name}"
            for v in load_fmu(paths[controller]).model_description.modelVariables
            if v.causality == "output" and is_real(v)
        ]
    names = None
    if extra_record:
        record = list(record)
        names = [item.partition(".")[2] if item.partition(".")[0] in ROLES else item for item in record]
        if len(set(names)) != len(names):
            names = None  # shared names in `record` itself: the master's default naming (unit.var)
        units = ROLES if sensors else ("plant", "controller")
        for item in extra_record:
            unit, dot, name = item.partition(".")
            if not dot or unit not in units or not name:
                raise ConfigError(
                    f"record {item!r}: expected UNIT.NAME with UNIT one of {', '.join(units)}"
                    + ("" if sensors else " (sensors needs --sensors)")
                )
            if item in record:
                continue
            record.append(item)
            if names is not None:
                names.append(item)
    if sensors:
        if SENSORS not in paths:
            raise ConfigError("sensors=True needs the Sensors FMU in paths (fmu_paths(..., sensors=True))")
        files = {
            role: load_fmu(paths[k]) for role, k in (("plant", PLANT), ("sensors", SENSORS), ("controller", controller))
        }
        scheme = sensors_connections(files["plant"], files["sensors"], files["controller"]) if auto_connect else []
        by_role = {"plant": paths[PLANT], "sensors": paths[SENSORS], "controller": paths[controller]}
        sim = CoSimulation(
            {role: by_role[role] for role in SENSORS_ORDER},
            connections=list(scheme) + list(connections),
            auto_connect=False,
            algorithm=algorithm,
            order=list(SENSORS_ORDER),
            start_values=start_values or {},
            record=record,
            names=names,
            model_exchange=model_exchange,
        )
    else:
        sim = CoSimulation(
            {"controller": paths[controller], "plant": paths[PLANT]},
            connections=connections,
            auto_connect=auto_connect,
            algorithm=algorithm,
            order=["controller", "plant"],
            start_values=start_values or {},
            record=record,
            names=names,
            model_exchange=model_exchange,
        )
    check_contract(controller, sim)
    return sim


#: The plant inputs a controller must drive (docs/your-controller.md).
COMMANDS = tuple(CONTROLLER_COMMANDS)


def check_contract(label: str, sim: CoSimulation) -> None:
    """The controller contract on a wired loop (ConfigError before anything runs): every plant
    command input F, tau_x, tau_y, tau_z fed by the controller, and at least one controller
    input fed. Unfed inputs of a controller not shipped here are named in a note."""
    setup = sim.setup
    fed = {(c.dst_unit, c.dst_var): c for c in setup.connections}
    missing = [n for n in COMMANDS if ("plant", n) not in fed]
    if missing:
        raise ConfigError(
            f"controller {label} drives no plant input {', '.join(missing)}: the contract wants outputs "
            f"{', '.join(COMMANDS)} (docs/your-controller.md); declare them, or map yours with "
            f"--connect controller.NAME->plant.{missing[0]} (a [master] connections entry in a TOML file)"
        )
    fmu = setup.files["controller"]
    inputs = [v.name for v in fmu.model_description.modelVariables if v.causality == "input"]
    unfed = [n for n in inputs if ("controller", n) not in fed]
    if inputs and len(unfed) == len(inputs):
        raise ConfigError(
            f"controller {label}: none of its inputs ({', '.join(inputs[:6])}{', ...' if len(inputs) > 6 else ''}) "
            "is fed: their names are not the plant's outputs (docs/your-controller.md); map them with "
            "--connect plant.NAME->controller.INPUT"
        )
    if unfed and registry.shipped(fmu.model_description.coSimulation.modelIdentifier) is None:
        print(
            f"cosim: note: controller {label}: inputs not connected (held at their start values): " + ", ".join(unfed),
            file=sys.stderr,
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
    sensors: bool = False,
    extra_record: Sequence[str] = (),
) -> Result:
    """One run of the scenario (convenience for tests and notebooks). `controller`: a shipped
    name or an FMU path (cosim.controllers); `dist`: the folder of the shipped FMUs (dist/fmi3
    for FMI 3.0); `plant_dist`: the plant's, when not `dist` (a mixed pair); `sensors`: with
    `<dist>/Sensors.fmu` between plant and controller (its start values: ``settings`` target
    "sensors"); `extra_record`: see build. Its metrics: cosim.metrics.compute(result,
    reference=settings.reference)."""
    settings = settings or Settings()
    paths = fmu_paths(dist, [controller], plant_dist, sensors=sensors)
    key = next(k for k in paths if k not in (PLANT, SENSORS))
    values = resolve_start_values(settings, paths)[key]
    sim = build(
        key,
        paths,
        values,
        settings.connections,
        settings.auto_connect,
        settings.algorithm,
        record,
        sensors=sensors,
        extra_record=extra_record,
        plant_interface=settings.plant_interface,
        me_tolerance=settings.me_tolerance,
    )
    result = sim.run(stop_time, step, record_every=record_every, progress=progress, instance_prefix=f"{key}.")
    result.info["controller"] = key
    return result
