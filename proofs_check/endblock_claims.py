"""The End Block claims: Theorem 1, Lemmas 1-2, the two-reflection remark, Table 1 rows."""

from __future__ import annotations

import z3

from proofs_check.endblock import EB, Implication, Path
from proofs_check.registry import Found, checks
from proofs_check.verdicts import Check, Reading, Repair

T = "tab:robot_cases_final#case"

# every implication decided here, keyed by (claim id, order of decision), with its check:
# the tests re-check each proved one by an exact sampling sweep over the engine
IMPLICATIONS: dict[tuple[str, int], tuple[Implication, Check]] = {}
_claim: list[str] = [""]


def checks_eb(claim_id: str):
    """``@checks`` that also records the implications the claim decides."""
    def register(fn):
        def run() -> Found:
            _claim[0] = claim_id
            for key in [k for k in IMPLICATIONS if k[0] == claim_id]:
                del IMPLICATIONS[key]
            return fn()
        run.__name__ = fn.__name__
        return checks(claim_id)(run)
    return register


def check_implies(premise, matches, *, converse=False, entries=("bottom", "top", "corner")
                  ) -> Check:
    imp = Implication(premise, matches, converse, tuple(entries))
    result = imp.check()
    n = sum(1 for k in IMPLICATIONS if k[0] == _claim[0])
    IMPLICATIONS[(_claim[0], n)] = (imp, result)
    return result


def _is(seq: tuple[str, ...], end: str, entry: str) -> object:
    return lambda p: p.entry == entry and p.seq == seq and p.end == end


def _bottom(eb: EB) -> z3.BoolRef:
    return z3.And(eb.e > 0, eb.e < eb.s)


def _top(eb: EB) -> z3.BoolRef:
    return z3.And(eb.e >= eb.s, eb.e < 2 * eb.s)


# eps_T readings (see statements.py): (a) distance, (b) fractional part, (c) appendix
EPS_T = {
    "a": lambda eb: eb.e - eb.s,
    "b": lambda eb: (eb.e - eb.s) * eb.inv / 2,
    "c": lambda eb: 2 * eb.s - eb.e,
}
READING_TEXT = {"a": "eps_T = Rem(l0 - (1-y0)s, 2s) = eps_B - s (distance to the last top contact)",
                "b": "eps_T = frac((l0 - (1-y0)s) / (2s)) (one-argument Rem as a fractional part)",
                "c": "eps_T = s - (eps_B - s) (appendix: next virtual bottom contact)"}


def _row(premise, seq, end, entry, repair_text, repair_premise, *, converse=True):
    main = check_implies(lambda eb: z3.And(_entry(entry)(eb), premise(eb)),
                         _is(seq, end, entry), entries=(entry, "corner"))
    rep = check_implies(lambda eb: z3.And(_entry(entry)(eb), repair_premise(eb)),
                        _is(seq, end, entry), converse=converse, entries=(entry, "corner"))
    return Found(main, Repair(repair_text, rep))


def _entry(entry):
    return _bottom if entry == "bottom" else _top


@checks_eb(T + "1")
def case1() -> Found:
    return _row(lambda eb: z3.And(2 * eb.s <= 1 + eb.e, eb.s < 1), ("T",), "exit", "bottom",
                "Case 1 (Bot->Top->Exit) <=> 0 < eps_B < s and 2s < 1 + eps_B (strict)",
                lambda eb: 2 * eb.s < 1 + eb.e)


@checks_eb(T + "2")
def case2() -> Found:
    return _row(lambda eb: z3.And(1 + eb.e < 2 * eb.s, eb.s <= 1 + eb.e), ("T", "S"), "exit",
                "bottom", "Case 2 (Bot->Top->Side->Exit) <=> 0 < eps_B < s and "
                "(1 + eps_B)/2 < s < 1 + eps_B/2",
                lambda eb: z3.And(1 + eb.e < 2 * eb.s, 2 * eb.s < 2 + eb.e))


@checks_eb(T + "3")
def case3() -> Found:
    return _row(lambda eb: z3.And(1 + eb.e < 2 * eb.s, eb.s <= 1 + eb.e), ("T", "S"), "miss",
                "bottom", "Case 3 (Bot->Top->Side->Miss) <=> 0 < eps_B < s and "
                "1 + eps_B/2 < s < 1 + eps_B",
                lambda eb: z3.And(2 + eb.e < 2 * eb.s, eb.s < 1 + eb.e))


@checks_eb(T + "4")
def case4() -> Found:
    # the claim: no bottom entry goes Side -> Top -> Exit
    main = check_implies(lambda eb: _bottom(eb),
                         lambda p: not (p.seq[:2] == ("S", "T") and p.end == "exit"),
                         entries=("bottom",))
    return Found(main)


@checks_eb(T + "5")
def case5() -> Found:
    return _row(lambda eb: z3.And(1 + eb.e < eb.s, eb.s <= 2 + eb.e), ("S", "T"), "miss",
                "bottom", "Case 5 (Bot->Side->Top->Miss) <=> 0 < eps_B < s and "
                "1 + eps_B < s <= 2 + eps_B (as stated, with eps_B > 0)",
                lambda eb: z3.And(1 + eb.e < eb.s, eb.s <= 2 + eb.e))


@checks_eb(T + "6")
def case6() -> Found:
    return _row(lambda eb: 2 + eb.e < eb.s, ("S",), "miss", "bottom",
                "Case 6 (Bot->Side->Miss) <=> 0 < eps_B < s and s > 2 + eps_B "
                "(as stated, with eps_B > 0)", lambda eb: 2 + eb.e < eb.s)


def _top_rows(cond, seq, end, repair_text, repair_premise) -> Found:
    first, *others = "abc"
    main = check_implies(lambda eb: z3.And(_top(eb), cond(eb, EPS_T[first](eb))),
                         _is(seq, end, "top"), entries=("top",))
    readings = tuple(
        Reading(READING_TEXT[r], check_implies(
            lambda eb, r=r: z3.And(_top(eb), cond(eb, EPS_T[r](eb))), _is(seq, end, "top"),
            entries=("top",)))
        for r in others)
    rep = check_implies(lambda eb: z3.And(_top(eb), repair_premise(eb, EPS_T["a"](eb))),
                        _is(seq, end, "top"), converse=True, entries=("top",))
    return Found(main, Repair(repair_text, rep), readings)


@checks_eb(T + "7")
def case7() -> Found:
    return _top_rows(lambda eb, t: 2 * eb.s <= 1 + t, ("S",), "miss",
                     "Case 7 (Top->Side->Miss) <=> top entry and s > 2 + eps_T (eps_T = eps_B - s)",
                     lambda eb, t: eb.s > 2 + t)


@checks_eb(T + "8")
def case8() -> Found:
    return _top_rows(lambda eb, t: 2 * eb.s > 1 + t, ("S",), "exit",
                     "Case 8 (Top->Side->Exit) <=> top entry and 1 + eps_T < s < 2 + eps_T",
                     lambda eb, t: z3.And(1 + t < eb.s, eb.s < 2 + t))


@checks_eb(T + "9")
def case9() -> Found:
    # Top -> (direct): no End Block bounce; the paper says it exits
    main = check_implies(_top, lambda p: not (p.seq == () and p.end != "exit"), entries=("top",))
    rep = check_implies(lambda eb: z3.And(_top(eb), eb.s < 1 + EPS_T["a"](eb)),
                        _is((), "exit", "top"), converse=True, entries=("top",))
    return Found(main, Repair("Case 9 (Top->Exit directly) <=> top entry and s < 1 + eps_T; "
                              "at s = 1 + eps_T the robot hits the corner (L,0)", rep))


NINE = {("bottom", ("T",), "exit"), ("bottom", ("T", "S"), "exit"),
        ("bottom", ("T", "S"), "miss"), ("bottom", ("S", "T"), "miss"),
        ("bottom", ("S",), "miss"), ("top", ("S",), "miss"), ("top", ("S",), "exit"),
        ("top", (), "exit")}


def _named(p: Path) -> bool:
    return (p.entry, p.seq, p.end) in NINE


@checks_eb("thm:classification")
def classification() -> Found:
    main = check_implies(lambda eb: z3.BoolVal(True), _named)
    rep = check_implies(lambda eb: z3.BoolVal(True),
                        lambda p: _named(p) or p.end == "corner")
    return Found(main, Repair("Every End Block visit is one of the eight possible patterns of "
                              "Table 1 (Case 4 never occurs) or stops at a corner: (l0,0) when "
                              "eps_B = 0, s = 1 + eps_B/2 or s = 2 + eps_T; (L,0) when "
                              "2s = 1 + eps_B or s = 1 + eps_T; (L,1) when s = 1 + eps_B", rep))


@checks_eb("lemma:first_collision")
def first_collision() -> Found:
    def first_top(p: Path) -> bool:
        return p.seq[:1] == ("T",)

    main = check_implies(lambda eb: eb.s <= 1 + eb.e, first_top, converse=True,
                         entries=("bottom",))
    rep = check_implies(lambda eb: eb.s < 1 + eb.e, first_top, converse=True,
                        entries=("bottom",))
    return Found(main, Repair("For bottom entry: first bounce on the top iff s < 1 + eps_B, on "
                              "the side iff s > 1 + eps_B, and the corner (L,1) iff "
                              "s = 1 + eps_B", rep))


@checks_eb("lemma:top_sequences")
def top_sequences() -> Found:
    def exits_now(p: Path) -> bool:
        return p.seq == ("T",) and p.end == "exit"

    top_first = lambda eb: eb.s < 1 + eb.e  # noqa: E731
    main = check_implies(lambda eb: z3.And(top_first(eb), 2 * eb.s <= 1 + eb.e), exits_now,
                         converse=True, entries=("bottom",))
    rep = check_implies(lambda eb: z3.And(top_first(eb), 2 * eb.s < 1 + eb.e), exits_now,
                        converse=True, entries=("bottom",))
    return Found(main, Repair("Top first: Case 1 iff 2s < 1 + eps_B; the side next iff "
                              "2s > 1 + eps_B; the corner (L,0) iff 2s = 1 + eps_B", rep))


@checks_eb("sec:terminology/remark")
def two_reflections() -> Found:
    return Found(check_implies(lambda eb: z3.BoolVal(True), lambda p: len(p.seq) <= 2))
