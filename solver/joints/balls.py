"""Certified comparisons on a mix of exact numbers and ``arb`` balls.

The circular-joint engine keeps coordinates exact (``mpq`` or
:class:`~solver.numbers.exact.Algebraic`) until the robot is turned by a circular wall;
from then on they are ``arb`` balls.  Every decision goes through :func:`sign`: exact
numbers give their exact sign, a ball gives its sign only when it excludes 0, and raises
:class:`Uncertain` otherwise, so that the caller reruns at a higher precision.
"""

from __future__ import annotations

import math
from typing import Any

from flint import arb, fmpq, fmpq_poly
from gmpy2 import mpq

from solver.numbers.exact import Algebraic

__all__ = ["Uncertain", "ball", "floor", "is_ball", "sign"]


class Uncertain(Exception):
    """A ball comparison could not be decided at the current precision."""


def is_ball(x: Any) -> bool:
    return isinstance(x, arb)


def ball(x: Any, prec: int) -> arb:
    """A certified ball for an exact number (or the ball itself)."""
    if isinstance(x, arb):
        return x
    if isinstance(x, Algebraic):
        p = fmpq_poly([fmpq(int(c.numerator), int(c.denominator)) for c in x.coeffs])
        return x.field.evaluate(p, prec)
    q = mpq(x)
    return arb(fmpq(int(q.numerator), int(q.denominator)))


def sign(x: Any) -> int:
    """The certified sign of ``x``: exact for exact numbers; a ball must exclude 0."""
    if isinstance(x, arb):
        if x > 0:
            return 1
        if x < 0:
            return -1
        raise Uncertain
    return (x > 0) - (x < 0)


def floor(x: Any) -> int:
    """The floor of ``x``; for a ball, only when no integer lies in it."""
    if isinstance(x, arb):
        if not x.is_finite():
            raise Uncertain
        whole = x.mid().floor().unique_fmpz()
        if whole is None:
            raise Uncertain
        m = int(whole)
        if x > m and x < m + 1:
            return m
        raise Uncertain
    return int(math.floor(x))  # noqa: RUF046  (an mpz otherwise)
