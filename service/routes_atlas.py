"""``POST /v1/atlas``, ``POST /v1/guarantee`` and ``POST /v1/render/map``: the exact atlas
of a slope range, what it guarantees, and the escape map drawn from its cells.

Like ``/v1/partition``: the body is validated by :func:`solver.query.parse_query` (kind
``atlas`` or ``guarantee``) before the model, then the query runs in a worker process
within the synchronous wall clock (504 past it), and the answer is stored, so a repeated
query is served from the store (``X-Pipechain-Cache: hit``).  The picture, like
``/v1/render``, is drawn in a worker and not stored.  A range too large for the
synchronous wall clock runs as a job: ``POST /v1/jobs`` with ``kind`` ``atlas``,
``guarantee`` or ``atlas_map`` (the map: its result is ``{"svg", "cells", "complete",
"area", "exit_slopes"}``, stored compressed like every job's) and the same body.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Request
from fastapi.responses import JSONResponse, Response

from service.decisions import until_disconnected
from service.errors import ERROR_RESPONSES, ErrorBody
from service.exactjson import ExactRoute
from service.limits import E429_QUERIES
from service.models_atlas import ATLAS_EXAMPLE, AtlasAnswer, AtlasRequest, GuaranteeAnswer
from service.routes import _answer, _parsed, _service
from service.tasks import atlas_task

__all__ = ["router"]

router = APIRouter(route_class=ExactRoute)

_E504: dict[int | str, dict[str, Any]] = {
    504: {"model": ErrorBody, "description": "the synchronous wall clock ran out; the worker "
                                             "was killed (lower the budget)"}}


@router.post("/v1/atlas", tags=["queries"],
             summary="The exact cells of (0,1) x [A,B] in (height, slope)",
             responses={200: {"model": AtlasAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def atlas_of_range(req: Annotated[AtlasRequest, Body(examples=[ATLAS_EXAMPLE])],
                         request: Request,
                         parsed: Annotated[Any, _parsed("atlas")]) -> JSONResponse:
    """Convex cells (vertices in ``(y0, u)``, ``u = 1/s``, and curves in ``(y0, s)``), edges
    and vertices, each with its outcome; exact areas; ``undecided`` regions past the budget."""
    return await _answer(request, atlas_task(parsed[0]))


@router.post("/v1/guarantee", tags=["queries"],
             summary="The slopes of [A,B] that guarantee escape",
             responses={200: {"model": GuaranteeAnswer}, **ERROR_RESPONSES, **_E504,
                        **E429_QUERIES})
async def guarantee_of_range(req: Annotated[AtlasRequest, Body(examples=[ATLAS_EXAMPLE])],
                             request: Request,
                             parsed: Annotated[Any, _parsed("guarantee")]) -> JSONResponse:
    """Exact slope intervals where every height exits (apart from named corner heights),
    never returns, never hits a corner; the slopes maximising the exiting measure."""
    return await _answer(request, atlas_task(parsed[0]))


@router.post("/v1/render/map", tags=["decide"],
             summary="The exact escape map of (0,1) x [A,B]: an SVG of the atlas's cells",
             response_class=Response,
             responses={200: {"content": {"image/svg+xml": {"schema": {"type": "string"}}},
                              "description": "one polygon per cell (slope across, on an axis "
                                             "linear in u = 1/s; y0 up), the guaranteed-escape "
                                             "slopes marked under the axis"},
                        **ERROR_RESPONSES, 504: {
                            "model": ErrorBody, "description": "the synchronous wall clock "
                            "ran out (lower the budget, or run it as a job of kind "
                            "atlas_map)"}})
async def render_map(req: Annotated[AtlasRequest, Body(examples=[ATLAS_EXAMPLE])],
                     request: Request,
                     parsed: Annotated[Any, _parsed("atlas")]) -> Response:
    """Drawn by :func:`solver.render_atlas.atlas_svg`, in a worker; each cell's polygon
    carries its outcome, bounces, itinerary and a start inside it (``data-*``)."""
    result = await until_disconnected(
        request, _service(request).compute(atlas_task(parsed[0], picture=True)))
    return Response(result["svg"], media_type="image/svg+xml")
