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
   ``= 0`` iff ``0`` at all (:class:`Hull`).  One flight: the element's vertex mean
   (inside it) chooses the piece hit first; then, on the whole element, its time is
   positive and its hit strictly inside the piece, or on one of its ends everywhere (a
   corner: the run stops, ``corner``); and no start of the element meets another piece
   first: the starts with ``0 < time' < time`` and the hit in that piece's closed extent
   are where four linear forms have signs, and that set is empty
   (:meth:`Hull.somewhere`, exact clipping).  So every start of the element follows
   the same pieces: a wall reflects (one bounce), an opening ends the run (``returned``
   for the start's own opening, else ``exit``).  The derived outcome, opening and bounce
   count must be the element's claims.
5. A ``claim`` (for-all / exists over ``S``: outcome words or openings' names) has the
   verdict the checked elements imply (:func:`certcheck.network.check_claim`); one that
   needs the whole domain (for-all proved, exists refuted) needs nothing undecided.

Bounded: the region's bounds (:mod:`certcheck.network`), at most :data:`MAX_ELEMENTS`
cells, edge pieces and vertices together, :data:`MAX_VERTICES` vertices a polygon, a
replay no more flights than its claimed bounces plus one, and flights times pieces
over the whole certificate at most :data:`MAX_WORK`; past a bound: ``unsupported``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certcheck.atlas import skeleton, tiling
from certcheck.network import OUTCOMES, Piece, Region, Unsupported, check_claim, rational
from certcheck.replay import Reject

__all__ = ["MAX_WORK", "NETWORK_ATLAS_FORMAT", "check_network_atlas"]

NETWORK_ATLAS_FORMAT = "pipechain-network-atlas-cert/1"
MAX_ELEMENTS = 20_001
MAX_VERTICES = 100
MAX_WORK = 1_000_000
"""Flights times pieces, over the whole certificate (past it: unsupported, and the
verdict that needed it stays unknown)."""

Point = tuple[Fraction, Fraction]


@dataclass(frozen=True, slots=True)
class Lin:
    """The linear form ``c + a*t + b*u`` in the offset ``t`` and ``u = 1/s``."""

    c: Fraction
    a: Fraction = Fraction(0)
    b: Fraction = Fraction(0)

    def __add__(self, o: Lin) -> Lin:
        return Lin(self.c + o.c, self.a + o.a, self.b + o.b)

    def __sub__(self, o: Lin) -> Lin:
        return Lin(self.c - o.c, self.a - o.a, self.b - o.b)

    def times(self, k: Fraction | int) -> Lin:
        return Lin(self.c * k, self.a * k, self.b * k)

    def at(self, p: Point) -> Fraction:
        return self.c + self.a * p[0] + self.b * p[1]


ONE, U = Lin(Fraction(1)), Lin(Fraction(0), b=Fraction(1))


class Hull:
    """An element: the open convex hull of ``pts`` (a strictly convex polygon, a segment's
    two ends or one point), on which linear forms are decided (module docstring, 4)."""

    def __init__(self, pts: list[Point]) -> None:
        self.pts = pts
        self.mid = _mean(pts)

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
        ``C``), so the mean of ``C``'s vertices decides it."""
        poly = self.pts
        for f, strict in conditions:
            vals = [f.at(p) for p in poly]
            if max(vals) < 0 or (strict and max(vals) == 0):
                return None
            poly = _clip(poly, vals)
        m = _mean(poly)
        ok = all(f.at(m) > 0 for f, strict in conditions if strict) and self._inside(m)
        return m if ok else None

    def _inside(self, m: Point) -> bool:
        """``m`` (a point of the closed hull) is in the open one."""
        pts, n = self.pts, len(self.pts)
        if n <= 2:
            return n == 1 or m not in pts
        return all(_cross(pts[i], pts[(i + 1) % n], m) > 0 for i in range(n))


def _mean(pts: list[Point]) -> Point:
    n = len(pts)
    return sum((p[0] for p in pts), Fraction(0)) / n, sum((p[1] for p in pts), Fraction(0)) / n


def _cross(o: Point, p: Point, q: Point) -> Fraction:
    return (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])


def _clip(poly: list[Point], vals: list[Fraction]) -> list[Point]:
    """The convex polygon ``poly`` (or segment, or point) where the form with these
    vertex values is ``>= 0`` (Sutherland-Hodgman, exact); not empty when some value is."""
    out: list[Point] = []
    n = len(poly)
    for i in range(n):
        p, q, fp, fq = poly[i], poly[(i + 1) % n], vals[i], vals[(i + 1) % n]
        if fp >= 0:
            out.append(p)
        if (fp < 0 < fq) or (fq < 0 < fp):
            r = fp / (fp - fq)
            out.append((p[0] + r * (q[0] - p[0]), p[1] + r * (q[1] - p[1])))
    return list(dict.fromkeys(out))


@dataclass(frozen=True, slots=True)
class Hit:
    """A flight to ``piece``'s line: its time, the hit's position along the line, and its
    gaps past the piece's low end and before its high end (module docstring, 4)."""

    piece: Piece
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

    def value(self, axis: int, f: Lin, p: Point) -> Fraction:
        """The coordinate on ``axis`` whose form is ``f``, at the start ``p``."""
        return f.at(p) / p[1] if axis == self.scaled else f.at(p)

    def nearest(self, pieces: list[Piece], p: Point) -> Piece | None:
        """The piece the flight from the start ``p`` meets first (at a positive time, in
        its closed extent), found by plain exact ray casting at ``p``."""
        at = [self.value(i, self.pos[i], p) for i in (0, 1)]
        v = [self.signs[i] / p[1] if i == self.scaled else Fraction(self.signs[i])
             for i in (0, 1)]
        best: tuple[Fraction, Piece] | None = None
        for q in pieces:
            k = 0 if q.vertical else 1
            time = (q.c - at[k]) / v[k]
            if time > 0 and (best is None or time < best[0]) and \
                    q.lo <= at[1 - k] + v[1 - k] * time <= q.hi:
                best = time, q
        return None if best is None else best[1]

    def flight(self, p: Piece) -> Hit:
        """The flight to ``p``'s line as forms (module docstring, 4)."""
        k = 0 if p.vertical else 1
        time = (self.pos[k] - self.unit(k).times(p.c)).times(-self.signs[k])
        along = self.pos[1 - k] + time.times(self.signs[1 - k])
        unit = self.unit(1 - k)
        return Hit(p, time, along, along - unit.times(p.lo), unit.times(p.hi) - along)

    def swept(self, hit: Hit, hull: Hull) -> tuple[Fraction, Fraction, Fraction, Fraction]:
        """A box ``(x0, y0, x1, y1)`` holding the flight of every start of the element up
        to ``hit``: each coordinate at the start and at the hit is linear, or linear over
        ``u > 0``, in the start, so its extremes over the element are at its vertices;
        and each flight is a segment between two points of the box."""
        k = 0 if hit.piece.vertical else 1
        xs: list[Fraction] = []
        ys: list[Fraction] = []
        for v in hull.pts:
            xs.append(self.value(0, self.pos[0], v))
            ys.append(self.value(1, self.pos[1], v))
            end = [Fraction(0), Fraction(0)]
            end[k], end[1 - k] = hit.piece.c, self.value(1 - k, hit.along, v)
            xs.append(end[0])
            ys.append(end[1])
        return min(xs), min(ys), max(xs), max(ys)

    def reflect(self, hit: Hit) -> None:
        k = 0 if hit.piece.vertical else 1
        self.pos[k], self.pos[1 - k] = self.unit(k).times(hit.piece.c), hit.along
        self.signs[k] = -self.signs[k]


def _meets(q: Piece, box: tuple[Fraction, Fraction, Fraction, Fraction]) -> bool:
    """Whether ``q``'s closed extent meets the closed box."""
    x0, y0, x1, y1 = box
    if q.vertical:
        return x0 <= q.c <= x1 and q.lo <= y1 and q.hi >= y0
    return y0 <= q.c <= y1 and q.lo <= x1 and q.hi >= x0


def check_network_atlas(cert: dict[str, Any]) -> tuple[bool, str]:
    """``(accepted, reason)`` for the certificate (module docstring)."""
    try:
        return True, _check(cert)
    except Unsupported as exc:
        return False, f"unsupported: {exc}"
    except Reject as exc:
        return False, f"rejected: {exc}"
    except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError,
            AttributeError) as exc:
        return False, f"rejected: malformed ({type(exc).__name__}: {exc})"


def _point(v: object) -> Point:
    if not isinstance(v, list) or len(v) != 2:
        raise Reject(f"a point must be [offset, u] (got {str(v)[:40]})")
    return rational(v[0]), rational(v[1])


def _check(cert: dict[str, Any]) -> str:
    if cert.get("format") != NETWORK_ATLAS_FORMAT:
        raise Reject(f"format must be {NETWORK_ATLAS_FORMAT!r}")
    region = Region(cert["network"])
    name, heading = cert["opening"], cert["heading"]
    if name not in region.openings:
        raise Reject(f"no opening named {name!r}")
    if heading not in ("up", "down"):
        raise Reject("heading must be up or down")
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
    k = 0 if normal[0] else 1   # the normal's axis, whose coordinate is s * X
    h = 1 if heading == "up" else -1

    def start() -> Path:
        pos = [ONE, ONE]
        pos[k] = U.times(right[k])
        pos[1 - k] = Lin(right[1 - k], Fraction(tangent[1 - k]))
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
                got = _replay(region, name, start(), Hull(pts), claimed[2], budget)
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
    if not isinstance(vertices, list) or len(vertices) > MAX_VERTICES:
        raise Unsupported(f"a polygon of at most {MAX_VERTICES} vertices")
    return [_point(v) for v in vertices]


def _replay(region: Region, came_in: str, path: Path, hull: Hull, claimed: int,
            budget: list[int]) -> tuple[str, str | None, int]:
    """Outcome, opening reached and bounces of every start of the element (docstring, 4):
    the vertex mean's nearest piece, then its flight as forms on the whole element, and
    no other piece first (only pieces meeting the flights' box can be)."""
    m = hull.mid
    bounces = 0
    while bounces <= claimed:
        budget[0] -= len(region.pieces)
        if budget[0] < 0:
            raise Unsupported(f"more than {MAX_WORK} flight-piece checks")
        nearest = path.nearest(region.pieces, m)
        if nearest is None:
            raise Reject("the path leaves the region")
        first = path.flight(nearest)
        hull.positive(first.time, "the flight's time")
        at_end = [g for g in (first.lo, first.hi) if g.at(m) == 0]
        if at_end and not hull.zero(at_end[0]):
            raise Reject("the path meets a piece's end on part of the element only")
        box = path.swept(first, hull)
        for q in region.pieces:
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
