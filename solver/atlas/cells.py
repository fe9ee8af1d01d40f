"""The two-dimensional cells: branch classes of the engine, found one symbolic run each.

Method.  The rectangle ``(0, 1) x (1/B, 1/A)`` in ``(y0, u)`` starts as one *gap*.
Take the largest gap, pick an exact point strictly inside it, and run the ordinary
engine on :class:`~solver.atlas.forms.Form` numbers with a
:class:`~solver.atlas.region.PolygonRegion` that starts as the whole rectangle.  Every
branch is a half-plane through which the region is clipped, so the run returns the
*whole* branch class of the point: the open convex polygon of points where the engine
takes the same branches, hence the same outcome, bounces and itinerary.  Cells are
therefore disjoint, and the cell is subtracted from every gap it meets (a grid of
buckets finds them).  A point on a branch line (``Degenerate``) is replaced by another
point of the gap.  The gaps left when the cell budget runs out, and gaps whose run
exceeded its comparison budget, are ``undecided`` regions with exact areas.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.atlas.forms import Degenerate, Form, RunBudget, text
from solver.atlas.polygon import Poly, area, bbox, centroid, subtract
from solver.atlas.region import PolygonRegion, SegmentRegion
from solver.atlas.replay import run_region
from solver.engine import EntranceStart, Outcome, run
from solver.engine.run import accelerated
from solver.geometry import Chain

__all__ = ["Cell", "Discovery", "Runner", "chain_runner", "discover", "symbolic_start"]

# One symbolic run over a region: a decision with ``outcome``, ``bounces``, ``itinerary``,
# ``crossings`` and ``at`` (and ``opening`` for a network, :mod:`solver.networks.atlas`).
Runner = Callable[["PolygonRegion | SegmentRegion"], Any]

_GRID = 32


@dataclass(frozen=True)
class Cell:
    """An open convex polygon (vertices ``(y0, u)``, counter-clockwise) of one branch class."""

    id: int
    polygon: Poly
    outcome: Outcome
    bounces: int
    itinerary: tuple[Any, ...]      # a chain's (segment, kind) legs, a network's cells
    crossings: int
    at: tuple[str, str]             # the final event's point as forms in y0 and s
    sample: tuple[Any, Any]         # the representative (y0, u) the run started from
    comparisons: int
    opening: str | None = None      # a network's opening reached

    @property
    def area(self) -> Any:
        return area(self.polygon)


@dataclass(frozen=True)
class Discovery:
    cells: tuple[Cell, ...]
    undecided: tuple[Poly, ...]
    runs: int
    degenerate: int
    reason: str | None              # why something is undecided: "cells" or "comparisons"


class _Gaps:
    """Open convex gaps with disjoint interiors, a max-area queue and a bucket index."""

    def __init__(self, u_lo: Any, u_hi: Any) -> None:
        self.u_lo, self.du = u_lo, u_hi - u_lo
        self.items: dict[int, Poly] = {}
        self.buckets: dict[tuple[int, int], set[int]] = {}
        self.heap: list[tuple[Any, int]] = []
        self.given_up: set[int] = set()
        self.ids = itertools.count()

    def _range(self, box: tuple[Any, Any, Any, Any]) -> itertools.product[tuple[int, int]]:
        y0, u0, y1, u1 = box

        def cell(v: Any) -> int:
            return min(_GRID - 1, max(0, int(math.floor(v * _GRID))))  # noqa: RUF046

        return itertools.product(range(cell(y0), cell(y1) + 1),
                                 range(cell((u0 - self.u_lo) / self.du),
                                       cell((u1 - self.u_lo) / self.du) + 1))

    def add(self, poly: Poly, *, queue: bool = True) -> None:
        gid = next(self.ids)
        self.items[gid] = poly
        for key in self._range(bbox(poly)):
            self.buckets.setdefault(key, set()).add(gid)
        if queue:
            heapq.heappush(self.heap, (-area(poly), gid))
        else:
            self.given_up.add(gid)

    def remove(self, gid: int) -> Poly:
        poly = self.items.pop(gid)
        for key in self._range(bbox(poly)):
            self.buckets[key].discard(gid)
        self.given_up.discard(gid)
        return poly

    def pop(self) -> tuple[int, Poly] | None:
        while self.heap:
            _, gid = heapq.heappop(self.heap)
            if gid in self.items and gid not in self.given_up:
                return gid, self.items[gid]
        return None

    def cut(self, cell: Poly) -> None:
        """Subtract ``cell`` from every gap that meets it."""
        box = bbox(cell)
        near = set().union(*(self.buckets.get(k, ()) for k in self._range(box)))
        for gid in sorted(near):
            g = self.items[gid]
            gb = bbox(g)
            if gb[2] <= box[0] or box[2] <= gb[0] or gb[3] <= box[1] or box[3] <= gb[1]:
                continue
            pieces = subtract(g, cell)
            if len(pieces) == 1 and pieces[0] == g:
                continue
            was_given_up = gid in self.given_up
            self.remove(gid)
            for p in pieces:
                self.add(p, queue=not was_given_up)


def symbolic_start(region: PolygonRegion | SegmentRegion, heading: str) -> EntranceStart:
    """An entrance start whose ``y0`` and slope are the region's symbolic forms."""
    y0, s = region.forms()
    return EntranceStart(y0, s, heading)  # type: ignore[arg-type]


def chain_runner(chain: Chain, heading: str, *, accelerate: bool | None = None) -> Runner:
    """The chain engine's symbolic run from the entrance: with ``accelerate`` (default:
    on, unless ``PIPECHAIN_ENGINE=reference``) the accelerated run at the representative
    replayed on the forms where that pays (:func:`~solver.atlas.replay.run_region`, the
    same cells), else the step-by-step run."""
    if accelerated(accelerate):
        return lambda region: run_region(chain, region, heading)
    return lambda region: run(chain, symbolic_start(region, heading))


def _candidates(poly: Poly) -> list[tuple[Any, Any]]:
    """Exact points strictly inside ``poly``: its centroid, then points toward each vertex."""
    c = centroid(poly)
    out = [c]
    for k in (3, 7, 5, 11):
        for v in poly:
            out.append(((k * c[0] + v[0]) / (k + 1), (k * c[1] + v[1]) / (k + 1)))
    return out


def discover(chain: Chain | None, heading: str, u_lo: Any, u_hi: Any, *, max_cells: int,
             run_budget: int, runner: Runner | None = None,
             accelerate: bool | None = None) -> Discovery:
    """All cells of ``(0, 1) x (u_lo, u_hi)``, up to ``max_cells`` of them (module docstring).

    ``runner`` replaces the chain's symbolic run (a network's, with ``chain`` None);
    ``accelerate`` chooses the chain's (:func:`chain_runner`).
    """
    go = runner if runner is not None else chain_runner(
        chain, heading, accelerate=accelerate)  # type: ignore[arg-type]
    rect: Poly = ((mpq(0), u_lo), (mpq(1), u_lo), (mpq(1), u_hi), (mpq(0), u_hi))
    gaps = _Gaps(u_lo, u_hi)
    gaps.add(rect)
    cells: list[Cell] = []
    runs = degenerate = 0
    reason: str | None = None
    while True:
        nxt = gaps.pop()
        if nxt is None:
            break
        gid, gap = nxt
        if len(cells) >= max_cells:
            reason = "cells"
            break
        found = None
        for y0, u in _candidates(gap):
            region = PolygonRegion(rect, y0, u, run_budget)
            runs += 1
            try:
                d = go(region)
            except Degenerate:
                degenerate += 1
                continue
            except RunBudget:
                reason = reason or "comparisons"
                break
            at = ("", "") if d.at is None else tuple(
                text(c.t) if isinstance(c, Form) else text({(0, 0): mpq(c)}) for c in d.at)
            found = Cell(len(cells), region.poly, d.outcome, d.bounces, tuple(d.itinerary),
                         d.crossings, at, (y0, u), region.comparisons,  # type: ignore[arg-type]
                         getattr(d, "opening", None))
            break
        if found is None:
            gaps.remove(gid)
            gaps.add(gap, queue=False)
            reason = reason or "degenerate"
            continue
        cells.append(found)
        gaps.cut(found.polygon)
    return Discovery(tuple(cells), tuple(gaps.items.values()), runs, degenerate,
                     reason if gaps.items else None)
