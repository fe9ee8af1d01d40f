"""Bounded answers: the caps on a decision's itinerary and trace, and on a batch's bytes.

A decision's JSON grows with the run: one itinerary leg per junction crossing and one
point per traced bounce, and the exact coordinates grow with the lengths (a pipe of
length ``1e59`` gives 60-digit points).  Over HTTP a decision keeps at most
``max_itinerary`` legs and as many trace points as fit in ``max_answer_bytes``; what was
cut is stated in the answer itself, naming the cap::

    "truncated": {"itinerary": {"kept": 10000, "total": 2041377,
                                "limit": "PIPECHAIN_MAX_ITINERARY"}}

A long itinerary comes in run or rule form (``itinerary_runs`` and ``itinerary_rules``,
docs/model.md), whose size follows the repetitions, not the crossings; should even that
not fit in ``max_answer_bytes``, both are null and the cut says so (``"kept": 0``, the
``total`` being ``itinerary_length``, the limit ``PIPECHAIN_MAX_ANSWER_BYTES``).
The outcome, ``bounces``, ``at`` and ``crossings`` are never cut: they are the decision.
A batch answer stops at ``max_batch_bytes``: the specs after it get an error in their
place that names the cap (:func:`batch_overflow`).

:func:`run_capped_task` is the worker processes' task runner: it caps a decision in the
worker, so that the pipe never carries the uncut answer.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from service.tasks import run_worker_task

__all__ = ["AnswerCaps", "batch_overflow", "cap_decision", "json_size", "run_capped_task"]


@dataclass(frozen=True)
class AnswerCaps:
    """The caps of one decision's JSON (see the module docstring)."""

    max_itinerary: int = 10_000
    max_answer_bytes: int = 1 << 20

    def as_json(self) -> dict[str, int]:
        return {"max_itinerary": self.max_itinerary, "max_answer_bytes": self.max_answer_bytes}


def json_size(value: Any) -> int:
    """Bytes of ``value`` as compact JSON."""
    return len(json.dumps(value, separators=(",", ":")))


WHOLE = "POST /v1/jobs with kind decide: the whole answer, fetched by range or page"
"""Where a synchronous decision that was cut says the whole answer is to be had."""


def cap_decision(answer: dict[str, Any], caps: AnswerCaps, *,
                 trace_asked: int | None = None, trace_cap: int | None = None,
                 whole: str | None = None) -> dict[str, Any]:
    """``answer`` with its itinerary and trace cut to ``caps``, the cuts named in it.

    ``trace_asked`` and ``trace_cap``: the request asked for more trace points than the
    server's ``trace_cap`` (``PIPECHAIN_HTTP_MAX_TRACE``), and got that many at most.
    ``whole``: where the uncut answer is to be had, written into each cut.

    >>> a = {"outcome": "exit", "itinerary": [[1, "forward"]] * 5}
    >>> cap_decision(a, AnswerCaps(max_itinerary=2))["truncated"]["itinerary"]
    {'kept': 2, 'total': 5, 'limit': 'PIPECHAIN_MAX_ITINERARY'}
    """
    if "error" in answer or "outcome" not in answer:
        return answer
    out = dict(answer)
    cut: dict[str, Any] = dict(out.get("truncated") or {})
    legs = out.get("itinerary")
    if isinstance(legs, list) and len(legs) > caps.max_itinerary:
        out["itinerary"] = legs[:caps.max_itinerary]
        cut["itinerary"] = {"kept": caps.max_itinerary, "total": len(legs),
                            "limit": "PIPECHAIN_MAX_ITINERARY"}
    if out.get("itinerary_runs") is not None and json_size(
            {k: v for k, v in out.items() if k != "trace"}) > caps.max_answer_bytes:
        out["itinerary_runs"] = None
        out.pop("itinerary_rules", None)
        cut["itinerary"] = {"kept": 0, "total": out.get("itinerary_length"),
                            "limit": "PIPECHAIN_MAX_ANSWER_BYTES"}
    trace = out.get("trace")
    if isinstance(trace, list):
        rest = json_size({k: v for k, v in out.items() if k != "trace"}) + 64
        room = caps.max_answer_bytes - rest
        kept = 0
        for point in trace:
            room -= json_size(point) + 1
            if room < 0:
                break
            kept += 1
        if kept < len(trace):
            out["trace"] = trace[:kept]
            cut["trace"] = {"kept": kept, "total": len(trace),
                            "limit": "PIPECHAIN_MAX_ANSWER_BYTES"}
        elif trace_asked is not None and trace_cap is not None and trace_asked > trace_cap \
                and len(trace) >= trace_cap:
            cut["trace"] = {"kept": len(trace), "asked": trace_asked,
                            "limit": "PIPECHAIN_HTTP_MAX_TRACE"}
    if cut:
        if whole is not None:
            for entry in cut.values():
                entry["whole"] = whole
        out["truncated"] = cut
    return out


def batch_overflow(index: int, limit: int) -> dict[str, Any]:
    """The error in place of a batch's spec once the batch answer reached ``limit`` bytes."""
    return {"error": {"type": "LimitReached", "field": f"[{index}]",
                      "message": f"the batch answer reached its cap of {limit} bytes "
                                 "(PIPECHAIN_MAX_BATCH_BYTES); decide this spec on its own"}}


def run_capped_task(message: dict[str, Any]) -> dict[str, Any]:
    """A worker's task runner: :func:`service.tasks.run_worker_task`, a decision capped.

    A worker imports this module before it says it is ready, and with it the solver
    (:mod:`service.tasks`): the first task does not pay for the imports.
    """
    result = run_worker_task(message)
    caps = message.get("caps")
    if message.get("kind") == "decide" and isinstance(caps, dict):
        result = cap_decision(result, AnswerCaps(**caps), whole=message.get("whole"))
    return result
