"""The network of docs/networks.md: a union of axis-parallel rectangles with named openings.

A **network** is the closed region ``P`` covered by finitely many rectangles
``[x0, x1] x [y0, y1]`` with rational corners (any widths; they may overlap or touch).
``P`` is a rectilinear polygon, possibly with holes.  Its boundary is made of walls and
of named **openings**: axis-parallel sub-segments of the boundary, each with one side in
``P`` (its *inward* side) and pairwise disjoint interiors.

The **corners** are the polygon's vertices together with the ends of the openings, as
in the chain model (docs/model.md): a point of the boundary is a vertex when the four
quadrants around it are neither all in ``P``, nor none, nor two neighbouring ones (a
straight wall).  A pinch (two diagonal quadrants) is a corner too.

Validation names the field: ``network.rectangles[i]``, ``network.openings[j].name``...
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from gmpy2 import mpq

from solver.errors import InvalidNetwork

__all__ = ["MAX_OPENINGS", "MAX_RECTANGLES", "Network", "Opening", "Rect", "Vec"]

MAX_RECTANGLES = 5_000   # the build is O(bands x rectangles) at worst
MAX_OPENINGS = 1_000

Vec = tuple[mpq, mpq]
Rect = tuple[mpq, mpq, mpq, mpq]       # (x0, y0, x1, y1)


@dataclass(frozen=True)
class Opening:
    """A named opening: the boundary segment from ``a`` to ``b`` (axis-parallel).

    ``inward`` is the unit normal pointing into the network (set by validation).
    """

    name: str
    a: Vec
    b: Vec
    inward: tuple[int, int] = (0, 0)

    @property
    def vertical(self) -> bool:
        return self.a[0] == self.b[0]

    @property
    def size(self) -> mpq:
        return abs(self.b[0] - self.a[0]) + abs(self.b[1] - self.a[1])  # type: ignore[no-any-return]

    @property
    def tangent(self) -> tuple[int, int]:
        """The traveller's left on entering: ``inward`` turned counter-clockwise."""
        nx, ny = self.inward
        return -ny, nx

    @property
    def right_end(self) -> Vec:
        """The end on an entering traveller's right: offsets are measured from it."""
        tx, ty = self.tangent
        return min((self.a, self.b), key=lambda p: p[0] * tx + p[1] * ty)

    def as_json(self) -> dict[str, object]:
        return {"name": self.name, "from": [_text(c) for c in self.a],
                "to": [_text(c) for c in self.b]}


class Slabs:
    """The horizontal bands of ``P``: between consecutive critical ``y``, its cross-section.

    ``ys`` are the sorted critical heights (rectangle sides and opening ends); band ``j``
    is ``ys[j] < y < ys[j+1]`` and ``intervals[j]`` its cross-section, a sorted list of
    disjoint closed intervals (touching ones merged, as the interior of ``P`` joins them).
    """

    def __init__(self, rects: Sequence[Rect], extra_ys: Sequence[mpq]) -> None:
        ys = sorted({r[1] for r in rects} | {r[3] for r in rects} | set(extra_ys))
        self.ys: list[mpq] = ys
        order = sorted(rects, key=lambda r: r[1])
        active: list[Rect] = []
        nxt = 0
        self.intervals: list[list[tuple[mpq, mpq]]] = []
        for j in range(len(ys) - 1):
            lo = ys[j]
            while nxt < len(order) and order[nxt][1] <= lo:
                active.append(order[nxt])
                nxt += 1
            active = [r for r in active if r[3] > lo]
            spans = sorted((r[0], r[2]) for r in active)
            merged: list[tuple[mpq, mpq]] = []
            for a, b in spans:
                if merged and a <= merged[-1][1]:
                    if b > merged[-1][1]:
                        merged[-1] = (merged[-1][0], b)
                else:
                    merged.append((a, b))
            self.intervals.append(merged)
        self.starts = [[a for a, _ in iv] for iv in self.intervals]

    def band_below(self, y: mpq) -> int:
        """The band just below height ``y`` (-1 if none)."""
        return bisect_left(self.ys, y) - 1

    def band_above(self, y: mpq) -> int:
        """The band just above height ``y`` (len(ys) - 1 if none)."""
        return bisect_right(self.ys, y) - 1

    def covers(self, band: int, x: object, right: bool) -> bool:
        """Whether band ``band`` covers just right of ``x`` (``right``) or just left of it."""
        if band < 0 or band >= len(self.intervals):
            return False
        iv = self.intervals[band]
        k = bisect_right(self.starts[band], x) - 1  # type: ignore[arg-type]
        if right:
            # a <= x < b for the interval starting at or before x
            return k >= 0 and x < iv[k][1]  # type: ignore[operator]
        # a < x <= b: the interval starting strictly before x
        k2 = bisect_left(self.starts[band], x) - 1  # type: ignore[arg-type]
        return k2 >= 0 and x <= iv[k2][1]  # type: ignore[operator]

    def quadrants(self, x: object, y: object) -> tuple[bool, bool, bool, bool]:
        """(NE, NW, SW, SE): whether each small quadrant around ``(x, y)`` lies in ``P``."""
        above = bisect_right(self.ys, y) - 1  # type: ignore[arg-type]
        below = bisect_left(self.ys, y) - 1  # type: ignore[arg-type]
        return (self.covers(above, x, True), self.covers(above, x, False),
                self.covers(below, x, False), self.covers(below, x, True))


def is_vertex_pattern(q: tuple[bool, bool, bool, bool]) -> bool:
    """A boundary point is a vertex unless its quadrants make a straight wall."""
    ne, nw, sw, se = q
    if ne == nw == sw == se:
        return False
    horizontal = ne == nw and sw == se
    vertical = ne == se and nw == sw
    return not (horizontal or vertical)


@dataclass(frozen=True)
class Network:
    """A validated network; build it with :meth:`Network.build`, which names bad fields."""

    rectangles: tuple[Rect, ...]
    openings: tuple[Opening, ...]

    @classmethod
    def build(cls, rectangles: Sequence[Sequence[object]],
              openings: Sequence[tuple[str, Sequence[object], Sequence[object]]] = ()
              ) -> Network:
        """Validate rectangles ``(x0, y0, x1, y1)`` and openings ``(name, a, b)``."""
        if not rectangles:
            raise InvalidNetwork("a network needs at least one rectangle",
                                 field="network.rectangles")
        if len(rectangles) > MAX_RECTANGLES:
            raise InvalidNetwork(f"at most {MAX_RECTANGLES} rectangles",
                                 field="network.rectangles")
        rects: list[Rect] = []
        for i, r in enumerate(rectangles):
            where = f"network.rectangles[{i}]"
            if len(r) != 4:
                raise InvalidNetwork("must be [x0, y0, x1, y1]", field=where)
            x0, y0, x1, y1 = (mpq(c) for c in r)  # type: ignore[call-overload]
            if not (x0 < x1 and y0 < y1):
                raise InvalidNetwork("needs x0 < x1 and y0 < y1", field=where)
            rects.append((x0, y0, x1, y1))
        if len(openings) > MAX_OPENINGS:
            raise InvalidNetwork(f"at most {MAX_OPENINGS} openings", field="network.openings")
        net = cls(tuple(rects), ())
        checked = tuple(net._check_opening(j, *o) for j, o in enumerate(openings))
        names = [o.name for o in checked]
        for j, name in enumerate(names):
            if name in names[:j]:
                raise InvalidNetwork(f"duplicate opening name {name!r}",
                                     field=f"network.openings[{j}].name")
        _check_disjoint(checked)
        return cls(tuple(rects), checked)

    def _check_opening(self, j: int, name: object, a: Sequence[object], b: Sequence[object]
                       ) -> Opening:
        where = f"network.openings[{j}]"
        if not isinstance(name, str) or not name or len(name) > 64:
            raise InvalidNetwork("must be a nonempty string of at most 64 characters",
                                 field=f"{where}.name")
        pa = (mpq(a[0]), mpq(a[1]))  # type: ignore[call-overload]
        pb = (mpq(b[0]), mpq(b[1]))  # type: ignore[call-overload]
        if pa == pb or (pa[0] != pb[0] and pa[1] != pb[1]):
            raise InvalidNetwork("an opening is a horizontal or vertical segment of positive "
                                 "length", field=where)
        inward = self._inward(pa, pb)
        if inward is None:
            raise InvalidNetwork("must lie on the boundary, with the network on one side "
                                 "only and no corner inside it", field=where)
        return Opening(name, pa, pb, inward)

    def _inward(self, a: Vec, b: Vec) -> tuple[int, int] | None:
        """The inward normal of boundary segment ``ab``, or None if it is not one wall."""
        slabs = self.slabs_without_openings
        if a[0] == b[0]:
            x, lo, hi = a[0], min(a[1], b[1]), max(a[1], b[1])
            # every band crossed by the segment must have P on exactly the same side
            first = slabs.band_above(lo)
            last = slabs.band_below(hi)
            sides = set()
            for band in range(first, last + 1):
                sides.add((slabs.covers(band, x, True), slabs.covers(band, x, False)))
            if sides == {(True, False)}:
                inward = (1, 0)
            elif sides == {(False, True)}:
                inward = (-1, 0)
            else:
                return None
            # no vertex strictly inside: the cross-section does not change at x there
            for y in slabs.ys[first + 1:last + 1]:
                if is_vertex_pattern(slabs.quadrants(x, y)):
                    return None
            return inward
        y, lo, hi = a[1], min(a[0], b[0]), max(a[0], b[0])
        above, below = slabs.band_above(y), slabs.band_below(y)
        up = _covered(slabs, above, lo, hi)
        down = _covered(slabs, below, lo, hi)
        up_none = _untouched(slabs, above, lo, hi)
        down_none = _untouched(slabs, below, lo, hi)
        if up and down_none:
            inward = (0, 1)
        elif down and up_none:
            inward = (0, -1)
        else:
            return None
        return inward

    @cached_property
    def slabs_without_openings(self) -> Slabs:
        return Slabs(self.rectangles, ())

    @cached_property
    def slabs(self) -> Slabs:
        """The bands, cut also at the ends of vertical openings (so cells are uniform)."""
        extra = [c[1] for o in self.openings for c in (o.a, o.b)]
        return Slabs(self.rectangles, extra)

    @cached_property
    def corners(self) -> frozenset[Vec]:
        """Every vertex of the polygon and every end of an opening."""
        slabs = self.slabs
        out: set[Vec] = set()
        for j, y in enumerate(slabs.ys):
            xs: set[mpq] = set()
            for band in (j - 1, j):
                if 0 <= band < len(slabs.intervals):
                    for a, b in slabs.intervals[band]:
                        xs.add(a)
                        xs.add(b)
            for x in xs:
                if is_vertex_pattern(slabs.quadrants(x, y)):
                    out.add((x, y))
        for o in self.openings:
            out.add(o.a)
            out.add(o.b)
        return frozenset(out)

    @cached_property
    def corner_lines(self) -> tuple[dict[mpq, list[mpq]], dict[mpq, list[mpq]]]:
        """The corners by line: ``rows[y]`` the sorted ``x`` of the corners at height
        ``y``, ``columns[x]`` the sorted ``y`` of those at ``x`` (the partition's corner
        test, :mod:`solver.networks.partition`)."""
        rows: dict[mpq, list[mpq]] = {}
        columns: dict[mpq, list[mpq]] = {}
        for x, y in self.corners:
            rows.setdefault(y, []).append(x)
            columns.setdefault(x, []).append(y)
        for line in (*rows.values(), *columns.values()):
            line.sort()
        return rows, columns

    @cached_property
    def denominator_lcm(self) -> int:
        """The lcm of every coordinate's denominator: scaling by it makes the data integral."""
        g = 1
        for r in self.rectangles:
            for c in r:
                g = math.lcm(g, int(c.denominator))
        for o in self.openings:
            for c in (*o.a, *o.b):
                g = math.lcm(g, int(c.denominator))
        return g

    @cached_property
    def cells(self) -> tuple[Any, ...]:
        """The maximal horizontal slabs glued by portals (:mod:`solver.networks.cells`)."""
        from solver.networks.cells import decompose

        return decompose(self)

    @cached_property
    def opening_cells(self) -> dict[str, list[int]]:
        """For each opening, the indices of the cells it bounds."""
        from solver.networks.cells import opening_cells

        return opening_cells(self.cells)

    @cached_property
    def cell_perimeter(self) -> mpq:
        """The total perimeter of the cells (the engine's event bound uses it)."""
        return sum((2 * (c.xb - c.xa + c.yb - c.ya) for c in self.cells), mpq(0))

    def opening(self, name: str) -> Opening:
        for o in self.openings:
            if o.name == name:
                return o
        raise KeyError(name)

    def contains_interior(self, x: object, y: object) -> bool:
        """Whether ``(x, y)`` lies in the interior of ``P`` (all four quadrants in ``P``)."""
        return all(self.slabs_without_openings.quadrants(x, y))

    def as_json(self) -> dict[str, object]:
        return {"rectangles": [[_text(c) for c in r] for r in self.rectangles],
                "openings": [o.as_json() for o in self.openings]}


def _covered(slabs: Slabs, band: int, lo: mpq, hi: mpq) -> bool:
    """Whether band ``band`` covers all of ``[lo, hi]`` (one interval holds both)."""
    if band < 0 or band >= len(slabs.intervals):
        return False
    k = bisect_right(slabs.starts[band], lo) - 1
    return k >= 0 and hi <= slabs.intervals[band][k][1]


def _untouched(slabs: Slabs, band: int, lo: mpq, hi: mpq) -> bool:
    """Whether band ``band`` meets ``(lo, hi)`` nowhere (the last interval starting
    before ``hi`` ends by ``lo``)."""
    if band < 0 or band >= len(slabs.intervals):
        return True
    k = bisect_left(slabs.starts[band], hi) - 1
    return k < 0 or slabs.intervals[band][k][1] <= lo


def _check_disjoint(openings: Sequence[Opening]) -> None:
    """Openings on one line must not overlap (sorted by their low end, neighbours only)."""
    lines: dict[tuple[bool, mpq], list[tuple[mpq, mpq, int]]] = {}
    for j, o in enumerate(openings):
        if o.vertical:
            key, (lo, hi) = (True, o.a[0]), sorted((o.a[1], o.b[1]))
        else:
            key, (lo, hi) = (False, o.a[1]), sorted((o.a[0], o.b[0]))
        lines.setdefault(key, []).append((lo, hi, j))
    for spans in lines.values():
        spans.sort()
        reach, last = None, -1
        for lo, hi, j in spans:
            if reach is not None and lo < reach:
                first, second = sorted((j, last))
                raise InvalidNetwork(f"overlaps opening {openings[first].name!r}",
                                     field=f"network.openings[{second}]")
            if reach is None or hi > reach:
                reach, last = hi, j


def _text(q: mpq) -> str:
    q = mpq(q)
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
