"""The Python masters and the SSP writer on the FMI 3.0 FMUs (dist/fmi3/): the same numbers as
on the FMI 2.0 FMUs (dist/), bit for bit (numpy array_equal on the uint64 bit patterns):

- the FMPy master (aerialfmu.cosim, Fmi3Instance on FMU3Slave): the closed loop of each
  controller, Gauss-Seidel and Jacobi, 5 s, with start values of both FMI 3.0 types set
  (Float64, Int32); mixed pairs through the scenario CLI (--dist, --plant-dist);
- the batch runner (aerialfmu-batch): a small sweep with FMI 3.0 FMUs, warm-started from FMI 3.0
  serialized states, and with a mixed pair, gives exactly the FMI 2.0 metrics;
- the SSP writer (scripts/ssp_build.py) with FMI 3.0 FMUs: the SSD validates against the SSP
  1.0 schema and is the FMI 2.0 one byte for byte; the FMUs it contains, wired as its
  Connections say, run in the FMPy master and give the scenario's numbers. The importers that
  cannot run them are checked to say so: fmpy.ssp (FMU2Slave only) and libcosim (FMI 1.0/2.0;
  scripts/libcosim_loop.py refuses before libcosimpy would crash).

(test_fmi3.py does the same comparisons with plain FMPy loops; this file tests our masters.)
Run from the repository root:
    .venv/bin/python -m pytest tests/python/test_fmi3_masters.py -q
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from aerialfmu.batch import cli as batch_cli
from aerialfmu.batch import results as results_mod
from aerialfmu.batch import sweep as sweep_mod
from aerialfmu.batch.execute import run_sweep
from aerialfmu.cosim import cli as cosim_cli
from aerialfmu.cosim import scenario
from aerialfmu.cosim.master import CoSimulation
from aerialfmu.cosim.result import Result
from aerialfmu.errors import CosimError
from aerialfmu.fmu import Fmi2Instance, Fmi3Instance, is_real, load_fmu, new_instance, unit_of

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))
import ssp_build  # noqa: E402

T = 5.0  # s: bit identity is the claim, the take-off is enough to see any difference


def assert_same_bits(a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert a.shape == b.shape, f"{what}: shapes {a.shape} vs {b.shape}"
    ba = np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)
    bb = np.ascontiguousarray(b, dtype=np.float64).view(np.uint64)
    if not np.array_equal(ba, bb):
        k = tuple(np.argwhere(ba != bb)[0])
        pytest.fail(f"{what}: first difference at (row, column) {k}: {a[k]!r} vs {b[k]!r}")


def assert_same_result(a: Result, b: Result, what: str) -> None:
    assert a.names == b.names and a.units == b.units, what
    assert np.isfinite(a.data).all(), what
    assert_same_bits(a.data, b.data, what)


# ------------------------------------------------------------------------------------------
# aerialfmu.fmu


def test_load_fmu_and_instances_by_version(dist):
    """fmi_version, the instance class, and the variable helpers that hide the type names."""
    f2, f3 = load_fmu(dist / "AerialManipulator.fmu"), load_fmu(dist / "fmi3" / "AerialManipulator.fmu")
    assert (f2.fmi_version, f3.fmi_version) == ("2.0", "3.0")
    assert type(new_instance("p", f2)) is Fmi2Instance and type(new_instance("p", f3)) is Fmi3Instance
    for name, v2 in f2.variables.items():
        v3 = f3.variables[name]
        assert (is_real(v2), unit_of(v2)) == (is_real(v3), unit_of(v3)), name
    assert f3.variables["x"].type == "Float64" and unit_of(f3.variables["x"]) == "m"


# ------------------------------------------------------------------------------------------
# the FMPy master


@pytest.mark.parametrize(
    "controller,algorithm,sets",
    [
        ("Foftsmc", "gauss-seidel", ["plant.arm_t0=2.0", "plant.arm_start_mode=2", "controller.h1_x=0.03"]),
        ("Ftsmc", "gauss-seidel", []),
        ("Pid", "gauss-seidel", []),
        ("Foftsmc", "jacobi", []),
    ],
)
def test_master_closed_loop_fmi3_equals_fmi2(dist, controller, algorithm, sets):
    """aerialfmu.cosim with FMI 3.0 plant + controller against FMI 2.0 ones, 5 s at 1 ms."""
    runs = {}
    for version, d in (("2.0", dist), ("3.0", dist / "fmi3")):
        settings = scenario.parse_set(sets)
        settings.algorithm = algorithm
        r = scenario.run(controller, d, stop_time=T, settings=settings)
        assert set(r.info["fmi_versions"].values()) == {version}
        runs[version] = r
    assert_same_result(runs["2.0"], runs["3.0"], f"{controller} {algorithm}, FMI 2.0 vs FMI 3.0")


def test_mixed_pairs_through_the_scenario_cli(dist, tmp_path):
    """aerialfmu-scenario run with --dist / --plant-dist: FMI 3.0, and both mixed pairs, write
    the FMI 2.0 run's CSV numbers."""
    fmi3 = dist / "fmi3"
    runs = {"fmi2": (dist, None), "fmi3": (fmi3, None), "plant3": (dist, fmi3), "controller3": (fmi3, dist)}
    results = {}
    for label, (d, plant_d) in runs.items():
        args = [
            "run",
            "--controllers",
            "Pid",
            "--stop-time",
            "3",
            "--dist",
            str(d),
            "--out",
            str(tmp_path / label),
            "--no-figure",
            "--no-progress",
        ] + (["--plant-dist", str(plant_d)] if plant_d else [])
        assert cosim_cli.main(args) == 0, label
        results[label] = Result.read_csv(tmp_path / label / "Pid.csv")
    for label in ("fmi3", "plant3", "controller3"):
        assert_same_result(results["fmi2"], results[label], f"scenario CLI, {label} vs FMI 2.0")


def test_fmi3_failures_are_named_by_their_fmi3_functions(dist, tmp_path):
    """A plant that diverges (arm_q2_omega = 1e200 from 0.1 s): the FMPy master's error and the
    batch runner's error row name fmi3DoStep and carry the FMU's log."""
    plant, pid = dist / "fmi3" / "AerialManipulator.fmu", dist / "fmi3" / "Pid.fmu"
    bad = {"arm_q2_omega": 1e200, "arm_t0": 0.1}
    with pytest.raises(
        CosimError,
        match=r"(?s)^plant \(AerialManipulator\): fmi3DoStep returned Error at t = 0\.099\n.*became non-finite",
    ):
        CoSimulation({"controller": pid, "plant": plant}, start_values={"plant": bad}).run(1.0, 1e-3)
    sw = sweep_mod.from_dict(
        {
            "sweep": {"controller": "Pid", "stop_time": 1.0},
            "fixed": {"plant.arm_t0": 0.1},
            "parameters": {"plant.arm_q2_omega": {"values": [1.0, 1e200]}},
        },
        dist=dist / "fmi3",
    )
    rows = run_sweep(sw, tmp_path / "out", serial=True, progress=False, plot=False).rows
    assert [r["status"] for r in rows] == ["ok", "error"]
    assert "plant (AerialManipulator): fmi3DoStep returned Error at t = 0.099" in rows[1]["error"]
    assert "non-finite" in rows[1]["error"]


# ------------------------------------------------------------------------------------------
# the batch runner

SWEEP = """
[sweep]
controller = "Foftsmc"
stop_time = 11.0
step = 1e-3
mode = "grid"
warm_start_until = 9.0
[parameters."plant.arm_q1_amplitude"]
values = [0.2, 0.9]
[parameters."plant.arm_q2_omega"]
values = [1.0, 2.5]
"""


def metric_bits(rows: list[dict]) -> dict[str, np.ndarray]:
    assert rows and {r["status"] for r in rows} == {"ok"}, [r["error"] for r in rows]
    return {r["case_id"]: np.array([float(r[c]) for c in sorted(r) if "@" in c]).view(np.uint64) for r in rows}


def test_batch_sweep_fmi3_gives_the_fmi2_metrics(dist, tmp_path):
    """4 cases of 11 s: FMI 2.0 cold (the reference), FMI 3.0 through the CLI (warm start from
    FMI 3.0 serialized states at 9 s), and a mixed pair (FMI 3.0 plant, cold): the same metrics."""
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(SWEEP)
    ref = run_sweep(
        sweep_mod.load(sweep_file, dist), tmp_path / "fmi2", serial=True, cold=True, progress=False, plot=False
    )
    expected = metric_bits(ref.rows)
    assert len(expected) == 4

    args = [
        "run",
        str(sweep_file),
        "--out",
        str(tmp_path / "fmi3"),
        "--dist",
        str(dist / "fmi3"),
        "--serial",
        "--no-progress",
    ]
    assert batch_cli.main(args) == 0
    rows = results_mod.read(tmp_path / "fmi3" / "results.csv")[1]
    assert {r["warm_start"] for r in rows} == {"true"}
    got = metric_bits(rows)
    mixed = run_sweep(
        sweep_mod.load(sweep_file, dist, plant_dist=dist / "fmi3"),
        tmp_path / "mixed",
        serial=True,
        cold=True,
        progress=False,
        plot=False,
    )
    for label, bits in (("FMI 3.0, warm", got), ("FMI 3.0 plant + FMI 2.0 controller", metric_bits(mixed.rows))):
        assert set(bits) == set(expected), label
        for cid in expected:
            assert np.array_equal(bits[cid], expected[cid]), f"{label}: case {cid}"


# ------------------------------------------------------------------------------------------
# the SSP writer


def _run_ssp_with_master(ssp: pathlib.Path, work: pathlib.Path, stop_time: float) -> Result:
    """The FMUs an SSP contains, wired by its Connections, in the FMPy master: components in
    SSD order (Gauss-Seidel, as the scenario), every output connector recorded."""
    from fmpy.ssp.ssd import find_components, get_connections, read_ssd

    ssd = read_ssd(str(ssp))  # validates SystemStructure.ssd against the SSP 1.0 schema
    comps = find_components(ssd.system)
    with zipfile.ZipFile(ssp) as zf:
        zf.extractall(work)
    units = {c.name: work / c.source for c in comps}
    connections = [f"{a.parent.name}.{a.name}->{b.parent.name}.{b.name}" for a, b in get_connections(ssd.system)]
    record = [f"{c.name}.{x.name}" for c in reversed(comps) for x in c.connectors if x.kind == "output"]
    sim = CoSimulation(units, connections=connections, auto_connect=False, record=record)
    return sim.run(stop_time, 1e-3)


def test_ssp_writer_with_fmi3_fmus(dist, tmp_path):
    """The SSP of the FMI 3.0 FMUs: schema-valid, the same SSD as the FMI 2.0 one, and its FMUs
    as wired there give the scenario's numbers (the FMI 2.0 FMPy master run) bit for bit."""
    paths = {
        v: ssp_build.build_ssp("Foftsmc", d, tmp_path / f"Loop{v}.ssp") for v, d in ((2, dist), (3, dist / "fmi3"))
    }
    ssd = {}
    for v, p in paths.items():
        with zipfile.ZipFile(p) as zf:
            ssd[v] = zf.read("SystemStructure.ssd")
            assert zf.read("resources/Foftsmc.fmu") == (dist / ("fmi3" if v == 3 else "") / "Foftsmc.fmu").read_bytes()
    assert ssd[3] == ssd[2]
    r3 = _run_ssp_with_master(paths[3], tmp_path / "x3", T)
    assert {load_fmu(p).fmi_version for p in r3.info["fmus"].values()} == {"3.0"}
    reference = scenario.run("Foftsmc", dist, stop_time=T)
    assert_same_result(reference, r3, "SSP (FMI 3.0 FMUs) in the FMPy master vs the FMI 2.0 scenario")

    # a mixed pair (the CLI's --plant-dist): the plant FMI 3.0, the controller FMI 2.0
    mixed = tmp_path / "mixed.ssp"
    assert ssp_build.main(["Pid", "--dist", str(dist), "--plant-dist", str(dist / "fmi3"), "--out", str(mixed)]) == 0
    with zipfile.ZipFile(mixed) as zf:
        assert zf.read("SystemStructure.ssd").decode().count("application/x-fmu-sharedlibrary") == 2
        assert zf.read("resources/AerialManipulator.fmu") == (dist / "fmi3" / "AerialManipulator.fmu").read_bytes()
        assert zf.read("resources/Pid.fmu") == (dist / "Pid.fmu").read_bytes()

    # fmpy.ssp (0.3.32) opens every FMU with FMU2Slave: it cannot run FMI 3.0 components
    from fmpy.ssp.simulation import simulate_ssp

    with pytest.raises(Exception, match=r"^Cannot find shared library .*/binaries/linux64/Foftsmc\.so\.$") as e:
        simulate_ssp(str(paths[3]), stop_time=0.01, step_size=1e-3)
    # fmpy raises a bare Exception; its message names the FMI 2.0 binary it looked for (the
    # first component, the controller): the FMI 3.0 FMU has binaries/x86_64-linux instead.
    assert e.type is Exception


def test_libcosim_loop_refuses_fmi3_fmus(dist):
    """libcosim (libcosimpy 0.0.6) runs FMI 1.0/2.0 only and crashes on an FMI 3.0 FMU: the
    script says so and exits 1 instead."""
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "scripts" / "libcosim_loop.py"),
            "Pid",
            "--dist",
            str(dist / "fmi3"),
            "--stop-time",
            "0.01",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 1, done.stderr[-2000:]
    assert "FMI 3.0 FMU" in done.stderr and "FMI 1.0 and 2.0 FMUs only" in done.stderr
