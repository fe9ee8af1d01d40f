"""Certified enclosures of real algebraic sympy expressions by ``arb`` ball arithmetic.

:func:`enclose` walks a sympy expression built by the whitelist parser (rationals, ``+``,
``*``, rational powers, ``tan``/``sin``/``cos`` at rational multiples of pi) and returns
an ``arb`` ball that contains its exact value, or None for a shape it does not know.
:func:`certified_sign` raises the precision until the ball excludes 0, up to a bound:
it answers a sign only when the ball proves it, and None otherwise (the caller decides
what an undecided sign means; a float never does).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import sympy
from flint import arb, ctx, fmpq

__all__ = ["certified_sign", "enclose", "precision"]

_TRIG = {sympy.tan: "tan_pi", sympy.sin: "sin_pi", sympy.cos: "cos_pi"}


@contextmanager
def precision(bits: int) -> Iterator[None]:
    """Set FLINT's working precision for a block.

    (FLINT's context is process-wide; a ball stays a rigorous enclosure whatever the
    precision, so another thread changing it costs accuracy, never correctness.)
    """
    old = ctx.prec
    ctx.prec = bits
    try:
        yield
    finally:
        ctx.prec = old


def _fmpq(r: sympy.Rational) -> fmpq:
    return fmpq(int(r.p), int(r.q))


def _ball(expr: Any) -> arb | None:
    if isinstance(expr, sympy.Rational):
        return arb(_fmpq(expr))
    if expr is sympy.pi:
        return arb.pi()
    if isinstance(expr, sympy.Add | sympy.Mul):
        parts = [_ball(a) for a in expr.args]
        acc: Any = parts[0]
        for part in parts[1:]:
            if acc is None or part is None:
                return None
            acc = acc + part if isinstance(expr, sympy.Add) else acc * part
        return acc  # type: ignore[no-any-return]
    if isinstance(expr, sympy.Pow):
        base, exp = expr.args
        if not isinstance(exp, sympy.Rational):
            return None
        b: Any = _ball(base)
        if b is None:
            return None
        p, q = int(exp.p), int(exp.q)
        if q != 1:
            if not b > 0:
                return None
            b = b.root(q)
        if p < 0:
            if b.contains(0):
                return None
            b, p = 1 / b, -p
        return b**p  # type: ignore[no-any-return]
    for function, method in _TRIG.items():
        if isinstance(expr, function):
            c = expr.args[0] / sympy.pi
            if not isinstance(c, sympy.Rational):
                return None
            return getattr(arb(_fmpq(c)), method)()  # type: ignore[no-any-return]
    return None


def enclose(expr: sympy.Expr, prec: int) -> arb | None:
    """A ball containing the value of ``expr`` at ``prec`` bits, or None (unknown shape)."""
    with precision(prec):
        try:
            return _ball(expr)
        except (ValueError, ZeroDivisionError, OverflowError):
            return None


def certified_sign(expr: sympy.Expr, *, max_prec: int = 4096) -> int | None:
    """-1 or 1 when ball arithmetic proves it at some precision <= ``max_prec``, else None.

    >>> certified_sign(sympy.sqrt(2) - sympy.Rational(141421356237, 10**11))
    1
    """
    prec = 64
    while prec <= max_prec:
        ball = enclose(expr, prec)
        if ball is None:
            return None
        if ball > 0:
            return 1
        if ball < 0:
            return -1
        prec *= 4
    return None
