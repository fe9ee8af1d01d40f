"""pipechain's HTTP service: FastAPI over the solver, isolated, with persistent jobs.

The names below load on first use, so that a worker process, which imports this
package to reach :mod:`service.workers`, does not import FastAPI.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "JobStore",
    "Settings",
    "WorkerPool",
    "app",
    "create_app",
    "load_settings",
]

_HOME = {
    "JobStore": "service.jobs",
    "Settings": "service.config",
    "WorkerPool": "service.workers",
    "app": "service.app",
    "create_app": "service.app",
    "load_settings": "service.config",
}


def __getattr__(name: str) -> Any:
    if name in _HOME:
        return getattr(importlib.import_module(_HOME[name]), name)
    raise AttributeError(f"module 'service' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
