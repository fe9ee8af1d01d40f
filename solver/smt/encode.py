"""The chain and the robot as exact constraints, one step of the engine per unrolling step.

The geometry is encoded from first principles, as the engine computes it: a state is
``(seg, part, u, w, sg, ta, st, b)`` (segment, corridor or end square, local point,
signs of the along and across velocity, status, bounces so far).  A corridor step
folds the across coordinate with an integer ``last`` (``last < z <= last + 1`` or
``last <= z < last + 1``) and its parity ``p`` (``last = 2m + p``); an end-square step
compares the distance to the far or back line with the distance to the side line.
Touching a polygon vertex sets the status to CORNER.  Statuses other than RUN absorb.

With a fixed rational slope the encoding is linear (QF_LIRA).  With the slope as a
variable it is nonlinear (QF_NIRA): products of distances and 1/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import z3
from gmpy2 import mpq

from solver.geometry import Chain, side_of

__all__ = ["CORNER", "CORRIDOR", "END", "EXIT", "RETURNED", "RUN", "Encoding", "State", "real"]

RUN, EXIT, RETURNED, CORNER = 0, 1, 2, 3
CORRIDOR, END = 0, 1
STATUS = {EXIT: "exit", RETURNED: "returned", CORNER: "corner"}


def real(q: Any) -> z3.ArithRef:
    q = mpq(q)
    return z3.RealVal(f"{int(q.numerator)}/{int(q.denominator)}")


@dataclass(frozen=True)
class State:
    seg: z3.ArithRef
    part: z3.ArithRef
    u: z3.ArithRef
    w: z3.ArithRef
    sg: z3.ArithRef
    ta: z3.ArithRef
    st: z3.ArithRef
    b: z3.ArithRef

    @classmethod
    def fresh(cls, name: str) -> State:
        i = lambda n: z3.Int(f"{name}_{n}")  # noqa: E731
        r = lambda n: z3.Real(f"{name}_{n}")  # noqa: E731
        return cls(i("seg"), i("part"), r("u"), r("w"), i("sg"), i("ta"), i("st"), i("b"))

    def fields(self) -> tuple[z3.ArithRef, ...]:
        return (self.seg, self.part, self.u, self.w, self.sg, self.ta, self.st, self.b)

    def same(self, other: State, *, bounces: bool = True) -> z3.BoolRef:
        pairs = list(zip(self.fields(), other.fields()))
        return z3.And([a == b for a, b in (pairs if bounces else pairs[:-1])])


class Encoding:
    """``steps`` unrolled engine steps from ``states[0]`` (constrain it yourself).

    ``slope`` is a rational (linear encoding) or a z3 Real variable with ``inverse``
    constrained to ``1 / slope`` by the caller's side conditions in ``constraints``.
    """

    def __init__(self, chain: Chain, slope: Any, steps: int, *, prefix: str = "s") -> None:
        self.chain = chain
        self.constraints: list[z3.BoolRef] = []
        if isinstance(slope, z3.ArithRef):
            self.slope = slope
            inv = z3.Real(f"{prefix}_inv_slope")
            self.constraints += [slope > 0, slope * inv == 1]
            self.r, self.rinv = (slope, inv), (inv, slope)
        else:
            s = real(slope)
            self.slope = s
            self.r, self.rinv = (s, real(1 / mpq(slope))), (real(1 / mpq(slope)), s)
        self.lengths = [real(x) for x in chain.lengths]
        self.states = [State.fresh(f"{prefix}{j}") for j in range(steps + 1)]
        for j in range(steps):
            self._step(j)

    # -- helpers -------------------------------------------------------------------------
    def _c(self, i: int) -> z3.ArithRef:
        last_end = i == self.chain.k - 1 and self.chain.exit == "end"
        return self.lengths[i] if last_end else self.lengths[i] - 1

    def _is_vertex(self, i: int, u: mpq, w: int) -> bool:
        return (mpq(u), w) in self.chain.local_vertices[i]

    def _c_value(self, i: int) -> mpq:
        length = self.chain.lengths[i]
        return length if (i == self.chain.k - 1 and self.chain.exit == "end") else length - 1

    @staticmethod
    def _set(nxt: State, seg: Any, part: Any, u: Any, w: Any, sg: Any, ta: Any, st: Any,
             b: Any) -> z3.BoolRef:
        return z3.And(nxt.seg == seg, nxt.part == part, nxt.u == u, nxt.w == w, nxt.sg == sg,
                      nxt.ta == ta, nxt.st == st, nxt.b == b)

    def _forward(self, nxt: State, i: int, u: Any, sg: Any, ta: Any, b: Any) -> z3.BoolRef:
        length = self.lengths[i]
        if self.chain.turns[i] == "left":
            return self._set(nxt, i + 1, CORRIDOR, 0, length - u, ta, -sg, RUN, b)
        return self._set(nxt, i + 1, CORRIDOR, 0, u - (length - 1), -ta, sg, RUN, b)

    def _back(self, nxt: State, i: int, w: Any, ta: Any, b: Any) -> z3.BoolRef:
        length = self.lengths[i - 1]
        if self.chain.turns[i - 1] == "left":
            return self._set(nxt, i - 1, END, length - w, 1, -ta, -1, RUN, b)
        return self._set(nxt, i - 1, END, w + (length - 1), 0, ta, 1, RUN, b)

    # -- the step relation -------------------------------------------------------------
    def _step(self, j: int) -> None:
        cur, nxt = self.states[j], self.states[j + 1]
        last, m, p = z3.Int(f"last{j}"), z3.Int(f"m{j}"), z3.Int(f"p{j}")
        cs = self.constraints
        cs.append(z3.Implies(cur.st != RUN, cur.same(nxt)))
        cs.append(z3.Implies(cur.st == RUN, z3.Or(
            [z3.And(cur.seg == i, cur.part == part, cur.sg == sg, cur.ta == ta)
             for i in range(self.chain.k) for part in self._parts(i)
             for sg in (1, -1) for ta in (1, -1)])))
        for i in range(self.chain.k):
            for sg in (1, -1):
                for ta in (1, -1):
                    g = z3.And(cur.st == RUN, cur.seg == i, cur.sg == sg, cur.ta == ta)
                    cs.append(z3.Implies(z3.And(g, cur.part == CORRIDOR),
                                         self._corridor(cur, nxt, i, sg, ta, last, m, p)))
                    if END in self._parts(i):
                        cs.append(z3.Implies(z3.And(g, cur.part == END),
                                             self._end(cur, nxt, i, sg, ta)))

    def _parts(self, i: int) -> tuple[int, ...]:
        last_end = i == self.chain.k - 1 and self.chain.exit == "end"
        return (CORRIDOR,) if last_end else (CORRIDOR, END)

    def _landing(self, cur: State, nxt: State, i: int, sg: int, c: Any, w_arr: Any,
                 ta_arr: Any, touched: Any, moving: Any, corner: Any, one: Any
                 ) -> tuple[z3.BoolRef, z3.BoolRef]:
        """The step's two endings at the corridor's end ``w_arr`` (``one`` is the width in
        the encoding's units): ``stop`` at a corner, else ``go`` on (a wall bounce flips
        the heading and counts one bounce) to the exit, the next junction, the entrance or
        back through the previous junction."""
        bounced = z3.And(moving, z3.Or(w_arr == 0, w_arr == one), z3.Not(corner))
        ta_after = z3.If(bounced, -ta_arr, ta_arr)
        b_after = cur.b + touched + z3.If(bounced, 1, 0)
        u_t = c if sg > 0 else 0
        stop = self._set(nxt, i, CORRIDOR, u_t, w_arr, sg, ta_arr, CORNER, cur.b + touched)
        if sg > 0:
            if i == self.chain.k - 1 and self.chain.exit == "end":
                go = self._set(nxt, i, CORRIDOR, u_t, w_arr, sg, ta_after, EXIT, b_after)
            else:
                go = self._set(nxt, i, END, u_t, w_arr, sg, ta_after, RUN, b_after)
        elif i == 0:
            go = self._set(nxt, i, CORRIDOR, 0, w_arr, sg, ta_after, RETURNED, b_after)
        else:
            go = self._back(nxt, i, w_arr, ta_after, b_after)
        return stop, go

    def _dist(self, cur: State, i: int, sg: int) -> z3.ArithRef:
        """How far a corridor step from ``cur`` travels along segment ``i``."""
        return self._c(i) - cur.u if sg > 0 else cur.u

    def moving(self, cur: State, i: int, sg: int) -> z3.BoolRef:
        """A corridor step from ``cur`` moves (its condition in :meth:`_corridor`)."""
        return self._dist(cur, i, sg) > 0

    def _corridor(self, cur: State, nxt: State, i: int, sg: int, ta: int, last: Any, m: Any,
                  p: Any) -> z3.BoolRef:
        c = self._c(i)
        dist = self._dist(cur, i, sg)
        z = cur.w + dist * self.rinv[i % 2] if ta > 0 else cur.w - dist * self.rinv[i % 2]
        lr = z3.ToReal(last)
        bracket = z3.And(lr < z, z <= lr + 1) if ta > 0 else z3.And(lr <= z, z < lr + 1)
        parity = z3.And(last == 2 * m + p, p >= 0, p <= 1)
        moving = dist > 0
        w_arr = z3.If(moving, z3.If(p == 0, z - lr, lr + 1 - z), cur.w)
        ta_arr = z3.If(z3.And(moving, p == 1), -ta, ta)
        touched = z3.If(moving, last - z3.If(cur.w == 1, 1, 0) if ta > 0
                        else z3.If(cur.w == 0, -1, 0) - last, 0)
        target = self._c_value(i) if sg > 0 else mpq(0)
        corner_here = []
        for wv in (0, 1):
            if self._is_vertex(i, target, wv):
                corner_here.append(w_arr == wv)
        corner = z3.And(moving, z3.Or(corner_here)) if corner_here else z3.BoolVal(False)
        stop, go = self._landing(cur, nxt, i, sg, c, w_arr, ta_arr, touched, moving, corner, 1)
        return z3.And(z3.Implies(moving, z3.And(bracket, parity)), z3.If(corner, stop, go))

    def _end(self, cur: State, nxt: State, i: int, sg: int, ta: int) -> z3.BoolRef:
        length, k = self.lengths[i], self.chain.k
        c = length - 1
        o = side_of(self.chain.turns[i]) if i < k - 1 else side_of(self.chain.exit)
        r, rinv = self.r[i % 2], self.rinv[i % 2]
        along = length - cur.u if sg > 0 else cur.u - c
        wt = 1 if ta > 0 else 0
        across = (wt - cur.w) * r if ta > 0 else cur.w * r
        u_end = length if sg > 0 else c
        u_end_value = self.chain.lengths[i] - (0 if sg > 0 else 1)
        b1 = cur.b + 1
        # A: the side line first
        u_a = cur.u + across if sg > 0 else cur.u - across
        if wt == o:
            a = (self._set(nxt, i, END, u_a, wt, sg, ta, EXIT, cur.b) if i == k - 1
                 else self._forward(nxt, i, u_a, sg, ta, cur.b))
        else:
            a = self._set(nxt, i, END, u_a, wt, sg, -ta, RUN, b1)
        # B: the far or back line first
        w_b = cur.w + along * rinv if ta > 0 else cur.w - along * rinv
        b_ = (self._set(nxt, i, CORRIDOR, c, w_b, sg, ta, RUN, cur.b) if sg < 0
              else self._set(nxt, i, END, length, w_b, -1, ta, RUN, b1))
        # C: both at once, the square's corner
        if self._is_vertex(i, u_end_value, wt):
            cc = self._set(nxt, i, END, u_end, wt, sg, ta, CORNER, cur.b)
        elif sg > 0:
            cc = self._forward(nxt, i, length, -1, ta, b1)
        else:
            cc = self._set(nxt, i, CORRIDOR, c, wt, sg, -ta, RUN, b1)
        return z3.If(across < along, a, z3.If(along < across, b_, cc))

    def entrance(self, y0: Any, heading: str) -> z3.BoolRef:
        s0 = self.states[0]
        return self._set(s0, 0, CORRIDOR, 0, y0, 1, 1 if heading == "up" else -1, RUN, 0)

    def final(self) -> State:
        return self.states[-1]


def model_fraction(model: z3.ModelRef, x: z3.ArithRef) -> mpq | None:
    """An exact rational model value, or None when Z3 gave an irrational algebraic one."""
    v = model.eval(x, model_completion=True)
    if isinstance(v, z3.RatNumRef):
        return mpq(v.as_fraction())
    if isinstance(v, z3.IntNumRef):
        return mpq(v.as_long())
    return None
