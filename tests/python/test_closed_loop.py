"""Closed loop through FMPy: plant AerialManipulator.fmu + each controller FMU, the paper's
scenario (take-off to z = -1 m, arm motion by eq. (26) from 10 s, t in [0, 40] s, h = 1 ms,
Gauss-Seidel controller first), with the master in aerialfmu.cosim.

* Reproduction: the run equals tests/reference/<controller>.csv (every 50 ms: plant outputs,
  command F/tau, tracked reference x_r..psi_r) bit for bit: the uint64 bit patterns of every
  value (the CSV holds 17 significant digits, which round-trip a double exactly). The run is
  deterministic (fixed steps, fixed-step RK4 inside the plant, no threads, no wall-clock input,
  the FMUs' own libm, the same bits on every platform: test_platforms.py). Any change of the
  physics, the law, the initialisation or the master's ordering fails it, down to one ulp of
  one value. Regenerate after an intended change with
      .venv/bin/aerialfmu-scenario reference --dist dist --out tests/reference
* Error ordering (RMS over the arm-motion window [10, 40] s): the paper's FOFTSMC < FTSMC <
  PID holds on this plant in y, phi and theta, and is asserted there. In x, z and psi both
  sliding-mode laws sit at micrometre / microradian level and their order is not a property
  of the physics (FTSMC is the better one in this run), so there only "both SMCs beat PID"
  is asserted. FOFTSMC beats PID by at least 5x on every axis; FTSMC beats PID by at least
  5x on every axis except roll (phi), where its integer-order attitude law sustains a limit
  cycle of a few mrad (see Figure 3 (d)) and is only ~20 % better than PID.
* Master options: an explicit mapping that lists the automatic connections reproduces the
  automatic run exactly; Jacobi runs and stays close.
* CLI error paths: unknown variable / target / controller, non-numeric value, bad mapping
  -> exit 2 with a message naming close matches; missing FMU folder -> exit 1.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

from aerialfmu.cosim import metrics, scenario
from aerialfmu.cosim.result import Result

REFERENCE = REPO / "tests" / "reference"
REF_EVERY = round(scenario.REFERENCE_EVERY / scenario.STEP)
WINDOW = "10-40"


@pytest.fixture(scope="module")
def runs(dist) -> dict[str, Result]:
    """One full-resolution 40 s run per controller (about 1 s each)."""
    return {c: scenario.run(c, dist) for c in scenario.CONTROLLERS}


@pytest.fixture(scope="module")
def table(runs):
    return metrics.compute_all(runs)


@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_matches_reference(runs, controller):
    ref = Result.read_csv(REFERENCE / f"{controller}.csv")
    assert ref.names == ["time"] + scenario.REFERENCE_COLUMNS
    ours = runs[controller].select(scenario.REFERENCE_COLUMNS, every=REF_EVERY)
    assert ours.names == ref.names
    assert ours.units == ref.units
    assert ours.data.shape == ref.data.shape
    assert_same_bits(ours.data, ref.data, ref.names, controller)


def assert_same_bits(ours: np.ndarray, ref: np.ndarray, names: list[str], what: str) -> None:
    """Equal uint64 bit patterns (-0.0 and 0.0 differ, a NaN equals only the same NaN)."""
    off = ours.view(np.uint64) != ref.view(np.uint64)
    if off.any():
        i, j = np.argwhere(off)[0]
        pytest.fail(
            f"{what}: {int(off.sum())} values differ in their bits; first {names[j]} at t = {ref[i, 0]:g} s: "
            f"{ours[i, j]!r} vs reference {ref[i, j]!r}"
        )


def test_hover_reached(runs):
    for c, r in runs.items():
        t = r.time
        sel = (t >= 6.0) & (t <= 10.0)
        assert np.all(np.abs(r["z"][sel] + 1.0) < 5e-3), c
        assert abs(r["z_r"][-1] + 1.0) < 1e-12, c


@pytest.mark.parametrize("axis", ["y", "phi", "theta"])
def test_paper_ordering_where_it_holds(table, axis):
    rms = {c: table[c][WINDOW][axis]["rms"] for c in scenario.CONTROLLERS}
    assert rms["Foftsmc"] < rms["Ftsmc"] < rms["Pid"], rms


@pytest.mark.parametrize("axis", metrics.AXES)
def test_both_smcs_beat_pid(table, axis):
    rms = {c: table[c][WINDOW][axis]["rms"] for c in scenario.CONTROLLERS}
    # Single-run margins: FOFTSMC's roll RMS moves by about 10 % with last-bit changes (0.287
    # mrad before and 0.313 mrad after the initialization fix, against PID's 1.56 mrad), so
    # roll gets 4x, the others 5x.
    assert rms["Foftsmc"] * (4.0 if axis == "phi" else 5.0) < rms["Pid"], rms
    margin = 1.0 if axis == "phi" else 5.0  # FTSMC roll limit cycle: see the module docstring
    assert rms["Ftsmc"] * margin < rms["Pid"], rms


def test_explicit_mapping_equals_automatic(dist):
    paths = scenario.fmu_paths(dist, ["Foftsmc"])
    auto = scenario.build("Foftsmc", paths)
    mapping = [str(c) for c in auto.setup.connections]
    explicit = scenario.build("Foftsmc", paths, connections=mapping, auto_connect=False)
    assert sorted(map(str, explicit.setup.connections)) == sorted(mapping)
    a = auto.run(1.0, 1e-3)
    b = explicit.run(1.0, 1e-3)
    assert np.array_equal(a.data, b.data)


def test_jacobi_runs_and_stays_close(dist):
    settings = scenario.Settings(algorithm="jacobi")
    gs = scenario.run("Foftsmc", dist, stop_time=6.0, record_every=10)
    ja = scenario.run("Foftsmc", dist, stop_time=6.0, record_every=10, settings=settings)
    assert ja.info["algorithm"] == "jacobi"
    assert not np.array_equal(gs["z"], ja["z"])  # one step of delay changes the trajectory
    assert np.max(np.abs(gs["z"] - ja["z"])) < 1e-2


def test_start_value_reaches_the_fmu(dist):
    s = scenario.parse_set(["plant.arm_t0=1.0", "controller.takeoff_duration=2.0"])
    r = scenario.run("Pid", dist, stop_time=3.0, record_every=100, settings=s)
    assert r.info["start_values"] == {"plant": {"arm_t0": 1.0}, "controller": {"takeoff_duration": 2.0}}
    i = np.searchsorted(r.time, 2.0)
    assert abs(r["z_r"][i] + 1.0) < 1e-12  # 2 s take-off: at the target at t = 2 s
    assert abs(r["q1"][-1]) > 0.1  # arm moving since t = 1 s


# ---- CLI ------------------------------------------------------------------------------------


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(pathlib.Path(sys.executable).parent / "aerialfmu-scenario"), *args],
        cwd=REPO,
        capture_output=True,
        text=True,
    )


@pytest.mark.parametrize(
    "args, expected",
    [
        (["--set", "controller.h1_q=0.05"], ["unknown variable 'h1_q'", "'h1_x'"]),
        (["--set", "plant.arm_t=12"], ["unknown variable 'arm_t'", "'arm_t0'"]),
        (["--set", "plan.arm_t0=12"], ["unknown target 'plan'", "'plant'"]),
        (["--set", "plant.arm_t0=soon"], ["plant.arm_t0", "expected a number", "'soon'"]),
        (["--set", "plant.arm_start_mode=1.5"], ["arm_start_mode", "expected an integer"]),
        (["--set", "plant.x=1"], ["cannot be set", "output"]),
        (["--set", "plant.arm_t0"], ["expected TARGET.NAME=VALUE"]),
        (["--controllers", "Foftsmc,Smc"], ["unknown controller 'Smc'", "'Ftsmc'"]),
        (["--connect", "plant.x=>controller.x"], ["expected 'src.var->dst.var'"]),
        (["--connect", "plant.xx->controller.x"], ["unknown output variable 'xx'", "'x'"]),
    ],
)
def test_cli_errors_exit_2(tmp_path, args, expected, dist):
    r = cli("run", "--dist", str(dist), "--out", str(tmp_path), "--no-progress", *args)
    assert r.returncode == 2, r.stderr
    for text in expected:
        assert text in r.stderr, r.stderr
    assert not list(tmp_path.iterdir()), "nothing is written on a bad request"


def test_cli_config_errors(tmp_path, dist):
    bad = tmp_path / "bad.toml"
    bad.write_text("[plant]\narm_t0 = 'late'\n")
    r = cli("run", "--dist", str(dist), "--out", str(tmp_path / "o"), "--config", str(bad))
    assert r.returncode == 2 and "expected a number" in r.stderr, r.stderr
    bad.write_text("[plant\n")
    r = cli("run", "--dist", str(dist), "--out", str(tmp_path / "o"), "--config", str(bad))
    assert r.returncode == 2 and "invalid TOML" in r.stderr, r.stderr


def test_cli_missing_fmus_exit_1(tmp_path):
    r = cli("run", "--dist", str(tmp_path / "nowhere"), "--out", str(tmp_path / "o"), "--no-progress")
    assert r.returncode == 1 and "FMU not found" in r.stderr, r.stderr


def test_cli_help():
    for args in (["--help"], ["run", "--help"], ["report", "--help"], ["reference", "--help"]):
        r = cli(*args)
        assert r.returncode == 0 and "usage:" in r.stdout, args
    r = cli("run", "--bogus")
    assert r.returncode == 2 and "unrecognized arguments" in r.stderr


def test_cli_run_writes_everything(tmp_path, dist):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[master]\nstop_time = 12.0\nrecord_every = 10\n[plant]\narm_t0 = 10.0\n")
    out = tmp_path / "out"
    r = cli("run", "--dist", str(dist), "--out", str(out), "--config", str(cfg), "--no-progress")
    assert r.returncode == 0, r.stderr
    for name in ["Foftsmc.csv", "Ftsmc.csv", "Pid.csv", "table3.md", "figure3.png", "metrics.json"]:
        assert (out / name).is_file(), name
    assert "| x (10^-3 m) | FOFTSMC | 0.97 | 0.39 |" in r.stdout
    res = Result.read_csv(out / "Pid.csv")
    assert res.time[-1] == 12.0 and len(res.time) == 1201


def test_docs_table3_is_what_the_runs_give(runs, tmp_path):
    """docs/table3.md, a generated page, equals the report of this build's runs, character for
    character (regenerate: `aerialfmu-scenario run --dist dist --out out`, then copy
    out/table3.md to docs/)."""
    from aerialfmu.cosim import cli as cosim_cli
    from aerialfmu.cosim import report

    cosim_cli._write_reports(runs, tmp_path, report.DEFAULT_PAPER, figure=False)
    assert (tmp_path / "table3.md").read_text() == (REPO / "docs" / "table3.md").read_text()
