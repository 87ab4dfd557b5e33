"""The FMPy co-simulation master: `CoSimulation` checks its units, connections, start values and
recorded columns into a plan (cosim.plan.Setup) and runs it in cosim.plan's loop (the model of
computation, recording and per-step cost) on fresh instances per run.

Each unit may be of either version (aerialfmu.fmu picks the instance class by the FMU's
fmiVersion; mixed pairs included); the loop is the same for both.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence

import numpy as np

from aerialfmu.errors import ConfigError, CosimError, unknown_name_message
from aerialfmu.fmu import STATUS_NAMES, WARNING, load_fmu, unit_of

from .me import DEFAULT_RELATIVE_TOLERANCE, check_model_exchange
from .plan import (
    ALGORITHMS,
    Loop,
    Setup,
    check_grid,
    check_start_values,
    column_names,
    resolve_connections,
    resolve_record,
)
from .result import Result
from .values import Connection


class MasterUnit:
    """Mixed into one FMU instance in the loop (aerialfmu.fmu.new_instance: Fmi2Instance or
    Fmi3Instance); the FMU's warnings and errors are printed as they come."""

    def instantiate(self, *args, **kwargs) -> None:  # a hook for scripts/bench_fmpy.py
        super().instantiate(*args, **kwargs)  # type: ignore[misc]

    def log_message(self, status: int, category: str, text: str) -> None:
        super().log_message(status, category, text)  # type: ignore[misc]
        if status >= WARNING:
            print(self.log[-1], file=sys.stderr)  # type: ignore[attr-defined]

    def call_error(self, fn: str, status: int, t: float) -> CosimError:
        """The error of a per-step call (`fn`: GetReal, SetReal, DoStep) that returned `status`."""
        return CosimError(
            self.failure(  # type: ignore[attr-defined]
                f"{self.name} ({self.file.model_identifier}): {self.api.get(fn, fn)} returned "  # type: ignore[attr-defined]
                f"{STATUS_NAMES.get(status, status)} at t = {t!r}"
            )
        )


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
    model_exchange: {unit name: CVode's relative tolerance or None for the default}: the
                   units hosted through their Model Exchange interface, integrated between
                   communication points by CVode (cosim.me); FMI 2.0 units with
                   <ModelExchange> only.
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
        model_exchange: Mapping[str, float | None] | None = None,
    ):
        if algorithm not in ALGORITHMS:
            raise ConfigError(f"unknown algorithm {algorithm!r}; expected one of {', '.join(ALGORITHMS)}")
        if not units:
            raise ConfigError("no units")
        files = {name: load_fmu(path) for name, path in units.items()}
        stepping = list(order) if order is not None else list(units)
        if sorted(stepping) != sorted(files):
            raise ConfigError(f"order {stepping} must list each unit once: {list(files)}")
        columns = resolve_record(files, record)
        if names is None:
            labels = column_names(columns)
        else:
            labels = list(names)
            if record is None or len(labels) != len(columns):
                raise ConfigError(f"names: one per recorded column ({len(columns)}), got {len(labels)}")
            if len(set(labels)) != len(labels) or "time" in labels:
                raise ConfigError(f"names: column names must be unique and not 'time': {labels}")
        me_units: dict[str, float] = {}
        for unit, rtol in (model_exchange or {}).items():
            if unit not in files:
                raise ConfigError(unknown_name_message("unit", unit, "model_exchange", files))
            check_model_exchange(files[unit], unit)
            me_units[unit] = DEFAULT_RELATIVE_TOLERANCE if rtol is None else float(rtol)
            if not 0.0 < me_units[unit] < 1.0:
                raise ConfigError(f"model_exchange {unit}: the relative tolerance must be in (0, 1), got {rtol}")
        self.setup = Setup(
            files=files,
            order=stepping,
            connections=resolve_connections(files, connections, auto_connect),
            start_values=check_start_values(files, start_values or {}),
            columns=columns,
            names=["time", *labels],
            units=["s"] + [unit_of(files[u].variables[n]) or "1" for u, n in columns],
            algorithm=algorithm,
            model_exchange=me_units,
        )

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
        n_steps = check_grid(start_time, stop_time, step)
        if record_every < 1:
            raise ConfigError(f"record_every must be >= 1, got {record_every}")
        setup = self.setup
        loop = Loop(setup, MasterUnit)
        n_rows = n_steps // record_every + 1 + (1 if n_steps % record_every else 0)
        data = np.empty((n_rows, len(setup.names)))
        report = None if progress is None else (lambda t: progress(t, stop_time))
        t_wall0 = time.perf_counter()
        try:
            loop.instantiate(instance_prefix)
            loop.initialize(start_time, stop_time, setup.start_values)
            t_init = time.perf_counter() - t_wall0
            row = loop.run(data, start_time, step, 0, n_steps, 0, record_every, report, max(1, n_steps // 200))
            row = loop.record_row(data, row, stop_time)
            if progress is not None:
                progress(stop_time, stop_time)
            t_loop = time.perf_counter() - t_wall0 - t_init
        finally:
            loop.free()
        assert row == n_rows, (row, n_rows)
        info = {
            "algorithm": setup.algorithm,
            "order": list(setup.order),
            "step": step,
            "start_time": start_time,
            "stop_time": stop_time,
            "n_steps": n_steps,
            "record_every": record_every,
            "wall_time_init_s": t_init,
            "wall_time_loop_s": t_loop,
            "fmus": {n: str(f.path) for n, f in setup.files.items()},
            "fmi_versions": {n: f.fmi_version for n, f in setup.files.items()},
            "connections": [str(c) for c in setup.connections],
            "start_values": setup.start_values,
        }
        if setup.model_exchange:
            info["model_exchange"] = dict(setup.model_exchange)
        return Result(list(setup.names), list(setup.units), data, info)
