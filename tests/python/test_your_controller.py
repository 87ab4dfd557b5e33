"""A controller FMU from an exporter nobody on the team wrote, on the paper's benchmark
(docs/your-controller.md): PythonFMU (FMI 2.0) and PythonFMU3 (FMI 3.0) build the committed
examples/your-controller/ sources here, at test time, and each FMU goes through the scenario
(Table 3, Figure 3, metrics.json), fmu-master, a sweep and a small study.

* The scenario's reference is the one every run is scored against; the shipped controllers'
  own x_r, y_r, z_r, psi_r equal it bit for bit at the default step, from any initial pose.
* A controller with other variable names runs through a mapping file, bit for bit as the
  named one.
* Bad controllers, built here on purpose: one without a command output is refused before
  anything runs, naming it; one that fails in mid-run fails with its own message; in a sweep
  on Dask one that fails, one that makes the plant diverge, one that aborts its process and
  one that hangs lose only their own cases, the others unchanged bit for bit.
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

from aerialfmu.cosim import reference, scenario
from aerialfmu.cosim.result import Result

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples" / "your-controller"
BIN = REPO / ".venv" / "bin"
ENV = {**{k: v for k, v in os.environ.items() if k != "PYTHONPATH"}, "PATH": f"{BIN}:{os.environ['PATH']}"}

#: A controller that fails, diverges or aborts from t = 1 s (PythonFMU), from the PD law.
FAULTY = """
import os
from pd_law import PdHoverLaw
from pythonfmu import Fmi2Causality, Fmi2Slave, Real
from pythonfmu.enums import Fmi2Status

INPUTS = ("x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r")
OUTPUTS = {outputs}


class {name}(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.law = PdHoverLaw()
        for name in INPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        for name, start in zip(OUTPUTS, self.law.hover()):
            setattr(self, name, start)
            self.register_variable(Real(name, causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        if current_time >= 1.0:
            {fault}
        m = {{name: getattr(self, name) for name in INPUTS}}
        for name, value in zip(OUTPUTS, self.law.update(current_time, m)):
            setattr(self, name, value)
        return True
"""
ALL_OUTPUTS = ("F", "tau_x", "tau_y", "tau_z")
FAULTS = {
    "NoYawTorque": (ALL_OUTPUTS[:3], "pass"),
    "FailsAtOne": (ALL_OUTPUTS, 'self.log("rotor 3 saturated at t = 1 s", Fmi2Status.error)\n            return False'),
    "AbortsAtOne": (ALL_OUTPUTS, "os.abort()"),
    "HangsAtOne": (ALL_OUTPUTS, "import time; time.sleep(3600)"),
    "DivergesAtOne": (ALL_OUTPUTS, "self.F, self.tau_x = 1e9, 1e9\n            return True"),
}


def _build(tool: str, script: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    work = out / f"src-{script.stem}"
    work.mkdir(parents=True, exist_ok=True)
    shutil.copy(EXAMPLES / "pd_law.py", work)
    shutil.copy(script, work)
    proc = subprocess.run(
        [str(BIN / tool), "build", "-f", script.name, "pd_law.py", "--no-external-tool", "-d", str(out)],
        cwd=work,
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    fmus = sorted(out.glob("*.fmu"), key=lambda p: p.stat().st_mtime)
    return fmus[-1]


@pytest.fixture(scope="module")
def user_fmus(tmp_path_factory) -> dict[str, pathlib.Path]:
    """{name: .fmu} of the examples and the faulty controllers, built with PythonFMU(3)."""
    out = tmp_path_factory.mktemp("user-fmus")
    fmus = {
        "PdHover": _build("pythonfmu", EXAMPLES / "pd_hover_fmi2.py", out),
        "PdHover3": _build("pythonfmu3", EXAMPLES / "pd_hover_fmi3.py", out),
        "PdHoverRenamed": _build("pythonfmu", EXAMPLES / "pd_hover_renamed.py", out),
    }
    for name, (outputs, fault) in FAULTS.items():
        script = out / f"{name.lower()}.py"
        script.write_text(FAULTY.format(name=name, outputs=outputs, fault=fault))
        fmus[name] = _build("pythonfmu", script, out)
    for name, path in fmus.items():
        assert path.name == f"{name}.fmu", (name, path)
    return fmus


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _scenario(*args: str, cwd=REPO) -> subprocess.CompletedProcess:
    quiet = ["--no-progress"] if args[0] == "run" else []
    return subprocess.run(
        [str(BIN / "aerialfmu-scenario"), *args, *quiet], cwd=cwd, capture_output=True, text=True, env=ENV
    )


@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_shipped_controllers_publish_the_scenarios_reference(dist, controller):
    settings = scenario.Settings(values={"plant": {"x0": 1e-9, "y0": -2e-9, "z0": -3e-10, "psi0": 2e-9}})
    r = scenario.run(controller, dist, stop_time=6.0, settings=settings)
    ours = reference.PAPER.columns(r)
    for n in reference.COLUMNS:  # the controller's own outputs against the scenario's reference
        np.testing.assert_array_equal(_bits(r[n]), _bits(ours[n]), err_msg=n)
    assert np.any(r["z_r"][1:] != r["z_r"][0])  # the take-off is in the window: a real comparison


def test_reference_settings_move_the_shipped_controllers_too(dist):
    settings = scenario.parse_set(["reference.duration=3", "reference.target_z=-2"])
    r = scenario.run("Pid", dist, stop_time=4.0, settings=settings)
    np.testing.assert_array_equal(_bits(r["z_r"]), _bits(settings.reference.columns(r)["z_r"]))
    assert r["z_r"][-1] == -2.0


def test_pythonfmu_controller_on_table3_and_figure3(dist, user_fmus, tmp_path):
    out = tmp_path / "out"
    proc = _scenario(
        "run", "--dist", str(dist), "--controllers", f"Foftsmc,{user_fmus['PdHover']}", "--stop-time", "12",
        "--out", str(out),
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    table = (out / "table3.md").read_text()
    cells = [[c.strip() for c in line.split("|")[1:-1]] for line in table.splitlines() if line.startswith("| ")]
    assert sum(1 for c in cells if c[1] == "PdHover" and c[0].endswith(")")) == 6, table  # a row per axis
    assert any(c[0].startswith("[10, 12]") and "PdHover" in c[1:] for c in cells), table  # best on some axis
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["metrics"]) == {"Foftsmc", "PdHover"}
    late = doc["metrics"]["PdHover"]["10-12"]
    assert 0 < late["z"]["rms"] < 5e-3 and 0 < late["x"]["rms"] < 5e-3  # it hovers, millimetres off
    assert (out / "figure3.png").stat().st_size > 10_000
    # The report of the run's CSVs, as any master's, gives the same Table 3 (its rows).
    again = _scenario("report", "--out", str(tmp_path / "again"), "--no-figure", *(
        f"{c}={out / f'{c}.csv'}" for c in ("Foftsmc", "PdHover")))  # fmt: skip
    assert again.returncode == 0, again.stderr
    again_rows = [line for line in (tmp_path / "again" / "table3.md").read_text().splitlines() if line.startswith("|")]
    assert again_rows == [line for line in table.splitlines() if line.startswith("|")]


def test_pythonfmu3_controller_fmi3(dist, user_fmus):
    r = scenario.run(str(user_fmus["PdHover3"]), dist / "fmi3", stop_time=11.0)
    assert r.info["controller"] == "PdHover3"
    from aerialfmu.cosim import metrics

    m = metrics.compute(r)["10-11"]
    assert 0 < m["z"]["rms"] < 5e-3, m["z"]


def test_fmu_master_runs_a_pythonfmu_controller_bit_for_bit(dist, master_bin, user_fmus, tmp_path):
    csv = tmp_path / "master.csv"
    proc = subprocess.run(
        [str(master_bin), "run", "--plant", str(dist / "AerialManipulator.fmu"), "--controller",
         str(user_fmus["PdHover"]), "--stop-time", "2", "--out", str(csv)],
        capture_output=True, text=True, env=ENV,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    ours = scenario.run(str(user_fmus["PdHover"]), dist, stop_time=2.0)
    theirs = Result.read_csv(csv)
    for n in ("x", "y", "z", "phi", "theta", "psi", "F", "tau_x"):
        np.testing.assert_array_equal(_bits(theirs[n]), _bits(ours[n]), err_msg=n)


def test_fmu_master_names_the_missing_libpython(dist, master_bin, user_fmus):
    env = {**ENV, "FMU_MASTER_LIBPYTHON": "/nonexistent/libpython3.so"}
    proc = subprocess.run(
        [str(master_bin), "run", "--plant", str(dist / "AerialManipulator.fmu"), "--controller",
         str(user_fmus["PdHover"]), "--stop-time", "0.01"],
        capture_output=True, text=True, env=env,
    )  # fmt: skip
    assert proc.returncode == 1
    assert "leaves the Python C API to its host" in proc.stderr and "/nonexistent/libpython3.so" in proc.stderr


def test_other_names_through_a_mapping_file(dist, user_fmus):
    named = scenario.run(str(user_fmus["PdHover"]), dist, stop_time=2.0)
    settings = scenario.load_config(EXAMPLES / "renamed.toml")
    mapped = scenario.run(str(user_fmus["PdHoverRenamed"]), dist, stop_time=2.0, settings=settings)
    for n in ("x", "z", "theta", "psi"):
        np.testing.assert_array_equal(_bits(mapped[n]), _bits(named[n]), err_msg=n)


def test_unmapped_names_are_refused_before_anything_runs(dist, user_fmus, tmp_path):
    proc = _scenario("run", "--dist", str(dist), "--controllers", str(user_fmus["PdHoverRenamed"]),
                     "--out", str(tmp_path / "out"))  # fmt: skip
    assert proc.returncode == 2
    assert "drives no plant input F, tau_x, tau_y, tau_z" in proc.stderr
    assert not (tmp_path / "out").exists()


def test_missing_output_is_named_before_anything_runs(dist, user_fmus, tmp_path):
    proc = _scenario("run", "--dist", str(dist), "--controllers", f"Pid,{user_fmus['NoYawTorque']}",
                     "--out", str(tmp_path / "out"))  # fmt: skip
    assert proc.returncode == 2
    assert "controller NoYawTorque drives no plant input tau_z" in proc.stderr
    assert not (tmp_path / "out").exists()  # not even the Pid run


def test_error_in_mid_run_fails_with_the_fmus_message(dist, user_fmus, tmp_path):
    proc = _scenario("run", "--dist", str(dist), "--controllers", str(user_fmus["FailsAtOne"]),
                     "--stop-time", "2", "--out", str(tmp_path / "out"))  # fmt: skip
    assert proc.returncode == 1
    assert "rotor 3 saturated at t = 1 s" in proc.stderr


SWEEP = """
[sweep]
controller = {controllers}
stop_time = 2.0
mode = "grid"
[parameters."plant.arm_q1_amplitude"]
min = 0.1
max = 0.5
num = {num}
"""


def _sweep(folder: pathlib.Path, controllers: list[str], num: int, *extra: str) -> list[dict]:
    sweep = folder / f"sweep-{num}.toml"
    sweep.write_text(SWEEP.format(controllers=json.dumps(controllers), num=num))
    out = folder / f"out-{num}"
    proc = subprocess.run(
        [str(BIN / "aerialfmu-batch"), "run", str(sweep), "--out", str(out), "--no-progress", "--workers", "2",
         "--cold", *extra],
        cwd=REPO, capture_output=True, text=True, env=ENV,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    import csv

    with open(out / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


def _metric_bits(rows: list[dict], label: str) -> dict[str, str]:
    cols = [k for k in rows[0] if "@" in k]
    return {r["case_id"]: ",".join(r[c] for c in cols) for r in rows if r["controller"] == label}


def test_sweep_with_controllers_by_path_and_bad_ones_isolated(dist, user_fmus, tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    for name in ("PdHover", "FailsAtOne", "DivergesAtOne", "AbortsAtOne", "HangsAtOne"):
        shutil.copy(user_fmus[name], models)
    work = tmp_path / "sweeps"
    work.mkdir()  # the FMU paths are relative to the sweep file's folder
    clean = _sweep(work, ["Pid", "../models/PdHover.fmu"], 10, "--dist", str(dist))
    assert len(clean) == 20 and all(r["status"] == "ok" for r in clean), clean
    assert {r["controller"] for r in clean} == {"Pid", "PdHover"}
    # Two values, both in the clean sweep (linspace(0.1, 0.5, 10) holds 0.1 and 0.5).
    bad = ("FailsAtOne", "DivergesAtOne", "AbortsAtOne", "HangsAtOne")
    controllers = ["Pid", "../models/PdHover.fmu", *(f"../models/{b}.fmu" for b in bad)]
    mixed = _sweep(work, controllers, 2, "--dist", str(dist), "--retries", "0", "--case-time-limit", "8")
    by = {c: [r for r in mixed if r["controller"] == c] for c in ("Pid", "PdHover", *bad)}
    assert all(len(rows) == 2 for rows in by.values()), mixed
    assert all(r["status"] == "ok" for c in ("Pid", "PdHover") for r in by[c])
    assert all(r["status"] == "error" and "rotor 3 saturated at t = 1 s" in r["error"] for r in by["FailsAtOne"])
    assert all(r["status"] == "error" and "exceeds the divergence limit" in r["error"] for r in by["DivergesAtOne"])
    for b in ("AbortsAtOne", "HangsAtOne"):  # a crash, and a hang ended by the time limit
        assert all(r["status"] == "error" and "KilledWorker" in r["error"] for r in by[b]), by[b]
    for label in ("Pid", "PdHover"):
        ours, reference_rows = _metric_bits(mixed, label), _metric_bits(clean, label)
        assert ours and all(reference_rows[k] == v for k, v in ours.items()), label


def test_small_study_with_paired_probabilities(dist, user_fmus, tmp_path):
    out = tmp_path / "study"
    proc = subprocess.run(
        [str(BIN / "aerialfmu-study"), "run", "--dist", str(dist), "--controllers", f"Pid,{user_fmus['PdHover']}",
         "--cases", "4", "--families", "numerical,model", "--stop-time", "11", "--out", str(out), "--workers", "2"],
        cwd=REPO, capture_output=True, text=True, env=ENV,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "(0 errors)" in proc.stdout, proc.stdout
    report = (out / "report" / "README.md").read_text()
    assert "P(PdHover < PID)" in report
    assert "PdHover RMS" in report  # the nominal table's column
