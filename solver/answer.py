"""Every answer's JSON, in one place: the builders the CLI and the service both call.

This is the pure builder (it knows nothing of HTTP); :mod:`service.answers` only documents
the same JSON for the OpenAPI schema and adds no member.  So ``pipechain decide`` and
``POST /v1/decide`` print the same bytes for the same spec.

* :func:`answer_json`: the JSON answer to a parsed query (:func:`solver.query.parse_query`)
  of kind decide, partition, render, prove, orbits, atlas or guarantee: it runs the solver
  and builds the JSON (an atlas is :func:`solver.atlas.atlas_json`, a guarantee
  :func:`solver.atlas.guarantee_json`; a rational entrance decision without a trace is
  :func:`solver.engine.pieces.decide`'s, the engine's answer read off a piece of heights
  already walked where it can be);
* :func:`decision_json`, :func:`partition_json`, :func:`proof_json`: one result each;
* :func:`escape_map` and :func:`map_json`: the columns of a sampled escape map and its
  summary; :func:`atlas_map`: the exact escape map of an atlas query, drawn from its cells
  (:func:`solver.render_atlas.atlas_svg`), and its summary;
* :func:`error_json`: ``{"error": {"type", "field", "message"}}`` of a :class:`PipeError`.

``partition_json`` is still defined in :mod:`solver.partition` (another room is adding
certificates there); it is re-exported here, and callers use this module.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from solver.engine import DEFAULT_BUDGET, Decision, EntranceStart, pieces, run
from solver.engine.blocks import itinerary_members
from solver.engine.scaled import scalable
from solver.errors import PipeError
from solver.numbers.exact import Number, to_text
from solver.partition import Partition, partition, partition_json
from solver.query import DecideQuery

if TYPE_CHECKING:
    from gmpy2 import mpq

    from solver.query import AtlasQuery, MapQuery, Query
    from solver.smt.queries import ProofResult

__all__ = ["answer_json", "atlas_map", "decision_json", "error_json", "escape_map", "map_json",
           "partition_json", "point_json", "proof_json"]


def point_json(p: tuple[Number, Number]) -> list[str]:
    return [to_text(p[0]), to_text(p[1])]


def decision_json(d: Decision) -> dict[str, Any]:
    """``{"outcome", "bounces", "at", "at_float", "crossings", "itinerary", ...}``.

    ``itinerary`` is the plain list of legs.  When it is long (more than
    ``solver.engine.itinerary.FLAT_ITINERARY_MAX`` legs, from any engine: see
    :func:`solver.engine.blocks.itinerary_members`), ``itinerary`` is null and ``itinerary_runs``
    (``[[items, repetitions, shift], ...]``, an item a leg ``[segment, direction]`` or a
    nested run of the same shape; expanded and concatenated in order, docs/model.md)
    with ``itinerary_length`` (the plain list's length) take its place, and with
    ``itinerary_rules`` when shared blocks make it smaller (:mod:`solver.engine.blocks`:
    a rule table, an item ``{"rule": i, "shift": s}`` standing for rule ``i``'s legs moved
    by ``s``).
    A decision in a chain with circular joints has its own members (docs/joints.md).
    """
    if not isinstance(d, Decision):  # only then load the joints engine (balls, FLINT)
        from solver.joints import joint_decision_json

        return joint_decision_json(d)
    out: dict[str, Any] = {
        "outcome": d.outcome.value,
        "bounces": d.bounces,
        "at": point_json(d.at) if d.at is not None else None,
        "at_float": [float(d.at[0]), float(d.at[1])] if d.at is not None else None,
        "crossings": d.crossings,
        **itinerary_members(d.itinerary),
    }
    if d.period is not None:
        out["period"] = d.period
    if d.budget is not None:
        out["budget"] = d.budget
    if d.trace is not None:
        out["trace"] = [point_json(p) for p in d.trace]
    return out


def proof_json(r: ProofResult) -> dict[str, Any]:
    """``{"verdict", "reason", "scope", "smtlib", "solver", "steps", "bound"}`` and the
    replayed evidence under its name (``r.evidence``): ``counterexample`` (refuted),
    ``witness`` (an ``exists`` proved) or ``orbit`` (refutes "no trapped orbit")."""
    out: dict[str, Any] = {"verdict": r.verdict.value, "reason": r.reason, "scope": r.scope,
                           "smtlib": r.smtlib, "solver": r.solver,
                           "steps": r.steps, "bound": r.bound}
    if "method" in r.solver:
        out["method"] = r.solver["method"]
    if r.counterexample is not None:
        out[r.evidence] = r.counterexample
    return out


def error_json(exc: PipeError) -> dict[str, Any]:
    """``{"error": exc.as_dict()}``, the one shape of an error, on a CLI line or over HTTP."""
    return {"error": exc.as_dict()}


def escape_map(query: MapQuery) -> list[tuple[mpq, Partition]]:
    """One exact partition per slope of the grid: the columns of the escape map."""
    return [(s, partition(query.chain, s, query.heading)) for s in query.slopes]


def map_json(written: str, columns: list[tuple[mpq, Partition]]) -> dict[str, Any]:
    """``{"written", "columns", "mean_exit_share"}``: what ``pipechain map`` prints."""
    share = [float(p.measure.get("exit", 0)) for _, p in columns]
    return {"written": written, "columns": len(columns),
            "mean_exit_share": sum(share) / len(share)}


def atlas_map(query: AtlasQuery) -> dict[str, Any]:
    """The exact escape map: ``{"svg", "cells", "complete", "area", "exit_slopes"}``.

    The SVG has one polygon per cell of the atlas and marks the slopes that guarantee
    escape; the other members summarise it (what ``pipechain map --slopes A:B`` prints)."""
    from solver.atlas import atlas
    from solver.atlas.answers import slope_interval_json
    from solver.atlas.guarantee import guarantee_of
    from solver.render_atlas import atlas_svg

    at = atlas(query.chain, query.heading, slopes=query.slopes, budget=query.budget)
    g = guarantee_of(at)
    title = (f"lengths {', '.join(to_text(x) for x in query.chain.lengths)}; heading "
             f"{query.heading}; {len(at.cells)} cells")
    return {"svg": atlas_svg(at, g, title=title), "cells": len(at.cells),
            "complete": at.complete,
            "area": {"total": to_text(at.total_area),
                     **{k: to_text(v) for k, v in sorted(at.areas.items())}},
            "exit_slopes": [slope_interval_json(iv) for iv in g.sets["exit"]]}


def answer_json(query: Query) -> dict[str, Any]:
    """Run a parsed query and return its JSON answer (a render is ``{"svg": text}``)."""
    if type(query) is DecideQuery:
        assert query.spec.start is not None
        if query.spec.joints is not None:
            from solver.decide import decide

            return decision_json(decide(query.spec, budget=query.crossings,
                                        trace=query.trace))
        start = query.spec.start
        if query.trace is None and type(start) is EntranceStart and \
                scalable(start.y0, start.slope):
            # a rational entrance start: read off a piece of heights already walked
            return decision_json(pieces.decide(query.spec.chain, start,
                                               budget=query.crossings))
        return decision_json(run(query.spec.chain, start, budget=query.crossings,
                                 trace_cap=query.trace))
    from solver import query as q

    if isinstance(query, q.NetworkDecideQuery):
        from solver.networks import run_network
        from solver.networks.answer import network_decision_json

        return network_decision_json(run_network(query.spec.network, query.spec.start,
                                                 budget=query.events, trace_cap=query.trace))
    if isinstance(query, q.NetworkOrbitsQuery):
        from solver.networks.orbits import network_orbits

        return network_orbits(query.spec.network, query.spec.slope, query.period,
                              budget=query.runs,
                              spec_json=query.canonical["network"]).as_json()
    if isinstance(query, q.NetworkPartitionQuery):
        from solver.networks.partition import network_partition, network_partition_json

        spec = query.spec
        return network_partition_json(network_partition(
            spec.network, spec.opening, spec.slope, spec.heading, budget=query.events))
    if isinstance(query, q.NetworkAtlasQuery):
        from solver.networks.atlas import network_atlas, network_atlas_json

        spec = query.spec
        return network_atlas_json(network_atlas(spec.network, spec.opening, spec.heading,
                                                slopes=query.slopes, budget=query.budget))
    if isinstance(query, q.NetworkProveQuery):
        from solver.networks.prove import network_prove

        return proof_json(network_prove(
            query.network, query.opening, query.heading, list(query.outcomes),
            quantifier=query.quantifier, slope=query.slope, slope_range=query.slope_range,
            cells=query.cells, budget=query.events))
    if isinstance(query, q.PartitionQuery):
        from solver.certified import partition_answer

        spec = query.spec
        return partition_answer(spec.chain, spec.slope, spec.heading,
                                partition(spec.chain, spec.slope, spec.heading,
                                          budget=query.crossings))
    if isinstance(query, q.RenderQuery):
        from solver.render import spec_svg

        return {"svg": spec_svg(query.spec)}
    if isinstance(query, q.AtlasQuery):
        from solver.atlas import atlas, atlas_json, guarantee_json
        from solver.atlas.guarantee import guarantee_of

        at = atlas(query.chain, query.heading, slopes=query.slopes, budget=query.budget)
        if isinstance(query, q.GuaranteeQuery):
            return guarantee_json(guarantee_of(at))
        return atlas_json(at)
    from solver.smt import find_orbits, prove

    if isinstance(query, q.ProveQuery) and query.slope_range is None:
        from solver.certified import fixed_slope_prove_answer

        assert query.slope is not None
        return fixed_slope_prove_answer(query.chain, query.slope, query.heading,
                                        list(query.outcomes), quantifier=query.quantifier,
                                        budgets=query.budgets, crossings=DEFAULT_BUDGET)
    if isinstance(query, q.ProveQuery):
        return proof_json(prove(query.chain, query.slope, query.heading, list(query.outcomes),
                                quantifier=query.quantifier, slope_range=query.slope_range,
                                steps=query.steps, limits=query.budgets, method=query.method,
                                cells=query.cells))
    if isinstance(query, q.OrbitsQuery):
        return proof_json(find_orbits(query.spec.chain, query.spec.slope, query.period,
                                      limits=query.budgets))
    raise TypeError(f"{type(query).__name__} has no JSON answer (it draws a picture or "
                    "sweeps: see escape_map)")
