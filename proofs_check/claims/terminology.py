"""Section 3 (Problem Definition and Single-Segment Analysis): the End Block setting, eps_B,
eps_T, the two-reflection remark and rmk:special_case.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from typing import Any

import z3
from gmpy2 import mpq

from proofs_check.claims.endblock_classification import Decided
from proofs_check.claims.periodicity import EXIT_ENDS, ends_in
from proofs_check.registry import Found
from proofs_check.toolkit.classes import GRID_TRACES, chains, grid, rats
from proofs_check.toolkit.endblock import check_implies
from proofs_check.toolkit.pipes import chain_sweep, search_pipes
from proofs_check.toolkit.rectangle import all_proved, floor_of
from proofs_check.toolkit.replay import pipe_spec
from proofs_check.toolkit.trajectory import Run, path, point_text, text_of
from proofs_check.toolkit.z3query import proved_if_unsat, query_json
from proofs_check.verdicts import Check, Reading, Repair, refuted_or_unknown
from solver.decide import decide
from solver.engine import Outcome
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.numbers.exact import to_text
from solver.verdicts import Verdict

# -- sec:terminology/definition-endblock ----------------------------------------------------

EB_L = (mpq(1), mpq(3, 2), mpq(2), mpq(5, 2), mpq(7, 3), mpq(5), mpq(11, 2))


def endblock_setting() -> Found:
    wrong: list[dict[str, Any]] = []
    for length in EB_L:
        chain = Chain.build([length], [], "right")
        l0 = length - 1
        want = {
            (mpq(0), mpq(0)),
            (mpq(0), mpq(1)),
            (l0, mpq(0)),
            (length, mpq(0)),
            (length, mpq(1)),
        }
        got = set(chain.polygon)
        entrance, exit_ = chain.openings
        if got != want or (l0 > 0 and (l0, mpq(1)) in got):
            wrong.append({"L": text_of(length), "vertices": sorted(map(point_text, got))})
        if sorted(entrance) != [(0, 0), (0, 1)] or sorted(exit_) != [(l0, 0), (length, 0)]:
            wrong.append(
                {
                    "L": text_of(length),
                    "openings": [list(map(point_text, o)) for o in (entrance, exit_)],
                }
            )
    # between consecutive bounces on opposite walls the robot travels s horizontally
    runs = steps = 0
    for length in EB_L:
        chain = Chain.build([length], [], "right")
        for s in rats(3):
            for y0 in (mpq(1, 3), mpq(1, 2)):
                run = path(chain, y0, s)
                if run is None:
                    continue
                runs += 1
                pts = run.points[1:-1]
                for p, q in itertools.pairwise(pts):
                    if {p[1], q[1]} == {0, 1}:
                        steps += 1
                        if abs(q[0] - p[0]) != s:
                            wrong.append(
                                {"spec": run.spec, "bounces": [point_text(p), point_text(q)]}
                            )
    method = "engine-exhaustive: solver geometry and traces"
    cls = (
        f"L in {[text_of(x) for x in EB_L]}: vertices exactly (0,0), (0,1), (l0,0), (L,0), "
        "(L,1) ((l0,1) is not one), entrance x = 0, exit window (l0,L) x {0}; "
        f"{runs} runs, {steps} opposite-wall steps of horizontal length s"
    )
    main = (
        Check(
            Verdict.PROVED,
            method,
            f"checked over the class: {cls}",
            None,
            {"runs": runs, "steps": steps, "grid": grid(rats(3), GRID_TRACES)},
        )
        if not wrong
        else Check(Verdict.REFUTED, method, "the solver's single pipe differs", wrong[0])
    )
    rejected = []
    for y0 in ("0", "1"):
        try:
            decide(pipe_spec([mpq(5)], [], "right", mpq(y0), mpq(1)))
        except InvalidInput as exc:
            rejected.append({"y0": y0, "error": str(exc)})
    literal = (
        Check(
            Verdict.REFUTED,
            "definition: start range",
            "the paper's y0 in [0,1] includes the entrance corners (0,0) and (0,1), "
            "where the robot starts on a corner; SPEC's model has no such start",
            {"starts": rejected, "why": "y0 = 0 and y0 = 1 are polygon vertices"},
        )
        if len(rejected) == 2
        else Check(Verdict.UNKNOWN, "definition", "the engine accepted y0 on a corner")
    )
    return Found(main, None, (Reading("paper literal: y0 in the closed [0,1], L >= 2", literal),))


# -- eps_B and eps_T ------------------------------------------------------------------------


def _rem(a: mpq, b: mpq) -> mpq:
    return a - b * floor_of(a / b)


def _last_before(run: Run, l0: mpq, wall: int) -> mpq | None:
    """The x of the last real contact with ``y = wall`` at x <= l0: a bounce, or the corner
    (l0, 0) where the run ends (the path runs east until it passes x = l0)."""
    last = None
    for x, y in run.points[1:]:
        if x > l0:
            break
        if y == wall:
            last = x
    return last


def _entry_at_l0(run: Run, l0: mpq) -> tuple[mpq, int] | None:
    """Height and vertical direction where the path first reaches x = l0."""
    for p, q in itertools.pairwise(run.points):
        if p[0] < l0 <= q[0]:
            t = (l0 - p[0]) / (q[0] - p[0])
            return p[1] + t * (q[1] - p[1]), 1 if q[1] > p[1] else -1
    return None


EPS_SLOPES = (*rats(4), mpq(5), mpq(9, 2))
"""The slopes of the traces that check the eps formulas a second time (Z3 is the first)."""


def _eps_grid() -> Iterator[tuple[Run, mpq, mpq, mpq]]:
    for length in (mpq(2), mpq(5, 2), mpq(3), mpq(7, 2), mpq(5), mpq(11, 2)):
        chain = Chain.build([length], [], "right")
        for s in EPS_SLOPES:
            for y0 in (mpq(1, 4), mpq(1, 3), mpq(1, 2), mpq(3, 4)):
                run = path(chain, y0, s)
                if run is not None:
                    yield run, length - 1, y0, s


def _rem_query(name: str, start: Any, meaning: str) -> dict[str, Any]:
    """Z3: the last unfolded contact ``x_N = start + 2sN <= l0`` is ``l0 - Rem(l0 - start, 2s)``."""
    s, y0, l0 = z3.Reals("s y0 l0")
    n, k = z3.Ints("N k")
    x0 = start(s, y0)
    sol = z3.Solver()
    sol.add(
        s > 0,
        y0 > 0,
        y0 < 1,
        l0 >= 0,
        x0 + 2 * s * n <= l0,
        l0 < x0 + 2 * s * (n + 1),
        2 * s * k <= l0 - x0,
        l0 - x0 < 2 * s * (k + 1),
        l0 - (x0 + 2 * s * n) != (l0 - x0) - 2 * s * k,
    )
    return query_json(name, sol, "QF_NIRA", meaning)


def _eps_b_queries() -> list[dict[str, Any]]:
    out = [
        _rem_query(
            "eps_B distance",
            lambda s, y0: -y0 * s,
            "the last (possibly virtual, x = -y0 s) bottom contact x_N <= l0 of the "
            "unfolded ray satisfies l0 - x_N = Rem(l0 + y0 s, 2s)",
        )
    ]
    s, y0, l0, e, h = z3.Reals("s y0 l0 e h")
    k = z3.Int("k")
    sol = z3.Solver()
    # the unfolded height at x = l0 is h = y0 + l0/s = 2k + e/s
    sol.add(
        s > 0,
        y0 > 0,
        y0 < 1,
        l0 >= 0,
        e == l0 + y0 * s - 2 * s * k,
        e >= 0,
        e < 2 * s,
        h * s == l0 + y0 * s,
        z3.Not(
            z3.And(
                (h - 2 * k) * s == e,
                z3.Implies(e < s, (h - 2 * k) < 1),
                z3.Implies(e >= s, (h - 2 * k) >= 1),
            )
        ),
    )
    out.append(
        query_json(
            "eps_B entry",
            sol,
            "QF_NIRA",
            "at x = l0 the unfolded height is 2k + eps_B/s: ascending at eps_B/s when "
            "eps_B < s (bottom entry), descending at 1 - (eps_B - s)/s otherwise",
        )
    )
    return out


def eps_b() -> Found:
    queries = _eps_b_queries()
    runs, wrong, no_real, late_corner = 0, [], None, None
    for run, l0, y0, s in _eps_grid():
        runs += 1
        e = _rem(l0 + y0 * s, 2 * s)
        last = _last_before(run, l0, 0)
        dist = l0 - (last if last is not None else -y0 * s)
        entry = _entry_at_l0(run, l0)
        corner = run.outcome == "corner" and run.points[-1] == (l0, 0)
        on_arrival = corner and all(x < l0 for x, _ in run.points[:-1])
        ok = dist == e and (e == 0) == on_arrival
        if corner and e != 0 and late_corner is None:
            late_corner = {
                "spec": run.spec,
                "outcome": run.outcome,
                "bounces": run.bounces,
                "at": point_text(run.points[-1]),
                "eps_B": text_of(e),
                "why": "the robot stops at (l0,0) on its way back out of the End "
                "Block although eps_B is not 0",
            }
        if entry is not None and e != 0:
            want = (e / s, 1) if e < s else (1 - (e - s) / s, -1)
            # eps_B = s: the robot meets x = l0 in a top bounce at (l0, 1)
            ok = ok and (entry == want if e != s else entry[0] == 1)
        if not ok:
            wrong.append({"spec": run.spec, "eps_B": text_of(e), "distance": text_of(dist)})
        if last is None and no_real is None and e != 0:
            no_real = {
                "spec": run.spec,
                "outcome": run.outcome,
                "bounces": run.bounces,
                "at": point_text(run.points[-1]),
                "eps_B": text_of(e),
                "why": f"no bottom bounce precedes x = l0 = {text_of(l0)}; eps_B = l0 + y0 s "
                "is the distance to the virtual contact (-y0 s, 0)",
            }
    second = {"runs": runs, "wrong": wrong[:3], "grid": grid(EPS_SLOPES, GRID_TRACES)}
    main = proved_if_unsat(
        queries,
        "endblock-z3: QF_NIRA with integer fold counts",
        "Z3: eps_B = Rem(y0 s + l0, 2s) is the distance from the last (possibly virtual) bottom "
        f"contact to x = l0, and fixes the entry side and height; the engine's traces of {runs} "
        "single pipes agree (eps_B = 0 exactly when the robot stops at (l0,0) on arriving "
        "there)",
        {"second_route": second},
        agree=not wrong,
    )
    literal = refuted_or_unknown(
        no_real,
        "engine-search: traces",
        "the literal 'last bounce on the bottom wall' need not exist",
        unknown="every run had a real bottom bounce before l0",
        unknown_method="engine-search",
    )
    late = refuted_or_unknown(
        late_corner,
        "engine-search: traces",
        "(l0,0) is also reached on the way back, with eps_B > 0",
        unknown=f"(l0,0) was only hit with eps_B = 0 in {runs} runs",
        unknown_method="engine-search",
    )
    return Found(
        main,
        None,
        (
            Reading("literal 'last bounce on the bottom wall' (a real bounce)", literal),
            Reading("formalization's 'eps_B = 0 iff the robot hits the corner (l0,0)'", late),
        ),
    )


def _eps_t_queries() -> list[dict[str, Any]]:
    out = [
        _rem_query(
            "eps_T distance",
            lambda s, y0: (1 - y0) * s - 2 * s,
            "the last (possibly virtual, x = -(1+y0)s) top contact x_M <= l0 satisfies "
            "l0 - x_M = Rem(l0 - (1-y0)s, 2s)",
        )
    ]
    s, y0, l0 = z3.Reals("s y0 l0")
    k, j = z3.Ints("k j")
    e, t = z3.Reals("eps_B eps_T")
    sol = z3.Solver()
    sol.add(
        s > 0,
        y0 > 0,
        y0 < 1,
        l0 >= 0,
        e == l0 + y0 * s - 2 * s * k,
        e >= 0,
        e < 2 * s,
        t == l0 - (1 - y0) * s - 2 * s * j,
        t >= 0,
        t < 2 * s,
        z3.Not(z3.And(z3.Implies(e >= s, t == e - s), z3.Implies(e < s, t == e + s))),
    )
    out.append(
        query_json(
            "eps_T from eps_B",
            sol,
            "QF_NIRA",
            "eps_T = Rem(eps_B - s, 2s): eps_B - s on top entry, eps_B + s otherwise",
        )
    )
    return out


def eps_t() -> Found:
    queries = _eps_t_queries()
    runs, wrong = 0, []
    frac_cex = next_cex = None
    for run, l0, y0, s in _eps_grid():
        runs += 1
        a = _rem(l0 - (1 - y0) * s, 2 * s)
        last = _last_before(run, l0, 1)
        dist = l0 - (last if last is not None else (1 - y0) * s - 2 * s)
        if dist != a:
            wrong.append({"spec": run.spec, "eps_T": text_of(a), "distance": text_of(dist)})
        e = _rem(l0 + y0 * s, 2 * s)
        base = {
            "spec": run.spec,
            "outcome": run.outcome,
            "bounces": run.bounces,
            "at": point_text(run.points[-1]),
        }
        b = a / (2 * s)
        if frac_cex is None and b != dist:
            frac_cex = {
                **base,
                "reading_b": text_of(b),
                "distance_to_last_top_contact": text_of(dist),
                "why": "frac((l0 - (1-y0)s)/(2s)) is not the distance to the last top "
                "contact (it is that distance divided by 2s)",
            }
        # Case 9 (top entry, no End Block bounce): the exit point is the next bottom contact
        if (
            next_cex is None
            and e > s
            and run.outcome == "exit"
            and run.bounces
            and run.points[-2][0] <= l0
        ):
            u = run.points[-1][0] - l0
            if u != a:
                next_cex = {
                    **base,
                    "u_next_bottom_contact": text_of(u),
                    "Rem_formula": text_of(a),
                    "s_minus_eps_T": text_of(s - a),
                    "why": "the next (virtual) bottom contact after the top entry is "
                    "at u = s - eps_T, not at Rem(l0 - (1-y0)s, 2s)",
                }
    main = proved_if_unsat(
        queries,
        "endblock-z3: QF_NIRA with integer fold counts",
        "Z3: with the modulus 2s supplied, eps_T = Rem(l0 - (1-y0)s, 2s) is the distance from "
        "the last (possibly virtual) top contact to x = l0 and equals Rem(eps_B - s, 2s) "
        f"(eps_B - s on top entry); the engine's traces of {runs} single pipes agree",
        {"second_route": {"runs": runs, "wrong": wrong[:3]}},
        agree=not wrong,
    )
    rb = refuted_or_unknown(
        frac_cex,
        "engine-search: traces",
        "reading (b) is not the distance",
        unknown=f"no mismatch among {runs} runs",
        unknown_method="engine-search",
    )
    rc = refuted_or_unknown(
        next_cex,
        "engine-search: Case 9 exit points",
        "the appendix's 'exactly Rem(...)' fails for the next bottom contact",
        unknown="no Case 9 run found",
        unknown_method="engine-search",
    )
    repair = Repair(
        "eps_T := Rem(l0 - (1-y0) tan(alpha), 2 tan(alpha)) (two arguments) is the distance "
        "from the last (possibly virtual) top contact before the End Block to x = l0; it equals "
        "Rem(eps_B - s, 2s), so on top entry eps_T = eps_B - s in [0, s), the robot crosses "
        "x = l0 at height 1 - eps_T/s, and the next bottom contact (the exit point in Case 9) "
        "is at u = s - eps_T",
        main,
    )
    return Found(
        main,
        repair,
        (
            Reading("(b) one-argument Rem read as the fractional part of (l0-(1-y0)s)/(2s)", rb),
            Reading(
                "(c) appendix: the next virtual bottom bounce after the initial top bounce "
                "is exactly Rem(...)",
                rc,
            ),
        ),
    )


def two_reflections() -> Found:
    rec = Decided()
    return rec.found(rec.implies(lambda eb: z3.BoolVal(True), lambda p: len(p.seq) <= 2))


REPAIR_LENGTHS = (1, 2, 3, 4)


REPAIR_HALVES = (mpq(1), mpq(3, 2), mpq(2), mpq(5, 2))


REPAIR_K = 3


def special_case() -> Found:
    one = mpq(1)
    found, tried = search_pipes([one], {Outcome.EXIT})
    method = "engine-search: exact partition of single pipes at slope 1"
    main = refuted_or_unknown(
        found,
        method,
        "slope 1 stops at a corner",
        unknown=f"every y0 exited in {tried} pipes",
        evidence={"tried": tried},
    )
    slope1 = lambda eb: eb.s == 1  # noqa: E731
    pipe_not_ret = check_implies(slope1, ends_in("exit", "corner"))
    chain_ret, swept = chain_sweep(
        chains(range(1, 4), REPAIR_HALVES), one, {Outcome.EXIT, Outcome.CORNER}
    )
    chains_not_ret = (
        Check(
            Verdict.REFUTED,
            "engine-search: exact partition of chains",
            "a chain returns the robot at slope 1",
            chain_ret,
        )
        if chain_ret
        else Check(
            Verdict.CHECKED,
            "engine-search: exact partition of chains",
            f"no return among {swept} chain/heading pairs (k <= 3, lengths in "
            f"{[to_text(x) for x in REPAIR_HALVES]}, all turns and exits, every y0); "
            "not a proof for all chains",
        )
    )
    leaves = (
        refuted_or_unknown(found, method, "a corner is neither opening", unknown="no corner found")
    )
    ignored = check_implies(slope1, ends_in("exit", corners=EXIT_ENDS))
    # repair: the single pipe exactly, and integer chains over a stated class
    exits = check_implies(lambda eb: z3.And(eb.s == 1, eb.e != 0, eb.e != 1), ends_in("exit"))
    stops = check_implies(
        lambda eb: z3.And(eb.s == 1, z3.Or(eb.e == 0, eb.e == 1)), ends_in(corners=EXIT_ENDS)
    )
    bad, n = chain_sweep(chains(range(1, REPAIR_K + 1), REPAIR_LENGTHS), one, {Outcome.EXIT})
    cls = (
        f"every chain with k <= {REPAIR_K}, lengths in {list(REPAIR_LENGTHS)}, all turns, "
        f"exits and headings ({n} cases; every y0 by the exact partition)"
    )
    integer = (
        Check(
            Verdict.PROVED,
            "engine-exhaustive: exact partition",
            f"checked over the class: {cls}",
            None,
            {
                "cases": n,
                "general_argument_not_machine_checked": "at slope 1 every trajectory line is "
                "x +- y = c with c = +-y0 mod 1, and "
                "every corner of an integer chain is an integer point",
            },
        )
        if bad is None
        else Check(Verdict.REFUTED, "engine-exhaustive", "an integer chain fails", bad)
    )
    repair = Repair(
        "At alpha = pi/4 a single pipe [L] (exit right, heading up) is exited iff eps_B is not "
        "0 or 1, i.e. iff L + y0 is not an integer (else a corner stops it; it never returns); "
        f"and {cls} is exited",
        all_proved(
            [exits, stops, pipe_not_ret, integer],
            "endblock-z3 + engine-exhaustive",
            f"Z3 over every End Block path at s = 1 (both directions); {cls}",
        ),
    )
    return Found(
        main,
        repair,
        (
            Reading("'exits' = not returned, single pipe", pipe_not_ret),
            Reading("'exits' = not returned, any chain", chains_not_ret),
            Reading("'exits' = leaves through some opening (exit or entrance)", leaves),
            Reading(
                "corners ignored: touching an end of the exit window counts, single pipe", ignored
            ),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "sec:terminology/definition-endblock": endblock_setting,
    "sec:terminology/definition-epsB": eps_b,
    "sec:terminology/definition-epsT": eps_t,
    "sec:terminology/remark": two_reflections,
    "rmk:special_case": special_case,
}
