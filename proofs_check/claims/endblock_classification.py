"""Section 3.1 (End Block Classification): thm:classification, Table 1's nine cases,
lemma:first_collision and lemma:top_sequences.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import z3

from proofs_check.registry import Found
from proofs_check.toolkit.endblock import EB, Implication, Path
from proofs_check.verdicts import Check, Reading, Repair

T = "tab:robot_cases_final#case"


@dataclass
class Decided:
    """The End Block implications one check decided, in order (the tests re-check the
    proved ones by an exact sampling sweep over the engine)."""

    items: list[tuple[Implication, Check]] = field(default_factory=list)

    def implies(
        self,
        premise: Callable[[EB], Any],
        matches: Callable[[Path], bool],
        *,
        converse: bool = False,
        entries: tuple[str, ...] = ("bottom", "top", "corner"),
    ) -> Check:
        imp = Implication(premise, matches, converse, tuple(entries))
        result = imp.check()
        self.items.append((imp, result))
        return result

    def found(
        self, check: Check, repair: Repair | None = None, readings: tuple[Reading, ...] = ()
    ) -> Found:
        return Found(check, repair, readings, tuple(self.items))


def _is(seq: tuple[str, ...], end: str, entry: str) -> Callable[[Path], bool]:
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


READING_TEXT = {
    "a": "eps_T = Rem(l0 - (1-y0)s, 2s) = eps_B - s (distance to the last top contact)",
    "b": "eps_T = frac((l0 - (1-y0)s) / (2s)) (one-argument Rem as a fractional part)",
    "c": "eps_T = s - (eps_B - s) (appendix: next virtual bottom contact)",
}


Premise = Callable[[EB], Any]


def _case_row(
    premise: Premise,
    seq: tuple[str, ...],
    end: str,
    entry: str,
    repair_text: str,
    repair_premise: Premise,
    *,
    converse: bool = True,
) -> Found:
    rec = Decided()
    main = rec.implies(
        lambda eb: z3.And(_entry(entry)(eb), premise(eb)),
        _is(seq, end, entry),
        entries=(entry, "corner"),
    )
    rep = rec.implies(
        lambda eb: z3.And(_entry(entry)(eb), repair_premise(eb)),
        _is(seq, end, entry),
        converse=converse,
        entries=(entry, "corner"),
    )
    return rec.found(main, Repair(repair_text, rep))


def _entry(entry: str) -> Premise:
    return _bottom if entry == "bottom" else _top


def case1() -> Found:
    return _case_row(
        lambda eb: z3.And(2 * eb.s <= 1 + eb.e, eb.s < 1),
        ("T",),
        "exit",
        "bottom",
        "Case 1 (Bot->Top->Exit) <=> 0 < eps_B < s and 2s < 1 + eps_B (strict)",
        lambda eb: 2 * eb.s < 1 + eb.e,
    )


def case2() -> Found:
    return _case_row(
        lambda eb: z3.And(1 + eb.e < 2 * eb.s, eb.s <= 1 + eb.e),
        ("T", "S"),
        "exit",
        "bottom",
        "Case 2 (Bot->Top->Side->Exit) <=> 0 < eps_B < s and (1 + eps_B)/2 < s < 1 + eps_B/2",
        lambda eb: z3.And(1 + eb.e < 2 * eb.s, 2 * eb.s < 2 + eb.e),
    )


def case3() -> Found:
    return _case_row(
        lambda eb: z3.And(1 + eb.e < 2 * eb.s, eb.s <= 1 + eb.e),
        ("T", "S"),
        "miss",
        "bottom",
        "Case 3 (Bot->Top->Side->Miss) <=> 0 < eps_B < s and 1 + eps_B/2 < s < 1 + eps_B",
        lambda eb: z3.And(2 + eb.e < 2 * eb.s, eb.s < 1 + eb.e),
    )


def case4() -> Found:
    rec = Decided()
    # the claim: no bottom entry goes Side -> Top -> Exit
    main = rec.implies(
        lambda eb: _bottom(eb),
        lambda p: not (p.seq[:2] == ("S", "T") and p.end == "exit"),
        entries=("bottom",),
    )
    return rec.found(main)


def case5() -> Found:
    return _case_row(
        lambda eb: z3.And(1 + eb.e < eb.s, eb.s <= 2 + eb.e),
        ("S", "T"),
        "miss",
        "bottom",
        "Case 5 (Bot->Side->Top->Miss) <=> 0 < eps_B < s and "
        "1 + eps_B < s <= 2 + eps_B (as stated, with eps_B > 0)",
        lambda eb: z3.And(1 + eb.e < eb.s, eb.s <= 2 + eb.e),
    )


def case6() -> Found:
    return _case_row(
        lambda eb: 2 + eb.e < eb.s,
        ("S",),
        "miss",
        "bottom",
        "Case 6 (Bot->Side->Miss) <=> 0 < eps_B < s and s > 2 + eps_B (as stated, with eps_B > 0)",
        lambda eb: 2 + eb.e < eb.s,
    )


def _top_rows(
    cond: Callable[[EB, Any], Any],
    seq: tuple[str, ...],
    end: str,
    repair_text: str,
    repair_premise: Callable[[EB, Any], Any],
) -> Found:
    rec = Decided()
    first, others = "a", ("b", "c")
    main = rec.implies(
        lambda eb: z3.And(_top(eb), cond(eb, EPS_T[first](eb))),
        _is(seq, end, "top"),
        entries=("top",),
    )

    def under(reading: str) -> Premise:
        return lambda eb: z3.And(_top(eb), cond(eb, EPS_T[reading](eb)))

    readings = tuple(
        Reading(
            READING_TEXT[r],
            rec.implies(under(r), _is(seq, end, "top"), entries=("top",)),
        )
        for r in others
    )
    rep = rec.implies(
        lambda eb: z3.And(_top(eb), repair_premise(eb, EPS_T["a"](eb))),
        _is(seq, end, "top"),
        converse=True,
        entries=("top",),
    )
    return rec.found(main, Repair(repair_text, rep), readings)


def case7() -> Found:
    return _top_rows(
        lambda eb, t: 2 * eb.s <= 1 + t,
        ("S",),
        "miss",
        "Case 7 (Top->Side->Miss) <=> top entry and s > 2 + eps_T (eps_T = eps_B - s)",
        lambda eb, t: eb.s > 2 + t,
    )


def case8() -> Found:
    return _top_rows(
        lambda eb, t: 2 * eb.s > 1 + t,
        ("S",),
        "exit",
        "Case 8 (Top->Side->Exit) <=> top entry and 1 + eps_T < s < 2 + eps_T",
        lambda eb, t: z3.And(1 + t < eb.s, eb.s < 2 + t),
    )


def case9() -> Found:
    rec = Decided()
    # Top -> (direct): no End Block bounce; the paper says it exits
    main = rec.implies(_top, lambda p: not (p.seq == () and p.end != "exit"), entries=("top",))
    rep = rec.implies(
        lambda eb: z3.And(_top(eb), eb.s < 1 + EPS_T["a"](eb)),
        _is((), "exit", "top"),
        converse=True,
        entries=("top",),
    )
    return rec.found(
        main,
        Repair(
            "Case 9 (Top->Exit directly) <=> top entry and s < 1 + eps_T; "
            "at s = 1 + eps_T the robot hits the corner (L,0)",
            rep,
        ),
    )


NINE = {
    ("bottom", ("T",), "exit"),
    ("bottom", ("T", "S"), "exit"),
    ("bottom", ("T", "S"), "miss"),
    ("bottom", ("S", "T"), "miss"),
    ("bottom", ("S",), "miss"),
    ("top", ("S",), "miss"),
    ("top", ("S",), "exit"),
    ("top", (), "exit"),
}


def _named(p: Path) -> bool:
    return (p.entry, p.seq, p.end) in NINE


def classification() -> Found:
    rec = Decided()
    main = rec.implies(lambda eb: z3.BoolVal(True), _named)
    rep = rec.implies(lambda eb: z3.BoolVal(True), lambda p: _named(p) or p.end == "corner")
    return rec.found(
        main,
        Repair(
            "Every End Block visit is one of the eight possible patterns of "
            "Table 1 (Case 4 never occurs) or stops at a corner: (l0,0) when "
            "eps_B = 0, s = 1 + eps_B/2 or s = 2 + eps_T; (L,0) when "
            "2s = 1 + eps_B or s = 1 + eps_T; (L,1) when s = 1 + eps_B",
            rep,
        ),
    )


def first_collision() -> Found:
    rec = Decided()

    def first_top(p: Path) -> bool:
        return p.seq[:1] == ("T",)

    main = rec.implies(lambda eb: eb.s <= 1 + eb.e, first_top, converse=True, entries=("bottom",))
    rep = rec.implies(lambda eb: eb.s < 1 + eb.e, first_top, converse=True, entries=("bottom",))
    return rec.found(
        main,
        Repair(
            "For bottom entry: first bounce on the top iff s < 1 + eps_B, on "
            "the side iff s > 1 + eps_B, and the corner (L,1) iff "
            "s = 1 + eps_B",
            rep,
        ),
    )


def top_sequences() -> Found:
    rec = Decided()

    def exits_now(p: Path) -> bool:
        return p.seq == ("T",) and p.end == "exit"

    top_first = lambda eb: eb.s < 1 + eb.e  # noqa: E731
    main = rec.implies(
        lambda eb: z3.And(top_first(eb), 2 * eb.s <= 1 + eb.e),
        exits_now,
        converse=True,
        entries=("bottom",),
    )
    rep = rec.implies(
        lambda eb: z3.And(top_first(eb), 2 * eb.s < 1 + eb.e),
        exits_now,
        converse=True,
        entries=("bottom",),
    )
    return rec.found(
        main,
        Repair(
            "Top first: Case 1 iff 2s < 1 + eps_B; the side next iff "
            "2s > 1 + eps_B; the corner (L,0) iff 2s = 1 + eps_B",
            rep,
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    T + "1": case1,
    T + "2": case2,
    T + "3": case3,
    T + "4": case4,
    T + "5": case5,
    T + "6": case6,
    T + "7": case7,
    T + "8": case8,
    T + "9": case9,
    "thm:classification": classification,
    "lemma:first_collision": first_collision,
    "lemma:top_sequences": top_sequences,
}
