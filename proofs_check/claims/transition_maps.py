"""Section 4.2 (Transition Maps): def:transition, thm:propagation, def:chain-transition and
rem:structure.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import sympy
import z3
from gmpy2 import mpq

from proofs_check.claims.appendix_figures import UNFOLD_Y0
from proofs_check.registry import Found
from proofs_check.toolkit.classes import (
    GRID_CROSSINGS,
    GRID_Y0,
    HALVES,
    Y0S,
    ChainClass,
    chains,
    grid,
    klass,
    rel_slope,
    slope,
    texts,
)
from proofs_check.toolkit.passes import fold, fp_check
from proofs_check.toolkit.pieces import replayed
from proofs_check.toolkit.rectangle import floor_of
from proofs_check.toolkit.replay import replay
from proofs_check.toolkit.trajectory import (
    Crossing,
    Run,
    crossings,
    full_path,
    path,
    point_text,
    text_of,
)
from proofs_check.toolkit.z3query import proof_verdict, proved_if_unsat, query_json, z3_query
from proofs_check.verdicts import Check, Reading, Repair, refuted_or_unknown
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.exact import from_sympy, to_text
from solver.verdicts import Verdict

PROPAGATION_REPAIR = (
    "If the robot leaves R_i forward through J_i on its first pass, entering R_i at distance "
    "y_i from the window's wall with heading h_i (toward/away from it), put l0 = L_i - 1, "
    "s_i = relative slope, eps_B = Rem(l0 + y_i s_i, 2 s_i) (away) or Rem(l0 - y_i s_i, 2 s_i) "
    "(toward), eps_T = eps_B - s_i. The window is crossed at distance u from the reflex "
    "corner: u = 2 s_i - eps_B (Case 1), 2 + eps_B - 2 s_i (Case 2), s_i - eps_T (Case 9), "
    "2 + eps_T - s_i (Case 8), u = 1 at the boundary 2 s_i - eps_B = 1 (or s_i - eps_T = 1); "
    "then y_(i+1) = u measured from R_(i+1)'s inner (reflex-corner) wall, heading away from "
    "it in Cases 1 and 9 and toward it otherwise. (Not T_i: the window is J_i's side, not "
    "the far wall x = L_i, and the heading is part of the state.)"
)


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


T_TEXT = {
    "tan": "T with tan (delta = L_i s_i), length L_i",
    "cot": "T with cot (delta = L_i / s_i), length L_i",
    "L-1": "tan or cot with length L_i - 1",
    "1-y": "y_(i+1) measured from the left-hand wall (1 - T), any of the four T",
}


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
                run_ = full_path(c, y0, s.value)
                cr = crossings(run_)
                if not cr or not (cr[0].forward and cr[0].junction == 1):
                    continue
                scanned += 1
                values = _t_values(c.lengths[0], s.value, y0)
                wrong = [rd for rd in T_READINGS if not _matches(rd, cr[0].y, values)]
                if len(wrong) == len(T_READINGS):
                    against_all += 1
                data: dict[str, Any] = {
                    "crossing": cr[0].as_json(),
                    "y_2": to_text(cr[0].y),
                    "T_1(y_1)": {n: to_text(v) for n, v in values.items()},
                }
                for rd in wrong:
                    if rd not in first:
                        first[rd] = replayed(c, s, y0, **data)
                if len(wrong) == len(T_READINGS) and common is None:
                    common = replayed(c, s, y0, **data)
                if len(first) == len(T_READINGS) and common is not None and scanned >= 40:
                    return {
                        "first": first,
                        "common": common,
                        "scanned": scanned,
                        "against_all": against_all,
                    }
    return {"first": first, "common": common, "scanned": scanned, "against_all": against_all}


def _prop_check(reading: str) -> Check:
    found = _propagation_search()
    ev = {
        "scanned": found["scanned"],
        "contradicting_every_reading": found["against_all"],
        "common_counterexample": found["common"],
        "grid": grid(PROP_SLOPES, GRID_CROSSINGS),
        "class": klass(
            (2,),
            HALVES,
            PROP_SLOPES,
            exits="end",
            heights=f"y0 in {texts(Y0S)} (first-pass crossings of J_1)",
        ),
    }
    cex = found["first"].get(reading)
    if cex is None:
        return Check(
            Verdict.UNKNOWN,
            "engine-search",
            f"no counterexample among {found['scanned']} forward crossings",
            None,
            ev,
        )
    return Check(
        Verdict.REFUTED,
        "engine-search",
        f"y_2 != T_1(y_1) for the reading "
        f"'{T_TEXT[reading]}'; {found['against_all']} of the {found['scanned']} "
        "scanned crossings contradict every reading",
        cex,
        ev,
    )


@lru_cache(maxsize=None)
def second_step(composed: bool) -> Check:
    """Chains [L1, L2, L3] crossing J_1 and J_2 forward: y_3 against the paper's T_2 (tan).

    ``composed``: y_3 = T_2(T_1(y_1)) = Phi_2, tested where y_2 = T_1(y_1) already holds;
    otherwise y_3 = T_2(y_2) with the true y_2 (rule 1 of thm:composite).
    """
    scanned = 0
    for c in chains((3,), HALVES, exits=("end",)):
        for text in PROP_SLOPES:
            s = slope(text)
            for y0 in Y0S:
                run_ = full_path(c, y0, s.value)
                cr = crossings(run_)
                if len(cr) < 2 or not all(
                    x.forward and x.junction == j + 1 for j, x in enumerate(cr[:2])
                ):
                    continue
                y2 = fold(y0 + T_FORMS["tan"](c.lengths[0], s.value))
                if composed and y2 != cr[0].y:
                    continue
                scanned += 1
                base = y2 if composed else cr[0].y
                y3 = fold(base + T_FORMS["tan"](c.lengths[1], rel_slope(s.value, 2)))
                if y3 == cr[1].y:
                    continue
                name = "Phi_2(y_1)" if composed else "T_2(y_2)"
                cex = replayed(
                    c,
                    s,
                    y0,
                    crossings=[x.as_json() for x in cr[:2]],
                    y_3=to_text(cr[1].y),
                    **{name: to_text(y3)},
                )
                return Check(
                    Verdict.REFUTED,
                    "engine-search",
                    f"y_3 != {name} (tan reading)",
                    cex,
                    {"scanned": scanned, "grid": grid(PROP_SLOPES, GRID_CROSSINGS)},
                )
    return Check(Verdict.CHECKED, "engine-search", f"no counterexample among {scanned} runs", None,
                 {"scanned": scanned, "grid": grid(PROP_SLOPES, GRID_CROSSINGS)})


def propagation() -> Found:
    return Found(
        _prop_check("tan"),
        Repair(
            PROPAGATION_REPAIR,
            fp_check(
                "the corrected crossing map gives the exact entry state (y, heading) of every "
                "segment reached forward on the first pass",
                "mismatches",
            ),
        ),
        tuple(Reading(T_TEXT[rd], _prop_check(rd)) for rd in ("cot", "L-1", "1-y")),
    )


@lru_cache(maxsize=None)
def _t_range() -> Check:
    """Z3: T(y) = 1 - |((y + delta) mod 2) - 1| maps every real y into [0, 1]."""
    y, delta = z3.Reals("y delta")
    t = _t_term(y + delta)
    status, info = z3_query(
        z3.Or(t < 0, t > 1), "QF_LIRA", "exists y, delta with T(y) outside [0,1]"
    )
    return Check(
        proof_verdict([status]),
        "chain-z3",
        "Z3: T_i maps R (so [0,1]) into [0,1], so Phi_j = T_j o ... o T_1 is a "
        "well-defined map [0,1] -> [0,1]"
        if proof_verdict([status]) is Verdict.PROVED
        else f"Z3 answered {status}",
        None,
        info,
    )


def _t_term(z: z3.ArithRef) -> z3.ArithRef:
    m = z - 2 * z3.ToReal(z3.ToInt(z / 2))
    return z3.If(m >= 1, 2 - m, m)


def chain_transition() -> Found:
    main = _prop_check("tan")
    phi2 = second_step(True)
    ev = dict(main.evidence)
    ev["j=2 (first step agrees, the composition does not)"] = phi2.counterexample
    main = Check(
        main.verdict,
        main.method,
        "the asserted identity y_(j+1) = Phi_j(y_0) fails "
        "already for j = 1 (inherits thm:propagation): " + main.reason,
        main.counterexample,
        ev,
    )
    rep = fp_check(
        "composing the corrected crossing maps on (y, heading) pairs gives the "
        "exact entry state of R_(j+1) for j = 1, 2",
        "mismatches",
    )
    return Found(
        main,
        Repair(
            "y_(j+1) and its heading are the composition of the corrected crossing maps "
            "(thm:propagation's repair) acting on (y, heading) pairs, provided the robot leaves "
            "R_1, ..., R_j forward on its first pass; a composition on y alone is not well "
            "defined (the heading is missing, see thm:composite)",
            rep,
        ),
        (
            Reading("identity with the cot reading", _prop_check("cot")),
            Reading("composition only (pure definition: Phi_j maps [0,1] into [0,1])", _t_range()),
        ),
    )


# == Remark structure: T_i and rotations ==============================================


@lru_cache(maxsize=None)
def _t_dynamics() -> dict[str, Check]:
    y, delta = z3.Reals("y delta")
    p = z3.Int("p")
    dom = z3.And(delta >= 0, delta < 2, y >= 0, y <= 1)
    t = _t_term(y + delta)
    tt = _t_term(t + delta)
    pieces_q = z3_query(
        z3.And(dom, t != y + delta, t != 2 - delta - y, t != y + delta - 2),
        "QF_LIRA",
        "T(y) is none of the three affine pieces y+delta, 2-delta-y, y+delta-2",
    )
    orbit_q = z3_query(
        z3.And(dom, tt != y, t != y + delta, t != y + delta - 2),
        "QF_LIRA",
        "T(T(y)) != y and T(y) is no drift step y + delta or y + delta - 2",
    )
    w = z3.Real("w")
    mod2 = w + 2 * z3.ToReal(p) - 2 * z3.ToReal(z3.ToInt((w + 2 * z3.ToReal(p)) / 2))
    period_q = z3_query(
        z3.And(w >= 0, w < 2, mod2 != w),
        "QF_LIRA",
        "with delta = p/q, R^q(w) = w + p (mod 2): R^(2q)(w) = w + 2p = w (mod 2)",
    )
    out = {}
    out["pl"] = Check(
        proof_verdict([pieces_q[0]]),
        "chain-z3",
        "Z3: for every delta in [0,2) and y in [0,1], T(y) is y + delta, "
        "2 - delta - y or y + delta - 2: piecewise linear with at most three "
        "pieces",
        None,
        pieces_q[1],
    )
    out["orbit"] = Check(
        proof_verdict([orbit_q[0]]),
        "chain-z3",
        "Z3: at every y either T(T(y)) = y or T drifts by delta (delta < 1) "
        "or by delta - 2 (delta > 1); a drift of fixed sign cannot go on in "
        "[0,1], so every orbit of T is eventually periodic with period 1 or 2, "
        "for every delta, rational or not",
        None,
        orbit_q[1],
    )
    out["periodic"] = Check(
        proof_verdict([period_q[0]]),
        "chain-z3",
        "Z3: a rational rotation delta = p/q has R^(2q) = id",
        None,
        period_q[1],
    )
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
    rot, n_bins = y, 10
    seen: Counter[Any] = Counter()
    for _ in range(500):
        seen[math.floor(rot * 5)] += 1  # bins of width 1/5 on [0, 2)
        rot = rot + delta
        rot = rot - 2 * math.floor(rot / 2)
    counts = [seen[i] for i in range(n_bins)]
    spread = {
        "bins_of_R/2Z": n_bins,
        "counts_of_500_rotation_steps": counts,
        "every_bin_hit": all(counts),
    }
    if period is None:
        return Check(Verdict.UNKNOWN, "symbolic", "the orbit did not close", None, spread)
    return Check(
        Verdict.REFUTED,
        "symbolic",
        f"delta = sqrt(2) - 1 is irrational, yet the T-orbit of 9/10 has period "
        f"{period} (exact arithmetic in Q(sqrt 2)): iterating T_i does not "
        "equidistribute",
        {
            "delta": to_text(delta),
            "y": "9/10",
            "orbit": [to_text(v) for v in orbit[:3]],
            "period": period,
        },
        spread,
    )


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
                height = d.at[1]  # type: ignore[index]
                if height != fold(y0 + length / s.value):
                    bad.append(replayed(c, s, y0))
                if tan_cex is None and height != fold(y0 + length * s.value):
                    tan_cex = replayed(
                        c,
                        s,
                        y0,
                        exit_height=to_text(height),
                        fold_y0_plus_L_tan=to_text(fold(y0 + length * s.value)),
                        fold_y0_plus_L_cot=to_text(fold(y0 + length / s.value)),
                    )
    described = klass(
        (1,),
        HALVES,
        ("1/2", "2/3", "3/2", "2", "3"),
        exits="end",
        heights=f"y0 in {texts(UNFOLD_Y0)}",
    )
    cot = (
        Check(
            Verdict.PROVED,
            "engine-exhaustive",
            f"checked over the class ({described}): in all {n} "
            "exiting runs the exit height is fold(y0 + L/s): the translation of a straight "
            "pass is delta = L_i/s_i = L_i cot(alpha_i)",
            None,
            {"class": described, "grid": grid(("1/2", "2/3", "3/2", "2", "3"), GRID_CROSSINGS)},
        )
        if not bad
        else Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "a straight pass breaks it",
            bad[0],
            {"class": described},
        )
    )
    tan = (
        Check(
            Verdict.REFUTED,
            "engine-search",
            "the exit height of a straight pass is not fold(y0 + L tan(alpha))",
            tan_cex,
            {"class": described},
        )
        if tan_cex
        else Check(
            Verdict.UNKNOWN, "engine-search", "no counterexample", None, {"class": described}
        )
    )
    return {"cot": cot, "tan": tan}


def structure() -> Found:
    dyn = _t_dynamics()
    iteration = _t_iteration_cex()
    trans = _straight_translation()
    parts = {
        "(1) piecewise linear": dyn["pl"].verdict.value,
        "(2) delta = L_i tan(alpha_i) is the translation in T_i's formula": "definition",
        "(3) irrational delta: the rotation equidistributes": "unknown (Weyl's theorem)",
        "(4) rational delta: periodic": dyn["periodic"].verdict.value,
    }
    main = Check(
        Verdict.UNKNOWN,
        "chain-z3",
        f"(1): {dyn['pl'].verdict.value} and (4): {dyn['periodic'].verdict.value} by "
        "Z3; (3) for the rotation y -> y + delta (mod 2) is Weyl's equidistribution "
        "theorem, which no finite computation proves (evidence only: 500 exact steps "
        "in Q(sqrt 2) with delta = sqrt(2) - 1 hit "
        f"{sum(1 for n in iteration.evidence['counts_of_500_rotation_steps'] if n)} of "
        "10 bins of R/2Z); the remark is beside the point for the robot, "
        "which never iterates one T_i, and T_i is not the true crossing map "
        "(thm:propagation)",
        None,
        {
            "parts": parts,
            "pl": dyn["pl"].evidence,
            "periodic": dyn["periodic"].evidence,
            "rotation_steps": iteration.evidence,
            "straight_pass_with_tan": trans["tan"].counterexample,
        },
    )
    rep_ok = dyn["pl"].verdict.holds and dyn["orbit"].verdict.holds
    rep = Check(
        Verdict.PROVED if rep_ok else Verdict.UNKNOWN,
        "chain-z3",
        f"{dyn['pl'].reason}; {dyn['orbit'].reason}; and the exact orbit: {iteration.reason}",
        None,
        {"pl": dyn["pl"].evidence, "orbit": dyn["orbit"].evidence},
    )
    return Found(
        main,
        Repair(
            "T_i(y) = 1 - |((y + delta_i) mod 2) - 1| is piecewise linear with the pieces "
            "y + delta, 2 - delta - y, y + delta - 2; iterating T_i itself is eventually periodic "
            "with period 1 or 2 for every delta, rational or not, so an equidistribution statement "
            "can only concern the unfolded rotation y -> y + delta on R/2Z; under SPEC the "
            "translation of a straight pass is delta_i = L_i / s_i (mod 2)",
            rep,
        ),
        (
            Reading("iteration of T_i itself (the folded map)", iteration),
            Reading(
                "delta with cot (L_i / s_i) instead of tan: the translation of a straight pass",
                trans["cot"],
            ),
        ),
    )


# -- def:transition -------------------------------------------------------------------------


def tent(v: mpq) -> mpq:
    r = v - 2 * floor_of(v / 2)
    return 1 - abs(r - 1)


@dataclass(frozen=True)
class Event:
    run: Run
    index: int  # position in crossings(run)
    cross: Crossing
    after: tuple[Crossing, ...]


def events(chains: Sequence[Chain], slopes: Sequence[mpq], y0s: Sequence[mpq]) -> Iterator[Event]:
    for chain in chains:
        for s in slopes:
            for y0 in y0s:
                run = path(chain, y0, s)
                if run is None:
                    continue
                cs = crossings(run)
                for j, c in enumerate(cs):
                    yield Event(run, j, c, tuple(cs[j + 1 :]))


def _first_forward_j1(
    chains: Sequence[Chain], slopes: Sequence[mpq]
) -> Iterator[tuple[Run, mpq, mpq]]:
    for ev in events(chains, slopes, GRID_Y0):
        if ev.index == 0 and ev.cross.junction == 1 and ev.cross.forward:
            yield ev.run, ev.cross.y, mpq(ev.run.spec["start"]["slope"])


def heading_pair(
    chains: Sequence[Chain], slopes: Sequence[mpq], future: Any
) -> dict[str, Any] | None:
    """Two runs crossing the same window point in the same direction with opposite headings
    whose futures (``future(event)``, not None) differ."""
    for chain in chains:
        for s in slopes:
            seen: dict[tuple[int, mpq, bool], dict[int, Event]] = {}
            for ev in events([chain], [s], GRID_Y0):
                key = (ev.cross.junction, ev.cross.y, ev.cross.forward)
                if future(ev) is None:
                    continue
                other = seen.setdefault(key, {})
                twin = other.get(-ev.cross.heading)
                if twin is not None and future(twin) != future(ev):
                    first, second = twin, ev
                    a = replay(first.run.spec, expect={first.run.outcome})
                    b = replay(second.run.spec, expect={second.run.outcome})
                    return {
                        **{k: a[k] for k in ("spec", "outcome", "bounces", "at")},
                        "partner": {k: b[k] for k in ("spec", "outcome", "bounces", "at")},
                        "junction": key[0],
                        "y": text_of(key[1]),
                        "direction": "+" if key[2] else "-",
                        "headings": [first.cross.heading, second.cross.heading],
                        "futures": [str(future(first)), str(future(second))],
                    }
                other.setdefault(ev.cross.heading, ev)
    return None


TWO_CHAINS = ChainClass((2,), (mpq(2), mpq(3), mpq(5, 2)), ("end",)).chains()


THREE_CHAINS = ChainClass((3,), (mpq(2), mpq(3)), ("end",)).chains()


PAIR_SLOPES = (mpq(1, 2), mpq(2), mpq(3, 2), mpq(2, 3), mpq(3), mpq(5, 2))


def transition() -> Found:
    y, dd, r = z3.Reals("y D r")
    q = z3.Int("q")
    tt = 1 - z3.If(r - 1 >= 0, r - 1, 1 - r)
    sol = z3.Solver()
    sol.add(y >= 0, y <= 1, dd >= 0, r >= 0, r < 2, y + dd == 2 * q + r, z3.Or(tt < 0, tt > 1))
    into = query_json(
        "T maps into [0,1]",
        sol,
        "QF_LIRA",
        "T(y) = 1 - |((y + D) mod 2) - 1| lies in [0,1] for every y in [0,1], D >= 0",
    )
    maps_into = proved_if_unsat(
        [into],
        "definition: Z3 QF_LIRA",
        "Z3: T_i maps [0,1] into [0,1] (for any displacement L_i tan(alpha_i))",
    )
    formulas = {
        "literal: displacement L_i tan(alpha_i)": lambda L, s: L * s,
        "cot: displacement L_i / tan(alpha_i)": lambda L, s: L / s,
        "cot, junction excluded: (L_i - 1) / tan(alpha_i)": lambda L, s: (L - 1) / s,
    }
    readings = []
    for name, disp in formulas.items():
        cex, n = None, 0
        for run_, y2, s in _first_forward_j1(TWO_CHAINS[:6], PAIR_SLOPES):
            n += 1
            y0 = mpq(run_.spec["start"]["y0"])
            got = tent(y0 + disp(run_.chain.lengths[0], s))
            if got != y2:
                cex = {
                    "spec": run_.spec,
                    "outcome": run_.outcome,
                    "bounces": run_.bounces,
                    "at": point_text(run_.points[-1]),
                    "T_1(y0)": text_of(got),
                    "entry_into_R2": text_of(y2),
                    "why": "T_1(y0) is not the transverse position where the robot "
                    "enters R2 (read off the engine's path)",
                }
                break
        readings.append(
            Reading(
                f"{name} = the entry position into R_(i+1)",
                Check(
                    Verdict.REFUTED,
                    "engine-search: junction crossings",
                    "T_1(y0) differs from the entry position",
                    cex,
                    {"grid": grid(PAIR_SLOPES, GRID_CROSSINGS)},
                )
                if cex
                else Check(
                    Verdict.CHECKED, "engine-search", f"no counterexample among {n} crossings",
                    None, {"grid": grid(PAIR_SLOPES, GRID_CROSSINGS)},
                ),
            )
        )

    def next_entry(ev: Event) -> Any:
        if not ev.cross.forward or not ev.after:
            return None
        nxt = ev.after[0]
        return nxt.y if nxt.forward and nxt.junction == ev.cross.junction + 1 else None

    pair = heading_pair(THREE_CHAINS, PAIR_SLOPES, next_entry)
    readings.append(
        Reading(
            "the entry position into R_(i+2) is a function of y_(i+1) alone (T_i : [0,1] -> [0,1])",
            refuted_or_unknown(
                pair,
                "engine-search: junction crossings",
                "the same entry position into R2 with opposite headings leads to different entry "
                "positions into R3",
                unknown="no such pair found",
                unknown_method="engine-search",
            ),
        )
    )
    # the definition says what T_i is for: the entry position into the next segment.  Its
    # primary reading (the literal formula) is the main check; the range property alone is
    # only the repair, since every reading of what the map is meant to do is refuted.
    main = readings[0].check
    repair = Repair(
        "T_i(y) = 1 - |((y + L_i tan(alpha_i)) mod 2) - 1| is a well-defined map of [0,1] "
        "into [0,1] (a tent map); it is not the map from the entry position into R_i to "
        "the entry position into R_(i+1)",
        maps_into,
    )
    return Found(main, repair, tuple(readings[1:]))


CHECKS: dict[str, Callable[[], Found]] = {
    "thm:propagation": propagation,
    "def:chain-transition": chain_transition,
    "rem:structure": structure,
    "def:transition": transition,
}
