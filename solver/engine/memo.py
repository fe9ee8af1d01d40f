"""Learnt maps of a few crossings: where repetitions are too short to jump over.

Along an irrational slope the patterns of :mod:`solver.engine.accelerate` last a
handful of repetitions (their counts follow the partial quotients of a rotation), so
jumping pays little and the accelerated engine steps plainly (its back-off).  But the
same short stretches of motion come back again and again at other places of the
orbit.  This module learns them.

The map of ``B`` crossings.  Fix the discrete part ``d`` of a crossing state (segment
``i``, part, ``sigma``, ``tau``, fixed coordinate) and the *geometry window* around
``i``: what the engine reads of the segments ``i - B - 1 .. i + B + 1`` (lengths, turns,
vertices, whether a segment is the first or the last; a segment outside the chain is
unlike every other).  ``B`` crossings from ``(d, x)`` stay within the window, so they
depend on ``x``, on the window and on ``d`` only, and a window that looks the same
elsewhere gives the same map.  Runs from ``x`` with one *record* (the tokens of
:func:`solver.engine.accelerate.step._step`, relative to their segment) form a convex set,
on which the map is affine (:mod:`solver.engine.accelerate`, "The crossing map").

The bracket.  Every run of ``B`` crossings from a state with key ``(d[1:], window)``
is an *observation*: its start ``x``, its record and its end state.  For one record
the observations span a bracket ``[lo, hi]``; by convexity every ``x`` in it has that
record, and its end coordinate is the affine interpolation of the two extreme
observations (one point: the bracket is that point).  Brackets of different records
are disjoint (their sets are), so a sorted list finds the one holding ``x`` by
exact bisection.  A *hit* (``x`` in a bracket) replaces ``B`` engine steps by one
exact affine map: the same crossings, bounces, legs and end state, so the answer is
that of the step-by-step engine.  A miss runs the ``B`` steps and is observed.

Only the caller's quiet stretches use it (no trace being drawn, the first bounce
known, entrance starts: a free start checks every crossing against its first).  The
budget counts a hit as one exact step (:mod:`solver.engine.accelerate.budget`).
No float decides anything.

Passes.  Along a chain of period ``pi`` (:func:`~solver.engine.accelerate.periodic._period`)
a *pass* runs from a crossing of a portal ``p`` (portal ``j`` joins ``J(j-1)`` and
``R(j)``: :func:`portal`) to the next crossing of a portal ``p'`` with ``p' = p`` modulo
``pi``: ``p`` again, or ``p +- pi``.  Consecutive crossings are at the same or adjacent
portals, so every crossing in between lies at a portal strictly between ``p - pi`` and
``p + pi``, and the pass reads the segments ``p - pi - 1 .. p + pi`` only (a step reads
the segments it starts and ends in, and ``_back``'s landing segment).  So the map of a
pass depends on ``x``, the discrete part and that window, which the key holds with a
margin (``i - pi - 2 .. i + pi + 2`` around the start's segment ``i``), and the bracket
argument above applies with a variable span: the observations with one record (the
records of the pass's crossings, so also its length and its end) bracket an interval on
which the pass's map is affine.  A pass's record determines where it ends (at its first
crossing of the residue), so no record of a pass is a prefix of another's, and the
brackets of one key are disjoint.  A hit replaces the whole pass by one exact affine map
with its crossings, bounces and legs (:class:`PassMemo`), so the answer is still the
step-by-step engine's; a pass that ends in an outcome (exit, return, corner) never
completes an observation, and an observation longer than ``longest`` crossings is given
up.  The engine steps of an observed pass may be the learnt maps of a few crossings
above, when none of their crossings but the last crosses a portal of the pass's residue
(each piece keeps the portals of its crossings): they are the engine's own crossings, so
the record is the same whichever way the pass was run, and the pass still ends at its
first crossing of the residue.  The residue is the start's: after a hit or an observation
the run stands at a portal of the same residue again, so one residue carries on.  After
a trial of 8 passes from each residue, only the residue whose passes are the longest on
average is learnt, and only if they average 32 crossings (twice the longest learnt map:
``2**(1/3)``'s passes are about two crossings, and a pass that comes straight back
through its portal one): each residue has pieces of its own, and the misses grow with the
pieces (on the ``sqrt(2)/100`` zigzag of 8000 segments, residues 0 and 2 both learnt
took 20140 exact steps, one of them 17562).  Measured
(exact steps, deterministic, the larger of two heights; CPU s on a shared machine):
see :mod:`solver.engine.accelerate.loop` ("Back-off").
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Hashable
from typing import Any

__all__ = ["Learner", "PassMemo", "StepMemo", "portal"]


class _Piece:
    """The ``B``-crossing map on one bracket: ``x -> ylo + (x - lo) * slope``."""

    __slots__ = ("bounces", "end", "hi", "legs", "lo", "portals", "record", "slope", "yhi",
                 "ylo")

    def __init__(self, x: Any, y: Any, record: tuple[Any, ...], end: tuple[Any, ...],
                 bounces: int, legs: tuple[tuple[int, str], ...], portals: tuple[int, ...]
                 ) -> None:
        self.lo = self.hi = x
        self.ylo = self.yhi = y
        self.slope: Any = None
        self.record, self.end, self.bounces, self.legs = record, end, bounces, legs
        self.portals = portals          # the portal of each crossing, relative to the start

    @property
    def crossings(self) -> int:
        """The map's crossings: its record holds one entry per crossing."""
        return len(self.record)

    def image(self, x: Any) -> Any:
        if self.slope is None:
            return self.ylo               # a one-point bracket: x is lo
        return self.ylo + (x - self.lo) * self.slope

    def widen(self, x: Any, y: Any) -> bool:
        """Take in an observation; whether ``lo`` moved."""
        moved = False
        if x < self.lo:
            self.lo, self.ylo, moved = x, y, True
        elif x > self.hi:
            self.hi, self.yhi = x, y
        else:
            return False
        self.slope = (self.yhi - self.ylo) / (self.hi - self.lo)
        return moved


class StepMemo:
    """Observed ``B``-crossing maps by key, their brackets sorted for exact bisection."""

    def __init__(self, span: int, window_id: Callable[[int], Hashable]) -> None:
        self.span = span
        self._window_id = window_id
        self._windows: dict[int, Hashable] = {}
        self._los: dict[Hashable, list[Any]] = {}
        self._pieces: dict[Hashable, list[_Piece]] = {}
        self._by_record: dict[Hashable, dict[Hashable, _Piece]] = {}

    def key(self, disc: tuple[Any, ...]) -> Hashable:
        i = disc[0]
        w = self._windows.get(i)
        if w is None:
            w = self._windows[i] = self._window_id(i)
        return (disc[1:], w)

    def find(self, key: Hashable, x: Any) -> _Piece | None:
        """The piece whose bracket holds ``x``, if any (two or three exact comparisons)."""
        los = self._los.get(key)
        if not los:
            return None
        j = bisect.bisect_right(los, x) - 1
        if j < 0:
            return None
        piece = self._pieces[key][j]
        return piece if not piece.hi < x else None

    def observe(self, key: Hashable, x: Any, record: tuple[Any, ...], y: Any,
                end: tuple[Any, ...], bounces: int, legs: tuple[tuple[int, str], ...],
                portals: tuple[int, ...]) -> None:
        """Register the run of ``span`` crossings from ``x`` (record, end coordinate ``y``,
        end discrete part relative to the start segment, bounces, legs and portals
        relative too)."""
        by_record = self._by_record.setdefault(key, {})
        los = self._los.setdefault(key, [])
        pieces = self._pieces.setdefault(key, [])
        piece = by_record.get((record, end))
        if piece is None:
            piece = by_record[(record, end)] = _Piece(x, y, record, end, bounces, legs, portals)
            at = bisect.bisect_right(los, x)
            los.insert(at, x)
            pieces.insert(at, piece)
            return
        old = piece.lo
        if piece.widen(x, y):
            at = bisect.bisect_left(los, old)
            while pieces[at] is not piece:
                at += 1
            del los[at], pieces[at]
            at = bisect.bisect_right(los, piece.lo)
            los.insert(at, piece.lo)
            pieces.insert(at, piece)


class Learner:
    """Memos of several spans, the longest tried first; each observed as the run goes.

    The spans divide one another, and a memo is looked up (and its observation begun)
    only where the shortest one's observation is complete, so every observation adds up
    whole units: engine steps, or hits of a shorter memo (whose records are the steps'
    records, so the longer memo's record is the same whichever way it was run).
    """

    def __init__(self, spans: tuple[int, ...], window_ids: Callable[[int], Callable[[int],
                                                                                 Hashable]]):
        self.memos = [StepMemo(span, window_ids(span)) for span in sorted(spans, reverse=True)]
        # per memo, an observation under way: [key, x, segment, crossings, bounces,
        # records, legs, portals]
        self.open: list[list[Any] | None] = [None] * len(self.memos)

    def observing(self) -> bool:
        return any(o is not None for o in self.open)

    def drop(self) -> None:
        self.open = [None] * len(self.memos)

    def lookup(self, disc: tuple[Any, ...], x: Any, room: int | None,
               accept: Callable[[_Piece], bool] | None = None) -> tuple[_Piece, int] | None:
        """A learnt map from ``(disc, x)`` of at most ``room`` crossings (and that
        ``accept`` takes, if given), with its span; observations begin for the memos that
        miss (not for one whose map was refused)."""
        if self.open[-1] is not None:
            return None                       # inside the shortest unit: step
        for level, memo in enumerate(self.memos):
            if self.open[level] is not None:
                continue
            key = memo.key(disc)
            piece = memo.find(key, x)
            if piece is not None and (room is None or memo.span <= room):
                if accept is None or accept(piece):
                    return piece, level
                continue
            self.open[level] = [key, x, disc[0], 0, 0, [], [], []]
        return None

    def feed(self, records: tuple[Any, ...], legs: Any, portals: tuple[int, ...], at: int,
             crossings: int, bounces: int, disc: tuple[Any, ...], x: Any,
             below: int | None = None) -> None:
        """What the run just did (``crossings`` from segment ``at``, ending at ``(disc, x)``;
        legs and portals relative to ``at``): into the observations under way (of the
        memos longer than ``below``'s, if given)."""
        for level, o in enumerate(self.open):
            if o is None or (below is not None and level >= below):
                continue
            o[3] += crossings
            o[4] += bounces
            o[5].extend(records)
            o[6].extend((g + at - o[2], way) for g, way in legs)
            o[7].extend(p + at - o[2] for p in portals)
            if o[3] >= self.memos[level].span:
                key, x0, i0, _c, b, recs, raw, ports = o
                self.open[level] = None
                if o[3] == self.memos[level].span:
                    self.memos[level].observe(key, x0, tuple(recs), x, (disc[0] - i0, *disc[1:]),
                                              b, tuple(raw), tuple(ports))


def portal(disc: tuple[Any, ...]) -> int:
    """The portal just crossed, from a crossing state's discrete part: portal ``j`` joins
    junction ``J(j-1)`` and corridor ``R(j)``; a forward crossing lands in ``R(j)`` at
    ``u = 0`` (part 0), a backward one in ``J(j-1)`` (part 1)."""
    return disc[0] + disc[1]


class PassMemo:
    """Learnt maps of whole passes along a chain of period ``pi``: from a crossing of a
    portal ``p`` to the next crossing of a portal ``p' = p`` modulo ``pi`` (module
    docstring, "Passes").  One observation at a time, its units (engine steps, learnt
    maps of :class:`Learner` that :meth:`inside` takes) fed in as the run makes them."""

    TRIAL = 8           # passes observed from a residue before :meth:`pays` judges it

    def __init__(self, period: int, window_id: Callable[[int], Hashable], longest: int
                 ) -> None:
        self.period, self.longest = period, longest
        self.store = StepMemo(0, window_id)
        # the observation under way: [key, x, segment, portal, crossings, bounces,
        # records, legs, portals]
        self.open: list[Any] | None = None
        # per residue of the start portal: passes observed whole, and their crossings
        self.observed, self.crossed = [0] * period, [0] * period

    def pays(self, disc: tuple[Any, ...], shortest: int) -> bool:
        """Whether passes from ``disc``'s portal are learnt: the first ``TRIAL`` from each
        residue are; then those of the residue whose passes are the longest on average,
        if they average ``shortest`` crossings.  One residue, not all: each has pieces
        of its own, and the misses grow with the pieces (module docstring, "Passes")."""
        r = portal(disc) % self.period
        if self.observed[r] < self.TRIAL:
            return True
        return r == self._best() and self.crossed[r] >= shortest * self.observed[r]

    def _best(self) -> int:
        """The residue tried whose passes are the longest on average (the first of equals)."""
        tried = [j for j in range(self.period) if self.observed[j] >= self.TRIAL]
        return max(tried, key=lambda j: self.crossed[j] // self.observed[j])

    def lookup(self, disc: tuple[Any, ...], x: Any) -> _Piece | None:
        """The learnt pass from ``(disc, x)``, or None and an observation begun."""
        key = self.store.key(disc)
        piece = self.store.find(key, x)
        if piece is None:
            self.open = [key, x, disc[0], portal(disc), 0, 0, [], [], []]
        return piece

    def inside(self, at: int) -> Callable[[_Piece], bool]:
        """Whether a learnt map from segment ``at`` stays inside the pass under way: none of
        its crossings but the last crosses a portal of the pass's residue."""
        o = self.open
        assert o is not None
        shift, period = at - o[3], self.period

        def accept(piece: _Piece) -> bool:
            return all((p + shift) % period for p in piece.portals[:-1])
        return accept

    def feed(self, records: tuple[Any, ...], legs: Any, portals: tuple[int, ...], at: int,
             bounces: int, disc: tuple[Any, ...], x: Any) -> None:
        """A unit of the observation under way: its records and portals (one per crossing,
        none but the last at the pass's residue), its legs (segments relative to ``at``, as
        the portals), its bounces, and the state ``(disc, x)`` it ended in.  A pass longer
        than ``longest`` crossings is given up."""
        o = self.open
        assert o is not None
        i0 = o[2]
        o[4] += len(records)
        o[5] += bounces
        o[6].extend(records)
        o[7].extend((g + at - i0, way) for g, way in legs)
        o[8].extend(p + at - i0 for p in portals)
        if (portal(disc) - o[3]) % self.period == 0:
            key, x0, _i, p0, crossings, b, recs, raw, ports = o
            self.open = None
            self.observed[p0 % self.period] += 1
            self.crossed[p0 % self.period] += crossings
            self.store.observe(key, x0, tuple(recs), x, (disc[0] - i0, *disc[1:]), b,
                               tuple(raw), tuple(ports))
        elif o[4] > self.longest:
            self.open = None
