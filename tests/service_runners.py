"""Worker-task runners for worker-pool tests: each misbehaves on purpose, in a worker process.

A runner is named ``"tests.service_runners:NAME"`` in :class:`service.config.Settings`
or :class:`service.workers.WorkerPool`; the worker imports it after its memory limit is set.
"""

from __future__ import annotations

import os
import signal
import time
from typing import Any

from solver.errors import InvalidStart


def echo(message: dict[str, Any]) -> dict[str, Any]:
    """Answer with the message and the worker's pid."""
    return {"echo": message, "pid": os.getpid()}


def sleepy(message: dict[str, Any]) -> dict[str, Any]:
    """Sleep ``message["seconds"]`` (default: a long time), then answer."""
    time.sleep(float(message.get("seconds", 3600)))
    return {"slept": True, "pid": os.getpid()}


def invalid(message: dict[str, Any]) -> dict[str, Any]:
    raise InvalidStart("must satisfy 0 < y0 < 1 (got 2)", field="start.y0")


def buggy(message: dict[str, Any]) -> dict[str, Any]:
    raise ZeroDivisionError("a bug")


def segfault(message: dict[str, Any]) -> dict[str, Any]:
    """Die of a signal, as a crashing native library would."""
    os.kill(os.getpid(), signal.SIGSEGV)
    return {}  # pragma: no cover


def hog(message: dict[str, Any]) -> dict[str, Any]:
    """Allocate far more than the worker's address-space limit."""
    blocks = [bytearray(64 << 20) for _ in range(1024)]
    return {"allocated": len(blocks)}  # pragma: no cover


_KEPT: list[bytearray] = []


def keeper(message: dict[str, Any]) -> dict[str, Any]:
    """Allocate ``message["mib"]`` MiB, touch it and keep it (a leak), then answer."""
    block = bytearray(int(message.get("mib", 0)) << 20)
    block[::4096] = b"x" * len(block[::4096])  # resident, not only reserved
    _KEPT.append(block)
    from service.workers import resident_mib

    return {"pid": os.getpid(), "kept_mib": sum(len(b) for b in _KEPT) >> 20,
            "rss_mib": resident_mib()}


def misbehave(message: dict[str, Any]) -> dict[str, Any]:
    """prove: the worker dies; orbits: it hangs; anything else runs as usual."""
    if message.get("kind") == "prove":
        os._exit(3)
    if message.get("kind") == "orbits":
        time.sleep(3600)
    from service.tasks import run_worker_task

    return run_worker_task(message)
