"""Run a sweep: batches out to a backend, verdicts back in task order, hits to the store.

The loop keeps a few batches in flight per worker and reads them back strictly in task
order, so what is written depends on the space, the target and the budget alone, never
on the backend, the number of workers or the batch size:

* the first ``hits`` hits in task order, and the sweep stops right after the last;
* after ``seconds`` of wall-clock time, the hits of the tasks finished by then, in
  order (workers check the deadline between tasks; a task still running a short grace
  after it is abandoned, and the next run resumes before it);
* after task ``tasks - 1`` or at the end of an enumeration.

``hits`` counts the hits in the output, earlier runs' included; ``seconds`` is this run's.
"""

from __future__ import annotations

import os
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any

from solver.engine import DEFAULT_BUDGET, MAX_BUDGET
from solver.errors import InvalidInput
from sweeps.backends import Backend, Handle, make_backend
from sweeps.batch import Plan, TaskResult
from sweeps.space import SearchSpace
from sweeps.store import Store
from sweeps.targets import Status, Target

__all__ = ["DEFAULT_BATCH", "StopReason", "SweepReport", "sweep"]

DEFAULT_BATCH = 8
GRACE_SECONDS = 1.0  # how long past the deadline a running batch is still waited for
SAVE_EVERY = 1.0  # seconds between progress records


class StopReason(str, Enum):
    HITS = "hits"
    SECONDS = "seconds"
    TASKS = "tasks"
    EXHAUSTED = "exhausted"  # the enumeration has no more tasks


@dataclass(frozen=True)
class SweepReport:
    """How a sweep ended. ``counts`` are this run's tasks by :class:`Status`."""

    stop: StopReason
    next_task: int
    hits: int
    new_hits: tuple[dict[str, Any], ...]
    counts: dict[str, int]
    seconds: float

    def as_json(self) -> dict[str, Any]:
        return {"stop": self.stop.value, "next_task": self.next_task, "hits": self.hits,
                "new_hits": len(self.new_hits), "counts": dict(sorted(self.counts.items())),
                "seconds": round(self.seconds, 3)}


def sweep(space: SearchSpace, target: Target, *, out: Path | None = None, resume: bool = False,
          hits: int | None = None, seconds: float | None = None, tasks: int | None = None,
          workers: int | None = None, scheduler: str | None = None,
          budget: int = DEFAULT_BUDGET, batch: int = DEFAULT_BATCH,
          on_progress: Callable[[int, int], None] | None = None,
          on_hit: Callable[[dict[str, Any]], None] | None = None) -> SweepReport:
    """Sweep ``space`` for ``target`` (module docstring) and report how it ended.

    ``workers`` local processes (``None``: one per core, ``0``: this process), or the Dask
    cluster at ``scheduler``.  Local workers are started with ``spawn``, so a script that
    calls this needs the ``if __name__ == "__main__":`` guard.
    ``on_progress(next_task, hits)`` is called once before any work and after each
    batch, and ``on_hit(record)`` after each hit written.  The progress record's
    ``stop`` is ``"interrupted"`` when an exception (or Ctrl-C) ended the sweep.
    """
    _check(space, hits=hits, seconds=seconds, tasks=tasks, budget=budget, batch=batch)
    plan = Plan(space, target, budget)
    store = Store.open(out, plan.header(), resume=resume)
    end = space.size
    if tasks is not None:
        end = tasks if end is None else min(end, tasks)
    last_stop = StopReason.EXHAUSTED if end == space.size else StopReason.TASKS
    started = time.monotonic()
    deadline = None if seconds is None else time.time() + seconds
    run = _Run(store, dict(store.counts), store.start)
    if on_progress is not None:
        on_progress(run.next_task, store.hits)
    try:
        if hits is not None and store.hits >= hits:
            run.stop = StopReason.HITS
        elif end is not None and run.next_task >= end:
            run.stop = last_stop
        else:
            n = (os.cpu_count() or 1) if workers is None else workers
            _drive(run, make_backend(workers=n, scheduler=scheduler), plan, end, batch,
                   deadline, hits, on_progress, on_hit)
            if run.stop is None:
                run.stop = last_stop
    finally:
        elapsed = time.monotonic() - started
        store.save(run.next_task, run.all_counts,
                   stop=run.stop.value if run.stop else "interrupted", seconds=elapsed)
        store.close()
    assert run.stop is not None
    return SweepReport(run.stop, run.next_task, store.hits, tuple(run.new_hits), run.counts,
                       elapsed)


@dataclass
class _Run:
    store: Store
    all_counts: dict[str, int]
    next_task: int
    stop: StopReason | None = None

    def __post_init__(self) -> None:
        self.counts: dict[str, int] = {}
        self.new_hits: list[dict[str, Any]] = []
        self.saved = time.monotonic()

    def take(self, r: TaskResult) -> None:
        for counts in (self.counts, self.all_counts):
            counts[r.status.value] = counts.get(r.status.value, 0) + 1
        self.next_task = r.index + 1
        if r.status is Status.HIT:
            assert r.record is not None
            self.store.write(r.record)
            self.new_hits.append(r.record)


def _drive(run: _Run, backend: Backend, plan: Plan, end: int | None, batch: int,
           deadline: float | None, hits: int | None,
           on_progress: Callable[[int, int], None] | None,
           on_hit: Callable[[dict[str, Any]], None] | None) -> None:
    abort = True
    try:
        for (lo, hi), results in _ordered(backend, plan, run.next_task, end, batch, deadline):
            for r in results:
                run.take(r)
                if r.status is Status.HIT and on_hit is not None:
                    assert r.record is not None
                    on_hit(r.record)
                if hits is not None and run.store.hits >= hits:
                    run.stop = StopReason.HITS
                    break
            if on_progress is not None:
                on_progress(run.next_task, run.store.hits)
            if run.stop is not None:
                break
            if len(results) < hi - lo or (deadline is not None and time.time() >= deadline):
                run.stop = StopReason.SECONDS
                break
            if time.monotonic() - run.saved >= SAVE_EVERY:
                run.store.save(run.next_task, run.all_counts, stop=None, seconds=0.0)
                run.saved = time.monotonic()
        abort = run.stop is StopReason.SECONDS
    except TimeoutError:
        run.stop = StopReason.SECONDS
    finally:
        backend.close(abort=abort)


def _ordered(backend: Backend, plan: Plan, start: int, end: int | None, batch: int,
             deadline: float | None) -> Iterator[tuple[tuple[int, int], list[TaskResult]]]:
    """Results of consecutive batches from ``start``, in order, a few in flight per worker.

    Raises ``TimeoutError`` when a batch is not back ``GRACE_SECONDS`` after the deadline.
    """
    window = backend.window
    pending: deque[tuple[tuple[int, int], Handle]] = deque()
    submit = start
    while True:
        while len(pending) < window and (end is None or submit < end):
            hi = submit + batch if end is None else min(submit + batch, end)
            pending.append(((submit, hi), backend.submit(plan, submit, hi, deadline)))
            submit = hi
        if not pending:
            return
        span, handle = pending.popleft()
        timeout = None if deadline is None else max(0.0, deadline - time.time()) + GRACE_SECONDS
        yield span, handle.result(timeout=timeout)


def _check(space: SearchSpace, *, hits: int | None, seconds: float | None, tasks: int | None,
           budget: int, batch: int) -> None:
    if hits is not None and (not isinstance(hits, int) or hits < 1):
        raise InvalidInput(f"must be an integer >= 1 (got {hits!r})", field="hits")
    if seconds is not None and not seconds > 0:
        raise InvalidInput(f"must be > 0 (got {seconds!r})", field="seconds")
    if tasks is not None and (not isinstance(tasks, int) or tasks < 0):
        raise InvalidInput(f"must be an integer >= 0 (got {tasks!r})", field="tasks")
    if not isinstance(budget, int) or not 1 <= budget <= MAX_BUDGET:
        raise InvalidInput(f"must be an integer in [1, {MAX_BUDGET}]", field="budget")
    if not isinstance(batch, int) or batch < 1:
        raise InvalidInput(f"must be an integer >= 1 (got {batch!r})", field="batch")
    if space.mode == "random" and hits is None and seconds is None and tasks is None:
        raise InvalidInput("a random sweep has no end of its own; give hits, seconds or tasks",
                           field="hits")
