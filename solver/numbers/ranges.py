"""Range text ``A:B`` or ``A:B:N``: exact ends, and ``N`` evenly spaced values.

The one parser of a range typed on a command line (``--slope-range 1:2``,
``--slopes 1/2:3:8``, ``--k 1:3``, ``grid:A:B:N`` of a sweep).  Each end goes through
the whitelist parser :func:`solver.numbers.parse.parse_rational`; nothing is evaluated.
A caller checks its own bounds (``0 < A < B``, a cap on ``N``) and names its field.
"""

from __future__ import annotations

from dataclasses import dataclass

from gmpy2 import mpq

from solver.errors import InvalidInput
from solver.numbers.parse import parse_rational

__all__ = ["Range", "parse_range"]


@dataclass(frozen=True)
class Range:
    """Exact ends ``lo`` and ``hi`` (as typed: ``lo > hi`` is the caller's to refuse) and
    the count ``n`` of a grid (``None`` for a plain ``A:B``)."""

    lo: mpq
    hi: mpq
    n: int | None = None

    def grid(self) -> list[mpq]:
        """``n`` values evenly spaced from ``lo`` to ``hi`` inclusive (``n = 1``: ``[lo]``).

        >>> [str(x) for x in Range(mpq(1), mpq(2), 3).grid()]
        ['1', '3/2', '2']
        """
        if self.n is None or self.n < 1:
            raise ValueError("a grid needs a count n >= 1")
        if self.n == 1:
            return [self.lo]
        return [self.lo + (self.hi - self.lo) * mpq(j, self.n - 1) for j in range(self.n)]


def parse_range(text: object, *, field: str, count: bool = False, single: bool = False,
                integer: bool = False) -> Range:
    """Parse ``A:B`` (``count``: ``A:B:N``) into a :class:`Range`, naming ``field``.

    ``single`` also takes a lone ``A`` as ``A:A``; ``integer`` wants integer ends.
    Raises :class:`~solver.errors.InvalidInput` (or ``InvalidNumber``) with ``field``.

    >>> parse_range("1/2:3", field="slopes")
    Range(lo=mpq(1,2), hi=mpq(3,1), n=None)
    >>> parse_range("1:2:5", field="slopes", count=True).n
    5
    >>> parse_range("4", field="k", single=True, integer=True)
    Range(lo=mpq(4,1), hi=mpq(4,1), n=None)
    """
    kind = "integers" if integer else "exact rationals"
    shape = "A:B:N" if count else ("A:B or A" if single else "A:B")
    if not isinstance(text, str):
        raise InvalidInput(f"must be {shape} with {kind} (got {text!r})", field=field)
    parts = [p.strip() for p in text.split(":")]
    if single and len(parts) == 1 and not count:
        parts *= 2
    if len(parts) != (3 if count else 2) or not all(parts):
        raise InvalidInput(f"must be {shape} with {kind} (got {text!r})", field=field)
    lo, hi = (mpq(parse_rational(p, field=field)) for p in parts[:2])
    if integer and (lo.denominator != 1 or hi.denominator != 1):
        raise InvalidInput(f"must be {shape} with integers (got {text!r})", field=field)
    n = None
    if count:
        value = mpq(parse_rational(parts[2], field=field))
        if value.denominator != 1:
            raise InvalidInput(f"N of {shape} must be an integer (got {parts[2]!r})",
                               field=field)
        n = int(value)
    return Range(lo, hi, n)
