"""The unit of work every backend runs: a batch of consecutive task indices.

:func:`run_batch` is a plain module-level function of picklable arguments, so a local
process pool and a Dask worker run exactly the same code.  It rebuilds each task from
``(space, index)``, decides the target, and turns a hit into its JSON record, replayed
first: the record's spec is parsed back from its exact text and decided by the engine,
and a witness that does not give the outcome it was found with raises
:class:`~solver.errors.ReplayMismatch` (a bug, never a result).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from typing import Any

from solver.answer import point_json
from solver.decide import decide
from solver.engine import DEFAULT_BUDGET
from solver.errors import ReplayMismatch
from solver.numbers.exact import to_text
from sweeps.slopes import slope_value
from sweeps.space import SearchSpace, Task
from sweeps.targets import Finding, Status, Target, evaluate

__all__ = ["Plan", "TaskResult", "hit_record", "run_batch"]


@dataclass(frozen=True)
class Plan:
    """Everything a worker needs besides the indices: the space, the target, the budget."""

    space: SearchSpace
    target: Target
    budget: int = DEFAULT_BUDGET

    def header(self) -> dict[str, Any]:
        """What a resumed sweep must share with the one it continues."""
        return {"space": self.space.as_json(), "target": self.target.text,
                "budget": self.budget}


@dataclass(frozen=True)
class TaskResult:
    """The verdict on task ``index``; ``record`` is the JSON line of a hit."""

    index: int
    status: Status
    record: dict[str, Any] | None = None
    reason: str | None = None


def run_batch(plan: Plan, lo: int, hi: int, deadline: float | None = None
              ) -> list[TaskResult]:
    """Decide tasks ``lo .. hi - 1`` in order; stop early, before a task, once ``deadline``
    (a ``time.time()`` value) has passed, so a short list means "time is up"."""
    out = []
    for index in range(lo, hi):
        if deadline is not None and time.time() >= deadline:
            break
        out.append(run_task(plan, plan.space.task(index)))
    return out


def run_task(plan: Plan, task: Task) -> TaskResult:
    """The verdict on one task; a chain that touches itself is ``INVALID``, never run."""
    if task.chain is None:
        return TaskResult(task.index, Status.INVALID, reason=task.rejected)
    finding = evaluate(plan.target, task.chain, slope_value(task.slope), task.heading,
                       budget=plan.budget)
    if finding.status is not Status.HIT:
        return TaskResult(task.index, finding.status, reason=finding.reason)
    return TaskResult(task.index, Status.HIT, hit_record(plan, task, finding))


def hit_record(plan: Plan, task: Task, finding: Finding) -> dict[str, Any]:
    """``{"task", "seed", "mode", "target", "spec", "found"}``, with the witness replayed."""
    y0 = None if finding.y0 is None else to_text(finding.y0)
    spec = task.spec(y0)
    found: dict[str, Any] = {}
    if y0 is not None:
        d = decide(spec, budget=plan.budget)
        if finding.outcome is not None and d.outcome is not finding.outcome:
            raise ReplayMismatch(
                f"task {task.index}: the witness y0 = {y0} was found as "
                f"{finding.outcome.value} but replays as {d.outcome.value}: {json.dumps(spec)}")
        found = {"outcome": d.outcome.value, "bounces": d.bounces,
                 "at": None if d.at is None else point_json(d.at), "crossings": d.crossings}
    found.update(json.loads(json.dumps(finding.found, default=str)))
    return {"task": task.index, "seed": plan.space.seed, "mode": plan.space.mode,
            "target": plan.target.text, "spec": spec, "found": found}
