"""Random networks and starts for the agreement tests: T, cross, ring, variable width, grids.

Each draw returns ``(kind, network, start)``; the numbers are small rationals so the
brute-force reference (tests/networks_reference.py) stays fast.
"""

from __future__ import annotations

import random
from fractions import Fraction

from gmpy2 import mpq

from solver.engine import FreeStart
from solver.errors import InvalidInput
from solver.networks import Network, OpeningStart
from solver.networks.constructors import cross, ring, t_junction, variable_width_chain
from tests.networks_reference import Table

KINDS = ("t", "cross", "ring", "width", "grid")


def _q(rng: random.Random, lo: int, hi: int, dens=(1, 2, 3)) -> mpq:
    d = rng.choice(dens)
    return mpq(rng.randint(lo * d, hi * d), d)


def _network(rng: random.Random, kind: str) -> Network:
    if kind == "t":
        w = _q(rng, 1, 2)
        sw = _q(rng, 1, 2)
        bar = sw + _q(rng, 1, 5)
        return t_junction(bar, _q(rng, 1, 4), width=w, stem_width=sw,
                          at=mpq(rng.randint(0, int((bar - sw) * 3)), 3))
    if kind == "cross":
        return cross(*(_q(rng, 1, 4) for _ in range(4)), width=_q(rng, 1, 2))
    if kind == "ring":
        t = _q(rng, 1, 1, (1, 2, 1))
        W, H = 2 * t + _q(rng, 1, 4), 2 * t + _q(rng, 1, 4)
        ports = []
        for n in range(rng.randint(0, 3)):
            side = rng.choice(("south", "east", "north", "west"))
            span = W if side in ("south", "north") else H
            size = min(span / 2, _q(rng, 1, 1, (1, 2, 3)))
            slot = span / size
            offset = size * rng.randint(0, int(slot) - 1)
            ports.append((f"p{n}", side, offset, size))
        return ring(W, H, thickness=t, ports=_apart(ports))
    if kind == "width":
        k = rng.randint(1, 5)
        widths = [_q(rng, 1, 2) for _ in range(k)]
        turns = [rng.choice(("left", "right")) for _ in range(k - 1)]
        lengths = [widths[i + 1] + _q(rng, 0, 3) if i < k - 1 else _q(rng, 1, 3)
                   for i in range(k)]
        return variable_width_chain(lengths, widths, turns)
    return _grid(rng)


def _apart(ports):
    """Drop ports that overlap an earlier one on the same side."""
    kept = []
    for p in ports:
        if all(q[1] != p[1] or q[2] + q[3] <= p[2] or p[2] + p[3] <= q[2] for q in kept):
            kept.append(p)
    return kept


def _grid(rng: random.Random) -> Network:
    """A union of random rectangles on a small grid, 0-3 openings; in 2 of 5 draws the
    rectangles include a frame round a hole (which the others may fill in part)."""
    scale = mpq(1, rng.choice((1, 2, 3)))
    while True:
        rects = []
        if rng.random() < 0.4:
            # a frame round a hole, which the random rectangles below may cut into
            x0, y0 = rng.randint(0, 2), rng.randint(0, 2)
            w, h, t = rng.randint(3, 6), rng.randint(3, 6), 1
            frame = [(x0, y0, x0 + w, y0 + t), (x0, y0 + h - t, x0 + w, y0 + h),
                     (x0, y0 + t, x0 + t, y0 + h - t), (x0 + w - t, y0 + t, x0 + w, y0 + h - t)]
            rects += [tuple(c * scale for c in r) for r in frame]
        for _ in range(rng.randint(0 if rects else 1, 4 if rects else 6)):
            x0, y0 = rng.randint(0, 5), rng.randint(0, 5)
            rects.append((x0 * scale, y0 * scale, (x0 + rng.randint(1, 4)) * scale,
                          (y0 + rng.randint(1, 4)) * scale))
        table = Table(rects, [])
        edges = [("v", e) for e in table.vertical] + [("h", e) for e in table.horizontal]
        rng.shuffle(edges)
        openings = []
        for n, (kind, (c, lo, hi, _)) in enumerate(edges[:rng.randint(0, 3)]):
            a, b = (lo, hi) if rng.random() < 0.6 else (lo, (lo + hi) / 2)
            pa, pb = ((c, a), (c, b)) if kind == "v" else ((a, c), (b, c))
            openings.append((f"o{n}", pa, pb))
        try:
            return Network.build(rects, [(n, tuple(map(_mpq, a)), tuple(map(_mpq, b)))
                                         for n, a, b in openings])
        except InvalidInput:
            continue


def _mpq(f: Fraction) -> mpq:
    return mpq(f.numerator, f.denominator)


def draw(rng: random.Random, kind: str | None = None):
    """A random ``(kind, network, start)``; ``start`` is an opening start or a free start."""
    kind = kind or rng.choice(KINDS)
    while True:
        try:
            net = _network(rng, kind)
            break
        except InvalidInput:  # a self-overlapping chain, ports that do not fit: redraw
            continue
    slope = mpq(rng.randint(1, 5), rng.randint(1, 4))
    if net.openings and rng.random() < 0.7:
        o = rng.choice(net.openings)
        offset = o.size * mpq(rng.randint(1, 11), 12)
        return kind, net, OpeningStart(o.name, offset, slope, rng.choice(("up", "down")))
    while True:
        x0, y0, x1, y1 = rng.choice(net.rectangles)
        point = (x0 + (x1 - x0) * mpq(rng.randint(1, 9), 10),
                 y0 + (y1 - y0) * mpq(rng.randint(1, 9), 10))
        if net.contains_interior(*point):
            break
    velocity = (slope.numerator * rng.choice((1, -1)), slope.denominator * rng.choice((1, -1)))
    return kind, net, FreeStart(point, (mpq(velocity[0]), mpq(velocity[1])))


def reference_start(net: Network, start):
    """The reference's ``(point, velocity)`` for a start (from the opening's geometry)."""
    if isinstance(start, FreeStart):
        return tuple(map(Fraction, start.point)), tuple(map(Fraction, start.velocity))
    o = net.opening(start.opening)
    (nx, ny), (tx, ty) = o.inward, o.tangent
    r = o.right_end
    point = (Fraction(r[0] + start.offset * tx), Fraction(r[1] + start.offset * ty))
    h = 1 if start.heading == "up" else -1
    return point, (Fraction(start.slope * nx + h * tx), Fraction(start.slope * ny + h * ty))


def has_hole(net: Network) -> bool:
    """Whether the complement of the network has a bounded part (flood from the border)."""
    t = Table(net.rectangles, [])
    nx, ny = len(t.xs) - 1, len(t.ys) - 1
    outside = {(i, j) for i in range(nx) for j in range(ny) if not t.inside[i][j]}
    stack = [(i, j) for i, j in outside if i in (0, nx - 1) or j in (0, ny - 1)]
    reached = set()
    while stack:
        cell = stack.pop()
        if cell in reached:
            continue
        reached.add(cell)
        i, j = cell
        stack += [c for c in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)) if c in outside]
    return len(reached) < len(outside)
