"""The FMI Cross-Check packages of `fmu-pack cross-check` (fmu-pack/src/cross_check.rs), checked
with FMPy's cross-check tools, as a user's CI would run them:

* `python -m fmpy.cross_check.validate_vendor_repo REPO`: the layout, the FMUs (XML validated
  against the schema), `_ref.opt`, the CSVs (names are FMU variables, time increases) and the
  size limits (1 MB per CSV, 10 MB per FMU): 0 problems, exit code 0;
* `python -m fmpy.cross_check --fmus_dir REPO/fmus --result_dir DIR --simulate`: FMPy simulates
  each FMU with its `_in.csv` and `_ref.opt` (fmpy.simulate_fmu) and compares the outputs with
  `_ref.csv` by the tube of fmpy.util.validate_result; a pass writes a file `passed`. All six
  FMUs pass; in fact FMPy's result equals the reference bit for bit (checked below), since the
  references are computed by the packager the way simulate_fmu applies inputs.

Both tools can fail, and the negative tests show it on a scratch copy: a reference with one
signal off (cross-check: `failed`), a CSV column that is no variable of the FMU
(validate_vendor_repo: 1 problem).
"""

from __future__ import annotations

import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
PYTHON = sys.executable
MODELS = ("AerialManipulator", "Foftsmc", "Ftsmc", "Pid", "Oscillator", "Sensors")
TIMEOUT = 600


@pytest.fixture(scope="module")
def xc_repo(dist, tmp_path_factory) -> pathlib.Path:
    """`fmu-pack cross-check --out REPO --fmus <the freshly built FMUs>`."""
    repo = tmp_path_factory.mktemp("xc") / "repo"
    subprocess.run(
        [
            "cargo",
            "run",
            "--release",
            "-q",
            "-p",
            "fmu-pack",
            "--",
            "cross-check",
            "--out",
            str(repo),
            "--fmus",
            str(dist),
        ],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
    )
    return repo


def model_dir(repo: pathlib.Path, model: str) -> pathlib.Path:
    (d,) = (repo / "fmus" / "2.0" / "cs" / "linux64" / "fmu-pack").glob(f"*/{model}")
    return d


def validate_vendor_repo(repo) -> subprocess.CompletedProcess:
    return subprocess.run(
        [PYTHON, "-m", "fmpy.cross_check.validate_vendor_repo", str(repo)],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )


# FMPy 0.3.32's cross-check plots each result with plotly when it writes --result_dir, and that
# plot fails here for any model with 18 outputs or more (plotly 7 refuses its subplot spacing of
# 0.06 for 19 rows) and needs kaleido + Chrome to write the PNG. So the run with --result_dir
# has plot_result switched off (nothing else changed); the plain command, which writes only the
# HTML report, runs as it is and its report is read.
NO_PLOT = (
    "import runpy, sys; import fmpy.cross_check.cross_check as cc; cc.plot_result = lambda *a, **k: None; "
    "sys.argv[0] = 'fmpy.cross_check'; runpy.run_module('fmpy.cross_check', run_name='__main__')"
)


def cross_check(repo, results, *include) -> dict[str, str]:
    """FMPy's cross-check with --result_dir; returns {model: 'passed' | 'failed' | 'rejected'}."""
    results.mkdir(parents=True, exist_ok=True)
    args = ["--include", *include] if include else []
    r = subprocess.run(
        [
            PYTHON,
            "-c",
            NO_PLOT,
            "--fmus_dir",
            str(repo / "fmus"),
            "--result_dir",
            str(results),
            "--report",
            str(results / "report.html"),
            "--simulate",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-3000:]
    verdicts = {}
    for name in ("passed", "failed", "rejected"):
        for marker in results.rglob(name):
            verdicts[marker.parent.name] = name
    return verdicts


def report_results(report: pathlib.Path) -> dict[str, str]:
    """{model: the Res cell's label} of FMPy's HTML report ('100 %' in label-success: no outlier)."""
    verdicts = {}
    for row in report.read_text().split("<tr>")[2:]:
        model = pathlib.Path(row.split("<td>", 1)[1].split("</td>", 1)[0]).name
        label = re.findall(r'<span class="label (label-[a-z]+)"[^>]*>([^<]*)</span>', row)[-1]
        verdicts[model] = " ".join(label)
    return verdicts


def test_layout(xc_repo):
    for model in MODELS:
        d = model_dir(xc_repo, model)
        assert sorted(p.name for p in d.iterdir()) == sorted(
            [f"{model}.fmu", f"{model}_ref.csv", f"{model}_in.csv", f"{model}_ref.opt", "ReadMe.md"]
        )
        assert (d / f"{model}.fmu").stat().st_size <= 10e6
        for csv in d.glob("*.csv"):
            assert csv.stat().st_size <= 1e6, csv


def test_validate_vendor_repo_finds_no_problem(xc_repo):
    r = validate_vendor_repo(xc_repo)
    assert r.returncode == 0 and "0 problems found" in r.stdout, r.stdout + r.stderr
    assert f"Validated {len(MODELS)} FMUs" in r.stdout, r.stdout


def test_fmpy_cross_check_passes_every_fmu(xc_repo, tmp_path):
    verdicts = cross_check(xc_repo, tmp_path / "results")
    assert verdicts == dict.fromkeys(MODELS, "passed")


def test_fmpy_cross_check_report_shows_no_outlier(xc_repo, tmp_path):
    """The plain command a user runs: `python -m fmpy.cross_check --fmus_dir fmus --simulate`."""
    report = tmp_path / "report.html"
    r = subprocess.run(
        [PYTHON, "-m", "fmpy.cross_check", "--fmus_dir", str(xc_repo / "fmus"), "--report", str(report), "--simulate"],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    assert report_results(report) == dict.fromkeys(MODELS, "label-success 100 %")


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_reproduces_the_reference_bit_for_bit(xc_repo, model):
    """What the cross-check runs, without its tube: simulate_fmu with the package's files."""
    import fmpy
    from fmpy.util import read_csv, read_ref_opt_file

    d = model_dir(xc_repo, model)
    ref = read_csv(d / f"{model}_ref.csv")
    opt = read_ref_opt_file(d / f"{model}_ref.opt")
    result = fmpy.simulate_fmu(
        str(d / f"{model}.fmu"),
        stop_time=opt["StopTime"],
        step_size=opt["StepSize"],
        input=read_csv(d / f"{model}_in.csv"),
        output=list(ref.dtype.names[1:]),
    )
    assert np.array_equal(result["time"], ref["time"])
    for name in ref.dtype.names[1:]:
        assert np.array_equal(result[name], ref[name]), name


def test_a_wrong_reference_fails_the_cross_check(xc_repo, tmp_path):
    repo = tmp_path / "repo"
    shutil.copytree(xc_repo, repo)
    ref = model_dir(repo, "Pid") / "Pid_ref.csv"
    lines = ref.read_text().splitlines()
    j = lines[0].split(",").index("F")
    for i in range(len(lines) // 2, len(lines)):  # thrust 20 % off over the second half
        fields = lines[i].split(",")
        fields[j] = repr(1.2 * float(fields[j]))
        lines[i] = ",".join(fields)
    ref.write_text("\n".join(lines) + "\n")
    assert cross_check(repo, tmp_path / "results", "Pid") == {"Pid": "failed"}


def test_a_column_that_is_no_variable_is_a_problem(xc_repo, tmp_path):
    repo = tmp_path / "repo"
    shutil.copytree(xc_repo, repo)
    ref = model_dir(repo, "Oscillator") / "Oscillator_ref.csv"
    text = ref.read_text()
    ref.write_text(text.replace("time,x,", "time,position,", 1))
    r = validate_vendor_repo(repo)
    assert r.returncode == 1 and "1 problems found" in r.stdout and "'position'" in r.stdout, r.stdout


def test_cross_check_cli_errors(tmp_path):
    def fmu_pack(*args):
        return subprocess.run(
            ["cargo", "run", "--release", "-q", "-p", "fmu-pack", "--", *args], cwd=REPO, capture_output=True, text=True
        )

    r = fmu_pack("cross-check")
    assert r.returncode == 2 and "--out DIR" in r.stderr, r.stderr
    r = fmu_pack("cross-check", "--out", str(tmp_path / "o"), "--fmus", str(tmp_path / "none"))
    assert r.returncode == 1 and "fmu-pack build" in r.stderr, r.stderr
    r = fmu_pack("help", "cross-check")
    assert r.returncode == 0 and "_ref.csv" in r.stdout
