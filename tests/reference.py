"""An independent brute-force reference: bounce by bounce against every polygon edge.

It shares nothing with the engine but the polygon's vertex list: exact arithmetic in
``fractions.Fraction`` or in :class:`Surd` (a + b*sqrt(d)), no unfolding, no frames.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction


@dataclass(frozen=True)
class Surd:
    """a + b*sqrt(d), with d a non-square positive integer; exact order."""

    a: Fraction
    b: Fraction
    d: int

    def _lift(self, o: object) -> Surd:
        if isinstance(o, Surd):
            assert o.d == self.d
            return o
        return Surd(Fraction(o), Fraction(0), self.d)  # type: ignore[arg-type]

    def __add__(self, o: object) -> Surd:
        o = self._lift(o)
        return Surd(self.a + o.a, self.b + o.b, self.d)

    __radd__ = __add__

    def __neg__(self) -> Surd:
        return Surd(-self.a, -self.b, self.d)

    def __sub__(self, o: object) -> Surd:
        return self + (-self._lift(o))

    def __rsub__(self, o: object) -> Surd:
        return self._lift(o) - self

    def __mul__(self, o: object) -> Surd:
        o = self._lift(o)
        return Surd(self.a * o.a + self.b * o.b * self.d, self.a * o.b + self.b * o.a, self.d)

    __rmul__ = __mul__

    def __truediv__(self, o: object) -> Surd:
        o = self._lift(o)
        norm = o.a * o.a - o.b * o.b * self.d
        return self * Surd(o.a / norm, -o.b / norm, self.d)

    def __rtruediv__(self, o: object) -> Surd:
        return self._lift(o) / self

    def sign(self) -> int:
        sa = (self.a > 0) - (self.a < 0)
        sb = (self.b > 0) - (self.b < 0)
        if sa == sb or sb == 0:
            return sa
        if sa == 0:
            return sb
        big = self.a * self.a - self.b * self.b * self.d
        return sa if big > 0 else (sb if big < 0 else 0)

    def __lt__(self, o: object) -> bool:
        return (self - o).sign() < 0

    def __le__(self, o: object) -> bool:
        return (self - o).sign() <= 0

    def __gt__(self, o: object) -> bool:
        return (self - o).sign() > 0

    def __ge__(self, o: object) -> bool:
        return (self - o).sign() >= 0

    def __eq__(self, o: object) -> bool:
        return isinstance(o, (Surd, int, Fraction)) and (self - o).sign() == 0

    def __hash__(self) -> int:
        return hash((self.a, self.b)) if self.b else hash(self.a)

    def __abs__(self) -> Surd:
        return -self if self.sign() < 0 else self

    def __float__(self) -> float:
        return float(self.a) + float(self.b) * math.sqrt(self.d)


@dataclass(frozen=True)
class Result:
    outcome: str
    bounces: int
    at: tuple[object, object]
    period: int | None = None


def simulate(polygon, entrance, exit_, point, direction, *, max_bounces=200_000,
             free=False) -> Result:
    """Shoot ``point + t * direction`` inside ``polygon`` (a ring of axis-parallel edges).

    ``entrance`` and ``exit_`` are the two opening edges as pairs of end points.
    """
    n = len(polygon)
    edges = [(polygon[j], polygon[(j + 1) % n]) for j in range(n)]
    vertices = set(polygon)
    openings = {frozenset(entrance): "returned", frozenset(exit_): "exit"}
    (px, py), (dx, dy) = point, direction
    bounces = 0
    seen: dict[tuple, int] = {}
    first: tuple | None = None
    while bounces <= max_bounces:
        best = None
        hits = []
        for p, q in edges:
            if p[0] == q[0]:  # vertical edge x = p[0]
                if dx == 0:
                    continue
                t = (p[0] - px) / dx
                if t <= 0:
                    continue
                y = py + t * dy
                if min(p[1], q[1]) <= y <= max(p[1], q[1]):
                    hits.append((t, (p[0], y), (p, q), "v"))
            else:  # horizontal edge y = p[1]
                if dy == 0:
                    continue
                t = (p[1] - py) / dy
                if t <= 0:
                    continue
                x = px + t * dx
                if min(p[0], q[0]) <= x <= max(p[0], q[0]):
                    hits.append((t, (x, p[1]), (p, q), "h"))
        best = min(hits, key=lambda h: h[0])
        t, hit, edge, kind = best
        if hit in vertices:
            return Result("corner", bounces, hit)
        what = openings.get(frozenset(edge))
        if what is not None:
            return Result(what, bounces, hit)
        if kind == "v":
            dx = -dx
        else:
            dy = -dy
        px, py = hit
        bounces += 1
        if free:
            state = (px, py, dx > 0, dy > 0)
            if first is None:
                first = (px, py)
            if state in seen:
                return Result("trapped", bounces - seen[state], first, period=bounces - seen[state])
            seen[state] = bounces
    raise RuntimeError("reference simulator ran out of bounces")
