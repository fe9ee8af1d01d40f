"""The step-by-step walk for a rational entrance start, in integers scaled by a common unit.

For a rational slope the engine's positions lie on a lattice (the argument of
:mod:`solver.engine.run`'s docstring, carried to every point the walk computes): unfold
the reflections, and the trajectory is a straight line from ``(0, y0)`` of direction
``(q, p)`` (slope ``p/q``, lowest terms) in a plane whose walls and portals lie on the
lines ``x = m/G`` and ``y = m/G`` (``G`` the lcm of the lengths' and ``y0``'s
denominators), which reflections about such lines preserve.  Every number the walk
computes is a coordinate of a point where that line meets such a line (a bounce point,
a portal crossing, or the hit point that a comparison of ``across`` and ``along`` is
about): at ``x = m/G`` the other coordinate is ``y0 + p*m/(G*q)``, at ``y = m/G`` it is
``q*(m/G - y0)/p``, both in ``(1/(G*p*q)) Z``.  So with the unit ``N = G*p*q`` every
coordinate is an integer, the products ``x * p/q`` and ``x * q/p`` of the walk are exact
integer divisions, a floor is a floor division by ``N``, and a comparison is one of
machine-sized (or Python) integers.  A remainder would contradict the argument: it
raises :class:`~solver.errors.EngineInvariant`, never a rounded answer.

:func:`walk_scaled` is the loop of ``run(..., accelerate=False)`` (:mod:`solver.engine.run`,
:func:`solver.engine.junction.traverse`, :func:`solver.engine.unfold.fold`) transcribed
branch for branch to such integers; its :class:`~solver.engine.run.Decision` is the same,
field by field (``tests/property/test_scaled.py``), with ``at`` converted back to
``mpq``.  ``bench/scaled.py`` measures it against the ``mpq`` walk (about 2x faster
per crossing).  No drawing (``trace_cap``) and no free start: those take the ``mpq`` walk.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from gmpy2 import mpq

from solver.errors import EngineInvariant
from solver.geometry import Chain

__all__ = ["Handoff", "chain_units", "inexact", "scalable", "walk_scaled"]

_MPQ = type(mpq(0))
_TABLES_KEY = "scaled.tables"   # in Chain.field_tables: the chain in units of 1/G


def scalable(y0: object, slope: object) -> bool:
    """Whether an entrance start is a plain rational one (``mpq`` or ``int`` numbers)."""
    return type(y0) in (_MPQ, int) and type(slope) in (_MPQ, int) and slope > 0  # type: ignore[operator]


def chain_units(chain: Chain) -> tuple[list[int], list[int], list[frozenset[tuple[int, int]]]]:
    """Lengths, corridor ends and vertices in units of ``1/G``: once per chain (O(k))."""
    tables: Any = chain.field_tables
    hit = tables.get(_TABLES_KEY)
    if hit is None:
        g = chain.denominator_lcm
        hit = tables[_TABLES_KEY] = (
            [_on_lattice(x, g) for x in chain.lengths],
            [_on_lattice(x, g) for x in chain.corridor_ends],
            [frozenset((_on_lattice(u, g), w) for u, w in vs) for vs in chain.local_vertices])
    return hit  # type: ignore[no-any-return]


def _on_lattice(x: Any, n: int) -> int:
    """``x * n`` for a coordinate or length ``x`` (an integer, by the lattice argument)."""
    scaled = mpq(x) * n
    if scaled.denominator != 1:
        raise inexact()
    return int(scaled.numerator)


def inexact() -> EngineInvariant:
    return EngineInvariant("a scaled coordinate left the lattice: an engine bug")


def walk_scaled(chain: Chain, y0: Any, slope: Any, heading: str, *, limit: int | None,
                guard: int | None, handoff: bool = False, resume: Handoff | None = None
                ) -> Any:
    """The step-by-step engine's Decision for an entrance start, in scaled integers.

    ``limit`` stops the walk after that many junction crossings and returns ``None``
    (the caller goes on another way), or with ``handoff`` the walk so far
    (:class:`Handoff`: its crossing state in ``mpq``, bounces, crossings and
    itinerary, which the accelerated engine resumes from); ``guard`` is the documented
    crossing bound (:func:`~solver.engine.run.crossing_bound`), whose excess is an engine bug.

    ``resume`` walks on from a crossing state of the same start (the accelerated
    engine hands back where its jumps do not pay): its coordinates lie on the same
    lattice (module docstring), the counts go on from its, and the itinerary holds the
    legs from its last one on.
    """
    from solver.engine.run import Decision, Outcome

    p, q = int(slope.numerator), int(slope.denominator)
    g_chain = chain.denominator_lcm
    g = math.lcm(g_chain, int(mpq(y0).denominator))
    n_ = g * p * q
    f_ = n_ // g_chain                  # chain units (1/G_chain) to walk units (1/N)
    lengths_g, ends_g, verts_g = chain_units(chain)
    # along per unit across: p/q in horizontal segments, q/p in vertical ones
    ratios = ((p, q), (q, p))
    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"
    i, u, w, sigma, tau = 0, 0, int(y0 * n_), 1, (1 if heading == "up" else -1)
    corridor = True
    bounces = crossings = 0
    itinerary = [(1, "forward")]
    if resume is not None:
        i, part, u, w, sigma, tau = resume.state
        u, w = _on_lattice(u, n_), _on_lattice(w, n_)
        corridor = part == 0
        bounces, crossings = resume.bounces, resume.crossings
        itinerary = [resume.itinerary[-1]]

    def corner_at(i: int, u: int, side: int) -> bool:
        uu, r = divmod(u, f_)
        return not r and (uu, side) in verts_g[i]

    def finish(outcome: Outcome) -> Decision:
        f = chain.frames[i]
        uu, ww = mpq(u, n_), mpq(w, n_)
        at = (uu * f.e_u[0] + ww * f.e_w[0] + f.origin[0],
              uu * f.e_u[1] + ww * f.e_w[1] + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    while True:
        length, c = lengths_g[i] * f_, ends_g[i] * f_
        rp, rq = ratios[i & 1]
        if corridor:
            target = c if sigma > 0 else 0
            dist = target - u if sigma > 0 else u - target
            if dist:                    # fold(w, tau, dist / r)
                dz, rem = divmod(dist * rq, rp)
                if rem:
                    raise inexact()
                if tau > 0:
                    z = w + dz
                    last = -(-z // n_) - 1
                    touched = last - w // n_
                else:
                    z = w - dz
                    last = z // n_
                    touched = -(-w // n_) - 1 - last
                if last & 1:
                    w, tau = (last + 1) * n_ - z, -tau
                else:
                    w = z - last * n_
                if touched > 0:
                    bounces += touched
                u = target
                if w == 0 or w == n_:
                    if corner_at(i, u, 0 if w == 0 else 1):
                        return finish(Outcome.CORNER)
                    bounces += 1
                    tau = -tau
            else:
                u = target
            if sigma > 0:
                if i == k - 1 and exit_end:
                    return finish(Outcome.EXIT)
                corridor = False
                continue
            if i == 0:
                return finish(Outcome.RETURNED)
            back = lengths_g[i - 1] * f_    # _back
            if turns[i - 1] == "left":
                i, u, w, sigma, tau = i - 1, back - w, n_, -tau, -1
            else:
                i, u, w, sigma, tau = i - 1, w + back - n_, 0, tau, 1
            corridor = False
        else:
            side = open_sides[i]        # junction.traverse, at most three times round
            while True:
                along = length - u if sigma > 0 else u - c
                across, rem = divmod((n_ - w if tau > 0 else w) * rp, rq)
                if rem:
                    raise inexact()
                if across < along:
                    u = u + across if sigma > 0 else u - across
                    if tau > 0:
                        w = n_
                        if side:
                            back_ = False
                            break
                    else:
                        w = 0
                        if not side:
                            back_ = False
                            break
                    bounces += 1
                    tau = -tau
                    continue
                if along < across:
                    step, rem = divmod(along * rq, rp)
                    if rem:
                        raise inexact()
                    w = w + step if tau > 0 else w - step
                    if sigma < 0:
                        u = c
                        back_ = True
                        break
                    u = length
                    bounces += 1
                    sigma = -1
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                u = length if sigma > 0 else c
                w = n_ if tau > 0 else 0
                if corner_at(i, u, 1 if tau > 0 else 0):
                    return finish(Outcome.CORNER)
                bounces += 1
                if sigma > 0:
                    # (L, o) of a junction: the far wall reflects, onto the open side
                    sigma = -1
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    back_ = False
                else:
                    # (c, 1 - o): the side wall reflects, at the corridor's mouth
                    tau = -tau
                    back_ = True
                break
            if back_:
                corridor = True
                continue
            if i == k - 1:
                return finish(Outcome.EXIT)
            if turns[i] == "left":     # _forward
                i, u, w, sigma, tau = i + 1, 0, length - u, tau, -sigma
            else:
                i, u, w, sigma, tau = i + 1, 0, u - (length - n_), -tau, sigma
            corridor = True
        crossings += 1
        step_ = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step_:
            itinerary.append(step_)
        if guard is not None and crossings > guard:
            raise EngineInvariant(f"crossing bound {guard} exceeded: an engine bug")
        if limit is not None and crossings >= limit:
            if not handoff:
                return None
            # the state after a crossing, as the mpq engines hold it (0 = CORRIDOR, 1 = END)
            state = (i, 0 if corridor else 1, mpq(u, n_), mpq(w, n_), sigma, tau)
            return Handoff(state, bounces, crossings, itinerary)


class Handoff(NamedTuple):
    """Where :func:`walk_scaled` stopped at its ``limit``: the crossing state
    ``(i, part, u, w, sigma, tau)`` in ``mpq``, the bounces and crossings so far and the
    itinerary's legs (each differing from the one before)."""

    state: tuple[int, int, Any, Any, int, int]
    bounces: int
    crossings: int
    itinerary: list[tuple[int, str]]


def quadratic_walkable(y0: Any, slope: Any) -> bool:
    """Whether an entrance start has a quadratic slope and a height in its field."""
    from solver.numbers.quadratic import Quadratic

    return type(slope) is Quadratic and (
        type(y0) in (_MPQ, int) or (type(y0) is Quadratic and y0.field is slope.field))


def _over(x: Any) -> tuple[int, int, int]:
    """``x = a + b*sqrt(d)`` as integers ``(A, B, D)`` with ``x = (A + B*sqrt(d)) / D``."""
    a, b = mpq(x.a), mpq(x.b)
    den = math.lcm(int(a.denominator), int(b.denominator))
    return int(a * den), int(b * den), den


def walk_quadratic(chain: Chain, y0: Any, slope: Any, heading: str, *, budget: int,
                   limit: int | None) -> Any:
    """:func:`walk_scaled` for a quadratic slope ``s`` in ``Q(sqrt(d))``: pairs of integers.

    The same lattice argument with ``s`` irrational and ``y0`` in ``Q(sqrt(d))`` (``G``
    now the lcm of the lengths' denominators and of ``y0``'s over ``1, sqrt(d)``): a
    point where the unfolded line meets ``x = m/G`` or ``y = m/G`` has coordinates in
    ``(1/G) Z[sqrt(d)] * (1, s, 1/s)``, inside ``(1/M) Z[sqrt(d)]`` for
    ``M = G * D_s * D_1/s`` (the denominators of ``s`` and ``1/s`` over ``1, sqrt(d)``).
    So each coordinate is a pair ``(X, Y)`` of integers, worth ``(X + Y*sqrt(d)) / M``;
    a product by ``s`` or ``1/s`` is exact integer arithmetic and one exact division
    (a remainder raises :class:`~solver.errors.EngineInvariant`), a comparison is the sign of
    ``A + B*sqrt(d)`` by comparing ``A**2`` with ``d*B**2``
    (:func:`~solver.numbers.quadratic.sign_of`), a floor one integer square root.
    The walk is :func:`~solver.engine.run.step_by_step`'s, branch for branch; it stops
    undecided at ``budget`` crossings like it, or returns ``None`` at ``limit``.
    """
    from solver.engine.run import Decision, Outcome
    from solver.numbers.quadratic import Quadratic, sign_of

    field = slope.field
    d = int(field.d)
    s_a, s_b, s_d = _over(slope)
    t_a, t_b, t_d = _over(slope.inverse())
    g_chain = chain.denominator_lcm
    y0a, y0b = (mpq(y0.a), mpq(y0.b)) if type(y0) is Quadratic else (mpq(y0), mpq(0))
    g = math.lcm(g_chain, int(y0a.denominator), int(y0b.denominator))
    m_ = g * s_d * t_d
    f_ = m_ // g_chain
    lengths_g, ends_g, verts_g = chain_units(chain)
    # r (along per unit across) and 1/r per parity: s and 1/s in horizontal segments
    times_r = ((s_a, s_b * d, s_b, s_d), (t_a, t_b * d, t_b, t_d))
    times_rinv = (times_r[1], times_r[0])
    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"

    def mul(x: int, y: int, by: tuple[int, int, int, int]) -> tuple[int, int]:
        a, bd, b, den = by
        p, rp = divmod(x * a + y * bd, den)
        q, rq = divmod(x * b + y * a, den)
        if rp or rq:
            raise inexact()
        return p, q

    def floor(x: int, y: int) -> int:
        if not y:
            return x // m_
        root = math.isqrt(y * y * d)
        return (x + root) // m_ if y > 0 else (x - root - 1) // m_

    def corner_at(i: int, ux: int, uy: int, side: int) -> bool:
        uu, rem = divmod(ux, f_)
        return not uy and not rem and (uu, side) in verts_g[i]

    def finish(outcome: Any) -> Any:
        f = chain.frames[i]
        uu = Quadratic(field, mpq(ux, m_), mpq(uy, m_))
        ww = Quadratic(field, mpq(wx, m_), mpq(wy, m_))
        at = (uu * f.e_u[0] + ww * f.e_w[0] + f.origin[0],
              uu * f.e_u[1] + ww * f.e_w[1] + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    i, sigma, tau = 0, 1, (1 if heading == "up" else -1)
    ux, uy, wx, wy = 0, 0, int(y0a * m_), int(y0b * m_)
    corridor = True
    bounces = crossings = 0
    itinerary = [(1, "forward")]
    while True:
        length, c = lengths_g[i] * f_, ends_g[i] * f_
        if corridor:
            if sigma > 0:
                tx, ty, dx, dy = c, 0, c - ux, -uy
            else:
                tx, ty, dx, dy = 0, 0, ux, uy
            if dx or dy:                 # fold(w, tau, dist / r)
                zx, zy = mul(dx, dy, times_rinv[i & 1])
                if tau > 0:
                    zx, zy = wx + zx, wy + zy
                    last = -floor(-zx, -zy) - 1
                    touched = last - floor(wx, wy)
                else:
                    zx, zy = wx - zx, wy - zy
                    last = floor(zx, zy)
                    touched = -floor(-wx, -wy) - 1 - last
                if last & 1:
                    wx, wy, tau = (last + 1) * m_ - zx, -zy, -tau
                else:
                    wx, wy = zx - last * m_, zy
                if touched > 0:
                    bounces += touched
                ux, uy = tx, ty
                if not wy and (wx == 0 or wx == m_):
                    if corner_at(i, ux, uy, 0 if wx == 0 else 1):
                        return finish(Outcome.CORNER)
                    bounces += 1
                    tau = -tau
            else:
                ux, uy = tx, ty
            if sigma > 0:
                if i == k - 1 and exit_end:
                    return finish(Outcome.EXIT)
                corridor = False
                continue
            if i == 0:
                return finish(Outcome.RETURNED)
            back = lengths_g[i - 1] * f_    # _back
            if turns[i - 1] == "left":
                i, ux, uy, wx, wy, sigma, tau = i - 1, back - wx, -wy, m_, 0, -tau, -1
            else:
                i, ux, uy, wx, wy, sigma, tau = i - 1, wx + back - m_, wy, 0, 0, tau, 1
            corridor = False
        else:
            side = open_sides[i]        # junction.traverse
            by_r, by_rinv = times_r[i & 1], times_rinv[i & 1]
            while True:
                if sigma > 0:
                    lx, ly = length - ux, -uy
                else:
                    lx, ly = ux - c, uy
                if tau > 0:
                    ax, ay = mul(m_ - wx, -wy, by_r)
                else:
                    ax, ay = mul(wx, wy, by_r)
                order = sign_of(ax - lx, ay - ly, d)     # across against along
                if order < 0:
                    if sigma > 0:
                        ux, uy = ux + ax, uy + ay
                    else:
                        ux, uy = ux - ax, uy - ay
                    wx, wy = (m_ if tau > 0 else 0), 0
                    if (tau > 0) == bool(side):
                        back_ = False
                        break
                    bounces += 1
                    tau = -tau
                    continue
                if order > 0:
                    sx, sy = mul(lx, ly, by_rinv)
                    if tau > 0:
                        wx, wy = wx + sx, wy + sy
                    else:
                        wx, wy = wx - sx, wy - sy
                    if sigma < 0:
                        ux, uy = c, 0
                        back_ = True
                        break
                    ux, uy = length, 0
                    bounces += 1
                    sigma = -1
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                ux, uy = (length if sigma > 0 else c), 0
                wx, wy = (m_ if tau > 0 else 0), 0
                if corner_at(i, ux, uy, 1 if tau > 0 else 0):
                    return finish(Outcome.CORNER)
                bounces += 1
                if sigma > 0:
                    sigma = -1
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    back_ = False
                else:
                    tau = -tau
                    back_ = True
                break
            if back_:
                corridor = True
                continue
            if i == k - 1:
                return finish(Outcome.EXIT)
            if turns[i] == "left":     # _forward
                i, ux, uy, wx, wy, sigma, tau = i + 1, 0, 0, length - ux, -uy, tau, -sigma
            else:
                i, ux, uy, wx, wy, sigma, tau = i + 1, 0, 0, ux - (length - m_), uy, -tau, sigma
            corridor = True
        crossings += 1
        step_ = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step_:
            itinerary.append(step_)
        if crossings >= budget:
            return Decision(Outcome.UNDECIDED, bounces, None, crossings, tuple(itinerary),
                            budget={"crossings": budget})
        if limit is not None and crossings >= limit:
            return None
