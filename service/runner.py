"""The job runner: takes queued jobs from the store, runs them in the worker pool, records them.

At most ``settings.job_concurrency`` jobs run at once (by default as many as the heavy
pool has workers: decisions have a pool of their own).  Ended jobs expire after
``retention_days``, checked at start and every ``EXPIRY_S``.  How a task's ending becomes
a job's state:

=====================  ==================================================================
worker ending          job
=====================  ==================================================================
ok                     done, with the answer
error                  failed, with the error (e.g. InvalidInput from the solver)
timeout                prove / orbits: done with verdict ``unknown`` and the reason,
                       marked retryable; partition: failed with DeadlineExceeded
crashed                failed with WorkerCrashed -- never a verdict
cancelled (DELETE)     cancelled; the worker is killed
server stopping        queued again, and resumed at the next start
=====================  ==================================================================
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from typing import Any

from service.caps import AnswerCaps
from service.config import Settings
from service.errors import DeadlineExceeded, WorkerCrashed, error_body, error_from_dict
from service.jobs import JobRecord, JobStore
from service.tasks import WorkerTask
from service.workers import Ending, TaskOutcome, WorkerPool
from solver.errors import PipeError
from solver.verdicts import Verdict

__all__ = ["JobRunner", "job_caps", "outcome_error", "unknown_answer"]

log = logging.getLogger("service.runner")

EXPIRY_S = 3600.0
POLL_S = 0.5    # a shared store: how often the owner looks for others' submits and cancels
OWNER_S = 2.0   # a shared store: how often a non-owner tries to take over


def job_caps(settings: Settings) -> AnswerCaps:
    """The caps of a decision run as a job: ``max_job_answer_bytes`` (256 MiB by default),
    an itinerary leg being at least 16 bytes of JSON."""
    return AnswerCaps(max_itinerary=max(1, settings.max_job_answer_bytes // 16),
                      max_answer_bytes=settings.max_job_answer_bytes)


def unknown_answer(reason: str) -> dict[str, Any]:
    """A proof answer ``unknown`` for a query that the server stopped (the reason says why)."""
    return {"verdict": Verdict.UNKNOWN.value, "reason": reason,
            "scope": "unsettled: the server stopped the query", "smtlib": "", "solver": {},
            "steps": 0, "bound": {}}


def outcome_error(kind: str, outcome: TaskOutcome) -> PipeError:
    """The error for a task that did not end ``ok``, with fields as paths into the request.

    The worker parses the spec itself, so its fields start at ``chain`` / ``start``; in a
    request other than a decision the spec sits under ``spec``.
    """
    if outcome.ending is Ending.ERROR:
        exc = error_from_dict(outcome.error or {})
        if kind != "decide" and exc.field.split(".")[0].split("[")[0] in ("chain", "start"):
            exc.at("spec")
        return exc
    if outcome.ending is Ending.TIMEOUT:
        return DeadlineExceeded(outcome.reason)
    return WorkerCrashed(outcome.reason or "the worker died")


class JobRunner:
    """Consumes the job queue; :meth:`submit` and :meth:`cancel` are the routes' entry points."""

    def __init__(self, store: JobStore, pool: WorkerPool, settings: Settings) -> None:
        self.store = store
        self.pool = pool
        self.settings = settings
        self._queue: asyncio.Queue[str] = asyncio.Queue()
        self._running: dict[str, asyncio.Task[TaskOutcome]] = {}
        self._consumers: list[asyncio.Task[None]] = []
        self._known: set[str] = set()  # queued in ``_queue`` and not yet taken

    async def start(self) -> None:
        """Resume the jobs that a previous server left queued or running.

        In a shared store (several server processes) only the process that holds the
        directory's lock runs jobs; the others store them, and take over when it is gone.
        """
        if self.store.owner:
            await self._own()
        else:
            self._consumers.append(asyncio.create_task(self._await_ownership(),
                                                       name="pipechain-jobs-standby"))

    async def _own(self) -> None:
        for job_id in await asyncio.to_thread(self.store.recover, self.settings.job_attempts):
            self._enqueue(job_id)
        self._consumers += [asyncio.create_task(self._consume(), name=f"pipechain-jobs-{n}")
                            for n in range(self.settings.job_concurrency or 1)]
        self._consumers.append(asyncio.create_task(self._expire(), name="pipechain-expiry"))
        if self.store.shared:
            self._consumers.append(asyncio.create_task(self._poll(), name="pipechain-poll"))

    def _enqueue(self, job_id: str) -> None:
        if job_id not in self._known:
            self._known.add(job_id)
            self._queue.put_nowait(job_id)

    async def _await_ownership(self) -> None:
        while not await asyncio.to_thread(self.store.try_own):
            await asyncio.sleep(OWNER_S)
        log.info("this process now runs the jobs of %s", self.store.data_dir)
        await self._own()

    async def _poll(self) -> None:
        """The owner of a shared store: queue what other processes submitted, and stop
        what they cancelled."""
        while True:
            await asyncio.sleep(POLL_S)
            try:
                for job_id in await asyncio.to_thread(self.store.queued):
                    self._enqueue(job_id)
                running = list(self._running)
                statuses = await asyncio.to_thread(self.store.statuses, running)
                for job_id in running:
                    task = self._running.get(job_id)
                    if task is not None and statuses.get(job_id, "cancelled") == "cancelled":
                        task.cancel()
            except Exception:  # pragma: no cover - logged; the next round tries again
                log.exception("could not poll the shared job store")

    async def _expire(self) -> None:
        while True:
            try:
                gone = await asyncio.to_thread(self.store.expire,
                                               self.settings.retention_days * 86400)
                if gone:
                    log.info("%d ended jobs expired (PIPECHAIN_RETENTION_DAYS=%g)", gone,
                             self.settings.retention_days)
            except Exception:  # pragma: no cover - logged; the next round tries again
                log.exception("could not expire old jobs")
            await asyncio.sleep(EXPIRY_S)

    async def stop(self) -> None:
        """Stop consuming; jobs that were running go back to the queue for the next start."""
        running = list(self._running)
        for task in self._consumers:
            task.cancel()
        for task in self._consumers:
            with contextlib.suppress(asyncio.CancelledError):
                await task
        for job_id in running:
            await asyncio.to_thread(self.store.requeue, job_id)

    async def submit(self, task: WorkerTask, *, client: str = "") -> tuple[JobRecord, bool]:
        """Store and queue a job; an existing one is returned (see :meth:`JobStore.submit`),
        within the client's quota and the store's byte cap."""
        record, queued = await asyncio.to_thread(
            self.store.submit, task, client=client, max_client_jobs=self.settings.client_jobs,
            max_bytes=self.settings.store_max_bytes)
        if queued and self.store.owner:
            self._enqueue(record.id)
        return record, queued

    async def cancel(self, job_id: str, token: str | None) -> JobRecord | None:
        """Cancel a job (killing its worker if it runs) with its token."""
        await asyncio.to_thread(self.store.cancel, job_id, token)
        running = self._running.get(job_id)
        if running is not None:
            running.cancel()
        return await asyncio.to_thread(self.store.get, job_id)

    async def _consume(self) -> None:
        while True:
            job_id = await self._queue.get()
            self._known.discard(job_id)
            if not await asyncio.to_thread(self.store.start, job_id):
                continue  # cancelled, or already taken
            record = await asyncio.to_thread(self.store.get, job_id)
            if record is None:  # pragma: no cover - rows are never deleted
                continue
            message = record.task.as_json()
            if record.kind == "decide":  # the whole answer, up to the jobs' own cap
                message["caps"] = job_caps(self.settings).as_json()
            run = asyncio.create_task(self.pool.run(message, wall_s=self.settings.job_wall_s))
            self._running[job_id] = run
            try:
                outcome = await run
            except asyncio.CancelledError:
                current = asyncio.current_task()
                if current is not None and current.cancelling():
                    raise  # the server is stopping: stop() requeues the job
                continue  # DELETE: the store already says cancelled
            finally:
                self._running.pop(job_id, None)
            try:
                await asyncio.to_thread(self._record, record, outcome)
            except Exception:  # pragma: no cover - a broken store is logged, the runner goes on
                log.exception("could not record job %s", job_id)

    def _record(self, record: JobRecord, outcome: TaskOutcome) -> None:
        job_id = record.id
        if outcome.ending is Ending.OK:
            assert outcome.result is not None
            self.store.finish(job_id, outcome.result)
        elif outcome.ending is Ending.TIMEOUT and record.kind in ("prove", "orbits"):
            self.store.finish(job_id, unknown_answer(outcome.reason), retryable=True)
        else:
            self.store.fail(job_id, error_body(outcome_error(record.kind, outcome)))
