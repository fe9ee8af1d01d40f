"""Request and answer bodies of the network routes (docs/networks.md), for the schema.

As for every route, a body is validated first by :func:`solver.query.parse_query` (kind
``network``), so that a fault has the field and message of ``pipechain decide``; these
models then add the HTTP caps (the number-text patterns, the list lengths of
:mod:`solver.networks.model`) and give the OpenAPI document.  A network is exactly one of
six objects, told apart by their one key (:func:`_network_tag`), and a start is an
opening start (with a slope or an angle) or a free start.  The answer is
:func:`solver.networks.answer.network_decision_json`, capped as a chain's decision is
(:mod:`service.caps`).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag

from service.answers import OutcomeName
from service.errors import ErrorBody
from service.models import (
    LENGTH_PATTERN,
    MAX_SEGMENTS,
    RATIONAL_PATTERN,
    Angle,
    ChainIn,
    DecideJob,
    FreeStartIn,
    Heading,
    PartitionJob,
    RationalSlope,
    Slope,
    _number,
)
from solver.networks.model import MAX_OPENINGS, MAX_RECTANGLES
from solver.query import MAX_ATLAS_CELLS, MAX_ORBIT_RUNS, MAX_PERIOD

__all__ = [
    "NETWORK_ATLAS_EXAMPLE",
    "NETWORK_EXAMPLE",
    "NETWORK_ORBITS_EXAMPLE",
    "NETWORK_PARTITION_EXAMPLE",
    "NETWORK_PROVE_EXAMPLE",
    "RING_EXAMPLE",
    "NetworkAnswer",
    "NetworkAtlasAnswer",
    "NetworkAtlasRequest",
    "NetworkBatchAnswer",
    "NetworkHeightsSpecIn",
    "NetworkJobRequest",
    "NetworkOrbitsRequest",
    "NetworkPartitionAnswer",
    "NetworkProveRequest",
    "NetworkSpecIn",
]

NETWORK_EXAMPLE: dict[str, Any] = {
    "network": {"t_junction": {"bar": "5", "stem": "2", "at": "2"}},
    "start": {"opening": "west", "offset": "1/2", "slope": "1", "heading": "down"}}
RING_EXAMPLE: dict[str, Any] = {
    "network": {"ring": {"width": "6", "height": "5", "ports": [
        {"name": "in", "side": "south", "offset": "1", "size": "1"},
        {"name": "out", "side": "north", "offset": "4", "size": "1"}]}},
    "start": {"opening": "in", "offset": "1/3", "slope": "3/2"}}
NETWORK_ORBITS_EXAMPLE: dict[str, Any] = {
    "spec": {"network": {"ring": {"width": "5", "height": "4", "ports": [
        {"name": "in", "side": "south", "offset": "1", "size": "1"}]}},
             "start": {"slope": "3/2"}},
    "period": 16}
NETWORK_PARTITION_EXAMPLE: dict[str, Any] = {
    "network": {"t_junction": {"bar": "5", "stem": "2", "at": "2"}},
    "start": {"opening": "west", "slope": "3/2", "heading": "up"}}

_RATIONAL = ("an exact rational: an integer, p/q, an exact decimal, or + - * / and integer "
             "powers ** over those")
_SIZE = _number("an exact rational", LENGTH_PATTERN, f"a size > 0: {_RATIONAL}", "2",
                {"minimum": 1})
_PLACE = _number("an exact rational", RATIONAL_PATTERN, f"a coordinate: {_RATIONAL}", None, {})
Size = Annotated[int | str, _SIZE[0], _SIZE[1]]
Place = Annotated[int | str, _PLACE[0], _PLACE[1]]
# absent means the constructor's default; null is refused, as by the parser
OptionalSize = Annotated[int | str | None, _SIZE[0], _SIZE[1]]
OptionalPlace = Annotated[int | str | None, _PLACE[0], _PLACE[1]]
Name = Annotated[str, Field(min_length=1, max_length=64, description="the opening's name")]
_FORBID = ConfigDict(extra="forbid")


class OpeningIn(BaseModel):
    """A named opening: an axis-parallel segment of the boundary, no corner inside it."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, json_schema_extra={
        "examples": [{"name": "west", "from": ["0", "0"], "to": ["0", "1"]}]})

    name: Name
    from_: list[Place] = Field(alias="from", min_length=2, max_length=2, description="[x, y]")
    to: list[Place] = Field(min_length=2, max_length=2, description="[x, y]")


class PolygonIn(BaseModel):
    """A union of axis-parallel rectangles ``[x0, y0, x1, y1]`` and its named openings."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"rectangles": [["0", "0", "5", "1"], ["2", "-2", "3", "0"]],
         "openings": [{"name": "west", "from": ["0", "0"], "to": ["0", "1"]},
                      {"name": "south", "from": ["2", "-2"], "to": ["3", "-2"]}]}]})

    rectangles: list[Annotated[list[Place], Field(min_length=4, max_length=4)]] = Field(
        min_length=1, max_length=MAX_RECTANGLES, description="[x0, y0, x1, y1], x0 < x1, y0 < y1")
    openings: list[OpeningIn] = Field(default_factory=list, max_length=MAX_OPENINGS)


class TJunctionIn(BaseModel):
    """The bar ``[0, bar] x [0, width]`` and the stem ``[at, at + stem_width] x [-stem, 0]``;
    openings ``west``, ``east``, ``south``."""

    model_config = _FORBID

    bar: Size
    stem: Size
    width: Size = 1
    stem_width: OptionalSize = Field(default=None, description="default: width")
    at: OptionalPlace = Field(default=None, description="0 <= at <= bar - stem_width; default: the "
                                                "middle")


class CrossIn(BaseModel):
    """Four arms round the square ``[0, width]^2``; openings named as the arms."""

    model_config = _FORBID

    east: Size
    north: Size
    west: Size
    south: Size
    width: Size = 1


class PortIn(BaseModel):
    """An opening on the ring's outer wall; ``offset`` from the side's lower end."""

    model_config = _FORBID

    name: Name
    side: Literal["south", "east", "north", "west"] = Field(description="the outer side")
    offset: Place
    size: Size


class RingIn(BaseModel):
    """A pipe ring of outer size ``width x height`` round a hole, with ports."""

    model_config = _FORBID

    width: Size
    height: Size
    thickness: Size = 1
    ports: list[PortIn] = Field(default_factory=list, max_length=MAX_OPENINGS)


class VariableWidthIn(BaseModel):
    """A chain whose segment ``i`` is ``lengths[i] x widths[i]``; openings ``entrance``,
    ``exit``."""

    model_config = _FORBID

    lengths: list[Size] = Field(min_length=1, max_length=MAX_SEGMENTS)
    widths: list[Size] = Field(min_length=1, max_length=MAX_SEGMENTS)
    turns: list[Literal["left", "right"]] = Field(default_factory=list,
                                                  max_length=MAX_SEGMENTS - 1)


class _ChainNet(BaseModel):
    model_config = _FORBID
    chain: ChainIn = Field(description="a chain (SPEC.md); openings entrance, exit")


class _TNet(BaseModel):
    model_config = _FORBID
    t_junction: TJunctionIn


class _CrossNet(BaseModel):
    model_config = _FORBID
    cross: CrossIn


class _RingNet(BaseModel):
    model_config = _FORBID
    ring: RingIn


class _WidthNet(BaseModel):
    model_config = _FORBID
    variable_width: VariableWidthIn


_NET_KEYS = ("chain", "t_junction", "cross", "ring", "variable_width")


def _network_tag(value: Any) -> str:
    """Which network a JSON object is, by its one key (the parser's question)."""
    if isinstance(value, BaseModel):
        value = value.model_dump(exclude_unset=True)
    if isinstance(value, dict):
        for key in _NET_KEYS:
            if key in value:
                return key
    return "rectangles"


NetworkIn = Annotated[Union[Annotated[PolygonIn, Tag("rectangles")],
                            Annotated[_ChainNet, Tag("chain")],
                            Annotated[_TNet, Tag("t_junction")],
                            Annotated[_CrossNet, Tag("cross")],
                            Annotated[_RingNet, Tag("ring")],
                            Annotated[_WidthNet, Tag("variable_width")]],
                      Discriminator(_network_tag)]


class OpeningSlopeIn(BaseModel):
    """A start on an opening, ``offset`` from the end on the entering traveller's right."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_EXAMPLE["start"]]})

    opening: Name
    offset: Size = Field(description="0 < offset < the opening's size")
    slope: Slope
    heading: Heading = "up"


class OpeningAngleIn(BaseModel):
    """A start on an opening with an angle instead of a slope."""

    model_config = _FORBID

    opening: Name
    offset: Size = Field(description="0 < offset < the opening's size")
    angle: Angle
    heading: Heading = "up"


def _start_tag(value: Any) -> str:
    if isinstance(value, BaseModel):
        value = value.model_dump(exclude_unset=True)
    if isinstance(value, dict):
        if "point" in value or "velocity" in value:
            return "free"
        if "angle" in value and "slope" not in value:
            return "opening-angle"
    return "opening-slope"


NetworkStart = Annotated[Union[Annotated[OpeningSlopeIn, Tag("opening-slope")],
                               Annotated[OpeningAngleIn, Tag("opening-angle")],
                               Annotated[FreeStartIn, Tag("free")]],
                         Discriminator(_start_tag)]


class NetworkSpecIn(BaseModel):
    """A network (docs/networks.md) and a start: on an opening, or free inside."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_EXAMPLE, RING_EXAMPLE]})

    network: NetworkIn
    start: NetworkStart


class NetworkAnswer(BaseModel):
    """The fate of one start in a network; ``opening`` names the opening reached."""

    model_config = ConfigDict(extra="allow", json_schema_extra={"examples": [
        {"outcome": "exit", "opening": "south", "bounces": 4, "at": ["5/2", "-2"],
         "at_float": [2.5, -2.0], "crossings": 1, "itinerary": [2, 1]}]})

    outcome: OutcomeName
    opening: str | None = Field(description="the opening reached (exit, returned), else null")
    bounces: int = Field(description="wall reflections before the final event (trapped: "
                                     "before the orbit repeats)")
    at: list[str] | None = Field(description="exact point of the final event [x, y]")
    at_float: list[float] | None
    crossings: int = Field(description="portal crossings between cells")
    itinerary: list[int] | None = Field(description="the cells visited, 1-based; null when "
                                                    "long, see itinerary_head")
    itinerary_length: int | None = Field(default=None, description="crossings + 1, when long")
    itinerary_head: list[int] | None = Field(default=None, description="the first legs")
    period: int | None = Field(default=None, description="bounces in one period (trapped)")
    budget: dict[str, int] | None = Field(default=None, description="the budget that ran out "
                                          "(undecided)")
    trace: list[list[str]] | None = Field(default=None, description="bounce points, with trace")
    periodic: bool | None = Field(default=None, description="false: trapped forever without "
                                  "a period (an irrational slope in a component with no "
                                  "opening), with the argument under proof")
    proof: str | None = Field(default=None, description="the argument the code checked for "
                                                        "a trapped start without a period")


class NetworkBatchAnswer(BaseModel):
    """One entry per spec, in order: a decision, or ``{"error": ...}`` in its place."""

    model_config = ConfigDict(extra="allow")

    results: list[NetworkAnswer | ErrorBody]


class OpeningDirectionIn(BaseModel):
    """All the offsets of an opening: its name, a slope and a heading."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_PARTITION_EXAMPLE["start"]]})

    opening: Name
    slope: Slope
    heading: Heading = "up"


class OpeningAngleDirectionIn(BaseModel):
    """All the offsets of an opening, with an angle instead of a slope."""

    model_config = _FORBID

    opening: Name
    angle: Angle
    heading: Heading = "up"


def _direction_tag(value: Any) -> str:
    if isinstance(value, BaseModel):
        value = value.model_dump(exclude_unset=True)
    return "angle" if isinstance(value, dict) and "angle" in value and "slope" not in value \
        else "slope"


OpeningDirection = Annotated[Union[Annotated[OpeningDirectionIn, Tag("slope")],
                                   Annotated[OpeningAngleDirectionIn, Tag("angle")]],
                             Discriminator(_direction_tag)]


class NetworkHeightsSpecIn(BaseModel):
    """A network and an opening start without ``offset``: a partition is over all of the
    opening's offsets."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_PARTITION_EXAMPLE]})

    network: NetworkIn
    start: OpeningDirection


class NetworkIntervalOut(BaseModel):
    """An open interval of offsets with one outcome and one opening reached."""

    model_config = ConfigDict(extra="allow", populate_by_name=True)

    from_: str = Field(alias="from", description="exact low end")
    to: str = Field(description="exact high end")
    from_float: float
    to_float: float
    outcome: OutcomeName
    opening: str | None = Field(description="the opening reached (exit, returned), else null")
    bounces: list[int] = Field(description="[fewest, most] bounces over the interval")
    itinerary: list[int] = Field(description="the cells visited from one offset of it")
    itineraries: int = Field(description="distinct itineraries merged into the interval")


class NetworkPartitionPoint(NetworkAnswer):
    """A single offset between intervals (a corner, or a change of outcome or opening):
    the network decision there."""

    offset: str
    offset_float: float


class NetworkPartitionAnswer(BaseModel):
    """The exact partition of an opening's offsets ``(0, size)``: maximal open intervals
    of one outcome and opening reached, and the points between them."""

    model_config = ConfigDict(extra="allow")

    opening: str
    size: str = Field(description="the opening's size: the offsets are (0, size)")
    intervals: list[NetworkIntervalOut]
    points: list[NetworkPartitionPoint]
    measure: dict[str, str] = Field(description="exact total length of each outcome")
    measure_float: dict[str, float]
    measure_by_opening: dict[str, str] = Field(description="exact total length of the "
                                                           "offsets reaching each opening")
    pieces: int = Field(description="pieces before merging, a measure of the work")
    budget: dict[str, int] | None = Field(default=None, description="the events allowed to "
                                          "each piece (an irrational slope)")


class NetworkPartitionJob(PartitionJob):
    """A partition of an opening's offsets, run as a job (``budget``: events per piece,
    for an irrational slope)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"kind": "partition", "spec": NETWORK_PARTITION_EXAMPLE}]})

    spec: NetworkHeightsSpecIn = Field(description="no start.offset")  # type: ignore[assignment]


class NetworkDecideJob(DecideJob):
    """A network decision run as a job: its whole answer, up to the jobs' cap (``budget``:
    events, for an irrational slope)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"kind": "decide", "spec": RING_EXAMPLE, "trace": 100}]})

    spec: NetworkSpecIn  # type: ignore[assignment]




class DirectionIn(BaseModel):
    """Every free start in one direction: ``slope`` is ``|vx| / |vy|`` (all four pairs of
    signs are searched)."""

    model_config = ConfigDict(extra="forbid")

    slope: RationalSlope


class NetworkDirectionSpecIn(BaseModel):
    """A network and a rational slope: every free start in that direction."""

    model_config = ConfigDict(extra="forbid")

    network: NetworkIn
    start: DirectionIn


class NetworkOrbitsRequest(BaseModel):
    """Trapped periodic orbits of period <= ``period`` bounces in a network, by a complete
    search over candidate starts (docs/networks.md, "Orbits"); ``budget`` caps the engine
    runs."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_ORBITS_EXAMPLE]})

    spec: NetworkDirectionSpecIn
    period: int = Field(ge=1, le=MAX_PERIOD)
    budget: int | None = Field(default=None, ge=1, le=MAX_ORBIT_RUNS,
                               description="engine runs (default 10000)")


class NetworkOrbitsJob(NetworkOrbitsRequest):
    """An orbit search on a network, run as a job (the body of ``/v1/network/orbits``)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"kind": "orbits", **NETWORK_ORBITS_EXAMPLE}]})

    kind: Literal["orbits"]


NetworkJobRequest = Annotated[Union[NetworkPartitionJob, NetworkDecideJob, NetworkOrbitsJob],
                              Field(discriminator="kind")]


NETWORK_ATLAS_EXAMPLE: dict[str, Any] = {
    "spec": {"network": {"t_junction": {"bar": "5", "stem": "3"}},
             "start": {"opening": "west", "heading": "up"}},
    "slopes": ["1/2", "2"]}
NETWORK_PROVE_EXAMPLE: dict[str, Any] = {
    "spec": NETWORK_ATLAS_EXAMPLE["spec"], "slope_range": ["1/2", "2"],
    "quantifier": "for-all", "outcomes": ["exit", "corner"]}

RationalPair = Annotated[list[RationalSlope], Field(min_length=2, max_length=2)]


class OpeningHeadingIn(BaseModel):
    """A start on an opening with a heading only: every offset and every slope of a range."""

    model_config = ConfigDict(extra="forbid")

    opening: Name
    heading: Heading = "up"


class NetworkRangeSpecIn(BaseModel):
    """A network and an opening with a heading (an atlas, or a proof over a slope range)."""

    model_config = ConfigDict(extra="forbid")

    network: NetworkIn
    start: OpeningHeadingIn


class NetworkAtlasRequest(BaseModel):
    """The atlas of one opening over a rational slope range (docs/networks.md, "The
    atlas"); ``budget`` caps the cells."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_ATLAS_EXAMPLE]})

    spec: NetworkRangeSpecIn
    slopes: RationalPair | str = Field(description="[A, B] (or 'A:B'), rational, 0 < A < B")
    budget: int | None = Field(default=None, ge=1, le=MAX_ATLAS_CELLS,
                               description="the most cells (default 20000)")


class NetworkProveRequest(BaseModel):
    """For all / some offsets of an opening (and slopes of ``slope_range``): outcome in S.

    ``outcomes`` lists outcome words and opening names (reaching that opening); at one
    slope the start has ``slope`` (the exact partition decides it), over a range only
    ``opening`` and ``heading`` (the network atlas, ``budget`` its cells).  Z3 encodes
    chains only: ``method`` may only be ``atlas``."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={
        "examples": [NETWORK_PROVE_EXAMPLE]})

    spec: NetworkHeightsSpecIn | NetworkRangeSpecIn
    quantifier: Literal["for-all", "exists"]
    outcomes: list[Name] = Field(min_length=1, max_length=MAX_OPENINGS + 3)
    slope_range: RationalPair | None = None
    method: Literal["atlas"] | None = None
    budget: int | None = Field(default=None, ge=1, le=MAX_ATLAS_CELLS,
                               description="with slope_range: the atlas's most cells")


class NetworkAtlasAnswer(BaseModel):
    """Cells (convex polygons in ``(offset, u)``, ``u = 1/s``, each with one outcome and
    opening reached), edges and vertices; exact areas by outcome and by opening."""

    model_config = ConfigDict(extra="allow")

    opening: str
    size: str
    slopes: list[str]
    area: dict[str, str] = Field(description="exact area by outcome, and the total")
    area_by_opening: dict[str, str]
    complete: bool
    cells: list[dict[str, Any]]
    edges: list[dict[str, Any]]
    vertices: list[dict[str, Any]]
    undecided: list[dict[str, Any]]
    runs: int
