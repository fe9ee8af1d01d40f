"""What a running server holds: settings, the job store, the worker pools and the job runner.

Two pools, so that heavy work never delays a decision: ``pool`` runs Z3 queries,
partitions, pictures, claims and jobs; ``decide_pool`` runs only the decisions that left
the server process (an irrational slope, or a rational one that overran the event loop's
clock, ``loop_call_s``, or the lane's, ``inline_decide_s``).  ``inline`` is the
in-process lane itself (:mod:`service.inline`).

:meth:`Service.answer` is the path of every synchronous pool-backed call: the store first
(a repeated query is served from it), then a worker within the synchronous wall clock
(``DeadlineExceeded``, a 504, past it), then the store again.
"""

from __future__ import annotations

import asyncio
import functools
from dataclasses import dataclass
from typing import Any

from service.caps import WHOLE, AnswerCaps
from service.config import Settings
from service.errors import DeadlineExceeded
from service.inline import InlineLane
from service.jobs import JobStore
from service.runner import JobRunner, outcome_error
from service.tasks import WorkerTask
from service.workers import Ending, WorkerPool

__all__ = ["DECIDE_NICE", "DECIDE_PRELOAD", "HEAVY_NICE", "HEAVY_PRELOAD", "Service"]

HEAVY_NICE = 10
"""The CPU priority step of the heavy pool's workers: Z3 and partitions yield the cores to
the server's event loop and to the decision workers."""
HEAVY_PRELOAD = ("z3", "solver.smt", "solver.smt.queries", "solver.partition")
"""What a heavy worker imports before it is ready: a task is cancelled in its worker, never
inside an import (:mod:`service.workers`), and the first task does not pay for them."""
DECIDE_NICE = 5
"""The decision workers' step: below the server's event loop, above Z3."""
DECIDE_PRELOAD = ("sympy", "sympy.polys.numberfields.minpoly", "flint",
                  "solver.numbers.certified")
"""What a decision worker imports before it is ready: the parse of an algebraic slope
(:func:`service.decisions.parse_bounded` sends it there) needs sympy and FLINT, seconds of
imports that its clock must not pay."""


@dataclass
class Service:
    settings: Settings
    store: JobStore
    pool: WorkerPool
    runner: JobRunner
    decide_pool: WorkerPool
    inline: InlineLane

    @functools.cached_property
    def caps(self) -> AnswerCaps:
        """The caps of a decision's JSON, from the settings (fixed for the service's life)."""
        return AnswerCaps(max_itinerary=self.settings.max_itinerary,
                          max_answer_bytes=self.settings.max_answer_bytes)

    @classmethod
    async def start(cls, settings: Settings) -> Service:
        store = JobStore(settings.data_dir, shared=settings.processes > 1)
        await asyncio.to_thread(store.open)
        pool = WorkerPool(size=settings.workers, max_tasks=settings.worker_tasks,
                          memory_mb=settings.worker_memory_mb, runner=settings.task_runner,
                          nice=HEAVY_NICE, preload=HEAVY_PRELOAD,
                          recycle_mb=settings.worker_recycle_mb)
        await pool.start()
        decide_pool = WorkerPool(size=settings.decide_workers, max_tasks=settings.worker_tasks,
                                 memory_mb=settings.worker_memory_mb, runner=settings.task_runner,
                                 nice=DECIDE_NICE, preload=DECIDE_PRELOAD,
                                 recycle_mb=settings.worker_recycle_mb)
        await decide_pool.start()
        runner = JobRunner(store, pool, settings)
        await runner.start()
        _warm(settings)
        return cls(settings, store, pool, runner, decide_pool,
                   InlineLane(threads=settings.inline_threads))

    async def stop(self) -> None:
        await self.runner.stop()
        await self.pool.close()
        await self.decide_pool.close()
        self.inline.close()
        await asyncio.to_thread(self.store.close)

    async def compute(self, task: WorkerTask, *, wall_s: float | None = None) -> dict[str, Any]:
        """Run a task in a worker now; raise the mapped error if it does not end ``ok``.

        A decision runs in ``decide_pool`` within ``wall_s`` (default ``decide_wall_s``),
        capped in the worker; anything else in ``pool`` within ``sync_wall_s``.
        """
        message = task.as_json()
        if task.kind == "decide":
            message["caps"] = self.caps.as_json()
            message["whole"] = WHOLE
            wall = self.settings.decide_wall_s if wall_s is None else wall_s
            outcome = await self.decide_pool.run(message, wall_s=wall)
        else:
            outcome = await self.pool.run(message, wall_s=self.settings.sync_wall_s)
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
        await asyncio.to_thread(self.store.put_answer, task, result,
                                max_bytes=self.settings.store_max_bytes)
        return result, False


_WARM = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
         "start": {"y0": "1/3", "slope": "3/2"}}
_WARM_ALGEBRAIC = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                   "start": {"y0": "1/3", "slope": "2**(1/3)"}}


def _warm(settings: Settings) -> None:
    """Parse and decide small specs once, with no clock, at start: the modules of the
    quick path, and sympy and FLINT for an algebraic slope that is not quadratic, are
    imported before a request's clock runs.  A first request would otherwise pay for the
    imports and overrun; and an import cut by a clock can leave a package half-loaded
    for the life of the process."""
    from solver.answer import answer_json
    from solver.query import parse_query

    for spec in (_WARM, _WARM_ALGEBRAIC):
        answer_json(parse_query(spec, kind="decide", bounds=settings.bounds))
