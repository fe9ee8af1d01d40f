"""``decide``: one spec in, one exact :class:`~solver.engine.Decision` out."""

from __future__ import annotations

from solver.budgets import DEFAULT_LIMITS, Bounds
from solver.engine import Decision, run
from solver.query import DecideQuery, parse_query
from solver.spec import Spec

__all__ = ["decide"]


def decide(spec: object, *, budget: int = DEFAULT_LIMITS.crossings, trace: int | None = None
           ) -> Decision:
    """Decide a canonical spec (a JSON object or a parsed :class:`Spec`).

    ``budget`` (junction crossings) applies to irrational slopes only, at most
    ``MAX_LIMITS.crossings``.  ``trace`` records up to that many bounce points.
    Validation is :func:`solver.query.parse_query`'s (kind ``decide``).
    """
    options = {"budget": budget, "trace": trace}
    if isinstance(spec, Spec):
        bounds = Bounds()
        query = DecideQuery(spec, bounds.crossings(budget), bounds.trace(trace))
    else:
        parsed = parse_query(spec, kind="decide", options=options)
        assert isinstance(parsed, DecideQuery)
        query = parsed
    assert query.spec.start is not None
    if query.spec.joints is not None:
        # circular joints (docs/joints.md): their own engine, certified ball arithmetic
        from solver.joints import run_joints

        return run_joints(query.spec.joints, query.spec.start,  # type: ignore[return-value,arg-type]
                          budget=query.crossings, trace_cap=query.trace)
    return run(query.spec.chain, query.spec.start, budget=query.crossings, trace_cap=query.trace)
