"""Atlas certificates (format ``pipechain-atlas-cert/2``), checked by :mod:`certcheck.atlas`.

A certificate lets the independent checker, which shares no code with ``solver``,
re-derive the whole atlas of ``(0, 1) x [A, B]``: that the cells tile the rectangle, that
the edge pieces and vertices cover every cell side inside the domain, and that every start
of each element has the element's outcome.  It is a JSON object::

    {"format": "pipechain-atlas-cert/2", "chain": {...}, "heading": "up",
     "slopes": ["1", "4"],
     "cells":    [{"vertices": [[y0, u], ...], "outcome", "bounces", "steps"}, ...],
     "edges":    [{"from": [y0, u], "to": [y0, u], "outcome", "bounces", "steps"}, ...],
     "vertices": [{"point": [y0, u], "outcome", "bounces", "steps"}, ...],
     "undecided": [[[y0, u], ...], ...],
     "claim": {"quantifier", "outcomes", "verdict"}}

The steps are those of :func:`solver.certificate.steps_at` (the same hints as a
partition certificate, compressed as there by :func:`solver.certificate.steps_json`:
the only difference from format ``/1``), walked at one exact point of the element: a cell's
representative, an edge piece's midpoint, the vertex itself.  The atlas (a symbolic run
per element) is what makes one point stand for the element; the checker verifies it on
the whole element, with both the height and the slope as variables.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from solver.atlas.atlas import Atlas
from solver.atlas.prove import OUTCOMES
from solver.certificate import steps_at, steps_json
from solver.engine import Outcome
from solver.numbers.exact import to_text

__all__ = ["ATLAS_FORMAT", "atlas_certificate"]

ATLAS_FORMAT = "pipechain-atlas-cert/2"


def _pt(p: Any) -> list[str]:
    return [to_text(p[0]), to_text(p[1])]


def _entry(at: Atlas, y0: Any, u: Any, outcome: Outcome, bounces: int) -> dict[str, Any]:
    steps = None if outcome.value not in OUTCOMES else steps_json(
        steps_at(at.chain, 1 / u, at.heading, y0))
    return {"outcome": outcome.value, "bounces": bounces, "steps": steps}


def atlas_certificate(at: Atlas, *, quantifier: str | None = None,
                      outcomes: Sequence[str] = ()) -> dict[str, Any]:
    """The certificate of ``at`` (module docstring); with ``quantifier``, the claim
    "for-all / exists a start of the domain with an outcome in ``outcomes``" and the
    verdict the atlas gives it."""
    cells = [{"vertices": [_pt(v) for v in c.polygon],
              **_entry(at, c.sample[0], c.sample[1], c.outcome, c.bounces)} for c in at.cells]
    edges = []
    seen: list[str] = [c.outcome.value for c in at.cells]
    for e in at.edges:
        for pc in e.pieces:
            mid = ((pc.p[0] + pc.q[0]) / 2, (pc.p[1] + pc.q[1]) / 2)
            if not 0 < mid[0] < 1:
                continue
            edges.append({"from": _pt(pc.p), "to": _pt(pc.q),
                          **_entry(at, mid[0], mid[1], pc.outcome, pc.bounces)})
            seen.append(pc.outcome.value)
    vertices = []
    for v in at.vertices:
        d = v.decision
        vertices.append({"point": _pt(v.point),
                         **_entry(at, v.point[0], v.point[1], d.outcome, d.bounces)})
        seen.append(d.outcome.value)
    cert: dict[str, Any] = {
        "format": ATLAS_FORMAT, "chain": at.chain.as_json(), "heading": at.heading,
        "slopes": [to_text(at.slopes[0]), to_text(at.slopes[1])],
        "cells": cells, "edges": edges, "vertices": vertices,
        "undecided": [[_pt(v) for v in g] for g in at.undecided]}
    if quantifier is not None:
        inside = [o in outcomes for o in seen if o != Outcome.UNDECIDED.value]
        open_ = bool(at.undecided) or len(inside) < len(seen)
        if quantifier == "for-all":
            verdict = "refuted" if not all(inside) else ("unknown" if open_ else "proved")
        else:
            verdict = "proved" if any(inside) else ("unknown" if open_ else "refuted")
        cert["claim"] = {"quantifier": quantifier, "outcomes": sorted(outcomes),
                         "verdict": verdict}
    return cert
