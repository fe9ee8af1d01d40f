"""Quadratic fields: ``a + b*sqrt(d)`` with rationals ``a, b`` and a non-square integer ``d > 1``.

Exact and float-free.  The sign of ``a + b*sqrt(d)`` is the common sign of ``a`` and
``b``, or, when they differ, the sign of the larger of ``a**2`` and ``d*b**2``.  The
floor takes one integer square root: with ``C`` the common denominator, ``A = a*C`` and
``B = b*C``, the irrational ``B*sqrt(d)`` lies strictly between ``isqrt(B*B*d)`` and the
next integer, so

    floor(x) = (A + isqrt(B*B*d)) // C          for B > 0
    floor(x) = (A - isqrt(B*B*d) - 1) // C      for B < 0

which costs the same for 1 and for 10**40.

>>> from solver.numbers.exact import from_sympy
>>> import sympy, math
>>> r2, _ = from_sympy(sympy.sqrt(2))
>>> math.floor(r2 * 10**30)
1414213562373095048801688724209
>>> (r2 * r2 == 2, (r2 - 1).sign(), (1 - r2).inverse() == -1 - r2)
(True, 1, True)
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import gmpy2
from gmpy2 import isqrt, mpq

from solver.numbers.algebraic import MPQ, Algebraic

if TYPE_CHECKING:
    from solver.numbers.exact import NumberField

__all__ = ["Quadratic", "sign_of"]

_MPZ = type(gmpy2.mpz(0))
_RATIONALS = (int, MPQ, _MPZ)


def sign_of(a: Any, b: Any, d: Any) -> int:
    """The sign of ``a + b*sqrt(d)`` for rationals ``a, b`` and a non-square ``d > 0``."""
    if b > 0:
        if a >= 0:
            return 1
        return -1 if a * a > b * b * d else 1
    if b < 0:
        if a <= 0:
            return -1
        return 1 if a * a > b * b * d else -1
    return 1 if a > 0 else (-1 if a < 0 else 0)


class Quadratic(Algebraic):
    """``a + b*sqrt(field.d)``; see the module docstring."""

    __slots__ = ("a", "b", "field")

    def __init__(self, field: NumberField, a: Any, b: Any) -> None:
        self.field = field
        self.a = a
        self.b = b

    # -- arithmetic ------------------------------------------------------------------------
    def __add__(self, o: Any) -> Any:
        if type(o) is Quadratic:
            if o.field is not self.field:
                raise TypeError("numbers from different number fields")
            return Quadratic(self.field, self.a + o.a, self.b + o.b)
        if isinstance(o, _RATIONALS):
            return Quadratic(self.field, self.a + o, self.b)
        return NotImplemented

    __radd__ = __add__

    def __sub__(self, o: Any) -> Any:
        if type(o) is Quadratic:
            if o.field is not self.field:
                raise TypeError("numbers from different number fields")
            return Quadratic(self.field, self.a - o.a, self.b - o.b)
        if isinstance(o, _RATIONALS):
            return Quadratic(self.field, self.a - o, self.b)
        return NotImplemented

    def __rsub__(self, o: Any) -> Any:
        if isinstance(o, _RATIONALS):
            return Quadratic(self.field, o - self.a, -self.b)
        return NotImplemented

    def __neg__(self) -> Quadratic:
        return Quadratic(self.field, -self.a, -self.b)

    def __mul__(self, o: Any) -> Any:
        if type(o) is Quadratic:
            if o.field is not self.field:
                raise TypeError("numbers from different number fields")
            a, b, c, e = self.a, self.b, o.a, o.b
            return Quadratic(self.field, a * c + b * e * self.field.d, a * e + b * c)
        if isinstance(o, _RATIONALS):
            return Quadratic(self.field, self.a * o, self.b * o)
        return NotImplemented

    __rmul__ = __mul__

    def inverse(self) -> Quadratic:
        a, b = self.a, self.b
        norm = a * a - b * b * self.field.d
        if norm == 0:  # only for a = b = 0: d is not a square
            raise ZeroDivisionError("division by zero in a number field")
        return Quadratic(self.field, a / norm, -b / norm)

    def __truediv__(self, o: Any) -> Any:
        if type(o) is Quadratic:
            if o.field is not self.field:
                raise TypeError("numbers from different number fields")
            return self * o.inverse()
        if isinstance(o, _RATIONALS):
            if o == 0:
                raise ZeroDivisionError("division by zero")
            return Quadratic(self.field, self.a / o, self.b / o)
        return NotImplemented

    def __rtruediv__(self, o: Any) -> Any:
        if isinstance(o, _RATIONALS):
            return self.inverse() * o
        return NotImplemented

    # -- order and equality ----------------------------------------------------------------
    def sign(self) -> int:
        """Return -1, 0 or 1, exactly."""
        return sign_of(self.a, self.b, self.field.d)

    def _sign_minus(self, o: object) -> int | None:
        if type(o) is Quadratic:
            if o.field is not self.field:
                raise TypeError("numbers from different number fields")
            return sign_of(self.a - o.a, self.b - o.b, self.field.d)
        if isinstance(o, _RATIONALS):
            return sign_of(self.a - o, self.b, self.field.d)
        return None

    def __bool__(self) -> bool:
        return bool(self.a) or bool(self.b)

    def __eq__(self, o: object) -> bool:
        if type(o) is Quadratic:
            return o.field is self.field and self.a == o.a and self.b == o.b
        if isinstance(o, _RATIONALS):
            return not self.b and self.a == o
        return NotImplemented

    def __ne__(self, o: object) -> bool:
        eq = self.__eq__(o)
        return eq if eq is NotImplemented else not eq

    def __hash__(self) -> int:
        # a rational element hashes like the rational, which it equals
        return hash(self.a) if not self.b else hash((self.a, self.b))

    def __floor__(self) -> int:
        a, b = self.a, self.b
        if not b:
            return int(math.floor(a))  # noqa: RUF046 (math.floor of an mpq is an mpz)
        a, b = mpq(a), mpq(b)
        den = gmpy2.lcm(a.denominator, b.denominator)
        big_a = a.numerator * (den // a.denominator)
        big_b = b.numerator * (den // b.denominator)
        root = isqrt(big_b * big_b * self.field.d)
        if big_b > 0:
            return int((big_a + root) // den)
        return int((big_a - root - 1) // den)

    def __float__(self) -> float:
        """A float near the value, for reading only (it decides nothing), without FLINT.

        With ``x = (A + B*sqrt(d)) / C`` in integers, ``R = isqrt(B*B*d * 4**k)`` is
        ``|B|*sqrt(d) * 2**k`` less a fraction in ``(0, 1)``, so ``N = A*2**k +- R``
        is ``x * C * 2**k`` to within 1: a relative error of at most ``1/|N|``, which
        ``k`` (doubled while ``|N| < 2**80``) makes far below a float's rounding.
        """
        a, b = mpq(self.a), mpq(self.b)
        if not b:
            return float(a)
        den = gmpy2.lcm(a.denominator, b.denominator)
        big_a = a.numerator * (den // a.denominator)
        big_b = b.numerator * (den // b.denominator)
        bb_d = big_b * big_b * self.field.d
        k = 64
        while True:
            root = isqrt(bb_d << (2 * k))
            n = (big_a << k) + (root if big_b > 0 else -root)
            if abs(n) >= 1 << 80:
                return float(mpq(n, den << k))
            k *= 2

    # -- views -------------------------------------------------------------------------------
    @property
    def coeffs(self) -> tuple[mpq, ...]:
        """Coordinates over ``1, theta`` where ``theta = t0 + t1*sqrt(d)`` is the generator."""
        f = self.field
        c1 = mpq(self.b) / f.t1
        return (mpq(self.a) - c1 * f.t0, c1)


# -- text without sympy ----------------------------------------------------------------------
MAX_EXACT_RADICAND = 1 << 30
"""Below this, sympy extracts every square factor of a radicand (it trial-divides up to
2**15, which leaves at most one prime), and so does :func:`square_part`."""


def square_part(n: int) -> tuple[int, int] | None:
    """``(c, e)`` with ``n = c*c*e`` and ``e`` squarefree, for ``0 < n < MAX_EXACT_RADICAND``.

    None for a larger ``n`` (whose square part sympy may not find either).

    >>> square_part(72), square_part(1009 * 1009 * 2)
    ((6, 2), (1009, 2))
    """
    if not 0 < n < MAX_EXACT_RADICAND:
        return None
    c, p = 1, 2
    while p * p <= n:
        while n % (p * p) == 0:
            n //= p * p
            c *= p
        if n % p == 0:
            n //= p
            rest = square_part(n)  # p divides n once: the rest is coprime to p
            assert rest is not None
            return c * rest[0], p * rest[1]
        p += 1 if p == 2 else 2
    return c, n


def _rational_text(q: mpq) -> str:
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def _surd_term(b: mpq, e: int) -> str:
    """sympy's text of ``b*sqrt(e)`` for a nonzero rational ``b`` and a squarefree ``e > 1``."""
    num, den = int(b.numerator), int(b.denominator)
    head = {1: "", -1: "-"}.get(num, f"{num}*")
    return f"{head}sqrt({e})" + (f"/{den}" if den != 1 else "")


def surd_text(a: Any, b: Any, d: Any) -> str | None:
    """The text sympy prints for ``a + b*sqrt(d)`` (``b != 0``, ``d`` not a square), or None.

    None when sympy's choice cannot be read off exactly here: a radicand of
    ``MAX_EXACT_RADICAND`` or more, or two terms of one sign whose sizes are within a
    factor ``1 + 2**-30`` (sympy orders those by their floating-point values).  Otherwise
    the rule sympy follows: the surd is ``c*sqrt(e)`` with ``d = c*c*e``; a sum of terms of
    opposite signs prints the rational first, one of terms of the same sign prints the
    smaller term first.

    >>> surd_text(mpq(1, 2), mpq(1, 2), 5), surd_text(-1, -1, 2), surd_text(3, mpq(2, 3), 2)
    ('1/2 + sqrt(5)/2', '-sqrt(2) - 1', '2*sqrt(2)/3 + 3')
    """
    split = square_part(int(d))
    if split is None:
        return None
    a, b = mpq(a), mpq(b) * split[0]
    surd = _surd_term(b, split[1])
    if not a:
        return surd
    rational = _rational_text(a)
    if (a > 0) != (b > 0):
        return f"{rational} - {surd[1:]}" if b < 0 else f"{rational} + {surd}"
    square_a, square_b = a * a, b * b * split[1]
    if abs(square_a - square_b) * (1 << 30) <= square_a:
        return None
    if a > 0:
        return f"{rational} + {surd}" if square_a < square_b else f"{surd} + {rational}"
    return f"{rational} - {surd[1:]}" if square_a > square_b else f"{surd} - {rational[1:]}"
