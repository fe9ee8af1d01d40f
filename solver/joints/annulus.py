"""Crossing one quarter annulus in O(1), by conservation of angular momentum.

Canonical coordinates: the centre is the origin, the entry mouth is the segment
``r <= x <= R, y = 0`` (``R = r + 1``), the far mouth ``x = 0, r <= y <= R``, and the
robot enters at ``(rho0, 0)`` moving with ``vy > 0`` (counter-clockwise).

A reflection off a circle centred at the origin keeps ``|x * vy - y * vx|``, so the
robot's line always stays at the distance ``h = rho0 * vy / |v|`` from the centre and
its polar angle only increases (the paper's theorem of the last section).  Between two
bounces the polar angle advances by a constant:

* ``h >= r`` (outer wall only):   ``Delta = 2 acos(h / R)``;
* ``h <  r`` (walls alternate):   ``delta = acos(h / R) - acos(h / r)``.

With ``psi0 = atan2(-ux, uy)`` the polar angle of the foot of the perpendicular from the
centre onto the entry line, the first bounce is at ``phi1``, the bounces are at
``phi1 + j * step``, and ``n = #{j >= 0 : phi1 + j * step < pi/2}``.  After the last one
the line's foot is at ``psi`` and the exit is ``(0, h / sin psi)`` with the unit
velocity ``(-sin psi, cos psi)``.  A tangential touch of the inner wall (``h = r``)
changes nothing and is not a bounce.

When no wall is met (``n = 0``) the exit is exact: ``(0, rho0 * vy / -vx)`` with the
entry velocity; this is decided exactly for exact entries.  After outer bounces only,
from a rational entry, the exit is exact in ``Q(sqrt(D))`` with
``D = R^2 |v|^2 - rho0^2 vy^2`` (:func:`_exact_outer`), so ties after the first such
joint are still decided exactly.  Otherwise the exit point and velocity are certified
``arb`` balls; ``n`` is exact (certified) in every case.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from flint import arb

from solver.joints.balls import Uncertain, ball, floor, is_ball, sign
from solver.numbers.exact import Algebraic

__all__ = ["Crossing", "cross"]


@dataclass(frozen=True)
class Crossing:
    """The result of crossing: bounces, exit height on the far mouth, exit velocity."""

    bounces: int
    y: Any
    vx: Any
    vy: Any
    exact: bool
    path: tuple[tuple[arb, arb], ...] = ()


def cross(r: Any, rho0: Any, vx: Any, vy: Any, prec: int, *, points: int = 0) -> Crossing:
    """Cross the quarter annulus of inner radius ``r`` from ``(rho0, 0)`` with ``(vx, vy)``.

    ``points > 0`` also gives the first ``points`` bounce points (certified balls, for a
    picture): the ``j``-th is at the polar angle ``phi1 + j * step`` on its wall.
    """
    big_r = r + 1
    exact = not any(is_ball(x) for x in (rho0, vx, vy))
    if exact:
        out = _exact_straight(r, big_r, rho0, vx, vy)
        if out is not None:
            return out
    r_b, rr = ball(r, prec), ball(big_r, prec)
    x0, bx, by = ball(rho0, prec), ball(vx, prec), ball(vy, prec)
    speed = (bx * bx + by * by).sqrt()
    ux, uy = bx / speed, by / speed
    h = x0 * uy
    psi0 = arb.atan2(-ux, uy)
    if exact:
        # h >= r and h < r decided exactly: h^2 - r^2 = (rho0^2 vy^2 - r^2 |v|^2) / |v|^2
        inner = sign(rho0 * rho0 * vy * vy - r * r * (vx * vx + vy * vy)) < 0
    else:
        inner = sign(h - r_b) < 0
    acos_outer = _acos(h / rr)
    if not inner:
        step = 2 * acos_outer
        phi1 = psi0 + acos_outer
        walls = None
    else:
        acos_inner = _acos(h / r_b)
        step = acos_outer - acos_inner
        heading_in = sign(vx) < 0
        if heading_in:
            phi1, walls = psi0 - acos_inner, ("inner", "outer")
        else:
            phi1, walls = psi0 + acos_outer, ("outer", "inner")
    half_pi = arb.pi() / 2
    n = 0 if sign(half_pi - phi1) <= 0 else floor((half_pi - phi1) / step) + 1
    path: tuple[tuple[arb, arb], ...] = ()
    if points > 0:
        radius = [rr if walls is None or walls[j % 2] == "outer" else r_b for j in range(2)]
        angles = [phi1 + j * step for j in range(min(n, points))]
        path = tuple((radius[j % 2] * a.cos(), radius[j % 2] * a.sin())
                     for j, a in enumerate(angles))
    if exact and not inner and n > 0:
        closed = _exact_outer(big_r, rho0, vx, vy, n)
        if closed is not None:
            return Crossing(closed.bounces, closed.y, closed.vx, closed.vy, True, path)
    if n == 0:
        psi = psi0
    else:
        last = phi1 + (n - 1) * step
        if walls is None or walls[(n - 1) % 2] == "outer":
            psi = last + acos_outer
        else:
            psi = last - _acos(h / r_b)
    s = psi.sin()
    sign(s)
    return Crossing(n, h / s, -s, psi.cos(), False, path)


def _exact_straight(r: Any, big_r: Any, rho0: Any, vx: Any, vy: Any) -> Crossing | None:
    """The exact exit when the robot meets no wall before the far mouth (it may arrive
    on the outer wall exactly there)."""
    if sign(vx) >= 0:
        return None
    if r > 0 and sign(rho0 * rho0 * vy * vy - r * r * (vx * vx + vy * vy)) < 0:
        return None
    y = rho0 * vy / (-vx)
    c = sign(y - big_r)
    if c > 0:
        return None
    # c == 0: it arrives on the outer wall at the far mouth, moving into it; the next
    # part decides whether that point is a corner (an opening's end) or a bounce
    return Crossing(0, y, vx, vy, True)


def _exact_outer(big_r: Any, rho0: Any, vx: Any, vy: Any, n: int) -> Crossing | None:
    """The exact exit after ``n`` outer bounces, when it lies in the entry's field.

    Every quantity lies in ``K(sqrt(D))``, ``D = R^2 |v|^2 - rho0^2 vy^2`` (the first
    bounce solves a quadratic; ``sin(Delta) = 2 rho0 vy sqrt(D) / (R^2 |v|^2)``).  When
    ``D`` is the square of a rational the exit point and velocity are exact rationals;
    otherwise they are exact elements of the quadratic field ``Q(sqrt(D))``.
    """
    from gmpy2 import is_square, mpq

    if any(isinstance(x, Algebraic) for x in (big_r, rho0, vx, vy)):
        return None                   # an algebraic entry: left to the balls
    d = mpq(big_r * big_r * (vx * vx + vy * vy) - rho0 * rho0 * vy * vy)
    if d <= 0:
        return None
    if is_square(d.numerator) and is_square(d.denominator):
        from gmpy2 import isqrt

        root: Any = mpq(isqrt(d.numerator), isqrt(d.denominator))
    else:
        import sympy

        from solver.numbers.exact import from_sympy

        # Q(sqrt(D)): the existing exact quadratic fields carry the rest of the walk
        root, _field = from_sympy(sympy.sqrt(sympy.Rational(int(d.numerator),
                                                            int(d.denominator))))
    s2 = vx * vx + vy * vy
    t1 = (-rho0 * vx + root) / s2
    px, py = rho0 + t1 * vx, t1 * vy
    k = 2 * (vx * px + vy * py) / (big_r * big_r)
    dx, dy = vx - k * px, vy - k * py
    cos_d = (2 * rho0 * rho0 * vy * vy - big_r * big_r * s2) / (big_r * big_r * s2)
    sin_d = 2 * rho0 * vy * root / (big_r * big_r * s2)
    c, s = _rotation_power(cos_d, sin_d, n - 1)
    px, py = c * px - s * py, s * px + c * py
    dx, dy = c * dx - s * dy, s * dx + c * dy
    if sign(dx) >= 0:
        return None
    y = py + (-px / dx) * dy
    return Crossing(n, y, dx, dy, True)


def _rotation_power(c: Any, s: Any, m: int) -> tuple[Any, Any]:
    """``(cos(m a), sin(m a))`` from ``(cos a, sin a)``, by repeated squaring."""
    rc, rs = c * 0 + 1, s * 0
    while m:
        if m & 1:
            rc, rs = rc * c - rs * s, rs * c + rc * s
        c, s = c * c - s * s, 2 * s * c
        m >>= 1
    return rc, rs


def _acos(x: arb) -> arb:
    out = x.acos()
    if not out.is_finite():
        raise Uncertain
    return out
