"""Exact convex polygons in the ``(y0, u)`` plane: clip by a half-plane, area, difference.

A polygon is a tuple of vertices ``(y0, u)`` (``mpq``), counter-clockwise, without
repeats.  A half-plane is given by a linear form ``a + b*y0 + c*u`` and a sign.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from gmpy2 import mpq

__all__ = ["area", "bbox", "centroid", "clip", "edge_lines", "line_through", "subtract"]

Point = tuple[Any, Any]
Poly = tuple[Point, ...]


def area(poly: Sequence[Point]) -> Any:
    """The exact area (shoelace; positive for counter-clockwise order).

    >>> from gmpy2 import mpq
    >>> area(((mpq(0), mpq(0)), (mpq(1), mpq(0)), (mpq(0), mpq(1))))
    mpq(1,2)
    """
    n = len(poly)
    acc = mpq(0)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        acc += x1 * y2 - x2 * y1
    return acc / 2


def centroid(poly: Sequence[Point]) -> Point:
    """The average of the vertices: strictly inside a polygon of positive area."""
    n = len(poly)
    return (sum((p[0] for p in poly), mpq(0)) / n, sum((p[1] for p in poly), mpq(0)) / n)


def bbox(poly: Sequence[Point]) -> tuple[Any, Any, Any, Any]:
    ys = [p[0] for p in poly]
    us = [p[1] for p in poly]
    return min(ys), min(us), max(ys), max(us)


def clip(poly: Sequence[Point], a: Any, b: Any, c: Any, sign: int = 1) -> Poly:
    """The part of ``poly`` where ``sign * (a + b*y0 + c*u) >= 0`` (may be degenerate)."""
    vals = [sign * (a + b * y + c * u) for y, u in poly]
    if all(v >= 0 for v in vals):
        return tuple(poly)
    out: list[Point] = []
    n = len(poly)
    for i in range(n):
        p, vp = poly[i], vals[i]
        q, vq = poly[(i + 1) % n], vals[(i + 1) % n]
        if vp >= 0:
            out.append(p)
        if (vp > 0 > vq) or (vp < 0 < vq):
            t = vp / (vp - vq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return _tidy(out)


def _tidy(pts: list[Point]) -> Poly:
    """Drop repeated and collinear vertices."""
    out: list[Point] = []
    for p in pts:
        if not out or out[-1] != p:
            out.append(p)
    while len(out) > 1 and out[0] == out[-1]:
        out.pop()
    changed = True
    while changed and len(out) >= 3:
        changed = False
        for i in range(len(out)):
            p, q, r = out[i - 1], out[i], out[(i + 1) % len(out)]
            if (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) == 0:
                del out[i]
                changed = True
                break
    return tuple(out)


def line_through(p: Point, q: Point) -> tuple[Any, Any, Any]:
    """``(a, b, c)`` with ``a + b*y0 + c*u`` zero on the line pq, positive on its left.

    Normalised so that the same line always gives the same triple up to its sign
    (``|b| = 1``, or ``|c| = 1`` when ``b = 0``).
    """
    dy, du = q[0] - p[0], q[1] - p[1]
    b, c = -du, dy
    a = -(b * p[0] + c * p[1])
    k = abs(b) if b != 0 else abs(c)
    return a / k, b / k, c / k


def edge_lines(poly: Sequence[Point]) -> list[tuple[Point, Point, tuple[Any, Any, Any]]]:
    """Each edge with the form of its line, positive towards the polygon's interior."""
    n = len(poly)
    return [(poly[i], poly[(i + 1) % n], line_through(poly[i], poly[(i + 1) % n]))
            for i in range(n)]


def subtract(gap: Sequence[Point], cell: Sequence[Point]) -> list[Poly]:
    """``gap`` minus ``cell``: convex pieces of positive area with disjoint interiors."""
    pieces: list[Poly] = []
    rest: Poly = tuple(gap)
    for _p, _q, (a, b, c) in edge_lines(cell):
        outside = clip(rest, a, b, c, -1)
        if len(outside) >= 3 and area(outside) > 0:
            pieces.append(outside)
        rest = clip(rest, a, b, c, 1)
        if len(rest) < 3 or area(rest) == 0:
            break
    return pieces
