"""Classes of cases as data: chains (k, lengths, turns, exits), slopes and heights."""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from solver.errors import InvalidChain
from solver.geometry import EXITS, TURNS, Chain
from solver.numbers import is_rational
from solver.numbers.exact import Number, from_sympy, to_text
from solver.numbers.parse import parse_algebraic

HALVES = tuple(mpq(n, 2) for n in range(4, 9))  # 2, 5/2, ..., 4 (the paper's L_i >= 2)


INTEGERS = (mpq(2), mpq(3), mpq(4))


# -- classes of chains -------------------------------------------------------------------


@dataclass(frozen=True)
class ChainClass:
    """A finite class of chains, as data: every ``k`` in ``ks``, every choice of lengths
    from ``lengths``, every turn sequence from ``turns`` and every exit in ``exits``.

    :meth:`chains` lists its valid members (SPEC rejects self-touching chains) smallest
    first: by ``k``, then the total length, the lengths, the turns and the exit.  Anyone
    can rebuild the class from :meth:`as_json` and rerun a check over it.
    """

    ks: tuple[int, ...]
    lengths: tuple[mpq, ...]
    exits: tuple[str, ...] = tuple(EXITS)
    turns: tuple[str, ...] = tuple(TURNS)

    def chains(self) -> tuple[Chain, ...]:
        return _members(self)

    def as_json(self) -> dict[str, Any]:
        return {
            "k": list(self.ks),
            "lengths": [to_text(x) for x in self.lengths],
            "turns": list(self.turns),
            "exits": list(self.exits),
        }


@lru_cache(maxsize=64)
def _members(cls: ChainClass) -> tuple[Chain, ...]:
    out = []
    for k in cls.ks:
        for ls in sorted(itertools.product(cls.lengths, repeat=k), key=lambda t: (sum(t), t)):
            for ts in itertools.product(cls.turns, repeat=k - 1):
                for ex in cls.exits:
                    try:
                        out.append(Chain.build(list(ls), list(ts), ex))
                    except InvalidChain:
                        continue
    return tuple(out)


def chains(
    ks: Iterable[int],
    values: Iterable[Any],
    exits: Sequence[str] = EXITS,
    turns: Sequence[str] = TURNS,
) -> tuple[Chain, ...]:
    """The members of ``ChainClass(ks, values, exits, turns)``, smallest first."""
    return ChainClass(tuple(ks), tuple(mpq(x) for x in values), tuple(exits), tuple(turns)).chains()


# -- slopes ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Slope:
    """A slope as the spec's text and the exact number the engine uses."""

    text: str
    value: Number

    @property
    def rational(self) -> bool:
        return is_rational(self.value)


@lru_cache(maxsize=64)
def slope(text: str) -> Slope:
    """``slope("3/2")``, ``slope("sqrt(6)")``: one number field per text, shared."""
    expr = parse_algebraic(text, field="slope")  # the whitelist parser, even for our own text
    value, _ = from_sympy(expr)
    return Slope(text, value)


def rel_slope(s: mpq, i: int) -> mpq:
    """The relative slope in segment ``R_i`` (1-based): ``s`` if i is odd, ``1/s`` if even."""
    return s if i % 2 == 1 else 1 / s


BUDGET = 1_000  # junction crossings per run for irrational slopes


Y0S = tuple(
    sorted({mpq(n, d) for d in range(2, 7) for n in range(1, d)}, key=lambda q: (q.denominator, q))
)  # 1/2, 1/3, 2/3, 1/4, ...


def texts(values: Sequence[Any]) -> str:
    return "{" + ", ".join(to_text(v) if not isinstance(v, str) else v for v in values) + "}"


def klass(
    ks: Sequence[int],
    values: Sequence[mpq],
    slopes: Sequence[str],
    *,
    exits: str = "end/left/right",
    heights: str = "every y0 in (0,1) by the exact partition",
    slope_range: tuple[str, str] | None = None,
) -> str:
    """The class as text; ``slope_range`` names a whole interval of slopes instead of
    the finite set ``slopes`` (``slope range [A, B]``)."""
    where = (f"slope range [{slope_range[0]}, {slope_range[1]}]" if slope_range
             else f"slope in {texts(slopes)}")
    return (
        f"chains with k in {texts(ks)}, lengths in {texts(values)}, every turn sequence, "
        f"exit {exits}; {where}; {heights}"
    )


def height(q: mpq) -> int:
    return max(abs(int(mpq(q).numerator)), int(mpq(q).denominator))


def rats(limit: int) -> list[mpq]:
    qs = {mpq(p, q) for p in range(1, limit + 1) for q in range(1, limit + 1)}
    return sorted(qs, key=lambda q: (height(q), q))


GRID_Y0 = [mpq(j, 12) for j in range(1, 12)]


_KLASS = re.compile(
    r"chains with k in \{(?P<k>[^}]*)\}, lengths in \{(?P<lengths>[^}]*)\}, every turn "
    r"sequence, exit (?P<exits>[^;]*); (?:slope in \{(?P<slopes>[^}]*)\}|"
    r"slope range \[(?P<lo>[^,\]]*), (?P<hi>[^\]]*)\]); "
    r"(?P<heights>(?:\(0,1\)|[^)])*)"
)


def class_text(text: str) -> str:
    """The :func:`klass` description inside ``text`` (the first one), or ""."""
    m = _KLASS.search(text)
    return m.group(0) if m else ""


def class_data(text: str) -> dict[str, Any]:
    """The class a :func:`klass` description names, as data (``{}`` for other texts).

    >>> class_data(klass((1, 2), (mpq(2),), ("1",), exits="end"))["exits"]
    ['end']
    >>> class_data(klass((1,), (mpq(2),), (), slope_range=("2", "7")))["slope_range"]
    ['2', '7']
    """
    m = _KLASS.search(text)
    if m is None:
        return {}
    slopes: dict[str, Any] = (
        {"slopes": [x.strip() for x in m["slopes"].split(",")]} if m["slopes"] is not None
        else {"slope_range": [m["lo"].strip(), m["hi"].strip()]})
    return {
        "k": [int(x) for x in m["k"].split(",")],
        "lengths": [x.strip() for x in m["lengths"].split(",")],
        "turns": list(TURNS),
        "exits": m["exits"].strip().split("/"),
        **slopes,
        "heights": m["heights"].strip(),
    }


# -- slope grids that remain, and why ----------------------------------------------------

GRID_SEARCH = ("a counterexample search: one replayed start refutes, so the grid only says "
               "where the search looked; a verdict other than refuted speaks of these slopes "
               "only")
GRID_PAIRS = ("the property relates two starts at one slope (two heights meeting in one "
              "state); an atlas element decides one start's outcome and itinerary, not pairs")
GRID_CROSSINGS = ("the check compares crossing positions with a formula in the slope; an atlas "
                  "element carries outcome and itinerary, not crossing positions, and a "
                  "refutation needs one replayed start")
GRID_BOUND = ("the claim is the crossing bound 4(k-1)N, N the start's denominator: a "
              "per-start count against a per-start bound, which atlas elements (outcome and "
              "itinerary over a region) do not carry")
GRID_RECTANGLE = ("closed rectangles are not SPEC chains, so no atlas runs them; Z3 (QF_LIRA) "
                  "decides the property for every real delta, the grid is the second route")


def grid(slopes: Iterable[Any], why: str) -> dict[str, Any]:
    """A finite set of slopes left in a claim's evidence, with the reason it is not a range."""
    return {"slopes": [v if isinstance(v, str) else to_text(v) for v in slopes], "why": why}
GRID_TRACES = ("the property is of every bounce or leg of a trace (its points, the reflection "
               "law, the crossings it makes); an atlas element carries outcome and itinerary "
               "over a region, not the trace's geometry, so the slopes and heights are a grid")
GRID_JOINTS = ("circular joints are decided by the joints engine with certified ball "
               "arithmetic; the atlas is built on straight junctions only")
