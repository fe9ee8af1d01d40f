"""The closed rectangle of Section 3.2: contacts by unfolding and by bouncing, their periods,
and the rotation read through the tent map.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import z3
from gmpy2 import mpq

from proofs_check.toolkit.z3query import query_json, settled
from proofs_check.verdicts import Check, weakest
from solver.numbers import as_rational, is_rational
from solver.numbers.exact import Number, to_text

CONTACTS = 48  # contacts compared between the two closed-rectangle routes


HALF = z3.RealVal(1) / 2


def rational(x: Number) -> mpq:
    """``x`` as an ``mpq``; ValueError when it is not rational."""
    q = as_rational(x)
    if q is None:
        raise ValueError(f"{to_text(x)} is not rational")
    return q


def _is_integer(x: Number) -> bool:
    return is_rational(x) and rational(x).denominator == 1


def floor_of(x: Number) -> int:
    return int(math.floor(x))  # noqa: RUF046 - gmpy2 floors to mpz, not int


def size_of(q: mpq) -> int:
    q = mpq(q)
    return max(abs(int(q.numerator)), int(q.denominator))


def _fold(v: Number, length: Number) -> Number:
    """``v`` reflected into ``[0, length]`` (the unfolding undone)."""
    m = v - 2 * length * floor_of(v / (2 * length))
    return m if m <= length else 2 * length - m


def number_text(x: Number) -> str:
    return to_text(x)


# -- the closed rectangle -----------------------------------------------------------------


@dataclass(frozen=True)
class Rect:
    """The closed rectangle ``[0,L] x [0,H]``; the ray starts at ``(0, y0)`` moving ``(s, 1)``."""

    L: Number
    H: Number
    y0: Number
    s: Number

    def as_json(self) -> dict[str, str]:
        return {
            "rectangle": f"[0,{number_text(self.L)}]x[0,{number_text(self.H)}] closed",
            "L": number_text(self.L),
            "H": number_text(self.H),
            "y0": number_text(self.y0),
            "slope": number_text(self.s),
        }


Contact = tuple[Number, bool]  # (x, moving right) at a bottom contact


def unfolded(r: Rect, n: int) -> tuple[list[Contact], tuple[Number, Number] | None]:
    """The first ``n`` bottom contacts by unfolding, or fewer and the corner that stops the ray.

    The unfolded ray meets ``y = H(2j-1)`` (top) and ``y = 2Hj`` (bottom) at
    ``x = s (y - y0)``; it meets a corner exactly when that ``x`` is a multiple of ``L``.
    """
    out: list[Contact] = []
    for j in range(1, n + 1):
        for y_line, bottom in ((r.H * (2 * j - 1), False), (2 * r.H * j, True)):
            x = r.s * (y_line - r.y0)
            if _is_integer(x / r.L):
                return out, (_fold(x, r.L), 0 * r.H if bottom else r.H)
            if bottom:
                m = x - 2 * r.L * floor_of(x / (2 * r.L))
                out.append((_fold(x, r.L), m < r.L))
    return out, None


def bounced(r: Rect, n: int) -> tuple[list[Contact], tuple[Number, Number] | None]:
    """The same as :func:`unfolded`, simulated bounce by bounce (the independent route)."""
    one = r.H / r.H
    x, y, vx, vy = 0 * one, r.y0, r.s, one
    out: list[Contact] = []
    while len(out) < n:
        tx = (r.L - x) / vx if vx > 0 else x / (-vx)
        ty = (r.H - y) / vy if vy > 0 else y / (-vy)
        t = tx if tx < ty else ty
        x, y = x + vx * t, y + vy * t
        if tx == ty:
            return out, (x, y)
        if ty < tx:
            vy = -vy
            if y == 0:
                out.append((x, vx > 0))
        else:
            vx = -vx
    return out, None


def _period(seq: list[Any], bound: int) -> int | None:
    """The least period ``p <= bound`` of the finite prefix ``seq`` (it must show 2 periods)."""
    for p in range(1, bound + 1):
        if 2 * p <= len(seq) and all(seq[i] == seq[i + p] for i in range(len(seq) - p)):
            return p
    return None


def delta(r: Rect) -> Number:
    return r.H * r.s / r.L


@dataclass(frozen=True)
class Periods:
    """Both routes' account of one rectangle: contacts, corner, state and x periods."""

    contacts: list[Contact]
    corner: tuple[Number, Number] | None
    state: int | None  # least period of (x, direction) at the bottom wall
    xs: int | None  # least period of the folded abscissae alone
    agree: bool  # the two routes gave the same contacts and corner


def periods(r: Rect, n: int = CONTACTS) -> Periods:
    a, ca = unfolded(r, n)
    b, cb = bounced(r, n)
    agree = a == b and ca == cb
    if ca is not None:
        return Periods(a, ca, None, None, agree)
    return Periods(a, None, _period(a, n // 2), _period([x for x, _ in a], n // 2), agree)


def rect_json(r: Rect, p: Periods, shown: int = 12) -> dict[str, Any]:
    return {
        **r.as_json(),
        "bottom_contacts": [number_text(x) for x, _ in p.contacts[:shown]],
        "corner": None if p.corner is None else [number_text(c) for c in p.corner],
        "state_period": p.state,
        "x_period": p.xs,
        "replayed": "closed-rectangle bounce-by-bounce simulation (the engine models "
        "no closed rectangle); agrees with the unfolding"
        if p.agree
        else "ROUTES DISAGREE",
    }


def rationals(limit: int, *, top: mpq | None = None) -> list[mpq]:
    """Positive rationals with numerator and denominator <= limit (and <= top), by size."""
    qs = {mpq(p, q) for p in range(1, limit + 1) for q in range(1, limit + 1)}
    return sorted((q for q in qs if top is None or q <= top), key=lambda q: (size_of(q), q))


SMALL_L = (mpq(1), mpq(3, 2), mpq(2), mpq(5, 2), mpq(3), mpq(4))


SMALL_Y0 = [mpq(1, 2), mpq(1, 3), mpq(2, 3), mpq(1, 4), mpq(3, 4), mpq(2, 5)]


def small_rects() -> Iterator[Rect]:
    """Closed rectangles with H = 1 and small rational data, smallest first."""
    cands = [(L, s, y0) for L in SMALL_L for s in rationals(4) for y0 in SMALL_Y0]
    cands.sort(key=lambda c: (size_of(c[0]) + size_of(c[1]), size_of(c[2]), c))
    for L, s, y0 in cands:
        yield Rect(L, mpq(1), y0, s)


# -- Z3: the rotation read through the tent map -------------------------------------------


def tent_z3(v: Any, w: Any, k: Any) -> Any:
    """``w = dist(v, Z)``: ``v = k + w`` or ``v = k - w`` with ``0 <= w <= 1/2``."""
    return z3.And(w >= 0, w <= HALF, z3.Or(v == k + w, v == k - w))


def rotation_proofs() -> dict[str, dict[str, Any]]:
    """Z3 queries over the normalised contacts ``c_n = dist(x + n d, Z)`` (``d = Hs/L``).

    Each is UNSAT when its statement holds; ``m`` stands for ``P d`` (P a period).
    """
    out = {}
    # shift: dist(v + a, Z) = dist(v, Z) for integer a.  From v = j0 +- u0 and
    # v + a = j1 +- u1 follows +-u0 -+ u1 = j1 - j0 - a =: n, so it suffices that
    u0, u1 = z3.Reals("u0 u1")
    n = z3.Int("n")
    s = z3.Solver()
    s.add(
        u0 >= 0,
        u0 <= HALF,
        u1 >= 0,
        u1 <= HALF,
        z3.Or(u0 - u1 == n, u0 + u1 == n, -u0 - u1 == n, u1 - u0 == n),
        u0 != u1,
    )
    out["shift"] = query_json(
        "shift",
        s,
        "QF_LIRA",
        "dist(v + a, Z) = dist(v, Z) for every integer a "
        "(so d = a/b makes the contacts b-periodic)",
    )
    # period: c_{n+P} = c_n for two consecutive n  =>  P d in Z or 2 d in Z
    x, d, m = z3.Reals("x d m")
    w = z3.Reals("w0 w1 w2 w3")
    k = z3.Ints("k0 k1 k2 k3")
    base = [
        tent_z3(x, w[0], k[0]),
        tent_z3(x + m, w[1], k[1]),
        w[0] == w[1],
        tent_z3(x + d, w[2], k[2]),
        tent_z3(x + d + m, w[3], k[3]),
        w[2] == w[3],
    ]
    s = z3.Solver()
    s.add(
        *base, z3.Not(z3.Or(m == k[1] - k[0], m == k[3] - k[2], 2 * d == k[2] + k[3] - k[0] - k[1]))
    )
    out["period"] = query_json(
        "period",
        s,
        "QF_LIRA",
        "two consecutive contacts repeating after P steps force P d in Z or 2 d in Z",
    )
    # the remark: P d not an integer => 2 d in Z and the contacts are mirror images
    s = z3.Solver()
    s.add(
        *base,
        z3.Not(
            z3.Or(
                m == k[1] - k[0],
                m == k[3] - k[2],
                z3.And(2 * d == k[2] + k[3] - k[0] - k[1], 2 * x + m == k[0] + k[1]),
            )
        ),
    )
    out["mirror"] = query_json(
        "mirror",
        s,
        "QF_LIRA",
        "a period P with P d not an integer forces 2 d in Z "
        "and 2 c + P d in Z (the contacts are mirror images)",
    )
    # ... and then an odd P (P d = d mod 1) puts the top contact between them on a corner:
    # the top contact after the one at x is at x + d/2, a corner iff 2x + d is an integer
    n1, n2, n3 = z3.Ints("n1 n2 n3")
    s = z3.Solver()
    s.add(2 * d == n1, m - d == n2, 2 * x + m == n3, 2 * x + d != n3 - n2)
    out["mirror_corner"] = query_json(
        "mirror_corner",
        s,
        "QF_LIRA",
        "2d in Z, P odd (P d - d in Z) and "
        "2c + P d in Z force 2c + d = n3 - n2, an integer: the top "
        "contact at c + d/2 is a corner",
    )
    # the state (position and direction) repeats after P steps => P d in Z
    v0 = z3.Real("v0")
    j0, j1 = z3.Ints("j0 j1")
    s = z3.Solver()
    s.add(
        v0 > 0,
        v0 < HALF,
        z3.Or(z3.And(x == j0 + v0, x + m == j1 + v0), z3.And(x == j0 - v0, x + m == j1 - v0)),
        m != j1 - j0,
    )
    out["state"] = query_json(
        "state",
        s,
        "QF_LIRA",
        "a corner-free contact whose position and direction repeat after P steps forces P d in Z",
    )
    return out


def proof_status(proofs: dict[str, dict[str, Any]], names: Iterable[str]) -> str:
    return settled(proofs[n]["status"] for n in names)


def proof_evidence(proofs: dict[str, dict[str, Any]], names: Iterable[str]) -> dict[str, Any]:
    return {"z3": [{k: v for k, v in proofs[n].items()} for n in names]}


def all_proved(checks_: list[Check], method: str, reason: str) -> Check:
    verdicts = {c.verdict for c in checks_}
    ev = {"parts": [c.as_json() for c in checks_]}
    if all(v.holds for v in verdicts):
        return Check(weakest(verdicts), method, reason, None, ev)
    bad = next(c for c in checks_ if not c.verdict.holds)
    return Check(bad.verdict, method, bad.reason, bad.counterexample, ev)
