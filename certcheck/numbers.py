"""Exact numbers for the checker: rationals and one quadratic field Q(sqrt D).

Plain :class:`fractions.Fraction` only.  An element is ``a + b*sqrt(D)`` with rational
``a, b`` and a fixed non-square ``D > 0`` (``D = 0`` for rational data, where ``b`` stays
0).  Its sign is decided exactly: when ``a`` and ``b`` differ in sign, compare ``a*a``
with ``b*b*D``.  Nothing here uses floats.

Certificates write a rational as text ``"p/q"``, a number ``a + b*sqrt(d)`` (an atlas's
algebraic range end and the vertices on its side) as the text of at most two terms
(:func:`parse_number`), and a field element as the list of its
coefficients over the basis ``(1, theta)``; the field is given by theta's monic minimal
polynomial ``[c0, c1, 1]`` and a rational interval ``[lo, hi]`` isolating theta.
"""

from __future__ import annotations

import re
from fractions import Fraction
from math import isqrt
from typing import Union

__all__ = ["Field", "Num", "Number", "parse_number", "parse_rational", "sign"]


def parse_rational(text: object) -> Fraction:
    """``"3"``, ``"-7/2"``, ``"0.25"`` or an int; anything else raises ValueError."""
    if isinstance(text, bool) or not isinstance(text, (int, str)):
        raise ValueError(f"not an exact rational: {text!r}")
    return Fraction(text)


_RATIONAL = r"[0-9]+(?:/[0-9]+)?"
_SURD = r"(?:([0-9]+(?:/[0-9]+)?)\*)?sqrt\(([0-9]+)\)(?:/([0-9]+))?"
_TERM = re.compile(rf"(?:(?P<q>{_RATIONAL})|{_SURD})")
_NUMBER = re.compile(r"(-?)([^ +-]+)(?: ([-+]) ([^ +-]+))?")   # each term: _TERM
MAX_NUMBER_TEXT = 200
MAX_RADICAND_DIGITS = 12
"""Digits of ``d`` in ``sqrt(d)``: its squarefree test is trial division up to ``sqrt(d)``
(at most 10^6 steps), so a certificate cannot make the checker run for ever."""


def parse_number(text: object) -> Fraction | Num:
    """A rational (:func:`parse_rational`), or the text of ``a + b*sqrt(d)``: at most one
    rational term and one surd term ``[c*]sqrt(d)[/q]``, in either order, joined by
    ``" + "`` or ``" - "``, the first possibly negative (``"2 - 5*sqrt(2)/4"``,
    ``"sqrt(2)/2"``, ``"-sqrt(2) - 1"``).  ``d`` must be squarefree and more than 1, so that
    equal numbers have equal coefficients.  Anything else raises ValueError."""
    if isinstance(text, str) and "sqrt" in text:
        m = _NUMBER.fullmatch(text) if len(text) <= MAX_NUMBER_TEXT else None
        if m is None:
            raise ValueError(f"not an exact number a + b*sqrt(d): {text!r}")
        terms = [_term(m.group(2), -1 if m.group(1) else 1)]
        if m.group(4) is not None:
            terms.append(_term(m.group(4), -1 if m.group(3) == "-" else 1))
        surds = [t for t in terms if isinstance(t, Num)]
        if len(surds) != 1 or len(terms) - len(surds) > 1:
            raise ValueError(f"not a + b*sqrt(d) with one rational and one surd: {text!r}")
        return sum(terms, Num(Fraction(0), Fraction(0), surds[0].d))  # type: ignore[arg-type]
    return parse_rational(text)


def _term(text: str, sign_: int) -> Fraction | Num:
    m = _TERM.fullmatch(text)
    if m is None:
        raise ValueError(f"not a rational or a surd [c*]sqrt(d)[/q]: {text!r}")
    if m.group("q") is not None:
        return sign_ * Fraction(m.group("q"))
    c = Fraction(m.group(2)) if m.group(2) else Fraction(1)
    if len(m.group(3)) > MAX_RADICAND_DIGITS:   # its squarefree test is trial division
        raise ValueError(f"sqrt({m.group(3)}): at most {MAX_RADICAND_DIGITS} digits")
    d = int(m.group(3))
    q = int(m.group(4)) if m.group(4) else 1
    if q == 0:
        raise ValueError(f"{text!r} divides by zero")
    if d < 2 or any(d % (p * p) == 0 for p in range(2, isqrt(d) + 1)):
        raise ValueError(f"sqrt({d}): the radicand must be squarefree and more than 1")
    return Num(Fraction(0), sign_ * c / q, Fraction(d))


def sign(x: Fraction | Num) -> int:
    """-1, 0 or 1, exactly."""
    if isinstance(x, Num):
        return x.sign()
    return (x > 0) - (x < 0)


class Num:
    """``a + b*sqrt(d)``; ``d`` is shared by all operands (checked)."""

    __slots__ = ("a", "b", "d")

    def __init__(self, a: Fraction, b: Fraction = Fraction(0), d: Fraction = Fraction(0)) -> None:
        self.a, self.b, self.d = a, b, d

    def _o(self, o: object) -> Num:
        if isinstance(o, Num):
            if o.b and self.b and o.d != self.d:
                raise ValueError("numbers from two different fields")
            return o
        return Num(Fraction(o), Fraction(0), self.d)  # type: ignore[call-overload]

    def _d(self, o: Num) -> Fraction:
        return self.d if self.b else o.d

    def __add__(self, o: object) -> Num:
        if isinstance(o, (int, Fraction)):
            return Num(self.a + o, self.b, self.d)
        o = self._o(o)
        return Num(self.a + o.a, self.b + o.b, self._d(o))

    __radd__ = __add__

    def __neg__(self) -> Num:
        return Num(-self.a, -self.b, self.d)

    def __sub__(self, o: object) -> Num:
        if isinstance(o, (int, Fraction)):
            return Num(self.a - o, self.b, self.d)
        return self + (-self._o(o))

    def __rsub__(self, o: object) -> Num:
        return self._o(o) - self

    def __mul__(self, o: object) -> Num:
        if isinstance(o, (int, Fraction)):
            return Num(self.a * o, self.b * o, self.d)
        o = self._o(o)
        d = self._d(o)
        return Num(self.a * o.a + self.b * o.b * d, self.a * o.b + self.b * o.a, d)

    __rmul__ = __mul__

    def inverse(self) -> Num:
        n = self.a * self.a - self.b * self.b * self.d
        if n == 0:
            raise ZeroDivisionError("division by zero")
        return Num(self.a / n, -self.b / n, self.d)

    def __truediv__(self, o: object) -> Num:
        return self * self._o(o).inverse()

    def __rtruediv__(self, o: object) -> Num:
        return self._o(o) * self.inverse()

    def sign(self) -> int:
        sa = (self.a > 0) - (self.a < 0)
        sb = (self.b > 0) - (self.b < 0)
        if sb == 0 or sa == sb:
            return sa if sa else sb
        if sa == 0:
            return sb
        return sa if self.a * self.a > self.b * self.b * self.d else sb

    def __eq__(self, o: object) -> bool:
        return (self - o).sign() == 0

    def __hash__(self) -> int:   # a rational one hashes as its Fraction (they compare equal)
        return hash(self.a) if not self.b else hash((self.a, self.b))

    def __lt__(self, o: object) -> bool:
        return (self - o).sign() < 0

    def __le__(self, o: object) -> bool:
        return (self - o).sign() <= 0

    def __gt__(self, o: object) -> bool:
        return (self - o).sign() > 0

    def __ge__(self, o: object) -> bool:
        return (self - o).sign() >= 0

    def __repr__(self) -> str:
        return f"{self.a}" if not self.b else f"{self.a} + {self.b}*sqrt({self.d})"


def _is_square(q: Fraction) -> bool:
    n, m = q.numerator, q.denominator
    return n >= 0 and isqrt(n) ** 2 == n and isqrt(m) ** 2 == m


Number = Union[Fraction, Num]


class Field:
    """Q, or Q(theta) for a quadratic theta; reads the certificate's numbers into :class:`Num`."""

    def __init__(self, spec: object) -> None:
        self.d = Fraction(0)
        self.theta = Num(Fraction(0))
        if spec is None:
            self.degree = 1
            return
        if not isinstance(spec, dict):
            raise ValueError("field must be null or an object")
        poly = [parse_rational(c) for c in spec["minpoly"]]
        lo, hi = (parse_rational(c) for c in spec["interval"])
        self.degree = len(poly) - 1
        if self.degree != 2:
            raise NotImplementedError(f"unsupported: slope of degree {self.degree}")
        c0, c1, c2 = poly
        if c2 != 1:
            raise ValueError("minpoly must be monic")
        disc = c1 * c1 - 4 * c0
        if disc <= 0 or _is_square(disc):
            raise ValueError("minpoly is not irreducible with real roots")
        self.d = disc
        roots = [Num(-c1 / 2, Fraction(e, 2), disc) for e in (1, -1)]
        inside = [t for t in roots if lo <= t <= hi]
        if len(inside) != 1:
            raise ValueError("interval does not isolate one root")
        self.theta = inside[0]

    def num(self, text: object) -> Number:
        """A rational text, or (in a quadratic field) a coefficient list ``[c0, c1]``.

        Rational data stays a plain Fraction; only a quadratic field uses :class:`Num`.
        """
        if isinstance(text, list):
            if self.degree != 2 or len(text) != 2:
                raise ValueError(f"bad coefficient list {text!r}")
            c0, c1 = (parse_rational(c) for c in text)
            return Num(c0, Fraction(0), self.d) + self.theta * c1
        if self.degree == 1:
            return parse_rational(text)
        return Num(parse_rational(text), Fraction(0), self.d)
