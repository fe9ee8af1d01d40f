"""Exact numbers for the checker: rationals, one quadratic field Q(sqrt D), or (through
:mod:`certcheck.fields`) one field of higher degree.

Plain integers and :class:`fractions.Fraction` only.  An element is ``a + b*sqrt(D)``
with rational ``a, b`` and a fixed non-square integer ``D > 0`` (``D = 0`` for rational
data, where ``b`` stays 0), held as integers on one denominator (:class:`Num`).  Its sign
is decided exactly: when ``a`` and ``b`` differ in sign, compare ``a*a`` with ``b*b*D``.
Nothing here uses floats.

Certificates write a rational as text ``"p/q"``, a number ``a + b*sqrt(d)`` (an atlas's
algebraic range end and the vertices on its side) as the text of at most two terms
(:func:`parse_number`), and a field element as the list of its
coefficients over the basis ``(1, theta)``; the field is given by theta's monic minimal
polynomial ``[c0, c1, 1]`` and a rational interval ``[lo, hi]`` isolating theta.  A
field of degree ``n >= 3`` (a polynomial of ``n + 1`` coefficients, elements lists of
``n``) is :mod:`certcheck.fields`'s; its numbers are :class:`certcheck.fields.Alg`.
"""

from __future__ import annotations

import re
from fractions import Fraction
from math import gcd, isqrt
from typing import Union

from certcheck.fields import MAX_DEGREE, Alg, AlgField
from certcheck.ordered import Ordered

__all__ = ["Field", "Num", "Number", "parse_number", "parse_rational", "sign", "sign_at"]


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


def sign(x: Fraction | Num | Alg) -> int:
    """-1, 0 or 1, exactly."""
    if isinstance(x, (Num, Alg)):
        return x.sign()
    return (x > 0) - (x < 0)


class Num(Ordered):
    """``a + b*sqrt(d)``, held on one denominator: ``(p + r*sqrt(d)) / q`` with integers
    ``p, r, q``, ``q > 0``, ``gcd(p, r, q) = 1`` and ``r = 0`` when ``d = 0``, so that
    equal numbers have equal integers (``sqrt(d)`` is irrational for every ``d`` the
    checker reads: a squarefree radicand, or a field's non-square discriminant), and an
    integer ``d >= 0`` shared by all operands (checked).  A sum or product is a few
    integer products and one gcd; the same on two :class:`~fractions.Fraction`
    coefficients was a dozen gcds and objects, where the replay at a quadratic slope
    spent most of its time.  ``a`` and ``b`` read the coefficients as Fractions."""

    __slots__ = ("d", "p", "q", "r")

    def __init__(self, a: Fraction | int, b: Fraction | int = 0, d: Fraction | int = 0
                 ) -> None:
        a, b, d = Fraction(a), Fraction(b), Fraction(d)
        if d.denominator != 1 or d < 0:
            raise ValueError(f"sqrt({d}): the radicand must be an integer >= 0")
        q = a.denominator * b.denominator // gcd(a.denominator, b.denominator)
        self.p, self.r = a.numerator * (q // a.denominator), b.numerator * (q // b.denominator)
        self.q, self.d = q, int(d.numerator)
        if self.r and not self.d:
            raise ValueError("a multiple of sqrt(0)")

    @property
    def a(self) -> Fraction:
        return Fraction(self.p, self.q)

    @property
    def b(self) -> Fraction:
        return Fraction(self.r, self.q)

    def _d(self, o: Num) -> int:
        if o.r and self.r and o.d != self.d:
            raise ValueError("numbers from two different fields")
        return self.d if self.r else o.d

    def __add__(self, o: object) -> Num:
        return self._plus(o, 1)

    __radd__ = __add__

    def __sub__(self, o: object) -> Num:
        return self._plus(o, -1)

    def __rsub__(self, o: object) -> Num:
        return (-self)._plus(o, 1)

    def _plus(self, o: object, k: int) -> Num:
        """``self + k*o`` (``k`` is 1 or -1)."""
        q = self.q
        if type(o) is Num:
            oq = o.q
            return _num(self.p * oq + k * o.p * q, self.r * oq + k * o.r * q, q * oq,
                        self._d(o))
        if type(o) is int:
            return _num(self.p + k * o * q, self.r, q, self.d)
        if isinstance(o, Fraction):
            n, m = o.numerator, o.denominator
            return _num(self.p * m + k * n * q, self.r * m, q * m, self.d)
        return NotImplemented

    def __neg__(self) -> Num:
        return _num(-self.p, -self.r, self.q, self.d, reduced=True)

    def __mul__(self, o: object) -> Num:
        if type(o) is Num:
            d = self._d(o)
            return _num(self.p * o.p + self.r * o.r * d, self.p * o.r + self.r * o.p,
                        self.q * o.q, d)
        if type(o) is int:
            return _num(self.p * o, self.r * o, self.q, self.d)
        if isinstance(o, Fraction):
            n, m = o.numerator, o.denominator
            return _num(self.p * n, self.r * n, self.q * m, self.d)
        return NotImplemented

    __rmul__ = __mul__

    def inverse(self) -> Num:
        """``q / (p + r*sqrt(d)) = q*(p - r*sqrt(d)) / (p*p - r*r*d)``."""
        p, r, q = self.p, self.r, self.q
        n = p * p - r * r * self.d
        if n == 0:
            raise ZeroDivisionError("division by zero")
        if n < 0:
            p, r, n = -p, -r, -n
        return _num(q * p, -q * r, n, self.d)

    def __truediv__(self, o: object) -> Num:
        if isinstance(o, (int, Fraction)):
            return self * (1 / Fraction(o))
        if type(o) is Num:
            return self * o.inverse()
        return NotImplemented

    def __rtruediv__(self, o: object) -> Num:
        return self.inverse() * o

    def sign(self) -> int:
        """The sign of ``p + r*sqrt(d)`` (``q > 0``)."""
        return _surd_sign(self.p, self.r, self.d)

    def __eq__(self, o: object) -> bool:
        if type(o) is Num:
            return self.p == o.p and self.q == o.q and self.r == o.r and \
                (not self.r or self.d == o.d)
        if isinstance(o, (int, Fraction)):
            return not self.r and self.p * Fraction(o).denominator == Fraction(o).numerator * self.q
        return NotImplemented

    def __bool__(self) -> bool:
        return bool(self.p or self.r)

    def __hash__(self) -> int:   # a rational one hashes as its Fraction (they compare equal)
        return hash(Fraction(self.p, self.q)) if not self.r else hash((self.p, self.r, self.q))

    def __repr__(self) -> str:
        return f"{self.a}" if not self.r else f"{self.a} + {self.b}*sqrt({self.d})"


def sign_at(m: Number | int, n: Number | int, t: Number | int) -> int:
    """The sign of ``m + n*t``, on integers alone: with each number ``(p + r*sqrt(d))/q``,
    ``q_m*q_n*q_t*(m + n*t) = A + B*sqrt(d)``, where ``A = p_m*q_n*q_t + q_m*(p_n*p_t +
    r_n*r_t*d)`` and ``B = r_m*q_n*q_t + q_m*(p_n*r_t + r_n*p_t)`` (the replay's branch
    test at a piece's end; no number is built)."""
    mp, mr, mq, d1 = (m.p, m.r, m.q, m.d if m.r else 0) if type(m) is Num else _parts(m)
    np_, nr, nq, d2 = (n.p, n.r, n.q, n.d if n.r else 0) if type(n) is Num else _parts(n)
    tp, tr, tq, d3 = (t.p, t.r, t.q, t.d if t.r else 0) if type(t) is Num else _parts(t)
    d = d1 or d2 or d3
    if (d1 and d1 != d) or (d2 and d2 != d) or (d3 and d3 != d):
        raise ValueError("numbers from two different fields")
    s = nq * tq
    a = mp * s + mq * (np_ * tp + nr * tr * d)
    b = mr * s + mq * (np_ * tr + nr * tp)
    return _surd_sign(a, b, d)


def _surd_sign(a: int, b: int, d: int) -> int:
    """The sign of ``a + b*sqrt(d)`` for integers, ``d`` not a square: when ``a`` and
    ``b`` differ in sign, the one of larger square wins (``a*a`` against ``b*b*d``, never
    equal)."""
    sa = (a > 0) - (a < 0)
    sb = (b > 0) - (b < 0)
    if sb == 0 or sa == sb:
        return sa if sa else sb
    if sa == 0:
        return sb
    return sa if a * a > b * b * d else sb


def _parts(x: Number | int) -> tuple[int, int, int, int]:
    """``(p, r, q, d)`` of ``x = (p + r*sqrt(d))/q`` (``d = 0`` where ``r = 0``)."""
    if type(x) is Num:
        return (x.p, x.r, x.q, x.d) if x.r else (x.p, 0, x.q, 0)
    if type(x) is int:
        return x, 0, 1, 0
    if isinstance(x, Fraction):
        return x.numerator, 0, x.denominator, 0
    raise TypeError(f"not a number of the field: {x!r:.40}")


def _num(p: int, r: int, q: int, d: int, *, reduced: bool = False) -> Num:
    """``(p + r*sqrt(d)) / q`` (``q > 0``) with the common factor taken out."""
    x = object.__new__(Num)
    if not reduced:
        g = gcd(p, r, q)
        if g != 1:
            p, r, q = p // g, r // g, q // g
    x.p, x.r, x.q, x.d = p, r, q, d
    return x


def _is_square(q: Fraction) -> bool:
    n, m = q.numerator, q.denominator
    return n >= 0 and isqrt(n) ** 2 == n and isqrt(m) ** 2 == m


Number = Union[Fraction, Num, Alg]


class Field:
    """Q, Q(theta) for a quadratic theta (numbers :class:`Num`), or for theta of degree
    >= 3 (numbers :class:`certcheck.fields.Alg`, rationals staying Fractions); reads the
    certificate's numbers."""

    def __init__(self, spec: object) -> None:
        self.d = 0
        self.theta = Num(Fraction(0))
        self.alg: AlgField | None = None
        if spec is None:
            self.degree = 1
            return
        if not isinstance(spec, dict):
            raise ValueError("field must be null or an object")
        poly = [parse_rational(c) for c in spec["minpoly"]]
        lo, hi = (parse_rational(c) for c in spec["interval"])
        self.degree = len(poly) - 1
        self.minpoly, self.interval = poly, (lo, hi)
        if self.degree >= 3:   # any degree: certcheck.fields (its own sign argument)
            if len(poly) > MAX_DEGREE + 1:
                raise NotImplementedError(f"unsupported: slope of degree {self.degree} "
                                          f"(at most {MAX_DEGREE})")
            self.alg = AlgField(poly, lo, hi)
            self.theta = self.alg.theta()   # type: ignore[assignment]
            return
        if self.degree != 2:
            raise NotImplementedError(f"unsupported: slope of degree {self.degree}")
        c0, c1, c2 = poly
        if c2 != 1:
            raise ValueError("minpoly must be monic")
        disc = c1 * c1 - 4 * c0
        if disc <= 0 or _is_square(disc):
            raise ValueError("minpoly is not irreducible with real roots")
        # sqrt(n/m) = sqrt(n*m)/m: the radicand an integer (Num's), still no square
        self.d = disc.numerator * disc.denominator
        roots = [Num(-c1 / 2, Fraction(e, 2 * disc.denominator), self.d) for e in (1, -1)]
        inside = [t for t in roots if lo <= t <= hi]
        if len(inside) != 1:
            raise ValueError("interval does not isolate one root")
        self.theta = inside[0]

    def num(self, text: object) -> Number:
        """A rational text, or (in a quadratic field) a coefficient list ``[c0, c1]``.

        Rational data stays a plain Fraction; only a quadratic field uses :class:`Num`.
        """
        if self.alg is not None:
            if not isinstance(text, list):
                return parse_rational(text)
            if len(text) != self.degree:
                raise ValueError(f"bad coefficient list {text!r}")
            return self.alg.element([parse_rational(c) for c in text])
        if isinstance(text, list):
            if self.degree != 2 or len(text) != 2:
                raise ValueError(f"bad coefficient list {text!r}")
            c0, c1 = (parse_rational(c) for c in text)
            return Num(c0, Fraction(0), self.d) + self.theta * c1
        if self.degree == 1:
            return parse_rational(text)
        return Num(parse_rational(text), Fraction(0), self.d)
