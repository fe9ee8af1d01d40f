"""Two-parameter symbolic numbers: polynomials in the entry height ``y0`` and the slope ``s``.

The atlas runs the ordinary engine (:func:`solver.engine.run`) with ``y0`` and ``s``
replaced by :class:`Form` numbers, as :mod:`solver.symbolic` does for ``y0`` alone.  A
form is a finite sum ``sum c[j, e] * y0**j * s**e`` with ``j in {0, 1}`` and integer
``e`` (``u = 1/s`` is ``s**-1``); the engine only adds, subtracts, multiplies by the
relative slope ``s`` or ``1/s`` and by integers, so it never needs more.

Why every branch is a line in ``(y0, u)``.  Unfold the walls: the trajectory is the
line ``Y = y0 + u * X``.  A coordinate the engine holds is either a ``Y``-like value
where ``X`` is a wall constant (``y0 + c*u``) or an ``X``-like value where ``Y`` is a
wall constant (``s * (c - y0)``), possibly shifted by constants.  Every comparison
the engine makes is between values of the same kind, so the difference is
``s**m * (a + b*y0 + c*u)`` for one ``m``; since ``s > 0`` its sign is the sign of the
linear form ``a + b*y0 + c*u``.  :meth:`Form.linear` extracts ``(a, b, c)`` and raises
:class:`NonLinear` if a comparison is ever not of that shape (then the geometric
argument above would be wrong, and the atlas says so instead of guessing).

Each sign is decided at the region's exact representative point and recorded by the
region (:mod:`solver.atlas.region`), which shrinks to where that sign holds.
"""

from __future__ import annotations

import math
from typing import Any

from gmpy2 import mpq

from solver.numbers import as_rational
from solver.numbers.exact import to_text

__all__ = ["Degenerate", "Form", "NonLinear", "RunBudget"]

_ZERO = mpq(0)


class Degenerate(Exception):
    """The representative point lies exactly on a branch line that is not constant there."""


class NonLinear(ArithmeticError):
    """A comparison the engine made is not linear in ``(y0, u)`` (an internal error)."""


class RunBudget(Exception):
    """One symbolic run made more comparisons than its budget allows."""


def _clean(t: dict[tuple[int, int], Any]) -> dict[tuple[int, int], Any]:
    return {k: v for k, v in t.items() if v}


class Form:
    """``sum c * y0**j * s**e``; arithmetic with rationals and forms, signs via the region.

    A form with no ``y0`` and only ``s**0`` is a constant and hashes like its value,
    so the engine's vertex look-ups ``(u, w) in vertices`` work unchanged.
    """

    __slots__ = ("r", "t")

    def __init__(self, terms: dict[tuple[int, int], Any], region: Any) -> None:
        self.t, self.r = terms, region

    # -- arithmetic -------------------------------------------------------------------
    def _terms(self, o: object) -> dict[tuple[int, int], Any] | None:
        if isinstance(o, Form):
            return o.t
        if isinstance(o, (int, type(_ZERO))):
            return {(0, 0): mpq(o)} if o else {}
        return None

    def __add__(self, o: object) -> Form:
        ot = self._terms(o)
        if ot is None:
            return NotImplemented
        t = dict(self.t)
        for k, v in ot.items():
            t[k] = t.get(k, _ZERO) + v
        return Form(_clean(t), self.r)

    __radd__ = __add__

    def __neg__(self) -> Form:
        return Form({k: -v for k, v in self.t.items()}, self.r)

    def __sub__(self, o: object) -> Form:
        ot = self._terms(o)
        if ot is None:
            return NotImplemented
        t = dict(self.t)
        for k, v in ot.items():
            t[k] = t.get(k, _ZERO) - v
        return Form(_clean(t), self.r)

    def __rsub__(self, o: object) -> Form:
        return (-self) + o

    def __mul__(self, o: object) -> Form:
        if isinstance(o, Form):
            t: dict[tuple[int, int], Any] = {}
            for (j1, e1), v1 in self.t.items():
                for (j2, e2), v2 in o.t.items():
                    if j1 + j2 > 1:
                        raise NonLinear("the product of two forms in y0")
                    k = (j1 + j2, e1 + e2)
                    t[k] = t.get(k, _ZERO) + v1 * v2
            return Form(_clean(t), self.r)
        if isinstance(o, (int, type(_ZERO))):
            if not o:
                return Form({}, self.r)
            return Form({k: v * o for k, v in self.t.items()}, self.r)
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, o: object) -> Form:
        if isinstance(o, Form):
            if len(o.t) != 1 or next(iter(o.t))[0] != 0:
                raise NonLinear("division by a form that is not c * s**e")
            (_, e), c = next(iter(o.t.items()))
            return Form({(j, f - e): v / c for (j, f), v in self.t.items()}, self.r)
        return Form({k: v / o for k, v in self.t.items()}, self.r)  # type: ignore[operator]

    def __rtruediv__(self, o: object) -> Form:
        ot = self._terms(o)
        if ot is None:
            return NotImplemented
        return Form(ot, self.r) / self

    # -- the linear form of a comparison ----------------------------------------------
    def linear(self) -> tuple[Any, Any, Any]:
        """``(a, b, c)`` with ``self = s**m * (a + b*y0 + c*u)`` for some ``m``.

        >>> from gmpy2 import mpq
        >>> y0 = Form({(1, 0): mpq(1)}, None); s = Form({(0, 1): mpq(1)}, None)
        >>> (s * (3 - y0) - 2).linear()
        (mpq(3,1), mpq(-1,1), mpq(-2,1))
        """
        t = self.t
        if not t:
            return _ZERO, _ZERO, _ZERO
        ys = [e for (j, e) in t if j == 1]
        if len(ys) > 1:
            raise NonLinear(f"y0 appears with several powers of s: {self}")
        m = ys[0] if ys else max(e for (_, e) in t)
        a, b, c = t.get((0, m), _ZERO), t.get((1, m), _ZERO), t.get((0, m - 1), _ZERO)
        if (a != 0) + (b != 0) + (c != 0) != len(t):
            raise NonLinear(f"not s**m * (a + b*y0 + c/s): {self}")
        return a, b, c

    def at(self, y0: Any, s: Any) -> Any:
        """The exact value at a point."""
        return sum((v * (y0 if j else 1) * s**e for (j, e), v in self.t.items()), _ZERO)

    def constant(self) -> Any | None:
        """The value when the form is a constant, else None."""
        if not self.t:
            return _ZERO
        if len(self.t) == 1 and (0, 0) in self.t:
            return self.t[(0, 0)]
        return None

    # -- comparisons: decided at the region's representative, recorded as a half-plane --
    def _sign(self, o: object) -> int:
        d = self - o
        k = d.constant()
        if k is not None:
            return (k > 0) - (k < 0)
        return self.r.keep_sign(*d.linear())  # type: ignore[no-any-return]

    def __lt__(self, o: object) -> bool:
        return self._sign(o) < 0

    def __le__(self, o: object) -> bool:
        return self._sign(o) <= 0

    def __gt__(self, o: object) -> bool:
        return self._sign(o) > 0

    def __ge__(self, o: object) -> bool:
        return self._sign(o) >= 0

    def __eq__(self, o: object) -> bool:
        if self._terms(o) is None:
            return NotImplemented
        return self._sign(o) == 0

    def __ne__(self, o: object) -> bool:
        if self._terms(o) is None:
            return NotImplemented
        return self._sign(o) != 0

    def __bool__(self) -> bool:
        return self._sign(0) != 0

    def __hash__(self) -> int:
        k = self.constant()
        if k is None:
            raise TypeError("a varying form is not hashable")
        return hash(k)

    def __floor__(self) -> int:
        v = self.r.value(self)
        n = int(math.floor(v))  # noqa: RUF046
        if self.constant() is None:
            # strict on both sides: at an integer the engine takes another branch
            (self - n)._sign(0)
            (self - (n + 1))._sign(0)
        return n

    def __repr__(self) -> str:
        return text(self.t)


def text(terms: dict[tuple[int, int], Any]) -> str:
    """Exact text of a form in ``y0`` and ``s``.

    >>> from gmpy2 import mpq
    >>> text({(0, 0): mpq(6), (0, -1): mpq(-10), (1, 0): mpq(-1)})
    '6 - 10/s - y0'
    """
    out: list[tuple[int, str]] = []
    for (j, e), v in sorted(terms.items(), key=lambda kv: (kv[0][0], -kv[0][1])):
        q = as_rational(v)        # a field element with a rational value (an algebraic end)
        if q is None:             # an irrational coefficient: its exact text, in brackets
            mono = "*".join(p for p in ("y0" if j else "", "" if e == 0 else
                                        "s" if e == 1 else f"s**({e})") if p)
            out.append((1, f"({to_text(v)})" + (f"*{mono}" if mono else "")))
            continue
        if not q:
            continue
        sign, q = (-1 if q < 0 else 1), abs(q)
        num = str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
        y = "y0" if j else ""
        if e == 0:
            body = y or num
            if y and q != 1:
                body = f"{num}*{y}"
        elif e > 0:
            mono = "*".join(p for p in (y, "s" if e == 1 else f"s**({e})") if p)
            body = mono if q == 1 else f"{num}*{mono}"
        else:
            den = "s" if e == -1 else f"s**{-e}"
            top = (num if not y else (y if q == 1 else f"{num}*{y}"))
            body = f"{top}/{den}"
        out.append((sign, body))
    if not out:
        return "0"
    first = ("-" if out[0][0] < 0 else "") + out[0][1]
    return first + "".join((" - " if sg < 0 else " + ") + b for sg, b in out[1:])
