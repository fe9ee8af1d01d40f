"""Number fields of degree >= 3: python-flint ``fmpq_poly`` modulo the minimal polynomial.

Arithmetic is FLINT's (reduction by the monic minimal polynomial, inverses by the
extended Euclidean algorithm).  A sign or a floor is decided by ``arb`` balls: the
element is evaluated on a certified enclosure of theta, and the precision doubles until
the ball lies on one side of 0 (of an integer).  A nonzero element of the field is never
zero, and an irrational one never an integer, so the loop ends; the zero test itself is
exact (all coefficients are 0).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import gmpy2
from flint import arb, ctx, fmpq, fmpq_poly, fmpz_poly
from gmpy2 import mpq

from solver.numbers.algebraic import MPQ, Algebraic
from solver.numbers.certified import precision

if TYPE_CHECKING:
    from solver.numbers.exact import NumberField

__all__ = ["Polynomial", "to_fmpq"]

_MPZ = type(gmpy2.mpz(0))
MAX_PRECISION = 1 << 20  # bits; never reached for a nonzero element of bounded size


def to_fmpq(q: Any) -> fmpq:
    if isinstance(q, int):
        return fmpq(q)
    return fmpq(int(q.numerator), int(q.denominator))


def _scalar(o: Any) -> Any:
    """A rational operand as FLINT takes it, or None for anything else."""
    if isinstance(o, int):
        return o
    if isinstance(o, (MPQ, _MPZ)):
        return to_fmpq(o)
    return None


def _rebuild(field: NumberField, pairs: tuple[tuple[int, int], ...]) -> Polynomial:
    return Polynomial(field, fmpq_poly([fmpq(p, q) for p, q in pairs]))


def _start_precision(num: fmpz_poly) -> int:
    """32 bits plus the height bits of a numerator, at least 64, rounded up to a power of
    two (so that the enclosures of theta, cached per precision, are shared).  Only the
    number of retries depends on it, never the answer."""
    need = 32 + num.height_bits()
    prec = 64
    while prec < need:
        prec *= 2
    return prec


def _sign(field: NumberField, p: fmpq_poly) -> int:
    """The sign of ``p(theta)``: exact for a constant, else the first ball that decides."""
    if p.degree() <= 0:
        c = p[0]
        return 1 if c > 0 else (-1 if c < 0 else 0)
    num = p.numer()  # same sign as p: the common denominator is positive
    prec = _start_precision(num)  # cancellation between big coefficients needs their bits
    while prec <= MAX_PRECISION:
        theta = field.theta_ball(prec)
        old = ctx.prec
        ctx.prec = prec
        try:
            v = num(theta)
        finally:
            ctx.prec = old
        if v > 0:
            return 1
        if v < 0:
            return -1
        prec *= 2
    raise ArithmeticError("sign undecided at the maximal precision")  # pragma: no cover


class Polynomial(Algebraic):
    """``p(theta)`` for an ``fmpq_poly`` ``p`` of degree < the field's degree."""

    __slots__ = ("_key", "field", "p")

    def __init__(self, field: NumberField, p: fmpq_poly) -> None:
        self.field = field
        self.p = p
        self._key: tuple[fmpq, ...] | None = None

    def __reduce__(self) -> tuple[object, tuple[object, ...]]:
        pairs = tuple((int(c.p), int(c.q)) for c in self.p.coeffs())
        return _rebuild, (self.field, pairs)

    def _same(self, o: Polynomial) -> fmpq_poly:
        if o.field is not self.field:
            raise TypeError("numbers from different number fields")
        return o.p

    # -- arithmetic ------------------------------------------------------------------------
    def __add__(self, o: Any) -> Any:
        if type(o) is Polynomial:
            return Polynomial(self.field, self.p + self._same(o))
        s = _scalar(o)
        return NotImplemented if s is None else Polynomial(self.field, self.p + s)

    __radd__ = __add__

    def __sub__(self, o: Any) -> Any:
        if type(o) is Polynomial:
            return Polynomial(self.field, self.p - self._same(o))
        s = _scalar(o)
        return NotImplemented if s is None else Polynomial(self.field, self.p - s)

    def __rsub__(self, o: Any) -> Any:
        s = _scalar(o)
        return NotImplemented if s is None else Polynomial(self.field, s - self.p)

    def __neg__(self) -> Polynomial:
        return Polynomial(self.field, -self.p)

    def __mul__(self, o: Any) -> Any:
        if type(o) is Polynomial:
            return Polynomial(self.field, (self.p * self._same(o)) % self.field.modulus)
        s = _scalar(o)
        return NotImplemented if s is None else Polynomial(self.field, self.p * s)

    __rmul__ = __mul__

    def inverse(self) -> Polynomial:
        if self.p.is_zero():
            raise ZeroDivisionError("division by zero in a number field")
        g, s, _t = self.p.xgcd(self.field.modulus)
        if g != 1:  # pragma: no cover - the minimal polynomial is irreducible
            raise ArithmeticError("the minimal polynomial is not irreducible")
        return Polynomial(self.field, s)

    def __truediv__(self, o: Any) -> Any:
        if type(o) is Polynomial:
            self._same(o)
            return self * o.inverse()
        s = _scalar(o)
        if s is None:
            return NotImplemented
        if s == 0:
            raise ZeroDivisionError("division by zero")
        return Polynomial(self.field, self.p / s)

    def __rtruediv__(self, o: Any) -> Any:
        s = _scalar(o)
        return NotImplemented if s is None else self.inverse() * o

    # -- order and equality ----------------------------------------------------------------
    def ball(self, prec: int) -> arb:
        """A certified enclosure of this element at working precision ``prec`` (bits)."""
        return self.field.evaluate(self.p, prec)

    def sign(self) -> int:
        """Return -1, 0 or 1, exactly."""
        return _sign(self.field, self.p)

    def _sign_minus(self, o: object) -> int | None:
        if type(o) is Polynomial:
            return _sign(self.field, self.p - self._same(o))
        s = _scalar(o)
        return None if s is None else _sign(self.field, self.p - s)

    def __bool__(self) -> bool:
        return not self.p.is_zero()

    def __eq__(self, o: object) -> bool:
        if type(o) is Polynomial:
            return o.field is self.field and bool(self.p == o.p)
        s = _scalar(o)
        if s is None:
            return NotImplemented
        return self.p.degree() <= 0 and self.p[0] == s

    def __ne__(self, o: object) -> bool:
        eq = self.__eq__(o)
        return eq if eq is NotImplemented else not eq

    def __hash__(self) -> int:
        if self.p.degree() <= 0:
            c = self.p[0]
            return hash(mpq(int(c.p), int(c.q)))  # like the rational it equals
        if self._key is None:
            self._key = tuple(self.p.coeffs())
        return hash(self._key)

    def __floor__(self) -> int:
        p = self.p
        if p.degree() <= 0:
            c = p[0]
            return int(c.p) // int(c.q)
        # start with room for the integer part (the coefficients' height bounds it, up
        # to the field's size), in powers of two so the enclosures of theta are reused;
        # when the ball is still too wide, cover the magnitude it shows, then double
        num, den = p.numer(), p.denom()
        prec = _start_precision(num)
        field = self.field
        while prec <= MAX_PRECISION:
            theta = field.theta_ball(prec)
            old = ctx.prec
            ctx.prec = prec
            try:
                v = num(theta) / den
                n = v.floor().unique_fmpz() if not v.contains_integer() else None
                if n is not None:
                    return int(n)
                top = v.abs_upper().ceil().unique_fmpz() if v.is_finite() else None
            finally:
                ctx.prec = old
            bits = int(top).bit_length() if top is not None else prec
            prec *= 2
            while prec < 64 + bits:
                prec *= 2
        raise ArithmeticError("floor undecided at the maximal precision")  # pragma: no cover

    def __float__(self) -> float:
        ball = self.field.evaluate(self.p, 128)
        with precision(128):
            return float(ball.mid())

    # -- views -------------------------------------------------------------------------------
    @property
    def coeffs(self) -> tuple[mpq, ...]:
        cs = [mpq(int(c.p), int(c.q)) for c in self.p.coeffs()]
        return tuple(cs + [mpq(0)] * (self.field.degree - len(cs)))
