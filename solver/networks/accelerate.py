"""Jumping over repeated patterns of network events, exactly.

The network engine (:func:`~solver.networks.engine.run_network`) pays one step per
*event* (a portal crossing, a side reflection of a flat cell, a horizontal wall
reflection of a tall cell).  At a small slope the robot repeats the same few events
thousands or millions of times, each time a little further along the same lines: up
and down a vertical pipe cut into slabs, in and out of a junction.  This module jumps
over such repetitions in one exact step and returns the same
:class:`~solver.networks.engine.NetworkDecision` as the step-by-step engine: outcome,
bounces, point, opening, crossings, itinerary (its first
:data:`~solver.networks.engine.ITINERARY_CAP` cells), period.

**An event state** lies on a horizontal line of its cell (``y`` fixed, ``x`` free) or on
a side (``x`` fixed, ``y`` free).  Its *discrete part* is ``(cell, sx, sy, axis, fixed
coordinate)``; there are finitely many (four signs per cell edge), so the history kept
per discrete part is bounded by the network, not the run.

**The probe.**  When the last four visits to one discrete part are evenly spaced, ``P``
events apart, with the free coordinate advanced by the same ``delta != 0`` each time, the
next ``P`` events are run by the engine's own event function with the free coordinate
replaced by the symbolic form ``t`` (:class:`~solver.symbolic.Affine` over a
:class:`~solver.symbolic.Validity` whose representative is the present value ``t0``), and
the corner test of the partition (strict for a moving point).  Every branch the engine
takes is a comparison of affine forms in ``t``, decided at ``t0`` (so the probe's
values at ``t0`` are the ``P`` events the engine would step) and recorded as a strict
constraint: on the open interval ``(lo, hi)`` that results, every start takes the same
branches, so the ``P``-event map ``F`` is one affine map there, with the same bounces,
crossings and cells entered.  If the probe comes back to the same discrete part with
the free coordinate ``t + delta`` (slope 1: a translation), then for every ``k`` with
``t0 + k delta`` in ``(lo, hi)``, ``F(t0 + k delta) = t0 + (k + 1) delta``: by induction
the engine goes through the repetitions ``k = 0, 1, ..., R - 1``, where ``R`` counts the
``k >= 0`` in the interval (one ceiling division), with no outcome on the way (an
outcome would be another branch).  The jump adds ``R`` times the pattern's bounces,
crossings and events, appends its cells to the itinerary up to the cap, and continues
from ``t0 + R delta``, exactly where the step-by-step engine would be.  A probe that
meets an outcome, an equality at ``t0`` (:class:`~solver.symbolic.Degenerate`), another
discrete part or a reflection (slope -1) is dropped; the engine steps on, and probes
again after a back-off that doubles (up to ``_BACKOFF_MAX`` events).

**The tail.**  The repetition after the last one, ``t_R = t0 + R delta``, leaves the
interval at some event ``j`` of the pattern; its first ``j - 1`` events are still the
probe's.  The probe keeps its interval after each event ``i`` (constraints are only
added, so these intervals shrink with ``i``); the largest ``i < P`` whose interval
holds ``t_R`` gives the state after ``i`` events in one more exact step (the probe's
forms at ``t_R``, its bounces, crossings and cells up to there), by the same argument
with ``i`` events instead of ``P``.  The engine steps on from there, onto the event
that leaves the pattern.

**Known patterns.**  A jump proves more than it uses: from every free coordinate in
``(lo, hi)`` at that discrete part, the next ``P`` events are the pattern translated.
So does each rotation: from the pattern's ``i``-th state, the ``P`` events are the rest
of repetition ``k`` (start ``t``) and the first ``i`` of repetition ``k + 1`` (start
``t + delta``), the pattern's for every ``t`` with ``t`` and ``t + delta`` in
``(lo, hi)``; in the ``i``-th state's free coordinate (an affine image of ``t``) that is
an interval too.  Each jump files its ``P`` rotations, with these intervals, under their
discrete parts (the last ``_KNOWN`` per part).  An event state whose free coordinate
lies in a filed interval is probed at once, with no waiting for equal gaps nor the
back-off (the probe still decides, so a filing only chooses when to probe).  In the
first ``_AFTER`` events after a jump, a discrete part with a filed pattern but not in its
interval is probed once too (the motion, turned by a side, often takes up a pattern
seen before, from outside the part of it proved), except the parts of the pattern just
left.  Along a ring or a long network the robot crosses each arm again and again in the
same few patterns, so each crossing costs the events between two patterns (a turn at a
side, the tail) and two exact steps, not three repetitions of its pattern.

**Free starts.**  The step-by-step engine stops at the first repeated event state;
the event map being invertible, that is the first event state ``s1``.  In a jump the
``i``-th state of repetition ``k`` is ``v_i + b_i k delta`` in its free coordinate (its
form's value and slope at ``t0``), so the repetition where it meets ``s1``, if any, is
one division; the jump stops before it, and the engine steps onto ``s1`` itself.

**What is not jumped:** a symbolic start (the partition's), a run whose first bounce
or trace is not yet known (the trace keeps every bounce point up to its cap).

**The budget** (irrational ratios) counts exact steps: one per event stepped and one
per jump.  A jump is at least one event, so at every event the steps are at most the
events, and the accelerated engine decides every start the stepping engine decides
within the same budget, and more (a tail, like a jump, is at least one event).  The
probes' events are not counted there; they stop (the run goes on stepping) once they
reach ``2 * budget + 10_000`` (:func:`probe_allowance`), so the time stays bounded by
the budget.
Nothing here is a float.
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any

from solver.networks.engine import ITINERARY_CAP, _Stepper, _Stop, _symbolic_corner, _Walk
from solver.networks.model import Network
from solver.numbers.exact import Number
from solver.symbolic import Affine, Degenerate, Validity

__all__ = ["Accelerator", "probe_allowance"]

_MAX_PERIOD = 2_000     # events in a pattern: a probe costs about three events each
_REPEATS = 3            # equal gaps seen before a probe
_KEEP = 2 * _REPEATS + 1  # visits kept per discrete part (periods 1 and 2 visits apart)
_BACKOFF_MIN, _BACKOFF_MAX = 4, 4_096
_AFTER = 16             # events after a jump in which a known discrete part is probed
_KNOWN = 8              # known patterns kept per discrete part
_POOR = 3               # a jump of fewer repetitions than this lengthens the back-off

State = tuple[int, Number, Number, int, int]


class Accelerator:
    """The jumps of one run (module docstring); :meth:`after` is called after each event."""

    def __init__(self, net: Network, step: _Stepper, walk: _Walk, free: bool,
                 probe_cap: int | None) -> None:
        self.walk = walk
        self.cells = step.cells
        self.probe = _Stepper(step.cells, step.a,
                              partial(_symbolic_corner, net.corners, *net.corner_lines))
        self.visits: dict[tuple[Any, ...], list[tuple[int, Number]]] = {}
        self.known: dict[tuple[Any, ...], list[tuple[Number, Number, int]]] = {}
        self.tried: set[tuple[Any, ...]] = set()
        self.failed: set[tuple[Any, ...]] = set()
        self.landed = 0
        self.free = free
        self.first: State | None = None
        self.next_try = 0
        self.backoff = _BACKOFF_MIN
        self.stats = {"jumps": 0, "probes": 0, "probe_events": 0, "jumped_events": 0,
                      "tails": 0}
        self.probe_cap = probe_cap

    def after(self, c: int, x: Number, y: Number, sx: int, sy: int, axis: int
              ) -> State | None:
        """File the event state; return the state after a jump, or None (step on)."""
        walk = self.walk
        n = walk.events
        if self.free and self.first is None:
            self.first = (c, x, y, sx, sy)
        fixed, t0 = (y, x) if axis == 0 else (x, y)
        key = (c, sx, sy, axis, fixed)
        visits = self.visits.get(key)
        if visits is None:
            visits = self.visits[key] = []
        visits.append((n, t0))
        if len(visits) > _KEEP:
            del visits[0]
        if walk.first_bounce is None:
            return None
        if self.probe_cap is not None and self.stats["probe_events"] >= self.probe_cap:
            return None
        if walk.trace_cap is not None and len(walk.points) < walk.trace_cap:
            return None
        period = self._known(key, t0, n)
        if period is None:
            if n < self.next_try:
                return None
            period = _period(visits)
        if period is None:
            return None
        landed = self._jump(c, x, y, sx, sy, axis, period)
        if landed is None:
            self.failed.add(key)
            self.next_try = n + self.backoff
            self.backoff = min(2 * self.backoff, _BACKOFF_MAX)
        return landed

    def _known(self, key: tuple[Any, ...], t0: Number, n: int) -> int | None:
        """The period of a filed pattern to probe at once ("Known patterns"), or None.

        Not at a discrete part whose probe failed since the last jump (a free start's
        jump may stop short of its first state, again and again)."""
        entries = self.known.get(key)
        if not entries or key in self.failed:
            return None
        for lo, hi, p in entries:
            if lo < t0 < hi:
                return p
        if key not in self.tried and n <= self.landed + _AFTER:
            # just after a jump: the motion often turns into a pattern seen at this
            # discrete part before, from outside the interval it was proved on
            self.tried.add(key)
            return entries[-1][2]
        return None

    def _jump(self, c: int, x: Number, y: Number, sx: int, sy: int, axis: int, p: int
              ) -> State | None:
        """Probe ``p`` events from the state at a symbolic free coordinate; jump if they
        translate it (module docstring)."""
        walk, cell = self.walk, self.cells[c]
        t0 = x if axis == 0 else y
        lo, hi = (cell.xa, cell.xb) if axis == 0 else (cell.ya, cell.yb)
        validity = Validity(t0, lo, hi)
        t = Affine(0, 1, validity)
        state: tuple[Any, ...] = (c, t, y, sx, sy) if axis == 0 else (c, x, t, sx, sy)
        scratch = _Walk()
        states: list[tuple[Any, ...]] = []
        axes: list[int] = []
        marks: list[tuple[Number, Number, int, int, int]] = []
        self.stats["probes"] += 1
        self.stats["probe_events"] += p
        try:
            for _ in range(p):
                nxt = self.probe.event(scratch, *state)
                if isinstance(nxt, _Stop):
                    return None
                state, axis1 = nxt[:5], nxt[5]
                states.append(state)
                axes.append(axis1)
                marks.append((validity.dlo, validity.dhi, scratch.bounces, scratch.crossings,
                              len(scratch.itinerary)))
        except Degenerate:
            return None
        c1, x1, y1, sx1, sy1 = state
        free1, fixed1 = (x1, y1) if axis == 0 else (y1, x1)
        if (c1, sx1, sy1, axis1) != (c, sx, sy, axis) or type(free1) is not Affine:
            return None
        if _value(fixed1) != (y if axis == 0 else x) or free1.b != 1:
            return None
        delta = free1.v - t0
        if not delta:
            return None
        end = validity.hi if delta > 0 else validity.lo
        # the k >= 0 with t0 + k delta inside; int: floor of an mpq is an mpz
        reps = -int(math.floor(-(end - t0) / delta))  # noqa: RUF046
        if self.first is not None:
            reps = min(reps, _before(self.first, states, t0, delta, reps))
        if reps <= 0:
            return None
        self._commit(scratch, p, reps)
        self.backoff = _BACKOFF_MIN if reps >= _POOR else min(2 * self.backoff, _BACKOFF_MAX)
        if reps < _POOR:
            self.next_try = walk.events + self.backoff
        self.visits.clear()
        self.landed = walk.events
        self.failed.clear()
        # the pattern just left is not probed again from outside its interval
        self.tried = self._learn(states, axes, validity.lo, validity.hi, t0, delta, p)
        t_end = t0 + reps * delta
        if self.first is None:
            tail = self._tail(scratch, states, marks, reps * delta)
            if tail is not None:
                return tail
        return (c, t_end, y, sx, sy) if axis == 0 else (c, x, t_end, sx, sy)

    def _tail(self, pattern: _Walk, states: list[tuple[Any, ...]],
              marks: list[tuple[Number, Number, int, int, int]], shift: Number
              ) -> State | None:
        """After the jump, the first events of the repetition that leaves the interval, in
        one more exact step ("The tail"): the last state ``i < P`` whose interval (the
        probe's after ``i`` events) holds ``t0 + shift``, at that start, or None."""
        for i in range(len(states) - 2, -1, -1):
            dlo, dhi, bounces, crossings, legs = marks[i]
            if dlo < shift < dhi:
                break
        else:
            return None
        walk = self.walk
        walk.bounces += bounces
        walk.crossings += crossings
        walk.events += i + 1
        walk.work += 1
        room = ITINERARY_CAP - len(walk.itinerary)
        walk.itinerary.extend(pattern.itinerary[:min(legs, room)])
        self.stats["tails"] += 1
        c, x, y, sx, sy = states[i]
        return (c, _at(x, shift), _at(y, shift), sx, sy)

    def _learn(self, states: list[tuple[Any, ...]], axes: list[int], lo: Number, hi: Number,
               t0: Number, delta: Number, p: int) -> set[tuple[Any, ...]]:
        """File the pattern's rotations as known ("Known patterns"); return their
        discrete parts."""
        keys = set()
        for i, (state, axis) in enumerate(zip(states, axes, strict=True)):
            key = _key(state, axis)
            keys.add(key)
            free = state[1] if axis == 0 else state[2]
            if type(free) is not Affine or not free.b:
                continue
            # the P events from state i: the rest of repetition k (start t) and the first
            # i + 1 events of repetition k + 1 (start t + delta); the last state is the
            # start of repetition k + 1 itself
            a, b = lo - delta, hi - delta
            if i < p - 1:
                a, b = max(a, lo), min(b, hi)
            if not a < b:
                continue
            ends = sorted((free.v + free.b * (a - t0), free.v + free.b * (b - t0)))
            entries = self.known.setdefault(key, [])
            entry = (ends[0], ends[1], p)
            if entry not in entries:
                entries.append(entry)
                del entries[:-_KNOWN]
        return keys

    def _commit(self, pattern: _Walk, p: int, reps: int) -> None:
        """Add ``reps`` repetitions of the probed pattern to the walk."""
        walk = self.walk
        walk.bounces += reps * pattern.bounces
        walk.crossings += reps * pattern.crossings
        walk.events += reps * p
        walk.work += 1
        cells = pattern.itinerary
        if cells:
            room = ITINERARY_CAP - len(walk.itinerary)
            whole = min(reps, -(-room // len(cells)))
            walk.itinerary.extend((cells * whole)[:room])
        self.stats["jumps"] += 1
        self.stats["jumped_events"] += reps * p


def probe_allowance(budget: int | None) -> int | None:
    """The probe events a run may spend: ``2 * budget + 10_000`` (None: no budget, a
    rational ratio, whose run the event bound ends)."""
    return None if budget is None else 2 * budget + 10_000


def _period(visits: list[tuple[int, Number]]) -> int | None:
    """The spacing ``P`` of the last visits (every ``j``-th, ``j`` = 1 or 2) if
    ``_REPEATS`` equal gaps advanced by one ``delta``: a pattern seen that often is
    likely to go on (a probe that fails costs about three events per event)."""
    for j in (1, 2):
        if len(visits) < _REPEATS * j + 1:
            return None
        marks = visits[-1::-j][:_REPEATS + 1]
        gap = marks[0][0] - marks[1][0]
        d = marks[0][1] - marks[1][1]
        if not d or gap > _MAX_PERIOD:
            continue
        if all(marks[i][0] - marks[i + 1][0] == gap and marks[i][1] - marks[i + 1][1] == d
               for i in range(1, _REPEATS)):
            return gap
    return None


def _key(state: tuple[Any, ...], axis: int) -> tuple[Any, ...]:
    """A probed state's discrete part: cell, signs, axis and fixed coordinate."""
    c, x, y, sx, sy = state
    return (c, sx, sy, axis, _value(y if axis == 0 else x))


def _at(c: Any, shift: Number) -> Any:
    """A probed coordinate at the start ``t0 + shift`` (a fixed one is itself)."""
    return c.v + c.b * shift if type(c) is Affine else c


def _value(c: Any) -> Any:
    """A coordinate's value at the representative (its constant part for a fixed one)."""
    return c.v if type(c) is Affine else c


def _before(first: State, states: list[tuple[Any, ...]], t0: Number, delta: Number,
            reps: int) -> int:
    """The first repetition ``k < reps`` in which a state of the pattern is ``first``
    (each coordinate is ``v + b k delta`` in repetition ``k``), or ``reps``."""
    cf, xf, yf, sxf, syf = first
    best = reps
    for c, x, y, sx, sy in states:
        if (c, sx, sy) != (cf, sxf, syf):
            continue
        k: Any = None
        ok = True
        for coord, target in ((x, xf), (y, yf)):
            v, b = (coord.v, coord.b) if type(coord) is Affine else (coord, 0)
            if not b:
                ok = ok and v == target
                continue
            kk = (target - v) / (b * delta)
            if k is None:
                k = kk
            ok = ok and kk == k
        if not ok:
            continue
        if k is None:
            return 0
        if k >= 0 and k == math.floor(k):
            best = min(best, int(k))
    return best
