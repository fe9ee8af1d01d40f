"""Jumping over repeated patterns of junction crossings, exactly.

The step-by-step engine (:func:`solver.engine.run.run` with ``accelerate=False``) pays
one loop iteration per junction crossing.  For a small slope the robot repeats the
same few crossings thousands or millions of times, each time a little further along a
junction portal.  This module finds such repetitions and jumps over them in
O(log m) exact steps; it returns the same :class:`~solver.engine.run.Decision` as
the step-by-step engine (outcome, bounces, ``at``, crossings, itinerary, period).

The crossing map.  A crossing state (what the engine holds just after a junction
crossing) is a discrete part ``d = (segment, part, sigma, tau, fixed coordinate)``
and one free coordinate ``x`` (``w`` just after crossing forward, where ``u = 0``;
``u`` just after crossing back into a junction, where ``w`` is 0 or 1).  One *step*
runs the engine from a crossing state to the next one.  Every decision it makes (how
many walls a fold touches, which boundary line of a junction square comes first,
whether a point lands exactly on a wall or a corner) is a comparison between numbers
that, once the earlier decisions are fixed, are affine functions of ``x`` with slope
``+-1`` or ``+-r``: the step is a piecewise isometry, and so is a run of ``P`` steps.

The *record* of a step lists those decisions (the tokens of :func:`_step`: the fold
count and the sides reached, every reflection and where on the square's boundary it
happened, every change of direction).  Two starts with the same discrete part and the
same record took the same branch at every comparison, so they are mapped by the same
affine map.  The set ``I`` of ``x`` whose ``P``-step record equals a given record is
an intersection of preimages of intervals (and of points, for the equality branches)
under affine maps, hence *convex*: an interval, possibly a single point.

The jump.  Suppose the last ``2P`` steps were two copies of one record ``R`` with
the same discrete part at crossings ``n - 2P``, ``n - P``, ``n`` and the free
coordinate advanced by the same ``delta != 0`` twice.  Then the ``P``-step map ``F``
on the piece of ``R`` satisfies ``F(x - delta) = x`` and ``F(x) = x + delta`` for
two distinct points, so ``F`` is the translation by ``delta`` there.  Let
``T`` be the largest ``t`` such that the step-by-step engine, started at
``x + t * delta``, produces the record ``R`` again (found by exponential and binary
search; each probe is ``P`` real engine steps in exact arithmetic).  By convexity
every ``t`` in ``0..T`` produces ``R``, so the engine goes through
``x, x + delta, ..., x + (T + 1) * delta`` with ``P`` crossings, the same bounces
and the same legs between consecutive ones, and no outcome on the way (an outcome
would change the record).  We add ``(T + 1)`` times the pattern's crossings, bounces
and legs and continue step by step from ``x + (T + 1) * delta``, which is exactly
where the step-by-step engine would be after the same number of crossings.

Nesting.  The run is kept as a history of *events*: a step (its record), or a jump
``("J", m, Q)`` over ``m`` repetitions of a pattern ``Q``.  Patterns are looked for
among events, so a pattern may hold jumps, and the jumps over it are nested (along a
periodic staircase the same few jumps recur two segments further on; the jumps over
them are one exact step for the whole climb).  The argument is the one above, applied
to the *expanded* record: the sequence of step records that the events stand for.
The history events are ones the run went through, each verified, so repetitions
``t = -2, -1`` have the expanded record; the set of ``x`` with one expanded record is
convex (the same intersection of preimages, only longer); the pattern's map is the
translation by ``delta`` (two points, slope ``+-1``).  A probe at repetition ``T``
*replays* the events (:func:`_replay`): a step is one real engine step whose record
must be the stored one; an inner jump ``(m, Q)`` is checked by replaying ``Q`` at
its first and its last repetition, which by the same convexity (and, when ``Q``
moves along the chain, the chain being alike over every segment its repetitions
visit, checked by :func:`_periodic_room`) covers every repetition between.  So a
successful replay means the step-by-step engine produces exactly the expanded record,
and the nested jump is exact.  A replay that fails only makes the jump shorter.

Finding periods.  A period of ``p`` events ends with the event it starts after, so the
earlier events that may start one are looked up by the last event's discrete part (up
to the segment's parity) *and* record: a jump's record is rare, so a pattern of many
events between two jumps is found as soon as it has repeated twice.

The legs.  A jump's legs are built once from its pattern's events, as nested runs of
:mod:`~solver.engine.itinerary` (the legs of a nested jump are a run of runs), never
expanded per repetition: the answer's size follows the events, not the crossings.

Where nesting stops.  A pattern of jumps repeats only when the inner jumps have the
same repetition counts; along a rotation-like motion they take two values ``m`` and
``m + 1`` (and a corridor's fold count two values ``n``, ``n + 1``) in a Sturmian
order, and a level whose counts follow each other in a fixed order repeats only as
often as the next partial quotient of the motion's rotation number.  Slopes whose
partial quotients are small (``2**(1/3)`` on the k=8000 staircase, chain A at some
``1/q``) therefore compress little: that needs induction on the first-return map
(Rauzy--Zorich), not observed repetitions.  Measured on chain A at ``1/10**9``: the
robot crosses segments 0-1 in units (a jump of ``m0`` repetitions, three steps, a jump
of ``m1``, one step) with ``(m0, m1)`` among ``23809522``, ``23809523`` in a Sturmian
order, and a stretch of such units lasts about four of them before a boundary: no
fixed-count pattern of units repeats twice within it, so no observed nesting can apply
(at ``1/10**6`` the counts are constant and one nested jump takes seven units).  A
jump over units of varying counts needs the exact domain of each count (the induction's
intervals), which the probes do not give: :mod:`solver.symbolic`'s validity intervals
would (not done).

Known patterns.  Finding a pattern from the history costs two observed repetitions
plus the steps that lead into it, at every boundary of the motion.  But the motion comes
back to the same patterns: on chain A at ``1/10**9`` the robot crosses back and forth
along segment 0 in two patterns of two crossings, 74 jumps over them alternating with
a few steps at the boundaries; along a staircase the patterns of one pair of segments
recur at the next.  Every jump over a pattern without a segment shift files it
(:class:`_Known`) under its discrete part, the segment's parity, the record that led
into it and the shape (lengths and turns) of the segments it visits; where the run meets
that discrete part after that record among segments of that shape, the pattern is tried
at once: a replay of repetition 0 (none where the history ends with one repetition
already) and the probe of the guessed last repetition show, by the convexity
argument of the jump, that every repetition between has the pattern's record and is
moved by its ``delta`` (:func:`_known_jump`).  Where the guess is fewer than
``_KNOWN_MIN`` repetitions the try is not made (two replays would cost what stepping
costs).  The replay of repetition 0 is skipped too where the start lies between two
starts already shown to lie in the pattern's set ``I`` at that very discrete part
(segment included): every jump there showed its repetitions ``0..T`` (and, found from
the history, ``-2, -1``) in ``I``, so by convexity the interval they span lies in ``I``
(:meth:`_Known.prove`, :meth:`_Known.proved`).  On chain A at ``1/10**9`` the robot
starts 54 of its 61 known jumps inside such an interval, and where the guessed last
repetition lies in one too, the probe is skipped as well: 467 exact steps before, 259 now.

The step count along chain A depends on ``q = 10**e`` only through the motion's
structure, not the size of ``q``: it is periodic in ``e`` with period 6 from 10^4 on
(10^4 and 10^10 take the same exact steps, and the same time per step within the
machine's noise: the big integers of ``q = 10**10`` cost nothing measurable).

Moved patterns.  A segment shift with ``delta = 0`` (the same crossing state two
segments further on) is a *move*, not a translation, and needs neither the convexity
argument nor a probe: the engine from a crossing state reads only that state and the
segments it visits, so where those are alike, shifted, the repetition after an observed
one starts in the same state over the same geometry and makes the same steps (and the
same inner jumps, which stand for the engine's own steps); by induction so does every
later one, as far as the chain's periodicity goes (:func:`_moved_room`).  So a move is
jumped after *one* observed repetition (:func:`_moved_at`), where a translation needs
two and a probe.  Along the periodic staircase of the issue (k=100, slope 1/1000) the
motion settles after two segments into a 17-event pattern of jumps that climbs two
segments with ``delta = 0``: one repetition observed, then one exact step to the top
(130 exact steps before, 68 now; the zigzag k=1000 at 1/10^6 the same).  Without a
shift ``delta = 0`` would be a cycle.

Back-off.  Recording a step costs about twice a plain step.  Where jumps do not pay
(fewer than ``_PAYS`` crossings per exact step over ``_WINDOW_STEPS`` recorded steps:
irrational slopes whose patterns last a handful of repetitions), the loop takes
plain steps for a stretch that doubles each time (up to ``_BACKOFF_MAX``), then
records again from an empty history.  Plain steps are the engine's own steps, so this
changes the cost only.  In those quiet stretches an entrance start also learns the maps
of a few crossings (:mod:`solver.engine.memo`: observed runs with one record bracket an
interval of starts on which the map is affine), and a start inside a bracket takes one
exact affine step instead of the engine's steps.  The check comes every 32 recorded
steps (it was 256): on the algebraic cases the learnt maps carry most of the motion,
and a recording stretch that does not pay is cut sooner.  Exact steps on six k=1000..8000
cases (2**(1/3) staircase, sqrt(2)/100 and tan(pi/7)/100 zigzags, (1+sqrt(2))/100,
1/2**(1/3) and tan(pi/7)/100 staircases): 12035 -> 9726, 48060 -> 40976, 10160 -> 10160,
97883 -> 31853, 2154 -> 1584, 9802 -> 9802; the rational cases are unchanged.

Giving back.  A rational entrance start comes here from the scaled walk
(:func:`~solver.engine.scaled.walk_scaled`, a crossing for about 2 us against about 25 us
for an exact step here), after a number of crossings that only guesses whether the run
is long.  Where the jumps do not pay (fewer than 16 crossings per exact step over 32),
the walk takes the next stretch back and hands its state over again (:class:`_Rescale`):
the step-by-step engine's own crossings, so this changes the cost only.

An irrational entrance start from a height ``a + b/s`` (a rational one, or a cut point
of the partition) gives back the same way to the walk on pairs of integers
(:func:`~solver.engine.pairs.walk_pairs`: a crossing for about 3.5 us, against 50 to
210 us for an exact step here on field numbers, ``sqrt(2)`` to ``tan(pi/7)``).  Every
coordinate of the run is of the kinds ``(x + y*s)/G``, ``(x + y/s)/G`` that walk uses
(its docstring's induction; a jump adds a multiple of a difference of two such
coordinates, a learnt map is ``x -> c +- x``), so a crossing state converts exactly both
ways (:func:`~solver.engine.pairs._to_pair`; anything else is an engine bug), and the
stretch is the step-by-step engine's own crossings.  The rule looks further back than
the rational one: the last 24 windows of 32 exact steps (recorded or quiet) must have
made fewer than 32 crossings per step, since a nested jump needs the history of many
poor windows before it pays (the ``tan(pi/7)/100`` zigzag: 13 windows of about 12
crossings per step, then one nested jump over about 60,000 crossings).  A quadratic
field never gives back: its exact steps cost about 45 us, so at its usual 10 to 15
crossings per step the engine costs what the walk on pairs costs per crossing
(measured, CPU s without and with: the ``sqrt(2)/100`` zigzag of 8000 segments 1.8-2.1
against 2.1-2.7, the ``(1+sqrt(2))/100`` staircase 1.3-1.4 against 1.6-2.3); it still
resumes from :func:`~solver.engine.run.run`'s first walk on pairs.  The budget counts a
stretch of ``N`` crossings on pairs as ``ceil(N / 64)`` units, each at least one
crossing and about an exact step's time ("The budget").  A run asked for its ``events``
(the partition's replay, :mod:`solver.symbolic_replay`) never gives back: its history
must be complete.  Measured (``bench/accelerate.py``'s 144 algebraic rows, the larger of
two heights, exact steps and CPU s before and after, on a shared machine): the
``tan(pi/7)/100`` staircase (5/2, 3/2) of 8000 segments, 729,784 crossings, 35,721 ->
1,444 steps, 8.4 -> 2.3 s; of 1000 segments 9,802 -> 1,157, 2.8 -> 0.7 s; the
``tan(pi/7)/100`` zigzag of 8000 segments 10,160 -> 4,727, 2.2 -> 1.8 s; the ``2**(1/3)``
staircase (5/2, 3/2) 9,726 -> 1,030, 0.87 -> 0.41 s; the mean times of the 144 rows add
up to 17.1 s before, 9.8 s after; none undecided, before or after.

Window maps (measured, not built).  On a chain that repeats with period ``pi``, the
pipe between the portal into ``R_j`` and the portal into ``R_{j+pi}`` is itself a chain
(with a side exit), and its exact partition of heights would be the complete map of one
pass across that window: one lookup per pass instead of the pass's crossings.  A pass
runs from one crossing of such a portal to the next, so a run needs as many passes as it
crosses the portals of one residue of ``j`` (the best one), counted with the reference
on the six slowest algebraic rows (crossings, passes forward + backward, exact steps
before pairs): ``tan(pi/7)/100`` staircase (5/2, 3/2) k=8000 729,784, 1,750 + 1,750,
35,721; the same k=1000 170,181, 659 + 160, 9,802; ``sqrt(2)/100`` zigzag k=8000
496,205, 2,710 + 710, 40,976; ``tan(pi/7)/100`` zigzag k=8000 745,192, 811 + 811, 10,160;
``(1+sqrt(2))/100`` staircase (3/2, 3) k=8000 334,087, 5,831 + 1,832, 31,853; but
``2**(1/3)`` staircase (5/2, 3/2) k=8000 81,004, 17,921 + 17,921, 9,726 (about two
crossings per pass: windows cannot pay there).  The windows' partitions are small
(``tan(pi/7)/100`` on lengths 5/2, 3/2: 3 and 7 pieces, 10 and 80 ms).  Returned runs
cross backward as often as forward, so a window needs its reversed form too, and the
sub-chain's corners that the pipe lacks (the portal ends) must be stepped through.

The budget.  An irrational slope has no crossing bound, so the run stops at a budget and
answers ``undecided`` (never the true answer from the entrance: docs/model.md).  The
budget counts this engine's own exact work, not junction crossings: one unit per live
engine step, per jump, per learnt-map step and per 64 crossings walked on pairs ("Giving
back").  Each unit is at least one crossing (a step is one, a jump at least one
repetition of a pattern of at least one, a learnt map ``B >= 4``, a stretch on pairs at
least as many crossings as units), so ``work <= crossings + 1`` (the last step may end
without crossing) and the engine decides every start that the step-by-step engine
decides at the same budget (there a unit is one crossing), and many more.  Jumps are not
cut at the budget: every decision is the one the step-by-step engine would reach with an
unbounded budget, and ``crossings`` reports the true crossing count.  The probes that
size a jump are exact steps too, ``O(P log T)`` per jump and not counted as work; a
safety net stops the run if all exact steps (probes with them) reach ``4 * budget +
10_000``, so time stays bounded by the budget (on the benchmark's 288 algebraic
decisions all exact steps are at most 2.93 times the work, 0 undecided).  The
``undecided`` answer names what ran out: ``{"steps": budget}``, or ``{"probe_steps": 4 *
budget + 10_000}`` for the safety net (never seen in the tests or the benchmarks).

What is capped so that the answer stays that of the step-by-step engine:

* free starts jump over single-level patterns only (the history is cleared after a
  jump), and the step-by-step engine stops at the first repeated crossing state,
  which (the billiard map being invertible) is the state after the first crossing.
  Within a jump every intermediate crossing state moves on an arithmetic progression;
  the jump stops before the one that would meet the first state;
* drawing (``trace_cap``) and the first bounce point: no jump before they are known.

Only ``mpq`` and :class:`~solver.numbers.exact.Algebraic` coordinates are accelerated:
the symbolic coordinates of :mod:`solver.symbolic` (which record the comparisons they
meet) go to the step-by-step engine.  The partition instead runs this engine at a
piece's representative and replays its events (``run_accelerated(..., events=)``) on
the symbolic height (:mod:`solver.symbolic_replay`, which states why that gives the
step-by-step walk's interval).  No float decides anything here.
"""

from __future__ import annotations

import bisect
import math
from collections import deque
from collections.abc import Iterable, Sequence
from typing import Any

from gmpy2 import mpq

from solver.engine import junction
from solver.engine.itinerary import FLAT_ITINERARY_MAX, Itinerary, ItineraryBuilder, shifted
from solver.engine.memo import Learner
from solver.engine.pairs import pair_walkable, walk_pairs
from solver.engine.run import (
    CORRIDOR,
    END,
    Decision,
    EntranceStart,
    FreeStart,
    Outcome,
    _back,
    _forward,
    _global,
    _in_field,
    _initial_state,
    _trace,
    _Walk,
    crossing_bound,
)
from solver.engine.scaled import Handoff, walk_scaled
from solver.engine.unfold import fold
from solver.errors import EngineInvariant
from solver.geometry import Chain
from solver.numbers.exact import Algebraic, Number, as_number
from solver.numbers.quadratic import Quadratic

__all__ = ["FLAT_ITINERARY_MAX", "accelerable", "run_accelerated"]

_WINDOW = 4096                  # the longest pattern (in crossings) looked for
_CANDIDATES = 6                 # earlier occurrences of a discrete part tried as periods
_WINDOW_STEPS = 32              # recorded steps between checks that the jumps pay
_PAYS = 3                       # crossings per exact step below which recording stops
_BACKOFF, _BACKOFF_MAX = 256, 1 << 16
_BREAKS_KEY = "accelerate.breaks"  # in Chain.field_tables: where the chain stops repeating
_PROBE_ALLOWANCE, _PROBE_FLOOR = 4, 10_000     # all exact steps (probes too): 4 x budget + 10^4
_MEMO_SPANS = (4, 16)           # crossings per learnt map in quiet stretches (memo.py)
_KNOWN_MIN = 16                 # repetitions guessed below which a known pattern is not tried
_CROSS, _STOP = "cross", "stop"
_THETA: dict[Any, float] = {}   # a float near each field's theta, for guesses (_rough)
_MPQ = type(mpq(0))

State = tuple[int, int, Any, Any, int, int]       # (i, part, u, w, sigma, tau)


def accelerable(start: EntranceStart | FreeStart) -> bool:
    """Whether the start's coordinates are plain exact numbers (not symbolic)."""
    if isinstance(start, EntranceStart):
        values: Sequence[object] = (start.y0, start.slope)
    else:
        values = (*start.point, *start.velocity)
    return all(isinstance(v, (_MPQ, Algebraic, int)) for v in values)


class _Recorder:
    """The walk interface of :func:`junction.traverse`, writing a step's record."""

    recording = True

    def __init__(self, lengths: Sequence[Number]) -> None:
        self.lengths = lengths
        self.rec: list[tuple[object, ...]] = []
        self.legs: list[tuple[int, str]] = []
        self.bounces = 0
        self.i0 = 0                     # the step's first segment: records are relative
        # the event coordinates: (w, None) lies in (0, 1), (u, L) in (L - 1, L)
        self.vals: list[tuple[Any, Any]] = []

    def bounce(self, i: int, u: Number, w: Number) -> None:
        length = self.lengths[i]
        self.bounces += 1
        self.rec.append(("b", u == length, u == length - 1, u == 0, w == 0, w == 1))
        self.vals.append((u, length))
        self.vals.append((w, None))

    def visit(self, i: int, sigma: int) -> None:
        self.rec.append(("v", i - self.i0, sigma))
        self.legs.append((i + 1, "forward" if sigma > 0 else "backward"))


class _QuietRecorder:
    """The walk interface for a step that records nothing (the engine between patterns)."""

    recording = False

    def __init__(self, walk: _Walk) -> None:
        self.walk = walk
        self.legs: list[tuple[int, str]] = []
        self.bounces = 0

    def bounce(self, i: int, u: Number, w: Number) -> None:
        self.bounces += 1
        self.walk.bounce(i, u, w)

    def visit(self, i: int, sigma: int) -> None:
        self.legs.append((i + 1, "forward" if sigma > 0 else "backward"))


class _LiveRecorder(_Recorder):
    """A recorder that also updates the real walk (bounces, first bounce, trace)."""

    def __init__(self, walk: _Walk) -> None:
        super().__init__(walk.lengths)
        self.walk = walk

    def reset(self) -> _LiveRecorder:
        """Empty for the next step (one recorder per run, fresh lists per step)."""
        self.rec, self.legs, self.vals, self.bounces = [], [], [], 0
        return self

    def bounce(self, i: int, u: Number, w: Number) -> None:
        length = self.lengths[i]
        self.bounces += 1
        self.rec.append(("b", u == length, u == length - 1, u == 0, w == 0, w == 1))
        self.vals.append((u, length))
        self.vals.append((w, None))
        self.walk.bounce(i, u, w)


def _step(walk: _Walk, rec: Any, st: State, live: bool
          ) -> tuple[str, Any, State]:
    """The step-by-step engine's loop body, from one crossing state to the next.

    Returns ``(_CROSS, None, state)`` or ``(_STOP, (outcome, i, u, w), state)``.
    It follows :func:`solver.engine.run.run` branch for branch; ``rec`` gets the record.
    """
    chain, lengths = walk.chain, walk.lengths
    k = len(lengths)
    ends = walk.__dict__.get("_ends") or _ends(walk)
    exit_end = chain.exit == "end"
    i, part, u, w, sigma, tau = st
    i0 = rec.i0 = i
    recording = rec.recording
    if recording:
        tokens, vals = rec.rec, rec.vals
    inverses, level, vertex_sets = walk.inverses, walk.level, walk.vertices
    while True:
        c = ends[i]
        if part == CORRIDOR:
            target = c if sigma > 0 else level[0]
            dist = target - u if sigma > 0 else u - target
            w0, tau0 = w, tau
            w, tau, n = fold(w, tau, dist * inverses[i & 1])
            if n:
                if live:
                    walk.corridor_bounces(i, u, w0, sigma, tau0, n)
                rec.bounces += n
            if recording:
                vals.append((w0, None))
                vals.append((w, None))
                tokens.append(("c", i - i0, sigma, tau0, n, tau, w0 == 0, w0 == 1, w == 0,
                               w == 1, not dist))
            u = target
            if dist and (w == 0 or w == 1):
                if (u, 0 if w == 0 else 1) in vertex_sets[i]:
                    return _STOP, (Outcome.CORNER, i, u, w), st
                rec.bounce(i, u, w)
                tau = -tau
            if sigma > 0:
                if exit_end and i == k - 1:
                    return _STOP, (Outcome.EXIT, i, u, w), st
                part = END
                continue
            if i == 0:
                return _STOP, (Outcome.RETURNED, i, u, w), st
            i, u, w, sigma, tau = _back(walk, i, w, tau)
            part = END
        else:
            event, u, w, sigma, tau = junction.traverse(
                rec, i, u, w, sigma, tau, c, lengths[i], walk.slopes[i & 1], inverses[i & 1],
                vertex_sets[i], chain.open_sides[i], level)
            if recording:
                tokens.append(("j", event, sigma, tau))
            if event == junction.CORNER:
                return _STOP, (Outcome.CORNER, i, u, w), st
            if event == junction.BACK:
                part = CORRIDOR
                continue
            if i == k - 1:
                return _STOP, (Outcome.EXIT, i, u, w), st
            i, u, w, sigma, tau = _forward(walk, i, u, sigma, tau)
            part = CORRIDOR
        rec.visit(i, sigma)
        if recording:
            vals.append((w, None) if part == CORRIDOR else (u, lengths[i]))
        return _CROSS, None, (i, part, u, w, sigma, tau)


def _ends(walk: _Walk) -> Sequence[Number]:
    """The corridor ends ``c`` of the walk's segments, in its number type (cached)."""
    ends = walk.__dict__.get("_ends")
    if ends is None:
        chain = walk.chain
        if walk.lengths is chain.lengths:
            ends = chain.corridor_ends
        else:
            ends = _in_field(chain, walk.level[1].field)[1]  # type: ignore[union-attr]
        walk.__dict__["_ends"] = ends
    return ends  # type: ignore[no-any-return]


def _split(st: State) -> tuple[tuple[Any, ...], Any]:
    """(discrete part, free coordinate) of a crossing state."""
    i, part, u, w, sigma, tau = st
    if part == CORRIDOR:
        return (i, part, sigma, tau, u), w
    return (i, part, sigma, tau, w), u


def _join(disc: tuple[Any, ...], x: Any) -> State:
    i, part, sigma, tau, fixed = disc
    if part == CORRIDOR:
        return (i, part, fixed, x, sigma, tau)
    return (i, part, x, fixed, sigma, tau)


class _Pattern:
    """P events with one record, repeating with the free coordinate moved by ``delta``.

    An event is a step (its record, a tuple of tokens) or a jump over an inner pattern
    (``("J", m, inner)``: ``m`` repetitions of ``inner``), so patterns nest.
    """

    def __init__(self, records: list[Any], ops: list[Any], bounces: int, crossings: int,
                 disc: tuple[Any, ...], delta: Any, shift: int, vals: list[tuple[Any, Any]],
                 extent: tuple[int, int], x: Any = None) -> None:
        self.records, self.ops, self.bounces = records, ops, bounces
        self.crossings = crossings
        self.disc, self.delta, self.shift, self.vals = disc, delta, shift, vals
        self.extent = extent            # segments visited, relative to the start segment
        self.x = x
        self.check_ends = False         # matches() also checks the end state (_known_jump)
        self.one: list[Any] | None = None   # the legs of a jump's first repetition, once
        self.jumps = [_is_jump(r) for r in records]
        self.nested = any(self.jumps)
        self.key = (tuple(records), shift, disc[1:])
        # records are compared often (the history's keys, nested records): the hash of
        # the key is computed once, and an unequal hash answers without the deep compare
        self._hash = hash(self.key)

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        return isinstance(other, _Pattern) and self._hash == other._hash and \
            self.key == other.key and self.delta == other.delta

    def __hash__(self) -> int:
        return self._hash

    def placed(self, i: int) -> _Pattern:
        """The same pattern starting at segment ``i`` (its legs moved along; a copy)."""
        other = object.__new__(_Pattern)
        other.__dict__.update(self.__dict__)
        s = i - self.disc[0]
        if s:
            other.disc = (i, *self.disc[1:])
            other.ops = [_shifted_op(op, s) for op in self.ops]
            other.one = None if self.one is None else shifted(self.one, s)
        other.check_ends = True
        return other

    def at(self, x: Any, t: int) -> State:
        """The crossing state ``t`` repetitions after ``(disc, x)``."""
        i, part, sigma, tau, fixed = self.disc
        return _join((i + t * self.shift, part, sigma, tau, fixed), x + t * self.delta)

    def advance(self, st: State, t: int) -> State:
        """The crossing state ``t`` repetitions after ``st`` (which has this discrete part)."""
        d, x = _split(st)
        return _join((d[0] + t * self.shift, *d[1:]), x + t * self.delta)

    def matches(self, walk: _Walk, x: Any, t: int, stats: dict[str, int] | None,
                cache: dict[int, tuple[int, ...]]) -> bool:
        """Whether the P events from repetition ``t`` have this pattern's records (and,
        for a known pattern tried elsewhere, end where repetition ``t + 1`` starts)."""
        end = _replay(walk, self, self.at(x, t), stats, cache)
        if end is None:
            return False
        return not self.check_ends or end == self.at(x, t + 1)


def _guess(vals: list[tuple[Any, Any]], steps: Iterable[Any]) -> int | None:
    """The last repetition ``t`` before an event coordinate would leave its interval.

    ``vals`` holds a pattern's event coordinates (``(w, None)`` in ``(0, 1)``, ``(u, L)``
    in ``(L - 1, L)``), ``steps`` what each moves per repetition (the P-step map is a
    translation), so ``v + t * step`` stays in ``(lo, hi)`` for ``t`` up to a floor
    division.  This is only a guess that :meth:`_Pattern.matches` then checks, so it may
    err either way.  ``steps`` is read lazily: a coordinate without room ends it.
    """
    best = None
    for (v, length), step in zip(vals, steps):
        if not step:
            continue
        lo, hi = (0, 1) if length is None else (length - 1, length)
        if type(step) is _MPQ:
            room = (hi - v) / step if step > 0 else (v - lo) / -step
            t = (room.numerator - 1) // room.denominator    # ceil(room) - 1, in integers
        else:
            # an Algebraic step, a guess only: floats all through (no exact sign), the
            # probe decides
            fstep = _rough(step)
            if fstep == 0:
                continue
            fv = _rough(v)
            froom = (float(hi) - fv) / fstep if fstep > 0 else (fv - float(lo)) / -fstep
            if not math.isfinite(froom) or froom > 2.0 ** 62:
                continue
            t = math.ceil(froom) - 1
        if best is None or t < best:
            best = t
            if best <= 0:
                return int(best)        # no room for a repetition: the rest cannot raise it
    return None if best is None else int(best)


def _rough(x: Any) -> float:
    """A float near ``x``, for guesses only: ``a + b*sqrt(d)``, or ``p(theta)`` by Horner's
    rule in floats, without a certified ball."""
    a = getattr(x, "a", None)
    if a is not None and hasattr(x, "b"):
        d = x.field.d
        return float(a) + float(x.b) * math.sqrt(float(d))
    p = getattr(x, "p", None)
    if p is None:
        return float(x)
    theta = _THETA.get(x.field)
    if theta is None:
        theta = _THETA[x.field] = float(x.field.theta_ball(64).mid())
    value = 0.0
    for c in reversed(p.coeffs()):
        value = value * theta + float(c)
    return value


def _is_jump(record: Any) -> bool:
    return type(record) is tuple and len(record) == 3 and record[0] == "J"


def _replay(walk: _Walk, pattern: _Pattern, st: State, stats: dict[str, int] | None,
            cache: dict[int, tuple[int, ...]]) -> State | None:
    """Run the pattern's events from ``st`` exactly; the end state, or None on a mismatch.

    A step is one real engine step whose record must be the stored one.  A jump
    ``(m, inner)`` is checked at its first and its last repetition (``inner`` replayed
    from there, each ending ``inner.delta`` further on: the translation at two points);
    by convexity of the set of starts with the inner record (and, for a
    segment shift, the chain alike over the segments all repetitions visit) every
    repetition between has it too.
    """
    k = walk.chain.k
    d, _x = _split(st)
    if d[1:] != pattern.disc[1:] or not 0 <= st[0] < k:
        return None
    if stats is not None:
        stats["probes"] = stats.get("probes", 0) + 1
    rec = _Recorder(walk.lengths)
    for want, jump in zip(pattern.records, pattern.jumps):
        if jump:
            _, m, inner = want
            d, _x = _split(st)
            if d[1:] != inner.disc[1:]:
                return None
            if inner.shift:
                lo, hi = inner.extent
                i = st[0]
                if _periodic_room(walk.chain, inner.shift, i + lo, i + hi,
                                  cache) < m - 1:
                    return None
            # the first and the last repetition, each ending where the next one starts
            if _replay(walk, inner, st, stats, cache) != inner.advance(st, 1):
                return None
            if m > 1 and _replay(walk, inner, inner.advance(st, m - 1), stats, cache) != \
                    inner.advance(st, m):
                return None
            st = inner.advance(st, m)
            continue
        if stats is not None:
            stats["steps"] = stats.get("steps", 0) + 1
        rec.rec, rec.vals, rec.legs = [], [], []
        kind, _, st = _step(walk, rec, st, False)
        if kind != _CROSS or tuple(rec.rec) != want:
            return None
    d, _x = _split(st)
    if d[1:] != pattern.disc[1:]:
        return None
    return st


def _shifted_op(op: tuple[Any, ...], s: int) -> tuple[Any, ...]:
    """A pattern's legs op (:func:`_apply_legs`) with ``s`` added to its segment numbers."""
    if op[0] == "v":
        return ("v", [(g + s, way) for g, way in op[1]])
    _, items, m, shift = op
    return ("t", shifted(items, s), m, shift)


def _apply_legs(legs: ItineraryBuilder, ops: Sequence[Any]) -> None:
    """Visit the legs of a pattern's events: a step's legs, or a jump's repeated items."""
    for op in ops:
        if op[0] == "v":
            for leg in op[1]:
                legs.visit(leg)
        else:
            _, items, m, shift = op
            legs.repeat_items(items, m, shift)


def _jump_op(pattern: _Pattern, reps: int) -> tuple[Any, ...]:
    """The legs of ``reps`` repetitions of the pattern after its last seen one.

    ``("t", items, reps, shift)``: the items (legs and runs, :mod:`~solver.engine.itinerary`)
    of the jump's first repetition, built once from the pattern's events (so a nested jump
    costs the size of its pattern, never its repetitions).
    """
    items = pattern.one
    if items is None:
        one = ItineraryBuilder()
        _apply_legs(one, pattern.ops)
        items = pattern.one = shifted(one.items(), pattern.shift)
    return ("t", items, reps, pattern.shift)


def run_accelerated(chain: Chain, start: EntranceStart | FreeStart, *, budget: int,
                    trace_cap: int | None, stats: dict[str, int] | None = None,
                    resume: Handoff | None = None, events: list[Any] | None = None
                    ) -> Decision:
    """:func:`solver.engine.run.run`'s answer, with repeated patterns jumped over.

    ``stats``, when given, receives counts of exact engine steps (``steps``, with the
    ``probes`` among them), of ``jumps`` (``nested`` of them over patterns of jumps,
    ``moved`` over moved patterns: "Moved patterns"),
    the ``work`` that the budget counts (live steps, jumps, learnt-map steps and the
    units of the crossings on pairs), the stretches given back to the scaled walk or
    the walk on pairs (``rescaled``: :class:`_Rescale`) and the crossings walked on
    pairs (``paired``).

    ``resume`` (a rational entrance start without drawing, or an irrational one from a
    height ``a + b/s``) continues the step-by-step walk of
    :func:`~solver.engine.scaled.walk_scaled` (or :func:`~solver.engine.pairs.walk_pairs`)
    where it stopped: from its crossing state, with its bounces, crossings and legs
    (crossings on pairs count toward the budget: "The budget").  The engine from a
    crossing state depends on that state only (the history is empty at any start, and
    an entrance start's first bounce point is needed for no answer), so the
    continuation is the step-by-step engine's, and the answer too.

    ``events``, when given (an entrance start from the beginning: no ``resume``), receives
    the run's history as it happens, for a symbolic replay (:mod:`solver.symbolic_replay`):
    ``("S", state)`` for an engine step that crossed (``state`` the crossing state after
    it), ``("M", span, state)`` for a learnt map of ``span`` crossings, ``("J", pattern,
    reps, state)`` for a jump over ``reps`` repetitions of ``pattern`` from the state
    before it, and last ``("X", outcome)`` for the step that stopped the run (none when
    the run ends ``undecided``).  Asking changes neither the answer nor the work.
    """
    if events is not None and (resume is not None or isinstance(start, FreeStart)):
        raise EngineInvariant("events: an entrance start from the entrance only")
    slope = start.slope
    rational = not isinstance(slope, Algebraic)
    field_ = None if rational else slope.field  # type: ignore[union-attr]
    one = as_number(1, field_)
    if rational:
        lengths, vertex_sets = chain.lengths, chain.local_vertices
    else:
        lengths, _ends, vertex_sets = _in_field(chain, field_)  # type: ignore[assignment,arg-type]
    inverse = one / slope
    walk = _Walk(chain, lengths, vertex_sets, (slope, inverse), (inverse, slope), trace_cap,
                 (0 * one, one))
    legs = ItineraryBuilder()
    st: State = _initial_state(chain, start, one)  # type: ignore[assignment]
    free = isinstance(start, FreeStart)
    first_key: tuple[Any, ...] | None = None
    first_bounces = 0
    guard = None
    if free:
        limit = budget if not rational else None
    else:
        limit = None if rational else budget
        if rational:
            guard = crossing_bound(chain, slope, int(start.y0.denominator))  # type: ignore[union-attr]
    paired = not free and not rational and trace_cap is None and events is None and \
        pair_walkable(start.y0, slope)  # type: ignore[union-attr]
    if resume is not None:
        if free or trace_cap is not None or not (rational or paired):
            raise EngineInvariant("resume: a rational entrance start, or one on pairs "
                                  "(solver/engine/pairs.py), without drawing only")
        st = resume.state
        walk.bounces, walk.crossings = resume.bounces, resume.crossings
        for leg in resume.itinerary:
            legs.visit(leg)
    else:
        legs.visit((st[0] + 1, "forward" if st[4] > 0 else "backward"))
    counts: dict[str, int] = stats if stats is not None else {}
    counts.setdefault("steps", 0)
    # what the budget counts: live steps, jumps, learnt-map steps, and a unit per
    # _Rescale.UNIT crossings walked on pairs (those the run resumes from included)
    counts["work"] = _Rescale.units(walk.crossings) if paired else 0
    # a rational entrance start goes back to the scaled walk where jumps do not pay, an
    # irrational one with a height a + b/s to the walk on pairs of integers
    rescale = _Rescale(chain, start, guard, walk.crossings, paired) \
        if isinstance(start, EntranceStart) and (resume is not None or paired) else None
    hist = _History()
    breaks: dict[int, tuple[int, ...]] = {}     # where the chain stops repeating, per shift
    # the back-off: while jumps do not pay (fewer than _PAYS crossings per exact step),
    # step without records for ``backoff`` steps, doubling; records cost ~2x a step
    quiet, backoff, window = 0, _BACKOFF, (0, walk.crossings, 0)
    still = _QuietRecorder(walk)
    live_rec = _LiveRecorder(walk)
    # quiet stretches of entrance starts learn maps of a few crossings (memo.py)
    learner = None if free else Learner(_MEMO_SPANS, lambda span: _window_ids(chain, span))
    # and jump again over the patterns they jumped over before (_Known)
    known = None if free else _Known(chain)
    while True:
        i_before = st[0]
        if quiet and paired and rescale is not None and rescale.due(walk, counts):
            # a quiet stretch on field numbers that does not pay: on pairs instead
            back = _give_back(rescale, walk, st, legs, counts, limit)
            if isinstance(back, Decision):
                return back
            st, quiet = back, 0
            if learner is not None:
                learner.drop()
            hist.clear()
            window = (0, walk.crossings, counts["steps"])
            continue
        if quiet and learner is not None:
            d0, x0 = _split(st)
            learnt = learner.lookup(d0, x0, None)
            if learnt is not None:
                piece, level = learnt
                span = learner.memos[level].span
                i0 = d0[0]
                end = (i0 + piece.end[0], *piece.end[1:])
                x1 = piece.image(x0)
                st = _join(end, x1)
                walk.crossings += span
                walk.bounces += piece.bounces
                for g, way in piece.legs:
                    legs.visit((g + i0, way))
                learner.feed(piece.record, piece.legs, i0, span, piece.bounces, end, x1, level)
                if events is not None:
                    events.append(("M", span, st))
                counts["steps"] += 1
                counts["memo"] = counts.get("memo", 0) + 1
                counts["work"] += 1
                if guard is not None and walk.crossings > guard:
                    raise EngineInvariant(f"crossing bound {guard} exceeded: an engine bug")
                if limit is not None and _spent(counts, limit):
                    return _undecided(walk, legs, counts, limit)
                quiet = max(0, quiet - span)
                if not quiet:
                    learner.drop()
                    hist.clear()
                    window = (0, walk.crossings, counts["steps"])
                continue
        if quiet and (learner is None or not learner.observing()):
            rec: Any = still
            still.legs, still.bounces = [], 0
        else:
            rec = live_rec.reset()
        kind, stop, st = _step(walk, rec, st, True)
        counts["steps"] += 1
        counts["work"] += 1
        for leg in rec.legs:
            if leg != legs.last:
                legs.visit(leg)
        if kind == _STOP:
            outcome, i, u, w = stop
            if events is not None:
                events.append(("X", outcome))
            return _decision(walk, legs, outcome, _global(walk, i, u, w))
        walk.crossings += 1
        if events is not None:
            events.append(("S", st))
        i, _part, u, w, sigma, tau = st
        if free:
            key = (i, u, w, sigma, tau)
            if first_key is None:
                first_key, first_bounces = key, walk.bounces
            elif key == first_key:
                return _trapped(walk, legs, walk.bounces - first_bounces)
        if guard is not None and walk.crossings > guard:
            raise EngineInvariant(f"crossing bound {guard} exceeded: an engine bug")
        if limit is not None and _spent(counts, limit):
            return _undecided(walk, legs, counts, limit)
        if quiet:
            if learner is not None and learner.observing():
                d1, x1 = _split(st)
                learner.feed((tuple(rec.rec),), rec.legs, 0, 1, rec.bounces, d1, x1)
            quiet -= 1
            if not quiet:
                if learner is not None:
                    learner.drop()
                hist.clear()
                window = (0, walk.crossings, counts["steps"])
            continue
        hist.add(st, tuple(rec.rec), [("v", rec.legs)], rec.bounces, 1,
                 (min(i_before, i), max(i_before, i)), rec.vals)
        if (walk.bounces == 0       # the first bounce not yet known (no bounce yet)
                or (trace_cap is not None and len(walk.points) < trace_cap)):
            hist.remember()
            continue
        # jump while a pattern ends here (a jump is an event too: patterns of jumps nest)
        while True:
            found = _find_jump(walk, hist, free, first_key, breaks, counts, known)
            if found is None and known is not None:
                found = _known_jump(walk, hist, known, counts, breaks)
            if found is None:
                hist.remember()
                break
            pattern, reps, x = found
            counts["jumps"] = counts.get("jumps", 0) + 1
            counts["nested"] = counts.get("nested", 0) + pattern.nested
            i_before = hist.states[-1][0]
            if events is not None:
                events.append(("J", pattern, reps, st))
            st = pattern.at(x, reps)
            walk.crossings += reps * pattern.crossings
            walk.bounces += reps * pattern.bounces
            op = _jump_op(pattern, reps)
            _apply_legs(legs, [op])
            counts["work"] += 1
            if limit is not None and _spent(counts, limit):
                return _undecided(walk, legs, counts, limit)
            if free:
                hist.clear()    # free starts: single-level jumps (see _cap_first)
                break
            lo, hi = pattern.extent
            base = i_before
            span = (reps - 1) * pattern.shift
            # repetition j (from 0) starts at segment base + j * shift
            ext = (base + lo + min(0, span), base + hi + max(0, span))
            hist.add(st, ("J", reps, pattern), [op], reps * pattern.bounces,
                     reps * pattern.crossings, ext, [])
        if rescale is not None and rescale.due(walk, counts):
            back = _give_back(rescale, walk, st, legs, counts, limit)
            if isinstance(back, Decision):
                return back
            st = back
            hist.clear()
            continue
        recorded, at_crossings, at_steps = window
        recorded += 1
        window = (recorded, at_crossings, at_steps)
        if recorded >= _WINDOW_STEPS:
            if walk.crossings - at_crossings < _PAYS * (counts["steps"] - at_steps):
                quiet, backoff = backoff, min(2 * backoff, _BACKOFF_MAX)
            else:
                backoff = _BACKOFF
            window = (0, walk.crossings, counts["steps"])


def _give_back(rescale: _Rescale, walk: _Walk, st: State, legs: ItineraryBuilder,
               counts: dict[str, int], limit: int | None) -> Decision | State:
    """A stretch walked in integers (:class:`_Rescale`): the decision, ``undecided`` where
    its crossings on pairs spend the budget, or the crossing state to go on from."""
    counts["rescaled"] = counts.get("rescaled", 0) + 1
    back = rescale.walk(walk, st, legs, counts)
    if not isinstance(back, Decision) and limit is not None and _spent(counts, limit):
        return _undecided(walk, legs, counts, limit)
    return back


class _Rescale:
    """Back to a walk in integers where jumps do not pay: the scaled walk
    (:func:`~solver.engine.scaled.walk_scaled`) for a rational entrance start that the
    walk handed over, the walk on pairs (:func:`~solver.engine.pairs.walk_pairs`) for an
    irrational slope from a height ``a + b/s`` (``paired``).

    A crossing of the scaled walk costs about 2 us, an exact step here (with the jump
    search) about 25 us; a crossing on pairs about 3.5 us, an exact step on field numbers
    about 200 us (``tan(pi/7)/100``).  So every ``CHECK`` exact steps (probes too), where
    the run crossed fewer than ``PAYS`` junctions per exact step since the last check
    (on pairs: fewer than ``PAIR_PAYS`` over the last ``PAIR_WINDOWS`` checks, and never
    in a quadratic field: the module docstring, "Giving back"), the walk takes the next
    ``span`` crossings (from ``SPAN``,
    doubling while that keeps happening, up to ``SPAN_MAX``) and hands back its state.
    The walk is the step-by-step engine's, and the accelerated engine from a crossing
    state depends on that state only (:func:`run_accelerated`, ``resume``), so this
    changes the cost only: a run handed over too early (``run._first_crossings`` is a
    guess) costs at most about ``CHECK`` exact steps more than the walk alone, per
    doubling.

    The budget (module docstring) counts a stretch on pairs as one unit per ``UNIT``
    crossings, rounded up: each unit is still at least one crossing (so ``work`` stays at
    most the crossings), and costs about what an exact step costs.
    """

    CHECK, PAYS = 32, 16
    PAIR_PAYS, QUADRATIC_PAYS, PAIR_WINDOWS = 32, 0, 24     # 0: never (the docstring)
    SPAN, SPAN_MAX = 256, 1 << 16
    UNIT = 64

    def __init__(self, chain: Chain, start: EntranceStart, guard: int | None,
                 crossings: int, paired: bool = False) -> None:
        self.chain, self.start, self.guard, self.paired = chain, start, guard, paired
        self.pays = self.PAYS
        if paired:
            self.pays = self.QUADRATIC_PAYS if isinstance(start.slope, Quadratic) else \
                self.PAIR_PAYS
        self.recent: deque[tuple[int, int]] = deque(maxlen=self.PAIR_WINDOWS if paired else 1)
        self.span = self.SPAN
        self.mark = (0, crossings)

    @classmethod
    def units(cls, crossings: int) -> int:
        """The budget's units for ``crossings`` walked on pairs."""
        return -(-crossings // cls.UNIT)

    def due(self, walk: _Walk, counts: dict[str, int]) -> bool:
        """Whether the last ``CHECK`` exact steps paid too little (a new check begins)."""
        steps, crossings = self.mark
        if counts["steps"] - steps < self.CHECK:
            return False
        self.mark = (counts["steps"], walk.crossings)
        recent = self.recent
        recent.append((counts["steps"] - steps, walk.crossings - crossings))
        if len(recent) < (recent.maxlen or 1):
            return False
        if sum(c for _, c in recent) >= self.pays * sum(s for s, _ in recent):
            self.span = self.SPAN
            return False
        return True

    def walk(self, walk: _Walk, st: State, legs: ItineraryBuilder, counts: dict[str, int]
             ) -> Decision | State:
        """The next ``span`` crossings in integers: the decision, or the state."""
        start = self.start
        assert legs.last is not None, "an entrance start has visited its first segment"
        here = Handoff(st, walk.bounces, walk.crossings, [legs.last])
        if self.paired:
            done = walk_pairs(self.chain, start.y0, start.slope, start.heading, budget=None,
                              limit=walk.crossings + self.span, handoff=True, resume=here)
        else:
            done = walk_scaled(self.chain, start.y0, start.slope, start.heading,
                               limit=walk.crossings + self.span, guard=self.guard,
                               handoff=True, resume=here)
        self.span = min(2 * self.span, self.SPAN_MAX)
        back = done if isinstance(done, Handoff) else None
        for leg in (back.itinerary if back is not None else done.itinerary)[1:]:
            legs.visit(leg)
        if self.paired:
            walked = (back or done).crossings - walk.crossings
            counts["paired"] = counts.get("paired", 0) + walked
            counts["work"] += self.units(walked)
        if back is None:
            return Decision(done.outcome, done.bounces, done.at, done.crossings, _flat(legs))
        walk.bounces, walk.crossings = back.bounces, back.crossings
        self.mark = (self.mark[0], walk.crossings)
        return back.state


class _History:
    """The events since the start (or the last trim): per event its end state, record,
    legs, bounces, crossings, visited segments and event coordinates."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        self.states: list[State] = []
        self.discs: list[tuple[Any, ...]] = []      # the states split once (_split)
        self.xs: list[Any] = []
        self.records: list[Any] = []
        self.ops: list[list[Any]] = []
        self.bounces: list[int] = []
        self.crossings: list[int] = []
        self.extents: list[tuple[int, int]] = []
        self.vals: list[list[Any]] = []
        self.seen: dict[tuple[object, ...], list[int]] = {}
        self._last: tuple[int, tuple[object, ...]] = (-1, ())   # (events, the last's key)

    def add(self, st: State, record: Any, ops: list[Any], bounces: int, crossings: int,
            extent: tuple[int, int], vals: list[Any]) -> None:
        self.states.append(st)
        disc, x = _split(st)
        self.discs.append(disc)
        self.xs.append(x)
        self.records.append(record)
        self.ops.append(ops)
        self.bounces.append(bounces)
        self.crossings.append(crossings)
        self.extents.append(extent)
        self.vals.append(vals)

    def _key(self) -> tuple[object, ...]:
        # a period ends with the event it starts after: the same discrete part (up to the
        # segment's parity) and the same record, so earlier events are looked up by both
        # (a rare record, such as a jump's, finds periods of many events)
        n = len(self.states)
        if self._last[0] != n:
            disc = self.discs[-1]
            self._last = (n, (disc[0] % 2, *disc[1:], self.records[-1]))
        return self._last[1]

    def candidates(self) -> list[int]:
        return self.seen.get(self._key(), [])

    def remember(self) -> None:
        """Register the last event as a candidate start of later periods; trim."""
        n = len(self.states) - 1
        earlier = self.seen.setdefault(self._key(), [])
        earlier.append(n)
        if len(earlier) > _CANDIDATES:
            del earlier[0]
        if n >= 4 * _WINDOW:
            keep = 2 * _WINDOW + 2
            for name in ("states", "discs", "xs", "records", "ops", "bounces", "crossings",
                         "extents", "vals"):
                setattr(self, name, getattr(self, name)[-keep:])
            drop = n + 1 - len(self.states)
            self.seen = {d: [j - drop for j in js if j - drop >= 0]
                         for d, js in self.seen.items()}


def _find_jump(walk: _Walk, hist: _History, free: bool,
               first_key: tuple[Any, ...] | None, breaks: dict[int, tuple[int, ...]],
               stats: dict[str, int] | None, known: _Known | None = None
               ) -> tuple[_Pattern, int, Any] | None:
    """A pattern ending at the last event and how many repetitions of it to jump."""
    n = len(hist.states) - 1
    discs, xs = hist.discs, hist.xs
    x = xs[-1]
    here = discs[n][1:]
    for m in reversed(hist.candidates()):
        p = n - m
        if p > _WINDOW:
            break
        if not free and xs[m] == x and discs[m][1:] == here and discs[m][0] != discs[n][0]:
            moved = _moved_at(walk.chain, hist, m, n, breaks)
            if moved is not None:
                if stats is not None:
                    stats["moved"] = stats.get("moved", 0) + 1
                return moved
        if 2 * p > n + 1:
            continue
        # _pattern_at's first tests, inline (most candidates fail them): the state a
        # period earlier has the same discrete part and the free coordinate the same step
        a = m - p
        if discs[a][1:] != here or x - xs[m] != xs[m] - xs[a]:
            continue
        found = _pattern_at(walk.chain, hist, n, p, not free, breaks)
        if found is None:
            continue
        pattern, before, guess, room = found
        if pattern is None:
            return None                 # no room for one repetition
        cap = room
        if free:
            cap = _cap_first(pattern, hist.states, n, p, first_key, cap)
        reps = _repetitions(walk, pattern, guess, x, cap, stats, breaks)
        if reps <= 0:
            return None
        if known is not None and not pattern.shift:
            known.register(pattern, before, hist.records[a])
            # repetitions -2 .. reps - 1 start in I (the history's two and the jump's)
            known.prove(pattern, x - 2 * pattern.delta, x + (reps - 1) * pattern.delta)
        return pattern, reps, x
    return None


class _Known:
    """The patterns jumped over so far (without a segment shift), to jump over them again.

    A pattern is filed under the discrete part it starts at (without the segment), the
    segment's parity (which of ``r``, ``1/r`` is the relative slope), the record of the
    event before its first observed repetition (what led into it) and the shape of the
    segments its events visit (their lengths and turns, :func:`_shape`).  When the run
    comes to that discrete part after the same record, where the segments the pattern
    would visit have that shape (the same segments, or ones further along a periodic
    chain, the first one included: its entrance is no part of a pattern that goes on),
    the pattern is tried at once instead of being observed twice more
    (:func:`_known_jump`).  The key only suggests: the replays decide, so a loose key
    costs failed tries, never a wrong jump.  Each entry keeps the step per repetition
    of every event coordinate, so that the guess of :func:`_guess` is made
    from the new start without a replay.
    """

    _PER_KEY = 4        # patterns kept per key (the most recent ones)
    _PROVEN_MAX = 4096  # proved intervals kept (a bound on memory; any may be dropped)

    def __init__(self, chain: Chain) -> None:
        self.chain = chain
        self.by: dict[tuple[Any, ...], list[tuple[_Pattern, list[Any], tuple[int, int], Any]]] = {}
        self._ids: dict[object, int] = {}
        self._windows: dict[tuple[tuple[int, int], int], Any] = {}
        # (pattern key, discrete part with the segment) -> an interval of starts in I
        self.proven: dict[tuple[Any, Any], tuple[Any, Any]] = {}

    def window(self, extent: tuple[int, int], i: int) -> Any:
        got = self._windows.get((extent, i))
        if got is None:
            got = self._windows[(extent, i)] = tuple(
                self._ids.setdefault(_shape(self.chain, j), len(self._ids))
                for j in range(i + extent[0], i + extent[1] + 1))
        return got

    def register(self, pattern: _Pattern, before: list[Any], lead: Any) -> None:
        i = pattern.disc[0]
        extent = pattern.extent
        entries = self.by.setdefault((pattern.disc[1:], i % 2, lead), [])
        wid = self.window(extent, i)
        if any(e[0] == pattern and e[3] == wid for e in entries):
            return
        steps = [v - vb for (v, _), (vb, _) in zip(pattern.vals, before)]
        entries.insert(0, (pattern, steps, extent, wid))
        del entries[self._PER_KEY:]

    def prove(self, pattern: _Pattern, a: Any, b: Any) -> None:
        """Starts ``a`` and ``b`` of the pattern at its discrete part, and so (convexity)
        every start between, are known to lie in its set ``I`` (module docstring, "The
        jump"): kept, joined with an interval they overlap, for :meth:`proved`."""
        lo, hi = (a, b) if a <= b else (b, a)
        key = (pattern.key, pattern.disc)
        old = self.proven.get(key)
        if old is not None and not (hi < old[0] or old[1] < lo):
            lo, hi = min(lo, old[0]), max(hi, old[1])
        elif old is None and len(self.proven) >= self._PROVEN_MAX:
            self.proven.clear()
        self.proven[key] = (lo, hi)

    def proved(self, pattern: _Pattern, x: Any) -> bool:
        """Whether the start ``x`` of the pattern at its discrete part lies in an interval
        known to lie in its set ``I``: then ``x`` is in ``I`` without a replay."""
        span = self.proven.get((pattern.key, pattern.disc))
        return span is not None and span[0] <= x <= span[1]

    def find(self, disc: tuple[Any, ...], lead: Any) -> tuple[_Pattern, list[Any]] | None:
        i = disc[0]
        for pattern, steps, extent, wid in self.by.get((disc[1:], i % 2, lead), ()):
            if self.window(extent, i) == wid:
                return pattern, steps
        return None


def _known_jump(walk: _Walk, hist: _History, known: _Known, stats: dict[str, int] | None,
                cache: dict[int, tuple[int, ...]]) -> tuple[_Pattern, int, Any] | None:
    """A jump over a pattern jumped over before, from the last event's end state.

    The argument.  The pattern ``Q`` (record ``R``, ``P`` events, relative to the start
    segment) was found from the history elsewhere (:class:`_Known`), which only suggests
    it here; what makes the jump exact is checked here.  At this discrete part the set
    ``I`` of starts whose ``P`` events have the record ``R`` is convex and the map ``F``
    of those events is affine on it (module docstring, "The crossing map").  The replay
    of repetition 0 gives ``x`` in ``I`` with ``F(x) = x + delta`` (or, where the history
    ends with one repetition already, its start ``x - delta``: :func:`_seen_once`), the probe of the
    guessed last repetition ``T`` gives ``x + T * delta`` in ``I`` with ``F`` moving it by
    ``delta`` too (:meth:`_Pattern.matches` checks the end states of a placed pattern).
    Where ``x`` lies in an interval of starts proved in ``I`` at this discrete part by
    earlier jumps (:meth:`_Known.proved`), that replay is not needed: ``x`` is in ``I``;
    where ``x + T * delta`` does too, neither is the probe (the jump is then ``T + 1``
    repetitions, all in ``I``: perhaps fewer than fit, never more).
    So ``[x, x + T * delta]`` lies in ``I``, ``F`` is the translation by ``delta`` there
    (an affine map, two points), and every repetition ``0..T`` has the record ``R`` and
    starts ``delta`` after the one before: the same jump as from the history, with two
    replays instead of two observed repetitions.  A binary search after a failed guess
    checks the same two things at its probes.  The legs are the pattern's, moved by the
    difference of the start segments.
    """
    n = len(hist.states) - 1
    d, x = hist.discs[n], hist.xs[n]
    hit = known.find(d, hist.records[n])
    if hit is None:
        return None
    pattern, steps = hit
    # the event coordinates of the repetition before x, where the pattern's are those of the
    # repetition that ended at its x (each moves by its step per delta of x: a guess only)
    off = (x - pattern.x) / pattern.delta
    vals = [(v + off * step, length) for (v, length), step in zip(pattern.vals, steps)]
    guess = _guess(vals, steps)
    if guess is not None and guess < _KNOWN_MIN:
        return None         # two replays for a few repetitions: stepping costs no more
    here = pattern.placed(d[0])
    here.vals = vals
    reps = 0
    if known.proved(here, x):
        if stats is not None:
            stats["proved"] = stats.get("proved", 0) + 1
        if guess is not None and known.proved(here, x + (guess - 1) * here.delta):
            reps = guess        # the last repetition guessed is proved in I too: no probe
    elif not _seen_once(hist, here) and not here.matches(walk, x, 0, stats, cache):
        return None
    if not reps:
        reps = _repetitions(walk, here, guess, x, None, stats, cache)
    if reps <= 0:
        return None
    known.prove(here, x, x + (reps - 1) * here.delta)
    if stats is not None:
        stats["known"] = stats.get("known", 0) + 1
    return here, reps, x


def _seen_once(hist: _History, pattern: _Pattern) -> bool:
    """Whether the last events of the history are one repetition of the (placed) pattern:
    its records, from its discrete part, ending ``delta`` further on.  That start is a
    point of ``I`` that ``F`` moves by ``delta``, as the replay of repetition 0 would
    show (:func:`_known_jump`)."""
    n = len(hist.states) - 1
    p = len(pattern.records)
    a = n - p
    return a >= 0 and hist.discs[a] == pattern.disc and \
        hist.xs[n] - hist.xs[a] == pattern.delta and hist.records[a + 1:] == pattern.records


def _pattern_at(chain: Chain, hist: _History, n: int, p: int, shifts: bool,
                cache: dict[int, tuple[int, ...]]
                ) -> tuple[_Pattern | None, list[Any], int | None, int | None] | None:
    """The pattern of the last ``p`` events, if the ``p`` events before were the same.

    The segments may move by a constant (even) ``shift`` per repetition where the chain
    repeats itself (``shifts``).  Returns the pattern (None where :func:`_guess` finds
    no room for one more repetition), the event coordinates of the repetition before the
    last one, the guess, and (for a shift) how many more repetitions the chain's
    periodicity allows.
    """
    a, b = n - 2 * p, n - p
    if a < 0:
        return None
    records, discs, xs = hist.records, hist.discs, hist.xs
    if records[n] != records[b]:
        return None                  # a cheap necessary condition first
    d0, d1, d2 = discs[a], discs[b], discs[n]
    if not (d0[1:] == d1[1:] == d2[1:]):
        return None
    x0, x1, x2 = xs[a], xs[b], xs[n]
    shift = d2[0] - d1[0]
    if shift != d1[0] - d0[0] or (shift and not shifts):
        return None
    delta = x2 - x1
    if delta != x1 - x0 or (delta == 0 and not shift):
        return None                  # delta 0 with a shift: the same motion, moved along
    if records[a + 1:b + 1] != records[b + 1:n + 1]:
        return None
    ib = d1[0]
    lo = min(ib, *(e[0] for e in hist.extents[b + 1:n + 1]))
    hi = max(ib, *(e[1] for e in hist.extents[b + 1:n + 1]))
    room = None
    if shift:
        room = _periodic_room(chain, shift, lo, hi, cache)
        if room < 1:
            return None
    vals: list[Any] = []
    before: list[Any] = []
    for j in range(b + 1, n + 1):
        vals.extend(hist.vals[j])
        before.extend(hist.vals[j - p])
    guess = _guess(vals, (v - vb for (v, _), (vb, _) in zip(vals, before)))
    if guess is not None and guess <= 0:
        return None, before, guess, room    # no repetition fits: no pattern to build
    ops = [op for j in range(b + 1, n + 1) for op in hist.ops[j]]
    pattern = _Pattern(records[b + 1:n + 1], ops, sum(hist.bounces[b + 1:n + 1]),
                       sum(hist.crossings[b + 1:n + 1]), d2, delta, shift, vals,
                       (lo - ib, hi - ib), x2)
    return pattern, before, guess, room


def _moved_at(chain: Chain, hist: _History, m: int, n: int,
              cache: dict[int, tuple[int, ...]]) -> tuple[_Pattern, int, Any] | None:
    """The events ``m+1..n`` as a pattern moved along the chain with the state itself,
    and how many repetitions of it the chain's periodicity allows.

    The argument: the history's events ``m+1..n`` took the engine from a crossing state
    to the same state ``shift`` segments further on (the same discrete part up to the
    segment, the same free coordinate: ``delta = 0``).  The engine from a crossing state
    reads that state and the geometry of the segments it visits (module docstring,
    :func:`_periodic_room`).  Where the segments the repetitions visit are alike, shifted
    (``R`` repetitions by :func:`_periodic_room`), repetition ``t`` starts in the state
    of repetition ``t - 1`` moved by ``shift`` over alike segments, so it makes the same
    steps (and the same inner jumps: they stand for the engine's own steps) and ends in
    its end state moved by ``shift``: by induction every repetition ``0..R-1`` has the
    events' records.  One observed repetition suffices and no probe is needed: a
    translation by ``delta != 0`` needs two points for the convexity argument, a
    move with ``delta = 0`` needs none (the motion is the same motion).
    """
    discs, xs = hist.discs, hist.xs
    ib = discs[m][0]
    shift = discs[n][0] - ib
    if _moved_room(chain, shift, min(ib, ib + shift), max(ib, ib + shift), cache) < 1:
        return None             # the chain does not repeat there (a cheap test first)
    extents = hist.extents[m + 1:n + 1]
    lo = min(ib, *(e[0] for e in extents))
    hi = max(ib, *(e[1] for e in extents))
    room = _moved_room(chain, shift, lo, hi, cache)
    if room < 1:
        return None
    ops = [op for j in range(m + 1, n + 1) for op in hist.ops[j]]
    pattern = _Pattern(hist.records[m + 1:n + 1], ops, sum(hist.bounces[m + 1:n + 1]),
                       sum(hist.crossings[m + 1:n + 1]), discs[n], xs[n] - xs[m], shift, [],
                       (lo - ib, hi - ib), xs[n])
    return pattern, room, xs[n]


def _moved_room(chain: Chain, shift: int, lo: int, hi: int,
                cache: dict[int, tuple[int, ...]]) -> int:
    """How many repetitions after an observed one on segments ``lo..hi`` visit segments
    alike to those (each moved by ``shift`` from the one before).  Unlike a translation's
    (:func:`_periodic_room`), the repetition before the observed one plays no part:
    repetition ``t`` (``1..R``) must be alike to ``t - 1``, which is
    :func:`_periodic_room` from the segments of repetition 1, plus that one."""
    return _periodic_room(chain, shift, lo + shift, hi + shift, cache) + 1


def _repetitions(walk: _Walk, pattern: _Pattern, guess: int | None, x: Any, cap: int | None,
                 stats: dict[str, int] | None, cache: dict[int, tuple[int, ...]]) -> int:
    """How many repetitions of the pattern from ``x`` to jump (at most ``cap``).

    Repetitions ``t = -2, -1`` (the history) have the pattern's records; by convexity
    of the set of starts with one record, so has every ``t`` in ``-1..T`` once ``T``
    has.  ``T`` is ``guess``, the floor division of :func:`_guess`, checked by one
    probe; when the check fails, a binary search between ``-1`` and the guess finds
    the last good ``t``.  The answer is ``T + 1`` (the repetitions ``0..T``).
    """
    if cap is not None and cap <= 0:
        return 0
    top = (guess - 1) if guess is not None else 2 ** 62
    if cap is not None:
        top = min(top, cap - 1)
    if top < 0:
        return 0
    if pattern.matches(walk, x, top, stats, cache):
        return top + 1
    good, bad = -1, top
    # gallop up from -1 first: the guess is usually right or a little too far
    t = 0
    while t < bad and pattern.matches(walk, x, t, stats, cache):
        good, t = t, 2 * t + 1
    bad = min(bad, t)
    while bad - good > 1:
        mid = (good + bad) // 2
        if pattern.matches(walk, x, mid, stats, cache):
            good = mid
        else:
            bad = mid
    return good + 1


def _geometry(chain: Chain, j: int) -> object:
    """What the engine reads of segment ``j`` (out of range: a value equal to no other)."""
    k = chain.k
    if not 0 <= j < k:
        return ("outside", j)
    turn = chain.turns[j] if j < k - 1 else ("exit", chain.exit)
    return (chain.lengths[j], turn, j == 0, chain.local_vertices[j])


def _shape(chain: Chain, j: int) -> object:
    """Segment ``j``'s length and turn: what makes a known pattern worth a try there (a
    key only; :func:`_known_jump`'s replays decide)."""
    k = chain.k
    if not 0 <= j < k:
        return ("outside", j)
    return (chain.lengths[j], chain.turns[j] if j < k - 1 else ("exit", chain.exit))


def _window_ids(chain: Chain, span: int) -> Any:
    """Segment ``i`` -> a value equal for equal geometry windows ``i - span - 1 ..
    i + span + 1`` (:func:`_geometry`: a segment outside the chain is unlike any other)."""
    ids: dict[object, int] = {}

    def window(i: int) -> tuple[int, ...]:
        return tuple(ids.setdefault(_geometry(chain, j), len(ids))
                     for j in range(i - span - 1, i + span + 2))
    return window


def _breaks(chain: Chain, shift: int) -> tuple[int, ...]:
    """The ``j`` in ``-3 .. k + 2`` where segment ``j`` differs from segment ``j - shift``."""
    return tuple(j for j in range(-3, chain.k + 3)
                 if _geometry(chain, j) != _geometry(chain, j - shift))


def _periodic_room(chain: Chain, shift: int, lo: int, hi: int,
                   cache: dict[int, tuple[int, ...]]) -> int:
    """How many repetitions ``R`` keep the segments ``lo..hi`` (moved by ``shift`` each) alike.

    The repetitions before (``lo..hi`` and ``lo - shift..hi - shift``) must be alike too:
    no break may lie in ``[lo, hi + R * shift]`` (or ``[lo + R * shift, hi]`` backward).
    ``lo..hi`` needs no margin: a step reads the geometry of the segments it starts and
    ends in only (a corridor and its junction square, ``_back``'s landing segment,
    ``_forward`` the segment it leaves), and :func:`_geometry` holds what makes the
    first and the last segment special.
    """
    breaks = cache.get(shift)
    if breaks is None:
        # O(k) once per chain and shift: kept with the chain's other engine tables
        tables: Any = chain.field_tables.setdefault(_BREAKS_KEY, {})
        breaks = tables.get(shift)
        if breaks is None:
            breaks = tables[shift] = _breaks(chain, shift)
        cache[shift] = breaks
    if shift > 0:
        at = bisect.bisect_left(breaks, lo)
        first = breaks[at] if at < len(breaks) else chain.k + 3
        return (first - 1 - hi) // shift
    at = bisect.bisect_right(breaks, hi)
    last = breaks[at - 1] if at else -4
    return (lo - last - 1) // (-shift)


def _cap_first(pattern: _Pattern, states: list[State], n: int, p: int,
               first_key: tuple[Any, ...] | None, cap: int | None) -> int | None:
    """Stop a free start's jump before the crossing state that meets the first one."""
    if first_key is None:
        return cap
    fi, fu, fw, fsigma, ftau = first_key
    for part in (CORRIDOR, END):
        d, first_x = _split((fi, part, fu, fw, fsigma, ftau))
        for r in range(1, p + 1):
            # offset r of repetition t (t = 0 is the jump's first) is xr + (t + 1) * step
            dr, xr = _split(states[n - p + r])
            dq, xq = _split(states[n - 2 * p + r])
            if dr != d or dq != d:
                continue
            step = xr - xq
            if step == 0:
                continue
            t1 = _as_int((first_x - xr) / step)
            if t1 is None or t1 < 1:
                continue
            # jump t1 - 1 repetitions at most, so that stepping meets the first state
            cap = t1 - 1 if cap is None else min(cap, t1 - 1)
    return cap


def _as_int(t: Any) -> int | None:
    if isinstance(t, Algebraic):
        if any(t.coeffs[1:]):
            return None
        t = t.coeffs[0]
    q = mpq(t)
    return int(q.numerator) if q.denominator == 1 else None


def _spent(counts: dict[str, int], limit: int) -> bool:
    """Whether the budget of ``limit`` exact steps ran out (module docstring, "The budget").

    ``counts["work"]`` counts live steps, jumps and learnt-map steps, each at least one crossing;
    the probes that size the jumps (in ``counts["steps"]``, with the live and learnt-map
    steps) have an allowance of ``4 * limit + 10_000`` exact steps, so that the time
    stays bounded by the budget whatever the probes cost.
    """
    return counts["work"] >= limit or counts["steps"] >= _probe_allowance(limit)


def _probe_allowance(limit: int) -> int:
    return _PROBE_ALLOWANCE * limit + _PROBE_FLOOR


def _undecided(walk: _Walk, legs: ItineraryBuilder, counts: dict[str, int], limit: int
               ) -> Decision:
    """``undecided``, naming the budget that ran out: the steps, or (the safety net, never
    seen in the tests and benchmarks) the probes' allowance."""
    spent = {"steps": limit} if counts["work"] >= limit else \
        {"probe_steps": _probe_allowance(limit)}
    return Decision(Outcome.UNDECIDED, walk.bounces, None, walk.crossings, _flat(legs),
                    budget=spent, trace=_trace(walk))


def _flat(legs: ItineraryBuilder) -> tuple[tuple[int, str], ...] | Itinerary:
    it = legs.build()
    return tuple(it) if len(it) <= FLAT_ITINERARY_MAX else it


def _decision(walk: _Walk, legs: ItineraryBuilder, outcome: Outcome,
              at: tuple[Number, Number]) -> Decision:
    return Decision(outcome, walk.bounces, at, walk.crossings, _flat(legs),  # type: ignore[arg-type]
                    trace=_trace(walk))


def _trapped(walk: _Walk, legs: ItineraryBuilder, period: int) -> Decision:
    assert walk.first_bounce is not None, "a periodic orbit bounces"
    at = _global(walk, *walk.first_bounce)
    return Decision(Outcome.TRAPPED, period, at, walk.crossings, _flat(legs),  # type: ignore[arg-type]
                    period=period, trace=_trace(walk))
