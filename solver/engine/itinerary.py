"""The itinerary in run-length form: blocks of legs, each repeated a number of times.

A *leg* is ``(segment, direction)`` with a 1-based segment, as in :class:`Decision`.
The plain itinerary never holds the same leg twice in a row.  An accelerated run
(:mod:`solver.engine.accelerate`) jumps over ``m`` repetitions of a pattern of
crossings at once; its legs are the pattern's legs ``m`` times, which this class
stores as one run ``(block, m)`` instead of ``m * len(block)`` legs.

:class:`Itinerary` is a read-only sequence of legs: ``len``, iteration, indexing and
equality with a tuple of legs behave as for the plain tuple, so small answers can be
produced in the old form (``tuple(itinerary)``) and large ones stay small.

>>> b = ItineraryBuilder()
>>> b.visit((1, "forward"))
>>> b.repeat([(2, "forward"), (2, "backward"), (1, "forward")], 3)
>>> it = b.build()
>>> len(it), it.runs[-1]
(10, (((2, 'forward'), (2, 'backward'), (1, 'forward')), 2, 0))
>>> it == ((1, "forward"),) + ((2, "forward"), (2, "backward"), (1, "forward")) * 3
True
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Iterator, Sequence
from typing import Any, overload

__all__ = ["Itinerary", "ItineraryBuilder", "Leg"]

Leg = tuple[int, str]


class Itinerary(Sequence[Leg]):
    """Legs as runs ``(block, repetitions)``; the plain list is their concatenation."""

    __slots__ = ("_ends", "runs")

    def __init__(self, runs: Iterable[tuple[tuple[Leg, ...], int, int]]) -> None:
        self.runs: tuple[tuple[tuple[Leg, ...], int, int], ...] = tuple(
            (tuple(b), int(m), int(shift)) for b, m, shift in runs if b and m > 0)
        ends, total = [], 0
        for block, m, _shift in self.runs:
            total += len(block) * m
            ends.append(total)
        self._ends = ends

    def __len__(self) -> int:
        return self._ends[-1] if self._ends else 0

    def __iter__(self) -> Iterator[Leg]:
        for block, m, shift in self.runs:
            if not shift:
                for _ in range(m):
                    yield from block
                continue
            for j in range(m):
                for seg, way in block:
                    yield seg + j * shift, way

    @overload
    def __getitem__(self, index: int) -> Leg: ...
    @overload
    def __getitem__(self, index: slice) -> tuple[Leg, ...]: ...

    def __getitem__(self, index: int | slice) -> Leg | tuple[Leg, ...]:
        n = len(self)
        if isinstance(index, slice):
            return tuple(self[j] for j in range(*index.indices(n)))
        if index < 0:
            index += n
        if not 0 <= index < n:
            raise IndexError("itinerary index out of range")
        r = bisect.bisect_right(self._ends, index)
        start = self._ends[r - 1] if r else 0
        block, _m, shift = self.runs[r]
        j, at = divmod(index - start, len(block))
        seg, way = block[at]
        return seg + j * shift, way

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or isinstance(other, str):
            return NotImplemented
        if len(other) != len(self):
            return False
        return all(a == b for a, b in zip(self, other))

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        return f"Itinerary(length={len(self)}, runs={len(self.runs)})"

    def runs_json(self) -> list[list[Any]]:
        """``[[[[segment, direction], ...], repetitions, shift], ...]``.

        Repetition ``j`` (from 0) of a run is its block with ``j * shift`` added to
        every segment number.
        """
        return [[[list(leg) for leg in block], m, shift] for block, m, shift in self.runs]


class ItineraryBuilder:
    """Collects legs one by one (merging a repeated leg) or a whole block ``m`` times."""

    __slots__ = ("_runs", "_tail", "last")

    def __init__(self) -> None:
        self._runs: list[tuple[tuple[Leg, ...], int, int]] = []
        self._tail: list[Leg] = []
        self.last: Leg | None = None

    def visit(self, leg: Leg) -> None:
        if leg != self.last:
            self._tail.append(leg)
            self.last = leg

    def repeat(self, raw: Sequence[Leg], m: int, shift: int = 0) -> None:
        """Visit the legs ``raw`` (as the engine would, one by one), ``m`` times over.

        Repetition ``j`` (from 0) has ``j * shift`` added to its segment numbers.
        """
        if m <= 0 or not raw:
            return
        for leg in raw:
            self.visit(leg)
        if m == 1:
            return
        block: list[Leg] = []
        for leg in raw:
            if not block or block[-1] != leg:
                block.append(leg)
        block = [(seg + shift, way) for seg, way in block]
        if block[0] == (raw[-1][0], raw[-1][1]):
            block = block[1:]          # after a repetition the last leg is raw[-1], shifted
        if not block:
            return
        self._flush()
        self._runs.append((tuple(block), m - 1, shift))
        self.last = (raw[-1][0] + (m - 1) * shift, raw[-1][1])

    def _flush(self) -> None:
        if self._tail:
            self._runs.append((tuple(self._tail), 1, 0))
            self._tail = []

    def __len__(self) -> int:
        return sum(len(b) * m for b, m, _s in self._runs) + len(self._tail)

    def build(self) -> Itinerary:
        self._flush()
        return Itinerary(self._runs)
