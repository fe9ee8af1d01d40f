"""The JSON answer of a decision in a chain with joints.

The members of a square chain's answer (``outcome``, ``bounces``, ``at``, ``at_float``,
``crossings``, ``itinerary``, or for a long itinerary ``itinerary_length``,
``itinerary_runs`` and ``itinerary_rules`` as :func:`solver.engine.blocks.itinerary_members`
writes them), and: ``at_exact`` (true: ``at`` holds exact numbers;
false: ``at`` holds the midpoints of certified balls, whose radii are in ``at_radius``),
and ``precision`` (the bits of ball arithmetic that decided every comparison); with a
trace, ``trace`` lists the bounce points, each printed as ``at`` is (exact text, or a
ball's midpoint).
"""

from __future__ import annotations

from typing import Any

from solver.engine.blocks import itinerary_members
from solver.joints.balls import ball, is_ball
from solver.joints.engine import JointDecision
from solver.numbers.exact import to_text

__all__ = ["joint_decision_json"]


def joint_decision_json(d: JointDecision) -> dict[str, Any]:
    out: dict[str, Any] = {"outcome": d.outcome.value, "bounces": d.bounces}
    if d.at is None:
        out["at"] = out["at_float"] = None
    elif d.at_exact:
        out["at"] = [to_text(d.at[0]), to_text(d.at[1])]
        out["at_float"] = [float(d.at[0]), float(d.at[1])]
    else:
        balls = [ball(c, d.precision) for c in d.at]
        out["at"] = _point_text(d.at, d.precision)
        out["at_radius"] = [b.rad().str(3, radius=False) for b in balls]
        out["at_float"] = [float(b.mid()) for b in balls]
    out["at_exact"] = d.at_exact
    out["crossings"] = d.crossings
    out.update(itinerary_members(d.itinerary))
    out["precision"] = d.precision
    if d.period is not None:
        out["period"] = d.period
    if d.budget is not None:
        out["budget"] = d.budget
    if d.trace is not None:
        out["trace"] = [_point_text(p, d.precision) for p in d.trace]
    return out


def _point_text(p: tuple[Any, Any], prec: int) -> list[str]:
    """A point's exact text, or its balls' midpoints (a radius-0 ball exactly)."""
    if not any(is_ball(c) for c in p):
        return [to_text(p[0]), to_text(p[1])]
    digits = max(17, prec * 30103 // 100000)
    return [_exact_text(b) or b.mid().str(digits, radius=False)
            for b in (ball(c, prec) for c in p)]


def _exact_text(b: Any) -> str | None:
    """The exact text of a ball of radius 0 (a coordinate fixed by a wall or an opening)."""
    if not b.rad().is_zero():
        return None
    from gmpy2 import mpq

    man, exp = b.mid().man_exp()
    value = mpq(int(man)) * (mpq(2) ** int(exp)) if int(exp) >= 0 else \
        mpq(int(man), 2 ** (-int(exp)))
    return to_text(value)
