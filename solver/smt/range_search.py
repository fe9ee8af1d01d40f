"""Every feasible path over a slope range, breadth first, each path a polygon in ``(y0, u)``.

The search of :mod:`solver.smt.paths` kept each path as the conjunction of its step
formulas, state variables and all, and handed the whole of it to a fresh solver at every
check; the checks grew with the depth, and most of the time went into building and
copying the formulas (measured on a k = 6 chain: 21 s, of which Z3 itself took 6 s).
Here a path carries what those formulas mean once its branches are chosen:

* its **state** as terms in ``(y0, u)``, ``u = 1/s``: segment, part, signs and status are
  constants, the along and across coordinates and the bounce count are linear terms
  (:class:`~solver.smt.unfolded.UnfoldedEncoding` is linear in ``(y0, u)`` once a
  corridor's fold count is fixed);
* its **condition**: the list of linear comparisons in ``(y0, u)`` that chose each branch
  of each step (a convex polygon, possibly with some of its edges or points).

One step of a path: Z3 is asked for a point of the path's polygon outside the children
found so far (two variables, linear); at that point the corridor's fold count ``L`` is
computed exactly, and the step formula of the encoding, with the path's state put in for
the current one and ``L`` fixed, is *read under the point*: every ``If`` takes the side
the point takes, and its condition (or its negation) joins the child's condition, every
equation ``next.f == t`` gives the child's ``f``.  The child's literals (among them the
fold's bracket, which pins ``L``) are then blocked, and the next point is one of another
child, until none is left.  A point of the range has one fold count and takes one side of
every ``If``, so the children partition the path's polygon: when every path has ended the
search has covered every ``(y0, s)`` of the range, each check on two variables only.

The search is a loop over a queue (no recursion), shortest paths first: a refutation at a
shallow depth is found before a long path is followed, and near a slope where the crossing
count is unbounded the paths still queued when the search stops lie close to it.  Their
slopes (the projection of their polygons, exact by linear optimisation) bound the part of
the range that is not decided; the rest is, and :func:`explore_range` returns it.
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass
from typing import Any

import z3
from gmpy2 import mpq

from solver.geometry import Chain
from solver.smt.check import Budgets, SolverAnswer, solve
from solver.smt.encode import CORRIDOR, RUN, State, model_fraction, real
from solver.smt.paths import Exploration
from solver.smt.solvers import Solvers
from solver.smt.unfolded import UnfoldedEncoding

__all__ = ["RangeExploration", "explore_range"]

MAX_PROJECTED = 40   # queued paths whose slopes are bounded one by one (else their hull)


@dataclass
class _Path:
    """A feasible path: its last location, state terms and condition (literals)."""

    depth: int
    loc: tuple[int, int, int, int]     # (segment, part, sign along, sign across)
    state: State                       # terms in (y0, u)
    condition: tuple[z3.BoolRef, ...]


@dataclass
class RangeExploration(Exploration):
    """:class:`~solver.smt.paths.Exploration` with, when the search stopped early, the
    slope intervals still holding unfinished paths (``open_slopes``, exact ``(lo, hi)``
    pairs, closed hulls) and ``stopped`` (``"cap"``, ``"time"`` or ``""``)."""

    open_slopes: list[tuple[mpq, mpq]] | None = None
    stopped: str = ""
    open_paths: int = 0


class _RangeSearch:
    def __init__(self, chain: Chain, lo: mpq, hi: mpq, cap: int, limits: Budgets,
                 deadline: float, solvers: Solvers | None) -> None:
        self.enc = UnfoldedEncoding(chain, lo, hi, 0, prefix="r")
        self.lo, self.hi = lo, hi
        self.cap, self.limits, self.deadline, self.solvers = cap, limits, deadline, solvers
        self.y0, self.u = z3.Real("y0"), self.enc.u
        self.nxt = State.fresh("n")
        # the step formulas of each (location, fold count), over the current state's terms
        self._cur = (z3.Real("c_u"), z3.Real("c_w"), z3.Int("c_b"))
        self._steps: dict[tuple[Any, int | None], z3.BoolRef] = {}
        self.out = RangeExploration()
        self.out.script += ["(declare-fun y0 () Real)", f"(declare-fun {self.u} () Real)"]
        self._names = {f.get_id(): k for k, f in zip(_FIELDS, self.nxt.fields())}
        self._text: dict[int, tuple[z3.BoolRef, str]] = {}  # a literal's text, made once

    # -- checks ----------------------------------------------------------------------------
    def _log(self, line: str) -> None:
        from solver.smt.paths import MAX_LOG_LINES

        if len(self.out.script) < MAX_LOG_LINES:
            self.out.script.append(line)

    def _sexpr(self, lit: z3.BoolRef) -> str:
        key = lit.get_id()   # the literal is kept with its text, so its id stays its own
        if key not in self._text:
            self._text[key] = (lit, lit.sexpr())
        return self._text[key][1]

    def _check(self, solver: z3.Solver) -> SolverAnswer:
        remaining = int((self.deadline - time.monotonic()) * 1000)
        if remaining <= 0:
            return SolverAnswer("unknown", None, "timeout", 0.0, kind="timeout")
        self.out.checks += 1
        ans = solve(solver, Budgets(min(remaining, self.limits.timeout_ms),
                                    self.limits.rlimit), solvers=self.solvers)
        self.out.last = ans
        self.out.tally(ans)
        return ans

    # -- one step ---------------------------------------------------------------------------
    def _step(self, path: _Path, fold: int | None) -> z3.BoolRef:
        """The step formula from ``path`` (with the fold count ``fold`` in a corridor): the
        encoding's, built once per location and count with the current state's three
        terms as variables, which are then replaced by the path's terms."""
        key = (path.loc, fold)
        if key not in self._steps:
            i, part, sg, ta = path.loc
            cur = State(z3.IntVal(i), z3.IntVal(part), self._cur[0], self._cur[1],
                        z3.IntVal(sg), z3.IntVal(ta), z3.IntVal(RUN), self._cur[2])
            self._steps[key] = (self.enc._end(cur, self.nxt, i, sg, ta) if fold is None else
                                self.enc._corridor(cur, self.nxt, i, sg, ta, z3.IntVal(fold),
                                                   z3.IntVal(fold // 2), z3.IntVal(fold % 2)))
        st = path.state
        return z3.substitute(self._steps[key], *zip(self._cur, (st.u, st.w, st.b)))

    def children(self, path: _Path) -> list[tuple[_Path, int, z3.ModelRef]] | None:
        """Every child of ``path`` with its status and a point of it; ``None`` when a check
        was not decided (the search is then incomplete).

        Each check asks for a point of the path's polygon outside the children found so
        far: two variables, linear.  At that point the corridor's fold count is computed
        exactly (:meth:`~solver.smt.unfolded.UnfoldedEncoding.reach`), the step with that
        count is read under the point, and the child's literals (which include the fold's
        bracket, so they pin the count) are blocked."""
        solver = z3.Solver()
        solver.add(*path.condition)
        self._log("(push 1)")
        for lit in path.condition:
            self._log(f"(assert {self._sexpr(lit)})")
        out: list[tuple[_Path, int, z3.ModelRef]] = []
        while True:
            self._log("(check-sat)")
            ans = self._check(solver)
            if ans.status == "unknown":
                self._log("(pop 1)")
                who = "+".join(a["name"] for a in ans.answers) or "z3"
                reason = ("timeout" if ans.kind == "timeout" or ans.reason == "timeout"
                          else f"{who} unknown at depth {path.depth + 1}: {ans.reason}")
                self.out.stopped = "time" if reason == "timeout" else ""
                self._incomplete(reason)
                return None
            if ans.status == "unsat":
                self._log("(pop 1)")
                return out
            model = ans.model
            fold = self._fold_at(path, model) if path.loc[1] == CORRIDOR else None
            literals: list[z3.BoolRef] = []
            defs: dict[str, z3.ArithRef] = {}
            self._read(z3.simplify(self._step(path, fold)), model, literals, defs)
            known = {lit.get_id() for lit in path.condition}
            fresh = []
            for lit in literals:
                if not z3.is_true(lit) and lit.get_id() not in known:
                    known.add(lit.get_id())
                    fresh.append(lit)
            state = State(*(defs[k] for k in _FIELDS))
            loc = tuple(_int(getattr(state, k)) for k in ("seg", "part", "sg", "ta"))
            child = _Path(path.depth + 1, loc, state, path.condition + tuple(fresh))  # type: ignore[arg-type]
            out.append((child, _int(state.st), model))
            block = z3.Not(z3.And(fresh)) if fresh else z3.BoolVal(False)
            self._log(f"(assert {block.sexpr()})")
            solver.add(block)

    def _fold_at(self, path: _Path, model: z3.ModelRef) -> int:
        """The fold count of the corridor step from ``path`` at the model's point."""
        i, _, sg, ta = path.loc
        dist, z, one = (model_fraction(model, t + real(0))   # a constant too is a term
                        for t in self.enc.reach(path.state, i, sg, ta))
        assert dist is not None  # a linear term at a rational point is rational
        assert z is not None
        assert one is not None
        if dist <= 0:
            return 0
        q = z / one
        return int(math.ceil(q) - 1 if ta > 0 else math.floor(q))   # gmpy2 gives an mpz

    def _read(self, f: z3.ExprRef, model: z3.ModelRef, literals: list[z3.BoolRef],
              defs: dict[str, z3.ArithRef]) -> None:
        """The side of ``f`` the model takes: literals and definitions (module docstring)."""
        todo = [f]
        while todo:
            e = todo.pop()
            if z3.is_and(e):
                todo.extend(e.children())
            elif z3.is_app_of(e, z3.Z3_OP_ITE):
                c, a, b = e.children()
                c = self._term(c, model, literals)
                taken = z3.is_true(model.eval(c, model_completion=True))
                literals.append(z3.simplify(c if taken else z3.Not(c)))
                todo.append(a if taken else b)
            elif z3.is_eq(e) and e.arg(0).get_id() in self._names:
                defs[self._names[e.arg(0).get_id()]] = z3.simplify(
                    self._term(e.arg(1), model, literals))
            elif z3.is_eq(e) and e.arg(1).get_id() in self._names:  # z3 may write 1 == n_b
                defs[self._names[e.arg(1).get_id()]] = z3.simplify(
                    self._term(e.arg(0), model, literals))
            elif not z3.is_true(e):
                literals.append(z3.simplify(self._term(e, model, literals)))

    def _term(self, t: z3.ExprRef, model: z3.ModelRef, literals: list[z3.BoolRef]
              ) -> z3.ExprRef:
        """``t`` with every ``If`` in it replaced by the side the model takes (whose
        condition joins ``literals``), all of one nesting level at once."""
        if "(ite " not in t.sexpr():   # most terms have none: their text says so cheaply
            return t
        ites = _ites(t)
        while ites:
            pairs = []
            for ite in ites:
                c, a, b = ite.children()
                c = self._term(c, model, literals)
                taken = z3.is_true(model.eval(c, model_completion=True))
                literals.append(z3.simplify(c if taken else z3.Not(c)))
                pairs.append((ite, a if taken else b))
            t = z3.simplify(z3.substitute(t, *pairs))
            ites = _ites(t)
        return t

    def _incomplete(self, reason: str) -> None:
        self.out.complete = False
        self.out.reason = self.out.reason or reason

    def _point(self, model: z3.ModelRef) -> dict[str, Any]:
        return {"y0": model_fraction(model, self.y0), "slope": self.enc.slope_of(model)}

    # -- the search ---------------------------------------------------------------------------
    def run(self, heading: str, stop: set[int]) -> None:
        ta = 1 if heading == "up" else -1
        zero = z3.IntVal(0)
        start = State(zero, z3.IntVal(CORRIDOR), real(0), self.y0, z3.IntVal(1),
                      z3.IntVal(ta), z3.IntVal(RUN), zero)
        condition = (self.y0 > 0, self.y0 < 1, *self.enc.constraints)
        queue = deque([_Path(0, (0, CORRIDOR, 1, ta), start, condition)])
        unfinished: list[_Path] = []
        while queue:
            path = queue.popleft()
            self.out.max_depth = max(self.out.max_depth, path.depth)
            if path.depth >= self.cap:
                self.out.stopped = self.out.stopped or "cap"
                self._incomplete(f"a path is still running after {self.cap} steps")
                if self.out.running is None:
                    self.out.running = self._any_point(path)
                unfinished.append(path)
                continue
            kids = self.children(path)
            if kids is None:
                unfinished += [path, *queue]
                if self.out.running is None:   # a point of the deepest unfinished path
                    self.out.running = self._any_point(unfinished[-1])
                break
            for child, status, model in kids:
                if status == RUN:
                    queue.append(child)
                    continue
                self.out.paths += 1
                if status in stop:
                    self.out.found = {**self._point(model), "status": status}
                    return
        if unfinished:
            self.out.open_paths = len(unfinished)
            self.out.open_slopes = self._slopes(unfinished)

    def _any_point(self, path: _Path) -> dict[str, Any] | None:
        solver = z3.Solver()
        solver.add(*path.condition)
        ans = solve(solver, Budgets(2000, self.limits.rlimit), solvers=None)
        return self._point(ans.model) if ans.status == "sat" else None

    def _slopes(self, paths: list[_Path]) -> list[tuple[mpq, mpq]] | None:
        """The closed slope intervals holding the unfinished paths, merged (``None`` if a
        bound could not be computed: then nothing of the range counts as decided)."""
        groups = [[p.condition] for p in paths] if len(paths) <= MAX_PROJECTED else \
            [[p.condition for p in paths]]
        ivs = []
        for group in groups:
            region = z3.Or([z3.And(c) for c in group])
            us = [_optimum(region, self.u, lowest) for lowest in (True, False)]
            if us[0] is None or us[1] is None:
                return None
            ivs.append((1 / us[1], 1 / us[0]))
        ivs.sort()
        merged: list[tuple[mpq, mpq]] = []
        for a, b in ivs:
            if merged and a <= merged[-1][1]:
                merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
            else:
                merged.append((a, b))
        return merged


_FIELDS = ("seg", "part", "u", "w", "sg", "ta", "st", "b")


def _int(t: z3.ExprRef) -> int:
    return int(z3.simplify(t).as_long())


def _ites(t: z3.ExprRef) -> list[z3.ExprRef]:
    """The outermost ``If`` terms of ``t`` (each shared subterm visited once)."""
    out, seen, todo = [], set(), [t]
    while todo:
        e = todo.pop()
        if e.get_id() in seen:
            continue
        seen.add(e.get_id())
        if z3.is_app_of(e, z3.Z3_OP_ITE) and not z3.is_bool(e):
            out.append(e)
        elif z3.is_app(e) and not z3.is_const(e):
            todo.extend(e.children())
    return out


def _optimum(region: z3.BoolRef, u: z3.ArithRef, lowest: bool) -> mpq | None:
    """The exact infimum (``lowest``) or supremum of ``u`` over ``region`` (its standard
    part: a bound that is approached but not attained has an infinitesimal as well)."""
    opt = z3.Optimize()
    opt.set("timeout", 5000)
    opt.add(region)
    h = opt.minimize(u) if lowest else opt.maximize(u)
    if opt.check() != z3.sat:
        return None
    vals = h.lower_values() if lowest else h.upper_values()
    inf, std = _number(vals[0]), _number(vals[1])
    return std if inf == 0 else None


def _number(v: z3.ExprRef) -> mpq | None:
    if z3.is_rational_value(v):
        return mpq(v.as_fraction())
    return mpq(v.as_long()) if z3.is_int_value(v) else None


def explore_range(chain: Chain, lo: mpq, hi: mpq, heading: str, stop: set[int], *, cap: int,
                  limits: Budgets, solvers: Solvers | None = None) -> RangeExploration:
    """Every feasible path over heights ``(0, 1)`` and slopes ``[lo, hi]`` followed to its
    end, shortest first (module docstring), until one ends with a status in ``stop``.

    ``limits.timeout_ms`` bounds the whole search, each check gets what is left; ``cap``
    (in steps) is the stated budget of a path's length.  A path still running at ``cap``
    makes the search incomplete, and ``running`` is a point of it (for the caller to
    replay); ``open_slopes`` bounds the slopes of every path not finished.
    """
    start = time.monotonic()
    search = _RangeSearch(chain, mpq(lo), mpq(hi), cap, limits,
                          start + limits.timeout_ms / 1000, solvers)
    search.run(heading, stop)
    search.out.seconds = time.monotonic() - start
    return search.out
