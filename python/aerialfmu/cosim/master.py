"""A fixed-step Co-Simulation master on FMPy's `FMU2Slave` (FMI 2.0) and `FMU3Slave` (FMI 3.0).

Each unit may be of either version (aerialfmu.fmu picks the instance class by the FMU's
fmiVersion; mixed pairs included); the loop is the same for both.

Model of computation
--------------------
Units (FMUs) exchange Real values only at communication points t_k = t0 + k h (k is counted,
never accumulated, so t_k carries no round-off drift). Two orderings:

* ``gauss-seidel`` (default): the units are stepped one after another in the given order;
  before a unit steps, its inputs are set from the *latest* outputs of the others. For the
  scenario's order ``[controller, plant]`` one step is::

      controller.inputs <- plant.outputs(t_k)
      controller.doStep(t_k, h)        # law runs at t_k from inputs at t_k (zero-order hold)
      plant.inputs      <- controller.outputs   (the command computed at t_k)
      plant.doStep(t_k, h)             # integrates [t_k, t_k + h] with the command held

  so the command applied over [t_k, t_k + h) is computed from the measurement at t_k: the
  sampled-data loop without an extra step of delay.
* ``jacobi``: all inputs are set from the outputs of the previous communication point, then
  every unit steps (the command reaches the plant one step later: a delay of h).

Recording
---------
A row of the result is taken at t_k just before the last unit in the order steps (Jacobi:
before any unit steps): every column then holds the value that applies on [t_k, t_k + h):
plant outputs at t_k, the controller's command and the reference it tracked at t_k. The final
row, at the stop time, holds the plant outputs at the stop time and the other units' outputs
held from their last step (zero-order hold). Rows are recorded every ``record_every`` steps
(plus the final row), into a numpy array preallocated before the loop.

Per-step cost
-------------
The loop calls the ctypes function pointers FMPy loaded (``fmi2SetReal``, ``fmi2DoStep``,
``fmi2GetReal``) directly, not FMPy's wrappers, with value-reference and value arrays
allocated once (FMI 3.0: one thin closure each over ``fmi3SetFloat64``, ``fmi3DoStep``,
``fmi3GetFloat64`` with the FMI 2 signature, see aerialfmu.fmu); each unit reads all the
outputs anyone needs in one get call; inputs are gathered with one numpy slice or index copy
per (source, destination) pair.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aerialfmu.fmu import (  # noqa: F401 - FmuFile, load_fmu, is_real, unit_of: re-exported
    INTEGER_RANGES, STATUS_NAMES, WARNING, FmuFile, is_real, load_fmu, new_instance, unit_of, value_kind)

from .errors import ConfigError, CosimError, unknown_name_message

ALGORITHMS = ("gauss-seidel", "jacobi")


# ---------------------------------------------------------------------------------------
# Values and connections from text
# ---------------------------------------------------------------------------------------

_SETTABLE_CAUSALITIES = ("parameter", "input")


def coerce_value(var, value, where: str):
    """`value` (text from the command line or a TOML value) as the Python type of `var`.

    Real/Float64/Float32: any finite number; Integer/Enumeration/IntN/UIntN: an integer (3, "3",
    3.0 but not 3.5) within the type's range; Boolean: true/false/1/0; String: text. Checks
    min/max of the declaration. Raises ConfigError naming the variable and the value."""
    vtype = var.type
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


# ---------------------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------------------


@dataclass
class Result:
    """Recorded trajectories: `data[:, j]` is column `names[j]` (column 0 is `time`)."""

    names: list[str]
    units: list[str]
    data: np.ndarray
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        self._index = {n: i for i, n in enumerate(self.names)}

    @property
    def time(self) -> np.ndarray:
        return self.data[:, 0]

    def __contains__(self, name: str) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(unknown_name_message("column", name, "the result", self.names)) from None

    def unit(self, name: str) -> str:
        return self.units[self._index[name]]

    def select(self, names: Sequence[str], every: int = 1) -> Result:
        """A new Result with column `time` plus `names`, every `every`-th row (the last row kept
        when it falls on the grid)."""
        cols = ["time"] + [n for n in names if n != "time"]
        idx = [self._index[n] if n in self._index else self[n] for n in cols]  # raises on unknown
        return Result(cols, [self.units[i] for i in idx], self.data[::every][:, idx].copy(), dict(self.info))

    def write_csv(self, path: str | os.PathLike) -> None:
        """CSV format: line 1 the column names, line 2 the units ('1' for dimensionless, as in
        FMI; 's' for time), then one row per recorded point, %.17g (round-trips a double)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", newline="") as f:
            f.write(",".join(self.names) + "\n")
            f.write(",".join(u or "1" for u in self.units) + "\n")
            np.savetxt(f, self.data, fmt="%.17g", delimiter=",")

    def thinned(self, every: int) -> Result:
        """Every `every`-th row (t_0, t_k, t_2k, ...) and the last row (the stop time)."""
        rows = np.arange(0, len(self.data), every)
        if rows[-1] != len(self.data) - 1:
            rows = np.append(rows, len(self.data) - 1)
        return Result(list(self.names), list(self.units), self.data[rows], dict(self.info))

    def write_parquet(self, path: str | os.PathLike) -> None:
        """Parquet (pyarrow, zstd): one float64 column per name, each unit in its field's
        metadata (b"unit"); pandas.read_parquet and pyarrow.parquet.read_table read it."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        fields = [pa.field(n, pa.float64(), metadata={"unit": u or "1"}) for n, u in zip(self.names, self.units)]
        table = pa.Table.from_arrays([pa.array(self.data[:, j]) for j in range(len(self.names))],
                                     schema=pa.schema(fields))
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, path, compression="zstd")

    @classmethod
    def read_parquet(cls, path: str | os.PathLike) -> Result:
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        units = [(f.metadata or {}).get(b"unit", b"1").decode() for f in table.schema]
        data = np.column_stack([table.column(j).to_numpy() for j in range(table.num_columns)])
        return cls(list(table.column_names), units, data)

    @classmethod
    def read_csv(cls, path: str | os.PathLike) -> Result:
        path = Path(path)
        with open(path) as f:
            names = f.readline().strip().split(",")
            units = f.readline().strip().split(",")
        if not names or names[0] != "time" or len(units) != len(names):
            raise CosimError(f"{path}: not a cosim CSV (names line, units line, then data)")
        data = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)
        return cls(names, units, data)


# ---------------------------------------------------------------------------------------
# The master
# ---------------------------------------------------------------------------------------


class _Unit:
    """Mixed into one FMU instance in the loop (aerialfmu.fmu.new_instance: Fmi2Instance or
    Fmi3Instance); the FMU's warnings and errors are printed as they come."""

    def instantiate(self, *args, **kwargs) -> None:  # a hook for scripts/bench_fmpy.py
        super().instantiate(*args, **kwargs)

    def log_message(self, status: int, category: str, text: str) -> None:
        super().log_message(status, category, text)
        if status >= WARNING:
            print(self.log[-1], file=sys.stderr)

    def call_error(self, fn: str, status: int, t: float) -> CosimError:
        """The error of a per-step call (`fn`: GetReal, SetReal, DoStep) that returned `status`."""
        return CosimError(self.failure(
            f"{self.name} ({self.file.model_identifier}): {self.api.get(fn, fn)} returned "
            f"{STATUS_NAMES.get(status, status)} at t = {t!r}"))


class CoSimulation:
    """A fixed-step co-simulation of named FMUs.

    Parameters
    ----------
    units:         {unit name: path of the .fmu}; the dict order is the stepping order unless
                   `order` is given.
    connections:   explicit connections ("src.var->dst.var" strings or Connection objects);
                   an explicit connection to an input replaces an automatic one.
    auto_connect:  connect every output of one unit to the same-named input of another (Real /
                   Float64; the units may be FMI 2.0 or 3.0 FMUs, mixed).
    algorithm:     "gauss-seidel" (default) or "jacobi".
    start_values:  {unit name: {variable: value}}; values are checked against the
                   modelDescription here (unknown names, non-numeric values: ConfigError).
    record:        columns to record, as "var" (output of a unit) or "unit.var" (any Real
                   variable); default: every Real output of every unit. Column names are the
                   bare variable names when unique, else "unit.var".
    names:         the column names of `record` (one each, unique), in place of those
                   defaults; needs an explicit `record`.
    """

    def __init__(
        self,
        units: Mapping[str, str | os.PathLike],
        connections: Iterable[str | Connection] = (),
        auto_connect: bool = True,
        algorithm: str = "gauss-seidel",
        order: Sequence[str] | None = None,
        start_values: Mapping[str, Mapping[str, object]] | None = None,
        record: Sequence[str] | None = None,
        names: Sequence[str] | None = None,
    ):
        if algorithm not in ALGORITHMS:
            raise ConfigError(f"unknown algorithm {algorithm!r}; expected one of {', '.join(ALGORITHMS)}")
        if not units:
            raise ConfigError("no units")
        self.algorithm = algorithm
        self.files = {name: load_fmu(path) for name, path in units.items()}
        self.order = list(order) if order is not None else list(units)
        if sorted(self.order) != sorted(self.files):
            raise ConfigError(f"order {self.order} must list each unit once: {list(self.files)}")
        self.connections = self._resolve_connections(connections, auto_connect)
        self.start_values = self._check_start_values(start_values or {})
        self.columns = self._resolve_record(record)
        self.names = _column_names(self.columns) if names is None else list(names)
        if names is not None:
            if record is None or len(self.names) != len(self.columns):
                raise ConfigError(f"names: one per recorded column ({len(self.columns)}), got {len(self.names)}")
            if len(set(self.names)) != len(self.names) or "time" in self.names:
                raise ConfigError(f"names: column names must be unique and not 'time': {self.names}")

    # ---- set-up checks (all before anything is instantiated) ----

    def _var(self, unit: str, name: str, role: str):
        f = self.files.get(unit)
        if f is None:
            raise ConfigError(unknown_name_message("unit", unit, "this co-simulation", self.files))
        var = f.variables.get(name)
        if var is None:
            pool = [v.name for v in f.model_description.modelVariables if role == "any" or v.causality == role]
            raise ConfigError(unknown_name_message(f"{role} variable" if role != "any" else "variable", name,
                                                   f"{unit} ({f.model_identifier})", pool))
        return var

    def _resolve_connections(self, explicit, auto_connect) -> list[Connection]:
        by_dst: dict[tuple[str, str], Connection] = {}
        if auto_connect:
            for dst, fd in self.files.items():
                for v in fd.model_description.modelVariables:
                    if v.causality != "input" or not is_real(v):
                        continue
                    sources = [
                        src for src, fs in self.files.items()
                        if src != dst and v.name in fs.variables and fs.variables[v.name].causality == "output"
                        and is_real(fs.variables[v.name])
                    ]
                    if len(sources) > 1:
                        raise ConfigError(
                            f"input {dst}.{v.name} matches outputs of several units ({', '.join(sources)}); "
                            "give an explicit connection"
                        )
                    if sources:
                        by_dst[(dst, v.name)] = Connection(sources[0], v.name, dst, v.name)
        for c in explicit:
            c = Connection.parse(c) if isinstance(c, str) else c
            src = self._var(c.src_unit, c.src_var, "output")
            dst = self._var(c.dst_unit, c.dst_var, "input")
            if src.causality != "output":
                raise ConfigError(f"connection {c}: {c.src_unit}.{c.src_var} is not an output ({src.causality})")
            if dst.causality != "input":
                raise ConfigError(f"connection {c}: {c.dst_unit}.{c.dst_var} is not an input ({dst.causality})")
            if not (is_real(src) and is_real(dst)):
                raise ConfigError(f"connection {c}: only Real (Float64) connections are supported "
                                  f"({src.type} -> {dst.type})")
            if c.src_unit == c.dst_unit:
                raise ConfigError(f"connection {c}: source and destination are the same unit")
            by_dst[(c.dst_unit, c.dst_var)] = c
        return list(by_dst.values())

    def _check_start_values(self, start_values) -> dict[str, dict[str, object]]:
        checked: dict[str, dict[str, object]] = {}
        for unit, values in start_values.items():
            f = self.files.get(unit)
            if f is None:
                raise ConfigError(unknown_name_message("unit", unit, "this co-simulation", self.files))
            where = f"{unit} ({f.model_identifier})"
            checked[unit] = {}
            for name, value in values.items():
                var = check_settable(f, name, where)
                checked[unit][name] = coerce_value(var, value, unit)
        return checked

    def _resolve_record(self, record) -> list[tuple[str, str]]:
        cols: list[tuple[str, str]] = []
        if record is None:
            for unit, f in self.files.items():
                cols += [(unit, v.name) for v in f.model_description.modelVariables
                         if v.causality == "output" and is_real(v)]
            return cols
        for item in record:
            unit, dot, name = item.partition(".")
            if dot and unit in self.files:
                var = self._var(unit, name, "any")
                if not is_real(var):
                    raise ConfigError(f"record {item}: only Real (Float64) variables are recorded ({var.type})")
                cols.append((unit, name))
                continue
            owners = [u for u, f in self.files.items()
                      if item in f.variables and f.variables[item].causality == "output"]
            if not owners:
                pool = sorted({v.name for f in self.files.values() for v in f.model_description.modelVariables
                               if v.causality == "output"})
                raise ConfigError(unknown_name_message("output", item, "any unit", pool))
            if len(owners) > 1:
                raise ConfigError(f"record {item}: output of several units ({', '.join(owners)}); write unit.{item}")
            cols.append((owners[0], item))
        return cols

    # ---- running ----

    def run(
        self,
        stop_time: float,
        step: float,
        start_time: float = 0.0,
        record_every: int = 1,
        progress: Callable[[float, float], None] | None = None,
        instance_prefix: str = "",
    ) -> Result:
        """Runs from `start_time` to `stop_time` with communication step `step`.

        The number of steps is round((stop - start) / step); it must be a whole number (within
        1e-9 relative), so the last communication point is the stop time. `progress(t, stop)`
        is called about 200 times."""
        if not (step > 0 and math.isfinite(step)):
            raise ConfigError(f"step must be a positive number, got {step}")
        if not stop_time > start_time:
            raise ConfigError(f"stop time {stop_time} must be after the start time {start_time}")
        n_steps = round((stop_time - start_time) / step)
        if n_steps < 1 or abs(n_steps * step - (stop_time - start_time)) > 1e-9 * max(1.0, abs(stop_time)):
            raise ConfigError(f"(stop time - start time) / step = {(stop_time - start_time) / step} is not a whole number")
        if record_every < 1:
            raise ConfigError(f"record_every must be >= 1, got {record_every}")

        units = {name: new_instance(name, f, mixin=_Unit) for name, f in self.files.items()}
        # Outputs each unit must provide every step: connected ones, then recorded ones.
        for c in self.connections:
            u = units[c.src_unit]
            if c.src_var not in u.out_names:
                u.out_names.append(c.src_var)
            units[c.dst_unit].in_names.append(c.dst_var)
        for unit, name in self.columns:
            if name not in units[unit].out_names:
                units[unit].out_names.append(name)
        # Gathers: per destination, per source, (src index, dst index) as slices when contiguous.
        gathers: dict[str, list[tuple[_Unit, object, object]]] = {n: [] for n in units}
        for dst in units.values():
            by_src: dict[str, list[tuple[int, int]]] = {}
            for c in self.connections:
                if c.dst_unit == dst.name:
                    by_src.setdefault(c.src_unit, []).append(
                        (units[c.src_unit].out_names.index(c.src_var), dst.in_names.index(c.dst_var)))
            for src, pairs in by_src.items():
                s = [p[0] for p in pairs]
                d = [p[1] for p in pairs]
                gathers[dst.name].append((units[src], _as_index(s), _as_index(d)))

        names = ["time"] + self.names
        col_units = ["s"] + [unit_of(self.files[u].variables[n]) or "1" for u, n in self.columns]
        n_rows = n_steps // record_every + 1 + (1 if n_steps % record_every else 0)
        data = np.empty((n_rows, len(names)))
        # Where each unit's recorded columns sit in its out buffer and in a row.
        rec_plan = []
        for u in units.values():
            src_idx = [u.out_names.index(n) for (un, n) in self.columns if un == u.name]
            dst_idx = [1 + j for j, (un, _) in enumerate(self.columns) if un == u.name]
            if src_idx:
                rec_plan.append((u, _as_index(src_idx), _as_index(dst_idx)))

        order = [units[n] for n in self.order]
        t_wall0 = time.perf_counter()
        try:
            for u in order:
                u.instantiate(f"{instance_prefix}{u.name}")
                u.setup_experiment(start_time, stop_time)
                u.set_start_values(self.start_values.get(u.name, {}))
                u.enter_initialization_mode()
            for u in order:
                u.prepare_buffers()
            # Initialization: outputs of every unit, then inputs in order, so each unit's
            # initial inputs are consistent with the others' initial outputs.
            for u in order:
                _get(u, start_time)
            for u in order:
                for src, si, di in gathers[u.name]:
                    u.in_np[di] = src.out_np[si]
                _set(u, start_time)
            for u in order:
                u.exit_initialization_mode()
                _get(u, start_time)
            t_init = time.perf_counter() - t_wall0
            row = _loop(order, gathers, rec_plan, data, self.algorithm, start_time, step, n_steps,
                        record_every, stop_time, progress)
            t_loop = time.perf_counter() - t_wall0 - t_init
        finally:
            for u in order:
                u.free()
        assert row == n_rows, (row, n_rows)
        info = {
            "algorithm": self.algorithm,
            "order": list(self.order),
            "step": step,
            "start_time": start_time,
            "stop_time": stop_time,
            "n_steps": n_steps,
            "record_every": record_every,
            "wall_time_init_s": t_init,
            "wall_time_loop_s": t_loop,
            "fmus": {n: str(f.path) for n, f in self.files.items()},
            "fmi_versions": {n: f.fmi_version for n, f in self.files.items()},
            "connections": [str(c) for c in self.connections],
            "start_values": self.start_values,
        }
        return Result(names, col_units, data, info)


def _as_index(idx: list[int]):
    """A slice when the indices are contiguous and increasing (cheaper numpy copy)."""
    if idx == list(range(idx[0], idx[0] + len(idx))):
        return slice(idx[0], idx[0] + len(idx))
    return np.asarray(idx, dtype=np.intp)


def _column_names(columns: list[tuple[str, str]]) -> list[str]:
    count: dict[str, int] = {}
    for _, n in columns:
        count[n] = count.get(n, 0) + 1
    return [n if count[n] == 1 else f"{u}.{n}" for u, n in columns]


def _check(u: _Unit, fn: str, status: int, t: float) -> None:
    """`fn`: the function's neutral name (GetReal, SetReal, DoStep), named by the unit's API."""
    if status > WARNING:
        raise u.call_error(fn, status, t)


def _get(u: _Unit, t: float) -> None:
    if u.n_out:
        _check(u, "GetReal", u.get_real(u.component, u.out_vr, u.n_out, u.out_buf), t)


def _set(u: _Unit, t: float) -> None:
    if u.n_in:
        _check(u, "SetReal", u.set_real(u.component, u.in_vr, u.n_in, u.in_buf), t)


def step_plan(order, gathers) -> list[tuple]:
    """Everything a step touches, bound once per unit in stepping order: (unit, component, set
    fn, in vr, n in, in buf, doStep fn, get fn, out vr, n out, out buf, [(source out_np, source
    index, destination index)], in_np). `gathers`: {unit name: [(source unit, si, di)]}."""
    return [(u, u.component, u.set_real, u.in_vr, u.n_in, u.in_buf, u.do_step, u.get_real, u.out_vr, u.n_out,
             u.out_buf, [(src.out_np, si, di) for src, si, di in gathers.get(u.name, ())], u.in_np) for u in order]


def gauss_seidel_steps(plan, rec, data, t0: float, h: float, k0: int, k1: int, row: int, record_every: int = 1) -> int:
    """Gauss-Seidel steps k = k0..k1-1 at t = t0 + k h: each unit in `plan` order sets its
    inputs from the latest outputs, steps and reads its outputs; when k % record_every == 0,
    row `row` of `data` is taken just before the last unit steps (`rec`: [(out_np, si, di)]).
    A failed call raises the unit's `call_error`. Returns the next row. Shared by this master
    and the batch runner (aerialfmu.batch.runner)."""
    *first, last = plan
    for k in range(k0, k1):
        t = t0 + k * h
        for u, c, set_real, in_vr, n_in, in_buf, do_step, get_real, out_vr, n_out, out_buf, g, in_np in first:
            for src_np, si, di in g:
                in_np[di] = src_np[si]
            if n_in and set_real(c, in_vr, n_in, in_buf) > 1:
                raise u.call_error("SetReal", 3, t)
            status = do_step(c, t, h, 1)
            if status > 1:
                raise u.call_error("DoStep", status, t)
            if n_out and get_real(c, out_vr, n_out, out_buf) > 1:
                raise u.call_error("GetReal", 3, t)
        u, c, set_real, in_vr, n_in, in_buf, do_step, get_real, out_vr, n_out, out_buf, g, in_np = last
        for src_np, si, di in g:
            in_np[di] = src_np[si]
        if n_in and set_real(c, in_vr, n_in, in_buf) > 1:
            raise u.call_error("SetReal", 3, t)
        if k % record_every == 0:
            r = data[row]
            r[0] = t
            for src_np, si, di in rec:
                r[di] = src_np[si]
            row += 1
        status = do_step(c, t, h, 1)
        if status > 1:
            raise u.call_error("DoStep", status, t)
        if n_out and get_real(c, out_vr, n_out, out_buf) > 1:
            raise u.call_error("GetReal", 3, t)
    return row


def _loop(order, gathers, rec_plan, data, algorithm, t0, h, n_steps, record_every, stop_time, progress) -> int:
    """The communication-step loop; returns the number of rows written."""
    plan = step_plan(order, {u.name: gathers[u.name] for u in order})
    rec = [(u.out_np, si, di) for u, si, di in rec_plan]
    every_progress = max(1, n_steps // 200)
    row = 0
    if algorithm == "gauss-seidel":
        # In chunks that end where the progress callback is due (after steps 0, every, 2 every, ...).
        k = 0
        while k < n_steps:
            end = min(n_steps, -(-k // every_progress) * every_progress + 1)
            row = gauss_seidel_steps(plan, rec, data, t0, h, k, end, row, record_every)
            if progress is not None and (end - 1) % every_progress == 0:
                progress(t0 + (end - 1) * h, stop_time)
            k = end
    else:
        for k in range(n_steps):
            t = t0 + k * h
            for p in plan:
                u, c, set_real, in_vr, n_in, in_buf, _, _, _, _, _, g, in_np = p
                for src_np, si, di in g:
                    in_np[di] = src_np[si]
            for p in plan:
                u, c, set_real, in_vr, n_in, in_buf = p[:6]
                if n_in and set_real(c, in_vr, n_in, in_buf) > 1:
                    _check(u, "SetReal", 3, t)
            if k % record_every == 0:
                r = data[row]
                r[0] = t
                for src_np, si, di in rec:
                    r[di] = src_np[si]
                row += 1
            for p in plan:
                u, c, do_step = p[0], p[1], p[6]
                status = do_step(c, t, h, 1)
                if status > 1:
                    _check(u, "DoStep", status, t)
            for p in plan:
                u, c, get_real, out_vr, n_out, out_buf = p[0], p[1], p[7], p[8], p[9], p[10]
                if n_out and get_real(c, out_vr, n_out, out_buf) > 1:
                    _check(u, "GetReal", 3, t)
            if progress is not None and k % every_progress == 0:
                progress(t, stop_time)
    # Final row at the stop time: the last outputs of every unit.
    r = data[row]
    r[0] = stop_time
    for src_np, si, di in rec:
        r[di] = src_np[si]
    row += 1
    if progress is not None:
        progress(stop_time, stop_time)
    return row
