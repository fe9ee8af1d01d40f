"""The partition of entry heights read off the first return of the crossing map.

:func:`induced_partition` gives what :func:`solver.partition.partition` gives (the
maximal open intervals of one outcome and the heights between them), from one induced
map per window instead of one symbolic run per piece.

The argument.  Heading up, the entrance is ``[0, 1)`` on the crossing map's line at
position ``y0``; heading down it is ``[1, 2)`` at ``2 - y0``
(:meth:`~solver.engine.induction.crossing_map.CrossingMap.position`).  Both lie in the
gaps ``[0, prefix)``, the domain of the induced map, and the entrance's ends are ends of
induced labels (the entrance is a transversal of its own, so its pieces of the crossing
map, hence the first letters of the words, are cut at its ends; checked).  So the
entrance is tiled by induced labels.  Take one, ``[s, s + l)``.  Every start strictly
inside it has the label's return word: its orbit stays strictly inside the same pieces
of the crossing map up to the first hole, where the engine takes each piece's branches
(the package docstring, "Exactness").  So on the open interval of heights ``(s, s + l)``
(reversed, ``2 - x``, heading down) the run is one word: one outcome, one bounce count,
one crossing count, one itinerary (``at`` moves with the height), read off the word as
:func:`decide` reads it (:func:`~solver.engine.induction.decide._decision`, at the
interval's midpoint).  The labels tile the entrance, so their ends in ``(0, 1)`` are the
only other heights; there the orbit may meet a corner or an end of a piece, and each is
decided on its own by the engine (:func:`solver.engine.run`), as
:func:`solver.partition.cover` decides its points.  Both covers describe the same exact
map from heights to runs, and the pieces and points join into maximal intervals exactly
as in :func:`solver.partition.partition` (:func:`solver.partition._merge`), so the
intervals, points and measure are the same.  What may differ: ``pieces`` (the work), the
fine cover (its ``at`` is taken at each piece's midpoint), and at an irrational slope how
often one long itinerary is kept twice in an interval (the merge compares itineraries
with a bound on its steps), not the set of itineraries.

Windows.  A label whose word ends in a ``window`` hole leaves the first ``window``
segments: its heights are held back, adjacent ones joined, and redone on the doubled
window.  There each held interval is cut by the bigger map's labels (an interval and a
label meet in an open interval on which the run is the label's word, so intersecting is
enough: the bigger map need not keep the smaller one's cuts, and the held interval's ends
are decided points either way).  The window grows until nothing is held.

Declined (None, the caller asks :func:`solver.partition.partition`): the induction needs
more than ``limit`` Zorich batches on a window; heights are still held at the window cap
``max_window`` (no fallback on :func:`~solver.partition.cover` for them: the answer is
the induction's or none); a word's itinerary needs more than
:data:`~solver.engine.induction.decide.ITEMS` items or nests deeper than
:data:`~solver.engine.induction.decide.DEPTH`.  The points use the engine's ``budget``;
at an irrational slope a point may come back ``undecided``, exactly as in
:func:`~solver.partition.partition`.
"""

from __future__ import annotations

import bisect
from typing import Any

from solver.engine import DEFAULT_BUDGET, EntranceStart, run
from solver.engine.induction.crossing_map import CrossingMap
from solver.engine.induction.decide import BATCHES, WINDOW_FIRST, _decision, _induced
from solver.engine.induction.iet import Induced
from solver.errors import EngineInvariant, InvalidInput
from solver.geometry import Chain
from solver.numbers.exact import Number, as_number
from solver.partition import Partition, _merge, _Piece

__all__ = ["induced_partition"]

Span = tuple[Number, Number]


def induced_partition(chain: Chain, slope: Number, heading: str = "up", *,
                      budget: int = DEFAULT_BUDGET, limit: int = BATCHES,
                      window: int = WINDOW_FIRST, max_window: int | None = None,
                      stats: dict[str, Any] | None = None) -> Partition | None:
    """:func:`solver.partition.partition`'s intervals, points and measure, or None.

    The first window has ``window`` segments, doubled while heights leave it, up to
    ``max_window`` (default: the whole chain); ``limit`` bounds the batches of one
    window's induction; ``budget`` is the engine's for each point between pieces (module
    docstring).  ``stats``, when given, receives the ``windows`` induced, their
    ``batches`` summed, the last ``window``, and the ``points`` decided by the engine or,
    on a decline, why: ``declined`` is ``"limit"``, ``"window"`` or ``"items"``.
    """
    if heading not in ("up", "down"):
        raise InvalidInput(f"must be 'up' or 'down' (got {heading!r})", field="heading")
    field = getattr(slope, "field", None)
    zero, one = as_number(0, field), as_number(1, field)
    top = chain.k if max_window is None else min(chain.k, max_window)
    window = min(top, window)
    pieces: list[_Piece] = []
    held: list[Span] = [(zero, one)]        # heights whose runs leave every window so far
    windows = batches = 0
    counts: dict[str, Any] = {} if stats is None else stats
    while True:
        got = _induced(chain, slope, window, limit)
        if got is None:
            counts["declined"] = "limit"
            return None
        cm, induced = got
        windows, batches = windows + 1, batches + induced.steps
        counts.update(windows=windows, batches=batches, window=window)
        labels = _entrance(cm, induced, heading, zero, one)
        left: list[Span] = []
        for lo, hi, label in _cut(held, labels):
            word = induced.words[label]
            if cm.letters[word.last].outcome == "window":
                if left and left[-1][1] == lo:
                    lo = left.pop()[0]
                left.append((lo, hi))
                continue
            mid = (lo + hi) / 2
            start = EntranceStart(mid, slope, heading)
            d = _decision(chain, start, cm, word, cm.position(mid, heading))
            if d is None:
                counts["declined"] = "items"
                return None
            pieces.append(_Piece(lo, hi, d))
        if not left:
            break
        if window == chain.k:
            raise EngineInvariant("a hole past the last segment")
        if window == top:
            counts["declined"] = "window"
            return None
        held, window = left, min(top, 2 * window)
    ends = {end for p in pieces for end in (p.lo, p.hi)} - {zero, one}
    points = {y: run(chain, EntranceStart(y, slope, heading), budget=budget)
              for y in sorted(ends)}
    counts["points"] = len(points)
    return _merge(pieces, points, zero, budget if field is not None else None)


def _entrance(cm: CrossingMap, induced: Induced, heading: str, zero: Number, one: Number
              ) -> list[tuple[Number, Number, int]]:
    """The induced labels that tile the entrance, as open intervals of heights in
    increasing order: ``(lo, hi, label)``."""
    iet = induced.iet
    base = zero if heading == "up" else one
    a, _, inside = iet.locate(base)
    if inside:
        raise EngineInvariant("the entrance does not start on an induced label's end")
    labels: list[tuple[Number, Number, int]] = []
    at = base
    while at < base + one:                  # labels are numbered in line order
        nxt = at + iet.lengths[a]
        lo, hi = at - base, nxt - base
        labels.append((lo, hi, a) if heading == "up" else (one - hi, one - lo, a))
        at, a = nxt, a + 1
    if at != base + one:
        raise EngineInvariant("an induced label straddles the entrance's end")
    if heading == "down":
        labels.reverse()
    check = labels[len(labels) // 2]
    mid = (check[0] + check[1]) / 2
    if iet.locate(cm.position(mid, heading))[0] != check[2]:
        raise EngineInvariant("the entrance's heights are not where the line says")
    return labels


def _cut(held: list[Span], labels: list[tuple[Number, Number, int]]
         ) -> list[tuple[Number, Number, int]]:
    """Each held open interval cut by the labels it meets: ``(lo, hi, label)`` in order."""
    los: list[Any] = [lo for lo, _, _ in labels]
    out: list[tuple[Number, Number, int]] = []
    for lo, hi in held:
        j = max(0, bisect.bisect_right(los, lo) - 1)
        while j < len(labels) and labels[j][0] < hi:
            a, b, label = labels[j]
            a, b = max(a, lo), min(b, hi)
            if a < b:
                out.append((a, b, label))
            j += 1
    return out
