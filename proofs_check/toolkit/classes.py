"""Classes of cases as data: chains (k, lengths, turns, exits), slopes and heights."""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from solver.errors import InvalidChain, SelfIntersection
from solver.geometry import EXITS, TURNS, Chain
from solver.numbers.exact import Number, from_sympy, to_text
from solver.numbers.parse import parse_algebraic

HALVES = tuple(mpq(n, 2) for n in range(4, 9))     # 2, 5/2, ..., 4 (the paper's L_i >= 2)


INTEGERS = (mpq(2), mpq(3), mpq(4))


# -- classes of chains -------------------------------------------------------------------


def chains(ks: Sequence[int], values: Sequence[mpq], exits: Sequence[str] = EXITS,
           turns: Sequence[str] = TURNS) -> tuple[Chain, ...]:
    """Every valid chain with ``k in ks`` and lengths in ``values``, smallest first.

    Order: ``k``, then the total length, then the lengths, the turns and the exit.
    Self-touching chains are left out (SPEC rejects them).
    """
    return _chains(tuple(ks), tuple(values), tuple(exits), tuple(turns))


@lru_cache(maxsize=64)
def _chains(ks: tuple[int, ...], values: tuple[mpq, ...], exits: tuple[str, ...],
            turns: tuple[str, ...]) -> tuple[Chain, ...]:
    out = []
    for k in ks:
        for ls in sorted(itertools.product(values, repeat=k), key=lambda t: (sum(t), t)):
            for ts in itertools.product(turns, repeat=k - 1):
                for ex in exits:
                    try:
                        out.append(Chain.build(list(ls), list(ts), ex))
                    except SelfIntersection:
                        continue
    return tuple(out)


# -- slopes ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Slope:
    """A slope as the spec's text and the exact number the engine uses."""

    text: str
    value: Number

    @property
    def rational(self) -> bool:
        return not hasattr(self.value, "field")


@lru_cache(maxsize=64)
def slope(text: str) -> Slope:
    """``slope("3/2")``, ``slope("sqrt(6)")``: one number field per text, shared."""
    expr = parse_algebraic(text, field="slope")  # the whitelist parser, even for our own text
    value, _ = from_sympy(expr)
    return Slope(text, value)


def rel_slope(s: mpq, i: int) -> mpq:
    """The relative slope in segment ``R_i`` (1-based): ``s`` if i is odd, ``1/s`` if even."""
    return s if i % 2 == 1 else 1 / s


BUDGET = 1_000                      # junction crossings per run for irrational slopes


Y0S = tuple(sorted({mpq(n, d) for d in range(2, 7) for n in range(1, d)},
                   key=lambda q: (q.denominator, q)))   # 1/2, 1/3, 2/3, 1/4, ...


def texts(values: Sequence[Any]) -> str:
    return "{" + ", ".join(to_text(v) if not isinstance(v, str) else v for v in values) + "}"


def klass(ks: Sequence[int], values: Sequence[mpq], slopes: Sequence[str], *,
           exits: str = "end/left/right", heights: str = "every y0 in (0,1) by the exact "
           "partition") -> str:
    return (f"chains with k in {texts(ks)}, lengths in {texts(values)}, every turn sequence, "
            f"exit {exits}; slope in {texts(slopes)}; {heights}")


def height(q: mpq) -> int:
    return max(abs(int(mpq(q).numerator)), int(mpq(q).denominator))


def rats(limit: int) -> list[mpq]:
    qs = {mpq(p, q) for p in range(1, limit + 1) for q in range(1, limit + 1)}
    return sorted(qs, key=lambda q: (height(q), q))


def sorted_chains(lengths: list[mpq], ks: tuple[int, ...], exits: tuple[str, ...] = ("end",)
            ) -> list[Chain]:
    """The valid chains with ``k in ks``, smallest first."""
    out = list(chain_class(lengths, 0, ks=ks, exits=exits))
    out.sort(key=lambda c: (c.k, sum(height(x) for x in c.lengths), c.lengths, c.turns))
    return out


GRID_Y0 = [mpq(j, 12) for j in range(1, 12)]


def chain_class(lengths: Iterable[Any], max_k: int, *, ks: Iterable[int] | None = None,
                exits: tuple[str, ...] = ("end", "left", "right")) -> Iterator[Chain]:
    """Every valid chain with ``k <= max_k`` (or ``k in ks``), the given lengths, all turns,
    the given exits."""
    lengths = list(lengths)
    for k in (range(1, max_k + 1) if ks is None else ks):
        for ls in itertools.product(lengths, repeat=k):
            for turns in itertools.product(("left", "right"), repeat=k - 1):
                for exit_ in exits:
                    try:
                        yield Chain.build([mpq(x) for x in ls], list(turns), exit_)
                    except InvalidChain:
                        continue
