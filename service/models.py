"""Request bodies: pydantic v2 models of the canonical spec (SPEC.md) and the query options.

The names end in ``In`` (``SpecIn``, ``ChainIn``, ``BudgetsIn``) so that they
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
from collections.abc import Callable
from typing import Annotated, Any, Literal, Union, get_args

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    Tag,
    WithJsonSchema,
    model_validator,
)
from pydantic_core import PydanticCustomError

from solver.budgets import DEFAULT_LIMITS, MAX_BUDGETS, MAX_LIMITS
from solver.jsonexact import json_integer
from solver.numbers.parse import MAX_TEXT_LENGTH
from solver.query import MAX_ATLAS_CELLS, MAX_PERIOD, MAX_STEPS, is_plain_entrance

__all__ = [
    "JOB_KINDS",
    "MAX_BATCH",
    "MAX_SEGMENTS",
    "BudgetsIn",
    "ChainIn",
    "CircularJointIn",
    "DecideJob",
    "HeightsSpecIn",
    "JobKind",
    "OrbitsJob",
    "OrbitsRequest",
    "PartitionJob",
    "ProveJob",
    "ProveRequest",
    "RangeSpecIn",
    "RationalSpecIn",
    "RenderSpecIn",
    "SpecIn",
    "SquareChainIn",
    "entrance_slope_accepted",
]

MAX_BATCH = 256          # specs in one POST /v1/decide:batch
MAX_SEGMENTS = 1000      # segments of a chain over HTTP (the solver allows more)

# -- number patterns: the whitelist parser's lexical grammar (solver.numbers.parse) ---------
#
# Each pattern accepts every text that the parser accepts for its field (a property test
# checks it), and rejects what a simple regular expression can see the parser reject: a
# character or a name outside the whitelist and, for a rational, two operands without an
# operator ("1 2") or an operator without an operand ("1+", "*2").  The parser strips the
# whitespace that Python's str.strip() strips; inside, only spaces and tabs.  What a pattern
# does not say (balanced parentheses, the caps on digits and nodes, a value's range or sign,
# a division by zero, a transcendental value) is in each field's description, and answered
# with a 422 that names the field.  The patterns have no nested or alternative repetitions:
# a generator such as schemathesis's coverage phase must be able to build the longest text.

_END = r"[\t\n\v\f\r \x1c-\x1f\x85\xa0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000]*"
_NUM = r"(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_TERM = rf"[-+( \t]*{_NUM}[) \t]*"
RATIONAL_PATTERN = rf"^{_END}{_TERM}(?:(?:\*\*|[-+*/]){_TERM})*{_END}$"
_FUNCTIONS = "sqrt|cbrt|root|tan|sin|cos"
# a literal does not run into a digit, a dot or a letter ("1.5.5", "2pi")
_LITERAL = rf"{_NUM}(?![0-9.A-Za-z_])"
# and it holds a literal or pi (operators and spaces alone are an empty number)
ALGEBRAIC_PATTERN = (rf"^(?=[\s\S]*(?:[0-9]|pi))"
                     rf"{_END}(?:{_LITERAL}|[-+*/(), \t]|pi|{_FUNCTIONS})+{_END}$")
# an angle is c*pi or atan(x): it names pi or atan, and is not pi alone
ANGLE_PATTERN = (rf"^(?!{_END}pi{_END}$)(?=[\s\S]*(?:pi|atan))"
                 rf"{_END}(?:{_LITERAL}|[-+*/(), \t]|pi|atan|{_FUNCTIONS})+{_END}$")
# y0 is in (0, 1): a lone integer never is, nor a lone decimal without a nonzero fraction
# digit before any exponent.  (A JSON integer never is either: y0 is a string.)
HEIGHT_PATTERN = (rf"^(?!{_END}(?:[0-9]+|[1-9][0-9]*\.[0-9]*|[0-9]*\.0*){_END}$)"
                  + RATIONAL_PATTERN[1:])
# a length and a slope are > 0, a velocity component is nonzero: a lone zero literal never
# is, nor (for the positive ones) a lone literal with a minus sign
_ZERO = r"[+ \t]*(?:0+\.?0*|\.0+)(?:[eE][+-]?[0-9]+)?[ \t]*"
_NEGATIVE = rf"[ \t]*-[ \t]*{_NUM}[ \t]*"
LENGTH_PATTERN = rf"^(?!{_END}(?:{_ZERO}|{_NEGATIVE}){_END}$)" + RATIONAL_PATTERN[1:]
SLOPE_PATTERN = rf"^(?!{_END}(?:{_ZERO}|{_NEGATIVE}){_END}$)" + ALGEBRAIC_PATTERN[1:]
NONZERO_PATTERN = rf"^(?!{_END}(?:{_ZERO}){_END}$)" + ALGEBRAIC_PATTERN[1:]


def _integer_ok(value: int, bounds: dict[str, Any]) -> bool:
    """Whether a JSON integer meets its schema (``minimum``, the exclusive bounds, nonzero)."""
    return (value >= bounds.get("minimum", value)
            and value > bounds.get("exclusiveMinimum", value - 1)
            and value < bounds.get("exclusiveMaximum", value + 1)
            and not ("not" in bounds and value == 0))


def _checker(kind: str, pattern: str, integer: dict[str, Any] | None) -> Any:
    """The one check of an exact number field: a JSON integer (where one can be valid, within
    ``integer``'s bounds), or a string of at most ``MAX_TEXT_LENGTH`` characters that
    ``pattern`` matches.  One check gives one error, which names the field itself rather
    than a branch of a union."""
    allowed = re.compile(pattern)
    what = "a JSON integer or a number string" if integer is not None else "a number string"

    def check(value: object) -> int | str:
        whole = json_integer(value)  # 1.0 is a JSON Schema integer
        if whole is not None:
            if integer is None:
                raise PydanticCustomError("number_type", f"must be {kind}: {what}")
            if not _integer_ok(whole, integer):
                raise PydanticCustomError("number_range", f"the integer is out of range "
                                                          f"({integer})")
            return whole
        if not isinstance(value, str):
            raise PydanticCustomError("number_type", f"must be {kind}: {what}")
        if not value:
            raise PydanticCustomError("number_empty", "must not be empty")
        if len(value) > MAX_TEXT_LENGTH:
            raise PydanticCustomError(
                "number_too_long", f"the number text has more than {MAX_TEXT_LENGTH} "
                                   "characters")
        if not allowed.search(value):
            raise PydanticCustomError(
                "number_characters", f"is not the text of {kind}: it contains a character "
                                     "or a name it never uses, or an operator without an "
                                     "operand")
        return value

    return check


def _number(kind: str, pattern: str, description: str, example: str | None,
            integer: dict[str, Any] | None) -> tuple[PlainValidator, WithJsonSchema]:
    """An exact number field's check and schema, the metadata of its ``Annotated`` type
    (``integer``: the JSON integers it may be, or None when none is valid).  A member of a
    pair has no example of its own: a generator would repeat it (a point [5/2, 5/2], a
    slope range [1, 1]); the objects' examples hold valid pairs."""
    text = {"type": "string", "minLength": 1, "maxLength": MAX_TEXT_LENGTH, "pattern": pattern}
    schema: dict[str, Any] = ({"anyOf": [{"type": "integer", **integer}, text]}
                              if integer is not None else dict(text))
    schema["description"] = description
    if example is not None:
        schema["examples"] = [example]
    return PlainValidator(_checker(kind, pattern, integer)), WithJsonSchema(schema)


_RATIONAL_TEXT = ("an integer, p/q, an exact decimal (0.1 is 1/10, 1e-3 is 1/1000), or "
                  "+ - * / and integer powers ** over those, with parentheses; at most 60 "
                  "digits in a literal, 64 parts, 16 levels")
_ALGEBRAIC_TEXT = ("a real algebraic number: a rational, sqrt(x), cbrt(x), root(x, n), "
                   "rational powers such as 2**(1/3), tan/sin/cos at rational multiples of pi "
                   "(pi elsewhere only where it cancels); roots of negative numbers are "
                   "rejected")
# (the parser's cap of 60 digits is left to the description: a JSON Schema bound of 10**60
# would be written as an inexact float)
_INT_RANGE: dict[str, Any] = {}
_POSITIVE: dict[str, Any] = {"minimum": 1}
_NONZERO: dict[str, Any] = {"not": {"const": 0}}

_LENGTH = _number("an exact rational", LENGTH_PATTERN,
                 f"a segment length > 0, and >= 1 except for the last segment: "
                 f"{_RATIONAL_TEXT}", "5", _POSITIVE)
_HEIGHT = _number("an exact rational", HEIGHT_PATTERN,
                 f"the entry height y0, 0 < y0 < 1 (checked exactly): {_RATIONAL_TEXT}",
                 "1/3", None)
_COORDINATE = _number("an exact rational", RATIONAL_PATTERN,
                     f"a coordinate, the point strictly inside the pipe: {_RATIONAL_TEXT}",
                     None, _INT_RANGE)
_SLOPE = _number("an exact real algebraic number", SLOPE_PATTERN,
                f"the slope s = tan(alpha) > 0 (checked exactly): {_ALGEBRAIC_TEXT}",
                "3/2", _POSITIVE)
_RATIONALSLOPE = _number("an exact real algebraic number", SLOPE_PATTERN,
                        "the slope s = tan(alpha) > 0, and rational (Z3 queries at a fixed "
                        f"slope): {_ALGEBRAIC_TEXT}", "3/2", _POSITIVE)
_VELOCITY = _number("an exact real algebraic number", NONZERO_PATTERN,
                   f"a velocity component, nonzero: {_ALGEBRAIC_TEXT}", None, _NONZERO)
_ANGLE = _number("an angle", ANGLE_PATTERN,
                "the angle alpha in radians, c*pi with c rational and 0 < c < 1/2 "
                "(\"pi/4\", \"3*pi/8\"), or atan(x) for a real algebraic x > 0", "pi/4", None)

_RADIUS = _number("an exact rational", RATIONAL_PATTERN,
                 f"the inner radius r >= 0 of a circular joint (outer radius r + 1): "
                 f"{_RATIONAL_TEXT}", "1/2", {"minimum": 0})

Length = Annotated[int | str, _LENGTH[0], _LENGTH[1]]
Radius = Annotated[int | str, _RADIUS[0], _RADIUS[1]]
Height = Annotated[int | str, _HEIGHT[0], _HEIGHT[1]]
Coordinate = Annotated[int | str, _COORDINATE[0], _COORDINATE[1]]
Slope = Annotated[int | str, _SLOPE[0], _SLOPE[1]]
RationalSlope = Annotated[int | str, _RATIONALSLOPE[0], _RATIONALSLOPE[1]]
Velocity = Annotated[int | str, _VELOCITY[0], _VELOCITY[1]]
Angle = Annotated[int | str, _ANGLE[0], _ANGLE[1]]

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
FREE_EXAMPLE: dict[str, Any] = {"point": ["5/2", "1/3"], "velocity": ["3/2", "-1"]}


class CircularJointIn(BaseModel):
    """A circular joint: the quarter annulus of inner radius ``r`` and outer radius
    ``r + 1`` whose walls continue the two pipes tangentially (docs/joints.md)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [{"inner_radius": "1/2"}]})

    inner_radius: Radius


Joint = Annotated[Union[Literal["square"], CircularJointIn],
                  Field(description="'square' or {\"inner_radius\": r}")]


class _Chain(BaseModel):
    """Segments R1..Rk of width 1: ``k`` exact lengths, ``k-1`` turns, and the exit.

    The pipe must be a simple polygon: a chain that overlaps or touches itself other than
    where neighbouring segments meet is rejected (422, naming the two segments)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE["chain"]]})

    lengths: list[Length] = Field(
        min_length=1, max_length=MAX_SEGMENTS,
        description="L1..Lk, exact; Li >= 1 for i < k, and Lk >= 1 when the exit is a side "
                    "window")
    turns: list[Literal["left", "right"]] = Field(
        default_factory=list, max_length=MAX_SEGMENTS - 1,
        description="exactly k-1 turns (one fewer than lengths), in the direction of travel; "
                    "the pipe they make must not overlap or touch itself")
    exit: Literal["end", "left", "right"] = Field(
        default="end", description="the far end face of Rk, or a window in a side wall")


class ChainIn(_Chain):
    """Segments R1..Rk of width 1: ``k`` exact lengths, ``k-1`` turns, the exit, and the
    joints.

    The pipe must be a simple polygon: a chain that overlaps or touches itself other than
    where neighbouring segments meet is rejected (422, naming the two segments)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE["chain"]]})

    joints: list[Joint] = Field(
        default_factory=list, max_length=MAX_SEGMENTS - 1,
        description="optional (docs/joints.md): exactly k-1 joints, one per turn, each "
                    "'square' (the junction square, as when joints is left out) or a circular "
                    "joint {\"inner_radius\": r}; each length must leave room for its joints "
                    "(Li >= 1 + r(i-1) + r(i)).  Circular joints are decided (decide, batch) "
                    "and drawn with a y0 (render), with free starts outside the circular "
                    "joints; partitions, proofs, orbits and atlases refuse them with a 422 "
                    "naming chain.joints")



class SquareChainIn(_Chain):
    """A chain whose joints are all square: what partitions, proofs, orbits, atlases and
    maps take (they refuse circular joints)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE["chain"]]})

    joints: list[Literal["square"]] = Field(
        default_factory=list, max_length=MAX_SEGMENTS - 1,
        description="optional: exactly k-1 joints, one per turn, each 'square' (circular "
                    "joints are decided by decide and drawn by render with a y0 only)")

Heading = Annotated[Literal["up", "down"], Field(description="up (the default) or down; "
                                                                 "not null")]


class EntranceSlope(BaseModel):
    """An entrance start at height ``y0`` with a slope."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE["start"]]})

    y0: Height
    slope: Slope
    heading: Heading = "up"


class EntranceAngle(BaseModel):
    """An entrance start at height ``y0`` with an angle instead of a slope."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [{"y0": "1/3", "angle": "pi/4", "heading": "up"}]})

    y0: Height
    angle: Angle
    heading: Heading = "up"


class FreeStartIn(BaseModel):
    """A free start: a point strictly inside the pipe and a velocity with both components
    nonzero."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [FREE_EXAMPLE]})

    point: list[Coordinate] = Field(min_length=2, max_length=2,
                                    description="[x, y], strictly inside the pipe")
    velocity: list[Velocity] = Field(min_length=2, max_length=2,
                                     description="[vx, vy], both nonzero")


class HeightsSlope(BaseModel):
    """Every entry height at once (no ``y0``), with a slope."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [PARTITION_EXAMPLE["start"]]})

    slope: Slope
    heading: Heading = "up"


class HeightsAngle(BaseModel):
    """Every entry height at once (no ``y0``), with an angle."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [{"angle": "pi/4", "heading": "up"}]})

    angle: Angle
    heading: Heading = "up"


class RationalHeightsSlope(BaseModel):
    """Every entry height at once (no ``y0``), at a rational slope (a Z3 query)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [PARTITION_EXAMPLE["start"]]})

    slope: RationalSlope
    heading: Heading = "up"


class HeadingOnly(BaseModel):
    """Only the heading: the heights and the slopes are quantified over."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [{"heading": "up"}]})

    heading: Heading = "up"


def _start_tag(value: Any) -> str:
    """Which start a JSON object is, by its keys (the parser's order of questions)."""
    if isinstance(value, BaseModel):
        value = value.model_dump(exclude_unset=True)
    if not isinstance(value, dict):
        return "entrance-slope"
    if "point" in value or "velocity" in value:
        return "free"
    base = "entrance" if "y0" in value else "heights"
    if "angle" in value and "slope" not in value:
        return f"{base}-angle"
    if "slope" in value or "angle" in value:
        return f"{base}-slope"
    return "heading-only"


_HEIGHT_CHECK: Callable[[object], object] = _HEIGHT[0].func  # type: ignore[assignment]
_SLOPE_CHECK: Callable[[object], object] = _SLOPE[0].func  # type: ignore[assignment]


def entrance_slope_accepted(start: object) -> bool:
    """True when the body model of a decision's start (:data:`DecideStart`) certainly
    accepts ``start`` as an :class:`EntranceSlope`; False when not known (ask the model).

    The model's own steps, without pydantic's machinery: a ``dict`` with ``y0`` and
    ``slope``, besides them at most ``heading`` (extra members are forbidden), which
    :func:`_start_tag` tags ``entrance-slope``; the two numbers pass their fields' checks
    (the same functions the model's ``PlainValidator`` calls), and the heading, when
    given, is the string ``"up"`` or ``"down"`` (its ``Literal``).  Compared with the
    model on random starts in ``tests/unit/test_service_models.py``.
    """
    if not is_plain_entrance(start):
        return False
    try:
        _HEIGHT_CHECK(start["y0"])
        _SLOPE_CHECK(start["slope"])
    except PydanticCustomError:
        return False
    return True


DecideStart = Annotated[Union[Annotated[EntranceSlope, Tag("entrance-slope")],
                              Annotated[EntranceAngle, Tag("entrance-angle")],
                              Annotated[FreeStartIn, Tag("free")]],
                        Discriminator(_start_tag)]
"""A start is a ``oneOf`` of disjoint objects (each has ``additionalProperties: false`` and
its own required keys), chosen by :func:`_start_tag`."""
HeightsStart = Annotated[Union[Annotated[HeightsSlope, Tag("heights-slope")],
                               Annotated[HeightsAngle, Tag("heights-angle")]],
                         Discriminator(_start_tag)]
RationalStart = Annotated[Union[Annotated[RationalHeightsSlope, Tag("heights-slope")],
                                Annotated[HeightsAngle, Tag("heights-angle")]],
                          Discriminator(_start_tag)]
RenderStart = Annotated[Union[Annotated[EntranceSlope, Tag("entrance-slope")],
                              Annotated[EntranceAngle, Tag("entrance-angle")],
                              Annotated[HeightsSlope, Tag("heights-slope")],
                              Annotated[HeightsAngle, Tag("heights-angle")],
                              Annotated[FreeStartIn, Tag("free")]],
                        Discriminator(_start_tag)]
RangeStart = Annotated[Union[Annotated[HeadingOnly, Tag("heading-only")]],
                       Discriminator(_start_tag)]


class _Spec(BaseModel):
    def as_obj(self) -> dict[str, Any]:
        """The JSON object that :func:`solver.spec.parse_spec` reads (absent keys left out)."""
        return self.model_dump(mode="json", exclude_unset=True)


class SpecIn(_Spec):
    """A canonical spec (SPEC.md) to decide: a chain and a start, on the entrance (``y0``,
    exactly one of ``slope`` and ``angle``, optional ``heading``) or free (``point`` and
    ``velocity``)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE, FIVE_SEGMENTS]})

    chain: ChainIn
    start: DecideStart


class HeightsSpecIn(_Spec):
    """A spec over every entry height (a partition): no ``y0``, exactly one of ``slope``
    and ``angle``, optional ``heading``."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [PARTITION_EXAMPLE]})

    chain: SquareChainIn
    start: HeightsStart


class RationalSpecIn(_Spec):
    """A spec for a Z3 query at a fixed slope: no ``y0``, a rational ``slope`` (or an angle
    whose tangent is rational, such as pi/4), optional ``heading``."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [{"chain": SPEC_EXAMPLE["chain"], "start": {"slope": "3/2"}}]})

    chain: SquareChainIn
    start: RationalStart


class RenderSpecIn(_Spec):
    """A spec to draw: any start; with ``y0`` (or a free start) the trajectory, without it
    the partition strip."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [SPEC_EXAMPLE, PARTITION_EXAMPLE]})

    chain: ChainIn
    start: RenderStart


class RangeSpecIn(_Spec):
    """A spec over a slope range: the chain and only the heading."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [{"chain": SPEC_EXAMPLE["chain"], "start": {"heading": "up"}}]})

    chain: SquareChainIn
    start: RangeStart


class BudgetsIn(BaseModel):
    """Z3 budgets for each check (:class:`solver.budgets.Budgets`); an absent one takes the
    server's default."""

    model_config = _FORBID

    timeout_ms: int | None = Field(default=None, ge=1, le=MAX_BUDGETS.timeout_ms,
                                   description="wall-clock timeout of one Z3 check")
    rlimit: int | None = Field(default=None, ge=1, le=MAX_BUDGETS.rlimit,
                               description="Z3's deterministic resource limit of one check")


def _prove_schema(schema: dict[str, Any]) -> None:
    """At a fixed slope (no ``slope_range``, no ``steps``) or over a slope range: a
    ``oneOf`` on ``slope_range``, each with its own form of ``spec``."""
    props = schema["properties"]
    at_slope, over_range = props["spec"].pop("anyOf")
    props["spec"]["oneOf"] = [at_slope, over_range]
    schema["oneOf"] = [
        {"title": "at a fixed slope",
         "properties": {"spec": at_slope, "slope_range": {"type": "null"},
                        "steps": {"type": "null"}, "method": {"type": "null"},
                        "budget": {"type": "null"}}},
        {"title": "over a slope range", "required": ["slope_range"],
         "properties": {"spec": over_range, "slope_range": {"type": "array"}}},
    ]
    kind = {"kind": "prove"} if "kind" in props else {}
    schema["examples"] = [
        {**kind, "spec": {"chain": SPEC_EXAMPLE["chain"], "start": {"slope": "3/2"}},
         "quantifier": "for-all", "outcomes": ["exit", "returned"]},
        {**kind, "spec": {"chain": SPEC_EXAMPLE["chain"], "start": {"heading": "up"}},
         "quantifier": "exists", "outcomes": ["corner"], "slope_range": ["1", "2"],
         "steps": 4},
    ]


class ProveRequest(BaseModel):
    """``for all`` / ``exists`` entry heights (and slopes in a range): the outcome is in S.

    At a fixed slope, ``spec.start`` has a rational slope (or angle) and no ``y0``, and there
    is no ``steps``; with ``slope_range``, ``spec.start`` has only ``heading``."""

    model_config = ConfigDict(extra="forbid", json_schema_extra=_prove_schema)

    spec: RationalSpecIn | RangeSpecIn = Field(
        description="at a fixed slope: no start.y0 and a rational slope; with slope_range: "
                    "start has only heading")
    quantifier: Literal["for-all", "exists"]
    outcomes: list[Literal["exit", "returned", "corner"]] = Field(min_length=1, max_length=3)
    slope_range: list[Slope] | None = Field(
        default=None, min_length=2, max_length=2,
        description="[A, B] with 0 < A < B: every / some slope in it; each end a rational "
                    "or a + b*sqrt(d), both of one field")
    steps: int | None = Field(default=None, ge=1, le=MAX_STEPS,
                              description="unrolling depth, with slope_range and method z3 "
                                          "(without it Z3 follows every path to its end)")
    limits: BudgetsIn | None = None
    method: Literal["atlas", "z3"] | None = Field(
        default=None, description="with slope_range: the complete atlas (default) or Z3 on "
                                  "the linear encoding in (y0, 1/s), every feasible path "
                                  "followed to its end (a bounded unrolling when steps is "
                                  "given, and then the default)")
    budget: int | None = Field(default=None, ge=1, le=MAX_ATLAS_CELLS,
                               description="the atlas's cell budget, with method atlas")

    @model_validator(mode="after")
    def _one_form(self) -> ProveRequest:
        if self.slope_range is None:
            if not isinstance(self.spec, RationalSpecIn):
                raise ValueError("spec.start needs a slope when slope_range is not given")
            if self.steps is not None:
                raise ValueError("steps applies only with slope_range")
        elif not isinstance(self.spec, RangeSpecIn):
            raise ValueError("spec.start has only heading when slope_range is given")
        return self


class OrbitsRequest(BaseModel):
    """A trapped periodic orbit of period <= ``period`` bounces, or a proof there is none."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"spec": {"chain": SPEC_EXAMPLE["chain"], "start": {"slope": "3/2"}}, "period": 4}]})

    spec: RationalSpecIn = Field(description="a rational start.slope and no start.y0")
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
    spec: HeightsSpecIn = Field(description="no start.y0")
    budget: int = Field(default=DEFAULT_LIMITS.crossings, ge=1, le=MAX_LIMITS.crossings,
                        description="junction crossings per piece, for an irrational slope")


class DecideJob(BaseModel):
    """A decision run as a job: its whole answer (the synchronous route caps the itinerary
    and the trace), stored compressed and fetched by range or page."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"kind": "decide", "spec": SPEC_EXAMPLE, "trace": 1000}]})

    kind: Literal["decide"]
    spec: SpecIn
    budget: int = Field(default=DEFAULT_LIMITS.crossings, ge=1, le=MAX_LIMITS.crossings,
                        description="junction crossings allowed for an irrational slope")
    trace: int | None = Field(default=None, ge=0, le=MAX_LIMITS.trace,
                              description="record up to this many bounce points")


JobKind = Literal["prove", "orbits", "partition", "decide", "atlas", "guarantee", "atlas_map"]
"""What runs as a job: the ``kind`` of a job's body and of its record."""
JOB_KINDS = frozenset(get_args(JobKind))
# JobRequest, the union of the job bodies, is in service.models_atlas (it adds the atlas's).
