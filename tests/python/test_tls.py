"""TLS for the batch runner and the study on a real cluster (issue 22): a `dask scheduler` and
a `dask worker` on loopback with `--protocol tls`, mutual authentication and
distributed.comm.require-encryption, with a CA and certificates made here by `openssl`.

* a TLS sweep (aerialfmu-batch) and a TLS study (aerialfmu-study) complete, with results
  bit-identical to serial runs;
* the scheduler itself refuses, in the TLS handshake, a client that trusts the cluster's CA
  (so that it would accept the scheduler) but presents no certificate
  (TLSV13_ALERT_CERTIFICATE_REQUIRED) or one of another CA (TLSV1_ALERT_UNKNOWN_CA); the
  scheduler logs why, and its sets of workers and clients are unchanged; a client with the
  cluster's certificate gets through to Dask's own handshake (the positive control);
* our CLI: a client without a certificate (refused by the CLI before it connects), with one of
  another CA (refused by the scheduler: its log says why), or through plain tcp:// is refused:
  one line on stderr, exit 2, no results.csv;
* a worker that trusts the cluster's CA but presents another CA's certificate cannot join: the
  scheduler refuses it in the handshake and its workers are unchanged;
* a refused connection leaves no header-only results.csv, and a results file of an older
  layout is refused with a message that says what to do.
"""

from __future__ import annotations

import csv
import socket
import ssl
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

#: The scheduler's log line for a connection it refused in the TLS handshake (distributed.comm.tcp).
REFUSED = "TLS handshake failed with remote"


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
        yield {"address": address, "port": port, "dir": d, "client": client, "spawn": spawn}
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


def members(client) -> tuple[list[str], list[str]]:
    """The scheduler's own sets of workers and clients (asked on the scheduler)."""
    return client.run_on_scheduler(
        lambda dask_scheduler: (sorted(dask_scheduler.workers), sorted(dask_scheduler.clients))
    )


def scheduler_refusals(d) -> list[str]:
    return [line for line in (d / "scheduler.log").read_text().splitlines() if REFUSED in line]


def wait_for_refusal(d, before: int, reason: str) -> str:
    """The first refusal the scheduler logged after the `before` ones; it must name `reason`.
    Polls the log (an event: the line is written when the handshake fails), at most 600 times."""
    for _ in range(600):
        new = scheduler_refusals(d)[before:]
        if new:
            assert reason in new[0], new[0]
            return new[0]
        time.sleep(0.1)
    pytest.fail(f"the scheduler logged no refusal ('{REFUSED}'); expected one naming {reason}")


def tls_probe(port: int, ca, cert=None, key=None) -> str:
    """A raw TLS client of the scheduler that trusts `ca` and presents `cert` (or none): 'ok'
    when the scheduler accepts it (its first bytes of Dask's handshake arrive), else the TLS
    reason of the refusal (TLS 1.3: the server's alert arrives on the first read)."""
    ctx = ssl.SSLContext(ssl.PROTOCOL_TLS_CLIENT)  # verifies the scheduler's certificate and name
    ctx.load_verify_locations(str(ca))
    if cert:
        ctx.load_cert_chain(str(cert), str(key))
    with socket.create_connection(("127.0.0.1", port), timeout=60) as raw:
        try:
            with ctx.wrap_socket(raw, server_hostname="127.0.0.1") as s:
                return "ok" if s.recv(1) else "closed"
        except ssl.SSLError as e:
            return str(e.reason)


@pytest.mark.parametrize(
    "who, cert, client_sees, scheduler_logs",
    [
        ("no certificate", None, "TLSV13_ALERT_CERTIFICATE_REQUIRED", "PEER_DID_NOT_RETURN_A_CERTIFICATE"),
        ("another CA's certificate", "rogue", "TLSV1_ALERT_UNKNOWN_CA", "CERTIFICATE_VERIFY_FAILED"),
    ],
)
def test_scheduler_refuses_a_client_without_our_certificate(tls_cluster, who, cert, client_sees, scheduler_logs):
    """Mutual authentication on the scheduler's side: the client trusts the cluster's CA, so
    any refusal is the scheduler's."""
    d, client = tls_cluster["dir"], tls_cluster["client"]
    before = members(client)
    n = len(scheduler_refusals(d))
    key = d / f"{cert}.key" if cert else None
    assert tls_probe(tls_cluster["port"], d / "ca.pem", cert and d / f"{cert}.pem", key) == client_sees, who
    wait_for_refusal(d, n, scheduler_logs)
    assert members(client) == before, who
    # The positive control: the same probe with the cluster's client certificate is accepted.
    assert tls_probe(tls_cluster["port"], d / "ca.pem", d / "client.pem", d / "client.key") == "ok"


@pytest.mark.parametrize(
    "who",
    [
        "no certificate",
        "only the CA file",
        "another CA's certificate",
        "plain tcp://",
        "TLS options to a tcp:// address",
    ],
)
def test_refused_clients_write_nothing(tmp_path, tls_cluster, who):
    d = tls_cluster["dir"]
    address = tls_cluster["address"]
    extra = {
        # Refused by our CLI before it connects (the scheduler's refusal: the test above).
        "no certificate": [],
        "only the CA file": ["--tls-ca-file", str(d / "ca.pem")],  # was a TypeError at connect time
        # Trusts the cluster's CA: the scheduler is the one that refuses.
        "another CA's certificate": ["--tls-ca-file", str(d / "ca.pem"), *tls_args(d, "other-ca", "rogue")[2:]],
        "plain tcp://": [],
        "TLS options to a tcp:// address": tls_args(d, "ca", "client"),
    }[who]
    if who.startswith(("plain", "TLS options")):
        address = address.replace("tls://", "tcp://")
    before = members(tls_cluster["client"])
    n = len(scheduler_refusals(d))
    sweep_file = write_sweep(tmp_path, stop=2.0, warm="")
    out = tmp_path / "out"
    env_args = ["run", str(sweep_file), "--out", str(out), "--scheduler", address, "--connect-timeout", "3", *extra]
    r = run(BATCH, env_args, timeout=60)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and lines[0].startswith("batch: error: "), (who, r.stderr)
    assert not (out / "results.csv").exists(), who
    what = {
        "no certificate": "--tls-cert",
        "only the CA file": "give this client's certificate with --tls-cert",
        "another CA's certificate": "cannot connect",
        "plain tcp://": "cannot connect",
        "TLS options to a tcp:// address": "need a tls:// scheduler address",
    }[who]
    assert what in lines[0], (who, lines[0])
    if who == "another CA's certificate":
        wait_for_refusal(d, n, "CERTIFICATE_VERIFY_FAILED")
    assert members(tls_cluster["client"]) == before, who


def test_worker_with_another_ca_cannot_join(tls_cluster):
    """The rogue worker trusts the cluster's CA (it would accept the scheduler) and presents a
    certificate of another CA: the scheduler refuses it in the handshake."""
    d = tls_cluster["dir"]
    client = tls_cluster["client"]
    before = members(client)
    n = len(scheduler_refusals(d))
    p = tls_cluster["spawn"](
        [
            str(DASK),
            "worker",
            tls_cluster["address"],
            "--nthreads",
            "1",
            "--no-nanny",
            "--host",
            "127.0.0.1",
            "--tls-ca-file",
            str(d / "ca.pem"),
            *tls_args(d, "other-ca", "rogue")[2:],
        ],
        "rogue-worker",
    )
    try:
        wait_for_refusal(d, n, "CERTIFICATE_VERIFY_FAILED")
        assert p.poll() is None or p.returncode != 0
        assert members(client) == before
    finally:
        stop_proc(p)
    assert members(client) == before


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
