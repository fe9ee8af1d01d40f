"""``POST /v1/network/decide``, ``/v1/network/decide:batch`` and ``/v1/network/render``.

A network spec (docs/networks.md) is what ``pipechain decide`` reads with a ``network``
member: the body is validated by :func:`solver.query.parse_query` (kind ``network``)
before the model, in the in-process lane within ``parse_wall_s``, so a fault is a 422
with the CLI's field and message.  The limits are those of ``/v1/decide``:

* a decision with a rational slope (always decided, docs/networks.md "The rational
  bound") runs in the in-process lane within ``inline_decide_s`` (2 ms of CPU), then, if it needs
  longer, in a decision worker within ``decide_wall_s`` (504 past it); an irrational
  slope, bounded by ``budget`` events, goes to the decision worker at once.  The answer
  is capped (:mod:`service.caps`) and the work stops when the client goes away;
* a batch holds at most ``MAX_BATCH`` specs, has one wall clock (``decide_wall_s``) and
  one size cap (``max_batch_bytes``); a spec past either gets its error in its place;
* a picture is drawn in a worker within the synchronous wall clock (the decision with
  its trace, then :func:`solver.networks.render.network_svg`).

``POST /v1/network/partition`` takes a network spec whose start has no ``offset`` (kind
``network_partition``) and answers :func:`solver.networks.partition.network_partition_json`,
computed in a worker within the synchronous wall clock and cached, as ``/v1/partition``.

``POST /v1/network/orbits`` searches trapped periodic orbits at a rational slope (kind
``network_orbits``, :mod:`solver.networks.orbits`), in a worker within the synchronous
wall clock, as ``/v1/orbits``.

``POST /v1/network/atlas`` (kind ``network_atlas``, :mod:`solver.networks.atlas`) and
``POST /v1/network/prove`` (kind ``network_prove``, :mod:`solver.networks.prove`) answer
as ``pipechain atlas`` and ``pipechain prove`` do on a network spec, in a worker within the
synchronous wall clock, cached.

``POST /v1/network/jobs`` stores and queues a network partition or decision as a job
(``{"kind": "partition" | "decide", "spec", "budget", "trace"}``), or an orbit search
(``{"kind": "orbits"}`` with the body of ``/v1/network/orbits``); it is then read,
cancelled and paged by the routes of ``/v1/jobs/{id}`` like any job, with the same kind.
"""

from __future__ import annotations

import asyncio
from typing import Annotated, Any

from fastapi import APIRouter, Body, Depends, Query, Request
from fastapi.responses import JSONResponse, Response
from pydantic import TypeAdapter

from service.answers import Job, ProofAnswer
from service.caps import batch_overflow, cap_decision, json_size
from service.decisions import clamp_trace, parse_bounded, until_disconnected
from service.errors import ERROR_RESPONSES, ErrorBody
from service.facade import Service
from service.inline import InlineOverrun
from service.limits import E429_DECIDES, E429_QUERIES
from service.models import MAX_BATCH
from service.models_network import (
    NETWORK_ATLAS_EXAMPLE,
    NETWORK_EXAMPLE,
    NETWORK_ORBITS_EXAMPLE,
    NETWORK_PARTITION_EXAMPLE,
    NETWORK_PROVE_EXAMPLE,
    RING_EXAMPLE,
    NetworkAnswer,
    NetworkAtlasAnswer,
    NetworkAtlasRequest,
    NetworkBatchAnswer,
    NetworkHeightsSpecIn,
    NetworkJobRequest,
    NetworkOrbitsRequest,
    NetworkPartitionAnswer,
    NetworkProveRequest,
    NetworkSpecIn,
)
from service.routes import (
    _JOB_LINKS,
    DEFAULT_BUDGET,
    Budget,
    Trace,
    _answer,
    _body,
    _parsed,
    batch_item,
)
from service.tasks import WorkerTask
from solver.answer import answer_json
from solver.budgets import MAX_LIMITS
from solver.errors import InvalidInput
from solver.networks.engine import OpeningStart
from solver.networks.render import RENDER_TRACE
from solver.numbers.algebraic import Algebraic
from solver.numbers.exact import to_text
from solver.query import (
    NetworkAtlasQuery,
    NetworkDecideQuery,
    NetworkOrbitsQuery,
    NetworkPartitionQuery,
    NetworkProveQuery,
)
from solver.spec import json_object

__all__ = ["router"]

router = APIRouter()

_E504: dict[int | str, dict[str, Any]] = {
    504: {"model": ErrorBody, "description": "the wall clock ran out (PIPECHAIN_DECIDE_WALL_S "
                                             "for a decision); lower the budget"}}
_SPEC = TypeAdapter(NetworkSpecIn)


def _rational(query: NetworkDecideQuery) -> bool:
    """Whether the start's slope is rational: then the decision always terminates."""
    start = query.spec.start
    slope = start.slope if isinstance(start, OpeningStart) else start.velocity[0]
    return not isinstance(slope, Algebraic)


def _task(kind: str, query: NetworkDecideQuery, body: object) -> WorkerTask:
    """A worker's task: the body as sent, parsed again there as kind ``network``."""
    params: dict[str, Any] = {"budget": query.events, "trace": query.trace}
    return WorkerTask(kind, {"spec": body, **params}, {"network_spec": body}, params)


async def _decide(service: Service, query: NetworkDecideQuery, body: object, *,
                  wall_s: float | None = None, trace_asked: int | None = None
                  ) -> dict[str, Any]:
    """The capped decision: in the in-process lane if rational and quick, else a worker."""
    answer: dict[str, Any] | None = None
    if _rational(query):
        try:
            answer = await service.inline.run(answer_json, query,
                                              seconds=service.settings.inline_decide_s)
        except InlineOverrun:
            answer = None
    if answer is None:
        answer = await service.compute(_task("decide", query, body), wall_s=wall_s)
    return cap_decision(answer, service.caps, trace_asked=trace_asked,
                        trace_cap=service.settings.http_max_trace)


@router.post("/v1/network/decide", tags=["decide"], summary="Decide one start in a network",
             responses={200: {"model": NetworkAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_DECIDES})
async def network_decide(
    spec: Annotated[NetworkSpecIn, Body(examples=[NETWORK_EXAMPLE, RING_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("network", ("budget", "trace"))],
    budget: Budget = DEFAULT_BUDGET, trace: Trace = None,
) -> JSONResponse:
    """The same JSON as ``pipechain decide`` on a network spec: outcome, the opening
    reached, bounces, the exact point ``at``, the cells visited."""
    query, body, asked = parsed
    answer = await until_disconnected(
        request, _decide(request.app.state.service, query, body, trace_asked=asked))
    return JSONResponse(answer)


@router.post("/v1/network/decide:batch", tags=["decide"],
             summary=f"Decide up to {MAX_BATCH} network specs",
             responses={200: {"model": NetworkBatchAnswer}, **ERROR_RESPONSES, **E429_DECIDES})
async def network_decide_batch(
    specs: Annotated[list[Any], Body(
        max_length=MAX_BATCH, description=f"a JSON array of at most {MAX_BATCH} network "
        "specs (see NetworkSpecIn); each invalid one gets its error in its place",
        examples=[[NETWORK_EXAMPLE, RING_EXAMPLE]])],
    request: Request, budget: Budget = DEFAULT_BUDGET, trace: Trace = None,
) -> JSONResponse:
    """One result per spec, in order: a decision, or ``{"error": {...}}`` in its place."""
    service: Service = request.app.state.service
    options: dict[str, object] = {"budget": budget, "trace": trace}
    asked = clamp_trace(service, options)
    deadline = asyncio.get_running_loop().time() + service.settings.decide_wall_s
    work = asyncio.gather(*(batch_item(service, item, kind="network", spec=_SPEC,
                                       decide=_decide, options=options, asked=asked,
                                       deadline=deadline)
                            for item in specs))
    results = await until_disconnected(request, work)
    limit = service.settings.max_batch_bytes
    size = 0
    out: list[dict[str, Any]] = []
    for n, result in enumerate(results):
        item = result if size + json_size(result) + 1 <= limit else batch_overflow(n, limit)
        size += json_size(item) + 1
        out.append(item)
    return JSONResponse({"results": out})


@router.post("/v1/network/partition", tags=["queries"],
             summary="Partition the offsets of an opening by outcome and opening reached",
             responses={200: {"model": NetworkPartitionAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def network_partition(
    spec: Annotated[NetworkHeightsSpecIn, Body(examples=[NETWORK_PARTITION_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("network_partition", ("budget",))],
    budget: Budget = DEFAULT_BUDGET,
) -> JSONResponse:
    """The same JSON as ``pipechain partition`` on a network spec without ``offset``:
    maximal open intervals of offsets with one outcome and opening, and the points
    between."""
    query, body, _ = parsed
    params: dict[str, Any] = {"budget": query.events}
    task = WorkerTask("partition", {"spec": body, **params}, {"network_spec": body}, params)
    return await _answer(request, task)


@router.post("/v1/network/orbits", tags=["queries"],
             summary="Trapped periodic orbits of a network, by a complete search",
             responses={200: {"model": ProofAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def network_orbits(
    req: Annotated[NetworkOrbitsRequest, Body(examples=[NETWORK_ORBITS_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("network_orbits")],
) -> JSONResponse:
    """The same JSON as ``pipechain orbits`` on a network spec: ``proved`` (every
    candidate start was run, none is trapped with period <= P), ``refuted`` (the shortest
    replayed orbit under ``orbit``, and up to 20 under ``orbits``) or ``unknown`` (the
    budget of engine runs ran out)."""
    query, body, _ = parsed
    assert isinstance(query, NetworkOrbitsQuery)
    return await _answer(request, _orbits_task(query, body))


def _orbits_task(query: NetworkOrbitsQuery, body: dict[str, Any]) -> WorkerTask:
    """The worker task of an orbit search (the route's and the job's: the same search is
    the same stored answer)."""
    params: dict[str, Any] = {"period": query.period, "budget": query.runs}
    return WorkerTask("orbits", {"spec": body["spec"], **params}, query.canonical, params)


@router.post("/v1/network/atlas", tags=["queries"],
             summary="The exact cells of (0, L) x [A, B] in (offset, slope) on an opening",
             responses={200: {"model": NetworkAtlasAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def network_atlas(
    req: Annotated[NetworkAtlasRequest, Body(examples=[NETWORK_ATLAS_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("network_atlas")],
) -> JSONResponse:
    """The same JSON as ``pipechain atlas`` on a network spec: convex cells in
    ``(offset, u)``, ``u = 1/s``, each with its outcome and opening reached, edges and
    vertices; exact areas; ``undecided`` regions past the budget.  In a worker within the
    synchronous wall clock, and cached."""
    query = parsed[0]
    assert isinstance(query, NetworkAtlasQuery)
    params: dict[str, Any] = {"slopes": [to_text(x) for x in query.slopes],
                              "budget": query.budget}
    return await _answer(request, WorkerTask("atlas", {"spec": query.canonical, **params},
                                             query.canonical, params))


@router.post("/v1/network/prove", tags=["queries"],
             summary="For all / some offsets (and slopes) of an opening: outcome in S",
             responses={200: {"model": ProofAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def network_prove(
    req: Annotated[NetworkProveRequest, Body(examples=[NETWORK_PROVE_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("network_prove")],
) -> JSONResponse:
    """The same JSON as ``pipechain prove`` on a network spec: read off the exact
    partition (one slope) or the network atlas (a slope range), no Z3; ``refuted`` /
    ``proved`` with a replayed counterexample or witness, or on the whole partition (a
    rational slope) or atlas (a slope range) with its certificate accepted by the
    independent checker (``bound.certificate``); else ``unknown`` naming the budget that
    ran out or the missing check."""
    query, body, _ = parsed
    assert isinstance(query, NetworkProveQuery)
    params = {k: body[k] for k in ("quantifier", "outcomes", "slope_range", "method", "budget")
              if isinstance(body, dict) and body.get(k) is not None}
    return await _answer(request, WorkerTask("prove", {"spec": body["spec"], **params},
                                             query.canonical, params))


_JOB_KINDS = {"partition": ("network_partition", ("budget",)),
              "decide": ("network", ("budget", "trace")),
              "orbits": ("network_orbits", ())}


async def _parsed_job(request: Request) -> WorkerTask | None:
    """A network job's task, its spec parsed as ``pipechain partition`` / ``decide`` reads
    it (fields under ``spec``); None for pydantic to report an unknown kind."""
    body = await _body(request)
    kind = body.get("kind") if isinstance(body, dict) else None
    if not isinstance(kind, str) or kind not in _JOB_KINDS:
        return None
    parse_kind, names = _JOB_KINDS[kind]
    service = request.app.state.service
    if kind == "orbits":
        # the body is the orbits route's (spec, period, budget), as /v1/jobs takes a chain's
        rest = {k: v for k, v in body.items() if k != "kind"}
        orbits = await parse_bounded(service, rest, kind=parse_kind)
        assert isinstance(orbits, NetworkOrbitsQuery)
        return _orbits_task(orbits, rest)
    m = json_object(body, "", {"kind", "spec", *names})
    if "spec" not in m:
        raise InvalidInput("is required", field="spec")
    query = await parse_bounded(service, m["spec"], kind=parse_kind,
                                options={n: m.get(n) for n in names}, where="spec")
    if isinstance(query, NetworkDecideQuery):
        return _task("decide", query, m["spec"])
    assert isinstance(query, NetworkPartitionQuery)
    params: dict[str, Any] = {"budget": query.events}
    return WorkerTask("partition", {"spec": m["spec"], **params}, {"network_spec": m["spec"]},
                      params)


@router.post("/v1/network/jobs", tags=["jobs"], status_code=202,
             summary="Run a network partition, decision or orbit search as a job",
             responses={202: {"model": Job, "description": "queued (or already running)",
                              "links": _JOB_LINKS},
                        200: {"model": Job, "description": "already done: served from the "
                                                           "store", "links": _JOB_LINKS},
                        **ERROR_RESPONSES})
async def submit_network_job(job: Annotated[NetworkJobRequest, Body()], request: Request,
                             task: Annotated[WorkerTask | None, Depends(_parsed_job)]
                             ) -> JSONResponse:
    """Stored and queued as ``POST /v1/jobs`` stores a chain's; the same spec and options
    are the same job.  ``GET /v1/jobs/{id}`` gives its status and result."""
    assert task is not None  # a body with an unknown kind fails the model first
    service: Service = request.app.state.service
    client = request.client.host if request.client is not None else ""
    record, _ = await service.runner.submit(task, client=client)
    answer = record.as_json()
    if record.token is not None:  # only to the submitter that (re)queued it
        answer["token"] = record.token
    return JSONResponse(answer, status_code=200 if record.status == "done" else 202,
                        headers={"Location": f"/v1/jobs/{record.id}"})


RenderTrace = Annotated[int, Query(ge=0, le=MAX_LIMITS.trace,
                                   description="the bounce points drawn")]


@router.post("/v1/network/render", tags=["decide"], summary="An SVG picture of a network spec",
             response_class=Response,
             responses={200: {"content": {"image/svg+xml": {"schema": {"type": "string"}}},
                              "description": "the network, its openings and corners, and the "
                                             "path from the start"},
                        **ERROR_RESPONSES, **_E504, **E429_QUERIES})
async def network_render(
    spec: Annotated[NetworkSpecIn, Body(examples=[NETWORK_EXAMPLE, RING_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("network", ("budget", "trace"))],
    budget: Budget = DEFAULT_BUDGET, trace: RenderTrace = RENDER_TRACE,
) -> Response:
    """Drawn by :func:`solver.networks.render.network_svg` from the exact decision, in a
    worker."""
    query, body, _ = parsed
    if "trace" not in request.query_params:  # the picture's default, not the decision's
        query = NetworkDecideQuery(query.spec, query.events, RENDER_TRACE)
    service: Service = request.app.state.service
    result = await until_disconnected(request, service.compute(_task("render", query, body)))
    return Response(result["svg"], media_type="image/svg+xml")
