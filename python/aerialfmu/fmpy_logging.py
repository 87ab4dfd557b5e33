"""One immortal FMI logger per process, dispatching by instance name.

FMPy's native logger proxy (fmpy/logging: `static fmi2CallbackLogger s_logger`) formats the
variadic message and forwards it to ONE process-global Python callback: the one passed to the
latest `addLoggerProxy` call. If that callback is garbage-collected while another instance still
logs, the process crashes (seen: SIGSEGV inside fmi2DoStep when the plant logged an error after
an earlier run had freed its loggers); and with one callback per instance, messages go to the
last registered one. So every master here, and the tests' FMPy harness, uses this module: one
callback that is never freed, routing each message to the sink registered for its instance (by
the callbacks' componentEnvironment, else by instance name). Messages of instances that nobody
registered, such as those FMPy's own `simulate_fmu` creates with its default callbacks (which
go through the same proxy), are printed as FMPy's default logger prints them.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable

Sink = Callable[[int, str, str], None]

#: instance name -> sink(status, category, message)
_SINKS: dict[str, Sink] = {}
#: componentEnvironment key -> sink (instances that share a name stay apart)
_SINKS_BY_ENV: dict[int, Sink] = {}
_LOGGER = None
_CALLBACKS: list = []


def _dispatch(env, instance, status, category, message):
    name = instance.decode("utf-8", "replace") if instance else ""
    sink = _SINKS_BY_ENV.get(env) if env else None
    if sink is None:
        sink = _SINKS.get(name)
    if sink is None:
        from fmpy.fmi1 import printLogMessage  # FMPy's default logger, for its own instances

        printLogMessage(env, instance or b"", status, category or b"", message or b"")
        return
    sink(
        status,
        category.decode("utf-8", "replace") if category else "",
        message.decode("utf-8", "replace") if message else "",
    )


def register(instance_name: str, sink: Sink) -> None:
    """Routes the messages of `instance_name` to `sink` (replacing an earlier sink)."""
    _SINKS[instance_name] = sink


def callbacks(keep: bool = True, sink: Sink | None = None):
    """A fresh fmi2CallbackFunctions whose logger is the immortal dispatcher; kept alive when an
    instance will hold its pointer. With `sink`, the callbacks get a componentEnvironment of
    their own and its messages go to `sink`, whatever the instance is named."""
    global _LOGGER
    from fmpy.fmi2 import calloc, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, free
    from fmpy.logging import addLoggerProxy

    if _LOGGER is None:
        _LOGGER = fmi2CallbackLoggerTYPE(_dispatch)
    cb = fmi2CallbackFunctions()
    cb.logger = _LOGGER
    cb.allocateMemory = type(cb.allocateMemory)(calloc)
    cb.freeMemory = type(cb.freeMemory)(free)
    if sink is not None:
        key = len(_SINKS_BY_ENV) + 1
        _SINKS_BY_ENV[key] = sink
        cb.componentEnvironment = key
    addLoggerProxy(ctypes.byref(cb))
    if keep:
        _CALLBACKS.append(cb)  # an FMU may keep the pointer: never free it (one per instance)
    return cb


def reassert() -> None:
    """Points FMPy's global proxy at the dispatcher again (another library may have replaced it)."""
    if _LOGGER is not None:
        callbacks(keep=False)
