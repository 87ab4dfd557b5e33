"""The closed loop (plant + one controller FMU) under libcosim, through libcosimpy.

    .venv/bin/python scripts/libcosim_loop.py Foftsmc                        # 40 s, h = 1 ms
    .venv/bin/python scripts/libcosim_loop.py Pid --stop-time 12 --out out/Pid_libcosim.csv
    .venv/bin/python scripts/libcosim_loop.py --ssp dist/FoftsmcSensorsLoop.ssp --stop-time 5 --out x.csv

One `CosimExecution.from_step_size(h_ns)` (libcosim's fixed-step algorithm; it steps the slaves
on its thread pool), the two FMUs as `CosimLocalSlave`s (``controller`` added first, then
``plant``), every Real input connected to the Real output of the same name of the other slave
(`connect_real_variables`: plant.{x..r, F_cd_*, tau_cd_*} -> controller, controller.{F, tau_*}
-> plant), a buffered time-series observer on every Real output of both slaves, then
`simulate_until(T_ns)`.

libcosim counts time in integer nanoseconds: the step is ``round(h * 1e9)`` ns and the stop time
``round(T * 1e9)`` ns; the FMUs get ``t = k * h_ns * 1e-9`` and ``h = h_ns * 1e-9`` as doubles
(see the test, tests/python/test_ssp_libcosim.py, for what that means for the last bits).
Its fixed-step algorithm steps every slave from the values transferred after the previous step:
the Jacobi ordering of aerialfmu.cosim (``--algorithm jacobi``).

``--ssp FILE.ssp`` runs an SSP archive (scripts/ssp_build.py) instead, through libcosim's own
SSP loader (``CosimExecution.from_ssp_file``: its Components, Connections and ParameterBindings;
the step given here), with the same observer on every Real output of every Component; the
columns are then named ``component.NAME``.

Output: the CSV format of aerialfmu.cosim (line 1 the names, line 2 the units, %.17g rows). Row k
is the observer's sample of step k: time k*h, the plant outputs at t_k and the controller
outputs computed in the step that ended at t_k (row 0: the values after initialization).
Exit codes: 0 success, 1 libcosim or an FMU failed, 2 bad arguments.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))  # aerialfmu from this checkout when it is not installed
from aerialfmu.cosim.controllers import NAMES as CONTROLLERS  # noqa: E402

PLANT = "AerialManipulator"
STOP_TIME = 40.0
STEP = 1e-3


class LibcosimError(RuntimeError):
    pass


def _real_ports(md):
    ins = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return ins, outs


def run_loop(controller: str, dist=REPO / "dist", stop_time: float = STOP_TIME, step: float = STEP):
    """Runs the loop; returns (names, units, data) with data[k] = [t_k, plant outputs...,
    controller outputs...] for k = 0 .. n (names of the controller's outputs are prefixed
    ``controller.`` where the plant has an output of the same name; there is none today)."""
    import fmpy
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimSlave import CosimLocalSlave

    if controller not in CONTROLLERS:
        raise ValueError(f"unknown controller {controller!r}; expected one of {', '.join(CONTROLLERS)}")
    dist = Path(dist)
    step_ns = round(step * 1e9)
    stop_ns = round(stop_time * 1e9)
    if step_ns <= 0 or stop_ns % step_ns:
        raise ValueError(f"stop time {stop_time} s is not a whole number of steps of {step} s ({step_ns} ns)")
    n_steps = stop_ns // step_ns

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=step_ns)
    units = {}
    for role, ident in (("controller", controller), ("plant", PLANT)):
        path = dist / f"{ident}.fmu"
        if not path.is_file():
            raise LibcosimError(f"FMU not found: {path}")
        md = fmpy.read_model_description(str(path), validate=False)
        if md.fmiVersion != "2.0":  # checked here: libcosimpy 0.0.6 crashes (SIGSEGV) on an FMI 3.0 FMU
            raise LibcosimError(
                f"{path} is an FMI {md.fmiVersion} FMU; libcosim (libcosimpy 0.0.6) runs FMI 1.0 "
                "and 2.0 FMUs only (use the FMI 2.0 FMUs in dist/)"
            )
        slave = CosimLocalSlave(fmu_path=str(path.resolve()), instance_name=role)
        index = execution.add_local_slave(local_slave=slave)
        if index < 0:
            raise LibcosimError(f"cannot add {path}: {get_last_error_message()}")
        ins, outs = _real_ports(md)
        units[role] = {"index": index, "slave": slave, "ins": ins, "outs": outs}

    c, p = units["controller"], units["plant"]
    for dst, src in ((c, p), (p, c)):
        src_out = {v.name: v for v in src["outs"]}
        for v in dst["ins"]:
            if v.name in src_out:
                rc = execution.connect_real_variables(
                    src["index"], src_out[v.name].valueReference, dst["index"], v.valueReference
                )
                if rc < 0:
                    raise LibcosimError(f"cannot connect {v.name}: {get_last_error_message()}")

    plant_names = {v.name for v in p["outs"]}
    columns = [
        (
            units[role]["index"],
            v.valueReference,
            f"controller.{v.name}" if role == "controller" and v.name in plant_names else v.name,
            v.unit or "1",
        )
        for role in ("plant", "controller")
        for v in units[role]["outs"]
    ]
    return _observe_and_run(execution, columns, n_steps, step_ns, stop_ns, step)


def _observe_and_run(execution, columns, n_steps: int, step_ns: int, stop_ns: int, step: float):
    """Observes `columns` ((slave index, value reference, name, unit)), simulates to `stop_ns`
    and returns (names, units, data, info) as run_loop."""
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver

    observer = CosimObserver.create_time_series(buffer_size=n_steps + 2)
    if execution.add_observer(observer=observer) < 0:
        raise LibcosimError(f"cannot add the observer: {get_last_error_message()}")
    for index, vr, name, _ in columns:
        if not observer.start_time_series(index, vr, CosimVariableType.REAL):
            raise LibcosimError(f"cannot observe {name}: {get_last_error_message()}")

    t0 = time.perf_counter()
    if not execution.simulate_until(target_time=stop_ns):
        raise LibcosimError(f"simulate_until failed: {get_last_error_message()}")
    wall = time.perf_counter() - t0
    status = execution.status()
    if status.current_time != stop_ns:
        raise LibcosimError(
            f"libcosim stopped at {status.current_time} ns, not {stop_ns} ns "
            f"(error code {status.error_code}: {get_last_error_message()})"
        )

    data = np.empty((n_steps + 1, 1 + len(columns)))
    times = None
    for j, (index, vr, name, _) in enumerate(columns):
        # libcosimpy 0.0.6 trims the returned lists by the number of step numbers equal to 0
        # (meant to drop unfilled slots), so the real sample of step 0 costs one sample at the
        # end: asked for steps 0 and 1 it returns step 0 only. Hence step 0, then steps 1..n.
        t0_ns, steps0, values0 = observer.time_series_real_samples(index, vr, from_step=0, sample_count=2)
        t_ns, steps, values = observer.time_series_real_samples(index, vr, from_step=1, sample_count=n_steps)
        t_ns, steps, values = list(t0_ns) + list(t_ns), list(steps0) + list(steps), list(values0) + list(values)
        if len(values) != n_steps + 1 or list(steps) != list(range(n_steps + 1)):
            raise LibcosimError(
                f"observer returned {len(values)} samples of {name} for steps "
                f"{steps[:1]}..{steps[-1:]}; expected steps 0..{n_steps}"
            )
        if times is None:
            times = np.asarray(t_ns, dtype=np.int64)
            if not np.array_equal(times, np.arange(n_steps + 1, dtype=np.int64) * step_ns):
                raise LibcosimError("observer time points are not k * step")
        data[:, 1 + j] = values
    data[:, 0] = np.arange(n_steps + 1) * step
    names = ["time"] + [col[2] for col in columns]
    unit_list = ["s"] + [col[3] for col in columns]
    del observer, execution  # free the execution (and the slaves) before returning
    return names, unit_list, data, {"wall_time_s": wall, "step_ns": step_ns, "stop_ns": stop_ns}


def run_ssp(ssp, stop_time: float = STOP_TIME, step: float = STEP):
    """Runs the SSP archive `ssp` in libcosim (its SSP loader, fixed step `step`); returns
    (names, units, data, info) as run_loop, with columns component.NAME: every Real output of
    every Component, in the SSD's order."""
    import shutil
    import tempfile
    import xml.etree.ElementTree as ET
    import zipfile

    import fmpy
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    ssp = Path(ssp)
    if not ssp.is_file():
        raise LibcosimError(f"SSP not found: {ssp}")
    step_ns = round(step * 1e9)
    stop_ns = round(stop_time * 1e9)
    if step_ns <= 0 or stop_ns % step_ns:
        raise ValueError(f"stop time {stop_time} s is not a whole number of steps of {step} s ({step_ns} ns)")
    n_steps = stop_ns // step_ns
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    tmp = Path(tempfile.mkdtemp(prefix="libcosim_ssp_"))
    try:
        with zipfile.ZipFile(ssp) as zf:
            root = ET.fromstring(zf.read("SystemStructure.ssd"))
            components = [
                (c.get("name"), c.get("source")) for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", ns)
            ]
            mds = {}
            for name, source in components:
                zf.extract(source, tmp)
                md = fmpy.read_model_description(str(tmp / source), validate=False)
                if md.fmiVersion != "2.0":  # libcosimpy 0.0.6 crashes (SIGSEGV) on an FMI 3.0 FMU
                    raise LibcosimError(
                        f"{ssp}: {source} is an FMI {md.fmiVersion} FMU; libcosim runs FMI 1.0/2.0 only"
                    )
                mds[name] = md
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    log_output_level(CosimLogLevel.WARNING)
    try:
        execution = CosimExecution.from_ssp_file(str(ssp.resolve()), step_size=step_ns)
    except AssertionError as e:
        raise LibcosimError(f"libcosim cannot load {ssp}: {e} {get_last_error_message()}") from None
    columns = []
    for name, _ in components:
        index = execution.slave_index_from_instance_name(name)
        if index is None:
            raise LibcosimError(f"libcosim has no slave {name!r} after loading {ssp}")
        _, outs = _real_ports(mds[name])
        columns += [(index, v.valueReference, f"{name}.{v.name}", v.unit or "1") for v in outs]
    return _observe_and_run(execution, columns, n_steps, step_ns, stop_ns, step)


def write_csv(path, names, units, data) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        f.write(",".join(names) + "\n")
        f.write(",".join(units) + "\n")
        np.savetxt(f, data, fmt="%.17g", delimiter=",")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Run plant + controller in libcosim (fixed step, Jacobi) and write a CSV.")
    ap.add_argument("controller", nargs="?", choices=CONTROLLERS, help="the controller (or --ssp)")
    ap.add_argument("--ssp", help="run this SSP archive (libcosim's SSP loader) instead of plant + CONTROLLER")
    ap.add_argument("--dist", default=str(REPO / "dist"), help="directory with the FMUs (default dist/)")
    ap.add_argument("--stop-time", type=float, default=STOP_TIME, help="seconds (default 40)")
    ap.add_argument("--step", type=float, default=STEP, help="communication step in seconds (default 1e-3)")
    ap.add_argument("--out", help="CSV path (default out/<controller>_libcosim.csv)")
    args = ap.parse_args(argv)
    if (args.controller is None) == (args.ssp is None):
        ap.error("give a CONTROLLER or --ssp FILE (one of them)")
    try:
        if args.ssp:
            names, units, data, info = run_ssp(args.ssp, args.stop_time, args.step)
        else:
            names, units, data, info = run_loop(args.controller, args.dist, args.stop_time, args.step)
    except ValueError as e:
        print(f"libcosim_loop: {e}", file=sys.stderr)
        return 2
    except LibcosimError as e:
        print(f"libcosim_loop: {e}", file=sys.stderr)
        return 1
    stem = Path(args.ssp).stem if args.ssp else args.controller
    out = Path(args.out) if args.out else REPO / "out" / f"{stem}_libcosim.csv"
    write_csv(out, names, units, data)
    print(f"{out}: {len(data)} rows, {len(names) - 1} columns; libcosim loop {info['wall_time_s']:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
