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
constraint; the probe keeps, per event, the open interval on which that event's
constraints hold (:mod:`solver.networks.patterns`).  On the intersection ``(lo, hi)`` of
the ``P`` intervals every start takes the same branches, so the ``P``-event map ``F`` is
one affine map there, with the same bounces, crossings and cells entered.  If the probe
comes back to the same discrete part with the free coordinate ``t + delta`` (slope 1: a
translation), then for every ``k`` with ``t0 + k delta`` in ``(lo, hi)``,
``F(t0 + k delta) = t0 + (k + 1) delta``: by induction the engine goes through the
repetitions ``k = 0, 1, ..., R - 1``, where ``R`` counts the ``k >= 0`` in the interval
(one ceiling division), with no outcome on the way (an outcome would be another
branch).  The repetition ``R`` then goes on as far as its events' intervals hold
``t0 + R delta`` (the *tail*).  The jump adds the counts of the whole run (``R`` times the
pattern's, and the tail's), appends its cells to the itinerary up to the cap, and
continues from the state there, exactly where the step-by-step engine would be.  A probe
that meets an outcome, an equality at ``t0`` (:class:`~solver.symbolic.Degenerate`),
another discrete part or a reflection (slope -1) is dropped; the engine steps on, and
probes again after a back-off that doubles (up to ``_BACKOFF_MAX`` events).

**Known patterns.**  A jump proves more than it uses: the ``P`` intervals say, for every
state of the pattern at every start offset, how far the pattern carries it
(:mod:`solver.networks.patterns`, "Positions").  So each jump files the pattern's ``P``
rotations under their discrete parts (the last ``_KNOWN`` per part), each with its
*window*: the free coordinates at that state from which at least one whole rotation
follows.  An event state whose free coordinate lies in a filed window jumps at once,
with no probe and no waiting for equal gaps (the window is part of what the probe
proved).  In the first ``_AFTER`` events after a jump, a discrete part with a filed
pattern but outside its windows is probed once with the pattern's period (the motion,
turned by a side, often takes up a pattern seen before), except the parts of the
pattern just left; a part with none is probed (``_SPARE`` times in all) with the period
of the pattern just left, if its line is of a kind that pattern's states lie on (turned
back by a side, the robot crosses the same pipes the other way, in as many events).
Along a ring or a long network the robot crosses each arm again and again in the same
few patterns: a crossing seen before costs the events of the turn between two patterns
and one exact step, not three repetitions of its pattern and a probe.

**Free starts.**  The step-by-step engine stops at the first repeated event state;
the event map being invertible, that is the first event state ``s1``.  In a jump the
``i``-th state of repetition ``k`` is ``v_i + b_i k delta`` in its free coordinate (its
form's value and slope at ``t0``), so the repetition where it meets ``s1``, if any, is
one division; the jump stops before it (whole repetitions only, from a probe only: a
filed window is probed again), and the engine steps onto ``s1`` itself.

**What is not jumped:** a symbolic start (the partition's), a run whose first bounce
or trace is not yet known (the trace keeps every bounce point up to its cap).

**The budget** (irrational ratios) counts exact steps: one per event stepped and one
per jump.  A jump is at least one event, so at every event the steps are at most the
events, and the accelerated engine decides every start the stepping engine decides
within the same budget, and more.  The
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
from solver.networks.patterns import Pattern
from solver.numbers.exact import Number
from solver.symbolic import Affine, Degenerate, Validity

__all__ = ["Accelerator", "probe_allowance"]

_MAX_PERIOD = 2_000     # events in a pattern: a probe costs about three events each
_REPEATS = 3            # equal gaps seen before a probe
_KEEP = 2 * _REPEATS + 1  # visits kept per discrete part (periods 1 and 2 visits apart)
_BACKOFF_MIN, _BACKOFF_MAX = 4, 4_096
_AFTER = 16             # events after a jump in which a known discrete part is probed
_SPARE = 2              # probes after a jump with the period of the pattern left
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
        # filed patterns: per discrete part, (window, pattern, rotation)
        self.known: dict[tuple[Any, ...], list[tuple[Number, Number, Pattern, int]]] = {}
        self.tried: set[tuple[Any, ...]] = set()
        self.failed: set[tuple[Any, ...]] = set()
        self.landed = 0
        self.left = 0                   # the period of the pattern last jumped
        self.left_axes: set[int] = set()  # and the axes of its states
        self.spare = 0
        self.free = free
        self.first: State | None = None
        self.next_try = 0
        self.backoff = _BACKOFF_MIN
        self.stats = {"jumps": 0, "probes": 0, "probe_events": 0, "jumped_events": 0,
                      "filed": 0}
        self.probe_cap = probe_cap
        # wider than any start offset a pattern is used at: each event's interval is
        # found from this one (solver.networks.patterns)
        cells, a = step.cells, step.a
        span = (max(max(cell.xb, cell.yb) for cell in cells)
                - min(min(cell.xa, cell.ya) for cell in cells))
        # (a velocity component 0 is refused by the specs; run_network itself divides by a)
        self.wide = 4 * span * (1 + a + (1 / a if a else 0))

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
        if walk.trace_cap is not None and len(walk.points) < walk.trace_cap:
            return None
        filed = self._filed(key, t0)
        if filed is not None:
            pattern, r = filed
            if not self.free:
                s = pattern.shift(r, t0)
                end = pattern.advance(r, s)
                if end is not None:
                    self.stats["filed"] += 1
                    return self._land(pattern, r, s, end)
        if self.probe_cap is not None and self.stats["probe_events"] >= self.probe_cap:
            return None
        period = filed[0].p if filed is not None else self._guess(key, n)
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

    def _filed(self, key: tuple[Any, ...], u: Number) -> tuple[Pattern, int] | None:
        """A filed rotation whose window holds ``u`` ("Known patterns"), or None; not at a
        discrete part whose probe failed since the last jump (a free start's jump may
        stop short of its first state, again and again)."""
        if key in self.failed:
            return None
        for lo, hi, pattern, r in self.known.get(key, ()):
            if lo < u < hi:
                return pattern, r
        return None

    def _guess(self, key: tuple[Any, ...], n: int) -> int | None:
        """Just after a jump, a period to probe once at this discrete part: that of a
        pattern filed here (from outside its windows: the motion, turned by a side, often
        takes up a pattern seen before), or else, ``_SPARE`` times, that of the pattern
        just left, at a state on a line of the kind its states lie on (turned back by a
        side, the robot crosses the same pipes the other way, in as many events)."""
        if key in self.tried or key in self.failed or n > self.landed + _AFTER:
            return None
        entries = self.known.get(key)
        if entries:
            self.tried.add(key)
            return entries[-1][2].p
        if self.spare and key[3] in self.left_axes:
            self.spare -= 1
            self.tried.add(key)
            return self.left
        return None

    def _jump(self, c: int, x: Number, y: Number, sx: int, sy: int, axis: int, p: int
              ) -> State | None:
        """Probe ``p`` events from the state at a symbolic free coordinate; jump if they
        translate it (module docstring)."""
        t0 = x if axis == 0 else y
        wide = self.wide
        validity = Validity(t0, t0 - wide, t0 + wide)
        t = Affine(0, 1, validity)
        state: tuple[Any, ...] = (c, t, y, sx, sy) if axis == 0 else (c, x, t, sx, sy)
        scratch = _Walk()
        states: list[tuple[Any, ...]] = []
        axes: list[int] = []
        bounds: list[tuple[Number, Number]] = []
        counts: list[tuple[int, int, int]] = []
        self.stats["probes"] += 1
        self.stats["probe_events"] += p
        try:
            for _ in range(p):
                validity.dlo, validity.dhi = -wide, wide
                nxt = self.probe.event(scratch, *state)
                if isinstance(nxt, _Stop):
                    return None
                state, axis1 = nxt[:5], nxt[5]
                states.append(state)
                axes.append(axis1)
                bounds.append((validity.dlo, validity.dhi))
                counts.append((scratch.bounces, scratch.crossings, len(scratch.itinerary)))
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
        pattern = Pattern.of(t0, delta, bounds, counts, states, axes, (c, x, y, sx, sy), axis,
                             scratch.itinerary)
        end = pattern.advance(0, 0) if self.first is None else self._free_end(pattern)
        if end is None:
            return None
        self._file(pattern)
        return self._land(pattern, 0, 0, end)

    def _free_end(self, pattern: Pattern) -> tuple[int, int] | None:
        """A free start's jump: whole repetitions only, stopping before the one in which
        a state of the pattern is the first state ("Free starts")."""
        assert self.first is not None
        whole = pattern.rotations(0, 0)
        reps = min(whole, _before(self.first, list(pattern.states), pattern.t0,
                                  pattern.delta, whole))
        return (reps, 0) if reps > 0 else None

    def _land(self, pattern: Pattern, r: int, s: Number, end: tuple[int, int]) -> State:
        """Add the run from position ``(0, r)`` to ``end`` to the walk, in one exact step,
        and return the state there."""
        walk = self.walk
        k, e = end
        events0, bounces0, crossings0, legs0 = pattern.total(0, r)
        events, bounces, crossings, legs = pattern.total(k, e)
        walk.bounces += bounces - bounces0
        walk.crossings += crossings - crossings0
        walk.events += events - events0
        walk.work += 1
        cells = pattern.cells
        room = ITINERARY_CAP - len(walk.itinerary)
        n = min(legs - legs0, room)
        if cells and n > 0:
            # the cells from the legs0-th on, of the pattern's cells repeated
            cut = legs0 % len(cells)
            turned = cells[cut:] + cells[:cut]
            walk.itinerary.extend((turned * -(-n // len(cells)))[:n])
        self.stats["jumps"] += 1
        self.stats["jumped_events"] += events - events0
        reps = k - (1 if e < r else 0)
        self.backoff = _BACKOFF_MIN if reps >= _POOR else min(2 * self.backoff, _BACKOFF_MAX)
        if reps < _POOR:
            self.next_try = walk.events + self.backoff
        self.visits.clear()
        self.landed = walk.events
        self.failed.clear()
        # the pattern just left is not probed again from outside its windows
        self.tried = {pattern.key(i) for i in range(pattern.p)}
        self.left, self.spare = pattern.p, _SPARE
        self.left_axes = set(pattern.axes)
        return pattern.state(k, e, s)

    def _file(self, pattern: Pattern) -> None:
        """File the pattern's rotations under their discrete parts, with their windows
        ("Known patterns")."""
        for r in range(pattern.p):
            window = pattern.window(r)
            if window is None:
                continue
            entries = self.known.setdefault(pattern.key(r), [])
            entries.append((*window, pattern, r))
            del entries[:-_KNOWN]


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
