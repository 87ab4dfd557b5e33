"""Packs the closed loop (plant + one controller FMU) as an SSP 1.0 archive.

    .venv/bin/python scripts/ssp_build.py Foftsmc                 # -> dist/FoftsmcLoop.ssp
    .venv/bin/python scripts/ssp_build.py Pid --dist dist --out /tmp/PidLoop.ssp
    .venv/bin/python scripts/ssp_build.py Foftsmc --dist dist/fmi3   # the FMI 3.0 FMUs -> dist/fmi3/FoftsmcLoop.ssp
    .venv/bin/python scripts/ssp_build.py Foftsmc --sensors --set sensors.sigma_position=5e-4 --set sensors.seed=7
                                                                  # -> dist/FoftsmcSensorsLoop.ssp

The archive holds

    SystemStructure.ssd             SSP 1.0 (namespace http://ssp-standard.org/SSP1/...)
    resources/AerialManipulator.fmu
    resources/<Controller>.fmu

With ``--sensors`` (``build_ssp(..., sensors=True)``) the archive also holds
``resources/Sensors.fmu`` (from DIST) and the System three Components, ``sensors``,
``controller``, ``plant`` (the stepping order of aerialfmu.cosim.sensors.SENSORS_ORDER), wired by
the Sensors naming scheme (docs/models.md, "The sensors"; the connections of
``aerialfmu.cosim.sensors.sensors_connections``): plant.NAME -> sensors.NAME_true and
sensors.NAME -> controller.NAME for every Sensors input NAME_true, the other controller inputs
from the plant, the plant inputs from the controller. ``--set sensors.NAME=VALUE`` becomes an
inline ParameterBinding of the ``sensors`` Component (SSP 1.0: ``ssd:ParameterBindings/
ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet``, one ``ssv:Parameter`` per value,
``ssv:Real`` with its unit or ``ssv:Integer``). The SSD schema of SSP 1.0 (XML Schema 1.0)
admits any content in ParameterValues (``xs:any``, lax: it has no declaration of
ssv:ParameterSet to check it against), so each inline ParameterSet is also checked against the
SSV schema (SystemStructureParameterValues.xsd), and every value against the FMU's
modelDescription (settable, type, range) before anything is written.

The FMUs may be FMI 2.0 or FMI 3.0 ones (SSP 1.0 takes any FMU; the same type
``application/x-fmu-sharedlibrary``), also a mixed pair (``--plant-dist``); the SSD is the same
for both versions (FMI 3.0 Float64 is ``ssc:Real``, its unit read from the declared type).

`SystemStructure.ssd` has one System with two Components, ``controller`` (first) and
``plant``, of type ``application/x-fmu-sharedlibrary``. Their Connectors are the connected Real
inputs and every Real output (so that a master that records connectors, like fmpy.ssp, records
them all), each with an ``ssc:Real`` type and its unit; the Units used are declared from the
FMUs' UnitDefinitions. The Connections join every controller input to the plant output of the
same name, and the plant inputs F, tau_x, tau_y, tau_z to the controller outputs of those
names. A DefaultExperiment gives 0..40 s; its Annotation (``com.opensimulationplatform``)
carries the fixed step of 1 ms for libcosim's SSP loader. The SSD is checked against fmpy's
copy of the SSP 1.0 schema before it is written.

What fmpy.ssp (0.3.32, ``fmpy.ssp.simulation.simulate_ssp``) makes of it, from its source:
it reads Components (``source``), Connectors (name and kind only: types and units are not
read), Connections (LinearTransformation parsed, not applied) and the Units; it does not read
the DefaultExperiment (stop time and step come from the call: ``stop_time`` defaults to 1 s,
``step_size`` to stop_time/100) nor ParameterBindings (only a ``parameter_set`` argument is
applied). Hence: no parameter bindings for plant and controller, and an input connector is
written only when it is connected (fmpy.ssp sets every input connector on every step, and an
unconnected one would be wired to the previous connection's source). read_ssd does parse the
inline bindings of the Sensors Component (``component.parameterBindings[0].parameterValues[0]``),
but simulate_ssp does not apply them: pass ``parameter_set=parameter_set(path)`` (below) to apply
them. With three Components fmpy.ssp is still a Jacobi master with every connector starting at
0: the controller reads the Sensors outputs of the previous step, which the Sensors FMU computed
from the plant outputs of the step before, so a transparent Sensors FMU delays the measured
channels by one more step than the two-component SSP (``F_cd_*``, ``tau_cd_*`` come from the
plant directly): the three-component run does not equal the two-component one
(tests/python/test_ssp_libcosim.py checks it against a Jacobi loop with that wiring instead).
fmpy.ssp runs FMI 1.0 and 2.0 components only: it opens every other FMU with FMU2Slave, which
fails on an FMI 3.0 FMU (no binaries/linux64).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from types import SimpleNamespace

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))  # aerialfmu from this checkout when it is not installed
from aerialfmu.cosim import controllers as registry  # noqa: E402
from aerialfmu.cosim.sensors import SENSORS, SENSORS_ORDER, sensors_connections  # noqa: E402
from aerialfmu.cosim.values import check_settable, coerce_value  # noqa: E402
from aerialfmu.errors import ConfigError  # noqa: E402
from aerialfmu.fmu import INTEGER_RANGES, is_real, unit_of, value_kind  # noqa: E402

PLANT = "AerialManipulator"
CONTROLLERS = registry.NAMES
#: Component names in the SSD (the same unit names as aerialfmu.cosim).
PLANT_COMPONENT = "plant"
CONTROLLER_COMPONENT = "controller"
SENSORS_COMPONENT = "sensors"
START_TIME = 0.0
STOP_TIME = 40.0
STEP = 1e-3

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
_BASE_UNIT_ATTRS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset")


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _real_ports(md):
    """(inputs, outputs) of a modelDescription: lists of Real (FMI 3.0: Float64) variables."""
    ins = [v for v in md.modelVariables if v.causality == "input" and is_real(v)]
    outs = [v for v in md.modelVariables if v.causality == "output" and is_real(v)]
    return ins, outs


def connections_by_name(plant_md, controller_md) -> list[tuple[str, str, str, str]]:
    """(startElement, startConnector, endElement, endConnector): every Real input of one unit fed
    by the Real output of the same name of the other."""
    p_in, p_out = _real_ports(plant_md)
    c_in, c_out = _real_ports(controller_md)
    p_out_names = {v.name for v in p_out}
    c_out_names = {v.name for v in c_out}
    cons = [(PLANT_COMPONENT, v.name, CONTROLLER_COMPONENT, v.name) for v in c_in if v.name in p_out_names]
    cons += [(CONTROLLER_COMPONENT, v.name, PLANT_COMPONENT, v.name) for v in p_in if v.name in c_out_names]
    return cons


def _described(md):
    """What aerialfmu.cosim.sensors.sensors_connections reads of a loaded FMU, from a bare
    modelDescription (nothing is extracted)."""
    return SimpleNamespace(model_description=md, variables={v.name: v for v in md.modelVariables})


def connections_through_sensors(plant_md, sensors_md, controller_md) -> list[tuple[str, str, str, str]]:
    """(startElement, startConnector, endElement, endConnector) of plant -> Sensors -> controller:
    the naming scheme as aerialfmu.cosim.sensors implements it for the masters (ConfigError when
    the plant lacks a measured output)."""
    out = []
    for text in sensors_connections(_described(plant_md), _described(sensors_md), _described(controller_md)):
        src, dst = text.split("->")
        (se, sc), (ee, ec) = src.split(".", 1), dst.split(".", 1)
        out.append((se, sc, ee, ec))
    return out


def parameter_values(md, values: dict[str, object], where: str) -> list[tuple[str, str, str, str | None]]:
    """(name, ssv type, value text, unit) of start values `values` ({name: text or number}) of
    the FMU `md`, checked as the masters check them (settable, type, min/max): ConfigError."""
    fmu = _described(md)
    out = []
    for name, value in values.items():
        var = check_settable(fmu, name, where)
        v = coerce_value(var, value, where)
        kind = value_kind(var)
        if kind == "real":
            out.append((name, "Real", repr(float(v)), unit_of(var)))
        elif kind == "integer":
            lo, hi = INTEGER_RANGES["Int32"]
            if not lo <= v <= hi:  # ssv:Integer is xs:int
                raise ConfigError(f"{where}.{name}: {v} does not fit an SSP 1.0 ssv:Integer (xs:int, {lo}..{hi})")
            out.append((name, "Integer", str(int(v)), None))
        elif kind == "boolean":
            out.append((name, "Boolean", "true" if v else "false", None))
        else:
            out.append((name, "String", str(v), None))
    return out


def system_structure(
    controller: str,
    plant_md,
    controller_md,
    stop_time: float = STOP_TIME,
    step: float = STEP,
    sensors_md=None,
    sensors_values: dict[str, object] | None = None,
) -> bytes:
    """The SystemStructure.ssd document (UTF-8 bytes). With `sensors_md` (the Sensors FMU's
    modelDescription): the three-component system, `sensors_values` an inline ParameterBinding
    of the sensors Component."""
    for p, uri in NS.items():
        ET.register_namespace(p, uri)
    if sensors_md is None:
        if sensors_values:
            raise ConfigError("sensors values given but no Sensors FMU (--sensors)")
        cons = connections_by_name(plant_md, controller_md)
        components = ((CONTROLLER_COMPONENT, controller, controller_md), (PLANT_COMPONENT, PLANT, plant_md))
        name = f"{controller}Loop"
        description = f"AerialManipulator closed loop with the {controller} controller"
    else:
        cons = connections_through_sensors(plant_md, sensors_md, controller_md)
        by_role = {
            SENSORS_COMPONENT: (SENSORS, sensors_md),
            CONTROLLER_COMPONENT: (controller, controller_md),
            PLANT_COMPONENT: (PLANT, plant_md),
        }
        components = tuple((role, *by_role[role]) for role in SENSORS_ORDER)
        name = f"{controller}SensorsLoop"
        description = (
            f"AerialManipulator closed loop with the {controller} controller, measured through the "
            "Sensors FMU (the Sensors naming scheme)"
        )
    bindings = (
        {SENSORS_COMPONENT: parameter_values(sensors_md, sensors_values, SENSORS_COMPONENT)} if sensors_values else {}
    )
    connected_inputs = {(e, c) for _, _, e, c in cons}

    root = ET.Element(
        _q("ssd", "SystemStructureDescription"),
        {"version": "1.0", "name": name, "generationTool": "scripts/ssp_build.py"},
    )
    system = ET.SubElement(root, _q("ssd", "System"), {"name": name, "description": description})
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    units_used: dict[str, object] = {}
    for comp_name, ident, md in components:
        comp = ET.SubElement(
            elements,
            _q("ssd", "Component"),
            {"name": comp_name, "type": "application/x-fmu-sharedlibrary", "source": f"resources/{ident}.fmu"},
        )
        connectors = ET.SubElement(comp, _q("ssd", "Connectors"))
        ins, outs = _real_ports(md)
        unit_defs = {u.name: u for u in md.unitDefinitions}
        for kind, vs in (("input", [v for v in ins if (comp_name, v.name) in connected_inputs]), ("output", outs)):
            for v in vs:
                c = ET.SubElement(connectors, _q("ssd", "Connector"), {"name": v.name, "kind": kind})
                attrs = {}
                unit = unit_of(v)
                if unit:
                    attrs["unit"] = unit
                    if unit in unit_defs:
                        units_used.setdefault(unit, unit_defs[unit])
                    else:  # no UnitDefinition: declared with an empty BaseUnit
                        units_used.setdefault(unit, None)
                ET.SubElement(c, _q("ssc", "Real"), attrs)
        if bindings.get(comp_name):
            pbs = ET.SubElement(comp, _q("ssd", "ParameterBindings"))
            pb = ET.SubElement(pbs, _q("ssd", "ParameterBinding"), {"type": "application/x-ssp-parameter-set"})
            ps = ET.SubElement(
                ET.SubElement(pb, _q("ssd", "ParameterValues")),
                _q("ssv", "ParameterSet"),
                {"version": "1.0", "name": f"{comp_name}_start_values"},
            )
            params = ET.SubElement(ps, _q("ssv", "Parameters"))
            for pname, ptype, ptext, punit in bindings[comp_name]:
                attrs = {"value": ptext}
                if punit:
                    attrs["unit"] = punit
                    if units_used.get(punit) is None:
                        units_used[punit] = unit_defs.get(punit)
                ET.SubElement(ET.SubElement(params, _q("ssv", "Parameter"), {"name": pname}), _q("ssv", ptype), attrs)
    connections = ET.SubElement(system, _q("ssd", "Connections"))
    for se, sc, ee, ec in cons:
        ET.SubElement(
            connections,
            _q("ssd", "Connection"),
            {"startElement": se, "startConnector": sc, "endElement": ee, "endConnector": ec},
        )

    if units_used:
        units = ET.SubElement(root, _q("ssd", "Units"))
        for name in sorted(units_used):
            u = ET.SubElement(units, _q("ssc", "Unit"), {"name": name})
            base = {}
            bu = getattr(units_used[name], "baseUnit", None)
            if bu is not None:
                for a in _BASE_UNIT_ATTRS:
                    val = getattr(bu, a, None)
                    default = 1.0 if a == "factor" else 0
                    if val is not None and float(val) != float(default):
                        base[a] = repr(float(val)) if a in ("factor", "offset") else str(int(val))
            ET.SubElement(u, _q("ssc", "BaseUnit"), base)

    de = ET.SubElement(
        root, _q("ssd", "DefaultExperiment"), {"startTime": repr(START_TIME), "stopTime": repr(float(stop_time))}
    )
    ann = ET.SubElement(
        ET.SubElement(de, _q("ssd", "Annotations")), _q("ssc", "Annotation"), {"type": "com.opensimulationplatform"}
    )
    alg = ET.SubElement(ann, _q("osp", "Algorithm"))
    ET.SubElement(alg, _q("osp", "FixedStepAlgorithm"), {"baseStepSize": repr(float(step))})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def validate_ssd(xml: bytes) -> None:
    """Checks the SSD against the SSP 1.0 schema shipped with fmpy (what read_ssd validates), and
    each inline ssv:ParameterSet against the SSV schema (the SSD schema admits any content there)."""
    from fmpy.ssp.ssd import validate_tree
    from lxml import etree

    root = etree.fromstring(xml)
    validate_tree(root, "SystemStructureDescription.xsd")
    for ps in root.iterfind(".//ssd:ParameterValues/ssv:ParameterSet", namespaces=NS):
        validate_tree(ps, "SystemStructureParameterValues.xsd")


def parameter_set(ssp: str | os.PathLike):
    """The inline ParameterBindings of the top-level Components of the SSP `ssp`, as one
    fmpy.ssp.ssd.ParameterSet with hierarchical names (component.NAME): what
    fmpy.ssp.simulation.simulate_ssp(..., parameter_set=...) applies (it ignores the bindings
    read_ssd parses)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd

    ssd = read_ssd(str(ssp))
    out = ParameterSet(name="bindings")
    for comp in find_components(ssd.system):
        for binding in comp.parameterBindings:
            for values in binding.parameterValues:
                for p in values.parameters:
                    q = Parameter(name=f"{comp.name}.{p.name}")
                    q.type, q.value, q.unit = p.type, p.value, p.unit
                    out.parameters.append(q)
    return out


def build_ssp(
    controller: str,
    dist: str | os.PathLike = REPO / "dist",
    out: str | os.PathLike | None = None,
    stop_time: float = STOP_TIME,
    step: float = STEP,
    plant_dist: str | os.PathLike | None = None,
    sensors: bool = False,
    sensors_values: dict[str, object] | None = None,
) -> Path:
    """Writes the SSP of `controller` (a shipped name, an FMU path or LABEL=PATH) + plant;
    returns its path (default DIST/<label>Loop.ssp).
    `dist`: the folder of the FMUs (dist/fmi3 for FMI 3.0); `plant_dist`: the plant's, when not
    `dist` (a mixed pair). `sensors`: plant -> DIST/Sensors.fmu -> controller (default path
    DIST/<controller>SensorsLoop.ssp), `sensors_values` ({name: value}) bound to the sensors
    Component; values without `sensors` are a ConfigError."""
    import fmpy

    if sensors_values and not sensors:
        raise ConfigError("sensors.NAME values given but no Sensors FMU: add --sensors (sensors=True)")
    dist = Path(dist)
    chosen = registry.resolve(controller, dist)  # a shipped name, an FMU path or LABEL=PATH
    controller = chosen.key
    plant_dir = Path(plant_dist) if plant_dist is not None else dist
    fmus = {PLANT: plant_dir / f"{PLANT}.fmu", controller: chosen.path}
    if sensors:
        fmus[SENSORS] = dist / f"{SENSORS}.fmu"
    for p in fmus.values():
        if not p.is_file():
            raise FileNotFoundError(f"FMU not found: {p} (build: cargo run --release -p fmu-pack -- build)")
    plant_md = fmpy.read_model_description(str(fmus[PLANT]), validate=False)
    controller_md = fmpy.read_model_description(str(fmus[controller]), validate=False)
    sensors_md = fmpy.read_model_description(str(fmus[SENSORS]), validate=False) if sensors else None
    xml = system_structure(controller, plant_md, controller_md, stop_time, step, sensors_md, sensors_values)
    validate_ssd(xml)
    out = Path(out) if out is not None else dist / f"{controller}{'Sensors' if sensors else ''}Loop.ssp"
    out.parent.mkdir(parents=True, exist_ok=True)
    # Write next to the target, then rename: a reader never sees a half-written archive.
    fd, tmp = tempfile.mkstemp(prefix=out.name + ".", suffix=".tmp", dir=out.parent)
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("SystemStructure.ssd", xml)
            for ident, p in fmus.items():
                # FMUs are zip archives already: store them without recompression.
                zf.write(p, f"resources/{ident}.fmu", compress_type=zipfile.ZIP_STORED)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description="Write dist/<Controller>Loop.ssp: plant + controller as an SSP 1.0 archive."
    )
    ap.add_argument(
        "controllers",
        nargs="*",
        default=list(CONTROLLERS),
        metavar="CONTROLLER",
        help=f"shipped names ({', '.join(CONTROLLERS)}; default: all), FMU paths or LABEL=PATH",
    )
    ap.add_argument(
        "--dist",
        default=str(REPO / "dist"),
        help="directory with the FMUs: dist/ (FMI 2.0, the default) or dist/fmi3 (FMI 3.0)",
    )
    ap.add_argument("--plant-dist", default=None, help="directory of the plant FMU when not --dist (a mixed pair)")
    ap.add_argument("--out", help="output .ssp path (only with one controller; default DIST/<Controller>Loop.ssp)")
    ap.add_argument("--stop-time", type=float, default=STOP_TIME, help="DefaultExperiment stopTime (default 40)")
    ap.add_argument(
        "--sensors",
        action="store_true",
        help="three components: plant -> DIST/Sensors.fmu -> controller, wired by the Sensors naming "
        "scheme (default output DIST/<Controller>SensorsLoop.ssp)",
    )
    ap.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="sensors.NAME=VALUE",
        help="a Sensors start value, written as an inline SSP ParameterBinding of the sensors "
        "component (repeatable; needs --sensors)",
    )
    args = ap.parse_args(argv)
    if args.out and len(args.controllers) != 1:
        ap.error("--out needs exactly one controller")
    values: dict[str, str] = {}
    for item in args.sets:
        lhs, eq, value = item.partition("=")
        target, dot, name = lhs.strip().partition(".")
        if not eq or target != SENSORS_COMPONENT or not name.strip() or not value.strip():
            ap.error(
                f"--set {item!r}: expected sensors.NAME=VALUE (only the Sensors FMU takes start values "
                "here; fmpy.ssp ignores parameter bindings anyway)"
            )
        values[name.strip()] = value.strip()
    if values and not args.sensors:
        ap.error(f"--set sensors.{next(iter(values))} needs --sensors (the Sensors FMU in the system)")
    try:
        for c in args.controllers:
            print(
                build_ssp(
                    c,
                    args.dist,
                    args.out,
                    args.stop_time,
                    plant_dist=args.plant_dist,
                    sensors=args.sensors,
                    sensors_values=values,
                )
            )
    except ConfigError as e:
        print(f"ssp_build: error: {e}", file=sys.stderr)
        return 2
    except FileNotFoundError as e:
        print(f"ssp_build: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
