"""JSON shapes of answers, shared by the CLI and the service."""

from __future__ import annotations

from typing import Any

from solver.engine import Decision
from solver.engine.itinerary import Itinerary
from solver.numbers.exact import Number, to_text

__all__ = ["decision_json", "point_json"]


def point_json(p: tuple[Number, Number]) -> list[str]:
    return [to_text(p[0]), to_text(p[1])]


def decision_json(d: Decision) -> dict[str, Any]:
    """``{"outcome", "bounces", "at", "at_float", "crossings", "itinerary", ...}``.

    ``itinerary`` is the plain list of legs.  When it is long (more than
    ``solver.engine.accelerate.FLAT_ITINERARY_MAX`` legs, only answers of the
    accelerated engine), ``itinerary`` is null and ``itinerary_runs``
    (``[[[[segment, direction], ...], repetitions], ...]``, concatenated in order)
    with ``itinerary_length`` (the plain list's length) take its place.
    """
    out: dict[str, Any] = {
        "outcome": d.outcome.value,
        "bounces": d.bounces,
        "at": point_json(d.at) if d.at is not None else None,
        "at_float": [float(d.at[0]), float(d.at[1])] if d.at is not None else None,
        "crossings": d.crossings,
        "itinerary": None if isinstance(d.itinerary, Itinerary)
        else [[seg, way] for seg, way in d.itinerary],
    }
    if isinstance(d.itinerary, Itinerary):
        out["itinerary_length"] = len(d.itinerary)
        out["itinerary_runs"] = d.itinerary.runs_json()
    if d.period is not None:
        out["period"] = d.period
    if d.budget is not None:
        out["budget"] = d.budget
    if d.trace is not None:
        out["trace"] = [point_json(p) for p in d.trace]
    return out
