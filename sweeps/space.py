"""The search space of a sweep: which (chain, slope, heading) task has which index.

A :class:`SearchSpace` is validated once, at the edge, by :func:`make_space`.  Task
``i`` is a function of the space and ``i`` alone (:meth:`SearchSpace.task`), so every
backend, every batch size and every resume sees the same tasks.

``mode="random"``
    Task ``i`` draws from ``random.Random(blake2b(f"{seed}:{i}"))``: the number of
    segments ``k``, the exit kind, then segment by segment a turn and a length (a
    segment that would make the pipe touch itself is drawn again, and after
    ``MAX_REDRAWS`` failures the chain is started over, at most ``MAX_RESTARTS``
    times), then the slope and the heading.  A length is ``p/q`` with ``q`` uniform
    among the denominators ``<= D`` that have a numerator in range, then ``p``
    uniform.  The random space has no end.
``mode="enumerate"``
    Every chain of the ranges in a fixed order: ``k`` ascending, then the exit kind,
    the turns (``left`` before ``right``), the lengths (each from the sorted grid of
    reduced fractions ``p/q`` with ``q <= D``), then the slope and the heading, which
    vary fastest.  ``seed`` plays no part.  A chain of the product that touches itself
    is still a task, one whose ``chain`` is ``None`` (it is counted, never run).

Each segment before the last holds a junction and so needs ``Li >= 1`` (SPEC.md), as
does the last one when the exit is on a side wall; those lengths come from the part
of the range at or above 1.
"""

from __future__ import annotations

import hashlib
import math
import random
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from solver.errors import InvalidInput, SelfIntersection
from solver.geometry import EXITS, TURNS, Chain
from solver.numbers.exact import to_text

__all__ = [
    "HEADINGS",
    "MODES",
    "SearchSpace",
    "StartSlope",
    "Task",
    "make_space",
]

MODES = ("random", "enumerate")
HEADINGS = ("up", "down")
MAX_K = 1000
MAX_DENOMINATOR = 1_000_000
MAX_GRID = 100_000  # distinct lengths in an enumerated grid
MAX_REDRAWS = 16
MAX_RESTARTS = 16


@dataclass(frozen=True)
class StartSlope:
    """One slope of the sweep as the start member of its specs: exact text under the key
    ``slope`` or ``angle``.  (:class:`proofs_check.toolkit.classes.Slope` is another thing:
    a slope's text with its exact number.)

    >>> StartSlope("angle", "pi/8").as_json()
    {'angle': 'pi/8'}
    """

    key: str
    text: str

    def as_json(self) -> dict[str, str]:
        return {self.key: self.text}


@dataclass(frozen=True)
class Task:
    """Task ``index``: a chain (``None`` if it touches itself: see ``rejected``), slope, heading."""

    index: int
    chain: Chain | None
    slope: StartSlope
    heading: str
    rejected: str | None = None

    def spec(self, y0: str | None = None) -> dict[str, Any]:
        """The canonical spec (SPEC.md) of this task, started at ``y0`` when given."""
        assert self.chain is not None, "a rejected task has no spec"
        start: dict[str, Any] = {} if y0 is None else {"y0": y0}
        start.update(self.slope.as_json())
        start["heading"] = self.heading
        return {"chain": self.chain.as_json(), "start": start}


@dataclass(frozen=True)
class SearchSpace:
    """Validated ranges of a sweep. Build it with :func:`make_space`."""

    k: tuple[int, int]
    lengths: tuple[mpq, mpq]
    denominator: int
    exits: tuple[str, ...]
    slopes: tuple[StartSlope, ...]
    headings: tuple[str, ...]
    mode: str
    seed: int

    @property
    def size(self) -> int | None:
        """How many tasks there are: ``None`` (no end) for the random mode."""
        if self.mode == "random":
            return None
        return sum(n for _, _, n in self._blocks())

    def task(self, index: int) -> Task:
        """Task ``index`` (0-based). Raises ``IndexError`` past the end of an enumeration."""
        if index < 0:
            raise IndexError(index)
        if self.mode == "random":
            return self._random_task(index)
        return self._enumerated_task(index)

    def as_json(self) -> dict[str, Any]:
        """Exact JSON of the ranges; a resumed sweep must have the same."""
        return {
            "k": list(self.k),
            "lengths": [to_text(self.lengths[0]), to_text(self.lengths[1])],
            "denominator": self.denominator,
            "exits": list(self.exits),
            "slopes": [s.as_json() for s in self.slopes],
            "headings": list(self.headings),
            "mode": self.mode,
            "seed": self.seed,
        }

    # -- random ----------------------------------------------------------------------
    def _random_task(self, index: int) -> Task:
        digest = hashlib.blake2b(f"{self.seed}:{index}".encode(), digest_size=16).digest()
        rng = random.Random(int.from_bytes(digest, "big"))
        k = rng.randint(*self.k)
        exit_ = rng.choice(self.exits)
        chain, why = self._random_chain(rng, k, exit_)
        slope = rng.choice(self.slopes)
        heading = rng.choice(self.headings)
        return Task(index, chain, slope, heading, why)

    def _random_chain(self, rng: random.Random, k: int, exit_: str
                      ) -> tuple[Chain | None, str | None]:
        why = None
        for _ in range(MAX_RESTARTS):
            lengths: list[mpq] = []
            turns: list[str] = []
            chain = None
            for j in range(k):
                bounds = self._range(unit=j < k - 1 or exit_ != "end")
                for _ in range(MAX_REDRAWS):
                    turn = [rng.choice(TURNS)] if j else []
                    length = _random_length(rng, bounds, self.denominator)
                    try:
                        # a prefix has the same rectangles as the whole chain will have
                        chain = Chain.build([*lengths, length], turns + turn,
                                            exit_ if j == k - 1 else "end")
                    except SelfIntersection as exc:
                        why = exc.message
                        continue
                    lengths.append(length)
                    turns += turn
                    break
                else:
                    break
            if len(lengths) == k:
                return chain, None
        return None, why

    def _range(self, *, unit: bool) -> tuple[mpq, mpq]:
        lo, hi = self.lengths
        return (max(lo, mpq(1)), hi) if unit else (lo, hi)

    # -- enumerate -------------------------------------------------------------------
    def _blocks(self) -> list[tuple[int, str, int]]:
        """``(k, exit, number of tasks)`` in enumeration order."""
        per_chain = len(self.slopes) * len(self.headings)
        unit = len(_grid(*self._range(unit=True), self.denominator))
        full = len(_grid(*self._range(unit=False), self.denominator))
        out = []
        for k in range(self.k[0], self.k[1] + 1):
            for exit_ in self.exits:
                last = full if exit_ == "end" else unit
                out.append((k, exit_, 2 ** (k - 1) * unit ** (k - 1) * last * per_chain))
        return out

    def _block_of(self, index: int) -> tuple[int, str, int]:
        """The block ``(k, exit)`` that holds task ``index``, and the index within it."""
        rest = index
        for k, exit_, n in self._blocks():
            if rest < n:
                return k, exit_, rest
            rest -= n
        raise IndexError(index)

    def _enumerated_task(self, index: int) -> Task:
        k, exit_, rest = self._block_of(index)
        rest, h = divmod(rest, len(self.headings))
        rest, s = divmod(rest, len(self.slopes))
        unit = _grid(*self._range(unit=True), self.denominator)
        last = _grid(*self._range(unit=exit_ != "end"), self.denominator)
        rest, j = divmod(rest, len(last))
        lengths = [last[j]]
        for _ in range(k - 1):
            rest, j = divmod(rest, len(unit))
            lengths.append(unit[j])
        lengths.reverse()
        turns = [TURNS[(rest >> (k - 2 - b)) & 1] for b in range(k - 1)]
        slope, heading = self.slopes[s], self.headings[h]
        try:
            chain = Chain.build(lengths, turns, exit_)
        except SelfIntersection as exc:
            bad = Chain(tuple(lengths), tuple(turns), exit_)
            return Task(index, None, slope, heading, f"{exc.message}: {bad.as_json()}")
        return Task(index, chain, slope, heading)


def make_space(*, k: tuple[int, int], lengths: tuple[mpq, mpq], denominator: int,
               exits: tuple[str, ...], slopes: tuple[StartSlope, ...],
               headings: tuple[str, ...] = ("up",), mode: str = "random",
               seed: int = 0) -> SearchSpace:
    """Validate the ranges of a sweep, naming the bad option, and return the space.

    ``k`` and ``lengths`` are inclusive ranges; ``slopes`` should come from
    :func:`sweeps.slopes.parse_slopes`, which checks each one.
    """
    kmin, kmax = k
    if not 1 <= kmin <= kmax <= MAX_K:
        raise InvalidInput(f"must be MIN:MAX with 1 <= MIN <= MAX <= {MAX_K} (got {kmin}:{kmax})",
                           field="k")
    lo, hi = mpq(lengths[0]), mpq(lengths[1])
    if not 0 < lo <= hi:
        raise InvalidInput(f"must be MIN:MAX with 0 < MIN <= MAX (got {to_text(lo)}:{to_text(hi)})",
                           field="lengths")
    if not 1 <= denominator <= MAX_DENOMINATOR:
        raise InvalidInput(f"must be an integer in [1, {MAX_DENOMINATOR}] (got {denominator})",
                           field="denominator")
    if not exits or any(e not in EXITS for e in exits) or len(set(exits)) != len(exits):
        raise InvalidInput(f"must be distinct exit kinds from {', '.join(EXITS)} (got "
                           f"{','.join(exits)})", field="exits")
    if not slopes:
        raise InvalidInput("at least one slope is needed", field="slopes")
    if not headings or any(h not in HEADINGS for h in headings):
        raise InvalidInput(f"must be up, down or both (got {','.join(headings)})",
                           field="heading")
    if mode not in MODES:
        raise InvalidInput(f"must be random or enumerate (got {mode!r})", field="mode")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise InvalidInput(f"must be an integer (got {seed!r})", field="seed")
    space = SearchSpace((kmin, kmax), (lo, hi), denominator, tuple(exits), tuple(slopes),
                        tuple(headings), mode, seed)
    needs_unit = kmax > 1 or any(e != "end" for e in exits)
    if not _has_length(lo, hi, denominator):
        raise InvalidInput(f"holds no p/q with q <= {denominator}", field="lengths")
    if needs_unit and not _has_length(max(lo, mpq(1)), hi, denominator):
        raise InvalidInput("a segment before the last (or before a side exit) needs a length "
                           f">= 1, and the range holds none with q <= {denominator}",
                           field="lengths")
    if mode == "enumerate":
        for unit in (False, True):
            if len(_grid(*space._range(unit=unit), denominator)) > MAX_GRID:
                raise InvalidInput(f"the grid of lengths p/q with q <= {denominator} has more "
                                   f"than {MAX_GRID} values; narrow it for enumerate mode",
                                   field="lengths")
    return space


def _has_length(lo: mpq, hi: mpq, denominator: int) -> bool:
    return lo <= hi and bool(_denominators(lo, hi, denominator))


@lru_cache(maxsize=16)
def _denominators(lo: mpq, hi: mpq, denominator: int) -> range | tuple[int, ...]:
    """The denominators ``q <= D`` with some ``p/q`` in ``[lo, hi]``."""
    if hi - lo >= 1:
        return range(1, denominator + 1)
    return tuple(q for q in range(1, denominator + 1) if math.floor(hi * q) >= math.ceil(lo * q))


def _random_length(rng: random.Random, bounds: tuple[mpq, mpq], denominator: int) -> mpq:
    lo, hi = bounds
    q = rng.choice(_denominators(lo, hi, denominator))
    return mpq(rng.randint(math.ceil(lo * q), math.floor(hi * q)), q)


@lru_cache(maxsize=16)
def _grid(lo: mpq, hi: mpq, denominator: int) -> tuple[mpq, ...]:
    """Sorted distinct rationals ``p/q`` in ``[lo, hi]`` with ``q <= D`` (at most ``MAX_GRID + 1``).

    >>> [str(x) for x in _grid(mpq(1), mpq(2), 2)]
    ['1', '3/2', '2']
    """
    if lo > hi:
        return ()
    seen: set[mpq] = set()
    for q in range(1, denominator + 1):
        for p in range(math.ceil(lo * q), math.floor(hi * q) + 1):
            if math.gcd(p, q) == 1:
                seen.add(mpq(p, q))
                if len(seen) > MAX_GRID:
                    return tuple(sorted(seen))
    return tuple(sorted(seen))
