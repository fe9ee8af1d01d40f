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

A form is stored centred on the representative, as ``v + b * (t - t*)``: ``v`` is the
value the concrete engine would compute at ``t*``, so a branch is decided by the sign
of ``v`` alone, and the interval is kept as offsets ``(lo - t*, hi - t*)``, against which
a constraint is checked at the one end its root can lie on (one product and one sum).
The interval that results is exactly the one of the uncentred forms.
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

    __slots__ = ("dhi", "dlo", "sample")

    def __init__(self, sample: Number, lo: Number, hi: Number) -> None:
        self.sample = sample
        self.dlo, self.dhi = lo - sample, hi - sample

    @property
    def lo(self) -> Number:
        return self.sample + self.dlo  # type: ignore[no-any-return]

    @property
    def hi(self) -> Number:
        return self.sample + self.dhi  # type: ignore[no-any-return]

    def keep_sign(self, v: Any, b: Any) -> int:
        """Sign of ``v + b*(t - t*)`` at ``t*``; shrink ``(lo, hi)`` so it holds throughout."""
        if not b:
            return (v > 0) - (v < 0)
        if v > 0:
            # the root -v/b lies below t* when b > 0: check the low end, else the high end
            if b > 0:
                if v + b * self.dlo < 0:
                    self.dlo = -v / b
            elif v + b * self.dhi < 0:
                self.dhi = -v / b
            return 1
        if v < 0:
            if b < 0:
                if v + b * self.dlo > 0:
                    self.dlo = -v / b
            elif v + b * self.dhi > 0:
                self.dhi = -v / b
            return -1
        raise Degenerate


_new = object.__new__


class Affine:
    """``a + b * t``; arithmetic with numbers and other forms, comparisons via Validity.

    Stored as ``v + b * (t - t*)`` (the module docstring); ``a`` is derived.
    """

    __slots__ = ("b", "v", "val")

    def __init__(self, a: Any, b: Any, v: Validity) -> None:
        self.v, self.b, self.val = a + b * v.sample, b, v

    @property
    def a(self) -> Any:
        return self.v - self.b * self.val.sample

    # the arithmetic builds results without __init__: it is the partition's inner loop
    def __add__(self, o: object) -> Affine:
        n = _new(Affine)
        if type(o) is Affine:
            n.v, n.b = self.v + o.v, self.b + o.b
        else:
            n.v, n.b = self.v + o, self.b
        n.val = self.val
        return n

    __radd__ = __add__

    def __sub__(self, o: object) -> Affine:
        n = _new(Affine)
        if type(o) is Affine:
            n.v, n.b = self.v - o.v, self.b - o.b
        else:
            n.v, n.b = self.v - o, self.b
        n.val = self.val
        return n

    def __rsub__(self, o: object) -> Affine:
        n = _new(Affine)
        n.v, n.b, n.val = o - self.v, -self.b, self.val
        return n

    def __neg__(self) -> Affine:
        n = _new(Affine)
        n.v, n.b, n.val = -self.v, -self.b, self.val
        return n

    def __mul__(self, o: object) -> Affine:
        if type(o) is Affine:
            if o.b != 0 and self.b != 0:
                raise TypeError("the product of two symbolic heights is not affine")
            if o.b == 0:
                o = o.v
            else:
                return o * self.v
        n = _new(Affine)
        n.v, n.b, n.val = self.v * o, self.b * o, self.val
        return n

    __rmul__ = __mul__

    def __truediv__(self, o: object) -> Affine:
        if type(o) is Affine:
            if o.b != 0:
                raise TypeError("division by a symbolic height")
            o = o.v
        n = _new(Affine)
        n.v, n.b, n.val = self.v / o, self.b / o, self.val
        return n

    def _sign(self, o: object) -> int:
        if type(o) is Affine:
            return self.val.keep_sign(self.v - o.v, self.b - o.b)
        return self.val.keep_sign(self.v - o, self.b)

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
        return self.val.keep_sign(self.v, self.b) != 0

    def __hash__(self) -> int:
        if self.b != 0:
            raise TypeError("a varying symbolic height is not hashable")
        return hash(self.v)

    def __floor__(self) -> int:
        v, b = self.v, self.b
        n = math.floor(v)
        if b:
            # strict on both sides: at an integer the engine takes another branch
            keep = self.val.keep_sign
            keep(v - n, b)
            keep(v - (n + 1), b)
        return n

    def at(self, t: Number) -> Number:
        return self.v + self.b * (t - self.val.sample)  # type: ignore[no-any-return]
