"""Appendix B (Figures): the unfolding of an L-shaped pipe at pi/4."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.registry import Found
from proofs_check.toolkit.classes import HALVES, chains, klass, slope, texts
from proofs_check.toolkit.passes import rem
from proofs_check.toolkit.pieces import pieces, replayed, witness
from proofs_check.toolkit.trajectory import full_path
from proofs_check.verdicts import Check, Reading, Repair
from solver.numbers.exact import Number, to_text
from solver.verdicts import Verdict

# == Appendix B: the unfolding of an L-shaped pipe at pi/4 ============================

UNFOLD_Y0 = (mpq(1, 2), mpq(1, 3), mpq(2, 3), mpq(1, 4), mpq(3, 4))


def extent(points: Sequence[tuple[Number, Number]]) -> Number:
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
            run_ = full_path(c, y0, s.value)
            d, pts = run_.decision, list(run_.points)
            runs += 1
            if d.outcome.value != "exit":
                continue
            exits += 1
            ext = extent(pts)
            eps_b = rem(y0 + a - (1 if c.turns[0] == "right" else 2), mpq(2))
            predicted = {"appendix": a + b - y0, "section 4": a + b + 1 - y0}
            for name, value in predicted.items():
                if ext != value and name not in first:
                    first[name] = replayed(
                        c,
                        s,
                        y0,
                        along_extent=to_text(ext),
                        predicted=to_text(value),
                        square_side=to_text(value + y0),
                        why=f"the unfolded path of this traversal has along-extent "
                        f"{to_text(ext)}, not the {to_text(value + y0)}-square's "
                        f"{to_text(value)} (its side minus y0)",
                    )
            if ext != a + b + 1 - eps_b:
                formula_bad.append(
                    {"chain": c.as_json(), "y0": to_text(y0), "extent": to_text(ext)}
                )
    escape = [
        (c, p)
        for c in chains((2,), HALVES, exits=("end",))
        for p in pieces(c, s)
        if p.bounds is not None and p.outcome != "exit"
    ]
    return {
        "first": first,
        "formula_bad": formula_bad,
        "runs": runs,
        "exits": exits,
        "escape_fails": escape,
        "class": klass((2,), HALVES, ["1"], exits="end", heights=f"y0 in {texts(UNFOLD_Y0)}"),
    }


def _unfold_check(name: str) -> Check:
    u = _unfolding()
    ev = {"class": u["class"], "runs": u["runs"], "exit_runs": u["exits"]}
    cex = u["first"].get(name)
    if cex is None:
        return Check(
            Verdict.UNKNOWN,
            "engine-search",
            f"no counterexample among {u['exits']} traversals",
            None,
            ev,
        )
    side = "L1 + d + L2" if name == "appendix" else "L1 + 2d + L2"
    return Check(
        Verdict.REFUTED,
        "engine-search",
        f"the traversal does not unfold to the diagonal "
        f"of the ({side})-square (SPEC lengths [L1 + d, L2], d = 1; the line "
        f"starts at height y0 and reaches the square's far side after side - y0)",
        cex,
        ev,
    )


def unfolding() -> Found:
    u = _unfolding()
    ev = {"class": u["class"], "exit_runs": u["exits"]}
    corners = (
        Check(
            Verdict.PROVED,
            "engine-exhaustive",
            "checked over the class: every open interval "
            "of heights escapes (exact partitions; only single corner heights fail)",
            None,
            ev,
        )
        if not u["escape_fails"]
        else Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "an interval of heights does not escape",
            witness(u["escape_fails"][0][0], slope("1"), u["escape_fails"][0][1]),
            ev,
        )
    )
    ok = not u["formula_bad"] and corners.verdict.holds
    if ok:
        rep = Check(
            Verdict.PROVED,
            "engine-exhaustive",
            f"checked over the class ({u['class']}): in all {u['exits']} exiting runs "
            "the along-extent is exactly L_1 + L_2 + 1 - eps_B (SPEC lengths); and "
            + corners.reason,
            None,
            ev,
        )
    else:
        bad = u["formula_bad"][0] if u["formula_bad"] else corners.counterexample
        rep = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            f"{len(u['formula_bad'])} runs break the extent formula"
            if u["formula_bad"]
            else corners.reason,
            bad,
            ev,
        )
    return Found(
        _unfold_check("appendix"),
        Repair(
            "At pi/4 in an L-shaped chain (SPEC lengths [L_1, L_2], end exit), a robot that "
            "touches no corner escapes, and its unfolded path is one straight line of along-extent "
            "L_1 + L_2 + 1 - eps_B, with eps_B = Rem(L_1 - 1 + y0, 2) for a right turn and "
            "Rem(L_1 - 2 + y0, 2) for a left turn (J_1's eps_B, in (0, 2)): the side bounce in "
            "J_1 (Case 2, eps_B < 1) adds 1 - eps_B, the direct crossing (Case 9) subtracts "
            "eps_B - 1; so neither the (L1 + d + L2)- nor the (L1 + 2d + L2)-square fits every "
            "start, and escape fails exactly at the finitely many corner heights",
            rep,
        ),
        (
            Reading(
                "square side L1 + 2d + L2 (Sec. 4 text) instead of L1 + d + L2 (Appendix B)",
                _unfold_check("section 4"),
            ),
            Reading("corners ignored: escape for all but finitely many heights", corners),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "apx:B/remark": unfolding,
}
