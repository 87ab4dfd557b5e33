"""The Sensors naming scheme in the FMPy scenario CLI (``aerialfmu-scenario run --sensors``).

The scheme (docs/models.md, "The sensors"; aerialfmu.cosim.sensors) is one set of connections derived
from the three modelDescriptions; the Rust master implements it separately
(``fmu-master run --sensors``). Checked here, each on a 5 s run (5000 steps of 1 ms):

* with noise, the scenario CLI's CSV equals ``fmu-master run --sensors``'s bit for bit: every
  column (plant outputs, controller outputs, two Sensors outputs), every row; the Sensors values
  come partly from ``--set sensors.NAME=VALUE``, partly from a ``[sensors]`` table;
* with the Sensors defaults (a transparent Sensors FMU) the CLI's CSV equals the plain run's
  (no Sensors FMU) bit for bit: the default columns keep their names, and the loop is the
  direct one (the Sensors FMU is stepped first and is a direct feedthrough);
* ``--set sensors.NAME`` or a ``[sensors]`` table without ``--sensors`` is a bad request (exit 2).
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

from aerialfmu.cosim import scenario
from aerialfmu.cosim.result import Result

DIST = REPO / "dist"  # replaced by the freshly built `dist` fixture (conftest.py) below


@pytest.fixture(scope="module", autouse=True)
def _fresh_dist(dist):
    global DIST
    DIST = dist


T = "5"
CONTROLLER = "Ftsmc"
#: Motion capture + IMU (docs/models.md, "The sensors"), a bias on the velocities, a seed.
NOISE_SET = {
    "sigma_position": "5e-4",
    "sample_period_position": "5e-3",
    "sigma_attitude": "1e-3",
    "sample_period_attitude": "5e-3",
    "sigma_rate": "2.6e-3",
    "sample_period_rate": "1e-3",
    "bias_velocity": "0.02",
}
NOISE_TOML = {"sigma_velocity": 1e-2, "sample_period_velocity": 5e-3, "seed": 7}
EXTRA = ["sensors.x", "sensors.theta"]


def _require_fmus():
    paths = scenario.fmu_paths(DIST, [CONTROLLER], sensors=True).values()
    missing = [p for p in paths if not p.is_file()]
    if missing:
        pytest.fail(
            f"FMUs missing: {', '.join(map(str, missing))}; build them: cargo run --release -p fmu-pack -- build"
        )


def scenario_cli(*args: str) -> subprocess.CompletedProcess:
    """`aerialfmu-scenario` of this checkout (python -m aerialfmu.cosim with this python/ first)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "python"), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run(
        [sys.executable, "-m", "aerialfmu.cosim", *args], cwd=REPO, env=env, capture_output=True, text=True, timeout=120
    )


def read_csv(path: pathlib.Path) -> tuple[list[str], list[str], np.ndarray]:
    """Names, units and the exact doubles of a CSV (ours: %.17g; the Rust master's: shortest
    round trip; both parse to the same doubles)."""
    r = Result.read_csv(path)
    return r.names, r.units, r.data


def assert_same_bits(a: np.ndarray, b: np.ndarray, names: list[str], what: str) -> None:
    assert a.shape == b.shape, (what, a.shape, b.shape)
    diff = np.nonzero((a.view(np.uint64) != b.view(np.uint64)).any(axis=1))[0]
    if len(diff):
        k = int(diff[0])
        j = int(np.argmax(a[k] != b[k]))
        pytest.fail(f"{what}: first difference in row {k} (t = {a[k, 0]!r}), {names[j]}: {a[k, j]!r} vs {b[k, j]!r}")


def test_scenario_cli_with_noise_equals_rust_master(master_bin, tmp_path):
    _require_fmus()
    cfg = tmp_path / "sensors.toml"
    cfg.write_text("[sensors]\n" + "".join(f"{k} = {v!r}\n" for k, v in NOISE_TOML.items()))
    out = tmp_path / "fmpy"
    sets = [a for k, v in NOISE_SET.items() for a in ("--set", f"sensors.{k}={v}")]
    r = scenario_cli(
        "run",
        "--controllers",
        CONTROLLER,
        "--dist",
        str(DIST),
        "--stop-time",
        T,
        "--sensors",
        "--config",
        str(cfg),
        *sets,
        "--record",
        ",".join(EXTRA),
        "--out",
        str(out),
        "--no-figure",
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    assert "with Sensors" in r.stderr, r.stderr
    names, units, fmpy = read_csv(out / f"{CONTROLLER}.csv")
    # The default columns keep their names (the metrics read x, theta, ...); the extra ones are unit.NAME.
    default = ["time"] + scenario.PLANT_OUTPUTS
    assert names[: len(default)] == default and names[-len(EXTRA) :] == EXTRA, names
    assert (out / "metrics.json").is_file()

    # The same columns from the Rust master: --record as unit.NAME (it prefixes a name two
    # columns share with the unit: plant.x beside sensors.x).
    record = [("plant." if n in scenario.PLANT_OUTPUTS else "controller.") + n for n in names[1 : -len(EXTRA)]] + EXTRA
    rust_csv = tmp_path / "rust.csv"
    all_sets = {**NOISE_SET, **{k: str(v) for k, v in NOISE_TOML.items()}}
    p = subprocess.run(
        [
            str(master_bin),
            "run",
            "--plant",
            str(DIST / f"{scenario.PLANT}.fmu"),
            "--controller",
            str(DIST / f"{CONTROLLER}.fmu"),
            "--sensors",
            str(DIST / "Sensors.fmu"),
            "--stop-time",
            T,
            "--step",
            "1e-3",
            "--record",
            ",".join(record),
            "--out",
            str(rust_csv),
            *[a for k, v in all_sets.items() for a in ("--set", f"sensors.{k}={v}")],
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=60,
    )
    assert p.returncode == 0, p.stderr
    rust_names, rust_units, rust = read_csv(rust_csv)
    shared = {e.split(".", 1)[1] for e in EXTRA}
    assert rust_names == [f"plant.{n}" if n in shared else n for n in names], rust_names
    assert rust_units == units
    assert_same_bits(fmpy, rust, names, "aerialfmu-scenario run --sensors vs fmu-master run --sensors")

    # The noise is there: measured != true, and the loop differs from the noiseless one.
    assert np.any(fmpy[:, names.index("sensors.x")] != fmpy[:, names.index("x")])
    plain = scenario.run(CONTROLLER, DIST, stop_time=float(T))
    assert not np.array_equal(plain["F"], fmpy[:, names.index("F")])


def test_scenario_cli_sensors_defaults_equal_the_plain_run(tmp_path):
    _require_fmus()
    runs = {}
    for label, extra in (("plain", []), ("sensors", ["--sensors"])):
        r = scenario_cli(
            "run",
            "--controllers",
            CONTROLLER,
            "--dist",
            str(DIST),
            "--stop-time",
            T,
            *extra,
            "--out",
            str(tmp_path / label),
            "--no-figure",
            "--no-progress",
        )
        assert r.returncode == 0, r.stderr
        runs[label] = read_csv(tmp_path / label / f"{CONTROLLER}.csv")
    (names, units, plain), (s_names, s_units, sensors) = runs["plain"], runs["sensors"]
    assert s_names == names and s_units == units
    assert len(plain) == int(T) * 1000 + 1
    assert_same_bits(sensors, plain, names, "--sensors with the Sensors defaults vs the plain run")
    # the run reports the same Table 3 metrics
    assert (tmp_path / "sensors" / "table3.md").read_text() == (tmp_path / "plain" / "table3.md").read_text()


@pytest.mark.parametrize(
    "args, expected",
    [
        (["--set", "sensors.sigma_position=1e-3"], ["sensors.sigma_position", "--sensors"]),
        (["--config", "{cfg}"], ["sensors.seed", "[sensors]", "--sensors"]),
        (["--record", "sensors.x"], ["sensors.x", "--sensors"]),
        (["--sensors", "--set", "sensors.sigma_pos=1e-3"], ["unknown variable 'sigma_pos'", "'sigma_position'"]),
        (["--sensors", "--set", "sensors.sigma_position=-1"], ["sensors.sigma_position", "below its min"]),
        (["--sensors", "--record", "sensors.nope"], ["unknown variable 'nope'"]),
    ],
)
def test_sensors_settings_without_sensors_are_bad_requests(tmp_path, args, expected):
    _require_fmus()
    cfg = tmp_path / "s.toml"
    cfg.write_text("[sensors]\nseed = 3\n")
    out = tmp_path / "out"
    r = scenario_cli(
        "run",
        "--controllers",
        CONTROLLER,
        "--dist",
        str(DIST),
        "--stop-time",
        "0.01",
        "--out",
        str(out),
        "--no-figure",
        "--no-progress",
        *[a.format(cfg=cfg) for a in args],
    )
    assert r.returncode == 2, (r.returncode, r.stderr)
    for text in expected:
        assert text in r.stderr, r.stderr
    assert not out.exists(), "nothing is written on a bad request"
