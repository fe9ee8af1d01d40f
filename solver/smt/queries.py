"""Questions Z3 decides about a chain, each answered with a verdict and its evidence.

* :func:`prove` -- ``for all y0 in (0,1): outcome in S`` or ``exists y0: outcome in S``,
  for a fixed rational slope, or for every / some slope in ``[a, b]``.
* :func:`find_orbits` -- decides "no trapped periodic orbit of a robot started inside has
  period at most P bounces": ``proved`` (a complete search found none) or ``refuted``
  (an orbit, replayed, under ``orbit``).
* :func:`entrance_never_trapped` -- no trajectory from the entrance repeats a state.

Fixed rational slope.  Every trajectory must be covered to its end.  The search of
:mod:`solver.smt.paths` follows each feasible path (a conjunction of the step formulas
at concrete locations) until its status leaves RUN, never deeper than the worst-case
crossing bound of :func:`~solver.engine.crossing_bound` in steps (for every height, with
``y0``'s denominator replaced by ``2 p M``, the lattice on which every critical height
lies).  So ``proved`` means for all heights.

Every counterexample is turned into a canonical spec and replayed by the engine; a
model that does not replay raises :class:`~solver.errors.ReplayMismatch`.

The verdict is the one :class:`solver.verdicts.Verdict`; ``scope`` says which cases it
speaks of (a slope range is complete only within its unrolling bound, and says so).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import z3
from gmpy2 import mpq

from solver.engine import EntranceStart, FreeStart, Outcome, crossing_bound, run
from solver.errors import InvalidInput, ReplayMismatch
from solver.geometry import Chain, side_of
from solver.numbers.exact import is_rational, to_text
from solver.smt.check import DEFAULT_BUDGETS, Budgets, smtlib, solve
from solver.smt.encode import (
    CORNER,
    CORRIDOR,
    EXIT,
    RETURNED,
    RUN,
    Encoding,
    model_fraction,
)
from solver.smt.paths import MAX_LOG_LINES, Exploration, explore, explore_orbits
from solver.smt.solvers import Solvers
from solver.verdicts import Verdict

__all__ = ["ProofResult", "entrance_never_trapped", "find_orbits", "prove"]

STATUS_OF = {"exit": EXIT, "returned": RETURNED, "corner": CORNER}
STEPS_PER_CROSSING = 5


@dataclass(frozen=True)
class ProofResult:
    """A verdict with its evidence: the replayed case, the query, the solver, the scope.

    ``counterexample`` is the replayed case, if any; ``evidence`` names it in the JSON:
    ``counterexample`` (refuted), ``witness`` (an ``exists`` proved) or ``orbit`` (the
    orbit that refutes "no trapped orbit").  ``scope`` states the cases the verdict
    speaks of.
    """

    verdict: Verdict
    reason: str = ""
    counterexample: dict[str, Any] | None = None
    smtlib: str = ""
    solver: dict[str, Any] = field(default_factory=dict)
    steps: int = 0
    bound: dict[str, Any] = field(default_factory=dict)
    scope: str = ""
    evidence: str = ""

    def __post_init__(self) -> None:
        if not self.evidence:
            name = "witness" if self.verdict is Verdict.PROVED else "counterexample"
            object.__setattr__(self, "evidence", name)

    def over(self, cases: str) -> ProofResult:
        """This result with its scope: ``cases`` for a verdict over all of them, the one
        replayed case for a verdict by example, and ``cases`` marked unsettled for unknown."""
        if self.counterexample is not None:
            scope = f"one replayed {self.evidence}"
        elif self.verdict is Verdict.UNKNOWN:
            scope = f"unsettled: {cases}"
        else:
            scope = cases
        return dataclasses.replace(self, scope=scope)

    def as_json(self) -> dict[str, Any]:
        """The answer's JSON, built by :func:`solver.answer.proof_json` (the one builder)."""
        from solver.answer import proof_json

        return proof_json(self)


def _outcomes(names: list[str]) -> list[int]:
    bad = [n for n in names if n not in STATUS_OF]
    if bad or not names:
        raise InvalidInput(f"outcomes must be a non-empty list of exit, returned, corner "
                           f"(got {', '.join(bad) or 'nothing'})", field="outcomes")
    return [STATUS_OF[n] for n in names]


def _step_cap(chain: Chain, slope: mpq) -> int:
    """Steps that cover every height: the crossing bound with y0's lattice ``1/(2pM)``."""
    m = 1
    for length in chain.lengths:
        m = math.lcm(m, int(mpq(length).denominator))
    p = int(mpq(slope).numerator)
    return STEPS_PER_CROSSING * (crossing_bound(chain, slope, 2 * p * m) + 1) + 2


def _entrance_query(chain: Chain, slope: Any, heading: str, steps: int
                    ) -> tuple[z3.Solver, Encoding, z3.ArithRef]:
    enc = Encoding(chain, slope, steps)
    y0 = z3.Real("y0")
    s = z3.Solver()
    s.add(enc.constraints)
    s.add(y0 > 0, y0 < 1, enc.entrance(y0, heading))
    return s, enc, y0


def prove(chain: Chain, slope: Any, heading: str, outcomes: list[str], *, quantifier: str,
          slope_range: tuple[Any, Any] | None = None, steps: int | None = None,
          limits: Budgets = DEFAULT_BUDGETS, solvers: Solvers | None = None,
          method: str | None = None, cells: int | None = None,
          accelerate: bool = True) -> ProofResult:
    """Decide ``for all`` / ``exists`` y0 in (0,1) (and slope in ``slope_range``): outcome in S.

    For a fixed rational slope every feasible path is followed to its end
    (:mod:`solver.smt.paths`), so ``proved`` means for all heights.  A slope range is
    decided by ``method``: ``"atlas"`` (the default, and complete: the exact cells of
    :mod:`solver.atlas.prove`, ``cells`` its cell budget) or ``"z3"`` (the default when
    ``steps`` is given), in the linear encoding of :mod:`solver.smt.unfolded`: without
    ``steps`` every feasible path is followed to its end (complete; see
    :mod:`solver.smt.slope_range`), with ``steps`` a bounded unrolling of that depth,
    stated in the answer, ``unknown`` ("bound too small") when some trajectory of the range
    is still running at that depth.  The answer's ``solver.method`` says which route gave
    the verdict.
    ``solvers`` (default: Z3 alone, or what :func:`~solver.smt.solvers.using` set) decide
    each Z3 query; a quorum's disagreement is ``unknown``.  ``accelerate`` (fixed slope):
    the path search jumps over repeated patterns (:mod:`solver.smt.paths`); ``False`` is
    the plain search, one check per step, kept as the reference.
    """
    wanted = _outcomes(outcomes)
    if quantifier not in ("for-all", "exists"):
        raise InvalidInput("must be 'for-all' or 'exists'", field="quantifier")
    if slope_range is None:
        if not is_rational(slope):
            raise InvalidInput("Z3 queries at a fixed slope need a rational slope; "
                               "give an irrational one as a slope range", field="start.slope")
        cases = (f"every y0 in (0, 1) at slope {to_text(mpq(slope))}, heading {heading} "
                 "(every feasible path followed to its end)")
        return _prove_by_paths(chain, mpq(slope), heading, wanted, quantifier,
                               limits, solvers, accelerate).over(cases)
    route = method if method is not None else ("z3" if steps is not None else "atlas")
    if route not in ("atlas", "z3"):
        raise InvalidInput(f"must be 'atlas' or 'z3' (got {route!r})", field="method")
    if route == "atlas":
        if steps is not None:
            raise InvalidInput("applies only with method 'z3' (the atlas needs no depth)",
                               field="steps")
        from solver.atlas.atlas import DEFAULT_CELLS
        from solver.atlas.prove import prove_over_range

        lo, hi = slope_range
        cases = (f"every y0 in (0, 1) and slope in [{to_text(lo)}, {to_text(hi)}], heading "
                 f"{heading} (the exact atlas: every cell, edge and vertex of the range)")
        return prove_over_range(chain, heading, outcomes, quantifier=quantifier,
                                slope_range=slope_range,
                                cells=cells if cells is not None else DEFAULT_CELLS
                                ).over(cases)
    from solver.smt.slope_range import prove_bounded, prove_complete

    lo, hi = slope_range
    if steps is None:
        cases = (f"every y0 in (0, 1) and slope in [{to_text(lo)}, {to_text(hi)}], heading "
                 f"{heading} (every feasible path of the linear encoding in (y0, 1/s) "
                 "followed to its end)")
        return prove_complete(chain, slope_range, heading, wanted, quantifier, limits,
                              solvers).over(cases)
    if not (is_rational(lo) and is_rational(hi)):
        from solver.query import ALGEBRAIC_STEPS

        raise InvalidInput(ALGEBRAIC_STEPS, field="steps")
    cases = (f"every y0 in (0, 1) and slope in [{to_text(lo)}, {to_text(hi)}], heading "
             f"{heading}: complete only within the unrolling bound of {steps} steps (no "
             "trajectory is still running at the bound)")
    return prove_bounded(chain, slope_range, heading, wanted, quantifier, steps,
                         limits, solvers).over(cases)


def _prove_by_paths(chain: Chain, slope: mpq, heading: str, wanted: list[int],
                    quantifier: str, limits: Budgets, solvers: Solvers | None,
                    accelerate: bool = True) -> ProofResult:
    """A fixed rational slope: every feasible path followed to its end (solver.smt.paths)."""
    cap = _step_cap(chain, slope)
    every = {EXIT, RETURNED, CORNER}
    stop = every - set(wanted) if quantifier == "for-all" else set(wanted)
    search = explore(chain, slope, heading, stop, cap=cap, limits=limits, solvers=solvers,
                     accelerate=accelerate)
    text = _script(search.script, limits)
    info = {"name": "z3", "version": z3.get_version_string(), **limits.as_dict(),
            "method": "path exploration", "checks": search.checks, "paths": search.paths,
            "max_depth": search.max_depth, "jumps": search.jumps,
            "seconds": round(search.seconds, 4),
            "statistics": search.last.statistics if search.last else {}, **_quorum(search)}
    bound = {"steps": search.max_depth, "cap_steps": cap, "complete": search.complete,
             "note": "every feasible path was followed until its status left RUN; the cap "
                     "is the documented crossing bound in steps"
                     + ("; a jump over a repeated pattern is one step of depth, and the "
                        "depth cap 3/2 of it (solver.smt.paths)" if accelerate else "")}
    if search.found is None:
        if not search.complete:
            return ProofResult(Verdict.UNKNOWN, search.reason, None, text, info,
                               search.max_depth, bound)
        if quantifier == "for-all":
            return ProofResult(Verdict.PROVED, f"no height violates it ({search.paths} "
                               "terminal paths)", None, text, info, search.max_depth, bound)
        return ProofResult(Verdict.REFUTED, f"no height has such an outcome ({search.paths} "
                           "terminal paths)", None, text, info, search.max_depth, bound)
    y = search.found["y0"]
    if y is None:
        return ProofResult(Verdict.UNKNOWN, "the model is irrational", None, text, info,
                           search.max_depth, bound)
    cex = _replay(chain, mpq(y), slope, heading, search.found["status"])
    verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
    return ProofResult(verdict, "witness height found", cex, text, info, search.max_depth,
                       bound)


def _quorum(search: Exploration) -> dict[str, Any]:
    """Which solvers decided the checks of a search, and their totals (empty: Z3 alone)."""
    if not search.solvers:
        return {}
    return {"name": "+".join(search.solvers), "solvers": search.solvers}


def _script(lines: list[str], limits: Budgets) -> str:
    head = (f"; pipechain path exploration for z3 {z3.get_version_string()}\n"
            f"; timeout {limits.timeout_ms} ms (whole search), rlimit {limits.rlimit} per check\n"
            "(set-logic QF_LIRA)\n"
            f"(set-option :rlimit {limits.rlimit})\n")
    tail = "" if len(lines) < MAX_LOG_LINES else "; (script truncated)\n"
    return head + "\n".join(lines) + "\n" + tail


def _replay(chain: Chain, y0: mpq, slope: mpq, heading: str, status: int) -> dict[str, Any]:
    d = run(chain, EntranceStart(y0, slope, heading))
    names = {EXIT: "exit", RETURNED: "returned", CORNER: "corner", RUN: "running"}
    claimed = names[status]
    if claimed != "running" and d.outcome.value != claimed:
        raise ReplayMismatch(f"Z3 model y0={to_text(y0)} claims {claimed}, "
                             f"the engine says {d.outcome.value}")
    spec = {"chain": chain.as_json(),
            "start": {"y0": to_text(y0), "slope": to_text(slope), "heading": heading}}
    return {"y0": to_text(y0), "slope": to_text(slope), "outcome": d.outcome.value,
            "claimed": claimed, "bounces": d.bounces, "spec": spec, "replayed": True}


def find_orbits(chain: Chain, slope: mpq, period: int, *, limits: Budgets = DEFAULT_BUDGETS,
                solvers: Solvers | None = None) -> ProofResult:
    """Decide "no trapped periodic orbit of period <= ``period`` bounces" at ``slope``.

    ``proved``: the search was complete and found none; ``refuted``: an orbit, replayed
    by the engine, under ``orbit``; ``unknown``: the search ran out of a budget.
    """
    if not is_rational(slope):
        raise InvalidInput("orbit search needs a rational slope", field="start.slope")
    if not isinstance(period, int) or not 1 <= period <= 64:
        raise InvalidInput("must be an integer in [1, 64]", field="period")
    if chain.k < 2:
        return ProofResult(Verdict.PROVED, "a single segment has no junction, and every orbit "
                           "in it reaches an opening", None, "", {}, 0, {},
                           scope="every orbit of a single segment", evidence="orbit")
    cases = (f"every trapped periodic orbit of period <= {period} at slope "
             f"{to_text(mpq(slope))} (a complete search through every junction portal)")
    return _search_orbits(chain, mpq(slope), period, limits, solvers).over(cases)


def _search_orbits(chain: Chain, slope: mpq, period: int, limits: Budgets,
                   solvers: Solvers | None = None) -> ProofResult:
    """The orbit search of :func:`find_orbits`.

    Every periodic orbit crosses some junction portal forward (the chain is a path of
    segments, so a closed orbit that leaves a segment must come back), so the orbit is
    sought through a state just inside R(i+1) at ``u = 0``, for some i.
    """
    steps = (2 * chain.k + 2) * (period + 1)
    starts = []
    for seg in range(1, chain.k):
        reflex = side_of(chain.turns[seg - 1])
        for ta in (1, -1):
            def first(s0: Any, seg: int = seg, ta: int = ta, reflex: int = reflex) -> Any:
                inside = z3.And(s0.w > 0, s0.w < 1)
                wall = (z3.And(s0.w == 1 - reflex) if ta == (1 if reflex == 1 else -1)
                        else z3.BoolVal(False))
                return z3.And(s0.seg == seg, s0.part == CORRIDOR, s0.u == 0, s0.sg == 1,
                              s0.ta == ta, s0.st == RUN, s0.b == 0, z3.Or(inside, wall))
            starts.append(((seg, CORRIDOR, 1, ta), first))
    search, s0 = explore_orbits(chain, mpq(slope), period, starts, cap=steps, limits=limits,
                                solvers=solvers)
    text = _script(search.script, limits)
    info = {"name": "z3", "version": z3.get_version_string(), **limits.as_dict(),
            "method": "path exploration", "checks": search.checks, "paths": search.paths,
            "max_depth": search.max_depth, "seconds": round(search.seconds, 4),
            **_quorum(search)}
    bound = {"steps": steps, "period": period, "complete": search.complete}
    if search.found is None:
        if not search.complete:
            return ProofResult(Verdict.UNKNOWN, search.reason, None, text, info, steps, bound,
                               evidence="orbit")
        return ProofResult(Verdict.PROVED, f"no trapped orbit of period <= {period}", None,
                           text, info, steps, bound, evidence="orbit")
    if "model" not in search.found:
        return ProofResult(Verdict.UNKNOWN, search.reason, None, text, info, steps, bound,
                           evidence="orbit")
    mdl = search.found["model"]
    i = mdl.eval(s0.seg).as_long()
    w = model_fraction(mdl, s0.w)
    ta = mdl.eval(s0.ta).as_long()
    assert w is not None
    f = chain.frames[i]
    x, y = f.to_global(mpq(0), mpq(w))
    # velocity: sg = +1 along e_u, ta across e_w, relative slope r in this segment
    r = mpq(slope) if i % 2 == 0 else 1 / mpq(slope)
    vu, vw = r, mpq(ta)
    vx = vu * f.e_u[0] + vw * f.e_w[0]
    vy = vu * f.e_u[1] + vw * f.e_w[1]
    d = run(chain, FreeStart((x, y), (vx, vy)))
    if d.outcome is not Outcome.TRAPPED:
        raise ReplayMismatch(f"Z3 orbit through ({to_text(x)}, {to_text(y)}) replays as "
                             f"{d.outcome.value}, not trapped")
    spec = {"chain": chain.as_json(),
            "start": {"point": [to_text(x), to_text(y)], "velocity": [to_text(vx), to_text(vy)]}}
    orbit = {"point": [to_text(x), to_text(y)], "velocity": [to_text(vx), to_text(vy)],
             "period": d.period, "spec": spec, "replayed": True}
    return ProofResult(Verdict.REFUTED, f"a trapped orbit of period <= {period}, found and "
                       "replayed", orbit, text, info, steps, bound, evidence="orbit")


def entrance_never_trapped(chain: Chain, slope: mpq, heading: str, steps: int, *,
                           limits: Budgets = DEFAULT_BUDGETS, solvers: Solvers | None = None
                           ) -> ProofResult:
    """Z3 checks that no trajectory from the entrance repeats a state within ``steps``.

    (The reversibility argument says it never does: the entrance state has no preimage.)
    """
    s, enc, _ = _entrance_query(chain, mpq(slope), heading, steps)
    repeats = [z3.And(enc.states[a].st == RUN, enc.states[a].same(enc.states[b], bounces=False))
               for a in range(steps) for b in range(a + 1, steps + 1)]
    s.add(z3.Or(repeats))
    text = smtlib(s, "QF_LIRA", limits)
    ans = solve(s, limits, solvers=solvers)
    info = ans.info(limits)
    bound = {"steps": steps}
    cases = (f"every trajectory from the entrance at slope {to_text(mpq(slope))}, heading "
             f"{heading}: complete only within {steps} steps")
    if ans.status == "unsat":
        result = ProofResult(Verdict.PROVED, f"no state repeats within {steps} steps", None,
                             text, info, steps, bound)
    elif ans.status == "unknown":
        result = ProofResult(Verdict.UNKNOWN, ans.reason, None, text, info, steps, bound)
    else:
        # a model here would contradict the reversibility argument, and it is not replayed:
        # never a refutation (that needs a replayed counterexample), but a reported fault
        result = ProofResult(Verdict.UNKNOWN, "Z3 found a repeating state that was not "
                             "replayed; the reversibility argument says there is none, so "
                             "this is a bug to report", None, text, info, steps, bound)
    return result.over(cases)

