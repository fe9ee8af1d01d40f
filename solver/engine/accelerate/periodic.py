"""Where the chain repeats itself: the segments' geometry, compared along a shift.
"""

from __future__ import annotations

import bisect
from typing import Any

from solver.geometry import Chain

_BREAKS_KEY = "accelerate.breaks"  # in Chain.field_tables: where the chain stops repeating
_PERIOD_KEY = "accelerate.period"  # in Chain.field_tables: the chain's period, or 0
_PERIOD_MAX = 16                   # the longest period looked for


def _geometry(chain: Chain, j: int) -> object:
    """What the engine reads of segment ``j`` (out of range: a value equal to no other)."""
    k = chain.k
    if not 0 <= j < k:
        return ("outside", j)
    turn = chain.turns[j] if j < k - 1 else ("exit", chain.exit)
    return (chain.lengths[j], turn, j == 0, chain.local_vertices[j])


def _shape(chain: Chain, j: int) -> object:
    """Segment ``j``'s length and turn: what makes a known pattern worth a try there (a
    key only; :func:`_known_jump`'s replays decide)."""
    k = chain.k
    if not 0 <= j < k:
        return ("outside", j)
    return (chain.lengths[j], chain.turns[j] if j < k - 1 else ("exit", chain.exit))


def _window_ids(chain: Chain, span: int) -> Any:
    """Segment ``i`` -> a value equal for equal geometry windows ``i - span - 1 ..
    i + span + 1`` (:func:`_geometry`: a segment outside the chain is unlike any other)."""
    ids: dict[object, int] = {}
    seen: dict[int, int] = {}
    windows: dict[tuple[int, ...], int] = {}

    def segment(j: int) -> int:
        got = seen.get(j)
        if got is None:
            got = seen[j] = ids.setdefault(_geometry(chain, j), len(ids))
        return got

    def window(i: int) -> int:
        w = tuple(segment(j) for j in range(i - span - 1, i + span + 2))
        return windows.setdefault(w, len(windows))
    return window


def _breaks(chain: Chain, shift: int) -> tuple[int, ...]:
    """The ``j`` in ``-3 .. k + 2`` where segment ``j`` differs from segment ``j - shift``."""
    return tuple(j for j in range(-3, chain.k + 3)
                 if _geometry(chain, j) != _geometry(chain, j - shift))


def _period(chain: Chain) -> int:
    """The smallest shift ``s <= min(16, (k - 2) // 3)`` along which at most a quarter of
    the chain's middle segments (up to 64 inner ones ``j``, ``s < j < k - 1``) differ from
    segment ``j - s`` (:func:`_geometry`), or 0.  It only chooses the portals that the
    learnt maps of passes (:mod:`solver.engine.memo`) run between: their windows decide
    where a map is reused, so a poor choice costs time, never an answer (and a sample of
    the chain suffices: O(1) per shift, where :func:`_breaks` is O(k))."""
    tables: Any = chain.field_tables
    got = tables.get(_PERIOD_KEY)
    if got is None:
        k = chain.k
        got = 0
        for s in range(1, min(_PERIOD_MAX, (k - 2) // 3) + 1):
            lo = max(s + 1, k // 2 - 32)
            middle = range(lo, min(k - 1, lo + 64))
            if 4 * sum(_geometry(chain, j) != _geometry(chain, j - s) for j in middle) \
                    <= len(middle):
                got = s
                break
        tables[_PERIOD_KEY] = got
    return got  # type: ignore[no-any-return]


def _periodic_room(chain: Chain, shift: int, lo: int, hi: int,
                   cache: dict[int, tuple[int, ...]]) -> int:
    """How many repetitions ``R`` keep the segments ``lo..hi`` (moved by ``shift`` each) alike.

    The repetitions before (``lo..hi`` and ``lo - shift..hi - shift``) must be alike too:
    no break may lie in ``[lo, hi + R * shift]`` (or ``[lo + R * shift, hi]`` backward).
    ``lo..hi`` needs no margin: a step reads the geometry of the segments it starts and
    ends in only (a corridor and its junction square, ``_back``'s landing segment,
    ``_forward`` the segment it leaves), and :func:`_geometry` holds what makes the
    first and the last segment special.
    """
    breaks = cache.get(shift)
    if breaks is None:
        # O(k) once per chain and shift: kept with the chain's other engine tables
        tables: Any = chain.field_tables.setdefault(_BREAKS_KEY, {})
        breaks = tables.get(shift)
        if breaks is None:
            breaks = tables[shift] = _breaks(chain, shift)
        cache[shift] = breaks
    if shift > 0:
        at = bisect.bisect_left(breaks, lo)
        first = breaks[at] if at < len(breaks) else chain.k + 3
        return (first - 1 - hi) // shift
    at = bisect.bisect_right(breaks, hi)
    last = breaks[at - 1] if at else -4
    return (lo - last - 1) // (-shift)
