"""Dask for the batch runner and the study: the cluster (an embedded LocalCluster or an existing
scheduler), one task per case, results handed back as they complete.

* the embedded ``LocalCluster(n_workers=<cores>, threads_per_worker=1, processes=True)``: its
  worker processes are started with SIGINT ignored, so Ctrl-C reaches only this process (which
  closes the cluster) and not every worker with a KeyboardInterrupt traceback;
* an existing scheduler (``tls://HOST:PORT``, or ``tcp://`` on loopback only: a scheduler runs
  whatever pickled function a client sends, so anyone who reaches a plain port runs code on
  every worker): scheduler and workers unpickle the tasks, so they need this package installed
  (the same environment everywhere); that is checked before anything is submitted, with a
  one-line message when it is missing. A bad address, an unreachable scheduler or a refused
  TLS handshake is a ConfigError after the connect timeout.

TLS: the client's CA, certificate and key (`Tls`: the options --tls-ca-file, --tls-cert,
--tls-key, Dask's own names), each one not given taken from Dask's configuration
(distributed.comm.tls.ca-file, .client.cert, .client.key); with any option given, encryption is
required (distributed.comm.require-encryption) and the address must be tls://.

The embedded cluster's workers run with WORKER_CONFIG (Dask's documented configuration keys),
so that a case costs in a worker what it costs in-process: no MALLOC_TRIM_THRESHOLD_ in their
environment, no statistical profiler. Workers of an existing scheduler take these from their
own Dask configuration (a YAML file in DASK_CONFIG or ~/.config/dask). The embedded workers
also preload aerialfmu.batch.embedded_worker, which drops the one error message a worker logs
when the closing cluster's scheduler stops before it.

The FMU files (and warm-start states) travel inside a WorkerPlugin (runner.BatchAssets), which
the scheduler also hands to workers that join or restart later; it is unregistered at the end.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import signal
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from aerialfmu.errors import ConfigError, CosimError

#: The Dask configuration of the embedded LocalCluster's workers (the nanny hands the client's
#: configuration, with these set, to the worker processes it starts).
WORKER_CONFIG: dict[str, Any] = {
    # Dask's nanny puts MALLOC_TRIM_THRESHOLD_=65536 into each worker's environment (memory
    # given back to the OS sooner). Setting it turns glibc's dynamic mmap threshold off, so
    # every allocation above 128 KiB (one 40 s column at 1 ms is 320 kB) is mmapped and
    # unmapped again: about 5 500 page faults per study case, +14 % CPU (scripts/bench_study.py).
    # Unset (None), a worker allocates as the client process does.
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    # The statistical profiler (a stack sample every 10 ms, for the dashboard's Profile page):
    # about 2 % of a core per busy worker, taken from the cases when every core runs one.
    "distributed.worker.profile.enabled": False,
    # A lost heartbeat while the embedded cluster closes is not an error (embedded_worker.py).
    "distributed.worker.preload": ["aerialfmu.batch.embedded_worker"],
    # A case whose FMU kills its worker process (SIGSEGV, abort) runs once more on a fresh
    # worker, then is a failed row (KilledWorker); Dask's default, 3, restarts a worker 4 times
    # for each such case. One lost worker (a machine going away) still costs no case.
    "distributed.scheduler.allowed-failures": 1,
}


def local_cluster(n_workers: int):
    """An embedded LocalCluster of `n_workers` single-threaded worker processes on loopback,
    with WORKER_CONFIG, started with SIGINT ignored (see the module doc)."""
    import dask
    from distributed import LocalCluster

    with sigint_ignored(), dask.config.set(WORKER_CONFIG):
        return LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.ERROR,
        )


@dataclass(frozen=True)
class Tls:
    """The client's TLS files for a tls:// scheduler, PEM (None: from Dask's configuration)."""

    ca_file: str | None = None
    cert: str | None = None
    key: str | None = None

    def given(self) -> bool:
        return any((self.ca_file, self.cert, self.key))


def add_where_arguments(parser: argparse.ArgumentParser) -> None:
    """--scheduler ADDRESS or --serial (neither: an embedded LocalCluster)."""
    g = parser.add_mutually_exclusive_group()
    g.add_argument(
        "--scheduler",
        help="address of an existing dask scheduler: tls://HOST:8786 (with --tls-*), or tcp://127.0.0.1:8786 "
        "on loopback only (anyone reaching a plain port runs code on the workers)",
    )
    g.add_argument("--serial", action="store_true", help="run every case in this process (no dask)")


def add_tls_arguments(parser: argparse.ArgumentParser) -> None:
    """--tls-ca-file, --tls-cert, --tls-key (the names of `dask scheduler` and `dask worker`)."""
    g = parser.add_argument_group(
        "TLS (a tls:// --scheduler; options not given come from Dask's configuration, distributed.comm.tls.*)"
    )
    g.add_argument("--tls-ca-file", help="the CA certificate(s) that signed the scheduler's and workers' (PEM)")
    g.add_argument("--tls-cert", help="this client's certificate (PEM), signed by that CA")
    g.add_argument("--tls-key", help="this client's private key (PEM; default: inside --tls-cert)")


def tls_of(args: argparse.Namespace) -> Tls:
    return Tls(args.tls_ca_file, args.tls_cert, args.tls_key)


def security(scheduler: str, tls: Tls | None):
    """The distributed.Security of a client of `scheduler`: None (Dask's configuration) without
    TLS options; else their files, encryption required. ConfigError for TLS options with a
    non-tls:// address or a missing file."""
    if tls is None or not tls.given():
        if scheduler.startswith("tls://"):
            from distributed import Security

            configured = Security()  # Dask's configuration
            if not (getattr(configured, "tls_ca_file", None) and getattr(configured, "tls_client_cert", None)):
                raise ConfigError(
                    f"the scheduler {scheduler} is TLS: give this client's CA and certificate with --tls-ca-file, "
                    "--tls-cert, --tls-key (or Dask's configuration distributed.comm.tls.ca-file, .client.cert, "
                    ".client.key)"
                )
        return None
    if not scheduler.startswith("tls://"):
        raise ConfigError(f"--tls-ca-file/--tls-cert/--tls-key need a tls:// scheduler address, got {scheduler!r}")
    for option, path in (("--tls-ca-file", tls.ca_file), ("--tls-cert", tls.cert), ("--tls-key", tls.key)):
        if path is not None and not Path(path).is_file():
            raise ConfigError(f"{option} {path}: no such file")
    from distributed import Security

    # Without a client certificate (given, or in Dask's configuration) Dask builds no client
    # context: a TypeError when connecting.
    if tls.cert is None and not getattr(Security(), "tls_client_cert", None):
        raise ConfigError(
            f"the scheduler {scheduler} authenticates its clients (mutual TLS): give this client's certificate "
            "with --tls-cert (and --tls-key) beside --tls-ca-file"
        )

    return Security(tls_ca_file=tls.ca_file, tls_client_cert=tls.cert, tls_client_key=tls.key, require_encryption=True)


def cores() -> int:
    """The cores this process may run on (the embedded cluster's default worker count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        return os.cpu_count() or 1


class _SyncCancelNameError(logging.Filter):
    """Drops tornado's log of one Dask bug: Ctrl-C inside distributed.utils.sync before its
    future exists makes the callback that cancels it raise NameError (distributed 2026.11.0
    declares `future` without assigning it), logged with a traceback on the client's loop."""

    def filter(self, record: logging.LogRecord) -> bool:
        exc = record.exc_info[1] if record.exc_info else None
        if not isinstance(exc, NameError) or "'future'" not in str(exc):
            return True
        tb = exc.__traceback__
        while tb is not None and tb.tb_next is not None:
            tb = tb.tb_next
        code = tb.tb_frame.f_code if tb is not None else None
        return not (code is not None and code.co_name == "cancel" and code.co_filename.endswith("distributed/utils.py"))


SYNC_CANCEL_NAME_ERROR = _SyncCancelNameError()


@contextlib.contextmanager
def sigint_ignored() -> Iterator[None]:
    """SIGINT ignored in this block (main thread only): processes started here inherit it,
    and cleanup is not broken off by a second Ctrl-C."""
    if sys.platform == "win32" or signal.getsignal(signal.SIGINT) is None:  # pragma: no cover
        yield
        return
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def connect(scheduler: str, timeout: float, tls: Tls | None = None):
    """A Client of the scheduler at `scheduler`, with the cluster checked: ConfigError when the
    address is bad or nothing answers within `timeout` s, CosimError when the cluster cannot run
    this package's tasks (not installed on the scheduler or on workers) or has no worker. `tls`:
    see `security`."""
    from distributed import Client

    sec = security(scheduler, tls)

    quiet = logging.getLogger("distributed")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)  # the failure is reported below, in one line
    try:
        client = Client(scheduler, timeout=timeout, security=sec)
    except (OSError, TimeoutError, ValueError, TypeError, RuntimeError) as e:  # RuntimeError: encryption required
        raise ConfigError(
            f"cannot connect to the scheduler {scheduler!r} within {timeout:g} s "
            f"(--connect-timeout): {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"
        ) from None
    finally:
        quiet.setLevel(level)
    try:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except TimeoutError:
            raise CosimError(
                f"the scheduler {scheduler} has no worker (waited {timeout:g} s, --connect-timeout)"
            ) from None

        def import_error() -> str:  # nested, so cloudpickle sends it by value: no aerialfmu needed there
            import importlib

            try:
                importlib.import_module("aerialfmu.batch.runner")
                return ""
            except Exception as e:  # noqa: BLE001 - reported below
                return f"{type(e).__name__}: {e}"

        where = {"scheduler": client.run_on_scheduler(import_error), **client.run(import_error)}
        missing = {w: e for w, e in where.items() if e}
        if missing:
            worker, error = next(iter(missing.items()))
            raise CosimError(
                f"{len(missing)} of {len(where)} cluster processes (scheduler and workers) cannot import "
                f"aerialfmu ({worker}: {error}): install this package in the environment that runs "
                "`dask scheduler` and `dask worker` (README, 'Batch sweeps on Dask')"
            )
    except BaseException:
        client.close()
        raise
    return client


def run_tasks(
    fn: Callable[[dict], Any],
    tasks: list[dict],
    key_of: Callable[[dict], str],
    on_result: Callable[[Any], None],
    on_failure: Callable[[dict, str], None],
    plugin,
    scheduler: str | None,
    n_workers: int | None,
    connect_timeout: float,
    retries: int,
    on_lost_worker: Callable[[str, list[dict]], None] | None = None,
    tls: Tls | None = None,
) -> None:
    """Runs `fn(task)` for every task on the cluster (`scheduler`, or an embedded LocalCluster
    of `n_workers` processes, default cores()), with `plugin` registered (runner.BatchAssets):
    `on_result(fn's value)` as each completes, `on_failure(task, message)` when a task failed
    on the cluster (a lost worker beyond `retries`, ...), `on_lost_worker(address, running
    tasks)` when a worker leaves unexpectedly (its tasks are rescheduled by the scheduler).
    `tls`: the client's TLS files for `scheduler` (see `security`)."""
    from distributed import Client, as_completed

    logging.getLogger("tornado.application").addFilter(SYNC_CANCEL_NAME_ERROR)  # once: addFilter is idempotent
    local = None
    if scheduler:
        client = connect(scheduler, connect_timeout, tls)
    else:
        local = local_cluster(n_workers or cores())  # workers inherit SIG_IGN: Ctrl-C is ours to handle
        client = Client(local, timeout=connect_timeout)
    by_key: dict[str, dict] = {}
    try:
        if on_lost_worker is not None:
            report = on_lost_worker

            def worker_removed(event) -> None:
                _, msg = event
                if msg.get("action") == "remove-worker" and not msg.get("expected"):
                    report(str(msg.get("worker")), [by_key[k] for k in msg.get("processing-tasks", ()) if k in by_key])

            client.subscribe_topic("all", worker_removed)
        client.register_plugin(plugin, name=plugin.name)
        futures = []
        for t in tasks:
            f = client.submit(fn, t, key=f"{key_of(t)}-{plugin.nonce}", retries=retries, pure=False)
            by_key[f.key] = t
            futures.append(f)
        for f in as_completed(futures):
            t = by_key[f.key]
            try:
                on_result(f.result())
            except Exception as e:  # noqa: BLE001 - KilledWorker, lost data, ...: failures are data
                why = (
                    " (the case ended its worker process twice: an FMU crashed it, or the case ran over its time limit)"
                    if type(e).__name__ == "KilledWorker"
                    else ""
                )
                on_failure(t, f"task failed on the cluster: {type(e).__name__}: {e}{why}")
            f.release()
    finally:
        # An embedded cluster's scheduler runs in this process: a client that leaves mid-event
        # can make it log "Closed comm ... while trying to write" at CRITICAL, with a
        # traceback, while it closes (seen on Ctrl-C under load). Its end is ours: not logged.
        quiet = logging.getLogger("distributed") if local is not None else None
        level = quiet.level if quiet is not None else logging.NOTSET
        if quiet is not None:
            quiet.setLevel(logging.CRITICAL + 1)
        with sigint_ignored():
            if on_lost_worker is not None:
                with contextlib.suppress(Exception):
                    client.unsubscribe_topic("all")
            with contextlib.suppress(Exception):
                client.unregister_worker_plugin(plugin.name)
            with contextlib.suppress(Exception):
                client.close()
            if local is not None:
                with contextlib.suppress(Exception):
                    local.close()
        if quiet is not None:
            quiet.setLevel(level)
