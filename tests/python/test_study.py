"""The Monte Carlo study (aerialfmu.study), reduced: a few cases per family, 12 s runs, metrics
over [10, 12] s (the arm moves from 10 s).

- The same command twice (once on an embedded LocalCluster, once serially) writes the same
  results.csv bit for bit; another seed changes the perturbed families.
- Every family and controller produced finished runs, with common random numbers: case i has
  the same perturbation for every controller.
- The native engine and the FMPy engine give the same metrics, bit for bit, on a numerical, a
  model, a Jacobi and a Sensors case.
- The report holds every section and a figure per family.
"""

from __future__ import annotations

import csv
import pathlib

import pytest

from aerialfmu.batch import runner
from aerialfmu.study import cli, families, report, run

STOP_TIME = "12"
WINDOW = "10-12"
PLAN = ["--cases", "2", "--stop-time", STOP_TIME, "--window-start", "10"]


def read(path: pathlib.Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def study(dist, tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    assert cli.main(["run", "--out", str(out / "dask"), "--dist", str(dist), "--workers", "2", *PLAN]) == 0
    assert cli.main(["run", "--out", str(out / "serial"), "--dist", str(dist), "--serial", "--no-report", *PLAN]) == 0
    return out


def metric_values(rows: list[dict]) -> list[tuple]:
    return [(r["case_id"], r["status"], *(r[k] for k in r if "@" in k)) for r in rows]


def test_same_seed_same_numbers(study):
    dask_rows, serial_rows = read(study / "dask" / "results.csv"), read(study / "serial" / "results.csv")
    assert len(dask_rows) == 3 * (1 + 2 * len(families.FAMILIES))
    assert metric_values(dask_rows) == metric_values(serial_rows)


def test_every_family_and_controller_finished(study):
    rows = read(study / "dask" / "results.csv")
    for family in ("nominal", *families.FAMILIES):
        for controller in ("Foftsmc", "Ftsmc", "Pid"):
            sel = [r for r in rows if r["family"] == family and r["controller"] == controller]
            assert sel, (family, controller)
            assert all(r["status"] in ("stable", "unstable") for r in sel), [(r["status"], r["error"]) for r in sel]
            assert all(float(r[f"theta.rms@{WINDOW}"]) > 0 for r in sel)
    assert {r["engine"] for r in rows} == {"native"}  # the sensor family too (plant -> Sensors -> controller)
    # The perturbed families do move the statistics (a last-bit change of the initial state
    # moves FOFTSMC's sliding-mode switching), and the nominal case is not among them.
    foftsmc = {(r["family"], r["index"]): r[f"theta.rms@{WINDOW}"] for r in rows if r["controller"] == "Foftsmc"}
    assert len({foftsmc[("model", "0")], foftsmc[("model", "1")], foftsmc[("nominal", "0")]}) == 3
    assert foftsmc[("sensor", "0")] != foftsmc[("sensor", "1")]


def test_common_random_numbers_and_seed():
    nominal = {
        n: 1.0
        for n in ["m_b", "J_b_xx", "J_b_yy", "J_b_zz"]
        + [f"link{j}_{p}" for j in families.LINKS for p in ("mass", *families.INERTIA_ELEMENTS, *families.COM_AXES)]
    }
    a = families.cases(3, 1, nominal_plant=nominal)
    by = {}
    for c in a:
        by.setdefault((c.family, c.index), []).append(c)
    for (family, index), same in by.items():
        assert len(same) == 3
        assert all(
            (c.plant, c.sensors, c.algorithm, c.step)
            == (same[0].plant, same[0].sensors, same[0].algorithm, same[0].step)
            for c in same
        ), (family, index)
    b = families.cases(5, 1, nominal_plant=nominal)
    assert [c.id for c in b if c.index < 3] == [c.id for c in a]  # more cases extend fewer
    other = families.cases(3, 2, nominal_plant=nominal)
    assert {c.id for c in other if c.family != "nominal"}.isdisjoint({c.id for c in a})
    model = [c.plant for c in a if c.family == "model"]
    for p in model:
        assert 0.9 <= p["m_b"] <= 1.1 and all(0.8 <= v <= 1.2 for k, v in p.items() if k != "m_b")
        for j in families.LINKS:  # one factor per link inertia tensor
            assert len({p[f"link{j}_{e}"] for e in families.INERTIA_ELEMENTS}) == 1


@pytest.mark.parametrize("family,index", [("numerical", 1), ("model", 0), ("cosim", 3), ("sensor", 1)])
def test_native_engine_equals_fmpy_engine(dist, family, index):
    nominal = cli.nominal_plant(dist)
    case = next(
        c
        for c in families.cases(index + 1, 7, [family], ["Foftsmc"], nominal)
        if c.family == family and c.index == index
    )
    if family == "cosim":
        assert case.algorithm == "jacobi"
    if family == "sensor":
        assert case.sensors["sigma_position"] > 0
    shas, assets = run.fmu_assets(dist, ["Foftsmc"])
    runner.install_assets(assets, {}, dist.parent / "study-assets")
    task = {"case": case, "shas": shas, "stop_time": 12.0, "window_start": 10.0}
    native = run.run_case({**task, "engine": "native"})
    fmpy = run.run_case({**task, "engine": "fmpy"})
    assert (native["engine"], fmpy["engine"]) == ("native", "fmpy")
    keys = [k for k in native if "@" in k]
    assert len(keys) == 12
    assert [native[k] for k in keys] == [fmpy[k] for k in keys]  # floats: equal bits or nan


def test_report(study):
    text = (study / "dask" / "report" / "README.md").read_text()
    for heading in (
        "## How sensitive",
        "## nominal",
        "## numerical",
        "## model",
        "## sensor",
        "## cosim: gauss-seidel 0.5 ms",
        "## cosim: gauss-seidel 1 ms",
    ):
        assert heading in text, heading
    assert "P(FOFTSMC < FTSMC)" in text and "95 % CI of the mean" in text
    for family in families.FAMILIES:
        assert (study / "dask" / "report" / f"{family}.png").stat().st_size > 10_000


def test_paired_probability_wilson_interval():
    rows = [
        {"index": str(i), "controller": c, "status": "stable", "x.rms@a": str(v)}
        for i, (a, b) in enumerate([(1, 2), (1, 2), (3, 2), (1, 2)])
        for c, v in (("Foftsmc", a), ("Ftsmc", b))
    ]
    rows.append({"index": "9", "controller": "Ftsmc", "status": "diverged", "x.rms@a": ""})
    rows.append({"index": "9", "controller": "Foftsmc", "status": "stable", "x.rms@a": "5"})
    d = report.paired(rows, "Foftsmc", "Ftsmc", "x.rms@a")
    assert (d["k"], d["n"]) == (4, 5)  # the diverged FTSMC run loses
    assert d["ci_low"] < 0.8 < d["ci_high"] < 1.0


def test_fmi3_fmus_give_the_fmi2_metrics(dist):
    """`aerialfmu-study run --dist dist/fmi3`: both engines on the FMI 3.0 FMUs give the FMI 2.0
    metrics bit for bit (a model case and a Sensors case)."""
    fmi3 = dist / "fmi3"
    cases = [
        c
        for c in families.cases(1, 7, ["model", "sensor"], ["Ftsmc"], cli.nominal_plant(dist))
        if c.family != "nominal"
    ]
    assert cli.nominal_plant(fmi3) == cli.nominal_plant(dist)
    metrics = {}
    for version, d in (("2", dist), ("3", fmi3)):
        shas, assets = run.fmu_assets(d, ["Ftsmc"])
        runner.install_assets(assets, {}, dist.parent / f"study-assets-{version}")
        for case in cases:
            for engine in run.ENGINES:
                row = run.run_case(
                    {"case": case, "shas": shas, "engine": engine, "stop_time": 12.0, "window_start": 10.0}
                )
                assert row["status"] == "stable", row["error"]
                metrics[(version, case.family, engine)] = [row[k] for k in row if "@" in k]
    reference = metrics[("2", "model", "native")]
    assert len(reference) == 12
    for (version, family, engine), values in metrics.items():
        assert values == metrics[("2", family, "native")], (version, family, engine)
