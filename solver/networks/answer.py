"""The JSON answer of a network decision (docs/networks.md, "An answer")."""

from __future__ import annotations

from typing import Any

from solver.networks.engine import NetworkDecision
from solver.numbers.exact import to_text

__all__ = ["network_decision_json"]


def network_decision_json(d: NetworkDecision) -> dict[str, Any]:
    """``{"outcome", "opening", "bounces", "at", "at_float", "crossings", "itinerary"}``.

    ``opening`` names the opening reached (``exit``, ``returned``), else null;
    ``itinerary`` lists the cells visited (1-based, docs/networks.md).  A longer one
    than ``ITINERARY_CAP`` legs is null, with ``itinerary_length`` (``crossings + 1``)
    and ``itinerary_head``, its first legs.  ``period`` and ``budget`` are added as for
    a chain, and ``trace`` (the first bounce points) when asked for.  A start trapped
    without a period (an irrational slope in a component with no opening) has
    ``periodic: false`` and the checked argument under ``proof``.
    """
    out: dict[str, Any] = {
        "outcome": d.outcome.value,
        "opening": d.opening,
        "bounces": d.bounces,
        "at": [to_text(c) for c in d.at] if d.at is not None else None,
        "at_float": [float(c) for c in d.at] if d.at is not None else None,
        "crossings": d.crossings,
        "itinerary": list(d.itinerary),
    }
    if d.crossings + 1 > len(d.itinerary):
        out["itinerary"] = None
        out["itinerary_length"] = d.crossings + 1
        out["itinerary_head"] = list(d.itinerary)
    if d.period is not None:
        out["period"] = d.period
    if d.budget is not None:
        out["budget"] = d.budget
    if d.proof is not None:
        out["periodic"] = False
        out["proof"] = d.proof
    if d.trace is not None:
        out["trace"] = [[to_text(c) for c in p] for p in d.trace]
    return out
