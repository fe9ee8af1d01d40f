"""A symbolic height: affine forms ``a + b * t`` in the entry height ``t = y0``.

The partition runs the ordinary engine once per piece with ``y0`` replaced by
:class:`Affine` numbers.  Every branch the engine takes is a comparison of two affine
forms; it is decided at a representative height ``t*`` and recorded as a linear
constraint on ``t``.  A :class:`Validity` keeps the open interval ``(lo, hi)`` around
``t*`` on which every recorded constraint holds, so on that whole interval the engine
takes exactly the same branches: same outcome, same bounces, same itinerary.

When ``t*`` itself lies on a constraint boundary (a corner or a fold boundary passes
exactly through it), the comparison raises :class:`Degenerate` and the caller treats
``t*`` as a single point.
"""

from __future__ import annotations

import math
from typing import Any

from solver.numbers.exact import Number

__all__ = ["Affine", "Degenerate", "Validity"]


class Degenerate(Exception):
    """The representative height lies exactly on a branch boundary."""


class Validity:
    """The representative ``t*`` and the open interval around it where all branches agree."""

    def __init__(self, sample: Number, lo: Number, hi: Number) -> None:
        self.sample, self.lo, self.hi = sample, lo, hi

    def keep_sign(self, a: Number, b: Number) -> int:
        """Sign of ``a + b*t`` at ``t*``; shrink ``(lo, hi)`` so the sign holds throughout."""
        v = a + b * self.sample
        if b == 0:
            return (v > 0) - (v < 0)
        if v == 0:
            raise Degenerate
        s = 1 if v > 0 else -1
        at_lo, at_hi = a + b * self.lo, a + b * self.hi
        if (at_lo > 0 if s > 0 else at_lo < 0) and (at_hi > 0 if s > 0 else at_hi < 0):
            return s
        root = -a / b
        if root < self.sample:
            self.lo = max(self.lo, root)
        else:
            self.hi = min(self.hi, root)
        return s


class Affine:
    """``a + b * t``; arithmetic with numbers and other forms, comparisons via Validity."""

    __slots__ = ("a", "b", "v")

    def __init__(self, a: Any, b: Any, v: Validity) -> None:
        self.a, self.b, self.v = a, b, v

    def _parts(self, o: object) -> tuple[Any, Any]:
        if isinstance(o, Affine):
            return o.a, o.b
        return o, 0

    def __add__(self, o: object) -> Affine:
        a, b = self._parts(o)
        return Affine(self.a + a, self.b + b, self.v)

    __radd__ = __add__

    def __sub__(self, o: object) -> Affine:
        a, b = self._parts(o)
        return Affine(self.a - a, self.b - b, self.v)

    def __rsub__(self, o: object) -> Affine:
        a, b = self._parts(o)
        return Affine(a - self.a, b - self.b, self.v)

    def __neg__(self) -> Affine:
        return Affine(-self.a, -self.b, self.v)

    def __mul__(self, o: object) -> Affine:
        if isinstance(o, Affine):
            if o.b != 0 and self.b != 0:
                raise TypeError("the product of two symbolic heights is not affine")
            if o.b == 0:
                o = o.a
            else:
                return o * self.a
        return Affine(self.a * o, self.b * o, self.v)  # type: ignore[operator]

    __rmul__ = __mul__

    def __truediv__(self, o: object) -> Affine:
        if isinstance(o, Affine):
            if o.b != 0:
                raise TypeError("division by a symbolic height")
            o = o.a
        return Affine(self.a / o, self.b / o, self.v)  # type: ignore[operator]

    def _sign(self, o: object) -> int:
        a, b = self._parts(o)
        return self.v.keep_sign(self.a - a, self.b - b)

    def __lt__(self, o: object) -> bool:
        return self._sign(o) < 0

    def __le__(self, o: object) -> bool:
        return self._sign(o) <= 0

    def __gt__(self, o: object) -> bool:
        return self._sign(o) > 0

    def __ge__(self, o: object) -> bool:
        return self._sign(o) >= 0

    def __eq__(self, o: object) -> bool:
        return self._sign(o) == 0

    def __bool__(self) -> bool:
        return self._sign(0) != 0

    def __hash__(self) -> int:
        if self.b != 0:
            raise TypeError("a varying symbolic height is not hashable")
        return hash(self.a)

    def __floor__(self) -> int:
        value = self.a + self.b * self.v.sample
        n = math.floor(value)
        if self.b != 0:
            # strict on both sides: at an integer the engine takes another branch
            self.v.keep_sign(self.a - n, self.b)
            self.v.keep_sign(self.a - (n + 1), self.b)
        return n

    def at(self, t: Number) -> Number:
        return self.a + self.b * t  # type: ignore[no-any-return]
