"""The common face of an element of a real number field Q(theta).

:class:`Algebraic` is the type every caller sees (``isinstance(x, Algebraic)``); two
representations implement it:

* :class:`~solver.numbers.quadratic.Quadratic`, ``a + b*sqrt(d)`` with ``mpq`` ``a, b``
  and a positive non-square integer ``d``, for fields of degree 2 (``sqrt(2)``,
  ``tan(pi/8)``, ``1+sqrt(2)``).  Its sign compares squares, its floor takes one integer
  square root: exact, no float, a cost that does not grow with the size of the number.
* :class:`~solver.numbers.polynomial.Polynomial`, a python-flint ``fmpq_poly`` reduced
  modulo the minimal polynomial, for degrees >= 3 (``2**(1/3)``, ``tan(pi/7)``).  Its
  sign and floor come from ``arb`` ball arithmetic at a precision raised until the ball
  decides; an element is zero exactly when all its coefficients are.

Both keep ``coeffs``: the rational coordinates over the power basis ``1, theta, ...``
of the field's generator.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from gmpy2 import mpq

if TYPE_CHECKING:
    import sympy

    from solver.numbers.exact import NumberField

__all__ = ["MPQ", "Algebraic", "sympy_rational"]

MPQ = type(mpq(0))


def sympy_rational(q: Any) -> sympy.Rational:
    import sympy  # loaded on first use: a rational spec never needs it

    return sympy.Rational(int(q.numerator), int(q.denominator))


class Algebraic:
    """An element of a :class:`~solver.numbers.exact.NumberField`; immutable and hashable.

    Subclasses give the arithmetic, ``sign``, ``__floor__``, ``__float__`` and ``coeffs``.
    """

    __slots__ = ()
    field: NumberField

    # -- provided by the representations -------------------------------------------------
    @property
    def coeffs(self) -> tuple[mpq, ...]:  # pragma: no cover - abstract
        raise NotImplementedError

    def sign(self) -> int:  # pragma: no cover - abstract
        raise NotImplementedError

    def _sign_minus(self, other: object) -> int | None:  # pragma: no cover - abstract
        raise NotImplementedError

    def inverse(self) -> Algebraic:  # pragma: no cover - abstract
        raise NotImplementedError

    def __add__(self, other: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    __radd__ = __add__

    def __sub__(self, other: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def __rsub__(self, other: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def __mul__(self, other: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    __rmul__ = __mul__

    def __truediv__(self, other: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def __rtruediv__(self, other: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def __neg__(self) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def __floor__(self) -> int:  # pragma: no cover - abstract
        raise NotImplementedError

    def __float__(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- order, from the sign of a difference ----------------------------------------------
    def __lt__(self, other: object) -> bool:
        c = self._sign_minus(other)
        return NotImplemented if c is None else c < 0

    def __le__(self, other: object) -> bool:
        c = self._sign_minus(other)
        return NotImplemented if c is None else c <= 0

    def __gt__(self, other: object) -> bool:
        c = self._sign_minus(other)
        return NotImplemented if c is None else c > 0

    def __ge__(self, other: object) -> bool:
        c = self._sign_minus(other)
        return NotImplemented if c is None else c >= 0

    def __pow__(self, n: int) -> Any:
        """An integer power, by repeated squaring (a negative one through the inverse)."""
        if not isinstance(n, int):
            return NotImplemented
        base: Any = self if n >= 0 else self.inverse()
        out: Any = self.field.one
        n = abs(n)
        while n:
            if n & 1:
                out = out * base
            base = base * base
            n >>= 1
        return out

    def __abs__(self) -> Any:
        return -self if self.sign() < 0 else self

    def __ceil__(self) -> int:
        return -(-self).__floor__()  # type: ignore[no-any-return]

    # -- output ------------------------------------------------------------------------------
    def to_sympy(self) -> sympy.Expr:
        import sympy

        powers = self.field.powers
        total = sum((sympy_rational(c) * p for c, p in zip(self.coeffs, powers)),
                    sympy.Integer(0))
        return sympy.radsimp(sympy.expand(total))

    def __repr__(self) -> str:
        return f"Algebraic({self.to_sympy()})"
