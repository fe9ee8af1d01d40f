"""The chain over a slope range as linear arithmetic in ``(y0, u)``, ``u = 1/s`` (QF_LIRA).

:class:`~solver.smt.encode.Encoding` with the slope a variable multiplies distances by
``s`` and ``1/s``, so it is nonlinear (QF_NIRA) and Z3 often gives up on it.  Unfold the
walls instead: the trajectory is the line ``Y = y0 + u X``.  In a segment whose along
axis is ``X`` (even segments) the along coordinate is ``X``-like and the across one
``Y``-like; in odd segments it is the other way round.  Hold every ``X``-like coordinate
multiplied by ``u`` (its *scaled* value) and every ``Y``-like one as it is.  In those
scaled coordinates the robot moves at 45 degrees: a corridor step moves the across
coordinate by exactly the (scaled) along distance, and an End Block compares the
scaled distances to its two lines directly.  So no step multiplies by the slope:

* a wall line ``X = c`` is the scaled value ``c * u``, ``Y = c`` is ``c``: linear;
* passing a corner ``(a, b)`` is an equality of scaled values: linear;
* the fold of a corridor is ``last < z <= last + 1`` with an integer ``last``.  Across a
  ``Y``-like coordinate that is linear.  Across an ``X``-like one (odd segments) the
  scaled bracket is ``last * u < Z <= (last + 1) * u``, a product of an integer and the
  variable ``u``.  It is made linear without losing a case: over ``s in [A, B]`` a
  corridor of along length ``c`` folds at most ``c * max(B, 1/A) + 1`` times, so
  ``|last| <= N`` for a constant ``N`` of the chain and the range, and
  ``last = -N + sum 2**b * bit_b`` with Boolean ``bit_b`` gives
  ``last * u = -N u + sum 2**b * If(bit_b, u, 0)``, linear and exact for every integer
  of ``[-N, N]``.

The state is the one of :class:`~solver.smt.encode.Encoding` (segment, part, along,
across, signs, status, bounces) with ``u`` and ``w`` scaled as above; the step relation is
the engine's, step for step, so the two encodings agree wherever both are defined (a
test compares them at rational slopes).
"""

from __future__ import annotations

import math
from typing import Any

import z3
from gmpy2 import mpq

from solver.geometry import Chain, side_of
from solver.smt.encode import (
    CORNER,
    CORRIDOR,
    END,
    EXIT,
    RUN,
    Encoding,
    State,
    model_fraction,
    real,
)

__all__ = ["UnfoldedEncoding", "fold_bound"]


def fold_bound(chain: Chain, lo: Any, hi: Any) -> int:
    """``N`` with ``|last| <= N`` for every corridor fold over slopes ``[lo, hi]``.

    A corridor step starts with the across coordinate in ``[0, 1]`` and moves it by
    ``dist * r`` with ``0 < dist <= c`` (the corridor's along length, at most the longest
    segment's length) and ``r`` the
    relative slope, ``s`` or ``1/s``, at most ``max(hi, 1/lo)``; so ``z`` lies in
    ``[-c r, 1 + c r]`` and ``last`` (``last < z <= last + 1`` or ``last <= z < last + 1``)
    in ``[-c r - 1, c r + 1]``.
    """
    r = max(mpq(hi), 1 / mpq(lo))
    c = max(mpq(length) for length in chain.lengths)
    return int(math.ceil(c * r)) + 2  # noqa: RUF046 (gmpy2 gives an mpz)


class UnfoldedEncoding(Encoding):
    """``steps`` unrolled engine steps over slopes ``[lo, hi]``, linear in ``(y0, u)``.

    ``self.u`` is the variable ``u = 1/s`` (constrained to ``[1/hi, 1/lo]``); a model's
    slope is ``1 / u``.  Scaled coordinates: see the module docstring.
    """

    def __init__(self, chain: Chain, lo: Any, hi: Any, steps: int, *,
                 prefix: str = "s") -> None:
        self.chain = chain
        self.u = z3.Real(f"{prefix}_u")
        self.constraints: list[z3.BoolRef] = [self.u >= real(1 / mpq(hi)),
                                              self.u <= real(1 / mpq(lo))]
        self.lengths = [real(x) for x in chain.lengths]
        self.n_fold = fold_bound(chain, lo, hi)
        self._bits = max(1, (2 * self.n_fold).bit_length())
        self.states = [State.fresh(f"{prefix}{j}") for j in range(steps + 1)]
        for j in range(steps):
            self._step(j)

    # -- scaled constants ----------------------------------------------------------------
    def _scale(self, i: int, q: Any, *, along: bool) -> z3.ArithRef:
        """The constant ``q`` as a scaled along (or across) coordinate of segment ``i``."""
        x_like = (i % 2 == 0) == along
        return q * self.u if x_like else q

    def _unit(self, i: int) -> z3.ArithRef:
        """One unit across segment ``i``, scaled."""
        return self._scale(i, 1, along=False)

    def _fold(self, i: int, last: z3.ArithRef) -> tuple[z3.ArithRef, z3.BoolRef]:
        """``last`` times the across unit of segment ``i``, with its defining constraint:
        ``last`` itself across a ``Y``-like coordinate, ``last * u`` (by the bits of the
        module docstring) across an ``X``-like one."""
        if i % 2 == 0:
            return z3.ToReal(last), z3.BoolVal(True)
        if z3.is_int_value(last):  # a fold count the search has fixed
            return last.as_long() * self.u, z3.BoolVal(True)
        key = str(last)
        bits = [z3.Bool(f"{key}_bit{b}") for b in range(self._bits)]
        n = self.n_fold
        define = z3.And(last == -n + z3.Sum([z3.If(bt, 2**b, 0) for b, bt in enumerate(bits)]),
                        last <= n)
        times_u = -n * self.u + z3.Sum([z3.If(bt, 2**b * self.u, real(0))
                                        for b, bt in enumerate(bits)])
        return times_u, define

    # -- the step relation in scaled coordinates ----------------------------------------
    def _forward(self, nxt: State, i: int, u: Any, sg: Any, ta: Any, b: Any) -> z3.BoolRef:
        length = self._scale(i, self.chain.lengths[i], along=True)
        if self.chain.turns[i] == "left":
            return self._set(nxt, i + 1, CORRIDOR, 0, length - u, ta, -sg, RUN, b)
        c = self._scale(i, self.chain.lengths[i] - 1, along=True)
        return self._set(nxt, i + 1, CORRIDOR, 0, u - c, -ta, sg, RUN, b)

    def _back(self, nxt: State, i: int, w: Any, ta: Any, b: Any) -> z3.BoolRef:
        prev = self.chain.lengths[i - 1]
        one = self._unit(i - 1)
        if self.chain.turns[i - 1] == "left":
            return self._set(nxt, i - 1, END, self._scale(i - 1, prev, along=True) - w, one,
                             -ta, -1, RUN, b)
        return self._set(nxt, i - 1, END, w + self._scale(i - 1, prev - 1, along=True), 0,
                         ta, 1, RUN, b)

    def reach(self, cur: State, i: int, sg: int, ta: int) -> tuple[Any, Any, Any]:
        """A corridor step of segment ``i`` from ``cur``, before folding: the (scaled)
        distance ``dist`` to its end, the unfolded across coordinate ``z`` there, and the
        width ``one``; the fold count is ``last`` with ``last*one < z <= (last+1)*one``
        (heading up) or ``last*one <= z < (last+1)*one`` (down), and 0 when ``dist <= 0``."""
        c = self._scale(i, self._c_value(i), along=True)
        dist = c - cur.u if sg > 0 else cur.u
        return dist, (cur.w + dist if ta > 0 else cur.w - dist), self._unit(i)

    def _corridor(self, cur: State, nxt: State, i: int, sg: int, ta: int, last: Any, m: Any,
                  p: Any) -> z3.BoolRef:
        c = self._scale(i, self._c_value(i), along=True)
        dist, z, one = self.reach(cur, i, sg, ta)
        lr, fold_defined = self._fold(i, last)
        bracket = z3.And(lr < z, z <= lr + one) if ta > 0 else z3.And(lr <= z, z < lr + one)
        parity = z3.And(last == 2 * m + p, p >= 0, p <= 1, fold_defined)
        moving = dist > 0
        w_arr = z3.If(moving, z3.If(p == 0, z - lr, lr + one - z), cur.w)
        ta_arr = z3.If(z3.And(moving, p == 1), -ta, ta)
        touched = z3.If(moving, last - z3.If(cur.w == one, 1, 0) if ta > 0
                        else z3.If(cur.w == 0, -1, 0) - last, 0)
        target = self._c_value(i) if sg > 0 else mpq(0)
        corner_here = [w_arr == wv * one for wv in (0, 1) if self._is_vertex(i, target, wv)]
        corner = z3.And(moving, z3.Or(corner_here)) if corner_here else z3.BoolVal(False)
        stop, go = self._landing(cur, nxt, i, sg, c, w_arr, ta_arr, touched, moving, corner,
                                 one)
        # a step that does not move fixes last = 0 (it is used only when moving), so that a
        # search branching on the fold counts meets each step's one value
        return z3.And(z3.If(moving, z3.And(bracket, parity), last == 0),
                      z3.If(corner, stop, go))

    def _end(self, cur: State, nxt: State, i: int, sg: int, ta: int) -> z3.BoolRef:
        k = self.chain.k
        length = self._scale(i, self.chain.lengths[i], along=True)
        c = self._scale(i, self.chain.lengths[i] - 1, along=True)
        one = self._unit(i)
        o = side_of(self.chain.turns[i]) if i < k - 1 else side_of(self.chain.exit)
        along = length - cur.u if sg > 0 else cur.u - c
        wt = 1 if ta > 0 else 0
        across = wt * one - cur.w if ta > 0 else cur.w
        u_end = length if sg > 0 else c
        u_end_value = self.chain.lengths[i] - (0 if sg > 0 else 1)
        w_t = wt * one
        b1 = cur.b + 1
        # A: the side line first
        u_a = cur.u + across if sg > 0 else cur.u - across
        if wt == o:
            a = (self._set(nxt, i, END, u_a, w_t, sg, ta, EXIT, cur.b) if i == k - 1
                 else self._forward(nxt, i, u_a, sg, ta, cur.b))
        else:
            a = self._set(nxt, i, END, u_a, w_t, sg, -ta, RUN, b1)
        # B: the far or back line first
        w_b = cur.w + along if ta > 0 else cur.w - along
        b_ = (self._set(nxt, i, CORRIDOR, c, w_b, sg, ta, RUN, cur.b) if sg < 0
              else self._set(nxt, i, END, length, w_b, -1, ta, RUN, b1))
        # C: both at once, the square's corner
        if self._is_vertex(i, u_end_value, wt):
            cc = self._set(nxt, i, END, u_end, w_t, sg, ta, CORNER, cur.b)
        elif sg > 0:
            cc = self._forward(nxt, i, length, -1, ta, b1)
        else:
            cc = self._set(nxt, i, CORRIDOR, c, w_t, sg, -ta, RUN, b1)
        return z3.If(across < along, a, z3.If(along < across, b_, cc))

    def slope_of(self, model: z3.ModelRef) -> mpq | None:
        """The model's slope ``1 / u`` (exact: a linear model is rational)."""
        u = model_fraction(model, self.u)
        return None if u is None or u == 0 else 1 / u

