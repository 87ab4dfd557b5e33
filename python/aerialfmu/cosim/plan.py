"""The set-up plan of a fixed-step co-simulation (`Setup`) and the loop that runs it (`Loop`).

One plan serves every FMPy runner: the master (cosim.master.CoSimulation, fresh instances per
run), the batch runner (batch.runner.Session, instances kept between cases and reset) and the
study's FMPy engine (a Session too).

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

A unit listed in the setup's ``model_exchange`` is an FMI 2.0 Model Exchange instance whose
``do_step`` integrates its states over [t_k, t_k + h] with CVode (cosim.me); to the loop it is
one more unit.

Initialization: every unit is set up and enters Initialization Mode; then the outputs of every
unit are read, the inputs set in stepping order (each unit's initial inputs consistent with
the others' initial outputs), and every unit exits Initialization Mode and is read again.

Recording
---------
A row is taken at t_k just before the last unit in the order steps (Jacobi: before any unit
steps): every column then holds the value that applies on [t_k, t_k + h): plant outputs at t_k,
the controller's command and the reference it tracked at t_k. The final row, at the stop time,
holds the plant outputs at the stop time and the other units' outputs held from their last
step (zero-order hold). Rows go into a numpy array preallocated by the caller.

Per-step cost
-------------
The loop calls the per-step functions of aerialfmu.fmu's instances (for FMI 2.0 the ctypes
pointers FMPy loaded, for FMI 3.0 thin closures with the FMI 2 signatures) with value-reference
and value arrays allocated once; each unit reads all the outputs anyone needs in one get call;
inputs are gathered with one numpy slice or index copy per (source, destination) pair. What a
step touches is bound once per instantiation (`UnitStep`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from aerialfmu.errors import ConfigError, unknown_name_message
from aerialfmu.fmu import WARNING, FmuFile, is_real, new_instance

from .me import new_me_instance
from .values import Connection, check_settable, coerce_value

ALGORITHMS = ("gauss-seidel", "jacobi")

#: A numpy index into a buffer: a slice when the indices are contiguous, else an index array.
Index = slice | np.ndarray


# ---------------------------------------------------------------------------------------
# The plan: what runs, checked before anything is instantiated (the checks: helpers of
# cosim.master.CoSimulation)
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Setup:
    """A checked co-simulation: its units, connections, start values and recorded columns
    (cosim.master.CoSimulation checks its arguments against the modelDescriptions into one;
    the batch runner takes the scenario's, cosim.scenario.build(...).setup).

    files:        {unit name: FmuFile}
    order:        the stepping order (each unit once)
    connections:  Real output -> Real input, at most one per input
    start_values: {unit: {variable: value}}, coerced to the variables' types
    columns:      the recorded (unit, variable) pairs, in column order
    names:        the result's column names, "time" first
    units:        the columns' units ("s" for time, "1" for dimensionless)
    algorithm:    "gauss-seidel" or "jacobi"
    model_exchange: {unit: CVode's relative tolerance} of the units hosted through their
                  Model Exchange interface (cosim.me: CVode between communication points);
                  the others are Co-Simulation units
    """

    files: dict[str, FmuFile]
    order: list[str]
    connections: list[Connection]
    start_values: dict[str, dict[str, object]]
    columns: list[tuple[str, str]]
    names: list[str]
    units: list[str]
    algorithm: str
    model_exchange: dict[str, float] = field(default_factory=dict)


def check_start_values(
    files: Mapping[str, FmuFile], start_values: Mapping[str, Mapping[str, object]]
) -> dict[str, dict[str, object]]:
    """`start_values` ({unit: {variable: value}}) checked and coerced to the variables' types."""
    checked: dict[str, dict[str, object]] = {}
    for unit, values in start_values.items():
        f = files.get(unit)
        if f is None:
            raise ConfigError(unknown_name_message("unit", unit, "this co-simulation", files))
        where = f"{unit} ({f.model_identifier})"
        checked[unit] = {}
        for name, value in values.items():
            var = check_settable(f, name, where)
            checked[unit][name] = coerce_value(var, value, unit)
    return checked


def _var(files: Mapping[str, FmuFile], unit: str, name: str, causality: str):
    f = files.get(unit)
    if f is None:
        raise ConfigError(unknown_name_message("unit", unit, "this co-simulation", files))
    var = f.variables.get(name)
    if var is None:
        pool = [v.name for v in f.model_description.modelVariables if causality == "any" or v.causality == causality]
        raise ConfigError(
            unknown_name_message(
                f"{causality} variable" if causality != "any" else "variable",
                name,
                f"{unit} ({f.model_identifier})",
                pool,
            )
        )
    return var


def resolve_connections(
    files: Mapping[str, FmuFile], explicit: Iterable[str | Connection], auto_connect: bool
) -> list[Connection]:
    """The automatic connections (every Real output to the same-named Real input of another
    unit), then the explicit ones, which replace an automatic one to the same input."""
    by_dst: dict[tuple[str, str], Connection] = {}
    if auto_connect:
        for dst, fd in files.items():
            for v in fd.model_description.modelVariables:
                if v.causality != "input" or not is_real(v):
                    continue
                sources = [
                    src
                    for src, fs in files.items()
                    if src != dst
                    and v.name in fs.variables
                    and fs.variables[v.name].causality == "output"
                    and is_real(fs.variables[v.name])
                ]
                if len(sources) > 1:
                    raise ConfigError(
                        f"input {dst}.{v.name} matches outputs of several units ({', '.join(sources)}); "
                        "give an explicit connection"
                    )
                if sources:
                    by_dst[(dst, v.name)] = Connection(sources[0], v.name, dst, v.name)
    for item in explicit:
        c = Connection.parse(item) if isinstance(item, str) else item
        src = _var(files, c.src_unit, c.src_var, "output")
        dst = _var(files, c.dst_unit, c.dst_var, "input")
        if src.causality != "output":
            raise ConfigError(f"connection {c}: {c.src_unit}.{c.src_var} is not an output ({src.causality})")
        if dst.causality != "input":
            raise ConfigError(f"connection {c}: {c.dst_unit}.{c.dst_var} is not an input ({dst.causality})")
        if not (is_real(src) and is_real(dst)):
            raise ConfigError(
                f"connection {c}: only Real (Float64) connections are supported ({src.type} -> {dst.type})"
            )
        if c.src_unit == c.dst_unit:
            raise ConfigError(f"connection {c}: source and destination are the same unit")
        by_dst[(c.dst_unit, c.dst_var)] = c
    return list(by_dst.values())


def resolve_record(files: Mapping[str, FmuFile], record: Sequence[str] | None) -> list[tuple[str, str]]:
    """(unit, variable) of each recorded column: "var" (an output of one unit) or "unit.var"
    (any Real variable); default every Real output of every unit."""
    cols: list[tuple[str, str]] = []
    if record is None:
        for unit, f in files.items():
            cols += [
                (unit, v.name) for v in f.model_description.modelVariables if v.causality == "output" and is_real(v)
            ]
        return cols
    for item in record:
        unit, dot, name = item.partition(".")
        if dot and unit in files:
            var = _var(files, unit, name, "any")
            if not is_real(var):
                raise ConfigError(f"record {item}: only Real (Float64) variables are recorded ({var.type})")
            cols.append((unit, name))
            continue
        owners = [u for u, f in files.items() if item in f.variables and f.variables[item].causality == "output"]
        if not owners:
            pool = sorted(
                {v.name for f in files.values() for v in f.model_description.modelVariables if v.causality == "output"}
            )
            raise ConfigError(unknown_name_message("output", item, "any unit", pool))
        if len(owners) > 1:
            raise ConfigError(f"record {item}: output of several units ({', '.join(owners)}); write unit.{item}")
        cols.append((owners[0], item))
    return cols


def column_names(columns: list[tuple[str, str]]) -> list[str]:
    """The bare variable names, "unit.var" for a name recorded from several units."""
    count: dict[str, int] = {}
    for _, n in columns:
        count[n] = count.get(n, 0) + 1
    return [n if count[n] == 1 else f"{u}.{n}" for u, n in columns]


def _as_index(idx: list[int]) -> Index:
    """A slice when the indices are contiguous and increasing (cheaper numpy copy)."""
    if idx == list(range(idx[0], idx[0] + len(idx))):
        return slice(idx[0], idx[0] + len(idx))
    return np.asarray(idx, dtype=np.intp)


# ---------------------------------------------------------------------------------------
# The loop on instances of the plan's FMUs
# ---------------------------------------------------------------------------------------


class UnitStep(NamedTuple):
    """Everything one unit's part of a step touches, bound once per instantiation. The
    Gauss-Seidel loop unpacks it in this field order (cheaper than attribute access)."""

    unit: Any  # the instance (its call_error names a failed call)
    component: Any
    set_real: Callable
    in_vr: Any
    n_in: int
    in_buf: Any
    do_step: Callable
    get_real: Callable
    out_vr: Any
    n_out: int
    out_buf: Any
    gathers: list[tuple[np.ndarray, Index, Index]]  # (source out_np, source index, input index)
    in_np: np.ndarray


def _check(u: Any, fn: str, status: int, t: float) -> None:
    """The one status check: above WARNING, `fn` (GetReal, SetReal, DoStep) failed."""
    if status > WARNING:
        raise u.call_error(fn, status, t)


class Loop:
    """The instances of a Setup (`mixin`: the runner's logging and errors, see
    aerialfmu.fmu.new_instance) with their buffers, gathers and record plan."""

    def __init__(self, setup: Setup, mixin: type, **instance_options):
        self.setup = setup
        self.units = {
            name: (
                new_me_instance(name, f, mixin=mixin, relative_tolerance=setup.model_exchange[name], **instance_options)
                if name in setup.model_exchange
                else new_instance(name, f, mixin=mixin, **instance_options)
            )
            for name, f in setup.files.items()
        }
        self.order = [self.units[n] for n in setup.order]
        # Outputs each unit must provide every step: connected ones, then recorded ones.
        for c in setup.connections:
            u = self.units[c.src_unit]
            if c.src_var not in u.out_names:
                u.out_names.append(c.src_var)
            self.units[c.dst_unit].in_names.append(c.dst_var)
        for unit, name in setup.columns:
            if name not in self.units[unit].out_names:
                self.units[unit].out_names.append(name)
        for u in self.units.values():
            u.prepare_buffers()
        # Gathers: per destination, per source, (src index, dst index).
        self.gathers: dict[str, list[tuple[Any, Index, Index]]] = {n: [] for n in self.units}
        for dst in self.units.values():
            by_src: dict[str, list[tuple[int, int]]] = {}
            for c in setup.connections:
                if c.dst_unit == dst.name:
                    by_src.setdefault(c.src_unit, []).append(
                        (self.units[c.src_unit].out_names.index(c.src_var), dst.in_names.index(c.dst_var))
                    )
            for src, pairs in by_src.items():
                self.gathers[dst.name].append(
                    (self.units[src], _as_index([p[0] for p in pairs]), _as_index([p[1] for p in pairs]))
                )
        # Record plan: where each unit's recorded columns sit in its out buffer and in a row.
        self.record: list[tuple[np.ndarray, Index, Index]] = []
        for u in self.units.values():
            src_idx = [u.out_names.index(n) for (un, n) in setup.columns if un == u.name]
            dst_idx = [1 + j for j, (un, _) in enumerate(setup.columns) if un == u.name]
            if src_idx:
                self.record.append((u.out_np, _as_index(src_idx), _as_index(dst_idx)))
        self.steps: list[UnitStep] = []

    # ---- life cycle ----

    def instantiate(self, prefix: str = "") -> None:
        """Instantiates every unit as `prefix` + its name and binds the steps."""
        for u in self.order:
            u.instantiate(f"{prefix}{u.name}")
        self.steps = [
            UnitStep(
                u,
                u.component,
                u.set_real,
                u.in_vr,
                u.n_in,
                u.in_buf,
                u.do_step,
                u.get_real,
                u.out_vr,
                u.n_out,
                u.out_buf,
                [(src.out_np, si, di) for src, si, di in self.gathers[u.name]],
                u.in_np,
            )
            for u in self.order
        ]

    def reset(self) -> None:
        for u in self.order:
            u.reset()

    def free(self) -> None:
        for u in self.order:
            u.free()

    def initialize(self, start_time: float, stop_time: float, start_values: Mapping[str, Mapping[str, object]]) -> None:
        """Initialization (see the module doc), `start_values` by unit."""
        for u in self.order:
            u.setup_experiment(start_time, stop_time)
            u.set_start_values(start_values.get(u.name, {}))
            u.enter_initialization_mode()
        self.read_outputs(start_time)
        for u in self.order:
            self._gather(u)
            self._set(u, start_time)
        for u in self.order:
            u.exit_initialization_mode()
            self._get(u, start_time)

    def read_outputs(self, t: float) -> None:
        """Every unit's outputs into its out buffer (after initialization or a restored state)."""
        for u in self.order:
            self._get(u, t)

    def _gather(self, u: Any) -> None:
        for src, si, di in self.gathers[u.name]:
            u.in_np[di] = src.out_np[si]

    @staticmethod
    def _get(u: Any, t: float) -> None:
        if u.n_out:
            _check(u, "GetReal", u.get_real(u.component, u.out_vr, u.n_out, u.out_buf), t)

    @staticmethod
    def _set(u: Any, t: float) -> None:
        if u.n_in:
            _check(u, "SetReal", u.set_real(u.component, u.in_vr, u.n_in, u.in_buf), t)

    # ---- steps ----

    def run(
        self,
        data: np.ndarray,
        t0: float,
        h: float,
        k0: int,
        k1: int,
        row: int,
        record_every: int = 1,
        progress: Callable[[float], None] | None = None,
        progress_every: int = 1,
    ) -> int:
        """Steps k = k0..k1-1 at t_k = t0 + k h by the setup's algorithm, recording row `row`,
        `row + 1`, ... of `data` when k % record_every == 0; `progress(t_k)` after each step k
        with k % progress_every == 0. Returns the next row."""
        steps = self.gauss_seidel if self.setup.algorithm == "gauss-seidel" else self.jacobi
        if progress is None:
            return steps(data, t0, h, k0, k1, row, record_every)
        # In chunks that end where the progress callback is due (after steps 0, every, 2 every, ...).
        k = k0
        while k < k1:
            end = min(k1, -(-k // progress_every) * progress_every + 1)
            row = steps(data, t0, h, k, end, row, record_every)
            if (end - 1) % progress_every == 0:
                progress(t0 + (end - 1) * h)
            k = end
        return row

    def record_row(self, data: np.ndarray, row: int, t: float) -> int:
        """Row `row` of `data`: t and the units' latest outputs (the final row). Returns row + 1."""
        r = data[row]
        r[0] = t
        for src_np, si, di in self.record:
            r[di] = src_np[si]
        return row + 1

    def gauss_seidel(
        self, data: np.ndarray, t0: float, h: float, k0: int, k1: int, row: int, record_every: int = 1
    ) -> int:
        """Gauss-Seidel steps k0..k1-1 (module doc): each unit in order sets its inputs from the
        latest outputs, steps and reads its outputs; the row is taken just before the last unit
        steps. A failed call raises the unit's `call_error`."""
        *first, last = self.steps
        rec = self.record
        warning = WARNING
        for k in range(k0, k1):
            t = t0 + k * h
            for u, c, set_real, in_vr, n_in, in_buf, do_step, get_real, out_vr, n_out, out_buf, g, in_np in first:
                for src_np, si, di in g:
                    in_np[di] = src_np[si]
                if n_in and (status := set_real(c, in_vr, n_in, in_buf)) > warning:
                    raise u.call_error("SetReal", status, t)
                if (status := do_step(c, t, h, 1)) > warning:
                    raise u.call_error("DoStep", status, t)
                if n_out and (status := get_real(c, out_vr, n_out, out_buf)) > warning:
                    raise u.call_error("GetReal", status, t)
            u, c, set_real, in_vr, n_in, in_buf, do_step, get_real, out_vr, n_out, out_buf, g, in_np = last
            for src_np, si, di in g:
                in_np[di] = src_np[si]
            if n_in and (status := set_real(c, in_vr, n_in, in_buf)) > warning:
                raise u.call_error("SetReal", status, t)
            if k % record_every == 0:
                r = data[row]
                r[0] = t
                for src_np, si, di in rec:
                    r[di] = src_np[si]
                row += 1
            if (status := do_step(c, t, h, 1)) > warning:
                raise u.call_error("DoStep", status, t)
            if n_out and (status := get_real(c, out_vr, n_out, out_buf)) > warning:
                raise u.call_error("GetReal", status, t)
        return row

    def jacobi(self, data: np.ndarray, t0: float, h: float, k0: int, k1: int, row: int, record_every: int = 1) -> int:
        """Jacobi steps k0..k1-1 (module doc): every unit's inputs from the previous outputs,
        then the row, then every unit steps and reads its outputs."""
        for k in range(k0, k1):
            t = t0 + k * h
            for s in self.steps:
                for src_np, si, di in s.gathers:
                    s.in_np[di] = src_np[si]
            for s in self.steps:
                if s.n_in:
                    _check(s.unit, "SetReal", s.set_real(s.component, s.in_vr, s.n_in, s.in_buf), t)
            if k % record_every == 0:
                row = self.record_row(data, row, t)
            for s in self.steps:
                _check(s.unit, "DoStep", s.do_step(s.component, t, h, 1), t)
            for s in self.steps:
                if s.n_out:
                    _check(s.unit, "GetReal", s.get_real(s.component, s.out_vr, s.n_out, s.out_buf), t)
        return row


def check_grid(start_time: float, stop_time: float, step: float) -> int:
    """The number of steps of [start_time, stop_time] by `step`: round((stop - start) / step),
    which must be a whole number (within 1e-9 relative), so the last communication point is
    the stop time. ConfigError otherwise."""
    if not (step > 0 and math.isfinite(step)):
        raise ConfigError(f"step must be a positive number, got {step}")
    if not stop_time > start_time:
        raise ConfigError(f"stop time {stop_time} must be after the start time {start_time}")
    n_steps = round((stop_time - start_time) / step)
    if n_steps < 1 or abs(n_steps * step - (stop_time - start_time)) > 1e-9 * max(1.0, abs(stop_time)):
        raise ConfigError(f"(stop time - start time) / step = {(stop_time - start_time) / step} is not a whole number")
    return n_steps
