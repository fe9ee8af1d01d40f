"""The HTTP routes: each translates a request to solver calls (:mod:`service.tasks`) and back.

Every body is validated once, by :func:`solver.query.parse_query` (the CLI's parser too),
in a dependency that runs before FastAPI checks the body against its model; so a fault has
the same field and message over HTTP as on the command line.

Where each call runs:

* every body is parsed in the server's in-process lane within ``parse_wall_s``
  (:func:`service.decisions.parse_bounded`; a 422 naming the limit past it);
* ``/v1/decide`` and ``/v1/decide:batch``: a rational slope is decided on the event loop
  within ``loop_call_s`` (or, the loop being calm, in the in-process lane within
  ``inline_decide_s``), then, if it needs longer, in a decision worker (its own pool)
  within ``decide_wall_s``; an irrational slope goes to the decision worker at once.
  Answers are capped (:mod:`service.caps`), and the work stops when the client goes away.
  A batch has one wall clock (``decide_wall_s``) and one size cap (``max_batch_bytes``):
  a spec past either gets an error in its place that names it.
* ``/v1/partition``, ``/v1/prove``, ``/v1/orbits``: a worker, within the synchronous wall
  clock (504 past it); the answer is stored, and a repeated query is served from the store.
* ``/v1/render``: a worker (the picture may need a partition), not stored.
* ``/v1/claims/{id}``: the claim's check runs once in a worker; its result is stored.
* ``/v1/jobs``: prove, orbits, partition, atlas and guarantee, run by the job runner with
  the jobs' wall clock.
"""

from __future__ import annotations

import asyncio
import re
from typing import Annotated, Any

from fastapi import APIRouter, Body, Depends, Header, Path, Query, Request
from fastapi.responses import PlainTextResponse, Response
from pydantic import TypeAdapter, ValidationError
from starlette.concurrency import run_in_threadpool

from service.answers import (
    BatchAnswer,
    ClaimList,
    DecisionAnswer,
    Health,
    Job,
    PartitionAnswer,
    ProofAnswer,
)
from service.caps import batch_overflow, json_size
from service.claims import EXAMPLE_SLUGS, resolve, slug
from service.decisions import (
    OVERRAN,
    clamp_trace,
    decide_bounded,
    loop_decision,
    parse_bounded,
    until_disconnected,
)
from service.errors import (
    ERROR_RESPONSES,
    DeadlineExceeded,
    ErrorBody,
    NotFound,
    StoreUnavailable,
    from_validation,
)
from service.exactjson import ExactRoute
from service.facade import Service
from service.inline import LOOP_COUNTS, NOT_ON_LOOP
from service.limits import E429_DECIDES, E429_QUERIES
from service.models import (
    FIVE_SEGMENTS,
    JOB_KINDS,
    MAX_BATCH,
    PARTITION_EXAMPLE,
    SPEC_EXAMPLE,
    HeightsSpecIn,
    OrbitsRequest,
    ProveRequest,
    RenderSpecIn,
    SpecIn,
)
from service.models_atlas import JobRequest
from service.quick import QUICK_COUNTS
from service.responses import JSONResponse
from service.tasks import (
    WorkerTask,
    atlas_task,
    claim_task,
    decide_task,
    orbits_task,
    partition_task,
    prove_task,
    render_task,
    versions,
)
from solver.answer import error_json
from solver.budgets import DEFAULT_LIMITS, MAX_LIMITS
from solver.engine import pieces
from solver.errors import InvalidInput, PipeError
from solver.jsonexact import exact_number
from solver.query import (
    AtlasQuery,
    DecideQuery,
    OrbitsQuery,
    PartitionQuery,
    ProveQuery,
)
from solver.query import Query as ParsedQuery
from solver.spec import json_object

__all__ = ["router"]

router = APIRouter(route_class=ExactRoute)

_Responses = dict[int | str, dict[str, Any]]
_E404: _Responses = {404: {"model": ErrorBody,
                           "description": "no such job or claim (the message says which)"}}
_E504: _Responses = {504: {"model": ErrorBody,
                           "description": "the synchronous wall clock ran out; the worker was "
                                          "killed"}}
_E422: _Responses = {422: ERROR_RESPONSES[422]}
_E403: _Responses = {403: {"model": ErrorBody,
                           "description": "no token, or not the job's (X-Pipechain-Token)"}}

# OpenAPI links: a client (and schemathesis's stateful phase) follows a job from its POST,
# and a claim from the catalogue
_JOB = {"job_id": "$response.body#/id"}
_JOB_LINKS = {"GetJob": {"operationId": "get_job", "parameters": _JOB,
                         "description": "the job's status and result"},
              "CancelJob": {"operationId": "cancel_job",
                            "parameters": {**_JOB,
                                           "header.X-Pipechain-Token": "$response.body#/token"},
                            "description": "cancel the job, with the token of its POST"},
              "GetJobQuery": {"operationId": "get_job_query", "parameters": _JOB,
                              "description": "the job's SMT-LIB2 query (404 for a partition, "
                                             "or before Z3 was given it)"}}
_CLAIM_LINKS = {"GetClaim": {"operationId": "get_claim",
                             "parameters": {"claim_id": "$response.body#/claims/0/slug"},
                             "description": "a claim of the list, by its slug"}}

Budget = Annotated[int, Query(ge=1, le=MAX_LIMITS.crossings,
                              description="exact engine steps allowed for an irrational slope "
                                          "(docs/model.md, \"The budget\")")]
Trace = Annotated[int | None, Query(ge=0, le=MAX_LIMITS.trace,
                                    description="record up to this many bounce points")]
DEFAULT_BUDGET = DEFAULT_LIMITS.crossings
JobId = Annotated[str, Path(pattern=r"^[0-9a-f]{64}$", description="the job's random id",
                            examples=["0" * 64])]

_SPEC = TypeAdapter(SpecIn)


def _service(request: Request) -> Service:
    service: Service = request.app.state.service
    return service


# -- the edge: every body goes through solver.query.parse_query first ----------------------
#
# The dependencies below run before FastAPI validates the body against the models, so a
# fault gets parse_query's field and message, the same as on the CLI.  The models then only
# add the HTTP caps that parse_query does not know (MAX_SEGMENTS, the number-text
# patterns) and give the OpenAPI schema.

async def _body(request: Request) -> Any:
    """The request's JSON body (FastAPI has already parsed it; a bad one never gets here)."""
    try:
        return await request.json()
    except ValueError:
        return None


_DECIMAL = re.compile(r"-?[0-9]+(?:\.[0-9]+)?")


def _options(request: Request, names: tuple[str, ...]) -> dict[str, object]:
    """The query-string options, as exact numbers where they are decimals (``5`` and ``5.0``
    are the integer 5, as FastAPI reads them too; parse_query checks)."""
    out: dict[str, object] = {}
    for name in names:
        text = request.query_params.get(name)
        if text is not None:
            out[name] = exact_number(text) if _DECIMAL.fullmatch(text) else text
    return out


def _parsed(kind: str, options: tuple[str, ...] = ()) -> Any:
    async def parse(request: Request) -> tuple[ParsedQuery, Any, int | None] | None:
        body = await _body(request)
        if body is None:
            return None  # no body: the model reports "a JSON body is required"
        service = _service(request)
        given = _options(request, options)
        asked = clamp_trace(service, given) if "trace" in options else None
        query = await parse_bounded(service, body, kind=kind, options=given)
        return query, body, asked
    return Depends(parse)


async def _parsed_job(request: Request) -> tuple[ParsedQuery, Any] | None:
    """A job body's query (its ``kind`` says which), or None for pydantic to report."""
    body = await _body(request)
    kind = body.get("kind") if isinstance(body, dict) else None
    if not isinstance(kind, str) or kind not in JOB_KINDS:
        return None
    service = _service(request)
    rest = {k: v for k, v in body.items() if k != "kind"}
    if kind not in ("partition", "decide"):   # an atlas_map job parses as its atlas
        return await parse_bounded(service, rest, kind=kind.removesuffix("_map")), rest
    names = ("budget",) if kind == "partition" else ("budget", "trace")
    m = json_object(rest, "", {"spec", *names})
    if "spec" not in m:
        raise InvalidInput("is required", field="spec")
    query = await parse_bounded(service, m["spec"], kind=kind,
                                options={n: m.get(n) for n in names}, where="spec")
    return query, m["spec"]


@router.post("/v1/decide", tags=["decide"], summary="Decide one spec",
             responses={200: {"model": DecisionAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_DECIDES})
async def decide_one(spec: Annotated[SpecIn, Body(examples=[FIVE_SEGMENTS])], request: Request,
                     parsed: Annotated[Any, _parsed("decide", ("budget", "trace"))],
                     budget: Budget = DEFAULT_BUDGET, trace: Trace = None) -> JSONResponse:
    """The same JSON as ``pipechain decide``: outcome, bounces, the exact point ``at``."""
    query, body, asked = parsed
    service = _service(request)
    first = loop_decision(service, query, trace_asked=asked)  # no task, no thread hop
    if first is not OVERRAN and first is not NOT_ON_LOOP:
        return JSONResponse(first)
    answer = await until_disconnected(
        request, decide_bounded(service, query, body, trace_asked=asked, on_loop_was=first))
    return JSONResponse(answer)


async def batch_item(service: Service, item: Any, *, kind: str, spec: TypeAdapter[Any],
                     decide: Any, options: dict[str, object], asked: int | None,
                     deadline: float) -> dict[str, Any]:
    """One spec of a batch (chains here, networks in routes_network): its capped decision
    by ``decide``, or its error in its place, within what is left of the batch's clock."""
    loop = asyncio.get_running_loop()
    wall = service.settings.decide_wall_s
    try:
        query = await parse_bounded(service, item, kind=kind, options=dict(options))
        spec.validate_python(item)
        left = deadline - loop.time()
        if left <= 0:
            raise DeadlineExceeded(f"the batch's wall clock of {wall:g} s "
                                   "(PIPECHAIN_DECIDE_WALL_S) ran out before this spec")
        answer: dict[str, Any] = await asyncio.wait_for(
            decide(service, query, item, wall_s=left, trace_asked=asked), left + 1.0)
        return answer
    except ValidationError as exc:
        return error_json(from_validation(exc.errors()))
    except PipeError as exc:
        return error_json(exc)
    except TimeoutError:
        return error_json(DeadlineExceeded(
            f"the batch's wall clock of {wall:g} s (PIPECHAIN_DECIDE_WALL_S) ran out"))


@router.post("/v1/decide:batch", tags=["decide"], summary=f"Decide up to {MAX_BATCH} specs",
             responses={200: {"model": BatchAnswer}, **ERROR_RESPONSES, **E429_DECIDES})
async def decide_batch(
    specs: Annotated[list[Any], Body(
        max_length=MAX_BATCH, description=f"a JSON array of at most {MAX_BATCH} specs (see "
        "Spec); each invalid one gets its error in its place", examples=[[FIVE_SEGMENTS]])],
    request: Request, budget: Budget = DEFAULT_BUDGET, trace: Trace = None,
) -> JSONResponse:
    """One result per spec, in order: a decision, or ``{"error": {...}}`` in its place."""
    service = _service(request)
    options: dict[str, object] = {"budget": budget, "trace": trace}
    asked = clamp_trace(service, options)
    deadline = asyncio.get_running_loop().time() + service.settings.decide_wall_s
    work = asyncio.gather(*(batch_item(service, item, kind="decide", spec=_SPEC,
                                       decide=decide_bounded, options=options, asked=asked,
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


async def _answer(request: Request, task: WorkerTask) -> JSONResponse:
    result, cached = await until_disconnected(request, _service(request).answer(task))
    return JSONResponse(result, headers={"X-Pipechain-Cache": "hit" if cached else "miss"})


@router.post("/v1/partition", tags=["queries"], summary="Partition all entry heights by outcome",
             responses={200: {"model": PartitionAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def partition_heights(
    spec: Annotated[HeightsSpecIn, Body(examples=[PARTITION_EXAMPLE])],
    request: Request, parsed: Annotated[Any, _parsed("partition", ("budget",))],
    budget: Budget = DEFAULT_BUDGET,
) -> JSONResponse:
    """Maximal open intervals of ``y0`` with one outcome, and the points between (no y0)."""
    return await _answer(request, partition_task(*parsed[:2]))


@router.post("/v1/prove", tags=["queries"], summary="Z3: for all / there exists an entry height",
             responses={200: {"model": ProofAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def prove_claim(req: ProveRequest, request: Request,
                      parsed: Annotated[Any, _parsed("prove")]) -> JSONResponse:
    """``proved`` / ``refuted`` with a replayed witness, or ``unknown`` with the reason."""
    return await _answer(request, prove_task(*parsed[:2]))


@router.post("/v1/orbits", tags=["queries"], summary="Z3: trapped periodic orbits",
             responses={200: {"model": ProofAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def find_orbits(req: OrbitsRequest, request: Request,
                      parsed: Annotated[Any, _parsed("orbits")]) -> JSONResponse:
    """Decides "no trapped orbit of period <= P": ``proved`` (none, by a complete search),
    ``refuted`` (a replayed orbit, under ``orbit``), or ``unknown``."""
    return await _answer(request, orbits_task(*parsed[:2]))


@router.post("/v1/render", tags=["decide"], summary="An SVG picture of a spec",
             response_class=Response,
             responses={200: {"content": {"image/svg+xml": {"schema": {"type": "string"}}},
                              "description": "the pipe and the trajectory (with y0), or the "
                                             "partition strip of all heights (without)"},
                        **ERROR_RESPONSES, **_E504, **E429_QUERIES})
async def render(spec: Annotated[RenderSpecIn, Body(examples=[SPEC_EXAMPLE, PARTITION_EXAMPLE])],
                 request: Request,
                 parsed: Annotated[Any, _parsed("render")]) -> Response:
    """Drawn by the solver's renderer (:func:`solver.render.spec_svg`), in a worker."""
    task = render_task(*parsed[:2])
    result = await until_disconnected(request, _service(request).compute(task))
    return Response(result["svg"], media_type="image/svg+xml")


def _job_task(query: ParsedQuery, body: Any, *, picture: bool = False) -> WorkerTask:
    if isinstance(query, DecideQuery):
        return decide_task(query, body)
    if isinstance(query, AtlasQuery):  # a GuaranteeQuery too; with picture, its map
        return atlas_task(query, picture=picture)
    if isinstance(query, PartitionQuery):
        return partition_task(query, body)
    if isinstance(query, OrbitsQuery):
        return orbits_task(query, body)
    assert isinstance(query, ProveQuery)
    return prove_task(query, body)


_LOCATION = {"Location": {"description": "the job's URL", "schema": {"type": "string"}}}


@router.post("/v1/jobs", tags=["jobs"], summary="Run a query as a job", status_code=202,
             responses={202: {"model": Job, "description": "queued (or already running)",
                              "headers": _LOCATION, "links": _JOB_LINKS},
                        200: {"model": Job, "description": "already done: served from the "
                                                           "store", "headers": _LOCATION,
                              "links": _JOB_LINKS},
                        **ERROR_RESPONSES,
                        429: {"model": ErrorBody, "description": "this client has as many "
                              "queued or running jobs as it may (PIPECHAIN_CLIENT_JOBS)"},
                        507: {"model": ErrorBody, "description": "the job store is at its "
                              "byte cap (PIPECHAIN_STORE_MAX_BYTES)"}})
async def submit_job(job: Annotated[JobRequest, Body()], request: Request,
                     parsed: Annotated[tuple[Any, Any] | None, Depends(_parsed_job)]
                     ) -> JSONResponse:
    """Store and queue a prove, orbits, partition, atlas or guarantee query, or an exact
    escape map (``atlas_map``); the same query is the same job."""
    service = _service(request)
    assert parsed is not None  # a body with an unknown kind fails the model first
    task = _job_task(*parsed, picture=job.kind == "atlas_map")
    client = request.client.host if request.client is not None else ""
    record, _ = await service.runner.submit(task, client=client)
    status = 200 if record.status == "done" else 202
    body = record.as_json()
    if record.token is not None:  # only to the submitter that (re)queued it
        body["token"] = record.token
    return JSONResponse(body, status_code=status,
                        headers={"Location": f"/v1/jobs/{record.id}"})


async def _job(request: Request, job_id: str) -> Any:
    record = await asyncio.to_thread(_service(request).store.get, job_id)
    if record is None:
        raise NotFound(f"no job {job_id} in this server's store", field="job_id")
    return record


@router.get("/v1/jobs/{job_id}", tags=["jobs"], summary="A job's status and result",
            operation_id="get_job",
            responses={200: {"model": Job}, **_E404, **_E422})
async def get_job(job_id: JobId, request: Request) -> JSONResponse:
    """Status (queued, running, done, failed, cancelled), and the result or the error."""
    return JSONResponse((await _job(request, job_id)).as_json())


@router.get("/v1/jobs/{job_id}/query.smt2", tags=["jobs"], summary="A job's SMT-LIB2 query",
            operation_id="get_job_query",
            response_class=Response,
            responses={200: {"content": {"text/plain": {"schema": {"type": "string"}}},
                             "description": "the last query Z3 was given, as SMT-LIB2"},
                       **_E404, **_E422})
async def get_job_query(job_id: JobId, request: Request) -> PlainTextResponse:
    """The query text; 404 for a partition (no Z3) or before Z3 has been given the query."""
    record = await _job(request, job_id)
    if record.kind == "partition":
        raise NotFound("a partition job has no SMT query", field="job_id")
    if not record.smtlib:
        raise NotFound(f"the job is {record.status} and has no query text (the text exists "
                       "once the solver built its final query)", field="job_id")
    return PlainTextResponse(record.smtlib)


_RANGE = re.compile(r"bytes=(\d*)-(\d*)")


def _byte_range(header: str, total: int) -> tuple[int, int] | None:
    """The one range ``bytes=a-b`` / ``a-`` / ``-n`` of ``header`` as [start, end) within
    ``total`` bytes; None if it is not satisfiable (several ranges are not served)."""
    m = _RANGE.fullmatch(header.strip())
    if m is None or m.group(1) == m.group(2) == "":
        return None
    if m.group(1) == "":
        n = int(m.group(2))
        return (max(total - n, 0), total) if n > 0 and total > 0 else None
    start = int(m.group(1))
    end = total if m.group(2) == "" else min(int(m.group(2)) + 1, total)
    return (start, end) if start < end else None


@router.get("/v1/jobs/{job_id}/result", tags=["jobs"], summary="A job's result, by range or page",
            operation_id="get_job_result", response_class=Response,
            responses={200: {"content": {"application/json": {"schema": {"type": "object"}}},
                             "description": "the whole result's JSON, or one page of its bytes "
                                            "(page=N: X-Pipechain-Page, X-Pipechain-Pages)"},
                       206: {"description": "the bytes of the Range asked for (Content-Range)"},
                       416: {"description": "the range or page is past the result's end"},
                       **_E404, **_E422})
async def get_job_result(job_id: JobId, request: Request, page: Annotated[int | None, Query(
        ge=0, le=1 << 30, description="a page of PIPECHAIN_RESULT_PAGE_BYTES bytes of the "
                                      "result's JSON, from 0")] = None) -> Response:
    """The stored result's JSON bytes (stored compressed): whole, by a ``Range: bytes=a-b``
    header (206), or by ``page``; the pages, concatenated, are the JSON."""
    found = await asyncio.to_thread(_service(request).store.result_json, job_id)
    if found is None:
        raise NotFound(f"no job {job_id} in this server's store", field="job_id")
    status, data = found
    if data is None:
        raise NotFound(f"the job is {status} and has no result", field="job_id")
    total = len(data)
    headers = {"Accept-Ranges": "bytes"}
    if page is not None:
        size = _service(request).settings.result_page_bytes
        pages = max(1, -(-total // size))
        headers |= {"X-Pipechain-Page": str(page), "X-Pipechain-Pages": str(pages)}
        if page >= pages:
            return Response(status_code=416, headers=headers)
        return Response(data[page * size:(page + 1) * size], media_type="application/json",
                        headers=headers)
    asked = request.headers.get("range")
    if asked is None:
        return Response(data, media_type="application/json", headers=headers)
    span = _byte_range(asked, total)
    if span is None:
        return Response(status_code=416, headers={**headers,
                                                  "Content-Range": f"bytes */{total}"})
    start, end = span
    return Response(data[start:end], status_code=206, media_type="application/json",
                    headers={**headers, "Content-Range": f"bytes {start}-{end - 1}/{total}"})


@router.delete("/v1/jobs/{job_id}", tags=["jobs"], summary="Cancel a job",
               operation_id="cancel_job",
               responses={200: {"model": Job}, **_E403, **_E404, **_E422})
async def cancel_job(job_id: JobId, request: Request,
                     token: Annotated[str | None, Header(
                         alias="X-Pipechain-Token", max_length=200,
                         description="the token returned when the job was submitted")] = None
                     ) -> JSONResponse:
    """Cancel a queued or running job (its worker is killed); an ended job is left as it is."""
    await _job(request, job_id)
    record = await _service(request).runner.cancel(job_id, token)
    assert record is not None
    return JSONResponse(record.as_json())


def _catalogue() -> list[dict[str, Any]]:
    from proofs_check import api

    return api.list_claims()


@router.get("/v1/claims", tags=["claims"], summary="The paper's claims",
            responses={200: {"model": ClaimList, "links": _CLAIM_LINKS}, **_E422,
                       500: ERROR_RESPONSES[500]})
async def list_claims(request: Request) -> JSONResponse:
    """The proofs_check catalogue; ``verdict`` is the stored result's, once it was computed."""
    service = _service(request)
    claims = await run_in_threadpool(_catalogue)
    for claim in claims:
        claim["slug"] = slug(str(claim.get("id")))
        record = await asyncio.to_thread(service.store.cached,
                                         claim_task(str(claim.get("id"))).key())
        if record is not None and record.result is not None and "verdict" in record.result:
            claim["verdict"] = record.result["verdict"]
    return JSONResponse({"claims": claims})


@router.get("/v1/claims/{claim_id}", tags=["claims"], summary="One claim and its result",
            operation_id="get_claim",
            responses={200: {"content": {"application/json": {"schema": {"type": "object"}}},
                             "description": "the claim and its result (computed once, in a "
                                            "worker, then served from the store)"},
                       **_E404, **_E422, 500: ERROR_RESPONSES[500], **_E504,
                       **E429_QUERIES})
async def get_claim(claim_id: Annotated[str, Path(
        min_length=1, max_length=200, examples=EXAMPLE_SLUGS,
        description="the claim's slug (as GET /v1/claims lists it), or its id")],
                    request: Request) -> JSONResponse:
    """One claim of the catalogue; 404 if the catalogue has no such slug or id."""
    claims = await run_in_threadpool(_catalogue)
    found = resolve(claim_id, (str(c.get("id")) for c in claims))
    if found is None:
        raise NotFound(f"no claim {claim_id!r} in the proofs_check catalogue",
                       field="claim_id")
    return await _answer(request, claim_task(found))


@router.get("/healthz", tags=["service"], summary="Liveness",
            responses={200: {"model": Health}, **_E422,
                       503: {"model": ErrorBody, "description": "the job store fails its "
                                                                "check (deep=1)"}})
async def healthz(request: Request, deep: Annotated[int, Query(
        ge=0, le=1, description="1: also run PRAGMA quick_check on the job store")] = 0
                  ) -> JSONResponse:
    """``ok``, the versions, the worker pool and the job counts."""
    service = _service(request)
    if deep:
        problems = await asyncio.to_thread(service.store.check)
        if problems:
            raise StoreUnavailable(f"the job store fails PRAGMA quick_check: {problems}")
    counts = service.store.counts()  # one indexed query: no thread hop, which waits for the GIL
    answers = getattr(request.app, "answer_cache", None)  # service.fastpath's
    v = versions()
    return JSONResponse({"status": "ok", "version": v["pipechain"], "z3": v["z3"],
                         "workers": service.pool.stats(),
                         "decide_workers": service.decide_pool.stats(),
                         "inline": {"loop": dict(LOOP_COUNTS), "lane": dict(service.inline.counts),
                                    "quick": dict(QUICK_COUNTS),
                                    "pieces": dict(pieces.COUNTS),
                                    "answer_cache": None if answers is None else answers.stats()},
                         "jobs": counts})
