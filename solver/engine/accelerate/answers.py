"""The accelerated run's decision, from its walk and its legs.

The legs stay in run form (:class:`~solver.engine.itinerary.Itinerary`) past
``FLAT_ITINERARY_MAX`` of them; the fields are the step-by-step engine's.
"""

from __future__ import annotations

from solver.engine.itinerary import FLAT_ITINERARY_MAX, Itinerary, ItineraryBuilder
from solver.engine.run import Decision, Outcome, _global, _trace, _Walk
from solver.numbers.exact import Number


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
