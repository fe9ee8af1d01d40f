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

Following a repeated pattern symbolically (``accelerate=True``, the default of
:func:`explore`).  At a small slope ``1/q`` the robot goes back and forth through a
junction about ``q`` times, each time a little further along it, so one check per step
makes the plain search hopeless beyond small ``q`` (and its checks slow down with the
depth: every step's formula, a tree of ``If``s with integer fold variables, stays
asserted).  The accelerated search changes two things, with the argument of
:mod:`solver.engine.accelerate` ("The crossing map", "The jump") made symbolic:

* *Resolved steps.*  The ALL-SAT at each step enumerates, besides the next location and
  status, the step's *record* (:mod:`solver.smt.record`: whether a corridor step moves,
  its fold count, and the sign of each comparison its ``If``s need).  Each record is
  one class of the path condition (the records of a formula's decision tree partition
  its states), and on it the step formula is equivalent to its *resolved* form: linear
  constraints on the state and the next state as an affine image.  A path asserts the
  resolved form, so its condition is linear, with no ``If`` and no free integer but the
  jumps' ``n``; the unresolved formula is asserted only while the next step is
  enumerated.  Every height is still followed exactly once, so the search is the plain
  one, cut along records.
* *The pattern.*  At depth ``j`` of a path whose last ``2P`` plain steps
  (``P <= MAX_PERIOD``) visit the same locations twice in a row with the same records,
  ``delta = x_j - x_{j-P}`` (``x = (u, w, b)``) is read off a model and checked
  *constant*: ``x_j - x_{j-P} = x_{j-P} - x_{j-2P} = delta`` for every height of the path
  condition (an unsat check of its negation), with ``delta != 0`` in ``(u, w)``.  The set
  ``I`` of states with the pattern's ``P``-step record ``R`` is convex and the ``P``-step
  map ``F`` is affine on it (the record's literals are half-spaces and hyperplanes of
  the affine images of the state).  For each height ``F(x_{j-2P}) = x_{j-P}`` and
  ``F(x_{j-P}) = x_j``, so the linear part of ``F`` fixes ``delta``, and ``F(x_j + t
  delta) = x_j + (t + 1) delta`` wherever ``x_j + t delta`` lies in ``I``.
* *The jump.*  A fresh integer ``n >= 0`` and the state ``x' = x_j + n delta`` (linear:
  ``delta`` is a constant), with ``R`` asserted of the ``P`` steps from ``x_j + (n - 1)
  delta`` when ``n >= 1``, and *not* ``R`` of the ``P`` steps from ``x'``: both as
  resolved unrollings on fresh states, the images asserted as definitions and the
  records' conditions (literals and constraints) as ``R`` or its negation.  The
  conditions all hold exactly when the engine's ``P`` steps from that state have the
  record ``R`` (at the first one that fails, the engine's step differs).  The ``t`` with
  ``x_j + t delta`` in ``I`` form a convex set (a line meets a convex set) holding ``-2``
  and ``-1``; so ``n - 1`` in it and ``n`` not means every ``t`` in ``0 .. n - 1`` is in it
  and none above: ``n`` is *the* number of repetitions the engine makes from ``x_j``
  (the set is bounded: ``delta != 0`` and the states lie in bounded squares), and ``x'``
  is the engine's state ``n P`` steps after ``x_j``.  ``n = 0`` is the heights that
  leave the pattern at once.  Every height of the path condition goes through the jump
  (all of them have the record ``R`` twice), the search goes on from ``x'``, and a new
  pattern is looked for only among the plain steps after the jump.
* *Sound and complete.*  Each height is followed exactly once, at the engine's true
  state, through every step or jump, as in the plain search: a for-all proved means no
  height has an outcome outside S, and a found path's model is a height whose run the
  engine replays (:mod:`solver.smt.queries` replays it).
* *The cap.*  A jump counts as one step of depth, though it stands for ``n P`` engine
  steps (``n`` may be 0).  A jump needs ``2P >= 2`` plain steps since the last one, so at
  depth ``d`` a path has made at least ``2d / 3`` engine steps, and the cap in depth is
  ``3/2`` of the crossing bound in steps: a path still running there has a height whose
  run exceeds the crossing bound, which cannot be, and makes the answer ``unknown`` as
  before.  The cap proves termination; the jumps keep the search well below it.

Orbit searches (:func:`explore_orbits`) do not jump: their goal is a return to the
first state, which could lie inside a jump.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import z3
from gmpy2 import mpq

from solver.geometry import Chain
from solver.smt.check import Budgets, SolverAnswer, solve
from solver.smt.encode import CORRIDOR, RUN, Encoding, State, model_fraction, real
from solver.smt.record import Record, Resolved, resolve
from solver.smt.solvers import Solvers

__all__ = ["Exploration", "explore", "explore_orbits"]

MAX_LOG_LINES = 20_000
MAX_PERIOD = 12          # the longest pattern (in steps) a jump follows

Loc = tuple[int, int, int, int]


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
    jumps: int = 0                           # jumps over a repeated pattern followed
    answers: list[str] = field(default_factory=list)  # each check's status, as the script's

    def tally(self, ans: SolverAnswer) -> None:
        """Add one check's per-solver answers (a quorum's) to :attr:`solvers`."""
        for a in ans.answers:
            t = self.solvers.setdefault(a["name"], {"version": a["version"], "checks": 0,
                                                    "seconds": 0.0, "unknown": 0})
            t["checks"] += 1
            t["seconds"] = round(t["seconds"] + a["seconds"], 4)
            t["unknown"] += a["status"] == "unknown"


@dataclass(frozen=True)
class _Step:
    """One step of the current path: the location it leaves, its formula to ``nxt`` (with
    a corridor's ``moving`` condition and fold variables ``(last, m, p)``), and the record
    the path takes there (:mod:`solver.smt.record`; accelerated search).  A jump has no
    formula."""

    loc: Loc
    formula: z3.BoolRef | None = None
    nxt: State | None = None
    moving: z3.BoolRef | None = None
    folds: tuple[z3.ArithRef, z3.ArithRef, z3.ArithRef] | None = None
    value: Record | None = None

    @property
    def jump(self) -> bool:
        return self.formula is None

    def resolve(self, source: Any) -> Resolved:
        """This step with the record of ``source`` (a model, or a record to replay)."""
        assert self.formula is not None
        assert self.nxt is not None
        return resolve(self.formula, self.nxt, source, moving=self.moving, folds=self.folds)


class _Search:
    """Depth-first search over feasible paths from ``initial`` at one of ``starts``.

    ``goal(state)``, when given, is checked at every running state (a trapped orbit's
    return); ``prune(state)`` is asserted at every state (e.g. a bounce budget).
    ``accelerate`` jumps over repeated patterns (module docstring); ``path`` holds the
    steps of the current path, one per depth.
    """

    def __init__(self, enc: Encoding, cap: int, limits: Budgets, deadline: float,
                 *, prefix: str = "p", solvers: Solvers | None = None,
                 accelerate: bool = False) -> None:
        self.solvers = solvers
        self.accelerate = accelerate
        self.path: list[_Step] = []
        self.enc = enc
        self.prefix = prefix
        self.chain, self.cap, self.limits, self.deadline = enc.chain, cap, limits, deadline
        self.solver = z3.Solver()
        self.y0 = z3.Real("y0")
        self.states: list[State] = [self.enc.states[0]]
        self.out = Exploration()
        self._declared: set[str] = set()
        self.declarations: list[str] = []
        self.goal: Any = None
        self.prune: Any = None

    # -- the incremental script ------------------------------------------------------------
    def _log(self, line: str) -> None:
        if len(self.out.script) < MAX_LOG_LINES:
            self.out.script.append(line)

    def _declare(self, expr: z3.ExprRef) -> None:
        """Declare the new constants of ``expr``, at the top of the script (see
        :meth:`script`: a declaration inside a push would be popped with it)."""
        for const in _constants(expr):
            name = const.decl().name()
            if name not in self._declared:
                self._declared.add(name)
                self.declarations.append(f"(declare-fun {name} () {const.sort().sexpr()})")

    def finish(self, start: float) -> Exploration:
        """The search's result: its time, and its script with every declaration first."""
        self.out.seconds = time.monotonic() - start
        self.out.script[:0] = self.declarations[:MAX_LOG_LINES]
        return self.out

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
        if len(self.out.answers) < MAX_LOG_LINES:
            self.out.answers.append(ans.status)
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

    def _transition(self, cur: State, nxt: State, loc: Loc, tag: str
                    ) -> tuple[z3.BoolRef, _Step]:
        """The step from ``cur`` at ``loc`` to ``nxt`` (its fold variables named by
        ``tag``), as a formula and as a :class:`_Step`."""
        i, part, sg, ta = loc
        if part == CORRIDOR:
            last, m, p = (z3.Int(f"{self.prefix}last{tag}"), z3.Int(f"{self.prefix}m{tag}"),
                          z3.Int(f"{self.prefix}par{tag}"))
            formula = self.enc._corridor(cur, nxt, i, sg, ta, last, m, p)
            moving = self.enc.moving(cur, i, sg) if self.accelerate else None
            return formula, _Step(loc, formula, nxt, moving, (last, m, p))
        formula = self.enc._end(cur, nxt, i, sg, ta)
        return formula, _Step(loc, formula, nxt)

    def _next_locations(self, j: int, step: _Step
                        ) -> Iterator[tuple[Loc, int, Any, Resolved | None]]:
        """ALL-SAT over the next location and status of step ``j``; in the accelerated
        search also over the record of a step that goes on running, given resolved
        (module docstring)."""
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
            resolved = step.resolve(mdl) if self.accelerate and status == RUN else None
            if resolved is not None:
                here = z3.And(here, *resolved.blocking())
            blocked.append(z3.Not(here))
            yield loc, status, here, resolved  # type: ignore[misc]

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

    def _dfs(self, j: int, loc: Loc, stop: set[int]) -> bool:
        self.out.max_depth = max(self.out.max_depth, j)
        depth_cap = self.cap + self.cap // 2 if self.accelerate else self.cap
        if j >= depth_cap:
            self._incomplete(f"a path is still running after {self.cap} steps")
            self.out.running = self.out.running or self._running_point()
            return True
        self._push()
        jumped = self._jumps(j, loc, stop) if self.accelerate else None
        if jumped is not None:
            self._pop()
            return jumped
        formula, step = self._transition(self._state(j), self._state(j + 1), loc, str(j))
        if self.accelerate:      # the formula only to enumerate; a path asserts it resolved
            self._push()
        self._assert(formula)
        self.path.append(step)
        options = list(self._next_locations(j, step))
        if self.accelerate:
            self._pop()
        try:
            for nloc, status, here, resolved in options:
                if not self.out.complete:
                    return True
                self.path[j] = dataclasses.replace(
                    step, value=resolved.record if resolved is not None else None)
                if self.accelerate:
                    here = z3.And(here, resolved.step() if resolved is not None else formula)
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
            self.path.pop()
            self._pop()

    # -- jumps over a repeated pattern (module docstring) -------------------------------
    def _periods(self, j: int, loc: Loc) -> Iterator[int]:
        """The periods ``P`` whose last ``2P`` steps are plain and visit the same locations
        twice in a row, ending at ``loc`` (the location of state ``j``)."""
        for period in range(1, MAX_PERIOD + 1):
            window = self.path[j - 2 * period:j] if 2 * period <= j else None
            if window is None or any(step.jump for step in window):
                return
            seq = [step.loc for step in window] + [loc]
            if all(seq[t] == seq[t + period] for t in range(period + 1)):
                yield period

    def _jumps(self, j: int, loc: Loc, stop: set[int]) -> bool | None:
        """Jump, if the last two ``P``-step records of the path are one record and move
        the state by a constant ``delta``: then every height of the path condition goes
        through the jump, and its result is returned (True: decided).  None: no jump."""
        for period in self._periods(j, loc):
            first, second = self.path[j - 2 * period:j - period], self.path[j - period:j]
            record = [step.value for step in second]
            if [step.value for step in first] != record:
                continue
            ans = self._check()
            if ans.status != "sat" or ans.model is None:
                return None          # the plain step meets the same answer and says so
            delta = self._delta(j, period, ans.model)
            if delta is not None and self._constant(j, period, delta):
                return self._jump(j, loc, period, record, delta, stop)
        return None

    def _delta(self, j: int, period: int, model: z3.ModelRef
               ) -> tuple[mpq, mpq, mpq] | None:
        """``x_j - x_{j-P}`` in ``model`` (u, w, bounces), or None if it does not move."""
        a, b = self._state(j - period), self._state(j)
        d = [model_fraction(model, y - x) for x, y in ((a.u, b.u), (a.w, b.w), (a.b, b.b))]
        if any(v is None for v in d) or d[0] == d[1] == 0:
            return None
        return d[0], d[1], d[2]  # type: ignore[return-value]

    def _constant(self, j: int, period: int, delta: tuple[mpq, mpq, mpq]) -> bool:
        """``x_j - x_{j-P} = x_{j-P} - x_{j-2P} = delta`` for every height of the path
        condition: its negation is unsat."""
        s0, s1, s2 = (self._state(j - k * period) for k in (2, 1, 0))
        same = z3.And([_moved_by(y, x, 1, delta) for x, y in ((s0, s1), (s1, s2))])
        self._push()
        self._assert(z3.Not(same))
        ans = self._check()
        self._pop()
        return ans.status == "unsat"

    def _jump(self, j: int, loc: Loc, period: int, record: list[Any],
              delta: tuple[mpq, mpq, mpq], stop: set[int]) -> bool:
        """Go on from ``x' = x_j + n delta`` as state ``j + 1``, where ``n >= 0`` is the
        number of repetitions of ``record`` from ``x_j`` (module docstring)."""
        x, moved = self._state(j), self._state(j + 1)
        n = z3.Int(f"{self.prefix}n{j}")
        locs = [step.loc for step in self.path[j - period:j]] + [loc]
        back = State.fresh(f"{self.prefix}j{j}y0")
        self._push()
        self.path.append(_Step(loc))
        try:
            self._assert(z3.And(n >= 0, _at(moved, loc), _moved_by(moved, x, n, delta)))
            self._assert(z3.And(_at(back, loc), _moved_by(back, x, n - 1, delta)))
            holds, images = self._unroll(back, locs, record, f"j{j}y")
            self._assert(z3.And(*images, z3.Implies(n >= 1, z3.And(holds))))
            holds, images = self._unroll(moved, locs, record, f"j{j}z")
            self._assert(z3.And(*images, z3.Not(z3.And(holds))))
            self.out.jumps += 1
            return self._dfs(j + 1, loc, stop)
        finally:
            self.path.pop()
            self._pop()

    def _unroll(self, start: State, locs: list[Loc], record: list[Record], tag: str
                ) -> tuple[list[z3.BoolRef], list[z3.BoolRef]]:
        """The ``P`` steps of ``record`` from ``start`` along ``locs``, resolved on fresh
        states: for each step, the condition that its state has its part of the record,
        and the equalities that give the next state as the record's affine image (true
        or not the condition: an image is only a definition).  The conditions all hold
        exactly when the engine's ``P`` steps from ``start`` have the record: each state
        is then the engine's, and at the first one that fails the engine's step differs."""
        holds, images = [], []
        cur = start
        for t, r in enumerate(record):
            nxt = State.fresh(f"{self.prefix}{tag}{t + 1}")
            _, step = self._transition(cur, nxt, locs[t], f"{tag}{t}")
            resolved = step.resolve(r)
            holds.append(resolved.holds())
            images.append(z3.And(*resolved.image))
            cur = nxt
        return holds, images

    def _point(self, model: Any) -> dict[str, Any]:
        """The model's height (exact, or None when irrational)."""
        return {"y0": model_fraction(model, self.y0)}

    def _running_point(self) -> dict[str, Any] | None:
        """A point of the path that is still running at the cap (to replay), or None."""
        ans = self._check()
        return self._point(ans.model) if ans.status == "sat" else None


def _at(state: State, loc: Loc) -> z3.BoolRef:
    """``state`` is running at location ``loc``."""
    return z3.And(state.seg == loc[0], state.part == loc[1], state.sg == loc[2],
                  state.ta == loc[3], state.st == RUN)


def _moved_by(new: State, old: State, times: Any, delta: tuple[mpq, mpq, mpq]
              ) -> z3.BoolRef:
    """``new = old + times * delta`` in ``(u, w, b)`` (``times`` an integer or a term)."""
    du, dw, db = delta
    return z3.And(new.u == old.u + times * real(du), new.w == old.w + times * real(dw),
                  new.b == old.b + times * int(db))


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
            limits: Budgets, solvers: Solvers | None = None, accelerate: bool = True
            ) -> Exploration:
    """Search the feasible paths for a terminal status in ``stop`` (see module docstring).

    ``limits.timeout_ms`` bounds the whole search; each check gets what is left.
    ``accelerate=False`` is the plain search, one check per step (the reference).
    """
    start = time.monotonic()
    search = _Search(Encoding(chain, mpq(slope), 0, prefix="p"), cap, limits,
                     start + limits.timeout_ms / 1000, solvers=solvers,
                     accelerate=accelerate)
    entrance = z3.And(search.y0 > 0, search.y0 < 1, search.enc.entrance(search.y0, heading))
    search.run(entrance, (0, CORRIDOR, 1, 1 if heading == "up" else -1), stop)
    return search.finish(start)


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
    return search.finish(start), s0
