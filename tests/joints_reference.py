"""A brute-force reference for chains with circular joints: bounce by bounce.

It intersects the ray with every boundary piece (axis-parallel wall segments, quarter
arcs of the joints), takes the nearest hit, and reflects.  Numbers are exact
``Fraction`` s while the robot has met only straight walls (so corner hits and landings
on wall ends are decided exactly), then ``arb`` balls; every comparison of balls must be
certain, else the whole run is repeated at twice the precision, up to ``max_prec`` bits,
and the answer is ``undecided``.  It shares only the square chain's vertex ring and
frames with the engine (no unfolding, no annulus formula, no angles).

A free start (``free=(point, velocity)``, rationals) is run from its point; while the
numbers are exact, each bounce's state is recorded and the first repeat answers
``trapped`` with the bounces of one period.  A free start still running after
``max_bounces`` answers ``running``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from flint import arb, ctx, fmpq

from tests.reference import Surd


class _Unsure(Exception):
    pass


def _b(x: Any) -> arb:
    if isinstance(x, arb):
        return x
    if isinstance(x, Surd):
        return _b(x.a) + _b(x.b) * arb(x.d).sqrt()
    x = _F(x)
    return arb(fmpq(x.numerator, x.denominator))


def _F(x: Any) -> Fraction:
    return Fraction(int(x.numerator), int(x.denominator))


def _exact(*xs: Any) -> bool:
    return not any(isinstance(x, arb) for x in xs)


def _sign(x: Any) -> int:
    if isinstance(x, Surd):
        return x.sign()
    if isinstance(x, arb):
        if x > 0:
            return 1
        if x < 0:
            return -1
        raise _Unsure
    return (x > 0) - (x < 0)


@dataclass(frozen=True)
class Boundary:
    lines: list[tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction], str | None]]
    arcs: list[tuple[tuple[Fraction, Fraction], Fraction, tuple, tuple]]
    vertices: frozenset
    tangents: frozenset


def boundary(chain: Any, radii: list[Fraction | None]) -> Boundary:
    """The walls of a chain with joints, from the square chain's vertex ring."""
    def g(i: int, u: Any, w: Any) -> tuple[Fraction, Fraction]:
        f = chain.frames[i]
        (ox, oy), (ux, uy), (wx, wy) = f.origin, f.e_u, f.e_w
        return (_F(ox) + u * ux + w * wx, _F(oy) + u * uy + w * wy)

    replace: dict[tuple, tuple] = {}
    arcs = []
    tangents = set()
    for i, r in enumerate(radii):
        if r is None:
            continue
        r = _F(r)
        length = _F(chain.lengths[i])
        c0 = length - 1 - r
        s = 1 if chain.turns[i] == "left" else 0
        centre = g(i, c0, 1 + r) if s else g(i, c0, -r)
        # outer walls: w = 0 on both sides of a left turn, w = 1 of a right turn
        ao, bo = g(i, c0, 1 - s), g(i + 1, r, 1 - s)
        ar, br = g(i, c0, s), (g(i + 1, r, 1) if s else g(i + 1, r, 0))
        replace[g(i, length, 1 - s)] = (ao, bo)
        arcs.append((centre, r + 1, ao, bo))
        tangents |= {ao, bo}
        if r > 0:
            replace[g(i, length - 1, s)] = (ar, br)
            arcs.append((centre, r, ar, br))
            tangents |= {ar, br}
    ring = [(_F(x), _F(y)) for x, y in chain.polygon]
    pts: list[tuple] = []
    arc_pairs = set()
    for j, v in enumerate(ring):
        if v not in replace:
            pts.append(v)
            continue
        p1, p2 = replace[v]
        prev = ring[j - 1]
        if not ((prev[0] == v[0] == p1[0]) or (prev[1] == v[1] == p1[1])):
            p1, p2 = p2, p1
        pts += [p1, p2]
        arc_pairs.add(frozenset((p1, p2)))
    entrance, exit_ = chain.openings
    ent = frozenset((tuple(map(_F, entrance[0])), tuple(map(_F, entrance[1]))))
    ext = frozenset((tuple(map(_F, exit_[0])), tuple(map(_F, exit_[1]))))
    lines = []
    m = len(pts)
    for j in range(m):
        p, q = pts[j], pts[(j + 1) % m]
        if p == q or frozenset((p, q)) in arc_pairs:
            continue
        e = frozenset((p, q))
        label = "returned" if e == ent else "exit" if e == ext else None
        lines.append((p, q, label))
    corners = frozenset(v for v in ring if v not in replace)
    return Boundary(lines, arcs, corners, frozenset(tangents))


def simulate(chain: Any, radii: list[Fraction | None], y0: Fraction, slope: Any, heading: str,
             *, max_bounces: int = 20_000, max_prec: int = 4096,
             points: list[tuple[Any, Any]] | None = None,
             free: tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]] | None = None
             ) -> tuple[str, int]:
    """(outcome, bounces); outcome ``undecided`` when no precision up to ``max_prec``
    decides.  ``slope`` is a Fraction, or a function of the precision giving a ball.
    ``points``, a list, receives the bounce points of the deciding run."""
    bd = boundary(chain, radii)
    prec = 64
    while True:
        old = ctx.prec
        ctx.prec = prec
        try:
            if points is not None:
                points.clear()
            return _run(bd, y0, slope if not callable(slope) else slope(prec), heading,
                        max_bounces, points, free)
        except _Unsure:
            if prec >= max_prec:
                return "undecided", -1
            prec *= 2
        finally:
            ctx.prec = old


def _lt(a: Any, b: Any) -> bool:
    """Certainly a < b (False when a ball comparison is not certain)."""
    try:
        if _exact(a, b) and not (isinstance(a, Surd) and isinstance(b, Surd) and a.d != b.d):
            return _sign(b - a) > 0
        return _sign(_b(b) - _b(a)) > 0
    except _Unsure:
        return False


def _run(bd: Boundary, y0: Fraction, slope: Any, heading: str, max_bounces: int,
         points: list[tuple[Any, Any]] | None = None,
         free: tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]] | None = None
         ) -> tuple[str, int]:
    last: Any
    if free is None:
        px, py = Fraction(0), Fraction(y0)
        dx, dy = slope, (1 if heading == "up" else -1)
        last = next(e for e in bd.lines if e[2] == "returned")   # it starts on it
    else:
        (px, py), (dx, dy) = free
        last = None
    seen: dict[tuple[Any, ...], int] = {}
    bounces = 0
    while bounces <= max_bounces:
        if free is not None and _exact(px, py, dx, dy):
            state = (px, py, dx, dy)
            if state in seen:
                return "trapped", bounces - seen[state]
            seen[state] = bounces
        cands = []   # (t, kind, piece, certain)
        exact = _exact(px, py, dx, dy)
        if not exact:
            px, py, dx, dy = _b(px), _b(py), _b(dx), _b(dy)
        B = (lambda x: x) if exact else _b
        for e in bd.lines:
            if e is last or _collinear(e, last):
                continue
            (ax, ay), (bx, by), _label = e
            if ax == bx:
                if _exact(dx) and dx == 0:
                    continue
                if _sign(dx) == 0:
                    continue
                t = (B(ax) - px) / dx
                if _sign(t) <= 0:
                    continue
                y = py + t * dy
                lo, hi = min(ay, by), max(ay, by)
                inside = _range(y, lo, hi)
            else:
                if _exact(dy) and dy == 0:
                    continue
                t = (B(ay) - py) / dy
                if _sign(t) <= 0:
                    continue
                x = px + t * dx
                lo, hi = min(ax, bx), max(ax, bx)
                inside = _range(x, lo, hi)
            if inside is not False:
                cands.append((t, "line", e, inside))
        for a in bd.arcs:
            (cx, cy), rho, _pa, _pb = a
            qx, qy = px - B(cx), py - B(cy)
            aa = dx * dx + dy * dy
            bb = qx * dx + qy * dy
            on_circle = a is last or (exact and qx * qx + qy * qy == rho * rho)
            if on_circle:
                t = -2 * bb / aa
                if _sign(t) <= 0:
                    continue
            else:
                cc = qx * qx + qy * qy - B(rho) * B(rho)
                disc = bb * bb - aa * cc
                sd = _sign(disc)
                if sd <= 0:
                    continue        # no meeting, or a tangential touch (not a bounce)
                exact_root = _rational_sqrt(disc) if exact else None
                if isinstance(exact_root, Surd) and any(
                        isinstance(v, Surd) for v in (px, py, dx, dy)):
                    exact_root = None
                if exact_root is not None:
                    t1, t2 = (-bb - exact_root) / aa, (-bb + exact_root) / aa
                else:
                    root = _b(disc).sqrt()
                    t1, t2 = (-_b(bb) - root) / _b(aa), (-_b(bb) + root) / _b(aa)
                if _sign(t1) > 0:
                    t = t1
                elif _sign(t2) > 0:
                    t = t2
                else:
                    continue
                # the first root may be off the quarter; then the second one counts
                if t is t1 and _arc_range(a, px, py, dx, dy, t1) is False:
                    t = t2
                    if _sign(t) <= 0:
                        continue
            inside = _arc_range(a, px, py, dx, dy, t)
            if inside is not False:
                cands.append((t, "arc", a, inside))
        if not cands:
            raise _Unsure
        cands.sort(key=lambda c: float(_b(c[0]).mid()))
        best = cands[0]
        if not all(o is best or _lt(best[0], o[0]) or _same_point(best, o, px, py, dx, dy, bd)
                   for o in cands):
            # the nearest by midpoint must be certainly nearest, or an exact line hit
            # that coincides harmlessly; try the exact line candidates first
            lines_ = [c for c in cands if c[1] == "line" and _exact(c[0])]
            for c in lines_:
                if all(o is c or _lt(c[0], o[0]) or _same_point(c, o, px, py, dx, dy, bd)
                       for o in cands):
                    best = c
                    break
            else:
                raise _Unsure
        t, kind, piece, certain = best
        if certain is None:
            raise _Unsure
        if _exact(t, px, py, dx, dy):
            hx, hy = px + t * dx, py + t * dy
        else:
            hx, hy = _b(px) + _b(t) * _b(dx), _b(py) + _b(t) * _b(dy)
        if kind == "line":
            (ax, ay), (bx, by), _label = piece
            if ax == bx:
                hx = ax if _exact(hx) else _b(ax)
            else:
                hy = ay if _exact(hy) else _b(ay)
            if _exact(hx, hy):
                if (hx, hy) in bd.vertices:
                    return "corner", bounces
            else:
                for vx, vy in bd.vertices:
                    if (hx - _b(vx)).contains(0) and (hy - _b(vy)).contains(0):
                        raise _Unsure
            (ax, ay), (bx, by), label = piece
            if label is not None:
                return label, bounces
            if ax == bx:
                dx = -dx
            else:
                dy = -dy
        elif _exact(hx, hy):
            (cx, cy), _rho, _pa, _pb = piece
            nx, ny = hx - cx, hy - cy
            k = 2 * (dx * nx + dy * ny) / (nx * nx + ny * ny)
            dx, dy = dx - k * nx, dy - k * ny
        else:
            (cx, cy), _rho, _pa, _pb = piece
            nx, ny = _b(hx) - _b(cx), _b(hy) - _b(cy)
            k = 2 * (_b(dx) * nx + _b(dy) * ny) / (nx * nx + ny * ny)
            dx, dy = _b(dx) - k * nx, _b(dy) - k * ny
            hx, hy = _b(hx), _b(hy)
        px, py = hx, hy
        last = piece
        bounces += 1
        if points is not None:
            points.append((px, py))
    if free is not None:
        return "running", bounces
    raise RuntimeError("reference ran out of bounces")


def _rational_sqrt(x: Any) -> Any:
    """The exact square root of a rational ``x > 0``: a Fraction, or a Surd ``b sqrt(d)``
    (None for a Surd ``x``: one quadratic extension is all the reference keeps exact)."""
    import math

    if isinstance(x, Surd):
        return None
    x = Fraction(x)
    p, q = math.isqrt(x.numerator), math.isqrt(x.denominator)
    if p * p == x.numerator and q * q == x.denominator:
        return Fraction(p, q)
    return Surd(Fraction(0), Fraction(1, x.denominator), x.numerator * x.denominator)


def _collinear(e: Any, last: Any) -> bool:
    """Two wall segments on one line (the robot cannot meet a line it just left)."""
    if last is None or len(last) != 3:
        return False
    (ax, ay), (bx, by), _ = e
    (cx, cy), (dx, dy), _ = last
    if ax == bx and cx == dx:
        return ax == cx
    if ay == by and cy == dy:
        return ay == cy
    return False


def _range(v: Any, lo: Fraction, hi: Fraction) -> bool | None:
    """True (certainly in [lo, hi]), False (certainly out) or None."""
    if _exact(v):
        return lo <= v <= hi
    b = _b(v)
    if b < _b(lo) or b > _b(hi):
        return False
    if b >= _b(lo) and b <= _b(hi):
        return True
    return None


def _arc_range(a: Any, px: Any, py: Any, dx: Any, dy: Any, t: Any) -> bool | None:
    (cx, cy), _rho, (ax, ay), (bx, by) = a
    if _exact(px, py, dx, dy, t):
        hx, hy = px + t * dx - cx, py + t * dy - cy
        return (hx * (ax - cx) + hy * (ay - cy) >= 0) and (hx * (bx - cx) + hy * (by - cy) >= 0)
    hx, hy = _b(px) + _b(t) * _b(dx) - _b(cx), _b(py) + _b(t) * _b(dy) - _b(cy)
    d1 = hx * _b(ax - cx) + hy * _b(ay - cy)
    d2 = hx * _b(bx - cx) + hy * _b(by - cy)
    if d1 < 0 or d2 < 0:
        return False
    if d1 >= 0 and d2 >= 0:
        return True
    return None


def _same_point(c: Any, o: Any, px: Any, py: Any, dx: Any, dy: Any, bd: Boundary) -> bool:
    """Two candidate hits that may coincide and do not matter apart: an exact line hit
    at a joint's tangent point (the arc reflects the same way there), or two exact line
    hits at one point (a vertex: a corner either way)."""
    t1, t2 = c[0], o[0]
    if c[1] == "line" and _exact(t1, px, py, dx, dy):
        hx, hy = px + t1 * dx, py + t1 * dy
        if o[1] == "line" and _exact(t2) and t1 == t2:
            return True
        if o[1] == "arc" and (hx, hy) in bd.tangents:
            # the straight part leads to the tangent point: no arc hit comes before it
            return True
    return False
