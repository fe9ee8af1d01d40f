"""Moved patterns: the same crossing state again, further along a periodic chain.

Moved patterns.  A segment shift with ``delta = 0`` (the same crossing state two
segments further on) is a *move*, not a translation, and needs neither the convexity
argument nor a probe: the engine from a crossing state reads only that state and the
segments it visits, so where those are alike, shifted, the repetition after an observed
one starts in the same state over the same geometry and makes the same steps (and the
same inner jumps, which stand for the engine's own steps); by induction so does every
later one, as far as the chain's periodicity goes (:func:`_moved_room`).  So a move is
jumped after *one* observed repetition (:func:`_moved_at`), where a translation needs
two and a probe.  Along the periodic staircase of the issue (k=100, slope 1/1000) the
motion settles after two segments into a 17-event pattern of jumps that climbs two
segments with ``delta = 0``: one repetition observed, then one exact step to the top
(130 exact steps before, 68 now; the zigzag k=1000 at 1/10^6 the same).  Without a
shift ``delta = 0`` would be a cycle.
"""

from __future__ import annotations

from typing import Any

from solver.engine.accelerate.history import _History
from solver.engine.accelerate.pattern import _Pattern
from solver.engine.accelerate.periodic import _periodic_room
from solver.geometry import Chain


def _moved_at(chain: Chain, hist: _History, m: int, n: int,
              cache: dict[int, tuple[int, ...]]) -> tuple[_Pattern, int, Any] | None:
    """The events ``m+1..n`` as a pattern moved along the chain with the state itself,
    and how many repetitions of it the chain's periodicity allows.

    The argument: the history's events ``m+1..n`` took the engine from a crossing state
    to the same state ``shift`` segments further on (the same discrete part up to the
    segment, the same free coordinate: ``delta = 0``).  The engine from a crossing state
    reads that state and the geometry of the segments it visits (module docstring,
    :func:`_periodic_room`).  Where the segments the repetitions visit are alike, shifted
    (``R`` repetitions by :func:`_periodic_room`), repetition ``t`` starts in the state
    of repetition ``t - 1`` moved by ``shift`` over alike segments, so it makes the same
    steps (and the same inner jumps: they stand for the engine's own steps) and ends in
    its end state moved by ``shift``: by induction every repetition ``0..R-1`` has the
    events' records.  One observed repetition suffices and no probe is needed: a
    translation by ``delta != 0`` needs two points for the convexity argument, a
    move with ``delta = 0`` needs none (the motion is the same motion).
    """
    discs, xs = hist.discs, hist.xs
    ib = discs[m][0]
    shift = discs[n][0] - ib
    if _moved_room(chain, shift, min(ib, ib + shift), max(ib, ib + shift), cache) < 1:
        return None             # the chain does not repeat there (a cheap test first)
    extents = hist.extents[m + 1:n + 1]
    lo = min(ib, *(e[0] for e in extents))
    hi = max(ib, *(e[1] for e in extents))
    room = _moved_room(chain, shift, lo, hi, cache)
    if room < 1:
        return None
    ops = [op for j in range(m + 1, n + 1) for op in hist.ops[j]]
    pattern = _Pattern(hist.records[m + 1:n + 1], ops, sum(hist.bounces[m + 1:n + 1]),
                       sum(hist.crossings[m + 1:n + 1]), discs[n], xs[n] - xs[m], shift, [],
                       (lo - ib, hi - ib), xs[n])
    return pattern, room, xs[n]


def _moved_room(chain: Chain, shift: int, lo: int, hi: int,
                cache: dict[int, tuple[int, ...]]) -> int:
    """How many repetitions after an observed one on segments ``lo..hi`` visit segments
    alike to those (each moved by ``shift`` from the one before).  Unlike a translation's
    (:func:`_periodic_room`), the repetition before the observed one plays no part:
    repetition ``t`` (``1..R``) must be alike to ``t - 1``, which is
    :func:`_periodic_room` from the segments of repetition 1, plus that one."""
    return _periodic_room(chain, shift, lo + shift, hi + shift, cache) + 1
