"""Where batches run: in this process, or in a pool of local processes (``spawn``).

A backend has ``window`` (how many batches to keep in flight: a few per worker, so no
worker waits while results are read in order), ``submit(plan, lo, hi, deadline)``
returning a future with ``result(timeout=...)``, and ``close(abort=...)``.
:func:`make_backend` picks one; the Dask backend lives in
:mod:`sweeps.dask_backend` and is imported only when asked for.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any, Protocol

from solver.errors import InvalidInput
from sweeps.batch import Plan, TaskResult, run_batch

__all__ = ["Backend", "LocalBackend", "SerialBackend", "make_backend"]


class Handle(Protocol):
    def result(self, timeout: float | None = None) -> list[TaskResult]: ...

    def cancel(self) -> bool: ...


class Backend(Protocol):
    window: int

    def submit(self, plan: Plan, lo: int, hi: int, deadline: float | None) -> Handle: ...

    def close(self, *, abort: bool) -> None: ...


class SerialBackend:
    """Runs each batch at once, in this process (``workers=0``)."""

    window = 1

    def submit(self, plan: Plan, lo: int, hi: int, deadline: float | None) -> Handle:
        future: Future[list[TaskResult]] = Future()
        try:
            future.set_result(run_batch(plan, lo, hi, deadline))
        except Exception as exc:  # delivered by result(), as from a pool
            future.set_exception(exc)
        return future

    def close(self, *, abort: bool) -> None:
        pass


class LocalBackend:
    """A ``ProcessPoolExecutor`` of ``workers`` processes started with ``spawn``."""

    def __init__(self, workers: int) -> None:
        self.window = 2 * workers + 1
        self._pool = ProcessPoolExecutor(max_workers=workers,
                                         mp_context=multiprocessing.get_context("spawn"))

    def submit(self, plan: Plan, lo: int, hi: int, deadline: float | None) -> Handle:
        return self._pool.submit(run_batch, plan, lo, hi, deadline)

    def close(self, *, abort: bool) -> None:
        if not abort:
            self._pool.shutdown(wait=True, cancel_futures=True)
            return
        # A task still running past the deadline (or on Ctrl-C) would keep shutdown()
        # waiting; the pool has no public way to stop its own workers before 3.14.
        processes: dict[Any, Any] = dict(getattr(self._pool, "_processes", None) or {})
        self._pool.shutdown(wait=False, cancel_futures=True)
        for process in processes.values():
            if process.is_alive():
                process.terminate()
        for process in processes.values():
            process.join(timeout=5)


def make_backend(*, workers: int, scheduler: str | None) -> Backend:
    """``scheduler`` set: a Dask cluster; else ``workers`` local processes (0: this one)."""
    if scheduler is not None:
        from sweeps.dask_backend import DaskBackend

        return DaskBackend(scheduler)
    if not isinstance(workers, int) or workers < 0:
        raise InvalidInput(f"must be an integer >= 0 (got {workers!r})", field="workers")
    return SerialBackend() if workers == 0 else LocalBackend(workers)
