"""Batch sweeps (aerialfmu.batch, console script aerialfmu-batch) on dask.distributed.

* The cluster: `dask scheduler` and `dask worker` started exactly as the cluster block of
  docs/batch.md says (read from the page, only the port replaced by a free one; the environment
  without PYTHONPATH; working directory the repository), and its `aerialfmu-batch run
  --scheduler` command run as written (only --out moved to a temporary folder).
* test_cluster_matches_local_and_serial: one sweep three ways -- serial in-process (cold
  starts), embedded LocalCluster (2 worker processes, warm start at 9 s) and that cluster
  via `--scheduler` (warm start) -- gives bit-identical metrics (compared as uint64 bit
  patterns); the FMU-bytes plugin is gone from the workers afterwards.
* test_worker_killed_mid_sweep: SIGKILL of one worker process while cases run there; every
  case still ends up in the results, status ok, bit-identical to the serial run.
* test_warm_equals_cold_*: a case started from the serialized prefix state equals the cold
  run bit for bit in every recorded output; a cold batch case equals cosim.scenario.run.
* test_failing_case_is_data: a diverging case (arm_q2_omega = 1e200) is an error row with its
  message; the other cases complete. The rough edges of issue 11 each have a test below
  (test_issue11_*).
* test_resume_skips_finished_cases: a results file cut after two rows (plus a torn line)
  resumes with only the missing cases.
* test_embedded_workers_allocate_as_in_process: the embedded LocalCluster's workers have no
  MALLOC_TRIM_THRESHOLD_ and no profiler (cluster.WORKER_CONFIG), so a loop over 320 kB numpy
  arrays reuses the heap there (few page faults) as it does in-process; a worker of Dask's
  defaults faults on every array (the control: the measurement tells the two apart).
* small ones: unknown names exit 2; deterministic enumeration (grid order, PCG64 random);
  warm start refused (cold, with a note) for a non-tunable swept parameter.
Every wait is bounded; subprocesses are killed in finalizers; loopback addresses only.
"""

from __future__ import annotations

import csv
import os
import pathlib
import shlex
import signal
import socket
import subprocess
import time

import numpy as np
import pytest
from helpers.docs import marked_block
from helpers.tls_certs import make_cluster_certs, tls_args
from helpers.tls_certs import security as tls_security

from aerialfmu.batch import cluster as cluster_mod
from aerialfmu.batch import results as results_mod
from aerialfmu.batch import runner
from aerialfmu.batch import sweep as sweep_mod
from aerialfmu.batch.cluster import Tls
from aerialfmu.batch.execute import run_sweep
from aerialfmu.errors import ConfigError

REPO = pathlib.Path(__file__).resolve().parents[2]
DIST = REPO / "dist"
BATCH = REPO / ".venv" / "bin" / "aerialfmu-batch"
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # as a user's shell: no PYTHONPATH

SWEEP = """
[sweep]
controller = "Foftsmc"
stop_time = {stop}
step = 1e-3
mode = "grid"
{warm}
[parameters."plant.arm_q1_amplitude"]
values = {q1}
[parameters."plant.arm_q2_omega"]
values = [1.0, 2.5]
"""


def write_sweep(tmp_path, name="s.toml", stop=11.0, warm="warm_start_until = 9.0", q1="[0.2, 0.6, 1.0]"):
    p = tmp_path / name
    p.write_text(SWEEP.format(stop=stop, warm=warm, q1=q1))
    return p


def rows_by_id(path):
    with open(path, newline="") as f:
        return {r["case_id"]: r for r in csv.DictReader(f)}


def metric_bits(rows):
    """{case_id: uint64 bit patterns of every metric column}."""
    out = {}
    for cid, r in rows.items():
        cols = sorted(c for c in r if "@" in c)
        out[cid] = np.array([float(r[c]) for c in cols]).view(np.uint64)
    return out


def assert_same_metrics(a, b):
    assert set(a) == set(b)
    ba, bb = metric_bits(a), metric_bits(b)
    for cid in ba:
        assert np.array_equal(ba[cid], bb[cid]), cid


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop_proc(p, timeout=10):
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(5)


@pytest.fixture(scope="module")
def serial_reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("serial")
    sw = sweep_mod.load(write_sweep(tmp), DIST)
    o = run_sweep(sw, tmp / "out", serial=True, cold=True, progress=False)
    assert o.ran == 6 and o.errors == 0 and not o.warm
    return rows_by_id(o.results_path)


def readme_cluster_block(port: int, certs: pathlib.Path) -> tuple[list[list[str]], dict[str, str]]:
    """The cluster block of docs/batch.md (marked `tested: cluster`), continuation lines joined,
    the default port 8786 replaced by `port`, the folder `certs/` by `certs`, trailing '&'
    dropped: ([argv, ...] in order, {variable: value} of its `export` lines; comments skipped)."""
    block = marked_block("docs/batch.md", "cluster")
    lines = block.replace("\\\n", " ").replace("certs/", f"{certs}/").splitlines()
    commands, env = [], {}
    for line in (x.strip() for x in lines):
        if line.startswith("export "):
            name, _, value = line[len("export ") :].partition("=")
            env[name] = value
        elif line and not line.startswith("#"):
            commands.append(shlex.split(line.replace("8786", str(port)).rstrip(" &")))
    return commands, env


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """The documented `dask scheduler` and `dask worker` commands as written (free port); for a
    tls:// block, with a CA and certificates made here in its `certs/` folder."""
    from distributed import Client

    tmp = tmp_path_factory.mktemp("cluster")
    port = free_port()
    commands, exported = readme_cluster_block(port, tmp / "certs")
    tls = any(a.startswith("tls://") for c in commands for a in c)
    addr = f"{'tls' if tls else 'tcp'}://127.0.0.1:{port}"
    env = {**ENV, **exported}
    client_args: list[str] = []
    security = None
    if tls:
        make_cluster_certs(tmp / "certs")
        client_args = tls_args(tmp / "certs", "ca", "client")
        security = tls_security(tmp / "certs", "ca", "client")
    assert [c[:2] for c in commands] == [
        [".venv/bin/dask", "scheduler"],
        [".venv/bin/dask", "worker"],
        [".venv/bin/aerialfmu-batch", "run"],
    ], commands
    procs = []
    logs = []

    def spawn(args, name):
        log = open(tmp / f"{name}.log", "w")  # noqa: SIM115 - closed with the processes at the end
        logs.append(log)
        p = subprocess.Popen(args, env=env, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        procs.append(p)
        return p

    try:
        spawn(commands[0], "scheduler")
        worker = spawn(commands[1], "worker")  # --nworkers 2: two worker processes under one command
        deadline = time.monotonic() + 60
        client = None
        while client is None:
            try:
                client = Client(addr, timeout=5, security=security)
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        client.wait_for_workers(2, timeout=60)
        client.close()
        yield {
            "address": addr,
            "worker": worker,
            "tmp": tmp,
            "batch_command": commands[2],
            "client_args": client_args,
            "security": security,
            "tls": Tls(*client_args[1::2]) if tls else None,
            "env": env,
        }
    finally:
        for p in reversed(procs):
            stop_proc(p)
        for log in logs:
            log.close()


def run_cli(args, timeout=120, env=None):
    return subprocess.run(
        [str(BATCH), *args], env=env or ENV, cwd=REPO, capture_output=True, text=True, timeout=timeout
    )


def test_readme_cluster_command_runs_as_written(tmp_path, cluster):
    """The documented `aerialfmu-batch run ... --scheduler` line, only --out moved to tmp_path."""
    argv = list(cluster["batch_command"])
    argv[argv.index("--out") + 1] = str(tmp_path / "readme")
    r = subprocess.run(argv, env=cluster["env"], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    rows = rows_by_id(tmp_path / "readme" / "results.csv")
    assert len(rows) == 12 and {x["status"] for x in rows.values()} == {"ok"}
    assert "batch: summary: 12 cases: 12 ok, 0 failed" in r.stdout
    assert (tmp_path / "readme" / "summary.png").stat().st_size > 10_000


def batch_plugins(cluster):
    """The names of the batch-assets plugins registered on every worker of the cluster."""
    from distributed import Client

    with Client(cluster["address"], timeout=10, security=cluster["security"]) as client:
        return client.run(lambda dask_worker: sorted(n for n in dask_worker.plugins if n.startswith("batch-assets")))


def test_cluster_matches_local_and_serial(tmp_path, cluster, serial_reference):
    sweep_file = write_sweep(tmp_path)
    # Embedded LocalCluster, two worker processes, warm start.
    sw = sweep_mod.load(sweep_file, DIST)
    o = run_sweep(sw, tmp_path / "local", n_workers=2, progress=False)
    assert o.warm and o.ran == 6 and o.errors == 0
    local = rows_by_id(o.results_path)
    assert len({r["worker"] for r in local.values()}) == 2
    assert_same_metrics(local, serial_reference)
    # Existing scheduler through the CLI.
    r = run_cli(
        ["run", str(sweep_file), "--out", str(tmp_path / "remote"), "--scheduler", cluster["address"], "--progress"]
        + cluster["client_args"],
        env=cluster["env"],
    )
    assert r.returncode == 0, r.stderr
    assert "warm start: yes" in r.stdout
    assert "6/6 cases" in r.stderr  # the progress counter
    remote = rows_by_id(tmp_path / "remote" / "results.csv")
    assert {x["status"] for x in remote.values()} == {"ok"}
    assert all(x["warm_start"] == "true" for x in remote.values())
    assert_same_metrics(remote, serial_reference)
    assert (tmp_path / "remote" / "summary.png").stat().st_size > 10_000
    # issue 11: the FMU-bytes plugin is unregistered when the sweep ends (it was left behind)
    assert all(v == [] for v in batch_plugins(cluster).values())


def test_worker_killed_mid_sweep(tmp_path, cluster):
    import psutil

    # 10 cold cases of 12 s (about 0.3 s each): long enough to kill a worker while it computes.
    sweep_file = write_sweep(tmp_path, stop=12.0, warm="", q1="[0.1, 0.3, 0.5, 0.7, 0.9]")
    ref = run_sweep(sweep_mod.load(sweep_file, DIST), tmp_path / "serial", serial=True, progress=False)
    out = tmp_path / "killed"
    from distributed import Client

    client = Client(cluster["address"], security=cluster["security"], timeout=30)  # connected before the sweep
    pids = client.run(os.getpid)  # {worker address: its process}
    p = subprocess.Popen(
        [str(BATCH), "run", str(sweep_file), "--out", str(out), "--scheduler", cluster["address"], "--no-progress"]
        + cluster["client_args"],
        env=cluster["env"],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 60
        results = out / "results.csv"
        while not (results.is_file() and len(results.read_text().splitlines()) >= 3):  # header + 2 rows
            assert p.poll() is None, p.communicate()
            assert time.monotonic() < deadline, "no result within 60 s"
            time.sleep(0.02)
        # The victim: a worker process that is running a case now (the scheduler says so), not
        # one that may be idle.
        busy = client.run_on_scheduler(
            lambda dask_scheduler: sorted(w for w, ws in dask_scheduler.workers.items() if ws.processing)
        )
        assert busy, "no worker is running a case after 2 of 10 rows"
        victim = psutil.Process(pids[busy[0]])
        victim.send_signal(signal.SIGKILL)
        stdout, stderr = p.communicate(timeout=120)
    finally:
        stop_proc(p)
        client.close()
    assert p.returncode == 0, stderr
    got = rows_by_id(out / "results.csv")
    assert len(got) == 10 and len(got) == len((out / "results.csv").read_text().splitlines()) - 1
    assert {x["status"] for x in got.values()} == {"ok"}, [x["error"] for x in got.values()]
    assert_same_metrics(got, rows_by_id(ref.results_path))
    assert not victim.is_running() or victim.status() == psutil.STATUS_ZOMBIE
    assert "lost worker" in stderr and "the sweep goes on" in stderr  # issue 11: reported


def _session():
    fm = {
        role: (DIST / f"{n}.fmu").read_bytes()
        for role, n in (("plant", "AerialManipulator"), ("controller", "Foftsmc"))
    }
    sha = {k: runner.sha256(v) for k, v in fm.items()}
    runner.install_assets({sha[k]: v for k, v in fm.items()}, {}, pathlib.Path(os.environ.get("TMPDIR", "/tmp")))
    return runner.session(sha["plant"], sha["controller"])


def test_warm_equals_cold_bit_for_bit():
    s = _session()
    ws = s.prefix("test-warm", {"plant": {}, "controller": {}}, 11.0, 1e-3, 9.0)
    for values in (
        {"plant": {"arm_q1_amplitude": 0.9, "arm_q2_omega": 2.5}},
        {"plant": {"arm_q3_amplitude": 0.4, "arm_q3_omega": 2.0}},
    ):
        cold = s.cold(values, 11.0, 1e-3)
        warm = s.warm(ws, values, 11.0, 1e-3)
        assert warm.names == cold.names and warm.data.shape == cold.data.shape == (11001, len(cold.names))
        assert np.array_equal(warm.data.view(np.uint64), cold.data.view(np.uint64))
        # and the swept value did change the run after 10 s
        default = s.cold({}, 11.0, 1e-3)
        assert not np.array_equal(default.data[-500:], cold.data[-500:])
        assert np.array_equal(default.data[:9000].view(np.uint64), cold.data[:9000].view(np.uint64))


def test_warm_equals_cold_through_sweep_traces(tmp_path):
    """The same through run_sweep: full traces (--traces) of warm and cold runs, bit for bit."""
    sweep_file = write_sweep(tmp_path, q1="[0.6]")
    sw = sweep_mod.load(sweep_file, DIST)
    from aerialfmu.cosim.result import Result

    a = run_sweep(sw, tmp_path / "warm", serial=True, traces=tmp_path / "tw", progress=False)
    b = run_sweep(sw, tmp_path / "cold", serial=True, cold=True, traces=tmp_path / "tc", progress=False)
    assert a.warm and not b.warm
    for row in a.rows:
        ta = Result.read_parquet(tmp_path / "tw" / f"{row['case_id']}.parquet")
        tb = Result.read_parquet(tmp_path / "tc" / f"{row['case_id']}.parquet")
        assert ta.data.shape == (11001, 46)
        assert np.array_equal(ta.data.view(np.uint64), tb.data.view(np.uint64))


def test_cold_case_equals_cosim_master():
    from aerialfmu.cosim import scenario

    s = _session()
    mine = s.cold({"plant": {"arm_q1_amplitude": 0.3}}, 11.0, 1e-3)
    ref = scenario.run(
        "Foftsmc", dist=DIST, stop_time=11.0, settings=scenario.parse_set(["plant.arm_q1_amplitude=0.3"])
    )
    assert mine.names == ref.names
    assert np.array_equal(mine.data.view(np.uint64), ref.data.view(np.uint64))


def test_failing_case_is_data(tmp_path, cluster):
    p = tmp_path / "f.toml"
    p.write_text(
        SWEEP.format(stop=11.0, warm="warm_start_until = 9.0", q1="[0.2]").replace(
            "values = [1.0, 2.5]", "values = [1.0, 1e200, 2.5]"
        )
    )
    o = run_sweep(
        sweep_mod.load(p, DIST), tmp_path / "out", scheduler=cluster["address"], progress=False, tls=cluster["tls"]
    )
    rows = rows_by_id(o.results_path)
    status = {float(r["plant.arm_q2_omega"]): r for r in rows.values()}
    assert status[1.0]["status"] == status[2.5]["status"] == "ok"
    assert status[1e200]["status"] == "error"
    assert "non-finite" in status[1e200]["error"] and "fmi2DoStep" in status[1e200]["error"]
    assert status[1e200]["x.rms@10-11"] == ""


def test_resume_skips_finished_cases(tmp_path, serial_reference):
    sweep_file = write_sweep(tmp_path)
    sw = sweep_mod.load(sweep_file, DIST)
    out = tmp_path / "out"
    out.mkdir()
    # An interrupted run: header + 2 finished rows + a torn line.
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(next(iter(serial_reference.values()))), lineterminator="\n")
    w.writeheader()
    first = list(serial_reference.values())[:2]
    for r in first:
        w.writerow(r)
    (out / "results.csv").write_text(buf.getvalue() + "deadbeef,3,ok,,tr")
    o = run_sweep(sw, out, serial=True, progress=False)
    assert o.skipped == 2 and o.ran == 4
    assert {r["case_id"] for r in o.rows}.isdisjoint({r["case_id"] for r in first})
    got = rows_by_id(out / "results.csv")
    assert len((out / "results.csv").read_text().splitlines()) == 7
    assert_same_metrics(got, serial_reference)
    # A second resume has nothing to do.
    o = run_sweep(sw, out, serial=True, progress=False)
    assert o.ran == 0 and o.skipped == 6


def test_unknown_names_exit_2(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(
        SWEEP.format(stop=11.0, warm="", q1="[0.2]").replace("plant.arm_q1_amplitude", "plant.arm_q1_amplitud")
    )
    r = run_cli(["run", str(p), "--out", str(tmp_path / "o"), "--serial"])
    assert r.returncode == 2 and "unknown variable 'arm_q1_amplitud'" in r.stderr and "arm_q1_amplitude" in r.stderr
    p.write_text(SWEEP.format(stop=11.0, warm="", q1="[0.2]").replace("plant.arm_q1_amplitude", "ctrl.h1_x"))
    r = run_cli(["run", str(p), "--out", str(tmp_path / "o"), "--serial"])
    assert r.returncode == 2 and "plant.NAME, controller.NAME or sensors.NAME" in r.stderr
    assert not (tmp_path / "o" / "results.csv").exists()


def test_enumeration_is_deterministic(tmp_path):
    sw = sweep_mod.load(write_sweep(tmp_path), DIST)
    cases = sw.cases()
    assert [(c.values["plant.arm_q1_amplitude"], c.values["plant.arm_q2_omega"]) for c in cases] == [
        (0.2, 1.0),
        (0.2, 2.5),
        (0.6, 1.0),
        (0.6, 2.5),
        (1.0, 1.0),
        (1.0, 2.5),
    ]  # last varies fastest
    assert [c.id for c in cases] == [c.id for c in sweep_mod.load(write_sweep(tmp_path), DIST).cases()]
    doc = {
        "sweep": {"controller": "Foftsmc", "stop_time": 11.0, "mode": "random", "samples": 3, "seed": 7},
        "parameters": {
            "plant.arm_q1_amplitude": {"min": 0.0, "max": 1.0},
            "controller.h1_x": {"distribution": "normal", "mean": 1.0, "std": 0.1},
        },
    }
    a = sweep_mod.from_dict(doc, DIST).cases()
    rng = np.random.Generator(np.random.PCG64(7))
    expect = []
    for _ in range(3):
        expect.append((rng.uniform(0.0, 1.0), rng.normal(1.0, 0.1)))
    assert [(c.values["plant.arm_q1_amplitude"], c.values["controller.h1_x"]) for c in a] == expect
    # warm start is refused (and the reason given) for a non-tunable parameter
    doc["sweep"]["warm_start_until"] = 9.0
    assert "not tunable" in sweep_mod.from_dict(doc, DIST).warm_start_problem()


# ---- issue 11: the rough edges, one test each -------------------------------------------------

SHORT = """
[sweep]
controller = {controller}
stop_time = {stop}
step = 1e-3
mode = "{mode}"
{extra}
[parameters."plant.arm_q1_amplitude"]
values = [0.2, 0.6]
"""


def write_short(tmp_path, controller='"Foftsmc"', stop=2.0, mode="grid", extra="", name="short.toml"):
    p = tmp_path / name
    p.write_text(SHORT.format(controller=controller, stop=stop, mode=mode, extra=extra))
    return p


def test_issue11_controller_is_a_sweep_dimension(tmp_path):
    grid = sweep_mod.load(write_short(tmp_path, controller='["Foftsmc", "Pid"]'), DIST)
    assert [(c.controller, c.values["plant.arm_q1_amplitude"]) for c in grid.cases()] == [
        ("Foftsmc", 0.2),
        ("Foftsmc", 0.6),
        ("Pid", 0.2),
        ("Pid", 0.6),
    ]  # controllers outermost
    rand = sweep_mod.load(
        write_short(tmp_path, controller='["Foftsmc", "Ftsmc", "Pid"]', mode="random", extra="samples = 6\nseed = 3"),
        DIST,
    )
    rng = np.random.Generator(np.random.PCG64(3))
    expect = []
    for _ in range(6):
        c = ("Foftsmc", "Ftsmc", "Pid")[int(rng.integers(3))]
        expect.append((c, [0.2, 0.6][int(rng.integers(2))]))
    got = [(c.controller, c.values["plant.arm_q1_amplitude"]) for c in rand.cases()]
    assert got == list(dict.fromkeys(expect))  # duplicates run once
    r = run_cli(
        ["run", str(write_short(tmp_path, controller='["Foftsmc", "Pid"]')), "--out", str(tmp_path / "o"), "--serial"]
    )
    assert r.returncode == 0, r.stderr
    rows = list(rows_by_id(tmp_path / "o" / "results.csv").values())
    assert sorted(x["controller"] for x in rows) == ["Foftsmc", "Foftsmc", "Pid", "Pid"]
    assert {x["status"] for x in rows} == {"ok"}
    assert "batch: summary: 4 cases: 4 ok, 0 failed" in r.stdout  # the summary table
    assert "best  y.rms@0-2 [m]" in r.stdout and "worst y.rms@0-2 [m]" in r.stdout
    # the two controllers' results differ (each case ran its own controller)
    by = {(x["controller"], x["plant.arm_q1_amplitude"]): x["y.rms@0-2"] for x in rows}
    assert by[("Foftsmc", "0.2")] != by[("Pid", "0.2")]
    # a name the list does not hold is refused with the name, not the list
    r = run_cli(["cases", str(write_short(tmp_path, controller='["Foftsmc", "Pd"]'))])
    assert r.returncode == 2 and "unknown controller 'Pd'" in r.stderr and "'Pid'" in r.stderr


def test_issue11_ranges_checked_at_validation(tmp_path):
    bad = write_short(tmp_path, extra='[fixed]\n"plant.m_b" = -1.0')
    for cmd in (["cases", str(bad)], ["run", str(bad), "--out", str(tmp_path / "o"), "--serial"]):
        r = run_cli(cmd)
        assert r.returncode == 2, r.stderr
        assert "plant.m_b: -1.0 is below its min 1e-9" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o" / "results.csv").exists()
    swept = tmp_path / "swept.toml"
    swept.write_text(
        SHORT.format(controller='"Foftsmc"', stop=2.0, mode="grid", extra="").replace(
            'arm_q1_amplitude"]\nvalues = [0.2, 0.6]', 'dt_internal"]\nvalues = [0.001, 0.5]'
        )
    )
    r = run_cli(["cases", str(swept)])
    assert r.returncode == 2 and "case 1" in r.stderr and "plant.dt_internal: 0.5 is above its max" in r.stderr
    with pytest.raises(ConfigError, match="above its max"):
        sweep_mod.load(swept, DIST)


def test_issue11_every_case_failed_exits_1_with_the_errors(tmp_path):
    p = write_short(tmp_path, extra='[fixed]\n"plant.arm_t0" = 0.5\n"plant.arm_q2_omega" = 1e200')
    r = run_cli(["run", str(p), "--out", str(tmp_path / "o"), "--serial"])
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "batch: summary: 2 cases: 0 ok, 2 failed" in r.stdout
    assert "first errors (1 distinct shown)" in r.stdout and "[2 cases]" in r.stdout and "non-finite" in r.stdout
    assert "every case that ran failed" in r.stderr


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:{free}", "nonsense://foo", "tcp://"])
def test_issue11_bad_scheduler_address_one_line_exit_2(tmp_path, address):
    address = address.format(free=free_port())
    r = run_cli(
        [
            "run",
            str(write_short(tmp_path)),
            "--out",
            str(tmp_path / "o"),
            "--scheduler",
            address,
            "--connect-timeout",
            "2",
        ],
        timeout=60,
    )
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("batch: error: cannot connect to the scheduler"), r.stderr
    # Bounded by --connect-timeout: the message says it gave up at the timeout it was given.
    assert "within 2 s (--connect-timeout)" in r.stderr, r.stderr


def test_issue11_exit_codes_as_documented(tmp_path):
    r = run_cli(["run", "--help"])
    assert r.returncode == 0 and "exit codes:" in r.stdout and "130" in r.stdout
    r = run_cli(["run", str(write_short(tmp_path)), "--out", str(tmp_path / "o"), "--dist", "/nonexistent"])
    assert r.returncode == 2 and "FMU not found: /nonexistent/AerialManipulator.fmu" in r.stderr
    r = run_cli(["cases", str(tmp_path / "missing.toml")])
    assert r.returncode == 2 and "sweep file not found" in r.stderr
    one_fails = write_short(tmp_path, extra='[fixed]\n"plant.arm_t0" = 0.5', name="one.toml")
    one_fails.write_text(
        one_fails.read_text().replace("values = [0.2, 0.6]", "values = [0.2]")
        + '[parameters."plant.arm_q2_omega"]\nvalues = [1.0, 1e200]\n'
    )
    r = run_cli(["run", str(one_fails), "--out", str(tmp_path / "p"), "--serial"])
    assert r.returncode == 0 and "1 ok, 1 failed" in r.stdout, r.stderr
    r = run_cli(["run", str(one_fails), "--out", str(tmp_path / "q"), "--serial", "--strict"])
    assert r.returncode == 3


def test_issue11_default_plot_metric_for_any_stop_time(tmp_path):
    assert results_mod.default_metric(5.0) == "y.rms@0-5" and results_mod.default_metric(20.0) == "y.rms@10-20"
    r = run_cli(["run", str(write_short(tmp_path, stop=5.0)), "--out", str(tmp_path / "o"), "--serial"])
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "o" / "summary.png").stat().st_size > 10_000 and "y.rms@0-5 [m]" in r.stdout
    r = run_cli(["plot", str(tmp_path / "o")])
    assert r.returncode == 0, r.stderr


def test_issue11_retry_errors_replaces_the_error_rows(tmp_path):
    p = write_short(tmp_path)
    out = tmp_path / "o"
    o = run_sweep(sweep_mod.load(p, DIST), out, serial=True, progress=False)
    assert o.ran == 2 and o.errors == 0
    text = (out / "results.csv").read_text().splitlines()
    first = dict(zip(text[0].split(","), text[1].split(",")))
    # Turn the first row into a failed case (as a crashed worker would have left it).
    text[1] = text[1].replace(",ok,", ",error,boom,", 1).replace(",,", ",", 1)
    (out / "results.csv").write_text("\n".join(text) + "\n")
    assert rows_by_id(out / "results.csv")[first["case_id"]]["status"] == "error"
    o = run_sweep(sweep_mod.load(p, DIST), out, serial=True, progress=False, retry_errors=True)
    assert o.ran == 1 and o.errors == 0
    lines = (out / "results.csv").read_text().splitlines()
    assert len(lines) == 3  # header + one row per case: the error row was replaced, not kept
    rows = rows_by_id(out / "results.csv")
    assert {x["status"] for x in rows.values()} == {"ok"} and len(o.all_rows) == 2


def _interrupt_after_first_row(args, out, timeout=120, env=None):
    """Starts the CLI in its own process group, sends SIGINT to the whole group (as a terminal's
    Ctrl-C does) once a result row is written; returns (returncode, stderr)."""
    p = subprocess.Popen(
        [str(BATCH), *args],
        env=env or ENV,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + timeout
        results = out / "results.csv"
        while not (results.is_file() and len(results.read_text().splitlines()) >= 2):
            assert p.poll() is None, p.communicate()
            assert time.monotonic() < deadline
            time.sleep(0.05)
        os.killpg(p.pid, signal.SIGINT)
        _, stderr = p.communicate(timeout=60)
    finally:
        stop_proc(p)
    return p.returncode, stderr


@pytest.mark.parametrize("mode", ["serial", "local", "scheduler"])
def test_issue11_ctrl_c_prints_one_clean_line(tmp_path, mode, request):
    sweep_file = write_sweep(tmp_path, stop=12.0, warm="", q1=str([round(0.05 * i, 2) for i in range(1, 21)]))
    out = tmp_path / "o"
    args = ["run", str(sweep_file), "--out", str(out), "--no-progress"]
    env = None
    if mode == "scheduler":
        cluster = request.getfixturevalue("cluster")
        args += ["--scheduler", cluster["address"], *cluster["client_args"]]
        env = cluster["env"]
    else:
        args += {"serial": ["--serial"], "local": ["--workers", "2"]}[mode]
    code, stderr = _interrupt_after_first_row(args, out, env=env)
    assert code == 130, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    assert stderr.count("batch: interrupted") == 1 and stderr.strip().splitlines()[-1].startswith("batch: interrupted")
    # The rows written before the interrupt are kept whole (none torn), however many it was:
    # the interrupt follows the first row, the rest is a race with the workers.
    rows = rows_by_id(out / "results.csv")
    assert 1 <= len(rows) <= 40 and len(rows) == len((out / "results.csv").read_text().splitlines()) - 1
    assert {x["status"] for x in rows.values()} == {"ok"}, rows


def test_issue11_progress_line_documented_and_shown_off_terminal(tmp_path):
    help_text = " ".join(run_cli(["run", "--help"]).stdout.split())
    assert "--progress show the progress line on stderr, 'batch: DONE/TOTAL cases, F failed" in help_text
    r = run_cli(["run", str(write_short(tmp_path)), "--out", str(tmp_path / "o"), "--serial", "--progress"])
    assert r.returncode == 0 and "batch: 2/2 cases, 0 failed" in r.stderr, r.stderr


def test_issue11_traces_thinned_parquet(tmp_path):
    import pandas as pd
    import pyarrow.parquet as pq

    from aerialfmu.cosim.result import Result

    p = write_short(tmp_path, stop=3.0)
    full = run_sweep(
        sweep_mod.load(p, DIST),
        tmp_path / "a",
        serial=True,
        progress=False,
        traces=tmp_path / "csv",
        trace_format="csv",
    )
    thin = run_sweep(
        sweep_mod.load(p, DIST), tmp_path / "b", serial=True, progress=False, traces=tmp_path / "pq", trace_every=7
    )
    assert [r["case_id"] for r in thin.rows] == [r["case_id"] for r in full.rows]
    for row in full.rows:
        ref = Result.read_csv(tmp_path / "csv" / f"{row['case_id']}.csv")
        path = tmp_path / "pq" / f"{row['case_id']}.parquet"
        got = Result.read_parquet(path)
        assert ref.data.shape == (3001, 46)
        keep = list(range(0, 3001, 7)) + [3000]  # every 7th step and the stop time
        assert got.names == ref.names and got.units == ref.units
        assert np.array_equal(got.data.view(np.uint64), ref.data[keep].view(np.uint64))
        df = pd.read_parquet(path)  # the ecosystem reads it directly
        assert list(df.columns) == ref.names and len(df) == len(keep)
        assert pq.read_schema(path).field("x").metadata[b"unit"] == b"m"
        # smaller than the CSV of the same rows by far (measured: 2.6 MB CSV -> 146 kB at k = 7)
        assert path.stat().st_size < (tmp_path / "csv" / f"{row['case_id']}.csv").stat().st_size / 7 / 2


def test_issue11_plots_carry_units_and_legends_hide_no_data(tmp_path):
    from aerialfmu.batch import plot

    p = tmp_path / "two.toml"
    p.write_text(SWEEP.format(stop=2.0, warm="", q1="[0.2, 0.6, 1.0]"))
    sw = sweep_mod.load(p, DIST)
    o = run_sweep(sw, tmp_path / "o", serial=True, progress=False, plot=False)
    fig = plot.summary(
        o.all_rows, sw.names, "y.rms@0-2", tmp_path / "s.png", units=plot.units_of(sw.variables, sw.names)
    )
    ax = fig.axes[0]
    assert ax.get_xlabel() == "plant.arm_q1_amplitude [rad]" and ax.get_ylabel() == "y.rms@0-2 [m]"
    assert fig.axes[1].get_xlabel() == "plant.arm_q2_omega [rad/s]"
    fig.canvas.draw()
    for a in fig.axes:
        legend = a.get_legend()
        box = legend.get_window_extent()
        for line in a.get_lines():
            for xy in a.transData.transform(line.get_xydata()):
                assert not box.contains(*xy), (a.get_xlabel(), xy)


def test_issue11_cluster_without_the_package_is_named(tmp_path):
    """A scheduler and a worker whose Python cannot import aerialfmu (python -S: site-packages on
    PYTHONPATH but no .pth files, so not the editable install): one line naming the missing
    package and exit 1, nothing submitted or written (main crashed in its own detection code)."""
    import sysconfig

    port = free_port()
    env = {**ENV, "PYTHONPATH": sysconfig.get_paths()["purelib"]}
    py = [str(REPO / ".venv" / "bin" / "python"), "-S", "-m"]
    procs = [
        subprocess.Popen(
            py + args,
            env=env,
            cwd=tmp_path,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        for args in (
            [
                "distributed.cli.dask_scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                str(port),
                "--dashboard-address",
                "127.0.0.1:0",
            ],
            [
                "distributed.cli.dask_worker",
                f"tcp://127.0.0.1:{port}",
                "--nthreads",
                "1",
                "--dashboard-address",
                "127.0.0.1:0",
            ],
        )
    ]
    try:
        r = run_cli(
            [
                "run",
                str(write_short(tmp_path)),
                "--out",
                str(tmp_path / "o"),
                "--scheduler",
                f"tcp://127.0.0.1:{port}",
                "--connect-timeout",
                "30",
            ]
        )
    finally:
        for p in procs:
            stop_proc(p)
    assert r.returncode == 1, r.stderr
    assert (
        r.stderr.count("\n") == 1
        and "cannot import aerialfmu" in r.stderr
        and "No module named 'aerialfmu'" in r.stderr
    )
    assert not (tmp_path / "o" / "results.csv").exists()  # issue 22: no header-only file either


SENSORS_SWEEP = """
[sweep]
controller = ["Pid", "Ftsmc"]
stop_time = 11.0
step = 1e-3
sensors = true
warm_start_until = 9.0
[fixed]
"sensors.sigma_position" = 5e-4
"sensors.sample_period_position" = 5e-3
"sensors.sigma_rate" = 2.6e-3
"sensors.seed" = 11
[parameters."plant.arm_q1_amplitude"]
values = [0.3, 0.9]
"""


def test_sensors_sweep_warm_equals_cold_and_the_fmpy_master(tmp_path):
    """plant -> Sensors -> controller in the batch runner (`[sweep] sensors = true`): warm-started
    cases (the three FMU states serialized at 9 s) equal cold ones bit for bit, a cold case
    equals the FMPy master on the same three FMUs (aerialfmu.cosim.sensors), and the noise
    moves the numbers (the same sweep without Sensors differs)."""
    from aerialfmu.cosim.result import Result
    from aerialfmu.cosim.sensors import sensors_cosimulation

    path = tmp_path / "sensors.toml"
    path.write_text(SENSORS_SWEEP)
    sw = sweep_mod.load(path, DIST)
    warm = run_sweep(sw, tmp_path / "warm", serial=True, traces=tmp_path / "tw", progress=False, plot=False)
    cold = run_sweep(sw, tmp_path / "cold", serial=True, cold=True, traces=tmp_path / "tc", progress=False, plot=False)
    assert warm.warm and not cold.warm and len(warm.rows) == 4
    assert all(r["status"] == "ok" for r in warm.rows + cold.rows), [r["error"] for r in warm.rows + cold.rows]
    warm_bits, cold_bits = metric_bits(rows_by_id(warm.results_path)), metric_bits(rows_by_id(cold.results_path))
    assert sorted(warm_bits) == sorted(cold_bits)
    assert all(np.array_equal(warm_bits[cid], cold_bits[cid]) for cid in warm_bits)
    row = next(r for r in cold.rows if r["controller"] == "Ftsmc" and r["plant.arm_q1_amplitude"] == 0.9)
    trace = Result.read_parquet(tmp_path / "tc" / f"{row['case_id']}.parquet")
    sim = sensors_cosimulation(
        DIST / "AerialManipulator.fmu",
        DIST / "Sensors.fmu",
        DIST / "Ftsmc.fmu",
        start_values={
            "plant": {"arm_q1_amplitude": 0.9},
            "sensors": {k.split(".", 1)[1]: v for k, v in sw.fixed.items()},
        },
        record=["plant.x", "plant.theta", "controller.F", "controller.tau_y"],
    )
    ref = sim.run(11.0, 1e-3)
    for name in ("x", "theta", "F", "tau_y"):
        assert np.array_equal(np.asarray(trace[name]).view(np.uint64), np.asarray(ref[name]).view(np.uint64)), name
    plain = sweep_mod.from_dict(
        {
            "sweep": {"controller": "Ftsmc", "stop_time": 11.0},
            "parameters": {"plant.arm_q1_amplitude": {"values": [0.9]}},
        },
        DIST,
    )
    assert plain.cases()[0].id != row["case_id"]  # the id says "with Sensors"
    other = run_sweep(plain, tmp_path / "plain", serial=True, progress=False, plot=False).rows[0]
    assert other["theta.rms@0-11"] != row["theta.rms@0-11"]


def test_sensors_names_need_sensors_true(tmp_path):
    doc = {"sweep": {"controller": "Pid"}, "parameters": {"sensors.sigma_position": {"values": [0.0, 1e-3]}}}
    with pytest.raises(ConfigError, match="add sensors = true to \\[sweep\\]"):
        sweep_mod.from_dict(doc, DIST)
    doc["sweep"]["sensors"] = "yes"
    with pytest.raises(ConfigError, match="sensors must be true or false"):
        sweep_mod.from_dict(doc, DIST)


def _faults_of_column_arrays() -> dict:
    """Minor page faults of 50 rounds of metric-like numpy work on a 40 001-sample column
    (320 kB, as one column of a 40 s study case), in the calling process; its allocator setting
    and profiler state."""
    import resource

    import dask
    import numpy

    column = numpy.linspace(0.0, 1.0, 40_001)
    (column * column).sum()  # the first big array: glibc raises its mmap threshold on the free
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(50):
        (column * column).sum()
    return {
        "faults": resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before,
        "trim": os.environ.get("MALLOC_TRIM_THRESHOLD_"),
        "profile": dask.config.get("distributed.worker.profile.enabled"),
    }


def test_embedded_workers_allocate_as_in_process(monkeypatch):
    from distributed import Client, LocalCluster

    # The nanny writes its pre-spawn environment into this process's os.environ: undone at the end.
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    with cluster_mod.local_cluster(1) as local, Client(local) as client:
        (ours,) = client.run(_faults_of_column_arrays).values()
    with (
        LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1", dashboard_address=None) as local,
        Client(local) as client,
    ):
        (defaults,) = client.run(_faults_of_column_arrays).values()
    assert ours["trim"] is None and ours["profile"] is False, ours
    assert defaults["trim"] == "65536" and defaults["profile"] is True, defaults
    # 50 arrays of 79 pages each: every one faulted in afresh under Dask's defaults.
    assert defaults["faults"] >= 50 * 70, defaults
    assert ours["faults"] < 500, ours


def _lost_heartbeat_logged() -> list[str]:
    """In a worker: what distributed.worker logs for a heartbeat that fails with OSError, and
    for another error (captured by a handler on the logger itself)."""
    import logging

    from aerialfmu.batch.embedded_worker import HEARTBEAT_LOST

    seen: list[str] = []

    class Keep(logging.Handler):
        def emit(self, record):
            seen.append(record.getMessage())

    log = logging.getLogger("distributed.worker")
    handler = Keep(logging.ERROR)
    log.addHandler(handler)
    try:
        log.error(HEARTBEAT_LOST + ".")
        log.error("another worker error")
    finally:
        log.removeHandler(handler)
    return seen


def test_embedded_workers_drop_only_the_lost_heartbeat_message():
    """The embedded cluster's workers preload aerialfmu.batch.embedded_worker: a heartbeat lost
    while the cluster closes (a traceback on Ctrl-C, 1 run in 5) is not printed; other worker
    errors are."""
    from distributed import Client

    with cluster_mod.local_cluster(1) as local, Client(local) as client:
        (seen,) = client.run(_lost_heartbeat_logged).values()
    assert seen == ["another worker error"], seen


def test_the_dask_sync_cancel_name_error_is_dropped_and_nothing_else():
    """Ctrl-C inside distributed.utils.sync before its future exists: the cancel callback's
    NameError (a Dask bug) is not logged; any other error of that logger is."""
    import logging
    import sys

    def record_of(source: str, filename: str) -> logging.LogRecord:
        namespace: dict = {}
        exec(compile(source, filename, "exec"), namespace)
        try:
            namespace["cancel"]()
        except NameError:
            info = sys.exc_info()
            return logging.LogRecord("tornado.application", logging.ERROR, "", 0, "Exception in callback", (), info)
        raise AssertionError("no NameError")

    drop = cluster_mod.SYNC_CANCEL_NAME_ERROR
    dask_utils = "/site-packages/distributed/utils.py"
    assert not drop.filter(record_of("def cancel():\n    future\n", dask_utils))
    assert drop.filter(record_of("def cancel():\n    other\n", dask_utils))
    assert drop.filter(record_of("def cancel():\n    future\n", "/site-packages/mine.py"))
    assert drop.filter(logging.LogRecord("tornado.application", logging.ERROR, "", 0, "boom", (), None))
