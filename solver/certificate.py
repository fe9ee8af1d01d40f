"""Certificates for partitions and fixed-slope proofs (format ``pipechain-cert/2``).

A certificate lets the independent checker (``certcheck``, which shares no code with
``solver``) re-derive every piece of a partition from the chain's walls alone.  It is a
JSON object (docs/certificates.md)::

    {"format": "pipechain-cert/2",
     "heading": "up",
     "field": null | {"minpoly": ["-2", "0", "1"], "interval": ["1", "2"]},
     "slope": "3/2" | ["0", "1"],
     "cover": [piece, point, piece, ..., piece],
     "claim": {"quantifier": "for-all", "outcomes": ["exit"], "verdict": "proved"}}

Numbers: a rational is its text ``"p/q"``; in a number field Q(theta) an element is the
list of its rational coefficients over ``1, theta, ..., theta^(n-1)``, and ``field``
gives theta's monic minimal polynomial (lowest degree first) and a rational interval
isolating it.  ``cover`` lists, in order, the open pieces ``(0, x1), (x1, x2), ...,
(xn, 1)`` of the unmerged partition and the points ``x1..xn`` between them::

    piece: {"from": x, "to": x', "outcome": "exit", "bounces": 8, "steps": [...]}
    point: {"y0": x', "outcome": "corner", "bounces": 3, "steps": [...]}

``outcome`` and ``bounces`` are the engine's (the claim); ``steps`` are the hints that
fix the trajectory, each a short string:

* ``"f<n>"``: cross a segment's corridor ``[0, c]`` (``c = L - 1``, or ``L`` for an end
  exit) to its other end, touching the long walls ``n`` times on the way; ``"f<n>w"``:
  and arrive exactly on a wall line (the checker then decides corner or bounce).
* ``"s"`` / ``"e"`` / ``"b"``: in a segment's last unit square (junction or side exit),
  the robot reaches first the line ``w = 0|1`` it heads to (``s``), the line ``u = L|c``
  it heads to (``e``), or both at once (``b``).

A long list of steps (more than ``FLAT_STEPS_MAX``) is sent compressed when that is
smaller (:func:`steps_json`, the only difference from format ``/1``)::

    {"length": n, "items": [...], "rules": [[...], ...]}

an item is a step, ``[items, m]`` (the items ``m`` times over) or an integer ``i``
(rule ``i``'s items; rule ``i`` names only rules ``< i``).  The grammar is the one of
the itinerary's shared blocks (:func:`solver.engine.blocks.shared_blocks`, over steps
with no segment shift), so a certificate no longer grows with the crossing count: chain
A at slope 1/3001 took 257 KB, 1.4 KB now.

What each contact means (bounce, portal, corner, exit, return) is not written down:
the checker derives it from the geometry.  The steps are produced here by a plain
step-by-step walk at one height inside each piece; the engine's symbolic run
(:mod:`solver.symbolic`) is what guarantees that one height stands for the piece, and
the checker verifies that on the whole piece.  ``claim`` is present for a prove answer.
"""

from __future__ import annotations

import json
import math
from typing import Any

from solver.engine import Decision, Outcome
from solver.engine.blocks import shared_blocks
from solver.engine.itinerary import Itinerary, Run
from solver.errors import LimitReached
from solver.geometry import Chain, side_of
from solver.numbers.exact import Algebraic, Number, as_number, to_text
from solver.partition import Partition

__all__ = ["FLAT_STEPS_MAX", "FORMAT", "MAX_STEPS", "certificate", "prove_certificate",
           "steps_at", "steps_json"]

FORMAT = "pipechain-cert/2"
MAX_STEPS = 2_000_000
FLAT_STEPS_MAX = 200
"""Steps of the longest list always sent plain (a short list compresses little)."""


def _num(x: Number) -> Any:
    if isinstance(x, Algebraic):
        return [to_text(c) for c in x.coeffs]
    return to_text(x)


def _field_json(slope: Number) -> dict[str, Any] | None:
    if not isinstance(slope, Algebraic):
        return None
    f = slope.field
    return {"minpoly": [to_text(c) for c in f.minpoly], "interval": [to_text(f.lo), to_text(f.hi)]}


def certificate(chain: Chain, slope: Number, heading: str, p: Partition) -> dict[str, Any]:
    """The certificate of partition ``p`` of ``chain`` at ``slope`` (module docstring)."""
    pieces, points = p.fine
    cover: list[dict[str, Any]] = []
    budget = [MAX_STEPS]
    for j, (lo, hi, d) in enumerate(pieces):
        if j:
            y = pieces[j - 1][1]
            cover.append({"y0": _num(y), **_entry(chain, slope, heading, y, points[y], budget)})
        cover.append({"from": _num(lo), "to": _num(hi),
                      **_entry(chain, slope, heading, (lo + hi) / 2, d, budget)})
    return {"format": FORMAT, "heading": heading, "field": _field_json(slope),
            "slope": _num(slope), "cover": cover}


def prove_certificate(chain: Chain, slope: Number, heading: str, p: Partition,
                      outcomes: list[str], quantifier: str) -> dict[str, Any]:
    """A partition certificate with the claim it settles: for-all / exists outcome in S."""
    cert = certificate(chain, slope, heading, p)
    seen = [iv.outcome.value for iv in p.intervals] + [pt.decision.outcome.value
                                                       for pt in p.points]
    inside = [o in outcomes for o in seen]
    holds = all(inside) if quantifier == "for-all" else any(inside)
    cert["claim"] = {"quantifier": quantifier, "outcomes": sorted(outcomes),
                     "verdict": "proved" if holds else "refuted"}
    return cert


def _entry(chain: Chain, slope: Number, heading: str, y: Number, d: Decision,
           budget: list[int]) -> dict[str, Any]:
    if d.outcome in (Outcome.UNDECIDED, Outcome.TRAPPED):
        return {"outcome": d.outcome.value, "bounces": d.bounces, "steps": None}
    steps = steps_at(chain, slope, heading, y, cap=budget[0])
    budget[0] -= len(steps)
    return {"outcome": d.outcome.value, "bounces": d.bounces, "steps": steps_json(steps)}


def steps_json(steps: list[str]) -> list[str] | dict[str, Any]:
    """``steps`` as sent: the plain list, or its compressed form when that is smaller.

    The compressed form (module docstring) is the shared blocks of the steps taken as
    legs of one segment: with every shift 0, a leg is its step, a run ``[items, m, 0]``
    is ``[items, m]`` and a reference ``{"rule": i, "shift": 0}`` is ``i``.  A plain step
    takes at least 4 bytes of compact JSON (``"s",``), so the compressed form is taken
    when it is shorter than that bound, without writing the plain list out.
    """
    if len(steps) <= FLAT_STEPS_MAX:
        return steps
    [[top, _, _]], rules = shared_blocks(Itinerary([Run([(0, s) for s in steps], 1, 0)]))
    packed = {"length": len(steps), "items": _unshifted(top),
              "rules": [_unshifted(r) for r in rules]}
    return packed if len(json.dumps(packed, separators=(",", ":"))) < 4 * len(steps) else steps


def _unshifted(items: list[Any]) -> list[Any]:
    """Shared-block items whose shifts are all 0, as step items (:func:`steps_json`)."""
    out: list[Any] = []
    for item in items:
        if isinstance(item, dict):
            out.append(item["rule"])
        elif isinstance(item[0], int):
            out.append(item[1])
        else:
            out.append([_unshifted(item[0]), item[1]])
    return out


def steps_at(chain: Chain, slope: Number, heading: str, y0: Number, *,
             cap: int = MAX_STEPS) -> list[str]:
    """The steps of the trajectory from height ``y0``, walked one contact at a time."""
    field = getattr(slope, "field", None)
    one = as_number(1, field)
    lengths = [as_number(x, field) for x in chain.lengths]
    verts = [frozenset((as_number(u, field), w) for u, w in vs) for vs in chain.local_vertices]
    rs = [slope if f.e_u[1] == 0 else one / slope for f in chain.frames]
    sides = [side_of(t) for t in chain.turns] + [side_of(chain.exit)]
    k = chain.k
    i, u, w, sigma, tau = 0, 0 * one, y0 * one, 1, (1 if heading == "up" else -1)
    corridor = True
    steps: list[str] = []
    while len(steps) < cap:
        length, r, o = lengths[i], rs[i], sides[i]
        last = i == k - 1
        c = length if last and chain.exit == "end" else length - 1
        if corridor:
            a = w if tau > 0 else 1 - w
            z = a + c / r
            n = 0 if c == 0 else math.floor(z)
            wall = c != 0 and z == n
            if wall:
                n -= 1
            steps.append(f"f{n}{'w' if wall else ''}")
            a2 = z - n if n % 2 == 0 else (n + 1) - z
            w = a2 if tau > 0 else 1 - a2
            tau = tau if n % 2 == 0 else -tau
            u = c if sigma > 0 else 0 * one
            if wall:
                wi = 1 if w == 1 else 0
                w = wi * one
                if (u, wi) in verts[i]:
                    return steps
                tau = -tau
            if sigma > 0:
                if last and chain.exit == "end":
                    return steps
                corridor = False
                continue
            if i == 0:
                return steps
            i, u, w, sigma, tau = _move(chain, i, i - 1, u, w, sigma, tau)
            corridor = False
            continue
        along = (length - u) if sigma > 0 else (u - c)
        wt = 1 if tau > 0 else 0
        across = (wt - w if tau > 0 else w) * r
        if across < along:
            steps.append("s")
            u, w = (u + across if sigma > 0 else u - across), wt * one
            if wt != o:
                tau = -tau
                continue
        elif along < across:
            steps.append("e")
            dw = along / r
            u, w = (length if sigma > 0 else c), (w + dw if tau > 0 else w - dw)
            if sigma > 0:
                sigma = -1
            else:
                corridor = True
            continue
        else:
            steps.append("b")
            u, w = (length if sigma > 0 else c), wt * one
            if (u, wt) in verts[i]:
                return steps
            if sigma < 0:
                tau, corridor = -tau, True
                continue
            sigma = -1
        if last:
            return steps
        i, u, w, sigma, tau = _move(chain, i, i + 1, u, w, sigma, tau)
        corridor = True
    # the cap keeps an answer's size bounded; the answer then says which cap it was
    raise LimitReached(f"a certificate needs more than {MAX_STEPS} steps",
                       limit={"certificate_steps": MAX_STEPS})


def _move(chain: Chain, i: int, j: int, u: Number, w: Number, sigma: int, tau: int
          ) -> tuple[int, Number, Number, int, int]:
    """Carry a point and its direction from segment ``i``'s frame to segment ``j``'s."""
    f, g = chain.frames[i], chain.frames[j]
    x, y = f.to_global(u, w)
    u2, w2 = g.to_local(x, y)
    vx = sigma * f.e_u[0] + tau * f.e_w[0]
    vy = sigma * f.e_u[1] + tau * f.e_w[1]
    return (j, u2, w2, 1 if vx * g.e_u[0] + vy * g.e_u[1] > 0 else -1,  # type: ignore[return-value]
            1 if vx * g.e_w[0] + vy * g.e_w[1] > 0 else -1)
