"""The atlas at one slope: the horizontal line ``u = 1/s`` through the decomposition.

A slice is what :func:`solver.partition.partition` computes at that slope, read off
the atlas: the chords of the cells the line crosses (open intervals of heights), and
points where it crosses edges and vertices.  On the sides ``s = A`` and ``s = B`` the
chords are the side's edge pieces.  A stretch of heights that no cell or edge covers
(an undecided region) makes the slice incomplete.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.atlas.atlas import Atlas
from solver.engine import Outcome
from solver.numbers import as_rational

__all__ = ["Chord", "Slice", "chord_of", "slice_at"]


@dataclass(frozen=True)
class Chord:
    """Open heights ``lo < y0 < hi`` of one branch class (from ``cell``, or a side edge)."""

    lo: Any
    hi: Any
    outcome: Outcome
    bounces: int
    itinerary: tuple[tuple[int, str], ...]
    cell: int | None


@dataclass(frozen=True)
class SlicePoint:
    y0: Any
    outcome: Outcome
    bounces: int
    itinerary: tuple[tuple[int, str], ...]
    line: tuple[Any, Any] | None    # (alpha, beta): the point is y0 = alpha + beta*u


@dataclass(frozen=True)
class Slice:
    u: Any
    chords: tuple[Chord, ...]
    points: tuple[SlicePoint, ...]
    complete: bool

    def measure(self, outcome: Outcome) -> Any:
        return sum((c.hi - c.lo for c in self.chords if c.outcome is outcome), mpq(0))


def chord_of(poly: Any, u: Any) -> tuple[Any, Any] | None:
    """The open chord ``(lo, hi)`` of a convex polygon at height ``u``, or None."""
    ys = []
    n = len(poly)
    for i in range(n):
        (y1, u1), (y2, u2) = poly[i], poly[(i + 1) % n]
        if u1 == u:
            ys.append(y1)
        if (u1 < u < u2) or (u2 < u < u1):
            ys.append(y1 + (u - u1) * (y2 - y1) / (u2 - u1))
    if len(ys) < 2 or min(ys) == max(ys):
        return None
    return min(ys), max(ys)


def slice_at(at: Atlas, u: Any) -> Slice:
    """The slice at ``u`` (``u_lo <= u <= u_hi``), sorted by height."""
    q = as_rational(u)             # u stays in its number field only when irrational
    u = q if q is not None else u
    side = u == at.u_lo or u == at.u_hi
    chords: list[Chord] = []
    points: list[SlicePoint] = []
    if not side:
        for c in at.cells:
            ch = chord_of(c.polygon, u)
            if ch is not None:
                chords.append(Chord(ch[0], ch[1], c.outcome, c.bounces, c.itinerary, c.id))
    for e in at.edges:
        a, b, cc = e.line
        if b == 0:
            if -a == u:
                for pc in e.pieces:
                    lo, hi = sorted((pc.p[0], pc.q[0]))
                    chords.append(Chord(lo, hi, pc.outcome, pc.bounces, pc.itinerary, None))
            continue
        for pc in e.pieces:
            lo, hi = sorted((pc.p[1], pc.q[1]))
            if lo < u < hi:
                points.append(SlicePoint(-(a + cc * u), pc.outcome, pc.bounces,
                                         pc.itinerary, (-a, -cc)))
    for v in at.vertices:
        if v.point[1] == u:
            d = v.decision
            points.append(SlicePoint(v.point[0], d.outcome, d.bounces, tuple(d.itinerary), None))
    chords.sort(key=lambda c: c.lo)
    points.sort(key=lambda p: p.y0)
    complete = _covers(chords, points)
    return Slice(u, tuple(chords), tuple(points), complete)


def _covers(chords: list[Chord], points: list[SlicePoint]) -> bool:
    """Chords and points alternate from 0 to 1 with nothing missing or doubled."""
    if not chords or chords[0].lo != 0 or chords[-1].hi != 1:
        return False
    if len(points) != len(chords) - 1:
        return False
    return all(a.hi == p.y0 == b.lo for a, p, b in zip(chords, points, chords[1:]))


@dataclass(frozen=True)
class Merged:
    """A slice in the shape of :class:`solver.partition.Partition`: maximal intervals."""

    intervals: tuple[tuple[Any, Any, Outcome, tuple[int, int]], ...]
    points: tuple[tuple[Any, Outcome, int], ...]


def merged(sl: Slice) -> Merged:
    """Merge neighbouring chords of one outcome through a point of that outcome, as
    :func:`solver.partition.partition` merges its pieces."""
    ivs: list[tuple[Any, Any, Outcome, tuple[int, int]]] = []
    kept: list[tuple[Any, Outcome, int]] = []
    for j, c in enumerate(sl.chords):
        if ivs:
            pt = sl.points[j - 1]
            lo, _hi, out, (b0, b1) = ivs[-1]
            if out is c.outcome is pt.outcome:
                ivs[-1] = (lo, c.hi, out, (min(b0, pt.bounces, c.bounces),
                                           max(b1, pt.bounces, c.bounces)))
                continue
            kept.append((pt.y0, pt.outcome, pt.bounces))
        ivs.append((c.lo, c.hi, c.outcome, (c.bounces, c.bounces)))
    return Merged(tuple(ivs), tuple(kept))
