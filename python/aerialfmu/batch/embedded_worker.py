"""Preloaded into the worker processes of the embedded LocalCluster (cluster.WORKER_CONFIG,
Dask's ``distributed.worker.preload``), never into the workers of an existing scheduler.

When the embedded cluster closes (at the end, or on Ctrl-C), its scheduler, which lives in the
client's process, can stop before a worker that is still finishing a case has heard of it. That
worker's next heartbeat then fails with an OSError, which Dask logs at ERROR level with a
traceback ("Failed to communicate with scheduler during heartbeat."): seen in 1 of 5 Ctrl-C
runs of a 200-case sweep with 2 workers. Here the scheduler's end is always the client's own
doing and the client reports any failure itself, so that one message is dropped. Every other
worker message stays.
"""

from __future__ import annotations

import logging

HEARTBEAT_LOST = "Failed to communicate with scheduler during heartbeat"


class _DropLostHeartbeat(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return not record.getMessage().startswith(HEARTBEAT_LOST)


def dask_setup(worker) -> None:  # Dask's preload hook
    logging.getLogger("distributed.worker").addFilter(_DropLostHeartbeat())
