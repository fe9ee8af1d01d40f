"""What a running server holds: settings, the job store, the worker pool and the job runner.

:meth:`Service.answer` is the path of every synchronous pool-backed call: the store first
(a repeated query is served from it), then a worker within the synchronous wall clock
(``DeadlineExceeded``, a 504, past it), then the store again.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass
from typing import Any

from service.config import Settings
from service.errors import DeadlineExceeded
from service.jobs import JobStore
from service.runner import JobRunner, outcome_error
from service.tasks import WorkerTask
from service.workers import Ending, WorkerPool

__all__ = ["Service"]


@dataclass
class Service:
    settings: Settings
    store: JobStore
    pool: WorkerPool
    runner: JobRunner

    @classmethod
    async def start(cls, settings: Settings) -> Service:
        store = JobStore(settings.data_dir)
        await asyncio.to_thread(store.open)
        pool = WorkerPool(size=settings.workers, max_tasks=settings.worker_tasks,
                          memory_mb=settings.worker_memory_mb, runner=settings.task_runner)
        await pool.start()
        runner = JobRunner(store, pool, settings)
        await runner.start()
        return cls(settings, store, pool, runner)

    async def stop(self) -> None:
        await self.runner.stop()
        await self.pool.close()
        await asyncio.to_thread(self.store.close)

    async def compute(self, task: WorkerTask) -> dict[str, Any]:
        """Run a task in a worker now; raise the mapped error if it does not end ``ok``."""
        outcome = await self.pool.run(task.as_json(), wall_s=self.settings.sync_wall_s)
        if outcome.ending is Ending.OK:
            assert outcome.result is not None
            return outcome.result
        if outcome.ending is Ending.TIMEOUT:
            raise DeadlineExceeded(f"{outcome.reason}; POST the query to /v1/jobs for a "
                                   "longer limit")
        raise outcome_error(task.kind, outcome)

    async def answer(self, task: WorkerTask) -> tuple[dict[str, Any], bool]:
        """The answer to a task, and whether it came from the store."""
        record = await asyncio.to_thread(self.store.cached, task.key())
        if record is not None and record.result is not None:
            result = dict(record.result)
            if record.smtlib is not None or task.kind in ("prove", "orbits"):
                result["smtlib"] = record.smtlib or ""
            return result, True
        result = await self.compute(task)
        await asyncio.to_thread(self.store.put_answer, task, result)
        return result, False
