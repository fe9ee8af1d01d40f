"""The budget: the exact work a run may spend, and the answer when it is spent.

The budget.  An irrational slope has no crossing bound, so the run stops at a budget and
answers ``undecided`` (never the true answer from the entrance: docs/model.md).  The
budget counts this engine's own exact work, not junction crossings: one unit per live
engine step, per jump, per learnt-map step (a few crossings or a whole pass) and per 64
crossings walked on pairs (:mod:`~solver.engine.accelerate.rescale`).  Each unit is at
least one crossing (a step is one, a jump at least one repetition of a pattern of at least
one, a learnt map ``B >= 4``, a learnt pass at least one, a stretch on pairs at least as
many crossings as units), so ``work <= crossings + 1`` (the
last step may end without crossing) and the engine decides every start that the
step-by-step engine decides at the same budget (there a unit is one crossing), and many
more.  Jumps are not cut at the budget: every decision is the one the step-by-step engine
would reach with an unbounded budget, and ``crossings`` reports the true crossing
count.  The probes that size a jump are exact steps too, ``O(P log T)`` per jump and not
counted as work; a safety net stops the run if all exact steps (probes with them) reach
``4 * budget + 10_000``, so time stays bounded by the budget (on the benchmark's 288 algebraic
decisions all exact steps are at most 2.93 times the work, 0 undecided).  The ``undecided``
answer names what ran out: ``{"steps": budget}``, or ``{"probe_steps": 4 * budget +
10_000}`` for the safety net (never seen in the tests or the benchmarks).
"""

from __future__ import annotations

from solver.engine.accelerate.answers import _flat
from solver.engine.itinerary import ItineraryBuilder
from solver.engine.run import Decision, Outcome, _trace, _Walk

_PROBE_ALLOWANCE, _PROBE_FLOOR = 4, 10_000     # all exact steps (probes too): 4 x budget + 10^4


def _spent(counts: dict[str, int], limit: int) -> bool:
    """Whether the budget of ``limit`` exact steps ran out (module docstring, "The budget").

    ``counts["work"]`` counts live steps, jumps and learnt-map steps, each at least one crossing;
    the probes that size the jumps (in ``counts["steps"]``, with the live and learnt-map
    steps) have an allowance of ``4 * limit + 10_000`` exact steps, so that the time
    stays bounded by the budget whatever the probes cost.
    """
    return counts["work"] >= limit or counts["steps"] >= _probe_allowance(limit)


def _probe_allowance(limit: int) -> int:
    return _PROBE_ALLOWANCE * limit + _PROBE_FLOOR


def _undecided(walk: _Walk, legs: ItineraryBuilder, counts: dict[str, int], limit: int
               ) -> Decision:
    """``undecided``, naming the budget that ran out: the steps, or (the safety net, never
    seen in the tests and benchmarks) the probes' allowance."""
    spent = {"steps": limit} if counts["work"] >= limit else \
        {"probe_steps": _probe_allowance(limit)}
    return Decision(Outcome.UNDECIDED, walk.bounces, None, walk.crossings, _flat(legs),
                    budget=spent, trace=_trace(walk))
