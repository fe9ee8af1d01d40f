"""``prove`` on a network: for all / there exists an offset (and a slope) with an outcome.

The claim is about starts on one opening with a heading: ``for all`` (or ``exists``)
offsets in ``(0, L)``, at one slope or for every slope of ``[A, B]`` too, the outcome
lies in ``S``.  An entry of ``S`` is an outcome word (``exit``, ``returned``,
``corner``), or the name of an opening, which stands for reaching it (``exit`` there,
or ``returned`` for the start's own opening); an outcome word means that outcome at any
opening, even in a network with an opening of that name (such an opening cannot be
named in ``S``: a chain's opening ``exit`` is reached exactly by the outcome ``exit``).

No model is involved and no depth is chosen: the verdict is read off an exact
decomposition in which every start lies in exactly one element with one outcome and
opening.

* At one slope, the partition of the opening's offsets
  (:func:`solver.networks.partition.network_partition`): open intervals and the points
  between them.
* Over a slope range, the network atlas (:func:`solver.networks.atlas.network_atlas`):
  cells, elementary edge pieces and vertices of ``(0, L) x [1/B, 1/A]``.

``for-all``: an element whose outcome is outside ``S`` refutes the claim, with an exact
point of it (an interval's midpoint, a cell's representative, an edge piece's midpoint,
a vertex), replayed by the concrete engine, which must agree
(:class:`~solver.errors.ReplayMismatch` otherwise); a decomposition with no such element
and nothing undecided proves it, with the decomposition as the certificate (its cells and
intervals are branch classes of the engine: the symbolic run records every branch it
takes, so each element is decided as a whole).  ``exists`` is the dual.  An incomplete
decomposition (the cell budget, or an irrational slope's event budget) that decides
nothing against the claim is ``unknown``, naming what ran out.

A verdict that rests on the whole decomposition (``for-all`` proved, ``exists`` refuted)
stands only with a certificate the independent checker accepts.  At a rational slope the
partition emits one (:mod:`solver.networks.certificate`, format
``pipechain-network-cert/1``) and :mod:`certcheck.network`, which imports nothing of the
solver, rebuilds the region and replays every piece and point itself; over a slope range
the atlas emits one (:mod:`solver.networks.atlas_certificate`, format
``pipechain-network-atlas-cert/1``) and :mod:`certcheck.network_atlas` checks the tiling
and the skeleton and replays every cell, edge piece and vertex with the offset and
``1/s`` both symbolic (``bound.certificate`` gives the checker's reason).  If it does
not accept, or at an irrational slope (no certificate), the verdict is ``unknown`` with
the finding in its reason.  A replayed counterexample or witness is its own evidence.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from solver.atlas.atlas import DEFAULT_CELLS, DEFAULT_COMPARISONS, incomplete_reason
from solver.engine import Outcome
from solver.errors import InvalidInput, ReplayMismatch
from solver.networks.atlas import NetworkAtlas, network_atlas
from solver.networks.engine import DEFAULT_BUDGET, OpeningStart, run_network
from solver.networks.model import Network
from solver.networks.partition import NetworkPartition, network_partition
from solver.numbers.exact import Number, as_number, to_text
from solver.numbers.simplest import simplest_between

__all__ = ["OUTCOMES", "Element", "network_prove", "outcome_set"]

OUTCOMES = ("exit", "returned", "corner")

@dataclass(frozen=True)
class Element:
    """One interval, point, cell, edge piece or vertex, with an exact start of it."""

    kind: str
    id: int
    outcome: Outcome
    opening: str | None
    bounces: int
    offset: Number
    slope: Number


def outcome_set(net: Network, outcomes: Sequence[str]) -> frozenset[str]:
    """``S`` checked against the network: outcome words and opening names (module
    docstring); a fault names ``outcomes[j]``."""
    names = {o.name for o in net.openings}
    if not outcomes:
        raise InvalidInput("must be a non-empty list", field="outcomes")
    for j, o in enumerate(outcomes):
        if o not in OUTCOMES and o not in names:
            raise InvalidInput(f"must be one of {', '.join(OUTCOMES)} or an opening's name "
                               f"({', '.join(sorted(names))}); got {o!r}",
                               field=f"outcomes[{j}]")
    return frozenset(outcomes)


def _in(el: Element, wanted: frozenset[str]) -> bool:
    return el.outcome.value in wanted or (el.opening is not None and el.opening in wanted
                                          and el.opening not in OUTCOMES)


def _partition_elements(p: NetworkPartition, slope: Number) -> Iterator[Element]:
    """The intervals, each with its simplest rational offset (a start a spec can give, at
    an irrational slope too), then the points between them (at an irrational slope a
    point may be irrational: then the evidence's offset is exact text, not a spec's)."""
    field = getattr(slope, "field", None)
    for j, iv in enumerate(p.intervals):
        yield Element("interval", j, iv.outcome, iv.opening, iv.bounces[0],
                      as_number(simplest_between(iv.lo, iv.hi), field), slope)
    for j, (t, d) in enumerate(p.points):
        yield Element("point", j, d.outcome, d.opening, d.bounces, t, slope)


def _atlas_elements(at: NetworkAtlas) -> Iterator[Element]:
    for c in sorted(at.cells, key=lambda c: (-c.area, c.id)):
        tau, u = c.sample
        yield Element("cell", c.id, c.outcome, c.opening, c.bounces, at.size * tau, 1 / u)
    for e in at.edges:
        for pc in e.pieces:
            tau, u = (pc.p[0] + pc.q[0]) / 2, (pc.p[1] + pc.q[1]) / 2
            if 0 < tau < 1:
                yield Element("edge", e.id, pc.outcome, pc.opening, pc.bounces,
                              at.size * tau, 1 / u)
    for j, v in enumerate(at.vertices):
        tau, u = v.point
        d = v.decision
        yield Element("vertex", j, d.outcome, getattr(d, "opening", None), d.bounces,
                      at.size * tau, 1 / u)


def _replay(net: Network, opening: str, heading: str, el: Element,
            spec: dict[str, Any], budget: int) -> dict[str, Any]:
    """Run the engine at the element's exact start; it must agree with the element."""
    d = run_network(net, OpeningStart(opening, el.offset, el.slope, heading), budget=budget)
    if (d.outcome, d.opening) != (el.outcome, el.opening) or (
            el.kind != "interval" and d.bounces != el.bounces):
        raise ReplayMismatch(f"the {el.kind} {el.id} claims {el.outcome.value} at "
                             f"{el.opening} after {el.bounces} bounces at offset "
                             f"{to_text(el.offset)}, slope {to_text(el.slope)}; the engine "
                             f"says {d.outcome.value} at {d.opening} after {d.bounces}")
    start = {"opening": opening, "offset": to_text(el.offset), "slope": to_text(el.slope),
             "heading": heading}
    return {"offset": to_text(el.offset), "slope": to_text(el.slope),
            "outcome": d.outcome.value, "opening": d.opening, "bounces": d.bounces,
            "spec": {"network": spec, "start": start}, "replayed": True,
            "element": {"kind": el.kind, "id": el.id}}


def network_prove(net: Network, opening: str, heading: str, outcomes: Sequence[str], *,
                  quantifier: str, slope: Number | None = None,
                  slope_range: tuple[Any, Any] | None = None, cells: int = DEFAULT_CELLS,
                  comparisons: int = DEFAULT_COMPARISONS, budget: int = DEFAULT_BUDGET
                  ) -> Any:
    """The :class:`~solver.smt.queries.ProofResult` of the claim (module docstring).

    Exactly one of ``slope`` (a partition; ``budget`` the events of each piece for an
    irrational slope) and ``slope_range`` (an atlas; ``cells`` and ``comparisons`` its
    budgets) is given.
    """
    from solver.smt.queries import ProofResult
    from solver.verdicts import Verdict

    wanted = outcome_set(net, outcomes)
    if quantifier not in ("for-all", "exists"):
        raise InvalidInput("must be 'for-all' or 'exists'", field="quantifier")
    if (slope is None) == (slope_range is None):
        raise InvalidInput("give exactly one of a slope and a slope range", field="slope_range")
    t0 = time.perf_counter()
    info: dict[str, Any] = {"name": "pipechain network", "method": "partition"}
    if slope is not None:
        p = network_partition(net, opening, slope, heading, budget=budget)
        els = list(_partition_elements(p, slope))
        complete = all(e.outcome is not Outcome.UNDECIDED for e in els)
        info.update(intervals=len(p.intervals), points=len(p.points),
                    measure={k: to_text(v) for k, v in sorted(p.measure.items())})
        scope = f"every offset in (0, {to_text(p.size)}) at slope {to_text(slope)}"
        why = f"some pieces are undecided within the event budget ({budget})"
    else:
        assert slope_range is not None
        at = network_atlas(net, opening, heading, slopes=slope_range, budget=cells,
                           comparisons=comparisons)
        els = list(_atlas_elements(at))
        complete = at.complete and all(e.outcome is not Outcome.UNDECIDED for e in els)
        info.update(method="atlas", cells=len(at.cells), edges=len(at.edges),
                    vertices=len(at.vertices), runs=at.runs, budget=at.budget,
                    area={k: to_text(v) for k, v in sorted(at.areas.items())},
                    area_by_opening={k: to_text(v) for k, v in sorted(at.by_opening.items())},
                    area_total=to_text(at.total_area))
        scope = (f"every offset in (0, {to_text(at.size)}) and slope in "
                 f"[{to_text(at.slopes[0])}, {to_text(at.slopes[1])}]")
        why = incomplete_reason(at.reason, at.budget)
        why += f"; undecided area {to_text(at.areas.get('undecided', 0))} of " \
               f"{to_text(at.total_area)} in (offset, 1/s)"
    info["seconds"] = round(time.perf_counter() - t0, 4)
    bound: dict[str, Any] = {"complete": complete, "opening": opening, "heading": heading}
    found = next((e for e in els if e.outcome is not Outcome.UNDECIDED
                  and _in(e, wanted) == (quantifier == "exists")), None)
    if found is not None:
        evidence = _replay(net, opening, heading, found, net.as_json(), budget)
        verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
        what = "counterexample" if verdict is Verdict.REFUTED else "witness"
        return ProofResult(verdict, f"{what} in {found.kind} {found.id}, replayed", evidence,
                           "", info, 0, bound, scope)
    if not complete:
        return ProofResult(Verdict.UNKNOWN, f"the decomposition is incomplete: {why}", None,
                           "", info, 0, bound, scope)
    # A claim over every element rests on the decomposition as a whole: it stands only
    # if the independent checker accepts its certificate (a replayed point
    # above does not need one: it is its own evidence).
    n = len(els)
    what = ("has an outcome in S" if quantifier == "for-all" else "has no outcome in S")
    found_all = f"each of the {n} elements of the exact decomposition {what}"
    verdict = Verdict.PROVED if quantifier == "for-all" else Verdict.REFUTED
    claim = {"quantifier": quantifier, "outcomes": sorted(wanted), "verdict": verdict.value}
    if slope is not None:
        bound["certificate"] = _certified(net, p, heading, slope, claim)
        checker, whose = "certcheck.network", "partition's"
    else:
        bound["certificate"] = _atlas_certified(at, claim)
        checker, whose = "certcheck.network_atlas", "atlas's"
    if bound["certificate"]["accepted"]:
        return ProofResult(verdict, f"{found_all}; the independent checker ({checker}) "
                           f"accepts the {whose} certificate: "
                           f"{bound['certificate']['reason']}", None, "", info, 0,
                           bound, scope)
    note = f"the independent checker does not accept it ({bound['certificate']['reason']})"
    return ProofResult(Verdict.UNKNOWN, f"{found_all}, but {note}: so it is not proved",
                       None, "", info, 0, bound, scope)


def _certified(net: Network, p: NetworkPartition, heading: str, slope: Number,
               claim: dict[str, Any]) -> dict[str, Any]:
    """The partition's certificate with the claim, checked by :mod:`certcheck.network`
    (which shares no code with the solver): ``{"format", "accepted", "reason", "claim"}``."""
    from certcheck.network import check_network
    from solver.networks.certificate import NETWORK_FORMAT, network_certificate

    cert = network_certificate(net, p, heading, slope, claim)
    if cert is None:
        return {"format": NETWORK_FORMAT, "accepted": False, "claim": claim,
                "reason": "unsupported: an irrational slope (the checker reads rational "
                          "slopes only)"}
    accepted, reason = check_network(cert)
    return {"format": NETWORK_FORMAT, "accepted": accepted, "reason": reason, "claim": claim}


def _atlas_certified(at: NetworkAtlas, claim: dict[str, Any]) -> dict[str, Any]:
    """The atlas's certificate with the claim, checked by :mod:`certcheck.network_atlas`
    (which shares no code with the solver), in the same shape as :func:`_certified`."""
    from certcheck.network_atlas import check_network_atlas
    from solver.networks.atlas_certificate import NETWORK_ATLAS_FORMAT, network_atlas_certificate

    accepted, reason = check_network_atlas(network_atlas_certificate(at, claim))
    return {"format": NETWORK_ATLAS_FORMAT, "accepted": accepted, "reason": reason,
            "claim": claim}
