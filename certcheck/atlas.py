"""An independent checker for atlas certificates (formats ``pipechain-atlas-cert/1`` and ``/2``).

``check_atlas(cert)`` reads a certificate of the atlas of ``(0, 1) x [A, B]`` (heights
``y0``, slopes ``s``; the plane is ``(y0, u)`` with ``u = 1/s``) and returns
``Result(accepted, reason)``.  Like :mod:`certcheck`, it imports nothing of the project's
solver: the chain is rebuilt from its walls (:class:`certcheck.replay.Chain`), numbers are
``fractions.Fraction``, and each trajectory is replayed by :func:`certcheck.replay.replay`
with *both* ``y0`` and ``s`` as variables.

What is checked, and why it suffices for "every start of the domain has the claimed
outcome":

1. Tiling.  Every cell is a convex polygon, counter-clockwise, with exact vertices in
   the closed rectangle ``[0, 1] x [1/B, 1/A]``; the cells (and the ``undecided``
   polygons) have pairwise disjoint interiors (a separating side, exactly), and their
   areas add up to the rectangle's, ``1/A - 1/B``.  A range end may be ``a + b*sqrt(d)``
   (:func:`certcheck.numbers.parse_number`): the side ``u = 1/B`` (or ``1/A``) and the
   vertices on it are then in ``Q(sqrt d)``, and every comparison above and below is
   decided there exactly (:class:`certcheck.numbers.Num`, by squaring); the branch forms
   stay rational, so each is still linear in ``(y0, u)``.  So the closed cells cover the closed
   rectangle, and a point of the domain not inside a cell is on a cell's side.
2. Skeleton.  Every side of every cell, where it has ``0 < y0 < 1``, is covered by the
   listed edge pieces (open segments on it) and listed vertices (points): sorted along
   the side, they alternate piece, point, piece without a gap.  So every point of the
   domain is in a cell, an edge piece or a vertex.
3. Outcomes.  Each element's steps are replayed on the whole element.  Along the unfolded
   line ``Y = y0 + u X`` every coordinate is ``m(s) + n(s)*y0`` with ``m, n`` Laurent
   polynomials in ``s``; every branch is the sign of such a form, which, multiplied by a
   power of ``s > 0``, is linear in ``(y0, u)`` (otherwise: rejected).  A linear form is
   ``> 0`` on an open convex polygon (or an open segment, or at a point) iff it is
   ``>= 0`` at every vertex (end) and not ``0`` at all of them; ``= 0`` iff it is ``0``
   at all.  So every start of the element follows the same walls to the same final
   event, and its outcome and bounce count, derived from the geometry, are the claims.
4. A ``claim`` (for-all / exists over outcomes) has the verdict the checked outcomes
   imply; ``proved`` for a for-all needs no undecided polygon.

Format ``/2`` differs from ``/1`` only in that an element's steps may be compressed
(:mod:`certcheck.steps`, expanded lazily and replayed step by step all the same).
"""

from __future__ import annotations

from fractions import Fraction
from math import lcm
from typing import Any

from certcheck.numbers import Num, parse_number, parse_rational
from certcheck.replay import Aff, Chain, Reject, replay
from certcheck.steps import steps_of

__all__ = ["ATLAS_FORMAT", "ATLAS_FORMATS", "Laurent", "check_atlas", "skeleton", "tiling"]

ATLAS_FORMAT = "pipechain-atlas-cert/2"
ATLAS_FORMATS = ("pipechain-atlas-cert/1", ATLAS_FORMAT)
"""The formats read: ``/2`` may compress steps, ``/1`` may not."""
OUTCOMES = ("exit", "returned", "corner")
Point = tuple[Any, Any]   # Fraction, or Num (a + b*sqrt(d)) beside an algebraic range end


class Laurent:
    """A Laurent polynomial in the slope ``s``: ``{exponent: coefficient}``.

    No coefficient is zero (``__init__`` drops them), so ``{}`` is 0; the operations keep
    that without filtering again, and never change a polynomial once built."""

    __slots__ = ("t",)

    def __init__(self, t: dict[int, Fraction]) -> None:
        self.t = {e: c for e, c in t.items() if c}

    @staticmethod
    def _kept(t: dict[int, Fraction]) -> Laurent:
        """``t`` itself, which has no zero coefficient."""
        out = Laurent.__new__(Laurent)
        out.t = t
        return out

    @staticmethod
    def of(x: Any) -> Laurent:
        return x if isinstance(x, Laurent) else Laurent({0: Fraction(x)})

    def __add__(self, o: Any) -> Laurent:
        o = Laurent.of(o)
        if not o.t:
            return self
        if not self.t:
            return o
        t = dict(self.t)
        for e, c in o.t.items():
            v = t.get(e)
            if v is None:
                t[e] = c
            elif v + c:
                t[e] = v + c
            else:
                del t[e]
        return Laurent._kept(t)

    __radd__ = __add__

    def __neg__(self) -> Laurent:
        return Laurent._kept({e: -c for e, c in self.t.items()})

    def __sub__(self, o: Any) -> Laurent:
        return self + (-Laurent.of(o))

    def __rsub__(self, o: Any) -> Laurent:
        return Laurent.of(o) - self

    def __mul__(self, o: Any) -> Laurent:
        o = Laurent.of(o)
        if len(o.t) == 1 or len(self.t) == 1:   # a product of non-zero terms is non-zero
            one, other = (o, self) if len(o.t) == 1 else (self, o)
            [(e, c)] = one.t.items()
            if e == 0 and c == 1:
                return other
            return Laurent._kept({e1 + e: c1 * c for e1, c1 in other.t.items()})
        t: dict[int, Fraction] = {}
        for e1, c1 in self.t.items():
            for e2, c2 in o.t.items():
                t[e1 + e2] = t.get(e1 + e2, Fraction(0)) + c1 * c2
        return Laurent(t)

    __rmul__ = __mul__

    def __truediv__(self, o: Any) -> Laurent:
        o = Laurent.of(o)
        if len(o.t) != 1:
            raise Reject("division by a sum of powers of the slope")
        [(e, c)] = o.t.items()
        return Laurent({e1 - e: c1 / c for e1, c1 in self.t.items()})

    def __rtruediv__(self, o: Any) -> Laurent:
        return Laurent.of(o) / self

    def constant(self) -> Fraction | None:
        """The value, if it does not depend on ``s``."""
        if not self.t:
            return Fraction(0)
        return self.t[0] if set(self.t) == {0} else None

    def sign(self) -> int:
        """Only a constant has a sign here (the replay asks it of constants)."""
        c = self.constant()
        if c is None:
            raise Reject("the sign of a form in the slope asked outside a domain")
        return (c > 0) - (c < 0)

    def __eq__(self, o: object) -> bool:
        if isinstance(o, (int, Fraction, Laurent)):
            return (self - o).t == {}
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(sorted(self.t.items())))


class Hull:
    """A cell, an edge piece or a vertex: the open convex hull of ``pts`` in ``(y0, u)``.

    The replay's ``Domain``: ``y0`` is the variable form, and :meth:`sign` decides a
    form on the whole element from its values at the vertices (module docstring, 3)."""

    def __init__(self, pts: list[Point]) -> None:
        self.pts = pts
        self.point = False
        self.ints = _on_one_denominator(pts)

    def y0(self) -> Aff:
        return Aff(Laurent({}), Laurent({0: Fraction(1)}))

    def linear(self, f: Aff, what: str) -> tuple[Fraction, Fraction, Fraction]:
        """``(a, b, c)`` with ``f * s**k = a + b*y0 + c*u`` for some ``k``."""
        m, n = Laurent.of(f.m), Laurent.of(f.n)
        es = set(m.t) | set(n.t)
        if not es:
            return Fraction(0), Fraction(0), Fraction(0)
        top = max(es)   # multiply by s**-top: exponents become <= 0
        if any(e != top for e in n.t) or any(e not in (top, top - 1) for e in m.t):
            raise Reject(f"{what}: the form is not linear in (y0, 1/s)")
        return m.t.get(top, Fraction(0)), n.t.get(top, Fraction(0)), m.t.get(top - 1,
                                                                            Fraction(0))

    def sign(self, f: Aff, want: str, what: str) -> None:
        a, b, c = self.linear(f, what)
        vals = _values(a, b, c, self.ints) if self.ints is not None and all(
            type(x) is Fraction for x in (a, b, c)) else [a + b * y + c * u for y, u in self.pts]
        if want == "=":
            ok = all(v == 0 for v in vals)
        elif want == ">=":
            ok = all(v >= 0 for v in vals)
        else:
            ok = all(v >= 0 for v in vals) and any(v > 0 for v in vals)
        if not ok:
            raise Reject(f"{what}: need {want} 0")


def _on_one_denominator(pts: list[Point]) -> tuple[int, list[tuple[int, int]]] | None:
    """Rational points as ``(D, [(Y, U), ...])`` with ``(y0, u) = (Y/D, U/D)``, ``D > 0``;
    None when a coordinate is not a Fraction (a vertex on an algebraic range end)."""
    if not all(type(x) is Fraction for p in pts for x in p):
        return None
    d = 1
    for p in pts:
        for x in p:
            d = lcm(d, x.denominator)
    return d, [(y.numerator * (d // y.denominator), u.numerator * (d // u.denominator))
               for y, u in pts]


def _values(a: Fraction, b: Fraction, c: Fraction,
            ints: tuple[int, list[tuple[int, int]]]) -> list[int]:
    """``a + b*y0 + c*u`` at each point, times one positive integer: the same signs.

    With ``(y0, u) = (Y/D, U/D)`` and ``m`` the lcm of the denominators of ``a, b, c``,
    ``m*D*(a + b*y0 + c*u) = (m*a)*D + (m*b)*Y + (m*c)*U``, all integers."""
    d, pts = ints
    m = lcm(a.denominator, b.denominator, c.denominator)
    ka = a.numerator * (m // a.denominator) * d
    kb, kc = b.numerator * (m // b.denominator), c.numerator * (m // c.denominator)
    return [ka + kb * y + kc * u for y, u in pts]


def _const_of(x: Any) -> Any:
    """What the replay's ``Aff.const`` sees: a constant form is its value."""
    if isinstance(x, Laurent):
        return x.constant()
    return x


def _point(p: Any) -> Point:
    return parse_number(p[0]), parse_number(p[1])


def _cross(o: Point, p: Point, q: Point) -> Fraction:
    return (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])


def _area(poly: list[Point]) -> Fraction:
    n = len(poly)
    return sum((poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1]
                for i in range(n)), Fraction(0)) / 2


def _convex(poly: list[Point], what: str) -> None:
    n = len(poly)
    if n < 3 or len(set(poly)) != n:
        raise Reject(f"{what}: fewer than three distinct vertices")
    for i in range(n):
        if _cross(poly[i], poly[(i + 1) % n], poly[(i + 2) % n]) <= 0:
            raise Reject(f"{what}: not a strictly convex counter-clockwise polygon")


def _separated(p: list[Point], q: list[Point]) -> bool:
    """Some side of ``p`` or ``q`` has the other polygon in its closed outer half-plane."""
    for a, b in ((p, q), (q, p)):
        n = len(a)
        for i in range(n):
            o, d = a[i], a[(i + 1) % n]
            if all(_cross(o, d, v) <= 0 for v in b):
                return True
    return False


def _separated_on_integers(p: tuple[int, list[tuple[int, int]]],
                           q: tuple[int, list[tuple[int, int]]]) -> bool:
    """:func:`_separated` for polygons on one denominator each (:func:`_on_one_denominator`).

    For a side ``o, d`` of a polygon on ``Da`` and a vertex ``v`` of one on ``Db``,
    ``Da*Da*Db * _cross(o, d, v) = Dx*(vY*Da - oY*Db) - Dy*(vX*Da - oX*Db)`` with
    ``(Dx, Dy) = (dX - oX, dY - oY)``: the same sign, on integers."""
    for (da, a), (db, b) in ((p, q), (q, p)):
        n = len(a)
        for i in range(n):
            (ox, oy), (dx, dy) = a[i], a[(i + 1) % n]
            dx, dy, ox, oy = dx - ox, dy - oy, ox * db, oy * db
            if all(dx * (vy * da - oy) - dy * (vx * da - ox) <= 0 for vx, vy in b):
                return True
    return False


def tiling(polys: list[list[Point]], u_lo: Any, u_hi: Any, width: Any = 1) -> None:
    """Module docstring, 1, on ``[0, width] x [u_lo, u_hi]`` (a network atlas's first
    coordinate is the offset on an opening of size ``width``)."""
    for j, poly in enumerate(polys):
        _convex(poly, f"polygon {j}")
        if any(not (0 <= y <= width and u_lo <= u <= u_hi) for y, u in poly):
            raise Reject(f"polygon {j} leaves the rectangle")
    total = sum((_area(p) for p in polys), Fraction(0))
    if total != width * (u_hi - u_lo):
        raise Reject(f"the areas add up to {total}, not {width * (u_hi - u_lo)}")
    boxes = [(min(y for y, _ in p), min(u for _, u in p), max(y for y, _ in p),
              max(u for _, u in p)) for p in polys]
    ints = [_on_one_denominator(p) for p in polys]
    order = sorted(range(len(polys)), key=lambda j: boxes[j][0])
    for x, i in enumerate(order):   # sweep over y0: only overlapping boxes are tested
        for j in order[x + 1:]:
            if boxes[j][0] >= boxes[i][2]:
                break
            if boxes[j][1] >= boxes[i][3] or boxes[i][1] >= boxes[j][3]:
                continue
            pi, pj = ints[i], ints[j]
            apart = (_separated_on_integers(pi, pj) if pi is not None and pj is not None
                     else _separated(polys[i], polys[j]))
            if not apart:
                raise Reject(f"polygons {i} and {j} overlap")


def _line(p: Point, q: Point) -> tuple[Any, Any, Any]:
    """The line through ``p != q`` as ``(A, B, C)``, ``A*y0 + B*u + C = 0``, scaled so that
    its first non-zero coefficient of ``(A, B)`` is 1: equal lines, equal triples."""
    a, b = q[1] - p[1], p[0] - q[0]
    c = -(a * p[0] + b * p[1])
    return (Fraction(1), b / a, c / a) if a != 0 else (Fraction(0), Fraction(1), c / b)


def skeleton(cells: list[list[Point]], pieces: list[tuple[Point, Point]],
             points: set[Point], width: Any = 1) -> None:
    """Module docstring, 2: every cell side in ``0 < y0 < width`` is pieces and points.

    The pieces on a side's line are looked up by the line (:func:`_line`): a piece with
    two distinct ends lies on the line of ``p, q`` exactly when its own line is that line;
    a piece whose ends coincide lies on every line through its point, so those are tested
    against every side, by the cross products, as before."""
    by_line: dict[tuple[Any, Any, Any], list[tuple[Point, Point]]] = {}
    dots = []
    for a, b in pieces:
        if a == b:
            dots.append((a, b))
        else:
            by_line.setdefault(_line(a, b), []).append((a, b))
    for j, poly in enumerate(cells):
        n = len(poly)
        for i in range(n):
            p, q = poly[i], poly[(i + 1) % n]
            if p[0] == q[0] and p[0] in (0, width):
                continue   # a side on y0 = 0 or width is outside the domain

            def t_of(v: Point, p: Point = p, q: Point = q) -> Fraction:
                k = 0 if p[0] != q[0] else 1
                return (v[k] - p[k]) / (q[k] - p[k])

            on = []
            for a, b in by_line.get(_line(p, q), []) + [
                    d for d in dots if _cross(p, q, d[0]) == 0]:
                ta, tb = sorted((t_of(a), t_of(b)))
                if ta < 1 and tb > 0:
                    on.append((ta, tb))
            on.sort()
            at = Fraction(0)
            for ta, tb in on:
                if ta < at:
                    raise Reject(f"cell {j}: edge pieces overlap on a side")
                v = (p[0] + ta * (q[0] - p[0]), p[1] + ta * (q[1] - p[1]))
                if ta > at or (ta > 0 and v not in points and 0 < v[0] < width):
                    raise Reject(f"cell {j}: a side has a gap at {v}")
                at = tb
            if at < 1:
                raise Reject(f"cell {j}: a side is not covered by edge pieces")
            for v in (p, q):
                if 0 < v[0] < width and v not in points:
                    raise Reject(f"cell {j}: its vertex {v} is not listed")


def _replayed(ch: Chain, heading: str, entry: dict[str, Any], dom: Hull, what: str,
              compressed: bool) -> str:
    outcome = entry["outcome"]
    if outcome not in OUTCOMES:
        raise Reject(f"{what}: outcome {outcome!r} cannot be checked")
    s = Laurent({1: Fraction(1)})
    try:
        got = replay(ch, s, heading, dom,  # type: ignore[arg-type]
                     steps_of(entry["steps"], compressed=compressed))
    except Reject as exc:
        raise Reject(f"{what}: {exc}") from None
    if got != (outcome, entry["bounces"]):
        raise Reject(f"{what}: replay gives {got}, claimed {(outcome, entry['bounces'])}")
    return str(outcome)


def check_atlas(cert: dict[str, Any]) -> Any:
    """Accept the atlas certificate, or say why not (module docstring)."""
    from certcheck import Result

    try:
        return Result(True, _check(cert))
    except Reject as exc:
        return Result(False, f"rejected: {exc}")
    except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError,
            AttributeError) as exc:
        return Result(False, f"rejected: malformed ({type(exc).__name__}: {exc})")


def _check(cert: dict[str, Any]) -> str:
    if cert.get("format") not in ATLAS_FORMATS:
        raise Reject(f"format must be one of {ATLAS_FORMATS!r}")
    compressed = cert["format"] != ATLAS_FORMATS[0]
    chain = cert["chain"]
    ch = Chain([parse_rational(x) for x in chain["lengths"]], list(chain.get("turns", [])),
               chain.get("exit", "end"))
    heading = cert["heading"]
    if heading not in ("up", "down"):
        raise Reject("heading must be up or down")
    a, b = (parse_number(x) for x in cert["slopes"])
    if not 0 < a < b:
        raise Reject("slopes must be 0 < A < B")
    radicands = {x.d for x in (a, b) if isinstance(x, Num)}
    if len(radicands) > 1:
        raise Reject("the slope range's ends must lie in one field Q(sqrt d)")
    u_lo, u_hi = 1 / b, 1 / a
    cells = [[_point(v) for v in c["vertices"]] for c in cert["cells"]]
    undecided = [[_point(v) for v in g] for g in cert.get("undecided", [])]
    tiling(cells + undecided, u_lo, u_hi)
    pieces = [(_point(e["from"]), _point(e["to"])) for e in cert["edges"]]
    points = {_point(v["point"]) for v in cert["vertices"]}
    if not undecided:
        skeleton(cells, pieces, points)
    seen: list[str] = []
    for j, (c, poly) in enumerate(zip(cert["cells"], cells, strict=True)):
        seen.append(_replayed(ch, heading, c, Hull(poly), f"cell {j}", compressed))
    for j, (e, seg) in enumerate(zip(cert["edges"], pieces, strict=True)):
        seen.append(_replayed(ch, heading, e, Hull(list(seg)), f"edge piece {j}", compressed))
    for j, v in enumerate(cert["vertices"]):
        p = _point(v["point"])
        if not 0 < p[0] < 1 or not u_lo <= p[1] <= u_hi:
            raise Reject(f"vertex {j} is outside the domain")
        seen.append(_replayed(ch, heading, v, Hull([p]), f"vertex {j}", compressed))
    if "claim" in cert:
        claim = cert["claim"]
        inside = [o in claim["outcomes"] for o in seen]
        if claim["quantifier"] == "for-all":
            verdict = "refuted" if not all(inside) else (
                "proved" if not undecided else "unknown")
        elif claim["quantifier"] == "exists":
            verdict = "proved" if any(inside) else ("refuted" if not undecided else "unknown")
        else:
            raise Reject("claim: quantifier must be for-all or exists")
        if claim["verdict"] != verdict:
            raise Reject(f"claim: the checked outcomes give {verdict}, not {claim['verdict']}")
    rng = f"[{cert['slopes'][0]}, {cert['slopes'][1]}]"
    return (f"{len(cells)} cells, {len(pieces)} edge pieces and {len(points)} vertices "
            f"checked on (0,1) x {rng}" + (f"; {len(undecided)} undecided polygons"
                                          if undecided else ""))
