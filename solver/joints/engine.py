"""The engine for chains with circular joints: straight parts, square ends, annuli.

The state is ``(i, part, u, w, sigma, tau, r)`` in the frame of segment ``i`` (the frames
of the square chain, :mod:`solver.geometry`), with ``r = |du| / |dw|`` the along-distance
per unit across.  ``part`` is ``STRAIGHT`` (``u`` in ``[a_i, b_i]``), ``END`` (the junction
square of a square turn, or the End Block of a side exit), or ``JOINT`` / ``JOINT_BACK``
(a quarter annulus crossed forward / back: the one crossing that lands on a mouth).

* A straight part is folded in O(1) (one floor), as in :mod:`solver.engine.unfold`.
* An END square holds at most two reflections (:mod:`solver.engine.junction`'s argument).
* A joint is crossed in O(1) by :func:`solver.joints.annulus.cross`.

Numbers are exact until the first bounce on a circular wall, then ``arb`` balls.  Every
comparison is certified (:func:`solver.joints.balls.sign`); an undecided one raises
``Uncertain`` and :func:`run_joints` reruns the whole walk at twice the precision, up to
``MAX_PREC`` bits, after which the answer is ``undecided`` and names the precision.
Equalities (a corner hit, a landing exactly on a wall) are decided exactly while the
numbers are exact; between balls an equality is never certain, so it ends ``undecided``.

**Free starts.** A free start ``(point, velocity)`` in a straight part or a square end
(not in or beside a circular joint: refused, naming ``start.point``) is walked the same
way from its local state.  While the numbers are exact, the state at each part boundary
is recorded: the first repeat is one period exactly (the walk is the invertible
first-return map of the chain engine's argument), and the answer is ``trapped`` with the
bounces of one period and ``at`` the first bounce point.  After a circular wall has
turned the robot into balls, no repeat can be certain: an orbit that reaches no opening
within ``budget`` crossings is ``undecided``, naming the budget.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from solver.engine import EntranceStart, FreeStart, Outcome
from solver.errors import InvalidStart
from solver.joints import annulus
from solver.joints.balls import Uncertain, ball, floor, is_ball, sign
from solver.joints.chain import JointChain
from solver.numbers.exact import Algebraic, as_number

__all__ = ["MAX_PREC", "START_PREC", "JointDecision", "run_joints"]

STRAIGHT, END, JOINT, JOINT_BACK = 0, 1, 2, 3
START_PREC = 64
# Each bouncing joint roughly multiplies the balls' radii by a constant (bench/joints.py:
# about 8 bits a joint on staircases of radius 1/2), so a chain of 1,000 joints needs some
# 8,000 bits; the cap leaves room for MAX_SEGMENTS = 1,000 segments over HTTP
MAX_PREC = 32768


@dataclass(frozen=True)
class JointDecision:
    """The answer for one start in a chain with joints.

    ``at_exact`` says whether ``at`` is an exact point (else it is an ``arb`` ball pair);
    ``precision`` is the working precision (bits) that decided every comparison, or the
    highest one tried for ``undecided``.
    """

    outcome: Outcome
    bounces: int
    at: tuple[Any, Any] | None
    at_exact: bool
    crossings: int
    itinerary: tuple[tuple[int, str], ...]
    precision: int
    budget: dict[str, int] | None = None
    trace: tuple[tuple[Any, Any], ...] | None = None
    period: int | None = None


def run_joints(jc: JointChain, start: EntranceStart | FreeStart, *, budget: int = 100_000,
               max_prec: int = MAX_PREC, trace_cap: int | None = None) -> JointDecision:
    """Decide ``start`` in ``jc``: outcome and bounces certified, ``at`` exact or a ball.

    ``trace_cap`` records the first that many bounce points (global, exact or balls) in
    ``trace``: in a straight part the ``j``-th bounce is ``(across0 + j) * r`` along from
    its start (the fold's own count says how many), in a joint the annulus gives its
    points, in a square end each step is one.  The path is straight between them.
    """
    if not isinstance(start, EntranceStart | FreeStart):
        raise TypeError("circular joints take entrance starts and free starts")
    prec = START_PREC
    while True:
        try:
            from solver.numbers.certified import precision
            with precision(prec):
                return _walk(jc, start, prec, budget, trace_cap)
        except Uncertain:
            if prec >= max_prec:
                return JointDecision(Outcome.UNDECIDED, 0, None, False, 0, (), prec,
                                     budget={"precision": prec})
            prec *= 2


class _Walk:
    def __init__(self, trace_cap: int | None = None) -> None:
        self.bounces = 0
        self.crossings = 0
        self.itinerary: list[tuple[int, str]] = []
        self.cap = trace_cap or 0
        self.trace: list[tuple[int, Any, Any]] = []    # (segment, u, w) of each bounce

    def room(self) -> int:
        return self.cap - len(self.trace)

    def point(self, i: int, u: Any, w: Any) -> None:
        if self.room() > 0:
            self.trace.append((i, u, w))

    def visit(self, i: int, sigma: int) -> None:
        leg = (i + 1, "forward" if sigma > 0 else "backward")
        if not self.itinerary or self.itinerary[-1] != leg:
            self.itinerary.append(leg)


def free_state(jc: JointChain, start: FreeStart) -> tuple[int, int, Any, Any, int, int, Any]:
    """``(i, part, u, w, sigma, tau, r)`` of a free start, or :class:`InvalidStart`.

    The point must lie strictly inside a straight part ``a_i <= u <= b_i`` or a square
    end ``u > b_i`` (a square turn's junction, the last segment's End Block): there the
    pipe with joints is the square chain's pipe.  A point in or beside a circular joint
    is refused (the annulus would need its own starting state).
    """
    chain = jc.chain
    x, y = start.point
    vx, vy = start.velocity
    for i in range(chain.k):
        f = chain.frames[i]
        u, w = f.to_local(x, y)
        length = chain.lengths[i]
        if not (0 < w < 1 and (0 < u < length or (i > 0 and u == 0))):  # type: ignore[operator]
            continue
        a, b = jc.straight(i)
        du = vx * f.e_u[0] + vy * f.e_u[1]
        dw = vx * f.e_w[0] + vy * f.e_w[1]
        sigma, tau = sign(du), sign(dw)
        r = abs(du) / abs(dw)
        if a <= u <= b:  # type: ignore[operator]
            return i, STRAIGHT, u, w, sigma, tau, r
        if u > b and (i == chain.k - 1 or jc.radii[i] is None):  # type: ignore[operator]
            return i, END, u, w, sigma, tau, r
        raise InvalidStart("must lie in a straight part or a square junction of the pipe: a "
                           "free start in or beside a circular joint is not supported yet",
                           field="start.point")
    raise InvalidStart("must lie strictly inside the pipe", field="start.point")


def _walk(jc: JointChain, start: EntranceStart | FreeStart, prec: int, budget: int,
          trace_cap: int | None = None) -> JointDecision:
    chain = jc.chain
    k = chain.k
    free = isinstance(start, FreeStart)
    field_ = next((c.field for c in (start.velocity if free else (start.slope,))  # type: ignore[union-attr]
                   if isinstance(c, Algebraic)), None)
    one = as_number(1, field_)
    lengths = [as_number(x, field_) for x in chain.lengths]
    verts = [frozenset((as_number(u, field_), w) for u, w in vs) for vs in jc.local_vertices]
    zero = 0 * one
    r: Any
    if isinstance(start, FreeStart):
        i, part, u, w, sigma, tau, r = free_state(jc, start)
        u, w = u * one, w * one
    else:
        i, part = 0, STRAIGHT
        u, w = zero, start.y0 * one
        sigma, tau = 1, (1 if start.heading == "up" else -1)
        r = start.slope
    # a free start keeps its first bounce point (the ``at`` of a periodic orbit)
    walk = _Walk(trace_cap if trace_cap is not None or not free else 1)
    walk.visit(i, sigma)
    seen: dict[tuple[Any, ...], int] | None = {} if free else None
    balls = False

    def lift(x: Any) -> Any:
        return ball(x, prec) if balls else x

    def done(outcome: Outcome, i: int, u: Any, w: Any) -> JointDecision:
        f = chain.frames[i]
        at = tuple(lift(o) + u * eu + w * ew for o, eu, ew in zip(f.origin, f.e_u, f.e_w))
        exact = not balls
        trace = (tuple(_global(chain, j, pu, pw, prec) for j, pu, pw in walk.trace)
                 if trace_cap is not None else None)
        return JointDecision(outcome, walk.bounces, at, exact, walk.crossings,
                             tuple(walk.itinerary), prec, trace=trace)

    while True:
        length = lift(lengths[i])
        if part == STRAIGHT:
            a, b = jc.straight(i)
            target = lift(as_number(b, field_) if sigma > 0 else as_number(a, field_))
            dist = target - u if sigma > 0 else u - target
            w0, tau0 = w, tau
            w, tau, n = _fold(w, tau, dist / r)
            walk.bounces += n
            _straight_points(walk, i, u, w0, sigma, tau0, r, n, lift(one))
            u = target
            if _on_wall(w) and sign(dist) > 0:
                side = 0 if sign(w) == 0 else 1
                if (u, side) in verts[i]:
                    return done(Outcome.CORNER, i, u, w)
                walk.bounces += 1
                walk.point(i, u, w)
                tau = -tau
            if sigma > 0:
                if i == k - 1:
                    if chain.exit == "end":
                        return done(Outcome.EXIT, i, u, w)
                    part = END
                elif jc.radii[i] is None:
                    part = END
                else:
                    part = JOINT
                continue
            if i == 0:
                return done(Outcome.RETURNED, i, u, w)
            if jc.radii[i - 1] is None:
                i, u, w, sigma, tau = _back(chain, lift(lengths[i - 1]), i, w, tau,
                                            lift(one))
                r = lift(one) / r
                part = END
            else:
                part = JOINT_BACK
                continue
        elif part == END:
            c = length - 1
            event, u, w, sigma, tau = _square(walk, i, u, w, sigma, tau, c, length, r,
                                              verts[i], chain.open_sides[i], lift(zero),
                                              lift(one))
            if event == "corner":
                return done(Outcome.CORNER, i, u, w)
            if event == "back":
                part = STRAIGHT
                continue
            if i == k - 1:
                return done(Outcome.EXIT, i, u, w)
            i, u, w, sigma, tau = _forward(chain, length, i, u, sigma, tau, lift(zero))
            r = lift(one) / r
            part = STRAIGHT
        else:
            # a joint, forward (JOINT) or back (JOINT_BACK), to the mouth of a straight part
            crossing = _joint_forward if part == JOINT else _joint_back
            i, u, w, sigma, tau, r, n = crossing(jc, i, w, tau, r, prec, walk)
            walk.bounces += n
            balls = balls or is_ball(w)
            if _on_wall(w):
                # it arrives on a wall exactly at the mouth, moving into it
                if (u, 0 if w == 0 else 1) in verts[i]:
                    walk.crossings += 1
                    walk.visit(i, sigma)
                    return done(Outcome.CORNER, i, u, w)
                walk.bounces += 1
                walk.point(i, u, w)
                tau = -tau
            part = STRAIGHT
        walk.crossings += 1
        walk.visit(i, sigma)
        if seen is not None and not balls:
            key = (i, part, u, w, sigma, tau, r)
            if key in seen:
                return _periodic(chain, walk, walk.bounces - seen[key], prec, trace_cap)
            seen[key] = walk.bounces
        if walk.crossings >= budget:
            return JointDecision(Outcome.UNDECIDED, walk.bounces, None, False,
                                 walk.crossings, tuple(walk.itinerary), prec,
                                 budget={"crossings": budget})


def _periodic(chain: Any, walk: _Walk, period: int, prec: int, trace_cap: int | None
              ) -> JointDecision:
    """``trapped``: the exact state repeated after ``period`` bounces; ``at`` is the
    first bounce point, which lies on the orbit (the map is invertible)."""
    assert walk.trace, "a periodic orbit bounces"
    at = _global(chain, *walk.trace[0], prec)
    exact = not any(is_ball(c) for c in at)
    trace = (tuple(_global(chain, j, pu, pw, prec) for j, pu, pw in walk.trace)
             if trace_cap is not None else None)
    return JointDecision(Outcome.TRAPPED, period, at, exact, walk.crossings,
                         tuple(walk.itinerary), prec, trace=trace, period=period)


def _on_wall(w: Any) -> bool:
    if is_ball(w):
        # a ball is never certainly on a wall; near one, the fold raised Uncertain
        return False
    return bool(w == 0 or w == 1)


def _fold(w: Any, tau: int, dz: Any) -> tuple[Any, int, int]:
    """:func:`solver.engine.unfold.fold` with certified floors (balls allowed)."""
    if not is_ball(dz) and not dz:
        return w, tau, 0
    if is_ball(dz) and dz.is_zero():
        return w, tau, 0
    z = w + dz if tau > 0 else w - dz
    if tau > 0:
        last = -floor(-z) - 1
        touched = last - floor(w)
    else:
        last = floor(z)
        touched = -floor(-w) - 1 - last
    if last % 2 == 0:
        return z - last, tau, touched
    return last + 1 - z, -tau, touched


def _square(walk: _Walk, i: int, u: Any, w: Any, sigma: int, tau: int, c: Any, length: Any,
            r: Any, vertices: Any, open_side: int, zero: Any, one: Any
            ) -> tuple[str, Any, Any, int, int]:
    """:func:`solver.engine.junction.traverse`, with certified comparisons."""
    level = (zero, one)
    while True:
        along = length - u if sigma > 0 else u - c
        w_target = 1 if tau > 0 else 0
        across = (w_target - w if tau > 0 else w) * r
        d = sign(across - along)
        if d < 0:
            u = u + across if sigma > 0 else u - across
            w = level[w_target]
            if w_target == open_side:
                return "side", u, w, sigma, tau
            walk.bounces += 1
            walk.point(i, u, w)
            tau = -tau
            continue
        u_end = length if sigma > 0 else c
        if d > 0:
            w = w + along / r if tau > 0 else w - along / r
            u = u_end
            if sigma < 0:
                return "back", u, w, sigma, tau
            walk.bounces += 1
            walk.point(i, u, w)
            sigma = -sigma
            walk.visit(i, sigma)
            continue
        u, w = u_end, level[w_target]
        if (u, w_target) in vertices:
            return "corner", u, w, sigma, tau
        walk.bounces += 1
        walk.point(i, u, w)
        if sigma > 0:
            # (L, o) of a junction: the far wall reflects, and the robot is on the open side
            sigma = -sigma
            walk.visit(i, sigma)
            return "side", u, w, sigma, tau
        # (c, 1 - o): the side wall reflects, and the robot is at the straight part's mouth
        tau = -tau
        return "back", u, w, sigma, tau


def _forward(chain: Any, length: Any, i: int, u: Any, sigma: int, tau: int, zero: Any
             ) -> tuple[int, Any, Any, int, int]:
    if chain.turns[i] == "left":
        return i + 1, zero, length - u, tau, -sigma
    return i + 1, zero, u - (length - 1), -tau, sigma


def _back(chain: Any, length: Any, i: int, w: Any, tau: int, one: Any
          ) -> tuple[int, Any, Any, int, int]:
    if chain.turns[i - 1] == "left":
        return i - 1, length - w, one, -tau, -1
    return i - 1, w + (length - 1), 0 * one, tau, 1


def _velocity(sigma: int, tau: int, r: Any) -> tuple[Any, Any]:
    return (r if sigma > 0 else -r), (1 if tau > 0 else -1)


def _directions(du: Any, dw: Any) -> tuple[int, int, Any]:
    s, t = sign(du), sign(dw)
    return s, t, abs(du) / abs(dw)


def _joint_forward(jc: JointChain, i: int, w: Any, tau: int, r: Any, prec: int,
                   walk: _Walk) -> tuple[int, Any, Any, int, int, Any, int]:
    """From the mouth ``u = b_i`` of segment ``i`` through joint ``i`` into ``R(i+1)``."""
    rad = _like(jc.radii[i], w, prec)
    left = jc.chain.turns[i] == "left"
    du, dw = _velocity(1, tau, r)
    if left:
        rho0, vx, vy = 1 + rad - w, -dw, du
    else:
        rho0, vx, vy = w + rad, dw, du
    out = annulus.cross(rad, rho0, vx, vy, prec, points=walk.room())
    for x, y in out.path:
        walk.point(i, *_joint_local(jc, i, x, y, prec))
    rad = _like(rad, out.y, prec)
    if left:
        w2, du2, dw2 = 1 + rad - out.y, -out.vx, -out.vy
    else:
        w2, du2, dw2 = out.y - rad, -out.vx, out.vy
    s, t, r2 = _directions(du2, dw2)
    return i + 1, _like(jc.radii[i], w2, prec), w2, s, t, r2, out.bounces


def _joint_back(jc: JointChain, i: int, w: Any, tau: int, r: Any, prec: int,
               walk: _Walk) -> tuple[int, Any, Any, int, int, Any, int]:
    """From the mouth ``u = a_i`` of segment ``i`` back through joint ``i - 1``."""
    j = i - 1
    rad = _like(jc.radii[j], w, prec)
    left = jc.chain.turns[j] == "left"
    du, dw = _velocity(-1, tau, r)
    # canonical coordinates of joint j, then swapped (x <-> y) to enter at its x-axis mouth
    if left:
        y0, vx, vy = 1 + rad - w, -du, -dw
    else:
        y0, vx, vy = w + rad, -du, dw
    out = annulus.cross(rad, y0, vy, vx, prec, points=walk.room())
    for x, y in out.path:                           # unswapped: joint j's own coordinates
        walk.point(j, *_joint_local(jc, j, y, x, prec))
    rad = _like(rad, out.y, prec)
    x_e, vx_e, vy_e = out.y, out.vy, out.vx        # unswap: the exit is (x_e, 0)
    if left:
        w2, du2, dw2 = 1 + rad - x_e, vy_e, -vx_e
    else:
        w2, du2, dw2 = x_e - rad, vy_e, vx_e
    s, t, r2 = _directions(du2, dw2)
    _a, b = jc.straight(j)
    return j, _like(b, w2, prec), w2, s, t, r2, out.bounces


def _like(value: Any, like: Any, prec: int) -> Any:
    """``value`` (exact) as a ball when ``like`` is one, else in ``like``'s number type."""
    if is_ball(like):
        return ball(value, prec)
    return value + 0 * like


def _joint_local(jc: JointChain, i: int, x: Any, y: Any, prec: int) -> tuple[Any, Any]:
    """Joint ``i``'s canonical point ``(x, y)`` (its centre the origin, the entry mouth on
    ``y = 0``) in the frame of segment ``i``: a left turn maps ``(x, y)`` to
    ``centre + (y, -x)``, a right turn to ``centre + (y, x)``."""
    cu, cw = (ball(c, prec) for c in jc.centre(i))
    if jc.chain.turns[i] == "left":
        return cu + y, cw - x
    return cu + y, cw + x


def _straight_points(walk: _Walk, i: int, u: Any, w: Any, sigma: int, tau: int, r: Any,
                     n: int, one: Any) -> None:
    """The first bounces of a fold from ``(u, w)``: the ``j``-th is ``(across0 + j) * r``
    along, on the wall ``w = 1`` or ``0`` (alternating from the one ``tau`` heads to)."""
    across0 = one - w if tau > 0 else w
    walls = (one, 0 * one) if tau > 0 else (0 * one, one)
    for j in range(min(n, walk.room())):
        along = (across0 + j) * r
        walk.point(i, u + along if sigma > 0 else u - along, walls[j % 2])


def _global(chain: Any, i: int, u: Any, w: Any, prec: int) -> tuple[Any, Any]:
    """Local ``(u, w)`` of segment ``i`` as a global point (balls when either is one)."""
    f = chain.frames[i]
    if is_ball(u) or is_ball(w):
        u, w = ball(u, prec), ball(w, prec)
        return tuple(ball(o, prec) + u * eu + w * ew  # type: ignore[return-value]
                     for o, eu, ew in zip(f.origin, f.e_u, f.e_w))
    return f.to_global(u, w)
