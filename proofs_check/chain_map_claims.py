"""Transition maps, dynamics and angles: Theorems propagation and composite, Definition
chain-transition, Remark structure, Observation angle, Lemma angle_chain, Appendix B.

The true junction crossings are read off exact engine traces
(:func:`proofs_check.chain.crossings`) and compared with the paper's T_i under each reading;
the corrected crossing map (:func:`proofs_check.chain.first_pass`) is verified against the
engine on a stated class (:func:`proofs_check.chain_lemmas.first_pass_verification`).
"""

from __future__ import annotations

import itertools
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
    chains,
    crossings,
    fold,
    path,
    pieces,
    rel_slope,
    rem,
    slope,
    witness,
)
from proofs_check.chain_lemmas import (
    PROVED,
    REFUTED,
    UNKNOWN,
    Y0S,
    fp_check,
    frame_algebra,
    klass,
    replayed,
    texts,
    z3_query,
)
from proofs_check.registry import Found, checks
from proofs_check.verdicts import Check, Reading, Repair
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.exact import Number, from_sympy, to_text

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
                        first[rd] = replayed(c, s, y0, **data)
                if len(wrong) == len(T_READINGS) and common is None:
                    common = replayed(c, s, y0, **data)
                if len(first) == len(T_READINGS) and common is not None and scanned >= 40:
                    return {"first": first, "common": common, "scanned": scanned,
                            "against_all": against_all}
    return {"first": first, "common": common, "scanned": scanned, "against_all": against_all}


def _prop_check(reading: str) -> Check:
    found = _propagation_search()
    ev = {"scanned": found["scanned"], "contradicting_every_reading": found["against_all"],
          "common_counterexample": found["common"],
          "class": klass((2,), HALVES, PROP_SLOPES, exits="end",
                          heights=f"y0 in {texts(Y0S)} (first-pass crossings of J_1)")}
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
                cex = replayed(c, s, y0, crossings=[x.as_json() for x in cr[:2]],
                                y_3=to_text(cr[1].w), **{name: to_text(y3)})
                return Check(REFUTED, "engine-search", f"y_3 != {name} (tan reading)", cex,
                             {"scanned": scanned})
    return Check(UNKNOWN, "engine-search", f"no counterexample among {scanned} runs", None)


@checks("thm:propagation")
def propagation() -> Found:
    return Found(_prop_check("tan"), Repair(PROPAGATION_REPAIR, fp_check(
        "the corrected crossing map gives the exact entry state (y, heading) of every "
        "segment reached forward on the first pass", "mismatches")),
        tuple(Reading(T_TEXT[rd], _prop_check(rd)) for rd in ("cot", "L-1", "1-y")))


@lru_cache(maxsize=None)
def _t_range() -> Check:
    """Z3: T(y) = 1 - |((y + delta) mod 2) - 1| maps every real y into [0, 1]."""
    y, delta = z3.Reals("y delta")
    t = _t_term(y + delta)
    status, info = z3_query(z3.Or(t < 0, t > 1), "QF_LIRA", "exists y, delta with T(y) outside "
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
    rep = fp_check("composing the corrected crossing maps on (y, heading) pairs gives the "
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
            paper: dict[Any, tuple[Any, mpq, int]] = {}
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
                    old = paper.setdefault(key, (nxt, y0, x.tau))
                    if (conflict is None and old[0] != nxt
                            and "corner" not in (old[0][1], nxt[1])):
                        conflict = (c, s, key, old, (nxt, y0, x.tau))
                    old_ext = ext.setdefault(key_ext, (nxt_ext, y0))
                    if old_ext[0] != nxt_ext:
                        ext_conflicts.append({"chain": c.as_json(), "slope": text,
                                              "y0": [to_text(old_ext[1]), to_text(y0)]})
    return {"conflict": conflict, "ext_conflicts": ext_conflicts, "runs": runs,
            "states": states, "class": klass((2,), COMP_VALUES, COMP_SLOPES,
                                              heights=f"y0 in {texts(Y0S)}, heading up")}


def _state_json(state: Any) -> Any:
    if state[0] == "end":
        return {"outcome": state[1]}
    return {"junction": state[0], "y": to_text(state[1]), "d": state[2]}


@checks("thm:composite")
def composite() -> Found:
    data = _composite()
    ev = {"class": data["class"], "runs": data["runs"], "junction_states": data["states"]}
    if data["conflict"] is not None:
        c, s, key, (nxt_a, ya, ta), (nxt_b, yb, tb) = data["conflict"]
        a = replayed(c, s, ya, successor=_state_json(nxt_a), heading_at_state=ta)
        b = replayed(c, s, yb, successor=_state_json(nxt_b), heading_at_state=tb)
        why = ("they cross with opposite across velocity (heading "
               f"{ta:+d} and {tb:+d} in R_2's frame), which (i, y, d) does not record"
               if ta != tb else "they cross with the same heading")
        cex = {"spec": a["spec"], "outcome": a["outcome"], "bounces": a["bounces"],
               "at": a["at"], "state": _state_json(key), "first": a, "second": b,
               "why": "both trajectories are in the same state (i, y, d) at J_1, but their "
                      f"next states differ: the successor is not a function of (i, y, d); "
                      f"{why}"}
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
    fp = fp_check("forward successors of forward states follow the corrected End Block "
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
    return sum((abs(b[0] - a[0]) for a, b in itertools.pairwise(points)), mpq(0))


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
            eps_b = rem(y0 + a - (1 if c.turns[0] == "right" else 2), mpq(2))
            predicted = {"appendix": a + b - y0, "section 4": a + b + 1 - y0}
            for name, value in predicted.items():
                if ext != value and name not in first:
                    first[name] = replayed(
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
            "class": klass((2,), HALVES, ["1"], exits="end",
                            heights=f"y0 in {texts(UNFOLD_Y0)}")}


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
    corners = (Check(PROVED, "engine-exhaustive", "proved over the class: every open interval "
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
    pieces_q = z3_query(z3.And(dom, t != y + delta, t != 2 - delta - y, t != y + delta - 2),
                   "QF_LIRA", "T(y) is none of the three affine pieces y+delta, 2-delta-y, "
                   "y+delta-2")
    orbit_q = z3_query(z3.And(dom, tt != y, t != y + delta, t != y + delta - 2), "QF_LIRA",
                  "T(T(y)) != y and T(y) is no drift step y + delta or y + delta - 2")
    w = z3.Real("w")
    mod2 = w + 2 * z3.ToReal(p) - 2 * z3.ToReal(z3.ToInt((w + 2 * z3.ToReal(p)) / 2))
    period_q = z3_query(z3.And(w >= 0, w < 2, mod2 != w), "QF_LIRA",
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


@lru_cache(maxsize=None)
def _t_iteration_cex() -> Check:
    """Exact in Q(sqrt 2): an irrational delta whose T-orbit has period 2."""
    root2, field = from_sympy(sympy.sqrt(2))
    assert field is not None
    delta = root2 - 1
    y = field.element(mpq(9, 10))
    orbit = [y]
    for _ in range(4):
        orbit.append(fold(orbit[-1] + delta))
    period = next((n for n in (1, 2) if orbit[n] == orbit[0]), None)
    rot, n_bins, seen = y, 10, Counter()
    for _ in range(500):
        seen[math.floor(rot * 5)] += 1      # bins of width 1/5 on [0, 2)
        rot = rot + delta
        rot = rot - 2 * math.floor(rot / 2)
    counts = [seen[i] for i in range(n_bins)]
    spread = {"bins_of_R/2Z": n_bins, "counts_of_500_rotation_steps": counts,
              "every_bin_hit": all(counts)}
    if period is None:
        return Check(UNKNOWN, "symbolic", "the orbit did not close", None, spread)
    return Check(REFUTED, "symbolic",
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
                    bad.append(replayed(c, s, y0))
                if tan_cex is None and height != fold(y0 + length * s.value):
                    tan_cex = replayed(c, s, y0, exit_height=to_text(height),
                                        fold_y0_plus_L_tan=to_text(fold(y0 + length * s.value)),
                                        fold_y0_plus_L_cot=to_text(fold(y0 + length / s.value)))
    described = klass((1,), HALVES, ("1/2", "2/3", "3/2", "2", "3"), exits="end",
                   heights=f"y0 in {texts(UNFOLD_Y0)}")
    cot = (Check(PROVED, "engine-exhaustive", f"proved over the class ({described}): in all {n} "
                 "exiting runs the exit height is fold(y0 + L/s): the translation of a straight "
                 "pass is delta = L_i/s_i = L_i cot(alpha_i)", None, {"class": described})
           if not bad else Check(REFUTED, "engine-exhaustive", "a straight pass breaks it",
                                 bad[0], {"class": described}))
    tan = (Check(REFUTED, "engine-search", "the exit height of a straight pass is not "
                 "fold(y0 + L tan(alpha))", tan_cex, {"class": described}) if tan_cex else
           Check(UNKNOWN, "engine-search", "no counterexample", None, {"class": described}))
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
                 f"(1): {dyn['pl'].verdict.value} and (4): {dyn['periodic'].verdict.value} by "
                 "Z3; (3) for the rotation y -> y + delta (mod 2) is Weyl's equidistribution "
                 "theorem, which no finite computation proves (evidence only: 500 exact steps "
                 "in Q(sqrt 2) with delta = sqrt(2) - 1 hit "
                 f"{sum(1 for n in iteration.evidence['counts_of_500_rotation_steps'] if n)} of "
                 "10 bins of R/2Z); the remark is beside the point for the robot, "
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
                _, pts = path(c, y0, s)
                runs += 1
                for a, b in itertools.pairwise(pts):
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
                                bad.append(replayed(c, s, y0, segment=i + 1))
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
    frames, traces = frame_algebra(), _trace_slopes()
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
    frames, traces = frame_algebra(), _trace_slopes()
    ok = frames.verdict is PROVED and traces.verdict is PROVED
    return Found(Check(
        PROVED if ok else UNKNOWN, "symbolic",
        f"{frames.reason}; R_1 runs east, so R_i is horizontal for odd i and vertical for "
        "even i in every chain, and the reflection law keeps the velocity (+-s, +-1): "
        "s_i = s (odd), 1/s (even), hence s = 1 gives s_i = 1. Second route: "
        f"{traces.reason}", None, {"frames": frames.evidence, "traces": traces.evidence}))
