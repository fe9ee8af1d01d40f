"""The exact partition of the offsets of one opening by outcome, at a fixed slope.

As for a chain (:mod:`solver.partition`), no outcome is sampled.  An open gap of
unknown offsets is handed to the network engine as one symbolic offset: an
:class:`~solver.symbolic.Affine` form ``t`` over a :class:`~solver.symbolic.Validity`
centred on the gap's midpoint.  Every branch :func:`~solver.networks.engine.run_network`
takes is a comparison of affine forms in ``t`` (moving the offset moves the path parallel
to itself, so each coordinate is affine in ``t``), decided at the representative and
recorded as a strict linear constraint; the corner test places a moving event point
among the corners of its line by bisection, strictly too.  So the run returns the
outcome together with the largest open interval around the representative on which the
engine takes the same branches: one outcome, one opening, one bounce count, one
itinerary on the whole interval.  Its ends (where a corner, a piece end or a fold
boundary cuts it) are decided one by one by the concrete engine, and the gaps left on
either side are treated the same way.  When the representative itself lies on a
boundary (:class:`~solver.symbolic.Degenerate`) it is a point of its own and the gap is
split there.  Adjacent pieces with the same outcome and opening, with a point between
them that has them too, merge into one maximal interval.

Exact for a rational slope (every run terminates, docs/networks.md "The rational
bound").  For an irrational slope each run stops after ``budget`` events, and a piece
still running is ``undecided`` (then the interval is where the first ``budget`` events
agree).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from solver.engine import Outcome
from solver.errors import InvalidStart
from solver.networks.answer import network_decision_json
from solver.networks.engine import DEFAULT_BUDGET, NetworkDecision, OpeningStart, run_network
from solver.networks.model import Network
from solver.numbers.exact import Number, as_number, to_text
from solver.partition import cover
from solver.symbolic import Affine, Validity

__all__ = ["NetworkInterval", "NetworkPartition", "network_partition",
           "network_partition_json"]


@dataclass(frozen=True)
class NetworkInterval:
    """An open interval of offsets with one outcome and opening; bounces over ``[low, high]``."""

    lo: Number
    hi: Number
    outcome: Outcome
    opening: str | None
    bounces: tuple[int, int]
    itineraries: tuple[tuple[int, ...], ...]


@dataclass(frozen=True)
class NetworkPartition:
    """The intervals, the points between them (``(offset, decision)``), the measure of
    each outcome and of each opening reached, and the pieces before merging."""

    opening: str
    size: Number
    intervals: tuple[NetworkInterval, ...]
    points: tuple[tuple[Number, NetworkDecision], ...]
    measure: dict[str, Number]
    by_opening: dict[str, Number]
    pieces: int
    budget: dict[str, int] | None = None
    cover: tuple[tuple[Number, Number, NetworkDecision], ...] = ()
    """The pieces before merging, sorted: each one branch class of the engine (the
    certificate's cover, :mod:`solver.networks.certificate`, with ``points``' decisions
    at its ends)."""
    ends: tuple[tuple[Number, NetworkDecision], ...] = ()
    """Every point between two pieces before merging, sorted."""


def network_partition(net: Network, opening: str, slope: Number, heading: str = "up", *,
                      budget: int = DEFAULT_BUDGET) -> NetworkPartition:
    """Split the offsets ``(0, size)`` of ``opening`` into maximal open intervals of one
    outcome and opening reached, and the points between (module docstring)."""
    try:
        size = net.opening(opening).size
    except KeyError:
        raise InvalidStart(f"no opening named {opening!r}", field="start.opening") from None
    field = getattr(slope, "field", None)
    zero, top = as_number(0, field), as_number(size, field)

    def symbolic(validity: Validity) -> NetworkDecision:
        start = OpeningStart(opening, Affine(0, 1, validity), slope, heading)
        return _at_sample(run_network(net, start, budget=budget), validity.sample)

    def concrete(t: Number) -> NetworkDecision:
        return run_network(net, OpeningStart(opening, t, slope, heading), budget=budget)

    pieces, points = cover(zero, top, symbolic, concrete)
    return _maximal(opening, size, pieces, points, zero,
                    {"events": budget} if field is not None else None)


def _at_sample(d: NetworkDecision, t: Number) -> NetworkDecision:
    """The symbolic run's decision with its point taken at the representative ``t``."""
    at = None if d.at is None else tuple(c.at(t) if isinstance(c, Affine) else c for c in d.at)
    return NetworkDecision(d.outcome, d.bounces, at, d.opening,  # type: ignore[arg-type]
                           d.crossings, d.itinerary, d.period, d.budget, d.signs)


def _maximal(opening: str, size: Number, pieces: list[tuple[Number, Number, NetworkDecision]],
             points: dict[Any, NetworkDecision], zero: Number,
             budget: dict[str, int] | None) -> NetworkPartition:
    """Merge the sorted pieces into maximal intervals (module docstring)."""
    pieces.sort(key=lambda p: p[0])
    intervals: list[NetworkInterval] = []
    kept: list[tuple[Number, NetworkDecision]] = []
    for lo, hi, d in pieces:
        if intervals:
            last = intervals[-1]
            between = points[last.hi]
            same = {(x.outcome, x.opening) for x in (last, d, between)}
            if len(same) == 1:
                b = between.bounces
                new = tuple(i for i in (between.itinerary, d.itinerary)
                            if i not in last.itineraries)
                intervals[-1] = NetworkInterval(
                    last.lo, hi, d.outcome, d.opening,
                    (min(last.bounces[0], b, d.bounces), max(last.bounces[1], b, d.bounces)),
                    last.itineraries + tuple(dict.fromkeys(new)))
                continue
            kept.append((last.hi, between))
        intervals.append(NetworkInterval(lo, hi, d.outcome, d.opening, (d.bounces, d.bounces),
                                         (d.itinerary,)))
    measure: dict[str, Number] = {}
    by_opening: dict[str, Number] = {}
    for iv in intervals:
        measure[iv.outcome.value] = measure.get(iv.outcome.value, zero) + (iv.hi - iv.lo)
        if iv.opening is not None:
            by_opening[iv.opening] = by_opening.get(iv.opening, zero) + (iv.hi - iv.lo)
    return NetworkPartition(opening, size, tuple(intervals), tuple(kept), measure, by_opening,
                            len(pieces), budget, tuple(pieces),
                            tuple(sorted(points.items(), key=lambda kv: kv[0])))


def network_partition_json(p: NetworkPartition) -> dict[str, Any]:
    """``{"opening", "size", "intervals", "points", "measure", "measure_by_opening", ...}``.

    An interval is ``{"from", "to", "outcome", "opening", "bounces": [low, high],
    "itinerary", "itineraries"}`` (exact ends as text, with floats beside them for
    reading only); a point is the network decision at ``offset``.  ``measure`` sums the
    intervals' lengths by outcome, ``measure_by_opening`` by the opening reached.
    """
    def lengths(m: dict[str, Number]) -> dict[str, str]:
        return {k: to_text(v) for k, v in sorted(m.items())}

    return {
        "opening": p.opening,
        "size": to_text(p.size),
        "intervals": [{"from": to_text(iv.lo), "to": to_text(iv.hi),
                       "from_float": float(iv.lo), "to_float": float(iv.hi),
                       "outcome": iv.outcome.value, "opening": iv.opening,
                       "bounces": list(iv.bounces), "itinerary": list(iv.itineraries[0]),
                       "itineraries": len(iv.itineraries)}
                      for iv in p.intervals],
        "points": [{"offset": to_text(t), "offset_float": float(t),
                    **network_decision_json(d)} for t, d in p.points],
        "measure": lengths(p.measure),
        "measure_float": {k: float(v) for k, v in sorted(p.measure.items())},
        "measure_by_opening": lengths(p.by_opening),
        "pieces": p.pieces,
        **({"budget": p.budget} if p.budget else {}),
    }
