"""Request and answer bodies of ``/v1/atlas`` and ``/v1/guarantee``, for the schema.

As for every route, the body is validated first by :func:`solver.query.parse_query`
(kind ``atlas`` or ``guarantee``), so a fault has the field and message of
``pipechain atlas``; these models add the HTTP caps (the number-text patterns) and give
the OpenAPI document.  The answers are :func:`solver.atlas.atlas_json` and
:func:`solver.atlas.guarantee_json`, described here loosely (extra keys allowed).
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PlainValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

from service.models import (
    ALGEBRAIC_PATTERN,
    SPEC_EXAMPLE,
    DecideJob,
    OrbitsJob,
    PartitionJob,
    ProveJob,
    RangeSpecIn,
    Slope,
)
from solver.atlas.atlas import DEFAULT_CELLS
from solver.numbers.parse import MAX_TEXT_LENGTH
from solver.query import MAX_ATLAS_CELLS

__all__ = ["ATLAS_EXAMPLE", "AtlasAnswer", "AtlasJob", "AtlasMapJob", "AtlasRequest",
           "GuaranteeAnswer", "GuaranteeJob", "JobRequest"]

ATLAS_EXAMPLE: dict[str, Any] = {
    "spec": {"chain": {"lengths": ["5", "3", "4"], "turns": ["right", "left"], "exit": "end"},
             "start": {"heading": "up"}},
    "slopes": ["1", "4"],
}


# one end of "A:B": the algebraic pattern's characters, unanchored (the lookahead that a
# number holds a digit or pi is the whole text's, so it is left to the parser)
_ALGEBRAIC_HEAD = r"^(?=[\s\S]*(?:[0-9]|pi))"
assert ALGEBRAIC_PATTERN.startswith(_ALGEBRAIC_HEAD)
_END = ALGEBRAIC_PATTERN[len(_ALGEBRAIC_HEAD):-1]
SlopePair = Annotated[list[Slope], Field(min_length=2, max_length=2)]
# "A:B": not the same text twice, and neither end a lone zero or a lone negative literal
# (0 < A < B; what else of it a pattern cannot see is the description's)
_LONE = r"[ \t]*(?:[+ \t]*(?:0+\.?0*|\.0+)(?:[eE][+-]?[0-9]+)?|-[ \t]*[0-9.]+)[ \t]*"
SLOPE_TEXT_PATTERN = rf"^(?!([^:]*):\1$)(?!{_LONE}:)(?![^:]*:{_LONE}$){_END}:{_END}$"
_SLOPE_TEXT = re.compile(SLOPE_TEXT_PATTERN)


def _slope_text(value: object) -> str:
    """The range text's check, by Python's re (the pattern looks ahead, which pydantic's
    own regex engine does not)."""
    if not isinstance(value, str) or len(value) > 2 * MAX_TEXT_LENGTH + 1 \
            or not _SLOPE_TEXT.search(value):
        raise PydanticCustomError("slope_range", "must be [A, B] or the text 'A:B' of two "
                                                 "different exact numbers > 0 (rationals, "
                                                 "or a + b*sqrt(d) such as sqrt(2))")
    return value


SlopeText = Annotated[str, PlainValidator(_slope_text), WithJsonSchema(
    {"type": "string", "maxLength": 2 * MAX_TEXT_LENGTH + 1, "pattern": SLOPE_TEXT_PATTERN})]


class AtlasRequest(BaseModel):
    """A chain and a heading (``start`` has only ``heading``), and a slope range whose ends
    are rationals or numbers ``a + b*sqrt(d)`` of one field."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        ATLAS_EXAMPLE, {"spec": {"chain": SPEC_EXAMPLE["chain"], "start": {}},
                        "slopes": ["1/2", "2"], "budget": 500}]})

    spec: RangeSpecIn = Field(description="no start.y0, slope or angle: start has only heading")
    slopes: SlopePair | SlopeText = Field(
        description="[A, B] with 0 < A < B, exact rationals or numbers a + b*sqrt(d) of one "
                    "field, such as \"sqrt(2)\" (or the text 'A:B')")
    budget: int = Field(default=DEFAULT_CELLS, ge=1, le=MAX_ATLAS_CELLS,
                        description="the most cells; what is left is reported undecided")


class AtlasJob(AtlasRequest):
    """An atlas, run as a job."""

    kind: Literal["atlas"]


class GuaranteeJob(AtlasRequest):
    """A guarantee, run as a job."""

    kind: Literal["guarantee"]


class AtlasMapJob(AtlasRequest):
    """The exact escape map (``/v1/render/map``), run as a job: its result is
    ``{"svg", "cells", "complete", "area", "exit_slopes"}`` (the SVG and its summary)."""

    kind: Literal["atlas_map"]


JobRequest = Annotated[
    ProveJob | OrbitsJob | PartitionJob | DecideJob | AtlasJob | GuaranteeJob | AtlasMapJob,
    Field(discriminator="kind"),
]
"""The body of ``POST /v1/jobs``: any query that runs as a job, told apart by ``kind``."""

_OPEN = ConfigDict(extra="allow")


class AtlasAnswer(BaseModel):
    """The exact cells, edges and vertices of ``(0,1) x [A,B]`` in ``(y0, u)``, ``u = 1/s``."""

    model_config = _OPEN

    slopes: list[str]
    coordinates: str
    area: dict[str, str] = Field(description="exact area of each outcome in dy0 du, and total")
    complete: bool = Field(description="false when the budget left undecided regions")
    cells: list[dict[str, Any]]
    edges: list[dict[str, Any]]
    vertices: list[dict[str, Any]]
    undecided: list[dict[str, Any]]


class GuaranteeAnswer(BaseModel):
    """Slope intervals where every height exits / never returns / never hits a corner."""

    model_config = _OPEN

    slopes: dict[str, list[dict[str, Any]]] = Field(
        description="exit, never_returns, never_corner: exact slope intervals")
    undecided: list[dict[str, Any]]
    max_exit_measure: str | None
    argmax: list[dict[str, Any]]
