"""Searches over single pipes and chains by the exact partition: the first height whose outcome
is not good.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Any

from gmpy2 import mpq

from proofs_check.toolkit.rectangle import rational, size_of
from proofs_check.toolkit.replay import pipe_spec, replay
from solver.engine import Outcome
from solver.geometry import Chain
from solver.numbers import is_rational
from solver.numbers import simplest_between as _simplest_in
from solver.partition import Partition, partition

# -- the open pipe ------------------------------------------------------------------------


def pipe(length: mpq, exit_: str = "right") -> Chain:
    return Chain.build([mpq(length)], [], exit_)


def first_bad(part: Partition, good: set[Outcome]) -> tuple[mpq, str] | None:
    """A rational height whose outcome is not in ``good`` (a point first, then an interval)."""
    pts = [pt for pt in part.points if pt.decision.outcome not in good and is_rational(pt.y0)]
    if pts:
        best = min(pts, key=lambda pt: (rational(pt.y0).denominator, rational(pt.y0)))
        return rational(best.y0), best.decision.outcome.value
    for iv in part.intervals:
        if iv.outcome not in good:
            return _simplest_in(iv.lo, iv.hi), iv.outcome.value
    return None


def single_pipes(slopes: Sequence[Any], lengths: Sequence[mpq]) -> Iterator[tuple[mpq, Any]]:
    """(L, s) pairs, smallest first."""
    cands = [(L, s) for L in lengths for s in slopes]
    cands.sort(key=lambda c: (size_of(c[0]) + size_of(c[1]), c[0], c[1]))
    yield from cands


PIPE_L = tuple(mpq(n, 2) for n in range(4, 17))  # 2, 5/2, ..., 8 (the paper's L >= 2)


def search_pipes(
    slopes: Sequence[mpq], good: set[Outcome], exit_: str = "right"
) -> tuple[dict[str, Any] | None, int]:
    """The smallest single pipe and rational y0 with an outcome outside ``good``, replayed."""
    tried = 0
    for L, s in single_pipes(slopes, PIPE_L):
        tried += 1
        part = partition(pipe(L, exit_), s)
        bad = first_bad(part, good)
        if bad is not None:
            y0, outcome = bad
            got = replay(pipe_spec([L], [], exit_, y0, s), expect={outcome}, trace=64)
            return got, tried
    return None, tried


def chain_sweep(
    chains: Iterable[Chain], slope: mpq, good: set[Outcome]
) -> tuple[dict[str, Any] | None, int]:
    """Partition every chain (both headings); the first height outside ``good``, replayed."""
    n = 0
    for chain in chains:
        for heading in ("up", "down"):
            n += 1
            bad = first_bad(partition(chain, slope, heading), good)
            if bad is not None:
                y0, outcome = bad
                spec = pipe_spec(
                    list(chain.lengths), list(chain.turns), chain.exit, y0, slope, heading
                )
                return replay(spec, expect={outcome}), n
    return None, n
