"""Network atlas certificates (format ``pipechain-network-atlas-cert/1``), checked by
:mod:`certcheck.network_atlas`.

The certificate holds what the checker needs to rebuild and replay the whole atlas
itself, in ``(offset, u = 1/s)``::

    {"format": "pipechain-network-atlas-cert/1", "network": {...}, "opening": "west",
     "heading": "up", "slopes": ["1/2", "2"],
     "cells":    [{"vertices": [[offset, u], ...], "outcome", "opening", "bounces"}, ...],
     "edges":    [{"from": [offset, u], "to": [offset, u], "outcome", "opening",
                   "bounces"}, ...],
     "vertices": [{"point": [offset, u], "outcome", "opening", "bounces"}, ...],
     "undecided": [[[offset, u], ...], ...],
     "claim": {"quantifier", "outcomes", "verdict"}}

``network`` is ``Network.as_json()`` (rectangles and openings); the cells, the
elementary edges' pieces inside ``0 < offset < L`` and the vertices are the atlas's
(:func:`solver.networks.atlas.network_atlas`), each one branch class of the engine, so
one outcome, opening reached and bounce count.  An edge piece or vertex left undecided
by the run budget is left out: the skeleton then has a gap, and the checker does not
accept a claim that needs it.  No step is given: the checker derives every flight from
the geometry, with both the offset and ``u`` as variables.
"""

from __future__ import annotations

from typing import Any

from solver.engine import Outcome
from solver.networks.atlas import NetworkAtlas
from solver.numbers.exact import to_text

__all__ = ["NETWORK_ATLAS_FORMAT", "network_atlas_certificate"]

NETWORK_ATLAS_FORMAT = "pipechain-network-atlas-cert/1"


def network_atlas_certificate(at: NetworkAtlas, claim: dict[str, Any] | None = None
                              ) -> dict[str, Any]:
    """The certificate of ``at`` (module docstring), with ``claim`` if given."""
    def pt(p: tuple[Any, Any]) -> list[str]:
        q = at.point(p)
        return [to_text(q[0]), to_text(q[1])]

    def claims(outcome: Outcome, opening: str | None, bounces: int) -> dict[str, Any]:
        return {"outcome": outcome.value, "opening": opening, "bounces": bounces}

    cells = [{"vertices": [pt(v) for v in c.polygon], **claims(c.outcome, c.opening, c.bounces)}
             for c in at.cells]
    edges = [{"from": pt(pc.p), "to": pt(pc.q), **claims(pc.outcome, pc.opening, pc.bounces)}
             for e in at.edges for pc in e.pieces
             if 0 < pc.p[0] + pc.q[0] < 2 and pc.outcome is not Outcome.UNDECIDED]
    vertices = [{"point": pt(v.point), **claims(v.decision.outcome,
                                                getattr(v.decision, "opening", None),
                                                v.decision.bounces)}
                for v in at.vertices
                if 0 < v.point[0] < 1 and v.decision.outcome is not Outcome.UNDECIDED]
    cert: dict[str, Any] = {
        "format": NETWORK_ATLAS_FORMAT, "network": at.network.as_json(),
        "opening": at.opening, "heading": at.heading,
        "slopes": [to_text(at.slopes[0]), to_text(at.slopes[1])],
        "cells": cells, "edges": edges, "vertices": vertices,
        "undecided": [[pt(v) for v in g] for g in at.undecided]}
    if claim is not None:
        cert["claim"] = claim
    return cert
