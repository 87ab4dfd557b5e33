"""The comparison command (python/aerialfmu/compare.py) and the tolerances that the closed loop
passes in the other masters, against the committed references tests/reference/<controller>.csv.

Two ways of checking the references:

* bit for bit, our own masters: tests/python/test_closed_loop.py (FMPy, aerialfmu.cosim) and
  test_rust_master.py (fmu-master);
* with the comparison command, every other run, to the tolerances of TOLERANCES below: the
  Jacobi ordering (`scripts/scenario run --algorithm jacobi`), another communication step
  (0.5 ms: the controllers still sample every 1 ms), libcosim (scripts/libcosim_loop.py, Jacobi
  with nanosecond time) and fmpy.ssp (the SSP archive of scripts/ssp_build.py: Jacobi, zero
  initial connectors, accumulated time, rows labelled one step early), and the container FMU of
  fmu_manipulation_toolbox's `fmucontainer` (its C runtime steps both FMUs every 1 ms,
  Gauss-Seidel controller first, inside one FMU that FMPy simulates; it initializes the
  controller without the plant's values: 0.43 mm more z error in the take-off).

What was measured (2026-12-17, the references after the initialization fix of main 8d28327;
fmpy.ssp for all three controllers; 'container' is fmucontainer -sequential;
`dy needed` is the smallest tube
height, as a fraction of the signal's range, with which the signal has no outlier at dx = 20
of the reference's 801 samples; the metric figure is the largest |m - m_ref| beyond a relative
band of 0.5, or the largest relative difference for PID):

| run       | controller | every signal: dy needed | slow signals: dy needed | Table 3 metrics |
|-----------|------------|------------------------:|------------------------:|----------------:|
| jacobi    | PID        | 0.0021 (q)              |                         | rel. 0.0065 |
| 0.5 ms    | PID        | 0.01 (F_cd_z)           |                         | rel. 4.6e-12 |
| libcosim  | PID        | 0.01 (F_cd_z)           |                         | rel. 0.0065 |
| fmpy.ssp  | PID        | 0.0088 (F_cd_z)         |                         | rel. 0.0077 |
| container | PID        | 0.00032 (tau_z)         |                         | rel. 0.0065 |
| jacobi    | FOFTSMC    | 2.6 (x)                 | 0.038 (F)               | 0.5 + 0.0013 (theta max) |
| 0.5 ms    | FOFTSMC    | 0.67 (tau_y)            | 0.011 (F)               | 0.5 + 1.7e-05 (y max) |
| libcosim  | FOFTSMC    | 2.3 (x)                 | 0.032 (F)               | 0.5 + 0.00043 (z max) |
| fmpy.ssp  | FOFTSMC    | 5.8 (x)                 | 0.026 (F)               | 0.5 + 0.0015 (theta max) |
| container | FOFTSMC    | 0.87 (tau_z)            | 0.0077 (F)              | 0.5 + 0.00043 (z max) |
| jacobi    | FTSMC      | 9 (x)                   | 0.094 (F)               | 0.5 + 0.0067 (phi max) |
| 0.5 ms    | FTSMC      | 0.68 (tau_x)            | 0.064 (F)               | 0.5 + 3.3e-05 (y max) |
| libcosim  | FTSMC      | 9.7 (x)                 | 0.083 (F)               | 0.5 + 0.0066 (phi max) |
| fmpy.ssp  | FTSMC      | 10 (x)                  | 0.1 (F)                 | 0.5 + 0.0066 (phi max) |
| container | FTSMC      | 0.63 (tau_y)            | 0.036 (F)               | 0.5 + 0.00043 (z max) |

PID passes on every signal and every metric at a few per cent. The sliding-mode laws amplify
last-bit differences into a different relay sequence: their micrometre position errors, the
attitude and the chattering torques and coupling forces are not reproducible sample by sample
by any other master (dy of 0.6 to 10: the signals' ranges are micrometres), so for them the tube
checks the slow signals (SLOW: altitude, thrust, arm kinematics, the tracked references). The
slow tube does not tell the controllers apart (PID's reference passes it); the metrics do, with
the slack of each axis scaled to that axis's own RMS error (TOLERANCES). The Jacobi ordering's
one step of delay moves the sliding-mode laws' metrics more than a change of controller does
(measured 2026-12-25, RMS over [10, 40] s, |m - m_ref| / |m_ref|: FTSMC Jacobi against FTSMC
Gauss-Seidel x 12.4, theta 2.97; FOFTSMC's Gauss-Seidel run against FTSMC's: x 0.46, theta
0.59), so the Jacobi runs of the other masters (libcosim, fmpy.ssp) are compared with our
master's Jacobi run (x 0.02 to 0.56, theta 0.01 to 0.07), and our Jacobi run with the reference
through the slow tube only. Negative controls: at each tolerance, the other controllers' runs
of the same ordering fail (test_another_controllers_run_fails_the_stated_tolerance); the worst
passing run uses 75 % of its tolerance, the closest other controller 218 %.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))  # the script scripts/ssp_build.py

import ssp_build  # noqa: E402

from aerialfmu import compare  # noqa: E402
from aerialfmu.cosim import metrics as table3  # noqa: E402
from aerialfmu.cosim import scenario  # noqa: E402

DIST = REPO / "dist"  # replaced by the freshly built `dist` fixture (conftest.py) below
REFERENCE = REPO / "tests" / "reference"
PYTHON = sys.executable
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # the installed package, as a user runs it

SLOW = ["z", "vz", "F", "q1", "q2", "q3", "q4", "r_oc_x", "r_oc_y", "r_oc_z", "x_r", "y_r", "z_r", "psi_r"]
#: controller: (signals (None: every reference column), dy, relative band of RMS, of max,
#: slack per axis as a fraction of the reference's RMS error of that axis over [10, 40] s,
#: slack of z in m). PID: 2 % on everything. The sliding-mode laws: the slow signals' tube,
#: RMS within 50 % + a quarter of the axis's own RMS, max within 3x (its sign is that of
#: whichever relay swing is largest), z within 1 mm (the container's take-off: 0.43 mm).
TOLERANCES = {
    "Pid": (None, 0.05, 0.02, 0.02, 0.0, 0.0),
    "Foftsmc": (SLOW, 0.1, 0.5, 3.0, 0.25, 1e-3),
    "Ftsmc": (SLOW, 0.3, 0.5, 3.0, 0.25, 1e-3),
}
RUNS = ["jacobi", "step-0.5ms", "libcosim", "fmpy.ssp", "fmucontainer"]
#: The runs with the Jacobi ordering (one step of delay): for the sliding-mode laws they are
#: compared with our master's Jacobi run, whose metrics differ from the Gauss-Seidel
#: reference's by more than another controller's do (FTSMC: RMS of x 12x, of theta 3x).
JACOBI_RUNS = ("libcosim", "fmpy.ssp")


def tolerance_args(controller: str, reference: pathlib.Path, metrics: bool = True) -> list[str]:
    """The comparison command's options of the controller's tolerance against `reference`."""
    signals, dy, rms_band, max_band, fraction, z_slack = TOLERANCES[controller]
    args = ["--dy", str(dy)]
    if signals:
        args += ["--signals", ",".join(signals)]
    if not metrics:
        return [*args, "--no-metrics"]
    ref = compare.read_table(reference)
    rms = table3.compute({"time": ref.time, **{c: ref.column(c) for c in compare.METRIC_COLUMNS}})["10-40"]
    slack = {axis: (z_slack if axis == "z" else fraction * rms[axis]["rms"]) for axis in table3.AXES}
    atol = ",".join(f"{axis}={v:.6g}" for axis, v in slack.items())
    return [*args, "--metrics", "--rms-band", str(rms_band), "--max-band", str(max_band), "--metric-atol", atol]


def reference_of(controller: str, run: str, runs) -> pathlib.Path:
    if controller != "Pid" and run in JACOBI_RUNS:
        return runs[controller, "jacobi"]
    return REFERENCE / f"{controller}.csv"


@pytest.fixture(scope="module", autouse=True)
def _fresh_dist(dist):
    global DIST
    DIST = dist


def _require_fmus():
    missing = [p for p in scenario.fmu_paths(DIST, scenario.CONTROLLERS).values() if not p.is_file()]
    if missing:
        pytest.fail(
            f"FMUs missing: {', '.join(map(str, missing))}; build them: cargo run --release -p fmu-pack -- build"
        )


def cli(*args) -> subprocess.CompletedProcess:
    return subprocess.run([PYTHON, "-m", "aerialfmu.compare", *map(str, args)], env=ENV, capture_output=True, text=True)


# ---- the command on files made up here --------------------------------------------------------


def test_reference_against_itself_passes_in_a_thin_tube():
    ref = REFERENCE / "Pid.csv"
    r = cli(ref, ref, "--dy", "1e-12", "--rms-band", "0", "--max-band", "0", "--metric-atol", "0")
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.rstrip().endswith("PASS") and "theta" in r.stdout and "10-40" in r.stdout


def _perturbed(tmp_path, name: str, t_from: float, delta: float, units: bool = True) -> pathlib.Path:
    """tests/reference/Pid.csv with `delta` added to column `name` from `t_from` on."""
    ref = compare.read_table(REFERENCE / "Pid.csv")
    data = ref.data.copy()
    data[ref.time >= t_from, ref.names.index(name)] += delta
    path = tmp_path / "perturbed.csv"
    header = ",".join(ref.names) + ("\n" + ",".join(ref.units) if units else "")
    np.savetxt(path, data, fmt="%.17g", delimiter=",", header=header, comments="")
    return path


def test_a_step_in_one_signal_fails_and_is_named(tmp_path):
    path = _perturbed(tmp_path, "theta", 20.0, 0.01, units=False)  # names-only CSV, as other tools write
    js = tmp_path / "report.json"
    r = cli(path, REFERENCE / "Pid.csv", "--json", js)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "worst signal: theta" in r.stdout and r.stdout.rstrip().endswith("checks failed")
    import json

    report = json.loads(js.read_text())
    failed = [s["name"] for s in report["signals"] if not s["passed"]]
    assert failed == ["theta"]
    theta = next(s for s in report["signals"] if s["name"] == "theta")
    assert theta["worst_time"] >= 20.0 and theta["dy_needed"] > 0.1
    assert any(m["axis"] == "theta" and not m["passed"] for m in report["metrics"])  # the RMS moved too
    # The same file passes with a tube tall enough, and without the metrics.
    r = cli(path, REFERENCE / "Pid.csv", "--dy", str(1.05 * theta["dy_needed"]), "--no-metrics")
    assert r.returncode == 0, r.stdout


def test_all_samples_sees_what_falls_between_the_reference_times(tmp_path):
    """A 10 ms result (the reference interpolated) with a spike between two reference samples:
    invisible at the reference's times (default), an outlier with --all-samples."""
    ref = compare.read_table(REFERENCE / "Pid.csv")
    t = np.round(np.arange(0.0, ref.time[-1] + 5e-3, 0.01), 9)
    data = np.column_stack([t] + [np.interp(t, ref.time, ref.data[:, j]) for j in range(1, len(ref.names))])
    k = int(np.searchsorted(t, 20.02))
    data[k, ref.names.index("theta")] += 0.05
    path = tmp_path / "fine.csv"
    np.savetxt(path, data, fmt="%.17g", delimiter=",", header=",".join(ref.names), comments="")
    assert cli(path, REFERENCE / "Pid.csv", "--dy", "1e-9", "--no-metrics").returncode == 0
    r = cli(path, REFERENCE / "Pid.csv", "--dy", "1e-9", "--no-metrics", "--all-samples")
    assert r.returncode == 1 and "worst signal: theta" in r.stdout and "t = 20.02 s" in r.stdout, r.stdout


def test_a_result_that_stops_early_fails(tmp_path):
    ref = compare.read_table(REFERENCE / "Pid.csv")
    path = tmp_path / "short.csv"
    np.savetxt(path, ref.data[ref.time <= 30.0], fmt="%.17g", delimiter=",", header=",".join(ref.names), comments="")
    assert cli(path, REFERENCE / "Pid.csv").returncode == 1


def test_strip_prefix(tmp_path):
    ref = compare.read_table(REFERENCE / "Pid.csv")
    path = tmp_path / "prefixed.csv"
    names = ["time"] + [f"plant.{n}" for n in ref.names[1:]]
    np.savetxt(path, ref.data, fmt="%.17g", delimiter=",", header=",".join(names), comments="")
    assert cli(path, REFERENCE / "Pid.csv").returncode == 2  # no column 'x'
    assert cli(path, REFERENCE / "Pid.csv", "--strip-prefix").returncode == 0


@pytest.mark.parametrize(
    "args, message",
    [
        (["nowhere.csv", REFERENCE / "Pid.csv"], "cannot read nowhere.csv"),
        ([REFERENCE / "Pid.csv", REFERENCE / "Pid.csv", "--signals", "x,thetta"], "no column 'thetta'"),
        ([REFERENCE / "Pid.csv", REFERENCE / "Pid.csv", "--dy", "-1"], "expected a number >= 0"),
        ([REFERENCE / "Pid.csv", REFERENCE / "Pid.csv", "--metric-atol", "x=1e-6,q=1"], "unknown axis 'q'"),
        ([REFERENCE / "Pid.csv", REPO / "README.md"], "README.md"),
    ],
)
def test_bad_requests_exit_2(args, message):
    r = cli(*args)
    assert r.returncode == 2 and message in r.stderr, r.stderr


def test_missing_metric_columns_with_metrics_is_a_bad_request(tmp_path):
    ref = compare.read_table(REFERENCE / "Pid.csv")
    keep = [0] + [ref.names.index(n) for n in ("x", "z")]
    path = tmp_path / "xz.csv"
    np.savetxt(path, ref.data[:, keep], fmt="%.17g", delimiter=",", header="time,x,z", comments="")
    assert cli(path, path).returncode == 0  # metrics only when both have the columns
    r = cli(path, path, "--metrics")
    assert r.returncode == 2 and "x_r" in r.stderr


# ---- the other masters against the committed references ----------------------------------------


def build_container(controller: str, directory: pathlib.Path) -> pathlib.Path:
    """The closed loop as a container FMU of fmu_manipulation_toolbox's `fmucontainer`: its own C
    runtime (binaries/linux64/<name>.so is the toolbox's container.so) loads both FMUs and steps
    them every 1 ms in the order listed, controller first, each with the other's latest outputs
    (`-sequential`: Gauss-Seidel, as aerialfmu.cosim); ports of the same name are linked
    (auto-link); every output of both FMUs is exposed by name."""
    import fmpy

    directory.mkdir(parents=True, exist_ok=True)
    rules = ["rule;from_fmu;from_port;to_fmu;to_port"]
    fmus = [f"{controller}.fmu", f"{scenario.PLANT}.fmu"]
    for fmu in fmus:
        shutil.copy(DIST / fmu, directory / fmu)
        rules.append(f"FMU;{fmu};;;")
    for fmu in fmus:
        rules += [
            f"OUTPUT;{fmu};{v.name};;{v.name}"
            for v in fmpy.read_model_description(str(DIST / fmu)).modelVariables
            if v.causality == "output"
        ]
    description = directory / f"{controller}Loop.csv"
    description.write_text("\n".join(rules) + "\n")
    r = subprocess.run(
        [
            str(pathlib.Path(PYTHON).parent / "fmucontainer"),
            "-container",
            f"{description}:{scenario.STEP}",
            "-fmu-directory",
            str(directory),
            "-sequential",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return description.with_suffix(".fmu")


def _write_container_result(controller: str, path: pathlib.Path) -> None:
    import fmpy

    container = build_container(controller, path.parent / f"{controller}_container")
    r = fmpy.simulate_fmu(str(container), stop_time=scenario.STOP_TIME, output_interval=scenario.REFERENCE_EVERY)
    np.savetxt(path, np.array(r.tolist()), fmt="%.17g", delimiter=",", header=",".join(r.dtype.names), comments="")


def _write_ssp_result(controller: str, path: pathlib.Path) -> None:
    from fmpy.ssp.simulation import simulate_ssp

    ssp = ssp_build.build_ssp(controller, DIST, path.with_suffix(".ssp"))
    r = simulate_ssp(str(ssp), stop_time=scenario.STOP_TIME, step_size=scenario.STEP)
    # Connectors are 'component.name'; take each output from the unit that computes it (the
    # input connectors of the other unit carry the same values one exchange later).
    names = ["time"] + scenario.REFERENCE_COLUMNS
    cols = [r["time"]] + [r[("plant." if n in scenario.PLANT_OUTPUTS else "controller.") + n] for n in names[1:]]
    np.savetxt(path, np.column_stack(cols), fmt="%.17g", delimiter=",", header=",".join(names), comments="")


@pytest.fixture(scope="module")
def other_runs(tmp_path_factory) -> dict[tuple[str, str], pathlib.Path]:
    """{(controller, run): result CSV}, 40 s each."""
    _require_fmus()
    d = tmp_path_factory.mktemp("other_runs")
    out = {}
    for c in scenario.CONTROLLERS:
        out[c, "jacobi"] = d / f"{c}_jacobi.csv"
        jacobi = scenario.Settings(algorithm="jacobi")
        scenario.run(c, DIST, record_every=50, settings=jacobi).write_csv(out[c, "jacobi"])  # every 50 ms
        out[c, "step-0.5ms"] = d / f"{c}_h05.csv"
        scenario.run(c, DIST, step=5e-4, record_every=100).write_csv(out[c, "step-0.5ms"])
        out[c, "libcosim"] = d / f"{c}_libcosim.csv"
        proc = subprocess.run(
            [
                PYTHON,
                str(REPO / "scripts" / "libcosim_loop.py"),
                c,
                "--dist",
                str(DIST),
                "--out",
                str(out[c, "libcosim"]),
            ],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert proc.returncode == 0, proc.stderr[-3000:]
        out[c, "fmucontainer"] = d / f"{c}_container.csv"
        _write_container_result(c, out[c, "fmucontainer"])
        out[c, "fmpy.ssp"] = d / f"{c}_ssp.csv"
        _write_ssp_result(c, out[c, "fmpy.ssp"])
    return out


@pytest.mark.parametrize("run", RUNS)
@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_other_runs_pass_the_stated_tolerance(other_runs, controller, run):
    reference = reference_of(controller, run, other_runs)
    # Our Jacobi run against the Gauss-Seidel reference: for the sliding-mode laws the slow
    # signals' tube only (the Jacobi runs' metrics are checked against it, above).
    metrics = controller == "Pid" or run != "jacobi"
    args = [str(other_runs[controller, run]), str(reference), *tolerance_args(controller, reference, metrics)]
    assert compare.main(args) == 0


@pytest.mark.parametrize("run", ["step-0.5ms", "libcosim"])  # a Gauss-Seidel run, a Jacobi run
@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_another_controllers_run_fails_the_stated_tolerance(other_runs, controller, run):
    """Negative controls: at the controller's tolerance, the same kind of run of each other
    controller (the committed reference for the Gauss-Seidel runs, our Jacobi run for the
    Jacobi ones) fails."""
    reference = reference_of(controller, run, other_runs)
    for other in scenario.CONTROLLERS:
        if other == controller:
            continue
        theirs = reference_of(other, run, other_runs) if controller != "Pid" else REFERENCE / f"{other}.csv"
        args = [str(theirs), str(reference), *tolerance_args(controller, reference)]
        assert compare.main(args) == 1, f"{other}'s run passes {controller}'s tolerance"


@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_jacobi_differs_from_the_reference(other_runs, controller):
    """The tube is not vacuous: the Jacobi run fails a tube 100x thinner than its tolerance."""
    signals, dy = TOLERANCES[controller][:2]
    args = [other_runs[controller, "jacobi"], REFERENCE / f"{controller}.csv", "--dy", dy / 100, "--no-metrics"]
    if signals:
        args += ["--signals", ",".join(signals)]
    assert compare.main(list(map(str, args))) == 1


def test_fmucontainer_steps_with_its_own_runtime(tmp_path):
    """The container's binary is the toolbox's C runtime, and both of our FMUs ride inside it."""
    import fmu_manipulation_toolbox

    _require_fmus()
    container = build_container("Pid", tmp_path)
    runtime = pathlib.Path(fmu_manipulation_toolbox.__file__).parent / "resources" / "linux64" / "container.so"
    with zipfile.ZipFile(container) as zf:
        names = zf.namelist()
        assert zf.read("binaries/linux64/PidLoop.so") == runtime.read_bytes()
    for fmu in ("Pid", scenario.PLANT):
        assert any(n.endswith(f"binaries/linux64/{fmu}.so") and n.startswith("resources/") for n in names), names
