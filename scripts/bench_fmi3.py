"""Per-step cost of the FMI 3.0 entry points against the FMI 2.0 ones, in one run (prints
figures; not a timed test). For the plant and the Foftsmc controller at the default 1 ms step:

- doStep alone, called in-process through ctypes on the FMU's shared library (fmi2DoStep vs
  fmi3DoStep with its four out-arguments; the same library serves both archives);
- the FMPy round trip of a co-simulation step: set the inputs, doStep, get the outputs
  (FMU2Slave setReal/doStep/getReal vs FMU3Slave setFloat64/doStep/getFloat64).

- the per-step calls of aerialfmu.fmu's instances, as the FMPy master's loop makes them
  (set the 4 inputs, doStep, get the 25 outputs, on preallocated buffers): Fmi2Instance (FMPy's
  typed ctypes pointers) vs Fmi3Instance (closures with the FMI 2 signatures over untyped
  copies of the fmi3 functions with prebuilt arguments), and FMPy's typed fmi3 pointers called
  inline (what adapting the loop to the fmi3 signatures instead would give);
- the FMPy master (aerialfmu.cosim) on the closed loop, plant + Foftsmc, FMI 2.0 vs FMI 3.0
  FMUs: wall time of its loop per communication step.

The two versions run in alternating blocks (in alternating order), so drifting load hits
both alike; the median of the blocks is printed with the spread. A third row times the ctypes
call alone (a NULL instance, rejected at once) to tell ctypes' per-argument cost from ours.
The instance rows use the plant (the Rust figures without ctypes: the FMU crates'
examples/bench_fmi3.rs, in scripts/bench).

    .venv/bin/python scripts/bench_fmi3.py [--dist dist] [--blocks 7] [--steps 2000]
"""

from __future__ import annotations

import argparse
import ctypes
import pathlib
import statistics
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "python"))

from test_fmi3 import STEP, Unit, fmu_path  # noqa: E402  (the FMPy wrapper of the FMI 3 tests)

sys.path.insert(0, str(HERE.parent / "python"))  # aerialfmu from this checkout when it is not installed


def raw_do_step(unit: Unit, instance=True):
    """A closure calling the library's doStep directly (no FMPy wrapper). With
    `instance=False` it passes a NULL instance, which the boundary rejects at once: the cost
    of the ctypes call itself (four arguments for FMI 2.0, eight for FMI 3.0)."""
    dll, c = unit.slave.dll, (unit.slave.component if instance else None)
    if unit.version == 3:
        f = dll.fmi3DoStep
        f.argtypes = (
            [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_bool]
            + [ctypes.POINTER(ctypes.c_bool)] * 3
            + [ctypes.POINTER(ctypes.c_double)]
        )
        flags = [ctypes.c_bool() for _ in range(3)]
        last = ctypes.c_double()
        refs = [ctypes.byref(x) for x in flags] + [ctypes.byref(last)]
        return lambda t: f(c, t, STEP, True, *refs)
    f = dll.fmi2DoStep
    f.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    return lambda t: f(c, t, STEP, 1)


def per_step_ns(run, steps: int, k0: int) -> float:
    start = time.perf_counter_ns()
    run(k0, steps)
    return (time.perf_counter_ns() - start) / steps


def bench(dist: pathlib.Path, name: str, blocks: int, steps: int) -> None:
    units = {}
    for version in (2, 3):
        u = Unit(fmu_path(dist, name, version), f"bench{version}")
        u.initialize()
        units[version] = u
    inputs = {v: [u.vr[n] for n in u.inputs] for v, u in units.items()}
    outputs = {v: [u.vr[n] for n in u.outputs] for v, u in units.items()}
    k = {2: 0, 3: 0}

    def do_step_only(version):
        step = raw_do_step(units[version])

        def run(k0, n):
            for j in range(k0, k0 + n):
                assert step(j * STEP) == 0

        return run

    def ctypes_call_only(version):
        step = raw_do_step(units[version], instance=False)

        def run(k0, n):
            for j in range(k0, k0 + n):
                assert step(j * STEP) == 3  # fmi2Error / fmi3Error: NULL instance

        return run

    def round_trip(version):
        u = units[version]
        values = u.get(inputs[version])

        def run(k0, n):
            for j in range(k0, k0 + n):
                u.set(inputs[version], values)
                u.step(j * STEP, STEP)
                u.get(outputs[version])

        return run

    cases = (
        ("doStep in-process (ctypes)", do_step_only),
        ("  of which the ctypes call", ctypes_call_only),
        ("FMPy set + doStep + get", round_trip),
    )
    for label, make in cases:
        runs = {v: make(v) for v in (2, 3)}
        samples = {2: [], 3: []}
        for block in range(blocks):
            for v in (2, 3) if block % 2 == 0 else (3, 2):
                samples[v].append(per_step_ns(runs[v], steps, k[v]))
                k[v] += steps if make is not ctypes_call_only else 0  # the FMU's time advanced
        m2, m3 = statistics.median(samples[2]), statistics.median(samples[3])
        spread = lambda s: f"{min(s) / 1e3:.2f}-{max(s) / 1e3:.2f}"  # noqa: E731
        print(
            f"{name:18s} {label:28s} FMI 2.0 {m2 / 1e3:8.2f} us [{spread(samples[2])}]  "
            f"FMI 3.0 {m3 / 1e3:8.2f} us [{spread(samples[3])}]  ratio 3/2 {m3 / m2:.3f}"
        )
    for u in units.values():
        u.free()


def _spread(s) -> str:
    return f"{min(s) / 1e3:.2f}-{max(s) / 1e3:.2f}"


def _interleaved(runs: dict, blocks: int, steps: int) -> dict:
    """{key: [ns per step of each block]}, the keys' order alternating from block to block."""
    keys = list(runs)
    samples = {key: [] for key in keys}
    for block in range(blocks):
        for key in keys if block % 2 == 0 else keys[::-1]:
            samples[key].append(runs[key](steps))
    return samples


def instance_calls(dist: pathlib.Path, blocks: int, steps: int) -> None:
    """set(4 inputs) + doStep + get(25 outputs) per step through aerialfmu.fmu's instances."""
    from aerialfmu.cosim.scenario import CONTROLLER_COMMANDS, PLANT_OUTPUTS
    from aerialfmu.fmu import load_fmu, new_instance, typed_functions

    def plant(version: int, label: str):
        u = new_instance(label, load_fmu(fmu_path(dist, "AerialManipulator", version)))
        u.out_names, u.in_names = list(PLANT_OUTPUTS), list(CONTROLLER_COMMANDS)
        u.instantiate(f"bench.{label}")
        u.setup_experiment(0.0, None)
        u.enter_initialization_mode()
        u.exit_initialization_mode()
        u.prepare_buffers()
        u.in_np[:] = [float(u.file.variables[n].start) for n in CONTROLLER_COMMANDS]  # hover thrust
        return u

    units = {
        "FMI 2.0 Fmi2Instance": plant(2, "fmi2"),
        "FMI 3.0 Fmi3Instance": plant(3, "fmi3"),
        "FMI 3.0 typed inline": plant(3, "fmi3typed"),
    }
    k = dict.fromkeys(units, 0)

    def wrapped(key):
        u = units[key]
        c, sr, ds, gr = u.component, u.set_real, u.do_step, u.get_real
        ivr, ni, ib, ovr, no, ob = u.in_vr, u.n_in, u.in_buf, u.out_vr, u.n_out, u.out_buf

        def run(n):
            k0 = k[key]
            start = time.perf_counter_ns()
            for j in range(k0, k0 + n):
                if sr(c, ivr, ni, ib) > 1 or ds(c, j * STEP, STEP, 1) > 1 or gr(c, ovr, no, ob) > 1:
                    raise RuntimeError(u.failure(f"{key}: a call failed at step {j}"))
            k[key] += n
            return (time.perf_counter_ns() - start) / n

        return run

    def inline(key):
        u = units[key]
        f = typed_functions(u.slave)
        s64, step, g64 = f["fmi3SetFloat64"], f["fmi3DoStep"], f["fmi3GetFloat64"]
        out = [ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double()]
        pe, pt, pr, pl = (ctypes.pointer(x) for x in out)
        terminate, early = out[1], out[2]
        c = u.component
        ivr, ni, ib, ovr, no, ob = u.in_vr, u.n_in, u.in_buf, u.out_vr, u.n_out, u.out_buf

        def run(n):
            k0 = k[key]
            start = time.perf_counter_ns()
            for j in range(k0, k0 + n):
                if (
                    s64(c, ivr, ni, ib, ni) > 1
                    or step(c, j * STEP, STEP, 1, pe, pt, pr, pl) > 1
                    or terminate.value
                    or early.value
                    or g64(c, ovr, no, ob, no) > 1
                ):
                    raise RuntimeError(f"{key}: a call failed at step {j}")
            k[key] += n
            return (time.perf_counter_ns() - start) / n

        return run

    runs = {key: (inline if "inline" in key else wrapped)(key) for key in units}
    samples = _interleaved(runs, blocks, steps)
    m2 = statistics.median(samples["FMI 2.0 Fmi2Instance"])
    for key, s in samples.items():
        m = statistics.median(s)
        print(
            f"{'AerialManipulator':18s} set+doStep+get {key:22s} {m / 1e3:8.2f} us [{_spread(s)}]  "
            f"vs FMI 2.0: {m / m2:.3f} ({(m - m2) / 1e3:+.2f} us)"
        )
    for u in units.values():
        u.free()


def master_loop(dist: pathlib.Path, repeats: int, stop_time: float = 5.0) -> None:
    """aerialfmu.cosim's loop per step: plant + Foftsmc, FMI 2.0 vs FMI 3.0 FMUs (interleaved)."""
    from aerialfmu.cosim import scenario

    dists = {"FMI 2.0": dist, "FMI 3.0": dist / "fmi3"}
    runs = {
        key: (
            lambda n, d=d: (
                scenario.run("Foftsmc", d, stop_time=stop_time, record_every=10).info["wall_time_loop_s"]
                * 1e9
                / round(stop_time / STEP)
            )
        )
        for key, d in dists.items()
    }
    samples = _interleaved(runs, repeats, 0)
    m2 = statistics.median(samples["FMI 2.0"])
    for key, s in samples.items():
        m = statistics.median(s)
        print(
            f"{'Foftsmc loop':18s} FMPy master per step {key:16s} {m / 1e3:8.2f} us [{_spread(s)}]  "
            f"vs FMI 2.0: {m / m2:.3f} ({(m - m2) / 1e3:+.2f} us; {repeats} runs of {stop_time:g} s)"
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dist", type=pathlib.Path, default=HERE.parent / "dist")
    parser.add_argument("--blocks", type=int, default=7)
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args()
    for name in ("AerialManipulator", "Foftsmc"):
        for version in (2, 3):
            if not fmu_path(args.dist, name, version).is_file():
                print(
                    f"bench_fmi3: {fmu_path(args.dist, name, version)} not found: run fmu-pack build", file=sys.stderr
                )
                return 1
    with open("/proc/loadavg") as f:
        print("load average:", " ".join(f.read().split()[:3]))
    for name in ("AerialManipulator", "Foftsmc"):
        bench(args.dist, name, args.blocks, args.steps)
    instance_calls(args.dist, args.blocks, args.steps)
    master_loop(args.dist, max(15, args.blocks))
    return 0


if __name__ == "__main__":
    sys.exit(main())
