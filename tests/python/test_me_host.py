"""The closed loop with an ME plant (issue 21, item 4): the plant's FMI 2.0 Model Exchange
interface hosted by the FMPy master, the batch runner, the study and the Rust master.

* Table 3 figures of the 40 s scenario (RMS and |max| error per axis over [10, 40] s) against
  the study's numerical family (aerialfmu.study.solver: its 5-95 % range, or the CS figure
  within 1e-6 relative where that range is narrower, as for PID):
  - FMPy's CVode (aerialfmu.cosim.me) with PID (~30 s); FOFTSMC and FTSMC too with
    AERIALFMU_ME_ALL=1, which scripts/test sets, so CI runs all three (~30 s each;
    scripts/me_table3.py prints all three);
  - the Rust master's DOP853 (fmu_master::me, through aerialfmu_native), all three (~1.5 s
    each): PID to 1e-6 relative; the sliding-mode controllers' figures, which move by up to
    50 % under last-bit perturbations, within the numerical family's [min, max] widened by a
    quarter of its width on each side (measured: FTSMC's roll RMS is 0.064 widths beyond the
    family's max, its y RMS 0.002; every other figure inside; a wrong derivative or a missed
    arm event is far outside);
  - DOP853 over 16 of the numerical family's perturbations (FOFTSMC, FTSMC): each figure's
    median inside the family's 5-95 % range (aerialfmu.study.solver.check_family).
* the batch runner: an ME sweep case equals the FMPy master's run bit for bit, and a warm
  start from serialized ME FMU states equals the cold run bit for bit;
* the study: the optional solver family runs (FMPy engine), the report has its section, and
  the default families' case ids are those of before;
* the command lines: --plant-interface me for aerialfmu-scenario and fmu-master, and misuse.
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

from aerialfmu.batch import runner
from aerialfmu.batch import sweep as sweep_mod
from aerialfmu.batch.execute import run_sweep
from aerialfmu.cosim import cli as cosim_cli
from aerialfmu.cosim import scenario
from aerialfmu.cosim.master import CoSimulation
from aerialfmu.cosim.me import DEFAULT_RELATIVE_TOLERANCE
from aerialfmu.errors import ConfigError
from aerialfmu.study import cli as study_cli
from aerialfmu.study import families, solver
from aerialfmu.study import run as study_run

ME = scenario.Settings(plant_interface="me")
BATCH = pathlib.Path(__file__).resolve().parents[2] / ".venv" / "bin" / "aerialfmu-batch"


def _bad(checked):
    return [
        f"{f.metric}: {f.value:.6g} not in [{f.low:.6g}, {f.high:.6g}] ({f.criterion})" for f in checked if not f.ok
    ]


@pytest.mark.parametrize(
    "controller",
    [
        "Pid",
        *(
            pytest.param(
                c, marks=pytest.mark.skipif(not os.environ.get("AERIALFMU_ME_ALL"), reason="~30 s: AERIALFMU_ME_ALL=1")
            )
            for c in ("Foftsmc", "Ftsmc")
        ),
    ],
)
def test_table3_figures_with_the_cvode_me_plant(dist, controller):
    r = scenario.run(controller, dist, settings=ME)
    assert r.info["model_exchange"] == {"plant": DEFAULT_RELATIVE_TOLERANCE}
    checked = solver.check(controller, solver.figures_of(r), solver.load_ranges())
    assert len(checked) == 12 and not _bad(checked), _bad(checked)
    # Not the CS run itself: another integrator gives other last digits.
    assert any(f.value != f.nominal for f in checked)
    if controller == "Pid":
        assert all(f.criterion == "1e-06 relative" for f in checked)


#: How far beyond the numerical family's [min, max], in its width, a single DOP853 run may lie.
WIDENING = 0.25


@pytest.mark.parametrize("controller", scenario.CONTROLLERS)
def test_table3_figures_with_the_rust_master_dop853_me_plant(dist, controller):
    import aerialfmu_native

    columns = aerialfmu_native.Engine().run_case(
        str(dist / "AerialManipulator.fmu"),
        str(dist / f"{controller}.fmu"),
        {},
        record=study_run.RECORD,
        plant_interface="me",
    )
    figures = solver.figures_of(columns)
    ranges = solver.load_ranges()
    if controller == "Pid":
        checked = solver.check(controller, figures, ranges)
        assert not _bad(checked), _bad(checked)
        return
    for metric, value in figures.items():
        ref = ranges[controller][metric]
        width = ref["max"] - ref["min"]
        low, high = ref["min"] - WIDENING * width, ref["max"] + WIDENING * width
        assert low > 0 and high < 20 * low, (metric, low, high)  # widest: FOFTSMC phi max, 13x
        assert low <= value <= high, (metric, value, ref)
    assert study_run.verdict(_as_metrics(figures)) == "stable"


FAMILY_RUNS = 16


@pytest.mark.parametrize("controller", ["Foftsmc", "Ftsmc"])
def test_dop853_me_family_matches_the_numerical_family(dist, controller):
    """A single sliding-mode run is one draw of figures that last-bit differences move by
    10-50 %: DOP853 over the numerical family's perturbations 0-15 (the default study's, seed 1;
    ~11 s). Every figure's median lies inside the CS family's 5-95 % range (a median of 16 draws
    of the same distribution leaves it with probability 3.5e-7 per side), and the single-run
    figures outside it are near the 10 % that draws of the CS family give (17/192 and 18/192
    measured; a quarter is the limit here)."""
    runs = solver.dop853_family(dist, controller, FAMILY_RUNS)
    checked = solver.check_family(controller, runs, solver.load_ranges())
    assert len(checked) == 12
    bad = [f"{f.metric}: median {f.median:.6g} not in [{f.low:.6g}, {f.high:.6g}]" for f in checked if not f.ok]
    assert not bad, bad
    outside, total = sum(f.outside for f in checked), FAMILY_RUNS * len(checked)
    assert outside <= total // 4, f"{outside} of {total} single figures outside"


def _as_metrics(figures):
    out: dict[str, dict[str, float]] = {}
    for metric, value in figures.items():
        axis, kind = metric.split(".")
        out.setdefault(axis, {})[kind] = value
    return out


# ---- batch runner ----

SWEEP = """
[sweep]
controller = "Pid"
stop_time = 2.0
step = 1e-3
plant_interface = "me"
{warm}
[parameters."plant.arm_q1_amplitude"]
values = [0.2, 0.6]
"""


def _read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_batch_me_cases_equal_the_fmpy_master_and_cs_ids_stay(dist, tmp_path):
    (tmp_path / "me.toml").write_text(SWEEP.format(warm=""))
    (tmp_path / "cs.toml").write_text(SWEEP.format(warm="").replace('plant_interface = "me"\n', ""))
    me = sweep_mod.load(tmp_path / "me.toml", dist)
    cs = sweep_mod.load(tmp_path / "cs.toml", dist)
    assert me.plant_interface == "me" and cs.plant_interface == "cs"
    assert {c.id for c in me.cases()}.isdisjoint({c.id for c in cs.cases()})  # ME results are other cases
    out = run_sweep(me, tmp_path / "out", serial=True, progress=False, plot=False)
    assert out.errors == 0
    rows = {r["case_id"]: r for r in _read(out.results_path)}
    case = me.cases()[1]
    settings = scenario.Settings(plant_interface="me")
    settings.add("plant", "arm_q1_amplitude", case.values["plant.arm_q1_amplitude"])
    direct = runner.flat_metrics(scenario.run("Pid", dist, stop_time=2.0, settings=settings))
    batch = rows[case.id]
    for k, v in direct.items():
        assert float(batch[k]) == v, k  # the same loop and solver: bit for bit
    # The CLI flag (aerialfmu-batch ... --plant-interface me) overrides the file's interface.
    listed = [json.loads(line)["case_id"] for line in _cli_cases(tmp_path / "cs.toml", dist, "--plant-interface", "me")]
    assert listed == [c.id for c in me.cases()]
    assert [json.loads(line)["case_id"] for line in _cli_cases(tmp_path / "cs.toml", dist)] == [
        c.id for c in cs.cases()
    ]


def _cli_cases(sweep_file, dist, *flags):
    p = subprocess.run(
        [str(BATCH), "cases", str(sweep_file), "--dist", str(dist), *flags], capture_output=True, text=True
    )
    assert p.returncode == 0, p.stderr
    return [line for line in p.stdout.splitlines() if line.startswith("{")]


def test_batch_warm_start_from_me_fmu_states_equals_cold_bit_for_bit(dist):
    fm = {role: (dist / f"{n}.fmu").read_bytes() for role, n in (("plant", "AerialManipulator"), ("controller", "Pid"))}
    sha = {k: runner.sha256(v) for k, v in fm.items()}
    runner.install_assets({sha[k]: v for k, v in fm.items()}, {}, dist.parent)
    s = runner.session(sha["plant"], sha["controller"], plant_interface="me")
    assert s.setup.model_exchange == {"plant": DEFAULT_RELATIVE_TOLERANCE}
    ws = s.prefix("test-me-warm", {"plant": {}, "controller": {}}, 2.0, 1e-3, 1.0)
    values = {"plant": {"arm_q1_amplitude": 0.9}}
    cold = s.cold(values, 2.0, 1e-3)
    warm = s.warm(ws, values, 2.0, 1e-3)
    assert np.array_equal(warm.data.view(np.uint64), cold.data.view(np.uint64))
    cs = runner.session(sha["plant"], sha["controller"]).cold(values, 2.0, 1e-3)
    assert cs.names == cold.names and not np.array_equal(cs.data, cold.data)
    theta = cold.names.index("theta")
    assert np.max(np.abs(cs.data[:, theta] - cold.data[:, theta])) < 1e-7  # other integrator, same physics


# ---- study ----


def test_default_study_case_ids_are_unchanged_and_solver_cases_pair_with_numerical():
    nominal = {n: 1.0 for n in ("m_b", "J_b_xx", "J_b_yy", "J_b_zz")}
    for j in families.LINKS:
        for part in ("mass", *families.INERTIA_ELEMENTS, *families.COM_AXES):
            nominal[f"link{j}_{part}"] = 1.0
    default = families.cases(2, 1, nominal_plant=nominal)
    assert {c.family for c in default} == {"nominal", *families.FAMILIES}
    assert "solver" not in families.FAMILIES
    for c in default:  # the id of before: no interface keys in the hashed document
        doc = {
            "family": c.family,
            "index": c.index,
            "controller": c.controller,
            "algorithm": c.algorithm,
            "step": repr(c.step),
            "plant": {k: repr(v) for k, v in sorted(c.plant.items())},
            "sensors": None if c.sensors is None else {k: repr(v) for k, v in sorted(c.sensors.items())},
        }
        assert c.id == hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]
    both = families.cases(2, 1, families=("numerical", "solver"))
    numerical = {(c.index, c.controller): c for c in both if c.family == "numerical"}
    for c in (c for c in both if c.family == "solver"):
        assert c.plant == numerical[(c.index, c.controller)].plant
        assert c.plant_interface == "me" and c.configuration.endswith(", ME plant, CVode rtol 1e-12")
    assert [c.id for c in both if c.family == "numerical"] == [c.id for c in default if c.family == "numerical"]


def test_study_solver_family_runs_and_is_reported(dist, tmp_path):
    out = tmp_path / "study"
    argv = ["run", "--out", str(out), "--dist", str(dist), "--serial", "--cases", "1", "--controllers", "Pid"]
    argv += ["--families", "numerical,solver", "--stop-time", "10.5", "--window-start", "10"]
    assert study_cli.main(argv) == 0
    rows = _read(out / "results.csv")
    solver_rows = [r for r in rows if r["family"] == "solver"]
    assert len(solver_rows) == 1 and solver_rows[0]["status"] == "stable", solver_rows
    assert solver_rows[0]["engine"] == "fmpy"
    assert solver_rows[0]["configuration"] == "gauss-seidel 1 ms, ME plant, CVode rtol 1e-12"
    numerical = next(r for r in rows if r["family"] == "numerical")
    a, b = float(solver_rows[0]["theta.rms@10-10.5"]), float(numerical["theta.rms@10-10.5"])
    assert a != b and abs(a - b) < 1e-6 * b  # PID: the same figure to 1e-6
    text = (out / "report" / "README.md").read_text()
    assert "## solver" in text and "Model Exchange" in text and (out / "report" / "solver.png").is_file()


# ---- command lines ----


def test_scenario_cli_me_plant(dist, tmp_path, capsys):
    argv = ["run", "--dist", str(dist), "--controllers", "Pid", "--stop-time", "0.5", "--out", str(tmp_path)]
    assert cosim_cli.main([*argv, "--plant-interface", "me", "--me-tolerance", "1e-9", "--no-figure"]) == 0
    assert "ME plant (CVode)" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:  # argparse: not a choice
        cosim_cli.main([*argv, "--plant-interface", "rk4"])
    assert e.value.code == 2


def test_a_unit_without_model_exchange_is_refused(dist):
    with pytest.raises(ConfigError, match="declares no <ModelExchange>"):
        CoSimulation({"plant": dist / "Pid.fmu"}, model_exchange={"plant": None})  # a CS-only FMU
    with pytest.raises(ConfigError, match="unknown unit 'plnt'"):
        CoSimulation({"plant": dist / "AerialManipulator.fmu"}, model_exchange={"plnt": None})
    with pytest.raises(ConfigError, match="unknown plant interface"):
        scenario.check_plant_interface("rk4")


def test_rust_master_cli_me_plant(dist, master_bin, tmp_path):
    base = [str(master_bin), "run", "--plant", str(dist / "AerialManipulator.fmu"), "--stop-time", "0.5"]
    base += ["--controller", str(dist / "Pid.fmu")]
    p = subprocess.run([*base, "--plant-interface", "me"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "ME plant (DOP853, rtol 1e-12): 500 solver steps" in p.stdout
    p = subprocess.run([*base, "--me-tolerance", "1e-9"], capture_output=True, text=True)
    assert p.returncode == 2 and "--me-tolerance needs --plant-interface me" in p.stderr
    p = subprocess.run(
        [str(master_bin), "run", "--plant", str(dist / "Pid.fmu"), "--stop-time", "0.5", "--plant-interface", "me"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and "declares no <ModelExchange>" in p.stderr, p.stderr


def test_scenario_config_file_selects_the_me_plant(tmp_path):
    p = tmp_path / "me.toml"
    p.write_text('[master]\nplant_interface = "me"\nme_tolerance = 1e-10\n')
    s = scenario.load_config(p)
    assert (s.plant_interface, s.me_tolerance) == ("me", 1e-10)
    p.write_text('[master]\nplant_interface = "rk4"\n')
    with pytest.raises(ConfigError, match="unknown plant interface 'rk4'"):
        scenario.load_config(p)
