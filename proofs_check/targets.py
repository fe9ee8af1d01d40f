"""Counterexample-search targets for ``pipechain search --target claim:<id>``.

Each target takes ``(chain, slope, heading)`` and returns a hit (a dict with a
replayable witness height) when that chain and slope break the claim, else None.
They restate the claim's formalization over every height at once (the exact
partition), so a sweep can hunt counterexamples in classes the catalogue did not try.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from solver.engine import Outcome
from solver.numbers.exact import to_text
from solver.partition import partition

__all__ = ["TARGETS"]


def _some_height(chain: Any, slope: Any, heading: str, bad: set[Outcome]
                 ) -> dict[str, Any] | None:
    p = partition(chain, slope, heading)
    for iv in p.intervals:
        if iv.outcome in bad:
            y0 = (iv.lo + iv.hi) / 2
            return {"y0": to_text(y0), "outcome": iv.outcome.value}
    for pt in p.points:
        if pt.decision.outcome in bad:
            return {"y0": to_text(pt.y0), "outcome": pt.decision.outcome.value}
    return None


def _pi4(chain: Any, slope: Any, heading: str) -> dict[str, Any] | None:
    """thm:pi4_chain: at slope 1 every height exits (so any other outcome is a hit)."""
    if slope != 1:
        return None
    return _some_height(chain, slope, heading, {Outcome.RETURNED, Outcome.CORNER})


def _always_exits(chain: Any, slope: Any, heading: str) -> dict[str, Any] | None:
    """Claims that every height exits (irrational slopes, thm:eventual): a non-exit is a hit."""
    return _some_height(chain, slope, heading, {Outcome.RETURNED, Outcome.CORNER})


TARGETS: dict[str, Callable[[Any, Any, str], dict[str, Any] | None]] = {
    "thm:pi4_chain": _pi4,
    "rmk:special_case": _pi4,
    "tab:chain_summary#row1": _pi4,
    "thm:eventual": _always_exits,
    "cor:irrational_chain": _always_exits,
    "thm:irrational_chain": _always_exits,
    "tab:chain_summary#row4": _always_exits,
}
