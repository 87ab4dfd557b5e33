"""Values and connections from text (command line, TOML): checked against the modelDescription
before anything is instantiated, with errors (ConfigError) that name the variable and the value."""

from __future__ import annotations

import math
from dataclasses import dataclass

from aerialfmu.errors import ConfigError, unknown_name_message
from aerialfmu.fmu import INTEGER_RANGES, FmuFile, value_kind

_SETTABLE_CAUSALITIES = ("parameter", "input")


def coerce_value(var, value, where: str):
    """`value` (text from the command line or a TOML value) as the Python type of `var`.

    Real/Float64/Float32: any finite number; Integer/Enumeration/IntN/UIntN: an integer (3, "3",
    3.0 but not 3.5) within the type's range; Boolean: true/false/1/0; String: text. Checks
    min/max of the declaration. Raises ConfigError naming the variable and the value."""
    vtype = var.type
    x: float | int | bool | str
    kind = value_kind(var)
    label = f"{where}.{var.name}"
    if kind == "real":
        try:
            if isinstance(value, bool):
                raise ValueError
            x = float(value)
        except (TypeError, ValueError):
            raise ConfigError(f"{label}: expected a number (Real) but got {value!r}") from None
        if not math.isfinite(x):
            raise ConfigError(f"{label}: expected a finite number but got {value!r}")
    elif kind == "integer":
        try:
            if isinstance(value, bool):
                raise ValueError
            xf = float(value)
            if not xf.is_integer():
                raise ValueError
            x = int(xf)
        except (TypeError, ValueError, OverflowError):
            raise ConfigError(f"{label}: expected an integer ({vtype}) but got {value!r}") from None
        lo, hi = INTEGER_RANGES[vtype]
        if not lo <= x <= hi:
            raise ConfigError(f"{label}: {x} does not fit {vtype} ({lo}..{hi})")
    elif kind == "boolean":
        text = str(value).strip().lower()
        if isinstance(value, bool):
            x = value
        elif text in ("true", "1", "yes", "on"):
            x = True
        elif text in ("false", "0", "no", "off"):
            x = False
        else:
            raise ConfigError(f"{label}: expected a Boolean (true/false/1/0) but got {value!r}")
    elif kind == "string":
        x = str(value)
    else:
        raise ConfigError(f"{label}: variables of type {vtype} cannot be set")
    if kind in ("real", "integer"):
        lo = _float_or_none(var.min)
        hi = _float_or_none(var.max)
        if lo is not None and x < lo:
            raise ConfigError(f"{label}: {x} is below its min {var.min}")
        if hi is not None and x > hi:
            raise ConfigError(f"{label}: {x} is above its max {var.max}")
    return x


def _float_or_none(text):
    if text is None:
        return None
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def check_settable(fmu: FmuFile, name: str, where: str):
    """The ScalarVariable `name` of `fmu` if a start value may be set; ConfigError otherwise."""
    var = fmu.variables.get(name)
    if var is None:
        settable = [v.name for v in fmu.model_description.modelVariables if v.causality in _SETTABLE_CAUSALITIES]
        raise ConfigError(unknown_name_message("variable", name, where, settable or fmu.variables))
    if var.variability == "constant" or var.causality not in _SETTABLE_CAUSALITIES:
        raise ConfigError(
            f"{where}.{name} cannot be set: causality {var.causality}, variability {var.variability} "
            "(only parameters and inputs take start values)"
        )
    return var


@dataclass(frozen=True)
class Connection:
    """`src_unit.src_var -> dst_unit.dst_var` (Real)."""

    src_unit: str
    src_var: str
    dst_unit: str
    dst_var: str

    def __str__(self) -> str:
        return f"{self.src_unit}.{self.src_var}->{self.dst_unit}.{self.dst_var}"

    @classmethod
    def parse(cls, text: str) -> Connection:
        """Parses "src.var->dst.var" (spaces allowed around the arrow)."""
        parts = text.split("->")
        if len(parts) != 2:
            raise ConfigError(f"connection {text!r}: expected 'src.var->dst.var'")
        ends = []
        for part in parts:
            unit, dot, var = part.strip().partition(".")
            if not dot or not unit or not var:
                raise ConfigError(f"connection {text!r}: expected 'src.var->dst.var', got end {part.strip()!r}")
            ends.append((unit, var))
        return cls(ends[0][0], ends[0][1], ends[1][0], ends[1][1])
