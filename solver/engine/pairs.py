"""The step-by-step walk for an irrational slope of any degree, on pairs of integers.

For an entrance height ``y0 = a + b/s`` (``a, b`` rational: a rational height, or a
cut point of the partition) and an irrational slope ``s > 0`` (``s`` is along per
unit across in a horizontal segment, ``1/s`` in a vertical one), every coordinate the
walk computes is one of two kinds (``G`` the lcm of the lengths' and ``y0``'s
denominators, ``x, y`` integers)::

    A = {(x + y*s) / G}        B = {(x + y/s) / G}

with ``u`` of kind A and ``w`` of kind B in a horizontal segment, and the other way
round in a vertical one. By induction over the walk's steps: at the start ``u = 0`` is
rational, in both kinds, and ``w = y0`` of kind B; a rational offset (a length, a
corridor end, ``0`` and ``1``) and a reflection ``w -> 2n - w`` keep a kind; the
corridor step adds ``dist / r`` to ``w`` (``dist`` a difference of ``u``'s), the
junction compares ``across = (1 - w) * r`` (or ``w * r``) with ``along`` and adds
``along / r`` to ``w``, and multiplying by ``s`` or by ``1/s`` maps one kind onto the
other: ``(x + y/s) * s = y + x*s`` and ``(x + y*s) / s = y + x/s``; a junction crossing
writes ``u`` of one segment into ``w`` of the next (``w' = L - u``, ``u' = L - w``), and
consecutive segments have opposite parities. So a coordinate is the pair ``(x, y)``, a
product by ``r`` or ``1/r`` swaps the pair, and the walk needs no field arithmetic at
all (in any degree), nor any division. ``1, s`` (and ``1, 1/s``) being linearly
independent over Q, a pair is unique: equality is equality of pairs, and a pair with
``y = 0`` is the rational ``x / G``.

What remains are signs (across against along, of one kind) and floors (of ``w``).
They use a fixed-point approximation of ``k = s`` or ``k = 1/s``, made once per slope:
``K = floor(k * 2**P)``, by the field's exact floor (:class:`~solver.numbers.Algebraic`:
squares for a quadratic field, certified ``arb`` balls otherwise), so that
``k * 2**P = K + delta`` with ``0 < delta < 1`` (``k`` is irrational).  Then
``2**P * (x + y*k) = E + y*delta`` with ``E = x * 2**P + y * K``: it lies strictly between
``E`` and ``E + y``.  The sign is decided when both ends have it (``E >= 0`` for
``y > 0``, ``E <= 0`` for ``y < 0``), and the floor of ``(x + y*k) / G`` when both ends
floor alike under division by ``G * 2**P``.  Otherwise (a near tie: the value is within
``|y| * 2**-P`` of the boundary) the exact comparison of the field decides (``x + y*k``
as an :class:`~solver.numbers.Algebraic`); a float never decides anything.

:func:`walk_pairs` is :func:`~solver.engine.scaled.walk_quadratic`'s loop (that is,
:func:`~solver.engine.run.step_by_step`'s, branch for branch) on such pairs; its
:class:`~solver.engine.run.Decision` is the step-by-step engine's, field by field
(``tests/property/test_pairs.py``), with ``at`` converted back to the field.
"""

from __future__ import annotations

import math
from typing import Any

from gmpy2 import mpq

from solver.engine.scaled import Handoff, chain_units
from solver.errors import EngineInvariant
from solver.geometry import Chain
from solver.numbers.exact import Algebraic, as_rational

__all__ = ["PRECISION", "height_pair", "pair_walkable", "slope_constants", "walk_pairs"]

PRECISION = 64      # bits of the fixed-point approximations of s and 1/s
_MPQ = type(mpq(0))


def height_pair(y0: object, slope: Algebraic) -> tuple[mpq, mpq] | None:
    """Rationals ``(a, b)`` with ``y0 = a + b/s``, or None when ``y0`` is not of that kind.

    A rational height is ``(y0, 0)``; a height in the slope's field is solved for over the
    power basis (``1/s`` has a nonzero coordinate ``j >= 1``: it is irrational) and kept
    only when ``a + b/s`` is exactly ``y0`` (the field's equality): the partition's cut
    points and samples are of this kind (the kind of ``w`` in the first segment).
    """
    if type(y0) in (_MPQ, int):
        return mpq(y0), mpq(0)  # type: ignore[arg-type]
    if not isinstance(y0, Algebraic) or y0.field is not slope.field:
        return None
    q = as_rational(y0)
    if q is not None:
        return q, mpq(0)
    tc, j = _inverse_coeffs(slope)
    yc = y0.coeffs
    b = yc[j] / tc[j]
    a = yc[0] - b * tc[0]
    # y0 = a + b/s exactly when the power-basis coordinates agree (the basis is a basis)
    if (len(yc) > len(tc) or any(y != b * c for y, c in zip(yc[1:], tc[1:]))
            or any(b * c for c in tc[len(yc):])):
        return None
    return a, b


_INVERSES: dict[int, tuple[Algebraic, list[mpq], int]] = {}


def _inverse_coeffs(s: Algebraic) -> tuple[list[mpq], int]:
    """The power-basis coordinates of ``1/s`` and the index ``j >= 1`` of its first
    nonzero one, once per slope object (as :func:`slope_constants`)."""
    hit = _INVERSES.get(id(s))
    if hit is None or hit[0] is not s:
        tc = list(slope_constants(s)[0].coeffs)
        if len(_INVERSES) >= _MAX_CONSTANTS:
            _INVERSES.clear()
        hit = _INVERSES[id(s)] = (s, tc, next(j for j in range(1, len(tc)) if tc[j]))
    return hit[1], hit[2]


def pair_walkable(y0: object, slope: object) -> bool:
    """Whether an entrance start has an irrational slope and a height ``a + b/s``."""
    return isinstance(slope, Algebraic) and height_pair(y0, slope) is not None


_CONSTANTS: dict[int, tuple[Algebraic, Algebraic, int, int]] = {}
_MAX_CONSTANTS = 256


def slope_constants(s: Algebraic) -> tuple[Algebraic, int, int]:
    """``1/s``, ``floor(s * 2**PRECISION)`` and ``floor(2**PRECISION / s)``, exactly (the
    field's inverse and floor); once per slope object (a slope is interned per text, and
    looking it up by identity spares hashing its coefficients on every decision)."""
    hit = _CONSTANTS.get(id(s))
    if hit is None or hit[0] is not s:
        t = s.inverse()
        if len(_CONSTANTS) >= _MAX_CONSTANTS:
            _CONSTANTS.clear()
        hit = _CONSTANTS[id(s)] = (s, t, math.floor(s * (1 << PRECISION)),
                                   math.floor(t * (1 << PRECISION)))
    return hit[1], hit[2], hit[3]


def _sign(x: int, y: int, big_k: int, k: Algebraic) -> int:
    """The sign of ``x + y*k`` (module docstring)."""
    if not y:
        return (x > 0) - (x < 0)
    e = (x << PRECISION) + y * big_k
    if y > 0:
        if e >= 0:
            return 1
        if e + y <= 0:
            return -1
    else:
        if e <= 0:
            return -1
        if e + y >= 0:
            return 1
    return (k * y + x).sign()   # a near tie: the field decides


def _floor(x: int, y: int, m: int, big_k: int, k: Algebraic) -> int:
    """``floor((x + y*k) / m)`` for ``m > 0`` (module docstring)."""
    if not y:
        return x // m
    e = (x << PRECISION) + y * big_k
    den = m << PRECISION
    lo = e // den
    if (e + y) // den == lo:
        return lo
    return math.floor((k * y + x) / m)   # a near tie: the field decides


def walk_pairs(chain: Chain, y0: Any, slope: Any, heading: str, *, budget: int | None,
               limit: int | None, handoff: bool = False, resume: Handoff | None = None
               ) -> Any:
    """The step-by-step engine's Decision for an irrational slope and ``y0 = a + b/s``.

    The walk of :func:`~solver.engine.scaled.walk_quadratic` on the pairs of the module
    docstring (scaled by ``G``); it stops undecided at ``budget`` crossings (None: no
    budget, the caller counts) like :func:`~solver.engine.run.step_by_step`, or returns
    ``None`` at ``limit`` (with ``handoff``, the walk so far: a
    :class:`~solver.engine.scaled.Handoff` whose state is in the slope's field).

    ``resume`` walks on from a crossing state of the same start, in the slope's field
    (the accelerated engine hands a stretch over where its jumps do not pay): its
    coordinates are of the kinds of the module docstring (:func:`_to_pair`: a coordinate
    of another kind, or off the ``1/G`` grid, raises
    :class:`~solver.errors.EngineInvariant`), the counts go on from its, and the
    itinerary holds the legs from its last one on.
    """
    from solver.engine.run import Decision, Outcome

    height = height_pair(y0, slope)
    assert height is not None
    s = slope
    t, big_s, big_t = slope_constants(s)
    g_chain = chain.denominator_lcm
    m_ = math.lcm(g_chain, int(height[0].denominator), int(height[1].denominator))
    f_ = m_ // g_chain
    lengths_g, ends_g, verts_g = chain_units(chain)
    # per parity: the constant of u's kind and of w's kind (A: s, B: 1/s)
    u_kinds = ((big_s, s), (big_t, t))
    w_kinds = ((big_t, t), (big_s, s))
    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"

    def corner_at(i: int, ux: int, uy: int, side: int) -> bool:
        uu, rem = divmod(ux, f_)
        return not uy and not rem and (uu, side) in verts_g[i]

    def finish(outcome: Any) -> Any:
        # global = origin + u * e_u + w * e_w, the axes integer: one field element each
        f = chain.frames[i]
        (eu0, eu1), (ew0, ew1) = f.e_u, f.e_w
        us, ws = (uy, wy) if i & 1 == 0 else (wy, uy)   # the coefficients of s and 1/s
        eus, ews = (eu0, ew0) if i & 1 == 0 else (ew0, eu0)
        eus1, ews1 = (eu1, ew1) if i & 1 == 0 else (ew1, eu1)
        at = ((s * (us * eus) + t * (ws * ews) + (ux * eu0 + wx * ew0)) / m_ + f.origin[0],
              (s * (us * eus1) + t * (ws * ews1) + (ux * eu1 + wx * ew1)) / m_ + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    i, sigma, tau = 0, 1, (1 if heading == "up" else -1)
    ux, uy, wx, wy = 0, 0, int(height[0] * m_), int(height[1] * m_)
    corridor = True
    bounces = crossings = 0
    itinerary = [(1, "forward")]
    if resume is not None:
        i, part, u, w, sigma, tau = resume.state
        (ux, uy), (wx, wy) = _to_pair(u, (s, t)[i & 1], m_), _to_pair(w, (t, s)[i & 1], m_)
        corridor = part == 0
        bounces, crossings = resume.bounces, resume.crossings
        itinerary = [resume.itinerary[-1]]

    def state() -> tuple[int, int, Any, Any, int, int]:
        """The crossing state in the slope's field (``u`` of kind A in an even segment)."""
        cu, cw = (s, t) if i & 1 == 0 else (t, s)
        return (i, 0 if corridor else 1, (cu * uy + ux) / m_, (cw * wy + wx) / m_, sigma, tau)
    while True:
        length, c = lengths_g[i] * f_, ends_g[i] * f_
        if corridor:
            if sigma > 0:
                tx, dx, dy = c, c - ux, -uy
            else:
                tx, dx, dy = 0, ux, uy
            if dx or dy:                 # fold(w, tau, dist / r): dist / r is (dy, dx)
                wk, wc = w_kinds[i & 1]
                if tau > 0:
                    zx, zy = wx + dy, wy + dx
                    last = -_floor(-zx, -zy, m_, wk, wc) - 1
                    touched = last - _floor(wx, wy, m_, wk, wc)
                else:
                    zx, zy = wx - dy, wy - dx
                    last = _floor(zx, zy, m_, wk, wc)
                    touched = -_floor(-wx, -wy, m_, wk, wc) - 1 - last
                if last & 1:
                    wx, wy, tau = (last + 1) * m_ - zx, -zy, -tau
                else:
                    wx, wy = zx - last * m_, zy
                if touched > 0:
                    bounces += touched
                ux, uy = tx, 0
                if not wy and (wx == 0 or wx == m_):
                    if corner_at(i, ux, uy, 0 if wx == 0 else 1):
                        return finish(Outcome.CORNER)
                    bounces += 1
                    tau = -tau
            else:
                ux, uy = tx, 0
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
            uk, uc = u_kinds[i & 1]
            while True:
                if sigma > 0:
                    lx, ly = length - ux, -uy
                else:
                    lx, ly = ux - c, uy
                if tau > 0:             # across = (1 - w) * r, or w * r: a swap
                    ax, ay = -wy, m_ - wx
                else:
                    ax, ay = wy, wx
                order = _sign(ax - lx, ay - ly, uk, uc)     # across against along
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
                if order > 0:           # along / r: a swap
                    if tau > 0:
                        wx, wy = wx + ly, wy + lx
                    else:
                        wx, wy = wx - ly, wy - lx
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
        if budget is not None and crossings >= budget:
            return Decision(Outcome.UNDECIDED, bounces, None, crossings, tuple(itinerary),
                            budget={"crossings": budget})
        if limit is not None and crossings >= limit:
            return Handoff(state(), bounces, crossings, itinerary) if handoff else None


def _to_pair(v: Any, c: Algebraic, m: int) -> tuple[int, int]:
    """Integers ``(x, y)`` with ``v = (x + y*c) / m`` (``c`` is ``s`` or ``1/s``).

    Over the power basis, ``c`` has a nonzero coordinate ``j >= 1`` (it is irrational),
    so ``y`` is read off there and ``x`` off the rational coordinate; the pair is kept
    only when it gives ``v`` back in every coordinate and both are integers (module
    docstring: every coordinate of the walk is of that kind, so anything else is an
    engine bug, never a rounding).
    """
    q = as_rational(v)
    if q is not None:
        y, xq = mpq(0), q
    else:
        vc, cc = v.coeffs, c.coeffs
        j = next(j for j in range(1, len(cc)) if cc[j])
        y = vc[j] / cc[j] if j < len(vc) else mpq(0)
        xq = vc[0] - y * cc[0]
        if len(vc) > len(cc) or any(a != y * b for a, b in zip(vc[1:], cc[1:])) or \
                any(y * b for b in cc[len(vc):]):
            raise EngineInvariant(f"{v} is not of the kind x + y*{c}: an engine bug")
    x, y = xq * m, y * m
    if x.denominator != 1 or y.denominator != 1:
        raise EngineInvariant(f"{v} is off the 1/{m} grid: an engine bug")
    return int(x), int(y)
