"""Where the recorded branches agree: a convex polygon, or a segment, around a sample.

The two-parameter analogue of :class:`solver.symbolic.Validity`.  A region holds an
exact representative point ``(y0*, u*)`` and the set around it on which every linear
form recorded so far keeps the sign it has at the representative:

* :class:`PolygonRegion` is open and two-dimensional (a cell);
* :class:`SegmentRegion` lies on a segment ``P + t (Q - P)``, ``t`` in an open
  interval, for the one-parameter partitions along cell edges.  A form that vanishes
  on the whole segment has sign 0 there (the engine takes its equality branch all
  along the edge); any other form that vanishes at the representative raises
  :class:`~solver.atlas.forms.Degenerate`.

Both count comparisons and raise :class:`~solver.atlas.forms.RunBudget` past their budget.
"""

from __future__ import annotations

from typing import Any

from gmpy2 import mpq

from solver.atlas.forms import Degenerate, Form, RunBudget
from solver.atlas.polygon import Poly, clip

__all__ = ["PolygonRegion", "SegmentRegion"]


class _Region:
    y0: Any
    u: Any
    budget: int
    comparisons: int

    def __init__(self, y0: Any, u: Any, budget: int) -> None:
        self.y0, self.u = y0, u
        self.s = 1 / u
        self.budget, self.comparisons = budget, 0
        self._pow: dict[int, Any] = {0: mpq(1)}

    def power(self, e: int) -> Any:
        p = self._pow.get(e)
        if p is None:
            p = self._pow[e] = self.s**e
        return p

    def value(self, f: Form) -> Any:
        """The exact value of ``f`` at the representative."""
        acc = mpq(0)
        for (j, e), v in f.t.items():
            acc += v * self.power(e) * (self.y0 if j else 1)
        return acc

    def forms(self) -> tuple[Form, Form]:
        """The symbolic ``y0`` and ``s`` to hand to the engine."""
        return Form({(1, 0): mpq(1)}, self), Form({(0, 1): mpq(1)}, self)

    def _count(self) -> None:
        self.comparisons += 1
        if self.comparisons > self.budget:
            raise RunBudget(self.budget)


class PolygonRegion(_Region):
    """An open convex polygon around ``(y0*, u*)``; shrinks with each recorded sign."""

    def __init__(self, poly: Poly, y0: Any, u: Any, budget: int) -> None:
        super().__init__(y0, u, budget)
        self.poly = poly

    def keep_sign(self, a: Any, b: Any, c: Any) -> int:
        """Sign of ``a + b*y0 + c*u`` at the representative; clip the polygon to it."""
        self._count()
        v = a + b * self.y0 + c * self.u
        if v == 0:
            raise Degenerate
        s = 1 if v > 0 else -1
        self.poly = clip(self.poly, a, b, c, s)
        return s


class SegmentRegion(_Region):
    """Points ``P + t (Q - P)`` with ``lo < t < hi`` around ``t*``."""

    def __init__(self, p: tuple[Any, Any], q: tuple[Any, Any], t: Any, lo: Any, hi: Any,
                 budget: int) -> None:
        self.p, self.q, self.t, self.lo, self.hi = p, q, t, lo, hi
        y0, u = self.point(t)
        super().__init__(y0, u, budget)

    def point(self, t: Any) -> tuple[Any, Any]:
        p, q = self.p, self.q
        return p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])

    def keep_sign(self, a: Any, b: Any, c: Any) -> int:
        self._count()
        at_p = a + b * self.p[0] + c * self.p[1]
        slope = (a + b * self.q[0] + c * self.q[1]) - at_p
        v = at_p + slope * self.t
        if slope == 0:
            return (v > 0) - (v < 0)
        if v == 0:
            raise Degenerate
        s = 1 if v > 0 else -1
        root = -at_p / slope
        if root < self.t:
            self.lo = max(self.lo, root)
        else:
            self.hi = min(self.hi, root)
        return s
