"""FMPy-side benchmarks (run by scripts/bench): what FMPy costs around our FMUs.

1. FMPy's overhead per communication step: one getReal (all plant outputs) + setReal
   (4 inputs) + doStep round trip through FMPy's FMU2Slave methods and through the raw ctypes
   pointers, on the plant FMU with its doStep replaced by a no-op C function of the same
   signature (so only FMPy's own work is timed); printed beside the plant's native doStep.
2. The 40 s scenario through the FMPy master (aerialfmu.cosim) per controller: wall time of
   the loop, the same loop with every doStep replaced by the no-op (FMPy's floor), their
   difference (the FMUs' own work), its share of the wall time, and the real-time factors.

Usage: bench_fmpy.py [--dist dist] [--native-plant-ns N]
"""

import argparse
import ctypes
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

from aerialfmu.cosim import master, scenario
from aerialfmu.fmu import typed_functions

NOOP_C = (
    "int noop_do_step(void *c, double t, double h, int flag) { (void)c; (void)t; (void)h; (void)flag; return 0; }\n"
)


def noop_do_step():
    """A C function with fmi2DoStep's signature that does nothing, typed like FMPy's pointer."""
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="bench-noop-"))
    (tmp / "noop.c").write_text(NOOP_C)
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-o", str(tmp / "noop.so"), str(tmp / "noop.c")], check=True)
    fn = ctypes.CDLL(str(tmp / "noop.so")).noop_do_step
    fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    fn.restype = ctypes.c_int
    return fn


def round_trip(dist: pathlib.Path, noop) -> tuple[float, float]:
    """ns per getReal+setReal+doStep with a no-op doStep: (FMU2Slave methods, raw ctypes)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = dist / "AerialManipulator.fmu"
    md = read_model_description(str(path))
    unzip = extract(str(path))
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    inputs = [v.valueReference for v in md.modelVariables if v.name in ("F", "tau_x", "tau_y", "tau_z")]
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="AerialManipulator", instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.fmi2DoStep = noop  # FMU2Slave.doStep calls self.fmi2DoStep
    values = [32.9, 0.0, 0.0, 0.0]
    n = 20_000
    samples = []
    for _ in range(5):
        start = time.perf_counter()
        for k in range(n):
            fmu.getReal(outputs)
            fmu.setReal(inputs, values)
            fmu.doStep(k * 1e-3, 1e-3)
        samples.append((time.perf_counter() - start) / n * 1e9)
    high_level = statistics.median(samples)
    functions = typed_functions(fmu)
    get_real, set_real = functions["fmi2GetReal"], functions["fmi2SetReal"]
    c = fmu.component
    out_vr = (ctypes.c_uint * len(outputs))(*outputs)
    out_buf = (ctypes.c_double * len(outputs))()
    in_vr = (ctypes.c_uint * 4)(*inputs)
    in_buf = (ctypes.c_double * 4)(*values)
    samples = []
    for _ in range(5):
        start = time.perf_counter()
        for k in range(n):
            get_real(c, out_vr, len(outputs), out_buf)
            set_real(c, in_vr, 4, in_buf)
            noop(c, k * 1e-3, 1e-3, 1)
        samples.append((time.perf_counter() - start) / n * 1e9)
    raw = statistics.median(samples)
    fmu.terminate()
    fmu.freeInstance()
    return high_level, raw


def scenario_loop_seconds(dist: pathlib.Path, controller: str, noop, repeats: int = 5) -> tuple[float, float]:
    """Best wall time of the 40 s scenario's loop, as is and with every doStep replaced by
    `noop` (FMPy's floor); the two are interleaved so that both see the same machine load."""
    original = master.MasterUnit.instantiate
    replace = False

    def instantiate(self, *args, **kwargs):
        original(self, *args, **kwargs)
        if replace:
            self.do_step = noop

    master.MasterUnit.instantiate = instantiate
    real, floor = [], []
    try:
        for _ in range(repeats):
            replace = False
            real.append(scenario.run(controller, dist=dist, record_every=10).info["wall_time_loop_s"])
            replace = True
            floor.append(scenario.run(controller, dist=dist, record_every=10).info["wall_time_loop_s"])
    finally:
        master.MasterUnit.instantiate = original
    return min(real), min(floor)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dist", default="dist", type=pathlib.Path)
    parser.add_argument(
        "--native-plant-ns", type=float, help="the plant's native fmi2DoStep cost [ns] (from the Rust bench)"
    )
    args = parser.parse_args()
    noop = noop_do_step()

    high_level, raw = round_trip(args.dist, noop)
    print(
        f"FMPy round trip getReal(25) + setReal(4) + doStep, no-op doStep: {high_level:.0f} ns (FMU2Slave methods), "
        f"{raw:.0f} ns (raw ctypes pointers)"
    )
    if args.native_plant_ns:
        print(
            f"plant native fmi2DoStep {args.native_plant_ns:.0f} ns / FMPy round trip: "
            f"{args.native_plant_ns / high_level:.3f} (FMU2Slave methods), "
            f"{args.native_plant_ns / raw:.3f} (raw ctypes)"
        )

    stop = scenario.STOP_TIME
    print(
        "\n40 s scenario through the FMPy master (aerialfmu.cosim), h = 1 ms, loop wall time (best of 5, interleaved):"
    )
    print(
        f"{'controller':10} {'FMPy master':>12} {'FMPy floor':>11} {'FMU work':>9} {'share':>6} {'RTF':>6} "
        f"{'RTF floor':>9}"
    )
    for controller in scenario.CONTROLLERS:
        total, floor = scenario_loop_seconds(args.dist, controller, noop)
        work = total - floor
        print(
            f"{controller:10} {total:11.3f}s {floor:10.3f}s {work:8.3f}s {work / total:6.1%} "
            f"{stop / total:5.0f}x {stop / floor:8.0f}x"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
