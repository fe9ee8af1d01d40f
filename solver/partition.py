"""The exact partition of entry heights ``y0 in (0, 1)`` by outcome.

Method (no sampling of outcomes): an open gap of unknown heights is handed to the
engine as one symbolic height (:mod:`solver.symbolic`).  The run returns the outcome
together with the largest open interval around the representative on which the
engine takes the same branches, so the whole interval has that outcome, bounce
count and itinerary.  Its end points are where a corner or a fold boundary cuts it;
each is decided on its own by the concrete engine, and the gaps left on either side
are treated the same way.  Adjacent pieces with the same outcome, and a point
between them with that outcome too, merge into one maximal interval.

The run.  By default it is the accelerated engine's at the representative, replayed
on the symbolic height (:func:`~solver.symbolic_replay.run_replayed`): its cost follows
the accelerated run's events, not the crossings (chain A at ``1/10**6``: 44 s before, a
tenth of a second now).  ``accelerate=False`` (or ``PIPECHAIN_ENGINE=reference``) takes
the reference, :func:`~solver.symbolic.run_symbolic`, the engine's step-by-step walk on
it, inlined.  Both give the same interval and decision, so the same partition, except
at an irrational slope where a run reaches the budget: the accelerated run's budget is
the decision engine's, exact work (each unit at least one crossing), the reference's is
crossings, so the accelerated partition decides where the reference decides, the same
way, and may decide where the reference stops ``undecided``
(:mod:`solver.symbolic_replay`, "The budget"; chain A at ``sqrt(2)/10**6``: 2 undecided
pieces before, 11 decided pieces now).  A long itinerary stays in the accelerated
engine's run form (:class:`Interval`).

The induction.  At an irrational slope the accelerated partition first reads all heights
off the first return of the crossing map
(:func:`~solver.engine.induction.partition.induced_partition`): its induced labels in the
entrance are the pieces, their ends the points, joined by the same merge, so the
intervals, points and measure are the ones the cover gives; ``pieces`` (the work) and the
fine cover's pieces differ (each an open interval with one run, so a certificate is built
from it the same way).  The budget bounds its batches (its exact steps) on each window,
as it bounds the cover's runs: a window that needs more declines.  Its pieces are then
exact, and its points are decided with ``budget``.  Where it declines
(too many batches, a window cap, an itinerary too large to write: the golden staircase
of k = 100 at ``(sqrt(5)-1)/200``), the cover does the work.  Chain A at ``sqrt(2)/10**3``:
0.32 s by the cover, 0.06 s by the induction (``bench/induction_partition.py``).  At a
rational slope the cover stays: its replays are cheap there (the staircase k = 100 of
lengths 2 at ``1/10**4``: 8 ms, against 63 ms induced).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

from solver.engine import DEFAULT_BUDGET, Decision, EntranceStart, Outcome, run
from solver.engine.blocks import itinerary_members
from solver.engine.itinerary import Itinerary, same_legs
from solver.engine.run import accelerated
from solver.errors import LimitReached
from solver.geometry import Chain
from solver.numbers.exact import Number, as_number, to_text
from solver.symbolic import Affine, Degenerate, Validity, run_symbolic
from solver.symbolic_replay import run_replayed

__all__ = ["MAX_PIECES", "Interval", "Partition", "Point", "cover", "partition"]

MAX_PIECES = 200_000
SAME_STEPS = 20_000
"""Moves of :func:`~solver.engine.itinerary.same_legs` a merge spends on telling two
itineraries apart (about 8 us each)."""


@dataclass(frozen=True)
class Interval:
    """An open interval of heights with one outcome; bounces range over ``[low, high]``."""

    lo: Number
    hi: Number
    outcome: Outcome
    bounces: tuple[int, int]
    itineraries: tuple[Sequence[tuple[int, str]], ...]  # a tuple, or a long Itinerary


@dataclass(frozen=True)
class Point:
    """A single height between intervals: a corner hit or a change of outcome."""

    y0: Number
    decision: Decision


@dataclass(frozen=True)
class Partition:
    intervals: tuple[Interval, ...]
    points: tuple[Point, ...]
    measure: dict[str, Number]
    pieces: int          # pieces before merging, a measure of the work done
    budget: dict[str, int] | None = None
    # the unmerged cover, for certificates: sorted (lo, hi, decision) pieces and every
    # point between them (solver.certificate)
    fine: tuple[tuple[tuple[Number, Number, Decision], ...], dict[Any, Decision]] = field(
        default=((), {}), compare=False, repr=False)


@dataclass
class _Piece:
    lo: Number
    hi: Number
    decision: Decision


def partition(chain: Chain, slope: Number, heading: str = "up", *,
              budget: int = DEFAULT_BUDGET, accelerate: bool | None = None,
              induction: bool = True) -> Partition:
    """Split ``(0, 1)`` into maximal open intervals of constant outcome and the points between.

    Exact for rational slopes.  For an irrational slope each piece's run stops after
    ``budget`` units of the engine's work, and a piece still running is ``undecided``.
    ``accelerate`` (default: on, unless ``PIPECHAIN_ENGINE=reference``) runs each piece
    on the accelerated engine replayed symbolically; ``False`` is the reference walk,
    whose budget counts crossings (the module docstring).  The two give the same
    partition at rational slopes, and at irrational ones wherever no piece reaches the
    budget; otherwise the accelerated one decides every height the reference decides,
    the same way, and may decide heights the reference leaves undecided, each decided
    piece still exact.  At an irrational slope the accelerated partition is first asked of
    the induction (:func:`~solver.engine.induction.partition.induced_partition`: one
    induced map for all heights, the same intervals, points and measure), and made piece
    by piece only where it declines, or with ``induction=False`` (the module docstring, "The
    induction").
    """
    field = getattr(slope, "field", None)
    zero, one = as_number(0, field), as_number(1, field)
    if induction and field is not None and accelerated(accelerate):
        from solver.engine.induction.partition import induced_partition

        induced = induced_partition(chain, slope, heading, budget=budget, limit=budget)
        if induced is not None:
            return induced
    walk = run_replayed if accelerated(accelerate) else run_symbolic

    def symbolic(validity: Validity) -> Decision:
        d = walk(chain, validity, slope, heading, budget=budget)
        return _concrete(d, validity.sample)

    def concrete(y0: Number) -> Decision:
        return run(chain, EntranceStart(y0, slope, heading), budget=budget)

    pieces, points = cover(zero, one, symbolic, concrete)
    return _merge([_Piece(*p) for p in pieces], points, zero,
                  budget if field is not None else None)


D = TypeVar("D")


def cover(lo: Number, hi: Number, symbolic: Callable[[Validity], D],
          concrete: Callable[[Number], D]
          ) -> tuple[list[tuple[Number, Number, D]], dict[Any, D]]:
    """Cover ``(lo, hi)`` by pieces ``(lo, hi, decision)`` and the points between them.

    ``symbolic(validity)`` runs an engine on the symbolic height of ``validity`` (its
    decision taken at the representative), narrowing the validity's interval to where
    every branch agrees, or raises :class:`Degenerate`; ``concrete(t)`` decides one
    height.  The module docstring gives the method; the chain's partition and the
    network's (:mod:`solver.networks.partition`) share it.
    """
    pieces: list[tuple[Number, Number, D]] = []
    points: dict[Any, D] = {}
    gaps = [(lo, hi)]
    while gaps:
        lo, hi = gaps.pop()
        if len(pieces) + len(points) > MAX_PIECES:
            raise LimitReached(f"partition needs more than {MAX_PIECES} pieces",
                               limit={"pieces": MAX_PIECES})
        sample = (lo + hi) / 2
        validity = Validity(sample, lo, hi)
        try:
            d = symbolic(validity)
        except Degenerate:
            points[sample] = concrete(sample)
            gaps += [(lo, sample), (sample, hi)]
            continue
        pieces.append((validity.lo, validity.hi, d))
        for end, gap in ((validity.lo, (lo, validity.lo)), (validity.hi, (validity.hi, hi))):
            if gap[0] < gap[1]:
                points[end] = concrete(end)
                gaps.append(gap)
    return pieces, points


def _concrete(d: Decision, t: Number) -> Decision:
    """The decision of a symbolic run, with its point evaluated at height ``t``."""
    at = None if d.at is None else tuple(c.at(t) if isinstance(c, Affine) else c for c in d.at)
    return Decision(d.outcome, d.bounces, at, d.crossings, d.itinerary,  # type: ignore[arg-type]
                    d.period, d.budget)


def _legs(itinerary: Sequence[tuple[int, str]]) -> Sequence[tuple[int, str]]:
    """A decision's itinerary as an interval keeps it: a tuple, or the run form (never
    expanded: it may stand for millions of legs)."""
    return itinerary if isinstance(itinerary, Itinerary) else tuple(itinerary)


def _joined(kept: tuple[Sequence[tuple[int, str]], ...], *more: Sequence[tuple[int, str]],
            steps: int | None) -> tuple[Sequence[tuple[int, str]], ...]:
    """``kept`` and each of ``more`` whose legs are not among ``kept`` (or, with
    ``steps``, not found among them in that many moves of :func:`same_legs`: long
    itineraries built apart may then be kept twice)."""
    return kept + tuple(_legs(legs) for legs in more
                        if not any(same_legs(legs, k, steps=steps) for k in kept))


def _merge(pieces: list[_Piece], points: dict[Any, Decision], zero: Number,
           budget: int | None) -> Partition:
    """The pieces joined into maximal intervals.  At an irrational slope (``budget``
    given) a comparison of itineraries stops after ``SAME_STEPS`` moves; at a rational one
    it is exact, so the partition is the reference's, itineraries included."""
    steps = SAME_STEPS if budget is not None else None
    pieces.sort(key=lambda p: p.lo)
    intervals: list[Interval] = []
    kept: list[Point] = []
    for piece in pieces:
        d = piece.decision
        cur = Interval(piece.lo, piece.hi, d.outcome, (d.bounces, d.bounces),
                       (_legs(d.itinerary),))
        if intervals:
            last = intervals[-1]
            between = Point(last.hi, points[last.hi])
            if last.outcome is cur.outcome is between.decision.outcome:
                b = between.decision.bounces
                intervals[-1] = Interval(
                    last.lo, cur.hi, cur.outcome,
                    (min(last.bounces[0], b, d.bounces), max(last.bounces[1], b, d.bounces)),
                    _joined(last.itineraries, between.decision.itinerary, d.itinerary,
                            steps=steps))
                continue
            kept.append(between)
        intervals.append(cur)
    measure: dict[str, Number] = {}
    for iv in intervals:
        measure[iv.outcome.value] = measure.get(iv.outcome.value, zero) + (iv.hi - iv.lo)
    fine = (tuple((p.lo, p.hi, p.decision) for p in pieces), points)
    return Partition(tuple(intervals), tuple(kept), measure, len(pieces),
                     {"crossings": budget} if budget is not None else None, fine)


def partition_json(p: Partition, *, certificate: dict[str, Any] | None = None
                   ) -> dict[str, Any]:
    """``{"intervals": [...], "points": [...], "measure": {...}}`` with exact strings.

    With ``certificate`` (from :func:`solver.certificate.certificate`) it is the answer's
    ``certificate`` member.
    """
    from solver.answer import decision_json

    return {
        "intervals": [{"from": to_text(iv.lo), "to": to_text(iv.hi), "outcome": iv.outcome.value,
                       "from_float": float(iv.lo), "to_float": float(iv.hi),
                       "bounces": list(iv.bounces),
                       **itinerary_members(iv.itineraries[0]),
                       "itineraries": len(iv.itineraries)}
                      for iv in p.intervals],
        "points": [{"y0": to_text(pt.y0), "y0_float": float(pt.y0),
                    **decision_json(pt.decision)} for pt in p.points],
        "measure": {k: to_text(v) for k, v in sorted(p.measure.items())},
        "measure_float": {k: float(v) for k, v in sorted(p.measure.items())},
        "pieces": p.pieces,
        **({"budget": p.budget} if p.budget else {}),
        **({"certificate": certificate} if certificate is not None else {}),
    }
