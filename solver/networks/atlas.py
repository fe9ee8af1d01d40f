"""The atlas of a network: exact outcome cells over (offset, u = 1/slope) on one opening.

For a start on opening ``o`` (size ``L``) with a heading, the domain is
``(0, L) x [A, B]`` in ``(offset, slope)``; as for a chain (:mod:`solver.atlas`) the
atlas works in ``(offset, u)``, ``u = 1/s``, where it is the rectangle
``(0, L) x [1/B, 1/A]`` and every boundary between outcomes is a straight line.

Why the lines are straight.  With ``T`` the opening's tangent, ``N`` its inward normal
and ``h = ±1`` the heading, the unfolded path from offset ``t`` is
``R + t*T + lam*(s*N + h*T)``, ``lam >= 0``.  It meets a line whose normal coordinate is
a constant ``c`` at ``lam = c*u``, with tangent coordinate ``t + h*c*u``: linear in
``(t, u)``; and a line whose tangent coordinate is ``c`` at ``lam = h*(c - t)``, with
normal coordinate ``s*h*(c - t)``: ``s`` times a linear form.  Reflections in the
network's axis-parallel walls only change signs and add constants, and the network
engine (:mod:`solver.networks.engine`) compares coordinates of one kind only (a
horizontal distance with a horizontal distance), so every comparison it makes is
``s**m`` times a linear form in ``(t, u)``, which has the sign of the form.  The
engine therefore runs unchanged on the chain atlas's two-parameter numbers
(:class:`~solver.atlas.forms.Form`, which raises
:class:`~solver.atlas.forms.NonLinear` rather than guess, should a comparison ever be of
another shape), and the chain atlas's machinery decomposes the rectangle: cells
(:func:`solver.atlas.cells.discover`), elementary edges with their one-parameter
partitions and vertices decided by the concrete engine
(:func:`solver.atlas.edges.skeleton`).  The atlas's own coordinates are
``(tau, u)`` with ``tau = t / L`` in ``(0, 1)``, so the machinery's unit square is
reused as it is; every point and area is reported in ``(offset, u)``
(``offset = L * tau``, areas times ``L``).

A cell is one branch class of the engine: one outcome, one opening reached, one bounce
count and one itinerary of cells.  From an opening a rational start never answers
``trapped`` (docs/networks.md, "The rational bound"), so an outcome is ``exit`` with the
opening's name, ``returned`` (the opening itself) or ``corner``.  Areas are Lebesgue
``d(offset) du``: cells plus undecided regions sum to ``L * (1/A - 1/B)`` exactly.

The ends ``A`` and ``B`` are rational (a refusal names ``slopes`` otherwise: the
symbolic numbers hold rational coefficients only).  Without acceleration each symbolic
run steps every event, so ``comparisons`` bounds a run (small slopes in long networks
have many events); what it leaves is ``undecided``, never guessed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.atlas.atlas import DEFAULT_CELLS, DEFAULT_COMPARISONS, MAX_CELLS
from solver.atlas.cells import Cell, discover
from solver.atlas.edges import Edge, Vertex, skeleton
from solver.atlas.polygon import Poly, area
from solver.atlas.region import PolygonRegion, SegmentRegion
from solver.engine import Outcome
from solver.errors import InvalidInput, InvalidStart
from solver.networks.engine import NetworkDecision, OpeningStart, run_network
from solver.networks.model import Network
from solver.numbers.exact import to_text
from solver.numbers.parse import parse_rational

__all__ = ["NetworkAtlas", "network_atlas", "network_atlas_json", "outcome_label"]


@dataclass(frozen=True)
class NetworkAtlas:
    """The decomposition (module docstring), in the machinery's ``(tau, u)`` coordinates:
    :meth:`point` maps one to ``(offset, u)``.  ``u_lo = 1/B < u_hi = 1/A``."""

    network: Network
    opening: str
    size: mpq
    heading: str
    slopes: tuple[mpq, mpq]
    u_lo: mpq
    u_hi: mpq
    cells: tuple[Cell, ...]
    edges: tuple[Edge, ...]
    vertices: tuple[Vertex, ...]
    undecided: tuple[Poly, ...]
    areas: dict[str, Any]           # outcome -> exact area in (offset, u); also "undecided"
    by_opening: dict[str, Any]      # opening reached -> exact area in (offset, u)
    budget: dict[str, int]
    reason: str | None
    runs: int

    @property
    def total_area(self) -> Any:
        return self.size * (self.u_hi - self.u_lo)

    @property
    def complete(self) -> bool:
        return not self.undecided

    def point(self, p: tuple[Any, Any]) -> tuple[Any, Any]:
        """``(tau, u)`` as ``(offset, u)``."""
        return self.size * p[0], p[1]

    def area_of(self, poly: Poly) -> Any:
        """A polygon's exact area in ``(offset, u)``."""
        return self.size * area(poly)


def _end(x: object, field: str) -> mpq:
    if isinstance(x, bool) or (not isinstance(x, (str, int)) and type(x) is not type(mpq(0))):
        raise InvalidInput(f"must be a rational number such as '3/2' (got {x!r})", field=field)
    if type(x) is type(mpq(0)):
        return x  # type: ignore[return-value]
    return mpq(parse_rational(x, field=field))


def network_atlas(net: Network, opening: str, heading: str = "up", *,
                  slopes: tuple[object, object], budget: int = DEFAULT_CELLS,
                  comparisons: int = DEFAULT_COMPARISONS) -> NetworkAtlas:
    """The exact atlas of ``(0, L) x [A, B]`` on ``opening`` for rational ``0 < A < B``.

    ``budget`` caps the number of cells and ``comparisons`` the branches of one symbolic
    run; what they leave is ``undecided`` (module docstring).
    """
    if not isinstance(net, Network):
        raise InvalidInput("must be a Network", field="network")
    try:
        size = net.opening(opening).size
    except KeyError:
        raise InvalidStart(f"no opening named {opening!r}", field="start.opening") from None
    if heading not in ("up", "down"):
        raise InvalidInput(f"must be 'up' or 'down' (got {heading!r})", field="start.heading")
    if not isinstance(slopes, (tuple, list)) or len(slopes) != 2:
        raise InvalidInput("must be a pair (A, B)", field="slopes")
    a, b = _end(slopes[0], "slopes[0]"), _end(slopes[1], "slopes[1]")
    if not 0 < a < b:
        raise InvalidInput(f"needs 0 < A < B (got {to_text(a)}, {to_text(b)})", field="slopes")
    for name, v, hi in (("budget", budget, MAX_CELLS), ("comparisons", comparisons, 10**9)):
        if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= hi:
            raise InvalidInput(f"must be an integer in [1, {hi}]", field=name)

    def runner(region: PolygonRegion | SegmentRegion) -> NetworkDecision:
        tau, s = region.forms()
        return run_network(net, OpeningStart(opening, size * tau, s, heading),
                           accelerate=False)

    def decide(pt: tuple[Any, Any]) -> NetworkDecision:
        return run_network(net, OpeningStart(opening, size * pt[0], 1 / pt[1], heading))

    u_lo, u_hi = 1 / b, 1 / a
    found = discover(None, heading, u_lo, u_hi, max_cells=budget, run_budget=comparisons,
                     runner=runner)
    skel = skeleton(None, heading, found.cells, run_budget=comparisons, runner=runner,
                    decide=decide)  # type: ignore[arg-type]
    areas: dict[str, Any] = {}
    by_opening: dict[str, Any] = {}
    for c in found.cells:
        areas[c.outcome.value] = areas.get(c.outcome.value, mpq(0)) + size * c.area
        if c.opening is not None:
            by_opening[c.opening] = by_opening.get(c.opening, mpq(0)) + size * c.area
    if found.undecided:
        areas["undecided"] = sum((size * area(p) for p in found.undecided), mpq(0))
    return NetworkAtlas(net, opening, size, heading, (a, b), u_lo, u_hi, found.cells,
                        skel.edges, skel.vertices, found.undecided, areas, by_opening,
                        {"cells": budget, "comparisons": comparisons}, found.reason,
                        found.runs + skel.runs)


def outcome_label(outcome: Outcome, opening: str | None) -> str:
    """``exit:east``, ``returned:west``, ``corner``: an element's outcome with its opening."""
    return outcome.value if opening is None else f"{outcome.value}:{opening}"


def network_atlas_json(at: NetworkAtlas) -> dict[str, Any]:
    """The atlas as JSON, in ``(offset, u)`` (exact strings; floats beside for reading).

    A cell is ``{"id", "outcome", "opening", "label", "bounces", "itinerary", "vertices",
    "area", "sample"}`` (``itinerary``: the cells of the network visited, 1-based);
    an edge ``{"id", "from", "to", "cells", "pieces"}``, each piece with its outcome and
    opening; a vertex ``{"offset", "u", "s", "outcome", "opening", "bounces"}``.
    ``area`` sums the cells by outcome (and ``undecided``), ``area_by_opening`` by the
    opening reached; ``total`` is ``L * (1/A - 1/B)``.
    """
    def pt(p: tuple[Any, Any]) -> list[str]:
        q = at.point(p)
        return [to_text(q[0]), to_text(q[1])]

    cells = [{"id": c.id, "outcome": c.outcome.value, "opening": c.opening,
              "label": outcome_label(c.outcome, c.opening), "bounces": c.bounces,
              "itinerary": list(c.itinerary), "vertices": [pt(v) for v in c.polygon],
              "vertices_float": [[float(x) for x in at.point(v)] for v in c.polygon],
              "area": to_text(at.area_of(c.polygon)),
              "sample": {"offset": to_text(at.size * c.sample[0]),
                         "slope": to_text(1 / c.sample[1])}}
             for c in at.cells]
    edges = [{"id": e.id, "from": pt(e.p), "to": pt(e.q), "cells": list(e.cells),
              "pieces": [{"from": pt(pc.p), "to": pt(pc.q), "outcome": pc.outcome.value,
                          "opening": pc.opening, "bounces": pc.bounces} for pc in e.pieces]}
             for e in at.edges]
    vertices = [{"offset": to_text(at.size * v.point[0]), "u": to_text(v.point[1]),
                 "s": to_text(1 / v.point[1]), "outcome": v.decision.outcome.value,
                 "opening": getattr(v.decision, "opening", None), "bounces": v.decision.bounces}
                for v in at.vertices]
    return {
        "network": at.network.as_json(), "opening": at.opening, "heading": at.heading,
        "size": to_text(at.size), "slopes": [to_text(at.slopes[0]), to_text(at.slopes[1])],
        "coordinates": "(offset, u) with u = 1/s",
        "measure": "Lebesgue d(offset) du on (0, L) x [1/B, 1/A]",
        "area": {"total": to_text(at.total_area),
                 **{k: to_text(v) for k, v in sorted(at.areas.items())}},
        "area_float": {k: float(v) for k, v in sorted(at.areas.items())},
        "area_by_opening": {k: to_text(v) for k, v in sorted(at.by_opening.items())},
        "complete": at.complete,
        "cells": cells, "edges": edges, "vertices": vertices,
        "undecided": [{"vertices": [pt(v) for v in g], "area": to_text(at.area_of(g))}
                      for g in at.undecided],
        "budget": at.budget, **({"budget_hit": at.reason} if at.reason else {}),
        "runs": at.runs,
    }
