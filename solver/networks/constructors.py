"""Networks built from a few numbers: chains, T-junctions, crosses, rings, variable widths.

Each constructor lays rectangles and names openings, then :meth:`Network.build`
validates the result like any other network.  A chain (docs/model.md) becomes its
segments' rectangles with the openings ``entrance`` and ``exit``; its entrance start is
the opening start on ``entrance`` with ``offset = y0``, and both engines give the same
outcome, bounces and final point on it.
"""

from __future__ import annotations

from collections.abc import Sequence

from gmpy2 import mpq

from solver.engine import EntranceStart
from solver.errors import InvalidNetwork
from solver.geometry import Chain
from solver.networks.engine import OpeningStart
from solver.networks.model import Network, Rect

__all__ = ["SIDES", "chain_start", "cross", "from_chain", "ring", "t_junction",
           "variable_width_chain"]

SIDES = ("south", "east", "north", "west")


def from_chain(chain: Chain) -> Network:
    """The chain's polygon as a network: one rectangle per segment."""
    entrance, exit_ = chain.openings
    return Network.build([chain.box(i) for i in range(chain.k)],
                         [("entrance", *entrance), ("exit", *exit_)])


def chain_start(start: EntranceStart) -> OpeningStart:
    """A chain's entrance start as a start on the network's ``entrance``."""
    return OpeningStart("entrance", start.y0, start.slope, start.heading)


def _positive(value: object, where: str) -> mpq:
    q = mpq(value)  # type: ignore[call-overload]
    if q <= 0:
        raise InvalidNetwork(f"must be > 0 (got {q})", field=where)
    return q


def t_junction(bar: object, stem: object, *, width: object = 1, stem_width: object = None,
               at: object = None) -> Network:
    """A bar ``[0, bar] x [0, width]`` with a stem of length ``stem`` hanging below it.

    The stem is ``[at, at + stem_width] x [-stem, 0]`` (``at`` defaults to the middle).
    Openings: ``west`` and ``east`` (the bar's ends) and ``south`` (the stem's end).
    """
    b = _positive(bar, "network.t_junction.bar")
    s = _positive(stem, "network.t_junction.stem")
    w = _positive(width, "network.t_junction.width")
    sw = _positive(w if stem_width is None else stem_width, "network.t_junction.stem_width")
    x = (b - sw) / 2 if at is None else mpq(at)  # type: ignore[call-overload]
    if not (x >= 0 and x + sw <= b):
        raise InvalidNetwork("the stem must hang from the bar: 0 <= at <= bar - stem_width",
                             field="network.t_junction.at")
    return Network.build([(0, 0, b, w), (x, -s, x + sw, 0)],
                         [("west", (0, 0), (0, w)), ("east", (b, 0), (b, w)),
                          ("south", (x, -s), (x + sw, -s))])


def cross(east: object, north: object, west: object, south: object, *, width: object = 1
          ) -> Network:
    """Four arms of the given lengths around the square ``[0, width]^2``, open at their ends."""
    w = _positive(width, "network.cross.width")
    arms = zip((east, north, west, south), ("east", "north", "west", "south"))
    e, n, ww, s = (_positive(v, f"network.cross.{name}") for v, name in arms)
    return Network.build(
        [(-ww, 0, w + e, w), (0, -s, w, 0), (0, w, w, w + n)],
        [("east", (w + e, 0), (w + e, w)), ("north", (0, w + n), (w, w + n)),
         ("west", (-ww, 0), (-ww, w)), ("south", (0, -s), (w, -s))])


def ring(width: object, height: object, *, thickness: object = 1,
         ports: Sequence[tuple[str, str, object, object]] = ()) -> Network:
    """A rectangular pipe ring: ``[0, width] x [0, height]`` minus its middle (a hole).

    ``ports`` are openings on the outer wall: ``(name, side, offset, size)`` with side one
    of :data:`SIDES` and ``offset`` measured from the side's lower-coordinate end.
    """
    W = _positive(width, "network.ring.width")
    H = _positive(height, "network.ring.height")
    t = _positive(thickness, "network.ring.thickness")
    if not (2 * t < W and 2 * t < H):
        raise InvalidNetwork("the hole needs 2 * thickness < width and < height",
                             field="network.ring.thickness")
    rects: list[Rect] = [(mpq(0), mpq(0), W, t), (mpq(0), H - t, W, H),
                         (mpq(0), t, t, H - t), (W - t, t, W, H - t)]
    openings = []
    for j, (name, side, offset, size) in enumerate(ports):
        where = f"network.ring.ports[{j}]"
        if side not in SIDES:
            raise InvalidNetwork(f"side must be one of {', '.join(SIDES)}", field=f"{where}.side")
        o, z = mpq(offset), _positive(size, f"{where}.size")  # type: ignore[call-overload]
        if side == "south":
            openings.append((name, (o, mpq(0)), (o + z, mpq(0))))
        elif side == "north":
            openings.append((name, (o, H), (o + z, H)))
        elif side == "west":
            openings.append((name, (mpq(0), o), (mpq(0), o + z)))
        else:
            openings.append((name, (W, o), (W, o + z)))
    return Network.build(rects, openings)


def variable_width_chain(lengths: Sequence[object], widths: Sequence[object],
                         turns: Sequence[str]) -> Network:
    """A chain whose segment ``i`` has width ``widths[i]``, open at both ends.

    Segment ``Ri`` is ``[0, Li] x [0, wi]`` in its frame; its junction is its last
    ``w(i+1)`` of length, and ``R(i+1)`` leaves it through the side the turn points to
    (with all widths 1 this is the chain of docs/model.md).  So ``Li >= w(i+1)``.
    Openings: ``entrance`` (the west face of R1) and ``exit`` (the far face of Rk).
    """
    k = len(lengths)
    if k < 1:
        raise InvalidNetwork("needs at least one segment", field="network.lengths")
    if len(widths) != k:
        raise InvalidNetwork(f"needs one width per segment ({k})", field="network.widths")
    if len(turns) != k - 1:
        raise InvalidNetwork(f"needs {k - 1} turns", field="network.turns")
    ls = [_positive(x, f"network.lengths[{i}]") for i, x in enumerate(lengths)]
    ws = [_positive(x, f"network.widths[{i}]") for i, x in enumerate(widths)]
    origin, eu, ew = (mpq(0), mpq(0)), (1, 0), (0, 1)
    rects: list[Rect] = []
    for i in range(k):
        if i:
            t = turns[i - 1]
            length, w_prev, w = ls[i - 1], ws[i - 1], ws[i]
            if length < w:
                raise InvalidNetwork(f"must be >= the next width {w} (it holds the junction)",
                                     field=f"network.lengths[{i - 1}]")
            ox, oy = origin
            if t == "left":
                origin = (ox + length * eu[0] + w_prev * ew[0],
                          oy + length * eu[1] + w_prev * ew[1])
                eu, ew = ew, (-eu[0], -eu[1])
            elif t == "right":
                origin = (ox + (length - w) * eu[0], oy + (length - w) * eu[1])
                eu, ew = (-ew[0], -ew[1]), eu
            else:
                raise InvalidNetwork("must be 'left' or 'right'", field=f"network.turns[{i - 1}]")
        rects.append(_box(origin, eu, ew, ls[i], ws[i]))
    _check_apart(rects)
    first = rects[0]
    ox, oy = origin
    a = (ox + ls[-1] * eu[0], oy + ls[-1] * eu[1])
    b = (a[0] + ws[-1] * ew[0], a[1] + ws[-1] * ew[1])
    return Network.build(rects, [("entrance", (first[0], first[1]), (first[0], first[3])),
                                 ("exit", a, b)])


def _box(origin: tuple[mpq, mpq], eu: tuple[int, int], ew: tuple[int, int], length: mpq,
         width: mpq) -> Rect:
    xs = [origin[0] + u * eu[0] + w * ew[0] for u in (0, length) for w in (0, width)]
    ys = [origin[1] + u * eu[1] + w * ew[1] for u in (0, length) for w in (0, width)]
    return min(xs), min(ys), max(xs), max(ys)


def _check_apart(rects: Sequence[Rect]) -> None:
    """Segments that are not neighbours must not overlap (sweep over x)."""
    order = sorted(range(len(rects)), key=lambda i: rects[i][0])
    active: list[int] = []
    for i in order:
        r = rects[i]
        active = [j for j in active if rects[j][2] > r[0]]
        for j in active:
            s = rects[j]
            if abs(i - j) >= 2 and r[1] < s[3] and s[1] < r[3]:
                raise InvalidNetwork(f"segments {min(i, j) + 1} and {max(i, j) + 1} overlap",
                                     field="network.lengths")
        active.append(i)
