"""``decide``: one spec in, one exact :class:`~solver.engine.Decision` out."""

from __future__ import annotations

from solver.engine import DEFAULT_BUDGET, MAX_BUDGET, Decision, run
from solver.errors import InvalidInput
from solver.spec import Spec, parse_spec

__all__ = ["decide"]


def decide(spec: object, *, budget: int = DEFAULT_BUDGET, trace: int | None = None) -> Decision:
    """Decide a canonical spec (a JSON object or a parsed :class:`Spec`).

    ``budget`` (junction crossings) applies to irrational slopes only, at most
    ``MAX_BUDGET``.  ``trace`` records up to that many bounce points.
    """
    if not isinstance(budget, int) or not 1 <= budget <= MAX_BUDGET:
        raise InvalidInput(f"must be an integer in [1, {MAX_BUDGET}]", field="budget")
    if trace is not None and (not isinstance(trace, int) or not 0 <= trace <= 100_000):
        raise InvalidInput("must be an integer in [0, 100000]", field="trace")
    parsed = spec if isinstance(spec, Spec) else parse_spec(spec)
    assert parsed.start is not None
    return run(parsed.chain, parsed.start, budget=budget, trace_cap=trace)
