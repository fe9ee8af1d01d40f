"""The one edge parser: a whole request of any kind, validated once, naming each field.

``parse_query(obj, kind=..., options=..., bounds=...)`` validates a request and returns a
frozen, typed query.  The CLI, the HTTP routes and the workers all call it, so one fault
gets one field path and one message whatever the entry point.

``obj`` is the request's JSON *body*, as ``POST /v1/<kind>`` takes it:

=============  ==================================================  ===================
kind           body                                                options
=============  ==================================================  ===================
``decide``     a spec with ``start.y0`` (or a free start)          ``budget``, ``trace``
``partition``  a spec without ``y0``: ``start`` = slope, heading    ``budget``
``render``     a spec, with or without ``y0``                      (none)
``map``        a chain and ``start`` = ``{"heading"}`` only        ``slopes`` [A, B, N]
``prove``      ``{"spec", "quantifier", "outcomes", "slope_range",  (none: in the body)
               "steps", "limits"}``
``orbits``     ``{"spec", "period", "limits"}``                    (none: in the body)
``search``     ``{"heading": "up" | "down" | "both"}``             (none)
``network``    a network spec (docs/networks.md): ``network`` and  ``budget``, ``trace``
               ``start`` (on an opening, or free)
``atlas``      ``{"spec", "slopes", "budget"}``: ``spec`` = chain   (none: in the body)
               and ``start`` = ``{"heading"}``, ``slopes`` [A, B]
``guarantee``  the same body as ``atlas``                          (none: in the body)
=============  ==================================================  ===================

and ``network_partition``: a network spec whose start is ``{"opening", "slope" | "angle",
"heading"}`` with no ``offset`` (the partition of that opening's offsets), option
``budget``; ``network_orbits``: ``{"spec", "period", "budget"}`` with a network spec whose
start is ``{"slope"}`` (rational), the complete orbit search of
:mod:`solver.networks.orbits`, ``budget`` its engine runs.

A ``prove`` body over a ``slope_range`` may name its ``method``: ``"atlas"`` (the default:
complete, :mod:`solver.atlas.prove`, with ``budget`` its cell budget) or ``"z3"`` (the
bounded unrolling, with ``steps`` its depth; giving ``steps`` alone chooses it).

``options`` are the request's parameters outside the body: the HTTP query string, or the
CLI's flags (``pipechain decide --budget 5`` is ``options={"budget": 5}``).  A fault in an
option is named by the option (``budget``); a fault in the body by its dotted path
(``start.heading``, ``spec.chain.lengths[2]``), after ``where`` (the body's own place in
a larger request, such as ``spec`` for a partition job).  ``bounds`` gives the defaults
and maxima of the budgets (:class:`solver.budgets.Bounds`; the CLI passes
``Bounds.from_env()``, the server its settings' bounds).

The CLI builds the same bodies from a spec file and its flags, with
``bounds=Bounds.from_env()``, and prints :func:`solver.answer.answer_json` of the query
(``pipechain map`` draws :func:`solver.answer.escape_map` and prints
:func:`solver.answer.map_json`; an error prints :func:`solver.answer.error_json`)::

    decide FILE --budget B [--trace [--trace-cap T]]
        parse_query(spec, kind="decide", options={"budget": B, "trace": T (10000) or None})
    partition FILE --budget B
        parse_query(spec, kind="partition", options={"budget": B})
        (a spec with a ``network`` member: kind="network_partition")
    prove FILE --for-all S | --exists S [--slope-range A:B --steps N] [--timeout-ms --rlimit]
        parse_query({"spec": spec, "quantifier": "for-all" | "exists",
                     "outcomes": S.split(","), "slope_range": [A, B] or None,
                     "steps": N, "limits": {"timeout_ms": t, "rlimit": r}}, kind="prove")
    orbits FILE --period P [--timeout-ms --rlimit]
        parse_query({"spec": spec, "period": P, "limits": {...}}, kind="orbits")
        (a spec with a ``network`` member: {"spec", "period", "budget"}, kind="network_orbits")
    render FILE                 parse_query(spec, kind="render")
    map FILE --slopes A:B:N     parse_query(spec, kind="map", options={"slopes": [A, B, N]})
    search --heading H          parse_query({"heading": H}, kind="search")
    atlas FILE --slopes A:B [--budget N]
        parse_query({"spec": spec, "slopes": "A:B", "budget": N}, kind="atlas")
    guarantee FILE --slopes A:B [--budget N]
        parse_query({"spec": spec, "slopes": "A:B", "budget": N}, kind="guarantee")

(``A:B`` and ``A:B:N`` are read by the CLI's range type, exact ends as text; ``None``
options and request members count as absent, so a flag left out takes the layered default
of :mod:`solver.budgets`; inside a chain or a start a ``null`` is an error, as the schema
says.  :func:`cli.io.answer_each` does this for every spec of a file.)

>>> q = parse_query({"chain": {"lengths": ["5"], "exit": "right"},
...                  "start": {"y0": "1/2", "slope": "1"}}, kind="decide")
>>> type(q).__name__, q.spec.heading, q.crossings
('DecideQuery', 'up', 100000)
>>> parse_query({"chain": {"lengths": ["5"]}, "start": {"heading": "sideways"}}, kind="map",
...             options={"slopes": ["1", "2", "3"]})
Traceback (most recent call last):
solver.errors.InvalidStart: start.heading: must be 'up' or 'down' (got 'sideways')
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, TypeGuard

from gmpy2 import mpq

from solver.budgets import Bounds, Budgets, bounded_int
from solver.engine import EntranceStart, FreeStart
from solver.errors import InvalidChain, InvalidInput, InvalidNumber, InvalidStart, PipeError
from solver.geometry import Chain
from solver.numbers.exact import is_rational, to_text
from solver.numbers.parse import parse_rational, plain_rational
from solver.spec import (
    Spec,
    json_object,
    parse_chain,
    parse_heading,
    parse_spec,
    refuse_network,
)

__all__ = [
    "KINDS",
    "MAX_ATLAS_CELLS",
    "MAX_MAP_COLUMNS",
    "MAX_PERIOD",
    "MAX_STEPS",
    "METHODS",
    "OUTCOMES",
    "AtlasQuery",
    "DecideQuery",
    "GuaranteeQuery",
    "MapQuery",
    "NetworkAtlasQuery",
    "NetworkDecideQuery",
    "NetworkOrbitsQuery",
    "NetworkPartitionQuery",
    "NetworkProveQuery",
    "OrbitsQuery",
    "PartitionQuery",
    "ProveQuery",
    "Query",
    "RenderQuery",
    "SearchQuery",
    "parse_query",
]

MAX_PERIOD = 64          # period bound of an orbit search
DEFAULT_ORBIT_RUNS = 10_000   # engine runs of a network's orbit search
MAX_ORBIT_RUNS = 100_000
MAX_STEPS = 1000         # unrolling depth of a slope-range proof
MAX_MAP_COLUMNS = 2000   # slopes of an escape map
OUTCOMES = ("exit", "returned", "corner")   # what a proof may quantify over
QUANTIFIERS = ("for-all", "exists")
# a bounded unrolling is on the rational range itself (the complete search takes any ends)
ALGEBRAIC_STEPS = ("a bounded unrolling needs rational range ends; leave steps out (the "
                   "complete search and the atlas take ends a + b*sqrt(d))")
METHODS = ("atlas", "z3")   # how a slope range is proved: complete atlas, bounded Z3
MAX_ATLAS_CELLS = 100_000   # cells of one atlas (a request; the solver allows more)


@dataclass(frozen=True)
class DecideQuery:
    """Decide one start: the spec, the crossing budget and the trace length (or None)."""

    spec: Spec
    crossings: int
    trace: int | None


@dataclass(frozen=True)
class NetworkDecideQuery:
    """Decide one start in a network (docs/networks.md): the spec, the event budget and
    the trace length (or None)."""

    spec: Any            # a solver.networks.spec.NetworkSpec
    events: int
    trace: int | None = None


@dataclass(frozen=True)
class NetworkPartitionQuery:
    """Partition the offsets of one opening of a network (docs/networks.md): the spec
    and the event budget of each piece (irrational slopes)."""

    spec: Any            # a solver.networks.spec.NetworkHeightsSpec
    events: int


@dataclass(frozen=True)
class NetworkOrbitsQuery:
    """Trapped periodic orbits of a network at a rational slope, by the complete search
    of :mod:`solver.networks.orbits`: the spec (a network and ``start.slope``), the
    period bound and the budget of engine runs."""

    spec: Any            # a solver.networks.spec.NetworkDirectionSpec
    period: int
    runs: int
    canonical: dict[str, Any]


@dataclass(frozen=True)
class NetworkAtlasQuery:
    """The atlas of one opening of a network over a rational slope range
    (:mod:`solver.networks.atlas`): the spec, the range and the cell budget."""

    spec: Any            # a solver.networks.spec.NetworkRangeSpec
    slopes: tuple[mpq, mpq]
    budget: int
    canonical: dict[str, Any]


@dataclass(frozen=True)
class NetworkProveQuery:
    """For all / some offsets of an opening (and slopes of ``slope_range``), outcome or
    opening reached in S (:mod:`solver.networks.prove`): at one slope from the network
    partition (``events`` its budget per piece), over a range from the network atlas
    (``cells`` its budget)."""

    network: Any         # a solver.networks.model.Network
    opening: str
    heading: str
    slope: Any           # a Number, or None over a range
    quantifier: str
    outcomes: tuple[str, ...]
    slope_range: tuple[mpq, mpq] | None
    cells: int
    events: int
    canonical: dict[str, Any]


@dataclass(frozen=True)
class PartitionQuery:
    """Partition all entry heights of a spec without ``y0``."""

    spec: Spec
    crossings: int


@dataclass(frozen=True)
class RenderQuery:
    """Draw a spec: its trajectory (with ``y0``) or its partition strip (without)."""

    spec: Spec


@dataclass(frozen=True)
class MapQuery:
    """The escape map: a chain and a heading, partitioned at each slope of a grid."""

    chain: Chain
    heading: str
    slopes: tuple[mpq, ...]


@dataclass(frozen=True)
class ProveQuery:
    """Z3: for all / some entry heights (and slopes in ``slope_range``), outcome in S.

    At a fixed slope ``slope`` is rational and ``slope_range`` is None; over a range
    ``slope`` is None and ``steps`` is the unrolling depth (None: the solver's default).
    ``canonical`` is the normalized request (exact strings), which keys the job store.
    """

    chain: Chain
    heading: str
    slope: mpq | None
    quantifier: str
    outcomes: tuple[str, ...]
    slope_range: tuple[Any, Any] | None   # rationals, or a + b*sqrt(d) of one field
    steps: int | None
    budgets: Budgets
    canonical: dict[str, Any]
    method: str | None = None     # over a range: "atlas" or "z3"; None at a fixed slope
    cells: int | None = None      # the atlas's cell budget (method "atlas")


@dataclass(frozen=True)
class AtlasQuery:
    """The exact atlas of ``(0, 1) x [A, B]`` in ``(y0, slope)``: a chain, a heading, the
    slope range and the cell budget; ``canonical`` is the normalized spec."""

    chain: Chain
    heading: str
    slopes: tuple[Any, Any]       # rationals, or numbers a + b*sqrt(d) of one field
    budget: int
    canonical: dict[str, Any]


@dataclass(frozen=True)
class GuaranteeQuery(AtlasQuery):
    """The slopes of ``[A, B]`` that guarantee escape, read off the atlas of the range."""


@dataclass(frozen=True)
class OrbitsQuery:
    """Z3: trapped periodic orbits of period <= ``period`` at a rational slope."""

    spec: Spec
    period: int
    budgets: Budgets


@dataclass(frozen=True)
class SearchQuery:
    """The headings a counterexample sweep runs over."""

    headings: tuple[str, ...]


Query = (DecideQuery | NetworkDecideQuery | NetworkPartitionQuery | NetworkOrbitsQuery
         | NetworkAtlasQuery | NetworkProveQuery | PartitionQuery | RenderQuery | MapQuery
         | ProveQuery | OrbitsQuery | SearchQuery | AtlasQuery | GuaranteeQuery)

KINDS = ("atlas", "decide", "guarantee", "map", "network", "network_atlas", "network_orbits",
         "network_partition", "network_prove", "orbits", "partition", "prove", "render",
         "search")

_OPTIONS: dict[str, frozenset[str]] = {
    "decide": frozenset({"budget", "trace"}), "partition": frozenset({"budget"}),
    "render": frozenset(), "map": frozenset({"slopes"}), "prove": frozenset(),
    "orbits": frozenset(), "search": frozenset(), "atlas": frozenset(),
    "guarantee": frozenset(), "network": frozenset({"budget", "trace"}),
    "network_partition": frozenset({"budget"}), "network_orbits": frozenset(),
    "network_atlas": frozenset(), "network_prove": frozenset(),
}


def parse_query(obj: object, *, kind: str, options: Mapping[str, object] | None = None,
                bounds: Bounds | None = None, where: str = "") -> Query:
    """Validate the request ``obj`` of ``kind`` (see the module docstring) into a query.

    Raises an :class:`~solver.errors.InvalidInput` whose ``field`` names the fault.
    """
    if kind not in _OPTIONS:
        raise InvalidInput(f"unknown kind {kind!r} (allowed: {', '.join(KINDS)})",
                           field="kind")
    given = {k: v for k, v in options.items() if v is not None} if options else {}
    unknown = sorted(set(given) - _OPTIONS[kind]) if given else []
    if unknown:
        allowed = ", ".join(sorted(_OPTIONS[kind])) or "none"
        raise InvalidInput(f"unknown option (allowed: {allowed})", field=unknown[0])
    chosen = bounds if bounds is not None else Bounds()
    try:
        query: Query = _PARSERS[kind](obj, given, chosen)
    except PipeError as exc:
        if exc.root in _OPTIONS[kind]:
            raise  # an option is named by itself, not under the body's place
        raise exc.at(where) from None
    return query


def _decide(obj: object, options: Mapping[str, object], bounds: Bounds) -> DecideQuery:
    crossings = bounds.crossings(options.get("budget"))
    trace = bounds.trace(options.get("trace"))
    spec = plain_entrance_spec(obj)
    return DecideQuery(spec if spec is not None else parse_spec(obj, joints=True), crossings,
                       trace)


@functools.lru_cache(maxsize=256)
def _slope_literal(text: str) -> mpq | None:
    """:func:`~solver.numbers.parse.plain_rational` of a slope text of at most 64
    characters, the last 256 remembered: a server's requests repeat a few slopes at many
    heights."""
    return plain_rational(text)


_ENTRANCE_KEYS = frozenset({"y0", "slope", "heading"})


def is_plain_entrance(start: Any) -> TypeGuard[dict[str, Any]]:
    """Whether ``start`` has the shape of an entrance start by slope: a ``dict`` with
    ``y0`` and ``slope``, besides them at most ``heading``, which is ``"up"`` or ``"down"``
    (the numbers themselves are not read here)."""
    if type(start) is not dict or not start.keys() <= _ENTRANCE_KEYS or \
            "y0" not in start or "slope" not in start:
        return False
    heading = start.get("heading", "up")
    return type(heading) is str and heading in ("up", "down")
_SPEC_KEYS = frozenset({"chain", "start"})


def plain_entrance_spec(obj: object) -> Spec | None:
    """:func:`~solver.spec.parse_spec`'s spec of a plain entrance decision, read directly;
    None for any other body (the caller then asks ``parse_spec``, which names the fault).

    Plain: a ``dict`` of exactly ``chain`` (a ``dict`` without ``joints``, or with them
    ``null``) and ``start``, a ``dict`` of ``y0`` and ``slope``, each
    a plain literal string (:func:`~solver.numbers.parse.plain_rational`: ``p``, ``p/q``,
    ``p.d``), ``0 < y0 < 1`` and ``slope > 0``, and optionally ``heading``, ``"up"`` or
    ``"down"``.  ``parse_spec`` reads such a body the same way, step for step: no network,
    no joints, the chain from the same memo (:func:`~solver.spec.parse_chain`, whose error
    comes first there too, as here), the slope and the height by ``plain_rational`` (its
    rational parser gives the same value for a plain literal), no field, the same
    ``start_json``; only the questions whose answers are known here are skipped (the
    sympy-free number readers' fallbacks, the positivity test's dispatch, the key checks).
    ``tests/property/test_plain_spec.py`` compares the two on random bodies.
    """
    if type(obj) is not dict or obj.keys() != _SPEC_KEYS:
        return None
    start = obj["start"]
    if not is_plain_entrance(start):
        return None
    heading = start.get("heading", "up")
    chain_obj = obj["chain"]
    if type(chain_obj) is not dict or chain_obj.get("joints") is not None:
        return None  # parse_spec reads the joints first
    chain = parse_chain(chain_obj)
    text = start["slope"]
    slope = _slope_literal(text) if type(text) is str and len(text) <= 64 else \
        plain_rational(text)
    y0 = plain_rational(start["y0"])
    if slope is None or y0 is None or not slope > 0 or not 0 < y0 < 1:
        return None
    return Spec(chain, slope, None, EntranceStart(y0, slope, heading), heading,
                (("heading", heading), ("slope", to_text(slope))), None)


def _network(obj: object, options: Mapping[str, object], bounds: Bounds
             ) -> NetworkDecideQuery:
    """A network decision (docs/networks.md); the budget counts events, as crossings."""
    from solver.networks.spec import parse_network_spec

    return NetworkDecideQuery(parse_network_spec(obj), bounds.crossings(options.get("budget")),
                              bounds.trace(options.get("trace")))


def _network_partition(obj: object, options: Mapping[str, object], bounds: Bounds
                       ) -> NetworkPartitionQuery:
    """A partition of an opening's offsets; the budget counts each piece's events."""
    from solver.networks.spec import parse_network_heights_spec

    return NetworkPartitionQuery(parse_network_heights_spec(obj),
                                 bounds.crossings(options.get("budget")))


def _network_orbits(obj: object, options: Mapping[str, object], bounds: Bounds
                    ) -> NetworkOrbitsQuery:
    """An orbit search on a network: ``{"spec", "period", "budget"}``, ``budget`` the
    engine runs (at most ``MAX_ORBIT_RUNS``)."""
    from solver.networks.spec import parse_network_direction_spec

    m = json_object(obj, "", {"spec", "period", "budget"})
    spec_obj = _required(m, "spec")
    period = bounded_int(_required(m, "period"), where="period", lo=1, hi=MAX_PERIOD)
    runs = DEFAULT_ORBIT_RUNS
    if m.get("budget") is not None:
        runs = bounded_int(m["budget"], where="budget", lo=1, hi=MAX_ORBIT_RUNS)
    try:
        spec = parse_network_direction_spec(spec_obj)
    except PipeError as exc:
        raise exc.at("spec") from None
    canonical = {"network": spec.network.as_json(), "start": {"slope": to_text(spec.slope)}}
    return NetworkOrbitsQuery(spec, period, runs, canonical)


def _network_range(obj: object, what: str) -> Any:
    """A network spec whose start is an opening and a heading (fields under ``spec``)."""
    from solver.networks.spec import parse_network_range_spec

    try:
        return parse_network_range_spec(obj, what=what)
    except PipeError as exc:
        raise exc.at("spec") from None


def _network_atlas(obj: object, options: Mapping[str, object], bounds: Bounds
                   ) -> NetworkAtlasQuery:
    """``{"spec", "slopes", "budget"}``: a network's atlas over a rational range."""
    m = json_object(obj, "", {"spec", "slopes", "budget"})
    spec_obj = _required(m, "spec")
    value = _required(m, "slopes")
    slopes = _rational_pair(value.split(":") if isinstance(value, str) else value, "slopes",
                            "[A, B] of rationals (on the command line A:B)")
    budget = _cells(m.get("budget"))
    spec = _network_range(spec_obj, "for an atlas (it is over offsets and slopes)")
    canonical = {"network": spec.network.as_json(),
                 "start": {"opening": spec.opening, "heading": spec.heading}}
    return NetworkAtlasQuery(spec, slopes, budget, canonical)


def _network_prove(obj: object, options: Mapping[str, object], bounds: Bounds
                   ) -> NetworkProveQuery:
    """A ``prove`` body whose spec is a network (:mod:`solver.networks.prove`).

    Without ``slope_range`` the start is ``{"opening", "slope" | "angle", "heading"}``
    and the network partition decides it; with it, ``{"opening", "heading"}`` and the
    network atlas (``budget`` its cells).  Z3 encodes chains only: ``method`` "z3",
    ``steps`` and ``limits`` are refused, naming the field.
    """
    from solver.networks.prove import outcome_set
    from solver.networks.spec import parse_network_heights_spec

    m = json_object(obj, "", {"spec", "quantifier", "outcomes", "slope_range", "steps",
                              "limits", "method", "budget"})
    spec_obj = _required(m, "spec")
    quantifier = _choices(_required(m, "quantifier"), "quantifier", QUANTIFIERS)
    given = _required(m, "outcomes")
    if not (isinstance(given, list) and all(isinstance(v, str) for v in given)):
        raise InvalidInput("must be a list of outcomes and opening names", field="outcomes")
    if m.get("method") not in (None, "atlas"):
        raise InvalidInput("a network is proved by its exact partition or atlas; Z3 encodes "
                           "chains only (method 'z3' is not available on networks)",
                           field="method")
    for name in ("steps", "limits"):
        if m.get(name) is not None:
            raise InvalidInput("does not apply to a network (no Z3 query: the exact "
                               "partition or atlas decides it)", field=name)
    if m.get("slope_range") is not None:
        rng = _rational_pair(m["slope_range"], "slope_range", "[A, B] of rationals")
        spec = _network_range(spec_obj, "when slope_range is given")
        net, opening, heading, slope = spec.network, spec.opening, spec.heading, None
        start: dict[str, Any] = {"opening": opening, "heading": heading}
        cells = _cells(m.get("budget"))
    else:
        if m.get("budget") is not None:
            raise InvalidInput("applies only with slope_range (the atlas's cells)",
                               field="budget")
        try:
            hs = parse_network_heights_spec(spec_obj)
        except PipeError as exc:
            raise exc.at("spec") from None
        net, opening, heading, slope, rng = hs.network, hs.opening, hs.heading, hs.slope, None
        start = {"opening": opening, "slope": to_text(slope), "heading": heading}
        cells = _cells(None)
    outcomes = tuple(sorted(outcome_set(net, given)))
    canonical = {"network": net.as_json(), "start": start}
    return NetworkProveQuery(net, opening, heading, slope, quantifier, outcomes, rng, cells,
                             bounds.crossings(None), canonical)


def _over_heights(spec: Spec, what: str) -> Spec:
    """``spec`` must be an entrance start without ``y0`` (a query over all heights)."""
    if isinstance(spec.start, FreeStart):
        raise InvalidStart(f"{what} is over entry heights: give slope and heading, not a free "
                           "start", field="start.point")
    if spec.start is not None:
        raise InvalidStart(f"must be absent for {what}", field="start.y0")
    return spec


def _partition(obj: object, options: Mapping[str, object], bounds: Bounds) -> PartitionQuery:
    crossings = bounds.crossings(options.get("budget"))
    return PartitionQuery(_over_heights(parse_spec(obj, need_y0=False), "a partition"),
                          crossings)


def _render(obj: object, options: Mapping[str, object], bounds: Bounds) -> RenderQuery:
    spec = parse_spec(obj, need_y0=False, joints=True)
    if spec.joints is not None and spec.start is None:
        raise InvalidChain("the partition strip (a render without start.y0) is not drawn with "
                           "circular joints yet: give start.y0 to draw the trajectory",
                           field="chain.joints")
    return RenderQuery(spec)


def chain_and_heading(obj: object, *, what: str) -> tuple[Chain, str]:
    """A spec whose start gives only ``heading``: the chain and the heading.

    ``what`` ends the message for a start member that must be absent.
    """
    refuse_network(obj)
    m = json_object(obj, "", {"chain", "start"})
    if "chain" not in m:
        raise InvalidChain("is required", field="chain")
    if "start" not in m:
        raise InvalidStart("is required", field="start")
    start = json_object(m["start"], "start", {"heading", "y0", "slope", "angle", "point",
                                              "velocity"}, null_is_absent=False)
    for name in ("y0", "slope", "angle", "point", "velocity"):
        if name in start:
            raise InvalidStart(f"must be absent {what}", field=f"start.{name}")
    chain = parse_chain(m["chain"])
    return chain, parse_heading(start.get("heading", "up"), where="start.heading")


def _rational_pair(value: object, where: str, shape: str) -> tuple[mpq, mpq]:
    if not (isinstance(value, list | tuple) and len(value) == 2):
        raise InvalidInput(f"must be {shape}", field=where)
    lo, hi = (mpq(parse_rational(x, field=f"{where}[{j}]")) for j, x in enumerate(value))
    if not 0 < lo < hi:
        raise InvalidInput(f"must satisfy 0 < A < B (got {to_text(lo)}, {to_text(hi)})",
                           field=where)
    return lo, hi


def _slope_grid(value: object) -> tuple[mpq, ...]:
    if isinstance(value, str):
        value = value.split(":")
    if not (isinstance(value, list | tuple) and len(value) == 3):
        raise InvalidInput("must be [A, B, N] (on the command line A:B:N)", field="slopes")
    lo, hi = _rational_pair(list(value[:2]), "slopes", "[A, B, N]")
    n = value[2]
    if isinstance(n, str) and n.isdigit():
        n = int(n)
    n = bounded_int(n, where="slopes[2]", lo=2, hi=MAX_MAP_COLUMNS)
    return tuple(lo + (hi - lo) * mpq(j, n - 1) for j in range(n))


def _map(obj: object, options: Mapping[str, object], bounds: Bounds) -> MapQuery:
    if "slopes" not in options:
        raise InvalidInput("is required: [A, B, N]", field="slopes")
    slopes = _slope_grid(options["slopes"])
    chain, heading = chain_and_heading(obj, what="for an escape map (it is over slopes)")
    return MapQuery(chain, heading, slopes)


def _choices(value: object, where: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        listed = " or ".join(repr(a) for a in allowed)
        raise InvalidInput(f"must be {listed} (got {value!r})", field=where)
    assert isinstance(value, str)
    return value


def _outcomes(value: object) -> tuple[str, ...]:
    if not (isinstance(value, list) and 1 <= len(value) <= len(OUTCOMES)):
        raise InvalidInput(f"must be a list of 1 to {len(OUTCOMES)} of {', '.join(OUTCOMES)}",
                           field="outcomes")
    return tuple(sorted({_choices(v, f"outcomes[{j}]", OUTCOMES) for j, v in enumerate(value)}))


def _required(m: Mapping[str, Any], name: str) -> Any:
    if name not in m:
        raise InvalidInput("is required", field=name)
    return m[name]


def _rational_slope(spec: Spec, what: str) -> mpq:
    if spec.field is not None:
        raise InvalidStart(what, field="start.slope")
    return mpq(spec.slope)


def _prove(obj: object, options: Mapping[str, object], bounds: Bounds) -> ProveQuery:
    m = json_object(obj, "", {"spec", "quantifier", "outcomes", "slope_range", "steps",
                              "limits", "method", "budget"})
    spec_obj = _required(m, "spec")
    quantifier = _choices(_required(m, "quantifier"), "quantifier", QUANTIFIERS)
    outcomes = _outcomes(_required(m, "outcomes"))
    budgets = bounds.budgets_for(m.get("limits"), where="limits")
    steps = m.get("steps")
    if m.get("slope_range") is not None:
        rng = _slope_pair(m["slope_range"], where="slope_range")
        method, cells = _method(m)
        if steps is not None:
            steps = bounded_int(steps, where="steps", lo=1, hi=MAX_STEPS)
            if not all(is_rational(x) for x in rng):
                raise InvalidInput(ALGEBRAIC_STEPS, field="steps")
        try:
            chain, heading = chain_and_heading(spec_obj, what="when slope_range is given")
        except PipeError as exc:
            raise exc.at("spec") from None
        canonical = {"chain": chain.as_json(), "start": {"heading": heading}}
        return ProveQuery(chain, heading, None, quantifier, outcomes, rng, steps, budgets,
                          canonical, method, cells)
    for name in ("steps", "method", "budget"):
        if m.get(name) is not None:
            raise InvalidInput("applies only with slope_range (a fixed slope finds its own "
                               "depth)", field=name)
    try:
        spec = _over_heights(parse_spec(spec_obj, need_y0=False), "a proof")
        slope = _rational_slope(spec, "Z3 queries at a fixed slope need a rational slope; "
                                      "give an irrational one as a slope range")
    except PipeError as exc:
        raise exc.at("spec") from None
    return ProveQuery(spec.chain, spec.heading, slope, quantifier, outcomes, None, None,
                      budgets, spec.canonical())


def _method(m: Mapping[str, Any]) -> tuple[str, int | None]:
    """The route of a slope-range proof and the atlas's cell budget (module docstring)."""
    given = m.get("method")
    method = _choices(given, "method", METHODS) if given is not None else (
        "z3" if m.get("steps") is not None else "atlas")
    if method == "atlas":
        if m.get("steps") is not None:
            raise InvalidInput("applies only with method 'z3' (the atlas needs no depth)",
                               field="steps")
        return method, _cells(m.get("budget"))
    if m.get("budget") is not None:
        raise InvalidInput("applies only with method 'atlas' (Z3's search has no cell budget)",
                           field="budget")
    return method, None


def _cells(value: object) -> int:
    if value is None:
        # here, not at the top: a decide need not import the atlas package (CLI start)
        from solver.atlas.atlas import DEFAULT_CELLS

        return DEFAULT_CELLS
    return bounded_int(value, where="budget", lo=1, hi=MAX_ATLAS_CELLS)


def _slope_pair(value: object, where: str = "slopes") -> tuple[Any, Any]:
    """``[A, B]`` (or ``"A:B"``) of an atlas, a guarantee or a proof over a slope range
    (``where`` names the field): each end a rational or a number ``a + b*sqrt(d)``, both
    in one field, ``0 < A < B``.

    An algebraic end is read by the whitelist parser (never sympify) and kept exact: the
    atlas's side ``u = 1/B`` is then a line with coefficients in ``Q(sqrt d)``, and
    ``certcheck.atlas`` compares such numbers exactly (by squaring), so a proof over the
    range is still certified.  An end of higher degree (``cbrt(2)``) is refused, naming
    the end: the checker knows quadratic numbers only.
    """
    if isinstance(value, str):
        value = value.split(":")
    if not (isinstance(value, list | tuple) and len(value) == 2):
        raise InvalidInput("must be [A, B] (on the command line A:B)", field=where)
    (lo, f_lo), (hi, f_hi) = (_slope_end(x, f"{where}[{j}]") for j, x in enumerate(value))
    if f_lo is not None and f_hi is not None and f_lo is not f_hi \
            and getattr(f_lo, "d", None) is not None and f_lo.d == f_hi.d:
        # two generators of one Q(sqrt d) (sqrt(2)/2 and sqrt(2)): B in A's
        from solver.numbers.quadratic import Quadratic

        hi, f_hi = Quadratic(f_lo, hi.a, hi.b), f_lo
    if f_lo is not None and f_hi is not None and f_lo is not f_hi:
        raise InvalidInput("algebraic ends must lie in one field Q(sqrt d) (give both in "
                           "terms of the same square root, or one end rational)",
                           field=where)
    if not 0 < lo < hi:
        raise InvalidInput(f"must satisfy 0 < A < B (got {to_text(lo)}, {to_text(hi)})",
                           field=where)
    return lo, hi


def _slope_end(x: object, field: str) -> tuple[Any, Any]:
    """One range end and its number field (``None`` for a rational)."""
    try:
        return mpq(parse_rational(x, field=field)), None
    except InvalidNumber as exc:
        if not isinstance(x, str):
            raise
        not_rational = exc
    from solver.numbers import from_sympy, parse_algebraic
    from solver.numbers.quadratic import Quadratic

    try:
        number, number_field = from_sympy(parse_algebraic(x, field=field), where=field)
    except InvalidNumber:
        raise not_rational from None   # not a number at all: the rational parser's words
    if number_field is not None and not isinstance(number, Quadratic):
        raise InvalidNumber(f"{x} is algebraic of degree more than 2: a range end must be "
                            "rational or a + b*sqrt(d) (what the certificate checker "
                            "reads)", field=field)
    return number, number_field


def _atlas(obj: object, options: Mapping[str, object], bounds: Bounds) -> AtlasQuery:
    m = json_object(obj, "", {"spec", "slopes", "budget"})
    spec_obj = _required(m, "spec")
    slopes = _slope_pair(_required(m, "slopes"))
    budget = _cells(m.get("budget"))
    try:
        chain, heading = chain_and_heading(spec_obj, what="for an atlas (it is over slopes "
                                                          "and heights)")
    except PipeError as exc:
        raise exc.at("spec") from None
    canonical = {"chain": chain.as_json(), "start": {"heading": heading}}
    return AtlasQuery(chain, heading, slopes, budget, canonical)


def _guarantee(obj: object, options: Mapping[str, object], bounds: Bounds) -> GuaranteeQuery:
    q = _atlas(obj, options, bounds)
    return GuaranteeQuery(q.chain, q.heading, q.slopes, q.budget, q.canonical)


def _orbits(obj: object, options: Mapping[str, object], bounds: Bounds) -> OrbitsQuery:
    m = json_object(obj, "", {"spec", "period", "limits"})
    spec_obj = _required(m, "spec")
    period = bounded_int(_required(m, "period"), where="period", lo=1, hi=MAX_PERIOD)
    budgets = bounds.budgets_for(m.get("limits"), where="limits")
    try:
        spec = _over_heights(parse_spec(spec_obj, need_y0=False), "an orbit search")
        _rational_slope(spec, "orbit search needs a rational slope")
    except PipeError as exc:
        raise exc.at("spec") from None
    return OrbitsQuery(spec, period, budgets)


def _search(obj: object, options: Mapping[str, object], bounds: Bounds) -> SearchQuery:
    m = json_object(obj, "", {"heading"})
    heading = _choices(m.get("heading", "up"), "heading", ("up", "down", "both"))
    return SearchQuery(("up", "down") if heading == "both" else (heading,))


_PARSERS: dict[str, Any] = {
    "decide": _decide, "network": _network, "network_partition": _network_partition,
    "network_orbits": _network_orbits, "network_atlas": _network_atlas,
    "network_prove": _network_prove,
    "partition": _partition, "render": _render,
    "map": _map, "prove": _prove, "orbits": _orbits, "search": _search, "atlas": _atlas,
    "guarantee": _guarantee,
}
