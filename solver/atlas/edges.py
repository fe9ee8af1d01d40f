"""The one- and zero-dimensional part of the atlas: edges between cells and their vertices.

Every cell edge lies on a line ``a + b*y0 + c*u = 0`` (normalised so that ``b = 1``,
or ``c = 1`` for the rectangle's sides ``u = 1/B`` and ``u = 1/A``).  On each line the
end points of all cell edges on it are *breakpoints*; between two consecutive
breakpoints a covered stretch is one *elementary edge*.  The engine need not be
constant along it (the trajectory on a boundary line can take branches that neither
neighbouring cell takes), so each elementary edge is decided as a one-parameter
partition, like :func:`solver.partition.partition` but along the segment: a symbolic
run with a :class:`~solver.atlas.region.SegmentRegion` returns an open sub-segment of
one branch class, its ends are vertices, and the rest is treated the same way.
Every vertex (breakpoints and the ends of sub-segments) is decided by the concrete
engine at its exact point.  Points with ``y0 = 0`` or ``y0 = 1`` are outside the domain.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.atlas.cells import Cell, Runner, chain_runner
from solver.atlas.forms import Degenerate, RunBudget
from solver.atlas.polygon import line_through
from solver.atlas.region import SegmentRegion
from solver.engine import Decision, EntranceStart, Outcome, run
from solver.geometry import Chain
from solver.numbers import as_rational

__all__ = ["Edge", "EdgePiece", "Skeleton", "Vertex", "skeleton"]

Line = tuple[Any, Any, Any]
Point = tuple[Any, Any]


@dataclass(frozen=True)
class EdgePiece:
    """An open sub-segment ``p -> q`` of one branch class (``outcome`` None: budget ran out)."""

    p: Point
    q: Point
    outcome: Outcome
    bounces: int
    itinerary: tuple[Any, ...]
    opening: str | None = None      # a network's opening reached


@dataclass(frozen=True)
class Edge:
    """An elementary edge: the open segment ``p -> q`` on ``line``, between ``cells``."""

    id: int
    line: Line
    p: Point
    q: Point
    cells: tuple[int, ...]
    pieces: tuple[EdgePiece, ...]


@dataclass(frozen=True)
class Vertex:
    point: Point
    decision: Decision              # a NetworkDecision in a network's atlas


@dataclass(frozen=True)
class Skeleton:
    edges: tuple[Edge, ...]
    vertices: tuple[Vertex, ...]
    runs: int


def normal_line(line: Line) -> Line:
    """The unique scaling with ``b = 1``, or ``c = 1`` when ``b = 0``."""
    a, b, c = line
    k = b if b != 0 else c
    return a / k, b / k, c / k


def _param(line: Line, pt: Point) -> Any:
    return pt[1] if line[1] != 0 else pt[0]


def _point(line: Line, t: Any) -> Point:
    a, b, c = line
    if b != 0:  # b = 1: y0 = -(a + c*u)
        return -(a + c * t), t
    return t, -a  # c = 1, b = 0: u = -a


def _outside(pt: Point) -> bool:
    return pt[0] <= 0 or pt[0] >= 1


def skeleton(chain: Chain | None, heading: str, cells: Iterable[Cell], *, run_budget: int,
             runner: Runner | None = None,
             decide: Callable[[Point], Any] | None = None,
             accelerate: bool | None = None) -> Skeleton:
    """Elementary edges with their one-parameter partitions, and all vertices decided.

    ``runner`` and ``decide`` replace the chain's symbolic and concrete runs (a network's,
    with ``chain`` None); ``accelerate`` chooses the chain's symbolic run
    (:func:`~solver.atlas.cells.chain_runner`).
    """
    go = runner if runner is not None else chain_runner(
        chain, heading, accelerate=accelerate)  # type: ignore[arg-type]
    if decide is None:
        def decide(pt: Point) -> Decision:
            return decide_at(chain, heading, pt)  # type: ignore[arg-type]
    per_line: dict[Line, list[tuple[Any, Any, int]]] = {}
    for cell in cells:
        n = len(cell.polygon)
        for i in range(n):
            p, q = cell.polygon[i], cell.polygon[(i + 1) % n]
            line = normal_line(line_through(p, q))
            if line[2] == 0 and line[0] in (0, -1):  # y0 = 0 or y0 = 1: outside
                continue
            tp, tq = _param(line, p), _param(line, q)
            per_line.setdefault(line, []).append((min(tp, tq), max(tp, tq), cell.id))
    edges: list[Edge] = []
    points: set[Point] = set()
    runs = 0
    for line in sorted(per_line):
        segs = per_line[line]
        ts = sorted({t for lo, hi, _ in segs for t in (lo, hi)})
        cover: list[set[int]] = [set() for _ in range(len(ts) - 1)]
        for lo, hi, cid in segs:
            for j in range(bisect.bisect_left(ts, lo), bisect.bisect_left(ts, hi)):
                cover[j].add(cid)
        for j, ids in enumerate(cover):
            if not ids:
                continue
            p, q = _point(line, ts[j]), _point(line, ts[j + 1])
            points.add(p)
            points.add(q)
            pieces, inner, r = _along(go, p, q, run_budget)
            runs += r
            points |= inner
            edges.append(Edge(len(edges), line, p, q, tuple(sorted(ids)), pieces))
    vertices = tuple(Vertex(pt, decide(pt)) for pt in sorted(points) if not _outside(pt))
    return Skeleton(tuple(edges), vertices, runs)


def decide_at(chain: Chain, heading: str, pt: Point) -> Decision:
    """The concrete engine at the exact point ``(y0, u)``, slope ``s = 1/u``.

    A vertex on a side ``s = A`` or ``s = B`` with an algebraic end has coordinates in that
    end's number field; the engine runs such a start exactly (field numbers, no floats).
    """
    y0, u = (x if q is None else q for x, q in ((x, as_rational(x)) for x in pt))
    return run(chain, EntranceStart(y0, 1 / u, heading))


def _along(go: Runner, p: Point, q: Point, run_budget: int
           ) -> tuple[tuple[EdgePiece, ...], set[Point], int]:
    """The one-parameter partition of the open segment ``p -> q`` (module docstring)."""
    def at(t: Any) -> Point:
        return p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])

    pieces: list[tuple[Any, EdgePiece]] = []
    inner: set[Point] = set()
    gaps = [(mpq(0), mpq(1))]
    runs = 0
    while gaps:
        lo, hi = gaps.pop()
        t = (lo + hi) / 2
        region = SegmentRegion(p, q, t, lo, hi, run_budget)
        runs += 1
        try:
            d = go(region)
        except Degenerate:
            inner.add(at(t))
            gaps += [(lo, t), (t, hi)]
            continue
        except RunBudget:
            pieces.append((lo, EdgePiece(at(lo), at(hi), Outcome.UNDECIDED, 0, ())))
            continue
        pieces.append((region.lo, EdgePiece(at(region.lo), at(region.hi), d.outcome,
                                            d.bounces, tuple(d.itinerary),
                                            getattr(d, "opening", None))))
        for end, gap in ((region.lo, (lo, region.lo)), (region.hi, (region.hi, hi))):
            if gap[0] < gap[1]:
                inner.add(at(end))
                gaps.append(gap)
    pieces.sort(key=lambda x: x[0])
    return tuple(pc for _, pc in pieces), inner, runs
