"""The JSON form of an atlas and a guarantee: exact number strings (``"19/4"``)."""

from __future__ import annotations

from typing import Any

from solver.atlas.atlas import Atlas
from solver.atlas.forms import text
from solver.atlas.guarantee import Guarantee, SlopeInterval
from solver.numbers.exact import to_text

__all__ = ["atlas_json", "guarantee_json", "slope_interval_json"]


def _q(x: Any) -> str:
    return to_text(x)


def _pt(p: Any) -> list[str]:
    return [_q(p[0]), _q(p[1])]


def _line(a: Any, c: Any) -> str:
    """``a + b*y0 + c*u = 0`` with ``b = 1`` as ``y0 = alpha + beta*u`` text."""
    return "y0 = " + text({(0, 0): -a, (0, -1): -c}).replace("/s", "*u")


def _curve(alpha: Any, beta: Any) -> str:
    """``alpha + beta/s``, exactly."""
    return text({(0, 0): alpha, (0, -1): beta})


def atlas_json(at: Atlas) -> dict[str, Any]:
    cells = []
    for c in at.cells:
        curves = []
        n = len(c.polygon)
        for i in range(n):
            p, q = c.polygon[i], c.polygon[(i + 1) % n]
            if p[1] == q[1]:
                curves.append({"s": _q(1 / p[1]), "y0_from": _q(p[0]), "y0_to": _q(q[0])})
                continue
            beta = (q[0] - p[0]) / (q[1] - p[1])
            alpha = p[0] - beta * p[1]
            curves.append({"y0": _curve(alpha, beta),
                           "s_from": _q(1 / p[1]), "s_to": _q(1 / q[1])})
        cells.append({"id": c.id, "outcome": c.outcome.value, "bounces": c.bounces,
                      "itinerary": [list(s) for s in c.itinerary], "at": list(c.at),
                      "vertices": [_pt(v) for v in c.polygon],
                      "vertices_float": [[float(v[0]), float(v[1])] for v in c.polygon],
                      "curves": curves, "area": _q(c.area),
                      "sample": {"y0": _q(c.sample[0]), "s": _q(1 / c.sample[1])}})
    edges = []
    for e in at.edges:
        a, b, cc = e.line
        edges.append({"id": e.id,
                      "line": _line(a, cc) if b != 0 else f"u = {_q(-a)}",
                      "from": _pt(e.p), "to": _pt(e.q), "cells": list(e.cells),
                      "pieces": [{"from": _pt(pc.p), "to": _pt(pc.q),
                                  "outcome": pc.outcome.value, "bounces": pc.bounces,
                                  "itinerary": [list(s) for s in pc.itinerary]}
                                 for pc in e.pieces]})
    vertices = [{"y0": _q(v.point[0]), "u": _q(v.point[1]), "s": _q(1 / v.point[1]),
                 "outcome": v.decision.outcome.value, "bounces": v.decision.bounces}
                for v in at.vertices]
    return {
        "chain": at.chain.as_json(), "heading": at.heading,
        "slopes": [_q(at.slopes[0]), _q(at.slopes[1])],
        "coordinates": "(y0, u) with u = 1/s",
        "measure": "Lebesgue dy0 du on (0,1) x [1/B, 1/A]",
        "area": {"total": _q(at.total_area),
                 **{k: _q(v) for k, v in sorted(at.areas.items())}},
        "area_float": {k: float(v) for k, v in sorted(at.areas.items())},
        "complete": at.complete,
        "cells": cells, "edges": edges, "vertices": vertices,
        "undecided": [{"vertices": [_pt(v) for v in g], "area": _q(_area(g))}
                      for g in at.undecided],
        "budget": at.budget, **({"budget_hit": at.reason} if at.reason else {}),
        "runs": at.runs,
    }


def _area(g: Any) -> Any:
    from solver.atlas.polygon import area
    return area(g)


def slope_interval_json(iv: SlopeInterval) -> dict[str, Any]:
    """``{"from", "to", "from_included", "to_included", "exceptions"}``, exact strings."""
    return {"from": _q(iv.lo), "to": _q(iv.hi), "from_included": iv.lo_closed,
            "to_included": iv.hi_closed,
            "exceptions": [{"line": _line(-a, -b), "outcome": o} for a, b, o in iv.exceptions]}


def guarantee_json(g: Guarantee) -> dict[str, Any]:
    return {
        "slopes": {k: [slope_interval_json(iv) for iv in v] for k, v in g.sets.items()},
        "undecided": [slope_interval_json(iv) for iv in g.undecided],
        "max_exit_measure": None if g.max_exit_measure is None else _q(g.max_exit_measure),
        "max_attained": g.max_attained,
        "argmax": [slope_interval_json(iv) for iv in g.argmax],
        "pieces": [{"s_from": _q(1 / a.hi), "s_to": _q(1 / a.lo),
                    "exit_measure": None if a.exit_measure is None else
                    _curve(*a.exit_measure)}
                   for a in g.atoms],
    }
