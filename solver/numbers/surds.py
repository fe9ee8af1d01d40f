"""The parser's fast path for slopes in one quadratic field Q(sqrt(d)): no sympy.

``parse_surd(value, field=...)`` reads the text with the whitelist parser's own lexer,
shape and static checks (so a bad text fails with the very error ``parse_algebraic``
gives), then evaluates the tree as exact values ``a + b*sqrt(d)``: rationals, ``+ - * /``,
integer powers, ``sqrt(x)``, ``root(x, 2)`` and ``x**(p/2)`` of a positive rational
``x`` (``sqrt(p/q) = c*sqrt(e)/q`` with ``p*q = c*c*e``, ``e`` squarefree, found by
trial division).  The result is :func:`~solver.numbers.exact.quadratic_number` of the
value: the same number, in the same interned field, that ``from_sympy`` gives for the
expression ``parse_algebraic`` builds, whose text ``to_text`` prints as sympy does.

That holds because the fast path only goes where sympy's automatic evaluation gives the
canonical ``a + b*sqrt(d)`` at every step (a sum of such terms collects, a rational
factor distributes, ``sqrt(d)*sqrt(d)`` is ``d``, ``(c*sqrt(d))**n`` and ``1/(c*sqrt(d))``
evaluate).  Everything else returns None, and the caller takes the sympy path, which
then also gives its own answers and errors: a product or quotient of two sums
(``(1+sqrt(2))*(1-sqrt(2))`` stays unexpanded in sympy), a power of a sum, two
radicands (``sqrt(2)+sqrt(3)``), a nested or negative radicand, a radicand with
``p*q >= 2**30`` (where sympy may not find the square part), other roots and trig
functions, or numbers past ``_MAX_BITS``, well inside every size cap of the parser.
"""

from __future__ import annotations

import ast
from functools import lru_cache

from gmpy2 import mpq

from solver.numbers.exact import Number, quadratic_number
from solver.numbers.parse import _NEED_ALGEBRAIC, MAX_TEXT_LENGTH, _callee, _text, _Walker
from solver.numbers.quadratic import square_part

__all__ = ["parse_surd"]

_MAX_BITS = 256  # bits of a, b and d together in any value met (the parser's caps: 1000+)

_Surd = tuple[mpq, mpq, int]  # a + b*sqrt(d); a rational has b == 0 and d == 1


class _Fallback(Exception):
    """Internal: the text is not for the fast path; the sympy path decides it."""


def parse_surd(value: object, *, field: str) -> Number | None:
    """The slope ``value`` denotes, when it lies in one quadratic field; else None.

    Raises the parser's :class:`~solver.errors.InvalidNumber` for a text the whitelist
    rejects.  Texts are cached, as ``parse_algebraic`` caches them.
    """
    if not isinstance(value, str) or len(value) > MAX_TEXT_LENGTH:
        return None
    return _parse_surd(value, field)


@lru_cache(maxsize=1024)
def _parse_surd(value: str, field: str) -> Number | None:
    walker = _Walker(_text(value, field), field, _NEED_ALGEBRAIC)
    walker.check_algebraic(walker.body)  # parse_algebraic's static checks, in its order
    try:
        a, b, d = _Evaluator(walker).value(walker.body)
    except _Fallback:
        return None
    return quadratic_number(a, b, d)[0]


def _bits(q: mpq) -> int:
    return int(q.numerator).bit_length() + int(q.denominator).bit_length()


def _checked(a: mpq, b: mpq, d: int) -> _Surd:
    if not b:
        b, d = mpq(0), 1
    if _bits(a) + _bits(b) + d.bit_length() > _MAX_BITS:
        raise _Fallback
    return a, b, d


def _sqrt(x: _Surd) -> _Surd:
    a, b, _d = x
    if b or a <= 0:
        raise _Fallback  # nested, or the sympy path's error (negative) or its 0
    split = square_part(int(a.numerator) * int(a.denominator))
    if split is None:
        raise _Fallback
    c, e = split
    coefficient = mpq(c, int(a.denominator))
    return _checked(coefficient, mpq(0), 1) if e == 1 else _checked(mpq(0), coefficient, e)


def _power(x: _Surd, n: int) -> _Surd:
    a, b, d = x
    if b and a:  # sympy keeps (a + b*sqrt(d))**n unexpanded
        if n == 1:
            return x
        if n == 0:
            return _checked(mpq(1), mpq(0), 1)
        raise _Fallback
    if (_bits(a) + _bits(b) + d.bit_length()) * abs(n) > 2 * _MAX_BITS:
        raise _Fallback  # before computing it
    if not b:
        if a == 0 and n < 0:
            raise _Fallback  # the sympy path's division by zero
        return _checked(a**n, mpq(0), 1)
    if n < 0 and b < 0:
        raise _Fallback  # the sympy path's error: a negative power of a negative surd
    # (b*sqrt(d))**n = b**n * d**((n - 1)/2) * sqrt(d) for odd n, (b*b*d)**(n/2) for even
    if n % 2 == 0:
        return _checked((b * b * d) ** (n // 2), mpq(0), 1)
    return _checked(mpq(0), b**n * mpq(d) ** ((n - 1) // 2), d)


def _mul(x: _Surd, y: _Surd) -> _Surd:
    (a, b, d), (c, e, f) = x, y
    if not b:
        return _checked(a * c, a * e, f)
    if not e:
        return _checked(a * c, b * c, d)
    if a or c or d != f:
        raise _Fallback  # sympy keeps a product with a sum unexpanded
    return _checked(b * e * d, mpq(0), 1)


class _Evaluator:
    """The values of the subtrees of one parse, as ``a + b*sqrt(d)``."""

    def __init__(self, walker: _Walker) -> None:
        self.walker = walker

    def value(self, node: ast.expr) -> _Surd:
        walker = self.walker
        constant = walker.pi_constant(node)
        if constant is not None:
            return _checked(constant, mpq(0), 1)
        if isinstance(node, ast.Constant):
            return _checked(walker.literals[id(node)], mpq(0), 1)
        if isinstance(node, ast.UnaryOp):
            a, b, d = self.value(node.operand)
            return (-a, -b, d) if isinstance(node.op, ast.USub) else (a, b, d)
        if isinstance(node, ast.BinOp):
            return self.binary(node)
        if isinstance(node, ast.Call):
            name = _callee(node)
            if name == "sqrt" or (name == "root" and walker.degree(node) == 2):
                return _sqrt(self.value(node.args[0]))
        raise _Fallback

    def binary(self, node: ast.BinOp) -> _Surd:
        left = self.value(node.left)
        if isinstance(node.op, ast.Pow):
            exponent = self.walker.exponent(node)
            if exponent.denominator == 1:
                return _power(left, int(exponent.numerator))
            if exponent.denominator == 2:
                return _power(_sqrt(left), int(exponent.numerator))
            raise _Fallback
        right = self.value(node.right)
        (a, b, d), (c, e, f) = left, right
        if isinstance(node.op, ast.Add | ast.Sub):
            if b and e and d != f:
                raise _Fallback  # two radicands
            sign = 1 if isinstance(node.op, ast.Add) else -1
            return _checked(a + sign * c, b + sign * e, f if e else d)
        if isinstance(node.op, ast.Mult):
            return _mul(left, right)
        if c and e:  # a quotient by a sum stays unsimplified in sympy
            raise _Fallback
        if not e:
            if not c:
                raise _Fallback  # the sympy path's division by zero
            return _checked(a / c, b / c, d)
        # x / (e*sqrt(f)) = x * sqrt(f) / (e*f)
        return _mul(left, (mpq(0), 1 / (e * f), f))
