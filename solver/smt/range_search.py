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
the range that is not decided (:func:`explore_range` returns them); the rest is decided.
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass
from typing import Any

import z3
from gmpy2 import mpq
from z3.z3 import _to_expr_ref
from z3.z3core import Z3_substitute

from solver.errors import SolverFailure
from solver.geometry import Chain
from solver.smt.check import Budgets, SolverAnswer, solve
from solver.smt.encode import CORRIDOR, RUN, State, model_fraction, real
from solver.smt.paths import Exploration
from solver.smt.range_ends import RangeEnds
from solver.smt.solvers import Solvers
from solver.smt.unfolded import UnfoldedEncoding

__all__ = ["RangeExploration", "explore_range"]

MAX_PROJECTED = 40   # queued paths whose slopes are bounded one by one (else their hull)
PROJECTION_SECONDS = 5.0   # for bounding them all, after the search stopped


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
                 deadline: float, solvers: Solvers | None, ends: RangeEnds | None) -> None:
        self.enc = UnfoldedEncoding(chain, lo, hi, 0, prefix="r")
        self.lo, self.hi = lo, hi
        # the true ends when [lo, hi] is a rational outer range of them (range_ends)
        self.ends = ends if ends is not None and not ends.rational else None
        self.cap, self.limits, self.deadline, self.solvers = cap, limits, deadline, solvers
        self.y0, self.u = z3.Real("y0"), self.enc.u
        self.nxt = State.fresh("n")
        # the step formulas of each (location, fold count), over the current state's terms
        self._cur = (z3.Real("c_u"), z3.Real("c_w"), z3.Int("c_b"))
        self._steps: dict[tuple[Any, int | None], Any] = {}
        self._conditions: dict[int, tuple[z3.BoolRef, ...]] = {}   # of every subterm seen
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
    def _step(self, path: _Path, fold: int | None) -> Any:
        """The step from ``path`` (with the fold count ``fold`` in a corridor) as the tree
        of :meth:`_tree`: the encoding's step formula, built and taken apart once per
        location and count, over the current state's three terms as variables (``_cur``),
        for which each reading puts in the path's terms."""
        key = (path.loc, fold)
        if key not in self._steps:
            i, part, sg, ta = path.loc
            cur = State(z3.IntVal(i), z3.IntVal(part), self._cur[0], self._cur[1],
                        z3.IntVal(sg), z3.IntVal(ta), z3.IntVal(RUN), self._cur[2])
            f = (self.enc._end(cur, self.nxt, i, sg, ta) if fold is None else
                 self.enc._corridor(cur, self.nxt, i, sg, ta, z3.IntVal(fold),
                                    z3.IntVal(fold // 2), z3.IntVal(fold % 2)))
            # the formula is kept with its tree: its subterms, whose ids key the memo of
            # conditions, then stay alive (a freed term's id could be given to another)
            self._steps[key] = (f, self._tree(f, self._conditions))
        return self._steps[key][1]

    def _tree(self, e: z3.ExprRef, memo: dict[int, tuple[z3.BoolRef, ...]]) -> Any:
        """``e`` as nested tuples: ``("and", parts)``, ``("if", c, conditions, then,
        else)``, ``("def", field, term, conditions)``, ``("atom", e, conditions)``, where
        ``conditions`` are those of the ``If`` terms inside (nested ones too); ``memo``
        is :func:`_conditions`'s, and also tells which conditions have ``If`` terms."""
        if z3.is_and(e):
            return ("and", [self._tree(c, memo) for c in e.children()])
        if z3.is_app_of(e, z3.Z3_OP_ITE):
            c, a, b = e.children()
            return ("if", c, _conditions(c, memo), self._tree(a, memo), self._tree(b, memo))
        if z3.is_eq(e):
            for lhs, rhs in ((e.arg(0), e.arg(1)), (e.arg(1), e.arg(0))):  # 1 == n_b too
                if lhs.get_id() in self._names:
                    return ("def", self._names[lhs.get_id()], rhs, _conditions(rhs, memo))
        return ("atom", e, _conditions(e, memo))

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
            literals, defs = self._read(self._step(path, fold), path.state, model)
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
            here = z3.And(fresh) if fresh else z3.BoolVal(True)
            if not z3.is_true(model.eval(here, model_completion=True)):
                # the point must lie in its own child, or blocking it would not move on
                raise SolverFailure(f"the range search read a step at depth {path.depth} "
                                    "whose literals the point does not satisfy")
            block = z3.Not(here)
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

    def _read(self, tree: Any, state: State, model: z3.ModelRef
              ) -> tuple[list[z3.BoolRef], dict[str, z3.ArithRef]]:
        """The side of the step the model takes (module docstring): its literals and the
        next state's terms.

        Every condition met on the way (of an ``If`` the model passes, or of an ``If`` term
        inside what it keeps) is decided at the model's point; the literals are those
        conditions, true or negated, and the atoms kept, and every kept term is the
        template's with each decided condition replaced by its value and the current
        state by the path's terms.  (A condition of an ``If`` term in a side not taken may
        be decided too: the child is then a smaller piece of the branch, and the pieces
        still partition it.)"""
        cur = _Substitution(list(zip(self._cur, (state.u, state.w, state.b))))
        truth: dict[int, tuple[z3.BoolRef, bool]] = {}

        def decide(c: z3.BoolRef) -> bool:
            if c.get_id() not in truth:
                value = model.eval(cur(c), model_completion=True)
                truth[c.get_id()] = (c, z3.is_true(value))
            return truth[c.get_id()][1]

        kept_defs: list[Any] = []
        kept_atoms: list[Any] = []
        todo = [tree]
        while todo:
            node = todo.pop()
            if node[0] == "and":
                todo.extend(node[1])
            elif node[0] == "if":
                for c in node[2]:
                    decide(c)
                todo.append(node[3] if decide(node[1]) else node[4])
            else:
                for c in node[-1]:
                    decide(c)
                (kept_defs if node[0] == "def" else kept_atoms).append(node)
        put = _Substitution(cur.pairs + [(c, z3.BoolVal(v)) for c, v in truth.values()])

        def inside(c: z3.BoolRef) -> z3.BoolRef:   # a condition with its insides decided
            if not self._conditions[c.get_id()]:
                return cur(c)
            return c.decl()(*(put(x) for x in c.children()))

        literals = [z3.simplify(inside(c) if v else z3.Not(inside(c)))
                    for c, v in truth.values()]
        literals += [z3.simplify(put(a[1])) for a in kept_atoms]
        return literals, {d[1]: z3.simplify(put(d[2])) for d in kept_defs}

    def _incomplete(self, reason: str) -> None:
        self.out.complete = False
        self.out.reason = self.out.reason or reason

    def _point(self, model: z3.ModelRef) -> dict[str, Any]:
        return {"y0": model_fraction(model, self.y0), "slope": self.enc.slope_of(model)}

    def _in_range(self, path: _Path, model: z3.ModelRef | None) -> z3.ModelRef | str:
        """A model of the path's region with its slope in the true range (``model`` itself
        when it is there), ``"outside"`` when the region misses the true range, or
        ``"undecided"`` (:meth:`~solver.smt.range_ends.RangeEnds.place`); with rational
        ends the search's range is the true one, and ``model`` stands."""
        if self.ends is None:
            assert model is not None
            return model
        if model is not None:
            slope = self.enc.slope_of(model)
            if slope is not None and self.ends.contains(slope):
                return model

        def check(extra: list[z3.BoolRef]) -> z3.ModelRef | str | None:
            solver = z3.Solver()
            solver.add(*path.condition, *extra)
            # in the script too: an unsat here is what discards a path outside the range
            self._log("(push 1)")
            for lit in (*path.condition, *extra):
                self._log(f"(assert {self._sexpr(lit)})")
            self._log("(check-sat)")
            self._log("(pop 1)")
            ans = self._check(solver)
            return ans.model if ans.status == "sat" else (
                None if ans.status == "unsat" else ans.reason or "unknown")

        return self.ends.place(path.condition, self.u, check)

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
                if self.ends is not None and self._in_range(path, None) == "outside":
                    continue   # a path of the outer range's sliver only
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
                    placed = self._in_range(child, model)
                    if placed == "outside":
                        continue
                    if isinstance(placed, str):
                        self._incomplete(f"a deciding path at depth {child.depth} could not "
                                         "be placed inside the range "
                                         f"{self.ends.text() if self.ends else ''}")
                        unfinished.append(child)
                        continue
                    self.out.found = {**self._point(placed), "status": status}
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
        bound could not be computed within :data:`PROJECTION_SECONDS`: then nothing of
        the range counts as decided)."""
        groups = [[p.condition] for p in paths] if len(paths) <= MAX_PROJECTED else \
            [[p.condition for p in paths]]
        until = time.monotonic() + PROJECTION_SECONDS
        ivs = []
        for group in groups:
            region = z3.Or([z3.And(c) for c in group])
            us = [_optimum(region, self.u, lowest, until) for lowest in (True, False)]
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


class _Substitution:
    """``t -> t[a := b for (a, b) in pairs]``, simultaneous, by Z3's C call directly (the
    Python ``z3.substitute`` checks every pair's sorts at each call, which cost more than
    the substitution; the pairs here are well-sorted by construction)."""

    def __init__(self, pairs: list[tuple[z3.ExprRef, z3.ExprRef]]) -> None:
        self.pairs = pairs
        n = len(pairs)
        self._from, self._to = (z3.Ast * n)(), (z3.Ast * n)()
        for j, (a, b) in enumerate(pairs):
            self._from[j], self._to[j] = a.as_ast(), b.as_ast()

    def __call__(self, t: z3.ExprRef) -> z3.ExprRef:
        ctx = t.ctx
        return _to_expr_ref(Z3_substitute(ctx.ref(), t.as_ast(), len(self.pairs), self._from,
                                          self._to), ctx)


def _conditions(t: z3.ExprRef, memo: dict[int, tuple[z3.BoolRef, ...]]
                ) -> tuple[z3.BoolRef, ...]:
    """The conditions of the ``If`` terms inside ``t``, nested ones too; ``memo`` holds
    those of every subterm already seen (a step formula shares its subterms widely)."""
    key = t.get_id()
    if key not in memo:
        found: dict[int, z3.BoolRef] = {}
        if z3.is_app(t) and not z3.is_const(t):
            for x in t.children():
                found.update((c.get_id(), c) for c in _conditions(x, memo))
            if z3.is_app_of(t, z3.Z3_OP_ITE):
                found[t.arg(0).get_id()] = t.arg(0)
        memo[key] = tuple(found.values())
    return memo[key]


def _optimum(region: z3.BoolRef, u: z3.ArithRef, lowest: bool, until: float
             ) -> mpq | None:
    """The exact infimum (``lowest``) or supremum of ``u`` over ``region`` (its standard
    part: a bound that is approached but not attained has an infinitesimal as well), or
    None when it is not found by the monotonic time ``until``."""
    remaining = int((until - time.monotonic()) * 1000)
    if remaining <= 0:
        return None
    opt = z3.Optimize()
    opt.set("timeout", remaining)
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
                  limits: Budgets, solvers: Solvers | None = None,
                  ends: RangeEnds | None = None) -> RangeExploration:
    """Every feasible path over heights ``(0, 1)`` and slopes ``[lo, hi]`` followed to its
    end, shortest first (module docstring), until one ends with a status in ``stop``.

    ``limits.timeout_ms`` bounds the whole search, each check gets what is left; ``cap``
    (in steps) is the stated budget of a path's length.  A path still running at ``cap``
    makes the search incomplete, and ``running`` is a point of it (for the caller to
    replay); ``open_slopes`` bounds the slopes of every path not finished.

    ``ends``: the true ends of the range when they are algebraic and ``[lo, hi]`` is a
    rational outer range of them (:mod:`solver.smt.range_ends`); a deciding path then
    counts only where it meets the true range, and ``found`` is a rational point there.
    """
    start = time.monotonic()
    search = _RangeSearch(chain, mpq(lo), mpq(hi), cap, limits,
                          start + limits.timeout_ms / 1000, solvers, ends)
    search.run(heading, stop)
    search.out.seconds = time.monotonic() - start
    return search.out
