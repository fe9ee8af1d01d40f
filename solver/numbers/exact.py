"""Exact numbers: rationals (gmpy2 ``mpq``) and elements of a real number field Q(s).

Every coordinate the engine meets lies in Q(s), where s is the slope: lengths and
``y0`` are rational, and the relative slopes are s and 1/s.  For a rational slope
the engine works in ``mpq`` alone.  For an irrational algebraic slope it works in
:class:`Algebraic`, a vector of rational coordinates over the power basis of a
:class:`NumberField`.

Sign decisions are exact.  A float evaluation decides when it is far from zero
(a filter with a proven error margin); otherwise the isolating interval of the
generator is refined by bisection until interval arithmetic decides.  A nonzero
element of a number field is never zero, so refinement always ends.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property
from typing import Union

import gmpy2
import sympy
from gmpy2 import mpq

from solver.errors import InvalidNumber

__all__ = [
    "Algebraic",
    "Number",
    "NumberField",
    "as_number",
    "as_rational",
    "from_sympy",
    "is_positive",
    "is_rational",
    "to_float",
    "to_text",
]

_X = sympy.Symbol("x")


class NumberField:
    """Q(theta) for a real algebraic theta, given by its minimal polynomial and a root interval.

    ``minpoly`` holds rational coefficients, lowest degree first, monic.  ``(lo, hi)``
    is a rational interval containing theta and no other root; it only shrinks.
    """

    def __init__(self, generator: sympy.Expr, minpoly: Sequence[mpq], lo: mpq, hi: mpq) -> None:
        self.generator = generator
        self.minpoly = tuple(minpoly)
        self.degree = len(self.minpoly) - 1
        self.lo, self.hi = lo, hi
        self.approx = float(sympy.N(generator, 30))
        self.inverses: dict[tuple[mpq, ...], Algebraic] = {}
        self.one = Algebraic(self, (mpq(1),) + (mpq(0),) * (self.degree - 1))
        self.theta = Algebraic(self, (mpq(0), mpq(1)) + (mpq(0),) * (self.degree - 2))

    def __repr__(self) -> str:
        return f"NumberField({self.generator})"

    def _minpoly_at(self, t: mpq) -> mpq:
        acc = mpq(0)
        for c in reversed(self.minpoly):
            acc = acc * t + c
        return acc

    def refine(self) -> None:
        """Halve the isolating interval of theta."""
        mid = (self.lo + self.hi) / 2
        f_mid = self._minpoly_at(mid)
        if f_mid == 0:  # impossible for an irreducible polynomial of degree >= 2
            raise ArithmeticError("minimal polynomial has a rational root")
        if (self._minpoly_at(self.lo) < 0) == (f_mid < 0):
            self.lo = mid
        else:
            self.hi = mid

    def element(self, value: Union[int, mpq]) -> Algebraic:
        return Algebraic(self, (mpq(value),) + (mpq(0),) * (self.degree - 1))

    @cached_property
    def _powers(self) -> list[sympy.Expr]:
        return [self.generator**i for i in range(self.degree)]


class Algebraic:
    """An element sum(c[i] * theta**i) of a :class:`NumberField`; immutable and hashable."""

    __slots__ = ("_hash", "coeffs", "field")

    def __init__(self, field: NumberField, coeffs: tuple[mpq, ...]) -> None:
        self.field = field
        self.coeffs = coeffs
        self._hash: int | None = None

    # -- coercion -------------------------------------------------------------------
    def _coerce(self, other: object) -> Algebraic | None:
        if isinstance(other, Algebraic):
            if other.field is not self.field:
                raise TypeError("numbers from different number fields")
            return other
        if isinstance(other, (int, type(mpq(0)))):
            return self.field.element(other)
        return None

    # -- arithmetic ------------------------------------------------------------------
    def __add__(self, other: object) -> Algebraic:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return Algebraic(self.field, tuple(a + b for a, b in zip(self.coeffs, o.coeffs)))

    __radd__ = __add__

    def __neg__(self) -> Algebraic:
        return Algebraic(self.field, tuple(-a for a in self.coeffs))

    def __sub__(self, other: object) -> Algebraic:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return Algebraic(self.field, tuple(a - b for a, b in zip(self.coeffs, o.coeffs)))

    def __rsub__(self, other: object) -> Algebraic:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return o - self

    def __mul__(self, other: object) -> Algebraic:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        n = self.field.degree
        if all(c == 0 for c in o.coeffs[1:]):
            k = o.coeffs[0]
            return Algebraic(self.field, tuple(a * k for a in self.coeffs))
        prod = [mpq(0)] * (2 * n - 1)
        for i, a in enumerate(self.coeffs):
            if a:
                for j, b in enumerate(o.coeffs):
                    prod[i + j] += a * b
        mp = self.field.minpoly
        for d in range(2 * n - 2, n - 1, -1):
            c = prod[d]
            if c:
                for j in range(n):
                    prod[d - n + j] -= c * mp[j]
        return Algebraic(self.field, tuple(prod[:n]))

    __rmul__ = __mul__

    def inverse(self) -> Algebraic:
        cache = self.field.inverses
        hit = cache.get(self.coeffs)
        if hit is None:
            hit = cache[self.coeffs] = self._inverse()
        return hit

    def _inverse(self) -> Algebraic:
        if not any(self.coeffs):
            raise ZeroDivisionError("division by zero in a number field")
        poly = sympy.Poly(list(reversed([sympy.Rational(int(c.numerator), int(c.denominator))
                                         for c in self.coeffs])), _X, domain="QQ")
        mod = sympy.Poly(list(reversed([sympy.Rational(int(c.numerator), int(c.denominator))
                                        for c in self.field.minpoly])), _X, domain="QQ")
        inv = sympy.invert(poly, mod).all_coeffs()[::-1]
        coeffs = [mpq(int(c.p), int(c.q)) for c in inv]
        coeffs += [mpq(0)] * (self.field.degree - len(coeffs))
        return Algebraic(self.field, tuple(coeffs))

    def __truediv__(self, other: object) -> Algebraic:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        if all(c == 0 for c in o.coeffs[1:]):
            k = o.coeffs[0]
            if k == 0:
                raise ZeroDivisionError("division by zero")
            return Algebraic(self.field, tuple(a / k for a in self.coeffs))
        return self * o.inverse()

    def __rtruediv__(self, other: object) -> Algebraic:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return o * self.inverse()

    # -- order -----------------------------------------------------------------------
    def sign(self) -> int:
        """Return -1, 0 or 1, exactly."""
        if not any(self.coeffs):
            return 0
        if all(c == 0 for c in self.coeffs[1:]):
            return 1 if self.coeffs[0] > 0 else -1
        s = self._float_sign()
        if s:
            return s
        field = self.field
        while True:
            lo, hi = self._enclose(field.lo, field.hi)
            if lo > 0:
                return 1
            if hi < 0:
                return -1
            field.refine()

    def _float_sign(self) -> int:
        t = self.field.approx
        try:
            terms = [float(c) * t**i for i, c in enumerate(self.coeffs)]
        except OverflowError:
            return 0
        value = math.fsum(terms)
        margin = 1e-9 * math.fsum(abs(x) for x in terms) + 1e-300
        if not math.isfinite(value) or not math.isfinite(margin) or abs(value) <= margin:
            return 0
        return 1 if value > 0 else -1

    def _enclose(self, lo: mpq, hi: mpq) -> tuple[mpq, mpq]:
        """An interval containing this element when theta lies in [lo, hi] (Horner)."""
        a = b = mpq(0)
        for c in reversed(self.coeffs):
            products = (a * lo, a * hi, b * lo, b * hi)
            a, b = min(products) + c, max(products) + c
        return a, b

    def _cmp(self, other: object) -> int | None:
        o = self._coerce(other)
        return None if o is None else (self - o).sign()

    def __lt__(self, other: object) -> bool:
        c = self._cmp(other)
        return NotImplemented if c is None else c < 0

    def __le__(self, other: object) -> bool:
        c = self._cmp(other)
        return NotImplemented if c is None else c <= 0

    def __gt__(self, other: object) -> bool:
        c = self._cmp(other)
        return NotImplemented if c is None else c > 0

    def __ge__(self, other: object) -> bool:
        c = self._cmp(other)
        return NotImplemented if c is None else c >= 0

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, (Algebraic, int, type(mpq(0)))):
            return NotImplemented
        o = self._coerce(other)
        return o is not None and o.coeffs == self.coeffs

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(self.coeffs)
        return self._hash

    def __floor__(self) -> int:
        guess = math.floor(float(self)) if math.isfinite(float(self)) else 0
        while self < guess:
            guess -= 1
        while self >= guess + 1:
            guess += 1
        return guess

    def __float__(self) -> float:
        t = self.field.approx
        return math.fsum(float(c) * t**i for i, c in enumerate(self.coeffs))

    def __abs__(self) -> Algebraic:
        return -self if self.sign() < 0 else self

    def to_sympy(self) -> sympy.Expr:
        powers = self.field._powers
        total = sum((_sympy_rational(c) * p for c, p in zip(self.coeffs, powers)), sympy.Integer(0))
        return sympy.radsimp(sympy.expand(total))

    def __repr__(self) -> str:
        return f"Algebraic({self.to_sympy()})"


Number = Union[mpq, Algebraic]


def _sympy_rational(q: mpq) -> sympy.Rational:
    return sympy.Rational(int(q.numerator), int(q.denominator))


def is_positive(expr: sympy.Expr) -> bool:
    """Whether a real algebraic ``expr`` is > 0: sympy's exact answer, else 60 digits.

    (The whitelist parser already rejects expressions it cannot tell from zero.)
    """
    if expr.is_positive is not None:
        return bool(expr.is_positive)
    return bool(sympy.N(expr, 60) > 0)


def from_sympy(expr: sympy.Expr, *, where: str = "") -> tuple[Number, NumberField | None]:
    """Turn an exact real algebraic sympy expression into a :data:`Number`.

    Returns the number and the field it lives in (``None`` for a rational).
    The field's generator is ``expr`` itself.  When sympy cannot find a minimal
    polynomial, :class:`~solver.errors.InvalidNumber` names the input field ``where``.

    >>> from_sympy(sympy.Rational(3, 7))
    (mpq(3,7), None)
    """
    expr = sympy.nsimplify(expr) if expr.is_Float else expr
    if expr.is_Rational:
        return mpq(int(expr.p), int(expr.q)), None
    try:
        poly = sympy.Poly(sympy.minimal_polynomial(expr, _X), _X, domain="QQ")
    except (NotImplementedError, ValueError) as exc:
        raise InvalidNumber(f"cannot compute an exact minimal polynomial for {expr}",
                            field=where) from exc
    if poly.degree() == 1:
        root = -poly.all_coeffs()[1] / poly.all_coeffs()[0]
        return mpq(int(root.p), int(root.q)), None
    monic = poly.monic()
    coeffs = [mpq(int(c.p), int(c.q)) for c in reversed(monic.all_coeffs())]
    value = sympy.N(expr, 50)
    for (lo, hi), _mult in monic.intervals():
        if lo <= value <= hi:
            break
    else:  # pragma: no cover - sympy guarantees an interval holds every real root
        raise ArithmeticError(f"no isolating interval found for {expr}")
    field = NumberField(expr, coeffs, mpq(int(lo.p), int(lo.q)), mpq(int(hi.p), int(hi.q)))
    return field.theta, field


def as_rational(x: Number) -> mpq | None:
    """``x`` as an ``mpq`` when it is rational (also inside a number field), else None."""
    if isinstance(x, Algebraic):
        return mpq(x.coeffs[0]) if not any(x.coeffs[1:]) else None
    return mpq(x)


def is_rational(x: Number) -> bool:
    """Whether ``x`` is a rational number (an ``mpq``, or a rational element of a field)."""
    return as_rational(x) is not None


def as_number(value: Union[int, mpq], field: NumberField | None) -> Number:
    """Embed a rational into ``field`` (or keep it an ``mpq`` when ``field`` is None)."""
    return mpq(value) if field is None else field.element(value)


def to_text(x: Number) -> str:
    """Exact text: ``"19/4"`` for a rational, a sympy-parseable expression otherwise."""
    if isinstance(x, Algebraic):
        if all(c == 0 for c in x.coeffs[1:]):
            return to_text(x.coeffs[0])
        return str(x.to_sympy())
    q = mpq(x)
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def to_float(x: Number) -> float:
    return float(x)


gmpy2.get_context().precision = 64
