"""The simplest rational strictly between two exact numbers (Stern–Brocot order)."""

from __future__ import annotations

import math
from typing import Any

from gmpy2 import mpq

from solver.numbers.exact import Number

__all__ = ["simplest_between"]


def simplest_between(lo: Number, hi: Number) -> mpq:
    """The rational of least denominator in the open interval ``(lo, hi)``, ``0 <= lo < hi``.

    Exact for rational and algebraic ends, by continued fractions: the number of steps
    grows with the bits of the ends, not with the denominator found.

    >>> str(simplest_between(mpq(2, 3), mpq(1)))
    '3/4'
    >>> str(simplest_between(mpq(1, 3), mpq(3, 4)))
    '1/2'
    """
    if not lo < hi:
        raise ValueError("simplest_between needs lo < hi")
    terms: list[int] = []
    low: Any = lo
    high: Any = hi
    while True:
        n = math.floor(low) + 1
        if high is None or n < high:
            terms.append(n)
            break
        terms.append(n - 1)
        low, high = 1 / (high - (n - 1)), (None if low == n - 1 else 1 / (low - (n - 1)))
    value = mpq(terms[-1])
    for t in reversed(terms[:-1]):
        value = t + 1 / value
    return value
