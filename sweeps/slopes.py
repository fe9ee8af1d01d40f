"""The slopes of a sweep: ``--slopes`` text to :class:`~sweeps.space.StartSlope` members.

A slope spec is one of

* ``grid:A:B:N``: ``N`` rationals evenly spaced from ``A`` to ``B`` inclusive (``N = 1``
  gives ``A``), with ``0 < A <= B``;
* ``surds``: the fixed list :data:`SURDS` of quadratic irrationals;
* ``angles:pi/8,pi/5``: angles ``alpha`` (from the wall normal, SPEC.md), each
  ``c*pi`` with ``0 < c < 1/2``, kept as ``"angle"`` in the spec;
* otherwise a comma list of exact slopes such as ``1/2,3/2,sqrt(2),root(5, 4)`` (a comma
  inside parentheses belongs to its call).

Every text goes through the whitelist parser of :mod:`solver.numbers.parse`; nothing is
evaluated.  Several specs add up, in order, without repeats.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import lru_cache

import sympy

from solver.errors import InvalidInput
from solver.numbers.exact import Number, from_sympy, is_positive, to_text
from solver.numbers.parse import parse_algebraic, parse_angle
from solver.numbers.ranges import parse_range
from sweeps.space import StartSlope

__all__ = ["MAX_SLOPES", "SURDS", "parse_slopes", "slope_value"]

MAX_SLOPES = 10_000
SURDS = ("sqrt(2)", "sqrt(3)", "sqrt(5)", "sqrt(2) - 1", "(1 + sqrt(5))/2", "2 - sqrt(3)")


def parse_slopes(specs: Iterable[str], *, field: str = "slopes") -> tuple[StartSlope, ...]:
    """Parse and check slope specs; every slope is exact, real algebraic and positive.

    >>> [s.text for s in parse_slopes(["grid:1/2:3/2:3", "sqrt(2)"])]
    ['1/2', '1', '3/2', 'sqrt(2)']
    """
    out: list[StartSlope] = []
    for spec in specs:
        if not isinstance(spec, str) or not spec.strip():
            raise InvalidInput("a slope spec must be a non-empty string", field=field)
        for slope in _one_spec(spec.strip(), field):
            if slope not in out:
                out.append(slope)
            if len(out) > MAX_SLOPES:
                raise InvalidInput(f"at most {MAX_SLOPES} slopes", field=field)
    if not out:
        raise InvalidInput("at least one slope is needed", field=field)
    for slope in out:
        _check(slope, field)
    return tuple(out)


def _one_spec(spec: str, field: str) -> list[StartSlope]:
    kind, _, rest = spec.partition(":")
    if kind == "grid":
        return _grid(rest, field)
    if kind == "surds" and not rest:
        return [StartSlope("slope", str(parse_algebraic(s, field=field))) for s in SURDS]
    if kind == "angles":
        texts = _split(rest, field)
        for t in texts:
            parse_angle(t, field=field)
        return [StartSlope("angle", t) for t in texts]
    return [StartSlope("slope", str(parse_algebraic(t, field=field))) for t in _split(spec, field)]


def _grid(rest: str, field: str) -> list[StartSlope]:
    grid = parse_range(rest, field=field, count=True)
    a, b, n = grid.lo, grid.hi, grid.n
    assert n is not None
    if not 0 < a <= b:
        raise InvalidInput(f"grid:A:B:N needs 0 < A <= B (got {to_text(a)}, {to_text(b)})",
                           field=field)
    if not 1 <= n <= MAX_SLOPES:
        raise InvalidInput(f"N of grid:A:B:N must be in [1, {MAX_SLOPES}] (got {n})",
                           field=field)
    return [StartSlope("slope", to_text(v)) for v in dict.fromkeys(grid.grid())]


def _split(text: str, field: str) -> list[str]:
    """Split at commas outside parentheses.

    >>> _split("1/2, root(5, 4)", "slopes")
    ['1/2', 'root(5, 4)']
    """
    items, depth, cur = [], 0, ""
    for ch in text:
        depth += {"(": 1, ")": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            items.append(cur.strip())
            cur = ""
        else:
            cur += ch
    items.append(cur.strip())
    if any(not i for i in items):
        raise InvalidInput(f"an empty item in the slope list {text!r}", field=field)
    return items


def _check(slope: StartSlope, field: str) -> None:
    expr = _expr(slope, field)
    if not is_positive(expr):
        raise InvalidInput(f"a slope must be > 0 (got {slope.text})", field=field)
    from_sympy(expr, where=field)


def _expr(slope: StartSlope, field: str) -> sympy.Expr:
    if slope.key == "angle":
        return parse_angle(slope.text, field=field)
    return parse_algebraic(slope.text, field=field)


@lru_cache(maxsize=4096)
def slope_value(slope: StartSlope) -> Number:
    """The exact slope ``s`` as the engine takes it (an ``mpq``, or an element of Q(s)).

    Cached per process: each worker builds a slope's number field once.
    """
    value, _ = from_sympy(_expr(slope, "start.slope"))
    return value
