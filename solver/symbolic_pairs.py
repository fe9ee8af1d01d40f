""":func:`~solver.symbolic.run_symbolic` for an irrational slope on pairs of integers.

The symbolic run keeps each coordinate as its value ``v`` at the representative ``t*``
and a small integer ``e`` (:func:`~solver.symbolic.run_symbolic`'s docstring); here ``v``
is a pair of :mod:`solver.engine.pairs`: ``(x + y*s)/M`` (kind A) or ``(x + y/s)/M``
(kind B), ``u`` of kind A and ``w`` of kind B in a horizontal segment and the other way
round in a vertical one.  The representative and the interval's end offsets are heights,
of kind B (``a + b/s``: the partition's cut points are ``-v/b``, that is ``-e*v`` or
``-e*v/s``, both of kind B for the ``v`` they come from); the offsets in units of ``s``
are ``s`` times those, of kind A, which is the same pair swapped.  So the walk is the
generic path's, comparison for comparison, with every product by ``s`` or ``1/s`` a swap,
a sign or a floor the fixed-point test of :mod:`solver.engine.pairs` (the field's exact
comparison on a near tie), and only the answer converted back to the field.  ``M`` is the
lcm of the chain's denominators and of the representative's and offsets' coordinates.
"""

from __future__ import annotations

import math
from typing import Any

from solver.engine import junction
from solver.engine.pairs import _floor, _sign, height_pair, slope_constants
from solver.engine.run import Decision, Outcome
from solver.engine.scaled import chain_units
from solver.geometry import Chain
from solver.numbers.exact import Algebraic
from solver.symbolic import Degenerate, Validity

__all__ = ["pair_heights", "run_pairs"]


def pair_heights(slope: Any, validity: Validity) -> list[tuple[Any, Any]] | None:
    """For a slope of degree >= 3 whose representative and offsets are of kind ``a + b/s``,
    their pairs ``(a, b)`` (for :func:`run_pairs`); else None."""
    if not (isinstance(slope, Algebraic) and slope.field.degree >= 3):
        return None
    heights = [height_pair(x, slope) for x in (validity.sample, validity.dlo, validity.dhi)]
    return None if None in heights else heights  # type: ignore[return-value]


def run_pairs(chain: Chain, validity: Validity, slope: Any, heading: str, *,
              budget: int, heights: list[tuple[Any, Any]] | None = None) -> Decision:
    """:func:`~solver.symbolic.run_symbolic` on pairs (module docstring): the same decision,
    the same ``(lo, hi)``, the same :class:`~solver.symbolic.Degenerate`; ``heights`` are
    :func:`pair_heights`'s, when the caller has them."""
    s = slope
    t, big_s, big_t = slope_constants(s)
    kinds = ((big_t, t), (big_s, s))          # [unit_s]: B (unit 1) and A (unit s)
    if heights is None:
        heights = pair_heights(s, validity)
        assert heights is not None, "run_pairs needs heights a + b/s (pair_heights)"
    g_chain = chain.denominator_lcm
    m_ = math.lcm(g_chain, *(int(q.denominator) for h in heights for q in h))  # type: ignore[union-attr]
    f_ = m_ // g_chain
    (sx, sy), (lox, loy), (hix, hiy) = ((int(a * m_), int(b * m_)) for a, b in heights)  # type: ignore[misc]
    lengths_g, ends_g, verts_g = chain_units(chain)

    def value(x: int, y: int, unit_s: bool) -> Any:
        return ((s if unit_s else t) * y + x) / m_

    def sign(x: int, y: int, unit_s: bool) -> int:
        big, k = kinds[unit_s]
        return _sign(x, y, big, k)

    def keep(vx: int, vy: int, e: int, unit_s: bool) -> int:
        # Validity.keep_sign(v, e * m); the offsets of unit s are those of unit 1 swapped
        nonlocal lox, loy, hix, hiy
        lo_x, lo_y = (loy, lox) if unit_s else (lox, loy)
        hi_x, hi_y = (hiy, hix) if unit_s else (hix, hiy)
        sv = sign(vx, vy, unit_s)
        if sv > 0:
            if e > 0:
                if sign(vx + lo_x, vy + lo_y, unit_s) < 0:     # v + b*dlo < 0
                    lox, loy = (-vy, -vx) if unit_s else (-vx, -vy)
            elif sign(vx - hi_x, vy - hi_y, unit_s) < 0:       # v + b*dhi < 0
                hix, hiy = (vy, vx) if unit_s else (vx, vy)
            return 1
        if sv < 0:
            if e < 0:
                if sign(vx - lo_x, vy - lo_y, unit_s) > 0:     # v + b*dlo > 0
                    lox, loy = (vy, vx) if unit_s else (vx, vy)
            elif sign(vx + hi_x, vy + hi_y, unit_s) > 0:       # v + b*dhi > 0
                hix, hiy = (-vy, -vx) if unit_s else (-vx, -vy)
            return -1
        raise Degenerate

    def floor_of(vx: int, vy: int, e: int, unit_s: bool) -> int:
        # Affine.__floor__: keep(v - n, b) and keep(v - n - 1, b), each at its one end
        nonlocal lox, loy, hix, hiy
        big, k = kinds[unit_s]
        n = _floor(vx, vy, m_, big, k)
        if e:
            fx, fy = vx - n * m_, vy
            if not fx and not fy:
                raise Degenerate
            gx = fx - m_
            lo_x, lo_y = (loy, lox) if unit_s else (lox, loy)
            hi_x, hi_y = (hiy, hix) if unit_s else (hix, hiy)
            if e > 0:
                if sign(fx + lo_x, fy + lo_y, unit_s) < 0:     # f + b*dlo < 0
                    lox, loy = (-fy, -fx) if unit_s else (-fx, -fy)
                    lo_x, lo_y = (loy, lox) if unit_s else (lox, loy)
                if sign(gx + hi_x, fy + hi_y, unit_s) > 0:     # g + b*dhi > 0
                    hix, hiy = (-fy, -gx) if unit_s else (-gx, -fy)
            else:
                if sign(fx - hi_x, fy - hi_y, unit_s) < 0:     # f + b*dhi < 0
                    hix, hiy = (fy, fx) if unit_s else (fx, fy)
                if sign(gx - lo_x, fy - lo_y, unit_s) > 0:     # g + b*dlo > 0
                    lox, loy = (fy, gx) if unit_s else (gx, fy)
        return n

    def write_back() -> None:
        validity.dlo, validity.dhi = value(lox, loy, False), value(hix, hiy, False)

    def finish(outcome: Outcome) -> Decision:
        write_back()
        f = chain.frames[i]
        odd = bool(i & 1)
        uu, ww = value(ux, uy, not odd), value(wx, wy, odd)
        at = (uu * f.e_u[0] + ww * f.e_w[0] + f.origin[0],
              uu * f.e_u[1] + ww * f.e_w[1] + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    def corner_at(i: int, ux: int, uy: int, side: int) -> bool:
        uu, rem = divmod(ux, f_)
        return not uy and not rem and (uu, side) in verts_g[i]

    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"
    i, corridor, sigma, tau = 0, True, 1, 1 if heading == "up" else -1
    ux, uy, ue = 0, 0, 0
    wx, wy, we = sx, sy, 1
    bounces = crossings = 0
    itinerary = [(1, "forward")]

    while True:
        length, c = lengths_g[i] * f_, ends_g[i] * f_
        odd = bool(i & 1)               # w has unit s (kind A) in odd segments, u in even
        if corridor:
            if sigma > 0:
                tx, dx, dy = c, c - ux, -uy
            else:
                tx, dx, dy = 0, ux, uy
            wall = False
            if dx or dy:
                zx, zy = dy, dx                              # dz = dist / r: a swap
                if tau < 0:
                    zx, zy = wx - zx, wy - zy
                    last = floor_of(zx, zy, we, odd)
                    touched = -floor_of(-wx, -wy, -we, odd) - 1 - last
                else:
                    zx, zy = wx + zx, wy + zy
                    last = -floor_of(-zx, -zy, -we, odd) - 1
                    touched = last - floor_of(wx, wy, we, odd)
                if last % 2 == 0:
                    wx, wy = zx - last * m_, zy
                else:
                    wx, wy, we, tau = (last + 1) * m_ - zx, -zy, -we, -tau
                if touched > 0:
                    bounces += touched
                wall = not we and not wy and (wx == 0 or wx == m_)
            ux, uy = tx, 0
            if wall:
                if corner_at(i, ux, uy, 0 if wx == 0 else 1):
                    return finish(Outcome.CORNER)
                bounces += 1
                tau = -tau
            if sigma > 0:
                if i == k - 1 and exit_end:
                    return finish(Outcome.EXIT)
                corridor = False
                continue
            if i == 0:
                return finish(Outcome.RETURNED)
            back = lengths_g[i - 1] * f_                     # _back
            if turns[i - 1] == "left":
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i - 1, back - wx, -wy, -we, m_, 0, 0,
                                                         -tau, -1)
            else:
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i - 1, wx + back - m_, wy, we, 0, 0, 0,
                                                         tau, 1)
            corridor = False
        else:
            unit_u = not odd                                 # junction.traverse
            while True:
                if sigma > 0:
                    ax, ay, ae = length - ux, -uy, -ue
                else:
                    ax, ay, ae = ux - c, uy, ue
                w_target = 1 if tau > 0 else 0
                if tau > 0:                                  # across = (1 - w) * r: a swap
                    xx, xy, xe = -wy, m_ - wx, -we
                else:
                    xx, xy, xe = wy, wx, we
                ex, ey, ee = xx - ax, xy - ay, xe - ae       # across - along, unit of u
                sg = keep(ex, ey, ee, unit_u) if ee else sign(ex, ey, unit_u)
                if sg < 0:
                    if sigma > 0:
                        ux, uy, ue = ux + xx, uy + xy, ue + xe
                    else:
                        ux, uy, ue = ux - xx, uy - xy, ue - xe
                    wx, wy, we = (m_ if w_target else 0), 0, 0
                    if w_target == open_sides[i]:
                        event = junction.SIDE
                        break
                    bounces += 1
                    tau = -tau
                    continue
                u_end = length if sigma > 0 else c
                if sg > 0:                                   # along / r: a swap
                    if tau > 0:
                        wx, wy, we = wx + ay, wy + ax, we + ae
                    else:
                        wx, wy, we = wx - ay, wy - ax, we - ae
                    ux, uy, ue = u_end, 0, 0
                    if sigma < 0:
                        event = junction.BACK
                        break
                    bounces += 1
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                ux, uy, ue = u_end, 0, 0
                wx, wy, we = (m_ if w_target else 0), 0, 0
                if corner_at(i, ux, uy, w_target):
                    return finish(Outcome.CORNER)
                bounces += 1
                if sigma > 0:
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    event = junction.SIDE
                else:
                    tau = -tau
                    event = junction.BACK
                break
            if event == junction.BACK:
                corridor = True
                continue
            if i == k - 1:
                return finish(Outcome.EXIT)
            if turns[i] == "left":                         # _forward
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i + 1, 0, 0, 0, length - ux, -uy, -ue,
                                                         tau, -sigma)
            else:
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i + 1, 0, 0, 0, ux - (length - m_), uy,
                                                         ue, -tau, sigma)
            corridor = True
        crossings += 1
        step = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step:
            itinerary.append(step)
        if crossings >= budget:
            write_back()
            return Decision(Outcome.UNDECIDED, bounces, None, crossings, tuple(itinerary),
                            budget={"crossings": budget})
