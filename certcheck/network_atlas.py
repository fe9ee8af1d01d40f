"""An independent checker for network atlases (format ``pipechain-network-atlas-cert/1``).

``check_network_atlas(cert)`` reads the certificate of the atlas of one opening's starts
over ``(0, L) x [1/B, 1/A]`` in ``(t, u)`` (``t`` the offset on the opening, ``u = 1/s``
for the slope ``s`` in ``[A, B]``, rational ends) and returns ``(accepted, reason)``.
Like :mod:`certcheck` it imports nothing of the project: the region is rebuilt from the
certificate's own rectangles and openings (:class:`certcheck.network.Region`), numbers
are ``fractions.Fraction``, and every trajectory is replayed here from the geometry,
with no step read from the certificate.

What is checked, and why it suffices for "every start ``(t, s)`` of the domain has the
outcome, opening and bounce count of the element it lies in":

1. Region.  As for a partition (:mod:`certcheck.network`, 1): boundary pieces, each a
   maximal wall or opening segment whose interior holds no corner and whose ends are
   corners.
2. Tiling.  The cells are strictly convex counter-clockwise polygons with exact
   vertices in the closed rectangle ``[0, L] x [1/B, 1/A]``; with the ``undecided``
   polygons they have pairwise disjoint interiors and their areas add up to
   ``L * (1/A - 1/B)`` (:func:`certcheck.atlas.tiling`).  So the closed cells cover the
   rectangle.
3. Skeleton.  With nothing undecided, every side of every cell, where it has
   ``0 < t < L``, is covered by the listed edge pieces (open segments) and vertices
   (points), alternating without a gap (:func:`certcheck.atlas.skeleton`).  So every
   start of the domain lies in a cell, an edge piece or a vertex.
4. Replay.  An element (open polygon, open segment or point) is replayed with ``t`` and
   ``u`` both variables.  The start is ``right_end + t*tangent`` with velocity
   ``s*inward + heading*tangent`` (as in :mod:`certcheck.network`, 3).  Reflections
   only flip a component's sign, so the velocity stays ``(±s, ±1)`` on the opening's
   (normal, tangent) axes.  Write the normal-axis coordinate as ``s*X`` and the other as
   ``Y``: at the start ``X = c*u`` and ``Y = c' ± t``, both linear in ``(t, u)``.  The
   time to the line ``normal = c`` is ``±(c*u - X)``, to the line ``tangent = c`` it is
   ``±(c - Y)``: linear forms (:class:`Lin`); the flight moves ``X`` and ``Y`` by
   ``±time``, so they stay linear.  A hit's position against a piece's end ``e`` is
   ``Y - e`` or ``s*(X - e*u)``, with the sign of a linear form.  So every branch is a
   sign of a linear form in ``(t, u)``; such a form is ``> 0`` on an open convex polygon
   (segment, point) iff it is ``>= 0`` at every vertex and not ``0`` at all of them,
   ``= 0`` iff ``0`` at all (:class:`Hull`).  One flight: a point inside the element
   (a positive combination of its vertices) chooses the piece hit first; then, on the
   whole element, its time is positive and its hit strictly inside the piece, or on one
   of its ends everywhere (a corner: the run stops, ``corner``); and no start of the
   element meets another piece first: the starts with ``0 < time' < time`` and the hit
   in that piece's closed extent are where four linear forms have signs, and that set is
   empty
   (:meth:`Hull.somewhere`, exact clipping; only pieces meeting a box that holds every
   start's flight can be, :meth:`Path.swept`).  So every start of the element follows
   the same pieces: a wall reflects (one bounce), an opening ends the run (``returned``
   for the start's own opening, else ``exit``).  The derived outcome, opening and bounce
   count must be the element's claims.
5. A ``claim`` (for-all / exists over ``S``: outcome words or openings' names) has the
   verdict the checked elements imply (:func:`certcheck.network.check_claim`); one that
   needs the whole domain (for-all proved, exists refuted) needs nothing undecided.

The numbers are integers: the geometry is scaled by the lcm of its denominators (a
positive factor, which keeps every sign) and a point ``(t, u)`` is a triple
``(T, V, D)`` with ``t = T/D``, ``u = V/D`` (:data:`Hom`), so a form's value at it is an
integer over ``D > 0``; the tiling and the skeleton are checked on the certificate's
``Fraction`` points, as for a chain's atlas.

Bounded: the region's bounds (:mod:`certcheck.network`), at most :data:`MAX_ELEMENTS`
cells, edge pieces and vertices together, :data:`MAX_VERTICES` vertices a polygon, a
replay no more flights than its claimed bounces plus one, and flights times pieces
over the whole certificate at most :data:`MAX_WORK`; past a bound: ``unsupported``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd, lcm
from typing import Any, NamedTuple

from certcheck.atlas import skeleton, tiling
from certcheck.network import (
    OUTCOMES,
    Unsupported,
    answer,
    check_claim,
    rational,
    read_start,
)
from certcheck.replay import Reject

__all__ = ["MAX_WORK", "NETWORK_ATLAS_FORMAT", "check_network_atlas"]

NETWORK_ATLAS_FORMAT = "pipechain-network-atlas-cert/1"
MAX_ELEMENTS = 20_001
MAX_VERTICES = 100
MAX_WORK = 1_000_000
"""Flights times pieces, over the whole certificate (past it: unsupported, and the
verdict that needed it stays unknown)."""

Point = tuple[Fraction, Fraction]
Hom = tuple[int, int, int]
"""A point ``(T/D, V/D)`` of the ``(t, u)`` plane as integers ``(T, V, D)``, ``D > 0``,
lowest terms: every number of the replay is then an integer (the geometry is scaled by
the lcm of its denominators), which is what makes it fast."""


def hom(p: Point) -> Hom:
    d = p[0].denominator * p[1].denominator // gcd(p[0].denominator, p[1].denominator)
    return _lowest(p[0].numerator * (d // p[0].denominator),
                   p[1].numerator * (d // p[1].denominator), d)


def _lowest(t: int, v: int, d: int) -> Hom:
    g = gcd(t, v, d)
    return t // g, v // g, d // g


def point_of(p: Hom) -> Point:
    return Fraction(p[0], p[2]), Fraction(p[1], p[2])


class Lin:
    """The linear form ``c + a*t + b*u`` in the offset ``t`` and ``u = 1/s``, integer
    coefficients (the geometry scaled by a positive integer: signs do not change)."""

    __slots__ = ("a", "b", "c")

    def __init__(self, c: int, a: int = 0, b: int = 0) -> None:
        self.c, self.a, self.b = c, a, b

    def __repr__(self) -> str:
        return f"Lin({self.c}, {self.a}, {self.b})"

    def __add__(self, o: Lin) -> Lin:
        return Lin(self.c + o.c, self.a + o.a, self.b + o.b)

    def __sub__(self, o: Lin) -> Lin:
        return Lin(self.c - o.c, self.a - o.a, self.b - o.b)

    def times(self, k: int) -> Lin:
        return Lin(self.c * k, self.a * k, self.b * k)

    def at(self, p: Hom) -> int:
        """``D`` times the value at ``p``: its sign is the value's."""
        return self.c * p[2] + self.a * p[0] + self.b * p[1]


ONE, U = Lin(1), Lin(0, b=1)


class Hull:
    """An element: the open convex hull of ``pts`` (a strictly convex polygon, a segment's
    two ends or one point), on which linear forms are decided (module docstring, 4).
    ``mid``, the sum of the vertices as integer triples, is a positive combination of
    them, so a point inside."""

    def __init__(self, pts: list[Point]) -> None:
        self.pts = [hom(p) for p in pts]
        self.mid = _lowest(*(sum(p[i] for p in self.pts) for i in range(3)))

    def positive(self, f: Lin, what: str) -> None:
        vals = [f.at(p) for p in self.pts]
        if min(vals) < 0 or max(vals) == 0:
            raise Reject(f"{what}: need > 0")

    def zero(self, f: Lin) -> bool:
        return all(f.at(p) == 0 for p in self.pts)

    def somewhere(self, conditions: list[tuple[Lin, bool]]) -> Point | None:
        """A point of the element with ``f > 0`` (strict) or ``f >= 0`` for every
        condition, or None if there is none.  Clip the closed hull by the closed
        half-planes to ``C``; if that set ``S`` of the open element is not empty, it holds
        the relative interior of ``C`` (a form ``>= 0`` on ``C`` and ``0`` inside it is
        ``0`` on all of ``C``; a face of the hull meeting the inside of ``C`` holds all of
        ``C``), so one point inside ``C`` (the sum of its vertices) decides it."""
        poly = self.pts
        for f, strict in conditions:
            vals = [f.at(p) for p in poly]
            if max(vals) < 0 or (strict and max(vals) == 0):
                return None
            poly = _clip(poly, vals)
        m = _lowest(*(sum(p[i] for p in poly) for i in range(3)))
        ok = all(f.at(m) > 0 for f, strict in conditions if strict) and self._inside(m)
        return point_of(m) if ok else None

    def _inside(self, m: Hom) -> bool:
        """``m`` (a point of the closed hull) is in the open one."""
        pts, n = self.pts, len(self.pts)
        if n <= 2:
            return n == 1 or m not in pts
        return all(_orientation(pts[i], pts[(i + 1) % n], m) > 0 for i in range(n))


def _orientation(a: Hom, b: Hom, c: Hom) -> int:
    """The sign of the turn ``a -> b -> c`` (the determinant of the three triples, whose
    ``D``s are positive)."""
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))


def _clip(poly: list[Hom], vals: list[int]) -> list[Hom]:
    """The convex polygon ``poly`` (or segment, or point) where the form with these
    vertex values is ``>= 0`` (Sutherland-Hodgman, exact); not empty when some value is.
    Where the values ``fp``, ``fq`` of an edge's ends have opposite signs, the form is
    ``0`` at ``|fp|*q + |fq|*p`` (as triples)."""
    out: list[Hom] = []
    n = len(poly)
    for i in range(n):
        p, q, fp, fq = poly[i], poly[(i + 1) % n], vals[i], vals[(i + 1) % n]
        if fp >= 0:
            out.append(p)
        if (fp < 0 < fq) or (fq < 0 < fp):
            out.append(_lowest(*(abs(fp) * q[k] + abs(fq) * p[k] for k in range(3))))
    return list(dict.fromkeys(out))


class Wall(NamedTuple):
    """A boundary piece (:class:`certcheck.network.Piece`) with its numbers scaled to
    integers."""

    vertical: bool
    c: int
    lo: int
    hi: int
    label: str | None


@dataclass(frozen=True, slots=True)
class Hit:
    """A flight to ``piece``'s line: its time, the hit's position along the line, and its
    gaps past the piece's low end and before its high end (module docstring, 4)."""

    piece: Wall
    time: Lin
    along: Lin
    lo: Lin
    hi: Lin


class Path:
    """A start's state: the coordinates ``(X or Y, ...)`` by axis (x, y), the axis
    ``scaled`` by ``s`` (the opening's normal axis), and the velocity's signs."""

    def __init__(self, pos: list[Lin], signs: list[int], scaled: int) -> None:
        self.pos, self.signs, self.scaled = pos, signs, scaled

    def unit(self, axis: int) -> Lin:
        """A constant ``c`` on ``axis`` is ``c * unit``: ``s*(c*u)`` or ``c``."""
        return U if axis == self.scaled else ONE

    def nearest(self, walls: list[Wall], p: Hom) -> Wall | None:
        """The piece the flight from the start ``p`` meets first (at a positive time, in
        its closed extent), by exact ray casting at ``p``: the forms of :meth:`flight`
        at ``p``, inlined (``w``: what a constant on an axis is at ``p``)."""
        at = [self.pos[0].at(p), self.pos[1].at(p)]
        w = [p[1] if i == self.scaled else p[2] for i in (0, 1)]
        best: tuple[int, Wall] | None = None
        for q in walls:
            k = 0 if q.vertical else 1
            time = -self.signs[k] * (at[k] - q.c * w[k])
            if time > 0 and (best is None or time < best[0]):
                along = at[1 - k] + self.signs[1 - k] * time
                if q.lo * w[1 - k] <= along <= q.hi * w[1 - k]:
                    best = time, q
        return None if best is None else best[1]

    def flight(self, p: Wall) -> Hit:
        """The flight to ``p``'s line as forms (module docstring, 4)."""
        k = 0 if p.vertical else 1
        time = (self.pos[k] - self.unit(k).times(p.c)).times(-self.signs[k])
        along = self.pos[1 - k] + time.times(self.signs[1 - k])
        unit = self.unit(1 - k)
        return Hit(p, time, along, along - unit.times(p.lo), unit.times(p.hi) - along)

    def swept(self, hit: Hit, hull: Hull) -> tuple[int, int, int, int]:
        """A box ``(x0, y0, x1, y1)`` holding the flight of every start of the element up
        to ``hit``: each coordinate at the start and at the hit is linear, or linear over
        ``u > 0``, in the start, so its extremes over the element are at its vertices
        (rounded outwards to integers here); and each flight is a segment between two
        points of the box."""
        k = 0 if hit.piece.vertical else 1
        ends: list[list[int]] = [[], []]
        ends[k].append(hit.piece.c)   # every hit is on the line
        for axis, f in ((0, self.pos[0]), (1, self.pos[1]), (1 - k, hit.along)):
            for p in hull.pts:
                n, d = f.at(p), p[1] if axis == self.scaled else p[2]
                ends[axis] += [n // d, -(-n // d)]
        return min(ends[0]), min(ends[1]), max(ends[0]), max(ends[1])

    def reflect(self, hit: Hit) -> None:
        k = 0 if hit.piece.vertical else 1
        self.pos[k], self.pos[1 - k] = self.unit(k).times(hit.piece.c), hit.along
        self.signs[k] = -self.signs[k]


def _meets(q: Wall, box: tuple[int, int, int, int]) -> bool:
    """Whether ``q``'s closed extent meets the closed box."""
    x0, y0, x1, y1 = box
    if q.vertical:
        return x0 <= q.c <= x1 and q.lo <= y1 and q.hi >= y0
    return y0 <= q.c <= y1 and q.lo <= x1 and q.hi >= x0


def check_network_atlas(cert: dict[str, Any]) -> tuple[bool, str]:
    """``(accepted, reason)`` for the certificate (module docstring)."""
    return answer(_check, cert)


def _point(v: object) -> Point:
    if not isinstance(v, list) or len(v) != 2:
        raise Reject(f"a point must be [offset, u] (got {str(v)[:40]})")
    return rational(v[0]), rational(v[1])


def _check(cert: dict[str, Any]) -> str:
    region, name, heading = read_start(cert, NETWORK_ATLAS_FORMAT)
    a, b = (rational(x) for x in cert["slopes"])
    if not 0 < a < b:
        raise Reject("slopes must be 0 < A < B")
    u_lo, u_hi = 1 / b, 1 / a
    cells, edges, vertices = cert["cells"], cert["edges"], cert["vertices"]
    undecided_json = cert.get("undecided", [])
    if any(not isinstance(x, list) for x in (cells, edges, vertices, undecided_json)) or \
            len(cells) + len(edges) + len(vertices) + len(undecided_json) > MAX_ELEMENTS:
        raise Unsupported(f"at most {MAX_ELEMENTS} cells, edge pieces and vertices in lists")
    polys = [_polygon(c["vertices"]) for c in cells]
    undecided = [_polygon(g) for g in undecided_json]
    right, tangent, normal, size = region.frame(name)
    tiling(polys + undecided, u_lo, u_hi, size)
    segments = [(_point(e["from"]), _point(e["to"])) for e in edges]
    points = [_point(v["point"]) for v in vertices]
    for j, (p, q) in enumerate(segments):
        if p == q or not 0 < p[0] + q[0] < 2 * size or not all(
                0 <= x <= size and u_lo <= u <= u_hi for x, u in (p, q)):
            raise Reject(f"edge piece {j} is not a segment of the domain")
    for j, (x, u) in enumerate(points):
        if not (0 < x < size and u_lo <= u <= u_hi):
            raise Reject(f"vertex {j} is outside the domain")
    if not undecided:
        skeleton(polys, segments, set(points), size)
    # every coordinate of the region times g is an integer: so are the forms' coefficients
    g = lcm(*(x.denominator for x in (*region.xs, *region.ys)))
    walls = [Wall(p.vertical, int(p.c * g), int(p.lo * g), int(p.hi * g), p.label)
             for p in region.pieces]
    k = 0 if normal[0] else 1   # the normal's axis, whose coordinate is s * X
    h = 1 if heading == "up" else -1

    def start() -> Path:
        pos = [ONE, ONE]
        pos[k] = U.times(int(right[k] * g))
        pos[1 - k] = Lin(int(right[1 - k] * g), tangent[1 - k] * g)
        signs = [0, 0]
        signs[k], signs[1 - k] = normal[k], h * tangent[1 - k]
        return Path(pos, signs, k)

    budget = [MAX_WORK]
    reached: list[tuple[str, str | None]] = []
    for kind, entries, hulls in (("cell", cells, polys), ("edge piece", edges,
                                                          [list(s) for s in segments]),
                                 ("vertex", vertices, [[p] for p in points])):
        for j, (entry, pts) in enumerate(zip(entries, hulls, strict=True)):
            claimed = (entry["outcome"], entry.get("opening"), entry["bounces"])
            if claimed[0] not in OUTCOMES:
                raise Reject(f"{kind} {j}: outcome {claimed[0]!r} cannot be checked")
            if not isinstance(claimed[2], int) or isinstance(claimed[2], bool) or \
                    claimed[2] < 0:
                raise Reject(f"{kind} {j}: bounces must be a non-negative integer")
            try:
                got = _replay(walls, name, start(), Hull(pts), claimed[2], budget)
            except Reject as exc:
                raise Reject(f"{kind} {j}: {exc}") from None
            if got != claimed:
                raise Reject(f"{kind} {j}: replay gives {got}, claimed {claimed}")
            reached.append((claimed[0], claimed[1]))
    if "claim" in cert:
        check_claim(cert["claim"], reached, set(region.openings), bool(undecided))
    return (f"{len(cells)} cells, {len(edges)} edge pieces and {len(vertices)} vertices "
            f"checked on (0, {size}) x [{u_lo}, {u_hi}] in (offset, 1/s)"
            + (f"; {len(undecided)} undecided polygons" if undecided else "")
            + f" ({MAX_WORK - budget[0]} flight-piece checks)")


def _polygon(vertices: object) -> list[Point]:
    if not isinstance(vertices, list):
        raise Reject("a polygon must be a list of points")
    if len(vertices) > MAX_VERTICES:
        raise Unsupported(f"a polygon of at most {MAX_VERTICES} vertices")
    return [_point(v) for v in vertices]


def _replay(walls: list[Wall], came_in: str, path: Path, hull: Hull, claimed: int,
            budget: list[int]) -> tuple[str, str | None, int]:
    """Outcome, opening reached and bounces of every start of the element (docstring, 4):
    the nearest piece from the element's inner point, then its flight as forms on the
    whole element, and no other piece first (only pieces meeting the flights' box can
    be)."""
    m = hull.mid
    bounces = 0
    while bounces <= claimed:
        budget[0] -= len(walls)
        if budget[0] < 0:
            raise Unsupported(f"more than {MAX_WORK} flight-piece checks")
        nearest = path.nearest(walls, m)
        if nearest is None:
            raise Reject("the path leaves the region")
        first = path.flight(nearest)
        hull.positive(first.time, "the flight's time")
        at_end = [f for f in (first.lo, first.hi) if f.at(m) == 0]
        if at_end and not hull.zero(at_end[0]):
            raise Reject("the path meets a piece's end on part of the element only")
        box = path.swept(first, hull)
        for q in walls:
            if q is nearest or not _meets(q, box):
                continue
            other = path.flight(q)
            if hull.somewhere([(other.time, True), (first.time - other.time, True),
                               (other.lo, False), (other.hi, False)]) is not None:
                raise Reject("the flight meets another piece first, for some start")
        if at_end:
            return "corner", None, bounces
        hull.positive(first.lo, "the hit after the piece's start")
        hull.positive(first.hi, "the hit before the piece's end")
        label = nearest.label
        if label is not None:
            return ("returned" if label == came_in else "exit"), label, bounces
        bounces += 1
        path.reflect(first)
    raise Reject(f"more than the claimed {claimed} bounces")
