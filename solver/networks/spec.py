"""The JSON spec of a network decision (docs/networks.md), validated naming the field.

``{"network": N, "start": S}`` where ``N`` is exactly one of

* ``{"rectangles": [[x0, y0, x1, y1], ...], "openings": [{"name", "from", "to"}, ...]}``
* ``{"chain": {"lengths", "turns", "exit"}}`` (docs/model.md; openings ``entrance``, ``exit``)
* ``{"t_junction": {"bar", "stem", "width"?, "stem_width"?, "at"?}}``
* ``{"cross": {"east", "north", "west", "south", "width"?}}``
* ``{"ring": {"width", "height", "thickness"?, "ports"?: [{"name", "side", "offset", "size"}]}}``
* ``{"variable_width": {"lengths", "widths", "turns"}}``

and ``S`` is an opening start ``{"opening", "offset", "slope" | "angle", "heading"?}`` or a
free start ``{"point": [x, y], "velocity": [vx, vy]}``.  Numbers are read by
:mod:`solver.numbers.parse` (exact text, never evaluated).

A partition of an opening's offsets (:mod:`solver.networks.partition`) reads the same
spec with an opening start without ``offset``: :func:`parse_network_heights_spec`; an
orbit search (:mod:`solver.networks.orbits`) a start ``{"slope"}`` alone:
:func:`parse_network_direction_spec`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.engine import FreeStart
from solver.errors import InvalidInput, InvalidStart, PipeError
from solver.networks.constructors import (
    cross,
    from_chain,
    ring,
    t_junction,
    variable_width_chain,
)
from solver.networks.engine import OpeningStart
from solver.networks.model import Network
from solver.numbers.exact import as_number, from_sympy, is_positive, to_text
from solver.numbers.parse import parse_algebraic, parse_rational
from solver.spec import json_object, parse_chain, parse_heading, parse_slope

__all__ = ["NetworkDirectionSpec", "NetworkHeightsSpec", "NetworkRangeSpec", "NetworkSpec",
           "is_network_spec", "parse_network_direction_spec", "parse_network_heights_spec",
           "parse_network_range_spec", "parse_network_spec"]


@dataclass(frozen=True)
class NetworkSpec:
    """A validated network and start."""

    network: Network
    start: OpeningStart | FreeStart


@dataclass(frozen=True)
class NetworkHeightsSpec:
    """A validated network and an opening start without offset: all its offsets."""

    network: Network
    opening: str
    slope: Any           # a Number: mpq, or an element of a real number field
    heading: str


def is_network_spec(obj: object) -> bool:
    """Whether a request body describes a network (it has a ``network`` member)."""
    return isinstance(obj, Mapping) and "network" in obj


def parse_network_spec(obj: object) -> NetworkSpec:
    net, start = _network_and_start(obj)
    return NetworkSpec(net, parse_network_start(net, start))


def parse_network_heights_spec(obj: object) -> NetworkHeightsSpec:
    """A network spec whose start is an opening, a slope (or angle) and a heading, with no
    ``offset``: a partition is over all of the opening's offsets."""
    net, start = _network_and_start(obj)
    s = json_object(start, "start", {"opening", "offset", "slope", "angle", "heading", "point",
                                     "velocity"}, null_is_absent=False)
    for name in ("offset", "point", "velocity"):
        if name in s:
            raise InvalidStart("must be absent for a partition (it is over all the offsets "
                               "of start.opening)", field=f"start.{name}")
    name = _opening_name(net, s.get("opening"))
    slope, heading = _direction(s)
    return NetworkHeightsSpec(net, name, slope, heading)


@dataclass(frozen=True)
class NetworkRangeSpec:
    """A validated network, an opening and a heading: every offset and every slope of a
    range (an atlas, :mod:`solver.networks.atlas`, or a proof over it)."""

    network: Network
    opening: str
    heading: str


def parse_network_range_spec(obj: object, *, what: str) -> NetworkRangeSpec:
    """A network spec whose start is ``{"opening", "heading"?}`` only; ``what`` ends the
    message for a start member that must be absent."""
    net, start = _network_and_start(obj)
    s = json_object(start, "start", {"opening", "offset", "slope", "angle", "heading", "point",
                                     "velocity"}, null_is_absent=False)
    for name in ("offset", "slope", "angle", "point", "velocity"):
        if name in s:
            raise InvalidStart(f"must be absent {what}", field=f"start.{name}")
    return NetworkRangeSpec(net, _opening_name(net, s.get("opening")),
                            parse_heading(s.get("heading", "up"), where="start.heading"))


@dataclass(frozen=True)
class NetworkDirectionSpec:
    """A validated network and a rational slope ``|vx| / |vy|``: every free start in
    that direction (an orbit search, :mod:`solver.networks.orbits`)."""

    network: Network
    slope: mpq


def parse_network_direction_spec(obj: object) -> NetworkDirectionSpec:
    """A network spec whose start is only ``{"slope": s}``, a positive rational: the
    horizontal travel per unit of vertical travel, as a chain's slope in its first
    segment.  Every sign pair is searched, so there is no heading."""
    net, start = _network_and_start(obj)
    s = json_object(start, "start", {"slope"}, null_is_absent=False)
    if "slope" not in s:
        raise InvalidStart("is required", field="start.slope")
    slope = _q(s["slope"], "start.slope")
    if not slope > 0:
        raise InvalidStart(f"must be > 0 (got {to_text(slope)})", field="start.slope")
    return NetworkDirectionSpec(net, mpq(slope))


def _network_and_start(obj: object) -> tuple[Network, object]:
    m = json_object(obj, "", {"network", "start"})
    if "network" not in m:
        raise InvalidInput("is required", field="network")
    if "start" not in m:
        raise InvalidStart("is required", field="start")
    return parse_network(m["network"]), m["start"]


def _q(value: object, where: str) -> mpq:
    return mpq(parse_rational(value, field=where))


def _list(value: object, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise InvalidInput("must be a list", field=where)
    return value


def _point(value: object, where: str) -> tuple[mpq, mpq]:
    if not (isinstance(value, list) and len(value) == 2):
        raise InvalidInput("must be [x, y]", field=where)
    return _q(value[0], f"{where}[0]"), _q(value[1], f"{where}[1]")


def _polygon(m: Mapping[str, Any]) -> Network:
    rects = []
    for i, r in enumerate(_list(m.get("rectangles"), "network.rectangles")):
        where = f"network.rectangles[{i}]"
        if not (isinstance(r, list) and len(r) == 4):
            raise InvalidInput("must be [x0, y0, x1, y1]", field=where)
        rects.append(tuple(_q(c, f"{where}[{j}]") for j, c in enumerate(r)))
    openings = []
    for j, o in enumerate(_list(m.get("openings", []), "network.openings")):
        where = f"network.openings[{j}]"
        om = json_object(o, where, {"name", "from", "to"}, null_is_absent=False)
        openings.append((om.get("name"), _point(om.get("from"), f"{where}.from"),
                         _point(om.get("to"), f"{where}.to")))
    return Network.build(rects, openings)  # type: ignore[arg-type]


def _numbers(m: Mapping[str, Any], where: str, required: tuple[str, ...],
             optional: tuple[str, ...]) -> dict[str, mpq]:
    out = {}
    for key in required:
        if key not in m:
            raise InvalidInput("is required", field=f"{where}.{key}")
    for key in (*required, *optional):
        if key in m:
            out[key] = _q(m[key], f"{where}.{key}")
    return out


def _t(m: Mapping[str, Any]) -> Network:
    w = "network.t_junction"
    n = _numbers(json_object(m, w, {"bar", "stem", "width", "stem_width", "at"},
                             null_is_absent=False), w, ("bar", "stem"),
                 ("width", "stem_width", "at"))
    return t_junction(n["bar"], n["stem"], width=n.get("width", 1),
                      stem_width=n.get("stem_width"), at=n.get("at"))


def _cross(m: Mapping[str, Any]) -> Network:
    w = "network.cross"
    arms = ("east", "north", "west", "south")
    n = _numbers(json_object(m, w, {*arms, "width"}, null_is_absent=False), w, arms, ("width",))
    return cross(*(n[a] for a in arms), width=n.get("width", 1))


def _ring(m: Mapping[str, Any]) -> Network:
    w = "network.ring"
    mm = json_object(m, w, {"width", "height", "thickness", "ports"}, null_is_absent=False)
    n = _numbers(mm, w, ("width", "height"), ("thickness",))
    ports = []
    for j, p in enumerate(_list(mm.get("ports", []), f"{w}.ports")):
        where = f"{w}.ports[{j}]"
        pm = json_object(p, where, {"name", "side", "offset", "size"}, null_is_absent=False)
        pn = _numbers(pm, where, ("offset", "size"), ())
        ports.append((pm.get("name"), pm.get("side"), pn["offset"], pn["size"]))
    return ring(n["width"], n["height"], thickness=n.get("thickness", 1),
                ports=ports)  # type: ignore[arg-type]


def _width(m: Mapping[str, Any]) -> Network:
    w = "network"
    mm = json_object(m, "network.variable_width", {"lengths", "widths", "turns"},
                     null_is_absent=False)
    lengths = [_q(x, f"{w}.lengths[{i}]")
               for i, x in enumerate(_list(mm.get("lengths"), f"{w}.lengths"))]
    widths = [_q(x, f"{w}.widths[{i}]")
              for i, x in enumerate(_list(mm.get("widths"), f"{w}.widths"))]
    return variable_width_chain(lengths, widths, _list(mm.get("turns", []), f"{w}.turns"))


def _chain(m: Mapping[str, Any]) -> Network:
    try:
        return from_chain(parse_chain(m))
    except PipeError as exc:
        raise exc.at("network") from None


_KINDS: dict[str, Callable[[Mapping[str, Any]], Network]] = {
    "chain": _chain, "t_junction": _t, "cross": _cross,
    "ring": _ring, "variable_width": _width,
}


def parse_network(obj: object) -> Network:
    """A network from its JSON (module docstring)."""
    if not isinstance(obj, Mapping):
        raise InvalidInput("must be a JSON object", field="network")
    given = sorted(set(obj) & ({"rectangles"} | set(_KINDS)))
    if len(given) != 1:
        raise InvalidInput("give exactly one of rectangles (with openings), "
                           + ", ".join(sorted(_KINDS)), field="network")
    if given[0] == "rectangles":
        m = json_object(obj, "network", {"rectangles", "openings"}, null_is_absent=False)
        return _polygon(m)
    json_object(obj, "network", {given[0]}, null_is_absent=False)
    return _KINDS[given[0]](obj[given[0]])


def parse_network_start(net: Network, obj: object) -> OpeningStart | FreeStart:
    """An opening start or a free start in ``net``, validated against it."""
    if isinstance(obj, Mapping) and ("point" in obj or "velocity" in obj):
        return _free_start(net, obj)
    s = json_object(obj, "start", {"opening", "offset", "slope", "angle", "heading"},
                    null_is_absent=False)
    name = _opening_name(net, s.get("opening"))
    if "offset" not in s:
        raise InvalidStart("is required", field="start.offset")
    offset = _q(s["offset"], "start.offset")
    size = net.opening(name).size  # type: ignore[arg-type]
    if not 0 < offset < size:
        raise InvalidStart(f"must satisfy 0 < offset < {to_text(size)}", field="start.offset")
    slope, heading = _direction(s)
    return OpeningStart(name, as_number(offset, getattr(slope, "field", None)), slope, heading)


def _opening_name(net: Network, name: object) -> str:
    names = [o.name for o in net.openings]
    if name not in names:
        raise InvalidStart(f"must name an opening (one of: {', '.join(names) or 'none'})",
                           field="start.opening")
    assert isinstance(name, str)
    return name


def _direction(s: Mapping[str, Any]) -> tuple[Any, str]:
    """The slope (a Number) and the heading of an opening start."""
    expr, where = parse_slope(s)
    slope, _ = from_sympy(expr, where=where)
    return slope, parse_heading(s.get("heading", "up"))


def _free_start(net: Network, start: Mapping[str, Any]) -> FreeStart:
    s = json_object(start, "start", {"point", "velocity"}, null_is_absent=False)
    x, y = _point(s.get("point"), "start.point")
    velocity = s.get("velocity")
    if not (isinstance(velocity, list) and len(velocity) == 2):
        raise InvalidStart("must be [vx, vy]", field="start.velocity")
    v = [parse_algebraic(c, field=f"start.velocity[{j}]") for j, c in enumerate(velocity)]
    for j, c in enumerate(v):
        if c == 0:
            raise InvalidStart("must be nonzero", field=f"start.velocity[{j}]")
    if not net.contains_interior(x, y):
        raise InvalidStart("must lie strictly inside the network", field="start.point")
    import sympy

    slope, field = from_sympy(sympy.radsimp(abs(v[0]) / abs(v[1])), where="start.velocity")
    signs = [1 if is_positive(c) else -1 for c in v]
    one = as_number(1, field)
    return FreeStart((as_number(x, field), as_number(y, field)),
                     (signs[0] * slope, signs[1] * one))
