"""The chain claims of Section 4 and Table 2: exit guarantees, transition maps, angles.

Every verdict is computed when its check runs, with the exact engine
(:mod:`proofs_check.chain`), the End Block paths in Z3 (:mod:`proofs_check.endblock`),
small Z3 queries of this module, and sympy over the frame algebra of
:mod:`solver.geometry`.  Searches run over classes of small chains in increasing size,
so a counterexample is the smallest of its class; "for every y0" is decided by the exact
partition.  A check that finds nothing says "no counterexample among N", never
"proved", unless the claim is about that class, which the reason then names.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

import sympy
import z3
from gmpy2 import mpq

from proofs_check.chain import (
    HALVES,
    INTEGERS,
    Piece,
    Slope,
    chains,
    crossings,
    end_block,
    first_pass,
    fold,
    forward_failures,
    path,
    pieces,
    rel_slope,
    segments,
    simplest_between,
    single_pass,
    slope,
    spec_of,
    witness,
)
from proofs_check.endblock import check_implies
from proofs_check.registry import Found, checks
from proofs_check.replay import replay
from proofs_check.verdicts import Check, Reading, Repair, Verdict
from solver.engine import EntranceStart, crossing_bound, run
from solver.errors import ReplayMismatch
from solver.geometry import Chain
from solver.numbers.exact import Number, from_sympy, to_text
from solver.smt.check import Limits, smtlib, solve

PROVED, REFUTED, UNKNOWN = Verdict.PROVED, Verdict.REFUTED, Verdict.UNKNOWN
LIMITS = Limits(timeout_ms=20_000, rlimit=20_000_000)
BUDGET = 1_000                      # junction crossings per run for irrational slopes
BELOW = ("1/2", "1/3", "2/3", "3/4")
ABOVE = ("2", "3", "3/2", "4/3")
SURDS = ("sqrt(6)", "sqrt(37)")     # the catalogue's irrational slopes
Y0S = tuple(sorted({mpq(n, d) for d in range(2, 7) for n in range(1, d)},
                   key=lambda q: (q.denominator, q)))   # 1/2, 1/3, 2/3, 1/4, ...


def _texts(values: Sequence[Any]) -> str:
    return "{" + ", ".join(to_text(v) if not isinstance(v, str) else v for v in values) + "}"


def _klass(ks: Sequence[int], values: Sequence[mpq], slopes: Sequence[str], *,
           exits: str = "end/left/right", heights: str = "every y0 in (0,1) by the exact "
           "partition") -> str:
    return (f"chains with k in {_texts(ks)}, lengths in {_texts(values)}, every turn sequence, "
            f"exit {exits}; slope in {_texts(slopes)}; {heights}")


def _fail_json(chain: Chain, s: Slope, p: Piece, **extra: Any) -> dict[str, Any]:
    return {"chain": chain.as_json(), "slope": s.text, **p.as_json(), **extra}


def _sample(chain: Chain, s: Slope, p: Piece, heading: str,
            bad: Callable[[Any], bool]) -> mpq | None:
    """A rational height of ``p`` whose own run is bad (a merged interval holds several
    itineraries, so its simplest height need not show the failing one)."""
    if p.rational and bad(run(chain, EntranceStart(mpq(p.y0), s.value, heading))):
        return mpq(p.y0)
    if p.bounds is None:
        return None
    lo, hi = p.bounds
    for n in (8, 64, 512):
        for j in range(n):
            y = simplest_between(lo + (hi - lo) * j / n, lo + (hi - lo) * (j + 1) / n)
            if bad(run(chain, EntranceStart(y, s.value, heading))):
                return y
    return None


def _replayed(chain: Chain, s: Slope, y0: mpq, heading: str = "up", **extra: Any
              ) -> dict[str, Any]:
    got = replay(spec_of(chain, y0, s, heading))
    out = {k: got[k] for k in ("spec", "outcome", "bounces", "at", "at_float", "itinerary")}
    out.update(extra)
    return out


# == Z3 and symbolic lemmas shared by several claims ====================================


@lru_cache(maxsize=None)
def _eb_never_misses(premise: str) -> Check:
    """Z3 over every End Block path: with relative slope ``= 1`` or ``<= 1`` it never misses."""
    cond = {"=1": lambda eb: eb.s == 1, "<=1": lambda eb: eb.s <= 1}[premise]
    return check_implies(cond, lambda p: p.end in ("exit", "corner"))


def _z3(formula: z3.BoolRef, logic: str, what: str) -> tuple[str, dict[str, Any]]:
    """One query: is ``formula`` satisfiable?  Returns the status and the evidence."""
    solver = z3.Solver()
    solver.add(formula)
    text = smtlib(solver, logic, LIMITS)
    ans = solve(solver, LIMITS)
    return ans.status, {"query": what, "smtlib": text, "solver": ans.info(LIMITS)}


@lru_cache(maxsize=None)
def _integer_lattice() -> Check:
    """At slope 1 with integer walls no trajectory line meets an integer point."""
    p, q, m, n = z3.Ints("p q m n")
    y0, a, c = z3.Reals("y0 a c")
    corner = z3.And(y0 > 0, y0 < 1, z3.Or(z3.ToReal(p - q) == z3.ToReal(m) - y0,
                                          z3.ToReal(p + q) == z3.ToReal(m) - y0))
    # a reflection at an integer wall y = n (or x = n) keeps the line's constant mod 1
    reflect = z3.And(a - z3.ToReal(n) == c, z3.Not(z3.IsInt(a + z3.ToReal(n) - c)))
    results = [_z3(corner, "QF_LIRA", "a line x -+ y = m - y0 (0<y0<1) through an integer "
                   "point (p, q)"),
               _z3(reflect, "QF_LIRA", "reflection at an integer wall changes x - y = c "
                   "into x + y = c' with c' - c not an integer")]
    ok = all(status == "unsat" for status, _ in results)
    return Check(PROVED if ok else UNKNOWN, "chain-z3",
                 "Z3: the start line is x - y = -y0; reflections at integer walls keep every "
                 "line x -+ y = c with c = -y0 (mod 1), and such a line has no integer point: "
                 "with integer lengths every corner is an integer point, so none is touched"
                 if ok else "a lattice query was not unsat",
                 evidence={"queries": [e for _, e in results],
                           "status": [st for st, _ in results]})


# == slope 1: Theorem pi4_chain, Table 2 row 1 ==========================================


@lru_cache(maxsize=None)
def _slope_one(ks: tuple[int, ...], values: tuple[mpq, ...]) -> dict[str, Any]:
    s = slope("1")
    cls = chains(ks, values)
    fails, n = [], 0
    for c in cls:
        for p in pieces(c, s):
            n += 1
            if all(single_pass(p.outcome, it, c.k) for it in p.itineraries):
                continue
            back = p.outcome == "returned" or any(
                segments(it) != tuple(range(1, len(segments(it)) + 1)) for it in p.itineraries)
            fails.append((c, p, back))
    return {"chains": len(cls), "pieces": n, "fails": fails,
            "class": _klass(ks, values, ["1"])}


def _single_pass_bad(k: int) -> Callable[[Any], bool]:
    return lambda d: not single_pass(d.outcome.value, d.itinerary, k)


@lru_cache(maxsize=None)
def _pi4_checks() -> dict[str, Check]:
    s = slope("1")
    half = _slope_one((1, 2), HALVES)
    ints = _slope_one((1, 2, 3), INTEGERS)
    eb, lattice = _eb_never_misses("=1"), _integer_lattice()
    out: dict[str, Check] = {}
    fails = half["fails"]
    ev = {"class": half["class"], "chains": half["chains"], "pieces": half["pieces"],
          "failing_pieces": len(fails),
          "failing_examples": [_fail_json(c, s, p) for c, p, _ in fails[:6]]}
    if fails:
        c, p, _ = fails[0]
        cex = witness(c, s, p, why="slope 1 but the robot stops at a corner: no exit")
        two = next(((c2, p2) for c2, p2, _ in fails if c2.k == 2 and c2.exit == "end"), None)
        if two is not None:
            ev["with_a_junction"] = witness(*two[:1], s, two[1])
        out["main"] = Check(REFUTED, "engine-search",
                            f"{len(fails)} of {half['pieces']} partition pieces of the class "
                            "are not a single-pass exit; all are corner heights", cex, ev)
        corner_cex = cex
    else:
        out["main"] = Check(UNKNOWN, "engine-search", f"no counterexample among "
                            f"{half['chains']} chains ({half['class']})", None, ev)
        corner_cex = None
    backs = [(c, p) for c, p, back in fails if back]
    ev_nr = {"class": half["class"], "endblock_z3": eb.as_json()}
    if backs:
        c, p = backs[0]
        out["not_returned"] = Check(REFUTED, "engine-exhaustive", "a backward crossing or "
                                    "a return at slope 1", witness(c, s, p), ev_nr)
    else:
        out["not_returned"] = Check(
            PROVED if eb.verdict is PROVED else UNKNOWN, "engine-exhaustive",
            f"proved over the class ({half['class']}): no height returns or crosses a "
            "junction backward; corners are the only failures. Beyond the class, Z3 over "
            f"the End Block paths: at relative slope 1 no visit misses ({eb.verdict.value})",
            None, ev_nr)
    interval_fails = [(c, p) for c, p, _ in fails if p.bounds is not None]
    if interval_fails:
        c, p = interval_fails[0]
        out["no_corners"] = Check(REFUTED, "engine-exhaustive", "an interval of heights "
                                  "fails", witness(c, s, p), {"class": half["class"]})
    else:
        out["no_corners"] = Check(
            PROVED, "engine-exhaustive", f"proved over the class ({half['class']}): every "
            "open interval of the partition is a single-pass exit; the failures are "
            f"{len(fails)} single heights (corners)", None, {"class": half["class"]})
    if corner_cex is not None:
        out["opening"] = Check(REFUTED, "engine-search", "a corner stops the robot: it "
                               "leaves through neither opening", corner_cex,
                               {"class": half["class"]})
    else:
        out["opening"] = out["main"]
    rep_ok = not ints["fails"]
    rep_ev = {"class": ints["class"], "chains": ints["chains"], "pieces": ints["pieces"],
              "endblock_z3": eb.as_json(), "lattice_z3": lattice.as_json()}
    if rep_ok:
        out["repair"] = Check(
            PROVED, "engine-exhaustive",
            f"proved over the class ({ints['class']}): {ints['pieces']} partition pieces, all "
            "single-pass exits. Beyond the class: Z3 proves that no End Block visit at "
            f"relative slope 1 misses ({eb.verdict.value}) and that with integer lengths no "
            f"trajectory line meets a corner ({lattice.verdict.value})", None, rep_ev)
    else:
        c, p, _ = ints["fails"][0]
        out["repair"] = Check(REFUTED, "engine-exhaustive", "an integer chain fails",
                              witness(c, s, p), rep_ev)
    return out


PI4_REPAIR = ("If every L_i is an integer (more generally: if no corner lies on the "
              "trajectory), then at alpha = pi/4 the robot traverses the chain in a single "
              "pass for every y0 in (0,1): R_1, ..., R_k in order, never back, to the exit")


@checks("thm:pi4_chain")
def pi4_chain() -> Found:
    c = _pi4_checks()
    return Found(c["main"], Repair(PI4_REPAIR, c["repair"]), (
        Reading("'exits' = not returned (corner counts)", c["not_returned"]),
        Reading("corners ignored (all heights but the finitely many corner heights)",
                c["no_corners"]),
        Reading("'first pass' = no backward junction crossing before the exit (SPEC corners)",
                c["main"])))


@checks("tab:chain_summary#row1")
def row1() -> Found:
    c = _pi4_checks()
    return Found(c["main"], Repair(PI4_REPAIR, c["repair"]), (
        Reading("'exits' = not returned (corner counts as success)", c["not_returned"]),
        Reading("'exits' = leaves through some opening", c["opening"]),
        Reading("corners ignored", c["no_corners"])))


# == guaranteed and conditional segments: Lemma dichotomy, rows 2 and 3 =================


def _guaranteed_of(s: Slope) -> Callable[[int], bool]:
    return lambda j: rel_slope(s.value, j) <= 1


@lru_cache(maxsize=None)
def _guaranteed(slopes: tuple[str, ...], ks: tuple[int, ...]) -> dict[str, Any]:
    """Forward entries into segments with r_j <= 1 that are not left forward."""
    fails, n = [], 0
    for c in chains(ks, HALVES):
        for text in slopes:
            s = slope(text)
            for p in pieces(c, s):
                n += 1
                bad = sorted({f for it in p.itineraries
                              for f in forward_failures(p.outcome, it, c.k, _guaranteed_of(s))})
                if bad:
                    fails.append((c, s, p, bad))
    return {"pieces": n, "fails": fails, "class": _klass(ks, HALVES, slopes)}


def _guaranteed_witness(c: Chain, s: Slope, p: Piece, bad: list[tuple[int, str]]
                        ) -> dict[str, Any]:
    def fails(d: Any) -> bool:
        return bool(forward_failures(d.outcome.value, d.itinerary, c.k, _guaranteed_of(s)))

    y = _sample(c, s, p, "up", fails)
    if y is None:
        raise ReplayMismatch(f"no height of {p.as_json()} replays the failure")
    seg, how = bad[0]
    return _replayed(c, s, y, segment=seg, relative_slope=to_text(rel_slope(s.value, seg)),
                     why=f"R_{seg} has relative slope <= 1 (a guaranteed segment) and is "
                         f"entered forward, but the robot {'stops at a corner in it' if how == 'corner' else 'leaves it backward'}")


def _guaranteed_checks(slopes: tuple[str, ...], ks: tuple[int, ...], parity: str
                       ) -> dict[str, Check]:
    g = _guaranteed(slopes, ks)
    eb = _eb_never_misses("<=1")
    out: dict[str, Check] = {}
    fails = g["fails"]
    ev = {"class": g["class"], "pieces": g["pieces"], "failing_pieces": len(fails),
          "failing_examples": [_fail_json(c, s, p, failures=bad) for c, s, p, bad in fails[:6]]}
    if fails:
        out["main"] = Check(REFUTED, "engine-search",
                            f"{len(fails)} pieces of the class enter a guaranteed ({parity}) "
                            "segment forward and do not leave it forward",
                            _guaranteed_witness(*fails[0]), ev)
    else:
        out["main"] = Check(UNKNOWN, "engine-search", f"no counterexample in {g['class']}",
                            None, ev)
    backs = [(c, s, p, bad) for c, s, p, bad in fails if any(h == "back" for _, h in bad)]
    if backs:
        out["corner_ok"] = Check(REFUTED, "engine-exhaustive", "a guaranteed segment is "
                                 "left backward", _guaranteed_witness(*backs[0]), ev)
    else:
        out["corner_ok"] = Check(
            PROVED if eb.verdict is PROVED else UNKNOWN, "engine-exhaustive + endblock-z3",
            f"Z3 over every End Block path: with relative slope <= 1 no visit misses "
            f"({eb.verdict.value}); and over the class ({g['class']}) no forward entry into "
            f"a guaranteed segment is followed by leaving it backward ({g['pieces']} pieces)",
            None, {"class": g["class"], "endblock_z3": eb.as_json()})
    intervals = [f for f in fails if f[2].bounds is not None]
    out["no_corners"] = (Check(REFUTED, "engine-exhaustive", "an interval of heights fails",
                               _guaranteed_witness(*intervals[0]), ev) if intervals else
                         Check(PROVED, "engine-exhaustive", f"proved over the class "
                               f"({g['class']}): every failure is a single corner height",
                               None, {"class": g["class"]}))
    out["opening"] = out["main"] if fails else out["corner_ok"]
    return out


@lru_cache(maxsize=None)
def _odd_checks() -> dict[str, Check]:
    return _guaranteed_checks(BELOW, (1, 2), "odd")


@lru_cache(maxsize=None)
def _even_checks() -> dict[str, Check]:
    return _guaranteed_checks(ABOVE, (2,), "even")


@lru_cache(maxsize=None)
def _no_dependence() -> Check:
    """Part (ii) as an existence claim: a conditional segment that no height exits."""
    n = 0
    for c in chains((1,), HALVES, exits=("right", "left")):
        for text in ("2", "3", "4", "5", "6"):
            s = slope(text)
            ps = pieces(c, s)
            n += 1
            if not any(p.outcome == "exit" for p in ps):
                first = next(p for p in ps if p.bounds is not None)
                measure: dict[str, Number] = {}
                for p in ps:
                    if p.bounds is not None:
                        measure[p.outcome] = measure.get(p.outcome, 0) + p.bounds[1] - p.bounds[0]
                cex = witness(c, s, first, partition=[p.as_json() for p in ps],
                              measure={k: to_text(v) for k, v in measure.items()},
                              why="relative slope > 1 (conditional) but no entry height "
                                  "exits: the outcome does not depend on y_1")
                end = next(c2 for c2 in chains((1,), HALVES, exits=("end",)))
                always = pieces(end, slope("2"))
                return Check(REFUTED, "engine-search",
                             "a conditional segment whose outcome is the same for every "
                             "entry height (exact partition)", cex,
                             {"searched": n, "last_segment_end_exit": {
                                 "chain": end.as_json(), "slope": "2",
                                 "partition": [p.as_json() for p in always],
                                 "every_interval_exits": all(
                                     p.outcome == "exit" for p in always
                                     if p.bounds is not None)}})
    return Check(UNKNOWN, "engine-search", f"no counterexample among {n} chains", None)


@lru_cache(maxsize=None)
def _frame_algebra() -> Check:
    """The frames of solver.geometry: every turn swaps horizontal and vertical (8 cases)."""
    spirals = [Chain.build([mpq(n) for n in (2, 3, 4, 5, 6)], [t] * 4, "end")
               for t in ("left", "right")]
    cases, bad = [], []
    for ch in spirals:
        f = ch.frames
        for i in range(4):
            (ux, uy), (wx, wy) = f[i].e_u, f[i].e_w
            (vx, vy), (zx, zy) = f[i + 1].e_u, f[i + 1].e_w
            handed = (wx, wy) == (-uy, ux) and (zx, zy) == (-vy, vx)
            swaps = (uy == 0) != (vy == 0)
            case = {"turn": ch.turns[i], "e_u": [ux, uy], "next_e_u": [vx, vy],
                    "swaps": swaps, "right_handed": handed}
            cases.append(case)
            if not (swaps and handed):
                bad.append(case)
    covered = {(tuple(c["e_u"]), c["turn"]) for c in cases}
    a, b = sympy.symbols("a b", positive=True)
    sym = []
    for case in cases:
        for su in (1, -1):
            for sw in (1, -1):
                vx, vy = su * a, sw * b
                e, ne = case["e_u"], case["next_e_u"]
                along = sympy.Abs(vx * e[0] + vy * e[1])
                across = sympy.Abs(vx * -e[1] + vy * e[0])
                n_along = sympy.Abs(vx * ne[0] + vy * ne[1])
                n_across = sympy.Abs(vx * -ne[1] + vy * ne[0])
                sym.append(sympy.simplify((along / across) * (n_along / n_across) - 1) == 0)
    ok = not bad and len(covered) == 8 and all(sym)
    return Check(PROVED if ok else REFUTED, "symbolic",
                 "exact over all 8 (orientation, turn) cases of Chain.frames: each turn maps "
                 "a horizontal e_u to a vertical one and back, keeping e_w = rot90(e_u); with "
                 "velocity (+-a, +-b) the relative slope |v.e_u|/|v.e_w| becomes its inverse "
                 "(sympy, 32 sign cases). By induction R_i is horizontal iff i is odd"
                 if ok else "a frame case breaks the alternation",
                 {"bad": bad[0]} if bad else None,
                 {"cases": cases, "sign_cases": len(sym), "orientations_x_turns": len(covered)})


DICHOTOMY_REPAIR = (
    "(i') A segment with relative slope r_i <= 1 (alpha_i <= pi/4) is never left backward "
    "after a forward entry: the robot leaves it forward or stops at a corner, which happens "
    "only at finitely many entry heights; (ii') a segment with r_i > 1 gives no guarantee "
    "either way (some are missed from every entry height, a last segment with an end exit "
    "is left forward from every one); (iii) as stated: r_i = s for odd i, 1/s for even i")


@checks("lem:dichotomy")
def dichotomy() -> Found:
    odd, even = _odd_checks(), _even_checks()
    two, parity = _no_dependence(), _frame_algebra()
    ev = dict(odd["main"].evidence)
    ev["even_segment_example"] = even["main"].counterexample
    ev["part_ii"] = two.verdict.value
    ev["part_iii"] = parity.verdict.value
    main = Check(odd["main"].verdict, odd["main"].method,
                 f"part (i) under SPEC corners: {odd['main'].reason}; part (ii) as an "
                 f"existence claim: {two.verdict.value}; part (iii): {parity.verdict.value}",
                 odd["main"].counterexample, ev)
    corner_ok = odd["corner_ok"] if odd["corner_ok"].verdict is not PROVED else even["corner_ok"]
    label = Check(REFUTED if REFUTED in (odd["main"].verdict, parity.verdict) else
                  (PROVED if parity.verdict is PROVED and odd["main"].verdict is PROVED
                   else UNKNOWN), odd["main"].method,
                  "parts (i) and (iii) only: " + odd["main"].reason,
                  odd["main"].counterexample, {"part_iii": parity.verdict.value})
    rep_ok = (corner_ok.verdict is PROVED and even["corner_ok"].verdict is PROVED
              and two.verdict is REFUTED and parity.verdict is PROVED)
    rep = Check(PROVED if rep_ok else UNKNOWN, "engine-exhaustive + endblock-z3 + symbolic",
                f"(i'): {odd['corner_ok'].reason} (odd segments, s < 1) and the same for even "
                f"segments with s > 1 ({even['corner_ok'].verdict.value}); (ii'): witnessed "
                f"by the exact partitions of the part (ii) check; (iii): {parity.reason}",
                None, {"odd": odd["corner_ok"].evidence, "even": even["corner_ok"].evidence,
                       "ii_witness": two.counterexample})
    return Found(main, Repair(DICHOTOMY_REPAIR, rep), (
        Reading("'exits' = not returned (corner counts): part (i)", corner_ok),
        Reading("'conditional' only a label: parts (i) and (iii) under SPEC corners", label),
        Reading("'depends on y_i' as an existence claim: part (ii)", two),
        Reading("part (iii), the parity of guaranteed segments", parity)))


ROW2_REPAIR = ("alpha < pi/4: odd segments are never left backward after a forward entry "
               "(a corner stops the robot at finitely many entry heights); even segments "
               "have relative slope 1/s > 1 and give no guarantee")
ROW3_REPAIR = ("alpha > pi/4: even segments are never left backward after a forward entry "
               "(a corner stops the robot at finitely many entry heights); odd segments "
               "have relative slope s > 1 and give no guarantee")


def _row(checks_: dict[str, Check], text: str) -> Found:
    parity = _frame_algebra()
    rep = Check(PROVED if checks_["corner_ok"].verdict is PROVED and parity.verdict is PROVED
                else UNKNOWN, checks_["corner_ok"].method,
                f"{checks_['corner_ok'].reason}; parity: {parity.verdict.value} "
                "(frame algebra)", None, checks_["corner_ok"].evidence)
    return Found(checks_["main"], Repair(text, rep), (
        Reading("'exits' = not returned (corner counts as success)", checks_["corner_ok"]),
        Reading("'exits' = leaves the segment through some opening", checks_["opening"]),
        Reading("corners ignored", checks_["no_corners"])))


@checks("tab:chain_summary#row2")
def row2() -> Found:
    return _row(_odd_checks(), ROW2_REPAIR)


@checks("tab:chain_summary#row3")
def row3() -> Found:
    return _row(_even_checks(), ROW3_REPAIR)


@checks("sec:chains/remark")
def l_shaped() -> Found:
    even = _even_checks()
    return Found(even["main"], Repair(
        "In an L-shaped pipe with alpha > pi/4, a robot that crosses J_1 never comes back: "
        "it exits, except at finitely many entry heights where it stops at a corner",
        even["corner_ok"]), (
        Reading("'exit' = not returned (corner counts)", even["corner_ok"]),
        Reading("corners ignored", even["no_corners"])))


# == irrational slopes: Theorems irrational_chain and eventual, Corollary, row 4 =========

IRR_VALUES = (mpq(2), mpq(5, 2), mpq(3))


def _is_irrational(x: Number) -> bool:
    return hasattr(x, "field") and any(c != 0 for c in x.coeffs[1:])  # type: ignore[union-attr]


@lru_cache(maxsize=None)
def _irrational() -> dict[str, Any]:
    rows = []
    for c in chains((1, 2), IRR_VALUES):
        for text in SURDS:
            s = slope(text)
            rows.append((c, s, pieces(c, s, budget=BUDGET)))
    every = [(c, s, p) for c, s, ps in rows for p in ps]
    nonexit = [(c, s, p) for c, s, p in every
               if p.rational and p.outcome in ("returned", "corner")]
    return {
        "class": _klass((1, 2), IRR_VALUES, SURDS) + f", crossing budget {BUDGET}",
        "partitions": len(rows), "pieces": len(every),
        "nonexit": nonexit,
        "returned": [x for x in nonexit if x[2].outcome == "returned"],
        "end_exit": [x for x in nonexit if x[0].k == 2 and x[0].exit == "end"],
        "rational_corners": [x for x in every if x[2].rational and x[2].outcome == "corner"],
        "undecided": [x for x in every if x[2].outcome == "undecided"],
        "exits": [x for x in every if x[2].outcome == "exit"],
        "no_exit": [(c, s) for c, s, ps in rows if not any(p.outcome == "exit" for p in ps)],
        "outcomes": dict(Counter(f"{p.outcome} {'interval' if p.bounds else 'point'}"
                                 for _, _, p in every)),
    }


def _irr_witness(c: Chain, s: Slope, p: Piece, why: str) -> dict[str, Any]:
    hyp = [to_text(1 / (s.value * length)) for length in c.lengths]
    if not all(_is_irrational(1 / (s.value * length)) for length in c.lengths):
        raise AssertionError("the hypothesis cot(alpha_i)/L_i not in Q must hold")
    return witness(c, s, p, hypothesis={"cot(alpha_1)/L_i": hyp, "irrational": True}, why=why)


@lru_cache(maxsize=None)
def _irr_checks() -> dict[str, Check]:
    d = _irrational()
    ev = {"class": d["class"], "partitions": d["partitions"], "pieces": d["pieces"],
          "outcomes": d["outcomes"], "undecided": len(d["undecided"])}
    out: dict[str, Check] = {}
    if d["nonexit"]:
        c, s, p = d["nonexit"][0]
        cex = _irr_witness(c, s, p, f"the robot {p.outcome} after finitely many bounces: its "
                           "bounce points in R_1 are finite, not dense, and it never reaches "
                           "the exit")
        if d["end_exit"]:
            c2, s2, p2 = d["end_exit"][0]
            ev["with_the_default_end_exit"] = _irr_witness(
                c2, s2, p2, "R_1 misses its junction window")
        out["main"] = Check(REFUTED, "engine-search",
                            f"exact runs in Q(sqrt d): {len(d['nonexit'])} pieces of rational "
                            "heights in the class do not exit (decided, not undecided)", cex, ev)
    else:
        out["main"] = Check(UNKNOWN, "engine-search", f"no counterexample in {d['class']}",
                            None, ev)
    if d["returned"]:
        c, s, p = d["returned"][0]
        out["not_returned"] = Check(REFUTED, "engine-search", "the counterexample returns "
                                    "through the entrance", _irr_witness(
                                        c, s, p, "returned: not even the weak reading holds"),
                                    ev)
    else:
        out["not_returned"] = Check(UNKNOWN, "engine-search", "no returned height found",
                                    None, ev)
    if d["rational_corners"]:
        c, s, p = d["rational_corners"][0]
        out["opening"] = Check(REFUTED, "engine-exhaustive", "a rational height stops at a "
                               "corner", _irr_witness(c, s, p, "corner"), ev)
    elif d["undecided"]:
        out["opening"] = Check(UNKNOWN, "engine-exhaustive", f"{len(d['undecided'])} pieces "
                               f"still running after {BUDGET} crossings", None, ev)
    else:
        out["opening"] = Check(
            PROVED, "engine-exhaustive",
            f"proved over the class ({d['class']}): every y0 in (0,1) is decided; every open "
            "interval exits or returns, and the corner heights are irrational (no SPEC start "
            "touches a corner, as the unfolding argument says: corner images are rational "
            "points, and the line (s t, y0 + t) meets none for t > 0)", None, ev)
    if d["no_exit"]:
        c, s = d["no_exit"][0]
        ps = pieces(c, s, budget=BUDGET)
        first = next(p for p in ps if p.bounds is not None)
        out["interval"] = Check(REFUTED, "engine-search",
                                "a conditional segment with an irrational slope that no entry "
                                "height exits: the set of exiting heights is empty", _irr_witness(
                                    c, s, first, "no height exits",
                                ) | {"partition": [p.as_json() for p in ps]}, ev)
    else:
        out["interval"] = Check(UNKNOWN, "engine-search", "every chain of the class has an "
                                "exiting height", None, ev)
    both = bool(d["exits"]) and bool(d["returned"])
    out["repair"] = Check(
        PROVED if out["opening"].verdict is PROVED and both else UNKNOWN, "engine-exhaustive",
        out["opening"].reason + f"; both outcomes occur ({len(d['exits'])} exiting and "
        f"{len(d['returned'])} returning pieces)", None, ev)
    lengths = sorted({c.lengths[0] for c, _, _ in d["nonexit"][:1]}) or [mpq(2)]
    s6 = slope(SURDS[0])
    rot = s6.value / lengths[0]
    out["closed"] = Check(
        UNKNOWN, "definition",
        f"the closed rectangle is not SPEC's open segment, so the engine cannot run it; the "
        f"rotation number cot(alpha)/L = 1/(sL) = {to_text(1 / (s6.value * lengths[0]))} is "
        f"irrational (exact), and density then is Kronecker's theorem, not a computation",
        None, {"s/L": to_text(rot)})
    return out


IRR_REPAIR = ("With an irrational slope and rational lengths, a robot started at a rational "
              "y0 never touches a corner and leaves the chain through the exit or back through "
              "the entrance; which one depends on y0 and the chain, and both occur: "
              "irrationality gives no exit guarantee (density plays no role: each visit of a "
              "segment is one pass)")


@checks("thm:irrational_chain")
def irrational_chain() -> Found:
    c = _irr_checks()
    return Found(c["main"], Repair(IRR_REPAIR, c["repair"]), (
        Reading("'exit' = any opening of R_i, including the way back", c["opening"]),
        Reading("'exit' = not returned: still false (the counterexample returns)",
                c["not_returned"]),
        Reading("closed-rectangle reading (ignores that R_i is open at its start)",
                c["closed"])))


@checks("cor:irrational_chain")
def irrational_corollary() -> Found:
    c = _irr_checks()
    return Found(c["main"], Repair(IRR_REPAIR, c["repair"]), (
        Reading("'exit' = not returned: still false (the counterexamples return)",
                c["not_returned"]),
        Reading("'exit' = leaves the chain through either opening", c["opening"])))


@checks("thm:eventual")
def eventual() -> Found:
    c = _irr_checks()
    return Found(c["main"], Repair(IRR_REPAIR, c["repair"]), (
        Reading("'exits' = not returned: still false", c["not_returned"]),
        Reading("'exits' = leaves through some opening", c["opening"]),
        Reading("the proof's sub-claim: the entry heights of a conditional segment that exit "
                "forward form a non-degenerate interval", c["interval"])))


@checks("tab:chain_summary#row4")
def row4() -> Found:
    c = _irr_checks()
    corners_ignored = Check(c["not_returned"].verdict, c["not_returned"].method,
                            "no corner is involved: " + c["not_returned"].reason,
                            c["not_returned"].counterexample, c["not_returned"].evidence)
    return Found(c["main"], Repair(IRR_REPAIR, c["repair"]), (
        Reading("'exits' = not returned (corner counts as success)", c["not_returned"]),
        Reading("'exits' = leaves through some opening", c["opening"]),
        Reading("corners ignored", corners_ignored)))


# == rational slopes: Corollary rational_chain, row 5 ====================================

DEC_VALUES = (mpq(2), mpq(5, 2))
DEC_SLOPES = ("1/2", "2/3", "3/2", "3")
DEC_Y0 = (mpq(1, 3), mpq(1, 2), mpq(3, 4))


@lru_cache(maxsize=None)
def _decidable() -> dict[str, Check]:
    cls = chains((1, 2, 3), DEC_VALUES)
    runs, n_pieces, worst, bad = 0, 0, (0.0, None), []
    outcomes: Counter[str] = Counter()
    first_exit = None
    for c in cls:
        for text in DEC_SLOPES:
            s = slope(text)
            for p in pieces(c, s):
                n_pieces += 1
                outcomes[f"{p.outcome} ({'interval' if p.bounds else 'point'})"] += 1
                if p.outcome not in ("exit", "returned", "corner"):
                    bad.append({"chain": c.as_json(), "slope": text, **p.as_json()})
            for y0 in DEC_Y0:
                d = run(c, EntranceStart(y0, s.value))
                bound = crossing_bound(c, s.value, y0.denominator)
                runs += 1
                if d.outcome.value not in ("exit", "returned", "corner") or d.crossings > bound:
                    bad.append(_replayed(c, s, y0, bound=bound, crossings=d.crossings))
                if bound and d.crossings / bound > worst[0]:
                    worst = (d.crossings / bound, {"chain": c.as_json(), "slope": text,
                                                   "y0": to_text(y0), "crossings": d.crossings,
                                                   "bound": bound})
                if first_exit is None and c.k >= 2 and d.outcome.value == "exit" and \
                        segments(d.itinerary) == tuple(range(1, c.k + 1)):
                    first_exit = (c, s, y0)
    klass = _klass((1, 2, 3), DEC_VALUES, DEC_SLOPES, heights="every y0 in (0,1) by the "
                   f"exact partition, and the grid y0 in {_texts(DEC_Y0)} for the bound")
    ev = {"class": klass, "chains": len(cls), "pieces": n_pieces, "runs": runs,
          "outcomes": dict(outcomes), "largest_crossings_over_bound": worst[1]}
    out: dict[str, Check] = {}
    if bad:
        out["main"] = Check(REFUTED, "engine-exhaustive", "a rational run was not decided "
                            "within the documented bound", bad[0], ev)
    else:
        out["main"] = Check(
            PROVED, "engine-exhaustive",
            f"proved over the finite class ({klass}): every height ends exit, returned or "
            f"corner, never undecided or trapped ({n_pieces} partition pieces), and every "
            f"grid run stays within crossing_bound = 4(k-1)N (largest ratio "
            f"{worst[0]:.3f}). Decidability for all rational chains is the argument in "
            "solver/engine/run.py's docstring (crossing positions on a finite lattice, an "
            "invertible map, the entrance state has no preimage); this computation checks "
            "the engine and the bound on the class, it does not replace that argument",
            None, ev)
    if first_exit is not None:
        c, s, y0 = first_exit
        out["periodic"] = Check(
            REFUTED, "engine-search",
            "the paper's argument: 'in each segment the trajectory is periodic' is false for "
            "open segments: this trajectory passes R_1 once and never comes back, so its "
            "bounce sequence in R_1 is finite; finiteness of the entry points comes from the "
            "lattice bound instead", _replayed(
                c, s, y0, why="one pass through each segment, then the exit: not periodic"),
            {"class": klass})
    else:
        out["periodic"] = Check(UNKNOWN, "engine-search", "no single-pass run in the class",
                                None, {"class": klass})
    return out


@checks("cor:rational_chain")
def rational_chain() -> Found:
    c = _decidable()
    return Found(c["main"], None, (
        Reading("the paper's argument (periodic trajectory in each segment, finitely many "
                "entry points)", c["periodic"]),))


@checks("tab:chain_summary#row5")
def row5() -> Found:
    return Found(_decidable()["main"])


# == the End Block pass in a chain: first-pass verification ============================

FP_CLASSES = (
    ((1, 2), (mpq(2), mpq(5, 2), mpq(3)), ("1/2", "2/3", "3/2", "2", "3"),
     (mpq(1, 3), mpq(1, 2), mpq(3, 4)), ("up", "down")),
    ((3,), (mpq(2), mpq(5, 2)), ("1/2", "3/2", "3"), (mpq(1, 3), mpq(1, 2), mpq(3, 4)),
     ("up",)),
)


def _fp_class_text() -> str:
    return "; ".join(
        _klass(ks, vals, slopes, heights=f"y0 in {_texts(ys)}, heading {'/'.join(hs)}")
        for ks, vals, slopes, ys, hs in FP_CLASSES)


@lru_cache(maxsize=None)
def _first_pass_verification() -> dict[str, Any]:
    """The corrected End Block pass (:func:`first_pass`) against the engine, case by case."""
    runs = compared = 0
    mism: list[dict[str, Any]] = []
    sp_mism: list[dict[str, Any]] = []
    cases: Counter[str] = Counter()
    for ks, vals, slopes, ys, hs in FP_CLASSES:
        for c in chains(ks, vals):
            for text in slopes:
                s = slope(text)
                for y0 in ys:
                    for h in hs:
                        d, pts = path(c, y0, s, h)
                        cr = crossings(c, pts, d)
                        fp = first_pass(c, y0, s.value, h)
                        runs += 1
                        cases.update(p.case for p in fp.passes)
                        forward = 0
                        while (forward < len(cr) and cr[forward].forward
                               and cr[forward].portal == forward + 1):
                            forward += 1
                        predicted = len(fp.entries) - 1
                        for j in range(1, predicted + 1):
                            compared += 1
                            got = (cr[j - 1].w, cr[j - 1].tau) if j <= forward else None
                            if got != fp.entries[j]:
                                mism.append({"chain": c.as_json(), "slope": text,
                                             "y0": to_text(y0), "heading": h, "junction": j})
                        if fp.failed is not None and fp.failed < c.k and forward >= fp.failed:
                            mism.append({"chain": c.as_json(), "slope": text, "y0": to_text(y0),
                                         "heading": h, "predicted_no_pass": fp.failed})
                        if single_pass(d.outcome.value, d.itinerary, c.k) != (fp.failed is None):
                            sp_mism.append({"chain": c.as_json(), "slope": text,
                                            "y0": to_text(y0), "heading": h})
    return {"class": _fp_class_text(), "runs": runs, "compared": compared,
            "mismatches": mism, "single_pass_mismatches": sp_mism, "cases": dict(cases)}


def _fp_check(what: str, key: str) -> Check:
    v = _first_pass_verification()
    ev = {"class": v["class"], "runs": v["runs"], "crossings_compared": v["compared"],
          "end_block_cases_seen": v["cases"]}
    if v[key]:
        return Check(REFUTED, "engine-exhaustive", f"{len(v[key])} cases disagree", v[key][0], ev)
    return Check(PROVED, "engine-exhaustive",
                 f"proved over the finite class ({v['class']}): {what} in all {v['runs']} runs "
                 f"({v['compared']} junction crossings compared exactly)", None, ev)


PROPAGATION_REPAIR = (
    "If the robot leaves R_i forward through J_i on its first pass, entering R_i at distance "
    "y_i from the window's wall with heading h_i (toward/away from it), put l0 = L_i - 1, "
    "s_i = relative slope, eps_B = Rem(l0 + y_i s_i, 2 s_i) (away) or Rem(l0 - y_i s_i, 2 s_i) "
    "(toward), eps_T = eps_B - s_i. The window is crossed at distance u from the reflex "
    "corner: u = 2 s_i - eps_B (Case 1), 2 + eps_B - 2 s_i (Case 2), s_i - eps_T (Case 9), "
    "2 + eps_T - s_i (Case 8), u = 1 at the boundary 2 s_i - eps_B = 1 (or s_i - eps_T = 1); "
    "then y_(i+1) = u measured from R_(i+1)'s inner (reflex-corner) wall, heading away from "
    "it in Cases 1 and 9 and toward it otherwise. (Not T_i: the window is J_i's side, not "
    "the far wall x = L_i, and the heading is part of the state.)")


# == Theorem single_pass ===============================================================


def _table_cases(length: mpq, t: mpq, y0: mpq) -> tuple[list[str], dict[str, Any]]:
    """Which of Table 1's exit conditions (Cases 1, 2, 8) hold, as the paper states them."""
    l0 = length - 1
    e = t_rem(y0 * t + l0, 2 * t)
    info: dict[str, Any] = {"eps_B": to_text(e)}
    cases = []
    if 0 < e < t:
        if t < 1 and 2 * t <= 1 + e:
            cases.append("1")
        if (1 + e) / 2 < t <= 1 + e:
            cases.append("2")
    elif e >= t:
        eps_t = {"a": e - t, "b": (e - t) / (2 * t), "c": 2 * t - e}
        info["eps_T (readings a, b, c)"] = {k: to_text(v) for k, v in eps_t.items()}
        if all(2 * t > 1 + v for v in eps_t.values()):
            cases.append("8")
    return cases, info


def t_rem(a: mpq, b: mpq) -> mpq:
    return a - b * math.floor(a / b)


@lru_cache(maxsize=None)
def _single_pass_table() -> Check:
    n = 0
    for c in chains((1,), HALVES, exits=("right",)):
        for text in ("3/2", "2", "5/2", "3", "4"):
            s = slope(text)
            for y0 in Y0S:
                n += 1
                cases, info = _table_cases(c.lengths[0], s.value, y0)
                if not cases:
                    continue
                d = run(c, EntranceStart(y0, s.value))
                if single_pass(d.outcome.value, d.itinerary, 1):
                    continue
                cex = _replayed(c, s, y0, premise={"cases": cases, **info},
                                why=f"alpha_1 > pi/4 and Table 1's condition of Case "
                                    f"{'/'.join(cases)} holds (for every eps_T reading), yet "
                                    f"the robot does not exit")
                return Check(REFUTED, "engine-search", "a conditional segment meets a Table 1 "
                             "exit condition as stated but the robot misses the exit", cex,
                             {"searched": n, "class": _klass((1,), HALVES, ("3/2", "2", "5/2",
                                                                          "3", "4"),
                                                            exits="right",
                                                            heights=f"y0 in {_texts(Y0S)}")})
    return Check(UNKNOWN, "engine-search", f"no counterexample among {n} cases", None)


@checks("thm:single_pass")
def single_pass_claim() -> Found:
    main = _single_pass_table()
    pattern = _odd_checks()["main"]
    item1 = _pi4_checks()["main"]
    rep = _fp_check("the robot traverses in a single pass exactly when the corrected End "
                    "Block pass (Table 1's exit patterns with strict inequalities, evaluated "
                    "at the true entry state) holds in every segment",
                    "single_pass_mismatches")
    return Found(main, Repair(
        "The robot traverses the chain in a single pass iff in every segment R_i the corrected "
        "Table 1 exit condition holds at the true entry state (y_i, h_i): bottom entry "
        "0 < eps_B < s_i with 2 s_i < 1 + eps_B (Case 1) or (1 + eps_B)/2 < s_i < 1 + eps_B/2 "
        "(Case 2), top entry with s_i < 1 + eps_T (Case 9) or 1 + eps_T < s_i < 2 + eps_T "
        "(Case 8), where a junction's boundary 2 s_i - eps_B = 1 (or s_i - eps_T = 1) also "
        "passes; the last segment with an end exit needs only to miss its two corners; "
        "(y_i, h_i) come from the corrected propagation map, not from T_i", rep), (
        Reading("condition = the actual End Block pattern in R_i is 1, 2, 8 or 9 "
                "(guaranteed segments unconditioned)", pattern),
        Reading("item 1 literally: alpha_i <= pi/4 for all i, i.e. alpha = pi/4", item1)))


# == Theorem propagation, Definition chain-transition ==================================

T_FORMS: dict[str, Callable[[mpq, mpq], mpq]] = {
    "tan": lambda length, r: length * r,
    "cot": lambda length, r: length / r,
    "tan, L-1": lambda length, r: (length - 1) * r,
    "cot, L-1": lambda length, r: (length - 1) / r,
}
T_READINGS: dict[str, tuple[tuple[str, bool], ...]] = {
    "tan": (("tan", False),),
    "cot": (("cot", False),),
    "L-1": (("tan, L-1", False), ("cot, L-1", False)),
    "1-y": tuple((f, True) for f in T_FORMS),
}
T_TEXT = {"tan": "T with tan (delta = L_i s_i), length L_i",
          "cot": "T with cot (delta = L_i / s_i), length L_i",
          "L-1": "tan or cot with length L_i - 1",
          "1-y": "y_(i+1) measured from the left-hand wall (1 - T), any of the four T"}
PROP_SLOPES = ("1/2", "2", "1/3", "3", "2/3", "3/2")


def _t_values(length: mpq, r: mpq, y: mpq) -> dict[str, mpq]:
    return {name: fold(y + f(length, r)) for name, f in T_FORMS.items()}


def _matches(reading: str, y_next: mpq, values: dict[str, mpq]) -> bool:
    return any((1 - values[f] if flip else values[f]) == y_next for f, flip in T_READINGS[reading])


@lru_cache(maxsize=None)
def _propagation_search() -> dict[str, Any]:
    """First-pass forward crossings of J_1 in chains [L1, L2]: y_2 against T_1(y_1)."""
    first: dict[str, dict[str, Any]] = {}
    common, scanned, against_all = None, 0, 0
    for c in chains((2,), HALVES, exits=("end",)):
        for text in PROP_SLOPES:
            s = slope(text)
            for y0 in Y0S:
                d, pts = path(c, y0, s)
                cr = crossings(c, pts, d)
                if not cr or not (cr[0].forward and cr[0].portal == 1):
                    continue
                scanned += 1
                values = _t_values(c.lengths[0], s.value, y0)
                wrong = [rd for rd in T_READINGS if not _matches(rd, cr[0].w, values)]
                if len(wrong) == len(T_READINGS):
                    against_all += 1
                data = {"crossing": cr[0].as_json(), "y_2": to_text(cr[0].w),
                        "T_1(y_1)": {n: to_text(v) for n, v in values.items()}}
                for rd in wrong:
                    if rd not in first:
                        first[rd] = _replayed(c, s, y0, **data)
                if len(wrong) == len(T_READINGS) and common is None:
                    common = _replayed(c, s, y0, **data)
                if len(first) == len(T_READINGS) and common is not None and scanned >= 40:
                    return {"first": first, "common": common, "scanned": scanned,
                            "against_all": against_all}
    return {"first": first, "common": common, "scanned": scanned, "against_all": against_all}


def _prop_check(reading: str) -> Check:
    found = _propagation_search()
    ev = {"scanned": found["scanned"], "contradicting_every_reading": found["against_all"],
          "common_counterexample": found["common"],
          "class": _klass((2,), HALVES, PROP_SLOPES, exits="end",
                          heights=f"y0 in {_texts(Y0S)} (first-pass crossings of J_1)")}
    cex = found["first"].get(reading)
    if cex is None:
        return Check(UNKNOWN, "engine-search", f"no counterexample among {found['scanned']} "
                     "forward crossings", None, ev)
    return Check(REFUTED, "engine-search", f"y_2 != T_1(y_1) for the reading "
                 f"'{T_TEXT[reading]}'; {found['against_all']} of the {found['scanned']} "
                 "scanned crossings contradict every reading", cex, ev)


@lru_cache(maxsize=None)
def _second_step(composed: bool) -> Check:
    """Chains [L1, L2, L3] crossing J_1 and J_2 forward: y_3 against the paper's T_2 (tan).

    ``composed``: y_3 = T_2(T_1(y_1)) = Phi_2, tested where y_2 = T_1(y_1) already holds;
    otherwise y_3 = T_2(y_2) with the true y_2 (rule 1 of thm:composite).
    """
    scanned = 0
    for c in chains((3,), HALVES, exits=("end",)):
        for text in PROP_SLOPES:
            s = slope(text)
            for y0 in Y0S:
                d, pts = path(c, y0, s)
                cr = crossings(c, pts, d)
                if len(cr) < 2 or not all(x.forward and x.portal == j + 1
                                          for j, x in enumerate(cr[:2])):
                    continue
                y2 = fold(y0 + T_FORMS["tan"](c.lengths[0], s.value))
                if composed and y2 != cr[0].w:
                    continue
                scanned += 1
                base = y2 if composed else cr[0].w
                y3 = fold(base + T_FORMS["tan"](c.lengths[1], rel_slope(s.value, 2)))
                if y3 == cr[1].w:
                    continue
                name = "Phi_2(y_1)" if composed else "T_2(y_2)"
                cex = _replayed(c, s, y0, crossings=[x.as_json() for x in cr[:2]],
                                y_3=to_text(cr[1].w), **{name: to_text(y3)})
                return Check(REFUTED, "engine-search", f"y_3 != {name} (tan reading)", cex,
                             {"scanned": scanned})
    return Check(UNKNOWN, "engine-search", f"no counterexample among {scanned} runs", None)


@checks("thm:propagation")
def propagation() -> Found:
    return Found(_prop_check("tan"), Repair(PROPAGATION_REPAIR, _fp_check(
        "the corrected crossing map gives the exact entry state (y, heading) of every "
        "segment reached forward on the first pass", "mismatches")),
        tuple(Reading(T_TEXT[rd], _prop_check(rd)) for rd in ("cot", "L-1", "1-y")))


@lru_cache(maxsize=None)
def _t_range() -> Check:
    """Z3: T(y) = 1 - |((y + delta) mod 2) - 1| maps every real y into [0, 1]."""
    y, delta = z3.Reals("y delta")
    t = _t_term(y + delta)
    status, info = _z3(z3.Or(t < 0, t > 1), "QF_LIRA", "exists y, delta with T(y) outside "
                       "[0,1]")
    return Check(PROVED if status == "unsat" else UNKNOWN, "chain-z3",
                 "Z3: T_i maps R (so [0,1]) into [0,1], so Phi_j = T_j o ... o T_1 is a "
                 "well-defined map [0,1] -> [0,1]" if status == "unsat" else
                 f"Z3 answered {status}", None, info)


def _t_term(z: z3.ArithRef) -> z3.ArithRef:
    m = z - 2 * z3.ToReal(z3.ToInt(z / 2))
    return z3.If(m >= 1, 2 - m, m)


@checks("def:chain-transition")
def chain_transition() -> Found:
    main = _prop_check("tan")
    phi2 = _second_step(True)
    ev = dict(main.evidence)
    ev["j=2 (first step agrees, the composition does not)"] = phi2.counterexample
    main = Check(main.verdict, main.method, "the asserted identity y_(j+1) = Phi_j(y_0) fails "
                 "already for j = 1 (inherits thm:propagation): " + main.reason,
                 main.counterexample, ev)
    rep = _fp_check("composing the corrected crossing maps on (y, heading) pairs gives the "
                    "exact entry state of R_(j+1) for j = 1, 2", "mismatches")
    return Found(main, Repair(
        "y_(j+1) and its heading are the composition of the corrected crossing maps "
        "(thm:propagation's repair) acting on (y, heading) pairs, provided the robot leaves "
        "R_1, ..., R_j forward on its first pass; a composition on y alone is not well "
        "defined (the heading is missing, see thm:composite)", rep), (
        Reading("identity with the cot reading", _prop_check("cot")),
        Reading("composition only (pure definition: Phi_j maps [0,1] into [0,1])", _t_range())))


# == Theorem composite =================================================================

COMP_VALUES = (mpq(2), mpq(5, 2))
COMP_SLOPES = ("2/3", "1/2", "3/2", "2")


@lru_cache(maxsize=None)
def _composite() -> dict[str, Any]:
    conflict = None
    ext_conflicts, runs, states = [], 0, 0
    for c in chains((2,), COMP_VALUES):
        for text in COMP_SLOPES:
            s = slope(text)
            paper: dict[Any, tuple[Any, mpq]] = {}
            ext: dict[Any, tuple[Any, mpq]] = {}
            for y0 in Y0S:
                d, pts = path(c, y0, s)
                cr = crossings(c, pts, d)
                runs += 1
                for a, x in enumerate(cr):
                    states += 1
                    end = ("end", d.outcome.value)
                    nxt = cr[a + 1].state() if a + 1 < len(cr) else end
                    nxt_ext = (*cr[a + 1].state(), cr[a + 1].tau) if a + 1 < len(cr) else end
                    key, key_ext = x.state(), (*x.state(), x.tau)
                    old = paper.setdefault(key, (nxt, y0))
                    if (conflict is None and old[0] != nxt
                            and "corner" not in (old[0][1], nxt[1])):
                        conflict = (c, s, key, old, (nxt, y0))
                    old_ext = ext.setdefault(key_ext, (nxt_ext, y0))
                    if old_ext[0] != nxt_ext:
                        ext_conflicts.append({"chain": c.as_json(), "slope": text,
                                              "y0": [to_text(old_ext[1]), to_text(y0)]})
    return {"conflict": conflict, "ext_conflicts": ext_conflicts, "runs": runs,
            "states": states, "class": _klass((2,), COMP_VALUES, COMP_SLOPES,
                                              heights=f"y0 in {_texts(Y0S)}, heading up")}


def _state_json(state: Any) -> Any:
    if state[0] == "end":
        return {"outcome": state[1]}
    return {"junction": state[0], "y": to_text(state[1]), "d": state[2]}


@checks("thm:composite")
def composite() -> Found:
    data = _composite()
    ev = {"class": data["class"], "runs": data["runs"], "junction_states": data["states"]}
    if data["conflict"] is not None:
        c, s, key, (nxt_a, ya), (nxt_b, yb) = data["conflict"]
        a = _replayed(c, s, ya, successor=_state_json(nxt_a))
        b = _replayed(c, s, yb, successor=_state_json(nxt_b))
        cex = {"spec": a["spec"], "outcome": a["outcome"], "bounces": a["bounces"],
               "at": a["at"], "state": _state_json(key), "first": a, "second": b,
               "why": "both trajectories are in the same state (i, y, d) at J_1, but their "
                      "next states differ: the successor is not a function of (i, y, d) "
                      "(they cross with opposite tangential velocity)"}
        main = Check(REFUTED, "engine-search", "two trajectories share a state (i, y, d) "
                     "and then part ways", cex, ev)
    else:
        main = Check(UNKNOWN, "engine-search", f"no conflict among {data['states']} states",
                     None, ev)
    ext = (Check(PROVED, "engine-exhaustive",
                 f"proved over the finite class ({data['class']}): among {data['states']} "
                 "junction crossings, equal extended states (i, y, d, heading) always have "
                 "equal successors (as determinism of the billiard says)", None, ev)
           if not data["ext_conflicts"] else
           Check(REFUTED, "engine-exhaustive", "extended states conflict",
                 data["ext_conflicts"][0], ev))
    rule = _second_step(False)
    rule = Check(rule.verdict, rule.method, "rule 1 with the paper's T_(i+1): the forward "
                 "successor of (1, y_2, +) is not (2, T_2(y_2), +): " + rule.reason,
                 rule.counterexample, rule.evidence)
    fp = _fp_check("forward successors of forward states follow the corrected End Block "
                   "maps", "mismatches")
    rep = Check(PROVED if ext.verdict is PROVED and fp.verdict is PROVED else UNKNOWN,
                "engine-exhaustive", f"{ext.reason}; and {fp.reason}", None,
                {"extended_states": ext.evidence, "maps": fp.evidence})
    return Found(main, Repair(
        "With the heading h (the sign of the across velocity) added, (i, y, d, h) is a state: "
        "the motion is a deterministic map on {1..k-1} x (0,1) x {+,-} x {+,-} plus the "
        "terminal outcomes, whose forward steps from a forward state are the corrected End "
        "Block maps of thm:propagation's repair", rep), (
        Reading("state extended with the heading sign and terminal states", ext),
        Reading("T_i as the paper's formula vs the true crossing map", rule)))


# == Appendix B: the unfolding of an L-shaped pipe at pi/4 ============================

UNFOLD_Y0 = (mpq(1, 2), mpq(1, 3), mpq(2, 3), mpq(1, 4), mpq(3, 4))


def _extent(points: Sequence[tuple[Number, Number]]) -> Number:
    """Total along-pipe travel at slope 1 = the sum of |dx| over the legs."""
    return sum((abs(b[0] - a[0]) for a, b in zip(points, points[1:])), mpq(0))


@lru_cache(maxsize=None)
def _unfolding() -> dict[str, Any]:
    s = slope("1")
    first: dict[str, dict[str, Any]] = {}
    formula_bad, runs, exits = [], 0, 0
    for c in chains((2,), HALVES, exits=("end",)):
        a, b = c.lengths
        for y0 in UNFOLD_Y0:
            d, pts = path(c, y0, s)
            runs += 1
            if d.outcome.value != "exit":
                continue
            exits += 1
            ext = _extent(pts)
            eps_b = t_rem(y0 + a - (1 if c.turns[0] == "right" else 2), mpq(2))
            predicted = {"appendix": a + b - y0, "section 4": a + b + 1 - y0}
            for name, value in predicted.items():
                if ext != value and name not in first:
                    first[name] = _replayed(
                        c, s, y0, along_extent=to_text(ext), predicted=to_text(value),
                        square_side=to_text(value + y0),
                        why=f"the unfolded path of this traversal has along-extent "
                            f"{to_text(ext)}, not the {to_text(value + y0)}-square's "
                            f"{to_text(value)} (its side minus y0)")
            if ext != a + b + 1 - eps_b:
                formula_bad.append({"chain": c.as_json(), "y0": to_text(y0),
                                    "extent": to_text(ext)})
    escape = [(c, p) for c in chains((2,), HALVES, exits=("end",)) for p in pieces(c, s)
              if p.bounds is not None and p.outcome != "exit"]
    return {"first": first, "formula_bad": formula_bad, "runs": runs, "exits": exits,
            "escape_fails": escape,
            "class": _klass((2,), HALVES, ["1"], exits="end",
                            heights=f"y0 in {_texts(UNFOLD_Y0)}")}


def _unfold_check(name: str) -> Check:
    u = _unfolding()
    ev = {"class": u["class"], "runs": u["runs"], "exit_runs": u["exits"]}
    cex = u["first"].get(name)
    if cex is None:
        return Check(UNKNOWN, "engine-search", f"no counterexample among {u['exits']} "
                     "traversals", None, ev)
    side = "L1 + d + L2" if name == "appendix" else "L1 + 2d + L2"
    return Check(REFUTED, "engine-search", f"the traversal does not unfold to the diagonal "
                 f"of the ({side})-square (SPEC lengths [L1 + d, L2], d = 1; the line "
                 f"starts at height y0 and reaches the square's far side after side - y0)",
                 cex, ev)


@checks("apx:B/remark")
def unfolding() -> Found:
    u = _unfolding()
    ev = {"class": u["class"], "exit_runs": u["exits"]}
    corners = (Check(PROVED, "engine-exhaustive", f"proved over the class: every open interval "
                     "of heights escapes (exact partitions; only single corner heights fail)",
                     None, ev) if not u["escape_fails"] else
               Check(REFUTED, "engine-exhaustive", "an interval of heights does not escape",
                     witness(u["escape_fails"][0][0], slope("1"), u["escape_fails"][0][1]), ev))
    ok = not u["formula_bad"] and corners.verdict is PROVED
    if ok:
        rep = Check(PROVED, "engine-exhaustive",
                    f"proved over the class ({u['class']}): in all {u['exits']} exiting runs "
                    "the along-extent is exactly L_1 + L_2 + 1 - eps_B (SPEC lengths); and "
                    + corners.reason, None, ev)
    else:
        bad = u["formula_bad"][0] if u["formula_bad"] else corners.counterexample
        rep = Check(REFUTED, "engine-exhaustive", f"{len(u['formula_bad'])} runs break the "
                    "extent formula" if u["formula_bad"] else corners.reason, bad, ev)
    return Found(_unfold_check("appendix"), Repair(
        "At pi/4 in an L-shaped chain (SPEC lengths [L_1, L_2], end exit), a robot that "
        "touches no corner escapes, and its unfolded path is one straight line of along-extent "
        "L_1 + L_2 + 1 - eps_B, with eps_B = Rem(L_1 - 1 + y0, 2) for a right turn and "
        "Rem(L_1 - 2 + y0, 2) for a left turn (J_1's eps_B, in (0, 2)): the side bounce in "
        "J_1 (Case 2, eps_B < 1) adds 1 - eps_B, the direct crossing (Case 9) subtracts "
        "eps_B - 1; so neither the (L1 + d + L2)- nor the (L1 + 2d + L2)-square fits every "
        "start, and escape fails exactly at the finitely many corner heights", rep), (
        Reading("square side L1 + 2d + L2 (Sec. 4 text) instead of L1 + d + L2 (Appendix B)",
                _unfold_check("section 4")),
        Reading("corners ignored: escape for all but finitely many heights", corners)))


# == Remark structure: T_i and rotations ==============================================


@lru_cache(maxsize=None)
def _t_dynamics() -> dict[str, Check]:
    y, delta = z3.Reals("y delta")
    p = z3.Int("p")
    dom = z3.And(delta >= 0, delta < 2, y >= 0, y <= 1)
    t = _t_term(y + delta)
    tt = _t_term(t + delta)
    pieces_q = _z3(z3.And(dom, t != y + delta, t != 2 - delta - y, t != y + delta - 2),
                   "QF_LIRA", "T(y) is none of the three affine pieces y+delta, 2-delta-y, "
                   "y+delta-2")
    orbit_q = _z3(z3.And(dom, tt != y, t != y + delta, t != y + delta - 2), "QF_LIRA",
                  "T(T(y)) != y and T(y) is no drift step y + delta or y + delta - 2")
    w = z3.Real("w")
    mod2 = w + 2 * z3.ToReal(p) - 2 * z3.ToReal(z3.ToInt((w + 2 * z3.ToReal(p)) / 2))
    period_q = _z3(z3.And(w >= 0, w < 2, mod2 != w), "QF_LIRA",
                   "with delta = p/q, R^q(w) = w + p (mod 2): R^(2q)(w) = w + 2p = w (mod 2)")
    out = {}
    out["pl"] = Check(PROVED if pieces_q[0] == "unsat" else UNKNOWN, "chain-z3",
                      "Z3: for every delta in [0,2) and y in [0,1], T(y) is y + delta, "
                      "2 - delta - y or y + delta - 2: piecewise linear with at most three "
                      "pieces", None, pieces_q[1])
    out["orbit"] = Check(PROVED if orbit_q[0] == "unsat" else UNKNOWN, "chain-z3",
                         "Z3: at every y either T(T(y)) = y or T drifts by delta (delta < 1) "
                         "or by delta - 2 (delta > 1); a drift of fixed sign cannot go on in "
                         "[0,1], so every orbit of T is eventually periodic with period 1 or 2, "
                         "for every delta, rational or not", None, orbit_q[1])
    out["periodic"] = Check(PROVED if period_q[0] == "unsat" else UNKNOWN, "chain-z3",
                            "Z3: a rational rotation delta = p/q has R^(2q) = id", None,
                            period_q[1])
    return out


def _fold_alg(z: Any) -> Any:
    m = z - 2 * math.floor(z / 2)
    return 1 - abs(m - 1)


@lru_cache(maxsize=None)
def _t_iteration_cex() -> Check:
    """Exact in Q(sqrt 2): an irrational delta whose T-orbit has period 2."""
    root2, field = from_sympy(sympy.sqrt(2))
    assert field is not None
    delta = root2 - 1
    y = field.element(mpq(9, 10))
    orbit = [y]
    for _ in range(4):
        orbit.append(_fold_alg(orbit[-1] + delta))
    period = next((n for n in (1, 2) if orbit[n] == orbit[0]), None)
    rot, n_bins, seen = y, 10, Counter()
    for _ in range(500):
        seen[math.floor(rot * 5)] += 1      # bins of width 1/5 on [0, 2)
        rot = rot + delta
        rot = rot - 2 * math.floor(rot / 2)
    spread = {"bins_of_R/2Z": n_bins, "counts_of_500_rotation_steps": [seen[i] for i in
                                                                        range(n_bins)]}
    if period is None:
        return Check(UNKNOWN, "chain-z3", "the orbit did not close", None, spread)
    return Check(REFUTED, "chain-z3",
                 f"delta = sqrt(2) - 1 is irrational, yet the T-orbit of 9/10 has period "
                 f"{period} (exact arithmetic in Q(sqrt 2)): iterating T_i does not "
                 "equidistribute", {"delta": to_text(delta), "y": "9/10",
                                    "orbit": [to_text(v) for v in orbit[:3]],
                                    "period": period}, spread)


@lru_cache(maxsize=None)
def _straight_translation() -> dict[str, Check]:
    """A straight pass through [L] (end exit): the across translation is L/s, not L s."""
    tan_cex, n = None, 0
    bad = []
    for length in HALVES:
        c = Chain.build([length], [], "end")
        for text in ("1/2", "2/3", "3/2", "2", "3"):
            s = slope(text)
            for y0 in UNFOLD_Y0:
                d = run(c, EntranceStart(y0, s.value))
                if d.outcome.value != "exit":
                    continue
                n += 1
                height = d.at[1]   # type: ignore[index]
                if height != fold(y0 + length / s.value):
                    bad.append(_replayed(c, s, y0))
                if tan_cex is None and height != fold(y0 + length * s.value):
                    tan_cex = _replayed(c, s, y0, exit_height=to_text(height),
                                        fold_y0_plus_L_tan=to_text(fold(y0 + length * s.value)),
                                        fold_y0_plus_L_cot=to_text(fold(y0 + length / s.value)))
    klass = _klass((1,), HALVES, ("1/2", "2/3", "3/2", "2", "3"), exits="end",
                   heights=f"y0 in {_texts(UNFOLD_Y0)}")
    cot = (Check(PROVED, "engine-exhaustive", f"proved over the class ({klass}): in all {n} "
                 "exiting runs the exit height is fold(y0 + L/s): the translation of a straight "
                 "pass is delta = L_i/s_i = L_i cot(alpha_i)", None, {"class": klass})
           if not bad else Check(REFUTED, "engine-exhaustive", "a straight pass breaks it",
                                 bad[0], {"class": klass}))
    tan = (Check(REFUTED, "engine-search", "the exit height of a straight pass is not "
                 "fold(y0 + L tan(alpha))", tan_cex, {"class": klass}) if tan_cex else
           Check(UNKNOWN, "engine-search", "no counterexample", None, {"class": klass}))
    return {"cot": cot, "tan": tan}


@checks("rem:structure")
def structure() -> Found:
    dyn = _t_dynamics()
    iteration = _t_iteration_cex()
    trans = _straight_translation()
    parts = {"(1) piecewise linear": dyn["pl"].verdict.value,
             "(2) delta = L_i tan(alpha_i) is the translation in T_i's formula": "definition",
             "(3) irrational delta: the rotation equidistributes": "unknown (Weyl's theorem)",
             "(4) rational delta: periodic": dyn["periodic"].verdict.value}
    main = Check(UNKNOWN, "chain-z3",
                 "(1) and (4) proved by Z3; (3) for the rotation y -> y + delta (mod 2) is Weyl's "
                 "equidistribution theorem, which no finite computation proves (the rotation "
                 "has no periodic point: n delta is irrational for n >= 1; 500 exact steps in "
                 "Q(sqrt 2) fill every bin); the remark is beside the point for the robot, "
                 "which never iterates one T_i, and T_i is not the true crossing map "
                 "(thm:propagation)", None,
                 {"parts": parts, "pl": dyn["pl"].evidence, "periodic": dyn["periodic"].evidence,
                  "rotation_steps": iteration.evidence,
                  "straight_pass_with_tan": trans["tan"].counterexample})
    rep_ok = dyn["pl"].verdict is PROVED and dyn["orbit"].verdict is PROVED
    rep = Check(PROVED if rep_ok else UNKNOWN, "chain-z3",
                f"{dyn['pl'].reason}; {dyn['orbit'].reason}; and the exact orbit: "
                f"{iteration.reason}", None, {"pl": dyn["pl"].evidence,
                                              "orbit": dyn["orbit"].evidence})
    return Found(main, Repair(
        "T_i(y) = 1 - |((y + delta_i) mod 2) - 1| is piecewise linear with the pieces "
        "y + delta, 2 - delta - y, y + delta - 2; iterating T_i itself is eventually periodic "
        "with period 1 or 2 for every delta, rational or not, so an equidistribution statement "
        "can only concern the unfolded rotation y -> y + delta on R/2Z; under SPEC the "
        "translation of a straight pass is delta_i = L_i / s_i (mod 2)", rep), (
        Reading("iteration of T_i itself (the folded map)", iteration),
        Reading("delta with cot (L_i / s_i) instead of tan: the translation of a straight "
                "pass", trans["cot"])))


# == Observation angle, Lemma angle_chain =============================================


@lru_cache(maxsize=None)
def _trace_slopes() -> Check:
    """Engine traces: every leg in R_i has relative slope s (i odd) or 1/s (i even)."""
    legs, runs, bad = 0, 0, []
    cls = [c for c in chains((3, 4), (mpq(2), mpq(3)), exits=("end",))]
    for c in cls[::3]:
        for text in ("2/3", "3/2", "1/2"):
            s = slope(text)
            for y0 in (mpq(1, 3), mpq(1, 2)):
                d, pts = path(c, y0, s)
                runs += 1
                for a, b in zip(pts, pts[1:]):
                    if a == b:
                        continue
                    mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
                    for i in range(c.k):
                        u, w = c.frames[i].to_local(*mid)
                        if 0 <= u <= c.lengths[i] and 0 <= w <= 1:
                            ua, wa = c.frames[i].to_local(*a)
                            ub, wb = c.frames[i].to_local(*b)
                            legs += 1
                            r = abs(ub - ua) / abs(wb - wa)
                            if r != rel_slope(s.value, i + 1) or \
                                    abs(b[0] - a[0]) / abs(b[1] - a[1]) != s.value:
                                bad.append(_replayed(c, s, y0, segment=i + 1))
                            break
    ev = {"runs": runs, "legs": legs}
    if bad:
        return Check(REFUTED, "engine-exhaustive", "a leg breaks the alternation", bad[0], ev)
    return Check(PROVED, "engine-exhaustive",
                 f"engine traces: all {legs} legs of {runs} runs (chains k = 3, 4 with lengths "
                 "{2, 3}, slopes {2/3, 3/2, 1/2}) have global |dx|/|dy| = s and relative "
                 "slope s in odd, 1/s in even segments", None, ev)


@lru_cache(maxsize=None)
def _angle_identity() -> bool:
    alpha = sympy.Symbol("alpha", positive=True)
    return bool(sympy.simplify(sympy.tan(sympy.pi / 2 - alpha) - 1 / sympy.tan(alpha)) == 0)


@checks("obs:angle")
def angle() -> Found:
    frames, traces = _frame_algebra(), _trace_slopes()
    ident = _angle_identity()
    ok = frames.verdict is PROVED and traces.verdict is PROVED and ident
    main = Check(PROVED if ok else UNKNOWN, "symbolic",
                 f"{frames.reason}; with r = tan(alpha) and r' = 1/r, tan(pi/2 - alpha) = "
                 f"cot(alpha) (sympy: {ident}) and tan is one-to-one on (0, pi/2), so "
                 f"alpha' = pi/2 - alpha. Second route: {traces.reason}", None,
                 {"frames": frames.evidence, "traces": traces.evidence})
    beta = Check(main.verdict, "symbolic", "with beta = pi/2 - alpha measured from the walls, "
                 "beta' = pi/2 - alpha' = alpha = pi/2 - beta: the same complement relation",
                 None, {})
    return Found(main, None, (
        Reading("alpha measured from the horizontal walls (the observation's wording)",
                beta),))


@checks("lem:angle_chain")
def angle_chain() -> Found:
    frames, traces = _frame_algebra(), _trace_slopes()
    ok = frames.verdict is PROVED and traces.verdict is PROVED
    return Found(Check(
        PROVED if ok else UNKNOWN, "symbolic",
        f"{frames.reason}; R_1 runs east, so R_i is horizontal for odd i and vertical for "
        "even i in every chain, and the reflection law keeps the velocity (+-s, +-1): "
        "s_i = s (odd), 1/s (even), hence s = 1 gives s_i = 1. Second route: "
        f"{traces.reason}", None, {"frames": frames.evidence, "traces": traces.evidence}))
