"""A slope range ``[A, B]`` whose ends may be algebraic (``a + b*sqrt(d)``), for Z3's search.

The linear encoding of :mod:`solver.smt.unfolded` bounds ``u = 1/s`` by rationals; an
irrational end would make that bound a line with coefficients in ``Q(sqrt d)``.  So the
search runs on a rational **outer** range ``[A-, B+] ⊇ [A, B]`` (dyadic roundings of
the ends, :meth:`RangeEnds.outer`), and:

* a claim that holds on every point of the outer range holds on ``[A, B]``: ``for-all``
  proved there is proved here, ``exists`` refuted there is refuted here;
* a terminal path that would decide the claim counts only if its region meets the true
  strip ``1/B <= u <= 1/A``, and then it yields a *rational* point strictly inside
  (:meth:`RangeEnds.place`).

Why such a point exists: a path's region is a convex polygon (or a segment, or a point) in
``(y0, u)`` cut out by rational lines, so the infimum and supremum of ``u`` over it are
rational (attained, or approached, at a vertex of its closure).  An irrational end ``1/B``
therefore lies strictly inside the region's ``u``-interval or strictly outside it; if the
region meets the closed strip at all, its ``u``-interval overlaps the *open* strip in an
interval of positive length, or (a region on a line ``u = c``) in the rational ``c``.
Either way the rational inner ranges ``[A+, B-]`` (roundings from inside, ever closer)
meet it eventually, and each check there is linear with a rational model.  If the region
misses the strip, the outer ranges, ever closer, exclude it eventually.  :meth:`place`
tries both, refining, within :data:`MAX_REFINE` binary digits.

A rational end is its own rounding both ways (the range is closed), so a range with two
rational ends runs unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import z3
from gmpy2 import mpq

from solver.numbers import as_rational
from solver.numbers.exact import to_text

__all__ = ["FIRST_DIGITS", "MAX_REFINE", "RangeEnds"]

FIRST_DIGITS = 20    # binary digits of the outer range the search runs on (a sliver < 2^-20)
MAX_REFINE = 120     # binary digits past which :meth:`RangeEnds.place` gives up (unknown)
_STEP = 8            # digits added per refinement


def _round(x: Any, digits: int, up: bool) -> mpq:
    """``x`` rounded to a multiple of ``2^-digits``, down or up; exact (the floor of a
    quadratic number is exact), and strict for an irrational ``x``."""
    q = as_rational(x)
    if q is not None:
        return q
    scale = 2 ** digits
    low = mpq(math.floor(x * scale), scale)
    return low + mpq(1, scale) if up else low


@dataclass(frozen=True)
class RangeEnds:
    """The true ends ``lo < hi`` (rationals or quadratic numbers of one field)."""

    lo: Any
    hi: Any

    @property
    def rational(self) -> bool:
        return as_rational(self.lo) is not None and as_rational(self.hi) is not None

    def outer(self, digits: int | None = None) -> tuple[mpq, mpq]:
        """A rational range holding ``[lo, hi]``, its irrational ends rounded outwards
        (to ``digits`` binary digits, default :data:`FIRST_DIGITS`)."""
        digits = FIRST_DIGITS if digits is None else digits
        return _round(self.lo, digits, up=False), _round(self.hi, digits, up=True)

    def inner(self, digits: int | None = None) -> tuple[mpq, mpq] | None:
        """A rational range inside ``[lo, hi]`` (strictly inside at an irrational end), or
        None when the digits are too few for one."""
        digits = FIRST_DIGITS if digits is None else digits
        a, b = _round(self.lo, digits, up=True), _round(self.hi, digits, up=False)
        return (a, b) if a < b else None

    def contains(self, s: Any) -> bool:
        """``lo <= s <= hi``, exactly (an irrational end is never equal to a rational)."""
        return bool(self.lo <= s) and bool(s <= self.hi)

    def text(self) -> str:
        return f"[{to_text(self.lo)}, {to_text(self.hi)}]"

    def place(self, condition: Sequence[z3.BoolRef], u: z3.ArithRef,
              check: Callable[[list[z3.BoolRef]], z3.ModelRef | str | None]
              ) -> z3.ModelRef | str:
        """A model of ``condition`` (a path's region, inside the outer range) whose slope
        lies in ``[lo, hi]``, rational and strictly inside at an irrational end; or
        ``"outside"`` when the region misses the true strip; or ``"undecided"`` (a check
        not decided, or :data:`MAX_REFINE` digits reached).

        ``check(extra)`` decides ``condition`` and the ``extra`` literals: a model, None
        for unsat, or a text when not decided.  Module docstring: the inner ranges, ever
        closer, meet a region that meets the strip; the outer ones, ever closer, exclude a
        region that misses it."""
        digits = FIRST_DIGITS
        while digits <= MAX_REFINE:
            inner = self.inner(digits)
            if inner is not None:
                a, b = inner
                got = check([u >= _real(1 / b), u <= _real(1 / a)])
                if isinstance(got, str):
                    return "undecided"
                if got is not None:
                    return got
            a, b = self.outer(digits)
            got = check([u >= _real(1 / b), u <= _real(1 / a)])
            if isinstance(got, str):
                return "undecided"
            if got is None:
                return "outside"
            digits += _STEP
        return "undecided"


def _real(q: mpq) -> z3.ArithRef:
    return z3.RealVal(f"{q.numerator}/{q.denominator}")
