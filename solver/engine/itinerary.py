"""The itinerary in nested run-length form: runs of legs and of runs, each repeated.

A *leg* is ``(segment, direction)`` with a 1-based segment, as in :class:`Decision`.
The plain itinerary never holds the same leg twice in a row.  An accelerated run
(:mod:`solver.engine.accelerate`) jumps over ``m`` repetitions of a pattern of
crossings at once; its legs are the pattern's legs ``m`` times, which this module
stores as one :class:`Run` ``(items, m, shift)`` instead of ``m * len(items)`` legs.
A pattern may itself hold jumps (nested jumps), so a run's items are legs or runs:
a repeat of repeats, and no answer grows with the number of crossings.

Expansion.  The plain list of a run is its items' plain lists concatenated, ``m``
times over, repetition ``j`` (from 0) with ``j * shift`` added to every segment
number (of the nested runs too); a run's items are expanded the same way, inside it.
The expansion is a plain concatenation: the builder merges a repeated leg when it
builds the runs (a repetition that would start with the leg the one before ends with
starts one leg later), so the expansion never holds the same leg twice in a row.

:class:`Itinerary` is a read-only sequence of legs: ``len``, iteration, indexing and
equality with a tuple of legs behave as for the plain tuple, so small answers can be
produced in the old form (``tuple(itinerary)``) and large ones stay small.

>>> b = ItineraryBuilder()
>>> b.visit((1, "forward"))
>>> b.repeat([(2, "forward"), (2, "backward"), (1, "forward")], 3)
>>> it = b.build()
>>> len(it), it.runs_json()[-1]
(10, [[[2, 'forward'], [2, 'backward'], [1, 'forward']], 2, 0])
>>> it == ((1, "forward"),) + ((2, "forward"), (2, "backward"), (1, "forward")) * 3
True
>>> inner = ItineraryBuilder()
>>> inner.repeat([(1, "forward"), (2, "forward")], 3)
>>> outer = ItineraryBuilder()
>>> outer.repeat_items(inner.items(), 3, 2)
>>> outer.build().runs_json()
[[[[1, 'forward'], [2, 'forward']], 1, 0], [[[1, 'forward'], [2, 'forward']], 2, 0], \
[[[3, 'forward'], [4, 'forward'], [[[3, 'forward'], [4, 'forward']], 2, 0]], 2, 2]]
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Iterator, Sequence
from typing import Any, Union, overload

__all__ = ["FLAT_ITINERARY_MAX", "Itinerary", "ItineraryBuilder", "Leg", "Run", "same_legs",
           "shifted"]

Leg = tuple[int, str]

FLAT_ITINERARY_MAX = 10_000
"""Legs of the longest itinerary sent as a plain list; a longer one is sent in run form
(or rule form, :mod:`solver.engine.blocks`), whichever engine walked it."""


class Run:
    """``items`` (legs or runs) repeated ``m`` times, repetition ``j`` shifted by ``j * shift``."""

    __slots__ = ("_ends", "first", "items", "last", "m", "shift", "size")

    def __init__(self, items: Iterable[Item], m: int, shift: int) -> None:
        self.items: tuple[Item, ...] = tuple(items)
        self.m, self.shift = int(m), int(shift)
        ends, total = [], 0
        for item in self.items:
            total += _size(item)
            ends.append(total)
        self._ends = ends
        self.size = total               # legs in one repetition
        self.first: Leg = _first(self.items[0])
        lseg, lway = _last(self.items[-1])
        self.last: Leg = (lseg + (self.m - 1) * self.shift, lway)

    def __len__(self) -> int:
        return self.size * self.m

    def expand(self, off: int = 0) -> Iterator[Leg]:
        for j in range(self.m):
            at = off + j * self.shift
            for item in self.items:
                if type(item) is tuple:
                    yield item[0] + at, item[1]
                else:
                    yield from item.expand(at)  # type: ignore[union-attr]

    def leg(self, index: int, off: int = 0) -> Leg:
        """The ``index``-th leg of the expansion (``0 <= index < len(self)``)."""
        j, rest = divmod(index, self.size)
        off += j * self.shift
        r = bisect.bisect_right(self._ends, rest)
        item = self.items[r]
        if type(item) is tuple:
            return item[0] + off, item[1]
        return item.leg(rest - (self._ends[r - 1] if r else 0), off)  # type: ignore[union-attr]

    def shifted(self, s: int) -> Run:
        if not s:
            return self
        run = Run.__new__(Run)          # the same run, its segments moved: no recount
        run.items = tuple(_shifted(item, s) for item in self.items)
        run.m, run.shift, run._ends, run.size = self.m, self.shift, self._ends, self.size
        run.first = (self.first[0] + s, self.first[1])
        run.last = (self.last[0] + s, self.last[1])
        return run

    def json(self) -> list[Any]:
        return [[list(item) if type(item) is tuple else item.json()  # type: ignore[union-attr]
                 for item in self.items], self.m, self.shift]


Item = Union[Leg, Run]


def _size(item: Item) -> int:
    return 1 if type(item) is tuple else len(item)  # type: ignore[arg-type]


def _first(item: Item) -> Leg:
    return item if type(item) is tuple else item.first  # type: ignore[return-value,union-attr]


def _last(item: Item) -> Leg:
    return item if type(item) is tuple else item.last  # type: ignore[return-value,union-attr]


def _shifted(item: Item, s: int) -> Item:
    if type(item) is tuple:
        return (item[0] + s, item[1])  # type: ignore[index]
    return item.shifted(s)  # type: ignore[union-attr]


def shifted(items: Sequence[Item], s: int) -> list[Item]:
    """``items`` with ``s`` added to every segment number."""
    return [_shifted(item, s) for item in items] if s else list(items)


def _drop_first(items: Sequence[Item]) -> list[Item]:
    """The items whose expansion is that of ``items`` without its first leg."""
    if not items:
        return []
    head, rest = items[0], list(items[1:])
    if type(head) is tuple:
        return rest
    run: Run = head  # type: ignore[assignment]
    out = _drop_first(run.items)     # repetition 0, then the others as a run
    if run.m > 1:
        out.append(Run(run.items, run.m - 1, run.shift).shifted(run.shift))
    return out + rest


class Itinerary(Sequence[Leg]):
    """Legs as runs (:class:`Run`, possibly nested); the plain list is their expansion."""

    __slots__ = ("_ends", "runs")

    def __init__(self, runs: Iterable[Run]) -> None:
        self.runs: tuple[Run, ...] = tuple(r for r in runs if r.items and r.m > 0)
        ends, total = [], 0
        for run in self.runs:
            total += len(run)
            ends.append(total)
        self._ends = ends

    def __len__(self) -> int:
        return self._ends[-1] if self._ends else 0

    def __iter__(self) -> Iterator[Leg]:
        for run in self.runs:
            yield from run.expand()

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
        return self.runs[r].leg(index - start)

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
        """``[[items, repetitions, shift], ...]``, an item a leg ``[segment, direction]``
        or a nested run ``[items, repetitions, shift]``.

        Repetition ``j`` (from 0) of a run is its items with ``j * shift`` added to every
        segment number; the plain list is the concatenation (module docstring).
        """
        return [run.json() for run in self.runs]


class ItineraryBuilder:
    """Collects legs one by one (merging a repeated leg) or whole blocks ``m`` times."""

    __slots__ = ("_items", "last")

    def __init__(self) -> None:
        self._items: list[Item] = []
        self.last: Leg | None = None

    def visit(self, leg: Leg) -> None:
        if leg != self.last:
            self._items.append(leg)
            self.last = leg

    def items(self) -> list[Item]:
        """What was collected so far, as items (legs and runs) in order."""
        return list(self._items)

    def extend(self, items: Sequence[Item]) -> None:
        """Visit the expansion of ``items`` (which holds no leg twice in a row)."""
        if not items:
            return
        if _first(items[0]) == self.last:
            items = _drop_first(items)
            if not items:
                return
        self._items.extend(items)
        self.last = _last(items[-1])

    def repeat_items(self, items: Sequence[Item], m: int, shift: int = 0) -> None:
        """Visit the expansion of ``items`` ``m`` times over, repetition ``j`` shifted by
        ``j * shift`` (``items`` holds no leg twice in a row)."""
        if m <= 0 or not items:
            return
        self.extend(items)
        if m == 1:
            return
        fseg, fway = _first(items[0])
        lseg, lway = _last(items[-1])
        body = list(items)
        if (fseg + shift, fway) == (lseg, lway):
            body = _drop_first(body)   # after a repetition the last leg is the next first
            if not body:
                return
        if m == 2:
            self._items.extend(_shifted(item, shift) for item in body)
        else:
            self._items.append(Run(shifted(body, shift), m - 1, shift))
        self.last = (lseg + (m - 1) * shift, lway)

    def repeat(self, raw: Sequence[Leg], m: int, shift: int = 0) -> None:
        """Visit the legs ``raw`` (as the engine would, one by one), ``m`` times over.

        Repetition ``j`` (from 0) has ``j * shift`` added to its segment numbers.
        """
        block: list[Item] = []
        for leg in raw:
            if not block or block[-1] != leg:
                block.append(leg)
        self.repeat_items(block, m, shift)

    def __len__(self) -> int:
        return sum(_size(item) for item in self._items)

    def build(self) -> Itinerary:
        runs: list[Run] = []
        legs: list[Item] = []
        for item in self._items:
            if type(item) is tuple:
                legs.append(item)
                continue
            if legs:
                runs.append(Run(legs, 1, 0))
                legs = []
            runs.append(item)  # type: ignore[arg-type]
        if legs:
            runs.append(Run(legs, 1, 0))
        return Itinerary(runs)


def same_legs(a: Sequence[Leg], b: Sequence[Leg], *, steps: int | None = None) -> bool | None:
    """Whether two itineraries (tuples of legs or :class:`Itinerary`) have the same legs.

    Exact, without expanding what the two share: both are walked item by item, at
    every depth, with the segment offset of each item, and where both stand at the
    start of a repetition of runs with the same items (at every depth) and the same
    shift, at the same offset, as many repetitions as both still have are passed at
    once; otherwise a run is opened into its items.  Legs are compared one by one, so
    the cost is that of the structure where the two were built alike, and at most that
    of the plain lists where they were not.  With ``steps``, the walk gives up after that
    many moves and answers None (not settled): two runs of millions of legs built apart
    (the pieces of a partition at an irrational slope) would take seconds.
    """
    if a is b:
        return True
    if len(a) != len(b):
        return False
    if type(a) is tuple and type(b) is tuple:
        return a == b
    x, y = _Cursor(a), _Cursor(b)
    same: dict[tuple[int, int], bool] = {}
    moves = 0
    while True:
        moves += 1
        if steps is not None and moves > steps:
            return None
        fx, fy = x.top(), y.top()
        if fx is None or fy is None:
            return fx is None and fy is None
        ix, iy = fx.items[fx.pos], fy.items[fy.pos]
        ox, oy = fx.offset(), fy.offset()
        if fx.pos == 0 and fy.pos == 0 and fx.shift == fy.shift and ox == oy \
                and _same_items(fx.items, fy.items, same):
            k = min(fx.m - fx.rep, fy.m - fy.rep)
            if k > 0:
                x.skip(k)
                y.skip(k)
                continue
        if type(ix) is tuple and type(iy) is tuple:
            if (ix[0] + ox, ix[1]) != (iy[0] + oy, iy[1]):
                return False
            x.next()
            y.next()
        elif type(ix) is tuple:
            y.open()
        else:
            x.open()


class _Frame:
    """A position in one run of a :func:`same_legs` walk: item ``pos`` of repetition
    ``rep`` (of ``m``), at segment offset ``base + rep * shift``."""

    __slots__ = ("base", "items", "m", "pos", "rep", "shift")

    def __init__(self, items: Sequence[Item], m: int, shift: int, base: int) -> None:
        self.items, self.m, self.shift, self.base = items, m, shift, base
        self.pos = self.rep = 0

    def offset(self) -> int:
        return self.base + self.rep * self.shift


class _Cursor:
    """The stack of :class:`_Frame` of one itinerary in a :func:`same_legs` walk."""

    def __init__(self, legs: Sequence[Leg]) -> None:
        runs = legs.runs if isinstance(legs, Itinerary) else (Run(legs, 1, 0),) if legs else ()
        self.stack = [_Frame(runs, 1, 0, 0)]     # the runs, as the items of one frame
        self._settle()

    def top(self) -> _Frame | None:
        return self.stack[-1] if self.stack else None

    def _settle(self) -> None:
        # pop finished repetitions and frames: the top frame stands on an item
        stack = self.stack
        while stack:
            f = stack[-1]
            if f.pos < len(f.items):
                return
            f.rep += 1
            f.pos = 0
            if f.rep < f.m:
                return
            stack.pop()
            if stack:
                stack[-1].pos += 1

    def next(self) -> None:
        self.stack[-1].pos += 1
        self._settle()

    def skip(self, k: int) -> None:
        """Pass ``k`` whole repetitions of the top frame (which stands at one's start)."""
        f = self.stack[-1]
        f.rep += k - 1
        f.pos = len(f.items)
        self._settle()

    def open(self) -> None:
        """Step into the run the top frame stands on."""
        f = self.stack[-1]
        run: Run = f.items[f.pos]  # type: ignore[assignment]
        self.stack.append(_Frame(run.items, run.m, run.shift, f.offset()))


def _same_items(a: Sequence[Item], b: Sequence[Item], memo: dict[tuple[int, int], bool]
                ) -> bool:
    """Whether two item lists are alike at every depth (the same legs, and runs of alike
    items with the same repetitions and shift)."""
    if a is b:
        return True
    key = (id(a), id(b))
    hit = memo.get(key)
    if hit is not None:
        return hit
    ok = len(a) == len(b) and all(
        x == y if type(x) is tuple or type(y) is tuple else
        (x is y or (x.m == y.m and x.shift == y.shift  # type: ignore[union-attr]
                    and _same_items(x.items, y.items, memo)))  # type: ignore[union-attr]
        for x, y in zip(a, b))
    memo[key] = ok
    return ok
