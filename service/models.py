"""Request bodies: pydantic v2 models of the canonical spec (SPEC.md) and the query options.

The names end in ``In`` (``SpecIn``, ``ChainIn``, ``StartIn``, ``BudgetsIn``) so that they
are not confused with the solver's types (:class:`solver.spec.Spec`,
:class:`solver.geometry.Chain`, :class:`solver.budgets.Budgets`).

Every body is validated first by the one edge parser, :func:`solver.query.parse_query`
(a dependency of each route, :mod:`service.routes`), so that a fault has the same field
and message as on the CLI.  These models then give the OpenAPI schema and the caps that
only HTTP has (``MAX_SEGMENTS``, ``MAX_BATCH``, the characters a number text may use:
its ``pattern`` and ``max_length`` are in the schema).  Their bounds are the solver's
constants (:mod:`solver.budgets`, :mod:`solver.query`).  Nothing here evaluates text.

Exact numbers are JSON integers or strings: ``"19/4"``, ``"0.1"`` (exactly 1/10), and for
a slope or velocity an algebraic expression such as ``"sqrt(2)"`` or ``"tan(pi/8)"``.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PlainValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

from solver.budgets import DEFAULT_LIMITS, MAX_BUDGETS, MAX_LIMITS
from solver.numbers.parse import MAX_TEXT_LENGTH
from solver.query import MAX_ATLAS_CELLS, MAX_PERIOD, MAX_STEPS

__all__ = [
    "JOB_KINDS",
    "MAX_BATCH",
    "MAX_SEGMENTS",
    "BudgetsIn",
    "ChainIn",
    "JobRequest",
    "OrbitsJob",
    "OrbitsRequest",
    "PartitionJob",
    "ProveJob",
    "ProveRequest",
    "SpecIn",
    "StartIn",
]

MAX_BATCH = 256          # specs in one POST /v1/decide:batch
MAX_SEGMENTS = 1000      # segments of a chain over HTTP (the solver allows more)

RATIONAL_PATTERN = r"^[0-9eE+\-*/(). ]+$"
ALGEBRAIC_PATTERN = r"^[0-9A-Za-z_+\-*/(). ,]+$"


def _checker(kind: str, pattern: str) -> Any:
    """The one check of an exact number field: a JSON integer, or a string of at most
    ``MAX_TEXT_LENGTH`` characters from a whitelist.  One check gives one error, which
    names the field itself rather than a branch of a union."""
    allowed = re.compile(pattern)

    def check(value: object) -> int | str:
        if isinstance(value, bool) or not isinstance(value, int | str):
            raise PydanticCustomError("number_type",
                                      f"must be {kind}: a JSON integer or a number string")
        if isinstance(value, str):
            if not value:
                raise PydanticCustomError("number_empty", "must not be empty")
            if len(value) > MAX_TEXT_LENGTH:
                raise PydanticCustomError(
                    "number_too_long", f"the number text has more than {MAX_TEXT_LENGTH} "
                                       "characters")
            if not allowed.fullmatch(value):
                raise PydanticCustomError(
                    "number_characters", f"contains a character that {kind} never uses "
                                         f"(allowed: {pattern})")
        return value

    return check


def _schema(pattern: str, description: str, example: str) -> dict[str, Any]:
    return {"anyOf": [{"type": "integer"},
                      {"type": "string", "minLength": 1, "maxLength": MAX_TEXT_LENGTH,
                       "pattern": pattern}],
            "description": description, "examples": [example]}


Rational = Annotated[int | str, PlainValidator(_checker("an exact rational", RATIONAL_PATTERN)),
                     WithJsonSchema(_schema(
                         RATIONAL_PATTERN, "an exact rational: an integer, p/q, an exact decimal "
                         "(0.1 is 1/10), or + - * / ** over those", "19/4"))]
Algebraic = Annotated[int | str, PlainValidator(_checker("an exact real algebraic number",
                                                         ALGEBRAIC_PATTERN)),
                      WithJsonSchema(_schema(
                          ALGEBRAIC_PATTERN, "an exact real algebraic number: a rational, sqrt, "
                          "cbrt, root(x, n), rational powers, tan/sin/cos at rational multiples "
                          "of pi", "sqrt(2)"))]
Angle = Annotated[int | str, PlainValidator(_checker("an angle", ALGEBRAIC_PATTERN)),
                  WithJsonSchema(_schema(ALGEBRAIC_PATTERN, "an angle c*pi in radians, "
                                         "0 < c < 1/2", "pi/4"))]

_FORBID = ConfigDict(extra="forbid")

SPEC_EXAMPLE: dict[str, Any] = {
    "chain": {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"},
    "start": {"y0": "1/3", "slope": "3/2", "heading": "up"},
}
FIVE_SEGMENTS: dict[str, Any] = {
    "chain": {"lengths": ["35/11", "23/5", "73/10", "59/9", "7/5"],
              "turns": ["right", "left", "right", "right"], "exit": "end"},
    "start": {"y0": "2/3", "slope": "3", "heading": "down"},
}
PARTITION_EXAMPLE: dict[str, Any] = {
    "chain": {"lengths": ["5"], "turns": [], "exit": "right"},
    "start": {"slope": "1", "heading": "up"},
}


class ChainIn(BaseModel):
    """Segments R1..Rk of width 1: ``k`` exact lengths, ``k-1`` turns, and the exit."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE["chain"]]})

    lengths: list[Rational] = Field(min_length=1, max_length=MAX_SEGMENTS,
                                    description="L1..Lk; Li >= 1 for i < k")
    turns: list[Literal["left", "right"]] = Field(
        default_factory=list, max_length=MAX_SEGMENTS - 1,
        description="k-1 turns, in the direction of travel")
    exit: Literal["end", "left", "right"] = Field(
        default="end", description="the far end face of Rk, or a window in a side wall")


class StartIn(BaseModel):
    """Where the robot starts: on the entrance, or inside the pipe (a free start).

    On the entrance: ``y0`` (``0 < y0 < 1``), exactly one of ``slope`` and ``angle``, and
    ``heading``.  A partition or a proof leaves ``y0`` out (every height at once); a proof
    over a slope range gives only ``heading``.  A free start gives ``point`` and
    ``velocity`` and nothing else.
    """

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE["start"], {"point": ["5/2", "1/3"], "velocity": ["3/2", "-1"]}]})

    y0: Rational | None = Field(default=None, description="entry height, 0 < y0 < 1")
    slope: Algebraic | None = Field(default=None, description="s = tan(alpha) > 0")
    angle: Angle | None = Field(default=None, description="alpha, instead of slope")
    heading: Literal["up", "down"] | None = Field(default=None, description="default up")
    point: list[Rational] | None = Field(default=None, min_length=2, max_length=2,
                                         description="a free start's [x, y], strictly inside")
    velocity: list[Algebraic] | None = Field(default=None, min_length=2, max_length=2,
                                             description="a free start's [vx, vy], both nonzero")


class SpecIn(BaseModel):
    """A canonical spec (SPEC.md): a chain and a start."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE, FIVE_SEGMENTS]})

    chain: ChainIn
    start: StartIn

    def as_obj(self) -> dict[str, Any]:
        """The JSON object that :func:`solver.spec.parse_spec` reads (absent keys left out)."""
        return self.model_dump(mode="json", exclude_none=True)


class BudgetsIn(BaseModel):
    """Z3 budgets for each check (:class:`solver.budgets.Budgets`); an absent one takes the
    server's default."""

    model_config = _FORBID

    timeout_ms: int | None = Field(default=None, ge=1, le=MAX_BUDGETS.timeout_ms,
                                   description="wall-clock timeout of one Z3 check")
    rlimit: int | None = Field(default=None, ge=1, le=MAX_BUDGETS.rlimit,
                               description="Z3's deterministic resource limit of one check")


class ProveRequest(BaseModel):
    """``for all`` / ``exists`` entry heights (and slopes in a range): the outcome is in S."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"spec": {"chain": SPEC_EXAMPLE["chain"], "start": {"slope": "3/2"}},
         "quantifier": "for-all", "outcomes": ["exit", "returned"]},
        {"spec": {"chain": SPEC_EXAMPLE["chain"], "start": {"heading": "up"}},
         "quantifier": "exists", "outcomes": ["corner"], "slope_range": ["1", "2"],
         "steps": 20},
    ]})

    spec: SpecIn = Field(description="no start.y0; with slope_range, start has only heading")
    quantifier: Literal["for-all", "exists"]
    outcomes: list[Literal["exit", "returned", "corner"]] = Field(min_length=1, max_length=3)
    slope_range: list[Rational] | None = Field(
        default=None, min_length=2, max_length=2,
        description="[A, B] with 0 < A < B: every / some slope in it")
    steps: int | None = Field(default=None, ge=1, le=MAX_STEPS,
                              description="unrolling depth, with slope_range and method z3")
    limits: BudgetsIn | None = None
    method: Literal["atlas", "z3"] | None = Field(
        default=None, description="with slope_range: the complete atlas (default) or Z3's "
                                  "bounded unrolling (the default when steps is given)")
    budget: int | None = Field(default=None, ge=1, le=MAX_ATLAS_CELLS,
                               description="the atlas's cell budget, with method atlas")


class OrbitsRequest(BaseModel):
    """A trapped periodic orbit of period <= ``period`` bounces, or a proof there is none."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"spec": {"chain": SPEC_EXAMPLE["chain"], "start": {"slope": "3/2"}}, "period": 4}]})

    spec: SpecIn = Field(description="a rational start.slope and no start.y0")
    period: int = Field(ge=1, le=MAX_PERIOD)
    limits: BudgetsIn | None = None


class ProveJob(ProveRequest):
    """A proof, run as a job."""

    kind: Literal["prove"]


class OrbitsJob(OrbitsRequest):
    """An orbit search, run as a job."""

    kind: Literal["orbits"]


class PartitionJob(BaseModel):
    """A partition of entry heights, run as a job."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"kind": "partition", "spec": PARTITION_EXAMPLE}]})

    kind: Literal["partition"]
    spec: SpecIn = Field(description="no start.y0")
    budget: int = Field(default=DEFAULT_LIMITS.crossings, ge=1, le=MAX_LIMITS.crossings,
                        description="junction crossings per piece, for an irrational slope")


JOB_KINDS = frozenset({"prove", "orbits", "partition"})

JobRequest = Annotated[ProveJob | OrbitsJob | PartitionJob, Field(discriminator="kind")]
