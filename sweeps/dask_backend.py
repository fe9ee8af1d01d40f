"""The same sweep on a Dask distributed cluster: ``dask.distributed.Client(address)``.

The batches are the ones the local backends run (:func:`sweeps.batch.run_batch`),
submitted with ``pure=False`` and read back in task order, so the output is identical.
The cluster's workers must be able to import ``solver`` and ``sweeps`` (pipechain
installed in their environment, with the ``dask`` extra); the client only ships the
plan and two task indices per batch.
"""

from __future__ import annotations

from typing import Any

from solver.errors import InvalidInput
from sweeps.batch import Plan, TaskResult, run_batch

__all__ = ["CONNECT_TIMEOUT", "DaskBackend"]

CONNECT_TIMEOUT = "30s"


class DaskBackend:
    """Batches as Dask futures on the cluster whose scheduler is at ``address``."""

    def __init__(self, address: str) -> None:
        try:
            from dask.distributed import Client
        except ImportError as exc:
            raise InvalidInput("a Dask scheduler needs dask[distributed], an optional "
                               "dependency: pip install 'pipechain[dask]'",
                               field="scheduler") from exc
        try:
            self._client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InvalidInput(f"cannot connect to the Dask scheduler at {address!r}: {exc}",
                               field="scheduler") from exc
        self.window = 2 * max(1, sum(self._client.nthreads().values())) + 1
        self._futures: list[Any] = []

    def submit(self, plan: Plan, lo: int, hi: int, deadline: float | None) -> Any:
        future = self._client.submit(run_batch, plan, lo, hi, deadline, pure=False)
        self._futures.append(future)
        if len(self._futures) > 2 * self.window:
            self._futures = [f for f in self._futures if not f.done()]
        return _Result(future)

    def close(self, *, abort: bool) -> None:
        pending = [f for f in self._futures if not f.done()]
        if pending:
            self._client.cancel(pending)
        self._client.close()


class _Result:
    """A Dask future read like a ``concurrent.futures`` one."""

    def __init__(self, future: Any) -> None:
        self._future = future

    def result(self, timeout: float | None = None) -> list[TaskResult]:
        return self._future.result(timeout=timeout)  # type: ignore[no-any-return]

    def cancel(self) -> bool:
        self._future.cancel()
        return True
