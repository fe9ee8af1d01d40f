"""``for all`` / ``exists`` a height and a slope in ``[A, B]``: Z3 on the linear encoding.

Both routes use :class:`~solver.smt.unfolded.UnfoldedEncoding`, in which every step is
linear in ``(y0, u)``, ``u = 1/s``, with integer fold counts (QF_LIRA).  Z3 decides such
queries completely, and its models are rational, so a witness is never refused for being
irrational.

* :func:`prove_complete` (no depth chosen): first :func:`witness_search`, the engine at
  a grid of rational points (a refutation is cheapest found where it is, and replayed);
  then the path exploration of :func:`~solver.smt.range_search.explore_range` follows
  every feasible path (each a polygon in ``(y0, u)``) until its status leaves RUN.  When
  every path ends, the search covers every ``(y0, s)`` of the range: ``for-all`` is
  proved when no terminal path has an outcome outside S, and refuted by the first that
  does; ``exists`` the other way round.  When the search stops early (its time, or the
  step budget :data:`RANGE_CAP_STEPS`), the answer is ``unknown`` with the slopes it
  decided anyway and a reason (:func:`_unsettled`): ``unbounded`` near a slope with a
  trapped trajectory, where paths run arbitrarily long, with a point of such a path
  replayed by the engine.
* :func:`prove_bounded` (``steps`` given): one unrolling of that depth, in two queries;
  ``unknown`` ("bound too small") when some trajectory is still running at the bound.

Every counterexample and witness is replayed by the engine at its exact ``(y0, s)``.
"""

from __future__ import annotations

from typing import Any

import z3
from gmpy2 import mpq

from solver.engine import EntranceStart, run
from solver.errors import SolverFailure
from solver.geometry import Chain
from solver.numbers.exact import to_text
from solver.smt.check import Budgets, smtlib, solve
from solver.smt.encode import CORNER, EXIT, RETURNED, RUN, model_fraction
from solver.smt.range_ends import RangeEnds
from solver.smt.range_search import RangeExploration, explore_range
from solver.smt.solvers import Solvers
from solver.smt.unfolded import UnfoldedEncoding
from solver.verdicts import Verdict

__all__ = ["RANGE_CAP_STEPS", "WITNESS_GRID", "prove_bounded", "prove_complete",
           "witness_search"]

# the stated budget of a path's length, in steps (the search is a loop, not a recursion)
RANGE_CAP_STEPS = 600
# the witness search: the engine at WITNESS_GRID x WITNESS_GRID points of the range
WITNESS_GRID = 12


def witness_search(chain: Chain, lo: mpq, hi: mpq, heading: str, deciding: set[int],
                   grid: int | None = None) -> dict[str, Any] | None:
    """The refutation (or witness) looked for first, where it is cheapest: the engine
    run at the ``n x n`` rational points ``y0 = (2i+1)/(2n)``, ``s = lo + (hi - lo) *
    (2j+1)/(2n)`` (``n = grid``, default :data:`WITNESS_GRID`; 0 skips it).

    A point whose outcome decides the claim is returned with its status (the caller
    replays it); ``None`` when none does, and then only the complete search can decide.
    Each run is the engine's, within its own budget; a point it leaves undecided is
    skipped.
    """
    n = grid if grid is not None else WITNESS_GRID
    status_of = {"exit": EXIT, "returned": RETURNED, "corner": CORNER}
    runs = 0
    for j in range(n):
        s = lo + (hi - lo) * mpq(2 * j + 1, 2 * n)
        for i in range(n):
            y0 = mpq(2 * i + 1, 2 * n)
            runs += 1
            d = run(chain, EntranceStart(y0, s, heading))
            status = status_of.get(d.outcome.value)
            if status in deciding:
                return {"y0": y0, "slope": s, "status": status, "runs": runs}
    return None


def _deciding(wanted: list[int], quantifier: str) -> list[int]:
    """The terminal statuses that decide the claim: outside S for ``for-all``, inside S
    for ``exists``."""
    every = {EXIT, RETURNED, CORNER}
    return sorted(every - set(wanted)) if quantifier == "for-all" else sorted(wanted)


def prove_complete(chain: Chain, slope_range: tuple[Any, Any], heading: str,
                   wanted: list[int], quantifier: str, limits: Budgets,
                   solvers: Solvers | None = None) -> Any:
    """Every feasible path of the range followed to its end (module docstring)."""
    from solver.smt.queries import ProofResult, _replay, _script

    ends = RangeEnds(*slope_range)
    inner, (lo, hi) = ends.inner(), ends.outer()
    deciding = set(_deciding(wanted, quantifier))
    seen = None if inner is None else witness_search(chain, *inner, heading, deciding)
    if seen is not None:
        cex = _replay(chain, seen["y0"], seen["slope"], heading, seen["status"])
        verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
        by: dict[str, Any] = {"name": "pipechain engine", "method": "z3", **limits.as_dict(),
                              "witness_search": {"grid": WITNESS_GRID, "runs": seen["runs"]}}
        text = _script(["; no check: the witness search (the engine at a grid of rational "
                        "points) found this point first"], limits)
        return ProofResult(verdict, f"a height and slope found by the witness search "
                           f"(engine run {seen['runs']} of a {WITNESS_GRID}x{WITNESS_GRID} "
                           "grid), replayed", cex, text, by, 0,
                           {"complete": True, "note": "one replayed point decides the claim"})
    search = explore_range(chain, lo, hi, heading, deciding, cap=RANGE_CAP_STEPS,
                           limits=limits, solvers=solvers, ends=ends)
    text = _script(search.script, limits)
    info = {"name": "z3", "version": z3.get_version_string(), **limits.as_dict(),
            "method": "z3", "encoding": "QF_LIRA in (y0, 1/s), path exploration",
            "checks": search.checks, "paths": search.paths, "max_depth": search.max_depth,
            "seconds": round(search.seconds, 4)}
    bound: dict[str, Any] = {
        "steps": search.max_depth, "cap_steps": RANGE_CAP_STEPS,
        "complete": search.complete and search.found is None,
        "note": "every feasible path was followed until its status left RUN; no depth is "
                "chosen (the cap only guards against an unbounded crossing count)"}
    if not ends.rational:
        bound["searched"] = {
            "slopes": [to_text(lo), to_text(hi)],
            "note": f"a rational range holding {ends.text()}: a claim that holds on all of "
                    "it holds on the range; a deciding path counts only where it meets the "
                    "range, at a rational point strictly inside it"}
    if search.found is not None:
        y, sl = search.found["y0"], search.found["slope"]
        if y is None or sl is None:  # pragma: no cover - a linear model is rational
            return ProofResult(Verdict.UNKNOWN, "the model is irrational", None, text, info,
                               search.max_depth, bound)
        if not ends.contains(sl):  # pragma: no cover - range_ends places it inside
            raise SolverFailure(f"the search's point at slope {to_text(sl)} is outside the "
                                f"range {ends.text()}")
        cex = _replay(chain, mpq(y), mpq(sl), heading, search.found["status"])
        verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
        return ProofResult(verdict, "a height and slope found, replayed", cex, text, info,
                           search.max_depth, bound)
    if not search.complete:
        reason, decided = _unsettled(chain, heading, (ends.lo, ends.hi), quantifier, search)
        bound = {**bound, **decided}
        return ProofResult(Verdict.UNKNOWN, reason, None, text, info, search.max_depth,
                           bound)
    if quantifier == "for-all":
        return ProofResult(Verdict.PROVED, f"no height and slope violates it ({search.paths} "
                           "terminal paths)", None, text, info, search.max_depth, bound)
    return ProofResult(Verdict.REFUTED, f"no height and slope has such an outcome "
                       f"({search.paths} terminal paths)", None, text, info,
                       search.max_depth, bound)


def _unsettled(chain: Chain, heading: str, slopes: tuple[mpq, mpq], quantifier: str,
               search: RangeExploration) -> tuple[str, dict[str, Any]]:
    """Why a search that decided nothing stopped, and the slopes it decided anyway.

    Every point of the range lies on a finished path (none deciding, or the search would
    have stopped with it) or on an unfinished one, whose slopes ``search.open_slopes``
    bounds.  So on every slope of the range outside those closed intervals every height
    is decided and the claim holds (``for-all``) or fails (``exists``).

    The reason is ``unbounded`` when the unfinished paths are confined to part of the
    range (some slope is decided) or ran to the step budget: the crossing count is not
    bounded there within the budget, which is what happens near a slope with a trapped
    trajectory, where it grows without bound (the engine's bounce count at a point of the
    deepest unfinished path is given).  It is ``timeout`` when time ran out with
    unfinished paths over every slope (nothing localises the difficulty), and Z3's own
    reason when a check was not decided.  The verdict is ``unknown`` in every case.
    """
    decided = sorted(_complement(slopes, search.open_slopes),
                     key=lambda iv: (-(iv[1] - iv[0]), iv[0]))
    ivs = [{"from": to_text(a), "to": to_text(b), "from_included": a_in, "to_included": b_in}
           for a, b, a_in, b_in in decided]
    holds = "holds" if quantifier == "for-all" else "fails"
    extra: dict[str, Any] = {
        "decided": ivs, "largest_decided": ivs[0] if ivs else None,
        "decided_means": f"on these slopes every height is decided and the claim {holds}",
        "open_paths": search.open_paths,
        "open_slopes": [[to_text(a), to_text(b)] for a, b in search.open_slopes or []]}
    where = ", ".join(f"[{to_text(a)}, {to_text(b)}]" for a, b in search.open_slopes or [])
    where = where or "the range"
    if search.stopped == "cap" or (search.stopped == "time" and ivs):
        budget = (f"{RANGE_CAP_STEPS} steps (the step budget)" if search.stopped == "cap"
                  else f"{search.max_depth} steps, when time ran out")
        reason = (f"unbounded: {search.open_paths} path(s) still running after {budget}, "
                  f"all with slopes in {where}; every other path ended")
    elif search.stopped == "time":
        reason = (f"timeout after {search.checks} checks at depth {search.max_depth}; "
                  f"{search.open_paths} unfinished path(s) with slopes in {where}")
    else:
        reason = search.reason
    if search.running is not None:
        reason += _running_text(chain, heading, search.running)
    largest = ivs[0] if ivs else None
    reason += "; decided on " + (_interval_text(largest) if largest else "no slope")
    return reason, extra


def _complement(slopes: tuple[Any, Any], open_slopes: list[tuple[mpq, mpq]] | None
                ) -> list[tuple[Any, Any, bool, bool]]:
    """The parts of ``[lo, hi]`` outside the merged closed intervals ``open_slopes``, as
    ``(from, to, from included, to included)``; the intervals may reach past an algebraic
    end (the search ran on a rational range holding it: :mod:`solver.smt.range_ends`)."""
    if open_slopes is None:
        return []
    lo, hi = slopes
    out: list[tuple[Any, Any, bool, bool]] = []
    at, closed = lo, True          # the decided part starts at ``at`` (included if closed)
    for a, b in open_slopes:
        if a >= hi:
            break
        if a > at:
            out.append((at, a, closed, False))
        if b >= at:
            at, closed = b, False
    if at < hi:
        out.append((at, hi, closed, True))
    return out


def _interval_text(iv: dict[str, Any]) -> str:
    return (f"{'[' if iv['from_included'] else '('}{iv['from']}, {iv['to']}"
            f"{']' if iv['to_included'] else ')'}")


def _running_text(chain: Chain, heading: str, point: dict[str, Any]) -> str:
    """Where a path ran past the cap, and what the engine says happens there."""
    y, sl = point.get("y0"), point.get("slope")
    if y is None or sl is None:  # pragma: no cover - a linear model is rational
        return ""
    d = run(chain, EntranceStart(mpq(y), mpq(sl), heading))
    return (f" (the crossing count may be unbounded on the range: at y0={to_text(mpq(y))}, "
            f"s={to_text(mpq(sl))} the engine says {d.outcome.value} after {d.bounces} "
            "bounces)")


def prove_bounded(chain: Chain, slope_range: tuple[Any, Any], heading: str,
                  wanted: list[int], quantifier: str, n: int, limits: Budgets,
                  solvers: Solvers | None = None) -> Any:
    """A slope range by an unrolling of ``n`` steps, in two queries.

    The first asks for a height and slope whose trajectory ends *within the bound* with an
    outcome that decides the question; a model is replayed.  Only when there is none does
    the second ask whether some trajectory is still running at the bound: then the bound
    was too small and the answer is ``unknown``, never a refutation or a proof.
    """
    from solver.smt.queries import ProofResult, _replay

    bound: dict[str, Any] = {"steps": n, "complete": False,
                             "note": "bounded unrolling: a trajectory still running at the "
                                     "bound makes the answer unknown"}
    lo, hi = mpq(slope_range[0]), mpq(slope_range[1])
    enc = UnfoldedEncoding(chain, lo, hi, n)
    y0 = z3.Real("y0")
    s = z3.Solver()
    s.add(enc.constraints)
    s.add(y0 > 0, y0 < 1, enc.entrance(y0, heading))
    final = enc.final().st
    deciding = _deciding(wanted, quantifier)
    s.push()
    s.add(z3.Or([final == v for v in deciding]) if deciding else z3.BoolVal(False))
    text = smtlib(s, "QF_LIRA", limits)
    ans = solve(s, limits, solvers=solvers)
    info = {**ans.info(limits), "method": "z3", "encoding": "QF_LIRA in (y0, 1/s), unrolled"}
    if ans.status == "unknown":
        return ProofResult(Verdict.UNKNOWN, ans.reason, None, text, info, n, bound)
    if ans.status == "sat":
        assert ans.model is not None
        y = model_fraction(ans.model, y0)
        sl = enc.slope_of(ans.model)
        if y is None or sl is None:  # pragma: no cover - a linear model is rational
            return ProofResult(Verdict.UNKNOWN, "the model is irrational and cannot be "
                               "replayed exactly", None, text, info, n, bound)
        st = ans.model.eval(final).as_long()
        cex = _replay(chain, mpq(y), mpq(sl), heading, st)
        verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
        return ProofResult(verdict, "witness height found", cex, text, info, n, bound)
    s.pop()
    s.add(final == RUN)
    running_text = smtlib(s, "QF_LIRA", limits)
    running = solve(s, limits, solvers=solvers)
    info = {**info, "running_check": running.info(limits)}
    text = text + "\n; second query: is some trajectory still running at the bound?\n" + \
        running_text
    if running.status == "unknown":
        return ProofResult(Verdict.UNKNOWN, running.reason, None, text, info, n, bound)
    if running.status == "sat":
        return ProofResult(Verdict.UNKNOWN, f"bound too small: some trajectory is still "
                           f"running after {n} steps", None, text, info, n, bound)
    bound = {**bound, "complete": True,
             "note": "every trajectory in the range ends within the bound"}
    if quantifier == "for-all":
        return ProofResult(Verdict.PROVED, "no height violates it", None, text, info, n, bound)
    return ProofResult(Verdict.REFUTED, "no height has such an outcome", None, text, info, n,
                       bound)
