"""Computed lemmas and report helpers shared by the chain claims (Section 4, Table 2).

* :func:`eb_never_misses` -- Z3 over every End Block path of :mod:`proofs_check.endblock`:
  with relative slope 1 (or at most 1) no visit misses the window;
* :func:`frame_algebra` -- the frames of :mod:`solver.geometry`: every turn swaps a
  horizontal segment for a vertical one and inverts the relative slope (8 cases, sympy);
* :func:`first_pass_verification` -- the corrected End Block pass of
  :func:`proofs_check.chain.first_pass` against the engine on a stated finite class;
* :func:`z3_query` -- one small Z3 query with its SMT-LIB text and solver information;
* :func:`klass`, :func:`replayed`, :func:`sample_height` -- the words and data of a Check.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

import sympy
import z3
from gmpy2 import mpq

from proofs_check.chain import (
    Piece,
    Slope,
    chains,
    crossings,
    first_pass,
    path,
    simplest_between,
    single_pass,
    slope,
    spec_of,
)
from proofs_check.endblock import check_implies
from proofs_check.replay import replay
from proofs_check.verdicts import Check, Verdict
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.exact import to_text
from solver.smt.check import Limits, smtlib, solve

__all__ = [
    "BUDGET",
    "LIMITS",
    "PROVED",
    "REFUTED",
    "UNKNOWN",
    "Y0S",
    "eb_never_misses",
    "fail_json",
    "first_pass_verification",
    "fp_check",
    "frame_algebra",
    "klass",
    "replayed",
    "sample_height",
    "texts",
    "z3_query",
]

PROVED, REFUTED, UNKNOWN = Verdict.PROVED, Verdict.REFUTED, Verdict.UNKNOWN
LIMITS = Limits(timeout_ms=20_000, rlimit=20_000_000)
BUDGET = 1_000                      # junction crossings per run for irrational slopes
Y0S = tuple(sorted({mpq(n, d) for d in range(2, 7) for n in range(1, d)},
                   key=lambda q: (q.denominator, q)))   # 1/2, 1/3, 2/3, 1/4, ...


def texts(values: Sequence[Any]) -> str:
    return "{" + ", ".join(to_text(v) if not isinstance(v, str) else v for v in values) + "}"


def klass(ks: Sequence[int], values: Sequence[mpq], slopes: Sequence[str], *,
           exits: str = "end/left/right", heights: str = "every y0 in (0,1) by the exact "
           "partition") -> str:
    return (f"chains with k in {texts(ks)}, lengths in {texts(values)}, every turn sequence, "
            f"exit {exits}; slope in {texts(slopes)}; {heights}")


def fail_json(chain: Chain, s: Slope, p: Piece, **extra: Any) -> dict[str, Any]:
    return {"chain": chain.as_json(), "slope": s.text, **p.as_json(), **extra}


def sample_height(chain: Chain, s: Slope, p: Piece, heading: str,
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


def replayed(chain: Chain, s: Slope, y0: mpq, heading: str = "up", **extra: Any
             ) -> dict[str, Any]:
    """A counterexample: the canonical spec, replayed through :func:`solver.decide.decide`.

    The replay must give the outcome of the in-memory run it was found with.
    """
    found = run(chain, EntranceStart(mpq(y0), s.value, heading)).outcome.value
    got = replay(spec_of(chain, y0, s, heading), expect={found})
    out = {k: got[k] for k in ("spec", "outcome", "bounces", "at", "at_float", "itinerary")}
    out.update(extra)
    return out


# == Z3 and symbolic lemmas shared by several claims ====================================


@lru_cache(maxsize=None)
def eb_never_misses(premise: str) -> Check:
    """Z3 over every End Block path: with relative slope ``= 1`` or ``<= 1`` it never misses."""
    cond = {"=1": lambda eb: eb.s == 1, "<=1": lambda eb: eb.s <= 1}[premise]
    return check_implies(cond, lambda p: p.end in ("exit", "corner"))


def z3_query(formula: z3.BoolRef, logic: str, what: str) -> tuple[str, dict[str, Any]]:
    """One query: is ``formula`` satisfiable?  Returns the status and the evidence."""
    solver = z3.Solver()
    solver.add(formula)
    text = smtlib(solver, logic, LIMITS)
    ans = solve(solver, LIMITS)
    return ans.status, {"query": what, "smtlib": text, "solver": ans.info(LIMITS)}


@lru_cache(maxsize=None)
def frame_algebra() -> Check:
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


# == the End Block pass in a chain: first-pass verification ===========================

FP_CLASSES = (
    ((1, 2), (mpq(2), mpq(5, 2), mpq(3)), ("1/2", "2/3", "3/2", "2", "3"),
     (mpq(1, 3), mpq(1, 2), mpq(3, 4)), ("up", "down")),
    ((3,), (mpq(2), mpq(5, 2)), ("1/2", "3/2", "3"), (mpq(1, 3), mpq(1, 2), mpq(3, 4)),
     ("up",)),
)


def fp_class_text() -> str:
    return "; ".join(
        klass(ks, vals, slopes, heights=f"y0 in {texts(ys)}, heading {'/'.join(hs)}")
        for ks, vals, slopes, ys, hs in FP_CLASSES)


@lru_cache(maxsize=None)
def first_pass_verification() -> dict[str, Any]:
    """The corrected End Block pass (:func:`first_pass`) against the engine, case by case."""
    runs = compared = 0
    mism: list[tuple[Any, ...]] = []
    sp_mism: list[tuple[Any, ...]] = []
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
                                w, tau = fp.entries[j]
                                mism.append((c, s, y0, h, {
                                    "junction": j, "predicted": [to_text(w), tau],
                                    "engine": None if got is None else [to_text(got[0]), got[1]]}))
                        if fp.failed is not None and fp.failed < c.k and forward >= fp.failed:
                            mism.append((c, s, y0, h, {"predicted_no_pass_at": fp.failed}))
                        if single_pass(d.outcome.value, d.itinerary, c.k) != (fp.failed is None):
                            sp_mism.append((c, s, y0, h, {"predicted_failure_at": fp.failed}))
    return {"class": fp_class_text(), "runs": runs, "compared": compared,
            "mismatches": mism, "single_pass_mismatches": sp_mism, "cases": dict(cases)}


def fp_check(what: str, key: str) -> Check:
    v = first_pass_verification()
    ev = {"class": v["class"], "runs": v["runs"], "crossings_compared": v["compared"],
          "end_block_cases_seen": v["cases"]}
    if v[key]:
        c, s, y0, h, detail = v[key][0]
        return Check(REFUTED, "engine-exhaustive", f"{len(v[key])} cases disagree",
                     replayed(c, s, y0, h, **detail), ev)
    return Check(PROVED, "engine-exhaustive",
                 f"proved over the finite class ({v['class']}): {what} in all {v['runs']} runs "
                 f"({v['compared']} junction crossings compared exactly)", None, ev)
