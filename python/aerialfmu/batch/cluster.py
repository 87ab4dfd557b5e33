"""Dask for the batch runner and the study: the cluster (an embedded LocalCluster or an existing
scheduler), one task per case, results handed back as they complete.

* the embedded ``LocalCluster(n_workers=<cores>, threads_per_worker=1, processes=True)``: its
  worker processes are started with SIGINT ignored, so Ctrl-C reaches only this process (which
  closes the cluster) and not every worker with a KeyboardInterrupt traceback;
* an existing scheduler (``tcp://HOST:PORT``): scheduler and workers unpickle the tasks, so
  they need this package installed (the same environment everywhere); that is checked before
  anything is submitted, with a one-line message when it is missing. A bad address or an
  unreachable scheduler is a ConfigError after the connect timeout.

The FMU files (and warm-start states) travel inside a WorkerPlugin (runner.BatchAssets), which
the scheduler also hands to workers that join or restart later; it is unregistered at the end.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
from collections.abc import Callable, Iterator
from typing import Any

from aerialfmu.errors import ConfigError, CosimError


def cores() -> int:
    """The cores this process may run on (the embedded cluster's default worker count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        return os.cpu_count() or 1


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


def connect(scheduler: str, timeout: float):
    """A Client of the scheduler at `scheduler`, with the cluster checked: ConfigError when the
    address is bad or nothing answers within `timeout` s, CosimError when the cluster cannot run
    this package's tasks (not installed on the scheduler or on workers) or has no worker."""
    from distributed import Client

    quiet = logging.getLogger("distributed")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)  # the failure is reported below, in one line
    try:
        client = Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError, ValueError, TypeError) as e:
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
) -> None:
    """Runs `fn(task)` for every task on the cluster (`scheduler`, or an embedded LocalCluster
    of `n_workers` processes, default cores()), with `plugin` registered (runner.BatchAssets):
    `on_result(fn's value)` as each completes, `on_failure(task, message)` when a task failed
    on the cluster (a lost worker beyond `retries`, ...), `on_lost_worker(address, running
    tasks)` when a worker leaves unexpectedly (its tasks are rescheduled by the scheduler)."""
    from distributed import Client, LocalCluster, as_completed

    local = None
    if scheduler:
        client = connect(scheduler, connect_timeout)
    else:
        with sigint_ignored():  # the worker processes inherit SIG_IGN: Ctrl-C is ours to handle
            local = LocalCluster(
                n_workers=n_workers or cores(),
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address="127.0.0.1:0",
                silence_logs=logging.ERROR,
            )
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
                on_failure(t, f"task failed on the cluster: {type(e).__name__}: {e}")
            f.release()
    finally:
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
