"""The Sensors naming scheme (docs/models.md, "The sensors"): how plant, Sensors FMU and controller
are wired, derived from the three modelDescriptions.

For every Sensors input ``NAME_true``: ``plant.NAME -> sensors.NAME_true`` and
``sensors.NAME -> controller.NAME``; every other controller input from the plant output of
the same name; the plant's inputs from the controller's outputs of the same name. The units
step in the order ``SENSORS_ORDER`` (sensors first, so the controller reads the measurement
of the same communication point). The Rust master implements the same scheme
(``fmu_master::run_with_sensors``); tests/python/test_native_engine.py checks the two agree
bit for bit.
"""

from __future__ import annotations

from aerialfmu.errors import ConfigError
from aerialfmu.fmu import is_real, load_fmu

from .master import CoSimulation

SENSORS = "Sensors"
#: The stepping order of the three units.
SENSORS_ORDER = ("sensors", "controller", "plant")
TRUE_SUFFIX = "_true"


def _is_output(fmu, name: str) -> bool:
    v = fmu.variables.get(name)
    return v is not None and v.causality == "output"


def measured_names(sensors) -> list[str]:
    """The names the Sensors FMU measures (its inputs NAME_true), sorted."""
    return sorted(
        v.name[: -len(TRUE_SUFFIX)]
        for v in sensors.model_description.modelVariables
        if v.causality == "input" and v.name.endswith(TRUE_SUFFIX)
    )


def sensors_connections(plant, sensors, controller) -> list[str]:
    """The connections ("src.var->dst.var") of plant -> Sensors -> controller, for loaded
    FMU files (aerialfmu.fmu.FmuFile). Raises ConfigError if the plant lacks a measured
    output or the Sensors FMU the output of one of its inputs."""
    measured = measured_names(sensors)
    out = []
    for n in measured:
        if not _is_output(plant, n):
            raise ConfigError(
                f"the Sensors FMU measures {n!r} (input {n}{TRUE_SUFFIX}) but the plant has no output {n!r}"
            )
        if not _is_output(sensors, n):
            raise ConfigError(f"the Sensors FMU has the input {n}{TRUE_SUFFIX} but no output {n!r}")
        out.append(f"plant.{n}->sensors.{n}{TRUE_SUFFIX}")
    for v in controller.model_description.modelVariables:
        if v.causality != "input" or not is_real(v):
            continue
        if v.name in measured:
            out.append(f"sensors.{v.name}->controller.{v.name}")
        elif _is_output(plant, v.name):
            out.append(f"plant.{v.name}->controller.{v.name}")
    for v in plant.model_description.modelVariables:
        if v.causality == "input" and is_real(v) and _is_output(controller, v.name):
            out.append(f"controller.{v.name}->plant.{v.name}")
    return out


def sensors_cosimulation(plant, sensors, controller, **options):
    """The FMPy master (aerialfmu.cosim.master.CoSimulation) on plant -> Sensors -> controller:
    the three FMU paths, stepped in SENSORS_ORDER, wired by the naming scheme only (no automatic
    connections); `options` are CoSimulation's (algorithm, start_values, record)."""
    paths = {"plant": plant, "sensors": sensors, "controller": controller}
    files = {role: load_fmu(p) for role, p in paths.items()}
    return CoSimulation(
        {role: paths[role] for role in SENSORS_ORDER},
        connections=sensors_connections(files["plant"], files["sensors"], files["controller"]),
        auto_connect=False,
        **options,
    )
