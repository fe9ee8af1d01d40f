"""Every height and every slope of a range at once: a claim read off the exact atlas.

The atlas of ``(0, 1) x [A, B]`` (:func:`solver.atlas.atlas`) splits the domain, in
``(y0, u)`` with ``u = 1/s``, into open convex cells, open edge pieces and vertices, each
a branch class of the engine with one outcome and one itinerary.  A property of
``(outcome, itinerary)`` therefore holds at every ``(y0, s)`` of the range exactly when
it holds on every element: a finite class of chains is checked over a whole slope
interval with nothing sampled.  (That is still a finite class of chains, so ``checked``,
but far stronger than a grid of slopes.)

A failing element gives an exact rational point of it (a cell's representative point,
an edge piece's midpoint, a vertex), which is replayed by the engine.  A failure is a
single height at its slope unless the element has length along ``y0`` at one slope: a
cell, or an edge piece on a line of constant ``u`` (the range's sides ``s = A``,
``s = B``, or a horizontal edge inside).  Each atlas counts only with its certificate accepted by
the independent checker (:func:`proofs_check.toolkit.atlases.certified_atlas`).  An atlas
whose budget ran out (cells accumulate near a slope where escape takes unboundedly long)
or whose certificate is rejected is listed as incomplete, with its undecided area; its
failing elements still refute (each is replayed).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.toolkit.atlases import certified_atlas
from proofs_check.toolkit.classes import chains, klass, slope, texts
from proofs_check.toolkit.pieces import replayed
from proofs_check.toolkit.trajectory import forward_failures
from solver.atlas import Atlas
from solver.geometry import Chain
from solver.numbers.exact import to_text

__all__ = ["OpeningScan", "RangeElement", "RangeScan", "opening_scan", "range_elements",
           "range_scan", "range_witness"]

# cells per chain before the rest of the range is left undecided
RANGE_CELLS = 2_000

Itinerary = tuple[tuple[int, str], ...]


@dataclass(frozen=True)
class RangeElement:
    """One cell, edge piece or vertex, with an exact point ``(y0, u)`` inside it."""

    kind: str                 # "cell", "edge" or "vertex"
    outcome: str
    itinerary: Itinerary
    point: tuple[Any, Any]
    spread: bool              # an interval of heights at one slope (not a single height)
    one_height: bool = False  # an edge piece on a line y0 = const: one height, many slopes


def range_elements(at: Atlas) -> Iterator[RangeElement]:
    """Every element of the atlas (module docstring)."""
    for c in at.cells:
        yield RangeElement("cell", c.outcome.value, c.itinerary, c.sample, True)
    for e in at.edges:
        flat = e.line[1] == 0 or e.p[1] == e.q[1]        # no y0 term: constant u
        upright = e.line[2] == 0 or e.p[0] == e.q[0]     # no u term: constant y0
        for pc in e.pieces:
            mid = ((pc.p[0] + pc.q[0]) / 2, (pc.p[1] + pc.q[1]) / 2)
            if 0 < mid[0] < 1:
                yield RangeElement("edge", pc.outcome.value, pc.itinerary, mid, flat, upright)
    for v in at.vertices:
        if 0 < v.point[0] < 1:
            yield RangeElement("vertex", v.decision.outcome.value, tuple(v.decision.itinerary),
                               v.point, False)


@dataclass(frozen=True)
class RangeScan:
    """Forward entries into the chosen segments that are not left forward, over a range."""

    description: str
    data: dict[str, Any]
    chains: int
    elements: int
    cells: int
    incomplete: tuple[tuple[Chain, Any], ...]     # (chain, undecided area in (y0, u))
    fails: tuple[tuple[Chain, RangeElement, tuple[tuple[int, str], ...]], ...]
    seconds: float

    @property
    def complete(self) -> bool:
        return not self.incomplete

    def as_json(self) -> dict[str, Any]:
        return {
            "class": self.description,
            "class_data": self.data,
            "chains": self.chains,
            "atlas_elements": self.elements,
            "atlas_cells": self.cells,
            "incomplete_or_rejected_atlases": [{"chain": c.as_json(), "undecided_area": to_text(a)}
                                   for c, a in self.incomplete],
            "failing_elements": len(self.fails),
            "failing_cells_or_intervals": sum(1 for _, el, _ in self.fails if el.spread),
            "seconds": round(self.seconds, 2),
        }


@lru_cache(maxsize=None)
def range_scan(ks: tuple[int, ...], values: tuple[mpq, ...], lo: str, hi: str,
               parity: int) -> RangeScan:
    """Every chain of the class, every ``(y0, s)`` with ``s in [lo, hi]``: forward entries
    into segments ``j`` with ``j % 2 == parity`` that are not left forward."""

    def which(j: int) -> bool:
        return j % 2 == parity

    cls = chains(ks, values)
    start = time.perf_counter()
    n = cells = 0
    fails, incomplete = [], []
    for c in cls:
        cert = certified_atlas(c, "up", mpq(lo), mpq(hi), budget=RANGE_CELLS)
        at = cert.atlas
        cells += len(at.cells)
        if not cert.decided:
            incomplete.append((c, at.areas.get("undecided", mpq(0))))
        for el in range_elements(at):
            n += 1
            bad = forward_failures(el.outcome, el.itinerary, c.k, which)
            if bad:
                fails.append((c, el, tuple(sorted(set(bad)))))
    segs = "odd" if parity else "even"
    description = (f"chains with k in {texts(ks)}, lengths in {texts(values)}, every turn "
                   f"sequence, exit end/left/right; every slope in [{lo}, {hi}] and every "
                   f"y0 in (0,1) by the exact atlas ({segs} segments)")
    data = {"k": list(ks), "lengths": [to_text(x) for x in values], "slopes": [lo, hi],
            "segments": segs}
    return RangeScan(description, data, len(cls), n, cells, tuple(incomplete), tuple(fails),
                     time.perf_counter() - start)


def range_witness(chain: Chain, el: RangeElement, bad: tuple[tuple[int, str], ...],
                  why: str) -> dict[str, Any]:
    """The failing element's exact point, replayed by the engine."""
    y0, s = mpq(el.point[0]), 1 / mpq(el.point[1])
    seg, how = bad[0]
    what = "stops at a corner in it" if how == "corner" else "leaves it backward"
    return replayed(chain, slope(to_text(s)), y0, segment=seg, atlas_element=el.kind,
                    why=f"{why}: R_{seg} is entered forward, but the robot {what}")


OPENINGS = ("exit", "returned")


@dataclass(frozen=True)
class OpeningScan:
    """Rational heights at irrational slopes of a range: do they all leave by an opening?

    A start ``(y0, s)`` with ``y0`` rational and ``s`` irrational has ``u = 1/s``
    irrational.  Such a point lies in no vertex (the atlas's vertices are rational
    points) and on no edge whose line ``a + b y0 + c u = 0`` has ``c != 0`` (there
    ``u = -(a + b y0)/c`` would be rational).  So it lies in a cell or on an edge piece
    of a line ``y0 = const`` (``one_height``), and every such point of the range does.
    The property "every rational height at every irrational slope of ``[lo, hi]`` exits
    or returns" therefore holds exactly when every cell and every ``one_height`` edge
    piece of every (complete, certified) atlas has outcome exit or returned; ``fails``
    lists the others.  The other elements are not read: they hold rational slopes or
    irrational heights only.
    """

    description: str
    chains: int
    elements: int
    cells: int
    incomplete: tuple[tuple[Chain, Any], ...]     # (chain, undecided area in (y0, u))
    fails: tuple[tuple[Chain, RangeElement], ...]
    outcomes: dict[str, int]                      # over the elements read
    seconds: float

    @property
    def complete(self) -> bool:
        return not self.incomplete

    def as_json(self) -> dict[str, Any]:
        return {
            "class": self.description,
            "chains": self.chains,
            "atlas_elements_read": self.elements,
            "atlas_cells": self.cells,
            "outcomes_of_cells_and_one_height_edges": self.outcomes,
            "incomplete_or_rejected_atlases": [{"chain": c.as_json(), "undecided_area": to_text(a)}
                                               for c, a in self.incomplete],
            "failing_elements": [{"chain": c.as_json(), "element": el.kind,
                                  "outcome": el.outcome,
                                  "point_y0_u": [to_text(x) for x in el.point]}
                                 for c, el in self.fails[:5]],
            "seconds": round(self.seconds, 2),
        }


@lru_cache(maxsize=None)
def opening_scan(ks: tuple[int, ...], values: tuple[mpq, ...], lo: str, hi: str) -> OpeningScan:
    """Every chain of the class over slopes ``[lo, hi]``, read as :class:`OpeningScan` says."""
    start = time.perf_counter()
    n = cells = 0
    fails, incomplete = [], []
    outcomes: dict[str, int] = {}
    for c in chains(ks, values):
        cert = certified_atlas(c, "up", mpq(lo), mpq(hi), budget=RANGE_CELLS)
        cells += len(cert.atlas.cells)
        if not cert.decided:
            incomplete.append((c, cert.atlas.areas.get("undecided", mpq(0))))
        for el in range_elements(cert.atlas):
            if el.kind != "cell" and not el.one_height:
                continue
            n += 1
            outcomes[el.outcome] = outcomes.get(el.outcome, 0) + 1
            if el.outcome not in OPENINGS:
                fails.append((c, el))
    description = klass(ks, values, (), slope_range=(lo, hi),
                        heights="every rational y0 at every irrational slope by the exact atlas")
    return OpeningScan(description, len(chains(ks, values)), n, cells, tuple(incomplete),
                       tuple(fails), outcomes, time.perf_counter() - start)
