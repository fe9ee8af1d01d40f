"""The canonical JSON spec of SPEC.md: validation at the edge, naming the field.

``parse_spec(obj)`` turns a JSON object into a :class:`Spec` (a validated chain, a
start, and the number field of the slope); ``Spec.canonical()`` gives the normalized
JSON back (exact number strings, sorted keys), which also keys the service's store.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from gmpy2 import mpq

from solver.engine import EntranceStart, FreeStart
from solver.errors import InvalidChain, InvalidInput, InvalidStart
from solver.geometry import Chain
from solver.numbers.exact import (
    Number,
    NumberField,
    as_number,
    from_sympy,
    is_positive,
    to_text,
)
from solver.numbers.parse import parse_algebraic, parse_angle, parse_rational, plain_rational
from solver.numbers.surds import parse_surd

if TYPE_CHECKING:
    import sympy

__all__ = ["Spec", "chain_key", "json_object", "parse_chain", "parse_heading", "parse_slope",
           "parse_spec", "refuse_network"]

HEADINGS = ("up", "down")


@dataclass(frozen=True)
class Spec:
    """A validated spec. ``start`` is None when ``y0`` was left out (for a partition)."""

    chain: Chain
    slope: Number
    field: NumberField | None
    start: EntranceStart | FreeStart | None
    heading: str = "up"
    start_json: tuple[tuple[str, Any], ...] = ()
    joints: Any = None      # a solver.joints.JointChain when some joint is circular

    def canonical(self) -> dict[str, Any]:
        """Normalized JSON: exact number strings; keys sort when dumped with sort_keys."""
        start = dict(self.start_json)
        if isinstance(self.start, EntranceStart):
            start["y0"] = to_text(self.start.y0)
        chain = self.chain.as_json()
        if self.joints is not None:
            chain["joints"] = self.joints.joints_json()
        return {"chain": chain, "start": start}


def json_object(obj: object, where: str, allowed: set[str], *, null_is_absent: bool = True
                ) -> Mapping[str, Any]:
    """``obj`` as a JSON object with no key outside ``allowed``; ``where`` is its path.

    A member whose value is ``null`` counts as absent, as the OpenAPI schema says of a
    request's options; inside a chain or a start (``null_is_absent=False``) the schema
    allows no ``null``, and neither does this.

    >>> json_object({"turns": []}, "chain", {"lengths"})
    Traceback (most recent call last):
    solver.errors.InvalidInput: chain.turns: unknown key (allowed: lengths)
    """
    if not isinstance(obj, Mapping):
        raise InvalidInput(f"must be a JSON object (got {type(obj).__name__})", field=where)
    unknown = sorted(set(obj) - allowed)
    if unknown:
        key = f"{where}.{unknown[0]}" if where else unknown[0]
        raise InvalidInput(f"unknown key (allowed: {', '.join(sorted(allowed))})", field=key)
    if not null_is_absent:
        for k, v in obj.items():
            if v is None:
                key = f"{where}.{k}" if where else k
                raise InvalidInput("must not be null (leave the member out)", field=key)
    return {k: v for k, v in obj.items() if v is not None}


def parse_heading(value: object, *, where: str = "start.heading") -> str:
    """The heading of an entrance start: ``"up"`` or ``"down"`` (SPEC.md, "The robot")."""
    if value not in HEADINGS:
        raise InvalidStart(f"must be 'up' or 'down' (got {value!r})", field=where)
    assert isinstance(value, str)
    return value


CIRCULAR_ONLY_IN = ("circular joints are decided by 'decide' and drawn by 'render' with a "
                    "y0 only (not yet by partitions, proofs, orbits, atlases or maps)")


CHAIN_KEY_MAX_TEXT = 4096
"""The most characters of number texts a chain may have to be remembered by
:func:`parse_chain` (so its memo holds at most ``256 * 4096`` characters of keys)."""

ChainKey = tuple[tuple[int | str, ...], tuple[str, ...], str]


def chain_key(obj: object) -> ChainKey | None:
    """A hashable key for a plain chain object, or None when it is not plain.

    Plain: a ``dict`` with ``lengths`` (a list of ``str`` and ``int``, not ``bool``), and
    optionally ``turns`` (a list of ``str``) and ``exit`` (a ``str``), no other member, the
    texts at most :data:`CHAIN_KEY_MAX_TEXT` characters together.  Two plain objects with
    the same key are the same JSON up to the defaults (``turns`` ``[]``, ``exit`` ``"end"``),
    which :func:`parse_chain` and the HTTP model read the same way; so whatever either
    concludes of one holds of the other.

    >>> chain_key({"lengths": ["5/2", 3], "turns": ["left"]})
    (('5/2', 3), ('left',), 'end')
    >>> chain_key({"lengths": [True]}) is None, chain_key({"lengths": [], "joints": []}) is None
    (True, True)
    """
    if type(obj) is not dict or not obj.keys() <= _PLAIN_CHAIN_KEYS:
        return None
    lengths, turns, exit_ = obj.get("lengths"), obj.get("turns", []), obj.get("exit", "end")
    if type(lengths) is not list or type(turns) is not list or type(exit_) is not str:
        return None
    size = len(exit_)
    for x in lengths:
        kind = type(x)
        if kind is str:
            size += len(x)
        elif kind is not int:
            return None
    for t in turns:
        if type(t) is not str:
            return None
        size += len(t)
    if size > CHAIN_KEY_MAX_TEXT:
        return None
    return tuple(lengths), tuple(turns), exit_


_PLAIN_CHAIN_KEYS = frozenset({"lengths", "turns", "exit"})


@functools.lru_cache(maxsize=256)
def _remembered_chain(key: ChainKey) -> Chain:
    """The chain of a plain chain object (:func:`chain_key`); an error is not remembered."""
    lengths, turns, exit_ = key
    return _read_chain({"lengths": list(lengths), "turns": list(turns), "exit": exit_},
                       what=CIRCULAR_ONLY_IN)


def parse_chain(obj: object, *, what: str = CIRCULAR_ONLY_IN) -> Chain:
    """Validate ``{"lengths": [...], "turns": [...], "exit": ...}`` into a :class:`Chain`.

    ``joints`` may be given, but only square ones (the square chain itself): a query that
    reads a chain this way cannot take a circular joint, and refuses one (``what`` says
    where they are taken) rather than ignore it.  :func:`parse_spec` reads circular joints.

    A plain chain object (:func:`chain_key`, no joints) is read once: the chains of the
    last 256 such keys are remembered (the parse is a function of the key, and a
    :class:`Chain` is immutable but for its own caches), so a server deciding many
    starts in one chain parses its lengths once.
    """
    key = chain_key(obj)
    if key is not None:
        return _remembered_chain(key)
    return _read_chain(obj, what=what)


def _read_chain(obj: object, *, what: str) -> Chain:
    m = json_object(obj, "chain", {"lengths", "turns", "exit", "joints"}, null_is_absent=False)
    if "joints" in m:
        from solver.joints import JointChain, parse_joints

        radii = parse_joints(m["joints"])
        chain = parse_chain({key: v for key, v in m.items() if key != "joints"})
        if any(r is not None for r in radii):
            raise InvalidChain(what, field="chain.joints")
        JointChain.build(chain, radii)          # names a wrong count
        return chain
    lengths_obj = m.get("lengths")
    if not isinstance(lengths_obj, list):
        raise InvalidChain("must be a list of exact lengths", field="chain.lengths")
    lengths = [mpq(parse_rational(x, field=f"chain.lengths[{i}]"))
               for i, x in enumerate(lengths_obj)]
    turns = m.get("turns", [])
    if not isinstance(turns, list):
        raise InvalidChain("must be a list of 'left' / 'right'", field="chain.turns")
    exit_ = m.get("exit", "end")
    return Chain.build(lengths, [str(t) if isinstance(t, str) else t for t in turns], exit_)


def parse_slope(start: Mapping[str, Any]) -> tuple[sympy.Expr | Number, str]:
    """The slope of an entrance start, from ``slope`` or ``angle`` (exactly one).

    A plain rational slope (``"3/2"``) comes back as an ``mpq``, and one in a quadratic
    field (``"(1+sqrt(5))/2"``) as its :data:`Number`, both read without sympy
    (:mod:`solver.numbers.surds`); any other slope as a sympy expression.
    """
    if ("slope" in start) == ("angle" in start):
        raise InvalidStart("give exactly one of 'slope' and 'angle'", field="start.slope")
    if "slope" in start:
        expr: sympy.Expr | Number | None = plain_rational(start["slope"])
        if expr is None:
            expr = parse_surd(start["slope"], field="start.slope")
        if expr is None:
            expr = parse_algebraic(start["slope"], field="start.slope")
        where = "start.slope"
    else:
        expr = parse_angle(start["angle"], field="start.angle")
        where = "start.angle"
    if not is_positive(expr):
        raise InvalidStart(f"must be > 0 (got {to_text(expr)})", field=where)
    return expr, where


def refuse_network(obj: object) -> None:
    """A network spec given to a chain's query: the error names the network routes."""
    if isinstance(obj, Mapping) and "network" in obj:
        raise InvalidInput("a network spec (docs/networks.md) is decided by pipechain decide "
                           "(POST /v1/network/decide), partitioned by pipechain partition (POST "
                           "/v1/network/partition), drawn by pipechain render (POST "
                           "/v1/network/render), searched for trapped orbits by pipechain "
                           "orbits (POST /v1/network/orbits), mapped by pipechain atlas (POST "
                           "/v1/network/atlas) and proved by pipechain prove (POST "
                           "/v1/network/prove); this query takes a chain", field="network")


def parse_spec(obj: object, *, need_y0: bool = True, joints: bool = False) -> Spec:
    """Validate a canonical spec (SPEC.md). Raises an :class:`InvalidInput` naming the field.

    ``chain.joints`` (docs/joints.md) may list ``"square"`` joints anywhere; circular ones
    only where the caller takes them (``joints=True``: a decision), else it is an error.
    """
    refuse_network(obj)
    m = json_object(obj, "", {"chain", "start"})
    if "chain" not in m:
        raise InvalidChain("is required", field="chain")
    if "start" not in m:
        raise InvalidStart("is required", field="start")
    chain_obj, joint_chain = m["chain"], None
    if joints and isinstance(chain_obj, Mapping) and chain_obj.get("joints") is not None:
        from solver.joints import JointChain, parse_joints

        radii = parse_joints(chain_obj["joints"])
        chain = parse_chain({key: v for key, v in chain_obj.items() if key != "joints"})
        jc = JointChain.build(chain, radii)     # names a wrong count, a short length
        joint_chain = jc if jc.circular else None
    else:
        chain = parse_chain(chain_obj)
    start = m["start"]
    if isinstance(start, Mapping) and ("point" in start or "velocity" in start):
        spec = _free_spec(chain, start)
        if joint_chain is None:
            return spec
        from solver.joints.engine import free_state

        assert isinstance(spec.start, FreeStart)
        free_state(joint_chain, spec.start)     # names a point in or beside a joint
        return Spec(chain, spec.slope, spec.field, spec.start, spec.heading, spec.start_json,
                    joint_chain)
    s = json_object(start, "start", {"y0", "slope", "angle", "heading"}, null_is_absent=False)
    expr, where = parse_slope(s)
    slope, field = from_sympy(expr, where=where)
    heading = parse_heading(s.get("heading", "up"))
    entrance: EntranceStart | None = None
    if "y0" in s:
        y0 = mpq(parse_rational(s["y0"], field="start.y0"))
        if not 0 < y0 < 1:
            raise InvalidStart(f"must satisfy 0 < y0 < 1 (got {to_text(y0)})", field="start.y0")
        entrance = EntranceStart(as_number(y0, field), slope, heading)
    elif need_y0:
        raise InvalidStart("is required", field="start.y0")
    start_json = (("heading", heading), ("slope", to_text(expr)))
    return Spec(chain, slope, field, entrance, heading, start_json, joint_chain)


def _free_spec(chain: Chain, start: Mapping[str, Any]) -> Spec:
    s = json_object(start, "start", {"point", "velocity"}, null_is_absent=False)
    point, velocity = s.get("point"), s.get("velocity")
    if not (isinstance(point, list) and len(point) == 2):
        raise InvalidStart("must be [x, y]", field="start.point")
    if not (isinstance(velocity, list) and len(velocity) == 2):
        raise InvalidStart("must be [vx, vy]", field="start.velocity")
    x, y = (mpq(parse_rational(c, field=f"start.point[{j}]")) for j, c in enumerate(point))
    v = [parse_algebraic(c, field=f"start.velocity[{j}]") for j, c in enumerate(velocity)]
    for j, c in enumerate(v):
        if c == 0:
            raise InvalidStart("must be nonzero", field=f"start.velocity[{j}]")
    import sympy

    slope_expr = sympy.radsimp(abs(v[0]) / abs(v[1]))
    slope, field = from_sympy(slope_expr, where="start.velocity")
    signs = [1 if is_positive(c) else -1 for c in v]
    if not _inside(chain, x, y):
        raise InvalidStart("must lie strictly inside the pipe", field="start.point")
    one = as_number(1, field)
    vel = (signs[0] * slope, signs[1] * one)
    free = FreeStart((as_number(x, field), as_number(y, field)), vel)
    start_json = (("point", [to_text(x), to_text(y)]), ("velocity", [str(c) for c in v]))
    return Spec(chain, slope, field, free, "up", start_json)


def _inside(chain: Chain, x: mpq, y: mpq) -> bool:
    for i in range(chain.k):
        u, w = chain.frames[i].to_local(x, y)
        if 0 < w < 1 and (0 < u < chain.lengths[i] or (i > 0 and u == 0)):  # type: ignore[operator]
            return True
    return False

