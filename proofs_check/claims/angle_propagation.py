"""Section 4.1 (Angle Propagation): obs:angle and lem:angle_chain."""

from __future__ import annotations

import itertools
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import sympy
from gmpy2 import mpq

from proofs_check.registry import Found
from proofs_check.toolkit.classes import GRID_TRACES, chains, grid, klass, rel_slope, slope
from proofs_check.toolkit.pieces import replayed
from proofs_check.toolkit.trajectory import full_path
from proofs_check.verdicts import Check, Reading
from solver.geometry import Chain
from solver.verdicts import Verdict


@lru_cache(maxsize=None)
def frame_algebra() -> Check:
    """The frames of solver.geometry: every turn swaps horizontal and vertical (8 cases)."""
    spirals = [
        Chain.build([mpq(n) for n in (2, 3, 4, 5, 6)], [t] * 4, "end") for t in ("left", "right")
    ]
    cases: list[dict[str, Any]] = []
    bad: list[dict[str, Any]] = []
    for ch in spirals:
        f = ch.frames
        for i in range(4):
            (ux, uy), (wx, wy) = f[i].e_u, f[i].e_w
            (vx, vy), (zx, zy) = f[i + 1].e_u, f[i + 1].e_w
            handed = (wx, wy) == (-uy, ux) and (zx, zy) == (-vy, vx)
            swaps = (uy == 0) != (vy == 0)
            case: dict[str, Any] = {
                "turn": ch.turns[i],
                "e_u": [ux, uy],
                "next_e_u": [vx, vy],
                "swaps": swaps,
                "right_handed": handed,
            }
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
    return Check(
        Verdict.PROVED if ok else Verdict.REFUTED,
        "symbolic",
        "exact over all 8 (orientation, turn) cases of Chain.frames: each turn maps "
        "a horizontal e_u to a vertical one and back, keeping e_w = rot90(e_u); with "
        "velocity (+-a, +-b) the relative slope |v.e_u|/|v.e_w| becomes its inverse "
        "(sympy, 32 sign cases). By induction R_i is horizontal iff i is odd"
        if ok
        else "a frame case breaks the alternation",
        {"bad": bad[0]} if bad else None,
        {"cases": cases, "sign_cases": len(sym), "orientations_x_turns": len(covered)},
    )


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
                pts = list(full_path(c, y0, s.value).points)
                runs += 1
                for a, b in itertools.pairwise(pts):
                    if a == b:
                        continue
                    mid: tuple[Any, Any] = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
                    for i in range(c.k):
                        u: Any
                        w: Any
                        u, w = c.frames[i].to_local(*mid)
                        if 0 <= u <= c.lengths[i] and 0 <= w <= 1:
                            ua: Any
                            wa: Any
                            ub: Any
                            wb: Any
                            ua, wa = c.frames[i].to_local(*a)
                            ub, wb = c.frames[i].to_local(*b)
                            legs += 1
                            r = abs(ub - ua) / abs(wb - wa)
                            if (
                                r != rel_slope(s.value, i + 1)
                                or abs(b[0] - a[0]) / abs(b[1] - a[1]) != s.value
                            ):
                                bad.append(replayed(c, s, y0, segment=i + 1))
                            break
    ev = {"runs": runs, "legs": legs, "grid": grid(("2/3", "3/2", "1/2"), GRID_TRACES)}
    if bad:
        return Check(
            Verdict.REFUTED, "engine-exhaustive", "a leg breaks the alternation", bad[0], ev
        )
    # a finite class (three slopes, two heights): the slope quantifier itself is the frame
    # algebra's (symbolic, every slope); these traces check the engine against it
    return Check(
        Verdict.CHECKED,
        "engine-exhaustive",
        f"engine traces: all {legs} legs of {runs} runs (chains k = 3, 4 with lengths "
        "{2, 3}, slopes {2/3, 3/2, 1/2}) have global |dx|/|dy| = s and relative "
        "slope s in odd, 1/s in even segments (a finite class; every slope is the frame "
        "algebra's)",
        None,
        {**ev, "class": klass((3, 4), (mpq(2), mpq(3)), ("2/3", "3/2", "1/2"), exits="end",
                              heights="y0 in {1/3, 1/2}, every third chain")},
    )


@lru_cache(maxsize=None)
def _angle_identity() -> bool:
    alpha = sympy.Symbol("alpha", positive=True)
    return bool(sympy.simplify(sympy.tan(sympy.pi / 2 - alpha) - 1 / sympy.tan(alpha)) == 0)


def angle() -> Found:
    frames, traces = frame_algebra(), _trace_slopes()
    ident = _angle_identity()
    ok = frames.verdict.holds and traces.verdict.holds and ident
    main = Check(
        Verdict.PROVED if ok else Verdict.UNKNOWN,
        "symbolic",
        f"{frames.reason}; with r = tan(alpha) and r' = 1/r, tan(pi/2 - alpha) = "
        f"cot(alpha) (sympy: {ident}) and tan is one-to-one on (0, pi/2), so "
        f"alpha' = pi/2 - alpha. Second route: {traces.reason}",
        None,
        {"frames": frames.evidence, "traces": traces.evidence},
    )
    beta = Check(
        main.verdict,
        "symbolic",
        "with beta = pi/2 - alpha measured from the walls, "
        "beta' = pi/2 - alpha' = alpha = pi/2 - beta: the same complement relation",
        None,
        {"from": "the main check (alpha' = pi/2 - alpha)", "frames": frames.evidence},
    )
    return Found(
        main,
        None,
        (Reading("alpha measured from the horizontal walls (the observation's wording)", beta),),
    )


def angle_chain() -> Found:
    frames, traces = frame_algebra(), _trace_slopes()
    ok = frames.verdict.holds and traces.verdict.holds
    return Found(
        Check(
            Verdict.PROVED if ok else Verdict.UNKNOWN,
            "symbolic",
            f"{frames.reason}; R_1 runs east, so R_i is horizontal for odd i and vertical for "
            "even i in every chain, and the reflection law keeps the velocity (+-s, +-1): "
            "s_i = s (odd), 1/s (even), hence s = 1 gives s_i = 1. Second route: "
            f"{traces.reason}",
            None,
            {"frames": frames.evidence, "traces": traces.evidence},
        )
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "obs:angle": angle,
    "lem:angle_chain": angle_chain,
}
