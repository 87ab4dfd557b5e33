"""TLS for the batch runner and the study on a real cluster (issue 22): a `dask scheduler` and
a `dask worker` on loopback with `--protocol tls`, mutual authentication and
distributed.comm.require-encryption, with a CA and certificates made here by `openssl`.

* a TLS sweep (aerialfmu-batch) and a TLS study (aerialfmu-study) complete, with results
  bit-identical to serial runs;
* a client without a certificate, with one signed by another CA, or through plain tcp:// is
  refused: one line on stderr, exit 2, no results.csv;
* a worker with another CA's certificate cannot join the scheduler;
* a refused connection leaves no header-only results.csv, and a results file of an older
  layout is refused with a message that says what to do.
"""

from __future__ import annotations

import csv
import shutil
import subprocess
import time

import pytest
from helpers.tls_certs import make_ca, make_cert, make_cluster_certs, security, tls_args
from test_batch import BATCH, DIST, ENV, REPO, assert_same_metrics, free_port, rows_by_id, stop_proc, write_sweep

from aerialfmu.batch import sweep as sweep_mod
from aerialfmu.batch.execute import run_sweep

STUDY = REPO / ".venv" / "bin" / "aerialfmu-study"
DASK = REPO / ".venv" / "bin" / "dask"
#: Both ends of every connection encrypted (Dask's configuration, as a user would set it).
TLS_ENV = {**ENV, "DASK_DISTRIBUTED__COMM__REQUIRE_ENCRYPTION": "True"}

pytestmark = pytest.mark.skipif(shutil.which("openssl") is None, reason="needs the openssl command")


@pytest.fixture(scope="module")
def tls_cluster(tmp_path_factory):
    """A TLS scheduler and one worker (2 processes) on loopback; the certificates of a client
    of the cluster's CA (`client`) and of another CA (`rogue`)."""
    from distributed import Client

    d = tmp_path_factory.mktemp("tls")
    make_cluster_certs(d)
    make_ca(d, "other-ca")
    make_cert(d, "other-ca", "rogue")
    port = free_port()
    address = f"tls://127.0.0.1:{port}"
    procs, logs = [], []

    def spawn(args, name):
        log = open(d / f"{name}.log", "w")  # noqa: SIM115 - closed with the processes at the end
        logs.append(log)
        procs.append(
            subprocess.Popen(args, env=TLS_ENV, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        )
        return procs[-1]

    client_security = security(d, "ca", "client")
    try:
        spawn(
            [
                str(DASK),
                "scheduler",
                "--protocol",
                "tls",
                "--host",
                "127.0.0.1",
                "--port",
                str(port),
                "--dashboard-address",
                "127.0.0.1:0",
                *tls_args(d, "ca", "scheduler"),
            ],
            "scheduler",
        )
        spawn(
            [
                str(DASK),
                "worker",
                address,
                "--nworkers",
                "2",
                "--nthreads",
                "1",
                "--host",
                "127.0.0.1",
                *tls_args(d, "ca", "worker"),
            ],
            "worker",
        )
        deadline = time.monotonic() + 60
        client = None
        while client is None:
            try:
                client = Client(address, security=client_security, timeout=5)
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        client.wait_for_workers(2, timeout=60)
        yield {"address": address, "dir": d, "client": client, "spawn": spawn}
        client.close()
    finally:
        for p in reversed(procs):
            stop_proc(p)
        for log in logs:
            log.close()


def run(tool, args, timeout=180, env=None):
    return subprocess.run(
        [str(tool), *args], env=env or TLS_ENV, cwd=REPO, capture_output=True, text=True, timeout=timeout
    )


def test_tls_sweep_equals_serial(tmp_path, tls_cluster):
    d = tls_cluster["dir"]
    sweep_file = write_sweep(tmp_path, stop=3.0, warm="")
    out = tmp_path / "tls"
    r = run(
        BATCH,
        [
            "run",
            str(sweep_file),
            "--out",
            str(out),
            "--scheduler",
            tls_cluster["address"],
            *tls_args(d, "ca", "client"),
        ],
    )
    assert r.returncode == 0, r.stderr
    serial = run_sweep(sweep_mod.load(sweep_file, DIST), tmp_path / "serial", serial=True, progress=False, plot=False)
    remote = rows_by_id(out / "results.csv")
    assert len(remote) == 6 and all(row["status"] == "ok" for row in remote.values())
    assert {row["worker"] for row in remote.values()} <= {
        f"{w}" for w in tls_cluster["client"].scheduler_info()["workers"]
    }
    assert_same_metrics(remote, rows_by_id(serial.results_path))


def test_tls_files_from_dask_configuration(tmp_path, tls_cluster):
    """No --tls-* option: the client's files come from Dask's configuration (here its
    environment variables, DASK_DISTRIBUTED__COMM__TLS__...)."""
    d = tls_cluster["dir"]
    env = {
        **TLS_ENV,
        "DASK_DISTRIBUTED__COMM__TLS__CA_FILE": str(d / "ca.pem"),
        "DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT": str(d / "client.pem"),
        "DASK_DISTRIBUTED__COMM__TLS__CLIENT__KEY": str(d / "client.key"),
    }
    sweep_file = write_sweep(tmp_path, stop=2.0, warm="")
    out = tmp_path / "out"
    r = run(BATCH, ["run", str(sweep_file), "--out", str(out), "--scheduler", tls_cluster["address"]], env=env)
    assert r.returncode == 0, r.stderr
    rows = rows_by_id(out / "results.csv")
    assert len(rows) == 6 and all(row["status"] == "ok" for row in rows.values())


def test_tls_study_equals_serial(tmp_path, tls_cluster):
    d = tls_cluster["dir"]
    common = [
        "run",
        "--cases",
        "1",
        "--families",
        "model",
        "--controllers",
        "Pid",
        "--stop-time",
        "12",
        "--engine",
        "fmpy",
        "--no-report",
    ]
    r = run(
        STUDY,
        [*common, "--out", str(tmp_path / "tls"), "--scheduler", tls_cluster["address"], *tls_args(d, "ca", "client")],
    )
    assert r.returncode == 0, r.stderr
    s = run(STUDY, [*common, "--out", str(tmp_path / "serial"), "--serial"])
    assert s.returncode == 0, s.stderr

    def rows(p):
        with open(p / "results.csv", newline="") as f:
            return [{k: v for k, v in row.items() if k not in ("wall_time_s", "worker")} for row in csv.DictReader(f)]

    assert rows(tmp_path / "tls") == rows(tmp_path / "serial") and len(rows(tmp_path / "serial")) == 2


@pytest.mark.parametrize(
    "who", ["no certificate", "another CA's certificate", "plain tcp://", "TLS options to a tcp:// address"]
)
def test_refused_clients_write_nothing(tmp_path, tls_cluster, who):
    d = tls_cluster["dir"]
    address = tls_cluster["address"]
    extra = {
        "no certificate": [],
        "another CA's certificate": tls_args(d, "other-ca", "rogue"),
        "plain tcp://": [],
        "TLS options to a tcp:// address": tls_args(d, "ca", "client"),
    }[who]
    if who.startswith(("plain", "TLS options")):
        address = address.replace("tls://", "tcp://")
    sweep_file = write_sweep(tmp_path, stop=2.0, warm="")
    out = tmp_path / "out"
    env_args = ["run", str(sweep_file), "--out", str(out), "--scheduler", address, "--connect-timeout", "3", *extra]
    r = run(BATCH, env_args, timeout=60)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and lines[0].startswith("batch: error: "), (who, r.stderr)
    assert not (out / "results.csv").exists(), who
    what = {
        "no certificate": "--tls-cert",
        "another CA's certificate": "cannot connect",
        "plain tcp://": "cannot connect",
        "TLS options to a tcp:// address": "need a tls:// scheduler address",
    }[who]
    assert what in lines[0], (who, lines[0])


def test_worker_with_another_ca_cannot_join(tls_cluster):
    d = tls_cluster["dir"]
    client = tls_cluster["client"]
    before = set(client.scheduler_info()["workers"])
    p = tls_cluster["spawn"](
        [
            str(DASK),
            "worker",
            tls_cluster["address"],
            "--nthreads",
            "1",
            "--no-nanny",
            "--death-timeout",
            "8",
            "--host",
            "127.0.0.1",
            *tls_args(d, "other-ca", "rogue"),
        ],
        "rogue-worker",
    )
    try:
        p.wait(timeout=60)  # gives up: it cannot reach the scheduler through TLS
    finally:
        stop_proc(p)
    assert p.returncode != 0
    assert set(client.scheduler_info()["workers"]) == before


def test_old_layout_results_file_is_refused_with_what_to_do(tmp_path):
    sweep_file = write_sweep(tmp_path, stop=2.0, warm="")
    sw = sweep_mod.load(sweep_file, DIST)
    out = tmp_path / "out"
    out.mkdir()
    old = "case_id,index,status,error,wall_time_s,worker\nabc,0,ok,,0.1,local\n"  # no controller, pid, metrics
    (out / "results.csv").write_text(old)
    r = run(BATCH, ["run", str(sweep_file), "--out", str(out), "--serial"], timeout=60)
    assert r.returncode == 2, r.stderr
    assert "another --out" in r.stderr and "controller" in r.stderr, r.stderr
    assert (out / "results.csv").read_text() == old  # untouched
    assert sw.names  # the sweep itself is fine
