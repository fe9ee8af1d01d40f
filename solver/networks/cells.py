"""The decomposition of a network into maximal horizontal slabs, glued by portals.

Cut ``P`` along every critical height (rectangle sides, ends of vertical openings): each
band's cross-section is a list of disjoint intervals, and each interval is a rectangle.
Stack a band's rectangle on the one below it when they have the same interval and the
line between them holds no corner: the result is the **cells**, maximal horizontal slabs.

A cell ``[xa, xb] x [ya, yb]`` has:

* two vertical **sides**, each wholly a wall or wholly part of one opening (the bands
  are cut at the ends of vertical openings, and stacking stops at a corner);
* a bottom and a top **edge**, each cut into pieces: a **portal** (shared with a cell
  on the other side), an opening, or a wall.  Every end of a portal or opening piece
  inside the edge is a corner of the polygon.

Only the pieces that are not walls are kept, as ``(p1, p2, kind, target)`` with kind
``PORTAL`` (target: the other cell's index) or ``OPENING`` (target: the opening's name),
sorted by ``x`` (``starts`` holds their ``p1``, for bisection).
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass, field

from gmpy2 import mpq

from solver.networks.model import Network

__all__ = ["OPENING", "PORTAL", "Cell", "decompose", "opening_cells"]

PORTAL, OPENING = 0, 1
BOTTOM, TOP = 0, 1

Piece = tuple[mpq, mpq, int, object]


@dataclass
class Cell:
    """One slab; ``edges[BOTTOM]`` and ``edges[TOP]`` hold its non-wall pieces by ``x``."""

    xa: mpq
    ya: mpq
    xb: mpq
    yb: mpq
    left: str | None = None      # the opening the left side belongs to, or None (a wall)
    right: str | None = None
    edges: tuple[list[Piece], list[Piece]] = field(default_factory=lambda: ([], []))
    starts: tuple[list[mpq], list[mpq]] = field(default_factory=lambda: ([], []))


def decompose(net: Network) -> tuple[Cell, ...]:
    """The cells of ``net`` (module docstring), bottom to top, left to right."""
    slabs = net.slabs
    corners = net.corners
    cells: list[Cell] = []
    open_by_interval: dict[tuple[mpq, mpq], int] = {}
    for j, intervals in enumerate(slabs.intervals):
        lo, hi = slabs.ys[j], slabs.ys[j + 1]
        now: dict[tuple[mpq, mpq], int] = {}
        for a, b in intervals:
            k = open_by_interval.get((a, b))
            if k is not None and (a, lo) not in corners and (b, lo) not in corners:
                cells[k].yb = hi
            else:
                k = len(cells)
                cells.append(Cell(a, lo, b, hi))
            now[(a, b)] = k
        open_by_interval = now
    _glue(net, cells)
    return tuple(cells)


def _glue(net: Network, cells: list[Cell]) -> None:
    """Fill each cell's portals, opening pieces and opening sides."""
    tops: dict[mpq, list[int]] = {}
    bottoms: dict[mpq, list[int]] = {}
    for k, c in enumerate(cells):
        tops.setdefault(c.yb, []).append(k)
        bottoms.setdefault(c.ya, []).append(k)
    for rows in (tops, bottoms):
        for row in rows.values():
            row.sort(key=lambda k: cells[k].xa)
    for y, lower in tops.items():
        _portals(cells, lower, bottoms.get(y, []))
    top_xs = {y: [cells[k].xa for k in row] for y, row in tops.items()}
    bottom_xs = {y: [cells[k].xa for k in row] for y, row in bottoms.items()}
    lefts: dict[mpq, list[Cell]] = {}
    rights: dict[mpq, list[Cell]] = {}
    for c in cells:
        lefts.setdefault(c.xa, []).append(c)
        rights.setdefault(c.xb, []).append(c)
    for o in net.openings:
        if o.vertical:
            x = o.a[0]
            lo, hi = sorted((o.a[1], o.b[1]))
            if o.inward == (1, 0):
                for c in lefts.get(x, []):
                    if lo <= c.ya and c.yb <= hi:
                        c.left = o.name
            else:
                for c in rights.get(x, []):
                    if lo <= c.ya and c.yb <= hi:
                        c.right = o.name
        else:
            y = o.a[1]
            lo, hi = sorted((o.a[0], o.b[0]))
            side = BOTTOM if o.inward == (0, 1) else TOP
            row = (bottoms if side == BOTTOM else tops).get(y, [])
            xs = (bottom_xs if side == BOTTOM else top_xs)[y]
            # the cells on the line are disjoint and sorted by x: start at the one at lo
            for k in row[max(0, bisect_right(xs, lo) - 1):]:
                c = cells[k]
                if c.xa >= hi:
                    break
                if lo < c.xb:
                    c.edges[side].append((max(lo, c.xa), min(hi, c.xb), OPENING, o.name))
    for c in cells:
        for side, pieces in enumerate(c.edges):
            pieces.sort(key=lambda p: p[0])
            c.starts[side][:] = [p[0] for p in pieces]


def _portals(cells: list[Cell], lower: list[int], upper: list[int]) -> None:
    """Overlaps of positive length between cells below and above a line (two pointers)."""
    i = j = 0
    while i < len(lower) and j < len(upper):
        a, b = cells[lower[i]], cells[upper[j]]
        lo, hi = max(a.xa, b.xa), min(a.xb, b.xb)
        if lo < hi:
            a.edges[TOP].append((lo, hi, PORTAL, upper[j]))
            b.edges[BOTTOM].append((lo, hi, PORTAL, lower[i]))
        if a.xb <= b.xb:
            i += 1
        else:
            j += 1


def opening_cells(cells: tuple[Cell, ...]) -> dict[str, list[int]]:
    """For each opening, the indices of the cells it bounds (where a start on it begins)."""
    out: dict[str, list[int]] = {}
    for k, c in enumerate(cells):
        names = {c.left, c.right} | {str(p[3]) for e in c.edges for p in e if p[2] == OPENING}
        for name in sorted(n for n in names if n is not None):
            out.setdefault(name, []).append(k)
    return out
