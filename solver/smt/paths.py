"""For all / there exists a height, by exploring every feasible path with Z3 (fixed slope).

The monolithic unrolling of :mod:`solver.smt.encode` leaves the segment of each step
symbolic, and Z3 slows down sharply beyond four or five segments.  Here the same step
formulas are asserted one location at a time: a *location* is (segment, part, signs);
at each step Z3 enumerates the next locations that some height in the current path
condition reaches (ALL-SAT over the location, with blocking), and the search goes down
each one with push/pop.  A path ends when its status leaves RUN.  Since every feasible
path is followed to its end, the exploration covers every height in (0, 1): a for-all
query is proved when no terminal path has an outcome outside S, and refuted by the first
one that does (its model is the counterexample height).

Depth is capped by the documented crossing bound (in steps); a path still running there
would contradict it and makes the answer ``unknown``.  The SMT-LIB2 text records the
whole search as one incremental script (push, assert, check-sat, pop), so another solver
can replay it.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import z3
from gmpy2 import mpq

from solver.geometry import Chain
from solver.smt.check import Budgets, SolverAnswer, solve
from solver.smt.encode import CORRIDOR, RUN, Encoding, State, model_fraction
from solver.smt.solvers import Solvers

__all__ = ["Exploration", "explore", "explore_orbits"]

MAX_LOG_LINES = 20_000


@dataclass
class Exploration:
    """The result of a search: the terminal path found (if any) and what it cost."""

    found: dict[str, Any] | None = None      # {"y0", "status"} of the path that decided it
    complete: bool = True                    # every feasible path was followed to its end
    reason: str = ""
    checks: int = 0
    paths: int = 0
    max_depth: int = 0
    seconds: float = 0.0
    script: list[str] = field(default_factory=list)
    last: SolverAnswer | None = None
    solvers: dict[str, dict[str, Any]] = field(default_factory=dict)  # per solver: checks, s
    running: dict[str, Any] | None = None    # a point still running at the cap, if one was

    def tally(self, ans: SolverAnswer) -> None:
        """Add one check's per-solver answers (a quorum's) to :attr:`solvers`."""
        for a in ans.answers:
            t = self.solvers.setdefault(a["name"], {"version": a["version"], "checks": 0,
                                                    "seconds": 0.0, "unknown": 0})
            t["checks"] += 1
            t["seconds"] = round(t["seconds"] + a["seconds"], 4)
            t["unknown"] += a["status"] == "unknown"


class _Search:
    """Depth-first search over feasible paths from ``initial`` at one of ``starts``.

    ``goal(state)``, when given, is checked at every running state (a trapped orbit's
    return); ``prune(state)`` is asserted at every state (e.g. a bounce budget).
    """

    def __init__(self, enc: Encoding, cap: int, limits: Budgets, deadline: float,
                 *, prefix: str = "p", solvers: Solvers | None = None) -> None:
        self.solvers = solvers
        self.enc = enc
        self.prefix = prefix
        self.chain, self.cap, self.limits, self.deadline = enc.chain, cap, limits, deadline
        self.solver = z3.Solver()
        self.y0 = z3.Real("y0")
        self.states: list[State] = [self.enc.states[0]]
        self.out = Exploration()
        self._declared: set[str] = set()
        self.goal: Any = None
        self.prune: Any = None

    # -- the incremental script ------------------------------------------------------------
    def _log(self, line: str) -> None:
        if len(self.out.script) < MAX_LOG_LINES:
            self.out.script.append(line)

    def _declare(self, expr: z3.ExprRef) -> None:
        for const in _constants(expr):
            name = const.decl().name()
            if name not in self._declared:
                self._declared.add(name)
                self._log(f"(declare-fun {name} () {const.sort().sexpr()})")

    def _assert(self, expr: z3.BoolRef) -> None:
        self._declare(expr)
        self._log(f"(assert {expr.sexpr()})")
        self.solver.add(expr)

    def _push(self) -> None:
        self._log("(push 1)")
        self.solver.push()

    def _pop(self) -> None:
        self._log("(pop 1)")
        self.solver.pop()

    def _check(self) -> SolverAnswer:
        remaining = int((self.deadline - time.monotonic()) * 1000)
        if remaining <= 0:
            return SolverAnswer("unknown", None, "timeout", 0.0)
        self._log("(check-sat)")
        self.out.checks += 1
        ans = solve(self.solver, Budgets(min(remaining, self.limits.timeout_ms),
                                   self.limits.rlimit), solvers=self.solvers)
        self.out.last = ans
        self.out.tally(ans)
        return ans

    @staticmethod
    def _who(ans: SolverAnswer) -> str:
        """Who said unknown, with the type when Z3 alone did (a quorum's reason has it)."""
        if ans.answers:
            return "+".join(a["name"] for a in ans.answers)
        return f"z3 ({ans.kind})" if ans.kind else "z3"

    def _incomplete(self, reason: str) -> None:
        """The search is incomplete; the first reason is kept (later ones follow from it
        when the search goes on, e.g. every check after the deadline is a timeout)."""
        self.out.complete = False
        self.out.reason = self.out.reason or reason

    # -- the search --------------------------------------------------------------------------
    def _state(self, j: int) -> State:
        while len(self.states) <= j:
            self.states.append(State.fresh(f"{self.prefix}{len(self.states)}"))
        return self.states[j]

    def _transition(self, j: int, loc: tuple[int, int, int, int]) -> z3.BoolRef:
        """Step ``j`` from ``loc``."""
        cur, nxt = self._state(j), self._state(j + 1)
        i, part, sg, ta = loc
        if part == CORRIDOR:
            last, m, p = (self._last(j), z3.Int(f"{self.prefix}m{j}"),
                          z3.Int(f"{self.prefix}par{j}"))
            return self.enc._corridor(cur, nxt, i, sg, ta, last, m, p)
        return self.enc._end(cur, nxt, i, sg, ta)

    def _last(self, j: int) -> z3.ArithRef:
        return z3.Int(f"{self.prefix}last{j}")

    def _next_locations(self, j: int) -> Iterator[tuple[tuple[int, int, int, int], int, Any]]:
        nxt = self._state(j + 1)
        blocked: list[z3.BoolRef] = []
        while True:
            self._push()
            if blocked:
                self._assert(z3.And(blocked))
            ans = self._check()
            self._pop()
            if ans.status == "unknown":
                self._incomplete(f"{self._who(ans)} unknown at depth {j + 1}: {ans.reason}")
                return
            if ans.status == "unsat":
                return
            assert ans.model is not None
            mdl = ans.model
            loc = tuple(mdl.eval(v, model_completion=True).as_long()
                        for v in (nxt.seg, nxt.part, nxt.sg, nxt.ta))
            status = mdl.eval(nxt.st, model_completion=True).as_long()
            here = z3.And(nxt.seg == loc[0], nxt.part == loc[1], nxt.sg == loc[2],
                          nxt.ta == loc[3], nxt.st == status)
            blocked.append(z3.Not(here))
            yield loc, status, here  # type: ignore[misc]

    def run(self, initial: z3.BoolRef, start: tuple[int, int, int, int], stop: set[int]
            ) -> None:
        """Depth-first over feasible paths; stop at the first terminal status in ``stop``."""
        self._push()
        self._assert(initial)
        try:
            self._dfs(0, start, stop)
        finally:
            self._pop()

    def _reaches_goal(self, state: State) -> bool:
        self._push()
        self._assert(self.goal(state))
        try:
            ans = self._check()
            if ans.status == "sat" and ans.model is not None:
                self.out.found = {"model": ans.model}
                return True
            if ans.status == "unknown":
                self._incomplete(f"{self._who(ans)} unknown on an orbit check: {ans.reason}")
                return True
            return False
        finally:
            self._pop()

    def _dfs(self, j: int, loc: tuple[int, int, int, int], stop: set[int]) -> bool:
        self.out.max_depth = max(self.out.max_depth, j)
        if j >= self.cap:
            self._incomplete(f"a path is still running after {self.cap} steps")
            self.out.running = self.out.running or self._running_point()
            return True
        self._push()
        self._assert(self._transition(j, loc))
        options = list(self._next_locations(j))
        try:
            for nloc, status, here in options:
                if not self.out.complete:
                    return True
                self._push()
                nxt = self._state(j + 1)
                self._assert(here if self.prune is None else z3.And(here, self.prune(nxt)))
                try:
                    if status == RUN and self.goal is not None and self._reaches_goal(nxt):
                        return True
                    if status != RUN:
                        self.out.paths += 1
                        if status in stop:
                            ans = self._check()
                            if ans.status != "sat" or ans.model is None:
                                self._incomplete("z3 could not give the model of a path")
                                return True
                            self.out.found = {**self._point(ans.model), "status": status}
                            return True
                    elif self._dfs(j + 1, nloc, stop):
                        return True
                finally:
                    self._pop()
            return not self.out.complete
        finally:
            self._pop()

    def _point(self, model: Any) -> dict[str, Any]:
        """The model's height (exact, or None when irrational)."""
        return {"y0": model_fraction(model, self.y0)}

    def _running_point(self) -> dict[str, Any] | None:
        """A point of the path that is still running at the cap (to replay), or None."""
        ans = self._check()
        return self._point(ans.model) if ans.status == "sat" else None


def _constants(expr: z3.ExprRef) -> Iterator[z3.ExprRef]:
    seen: set[int] = set()
    todo = [expr]
    while todo:
        e = todo.pop()
        if e.get_id() in seen:
            continue
        seen.add(e.get_id())
        if z3.is_const(e) and e.decl().kind() == z3.Z3_OP_UNINTERPRETED:
            yield e
        todo.extend(e.children())


def explore(chain: Chain, slope: mpq, heading: str, stop: set[int], *, cap: int,
            limits: Budgets, solvers: Solvers | None = None) -> Exploration:
    """Search the feasible paths for a terminal status in ``stop`` (see module docstring).

    ``limits.timeout_ms`` bounds the whole search; each check gets what is left.
    """
    start = time.monotonic()
    search = _Search(Encoding(chain, mpq(slope), 0, prefix="p"), cap, limits,
                     start + limits.timeout_ms / 1000, solvers=solvers)
    entrance = z3.And(search.y0 > 0, search.y0 < 1, search.enc.entrance(search.y0, heading))
    search.run(entrance, (0, CORRIDOR, 1, 1 if heading == "up" else -1), stop)
    search.out.seconds = time.monotonic() - start
    return search.out


def explore_orbits(chain: Chain, slope: mpq, period: int, starts: list[Any], *, cap: int,
                   limits: Budgets, solvers: Solvers | None = None
                   ) -> tuple[Exploration, State]:
    """Search a path from one of ``starts`` back to its own first state within ``period``
    bounces.  Each start is ``(location, state0 -> constraint)``; ``found["model"]`` is
    Z3's model, and a complete search without one proves there is no such orbit."""
    start = time.monotonic()
    search = _Search(Encoding(chain, mpq(slope), 0, prefix="o"), cap, limits,
                     start + limits.timeout_ms / 1000, prefix="o", solvers=solvers)
    s0 = search.states[0]
    search.goal = lambda st: z3.And(st.same(s0, bounces=False), st.b >= 1)
    search.prune = lambda st: st.b <= period
    for loc, constraint in starts:
        search.run(constraint(s0), loc, set())
        if search.out.found is not None or not search.out.complete:
            break
    search.out.seconds = time.monotonic() - start
    return search.out, s0
