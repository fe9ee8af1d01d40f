"""An independent brute-force reference for networks: a polygon billiard, edge by edge.

It shares nothing with :mod:`solver.networks` but the input (rectangles and named
openings): the region is rebuilt on the grid of every coordinate, its boundary is a list
of labelled unit edges of that grid (wall or an opening's name), its corners are the grid
points whose four cells are not a straight wall, and the robot moves segment by segment
to the nearest boundary edge, in ``fractions.Fraction`` (or quadratic surds).  No slabs, no folding.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from tests.reference import Surd

F = Fraction


@dataclass(frozen=True)
class Result:
    outcome: str                 # exit, corner, trapped
    bounces: int
    at: tuple[Fraction, Fraction]
    opening: str | None = None
    period: int | None = None
    trace: tuple = ()


class Table:
    """The region of ``rects`` on the grid of its coordinates, with labelled boundary edges."""

    def __init__(self, rects, openings):
        rects = [tuple(F(c) for c in r) for r in rects]
        self.openings = [(name, (F(a[0]), F(a[1])), (F(b[0]), F(b[1]))) for name, a, b in openings]
        xs = {r[0] for r in rects} | {r[2] for r in rects}
        ys = {r[1] for r in rects} | {r[3] for r in rects}
        for _, a, b in self.openings:
            xs |= {a[0], b[0]}
            ys |= {a[1], b[1]}
        self.xs, self.ys = sorted(xs), sorted(ys)
        nx, ny = len(self.xs) - 1, len(self.ys) - 1
        inside = [[False] * ny for _ in range(nx)]
        for i in range(nx):
            cx = (self.xs[i] + self.xs[i + 1]) / 2
            for j in range(ny):
                cy = (self.ys[j] + self.ys[j + 1]) / 2
                inside[i][j] = any(r[0] < cx < r[2] and r[1] < cy < r[3] for r in rects)
        self.inside = inside

        def cell(i, j):
            return 0 <= i < nx and 0 <= j < ny and inside[i][j]

        # vertical boundary edges x = xs[i], ys[j]..ys[j+1]; horizontal y = ys[j], xs[i]..
        self.vertical: list[tuple[Fraction, Fraction, Fraction, str | None]] = []
        self.horizontal: list[tuple[Fraction, Fraction, Fraction, str | None]] = []
        for i in range(nx + 1):
            for j in range(ny):
                if cell(i - 1, j) != cell(i, j):
                    x, y0, y1 = self.xs[i], self.ys[j], self.ys[j + 1]
                    self.vertical.append((x, y0, y1, self._label(x, y0, x, y1)))
        for j in range(ny + 1):
            for i in range(nx):
                if cell(i, j - 1) != cell(i, j):
                    y, x0, x1 = self.ys[j], self.xs[i], self.xs[i + 1]
                    self.horizontal.append((y, x0, x1, self._label(x0, y, x1, y)))
        self.corners = set()
        for i in range(nx + 1):
            for j in range(ny + 1):
                ne, nw, sw, se = cell(i, j), cell(i - 1, j), cell(i - 1, j - 1), cell(i, j - 1)
                straight = (ne == nw and sw == se) or (ne == se and nw == sw)
                if not (ne == nw == sw == se) and not straight:
                    self.corners.add((self.xs[i], self.ys[j]))
        for _, a, b in self.openings:
            self.corners |= {a, b}

    def _label(self, x0, y0, x1, y1):
        for name, a, b in self.openings:
            if a[0] == b[0] == x0 == x1 and min(a[1], b[1]) <= y0 and y1 <= max(a[1], b[1]):
                return name
            if a[1] == b[1] == y0 == y1 and min(a[0], b[0]) <= x0 and x1 <= max(a[0], b[0]):
                return name
        return None


def simulate(table: Table, point, velocity, *, max_bounces=100_000, free=False) -> Result:
    """Shoot ``point + t * velocity`` and follow it until an opening, a corner or a loop.

    Coordinates are Fractions; a velocity component may be a :class:`Surd` (a + b sqrt d).
    """
    px, py, vx, vy = (c if isinstance(c, Surd) else F(c) for c in (*point, *velocity))
    bounces = 0
    seen: dict[tuple, int] = {}
    first = None
    trace: list = []
    while bounces <= max_bounces:
        best_t, hits = None, []
        for x, y0, y1, label in table.vertical:
            t = (x - px) / vx
            if t > 0 and (best_t is None or t <= best_t):
                y = py + t * vy
                if y0 <= y <= y1:
                    if best_t is None or t < best_t:
                        best_t, hits = t, []
                    hits.append(("v", label))
        for y, x0, x1, label in table.horizontal:
            t = (y - py) / vy
            if t > 0 and (best_t is None or t <= best_t):
                x = px + t * vx
                if x0 <= x <= x1:
                    if best_t is None or t < best_t:
                        best_t, hits = t, []
                    hits.append(("h", label))
        assert best_t is not None, "the robot left the region: a bug in the reference"
        hx, hy = px + best_t * vx, py + best_t * vy
        if (hx, hy) in table.corners:
            return Result("corner", bounces, (hx, hy), trace=tuple(trace))
        labels = {label for _, label in hits}
        if len(labels - {None}) > 0:
            (name,) = labels - {None}
            return Result("exit", bounces, (hx, hy), opening=name, trace=tuple(trace))
        kinds = {kind for kind, _ in hits}
        assert len(kinds) == 1, "two walls meet at a point that is no corner"
        if "v" in kinds:
            vx = -vx
        else:
            vy = -vy
        px, py = hx, hy
        bounces += 1
        if len(trace) < 200:
            trace.append((px, py))
        if first is None:
            first = (px, py)
        if free:
            state = (px, py, vx > 0, vy > 0)
            if state in seen:
                period = bounces - seen[state]
                return Result("trapped", period, first, period=period, trace=tuple(trace))
            seen[state] = bounces
    raise RuntimeError("reference ran out of bounces")
