"""Section 4 (Bouncing in Pipe Chains): def:chain and the L-shaped remark."""

from __future__ import annotations

from collections.abc import Callable

from gmpy2 import mpq

from proofs_check.claims.backtracking import never_back
from proofs_check.claims.exit_guarantees import even_checks
from proofs_check.registry import Found
from proofs_check.toolkit.classes import GRID_SEARCH, ChainClass, grid, rats
from proofs_check.toolkit.replay import pipe_spec, replay
from proofs_check.toolkit.trajectory import text_of
from proofs_check.verdicts import Check, Reading, Repair, refuted_or_unknown
from solver.geometry import Chain, side_of
from solver.verdicts import Verdict


def l_shaped() -> Found:
    even = even_checks()
    return Found(
        even["main"],
        Repair(
            "In an L-shaped pipe with alpha > pi/4, a robot that crosses J_1 never comes back: "
            "it exits, except at finitely many entry heights where it stops at a corner",
            never_back(even, parity=False),
        ),
        (
            Reading("'exit' = not returned (corner counts)", even["corner_ok"]),
            Reading("corners ignored", even["no_corners"]),
        ),
    )


# -- def:chain ------------------------------------------------------------------------------


def _meet(a: tuple[mpq, ...], b: tuple[mpq, ...]) -> tuple[mpq, mpq, mpq, mpq] | None:
    x0, y0, x1, y1 = max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3])
    return (x0, y0, x1, y1) if x0 <= x1 and y0 <= y1 else None


def _chain_shape(chain: Chain) -> str | None:
    """Why ``chain`` is not a linear pipe chain of def:chain (SPEC version), or None."""
    for i in range(chain.k):
        f = chain.frames[i]
        horizontal = f.e_u[1] == 0
        if horizontal != (i % 2 == 0):
            return f"R{i + 1} is {'horizontal' if horizontal else 'vertical'}"
        x0, y0, x1, y1 = chain.box(i)
        dims = sorted((x1 - x0, y1 - y0))
        if dims != sorted((mpq(1), chain.lengths[i])):
            return f"R{i + 1} is {dims} not 1 x L"
    for i in range(chain.k - 1):
        m = _meet(chain.box(i), chain.box(i + 1))
        f, length, side = chain.frames[i], chain.lengths[i], side_of(chain.turns[i])
        ends = sorted((f.to_global(length - 1, side), f.to_global(length, side)))
        if m is None or sorted([(m[0], m[1]), (m[2], m[3])]) != ends:
            return f"R{i + 1} and R{i + 2} do not meet exactly in J{i + 1}'s side"
    for i in range(chain.k):
        for j in range(i + 2, chain.k):
            m = _meet(chain.box(i), chain.box(j))
            if m is not None and not (j == i + 2 and m[0] == m[2] and m[1] == m[3]):
                return f"R{i + 1} and R{j + 1} meet"
    entrance, exit_ = chain.openings
    f, length = chain.frames[-1], chain.lengths[-1]
    if sorted(entrance) != [(0, 0), (0, 1)]:
        return "the entrance is not R1's free end"
    if chain.exit == "end" and sorted(exit_) != sorted(
        (f.to_global(length, 0), f.to_global(length, 1))
    ):
        return "the exit is not R_k's free end"
    return None


def chain_definition() -> Found:
    # frame algebra: each turn rotates e_u by a right angle, so the axes alternate
    axes = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    algebra = []
    for e_u in axes:
        e_w = (-e_u[1], e_u[0])
        for turn in ("left", "right"):
            new = e_w if turn == "left" else (-e_w[0], -e_w[1])
            algebra.append(e_u[0] * new[0] + e_u[1] * new[1] == 0 and new in axes)
    chains = list(ChainClass((1, 2, 3, 4), (mpq(1), mpq(2), mpq(3))).chains())
    bad = next(((c, why) for c in chains if (why := _chain_shape(c)) is not None), None)
    method = "definition: solver geometry, exhaustive"
    ok = all(algebra) and bad is None
    main = Check(
        Verdict.PROVED if ok else Verdict.REFUTED,
        method,
        f"the frame algebra (8 cases: each turn turns e_u by 90 degrees) makes odd "
        f"segments horizontal and even ones vertical for every k; over the class of "
        f"{len(chains)} chains (k <= 4, lengths 1..3, all turns and exits): width-1 "
        "rectangles, R_i and R_{i+1} meeting exactly in the unit side of J_i, others "
        "disjoint (S-bend point excepted), entrance and end exit at the free ends"
        if ok
        else f"not a linear pipe chain: {bad[1] if bad else 'frame algebra'}",
        None if bad is None else {"chain": bad[0].as_json(), "why": bad[1]},
        {"chains": len(chains), "frame_cases": len(algebra)},
    )
    two = Chain.build([mpq(2), mpq(2)], ["right"], "end")
    m = _meet(two.box(0), two.box(1))
    overlap = m is not None and m[0] < m[2] and m[1] < m[3]
    shared = Check(
        Verdict.REFUTED if not overlap else Verdict.PROVED,
        "definition: solver geometry",
        "in SPEC J_i belongs to R_i alone; R_i and R_{i+1} share only J_i's unit "
        "side, not the square"
        if not overlap
        else "the segments overlap",
        {
            "chain": two.as_json(),
            "R1": list(map(text_of, two.box(0))),
            "R2": list(map(text_of, two.box(1))),
            "intersection": None if m is None else list(map(text_of, m)),
        },
    )
    differ = None
    for length in (mpq(2), mpq(5, 2), mpq(3)):
        for s in rats(3):
            for y0 in (mpq(1, 2), mpq(1, 3)):
                a = replay(pipe_spec([length], [], "end", y0, s))
                b = replay(pipe_spec([length], [], "right", y0, s))
                if a["outcome"] != b["outcome"]:
                    differ = {
                        **a,
                        "side_window": {k: b[k] for k in ("spec", "outcome", "bounces", "at")},
                        "why": "the same start exits through the free end but not "
                        "through the side window of the last unit",
                    }
                    break
            if differ:
                break
        if differ:
            break
    exits = refuted_or_unknown(
        differ,
        "engine-search",
        "the two exits give different fates",
        unknown="no start separates the two exits",
        evidence={"grid": grid(rats(3), GRID_SEARCH)},
    )
    return Found(
        main,
        None,
        (
            Reading("paper: J_i 'shared' by R_i and R_{i+1} (overlapping rectangles)", shared),
            Reading(
                "terminal exit at the free end vs a side window: the choice does not matter", exits
            ),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "sec:chains/remark": l_shaped,
    "def:chain": chain_definition,
}
