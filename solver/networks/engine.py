"""The network engine: cell by cell, each crossed by folding, through portals.

The robot's state is ``(cell, x, y, sx, sy)`` with the velocity's signs; the ratio
``a = |vx| / |vy|`` (horizontal travel per unit of vertical travel) never changes, since a
reflection only flips a sign.  It may be rational or real algebraic (a number field of
:mod:`solver.numbers`), and nothing is rounded.

**A pass.** In a cell ``[xa, xb] x [ya, yb]`` of height ``H``, with ``sx`` fixed, the
robot runs a horizontal distance ``D`` to the side it moves towards.  Unfolding the two
horizontal lines, it touches them after horizontal distances ``d0 + j * H * a``
(``j = 0, 1, ...``), alternately on the edge it heads for and the other one.  The first
touch that falls on a piece that is not a wall (a portal or an opening, or its end) is
found per piece with one ceiling division: the touches of one edge form an arithmetic
progression of step ``2 * H * a``.  All earlier touches are wall reflections, counted in
one subtraction.  If no such touch comes before the side, the pass ends there: the
vertical position on arrival is one fold (:func:`solver.engine.unfold.fold`), the side
reflects (or is an opening), and the next pass starts.  So a cell costs
``O(pieces)`` per pass, whatever its size and the number of bounces.

**A tall cell** (both sides walls, and ``H * a`` greater than its width ``W``: more side
reflections than horizontal touches) is crossed the other way round: one fold across
the width carries the robot to the horizontal line ahead, where it meets a portal, an
opening, a corner or a wall piece (found by bisection).  Which way a cell is crossed
depends on the cell and ``a`` only, so the events below are a fixed set of sections:
the first repeat of a state is one period exactly.

**Events.** Each portal crossing, each side reflection of a flat cell and each
horizontal wall reflection of a tall cell is an *event*.  Their states
``(cell, x, y, sx, sy)`` form the first-return map of the billiard flow to these
sections, which is invertible.

* For a rational ``a = p/q`` and rational data, scale by ``G``, the lcm of every
  denominator (the network's and the start's), so that every corner and the start are
  integral.  Unfolded, the path is the line ``x = x0 + a (y - y0)`` through the start
  ``(x0, y0)`` of ``((1/G) Z)^2``, and reflections in lines of ``(1/G) Z`` keep the
  lattices below: an event on a horizontal line (``y`` in ``(1/G) Z``) has ``x`` in
  ``(1/(q G)) Z``, one on a side (``x`` in ``(1/G) Z``) has ``y`` in ``(1/(p G)) Z``.
  A boundary segment of length ``l`` holds at most ``l * max(p, q) * G + 1`` of them,
  so there are finitely many event states (:func:`event_bound`).  A start on an
  opening has no preimage inside ``P``, so no state repeats and the robot reaches
  an opening or a corner within that bound, which the engine checks as an invariant.
  A free start repeats its first state when its orbit is periodic: the first repeated
  event state answers ``trapped``, with the bounces of one period.
* An irrational ``a`` has no such bound; the loop stops at an event budget and answers
  ``undecided``, naming the budget (docs/networks.md states why, from an opening, the
  true answer is never ``trapped``).  A free start whose component of cells has no
  opening is instead answered ``trapped`` at once, with no period and the argument
  under ``proof`` (:func:`sealed_trap` checks its three conditions).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import partial
from typing import NamedTuple

from gmpy2 import mpq

from solver.atlas.forms import Form
from solver.engine import FreeStart, Outcome
from solver.engine.unfold import fold
from solver.errors import EngineInvariant, InvalidStart
from solver.networks.cells import OPENING, TOP, Cell
from solver.networks.model import Network
from solver.numbers.exact import Algebraic, Number, as_rational
from solver.symbolic import Affine

__all__ = ["DEFAULT_BUDGET", "ITINERARY_CAP", "SEALED", "NetworkDecision", "OpeningStart",
           "event_bound", "run_network", "sealed_trap"]

DEFAULT_BUDGET = 100_000
ITINERARY_CAP = 10_000   # legs kept: the first cell and the cells entered after it


@dataclass(frozen=True)
class OpeningStart:
    """A start on opening ``opening`` at ``offset`` from its right-hand end, moving in.

    As for a chain's entrance (``y0``, ``slope``, ``heading``): ``slope`` is the travel
    along the inward normal per unit travelled along the opening, and ``heading`` "up" is
    towards the entering traveller's left.  On a chain's entrance this is its start.
    """

    opening: str
    offset: Number
    slope: Number
    heading: str = "up"


@dataclass(frozen=True)
class NetworkDecision:
    """The exact answer for one start in a network. ``opening`` names the one reached."""

    outcome: Outcome
    bounces: int
    at: tuple[Number, Number] | None
    opening: str | None
    crossings: int
    itinerary: tuple[int, ...]              # the cells visited (1-based), at most
                                            # ITINERARY_CAP of them; crossings + 1 in all
    period: int | None = None
    budget: dict[str, int] | None = None
    signs: tuple[int, int] | None = None   # the velocity's signs on leaving by an opening
    trace: tuple[tuple[Number, Number], ...] | None = None   # bounce points, with trace_cap
    proof: str | None = None   # trapped without a period: the argument the code checked
    steps: int | None = None   # the exact steps taken (events stepped and jumps)


def event_bound(net: Network, cells: Sequence[Cell], a: mpq, *denominators: int) -> int:
    """The documented bound on events for a rational ratio ``a`` (module docstring).

    A cell of width ``W`` and height ``H`` has at most ``2 (W + H) M + 4`` lattice points
    on its boundary with ``M = max(p, q) G``, each with four pairs of signs.
    """
    g = net.denominator_lcm
    for d in denominators:
        g = math.lcm(g, int(d))
    q = mpq(a)
    m = max(int(q.numerator), int(q.denominator)) * g
    return 4 * int(net.cell_perimeter * m + 4 * len(cells))


@dataclass
class _Walk:
    bounces: int = 0
    crossings: int = 0
    events: int = 0
    work: int = 0            # exact steps: events stepped and jumps
    itinerary: list[int] = field(default_factory=list)
    first_bounce: tuple[Number, Number] | None = None

    def enter(self, c: int) -> None:
        """Count a portal crossing into cell ``c``; the itinerary keeps its first legs."""
        self.crossings += 1
        if len(self.itinerary) < ITINERARY_CAP:
            self.itinerary.append(c + 1)

    trace_cap: int | None = None
    points: list[tuple[Number, Number]] = field(default_factory=list)

    def bounce_at(self, x: Number, y: Number) -> None:
        """One reflection at ``(x, y)``."""
        self.bounces += 1
        if self.first_bounce is None:
            self.first_bounce = (x, y)
        if self.trace_cap is not None and len(self.points) < self.trace_cap:
            self.points.append((x, y))

    def trace(self) -> tuple[tuple[Number, Number], ...] | None:
        return None if self.trace_cap is None else tuple(self.points)

    def touches(self, n: int, point: Callable[[int], tuple[Number, Number]]) -> None:
        """``n`` reflections at once; ``point(i)`` is the ``i``-th, computed only if needed
        (the first one, and those the trace still has room for)."""
        if n <= 0:
            return
        self.bounces += n
        if self.first_bounce is None:
            self.first_bounce = point(0)
        if self.trace_cap is not None:
            for i in range(min(n, self.trace_cap - len(self.points))):
                self.points.append(point(i))


def cells_of(net: Network) -> tuple[Cell, ...]:
    """The network's cells, computed once per network (:attr:`Network.cells`)."""
    return net.cells


def run_network(net: Network, start: OpeningStart | FreeStart, *,
                budget: int = DEFAULT_BUDGET, trace_cap: int | None = None,
                accelerate: bool = True) -> NetworkDecision:
    """Decide the outcome of ``start`` in ``net`` exactly (module docstring).

    ``budget`` caps the exact steps for an irrational ratio only (an event, or one jump
    of :mod:`solver.networks.accelerate`); rational data is always decided.  With
    ``trace_cap``, the first that many bounce points are kept (``trace``).  With
    ``accelerate=False`` every event is stepped: the reference the jumps are tested
    against, which gives the same answer (within the budget, which then counts events).
    """
    cells = cells_of(net)
    c, x, y, sx, sy, a = _initial_state(net, cells, start)
    rational = not isinstance(a, Algebraic)
    if isinstance(start, FreeStart) and not rational:
        proof = sealed_trap(cells, c, x, y, a)
        if proof is not None:
            return NetworkDecision(Outcome.TRAPPED, 0, None, None, 0, (c + 1,), proof=proof,
                                   trace=() if trace_cap is not None else None)
    # a symbolic offset: an Affine (solver.networks.partition) or, with the slope too,
    # a Form in (offset, s) (solver.networks.atlas)
    symbolic = isinstance(start, OpeningStart) and type(start.offset) in (Affine, Form)
    is_corner = (partial(_symbolic_corner, net.corners, *net.corner_lines) if symbolic
                 else partial(_is_corner, net.corners))
    walk = _Walk(itinerary=[c + 1], trace_cap=trace_cap)
    seen: dict[tuple[object, ...], int] | None = None
    guard: int | None = None
    limit: int | None = None if rational else budget
    came_in = start.opening if isinstance(start, OpeningStart) else None
    if isinstance(start, FreeStart):
        seen = {}
    elif rational:
        # a symbolic start takes the branches of its representative, so the
        # representative's bound holds for its run
        offset = _representative(start.offset)
        dens = [int(offset.denominator)]  # type: ignore[union-attr]
        guard = event_bound(net, cells, _representative(a), *dens)  # type: ignore[arg-type]

    def finish(outcome: Outcome, px: Number, py: Number, name: str | None = None,
               signs: tuple[int, int] | None = None) -> NetworkDecision:
        if outcome is Outcome.EXIT and name == came_in:
            outcome = Outcome.RETURNED
        return NetworkDecision(outcome, walk.bounces, (px, py), name, walk.crossings,
                               tuple(walk.itinerary), signs=signs, trace=walk.trace(),
                               steps=walk.work)

    step = _Stepper(cells, a, is_corner)
    jumps = None
    if accelerate and not symbolic:
        from solver.networks.accelerate import Accelerator, probe_allowance

        jumps = Accelerator(net, step, walk, isinstance(start, FreeStart),
                            probe_allowance(limit))
    while True:
        nxt = step.event(walk, c, x, y, sx, sy)
        if isinstance(nxt, _Stop):
            return finish(*nxt)
        c, x, y, sx, sy, axis = nxt
        walk.events += 1
        walk.work += 1
        if seen is not None:
            key = (c, x, y, sx, sy)
            if key in seen:
                period = walk.bounces - seen[key]
                assert walk.first_bounce is not None, "a periodic orbit bounces"
                return NetworkDecision(Outcome.TRAPPED, period, walk.first_bounce, None,
                                       walk.crossings, tuple(walk.itinerary), period=period,
                                       trace=walk.trace(), steps=walk.work)
            seen[key] = walk.bounces
        if guard is not None and walk.events > guard:
            raise EngineInvariant(f"event bound {guard} exceeded: an engine bug")
        if limit is not None and walk.work >= limit:
            return NetworkDecision(Outcome.UNDECIDED, walk.bounces, None, None,
                                   walk.crossings, tuple(walk.itinerary),
                                   budget={"events": limit}, trace=walk.trace(),
                                   steps=walk.work)
        if jumps is not None:
            landed = jumps.after(c, x, y, sx, sy, axis)
            if landed is not None:
                c, x, y, sx, sy = landed


class _Stop(NamedTuple):
    """An event that ends the run: the outcome, the point, the opening and the signs."""

    outcome: Outcome
    px: Number
    py: Number
    name: str | None = None
    signs: tuple[int, int] | None = None


class _Stepper:
    """One event of the walk (module docstring): :meth:`event` is the engine's loop body.

    It returns the next event state ``(c, x, y, sx, sy, axis)`` (``axis`` 0 when the
    state lies on a horizontal line, ``y`` fixed, and 1 on a side, ``x`` fixed) or a
    :class:`_Stop`.  The plain loop and the jumps of :mod:`solver.networks.accelerate`
    both take their events here, so a jump's probe takes exactly the engine's branches.
    """

    def __init__(self, cells: Sequence[Cell], a: Number, is_corner: Callable[..., bool]
                 ) -> None:
        self.cells, self.a, self.is_corner = cells, a, is_corner
        self.tall: dict[int, bool] = {}

    def event(self, walk: _Walk, c: int, x: Number, y: Number, sx: int, sy: int
              ) -> tuple[int, Number, Number, int, int, int] | _Stop:
        cell = self.cells[c]
        a, is_corner, tall = self.a, self.is_corner, self.tall
        height = cell.yb - cell.ya
        ha = height * a
        side_x = cell.xb if sx > 0 else cell.xa
        run = side_x - x if sx > 0 else x - side_x
        d0 = (cell.yb - y) * a if sy > 0 else (y - cell.ya) * a
        vertical = tall.get(c)
        if vertical is None:
            vertical = tall[c] = (cell.left is None and cell.right is None
                                  and ha > cell.xb - cell.xa)
        best = None if vertical else _first_open_touch(cell, x, sx, sy, d0, ha, run)
        if vertical:
            # a tall cell with two walls: fold across to the horizontal line ahead
            width = cell.xb - cell.xa
            w, tau, n = fold((x - cell.xa) / width, sx, d0 / width)
            walk.touches(n, _side_touches(cell, x, y, sx, sy, a, run))
            px, py, sx = cell.xa + w * width, (cell.yb if sy > 0 else cell.ya), tau
            if is_corner(px, py):
                return _Stop(Outcome.CORNER, px, py)
            edge = TOP if sy > 0 else 0
            piece = _piece_at(cell, edge, px)
            if w == 0 or w == 1:
                # a cell corner that is no polygon corner: the side goes on past it
                if piece is None or piece[2] == OPENING:
                    raise EngineInvariant("a cell corner that is no polygon corner is "
                                          "walled")
                walk.bounce_at(px, py)
                sx = -sx
            if piece is None:
                walk.bounce_at(px, py)
                sy = -sy
                x, y = px, py
            elif piece[2] == OPENING:
                return _Stop(Outcome.EXIT, px, py, piece[3], (sx, sy))  # type: ignore[arg-type]
            else:
                c, x, y = piece[3], px, py  # type: ignore[assignment]
                walk.enter(c)
            return c, x, y, sx, sy, 0
        elif best is not None:
            d, j, edge, kind, target = best
            walk.touches(j, _line_touches(cell, x, sx, sy, d0, ha))
            px = x + d if sx > 0 else x - d
            py = cell.yb if edge == TOP else cell.ya
            if is_corner(px, py):
                return _Stop(Outcome.CORNER, px, py)
            sy = 1 if edge == TOP else -1
            if kind == OPENING:
                return _Stop(Outcome.EXIT, px, py, target, (sx, sy))  # type: ignore[arg-type]
            if d == run:
                # a cell corner that is not a polygon corner: the side goes on past it
                name = cell.right if sx > 0 else cell.left
                if name is not None:
                    return _Stop(Outcome.EXIT, px, py, name, (sx, sy))
                walk.bounce_at(px, py)
                sx = -sx
            c, x, y = target, px, py  # type: ignore[assignment]
            walk.enter(c)
            return c, x, y, sx, sy, 0
        else:
            # no open touch before the side: fold vertically over the run
            w, tau, n = fold((y - cell.ya) / height, sy, run / ha)
            walk.touches(n, _line_touches(cell, x, sx, sy, d0, ha))
            py = cell.ya + w * height
            px = side_x
            if w == 0 or w == 1:
                if is_corner(px, py):
                    return _Stop(Outcome.CORNER, px, py)
                raise EngineInvariant("a cell corner that is no polygon corner sits on a wall")
            name = cell.right if sx > 0 else cell.left
            if name is not None:
                return _Stop(Outcome.EXIT, px, py, name, (sx, tau))
            walk.bounce_at(px, py)
            sx, sy = -sx, tau
            x, y = px, py
        return c, x, y, sx, sy, 1


SEALED = ("trapped forever, not periodic: the start's component of cells (joined by "
          "portals) has no opening, so no opening is ever reached; the slope |vx|/|vy| is "
          "irrational and the start point rational, so the unfolded path, which meets a "
          "rational height only at rational vertical travel s and then has horizontal "
          "travel a*s irrational unless s = 0, meets no corner (a rational point) and never "
          "comes back to its start state")


def sealed_trap(cells: Sequence[Cell], c: int, x: Number, y: Number, a: Number) -> str | None:
    """The proof that a free start is trapped forever without a period, or None.

    It holds when all three are checked: the component of cell ``c`` in the portal graph
    holds no opening piece and no opening side (the robot moves continuously inside
    ``P``, and from one cell to another only through a portal, since a cell's sides are
    walls or openings and a pinch point is a corner); ``a`` is irrational; and the start
    point is rational.  Then the unfolded position after vertical travel ``s`` is
    ``(±(x + a s) + u, ±(y + s) + v)`` with ``u, v`` rational (reflections in rational
    lines).  A corner is rational, so meeting one forces ``s`` rational and then
    ``a s`` rational, so ``s = 0``: the start itself, which is interior.  The same
    computation with the signs equal shows no state recurs: the orbit is not periodic.
    """
    if as_rational(a) is not None:
        return None
    if any(isinstance(v, Algebraic) and as_rational(v) is None for v in (x, y)):
        return None
    seen, stack = {c}, [c]
    while stack:
        cell = cells[stack.pop()]
        if cell.left is not None or cell.right is not None:
            return None
        for edge in cell.edges:
            for _, _, kind, target in edge:
                if kind == OPENING:
                    return None
                if target not in seen:
                    seen.add(target)  # type: ignore[arg-type]
                    stack.append(target)  # type: ignore[arg-type]
    return SEALED


def _line_touches(cell: Cell, x: Number, sx: int, sy: int, d0: Number, ha: Number
                  ) -> Callable[[int], tuple[Number, Number]]:
    """The ``i``-th touch of the horizontal lines in a pass: after ``d0 + i H a``, on the
    edge ahead for even ``i`` and the other one for odd ``i``."""
    def point(i: int) -> tuple[Number, Number]:
        d = d0 + i * ha
        top = (sy > 0) == (i % 2 == 0)
        return (x + d if sx > 0 else x - d), (cell.yb if top else cell.ya)
    return point


def _side_touches(cell: Cell, x: Number, y: Number, sx: int, sy: int, a: Number,
                  run: Number) -> Callable[[int], tuple[Number, Number]]:
    """The ``i``-th touch of the sides in a tall cell: after ``run + i W`` horizontally,
    on the side ahead for even ``i``."""
    width = cell.xb - cell.xa

    def point(i: int) -> tuple[Number, Number]:
        dy = (run + i * width) / a
        ahead = (sx > 0) == (i % 2 == 0)
        return (cell.xb if ahead else cell.xa), (y + dy if sy > 0 else y - dy)
    return point


def _first_open_touch(cell: Cell, x: Number, sx: int, sy: int, d0: Number, ha: Number,
                      run: Number) -> tuple[Number, int, int, int, object] | None:
    """The first touch of a non-wall piece within horizontal distance ``run``.

    Returns ``(d, j, edge, kind, target)``: the distance, the number ``j`` of horizontal
    touches before it (all walls), the edge, and the piece's kind and target.  The pieces
    of both edges are visited in the order the robot passes them (the two edges merged
    by the distance ``lo`` to a piece's near end), from the ones at ``x``; the first piece
    touched on an edge ends that edge's search, and a piece beyond the run or beyond the
    best touch so far ends the search.  So a long edge with many pieces costs only the
    pieces the robot passes over without touching, and no touch count is computed for
    a piece the robot never reaches (for a moving point, :mod:`solver.networks.partition`
    and :mod:`solver.networks.accelerate`, such a count would cut the interval of starts
    at every step of it: two ``lo`` of one point differ by a constant, so merging
    records nothing).
    """
    best: tuple[Number, int, int, int, object] | None = None
    step = 2 * ha
    heads: list[tuple[Number, int, int, Number, bool]] = []
    for edge in (0, 1):
        ahead = (edge == TOP) == (sy > 0)
        first = d0 if ahead else d0 + ha
        if not cell.edges[edge] or first > run:
            continue
        at = bisect_right(cell.starts[edge], x) - 1
        _push(heads, cell, edge, max(0, at) if sx > 0 else at, x, sx, first, ahead)
    while heads:
        lo, edge, n, first, ahead = heads.pop(0 if len(heads) == 1 or
                                              heads[0][0] <= heads[1][0] else 1)
        if lo > run or (best is not None and lo > best[0]):
            break
        p1, p2, kind, target = cell.edges[edge][n]
        if (p2 - x if sx > 0 else x - p1) >= first:
            m = 0 if lo <= first else -math.floor((first - lo) / step)
            d = first + m * step
            if d <= (p2 - x if sx > 0 else x - p1):
                if d <= run and (best is None or d < best[0]):
                    best = (d, 2 * int(m) + (0 if ahead else 1), edge, kind, target)
                continue
        _push(heads, cell, edge, n + sx, x, sx, first, ahead)
    return best


def _push(heads: list[tuple[Number, int, int, Number, bool]], cell: Cell, edge: int, n: int,
          x: Number, sx: int, first: Number, ahead: bool) -> None:
    """Add piece ``n`` of ``edge`` (if it exists) to the heads, with its near end's ``lo``."""
    pieces = cell.edges[edge]
    if 0 <= n < len(pieces):
        lo = pieces[n][0] - x if sx > 0 else x - pieces[n][1]
        heads.append((lo, edge, n, first, ahead))


def _piece_at(cell: Cell, edge: int, x: Number) -> tuple[mpq, mpq, int, object] | None:
    """The non-wall piece of ``edge`` holding ``x``, or None (a wall there)."""
    k = bisect_right(cell.starts[edge], x) - 1
    if k >= 0:
        piece = cell.edges[edge][k]
        if x <= piece[1]:
            return piece
    return None


def _symbolic_corner(corners: frozenset[tuple[mpq, mpq]],
                     rows: dict[mpq, list[mpq]], columns: dict[mpq, list[mpq]],
                     x: Number | Affine, y: Number | Affine) -> bool:
    """:func:`_is_corner` for a point that may move with a symbolic offset.

    An event point lies on a horizontal line (``y`` fixed) or a vertical one (``x``
    fixed).  A moving coordinate is placed among the corners of its line by bisection,
    which compares it with its two neighbours: :class:`~solver.symbolic.Validity` keeps
    each comparison strict on the whole interval (an equality at the representative
    raises :class:`~solver.symbolic.Degenerate`), so no offset of the interval meets a
    corner there.  The atlas's numbers (:mod:`solver.networks.atlas`) do the same over a
    polygon; over a segment of its skeleton a comparison may be an equality all along
    it, and then the point is a corner on the whole segment.
    """
    fx, vx = _fixed(x)
    fy, vy = _fixed(y)
    if fx and fy:
        return _is_corner(corners, vx, vy)
    if not (fx or fy):
        raise EngineInvariant("an event point moves in both coordinates")
    line: Sequence[mpq] = ((rows.get(vy, ()) if vy is not None else ()) if fy
                           else (columns.get(vx, ()) if vx is not None else ()))
    moving = x if fy else y
    k = bisect_right(line, moving)  # type: ignore[arg-type]
    # on a segment of the atlas's skeleton a form may vanish all along it (sign 0): the
    # point then sits on the corner for the whole segment
    return k > 0 and bool(moving == line[k - 1])


def _representative(v: object) -> Number:
    """The value of a symbolic number at its representative (a number is itself)."""
    if type(v) is Affine:
        return v.v  # type: ignore[no-any-return]
    if type(v) is Form:
        return v.r.value(v)  # type: ignore[no-any-return]
    return v  # type: ignore[return-value]


def _fixed(c: Number | Affine | Form) -> tuple[bool, Number | None]:
    """Whether ``c`` is constant over the interval (or the atlas's polygon), and then its
    rational value (None for an irrational one: no corner has it)."""
    if type(c) is Affine:
        if c.b:
            return False, None
        c = c.v
    elif type(c) is Form:
        k = c.constant()
        if k is None:
            return False, None
        c = k
    if isinstance(c, Algebraic):
        return True, as_rational(c)
    return True, c


def _is_corner(corners: frozenset[tuple[mpq, mpq]], x: Number, y: Number) -> bool:
    if isinstance(x, Algebraic):
        x = as_rational(x)  # type: ignore[assignment]
        if x is None:
            return False
    if isinstance(y, Algebraic):
        y = as_rational(y)  # type: ignore[assignment]
        if y is None:
            return False
    return (x, y) in corners


def _initial_state(net: Network, cells: Sequence[Cell], start: OpeningStart | FreeStart
                   ) -> tuple[int, Number, Number, int, int, Number]:
    if isinstance(start, OpeningStart):
        try:
            o = net.opening(start.opening)
        except KeyError:
            raise InvalidStart(f"no opening named {start.opening!r}",
                               field="start.opening") from None
        if not (0 < start.offset < o.size):  # type: ignore[operator]
            raise InvalidStart(f"must be strictly between 0 and the opening's size "
                               f"{o.size}", field="start.offset")
        (rx, ry), (tx, ty), (nx, ny) = o.right_end, o.tangent, o.inward
        x, y = rx + start.offset * tx, ry + start.offset * ty
        h = 1 if start.heading == "up" else -1
        vx, vy = start.slope * nx + h * tx, start.slope * ny + h * ty
    else:
        if not net.contains_interior(*start.point):
            raise InvalidStart("must lie strictly inside the network", field="start.point")
        x, y = start.point
        vx, vy = start.velocity
    sx, sy = (1 if vx > 0 else -1), (1 if vy > 0 else -1)  # type: ignore[operator]
    # |vx| / |vy|, without abs (a Form has none)
    a = (sx * vx) / (sy * vy)  # type: ignore[operator]
    candidates: Sequence[int] = range(len(cells))
    if isinstance(start, OpeningStart):
        candidates = net.opening_cells.get(start.opening, ())
    for k in candidates:
        c = cells[k]
        inside_x = (c.xa <= x < c.xb) if sx > 0 else (c.xa < x <= c.xb)  # type: ignore[operator]
        inside_y = (c.ya <= y < c.yb) if sy > 0 else (c.ya < y <= c.yb)  # type: ignore[operator]
        if inside_x and inside_y:
            return k, x, y, sx, sy, a
    raise InvalidStart("must lie in the network, moving into it", field="start")
