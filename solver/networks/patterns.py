"""A probed pattern of network events, and how far it carries a state, exactly.

:mod:`solver.networks.accelerate` probes ``P`` events from an event state whose free
coordinate is the symbolic ``t`` (the start ``t0`` of the probe its representative).
The probe keeps, for each event ``e = 1 .. P`` on its own, the open interval ``I_e``
around ``t0`` on which that event's comparisons (every branch of it, the corner test
included) keep the signs they have at ``t0``: its :class:`~solver.symbolic.Validity` is
reset to a wide interval before the event and read after it.  The forms of the states are
affine in ``t`` everywhere; the branches are the probe's where the ``I_e`` hold.  A
:class:`Pattern` keeps these intervals and the counts after each event; it is one whose
``P``-th state is the start's discrete part at ``t + delta`` (a translation).

**Positions.**  A run along the pattern is at position ``(k, e)``: ``e`` events into the
repetition that starts at ``t + k delta``; ``(k, P)`` is ``(k + 1, 0)``.  The engine is a
function of the state, so what follows a state does not depend on how it was reached:
if the state at position ``(k, e - 1)`` is the probe's ``(e - 1)``-th form at
``t + k delta``, and ``t + k delta`` lies in ``I_e``, then the ``e``-th event takes the
probe's branches and the state at ``(k, e)`` is the ``e``-th form there, with the
probe's bounces, crossings and cells of that event.  So from a state that is the
``r``-th form at ``t`` (position ``(0, r)``: the start state itself for ``r = 0``, or a
state met in the middle of a pattern, after a turn at a side), the run goes through the
positions that follow for as long as each one's interval holds its repetition's start.
The start state at ``t`` need not be one the run went through, nor lie in its cell.

**How far** (:meth:`Pattern.advance`).  A full rotation ``k`` (from ``(k, r)`` to
``(k + 1, r)``) needs ``t + k delta`` in ``S_r``, the intersection of the ``I_e`` with
``e > r``, and ``t + (k + 1) delta`` in ``Q_r``, that of the ``I_e`` with ``e <= r``; the
``k`` for which a point ``t + k delta`` lies in a fixed interval form one run of integers
(one ceiling division).  After the ``R`` full rotations the last repetition goes on
while its events' intervals hold its start: the *tail*.  The end position carries every
count the step-by-step engine would add (differences of the counts per position), and
the state it would be in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from solver.numbers.exact import Number
from solver.symbolic import Affine

__all__ = ["Pattern", "discrete_part"]

State = tuple[int, Number, Number, int, int]


@dataclass(frozen=True, slots=True)
class Pattern:
    """A probed translation pattern (module docstring).

    ``bounds[e - 1]`` is ``I_e`` as offsets from ``t0``; ``counts[e - 1]`` the bounces,
    crossings and cells entered in the first ``e`` events; ``states[e - 1]`` and
    ``axes[e - 1]`` the state after them (forms in ``t``) and its axis; ``start`` the
    start's state (its free coordinate ``t0``) and ``axis``; ``cells`` the cells entered in
    one repetition.
    """

    t0: Number
    delta: Number
    bounds: tuple[tuple[Number, Number], ...]
    counts: tuple[tuple[int, int, int], ...]
    states: tuple[tuple[Any, ...], ...]
    axes: tuple[int, ...]
    start: State
    axis: int
    cells: tuple[int, ...]
    suffix: tuple[tuple[Number, Number], ...] = ()   # S_r for r = 0 .. P - 1
    prefix: tuple[tuple[Number, Number], ...] = ()   # Q_r for r = 1 .. P - 1 (index r - 1)

    @staticmethod
    def of(t0: Number, delta: Number, bounds: list[tuple[Number, Number]],
           counts: list[tuple[int, int, int]], states: list[tuple[Any, ...]],
           axes: list[int], start: State, axis: int, cells: list[int]) -> Pattern:
        """The pattern, with the intersections ``S_r`` and ``Q_r`` of its intervals."""
        suffix, prefix = [bounds[-1]], [bounds[0]]
        for lo, hi in reversed(bounds[:-1]):
            suffix.append((max(lo, suffix[-1][0]), min(hi, suffix[-1][1])))
        for lo, hi in bounds[1:-1]:
            prefix.append((max(lo, prefix[-1][0]), min(hi, prefix[-1][1])))
        return Pattern(t0, delta, tuple(bounds), tuple(counts), tuple(states), tuple(axes),
                       start, axis, tuple(cells), tuple(reversed(suffix)),
                       tuple(prefix[:len(bounds) - 1]))

    @property
    def p(self) -> int:
        return len(self.states)

    def key(self, r: int) -> tuple[Any, ...]:
        """The discrete part at position ``r`` (``0 <= r < P``)."""
        if r == 0:
            return discrete_part(self.start, self.axis)
        return discrete_part(self.states[r - 1], self.axes[r - 1])

    def form(self, r: int) -> tuple[Number, Number] | None:
        """The free coordinate at position ``r`` as ``(v, b)``: ``u = v + b s`` at the start
        ``t0 + s`` (None if it does not move)."""
        if r == 0:
            return self.t0, 1
        state, axis = self.states[r - 1], self.axes[r - 1]
        free = state[1] if axis == 0 else state[2]
        if type(free) is not Affine or not free.b:
            return None
        return free.v, free.b

    def window(self, r: int) -> tuple[Number, Number] | None:
        """The free coordinates at position ``r`` from which at least one full rotation is
        reached: ``s`` in ``S_r`` and ``s + delta`` in ``Q_r``, as an open interval of ``u``."""
        form = self.form(r)
        if form is None:
            return None
        lo, hi = self.suffix[r]
        if r:
            rlo, rhi = self.prefix[r - 1]
            lo, hi = max(lo, rlo - self.delta), min(hi, rhi - self.delta)
        if not lo < hi:
            return None
        v, b = form
        ends = sorted((v + b * lo, v + b * hi))
        return ends[0], ends[1]

    def shift(self, r: int, u: Number) -> Number:
        """The start offset ``s`` whose position ``r`` has free coordinate ``u``."""
        form = self.form(r)
        assert form is not None, "a window is only filed for a moving coordinate"
        v, b = form
        return (u - v) / b

    def rotations(self, r: int, s: Number) -> int:
        """The full rotations from ``(0, r)`` at the start offset ``s`` (module docstring,
        "How far")."""
        count = _run(self.suffix[r], s, self.delta, 0)
        if r:
            count = min(count, _run(self.prefix[r - 1], s, self.delta, 1))
        return count

    def advance(self, r: int, s: Number) -> tuple[int, int] | None:
        """The last position reached from ``(0, r)`` at the start offset ``s``: the full
        rotations, then the tail (module docstring, "How far"); None when not even the
        next position is reached."""
        p, delta = self.p, self.delta
        k, e = self.rotations(r, s), r
        start = s + k * delta
        while e < p and _inside(self.bounds[e], start):
            e += 1
        if e == p and r:
            k, e, start = k + 1, 0, start + delta
            while e < r and _inside(self.bounds[e], start):
                e += 1
        if (k, e) == (0, r):
            return None
        return k, e

    def total(self, k: int, e: int) -> tuple[int, int, int, int]:
        """Events, bounces, crossings and cells entered from ``(0, 0)`` to ``(k, e)``."""
        bounces, crossings, legs = self.counts[-1]
        b, c, n = self.counts[e - 1] if e else (0, 0, 0)
        return k * self.p + e, k * bounces + b, k * crossings + c, k * legs + n

    def state(self, k: int, e: int, s: Number) -> State:
        """The state at position ``(k, e)`` of the run from ``t0 + s``."""
        if e == 0:
            k, e = k - 1, self.p
        c, x, y, sx, sy = self.states[e - 1]
        shift = s + k * self.delta
        return (c, _at(x, shift), _at(y, shift), sx, sy)


def _inside(bound: tuple[Number, Number], s: Number) -> bool:
    return bool(bound[0] < s < bound[1])


def _run(bound: tuple[Number, Number], s: Number, delta: Number, k0: int) -> int:
    """How many consecutive ``k >= k0`` have ``s + k delta`` inside ``bound`` (0 if ``k0``
    does not): the ``k`` with ``s + k delta`` inside form one run of integers."""
    if not _inside(bound, s + k0 * delta):
        return 0
    end = bound[1] if delta > 0 else bound[0]
    # the k >= 0 with s + k delta before the end; int: floor of an mpq is an mpz
    return -int(math.floor(-(end - s) / delta)) - k0  # noqa: RUF046


def discrete_part(state: tuple[Any, ...], axis: int) -> tuple[Any, ...]:
    """An event state's discrete part: cell, signs, axis and fixed coordinate (a probed
    state's read at the representative)."""
    c, x, y, sx, sy = state
    fixed = y if axis == 0 else x
    return (c, sx, sy, axis, fixed.v if type(fixed) is Affine else fixed)


def _at(c: Any, shift: Number) -> Any:
    """A probed coordinate at the start ``t0 + shift`` (a fixed one is itself)."""
    return c.v + c.b * shift if type(c) is Affine else c
