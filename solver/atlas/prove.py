"""``prove`` over a slope range, completely: read the verdict off the atlas.

``for all y0 in (0, 1), s in [A, B]: outcome in S`` (or ``exists``) is decided by the
atlas of ``(0, 1) x [A, B]`` (:func:`solver.atlas.atlas`): every point of the domain is
in exactly one cell, elementary edge piece or vertex, each with one outcome.  So

* ``for-all``: an element whose outcome is outside S refutes it, with a rational point of
  that element (a cell's representative point, strictly inside it; the midpoint of an edge
  piece; a vertex); an atlas with no such element and nothing undecided proves it;
* ``exists``: an element whose outcome is in S proves it, with its point as the witness;
  a complete atlas with none refutes it.

A verdict that rests on the atlas being complete (``proved`` for ``for-all``, ``refuted``
for ``exists``) stands only if the independent checker accepts the atlas's certificate
(:mod:`certcheck.atlas`: tiling, skeleton, every element replayed with the height and the
slope both variables); ``bound.certificate`` says so, and a rejection is ``unknown``.

Every counterexample and witness is replayed by the concrete engine at its exact
``(y0, s)``, and must give the element's outcome and bounce count
(:class:`~solver.errors.ReplayMismatch` otherwise).  No model is involved, so a point is
never irrational, and no depth is chosen: the cells are branch classes of the engine,
which runs every rational start to its end.

When the atlas is incomplete (cells accumulate near a slope where escape takes
unboundedly long, and the cell budget ran out) and decides nothing against the claim,
the verdict is ``unknown``, with the reason and the slope intervals on which every height
is decided (there the claim holds, for ``for-all``, or fails, for ``exists``), largest
first.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.atlas.answers import slope_interval_json
from solver.atlas.atlas import DEFAULT_CELLS, DEFAULT_COMPARISONS, Atlas, atlas, incomplete_reason
from solver.atlas.guarantee import SlopeInterval, decided_slopes
from solver.engine import EntranceStart, Outcome, run
from solver.errors import InvalidInput, ReplayMismatch
from solver.geometry import Chain
from solver.numbers import as_rational
from solver.numbers.exact import to_text
from solver.numbers.simplest import simplest_between

__all__ = ["Element", "elements", "prove_over_range"]

OUTCOMES = ("exit", "returned", "corner")


@dataclass(frozen=True)
class Element:
    """One cell, edge piece or vertex of an atlas, with an exact point of it."""

    kind: str            # "cell", "edge" or "vertex"
    id: int              # the cell's or edge's id; a vertex's index
    outcome: Outcome
    bounces: int
    point: tuple[Any, Any]   # (y0, u), u = 1/s


def _inside(poly: Sequence[tuple[Any, Any]], pt: tuple[Any, Any]) -> bool:
    """``pt`` strictly inside the counter-clockwise convex polygon ``poly``."""
    n = len(poly)
    for i in range(n):
        (y1, u1), (y2, u2) = poly[i], poly[(i + 1) % n]
        if (y2 - y1) * (pt[1] - u1) - (u2 - u1) * (pt[0] - y1) <= 0:
            return False
    return True


def _rational(pt: tuple[Any, Any]) -> bool:
    return as_rational(pt[0]) is not None and as_rational(pt[1]) is not None


def _rational_inside(poly: Sequence[tuple[Any, Any]]) -> tuple[mpq, mpq]:
    """A rational point strictly inside a convex polygon whose vertices may lie in
    ``Q(sqrt d)`` (a cell on the side of an algebraic end): a rational level ``u`` strictly
    inside the polygon's ``u``-extent, then a rational ``y0`` strictly inside the chord
    there (the open chord at an inner level lies in the interior)."""
    us = [v[1] for v in poly]
    u = simplest_between(min(us), max(us))
    ys = [y1 + (y2 - y1) * (u - u1) / (u2 - u1)
          for (y1, u1), (y2, u2) in zip(poly, [*poly[1:], poly[0]])
          if u1 != u2 and min(u1, u2) <= u <= max(u1, u2)]
    return simplest_between(min(ys), max(ys)), u


def _rational_on(p: tuple[Any, Any], q: tuple[Any, Any]) -> tuple[Any, Any] | None:
    """A rational point strictly between ``p`` and ``q`` when the segment lies on a
    rational line (an inner edge, ending on the side of an algebraic end); None when it
    does not (an edge on that side itself, where ``u`` is irrational)."""
    (y1, u1), (y2, u2) = p, q
    if u1 == u2:
        return None if as_rational(u1) is None else (
            simplest_between(min(y1, y2), max(y1, y2)), as_rational(u1))
    u = simplest_between(min(u1, u2), max(u1, u2))
    y = as_rational(y1 + (y2 - y1) * (u - u1) / (u2 - u1))
    return None if y is None else (y, u)


def elements(at: Atlas) -> Iterator[Element]:
    """Every element of the atlas: cells (largest first), edge pieces, vertices.

    Each point is rational where the element has a rational point (every cell does; an
    edge piece does unless it lies on the side of an algebraic end): a counterexample or
    witness is then a rational ``(y0, s)``, strictly inside the range at an algebraic end.
    A vertex on that side, or an edge piece along it, keeps its point in the end's field
    (exact; the range is closed)."""
    for c in sorted(at.cells, key=lambda c: (-c.area, c.id)):
        pt = c.sample
        if not _inside(c.polygon, pt) or not _rational(pt):
            pt = _rational_inside(c.polygon)
        yield Element("cell", c.id, c.outcome, c.bounces, pt)
    for e in at.edges:
        for pc in e.pieces:
            mid = ((pc.p[0] + pc.q[0]) / 2, (pc.p[1] + pc.q[1]) / 2)
            if not _rational(mid):
                mid = _rational_on(pc.p, pc.q) or mid
            if 0 < mid[0] < 1:
                yield Element("edge", e.id, pc.outcome, pc.bounces, mid)
    for j, v in enumerate(at.vertices):
        yield Element("vertex", j, v.decision.outcome, v.decision.bounces, v.point)


def replay(at: Atlas, el: Element) -> dict[str, Any]:
    """Run the engine at the element's exact point; it must agree with the atlas."""
    # a point on the side of an algebraic end stays in that end's field (exact, no float)
    y0, u = (x if q is None else q for x, q in ((x, as_rational(x)) for x in el.point))
    s = 1 / u
    d = run(at.chain, EntranceStart(y0, s, at.heading))
    if (d.outcome, d.bounces) != (el.outcome, el.bounces):
        raise ReplayMismatch(f"the atlas's {el.kind} {el.id} claims {el.outcome.value} after "
                             f"{el.bounces} bounces at y0={to_text(y0)}, s={to_text(s)}; the "
                             f"engine says {d.outcome.value} after {d.bounces}")
    spec = {"chain": at.chain.as_json(),
            "start": {"y0": to_text(y0), "slope": to_text(s), "heading": at.heading}}
    return {"y0": to_text(y0), "slope": to_text(s), "outcome": d.outcome.value,
            "claimed": el.outcome.value, "bounces": d.bounces, "spec": spec,
            "replayed": True, "element": {"kind": el.kind, "id": el.id}}


def prove_over_range(chain: Chain, heading: str, outcomes: Sequence[str], *, quantifier: str,
                     slope_range: tuple[Any, Any], cells: int = DEFAULT_CELLS,
                     comparisons: int = DEFAULT_COMPARISONS, atlas_: Atlas | None = None
                     ) -> Any:
    """The :class:`~solver.smt.queries.ProofResult` of the claim, read off the atlas
    (module docstring); ``atlas_`` reuses an atlas of the same chain, heading and range."""
    from solver.smt.queries import ProofResult
    from solver.verdicts import Verdict

    wanted = set(outcomes)
    if not wanted or not wanted <= set(OUTCOMES):
        raise InvalidInput(f"must be a non-empty list of {', '.join(OUTCOMES)}",
                           field="outcomes")
    if quantifier not in ("for-all", "exists"):
        raise InvalidInput("must be 'for-all' or 'exists'", field="quantifier")
    t0 = time.perf_counter()
    at = atlas_ if atlas_ is not None else atlas(chain, heading, slopes=slope_range,
                                                 budget=cells, comparisons=comparisons)
    seconds = time.perf_counter() - t0
    undecided_pieces = 0
    found: Element | None = None
    for el in elements(at):
        if el.outcome is Outcome.UNDECIDED:
            undecided_pieces += 1
            continue
        if (el.outcome.value in wanted) == (quantifier == "exists"):
            found = found or el
    complete = at.complete and undecided_pieces == 0
    info = {"name": "pipechain atlas", "method": "atlas", "cells": len(at.cells),
            "edges": len(at.edges), "vertices": len(at.vertices), "runs": at.runs,
            "budget": at.budget, "seconds": round(seconds, 4),
            "area": {k: to_text(v) for k, v in sorted(at.areas.items())},
            "area_total": to_text(at.total_area)}
    bound: dict[str, Any] = {
        "complete": complete, "slopes": [to_text(at.slopes[0]), to_text(at.slopes[1])],
        "note": "the atlas decides every cell, edge and vertex of (0,1) x [A, B] exactly; "
                "no unrolling depth is chosen"}
    if found is not None:
        evidence = replay(at, found)
        verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
        what = "counterexample" if verdict is Verdict.REFUTED else "witness"
        return ProofResult(verdict, f"{what} in atlas {found.kind} {found.id}, replayed",
                           evidence, "", info, 0, bound)
    if complete:
        checked = _certified(at, quantifier, wanted)
        bound = {**bound, "certificate": checked}
        if not checked["accepted"]:
            return ProofResult(Verdict.UNKNOWN, f"the atlas's certificate was not accepted "
                               f"({checked['reason']})", None, "", info, 0, bound)
        if quantifier == "for-all":
            return ProofResult(Verdict.PROVED, f"every cell, edge and vertex of the atlas has "
                               f"an outcome in S ({len(at.cells)} cells)", None, "", info, 0,
                               bound)
        return ProofResult(Verdict.REFUTED, f"no cell, edge or vertex of the atlas has an "
                           f"outcome in S ({len(at.cells)} cells)", None, "", info, 0, bound)
    decided = sorted(decided_slopes(at), key=lambda iv: (-(iv.hi - iv.lo), iv.lo))
    holds = "holds" if quantifier == "for-all" else "fails"
    ivs = [{k: v for k, v in slope_interval_json(iv).items() if k != "exceptions"}
           for iv in decided]
    bound = {**bound, "decided": ivs, "largest_decided": ivs[0] if ivs else None,
             "decided_means": f"on these slopes every height is decided and the claim {holds}"}
    why = incomplete_reason(at.reason, at.budget)
    area = at.areas.get("undecided", mpq(0))
    reason = (f"the atlas is incomplete: {why}; undecided area {to_text(area)} of "
              f"{to_text(at.total_area)} in (y0, 1/s); decided on {_describe(decided)}")
    return ProofResult(Verdict.UNKNOWN, reason, None, "", info, 0, bound)


def _certified(at: Atlas, quantifier: str, wanted: set[str]) -> dict[str, Any]:
    """The atlas's certificate with the claim, checked by :mod:`certcheck.atlas` (which
    shares no code with the solver): a verdict that rests on the atlas being complete
    stands only if it is accepted."""
    from certcheck.atlas import check_atlas
    from solver.atlas.certificate import ATLAS_FORMAT, atlas_certificate

    cert = atlas_certificate(at, quantifier=quantifier, outcomes=sorted(wanted))
    result = check_atlas(cert)
    return {"format": ATLAS_FORMAT, "accepted": result.accepted, "reason": result.reason,
            "claim": cert["claim"]}


def _describe(ivs: Sequence[SlopeInterval]) -> str:
    if not ivs:
        return "no slope"
    parts = [f"{'[' if iv.lo_closed else '('}{to_text(iv.lo)}, {to_text(iv.hi)}"
             f"{']' if iv.hi_closed else ')'}" for iv in ivs[:3]]
    more = f" and {len(ivs) - 3} more" if len(ivs) > 3 else ""
    return ", ".join(parts) + more
